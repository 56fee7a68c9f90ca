//! A record of gyro outputs: N channels of rate samples at one sample period, checked once
//! when it is built and read-only after.
//!
//! [`Record::new`] checks what every algorithm relies on: a positive finite sample rate, at
//! least one channel, unique names, equal lengths of at least two samples, and every sample
//! finite and within ±[`MAX_ABS_RATE`] (where sums of squares would overflow). The algorithms
//! then take the record, or one channel of it as a [`Series`], and do not check again. A
//! series of samples that did not come from a record (a fused output, a test vector) is
//! checked by [`Series::new`].
//!
//! A record read from a log with dropped samples keeps its gaps ([`Gap`]): the samples on
//! either side are stored next to each other, and [`Record::stretches`] gives the gap-free
//! runs. Estimators that need consecutive samples (Allan windows, Welch segments, the
//! filter) use the samples of one stretch at a time.

mod envelope;
pub(crate) mod select;
mod series;
pub(crate) mod sum;
#[cfg(test)]
mod tests;

pub use envelope::{envelope, extremes, ENVELOPE_BUCKETS};
pub use series::{OwnedSeries, Series};

use core::ops::Range;

use serde::Serialize;
use thiserror::Error;

use sum::sum_and_peak;

/// Largest |rate| accepted, °/s: squared differences of larger values overflow f64. No gyro
/// comes near it.
pub(crate) const MAX_ABS_RATE: f64 = 1e100;

/// Least samples per channel of a record.
pub(crate) const MIN_SAMPLES: usize = 2;

/// Why a record or a series could not be built.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum RecordError {
    /// The sample rate is not a finite positive number.
    #[error("sample rate: {rate_hz} Hz; it must be a finite number above 0")]
    InvalidRate {
        /// The rate given, Hz.
        rate_hz: f64,
    },
    /// The sample period is not a finite positive number.
    #[error("sample period: {period_s} s; it must be a finite number above 0")]
    InvalidPeriod {
        /// The period given, s.
        period_s: f64,
    },
    /// No channel.
    #[error("the record has no channel; it needs at least one")]
    NoChannels,
    /// A different number of names than channels.
    #[error("{names} channel names for {channels} channels; give one name per channel")]
    NameCount {
        /// Names given.
        names: usize,
        /// Channels given.
        channels: usize,
    },
    /// Two channels have the same name.
    #[error("channel names must be unique: '{name}' names channels {first} and {second}")]
    DuplicateName {
        /// The name.
        name: String,
        /// 1-based index of its first channel.
        first: usize,
        /// 1-based index of the second.
        second: usize,
    },
    /// A channel's length differs from the first channel's.
    #[error("{name} has {len} samples but {first} has {expected}; every channel needs one sample per time")]
    LengthMismatch {
        /// The channel.
        name: String,
        /// Its length.
        len: usize,
        /// The first channel.
        first: String,
        /// The first channel's length.
        expected: usize,
    },
    /// Too few samples.
    #[error(
        "{} per channel; a record needs at least {MIN_SAMPLES}",
        crate::format::count(*len, "sample", "samples")
    )]
    TooFewSamples {
        /// Samples per channel.
        len: usize,
    },
    /// Gaps out of order, at the ends, or with nothing missing.
    #[error("gap {index}: at sample {at} with {missing} missing; gaps must be in order, inside the record and miss at least one sample")]
    BadGap {
        /// 0-based gap.
        index: usize,
        /// Its sample.
        at: usize,
        /// Its missing count.
        missing: usize,
    },
    /// A sample is NaN, infinite, or beyond ±[`MAX_ABS_RATE`].
    #[error("{name}[{index}] = {value}; samples must be finite and within ±1e100")]
    NonFinite {
        /// The channel (or series).
        name: String,
        /// 0-based index of the first bad sample.
        index: usize,
        /// Its value.
        value: f64,
    },
}

/// Samples missing from a record: `missing` samples were not recorded just before sample
/// `at` (the 0-based index, in the record, of the first sample after the gap).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Gap {
    /// Index of the first sample after the gap.
    pub at: usize,
    /// Samples missing there (at least 1).
    pub missing: usize,
}

/// (Σy/len in the Allan order, max |y|), or the first sample not finite or beyond ±[`MAX_ABS_RATE`].
fn checked_mean(name: &str, y: &[f64]) -> Result<(f64, f64), RecordError> {
    let (sum, peak) = sum_and_peak(y);
    if !(sum.is_finite() && peak <= MAX_ABS_RATE) {
        let (index, &value) = y
            .iter()
            .enumerate()
            .find(|(_, v)| !v.is_finite() || v.abs() > MAX_ABS_RATE)
            .expect("a sample out of bounds");
        return Err(RecordError::NonFinite {
            name: name.to_string(),
            index,
            value,
        });
    }
    let mean = if y.is_empty() {
        0.0
    } else {
        sum / y.len() as f64
    };
    Ok((mean, peak))
}

/// Rate samples of one or more gyros (°/s), channel-major, at a fixed period; checked when
/// built (see the module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    sample_rate_hz: f64,
    t0_s: f64,
    names: Vec<String>,
    channels: Vec<Vec<f64>>,
    means: Vec<f64>,
    peaks: Vec<f64>,
    true_rate: Option<Vec<f64>>,
    gaps: Vec<Gap>,
}

impl Record {
    /// A record of `channels` (°/s) named `names`, sampled at `sample_rate_hz` from t = 0.
    ///
    /// ```
    /// use gyroarray::record::Record;
    /// let r = Record::new(10.0, vec!["a".into(), "b".into()], vec![vec![1.0, 2.0], vec![0.0, 0.5]]).unwrap();
    /// assert_eq!((r.gyros(), r.len(), r.period_s()), (2, 2, 0.1));
    /// let e = Record::new(10.0, vec!["a".into(), "a".into()], vec![vec![1.0, 2.0], vec![0.0, 0.5]]);
    /// assert!(e.unwrap_err().to_string().contains("unique"));
    /// ```
    ///
    /// # Errors
    /// See [`RecordError`].
    pub fn new(
        sample_rate_hz: f64,
        names: Vec<String>,
        channels: Vec<Vec<f64>>,
    ) -> Result<Record, RecordError> {
        if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
            return Err(RecordError::InvalidRate {
                rate_hz: sample_rate_hz,
            });
        }
        if channels.is_empty() {
            return Err(RecordError::NoChannels);
        }
        if names.len() != channels.len() {
            return Err(RecordError::NameCount {
                names: names.len(),
                channels: channels.len(),
            });
        }
        for (j, name) in names.iter().enumerate() {
            if let Some(i) = names[..j].iter().position(|n| n == name) {
                return Err(RecordError::DuplicateName {
                    name: name.clone(),
                    first: i + 1,
                    second: j + 1,
                });
            }
        }
        let expected = channels[0].len();
        for (name, c) in names.iter().zip(&channels) {
            if c.len() != expected {
                return Err(RecordError::LengthMismatch {
                    name: name.clone(),
                    len: c.len(),
                    first: names[0].clone(),
                    expected,
                });
            }
        }
        if expected < MIN_SAMPLES {
            return Err(RecordError::TooFewSamples { len: expected });
        }
        let (means, peaks) = names
            .iter()
            .zip(&channels)
            .map(|(name, c)| checked_mean(name, c))
            .collect::<Result<Vec<_>, _>>()?
            .into_iter()
            .unzip();
        Ok(Record {
            sample_rate_hz,
            t0_s: 0.0,
            names,
            channels,
            means,
            peaks,
            true_rate: None,
            gaps: Vec::new(),
        })
    }

    /// The record with its first sample at `t0_s` (s).
    pub(crate) fn starting_at(mut self, t0_s: f64) -> Record {
        self.t0_s = t0_s;
        self
    }

    /// The record with the true input rate (°/s) at each sample.
    ///
    /// # Errors
    /// A length other than the record's, or a sample that is not finite.
    pub fn with_true_rate(mut self, true_rate: Vec<f64>) -> Result<Record, RecordError> {
        if true_rate.len() != self.len() {
            return Err(RecordError::LengthMismatch {
                name: "true_rate".into(),
                len: true_rate.len(),
                first: self.names[0].clone(),
                expected: self.len(),
            });
        }
        checked_mean("true_rate", &true_rate)?;
        self.true_rate = Some(true_rate);
        Ok(self)
    }

    /// The record with these gaps (in order, each strictly inside the record).
    ///
    /// ```
    /// use gyroarray::record::{default_names, Gap, Record};
    /// let r = Record::new(1.0, default_names(1), vec![vec![0.0; 10]]).unwrap();
    /// let r = r.with_gaps(vec![Gap { at: 4, missing: 2 }]).unwrap();
    /// assert_eq!(r.stretches().collect::<Vec<_>>(), [0..4, 4..10]);
    /// ```
    ///
    /// # Errors
    /// [`RecordError::BadGap`].
    pub fn with_gaps(mut self, gaps: Vec<Gap>) -> Result<Record, RecordError> {
        check_gaps(&gaps, self.len())?;
        self.gaps = gaps;
        Ok(self)
    }

    /// The gaps, in order (none for a simulated record).
    pub fn gaps(&self) -> &[Gap] {
        &self.gaps
    }

    /// The gap-free runs of samples, in order: one range `0..len` without gaps.
    pub fn stretches(&self) -> impl Iterator<Item = Range<usize>> + '_ {
        stretches(&self.gaps, self.len())
    }

    /// Sample rate (Hz); the period is its inverse.
    pub fn sample_rate_hz(&self) -> f64 {
        self.sample_rate_hz
    }

    /// Time of the first sample (s).
    pub fn t0_s(&self) -> f64 {
        self.t0_s
    }

    /// Channel names, one per channel, unique.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The rate samples (°/s), one `Vec` per channel, all of equal length.
    pub fn channels(&self) -> &[Vec<f64>] {
        &self.channels
    }

    /// Channel `i` as a checked series.
    ///
    /// # Panics
    /// If `i` is not below [`Record::gyros`].
    pub fn channel(&self, i: usize) -> Series<'_> {
        Series {
            y: &self.channels[i],
            rate_hz: self.sample_rate_hz,
            period_s: self.period_s(),
            mean: self.means[i],
            gaps: &self.gaps,
        }
    }

    /// The largest |y| of channel `i` (°/s); panics if `i` ≥ [`Record::gyros`].
    pub(crate) fn peak_abs(&self, i: usize) -> f64 {
        self.peaks[i]
    }

    /// Every channel with its name, in order.
    pub fn series(&self) -> impl Iterator<Item = (&str, Series<'_>)> {
        (0..self.gyros()).map(|i| (self.names[i].as_str(), self.channel(i)))
    }

    /// Every channel with its name, given up (e.g. to estimators that reuse the memory).
    pub(crate) fn into_series(self) -> impl Iterator<Item = (String, OwnedSeries)> {
        let rate_hz = self.sample_rate_hz;
        let gaps = self.gaps;
        self.names
            .into_iter()
            .zip(self.channels)
            .zip(self.means)
            .map(move |((name, y), mean)| {
                let gaps = gaps.clone();
                (
                    name,
                    OwnedSeries {
                        y,
                        rate_hz,
                        mean,
                        gaps,
                    },
                )
            })
    }

    /// The true input rate (°/s) at each sample, when known.
    pub fn true_rate(&self) -> Option<&[f64]> {
        self.true_rate.as_deref()
    }

    /// Number of channels.
    pub fn gyros(&self) -> usize {
        self.channels.len()
    }

    /// Samples per channel.
    pub fn len(&self) -> usize {
        self.channels[0].len()
    }

    /// Always false: a record has at least [`MIN_SAMPLES`] samples.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Sample period T (s).
    pub fn period_s(&self) -> f64 {
        1.0 / self.sample_rate_hz
    }

    /// Time of sample `k` (s): t0 + (k + the samples missing before it) / f_s.
    pub fn time_s(&self, k: usize) -> f64 {
        let missing: usize = self
            .gaps
            .iter()
            .take_while(|g| g.at <= k)
            .map(|g| g.missing)
            .sum();
        self.t0_s + (k + missing) as f64 / self.sample_rate_hz
    }

    /// Record length (s), the gaps included.
    pub fn duration_s(&self) -> f64 {
        (self.len() + self.gaps.iter().map(|g| g.missing).sum::<usize>()) as f64
            / self.sample_rate_hz
    }
}

/// Gaps in order, each strictly inside `len` samples and missing at least one.
fn check_gaps(gaps: &[Gap], len: usize) -> Result<(), RecordError> {
    let mut prev = 0;
    for (index, g) in gaps.iter().enumerate() {
        if g.at <= prev || g.at >= len || g.missing == 0 {
            return Err(RecordError::BadGap {
                index,
                at: g.at,
                missing: g.missing,
            });
        }
        prev = g.at;
    }
    Ok(())
}

/// The runs between `gaps` in `len` samples.
fn stretches(gaps: &[Gap], len: usize) -> impl Iterator<Item = Range<usize>> + '_ {
    let starts = core::iter::once(0).chain(gaps.iter().map(|g| g.at));
    let ends = gaps.iter().map(|g| g.at).chain(core::iter::once(len));
    starts.zip(ends).map(|(a, b)| a..b)
}

/// Where part `b` of `len` values cut into `parts` equal parts starts: ⌊b·len/parts⌋, in u64
/// because b·len passes a 32-bit usize (wasm32) from 2³² (a 5·10⁷-sample series in 86 parts).
pub fn part_edge(b: usize, len: usize, parts: usize) -> usize {
    (b as u64 * len as u64 / parts as u64) as usize
}

/// `gyro_1` … `gyro_n`.
pub fn default_names(n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("gyro_{i}")).collect()
}

/// The capacity the readers give a channel of `rows` samples: one value more, so that an
/// Allan estimator given the channel (`allan::oadev_owned`) turns it into its cumulative
/// sum (`rows + 1` values) without reallocating.
pub(crate) fn channel_capacity(rows: usize) -> usize {
    rows.saturating_add(1)
}

/// `y` every `period_s` s as a series, in the core's tests.
#[cfg(test)]
pub(crate) fn ser(y: &[f64], period_s: f64) -> Series<'_> {
    Series::new("y", y, period_s).expect("a test series is finite")
}

/// `y` at `rate_hz` as a series, in the core's tests.
#[cfg(test)]
pub(crate) fn ser_at(y: &[f64], rate_hz: f64) -> Series<'_> {
    Series::at_rate("y", y, rate_hz).expect("a test series is finite")
}

/// A record of `channels` at 1 Hz named `gyro_1`…, in the core's tests.
#[cfg(test)]
pub(crate) fn rec_of(channels: &[Vec<f64>]) -> Record {
    Record::new(1.0, default_names(channels.len()), channels.to_vec()).expect("a test record")
}
