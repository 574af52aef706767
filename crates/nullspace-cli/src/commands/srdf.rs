//! `nullspace srdf`: an SRDF for a robot without one (`nullspace_objectives::generate_srdf`).

use std::fmt::Write as _;
use std::path::Path;

use nullspace_kinematics::{KinematicModel, Robot};

use nullspace_objectives::{DisableReason, generate_srdf};

use crate::CliError;

/// The most configurations `--samples` may ask for (a million: minutes on a large robot).
pub const MAX_SAMPLES: usize = 1_000_000;

/// Samples `robot`, writes the SRDF to `out` (through a file beside it, renamed when whole) and
/// returns what it found, for the terminal.
pub fn write_srdf(
    robot: &Robot,
    source: &Path,
    out: &Path,
    samples: usize,
    seed: u64,
) -> Result<String, CliError> {
    if samples == 0 || samples > MAX_SAMPLES {
        return Err(CliError::Option {
            option: "--samples",
            message: format!("is {samples}; it must lie in 1..={MAX_SAMPLES}"),
        });
    }
    let generated = generate_srdf(robot, samples, seed).map_err(|e| CliError::Option {
        option: "ROBOT",
        message: e.to_string(),
    })?;
    let xml = generated.to_xml(robot.name(), &source.display().to_string());
    let name = out
        .file_name()
        .map_or_else(|| "srdf".into(), |n| n.to_string_lossy().into_owned());
    let staging = out.with_file_name(format!(".{name}.partial"));
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| CliError::Io { path, source }
    };
    std::fs::write(&staging, xml).map_err(io(&staging))?;
    if let Err(e) = std::fs::rename(&staging, out) {
        let _ = std::fs::remove_file(&staging);
        return Err(io(out)(e));
    }
    let mut text = String::new();
    let count = |reason: DisableReason| {
        generated
            .disabled
            .iter()
            .filter(|p| p.reason == reason)
            .count()
    };
    let _ = writeln!(
        text,
        "wrote {}: {} pairs disabled ({} adjacent, {} default, {} always, {} never) over {samples} configurations (seed {seed}); {} pairs left to check:",
        out.display(),
        generated.disabled.len(),
        count(DisableReason::Adjacent),
        count(DisableReason::Default),
        count(DisableReason::Always),
        count(DisableReason::Never),
        generated.checked.len()
    );
    for [a, b] in &generated.checked {
        let _ = writeln!(text, "  {a} - {b}");
    }
    Ok(text)
}
