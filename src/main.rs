use clap::Parser;
use erector::cli::{self, Cli, InputError};
use std::process::ExitCode;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { 2 } else { 0 };
            let _ = e.print();
            return ExitCode::from(code);
        }
    };
    match cli::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            if e.downcast_ref::<InputError>().is_some() {
                ExitCode::from(2)
            } else if let Some(f) = e.downcast_ref::<cli::RunFailed>() {
                let _ = f;
                ExitCode::from(1)
            } else {
                ExitCode::from(2)
            }
        }
    }
}
