//! One checked channel: a uniformly sampled rate series with its mean and its record's gaps.

use super::*;

/// A checked, uniformly sampled rate series (°/s): every sample finite and within
/// ±[`MAX_ABS_RATE`], a positive finite period. It keeps its mean, computed in the Allan
/// module's summation order (the Allan estimators remove it before their cumulative sum),
/// and both its rate and its period as given (1/(1/f) is not always f in floating point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Series<'a> {
    pub(super) y: &'a [f64],
    pub(super) rate_hz: f64,
    pub(super) period_s: f64,
    pub(super) mean: f64,
    pub(super) gaps: &'a [Gap],
}

impl<'a> Series<'a> {
    /// Checks `y` (named `name` in errors) sampled every `period_s` seconds. Any length,
    /// including 0: each algorithm states how many samples it needs.
    ///
    /// ```
    /// use gyroarray::record::Series;
    /// let s = Series::new("y", &[1.0, 2.0, 3.0], 0.5).unwrap();
    /// assert_eq!((s.len(), s.period_s(), s.mean()), (3, 0.5, 2.0));
    /// assert!(Series::new("y", &[1.0, f64::NAN], 0.5).is_err());
    /// ```
    ///
    /// # Errors
    /// [`RecordError::InvalidPeriod`], [`RecordError::NonFinite`].
    pub fn new(name: &str, y: &'a [f64], period_s: f64) -> Result<Series<'a>, RecordError> {
        if !(period_s.is_finite() && period_s > 0.0) {
            return Err(RecordError::InvalidPeriod { period_s });
        }
        let (mean, _) = checked_mean(name, y)?;
        Ok(Series {
            y,
            rate_hz: 1.0 / period_s,
            period_s,
            mean,
            gaps: &[],
        })
    }

    /// [`Series::new`] of a series sampled at `rate_hz`: its period is 1/`rate_hz`, as a
    /// [`Record`]'s.
    ///
    /// # Errors
    /// [`RecordError::InvalidRate`], [`RecordError::NonFinite`].
    pub fn at_rate(name: &str, y: &'a [f64], rate_hz: f64) -> Result<Series<'a>, RecordError> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(RecordError::InvalidRate { rate_hz });
        }
        let (mean, _) = checked_mean(name, y)?;
        Ok(Series {
            y,
            rate_hz,
            period_s: 1.0 / rate_hz,
            mean,
            gaps: &[],
        })
    }

    /// The samples, °/s.
    pub fn samples(&self) -> &'a [f64] {
        self.y
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.y.len()
    }

    /// True when there is no sample.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }

    /// Sample period τ₀, s.
    pub fn period_s(&self) -> f64 {
        self.period_s
    }

    /// Sample rate, Hz.
    pub(crate) fn rate_hz(&self) -> f64 {
        self.rate_hz
    }

    /// Mean of the samples (0 for an empty series), °/s.
    pub fn mean(&self) -> f64 {
        self.mean
    }

    /// The gaps of the record the series comes from (none for [`Series::new`]).
    pub fn gaps(&self) -> &'a [Gap] {
        self.gaps
    }

    /// The gap-free runs of samples, in order.
    pub fn stretches(&self) -> impl Iterator<Item = Range<usize>> + 'a {
        stretches(self.gaps, self.y.len())
    }

    /// The series with these gaps (as [`Record::with_gaps`]): a series computed sample by
    /// sample from a record (a fused output) keeps the record's gaps.
    ///
    /// ```
    /// use gyroarray::record::{Gap, Series};
    /// let gaps = [Gap { at: 2, missing: 3 }];
    /// let s = Series::new("y", &[1.0, 2.0, 3.0, 4.0], 0.1).unwrap().with_gaps(&gaps).unwrap();
    /// assert_eq!(s.stretches().collect::<Vec<_>>(), [0..2, 2..4]);
    /// ```
    ///
    /// # Errors
    /// [`RecordError::BadGap`].
    pub fn with_gaps(self, gaps: &'a [Gap]) -> Result<Series<'a>, RecordError> {
        check_gaps(gaps, self.y.len())?;
        Ok(Series { gaps, ..self })
    }
}

/// An owned [`Series`]: what a caller gives up to an estimator that may reuse its memory
/// (the Allan curves of a record it gives up, [`crate::analysis::channels`]).
#[derive(Clone, Debug, PartialEq)]
pub struct OwnedSeries {
    pub(super) y: Vec<f64>,
    pub(super) rate_hz: f64,
    pub(super) mean: f64,
    pub(super) gaps: Vec<Gap>,
}

impl OwnedSeries {
    /// [`Series::at_rate`] of samples the caller gives up (their capacity is kept).
    ///
    /// # Errors
    /// As [`Series::at_rate`].
    pub fn new(name: &str, y: Vec<f64>, rate_hz: f64) -> Result<OwnedSeries, RecordError> {
        let mean = Series::at_rate(name, &y, rate_hz)?.mean;
        Ok(OwnedSeries {
            y,
            rate_hz,
            mean,
            gaps: Vec::new(),
        })
    }

    /// [`Series::with_gaps`] of the series given up.
    pub(crate) fn with_gaps(self, gaps: &[Gap]) -> Result<OwnedSeries, RecordError> {
        check_gaps(gaps, self.y.len())?;
        Ok(OwnedSeries {
            gaps: gaps.to_vec(),
            ..self
        })
    }

    /// The series borrowed.
    pub(crate) fn as_series(&self) -> Series<'_> {
        Series {
            y: &self.y,
            rate_hz: self.rate_hz,
            period_s: 1.0 / self.rate_hz,
            mean: self.mean,
            gaps: &self.gaps,
        }
    }

    /// The samples, given up.
    pub(crate) fn into_samples(self) -> Vec<f64> {
        self.y
    }
}
