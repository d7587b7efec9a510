//! Helpers shared by the integration tests.
#![allow(dead_code)]
use std::process::{Command, Output};

/// Runs the `erector` binary from the crate root.
pub fn erector(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_erector"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}
