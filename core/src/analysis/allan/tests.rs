//! Tests of the Allan estimators against published vectors, a slow reference
//! implementation straight from the definitions, and closed forms for simulated noise.

use super::testdata::{random_walk, white};
use super::*;
use crate::record::sum;
#[allow(unused_imports)]
use crate::record::{default_names, ser, ser_at, OwnedSeries, Record, Series};
use proptest::prelude::*;

mod gaps;
mod intervals;

/// NBS14 rate data (9 frequency samples = 10 phase points), τ₀ = 1 s.
const NBS14: [f64; 9] = [
    892.0, 809.0, 823.0, 798.0, 671.0, 644.0, 883.0, 903.0, 677.0,
];

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn nbs14_published_values() {
    // Published to 7 significant digits: rounding error ≤ 5e-7 relative.
    let o = oadev(ser(&NBS14, 1.0), &TauGrid::Octave).unwrap();
    let n = adev(ser(&NBS14, 1.0), &TauGrid::Octave).unwrap();
    assert_eq!(o.m, [1, 2, 4]);
    assert_eq!(n.m, [1, 2]);
    assert!(rel(o.adev[0], 91.22945) < 1e-6, "{}", o.adev[0]);
    assert!(rel(n.adev[0], 91.22945) < 1e-6, "{}", n.adev[0]);
    assert!(rel(o.adev[1], 85.95287) < 1e-6, "{}", o.adev[1]);
    assert!(rel(n.adev[1], 115.8082) < 1e-6, "{}", n.adev[1]);
}

/// Cluster means ȳ_k(m) for every start k (slow: O(M·m)).
fn cluster_means(y: &[f64], m: usize) -> Vec<f64> {
    (0..=y.len() - m)
        .map(|k| y[k..k + m].iter().sum::<f64>() / m as f64)
        .collect()
}

/// ½⟨(ȳ₁(k+m) − ȳ₁(k))(ȳ₂(k+m) − ȳ₂(k))⟩ over starts k = 0, step, 2·step, …
fn reference(y1: &[f64], y2: &[f64], m: usize, step: usize) -> (f64, usize) {
    let (c1, c2) = (cluster_means(y1, m), cluster_means(y2, m));
    let starts: Vec<usize> = (0..)
        .map(|j| j * step)
        .take_while(|&k| k + m < c1.len())
        .collect();
    let sum: f64 = starts
        .iter()
        .map(|&k| (c1[k + m] - c1[k]) * (c2[k + m] - c2[k]))
        .sum();
    (sum / (2.0 * starts.len() as f64), starts.len())
}

fn all_m(tau0: f64, m_max: usize) -> TauGrid {
    TauGrid::Explicit((1..=m_max).map(|m| m as f64 * tau0).collect())
}

/// Fast against slow for one record: every allowed m, both estimators, covariance.
fn check_against_reference(y1: &[f64], y2: &[f64]) {
    let (len, tau0) = (y1.len(), 0.1);
    let o = oadev(ser(y1, tau0), &all_m(tau0, (len - 1) / 2)).unwrap();
    let c = allan_covariance(ser(y1, tau0), ser(y2, tau0), &all_m(tau0, (len - 1) / 2)).unwrap();
    for (i, &m) in o.m.iter().enumerate() {
        let (want, terms) = reference(y1, y1, m, 1);
        assert!(rel(o.adev[i] * o.adev[i], want) <= 1e-9, "len {len} m {m}");
        assert_eq!(o.n_terms[i], terms);
        assert!(rel(o.tau_s[i], m as f64 * tau0) < 1e-15);
        let (want, _) = reference(y1, y2, m, 1);
        let scale = reference(y1, y1, m, 1).0.max(reference(y2, y2, m, 1).0);
        assert!(
            (c.value[i] - want).abs() <= 1e-9 * scale,
            "cov len {len} m {m}"
        );
    }
    let n = adev(ser(y1, tau0), &all_m(tau0, len / 3)).unwrap();
    for (i, &m) in n.m.iter().enumerate() {
        let (want, terms) = reference(y1, y1, m, m);
        assert!(rel(n.adev[i] * n.adev[i], want) <= 1e-9, "len {len} m {m}");
        assert_eq!(n.n_terms[i], terms);
    }
}

#[test]
fn fast_matches_definition_for_many_lengths() {
    // Offset and ramp make the cumulative sum large, as in real biased records.
    for len in (3..=200).chain([997, 1500]) {
        let ramp = |v: Vec<f64>| -> Vec<f64> {
            v.iter()
                .enumerate()
                .map(|(k, x)| x + 5.0 + 1e-3 * k as f64)
                .collect()
        };
        let y1 = ramp(white(len, 1.0, len as u64));
        let y2: Vec<f64> = y1
            .iter()
            .zip(white(len, 1.0, 10_000 + len as u64))
            .map(|(a, b)| 0.6 * a + b)
            .collect();
        check_against_reference(&y1, &y2);
    }
}

#[test]
fn covariance_with_itself_is_the_allan_variance() {
    let y = white(5000, 0.3, 7);
    let neg: Vec<f64> = y.iter().map(|v| -v).collect();
    let o = oadev(ser(&y, 0.01), &TauGrid::Octave).unwrap();
    let c = allan_covariance(ser(&y, 0.01), ser(&y, 0.01), &TauGrid::Octave).unwrap();
    let cn = allan_covariance(ser(&y, 0.01), ser(&neg, 0.01), &TauGrid::Octave).unwrap();
    assert_eq!(c.m, o.m);
    assert_eq!(c.n_terms, o.n_terms);
    for i in 0..o.len() {
        let avar = o.adev[i] * o.adev[i];
        assert!(rel(c.value[i], avar) < 1e-12, "m {}", o.m[i]);
        assert!(rel(-cn.value[i], avar) < 1e-12, "m {}", o.m[i]);
    }
}

#[test]
fn covariance_polarization_identity() {
    // AVAR(y1 + y2) = AVAR(y1) + AVAR(y2) + 2 AC(y1, y2): bilinearity of the definition.
    let y1 = white(3000, 1.0, 11);
    let y2: Vec<f64> = random_walk(3000, 0.05, 12)
        .iter()
        .zip(&y1)
        .map(|(a, b)| a - 0.4 * b)
        .collect();
    let sum: Vec<f64> = y1.iter().zip(&y2).map(|(a, b)| a + b).collect();
    let g = TauGrid::PerDecade(5);
    let (a1, a2, a12) = (
        allan_covariance(ser(&y1, 1.0), ser(&y1, 1.0), &g).unwrap(),
        allan_covariance(ser(&y2, 1.0), ser(&y2, 1.0), &g).unwrap(),
        allan_covariance(ser(&y1, 1.0), ser(&y2, 1.0), &g).unwrap(),
    );
    let s = oadev(ser(&sum, 1.0), &g).unwrap();
    for i in 0..s.len() {
        let want = a1.value[i] + a2.value[i] + 2.0 * a12.value[i];
        let scale = a1.value[i] + a2.value[i];
        assert!(
            (s.adev[i] * s.adev[i] - want).abs() < 1e-10 * scale,
            "m {}",
            s.m[i]
        );
    }
}

/// Number of τ where `truth(τ)` falls outside [lo, hi].
fn misses(curve: &AllanCurve, truth: impl Fn(f64, usize) -> f64) -> usize {
    (0..curve.len())
        .filter(|&i| {
            let t = truth(curve.tau_s[i], curve.m[i]);
            t < curve.lo[i] || t > curve.hi[i]
        })
        .count()
}

#[test]
fn white_noise_follows_arw_line() {
    // Rate white noise of ARW N: sample std N/√T, exact σ(τ) = N/√τ for every m.
    // 2^15 samples, octave grid: 14 τ. At 95 % a miss has probability 0.05, so
    // P(≥ 4 misses) = 0.4 % (binomial, 14 trials); at 68.3 %, P(≥ 9 misses) = 1.2 %.
    let (n_arw, t) = (0.01, 0.1);
    let y = white(1 << 15, n_arw / libm::sqrt(t), 2024);
    let truth = |tau: f64, _m: usize| n_arw / libm::sqrt(tau);
    let opts = AllanOptions {
        confidence: 0.95,
        noise: EdfNoise::Fixed(NoiseType::WhiteFm),
    };
    let c95 = oadev_with(ser(&y, t), &TauGrid::Octave, &opts).unwrap();
    assert_eq!(c95.len(), 14);
    assert!(misses(&c95, truth) <= 3, "{:?}", c95);
    let c68 = oadev(ser(&y, t), &TauGrid::Octave).unwrap();
    assert!(misses(&c68, truth) <= 8, "{:?}", c68);
}

#[test]
fn errors_name_the_problem() {
    // Non-finite samples and a bad period are refused by the series before any estimator.
    let mut y = white(50, 1.0, 1);
    y[17] = f64::NAN;
    let msg = Series::new("y", &y, 0.1).unwrap_err().to_string();
    assert!(msg.contains("y[17] = NaN"), "{msg}");
    let msg = Series::new("y", &NBS14, 0.0).unwrap_err().to_string();
    assert!(msg.contains("sample period: 0 s"), "{msg}");
    let msg = oadev(ser(&[1.0, 2.0], 0.1), &TauGrid::Octave)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("2 given, at least 3"), "{msg}");
    let opts = AllanOptions {
        confidence: 1.0,
        noise: EdfNoise::Fixed(NoiseType::WhiteFm),
    };
    let msg = oadev_with(ser(&NBS14, 1.0), &TauGrid::Octave, &opts)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("confidence: 1"), "{msg}");
    let msg = allan_covariance(ser(&NBS14, 1.0), ser(&NBS14[1..], 1.0), &TauGrid::Octave)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("y1 has 9 samples and y2 has 8"), "{msg}");
    // Non-overlapping allows m ≤ ⌊9/3⌋ = 3 only; overlapping m ≤ 4.
    assert!(adev(ser(&NBS14, 1.0), &TauGrid::Explicit(vec![4.0])).is_err());
    assert!(oadev(ser(&NBS14, 1.0), &TauGrid::Explicit(vec![4.0])).is_ok());
    assert!(oadev(ser(&NBS14, 1.0), &TauGrid::Explicit(vec![5.0])).is_err());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn offset_and_scale_invariance(
        seed in 0u64..1000, len in 3usize..400, offset in -1e3f64..1e3, scale in 0.01f64..100.0,
    ) {
        // σ(a·y + c) = |a|·σ(y): the Allan variance ignores constants and scales as y².
        let y = white(len, 1.0, seed);
        let z: Vec<f64> = y.iter().map(|v| -scale * v + offset).collect();
        let (a, b) = (oadev(ser(&y, 0.5), &TauGrid::Octave).unwrap(), oadev(ser(&z, 0.5), &TauGrid::Octave).unwrap());
        for i in 0..a.len() {
            // Removing a mean of size |c| costs ~|c|·ε per sample in the cumulative sum.
            prop_assert!(rel(b.adev[i], scale * a.adev[i]) < 1e-9 * (1.0 + offset.abs() / scale));
        }
    }

    #[test]
    fn interval_brackets_estimate(
        seed in 0u64..1000, len in 3usize..400, confidence in 0.01f64..0.99, noise_i in 0usize..5,
    ) {
        let noise = [NoiseType::WhitePm, NoiseType::FlickerPm, NoiseType::WhiteFm,
                     NoiseType::FlickerFm, NoiseType::RandomWalkFm][noise_i];
        let y = random_walk(len, 1.0, seed);
        let opts = AllanOptions { confidence, noise: EdfNoise::Fixed(noise) };
        for c in [oadev_with(ser(&y, 1.0), &TauGrid::Octave, &opts).unwrap(),
                  adev_with(ser(&y, 1.0), &TauGrid::Octave, &opts).unwrap()] {
            for i in 0..c.len() {
                // χ² has median below its mean ν, so σ̂ ≤ hi always, while σ̂ ≥ lo
                // exactly when the upper quantile reaches ν: confidence ≥ 2F_ν(ν) − 1.
                let nu = c.edf[i];
                prop_assert!(nu > 0.0 && c.lo[i] < c.hi[i] && c.adev[i] <= c.hi[i]);
                let need = 2.0 * chi2::gamma_p(0.5 * nu, 0.5 * nu) - 1.0;
                if (confidence - need).abs() > 1e-9 {
                    prop_assert_eq!(c.lo[i] <= c.adev[i], confidence > need, "{:?}", c);
                }
            }
        }
    }

    #[test]
    fn white_noise_falls_as_inverse_sqrt_tau(seed in 0u64..10_000) {
        // σ(τ₀)/σ(16τ₀) = 4 for white noise; each σ̂ has relative sd ≈ 1/√(2ν), so a
        // 6-sd band fails by chance with probability ~2e-9 per case.
        let y = white(4096, 1.0, seed);
        let c = oadev(ser(&y, 1.0), &TauGrid::Explicit(vec![1.0, 16.0])).unwrap();
        let sd = libm::sqrt(0.5 / c.edf[0] + 0.5 / c.edf[1]);
        prop_assert!((c.adev[0] / c.adev[1] / 4.0 - 1.0).abs() < 6.0 * sd);
    }
}

/// Σ_k d_k(m)·e_k(m) one m and one term at a time, in the fixed summation order: what
/// the sweeps of `LANES` cluster sizes, `K_LANES` indices at a time, must reproduce bit
/// for bit.
fn one_m_at_a_time(s1: &[f64], s2: &[f64], m: usize) -> f64 {
    sum::lane_sum_of(s1.len() - 2 * m, |k| {
        second_difference(s1, k, m) * second_difference(s2, k, m)
    })
}

fn cumsum(y: &[f64]) -> Vec<f64> {
    centred_cumsum(y, sum::lane_sum_of(y.len(), |k| y[k]) / y.len() as f64)
}

#[test]
fn sweeps_over_several_m_are_bit_identical_to_one_m_at_a_time() {
    for len in (3..=80).chain([1000, 4099]) {
        let y1 = white(len, 1.0, len as u64);
        let y2 = random_walk(len, 1.0, 3 * len as u64);
        let constant = vec![2.5; len];
        let (s1, s2, s0) = (cumsum(&y1), cumsum(&y2), cumsum(&constant));
        for grid in [
            TauGrid::Octave,
            TauGrid::PerDecade(10),
            all_m(1.0, (len - 1) / 2),
        ] {
            let o = oadev(ser(&y1, 1.0), &grid).unwrap();
            let c = allan_covariance(ser(&y1, 1.0), ser(&y2, 1.0), &grid).unwrap();
            let z = allan_covariance(ser(&constant, 1.0), ser(&y2, 1.0), &grid).unwrap();
            for (i, &m) in o.m.iter().enumerate() {
                let norm = 2.0 * (m as f64 * m as f64) * o.n_terms[i] as f64;
                let var = one_m_at_a_time(&s1, &s1, m) / norm;
                assert_eq!(o.adev[i].to_bits(), libm::sqrt(var).to_bits(), "{len} {m}");
                let cov = one_m_at_a_time(&s1, &s2, m) / norm;
                assert_eq!(c.value[i].to_bits(), cov.to_bits(), "{len} {m}");
                let zero = one_m_at_a_time(&s0, &s2, m) / norm;
                assert_eq!(z.value[i].to_bits(), zero.to_bits(), "{len} {m}");
            }
        }
    }
}

#[test]
fn the_dispatched_sweeps_match_the_portable_build_bit_for_bit() {
    // On a CPU with AVX the dispatched sweeps run the AVX build; elsewhere this compares
    // the portable build with itself.
    for len in [5, 64, 1001, 20_003] {
        let s1 = cumsum(&white(len, 1.0, 9 + len as u64));
        let s2 = cumsum(&random_walk(len, 0.3, 19 + len as u64));
        for grid in [TauGrid::Octave, TauGrid::PerDecade(10)] {
            let ms = grid.cluster_sizes(1.0, len, (len - 1) / 2).unwrap();
            let bits = |v: Vec<f64>| v.into_iter().map(f64::to_bits).collect::<Vec<_>>();
            assert_eq!(
                bits(sums::overlapping_sums(&s1, &ms)),
                bits(sums::sweeps_portable([&s1], &ms))
            );
            assert_eq!(
                bits(sums::cross_sums(&s1, &s2, &ms)),
                bits(sums::sweeps_portable([&s1, &s2], &ms))
            );
        }
    }
}

#[test]
fn the_fused_check_sums_in_the_fixed_order() {
    for len in 0..40 {
        let y = white(len, 3.0, 77 + len as u64);
        let (sum, bounded) = sum::sum_and_bounded(&y, crate::record::MAX_ABS_RATE);
        assert_eq!(sum.to_bits(), sum::lane_sum_of(len, |k| y[k]).to_bits());
        assert!(bounded);
        for bad in [f64::NAN, f64::INFINITY, -2e100] {
            for at in 0..len {
                let mut z = y.clone();
                z[at] = bad;
                assert!(
                    !sum::sum_and_bounded(&z, crate::record::MAX_ABS_RATE).1,
                    "{len} {at}"
                );
            }
        }
    }
}

#[test]
#[allow(clippy::needless_range_loop)] // (i, j) index the matrix and the record at once
fn covariance_matrix_is_the_pairwise_covariances() {
    let len = 2001;
    let base = white(len, 1.0, 5);
    let channels: Vec<Vec<f64>> = (0..4u64)
        .map(|c| {
            let own = random_walk(len, 0.1, 100 + c);
            base.iter()
                .zip(own)
                .map(|(a, b)| 0.5 * a + b + c as f64)
                .collect()
        })
        .collect();
    let grid = TauGrid::PerDecade(5);
    let record = Record::new(100.0, default_names(4), channels.clone()).unwrap();
    let matrix = allan_covariance_matrix(&record, &grid).unwrap();
    for i in 0..4 {
        assert_eq!(matrix[i].len(), i + 1);
        for j in 0..=i {
            let pair = allan_covariance(record.channel(i), record.channel(j), &grid).unwrap();
            assert_eq!(matrix[i][j], pair, "{i} {j}");
        }
        let o = oadev(record.channel(i), &grid).unwrap();
        for (k, v) in matrix[i][i].value.iter().enumerate() {
            assert_eq!(libm::sqrt(*v).to_bits(), o.adev[k].to_bits());
        }
    }
    // A pair of series of different lengths or periods is refused; so is a record too short.
    let shorter = &channels[2][..2000];
    assert!(matches!(
        allan_covariance(ser(&channels[0], 0.01), ser(shorter, 0.01), &grid),
        Err(AllanError::LengthMismatch {
            len1: 2001,
            len2: 2000
        })
    ));
    assert!(matches!(
        allan_covariance(ser(&channels[0], 0.01), ser(&channels[1], 0.02), &grid),
        Err(AllanError::PeriodMismatch { .. })
    ));
    let two = Record::new(100.0, default_names(2), vec![vec![0.0, 1.0]; 2]).unwrap();
    assert!(matches!(
        allan_covariance_matrix(&two, &grid),
        Err(AllanError::TooFewSamples { len: 2, .. })
    ));
}

#[test]
fn owned_estimators_give_the_same_curves_and_errors() {
    let opts = AllanOptions::default();
    let records = [
        NBS14.to_vec(),
        white(1_001, 0.3, 11),
        random_walk(4_096, 1e-3, 12)
            .iter()
            .map(|v| v + 5.0)
            .collect(),
        vec![1.0, 2.0],
    ];
    let owned = |y: Vec<f64>| OwnedSeries::new("y", y, 10.0).unwrap();
    for y in &records {
        for grid in [
            TauGrid::Octave,
            TauGrid::PerDecade(10),
            TauGrid::Explicit(vec![0.1, 0.3, 1e6]),
        ] {
            let same =
                |a: Result<AllanCurve, AllanError>, b: Result<AllanCurve, AllanError>| match (a, b)
                {
                    (Ok(a), Ok(b)) => {
                        assert_eq!(a.m, b.m);
                        assert_eq!(a.n_terms, b.n_terms);
                        for (x, y) in [(&a.adev, &b.adev), (&a.lo, &b.lo), (&a.hi, &b.hi)] {
                            let bits =
                                |v: &Vec<f64>| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                            assert_eq!(bits(x), bits(y));
                        }
                    }
                    (Err(a), Err(b)) => assert_eq!(format!("{a:?}"), format!("{b:?}")), // NaN ≠ NaN
                    (a, b) => panic!("{:?} vs {:?}", a.is_ok(), b.is_ok()),
                };
            same(
                oadev_with(ser_at(y, 10.0), &grid, &opts),
                oadev_owned(owned(y.clone()), &grid, &opts),
            );
            same(
                adev_with(ser_at(y, 10.0), &grid, &opts),
                adev_owned(owned(y.clone()), &grid, &opts),
            );
            // Exact capacity (the sum grows by one) and room for one more.
            let mut roomy = Vec::with_capacity(y.len() + 1);
            roomy.extend_from_slice(y);
            same(
                oadev_with(ser_at(y, 10.0), &grid, &opts),
                oadev_owned(owned(roomy), &grid, &opts),
            );
        }
    }
    let bad = AllanOptions {
        confidence: 1.5,
        ..opts
    };
    assert_eq!(
        oadev_with(ser(&NBS14, 1.0), &TauGrid::Octave, &bad).unwrap_err(),
        oadev_owned(
            OwnedSeries::new("y", NBS14.to_vec(), 1.0).unwrap(),
            &TauGrid::Octave,
            &bad
        )
        .unwrap_err()
    );
}
