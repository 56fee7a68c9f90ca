//! The τ range of a run's noise-term fits ([`TauRange`], the range `gyroarray identify
//! --tau-min/--tau-max` fits), checked against the τ of the record's Allan curve before
//! anything is computed, with a message naming the field at fault.

use crate::analysis::identify::TauRange;
use crate::error_kind::ErrorKind;
use crate::Catalogue;

/// Fewest Allan points a fit range must hold (the fit's own limit, [`TauRange::restrict`]).
pub(crate) const MIN_POINTS: usize = 3;

/// Why a τ range cannot be fitted.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TauRangeError {
    /// An end that is not a positive number of seconds.
    #[error(
        "{}: {value} s; give a positive number of seconds, or leave it empty for no limit",
        field.name()
    )]
    NotPositive {
        /// [`ErrorKind::TauMin`] or [`ErrorKind::TauMax`].
        field: ErrorKind,
        /// The value given.
        value: f64,
    },
    /// The lower end is not below the upper end.
    #[error("tau_min: {min_s} s is not below tau_max = {max_s} s; give tau_min < tau_max")]
    Inverted {
        /// The lower end, s.
        min_s: f64,
        /// The upper end, s.
        max_s: f64,
    },
    /// The lower end is above the curve's longest τ.
    #[error("tau_min: {value} s is above the longest τ of this record's Allan curve, {last_s} s; give a smaller τ")]
    AboveCurve {
        /// The value given, s.
        value: f64,
        /// The curve's longest τ, s.
        last_s: f64,
    },
    /// The upper end is below the curve's shortest τ.
    #[error("tau_max: {value} s is below the shortest τ of this record's Allan curve, {first_s} s; give a larger τ")]
    BelowCurve {
        /// The value given, s.
        value: f64,
        /// The curve's shortest τ, s.
        first_s: f64,
    },
    /// Fewer than [`MIN_POINTS`] curve points inside.
    #[error("tau_min, tau_max: the range holds {points} of the Allan curve's τ (it runs from {first_s} s to {last_s} s in octaves); a fit needs at least {MIN_POINTS}, so widen the range")]
    TooFewPoints {
        /// Points inside.
        points: usize,
        /// The curve's shortest τ, s.
        first_s: f64,
        /// The curve's longest τ, s.
        last_s: f64,
    },
}

impl TauRangeError {
    /// The input at fault: `tau_min` or `tau_max` (`tau_min` when both are).
    pub(crate) fn kind(&self) -> ErrorKind {
        match self {
            TauRangeError::NotPositive { field, .. } => *field,
            TauRangeError::BelowCurve { .. } => ErrorKind::TauMax,
            _ => ErrorKind::TauMin,
        }
    }
}

/// Checks `range` against the τ of an Allan curve, `taus` (increasing, s).
///
/// # Errors
/// An end that is not finite and positive, tau_min ≥ tau_max, an end beyond the curve, or a
/// range with fewer than [`MIN_POINTS`] points.
pub fn check(range: TauRange, taus: &[f64]) -> Result<(), TauRangeError> {
    for (field, end) in [
        (ErrorKind::TauMin, range.min_s),
        (ErrorKind::TauMax, range.max_s),
    ] {
        if let Some(value) = end.filter(|v| !(v.is_finite() && *v > 0.0)) {
            return Err(TauRangeError::NotPositive { field, value });
        }
    }
    if let (Some(min_s), Some(max_s)) = (range.min_s, range.max_s) {
        if min_s >= max_s {
            return Err(TauRangeError::Inverted { min_s, max_s });
        }
    }
    let (first_s, last_s) = match (taus.first(), taus.last()) {
        (Some(&a), Some(&b)) => (a, b),
        _ => return Ok(()),
    };
    if let Some(value) = range.min_s.filter(|&v| v > last_s) {
        return Err(TauRangeError::AboveCurve { value, last_s });
    }
    if let Some(value) = range.max_s.filter(|&v| v < first_s) {
        return Err(TauRangeError::BelowCurve { value, first_s });
    }
    let points = taus
        .iter()
        .filter(|&&t| range.min_s.is_none_or(|lo| t >= lo) && range.max_s.is_none_or(|hi| t <= hi))
        .count();
    if points < MIN_POINTS {
        return Err(TauRangeError::TooFewPoints {
            points,
            first_s,
            last_s,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const TAUS: [f64; 6] = [0.01, 0.02, 0.04, 0.08, 0.16, 0.32];

    fn range(min_s: Option<f64>, max_s: Option<f64>) -> TauRange {
        TauRange { min_s, max_s }
    }

    #[test]
    fn each_bad_range_names_its_field() {
        let cases = [
            (range(Some(-1.0), None), "tau_min"),
            (range(None, Some(0.0)), "tau_max"),
            (range(Some(f64::NAN), None), "tau_min"),
            (range(Some(0.1), Some(0.1)), "tau_min"),
            (range(Some(0.5), None), "tau_min"),
            (range(None, Some(0.005)), "tau_max"),
            (range(Some(0.03), Some(0.05)), "tau_min"),
        ];
        for (r, field) in cases {
            let e = check(r, &TAUS).unwrap_err();
            assert_eq!(e.kind().name(), field, "{r:?}");
            assert!(e.to_string().starts_with(field), "{e}");
        }
    }

    #[test]
    fn a_range_with_three_points_or_more_passes() {
        assert_eq!(check(range(None, None), &TAUS), Ok(()));
        assert_eq!(
            check(range(Some(0.015), Some(0.05)), &TAUS),
            Err(TauRangeError::TooFewPoints {
                points: 2,
                first_s: 0.01,
                last_s: 0.32
            })
        );
        assert_eq!(check(range(Some(0.08), None), &TAUS), Ok(()));
        assert_eq!(check(range(None, Some(0.04)), &TAUS), Ok(()));
    }
}
