//! `gyroarray analyse`: the whole analysis of a record, as the page shows it for that file.

use gyroarray::error_kind::ErrorKind;
use std::path::PathBuf;

use gyroarray::analysis::identify::TauRange;
use gyroarray::analysis::run::{self, tables, ModelChoice, RunAnalysis};
use gyroarray::format::number;

use crate::{data, io};

#[derive(clap::Args)]
pub(crate) struct Args {
    /// The record: CSV (time_s and gyro columns, any delimiter) or .npy (needs --rate).
    data: PathBuf,
    /// Config giving the array's noise model and filter; without it the model is identified
    /// from the record (each gyro's ARW and RRW from its Allan curve, ρ from the Allan
    /// covariance), as the page does for a file.
    #[arg(long)]
    config: Option<PathBuf>,
    /// √q_ω of the identified model's filter, °/h/√s (without --config).
    #[arg(long, default_value_t = gyroarray::model::config::DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S, conflicts_with = "config")]
    sqrt_q_omega: f64,
    /// RRW (°/h/√h, e.g. a datasheet's) for the gyros whose RRW the record does not resolve,
    /// so the identified model is complete and the Kalman filter runs (without --config).
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::Rrw), conflicts_with = "config")]
    rrw: Option<f64>,
    /// Sample rate (Hz) of a file without a time column (default: the config's, if given).
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::SampleRate))]
    rate: Option<f64>,
    /// Fit every output's noise terms only to the Allan points with τ ≥ this (s), as
    /// `identify --tau-min` does.
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::TauMin), allow_negative_numbers = true)]
    tau_min: Option<f64>,
    /// Fit only the Allan points with τ ≤ this (s), as `identify --tau-max` does.
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::TauMax), allow_negative_numbers = true)]
    tau_max: Option<f64>,
    /// Print the analysis as JSON instead of tables.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    read: data::ReadArgs,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let model = match &args.config {
        Some(path) => {
            let cfg = io::load_config(Some(path), None)?;
            Some(
                cfg.validate()
                    .map_err(|e| format!("{}: {e}", path.display()))?,
            )
        }
        None => None,
    };
    let data = data::load_record(
        &args.data,
        args.rate,
        model.as_ref().map(|m| m.sample_rate_hz()),
        &args.read,
    )?;
    let rec = &data.record;
    let choice = match &model {
        Some(m) => {
            data::check_fits(&args.data, rec, m)?;
            ModelChoice::Given(m)
        }
        None => ModelChoice::Identify {
            sqrt_q_omega_deg_h_rt_s: args.sqrt_q_omega,
            typed_rrw_deg_h_rt_h: args.rrw,
        },
    };
    let range = TauRange {
        min_s: args.tau_min,
        max_s: args.tau_max,
    };
    let analysis = run::analyse_in(rec, choice, range).map_err(|e| e.to_string())?;
    if args.json {
        crate::analyse::print_json(analysis, &data.report);
    } else {
        say!("{}", text(&analysis));
    }
    Ok(())
}

/// The analysis as text: what was read, the noise terms of every output, the filter and the
/// correlation, and the notes: the page's tables ([`tables`]), as text.
fn text(a: &RunAnalysis) -> String {
    let r = &a.record;
    let mut out = format!(
        "{} channels × {} samples at {} Hz ({} s): {}\n",
        r.gyros,
        number(r.samples as f64, 4),
        number(r.sample_rate_hz, 4),
        number(r.duration_s, 4),
        r.names.join(", ")
    );
    match &a.model {
        Some(m) => out.push_str(&format!("filter model: {:?}\n", m.source).to_lowercase()),
        None => out.push_str("filter model: none (no fusion; see the notes)\n"),
    }
    out.push('\n');
    out.push_str(&tables::noise_terms(a).text());
    out.push_str(&format!(
        "(value ± one standard error; the single gyro's errors assume {})\n",
        a.single.std_err_basis
    ));
    if let Some(g) = &a.gain {
        out.push_str("\nfilter:\n");
        out.push_str(&tables::gain(g).text());
    }
    if let Some(t) = tables::correlation(a) {
        out.push('\n');
        out.push_str(&t.text());
    }
    if !a.notes.is_empty() {
        out.push('\n');
        for n in &a.notes {
            out.push_str(&format!("note: {n}\n"));
        }
    }
    out
}
