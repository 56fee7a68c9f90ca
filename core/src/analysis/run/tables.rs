//! The result tables of a run, from its [`RunAnalysis`], for the CLI and the page.

use crate::analysis::correlation::MonteCarlo;
use crate::analysis::correlation::{Estimate, Estimated};
use crate::analysis::measure::ratio_of;
use crate::analysis::run::checks::Verdict as Theory;
use crate::analysis::run::{ChannelAnalysis, Reduction, ReductionFactor, RowTerm, RunAnalysis};
use crate::format;
use crate::fusion::GainReport;
use crate::io::input::Loaded;
use crate::io::report::list_some;
use crate::model::config::PerGyro;

use crate::format::{Cell, Table, Verdict};

/// The columns of an output's row after its label: ARW, bias drift, RRW, bias instability,
/// noise density.
fn terms(a: &ChannelAnalysis) -> Vec<Cell> {
    let nd_disagrees = a.noise_density_check.as_ref().is_some_and(|c| !c.agrees);
    RowTerm::ALL
        .map(|t| {
            let flag = t == RowTerm::NoiseDensity && nd_disagrees;
            Cell::maybe_measured(a.output.terms.get(t))
                .judged(flag.then_some(Verdict::DisagreesWithTerms))
        })
        .into()
}

/// A theory value: exact for a given or simulated model, ± its standard error when the model
/// was estimated from the record; with whether the measured value agrees with it.
fn theory_cell(f: &ReductionFactor) -> Cell {
    let cell = match (f.theory, f.theory_std_err) {
        (Some(v), Some(se)) if se > 0.0 => Cell::estimate(v, se),
        (v, _) => Cell::maybe(v),
    };
    cell.judged(f.versus_theory.as_ref().map(|c| match c.verdict {
        Theory::Agrees => Verdict::Agrees,
        Theory::Differs => Verdict::Differs,
        Theory::CannotCompare => Verdict::CannotCompare,
    }))
}

/// Table "noise-terms": the single gyro (mean over the array), each combined output and each
/// gyro: ARW, bias drift (Allan minimum), RRW, bias instability, noise density, RF = RRW ratio
/// (eq. 28) measured and in theory.
pub fn noise_terms(run: &RunAnalysis) -> Table {
    let mut head = vec!["output"];
    head.extend(RowTerm::ALL.map(RowTerm::in_words));
    head.extend(
        Reduction::ALL
            .into_iter()
            .flat_map(|r| r.in_words().into_iter().skip(1)),
    );
    let mut t = Table::new(&head);
    let s = &run.single;
    let mut row = vec![Cell::text(format!("single gyro (mean of {})", s.gyros))];
    row.extend(RowTerm::ALL.map(|t| Cell::maybe_measured(s.terms.get(t))));
    row.extend([1.0; 4].map(Cell::number));
    t.row(row);
    if let Some(combined) = &run.combined {
        for c in combined.all() {
            let mut row = vec![Cell::text(c.analysis.name.clone())];
            row.extend(terms(&c.analysis));
            for w in &c.worse_than_mean {
                if let Some(t) = RowTerm::of(w.term) {
                    let col = 1 + t as usize;
                    row[col].verdict = Some(Verdict::AboveMean);
                }
            }
            for f in Reduction::ALL.map(|r| c.rf.get(r)) {
                row.push(Cell::maybe_measured(f.measured.as_ref()));
                row.push(theory_cell(f));
            }
            t.row(row);
        }
    }
    // A gyro's RF is the single gyro's RRW over its own (how it compares with the average).
    for g in &run.channels {
        let mut row = vec![Cell::text(g.name.clone())];
        row.extend(terms(g));
        for r in Reduction::ALL {
            let t = r.term();
            let rf = ratio_of(s.terms.get(t), g.output.terms.get(t));
            row.extend([Cell::maybe_measured(rf.as_ref()), Cell::missing()]);
        }
        t.row(row);
    }
    t
}

/// Table "gain": the steady-state filter's summary.
pub fn gain(gain: &GainReport) -> Table {
    let mut t = Table::new(&["quantity", "value"]);
    let weights = gain
        .weights
        .iter()
        .map(|w| format::sig(*w, 4))
        .collect::<Vec<_>>()
        .join(", ");
    let iterations = format!(
        "iterations to converge (relative change < {:e})",
        gain.tolerance
    );
    let rows = [
        (
            iterations.as_str(),
            gain.iterations.map_or_else(
                || Cell::text(gain.iterations_text()),
                |n| Cell::number(n as f64),
            ),
        ),
        (
            "−3 dB bandwidth (Hz)",
            gain.bandwidth_hz
                .map_or_else(|| Cell::text("above Nyquist"), Cell::number),
        ),
        ("DC gain q_ω/(q_ω + D_vg)", Cell::number(gain.dc_gain)),
        (
            "virtual gyro RRW, theory (°/h/√h)",
            Cell::number(gain.rrw_vg_deg_h_rt_h),
        ),
        ("drift reduction factor, theory", Cell::number(gain.rf)),
        ("optimal weights", Cell::text(weights)),
    ];
    for (label, cell) in rows {
        t.row(vec![Cell::text(label), cell]);
    }
    t
}

/// Table "monte-carlo": each pair's true ρ and both estimators' mean and spread over the
/// seeds.
pub fn monte_carlo(mc: &MonteCarlo, runs: usize) -> Table {
    let mut t = Table::new(&[
        "pair",
        "truth",
        "paper: mean",
        "paper: spread",
        "Allan cov.: mean",
        "Allan cov.: spread",
    ])
    .captioned(format!(
        "Over {runs} seeds (paper method: {} gave an estimate; Allan covariance: {})",
        mc.paper.runs, mc.allan.runs
    ));
    let n = mc.truth.len();
    for i in 0..n {
        for j in 0..i {
            t.row(vec![
                Cell::text(format!("ρ{}{}", j + 1, i + 1)),
                Cell::number(mc.truth[i][j]),
                Cell::number(mc.paper.mean[i][j]),
                Cell::number(mc.paper.std[i][j]),
                Cell::number(mc.allan.mean[i][j]),
                Cell::number(mc.allan.std[i][j]),
            ]);
        }
    }
    t
}

/// Table "data-summary": what was read from the user's file `file`, and the filter model
/// identified from it.
pub fn data_summary(file: &str, loaded: &Loaded, run: &RunAnalysis) -> Table {
    let mut t = Table::new(&["", file]);
    let r = &run.record;
    let rep = &loaded.report;
    let left_out = if rep.rows_dropped.is_empty() {
        "none".to_string()
    } else {
        rep.rows_dropped
            .iter()
            .map(|d| {
                let lines: Vec<String> = d.lines.iter().map(|l| l.to_string()).collect();
                format!(
                    "{} ({}): lines {}",
                    d.lines.len(),
                    d.reason,
                    list_some(&lines, 12)
                )
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    let mut rows = vec![
        ("file", Cell::text(file)),
        ("format", Cell::text(loaded.describe())),
        ("channels analysed", Cell::text(r.names.join(", "))),
        ("channels found", Cell::text(rep.channel_lines().join("; "))),
        ("samples per channel", Cell::number(r.samples as f64)),
        (
            "sample rate (Hz)",
            Cell::labelled(r.sample_rate_hz, rep.rate_line()),
        ),
        ("duration (s)", Cell::number(r.duration_s)),
    ];
    if let Some(j) = rep.jitter_line() {
        rows.push(("time stamps", Cell::text(j)));
        rows.push(("gaps", Cell::text(rep.gaps_line())));
    }
    rows.push(("rows left out", Cell::text(left_out)));
    for n in &rep.notes {
        rows.push(("note", Cell::text(n.clone())));
    }
    let list = |p: &PerGyro| match p {
        PerGyro::Shared(v) => format::number(*v, 4),
        PerGyro::Each(v) => v
            .iter()
            .map(|x| format::number(*x, 4))
            .collect::<Vec<_>>()
            .join(", "),
    };
    match &run.model {
        Some(m) => {
            rows.push((
                "filter model (identified) ARW °/√h",
                Cell::text(list(&m.config.arw_deg_rt_h)),
            ));
            rows.push((
                "filter model (identified) RRW °/h/√h",
                Cell::text(list(&m.config.rrw_deg_h_rt_h)),
            ));
            for a in &m.assumed {
                rows.push(("filter model: assumed", Cell::text(a.clone())));
            }
            if let Some(why) = run.combined.as_ref().and_then(|c| c.kalman_not_available.as_ref()) {
                rows.push(("Kalman virtual gyro", Cell::text(why.clone())));
            }
        }
        None => rows.push((
            "fusion",
            Cell::text(match run.combined.as_ref().map(|c| c.olc.is_some()) {
                Some(true) => "no Kalman filter (the RRW is not resolved): the mean and the optimal combination on the white-noise covariance; type an RRW to run the filter",
                Some(false) => "no Kalman filter: the mean only (see the notes in the Allan section)",
                None => "none (one channel, no model)",
            }),
        )),
    }
    for (label, cell) in rows {
        t.row(vec![Cell::text(label), cell]);
    }
    t
}

/// Table "correlation": each pair's RRW correlation by both methods, with one standard error
/// and the 95 % interval, beside the truth of a simulation.
pub fn correlation(run: &RunAnalysis) -> Option<Table> {
    let c = run.correlation.as_ref()?;
    let names = &run.record.names;
    let mut head = vec!["pair".to_string()];
    if c.truth.is_some() {
        head.push("truth".into());
    }
    for m in ["paper's method", "Allan covariance"] {
        head.push(format!("{m}: ρ ± se"));
        head.push(format!("{m}: 95 % interval"));
    }
    let mut t = Table::new(&head).captioned(
        "RRW correlation of each pair, ± one standard error (the Allan covariance's analytic, the paper method's by a parametric bootstrap on the identified model); — where there is no estimate, invalid where the method's number is outside [−1, 1].",
    );
    let cells = |e: &Estimated<Estimate>, i: usize, j: usize| -> [Cell; 2] {
        let Some(est) = e.ok() else {
            return [Cell::text("no estimate"), Cell::missing()];
        };
        if !est.resolved {
            return [Cell::text("not resolved"), Cell::missing()];
        }
        match est.rho(i, j) {
            None => [Cell::text("invalid"), Cell::missing()],
            Some(r) => {
                let se = est
                    .std_err
                    .as_ref()
                    .map(|s| s[i][j])
                    .filter(|s| s.is_finite());
                let iv = est
                    .interval95
                    .as_ref()
                    .map(|v| v[i][j])
                    .filter(|v| v[0].is_finite());
                let value = match se {
                    Some(se) => Cell::estimate(r, se),
                    None => Cell::labelled(r, format!("{} (no error)", format::sig(r, 3))),
                };
                let interval = iv.map_or_else(Cell::missing, |[lo, hi]| {
                    Cell::text(format!("[{}, {}]", format::sig(lo, 2), format::sig(hi, 2)))
                });
                [value, interval]
            }
        }
    };
    for i in 0..names.len() {
        for j in 0..i {
            let mut row = vec![Cell::text(format!("{}–{}", names[j], names[i]))];
            if let Some(truth) = &c.truth {
                row.push(Cell::number(truth[i][j]));
            }
            row.extend(cells(&c.paper, i, j));
            row.extend(cells(&c.allan, i, j));
            t.row(row);
        }
    }
    Some(t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::run::{analyse, ModelChoice};
    use crate::model::config::PerGyro;

    /// The run of `an_optimal_combination_worse_than_the_mean_says_why` (checks' tests): the
    /// optimal combination's ARW above the mean's, and each combiner's RF set against its
    /// theory. Its verdicts are the cells' typed field, their words in no cell's text, and
    /// each surface shows them: the CLI's text after the value, the CSV in a column.
    #[test]
    fn a_tables_verdicts_are_typed_and_each_surface_shows_them() {
        let mut c = crate::model::presets::table1(0.0);
        c.gyros = 2;
        c.duration_s = 1200.0;
        c.arw_deg_rt_h = PerGyro::Each(vec![2.0, 0.2]);
        c.rrw_deg_h_rt_h = PerGyro::Each(vec![600.0, 1200.0]);
        let model = c.validate().unwrap();
        let run = analyse(
            &crate::sim::simulate(&model),
            ModelChoice::Simulated(&model),
        )
        .unwrap();
        let t = noise_terms(&run);
        let combined = run.combined.as_ref().unwrap();
        let olc = &combined.olc.as_ref().unwrap().analysis.name;
        let row = |name: &str| t.rows.iter().position(|r| r[0].text == name).unwrap();
        assert_eq!(t.rows[row(olc)][1].verdict, Some(Verdict::AboveMean));
        // The mean's theory cells carry the verdict of its comparison, nothing else.
        let mean = &combined.mean;
        for (k, r) in Reduction::ALL.into_iter().enumerate() {
            let want = mean.rf.get(r).versus_theory.as_ref().map(|v| v.verdict);
            let got = t.rows[row(&mean.analysis.name)][7 + 2 * k].verdict;
            assert_eq!(got.is_some(), want.is_some(), "{r:?}");
            assert_eq!(got == Some(Verdict::Agrees), want == Some(Theory::Agrees));
        }
        let text = t.text();
        let csv = t.csv();
        let mut judged = 0;
        for (i, r) in t.rows.iter().enumerate() {
            let line = text.lines().nth(2 + i).unwrap();
            let fields = csv.lines().nth(1 + i).unwrap();
            for c in r {
                assert!(
                    Verdict::ALL.iter().all(|v| !c.text.contains(v.words())),
                    "{c:?}"
                );
                if let Some(v) = c.verdict {
                    judged += 1;
                    assert!(
                        line.contains(&format!("{} ({})", c.text, v.words())),
                        "{line}"
                    );
                    assert!(fields.contains(v.words()), "{fields}");
                }
            }
        }
        assert!(judged >= 3, "{judged} verdicts");
        assert!(csv
            .lines()
            .next()
            .unwrap()
            .contains(&format!("{} verdict", t.head[1])));
    }
}
