use clap::Parser;
use erector::cli::{self, Cli};
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            // a bad command line is bad input; --help and --version are not errors
            let code = if e.use_stderr() {
                erector::error::exit::BAD_INPUT
            } else {
                erector::error::exit::OK
            };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::from(erector::error::exit_code(&e))
        }
    }
}
