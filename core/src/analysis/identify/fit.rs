//! Generalized least-squares fit of the Allan variance model with non-negative
//! coefficients: the five power-law terms, and, where they do not fit, the five with a
//! first-order Gauss–Markov term ([`super::markov`]).

mod tau_c;
mod weights;

use tau_c::fit_gauss_markov;
use weights::{design, model_at, model_edf, sd_of, weighted_fit, Markov};

use super::gls::{best_subset, least_squares, Coef, Solution, System, COLUMNS, GM, POWER_LAW};
use super::markov;
use super::plan::FitPlan;
use super::spectral::{correlation, markov_integrals, MarkovPart};
use super::{check_curve, Estimate, IdentifyError, Method, NoiseTerms, Reason, Term};
use crate::analysis::allan::chi2::chi2_quantile;
use crate::analysis::allan::{greenhall_edf, AllanCurve, NoiseType, Stride};
use core::fmt;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// A fitted σ² coefficient (Q², N², B², K², R², σ²_GM) counts as resolved when it is at
/// least this many of its standard errors above zero (and its model fits, [`ADEQUACY`]).
pub(crate) const SIGNIFICANCE: f64 = 2.0;

/// A model fits the curve when its generalized χ² is below this quantile of χ²(dof).
pub(crate) const ADEQUACY: f64 = 0.99;

/// Weight re-estimation rounds at most.
const MAX_WEIGHT_ITERATIONS: usize = 30;
/// Weight rounds of each trial correlation time in the Gauss–Markov search.
const SCAN_ITERATIONS: usize = 4;
/// Column of the rate ramp.
const RAMP: usize = 4;
/// Trial correlation times per factor of 2 in τ.
const SCAN_PER_OCTAVE: usize = 3;

/// Which model a fit is of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub(crate) enum FitModel {
    /// σ²(τ) = 3Q²/τ² + N²/τ + (2 ln 2/π)B² + K²τ/3 + R²τ²/2.
    FiveTerm,
    /// The five terms and a first-order Gauss–Markov rate (σ, τc).
    GaussMarkov,
}

impl fmt::Display for FitModel {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FitModel::FiveTerm => "the five-term model",
            FitModel::GaussMarkov => "the five-term model with a Gauss–Markov term",
        })
    }
}

/// Diagnostics of [`fit`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct FitSummary {
    /// The model fitted.
    pub(crate) model: FitModel,
    /// Curve points used.
    pub(crate) points: usize,
    /// Parameters in the final fit (after the terms below [`SIGNIFICANCE`] are dropped):
    /// positive coefficients, and τc for a Gauss–Markov term.
    pub(crate) terms: usize,
    /// Degrees of freedom of the model's test: points − the parameters of its fit with every
    /// term allowed.
    pub(crate) dof: usize,
    /// Generalized χ² of that fit's residuals, with the covariance of the Allan variance
    /// estimates across τ (variances 2σ⁴/ν, correlations from the fitted model's spectrum).
    pub chi2: f64,
    /// χ²/dof (NaN when dof = 0).
    pub(crate) chi2_per_dof: f64,
    /// The [`ADEQUACY`] quantile of χ²(dof) over dof: the largest χ²/dof of a model that fits
    /// (NaN when dof = 0).
    pub(crate) chi2_limit_per_dof: f64,
    /// Whether the model fits: dof > 0 and χ²/dof within its limit.
    pub adequate: bool,
    /// Factor applied to the coefficient covariance: 1 for a model that fits (its χ² is
    /// what the covariance predicts, so there is nothing to correct), max(1, χ²/dof) (Birge
    /// ratio squared) for one that does not, 1 when dof = 0.
    pub(crate) error_scale: f64,
    /// Weight re-estimation rounds of the final fit.
    pub(crate) weight_iterations: usize,
}

/// One model's fit of a curve: its terms, diagnostics, and σ(τ) with its band.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub(crate) struct ModelFit {
    /// The terms; those of a model that does not fit are not resolved.
    pub(crate) terms: NoiseTerms,
    /// Diagnostics.
    pub(crate) summary: FitSummary,
    /// The fitted model's Allan deviation at the curve's τ.
    pub(crate) curve: ModelCurve,
}

/// The fitted model's Allan deviation at the data's τ, °/s, with a one-standard-error band
/// from the coefficients' covariance, and the data's residuals in standard errors.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ModelCurve {
    /// τ, s.
    pub tau_s: Vec<f64>,
    /// Model Allan deviation, °/s.
    pub adev: Vec<f64>,
    /// Lower end of the band, °/s.
    pub lo: Vec<f64>,
    /// Upper end of the band, °/s.
    pub hi: Vec<f64>,
    /// (σ̂² − σ²_model)/sd(σ̂²) at each τ, sd = σ²_model·√(2/ν) with ν the EDF of the
    /// model's dominant noise there.
    pub residual_sigma: Vec<f64>,
}

/// What the fit needs from the curve.
struct Data<'a> {
    m: &'a [usize],
    tau0: f64,
    tau: &'a [f64],
    avar: Vec<f64>,
    edf: &'a [f64],
    n_terms: &'a [usize],
    plan: &'a FitPlan,
}

/// Paper-unit estimate from σ² coefficient `c` with standard error `se_c`: p = √c,
/// se(p) = se(c)/(2√c) (first order), and the interval [√(c − se_c), √(c + se_c)], the
/// coefficient's one-standard-error interval in the paper's parameter.
fn estimate(to_paper: impl Fn(f64) -> f64, c: f64, se_c: f64) -> Estimate {
    let p = libm::sqrt(c);
    Estimate {
        value: to_paper(p),
        std_err: to_paper(se_c / (2.0 * p)),
        lo: to_paper(libm::sqrt((c - se_c).max(0.0))),
        hi: to_paper(libm::sqrt(c + se_c)),
        method: Method::WeightedFit,
    }
}

/// Paper units of column `j`.
fn to_paper(j: usize) -> impl Fn(f64) -> f64 {
    move |x| Term::ALL[j].to_paper_units(x)
}

/// A fit after backward elimination, before it is turned into terms.
struct Final {
    sol: Solution,
    /// Standard error of each coefficient (scaled), and of ln τc last.
    se: [f64; COLUMNS + 1],
    /// Covariance (scaled) of the coefficients and ln τc, for the band.
    cov: DMatrix<f64>,
    a: DMatrix<f64>,
    /// Jacobian of the model in ln τc at each point (zero without a Gauss–Markov term).
    d_log_tc: Vec<f64>,
    tau_c: Option<f64>,
    dropped: [Option<Reason>; COLUMNS],
    summary: FitSummary,
}

/// Covariance of the coefficients of `sol` and, with a Gauss–Markov term, of ln τc (the last
/// row), from the whitened design augmented with the model's derivative in ln τc.
fn joint_covariance(sys: &System, sol: &Solution, d_log_tc: Option<&[f64]>) -> DMatrix<f64> {
    let cols: Vec<usize> = (0..COLUMNS).filter(|&j| sol.coef[j] > 0.0).collect();
    let mut out = DMatrix::zeros(COLUMNS + 1, COLUMNS + 1);
    let extra = d_log_tc.and_then(|d| sys.whiten(d));
    let k = cols.len() + usize::from(extra.is_some());
    let mut a = DMatrix::zeros(sys.column(0).len(), k);
    for (c, &j) in cols.iter().enumerate() {
        a.set_column(c, &sys.column(j));
    }
    if let Some(e) = &extra {
        a.set_column(k - 1, e);
    }
    if k == 0 {
        return out;
    }
    let index: Vec<usize> = cols
        .iter()
        .copied()
        .chain(extra.as_ref().map(|_| COLUMNS))
        .collect();
    let zero = DVector::zeros(a.nrows());
    match least_squares(&a, &zero) {
        Some((_, cov, _)) => {
            for (x, &i) in index.iter().enumerate() {
                for (y, &j) in index.iter().enumerate() {
                    out[(i, j)] = cov[(x, y)];
                }
            }
        }
        // Without τc's column the solution's own covariance.
        None => {
            for &i in &cols {
                for &j in &cols {
                    out[(i, j)] = sol.cov[i][j];
                }
            }
        }
    }
    out
}

/// Backward elimination on the columns of `allowed`: while the least significant positive
/// coefficient is below [`SIGNIFICANCE`] standard errors, it is dropped and the fit repeated.
fn eliminate(data: &Data, model: FitModel, markov: Option<&Markov>, mut allowed: u32) -> Final {
    let tau_c = markov.map(|g| g.tau_c);
    let a = design(data, tau_c);
    let d_log_tc: Vec<f64> = match tau_c {
        Some(tc) => data
            .m
            .iter()
            .map(|&m| markov::avar_dlog_tau_c(m, data.tau0, tc))
            .collect(),
        None => vec![0.0; data.tau.len()],
    };
    let mut dropped: [Option<Reason>; COLUMNS] = [None; COLUMNS];
    // The model's χ² and dof: of the fit with every term it allows (the non-negative
    // optimum), not of the fit left after elimination, whose dropped terms may be what the
    // curve needs even when no single one is significant.
    let mut model_fit: Option<(f64, usize)> = None;
    loop {
        let (sol, sys, rounds) = weighted_fit(data, &a, allowed, markov, MAX_WEIGHT_ITERATIONS);
        let has_gm = sol.coef[GM] > 0.0;
        let jac: Vec<f64> = d_log_tc.iter().map(|d| d * sol.coef[GM]).collect();
        let params = sol.terms + usize::from(has_gm);
        let dof = data.tau.len().saturating_sub(params);
        let (model_chi2, model_dof) = *model_fit.get_or_insert((sol.ssr, dof));
        let scale = if model_dof > 0 {
            let per_dof = model_chi2 / model_dof as f64;
            if per_dof <= chi2_quantile(ADEQUACY, model_dof as f64) / model_dof as f64 {
                1.0
            } else {
                per_dof.max(1.0)
            }
        } else {
            1.0
        };
        let cov = joint_covariance(&sys, &sol, has_gm.then_some(jac.as_slice())) * scale;
        let mut se = [0.0; COLUMNS + 1];
        for (j, s) in se.iter_mut().enumerate() {
            *s = libm::sqrt(cov[(j, j)].max(0.0));
        }
        let ratio = |j: usize| sol.coef[j] / se[j];
        let weakest = (0..COLUMNS)
            .filter(|&j| sol.coef[j] > 0.0)
            .min_by(|&x, &y| ratio(x).total_cmp(&ratio(y)));
        if let Some(j) = weakest.filter(|&j| ratio(j) < SIGNIFICANCE) {
            dropped[j] = Some(Reason::NotSignificant {
                coef: to_paper(j)(1.0).powi(2) * sol.coef[j],
                coef_std_err: to_paper(j)(1.0).powi(2) * se[j],
            });
            allowed &= !(1 << j);
            continue;
        }
        let (per_dof, limit) = if model_dof > 0 {
            let d = model_dof as f64;
            (model_chi2 / d, chi2_quantile(ADEQUACY, d) / d)
        } else {
            (f64::NAN, f64::NAN)
        };
        let summary = FitSummary {
            model,
            points: data.tau.len(),
            terms: params,
            dof: model_dof,
            chi2: model_chi2,
            chi2_per_dof: per_dof,
            chi2_limit_per_dof: limit,
            adequate: model_dof > 0 && per_dof <= limit,
            error_scale: scale,
            weight_iterations: rounds,
        };
        return Final {
            sol,
            se,
            cov,
            a,
            d_log_tc: jac,
            tau_c: has_gm.then_some(tau_c).flatten(),
            dropped,
            summary,
        };
    }
}

/// Terms, summary and curve of `f`. A model that does not fit resolves no term: each gets
/// [`Reason::ModelInadequate`] with its value.
fn finish(f: Final, data: &Data) -> ModelFit {
    let s = &f.summary;
    let mut terms = NoiseTerms::default();
    let inadequate = |e: Estimate| Reason::ModelInadequate {
        value: e.value,
        std_err: e.std_err,
        chi2_per_dof: s.chi2_per_dof,
        limit_per_dof: s.chi2_limit_per_dof,
    };
    for (j, term) in Term::POWER_LAW.into_iter().enumerate() {
        let result = if f.sol.coef[j] > 0.0 {
            let e = estimate(to_paper(j), f.sol.coef[j], f.se[j]);
            if s.adequate {
                Ok(e)
            } else {
                Err(inadequate(e))
            }
        } else {
            Err(f.dropped[j].unwrap_or(Reason::ZeroInFit))
        };
        terms.set(term, result);
    }
    if let (Some(tc), true) = (f.tau_c, f.sol.coef[GM] > 0.0) {
        let sigma = estimate(to_paper(GM), f.sol.coef[GM], f.se[GM]);
        let se_log = f.se[COLUMNS];
        let time = Estimate {
            value: tc,
            std_err: tc * se_log,
            lo: tc * libm::exp(-se_log),
            hi: tc * libm::exp(se_log),
            method: Method::WeightedFit,
        };
        if s.adequate {
            terms.set(Term::GaussMarkovSigma, Ok(sigma));
            terms.set(Term::GaussMarkovTime, Ok(time));
        } else {
            terms.set(Term::GaussMarkovSigma, Err(inadequate(sigma)));
        }
    }
    let curve = model_curve(&f, data);
    ModelFit {
        terms,
        summary: f.summary,
        curve,
    }
}

/// σ(τ) of the fit with its band (delta method over the coefficients and ln τc) and the
/// residuals in standard errors.
fn model_curve(f: &Final, data: &Data) -> ModelCurve {
    let mut out = ModelCurve {
        tau_s: data.tau.to_vec(),
        ..ModelCurve::default()
    };
    for i in 0..data.tau.len() {
        let v = model_at(&f.a, &f.sol.coef, i).max(0.0);
        let grad = DVector::from_fn(COLUMNS + 1, |j, _| {
            if j == COLUMNS {
                f.d_log_tc[i]
            } else {
                f.a[(i, j)]
            }
        });
        let var = (grad.transpose() * &f.cov * &grad)[(0, 0)].max(0.0);
        let se = libm::sqrt(var);
        out.adev.push(libm::sqrt(v));
        out.lo.push(libm::sqrt((v - se).max(0.0)));
        out.hi.push(libm::sqrt(v + se));
        let ramp = f.a[(i, RAMP)] * f.sol.coef[RAMP];
        let sd = sd_of(
            v - ramp,
            ramp,
            model_edf(data, &f.a, &f.sol.coef, f.tau_c, i),
        );
        out.residual_sigma.push(if sd > 0.0 {
            (data.avar[i] - v) / sd
        } else {
            0.0
        });
    }
    out
}

/// Both fits of a curve: the five-term model, and the model with a Gauss–Markov term when the
/// five terms do not fit (`None` when they do, or when no Gauss–Markov term improves them).
pub(super) struct Fits {
    pub(super) five_term: ModelFit,
    pub(super) gauss_markov: Option<ModelFit>,
}

/// The data of `curve` for the fit, after the checks.
fn data_of<'a>(curve: &'a AllanCurve, plan: &'a FitPlan) -> Result<Data<'a>, IdentifyError> {
    let tau0 = check_curve(curve)?;
    assert!(
        plan.serves_checked(curve, tau0),
        "fit plan for cluster sizes {:?} at τ₀ = {} s used on a curve with {:?} at {} s",
        plan.m,
        plan.tau0_s,
        curve.m,
        tau0
    );
    Ok(Data {
        m: &curve.m,
        tau0,
        tau: &curve.tau_s,
        avar: curve.adev.iter().map(|a| a * a).collect(),
        edf: &curve.edf,
        n_terms: &curve.n_terms,
        plan,
    })
}

/// The five-term fit alone.
pub(super) fn fit_models_five(
    curve: &AllanCurve,
    plan: &FitPlan,
) -> Result<ModelFit, IdentifyError> {
    let data = data_of(curve, plan)?;
    let five = eliminate(&data, FitModel::FiveTerm, None, POWER_LAW);
    Ok(finish(five, &data))
}

/// Both fits of `curve` ([`Fits`]).
pub(super) fn fit_models(curve: &AllanCurve, plan: &FitPlan) -> Result<Fits, IdentifyError> {
    let data = data_of(curve, plan)?;
    let five = eliminate(&data, FitModel::FiveTerm, None, POWER_LAW);
    let gauss_markov = if five.summary.adequate {
        None
    } else {
        fit_gauss_markov(&data).map(|f| finish(f, &data))
    };
    Ok(Fits {
        five_term: finish(five, &data),
        gauss_markov,
    })
}

impl Fits {
    /// The model reported: the five-term model if it fits, else the one with a Gauss–Markov
    /// term if that fits, else the one with the smaller χ²/dof.
    pub(super) fn chosen(&self) -> &ModelFit {
        match &self.gauss_markov {
            Some(g) if !self.five_term.summary.adequate => {
                let better = g.summary.chi2_per_dof < self.five_term.summary.chi2_per_dof;
                if g.summary.adequate || better {
                    g
                } else {
                    &self.five_term
                }
            }
            _ => &self.five_term,
        }
    }
}

/// Generalized least-squares fit of
/// σ²(τ) = 3Q²/τ² + N²/τ + (2 ln 2/π)B² + K²τ/3 + R²τ²/2
/// (IEEE Std 952 Annex C, docs/model.md §5) to the Allan variance σ̂² of every curve point, and,
/// when that model does not fit, of the model with a first-order Gauss–Markov rate added.
///
/// - Covariance of the σ̂²: variances 2σ⁴/ν (ν the point's EDF, so the curve's
///   assumed noise type matters) and correlations between τ from the spectrum of the
///   fitted model (overlapping estimates at neighbouring τ share data; ignoring that
///   made the standard errors of K about 2× too small on an octave grid). Both are
///   re-estimated from the fit until they settle; the first round is diagonal.
/// - Coefficients ≥ 0: the best non-negative fit over all subsets of terms (exact NNLS).
/// - Standard errors from (AᵀΣ⁻¹A)⁻¹, scaled by max(1, χ²/dof); with a Gauss–Markov term
///   the design is augmented with the model's derivative in ln τc, so every error carries
///   τc's uncertainty.
/// - Backward elimination: while the least significant positive coefficient is below
///   [`SIGNIFICANCE`] standard errors, that term is reported as not resolved and the
///   fit is repeated without it.
/// - Adequacy: the generalized χ² against the [`ADEQUACY`] quantile of χ²(dof). The five-term
///   model is kept if it fits; otherwise the Gauss–Markov model (τc by a scan) if it fits or
///   fits better. A model that does not fit resolves no term.
///
/// The correlations come from `plan`, which must be for the curve's grid.
///
/// # Errors
/// An empty or inconsistent curve ([`IdentifyError`]).
///
/// # Panics
/// If `plan` does not serve `curve` ([`FitPlan::serves`]): it was built for other cluster
/// sizes or another τ₀.
pub fn fit(curve: &AllanCurve, plan: &FitPlan) -> Result<(NoiseTerms, FitSummary), IdentifyError> {
    let fits = fit_models(curve, plan)?;
    let chosen = fits.chosen();
    Ok((chosen.terms.clone(), chosen.summary))
}
