//! What a newcomer meets first: a closed pipe, the wording of every kind of
//! bad value, TOML syntax errors, an unwritable `--out`, help that teaches,
//! and a default run whose output stays small (issue 8).

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use std::fs;
use std::process::{Command, Stdio};

mod common;

use common::{marsim, sweep_file};

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn a_closed_pipe_ends_quietly() {
    // The reader goes away before marsim writes: every write then fails
    // with EPIPE, which used to panic (exit 101).
    for args in [
        &["run", "--preset", "3", "--seed", "7", "--steps", "50"][..],
        &["config", "--explain"][..],
        &["presets"][..],
    ] {
        let mut child = Command::new(env!("CARGO_BIN_EXE_marsim"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .env("RUST_BACKTRACE", "1")
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        let o = child.wait_with_output().unwrap();
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(0), "{args:?}: {err}");
        assert!(err.is_empty(), "{args:?} printed: {err}");
    }
}

#[test]
fn every_bad_value_reads_key_value_allowed() {
    let cases = [
        (
            "agents.count=-1",
            "invalid value for `agents.count`: -1 (allowed: a whole number from 1 to 1000000)",
        ),
        (
            "agents.count=abc",
            "invalid value for `agents.count`: abc (allowed: a whole number from 1 to 1000000)",
        ),
        (
            "agents.count=0",
            "invalid value for `agents.count`: 0 (allowed: a whole number from 1 to 1000000)",
        ),
        (
            "energy.ca_reward=foo",
            "invalid value for `energy.ca_reward`: foo (allowed: one of \"band\", \"on_escape\", \"none\")",
        ),
        (
            "agents.radius=[1.0]",
            "invalid value for `agents.radius`: [1.0] (allowed: a finite number > 0 and ≤ min(field.width, field.height) / 4 = 27.5)",
        ),
        (
            "learning.g_fpmax=0",
            "invalid value for `learning.g_fp`: 5 (allowed: a finite number ≥ 0 and ≤ learning.g_fpmax = 0)",
        ),
        (
            "learning.g_colmax=1",
            "invalid value for `learning.g_col`: 5 (allowed: a finite number ≥ 0 and ≤ learning.g_colmax = 1)",
        ),
    ];
    for (set, message) in cases {
        let o = marsim(&["run", "--steps", "5", "--set", set]);
        assert_eq!(o.status.code(), Some(2), "{set}");
        // An error about the key a --set gave names that --set first, as
        // an error in a file names the file; one about another key can't.
        let key = set.split('=').next().unwrap();
        let prefix = if message.contains(&format!("`{key}`")) {
            format!("in --set {set}: ")
        } else {
            String::new()
        };
        assert_eq!(
            stderr(&o).trim(),
            format!("marsim: error: {prefix}{message}"),
            "{set}"
        );
    }
}

#[test]
fn config_and_experiment_files_use_the_same_words() {
    let t = tempfile::tempdir().unwrap();
    let cfg = t.path().join("c.toml");
    fs::write(&cfg, "[agents]\ncount = -4\n").unwrap();
    let o = marsim(&["run", "--config", cfg.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains(
            "invalid value for `agents.count`: -4 (allowed: a whole number from 1 to 1000000)"
        ),
        "{err}"
    );
    let exp = t.path().join("e.toml");
    fs::write(&exp, "seeds = [1]\nsteps = \"ten\"\n").unwrap();
    let o = marsim(&["sweep", "--experiment", exp.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains("invalid value for `steps`: \"ten\" (allowed: a whole number, 0 or more)"),
        "{err}"
    );
    fs::write(
        &exp,
        "seeds = [1]\n[set]\n\"energy.sp_reward\" = \"sometimes\"\n",
    )
    .unwrap();
    let err = stderr(&marsim(&["sweep", "--experiment", exp.to_str().unwrap()]));
    assert!(
        err.contains(
            "`energy.sp_reward`: \"sometimes\" (allowed: one of \"per_step\", \"per_point\")"
        ),
        "{err}"
    );
}

#[test]
fn an_unknown_key_names_the_key_meant_in_its_own_file_format() {
    // Issue 25, frictions 2 and 3: "did you mean", not "invalid value", and
    // an experiment file's typo offers the experiment's keys.
    let t = tempfile::tempdir().unwrap();
    let cfg = t.path().join("c.toml");
    fs::write(&cfg, "[learning]\nelow = 0.3\n").unwrap();
    let exp = t.path().join("e.toml");
    fs::write(&exp, "preset = \"2\"\nstep = 100\n").unwrap();
    let cases: [(&[&str], &str); 4] = [
        (
            &["run", "--set", "learning.elow=0.3"],
            "unknown key `learning.elow`; did you mean `learning.e_low`?",
        ),
        (
            &["run", "--config", cfg.to_str().unwrap()],
            "unknown key `learning.elow`; did you mean `learning.e_low`?",
        ),
        (
            &["sweep", "--experiment", exp.to_str().unwrap()],
            "unknown key `step`; did you mean `steps`?",
        ),
        (
            &["run", "--set", "zzzz=1"],
            "unknown key `zzzz` (allowed: a key printed by `marsim config`)",
        ),
    ];
    for (args, message) in cases {
        let o = marsim(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        let err = stderr(&o);
        assert!(err.trim().ends_with(message), "{args:?}: {err}");
        assert!(!err.contains("invalid value"), "{err}");
    }
}

#[test]
fn a_toml_syntax_error_shows_file_line_column_and_caret() {
    let t = tempfile::tempdir().unwrap();
    let cfg = t.path().join("broken.toml");
    fs::write(&cfg, "[agents]\ncount = = 3\n").unwrap();
    let o = marsim(&["run", "--config", cfg.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    let lines: Vec<&str> = err.lines().collect();
    assert!(lines.len() >= 4, "{err}");
    assert!(lines[0].contains("broken.toml"), "{err}");
    assert!(lines[0].contains("line 2, column 9"), "{err}");
    assert!(err.contains("2 | count = = 3"), "{err}");
    assert!(lines.iter().any(|l| l.trim_end().ends_with('^')), "{err}");
    assert!(!err.contains("`.`"), "no invented key: {err}");
}

#[test]
fn an_unwritable_out_exits_2_naming_the_path_given() {
    // A file where a directory must go: no permission trick, so it holds as root.
    let t = tempfile::tempdir().unwrap();
    let file = t.path().join("plain");
    fs::write(&file, "x").unwrap();
    let out = file.join("sub");
    let o = marsim(&["run", "--steps", "5", "--out", out.to_str().unwrap()]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(out.to_str().unwrap()), "{err}");
    assert!(!err.contains(".tmp-"), "no hidden path: {err}");
    // The reason in words (issue 25, friction 9), not "File exists".
    let why = format!("here: {} is not a directory)", file.display());
    assert!(err.trim().ends_with(&why), "{err}");
}

#[test]
fn a_finished_sweep_directory_says_what_to_do() {
    let t = tempfile::tempdir().unwrap();
    let exp = t.path().join("tiny.toml");
    fs::write(&exp, "seeds = [1]\nsteps = 5\nrecord_every = 5\n").unwrap();
    let dir = t.path().join("runs");
    let dir_s = dir.to_str().unwrap();
    let args = [
        "sweep",
        "--experiment",
        exp.to_str().unwrap(),
        "--out",
        dir_s,
    ];
    assert!(marsim(&args).status.success());
    let o = marsim(&[
        "sweep",
        "--experiment",
        exp.to_str().unwrap(),
        "--out",
        dir_s,
    ]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(dir_s) && err.contains("--resume"), "{err}");
    assert!(!err.contains("invalid value for `--out`"), "{err}");
}

#[cfg(feature = "gui")]
#[test]
fn gui_without_a_display_says_so_in_one_line() {
    let o = Command::new(env!("CARGO_BIN_EXE_marsim"))
        .args(["gui", "--frames", "1"])
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .output()
        .unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("no display found") && err.contains("marsim run"),
        "{err}"
    );
    // A server's way to a screenshot (issue 35, friction 9).
    assert!(err.contains("xvfb-run -a marsim gui --screenshot"), "{err}");
    assert!(!err.contains(".cargo"), "{err}");
}

#[test]
fn help_teaches_with_examples() {
    let run = String::from_utf8(marsim(&["run", "--help"]).stdout).unwrap();
    assert!(run.contains("Examples:") && run.contains("marsim run --preset 2 --out"));
    assert!(run.contains("marsim config --explain"));
    let sweep = String::from_utf8(marsim(&["sweep", "--help"]).stdout).unwrap();
    for part in [
        "[grid]",
        "replicates",
        "record_every",
        "--resume",
        "Examples:",
    ] {
        assert!(sweep.contains(part), "sweep --help lacks {part}");
    }
}

#[test]
fn config_explain_is_commented_and_runs_unchanged() {
    let o = marsim(&["config", "--preset", "3", "--explain"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    assert!(text.contains("# Map search gain G_sp"), "{text}");
    let plain = String::from_utf8(marsim(&["config", "--preset", "3"]).stdout).unwrap();
    let t = tempfile::tempdir().unwrap();
    let a = t.path().join("a.toml");
    fs::write(&a, &text).unwrap();
    // The explained file resolves to the very same configuration.
    let back = marsim(&["config", "--config", a.to_str().unwrap()]);
    assert_eq!(String::from_utf8(back.stdout).unwrap(), plain);
    let schema: serde_json::Value =
        serde_json::from_slice(&marsim(&["config", "--schema"]).stdout).unwrap();
    assert!(
        schema["$defs"]["LearningConfig"]["properties"]["e_low"]["description"]
            .as_str()
            .unwrap()
            .contains("E_low")
    );
}

#[test]
fn a_default_run_writes_at_most_one_megabyte() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("demo");
    let o = marsim(&["run", "--preset", "2", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let total: u64 = fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().metadata().unwrap().len())
        .sum();
    assert!(total <= 1 << 20, "a default run wrote {total} bytes");
    // Every step is one flag away.
    let rows = fs::read_to_string(out.join("agents.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(rows, 1 + (3000 / 50) * 20);
}

#[test]
fn the_licence_files_exist_as_cargo_toml_says() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let manifest = fs::read_to_string(root.join("Cargo.toml")).unwrap();
    assert!(manifest.contains("license = \"MIT OR Apache-2.0\""));
    assert!(!manifest.contains("example.invalid"));
    let mit = fs::read_to_string(root.join("LICENSE-MIT")).unwrap();
    assert!(mit.contains("Permission is hereby granted"));
    let apache = fs::read_to_string(root.join("LICENSE-APACHE")).unwrap();
    assert!(apache.contains("Apache License") && apache.contains("Version 2.0"));
}

/// The README's words a newcomer copies (issue 35, friction 4): the layout
/// it calls the default is the one `marsim presets` marks so, the binary is
/// put on PATH before it is used bare, and the RL snippet names only what
/// it defines.
#[test]
fn the_readme_says_what_the_code_does() {
    let readme =
        fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md")).unwrap();
    let flat = readme.split_whitespace().collect::<Vec<_>>().join(" ");
    let presets = String::from_utf8(marsim(&["presets"]).stdout).unwrap();
    let default = presets
        .lines()
        .find(|l| l.contains("(the default"))
        .and_then(|l| l.split_whitespace().next())
        .unwrap();
    assert!(
        flat.contains(&format!("(`{default}`, the default")),
        "README must name `{default}` as the default layout"
    );
    let install = flat.find("cargo install --path crates/marsim-cli").unwrap();
    let commands = flat.find("marsim run [--preset NAME").unwrap();
    assert!(install < commands, "PATH before the bare commands");
    assert!(
        !readme.contains("actions_array"),
        "the RL snippet's actions are defined"
    );
}

/// Smaller messages (issue 35, friction 9): a bad `[grid]` key names the
/// experiment file; an empty `--set` value is shown as one; `marsim
/// lineage` on a report says it is not a run's output.
#[test]
fn small_messages_say_where_and_what() {
    let t = tempfile::tempdir().unwrap();
    let (o, _) = sweep_file(
        t.path(),
        "steps = 5\nseeds = [1]\n[grid]\n\"learning.elow\" = [0.1, 0.2]\n",
    );
    let exp = t.path().join("e.toml");
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(
        err.contains(&format!("in experiment {}", exp.display())),
        "{err}"
    );
    assert!(
        err.contains("in [grid] learning.elow: unknown key"),
        "{err}"
    );
    let o = marsim(&["run", "--steps", "5", "--set", "learning.e_low="]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("invalid value for `learning.e_low`: \"\" (empty) (allowed"),
        "{}",
        stderr(&o)
    );
    let report = t.path().join("report");
    fs::create_dir(&report).unwrap();
    fs::write(report.join("report.md"), "# a report").unwrap();
    fs::write(report.join("summary.json"), "{}").unwrap();
    let o = marsim(&["lineage", report.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("the output of `marsim reproduce`, not of `marsim run`"),
        "{}",
        stderr(&o)
    );
}
