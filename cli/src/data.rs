//! Reading gyro records from CSV or `.npy` files.

use std::path::Path;

use gyroarray::input::{load, LoadError, LoadOptions};
use gyroarray::record::Record;

/// Reads `path` (`.npy` by its magic number, else CSV). The rate is the CSV's time column,
/// else `rate`, else `fallback` (e.g. the config's rate). Errors name the file.
pub fn load_record(
    path: &Path,
    rate: Option<f64>,
    fallback: Option<f64>,
) -> Result<Record, String> {
    let name = path.display();
    let bytes = std::fs::read(path).map_err(|e| format!("{name}: {e}"))?;
    let mut opts = LoadOptions {
        sample_rate_hz: rate,
        non_finite: Default::default(),
        max_values: gyroarray::model::MAX_RECORD_VALUES,
    };
    let result = match load(&bytes, &opts) {
        Err(LoadError::NoRate | LoadError::Csv(gyroarray::csv::CsvError::NoRate))
            if rate.is_none() && fallback.is_some() =>
        {
            opts.sample_rate_hz = fallback;
            load(&bytes, &opts)
        }
        other => other,
    };
    result.map(|l| l.record).map_err(|e| match e {
        LoadError::NoRate | LoadError::Csv(gyroarray::csv::CsvError::NoRate) => {
            format!("{name}: the file stores no time; give --rate HZ")
        }
        e => format!("{name}: {e}"),
    })
}
