//! Curves that another curve, drawn over them, covers: their legend says so ("mean of gyros
//! (under virtual gyro (Kalman), within 3 %)"), so a reader does not take a missing line for
//! a missing result. The drawing order is the charts' ([`crate::charts::style::z_order`] of
//! the roles: gyros, then the mean, the optimal combination, the Kalman filter on top).

use crate::charts::style::z_order;
use crate::charts::xy::Curve;

/// Two Allan curves within this ratio at every τ are one line on a log–log chart (a 2 px
/// line on a few decades over a few hundred pixels spans about 3 %).
const ALLAN_RATIO: f64 = 1.03;

/// Two time series within this fraction of the chart's value range at every point are one
/// line.
const SERIES_FRACTION: f64 = 0.01;

/// Marks each curve that a topmost later-drawn one covers (`covers(a, b)`, equal roles drawn
/// in their order): "`label` (under `top`, within `how`)".
fn mark_covered(curves: &mut [Curve], covers: impl Fn(&Curve, &Curve) -> bool, how: &str) {
    let z = |k: usize| (z_order(curves[k].role), k);
    let under: Vec<Option<usize>> = (0..curves.len())
        .map(|i| {
            (0..curves.len())
                .filter(|&j| z(j) > z(i) && covers(&curves[i], &curves[j]))
                .max_by_key(|&j| z(j))
        })
        .collect();
    for (i, j) in under.into_iter().enumerate() {
        if let Some(j) = j {
            let top = curves[j].label.clone();
            curves[i].label = format!("{} (under {top}, within {how})", curves[i].label);
        }
    }
}

/// Marks each Allan curve that a later-drawn one covers (same τ, within [`ALLAN_RATIO`]).
pub(super) fn allan(curves: &mut [Curve]) {
    let covers = |a: &Curve, b: &Curve| {
        !a.y.is_empty()
            && a.x == b.x
            && a.y
                .iter()
                .zip(&b.y)
                .all(|(&x, &y)| x > 0.0 && y > 0.0 && x / y <= ALLAN_RATIO && y / x <= ALLAN_RATIO)
    };
    let how = format!("{} %", libm::round((ALLAN_RATIO - 1.0) * 100.0));
    mark_covered(curves, covers, &how);
}

/// Marks each time series that a later-drawn one covers (same length, within
/// [`SERIES_FRACTION`] of the range of all the series).
pub(super) fn series(series: &mut [Curve]) {
    let all = series.iter().flat_map(|s| s.y.iter().copied());
    let (lo, hi) = all.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
        (l.min(v), h.max(v))
    });
    let tolerance = SERIES_FRACTION * (hi - lo);
    if tolerance.is_nan() || tolerance <= 0.0 {
        return;
    }
    let covers = |a: &Curve, b: &Curve| {
        !a.y.is_empty()
            && a.y.len() == b.y.len()
            && a.y
                .iter()
                .zip(&b.y)
                .all(|(x, y)| (x - y).abs() <= tolerance)
    };
    let how = format!("{} % of the range", libm::round(SERIES_FRACTION * 100.0));
    mark_covered(series, covers, &how);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::Role;

    fn curve(label: &str, role: Role, adev: &[f64]) -> Curve {
        let tau = (0..adev.len()).map(|k| f64::from(1u32 << k)).collect();
        Curve::new(label, role, tau, adev.to_vec())
    }

    /// The mean, 1 % from the Kalman curve everywhere, is under it (the Kalman curve is drawn
    /// last whatever the list order); the optimal combination, 10 % off at one τ, is not; the
    /// Kalman curve itself, on top, is never "under".
    #[test]
    fn a_curve_is_under_the_topmost_curve_that_covers_it() {
        let mut curves = vec![
            curve("virtual gyro (Kalman)", Role::Kalman, &[10.0, 5.0, 3.0]),
            curve("mean of gyros", Role::Mean, &[10.1, 5.05, 3.03]),
            curve("optimal combination", Role::Optimal, &[10.0, 5.5, 3.0]),
            curve("gyro_1", Role::Gyro(0), &[20.0, 9.0, 6.0]),
        ];
        allan(&mut curves);
        let labels: Vec<&str> = curves.iter().map(|c| c.label.as_str()).collect();
        assert_eq!(
            labels,
            [
                "virtual gyro (Kalman)",
                "mean of gyros (under virtual gyro (Kalman), within 3 %)",
                "optimal combination",
                "gyro_1"
            ]
        );
    }

    #[test]
    fn series_under_another_say_so() {
        let s = |label: &str, role, values: Vec<f64>| Curve::steps(label, role, 0.0, 1.0, values);
        let mut all = vec![
            s("gyro_1", Role::Gyro(0), vec![-100.0, 100.0, -90.0, 95.0]),
            s("mean of gyros", Role::Mean, vec![-1.0, 1.0, -0.5, 0.6]),
            s(
                "virtual gyro (Kalman)",
                Role::Kalman,
                vec![-1.2, 1.1, -0.4, 0.5],
            ),
        ];
        series(&mut all);
        assert_eq!(
            all[1].label,
            "mean of gyros (under virtual gyro (Kalman), within 1 % of the range)"
        );
        assert_eq!(all[0].label, "gyro_1");
        assert_eq!(all[2].label, "virtual gyro (Kalman)");
    }
}
