//! Figures 2 and 11: the fusion filter of the paper's settings on its own, without a
//! simulation (docs/model.md §3).

use core::fmt;

use serde::Serialize;

use super::setup::Setup;
use super::ReproduceError;
use crate::format::{sig, wrap, Cell, Table};
use crate::fusion::{gain_report, GainReport};
use crate::model::presets;

/// Steps of the filter that Figure 2 shows.
pub const FIGURE2_STEPS: usize = 100;

/// The −3 dB bandwidth the paper reads off its Figure 11, Hz.
pub const PAPER_FIGURE11_BANDWIDTH_HZ: f64 = 40.0;

/// Steps between the rows of Figure 2's text table.
const FIGURE2_TEXT_STRIDE: usize = 10;

/// Figure 2: P(t) and K(t) of the filter of [`presets::figure2`] over [`FIGURE2_STEPS`].
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Figure2 {
    /// The filter's settings.
    pub(crate) setup: Setup,
    /// Its gain report, with the trace of P_k and K_k over the first [`FIGURE2_STEPS`].
    pub(crate) gain: GainReport,
}

/// Figure 11: the −3 dB bandwidth of the filter of [`presets::experiment`].
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Figure11 {
    /// The filter's settings.
    pub(crate) setup: Setup,
    /// What the paper reads off its plot, Hz ([`PAPER_FIGURE11_BANDWIDTH_HZ`]).
    pub(crate) paper_bandwidth_hz: f64,
    /// Ours, Hz; `None` if the response stays above −3 dB up to Nyquist.
    pub(crate) bandwidth_hz: Option<f64>,
    /// DC gain of the common-input response, q_ω/(q_ω + D_vg).
    pub(crate) dc_gain: f64,
}

/// Figure 2 for the paper's Section 2 settings ([`presets::figure2`]).
///
/// # Errors
/// Only if the preset stops validating or its filter fails (an internal contract).
pub fn figure2() -> Result<Figure2, ReproduceError> {
    let config = presets::figure2();
    let model = config.validate()?;
    Ok(Figure2 {
        setup: Setup::of(&config)?,
        gain: gain_report(&model, FIGURE2_STEPS)?,
    })
}

/// Figure 11 for the experiment's filter ([`presets::experiment`]).
///
/// # Errors
/// Only if the preset stops validating or its filter fails (an internal contract).
pub fn figure11() -> Result<Figure11, ReproduceError> {
    let config = presets::experiment();
    let model = config.validate()?;
    let report = gain_report(&model, 0)?;
    Ok(Figure11 {
        setup: Setup::of(&config)?,
        paper_bandwidth_hz: PAPER_FIGURE11_BANDWIDTH_HZ,
        bandwidth_hz: report.bandwidth_hz,
        dc_gain: report.dc_gain,
    })
}

/// A −3 dB bandwidth's cell, Hz, or why there is none.
fn bandwidth(b: Option<f64>) -> Cell {
    b.map_or_else(|| Cell::text("not reached below Nyquist"), Cell::number)
}

impl fmt::Display for Figure2 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Figure 2 — covariance P(t) and gain K(t) of the filter over its first {FIGURE2_STEPS} steps"
        )?;
        writeln!(f, "filter: {}", self.setup.line())?;
        f.write_str(&wrap(&format!(
            "N = 8 and √q_ω are not given by the paper. P grows linearly along the unobservable \
             common mode while K converges: K_k changes by less than {:e} (relative) after {} \
             iterations; −3 dB bandwidth {}.",
            self.gain.tolerance,
            self.gain.iterations_text(),
            crate::format::bandwidth(self.gain.bandwidth_hz)
        )))?;
        let Some(trace) = &self.gain.trace else {
            return Ok(());
        };
        let n = self.setup.config.gyros;
        let mut tab = Table::new(&[
            "step",
            "t (s)",
            "P b1,b1 ((°/s)²)",
            "P ω,ω ((°/s)²)",
            "P b1,ω ((°/s)²)",
            "K ω,1",
            "K b1,1",
        ]);
        for k in (FIGURE2_TEXT_STRIDE - 1..trace.time_s.len()).step_by(FIGURE2_TEXT_STRIDE) {
            tab.row(vec![
                Cell::text((k + 1).to_string()),
                Cell::text(sig(trace.time_s[k], 3)),
                Cell::text(format!("{:.4e}", trace.p_diag[k][0])),
                Cell::text(format!("{:.4e}", trace.p_diag[k][n])),
                Cell::text(format!("{:.4e}", trace.p_b1_omega[k])),
                Cell::text(format!("{:.6}", trace.k_omega[k][0])),
                Cell::text(format!("{:.6}", trace.k_b1[k][0])),
            ]);
        }
        f.write_str(&tab.text())
    }
}

impl Figure2 {
    /// The filter's convergence and bandwidth, for the CLI and the page.
    pub fn table(&self) -> Table {
        let g = &self.gain;
        let mut table = Table::new(&["quantity", "value"]).captioned(
            "Figure 2: ARW 0.1667 °/√h, RRW 600 °/h/√h, T = 0.01 s (N = 8 and √q_ω are not given \
             by the paper). P grows linearly along the unobservable common mode while K \
             converges, as the paper describes.",
        );
        table.row(vec![
            Cell::text(format!(
                "iterations until K changes by < {:e} (relative)",
                g.tolerance
            )),
            g.iterations.map_or_else(
                || Cell::text(g.iterations_text()),
                |n| Cell::number(n as f64),
            ),
        ]);
        table.row(vec![
            Cell::text("−3 dB bandwidth (Hz)"),
            bandwidth(g.bandwidth_hz),
        ]);
        table
    }
}

impl Figure11 {
    /// The paper's bandwidth and ours, for the CLI and the page.
    pub fn table(&self) -> Table {
        let mut table = Table::new(&["source", "−3 dB bandwidth (Hz)"]).captioned(
            "Figure 11: 4 gyros at 200 Hz, ARW 1.57 °/√h, √q_ω = 11 500 °/h/√s. The paper reads \
             40 Hz off its plot; a 4 % difference is within plot-reading and rounding of √q_ω.",
        );
        table.row(vec![
            Cell::text("paper (read off Figure 11)"),
            Cell::number(self.paper_bandwidth_hz),
        ]);
        table.row(vec![
            Cell::text("ours (this filter)"),
            bandwidth(self.bandwidth_hz),
        ]);
        table
    }
}

impl fmt::Display for Figure11 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "Figure 11 — response of the virtual gyro to a rate common to all gyros"
        )?;
        writeln!(f, "filter: {}", self.setup.line())?;
        f.write_str(&self.table().text())?;
        writeln!(f, "DC gain: 1 − {:.1e}", 1.0 - self.dc_gain)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fusion::freq;

    #[test]
    fn figure2_traces_its_steps_and_its_gain_converges() {
        let fig = figure2().unwrap();
        let trace = fig.gain.trace.as_ref().unwrap();
        assert_eq!(trace.time_s.len(), FIGURE2_STEPS);
        // K(t) settles: its last step is within 1 % of the steady gain's ω entry.
        let last = trace.k_omega.last().unwrap()[0];
        let steady = fig.gain.gain[fig.setup.config.gyros][0];
        assert!((last / steady - 1.0).abs() < 0.01, "{last} vs {steady}");
        // P along the common mode grows: the last P_ωω is above the tenth.
        let n = fig.setup.config.gyros;
        assert!(trace.p_diag[FIGURE2_STEPS - 1][n] > trace.p_diag[9][n]);
        let text = fig.to_string();
        assert_eq!(
            text.lines()
                .filter(|l| l.starts_with(char::is_numeric))
                .count(),
            FIGURE2_STEPS / FIGURE2_TEXT_STRIDE
        );
    }

    #[test]
    fn figure11_bandwidth_is_where_the_response_falls_3_db() {
        let fig = figure11().unwrap();
        let model = presets::experiment().validate().unwrap();
        let gain = crate::fusion::filter_for(&model)
            .unwrap()
            .steady_gain_doubling()
            .unwrap();
        let b = fig.bandwidth_hz.unwrap();
        let at = |f_hz: f64| {
            let g = freq::response(&gain, model.period_s(), f_hz).unwrap();
            libm::hypot(g.re, g.im)
        };
        assert!(at(0.99 * b) > libm::sqrt(0.5) && at(1.01 * b) < libm::sqrt(0.5));
        // Within plot-reading of the paper's 40 Hz.
        assert!((b / PAPER_FIGURE11_BANDWIDTH_HZ - 1.0).abs() < 0.1, "{b}");
        assert!(
            fig.to_string().contains(&crate::format::number(b, 4)),
            "{fig}"
        );
    }
}
