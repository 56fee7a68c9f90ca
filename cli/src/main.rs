//! `gyroarray`: the command-line tool. It parses arguments and does the file I/O; all the
//! science is in the `gyroarray` crate.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod io;
mod simulate;

/// Simulate, fuse and analyse correlated MEMS gyroscope arrays (Xue et al., 2018).
#[derive(Parser)]
#[command(name = "gyroarray", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Simulate an array and write its outputs as CSV (time_s, gyro_1..N, true_rate; °/s).
    Simulate(simulate::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => simulate::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("gyroarray: {message}");
            ExitCode::from(2)
        }
    }
}
