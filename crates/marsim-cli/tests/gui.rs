//! The window, end to end: `marsim gui --screenshot` under a real display
//! (Xvfb with Mesa's software GL in CI), and the image it saves.

#![cfg(feature = "gui")]
#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

mod common;

use common::marsim;

/// Whether there is a display; without one, says that `test` is skipped.
fn display(test: &str) -> bool {
    let has =
        std::env::var_os("DISPLAY").is_some() || std::env::var_os("WAYLAND_DISPLAY").is_some();
    assert!(
        has || std::env::var_os("CI").is_none(),
        "CI must run the tests with a display: .ci/run wraps them in xvfb-run"
    );
    if !has {
        // Straight to the process's stderr: the test harness captures
        // `eprintln!` of passing tests, and a skip must be seen.
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED {test}: no display (run under xvfb-run to include it)"
        );
    }
    has
}

/// Pixels of `img` within `tol` of `rgb` in every channel.
fn count(img: &image::RgbaImage, f: impl Fn([u8; 3]) -> bool) -> usize {
    img.pixels().filter(|p| f([p[0], p[1], p[2]])).count()
}

fn near(c: [u8; 3], rgb: [u8; 3], tol: i32) -> bool {
    c.iter()
        .zip(rgb)
        .all(|(&a, b)| (i32::from(a) - i32::from(b)).abs() <= tol)
}

#[test]
fn gui_edit_screenshots_the_editor_without_a_click() {
    if !display("gui_edit_screenshots_the_editor_without_a_click") {
        return;
    }
    let t = tempfile::tempdir().unwrap();
    let (edit, plain) = (t.path().join("edit.png"), t.path().join("plain.png"));
    for (shot, extra) in [(&edit, vec!["--edit"]), (&plain, vec![])] {
        let mut args = vec!["gui", "--size", "1280x800", "--frames", "3"];
        args.extend(extra);
        args.extend(["--screenshot", shot.to_str().unwrap()]);
        let o = marsim(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        // Paused in the editor: no step was run.
        let err = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(err.contains(": step 0, "), shot == &edit, "{err}");
    }
    let (a, b) = (
        image::open(&edit).unwrap().to_rgba8(),
        image::open(&plain).unwrap().to_rgba8(),
    );
    assert_eq!((a.width(), a.height()), (1280, 800), "--size");
    assert!(
        a.as_raw() != b.as_raw(),
        "the editor looks like the plain window"
    );
}

#[test]
fn the_screenshot_shows_the_field_walls_food_and_agents() {
    if !display("the_screenshot_shows_the_field_walls_food_and_agents") {
        return;
    }
    let t = tempfile::tempdir().unwrap();
    let shot = t.path().join("shot.png");
    let o = marsim(&[
        "gui",
        "--preset",
        "2",
        // The 100 × 100 field of the pixel counts below, whatever the
        // default scale.
        "--set",
        "field.scale=1",
        "--screenshot",
        shot.to_str().unwrap(),
        "--frames",
        "40",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("fps"), "{err}");
    // The message names what the image shows (issue 35, friction 7): the
    // frame asked for, and the step then, not the step the window closed at.
    let step: u64 = err
        .split("step ")
        .nth(1)
        .and_then(|r| r.split(',').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("a step in {err}"));
    assert!(err.contains(", frame 40 ("), "{err}");
    assert!(step <= 40, "one step a frame: {err}");
    let img = image::open(&shot).unwrap().to_rgba8();
    assert!(
        img.width() >= 800 && img.height() >= 600,
        "{}×{}",
        img.width(),
        img.height()
    );
    let mut colours: Vec<[u8; 3]> = img.pixels().map(|p| [p[0], p[1], p[2]]).collect();
    colours.sort_unstable();
    colours.dedup();
    assert!(colours.len() > 200, "not blank: {} colours", colours.len());
    let pink = count(&img, |c| near(c, [255, 105, 180], 12));
    let black = count(&img, |c| near(c, [0, 0, 0], 10));
    let food = count(&img, |c| near(c, [255, 165, 0], 12));
    // Agents are coloured along red (starving) → green (full), blue 60.
    let agents = count(&img, |[r, g, b]| {
        let t = (f64::from(g) - 40.0) / 130.0;
        (0.0..=1.0).contains(&t)
            && (f64::from(r) - (220.0 - 190.0 * t)).abs() <= 10.0
            && (i32::from(b) - 60).abs() <= 4
    });
    assert!(pink > 2000, "unsearched walls (pink): {pink} pixels");
    assert!(black > 300, "searched walls (black): {black} pixels");
    assert!(food > 100, "food points (orange): {food} pixels");
    assert!(agents > 100, "agents (energy colours): {agents} pixels");
}

#[test]
fn a_screenshot_that_cannot_be_written_is_an_error() {
    // Checked before any window or frame (issue 25, friction 4), so this
    // needs no display: bad input, exit 2, for `gui` and `replay` alike.
    let t = tempfile::tempdir().unwrap();
    let file = t.path().join("file");
    std::fs::write(&file, "not a directory").unwrap();
    let shot = file.join("shot.png");
    let run = t.path().join("run");
    let o = marsim(&[
        "run",
        "--steps",
        "5",
        "--quiet",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert!(o.status.success());
    for mut args in [vec!["gui"], vec!["replay", run.to_str().unwrap()]] {
        args.extend(["--screenshot", shot.to_str().unwrap(), "--frames", "3"]);
        let o = marsim(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        let why = format!("here: {} is not a directory)", file.display());
        assert!(err.contains("invalid value for `--screenshot`"), "{err}");
        assert!(err.trim().ends_with(&why), "{err}");
    }
}

#[test]
fn bad_gui_flags_exit_2_before_any_window() {
    for (args, key) in [
        (vec!["gui", "--screenshot", "x.jpg"], "--screenshot"),
        (
            vec!["gui", "--screenshot", "x.png", "--frames", "0"],
            "--frames",
        ),
        (vec!["gui", "--preset", "7"], "preset"),
        (vec!["gui", "--set", "agents.count=0"], "agents.count"),
        (vec!["gui", "--set", "run.steps=20000000"], "run.steps"),
    ] {
        let o = marsim(&args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(key), "{args:?}: {err}");
    }
}

/// The window's (and the browser page's) `summary.json` download is `marsim
/// run`'s, but for the run's timings: the same outcome, digest and
/// configuration after the same steps.
#[test]
fn the_windows_summary_json_is_marsim_runs() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = marsim(&[
        "run",
        "--preset",
        "3",
        "--seed",
        "4",
        "--steps",
        "300",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mut cli: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    for k in ["wall_time_s", "agent_steps_per_s"] {
        cli.as_object_mut().unwrap().remove(k);
    }
    let mut cfg = marsim_core::config::preset("3").unwrap();
    (cfg.run.seed, cfg.run.steps) = (4, 300);
    let mut s = marsim_gui::Session::new(cfg, "3").unwrap();
    s.start();
    while s.state == marsim_gui::RunState::Running {
        s.advance(std::time::Duration::from_secs(1));
    }
    let window: serde_json::Value =
        serde_json::from_str(&marsim_gui::summary_json(&s).unwrap()).unwrap();
    assert_eq!(s.step_count(), 300);
    assert_eq!(window, cli);
}
