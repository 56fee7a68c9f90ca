//! Records with gaps: the estimators against a slow reference written from the definition
//! (each stretch's own cluster means, windows inside one stretch only), against the same
//! process with the gaps filled by its true samples, and the errors a gapped record can
//! get.

use core::ops::Range;

use super::super::testdata::{random_walk, white};
use super::super::*;
use super::{cluster_means, rel};
use crate::record::{default_names, ser, Gap, OwnedSeries, Record};

/// A 1 Hz record of `channels` with `gaps` (at, missing).
fn gapped(channels: Vec<Vec<f64>>, gaps: &[(usize, usize)]) -> Record {
    let gaps = gaps
        .iter()
        .map(|&(at, missing)| Gap { at, missing })
        .collect();
    Record::new(1.0, default_names(channels.len()), channels)
        .unwrap()
        .with_gaps(gaps)
        .unwrap()
}

/// Σ over stretches of ½(ȳ₁(k+m) − ȳ₁(k))(ȳ₂(k+m) − ȳ₂(k)) over the starts k = 0, step, …
/// of that stretch (its own cluster means), over the number of products: (value, count),
/// `None` without a window.
fn definition(
    y1: &[f64],
    y2: &[f64],
    stretches: &[Range<usize>],
    m: usize,
    step: usize,
) -> Option<(f64, usize)> {
    let (mut sum, mut count) = (0.0, 0);
    for r in stretches {
        if r.end - r.start < 2 * m {
            continue;
        }
        let (c1, c2) = (
            cluster_means(&y1[r.clone()], m),
            cluster_means(&y2[r.clone()], m),
        );
        let mut k = 0;
        while k + m < c1.len() {
            sum += (c1[k + m] - c1[k]) * (c2[k + m] - c2[k]);
            count += 1;
            k += step;
        }
    }
    (count > 0).then(|| (sum / (2.0 * count as f64), count))
}

/// The largest m whose windows number at least two over the stretches (the definition's).
fn largest_m(stretches: &[Range<usize>], step: impl Fn(usize) -> usize) -> usize {
    let y = vec![0.0; stretches.last().map_or(0, |r| r.end)];
    (1..=y.len())
        .take_while(|&m| definition(&y, &y, stretches, m, step(m)).is_some_and(|(_, n)| n >= 2))
        .last()
        .unwrap_or(0)
}

fn all_m(m_max: usize) -> TauGrid {
    TauGrid::Explicit((1..=m_max).map(|m| m as f64).collect())
}

/// A layout of up to four gaps at distinct positions in `len` samples, from `seed` (a
/// linear congruential sequence: any spread of positions will do).
fn layout(seed: u64, len: usize) -> Vec<(usize, usize)> {
    let mut state = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
    let mut next = |n: usize| {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 33) as usize % n
    };
    let count = 1 + next(4);
    let mut at: Vec<usize> = (0..count).map(|_| 1 + next(len - 1)).collect();
    at.sort_unstable();
    at.dedup();
    at.into_iter().map(|a| (a, 1 + next(49))).collect()
}

#[test]
fn gapped_estimators_match_the_definition() {
    let mut checked = 0;
    for seed in 0..60u64 {
        let len = 12 + (seed as usize * 37) % 300;
        let y1: Vec<f64> = white(len, 1.0, seed)
            .iter()
            .enumerate()
            .map(|(k, v)| v + 3.0 + 1e-3 * k as f64)
            .collect();
        let y2: Vec<f64> = y1
            .iter()
            .zip(random_walk(len, 0.3, 1000 + seed))
            .map(|(a, b)| 0.5 * a + b)
            .collect();
        let gaps = layout(seed, len);
        let rec = gapped(vec![y1.clone(), y2.clone()], &gaps);
        let stretches: Vec<Range<usize>> = rec.stretches().collect();
        let (s1, s2) = (rec.channel(0), rec.channel(1));
        let over = largest_m(&stretches, |_| 1);
        let non = largest_m(&stretches, |m| m);
        if over == 0 {
            assert!(matches!(
                oadev(s1, &TauGrid::Octave),
                Err(AllanError::StretchesTooShort { .. } | AllanError::TooFewSamples { .. })
            ));
            continue;
        }
        let o = oadev(s1, &all_m(over)).unwrap();
        let c = allan_covariance(s1, s2, &all_m(over)).unwrap();
        assert_eq!(o.m, (1..=over).collect::<Vec<_>>(), "seed {seed} {gaps:?}");
        for (i, &m) in o.m.iter().enumerate() {
            let (want, n) = definition(&y1, &y1, &stretches, m, 1).unwrap();
            assert!(rel(o.adev[i] * o.adev[i], want) < 1e-9, "seed {seed} m {m}");
            assert_eq!((o.n_terms[i], c.n_terms[i]), (n, n), "seed {seed} m {m}");
            let (want, _) = definition(&y1, &y2, &stretches, m, 1).unwrap();
            let scale = definition(&y2, &y2, &stretches, m, 1).unwrap().0 + o.adev[i].powi(2);
            assert!(
                (c.value[i] - want).abs() < 1e-9 * scale,
                "seed {seed} m {m}"
            );
            checked += 1;
        }
        if non > 0 {
            let n = adev(s1, &all_m(non)).unwrap();
            for (i, &m) in n.m.iter().enumerate() {
                let (want, count) = definition(&y1, &y1, &stretches, m, m).unwrap();
                assert!(rel(n.adev[i] * n.adev[i], want) < 1e-9, "seed {seed} m {m}");
                assert_eq!(n.n_terms[i], count);
            }
            assert!(matches!(
                adev(s1, &all_m(non + 1)),
                Err(AllanError::TauAboveStretches { m_max, .. }) if m_max == non
            ));
        }
        // One m beyond what the stretches allow: the error names the longest stretch.
        match oadev(s1, &all_m(over + 1)) {
            Err(AllanError::TauAboveStretches { m_max, longest, .. }) => {
                let want = stretches.iter().map(|r| r.end - r.start).max().unwrap();
                assert_eq!((m_max, longest), (over, want));
            }
            other => panic!("seed {seed}: {other:?}"),
        }
        // The grids stop there too.
        assert_eq!(
            *oadev(s1, &TauGrid::PerDecade(1000))
                .unwrap()
                .m
                .last()
                .unwrap(),
            over
        );
    }
    assert!(checked > 1000, "{checked} points checked");
}

#[test]
fn a_gapped_record_measures_what_the_full_one_does() {
    // A random-walk rate with white noise, 40 000 samples; 3500 of them dropped in two gaps.
    // The gapped curve uses the windows of the three stretches, the full one every window;
    // both estimate the same σ(τ), and the full one, on more data, falls inside the gapped
    // curve's 99.9 % interval at every τ (it misses with probability ≤ 1e-3 per τ). Joining
    // the stretches as if no sample were missing keeps the τ of the whole record (this fails
    // on the largest m); the walk's move over a gap is then one larger step of the walk, too
    // small a change of σ to show against the interval, so the counts and values are checked
    // against the definition in `gapped_estimators_match_the_definition`.
    let len = 40_000;
    let full: Vec<f64> = random_walk(len, 2e-3, 3)
        .iter()
        .zip(white(len, 0.05, 4))
        .map(|(a, b)| a + b)
        .collect();
    let kept: Vec<f64> = [&full[..10_000], &full[13_000..25_000], &full[25_500..]].concat();
    let rec = gapped(vec![kept], &[(10_000, 3000), (22_000, 500)]);
    let opts = AllanOptions {
        confidence: 0.999,
        ..AllanOptions::default()
    };
    let g = oadev_with(rec.channel(0), &TauGrid::Octave, &opts).unwrap();
    let f = oadev_with(ser(&full, 1.0), &TauGrid::Octave, &opts).unwrap();
    // The largest m: two windows need 2m ≤ 14 500 − 1 in the longest stretch.
    assert_eq!(*g.m.last().unwrap(), 4096);
    for i in 0..g.len() {
        assert_eq!(g.m[i], f.m[i]);
        assert!(
            f.adev[i] >= g.lo[i] && f.adev[i] <= g.hi[i],
            "m {}: full {} outside the gapped [{}, {}]",
            g.m[i],
            f.adev[i],
            g.lo[i],
            g.hi[i]
        );
    }
    // The same holds for the non-overlapping estimator.
    let gn = adev_with(rec.channel(0), &TauGrid::Octave, &opts).unwrap();
    let fnon = adev_with(ser(&full, 1.0), &TauGrid::Octave, &opts).unwrap();
    for i in 0..gn.len() {
        assert!(
            fnon.adev[i] >= gn.lo[i] && fnon.adev[i] <= gn.hi[i],
            "m {}",
            gn.m[i]
        );
    }
}

#[test]
fn owned_and_borrowed_gapped_series_give_the_same_curve() {
    let y = random_walk(3000, 0.1, 9);
    let rec = gapped(vec![y], &[(700, 20), (2500, 3)]);
    for grid in [TauGrid::Octave, TauGrid::PerDecade(10)] {
        let borrowed = oadev(rec.channel(0), &grid).unwrap();
        let (_, owned) = rec.clone().into_series().next().unwrap();
        let owned: OwnedSeries = owned;
        let owned = oadev_owned(owned, &grid, &AllanOptions::default()).unwrap();
        assert_eq!(borrowed, owned);
        let (_, o) = rec.clone().into_series().next().unwrap();
        let n = adev_owned(o, &grid, &AllanOptions::default()).unwrap();
        assert_eq!(adev(rec.channel(0), &grid).unwrap(), n);
    }
}

#[test]
fn gapped_records_get_errors_that_say_so() {
    // Three stretches of one sample: no difference at all.
    let rec = gapped(vec![vec![1.0, 2.0, 3.0]], &[(1, 2), (2, 2)]);
    let msg = oadev(rec.channel(0), &TauGrid::Octave)
        .unwrap_err()
        .to_string();
    assert_eq!(
        msg,
        "rate samples: 3 in 3 gap-free stretches (the longest has 1) give 0 Allan differences at τ = τ0; at least two are needed"
    );
    // Stretches of 12 and 8: overlapping m = 5 has 12 − 10 + 1 = 3 windows, m = 6 one.
    let rec = gapped(vec![white(20, 1.0, 1)], &[(12, 4)]);
    let msg = oadev(rec.channel(0), &TauGrid::Explicit(vec![6.0]))
        .unwrap_err()
        .to_string();
    assert_eq!(
        msg,
        "tau grid: 6 s needs m = 6 samples per cluster, but the record's gap-free stretches (the longest has 12 samples) allow at most m = 5 (τ ≤ 5 s)"
    );
    // Two channels with different gaps are not one record's.
    let other = gapped(vec![white(20, 1.0, 2)], &[(11, 4)]);
    let msg = allan_covariance(rec.channel(0), other.channel(0), &TauGrid::Octave)
        .unwrap_err()
        .to_string();
    assert!(msg.contains("different gaps"), "{msg}");
}
