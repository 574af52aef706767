//! Prints every criterion result saved in `target/criterion` as one markdown table: bench id,
//! median, p99 and max per call, samples; with the statistics' meaning in a line under it.
//! Any bench of the workspace works (kinematics, solvers, control_step, task_stack, peer_k,
//! scaling); each row is that bench's latest run.
//!
//! ```sh
//! CARGO_BUILD_JOBS=1 cargo bench -p nullspace-kinematics --bench kinematics -- --warm-up-time 1 --measurement-time 2
//! cargo run --release -p nullspace-peers --example bench_table [-- FILTER ...]
//! ```
//!
//! With filters, only the benches whose id contains one of them (`fk_jacobian`,
//! `qp_bound_active/`). `CARGO_TARGET_DIR` is honoured. Where the results were read from, and
//! how old they are, goes to standard error, so that standard output is the table alone.

use nullspace_peers::estimates;

fn main() -> Result<(), String> {
    let filters: Vec<String> = std::env::args().skip(1).collect();
    let dir = estimates::criterion_dir();
    let shown = dir.canonicalize().unwrap_or_else(|_| dir.clone());
    let benches = estimates::select(estimates::saved(&dir)?, &filters);
    if benches.is_empty() {
        return Err(format!(
            "no bench in {} matches {filters:?} (run its `cargo bench` first)",
            shown.display()
        ));
    }
    print!("{}", estimates::markdown_table(&benches));
    let now = std::time::SystemTime::now();
    let written: Vec<_> = benches.iter().filter_map(|b| b.written).collect();
    let ages = match (written.iter().max(), written.iter().min()) {
        (Some(&newest), Some(&oldest)) => {
            let (newest, oldest) = (estimates::age(newest, now), estimates::age(oldest, now));
            if newest == oldest {
                format!(", written {newest} ago")
            } else {
                format!(", written {newest} to {oldest} ago")
            }
        }
        _ => String::new(),
    };
    eprintln!("{} benches from {}{ages}", benches.len(), shown.display());
    Ok(())
}
