//! Reading criterion's results: `target/criterion/<group>/<id>/new/estimates.json` (the
//! median and mean of the per-iteration time) and `sample.json` (the raw samples: each is
//! `iters[i]` iterations that took `times[i]` ns in total). [`saved`] finds every bench saved
//! there, whichever crate's bench wrote it, and [`markdown_table`] prints them.
//!
//! The p99 and max here are over criterion's samples, each the mean of one sample's
//! iterations (about 100 samples per bench): they show slow samples (a busy machine, a cold
//! cache), not the tail of single calls.

use std::path::{Path, PathBuf};
use std::time::SystemTime;

use serde_json::Value;

/// Summary of one bench, in nanoseconds per iteration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Criterion's median estimate.
    pub median: f64,
    /// Criterion's mean estimate.
    pub mean: f64,
    /// 99th percentile (nearest rank) of the per-sample means.
    pub p99: f64,
    /// Largest per-sample mean.
    pub max: f64,
    /// Number of samples.
    pub samples: usize,
}

/// Where criterion writes: `$CARGO_TARGET_DIR/criterion`, or the workspace's
/// `target/criterion`.
pub fn criterion_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => PathBuf::from(dir).join("criterion"),
        None => Path::new(crate::ROOT).join("target").join("criterion"),
    }
}

fn read_json(path: &Path) -> Result<Value, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("{}: {e} (run the benches first)", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn number(value: &Value, pointer: &str, path: &Path) -> Result<f64, String> {
    value
        .pointer(pointer)
        .and_then(Value::as_f64)
        .ok_or_else(|| format!("{}: no number at {pointer}", path.display()))
}

/// The 99th percentile by nearest rank of `values` (sorted or not); NaN when empty.
pub fn p99(values: &[f64]) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let rank = (0.99 * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// The timing of bench `id` (its directory under `dir`, e.g. `scaling_fk/7`).
pub fn timing(dir: &Path, id: &str) -> Result<Timing, String> {
    timing_in(&dir.join(id))
}

/// The timing saved in `bench` (a bench's directory, the one holding `new/`).
fn timing_in(bench: &Path) -> Result<Timing, String> {
    let base = bench.join("new");
    let estimates_path = base.join("estimates.json");
    let estimates = read_json(&estimates_path)?;
    let median = number(&estimates, "/median/point_estimate", &estimates_path)?;
    let mean = number(&estimates, "/mean/point_estimate", &estimates_path)?;
    let sample_path = base.join("sample.json");
    let sample = read_json(&sample_path)?;
    let column = |key: &str| -> Result<Vec<f64>, String> {
        sample
            .get(key)
            .and_then(Value::as_array)
            .map(|a| a.iter().filter_map(Value::as_f64).collect())
            .ok_or_else(|| format!("{}: no array `{key}`", sample_path.display()))
    };
    let (iters, times) = (column("iters")?, column("times")?);
    let per_iteration: Vec<f64> = iters
        .iter()
        .zip(&times)
        .filter(|(n, _)| **n > 0.0)
        .map(|(n, t)| t / n)
        .collect();
    Ok(Timing {
        median,
        mean,
        p99: p99(&per_iteration),
        max: per_iteration.iter().copied().fold(f64::NAN, f64::max),
        samples: per_iteration.len(),
    })
}

/// The criterion directories to read: the command-line arguments (one `criterion` folder per
/// run, e.g. copies kept from earlier runs), or [`criterion_dir`] when there are none.
pub fn run_dirs() -> Vec<PathBuf> {
    let args: Vec<PathBuf> = std::env::args_os().skip(1).map(PathBuf::from).collect();
    if args.is_empty() {
        vec![criterion_dir()]
    } else {
        args
    }
}

/// The median of `values` (the mean of the middle two for an even count); NaN when empty.
pub fn median(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    match sorted.len() {
        0 => f64::NAN,
        n if n % 2 == 1 => sorted[n / 2],
        n => (sorted[n / 2 - 1] + sorted[n / 2]) / 2.0,
    }
}

/// Bench `id` over several runs: each field is the median over the runs of that run's value
/// (so one disturbed run does not move it); `samples` is the total.
pub fn timing_over_runs(dirs: &[PathBuf], id: &str) -> Result<Timing, String> {
    let runs: Vec<Timing> = dirs
        .iter()
        .map(|dir| timing(dir, id))
        .collect::<Result<_, _>>()?;
    let field = |f: fn(&Timing) -> f64| median(&runs.iter().map(f).collect::<Vec<_>>());
    Ok(Timing {
        median: field(|t| t.median),
        mean: field(|t| t.mean),
        p99: field(|t| t.p99),
        max: field(|t| t.max),
        samples: runs.iter().map(|t| t.samples).sum(),
    })
}

/// One bench's results as criterion saved them.
#[derive(Debug, Clone, PartialEq)]
pub struct Saved {
    /// Criterion's id (`full_id` in `new/benchmark.json`, e.g. `fk_jacobian/akasha_urdf`), or
    /// the bench's folder under the criterion directory where that file is missing.
    pub id: String,
    /// Its median, p99 and max.
    pub timing: Timing,
    /// When `new/sample.json` was written (the end of that bench's latest run), where the file
    /// system says.
    pub written: Option<SystemTime>,
}

/// Every bench saved under `dir` (a criterion directory), whichever bench target wrote it:
/// each folder that holds `new/estimates.json`, at any depth (`<id>/new` for
/// `bench_function("a/b")`, whose `/` criterion writes as `_`; `<group>/<id>/new` for a
/// group), sorted by id. `new/` holds a bench's latest run (`base/`, the run before, and
/// `change/` are not read), so this is the last run of every bench ever run into `dir`.
pub fn saved(dir: &Path) -> Result<Vec<Saved>, String> {
    if !dir.is_dir() {
        return Err(format!(
            "{}: no criterion results (run a `cargo bench` first)",
            dir.display()
        ));
    }
    let mut folders = Vec::new();
    bench_folders(dir, &mut folders)?;
    let mut benches = folders
        .iter()
        .map(|folder| {
            let new = folder.join("new");
            let id = std::fs::read_to_string(new.join("benchmark.json"))
                .ok()
                .and_then(|text| serde_json::from_str::<Value>(&text).ok())
                .and_then(|v| v.get("full_id").and_then(Value::as_str).map(String::from))
                .unwrap_or_else(|| {
                    let relative = folder.strip_prefix(dir).unwrap_or(folder);
                    let parts: Vec<_> = relative.iter().map(|p| p.to_string_lossy()).collect();
                    parts.join("/")
                });
            let written = std::fs::metadata(new.join("sample.json"))
                .and_then(|m| m.modified())
                .ok();
            Ok(Saved {
                id,
                timing: timing_in(folder)?,
                written,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    benches.sort_by(|a, b| a.id.cmp(&b.id));
    Ok(benches)
}

/// The folders below `dir` that hold `new/estimates.json` (not below those).
fn bench_folders(dir: &Path, found: &mut Vec<PathBuf>) -> Result<(), String> {
    if dir.join("new").join("estimates.json").is_file() {
        found.push(dir.to_path_buf());
        return Ok(());
    }
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for entry in entries {
        let path = entry.map_err(|e| format!("{}: {e}", dir.display()))?.path();
        if path.is_dir() {
            bench_folders(&path, found)?;
        }
    }
    Ok(())
}

/// The benches whose id contains one of `filters` (all of them when there is none).
pub fn select(benches: Vec<Saved>, filters: &[String]) -> Vec<Saved> {
    benches
        .into_iter()
        .filter(|b| filters.is_empty() || filters.iter().any(|f| b.id.contains(f.as_str())))
        .collect()
}

/// The line printed under [`markdown_table`]: what its statistics are.
pub const TABLE_NOTE: &str = "median: criterion's estimate of the time per call; p99 and max: \
    over criterion's samples, each the mean time per call of one sample's iterations, so they \
    show slow samples (a busy machine, cold caches), not single slow calls.";

/// A markdown table of `benches`, one row each: id, median, p99, max, samples; then a blank
/// line and [`TABLE_NOTE`].
pub fn markdown_table(benches: &[Saved]) -> String {
    let mut out =
        String::from("| bench | median | p99 | max | samples |\n|---|---:|---:|---:|---:|\n");
    for b in benches {
        let t = &b.timing;
        out += &format!(
            "| `{}` | {} | {} | {} | {} |\n",
            b.id,
            human(t.median),
            human(t.p99),
            human(t.max),
            t.samples
        );
    }
    out + "\n" + TABLE_NOTE + "\n"
}

/// How long ago `time` was, coarsely: `40 s`, `12 min`, `5 h`, `3 days`.
pub fn age(time: SystemTime, now: SystemTime) -> String {
    let s = now.duration_since(time).map_or(0, |d| d.as_secs());
    match s {
        0..120 => format!("{s} s"),
        120..7200 => format!("{} min", s / 60),
        7200..172_800 => format!("{} h", s / 3600),
        _ => format!("{} days", s / 86_400),
    }
}

/// The least-squares slope of `ln y` against `ln x`: the exponent `a` of `y ~ c x^a`.
pub fn loglog_slope(points: &[(f64, f64)]) -> f64 {
    let logs: Vec<(f64, f64)> = points.iter().map(|&(x, y)| (x.ln(), y.ln())).collect();
    let n = logs.len() as f64;
    let (mx, my) = (
        logs.iter().map(|p| p.0).sum::<f64>() / n,
        logs.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let sxy: f64 = logs.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let sxx: f64 = logs.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    sxy / sxx
}

/// Human units for a time in nanoseconds: `836 ns`, `1.42 us`, `31.0 us`, `1.20 ms`.
pub fn human(ns: f64) -> String {
    if ns < 1e3 {
        format!("{ns:.0} ns")
    } else if ns < 1e4 {
        format!("{:.2} us", ns / 1e3)
    } else if ns < 1e6 {
        format!("{:.1} us", ns / 1e3)
    } else {
        format!("{:.2} ms", ns / 1e6)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slope_of_a_power_law() {
        let points: Vec<(f64, f64)> = [7.0, 14.0, 28.0, 56.0]
            .iter()
            .map(|&n: &f64| (n, 3.0 * n.powf(1.5)))
            .collect();
        assert!((loglog_slope(&points) - 1.5).abs() < 1e-12);
    }

    #[test]
    fn percentile_by_nearest_rank() {
        let values: Vec<f64> = (1..=100).map(f64::from).collect();
        assert_eq!(p99(&values), 99.0);
        assert_eq!(p99(&[5.0]), 5.0);
        assert!(p99(&[]).is_nan());
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
    }

    /// Writes criterion's two files for a bench at `dir/folder/new`, with `benchmark.json`
    /// naming it `full_id` when given.
    fn write_bench(dir: &Path, folder: &str, full_id: Option<&str>, median: f64, times: &str) {
        let new = dir.join(folder).join("new");
        std::fs::create_dir_all(&new).unwrap();
        let estimates = format!(
            r#"{{"mean":{{"point_estimate":12.5}},"median":{{"point_estimate":{median}}}}}"#
        );
        std::fs::write(new.join("estimates.json"), estimates).unwrap();
        let sample =
            format!(r#"{{"sampling_mode":"Linear","iters":[1.0,2.0,4.0],"times":{times}}}"#);
        std::fs::write(new.join("sample.json"), sample).unwrap();
        if let Some(id) = full_id {
            let benchmark = format!(r#"{{"group_id":"{id}","function_id":null,"full_id":"{id}"}}"#);
            std::fs::write(new.join("benchmark.json"), benchmark).unwrap();
        }
    }

    #[test]
    fn reads_criterion_files() {
        let dir = tempfile::tempdir().unwrap();
        write_bench(dir.path(), "group/7", None, 11.0, "[10.0,24.0,40.0]");
        let t = timing(dir.path(), "group/7").unwrap();
        assert_eq!((t.median, t.mean, t.samples), (11.0, 12.5, 3));
        assert_eq!((t.p99, t.max), (12.0, 12.0));
        assert_eq!(human(836.0), "836 ns");
        assert_eq!(human(31_000.0), "31.0 us");
    }

    #[test]
    fn finds_every_saved_bench() {
        let dir = tempfile::tempdir().unwrap();
        let root = dir.path();
        // `bench_function("fk_jacobian/akasha_urdf")`: one folder, named by benchmark.json.
        write_bench(
            root,
            "fk_jacobian_akasha_urdf",
            Some("fk_jacobian/akasha_urdf"),
            136.0,
            "[150.0,280.0,520.0]",
        );
        // A group's benches, without benchmark.json: named by their folders.
        write_bench(
            root,
            "peer_step/nullspace",
            None,
            640.0,
            "[700.0,1300.0,2400.0]",
        );
        write_bench(
            root,
            "peer_step/k",
            None,
            9_700.0,
            "[9000.0,20000.0,39000.0]",
        );
        // What criterion writes beside them, and a previous run (`base/`), are not benches.
        std::fs::create_dir_all(root.join("peer_step/report")).unwrap();
        std::fs::write(root.join("peer_step/report/index.html"), "<html>").unwrap();
        std::fs::create_dir_all(root.join("peer_step/k/base")).unwrap();
        std::fs::write(root.join("peer_step/k/base/estimates.json"), "not read").unwrap();

        let all = saved(root).unwrap();
        let ids: Vec<&str> = all.iter().map(|b| b.id.as_str()).collect();
        assert_eq!(
            ids,
            [
                "fk_jacobian/akasha_urdf",
                "peer_step/k",
                "peer_step/nullspace"
            ]
        );
        let k = &all[1].timing;
        assert_eq!(
            (k.median, k.p99, k.max, k.samples),
            (9_700.0, 10_000.0, 10_000.0, 3)
        );
        assert!(all.iter().all(|b| b.written.is_some()));

        let picked = select(all.clone(), &["peer_step/".to_string()]);
        assert_eq!(picked.len(), 2);
        assert_eq!(select(all.clone(), &[]).len(), 3);
        assert!(select(all.clone(), &["qp".to_string()]).is_empty());

        let table = markdown_table(&all[..1]);
        assert_eq!(
            table,
            format!(
                "| bench | median | p99 | max | samples |\n|---|---:|---:|---:|---:|\n\
                 | `fk_jacobian/akasha_urdf` | 136 ns | 150 ns | 150 ns | 3 |\n\n{TABLE_NOTE}\n"
            )
        );
    }

    #[test]
    fn a_missing_or_broken_directory_says_so() {
        let dir = tempfile::tempdir().unwrap();
        let missing = saved(&dir.path().join("criterion")).unwrap_err();
        assert!(missing.contains("run a `cargo bench` first"), "{missing}");
        write_bench(dir.path(), "broken", None, 1.0, "\"no array\"");
        let broken = saved(dir.path()).unwrap_err();
        assert!(broken.contains("no array `times`"), "{broken}");
    }

    #[test]
    fn ages_are_coarse() {
        let now = SystemTime::UNIX_EPOCH + std::time::Duration::from_secs(1_000_000);
        let ago = |s: u64| age(now - std::time::Duration::from_secs(s), now);
        assert_eq!(
            (ago(40), ago(720), ago(18_000), ago(259_200)),
            (
                "40 s".into(),
                "12 min".into(),
                "5 h".into(),
                "3 days".into()
            )
        );
    }
}
