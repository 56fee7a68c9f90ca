//! Whether a channel looks static. Allan analysis (IEEE Std 952) assumes a sensor at rest:
//! everything in the record is taken as the sensor's noise. A record taken in motion (a
//! flight) puts its motion into the "noise terms". Two signs give a record away, each with a
//! fixed rule (docs/model.md §5, "Is the record static?"):
//!
//! - **spread**: the rate's standard deviation (its mean removed) is more than
//!   [`SPREAD_LIMIT`] times its white noise's σ_w: the variance is 10⁴ times the noise
//!   floor's, far beyond the drift of a static gyro over a record of hours (the paper's
//!   simulated arrays reach about 15). σ_w is estimated robustly from consecutive samples,
//!   σ_w = 1.4826·MAD(y_k − y_{k−1})/√2 (for white noise the differences have standard
//!   deviation √2·σ_w and 1.4826·MAD is a normal standard deviation): a turn or a spike moves
//!   few differences, where the noise density (a band of the PSD) takes in the motion's
//!   leakage;
//! - **periodic content**: a spectral line in the Welch PSD — a bin more than
//!   [`LINE_PROMINENCE`] times the median of the bins on each side of it — whose power (the
//!   bins of its main lobe above that floor) is at least the white-noise variance σ_w², a
//!   sinusoid of rms amplitude σ_w or more. Noise alone reaches that power only with a few
//!   bins to a segment (for 256-sample segments a noise bin would need about 20 times the
//!   floor, which a Welch average of two or more segments almost never gives); a smooth
//!   drift spectrum is never above the floor on both sides.
//!
//! The verdict is a warning, not a refusal: the numbers are still computed, and the warning
//! says what gave the record away.

use serde::Serialize;

use super::psd::Psd;
use crate::record::Series;

/// The rate's standard deviation over the white noise's above which a channel does not look
/// static.
pub(crate) const SPREAD_LIMIT: f64 = 100.0;
/// How far a spectral line's peak bin must stand above the median of its neighbours on each
/// side.
pub(crate) const LINE_PROMINENCE: f64 = 10.0;
/// The bins either side of a peak that hold its main lobe (a periodic Hann window's lobe is
/// ±2 bins wide).
const LOBE_BINS: usize = 2;
/// The bins on each side, beyond the main lobe, whose median is a line's floor.
const SIDE_BINS: usize = 16;
/// Fewest bins on each side for a floor.
const MIN_SIDE_BINS: usize = 3;

/// One sign that a channel was not at rest.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "sign", rename_all = "snake_case")]
pub(crate) enum MotionSign {
    /// The rate spreads far more than its white noise.
    Spread {
        /// The rate's standard deviation, °/s.
        std_deg_s: f64,
        /// The white noise's, from consecutive samples (module docs), °/s.
        white_std_deg_s: f64,
    },
    /// A periodic rate well above the white noise.
    Periodic {
        /// The line's frequency, Hz.
        freq_hz: f64,
        /// Its amplitude (peak), √2 times its rms, °/s.
        amplitude_deg_s: f64,
        /// The white noise's standard deviation, °/s.
        white_std_deg_s: f64,
    },
}

/// A channel that does not look static, and what gave it away.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct NotStatic {
    /// The channel.
    pub(crate) channel: String,
    /// What gave it away (one or both signs).
    pub(crate) signs: Vec<MotionSign>,
    /// The warning in words.
    pub(crate) statement: String,
}

/// The signs of motion in the channel `name` (rate `y`, °/s) with its Welch `psd` and its
/// differences' median and scale ([`super::spikes::difference_scale`]); `None` when it looks
/// static by both rules of the module docs (or its differences have no spread to compare
/// with, a rate quantized coarser than its noise).
pub fn check(
    name: &str,
    y: Series<'_>,
    psd: &Psd,
    differences: Option<(f64, f64)>,
) -> Option<NotStatic> {
    // The white noise's standard deviation: that of the differences over √2.
    let white = differences.map_or(0.0, |(_, s)| s / core::f64::consts::SQRT_2);
    if white <= 0.0 {
        return None;
    }
    let mut signs = Vec::new();
    let std = std_dev(y.samples());
    if std > SPREAD_LIMIT * white {
        signs.push(MotionSign::Spread {
            std_deg_s: std,
            white_std_deg_s: white,
        });
    }
    if let Some((freq_hz, power)) = strongest_line(psd) {
        if power >= white * white {
            signs.push(MotionSign::Periodic {
                freq_hz,
                amplitude_deg_s: libm::sqrt(2.0 * power),
                white_std_deg_s: white,
            });
        }
    }
    if signs.is_empty() {
        return None;
    }
    let said: Vec<String> = signs.iter().map(MotionSign::in_words).collect();
    Some(NotStatic {
        channel: name.to_string(),
        statement: format!(
            "{name} does not look static: {}. Allan analysis assumes a sensor at rest, so the noise terms of this record include its motion.",
            said.join("; and ")
        ),
        signs,
    })
}

impl MotionSign {
    fn in_words(&self) -> String {
        use crate::format::sig;
        match *self {
            MotionSign::Spread {
                std_deg_s,
                white_std_deg_s,
            } => format!(
                "its rate spreads {} times more than its white noise (standard deviation {} °/s against {} °/s; a static gyro stays below {} times)",
                sig(std_deg_s / white_std_deg_s, 2),
                sig(std_deg_s, 3),
                sig(white_std_deg_s, 3),
                sig(SPREAD_LIMIT, 3)
            ),
            MotionSign::Periodic {
                freq_hz,
                amplitude_deg_s,
                white_std_deg_s,
            } => format!(
                "it holds a periodic rate of amplitude {} °/s at {} Hz, above its white noise ({} °/s standard deviation)",
                sig(amplitude_deg_s, 2),
                sig(freq_hz, 3),
                sig(white_std_deg_s, 2)
            ),
        }
    }
}

/// The population standard deviation of `y`.
fn std_dev(y: &[f64]) -> f64 {
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    libm::sqrt(y.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n)
}

/// The most powerful line of `psd` (its frequency and its power above the floor,
/// (°/s)²), among the bins that stand [`LINE_PROMINENCE`] times above the median of the
/// bins on each side of their main lobe.
fn strongest_line(psd: &Psd) -> Option<(f64, f64)> {
    let s = &psd.psd;
    let df = psd.freq_hz.get(1)? - psd.freq_hz[0];
    let median = |v: &[f64]| {
        let mut v = v.to_vec();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let mut best: Option<(f64, f64)> = None;
    // Bin 0 (the segments' means are removed) is never a line's floor.
    for k in 1..s.len() {
        let left = k.saturating_sub(LOBE_BINS + SIDE_BINS).max(1)..k.saturating_sub(LOBE_BINS);
        let right = (k + LOBE_BINS + 1).min(s.len())..(k + LOBE_BINS + 1 + SIDE_BINS).min(s.len());
        if left.len() < MIN_SIDE_BINS || right.len() < MIN_SIDE_BINS {
            continue;
        }
        let floor = median(&s[left]).max(median(&s[right]));
        let is_peak = s[k] >= s[k - 1] && s[k] >= s[k + 1];
        if !(is_peak && s[k] > LINE_PROMINENCE * floor) {
            continue;
        }
        let power = s[k - LOBE_BINS..=k + LOBE_BINS]
            .iter()
            .map(|v| (v - floor).max(0.0))
            .sum::<f64>()
            * df;
        if best.is_none_or(|(_, p)| power > p) {
            best = Some((psd.freq_hz[k], power));
        }
    }
    best
}

#[cfg(test)]
mod tests;
