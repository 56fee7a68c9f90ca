//! The run configuration as JSON: the same file for the CLI and the page.
//!
//! Keys are in the paper's units and carry them in their names. Unknown keys are an error, so
//! a typo fails instead of being ignored. Optional keys that are omitted mean "absent" (that
//! noise term is not simulated); see [`ArrayConfig`] for every key and its default.
//!
//! ```
//! let cfg = gyroarray::model::config::ArrayConfig::from_json(r#"{
//!     "sample_rate_hz": 10, "duration_s": 60, "seed": 42, "gyros": 8,
//!     "arw_deg_rt_h": 0.0833, "rrw_deg_h_rt_h": 600, "rrw_correlation": -0.13
//! }"#).unwrap();
//! let model = cfg.validate().unwrap();
//! assert_eq!(model.gyros(), 8);
//! assert_eq!(model.samples(), 600);
//! ```

use serde::{Deserialize, Serialize};

use crate::model::ModelError;

/// √q_ω used when a config has no `filter` section: the paper's Section 5.2.2 value.
pub const DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S: f64 = 11_500.0;

/// √q_ω as the user typed it, or [`DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S`] when they left it empty.
pub fn sqrt_q_omega_or_default(typed: Option<f64>) -> f64 {
    typed.unwrap_or(DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S)
}

/// A value shared by every gyro, or one value per gyro.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(
    untagged,
    expecting = "expected a number or a list of numbers, one per gyro"
)]
pub enum PerGyro {
    /// The same value for every gyro.
    Shared(f64),
    /// One value per gyro, in gyro order.
    Each(Vec<f64>),
}

impl Default for PerGyro {
    fn default() -> Self {
        PerGyro::Shared(0.0)
    }
}

/// A correlation structure between the gyros: a constant ρ for every pair (eq. 26) or a
/// full N×N matrix (eq. 6).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(
    untagged,
    expecting = "expected a number (constant correlation) or an N×N list of lists"
)]
pub enum Correlation {
    /// The same correlation factor ρ between every pair of gyros.
    Constant(f64),
    /// The full correlation matrix, row by row.
    Matrix(Vec<Vec<f64>>),
}

impl Default for Correlation {
    fn default() -> Self {
        Correlation::Constant(0.0)
    }
}

/// The true input angular rate ω(t) applied to every gyro of the array (°/s).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize, Default)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(tag = "kind", rename_all = "snake_case", try_from = "RawInput")]
pub enum InputProfile {
    /// ω = 0: a static (zero-rate) test, as in all of the paper's results.
    #[default]
    Zero,
    /// ω = `rate_deg_s`.
    Constant {
        /// The constant rate (°/s).
        rate_deg_s: f64,
    },
    /// ω = `offset_deg_s` + `amplitude_deg_s`·sin(2π·`frequency_hz`·t + `phase_deg`).
    Sine {
        /// Peak amplitude (°/s).
        amplitude_deg_s: f64,
        /// Frequency (Hz).
        frequency_hz: f64,
        /// Phase at t = 0 (degrees).
        phase_deg: f64,
        /// Constant offset (°/s).
        offset_deg_s: f64,
    },
    /// ω = 0 before `at_s`, `rate_deg_s` from `at_s` on.
    Step {
        /// Rate after the step (°/s).
        rate_deg_s: f64,
        /// Time of the step (s).
        at_s: f64,
    },
    /// Linear chirp: ω = A·sin(2π(f0·t + (f1 − f0)·t²/(2·D))) over the record length D.
    Chirp {
        /// Peak amplitude (°/s).
        amplitude_deg_s: f64,
        /// Frequency at t = 0 (Hz).
        f0_hz: f64,
        /// Frequency at the end of the record (Hz).
        f1_hz: f64,
    },
}

/// The true input rate of `profile` at time `t_s` for a record of `duration_s` (°/s).
pub(crate) fn input_rate(profile: &InputProfile, t_s: f64, duration_s: f64) -> f64 {
    use core::f64::consts::TAU;
    match *profile {
        InputProfile::Zero => 0.0,
        InputProfile::Constant { rate_deg_s } => rate_deg_s,
        InputProfile::Sine {
            amplitude_deg_s,
            frequency_hz,
            phase_deg,
            offset_deg_s,
        } => {
            let phase = phase_deg.to_radians();
            offset_deg_s + amplitude_deg_s * libm::sin(TAU * frequency_hz * t_s + phase)
        }
        InputProfile::Step { rate_deg_s, at_s } => {
            if t_s >= at_s {
                rate_deg_s
            } else {
                0.0
            }
        }
        InputProfile::Chirp {
            amplitude_deg_s,
            f0_hz,
            f1_hz,
        } => {
            let sweep = (f1_hz - f0_hz) / (2.0 * duration_s);
            amplitude_deg_s * libm::sin(TAU * (f0_hz * t_s + sweep * t_s * t_s))
        }
    }
}

/// The `input` object as written: a kind and that kind's fields, so a wrongly typed field is
/// reported by its own key path and a field of another kind is refused.
#[derive(Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
struct RawInput {
    kind: String,
    rate_deg_s: Option<f64>,
    amplitude_deg_s: Option<f64>,
    frequency_hz: Option<f64>,
    phase_deg: Option<f64>,
    offset_deg_s: Option<f64>,
    at_s: Option<f64>,
    f0_hz: Option<f64>,
    f1_hz: Option<f64>,
}

impl TryFrom<RawInput> for InputProfile {
    type Error = String;

    fn try_from(r: RawInput) -> Result<Self, String> {
        let kind = r.kind.as_str();
        let fields: [(&str, Option<f64>); 8] = [
            ("rate_deg_s", r.rate_deg_s),
            ("amplitude_deg_s", r.amplitude_deg_s),
            ("frequency_hz", r.frequency_hz),
            ("phase_deg", r.phase_deg),
            ("offset_deg_s", r.offset_deg_s),
            ("at_s", r.at_s),
            ("f0_hz", r.f0_hz),
            ("f1_hz", r.f1_hz),
        ];
        let (required, optional): (&[&str], &[&str]) = match kind {
            "zero" => (&[], &[]),
            "constant" => (&["rate_deg_s"], &[]),
            "sine" => (
                &["amplitude_deg_s", "frequency_hz"],
                &["phase_deg", "offset_deg_s"],
            ),
            "step" => (&["rate_deg_s", "at_s"], &[]),
            "chirp" => (&["amplitude_deg_s", "f0_hz", "f1_hz"], &[]),
            other => {
                return Err(format!(
                    "kind \"{other}\" is not known; use zero, constant, sine, step or chirp"
                ))
            }
        };
        let mut get = std::collections::BTreeMap::new();
        for (name, value) in fields {
            match value {
                Some(v) if required.contains(&name) || optional.contains(&name) => {
                    get.insert(name, v);
                }
                Some(_) => {
                    return Err(format!("{name} does not belong to kind \"{kind}\""));
                }
                None if required.contains(&name) => {
                    return Err(format!("{name} is required for kind \"{kind}\""));
                }
                None => {}
            }
        }
        let v = |name: &str| get.get(name).copied().unwrap_or(0.0);
        Ok(match kind {
            "zero" => InputProfile::Zero,
            "constant" => InputProfile::Constant {
                rate_deg_s: v("rate_deg_s"),
            },
            "sine" => InputProfile::Sine {
                amplitude_deg_s: v("amplitude_deg_s"),
                frequency_hz: v("frequency_hz"),
                phase_deg: v("phase_deg"),
                offset_deg_s: v("offset_deg_s"),
            },
            "step" => InputProfile::Step {
                rate_deg_s: v("rate_deg_s"),
                at_s: v("at_s"),
            },
            _ => InputProfile::Chirp {
                amplitude_deg_s: v("amplitude_deg_s"),
                f0_hz: v("f0_hz"),
                f1_hz: v("f1_hz"),
            },
        })
    }
}

/// The fusion filter's tuning (eq. 3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct FilterConfig {
    /// √q_ω of the rate model ω̇ = n_ω, in °/h/√s (the paper writes "°/h").
    pub sqrt_q_omega_deg_h_rt_s: f64,
}

impl Default for FilterConfig {
    fn default() -> Self {
        FilterConfig {
            sqrt_q_omega_deg_h_rt_s: DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S,
        }
    }
}

/// Keys a config may still carry from an earlier version of this format, each with what a
/// user writes instead; [`ArrayConfig::from_json`] refuses them with that advice.
pub(crate) const RETIRED_KEYS: &[(&str, &str)] = &[(
    "bias_corr_time_s",
    "this key is not read: a first-order Gauss–Markov bias has its own keys \
     gauss_markov_sigma_deg_h (stationary σ, °/h) and gauss_markov_time_s (correlation time, s), \
     and bias_instability_deg_h is IEEE 952's flicker coefficient B (Allan deviation floor \
     ≈ 0.664·B), not a Gauss–Markov σ",
)];

/// A gyro array and a run, exactly as written in JSON.
///
/// | key | unit | default when omitted |
/// |---|---|---|
/// | `sample_rate_hz` | Hz | required |
/// | `duration_s` | s | required |
/// | `seed` | – | 0 |
/// | `gyros` | count, 1 to 64 | required |
/// | `arw_deg_rt_h` | °/√h | 0 (absent) |
/// | `rrw_deg_h_rt_h` | °/h/√h | 0 (absent) |
/// | `rrw_correlation`, `arw_correlation` | ρ or N×N | 0 (independent) |
/// | `bias_instability_deg_h` | °/h, IEEE 952's flicker coefficient B | 0 (absent) |
/// | `gauss_markov_sigma_deg_h` | °/h, stationary σ of a first-order Gauss–Markov bias | 0 (absent) |
/// | `gauss_markov_time_s` | s, its correlation time τc | 0 (needed when σ > 0) |
/// | `rate_ramp_deg_h2` | °/h², either sign | 0 (absent) |
/// | `constant_bias_deg_h` | °/h | 0 |
/// | `angle_quantization_deg` | °, IEEE 952's Q (step √12·Q) | 0 (absent) |
/// | `quantization_deg_s` | °/s per LSB of the rate | 0 (no quantization) |
/// | `range_deg_s` | ±°/s | null (no saturation) |
/// | `input` | see [`InputProfile`] | `{"kind": "zero"}` |
/// | `filter` | see [`FilterConfig`] | √q_ω = 11500 °/h/√s |
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(deny_unknown_fields)]
pub struct ArrayConfig {
    /// Sample rate of every gyro (Hz).
    pub sample_rate_hz: f64,
    /// Record length (s); `duration_s × sample_rate_hz` must be a whole number of samples.
    pub duration_s: f64,
    /// Seed of the random generator (ChaCha8).
    #[serde(default)]
    pub seed: u64,
    /// Number of gyros N in the array.
    pub gyros: usize,
    /// Angle random walk (°/√h).
    #[serde(default)]
    pub arw_deg_rt_h: PerGyro,
    /// Rate random walk (°/h/√h).
    #[serde(default)]
    pub rrw_deg_h_rt_h: PerGyro,
    /// Correlation of the RRW driving noises w_b (eq. 6).
    #[serde(default)]
    pub rrw_correlation: Correlation,
    /// Correlation of the ARW noises n (C^n; the identity in the paper).
    #[serde(default)]
    pub arw_correlation: Correlation,
    /// Bias instability B (°/h): IEEE Std 952's flicker rate noise, one-sided PSD
    /// B²/(π f) (IEEE 952 writes B²/(2π f) for the two-sided density), Allan deviation
    /// floor √(2 ln 2/π)·B ≈ 0.664·B; independent between gyros. See [`crate::sim::flicker`].
    #[serde(default)]
    pub bias_instability_deg_h: PerGyro,
    /// Stationary standard deviation σ of a first-order Gauss–Markov bias (°/h), independent
    /// between gyros; its Allan deviation peaks at ≈ 0.62·σ near τ ≈ 1.9·τc.
    #[serde(default)]
    pub gauss_markov_sigma_deg_h: PerGyro,
    /// Correlation time τc of the Gauss–Markov bias (s); above 0 wherever σ is.
    #[serde(default)]
    pub gauss_markov_time_s: PerGyro,
    /// Rate ramp R (°/h²): a deterministic slope R·t added to the rate from t = 0, of
    /// either sign; its Allan deviation is |R|·τ/√2.
    #[serde(default)]
    pub rate_ramp_deg_h2: PerGyro,
    /// Constant (turn-on) bias (°/h).
    #[serde(default)]
    pub constant_bias_deg_h: PerGyro,
    /// Angle quantization Q (°), IEEE Std 952's coefficient of 3Q²/τ²: the accumulated
    /// angle is rounded to a step of √12·Q, as angle-output sensors count pulses, and the
    /// rate is the difference of the rounded angles over the sample period. 0 means none.
    #[serde(default)]
    pub angle_quantization_deg: PerGyro,
    /// Rate quantization step (°/s per least significant bit); 0 means none. Each rate
    /// sample is rounded: under noise that dithers it, the error is white and adds to the
    /// angle random walk (N² += step²·T/12), not to IEEE 952's quantization term Q.
    #[serde(default)]
    pub quantization_deg_s: PerGyro,
    /// Measurement range: outputs saturate at ±range (°/s); null means no saturation.
    #[serde(default)]
    pub range_deg_s: Option<PerGyro>,
    /// True input rate ω(t).
    #[serde(default)]
    pub input: InputProfile,
    /// Fusion filter tuning.
    #[serde(default)]
    pub filter: FilterConfig,
}

impl ArrayConfig {
    /// Parses a config from JSON text. The error names the key path (e.g.
    /// `input.amplitude_deg_s`), the line and column, and what was expected.
    pub fn from_json(text: &str) -> Result<ArrayConfig, ModelError> {
        let de = &mut serde_json::Deserializer::from_str(text);
        serde_path_to_error::deserialize(de).map_err(|e| {
            let path = e.path().to_string();
            let message = e.into_inner().to_string();
            if message.starts_with("unknown field") {
                if let Some(&(_, advice)) = RETIRED_KEYS.iter().find(|(key, _)| *key == path) {
                    return ModelError::RetiredKey {
                        key: path,
                        advice: advice.to_string(),
                    };
                }
            }
            ModelError::Json {
                // `?`: a syntax error, before any key was read.
                path: if path == "." || path == "?" {
                    String::new()
                } else {
                    path
                },
                message: super::json_words::plain(&message),
            }
        })
    }

    /// The config as pretty JSON that [`ArrayConfig::from_json`] reads back.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a config always serializes")
    }

    /// Checks every field and builds the validated model, with the default record limit
    /// [`crate::model::MAX_RECORD_VALUES`].
    pub fn validate(&self) -> Result<crate::model::ArrayModel, ModelError> {
        crate::model::ArrayModel::new(self, crate::model::MAX_RECORD_VALUES)
    }

    /// Like [`ArrayConfig::validate`] with a caller's limit on channels × samples.
    pub fn validate_with_limit(
        &self,
        max_values: usize,
    ) -> Result<crate::model::ArrayModel, ModelError> {
        crate::model::ArrayModel::new(self, max_values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const CONTRACT: &str = r#"{"sample_rate_hz": 10, "duration_s": 3600, "seed": 42, "gyros": 8,
        "arw_deg_rt_h": 0.0833, "rrw_deg_h_rt_h": 600,
        "rrw_correlation": -0.13, "arw_correlation": 0,
        "bias_instability_deg_h": 0, "gauss_markov_sigma_deg_h": 0, "gauss_markov_time_s": 100,
        "rate_ramp_deg_h2": 0, "constant_bias_deg_h": 0,
        "angle_quantization_deg": 0, "quantization_deg_s": 0, "range_deg_s": null,
        "input": {"kind": "zero"},
        "filter": {"sqrt_q_omega_deg_h_rt_s": 11500}}"#;

    #[test]
    fn contract_keys_parse() {
        let c = ArrayConfig::from_json(CONTRACT).unwrap();
        assert_eq!(c.gyros, 8);
        assert_eq!(c.rrw_correlation, Correlation::Constant(-0.13));
        assert_eq!(c.range_deg_s, None);
        assert_eq!(c.filter.sqrt_q_omega_deg_h_rt_s, 11500.0);
    }

    #[test]
    fn round_trip_through_json() {
        let mut c = ArrayConfig::from_json(CONTRACT).unwrap();
        c.arw_deg_rt_h = PerGyro::Each(vec![0.1; 8]);
        c.input = InputProfile::Sine {
            amplitude_deg_s: 1.0,
            frequency_hz: 0.5,
            phase_deg: 0.0,
            offset_deg_s: 0.0,
        };
        let back = ArrayConfig::from_json(&c.to_json()).unwrap();
        assert_eq!(back, c);
    }

    #[test]
    fn errors_name_the_path() {
        let e = ArrayConfig::from_json(
            r#"{"sample_rate_hz": 10, "duration_s": 1, "gyros": 2, "gyro": 3}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("unknown key `gyro`"), "{e}");
        let e = ArrayConfig::from_json(
            r#"{"sample_rate_hz": 10, "duration_s": 1, "gyros": 2, "input": {"kind": "sine", "amplitude_deg_s": "x", "frequency_hz": 1}}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("input.amplitude_deg_s"), "{e}");
        let e = ArrayConfig::from_json(
            r#"{"sample_rate_hz": 10, "duration_s": 1, "gyros": 2, "arw_deg_rt_h": "big"}"#,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("arw_deg_rt_h") && e.contains("one per gyro"),
            "{e}"
        );
    }

    #[test]
    fn input_profiles() {
        let step = InputProfile::Step {
            rate_deg_s: 2.0,
            at_s: 1.0,
        };
        assert_eq!(input_rate(&step, 0.99, 10.0), 0.0);
        assert_eq!(input_rate(&step, 1.0, 10.0), 2.0);
        let chirp = InputProfile::Chirp {
            amplitude_deg_s: 1.0,
            f0_hz: 0.0,
            f1_hz: 2.0,
        };
        // Instantaneous frequency f0 + (f1 − f0) t / D: at t = D the phase is (f0 + f1)/2 · D.
        let d = 10.0;
        let phase = 0.5 * (0.0 + 2.0) * d;
        assert!(
            (input_rate(&chirp, d, d) - libm::sin(core::f64::consts::TAU * phase)).abs() < 1e-12
        );
    }
}
