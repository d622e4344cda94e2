//! The window driven headless with egui_kittest: buttons, sliders and
//! clicks, and what the simulation does in response.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use common::{click, click_at, harness, headless};
use eframe::egui;
use egui_kittest::kittest::Queryable;
use marsim_core::World;
use marsim_core::config::preset;
use marsim_core::record::live::Changes;
use marsim_gui::{RunState, agent_screen_pos};

#[test]
fn start_pause_step_and_restart_drive_the_simulation() {
    let mut h = harness();
    assert_eq!(
        h.state().session.step_count(),
        0,
        "a new window waits for Start"
    );
    click(&mut h, "Start");
    h.run_steps(10);
    let s = &h.state().session;
    assert_eq!(s.state, RunState::Running);
    let running = s.step_count();
    assert!(
        running >= 10,
        "one step per frame at the default speed: {running}"
    );
    click(&mut h, "Pause");
    let paused = h.state().session.step_count();
    h.run_steps(5);
    assert_eq!(
        h.state().session.step_count(),
        paused,
        "paused means no steps"
    );
    click(&mut h, "Step");
    assert_eq!(h.state().session.step_count(), paused + 1);
    // The window followed the headless trajectory exactly.
    let digest = h.state().session.world().digest();
    assert_eq!(
        digest,
        headless(preset("2").unwrap(), paused + 1, &Changes::default())
    );
    click(&mut h, "Restart");
    assert_eq!(h.state().session.step_count(), 0);
    assert_eq!(h.state().session.world().config().run.seed, 1, "same seed");
    assert_eq!(
        h.state().session.world().digest(),
        headless(preset("2").unwrap(), 0, &Changes::default())
    );
    click(&mut h, "New seed");
    let seed = h.state().session.world().config().run.seed;
    assert_ne!(seed, 1);
    click(&mut h, "End");
    click(&mut h, "Start");
    assert_eq!(
        h.state().session.state,
        RunState::Ended,
        "an ended run needs Restart"
    );
    // An ended run takes no more steps, so a live edit waits for the next run.
    assert!(!h.state_mut().session.set("steering.g_sp", "7.0").unwrap());
    assert!(h.state().session.changes.change.is_empty());
    click(&mut h, "Restart");
    assert_eq!(h.state().session.world().config().steering.g_sp, 7.0);
}

#[test]
fn a_slider_changes_the_running_model_and_the_change_replays_headless() {
    let mut h = harness();
    click(&mut h, "Start");
    h.run_steps(20);
    click(&mut h, "Pause");
    let before = h.state().session.world().config().steering.g_sp;
    let slider = h.get_by_role_and_label(egui::accesskit::Role::Slider, "G_sp map search gain");
    slider.focus();
    h.run_steps(1);
    for _ in 0..3 {
        h.key_press(egui::Key::ArrowRight);
        h.run_steps(1);
    }
    let s = &h.state().session;
    let after = s.world().config().steering.g_sp;
    assert!(after > before, "G_sp moved from {before} to {after}");
    assert_eq!(
        s.changes.change.len(),
        1,
        "one stamped change per key and step"
    );
    let c = &s.changes.change[0];
    assert_eq!((c.key.as_str(), c.step), ("steering.g_sp", s.step_count()));
    assert_eq!(c.old.parse::<f64>().unwrap(), before);
    assert_eq!(c.new.parse::<f64>().unwrap(), after);
    click(&mut h, "Start");
    h.run_steps(15);
    click(&mut h, "Pause");
    let s = &h.state().session;
    let steps = s.step_count();
    let text = s.changes.to_toml().unwrap();
    let replayed = headless(
        s.initial_config().unwrap(),
        steps,
        &Changes::from_toml(&text).unwrap(),
    );
    assert_eq!(
        s.world().digest(),
        replayed,
        "the session replays to the bit"
    );
    assert_ne!(
        replayed,
        headless(preset("2").unwrap(), steps, &Changes::default())
    );
}

#[test]
fn a_restart_only_parameter_waits_for_restart() {
    let mut h = harness();
    {
        let s = &mut h.state_mut().session;
        assert!(!s.set("agents.count", "12").unwrap(), "not live");
        assert!(
            s.set("learning.e_low", "2.0").is_err(),
            "out of range is refused"
        );
    }
    h.run_steps(1);
    assert!(h.query_by_label("edits wait for Restart").is_some());
    assert_eq!(h.state().session.world().agents().len(), 20);
    click(&mut h, "Restart");
    assert_eq!(h.state().session.world().agents().len(), 12);
    assert!(h.query_by_label("edits wait for Restart").is_none());
}

#[test]
fn clicking_an_agent_opens_its_inspector() {
    let mut h = harness();
    click(&mut h, "Step");
    click(&mut h, "Step");
    let target = 7;
    let pos = agent_screen_pos(h.state().session.world(), target, &h.state().view);
    click_at(&mut h, pos);
    h.run_steps(1);
    assert_eq!(h.state().selected, Some(target));
    assert!(
        h.query_by_label("Agent 7").is_some(),
        "the inspector window is open"
    );
    let lines = marsim_gui::describe(&h.state().session, target);
    assert!(
        lines
            .iter()
            .any(|l| l.starts_with("sonars (0 = leftmost): 0: ")),
        "{lines:?}"
    );
    assert!(
        lines
            .iter()
            .any(|l| l.contains("ΔS_fp") && l.contains("ΔS_wall")),
        "{lines:?}"
    );
    assert!(
        lines.iter().any(|l| l.starts_with("fuzzy rules")),
        "{lines:?}"
    );
}

#[test]
fn a_bad_seed_is_refused_with_the_allowed_range() {
    assert!(marsim_gui::parse_seed("12").is_ok());
    let e = marsim_gui::parse_seed("-3").unwrap_err();
    assert!(
        e.contains("seed") && e.contains("9223372036854775807"),
        "{e}"
    );
    assert!(marsim_gui::parse_seed("9223372036854775808").is_err());
}

#[test]
fn exports_load_back_and_match_the_headless_run() {
    let mut h = harness();
    click(&mut h, "Start");
    h.run_steps(12);
    h.state_mut().session.set("energy.g_p", "0.01").unwrap();
    h.run_steps(6);
    click(&mut h, "Pause");
    let s = &h.state().session;
    let steps = s.step_count();
    // The time series has every step, as `marsim run` writes it.
    let csv = marsim_gui::timeseries_csv(s);
    let mut w = World::new(preset("2").unwrap()).unwrap();
    let mut expected = marsim_core::STEP_COLUMNS.join(",") + "\n";
    for _ in 0..steps {
        for c in s.changes.due(w.step_count()) {
            w.set_live(&c.key, &c.new).unwrap();
        }
        expected.push_str(&w.step().csv());
        expected.push('\n');
    }
    assert_eq!(csv, expected);
    // config.toml + events.toml repeat the session.
    let dir = tempfile::tempdir().unwrap();
    marsim_gui::config_and_events(s, dir.path()).unwrap();
    let cfg = marsim_core::Config::from_toml(
        &std::fs::read_to_string(dir.path().join("config.toml")).unwrap(),
    )
    .unwrap();
    assert_eq!(
        cfg.energy.g_p,
        preset("2").unwrap().energy.g_p,
        "the config the run started from"
    );
    assert_eq!(
        cfg.run.steps, steps,
        "the replay stops where the session did"
    );
    let events =
        Changes::from_toml(&std::fs::read_to_string(dir.path().join("events.toml")).unwrap())
            .unwrap();
    assert_eq!(events.change.len(), 1);
    assert_eq!(headless(cfg, steps, &events), s.world().digest());
    let leftovers = std::fs::read_dir(dir.path()).unwrap().count();
    assert_eq!(leftovers, 2, "no temporary files left");
}

/// The window at `width` × 800 points, after its first frames.
fn harness_of_width(width: f32) -> egui_kittest::Harness<'static, marsim_gui::MarsimApp> {
    let app = marsim_gui::MarsimApp::new(preset("2").unwrap(), "2", Default::default()).unwrap();
    let mut h = egui_kittest::Harness::builder()
        .with_size(egui::Vec2::new(width, 800.0))
        .build_state(|ctx, app: &mut marsim_gui::MarsimApp| app.ui(ctx), app);
    h.run_steps(2);
    h
}

/// Whether the toolbar's first and last controls share a row.
fn one_row(h: &egui_kittest::Harness<'static, marsim_gui::MarsimApp>) -> bool {
    let (first, last) = (
        h.get_by_label("Start").rect(),
        h.get_by_label("Load").rect(),
    );
    (first.center().y - last.center().y).abs() < 1.0
}

#[test]
fn the_toolbar_fits_one_row_at_1280_points() {
    assert!(
        one_row(&harness_of_width(1280.0)),
        "the toolbar wraps at 1280 points"
    );
    // The check can fail: a narrower window wraps it.
    assert!(
        !one_row(&harness_of_width(900.0)),
        "no wrap even at 900 points?"
    );
}

#[test]
fn at_step_0_the_timeline_starts_at_step_0() {
    let h = harness_of_width(1400.0);
    assert_eq!(h.state().session.step_count(), 0);
    let [from, to] = h.state().timeline_x;
    assert!(
        from.abs() < 1e-9 && to > from,
        "the x axis shows steps {from} to {to}"
    );
}
