//! What the page shows for a run, computed in one place (the worker calls [`analyse`]): the
//! chart specs of every figure and the tables, as one JSON-serializable value. Native tests
//! check it without a browser.

mod figures;
mod tables;
#[cfg(test)]
mod tests;

use gyroarray::allan::TauGrid;
use gyroarray::combine::Combiner;
use gyroarray::fusion::{self, GainReport};
use gyroarray::kf::SteadyStateMethod;
use gyroarray::model::ArrayModel;
use gyroarray::psd;
use gyroarray::record::Record;
use gyroarray::summary::{summarize, ChannelSummary};
use serde::Serialize;
use serde_json::{Map, Value};

pub use figures::{figure4, gain_views};

/// Buckets of the min/max envelope of drawn time series (≥ the canvas width in pixels).
pub const ENVELOPE_BUCKETS: usize = 2048;

/// A combined output of the array.
pub struct Output {
    /// Short key: `kalman`, `optimal`, `mean`.
    pub key: &'static str,
    /// Label for legends and tables.
    pub label: &'static str,
    /// The rate series (°/s).
    pub series: Vec<f64>,
}

/// One analysed channel: its summary and its noise density.
pub struct Analysed {
    /// Allan curve and noise terms.
    pub summary: ChannelSummary,
    /// Welch PSD (for the chart) and the flat-band noise density (°/s/√Hz).
    pub psd: psd::Psd,
    /// Noise density, °/s/√Hz.
    pub noise_density: f64,
}

/// Everything the page shows for one run.
#[derive(Serialize)]
pub struct Analysis {
    /// Record facts.
    pub summary: Value,
    /// Chart specs by canvas id.
    pub charts: Map<String, Value>,
    /// Tables by `data-result` name.
    pub tables: Map<String, Value>,
    /// Things the user should know (terms not resolved, estimates that failed).
    pub notes: Vec<String>,
}

fn analyse_channel(y: &[f64], rate_hz: f64, name: &str) -> Result<Analysed, String> {
    let summary =
        summarize(y, 1.0 / rate_hz, &TauGrid::Octave).map_err(|e| format!("{name}: {e}"))?;
    let psd = psd::welch(y, rate_hz, None).map_err(|e| format!("{name}: {e}"))?;
    let noise_density = psd::noise_density(&psd, None).map_err(|e| format!("{name}: {e}"))?;
    Ok(Analysed {
        summary,
        psd,
        noise_density,
    })
}

/// The three combiners over `record` with the filter of `model`.
pub fn outputs(model: &ArrayModel, record: &Record) -> Result<Vec<Output>, String> {
    let run = |c| fusion::fuse(model, c, &record.channels).map_err(|e| e.to_string());
    Ok(vec![
        Output {
            key: "kalman",
            label: "virtual gyro (Kalman)",
            series: run(Combiner::Kalman(SteadyStateMethod::Doubling))?,
        },
        Output {
            key: "optimal",
            label: "optimal combination",
            series: run(Combiner::Optimal)?,
        },
        Output {
            key: "mean",
            label: "mean of gyros",
            series: run(Combiner::Mean)?,
        },
    ])
}

/// Analyses `record` as an array described by `model`: fusion, Allan, noise terms, noise
/// density, correlation estimates, and every chart and table of the page.
pub fn analyse(model: &ArrayModel, record: &Record) -> Result<Analysis, String> {
    let rate = record.sample_rate_hz;
    let gyros: Vec<Analysed> = record
        .channels
        .iter()
        .zip(&record.names)
        .map(|(y, name)| analyse_channel(y, rate, name))
        .collect::<Result<_, _>>()?;
    let outputs = outputs(model, record)?;
    let combined: Vec<Analysed> = outputs
        .iter()
        .map(|o| analyse_channel(&o.series, rate, o.label))
        .collect::<Result<_, _>>()?;
    let gain: GainReport = fusion::gain_report(model, 100).map_err(|e| e.to_string())?;
    let mut notes = Vec::new();
    let watched = gyros
        .first()
        .map(|g| ("gyro 1", g))
        .into_iter()
        .chain([("virtual gyro", &combined[0])]);
    for (name, a) in watched {
        notes.extend(
            a.summary
                .best
                .unresolved
                .iter()
                .map(|u| format!("{name}: {u}")),
        );
    }
    let mut charts = Map::new();
    figures::timeseries(&mut charts, record, &outputs);
    figures::allan(&mut charts, &gyros, &combined, &outputs);
    figures::noise_density(&mut charts, &gyros, &combined, &outputs);
    figures::gain(&mut charts, model, &gain)?;
    let mut tables = Map::new();
    tables::noise_terms(&mut tables, model, &gyros, &combined, &outputs, &gain);
    tables::gain(&mut tables, &gain);
    figures::correlation(&mut charts, &mut tables, &mut notes, model, record);
    Ok(Analysis {
        summary: serde_json::json!({
            "gyros": record.channels.len(),
            "samples": record.len(),
            "sample_rate_hz": rate,
            "duration_s": record.duration_s(),
        }),
        charts,
        tables,
        notes,
    })
}
