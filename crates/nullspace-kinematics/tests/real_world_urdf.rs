//! Real-world URDFs (tests/data/urdf, see its README for sources and licences) load, give the
//! expected chains, and have Jacobians that match finite differences of their FK.

use nalgebra::{Isometry3, Vector6};
use nullspace_kinematics::{BaseKind, KinematicModel, KinematicsError, Robot, UrdfDocument};
use proptest::prelude::*;

const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/urdf");

fn load(file: &str, base: &str, tip: &str, kind: BaseKind) -> Robot {
    let doc = UrdfDocument::read(format!("{DATA}/{file}")).unwrap();
    Robot::from_urdf(&doc, base, tip, kind).unwrap()
}

fn max_fd_error(model: &dyn KinematicModel, q: &[f64]) -> f64 {
    let mut data = model.new_data();
    model.compute(q, &mut data).unwrap();
    let analytic = data.jacobian().clone();
    let step = 1e-6;
    let mut moved = vec![0.0; model.nq()];
    let mut pose = |v: &[f64]| -> Isometry3<f64> {
        model.integrate(q, v, step, &mut moved).unwrap();
        model.compute(&moved, &mut data).unwrap();
        *data.tool()
    };
    let mut worst = 0.0f64;
    for i in 0..model.nv() {
        let mut v = vec![0.0; model.nv()];
        v[i] = 1.0;
        let plus = pose(&v);
        v[i] = -1.0;
        let minus = pose(&v);
        let lin = (plus.translation.vector - minus.translation.vector) / (2.0 * step);
        let ang = (plus.rotation * minus.rotation.inverse()).scaled_axis() / (2.0 * step);
        let fd = Vector6::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z);
        worst = worst.max((analytic.column(i) - fd).amax());
    }
    worst
}

#[test]
fn industrial_arms_load_with_their_joints_and_limits() {
    let iiwa = load(
        "kuka_iiwa.urdf",
        "lbr_iiwa_link_0",
        "lbr_iiwa_link_7",
        BaseKind::Fixed,
    );
    let names: Vec<String> = (1..=7).map(|i| format!("lbr_iiwa_joint_{i}")).collect();
    assert_eq!(iiwa.coordinate_names(), names.as_slice());
    assert!(iiwa.limits().position_upper.iter().all(|x| x.is_finite()));

    let ur5 = load("ur5.urdf", "world", "tool0", BaseKind::Fixed);
    assert_eq!(
        ur5.coordinate_names(),
        [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint"
        ]
    );
    // The elbow is limited to +-pi, every other joint to +-2 pi, as in the file.
    let pi = std::f64::consts::PI;
    let expected = [2.0 * pi, 2.0 * pi, pi, 2.0 * pi, 2.0 * pi, 2.0 * pi];
    for (limit, expected) in ur5.limits().position_upper.iter().zip(expected) {
        assert!((limit - expected).abs() < 1e-9, "{limit} vs {expected}");
    }
    assert!((ur5.limits().velocity[0] - 3.15).abs() < 1e-12);
    // Root link found automatically for a bare URDF.
    let bare = Robot::from_urdf_file(format!("{DATA}/ur5.urdf"), None, "tool0").unwrap();
    assert_eq!(bare.nq(), 6);
}

#[test]
fn pr2_mobile_manipulator_with_82_links() {
    let doc = UrdfDocument::read(format!("{DATA}/pr2.urdf")).unwrap();
    assert!(doc.robot.links.len() >= 80);
    assert_eq!(doc.root_link().unwrap(), "base_footprint");
    let pr2 = Robot::from_urdf(
        &doc,
        "base_footprint",
        "r_gripper_tool_frame",
        BaseKind::Omnidirectional,
    )
    .unwrap();
    assert_eq!(pr2.input_names()[..3], ["vx", "vy", "w"]);
    assert_eq!(
        pr2.coordinate_names()[3..],
        [
            "torso_lift_joint",
            "r_shoulder_pan_joint",
            "r_shoulder_lift_joint",
            "r_upper_arm_roll_joint",
            "r_elbow_flex_joint",
            "r_forearm_roll_joint",
            "r_wrist_flex_joint",
            "r_wrist_roll_joint"
        ]
    );
    let limits = pr2.limits();
    // Continuous joints have no position limits; the prismatic torso has its URDF range.
    assert!(limits.position_upper[8].is_infinite());
    assert!((limits.position_upper[3] - 0.31).abs() < 1e-9);
    // Both arms load from the same document.
    assert!(
        Robot::from_urdf(
            &doc,
            "base_footprint",
            "l_gripper_tool_frame",
            BaseKind::Unicycle
        )
        .is_ok()
    );
}

#[test]
fn unexpanded_xacro_is_a_parse_error_naming_the_file() {
    // husky.urdf as shipped still holds `$(optenv ...)` substitutions that only xacro expands.
    let err = UrdfDocument::read(format!("{DATA}/husky.urdf")).unwrap_err();
    assert!(matches!(err, KinematicsError::UrdfParse { .. }));
    let message = err.to_string();
    assert!(
        message.contains("husky.urdf") && message.contains("optenv"),
        "{message}"
    );
}

#[test]
fn gripper_mimic_joint_on_the_chain_is_refused_with_its_name() {
    let doc = UrdfDocument::read(format!("{DATA}/pr2.urdf")).unwrap();
    let mimic = doc.robot.joints.iter().find(|j| j.mimic.is_some()).unwrap();
    let err =
        Robot::from_urdf(&doc, "base_footprint", &mimic.child.link, BaseKind::Fixed).unwrap_err();
    assert!(
        matches!(err, KinematicsError::UnsupportedJoint { .. }),
        "{err}"
    );
    assert!(err.to_string().contains("mimic"), "{err}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    #[test]
    fn real_world_jacobians_match_finite_differences(seed in prop::collection::vec(-2.0..2.0f64, 12)) {
        let robots = [
            load("kuka_iiwa.urdf", "lbr_iiwa_link_0", "lbr_iiwa_link_7", BaseKind::Fixed),
            load("ur5.urdf", "world", "tool0", BaseKind::Unicycle),
            load("pr2.urdf", "base_footprint", "r_gripper_tool_frame", BaseKind::Omnidirectional),
        ];
        for robot in &robots {
            let q: Vec<f64> = seed.iter().copied().cycle().take(robot.nq()).collect();
            let error = max_fd_error(robot, &q);
            prop_assert!(error < 1e-6, "{}: Jacobian differs from finite differences by {error:e}", robot.name());
        }
    }
}

#[test]
fn urdf_limits_are_read_strictly() {
    let urdf = |limit: &str, kind: &str| {
        format!(
            r#"<robot name="r"><link name="a"/><link name="b"/>
            <joint name="j" type="{kind}"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>{limit}</joint></robot>"#
        )
    };
    let chain = |text: String| UrdfDocument::parse(&text, "r.urdf").and_then(|d| d.chain("a", "b"));
    let j = chain(urdf(
        r#"<limit lower="-1" upper="2" velocity="3" effort="1"/>"#,
        "revolute",
    ))
    .unwrap();
    assert_eq!(
        (
            j.joints[0].lower,
            j.joints[0].upper,
            j.joints[0].max_velocity
        ),
        (-1.0, 2.0, 3.0)
    );
    // An omitted <limit> means unlimited, as does a continuous joint.
    let j = chain(urdf("", "revolute")).unwrap();
    assert!(j.joints[0].lower.is_infinite() && j.joints[0].max_velocity.is_infinite());
    let j = chain(urdf(
        r#"<limit lower="-1" upper="1" velocity="2" effort="1"/>"#,
        "continuous",
    ))
    .unwrap();
    assert!(j.joints[0].upper.is_infinite());
    // A locked joint keeps its zero-width range.
    let j = chain(urdf(
        r#"<limit lower="0.5" upper="0.5" velocity="1" effort="1"/>"#,
        "prismatic",
    ))
    .unwrap();
    assert_eq!((j.joints[0].lower, j.joints[0].upper), (0.5, 0.5));
    for (limit, field) in [
        (
            r#"<limit lower="1" upper="-1" velocity="1" effort="1"/>"#,
            "limit lower",
        ),
        (
            r#"<limit lower="-1" upper="1" velocity="-2" effort="1"/>"#,
            "limit velocity",
        ),
    ] {
        let err = chain(urdf(limit, "revolute")).unwrap_err().to_string();
        assert!(
            err.contains("r.urdf") && err.contains("joint `j`") && err.contains(field),
            "{err}"
        );
    }
    let err = chain(urdf("", "revolute").replace(r#"xyz="0 0 1""#, r#"xyz="0 0 0""#))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("axis xyz") && err.contains("non-zero"),
        "{err}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// The Jacobian of a point carried by any link matches finite differences of that link's pose.
    #[test]
    fn point_jacobians_of_every_link_match_finite_differences(seed in prop::collection::vec(-2.0..2.0f64, 12), offset in prop::array::uniform3(-0.2..0.2f64)) {
        let robot = load("pr2.urdf", "base_footprint", "r_gripper_tool_frame", BaseKind::Unicycle);
        let q: Vec<f64> = seed.iter().copied().cycle().take(robot.nq()).collect();
        let local = nalgebra::Vector3::from(offset);
        let mut data = robot.new_data();
        let mut jacobian = nalgebra::Matrix6xX::zeros(robot.nv());
        let mut moved = vec![0.0; robot.nq()];
        for (index, link) in robot.chain().links.iter().enumerate() {
            robot.compute(&q, &mut data).unwrap();
            let point = robot.link_pose(&data, &q, index) * nalgebra::Point3::from(local);
            robot.point_jacobian(&data, &q, link.joint, &point.coords, &mut jacobian);
            for i in 0..robot.nv() {
                let mut displaced = |dir: f64| {
                    let mut v = vec![0.0; robot.nv()];
                    v[i] = dir;
                    robot.integrate(&q, &v, 1e-6, &mut moved).unwrap();
                    robot.compute(&moved, &mut data).unwrap();
                    (robot.link_pose(&data, &moved, index) * nalgebra::Point3::from(local)).coords
                };
                let fd = (displaced(1.0) - displaced(-1.0)) / 2e-6;
                let error = (jacobian.fixed_view::<3, 1>(0, i) - fd).amax();
                prop_assert!(error < 1e-6, "link {} input {i}: {error:e}", link.name);
            }
        }
    }
}

#[test]
fn shipped_ur5_and_panda_match_their_published_zero_poses() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots");
    let pose_at_zero = |manifest: &str| {
        let robot = Robot::from_manifest(format!("{root}/{manifest}")).unwrap();
        let mut data = robot.new_data();
        robot.compute(&vec![0.0; robot.nq()], &mut data).unwrap();
        *data.tool()
    };
    // UR5, standard DH at zero: (a2 + a3, -(d4 + d6), d1 - d5) from the arm base, mounted at (0.15, 0, 0.4).
    let ur5 = pose_at_zero("mobile-ur5/robot.toml").translation.vector;
    let expected = nalgebra::Vector3::new(
        0.15 - 0.425 - 0.39225,
        -(0.10915 + 0.0823),
        0.4 + 0.089159 - 0.09465,
    );
    assert!((ur5 - expected).amax() < 1e-9, "{ur5} vs {expected}");
    // Panda at zero: flange at (a4 - a5 + a7, 0, d1 + d3 + d5 - d_flange) = (0.088, 0, 0.926), on a 0.35 m deck.
    let panda = pose_at_zero("omni-panda/robot.toml");
    let expected = nalgebra::Vector3::new(0.088, 0.0, 0.35 + 0.333 + 0.316 + 0.384 - 0.107);
    assert!(
        (panda.translation.vector - expected).amax() < 1e-9,
        "{} vs {expected}",
        panda.translation.vector
    );
    // Flange z axis points down at zero.
    assert!((panda.rotation * nalgebra::Vector3::z() + nalgebra::Vector3::z()).norm() < 1e-9);
}

#[test]
fn collision_geometry_from_urdf_and_manifest() {
    use nullspace_kinematics::{Primitive, ShapeSource};
    // PR2: primitives are loaded for chain links; its package:// meshes are not here, so they
    // are skipped with warnings (tests/meshes.rs).
    let pr2 = load(
        "pr2.urdf",
        "base_footprint",
        "r_gripper_tool_frame",
        BaseKind::Omnidirectional,
    );
    let links = &pr2.chain().links;
    assert!(
        pr2.collision_shapes()
            .iter()
            .all(|s| s.source == ShapeSource::Urdf && s.link < links.len())
    );
    // AKASHA's manifest footprint replaces base_link's URDF cylinder; arm cylinders stay.
    let akasha = Robot::from_manifest(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../robots/akasha/robot.toml"
    ))
    .unwrap();
    let footprint = akasha.footprint().expect("footprint");
    assert_eq!(footprint.link, 0);
    assert_eq!(
        footprint.primitive,
        Primitive::Cylinder {
            radius: 0.2,
            length: 0.2
        }
    );
    assert!(
        (footprint.origin.translation.z - 0.1).abs() < 1e-12,
        "stands on the floor"
    );
    assert_eq!(
        akasha
            .collision_shapes()
            .iter()
            .filter(|s| s.link == 0)
            .count(),
        1
    );
    let arm: Vec<_> = akasha
        .collision_shapes()
        .iter()
        .filter(|s| s.source == ShapeSource::Urdf)
        .collect();
    assert_eq!(arm.len(), 3, "turret, upper arm, forearm");
    assert!(
        arm.iter()
            .all(|s| matches!(s.primitive, Primitive::Cylinder { .. }))
    );

    // Capsules from a manifest: attached to the named link, spanning its two points.
    let dir = std::env::temp_dir().join(format!("nullspace-capsule-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../robots/akasha/akasha.urdf"
        ),
        dir.join("akasha.urdf"),
    )
    .unwrap();
    let manifest = |capsule_link: &str| {
        format!(
            "urdf = \"akasha.urdf\"\ntip_link = \"tool\"\n[base]\nkind = \"unicycle\"\nlink = \"base_link\"\n[[collision.capsules]]\nlink = \"{capsule_link}\"\nfrom = [0, 0, 0]\nto = [0.2, 0, 0]\nradius = 0.03\n"
        )
    };
    std::fs::write(dir.join("robot.toml"), manifest("forearm")).unwrap();
    let robot = Robot::from_manifest(dir.join("robot.toml")).unwrap();
    let capsule = robot
        .collision_shapes()
        .iter()
        .find(|s| s.source == ShapeSource::ManifestCapsule)
        .unwrap();
    assert_eq!(robot.chain().links[capsule.link].name, "forearm");
    assert_eq!(
        capsule.primitive,
        Primitive::Capsule {
            radius: 0.03,
            length: 0.2
        }
    );
    assert!(
        (capsule.origin.translation.vector - nalgebra::Vector3::new(0.1, 0.0, 0.0)).norm() < 1e-12
    );
    assert!(
        (capsule.origin.rotation * nalgebra::Vector3::z() - nalgebra::Vector3::x()).norm() < 1e-12
    );
    std::fs::write(dir.join("robot.toml"), manifest("gripper")).unwrap();
    let err = Robot::from_manifest(dir.join("robot.toml"))
        .unwrap_err()
        .to_string();
    assert!(err.contains("gripper") && err.contains("capsule"), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
