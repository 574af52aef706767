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
            eprintln!("error: {err}");
            ExitCode::FAILURE
        }
    }
}
