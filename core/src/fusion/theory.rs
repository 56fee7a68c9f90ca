//! Theory of Section 4: drift variance of the combined signal, eqs (25)–(28), and the optimal
//! linear combination (Vaccaro & Zaki, Sensors 2017, 17(2), 352).
//!
//! Q_b is the continuous RRW covariance of eq (6) ((°/s)²/s). With q_ω → ∞ the filter's
//! drift (RRW) variance is D_vg = 1/(1ᵀQ_b⁻¹1) (eq 25 in that limit; docs/model.md §4); for equal
//! gyros with constant correlation ρ (eq 26) this is eq (27), D_vg = σ_b²(1 + (N−1)ρ)/N.
//! The drift reduction factor is RF = √(σ_b²/D_vg) (the RRW ratio of eq 28).
//!
//! For finite q_ω the same filter has, at zero frequency, the bias weights
//! g = G(1)·c with c the optimal weights and G(1) = q_ω/(q_ω + D_vg) its DC gain
//! ([`kalman_dc_gain`]); derivation in `kf` tests and [`kalman_dc_weights`].

use crate::model::rho_range;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// The correlations of the paper's Figure 4.
pub const FIGURE4_RHOS: [f64; 5] = [-0.1, -0.05, 0.0, 0.1, 0.3];

/// Errors of the theory functions.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TheoryError {
    /// `qb` is empty or not square.
    #[error("{field} is {rows}×{cols}: it must be square and non-empty")]
    BadShape {
        /// The matrix.
        field: &'static str,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
    },
    /// A matrix entry is not finite.
    #[error("{field}[{row},{col}] is not finite: all entries must be finite")]
    NonFiniteEntry {
        /// The matrix.
        field: &'static str,
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        col: usize,
    },
    /// Cholesky failed.
    #[error("{field} is not positive definite (Cholesky failed): a covariance matrix must be")]
    NotPositiveDefinite {
        /// The matrix.
        field: &'static str,
    },
    /// A scalar is not finite and positive.
    #[error("{field} = {value}: it must be finite and > 0")]
    NotPositive {
        /// The scalar.
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// The number of gyros is zero.
    #[error("n = 0: the array needs at least one gyro")]
    ZeroGyros,
    /// Constant ρ outside the positive-definite range (−1/(N−1), 1).
    #[error(
        "rho = {rho} with n = {n}: a constant correlation must satisfy \
         {lower} < rho < 1 (−1/(N−1) < ρ < 1) for the matrix to be positive definite"
    )]
    RhoOutOfRange {
        /// ρ given.
        rho: f64,
        /// The number of gyros N.
        n: usize,
        /// The lower bound −1/(N−1).
        lower: f64,
    },
    /// No constant ρ makes N gyros as good as M uncorrelated ones.
    #[error("{}", no_equivalent_rho_reason(*n, *m))]
    NoEquivalentRho {
        /// The number of gyros N.
        n: usize,
        /// The number of uncorrelated gyros M asked for.
        m: f64,
    },
}

/// Positive definiteness of eq (26) tested through its eigenvalues: 1 + (N−1)ρ > 0 and
/// 1 − ρ > 0 (N ≥ 2). Exact at the bound: ρ = −0.1 is rejected for N = 11.
fn check_rho(n: usize, rho: f64) -> Result<(), TheoryError> {
    match n {
        0 => return Err(TheoryError::ZeroGyros),
        1 => return Ok(()),
        _ => {}
    }
    if rho.is_finite() && 1.0 + (n as f64 - 1.0) * rho > 0.0 && rho < 1.0 {
        Ok(())
    } else {
        Err(TheoryError::RhoOutOfRange {
            rho,
            n,
            lower: rho_range(n).lower,
        })
    }
}

fn check_positive(field: &'static str, value: f64) -> Result<(), TheoryError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(TheoryError::NotPositive { field, value })
    }
}

/// Constant-ρ covariance of eq (26): σ_b² on the diagonal, ρσ_b² off it.
///
/// # Errors
/// σ_b² not positive, N = 0, ρ outside [`rho_range`].
pub fn constant_rho_matrix(sigma_b2: f64, n: usize, rho: f64) -> Result<DMatrix<f64>, TheoryError> {
    check_positive("sigma_b2", sigma_b2)?;
    check_rho(n, rho)?;
    Ok(DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            sigma_b2
        } else {
            rho * sigma_b2
        }
    }))
}

/// Q_b⁻¹1 by Cholesky, after checking shape and finiteness.
fn qb_inv_ones(qb: &DMatrix<f64>) -> Result<DVector<f64>, TheoryError> {
    let n = qb.nrows();
    if n == 0 || qb.ncols() != n {
        return Err(TheoryError::BadShape {
            field: "qb",
            rows: n,
            cols: qb.ncols(),
        });
    }
    if let Some(t) = qb.iter().position(|v| !v.is_finite()) {
        return Err(TheoryError::NonFiniteEntry {
            field: "qb",
            row: t % n,
            col: t / n,
        });
    }
    let chol = qb
        .clone()
        .cholesky()
        .ok_or(TheoryError::NotPositiveDefinite { field: "qb" })?;
    Ok(chol.solve(&DVector::from_element(n, 1.0)))
}

/// Drift variance of the virtual gyro for q_ω → ∞, D_vg = 1/(1ᵀQ_b⁻¹1) (eq 25 in that limit),
/// for any SPD Q_b, by Cholesky. Same unit as Q_b.
///
/// ```
/// use nalgebra::DMatrix;
/// let d = gyroarray::fusion::theory::d_vg(&DMatrix::identity(4, 4)).unwrap();
/// assert!((d - 0.25).abs() < 1e-15);
/// ```
///
/// # Errors
/// Empty, non-square, non-finite or non-SPD `qb`.
pub fn d_vg(qb: &DMatrix<f64>) -> Result<f64, TheoryError> {
    Ok(1.0 / qb_inv_ones(qb)?.sum())
}

/// Eq (27): D_vg = σ_b²(1 + (N−1)ρ)/N for N equal gyros with constant ρ.
///
/// # Errors
/// σ_b² not positive, N = 0, ρ outside [`rho_range`].
pub(crate) fn d_vg_constant_rho(sigma_b2: f64, n: usize, rho: f64) -> Result<f64, TheoryError> {
    check_positive("sigma_b2", sigma_b2)?;
    check_rho(n, rho)?;
    let nf = n as f64;
    Ok(if n == 1 {
        sigma_b2
    } else {
        sigma_b2 * (1.0 + (nf - 1.0) * rho) / nf
    })
}

/// Drift reduction factor RF = √(σ_b²/D_vg) (RRW ratio, eq 28).
///
/// # Errors
/// Either argument not finite and positive.
pub(crate) fn reduction_factor(sigma_b2: f64, d_vg: f64) -> Result<f64, TheoryError> {
    check_positive("sigma_b2", sigma_b2)?;
    check_positive("d_vg", d_vg)?;
    Ok(libm::sqrt(sigma_b2 / d_vg))
}

/// RF of eq (27) with constant ρ: √(N/(1 + (N−1)ρ)).
///
/// # Errors
/// N = 0, ρ outside [`rho_range`].
pub(crate) fn reduction_factor_constant_rho(n: usize, rho: f64) -> Result<f64, TheoryError> {
    reduction_factor(1.0, d_vg_constant_rho(1.0, n, rho)?)
}

/// Reduction factors for unequal gyros, against two references.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub(crate) struct ReductionFactors {
    /// D_vg = 1/(1ᵀQ_b⁻¹1).
    pub(crate) d_vg: f64,
    /// Mean single-gyro RRW variance, trace(Q_b)/N.
    pub(crate) mean_variance: f64,
    /// Best (smallest) single-gyro RRW variance, min_i Q_b,ii.
    pub(crate) best_variance: f64,
    /// √(mean_variance/D_vg): the paper's RF for equal gyros.
    pub(crate) rf_vs_mean: f64,
    /// √(best_variance/D_vg): gain over simply using the best gyro; ≥ 1 always.
    pub(crate) rf_vs_best: f64,
}

/// RF of eq (28) for any SPD Q_b, against the mean and against the best single gyro (the two
/// coincide for equal gyros).
///
/// # Errors
/// As [`d_vg`].
pub(crate) fn reduction_factors(qb: &DMatrix<f64>) -> Result<ReductionFactors, TheoryError> {
    let d = d_vg(qb)?;
    let n = qb.nrows();
    let diag = qb.diagonal();
    let mean_variance = diag.sum() / n as f64;
    let best_variance = diag.min();
    Ok(ReductionFactors {
        d_vg: d,
        mean_variance,
        best_variance,
        rf_vs_mean: libm::sqrt(mean_variance / d),
        rf_vs_best: libm::sqrt(best_variance / d),
    })
}

/// The theory of an array with RRW covariance Q_b, in the paper's units (`gyroarray theory`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ArrayTheory {
    /// Number of gyros N.
    pub gyros: usize,
    /// D_vg = 1/(1ᵀQ_b⁻¹1), the combined gyro's RRW variance, (°/h/√h)².
    pub d_vg_deg2_h3: f64,
    /// √D_vg, the combined gyro's RRW, °/h/√h.
    pub rrw_vg_deg_h_rt_h: f64,
    /// RF against the mean single gyro ([`ReductionFactors::rf_vs_mean`]).
    pub rf: f64,
    /// RF against the best single gyro ([`ReductionFactors::rf_vs_best`]).
    pub rf_vs_best: f64,
    /// The optimal weights c ([`optimal_weights`]).
    pub weights: Vec<f64>,
    /// The lower end of a constant ρ's range ([`rho_range`]); `None` for one gyro.
    pub rho_min: Option<f64>,
    /// Its upper end; `None` for one gyro.
    pub(crate) rho_max: Option<f64>,
}

/// D_vg, RF, the optimal weights and a constant ρ's range of `qb` ((°/s)²/s).
///
/// # Errors
/// As [`d_vg`].
pub fn array_theory(qb: &DMatrix<f64>) -> Result<ArrayTheory, TheoryError> {
    let rf = reduction_factors(qb)?;
    let range = rho_range(qb.nrows());
    let rrw_vg = crate::units::rrw_from_internal(libm::sqrt(rf.d_vg));
    Ok(ArrayTheory {
        gyros: qb.nrows(),
        d_vg_deg2_h3: rrw_vg * rrw_vg,
        rrw_vg_deg_h_rt_h: rrw_vg,
        rf: rf.rf_vs_mean,
        rf_vs_best: rf.rf_vs_best,
        weights: optimal_weights(qb)?.iter().copied().collect(),
        rho_min: Some(range.lower).filter(|v| v.is_finite()),
        rho_max: Some(range.upper).filter(|v| v.is_finite()),
    })
}

/// RF of the plain mean (1/N)Σy_i against the mean single gyro: its drift variance is
/// 1ᵀQ_b1/N², so RF = √((tr Q_b/N) / (1ᵀQ_b1/N²)). For constant ρ it is eq (27)'s
/// √(N/(1 + (N−1)ρ)), since the optimal weights are then 1/N.
///
/// ```
/// use gyroarray::fusion::theory::{constant_rho_matrix, mean_reduction_factor};
/// let q = constant_rho_matrix(1.0, 8, -0.13).unwrap();
/// let rf = mean_reduction_factor(&q);
/// assert!((rf - (8.0f64 / (1.0 - 7.0 * 0.13)).sqrt()).abs() < 1e-9);
/// ```
pub fn mean_reduction_factor(qb: &DMatrix<f64>) -> f64 {
    let n = qb.nrows() as f64;
    libm::sqrt((qb.trace() / n) / (qb.sum() / (n * n)))
}

/// Optimal (minimum drift variance) linear combination c = Q_b⁻¹1/(1ᵀQ_b⁻¹1): Σc_i = 1 and
/// cᵀQ_bc = D_vg (Vaccaro & Zaki 2017).
///
/// # Errors
/// As [`d_vg`].
pub(crate) fn optimal_weights(qb: &DMatrix<f64>) -> Result<DVector<f64>, TheoryError> {
    let y = qb_inv_ones(qb)?;
    let s = y.sum();
    Ok(y / s)
}

/// DC gain G(1) of the steady-state fusion filter from a common input ω to ω̂:
/// G(1) = q_ω/(q_ω + D_vg). It tends to 1 as q_ω → ∞ but is below 1: with the biases and
/// ω all random walks, the filter assigns the fraction D_vg/(q_ω + D_vg) of a common step
/// to the common bias (for the paper's 200 Hz array, 1 − G(1) ≈ 1.6e-7).
///
/// Proof. At z = 1 the N×N form of `freq` gives G(1) = k_ω(HK_s)⁻¹1, and HK_s = K_ss,
/// k_ω = K_c in the coordinates of `kf::steady` (s = HX, c = ω), where K_ss = X(X+R_d)⁻¹ and
/// K_c = q_ωT1ᵀX⁻¹ with X the steady predicted covariance of s. So
/// k_ω(HK_s)⁻¹ = q_ωT1ᵀX⁻¹(X+R_d)X⁻¹. The DARE of s, X = X − X(X+R_d)⁻¹X + Q_s, says
/// X(X+R_d)⁻¹X = Q_s, i.e. X⁻¹(X+R_d)X⁻¹ = Q_s⁻¹, with Q_s = (Q_b + q_ω11ᵀ)T. Hence
/// G(1) = q_ω1ᵀ(Q_b + q_ω11ᵀ)⁻¹1, and Sherman–Morrison with a = 1ᵀQ_b⁻¹1 = 1/D_vg gives
/// 1ᵀ(Q_b + q_ω11ᵀ)⁻¹1 = a/(1 + q_ωa), so G(1) = q_ωa/(1 + q_ωa) = q_ω/(q_ω + D_vg). ∎
/// A noise-free constant input is therefore reproduced exactly only if the filter starts at
/// the true rate (x̂₀ = [0; ω]); from x̂₀ = 0 it settles at G(1)·ω (tested in `kf`).
///
/// # Errors
/// As [`d_vg`], and q_ω not finite and positive.
pub(crate) fn kalman_dc_gain(qb: &DMatrix<f64>, q_omega: f64) -> Result<f64, TheoryError> {
    check_positive("q_omega", q_omega)?;
    let d = d_vg(qb)?;
    Ok(q_omega / (q_omega + d))
}

/// Zero-frequency weights of the steady-state filter on each gyro's bias:
/// g = K_ω(HK_s)⁻¹ = q_ω(Q_b + q_ω11ᵀ)⁻¹1 = G(1)·c, i.e. the optimal weights scaled by the
/// DC gain. Its drift variance is gᵀQ_bg = G(1)²D_vg → D_vg as q_ω → ∞.
///
/// # Errors
/// As [`kalman_dc_gain`].
pub(crate) fn kalman_dc_weights(
    qb: &DMatrix<f64>,
    q_omega: f64,
) -> Result<DVector<f64>, TheoryError> {
    Ok(optimal_weights(qb)? * kalman_dc_gain(qb, q_omega)?)
}

/// One curve of Figure 4: RF against N for a constant ρ.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct RfCurve {
    /// The constant correlation.
    pub rho: f64,
    /// (N, RF) for N = 1 … the last N ≤ n_max where eq (26) is positive definite.
    pub points: Vec<(usize, f64)>,
}

/// Figure 4: RF = √(N/(1+(N−1)ρ)) for N = 1 … `n_max`, one curve per ρ, each stopping at
/// the last N with −1/(N−1) < ρ (e.g. N = 10 for ρ = −0.1).
///
/// # Errors
/// A ρ that is not finite or ≥ 1.
pub(crate) fn figure4_curves(rhos: &[f64], n_max: usize) -> Result<Vec<RfCurve>, TheoryError> {
    rhos.iter()
        .map(|&rho| {
            if !rho.is_finite() || rho >= 1.0 {
                return Err(TheoryError::RhoOutOfRange {
                    rho,
                    n: 2,
                    lower: -1.0,
                });
            }
            let points = (1..=n_max)
                .map_while(|n| reduction_factor_constant_rho(n, rho).ok().map(|rf| (n, rf)))
                .collect();
            Ok(RfCurve { rho, points })
        })
        .collect()
}

/// Constant ρ that makes N gyros as good as M uncorrelated ones (same D_vg): from eq (27),
/// (1 + (N−1)ρ)/N = 1/M, so ρ = (N/M − 1)/(N − 1). Needs N ≥ 2 and M > 1 (M = 1 would need
/// ρ = 1, a singular matrix); M > N gives a negative ρ, always above −1/(N−1).
///
/// ```
/// // 4 gyros with ρ = −1/6 are as good as 8 uncorrelated ones.
/// let rho = gyroarray::fusion::theory::rho_for_equivalent_uncorrelated(4, 8.0).unwrap();
/// assert!((rho + 1.0 / 6.0).abs() < 1e-15);
/// ```
///
/// # Errors
/// [`TheoryError::NoEquivalentRho`].
pub fn rho_for_equivalent_uncorrelated(n: usize, m: f64) -> Result<f64, TheoryError> {
    if n < 2 || !(m.is_finite() && m > 1.0) {
        return Err(TheoryError::NoEquivalentRho { n, m });
    }
    let rho = equivalent_rho_formula(n, m);
    // A very large M puts ρ on the bound −1/(N−1) in floating point: no matrix there.
    if !rho_range(n).contains(rho) {
        return Err(TheoryError::NoEquivalentRho { n, m });
    }
    Ok(rho)
}

/// ρ = (N/M − 1)/(N − 1), whether or not it is a correlation.
fn equivalent_rho_formula(n: usize, m: f64) -> f64 {
    let nf = n as f64;
    (nf / m - 1.0) / (nf - 1.0)
}

/// Why no constant ρ makes `n` gyros as good as `m` uncorrelated ones, in words.
fn no_equivalent_rho_reason(n: usize, m: f64) -> String {
    use crate::format::number;
    if n < 2 {
        let who = if n == 1 { "one gyro" } else { "no gyros" };
        return format!("with {who} there is no correlation to choose; ρ needs N ≥ 2 gyros");
    }
    if !m.is_finite() || m <= 0.0 {
        return format!("M = {m}: the number of uncorrelated gyros must be a positive number");
    }
    let rho = equivalent_rho_formula(n, m);
    let lower = -1.0 / (n as f64 - 1.0);
    if m < 1.0 {
        format!(
            "{n} gyros with any correlation below 1 are worth more than one gyro \
             (M = N/(1 + (N−1)ρ) > 1); M = {m} would need ρ = {}, and a correlation cannot exceed 1",
            number(rho, 4)
        )
    } else if m == 1.0 {
        format!(
            "M = 1 needs ρ = 1: {n} copies of one gyro, whose correlation matrix is singular \
             (ρ must stay below 1)"
        )
    } else {
        format!(
            "M = {m:e} puts ρ on the limit −1/(N−1) = {}, where the correlation matrix of {n} \
             gyros stops being positive definite",
            number(lower, 4)
        )
    }
}

/// The inverse: how many uncorrelated gyros N gyros with constant ρ are worth,
/// M = N/(1 + (N−1)ρ) = RF² (eq 27).
///
/// # Errors
/// N = 0, ρ outside [`rho_range`].
#[cfg(test)]
pub(crate) fn equivalent_uncorrelated_count(n: usize, rho: f64) -> Result<f64, TheoryError> {
    Ok(1.0 / d_vg_constant_rho(1.0, n, rho)?)
}

#[cfg(test)]
mod tests;
