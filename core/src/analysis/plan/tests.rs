use super::*;
use crate::analysis::allan::oadev;
use crate::analysis::correlation::allan_method;
use crate::analysis::identify::fit_in;
use crate::model::config::ArrayConfig;
use crate::sim::simulate;

fn config(json: &str) -> ArrayConfig {
    ArrayConfig::from_json(json).unwrap()
}

/// The plan of `term` for the output `target` alone, over every τ.
fn plan1(m: &ArrayModel, term: PlanTerm, precision: f64) -> Result<Plan, PlanError> {
    let target = match term {
        PlanTerm::Rho => Target::Pair(1, 0),
        _ => Target::Gyro(0),
    };
    let range = TauRange::default();
    plan_in(m, term, target, precision, range, &mut PlanCache::default())
}

/// Mean reported standard error and spread of the estimates of `term` of `target` over
/// `seeds` simulated records of the planned length, fitted over `range` as the analysis
/// fits, and how many records did not resolve it.
fn achieved(
    mut c: ArrayConfig,
    term: PlanTerm,
    target: Target,
    range: TauRange,
    samples: usize,
    seeds: u64,
) -> (f64, f64, usize) {
    c.duration_s = samples as f64 / c.sample_rate_hz;
    let (mut est, mut se, mut unresolved) = (Vec::new(), Vec::new(), 0);
    for seed in 0..seeds {
        c.seed = 7000 + seed;
        let model = c.validate().unwrap();
        let rec = simulate(&model);
        let (v, s) = if let Target::Pair(i, j) = target {
            let e = allan_method(&rec).unwrap();
            (e.rho(i, j).unwrap(), e.std_err.unwrap()[i][j])
        } else {
            let combined;
            let y = match target {
                Target::Gyro(i) => rec.channel(i),
                _ => {
                    let w = combined_weights(&model);
                    combined = crate::fusion::combine::weighted_sum(w.as_slice(), &rec).unwrap();
                    crate::record::Series::at_rate("combined", &combined, c.sample_rate_hz).unwrap()
                }
            };
            let curve = oadev(y, &TauGrid::Octave).unwrap();
            let plan = FitPlan::for_series(y, &TauGrid::Octave);
            let (terms, _) = fit_in(&curve, &plan, range).unwrap();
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
    let m = config(json).validate().unwrap();
    let p = plan1(&m, term, precision).unwrap();
    let target = match term {
        PlanTerm::Rho => Target::Pair(1, 0),
        _ => Target::Gyro(0),
    };
    check_output(json, term, target, TauRange::default(), &p);
    p
}

/// [`check`] of the plan `p` of `term` for `target` over `range`.
fn check_output(json: &str, term: PlanTerm, output: Target, range: TauRange, p: &Plan) {
    let c = config(json);
    let precision = p.precision;
    let samples = p.samples.expect("a length is found");
    let target = if term.relative() {
        precision * p.value.abs()
    } else {
        precision
    };
    let predicted = p.std_err.unwrap();
    assert!(predicted <= target && predicted > 0.8 * target, "{p:?}");
    assert!(p.notes.is_empty(), "{p:?}");
    let (se, spread, unresolved) = achieved(c, term, output, range, samples, 40);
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
    let p = plan1(&m, PlanTerm::Rrw, 0.3).unwrap();
    let limit = 1.0 / (2.0 * (SIGNIFICANCE + Z95_ONE_SIDED));
    assert!(p.std_err.unwrap() <= limit * p.value, "{p:?}");
    assert!(
        p.notes[0].starts_with("the length is set by resolving the term"),
        "{p:?}"
    );
    let fine = plan1(&m, PlanTerm::Rrw, limit * 0.999).unwrap();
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
    let d = |p: f64| plan1(&m, PlanTerm::Arw, p).unwrap().duration_s.unwrap();
    let ratio = d(0.025) / d(0.05);
    assert!((3.0..5.5).contains(&ratio), "{ratio}");
}

#[test]
fn impossible_plans_say_why() {
    let m = config(ARRAY).validate().unwrap();
    assert_eq!(
        plan(&m, PlanTerm::Arw, 0.0, TauRange::default())
            .unwrap_err()
            .to_string(),
        "precision: 0 is not allowed; give a standard error between 0 and 1 (exclusive), e.g. 0.05 for 5 %"
    );
    assert_eq!(
        plan(&m, PlanTerm::BiasInstability, 0.1, TauRange::default())
            .unwrap_err()
            .to_string(),
        "term bi: the model's bias instability of gyro 1 is zero; there is nothing to estimate"
    );
    let one = config(r#"{"sample_rate_hz": 10, "duration_s": 10, "gyros": 1}"#)
        .validate()
        .unwrap();
    assert!(plan(&one, PlanTerm::Rho, 0.1, TauRange::default()).is_err());
    let backwards = TauRange {
        min_s: Some(10.0),
        max_s: Some(1.0),
    };
    assert!(plan(&m, PlanTerm::Arw, 0.1, backwards)
        .unwrap_err()
        .to_string()
        .starts_with("tau range: τ from 10 s to 1 s is not a range"));
    crate::catalogue::check_round_trip::<PlanTerm>();
}

/// [`predicted_std_err`] with a kept cache.
fn kept(m: &ArrayModel, term: PlanTerm, samples: usize, cache: &mut PlanCache) -> Option<f64> {
    let target = match term {
        PlanTerm::Rho => Target::Pair(1, 0),
        _ => Target::Gyro(0),
    };
    predicted_std_err_in(m, term, target, samples, TauRange::default(), cache)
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
            let kept = kept(&model, term, samples, &mut cache);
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
        kept(&other, PlanTerm::Arw, 5_000, &mut cache).map(f64::to_bits),
        predicted_std_err(&other, PlanTerm::Arw, 5_000).map(f64::to_bits)
    );
    // So does another model at the same rate: its fits are not the first model's.
    c.arw_deg_rt_h = crate::model::config::PerGyro::Shared(2.0);
    let third = c.validate().unwrap();
    let fresh = predicted_std_err(&third, PlanTerm::Arw, 5_000);
    assert_ne!(fresh, predicted_std_err(&other, PlanTerm::Arw, 5_000));
    assert_eq!(
        kept(&third, PlanTerm::Arw, 5_000, &mut cache).map(f64::to_bits),
        fresh.map(f64::to_bits)
    );
}

/// Three unequal gyros with correlated drifts.
const UNEQUAL: &str = r#"{"sample_rate_hz": 10, "duration_s": 10, "gyros": 3,
    "arw_deg_rt_h": [0.3, 0.5, 0.8], "rrw_deg_h_rt_h": [20, 30, 45],
    "bias_instability_deg_h": 0, "rrw_correlation": -0.2}"#;

/// Every gyro and the combined output are planned, each for its own term: the gyros' values
/// are the model's, the combined output's are cᵀRc and cᵀQ_bc with the optimal weights, a
/// noisier gyro needs a longer record for its RRW, and the array's record is the longest of
/// them. ρ is planned for each of the three pairs.
#[test]
fn every_output_is_planned_and_the_record_meets_them_all() {
    let m = config(UNEQUAL).validate().unwrap();
    let p = plan(&m, PlanTerm::Rrw, 0.1, TauRange::default()).unwrap();
    let names: Vec<&str> = p.outputs.iter().map(|o| o.output.as_str()).collect();
    assert_eq!(
        names,
        ["gyro 1", "gyro 2", "gyro 3", "combined (optimal weights)"]
    );
    for (o, k) in p.outputs.iter().zip([20.0, 30.0, 45.0]) {
        assert!((o.value / k - 1.0).abs() < 1e-12, "{o:?}");
    }
    let c = theory::optimal_weights(&m.rrw_covariance()).unwrap();
    let d_vg = theory::d_vg(&m.rrw_covariance()).unwrap();
    let combined = &p.outputs[3];
    assert!((combined.value / units::rrw_from_internal(d_vg.sqrt()) - 1.0).abs() < 1e-12);
    let arw = plan(&m, PlanTerm::Arw, 0.1, TauRange::default()).unwrap();
    let n: Vec<f64> = [0.3, 0.5, 0.8].map(units::arw_to_internal).to_vec();
    let white: f64 = c.iter().zip(&n).map(|(w, x)| (w * x).powi(2)).sum();
    assert!((arw.outputs[3].value / units::arw_from_internal(white.sqrt()) - 1.0).abs() < 1e-12);
    let longest = p.outputs.iter().map(|o| o.samples.unwrap()).max().unwrap();
    assert_eq!(p.samples, Some(longest));
    let who = p
        .outputs
        .iter()
        .find(|o| o.samples == Some(longest))
        .unwrap();
    assert_eq!(p.longest.as_deref(), Some(who.output.as_str()));
    assert!(
        p.text
            .contains(&format!("{} needs the longest", who.output)),
        "{}",
        p.text
    );
    let rho = plan(&m, PlanTerm::Rho, 0.1, TauRange::default()).unwrap();
    let pairs: Vec<&str> = rho.outputs.iter().map(|o| o.output.as_str()).collect();
    assert_eq!(pairs, ["gyros 1–2", "gyros 1–3", "gyros 2–3"]);
    assert_eq!(p.table().rows.len(), 4);
    // Equal pairs need equal lengths, and the first of them is named.
    let mut eq = config(UNEQUAL);
    eq.arw_deg_rt_h = crate::model::config::PerGyro::Shared(0.5);
    eq.rrw_deg_h_rt_h = crate::model::config::PerGyro::Shared(20.0);
    let rho = plan(
        &eq.validate().unwrap(),
        PlanTerm::Rho,
        0.1,
        TauRange::default(),
    )
    .unwrap();
    assert!(
        rho.outputs.iter().all(|o| o.samples == rho.samples),
        "{rho:?}"
    );
    assert_eq!(rho.longest.as_deref(), Some("gyros 1–2"));
}

/// The combined output's RRW and gyro 3's ARW, planned and then simulated: each record of
/// the planned length gives the precision promised, as [`check`] does for gyro 1.
#[test]
fn the_combined_output_and_the_last_gyro_get_what_they_were_promised() {
    let m = config(UNEQUAL).validate().unwrap();
    let every = TauRange::default();
    let p = plan(&m, PlanTerm::Rrw, 0.1, every).unwrap();
    check_output(
        UNEQUAL,
        PlanTerm::Rrw,
        Target::Combined,
        every,
        &p.outputs[3],
    );
    let p = plan(&m, PlanTerm::Arw, 0.05, every).unwrap();
    check_output(
        UNEQUAL,
        PlanTerm::Arw,
        Target::Gyro(2),
        every,
        &p.outputs[2],
    );
}

/// A τ range changes the plan and is kept by it: the RRW fitted only from τ = 2 s up (the
/// white noise's points left out) needs another length, and records of that length fitted
/// over the same range give the precision promised.
#[test]
fn a_tau_range_is_planned_for_and_achieved() {
    let m = config(ARRAY).validate().unwrap();
    let range = TauRange {
        min_s: Some(2.0),
        max_s: None,
    };
    let every = plan(&m, PlanTerm::Rrw, 0.1, TauRange::default()).unwrap();
    let p = plan(&m, PlanTerm::Rrw, 0.1, range).unwrap();
    assert_eq!(p.tau_range, range);
    assert_ne!(p.outputs[0].samples, every.outputs[0].samples);
    check_output(ARRAY, PlanTerm::Rrw, Target::Gyro(0), range, &p.outputs[0]);
    let rho = plan(&m, PlanTerm::Rho, 0.1, range).unwrap();
    assert!(rho
        .notes
        .iter()
        .any(|n| n.starts_with("the τ range does not apply to ρ")));
}
