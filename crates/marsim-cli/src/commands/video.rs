//! `marsim replay DIR --video FILE`: a recorded run as a video for a talk,
//! a paper or an issue report (issue 35, part 4; NetLogo's "export
//! movie"), with no display: the run is stepped again from its
//! configuration, seed and live changes, and a frame drawn by
//! [`crate::render`] every `--every` steps, from its first step to its
//! last. A `.gif` is encoded here (the `image` crate's GIF encoder); an
//! `.mp4` goes through an `ffmpeg` found on PATH, and without one the
//! command says so. The file appears whole or not at all.

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

use anyhow::{Context, Result};
use image::codecs::gif::{GifEncoder, Repeat};
use image::{Delay, Frame, RgbaImage};

use super::replay::Course;
use crate::args::{AgentColour, ReplayArgs};
use crate::error::input;
use crate::output::AtomicFile;
use crate::render::{Colouring, Picture, render_coloured};
use marsim_core::record::lineage::Lineages;

/// The video formats, by the file's extension.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Format {
    Gif,
    Mp4,
}

fn format_of(path: &Path) -> Result<Format> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("gif") => Ok(Format::Gif),
        Some("mp4") => Ok(Format::Mp4),
        _ => Err(input(format!(
            "invalid value for `--video`: {} (allowed: a file ending in .gif, or .mp4 with ffmpeg on PATH)",
            path.display()
        ))),
    }
}

/// Writes `course` as a video to `path`.
pub fn video(course: Course, a: &ReplayArgs, path: &Path) -> Result<()> {
    let format = format_of(path)?;
    let ffmpeg = match format {
        Format::Mp4 => Some(find_ffmpeg()?),
        Format::Gif => None,
    };
    let Course {
        mut world,
        changes,
        digest,
        ..
    } = course;
    let end = world.config().run.steps;
    // Lineages from the run's first step: a replay starts there.
    let mut lineages = Lineages::new(world.agents().len());
    let frame = |world: &marsim_core::World, lineages: &Lineages| {
        let colouring = match a.colour {
            AgentColour::Energy => Colouring::Energy,
            AgentColour::Lineage => Colouring::Lineage(lineages),
        };
        render_coloured(world, a.width, colouring)
    };
    let mut frames = vec![frame(&world, &lineages)?];
    // On a terminal, a bar over the steps: a long run takes a while.
    let bar = crate::batch::counting_bar(end, "steps");
    bar.set_position(world.step_count());
    while world.step_count() < end {
        for ch in changes.due(world.step_count()) {
            world.set_live(&ch.key, &ch.new)?;
        }
        world.step();
        lineages.record(world.deaths());
        let t = world.step_count();
        if t % a.every == 0 || t == end {
            frames.push(frame(&world, &lineages)?);
        }
        if t % 64 == 0 {
            bar.set_position(t);
        }
        if crate::interrupt::requested() {
            bar.finish_and_clear();
            return Err(input("stopped: nothing written"));
        }
    }
    bar.finish_and_clear();
    if world.digest() != digest {
        eprintln!(
            "marsim: warning: {} does not replay to its recorded digest (made by another marsim version, or edited?); the video shows the course as this marsim runs it",
            a.dir.display()
        );
    }
    match ffmpeg {
        None => write_gif(path, &frames, a.fps)?,
        Some(bin) => write_mp4(&bin, path, &frames, a.fps)?,
    }
    {
        eprintln!(
            "marsim: wrote {}: {} frames, steps 0 to {end} every {}, at {} fps",
            path.display(),
            frames.len(),
            a.every,
            a.fps
        );
    }
    Ok(())
}

fn write_gif(path: &Path, frames: &[Picture], fps: u32) -> Result<()> {
    let mut file = AtomicFile::create(path)?;
    {
        let mut enc = GifEncoder::new_with_speed(&mut file, 10);
        enc.set_repeat(Repeat::Infinite)?;
        let delay = Delay::from_numer_denom_ms(1000, fps);
        for p in frames {
            let mut rgba = RgbaImage::new(p.width, p.height);
            for (px, c) in rgba.pixels_mut().zip(p.rgb.chunks_exact(3)) {
                *px = image::Rgba([c[0], c[1], c[2], 255]);
            }
            enc.encode_frame(Frame::from_parts(rgba, 0, 0, delay))
                .with_context(|| format!("encoding {}", path.display()))?;
        }
    }
    file.commit()
}

/// An `ffmpeg` on PATH, or an error that says how to get one.
fn find_ffmpeg() -> Result<std::path::PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .map(|d| d.join("ffmpeg"))
        .find(|f| f.is_file())
        .ok_or_else(|| {
            input("invalid value for `--video`: an .mp4 needs ffmpeg on PATH, and there is none (allowed: a .gif, or install ffmpeg, e.g. apt-get install ffmpeg)")
        })
}

fn write_mp4(ffmpeg: &Path, path: &Path, frames: &[Picture], fps: u32) -> Result<()> {
    let (w, h) = frames.first().map_or((0, 0), |p| (p.width, p.height));
    // H.264 wants even sides: ffmpeg pads the last row and column.
    let tmp = path.with_file_name(format!(
        ".{}.tmp-{}.mp4",
        path.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default(),
        std::process::id()
    ));
    let mut child = Command::new(ffmpeg)
        .args([
            "-loglevel",
            "error",
            "-y",
            "-f",
            "rawvideo",
            "-pix_fmt",
            "rgb24",
            "-s",
        ])
        .arg(format!("{w}x{h}"))
        .args([
            "-r",
            &fps.to_string(),
            "-i",
            "-",
            "-vf",
            "pad=ceil(iw/2)*2:ceil(ih/2)*2",
        ])
        .args(["-pix_fmt", "yuv420p"])
        .arg(&tmp)
        .stdin(Stdio::piped())
        .spawn()
        .with_context(|| format!("starting {}", ffmpeg.display()))?;
    let fed = (|| -> Result<()> {
        let mut stdin = child.stdin.take().context("ffmpeg's input")?;
        for p in frames {
            stdin.write_all(&p.rgb)?;
        }
        Ok(())
    })();
    let status = child.wait()?;
    if fed.is_err() || !status.success() {
        let _ = std::fs::remove_file(&tmp);
        anyhow::bail!("ffmpeg could not encode {} ({status})", path.display());
    }
    std::fs::rename(&tmp, path).with_context(|| format!("moving {} into place", path.display()))
}
