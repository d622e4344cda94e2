//! `marsim lineage DIR`: lineages and copies by hand on a written events
//! file, the same from a real run, and bad files refused with exit 2.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use std::path::Path;

use common::marsim;

fn write_run(dir: &Path, agents: usize, steps: u64, events: &str) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(
        dir.join("summary.json"),
        format!("{{\"agents\": {agents}, \"steps\": {steps}}}"),
    )
    .unwrap();
    std::fs::write(
        dir.join("events.csv"),
        format!("step,event,agent,parent,parent_fitness,g_fp,g_col\n{events}"),
    )
    .unwrap();
}

#[test]
fn lineages_and_copies_by_hand() {
    let t = tempfile::tempdir().unwrap();
    // 1 and 2 copy 0 at step 5; 0 copies 3 at 9; 3 copies 1 (lineage 0 by
    // then) at 12; at 20, 1 dies without a parent (everyone died at once)
    // and founds lineage 1 again: lineages 0, 1 and 3 survive.
    write_run(
        t.path(),
        4,
        30,
        "5,death,1,0,9,1,1\n5,death,2,0,9,1,1\n9,death,0,3,7,1,1\n12,death,3,1,8,1,1\n20,death,1,,0,5,5\n",
    );
    let o = marsim(&["lineage", t.path().to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(
        err.contains("3 of 4 founding lineages survive at step 30"),
        "{err}"
    );
    let sizes = std::fs::read_to_string(t.path().join("lineages.csv")).unwrap();
    assert_eq!(
        sizes,
        "step,lineage,size\n0,0,1\n0,1,1\n0,2,1\n0,3,1\n\
         5,0,3\n5,1,0\n5,2,0\n9,0,2\n9,3,2\n12,0,3\n12,3,1\n20,0,2\n20,1,1\n"
    );
    let copies = std::fs::read_to_string(t.path().join("copies.csv")).unwrap();
    assert_eq!(
        copies,
        "step,agent,parent,from_lineage,to_lineage\n\
         5,1,0,1,0\n5,2,0,2,0\n9,0,3,0,3\n12,3,1,3,0\n20,1,,0,1\n"
    );
    for f in ["lineages.svg", "lineages.png"] {
        assert!(
            std::fs::metadata(t.path().join(f)).unwrap().len() > 1000,
            "{f}"
        );
    }
}

#[test]
fn a_real_run_accounts_for_every_agent_and_death() {
    let t = tempfile::tempdir().unwrap();
    let run = t.path().join("run");
    let o = marsim(&[
        "run",
        "--preset",
        "2",
        "--steps",
        "300",
        "--set",
        "energy.loss_per_step=1.5",
        "--agents-every",
        "0",
        "--quiet",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = t.path().join("lineage");
    let o = marsim(&[
        "lineage",
        run.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let deaths = std::fs::read_to_string(run.join("events.csv"))
        .unwrap()
        .lines()
        .count()
        - 1;
    let copies = std::fs::read_to_string(out.join("copies.csv")).unwrap();
    assert!(deaths > 20, "the run should have deaths: {deaths}");
    assert_eq!(copies.lines().count() - 1, deaths);
    // The last size of every lineage, summed, is the group.
    let mut last = [0u64; 20];
    for l in std::fs::read_to_string(out.join("lineages.csv"))
        .unwrap()
        .lines()
        .skip(1)
    {
        let f: Vec<u64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        last[f[1] as usize] = f[2];
    }
    assert_eq!(last.iter().sum::<u64>(), 20);
    assert!(
        !run.join("lineages.csv").exists(),
        "--out elsewhere leaves DIR alone"
    );
    // An earlier lineage output is replaced; a directory holding anything
    // else is refused, as `marsim run` refuses it (issue 25, friction 7).
    let again = [
        "lineage",
        run.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "-q",
    ];
    assert!(marsim(&again).status.success());
    std::fs::write(out.join("notes.txt"), "mine").unwrap();
    let o = marsim(&again);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("invalid value for `--out`"), "{err}");
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).unwrap(),
        "mine"
    );
}

#[test]
fn bad_runs_exit_2_naming_the_file_and_line() {
    let t = tempfile::tempdir().unwrap();
    for (events, needle) in [
        ("5,death,7,0,9,1,1\n", "line 2"),
        ("5,death,1,0,9,1\n", "line 2"),
        ("9,death,1,0,9,1,1\n5,death,2,0,9,1,1\n", "line 3"),
        ("x,death,1,0,9,1,1\n", "step"),
    ] {
        write_run(t.path(), 4, 30, events);
        let o = marsim(&["lineage", t.path().to_str().unwrap()]);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{events}: {err}");
        assert!(
            err.contains("events.csv") && err.contains(needle),
            "{events}: {err}"
        );
    }
    let o = marsim(&["lineage", t.path().join("none").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("summary.json"));
}
