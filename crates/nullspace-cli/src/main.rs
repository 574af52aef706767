use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    // The mesh reader (mesh-loader) panics on some malformed files; the loader catches that
    // and reports the file as corrupt, so the panic's own message would only be noise.
    let report = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let in_mesh_reader = info
            .location()
            .is_some_and(|l| l.file().contains("mesh-loader-"));
        if !in_mesh_reader {
            report(info);
        }
    }));
    let cli = nullspace_cli::Cli::parse();
    match nullspace_cli::execute(cli) {
        Ok(text) => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Err(err) => {
            // A message quoting a value quotes all of it: keep each line readable.
            eprintln!("error: {}", nullspace_fmt::cap_lines(&err.to_string()));
            ExitCode::FAILURE
        }
    }
}
