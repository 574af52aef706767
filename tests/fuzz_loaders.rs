//! Fuzzing of every loader of user input: URDF, SRDF, meshes (STL, OBJ, COLLADA), robot
//! manifest, ros2_control joint_limits.yaml, scenario and trajectory expressions. Inputs are random mutations of the shipped files (byte flips, deletions,
//! duplications, interesting tokens) and random bytes; each case must return Ok or a typed
//! error — never panic, abort or hang.
//!
//! Deterministic: the seed is fixed (override with `NULLSPACE_FUZZ_SEED`, the case count with
//! `NULLSPACE_FUZZ_CASES`). A failing case prints the seed, its index and its input, and
//! writes the input to the temporary folder named in the report, to be replayed with the same
//! seed. An abort (stack overflow) cannot be caught: rerun with `NULLSPACE_FUZZ_TRACE=1` to
//! print every case before it runs and so find the one that took the process down.

use std::fs;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::{Path, PathBuf};

use nullspace_cli::scenario::Scenario;
use nullspace_kinematics::{BaseKind, MeshPoints, Robot, SrdfDocument, UrdfDocument};
use nullspace_sim::{TimeExpression, evaluate_constant};

const ROBOTS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots");
const DEFAULT_SEED: u64 = 0x5eed_2024;
const DEFAULT_CASES: usize = 4000;
/// Mutated inputs stay small so that every case is quick.
const MAX_INPUT: usize = 64 * 1024;

/// SplitMix64: tiny, deterministic, and good enough to drive mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }

    fn pick<'a, T>(&mut self, items: &'a [T]) -> &'a T {
        &items[self.below(items.len())]
    }
}

/// Tokens that have broken parsers before: extreme and non-finite numbers, quotes, markup,
/// deep nesting, empty strings and non-ASCII text.
fn interesting(rng: &mut Rng) -> String {
    #[rustfmt::skip]
    const TOKENS: &[&str] = &[
        "1e308", "-1e308", "1e309", "nan", "-nan", "inf", "-inf", "+inf", "1e-320", "0", "-0",
        "-1", "18446744073709551616", "99999999999999999999999999", "\"", "'", "\"\"", "''",
        "<", ">", "/>", "</", "]]", "]]>", "<![CDATA[", "<!--", "-->", "<?", "?>", "&", "&amp;",
        "&#0;", "&#xFFFFFFFF;", "=", "[", "]", "{", "}", "[[", ",", ".", "#", "\n", "\r\n",
        "\t", " ", "\0", "\u{feff}", "é", "∞", "🤖", "\u{202e}", "t", "pi", "(", ")", "/0", "^",
        "sqrt(-1)", "ln(0)", "1/0", "0/0", "e", "E", "name", "link", "joint", "robot", "x", "q2",
    ];
    match rng.below(9) {
        8 => {
            // Balanced and deep: past every nesting limit, in each syntax.
            let (open, close) = *rng.pick(&[("<u>", "</u>"), ("(", ")"), ("[", "]"), ("{a=", "}")]);
            let depth = rng.below(3000);
            format!("{}1{}", open.repeat(depth), close.repeat(depth))
        }
        0 => "<u>".repeat(rng.below(300)),
        1 => "(".repeat(rng.below(300)),
        2 => "[".repeat(rng.below(300)),
        3 => "]".repeat(rng.below(300)),
        4 => "9".repeat(rng.below(400)),
        _ => rng.pick(TOKENS).to_string(),
    }
}

/// One to four random edits of `input`, mostly one.
fn mutate(rng: &mut Rng, input: &[u8]) -> Vec<u8> {
    let mut bytes = input.to_vec();
    // Mostly one edit, so that many inputs stay close enough to valid to reach deep code.
    for _ in 0..*rng.pick(&[1, 1, 1, 1, 2, 2, 3, 4]) {
        let at = rng.below(bytes.len() + 1);
        match rng.below(6) {
            0 if !bytes.is_empty() => {
                let i = rng.below(bytes.len());
                bytes[i] ^= 1 << rng.below(8);
            }
            1 if !bytes.is_empty() => {
                let end = (at + 1 + rng.below(64)).min(bytes.len());
                bytes.drain(at.min(end)..end);
            }
            2 if !bytes.is_empty() => {
                let end = (at + 1 + rng.below(256)).min(bytes.len());
                let chunk = bytes[at.min(end)..end].to_vec();
                let to = rng.below(bytes.len() + 1);
                bytes.splice(to..to, chunk);
            }
            3 => {
                // Replace a number-like run by an interesting token.
                let end = (at..bytes.len())
                    .find(|&i| !bytes[i].is_ascii_alphanumeric() && bytes[i] != b'.')
                    .unwrap_or(bytes.len());
                bytes.splice(at..end, interesting(rng).into_bytes());
            }
            _ => {
                bytes.splice(at..at, interesting(rng).into_bytes());
            }
        }
    }
    bytes.truncate(MAX_INPUT);
    bytes
}

fn random_bytes(rng: &mut Rng) -> Vec<u8> {
    let len = rng.below(512);
    let printable = rng.below(2) == 0;
    (0..len)
        .map(|_| {
            let b = rng.next() as u8;
            if printable { b' ' + b % 95 } else { b }
        })
        .collect()
}

#[derive(Debug, Clone, Copy)]
enum Target {
    Urdf,
    Srdf,
    Mesh,
    Manifest,
    ManifestUrdf,
    /// A robot's ros2_control joint_limits.yaml, read through its manifest.
    JointLimits,
    Scenario,
    Expression,
}

struct Corpus {
    /// (robot folder, file name, contents) of every shipped file.
    files: Vec<(PathBuf, String, Vec<u8>)>,
    /// Expressions taken from the shipped scenarios.
    expressions: Vec<String>,
}

impl Corpus {
    fn load() -> Self {
        let mut files = Vec::new();
        let mut folders: Vec<PathBuf> = fs::read_dir(ROBOTS)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.is_dir())
            .collect();
        folders.sort();
        for folder in folders {
            let mut names: Vec<String> = fs::read_dir(&folder)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .filter(|n| {
                    [".urdf", ".toml", ".srdf", ".yaml"]
                        .iter()
                        .any(|e| n.ends_with(e))
                })
                .collect();
            if let Ok(meshes) = fs::read_dir(folder.join("meshes")) {
                names.extend(
                    meshes
                        .map(|e| format!("meshes/{}", e.unwrap().file_name().to_string_lossy()))
                        .filter(|n| is_mesh(n)),
                );
            }
            names.sort();
            for name in names {
                let text = fs::read(folder.join(&name)).unwrap();
                files.push((folder.clone(), name, text));
            }
        }
        let mut expressions: Vec<String> = files
            .iter()
            .filter(|(_, name, _)| name.ends_with(".toml"))
            .flat_map(|(_, _, text)| {
                String::from_utf8_lossy(text)
                    .split('"')
                    .skip(1)
                    .step_by(2)
                    .filter(|s| TimeExpression::parse(s, "corpus").is_ok())
                    .map(str::to_string)
                    .collect::<Vec<_>>()
            })
            .collect();
        expressions.extend(["t", "-29*pi/36", "0.5 + 0.2*t", "sin(0.4*t)^2"].map(String::from));
        Corpus { files, expressions }
    }

    fn of(&self, kind: impl Fn(&str) -> bool) -> Vec<&(PathBuf, String, Vec<u8>)> {
        self.files
            .iter()
            .filter(|(_, name, _)| kind(name))
            .collect()
    }
}

fn is_urdf(name: &str) -> bool {
    name.ends_with(".urdf")
}
fn is_srdf(name: &str) -> bool {
    name.ends_with(".srdf")
}
fn is_mesh(name: &str) -> bool {
    [".stl", ".obj", ".dae"].iter().any(|e| name.ends_with(e))
}
fn is_joint_limits(name: &str) -> bool {
    name.ends_with(".yaml")
}
fn is_manifest(name: &str) -> bool {
    name == "robot.toml"
}
/// Scenario files name a robot; the other tomls (robot.toml) do not.
fn is_scenario(name: &str) -> bool {
    name.ends_with(".toml") && name != "robot.toml"
}

/// A scratch copy of a robot folder (its mesh folder too) with `name` replaced by `bytes`.
fn stage(scratch: &Path, folder: &Path, name: &str, bytes: &[u8]) -> PathBuf {
    copy_folder(folder, scratch);
    fs::write(scratch.join(name), bytes).unwrap();
    scratch.join(name)
}

fn copy_folder(from: &Path, to: &Path) {
    for entry in fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.path().is_dir() {
            fs::create_dir_all(&target).unwrap();
            copy_folder(&entry.path(), &target);
        } else {
            fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// Feeds one input to its loader; errors are fine, only panics (and aborts) are failures.
/// Returns how far the input got, so that the summary shows the fuzzing reaches deep code.
fn feed(target: Target, bytes: &[u8], folder: &Path, name: &str, scratch: &Path) -> &'static str {
    match target {
        Target::Urdf => {
            let text = String::from_utf8_lossy(bytes);
            let Ok(doc) = UrdfDocument::parse(&text, name) else {
                return "refused";
            };
            let mut reached = "parsed";
            let root = doc.root_link().map(str::to_string);
            let links: Vec<String> = doc.robot.links.iter().map(|l| l.name.clone()).collect();
            for base in [
                BaseKind::Fixed,
                BaseKind::Unicycle,
                BaseKind::Omnidirectional,
            ] {
                for tip in links.iter().rev().take(3) {
                    let from = root.as_deref().unwrap_or(&links[0]);
                    if let Ok(robot) = Robot::from_urdf(&doc, from, tip, base) {
                        let _ = robot.neutral_configuration();
                        reached = "robot built";
                    }
                }
            }
            reached
        }
        Target::Srdf => match SrdfDocument::parse(&String::from_utf8_lossy(bytes), name) {
            Ok(_) => "parsed",
            Err(_) => "refused",
        },
        Target::Mesh => {
            let scale = [1.0, 1e-3, 1e155][bytes.len() % 3];
            match MeshPoints::parse(bytes, name.as_ref(), [scale; 3]) {
                Ok(_) => "parsed",
                Err(_) => "refused",
            }
        }
        Target::Manifest | Target::ManifestUrdf | Target::JointLimits => {
            let path = stage(scratch, folder, name, bytes);
            let manifest = if matches!(target, Target::Manifest) {
                path
            } else {
                scratch.join("robot.toml")
            };
            match Robot::from_manifest(&manifest) {
                Ok(_) => "robot built",
                Err(_) => "refused",
            }
        }
        Target::Scenario => {
            let path = stage(scratch, folder, name, bytes);
            let Ok(mut scenario) = Scenario::load(&path, &[]) else {
                return "refused";
            };
            if scenario.simulation().is_err() {
                return "loaded";
            }
            // Build, then run a few steps only: the loaders are under test, not long runs.
            scenario.spec.duration = scenario.spec.duration.min(3.0 * scenario.spec.period);
            let Ok(simulation) = scenario.simulation() else {
                return "built";
            };
            if simulation.run(|_, _| {}).is_ok() {
                "ran"
            } else {
                "built"
            }
        }
        Target::Expression => {
            let source = String::from_utf8_lossy(bytes);
            let _ = evaluate_constant(&source, "fuzz");
            let Ok(expression) = TimeExpression::parse(&source, "fuzz") else {
                return "refused";
            };
            for t in [0.0, 0.1, -1.0, 1e300, f64::NAN] {
                let _ = expression.eval(t);
            }
            "parsed"
        }
    }
}

fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
    std::env::var(name)
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

#[test]
fn loaders_survive_mutated_and_random_inputs() {
    let seed = env_or("NULLSPACE_FUZZ_SEED", DEFAULT_SEED);
    let cases = env_or("NULLSPACE_FUZZ_CASES", DEFAULT_CASES);
    let trace = std::env::var_os("NULLSPACE_FUZZ_TRACE").is_some();
    let corpus = Corpus::load();
    let urdfs = corpus.of(is_urdf);
    let manifests = corpus.of(is_manifest);
    let scenarios = corpus.of(is_scenario);
    let srdfs = corpus.of(is_srdf);
    let meshes = corpus.of(is_mesh);
    let joint_limits = corpus.of(is_joint_limits);
    for kind in [
        &urdfs,
        &manifests,
        &scenarios,
        &srdfs,
        &meshes,
        &joint_limits,
    ] {
        assert!(!kind.is_empty());
    }
    // Every mesh format is in the corpus.
    for format in [".stl", ".obj", ".dae"] {
        assert!(
            meshes.iter().any(|(_, name, _)| name.ends_with(format)),
            "{format}"
        );
    }
    let scratch = tempfile::tempdir().unwrap();
    let mut rng = Rng(seed);
    let mut failures = Vec::new();
    let mut reach: std::collections::BTreeMap<String, usize> = Default::default();
    for case in 0..cases {
        // Expressions and URDFs are cheap in-process; files staged on disk cost more.
        let target = *rng.pick(&[
            Target::Urdf,
            Target::Urdf,
            Target::Srdf,
            Target::Mesh,
            Target::Mesh,
            Target::Manifest,
            Target::ManifestUrdf,
            Target::JointLimits,
            Target::Scenario,
            Target::Scenario,
            Target::Expression,
            Target::Expression,
        ]);
        let (folder, name, original) = match target {
            Target::Urdf | Target::ManifestUrdf => rng.pick(&urdfs),
            Target::Srdf => rng.pick(&srdfs),
            Target::Mesh => rng.pick(&meshes),
            Target::Manifest => rng.pick(&manifests),
            Target::JointLimits => rng.pick(&joint_limits),
            Target::Scenario => rng.pick(&scenarios),
            Target::Expression => &urdfs[0],
        };
        let input = match (target, rng.below(10)) {
            (_, 0) => random_bytes(&mut rng),
            (Target::Expression, _) => {
                let source = rng.pick(&corpus.expressions).clone();
                mutate(&mut rng, source.as_bytes())
            }
            _ => mutate(&mut rng, original),
        };
        if trace {
            eprintln!(
                "case {case}: {target:?} {name} {:?}",
                String::from_utf8_lossy(&input)
            );
        }
        let dir = scratch.path().join(format!("case{}", case % 8));
        fs::create_dir_all(&dir).unwrap();
        let outcome = catch_unwind(AssertUnwindSafe(|| {
            feed(target, &input, folder, name, &dir)
        }));
        let panic = match outcome {
            Ok(reached) => {
                *reach.entry(format!("{target:?}: {reached}")).or_default() += 1;
                continue;
            }
            Err(panic) => panic,
        };
        {
            let message = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            let saved = scratch.path().join(format!("failure-{case}"));
            fs::write(&saved, &input).unwrap();
            let shown: String = String::from_utf8_lossy(&input).chars().take(1500).collect();
            failures.push(format!(
                "seed {seed:#x} case {case}: {target:?} ({}/{name}) panicked: {message}\ninput ({} bytes, saved to {}):\n{shown:?}",
                folder.display(),
                input.len(),
                saved.display()
            ));
        }
    }
    println!("seed {seed:#x}, {cases} cases, how far inputs got: {reach:#?}");
    if !failures.is_empty() {
        // Keep the inputs for inspection.
        let kept = scratch.keep();
        panic!(
            "{} of {cases} fuzz cases panicked (inputs kept in {}):\n\n{}",
            failures.len(),
            kept.display(),
            failures.join("\n\n")
        );
    }
}
