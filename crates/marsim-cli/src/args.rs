//! The flags, as clap sees them. Validation beyond types lives in `load`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};
use marsim_core::config::limits::{AGENTS, SEED, STEPS};

use crate::batch::MAX_THREADS;

/// marsim: the multi-agent robot simulator of Maeda (FLAIRS 1999).
#[derive(Debug, Parser)]
#[command(name = "marsim", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one simulation headless.
    #[command(after_help = RUN_HELP)]
    Run(RunArgs),
    /// List the presets (Table 1's initial conditions).
    Presets,
    /// Print the complete resolved configuration as TOML (every key).
    #[command(after_help = CONFIG_HELP)]
    Config(ConfigArgs),
    /// Run every point and seed of an experiment file, in parallel.
    #[command(after_help = SWEEP_HELP, after_long_help = SWEEP_LONG_HELP)]
    Sweep(SweepArgs),
    /// Reproduce the paper's three initial conditions: plots and a report.
    Reproduce(ReproduceArgs),
    /// Open the interactive window (the paper's simulator, live).
    Gui(GuiArgs),
    /// Open the window on a recorded run (`marsim run --out DIR`), with a
    /// timeline to seek any of its steps.
    Replay(ReplayArgs),
    /// The genealogy of a recorded run's group evolution: lineages.csv,
    /// copies.csv and a lineage plot (SVG and PNG).
    Lineage(LineageArgs),
}

/// Where the configuration comes from, and what overrides it.
#[derive(Debug, Args)]
pub struct Source {
    /// A preset: 1, 2, 3 (or individual, balanced, cooperative). Default 2.
    #[arg(long, value_name = "NAME", conflicts_with = "config")]
    pub preset: Option<String>,
    /// The world the preset goes on: default, printed (every reading as
    /// the printed equations and Table 1 give it), issue9_calibration or
    /// pre_calibration. Default: default.
    #[arg(long, value_name = "NAME", conflicts_with = "config")]
    pub world: Option<String>,
    /// A TOML configuration file, or - for standard input.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Override one key, e.g. --set learning.e_low=0.3 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

const RUN_HELP: &str = "\
Examples:
  marsim run --preset 2 --out runs/demo         Table 1's condition #2, 3000 steps
  marsim run --preset 3 --seed 7 --steps 500    the summary (JSON) on standard output
  marsim run --set steering.g_sp=8 --set learning.e_low=0.3 --out runs/gsp8
  marsim config --explain > my.toml; marsim run --config my.toml --out runs/mine
  marsim run --preset 2 --agents-every 1 --out runs/all   agents.csv at every step
  marsim run --preset 2 --checkpoint-every 500 --out runs/long
  marsim run --resume runs/long/checkpoints/step-1500.ckpt --out runs/long
  marsim run --resume runs/long/checkpoints/step-1500.ckpt --set steering.g_sp=8 --out runs/fork

Every key --set takes, with its meaning and default: `marsim config --explain`.
Outputs in --out: timeseries.csv (one row per step), agents.csv (every
--agents-every steps, default 50), events.csv (deaths), summary.json, and
with --checkpoint-every, checkpoints/step-<step>.ckpt (they and the rows up to
them survive a kill). Resumed into its own output, a run completes its files;
Ctrl-C saves a checkpoint and says how to go on.";

const CONFIG_HELP: &str = "\
Examples:
  marsim config --explain                  every key, with what it means
  marsim config --preset 3 --set learning.e_low=0.2 > my.toml
  marsim config --schema > marsim.schema.json   for editors that check TOML";

const SWEEP_HELP: &str = "\
Example:
  marsim sweep --experiment docs/calibration/01-readings.toml --out runs/cal1

`marsim sweep --help` describes the experiment file.";

const SWEEP_LONG_HELP: &str = "\
The experiment file (TOML):

  preset = \"2\"              # the base: a preset, or config = \"base.toml\"
  world = \"printed\"         # the world the preset goes on (default: default)
                              # (a path relative to the experiment file)
  steps = 3000                # steps per run
  record_every = 10           # one timeseries row per run every 10 steps
  replicates = 30             # seeds derived from (master_seed, replicate)
  master_seed = 1             # or: seeds = [1, 2, 3]
                              # or: seeds = { from = 1, to = 30 }
  [set]                       # fixed overrides, any key of `marsim config`
  \"food.energy\" = 300.0
  [grid]                      # every combination of these lists is run
  preset = [\"1\", \"2\", \"3\"]  # the one special key: swaps the base preset
  \"steering.g_sp\" = [0.0, 5.0, 10.0]

Every grid point runs every seed. Runs are numbered point by point (keys in
sorted order, the last varying fastest). `run.` keys are refused in [set]
and [grid]: use steps and the seeds.

Output (default runs/sweep-<file name>): timeseries.csv, summary.csv (one
row per run), manifest.json, and runs/ with each finished run, which
--resume keeps after a kill.

Examples:
  marsim sweep --experiment exp.toml
  marsim sweep --experiment exp.toml --resume      finish an interrupted sweep
  marsim sweep --experiment exp.toml --threads 1   same bytes, one core";

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub source: Source,
    /// Master seed (overrides run.seed).
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<u64>(0, SEED))]
    pub seed: Option<u64>,
    /// Number of steps (overrides run.steps; default 3000).
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<u64>(1, STEPS))]
    pub steps: Option<u64>,
    /// Number of agents (overrides agents.count).
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<usize>(1, AGENTS as u64))]
    pub agents: Option<usize>,
    /// Write timeseries.csv, agents.csv, events.csv and summary.json here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write agents.csv rows every N steps (1: every step; 0: no agents.csv)
    /// [default: 50, or a resumed run's own].
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<u64>(0, STEPS))]
    pub agents_every: Option<u64>,
    /// Worker threads for sensing (results are identical for any number).
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<usize>(1, MAX_THREADS as u64))]
    pub threads: Option<usize>,
    /// Replay live parameter changes recorded at the window (events TOML).
    #[arg(long, value_name = "FILE")]
    pub events: Option<PathBuf>,
    /// Write a checkpoint every N steps: DIR/checkpoints/step-<step>.ckpt
    /// (a resumed run goes on at its checkpoint's interval; 0: none).
    #[arg(long, value_name = "N", requires = "out", allow_negative_numbers = true, value_parser = whole::<u64>(0, STEPS))]
    pub checkpoint_every: Option<u64>,
    /// Go on from a checkpoint, with its configuration; --set then takes
    /// live keys only (a fork), and --steps is the run's last step.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["preset", "config", "seed", "agents"])]
    pub resume: Option<PathBuf>,
    /// Print nothing on standard error but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct ConfigArgs {
    #[command(flatten)]
    pub source: Source,
    /// Write what each key means, its unit and its source above it, as TOML
    /// comments (the file is still accepted by --config).
    #[arg(long)]
    pub explain: bool,
    /// Print the JSON Schema of the configuration instead (for editors).
    #[arg(long, conflicts_with = "explain")]
    pub schema: bool,
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The experiment file (TOML): base, [set], [grid], seeds, steps, record_every.
    #[arg(long, value_name = "FILE")]
    pub experiment: PathBuf,
    /// Output directory (default runs/sweep-<experiment name>).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Finish an interrupted sweep in --out, keeping its finished runs.
    #[arg(long)]
    pub resume: bool,
    /// Worker threads (default: all cores; results are identical for any number).
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<usize>(1, MAX_THREADS as u64))]
    pub threads: Option<usize>,
    /// Print nothing on standard error but errors (no progress bar either).
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Seeds per initial condition.
    #[arg(long, value_name = "N", default_value_t = 30, allow_negative_numbers = true, value_parser = whole::<usize>(1, 100_000))]
    pub seeds: usize,
    /// Steps per run ("generations" in the paper).
    #[arg(long, value_name = "N", default_value_t = 3000, allow_negative_numbers = true, value_parser = whole::<u64>(1, STEPS))]
    pub steps: u64,
    /// Master seed; run k's seed is derived from (master seed, k).
    #[arg(long, value_name = "N", default_value_t = 1, allow_negative_numbers = true, value_parser = whole::<u64>(0, SEED))]
    pub master_seed: u64,
    /// The world the three presets go on: default, printed,
    /// issue9_calibration or pre_calibration.
    #[arg(long, value_name = "NAME", default_value = "default")]
    pub world: String,
    /// Override one key in all three conditions (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Where the report, plots and tables go (`--out docs/reproduction`
    /// regenerates the committed report).
    #[arg(long, value_name = "DIR", default_value = "runs/reproduce")]
    pub out: PathBuf,
    /// Print each claim's verdict and margin as JSON on standard output and
    /// write nothing (for optimizers and scripts).
    #[arg(long)]
    pub score: bool,
    /// Worker threads (default: all cores; results are identical for any number).
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<usize>(1, MAX_THREADS as u64))]
    pub threads: Option<usize>,
    /// Print nothing on standard error but errors (no progress, no status line).
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct ReplayArgs {
    /// The output directory of a `marsim run --out DIR`.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Open at this step of the run.
    #[arg(long, value_name = "N", allow_negative_numbers = true, value_parser = whole::<u64>(0, STEPS))]
    pub at: Option<u64>,
    /// Run --frames frames (paused at --at), save the window as this PNG and exit.
    #[arg(long, value_name = "FILE.png")]
    pub screenshot: Option<PathBuf>,
    /// Frames to run before the screenshot (with --screenshot).
    #[arg(long, value_name = "N", default_value_t = 3, allow_negative_numbers = true, value_parser = whole::<u32>(1, 1_000_000))]
    pub frames: u32,
    /// The window's size in points, WIDTHxHEIGHT (e.g. 1280x800).
    #[arg(long, value_name = "WxH", default_value = "1400x900", value_parser = window_size)]
    pub size: [f32; 2],
    /// Write the run as a video instead of opening the window, no display
    /// needed: FILE.gif, or FILE.mp4 through an `ffmpeg` on PATH.
    #[arg(long, value_name = "FILE")]
    pub video: Option<PathBuf>,
    /// With --video: a frame every N steps.
    #[arg(long, value_name = "N", default_value_t = 10, allow_negative_numbers = true, value_parser = whole::<u64>(1, STEPS))]
    pub every: u64,
    /// With --video: frames per second.
    #[arg(long, value_name = "N", default_value_t = 20, allow_negative_numbers = true, value_parser = whole::<u32>(1, 100))]
    pub fps: u32,
    /// With --video: the frame's width in pixels (its height follows the field).
    #[arg(long, value_name = "PIXELS", default_value_t = 480, allow_negative_numbers = true, value_parser = whole::<u32>(8, 8192))]
    pub width: u32,
    /// With --video: colour the agents by self-energy (the window's
    /// colours) or by founding lineage (eq (10)'s copies).
    #[arg(long, value_enum, value_name = "BY", default_value = "energy")]
    pub colour: AgentColour,
}

/// What `replay --video` colours the agents by.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum AgentColour {
    Energy,
    Lineage,
}

#[derive(Debug, Args)]
pub struct LineageArgs {
    /// The output directory of a `marsim run --out DIR`.
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Write the files here instead of into DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print nothing on standard error but errors.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct GuiArgs {
    #[command(flatten)]
    pub source: Source,
    /// Master seed (overrides run.seed).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Run --frames frames, save the window as this PNG and exit.
    #[arg(long, value_name = "FILE.png")]
    pub screenshot: Option<PathBuf>,
    /// Frames to run before the screenshot (with --screenshot).
    #[arg(long, value_name = "N", default_value_t = 60, allow_negative_numbers = true, value_parser = whole::<u32>(1, 1_000_000))]
    pub frames: u32,
    /// Open in the field editor, paused (with --screenshot: a picture of it).
    #[arg(long)]
    pub edit: bool,
    /// The window's size in points, WIDTHxHEIGHT (e.g. 1280x800).
    #[arg(long, value_name = "WxH", default_value = "1400x900", value_parser = window_size)]
    pub size: [f32; 2],
}

/// The parser of a whole-number flag in `lo..=hi`: `-5`, `1.5` or `abc`
/// gets clap's "invalid value '-5' for '--steps <N>'" with the range.
fn whole<T: TryFrom<u64>>(
    lo: u64,
    hi: u64,
) -> impl Fn(&str) -> Result<T, String> + Clone + Send + Sync + 'static {
    move |s: &str| {
        s.trim()
            .parse::<u64>()
            .ok()
            .filter(|n| (lo..=hi).contains(n))
            .and_then(|n| T::try_from(n).ok())
            .ok_or_else(|| format!("allowed: a whole number from {lo} to {hi}"))
    }
}

/// The parser of `--size WIDTHxHEIGHT`, each side 320 to 8192 points.
fn window_size(s: &str) -> Result<[f32; 2], String> {
    let side = |t: &str| {
        t.trim()
            .parse::<u32>()
            .ok()
            .filter(|n| (320..=8192).contains(n))
    };
    match s.split_once(['x', 'X']).map(|(w, h)| (side(w), side(h))) {
        Some((Some(w), Some(h))) => Ok([w as f32, h as f32]),
        _ => Err("allowed: WIDTHxHEIGHT in points, each 320 to 8192, e.g. 1280x800".into()),
    }
}
