use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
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
