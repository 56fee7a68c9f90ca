use super::*;
use crate::model::config::PerGyro;
use crate::sim::simulate;

fn config(gyros: usize) -> ArrayConfig {
    let mut c = crate::model::presets::table1(0.0);
    c.gyros = gyros;
    c.duration_s = 1200.0;
    c.arw_deg_rt_h = PerGyro::Shared(0.5);
    c
}

/// White noise and a random walk, the model the prediction has in closed form: every row,
/// gyros and combiners, agrees with its own noise density within three standard errors.
#[test]
fn a_record_of_the_model_s_noise_agrees_with_its_noise_density() {
    let model = config(3).validate().unwrap();
    let run = analyse(&simulate(&model), ModelChoice::Simulated(&model)).unwrap();
    let combined = run.combined.as_ref().unwrap();
    let rows = combined
        .all()
        .into_iter()
        .map(|c| &c.analysis)
        .chain(&run.channels);
    let mut checked = 0;
    for r in rows {
        let c = r.noise_density_check.as_ref().unwrap();
        assert!(c.agrees && c.statement.is_none(), "{}: {c:?}", r.name);
        checked += 1;
    }
    assert_eq!(checked, 6);
}

/// A sensor that low-passes its output (a 4-sample moving average, as the ADIS16405's
/// Bartlett filter does): above the filter's corner the spectrum falls below the white noise
/// the Allan curve reads at τ ≥ 1 s, and the row says so. At 10 Hz the average's |H|² over
/// 10–40 % of Nyquist is at most 0.8, so the measured density is well below the prediction.
#[test]
fn a_filtered_sensor_s_noise_density_disagrees_with_its_allan_terms() {
    let mut c = config(2);
    c.rrw_deg_h_rt_h = PerGyro::Shared(60.0);
    let rec = simulate(&c.validate().unwrap());
    let filtered: Vec<Vec<f64>> = rec
        .channels()
        .iter()
        .map(|y| {
            (0..y.len())
                .map(|k| y[k.saturating_sub(3)..=k].iter().sum::<f64>() / (k.min(3) + 1) as f64)
                .collect()
        })
        .collect();
    let rec = Record::new(rec.sample_rate_hz(), rec.names().to_vec(), filtered).unwrap();
    let run = analyse(
        &rec,
        ModelChoice::Identify {
            sqrt_q_omega_deg_h_rt_s: 11_500.0,
            typed_rrw_deg_h_rt_h: None,
        },
    )
    .unwrap();
    for ch in &run.channels {
        let c = ch.noise_density_check.as_ref().unwrap();
        assert!(!c.agrees && c.z < -DISAGREE_Z, "{}: {c:?}", ch.name);
        let said = c.statement.as_ref().unwrap();
        assert!(said.contains("low-pass filter"), "{said}");
        assert!(run.notes.contains(said), "{:?}", run.notes);
    }
}

/// Weights that minimise the drift need not minimise the white noise. Two gyros with RRW
/// 600 and 1200 °/h/√h (independent) get c ∝ 1/K², c = (0.8, 0.2); with ARW 2.0 and 0.2 °/√h
/// the combination's ARW is √(0.8²·2² + 0.2²·0.2²) = 1.6004 °/√h against the mean's
/// √(2² + 0.2²)/2 = 1.0050: the optimal combination shows the larger ARW, with the reason.
#[test]
fn an_optimal_combination_worse_than_the_mean_says_why() {
    let mut c = config(2);
    c.arw_deg_rt_h = PerGyro::Each(vec![2.0, 0.2]);
    c.rrw_deg_h_rt_h = PerGyro::Each(vec![600.0, 1200.0]);
    let model = c.validate().unwrap();
    let run = analyse(&simulate(&model), ModelChoice::Simulated(&model)).unwrap();
    let combined = run.combined.as_ref().unwrap();
    let olc = combined.olc.as_ref().unwrap();
    let arw = *olc.analysis.output.terms.get(RowTerm::Arw).unwrap();
    let mean_arw = *combined
        .mean
        .analysis
        .output
        .terms
        .get(RowTerm::Arw)
        .unwrap();
    assert!((arw.value - 1.6004).abs() < 5.0 * arw.std_err, "{arw:?}");
    assert!(
        (mean_arw.value - 1.0050).abs() < 5.0 * mean_arw.std_err,
        "{mean_arw:?}"
    );
    let worse: Vec<_> = olc
        .worse_than_mean
        .iter()
        .filter(|w| w.term == Term::AngleRandomWalk)
        .collect();
    let [w] = worse[..] else {
        panic!("{:?}", olc.worse_than_mean)
    };
    assert!(w.z > 2.0, "{w:?}");
    assert!(
        w.reason.contains("minimise the RRW (drift), not the ARW"),
        "{}",
        w.reason
    );
    assert!(run.notes.contains(&w.reason));
    // The mean and the Kalman filter carry no such verdict.
    assert!(combined.mean.worse_than_mean.is_empty());
}

/// A measured RF of 1.0 ± 0.1 against an exact theory agrees up to three standard errors
/// away and differs beyond, with a note; against a theory with an error the two errors add
/// in quadrature; a theory whose inputs have no error cannot be compared, and says why.
#[test]
fn a_measured_value_agrees_or_differs_with_its_theory_by_both_errors() {
    let m = Value {
        value: 1.0,
        std_err: 0.1,
        basis: measure::Basis::Fit,
    };
    let check = |t: f64, s: Spread| versus_theory("row", "RF", Some(&m), Some(t), &s).unwrap();
    let near = check(1.29, Spread::Exact);
    assert_eq!(near.verdict, Verdict::Agrees);
    assert!(near.statement.is_none());
    let far = check(1.31, Spread::Exact);
    assert_eq!(far.verdict, Verdict::Differs);
    assert!(far
        .statement
        .unwrap()
        .contains("differ by 3.1 standard errors"));
    // √(0.1² + 0.1²) = 0.141: 0.41 away is 2.9 of those.
    assert_eq!(check(1.41, Spread::StdErr(0.1)).verdict, Verdict::Agrees);
    assert_eq!(check(1.43, Spread::StdErr(0.1)).verdict, Verdict::Differs);
    let unknown = check(1.0, Spread::Unknown("ρ has no error".into()));
    assert_eq!(unknown.verdict, Verdict::CannotCompare);
    assert_eq!(unknown.z, None);
    assert!(unknown.statement.unwrap().contains("ρ has no error"));
    assert!(versus_theory("row", "RF", None, Some(1.0), &Spread::Exact).is_none());
}
