//! What a column's name in a text log says: its name without the unit, what it measures,
//! and its unit, read from a bracket (`w_RS_S_x [rad s^-1]`, `gyro (deg/s)`) or a suffix
//! (`gx_dps`, `wx_rads`, `t_ms`), or fixed by a known layout (EuRoC's `w_RS_S_*` in rad/s,
//! `a_RS_S_*` in m/s², `gyroarray simulate`'s `true_rate` in °/s). Nothing else is guessed:
//! a rate column whose name says no unit is °/s *assumed*, and the summary says so.
//!
//! ```
//! use gyroarray::io::header::{column, time_column};
//! use gyroarray::io::log::{Quantity, TimeUnit, Unit, UnitSource};
//! let c = column("w_RS_S_x [rad s^-1]");
//! assert_eq!((c.name.as_str(), c.quantity, c.unit, c.unit_source),
//!            ("w_RS_S_x", Quantity::AngularRate, Unit::RadPerS, UnitSource::Header));
//! assert_eq!(column("gyro_1").unit_source, UnitSource::Assumed);
//! assert_eq!(time_column("#timestamp [ns]"), Some(Some(TimeUnit::Ns)));
//! assert_eq!(time_column("t_ms"), Some(Some(TimeUnit::Ms)));
//! assert_eq!(time_column("timestamp"), Some(None));
//! assert_eq!(time_column("gyro"), None);
//! ```

use super::log::{Quantity, TimeUnit, Unit, UnitSource};

/// A column as its header names it.
#[derive(Clone, Debug, PartialEq)]
pub struct Column {
    /// The name without a bracketed unit (`w_RS_S_x`); a suffix unit stays (`gx_dps`).
    pub name: String,
    /// What it measures.
    pub quantity: Quantity,
    /// Its unit in the file.
    pub unit: Unit,
    /// How the unit is known.
    pub unit_source: UnitSource,
}

/// A unit written in a header.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Written {
    Rate(Unit),
    Accel(Unit),
    Time(TimeUnit),
}

/// `s` lowercased, with `°`, `µ`, superscripts, spaces, `*`, `^`, `·` and `.` normalized
/// away: `rad s^-1` → `rads-1`, `m/s²` → `m/s2`, `°/s` → `deg/s`.
fn normalize(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '°' => out.push_str("deg"),
            'µ' | 'μ' => out.push('u'),
            '²' => out.push('2'),
            '¹' => out.push('1'),
            '⁻' => out.push('-'),
            ' ' | '\t' | '*' | '^' | '·' | '.' | '_' => {}
            c => out.extend(c.to_lowercase()),
        }
    }
    out.replace("degrees", "deg")
        .replace("degree", "deg")
        .replace("radians", "rad")
        .replace("sec", "s")
}

/// The unit a bracket holds, if it is one of those read.
fn written_unit(text: &str) -> Option<Written> {
    Some(match normalize(text).as_str() {
        "deg/s" | "degs-1" | "dps" | "degps" | "deg/s1" => Written::Rate(Unit::DegPerS),
        "rad/s" | "rads-1" | "rps" | "radps" => Written::Rate(Unit::RadPerS),
        "mdeg/s" | "mdegs-1" | "mdps" | "mdegps" => Written::Rate(Unit::MilliDegPerS),
        "m/s2" | "ms-2" | "m/s/s" | "mps2" => Written::Accel(Unit::MPerS2),
        "g" => Written::Accel(Unit::G),
        "mg" => Written::Accel(Unit::MilliG),
        "s" => Written::Time(TimeUnit::S),
        "ms" => Written::Time(TimeUnit::Ms),
        "us" => Written::Time(TimeUnit::Us),
        "ns" => Written::Time(TimeUnit::Ns),
        _ => return None,
    })
}

/// Splits `name [unit]` or `name (unit)` into the name and the bracket's text.
fn split_bracket(field: &str) -> (&str, Option<&str>) {
    let f = field.trim();
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let Some(inner) = f.strip_suffix(close) {
            if let Some(at) = inner.rfind(open) {
                let name = inner[..at].trim();
                if !name.is_empty() {
                    return (name, Some(&inner[at + open.len_utf8()..]));
                }
            }
        }
    }
    (f, None)
}

/// Rate and acceleration units written as a name's suffix.
const RATE_SUFFIXES: [(&str, Written); 9] = [
    ("_mdps", Written::Rate(Unit::MilliDegPerS)),
    ("_dps", Written::Rate(Unit::DegPerS)),
    ("_degps", Written::Rate(Unit::DegPerS)),
    ("_deg_s", Written::Rate(Unit::DegPerS)),
    ("_rads", Written::Rate(Unit::RadPerS)),
    ("_rad_s", Written::Rate(Unit::RadPerS)),
    ("_radps", Written::Rate(Unit::RadPerS)),
    ("_mps2", Written::Accel(Unit::MPerS2)),
    ("_m_s2", Written::Accel(Unit::MPerS2)),
];

/// Names a time column goes by (lowercase, without `#`, `%`, a bracket or a unit suffix).
const TIME_NAMES: [&str; 9] = [
    "time",
    "t",
    "timestamp",
    "stamp",
    "ts",
    "header.stamp",
    "field.header.stamp",
    "time_stamp",
    "epoch",
];

/// The name with the comment mark of a header line (`#timestamp`, rostopic's `%time`) taken off.
fn bare(field: &str) -> &str {
    field.trim().trim_start_matches(['#', '%']).trim()
}

/// Whether the header field `field` names a time column, and its unit when the name says
/// it: `Some(Some(unit))` for `timestamp [ns]`, `t_ms`, `time_s`; `Some(None)` for
/// `timestamp` or `t` (the unit then comes from the stamps); `None` for anything else.
pub fn time_column(field: &str) -> Option<Option<TimeUnit>> {
    let (name, bracket) = split_bracket(bare(field));
    let lower = name.to_ascii_lowercase();
    let in_bracket = match bracket.map(written_unit) {
        Some(Some(Written::Time(u))) => Some(u),
        Some(_) => return None,
        None => None,
    };
    if TIME_NAMES.contains(&lower.as_str()) {
        return Some(in_bracket);
    }
    for (suffix, unit) in [
        ("_s", TimeUnit::S),
        ("_ms", TimeUnit::Ms),
        ("_us", TimeUnit::Us),
        ("_ns", TimeUnit::Ns),
    ] {
        if let Some(stem) = lower.strip_suffix(suffix) {
            if TIME_NAMES.contains(&stem) && in_bracket.is_none() {
                return Some(Some(unit));
            }
        }
    }
    None
}

/// What the name (lowercase, unit removed) says the column measures, and the unit a known
/// layout fixes.
fn by_name(lower: &str) -> (Quantity, Option<Unit>) {
    if lower.starts_with("w_rs_s_") {
        (Quantity::AngularRate, Some(Unit::RadPerS))
    } else if lower.starts_with("a_rs_s_") {
        (Quantity::Acceleration, Some(Unit::MPerS2))
    } else if lower == "true_rate" {
        (Quantity::TrueRate, Some(Unit::DegPerS))
    } else if lower.contains("acc") || matches!(lower, "ax" | "ay" | "az" | "a_x" | "a_y" | "a_z") {
        (Quantity::Acceleration, None)
    } else if lower.contains("temp") || lower.contains("mag") || lower.contains("seq") {
        (Quantity::Other, None)
    } else {
        (Quantity::AngularRate, None)
    }
}

/// What the header field `field` of a channel (not the time column) says; a headerless
/// file's columns are [`unnamed`].
pub fn column(field: &str) -> Column {
    let (name, bracket) = split_bracket(field);
    let lower = name.to_ascii_lowercase();
    let written = bracket.and_then(written_unit).or_else(|| {
        RATE_SUFFIXES
            .iter()
            .find(|(s, _)| lower.ends_with(s) && lower.len() > s.len())
            .map(|&(_, w)| w)
    });
    // An unknown bracket stays part of the name: `gyro (unit 2)` is a name, not a unit.
    let name = match (bracket, bracket.and_then(written_unit)) {
        (Some(_), None) => field.trim(),
        _ => name,
    };
    let (quantity, fixed) = by_name(&lower);
    let (quantity, unit, unit_source) = match (written, fixed) {
        (Some(Written::Rate(u)), _) => (Quantity::AngularRate, u, UnitSource::Header),
        (Some(Written::Accel(u)), _) => (Quantity::Acceleration, u, UnitSource::Header),
        (_, Some(u)) => (quantity, u, UnitSource::Format),
        _ => match quantity {
            Quantity::AngularRate => (quantity, Unit::DegPerS, UnitSource::Assumed),
            Quantity::Acceleration => (quantity, Unit::MPerS2, UnitSource::Assumed),
            _ => (quantity, Unit::Unknown, UnitSource::Assumed),
        },
    };
    let quantity = if matches!(written, Some(Written::Time(_))) {
        Quantity::Other
    } else {
        quantity
    };
    Column {
        name: name.to_string(),
        quantity,
        unit,
        unit_source,
    }
}

/// A column of a file without a header, named `name`: a gyro in °/s, assumed.
pub(crate) fn unnamed(name: String) -> Column {
    Column {
        name,
        quantity: Quantity::AngularRate,
        unit: Unit::DegPerS,
        unit_source: UnitSource::Assumed,
    }
}

/// Whether a header's names are EuRoC / Kalibr / ASL's (`w_RS_S_x`, …).
pub(crate) fn is_euroc(names: &[Column]) -> bool {
    names
        .iter()
        .any(|c| c.name.to_ascii_lowercase().starts_with("w_rs_s_"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_in_brackets_and_suffixes() {
        let cases: [(&str, &str, Quantity, Unit, UnitSource); 14] = [
            (
                "w_RS_S_y [rad s^-1]",
                "w_RS_S_y",
                Quantity::AngularRate,
                Unit::RadPerS,
                UnitSource::Header,
            ),
            (
                "w_RS_S_z",
                "w_RS_S_z",
                Quantity::AngularRate,
                Unit::RadPerS,
                UnitSource::Format,
            ),
            (
                "a_RS_S_x [m s^-2]",
                "a_RS_S_x",
                Quantity::Acceleration,
                Unit::MPerS2,
                UnitSource::Header,
            ),
            (
                "gyro_x [deg/s]",
                "gyro_x",
                Quantity::AngularRate,
                Unit::DegPerS,
                UnitSource::Header,
            ),
            (
                "gyro_x (deg/s)",
                "gyro_x",
                Quantity::AngularRate,
                Unit::DegPerS,
                UnitSource::Header,
            ),
            (
                "wx[rad/s]",
                "wx",
                Quantity::AngularRate,
                Unit::RadPerS,
                UnitSource::Header,
            ),
            (
                "gz (°/s)",
                "gz",
                Quantity::AngularRate,
                Unit::DegPerS,
                UnitSource::Header,
            ),
            (
                "gx_dps",
                "gx_dps",
                Quantity::AngularRate,
                Unit::DegPerS,
                UnitSource::Header,
            ),
            (
                "gx_rads",
                "gx_rads",
                Quantity::AngularRate,
                Unit::RadPerS,
                UnitSource::Header,
            ),
            (
                "gx_mdps",
                "gx_mdps",
                Quantity::AngularRate,
                Unit::MilliDegPerS,
                UnitSource::Header,
            ),
            (
                "acc_y [g]",
                "acc_y",
                Quantity::Acceleration,
                Unit::G,
                UnitSource::Header,
            ),
            (
                "gyro (unit 2)",
                "gyro (unit 2)",
                Quantity::AngularRate,
                Unit::DegPerS,
                UnitSource::Assumed,
            ),
            (
                "temperature",
                "temperature",
                Quantity::Other,
                Unit::Unknown,
                UnitSource::Assumed,
            ),
            (
                "true_rate",
                "true_rate",
                Quantity::TrueRate,
                Unit::DegPerS,
                UnitSource::Format,
            ),
        ];
        for (field, name, q, u, src) in cases {
            let c = column(field);
            assert_eq!(
                (c.name.as_str(), c.quantity, c.unit, c.unit_source),
                (name, q, u, src),
                "{field}"
            );
        }
    }

    #[test]
    fn time_columns_and_their_units() {
        for (field, want) in [
            ("time_s", Some(Some(TimeUnit::S))),
            ("time", Some(None)),
            ("T", Some(None)),
            ("t_s", Some(Some(TimeUnit::S))),
            ("timestamp", Some(None)),
            ("#timestamp [ns]", Some(Some(TimeUnit::Ns))),
            ("timestamp_us", Some(Some(TimeUnit::Us))),
            ("time (ms)", Some(Some(TimeUnit::Ms))),
            ("%time", Some(None)),
            ("field.header.stamp", Some(None)),
            ("time [rad/s]", None),
            ("gyro_s", None),
            ("w_RS_S_x", None),
        ] {
            assert_eq!(time_column(field), want, "{field}");
        }
    }
}
