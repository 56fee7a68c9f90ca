//! The tools that take IMU noise terms: one table per tool of its file's keys, each with its
//! unit and the one formula from our terms ([`Tool::spec`]), and one writer of every tool's
//! file ([`file`]). Adding a key is one line of its tool's table.
//!
//! A key the tool needs is written even where our model lacks its term: a typical value
//! ([`typical`]) marked as a placeholder to replace ([`ToolFields::placeholders`]).

mod file;

pub use file::{file, sci};

use serde::Serialize;

use super::terms::{si_factor, Num};
use super::{Coefficient, Passport, Sensor, SensorModel};
use crate::analysis::identify::BIAS_INSTABILITY_FACTOR;
use crate::units;

/// A tool that reads noise terms.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "kebab-case")]
pub enum Tool {
    /// Kalibr's `imu.yaml` (also OpenVINS's `kalibr_imu_chain.yaml`).
    Kalibr,
    /// VINS-Mono / VINS-Fusion config keys (imu_utils writes the same).
    Vins,
    /// MATLAB's `gyroparams` / `accelparams` (Navigation / Sensor Fusion toolboxes).
    Matlab,
    /// gnss-ins-sim's IMU error dict.
    GnssInsSim,
    /// ROS `sensor_msgs/Imu` covariances.
    RosCov,
}

/// How a tool's file is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Syntax {
    Yaml,
    Matlab,
    PythonDict(&'static str),
}

/// A value in the file: a number, an `np.array` for x, y, z, or a row-major 3×3 diagonal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Shape {
    Scalar,
    Axes,
    Diagonal,
}

/// Where a key's value comes from: N, B, K, the σ and correlation time of a Gauss–Markov
/// bias whose Allan peak is B's floor, N²·f, the filter's rate f, or zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Source {
    White,
    Bias,
    Walk,
    GaussMarkov,
    CorrTime,
    Variance,
    Rate,
    Zero,
}

/// A key of a tool's file: `k` takes SI to its unit; a `required` one is never left out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Key {
    pub(crate) name: &'static str,
    pub(crate) sensor: Sensor,
    pub(crate) source: Source,
    pub(crate) k: f64,
    pub(crate) unit: &'static str,
    pub(crate) formula: &'static str,
    pub(crate) shape: Shape,
    pub(crate) required: bool,
}

/// A tool's file: its name, words, the lines before the keys (Kalibr's `rostopic`), keys.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct ToolSpec {
    pub(crate) name: &'static str,
    pub(crate) file_name: &'static str,
    pub(crate) label: &'static str,
    pub(crate) about: &'static str,
    pub(crate) syntax: Syntax,
    pub(crate) preamble: &'static [&'static str],
    pub(crate) keys: Vec<Key>,
}

const G: Sensor = Sensor::Gyro;
const A: Sensor = Sensor::Accelerometer;
const KALIBR_N: &str = "σ = N (ARW or VRW in SI)";
const KALIBR_K: &str = "σ_b = K (RRW or acceleration random walk in SI)";
const GM_SIGMA: &str = "0.664·B/0.6177: the Gauss–Markov σ whose Allan peak is B's floor";
const GM_TAU: &str = "τc = τ_floor/1.893: the Gauss–Markov's Allan peak at the τ of the floor";
const COV: &str =
    "diagonal N²·f (the white noise's per-sample variance at the rate f), off-diagonal 0";

#[rustfmt::skip]
fn key(name: &'static str, sensor: Sensor, source: Source, k: f64, unit: &'static str, formula: &'static str) -> Key {
    Key { name, sensor, source, k, unit, formula, shape: Shape::Scalar, required: false }
}

impl Key {
    fn required(self) -> Key {
        Key {
            required: true,
            ..self
        }
    }
    fn shaped(self, shape: Shape) -> Key {
        Key { shape, ..self }
    }
}

impl Tool {
    /// Every tool, in the passport's order.
    pub const ALL: [Tool; 5] = [
        Tool::Kalibr,
        Tool::Vins,
        Tool::Matlab,
        Tool::GnssInsSim,
        Tool::RosCov,
    ];

    /// The tool's table: its file's name and keys.
    #[rustfmt::skip]
    pub(crate) fn spec(self) -> ToolSpec {
        use Source::*;
        let deg = 1.0 / units::deg_to_rad(1.0);
        let (sqrt_h, h) = (units::arw_from_internal(1.0), units::bias_from_internal(1.0));
        let (name, file_name, label, about, syntax, preamble, keys) = match self {
            Tool::Kalibr => ("kalibr", "imu.yaml", "Kalibr imu.yaml",
                "The IMU noise file Kalibr's camera–IMU calibration reads (OpenVINS reads the same keys).",
                Syntax::Yaml, &["rostopic: /imu0   # the IMU's topic in your bag"][..], vec![
                key("accelerometer_noise_density", A, White, 1.0, "m/s²/√Hz", KALIBR_N).required(),
                key("accelerometer_random_walk", A, Walk, 1.0, "m/s³/√Hz", KALIBR_K).required(),
                key("gyroscope_noise_density", G, White, 1.0, "rad/s/√Hz", KALIBR_N).required(),
                key("gyroscope_random_walk", G, Walk, 1.0, "rad/s²/√Hz", KALIBR_K).required(),
                key("update_rate", G, Rate, 1.0, "Hz", "f, the rate of the IMU messages the calibration reads").required(),
            ]),
            Tool::Vins => ("vins", "vins_imu.yaml", "VINS-Mono / VINS-Fusion / OpenVINS / imu_utils",
                "The noise keys of a VINS-Mono / VINS-Fusion config (imu_utils writes the same).",
                Syntax::Yaml, &[][..], vec![
                key("acc_n", A, White, 1.0, "m/s²/√Hz", KALIBR_N).required(),
                key("gyr_n", G, White, 1.0, "rad/s/√Hz", KALIBR_N).required(),
                key("acc_w", A, Walk, 1.0, "m/s³/√Hz", KALIBR_K).required(),
                key("gyr_w", G, Walk, 1.0, "rad/s²/√Hz", KALIBR_K).required(),
            ]),
            Tool::Matlab => ("matlab", "imu_params.m", "MATLAB gyroparams / accelparams",
                "A MATLAB script that builds gyroparams and accelparams objects for imuSensor.",
                Syntax::Matlab, &[][..], vec![
                key("gyroparams.NoiseDensity", G, White, 1.0, "rad/s/√Hz", "N (with NoiseType 'double-sided', the default; √2·N for 'single-sided')"),
                key("gyroparams.BiasInstability", G, Bias, 1.0, "rad/s", "B (IEEE 952's coefficient: the Allan floor over 0.664)"),
                key("gyroparams.RandomWalk", G, Walk, 1.0, "(rad/s)·√Hz", "K"),
                key("accelparams.NoiseDensity", A, White, 1.0, "m/s²/√Hz", "N (with NoiseType 'double-sided', the default; √2·N for 'single-sided')"),
                key("accelparams.BiasInstability", A, Bias, 1.0, "m/s²", "B (the Allan floor over 0.664)"),
                key("accelparams.RandomWalk", A, Walk, 1.0, "(m/s²)·√Hz", "K"),
            ]),
            Tool::GnssInsSim => ("gnss-ins-sim", "imu_err.py", "gnss-ins-sim imu_err",
                "The imu_err dict gnss-ins-sim's IMU model takes, as Python.",
                Syntax::PythonDict("imu_err"), &["import numpy as np"][..], vec![
                key("gyro_b", G, Zero, 1.0, "°/h", "0: a constant bias is not a noise term").required(),
                key("gyro_arw", G, White, deg * sqrt_h, "°/√h", "N in °/√h (it draws σ = N/√Δt per sample)").required(),
                key("gyro_b_stability", G, GaussMarkov, deg * h, "°/h", GM_SIGMA).required(),
                key("gyro_b_corr", G, CorrTime, 1.0, "s", GM_TAU),
                key("accel_b", A, Zero, 1.0, "m/s²", "0: a constant bias is not a noise term").required(),
                key("accel_vrw", A, White, sqrt_h, "m/s/√h", "N in m/s/√h").required(),
                key("accel_b_stability", A, GaussMarkov, 1.0, "m/s²", GM_SIGMA).required(),
                key("accel_b_corr", A, CorrTime, 1.0, "s", GM_TAU),
            ]),
            Tool::RosCov => ("ros-cov", "imu_covariance.yaml", "ROS sensor_msgs/Imu covariance",
                "The covariances to put in each sensor_msgs/Imu message at the filter's rate.",
                Syntax::Yaml, &["# row-major 3×3 about x, y, z (the same term on each axis)"][..], vec![
                key("angular_velocity_covariance", G, Variance, 1.0, "(rad/s)²", COV).shaped(Shape::Diagonal),
                key("linear_acceleration_covariance", A, Variance, 1.0, "(m/s²)²", COV).shaped(Shape::Diagonal),
            ]),
        };
        let shape = |key: Key| match syntax {
            Syntax::PythonDict(_) => key.shaped(Shape::Axes),
            _ => key,
        };
        let keys = keys.into_iter().map(shape).collect();
        ToolSpec { name, file_name, label, about, syntax, preamble, keys }
    }

    /// The name a user types (`kalibr`).
    pub fn name(self) -> &'static str {
        self.spec().name
    }

    /// The file a download is saved as.
    pub fn file_name(self) -> &'static str {
        self.spec().file_name
    }

    /// The file a download of the model of `what` is saved as ([`tagged`]).
    pub fn file_name_of(self, what: &str) -> String {
        tagged(self.file_name(), what)
    }

    /// The tool in words.
    pub fn label(self) -> &'static str {
        self.spec().label
    }

    /// What the tool's file is for, in one sentence.
    pub fn about(self) -> &'static str {
        self.spec().about
    }

    /// The tool's fields from our terms, for a filter at `rate_hz`.
    pub(crate) fn fields(
        self,
        gyro: Option<&SensorModel>,
        accel: Option<&SensorModel>,
        rate_hz: Option<f64>,
    ) -> ToolFields {
        let spec = self.spec();
        let model = |s: Sensor| match s {
            Sensor::Gyro => gyro,
            Sensor::Accelerometer => accel,
        };
        let fields = spec
            .keys
            .iter()
            .map(|k| {
                let m = model(k.sensor);
                let v = value(k, m, rate_hz);
                let placeholder = (v.is_none() && k.required)
                    .then(|| value(k, Some(&typical(k.sensor)), Some(TYPICAL_RATE_HZ)))
                    .flatten();
                Field {
                    name: k.name,
                    value: v,
                    placeholder,
                    formula: k.formula,
                    note: note(k, m, rate_hz, v.is_none()),
                }
            })
            .collect();
        ToolFields {
            tool: self,
            file_name: spec.file_name,
            fields,
        }
    }
}

impl core::str::FromStr for Tool {
    type Err = String;

    fn from_str(s: &str) -> Result<Tool, String> {
        Tool::ALL
            .into_iter()
            .find(|t| t.name() == s.trim())
            .ok_or_else(|| {
                format!(
                    "to: '{s}' is not a tool; give {} or passport",
                    Tool::ALL.map(Tool::name).join(", ")
                )
            })
    }
}

/// One field of a tool.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Field {
    /// The tool's name for it.
    pub(crate) name: &'static str,
    /// Its value, unit and standard error; `None` where our model lacks the term.
    pub(crate) value: Option<Num>,
    /// A typical sensor's value, written where the tool needs the key and `value` is `None`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub(crate) placeholder: Option<Num>,
    /// How it follows from our terms.
    pub(crate) formula: &'static str,
    /// Why it is missing, or what to know.
    pub(crate) note: Option<String>,
}

/// A tool's fields.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ToolFields {
    pub(crate) tool: Tool,
    /// The file its download is saved as.
    pub(crate) file_name: &'static str,
    /// The fields, in the file's order.
    pub fields: Vec<Field>,
}

impl ToolFields {
    /// The field named `name`.
    pub fn get(&self, name: &str) -> Option<&Field> {
        self.fields.iter().find(|f| f.name == name)
    }

    /// The keys written as placeholders, in words, where there are any.
    pub fn placeholders(&self) -> Option<String> {
        let names: Vec<&str> = (self.fields.iter())
            .filter(|f| f.placeholder.is_some())
            .map(|f| f.name)
            .collect();
        (!names.is_empty()).then(|| {
            format!(
                "Placeholders to replace (the model lacks them; the file has a typical MEMS sensor's values so that {} loads it): {}.",
                self.tool.label(),
                names.join(", ")
            )
        })
    }
}

/// `file` with `what` before its extension (`imu-w_x.yaml`), written with `_` for any
/// character but a letter, a digit, `-` and `_`.
pub fn tagged(file: &str, what: &str) -> String {
    let what: String = (what.chars())
        .map(|c| match c.is_alphanumeric() || c == '-' || c == '_' {
            true => c,
            false => '_',
        })
        .collect();
    match file.rsplit_once('.') {
        Some((stem, ext)) => format!("{stem}-{what}.{ext}"),
        None => format!("{file}-{what}"),
    }
}

const TYPICAL_RATE_HZ: f64 = 200.0;

/// A typical MEMS sensor, for placeholders (Kalibr's wiki's sample values for N and K, SI):
/// gyro N 1.7e-4, B 10 °/h, K 2e-5; accelerometer N 2e-3, B 2e-4, K 3e-3; τ_floor 100 s.
pub(crate) fn typical(sensor: Sensor) -> SensorModel {
    let [n, b, k] = match sensor {
        Sensor::Gyro => [1.7e-4, units::deg_to_rad(10.0 / 3600.0), 2.0e-5],
        Sensor::Accelerometer => [2.0e-3, 2.0e-4, 3.0e-3],
    };
    let c = |si: f64| Some(Coefficient::given(si / si_factor(sensor)));
    SensorModel {
        sensor,
        channel: "a typical MEMS sensor".into(),
        white: c(n),
        bias_instability: c(b),
        bias_instability_tau_s: Some(100.0),
        random_walk: c(k),
        missing: Vec::new(),
    }
}

/// `key`'s value from `m` at the filter's rate `rate_hz`.
fn value(key: &Key, m: Option<&SensorModel>, rate_hz: Option<f64>) -> Option<Num> {
    let num = |c: Coefficient| Some(Num::of(c, si_factor(key.sensor) * key.k, key.unit));
    let exact = |value| {
        Some(Num {
            value,
            std_err: None,
            unit: key.unit,
        })
    };
    match key.source {
        Source::Rate => exact(rate_hz?),
        Source::Zero => exact(0.0),
        Source::White => num(m?.white?),
        Source::Bias => num(m?.bias_instability?),
        Source::Walk => num(m?.random_walk?),
        Source::GaussMarkov => num(m?
            .bias_instability?
            .scaled(BIAS_INSTABILITY_FACTOR / gauss_markov_peak().1)),
        Source::CorrTime => {
            let m = m?;
            m.bias_instability?;
            exact(m.bias_instability_tau_s? / gauss_markov_peak().0)
        }
        Source::Variance => {
            let (v, f) = (m?.white?.scaled(si_factor(key.sensor)), rate_hz?);
            Some(Num {
                value: v.value * v.value * f,
                std_err: v.std_err.map(|e| 2.0 * v.value * e * f),
                unit: key.unit,
            })
        }
    }
}

/// Why `key` has no value (`missing`), or what to know about it.
fn note(key: &Key, m: Option<&SensorModel>, rate_hz: Option<f64>, missing: bool) -> Option<String> {
    let what = key.sensor.label();
    let term = match key.source {
        Source::White => "white-noise",
        Source::Walk => "random-walk",
        _ => "bias-instability",
    };
    let no_term = || match m {
        None => format!("no {what} model"),
        Some(m) => format!(
            "the {what}'s {term} term is not in the model of {}",
            m.channel
        ),
    };
    let needs_rate = matches!(key.source, Source::Rate | Source::Variance);
    let no_tau = key.source == Source::CorrTime && m.is_some_and(|m| m.bias_instability.is_some());
    let why = match () {
        _ if !missing => None,
        _ if needs_rate && rate_hz.is_none() => Some("no rate: give the rate of the IMU messages".into()),
        _ if no_tau => Some("the τ of the bias-instability floor is not known; give it (datasheet: bias_instability_tau_s)".into()),
        _ => Some(no_term()),
    };
    let walk = (key.source == Source::GaussMarkov && m.is_some_and(|m| m.random_walk.is_some()))
        .then(|| {
            format!("its bias is one Gauss–Markov process: the {what} random walk has no field")
        });
    match (why, walk) {
        (Some(a), Some(b)) => Some(format!("{a}; {b}")),
        (a, b) => a.or(b),
    }
}

/// The Allan deviation of a first-order Gauss–Markov process of stationary σ and
/// correlation time τc over σ, at x = τ/τc:
/// σ_A²/σ² = (2x − 3 + 4e^{−x} − e^{−2x})/x² (IEEE Std 952 Annex C, exponentially
/// correlated noise).
pub(crate) fn gauss_markov_adev_ratio(x: f64) -> f64 {
    let v = (2.0 * x - 3.0 + 4.0 * libm::exp(-x) - libm::exp(-2.0 * x)) / (x * x);
    libm::sqrt(v.max(0.0))
}

/// Where a Gauss–Markov Allan deviation peaks: (τ/τc, σ_A/σ) at its maximum, by a golden
/// search over 0.5 ≤ τ/τc ≤ 5 (the ratio is unimodal there).
pub(crate) fn gauss_markov_peak() -> (f64, f64) {
    let (mut a, mut b) = (0.5_f64, 5.0_f64);
    let g = 0.5 * (libm::sqrt(5.0) - 1.0);
    for _ in 0..100 {
        let (c, d) = (b - g * (b - a), a + g * (b - a));
        if gauss_markov_adev_ratio(c) > gauss_markov_adev_ratio(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let x = 0.5 * (a + b);
    (x, gauss_markov_adev_ratio(x))
}
