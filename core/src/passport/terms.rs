//! Each term of a sensor model in IEEE 952 units, in SI, and per sample at a rate.

use serde::Serialize;

use super::{Coefficient, Sensor, SensorModel};
use crate::analysis::identify::Term;
use crate::units;

/// A number with its unit and, where estimated, its standard error.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub(crate) struct Num {
    /// The value.
    pub(crate) value: f64,
    /// One standard error, same unit (`None`: given without uncertainty).
    pub(crate) std_err: Option<f64>,
    /// The unit.
    pub(crate) unit: &'static str,
}

impl Num {
    /// `c` times `k`, in `unit`.
    pub(crate) fn of(c: Coefficient, k: f64, unit: &'static str) -> Num {
        let c = c.scaled(k);
        Num {
            value: c.value,
            std_err: c.std_err,
            unit,
        }
    }
}

/// One term of the passport.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TermEntry {
    /// `angle random walk`, `velocity random walk`, `bias instability`, …
    pub(crate) name: &'static str,
    /// IEEE 952's symbol: N, B or K.
    pub(crate) symbol: &'static str,
    /// In IEEE 952's units (°/√h, °/h, °/h/√h; m/s/√h, mg, m/s²/√s).
    pub(crate) ieee: Num,
    /// In SI continuous-time units (rad/s/√Hz, rad/s, rad/s²/√Hz; m/s²/√Hz, m/s², m/s³/√Hz).
    pub(crate) si: Num,
    /// The per-sample σ at the log's rate (SI; white noise: N·√f, random walk: K/√f).
    pub(crate) per_sample_log: Option<Num>,
    /// The per-sample σ at the rate the user gave.
    pub(crate) per_sample_rate: Option<Num>,
    /// How the per-sample σ follows from the term, or why there is none.
    pub(crate) per_sample_formula: &'static str,
}

/// The term's name for `sensor`.
pub(super) fn name(sensor: Sensor, term: Term) -> &'static str {
    match (sensor, term) {
        (Sensor::Accelerometer, Term::AngleRandomWalk) => "velocity random walk",
        (Sensor::Accelerometer, Term::RateRandomWalk) => "acceleration random walk",
        (_, t) => t.name(),
    }
}

/// The factor from the internal unit of `sensor` to SI (rad-based for a gyro).
pub(crate) fn si_factor(sensor: Sensor) -> f64 {
    match sensor {
        Sensor::Gyro => units::deg_to_rad(1.0),
        Sensor::Accelerometer => 1.0,
    }
}

/// The IEEE-unit factor and unit of the three terms of `sensor`: (N, B, K).
fn ieee(sensor: Sensor) -> [(f64, &'static str); 3] {
    match sensor {
        Sensor::Gyro => [
            (units::arw_from_internal(1.0), "°/√h"),
            (units::bias_from_internal(1.0), "°/h"),
            (units::rrw_from_internal(1.0), "°/h/√h"),
        ],
        Sensor::Accelerometer => [
            (units::arw_from_internal(1.0), "m/s/√h"),
            (1e3 / units::STANDARD_GRAVITY_M_S2, "mg"),
            (1.0, "m/s²/√s"),
        ],
    }
}

/// The SI units of the three terms of `sensor` (continuous time), and of a sample.
pub(crate) fn si_units(sensor: Sensor) -> [&'static str; 4] {
    match sensor {
        Sensor::Gyro => ["rad/s/√Hz", "rad/s", "rad/s²/√Hz", "rad/s"],
        Sensor::Accelerometer => ["m/s²/√Hz", "m/s²", "m/s³/√Hz", "m/s²"],
    }
}

/// The passport entries of `m`, with per-sample values at `log_hz` and `rate_hz`.
pub(crate) fn entries(
    m: &SensorModel,
    log_hz: Option<f64>,
    rate_hz: Option<f64>,
) -> Vec<TermEntry> {
    let s = m.sensor;
    let si = si_factor(s);
    let [n_u, b_u, k_u] = ieee(s);
    let [n_si, b_si, k_si, sample] = si_units(s);
    let mut out = Vec::new();
    if let Some(n) = m.white {
        let at = |f: Option<f64>| f.map(|f| Num::of(n, si * libm::sqrt(f), sample));
        out.push(TermEntry {
            name: name(s, Term::AngleRandomWalk),
            symbol: "N",
            ieee: Num::of(n, n_u.0, n_u.1),
            si: Num::of(n, si, n_si),
            per_sample_log: at(log_hz),
            per_sample_rate: at(rate_hz),
            per_sample_formula: "σ = N·√f (white noise averaged over each sample period)",
        });
    }
    if let Some(b) = m.bias_instability {
        out.push(TermEntry {
            name: name(s, Term::BiasInstability),
            symbol: "B",
            ieee: Num::of(b, b_u.0, b_u.1),
            si: Num::of(b, si, b_si),
            per_sample_log: None,
            per_sample_rate: None,
            per_sample_formula: "none: flicker noise is not white at any rate; its Allan floor is 0.664·B whatever the rate",
        });
    }
    if let Some(k) = m.random_walk {
        let at = |f: Option<f64>| f.map(|f| Num::of(k, si / libm::sqrt(f), sample));
        out.push(TermEntry {
            name: name(s, Term::RateRandomWalk),
            symbol: "K",
            ieee: Num::of(k, k_u.0, k_u.1),
            si: Num::of(k, si, k_si),
            per_sample_log: at(log_hz),
            per_sample_rate: at(rate_hz),
            per_sample_formula: "bias step σ = K/√f per sample",
        });
    }
    out
}
