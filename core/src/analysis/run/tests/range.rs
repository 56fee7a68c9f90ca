//! The run's τ range: the fit identify makes over it, checked bounds, and the fit's verdict
//! in the notes.

use super::*;
use crate::analysis::allan::{oadev, TauGrid};
use crate::analysis::identify::identify_in;
use crate::Catalogue;

/// White rate noise with a sinusoid of period 20 s on it: an Allan curve with a bump the
/// five-term model cannot follow (nor a Gauss–Markov term), at 10 Hz for 2 h.
fn bumpy() -> Record {
    let model = small(0.0, 1);
    let white = crate::sim::simulate(&model);
    let rate = 10.0;
    let y: Vec<f64> = white.channels()[0]
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.05 * libm::sin(2.0 * core::f64::consts::PI * i as f64 / (20.0 * rate)))
        .collect();
    Record::new(rate, vec!["bumpy".into()], vec![y]).unwrap()
}

#[test]
fn a_tau_range_fits_every_output_as_identify_does() {
    let model = small(-0.1, 3);
    let rec = simulate(&model);
    let range = TauRange {
        min_s: Some(1.0),
        max_s: Some(200.0),
    };
    let run = analyse_in(&rec, ModelChoice::Simulated(&model), range).unwrap();
    let plan = measure::plan_of(&rec);
    for (c, (_, y)) in run.channels.iter().zip(rec.series()) {
        let curve = oadev(y, &TauGrid::Octave).unwrap();
        let id = identify_in(&curve, &plan, range).unwrap();
        assert_eq!(c.output.summary.noise, id, "{}", c.name);
        let tau = &id.model.tau_s;
        assert!(tau[0] >= 1.0 && *tau.last().unwrap() <= 200.0, "{tau:?}");
    }
    // The combined outputs are fitted over the same range.
    for c in run.combined.as_ref().unwrap().all() {
        assert_eq!(c.analysis.output.summary.noise.tau_range, range);
    }
    // The whole range is the plain analysis.
    assert_eq!(
        analyse_in(&rec, ModelChoice::Simulated(&model), TauRange::default()).unwrap(),
        analyse(&rec, ModelChoice::Simulated(&model)).unwrap()
    );
}

#[test]
fn a_bad_range_is_refused_naming_its_field() {
    let model = small(-0.1, 2);
    let rec = simulate(&model);
    let cases = [
        (Some(-1.0), None, "tau_min"),
        (None, Some(0.0), "tau_max"),
        (Some(10.0), Some(5.0), "tau_min"),
        (Some(1e6), None, "tau_min"),
        (None, Some(1e-3), "tau_max"),
    ];
    for (min_s, max_s, field) in cases {
        let range = TauRange { min_s, max_s };
        match analyse_in(&rec, ModelChoice::Simulated(&model), range) {
            Err(AnalysisError::TauRange(e)) => {
                assert_eq!(e.kind().name(), field, "{range:?}");
                assert!(e.to_string().starts_with(field), "{e}");
            }
            other => panic!("{range:?}: {other:?}"),
        }
    }
}

#[test]
fn a_model_that_does_not_fit_is_said_in_the_notes_with_identify_s_words() {
    let rec = bumpy();
    let choice = ModelChoice::Identify {
        sqrt_q_omega_deg_h_rt_s: 11_500.0,
        typed_rrw_deg_h_rt_h: None,
    };
    let run = analyse(&rec, choice).unwrap();
    let s = &run.channels[0].output.summary;
    assert!(!s.noise.fit_summary.adequate, "{}", s.noise.verdict());
    // Where to choose a range, for the CLI's user and the page's.
    assert!(
        crate::format::Surface::Cli
            .render(&s.noise.verdict())
            .contains("in the CLI, the τ fields on the page)"),
        "{}",
        s.noise.verdict()
    );
    let note = format!("bumpy: {}", s.fit_statement());
    assert!(
        note.contains("the five-term model does not fit (χ²/dof = "),
        "{note}"
    );
    assert!(run.notes.contains(&note), "{:?}", run.notes);
    // The terms it leaves unresolved are named by the channel's own name too.
    assert!(
        run.notes
            .iter()
            .any(|n| n.starts_with("bumpy: ") && *n != note)
            && !run.notes.iter().any(|n| n.starts_with("gyro 1")),
        "{:?}",
        run.notes
    );
    // On a range where the model fits, the notes hold no verdict.
    let fitting = TauRange {
        min_s: None,
        max_s: Some(2.0),
    };
    let ok = analyse_in(&rec, choice, fitting).unwrap();
    let s = &ok.channels[0].output.summary;
    assert!(s.noise.fit_summary.adequate, "{}", s.noise.verdict());
    assert!(
        !ok.notes.iter().any(|n| n.contains("model does not fit")),
        "{:?}",
        ok.notes
    );
}

#[test]
fn the_noise_density_carries_its_welch_standard_error() {
    let model = small(-0.1, 2);
    let rec = simulate(&model);
    let run = analyse(&rec, ModelChoice::Simulated(&model)).unwrap();
    for (c, (_, y)) in run.channels.iter().zip(rec.series()) {
        let p = psd::welch(y, None).unwrap();
        let nd = psd::level::noise_density_with_error(y, &p, None).unwrap();
        let v = c.output.terms.get(RowTerm::NoiseDensity).unwrap();
        assert_eq!((v.std_err, v.basis), (nd.std_err, measure::Basis::Welch));
        assert!(nd.std_err > 0.0 && nd.std_err < 0.1 * nd.value, "{nd:?}");
    }
}

/// White noise of σ = 1 °/s at 100 Hz for 30 min averaged over `taps` samples (a moving
/// average, as the ADIS16405's Bartlett filter; none at 1), plus a random walk of `walk` °/s
/// per √s, seed `seed`. Its lag-1 autocorrelation is (taps − 1)/taps.
fn low_passed(taps: usize, walk: f64, seed: u64) -> Record {
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};
    let (rate, n) = (100.0, 180_000);
    let mut rng = crate::sim::rng::SimRng::seed_from_u64(seed);
    let e: Vec<f64> = (0..n + taps)
        .map(|_| StandardNormal.sample(&mut rng))
        .collect();
    let mut w = 0.0;
    let y = e
        .windows(taps)
        .take(n)
        .map(|x| {
            let s: f64 = StandardNormal.sample(&mut rng);
            w += walk * s / libm::sqrt(rate);
            x.iter().sum::<f64>() / taps as f64 + w
        })
        .collect();
    Record::new(rate, vec!["lp".into()], vec![y]).unwrap()
}

#[test]
fn a_filtered_output_gets_a_fit_range_by_the_rule_and_its_filter_named() {
    let choice = ModelChoice::Identify {
        sqrt_q_omega_deg_h_rt_s: 11_500.0,
        typed_rrw_deg_h_rt_h: None,
    };
    // Four taps: ρ₁ = 3/4, a first-order filter's with −τ₀/ln ρ₁ ≈ 34.8 ms.
    let run = analyse(&low_passed(4, 0.0, 7), choice).unwrap();
    let noise = &run.channels[0].output.summary.noise;
    assert!(noise.fit_summary.adequate, "{}", noise.verdict());
    let t = noise
        .tau_range
        .min_s
        .unwrap_or_else(|| panic!("no cut: {}", noise.verdict()));
    assert!(t > 0.01 && t < 5.0, "{t}");
    assert_eq!(noise.tau_range.max_s, None);
    assert!(
        noise
            .verdict()
            .starts_with("over the whole curve the five-term model does not fit"),
        "{}",
        noise.verdict()
    );
    // What the rule chose is what the same range asked for gives.
    let asked = analyse_in(&low_passed(4, 0.0, 7), choice, noise.tau_range).unwrap();
    assert_eq!(asked.channels[0].output.summary.noise.fit, noise.fit);
    let named: Vec<_> = run
        .notes
        .iter()
        .filter(|n| n.starts_with("lp: output filtered, correlation time ≈ "))
        .collect();
    assert_eq!(named.len(), 1, "{:?}", run.notes);
    let (ms, se) = correlation_time(named[0]);
    let expected = -10.0 / libm::log(0.75);
    assert!(
        (ms - expected).abs() < 4.0 * se && se < 0.05 * expected,
        "{ms} ± {se} ms, expected {expected}"
    );

    // White noise: no cut, no filter.
    let plain = analyse(&low_passed(1, 0.0, 8), choice).unwrap();
    let noise = &plain.channels[0].output.summary.noise;
    assert_eq!(noise.tau_range, TauRange::default(), "{}", noise.verdict());
    assert!(
        !plain.notes.iter().any(|n| n.contains("output filtered")),
        "{:?}",
        plain.notes
    );

    // The same filter under a drift that makes neighbours alike by itself, slower than a
    // block or faster: no filter claimed from a statistic the drift dominates.
    for walk in [0.05, 2.0] {
        let drifting = analyse(&low_passed(4, walk, 9), choice).unwrap();
        assert!(
            !drifting.notes.iter().any(|n| n.contains("output filtered")),
            "{walk}: {:?}",
            drifting.notes
        );
    }
}

/// The correlation time and its standard error, in ms, of an "output filtered" note.
fn correlation_time(note: &str) -> (f64, f64) {
    let (_, rest) = note.split_once("correlation time ≈ ").unwrap();
    let (value, rest) = rest.split_once(" ± ").unwrap();
    let (se, _) = rest.split_once(" ms").unwrap();
    (value.parse().unwrap(), se.parse().unwrap())
}

#[test]
fn the_correlation_times_standard_error_is_the_spread_of_its_estimates_over_seeds() {
    // Forty 30-min records of one filter: the standard deviation of their correlation times
    // is what each note's standard error claims (within the 11 % a 40-seed spread can tell,
    // and 2.5 times that).
    let (times, errors): (Vec<f64>, Vec<f64>) = (0..40)
        .map(|seed| {
            let r = low_passed(4, 0.0, 100 + seed);
            correlation_time(&super::super::checks::output_filter("lp", r.channel(0)).unwrap())
        })
        .unzip();
    let mean = times.iter().sum::<f64>() / 40.0;
    let sd = libm::sqrt(times.iter().map(|t| (t - mean) * (t - mean)).sum::<f64>() / 39.0);
    let claimed = errors.iter().sum::<f64>() / 40.0;
    assert!(
        (sd / claimed - 1.0).abs() < 0.28,
        "spread {sd} ms, claimed {claimed} ms"
    );
}
