//! Stacks of tasks on the shipped robots for the tests that drive a controller themselves
//! (`exact_levels_robots.rs`, `continuity.rs`): random stacks, random targets, a scenario
//! whose targets come with each step.

use std::path::{Path, PathBuf};

use nullspace_cli::scenario::Scenario;

use crate::support::ROOT;

/// SplitMix64, for reproducible states.
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// Stacks of two and three levels on AKASHA, the omnidirectional Panda and the two-armed
/// Panda: positions, orientations, poses, relative poses, headings and postures, with their
/// gains, weights and input weights drawn per stack.
pub fn stacks(rng: &mut Rng) -> Vec<(&'static str, String)> {
    let mut out = Vec::new();
    for _ in 0..4 {
        let g = |rng: &mut Rng| format!("{:.3}", rng.uniform(0.2, 0.95));
        let w = |rng: &mut Rng| format!("{:.3}", rng.uniform(0.3, 3.0));
        out.push((
            "akasha",
            format!(
                r#"
[[tasks]]
name = "tool"
kind = "position"
gains = [{}]
[[tasks]]
name = "heading"
kind = "base_heading"
priority = 2
toward = "tool"
gains = [{}]
[[tasks]]
name = "posture"
kind = "posture"
priority = 3
gains = [{}]
weight = {}
targets = {{ q2 = 1.22, q3 = -1.05 }}
[input_weights]
u = {}
q2 = {}
"#,
                g(rng),
                g(rng),
                g(rng),
                w(rng),
                w(rng),
                w(rng)
            ),
        ));
        out.push((
            "omni-panda",
            format!(
                r#"
[[tasks]]
name = "flange"
kind = "pose"
gains = [{}]
[[tasks]]
name = "posture"
kind = "posture"
priority = 2
gains = [{}]
targets = {{ panda_joint1 = -2.04, panda_joint2 = -0.84, panda_joint4 = -2.02, panda_joint6 = 0.32 }}
[[tasks]]
name = "heading"
kind = "base_heading"
priority = 3
gains = [{}]
[input_weights]
vx = {}
panda_joint4 = {}
"#,
                g(rng),
                g(rng),
                g(rng),
                w(rng),
                w(rng)
            ),
        ));
        out.push((
            "dual-panda",
            format!(
                r#"
[[tasks]]
name = "grip"
kind = "relative_pose"
frame = "left_tcp"
relative_to = "right_tcp"
gains = [{}]
[[tasks]]
name = "box"
kind = "position"
frame = "left_tcp"
priority = 2
gains = [{}]
weight = {}
[[tasks]]
name = "elbows"
kind = "posture"
priority = 3
gains = [{}]
targets = {{ left_joint4 = -1.973, right_joint4 = -1.973 }}
"#,
                g(rng),
                g(rng),
                w(rng),
                g(rng)
            ),
        ));
    }
    out
}

/// Random targets of the stack's tasks at `q`: near the current pose or far from it, turned,
/// moving or still (a target pair).
pub fn targets(
    rng: &mut Rng,
    controller: &nullspace_control::TrackingController,
) -> Vec<nullspace_objectives::tasks::TaskTarget> {
    use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
    (0..controller.task_count())
        .map(|_| {
            let reach = if rng.uniform(0.0, 1.0) < 0.3 {
                3.0
            } else {
                0.6
            };
            let p = Vector3::new(
                rng.uniform(-reach, reach),
                rng.uniform(-reach, reach),
                rng.uniform(0.2, 1.4),
            );
            let r = UnitQuaternion::from_euler_angles(
                rng.uniform(-3.0, 3.0),
                rng.uniform(-1.5, 1.5),
                rng.uniform(-3.0, 3.0),
            );
            let now = Isometry3::from_parts(Translation3::from(p), r);
            let step = Vector3::new(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), 0.0);
            let next = Isometry3::from_parts(Translation3::from(p + step), r);
            nullspace_objectives::tasks::TaskTarget { now, next }
        })
        .collect()
}

/// A scenario for a controller driven by the test (targets with each step).
/// The starting coordinates of each robot's stacks (a scenario's `[initial] q`): AKASHA in
/// experiment 1's posture, the Pandas in their ready posture.
pub fn initial_q(robot: &str) -> &'static str {
    match robot {
        "akasha" => "[0, 0, 0, 0, 1.0, -0.5]",
        "omni-panda" => "[0, 0, 0, 0, -0.78, 0, -2.35, 0, 1.57, 0.78]",
        _ => {
            "[0, 0, 0, 0.282, 0.838, -0.319, -1.973, -0.993, 2.469, 0.165, -0.282, 0.838, 0.319, -1.973, 0.993, 2.469, -0.165]"
        }
    }
}

pub fn scenario_per_step(robot: &str, text: &str) -> (tempfile::TempDir, Scenario) {
    let dir = tempfile::tempdir().unwrap();
    let manifest: PathBuf = Path::new(ROOT)
        .join("robots")
        .join(robot)
        .join("robot.toml");
    let file = dir.path().join("stack.toml");
    std::fs::write(
        &file,
        format!("robot = {:?}\n{text}", manifest.display().to_string()),
    )
    .unwrap();
    let spec_text = std::fs::read_to_string(&file).unwrap();
    let table: toml::Table = toml::from_str(&spec_text).unwrap();
    let spec = nullspace_cli::scenario::spec_from_value(&file, toml::Value::Table(table)).unwrap();
    let loaded = nullspace_kinematics::load_robot(&manifest, None, None).unwrap();
    let scenario = Scenario::from_parts(
        &file,
        spec,
        std::sync::Arc::new(loaded),
        nullspace_cli::scenario::Targets::PerStep,
    )
    .unwrap();
    (dir, scenario)
}
