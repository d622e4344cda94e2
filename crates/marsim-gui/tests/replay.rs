//! The timeline of `marsim replay`, driven headless with egui_kittest: a
//! seek to any step shows the world of a headless run of that many steps,
//! forwards and backwards, and stepping goes on along the recorded course.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use common::{click, headless};
use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use marsim_core::World;
use marsim_core::config::preset;
use marsim_core::record::live::{Change, Changes};
use marsim_core::record::outcome::Outcome;
use marsim_gui::{Autopilot, MarsimApp, Replay, RunState, Session};

/// Preset 2 for 1500 steps, with one live change at step 700.
fn course() -> (marsim_core::Config, Changes) {
    let mut cfg = preset("2").unwrap();
    cfg.run.steps = 1500;
    let changes = Changes {
        change: vec![Change {
            step: 700,
            key: "steering.g_sp".into(),
            old: "5.0".into(),
            new: "8".into(),
        }],
    };
    (cfg, changes)
}

fn replay_window() -> Harness<'static, MarsimApp> {
    let (cfg, changes) = course();
    let world = World::new(cfg).unwrap();
    let replay = Replay::record(world, Outcome::default(), changes, "test");
    let session = Session::replaying(replay).unwrap();
    let app = MarsimApp::with_session(session, Autopilot::default());
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(1400.0, 900.0))
        .build_state(|ctx, app: &mut MarsimApp| app.ui(ctx), app);
    h.run_steps(2);
    h
}

fn go_to(h: &mut Harness<'static, MarsimApp>, step: u64) {
    let edit = h.get_by_label("go to");
    edit.focus();
    h.run_steps(1);
    h.get_by_label("go to").type_text(&step.to_string());
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(1);
    h.state_mut().goto.clear();
}

#[test]
fn a_seek_shows_the_world_of_that_step_forwards_and_backwards() {
    let (cfg, changes) = course();
    let mut h = replay_window();
    for t in [1234, 300, 1234, 701, 700] {
        go_to(&mut h, t);
        let s = &h.state().session;
        assert_eq!(s.step_count(), t);
        assert_eq!(s.state, RunState::Paused);
        assert_eq!(
            s.world().digest(),
            headless(cfg.clone(), t, &changes),
            "step {t}"
        );
        assert_eq!(
            s.history.len() as u64,
            t,
            "the graphs' history ends at the step"
        );
    }
    // Stepping on from a seek follows the course (its change at 700 included).
    click(&mut h, "Step");
    click(&mut h, "Step");
    assert_eq!(
        h.state().session.world().digest(),
        headless(cfg.clone(), 702, &changes)
    );
    click(&mut h, "◀ step back");
    assert_eq!(h.state().session.step_count(), 701);
    assert_eq!(
        h.state().session.world().digest(),
        headless(cfg, 701, &changes)
    );
}

#[test]
fn an_edit_during_a_replay_starts_a_new_course_from_there() {
    let (cfg, _) = course();
    let mut h = replay_window();
    go_to(&mut h, 400);
    h.state_mut().session.set("steering.g_sp", "2").unwrap();
    let s = &h.state().session;
    assert!(s.replay.is_none(), "the recorded course no longer applies");
    let mine = Changes {
        change: vec![Change {
            step: 400,
            key: "steering.g_sp".into(),
            old: "5.0".into(),
            new: "2".into(),
        }],
    };
    assert_eq!(s.changes, mine, "the recorded change at 700 is dropped");
    for _ in 0..3 {
        click(&mut h, "Step");
    }
    assert_eq!(
        h.state().session.world().digest(),
        headless(cfg, 403, &mine)
    );
}

#[test]
fn in_a_replay_the_preset_box_says_as_recorded() {
    let h = replay_window();
    assert_eq!(h.state().preset_text(), "as recorded");
}
