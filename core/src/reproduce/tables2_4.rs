//! Tables 2–4: the RRW correlation of the four-gyro array, measured by the paper in three
//! tests, estimated back here from three simulated records with Table 2 as the truth.

use core::fmt;

use serde::Serialize;

use super::setup::Setup;
use super::ReproduceError;
use crate::analysis::correlation::{allan_method, paper_method_plan, paper_method_with, Estimate};
use crate::format::{wrap, Cell, Table};
use crate::model::config::ArrayConfig;
use crate::model::presets::{self, TABLE2_CORRELATION};
use crate::sim::simulate;

/// Table 3 (Test 2): measured RRW correlation matrix of the four-gyro array.
pub const PAPER_TABLE3: [[f64; 4]; 4] = [
    [1.0, 0.2821, -0.4021, -0.0817],
    [0.2821, 1.0, -0.0919, -0.0612],
    [-0.4021, -0.0919, 1.0, 0.1033],
    [-0.0817, -0.0612, 0.1033, 1.0],
];

/// Table 4 (Test 3): measured RRW correlation matrix of the four-gyro array.
pub const PAPER_TABLE4: [[f64; 4]; 4] = [
    [1.0, 0.2638, -0.4271, 0.0037],
    [0.2638, 1.0, -0.0897, 0.0229],
    [-0.4271, -0.0897, 1.0, 0.0923],
    [0.0037, 0.0229, 0.0923, 1.0],
];

/// One pair of gyros across the three tests.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PairRow {
    /// First gyro, 1-based.
    pub(crate) i: usize,
    /// Second gyro, 1-based (> `i`).
    pub(crate) j: usize,
    /// ρ_ij the array was simulated with (Table 2).
    pub(crate) truth: f64,
    /// The paper's Tables 2, 3, 4.
    pub(crate) paper: [f64; 3],
    /// Ours, Allan-covariance method, one per seed.
    pub(crate) allan: [f64; 3],
    /// Ours, the paper's method (eqs 12–17), one per seed.
    pub(crate) paper_method: [f64; 3],
    /// Sample standard deviation (n − 1) of `paper`.
    pub(crate) paper_std: f64,
    /// Sample standard deviation of `allan`.
    pub(crate) allan_std: f64,
    /// Sample standard deviation of `paper_method`.
    pub(crate) paper_method_std: f64,
}

/// Tables 2–4 reproduced.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Tables24 {
    /// The simulated array (seed of the first test).
    pub(crate) setup: Setup,
    /// The seeds standing for the three tests.
    pub(crate) seeds: [u64; 3],
    /// The RRW correlation the records were simulated with.
    pub(crate) truth: Vec<Vec<f64>>,
    /// The paper's Tables 2, 3 and 4.
    pub(crate) paper: Vec<Vec<Vec<f64>>>,
    /// Ours, Allan-covariance method (with the R and Q_b it fits), one per seed.
    pub(crate) allan: Vec<Estimate>,
    /// Ours, the paper's method, one per seed.
    pub(crate) paper_method: Vec<Estimate>,
    /// The off-diagonal entries side by side.
    pub(crate) pairs: Vec<PairRow>,
}

fn rows(m: &[[f64; 4]; 4]) -> Vec<Vec<f64>> {
    m.iter().map(|r| r.to_vec()).collect()
}

/// Sample standard deviation (n − 1) of the finite values of `v` (NaN with fewer than two).
fn std3(v: &[f64; 3]) -> f64 {
    let ok: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if ok.len() < 2 {
        return f64::NAN;
    }
    let n = ok.len() as f64;
    let mean = ok.iter().sum::<f64>() / n;
    libm::sqrt(ok.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0))
}

/// Tables 2–4 from the experiment preset ([`presets::experiment`]: 200 Hz, 1800 s, Table 2
/// as the truth), one simulated record per seed.
///
/// # Panics
/// Only if the experiment preset stops validating or its records stop being analysable
/// (internal contracts).
pub fn tables2_4(seeds: [u64; 3]) -> Tables24 {
    tables2_4_with(&presets::experiment(), seeds).expect("the experiment preset is analysable")
}

/// Tables 2–4 from `config` (four gyros; its `seed` is replaced by each of `seeds`):
/// simulates one record per seed and estimates the RRW correlation with
/// [`allan_method`] and [`paper_method`].
///
/// # Errors
/// An invalid config, a config without four gyros, or an estimate that fails.
pub fn tables2_4_with(config: &ArrayConfig, seeds: [u64; 3]) -> Result<Tables24, ReproduceError> {
    if config.gyros != 4 {
        return Err(ReproduceError::Unsupported(
            "Tables 2–4 are for the four-gyro array: gyros must be 4",
        ));
    }
    let mut allan = Vec::with_capacity(3);
    let mut paper_m = Vec::with_capacity(3);
    let mut truth: Vec<Vec<f64>> = Vec::new();
    // The three seeds simulate records of one size: one fit plan serves them all.
    let mut plan = None;
    for &seed in &seeds {
        let mut cfg = config.clone();
        cfg.seed = seed;
        let model = cfg.validate()?;
        let rec = simulate(&model);
        let plan = plan.get_or_insert_with(|| paper_method_plan(rec.len(), rec.period_s()));
        allan.push(allan_method(&rec)?);
        paper_m.push(paper_method_with(&rec, plan)?);
        let c = model.rrw_correlation();
        truth = (0..4)
            .map(|i| (0..4).map(|j| c[(i, j)]).collect())
            .collect();
    }
    let mut first = config.clone();
    first.seed = seeds[0];
    let paper = [TABLE2_CORRELATION, PAPER_TABLE3, PAPER_TABLE4];
    let mut pairs = Vec::new();
    for i in 0..4 {
        for j in i + 1..4 {
            // An estimate that is not a correlation (outside [−1, 1]) is NaN here: null in
            // the JSON, "not a correlation" in the table, left out of the spread.
            let pick = |e: &[Estimate]| [0, 1, 2].map(|t| e[t].rho(i, j).unwrap_or(f64::NAN));
            let (p, a, m) = (paper.map(|t| t[i][j]), pick(&allan), pick(&paper_m));
            pairs.push(PairRow {
                i: i + 1,
                j: j + 1,
                truth: truth[i][j],
                paper_std: std3(&p),
                allan_std: std3(&a),
                paper_method_std: std3(&m),
                paper: p,
                allan: a,
                paper_method: m,
            });
        }
    }
    Ok(Tables24 {
        setup: Setup::of(&first)?,
        seeds,
        truth,
        paper: paper.iter().map(rows).collect(),
        allan,
        paper_method: paper_m,
        pairs,
    })
}

impl fmt::Display for Tables24 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Tables 2–4 — RRW correlation factors of the four-gyro array, three tests"
        )?;
        writeln!(f, "simulation: {}", self.setup.line())?;
        f.write_str(&wrap(&format!(
            "source: paper = Xue et al. 2018 Tables 2, 3, 4 (tests 1–3, real array); truth = \
             Table 2, used to simulate; ours = estimated from simulated records with seeds {:?} \
             (Allan = Allan-covariance fit, Vaccaro & Zaki 2017; eq17 = the paper's eqs 12–17)",
            self.seeds
        )))?;
        f.write_str(&self.table().text())?;
        let max = |g: fn(&PairRow) -> f64| self.pairs.iter().map(g).fold(0.0, f64::max);
        let min = |g: fn(&PairRow) -> f64| self.pairs.iter().map(g).fold(f64::INFINITY, f64::min);
        writeln!(f)?;
        f.write_str(&wrap(&format!(
            "Spread over the three tests: the paper's tables up to sd {:.3}; the Allan-covariance \
             estimates up to {:.3} (estimation noise alone, {} s records); the paper's method (eqs 12–17) on the same simulated records {:.2} to {:.2}: \
             the sample correlation of random walks does not settle (docs/model.md §6), so in the \
             model it gives far less consistent tables than the paper's.",
            max(|p| p.paper_std),
            max(|p| p.allan_std),
            self.setup.config.duration_s,
            min(|p| p.paper_method_std),
            max(|p| p.paper_method_std),
        )))
    }
}

impl Tables24 {
    /// The off-diagonal entries, for the CLI and the page: the truth, the paper's three tests,
    /// ours by both methods on three simulated tests, and each one's spread.
    pub fn table(&self) -> Table {
        let mut table = Table::new(&[
            "pair",
            "truth (Table 2)",
            "paper test 1",
            "paper test 2",
            "paper test 3",
            "paper spread",
            "ours Allan 1",
            "ours Allan 2",
            "ours Allan 3",
            "Allan spread",
            "ours eq. 17 1",
            "ours eq. 17 2",
            "ours eq. 17 3",
            "eq. 17 spread",
        ])
        .captioned(format!(
            "Tables 2–4: the paper's three tests against three simulated tests (seeds {}, {}, \
             {}) of the Table 2 array, estimated with the Allan covariance and with the \
             paper's method (eqs. 12–17); spread = the sample standard deviation over the \
             three tests.",
            self.seeds[0], self.seeds[1], self.seeds[2]
        ));
        // An estimate outside [−1, 1] is NaN ([`PairRow`]).
        let num = |v: f64| {
            if v.is_finite() {
                Cell::number(v)
            } else {
                Cell::text("not a correlation")
            }
        };
        for p in &self.pairs {
            let mut row = vec![
                Cell::text(format!("gyros {}–{}", p.i, p.j)),
                Cell::printed(p.truth),
            ];
            row.extend(p.paper.iter().map(|&v| Cell::printed(v)));
            row.push(num(p.paper_std));
            for (three, sd) in [
                (&p.allan, p.allan_std),
                (&p.paper_method, p.paper_method_std),
            ] {
                row.extend(three.iter().map(|&v| num(v)));
                row.push(num(sd));
            }
            table.row(row);
        }
        table
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::correlation::monte_carlo;

    /// Student-t quantile by the Cornish–Fisher expansion about the normal quantile `z`
    /// (Abramowitz & Stegun 26.7.5), accurate to < 10⁻³ for ν ≥ 20.
    fn t_quantile(z: f64, nu: f64) -> f64 {
        let (z3, z5, z7) = (z.powi(3), z.powi(5), z.powi(7));
        z + (z3 + z) / (4.0 * nu)
            + (5.0 * z5 + 16.0 * z3 + 3.0 * z) / (96.0 * nu * nu)
            + (3.0 * z7 + 19.0 * z5 + 17.0 * z3 - 15.0 * z) / (384.0 * nu.powi(3))
    }

    /// The Allan-covariance estimate of each of the 18 off-diagonal entries (6 pairs × 3
    /// seeds) lies within the Monte Carlo spread of the truth.
    ///
    /// Tolerance: in Fisher's z = atanh ρ, whose sampling variance does not depend on ρ, the
    /// spread s_z is pooled over the 6 pairs of 6 independent runs (seeds 100–105, the same
    /// 1800 s record), ν = 6·5 = 30 degrees of freedom (the pairs share gyros, so ν is
    /// nominal). A new estimate differs from the truth by s_z·t_ν; with a 1 % family-wise
    /// error over the 18 checks (Bonferroni), the bound is t_30 at 1 − 0.01/36 (≈ 4.0).
    /// The paper's method is also checked to scatter more than the Allan method on every
    /// pair (its spurious-correlation weakness, docs/model.md §6).
    #[test]
    fn allan_estimate_recovers_table2_within_monte_carlo_spread() {
        let cfg = presets::experiment();
        let t = tables2_4([1, 2, 3]);
        let mut mc_cfg = cfg.clone();
        mc_cfg.seed = 100;
        let runs = 6;
        let mc = monte_carlo(&mc_cfg, runs).unwrap();
        assert_eq!(mc.allan.runs, runs);
        let mut ss = 0.0;
        let mut dof = 0.0;
        for i in 0..4 {
            for j in i + 1..4 {
                let s = mc.allan.std[i][j] / (1.0 - mc.allan.mean[i][j].powi(2));
                ss += s * s * (runs - 1) as f64;
                dof += (runs - 1) as f64;
                assert!(mc.paper.std[i][j] > mc.allan.std[i][j], "pair {i}{j}");
            }
        }
        let s_z = (ss / dof).sqrt();
        let z = crate::analysis::allan::chi2::chi2_quantile(1.0 - 0.01 / 18.0, 1.0).sqrt();
        let bound = t_quantile(z, dof) * s_z;
        for p in &t.pairs {
            for (k, &est) in p.allan.iter().enumerate() {
                let d = est.atanh() - p.truth.atanh();
                assert!(
                    d.abs() < bound,
                    "pair {}–{} test {k}: {est} vs truth {} (|Δz| = {:.3} ≥ {bound:.3})",
                    p.i,
                    p.j,
                    p.truth,
                    d.abs()
                );
            }
        }
        assert_eq!(t.truth, rows(&TABLE2_CORRELATION));
        assert!(t.to_string().contains("1–3"));
    }

    #[test]
    fn cornish_fisher_matches_tabulated_t() {
        // t_30 at 0.995 = 2.7500, at 0.9995 = 3.6460 (standard tables).
        assert!((t_quantile(2.575_829, 30.0) - 2.7500).abs() < 2e-3);
        assert!((t_quantile(3.290_527, 30.0) - 3.6460).abs() < 2e-3);
    }

    #[test]
    fn only_four_gyros() {
        let e = tables2_4_with(&presets::table1(0.0), [1, 2, 3]).unwrap_err();
        assert!(matches!(e, ReproduceError::Unsupported(_)));
    }
}
