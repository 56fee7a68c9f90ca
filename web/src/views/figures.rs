//! Chart specs for the page's figures, from a [`RunAnalysis`] and its record.

use gyroarray::analysis::allan;
use gyroarray::analysis::correlation::Estimate;
use gyroarray::analysis::identify::Term;
use gyroarray::analysis::run::{ChannelAnalysis, CombinedAnalysis, RunAnalysis};
use gyroarray::format;
use gyroarray::fusion::{self, freq, FusionMethod, GainReport};
use gyroarray::model::ArrayModel;
use gyroarray::record::Record;
use gyroarray::reproduce::{figure4_for, Figure4Error};
use gyroarray::units;
use nalgebra::DMatrix;

use super::{Charts, Figure, ENVELOPE_BUCKETS};
use crate::charts::allan::{AllanChart, AllanCurve, Guide};
use crate::charts::covtrace::CovTraceChart;
use crate::charts::freqresp::{FreqRespChart, Response};
use crate::charts::heatmap::HeatmapChart;
use crate::charts::psd::{Level, PsdChart, PsdCurve};
use crate::charts::theory::{RfCurve, TheoryChart};
use crate::charts::timeseries::{envelope, TimeseriesChart};
use crate::charts::{ChartSpec, Role, Series};
use gyroarray::format::{Cell, Table};

/// A combined output's role in the charts' style.
fn role_of(c: &CombinedAnalysis) -> Role {
    match c.method {
        FusionMethod::Kalman | FusionMethod::KalmanTimeVarying => Role::Kalman,
        FusionMethod::Optimal => Role::Optimal,
        FusionMethod::Mean => Role::Mean,
    }
}

/// Figures 5(a) and 5(b): the component outputs, and the combined ones over them.
pub(super) fn timeseries(charts: &mut Charts, record: &Record, run: &RunAnalysis) {
    // The envelope has 2·ENVELOPE_BUCKETS values spread over the record when it is longer.
    let dt = if record.len() > 2 * ENVELOPE_BUCKETS {
        record.duration_s() / (2 * ENVELOPE_BUCKETS) as f64
    } else {
        record.period_s()
    };
    let gyros: Vec<Series> = record
        .channels()
        .iter()
        .zip(record.names())
        .enumerate()
        .map(|(i, (y, name))| Series {
            label: name.clone(),
            role: Role::Gyro(i),
            values: envelope(y, ENVELOPE_BUCKETS),
        })
        .collect();
    let t0 = record.t0_s();
    charts.put(
        Figure::Fig5a,
        ChartSpec::Timeseries(TimeseriesChart {
            title: "Component gyro outputs".into(),
            t0_s: t0,
            dt_s: dt,
            series: gyros.clone(),
        }),
    );
    let Some(combined) = &run.combined else {
        return;
    };
    let mut series = gyros;
    series.extend(combined.all().into_iter().map(|c| Series {
        label: c.analysis.name.clone(),
        role: role_of(c),
        values: envelope(&c.series, ENVELOPE_BUCKETS),
    }));
    super::hidden::series(&mut series);
    charts.put(
        Figure::Fig5b,
        ChartSpec::Timeseries(TimeseriesChart {
            title: "Combined output against the component gyros".into(),
            t0_s: t0,
            dt_s: dt,
            series,
        }),
    );
}

/// Deviations in °/s, in °/h.
pub(super) fn deg_h(v: &[f64]) -> Vec<f64> {
    v.iter().map(|&x| units::bias_from_internal(x)).collect()
}

/// A record's Allan curve `c` as a chart's curve, its values times `scale` (the chart's unit
/// per unit of the record), with its 68 % band when `band`.
pub(super) fn allan_curve(
    label: String,
    role: Role,
    c: &allan::AllanCurve,
    scale: f64,
    band: bool,
) -> AllanCurve {
    let scaled = |v: &[f64]| v.iter().map(|x| x * scale).collect();
    AllanCurve {
        label,
        role,
        tau_s: c.tau_s.clone(),
        adev: scaled(&c.adev),
        lo: if band { scaled(&c.lo) } else { Vec::new() },
        hi: if band { scaled(&c.hi) } else { Vec::new() },
        n: c.n_terms.clone(),
    }
}

/// `a`'s Allan curve in °/h.
fn channel_curve(a: &ChannelAnalysis, role: Role, band: bool) -> AllanCurve {
    let deg_h = units::bias_from_internal(1.0);
    allan_curve(a.name.clone(), role, &a.output.summary.allan, deg_h, band)
}

/// Figures 9/13: Allan deviation of every gyro and of the combined outputs, in °/h, with
/// −½ and +½ guides through the first gyro's identified ARW and RRW.
pub(super) fn allan(charts: &mut Charts, run: &RunAnalysis) {
    let mut curves: Vec<AllanCurve> = run
        .channels
        .iter()
        .enumerate()
        .map(|(i, g)| channel_curve(g, Role::Gyro(i), false))
        .collect();
    if let Some(combined) = &run.combined {
        curves.extend(
            combined
                .all()
                .into_iter()
                .map(|c| channel_curve(&c.analysis, role_of(c), true)),
        );
    }
    let mut guides = Vec::new();
    if let Some(g) = run.channels.first() {
        // σ(τ) = N/√τ: at τ = 1 s it is N (°/√s → °/h per unit √s); σ(τ) = K√(τ/3): at 3 s, K.
        let best = &g.output.summary.best;
        if let Some(n) = best.get(Term::AngleRandomWalk) {
            let value = units::bias_from_internal(units::arw_to_internal(n.value));
            guides.push(Guide::arw(1.0, value));
        }
        if let Some(k) = best.get(Term::RateRandomWalk) {
            let value = units::bias_from_internal(units::rrw_to_internal(k.value));
            guides.push(Guide::rrw(3.0, value));
        }
    }
    super::hidden::allan(&mut curves);
    charts.put(
        Figure::Fig9,
        ChartSpec::Allan(AllanChart {
            title: "Allan deviation".into(),
            unit: "°/h".into(),
            curves,
            guides,
        }),
    );
}

/// Figure 12: noise density √PSD of every gyro and of the combined outputs.
pub(super) fn noise_density(charts: &mut Charts, run: &RunAnalysis) {
    let curve = |a: &ChannelAnalysis, role: Role| PsdCurve {
        label: a.name.clone(),
        role,
        freq_hz: a.psd.freq_hz.clone(),
        density: a.psd.psd.iter().map(|p| libm::sqrt(*p)).collect(),
    };
    let mut curves: Vec<_> = run
        .channels
        .iter()
        .enumerate()
        .map(|(i, g)| curve(g, Role::Gyro(i)))
        .collect();
    let mut levels = Vec::new();
    if let Some(g) = run.channels.first() {
        levels.push(Level {
            value: g.noise_density_deg_s_rt_hz.value,
            label: format!("{}: {:.4}", g.name, g.noise_density_deg_s_rt_hz.value),
            role: Role::Gyro(0),
        });
    }
    if let Some(combined) = &run.combined {
        curves.extend(
            combined
                .all()
                .into_iter()
                .map(|c| curve(&c.analysis, role_of(c))),
        );
        if let Some(k) = &combined.kalman {
            let nd = k.analysis.noise_density_deg_s_rt_hz.value;
            levels.push(Level {
                value: nd,
                label: format!("virtual gyro: {nd:.4}"),
                role: Role::Kalman,
            });
        }
    }
    charts.put(
        Figure::Fig12,
        ChartSpec::Psd(PsdChart {
            title: "Noise density".into(),
            unit: "°/s/√Hz".into(),
            curves,
            levels,
        }),
    );
}

/// Figures 2 and 11 for the filter of `n` gyros at period `t` (s) with its `gain` report.
pub(super) fn gain(charts: &mut Charts, n: usize, t: f64, gain: &GainReport) -> Result<(), String> {
    if let Some(trace) = &gain.trace {
        // Gyro 1's entries stand for all: the paper's Figure 2 plots a few components.
        let column = |rows: &[Vec<f64>], j: usize| rows.iter().map(|r| r[j]).collect::<Vec<f64>>();
        let series = |label: &str, role, values| Series {
            label: label.into(),
            role,
            values,
        };
        let p = vec![
            series("P b1,b1", Role::Gyro(0), column(&trace.p_diag, 0)),
            series("P ω,ω", Role::Kalman, column(&trace.p_diag, n)),
            series("P b1,ω", Role::Series(2), trace.p_b1_omega.clone()),
        ];
        let mut k = vec![
            series("K ω,1", Role::Kalman, column(&trace.k_omega, 0)),
            series("K b1,1", Role::Gyro(0), column(&trace.k_b1, 0)),
        ];
        if n > 1 {
            k.push(series("K b1,2", Role::Series(2), column(&trace.k_b1, 1)));
        }
        charts.put(
            Figure::Fig2,
            ChartSpec::Covtrace(CovTraceChart {
                title: "Covariance P(t) and gain K(t)".into(),
                dt_s: t,
                p_unit: "(°/s)²".into(),
                p,
                k,
                caption: gain.trace_caption(t),
            }),
        );
    }
    response(charts, n, t, &gain.gain, gain.bandwidth_hz)
}

/// Figure 11 for the steady-state `gain` ((N+1) rows × N) of `n` gyros at period `t` (s).
pub(super) fn response(
    charts: &mut Charts,
    n: usize,
    t: f64,
    gain: &[Vec<f64>],
    bandwidth_hz: Option<f64>,
) -> Result<(), String> {
    let k = DMatrix::from_fn(n + 1, n, |i, j| gain[i][j]);
    let freqs = freq::log_grid(t, 4.0, 400).map_err(|e| e.to_string())?;
    let r = freq::frequency_response(&k, t, &freqs).map_err(|e| e.to_string())?;
    charts.put(
        Figure::Fig11,
        ChartSpec::Freqresp(FreqRespChart {
            title: "Frequency response of the Kalman virtual gyro".into(),
            curves: vec![Response {
                label: "|G(f)|".into(),
                role: Role::Kalman,
                freq_hz: r.freq_hz,
                magnitude_db: r.magnitude_db,
                phase_deg: Some(r.phase_rad.iter().map(|p| p.to_degrees()).collect()),
                bandwidth_hz,
            }],
            caption: GainReport::response_caption(bandwidth_hz),
        }),
    );
    Ok(())
}

/// Figures 2 and 11 and the gain table for `model` alone (live updates of q_ω and ρ).
pub fn gain_views(model: &ArrayModel) -> Result<super::GainView, String> {
    let report = fusion::gain_report(model, gyroarray::analysis::run::GAIN_TRACE_LEN)
        .map_err(|e| e.to_string())?;
    let mut charts = Charts::default();
    gain(&mut charts, model.gyros(), model.period_s(), &report)?;
    Ok(super::GainView {
        charts,
        gain: super::tables::gain(&report),
    })
}

/// Figure 4 for the given ρ values up to `n_max` gyros ([`figure4_for`]: a whole number in
/// its range), and the table of where each curve stops (the last N at which the constant-ρ
/// matrix is positive definite).
///
/// # Errors
/// As [`figure4_for`].
pub fn figure4(rhos: &[f64], n_max: f64) -> Result<super::Figure4View, Figure4Error> {
    let curves = figure4_for(rhos, n_max)?;
    let chart = ChartSpec::Theory(TheoryChart {
        title: "Drift reduction factor against the number of gyros".into(),
        curves: curves
            .iter()
            .map(|c| RfCurve {
                rho: c.rho,
                n: c.points.iter().map(|p| p.0).collect(),
                rf: c.points.iter().map(|p| p.1).collect(),
            })
            .collect(),
    });
    let mut table = Table::new(&[
        "ρ",
        "last positive-definite N",
        "RF there",
        "limit −1/(N−1) at that N",
    ]);
    for c in &curves {
        let last = c.points.last();
        let limit = last
            .filter(|p| p.0 > 1)
            .map(|p| gyroarray::model::rho_range(p.0).lower);
        table.row(vec![
            Cell::number(c.rho),
            Cell::maybe(last.map(|p| p.0 as f64)),
            Cell::maybe(last.map(|p| p.1)),
            Cell::maybe(limit),
        ]);
    }
    Ok(super::Figure4View { chart, table })
}

fn heatmap(title: &str, m: &[Vec<f64>], decimals: usize) -> ChartSpec {
    ChartSpec::Heatmap(HeatmapChart {
        title: title.into(),
        n: m.len(),
        values: m.iter().flatten().copied().collect(),
        decimals,
    })
}

/// Decimals of an exact matrix (the truth).
const EXACT_DECIMALS: usize = 4;

/// The title of an estimate's heatmap with the range of its standard errors, and the
/// decimals its cells get: to the smallest error's second significant digit (at most
/// [`EXACT_DECIMALS`]), 2 when there are no errors.
fn estimate_title(title: &str, e: &Estimate) -> (String, usize) {
    let errors: Vec<f64> = e
        .std_err
        .iter()
        .flat_map(|se| {
            se.iter().enumerate().flat_map(move |(i, row)| {
                row.iter()
                    .enumerate()
                    .filter(move |&(j, v)| j != i && v.is_finite() && *v > 0.0)
                    .map(|(_, v)| *v)
            })
        })
        .collect();
    let lo = errors.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = errors.iter().copied().fold(0.0, f64::max);
    if errors.is_empty() {
        return (format!("{title}; no standard errors (see the table)"), 2);
    }
    let decimals =
        (1 - libm::floor(libm::log10(lo)) as i32).clamp(0, EXACT_DECIMALS as i32) as usize;
    let range = if format::sig(lo, 2) == format::sig(hi, 2) {
        format::sig(lo, 2)
    } else {
        format!("{}–{}", format::sig(lo, 2), format::sig(hi, 2))
    };
    (format!("{title}; standard errors {range}"), decimals)
}

/// The true RRW correlation (for a simulation) and both estimates from the record, as
/// heatmaps.
pub(super) fn correlation(charts: &mut Charts, run: &RunAnalysis) {
    let Some(c) = &run.correlation else {
        return;
    };
    if let Some(truth) = &c.truth {
        charts.put(
            Figure::CorrTruth,
            heatmap("Simulated RRW correlation (truth)", truth, EXACT_DECIMALS),
        );
    }
    for (figure, title, est) in [
        (Figure::CorrPaper, "Paper's method (eqs 12–17)", &c.paper),
        (Figure::CorrAllan, "Allan covariance", &c.allan),
    ] {
        // Only an estimate that means something is drawn: a record without a resolvable RRW
        // gets no heatmap of numbers that look like answers (the notes say why), and an entry
        // that is not a correlation is a grey cell.
        if let Some(e) = est.ok().filter(|e| e.resolved) {
            let m: Vec<Vec<f64>> = e
                .rrw_correlation
                .iter()
                .map(|row| row.iter().map(|v| v.unwrap_or(f64::NAN)).collect())
                .collect();
            let (title, decimals) = estimate_title(title, e);
            charts.put(figure, heatmap(&title, &m, decimals));
        }
    }
}
