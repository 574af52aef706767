//! The report in a real browser: headless Chromium loads `report.html`, every figure decodes,
//! and a screenshot is taken. Skipped, with a message, only when Chromium is not installed
//! (`.ci/run` installs Debian's `chromium`).

mod support;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use support::nullspace;
const FIGURES: [&str; 8] = [
    "strobe_top",
    "strobe_3d",
    "tracking_errors",
    "platform_commands",
    "joint_rates",
    "joint_positions",
    "manipulability_clearance",
    "solve_time",
];

fn chromium() -> Option<PathBuf> {
    [
        "/usr/bin/chromium",
        "/usr/bin/chromium-browser",
        "/usr/bin/google-chrome",
    ]
    .iter()
    .map(PathBuf::from)
    .find(|p| p.exists())
}

fn headless(browser: &Path, profile: &Path, args: &[&str]) -> std::process::Output {
    Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            "--disable-quic",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .output()
        .expect("chromium runs")
}

fn report(args: &[&str], out: &Path) {
    let mut all = args.to_vec();
    all.extend(["--out", out.to_str().unwrap()]);
    nullspace(&all);
}

#[test]
fn report_loads_in_chromium_with_every_figure() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("exp2");
    report(&["compare", "robots/akasha/experiment2.toml"], &out);
    for name in FIGURES {
        for ext in ["svg", "png"] {
            let file = out.join(format!("{name}.{ext}"));
            assert!(
                fs::metadata(&file).map(|m| m.len() > 1000).unwrap_or(false),
                "missing or empty {}",
                file.display()
            );
        }
    }
    let page = out.join("report.html");
    let html = fs::read_to_string(&page).unwrap();
    assert!(
        !html.contains("http://") && !html.contains("https://"),
        "the report must not need the network"
    );
    for name in FIGURES {
        assert!(
            html.contains(&format!("<figure id=\"{name}\">")),
            "report lacks {name}"
        );
    }

    let Some(browser) = chromium() else {
        eprintln!(
            "SKIPPED report_loads_in_chromium_with_every_figure: Chromium is not installed (apt-get install chromium)"
        );
        return;
    };
    let url = format!("file://{}", page.display());
    let dom = headless(
        &browser,
        &dir.path().join("profile-dom"),
        &["--virtual-time-budget=10000", "--dump-dom", &url],
    );
    let dom_text = String::from_utf8_lossy(&dom.stdout);
    let expected = format!("data-images=\"{n}\" data-loaded=\"{n}\"", n = FIGURES.len());
    assert!(
        dom_text.contains(&expected),
        "not every figure decoded in Chromium (want {expected}); stderr: {}",
        String::from_utf8_lossy(&dom.stderr)
    );
    assert!(dom_text.contains(&format!("{n} of {n} figures loaded", n = FIGURES.len())));

    let shot = dir.path().join("report.png");
    let screenshot = headless(
        &browser,
        &dir.path().join("profile-shot"),
        &[
            "--window-size=1100,2400",
            &format!("--screenshot={}", shot.display()),
            &url,
        ],
    );
    let size = fs::metadata(&shot).map(|m| m.len()).unwrap_or(0);
    assert!(
        size > 20_000,
        "screenshot of {size} bytes; stderr: {}",
        String::from_utf8_lossy(&screenshot.stderr)
    );
}

#[test]
fn no_plots_writes_only_the_data() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("batch");
    report(&["run", "--no-plots"], &out);
    let mut names: Vec<String> = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    // The marker tells a later run that it may replace this folder (src/output.rs).
    assert_eq!(
        names,
        [".nullspace-output", "summary.json", "trajectory.csv"]
    );
}
