//! What the page shows for a run: the core's [`RunAnalysis`] (serialized as it is), the chart
//! specs of the figures it feeds, its tables with their cells formatted by the core, and the
//! text files offered for download. The worker calls [`page_view`]; native tests check it
//! without a browser.

pub mod exercises;
mod figures;
mod hidden;
mod model;
pub mod passport;
pub mod reproduce;
#[cfg(test)]
mod tests;
mod whatif;

use gyroarray::analysis::run::RunAnalysis;
use gyroarray::record::Record;
use serde::ser::Serializer;
use serde::Serialize;

pub use figures::{figure4, gain_views};
pub use gyroarray::analysis::run::tables::{self, data_summary, monte_carlo};
pub use gyroarray::format::{Cell, Table};
pub use model::{model_view, ModelView};
pub use whatif::{what_if, what_if_sliders, WhatIfView};

use crate::charts::ChartSpec;

pub use gyroarray::record::ENVELOPE_BUCKETS;

/// The page's canvases that show a run, serialized as the element id they are drawn on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Figure {
    /// Figure 5(a): the component gyros' outputs.
    Fig5a,
    /// Figure 5(b): the combined outputs over the components.
    Fig5b,
    /// Figure 2: P(t) and K(t).
    Fig2,
    /// Figure 11: the filter's frequency response.
    Fig11,
    /// Figures 9/13: the Allan deviations.
    Fig9,
    /// Figure 12: the noise densities.
    Fig12,
    /// The simulated RRW correlation.
    CorrTruth,
    /// The paper method's RRW correlation estimate.
    CorrPaper,
    /// The Allan covariance's RRW correlation estimate.
    CorrAllan,
}

/// Chart specs by canvas (a [`Figure`], or a passport chart's id), serialized as an object
/// keyed by canvas id.
#[derive(Clone, Debug, PartialEq)]
pub struct Charts<K = Figure>(Vec<(K, ChartSpec)>);

impl<K> Default for Charts<K> {
    fn default() -> Self {
        Charts(Vec::new())
    }
}

impl<K: Copy + PartialEq> Charts<K> {
    /// Sets the spec of `canvas`.
    pub fn put(&mut self, canvas: K, spec: ChartSpec) {
        self.0.retain(|(f, _)| *f != canvas);
        self.0.push((canvas, spec));
    }

    /// The spec of `canvas`, if drawn.
    pub fn get(&self, canvas: K) -> Option<&ChartSpec> {
        self.0.iter().find(|(f, _)| *f == canvas).map(|(_, s)| s)
    }
}

impl<K: Serialize> Serialize for Charts<K> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(self.0.iter().map(|(canvas, spec)| (canvas, spec)))
    }
}

/// Everything the page shows for one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PageView {
    /// The analysis itself, as the core computed it (the same value `gyroarray analyse --json`
    /// prints).
    pub analysis: RunAnalysis,
    /// Chart specs by canvas id.
    pub charts: Charts,
    /// Table "noise-terms".
    pub noise_terms: Table,
    /// Table "gain", when there is a filter.
    pub gain: Option<Table>,
    /// Table "correlation", for two or more channels.
    pub correlation: Option<Table>,
    /// The run's noise model for the units passport (its first gyro's terms; a log's
    /// accelerometer too, see [`passport::of_log`]).
    pub passport: passport::PassportSource,
    /// Each channel's identified model over its data, and what the record resolves.
    pub model: ModelView,
    /// A warning that the record holds more than noise (a simulated input that is not zero),
    /// for the Allan and noise figures.
    pub input_note: Option<String>,
}

/// The filter's figures and table alone (live updates of q_ω and ρ).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GainView {
    /// Figures 2 and 11.
    pub charts: Charts,
    /// Table "gain".
    pub gain: Table,
}

/// Figure 4 and the table of where its curves stop.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Figure4View {
    /// The chart.
    pub chart: ChartSpec,
    /// Table "fig4".
    pub table: Table,
}

/// The page's view of `run`, the analysis of `record`.
///
/// # Errors
/// The frequency response of the run's filter could not be computed.
pub fn page_view(record: &Record, run: RunAnalysis) -> Result<PageView, String> {
    let mut charts = Charts::default();
    figures::timeseries(&mut charts, record, &run);
    if let Some(gain) = &run.gain {
        figures::gain(
            &mut charts,
            record.channels().len(),
            record.period_s(),
            gain,
        )?;
    }
    figures::allan(&mut charts, &run);
    figures::noise_density(&mut charts, &run);
    figures::correlation(&mut charts, &run);
    let passport = passport::of_run(&run, "the simulated run");
    Ok(PageView {
        noise_terms: tables::noise_terms(&run),
        gain: run.gain.as_ref().map(tables::gain),
        correlation: tables::correlation(&run),
        model: model::model_view(&run),
        analysis: run,
        charts,
        passport,
        input_note: None,
    })
}
