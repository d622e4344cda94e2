//! `marsim replay DIR --video FILE.gif` (issue 35, part 4): a recorded run
//! as an animated GIF with no display, a frame every `--every` steps.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use image::AnimationDecoder;
use image::codecs::gif::GifDecoder;

mod common;

use common::marsim;

/// `marsim run` of `steps` steps with `sets` into `dir`/run, recorded.
fn recorded(dir: &std::path::Path, steps: &str, sets: &[&str]) -> std::path::PathBuf {
    let run = dir.join("run");
    let mut args = vec![
        "run",
        "--steps",
        steps,
        "--out",
        run.to_str().unwrap(),
        "--quiet",
    ];
    for s in sets {
        args.extend(["--set", s]);
    }
    assert!(marsim(&args).status.success());
    run
}

/// `marsim replay RUN --video GIF` with `extra` flags.
fn export(run: &std::path::Path, gif: &std::path::Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "replay",
        run.to_str().unwrap(),
        "--video",
        gif.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    marsim(&args)
}

/// The frames of the GIF at `path`.
fn frames_of(path: &std::path::Path) -> Vec<image::Frame> {
    let file = std::io::BufReader::new(std::fs::File::open(path).unwrap());
    GifDecoder::new(file)
        .unwrap()
        .into_frames()
        .collect_frames()
        .unwrap()
}

#[test]
fn a_run_replays_to_a_gif_of_its_steps() {
    let t = tempfile::tempdir().unwrap();
    let run = recorded(t.path(), "60", &[]);
    let gif = t.path().join("run.gif");
    let o = export(&run, &gif, &["--every", "20", "--width", "200"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("4 frames, steps 0 to 60 every 20"));
    let frames = frames_of(&gif);
    // Steps 0, 20, 40 and 60, each 200 pixels wide, the field square.
    assert_eq!(frames.len(), 4);
    let (first, last) = (frames[0].buffer(), frames[3].buffer());
    assert_eq!(first.dimensions(), (200, 200));
    assert_ne!(first.as_raw(), last.as_raw(), "the agents moved");
    // No hidden temporary file is left beside it.
    let left: Vec<_> = std::fs::read_dir(t.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
    let bad = marsim(&["replay", run.to_str().unwrap(), "--video", "x.avi"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&bad.stderr)
            .contains("`--video`: x.avi (allowed: a file ending in .gif")
    );
}

#[test]
fn agents_can_be_coloured_by_lineage() {
    // A lossy run (deaths, so eq (10)'s copies), exported both ways: the
    // same frames but for the agents' colours. (render.rs's test checks the
    // colours themselves; a GIF's palette moves them a little.)
    let t = tempfile::tempdir().unwrap();
    let run = recorded(t.path(), "400", &["energy.loss_per_step=1.5"]);
    let coloured = |colour: &str| {
        let gif = t.path().join(format!("{colour}.gif"));
        let o = export(
            &run,
            &gif,
            &["--every", "200", "--width", "300", "--colour", colour],
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        frames_of(&gif)
    };
    let (energy, lineage) = (coloured("energy"), coloured("lineage"));
    assert_eq!((energy.len(), lineage.len()), (3, 3));
    for k in 0..3 {
        let (a, b) = (energy[k].buffer(), lineage[k].buffer());
        let differ = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
        // Only agents' pixels differ: some, but a small share of the field.
        assert!(
            differ > 50 && differ < a.len() / 20,
            "frame {k}: {differ} pixels differ"
        );
    }
    let bad = marsim(&[
        "replay",
        run.to_str().unwrap(),
        "--video",
        "x.gif",
        "--colour",
        "kin",
    ]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("energy, lineage"));
}
