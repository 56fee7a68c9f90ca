//! A datasheet's noise figures, typed in the units the datasheet uses, as a model.
//!
//! The file is JSON; every figure is a string "NUMBER UNIT":
//!
//! ```json
//! {"name": "ADIS16448", "rate_hz": 200,
//!  "gyro": {"angle_random_walk": "0.66 °/√h", "in_run_bias_stability": "14.5 °/h"},
//!  "accel": {"velocity_random_walk": "0.11 m/s/√h", "noise_density": "0.23 mg/√Hz"}}
//! ```
//!
//! Keys of `gyro` and `accel` (each optional, at most one of each pair):
//! - `angle_random_walk` (gyro) / `velocity_random_walk` (accel): the white-noise density N
//!   itself (IEEE 952; Kalibr's noise density is this number in SI);
//!   or `noise_density`: the one-sided √PSD a spectrum shows, N = ND/√2.
//! - `bias_instability`: IEEE 952's B; or `in_run_bias_stability`: the Allan deviation's
//!   minimum, as datasheets quote it, B = value/0.664. `bias_instability_tau_s`: the τ (s)
//!   of that minimum, where the datasheet's Allan plot shows it.
//! - `rate_random_walk` (gyro) / `acceleration_random_walk` (accel): K.
//!
//! Units are read whatever their spelling: `°`, `deg`, `º`; `√h`, `sqrt(h)`, `rt-hr`,
//! `h^0.5`; `µ`, `u`; `mdps` for m°/s; `m/s2` for m/s². An unknown unit is an error that
//! names the field and the units it takes.

use serde_json::Value;

use super::{Coefficient, ImuModel, Origin, Sensor, SensorModel};
use crate::analysis::identify::BIAS_INSTABILITY_FACTOR;
use crate::units::{self, STANDARD_GRAVITY_M_S2 as G};

/// A datasheet read.
#[derive(Clone, Debug, PartialEq)]
pub struct Datasheet {
    /// Its figures as a model.
    pub model: ImuModel,
    /// The rate it gives (`rate_hz`), the default rate of the tool files.
    pub rate_hz: Option<f64>,
}

/// Why a datasheet file cannot be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("datasheet: {0}")]
pub struct DatasheetError(String);

impl DatasheetError {
    /// The field the message is about (`gyro.angle_random_walk`, `accel`, `rate_hz`): the
    /// path every message about one field starts with; `None` for the file as a whole.
    pub fn field(&self) -> Option<&str> {
        let (path, _) = self.0.split_once(": ")?;
        let is_path = !path.is_empty()
            && path
                .chars()
                .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_' || c == '.');
        is_path.then_some(path)
    }
}

/// What a field holds, and the units it takes with their factors to the internal unit.
struct Kind {
    units: &'static [(&'static str, f64)],
}

const SQRT2: f64 = core::f64::consts::SQRT_2;
const DEG_PER_RAD: f64 = 180.0 / core::f64::consts::PI;

const GYRO_WHITE: Kind = Kind {
    units: &[
        ("°/√h", 1.0 / units::SQRT_SECONDS_PER_HOUR),
        ("°/√s", 1.0),
        ("rad/√s", DEG_PER_RAD),
        ("°/s/√Hz", 1.0),
        ("rad/s/√Hz", DEG_PER_RAD),
    ],
};
const GYRO_DENSITY: Kind = Kind {
    units: &[
        ("°/s/√Hz", 1.0 / SQRT2),
        ("mdps/√Hz", 1e-3 / SQRT2),
        ("rad/s/√Hz", DEG_PER_RAD / SQRT2),
        ("°/h/√Hz", 1.0 / (units::SECONDS_PER_HOUR * SQRT2)),
    ],
};
const GYRO_BIAS: Kind = Kind {
    units: &[
        ("°/h", 1.0 / units::SECONDS_PER_HOUR),
        ("°/s", 1.0),
        ("mdps", 1e-3),
        ("rad/s", DEG_PER_RAD),
    ],
};
const GYRO_WALK: Kind = Kind {
    units: &[
        ("°/h/√h", 1.0 / units::SECONDS_PER_HOUR_POW_1_5),
        ("°/h^1.5", 1.0 / units::SECONDS_PER_HOUR_POW_1_5),
        ("°/s/√s", 1.0),
        ("°/s²/√Hz", 1.0),
        ("rad/s/√s", DEG_PER_RAD),
        ("rad/s²/√Hz", DEG_PER_RAD),
    ],
};
const ACCEL_WHITE: Kind = Kind {
    units: &[
        ("m/s/√h", 1.0 / units::SQRT_SECONDS_PER_HOUR),
        ("m/s/√s", 1.0),
        ("m/s²/√Hz", 1.0),
    ],
};
const ACCEL_DENSITY: Kind = Kind {
    units: &[
        ("µg/√Hz", 1e-6 * G / SQRT2),
        ("mg/√Hz", 1e-3 * G / SQRT2),
        ("g/√Hz", G / SQRT2),
        ("m/s²/√Hz", 1.0 / SQRT2),
    ],
};
const ACCEL_BIAS: Kind = Kind {
    units: &[("mg", 1e-3 * G), ("µg", 1e-6 * G), ("g", G), ("m/s²", 1.0)],
};
const ACCEL_WALK: Kind = Kind {
    units: &[
        ("m/s²/√s", 1.0),
        ("m/s³/√Hz", 1.0),
        ("m/s/h/√h", 1.0 / units::SECONDS_PER_HOUR_POW_1_5),
        ("m/s/h^1.5", 1.0 / units::SECONDS_PER_HOUR_POW_1_5),
    ],
};

/// A unit in one spelling: µ→u, °→deg, √/sqrt/rt→R, no spaces or brackets, hours as h,
/// seconds as s, `dps` as deg/s, `²` as `^2`, `s2` as `s^2`, `X^0.5` as `RX`.
fn canonical(unit: &str) -> String {
    let mut s: String = unit
        .chars()
        .map(|c| match c {
            'µ' | 'μ' => 'u',
            'º' | '°' => '\u{1}',
            c => c,
        })
        .collect::<String>()
        .replace('\u{1}', "deg")
        .replace('√', "sqrt")
        .replace('²', "^2")
        .replace('³', "^3")
        .to_lowercase();
    s.retain(|c| !c.is_whitespace() && c != '(' && c != ')');
    for (from, to) in [
        ("degrees", "deg"),
        ("degree", "deg"),
        ("hours", "h"),
        ("hour", "h"),
        ("hr", "h"),
        ("seconds", "s"),
        ("sec", "s"),
        ("dps", "deg/s"),
        ("sqrt", "R"),
        ("rt-", "R"),
        ("rt", "R"),
        ("/s2", "/s^2"),
        ("/s3", "/s^3"),
    ] {
        s = s.replace(from, to);
    }
    for base in ["hz", "h", "s"] {
        for half in ["^0.5", "^1/2"] {
            s = s.replace(&format!("{base}{half}"), &format!("R{base}"));
        }
    }
    s
}

fn figure(path: &str, v: &Value, kind: &Kind) -> Result<f64, DatasheetError> {
    let allowed = || {
        kind.units
            .iter()
            .map(|(u, _)| *u)
            .collect::<Vec<_>>()
            .join(", ")
    };
    let err = |why: String| DatasheetError(format!("{path}: {why}"));
    let text = v.as_str().ok_or_else(|| {
        err(format!(
            "give a string \"NUMBER UNIT\", e.g. \"1.5 {}\" (units: {})",
            kind.units[0].0,
            allowed()
        ))
    })?;
    let text = text.trim();
    let split = text
        .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '+' | '-')))
        .unwrap_or(text.len());
    let (num, unit) = text.split_at(split);
    let value: f64 = num.trim().parse().map_err(|_| {
        err(format!(
            "'{text}' does not start with a number; give \"NUMBER UNIT\", e.g. \"1.5 {}\"",
            kind.units[0].0
        ))
    })?;
    if !(value.is_finite() && value >= 0.0) {
        return Err(err(format!(
            "{value} is not allowed; it must be a number ≥ 0"
        )));
    }
    let unit = unit.trim();
    if unit.is_empty() {
        return Err(err(format!(
            "'{text}' has no unit; give one of {}",
            allowed()
        )));
    }
    let c = canonical(unit);
    kind.units
        .iter()
        .find(|(u, _)| canonical(u) == c)
        .map(|(_, k)| value * k)
        .ok_or_else(|| {
            err(format!(
                "unit '{unit}' is not allowed; give one of {}",
                allowed()
            ))
        })
}

/// One pair of alternative keys: (key, kind, factor after the unit's).
type Pair = [(&'static str, &'static Kind, f64); 2];

fn sensor(path: &str, v: &Value, s: Sensor, name: &str) -> Result<SensorModel, DatasheetError> {
    let obj = v
        .as_object()
        .ok_or_else(|| DatasheetError(format!("{path}: give an object of noise figures")))?;
    let (white, density, bias, walk, walk_key, white_key): (
        &Kind,
        &Kind,
        &Kind,
        &Kind,
        &str,
        &str,
    ) = match s {
        Sensor::Gyro => (
            &GYRO_WHITE,
            &GYRO_DENSITY,
            &GYRO_BIAS,
            &GYRO_WALK,
            "rate_random_walk",
            "angle_random_walk",
        ),
        Sensor::Accelerometer => (
            &ACCEL_WHITE,
            &ACCEL_DENSITY,
            &ACCEL_BIAS,
            &ACCEL_WALK,
            "acceleration_random_walk",
            "velocity_random_walk",
        ),
    };
    let pairs: [Pair; 3] = [
        [(white_key, white, 1.0), ("noise_density", density, 1.0)],
        [
            ("bias_instability", bias, 1.0),
            ("in_run_bias_stability", bias, 1.0 / BIAS_INSTABILITY_FACTOR),
        ],
        [(walk_key, walk, 1.0), (walk_key, walk, 1.0)],
    ];
    let keys = [
        white_key,
        "noise_density",
        "bias_instability",
        "in_run_bias_stability",
        "bias_instability_tau_s",
        walk_key,
    ];
    if let Some(k) = obj.keys().find(|k| !keys.contains(&k.as_str())) {
        return Err(DatasheetError(format!(
            "{path}.{k}: unknown key; the keys are {}",
            keys.join(", ")
        )));
    }
    let mut got = [None; 3];
    for (slot, pair) in got.iter_mut().zip(pairs.iter()) {
        let present: Vec<_> = pair
            .iter()
            .enumerate()
            .filter(|(i, (k, _, _))| (*i == 0 || k != &pair[0].0) && obj.contains_key(*k))
            .collect();
        if present.len() > 1 {
            return Err(DatasheetError(format!(
                "{path}: give {} or {}, not both",
                pair[0].0, pair[1].0
            )));
        }
        if let Some((_, (k, kind, f))) = present.first() {
            *slot = Some(Coefficient::given(
                figure(&format!("{path}.{k}"), &obj[*k], kind)? * f,
            ));
        }
    }
    let tau = match obj.get("bias_instability_tau_s") {
        None => None,
        Some(v) => match v.as_f64() {
            Some(t) if t.is_finite() && t > 0.0 => Some(t),
            _ => {
                return Err(DatasheetError(format!(
                    "{path}.bias_instability_tau_s: give the τ of the Allan minimum as a positive number of seconds"
                )))
            }
        },
    };
    let [white, bias, walk] = got;
    let mut missing = Vec::new();
    for (what, c) in [
        (
            super::terms::name(s, crate::analysis::identify::Term::AngleRandomWalk),
            white,
        ),
        ("bias instability", bias),
        (
            super::terms::name(s, crate::analysis::identify::Term::RateRandomWalk),
            walk,
        ),
    ] {
        if c.is_none() {
            missing.push(format!(
                "{what}: not on the datasheet ({name}, {})",
                s.label()
            ));
        }
    }
    Ok(SensorModel {
        sensor: s,
        channel: format!("{name} {}", s.label()),
        white,
        bias_instability: bias,
        bias_instability_tau_s: tau.filter(|_| bias.is_some()),
        random_walk: walk,
        missing,
    })
}

/// Reads a datasheet file's text (see the module docs).
///
/// # Errors
/// Text that is not JSON, an unknown key, a figure without a number or with a unit the
/// field does not take: the message names the field and the units allowed.
pub fn read(text: &str) -> Result<Datasheet, DatasheetError> {
    let v: Value = serde_json::from_str(text)
        .map_err(|e| DatasheetError(crate::model::json_words::plain(&e.to_string())))?;
    let obj = v
        .as_object()
        .ok_or_else(|| DatasheetError("give a JSON object with gyro and accel figures".into()))?;
    const KEYS: [&str; 4] = ["name", "rate_hz", "gyro", "accel"];
    if let Some(k) = obj.keys().find(|k| !KEYS.contains(&k.as_str())) {
        return Err(DatasheetError(format!(
            "{k}: unknown key; the keys are {}",
            KEYS.join(", ")
        )));
    }
    let name = match obj.get("name") {
        None => "datasheet".to_string(),
        Some(Value::String(s)) => s.clone(),
        Some(_) => {
            return Err(DatasheetError(
                "name: give the part's name as a string".into(),
            ))
        }
    };
    let rate_hz = match obj.get("rate_hz") {
        None => None,
        Some(v) => match v.as_f64() {
            Some(r) if r.is_finite() && r > 0.0 => Some(r),
            _ => {
                return Err(DatasheetError(
                    "rate_hz: give the IMU's output rate as a positive number of Hz".into(),
                ))
            }
        },
    };
    let gyro = obj
        .get("gyro")
        .map(|v| sensor("gyro", v, Sensor::Gyro, &name))
        .transpose()?;
    let accel = obj
        .get("accel")
        .map(|v| sensor("accel", v, Sensor::Accelerometer, &name))
        .transpose()?;
    if gyro.is_none() && accel.is_none() {
        return Err(DatasheetError(
            "no gyro or accel figures; give at least one of the two objects".into(),
        ));
    }
    Ok(Datasheet {
        model: ImuModel {
            origin: Origin::Datasheet(name),
            gyro,
            accel,
            log_rate_hz: None,
        },
        rate_hz,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spellings_of_one_unit_agree() {
        for u in [
            "°/√h",
            "deg/sqrt(h)",
            "deg/rt-hr",
            "º/√hr",
            "deg/h^0.5",
            "degrees / sqrt(hour)",
        ] {
            assert_eq!(canonical(u), canonical("°/√h"), "{u}");
        }
        for u in ["mdps/√Hz", "mdeg/s/sqrt(Hz)", "m°/s/√Hz"] {
            assert_eq!(canonical(u), "mdeg/s/Rhz", "{u}");
        }
        assert_eq!(canonical("µg/√Hz"), canonical("ug/sqrt(Hz)"));
        assert_eq!(canonical("m/s2"), canonical("m/s²"));
        assert_ne!(canonical("°/h"), canonical("°/√h"));
    }

    #[test]
    fn figures_convert_by_hand() {
        // ADIS16448 (Kalibr issue #63): ARW 0.66 °/√h, gyro noise density 0.0135 °/s/√Hz,
        // VRW 0.11 m/s/√h, accel noise density 0.23 mg/√Hz.
        let d = read(
            r#"{"name": "ADIS16448", "rate_hz": 200,
                "gyro": {"angle_random_walk": "0.66 deg/sqrt(hr)", "in_run_bias_stability": "14.5 °/h",
                         "rate_random_walk": "10 °/h/√h"},
                "accel": {"noise_density": "0.23 mg/√Hz", "bias_instability": "0.2 mg",
                          "acceleration_random_walk": "1e-4 m/s³/√Hz"}}"#,
        )
        .unwrap();
        assert_eq!(d.rate_hz, Some(200.0));
        let g = d.model.gyro.unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs();
        assert!(close(g.white.unwrap().value, 0.66 / 60.0));
        assert!(close(
            g.bias_instability.unwrap().value,
            14.5 / 3600.0 / 0.664_282_082_272_089_4
        ));
        assert!(close(g.random_walk.unwrap().value, 10.0 / 216_000.0));
        assert_eq!(g.white.unwrap().std_err, None);
        let a = d.model.accel.unwrap();
        assert!(close(
            a.white.unwrap().value,
            0.23e-3 * 9.80665 / 2f64.sqrt()
        ));
        assert!(close(a.bias_instability.unwrap().value, 0.2e-3 * 9.80665));
        assert!(close(a.random_walk.unwrap().value, 1e-4));
    }

    #[test]
    fn errors_name_the_field_and_the_units() {
        let e = |t: &str| read(t).unwrap_err().to_string();
        let m = e(r#"{"gyro": {"angle_random_walk": "0.66 °/h"}}"#);
        assert!(m.starts_with("datasheet: gyro.angle_random_walk: unit '°/h' is not allowed; give one of °/√h, °/√s"), "{m}");
        let m = e(r#"{"accel": {"noise_density": "230"}}"#);
        assert!(
            m.contains("accel.noise_density: '230' has no unit; give one of µg/√Hz, mg/√Hz"),
            "{m}"
        );
        let m = e(r#"{"gyro": {"arw": "1 °/√h"}}"#);
        assert!(
            m.contains("gyro.arw: unknown key; the keys are angle_random_walk"),
            "{m}"
        );
        let m = e(r#"{"gyro": {"bias_instability": "1 °/h", "in_run_bias_stability": "1 °/h"}}"#);
        assert!(
            m.contains("give bias_instability or in_run_bias_stability, not both"),
            "{m}"
        );
        let m = e(r#"{"gyro": {"angle_random_walk": 0.3}}"#);
        assert!(
            m.contains("gyro.angle_random_walk: give a string \"NUMBER UNIT\""),
            "{m}"
        );
        let m = e(r#"{"gyro": {"angle_random_walk": "-1 °/√h"}}"#);
        assert!(m.contains("-1 is not allowed"), "{m}");
        assert!(e("{}").contains("no gyro or accel figures"));
        let field = |t: &str| read(t).unwrap_err().field().map(String::from);
        assert_eq!(
            field(r#"{"gyro": {"angle_random_walk": "0.66 °/h"}}"#).as_deref(),
            Some("gyro.angle_random_walk")
        );
        assert_eq!(
            field(r#"{"rate_hz": -1, "gyro": {}}"#).as_deref(),
            Some("rate_hz")
        );
        assert_eq!(field("{}"), None);
        assert_eq!(field("[1"), None);
        assert!(e(r#"{"rate_hz": 0, "gyro": {}}"#).contains("rate_hz: give"));
    }
}
