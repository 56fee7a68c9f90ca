//! `gyroarray`: the command-line tool. It parses arguments and does the file I/O; all the
//! science is in the `gyroarray` crate.

use std::process::ExitCode;

use clap::{Parser, Subcommand};
use gyroarray::format::Surface;
use gyroarray::model::presets::Preset;

/// `println!` that survives a closed pipe: see [`io::say`].
macro_rules! say {
    ($($t:tt)*) => { $crate::io::say(format_args!($($t)*)) };
}

mod analyse;
mod choice;
mod data;
mod export;
mod fuse;
mod gain;
mod io;
mod plan;
mod report;
mod reproduce;
mod schema;
mod simulate;
mod theory;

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
    /// Print a preset's config as JSON (a starting point for --config files).
    Preset {
        /// The preset.
        #[arg(value_parser = choice::Choice::<Preset>::new())]
        name: Preset,
    },
    /// Fuse an array's record into one virtual gyro (CSV time_s, virtual_gyro; °/s).
    Fuse(fuse::Args),
    /// Steady-state Kalman gain, iteration count, bandwidth and combination weights.
    Gain(gain::Args),
    /// The whole analysis of a record, as the page shows it: every channel, the mean, the
    /// optimal combination and the Kalman virtual gyro with RF measured and in theory, the
    /// filter's gain and the correlation estimates.
    Analyse(report::Args),
    /// Allan deviation per column, with confidence intervals.
    Allan(analyse::AllanArgs),
    /// Noise terms per column: ARW, bias instability, RRW, quantization, rate ramp.
    Identify(analyse::IdentifyArgs),
    /// Welch one-sided PSD and noise density per column.
    Psd(analyse::PsdArgs),
    /// RRW correlation matrix of the columns (paper or Allan-covariance method).
    Correlate(analyse::CorrelateArgs),
    /// One of the paper's tables or figures recomputed beside its numbers.
    Reproduce(reproduce::Args),
    /// Drift of the combined gyro in theory (eq. 27, or 1/(1ᵀQ_b⁻¹1) for a full matrix).
    Theory(theory::Args),
    /// A noise model (identified from DATA, typed in a --config, or read off a --datasheet) as
    /// the file Kalibr, VINS, MATLAB, gnss-ins-sim or ROS reads, or its whole passport.
    Export(export::Args),
    /// How long a static log must be to estimate ARW, bias instability, RRW or ρ to a
    /// given standard error (predicted by the estimators the analysis uses).
    Plan(plan::Args),
    /// The JSON Schema of what a command's --json prints.
    Schema(schema::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Simulate(args) => simulate::run(&args),
        Command::Preset { name } => {
            say!("{}", name.config().to_json());
            Ok(())
        }
        Command::Fuse(args) => fuse::run(&args),
        Command::Gain(args) => gain::run(&args),
        Command::Theory(args) => theory::run(&args),
        Command::Reproduce(args) => reproduce::run(&args),
        Command::Analyse(args) => report::run(&args),
        Command::Plan(args) => plan::run(&args),
        Command::Allan(args) => analyse::allan(&args),
        Command::Identify(args) => analyse::identify(&args),
        Command::Psd(args) => analyse::psd(&args),
        Command::Correlate(args) => analyse::correlate(&args),
        Command::Export(args) => export::run(&args),
        Command::Schema(args) => schema::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("gyroarray: {}", Surface::Cli.render(&message));
            ExitCode::from(2)
        }
    }
}
