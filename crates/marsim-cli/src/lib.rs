//! The machinery of the `marsim` command as a library: flags, loading and
//! validating configurations, runs, sweeps and the reproduction report.
//! The binary (`main.rs`) and the Python package (`marsim-py`) are both thin
//! over it, so a run from Python writes the very bytes `marsim run` does.

pub mod args;
pub mod batch;
pub mod checkpoints;
pub mod commands;
pub mod error;
pub mod experiment;
pub mod fuzzing;
pub mod genealogy;
pub mod interrupt;
pub mod lineage_plot;
pub mod load;
pub mod output;
pub mod owners;
pub mod render;
pub mod reproduction;
pub mod rows;
pub mod summary;

use std::ffi::OsString;

use anyhow::Result;
use clap::Parser;

/// Runs `marsim` with the arguments `argv` (the program name first), as
/// the command line would, without exiting: an input error (exit status 2
/// on the command line) is an [`error::InputError`] or a
/// [`marsim_core::ConfigError`] in the chain, see [`error::exit_code`].
pub fn invoke<I, T>(argv: I) -> Result<()>
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let cli = args::Cli::try_parse_from(argv).map_err(|e| error::input(e.to_string()))?;
    commands::dispatch(cli)
}
