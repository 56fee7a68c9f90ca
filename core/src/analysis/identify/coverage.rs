//! Round trips over seeds: records simulated with known terms, identified back. Each test
//! checks the fit's one-standard-error intervals [lo, hi] (68 % for a normal estimate) against
//! the truth over 80 seeds: coverage within 55–80 % (for a true level of 68 % the share of 80
//! has a standard deviation of 5 %, so the band is about ±2.5 of them), each term resolved in
//! at least 90 % of the seeds, and, where it says so, how often the five-term model fits at
//! the 99 % level. Run in release mode; each takes a few seconds.

use super::*;
use crate::analysis::allan::{oadev, TauGrid};
use crate::model::config::ArrayConfig;

const SEEDS: u64 = 80;

/// The record of `json` (one gyro) for `seed`, its octave curve and identification.
fn identify_seed(json: &str, seed: u64) -> Identification {
    let mut cfg = ArrayConfig::from_json(json).expect("a valid test config");
    cfg.seed = seed;
    let model = cfg.validate().expect("a valid test model");
    let record = crate::sim::simulate(&model);
    let y = record.channel(0);
    let curve = oadev(y, &TauGrid::Octave).unwrap();
    let plan = FitPlan::for_curve(&curve).unwrap();
    identify(&curve, &plan).unwrap()
}

/// What the seeds of one config gave.
#[derive(Default, Debug)]
struct Tally {
    /// Seeds whose five-term model fits.
    adequate: usize,
    /// Per term: (term, resolved, covered).
    counts: Vec<(Term, usize, usize)>,
}

/// Identifies `SEEDS` records of `json` and counts, for each `(term, truth)`, how often
/// the term is resolved and how often its interval holds the truth.
fn tally(json: &str, params: &[(Term, f64)]) -> Tally {
    let mut t = Tally {
        counts: params.iter().map(|&(term, _)| (term, 0, 0)).collect(),
        ..Tally::default()
    };
    for seed in 0..SEEDS {
        let id = identify_seed(json, seed);
        t.adequate += usize::from(id.models_tried[0].adequate);
        for (k, &(term, truth)) in params.iter().enumerate() {
            if let Some(e) = id.fit.get(term) {
                t.counts[k].1 += 1;
                t.counts[k].2 += usize::from(e.lo <= truth && truth <= e.hi);
            }
        }
    }
    eprintln!("{json}: {t:?}");
    t
}

fn assert_covers(t: &Tally) {
    for &(name, resolved, covered) in &t.counts {
        assert!(
            resolved as u64 * 10 >= SEEDS * 9,
            "{name}: resolved in {resolved} of {SEEDS} seeds"
        );
        let share = covered as f64 / resolved as f64;
        assert!(
            (0.55..=0.80).contains(&share),
            "{name}: the 68 % interval covers the truth in {covered} of {resolved} seeds"
        );
    }
}

#[test]
fn arw_flicker_and_rrw_round_trip_and_the_five_term_model_fits() {
    // 10 Hz for 2·10⁵ samples (5.6 h): ARW to τ ≈ 10 s, the flicker floor 0.664·8 = 5.3 °/h
    // over 30–1000 s, the RRW above.
    let json = r#"{"sample_rate_hz": 10, "duration_s": 20000, "gyros": 1,
        "arw_deg_rt_h": 0.3, "bias_instability_deg_h": 8, "rrw_deg_h_rt_h": 40}"#;
    let t = tally(
        json,
        &[
            (Term::AngleRandomWalk, 0.3),
            (Term::BiasInstability, 8.0),
            (Term::RateRandomWalk, 40.0),
        ],
    );
    assert!(
        t.adequate as u64 * 100 >= SEEDS * 95,
        "the five-term model fits {} of {SEEDS} seeds",
        t.adequate
    );
    assert_covers(&t);
}

#[test]
fn angle_quantization_round_trips() {
    // 100 Hz for 600 s. The angle moves about two quantization steps (√12·Q) per sample, so
    // the rounding error is white (with less ARW it is correlated from sample to sample and
    // the white-PM term does not describe it): Q adds a quarter to σ at τ₀ and is resolved by
    // the EDF of the shortest τ.
    let json = r#"{"sample_rate_hz": 100, "duration_s": 600, "gyros": 1,
        "arw_deg_rt_h": 0.5, "angle_quantization_deg": 1e-4}"#;
    let t = tally(
        json,
        &[(Term::Quantization, 1e-4), (Term::AngleRandomWalk, 0.5)],
    );
    assert!(
        t.adequate as u64 * 100 >= SEEDS * 95,
        "the five-term model fits {} of {SEEDS} seeds",
        t.adequate
    );
    assert_covers(&t);
}

#[test]
fn rate_ramp_round_trips() {
    // 10 Hz for 2000 s: R·τ/√2 passes the ARW line near τ = 60 s.
    let json = r#"{"sample_rate_hz": 10, "duration_s": 2000, "gyros": 1,
        "arw_deg_rt_h": 0.1, "rate_ramp_deg_h2": 200}"#;
    let t = tally(
        json,
        &[(Term::RateRamp, 200.0), (Term::AngleRandomWalk, 0.1)],
    );
    assert!(
        t.adequate as u64 * 100 >= SEEDS * 95,
        "the five-term model fits {} of {SEEDS} seeds",
        t.adequate
    );
    assert_covers(&t);
}

#[test]
fn a_gauss_markov_bump_fails_the_five_term_model_and_round_trips() {
    // 10 Hz for 20000 s: a bump of 0.62·30 = 19 °/h near τ = 1.89·40 s over an ARW line at
    // 0.1 °/√h (0.65 °/h at 76 s).
    let json = r#"{"sample_rate_hz": 10, "duration_s": 20000, "gyros": 1,
        "arw_deg_rt_h": 0.1, "gauss_markov_sigma_deg_h": 30, "gauss_markov_time_s": 40}"#;
    let t = tally(
        json,
        &[
            (Term::GaussMarkovSigma, 30.0),
            (Term::GaussMarkovTime, 40.0),
            (Term::AngleRandomWalk, 0.1),
        ],
    );
    assert!(
        t.adequate as u64 * 100 <= SEEDS * 5,
        "the five-term model fits {} of {SEEDS} seeds",
        t.adequate
    );
    assert_covers(&t);
}

#[test]
fn low_pass_filtered_white_noise_fails_the_five_term_model_and_fits_as_gauss_markov() {
    // White rate noise through a first-order low-pass filter of time constant 5τ₀ (a
    // sensor's internal filter): σ(τ) lies below the white line at short τ, which no
    // non-negative sum of the five terms follows. The filtered noise is a first-order
    // Gauss–Markov process of τc = 5τ₀, so that model fits, with τc within 3 of its errors.
    use crate::analysis::allan::testdata::white;
    use crate::analysis::identify::fit::FitModel;
    let tau0 = 0.01;
    let a = libm::exp(-1.0 / 5.0);
    for seed in 0..10 {
        let w = white(200_000, 0.05, 300 + seed);
        let mut y = Vec::with_capacity(w.len());
        let mut state = 0.0;
        for x in w {
            state = a * state + (1.0 - a) * x;
            y.push(state);
        }
        let curve = oadev(crate::record::ser(&y, tau0), &TauGrid::Octave).unwrap();
        let id = identify(&curve, &FitPlan::for_curve(&curve).unwrap()).unwrap();
        let five = id.models_tried[0];
        assert!(!five.adequate, "seed {seed}: {five:?}");
        assert!(
            id.verdict().starts_with("the five-term model does not fit"),
            "{}",
            id.verdict()
        );
        let s = id.fit_summary;
        assert!(
            s.model == FitModel::GaussMarkov && s.adequate,
            "seed {seed}: {s:?}"
        );
        let tc = id.fit.get(Term::GaussMarkovTime).expect("τc resolved");
        assert!(
            (tc.value - 5.0 * tau0).abs() < 3.0 * tc.std_err,
            "seed {seed}: {tc:?}"
        );
    }
}

#[test]
fn a_term_below_two_standard_errors_says_so_in_the_numbers_it_prints() {
    // The flicker record of the round trip with a tenth of its B: where the fit drops B,
    // the note's coefficient is below 2 of its printed standard errors.
    let json = r#"{"sample_rate_hz": 10, "duration_s": 20000, "gyros": 1,
        "arw_deg_rt_h": 0.3, "bias_instability_deg_h": 0.8, "rrw_deg_h_rt_h": 40}"#;
    let mut seen = 0;
    for seed in 0..10 {
        let id = identify_seed(json, seed);
        for u in id.fit.unresolved() {
            if let Reason::NotSignificant { coef, coef_std_err } = u.reason {
                seen += 1;
                assert!(coef < SIGNIFICANCE * coef_std_err, "{u}");
                let text = u.to_string();
                assert!(text.contains(&format!("{}²", u.term.symbol())), "{text}");
            }
        }
    }
    assert!(seen >= 10, "{seen} terms dropped as not significant");
}

#[test]
fn methods_are_named_in_words() {
    let m = Method::SlopeReadout {
        tau_s: 2.56,
        slope: -0.4913,
    };
    assert_eq!(m.to_string(), "slope read-out at τ = 2.56 s, slope −0.49");
    assert_eq!(
        Method::AllanMinimum { tau_s: 40.96 }.to_string(),
        "Allan minimum at τ = 41.0 s"
    );
    assert_eq!(Method::WeightedFit.to_string(), "weighted fit");
}

#[test]
fn on_white_and_flicker_records_the_model_curve_and_the_truth_lie_inside_the_95_intervals() {
    // Issue 25 saw the identified model curve inside the data's 95 % intervals at only
    // 55–75 % of τ on white + flicker records. Over 30 seeds each of an ARW-led, a flicker-led
    // and a 1 kHz record, both the exact curve of what was simulated (white N²/τ plus the
    // flicker bank's own Allan variance) and the fitted model must lie inside at ≥ 92 % of
    // the (seed, τ) points: a 95 % interval misses 5 %, and 570 points tell 92 % from 95 %.
    use crate::analysis::allan::confidence_interval;
    use crate::model::config::PerGyro;
    use crate::sim::flicker::FlickerBank;
    for (rate, secs, arw, bi) in [
        (100.0, 3600.0, 0.3, 8.0),
        (100.0, 7200.0, 0.05, 8.0),
        (1000.0, 600.0, 0.3, 8.0),
    ] {
        let json = format!(
            r#"{{"sample_rate_hz": {rate}, "duration_s": {secs}, "gyros": 1,
            "arw_deg_rt_h": {arw}, "bias_instability_deg_h": {bi}}}"#
        );
        let (n, b) = (
            crate::units::arw_to_internal(arw),
            crate::units::bias_to_internal(bi),
        );
        let (mut points, mut truth_in, mut model_in) = (0usize, 0usize, 0usize);
        for seed in 0..30 {
            let mut cfg = ArrayConfig::from_json(&json).unwrap();
            cfg.seed = seed;
            assert_eq!(cfg.arw_deg_rt_h, PerGyro::Shared(arw));
            let record = crate::sim::simulate(&cfg.validate().unwrap());
            let curve = oadev(record.channel(0), &TauGrid::Octave).unwrap();
            let id = identify(&curve, &FitPlan::for_curve(&curve).unwrap()).unwrap();
            let bank = FlickerBank::new(rate, record.len());
            for (k, &tau) in curve.tau_s.iter().enumerate() {
                let (lo, hi) = confidence_interval(curve.adev[k], curve.edf[k], 0.95);
                let truth = libm::sqrt(n * n / tau + bank.allan_variance(b, curve.m[k]));
                let j = id.model.tau_s.iter().position(|&t| t == tau).unwrap();
                points += 1;
                truth_in += usize::from(lo <= truth && truth <= hi);
                model_in += usize::from(lo <= id.model.adev[j] && id.model.adev[j] <= hi);
            }
        }
        for (what, inside) in [("the truth", truth_in), ("the model", model_in)] {
            assert!(
                inside * 100 >= points * 92,
                "{json}: {what} inside the 95 % interval at {inside} of {points} points"
            );
        }
    }
}
