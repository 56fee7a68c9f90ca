//! The page's options for reading a log file (JSON [`DataOptions`]) as the core's
//! [`LoadOptions`]; native too, so the CLI's tests read each file as the page does.

use gyroarray::io::input::LoadOptions;
use gyroarray::io::options::TopicChoice;
use gyroarray::model::PAGE_MAX_RECORD_VALUES;

/// How the page reads a file: `analyseData`'s options, as JSON.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DataOptions {
    /// The file's name (for the summary).
    pub name: String,
    /// Sample rate (Hz) for a file without time stamps.
    pub rate_hz: Option<f64>,
    /// Leave out rows with NaN or infinity and rows whose time does not increase.
    pub drop_rows: bool,
    /// √q_ω of the identified model's filter, °/h/√s; empty (absent): the core's default.
    #[serde(default)]
    pub sqrt_q_omega: Option<f64>,
    /// The channels: names or 1-based numbers, comma-separated; empty: the default.
    pub columns: String,
    /// Their unit (`deg/s`, `rad/s`, `mdps`); empty: as the file says.
    pub units: String,
    /// RRW (°/h/√h) for gyros whose RRW the log does not resolve.
    pub typed_rrw: Option<f64>,
    /// ROS bags, MCAP and `.db3`: the IMU topics, comma-separated; ULog: the groups; empty (or
    /// absent): the file's default.
    #[serde(default)]
    pub topics: String,
    /// Fit the noise terms only to the Allan points with τ ≥ this (s).
    #[serde(default)]
    pub tau_min: Option<f64>,
    /// Fit them only to the points with τ ≤ this (s).
    #[serde(default)]
    pub tau_max: Option<f64>,
}

impl DataOptions {
    /// The page's JSON options.
    ///
    /// # Errors
    /// JSON that is not [`DataOptions`].
    pub fn from_json(options: &str) -> Result<DataOptions, String> {
        serde_json::from_str(options).map_err(|e| format!("data options: {e}"))
    }

    /// The core's options for reading the file: the page's record limit, and the
    /// accelerometer channels of the passport from the same pass.
    ///
    /// # Errors
    /// Channels or a unit that do not parse.
    pub fn load_options(&self) -> Result<LoadOptions, String> {
        Ok(LoadOptions {
            columns: self.columns.parse()?,
            units: match self.units.trim() {
                "" => None,
                u => Some(u.parse()?),
            },
            topics: TopicChoice::from_list(&self.topics),
            with_accelerometers: true,
            ..LoadOptions::new(self.rate_hz, PAGE_MAX_RECORD_VALUES).dropping_rows(self.drop_rows)
        })
    }
}
