use super::*;
use crate::analysis::run::{analyse, ModelChoice, RowTerm};
use crate::fusion::kf::testutil::{log_uniform, normal, rng};
use crate::model::config::{ArrayConfig, PerGyro};
use crate::model::presets;
use crate::record::{default_names, ser};
use crate::sim::simulate;
use rand::RngExt;

/// One gyro at 100 Hz with white noise, flicker (bias instability) and RRW, `samples` long.
fn drifting(seed: u64, samples: usize) -> ArrayConfig {
    let mut c = presets::table1(0.0);
    c.gyros = 1;
    c.seed = seed;
    c.sample_rate_hz = 100.0;
    c.duration_s = samples as f64 / c.sample_rate_hz;
    c.arw_deg_rt_h = PerGyro::Shared(0.5);
    c.bias_instability_deg_h = PerGyro::Shared(5.0);
    c.rrw_deg_h_rt_h = PerGyro::Shared(20.0);
    c
}

/// The white noise's standard deviation per sample, °/s: ND·√(f_s/2) with ND = √2·ARW.
fn white_std(c: &ArrayConfig, arw_deg_rt_h: f64) -> f64 {
    let nd = crate::units::noise_density_from_arw(crate::units::arw_to_internal(arw_deg_rt_h));
    nd * libm::sqrt(c.sample_rate_hz / 2.0)
}

/// `y` with `n` spikes of 20–200 σ (log-uniform, either sign) at distinct random samples
/// at least 3 apart and off both ends; the spikes' indices, sorted.
fn inject(y: &mut [f64], n: usize, sigma: f64, seed: u64) -> Vec<usize> {
    let mut r = rng(seed);
    let mut at: Vec<usize> = Vec::new();
    while at.len() < n {
        let k = r.random_range(1..y.len() - 1);
        if at.iter().all(|&j| j.abs_diff(k) >= 3) {
            let sign = if r.random::<bool>() { 1.0 } else { -1.0 };
            y[k] += sign * log_uniform(&mut r, 20.0, 200.0) * sigma;
            at.push(k);
        }
    }
    at.sort_unstable();
    at
}

#[test]
fn the_median_is_the_sorted_middle_value() {
    let mut r = rng(3);
    for n in 1..60 {
        let v: Vec<f64> = (0..n).map(|_| normal(&mut r)).collect();
        let mut sorted = v.clone();
        sorted.sort_by(f64::total_cmp);
        assert_eq!(median(&mut v.clone()), Some(sorted[n / 2]), "n = {n}");
    }
    assert_eq!(median(&mut []), None);
}

#[test]
fn the_scale_is_the_sorted_median_of_the_absolute_deviations() {
    let sorted_middle = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mut r = rng(5);
    for n in [1, 2, 7, 100, 80_001] {
        let v: Vec<f64> = (0..n).map(|_| (10.0 * normal(&mut r)).round()).collect();
        let m = sorted_middle(v.clone());
        let mad = sorted_middle(v.iter().map(|x| (x - m).abs()).collect());
        let got = median_and_scale(|| v.iter().copied()).unwrap();
        assert_eq!(got, (m, 1.4826 * mad), "n = {n}");
    }
    assert_eq!(median_and_scale(core::iter::empty), None);
}

#[test]
fn the_scale_of_gaussian_noise_is_its_standard_deviation() {
    // 1.4826·MAD estimates σ with standard error about 1.166·σ/√n (MAD's efficiency 37 %).
    let n: usize = 100_000;
    let mut r = rng(4);
    let v: Vec<f64> = (0..n).map(|_| 3.0 + 2.0 * normal(&mut r)).collect();
    let (m, s) = median_and_scale(|| v.iter().copied()).unwrap();
    let se = 1.166 * 2.0 / libm::sqrt(n as f64);
    assert!((s - 2.0).abs() < 5.0 * se, "{s}");
    assert!(
        (m - 3.0).abs() < 5.0 * 1.2533 * 2.0 / libm::sqrt(n as f64),
        "{m}"
    );
}

#[test]
fn spikes_in_drifting_noise_are_found() {
    // 50 spikes of 20–200 σ_w in each of four 10⁶-sample records: at least 95 % found, and
    // nothing else flagged.
    let (mut found, mut injected) = (0, 0);
    for seed in 1..=4 {
        let config = drifting(seed, 1_000_000);
        let sigma = white_std(&config, 0.5);
        let rec = simulate(&config.validate().unwrap());
        let mut y = rec.channels()[0].clone();
        let at = inject(&mut y, 50, sigma, 100 + seed);
        let flagged = find(ser(&y, 0.01));
        let extra: Vec<_> = flagged.iter().filter(|k| !at.contains(k)).collect();
        assert!(extra.is_empty(), "seed {seed}: {extra:?}");
        found += flagged.len();
        injected += at.len();
    }
    assert!(
        found as f64 >= 0.95 * injected as f64,
        "{found} of {injected}"
    );
}

#[test]
fn drifting_noise_without_spikes_has_none() {
    // The rule's false-alarm rate is 2.6·10⁻¹² a sample: none in four records of 10⁶, nor in
    // Table 1's record, whose rate random walk dominates from about a second.
    for seed in 1..=4 {
        let rec = simulate(&drifting(seed, 1_000_000).validate().unwrap());
        assert_eq!(find(rec.channel(0)), Vec::<usize>::new(), "seed {seed}");
    }
    let rec = simulate(&presets::table1(0.0).validate().unwrap());
    for (name, y) in rec.series() {
        assert_eq!(find(y), Vec::<usize>::new(), "{name}");
    }
}

#[test]
fn a_wide_spike_is_found_whole_and_a_step_is_not_a_spike() {
    let mut r = rng(5);
    let mut y: Vec<f64> = (0..2000).map(|_| normal(&mut r)).collect();
    for v in &mut y[700..703] {
        *v += 50.0;
    }
    assert_eq!(find(ser(&y, 1.0)), [700, 701, 702]);
    // A slow excursion far beyond the noise, reached without a jump.
    let mut ramp = y.clone();
    for v in &mut ramp[700..703] {
        *v -= 50.0;
    }
    for (k, v) in ramp[1000..1400].iter_mut().enumerate() {
        *v += 40.0 * libm::sin(core::f64::consts::PI * k as f64 / 400.0);
    }
    assert_eq!(find(ser(&ramp, 1.0)), Vec::<usize>::new());
}

#[test]
fn a_spike_next_to_a_gap_is_judged_within_its_stretch() {
    let mut r = rng(6);
    let mut y: Vec<f64> = (0..3000).map(|_| normal(&mut r)).collect();
    y[1500] += 40.0;
    y[2000] += 40.0;
    let gaps = [Gap {
        at: 1500,
        missing: 7,
    }];
    let s = ser(&y, 1.0).with_gaps(&gaps).unwrap();
    // Sample 1500 starts a stretch: it has no difference into it, and the one out of it
    // marks it.
    assert_eq!(find(s), [1500, 2000]);
}

#[test]
fn removing_samples_makes_gaps_and_keeps_every_time() {
    let y: Vec<f64> = (0..10u8).map(f64::from).collect();
    let rec = Record::new(2.0, default_names(1), vec![y])
        .unwrap()
        .with_gaps(vec![Gap { at: 6, missing: 2 }])
        .unwrap();
    let out = without(&rec, 0, &[0, 3, 4, 5, 9]).unwrap();
    assert_eq!(out.channels()[0], [1.0, 2.0, 6.0, 7.0, 8.0]);
    // Samples 3–5 and the gap before 6 make one gap of five.
    assert_eq!(out.gaps(), [Gap { at: 2, missing: 5 }]);
    for (j, k) in [1, 2, 6, 7, 8].into_iter().enumerate() {
        assert_eq!(out.time_s(j), rec.time_s(k));
    }
}

#[test]
fn a_run_with_spikes_says_so_and_names_the_terms_they_change() {
    // 5 spikes of 220 times the white noise's MAD raise its variance by about half, so the
    // ARW moves far beyond its errors; without them it is the clean record's within its.
    let config = drifting(9, 200_000);
    let model = config.validate().unwrap();
    let clean = simulate(&model);
    let mut y = clean.channels()[0].clone();
    let mad = 0.6745 * white_std(&config, 0.5);
    let at = [20_000, 70_001, 90_002, 150_003, 199_000];
    for (i, &k) in at.iter().enumerate() {
        y[k] += if i % 2 == 0 { 220.0 } else { -220.0 } * mad;
    }
    let dirty = Record::new(100.0, clean.names().to_vec(), vec![y]).unwrap();
    let run = analyse(&dirty, ModelChoice::Simulated(&model)).unwrap();
    let spikes = run.spikes.as_ref().expect("spikes found");
    assert_eq!(spikes.channels[0].count, at.len());
    let times: Vec<f64> = at.iter().map(|&k| dirty.time_s(k)).collect();
    assert_eq!(spikes.channels[0].time_s, times);
    let arw = |t: &TermChange| t.term == RowTerm::Arw;
    let change = spikes.terms.iter().find(|t| arw(t)).unwrap();
    assert!(
        change.verdict == Verdict::Changed && change.z > 0.0,
        "{change:?}"
    );
    // The gaps cut the longest τ, so the record as recorded is fitted up to the τ both
    // reach: its ARW is the reported one within the reported one's error.
    let c = &spikes.channels[0];
    let [recorded, removed] = c.longest_tau_s.unwrap();
    assert!(
        removed < recorded && c.fitted_to_s == Some(removed),
        "{c:?}"
    );
    let reported = *run.channels[0].output.terms.get(RowTerm::Arw).unwrap();
    assert!(
        (change.recorded.value - reported.value).abs() < reported.std_err,
        "{change:?} against the reported {reported:?}"
    );
    let truth = analyse(&clean, ModelChoice::Simulated(&model)).unwrap();
    let t = truth.channels[0].output.terms.get(RowTerm::Arw).unwrap();
    let z = (change.removed.value - t.value) / t.std_err;
    assert!(
        z.abs() < 2.0,
        "without the spikes {:?}, clean {t:?}",
        change.removed
    );
    assert!(run.notes.contains(&spikes.statement));
    assert!(spikes.statement.contains("ARW"), "{}", spikes.statement);
    // The JSON carries it; a clean record's is null.
    let json = serde_json::to_value(&run).unwrap();
    assert_eq!(json["spikes"]["channels"][0]["count"], at.len());
    assert!(serde_json::to_value(&truth).unwrap()["spikes"].is_null());
    assert!(truth.spikes.is_none());
}

#[test]
fn a_channel_without_spikes_is_not_changed_by_another_channels_spikes() {
    // Three gyros whose bias instability puts the Allan minimum at long τ; 220-MAD spikes in
    // gyro_2 only. Removed from every channel, the spikes' gaps cut each channel's longest τ
    // and gyro_1's bias drift "changed" from 1.65 ± 0.84 to 4.6 ± 1.2 °/h.
    let mut config = drifting(2, 120_000);
    config.gyros = 3;
    config.rrw_deg_h_rt_h = PerGyro::Shared(2.0);
    let model = config.validate().unwrap();
    let clean = simulate(&model);
    let mut channels = clean.channels().to_vec();
    let mad = 0.6745 * white_std(&config, 0.5);
    for (i, k) in [20_000, 50_000, 90_000].into_iter().enumerate() {
        channels[1][k] += if i % 2 == 0 { 220.0 } else { -220.0 } * mad;
    }
    let dirty = Record::new(100.0, clean.names().to_vec(), channels).unwrap();
    let run = analyse(&dirty, ModelChoice::Simulated(&model)).unwrap();
    let spikes = run.spikes.as_ref().expect("spikes found");
    let names: Vec<&str> = spikes.channels.iter().map(|c| c.channel.as_str()).collect();
    assert_eq!(names, ["gyro_2"]);
    // Only gyro_2 is analysed again, and only its white-noise terms change.
    let verdict = |term| {
        let t = spikes.terms.iter().find(|t| t.term == term);
        t.map(|t| (t.channel.as_str(), t.verdict))
    };
    assert!(spikes.terms.iter().all(|t| t.channel == "gyro_2"));
    for term in [RowTerm::Arw, RowTerm::NoiseDensity] {
        assert_eq!(
            verdict(term),
            Some(("gyro_2", Verdict::Changed)),
            "{term:?}"
        );
    }
    let changed = spikes
        .terms
        .iter()
        .filter(|t| t.verdict == Verdict::Changed);
    assert_eq!(changed.count(), 2, "{:?}", spikes.terms);
    let [recorded, removed] = spikes.channels[0].longest_tau_s.unwrap();
    let cut = format!(
        "longest τ from {} to {} s",
        sig(recorded, 4),
        sig(removed, 4)
    );
    assert!(spikes.statement.contains(&cut), "{}", spikes.statement);
    assert!(!spikes.statement.contains("gyro_1"), "{}", spikes.statement);
}

#[test]
fn a_term_read_beyond_the_longest_tau_the_gaps_leave_is_not_compared() {
    // White noise (an RRW whose Allan minimum lies near 900 h): the Allan curve falls to its longest τ, where its minimum lies. Four spikes
    // cut the longest stretch to a fifth, and the longest τ to a quarter.
    let mut config = drifting(11, 120_000);
    config.bias_instability_deg_h = PerGyro::Shared(0.0);
    config.rrw_deg_h_rt_h = PerGyro::Shared(1e-3);
    let model = config.validate().unwrap();
    let mut y = simulate(&model).channels()[0].clone();
    let mad = 0.6745 * white_std(&config, 0.5);
    for k in [24_000, 48_000, 72_000, 96_000] {
        y[k] += 220.0 * mad;
    }
    let dirty = Record::new(100.0, default_names(1), vec![y]).unwrap();
    let run = analyse(&dirty, ModelChoice::Simulated(&model)).unwrap();
    let spikes = run.spikes.as_ref().expect("spikes found");
    let [recorded, removed] = spikes.channels[0].longest_tau_s.unwrap();
    assert_eq!([recorded, removed], [327.68, 81.92]);
    assert!(run.channels[0].output.bias_drift_tau_s > removed);
    let verdict = |term| {
        spikes
            .terms
            .iter()
            .find(|t| t.term == term)
            .map(|t| t.verdict)
    };
    assert_eq!(verdict(RowTerm::BiasDrift), Some(Verdict::NotComparable));
    assert_eq!(verdict(RowTerm::Arw), Some(Verdict::Changed));
    let said = "not comparable, read beyond 81.92 s: bias drift (°/h)";
    assert!(spikes.statement.contains(said), "{}", spikes.statement);
}
