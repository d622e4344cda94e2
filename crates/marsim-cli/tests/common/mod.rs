//! Helpers shared by the end-to-end tests.

use std::process::{Command, Output};

/// Runs the `marsim` binary under test with `args`.
pub fn marsim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_marsim"))
        .args(args)
        .output()
        .expect("marsim runs")
}

/// Writes the experiment `text` to `dir/e.toml` and runs `marsim sweep` on
/// it into `dir/sweep`: the output and that directory.
#[allow(dead_code)] // each test binary compiles this module; not all sweep
pub fn sweep_file(dir: &std::path::Path, text: &str) -> (Output, std::path::PathBuf) {
    let exp = dir.join("e.toml");
    std::fs::write(&exp, text).expect("the experiment is written");
    let out = dir.join("sweep");
    let o = marsim(&[
        "sweep",
        "--experiment",
        exp.to_str().expect("a UTF-8 path"),
        "--out",
        out.to_str().expect("a UTF-8 path"),
    ]);
    (o, out)
}
