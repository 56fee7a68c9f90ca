use super::*;
use crate::analysis::correlation::{MonteCarlo, Spread};
use crate::analysis::run::{self, ModelChoice};
use crate::model::config::{ArrayConfig, Correlation, PerGyro};
use crate::model::presets;
use crate::{fusion, sim, units, Catalogue};

fn number_of(a: &Answer, key: &str) -> f64 {
    match &a
        .parts
        .iter()
        .find(|p| p.field.key == key)
        .expect("part")
        .expected
    {
        Expected::Number { value, .. } => *value,
        Expected::Choice { .. } => panic!("{key} is a choice"),
    }
}

fn choice_of<'a>(a: &'a Answer, key: &str) -> &'a str {
    match &a
        .parts
        .iter()
        .find(|p| p.field.key == key)
        .expect("part")
        .expected
    {
        Expected::Choice { correct, .. } => correct,
        Expected::Number { .. } => panic!("{key} is a number"),
    }
}

fn respond(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
    pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect()
}

fn config(n: usize, rho: f64) -> ArrayConfig {
    let mut c = presets::table1(rho);
    c.gyros = n;
    c
}

#[test]
fn every_exercise_has_a_goal_and_a_time_and_a_unique_name() {
    let mut names: Vec<_> = Exercise::ALL.iter().map(|e| e.name()).collect();
    names.sort_unstable();
    names.dedup();
    assert_eq!(names.len(), Exercise::ALL.len());
    for e in Exercise::ALL {
        assert!(e.goal().len() > 20 && e.minutes() > 0, "{e}");
        assert_eq!(e.name().parse::<Exercise>(), Ok(*e));
    }
}

#[test]
fn pd_limit_is_minus_one_over_n_minus_one() {
    for n in [2usize, 3, 4, 8, 11, 64] {
        let a = pd_limit(&config(n, 0.0)).unwrap();
        assert_eq!(number_of(&a, "rho"), -1.0 / (n as f64 - 1.0), "N = {n}");
        // ρ = 0 asks no largest N.
        assert_eq!(a.parts.len(), 1);
    }
    assert!(pd_limit(&config(1, 0.0)).is_err());
}

#[test]
fn pd_limit_largest_n_is_the_last_n_below_one_minus_one_over_rho() {
    // 1 + (N−1)ρ > 0 ⇔ N < 1 − 1/ρ.
    for (rho, expected) in [
        (-0.13, 8.0),
        (-0.142, 8.0),
        (-0.143, 7.0),
        (-0.2, 5.0),
        (-0.25, 4.0),
    ] {
        let a = pd_limit(&config(8, rho)).unwrap();
        assert_eq!(number_of(&a, "n_max"), expected, "ρ = {rho}");
    }
}

#[test]
fn a_matrix_beyond_the_limit_still_gets_its_answer() {
    // The exercise is about ρ the validation refuses: the config need not be valid.
    let c = config(8, -0.5);
    assert!(c.validate().is_err());
    let a = pd_limit(&c).unwrap();
    assert_eq!(number_of(&a, "rho"), -1.0 / 7.0);
    assert_eq!(number_of(&a, "n_max"), 2.0);
}

#[test]
fn check_accepts_the_answer_and_names_a_known_mistake() {
    let a = pd_limit(&config(8, 0.0)).unwrap();
    for right in ["-0.142857", "−0.1429", "-1/7", " -0.143 "] {
        let v = check(&a, &respond(&[("rho", right)]));
        assert!(v.right, "{right}: {v:?}");
    }
    let v = check(&a, &respond(&[("rho", "-0.125")]));
    assert!(!v.right);
    assert!(
        v.text.starts_with("Not yet") && v.text.contains("−1/N"),
        "{}",
        v.text
    );
    let v = check(&a, &respond(&[("rho", "-0.142")]));
    assert!(!v.right, "−0.142 is inside the range, not its bound");
    // The page sends the answer back as JSON: it survives the round trip.
    let json = serde_json::to_string(&a).unwrap();
    assert_eq!(serde_json::from_str::<Answer>(&json).unwrap(), a);
    let v = check(&a, &respond(&[("rho", "abc")]));
    assert!(!v.right && v.text.contains("not a number"));
    let v = check(&a, &[]);
    assert!(!v.right && v.text.contains("no answer"));
}

#[test]
fn rf_is_eq_27_and_sqrt_n_without_correlation() {
    for (n, rho) in [(8usize, -0.13), (8, 0.2), (4, 0.0), (16, -0.05), (2, 0.5)] {
        let m = config(n, rho).validate().unwrap();
        let a = rf_sqrt_n(&m).unwrap();
        let nf = n as f64;
        let rf0 = number_of(&a, "rf0");
        let rf = number_of(&a, "rf");
        assert!((rf0 - nf.sqrt()).abs() < 1e-12 * nf, "N = {n}: {rf0}");
        let closed = (nf / (1.0 + (nf - 1.0) * rho)).sqrt();
        assert!(
            (rf - closed).abs() < 1e-9 * closed,
            "N = {n}, ρ = {rho}: {rf} against {closed}"
        );
        assert!(
            check(
                &a,
                &respond(&[
                    ("rf0", &format!("{:.4}", nf.sqrt())),
                    ("rf", &format!("{closed:.4}"))
                ])
            )
            .right
        );
        // RF² (the equivalent count) is a known mistake with its own hint.
        let v = check(
            &a,
            &respond(&[("rf0", "1"), ("rf", &format!("{}", closed * closed))]),
        );
        assert!(!v.right);
        if (closed * closed - closed).abs() > 0.02 * closed {
            assert!(v.parts[1].message.contains("RF²"), "{}", v.parts[1].message);
        }
    }
}

#[test]
fn rf_of_unequal_gyros_compares_with_their_own_uncorrelated_rf() {
    let mut c = config(3, 0.0);
    c.rrw_deg_h_rt_h = PerGyro::Each(vec![100.0, 200.0, 400.0]);
    c.rrw_correlation = Correlation::Matrix(vec![
        vec![1.0, -0.2, 0.1],
        vec![-0.2, 1.0, 0.0],
        vec![0.1, 0.0, 1.0],
    ]);
    let m = c.validate().unwrap();
    let a = rf_sqrt_n(&m).unwrap();
    // Uncorrelated: D_vg = 1/Σ(1/σ²), RF = √(mean σ² · Σ 1/σ²).
    let s2 = [1.0f64, 4.0, 16.0];
    let closed = ((s2.iter().sum::<f64>() / 3.0) * s2.iter().map(|v| 1.0 / v).sum::<f64>()).sqrt();
    assert!((number_of(&a, "rf0") - closed).abs() < 1e-9);
    let qb = m.rrw_covariance();
    let d = fusion::theory::d_vg(&qb).unwrap();
    let rf = (qb.trace() / 3.0 / d).sqrt();
    assert!((number_of(&a, "rf") - rf).abs() < 1e-12 * rf);
}

fn spread(mean: f64, std: f64) -> Spread {
    Spread {
        mean: vec![vec![1.0, mean], vec![mean, 1.0]],
        std: vec![vec![0.0, std], vec![std, 0.0]],
        runs: 10,
    }
}

#[test]
fn estimator_spread_rms_is_bias_and_spread_in_quadrature() {
    let mc = MonteCarlo {
        truth: vec![vec![1.0, 0.2], vec![0.2, 1.0]],
        // Bias 0.3, spread 0.4: RMS 0.5; the Allan method's 0.05 and 0.12: 0.13.
        paper: spread(0.5, 0.4),
        allan: spread(0.15, 0.12),
    };
    let a = estimator_spread(&mc, 7).unwrap();
    assert!((number_of(&a, "rms") - 0.5).abs() < 1e-12);
    assert_eq!(choice_of(&a, "better"), "allan");
    assert!(check(&a, &respond(&[("better", "allan"), ("rms", "0.5")])).right);
    let v = check(&a, &respond(&[("better", "paper"), ("rms", "0.4")]));
    assert!(
        !v.right && v.parts[1].message.contains("spread alone"),
        "{v:?}"
    );
    // The other way round, the paper's method is the better one.
    let swapped = MonteCarlo {
        truth: mc.truth.clone(),
        paper: mc.allan.clone(),
        allan: mc.paper.clone(),
    };
    assert_eq!(
        choice_of(&estimator_spread(&swapped, 7).unwrap(), "better"),
        "paper"
    );
}

#[test]
fn estimator_spread_runs_on_the_monte_carlo_of_a_config() {
    let mut c = config(3, -0.2);
    c.duration_s = 600.0;
    let mc = crate::analysis::correlation::monte_carlo(&c, 3).unwrap();
    let a = estimator_spread(&mc, c.seed).unwrap();
    // The paper's method run on each seed's record here, against the configured ρ = −0.2:
    // √(bias² + spread²), the spread with n − 1.
    let (i, j) = MC_PAIR;
    let est: Vec<f64> = (0..3)
        .map(|k| {
            let mut run = c.clone();
            run.seed = c.seed + k;
            let rec = sim::simulate(&run.validate().unwrap());
            let e = crate::analysis::correlation::paper_method(&rec).unwrap();
            e.rrw_correlation[j][i].expect("a correlation")
        })
        .collect();
    let mean = est.iter().sum::<f64>() / 3.0;
    let var = est.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / 2.0;
    let rms = ((mean + 0.2).powi(2) + var).sqrt();
    assert!(
        (number_of(&a, "rms") - rms).abs() < 1e-12,
        "{} vs {rms}",
        number_of(&a, "rms")
    );
}

/// The experiment's array (4 gyros, 200 Hz) with constant ρ, so eq. 27 applies.
fn fast_array(rho: f64, sqrt_q: f64) -> ArrayConfig {
    let mut c = presets::experiment();
    c.rrw_correlation = Correlation::Constant(rho);
    c.duration_s = 10.0;
    c.filter.sqrt_q_omega_deg_h_rt_s = sqrt_q;
    c
}

#[test]
fn bandwidth_arw_finds_the_sqrt_q_of_a_tenth_of_nyquist() {
    for (rho, q) in [(0.0, 11_500.0), (-0.2, 3_000.0), (0.3, 50_000.0)] {
        let m = fast_array(rho, q).validate().unwrap();
        let a = bandwidth_arw(&m).unwrap();
        let sqrt_q = number_of(&a, "sqrt_q");
        // An independent check of the bandwidth there, through the page's steady summary.
        let tuned = fast_array(rho, sqrt_q).validate().unwrap();
        let bw = fusion::steady_summary(&tuned)
            .unwrap()
            .bandwidth_hz
            .unwrap();
        assert!(
            (bw - 10.0).abs() < 1e-3,
            "ρ = {rho}: {bw} Hz at √q_ω = {sqrt_q}"
        );
    }
}

#[test]
fn virtual_gyro_arw_is_the_dc_gain_times_arw_over_sqrt_n() {
    // Equal gyros with independent white noise and constant ρ: c = 1/N, so
    // g = G(1)/N and √(gᵀRg) = G(1)·N_arw/√N with G(1) = q_ω/(q_ω + D_vg) (eq. 27's D_vg).
    for (rho, q) in [(0.0, 11_500.0), (-0.2, 30.0), (0.3, 50_000.0)] {
        let m = fast_array(rho, q).validate().unwrap();
        let n = m.gyros() as f64;
        let sigma_b2 = m.rrw()[0].powi(2);
        let d_vg = sigma_b2 * (1.0 + (n - 1.0) * rho) / n;
        let g1 = m.q_omega() / (m.q_omega() + d_vg);
        let closed = g1 * units::arw_from_internal(m.arw()[0]) / n.sqrt();
        let arw = virtual_gyro_arw(&m).unwrap();
        assert!(
            (arw - closed).abs() < 1e-12 * closed,
            "ρ = {rho}: {arw} against {closed}"
        );
    }
    // The exercise's answer is that ARW at its tuned √q_ω.
    let m = fast_array(-0.2, 11_500.0).validate().unwrap();
    let a = bandwidth_arw(&m).unwrap();
    let tuned = fast_array(-0.2, number_of(&a, "sqrt_q"))
        .validate()
        .unwrap();
    assert_eq!(number_of(&a, "arw"), virtual_gyro_arw(&tuned).unwrap());
}

#[test]
fn real_log_reads_the_arw_within_its_error_and_says_whether_rrw_shows() {
    // A short log of a gyro with a small RRW: ARW resolved near the truth, RRW not.
    let mut c = config(2, 0.0);
    c.sample_rate_hz = 100.0;
    c.duration_s = 60.0;
    c.arw_deg_rt_h = PerGyro::Shared(1.0);
    c.rrw_deg_h_rt_h = PerGyro::Shared(1.0);
    let rec = sim::simulate(&c.validate().unwrap());
    let choice = ModelChoice::Identify {
        sqrt_q_omega_deg_h_rt_s: 11_500.0,
        typed_rrw_deg_h_rt_h: None,
    };
    let r = run::analyse(&rec, choice).unwrap();
    let a = real_log(&r, "short.csv").unwrap();
    let arw = number_of(&a, "arw");
    assert!((arw - 1.0).abs() < 0.1, "ARW {arw} against 1 °/√h");
    assert_eq!(choice_of(&a, "rrw_resolved"), "no");
    // Table 1's hour at 10 Hz with RRW 600 °/h/√h: the +½ slope shows.
    let long = sim::simulate(&config(2, 0.0).validate().unwrap());
    let r = run::analyse(&long, choice).unwrap();
    let a = real_log(&r, "long.csv").unwrap();
    assert_eq!(choice_of(&a, "rrw_resolved"), "yes");
    assert!((number_of(&a, "arw") - 0.0833).abs() < 0.1 * 0.0833);
}

#[test]
fn the_data_exercises_ask_before_their_run_what_their_answers_ask() {
    // Every exercise answered from data has a preview, and the others none.
    for &e in Exercise::ALL {
        let data = matches!(e, Exercise::EstimatorSpread | Exercise::RealLog);
        assert_eq!(preview(e).is_some(), data, "{}", e.name());
    }
    let fields = |a: &Answer| a.parts.iter().map(|p| p.field.clone()).collect::<Vec<_>>();
    // The Monte Carlo's: the same task and the same fields as its answer's.
    let mc = MonteCarlo {
        truth: vec![vec![1.0, 0.2], vec![0.2, 1.0]],
        paper: spread(0.5, 0.4),
        allan: spread(0.15, 0.12),
    };
    let a = estimator_spread(&mc, 7).unwrap();
    let p = preview(Exercise::EstimatorSpread).unwrap();
    assert_eq!(p.parts, fields(&a));
    assert!(p.question.starts_with(&a.question), "{}", p.question);
    // The log's: the same keys and inputs; its labels name the channel once it is known.
    let mut c = config(2, 0.0);
    c.sample_rate_hz = 100.0;
    c.duration_s = 60.0;
    let r = run::analyse(
        &sim::simulate(&c.validate().unwrap()),
        ModelChoice::Identify {
            sqrt_q_omega_deg_h_rt_s: 11_500.0,
            typed_rrw_deg_h_rt_h: None,
        },
    )
    .unwrap();
    let a = real_log(&r, "short.csv").unwrap();
    let p = preview(Exercise::RealLog).unwrap();
    let shape = |f: &[Field]| {
        f.iter()
            .map(|f| (f.key.clone(), f.input.clone()))
            .collect::<Vec<_>>()
    };
    assert_eq!(shape(&p.parts), shape(&fields(&a)));
    assert!(
        p.parts
            .iter()
            .all(|f| f.label.contains("first gyro channel")),
        "{p:?}"
    );
    let name = &r.channels[REAL_LOG_CHANNEL].name;
    assert!(
        a.parts
            .iter()
            .all(|p| p.field.label.contains(name.as_str())),
        "{a:?}"
    );
}

#[test]
fn table5_claim_needs_the_rho_of_eq_27_for_the_paper_bias_drift_factor() {
    // The experiment with constant ρ: equal gyros, independent white noise, so the ARW bound is
    // √N = 2 and the RRW factor is eq. 27's; the bias drift gains √(2·RF_RRW).
    let m = fast_array(-0.1, 11_500.0).validate().unwrap();
    let a = table5_claim(&m).unwrap();
    assert_eq!(choice_of(&a, "which"), "drift");
    // 4.69 = √(2·RF) ⇒ RF = 4.69²/2, and RF² = N/(1 + (N−1)ρ) ⇒ ρ = (N/RF² − 1)/(N − 1).
    let rf = 4.69f64 * 4.69 / 2.0;
    let closed = (4.0 / (rf * rf) - 1.0) / 3.0;
    assert!(
        (number_of(&a, "rho") - closed).abs() < 1e-9,
        "{}",
        number_of(&a, "rho")
    );
    assert!((closed + 0.322).abs() < 5e-4, "the README's −0.322");
    // The same with the paper's Table 2 matrix: ρ does not depend on the matrix given.
    let exp = presets::experiment();
    let a = table5_claim(&exp.validate().unwrap()).unwrap();
    assert!((number_of(&a, "rho") - closed).abs() < 1e-9);
    // Correlated white noise moves the white-noise bound, but ρ still lifts only the drift.
    let mut c = fast_array(-0.1, 11_500.0);
    c.arw_correlation = Correlation::Constant(-0.2);
    c.rrw_correlation = Correlation::Constant(0.0);
    let a = table5_claim(&c.validate().unwrap()).unwrap();
    assert_eq!(choice_of(&a, "which"), "drift");
}
