//! The smoothness figures of `summary.json` recomputed from `trajectory.csv` by the
//! definitions of docs/motion.md, on a run whose QP commands chatter (omni-panda's pose task
//! near a singularity with the undamped, penalised levels) and on smooth ones (the same with
//! the default exact levels, which damp as the closed form does; AKASHA's experiment 1).

mod support;

use std::fs;

use serde_json::Value;

use support::run_scenario;

/// `summary.json` and the commands of each input (by name) of a run of `scenario`.
fn run(scenario: &str, solver: &str, sets: &[&str]) -> (Value, Vec<(String, Vec<f64>)>, f64) {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let printed = run_scenario(scenario, solver, sets, &out);
    assert!(printed.contains("  smoothness       "), "{printed}");
    let summary: Value =
        serde_json::from_str(&fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let mut reader = csv::Reader::from_path(out.join("trajectory.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let inputs = header
        .iter()
        .enumerate()
        .filter_map(|(c, name)| {
            let input = name.strip_prefix("v.")?;
            let values = rows.iter().map(|r| r[c].parse::<f64>().unwrap()).collect();
            Some((input.to_string(), values))
        })
        .collect();
    let period = summary["T0"].as_f64().unwrap();
    (summary, inputs, period)
}

/// Reversals, oscillations, largest acceleration and RMS jerk of `v` with scale `scale`,
/// written from the definitions.
fn recount(v: &[f64], scale: f64, period: f64) -> (usize, usize, f64, f64) {
    let mut reversals = 0;
    let mut oscillations = 0;
    for k in 1..v.len() {
        if v[k] * v[k - 1] < 0.0 && (v[k] - v[k - 1]).abs() > scale / 2.0 {
            reversals += 1;
        }
        if k >= 2 {
            let (a, b) = (v[k - 1] - v[k - 2], v[k] - v[k - 1]);
            let opposite = a != 0.0 && b != 0.0 && a.signum() != b.signum();
            if opposite && a.abs() > scale / 10.0 && b.abs() > scale / 10.0 {
                oscillations += 1;
            }
        }
    }
    let mut acceleration = v[0].abs() / period;
    for k in 1..v.len() {
        acceleration = acceleration.max((v[k] - v[k - 1]).abs() / period);
    }
    let jerks: Vec<f64> = (2..v.len())
        .map(|k| (v[k] - 2.0 * v[k - 1] + v[k - 2]) / (period * period))
        .collect();
    let rms = (jerks.iter().map(|j| j * j).sum::<f64>() / jerks.len() as f64).sqrt();
    (reversals, oscillations, acceleration, rms)
}

fn check(summary: &Value, inputs: &[(String, Vec<f64>)], period: f64) -> (usize, usize) {
    let smoothness = &summary["smoothness"];
    let (mut reversals, mut oscillations) = (0, 0);
    for (name, v) in inputs {
        let entry = &smoothness["inputs"][name];
        let scale = entry["scale"].as_f64().unwrap();
        let (r, o, a, j) = recount(v, scale, period);
        assert_eq!(entry["reversals"], r, "{name}");
        assert_eq!(entry["oscillations"], o, "{name}");
        // The CSV holds shortest round-trip decimals: the same doubles.
        let close = |x: f64, y: f64| (x - y).abs() <= 1e-9 * (1.0 + y.abs());
        assert!(
            close(entry["max_acceleration"].as_f64().unwrap(), a),
            "{name}"
        );
        assert!(close(entry["rms_jerk"].as_f64().unwrap(), j), "{name}");
        (reversals, oscillations) = (reversals + r, oscillations + o);
    }
    assert_eq!(smoothness["worst"]["reversals"], reversals);
    assert_eq!(smoothness["worst"]["oscillations"], oscillations);
    (reversals, oscillations)
}

#[test]
fn chattering_commands_are_counted_as_documented() {
    // The undamped, penalised levels without the Panda's acceleration and jerk limits, as the
    // defect was found.
    let penalised = [
        "qp.formulation=\"penalised\"",
        "limits.acceleration={enabled=false}",
        "limits.jerk={enabled=false}",
    ];
    let (summary, inputs, period) = run("robots/omni-panda/pose.toml", "qp", &penalised);
    let (reversals, oscillations) = check(&summary, &inputs, period);
    // The defect this measure was made to show: hundreds of flips near the singularity (562
    // and 639, panda_joint4 89 times, as an independent count found).
    assert_eq!((reversals, oscillations), (562, 639));
    let most = &summary["smoothness"]["worst"]["most_reversals"];
    assert_eq!(most, &serde_json::json!(["panda_joint4", 89]));
    // The exact levels damp the singular level: not one flip.
    let (summary, inputs, period) = run("robots/omni-panda/pose.toml", "qp", &[]);
    assert_eq!(check(&summary, &inputs, period), (0, 0));
}

#[test]
fn smooth_commands_have_no_reversal() {
    let (summary, inputs, period) = run("robots/akasha/experiment1.toml", "pseudo-inverse", &[]);
    assert_eq!(check(&summary, &inputs, period), (0, 0));
    let roughness = summary["smoothness"]["worst"]["roughness"]["value"]
        .as_f64()
        .unwrap();
    assert!(roughness < 0.05, "{roughness}");
}
