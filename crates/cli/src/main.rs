//! `khepera`: experiments, training and the real-time controller of khepera-rl.
//!
//! The binary is glue: [`args`] holds the clap types, each command in [`commands`] resolves
//! its arguments into settings and calls the libraries, and [`output`] is the one place that
//! prints.
#![warn(missing_docs)]

mod args;
mod commands;
mod cpu_time;
mod output;
mod progress;
mod signals;

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    let cli = args::Cli::parse();
    match commands::run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            output::error(&error);
            match error.downcast_ref::<signals::Interrupted>() {
                Some(interrupted) => ExitCode::from(interrupted.signal.exit_status()),
                None => ExitCode::FAILURE,
            }
        }
    }
}
