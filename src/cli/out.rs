//! The one writer of the CLI's standard output (issue 31, class 7): every line a command
//! prints goes through [`line`] (the `outln!` macro), never `println!`, which panics (exit
//! 101) when the reader has gone.
//!
//! A closed stdout (`erector run --json | head -c 10`: `EPIPE`) is a quiet stop: no
//! message, exit 141 = 128 + SIGPIPE, what a shell reports for a tool the pipe stopped
//! (`yes | head`) and the project's 128 + signal convention. Every command prints only
//! after its results are written (the run directory, the batch's table and summary), so
//! nothing is lost by stopping there. Any other write error (a full disk behind `> FILE`) is
//! an I/O failure: one line naming standard output, exit 74.
use crate::error::exit;
use std::io::Write;

/// 128 + SIGPIPE: the exit of a command whose standard output was closed.
pub const CLOSED_STDOUT: u8 = 128 + 13;

/// Writes one line to stdout; a closed pipe stops the process quietly (exit 141), any other
/// failure with one line on stderr (exit 74).
pub fn line(args: std::fmt::Arguments) {
    let mut o = std::io::stdout().lock();
    let r = o
        .write_fmt(args)
        .and_then(|_| o.write_all(b"\n"))
        .and_then(|_| o.flush());
    if let Err(e) = r {
        std::process::exit(stop_code(&e).into());
    }
}

/// The exit for a failed write to stdout, saying why unless the pipe was closed.
fn stop_code(e: &std::io::Error) -> u8 {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        return CLOSED_STDOUT;
    }
    eprintln!("error: standard output: writing the command's output: {e}");
    exit::IO
}
