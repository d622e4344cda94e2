//! End-to-end tests of the `marsim` binary: outputs, determinism, and the
//! exit status and message of every kind of bad input.

#![allow(clippy::unwrap_used)] // helpers of tests: a failed unwrap is a failed test

use std::fs;
use std::io::Write;
use std::path::Path;
use std::process::{Command, Output, Stdio};

mod common;

use common::marsim;

fn marsim_stdin(args: &[&str], input: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_marsim"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("marsim runs");
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    child.wait_with_output().unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Asserts exit status 2, a message naming `key`, no panic, and no `out` dir.
fn assert_rejected(o: &Output, key: &str, out: Option<&Path>) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "status for {key}: {err}");
    assert!(err.contains(key), "message should name `{key}`: {err}");
    assert!(!err.contains("panicked"), "{err}");
    if let Some(out) = out {
        assert!(!out.exists(), "no output may be left for {key}");
        let parent = out.parent().unwrap();
        let leftovers: Vec<_> = fs::read_dir(parent)
            .unwrap()
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
            .collect();
        assert!(
            leftovers.is_empty(),
            "temporary dirs left behind: {leftovers:?}"
        );
    }
}

fn read(dir: &Path, name: &str) -> Vec<u8> {
    fs::read(dir.join(name)).unwrap()
}

#[test]
fn run_writes_all_outputs_with_the_documented_columns() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("demo");
    let o = marsim(&[
        "run",
        "--preset",
        "2",
        "--steps",
        "120",
        "--seed",
        "4",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // Not a terminal: no progress bar, just the one line saying where.
    assert_eq!(
        stderr(&o).lines().collect::<Vec<_>>(),
        [format!("marsim: wrote {}", out.display())]
    );
    let series = String::from_utf8(read(&out, "timeseries.csv")).unwrap();
    let mut lines = series.lines();
    let header = lines.next().unwrap();
    for col in [
        "step",
        "map_rate",
        "mean_energy",
        "mean_fitness",
        "deaths",
        "collisions",
    ] {
        assert!(
            header.split(',').any(|c| c == col),
            "timeseries.csv lacks {col}"
        );
    }
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 120);
    assert!(rows[119].starts_with("120,"));
    let agents = String::from_utf8(read(&out, "agents.csv")).unwrap();
    assert_eq!(
        agents.lines().next().unwrap(),
        "step,agent,x,y,heading,energy,g_fp,g_col,fitness,parent"
    );
    // Every 50 steps by default: steps 50 and 100.
    assert_eq!(agents.lines().count(), 1 + 2 * 20);
    let events = String::from_utf8(read(&out, "events.csv")).unwrap();
    assert!(events.starts_with("step,event,agent,parent"));
    let summary: serde_json::Value = serde_json::from_slice(&read(&out, "summary.json")).unwrap();
    assert_eq!(summary["seed"], 4);
    assert_eq!(summary["steps"], 120);
    assert_eq!(summary["config"]["learning"]["e_low"], 0.35);
    assert!(summary["wall_time_s"].as_f64().unwrap() >= 0.0);
    assert_eq!(summary["marsim_version"], env!("CARGO_PKG_VERSION"));
    // The final row of the time series is the summary's final state.
    let last: Vec<f64> = rows[119].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(last[1], summary["final"]["map_rate"].as_f64().unwrap());
}

#[test]
fn same_seed_same_bytes_at_any_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let wide = [
        "--set",
        "field.width=300",
        "--set",
        "field.height=300",
        "--set",
        "field.start_region.max=[290.0, 30.0]",
    ];
    // 600 agents: enough for `marsim run` to keep the pool's workers awake
    // (`awake::AGENTS_TO_SHARE`) on 2 threads; on 3 it does so only where
    // the machine has 3 cores.
    let common = [
        &[
            "run", "--preset", "3", "--steps", "150", "--seed", "9", "--agents", "600",
        ][..],
        &wide,
    ]
    .concat();
    let runs: Vec<_> = ["1", "2", "3"]
        .iter()
        .map(|t| {
            let dir = tmp.path().join(format!("threads{t}"));
            let o = marsim(
                &[
                    &common[..],
                    &["--threads", t, "--out", dir.to_str().unwrap()],
                ]
                .concat(),
            );
            assert!(o.status.success(), "{}", stderr(&o));
            dir
        })
        .collect();
    let digest = |d: &std::path::Path| {
        let s: serde_json::Value = serde_json::from_slice(&read(d, "summary.json")).unwrap();
        s["digest"].clone()
    };
    let a = &runs[0];
    for other in &runs[1..] {
        for f in ["timeseries.csv", "agents.csv", "events.csv"] {
            assert!(
                read(a, f) == read(other, f),
                "{f} differs between thread counts"
            );
        }
        assert_eq!(digest(a), digest(other));
    }
    let sa = digest(a);
    // Another seed gives another run.
    let oc = marsim(
        &[
            &[
                "run", "--preset", "3", "--steps", "150", "--seed", "10", "--agents", "300",
            ][..],
            &wide,
        ]
        .concat(),
    );
    let sc: serde_json::Value = serde_json::from_slice(&oc.stdout).unwrap();
    assert_ne!(sa, sc["digest"]);
}

#[test]
fn printed_config_runs_unchanged_and_identically() {
    let printed = marsim(&["config", "--preset", "1"]);
    assert!(printed.status.success());
    let text = String::from_utf8(printed.stdout).unwrap();
    let from_file = marsim_stdin(&["run", "--config", "-", "--steps", "80"], &text);
    let from_preset = marsim(&["run", "--preset", "1", "--steps", "80"]);
    assert!(from_file.status.success(), "{}", stderr(&from_file));
    let a: serde_json::Value = serde_json::from_slice(&from_file.stdout).unwrap();
    let b: serde_json::Value = serde_json::from_slice(&from_preset.stdout).unwrap();
    assert_eq!(a["digest"], b["digest"]);
    assert_eq!(a["config"], b["config"]);
}

#[test]
fn presets_lists_the_three_conditions() {
    let o = marsim(&["presets"]);
    let text = String::from_utf8(o.stdout).unwrap();
    for alias in ["individual", "balanced", "cooperative"] {
        assert!(text.contains(alias));
    }
}

#[test]
fn bad_keys_values_and_types_exit_2_naming_the_key() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    let o = out.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--set", "learning.nope=1"], "learning.nope"),
        (&["--set", "agents.count=\"many\""], "agents.count"),
        (&["--set", "energy.g_p=nan"], "energy.g_p"),
        (&["--set", "energy.e_max=inf"], "energy.e_max"),
        (&["--set", "field.width=-5"], "field.width"),
        (&["--set", "field.width=1e12"], "field.width"),
        (&["--agents", "0"], "--agents"),
        (&["--agents", "1000000000000"], "--agents"),
        (&["--steps", "0"], "--steps"),
        (&["--steps", "-5"], "from 1 to 100000000"),
        (&["--seed", "-1"], "--seed"),
        (&["--set", "learning.e_low=0.99"], "learning.e_low"),
        (
            &["--set", "field.obstacles[0].vertices=[[1.0,1.0],[2.0,2.0]]"],
            "field.obstacles",
        ),
        (
            &["--set", "food.positions=[[70.0, 160.0]]"],
            "food.positions[0]",
        ),
        (&["--agents", "2000"], "agents.count"),
        (&["--set", "field.tiles=[0, 3]"], "field.tiles"),
        (&["--set", "field.tiles=[400, 400]"], "field.tiles"),
        (&["--set", "field.tiles=[2]"], "field.tiles"),
        (&["--set", "field.tiles=[2.5, 2]"], "field.tiles"),
        (&["--threads", "0"], "--threads"),
        (&["--preset", "7"], "preset"),
        (&["--set", "novalue"], "--set"),
        (&["--config", "/definitely/not/here.toml"], "--config"),
    ];
    for (extra, key) in cases {
        let steps: &[&str] = if extra.contains(&"--steps") {
            &[]
        } else {
            &["--steps", "5"]
        };
        let args = [&["run"][..], steps, extra, &["--out", o]].concat();
        assert_rejected(&marsim(&args), key, Some(&out));
    }
}

#[test]
fn bad_config_files_exit_2() {
    let cases = [
        ("[agents]\ncount = 20\nfoo = 1\n", "foo"),
        ("[agents]\ncount = \"twenty\"\n", "agents.count"),
        ("[field]\nwidth = nan\n", "field.width"),
        (
            "[field]\n[[field.obstacles]]\nvertices = [[10.0, 10.0], [20.0, 20.0], [20.0, 10.0], [10.0, 20.0]]\n",
            "field.obstacles[0].vertices",
        ),
        (
            "[[field.obstacles]]\nvertices = [[90.0, 90.0], [300.0, 90.0], [100.0, 95.0]]\n",
            "field.obstacles[0].vertices[1]",
        ),
        ("[learning]\ne_low = 0.9\ne_high = 0.5\n", "learning.e_low"),
        ("this is not toml", "line 1, column 6"),
    ];
    for (text, key) in cases {
        let o = marsim_stdin(&["run", "--config", "-", "--steps", "5"], text);
        assert_rejected(&o, key, None);
    }
}

#[test]
fn endless_or_binary_input_files_are_refused_not_read_whole() {
    // /dev/zero never ends: each reader stops at its bound and says so.
    let tmp = tempfile::tempdir().unwrap();
    let exp = tmp.path().join("exp.toml");
    fs::write(&exp, "config = \"/dev/zero\"\nsteps = 5\nseeds = [1]\n").unwrap();
    let binary = tmp.path().join("binary.toml");
    fs::write(&binary, [0xff, 0xfe, 0x00]).unwrap();
    let out = tmp.path().join("never");
    let o = out.to_str().unwrap();
    let cases: [(Vec<&str>, &str); 5] = [
        (
            vec!["run", "--steps", "5", "--events", "/dev/zero"],
            "`--events`: /dev/zero (allowed: a file of at most",
        ),
        (
            vec!["run", "--steps", "5", "--config", "/dev/zero"],
            "`--config`: /dev/zero (allowed: a file of at most",
        ),
        (
            vec!["sweep", "--experiment", "/dev/zero", "--out", o],
            "`--experiment`: /dev/zero (allowed: a file of at most",
        ),
        (
            vec!["sweep", "--experiment", exp.to_str().unwrap(), "--out", o],
            "`config`: /dev/zero (allowed: a file of at most",
        ),
        (
            vec!["run", "--steps", "5", "--events", binary.to_str().unwrap()],
            "not UTF-8 text",
        ),
    ];
    for (args, needle) in cases {
        let r = marsim(&args);
        assert_eq!(r.status.code(), Some(2), "{args:?}");
        assert!(stderr(&r).contains(needle), "{args:?}: {}", stderr(&r));
        assert!(!out.exists());
    }
}

#[test]
fn existing_foreign_directory_is_never_replaced() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("mine");
    fs::create_dir(&out).unwrap();
    fs::write(out.join("thesis.tex"), "precious").unwrap();
    let o = marsim(&["run", "--steps", "5", "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--out"));
    assert_eq!(
        fs::read_to_string(out.join("thesis.tex")).unwrap(),
        "precious"
    );
    // An earlier marsim output is replaced whole.
    let ours = tmp.path().join("ours");
    assert!(
        marsim(&["run", "--steps", "5", "--out", ours.to_str().unwrap()])
            .status
            .success()
    );
    assert!(
        marsim(&["run", "--steps", "6", "--out", ours.to_str().unwrap()])
            .status
            .success()
    );
    assert_eq!(
        String::from_utf8(read(&ours, "timeseries.csv"))
            .unwrap()
            .lines()
            .count(),
        7
    );
    // A file marsim did not write, put into its output, makes it the
    // user's: refused, and named.
    fs::write(ours.join("notes.txt"), "mine").unwrap();
    let o = marsim(&["run", "--steps", "5", "--out", ours.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("holds files `marsim run` did not write: notes.txt (allowed"),
        "{}",
        stderr(&o)
    );
    assert_eq!(fs::read_to_string(ours.join("notes.txt")).unwrap(), "mine");
}

/// Every command that takes `--out` follows one rule: it writes over its
/// own output only, and refuses another command's, naming that command.
#[test]
fn no_command_replaces_another_commands_output() {
    let tmp = tempfile::tempdir().unwrap();
    let run = tmp.path().join("run");
    let run_s = run.to_str().unwrap();
    assert!(
        marsim(&["run", "--steps", "5", "--out", run_s])
            .status
            .success()
    );
    let before = read(&run, "summary.json");
    let exp = tmp.path().join("exp.toml");
    fs::write(&exp, "steps = 5\nreplicates = 1\n").unwrap();
    let refused = |args: &[&str], needle: &str| {
        let o = marsim(args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{args:?}: {}", stderr(&o));
    };
    refused(
        &["reproduce", "--seeds", "1", "--steps", "10", "--out", run_s],
        "holds the output of `marsim run` (allowed: a new or empty directory, or an earlier `marsim reproduce` output to replace)",
    );
    refused(
        &[
            "sweep",
            "--experiment",
            exp.to_str().unwrap(),
            "--out",
            run_s,
        ],
        "holds the output of `marsim run`",
    );
    // The run is as it was: the same files, the same bytes.
    assert_eq!(read(&run, "summary.json"), before);
    let mut names: Vec<_> = fs::read_dir(&run)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    assert_eq!(
        names,
        ["agents.csv", "events.csv", "summary.json", "timeseries.csv"]
    );
    // A lineage may go into a run's output (its default place).
    assert!(
        marsim(&["lineage", run_s, "--out", run_s, "--quiet"])
            .status
            .success()
    );
    // A report is refused by run and lineage alike.
    let report = tmp.path().join("report");
    let report_s = report.to_str().unwrap();
    fs::create_dir(&report).unwrap();
    fs::write(report.join("report.md"), "# a report").unwrap();
    fs::write(report.join("summary.json"), "{}").unwrap();
    refused(
        &["run", "--steps", "5", "--out", report_s],
        "holds the output of `marsim reproduce`",
    );
    refused(
        &["lineage", run_s, "--out", report_s],
        "holds the output of `marsim reproduce` (allowed: a new or empty directory, a `marsim run` output, or an earlier `marsim lineage` output)",
    );
    assert_eq!(
        fs::read_to_string(report.join("report.md")).unwrap(),
        "# a report"
    );
}

#[test]
fn too_many_agent_rows_are_refused_before_running() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("big");
    let o = marsim(&[
        "run",
        "--steps",
        "100000000",
        "--agents",
        "20",
        "--agents-every",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_rejected(&o, "--agents-every", Some(&out));
}

#[test]
fn quiet_runs_and_sweeps_print_nothing_but_errors() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("q");
    let o = marsim(&[
        "run",
        "--steps",
        "5",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success() && o.stderr.is_empty(), "{}", stderr(&o));
    assert!(out.join("summary.json").is_file());
    let loud = marsim(&[
        "run",
        "--steps",
        "5",
        "--out",
        tmp.path().join("l").to_str().unwrap(),
    ]);
    assert!(
        stderr(&loud).contains("wrote"),
        "without --quiet the run says where it wrote"
    );
    let exp = tmp.path().join("e.toml");
    fs::write(&exp, "steps = 5\nseeds = [1, 2]\n").unwrap();
    let s = marsim(&[
        "sweep",
        "--quiet",
        "--experiment",
        exp.to_str().unwrap(),
        "--out",
        tmp.path().join("s").to_str().unwrap(),
    ]);
    assert!(s.status.success() && s.stderr.is_empty(), "{}", stderr(&s));
    let bad = marsim(&["run", "--quiet", "--steps", "0"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("--steps"), "errors still print");
}
