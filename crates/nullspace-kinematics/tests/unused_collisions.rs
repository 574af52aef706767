//! Every URDF collision shape is used or listed with why: a palm and a column fixed to the
//! tree off the tip's path are the tree's (their poses are known); a finger below a joint the
//! model does not have is listed as off the chain, naming the joint; a base mesh on a child of
//! the base link that the manifest's footprint covers is replaced by it (and listed), while a
//! shape above the footprint stays.

use nullspace_kinematics::{KinematicModel, Robot, ShapeSource, UnusedReason};

const URDF: &str = r#"<robot name="r">
  <link name="base_footprint"/>
  <link name="base_link"><collision><origin xyz="0 0 0.15"/><geometry><box size="0.5 0.5 0.3"/></geometry></collision></link>
  <link name="column_link"><collision><origin xyz="0 0 0.7"/><geometry><box size="0.2 0.2 0.6"/></geometry></collision></link>
  <link name="arm_link"><collision><geometry><box size="0.1 0.1 0.4"/></geometry></collision></link>
  <link name="palm_link"><collision><geometry><box size="0.08 0.08 0.05"/></geometry></collision></link>
  <link name="finger_link"><collision><geometry><box size="0.02 0.02 0.06"/></geometry></collision></link>
  <joint name="base_joint" type="fixed"><parent link="base_footprint"/><child link="base_link"/></joint>
  <joint name="column_joint" type="fixed"><parent link="base_link"/><child link="column_link"/></joint>
  <joint name="arm_joint" type="revolute"><parent link="column_link"/><child link="arm_link"/>
    <origin xyz="0 0 1.0"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="palm_joint" type="fixed"><parent link="arm_link"/><child link="palm_link"/><origin xyz="0 0 0.25"/></joint>
  <joint name="finger_joint" type="prismatic"><parent link="palm_link"/><child link="finger_link"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.04" velocity="0.1" effort="1"/></joint>
</robot>"#;

#[test]
fn every_collision_shape_is_used_or_listed_with_why() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("r.urdf"), URDF).unwrap();
    std::fs::write(
        dir.path().join("robot.toml"),
        r#"name = "r"
urdf = "r.urdf"
tip_link = "arm_link"

[base]
kind = "unicycle"
link = "base_footprint"

[collision]
footprint = { radius = 0.35, height = 0.3 }
"#,
    )
    .unwrap();
    let robot = Robot::from_manifest(dir.path().join("robot.toml")).unwrap();
    let on = |link: &str| {
        robot
            .collision_shapes()
            .iter()
            .filter(|s| robot.link_names()[s.link] == link)
            .count()
    };
    // The footprint, the column above it, the arm and the palm fixed to it.
    assert_eq!(
        robot.collision_shapes().len(),
        4,
        "{:?}",
        robot.collision_shapes()
    );
    assert_eq!(
        (on("column_link"), on("arm_link"), on("palm_link")),
        (1, 1, 1)
    );
    assert_eq!(on("base_link"), 0);
    assert!(
        robot
            .collision_shapes()
            .iter()
            .any(|s| s.source == ShapeSource::Footprint)
    );
    // The palm moves with the arm: 0.25 m above the arm joint.
    let q = vec![0.0; robot.nq()];
    let mut data = robot.new_data();
    robot.compute(&q, &mut data).unwrap();
    let palm = robot.link_index("palm_link").unwrap();
    let pose = KinematicModel::link_pose(&robot, &data, &q, palm).unwrap();
    assert!((pose.translation.z - 1.25).abs() < 1e-12, "{pose}");
    let unused = robot.unused_collisions();
    assert_eq!(unused.len(), 2, "{unused:?}");
    let finger = unused.iter().find(|u| u.link == "finger_link").unwrap();
    assert_eq!(
        finger.reason,
        UnusedReason::OffChain {
            joint: Some("finger_joint".into())
        }
    );
    assert!(finger.reason.to_string().contains("`finger_joint`"));
    let base = unused.iter().find(|u| u.link == "base_link").unwrap();
    assert_eq!(
        (base.shapes, &base.reason),
        (1, &UnusedReason::ReplacedByFootprint)
    );
}
