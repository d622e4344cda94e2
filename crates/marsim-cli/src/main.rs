//! `marsim`: the command line over `marsim-core`. Thin glue: it parses flags,
//! loads and validates a configuration, runs the model and writes files.

use std::process::ExitCode;

use clap::Parser;
use marsim_cli::{args, commands, error, output};

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    match commands::dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of our output went away (`| head`): a quiet end.
        Err(e) if output::is_broken_pipe(&e) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("marsim: error: {e:#}");
            ExitCode::from(error::exit_code(&e))
        }
    }
}
