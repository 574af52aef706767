//! Self-collision on a small mobile robot: which body pairs are kept (tree, SRDF, manifest),
//! the errors of a bad SRDF or an unknown link, the Jacobian of the distance between two moving
//! bodies against finite differences, and the repulsion and damper that read it.

mod support;

use std::path::PathBuf;

use nalgebra::{DMatrix, DVector, Matrix6xX};
use nullspace_kinematics::{Configuration, KinematicModel, KinematicsError, PairExclusion, Robot};
use nullspace_objectives::{
    CollisionData, CollisionModel, Distances, Limit, SelfCollisionDamper, SelfRepulsion,
};
use proptest::prelude::*;
use support::{evaluate, with_context};

/// A unicycle base (box) carrying a yaw joint `j1` (capsule, plus a cover sphere on a fixed
/// child), two pitch joints `j2`, `j3` (capsules) and a tool ball fixed to the last link.
/// Rounded shapes, so that every distance is smooth away from contact.
const URDF: &str = r#"<robot name="folding">
  <link name="base"><collision><origin xyz="0 0 0.15"/><geometry><box size="0.5 0.4 0.3"/></geometry></collision></link>
  <link name="l1"><collision><origin xyz="0 0 0.1"/><geometry><capsule radius="0.04" length="0.2"/></geometry></collision></link>
  <link name="l1_cover"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="l2"><collision><origin xyz="0 0 0.15"/><geometry><capsule radius="0.03" length="0.3"/></geometry></collision></link>
  <link name="l3"><collision><origin xyz="0 0 0.15"/><geometry><capsule radius="0.03" length="0.3"/></geometry></collision></link>
  <link name="tool"><collision><geometry><sphere radius="0.04"/></geometry></collision></link>
  <link name="camera"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0.15 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="cover" type="fixed"><parent link="l1"/><child link="l1_cover"/><origin xyz="0 0 0.2"/></joint>
  <joint name="j2" type="revolute"><parent link="l1_cover"/><child link="l2"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l3"/><child link="tool"/><origin xyz="0 0 0.34"/></joint>
  <joint name="camera_joint" type="fixed"><parent link="base"/><child link="camera"/></joint>
</robot>"#;

/// Writes the URDF, `srdf` (when given) and a manifest with `collision` lines into a folder.
fn robot_files(collision: &str, srdf: Option<&str>) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("folding.urdf"), URDF).unwrap();
    if let Some(srdf) = srdf {
        std::fs::write(dir.path().join("folding.srdf"), srdf).unwrap();
    }
    let manifest = dir.path().join("robot.toml");
    let text = format!(
        "urdf = \"folding.urdf\"\ntip_link = \"tool\"\n[base]\nkind = \"unicycle\"\n[collision]\n{collision}\n"
    );
    std::fs::write(&manifest, text).unwrap();
    (dir, manifest)
}

fn load(collision: &str, srdf: Option<&str>) -> Result<Robot, KinematicsError> {
    let (_dir, manifest) = robot_files(collision, srdf);
    Robot::from_manifest(&manifest)
}

/// The kept pairs by link names.
fn kept(robot: &Robot) -> Vec<(String, String)> {
    let model = CollisionModel::new(robot, Vec::new()).unwrap();
    let name = |body: usize| robot.link_names()[model.bodies()[body].link].clone();
    let pairs = model.self_pairs().pairs();
    pairs.iter().map(|p| (name(p.a), name(p.b))).collect()
}

fn pair(a: &str, b: &str) -> (String, String) {
    (a.to_string(), b.to_string())
}

const SRDF: &str = r#"<?xml version="1.0"?>
<robot name="folding">
  <group name="arm"><chain base_link="base" tip_link="tool"/></group>
  <disable_collisions link1="base" link2="l1" reason="Adjacent"/>
  <disable_collisions link1="l1" link2="l3" reason="Never"/>
  <disable_collisions link1="camera" link2="l3" reason="Never"/>
</robot>"#;

#[test]
fn pairs_skip_rigid_groups_and_adjacent_links_and_listed_pairs() {
    // Off unless the manifest turns it on.
    let off = load("", None).unwrap();
    assert!(off.self_collision().is_none());
    assert!(kept(&off).is_empty());

    // Six bodies, 15 pairs: l1 and its cover are one rigid group, as are l3 and the tool;
    // base-l1 (through j1), l1/cover-l2 (j2) and l2-l3/tool (j3) are adjacent.
    let on = load("self_collision = true", None).unwrap();
    let model = CollisionModel::new(&on, Vec::new()).unwrap();
    let pairs = model.self_pairs();
    assert_eq!(pairs.excluded(PairExclusion::SameGroup), 2);
    assert_eq!(pairs.excluded(PairExclusion::Adjacent), 6);
    let tree_only = vec![
        pair("base", "l2"),
        pair("base", "l3"),
        pair("base", "tool"),
        pair("l1", "l3"),
        pair("l1", "tool"),
        pair("l1_cover", "l3"),
        pair("l1_cover", "tool"),
    ];
    assert_eq!(kept(&on), tree_only);

    // The SRDF drops l1-l3 (base-l1 is adjacent anyway; the camera has no bodies).
    let (_dir, manifest) = robot_files("srdf = \"folding.srdf\"", Some(SRDF));
    let srdf = Robot::from_manifest(&manifest).unwrap();
    let model = CollisionModel::new(&srdf, Vec::new()).unwrap();
    assert_eq!(model.self_pairs().excluded(PairExclusion::Srdf), 1);
    assert_eq!(model.self_pairs().excluded(PairExclusion::Adjacent), 6);
    let mut expected = tree_only.clone();
    expected.retain(|p| *p != pair("l1", "l3"));
    assert_eq!(kept(&srdf), expected);

    // The manifest's list, on top of the SRDF, drops two more (either order of names).
    let both =
        "srdf = \"folding.srdf\"\nself_exclude = [[\"tool\", \"base\"], [\"l1_cover\", \"l3\"]]";
    let (_dir, manifest) = robot_files(both, Some(SRDF));
    let listed = Robot::from_manifest(&manifest).unwrap();
    let model = CollisionModel::new(&listed, Vec::new()).unwrap();
    assert_eq!(model.self_pairs().excluded(PairExclusion::Manifest), 2);
    expected.retain(|p| *p != pair("base", "tool") && *p != pair("l1_cover", "l3"));
    assert_eq!(kept(&listed), expected);

    // An explicit `self_collision = false` wins over an SRDF.
    let (_dir, manifest) = robot_files(
        "srdf = \"folding.srdf\"\nself_collision = false",
        Some(SRDF),
    );
    assert!(
        Robot::from_manifest(&manifest)
            .unwrap()
            .self_collision()
            .is_none()
    );
}

fn message(result: Result<Robot, KinematicsError>) -> String {
    match result {
        Ok(_) => panic!("expected an error"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_bad_srdf_or_an_unknown_link_names_the_file_the_entry_and_the_link() {
    let srdf = "srdf = \"folding.srdf\"";
    let broken = message(load(
        srdf,
        Some("<robot>\n  <disable_collisions link1=\"a\"\n</robot>"),
    ));
    assert!(
        broken.contains("cannot parse SRDF") && broken.contains("folding.srdf"),
        "{broken}"
    );
    assert!(broken.contains("line 3"), "{broken}");

    let not_robot = message(load(srdf, Some("<launch/>")));
    assert!(not_robot.contains("`<launch>`"), "{not_robot}");

    let missing = message(load(
        srdf,
        Some("<robot>\n<disable_collisions link1=\"l1\"/></robot>"),
    ));
    assert!(
        missing.contains("line 2") && missing.contains("`link2`"),
        "{missing}"
    );

    let typo =
        "<robot>\n\n  <disable_collisions link1=\"l1\" link2=\"l33\" reason=\"Never\"/>\n</robot>";
    let unknown = message(load(srdf, Some(typo)));
    assert!(unknown.contains("folding.srdf"), "{unknown}");
    assert!(
        unknown.contains("line 3: <disable_collisions link2>"),
        "{unknown}"
    );
    assert!(
        unknown.contains("`l33`") && unknown.contains("did you mean `l3`"),
        "{unknown}"
    );

    let listed = message(load(
        "self_exclude = [[\"l1\", \"l3\"], [\"base\", \"nope\"]]",
        None,
    ));
    assert!(listed.contains("robot.toml"), "{listed}");
    assert!(
        listed.contains("collision.self_exclude[1][1]") && listed.contains("`nope`"),
        "{listed}"
    );

    let absent = message(load("srdf = \"missing.srdf\"", None));
    assert!(absent.contains("missing.srdf"), "{absent}");
}

fn folding() -> Robot {
    load("self_collision = true", None).unwrap()
}

/// Distance of every kept pair at `q` (reach 100 m: every pair is there).
fn distances(robot: &Robot, model: &CollisionModel, q: &[f64]) -> Vec<f64> {
    let mut data = robot.new_data();
    let config = Configuration::compute(robot, q, &mut data).unwrap();
    let mut collision = CollisionData::new(model, 100.0);
    collision.update(model, &config);
    let mut d = vec![f64::NAN; model.self_pairs().pairs().len()];
    for p in collision.self_proximities() {
        d[p.pair] = p.distance;
    }
    d
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// `-n^T (J_a - J_b)` is the derivative of the distance along every input, though both
    /// bodies move (base inputs included).
    #[test]
    fn distance_jacobian_matches_finite_differences(
        base in prop::array::uniform3(-1.0..1.0f64),
        arm in prop::array::uniform3(-2.5..2.5f64),
    ) {
        let robot = folding();
        let model = CollisionModel::new(&robot, Vec::new()).unwrap();
        let q = [base[0], base[1], base[2], arm[0], arm[1], arm[2]];
        let d0 = distances(&robot, &model, &q);
        let mut data = robot.new_data();
        let config = Configuration::compute(&robot, &q, &mut data).unwrap();
        let mut collision = CollisionData::new(&model, 100.0);
        collision.update(&model, &config);
        let view = collision.view(&model);
        let mut jacobians = [Matrix6xX::zeros(robot.nv()), Matrix6xX::zeros(robot.nv())];
        let h = 1e-6;
        for p in view.self_proximities {
            // Far from contact, where the closest points move smoothly.
            prop_assume!(p.distance > 0.02);
            let mut rates = vec![0.0; robot.nv()];
            view.self_approach_rates(&config, p, &mut jacobians, |i, r| rates[i] = r);
            for (i, rate) in rates.iter().enumerate() {
                let mut v = vec![0.0; robot.nv()];
                v[i] = 1.0;
                let (mut plus, mut minus) = (vec![0.0; 6], vec![0.0; 6]);
                robot.integrate(&q, &v, h, &mut plus).unwrap();
                robot.integrate(&q, &v, -h, &mut minus).unwrap();
                let fd = (distances(&robot, &model, &plus)[p.pair] - distances(&robot, &model, &minus)[p.pair]) / (2.0 * h);
                prop_assert!((fd + rate).abs() < 1e-4 * (1.0 + fd.abs()), "pair {} input {i}: finite differences {fd}, -rate {}", p.pair, -rate);
            }
            prop_assert!((d0[p.pair] - p.distance).abs() < 1e-12);
        }
    }
}

/// The arm folded back over the base, the tool near the box.
const FOLDED: [f64; 6] = [0.0, 0.0, 0.0, 0.0, -1.2, -1.3];

#[test]
fn repulsion_opens_the_closest_pair_and_the_damper_bounds_its_approach() {
    let robot = folding();
    let model = CollisionModel::new(&robot, Vec::new()).unwrap();
    let d = distances(&robot, &model, &FOLDED);
    let closest = d.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        closest > 0.0 && closest < 0.15,
        "folded pose: closest pair at {closest}"
    );
    let distances_cfg = Distances {
        influence: 0.2,
        safety: 0.01,
    };
    let mut repulsion = SelfRepulsion::new(&model, distances_cfg, 1.0).unwrap();
    let v0 = evaluate(&mut repulsion, &robot, &FOLDED, 3, Some(&model));
    assert!(v0.amax() > 0.0);
    let mut moved = vec![0.0; 6];
    robot
        .integrate(&FOLDED, v0.as_slice(), 1e-3, &mut moved)
        .unwrap();
    let after = distances(&robot, &model, &moved);
    let opened = after.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(opened > closest, "closest pair {closest} -> {opened}");

    // One row per kept pair, then the pool of manifold corners; the rows of pairs within
    // reach bound their approach rate.
    let mut damper = SelfCollisionDamper::new(&model, distances_cfg, 0.5).unwrap();
    let n = damper.rows();
    assert_eq!(
        n,
        model.self_pairs().pairs().len() + nullspace_objectives::SELF_DAMPER_MANIFOLD_ROWS
    );
    let (mut g, mut h) = (DMatrix::zeros(n, robot.nv()), DVector::zeros(n));
    let previous = DVector::zeros(robot.nv());
    with_context(&robot, &FOLDED, 3, &previous, Some(&model), |ctx| {
        damper.write_rows(ctx, &mut g, &mut h).unwrap()
    });
    for (k, &dk) in d.iter().enumerate() {
        if dk < distances_cfg.influence {
            let expected = 0.5 * (dk - 0.01) / (0.2 - 0.01);
            assert!((h[k] - expected).abs() < 1e-12, "row {k}");
            assert!(g.row(k).amax() > 0.0, "row {k} is active");
        } else {
            assert_eq!((h[k], g.row(k).amax()), (1.0, 0.0), "row {k} is inactive");
        }
    }
    // Moving along the repulsion opens the closest pair: its row's approach rate is negative.
    let k = d.iter().position(|&dk| dk == closest).unwrap();
    assert!((g.row(k) * &v0)[0] < 0.0);
}

#[test]
fn self_objectives_need_self_collision_pairs() {
    let robot = load("", None).unwrap();
    let model = CollisionModel::new(&robot, Vec::new()).unwrap();
    assert!(model.self_pairs().pairs().is_empty());
    let evaluate = |_: &str| -> Result<f64, String> { Err("no expressions".into()) };
    let ctx = nullspace_objectives::BuildContext {
        robot: &robot,
        collision: Some(&model),
        constant: &evaluate,
    };
    let config: nullspace_objectives::SelfRepulsionConfig =
        toml::from_str("influence_distance = 0.1").unwrap();
    let Err(e) = nullspace_objectives::ObjectiveConfig::build(&config, &ctx) else {
        panic!("built a self-repulsion without pairs");
    };
    assert!(e.to_string().contains("turn self-collision on"), "{e}");
}
