use super::*;
use crate::analysis::allan::oadev;
use crate::analysis::correlation::allan_method;
use crate::model::config::ArrayConfig;
use crate::sim::simulate;

fn config(json: &str) -> ArrayConfig {
    ArrayConfig::from_json(json).unwrap()
}

/// Mean reported standard error and spread of the estimates of `term` over `seeds`
/// simulated records of the planned length, and how many records did not resolve it.
fn achieved(mut c: ArrayConfig, term: PlanTerm, samples: usize, seeds: u64) -> (f64, f64, usize) {
    c.duration_s = samples as f64 / c.sample_rate_hz;
    let (mut est, mut se, mut unresolved) = (Vec::new(), Vec::new(), 0);
    for seed in 0..seeds {
        c.seed = 7000 + seed;
        let rec = simulate(&c.validate().unwrap());
        let (v, s) = if term == PlanTerm::Rho {
            let e = allan_method(&rec).unwrap();
            (e.rho(1, 0).unwrap(), e.std_err.unwrap()[1][0])
        } else {
            let y = rec.channel(0);
            let curve = oadev(y, &TauGrid::Octave).unwrap();
            let (terms, _) = fit(&curve, &FitPlan::for_series(y, &TauGrid::Octave)).unwrap();
            let which = match term {
                PlanTerm::Arw => Term::AngleRandomWalk,
                PlanTerm::BiasInstability => Term::BiasInstability,
                _ => Term::RateRandomWalk,
            };
            let Some(e) = terms.get(which) else {
                unresolved += 1;
                continue;
            };
            (e.value, e.std_err)
        };
        est.push(v);
        se.push(s);
    }
    let n = est.len() as f64;
    let mean = est.iter().sum::<f64>() / n;
    let spread = (est.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    (se.iter().sum::<f64>() / n, spread, unresolved)
}

/// Plans `term` to `precision`, simulates 40 records of the planned length, and checks that
/// the records resolve the term (all but at most 4 of 40), and that the standard error the
/// analysis reports and the spread of its estimates are both within 0.7–1.4 of the
/// precision asked (40 seeds estimate a spread to about ±11 %).
fn check(json: &str, term: PlanTerm, precision: f64) -> Plan {
    let c = config(json);
    let p = plan(&c.validate().unwrap(), term, precision).unwrap();
    let samples = p.samples.expect("a length is found");
    let target = if term.relative() {
        precision * p.value.abs()
    } else {
        precision
    };
    let predicted = p.std_err.unwrap();
    assert!(predicted <= target && predicted > 0.8 * target, "{p:?}");
    assert!(p.notes.is_empty(), "{p:?}");
    let (se, spread, unresolved) = achieved(c, term, samples, 40);
    eprintln!("{term}: se {se} spread {spread} target {target} unresolved {unresolved}/40");
    assert!(
        unresolved <= 4,
        "{term}: {unresolved} of 40 records left it unresolved"
    );
    for (what, x) in [("reported standard error", se), ("spread", spread)] {
        assert!(
            (0.7..1.4).contains(&(x / target)),
            "{term}: {what} {x} against {target} at {samples} samples ({p:?})"
        );
    }
    p
}

const ARRAY: &str = r#"{"sample_rate_hz": 10, "duration_s": 10, "gyros": 2,
    "arw_deg_rt_h": 0.5, "rrw_deg_h_rt_h": 20, "bias_instability_deg_h": 0,
    "rrw_correlation": 0.5}"#;

#[test]
fn a_planned_arw_is_achieved() {
    check(ARRAY, PlanTerm::Arw, 0.05);
}

#[test]
fn a_planned_rrw_is_achieved() {
    check(ARRAY, PlanTerm::Rrw, 0.1);
}

/// Asked for 30 %, the RRW would be dropped by identify in a third of such records (its σ²
/// coefficient at 1.7 standard errors): the plan is the length that resolves it, and says so.
#[test]
fn a_coarse_precision_plans_for_resolving_the_term() {
    let m = config(ARRAY).validate().unwrap();
    let p = plan(&m, PlanTerm::Rrw, 0.3).unwrap();
    let limit = 1.0 / (2.0 * (SIGNIFICANCE + Z95_ONE_SIDED));
    assert!(p.std_err.unwrap() <= limit * p.value, "{p:?}");
    assert!(
        p.notes[0].starts_with("the length is set by resolving the term"),
        "{p:?}"
    );
    let fine = plan(&m, PlanTerm::Rrw, limit * 0.999).unwrap();
    assert!(fine.notes.is_empty());
    assert!((p.samples.unwrap() as f64 / fine.samples.unwrap() as f64 - 1.0).abs() < 0.02);
}

#[test]
fn a_planned_rho_is_achieved() {
    check(ARRAY, PlanTerm::Rho, 0.1);
}

#[test]
fn a_planned_bias_instability_is_achieved() {
    check(
        r#"{"sample_rate_hz": 10, "duration_s": 10, "gyros": 1, "arw_deg_rt_h": 0.5,
            "rrw_deg_h_rt_h": 2, "bias_instability_deg_h": 5}"#,
        PlanTerm::BiasInstability,
        0.12,
    );
}

/// A finer precision needs a longer record; for white noise, about (P₁/P₂)² longer.
#[test]
fn the_length_grows_as_the_precision_tightens() {
    let m = config(ARRAY).validate().unwrap();
    let d = |p: f64| plan(&m, PlanTerm::Arw, p).unwrap().duration_s.unwrap();
    let ratio = d(0.025) / d(0.05);
    assert!((3.0..5.5).contains(&ratio), "{ratio}");
}

#[test]
fn impossible_plans_say_why() {
    let m = config(ARRAY).validate().unwrap();
    assert_eq!(
        plan(&m, PlanTerm::Arw, 0.0).unwrap_err().to_string(),
        "precision: 0 is not allowed; give a standard error between 0 and 1 (exclusive), e.g. 0.05 for 5 %"
    );
    assert_eq!(
        plan(&m, PlanTerm::BiasInstability, 0.1)
            .unwrap_err()
            .to_string(),
        "term bi: the model's bias instability of gyro 1 is zero; there is nothing to estimate"
    );
    let one = config(r#"{"sample_rate_hz": 10, "duration_s": 10, "gyros": 1}"#)
        .validate()
        .unwrap();
    assert!(plan(&one, PlanTerm::Rho, 0.1).is_err());
    crate::catalogue::check_round_trip::<PlanTerm>();
}

#[test]
fn kept_integrals_give_the_same_bits_as_fresh_ones() {
    // One cache across lengths whose octave grids differ and across terms, as the search
    // and the resolution list use it: every standard error equals the fresh plan's to the bit.
    let mut c = crate::model::presets::table1(0.4);
    c.gyros = 2;
    let model = c.validate().unwrap();
    let mut cache = PlanCache::default();
    let mut compared = 0;
    for samples in [64, 200, 100_000, 5_000, 70_000, 1 << 20] {
        for term in [
            PlanTerm::Arw,
            PlanTerm::Rrw,
            PlanTerm::BiasInstability,
            PlanTerm::Rho,
        ] {
            let kept = predicted_std_err_in(&model, term, samples, &mut cache);
            let fresh = predicted_std_err(&model, term, samples);
            assert_eq!(
                kept.map(f64::to_bits),
                fresh.map(f64::to_bits),
                "{term:?} at {samples}"
            );
            compared += usize::from(fresh.is_some());
        }
    }
    assert!(compared >= 12, "only {compared} lengths resolved a term");
    // A model at another rate (another τ₀) starts the cache afresh rather than reuse pairs
    // or fits.
    c.sample_rate_hz = 250.0;
    let other = c.validate().unwrap();
    assert_eq!(
        predicted_std_err_in(&other, PlanTerm::Arw, 5_000, &mut cache).map(f64::to_bits),
        predicted_std_err(&other, PlanTerm::Arw, 5_000).map(f64::to_bits)
    );
    // So does another model at the same rate: its fits are not the first model's.
    c.arw_deg_rt_h = crate::model::config::PerGyro::Shared(2.0);
    let third = c.validate().unwrap();
    let fresh = predicted_std_err(&third, PlanTerm::Arw, 5_000);
    assert_ne!(fresh, predicted_std_err(&other, PlanTerm::Arw, 5_000));
    assert_eq!(
        predicted_std_err_in(&third, PlanTerm::Arw, 5_000, &mut cache).map(f64::to_bits),
        fresh.map(f64::to_bits)
    );
}
