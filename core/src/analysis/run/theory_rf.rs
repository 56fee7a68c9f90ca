//! The theory's reduction factors for an identified model, with their standard errors by the
//! delta method over the model's estimated parameters, and the white-noise theory's ARW
//! reduction factor with its error from the white-noise covariance's.
//!
//! The delta method: for a theory value f(p) of estimated inputs p with sampling covariance Σ,
//! se(f) = √(JᵀΣJ), the Jacobian J by central differences ([`delta_std_err`]). It is first
//! order: good while the inputs' errors are small against their values (a Monte Carlo of the
//! inputs checks it in the tests).

use super::*;

/// How well a theory value is known.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Spread {
    /// Exact: the model was given or simulated, or the value does not depend on the estimated
    /// inputs (the mean's white RF √N of independent gyros, whatever their levels).
    Exact,
    /// One standard error, from the estimated inputs'.
    StdErr(f64),
    /// An input has no standard error, or the value could not be differentiated: why.
    Unknown(String),
}

impl Spread {
    /// The standard error, if it is an estimate with one.
    pub(super) fn std_err(&self) -> Option<f64> {
        match self {
            Spread::StdErr(se) => Some(*se),
            _ => None,
        }
    }
}

/// One standard error of `f` at `values` by the delta method, √(JᵀΣJ) with `cov` = Σ the
/// inputs' sampling covariance and J by central differences (step 10⁻³ of an input's
/// standard error, or 10⁻⁴ of its value if larger; inputs without variance are held, and a
/// difference within rounding counts as no slope).
/// [`Spread::Exact`] when that error is within f's rounding (below 10⁻¹² of f); `None` if `f`
/// cannot be evaluated at or beside `values`.
pub(super) fn delta_std_err(
    values: &[f64],
    cov: &DMatrix<f64>,
    f: impl Fn(&[f64]) -> Option<f64>,
) -> Option<Spread> {
    let at_values = f(values)?;
    let k = values.len();
    let mut jac = DVector::zeros(k);
    for i in 0..k {
        let var = cov[(i, i)];
        if var <= 0.0 {
            continue;
        }
        let h = (1e-4 * values[i].abs()).max(1e-3 * libm::sqrt(var));
        let at = |d: f64| {
            let mut q = values.to_vec();
            q[i] += d;
            f(&q)
        };
        let (up, down) = (at(h)?, at(-h)?);
        // A difference within f's rounding is no slope (a mean's RF of a diagonal R does not
        // depend on the diagonal at all).
        if (up - down).abs() > 64.0 * f64::EPSILON * up.abs().max(down.abs()) {
            jac[i] = (up - down) / (2.0 * h);
        }
    }
    let se = libm::sqrt((jac.transpose() * cov * &jac)[(0, 0)].max(0.0));
    Some(if se <= 1e-12 * at_values.abs() {
        Spread::Exact
    } else {
        Spread::StdErr(se)
    })
}

/// An identified model as parameters with their standard errors: each gyro's ARW and RRW
/// (internal units) and the RRW correlation ρ_ij, i > j.
pub(super) struct EstimatedModel {
    /// ARW N_i, °/√s, and its standard error.
    arw: Vec<(f64, f64)>,
    /// RRW K_i, °/s/√s, and its standard error (0 for a typed RRW, taken as exact).
    rrw: Vec<(f64, f64)>,
    /// ρ_ij and its standard error, row by row below the diagonal.
    rho: Vec<(f64, f64)>,
    /// Why an input's standard error is unknown, if one is.
    no_error: Option<String>,
}

/// The parameters of an [`EstimatedModel`] as matrices.
pub(super) struct ModelMatrices {
    qb: DMatrix<f64>,
    r: DMatrix<f64>,
}

impl EstimatedModel {
    fn params(&self) -> Vec<(f64, f64)> {
        self.arw
            .iter()
            .chain(&self.rrw)
            .chain(&self.rho)
            .copied()
            .collect()
    }

    fn matrices(&self, p: &[f64]) -> ModelMatrices {
        let n = self.arw.len();
        let (arw, rest) = p.split_at(n);
        let (rrw, rho) = rest.split_at(n);
        let mut corr = DMatrix::identity(n, n);
        let mut k = 0;
        for i in 0..n {
            for j in 0..i {
                corr[(i, j)] = rho[k];
                corr[(j, i)] = rho[k];
                k += 1;
            }
        }
        ModelMatrices {
            qb: DMatrix::from_fn(n, n, |i, j| rrw[i] * rrw[j] * corr[(i, j)]),
            r: DMatrix::from_fn(n, n, |i, j| if i == j { arw[i] * arw[i] } else { 0.0 }),
        }
    }

    /// The spread of `f` of the model: its standard error by [`delta_std_err`] (the
    /// parameters' errors taken as independent), or why it is unknown.
    pub(super) fn spread(&self, f: impl Fn(&ModelMatrices) -> Option<f64>) -> Spread {
        if let Some(why) = &self.no_error {
            return Spread::Unknown(why.clone());
        }
        let p = self.params();
        let values: Vec<f64> = p.iter().map(|x| x.0).collect();
        let cov = DMatrix::from_diagonal(&DVector::from_iterator(
            p.len(),
            p.iter().map(|x| x.1 * x.1),
        ));
        match delta_std_err(&values, &cov, |q| f(&self.matrices(q))) {
            Some(spread) => spread,
            None => Spread::Unknown(
                "the theory cannot be evaluated beside the estimated model (its matrix is too close to singular)".into(),
            ),
        }
    }
}

/// The theory's (RRW, ARW) reduction factors of `method` for the matrices `m`.
pub(super) fn theory_rfs(
    method: FusionMethod,
    m: &ModelMatrices,
    q_omega: f64,
) -> (Option<f64>, Option<f64>) {
    let n = m.qb.nrows();
    let weights = match method {
        FusionMethod::Mean => Some(DVector::from_element(n, 1.0 / n as f64)),
        FusionMethod::Optimal => theory::optimal_weights(&m.qb).ok(),
        FusionMethod::Kalman | FusionMethod::KalmanTimeVarying => {
            theory::kalman_dc_weights(&m.qb, q_omega).ok()
        }
    };
    let rrw = match method {
        FusionMethod::Mean => Some(theory::mean_reduction_factor(&m.qb)),
        _ => theory::reduction_factors(&m.qb).ok().map(|r| r.rf_vs_mean),
    };
    (rrw, weights.map(|w| arw_rf(&m.r, &w)))
}

/// The identified model's parameters with their errors: each channel's ARW and RRW (a typed
/// RRW has no error) and the Allan covariance's ρ (no error where it was assumed, or where
/// independence replaced an estimate not fit for a model: the theory is then of the model as
/// assumed). An estimated ρ whose standard error was not computed leaves the theory's error
/// unknown.
pub(super) fn estimated_model(
    channels: &[ChannelAnalysis],
    config: &ArrayConfig,
    allan: Option<Result<&Estimate, &CorrelationError>>,
) -> Option<EstimatedModel> {
    use crate::model::config::{Correlation, PerGyro};
    let n = channels.len();
    let each = |p: &PerGyro| match p {
        PerGyro::Shared(v) => vec![*v; n],
        PerGyro::Each(v) => v.clone(),
    };
    let (arw_cfg, rrw_cfg) = (each(&config.arw_deg_rt_h), each(&config.rrw_deg_h_rt_h));
    let arw = channels
        .iter()
        .zip(&arw_cfg)
        .map(|(c, &v)| {
            let se = c.output.terms.get(RowTerm::Arw).map_or(0.0, |a| a.std_err);
            (units::arw_to_internal(v), units::arw_to_internal(se))
        })
        .collect();
    let rrw = channels
        .iter()
        .zip(&rrw_cfg)
        .map(|(c, &v)| {
            let se = c
                .output
                .terms
                .get(RowTerm::Rrw)
                .filter(|r| r.value == v)
                .map_or(0.0, |r| r.std_err);
            (units::rrw_to_internal(v), units::rrw_to_internal(se))
        })
        .collect();
    let corr: Vec<Vec<f64>> = match &config.rrw_correlation {
        Correlation::Matrix(m) => m.clone(),
        Correlation::Constant(c) => (0..n)
            .map(|i| (0..n).map(|j| if i == j { 1.0 } else { *c }).collect())
            .collect(),
    };
    // The estimate's errors only where the model uses the estimate itself.
    let used = allan.and_then(|a| a.ok()).filter(|e| e.usable_for_model());
    let mut no_error = None;
    let mut rho = Vec::new();
    for i in 0..n {
        for j in 0..i {
            let s = match used {
                None => 0.0,
                Some(e) => match e.std_err.as_ref().map(|s| s[i][j]) {
                    Some(s) if s.is_finite() => s,
                    _ => {
                        no_error = Some(format!(
                            "the estimated RRW correlation has no standard error ({})",
                            e.std_err_basis
                        ));
                        0.0
                    }
                },
            };
            rho.push((corr[i][j], s));
        }
    }
    Some(EstimatedModel {
        arw,
        rrw,
        rho,
        no_error,
    })
}

/// √((tr R/N) / gᵀRg): how much less white noise an output with low-frequency weights `g`
/// has than the mean single gyro.
pub(super) fn arw_rf(r: &DMatrix<f64>, g: &DVector<f64>) -> f64 {
    let n = r.nrows() as f64;
    libm::sqrt((r.trace() / n) / (g.transpose() * r * g)[(0, 0)])
}

/// The white-noise covariance R (°²/s) the combiners use without a model, with the sampling
/// covariance of its entries R_ij, j ≤ i ([`correlation::lower_pairs`]), or why it has none.
#[derive(Clone, Debug)]
pub(super) struct WhiteCovariance {
    /// R.
    pub(super) r: DMatrix<f64>,
    /// Cov(R̂_ij, R̂_kl) over the pairs in order, or why it is unknown.
    pub(super) errors: Result<DMatrix<f64>, String>,
}

/// Weights with low frequency `weights(R)` of the white-noise combiners.
#[derive(Clone, Copy, Debug)]
pub(super) enum WhiteWeights {
    /// 1/N.
    Mean,
    /// c = R⁻¹1/(1ᵀR⁻¹1).
    Optimal,
}

impl WhiteCovariance {
    /// The Allan covariance's R̂ with its analytic errors, if R̂ is positive definite.
    pub(super) fn from_allan(est: &Estimate) -> Option<WhiteCovariance> {
        let r = est.arw_covariance.as_ref()?;
        let n = r.len();
        let m = DMatrix::from_fn(n, n, |i, j| r[i][j]);
        m.clone().cholesky()?;
        let p = n * (n + 1) / 2;
        let errors = est
            .arw_covariance_errors
            .as_ref()
            .map(|c| DMatrix::from_fn(p, p, |a, b| c[a][b]))
            .ok_or_else(|| {
                format!(
                    "the Allan covariance's white-noise covariance has no standard errors ({})",
                    est.std_err_basis
                )
            });
        Some(WhiteCovariance { r: m, errors })
    }

    /// The ARW reduction factor of the combiner `w` on R, [`arw_rf`]; `None` if R is not
    /// positive definite where the weights need it.
    pub(super) fn arw_rf(&self, w: WhiteWeights) -> Option<f64> {
        arw_rf_of(&self.r, w)
    }

    /// The spread of [`WhiteCovariance::arw_rf`] from R's errors, by [`delta_std_err`].
    pub(super) fn arw_rf_spread(&self, w: WhiteWeights) -> Spread {
        let cov = match &self.errors {
            Ok(c) => c,
            Err(why) => return Spread::Unknown(why.clone()),
        };
        let n = self.r.nrows();
        let pairs = correlation::lower_pairs(n);
        let values: Vec<f64> = pairs.iter().map(|&(i, j)| self.r[(i, j)]).collect();
        let rebuilt = |v: &[f64]| {
            let mut r = DMatrix::zeros(n, n);
            for (&(i, j), &x) in pairs.iter().zip(v) {
                r[(i, j)] = x;
                r[(j, i)] = x;
            }
            r
        };
        match delta_std_err(&values, cov, |v| arw_rf_of(&rebuilt(v), w)) {
            Some(spread) => spread,
            None => Spread::Unknown(
                "the white-noise covariance is too close to singular to carry its errors".into(),
            ),
        }
    }
}

fn arw_rf_of(r: &DMatrix<f64>, w: WhiteWeights) -> Option<f64> {
    let n = r.nrows();
    let g = match w {
        WhiteWeights::Mean => DVector::from_element(n, 1.0 / n as f64),
        WhiteWeights::Optimal => theory::optimal_weights(r).ok()?,
    };
    Some(arw_rf(r, &g)).filter(|v| v.is_finite())
}
