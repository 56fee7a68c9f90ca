//! `gyroarray allan | identify | psd | correlate`: the core's analyses of a record, as JSON or
//! a readable table.

use gyroarray::error_kind::ErrorKind;
use std::path::PathBuf;

use gyroarray::analysis::allan::{Estimator, NoiseBasis, TauGrid};
use gyroarray::analysis::channels;
use gyroarray::analysis::correlation::{self, CorrelationMethod, Estimated};
use gyroarray::analysis::identify::{Estimate, TauRange, Term};
use gyroarray::format::Cell;
use gyroarray::io::report::{ReadReport, WithGaps};
use gyroarray::units;
use serde::Serialize;

use crate::choice::Choice;
use crate::data;

/// The data file and how to read it, shared by the analysis commands.
#[derive(clap::Args)]
pub(crate) struct Input {
    /// CSV (time_s and gyro columns, any delimiter) or .npy (1-D or 2-D float64).
    data: PathBuf,
    /// Sample rate (Hz) of a file without a time column (always needed for .npy).
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::SampleRate))]
    rate: Option<f64>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    read: data::ReadArgs,
}

impl Input {
    fn load(&self) -> Result<data::Data, String> {
        data::load_record(&self.data, self.rate, None, &self.read)
    }
}

/// `result` as JSON with the gaps the read found ([`WithGaps`]).
pub(crate) fn print_json<T: Serialize>(result: T, report: &ReadReport) {
    let out = WithGaps {
        result,
        gaps: report.gaps.clone(),
    };
    say!(
        "{}",
        serde_json::to_string_pretty(&out).expect("a result serializes")
    );
}

#[derive(clap::Args)]
pub(crate) struct AllanArgs {
    #[command(flatten)]
    input: Input,
    /// τ grid: octave, decade, K-per-decade, or a list of τ in s (0.1,1,10).
    #[arg(long, default_value = "octave")]
    taus: String,
    /// Non-overlapping estimator instead of the overlapping one.
    #[arg(long)]
    non_overlapping: bool,
}

pub(crate) fn allan(args: &AllanArgs) -> Result<(), String> {
    let grid: TauGrid = args.taus.parse()?;
    let data::Data { record, report } = args.input.load()?;
    let estimator = if args.non_overlapping {
        Estimator::NonOverlapping
    } else {
        Estimator::Overlapping
    };
    // The record is given up to the estimators (see `allan_curves`).
    let curves = channels::allan_curves(record, &grid, estimator).map_err(|e| e.to_string())?;
    if args.input.json {
        print_json(curves, &report);
        return Ok(());
    }
    for (name, c) in &curves.channels {
        say!("{name}: τ (s), Allan deviation (°/h) [68.3 % interval], terms, the interval's noise");
        for k in 0..c.tau_s.len() {
            let h = units::bias_from_internal;
            say!(
                "  {:>10.4}  {:>12.6} [{:.6}, {:.6}]  {}  {}{}",
                c.tau_s[k],
                h(c.adev[k]),
                h(c.lo[k]),
                h(c.hi[k]),
                c.n_terms[k],
                c.noise[k].label(),
                match c.noise_basis[k] {
                    NoiseBasis::Lag1Autocorrelation => String::new(),
                    basis => format!(" ({})", basis.label()),
                }
            );
        }
    }
    Ok(())
}

fn show(term: Term, e: Option<&Estimate>) {
    let (label, unit) = (term.name(), term.unit());
    match e {
        Some(e) => say!(
            "  {label:<18} {:>12.6} ± {:<10.3e} {unit}  ({})",
            e.value,
            e.std_err,
            e.method
        ),
        None => say!("  {label:<18} {:>12}", "not resolved"),
    }
}

#[derive(clap::Args)]
pub(crate) struct IdentifyArgs {
    #[command(flatten)]
    input: Input,
    /// Fit only the Allan points with τ ≥ this (s).
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::TauMin))]
    tau_min: Option<f64>,
    /// Fit only the Allan points with τ ≤ this (s).
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::TauMax))]
    tau_max: Option<f64>,
}

pub(crate) fn identify(args: &IdentifyArgs) -> Result<(), String> {
    let data = args.input.load()?;
    let range = TauRange {
        min_s: args.tau_min,
        max_s: args.tau_max,
    };
    let all = channels::identifications(&data.record, range).map_err(|e| e.to_string())?;
    if args.input.json {
        print_json(all, &data.report);
        return Ok(());
    }
    for (name, id) in &all.channels {
        let (s, best) = (&id.summary, &id.summary.best);
        say!("{name} (fit where resolved, else the paper's read-out):");
        // The Gauss–Markov pair only when the model that fits holds it.
        for term in Term::ALL {
            if Term::POWER_LAW.contains(&term) || best.get(term).is_some() {
                show(term, best.get(term));
            }
        }
        say!(
            "  bias drift (Allan minimum) {:.6} °/h at τ = {} s",
            s.bias_drift_deg_h,
            s.bias_drift_tau_s
        );
        say!("  {}", id.verdict);
        for u in best.unresolved() {
            say!("  note: {u}");
        }
    }
    Ok(())
}

#[derive(clap::Args)]
pub(crate) struct PsdArgs {
    #[command(flatten)]
    input: Input,
    /// Welch segment length (samples); default 256 or the record length if shorter.
    #[arg(long)]
    nperseg: Option<usize>,
}

pub(crate) fn psd(args: &PsdArgs) -> Result<(), String> {
    let data = args.input.load()?;
    let all = channels::spectra(&data.record, args.nperseg).map_err(|e| e.to_string())?;
    if args.input.json {
        print_json(all, &data.report);
        return Ok(());
    }
    for (name, s) in &all.channels {
        let (p, nd) = (&s.psd, &s.noise_density_deg_s_rt_hz);
        say!(
            "{name}: noise density {} °/s/√Hz (± one standard error; mean PSD over 10–40 % of Nyquist; {} segments of {}; {} equivalent degrees of freedom)",
            gyroarray::format::value_se(nd.value, nd.std_err, 4),
            p.segments,
            p.nperseg,
            gyroarray::format::sig(nd.edf, 3)
        );
    }
    Ok(())
}

#[derive(clap::Args)]
pub(crate) struct CorrelateArgs {
    #[command(flatten)]
    input: Input,
    /// The estimator.
    #[arg(long, default_value = "allan", value_parser = Choice::<CorrelationMethod>::new())]
    method: CorrelationMethod,
    /// Bootstrap runs for the paper method's standard errors (8 or more).
    #[arg(long, default_value_t = correlation::BOOTSTRAP_RUNS)]
    bootstrap: usize,
}

pub(crate) fn correlate(args: &CorrelateArgs) -> Result<(), String> {
    let data = args.input.load()?;
    let rec = &data.record;
    let c = correlation::correlate(rec, args.method, args.bootstrap).map_err(|e| e.to_string())?;
    if args.input.json {
        print_json(c, &data.report);
        return Ok(());
    }
    match &c.estimate {
        Estimated::Estimate(est) => say!(
            "{}",
            correlation_text(&args.method.to_string(), est, rec.names())
        ),
        Estimated::Failed(why) => say!(
            "RRW correlation ({} method): not resolved: {why}",
            args.method
        ),
    }
    Ok(())
}

/// An RRW correlation estimate in words: the matrix with each pair's value ± standard error,
/// how the errors were obtained, invalid pairs, whether the record resolves the RRW at all,
/// and the nearest positive-definite matrix where it is not one (`correlate` and `analyse`).
pub(crate) fn correlation_text(
    method: &str,
    est: &gyroarray::analysis::correlation::Estimate,
    names: &[String],
) -> String {
    // A record that resolves no RRW gets the verdict first: the numbers below it are what the
    // method computes, not a correlation to use.
    let mut lines = if est.resolved {
        vec![format!(
            "RRW correlation ({method} method), value ± one standard error:"
        )]
    } else {
        vec![
            format!(
                "RRW correlation ({method} method): not resolved: {}",
                est.unresolved_reason.as_deref().unwrap_or("")
            ),
            "what the method computes anyway (value ± one standard error), not an estimate to use:"
                .into(),
        ]
    };
    let mut table = gyroarray::format::Table::new(
        &std::iter::once(String::new())
            .chain(names.iter().cloned())
            .collect::<Vec<_>>(),
    );
    for (i, name) in names.iter().enumerate() {
        let mut row = vec![Cell::text(name.clone())];
        for j in 0..names.len() {
            row.push(Cell::text(match (est.rho(i, j), &est.std_err) {
                _ if i == j => "1".to_string(),
                (None, _) => "invalid".into(),
                (Some(r), Some(se)) if se[i][j].is_finite() => {
                    gyroarray::format::value_se(r, se[i][j], 2)
                }
                (Some(r), _) => format!("{} (no error)", gyroarray::format::sig(r, 3)),
            }));
        }
        table.row(row);
    }
    lines.push(table.text());
    lines.push(format!("standard errors: {}", est.std_err_basis));
    for p in &est.invalid {
        lines.push(format!(
            "invalid: {}–{}: {}",
            names[p.j], names[p.i], p.reason
        ));
    }
    if let Some(m) = &est.nearest_positive_definite {
        lines.push(format!(
            "not positive definite (smallest eigenvalue {:.3}); the nearest positive definite correlation matrix:",
            est.smallest_eigenvalue
        ));
        for row in m {
            lines.push(format!(
                "  {}",
                row.iter()
                    .map(|v| format!("{v:>8.4}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            ));
        }
    }
    lines.join("\n")
}
