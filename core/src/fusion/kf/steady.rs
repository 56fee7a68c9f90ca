//! Steady-state gain K_s of the fusion filter (Section 2: "an optimal estimate of input rate
//! signal ω could be achieved by using a steady-state gain K_S").
//!
//! Two solvers:
//! - [`FusionFilter::steady_state`] iterates eqs (7)–(9) from P₀ until K stops changing, as the
//!   paper does off-line (its Figure 2), and can keep traces of P_k and K_k.
//! - [`FusionFilter::steady_gain_doubling`] removes the unobservable common mode and solves
//!   the remaining Riccati equation by doubling (derivation on the function): the same K_s
//!   (tests) in ~20 matrix steps instead of up to 10⁶ iterations.
#![allow(non_snake_case)]

use super::{FusionFilter, KfError};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Options of the iterated solver.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SteadyStateOptions {
    /// Stop when max_ij |K_k − K_(k−1)| ≤ `tolerance` · max_ij |K_k| (default 1e-12).
    ///
    /// This is a max-norm criterion: entries much smaller than the largest (the slow
    /// bias-difference gains, down to 1e-6 of max|K| for the paper's 200 Hz array with a
    /// small RRW) can still be far from converged when it stops (1e-2 relative for
    /// RRW 6 °/h/√h); prefer [`SteadyStateMethod::Doubling`] when they matter.
    pub(crate) tolerance: f64,
    /// Iteration cap; reaching it is an error [`KfError::NotConverged`] (default 10⁶).
    pub(crate) max_iterations: usize,
    /// Keep P_k and K_k of the first `trace_len` iterations (default 0: none). Memory is
    /// `trace_len` · ((N+1)² + (N+1)N) f64s.
    pub(crate) trace_len: usize,
}

impl Default for SteadyStateOptions {
    fn default() -> Self {
        Self {
            tolerance: 1e-12,
            max_iterations: 1_000_000,
            trace_len: 0,
        }
    }
}

/// How to obtain K_s.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum SteadyStateMethod {
    /// Iterate eqs (7)–(9) ([`FusionFilter::steady_state`]).
    Iterate(SteadyStateOptions),
    /// Unobservable mode removed, doubling on the rest ([`FusionFilter::steady_gain_doubling`]).
    Doubling,
}

/// Result of the iterated solver.
#[derive(Debug, Clone, PartialEq)]
pub struct SteadyState {
    /// Steady-state gain K_s, (N+1)×N; row N is the ω-row.
    pub(crate) gain: DMatrix<f64>,
    /// Number of passes of eqs (7)–(9) done.
    pub(crate) iterations: usize,
    /// Final max_ij |K_k − K_(k−1)| / max_ij |K_k|.
    pub(crate) relative_change: f64,
    /// Estimated remaining relative error of `gain`, c·r/(1 − r) with c the final relative
    /// change and r the ratio of the last two changes (geometric convergence); NaN when the
    /// ratio is not in (0, 1).
    pub(crate) error_estimate: f64,
    /// Updated covariance P_k at the last iteration. Grows linearly along the unobservable
    /// common mode [1 … 1, −1]: expected.
    pub(crate) covariance: DMatrix<f64>,
    /// P_k for k = 1 … min(iterations, trace_len) (Figure 2a).
    pub(crate) p_trace: Vec<DMatrix<f64>>,
    /// K_k for k = 1 … min(iterations, trace_len) (Figure 2b).
    pub(crate) k_trace: Vec<DMatrix<f64>>,
}

fn max_abs_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    a.iter()
        .zip(b.iter())
        .fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

impl FusionFilter {
    /// Steady-state gain by iterating eqs (7)–(9) from P₀ (see [`SteadyStateOptions`] for the
    /// stopping rule: the max-norm change of K relative to the max-norm of K).
    ///
    /// P is not checked for boundedness: it grows linearly along the unobservable common
    /// mode while K converges (paper, Figure 2).
    ///
    /// # Errors
    /// [`KfError::BadOption`] for a tolerance not in (0, 1) or zero `max_iterations`;
    /// [`KfError::NotConverged`] at the cap; [`KfError::InnovationNotPositiveDefinite`].
    pub(crate) fn steady_state(&self, opts: &SteadyStateOptions) -> Result<SteadyState, KfError> {
        if !(opts.tolerance > 0.0 && opts.tolerance < 1.0) {
            return Err(KfError::BadOption {
                field: "tolerance",
                value: opts.tolerance,
                allowed: "a number in (0, 1)",
            });
        }
        if opts.max_iterations == 0 {
            return Err(KfError::BadOption {
                field: "max_iterations",
                value: 0.0,
                allowed: "at least 1",
            });
        }
        let mut P = self.P0.clone();
        let mut K_prev: Option<DMatrix<f64>> = None;
        let (mut change, mut prev_change) = (f64::INFINITY, f64::NAN);
        let (mut p_trace, mut k_trace) = (Vec::new(), Vec::new());
        for it in 1..=opts.max_iterations {
            let step = self.covariance_step(&P, it)?;
            if it <= opts.trace_len {
                p_trace.push(step.P.clone());
                k_trace.push(step.K.clone());
            }
            if let Some(Kp) = &K_prev {
                let scale = step.K.amax();
                change = if scale > 0.0 {
                    max_abs_diff(&step.K, Kp) / scale
                } else {
                    0.0
                };
                if change <= opts.tolerance {
                    let r = change / prev_change;
                    let error_estimate = if r > 0.0 && r < 1.0 {
                        change * r / (1.0 - r)
                    } else {
                        f64::NAN
                    };
                    return Ok(SteadyState {
                        gain: step.K,
                        iterations: it,
                        relative_change: change,
                        error_estimate,
                        covariance: step.P,
                        p_trace,
                        k_trace,
                    });
                }
                prev_change = change;
            }
            K_prev = Some(step.K);
            P = step.P;
        }
        Err(KfError::NotConverged {
            iterations: opts.max_iterations,
            relative_change: change,
            tolerance: opts.tolerance,
        })
    }

    /// Steady-state gain K_s by removing the unobservable mode and solving the rest by
    /// doubling: the limit of eqs (7)–(9) from any P₀ ⪰ 0, in O(log(iterations)) steps and
    /// accurate to rounding (max-norm ~1e-16, smallest entries ~1e-10 relative against an
    /// 80-digit reference, where the iterated solver's small entries can be off by 1e-2).
    ///
    /// 1. Coordinates s = H X = b + ω1 (the noise-free gyro outputs) and c = ω, so
    ///    X = [s − c1; c]. Then Z = s + v, s_(k+1) = s_k + H w_k with
    ///    Q_s = H Q_d Hᵀ = (Q_b + q_ω11ᵀ)T, and c is unobservable (it enters neither Z nor s).
    /// 2. Rotate t = O s with the Householder O taking 1/√N to e_N: the first N−1 entries
    ///    are differential modes (bias only), the last is the scaled mean. Then
    ///    Q_t = O Q_b O T + q_ωTN e_Ne_Nᵀ and R_t = O R_d O. Adding q_ω only to the (N,N)
    ///    entry keeps Q_b's digits (forming Q_b + q_ω11ᵀ directly loses log10(q_ω/Q_b) ≈ 6
    ///    of them, which cost 1e-10 in K for the paper's Table 1 setting).
    /// 3. The t-subsystem (Φ = I, H = I) has the DARE X = X − X(X + R_t)⁻¹X + Q_t for its
    ///    predicted covariance, solved by the structure-preserving doubling algorithm
    ///    (Chu, Fan & Lin 2005) with A₀ = I, G₀ = R_t⁻¹, H₀ = Q_t: W = I + G_jH_j,
    ///    A_(j+1) = A_jW⁻¹A_j, G_(j+1) = G_j + A_jW⁻¹G_jA_jᵀ, H_(j+1) = H_j + A_jᵀH_jW⁻¹A_j.
    ///    H_j is the Riccati iterate after 2^j steps and A_j the closed-loop matrix to the
    ///    power 2^j; it stops once max|A_j| ≤ 1e-9 (remaining correction O(1e-18)) or after
    ///    64 doublings (error).
    /// 4. K_t = X(X + R_t)⁻¹ (Cholesky of S = X + R_t ⪰ R_t) and K_ss = O K_t O.
    /// 5. The gain of c: the cross covariance cov(c, s) obeys p⁻ = p + q_ωT1ᵀ,
    ///    p = p⁻S⁻¹R_d, K_c = p⁻S⁻¹, whose fixed point is K_c = q_ωT1ᵀX_s⁻¹. With
    ///    X_s⁻¹ = Q_s⁻¹X_s(X_s + R_d)⁻¹ (from the DARE) and Sherman–Morrison on Q_s this is
    ///    K_c = G(1)·cᵀK_ss, with c = Q_b⁻¹1/(1ᵀQ_b⁻¹1) the optimal weights and
    ///    G(1) = q_ω/(q_ω + D_vg) the DC gain (`theory`). No ill-conditioned X_s⁻¹ is formed.
    /// 6. Back in X coordinates: K_s = [K_ss − 1K_c; K_c] ((N+1)×N).
    ///
    /// The growing variance of c never enters the gain, which is why P diverges along the
    /// common mode while K converges. A closed form through the eigenvalues of L⁻¹Q_sL⁻ᵀ
    /// (R_d = LLᵀ), which decouples the DARE into scalar x² = λ(x + 1), was tried and
    /// dropped: with q_ω ≫ Q_b its small eigenvalues carry absolute errors ε·λ_max.
    ///
    /// # Errors
    /// [`KfError::NotPositiveDefinite`] if a factorisation fails; [`KfError::NotConverged`]
    /// after 64 doublings.
    pub(crate) fn steady_gain_doubling(&self) -> Result<DMatrix<f64>, KfError> {
        let n = self.n_gyros();
        let T = self.period_s;
        let O = householder_to_last(n);
        let Qt = {
            let mut m = &O * (&self.qb * T) * &O;
            m[(n - 1, n - 1)] += self.q_omega * T * n as f64;
            (&m + m.transpose()) * 0.5
        };
        let Rt = {
            let m = &O * &self.Rd * &O;
            (&m + m.transpose()) * 0.5
        };
        let Xt = doubling(&Rt, Qt)?;
        let S = (&Xt + &Rt)
            .cholesky()
            .ok_or(KfError::NotPositiveDefinite { field: "X + R_d" })?;
        let Kss = &O * S.solve(&Xt).transpose() * &O;
        let qb_chol = self
            .qb
            .clone()
            .cholesky()
            .ok_or(KfError::NotPositiveDefinite { field: "qb" })?;
        let y = qb_chol.solve(&DVector::from_element(n, 1.0));
        let a = y.sum();
        // K_c = G(1)·cᵀK_ss with G(1)·c = q_ω y/(1 + q_ω a).
        let gc = y * (self.q_omega / (1.0 + self.q_omega * a));
        let Kc = Kss.tr_mul(&gc);
        let mut K = DMatrix::zeros(n + 1, n);
        for j in 0..n {
            for i in 0..n {
                K[(i, j)] = Kss[(i, j)] - Kc[j];
            }
            K[(n, j)] = Kc[j];
        }
        Ok(K)
    }

    /// K_s by the chosen method.
    ///
    /// # Errors
    /// As [`FusionFilter::steady_state`] or [`FusionFilter::steady_gain_doubling`].
    pub(crate) fn steady_gain(&self, method: SteadyStateMethod) -> Result<DMatrix<f64>, KfError> {
        match method {
            SteadyStateMethod::Iterate(opts) => Ok(self.steady_state(&opts)?.gain),
            SteadyStateMethod::Doubling => self.steady_gain_doubling(),
        }
    }
}

/// Orthogonal symmetric Householder matrix O with O·1/√N = e_N (the last unit vector), so
/// t = O s holds the N−1 differential modes first and the scaled mean 1ᵀs/√N last.
fn householder_to_last(n: usize) -> DMatrix<f64> {
    if n == 1 {
        return DMatrix::identity(1, 1);
    }
    let mut w = DVector::from_element(n, 1.0 / libm::sqrt(n as f64));
    w[n - 1] -= 1.0;
    let ww = w.norm_squared();
    DMatrix::identity(n, n) - (&w * w.transpose()) * (2.0 / ww)
}

/// Structure-preserving doubling for X = X − X(X + R)⁻¹X + Q (Φ = I, H = I).
fn doubling(R: &DMatrix<f64>, Q: DMatrix<f64>) -> Result<DMatrix<f64>, KfError> {
    let n = R.nrows();
    let I = DMatrix::<f64>::identity(n, n);
    let r_chol = R
        .clone()
        .cholesky()
        .ok_or(KfError::NotPositiveDefinite { field: "r" })?;
    let (mut A, mut G, mut Hj) = (I.clone(), r_chol.inverse(), Q);
    let singular = KfError::NotPositiveDefinite {
        field: "I + G·H (doubling)",
    };
    for _ in 0..MAX_DOUBLINGS {
        let W = (&I + &G * &Hj).lu();
        let WiA = W.solve(&A).ok_or(singular.clone())?;
        let WiG = W.solve(&G).ok_or(singular.clone())?;
        let H_next = &Hj + A.transpose() * &Hj * &WiA;
        let G_next = &G + &A * WiG * A.transpose();
        A = &A * WiA;
        Hj = (&H_next + H_next.transpose()) * 0.5;
        G = (&G_next + G_next.transpose()) * 0.5;
        if A.amax() <= DOUBLING_TOL {
            return Ok(Hj);
        }
    }
    Err(KfError::NotConverged {
        iterations: MAX_DOUBLINGS,
        relative_change: A.amax(),
        tolerance: DOUBLING_TOL,
    })
}

/// Doubling stops once max|A_j| ≤ this (the remaining correction is O(this²)).
const DOUBLING_TOL: f64 = 1e-9;
/// Doublings allowed (2⁶⁴ Riccati steps).
const MAX_DOUBLINGS: usize = 64;
