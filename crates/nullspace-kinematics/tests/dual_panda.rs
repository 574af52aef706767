//! `robots/dual-panda`: both arms of the shipped URDF against an independent forward kinematics
//! written here from Franka's published modified-DH (Craig) parameters, composed with the
//! shoulder mounts of `robots/dual-panda/README.md`; and the two arms as mirror images.

use nalgebra::{Isometry3, Matrix3, Matrix4, Vector3};
use nullspace_kinematics::{BaseKind, KinematicModel, Robot, UrdfDocument};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/dual-panda");

/// Franka's modified-DH table for the Panda, rows (a, d, alpha), joints 1..7.
const DH: [(f64, f64, f64); 7] = [
    (0.0, 0.333, 0.0),
    (0.0, 0.0, -FRAC_PI_2),
    (0.0, 0.316, FRAC_PI_2),
    (0.0825, 0.0, FRAC_PI_2),
    (-0.0825, 0.384, -FRAC_PI_2),
    (0.0, 0.0, FRAC_PI_2),
    (0.088, 0.0, FRAC_PI_2),
];
/// Flange: d = 0.107 m past joint 7's frame.
const FLANGE: f64 = 0.107;
/// Franka Hand: its frame is turned -pi/4 about the flange's z; the TCP is 0.1034 m along z.
const HAND_YAW: f64 = -FRAC_PI_4;
const TCP: f64 = 0.1034;
/// Franka's published joint limits: lower, upper (rad), velocity (rad/s).
const LOWER: [f64; 7] = [
    -2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973,
];
const UPPER: [f64; 7] = [2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973];
const VELOCITY: [f64; 7] = [2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61];

fn rot_x(a: f64) -> Matrix4<f64> {
    let (s, c) = a.sin_cos();
    Matrix4::new(
        1.0, 0.0, 0.0, 0.0, 0.0, c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}

fn rot_z(a: f64) -> Matrix4<f64> {
    let (s, c) = a.sin_cos();
    Matrix4::new(
        c, -s, 0.0, 0.0, s, c, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0,
    )
}

fn trans(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    let mut t = Matrix4::identity();
    t[(0, 3)] = x;
    t[(1, 3)] = y;
    t[(2, 3)] = z;
    t
}

/// Craig's modified DH: `Rx(alpha) Tx(a) Rz(theta) Tz(d)`.
fn mdh(a: f64, d: f64, alpha: f64, theta: f64) -> Matrix4<f64> {
    rot_x(alpha) * trans(a, 0.0, 0.0) * rot_z(theta) * trans(0.0, 0.0, d)
}

/// The arm's link0 in base_link: on the shoulder at y = +-0.25 m, 0.95 m up, its z axis tilted
/// 45 degrees outwards (about the base's x axis) from vertical.
fn mount(left: bool) -> Matrix4<f64> {
    let side = if left { 1.0 } else { -1.0 };
    trans(0.0, side * 0.25, 0.95) * rot_x(-side * FRAC_PI_4)
}

/// World pose of one TCP at `q = [x, y, psi, q1..q7]`, from the DH table alone.
fn dh_tcp(left: bool, q: &[f64]) -> Matrix4<f64> {
    let mut t = trans(q[0], q[1], 0.0) * rot_z(q[2]) * mount(left);
    for (&(a, d, alpha), &theta) in DH.iter().zip(&q[3..]) {
        t *= mdh(a, d, alpha, theta);
    }
    t * trans(0.0, 0.0, FLANGE) * rot_z(HAND_YAW) * trans(0.0, 0.0, TCP)
}

fn tcp(robot: &Robot, q: &[f64]) -> Isometry3<f64> {
    let mut data = robot.new_data();
    robot.compute(q, &mut data).unwrap();
    *data.tool()
}

fn max_difference(robot: &Isometry3<f64>, dh: &Matrix4<f64>) -> f64 {
    (robot.to_homogeneous() - dh).amax()
}

/// The two arms as single chains from the URDF (the manifest makes them one two-tip model,
/// checked against these in `the_manifest_model_is_both_arms`).
fn arms() -> (Robot, Robot) {
    let doc = UrdfDocument::read(format!("{DIR}/dual_panda.urdf")).unwrap();
    let arm = |tip| Robot::from_urdf(&doc, "base_link", tip, BaseKind::Omnidirectional).unwrap();
    (arm("left_tcp"), arm("right_tcp"))
}

/// SplitMix64, so that the samples are the same on every run without a dev-dependency.
struct Samples(u64);

impl Samples {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn between(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }

    /// A base pose within 2 m and any heading, and arm joints within Franka's limits.
    fn configuration(&mut self) -> Vec<f64> {
        let mut q = vec![
            self.between(-2.0, 2.0),
            self.between(-2.0, 2.0),
            self.between(-std::f64::consts::PI, std::f64::consts::PI),
        ];
        q.extend((0..7).map(|i| self.between(LOWER[i], UPPER[i])));
        q
    }
}

/// The mirrored configuration: the joints whose axes lie in the arm's plane of symmetry at zero
/// (1, 3, 5, 7) turn the other way, those across it (2, 4, 6) keep their angle; the base is
/// mirrored in its xz plane (y and psi change sign).
fn mirrored(q: &[f64]) -> Vec<f64> {
    let sign = [1.0, -1.0, -1.0, -1.0, 1.0, -1.0, 1.0, -1.0, 1.0, -1.0];
    q.iter().zip(sign).map(|(v, s)| v * s).collect()
}

#[test]
fn both_chains_have_frankas_joints_and_limits() {
    let (left, right) = arms();
    for (robot, side) in [(&left, "left"), (&right, "right")] {
        let mut names = vec!["x".to_string(), "y".into(), "psi".into()];
        names.extend((1..=7).map(|i| format!("{side}_joint{i}")));
        assert_eq!(robot.coordinate_names(), names.as_slice());
        assert_eq!(robot.nq(), 10);
        let limits = robot.limits();
        for i in 0..7 {
            assert_eq!(
                limits.position_lower[3 + i],
                LOWER[i],
                "{side} joint {}",
                i + 1
            );
            assert_eq!(
                limits.position_upper[3 + i],
                UPPER[i],
                "{side} joint {}",
                i + 1
            );
            assert_eq!(
                limits.velocity[3 + i],
                VELOCITY[i],
                "{side} joint {}",
                i + 1
            );
        }
    }
    // The manifest's platform limits (ours).
    let both = Robot::from_manifest(format!("{DIR}/robot.toml")).unwrap();
    assert_eq!(both.limits().velocity[0], 0.6);
    assert_eq!(both.limits().velocity[2], 1.0);
    let _ = right;
}

#[test]
fn the_manifest_model_is_both_arms() {
    let (left, right) = arms();
    let both = Robot::from_manifest(format!("{DIR}/robot.toml")).unwrap();
    assert_eq!(both.nq(), 17);
    assert_eq!(both.tip_links(), ["left_tcp", "right_tcp"]);
    let mut samples = Samples(7);
    for _ in 0..20 {
        let q: Vec<f64> = (0..17).map(|_| samples.next() * 2.0 - 1.0).collect();
        let mut data = both.new_data();
        both.compute(&q, &mut data).unwrap();
        let q_left: Vec<f64> = q[..10].to_vec();
        let q_right: Vec<f64> = q[..3].iter().chain(&q[10..]).copied().collect();
        for (arm, q_arm, tip) in [
            (&left, &q_left, "left_tcp"),
            (&right, &q_right, "right_tcp"),
        ] {
            let link = KinematicModel::link_index(&both, tip).unwrap();
            let pose = KinematicModel::link_pose(&both, &data, &q, link).unwrap();
            let single = tcp(arm, q_arm);
            assert!(
                (pose.to_homogeneous() - single.to_homogeneous()).amax() < 1e-12,
                "{tip}"
            );
        }
    }
}

#[test]
fn both_arms_match_frankas_modified_dh_at_zero_and_random_configurations() {
    let (left, right) = arms();
    // At zero, each arm stands along its link0 z axis: the flange at (a4 + a5 + a7, 0,
    // d1 + d3 + d5 - flange) = (0.088, 0, 0.926) in link0, pointing back down the arm, and the
    // TCP 0.1034 m beyond it.
    for (robot, is_left) in [(&left, true), (&right, false)] {
        let zero = vec![0.0; 10];
        let pose = tcp(robot, &zero);
        let expected = dh_tcp(is_left, &zero);
        assert!(max_difference(&pose, &expected) < 1e-9, "{}", robot.name());
        let along = 0.333 + 0.316 + 0.384 - FLANGE - TCP;
        let in_link0 = mount(is_left).try_inverse().unwrap() * pose.translation.vector.push(1.0);
        assert!(
            (in_link0.xyz() - Vector3::new(0.0825 - 0.0825 + 0.088, 0.0, along)).amax() < 1e-9,
            "{in_link0}"
        );
    }
    let mut samples = Samples(20_261_216);
    for _ in 0..50 {
        let q = samples.configuration();
        for (robot, is_left) in [(&left, true), (&right, false)] {
            let error = max_difference(&tcp(robot, &q), &dh_tcp(is_left, &q));
            assert!(error < 1e-9, "{} at {q:?}: {error:e}", robot.name());
        }
    }
}

#[test]
fn the_right_arm_is_the_left_mirrored_in_the_base_xz_plane() {
    let (left, right) = arms();
    let mirror = Matrix3::from_diagonal(&Vector3::new(1.0, -1.0, 1.0));
    // Mirrored configurations put the right TCP at the mirror image of the left one. Its frame
    // is the mirrored frame up to one constant reflection in the TCP frame (the mirror of a
    // right-handed frame is left-handed), the same at every configuration.
    let flip = |q: &[f64]| {
        let l = tcp(&left, q);
        let r = tcp(&right, &mirrored(q));
        let position = (r.translation.vector - mirror * l.translation.vector).amax();
        let flip = r.rotation.to_rotation_matrix().matrix().transpose()
            * mirror
            * l.rotation.to_rotation_matrix().matrix();
        (position, flip)
    };
    let (position, at_zero) = flip(&[0.0; 10]);
    assert!(position < 1e-12);
    assert!((at_zero * at_zero.transpose() - Matrix3::identity()).amax() < 1e-12);
    assert!((at_zero.determinant() + 1.0).abs() < 1e-12);
    let mut samples = Samples(7);
    for _ in 0..50 {
        let q = samples.configuration();
        let (position, flip) = flip(&q);
        assert!(position < 1e-9, "at {q:?}: {position:e}");
        assert!(
            (flip - at_zero).amax() < 1e-9,
            "at {q:?}: {flip} vs {at_zero}"
        );
    }
}

#[test]
fn the_grippers_meet_at_a_box_in_front() {
    // The README's grasp: the left TCP at (0.55, 0.15, 1.0) m, its z axis towards -y and its x
    // axis down; the mirrored configuration puts the right TCP at (0.55, -0.15, 1.0) facing it,
    // 0.3 m apart: a 0.3 m box held between the two hands, every joint 0.9 rad or more inside its range.
    let (left, right) = arms();
    let grasp = [
        0.0, 0.0, 0.0, 0.282, 0.838, -0.319, -1.973, -0.993, 2.469, 0.165,
    ];
    for i in 0..7 {
        assert!(LOWER[i] + 0.9 < grasp[3 + i] && grasp[3 + i] < UPPER[i] - 0.9);
    }
    let l = tcp(&left, &grasp);
    let r = tcp(&right, &mirrored(&grasp));
    assert!((l.translation.vector - Vector3::new(0.55, 0.15, 1.0)).amax() < 2e-3);
    assert!((r.translation.vector - Vector3::new(0.55, -0.15, 1.0)).amax() < 2e-3);
    let (lz, rz) = (l.rotation * Vector3::z(), r.rotation * Vector3::z());
    assert!(lz.dot(&-Vector3::y()) > 0.999 && rz.dot(&Vector3::y()) > 0.999);
    assert!((l.rotation * Vector3::x()).dot(&-Vector3::z()) > 0.999);
}

/// Choosing the other arm's flange as the tool (`inspect --tip right_tcp`) keeps the
/// manifest's coordinates and their order: the same `q` is the same robot pose, and the tool is
/// the right flange where the default robot has it.
#[test]
fn another_tip_keeps_the_manifests_coordinates() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../robots/dual-panda/robot.toml"
    );
    let default = Robot::from_manifest(path).unwrap();
    let right = Robot::from_manifest_with(path, None, Some("right_tcp")).unwrap();
    assert_eq!(default.coordinate_names(), right.coordinate_names());
    assert_eq!(right.tip_links()[0], "right_tcp");
    let q: Vec<f64> = (0..default.nq()).map(|i| 0.1 * i as f64 - 0.7).collect();
    let (mut a, mut b) = (default.new_data(), right.new_data());
    default.compute(&q, &mut a).unwrap();
    right.compute(&q, &mut b).unwrap();
    let link = default.link_index("right_tcp").unwrap();
    let expected = KinematicModel::link_pose(&default, &a, &q, link).unwrap();
    let tool = b.tool();
    assert!((tool.translation.vector - expected.translation.vector).norm() < 1e-12);
    assert!(tool.rotation.angle_to(&expected.rotation) < 1e-12);
}
