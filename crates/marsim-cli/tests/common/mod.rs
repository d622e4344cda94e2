//! Helpers shared by the end-to-end tests.

use std::process::{Command, Output};

/// Runs the `marsim` binary under test with `args`.
pub fn marsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_marsim"))
        .args(args)
        .output()
        .expect("marsim runs")
}
