use super::*;
use crate::analysis::array_fit::tests::identified_config;
use crate::analysis::psd;
use crate::model::config::PerGyro;
use crate::record::{envelope, ENVELOPE_BUCKETS};
use crate::sim::simulate;

mod gaps;
mod range;
mod theory_rf;

fn small(rho: f64, gyros: usize) -> ArrayModel {
    let mut c = crate::model::presets::table1(rho);
    c.gyros = gyros;
    c.duration_s = 1200.0;
    c.arw_deg_rt_h = PerGyro::Shared(0.5);
    c.validate().unwrap()
}

#[test]
fn the_run_is_its_parts() {
    let model = small(-0.1, 4);
    let rec = simulate(&model);
    let run = analyse(&rec, ModelChoice::Simulated(&model)).unwrap();
    assert_eq!(run.record.names, rec.names());
    assert_eq!((run.record.gyros, run.record.samples), (4, rec.len()));
    // Each channel is what the measurement of that channel alone gives.
    for (c, (_, y)) in run.channels.iter().zip(rec.series()) {
        let alone = measure::analyse(y, &measure::plan(y.len(), y.period_s())).unwrap();
        assert_eq!(c.output, alone);
        let p = psd::welch(y, None).unwrap();
        assert_eq!(
            c.output.terms.get(RowTerm::NoiseDensity).unwrap().value,
            psd::noise_density(&p, None).unwrap()
        );
    }
    // The single gyro is the mean of the channels' values.
    let mean = |f: fn(&ChannelAnalysis) -> f64| {
        run.channels.iter().map(f).sum::<f64>() / run.channels.len() as f64
    };
    let s = &run.single;
    assert_eq!(
        s.terms.get(RowTerm::Arw).unwrap().value,
        mean(|c| c.output.terms.get(RowTerm::Arw).unwrap().value)
    );
    assert_eq!(
        s.terms.get(RowTerm::BiasDrift).unwrap().value,
        mean(|c| c.output.terms.get(RowTerm::BiasDrift).unwrap().value)
    );
    assert_eq!(
        s.terms.get(RowTerm::NoiseDensity).unwrap().value,
        mean(|c| c.output.terms.get(RowTerm::NoiseDensity).unwrap().value)
    );
    // The combiners' envelopes are those of the fusion module's series, and their RF is the
    // ratio of RRWs.
    let combined = run.combined.as_ref().unwrap();
    for c in combined.all() {
        let y = fusion::fuse(&model, c.combiner, &rec).unwrap();
        assert_eq!(c.envelope, envelope(&y, ENVELOPE_BUCKETS), "{}", c.method);
        let rf = c.rf.get(Reduction::Drift).measured.unwrap();
        let want = s.terms.get(RowTerm::Rrw).unwrap().value
            / c.analysis.output.terms.get(RowTerm::Rrw).unwrap().value;
        assert_eq!(rf.value, want);
        assert!(rf.std_err > 0.0);
    }
    // Theory: for constant ρ the mean is the optimal combination, and both RFs are eq (27).
    let eq27 = theory::reduction_factor_constant_rho(4, -0.1).unwrap();
    for c in combined.all() {
        let t = c.rf.get(Reduction::Drift).theory.unwrap();
        assert!(
            (t / eq27 - 1.0).abs() < 1e-12,
            "{}: {t} vs {eq27}",
            c.method
        );
    }
    // White noise: independent equal gyros gain √N = 2 in ARW through the mean and the
    // optimal combination (c = 1/N for constant ρ), and through the Kalman filter, whose DC
    // weights G(1)·c are c to 1 − G(1) ≈ 1e-7; measured within 3 standard errors.
    for c in combined.all() {
        let t = c.rf.get(Reduction::White).theory.unwrap();
        assert!((t - 2.0).abs() < 1e-6, "{}: {t}", c.method);
        let m = c.rf.get(Reduction::White).measured.unwrap();
        assert!(
            (m.value - 2.0).abs() < 3.0 * m.std_err,
            "{}: {m:?}",
            c.method
        );
    }
    assert_eq!(combined.olc_basis, OlcBasis::RrwCovariance);
    assert_eq!(run.model.as_ref().unwrap().source, ModelSource::Simulated);
    let corr = run.correlation.as_ref().unwrap();
    assert_eq!(corr.truth.as_ref().unwrap()[0][1], -0.1);
    assert!(corr.allan.ok().is_some() && corr.paper.ok().is_some());
}

#[test]
fn an_identified_model_is_the_array_fit_of_the_record() {
    let model = small(0.2, 3);
    let rec = simulate(&model);
    let run = analyse(
        &rec,
        ModelChoice::Identify {
            sqrt_q_omega_deg_h_rt_s: 9000.0,
            typed_rrw_deg_h_rt_h: None,
        },
    )
    .unwrap();
    let used = run.model.as_ref().unwrap();
    assert_eq!(used.source, ModelSource::Identified);
    assert_eq!(used.config, identified_config(&rec, 9000.0).unwrap());
    assert!(run.correlation.as_ref().unwrap().truth.is_none());
    assert!(run.combined.is_some());
}

/// Ten gyros of white noise over two minutes at 120 Hz (a record too short to resolve any
/// RRW): no Kalman filter, but the mean and the optimal combination on the white-noise
/// covariance run, and the mean's ARW falls by √10.
fn short_white_array() -> Record {
    let mut c = crate::model::presets::table1(0.0);
    c.gyros = 10;
    c.sample_rate_hz = 120.0;
    c.duration_s = 120.0;
    c.arw_deg_rt_h = PerGyro::Shared(0.5);
    c.rrw_deg_h_rt_h = PerGyro::Shared(0.0);
    simulate(&c.validate().unwrap())
}

#[test]
fn a_record_without_a_resolved_rrw_still_gets_the_mean_and_the_white_noise_combination() {
    let rec = short_white_array();
    let identify = ModelChoice::Identify {
        sqrt_q_omega_deg_h_rt_s: 11_500.0,
        typed_rrw_deg_h_rt_h: None,
    };
    let run = analyse(&rec, identify).unwrap();
    assert!(run.gain.is_none() && run.model.is_none());
    let c = run.combined.as_ref().unwrap();
    assert!(c.kalman.is_none());
    let why = c.kalman_not_available.as_deref().unwrap();
    assert!(why.contains("rate random walk is not resolved"), "{why}");
    assert_eq!(c.olc_basis, OlcBasis::WhiteNoiseCovariance);
    let olc = c.olc.as_ref().unwrap();
    for o in [&c.mean, olc] {
        // Theory: √10 for ten equal gyros with independent white noise (here the weights are
        // the estimate's, so the optimal combination's theory is at least the mean's).
        let t = o.rf.get(Reduction::White).theory.unwrap();
        assert!(t >= 10f64.sqrt() * (1.0 - 1e-12), "{}: {t}", o.method);
        let m = o.rf.get(Reduction::White).measured.unwrap();
        assert!(
            (m.value - 10f64.sqrt()).abs() < 3.0 * m.std_err,
            "{}: {m:?}",
            o.method
        );
        assert!(
            o.rf.get(Reduction::Drift).measured.is_none()
                && o.rf.get(Reduction::Drift).theory.is_none()
        );
    }
    assert!((c.mean.rf.get(Reduction::White).theory.unwrap() - 10f64.sqrt()).abs() < 1e-12);
    // With the white noise taken as independent the mean's theory is √N whatever the ARWs,
    // so it is exact (no error); the optimal combination's weights carry the ARWs' errors.
    // Both are set against their measurement.
    assert_eq!(c.mean.rf.get(Reduction::White).theory_std_err, None);
    assert!(olc.rf.get(Reduction::White).theory_std_err.unwrap() > 0.0);
    for o in [&c.mean, olc] {
        let v = o.rf.get(Reduction::White).versus_theory.as_ref().unwrap();
        assert_ne!(v.verdict, checks::Verdict::CannotCompare, "{v:?}");
        assert!(o.rf.get(Reduction::Drift).versus_theory.is_none());
    }
    // The mean is the plain average of the gyros.
    let avg: Vec<f64> = (0..rec.len())
        .map(|k| rec.channels().iter().map(|y| y[k]).sum::<f64>() / 10.0)
        .collect();
    let want = envelope(&avg, ENVELOPE_BUCKETS);
    assert_eq!(c.mean.envelope.len(), want.len());
    assert!((c.mean.envelope.iter().zip(&want)).all(|(a, b)| (a - b).abs() < 1e-15));
    let notes = run.notes.join("\n");
    assert!(
        notes.contains("No Kalman filter: ") && notes.contains("RRW"),
        "{notes}"
    );
    assert!(notes.contains("type an RRW"), "{notes}");
    assert!(run.single.std_err_basis.contains("independent"));
}

#[test]
fn a_typed_rrw_completes_the_model_and_says_so() {
    let rec = short_white_array();
    let run = analyse(
        &rec,
        ModelChoice::Identify {
            sqrt_q_omega_deg_h_rt_s: 11_500.0,
            typed_rrw_deg_h_rt_h: Some(600.0),
        },
    )
    .unwrap();
    let used = run.model.as_ref().unwrap();
    assert_eq!(used.config.rrw_deg_h_rt_h, PerGyro::Each(vec![600.0; 10]));
    assert!(
        used.assumed
            .iter()
            .any(|a| a.contains("600 °/h/√h as typed")),
        "{:?}",
        used.assumed
    );
    assert!(
        used.assumed.iter().any(|a| a.contains("taken as 0")),
        "{:?}",
        used.assumed
    );
    let c = run.combined.as_ref().unwrap();
    assert!(c.kalman.is_some() && c.olc.is_some());
    assert_eq!(c.olc_basis, OlcBasis::RrwCovariance);
    assert!(run.notes.iter().any(|n| n.starts_with("Filter model: ")));
}

#[test]
fn one_channel_is_filtered_with_a_model_and_not_combined_without() {
    let model = small(0.0, 1);
    let rec = simulate(&model);
    let run = analyse(&rec, ModelChoice::Simulated(&model)).unwrap();
    assert!(run.correlation.is_none() && run.gain.is_some());
    assert!(run.combined.as_ref().unwrap().kalman.is_some());
    let mut c = crate::model::presets::table1(0.0);
    c.gyros = 1;
    c.duration_s = 120.0;
    c.rrw_deg_h_rt_h = PerGyro::Shared(0.0);
    let rec = simulate(&c.validate().unwrap());
    let identify = ModelChoice::Identify {
        sqrt_q_omega_deg_h_rt_s: 11_500.0,
        typed_rrw_deg_h_rt_h: None,
    };
    assert!(analyse(&rec, identify).unwrap().combined.is_none());
}

#[test]
fn channels_serialize_by_name_in_record_order() {
    let model = small(0.0, 3);
    let sim = simulate(&model);
    let names = vec!["z".into(), "a".into(), "m".into()];
    let rec = Record::new(sim.sample_rate_hz(), names, sim.channels().to_vec()).unwrap();
    let run = analyse(&rec, ModelChoice::Given(&model)).unwrap();
    let json = serde_json::to_string(&run).unwrap();
    let at = |name: &str| {
        json.find(&format!("\"{name}\":{{\"name\":\"{name}\""))
            .unwrap()
    };
    assert!(json.contains("\"channels\":{\"z\":"));
    assert!(at("z") < at("a") && at("a") < at("m"));
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    for key in ["mean", "olc", "kalman"] {
        assert!(
            v["combined"][key]["rrw_deg_h_rt_h"]["std_err"].is_number(),
            "{key}"
        );
    }
    assert_eq!(v["model"]["source"], "given");
}

#[test]
fn a_channel_that_cannot_be_analysed_is_named() {
    let model = small(0.0, 2);
    let sim = simulate(&model);
    let channels = vec![sim.channels()[0].clone(), vec![1.0; sim.len()]];
    let rec = Record::new(
        sim.sample_rate_hz(),
        vec!["gyro_1".into(), "flat".into()],
        channels,
    )
    .unwrap();
    let e = analyse(&rec, ModelChoice::Given(&model)).unwrap_err();
    assert!(e.to_string().starts_with("flat: "), "{e}");
}

/// The theory RF of an identified model carries the uncertainty of its estimates: over 16
/// seeds of a 4-gyro array, the mean standard error is within 0.5–2 of the spread of the
/// theory RF itself (16 seeds estimate a spread to about ±18 %), and a simulated model's
/// theory has none.
#[test]
fn an_identified_theory_rf_has_the_spread_of_its_estimates() {
    let identify = ModelChoice::Identify {
        sqrt_q_omega_deg_h_rt_s: 11_500.0,
        typed_rrw_deg_h_rt_h: None,
    };
    let (mut rf, mut se) = (Vec::new(), Vec::new());
    for seed in 0..16 {
        let mut c = crate::model::presets::table1(-0.1);
        c.gyros = 4;
        c.duration_s = 3600.0;
        c.seed = 300 + seed;
        let rec = simulate(&c.validate().unwrap());
        let run = analyse(&rec, identify).unwrap();
        let olc = run.combined.unwrap().olc.unwrap();
        rf.push(olc.rf.get(Reduction::Drift).theory.unwrap());
        se.push(olc.rf.get(Reduction::Drift).theory_std_err.unwrap());
    }
    let n = rf.len() as f64;
    let m = rf.iter().sum::<f64>() / n;
    let spread = (rf.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let mean_se = se.iter().sum::<f64>() / n;
    assert!(
        (0.5..2.0).contains(&(mean_se / spread)),
        "mean se {mean_se} vs spread {spread} (RF {m})"
    );
    let model = small(-0.1, 4);
    let run = analyse(&simulate(&model), ModelChoice::Simulated(&model)).unwrap();
    assert!(run
        .combined
        .unwrap()
        .olc
        .unwrap()
        .rf
        .get(Reduction::Drift)
        .theory_std_err
        .is_none());
}

/// `gyroarray correlate` and the run analysis assemble the RRW correlation in one place, so
/// on one record (small enough for the run's budget to give the CLI's default bootstrap runs)
/// both methods' estimates, bootstrap errors included, are the same.
#[test]
fn correlate_and_the_run_give_one_correlation() {
    use correlation::{correlate, CorrelationMethod, BOOTSTRAP_RUNS};
    let model = small(-0.1, 3);
    let rec = simulate(&model);
    assert_eq!(
        correlation::bootstrap_runs_within_budget(rec.gyros() * rec.len()),
        Some(BOOTSTRAP_RUNS)
    );
    let run = analyse(&rec, ModelChoice::Simulated(&model)).unwrap();
    let in_run = run.correlation.unwrap();
    for (method, estimated) in [
        (CorrelationMethod::Paper, &in_run.paper),
        (CorrelationMethod::Allan, &in_run.allan),
    ] {
        let alone = correlate(&rec, method, BOOTSTRAP_RUNS).unwrap();
        assert_eq!(&alone.estimate, estimated, "{method}");
        let est = estimated.ok().expect("the record resolves an estimate");
        assert!(est.std_err.is_some(), "{method}: {}", est.std_err_basis);
    }
}

/// A filter that cannot be designed costs only the filter: a √q_ω so small that the DC gain
/// q_ω/(q_ω + D_vg) is below 1/√2 leaves every channel, the mean and the optimal combination,
/// and says why there is no Kalman virtual gyro, naming the √q_ω from which the filter has a
/// bandwidth: D_vg/(√2 − 1) for three independent gyros of RRW K is K²/(3(√2 − 1)).
#[test]
fn a_filter_without_a_bandwidth_costs_only_the_kalman_virtual_gyro() {
    let with_sqrt_q = |sqrt_q: f64| {
        let mut c = crate::model::presets::table1(0.0);
        c.gyros = 3;
        c.duration_s = 1200.0;
        c.arw_deg_rt_h = PerGyro::Shared(0.5);
        c.filter.sqrt_q_omega_deg_h_rt_s = sqrt_q;
        c.validate().unwrap()
    };
    let k = units::rrw_to_internal(600.0);
    let lift = units::q_omega_from_internal(k * k / 3.0 / (core::f64::consts::SQRT_2 - 1.0));
    // Just above it the filter has a bandwidth, just below it has none.
    assert!(fusion::gain_report(&with_sqrt_q(1.01 * lift), 0).is_ok());
    let e = fusion::gain_report(&with_sqrt_q(0.99 * lift), 0).unwrap_err();
    assert!(
        matches!(e, FusionError::Freq(FreqError::DcGainBelowHalfPower { .. })),
        "{e}"
    );
    let model = with_sqrt_q(0.5 * lift);
    let rec = simulate(&model);
    let run = analyse(&rec, ModelChoice::Given(&model)).unwrap();
    assert_eq!(run.channels.len(), 3);
    assert!(run.gain.is_none());
    let c = run.combined.as_ref().unwrap();
    assert!(c.kalman.is_none() && c.olc.is_some());
    assert_eq!(c.olc_basis, OlcBasis::RrwCovariance);
    let why = c.kalman_not_available.as_deref().unwrap();
    assert!(why.contains("not available"), "{why}");
    assert!(
        why.contains(&format!("above {} °/h/√s", crate::format::sig(lift, 3))),
        "{why}"
    );
    // Words for a reader: no config key or internal name.
    assert!(!why.contains("q_omega") && !why.contains("--"), "{why}");
    assert!(run.notes.iter().any(|n| n == why), "{:?}", run.notes);
    // The optimal combination's theory still comes from the model: eq 27 with ρ = 0, √3.
    let rf = c
        .olc
        .as_ref()
        .unwrap()
        .rf
        .get(Reduction::Drift)
        .theory
        .unwrap();
    assert!((rf - 3f64.sqrt()).abs() < 1e-12, "{rf}");
}

/// A record in motion is analysed, and the first notes say that each channel does not look
/// static and why; the same array at rest gets no such warning.
#[test]
fn a_record_in_motion_is_warned_about_first() {
    let still = small(0.0, 2);
    let run = analyse(&simulate(&still), ModelChoice::Simulated(&still)).unwrap();
    assert!(run.not_static.is_empty(), "{:?}", run.not_static);
    let mut config = still.config().clone();
    config.input = crate::model::config::InputProfile::Sine {
        amplitude_deg_s: 30.0,
        frequency_hz: 0.5,
        phase_deg: 0.0,
        offset_deg_s: 0.0,
    };
    let moving = config.validate().unwrap();
    let run = analyse(&simulate(&moving), ModelChoice::Simulated(&moving)).unwrap();
    assert_eq!(run.not_static.len(), 2);
    for (n, note) in run.not_static.iter().zip(&run.notes) {
        assert_eq!(&n.statement, note);
        assert!(
            note.contains("Allan analysis assumes a sensor at rest"),
            "{note}"
        );
    }
}
