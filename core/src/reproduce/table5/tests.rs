use super::super::testutil::{self, TOLERANCE_SIGMAS};
use super::spectrum::output_psd;
use super::*;
use crate::model::presets::{
    EXPERIMENT_ARW_DEG_RT_H, EXPERIMENT_BIAS_DRIFT_DEG_H, EXPERIMENT_RRW_DEG_H_RT_H,
};
use crate::units;
use nalgebra::{Complex, DMatrix, DVector};

fn row(t: &Table5, term: Table5Term) -> &Table5Row {
    t.rows.iter().find(|r| r.term == term).unwrap()
}

/// The single gyro's ARW is the preset's 1.57 °/√h within 3 standard errors of the mean of
/// the four fitted ARWs (fit standard errors, independent white noise so no correlation
/// credit is needed).
#[test]
fn single_gyro_arw_is_the_preset_value() {
    let arw = row(testutil::table5(), Table5Term::Arw).single.unwrap();
    assert!(
        (arw.value - EXPERIMENT_ARW_DEG_RT_H).abs() < TOLERANCE_SIGMAS * arw.std_err,
        "{arw:?}"
    );
}

/// The single gyro's Allan minimum is the preset's 224.2 °/h. The preset puts the minimum of
/// σ²(τ) = N²/τ + K²τ/3 at exactly 224.2 °/h at τ* = √3N/K = 0.353 s; the octave grid reads
/// it at the nearest τ (0.32 s), where the model is 0.25 % higher (at most 3 % for any τ*
/// on an octave grid). The tolerance is 3 standard errors of the mean of the four minima,
/// each σ_min/√(2ν) with the smaller (random-walk-FM) EDF at that τ, ρ²-correlated.
#[test]
fn single_gyro_allan_minimum_is_the_preset_value() {
    let t = testutil::table5();
    let (n, k) = (
        units::arw_to_internal(EXPERIMENT_ARW_DEG_RT_H),
        units::rrw_to_internal(EXPERIMENT_RRW_DEG_H_RT_H),
    );
    let model_at = |tau: f64| units::bias_from_internal((n * n / tau + k * k * tau / 3.0).sqrt());
    let tau_star = 3f64.sqrt() * n / k;
    assert!((model_at(tau_star) - EXPERIMENT_BIAS_DRIFT_DEG_H).abs() < 0.01);
    let expected = t
        .gyros
        .iter()
        .map(|g| model_at(g.bias_drift_tau_s))
        .sum::<f64>()
        / 4.0;
    assert!(expected / EXPERIMENT_BIAS_DRIFT_DEG_H - 1.0 < 0.03);
    let b = *t.single.terms.get(RowTerm::BiasDrift).unwrap();
    assert!(
        (b.value - expected).abs() < TOLERANCE_SIGMAS * b.std_err,
        "{b:?} vs {expected} (224.2 at τ* = {tau_star:.3} s)"
    );
}

/// The Kalman virtual gyro's drift RF (RRW ratio, eq 28) is the theory's √(mean σ_b²/D_vg) =
/// 2.16 of the Table 2 matrix, corrected for the filter's DC gain (weights G(1)·c, so the
/// filter's RF is 2.16/G(1); G(1) = 0.99965 here). Tolerance: 3 standard errors of our RF
/// (fit or read-out standard errors of both RRWs in quadrature; the read-out's from the
/// random-walk-FM EDF). The same check holds for the optimal combination (no DC gain).
#[test]
fn virtual_gyro_drift_rf_is_the_theory_of_table2() {
    let t = testutil::table5();
    let r = row(t, Table5Term::Rrw);
    assert!((r.theory_rf - 2.16).abs() < 0.005, "{}", r.theory_rf);
    for (rf, expected) in [
        (r.rf.unwrap(), r.theory_rf / t.kalman_dc_gain),
        (r.optimal_rf.unwrap(), r.theory_rf),
    ] {
        assert!(
            (rf.value - expected).abs() < TOLERANCE_SIGMAS * rf.std_err,
            "{rf:?} vs {expected}"
        );
    }
}

/// Noise density of the single gyro and the Kalman output against the model's PSD through
/// the steady filter over the same Welch bins; tolerance 3 standard errors of the Welch
/// estimate (correlated segments and bins accounted for).
#[test]
fn noise_density_matches_the_filter_model() {
    let r = row(testutil::table5(), Table5Term::NoiseDensity);
    for (v, th) in [
        (r.single.unwrap(), r.theory_single),
        (r.virtual_gyro.unwrap(), r.theory_virtual_gyro),
    ] {
        assert!(
            (v.value - th).abs() < TOLERANCE_SIGMAS * v.std_err,
            "{v:?} vs {th}"
        );
    }
}

#[test]
fn white_noise_psd_through_identity_is_2n2() {
    // h = e_1, no RRW: PSD = 2N² at any f (units::noise_density_from_arw).
    let r = DMatrix::from_diagonal(&DVector::from_vec(vec![4.0, 9.0]));
    let h = [Complex::new(1.0, 0.0), Complex::new(0.0, 0.0)];
    let psd = output_psd(&h, &r, &DMatrix::zeros(2, 2), 0.01, 7.0);
    assert!((psd - 8.0).abs() < 1e-12);
}

#[test]
fn claim_reports_the_bounds_against_the_paper() {
    let c = &testutil::table5().claim;
    assert!((c.white_noise_rf_bound - 2.0).abs() < 1e-12);
    assert!((c.bias_drift_rf_bound - (2.0 * c.theory_rrw_rf).sqrt()).abs() < 1e-9);
    let rho = c.rho_for_paper_bias_drift_rf.unwrap();
    assert!(rho > -1.0 / 3.0 && rho < c.rho_for_paper_rf_as_rrw.unwrap());
    for needle in ["does not reproduce", "2.16", "4.69"] {
        assert!(c.summary.contains(needle), "{needle}: {}", c.summary);
    }
    let text = testutil::table5().to_string();
    assert!(
        text.contains("224.2") && text.contains("theory basis"),
        "{text}"
    );
}
