//! Table 1: the eight-gyro simulation of Section 5.1 (docs/model.md §7).

use core::fmt;

use serde::Serialize;

use super::setup::{kalman_gain, simulate_and_fuse, Setup, TheoryTerms};
use super::ReproduceError;
use crate::analysis::identify::FitPlan;
use crate::analysis::measure::{plan_for, Output, SingleGyro};
use crate::analysis::run::RowTerm;
use crate::analysis::run::{Combiners, Reduction};
use crate::format::{bandwidth, wrap, Cell, Table, MARKS};
use crate::fusion::theory;
use crate::model::presets::{self, Table1Rho};

/// One row of the paper's Table 1 (the KF virtual gyro).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PaperTable1Row {
    /// Constant correlation ρ.
    pub(crate) rho: f64,
    /// ARW, °/√h.
    pub(crate) arw_deg_rt_h: f64,
    /// Bias drift (Allan minimum), °/h.
    pub(crate) bias_drift_deg_h: f64,
    /// RRW, °/h/√h.
    pub(crate) rrw_deg_h_rt_h: f64,
    /// RF = 600/RRW (eq 28).
    pub(crate) rf: f64,
}

/// The paper's Table 1, in its row order.
pub const PAPER_TABLE1: [PaperTable1Row; 4] = [
    PaperTable1Row {
        rho: 0.0,
        arw_deg_rt_h: 0.0117,
        bias_drift_deg_h: 1.8401,
        rrw_deg_h_rt_h: 195.2674,
        rf: 3.0727,
    },
    PaperTable1Row {
        rho: 0.2,
        arw_deg_rt_h: 0.0112,
        bias_drift_deg_h: 1.7349,
        rrw_deg_h_rt_h: 260.4219,
        rf: 2.3039,
    },
    PaperTable1Row {
        rho: -0.130,
        arw_deg_rt_h: 0.0283,
        bias_drift_deg_h: 1.4410,
        rrw_deg_h_rt_h: 68.6507,
        rf: 8.7398,
    },
    PaperTable1Row {
        rho: -0.142,
        arw_deg_rt_h: 0.0301,
        bias_drift_deg_h: 0.7666,
        rrw_deg_h_rt_h: 18.6092,
        rf: 32.2421,
    },
];

/// The theory for one ρ (Section 4, q_ω → ∞), and how close the Kalman filter is to it.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Table1Theory {
    /// RF = √(N/(1 + (N−1)ρ)) (eq 27).
    pub(crate) rf: f64,
    /// Single gyro: the simulation's inputs and their two-term Allan minimum.
    pub(crate) single: TheoryTerms,
    /// Best virtual gyro: RRW σ_b/RF, ARW of the best combination (N_single/√N here, the
    /// gyros' white noise being independent), and their Allan minimum.
    pub(crate) virtual_gyro: TheoryTerms,
    /// DC gain G(1) = q_ω/(q_ω + D_vg) of the steady Kalman filter
    /// ([`theory::kalman_dc_gain`]); eq 27 assumes G(1) = 1.
    pub(crate) kalman_dc_gain: f64,
    /// max_i |g_i − c_i| between the Kalman filter's DC weights g = G(1)·c
    /// ([`theory::kalman_dc_weights`]) and the optimal weights c.
    pub(crate) kalman_dc_weight_error: f64,
    /// −3 dB bandwidth of the Kalman filter, Hz; `None` if above Nyquist.
    pub(crate) kalman_bandwidth_hz: Option<f64>,
}

/// One ρ of Table 1: the paper, ours, the theory.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Table1Row {
    /// Constant correlation ρ of the RRW (eq 26).
    pub(crate) rho: f64,
    /// The paper's row, if the paper has this ρ.
    pub(crate) paper: Option<PaperTable1Row>,
    /// Ours: each of the 8 gyros analysed.
    pub(crate) gyros: Vec<Output>,
    /// Ours: the single gyro (mean over the 8 gyros of each term).
    pub(crate) single: SingleGyro,
    /// Ours: the Kalman virtual gyro (steady gain, eq 10, the paper's method), the optimal
    /// linear combination c = Q_b⁻¹1/(1ᵀQ_b⁻¹1) and the plain mean.
    pub(crate) combined: Combiners,
    /// The theory.
    pub(crate) theory: Table1Theory,
}

/// Table 1 reproduced.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Table1 {
    /// The simulation (of the first row; rows differ only in ρ).
    pub(crate) setup: Setup,
    /// One row per ρ.
    pub(crate) rows: Vec<Table1Row>,
}

/// Table 1 for the paper's ρ ∈ {0, 0.2, −0.130, −0.142} with the presets' seed 1
/// ([`presets::table1`]: 3600 s at 10 Hz, √q_ω = 11 500 °/h/√s).
///
/// # Panics
/// Only if the presets stop validating (an internal contract).
pub fn table1() -> Table1 {
    table1_with(&Table1Rho::values(), presets::table1(0.0).seed)
        .expect("the Table 1 presets are valid")
}

/// Table 1 for the correlations `rhos` (each in −1/7 < ρ < 1) and `seed`: for each ρ,
/// simulates [`presets::table1`], fuses it with the Kalman virtual gyro, the optimal
/// combination and the mean, and analyses every gyro and every output.
///
/// # Errors
/// A ρ outside the positive-definite range ([`ReproduceError::Model`]); analysis failures.
pub fn table1_with(rhos: &[f64], seed: u64) -> Result<Table1, ReproduceError> {
    let mut cfg0 = presets::table1(rhos.first().copied().unwrap_or(0.0));
    cfg0.seed = seed;
    let setup = Setup::of(&cfg0)?;
    // Every row simulates a record of the same size: one fit plan serves them all.
    let plan = plan_for(&cfg0.validate()?);
    let rows = rhos
        .iter()
        .map(|&rho| row(rho, seed, &plan))
        .collect::<Result<_, _>>()?;
    Ok(Table1 { setup, rows })
}

fn row(rho: f64, seed: u64, plan: &FitPlan) -> Result<Table1Row, ReproduceError> {
    let mut cfg = presets::table1(rho);
    cfg.seed = seed;
    let model = cfg.validate()?;
    let (_, gyros, single, fused) = simulate_and_fuse(&model, plan)?;
    Ok(Table1Row {
        rho,
        paper: PAPER_TABLE1.iter().find(|p| p.rho == rho).copied(),
        theory: theory_row(&model, rho)?,
        gyros,
        single,
        combined: fused,
    })
}

fn theory_row(model: &crate::model::ArrayModel, rho: f64) -> Result<Table1Theory, ReproduceError> {
    let qb = model.rrw_covariance();
    let (single, virtual_gyro) = TheoryTerms::single_and_best(model)?;
    let c = theory::optimal_weights(&qb)?;
    let g = theory::kalman_dc_weights(&qb, model.q_omega())?;
    let (_, kalman_bandwidth_hz) = kalman_gain(model)?;
    Ok(Table1Theory {
        rf: theory::reduction_factor_constant_rho(model.gyros(), rho)?,
        single,
        virtual_gyro,
        kalman_dc_gain: theory::kalman_dc_gain(&qb, model.q_omega())?,
        kalman_dc_weight_error: (&g - &c).amax(),
        kalman_bandwidth_hz,
    })
}

impl fmt::Display for Table1 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Table 1 — filtering results against the correlation factor ρ"
        )?;
        f.write_str(&wrap(
            "source: paper = Xue et al. 2018 Table 1 (KF virtual gyro); ours = this \
             simulation; theory = eq (27) and the two-term Allan model, q_ω → ∞",
        ))?;
        f.write_str(&self.table().text())?;
        for r in &self.rows {
            let t = &r.theory;
            let bw = bandwidth(t.kalman_bandwidth_hz);
            writeln!(
                f,
                "ρ = {}: Kalman DC gain 1 − {:.1e}, max |g − c| = {:.1e}, −3 dB bandwidth {bw}",
                r.rho,
                1.0 - t.kalman_dc_gain,
                t.kalman_dc_weight_error
            )?;
        }
        Ok(())
    }
}

impl Table1 {
    /// The table, for the CLI and the page: per ρ the paper's row, ours (single gyro, Kalman,
    /// optimal combination, mean) and the theory's, with the bias drift's τ.
    pub fn table(&self) -> Table {
        let mut table = Table::new(&[
            "row",
            "ARW (°/√h)",
            "bias drift (°/h)",
            "τ of the drift (s)",
            "RRW (°/h/√h)",
            "RF (eq. 28)",
        ])
        .captioned(format!(
            "Table 1: {}. Ours: {MARKS}; bias drift = the Allan minimum (octave τ); RF = RRW of \
             the single gyro / RRW of the output. {}",
            self.setup.line(),
            self.notes()
        ));
        for r in &self.rows {
            let rho = format!("ρ = {}", r.rho);
            if let Some(p) = &r.paper {
                table.row(vec![
                    Cell::text(format!("{rho}: paper (KF virtual gyro)")),
                    Cell::printed(p.arw_deg_rt_h),
                    Cell::printed(p.bias_drift_deg_h),
                    Cell::missing(),
                    Cell::printed(p.rrw_deg_h_rt_h),
                    Cell::printed(p.rf),
                ]);
            }
            let g = &r.single;
            table.row(vec![
                Cell::text(format!("{rho}: ours, single gyro (mean of {})", g.gyros)),
                Cell::maybe_measured(g.terms.get(RowTerm::Arw)),
                Cell::maybe_measured(g.terms.get(RowTerm::BiasDrift)),
                Cell::missing(),
                Cell::maybe_measured(g.terms.get(RowTerm::Rrw)),
                Cell::number(1.0),
            ]);
            let labels = [
                "Kalman virtual gyro (steady gain)",
                "optimal combination",
                "mean",
            ];
            for (label, c) in labels.iter().zip(r.combined.all()) {
                let o = &c.analysis.output;
                table.row(vec![
                    Cell::text(format!("{rho}: ours, {label}")),
                    Cell::maybe_measured(o.terms.get(RowTerm::Arw)),
                    Cell::maybe_measured(o.terms.get(RowTerm::BiasDrift)),
                    Cell::number(o.bias_drift_tau_s),
                    Cell::maybe_measured(o.terms.get(RowTerm::Rrw)),
                    Cell::maybe_measured(c.rf.get(Reduction::Drift).measured.as_ref()),
                ]);
            }
            let t = &r.theory;
            for (label, th, rf) in [
                ("theory, single gyro", &t.single, 1.0),
                ("theory, virtual gyro (eq. 27)", &t.virtual_gyro, t.rf),
            ] {
                table.row(vec![
                    Cell::text(format!("{rho}: {label}")),
                    Cell::number(th.arw_deg_rt_h),
                    Cell::number(th.bias_drift_deg_h),
                    Cell::missing(),
                    Cell::number(th.rrw_deg_h_rt_h),
                    Cell::number(rf),
                ]);
            }
        }
        table
    }

    /// What the rows say, in words: whether the Kalman filter is the q_ω → ∞ filter of
    /// eq (27) at these settings, and where the paper's ARW lies below what any combination
    /// of the gyros can reach.
    pub(crate) fn notes(&self) -> String {
        let mut out = String::new();
        let tight = self.rows.iter().all(|r| {
            1.0 - r.theory.kalman_dc_gain < 1e-6 && r.theory.kalman_bandwidth_hz.is_none()
        });
        if tight {
            out.push_str(
                "At these settings the Kalman filter is the q_ω → ∞ filter of eq (27): its DC \
                 weights equal the optimal weights, its bandwidth is above Nyquist, and its \
                 output matches the optimal combination (the mean, for constant ρ). ",
            );
        }
        let below: Vec<String> = self
            .rows
            .iter()
            .filter_map(|r| {
                let p = r.paper?;
                let bound = r.theory.virtual_gyro.arw_deg_rt_h;
                (p.arw_deg_rt_h < bound).then(|| format!("{} (ρ = {})", p.arw_deg_rt_h, r.rho))
            })
            .collect();
        if let Some(r) = self.rows.first() {
            if !below.is_empty() {
                out.push_str(&format!(
                    "The paper's ARW {} is below {:.4} °/√h, the least white noise any \
                     combination of these gyros with unit DC gain can have (their white noise \
                     is independent); its bias drifts are correspondingly low. The paper does \
                     not give its q_ω or record length.",
                    below.join(", "),
                    r.theory.virtual_gyro.arw_deg_rt_h
                ));
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::{self, TOLERANCE_SIGMAS};
    use super::*;

    /// RF of the Kalman and the optimal combination against eq (27).
    ///
    /// Tolerance: 3 standard errors of our RF, se(RF)/RF = √((se_s/K_s)² + (se_vg/K_vg)²),
    /// with se_vg the fit's standard error of the virtual gyro's RRW and se_s that of the mean
    /// of the 8 gyros' RRW (ρ²-correlated, [`SingleGyro`]); the positive correlation between the
    /// two is ignored, which only widens the band. Calibrated over 30 seeds per ρ
    /// (`rf_standard_error_is_calibrated`, ignored): the mean square z-score is 0.35–1.13
    /// (1 if calibrated), so the band is not too narrow. Kalman: at 10 Hz with √q_ω = 11 500 °/h/√s the DC gain is
    /// 1 − 9.5·10⁻⁸ and the DC weights equal c to < 10⁻⁶, so eq (27) (q_ω → ∞) applies to it
    /// as well (checked here, not assumed).
    #[test]
    fn rf_matches_eq27_within_its_standard_error() {
        let t = testutil::table1();
        for r in &t.rows {
            assert!(
                1.0 - r.theory.kalman_dc_gain < 1e-6,
                "{}",
                r.theory.kalman_dc_gain
            );
            assert!(r.theory.kalman_dc_weight_error < 1e-6);
            // The Kalman output is the optimal combination up to O(1 − G(1)) ≈ 10⁻⁷.
            let [kalman, optimal, _] = r.combined.all()[..] else {
                panic!("three combiners")
            };
            let rrw = |c: &crate::analysis::run::CombinedAnalysis| {
                c.analysis.output.terms.get(RowTerm::Rrw).copied()
            };
            let (k, o) = (rrw(kalman), rrw(optimal));
            assert!((k.unwrap().value / o.unwrap().value - 1.0).abs() < 1e-4);
            for c in [kalman, optimal] {
                let rf = c.rf.get(Reduction::Drift).measured.expect("RRW resolved");
                let z = (rf.value - r.theory.rf) / rf.std_err;
                assert!(
                    z.abs() < TOLERANCE_SIGMAS,
                    "ρ = {} {}: RF {} ± {} vs eq 27 {} (z = {z:.2})",
                    r.rho,
                    c.method,
                    rf.value,
                    rf.std_err,
                    r.theory.rf
                );
            }
        }
    }

    #[test]
    fn single_gyro_recovers_the_simulated_terms() {
        // The inputs: ARW 0.0833 °/√h, RRW 600 °/h/√h, 3 standard errors of the mean.
        for r in &testutil::table1().rows {
            let s = &r.single;
            for (v, truth) in [
                (*s.terms.get(RowTerm::Arw).unwrap(), 0.0833),
                (*s.terms.get(RowTerm::Rrw).unwrap(), 600.0),
            ] {
                assert!(
                    (v.value - truth).abs() < TOLERANCE_SIGMAS * v.std_err,
                    "ρ = {}: {v:?} vs {truth}",
                    r.rho
                );
            }
        }
    }

    #[test]
    fn rows_follow_the_paper_and_print() {
        let t = testutil::table1();
        assert_eq!(t.rows.len(), 4);
        assert!(t.rows.iter().all(|r| r.paper.is_some()));
        let text = t.to_string();
        for needle in [
            "ρ = -0.142",
            "ρ = -0.142: paper (KF virtual gyro)",
            "32.242",
            "ρ = -0.142: theory, virtual gyro (eq. 27)",
        ] {
            assert!(text.contains(needle), "{needle} missing from\n{text}");
        }
    }

    #[test]
    fn a_rho_outside_the_bound_is_refused() {
        let e = table1_with(&[-0.143], 1).unwrap_err();
        assert!(matches!(e, ReproduceError::Model(_)), "{e}");
    }

    /// Over 30 seeds per ρ, the z-scores (RF − eq 27)/se(RF) of the optimal combination have
    /// a standard deviation below the 99.9 % χ² bound for 1: the standard error is not too
    /// small. Slow (≈ 27 s in release): run with `--ignored`.
    #[test]
    #[ignore = "calibration over 120 simulations; run with --release -- --ignored"]
    fn rf_standard_error_is_calibrated() {
        let runs = 30u64;
        for rho in Table1Rho::values() {
            let z: Vec<f64> = (0..runs)
                .map(|k| {
                    let r = &table1_with(&[rho], 1000 + k).unwrap().rows[0];
                    let rf = r.combined.all()[1]
                        .rf
                        .get(Reduction::Drift)
                        .measured
                        .unwrap();
                    (rf.value - r.theory.rf) / rf.std_err
                })
                .collect();
            let var = z.iter().map(|v| v * v).sum::<f64>() / runs as f64;
            let bound =
                crate::analysis::allan::chi2::chi2_quantile(0.999, runs as f64) / runs as f64;
            println!("ρ = {rho}: mean square z = {var:.2} (bound {bound:.2})");
            assert!(var < bound, "ρ = {rho}: z² mean {var} ≥ {bound}");
        }
    }
}
