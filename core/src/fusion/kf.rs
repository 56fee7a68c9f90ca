//! Fusion filter of the gyroscope array: the discrete Kalman filter of eqs (3)–(10).
//!
//! State X = [b_1 … b_N, ω]ᵀ (eq 4): N gyro biases (rate random walks driven by the RRW
//! noise w_b, eq 2) and the true rate ω, itself modelled as a random walk (eq 3). All are
//! random walks, so the transition matrix is Φ = I_(N+1); the measurement is
//! Z = H X + v with H = [I_N | 1_N] (eq 2). With sample period T the discrete noise
//! covariances are Q_d = blkdiag(Q_b·T, q_ω·T) and R_d = R/T (docs/model.md §3).
//!
//! Units are internal (docs/model.md §1): rates in °/s, Q_b in (°/s)²/s, R in °²/s,
//! q_ω in (°/s)²/s, T in s.
//!
//! The common mode u = [1 … 1, −1]ᵀ satisfies H u = 0: it is unobservable, so the
//! covariance P grows without bound along it (linearly, the paper's Figure 2) while the gain
//! K converges to K_s. That growth is expected and is never reported as divergence.
//!
//! Submodules: [`steady`] (steady-state gain K_s, iterated and by doubling) and the record
//! runs (eq 10) in `run`.
#![allow(non_snake_case)]

use crate::record::Record;
use nalgebra::{DMatrix, DVector};

mod run;
pub mod steady;
#[cfg(test)]
mod tests;
#[cfg(test)]
pub(crate) mod testutil;

pub use steady::{SteadyState, SteadyStateMethod, SteadyStateOptions};

/// Relative tolerance for the symmetry check of the input matrices:
/// |a_ij − a_ji| ≤ `SYMMETRY_TOL` · max(|a_ij|, |a_ji|).
pub(crate) const SYMMETRY_TOL: f64 = 1e-12;

/// Errors of the fusion filter. Each message names the offending field and what is allowed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KfError {
    /// `qb` has no rows: at least one gyro is needed.
    #[error("qb is empty: the array needs at least one gyro (N ≥ 1)")]
    EmptyArray,
    /// A matrix that must be square is not.
    #[error("{field} is {rows}×{cols}: it must be square")]
    NotSquare {
        /// The matrix (`qb`, `r`, `P0`).
        field: &'static str,
        /// Its rows.
        rows: usize,
        /// Its columns.
        cols: usize,
    },
    /// A matrix or vector has the wrong size for the number of gyros.
    #[error("{field} is {found}: it must be {expected}")]
    SizeMismatch {
        /// The matrix or vector.
        field: &'static str,
        /// The size it must have, in words (`4×4`, `of length 5 (N+1)`).
        expected: String,
        /// The size it has, in the same words.
        found: String,
    },
    /// A matrix entry is NaN or infinite.
    #[error("{field}[{row},{col}] is not finite: all entries must be finite")]
    NonFiniteEntry {
        /// The matrix.
        field: &'static str,
        /// Row (0-based).
        row: usize,
        /// Column (0-based).
        col: usize,
    },
    /// A scalar is NaN, infinite, zero or negative.
    #[error("{field} = {value}: it must be finite and > 0")]
    NotPositive {
        /// The scalar (`q_omega`, `period_s`).
        field: &'static str,
        /// The value given.
        value: f64,
    },
    /// A covariance matrix is not symmetric (to [`SYMMETRY_TOL`]).
    #[error(
        "{field} is not symmetric at [{row},{col}]: a covariance must equal its \
         transpose (relative tolerance {SYMMETRY_TOL:e})"
    )]
    NotSymmetric {
        /// The matrix.
        field: &'static str,
        /// Row of the first asymmetric entry (0-based).
        row: usize,
        /// Its column (0-based).
        col: usize,
    },
    /// Cholesky factorisation failed: the matrix is not positive definite.
    #[error(
        "{field} is not positive definite (Cholesky factorisation failed): check the \
         noise values and that the correlation matrix is positive definite"
    )]
    NotPositiveDefinite {
        /// The matrix.
        field: &'static str,
    },
    /// The initial covariance P₀ has a negative eigenvalue.
    #[error("{field} has eigenvalue {min_eigenvalue:e}: it must be positive semidefinite")]
    NotPositiveSemidefinite {
        /// The matrix.
        field: &'static str,
        /// Its smallest eigenvalue.
        min_eigenvalue: f64,
    },
    /// The innovation covariance S = H P⁻ Hᵀ + R_d (eq 8) failed its Cholesky factorisation.
    #[error(
        "innovation covariance S = H P⁻ Hᵀ + R_d (eq 8) is not positive definite at \
         iteration {iteration} (Cholesky failed): R or the covariance P is ill-conditioned"
    )]
    InnovationNotPositiveDefinite {
        /// The covariance step at which it failed.
        iteration: usize,
    },
    /// The iterated steady-state solver hit its iteration cap.
    #[error(
        "steady-state gain did not converge in {iterations} iterations (last relative \
         change of K {relative_change:e}, tolerance {tolerance:e}): raise \
         max_iterations or use SteadyStateMethod::Doubling"
    )]
    NotConverged {
        /// Iterations run.
        iterations: usize,
        /// Relative change of K in the last iteration.
        relative_change: f64,
        /// The tolerance it had to reach.
        tolerance: f64,
    },
    /// A solver option is out of range.
    #[error("{field} = {value}: allowed is {allowed}")]
    BadOption {
        /// The option.
        field: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed, in words.
        allowed: &'static str,
    },
    /// A record has a different number of channels than the filter has gyros.
    #[error("record has {found} channels: the filter was built for {expected} gyros")]
    ChannelCount {
        /// Gyros of the filter.
        expected: usize,
        /// Channels of the record.
        found: usize,
    },
}

/// The discrete fusion filter of eqs (3)–(10), built from the array's continuous noise model.
///
/// Not `Deserialize` on purpose: it is only built through [`FusionFilter::new`], which
/// validates its inputs.
#[derive(Debug, Clone, PartialEq)]
pub struct FusionFilter {
    qb: DMatrix<f64>,
    r: DMatrix<f64>,
    q_omega: f64,
    period_s: f64,
    H: DMatrix<f64>,
    Qd: DMatrix<f64>,
    Rd: DMatrix<f64>,
    x0: DVector<f64>,
    P0: DMatrix<f64>,
}

/// One pass of eqs (7)–(9) from P_(k−1).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CovarianceStep {
    /// Predicted covariance P_(k/k−1), eq (7).
    pub P_pred: DMatrix<f64>,
    /// Gain K_k, eq (8), (N+1)×N.
    pub K: DMatrix<f64>,
    /// Updated covariance P_k, eq (9) (Joseph form).
    pub P: DMatrix<f64>,
}

impl FusionFilter {
    /// Builds the filter from the continuous model (eqs 4–6):
    /// `qb` = Q_b (N×N, (°/s)²/s, entries K_i K_j ρ_ij), `r` = R (N×N, °²/s, entries
    /// N_i N_j C^n_ij), `q_omega` = q_ω ((°/s)²/s, eq 3), `period_s` = T (s).
    ///
    /// The initial state is x̂₀ = 0 and P₀ = 0 (the filter trusts the zero start exactly);
    /// use [`FusionFilter::with_initial_state`] for others.
    ///
    /// # Errors
    /// Empty or non-square matrices, mismatched sizes, non-finite entries, asymmetric
    /// matrices, a failed Cholesky factorisation of `qb` or `r`, and `q_omega` or
    /// `period_s` not finite and positive.
    ///
    /// ```
    /// use gyroarray::fusion::kf::FusionFilter;
    /// use nalgebra::DMatrix;
    /// let f = FusionFilter::new(DMatrix::identity(2, 2), DMatrix::identity(2, 2), 1.0, 0.01);
    /// assert!(f.is_ok());
    /// ```
    pub fn new(
        qb: DMatrix<f64>,
        r: DMatrix<f64>,
        q_omega: f64,
        period_s: f64,
    ) -> Result<Self, KfError> {
        let n = qb.nrows();
        if n == 0 {
            return Err(KfError::EmptyArray);
        }
        check_covariance("qb", &qb, n)?;
        check_covariance("r", &r, n)?;
        check_positive("q_omega", q_omega)?;
        check_positive("period_s", period_s)?;
        if qb.clone().cholesky().is_none() {
            return Err(KfError::NotPositiveDefinite { field: "qb" });
        }
        if r.clone().cholesky().is_none() {
            return Err(KfError::NotPositiveDefinite { field: "r" });
        }
        let mut H = DMatrix::zeros(n, n + 1);
        for i in 0..n {
            H[(i, i)] = 1.0;
            H[(i, n)] = 1.0;
        }
        let mut Qd = DMatrix::zeros(n + 1, n + 1);
        Qd.view_mut((0, 0), (n, n)).copy_from(&(&qb * period_s));
        Qd[(n, n)] = q_omega * period_s;
        let Rd = &r / period_s;
        Ok(Self {
            qb,
            r,
            q_omega,
            period_s,
            H,
            Qd,
            Rd,
            x0: DVector::zeros(n + 1),
            P0: DMatrix::zeros(n + 1, n + 1),
        })
    }

    /// Replaces the initial state x̂₀ (length N+1, [b̂; ω̂]) and covariance P₀
    /// ((N+1)×(N+1), symmetric positive semidefinite).
    ///
    /// # Errors
    /// Wrong sizes, non-finite entries, an asymmetric or indefinite `P0`.
    #[cfg(test)]
    pub(crate) fn with_initial_state(
        mut self,
        x0: DVector<f64>,
        P0: DMatrix<f64>,
    ) -> Result<Self, KfError> {
        let m = self.n_gyros() + 1;
        if x0.len() != m {
            return Err(KfError::SizeMismatch {
                field: "x0",
                expected: format!("of length {m} (N+1)"),
                found: format!("of length {}", x0.len()),
            });
        }
        if let Some(i) = x0.iter().position(|v| !v.is_finite()) {
            return Err(KfError::NonFiniteEntry {
                field: "x0",
                row: i,
                col: 0,
            });
        }
        check_covariance("P0", &P0, m)?;
        let scale = P0.amax();
        if scale > 0.0 {
            let min = P0.clone().symmetric_eigenvalues().min();
            if min < -1e-12 * scale {
                return Err(KfError::NotPositiveSemidefinite {
                    field: "P0",
                    min_eigenvalue: min,
                });
            }
        }
        self.x0 = x0;
        self.P0 = P0;
        Ok(self)
    }

    /// Number of gyros N.
    pub(crate) fn n_gyros(&self) -> usize {
        self.qb.nrows()
    }
    /// Continuous RRW covariance Q_b ((°/s)²/s), eq (6).
    pub(crate) fn qb(&self) -> &DMatrix<f64> {
        &self.qb
    }
    /// Continuous ARW covariance R (°²/s), eq (5).
    #[cfg(test)]
    pub(crate) fn r(&self) -> &DMatrix<f64> {
        &self.r
    }
    /// Rate-model noise q_ω ((°/s)²/s), eq (3).
    #[cfg(test)]
    pub(crate) fn q_omega(&self) -> f64 {
        self.q_omega
    }
    /// Sample period T (s).
    pub fn period_s(&self) -> f64 {
        self.period_s
    }
    /// Measurement matrix H = [I_N | 1_N] (eq 2).
    #[cfg(test)]
    pub(crate) fn H(&self) -> &DMatrix<f64> {
        &self.H
    }
    /// Initial state x̂₀.
    #[cfg(test)]
    pub(crate) fn x0(&self) -> &DVector<f64> {
        &self.x0
    }

    /// One pass of eqs (7)–(9) from `P_prev` = P_(k−1) (Φ = I):
    /// P⁻ = P_(k−1) + Q_d (7); K = P⁻Hᵀ(HP⁻Hᵀ + R_d)⁻¹ (8), solved by Cholesky of S;
    /// P_k = (I − KH)P⁻(I − KH)ᵀ + K R_d Kᵀ (9, Joseph form). No symmetrisation is applied.
    ///
    /// `iteration` only labels the error.
    ///
    /// # Panics
    /// If `P_prev` is not (N+1)×(N+1) (an internal contract).
    pub(crate) fn covariance_step(
        &self,
        P_prev: &DMatrix<f64>,
        iteration: usize,
    ) -> Result<CovarianceStep, KfError> {
        let m = self.n_gyros() + 1;
        assert_eq!(
            P_prev.shape(),
            (m, m),
            "covariance_step: P must be (N+1)×(N+1)"
        );
        let P_pred = P_prev + &self.Qd;
        let HP = &self.H * &P_pred;
        let S = &HP * self.H.transpose() + &self.Rd;
        let chol = S
            .cholesky()
            .ok_or(KfError::InnovationNotPositiveDefinite { iteration })?;
        // S Kᵀ = H P⁻ (S and P⁻ symmetric), so K = (S⁻¹ H P⁻)ᵀ.
        let K = chol.solve(&HP).transpose();
        let IKH = DMatrix::identity(m, m) - &K * &self.H;
        let P = &IKH * &P_pred * IKH.transpose() + &K * &self.Rd * K.transpose();
        Ok(CovarianceStep { P_pred, K, P })
    }

    /// Checks that `record` has one channel per gyro of the filter and returns its length
    /// (the record itself was checked when it was built).
    ///
    /// # Errors
    /// [`KfError::ChannelCount`].
    pub(crate) fn check_record(&self, record: &Record) -> Result<usize, KfError> {
        if record.gyros() != self.n_gyros() {
            return Err(KfError::ChannelCount {
                expected: self.n_gyros(),
                found: record.gyros(),
            });
        }
        Ok(record.len())
    }
}

fn check_positive(field: &'static str, value: f64) -> Result<(), KfError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(KfError::NotPositive { field, value })
    }
}

/// Square, `n`×`n`, finite and symmetric to [`SYMMETRY_TOL`].
fn check_covariance(field: &'static str, m: &DMatrix<f64>, n: usize) -> Result<(), KfError> {
    if m.nrows() != m.ncols() {
        return Err(KfError::NotSquare {
            field,
            rows: m.nrows(),
            cols: m.ncols(),
        });
    }
    if m.nrows() != n {
        return Err(KfError::SizeMismatch {
            field,
            expected: format!("{n}×{n}"),
            found: format!("{}×{}", m.nrows(), m.ncols()),
        });
    }
    for j in 0..n {
        for i in 0..n {
            if !m[(i, j)].is_finite() {
                return Err(KfError::NonFiniteEntry {
                    field,
                    row: i,
                    col: j,
                });
            }
        }
    }
    for j in 0..n {
        for i in (j + 1)..n {
            let (a, b) = (m[(i, j)], m[(j, i)]);
            if (a - b).abs() > SYMMETRY_TOL * a.abs().max(b.abs()) {
                return Err(KfError::NotSymmetric {
                    field,
                    row: i,
                    col: j,
                });
            }
        }
    }
    Ok(())
}

/// Checks that `gain` is (N+1)×N and finite.
pub(crate) fn check_gain(gain: &DMatrix<f64>, n: usize) -> Result<(), KfError> {
    if gain.shape() != (n + 1, n) {
        return Err(KfError::SizeMismatch {
            field: "gain",
            expected: format!("{}×{n} ((N+1)×N)", n + 1),
            found: format!("{}×{}", gain.nrows(), gain.ncols()),
        });
    }
    for j in 0..n {
        for i in 0..=n {
            if !gain[(i, j)].is_finite() {
                return Err(KfError::NonFiniteEntry {
                    field: "gain",
                    row: i,
                    col: j,
                });
            }
        }
    }
    Ok(())
}
