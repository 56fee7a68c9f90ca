//! The Allan-covariance method (Vaccaro & Zaki 2017): AC_ij(τ) = R_ij/τ + Q_ij τ/3 fitted
//! over τ by generalized least squares, with analytic standard errors.

use crate::analysis::allan::{allan_covariance_matrix, AllanCovCurve, TauGrid};
use crate::analysis::identify::FitPlan;
use crate::record::Record;
use nalgebra::{Matrix2, Vector2};

use super::*;

/// Weighted least squares of AC(τ) = R/τ + Q τ/3 over the curve; weights 1/var with
/// var(AC_ij) ≈ (AC_ii AC_jj + AC_ij²)/(M/m), the Gaussian variance of a product mean over
/// about M/m independent clusters.
/// Also returns the Q-row of the fit's linear operator, ℓ(k) = w_k e₂ᵀA⁻¹x_k, so that
/// Q̂ = Σ_k ℓ(k) AC(τ_k) (the weights taken as fixed), and its R-row (e₁ in place of e₂).
fn fit_r_q(tau: &[f64], ac: &[f64], var_scale: &[f64]) -> (f64, f64, [Vec<f64>; 2]) {
    let mut a = Matrix2::zeros();
    let mut b = Vector2::zeros();
    for k in 0..tau.len() {
        let x = Vector2::new(1.0 / tau[k], tau[k] / 3.0);
        let w = 1.0 / var_scale[k];
        a += w * x * x.transpose();
        b += w * ac[k] * x;
    }
    match a.try_inverse() {
        Some(inv) => {
            let c = inv * b;
            let row = |e: usize| {
                (0..tau.len())
                    .map(|k| {
                        let x = Vector2::new(1.0 / tau[k], tau[k] / 3.0);
                        (inv * x)[e] / var_scale[k]
                    })
                    .collect()
            };
            (c[0], c[1], [row(1), row(0)])
        }
        None => (0.0, 0.0, [vec![0.0; tau.len()], vec![0.0; tau.len()]]),
    }
}

/// The Allan-covariance method (see the module docs), on an octave τ grid, with its
/// analytic standard errors.
///
/// # Errors
/// Fewer than two channels, a record too short for the grid, or a channel whose fitted RRW
/// variance is not positive (no ρ can be formed).
pub(crate) fn allan_method(record: &Record) -> Result<Estimate, CorrelationError> {
    allan_method_with(record, &paper_method_plan(record.len(), record.period_s()))
}

/// [`allan_method`] with the fit plan of the record's octave grid (its integrals give the
/// standard errors), e.g. the one a run analysis already built.
///
/// # Errors
/// As [`allan_method`].
pub(crate) fn allan_method_with(
    record: &Record,
    plan: &FitPlan,
) -> Result<Estimate, CorrelationError> {
    let n = check(record.channels())?;
    let curves = allan_covariance_matrix(record, &TauGrid::Octave)?;
    allan_method_on(&curves, record.len(), n, plan)
}

/// [`allan_method_with`] on Allan covariance curves already computed (`curves[i][j]`,
/// j ≤ i) of `n` channels of `len` samples; the record-length planner gives it a model's
/// own curves to learn the estimator's standard errors.
pub(crate) fn allan_method_on(
    curves: &[Vec<AllanCovCurve>],
    len: usize,
    n: usize,
    plan: &FitPlan,
) -> Result<Estimate, CorrelationError> {
    let len = len as f64;
    let get = |i: usize, j: usize| &curves[i.max(j)][i.min(j)];
    let mut r = vec![vec![0.0; n]; n];
    let mut q = vec![vec![0.0; n]; n];
    let mut ell: Vec<Vec<Vec<f64>>> = (0..n).map(|i| vec![Vec::new(); i + 1]).collect();
    let mut ell_r = ell.clone();
    for i in 0..n {
        for j in 0..=i {
            let (cij, cii, cjj) = (get(i, j), get(i, i), get(j, j));
            let scale: Vec<f64> = (0..cij.value.len())
                .map(|k| {
                    let clusters = (len / cij.m[k] as f64).max(1.0);
                    (cii.value[k] * cjj.value[k] + cij.value[k] * cij.value[k]) / clusters
                })
                .collect();
            let (rij, qij, [lij, lrij]) = fit_r_q(&cij.tau_s, &cij.value, &scale);
            ell[i][j] = lij;
            ell_r[i][j] = lrij;
            r[i][j] = rij;
            r[j][i] = rij;
            q[i][j] = qij;
            q[j][i] = qij;
        }
    }
    if let Some(i) = (0..n).find(|&i| q[i][i] <= 0.0) {
        return Err(CorrelationError::NoRrw { channel: i + 1 });
    }
    let c0 = &curves[0][0];
    let planned = plan.cluster_sizes() == c0.m.as_slice();
    // Generalized least squares: the covariance of each curve's points (neighbouring τ
    // share data) from the current model, re-estimated until it settles; the first fit's
    // weights above only start it. A round whose RRW variances are not all positive is not
    // taken.
    if planned {
        for _ in 0..GLS_ROUNDS {
            let f = uncertainty::Fitted {
                r: &r,
                q: &q,
                ell: &ell,
                ell_r: &ell_r,
                n_terms: &c0.n_terms,
                integrals: plan.integrals(),
            };
            let mut next = (r.clone(), q.clone(), ell.clone(), ell_r.clone());
            let mut ok = true;
            for i in 0..n {
                for j in 0..=i {
                    let c = get(i, j);
                    match f.gls((i, j), &c.tau_s, &c.value) {
                        Some((rij, qij, lij, lrij)) => {
                            next.0[i][j] = rij;
                            next.0[j][i] = rij;
                            next.1[i][j] = qij;
                            next.1[j][i] = qij;
                            next.2[i][j] = lij;
                            next.3[i][j] = lrij;
                        }
                        None => ok = false,
                    }
                }
            }
            if !ok || (0..n).any(|i| next.1[i][i] <= 0.0 || next.0[i][i] <= 0.0) {
                break;
            }
            (r, q, ell, ell_r) = next;
        }
    }
    let rho = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| q[i][j] / libm::sqrt(q[i][i] * q[j][j]))
                .collect()
        })
        .collect();
    let (std_err, basis, q_se, r_cov) = if planned {
        let f = uncertainty::Fitted {
            r: &r,
            q: &q,
            ell: &ell,
            ell_r: &ell_r,
            n_terms: &c0.n_terms,
            integrals: plan.integrals(),
        };
        let se = (0..n)
            .map(|i| (0..n).map(|j| f.rho_std_err(i, j)).collect())
            .collect();
        let q_se: Vec<f64> = (0..n)
            .map(|i| libm::sqrt(f.cov_q((i, i), (i, i)).max(0.0)))
            .collect();
        let pairs = lower_pairs(n);
        let r_cov = pairs
            .iter()
            .map(|&a| pairs.iter().map(|&b| f.cov_r(a, b)).collect())
            .collect();
        (
            Some(se),
            "analytic: Isserlis' theorem over the fitted model's spectra, the delta method for ρ = Q_ij/√(Q_ii Q_jj)".to_string(),
            Some(q_se),
            Some(r_cov),
        )
    } else {
        (
            None,
            "not computed: the fit plan is for another τ grid".to_string(),
            None,
            None,
        )
    };
    let mut est = Estimate::from_raw(rho, std_err, basis, Some(r.clone()), Some(q.clone()));
    est.arw_covariance_errors = r_cov;
    if let Some(q_se) = q_se {
        if let Some(i) = (0..n).find(|&i| q[i][i] < RESOLVED_SIGMAS * q_se[i]) {
            est.resolved = false;
            est.unresolved_reason = Some(format!(
                "channel {}'s RRW variance from the Allan covariance, Q = {} ± {} (°/s)²/s, is below {RESOLVED_SIGMAS} standard errors: the record holds no resolvable RRW",
                i + 1,
                crate::format::number(q[i][i], 3),
                crate::format::number(q_se[i], 2),
            ));
        }
    }
    Ok(est)
}

/// The pairs (i, j), j ≤ i, row by row: the order of [`Estimate::arw_covariance_errors`].
pub(crate) fn lower_pairs(n: usize) -> Vec<(usize, usize)> {
    (0..n).flat_map(|i| (0..=i).map(move |j| (i, j))).collect()
}

/// Rounds of the generalized least-squares fit of the Allan covariances.
const GLS_ROUNDS: usize = 3;

/// An RRW variance counts as resolved when it is at least this many standard errors.
pub(crate) const RESOLVED_SIGMAS: f64 = 2.0;
