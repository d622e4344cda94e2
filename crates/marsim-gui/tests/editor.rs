//! The scenario editor, driven headless with egui_kittest: a triangle drawn
//! vertex by vertex and a food point placed are saved as TOML that a
//! headless run takes, with that obstacle and that food point; an
//! overlapping obstacle is refused with a message and cannot run.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use common::{click, click_at, harness_on};
use eframe::egui;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable;
use marsim_core::{Config, World};
use marsim_gui::MarsimApp;

/// The window on preset 2 of issue 9's calibration: the `corner_food` field
/// at scale 2.2, on which these tests' points were picked (a square at
/// [48.4, 88] × [127.6, 167.2], a triangle around [154, 50], a food point
/// at [180.4, 189.2]), whatever the default field is.
fn harness() -> Harness<'static, MarsimApp> {
    let p = marsim_core::config::find_preset("2").unwrap();
    harness_on(p.on(marsim_core::config::issue9_calibration()))
}

/// A click at field point `p` of the editor's view.
fn click_field(h: &mut Harness<'static, MarsimApp>, p: [f64; 2]) {
    let pos = h.state().edit.as_ref().unwrap().to_screen(p);
    click_at(h, pos);
}

fn near(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[0] - b[0]).abs() < 0.5 && (a[1] - b[1]).abs() < 0.5
}

#[test]
fn a_drawn_triangle_and_food_point_run_headless_from_the_saved_file() {
    let t = tempfile::tempdir().unwrap();
    let mut h = harness();
    click(&mut h, "Edit field");
    let before = h.state().session.pending.clone();
    click(&mut h, "add obstacle vertices");
    let tri = [[75.0, 20.0], [105.0, 20.0], [90.0, 45.0]];
    for p in tri {
        click_field(&mut h, p);
    }
    click(&mut h, "close obstacle");
    click(&mut h, "place food");
    let food = [100.0, 180.0];
    click_field(&mut h, food);
    let ev = h.state().edit.as_ref().unwrap();
    assert!(ev.editor.is_valid(), "{:?}", ev.editor.problem);
    assert!(h.query_by_label("layout OK").is_some());
    let file = t.path().join("layout.toml");
    h.state_mut().edit.as_mut().unwrap().file = file.display().to_string();
    click(&mut h, "Save TOML");

    let cfg = Config::from_toml(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let n = before.field.obstacles.len();
    assert_eq!(cfg.field.obstacles.len(), n + 1);
    let drawn = &cfg.field.obstacles[n].vertices;
    assert!(drawn.iter().zip(tri).all(|(&a, b)| near(a, b)), "{drawn:?}");
    assert_eq!(cfg.food.positions.len(), before.food.positions.len() + 1);
    assert!(near(*cfg.food.positions.last().unwrap(), food));
    // Everything else as it was; a headless run takes the file.
    let mut same = cfg.clone();
    same.field.obstacles.truncate(n);
    same.food.positions.pop();
    assert_eq!(same, before);
    let mut w = World::new(cfg.clone()).unwrap();
    w.step();
    assert_eq!(w.arena().obstacles().len(), n + 1);
    assert_eq!(w.food().points().len(), cfg.food.positions.len());

    // Run this layout: the window restarts on it.
    click(&mut h, "Run this layout");
    assert!(h.state().edit.is_none());
    assert_eq!(
        h.state().session.world().config().field.obstacles.len(),
        n + 1
    );
}

#[test]
fn an_overlapping_obstacle_is_refused_with_a_message() {
    let t = tempfile::tempdir().unwrap();
    let mut h = harness();
    click(&mut h, "Edit field");
    click(&mut h, "add obstacle vertices");
    // Across the edge x = 88 of the square at [48.4, 88] × [127.6, 167.2].
    for p in [[80.0, 135.0], [100.0, 135.0], [90.0, 150.0]] {
        click_field(&mut h, p);
    }
    click(&mut h, "close obstacle");
    let problem = h
        .state()
        .edit
        .as_ref()
        .unwrap()
        .editor
        .problem
        .clone()
        .unwrap();
    assert!(problem.contains("overlap"), "{problem}");
    assert!(
        h.query_by_label_contains("cannot run").is_some(),
        "the message is shown beside the field"
    );
    let file = t.path().join("bad.toml");
    h.state_mut().edit.as_mut().unwrap().file = file.display().to_string();
    click(&mut h, "Save TOML");
    assert!(!file.exists(), "an invalid layout is not saved");
    let digest = h.state().session.world().digest();
    click(&mut h, "Run this layout");
    assert!(h.state().edit.is_some(), "an invalid layout cannot run");
    assert_eq!(h.state().session.world().digest(), digest);
    click(&mut h, "Undo");
    assert!(h.state().edit.as_ref().unwrap().editor.is_valid());
}

#[test]
fn delete_and_move_edit_what_they_touch() {
    let mut h = harness();
    click(&mut h, "Edit field");
    let before = h.state().edit.as_ref().unwrap().editor.draft.clone();
    click(&mut h, "delete");
    click_field(&mut h, [48.4, 127.6]); // a corner of the square: a vertex goes
    click_field(&mut h, [154.0, 50.0]); // inside the triangle: it goes
    click_field(&mut h, [180.4, 189.2]); // a food point goes
    let d = h.state().edit.as_ref().unwrap().editor.draft.clone();
    assert_eq!(d.obstacles[0].len(), 3);
    assert_eq!(d.obstacles.len(), before.obstacles.len() - 1);
    assert_eq!(d.food.len(), before.food.len() - 1);
    assert!(!d.food.contains(&[180.4, 189.2]));

    click(&mut h, "move");
    let ev = h.state().edit.as_ref().unwrap();
    let (from, to) = (ev.to_screen([30.0, 30.0]), ev.to_screen([40.0, 35.0]));
    h.input_mut().events.push(egui::Event::PointerMoved(from));
    h.run_steps(1);
    let press = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    h.input_mut().events.push(press(from, true));
    h.run_steps(1);
    for k in 1..=5 {
        let p = from + (to - from) * (k as f32 / 5.0);
        h.input_mut().events.push(egui::Event::PointerMoved(p));
        h.run_steps(1);
    }
    h.input_mut().events.push(press(to, false));
    h.run_steps(2);
    let st = h.state().edit.as_ref().unwrap().editor.draft.start;
    let moved = [
        st.min[0] - before.start.min[0],
        st.min[1] - before.start.min[1],
    ];
    assert!(
        near(moved, [10.0, 5.0]),
        "the start region moved by {moved:?}"
    );
    click(&mut h, "Undo");
    assert_eq!(
        h.state().edit.as_ref().unwrap().editor.draft.start,
        before.start
    );
}

#[test]
fn the_autopilot_can_open_the_editor_directly() {
    // `marsim gui --edit`: the editor, paused, with no click.
    let auto = marsim_gui::Autopilot {
        edit: true,
        ..Default::default()
    };
    let app = MarsimApp::new(marsim_core::config::preset("2").unwrap(), "2", auto).unwrap();
    let mut h = Harness::builder()
        .with_size(egui::Vec2::new(1400.0, 900.0))
        .build_state(|ctx, app: &mut MarsimApp| app.ui(ctx), app);
    h.run_steps(3);
    assert!(h.state().edit.is_some(), "the editor is open");
    assert!(h.query_by_label("add obstacle vertices").is_some());
    assert_eq!(h.state().session.step_count(), 0, "paused");
}
