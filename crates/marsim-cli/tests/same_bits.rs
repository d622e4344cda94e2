//! `scripts/same_bits.sh`, the check behind `scripts/pgo.sh`: the
//! profile-guided build is installed only if it gives a plain build's
//! digests, so the check must pass a binary against itself and refuse one
//! whose bits differ, a failed run and a bad command line.

#![cfg(unix)]
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn same_bits(args: &[&str]) -> Output {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scripts/same_bits.sh");
    Command::new("bash")
        .arg(script)
        .args(args)
        .output()
        .unwrap()
}

/// An executable that prints `output`, whatever it is asked.
fn fake_marsim(dir: &Path, output: &str) -> PathBuf {
    let path = dir.join("fake-marsim");
    std::fs::write(&path, format!("#!/bin/sh\necho '{output}'\n")).unwrap();
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    path
}

const RUNS: [&str; 2] = ["--preset 2 --steps 5", "--preset 1 --seed 3 --steps 5"];

#[test]
fn a_build_has_its_own_bits() {
    let bin = env!("CARGO_BIN_EXE_marsim");
    let o = same_bits(&[bin, bin, bin, "--", RUNS[0], RUNS[1]]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(0), "{err}");
}

#[test]
fn other_bits_are_refused_and_named() {
    let dir = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_marsim");
    let fake = fake_marsim(dir.path(), r#"{"digest": "0"}"#);
    let fake = fake.to_str().unwrap();
    // Against the reference, and as the binary checked.
    for pair in [[bin, fake], [fake, bin]] {
        let o = same_bits(&[pair[0], bin, pair[1], "--", RUNS[0]]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{err}");
        assert!(err.contains(RUNS[0]) && err.contains(fake), "{err}");
    }
}

#[test]
fn a_failed_run_or_a_bad_line_is_no_verdict() {
    let bin = env!("CARGO_BIN_EXE_marsim");
    for args in [
        &[bin, bin, "--", "--preset 9"][..],
        &[bin, bin, RUNS[0]][..],
        &[bin, "--", RUNS[0]][..],
        &[bin, "/no/such/marsim", "--", RUNS[0]][..],
        &[bin, bin, "--"][..],
    ] {
        let o = same_bits(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains("same_bits.sh:"), "{args:?}: {err}");
    }
}

#[test]
fn output_without_a_digest_is_no_verdict() {
    let dir = tempfile::tempdir().unwrap();
    let bin = env!("CARGO_BIN_EXE_marsim");
    for output in ["not json", r#"{"steps": 5}"#, "[1, 2]"] {
        let fake = fake_marsim(dir.path(), output);
        let o = same_bits(&[bin, fake.to_str().unwrap(), "--", RUNS[0]]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{output}: {err}");
        assert!(
            err.contains("printed no JSON with a digest"),
            "{output}: {err}"
        );
    }
}
