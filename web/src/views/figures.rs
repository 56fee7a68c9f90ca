//! Chart specs for the page's figures, from a [`RunAnalysis`] and its record.

use gyroarray::analysis::allan;
use gyroarray::analysis::correlation::Estimate;
use gyroarray::analysis::identify::Term;
use gyroarray::analysis::run::{ChannelAnalysis, CombinedAnalysis, RowTerm, RunAnalysis};
use gyroarray::format;
use gyroarray::fusion::{self, freq, FusionMethod, GainReport};
use gyroarray::model::ArrayModel;
use gyroarray::record::Record;
use gyroarray::reproduce::{figure4_for, Figure4Error};
use gyroarray::units;
use nalgebra::DMatrix;

use super::{Charts, Figure, ENVELOPE_BUCKETS};
use crate::charts::heatmap::HeatmapChart;
use crate::charts::timeseries::envelope;
use crate::charts::xy::{AxisKind, AxisSpec, Curve, Dots, Layout, Line, Mark, Panel, XyChart};
use crate::charts::{ChartSpec, Role};
use gyroarray::format::{Cell, Table};

/// A combined output's role in the charts' style.
fn role_of(c: &CombinedAnalysis) -> Role {
    match c.method {
        FusionMethod::Kalman | FusionMethod::KalmanTimeVarying => Role::Kalman,
        FusionMethod::Optimal => Role::Optimal,
        FusionMethod::Mean => Role::Mean,
    }
}

/// A curve per gyro of `run`, then per combined output: `f(analysis, role, combined)`.
fn each_output(run: &RunAnalysis, f: impl Fn(&ChannelAnalysis, Role, bool) -> Curve) -> Vec<Curve> {
    let gyros = (run.channels.iter().enumerate()).map(|(i, g)| f(g, Role::Gyro(i), false));
    let combined = run.combined.iter().flat_map(|c| c.all());
    gyros
        .chain(combined.map(|c| f(&c.analysis, role_of(c), true)))
        .collect()
}

/// Figures 5(a) and 5(b): the component outputs, and the combined ones over them.
pub(super) fn timeseries(charts: &mut Charts, record: &Record, run: &RunAnalysis) {
    // The envelope has 2·ENVELOPE_BUCKETS values spread over the record when it is longer.
    let dt = if record.len() > 2 * ENVELOPE_BUCKETS {
        record.duration_s() / (2 * ENVELOPE_BUCKETS) as f64
    } else {
        record.period_s()
    };
    let series = |label: &str, role, envelope: Vec<f64>| {
        Curve::steps(label, role, 0.0, dt, envelope).enveloping(record.len())
    };
    let mut curves: Vec<Curve> = (record.channels().iter().zip(record.names()).enumerate())
        .map(|(i, (y, name))| series(name, Role::Gyro(i), envelope(y, ENVELOPE_BUCKETS)))
        .collect();
    // The spikes as dots over the gyros' lines, in both figures.
    let spikes = run.spikes.iter().flat_map(|s| &s.channels).map(|c| Curve {
        dots: Dots::Only,
        ..Curve::new(
            format!(
                "{}: {}",
                c.channel,
                format::count(c.count, "spike", "spikes")
            ),
            Role::Theory,
            c.time_s.clone(),
            c.rate_deg_s.clone(),
        )
    });
    let spikes: Vec<Curve> = spikes.collect();
    let chart = |title: &str, curves| {
        let rate = AxisSpec::new(AxisKind::Linear, "rate (°/s)", "rate_deg_s");
        ChartSpec::Xy(XyChart::single(
            title,
            time_axis(),
            rate,
            curves,
            Vec::new(),
        ))
    };
    let with_spikes = |c: &[Curve]| [c, &spikes].concat();
    charts.put(
        Figure::Fig5a,
        chart("Component gyro outputs", with_spikes(&curves)),
    );
    let Some(combined) = &run.combined else {
        return;
    };
    let all = combined.all().into_iter();
    curves.extend(all.map(|c| series(&c.analysis.name, role_of(c), c.envelope.clone())));
    super::hidden::series(&mut curves);
    let curves = with_spikes(&curves);
    let title = "Combined output against the component gyros";
    charts.put(Figure::Fig5b, chart(title, curves));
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
) -> Curve {
    let scaled = |v: &[f64]| v.iter().map(|x| x * scale).collect();
    Curve {
        lo: if band { scaled(&c.lo) } else { Vec::new() },
        hi: if band { scaled(&c.hi) } else { Vec::new() },
        n: c.n_terms.clone(),
        ..Curve::new(label, role, c.tau_s.clone(), scaled(&c.adev))
    }
}

/// The time axis of records and the filter's traces.
fn time_axis() -> AxisSpec {
    AxisSpec::new(AxisKind::Linear, "time (s)", "time_s")
}

/// The τ axis of Allan deviations and residuals.
pub(super) fn tau_axis() -> AxisSpec {
    AxisSpec::new(AxisKind::Log, "τ (s)", "tau_s")
}

/// An Allan deviation chart, its deviations in `unit`.
pub(super) fn allan_chart(
    title: &str,
    unit: &str,
    curves: Vec<Curve>,
    guides: Vec<Mark>,
) -> ChartSpec {
    let label = format!("Allan deviation ({unit})");
    let y = AxisSpec::new(AxisKind::Log, &label, "adev");
    ChartSpec::Xy(XyChart::single(title, tau_axis(), y, curves, guides))
}

/// `a`'s Allan curve in °/h.
fn channel_curve(a: &ChannelAnalysis, role: Role, band: bool) -> Curve {
    let deg_h = units::bias_from_internal(1.0);
    allan_curve(a.name.clone(), role, &a.output.summary.allan, deg_h, band)
}

/// Figures 9/13: Allan deviation of every gyro and of the combined outputs, in °/h, with
/// −½ and +½ guides through the first gyro's identified ARW and RRW.
pub(super) fn allan(charts: &mut Charts, run: &RunAnalysis) {
    let mut curves = each_output(run, channel_curve);
    let mut guides = Vec::new();
    if let Some(g) = run.channels.first() {
        // σ(τ) = N/√τ: at τ = 1 s it is N (°/√s → °/h per unit √s); σ(τ) = K√(τ/3): at 3 s, K.
        let best = &g.output.summary.best;
        let guide = |slope, tau, value, label| {
            Mark::new(Line::Slope(slope), tau, value, label, Role::Guide)
        };
        if let Some(n) = best.get(Term::AngleRandomWalk) {
            let value = units::bias_from_internal(units::arw_to_internal(n.value));
            guides.push(guide(-0.5, 1.0, value, "−½ ARW"));
        }
        if let Some(k) = best.get(Term::RateRandomWalk) {
            let value = units::bias_from_internal(units::rrw_to_internal(k.value));
            guides.push(guide(0.5, 3.0, value, "+½ RRW"));
        }
    }
    super::hidden::allan(&mut curves);
    charts.put(
        Figure::Fig9,
        allan_chart("Allan deviation", "°/h", curves, guides),
    );
}

/// Figure 12: noise density √PSD of every gyro and of the combined outputs.
pub(super) fn noise_density(charts: &mut Charts, run: &RunAnalysis) {
    let curve = |a: &ChannelAnalysis, role: Role, _| {
        let density = a.psd.psd.iter().map(|p| libm::sqrt(*p)).collect();
        Curve::new(a.name.clone(), role, a.psd.freq_hz.clone(), density)
    };
    let curves = each_output(run, curve);
    // Read-out levels of the first gyro and the virtual gyro, labelled at the right end.
    let level = |a: &ChannelAnalysis, name: &str, role| {
        let nd = a.output.terms.get(RowTerm::NoiseDensity)?.value;
        Some(Mark::new(
            Line::Slope(0.0),
            f64::MAX,
            nd,
            format!("{name}: {nd:.4}"),
            role,
        ))
    };
    let first = run
        .channels
        .first()
        .and_then(|g| level(g, &g.name, Role::Gyro(0)));
    let kalman = run.combined.as_ref().and_then(|c| c.kalman.as_ref());
    let kalman = kalman.and_then(|k| level(&k.analysis, "virtual gyro", Role::Kalman));
    let levels = first.into_iter().chain(kalman).collect();
    let y = AxisSpec::new(
        AxisKind::Log,
        "noise density (°/s/√Hz)",
        "density_deg_s_rt_hz",
    );
    let chart = XyChart::single("Noise density", freq_axis(), y, curves, levels);
    charts.put(Figure::Fig12, ChartSpec::Xy(chart));
}

fn freq_axis() -> AxisSpec {
    AxisSpec::new(AxisKind::Log, "frequency (Hz)", "freq_hz")
}

/// Figures 2 and 11 for the filter of `n` gyros at period `t` (s) with its `gain` report.
pub(super) fn gain(charts: &mut Charts, n: usize, t: f64, gain: &GainReport) -> Result<(), String> {
    if let Some(trace) = &gain.trace {
        // Gyro 1's entries stand for all: the paper's Figure 2 plots a few components.
        let column = |rows: &[Vec<f64>], j: usize| rows.iter().map(|r| r[j]).collect::<Vec<f64>>();
        // Sample i is step i + 1 of the recursion, at (i + 1)·t.
        let trace_of = |label: &str, role, y| Curve::steps(label, role, t, t, y);
        let p = vec![
            trace_of("P b1,b1", Role::Gyro(0), column(&trace.p_diag, 0)),
            trace_of("P ω,ω", Role::Kalman, column(&trace.p_diag, n)),
            trace_of("P b1,ω", Role::Series(2), trace.p_b1_omega.clone()),
        ];
        let mut k = vec![
            trace_of("K ω,1", Role::Kalman, column(&trace.k_omega, 0)),
            trace_of("K b1,1", Role::Gyro(0), column(&trace.k_b1, 0)),
        ];
        if n > 1 {
            k.push(trace_of("K b1,2", Role::Series(2), column(&trace.k_b1, 1)));
        }
        let panel = |title: &str, y, curves| Panel {
            title: title.into(),
            ..Panel::new(y, curves)
        };
        let p_axis = AxisSpec::new(AxisKind::Linear, "P ((°/s)²)", "p");
        let k_axis = AxisSpec::new(AxisKind::Linear, "K (dimensionless)", "k");
        let chart = XyChart {
            title: "Covariance P(t) and gain K(t)".into(),
            x: time_axis(),
            panels: vec![
                panel("(a) covariance P", p_axis, p),
                panel("(b) gain K", k_axis, k),
            ],
            layout: Layout::SideBySide,
            caption: gain.trace_caption(t),
        };
        charts.put(Figure::Fig2, ChartSpec::Xy(chart));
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
    // −3 dB labelled at the left end of its line; the bandwidth below it.
    let mut marks = vec![Mark::new(
        Line::Slope(0.0),
        f64::MIN_POSITIVE,
        -3.0,
        "−3 dB",
        Role::Guide,
    )];
    if let Some(bw) = bandwidth_hz {
        let label = format!("−3 dB at {} Hz", format::sig(bw, 3));
        marks.push(Mark::new(Line::Vertical, bw, -3.0, label, Role::Kalman));
    }
    let curve = |y| vec![Curve::new("|G(f)|", Role::Kalman, r.freq_hz.clone(), y)];
    let magnitude = Panel {
        marks,
        ..Panel::new(
            AxisSpec::new(AxisKind::Linear, "magnitude (dB)", "magnitude_db").including(&[-3.0]),
            curve(r.magnitude_db.clone()),
        )
    };
    // The phase axis spans at least 0 to −10 °: a lag of 10⁻⁴ ° is drawn as the flat line it
    // is, not blown up on an axis of 10⁻⁴ ° ticks.
    let degrees = r.phase_rad.iter().map(|p| p.to_degrees()).collect();
    let phase_axis = AxisSpec::new(AxisKind::Linear, "phase (°)", "phase_deg");
    let phase = Panel::new(phase_axis.including(&[0.0, -10.0]), curve(degrees));
    let chart = XyChart {
        title: "Frequency response of the Kalman virtual gyro".into(),
        x: freq_axis(),
        panels: vec![magnitude, phase],
        layout: Layout::Stacked,
        caption: GainReport::response_caption(bandwidth_hz),
    };
    charts.put(Figure::Fig11, ChartSpec::Xy(chart));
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
    let rf_curve = |(i, c): (usize, &gyroarray::fusion::theory::RfCurve)| {
        let (n, rf) = c.points.iter().map(|p| (p.0 as f64, p.1)).unzip();
        Curve {
            dots: Dots::OnLine,
            ..Curve::new(rho_label(c.rho), Role::Series(i), n, rf)
        }
    };
    let n = AxisSpec::new(AxisKind::Count, "number of gyros N (count)", "N");
    // Short: the rotated description must fit a phone-height panel; the title says the rest.
    let rf = AxisSpec::new(AxisKind::Linear, "RF (×)", "RF").including(&[0.0]);
    let title = "Drift reduction factor against the number of gyros";
    let drawn = curves.iter().enumerate().map(rf_curve).collect();
    let chart = ChartSpec::Xy(XyChart::single(title, n, rf, drawn, Vec::new()));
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

/// "ρ = −0.1", "ρ = 0", "ρ = 0.3".
fn rho_label(rho: f64) -> String {
    let v = if rho == 0.0 { 0.0 } else { rho };
    crate::charts::typographic_minus(format!("ρ = {v}"))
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

#[cfg(test)]
mod tests {
    #[test]
    fn rho_labels() {
        assert_eq!(super::rho_label(-0.1), "ρ = −0.1");
        assert_eq!(super::rho_label(-0.0), "ρ = 0");
        assert_eq!(super::rho_label(0.3), "ρ = 0.3");
        assert_eq!(super::rho_label(-0.142), "ρ = −0.142");
    }
}
