//! What a reader found in a log file, before a record is chosen from it: groups of channels
//! that share time stamps (a CSV file, a ROS topic, a ULog message instance), each channel
//! with its name from the source, what it measures and its unit, and how that unit is known.
//! Every reader (CSV, EuRoC, ROS 1 bag, ROS 2 MCAP, PX4 ULog, `.npy`) produces a [`Log`];
//! one step then chooses the channels, converts them to the internal units, puts their
//! stamps on one grid ([`super::timing`]) and builds the [`crate::record::Record`].

use serde::Serialize;

/// What a channel measures.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// Angular rate (a gyro); internally °/s.
    AngularRate,
    /// Specific force (an accelerometer); internally m/s².
    Acceleration,
    /// Anything else the file holds (temperature, a counter): listed, never analysed.
    Other,
    /// The input rate a simulation applied (`true_rate` of `gyroarray simulate`, °/s): kept
    /// as the record's truth, never analysed as a gyro.
    TrueRate,
}

impl Quantity {
    /// The quantity in words: `angular rate`, `acceleration`, `other`, `true input rate`.
    pub fn label(self) -> &'static str {
        match self {
            Quantity::AngularRate => "angular rate",
            Quantity::Acceleration => "acceleration",
            Quantity::Other => "other",
            Quantity::TrueRate => "true input rate",
        }
    }
}

/// The kind of sensor a record is made of: the channels chosen from a log are all of one.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, serde::Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum Sensor {
    /// Gyros ([`Quantity::AngularRate`]), converted to °/s: what the analyses take.
    #[default]
    Gyro,
    /// Accelerometers ([`Quantity::Acceleration`]), converted to m/s²: for their noise
    /// terms only (simulation and fusion are for gyros).
    Accelerometer,
}

impl Sensor {
    /// `gyro`, `accelerometer`.
    pub fn label(self) -> &'static str {
        match self {
            Sensor::Gyro => "gyro",
            Sensor::Accelerometer => "accelerometer",
        }
    }

    /// The quantity its channels measure.
    pub(crate) fn quantity(self) -> Quantity {
        match self {
            Sensor::Gyro => Quantity::AngularRate,
            Sensor::Accelerometer => Quantity::Acceleration,
        }
    }
}

/// A channel's unit as stored in the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Unit {
    /// °/s.
    DegPerS,
    /// rad/s.
    RadPerS,
    /// millidegrees per second (m°/s).
    MilliDegPerS,
    /// m/s².
    MPerS2,
    /// standard gravity, 9.80665 m/s².
    G,
    /// milli-g.
    MilliG,
    /// No unit known (an [`Quantity::Other`] channel).
    Unknown,
}

impl Unit {
    /// The angular-rate units a user can choose (`--units`, the page's unit choice).
    pub const RATES: [Unit; 3] = [Unit::DegPerS, Unit::RadPerS, Unit::MilliDegPerS];

    /// The unit as written in summaries: `°/s`, `rad/s`, `m°/s`, `m/s²`, `g`, `mg`, `unknown`.
    pub fn label(self) -> &'static str {
        match self {
            Unit::DegPerS => "°/s",
            Unit::RadPerS => "rad/s",
            Unit::MilliDegPerS => "m°/s",
            Unit::MPerS2 => "m/s²",
            Unit::G => "g",
            Unit::MilliG => "mg",
            Unit::Unknown => "unknown",
        }
    }

    /// The name a user types for an angular-rate unit: `deg/s`, `rad/s`, `mdps`.
    pub fn name(self) -> Option<&'static str> {
        match self {
            Unit::DegPerS => Some("deg/s"),
            Unit::RadPerS => Some("rad/s"),
            Unit::MilliDegPerS => Some("mdps"),
            _ => None,
        }
    }

    /// `v` in this unit converted to the internal unit of its quantity (°/s, m/s²); an
    /// unknown unit is left as it is.
    pub(crate) fn to_internal(self, v: f64) -> f64 {
        use crate::units;
        match self {
            Unit::DegPerS | Unit::MPerS2 | Unit::Unknown => v,
            Unit::RadPerS => units::rad_s_to_deg_s(v),
            Unit::MilliDegPerS => units::mdeg_s_to_deg_s(v),
            Unit::G => v * units::STANDARD_GRAVITY_M_S2,
            Unit::MilliG => v * (units::STANDARD_GRAVITY_M_S2 * 1e-3),
        }
    }
}

impl core::str::FromStr for Unit {
    type Err = String;

    /// An angular-rate unit by its [`Unit::name`] (also `dps`, `deg_s`, `°/s`, `rads`).
    fn from_str(s: &str) -> Result<Unit, String> {
        match s.trim().to_ascii_lowercase().as_str() {
            "deg/s" | "dps" | "deg_s" | "°/s" | "degrees" => Ok(Unit::DegPerS),
            "rad/s" | "rads" | "rad_s" | "radians" => Ok(Unit::RadPerS),
            "mdps" | "mdeg/s" | "m°/s" => Ok(Unit::MilliDegPerS),
            other => Err(format!(
                "unit '{other}': give deg/s, rad/s or mdps (the unit of the gyro channels)"
            )),
        }
    }
}

/// The unit of a time column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeUnit {
    /// Seconds.
    S,
    /// Milliseconds.
    Ms,
    /// Microseconds.
    Us,
    /// Nanoseconds.
    Ns,
}

impl TimeUnit {
    /// The unit as written: `s`, `ms`, `µs`, `ns`.
    pub fn label(self) -> &'static str {
        match self {
            TimeUnit::S => "s",
            TimeUnit::Ms => "ms",
            TimeUnit::Us => "µs",
            TimeUnit::Ns => "ns",
        }
    }

    /// Units per second.
    pub(crate) fn per_second(self) -> f64 {
        match self {
            TimeUnit::S => 1.0,
            TimeUnit::Ms => 1e3,
            TimeUnit::Us => 1e6,
            TimeUnit::Ns => 1e9,
        }
    }

    /// `t` in this unit, in seconds (exact for seconds).
    pub(crate) fn to_seconds(self, t: f64) -> f64 {
        match self {
            TimeUnit::S => t,
            other => t / other.per_second(),
        }
    }
}

/// How a channel's unit is known.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum UnitSource {
    /// Written in the file's header (`[rad/s]`, `(deg/s)`, `_dps`, …).
    Header,
    /// Fixed by the format (ROS `sensor_msgs/Imu`, ULog, EuRoC: rad/s).
    Format,
    /// Chosen by the user (`--units`, the page's unit choice).
    User,
    /// Nothing says; the reader assumed it, and the summary says so.
    Assumed,
}

impl UnitSource {
    /// How the unit is known, in words: `from the header`, `fixed by the format`, `chosen`,
    /// `assumed (nothing in the file says)`.
    pub fn label(self) -> &'static str {
        match self {
            UnitSource::Header => "from the header",
            UnitSource::Format => "fixed by the format",
            UnitSource::User => "chosen",
            UnitSource::Assumed => "assumed (nothing in the file says)",
        }
    }

    /// One word: `header`, `format`, `chosen`, `assumed`.
    pub(crate) fn short(self) -> &'static str {
        match self {
            UnitSource::Header => "header",
            UnitSource::Format => "format",
            UnitSource::User => "chosen",
            UnitSource::Assumed => "assumed",
        }
    }
}

/// One channel of a group.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LogChannel {
    /// Its name in the source: `w_RS_S_x`, `/imu/data:x`, `sensor_gyro[1]:x`, `gyro_1`.
    pub name: String,
    /// What it measures.
    pub quantity: Quantity,
    /// Its unit in the file.
    pub unit: Unit,
    /// How the unit is known.
    pub unit_source: UnitSource,
    /// Its samples, in the file's unit, one per stamp of the group. A reader told which
    /// channels are wanted (the CSV reader, which parses only those) leaves the others
    /// empty: they are listed, not read.
    #[serde(skip)]
    pub values: Vec<f64>,
}

/// Channels that share time stamps.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LogGroup {
    /// The group's name: the ROS topic, `sensor_gyro[1]`, the file name for a CSV.
    pub name: String,
    /// Time of each sample, s (`None`: the file stores no time, a rate must be given).
    #[serde(skip)]
    pub stamps_s: Option<Vec<f64>>,
    /// The time the stamps count from, s: sample k is at `stamps_origin_s + stamps_s[k]`.
    /// Kept apart so that float64 keeps the steps of Unix-epoch stamps to the nanosecond
    /// (a Unix time in seconds as one float64 is only good to 0.24 µs).
    #[serde(skip)]
    pub(crate) stamps_origin_s: f64,
    /// Where the stamps come from, in words ("ns stamps", "header.stamp", "µs timestamp").
    pub stamps_from: Option<String>,
    /// The channels.
    pub channels: Vec<LogChannel>,
}

/// The file formats read.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Format {
    /// CSV text (any delimiter, RFC 4180 quotes).
    Csv,
    /// EuRoC / Kalibr / ASL `imu0/data.csv`.
    Euroc,
    /// NumPy `.npy`.
    Npy,
    /// ROS 2 bag in MCAP.
    Mcap,
    /// ROS 2 bag in rosbag2's sqlite3 storage (`.db3`).
    Db3,
    /// ROS 1 bag.
    RosBag,
    /// PX4 ULog.
    Ulog,
}

impl Format {
    /// The format in words.
    pub fn label(self) -> &'static str {
        match self {
            Format::Csv => "CSV",
            Format::Euroc => "EuRoC / Kalibr CSV",
            Format::Npy => ".npy",
            Format::Mcap => "ROS 2 bag (MCAP)",
            Format::Db3 => "ROS 2 bag (sqlite3 .db3)",
            Format::RosBag => "ROS 1 bag",
            Format::Ulog => "PX4 ULog",
        }
    }

    /// The format's name at the head of its reader's messages: `MCAP`, `ROS bag`, `ULog`, ….
    pub fn short(self) -> &'static str {
        match self {
            Format::Mcap => "MCAP",
            Format::Db3 => "rosbag2 .db3",
            Format::RosBag => "ROS bag",
            Format::Ulog => "ULog",
            Format::Csv => "CSV",
            Format::Euroc => "EuRoC CSV",
            Format::Npy => ".npy",
        }
    }
}

/// Everything a reader found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Log {
    /// The format.
    pub format: Format,
    /// The groups, in the order found.
    pub groups: Vec<LogGroup>,
}
