//! `gyroarray plan`: how long a static log must be to estimate a term to a precision.

use gyroarray::error_kind::ErrorKind;
use std::path::PathBuf;

use gyroarray::analysis::identify::TauRange;
use gyroarray::analysis::plan::{self, PlanTerm};
use gyroarray::model::presets::Preset;

use crate::choice::Choice;
use crate::io;

#[derive(clap::Args)]
pub(crate) struct Args {
    /// Config file: the sensor's noise model and sample rate (duration is not used).
    #[arg(long, conflicts_with = "preset")]
    config: Option<PathBuf>,
    /// A named preset instead of a config file.
    #[arg(long, value_parser = Choice::<Preset>::new())]
    preset: Option<Preset>,
    /// The term to estimate.
    #[arg(long, value_parser = Choice::<PlanTerm>::new())]
    term: PlanTerm,
    /// Standard error wanted: relative for arw, bi, rrw (0.05 = 5 %), absolute for rho.
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::Precision))]
    precision: f64,
    /// Fit the noise terms only to the Allan points with τ ≥ this (s), as `analyse --tau-min`
    /// will (ρ is estimated over every τ).
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::TauMin))]
    tau_min: Option<f64>,
    /// Fit only the Allan points with τ ≤ this (s), as `analyse --tau-max` will.
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::TauMax))]
    tau_max: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    if args.config.is_none() && args.preset.is_none() {
        return Err("give --config FILE or --preset NAME: the noise model to plan for".into());
    }
    let cfg = io::load_config(args.config.as_deref(), args.preset)?;
    let model = cfg.validate().map_err(|e| e.to_string())?;
    let range = TauRange {
        min_s: args.tau_min,
        max_s: args.tau_max,
    };
    let p = plan::plan(&model, args.term, args.precision, range).map_err(|e| e.to_string())?;
    if args.json {
        say!("{}", serde_json::to_string_pretty(&p).expect("json"));
        return Ok(());
    }
    say!("{}", p.text);
    say!("");
    say!("{}", p.table().text());
    say!("how: {}", p.basis);
    for n in &p.notes {
        say!("note: {n}");
    }
    for o in &p.outputs {
        for n in &o.notes {
            say!("note: {}: {n}", o.output);
        }
    }
    Ok(())
}
