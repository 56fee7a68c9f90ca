//! Checks of the chosen channels before any analysis, each a note that names the channel,
//! says what looks wrong and what to do. They do not refuse the record: a constant channel
//! is data (its Allan deviation is zero), and a note can be wrong (a navigation-grade gyro in
//! °/s stays within ±0.05 °/s too).

use super::log::{Quantity, UnitSource};
use super::report::{list_some, ChannelFound};
use crate::format::{number, Action};
use crate::record::Record;

/// Largest |rate| a gyro measures, °/s; beyond it a channel is not a rate in °/s.
pub(crate) const MAX_PLAUSIBLE_DEG_S: f64 = 1e4;

/// A channel whose unit is assumed and whose every sample stays within this many °/s looks
/// like rad/s read as °/s.
pub(crate) const RAD_S_LIKE_DEG_S: f64 = 0.05;

/// Samples a channel needs before it is called time-like for increasing at every sample.
pub(crate) const TIME_LIKE_MIN_SAMPLES: usize = 10;

/// Sample rates outside this range (Hz) suggest a time column read in the wrong unit.
pub(crate) const PLAUSIBLE_RATE_HZ: (f64, f64) = (1e-3, 1e5);

/// The notes for the chosen channels of `record`, described in `found`.
pub(crate) fn notes(record: &Record, found: &[ChannelFound]) -> Vec<String> {
    let rate_hz = record.sample_rate_hz();
    let mut out = Vec::new();
    let chosen: Vec<&ChannelFound> = found.iter().filter(|c| c.chosen).collect();
    let accel = chosen
        .first()
        .is_some_and(|c| c.quantity == Quantity::Acceleration);
    let assumed: Vec<String> = chosen
        .iter()
        .filter(|c| c.unit_source == UnitSource::Assumed && c.quantity == Quantity::AngularRate)
        .map(|c| c.name.clone())
        .collect();
    if !assumed.is_empty() {
        out.push(format!(
            "{}: °/s assumed (nothing in the file says); if they are in another unit, give it ({})",
            list_some(&assumed, 6),
            Action::GiveUnit
        ));
    }
    let mut units: Vec<&str> = chosen.iter().map(|c| c.unit.label()).collect();
    units.sort_unstable();
    units.dedup();
    if units.len() > 1 {
        let each: Vec<String> = chosen
            .iter()
            .map(|c| format!("{} in {} {}", c.name, c.unit.label(), c.unit_source.label()))
            .collect();
        out.push(format!(
            "the channels are in different units, each converted to {}: {}",
            if accel { "m/s²" } else { "°/s" },
            list_some(&each, 8)
        ));
    }
    for (k, (name, y)) in record.names().iter().zip(record.channels()).enumerate() {
        let unit_assumed = chosen
            .get(k)
            .is_some_and(|c| c.unit_source == UnitSource::Assumed);
        let note = if accel {
            shape_note(name, y, "m/s²")
        } else {
            channel_note(name, y, record.peak_abs(k), unit_assumed)
        };
        if let Some(note) = note {
            out.push(note);
        }
    }
    let (lo, hi) = PLAUSIBLE_RATE_HZ;
    if !(lo..=hi).contains(&rate_hz) {
        out.push(format!(
            "a sample rate of {} Hz is implausible for a gyro: if the time column is in another unit, name it so (time_s, t_ms, timestamp [us], timestamp [ns]), or leave it out and give the rate",
            number(rate_hz, 4)
        ));
    }
    out
}

/// What looks wrong with one gyro channel (°/s) whose largest |y| is `max`, if anything.
fn channel_note(name: &str, y: &[f64], max: f64, unit_assumed: bool) -> Option<String> {
    if let Some(note) = shape_note(name, y, "°/s") {
        return Some(note);
    }
    if max > MAX_PLAUSIBLE_DEG_S {
        return Some(format!(
            "{name} reaches {} °/s, beyond any gyro's range (10⁴ °/s): check its unit ({}) or whether it is a rate at all",
            number(max, 4),
            Action::CheckUnit
        ));
    }
    if unit_assumed && max < RAD_S_LIKE_DEG_S {
        return Some(format!(
            "{name} stays within ±{} °/s, small for °/s and usual for rad/s: if the file is in rad/s, say so ({})",
            number(max, 3),
            Action::SayRadS
        ));
    }
    None
}

/// A channel (in `unit`) that increases or decreases at every sample, or is constant.
fn shape_note(name: &str, y: &[f64], unit: &str) -> Option<String> {
    let increasing = y.windows(2).all(|w| w[1] > w[0]);
    let decreasing = y.windows(2).all(|w| w[1] < w[0]);
    if y.len() >= TIME_LIKE_MIN_SAMPLES && (increasing || decreasing) {
        return Some(format!(
            "{name} {} at every sample, like a time stamp: if it is the time, name its column time_s, t_ms or timestamp [ns]; otherwise leave it out ({})",
            if increasing { "increases" } else { "decreases" },
            Action::LeaveOut
        ));
    }
    if y.iter().all(|&v| v == y[0]) {
        return Some(format!(
            "{name} is constant ({} {unit} at every sample): its Allan deviation is zero; leave it out ({})",
            number(y[0], 6),
            Action::LeaveOut
        ));
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn note(name: &str, y: &[f64], unit_assumed: bool) -> Option<String> {
        let rec = Record::new(1.0, vec![name.into()], vec![y.to_vec()]).unwrap();
        channel_note(name, y, rec.peak_abs(0), unit_assumed)
    }

    #[test]
    fn each_check_names_the_channel_and_what_to_do() {
        let ramp: Vec<f64> = (0..20).map(|k| 1e9 + f64::from(k) * 1e7).collect();
        let n = note("gyro_1", &ramp, true).unwrap();
        assert!(
            n.starts_with("gyro_1 increases at every sample, like a time stamp"),
            "{n}"
        );
        let down: Vec<f64> = ramp.iter().map(|v| -v).collect();
        assert!(note("g", &down, false).unwrap().contains("decreases"));
        // Nine increasing samples are not yet time-like.
        assert!(note("g", &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0], false).is_none());
        assert!(note("g", &[2.0; 5], false)
            .unwrap()
            .contains("is constant (2 °/s"));
        let n = note("g", &[1.0, -2e4, 3.0], false).unwrap();
        assert!(
            n.starts_with("g reaches 2") && n.contains("°/s, beyond any gyro's range"),
            "{n}"
        );
        let small = [0.001, -0.002, 0.0015];
        assert!(note("g", &small, true).unwrap().contains("usual for rad/s"));
        assert!(
            note("g", &small, false).is_none(),
            "a unit the file states is not doubted"
        );
        assert!(note("g", &[0.3, -0.2, 0.5], true).is_none());
    }
}
