//! `marsim`: the command line over `marsim-core`. Thin glue: it parses flags,
//! loads and validates a configuration, runs the model and writes files.

use std::process::ExitCode;

use clap::Parser;
use marsim_cli::{args, commands, error, interrupt, output};

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    interrupt::install();
    match commands::dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        // The reader of our output went away (`| head`): a quiet end.
        Err(e) if output::is_broken_pipe(&e) => ExitCode::SUCCESS,
        // Ctrl-C: what was saved and how to go on, not an error.
        Err(e) if e.is::<error::Interrupted>() => {
            eprintln!("marsim: {e:#}");
            ExitCode::from(error::exit_code(&e))
        }
        Err(e) => {
            eprintln!("marsim: error: {e:#}");
            ExitCode::from(error::exit_code(&e))
        }
    }
}
