//! `gyroarray allan | identify | psd | correlate`: analyses of a record, one JSON object
//! per column (keyed by the column's name) or a readable table.

use std::path::PathBuf;

use gyroarray::analysis::allan::{adev_owned, oadev_owned, AllanOptions, NoiseBasis, TauGrid};
use gyroarray::analysis::correlation::{self, CorrelationMethod};
use gyroarray::analysis::identify::{Estimate, FitPlan, FitSummary, NoiseTerms, TauRange};
use gyroarray::analysis::psd;
use gyroarray::analysis::summary::{summarize, summarize_in};
use gyroarray::units;
use serde_json::{json, Map, Value};

use crate::choice::Choice;
use crate::data;

/// The data file and how to read it, shared by the analysis commands.
#[derive(clap::Args)]
pub(crate) struct Input {
    /// CSV (time_s and gyro columns, any delimiter) or .npy (1-D or 2-D float64).
    data: PathBuf,
    /// Sample rate (Hz) of a file without a time column (always needed for .npy).
    #[arg(long)]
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

/// `value` with the record's gaps under `"gaps"`, where it has any (a JSON object).
fn with_gaps(mut value: Value, d: &data::Data) -> Value {
    if !d.report.gaps.is_empty() {
        value["gaps"] = d.gaps_json();
    }
    value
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

fn print(value: &Value) {
    say!("{}", serde_json::to_string_pretty(value).expect("json"));
}

pub(crate) fn allan(args: &AllanArgs) -> Result<(), String> {
    let grid: TauGrid = args.taus.parse()?;
    let data = args.input.load()?;
    let gaps = (!data.report.gaps.is_empty()).then(|| data.gaps_json());
    let rec = data.record;
    let mut out = Map::new();
    let estimator = if args.non_overlapping {
        adev_owned
    } else {
        oadev_owned
    };
    // Each channel is given up to its estimator, which turns it into its cumulative sum
    // in place: the peak is the record, not the record plus a sum. The channels are
    // independent: one thread each, printed in order.
    let curves: Vec<(String, _)> = std::thread::scope(|s| {
        let grid = &grid;
        let running: Vec<_> = rec
            .into_series()
            .map(|(name, y)| {
                (
                    name,
                    s.spawn(move || estimator(y, grid, &AllanOptions::default())),
                )
            })
            .collect();
        running
            .into_iter()
            .map(|(name, t)| {
                let c = t.join().expect("an Allan estimator does not panic");
                (name, c)
            })
            .collect()
    });
    for (name, c) in curves {
        let c = c.map_err(|e| format!("{name}: {e}"))?;
        if !args.input.json {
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
        let mut v = json!({"tau": c.tau_s, "adev": c.adev, "lo": c.lo, "hi": c.hi,
                           "n": c.n_terms, "edf": c.edf, "noise": c.noise,
                           "noise_basis": c.noise_basis, "unit": "°/s"});
        if let Some(g) = &gaps {
            v["gaps"] = g.clone();
        }
        out.insert(name.clone(), v);
    }
    if args.input.json {
        print(&Value::Object(out));
    }
    Ok(())
}

fn estimate_json(e: &Option<Estimate>) -> Value {
    match e {
        None => Value::Null,
        Some(e) => json!({"value": e.value, "std_err": e.std_err, "lo": e.lo, "hi": e.hi,
                          "method": e.method.to_string()}),
    }
}

fn terms_json(t: &NoiseTerms) -> Value {
    json!({
        "quantization_deg": estimate_json(&t.quantization_deg),
        "arw_deg_rt_h": estimate_json(&t.arw_deg_rt_h),
        "bias_instability_deg_h": estimate_json(&t.bias_instability_deg_h),
        "rrw_deg_h_rt_h": estimate_json(&t.rrw_deg_h_rt_h),
        "rate_ramp_deg_h2": estimate_json(&t.rate_ramp_deg_h2),
        "gauss_markov_sigma_deg_h": estimate_json(&t.gauss_markov_sigma_deg_h),
        "gauss_markov_time_s": estimate_json(&t.gauss_markov_time_s),
        "unresolved": t.unresolved.iter().map(|u| u.to_string())
            .chain(t.gauss_markov_unresolved.iter().map(|u| u.to_string()))
            .collect::<Vec<_>>(),
    })
}

fn show(label: &str, e: &Option<Estimate>, unit: &str) {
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

fn quality_json(s: &FitSummary) -> Value {
    json!({"model": s.model, "chi2": s.chi2, "dof": s.dof, "chi2_per_dof": s.chi2_per_dof,
           "limit_per_dof": s.chi2_limit_per_dof,
           "level": gyroarray::analysis::identify::ADEQUACY, "adequate": s.adequate})
}

#[derive(clap::Args)]
pub(crate) struct IdentifyArgs {
    #[command(flatten)]
    input: Input,
    /// Fit only the Allan points with τ ≥ this (s).
    #[arg(long)]
    tau_min: Option<f64>,
    /// Fit only the Allan points with τ ≤ this (s).
    #[arg(long)]
    tau_max: Option<f64>,
}

pub(crate) fn identify(args: &IdentifyArgs) -> Result<(), String> {
    let data = args.input.load()?;
    let rec = &data.record;
    let range = TauRange {
        min_s: args.tau_min,
        max_s: args.tau_max,
    };
    let mut out = Map::new();
    let plan = FitPlan::for_record(rec.len(), rec.period_s(), &TauGrid::Octave);
    for (name, y) in rec.series() {
        let s =
            summarize_in(y, &TauGrid::Octave, &plan, range).map_err(|e| format!("{name}: {e}"))?;
        let id = &s.noise;
        if !args.input.json {
            say!("{name} (fit where resolved, else the paper's read-out):");
            show("ARW", &s.best.arw_deg_rt_h, "°/√h");
            show("bias instability", &s.best.bias_instability_deg_h, "°/h");
            show("RRW", &s.best.rrw_deg_h_rt_h, "°/h^1.5");
            show("quantization", &s.best.quantization_deg, "°");
            show("rate ramp", &s.best.rate_ramp_deg_h2, "°/h²");
            if s.best.gauss_markov_sigma_deg_h.is_some() {
                show("Gauss–Markov σ", &s.best.gauss_markov_sigma_deg_h, "°/h");
                show("Gauss–Markov τc", &s.best.gauss_markov_time_s, "s");
            }
            say!(
                "  bias drift (Allan minimum) {:.6} °/h at τ = {} s",
                s.bias_drift_deg_h,
                s.bias_drift_tau_s
            );
            say!("  {}", s.fit_statement());
            for u in &s.best.unresolved {
                say!("  note: {u}");
            }
            if let Some(u) = &s.best.gauss_markov_unresolved {
                say!("  note: {u}");
            }
        }
        let mut v = terms_json(&s.best);
        v["bias_drift_deg_h"] = json!(s.bias_drift_deg_h);
        v["bias_drift_tau_s"] = json!(s.bias_drift_tau_s);
        v["readout"] = terms_json(&id.readout);
        v["fit"] = terms_json(&id.fit);
        v["model"] = json!({"tau": id.model.tau_s, "adev": id.model.adev, "lo": id.model.lo,
                            "hi": id.model.hi, "residual_sigma": id.model.residual_sigma,
                            "unit": "°/s"});
        v["fit_quality"] = quality_json(&id.fit_summary);
        v["models_tried"] = id.models_tried.iter().map(quality_json).collect();
        v["verdict"] = json!(id.verdict());
        out.insert(name.to_string(), with_gaps(v, &data));
    }
    if args.input.json {
        print(&Value::Object(out));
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
    let rec = &data.record;
    let mut spectra = Map::new();
    let mut densities = Map::new();
    let mut freq = Vec::new();
    for (name, y) in rec.series() {
        let p = psd::welch(y, args.nperseg).map_err(|e| format!("{name}: {e}"))?;
        let nd = psd::level::noise_density_with_error(y, &p, None)
            .map_err(|e| format!("{name}: {e}"))?;
        if !args.input.json {
            say!(
                "{name}: noise density {} °/s/√Hz (± one standard error; mean PSD over 10–40 % of Nyquist; {} segments of {}; {} equivalent degrees of freedom)",
                gyroarray::format::value_se(nd.value, nd.std_err, 4),
                p.segments,
                p.nperseg,
                gyroarray::format::sig(nd.edf, 3)
            );
        }
        freq = p.freq_hz;
        spectra.insert(name.to_string(), json!(p.psd));
        densities.insert(
            name.to_string(),
            json!({"value": nd.value, "std_err": nd.std_err, "edf": nd.edf,
                   "basis": psd::level::BASIS}),
        );
    }
    if args.input.json {
        print(&with_gaps(
            json!({"freq_hz": freq, "psd": spectra, "psd_unit": "(°/s)²/Hz",
                   "noise_density": densities, "noise_density_unit": "°/s/√Hz"}),
            &data,
        ));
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
    use gyroarray::analysis::correlation::CorrelationError;
    let data = args.input.load()?;
    let rec = &data.record;
    let plan = correlation::paper_method_plan(rec.len(), rec.period_s());
    // Each channel's own noise analysis: the bootstrap's model, and the verdict on the RRW.
    let summaries = rec
        .series()
        .map(|(name, y)| summarize(y, &TauGrid::Octave, &plan).map_err(|e| format!("{name}: {e}")))
        .collect::<Result<Vec<_>, String>>();
    let est = match args.method {
        CorrelationMethod::Allan => correlation::allan_method_with(rec, &plan),
        CorrelationMethod::Paper => correlation::paper_method_with(rec, &plan).and_then(|mut e| {
            let terms = summaries.as_ref().map_err(Clone::clone).and_then(|all| {
                all.iter()
                    .zip(rec.names())
                    .map(|(s, name)| {
                        let arw = s.best.arw_deg_rt_h.ok_or_else(|| {
                            format!(
                                "{name}: its ARW is not resolved, so the bootstrap has no model"
                            )
                        })?;
                        Ok((arw.value, s.best.rrw_deg_h_rt_h.map(|r| r.value)))
                    })
                    .collect::<Result<Vec<_>, String>>()
            });
            match terms {
                Ok(terms) => correlation::bootstrap_paper_method(
                    rec,
                    &mut e,
                    &terms,
                    &plan,
                    args.bootstrap,
                    1,
                )
                .map(|()| e),
                Err(why) => {
                    e.std_err_basis = format!("not computed: {why}");
                    Ok(e)
                }
            }
        }),
    };
    let est = est.map(|mut e| {
        if let Ok(all) = &summaries {
            correlation::require_channel_rrw(&mut e, rec.names(), all);
        }
        e
    });
    let est = match est {
        Ok(e) => e,
        // No drift to correlate is an answer about the record, not bad input.
        Err(e @ (CorrelationError::NoRrw { .. } | CorrelationError::NoDrift { .. })) => {
            if args.input.json {
                print(&with_gaps(
                    json!({"method": args.method, "names": rec.names(), "resolved": false,
                              "unresolved_reason": e.to_string()}),
                    &data,
                ));
            } else {
                say!(
                    "RRW correlation ({} method): not resolved: {e}",
                    args.method
                );
            }
            return Ok(());
        }
        Err(e) => return Err(e.to_string()),
    };
    if args.input.json {
        let mut v = serde_json::to_value(&est).expect("an estimate serializes");
        v["method"] = json!(args.method);
        v["names"] = json!(rec.names());
        print(&with_gaps(v, &data));
        return Ok(());
    }
    say!(
        "{}",
        correlation_text(&args.method.to_string(), &est, rec.names())
    );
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
    let mut table = gyroarray::format::TextTable::new(
        &std::iter::once(String::new())
            .chain(names.iter().cloned())
            .collect::<Vec<_>>(),
    );
    for (i, name) in names.iter().enumerate() {
        let mut row = vec![name.clone()];
        for j in 0..names.len() {
            row.push(match (est.rho(i, j), &est.std_err) {
                _ if i == j => "1".into(),
                (None, _) => "invalid".into(),
                (Some(r), Some(se)) if se[i][j].is_finite() => {
                    gyroarray::format::value_se(r, se[i][j], 2)
                }
                (Some(r), _) => format!("{} (no error)", gyroarray::format::sig(r, 3)),
            });
        }
        table.row(row);
    }
    lines.push(table.render());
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
