//! How to read a file: the options [`super::input::read`] takes and every reader and the
//! shared step ([`super::assemble`]) read from, as they are.

use super::choose::ColumnChoice;
use super::log::{Sensor, Unit};
use crate::model::MAX_RECORD_VALUES;

/// Why a log's sample rate is refused, by whichever reader: the one set of rate errors.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RateError {
    /// The file stores no time (the reader says so in words) and no rate is given.
    #[error("sample rate: {0}; give the sample rate in Hz")]
    Missing(&'static str),
    /// A rate that is not a positive finite number.
    #[error("sample rate: {0} is not allowed; it must be a positive number of Hz")]
    NotAllowed(f64),
    /// The rate given disagrees with the stamps.
    #[error(
        "{} {stamps_hz} Hz but the sample rate given is {given_hz} Hz",
        line.map_or("the time stamps give".into(), |l| format!("line {l}: the time column gives"))
    )]
    Disagrees {
        /// A CSV's 1-based line of the first row.
        line: Option<usize>,
        /// From the stamps.
        stamps_hz: f64,
        /// Given.
        given_hz: f64,
    },
}

/// `rate_hz` when it is a positive finite number, else [`RateError::NotAllowed`].
pub(crate) fn check_rate(rate_hz: f64) -> Result<f64, RateError> {
    if rate_hz.is_finite() && rate_hz > 0.0 {
        Ok(rate_hz)
    } else {
        Err(RateError::NotAllowed(rate_hz))
    }
}

/// What to do with samples whose stamp does not come after the one before.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum StampOrder {
    /// Refuse the log at the first such sample (the default).
    #[default]
    Refuse,
    /// Leave such samples out and list them (only on the user's request).
    DropRows,
}

/// CSV: whether the first column holds time stamps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum TimeColumn {
    /// A time column exactly when the header's first name is a time's
    /// ([`super::header::time_column`]: `time_s`, `time`, `t`, `timestamp [ns]`, `t_ms`, …); a file
    /// without a header has none.
    #[default]
    Auto,
    /// The first column is time, header or not (its unit from its name, else from the
    /// stamps).
    First,
    /// Every column is a channel.
    Absent,
}

/// CSV: what to do with a row that holds NaN or infinity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum NonFinite {
    /// Refuse the file, naming the line and column (the default).
    #[default]
    Reject,
    /// Leave such rows out and list their lines in [`super::report::ReadReport::rows_dropped`]
    /// (only on the user's request: later samples move up by one period each).
    DropRows,
}

/// Which topics (ROS) or groups (ULog) to read.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum TopicChoice {
    /// ROS: the only IMU topic (several are an error that lists them). ULog: every gyro and
    /// accelerometer group.
    #[default]
    Default,
    /// These topics (ROS: `/imu/data`), or ULog groups (`sensor_gyro[1]`) or messages
    /// (`sensor_gyro`, every instance), in the file's order.
    Named(Vec<String>),
}

impl TopicChoice {
    /// From a command line's comma-separated list (`/imu0,/imu1`); empty items are dropped,
    /// and an empty list is [`TopicChoice::Default`].
    pub fn from_list(list: &str) -> TopicChoice {
        let names: Vec<String> = list
            .split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(String::from)
            .collect();
        if names.is_empty() {
            TopicChoice::Default
        } else {
            TopicChoice::Named(names)
        }
    }
}

/// How to read the file.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadOptions {
    /// Sample rate for files without time stamps (`.npy`, CSV without a time column); with
    /// stamps it must agree with them within [`super::assemble::RATE_TOLERANCE`].
    pub sample_rate_hz: Option<f64>,
    /// The rate for such a file when `sample_rate_hz` is not given (e.g. a config's).
    pub fallback_rate_hz: Option<f64>,
    /// CSV: time column detection.
    pub time_column: TimeColumn,
    /// What to do with CSV rows holding NaN or infinity.
    pub non_finite: NonFinite,
    /// Largest channels × samples accepted, checked before any is stored.
    pub max_values: usize,
    /// The channels to analyse.
    pub columns: ColumnChoice,
    /// The unit of the chosen channels, overriding the file.
    pub units: Option<Unit>,
    /// Samples whose time does not increase.
    pub stamp_order: StampOrder,
    /// ROS bags and MCAP: the IMU topics to read; ULog: the groups (see [`TopicChoice`]).
    pub topics: TopicChoice,
    /// The sensor the chosen channels are: gyros (°/s, the default) or accelerometers
    /// (m/s²), chosen by [`super::choose::resolve_for`].
    pub sensor: Sensor,
    /// CSV and binary logs, with gyros: keep the accelerometer channel paired with the first
    /// gyro from the same pass ([`super::report::Loaded::accelerometers`]; `.npy` leaves it `None`).
    pub with_accelerometers: bool,
}

impl Default for LoadOptions {
    fn default() -> Self {
        LoadOptions::new(None, MAX_RECORD_VALUES)
    }
}

impl LoadOptions {
    /// Defaults for everything but the rate and the limit.
    pub fn new(sample_rate_hz: Option<f64>, max_values: usize) -> LoadOptions {
        LoadOptions {
            sample_rate_hz,
            fallback_rate_hz: None,
            time_column: TimeColumn::Auto,
            non_finite: NonFinite::Reject,
            max_values,
            columns: ColumnChoice::Default,
            units: None,
            stamp_order: StampOrder::Refuse,
            topics: TopicChoice::Default,
            sensor: Sensor::Gyro,
            with_accelerometers: false,
        }
    }

    /// With `drop`, rows holding NaN or infinity and samples whose time does not increase
    /// left out (and listed); without, refused.
    pub fn dropping_rows(self, drop: bool) -> LoadOptions {
        if !drop {
            return self;
        }
        LoadOptions {
            non_finite: NonFinite::DropRows,
            stamp_order: StampOrder::DropRows,
            ..self
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn topic_lists_from_a_command_line() {
        assert_eq!(TopicChoice::from_list(""), TopicChoice::Default);
        assert_eq!(TopicChoice::from_list(" , "), TopicChoice::Default);
        assert_eq!(
            TopicChoice::from_list("/imu0, /imu1,"),
            TopicChoice::Named(vec!["/imu0".into(), "/imu1".into()])
        );
    }
}
