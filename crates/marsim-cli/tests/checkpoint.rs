//! `marsim run --checkpoint-every` and `--resume`, end to end: a run killed
//! with SIGKILL goes on from its checkpoint to the uninterrupted run's
//! digest and rows, a fork equals the same change made by `--events`, and
//! bad checkpoints or forks exit 2 having written nothing.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use common::marsim;

fn ok(args: &[&str]) -> String {
    let o = marsim(args);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert!(o.status.success(), "{args:?}: {err}");
    err
}

fn summary(dir: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

fn digest(dir: &Path) -> String {
    summary(dir)["digest"].as_str().unwrap().to_string()
}

/// The data rows of `file` (header dropped) whose first field, the step, is
/// above `after`.
fn rows_after(file: &Path, after: u64) -> Vec<String> {
    std::fs::read_to_string(file)
        .unwrap()
        .lines()
        .skip(1)
        .filter(|l| l.split(',').next().unwrap().parse::<u64>().unwrap() > after)
        .map(str::to_string)
        .collect()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn a_run_killed_after_a_checkpoint_resumes_to_the_same_digest() {
    let t = tempfile::tempdir().unwrap();
    let (killed, whole) = (t.path().join("killed"), t.path().join("whole"));
    // Deaths and food respawns draw on the RNG after the checkpoint.
    let model = ["run", "--preset", "2", "--set", "energy.loss_per_step=1.5"];
    let mut child = Command::new(env!("CARGO_BIN_EXE_marsim"))
        .args(model)
        .args(["--steps", "100000", "--checkpoint-every", "100"])
        .args(["--agents-every", "0", "--quiet", "--out", s(&killed)])
        .stdout(Stdio::null())
        .spawn()
        .unwrap();
    let ckpt = killed.join("checkpoints").join("step-300.ckpt");
    let start = Instant::now();
    while !ckpt.exists() {
        assert!(start.elapsed() < Duration::from_secs(120), "no checkpoint");
        std::thread::sleep(Duration::from_millis(20));
    }
    child.kill().unwrap(); // SIGKILL: no destructor runs
    child.wait().unwrap();
    assert!(!killed.join("summary.json").exists());

    ok(&[&model[..], &["--steps", "600", "--out", s(&whole)]].concat());
    // Resumed into the killed run's own output.
    ok(&[
        "run",
        "--resume",
        s(&ckpt),
        "--steps",
        "600",
        "--out",
        s(&killed),
    ]);
    assert_eq!(digest(&killed), digest(&whole));
    let (a, b) = (
        rows_after(&whole.join("timeseries.csv"), 300),
        rows_after(&killed.join("timeseries.csv"), 0),
    );
    assert_eq!(a.len(), 300);
    assert_eq!(a, b, "timeseries rows after the checkpoint");
    assert_eq!(
        rows_after(&whole.join("events.csv"), 300),
        rows_after(&killed.join("events.csv"), 0)
    );
    assert!(!a.is_empty() && !rows_after(&whole.join("events.csv"), 300).is_empty());
    // The totals of the whole run, not of its last 300 steps.
    for key in ["totals", "first_step_reaching", "final"] {
        assert_eq!(summary(&killed)[key], summary(&whole)[key], "{key}");
    }
    assert_eq!(summary(&killed)["resumed_from"]["step"], 300);
    // The checkpoints up to the resume are kept; the killed run's staging
    // directory is gone.
    assert!(ckpt.exists() && killed.join("checkpoints/step-100.ckpt").exists());
    let stale: Vec<_> = std::fs::read_dir(t.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(".killed.tmp-"))
        .collect();
    assert!(stale.is_empty(), "{stale:?}");
}

#[test]
fn a_fork_changes_the_digest_exactly_as_events_do() {
    let t = tempfile::tempdir().unwrap();
    let (base, fork, replay) = (t.path().join("b"), t.path().join("f"), t.path().join("r"));
    let run = [
        "run",
        "--preset",
        "2",
        "--steps",
        "400",
        "--agents-every",
        "0",
    ];
    ok(&[&run[..], &["--checkpoint-every", "150", "--out", s(&base)]].concat());
    let ckpt = base.join("checkpoints/step-150.ckpt");
    ok(&[
        "run",
        "--resume",
        s(&ckpt),
        "--set",
        "steering.g_sp=8",
        "--out",
        s(&fork),
    ]);
    let events = t.path().join("events.toml");
    std::fs::write(
        &events,
        "[[change]]\nstep = 150\nkey = \"steering.g_sp\"\nold = \"5.0\"\nnew = \"8\"\n",
    )
    .unwrap();
    ok(&[&run[..], &["--events", s(&events), "--out", s(&replay)]].concat());
    assert_eq!(digest(&fork), digest(&replay));
    assert_ne!(digest(&fork), digest(&base));
    assert_eq!(
        rows_after(&fork.join("timeseries.csv"), 0),
        rows_after(&replay.join("timeseries.csv"), 150)
    );
}

/// Runs `args`, expects exit 2 naming `needle`, and that `out` was not made.
fn refused(args: &[&str], needle: &str, out: &Path) {
    let o = marsim(args);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(!out.exists(), "{args:?} wrote {}", out.display());
}

#[test]
fn bad_checkpoints_and_forks_exit_2_and_write_nothing() {
    let t = tempfile::tempdir().unwrap();
    let base = t.path().join("b");
    ok(&[
        "run",
        "--preset",
        "2",
        "--steps",
        "60",
        "--checkpoint-every",
        "30",
        "--out",
        s(&base),
    ]);
    let ckpt = base.join("checkpoints/step-30.ckpt");
    let bytes = std::fs::read(&ckpt).unwrap();
    let out = t.path().join("out");
    let o = s(&out);
    let c = s(&ckpt);

    let damaged = |name: &str, b: &[u8]| {
        let p = t.path().join(name);
        std::fs::write(&p, b).unwrap();
        p
    };
    let truncated = damaged("truncated.ckpt", &bytes[..bytes.len() / 2]);
    refused(
        &["run", "--resume", s(&truncated), "--out", o],
        "truncated",
        &out,
    );
    let mut flipped = bytes.clone();
    flipped[bytes.len() / 2] ^= 1;
    let flipped = damaged("flipped.ckpt", &flipped);
    refused(
        &["run", "--resume", s(&flipped), "--out", o],
        "corrupted",
        &out,
    );
    let mut newer = bytes.clone();
    newer[8] += 1;
    let newer = damaged("newer.ckpt", &newer);
    refused(&["run", "--resume", s(&newer), "--out", o], "newer", &out);
    let csv = base.join("timeseries.csv");
    refused(
        &["run", "--resume", s(&csv), "--out", o],
        "not a marsim checkpoint",
        &out,
    );
    let missing = t.path().join("missing.ckpt");
    refused(
        &["run", "--resume", s(&missing), "--out", o],
        "--resume",
        &out,
    );

    // A fork may change live keys only; the rest need a new run.
    refused(
        &["run", "--resume", c, "--set", "agents.count=30", "--out", o],
        "agents.count",
        &out,
    );
    refused(
        &[
            "run",
            "--resume",
            c,
            "--set",
            "steering.g_sp=-1",
            "--out",
            o,
        ],
        "steering.g_sp",
        &out,
    );
    refused(
        &["run", "--resume", c, "--steps", "30", "--out", o],
        "--steps",
        &out,
    );
    refused(
        &["run", "--resume", c, "--preset", "3", "--out", o],
        "--preset",
        &out,
    );
    refused(
        &["run", "--resume", c, "--seed", "4", "--out", o],
        "--seed",
        &out,
    );
    refused(&["run", "--checkpoint-every", "10"], "--out", &out);
    refused(
        &["run", "--checkpoint-every", "0", "--steps", "5", "--out", o],
        "--checkpoint-every",
        &out,
    );
}
