//! One module per subcommand.

mod config;
mod gui;
pub mod lineage;
mod presets;
pub mod replay;
mod reproduce;
pub(crate) mod run;
pub mod sweep;
mod video;

use anyhow::Result;

use crate::args::{Cli, Command};

/// Runs the subcommand.
pub fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run(a) => run::run(&a),
        Command::Presets => presets::presets(),
        Command::Config(a) => config::config(&a),
        Command::Sweep(a) => sweep::sweep(&a),
        Command::Reproduce(a) => reproduce::reproduce(&a),
        Command::Gui(a) => gui::gui(&a),
        Command::Replay(a) => match &a.video {
            Some(path) => video::video(replay::course(&a.dir)?, &a, path),
            None => replay::replay(&a),
        },
        Command::Lineage(a) => lineage::lineage(&a),
    }
}
