//! End-to-end tests of `marsim sweep` and `marsim reproduce`: tidy tables,
//! identical bytes at any thread count, resuming, and bad input.

#![allow(clippy::unwrap_used)] // helpers of tests: a failed unwrap is a failed test

mod common;

use std::fs;
use std::path::Path;
use std::process::Output;

use common::marsim;

fn ok(o: &Output) {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

const EXPERIMENT: &str = r#"preset = "2"
steps = 60
record_every = 20
seeds = [3, 4]
[grid]
preset = ["1", "3"]
"learning.fp_rule" = ["three_band", "two_band"]
"food.respawn_region" = [{ min = [50.0, 50.0], max = [100.0, 100.0] }]
"#;

fn write_experiment(dir: &Path) -> String {
    let p = dir.join("exp.toml");
    fs::write(&p, EXPERIMENT).unwrap();
    p.to_string_lossy().into_owned()
}

#[test]
fn sweep_writes_tidy_tables_identical_at_any_thread_count() {
    let t = tempfile::tempdir().unwrap();
    let exp = write_experiment(t.path());
    let (a, b) = (t.path().join("a"), t.path().join("b"));
    ok(&marsim(&[
        "sweep",
        "--experiment",
        &exp,
        "--out",
        a.to_str().unwrap(),
        "--threads",
        "1",
    ]));
    ok(&marsim(&[
        "sweep",
        "--experiment",
        &exp,
        "--out",
        b.to_str().unwrap(),
        "--threads",
        "2",
    ]));
    for f in ["timeseries.csv", "summary.csv"] {
        assert_eq!(
            fs::read(a.join(f)).unwrap(),
            fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
    let series = fs::read_to_string(a.join("timeseries.csv")).unwrap();
    let mut lines = series.lines();
    assert_eq!(
        lines.next().unwrap(),
        "run,seed,food.respawn_region,learning.fp_rule,preset,step,map_rate,mean_energy,mean_fitness,min_fitness,max_fitness,mean_g_fp,mean_g_col,deaths,collisions,blocked_wall,blocked_agent,in_danger,food_visits,new_points,unsearched_points"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    // 4 grid points × 2 seeds × 3 recorded steps; the quoted table spans 4 commas.
    assert_eq!(rows.len(), 4 * 2 * 3);
    let first = &rows[0];
    assert_eq!((first[0], first[1]), ("0", "3"));
    assert_eq!((first[6], first[7], first[8]), ("three_band", "1", "20"));
    let last = rows.last().unwrap();
    assert_eq!((last[0], last[1], last[7], last[8]), ("7", "4", "3", "60"));
    // Run 1 (preset 1, three_band, seed 4) is exactly `marsim run --seed 4`.
    let single = t.path().join("single");
    ok(&marsim(&[
        "run",
        "--preset",
        "1",
        "--seed",
        "4",
        "--steps",
        "60",
        "--set",
        "food.respawn_region={ min = [50.0, 50.0], max = [100.0, 100.0] }",
        "--set",
        "learning.fp_rule=three_band",
        "--out",
        single.to_str().unwrap(),
        "--agents-every",
        "0",
    ]));
    let summary: serde_json::Value =
        serde_json::from_slice(&fs::read(single.join("summary.json")).unwrap()).unwrap();
    let sweep_summary = fs::read_to_string(a.join("summary.csv")).unwrap();
    let run1 = sweep_summary.lines().nth(2).unwrap();
    assert!(run1.starts_with("1,4,"), "{run1}");
    assert!(
        run1.ends_with(summary["digest"].as_str().unwrap()),
        "{run1}"
    );
    let manifest: serde_json::Value =
        serde_json::from_slice(&fs::read(a.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["runs"], 8);
    assert_eq!(manifest["experiment"], EXPERIMENT);
    assert!(manifest["started_at"].as_str().unwrap().starts_with("20"));
}

#[test]
fn an_interrupted_sweep_resumes_without_redoing_finished_runs() {
    let t = tempfile::tempdir().unwrap();
    let exp = write_experiment(t.path());
    let out = t.path().join("s");
    let o = out.to_str().unwrap();
    ok(&marsim(&["sweep", "--experiment", &exp, "--out", o]));
    let whole = fs::read(out.join("timeseries.csv")).unwrap();
    // Simulate a kill: three runs unfinished, a half-written part, no tables.
    for id in [1, 4, 6] {
        fs::remove_file(out.join(format!("runs/{id:06}.json"))).unwrap();
    }
    fs::write(out.join("runs/.000004.csv.tmp-999"), "half").unwrap();
    fs::remove_file(out.join("timeseries.csv")).unwrap();
    let kept = fs::metadata(out.join("runs/000000.json"))
        .unwrap()
        .modified()
        .unwrap();
    // Without --resume the sweep is refused; with it, only 3 runs are done.
    let refused = marsim(&["sweep", "--experiment", &exp, "--out", o]);
    assert_eq!(refused.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&refused.stderr).contains("--resume"));
    let resumed = marsim(&["sweep", "--experiment", &exp, "--out", o, "--resume"]);
    ok(&resumed);
    assert!(String::from_utf8_lossy(&resumed.stderr).contains("(3 to do)"));
    assert_eq!(fs::read(out.join("timeseries.csv")).unwrap(), whole);
    assert_eq!(
        fs::metadata(out.join("runs/000000.json"))
            .unwrap()
            .modified()
            .unwrap(),
        kept
    );
    assert!(!out.join("runs/.000004.csv.tmp-999").exists());
    // A changed experiment may not resume into the same directory.
    fs::write(
        t.path().join("exp.toml"),
        EXPERIMENT.replace("steps = 60", "steps = 80"),
    )
    .unwrap();
    let changed = marsim(&["sweep", "--experiment", &exp, "--out", o, "--resume"]);
    assert_eq!(changed.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&changed.stderr).contains("different experiment"));
}

#[test]
fn bad_experiments_exit_2_naming_the_key_and_write_nothing() {
    let t = tempfile::tempdir().unwrap();
    for (text, key) in [
        (
            "seeds = [1]\n[grid]\n\"learning.e_low\" = [0.3, 7.0]",
            "learning.e_low",
        ),
        ("replicates = 0", "replicates"),
        ("seeds = [1]\nrecord_every = 0", "record_every"),
        ("seeds = [1]\n[grid]\npreset = [\"1\", \"x\"]", "preset"),
        ("seeds = [1]\nsteps = -1", "steps"),
        (
            "seeds = [1]\n[grid]\n\"agents.count\" = [100000000]",
            "agents.count",
        ),
        ("this is not toml", "experiment"),
    ] {
        let p = t.path().join("bad.toml");
        fs::write(&p, text).unwrap();
        let out = t.path().join("out");
        let o = marsim(&[
            "sweep",
            "--experiment",
            p.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{text}: {err}");
        assert!(err.contains(key), "{text}: {err}");
        assert!(!err.contains("panicked"), "{err}");
        assert!(!out.exists(), "{text}: nothing may be written");
    }
    let o = marsim(&["sweep", "--experiment", "/nonexistent.toml"]);
    assert_eq!(o.status.code(), Some(2));
    for (args, key) in [
        (vec!["reproduce", "--seeds", "0"], "--seeds"),
        (vec!["reproduce", "--steps", "3"], "--steps"),
        (
            vec!["reproduce", "--set", "energy.e_max=-1"],
            "energy.e_max",
        ),
        (vec!["reproduce", "--threads", "0"], "--threads"),
    ] {
        let o = marsim(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&o.stderr).contains(key), "{args:?}");
    }
}

#[test]
fn reproduce_writes_the_report_plots_and_tables() {
    let t = tempfile::tempdir().unwrap();
    let out = t.path().join("rep");
    let o = marsim(&[
        "reproduce",
        "--seeds",
        "2",
        "--steps",
        "100",
        "--out",
        out.to_str().unwrap(),
    ]);
    ok(&o);
    // The status goes to standard error, as `marsim run` prints it.
    assert!(
        o.stdout.is_empty(),
        "{}",
        String::from_utf8_lossy(&o.stdout)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("claims hold"));
    let quiet = t.path().join("quiet");
    let q = marsim(&[
        "reproduce",
        "--seeds",
        "1",
        "--steps",
        "20",
        "--quiet",
        "--out",
        quiet.to_str().unwrap(),
    ]);
    ok(&q);
    assert!(
        q.stdout.is_empty() && q.stderr.is_empty(),
        "--quiet prints nothing"
    );
    assert!(quiet.join("report.md").is_file());
    for f in [
        "report.md",
        "map_rate.png",
        "map_rate.svg",
        "fitness.png",
        "fitness.svg",
        "g_fp.png",
        "g_fp.svg",
        "field.png",
        "field.svg",
        "gains.png",
        "gains.svg",
        "summary.csv",
        "bands.csv",
        "summary.json",
    ] {
        assert!(fs::metadata(out.join(f)).unwrap().len() > 100, "{f}");
    }
    let png = fs::read(out.join("map_rate.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    let report = fs::read_to_string(out.join("report.md")).unwrap();
    // A verdict cell reads "yes" or "**no**" (or "**no** (tie)") and its
    // support in brackets, a share in [0, 1]; the "Other reading" cell
    // names the second reading before its verdict, so it is not one.
    let verdicts = |l: &str| {
        l.split('|')
            .filter(|c| {
                let c = c.trim();
                let Some((verdict, rest)) = c.rsplit_once(" (") else {
                    return false;
                };
                let support = rest.strip_suffix(')').and_then(|x| x.parse::<f64>().ok());
                matches!(verdict, "yes" | "**no**" | "**no** (tie)")
                    && support.is_some_and(|x| (0.0..=1.0).contains(&x))
            })
            .count()
    };
    let rows: Vec<&str> = report.lines().filter(|l| verdicts(l) > 0).collect();
    assert_eq!(
        rows.len(),
        18,
        "one verdict per claim: 16 primary, 2 second readings"
    );
    assert!(rows.iter().all(|l| verdicts(l) == 1), "{rows:#?}");
    // issue 35: each claim's margin, with its unit, beside the verdict
    // ("+0.30 × 10 fitness").
    let margin = |l: &str| {
        l.split('|').any(|c| {
            let c = c.trim();
            c.split_once(" × ").is_some_and(|(m, unit)| {
                m.replace('−', "-").parse::<f64>().is_ok() && !unit.is_empty()
            })
        })
    };
    assert!(rows.iter().all(|l| margin(l)), "{rows:#?}");
    assert!(report.contains("## Model health"));
    assert!(
        report.contains("`1-plateau`: "),
        "the other reading beside its primary"
    );
    // The links to MODEL.md and the calibration notes resolve from where
    // the report was written.
    for name in ["MODEL.md", "README.md"] {
        let link = report
            .split("](")
            .filter_map(|r| r.split(')').next())
            .find(|l| l.ends_with(name))
            .unwrap_or_else(|| panic!("a link to {name}"));
        assert!(out.join(link).is_file(), "{link} from {}", out.display());
    }
    // Each claim's support in summary.json is a share in [0, 1], and the
    // firm count is among those that hold.
    let v: serde_json::Value =
        serde_json::from_slice(&fs::read(out.join("summary.json")).unwrap()).unwrap();
    for c in v["claims"].as_array().unwrap() {
        let s = c["support"].as_f64().expect("every claim has a support");
        assert!((0.0..=1.0).contains(&s), "{c}");
        // The part that sets the margin has a unit of its own (a claim's
        // units list as many as its test has parts).
        assert!(
            c["margin_unit"].as_str().is_some_and(|u| !u.is_empty()),
            "{c}"
        );
    }
    assert!(v["claims_holding_firmly"].as_u64() <= v["claims_holding"].as_u64());
    assert_eq!(v["bootstrap_resamples"], 1000);
    let bands = fs::read_to_string(out.join("bands.csv")).unwrap();
    assert_eq!(bands.lines().count(), 1 + 3 * 100);
    let summary = fs::read_to_string(out.join("summary.csv")).unwrap();
    assert_eq!(summary.lines().count(), 1 + 3 * 2);
}

#[test]
fn reproduce_score_prints_every_verdict_and_writes_nothing() {
    let t = tempfile::tempdir().unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_marsim"))
        .args(["reproduce", "--seeds", "2", "--steps", "60", "--score"])
        .current_dir(t.path())
        .output()
        .unwrap();
    ok(&o);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let claims = v["claims"].as_array().unwrap();
    assert_eq!(claims.len(), 18);
    let primary = |c: &&serde_json::Value| c["primary"] == true;
    assert_eq!(claims.iter().filter(primary).count(), 16);
    let held = claims
        .iter()
        .filter(primary)
        .filter(|c| c["holds"] == true)
        .count();
    assert_eq!(v["claims_holding"], held, "the headline counts primaries");
    for c in claims.iter().filter(|c| !primary(c)) {
        let of = c["reading_of"]
            .as_str()
            .expect("a second reading names its primary");
        assert!(claims.iter().any(|p| p["id"] == of && primary(&p)), "{c}");
    }
    for c in claims {
        let m = c["margin"].as_f64().expect("every margin is a number");
        // A claim that holds never has a negative margin.
        assert!(c["holds"] == false || m >= 0.0, "{c}");
    }
    assert_eq!(
        fs::read_dir(t.path()).unwrap().count(),
        0,
        "nothing written"
    );
}

#[test]
fn run_replays_live_changes_from_an_events_file() {
    let t = tempfile::tempdir().unwrap();
    let digest = |args: &[&str]| -> String {
        let o = marsim(args);
        ok(&o);
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        v["digest"].as_str().unwrap().to_string()
    };
    let ev = t.path().join("events.toml");
    let e = ev.to_str().unwrap();
    // A change before step 1 is the same as starting with the value.
    fs::write(
        &ev,
        "[[change]]\nstep = 0\nkey = \"steering.g_sp\"\nold = \"5.0\"\nnew = \"7.0\"\n",
    )
    .unwrap();
    let base = ["run", "--steps", "60", "--agents-every", "0"];
    let with_events = digest(&[&base[..], &["--events", e]].concat());
    assert_eq!(
        with_events,
        digest(&[&base[..], &["--set", "steering.g_sp=7.0"]].concat())
    );
    // Later, it differs from both.
    fs::write(
        &ev,
        "[[change]]\nstep = 30\nkey = \"steering.g_sp\"\nold = \"5.0\"\nnew = \"7.0\"\n",
    )
    .unwrap();
    let later = digest(&[&base[..], &["--events", e]].concat());
    assert_ne!(later, with_events);
    assert_ne!(later, digest(&base));
    for (text, key) in [
        (
            "[[change]]\nstep = 3\nkey = \"agents.count\"\nold = \"20\"\nnew = \"30\"\n",
            "change[0].key",
        ),
        (
            "[[change]]\nstep = 3\nkey = \"learning.e_low\"\nold = \"0.35\"\nnew = \"3.0\"\n",
            "learning.e_low",
        ),
        (
            "[[change]]\nstep = 99\nkey = \"energy.g_p\"\nold = \"0\"\nnew = \"0.01\"\n",
            "change[0].step",
        ),
        ("[[change]]\nstep = 3\n", "change"),
        (
            "[[change]]\nstep = 3\nkey = \"energy.g_p\"\nold = \"0.5\"\nnew = \"0.01\"\n",
            "change[0].old",
        ),
    ] {
        fs::write(&ev, text).unwrap();
        let o = marsim(&[&base[..], &["--events", e]].concat());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{text}: {err}");
        assert!(err.contains(key), "{text}: {err}");
    }
}

/// Ctrl-C stops a sweep with what is done and the command that finishes it
/// (issue 35, friction 6: it used to exit 130 saying nothing); the sweep
/// so finished has the tables of one never stopped.
#[test]
fn ctrl_c_stops_a_sweep_and_says_how_to_finish_it() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let t = tempfile::tempdir().unwrap();
    let exp = t.path().join("long.toml");
    fs::write(
        &exp,
        "preset = \"2\"\nsteps = 1500\nrecord_every = 100\nreplicates = 12\n",
    )
    .unwrap();
    let (out, whole) = (t.path().join("s"), t.path().join("whole"));
    let args = [
        "sweep",
        "--experiment",
        exp.to_str().unwrap(),
        "--threads",
        "2",
    ];
    let child = Command::new(env!("CARGO_BIN_EXE_marsim"))
        .args(args)
        .args(["--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Once a run is done, Ctrl-C.
    let start = Instant::now();
    while fs::read_dir(out.join("runs")).map_or(0, |d| d.count()) == 0 {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "no run finished"
        );
        std::thread::sleep(Duration::from_millis(5));
    }
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .output()
        .unwrap();
    assert!(kill.status.success());
    let o = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("runs done; finish with:"), "{err}");
    let finish = err.lines().last().unwrap().trim();
    assert!(
        finish.starts_with(&format!(
            "{} sweep --experiment ",
            env!("CARGO_BIN_EXE_marsim")
        )) && finish.ends_with(" --resume"),
        "{err}"
    );
    assert!(
        !out.join("summary.csv").exists(),
        "the sweep had finished: {err}"
    );
    let mut again: Vec<&str> = finish.split(' ').skip(1).collect();
    again.push("--quiet");
    ok(&marsim(&again));
    ok(&marsim(
        &[&args[..], &["--quiet", "--out", whole.to_str().unwrap()]].concat(),
    ));
    for f in ["timeseries.csv", "summary.csv"] {
        let strip = |p: &Path| {
            // wall_time_s differs between the two; the rest must not.
            let text = fs::read_to_string(p.join(f)).unwrap();
            let cols: Vec<&str> = text.lines().next().unwrap().split(',').collect();
            let wall = cols.iter().position(|c| *c == "wall_time_s");
            text.lines()
                .map(|l| {
                    let mut v: Vec<&str> = l.split(',').collect();
                    if let Some(w) = wall {
                        v.remove(w);
                    }
                    v.join(",")
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(strip(&out), strip(&whole), "{f} differs");
    }
}
