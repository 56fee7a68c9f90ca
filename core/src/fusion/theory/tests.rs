// Index loops on purpose: the references here are written the obvious way.
#![allow(clippy::needless_range_loop)]
use super::*;
use crate::fusion::kf::testutil::*;

/// Slow, obvious reference: Gauss–Jordan inverse with partial pivoting, then
/// D_vg = 1/Σ_ij (Q⁻¹)_ij.
fn d_vg_gauss_jordan(q: &DMatrix<f64>) -> f64 {
    let n = q.nrows();
    let mut a: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..2 * n)
                .map(|j| {
                    if j < n {
                        q[(i, j)]
                    } else if j - n == i {
                        1.0
                    } else {
                        0.0
                    }
                })
                .collect()
        })
        .collect();
    for col in 0..n {
        let p = (col..n)
            .max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))
            .unwrap();
        a.swap(col, p);
        let piv = a[col][col];
        for v in a[col].iter_mut() {
            *v /= piv;
        }
        for row in 0..n {
            if row != col {
                let factor = a[row][col];
                for j in 0..2 * n {
                    a[row][j] -= factor * a[col][j];
                }
            }
        }
    }
    1.0 / a.iter().map(|r| r[n..].iter().sum::<f64>()).sum::<f64>()
}

/// Eq (27) against the general 1/(1ᵀQ_b⁻¹1) by Cholesky, N = 1 … 40, ρ over the whole
/// positive-definite range except its last 0.1 % (condition number ≤ ~1e3·N, so rounding
/// stays well below 1e-12 relative).
#[test]
fn eq27_matches_general_formula() {
    let sigma_b2 = 7.3e-6;
    for n in 1..=40 {
        let lower = if n == 1 {
            -0.9
        } else {
            -1.0 / (n as f64 - 1.0)
        };
        for t in 0..=50 {
            let rho = lower + (1.0 - lower) * (0.001 + 0.998 * f64::from(t) / 50.0);
            let q = constant_rho_matrix(sigma_b2, n, rho).unwrap();
            let general = d_vg(&q).unwrap();
            let closed = d_vg_constant_rho(sigma_b2, n, rho).unwrap();
            assert!(
                (general - closed).abs() <= 1e-12 * closed,
                "N = {n}, ρ = {rho}: {general} vs {closed}"
            );
        }
    }
}

/// D_vg by Cholesky against the Gauss–Jordan inverse, random SPD (well conditioned, see
/// `random_spd`) and unequal-variance matrices, N = 1 … 12: 1e-12 relative.
#[test]
fn d_vg_full_matrix_matches_direct_inverse() {
    let mut r = rng(21);
    for n in 1..=12 {
        for _ in 0..5 {
            let scale = log_uniform(&mut r, 1e-10, 1e2);
            let q = random_spd(&mut r, n, scale);
            let (a, b) = (d_vg(&q).unwrap(), d_vg_gauss_jordan(&q));
            assert!((a - b).abs() <= 1e-12 * b, "N = {n}: {a} vs {b}");
        }
    }
    let k = [1.0, 2.0, 0.5, 1.5];
    let t2 = table2();
    let q = DMatrix::from_fn(4, 4, |i, j| k[i] * k[j] * t2[(i, j)]);
    let (a, b) = (d_vg(&q).unwrap(), d_vg_gauss_jordan(&q));
    assert!((a - b).abs() <= 1e-12 * b);
}

/// The theory column of docs/model.md §7, Table 1: RF = √(8/(1 + 7ρ)) = 2.83, 1.83, 9.43, 36.5
/// (published to 3 significant figures, so ±0.005 / ±0.05).
#[test]
fn table1_theory_reduction_factors() {
    for (rho, rf, tol) in [
        (0.0, 2.83, 0.005),
        (0.2, 1.83, 0.005),
        (-0.13, 9.43, 0.005),
        (-0.142, 36.5, 0.05),
    ] {
        let got = reduction_factor_constant_rho(8, rho).unwrap();
        assert!((got - rf).abs() <= tol, "ρ = {rho}: {got}");
    }
}

/// The bound of eq (26) agrees with Cholesky just inside and outside it, and with
/// the example of docs/model.md §2 (ρ = −0.142 legal for N = 8, −0.143 not).
#[test]
fn rho_range_matches_cholesky() {
    let r8 = rho_range(8);
    assert!(r8.contains(-0.142) && !r8.contains(-0.143));
    assert!(constant_rho_matrix(1.0, 8, -0.143).is_err());
    let e = constant_rho_matrix(1.0, 8, -0.143).unwrap_err().to_string();
    assert!(e.contains("-0.14285714285714285 < rho < 1"), "{e}");
    for n in 2..=30 {
        let lo = rho_range(n).lower;
        let inside = DMatrix::from_fn(n, n, |i, j| if i == j { 1.0 } else { lo + 1e-6 });
        let outside = DMatrix::from_fn(n, n, |i, j| if i == j { 1.0 } else { lo - 1e-6 });
        assert!(
            inside.cholesky().is_some() && outside.cholesky().is_none(),
            "N = {n}"
        );
        assert!(
            constant_rho_matrix(1.0, n, lo).is_err() && constant_rho_matrix(1.0, n, 1.0).is_err()
        );
    }
    let r1 = rho_range(1);
    assert!(r1.contains(-5.0) && r1.contains(5.0));
    assert_eq!(d_vg_constant_rho(2.0, 1, 42.0).unwrap(), 2.0);
    assert_eq!(
        constant_rho_matrix(1.0, 0, 0.0),
        Err(TheoryError::ZeroGyros)
    );
}

/// c sums to 1, gives cᵀQc = D_vg, and no zero-sum perturbation does better (it is the
/// minimum-variance unbiased combination); equal constant-ρ gyros get 1/N each.
#[test]
fn optimal_weights_are_minimum_variance() {
    let mut r = rng(31);
    for n in 1..=8 {
        let q = random_spd(&mut r, n, 1.0);
        let c = optimal_weights(&q).unwrap();
        assert!((c.sum() - 1.0).abs() < 1e-12);
        let v = (c.transpose() * &q * &c)[(0, 0)];
        assert!((v - d_vg(&q).unwrap()).abs() <= 1e-12 * v);
        for _ in 0..20 {
            let mut p = DVector::from_fn(n, |_, _| normal(&mut r) * 0.1);
            p.add_scalar_mut(-p.mean());
            let cp = &c + p;
            assert!((cp.transpose() * &q * &cp)[(0, 0)] >= v * (1.0 - 1e-12));
        }
    }
    let c = optimal_weights(&constant_rho_matrix(3.0, 5, -0.2).unwrap()).unwrap();
    assert!(c.iter().all(|w| (w - 0.2).abs() < 1e-15));
}

/// Unequal gyros: RF against the mean variance and against the best gyro; the latter is
/// ≥ 1 because using the best gyro alone is one of the combinations.
#[test]
fn reduction_factors_for_unequal_gyros() {
    let mut r = rng(41);
    for n in 1..=6 {
        let rf = reduction_factors(&random_spd(&mut r, n, 2.0)).unwrap();
        assert!(rf.rf_vs_best >= 1.0 - 1e-12 && rf.rf_vs_mean >= rf.rf_vs_best);
    }
    let rf = reduction_factors(&constant_rho_matrix(4.0, 8, 0.0).unwrap()).unwrap();
    assert!((rf.rf_vs_mean - 8f64.sqrt()).abs() < 1e-12 && rf.rf_vs_mean == rf.rf_vs_best);
}

/// Figure 4 curves: ρ = −0.1 stops at N = 10 (1 + 10ρ = 0 at N = 11), ρ = −0.05 at N = 20,
/// non-negative ρ run to n_max; values follow √(N/(1+(N−1)ρ)).
#[test]
fn figure4_curves_stop_at_positive_definite_limit() {
    let curves = figure4_curves(&FIGURE4_RHOS, 30).unwrap();
    let last: Vec<usize> = curves.iter().map(|c| c.points.last().unwrap().0).collect();
    assert_eq!(last, vec![10, 20, 30, 30, 30]);
    for c in &curves {
        for &(n, rf) in &c.points {
            let nf = n as f64;
            assert!((rf - libm::sqrt(nf / (1.0 + (nf - 1.0) * c.rho))).abs() < 1e-12);
        }
    }
    assert!(figure4_curves(&[1.0], 5).is_err());
}

/// ρ making N gyros worth M uncorrelated ones, checked through eq (27) itself.
#[test]
fn equivalent_rho_round_trips() {
    for n in 2..=12 {
        for m in [1.5, 2.0, n as f64, 2.0 * n as f64, 100.0] {
            let rho = rho_for_equivalent_uncorrelated(n, m).unwrap();
            assert!(rho_range(n).contains(rho));
            let d = d_vg_constant_rho(1.0, n, rho).unwrap();
            assert!((d - 1.0 / m).abs() <= 1e-12 / m, "N = {n}, M = {m}");
            assert!((equivalent_uncorrelated_count(n, rho).unwrap() - m).abs() <= 1e-12 * m);
        }
    }
    assert!(rho_for_equivalent_uncorrelated(1, 2.0).is_err());
    assert!(rho_for_equivalent_uncorrelated(4, 1.0).is_err());
    assert_eq!(rho_for_equivalent_uncorrelated(4, 4.0).unwrap(), 0.0);
    // On the positive-definite bound in floating point: refused, like M ≤ 1.
    assert!(rho_for_equivalent_uncorrelated(8, 1e300).is_err());
}

/// Each refusal gives its own reason: M < 1 names the ρ it would need (above 1).
#[test]
fn equivalent_rho_refusals_say_why() {
    let why = |n, m| {
        rho_for_equivalent_uncorrelated(n, m)
            .unwrap_err()
            .to_string()
    };
    // (8/0.5 − 1)/7 = 15/7
    assert!(why(8, 0.5).contains(&format!("ρ = {}", crate::format::number(15.0 / 7.0, 4))));
    assert!(why(8, 1.0).starts_with("M = 1 needs ρ = 1"));
    assert!(why(8, 1e300).contains("on the limit"));
    assert!(why(1, 2.0).contains("N ≥ 2"));
    assert!(why(8, f64::NAN).contains("positive number"));
}

/// The Table 2 array with equal RRW: what eq (25) predicts for the paper's experiment
/// (printed for the report; the paper measured RF ≈ 4.7 on ARW and bias drift).
#[test]
fn table2_prediction() {
    let rf = reduction_factors(&table2()).unwrap();
    println!(
        "Table 2, equal RRW: D_vg/σ² = {:.4}, RF = {:.4}",
        rf.d_vg, rf.rf_vs_mean
    );
    assert!(rf.rf_vs_mean > 2.0, "negative correlations help: RF > √4");
    assert!((kalman_dc_gain(&table2(), rf.d_vg).unwrap() - 0.5).abs() < 1e-15);
}
