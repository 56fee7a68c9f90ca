//! Unit conversions between the paper's display units and the internal ones.
//!
//! Internally time is in seconds and rate in degrees per second (°/s). The paper quotes
//! noise terms in hour-based units; this module is the only place where the factors
//! 60, 3600 and 216000 appear (docs/model.md §1).
//!
//! | quantity | paper's unit | internal unit |
//! |---|---|---|
//! | angle random walk N | °/√h | °/√s |
//! | rate random walk K | °/h/√h | °/s/√s |
//! | bias (drift, instability B, Gauss–Markov σ, constant) | °/h | °/s |
//! | Gauss–Markov correlation time τc | s | s |
//! | rate ramp R | °/h² | °/s² |
//! | angle quantization Q (IEEE 952; angle step √12·Q) | ° | ° |
//! | rate quantization step | °/s | °/s |
//! | noise density (one-sided √PSD) | °/s/√Hz | °/s/√Hz |
//! | rate-model noise √q_ω | °/h/√s | q_ω in (°/s)²/s |
//!
//! Config keys: `bias_instability_deg_h`, `gauss_markov_sigma_deg_h` and
//! `constant_bias_deg_h` convert with [`bias_to_internal`], `rate_ramp_deg_h2` with
//! [`rate_ramp_to_internal`]; `gauss_markov_time_s`, `angle_quantization_deg` and
//! `quantization_deg_s` are already in internal units.

/// Seconds in one hour.
pub(crate) const SECONDS_PER_HOUR: f64 = 3600.0;
/// √(seconds per hour): the factor between °/√h and °/√s.
pub(crate) const SQRT_SECONDS_PER_HOUR: f64 = 60.0;
/// (seconds per hour)^1.5: the factor between °/h/√h and °/s/√s.
pub(crate) const SECONDS_PER_HOUR_POW_1_5: f64 = 216_000.0;

/// Angle random walk: °/√h → °/√s.
///
/// ```
/// assert_eq!(gyroarray::units::arw_to_internal(60.0), 1.0);
/// ```
pub fn arw_to_internal(arw_deg_rt_h: f64) -> f64 {
    arw_deg_rt_h / SQRT_SECONDS_PER_HOUR
}

/// Angle random walk: °/√s → °/√h.
pub fn arw_from_internal(arw_deg_rt_s: f64) -> f64 {
    arw_deg_rt_s * SQRT_SECONDS_PER_HOUR
}

/// Rate random walk: °/h/√h (also written °/h^1.5) → °/s/√s.
///
/// ```
/// assert_eq!(gyroarray::units::rrw_to_internal(216000.0), 1.0);
/// ```
pub fn rrw_to_internal(rrw_deg_h_rt_h: f64) -> f64 {
    rrw_deg_h_rt_h / SECONDS_PER_HOUR_POW_1_5
}

/// Rate random walk: °/s/√s → °/h/√h.
pub(crate) fn rrw_from_internal(rrw_deg_s_rt_s: f64) -> f64 {
    rrw_deg_s_rt_s * SECONDS_PER_HOUR_POW_1_5
}

/// Bias (drift, instability or constant offset): °/h → °/s.
pub fn bias_to_internal(bias_deg_h: f64) -> f64 {
    bias_deg_h / SECONDS_PER_HOUR
}

/// Bias: °/s → °/h.
pub fn bias_from_internal(bias_deg_s: f64) -> f64 {
    bias_deg_s * SECONDS_PER_HOUR
}

/// Rate ramp: °/h² → °/s².
///
/// ```
/// assert_eq!(gyroarray::units::rate_ramp_to_internal(3600.0 * 3600.0), 1.0);
/// ```
pub fn rate_ramp_to_internal(ramp_deg_h2: f64) -> f64 {
    ramp_deg_h2 / (SECONDS_PER_HOUR * SECONDS_PER_HOUR)
}

/// Rate ramp: °/s² → °/h².
///
/// ```
/// use gyroarray::units::{rate_ramp_from_internal, rate_ramp_to_internal};
/// assert_eq!(rate_ramp_from_internal(1.0), 12_960_000.0);
/// assert_eq!(rate_ramp_from_internal(rate_ramp_to_internal(0.25)), 0.25);
/// ```
pub fn rate_ramp_from_internal(ramp_deg_s2: f64) -> f64 {
    ramp_deg_s2 * (SECONDS_PER_HOUR * SECONDS_PER_HOUR)
}

/// Noise density (square root of the one-sided PSD, °/s/√Hz) of white rate noise
/// with angle random walk `arw_deg_rt_s` (°/√s): ND = √2 · N.
#[cfg(test)]
pub(crate) fn noise_density_from_arw(arw_deg_rt_s: f64) -> f64 {
    core::f64::consts::SQRT_2 * arw_deg_rt_s
}

/// Angle random walk (°/√s) of white rate noise with one-sided noise density
/// `nd_deg_s_rt_hz` (°/s/√Hz): N = ND / √2.
#[cfg(test)]
pub(crate) fn arw_from_noise_density(nd_deg_s_rt_hz: f64) -> f64 {
    nd_deg_s_rt_hz / core::f64::consts::SQRT_2
}

/// Rate-model noise: √q_ω in °/h/√s (the paper writes "°/h") → q_ω in (°/s)²/s.
///
/// ```
/// let q = gyroarray::units::q_omega_to_internal(3600.0);
/// assert_eq!(q, 1.0);
/// ```
pub fn q_omega_to_internal(sqrt_q_omega_deg_h_rt_s: f64) -> f64 {
    let s = sqrt_q_omega_deg_h_rt_s / SECONDS_PER_HOUR;
    s * s
}

/// Rate-model noise: q_ω in (°/s)²/s → √q_ω in °/h/√s.
pub(crate) fn q_omega_from_internal(q_omega_deg2_s3: f64) -> f64 {
    libm::sqrt(q_omega_deg2_s3) * SECONDS_PER_HOUR
}

/// Hours → seconds.
#[cfg(test)]
pub(crate) fn hours_to_seconds(hours: f64) -> f64 {
    hours * SECONDS_PER_HOUR
}

/// Degrees → radians (for exports in SI units, e.g. Kalibr's `imu.yaml`).
pub(crate) fn deg_to_rad(deg: f64) -> f64 {
    deg * (core::f64::consts::PI / 180.0)
}

/// Radians per second → degrees per second (a log's rad/s rates into the internal °/s).
pub fn rad_s_to_deg_s(rate_rad_s: f64) -> f64 {
    rate_rad_s * (180.0 / core::f64::consts::PI)
}

/// Millidegrees per second → degrees per second.
pub fn mdeg_s_to_deg_s(rate_mdeg_s: f64) -> f64 {
    rate_mdeg_s * 1e-3
}

/// Standard gravity, m/s² (an accelerometer's g into m/s²).
pub(crate) const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-15 * a.abs().max(b.abs()).max(1e-300)
    }

    #[test]
    fn hand_computed_values() {
        // 0.0833 °/√h = 0.0833/60 °/√s (paper Table 1 ARW).
        assert!(close(arw_to_internal(0.0833), 0.001_388_333_333_333_333_3));
        // 600 °/h/√h = 600/216000 °/s/√s = 1/360.
        assert!(close(rrw_to_internal(600.0), 1.0 / 360.0));
        // 224.2 °/h = 0.062277... °/s (Table 5 bias drift).
        assert!(close(bias_to_internal(224.2), 224.2 / 3600.0));
        // √q_ω = 11500 °/h/√s → q_ω = (11500/3600)² (°/s)²/s.
        assert!(close(
            q_omega_to_internal(11500.0),
            (11500.0f64 / 3600.0).powi(2)
        ));
        // 1.57 °/√h → noise density √2·1.57/60 = 0.0370 °/s/√Hz (Table 5 reads 0.040).
        let nd = noise_density_from_arw(arw_to_internal(1.57));
        assert!((nd - 0.037_005).abs() < 1e-5, "{nd}");
    }

    #[test]
    fn round_trips() {
        for &v in &[0.0, 1e-9, 0.0833, 1.57, 600.0, 11500.0, 1e9] {
            assert!(close(arw_from_internal(arw_to_internal(v)), v));
            assert!(close(rrw_from_internal(rrw_to_internal(v)), v));
            assert!(close(bias_from_internal(bias_to_internal(v)), v));
            assert!(close(q_omega_from_internal(q_omega_to_internal(v)), v));
            assert!(close(arw_from_noise_density(noise_density_from_arw(v)), v));
        }
    }

    #[test]
    fn factors_are_consistent() {
        assert_eq!(
            SQRT_SECONDS_PER_HOUR * SQRT_SECONDS_PER_HOUR,
            SECONDS_PER_HOUR
        );
        assert_eq!(
            SECONDS_PER_HOUR * SQRT_SECONDS_PER_HOUR,
            SECONDS_PER_HOUR_POW_1_5
        );
        assert!(close(deg_to_rad(180.0), core::f64::consts::PI));
        assert_eq!(hours_to_seconds(0.5), 1800.0);
    }
}
