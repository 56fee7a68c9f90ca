//! The fields of the tools that take IMU noise terms, each from our terms by one formula,
//! and the files they read.
//!
//! | tool | field | unit | from our terms |
//! |---|---|---|---|
//! | Kalibr `imu.yaml` | `gyroscope_noise_density` | rad/s/√Hz | σ_g = N |
//! | | `gyroscope_random_walk` | rad/s²/√Hz | σ_bg = K |
//! | | `accelerometer_noise_density` | m/s²/√Hz | σ_a = N_a |
//! | | `accelerometer_random_walk` | m/s³/√Hz | σ_ba = K_a |
//! | | `update_rate` | Hz | f |
//! | VINS-Mono / VINS-Fusion / OpenVINS / imu_utils | `gyr_n`, `gyr_w`, `acc_n`, `acc_w` | as Kalibr | as Kalibr |
//! | MATLAB `gyroparams` / `accelparams` | `NoiseDensity` | rad/s/√Hz, m/s²/√Hz | N (`NoiseType` double-sided, the default) |
//! | | `BiasInstability` | rad/s, m/s² | B |
//! | | `RandomWalk` | (rad/s)·√Hz, (m/s²)·√Hz | K |
//! | gnss-ins-sim `imu_err` | `gyro_arw`, `accel_vrw` | °/√h, m/s/√h | N·60 |
//! | | `gyro_b_stability`, `accel_b_stability` | °/h, m/s² | 0.664·B/0.6177: a Gauss–Markov σ whose Allan peak is B's floor |
//! | | `gyro_b_corr`, `accel_b_corr` | s | τ_floor/1.893: its peak at the floor's τ |
//! | ROS `sensor_msgs/Imu` | `angular_velocity_covariance`, `linear_acceleration_covariance` | (rad/s)², (m/s²)² | diag(N²·f) |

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

impl Tool {
    /// Every tool, in the passport's order.
    pub const ALL: [Tool; 5] = [
        Tool::Kalibr,
        Tool::Vins,
        Tool::Matlab,
        Tool::GnssInsSim,
        Tool::RosCov,
    ];

    /// The name a user types: `kalibr`, `vins`, `matlab`, `gnss-ins-sim`, `ros-cov`.
    pub fn name(self) -> &'static str {
        match self {
            Tool::Kalibr => "kalibr",
            Tool::Vins => "vins",
            Tool::Matlab => "matlab",
            Tool::GnssInsSim => "gnss-ins-sim",
            Tool::RosCov => "ros-cov",
        }
    }

    /// The file a download is saved as.
    pub fn file_name(self) -> &'static str {
        match self {
            Tool::Kalibr => "imu.yaml",
            Tool::Vins => "vins_imu.yaml",
            Tool::Matlab => "imu_params.m",
            Tool::GnssInsSim => "imu_err.py",
            Tool::RosCov => "imu_covariance.yaml",
        }
    }

    /// The tool in words.
    pub fn label(self) -> &'static str {
        match self {
            Tool::Kalibr => "Kalibr imu.yaml",
            Tool::Vins => "VINS-Mono / VINS-Fusion / OpenVINS / imu_utils",
            Tool::Matlab => "MATLAB gyroparams / accelparams",
            Tool::GnssInsSim => "gnss-ins-sim imu_err",
            Tool::RosCov => "ROS sensor_msgs/Imu covariance",
        }
    }

    /// The tool's fields from our terms, for a filter at `rate_hz`.
    pub(crate) fn fields(
        self,
        gyro: Option<&SensorModel>,
        accel: Option<&SensorModel>,
        rate_hz: Option<f64>,
    ) -> ToolFields {
        let fields = match self {
            Tool::Kalibr => kalibr(gyro, accel, rate_hz, KALIBR_NAMES),
            Tool::Vins => kalibr(gyro, accel, None, VINS_NAMES),
            Tool::Matlab => matlab(gyro, accel),
            Tool::GnssInsSim => gnss_ins_sim(gyro, accel),
            Tool::RosCov => ros_cov(gyro, accel, rate_hz),
        };
        ToolFields {
            tool: self,
            file_name: self.file_name(),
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
    /// How it follows from our terms.
    pub(crate) formula: &'static str,
    /// Why it is missing, or what to know.
    pub(crate) note: Option<String>,
}

/// A tool's fields.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ToolFields {
    /// The tool.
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

type Names = [&'static str; 4];
const KALIBR_NAMES: Names = [
    "gyroscope_noise_density",
    "gyroscope_random_walk",
    "accelerometer_noise_density",
    "accelerometer_random_walk",
];
const VINS_NAMES: Names = ["gyr_n", "gyr_w", "acc_n", "acc_w"];

fn missing(what: &str, m: Option<&SensorModel>) -> Option<String> {
    Some(match m {
        None => format!("no {what} model"),
        Some(m) => format!("the {what} term is not in the model of {}", m.channel),
    })
}

/// A field of `m`'s term `pick`, in SI times `k`.
fn field(
    name: &'static str,
    sensor: Sensor,
    m: Option<&SensorModel>,
    pick: fn(&SensorModel) -> Option<Coefficient>,
    k: f64,
    unit: &'static str,
    formula: &'static str,
) -> Field {
    let c = m.and_then(pick);
    Field {
        name,
        value: c.map(|c| Num::of(c, si_factor(sensor) * k, unit)),
        formula,
        note: c.is_none().then(|| missing(sensor.label(), m)).flatten(),
    }
}

fn white(m: &SensorModel) -> Option<Coefficient> {
    m.white
}
fn walk(m: &SensorModel) -> Option<Coefficient> {
    m.random_walk
}
fn bias(m: &SensorModel) -> Option<Coefficient> {
    m.bias_instability
}

fn kalibr(
    gyro: Option<&SensorModel>,
    accel: Option<&SensorModel>,
    rate_hz: Option<f64>,
    names: Names,
) -> Vec<Field> {
    let (g, a) = (Sensor::Gyro, Sensor::Accelerometer);
    let mut out = vec![
        field(
            names[0],
            g,
            gyro,
            white,
            1.0,
            "rad/s/√Hz",
            "σ_g = N (ARW in rad/√s)",
        ),
        field(
            names[1],
            g,
            gyro,
            walk,
            1.0,
            "rad/s²/√Hz",
            "σ_bg = K (RRW in rad/s/√s)",
        ),
        field(
            names[2],
            a,
            accel,
            white,
            1.0,
            "m/s²/√Hz",
            "σ_a = N (VRW in m/s/√s)",
        ),
        field(
            names[3],
            a,
            accel,
            walk,
            1.0,
            "m/s³/√Hz",
            "σ_ba = K (acceleration random walk in m/s²/√s)",
        ),
    ];
    if names == KALIBR_NAMES {
        out.push(Field {
            name: "update_rate",
            value: rate_hz.map(|f| Num {
                value: f,
                std_err: None,
                unit: "Hz",
            }),
            formula: "f, the rate of the IMU messages the calibration reads",
            note: rate_hz
                .is_none()
                .then(|| "no rate: give the IMU's rate".to_string()),
        });
    }
    out
}

fn matlab(gyro: Option<&SensorModel>, accel: Option<&SensorModel>) -> Vec<Field> {
    let (g, a) = (Sensor::Gyro, Sensor::Accelerometer);
    vec![
        field(
            "gyroparams.NoiseDensity",
            g,
            gyro,
            white,
            1.0,
            "rad/s/√Hz",
            "N (with NoiseType 'double-sided', the default; √2·N for 'single-sided')",
        ),
        field(
            "gyroparams.BiasInstability",
            g,
            gyro,
            bias,
            1.0,
            "rad/s",
            "B (IEEE 952's coefficient: the Allan floor over 0.664)",
        ),
        field(
            "gyroparams.RandomWalk",
            g,
            gyro,
            walk,
            1.0,
            "(rad/s)·√Hz",
            "K",
        ),
        field(
            "accelparams.NoiseDensity",
            a,
            accel,
            white,
            1.0,
            "m/s²/√Hz",
            "N (with NoiseType 'double-sided', the default; √2·N for 'single-sided')",
        ),
        field(
            "accelparams.BiasInstability",
            a,
            accel,
            bias,
            1.0,
            "m/s²",
            "B (the Allan floor over 0.664)",
        ),
        field(
            "accelparams.RandomWalk",
            a,
            accel,
            walk,
            1.0,
            "(m/s²)·√Hz",
            "K",
        ),
    ]
}

fn gnss_ins_sim(gyro: Option<&SensorModel>, accel: Option<&SensorModel>) -> Vec<Field> {
    let (x_peak, r_peak) = gauss_markov_peak();
    let sigma = BIAS_INSTABILITY_FACTOR / r_peak;
    let corr = |name: &'static str, sensor: Sensor, m: Option<&SensorModel>| {
        let tau = m.and_then(|m| {
            m.bias_instability_tau_s
                .filter(|_| m.bias_instability.is_some())
        });
        Field {
            name,
            value: tau.map(|t| Num {
                value: t / x_peak,
                std_err: None,
                unit: "s",
            }),
            formula: "τc = τ_floor/1.893: the Gauss–Markov's Allan peak at the τ of the floor",
            note: match (m, tau) {
                (_, Some(_)) => None,
                (Some(m), None) if m.bias_instability.is_some() => Some(
                    "the τ of the bias-instability floor is not known; give it (datasheet: bias_instability_tau_s)".into(),
                ),
                _ => missing(sensor.label(), m),
            },
        }
    };
    let (g, a) = (Sensor::Gyro, Sensor::Accelerometer);
    // The dict's units: °/√h and °/h for gyros (it converts with D2R/60 and D2R/3600),
    // m/s/√h and m/s² for accelerometers.
    let deg = 1.0 / units::deg_to_rad(1.0);
    let rrw_note = |s: Sensor, m: Option<&SensorModel>| {
        m.and_then(|m| m.random_walk).map(|_| {
            format!(
                "its bias is one Gauss–Markov process: the {} random walk has no field",
                s.label()
            )
        })
    };
    let mut out = vec![
        field(
            "gyro_arw",
            g,
            gyro,
            white,
            deg * units::arw_from_internal(1.0),
            "°/√h",
            "N in °/√h (it draws σ = N/√Δt per sample)",
        ),
        field(
            "gyro_b_stability",
            g,
            gyro,
            bias,
            deg * units::bias_from_internal(sigma),
            "°/h",
            "0.664·B/0.6177: the Gauss–Markov σ whose Allan peak is B's floor",
        ),
        corr("gyro_b_corr", g, gyro),
        field(
            "accel_vrw",
            a,
            accel,
            white,
            units::arw_from_internal(1.0),
            "m/s/√h",
            "N in m/s/√h",
        ),
        field(
            "accel_b_stability",
            a,
            accel,
            bias,
            sigma,
            "m/s²",
            "0.664·B/0.6177, as for the gyro",
        ),
        corr("accel_b_corr", a, accel),
    ];
    for (k, s, m) in [(1, g, gyro), (4, a, accel)] {
        if let Some(n) = rrw_note(s, m) {
            let f = &mut out[k];
            f.note = Some(match f.note.take() {
                Some(old) => format!("{old}; {n}"),
                None => n,
            });
        }
    }
    out
}

fn ros_cov(
    gyro: Option<&SensorModel>,
    accel: Option<&SensorModel>,
    rate_hz: Option<f64>,
) -> Vec<Field> {
    let var = |name: &'static str, s: Sensor, m: Option<&SensorModel>, unit: &'static str| {
        let n = m.and_then(|m| m.white);
        let value = match (n, rate_hz) {
            (Some(n), Some(f)) => {
                let v = n.scaled(si_factor(s));
                Some(Num {
                    value: v.value * v.value * f,
                    std_err: v.std_err.map(|e| 2.0 * v.value * e * f),
                    unit,
                })
            }
            _ => None,
        };
        Field {
            name,
            value,
            formula: "diagonal N²·f (the white noise's per-sample variance at the rate f), off-diagonal 0",
            note: match (n, rate_hz) {
                (Some(_), Some(_)) => None,
                (Some(_), None) => Some("no rate: give the rate of the IMU messages".into()),
                _ => missing(s.label(), m),
            },
        }
    };
    vec![
        var(
            "angular_velocity_covariance",
            Sensor::Gyro,
            gyro,
            "(rad/s)²",
        ),
        var(
            "linear_acceleration_covariance",
            Sensor::Accelerometer,
            accel,
            "(m/s²)²",
        ),
    ]
}
