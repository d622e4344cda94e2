//! One module per subcommand.

mod config;
mod presets;
mod run;

use anyhow::Result;

use crate::args::{Cli, Command};

/// Runs the subcommand.
pub fn dispatch(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Run(a) => run::run(&a),
        Command::Presets => presets::presets(),
        Command::Config(a) => config::config(&a),
    }
}
