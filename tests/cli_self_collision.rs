//! Self-collision through the command line: `check` lists the tiago-like robot's self-collision
//! pairs (what its SRDF and its tree leave), and on `self_collision.toml` the QP keeps every
//! pair apart by the safety margin while the closed form alone drives the forearm into the
//! upper arm; the table stays clear. A crate (a mesh obstacle) on the table: the closed form
//! runs into its hull, the QP keeps it at the safety distance. The self clearance is in summary.json, trajectory.csv and
//! the printed summary.

mod support;

use std::path::Path;

use support::{ROOT, nullspace};

#[test]
fn check_lists_the_pairs_the_srdf_and_the_tree_leave() {
    let out = nullspace(&["check", "robots/tiago-like/robot.toml"]);
    assert!(
        out.contains(
            "self-collision pairs (11 kept; excluded: 1 on one rigid group, 8 adjacent, 16 SRDF, 0 manifest):"
        ),
        "{out}"
    );
    let listed = |a: &str, b: &str| {
        out.lines()
            .any(|l| l.trim_start().starts_with(a) && l.trim_end().ends_with(&format!("- {b}")))
    };
    assert!(listed("arm_3_link", "arm_5_link"), "{out}");
    assert!(listed("torso_lift_link", "arm_7_link"), "{out}");
    // Adjacent (through the bodiless arm_2_link) and SRDF pairs are not listed.
    assert!(!listed("arm_1_link", "arm_3_link"), "{out}");
    assert!(!listed("arm_5_link", "arm_7_link"), "{out}");
    // A robot without self-collision says so, and every URDF shape it does not use is listed
    // with why (AKASHA's base cylinder: its manifest's footprint replaces it).
    let akasha = nullspace(&["check", "robots/akasha/robot.toml"]);
    assert!(akasha.contains("self-collision: off"), "{akasha}");
    assert!(
        akasha.contains("collision shapes not used (1 on 1 links):")
            && akasha.contains("base_link 1 x, replaced by the manifest's footprint"),
        "{akasha}"
    );
}

fn summary(dir: &Path, solver: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join(solver).join("summary.json")).unwrap();
    serde_json::from_str(&text).unwrap()
}

/// The `self_clearance` column of a run's trajectory.csv.
fn column(dir: &Path, solver: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(dir.join(solver).join("trajectory.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = header.iter().position(|h| *h == "self_clearance").unwrap();
    lines
        .map(|l| l.split(',').nth(at).unwrap().parse().unwrap())
        .collect()
}

#[test]
fn the_qp_keeps_every_pair_apart_and_the_closed_form_alone_does_not() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().to_str().unwrap();
    let table = nullspace(&[
        "compare",
        "robots/tiago-like/self_collision.toml",
        "--out",
        out,
        "--no-plots",
    ]);
    assert!(table.contains("| self clearance min | m |"), "{table}");
    let (qp, closed) = (
        summary(dir.path(), "qp"),
        summary(dir.path(), "pseudo-inverse"),
    );
    let min = |s: &serde_json::Value| s["self_clearance"]["min"].as_f64().unwrap();
    // The QP holds the 0.02 m safety distance of its damper (to rounding); the closed form
    // overlaps the forearm and the upper arm.
    assert!(min(&qp) > 0.02 - 1e-6, "QP self clearance {}", min(&qp));
    assert!(
        min(&closed) <= 0.0,
        "closed form self clearance {}",
        min(&closed)
    );
    assert_eq!(
        closed["self_clearance"]["pair"],
        serde_json::json!(["arm_3_link", "arm_5_link"])
    );
    assert_eq!(qp["row_violation_steps"], 0);
    // The obstacles (the table and the crate) matter (within the dampers' 0.12 m) and the QP
    // keeps them beyond the 0.02 m safety distance.
    let obstacle_clearance = qp["clearance"]["min"].as_f64().unwrap();
    assert!(
        obstacle_clearance > 0.02 - 1e-6 && obstacle_clearance < 0.12,
        "{obstacle_clearance}"
    );
    // The column and the summary agree.
    for (solver, s) in [("qp", &qp), ("pseudo-inverse", &closed)] {
        let smallest = column(dir.path(), solver)
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        assert!((smallest - min(s)).abs() < 1e-9, "{solver}: {smallest}");
    }
}

/// `self_collision.toml` without its crate (the mesh obstacle), as a scenario in `dir`.
fn without_the_crate(dir: &Path) -> std::path::PathBuf {
    let text =
        std::fs::read_to_string(Path::new(ROOT).join("robots/tiago-like/self_collision.toml"))
            .unwrap();
    let start = text.find("# A crate on the table").unwrap();
    let end = text[start..].find("[[objectives]]").unwrap() + start;
    let robot =
        std::fs::canonicalize(Path::new(ROOT).join("robots/tiago-like/robot.toml")).unwrap();
    let text = format!("{}{}", &text[..start], &text[end..]).replace(
        "robot = \"robot.toml\"",
        &format!("robot = {:?}", robot.to_str().unwrap()),
    );
    assert!(!text.contains("kind = \"mesh\""));
    let path = dir.join("no_crate.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn the_mesh_crate_comes_within_reach_and_only_the_qp_keeps_it_clear() {
    let dir = tempfile::tempdir().unwrap();
    let clearance = |scenario: &str, out: &Path| {
        nullspace(&[
            "compare",
            scenario,
            "--out",
            out.to_str().unwrap(),
            "--no-plots",
        ]);
        let min = |solver| summary(out, solver)["clearance"]["min"].as_f64().unwrap();
        (min("pseudo-inverse"), min("qp"))
    };
    let (closed, qp) = clearance(
        "robots/tiago-like/self_collision.toml",
        &dir.path().join("with"),
    );
    let plain = without_the_crate(dir.path());
    let (closed_table, qp_table) = clearance(plain.to_str().unwrap(), &dir.path().join("without"));
    // The table alone stays beyond the safety distance for both solvers.
    assert!(
        closed_table > 0.02 && qp_table > 0.02,
        "{closed_table} {qp_table}"
    );
    // With the crate, the closed form (its body repulsion an objective, no damper) runs the arm
    // into the crate's hull; the QP's collision damper holds its 0.02 m safety distance, nearer
    // than the table alone came: the crate is what it avoids.
    assert!(closed < 0.0, "closed form clearance {closed}");
    assert!(
        qp > 0.02 - 1e-6 && qp < qp_table,
        "QP clearance {qp}, table alone {qp_table}"
    );
}

#[test]
fn the_run_summary_prints_the_self_clearance_and_its_pair() {
    let dir = tempfile::tempdir().unwrap();
    let out = nullspace(&[
        "run",
        "robots/tiago-like/self_collision.toml",
        "--solver",
        "qp",
        "--out",
        dir.path().to_str().unwrap(),
        "--no-plots",
    ]);
    let line = out
        .lines()
        .find(|l| l.trim_start().starts_with("self clearance"))
        .unwrap_or_else(|| panic!("{out}"));
    assert!(line.contains("(arm_3_link / arm_5_link)"), "{line}");
    // Without self-collision there is no such line.
    let akasha = nullspace(&[
        "run",
        "robots/akasha/experiment1.toml",
        "--out",
        dir.path().join("akasha").to_str().unwrap(),
        "--no-plots",
    ]);
    assert!(!akasha.contains("self clearance"), "{akasha}");
}

/// The self-collision guard is on by default (as wheel-speed limits are): the TIAGo-like arm
/// scenario without its `[limits.self-collision-damper]` table keeps every pair at the
/// guard's 0.01 m under the QP; turned off explicitly, the forearm goes into the upper arm and
/// the summary counts the samples in penetration as violations.
#[test]
fn self_collision_is_guarded_unless_turned_off() {
    let dir = tempfile::tempdir().unwrap();
    let original =
        std::fs::read_to_string(Path::new(ROOT).join("robots/tiago-like/self_collision.toml"))
            .unwrap();
    let start = original.find("[limits.self-collision-damper]").unwrap();
    let end = start + original[start..].find("\n\n").unwrap();
    let without = format!("{}{}", &original[..start], &original[end..]).replace(
        "robot = \"robot.toml\"",
        &format!("robot = \"{ROOT}/robots/tiago-like/robot.toml\""),
    );
    assert!(!without.contains("self-collision-damper"));
    let scenario = dir.path().join("self_collision.toml");
    // Meshes of the scenario's obstacles are relative to it.
    std::fs::create_dir_all(dir.path().join("meshes")).unwrap();
    for entry in std::fs::read_dir(Path::new(ROOT).join("robots/tiago-like/meshes")).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(
            entry.path(),
            dir.path().join("meshes").join(entry.file_name()),
        )
        .unwrap();
    }
    std::fs::write(&scenario, without).unwrap();
    let scenario = scenario.to_str().unwrap();
    let read = |out: &Path| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap()
    };
    let guarded = dir.path().join("guarded");
    let printed = support::run_scenario(scenario, "qp", &[], &guarded);
    let summary = read(&guarded);
    let own = &summary["self_clearance"];
    assert_eq!(own["penetrations"], 0, "{own}");
    assert!(own["min"].as_f64().unwrap() >= 0.01 - 1e-6, "{own}");
    assert!(printed.contains("0 samples in penetration"), "{printed}");
    let off = dir.path().join("off");
    let printed = support::run_scenario(
        scenario,
        "qp",
        &["limits.self-collision-damper={enabled=false}"],
        &off,
    );
    let summary = read(&off);
    let own = &summary["self_clearance"];
    assert!(own["penetrations"].as_u64().unwrap() > 0, "{own}");
    assert!(own["min"].as_f64().unwrap() < 0.0, "{own}");
    assert!(printed.contains("samples in penetration"), "{printed}");
}

/// `inspect --pairs`: every kept pair's distance with its links and closest points, closest
/// first as text, in pair order as JSON; the smallest is the run's self clearance at `q0`.
#[test]
fn inspect_lists_every_pair_distance() {
    let q = "0,0,0,0.15,0.2,-1.3,0.3,2.0,0.0,1.2,0";
    let json = nullspace(&[
        "inspect",
        "robots/tiago-like/robot.toml",
        "--q",
        q,
        "--pairs",
        "--json",
    ]);
    let value: serde_json::Value = serde_json::from_str(&json).unwrap();
    let pairs = value["pairs"].as_array().unwrap();
    assert_eq!(pairs.len(), 11, "{json}");
    for pair in pairs {
        let point = |k: usize| {
            nalgebra::Vector3::from_iterator((0..3).map(|i| pair["points"][k][i].as_f64().unwrap()))
        };
        let distance = pair["distance"].as_f64().unwrap();
        assert!(distance <= (point(0) - point(1)).norm() + 1e-9, "{pair}");
    }
    assert!(
        pairs
            .iter()
            .any(|p| p["links"] == serde_json::json!(["arm_3_link", "arm_5_link"]))
    );
    let text = nullspace(&[
        "inspect",
        "robots/tiago-like/robot.toml",
        "--q",
        q,
        "--pairs",
    ]);
    assert!(
        text.starts_with("self-collision pairs of tiago-like (11), closest first"),
        "{text}"
    );
    let distances: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|l| l.split_whitespace().nth(3).unwrap().parse().unwrap())
        .collect();
    assert_eq!(distances.len(), 11);
    assert!(distances.windows(2).all(|w| w[0] <= w[1]), "{text}");
    // A robot without self-collision says why.
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_nullspace"))
        .args(["inspect", "robots/akasha/robot.toml", "--pairs"])
        .current_dir(ROOT)
        .output()
        .unwrap();
    assert!(!output.status.success());
    assert!(String::from_utf8_lossy(&output.stderr).contains("self-collision off"));
}

/// `nullspace srdf`: MoveIt's setup-assistant classification over seeded samples, the same
/// file for the same seed; the file loads back as the robot's SRDF, leaving exactly the pairs
/// the command says are left to check.
#[test]
fn srdf_generates_a_deterministic_srdf_that_loads_back() {
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("first.srdf");
    let second = dir.path().join("second.srdf");
    let args = |out: &Path| {
        vec![
            "srdf".to_string(),
            "robots/tiago-like/robot.toml".into(),
            "--out".into(),
            out.to_str().unwrap().into(),
            "--samples".into(),
            "2000".into(),
            "--seed".into(),
            "3".into(),
        ]
    };
    let strings = args(&first);
    let printed = nullspace(&strings.iter().map(String::as_str).collect::<Vec<_>>());
    let strings = args(&second);
    nullspace(&strings.iter().map(String::as_str).collect::<Vec<_>>());
    let text = std::fs::read_to_string(&first).unwrap();
    assert_eq!(text, std::fs::read_to_string(&second).unwrap());
    assert!(
        text.contains(
            r#"<disable_collisions link1="arm_3_link" link2="arm_4_link" reason="Adjacent"/>"#
        ),
        "{text}"
    );
    assert!(text.contains(r#"reason="Never""#), "{text}");
    // No half-written file is left beside it.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    let left: usize = printed
        .split(" pairs left to check")
        .next()
        .and_then(|head| head.rsplit("; ").next())
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(printed.lines().count(), left + 1, "{printed}");
    // The robot with this SRDF instead of its own keeps exactly those pairs.
    let manifest = std::fs::read_to_string(Path::new(ROOT).join("robots/tiago-like/robot.toml"))
        .unwrap()
        .replace(
            "urdf = \"tiago_like.urdf\"",
            &format!("urdf = \"{ROOT}/robots/tiago-like/tiago_like.urdf\""),
        )
        .replace(
            "mesh_paths = [\"..\"]",
            &format!("mesh_paths = [\"{ROOT}/robots\"]"),
        )
        .replace("srdf = \"tiago_like.srdf\"", "srdf = \"first.srdf\"");
    std::fs::write(dir.path().join("robot.toml"), manifest).unwrap();
    let check = nullspace(&["check", dir.path().join("robot.toml").to_str().unwrap()]);
    assert!(
        check.contains(&format!("self-collision pairs ({left} kept;")),
        "{check}\n{printed}"
    );
    let pair = |line: &str| {
        let mut links: Vec<String> = line.split(" - ").map(|l| l.trim().to_string()).collect();
        links.sort();
        links
    };
    let kept: Vec<Vec<String>> = check
        .lines()
        .skip_while(|l| !l.starts_with("self-collision pairs"))
        .skip(1)
        .filter(|l| l.contains(" - "))
        .map(pair)
        .collect();
    for line in printed.lines().skip(1) {
        assert!(kept.contains(&pair(line)), "{line} not kept:\n{check}");
    }
}

/// A door turning onto a wall it meets face to face: the closest points sit at the hinge end,
/// which does not move, while the far end closes at full speed; the closest points' row alone
/// let it through the safety distance at the moment the faces turn parallel. The rows at the
/// contact manifold's corners hold the whole face to the guard's 0.01 m.
#[test]
fn the_guard_holds_flat_faces_that_turn_onto_each_other() {
    let dir = tempfile::tempdir().unwrap();
    // The wall's face is the line at 30 degrees from the hinge, 0.02 m off it; a sphere on the
    // middle link (far away) keeps the wall and the door from being adjacent.
    let urdf = r#"<robot name="door">
  <link name="base"><collision><origin xyz="0.1299 0.0750 0" rpy="0 0 0.5236"/><geometry><box size="0.6 0.02 0.2"/></geometry></collision></link>
  <link name="mid"><collision><origin xyz="0 0 -2"/><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="door"><collision><origin xyz="0.15 0 0"/><geometry><box size="0.3 0.01 0.1"/></geometry></collision></link>
  <joint name="j0" type="revolute"><parent link="base"/><child link="mid"/><origin xyz="0 0 0"/>
    <axis xyz="0 0 1"/><limit lower="-1" upper="1" velocity="2" effort="1"/></joint>
  <joint name="j1" type="revolute"><parent link="mid"/><child link="door"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" velocity="2" effort="1"/></joint>
</robot>"#;
    // Offset the wall along its normal (sin, cos of 30 degrees) so that its face is 0.0155 m
    // from the hinge line: the door's face meets it 0.0105 m apart, just outside the guard's
    // 0.01 m.
    let urdf = urdf.replace(
        "xyz=\"0.1299 0.0750 0\"",
        &format!(
            "xyz=\"{} {} 0\"",
            0.1299 - 0.0155 * 0.5 - 0.01 * 0.5,
            0.0750 + 0.0155 * 0.8660 + 0.01 * 0.8660
        ),
    );
    std::fs::write(dir.path().join("door.urdf"), urdf).unwrap();
    std::fs::write(
        dir.path().join("robot.toml"),
        "name = \"door\"\nurdf = \"door.urdf\"\ntip_link = \"door\"\n\n[base]\nkind = \"fixed\"\nlink = \"base\"\n\n[collision]\nself_collision = true\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("close.toml"),
        r#"name = "door-close"
robot = "robot.toml"
duration = 3.0
period = 0.01
plant = "exact"
solver = "qp"

[[tasks]]
name = "door"
kind = "posture"
priority = 1
gains = [0.9]
targets = { j0 = 0.0, j1 = 0.9 }

[initial]
q = [0.0, 0.0]
"#,
    )
    .unwrap();
    let pairs = nullspace(&[
        "inspect",
        dir.path().join("robot.toml").to_str().unwrap(),
        "--pairs",
        "--json",
    ]);
    assert!(pairs.contains("\"door\""), "{pairs}");
    let out = dir.path().join("out");
    let printed = support::run_scenario(
        dir.path().join("close.toml").to_str().unwrap(),
        "qp",
        &[],
        &out,
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let min = summary["self_clearance"]["min"].as_f64().unwrap();
    assert!(min >= 0.01 - 5e-4, "self clearance {min}:\n{printed}");
}
