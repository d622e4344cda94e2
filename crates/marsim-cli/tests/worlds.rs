//! The named worlds (issue 34): `--world printed` runs everywhere a preset
//! does, as the configuration `marsim config --world printed` prints, and a
//! bad name, or a world beside a configuration file, is refused.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use std::fs;

mod common;

use common::{marsim, sweep_file};

fn digest(o: &std::process::Output) -> String {
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    v["digest"].as_str().unwrap().to_string()
}

#[test]
fn a_printed_run_is_the_run_of_its_printed_configuration() {
    let t = tempfile::tempdir().unwrap();
    let cfg = t.path().join("printed.toml");
    let o = marsim(&["config", "--world", "printed", "--preset", "3"]);
    assert!(o.status.success());
    let text = String::from_utf8(o.stdout).unwrap();
    // The readings in their printed forms.
    for line in [
        "initial_energy = 100.0",
        "fp_rule = \"two_band\"",
        "col_rule = \"printed\"",
        "select = \"fitness\"",
        "restart = \"in_place\"",
        "fitness_weights = \"linear\"",
        "wall_sense = \"walls\"",
        "sp_reward = \"per_step\"",
    ] {
        assert!(text.contains(line), "{line} in\n{text}");
    }
    assert!(!text.contains("respawn_region"), "food respawns anywhere");
    fs::write(&cfg, &text).unwrap();
    let by_world = marsim(&[
        "run", "--world", "printed", "--preset", "3", "--steps", "60",
    ]);
    let by_file = marsim(&["run", "--config", cfg.to_str().unwrap(), "--steps", "60"]);
    let default = marsim(&["run", "--preset", "3", "--steps", "60"]);
    assert_eq!(digest(&by_world), digest(&by_file));
    assert_ne!(digest(&by_world), digest(&default));
    let named = marsim(&[
        "run", "--world", "default", "--preset", "3", "--steps", "60",
    ]);
    assert_eq!(digest(&named), digest(&default));
}

#[test]
fn a_bad_world_or_a_world_with_a_file_is_refused() {
    let o = marsim(&["run", "--world", "printd", "--steps", "5"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains(
            "`world`: printd (allowed: default, printed, issue9_calibration, pre_calibration)"
        ),
        "{err}"
    );
    let o = marsim(&["run", "--world", "printed", "--config", "x.toml"]);
    assert_eq!(o.status.code(), Some(2));
    let o = marsim(&[
        "reproduce",
        "--world",
        "nope",
        "--seeds",
        "2",
        "--steps",
        "20",
        "--score",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("`world`: nope"));
}

#[test]
fn an_experiment_and_the_reproduction_take_a_world() {
    let t = tempfile::tempdir().unwrap();
    let (o, out) = sweep_file(
        t.path(),
        "world = \"printed\"\nseeds = [1]\nsteps = 30\n[grid]\npreset = [\"1\", \"2\"]\n",
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let runs = fs::read_to_string(out.join("summary.csv")).unwrap();
    for p in ["1", "2"] {
        let want = digest(&marsim(&[
            "run", "--world", "printed", "--preset", p, "--steps", "30",
        ]));
        assert!(
            runs.contains(&want),
            "preset {p}'s printed digest {want} in\n{runs}"
        );
    }
    let with = |world: &str| {
        let o = marsim(&[
            "reproduce",
            "--world",
            world,
            "--seeds",
            "2",
            "--steps",
            "40",
            "--score",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(v["world"], world);
        v["claims"].clone()
    };
    assert_ne!(
        with("printed"),
        with("default"),
        "another world, other margins"
    );
}
