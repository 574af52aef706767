//! Mesh obstacles (`kind = "mesh"`) in scenarios: the file is read relative to the scenario's
//! folder, and a missing, unreadable, empty or badly scaled mesh is an error naming the
//! scenario, `obstacles[i].file` (or `.scale`) and the mesh's path; no panic, no output.

mod case;

use case::{Case, assert_mentions};

/// A crate-sized ASCII STL box, 0.2 m, its origin at its centre.
fn stl_box() -> String {
    let h = 0.1;
    let corner = |i: usize| {
        [
            if i & 1 == 0 { -h } else { h },
            if i & 2 == 0 { -h } else { h },
            if i & 4 == 0 { -h } else { h },
        ]
    };
    let faces = [
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ];
    let mut text = String::from("solid box\n");
    for f in faces {
        text.push_str("facet normal 0 0 0\nouter loop\n");
        for i in f {
            let c = corner(i);
            text.push_str(&format!("vertex {} {} {}\n", c[0], c[1], c[2]));
        }
        text.push_str("endloop\nendfacet\n");
    }
    text + "endsolid box\n"
}

/// Experiment 1 with a mesh obstacle entry `keys` (after `kind = "mesh"`) near the tool path.
fn with_mesh_obstacle(case: &Case, keys: &str) {
    let text = std::fs::read_to_string(case.path("experiment1.toml")).unwrap();
    let entry = format!("\n[[obstacles]]\nname = \"crate\"\nkind = \"mesh\"\n{keys}\n");
    case.write("experiment1.toml", &(text + &entry));
}

#[test]
fn a_mesh_obstacle_is_read_relative_to_the_scenario_and_measured() {
    let case = Case::new();
    std::fs::create_dir(case.path("meshes")).unwrap();
    case.write("meshes/box.stl", &stl_box());
    with_mesh_obstacle(&case, "file = \"meshes/box.stl\"\ncenter = [1.5, 1.0, 0.1]");
    let out = case.path("out");
    // Run from elsewhere: the path is the scenario folder's, not the working directory's.
    let output = std::process::Command::new(env!("CARGO_BIN_EXE_nullspace"))
        .args([
            "run",
            case.path("experiment1.toml").to_str().unwrap(),
            "--no-plots",
            "--out",
        ])
        .arg(&out)
        .current_dir(std::env::temp_dir())
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let clearance = summary["clearance"]["min"].as_f64().unwrap();
    assert!(clearance.is_finite() && clearance > 0.0, "{summary}");
    // Scaled up ten times along x, the crate reaches nearer the robot.
    case.edit(
        "experiment1.toml",
        "center = [1.5",
        "scale = [10, 1, 1]\ncenter = [1.5",
    );
    case.succeeds(&["run", "experiment1.toml", "--no-plots", "--out", "scaled"]);
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(case.path("scaled").join("summary.json")).unwrap(),
    )
    .unwrap();
    let nearer = summary["clearance"]["min"].as_f64().unwrap();
    assert!(nearer < clearance, "scaled {nearer}, unscaled {clearance}");
}

#[test]
fn a_missing_mesh_file_names_the_field_and_the_path() {
    let case = Case::new();
    with_mesh_obstacle(
        &case,
        "file = \"meshes/nope.stl\"\ncenter = [1.5, 1.0, 0.1]",
    );
    assert_mentions(
        &case.run_fails(),
        &[
            "experiment1.toml",
            "obstacles[0].file",
            "no such mesh file",
            "meshes/nope.stl",
        ],
    );
}

#[test]
fn an_empty_or_corrupt_mesh_names_the_field_and_the_path() {
    let case = Case::new();
    case.write("empty.stl", "solid empty\nendsolid empty\n");
    with_mesh_obstacle(&case, "file = \"empty.stl\"\ncenter = [1.5, 1.0, 0.1]");
    assert_mentions(
        &case.run_fails(),
        &["experiment1.toml", "obstacles[0].file", "empty.stl"],
    );
    let case = Case::new();
    case.write("junk.obj", "this is not a mesh\n");
    with_mesh_obstacle(&case, "file = \"junk.obj\"\ncenter = [1.5, 1.0, 0.1]");
    assert_mentions(
        &case.run_fails(),
        &["experiment1.toml", "obstacles[0].file", "junk.obj"],
    );
    let case = Case::new();
    case.write("crate.ply", &stl_box());
    with_mesh_obstacle(&case, "file = \"crate.ply\"\ncenter = [1.5, 1.0, 0.1]");
    assert_mentions(
        &case.run_fails(),
        &["obstacles[0].file", "crate.ply", "unsupported mesh format"],
    );
}

#[test]
fn a_bad_scale_or_a_missing_key_names_the_field() {
    let case = Case::new();
    case.write("box.stl", &stl_box());
    with_mesh_obstacle(
        &case,
        "file = \"box.stl\"\nscale = [1, 0, 1]\ncenter = [1.5, 1.0, 0.1]",
    );
    assert_mentions(
        &case.run_fails(),
        &["experiment1.toml", "obstacles[0].scale", "box.stl"],
    );
    let case = Case::new();
    with_mesh_obstacle(&case, "center = [1.5, 1.0, 0.1]");
    assert_mentions(
        &case.run_fails(),
        &["experiment1.toml", "obstacles[0]", "file"],
    );
}
