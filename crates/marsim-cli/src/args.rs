//! The flags, as clap sees them. Validation beyond types lives in `load`.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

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
    Run(RunArgs),
    /// List the presets (Table 1's initial conditions).
    Presets,
    /// Print the complete resolved configuration as TOML.
    Config(ConfigArgs),
    /// Run every point and seed of an experiment file, in parallel.
    Sweep(SweepArgs),
    /// Reproduce the paper's three initial conditions: plots and a report.
    Reproduce(ReproduceArgs),
    /// Open the interactive window (the paper's simulator, live).
    Gui(GuiArgs),
}

/// Where the configuration comes from, and what overrides it.
#[derive(Debug, Args)]
pub struct Source {
    /// A preset: 1, 2, 3 (or individual, balanced, cooperative). Default 2.
    #[arg(long, value_name = "NAME", conflicts_with = "config")]
    pub preset: Option<String>,
    /// A TOML configuration file, or - for standard input.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Override one key, e.g. --set learning.e_low=0.3 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub source: Source,
    /// Master seed (overrides run.seed).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Number of steps (overrides run.steps; default 3000).
    #[arg(long, value_name = "N")]
    pub steps: Option<u64>,
    /// Number of agents (overrides agents.count).
    #[arg(long, value_name = "N")]
    pub agents: Option<usize>,
    /// Write timeseries.csv, agents.csv, events.csv and summary.json here.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Write agents.csv rows every N steps (0: no agents.csv).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub agents_every: u64,
    /// Worker threads for sensing (results are identical for any number).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Replay live parameter changes recorded at the window (events TOML).
    #[arg(long, value_name = "FILE")]
    pub events: Option<PathBuf>,
}

#[derive(Debug, Args)]
pub struct ConfigArgs {
    #[command(flatten)]
    pub source: Source,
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
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
}

#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Seeds per initial condition.
    #[arg(long, value_name = "N", default_value_t = 30)]
    pub seeds: usize,
    /// Steps per run ("generations" in the paper).
    #[arg(long, value_name = "N", default_value_t = 3000)]
    pub steps: u64,
    /// Master seed; run k's seed is derived from (master seed, k).
    #[arg(long, value_name = "N", default_value_t = 1)]
    pub master_seed: u64,
    /// Override one key in all three conditions (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Where the report, plots and tables go.
    #[arg(long, value_name = "DIR", default_value = "docs/reproduction")]
    pub out: PathBuf,
    /// Worker threads (default: all cores; results are identical for any number).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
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
    #[arg(long, value_name = "N", default_value_t = 60)]
    pub frames: u32,
}
