//! Reading gyro records from CSV or `.npy` files.

use std::path::Path;

use gyroarray::csv::{self, ReadOptions};
use gyroarray::npy;
use gyroarray::record::Record;

use crate::io;

/// Reads `path` as `.npy` (by its extension) or as CSV text. The rate is the CSV's time
/// column, else `rate`, else `fallback` (e.g. the config's rate). Errors name the file.
pub fn load_record(
    path: &Path,
    rate: Option<f64>,
    fallback: Option<f64>,
) -> Result<Record, String> {
    let name = path.display();
    let is_npy = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("npy"));
    if is_npy {
        let rate = rate
            .or(fallback)
            .ok_or_else(|| format!("{name}: an .npy file stores no time; give --rate HZ"))?;
        let bytes = std::fs::read(path).map_err(|e| format!("{name}: {e}"))?;
        return npy::read(&bytes, rate, gyroarray::model::MAX_RECORD_VALUES)
            .map_err(|e| format!("{name}: {e}"));
    }
    let text = io::read_text(path)?;
    let opts = ReadOptions {
        sample_rate_hz: rate,
        ..ReadOptions::default()
    };
    let result = match csv::read(&text, &opts) {
        Err(csv::CsvError::NoRate) if fallback.is_some() => {
            let opts = ReadOptions {
                sample_rate_hz: fallback,
                ..opts
            };
            csv::read(&text, &opts)
        }
        other => other,
    };
    result.map(|d| d.record).map_err(|e| format!("{name}: {e}"))
}
