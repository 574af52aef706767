//! `generate_srdf` classifies pairs as MoveIt's setup assistant does: a link hanging into the
//! base at the default configuration is `Default`, links one joint apart `Adjacent`, a pair
//! that never meets `Never`, and a pair that meets in some samples is left to check.

use nullspace_kinematics::{BaseKind, MeshOptions, Robot, UrdfDocument};
use nullspace_objectives::{DisableReason, generate_srdf};

const URDF: &str = r#"<robot name="r">
  <link name="base"><collision><geometry><box size="0.4 0.4 0.2"/></geometry></collision></link>
  <link name="turret"><collision><geometry><cylinder radius="0.05" length="0.1"/></geometry></collision></link>
  <link name="boom"><collision><origin xyz="0 0 -0.35"/><geometry><box size="0.05 0.05 0.6"/></geometry></collision></link>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="far"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="turret"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j2" type="revolute"><parent link="turret"/><child link="boom"/><origin xyz="0 0 0.3"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j3" type="revolute"><parent link="boom"/><child link="tip"/><origin xyz="0.3 0 -0.6"/>
    <axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  <joint name="j4" type="prismatic"><parent link="base"/><child link="far"/><origin xyz="3 0 0"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.5" velocity="1" effort="1"/></joint>
</robot>"#;

#[test]
fn pairs_are_classified_as_moveit_does() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("r.urdf");
    std::fs::write(&path, URDF).unwrap();
    let doc = UrdfDocument::read(&path).unwrap();
    let robot = Robot::from_urdf_tips_with(
        &doc,
        "base",
        &["tip", "far"],
        BaseKind::Fixed,
        &MeshOptions::default(),
    )
    .unwrap();
    let srdf = generate_srdf(&robot, 3000, 11).unwrap();
    let reason = |a: &str, b: &str| {
        let mut links = [a.to_string(), b.to_string()];
        links.sort();
        srdf.disabled
            .iter()
            .find(|p| p.links == links)
            .map(|p| p.reason)
    };
    assert_eq!(reason("base", "turret"), Some(DisableReason::Adjacent));
    assert_eq!(reason("turret", "boom"), Some(DisableReason::Adjacent));
    // The boom hangs down into the base at q = 0.
    assert_eq!(reason("base", "boom"), Some(DisableReason::Default));
    // Three metres away, whatever the joints do.
    assert_eq!(reason("far", "boom"), Some(DisableReason::Never));
    assert_eq!(reason("far", "tip"), Some(DisableReason::Never));
    // The tip swings through the base in some configurations, not in most: checked.
    assert!(
        srdf.checked
            .contains(&["base".to_string(), "tip".to_string()]),
        "{srdf:?}"
    );
    let xml = srdf.to_xml("r", "r.urdf");
    assert!(
        xml.contains(r#"<disable_collisions link1="base" link2="boom" reason="Default"/>"#),
        "{xml}"
    );
}
