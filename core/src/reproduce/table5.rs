//! Table 5: the four-gyro experiment of Section 5.2.2 in silico, and what the model
//! predicts for the paper's claim that its reduction factors above √4 = 2 come from the
//! negative correlations (docs/model.md §7).

use crate::record::Series;
use core::fmt;

use serde::Serialize;

use super::setup::{kalman_gain, simulate_and_fuse, Setup, TheoryTerms};
use super::ReproduceError;
use crate::analysis::measure::{mean_of, plan_for, ratio_of, Output, SingleGyro, Value};
use crate::analysis::run::Combiners;
use crate::analysis::run::{RowTerm, RowTerms};
use crate::format::{bandwidth, wrap, Cell, Table, MARKS};
use crate::fusion::theory;
use crate::model::config::ArrayConfig;
use crate::model::presets;
use crate::model::ArrayModel;
use crate::Catalogue;
use nalgebra::DMatrix;
use spectrum::{band_bins, nd, theory_noise_density};

/// Band (Hz) over which the noise density is averaged: above the single gyro's RRW corner
/// (K/(2πN) ≈ 0.8 Hz for the experiment preset; at 5 Hz the RRW adds < 3 % to the PSD) and
/// below a quarter of the Kalman filter's ≈ 40 Hz bandwidth.
pub const TABLE5_ND_BAND_HZ: (f64, f64) = (5.0, 10.0);

/// The rows of Table 5, and the RRW row added here.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Table5Term {
    /// Noise density, °/s/√Hz (Welch, [`TABLE5_ND_BAND_HZ`]).
    NoiseDensity,
    /// Angle random walk, °/√h.
    Arw,
    /// Bias drift = Allan minimum, °/h.
    BiasDrift,
    /// Rate random walk, °/h/√h (not in the paper's Table 5; eq 28's RF).
    Rrw,
}

impl Table5Term {
    /// The four terms in table order.
    pub(crate) const ALL: [Table5Term; 4] = [
        Table5Term::NoiseDensity,
        Table5Term::Arw,
        Table5Term::BiasDrift,
        Table5Term::Rrw,
    ];

    /// Of one thing per term, this term's.
    fn pick<T>(self, noise_density: T, arw: T, bias_drift: T, rrw: T) -> T {
        match self {
            Table5Term::NoiseDensity => noise_density,
            Table5Term::Arw => arw,
            Table5Term::BiasDrift => bias_drift,
            Table5Term::Rrw => rrw,
        }
    }

    /// Row label.
    pub fn label(self) -> &'static str {
        self.pick("noise density", "ARW", "bias drift (Allan min)", "RRW")
    }

    /// Unit of the single- and virtual-gyro values.
    pub(crate) fn unit(self) -> &'static str {
        self.pick("°/s/√Hz", "°/√h", "°/h", "°/h/√h")
    }
}

/// One row of the paper's Table 5.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PaperTable5Row {
    /// Which term.
    pub(crate) term: Table5Term,
    /// Single gyro.
    pub(crate) single: f64,
    /// Virtual gyro (KF).
    pub(crate) virtual_gyro: f64,
    /// RF as printed.
    pub(crate) rf: f64,
}

/// The paper's Table 5.
pub const PAPER_TABLE5: [PaperTable5Row; 3] = [
    PaperTable5Row {
        term: Table5Term::NoiseDensity,
        single: 0.040,
        virtual_gyro: 0.009,
        rf: 4.44,
    },
    PaperTable5Row {
        term: Table5Term::Arw,
        single: 1.57,
        virtual_gyro: 0.33,
        rf: 4.76,
    },
    PaperTable5Row {
        term: Table5Term::BiasDrift,
        single: 224.2,
        virtual_gyro: 47.76,
        rf: 4.69,
    },
];

/// One term: the paper, ours, the theory.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Table5Row {
    /// Which term.
    pub(crate) term: Table5Term,
    /// Its unit.
    pub(crate) unit: &'static str,
    /// The paper's values (none for RRW).
    pub(crate) paper: Option<PaperTable5Row>,
    /// Ours: single gyro, mean over the four.
    pub(crate) single: Option<Value>,
    /// Ours: Kalman virtual gyro.
    pub(crate) virtual_gyro: Option<Value>,
    /// Ours: single / virtual gyro.
    pub(crate) rf: Option<Value>,
    /// Ours: RF of the optimal linear combination.
    pub(crate) optimal_rf: Option<Value>,
    /// Ours: RF of the plain mean.
    pub(crate) mean_rf: Option<Value>,
    /// The theory's single-gyro value.
    pub(crate) theory_single: f64,
    /// The theory's virtual-gyro value.
    pub(crate) theory_virtual_gyro: f64,
    /// The theory's RF.
    pub(crate) theory_rf: f64,
    /// What the theory value is.
    pub(crate) theory_basis: &'static str,
}

/// What the model says about the paper's reading of its gain above √N.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Claim {
    /// √N: every RF for N uncorrelated equal gyros.
    pub(crate) uncorrelated_rf: f64,
    /// RRW RF of the measured correlations, √(mean σ_b²/D_vg) (eq 27/28 with Table 2).
    pub(crate) theory_rrw_rf: f64,
    /// Largest white-noise (ARW, noise density) RF any combination can reach with the
    /// model's independent white noise: √(mean N² · 1ᵀR⁻¹1).
    pub(crate) white_noise_rf_bound: f64,
    /// Largest bias-drift RF of the two-term model: √(white bound · RRW RF).
    pub(crate) bias_drift_rf_bound: f64,
    /// Constant ρ that would make eq (27) give the paper's bias-drift RF as an RRW RF.
    pub(crate) rho_for_paper_rf_as_rrw: Option<f64>,
    /// Constant ρ that would give the paper's bias-drift RF through the two-term model
    /// (RRW RF = RF_B²/white bound).
    pub(crate) rho_for_paper_bias_drift_rf: Option<f64>,
    /// Mean off-diagonal entry of the measured correlation matrix.
    pub(crate) mean_offdiagonal_rho: f64,
    /// The conclusion, in words, with the numbers.
    pub(crate) summary: String,
}

/// Table 5 reproduced.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Table5 {
    /// The simulated array.
    pub(crate) setup: Setup,
    /// Noise-density band, Hz.
    pub(crate) band_hz: (f64, f64),
    /// −3 dB bandwidth of the Kalman filter, Hz.
    pub(crate) kalman_bandwidth_hz: Option<f64>,
    /// DC gain G(1) of the Kalman filter.
    pub(crate) kalman_dc_gain: f64,
    /// Noise density, ARW, bias drift, RRW.
    pub(crate) rows: Vec<Table5Row>,
    /// The model against the paper's claim.
    pub(crate) claim: Claim,
    /// Ours: each gyro analysed.
    pub(crate) gyros: Vec<Output>,
    /// Ours: the means over the gyros.
    pub(crate) single: SingleGyro,
    /// Ours: noise density of each gyro, °/s/√Hz.
    pub(crate) single_noise_density: Vec<Value>,
    /// Ours: the Kalman virtual gyro, the optimal combination, the mean.
    pub(crate) combined: Combiners,
    /// Ours: their noise densities, °/s/√Hz.
    pub(crate) combined_noise_density: Vec<Value>,
}

/// Table 5 from the experiment preset ([`presets::experiment`]) with `seed`.
///
/// # Panics
/// Only if the experiment preset stops validating or its record stops being analysable
/// (internal contracts).
pub fn table5(seed: u64) -> Table5 {
    let mut cfg = presets::experiment();
    cfg.seed = seed;
    table5_with(&cfg).expect("the experiment preset is analysable")
}

/// Table 5 from `config` (equal gyros): simulate, analyse each gyro and the Kalman
/// virtual gyro (also the optimal combination and the mean), and set the model's
/// predictions beside the paper's values.
///
/// # Errors
/// An invalid config, unequal gyros, analysis failures.
pub fn table5_with(config: &ArrayConfig) -> Result<Table5, ReproduceError> {
    let setup = Setup::of(config)?;
    let model = config.validate()?;
    let (rec, gyros, single, combined) = simulate_and_fuse(&model, &plan_for(&model))?;
    let fs = model.sample_rate_hz();
    let mut single_nd = Vec::new();
    let mut bins = Vec::new();
    for (_, y) in rec.series() {
        let (v, psd) = nd(y)?;
        single_nd.push(v);
        bins = band_bins(&psd);
    }
    let mut combined_nd = Vec::new();
    for c in combined.all() {
        let y = crate::fusion::fuse(&model, c.combiner, &rec)?;
        combined_nd.push(nd(Series::at_rate(c.method.name(), &y, fs)?)?.0);
    }
    let (gain, kalman_bandwidth_hz) = kalman_gain(&model)?;
    let nd_theory = theory_noise_density(&model, &gain, &bins);
    let (th_single, th_vg) = TheoryTerms::single_and_best(&model)?;
    let n = model.gyros();
    let single_nd_mean = mean_of(
        &single_nd.iter().copied().map(Some).collect::<Vec<_>>(),
        &DMatrix::identity(n, n),
    );
    let rows = Table5Term::ALL
        .iter()
        .map(|&term| {
            let of = |t: &RowTerms, r| t.get(r).copied();
            let s = term.pick(
                single_nd_mean,
                of(&single.terms, RowTerm::Arw),
                of(&single.terms, RowTerm::BiasDrift),
                of(&single.terms, RowTerm::Rrw),
            );
            let vals: Vec<Option<Value>> = combined
                .all()
                .into_iter()
                .zip(&combined_nd)
                .map(|(c, &nd)| {
                    let o = &c.analysis.output.terms;
                    term.pick(
                        Some(nd),
                        of(o, RowTerm::Arw),
                        of(o, RowTerm::BiasDrift),
                        of(o, RowTerm::Rrw),
                    )
                })
                .collect();
            let rf = |v: &Option<Value>| ratio_of(s.as_ref(), v.as_ref());
            let theory = |t: &TheoryTerms, nd: f64| {
                term.pick(nd, t.arw_deg_rt_h, t.bias_drift_deg_h, t.rrw_deg_h_rt_h)
            };
            let (ts, tv) = (theory(&th_single, nd_theory.0), theory(&th_vg, nd_theory.1));
            Table5Row {
                term,
                unit: term.unit(),
                paper: PAPER_TABLE5.iter().find(|p| p.term == term).copied(),
                single: s,
                virtual_gyro: vals[0],
                rf: rf(&vals[0]),
                optimal_rf: rf(&vals[1]),
                mean_rf: rf(&vals[2]),
                theory_single: ts,
                theory_virtual_gyro: tv,
                theory_rf: ts / tv,
                theory_basis: term.pick(
                    "steady Kalman filter's output PSD, same band",
                    "bound: best linear combination, 1/√(1ᵀR⁻¹1)",
                    "two-term model √(2NK/√3) with the ARW bound and √D_vg",
                    "eq (27)/(28) with Q_b of Table 2: √D_vg",
                ),
            }
        })
        .collect::<Vec<_>>();
    let claim = claim(&model, &rows)?;
    Ok(Table5 {
        setup,
        band_hz: TABLE5_ND_BAND_HZ,
        kalman_bandwidth_hz,
        kalman_dc_gain: theory::kalman_dc_gain(&model.rrw_covariance(), model.q_omega())?,
        rows,
        claim,
        gyros,
        single,
        single_noise_density: single_nd,
        combined,
        combined_noise_density: combined_nd,
    })
}

fn claim(model: &ArrayModel, rows: &[Table5Row]) -> Result<Claim, ReproduceError> {
    let n = model.gyros();
    let nf = n as f64;
    let row = |t: Table5Term| rows.iter().find(|r| r.term == t).expect("all rows");
    let theory_rrw_rf = row(Table5Term::Rrw).theory_rf;
    let white = row(Table5Term::Arw).theory_rf;
    let bias_bound = row(Table5Term::BiasDrift).theory_rf;
    let paper_b = PAPER_TABLE5[2].rf;
    let rho_for = |rf: f64| theory::rho_for_equivalent_uncorrelated(n, rf * rf).ok();
    let c = model.rrw_correlation();
    let off = (n * n - n) as f64;
    let mean_off = (c.sum() - c.trace()) / off;
    let ours = |t: Table5Term| row(t).rf.map_or(f64::NAN, |v| v.value);
    let rho_b = rho_for(paper_b * paper_b / white);
    let rho_text = rho_b.map_or("no constant ρ can".into(), |r| {
        format!("it would take a constant ρ = {r:.3}")
    });
    let nd_theory = row(Table5Term::NoiseDensity).theory_rf;
    let mut notes = String::new();
    if ours(Table5Term::Arw) > white {
        notes.push_str(
            " The simulated ARW RF exceeds the bound because the Kalman output's Allan curve has \
             no clean −½ region (its low-pass lowers σ at short τ and the RRW takes over near \
             the minimum), so the −½ line is drawn low.",
        );
    }
    if nd_theory > white {
        notes.push_str(&format!(
            " The noise-density RF above {white:.2} ({nd_theory:.2} in the model, same band) is \
             the filter's low-pass, not the correlations."
        ));
    }
    let summary = format!(
        "The model does not reproduce the paper's reduction factors. With the Table 2 \
         correlations the drift (RRW) RF is {theory_rrw_rf:.2} against √{n} = {:.2} for \
         uncorrelated gyros (eq 27/28): the negative correlations gain {:.0} %. White noise \
         (noise density, ARW) cannot gain more than {white:.2} with the gyros' white noise \
         independent, as in the paper's model, so the paper's {} and {} are out of its reach, \
         and the bias drift (Allan minimum √(2NK/√3)) gains about √({white:.2}·{theory_rrw_rf:.2}) \
         = {bias_bound:.2}. Simulated \
         (Kalman virtual gyro): RF {:.2} (noise density), {:.2} (ARW), {:.2} (bias drift), \
         {:.2} (RRW).{notes} For the paper's bias-drift RF of {paper_b} {rho_text} (bound \
         {:.3}), against a mean off-diagonal ρ of {mean_off:.3} in Table 2.",
        nf.sqrt(),
        100.0 * (theory_rrw_rf / nf.sqrt() - 1.0),
        PAPER_TABLE5[0].rf,
        PAPER_TABLE5[1].rf,
        ours(Table5Term::NoiseDensity),
        ours(Table5Term::Arw),
        ours(Table5Term::BiasDrift),
        ours(Table5Term::Rrw),
        -1.0 / (nf - 1.0),
    );
    Ok(Claim {
        uncorrelated_rf: nf.sqrt(),
        theory_rrw_rf,
        white_noise_rf_bound: white,
        bias_drift_rf_bound: bias_bound,
        rho_for_paper_rf_as_rrw: rho_for(paper_b),
        rho_for_paper_bias_drift_rf: rho_b,
        mean_offdiagonal_rho: mean_off,
        summary,
    })
}

impl fmt::Display for Table5 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "Table 5 — drift test of the four-gyro array, in silico")?;
        writeln!(f, "simulation: {}", self.setup.line())?;
        let bw = bandwidth(self.kalman_bandwidth_hz);
        writeln!(
            f,
            "Kalman virtual gyro: −3 dB bandwidth {bw}, DC gain 1 − {:.1e}; noise density = \
             Welch √PSD averaged over {}–{} Hz",
            1.0 - self.kalman_dc_gain,
            self.band_hz.0,
            self.band_hz.1
        )?;
        f.write_str(&wrap(
            "source: paper = Xue et al. 2018 Table 5 (real array); ours = simulated with the \
             Table 2 correlations; theory = the model's prediction (basis per row below)",
        ))?;
        f.write_str(&self.table().text())?;
        writeln!(f, "theory basis:")?;
        for r in &self.rows {
            writeln!(f, "  {}: {}", r.term.label(), r.theory_basis)?;
        }
        writeln!(f)?;
        f.write_str(&wrap(&self.claim.summary))
    }
}

impl Table5 {
    /// The table, for the CLI and the page: per term the paper's numbers, ours and the
    /// theory's.
    pub fn table(&self) -> Table {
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
            "theory: single",
            "theory: virtual",
            "theory: RF",
        ])
        // The model's verdict on the paper's claim is exercise 6's answer
        // (`classroom::table5_claim`), so the caption does not give it away.
        .captioned(format!(
            "Table 5 in silico: the experiment preset (4 gyros, 200 Hz, 0.5 h, Table 2 \
             correlations), the paper's numbers beside ours and the theory's. Ours: {MARKS}; \
             RF = single / virtual gyro. Does the model support the paper's claim that negative \
             correlations explain the factors of about 4.7? Exercise 6 asks."
        ));
        for r in &self.rows {
            let p = r.paper.as_ref();
            let m = |v: &Option<Value>| Cell::maybe_measured(v.as_ref());
            table.row(vec![
                Cell::text(format!("{} ({})", r.term.label(), r.unit)),
                p.map_or_else(Cell::missing, |p| Cell::printed(p.single)),
                p.map_or_else(Cell::missing, |p| Cell::printed(p.virtual_gyro)),
                p.map_or_else(Cell::missing, |p| Cell::printed(p.rf)),
                m(&r.single),
                m(&r.virtual_gyro),
                m(&r.rf),
                m(&r.optimal_rf),
                m(&r.mean_rf),
                Cell::number(r.theory_single),
                Cell::number(r.theory_virtual_gyro),
                Cell::number(r.theory_rf),
            ]);
        }
        table
    }
}

mod spectrum;
#[cfg(test)]
mod tests;
