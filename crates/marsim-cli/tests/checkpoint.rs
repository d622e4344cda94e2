//! `marsim run --checkpoint-every` and `--resume`, end to end: a run killed
//! with SIGKILL, or stopped by Ctrl-C, goes on from its checkpoint to the
//! uninterrupted run's files byte for byte; a fork equals the same change
//! made by `--events` and replays without its parent; bad checkpoints or
//! forks exit 2 having written nothing.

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

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// The files a finished run writes, which a resumed run must match byte
/// for byte.
const FILES: [&str; 3] = ["timeseries.csv", "events.csv", "agents.csv"];

/// summary.json without what differs between any two runs of one course:
/// the timings, and which checkpoint a resumed run went on from.
fn summary_sans_timing(dir: &Path) -> serde_json::Value {
    let mut v = summary(dir);
    let m = v.as_object_mut().unwrap();
    for key in ["wall_time_s", "agent_steps_per_s", "resumed_from"] {
        m.remove(key);
    }
    v
}

/// The checkpoints in `dir`'s output, by step.
fn checkpoints(dir: &Path) -> Vec<u64> {
    let mut steps: Vec<u64> = std::fs::read_dir(dir.join("checkpoints"))
        .map(|d| {
            d.filter_map(|e| {
                let name = e.unwrap().file_name().to_string_lossy().into_owned();
                name.strip_prefix("step-")?
                    .strip_suffix(".ckpt")?
                    .parse()
                    .ok()
            })
            .collect()
        })
        .unwrap_or_default();
    steps.sort_unstable();
    steps
}

/// Hidden files and directories (`.NAME.tmp-PID`) anywhere under `dir`.
fn hidden(dir: &Path) -> Vec<String> {
    let mut found = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let e = e.unwrap();
        let name = e.file_name().to_string_lossy().into_owned();
        if name.starts_with('.') {
            found.push(e.path().display().to_string());
        } else if e.path().is_dir() {
            found.extend(hidden(&e.path()));
        }
    }
    found
}

/// Starts `args` and SIGKILLs it once its output has the checkpoint of
/// step `at`, and then either rows past that checkpoint on disk or `wait`:
/// a kill between two checkpoints. Returns the checkpoints it left, and
/// whether rows past the checkpoint were on disk.
fn kill_after(args: &[&str], out: &Path, at: u64, wait: Duration) -> (Vec<u64>, bool) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_marsim"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let ckpt = out.join(format!("checkpoints/step-{at}.ckpt"));
    let side = out.join(format!("checkpoints/step-{at}.rows.json"));
    let start = Instant::now();
    while !ckpt.exists() {
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "no {}",
            ckpt.display()
        );
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before step {at}"
        );
        std::thread::sleep(Duration::from_millis(2));
    }
    let lengths: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(side).unwrap()).unwrap();
    let past = || {
        lengths["rows"].as_object().unwrap().iter().any(|(f, n)| {
            let now =
                std::fs::metadata(out.join("checkpoints/rows").join(f)).map_or(0, |m| m.len());
            now > n.as_u64().unwrap()
        })
    };
    let since = Instant::now();
    while !past() && since.elapsed() < wait {
        std::thread::sleep(Duration::from_millis(1));
    }
    let cut = past();
    child.kill().unwrap(); // SIGKILL: no destructor runs, no buffer is flushed
    child.wait().unwrap();
    assert!(
        !out.join("summary.json").exists(),
        "the run was done before the kill"
    );
    (checkpoints(out), cut)
}

/// Resumes `out` in place from its last checkpoint, as the README says.
fn resume_in_place(out: &Path) {
    let last = *checkpoints(out).last().unwrap();
    let ckpt = out.join(format!("checkpoints/step-{last}.ckpt"));
    ok(&["run", "--resume", s(&ckpt), "--quiet", "--out", s(out)]);
}

/// A run SIGKILLed twice (the second time in its resumed course, which
/// goes on checkpointing untold) and resumed in place each time ends with
/// the uninterrupted run's files, byte for byte. Gives whether a kill left
/// rows past its checkpoint on disk, for the resume to cut.
fn killed_twice_ends_as_the_whole_run(
    model: &[&str],
    every: u64,
    kills: [u64; 2],
    wait: Duration,
) -> bool {
    let t = tempfile::tempdir().unwrap();
    let (killed, whole) = (t.path().join("killed"), t.path().join("whole"));
    let e = every.to_string();
    let run = [model, &["--checkpoint-every", &e, "--quiet", "--out"]].concat();
    ok(&[&run[..], &[s(&whole)]].concat());

    let (left, cut) = kill_after(&[&run[..], &[s(&killed)]].concat(), &killed, kills[0], wait);
    assert!(left.iter().all(|s| s % every == 0), "{left:?}");
    let cut_again =
        resume_in_place_then_kill(&killed, left.last().copied().unwrap(), kills[1], wait);
    resume_in_place(&killed);

    for f in FILES {
        let (a, b) = (whole.join(f), killed.join(f));
        assert!(a.exists(), "{f}");
        assert!(
            std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(),
            "{model:?}: {f} differs"
        );
    }
    assert_eq!(
        summary_sans_timing(&killed),
        summary_sans_timing(&whole),
        "{model:?}"
    );
    assert_eq!(checkpoints(&killed), checkpoints(&whole));
    assert!(hidden(t.path()).is_empty(), "{:?}", hidden(t.path()));
    assert!(!killed.join("checkpoints/rows").exists());
    cut || cut_again
}

/// Resumes `out` in place from `from` and SIGKILLs the resumed run once it
/// has written the checkpoint of step `at`: written without being told
/// `--checkpoint-every` again.
fn resume_in_place_then_kill(out: &Path, from: u64, at: u64, wait: Duration) -> bool {
    let ckpt = out.join(format!("checkpoints/step-{from}.ckpt"));
    let args = ["run", "--resume", s(&ckpt), "--quiet", "--out", s(out)];
    let (left, cut) = kill_after(&args, out, at, wait);
    assert!(left.contains(&from) && left.contains(&at), "{left:?}");
    cut
}

#[test]
fn killed_runs_of_presets_1_to_3_resume_to_the_same_bytes() {
    for preset in ["1", "2", "3"] {
        let model = [
            "run",
            "--preset",
            preset,
            "--steps",
            "3000",
            "--agents-every",
            "10",
        ];
        killed_twice_ends_as_the_whole_run(&model, 300, [600, 1800], Duration::from_millis(50));
    }
}

#[test]
fn a_killed_tiled_run_of_1000_agents_resumes_to_the_same_bytes() {
    // 50 tiles of preset 2's field; agents.csv at every step, so that the
    // rows past a checkpoint reach the disk before the kill.
    let model = [
        "run",
        "--preset",
        "2",
        "--set",
        "field.tiles=[5,10]",
        "--steps",
        "300",
        "--agents-every",
        "1",
    ];
    // Up to 10 s for its rows past the checkpoint to reach the disk (the
    // 1 MB buffer fills in about ten steps; a loaded machine is slow).
    let cut = killed_twice_ends_as_the_whole_run(&model, 50, [50, 150], Duration::from_secs(10));
    assert!(
        cut,
        "no kill left rows past its checkpoint for the resume to cut"
    );
}

/// Sends SIGINT to `pid`.
fn interrupt(pid: u32) {
    let o = Command::new("kill")
        .args(["-INT", &pid.to_string()])
        .output()
        .unwrap();
    assert!(o.status.success());
}

/// Starts `args` (whose output is `out`) and waits until it is stepping.
fn started(args: &[&str], out: &Path) -> std::process::Child {
    let child = Command::new(env!("CARGO_BIN_EXE_marsim"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let staging = out.with_file_name(format!(
        ".{}.tmp-{}",
        out.file_name().unwrap().to_string_lossy(),
        child.id()
    ));
    let start = Instant::now();
    while !staging.exists() {
        assert!(start.elapsed() < Duration::from_secs(60), "not started");
        std::thread::sleep(Duration::from_millis(2));
    }
    std::thread::sleep(Duration::from_millis(200));
    child
}

#[test]
fn ctrl_c_saves_a_checkpoint_and_the_rows_and_says_how_to_go_on() {
    let t = tempfile::tempdir().unwrap();
    let (stopped, whole) = (t.path().join("stopped"), t.path().join("whole"));
    // No --checkpoint-every: Ctrl-C saves one all the same.
    let model = ["run", "--preset", "3", "--agents-every", "7"];
    let long = [&model[..], &["--steps", "100000", "--out", s(&stopped)]].concat();
    let child = started(&long, &stopped);
    interrupt(child.id());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(130), "{err}");
    let go_on = err.lines().last().unwrap().trim();
    // The command as it was invoked, to paste back.
    let invoked = format!("{} run --resume ", env!("CARGO_BIN_EXE_marsim"));
    assert!(go_on.starts_with(&invoked), "{err}");
    assert!(!err.contains("error"), "{err}");
    assert!(hidden(t.path()).is_empty(), "{:?}", hidden(t.path()));
    let at = checkpoints(&stopped);
    assert_eq!(at.len(), 1, "{at:?}");

    // Go on as told, to a shorter end than 100000 steps, and compare with
    // the run that was never stopped.
    let end = (at[0] + 500).to_string();
    let mut args: Vec<&str> = go_on.split(' ').skip(1).collect();
    args.extend(["--steps", &end, "--quiet"]);
    ok(&args);
    ok(&[
        &model[..],
        &["--steps", &end, "--quiet", "--out", s(&whole)],
    ]
    .concat());
    for f in FILES {
        let (a, b) = (whole.join(f), stopped.join(f));
        assert!(
            std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(),
            "{f} differs"
        );
    }
    assert_eq!(summary_sans_timing(&stopped), summary_sans_timing(&whole));
    // Untold, the resumed run checkpoints no more than the stopped one did.
    assert_eq!(checkpoints(&stopped), at);
}

#[test]
fn a_second_ctrl_c_exits_at_once_and_leaves_nothing_hidden() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("o");
    let args = [
        "run",
        "--preset",
        "2",
        "--steps",
        "1000000",
        "--checkpoint-every",
        "1",
    ];
    let child = started(&[&args[..], &["--out", s(&out)]].concat(), &out);
    interrupt(child.id());
    interrupt(child.id());
    let o = child.wait_with_output().unwrap();
    assert_eq!(
        o.status.code(),
        Some(130),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(hidden(t.path()).is_empty(), "{:?}", hidden(t.path()));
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
    // The fork's files hold its parent's rows before the checkpoint too.
    let (a, b) = (fork.join("timeseries.csv"), replay.join("timeseries.csv"));
    assert!(std::fs::read(a).unwrap() == std::fs::read(b).unwrap());
    assert_eq!(summary(&fork)["resumed_from"]["rows_before"], true);

    // Self-contained: with its parent gone, the fork replays to its digest.
    std::fs::remove_dir_all(&base).unwrap();
    let c = marsim_cli::commands::replay::course(&fork).unwrap();
    let mut world = c.world;
    assert_eq!(world.step_count(), 150);
    while world.step_count() < world.config().run.steps {
        for ch in c.changes.due(world.step_count()) {
            world.set_live(&ch.key, &ch.new).unwrap();
        }
        world.step();
    }
    assert_eq!(world.digest(), c.digest);
    assert_eq!(world.digest(), digest(&fork));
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
    // A damaged sidecar is named, and nothing is written.
    let side = base.join("checkpoints/step-30.rows.json");
    std::fs::write(&side, "{").unwrap();
    refused(&["run", "--resume", c, "--out", o], "sidecar", &out);
}
