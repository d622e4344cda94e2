//! Save state, Load state and Fork here, driven headless with egui_kittest:
//! a loaded state goes on as the headless run does, and a fork equals the
//! same change replayed by `--events`.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use common::click;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use marsim_core::World;
use marsim_core::config::preset;
use marsim_core::record::checkpoint::decode;
use marsim_core::record::live::{Change, Changes};
use marsim_gui::{MarsimApp, RunState};

fn harness(dir: &std::path::Path) -> Harness<'static, MarsimApp> {
    let mut h = common::harness();
    h.state_mut().export_dir = dir.display().to_string();
    h
}

fn steps(h: &mut Harness<'static, MarsimApp>, n: usize) {
    for _ in 0..n {
        click(h, "Step");
    }
}

fn headless(steps: u64, changes: &Changes) -> String {
    common::headless(preset("2").unwrap(), steps, changes)
}

#[test]
fn a_saved_state_loads_back_and_goes_on_as_the_headless_run() {
    let t = tempfile::tempdir().unwrap();
    let mut h = harness(t.path());
    steps(&mut h, 12);
    click(&mut h, "Save state");
    let saved = h.state().session.world().digest();
    let file = h.state().state_file.clone();
    assert!(file.ends_with("state-000012.ckpt"), "{file}");
    let (_, body) = decode(&std::fs::read(&file).unwrap()).unwrap();
    assert_eq!(body.step, 12);
    assert_eq!(
        body.outcome,
        h.state().session.outcome,
        "the run's totals go with it"
    );
    steps(&mut h, 7);
    assert_ne!(h.state().session.world().digest(), saved);
    click(&mut h, "Load state");
    let s = &h.state().session;
    assert_eq!((s.step_count(), s.state), (12, RunState::Paused));
    assert_eq!(s.world().digest(), saved);
    steps(&mut h, 5);
    assert_eq!(
        h.state().session.world().digest(),
        headless(17, &Changes::default())
    );
}

#[test]
fn fork_here_keeps_the_state_and_makes_the_waiting_edits() {
    let t = tempfile::tempdir().unwrap();
    let mut h = harness(t.path());
    steps(&mut h, 10);
    click(&mut h, "End");
    let at_end = h.state().session.world().digest();
    // An ended run's edits wait (for Restart, or for a fork).
    let now = h.state_mut().session.set("steering.g_sp", "8").unwrap();
    assert!(!now);
    click(&mut h, "Fork here");
    let file = h.state().state_file.clone();
    assert!(file.ends_with("fork-000010.ckpt"), "{file}");
    let (cfg, body) = decode(&std::fs::read(&file).unwrap()).unwrap();
    assert_eq!(
        cfg.steering.g_sp, 5.0,
        "the branch point is before the edit"
    );
    assert_eq!(World::resume(cfg, body.state).unwrap().digest(), at_end);
    let s = &h.state().session;
    assert_eq!(s.state, RunState::Paused);
    assert_eq!(s.world().config().steering.g_sp, 8.0);
    steps(&mut h, 6);
    let events = Changes {
        change: vec![Change {
            step: 10,
            key: "steering.g_sp".into(),
            old: "5.0".into(),
            new: "8".into(),
        }],
    };
    assert_eq!(h.state().session.world().digest(), headless(16, &events));
    assert_eq!(
        h.state().session.changes,
        events,
        "stamped as --events has it"
    );
}

#[test]
fn fork_here_refuses_a_restart_only_edit_and_changes_nothing() {
    let t = tempfile::tempdir().unwrap();
    let mut h = harness(t.path());
    steps(&mut h, 4);
    h.state_mut().session.set("agents.count", "30").unwrap();
    let before = h.state().session.world().digest();
    click(&mut h, "Fork here");
    let app = h.state();
    assert!(app.status.contains("agents.count"), "{}", app.status);
    assert_eq!(app.session.world().digest(), before);
    assert!(app.state_file.is_empty());
    assert_eq!(std::fs::read_dir(t.path()).unwrap().count(), 0);
}

#[test]
fn loading_a_damaged_state_says_why_and_keeps_the_run() {
    let t = tempfile::tempdir().unwrap();
    let mut h = harness(t.path());
    steps(&mut h, 3);
    let bad = t.path().join("bad.ckpt");
    std::fs::write(&bad, b"MARSIMCK\x01\x00\x00\x00").unwrap();
    h.state_mut().state_file = bad.display().to_string();
    let before = h.state().session.world().digest();
    click(&mut h, "Load state");
    let app = h.state();
    assert!(app.status.contains("truncated"), "{}", app.status);
    assert_eq!(app.session.world().digest(), before);
}

#[test]
fn the_inspector_traces_an_agents_ancestry_and_lineage() {
    let mut cfg = preset("2").unwrap();
    cfg.energy.loss_per_step = 1.5;
    let mut s = marsim_gui::Session::new(cfg, "2").unwrap();
    for _ in 0..300 {
        s.step_once();
    }
    let a = s.world().agents();
    let n = a.len();
    assert!(s.outcome.totals.deaths > 0, "the run should have deaths");
    let i = (0..n).find(|&i| a.parent[i].is_some()).unwrap();
    let lines = marsim_gui::describe(&s, i);
    let ancestry = lines.iter().find(|l| l.starts_with("ancestry")).unwrap();
    let first = format!("ancestry: copied agent {} (step ", a.parent[i].unwrap());
    assert!(ancestry.starts_with(&first), "{ancestry}");
    // Every agent is in one lineage; the sizes add up to the group.
    let l = &s.lineages;
    assert_eq!(l.sizes().iter().sum::<u32>() as usize, n);
    assert_eq!(
        l.copies().len() as u64,
        s.outcome.totals.deaths,
        "one copy a death"
    );
    let lineage = lines.iter().find(|l| l.starts_with("lineage")).unwrap();
    let k = l.lineage_of(i);
    assert!(
        lineage.starts_with(&format!("lineage of agent {k}: ")),
        "{lineage}"
    );
}

#[test]
fn run_info_shows_the_digest_of_marsim_run() {
    let t = tempfile::tempdir().unwrap();
    let mut h = harness(t.path());
    steps(&mut h, 9);
    let want = format!("digest {}", headless(9, &Changes::default()));
    assert!(h.query_by_label(&want).is_some(), "Run info shows {want}");
    click(&mut h, "New seed");
    let now = format!("digest {}", h.state().session.world().digest());
    h.run_steps(1);
    assert!(
        h.query_by_label(&now).is_some(),
        "a restart shows its own digest"
    );
}

/// The browser's way in: a file the picker delivers through the inbox is
/// taken at the next frame, a checkpoint by Load state and a scenario by
/// the open editor, as the desktop's typed path is.
#[test]
fn files_from_the_inbox_load_at_the_next_frame() {
    let t = tempfile::tempdir().unwrap();
    let mut h = harness(t.path());
    steps(&mut h, 9);
    let bytes = h.state().session.checkpoint().unwrap();
    let saved = h.state().session.world().digest();
    steps(&mut h, 4);
    let inbox = h.state().inbox.clone();
    inbox.put(marsim_gui::Wanted::State, ("picked.ckpt".into(), bytes));
    h.run();
    let s = &h.state().session;
    assert_eq!((s.step_count(), s.world().digest()), (9, saved));
    assert!(
        h.state().status.contains("loaded picked.ckpt"),
        "{}",
        h.state().status
    );
    inbox.put(
        marsim_gui::Wanted::State,
        ("junk.ckpt".into(), b"not a checkpoint".to_vec()),
    );
    h.run();
    assert!(
        h.state().status.starts_with("cannot load junk.ckpt"),
        "{}",
        h.state().status
    );
    assert_eq!(
        h.state().session.step_count(),
        9,
        "a bad file changes nothing"
    );
    click(&mut h, "Edit field");
    let mut cfg = preset("2").unwrap();
    cfg.food.positions.truncate(1);
    inbox.put(
        marsim_gui::Wanted::Scenario,
        ("one-food.toml".into(), cfg.to_toml().unwrap().into_bytes()),
    );
    h.run();
    let ev = h.state().edit.as_ref().unwrap();
    assert_eq!(ev.status, "opened one-food.toml");
    assert_eq!(ev.editor.config().food.positions.len(), 1);
}
