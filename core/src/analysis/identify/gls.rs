//! Generalized least squares with non-negative coefficients: the linear algebra of the fit.
//!
//! The data σ̂² with covariance C = L Lᵀ and the design A (one column per term) are whitened,
//! L⁻¹A c ≈ L⁻¹σ̂², and solved on each subset of columns; the best subset whose coefficients are
//! all positive is the non-negative solution.

use nalgebra::{Cholesky, DMatrix, DVector};

/// Columns of the design: Q², N², B², K², R² (the five power-law terms), then the σ² of a
/// first-order Gauss–Markov term, in [`super::Term`] order.
pub(super) const COLUMNS: usize = 6;
/// Index of the Gauss–Markov σ² among the columns.
pub(super) const GM: usize = super::Term::GaussMarkovSigma as usize;
/// The five power-law columns.
pub(super) const POWER_LAW: u32 = 0b01_1111;

/// σ² coefficients, one per column.
pub(super) type Coef = [f64; COLUMNS];

/// Subsets whose scaled design matrix is more ill-conditioned than this are skipped.
const RCOND: f64 = 1e-12;

/// Solution on one subset of columns; coefficients and covariance in σ² units.
#[derive(Debug, Clone)]
pub(super) struct Solution {
    pub(super) coef: Coef,
    pub(super) cov: [[f64; COLUMNS]; COLUMNS],
    /// Generalized χ²: the whitened residuals' sum of squares.
    pub(super) ssr: f64,
    /// Columns with a positive coefficient.
    pub(super) terms: usize,
}

/// The whitened problem L⁻¹A c ≈ L⁻¹σ̂² with LLᵀ the covariance of σ̂².
pub(super) struct System {
    a: DMatrix<f64>,
    b: DVector<f64>,
    /// The lower Cholesky factor used, to whiten other columns (a Jacobian's) the same way.
    l: DMatrix<f64>,
}

impl System {
    /// Whitens `design` and `avar` with covariance D ρ D (D = `sd`, ρ = `rho` or the
    /// identity). A ρ that is numerically not positive definite gets a growing ridge on its
    /// diagonal; past a ridge of 1, ρ is dropped.
    pub(super) fn new(
        design: &DMatrix<f64>,
        avar: &[f64],
        sd: &[f64],
        rho: Option<&DMatrix<f64>>,
    ) -> System {
        let n = avar.len();
        let b = DVector::from_column_slice(avar);
        let base = rho.cloned().unwrap_or_else(|| DMatrix::identity(n, n));
        let mut ridge = 0.0;
        loop {
            let cov = DMatrix::from_fn(n, n, |i, k| {
                let r = base[(i, k)] + if i == k { ridge } else { 0.0 };
                sd[i] * sd[k] * r
            });
            if let Some(l) = Cholesky::new(cov).map(|c| c.l()) {
                if let (Some(aw), Some(bw)) = (
                    l.solve_lower_triangular(design),
                    l.solve_lower_triangular(&b),
                ) {
                    return System { a: aw, b: bw, l };
                }
            }
            ridge = if ridge == 0.0 { 1e-12 } else { ridge * 10.0 };
            if ridge > 1.0 {
                return System::new(design, avar, sd, None);
            }
        }
    }

    /// `column` whitened as the design was.
    pub(super) fn whiten(&self, column: &[f64]) -> Option<DVector<f64>> {
        self.l
            .solve_lower_triangular(&DVector::from_column_slice(column))
    }

    /// The whitened residual σ̂² − A c for coefficients `coef`.
    pub(super) fn residual(&self, coef: &Coef) -> DVector<f64> {
        &self.b - &self.a * DVector::from_column_slice(coef)
    }

    /// The whitened design column `j`.
    pub(super) fn column(&self, j: usize) -> DVector<f64> {
        self.a.column(j).into_owned()
    }
}

/// Least squares of `b` on the columns `a` (column-scaled, SVD): coefficients, their
/// covariance (AᵀA)⁻¹ and the residual sum of squares, or `None` when under-determined or more
/// ill-conditioned than `RCOND`.
pub(super) fn least_squares(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
) -> Option<(DVector<f64>, DMatrix<f64>, f64)> {
    if a.ncols() > a.nrows() {
        return None;
    }
    let mut a = a.clone();
    let norms: Vec<f64> = a.column_iter().map(|c| c.norm()).collect();
    for (j, &d) in norms.iter().enumerate() {
        a.column_mut(j).unscale_mut(d);
    }
    let svd = a.clone().svd(true, true);
    let s = &svd.singular_values;
    if s.min().is_nan() || s.min() <= RCOND * s.max() {
        return None;
    }
    let (u, vt) = (svd.u.as_ref()?, svd.v_t.as_ref()?);
    let inv_s = DVector::from_fn(s.len(), |i, _| 1.0 / s[i]);
    let x = vt.transpose() * (u.transpose() * b).component_mul(&inv_s);
    let v_scaled = vt.transpose() * DMatrix::from_diagonal(&inv_s);
    let cov_x = &v_scaled * v_scaled.transpose();
    let ssr = (b - &a * &x).norm_squared();
    let k = norms.len();
    let coef = DVector::from_fn(k, |j, _| x[j] / norms[j]);
    let cov = DMatrix::from_fn(k, k, |j, l| cov_x[(j, l)] / (norms[j] * norms[l]));
    Some((coef, cov, ssr))
}

/// Unconstrained least squares on the columns of `mask`; `None` if under-determined,
/// ill-conditioned or any coefficient ≤ 0.
fn solve_subset(sys: &System, mask: u32) -> Option<Solution> {
    let cols: Vec<usize> = (0..COLUMNS).filter(|j| mask & (1 << j) != 0).collect();
    let a = sys.a.select_columns(&cols);
    let (x, cov, ssr) = least_squares(&a, &sys.b)?;
    let mut coef = [0.0; COLUMNS];
    for (j, &cj) in cols.iter().enumerate() {
        coef[cj] = x[j];
    }
    let mut sol = Solution {
        coef,
        cov: [[0.0; COLUMNS]; COLUMNS],
        ssr,
        terms: cols.len(),
    };
    for (j, &cj) in cols.iter().enumerate() {
        for (l, &cl) in cols.iter().enumerate() {
            sol.cov[cj][cl] = cov[(j, l)];
        }
    }
    let feasible = cols
        .iter()
        .all(|&c| sol.coef[c] > 0.0 && sol.coef[c].is_finite());
    feasible.then_some(sol)
}

/// Non-negative least squares by enumeration: the NNLS optimum is the unconstrained
/// optimum on its own support, so the best feasible subset of `allowed` is it.
///
/// The subsets are tried largest first, and a subset of one already found feasible is
/// skipped: least squares on fewer columns never leaves a smaller residual, so it cannot be
/// the best. (When every allowed term fits positive, that one solve is the answer.)
pub(super) fn best_subset(sys: &System, allowed: u32) -> Solution {
    let mut best = Solution {
        coef: [0.0; COLUMNS],
        cov: [[0.0; COLUMNS]; COLUMNS],
        ssr: sys.b.norm_squared(),
        terms: 0,
    };
    let mut masks: Vec<u32> = (1..(1u32 << COLUMNS))
        .filter(|m| m & !allowed == 0)
        .collect();
    masks.sort_by_key(|m| std::cmp::Reverse(m.count_ones()));
    let mut feasible: Vec<u32> = Vec::new();
    for mask in masks {
        if feasible.iter().any(|&f| mask & !f == 0) {
            continue;
        }
        if let Some(s) = solve_subset(sys, mask) {
            feasible.push(mask);
            if s.ssr < best.ssr {
                best = s;
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    /// Every feasible subset tried, the smallest residual kept: the enumeration
    /// [`best_subset`] prunes.
    fn exhaustive(sys: &System, allowed: u32) -> Option<Solution> {
        (1..(1u32 << COLUMNS))
            .filter(|m| m & !allowed == 0)
            .filter_map(|m| solve_subset(sys, m))
            .min_by(|a, b| a.ssr.total_cmp(&b.ssr))
    }

    #[test]
    fn the_pruned_enumeration_finds_the_exhaustive_optimum() {
        // Octave τ from 0.1 s, the power-law bases and a Gauss–Markov-like bump; data from
        // random non-negative terms (some zero) with noise, so that the full fit is often
        // infeasible and the optimum sits on a smaller support.
        let mut rng = crate::sim::rng::SimRng::seed_from_u64(5);
        let tau: Vec<f64> = (0..15).map(|k| 0.1 * f64::from(1u32 << k)).collect();
        let design = DMatrix::from_fn(15, COLUMNS, |i, j| match j {
            GM => tau[i] / (1.0 + tau[i] * tau[i] / 100.0),
            _ => super::super::Term::POWER_LAW[j].basis(tau[i]),
        });
        let mut on_smaller_support = 0;
        for case in 0..300 {
            let truth: Vec<f64> = (0..COLUMNS)
                .map(|j| {
                    if (case >> j) & 1 == 1 {
                        libm::exp(StandardNormal.sample(&mut rng))
                    } else {
                        0.0
                    }
                })
                .collect();
            let avar: Vec<f64> = (0..15)
                .map(|i| {
                    let clean: f64 = (0..COLUMNS).map(|j| design[(i, j)] * truth[j]).sum();
                    let e: f64 = StandardNormal.sample(&mut rng);
                    clean.max(1e-3) * (1.0 + 0.3 * e).abs()
                })
                .collect();
            let sd: Vec<f64> = avar.iter().map(|a| 0.3 * a).collect();
            let sys = System::new(&design, &avar, &sd, None);
            for allowed in [POWER_LAW, POWER_LAW | (1 << GM)] {
                let fast = best_subset(&sys, allowed);
                let slow = exhaustive(&sys, allowed).expect("a one-term fit is feasible");
                assert_eq!(fast.coef, slow.coef, "case {case}, columns {allowed:b}");
                assert_eq!(fast.ssr, slow.ssr);
                on_smaller_support += usize::from(fast.terms < allowed.count_ones() as usize);
            }
        }
        assert!(
            on_smaller_support > 300,
            "{on_smaller_support} of 600 optima off the full support"
        );
    }
}
