//! The unit of a time column whose name does not say it.

use super::*;

/// Unix-epoch stamps (years 2000–2100) in each unit: the first stamp's size says the unit.
pub(super) const EPOCH_RANGES: [(TimeUnit, f64, f64); 4] = [
    (TimeUnit::S, 9.4e8, 4.2e9),
    (TimeUnit::Ms, 9.4e11, 4.2e12),
    (TimeUnit::Us, 9.4e14, 4.2e15),
    (TimeUnit::Ns, 9.4e17, 4.2e18),
];

/// Slowest rate a sub-second unit is taken to give, Hz: steps of 1 or more are read in the
/// first of ms, µs, ns that gives at least this rate.
pub(super) const SLOWEST_INFERRED_HZ: f64 = 10.0;

/// The unit of a time column whose name does not say it, and how it was found: from the
/// first stamp when it is a Unix time in some unit, else from the median step (below 1: s;
/// else the first of ms, µs, ns that gives at least 10 Hz). `raw` are the stamps less
/// `origin`, in the column's unit.
pub(super) fn infer_time_unit(origin: f64, raw: &[f64]) -> (TimeUnit, String) {
    let first = (origin + raw[0]).abs();
    if let Some(&(u, _, _)) = EPOCH_RANGES
        .iter()
        .find(|(_, lo, hi)| (*lo..*hi).contains(&first))
    {
        return (
            u,
            format!(
                "the name says no unit; the first stamp is a Unix time in {}",
                u.label()
            ),
        );
    }
    let step = median_step(raw);
    let unit = if step.is_nan() || step < 1.0 {
        TimeUnit::S
    } else {
        [TimeUnit::Ms, TimeUnit::Us]
            .into_iter()
            .find(|u| u.per_second() / step >= SLOWEST_INFERRED_HZ)
            .unwrap_or(TimeUnit::Ns)
    };
    (
        unit,
        format!(
            "the name says no unit; read from the steps of {}; name the column time_s, t_ms, timestamp [us] or timestamp [ns] to say",
            crate::format::number(step, 4)
        ),
    )
}
