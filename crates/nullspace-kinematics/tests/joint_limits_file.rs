//! A ros2_control `joint_limits.yaml` read from a manifest: every value lands on its input,
//! flags decide what counts, the manifest's own overrides win, and every bad file is an error
//! naming the file, the joint and the field.

use std::path::Path;

use nullspace_kinematics::{JointLimitsFile, KinematicModel, KinematicsError, Robot};

const OMNI_PANDA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/omni-panda");

/// A copy of the omni-panda robot whose manifest points at `yaml` and adds `extra` lines.
fn robot_with(yaml: &str, extra: &str) -> Result<Robot, KinematicsError> {
    let dir = tempfile::tempdir().unwrap();
    let urdf = Path::new(OMNI_PANDA).join("omni_panda.urdf");
    std::fs::write(dir.path().join("limits.yaml"), yaml).unwrap();
    let manifest = format!(
        "urdf = {urdf:?}\ntip_link = \"panda_flange\"\njoint_limits_file = \"limits.yaml\"\n\
         [base]\nkind = \"omnidirectional\"\nlink = \"base_link\"\n{extra}"
    );
    let path = dir.path().join("robot.toml");
    std::fs::write(&path, manifest).unwrap();
    Robot::from_manifest(&path)
}

fn message(result: Result<Robot, KinematicsError>) -> String {
    match result {
        Ok(_) => panic!("accepted"),
        Err(err) => err.to_string(),
    }
}

const JOINT4: &str = "joint_limits:
  panda_joint4:
    has_position_limits: true
    min_position: -2.5
    max_position: -0.5
    has_velocity_limits: true
    max_velocity: 1.5
    has_acceleration_limits: true
    max_acceleration: 12
    has_deceleration_limits: true
    max_deceleration: 8.0
    has_jerk_limits: true
    max_jerk: 6250.0
    has_effort_limits: true
    max_effort: 87.0
";

#[test]
fn the_shipped_panda_file_gives_every_joint_its_limits() {
    let robot = Robot::from_manifest(Path::new(OMNI_PANDA).join("robot.toml")).unwrap();
    let acceleration = robot.acceleration_limits().expect("acceleration limits");
    let jerk = robot.jerk_limits().expect("jerk limits");
    // vx, vy, w unlimited; Franka's published limits on the joints.
    assert_eq!(
        acceleration,
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::INFINITY,
            15.0,
            7.5,
            10.0,
            12.5,
            15.0,
            20.0,
            20.0
        ]
    );
    assert_eq!(
        jerk[3..],
        [7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0]
    );
    assert_eq!(robot.limits().velocity[6], 2.175);
}

#[test]
fn values_land_on_their_joint_and_flags_decide() {
    let robot = robot_with(JOINT4, "").unwrap();
    let (q, v) = (3 + 3, 3 + 3); // panda_joint4 after x, y, psi and joints 1-3
    assert_eq!(robot.limits().position_lower[q], -2.5);
    assert_eq!(robot.limits().position_upper[q], -0.5);
    assert_eq!(robot.limits().velocity[v], 1.5);
    // The smaller of acceleration and deceleration: the band is symmetric.
    assert_eq!(robot.acceleration_limits().unwrap()[v], 8.0);
    assert_eq!(robot.jerk_limits().unwrap()[v], 6250.0);
    assert!(robot.acceleration_limits().unwrap()[v - 1].is_infinite());
    // A false flag declares nothing: the URDF's limits stay, no acceleration limit appears.
    let off = JOINT4
        .replace("has_velocity_limits: true", "has_velocity_limits: false")
        .replace(
            "has_acceleration_limits: true",
            "has_acceleration_limits: false",
        )
        .replace(
            "has_deceleration_limits: true",
            "has_deceleration_limits: false",
        );
    let robot = robot_with(&off, "").unwrap();
    assert_eq!(robot.limits().velocity[v], 2.175);
    assert!(robot.acceleration_limits().is_none());
}

#[test]
fn the_manifest_overrides_the_file_and_parameter_files_read_alike() {
    let robot = robot_with(
        JOINT4,
        "[joint_limits.panda_joint4]\nacceleration = 3.0\nvelocity = 1.0\n",
    )
    .unwrap();
    assert_eq!(robot.acceleration_limits().unwrap()[6], 3.0);
    assert_eq!(robot.limits().velocity[6], 1.0);
    assert_eq!(robot.jerk_limits().unwrap()[6], 6250.0);
    // The ROS 2 parameter-file layout, and MoveIt's with its scaling factors.
    let nested = format!(
        "controller_manager:\n  ros__parameters:\n{}",
        JOINT4
            .lines()
            .map(|l| format!("    {l}\n"))
            .collect::<String>()
    );
    let robot = robot_with(&nested, "").unwrap();
    assert_eq!(robot.acceleration_limits().unwrap()[6], 8.0);
    let moveit = format!(
        "default_velocity_scaling_factor: 0.1\ndefault_acceleration_scaling_factor: 0.1\n{JOINT4}"
    );
    assert_eq!(
        robot_with(&moveit, "").unwrap().jerk_limits().unwrap()[6],
        6250.0
    );
}

#[test]
fn a_joint_of_the_urdf_outside_the_robot_is_skipped_and_an_unknown_one_is_an_error() {
    let fixed =
        "joint_limits:\n  flange_mount:\n    has_velocity_limits: true\n    max_velocity: 1.0\n";
    robot_with(fixed, "").unwrap();
    let typo = JOINT4.replace("panda_joint4:", "panda_jiont4:");
    let text = message(robot_with(&typo, ""));
    assert!(text.contains("limits.yaml"), "{text}");
    assert!(text.contains("`panda_jiont4`"), "{text}");
    assert!(text.contains("did you mean `panda_joint4`"), "{text}");
}

#[test]
fn bad_files_are_errors_naming_the_joint_and_field() {
    for (yaml, expected) in [
        (
            JOINT4.replace("    max_jerk: 6250.0\n", ""),
            "panda_joint4.max_jerk`: missing",
        ),
        (
            JOINT4.replace("max_acceleration: 12", "max_acceleration: -12"),
            "panda_joint4.max_acceleration`: is -12",
        ),
        (
            JOINT4.replace("max_velocity: 1.5", "max_velocity: .nan"),
            "max_velocity",
        ),
        (
            JOINT4.replace("min_position: -2.5", "min_position: 0.5"),
            "min_position`: 0.5 is above max_position -0.5",
        ),
        (JOINT4.replace("max_jerk:", "max_jerks:"), "max_jerks"),
        (
            JOINT4.replace("max_velocity: 1.5", "max_velocity: fast"),
            "line 7 column 19",
        ),
        ("limits: {}\n".to_string(), "no `joint_limits` table"),
        (
            format!(
                "{JOINT4}node:\n  ros__parameters:\n{}",
                "    joint_limits: {}\n"
            ),
            "ambiguous",
        ),
        ("joint_limits: [1, 2\n".to_string(), "limits.yaml"),
        (
            format!("{}{}", "[".repeat(100_000), "]".repeat(100_000)),
            "limits.yaml",
        ),
    ] {
        let text = message(robot_with(&yaml, ""));
        eprintln!("{text}");
        assert!(text.contains("limits.yaml"), "{text}");
        assert!(text.contains(expected), "{expected:?} not in {text}");
    }
}

#[test]
fn a_file_reads_on_its_own() {
    let file = JointLimitsFile::parse(Path::new("x.yaml"), JOINT4).unwrap();
    let joint4 = file.joints["panda_joint4"];
    assert_eq!(joint4.acceleration, Some(8.0));
    assert_eq!(joint4.jerk, Some(6250.0));
    assert!(JointLimitsFile::read("/dev/zero").is_err());
    assert!(JointLimitsFile::read("/nonexistent/limits.yaml").is_err());
}

#[test]
fn degrees_are_read_as_xacro_reads_them_and_other_tags_are_refused() {
    // The layout of ur_description's files: angles tagged `!degrees`, as xacro reads them.
    let text = "joint_limits:\n  panda_joint4:\n    has_position_limits: true\n    \
                min_position: !degrees -170\n    max_position: !degrees -5.0\n    \
                has_velocity_limits: true\n    max_velocity: !degrees 180.0\n    \
                has_acceleration_limits: false\n    max_acceleration: !radians 0\n";
    let joint4 = JointLimitsFile::parse(Path::new("x.yaml"), text)
        .unwrap()
        .joints["panda_joint4"];
    let close = |a: Option<f64>, b: f64| (a.unwrap() - b).abs() < 1e-12;
    assert!(close(joint4.lower, -170f64.to_radians()));
    assert!(close(joint4.upper, -5f64.to_radians()));
    assert!(close(joint4.velocity, std::f64::consts::PI), "{joint4:?}");
    assert_eq!(joint4.acceleration, None);
    let grads = text.replace("!degrees 180.0", "!grads 200.0");
    let err = JointLimitsFile::parse(Path::new("x.yaml"), &grads)
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("panda_joint4.max_velocity") && err.contains("`!grads`"),
        "{err}"
    );
}
