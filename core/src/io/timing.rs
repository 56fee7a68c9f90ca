//! Time stamps as real logs have them, turned into a uniform sample grid: the nominal period
//! T is the median step; steps within 0.5–1.5 T are jitter (the samples are taken as uniform
//! at T, as Kalibr and allan_variance_ros do, and the jitter is reported); a step over 1.5 T
//! is a gap of round(step/T) − 1 missing samples; a step that is zero or goes back is an
//! error at its sample. Every reader with stamps (CSV, ROS bags, ULog) uses this one rule.
//!
//! ```
//! use gyroarray::io::timing::regularize;
//! // 100 Hz with a little jitter and 2 samples dropped after the fourth.
//! let t = [0.0, 0.0101, 0.0200, 0.0299, 0.0600, 0.0700];
//! let g = regularize(&t).unwrap();
//! assert!((g.rate_hz - 100.0).abs() < 1e-9);
//! assert_eq!(g.gaps.len(), 1);
//! assert_eq!((g.gaps[0].at, g.gaps[0].missing), (4, 2));
//! ```

use serde::Serialize;
use thiserror::Error;

use crate::record::select::nth_smallest;
use crate::record::Gap;

/// A step this many periods or longer (after rounding) is a gap, not jitter.
pub(crate) const GAP_FACTOR: f64 = 1.5;

/// Why stamps cannot be put on a grid.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum TimingError {
    /// Fewer than two stamps.
    #[error("time: {len} time stamp(s); at least 2 are needed to find the sample period")]
    TooFew {
        /// Stamps given.
        len: usize,
    },
    /// A stamp is NaN or infinite.
    #[error("time: sample {index} has time {value}; time stamps must be finite")]
    NotFinite {
        /// 0-based sample.
        index: usize,
        /// The stamp.
        value: f64,
    },
    /// A step is zero or negative.
    #[error("time: sample {index} is at {t_s} s, {} the one before ({prev_s} s); time stamps must increase", if t_s == prev_s { "the same time as" } else { "before" })]
    NotIncreasing {
        /// 0-based sample whose stamp does not increase.
        index: usize,
        /// Its stamp, s.
        t_s: f64,
        /// The previous stamp, s.
        prev_s: f64,
    },
}

/// How far the steps stray from the nominal period (steps that are gaps excluded).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Jitter {
    /// Root-mean-square deviation of the steps from T, s.
    pub(crate) rms_s: f64,
    /// Largest |step − T|, s.
    pub max_s: f64,
    /// Steps off T by more than 1 %.
    pub off_by_1pct: usize,
    /// Steps counted (all but the gaps).
    pub(crate) steps: usize,
}

/// Stamps put on a uniform grid.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Timing {
    /// Nominal sample rate 1/T, Hz.
    pub rate_hz: f64,
    /// Nominal period T: the median step, s.
    pub(crate) period_s: f64,
    /// The first stamp, s.
    pub(crate) t0_s: f64,
    /// The jitter of the steps.
    pub(crate) jitter: Jitter,
    /// The gaps, in order (sample indices of the stamps given).
    pub gaps: Vec<Gap>,
}

impl Timing {
    /// Missing samples over all gaps.
    pub fn missing(&self) -> usize {
        self.gaps.iter().map(|g| g.missing).sum()
    }
}

/// The median step of `stamps` (at least 2): the middle one, or the mean of the two middle
/// ones for an even count.
fn median_step(stamps: &[f64]) -> f64 {
    let n = stamps.len() - 1;
    let hi = nth_step(stamps, n / 2);
    if n % 2 == 1 {
        hi
    } else {
        0.5 * (nth_step(stamps, n / 2 - 1) + hi)
    }
}

/// The `rank`-th smallest (0-based) of the steps `times[k+1] − times[k]` of `times` (at
/// least 2 stamps, `rank` below their count), by [`nth_smallest`]: no array of steps.
pub(crate) fn nth_step(times: &[f64], rank: usize) -> f64 {
    nth_smallest(|| times.windows(2).map(|w| w[1] - w[0]), rank)
}

/// Puts `stamps_s` (seconds, one per sample) on a uniform grid (see the module docs).
///
/// # Errors
/// Fewer than two stamps, a stamp that is not finite, or one that does not increase.
pub fn regularize(stamps_s: &[f64]) -> Result<Timing, TimingError> {
    if stamps_s.len() < 2 {
        return Err(TimingError::TooFew {
            len: stamps_s.len(),
        });
    }
    if let Some((index, &value)) = stamps_s.iter().enumerate().find(|(_, t)| !t.is_finite()) {
        return Err(TimingError::NotFinite { index, value });
    }
    if let Some(k) = stamps_s.windows(2).position(|w| w[1] - w[0] <= 0.0) {
        return Err(TimingError::NotIncreasing {
            index: k + 1,
            t_s: stamps_s[k + 1],
            prev_s: stamps_s[k],
        });
    }
    let period_s = median_step(stamps_s);
    let mut gaps = Vec::new();
    let (mut sum_sq, mut max_s, mut off, mut counted) = (0.0f64, 0.0f64, 0usize, 0usize);
    for (k, w) in stamps_s.windows(2).enumerate() {
        let step = w[1] - w[0];
        if step > GAP_FACTOR * period_s {
            let missing = ((step / period_s).round() as usize)
                .saturating_sub(1)
                .max(1);
            gaps.push(Gap { at: k + 1, missing });
            continue;
        }
        let dev = step - period_s;
        sum_sq += dev * dev;
        max_s = max_s.max(dev.abs());
        off += usize::from(dev.abs() > 0.01 * period_s);
        counted += 1;
    }
    Ok(Timing {
        rate_hz: 1.0 / period_s,
        period_s,
        t0_s: stamps_s[0],
        jitter: Jitter {
            rms_s: if counted > 0 {
                (sum_sq / counted as f64).sqrt()
            } else {
                0.0
            },
            max_s,
            off_by_1pct: off,
            steps: counted,
        },
        gaps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    proptest::proptest! {
        #[test]
        fn median_step_is_the_sorted_steps_median(
            steps in proptest::collection::vec(1e-4f64..1.0, 1..200)
        ) {
            let mut t = vec![0.0];
            for d in &steps {
                t.push(t[t.len() - 1] + d);
            }
            let mut s: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
            s.sort_by(f64::total_cmp);
            let m = s.len();
            let want = if m % 2 == 1 { s[m / 2] } else { 0.5 * (s[m / 2 - 1] + s[m / 2]) };
            proptest::prop_assert_eq!(median_step(&t).to_bits(), want.to_bits());
        }
    }

    #[test]
    fn uniform_stamps_have_no_jitter_or_gap() {
        let t: Vec<f64> = (0..1000).map(|k| 5.0 + f64::from(k) * 0.25).collect();
        let g = regularize(&t).unwrap();
        assert_eq!((g.period_s, g.rate_hz, g.t0_s), (0.25, 4.0, 5.0));
        assert!(g.gaps.is_empty());
        assert_eq!((g.jitter.off_by_1pct, g.jitter.steps), (0, 999));
        assert!(g.jitter.max_s < 1e-12);
    }

    #[test]
    fn jitter_is_measured_and_gaps_are_counted() {
        // 100 Hz stamps with ±0.2 ms of jitter (2 % of T), 3 samples dropped at 500 and 1 at
        // 700 (the smallest gap: a step of 2 T).
        let period = 0.01;
        let t: Vec<f64> = (0..1000)
            .filter(|&k| !(500..503).contains(&k) && k != 700)
            .map(|k| f64::from(k) * period + 2e-4 * (f64::from(k) * 1.7).sin())
            .collect();
        let g = regularize(&t).unwrap();
        assert!((g.period_s - period).abs() < 2e-5, "{}", g.period_s);
        assert_eq!(
            g.gaps,
            vec![
                Gap {
                    at: 500,
                    missing: 3
                },
                Gap {
                    at: 697,
                    missing: 1
                }
            ]
        );
        assert_eq!(g.missing(), 4);
        // The jitter figures by their definitions, over the steps that are not gaps.
        let steps: Vec<f64> = t
            .windows(2)
            .map(|w| w[1] - w[0])
            .filter(|&s| s <= 1.5 * g.period_s)
            .collect();
        assert_eq!(g.jitter.steps, steps.len());
        let off = steps
            .iter()
            .filter(|&&s| (s - g.period_s).abs() > 0.01 * g.period_s)
            .count();
        assert_eq!(g.jitter.off_by_1pct, off);
        assert!(off > steps.len() / 2, "{off}");
        let max = steps
            .iter()
            .map(|s| (s - g.period_s).abs())
            .fold(0.0, f64::max);
        assert_eq!(g.jitter.max_s, max);
        assert!(max > 3e-4 && max < 4.5e-4, "{max}");
    }

    #[test]
    fn steps_that_do_not_increase_are_refused_at_their_sample() {
        let e = regularize(&[0.0, 0.1, 0.1, 0.3]).unwrap_err();
        assert_eq!(
            e,
            TimingError::NotIncreasing {
                index: 2,
                t_s: 0.1,
                prev_s: 0.1
            }
        );
        assert!(e.to_string().contains("the same time as"), "{e}");
        let e = regularize(&[0.0, 0.1, 0.05]).unwrap_err();
        assert!(e.to_string().contains("before the one before"), "{e}");
        assert_eq!(
            regularize(&[1.0]).unwrap_err(),
            TimingError::TooFew { len: 1 }
        );
        assert!(matches!(
            regularize(&[0.0, f64::NAN]).unwrap_err(),
            TimingError::NotFinite { index: 1, .. }
        ));
    }

    #[test]
    fn the_period_is_the_median_step() {
        // Even count of steps: the mean of the middle two.
        let g = regularize(&[0.0, 1.0, 3.0, 4.0, 5.5]).unwrap();
        assert_eq!(g.period_s, 1.25);
        // Odd: the middle one (steps 3, 1, 2).
        assert_eq!(median_step(&[0.0, 3.0, 4.0, 6.0]), 2.0);
    }
}
