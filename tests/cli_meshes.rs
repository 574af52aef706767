//! Mesh collision shapes through the command line: `check` lists every collision body, a
//! `package://` mesh is found through ROS_PACKAGE_PATH (set for the child process only, so the
//! tests stay parallel-safe), a missing one is a warning on standard error, or with
//! `strict_geometry` an error.

mod support;

use std::path::Path;
use std::process::{Command, Output};

use support::{ROOT, nullspace};

#[test]
fn check_lists_the_tiago_like_bodies_with_their_meshes() {
    let out = nullspace(&["check", "robots/tiago-like/robot.toml"]);
    assert!(out.contains("collision bodies (9):"), "{out}");
    let hulls: Vec<&str> = out.lines().filter(|l| l.contains("mesh hull")).collect();
    assert_eq!(hulls.len(), 7, "{out}");
    for (link, file) in [
        ("torso_lift_link", "meshes/torso_lift.stl"),
        ("arm_1_link", "meshes/shoulder.dae"),
        ("arm_3_link", "meshes/upper_arm.obj"),
        ("arm_5_link", "meshes/forearm.dae"),
    ] {
        let line = hulls
            .iter()
            .find(|l| l.trim_start().starts_with(link))
            .unwrap_or_else(|| panic!("{link}: {out}"));
        assert!(
            line.contains(file) && line.contains("vertices, box"),
            "{line}"
        );
    }
    // The L-shaped torso: 12 mesh vertices, 10 on its hull.
    assert!(
        out.contains("10 vertices, box 0.3600 x 0.2200 x 0.3000 m"),
        "{out}"
    );
    assert!(out.contains("sphere    radius 0.0500 m"), "{out}");
    assert!(out.contains("manifest footprint"), "{out}");
}

/// A bare URDF in `dir` whose link `arm` has a `package://kit/meshes/arm.stl` collision mesh.
fn bare_urdf(dir: &Path) {
    std::fs::write(
        dir.join("bare.urdf"),
        r#"<robot name="bare"><link name="base"/><link name="arm">
        <collision><geometry><mesh filename="package://kit/meshes/arm.stl" scale="2 2 2"/></geometry></collision>
        </link><joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
        <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint></robot>"#,
    )
    .unwrap();
}

fn check(dir: &Path, args: &[&str], ros_package_path: Option<&Path>) -> Output {
    let mut command = Command::new(env!("CARGO_BIN_EXE_nullspace"));
    command.arg("check").args(args).current_dir(dir);
    match ros_package_path {
        Some(path) => command.env("ROS_PACKAGE_PATH", format!("/nowhere:{}", path.display())),
        None => command.env_remove("ROS_PACKAGE_PATH"),
    };
    command.output().unwrap()
}

#[test]
fn package_meshes_are_found_through_ros_package_path_or_warned_about() {
    let dir = tempfile::tempdir().unwrap();
    bare_urdf(dir.path());
    let share = dir.path().join("share");
    std::fs::create_dir_all(share.join("kit/meshes")).unwrap();
    std::fs::copy(
        format!("{ROOT}/robots/tiago-like/meshes/elbow.stl"),
        share.join("kit/meshes/arm.stl"),
    )
    .unwrap();

    let found = check(dir.path(), &["bare.urdf", "--tip", "arm"], Some(&share));
    let stdout = String::from_utf8_lossy(&found.stdout);
    let stderr = String::from_utf8_lossy(&found.stderr);
    assert!(found.status.success(), "{stderr}");
    assert!(!stderr.contains("warning"), "{stderr}");
    // elbow.stl is a 0.11 x 0.11 x 0.12 m box, scaled by 2.
    assert!(
        stdout.contains("8 vertices, box 0.2200 x 0.2200 x 0.2400 m"),
        "{stdout}"
    );
    assert!(stdout.contains("share/kit/meshes/arm.stl"), "{stdout}");

    let missing = check(dir.path(), &["bare.urdf", "--tip", "arm"], None);
    let stdout = String::from_utf8_lossy(&missing.stdout);
    let stderr = String::from_utf8_lossy(&missing.stderr);
    assert!(
        missing.status.success(),
        "a warning, not an error: {stderr}"
    );
    assert!(stderr.starts_with("warning: "), "{stderr}");
    for needle in [
        "bare.urdf",
        "link `arm`",
        "package://kit/meshes/arm.stl",
        "ROS_PACKAGE_PATH",
    ] {
        assert!(stderr.contains(needle), "{needle}: {stderr}");
    }
    assert!(
        stdout.contains("collision bodies (0); 1 skipped (see the warnings):"),
        "{stdout}"
    );

    // A manifest can ask for strict geometry: then the missing mesh is an error.
    std::fs::write(
        dir.path().join("robot.toml"),
        "urdf = \"bare.urdf\"\ntip_link = \"arm\"\n[collision]\nstrict_geometry = true\n",
    )
    .unwrap();
    let strict = check(dir.path(), &["robot.toml"], None);
    let stderr = String::from_utf8_lossy(&strict.stderr);
    assert!(!strict.status.success());
    assert!(stderr.starts_with("error: "), "{stderr}");
    assert!(
        stderr.contains("link `arm` <collision><geometry><mesh filename>"),
        "{stderr}"
    );
    // ... and mesh_paths, relative to the manifest, find it again.
    std::fs::write(
        dir.path().join("robot.toml"),
        "urdf = \"bare.urdf\"\ntip_link = \"arm\"\nmesh_paths = [\"share\"]\n\
         [collision]\nstrict_geometry = true\nmax_hull_vertices = 4\n",
    )
    .unwrap();
    let found = check(dir.path(), &["robot.toml"], None);
    let stdout = String::from_utf8_lossy(&found.stdout);
    assert!(
        found.status.success(),
        "{}",
        String::from_utf8_lossy(&found.stderr)
    );
    assert!(stdout.contains("4 vertices (of 8, dilated"), "{stdout}");
}
