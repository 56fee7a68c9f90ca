//! The paper's results reproduced (core `reproduce`), as the page's tables: the paper's
//! numbers, ours (value ± standard error) and the theory's.

use gyroarray::fusion;
use gyroarray::model::presets;
use gyroarray::reproduce::{self, Combined, GyroMean, Value as Measured};
use serde::Serialize;

use super::{Charts, GainView};
use gyroarray::format::{Cell, Table};

/// A reproduction shown as figures (drawn in their own sections) and a table.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReproductionView {
    /// Chart specs by canvas id (Figures 2 and 11).
    pub charts: Charts,
    /// The table.
    pub table: Table,
}

fn single_row(label: String, g: &GyroMean) -> Vec<Cell> {
    vec![
        Cell::text(label),
        Cell::maybe_measured(g.arw_deg_rt_h.as_ref()),
        Cell::measured(&g.bias_drift_deg_h),
        Cell::maybe_measured(g.rrw_deg_h_rt_h.as_ref()),
        Cell::number(1.0),
    ]
}

fn combined_row(label: String, c: &Combined) -> Vec<Cell> {
    let o = &c.output;
    vec![
        Cell::text(label),
        Cell::maybe_measured(o.arw_deg_rt_h.as_ref()),
        Cell::measured(&o.bias_drift_deg_h),
        Cell::maybe_measured(o.rrw_deg_h_rt_h.as_ref()),
        Cell::maybe_measured(c.rf.as_ref()),
    ]
}

/// Table 1 for the four ρ of the paper.
pub fn table1() -> Table {
    let t = reproduce::table1();
    let mut table = Table::new(&["row", "ARW (°/√h)", "bias drift (°/h)", "RRW (°/h^1.5)", "RF (eq. 28)"])
        .captioned(format!(
            "Table 1: N = {}, {} Hz, {} s record, ARW {} °/√h, RRW {} °/h^1.5, √q_ω {} °/h/√s, seed {}. {}",
            t.setup.gyros, t.setup.sample_rate_hz, t.setup.duration_s, t.setup.arw_deg_rt_h,
            t.setup.rrw_deg_h_rt_h, t.setup.sqrt_q_omega_deg_h_rt_s, t.setup.seed, t.notes()
        ));
    for r in &t.rows {
        let rho = format!("ρ = {}", r.rho);
        if let Some(p) = &r.paper {
            table.row(vec![
                Cell::text(format!("{rho}: paper (KF virtual gyro)")),
                Cell::number(p.arw_deg_rt_h),
                Cell::number(p.bias_drift_deg_h),
                Cell::number(p.rrw_deg_h_rt_h),
                Cell::number(p.rf),
            ]);
        }
        table.row(single_row(
            format!("{rho}: ours, single gyro (mean of {})", t.setup.gyros),
            &r.single,
        ));
        table.row(combined_row(
            format!("{rho}: ours, Kalman virtual gyro"),
            &r.kalman,
        ));
        table.row(combined_row(
            format!("{rho}: ours, optimal combination"),
            &r.optimal,
        ));
        table.row(combined_row(format!("{rho}: ours, mean"), &r.mean));
        let v = &r.theory.virtual_gyro;
        table.row(vec![
            Cell::text(format!("{rho}: theory (eq. 27)")),
            Cell::number(v.arw_deg_rt_h),
            Cell::number(v.bias_drift_deg_h),
            Cell::number(v.rrw_deg_h_rt_h),
            Cell::number(r.theory.rf),
        ]);
    }
    table
}

/// Table 5 in silico beside the paper's numbers and the theory's.
pub fn table5() -> Table {
    let t = reproduce::table5(1);
    let mut table = Table::new(&[
        "term",
        "paper: single",
        "paper: virtual",
        "paper: RF",
        "ours: single",
        "ours: virtual (Kalman)",
        "ours: RF Kalman",
        "ours: RF optimal",
        "ours: RF mean",
        "theory: RF",
    ])
    // The model's verdict on the paper's claim is exercise 6's answer (`classroom::table5_claim`),
    // so the caption does not give it away.
    .captioned(
        "Table 5 in silico: the experiment preset (4 gyros, 200 Hz, 0.5 h, Table 2 correlations), \
         the paper's numbers beside ours and the theory's. Does the model support the paper's \
         claim that negative correlations explain the factors of about 4.7? Exercise 6 below asks.",
    );
    for r in &t.rows {
        let p = r.paper.as_ref();
        let m = |v: &Option<Measured>| Cell::maybe_measured(v.as_ref());
        table.row(vec![
            Cell::text(format!("{} ({})", r.term.label(), r.unit)),
            Cell::maybe(p.map(|p| p.single)),
            Cell::maybe(p.map(|p| p.virtual_gyro)),
            Cell::maybe(p.map(|p| p.rf)),
            m(&r.single),
            m(&r.virtual_gyro),
            m(&r.rf),
            m(&r.optimal_rf),
            m(&r.mean_rf),
            Cell::number(r.theory_rf),
        ]);
    }
    table
}

/// Tables 2–4: the Table 2 array simulated with three seeds, its correlations estimated back.
pub fn tables2_4() -> Table {
    let t = reproduce::tables2_4([1, 2, 3]);
    let mut table = Table::new(&[
        "pair", "truth (Table 2)", "paper test 1", "paper test 2", "paper test 3",
        "ours Allan 1", "ours Allan 2", "ours Allan 3", "Allan spread",
        "ours eq. 17 1", "ours eq. 17 2", "ours eq. 17 3", "eq. 17 spread",
    ])
    .captioned("Tables 2–4: the paper's three tests against three simulated tests (seeds 1, 2, 3) of the Table 2 array, estimated with the Allan covariance and with the paper's method (eqs. 12–17).");
    for p in &t.pairs {
        let mut row = vec![
            Cell::text(format!("gyros {}–{}", p.i + 1, p.j + 1)),
            Cell::number(p.truth),
        ];
        row.extend(p.paper.iter().map(|&v| Cell::number(v)));
        row.extend(p.allan.iter().map(|&v| Cell::number(v)));
        row.push(Cell::number(p.allan_std));
        row.extend(p.paper_method.iter().map(|&v| Cell::number(v)));
        row.push(Cell::number(p.paper_method_std));
        table.row(row);
    }
    table
}

fn view(gain: GainView, table: Table) -> ReproductionView {
    ReproductionView {
        charts: gain.charts,
        table,
    }
}

/// Figure 11: the experiment's filter, the bandwidth the paper reads (40 Hz) and ours.
pub fn figure11() -> Result<ReproductionView, String> {
    let model = presets::experiment()
        .validate()
        .map_err(|e| e.to_string())?;
    let gain = super::gain_views(&model)?;
    let ours = fusion::gain_report(&model, 0)
        .map_err(|e| e.to_string())?
        .bandwidth_hz;
    let mut table = Table::new(&["source", "−3 dB bandwidth (Hz)"]).captioned("Figure 11: 4 gyros at 200 Hz, ARW 1.57 °/√h, √q_ω = 11 500 °/h/√s. The paper reads 40 Hz off its plot; a 4 % difference is within plot-reading and rounding of √q_ω.");
    table.row(vec![
        Cell::text("paper (read off Figure 11)"),
        Cell::number(reproduce::PAPER_FIGURE11_BANDWIDTH_HZ),
    ]);
    table.row(vec![Cell::text("ours (this filter)"), Cell::maybe(ours)]);
    Ok(view(gain, table))
}

/// Figure 2: P(t) and K(t) for the paper's Section 2 settings.
pub fn figure2() -> Result<ReproductionView, String> {
    let model = presets::figure2().validate().map_err(|e| e.to_string())?;
    let gain = super::gain_views(&model)?;
    let r = fusion::gain_report(&model, 0).map_err(|e| e.to_string())?;
    let mut table = Table::new(&["quantity", "value"]).captioned("Figure 2: ARW 0.1667 °/√h, RRW 600 °/h^1.5, T = 0.01 s (N = 8 and √q_ω are not given by the paper). P grows linearly along the unobservable common mode while K converges, as the paper describes.");
    table.row(vec![
        Cell::text("iterations until K changes by < 1e-12 (relative)"),
        r.iterations.map_or_else(
            || Cell::text(r.iterations_text()),
            |n| Cell::number(n as f64),
        ),
    ]);
    table.row(vec![
        Cell::text("−3 dB bandwidth (Hz)"),
        Cell::maybe(r.bandwidth_hz),
    ]);
    Ok(view(gain, table))
}
