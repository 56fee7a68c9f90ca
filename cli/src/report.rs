//! `gyroarray analyse`: the whole analysis of a record, as the page shows it for that file.

use std::path::PathBuf;

use gyroarray::analysis::identify::{TauRange, Term};
use gyroarray::analysis::measure::Value;
use gyroarray::analysis::run::{self, ChannelAnalysis, ModelChoice, RunAnalysis};
use gyroarray::format::{number, value_se, TextTable};

use crate::{data, io};

/// √q_ω the page's form starts with, °/h/√s (the paper's experiment).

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
    /// RRW (°/h^1.5, e.g. a datasheet's) for the gyros whose RRW the record does not resolve,
    /// so the identified model is complete and the Kalman filter runs (without --config).
    #[arg(long, conflicts_with = "config")]
    rrw: Option<f64>,
    /// Sample rate (Hz) of a file without a time column (default: the config's, if given).
    #[arg(long)]
    rate: Option<f64>,
    /// Fit every output's noise terms only to the Allan points with τ ≥ this (s), as
    /// `identify --tau-min` does.
    #[arg(long, allow_negative_numbers = true)]
    tau_min: Option<f64>,
    /// Fit only the Allan points with τ ≤ this (s), as `identify --tau-max` does.
    #[arg(long, allow_negative_numbers = true)]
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

fn measured(v: Option<&Value>) -> String {
    v.map_or_else(|| "—".into(), |v| value_se(v.value, v.std_err, 3))
}

fn terms_row(label: &str, a: &ChannelAnalysis) -> Vec<String> {
    let o = &a.output;
    vec![
        label.to_string(),
        measured(o.arw_deg_rt_h.as_ref()),
        measured(Some(&o.bias_drift_deg_h)),
        measured(o.rrw_deg_h_rt_h.as_ref()),
        measured(a.bias_instability_deg_h.as_ref()),
        measured(Some(&a.noise_density_deg_s_rt_hz)) + if disagrees(a) { " ≠" } else { "" },
    ]
}

/// Whether the row's noise density disagrees with its Allan terms (marked ≠, the note says how).
fn disagrees(a: &ChannelAnalysis) -> bool {
    a.noise_density_check.as_ref().is_some_and(|c| !c.agrees)
}

/// The analysis as text: what was read, the noise terms of every output, the filter and the
/// correlation, and the notes.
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
    let mut t = TextTable::new(&[
        "output",
        "ARW °/√h",
        "bias drift °/h",
        "RRW °/h^1.5",
        "bias instab. °/h",
        "ND °/s/√Hz",
        "RF",
        "RF theory",
        "ARW RF",
        "ARW RF theory",
    ]);
    let s = &a.single;
    t.row(vec![
        format!("single gyro (mean of {})", s.gyros),
        measured(s.arw_deg_rt_h.as_ref()),
        measured(Some(&s.bias_drift_deg_h)),
        measured(s.rrw_deg_h_rt_h.as_ref()),
        measured(s.bias_instability_deg_h.as_ref()),
        measured(Some(&s.noise_density_deg_s_rt_hz)),
        "1".into(),
        "1".into(),
        "1".into(),
        "1".into(),
    ]);
    if let Some(c) = &a.combined {
        for c in c.all() {
            let mut row = terms_row(&c.analysis.name, &c.analysis);
            // A term the optimal combination measures above the mean's: marked, the note says why.
            for w in &c.worse_than_mean {
                let col = if w.term == Term::AngleRandomWalk {
                    1
                } else {
                    3
                };
                row[col].push_str(" >mean");
            }
            let theory = |v: Option<f64>, se: Option<f64>| match (v, se) {
                (Some(v), Some(se)) if se > 0.0 => value_se(v, se, 3),
                (Some(v), _) => number(v, 4),
                (None, _) => "—".into(),
            };
            row.push(measured(c.rf_measured.as_ref()));
            row.push(theory(c.rf_theory, c.rf_theory_std_err));
            row.push(measured(c.arw_rf_measured.as_ref()));
            row.push(theory(c.arw_rf_theory, c.arw_rf_theory_std_err));
            t.row(row);
        }
    }
    for g in &a.channels {
        t.row(terms_row(&g.name, g));
    }
    out.push_str(&t.render());
    out.push_str(&format!(
        "(value ± one standard error; the single gyro's errors assume {})\n",
        s.std_err_basis
    ));
    let rows = a.combined.iter().flat_map(|c| c.all());
    if rows.clone().any(|c| !c.worse_than_mean.is_empty())
        || rows.map(|c| &c.analysis).chain(&a.channels).any(disagrees)
    {
        out.push_str("(≠: the noise density disagrees with the row's Allan terms; >mean: the optimal combination measures above the mean; the notes say why)\n");
    }
    if let Some(g) = &a.gain {
        let bw = g.bandwidth_hz.map_or_else(
            || "above Nyquist".into(),
            |f| format!("{} Hz", number(f, 4)),
        );
        out.push_str(&format!(
            "\nfilter: −3 dB bandwidth {bw}, DC gain {}, {} iterations to converge\n",
            number(g.dc_gain, 10),
            g.iterations_text()
        ));
    }
    if let Some(c) = &a.correlation {
        if let Some(e) = c.allan.ok() {
            let names: Vec<String> = a.channels.iter().map(|ch| ch.name.clone()).collect();
            out.push_str(&format!(
                "\n{}\n",
                crate::analyse::correlation_text("allan", e, &names)
            ));
        }
    }
    if !a.notes.is_empty() {
        out.push('\n');
        for n in &a.notes {
            out.push_str(&format!("note: {n}\n"));
        }
    }
    out
}
