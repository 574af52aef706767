//! The report in a real browser: headless Chromium loads `report.html`, every figure decodes,
//! and a screenshot is taken; the 3D replay (WebGL through SwiftShader, no GPU) draws the robot
//! and moves with the time. Chromium runs with name resolution off, so nothing can come from the
//! network. Skipped, with a message, only when Chromium is not installed (`.ci/run` installs
//! Debian's `chromium`).

mod support;

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use support::{ROOT, nullspace};
const FIGURES: [&str; 9] = [
    "strobe_top",
    "strobe_3d",
    "tracking_errors",
    "platform_commands",
    "joint_rates",
    "joint_positions",
    "accelerations",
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
            // Offline: every host name fails to resolve.
            "--host-resolver-rules=MAP * ~NOTFOUND",
            // WebGL in software, for the replay.
            "--use-angle=swiftshader",
            "--enable-unsafe-swiftshader",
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
    // three.js, inlined, names the XHTML namespace and its own web site in a warning, and its
    // convex hull credits the code it ports: apart from those vendored files, the page holds
    // no address at all.
    let mut own = html.clone();
    for asset in ["three.min.js", "convex-hull.js"] {
        let text =
            fs::read_to_string(format!("{ROOT}/crates/nullspace-report/assets/{asset}")).unwrap();
        assert!(own.contains(&text), "report.html inlines {asset}");
        own = own.replace(&text, "");
    }
    assert!(
        !own.contains("http://") && !own.contains("https://"),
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

/// An RGB screenshot: width, height, three bytes a pixel.
struct Shot {
    width: usize,
    height: usize,
    rgb: Vec<u8>,
}

impl Shot {
    fn read(path: &Path) -> Shot {
        let bytes = fs::read(path).unwrap_or_else(|e| panic!("no {}: {e}", path.display()));
        let mut decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        decoder.set_transformations(png::Transformations::EXPAND | png::Transformations::STRIP_16);
        let mut reader = decoder.read_info().unwrap();
        let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buffer).unwrap();
        let channels = info.color_type.samples();
        let rgb = buffer[..info.line_size * info.height as usize]
            .chunks(channels)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect();
        Shot {
            width: info.width as usize,
            height: info.height as usize,
            rgb,
        }
    }

    /// The pixels of the replay's canvas: full-window, it leaves 84 pixels at the bottom for
    /// the controls and 8 on each side; a margin more is cut off.
    fn canvas(&self) -> Vec<[u8; 3]> {
        let mut out = Vec::new();
        for y in 4..self.height.saturating_sub(96) {
            for x in 12..self.width.saturating_sub(12) {
                let i = 3 * (y * self.width + x);
                out.push([self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]);
            }
        }
        out
    }
}

/// Pixels of a solver's colour in `pixels`: hue within 15 degrees of `hue`, saturated and not
/// too dark or light (the shading of the robot's shapes keeps the hue).
fn of_hue(pixels: &[[u8; 3]], hue: f64) -> usize {
    pixels
        .iter()
        .filter(|p| {
            let [r, g, b] = p.map(|c| c as f64 / 255.0);
            let (max, min) = (r.max(g).max(b), r.min(g).min(b));
            if max - min < 0.25 || max < 0.25 {
                return false;
            }
            let d = max - min;
            let h = if max == r {
                60.0 * ((g - b) / d).rem_euclid(6.0)
            } else if max == g {
                60.0 * ((b - r) / d + 2.0)
            } else {
                60.0 * ((r - g) / d + 4.0)
            };
            let off = (h - hue).abs();
            off.min(360.0 - off) < 15.0
        })
        .count()
}

#[test]
fn replay_draws_the_robots_and_follows_the_time() {
    let Some(browser) = chromium() else {
        eprintln!(
            "SKIPPED replay_draws_the_robots_and_follows_the_time: Chromium is not installed (apt-get install chromium)"
        );
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("exp2");
    report(&["compare", "robots/akasha/experiment2.toml"], &out);
    let url = format!("file://{}", out.join("report.html").display());

    let dom = headless(
        &browser,
        &dir.path().join("profile-dom"),
        &[
            "--virtual-time-budget=10000",
            "--dump-dom",
            &format!("{url}#replay&t=12"),
        ],
    );
    let dom_text = String::from_utf8_lossy(&dom.stdout);
    assert!(
        dom_text.contains("data-replay=\"ready\"") && dom_text.contains("data-time=\"12.00\""),
        "the replay did not start at t = 12 s: {}; stderr: {}",
        dom_text
            .lines()
            .find(|l| l.contains("id=\"replay\""))
            .unwrap_or("no #replay"),
        String::from_utf8_lossy(&dom.stderr)
    );

    let shoot = |hash: &str| {
        let file = dir
            .path()
            .join(format!("replay-{}.png", hash.replace(['=', '&', ','], "-")));
        let run = headless(
            &browser,
            &dir.path().join("profile-shot"),
            &[
                "--window-size=1000,700",
                "--virtual-time-budget=10000",
                &format!("--screenshot={}", file.display()),
                &format!("{url}#replay&{hash}"),
            ],
        );
        assert!(
            file.exists(),
            "no screenshot of #replay&{hash}; stderr: {}",
            String::from_utf8_lossy(&run.stderr)
        );
        Shot::read(&file).canvas()
    };
    let start = shoot("t=0");
    let end = shoot("t=30");
    for (t, pixels) in [("0", &start), ("30", &end)] {
        let background = pixels.iter().filter(|p| **p == [0xfb, 0xfb, 0xfb]).count();
        let drawn = pixels.len() - background;
        assert!(
            drawn > pixels.len() / 100,
            "t = {t}: the canvas is blank ({drawn} of {} pixels drawn)",
            pixels.len()
        );
    }
    let moved = start
        .iter()
        .zip(&end)
        .filter(|(a, b)| a.iter().zip(b.iter()).any(|(x, y)| x.abs_diff(*y) > 40))
        .count();
    assert!(
        moved > 200,
        "the replay at t = 30 s looks like t = 0 ({moved} pixels differ)"
    );
    // Each solver alone (`runs=`), in its colour of the static figures: the first (the
    // scenario's pseudo-inverse) blue, the second (qp) orange. The two runs nearly coincide,
    // so overlaid the second hides the first.
    const BLUE: f64 = 205.0;
    const ORANGE: f64 = 28.0;
    for (run, ours, other) in [(0, BLUE, ORANGE), (1, ORANGE, BLUE)] {
        let pixels = shoot(&format!("t=30&runs={run}"));
        let (mine, theirs) = (of_hue(&pixels, ours), of_hue(&pixels, other));
        assert!(
            mine > 200 && theirs < 20,
            "run {run} alone: {mine} pixels of its colour, {theirs} of the other run's"
        );
    }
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
