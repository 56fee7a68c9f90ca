//! Standard errors of the Allan-covariance estimates, analytic.
//!
//! Each Allan covariance AC_ij(τ_a) is a mean of products of Allan differences, (1/2n)Σ_k
//! D^i_k D^j_k. For Gaussian noise, Isserlis' theorem and Parseval give, for records much
//! longer than τ,
//!
//! Cov(AC_ij(a), AC_kl(b)) = 8/(π·max(n_a, n_b)) ∫₀^{π/2} g_a g_b (P_ik P_jl + P_il P_jk) dx,
//!
//! with g the Allan filter and P_ij = R_ij p_ARW + Q_ij p_RRW the model's cross-spectra in
//! the normalization of [`crate::analysis::identify`]'s integrals (there, (4/π)∫ g p = the
//! source's Allan variance; for one channel and white noise at m = 1 the formula gives
//! Var(σ̂²)/σ⁴ = 3/n, the exact value for large n). The integrals ∫ g_a g_b p_s p_t come
//! from the fit plan. Each fitted Q_ij = Σ_a ℓ_ij(a) AC_ij(a) is linear in the curve (the
//! weights of the least-squares fit taken as fixed), so Cov(Q̂_ij, Q̂_kl) = ℓ_ijᵀ C ℓ_kl,
//! and ρ_ij = Q_ij/√(Q_ii Q_jj) gets its error by the delta method. The fitted R_ij are linear
//! in the curve alike (their own operator rows), so Cov(R̂_ij, R̂_kl) follows the same way: the
//! white-noise covariance's errors, which the theory's ARW reduction factor carries. The model
//! in P is the estimate itself (R̂, Q̂): a plug-in, like the identify fit's weights.

use core::f64::consts::PI;

use nalgebra::{DMatrix, DVector, Matrix2};

use crate::analysis::identify::spectral::{product_index, Acc, SOURCE_ARW, SOURCE_RRW};

/// The fitted matrices and what their errors need.
pub(super) struct Fitted<'a> {
    /// R̂, the white-noise covariance ((°/√s)²).
    pub(crate) r: &'a [Vec<f64>],
    /// Q̂, the RRW covariance ((°/s)²/s).
    pub(crate) q: &'a [Vec<f64>],
    /// The Q-row of each pair's least-squares operator over the τ points, `ell[i][j]` for
    /// j ≤ i.
    pub(crate) ell: &'a [Vec<Vec<f64>>],
    /// The R-row of each pair's operator, likewise (R̂_ij = Σ_a ell_r(a) AC_ij(a)).
    pub(crate) ell_r: &'a [Vec<Vec<f64>>],
    /// Products averaged at each τ point.
    pub(crate) n_terms: &'a [usize],
    /// ∫ g_a g_b p_s p_t for every pair of τ points (row-major, the fit plan's).
    pub(crate) integrals: &'a [Acc],
}

impl Fitted<'_> {
    fn points(&self) -> usize {
        self.n_terms.len()
    }

    fn ell(&self, i: usize, j: usize) -> &[f64] {
        &self.ell[i.max(j)][i.min(j)]
    }

    fn ell_r(&self, i: usize, j: usize) -> &[f64] {
        &self.ell_r[i.max(j)][i.min(j)]
    }

    fn coef(&self, source: usize, x: usize, y: usize) -> f64 {
        if source == SOURCE_ARW {
            self.r[x][y]
        } else {
            self.q[x][y]
        }
    }

    /// ∫ g_a g_b P_{x1 y1} P_{x2 y2} dx.
    fn spectral(
        &self,
        a: usize,
        b: usize,
        (x1, y1): (usize, usize),
        (x2, y2): (usize, usize),
    ) -> f64 {
        let j = &self.integrals[a * self.points() + b];
        let mut v = 0.0;
        for s in [SOURCE_ARW, SOURCE_RRW] {
            for t in [SOURCE_ARW, SOURCE_RRW] {
                v += self.coef(s, x1, y1) * self.coef(t, x2, y2) * j[product_index(s, t)];
            }
        }
        v
    }

    /// Cov(AC_ij(a), AC_kl(b)).
    fn cov_ac(&self, (i, j): (usize, usize), (k, l): (usize, usize), a: usize, b: usize) -> f64 {
        let n = self.n_terms[a].max(self.n_terms[b]) as f64;
        8.0 / (PI * n) * (self.spectral(a, b, (i, k), (j, l)) + self.spectral(a, b, (i, l), (j, k)))
    }

    /// Cov(Q̂_ij, Q̂_kl).
    pub(super) fn cov_q(&self, ij: (usize, usize), kl: (usize, usize)) -> f64 {
        self.cov_linear(self.ell(ij.0, ij.1), self.ell(kl.0, kl.1), ij, kl)
    }

    /// Cov(R̂_ij, R̂_kl).
    pub(super) fn cov_r(&self, ij: (usize, usize), kl: (usize, usize)) -> f64 {
        self.cov_linear(self.ell_r(ij.0, ij.1), self.ell_r(kl.0, kl.1), ij, kl)
    }

    /// Cov(Σ_a la(a) AC_ij(a), Σ_b lb(b) AC_kl(b)).
    fn cov_linear(&self, la: &[f64], lb: &[f64], ij: (usize, usize), kl: (usize, usize)) -> f64 {
        let mut v = 0.0;
        for (a, wa) in la.iter().enumerate() {
            for (b, wb) in lb.iter().enumerate() {
                v += wa * wb * self.cov_ac(ij, kl, a, b);
            }
        }
        v
    }

    /// Generalized least squares of AC_ij(τ) = R_ij/τ + Q_ij τ/3 over the curve `ac` (at
    /// `tau`), with the covariance of the curve's points from the current model: returns
    /// (R_ij, Q_ij) and the Q- and R-rows of the fit's operator. `None` if that covariance is
    /// not positive definite even with a small ridge.
    pub(super) fn gls(
        &self,
        (i, j): (usize, usize),
        tau: &[f64],
        ac: &[f64],
    ) -> Option<(f64, f64, Vec<f64>, Vec<f64>)> {
        let k = tau.len();
        let base = DMatrix::from_fn(k, k, |a, b| self.cov_ac((i, j), (i, j), a, b));
        let scale = base.diagonal().max();
        if !(scale > 0.0 && scale.is_finite()) {
            return None;
        }
        let mut ridge = 0.0;
        let chol = loop {
            let mut c = base.clone();
            for a in 0..k {
                c[(a, a)] += ridge * base[(a, a)];
            }
            if let Some(ch) = c.cholesky() {
                break ch;
            }
            ridge = if ridge == 0.0 { 1e-10 } else { ridge * 10.0 };
            if ridge > 1e-2 {
                return None;
            }
        };
        let x = DMatrix::from_fn(
            k,
            2,
            |a, c| if c == 0 { 1.0 / tau[a] } else { tau[a] / 3.0 },
        );
        let cx = chol.solve(&x); // C⁻¹X
        let m = (x.transpose() * &cx).try_inverse()?;
        let m = Matrix2::new(m[(0, 0)], m[(0, 1)], m[(1, 0)], m[(1, 1)]);
        let y = DVector::from_column_slice(ac);
        let beta = m * (cx.transpose() * &y).fixed_rows::<2>(0);
        // Q̂ = e₂ᵀ M XᵀC⁻¹ ac, so its operator row is (C⁻¹X M e₂)ᵀ; R̂'s is (C⁻¹X M e₁)ᵀ.
        let ell = &cx * m.column(1);
        let ell_r = &cx * m.column(0);
        Some((
            beta[0],
            beta[1],
            ell.iter().copied().collect(),
            ell_r.iter().copied().collect(),
        ))
    }

    /// se(ρ̂_ij), ρ = Q_ij/√(Q_ii Q_jj), by the delta method over (Q_ij, Q_ii, Q_jj).
    pub(super) fn rho_std_err(&self, i: usize, j: usize) -> f64 {
        if i == j {
            return 0.0;
        }
        let (qij, qii, qjj) = (self.q[i][j], self.q[i][i], self.q[j][j]);
        let rho = qij / libm::sqrt(qii * qjj);
        let g = [
            1.0 / libm::sqrt(qii * qjj),
            -0.5 * rho / qii,
            -0.5 * rho / qjj,
        ];
        let idx = [(i, j), (i, i), (j, j)];
        let mut v = 0.0;
        for (x, gx) in idx.iter().zip(g) {
            for (y, gy) in idx.iter().zip(g) {
                v += gx * gy * self.cov_q(*x, *y);
            }
        }
        libm::sqrt(v.max(0.0))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::identify::FitPlan;

    /// One channel of white noise at m = 1: Var(σ̂²) = 3σ⁴/n for large n (first differences
    /// of white noise, lag-1 correlation −½), the formula's anchor.
    #[test]
    fn white_noise_at_m1_has_the_exact_large_sample_variance() {
        let tau0 = 0.1;
        let plan = FitPlan::new(&[1], tau0);
        let sigma2 = 2.5; // rate variance per sample, (°/s)²
        let r = [vec![sigma2 * tau0]]; // N² = σ²τ₀
        let q = [vec![0.0]];
        let ell = [vec![vec![1.0]]];
        let n = 100_000;
        let f = Fitted {
            r: &r,
            q: &q,
            ell: &ell,
            ell_r: &ell,
            n_terms: &[n],
            integrals: plan.integrals(),
        };
        let var = f.cov_q((0, 0), (0, 0));
        let want = 3.0 * sigma2 * sigma2 / n as f64;
        assert!((var / want - 1.0).abs() < 1e-3, "{var} vs {want}");
    }
}
