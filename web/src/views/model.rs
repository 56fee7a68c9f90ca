//! The identified model of every analysed channel, drawn over its data: the fitted model's
//! Allan deviation with its one-standard-error band over the data's curve and its 68 % band,
//! the residuals in standard errors with the ±2 lines, a caption with the fit's verdict in
//! identify's words ([`ChannelSummary::fit_statement`]), and the numbers as a table; and what
//! the record resolves in the planner's terms ([`resolution`]).

use gyroarray::analysis::plan::resolution::resolution;
use gyroarray::analysis::run::RunAnalysis;
use gyroarray::analysis::summary::ChannelSummary;
use gyroarray::format;
use gyroarray::units;
use serde::Serialize;

use super::figures::{allan_curve, deg_h};
use crate::charts::allan::{AllanChart, AllanCurve};
use crate::charts::residuals::ResidualChart;
use crate::charts::{ChartSpec, Role};
use gyroarray::format::{Cell, Table};

/// One channel's fit.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelFit {
    /// The channel's name.
    pub name: String,
    /// Data and model Allan deviation, °/h, each with its band.
    pub fit: ChartSpec,
    /// Residuals in standard errors against τ.
    pub residuals: ChartSpec,
    /// The fit's range and verdict in words.
    pub caption: String,
    /// τ, the data's and the model's deviation, the model's band and the residual at each
    /// fitted τ.
    pub table: Table,
}

/// Every channel's fit and what the record resolves.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelView {
    /// One per channel, in the record's order.
    pub fits: Vec<ModelFit>,
    /// The first channel's name, whose terms `resolution` describes.
    pub resolution_of: String,
    /// ARW, bias instability and RRW of the first channel: resolved or not, and the log
    /// length the planner gives for ±10 % (the core's words).
    pub resolution: Vec<String>,
}

fn fit_of(i: usize, name: &str, s: &ChannelSummary) -> ModelFit {
    let (data, model) = (&s.allan, &s.noise.model);
    let role = Role::Gyro(i);
    let fit = ChartSpec::Allan(AllanChart {
        title: format!("{name}: data and fitted model"),
        unit: "°/h".into(),
        curves: vec![
            allan_curve(
                format!("{name} (68 % band)"),
                role,
                data,
                units::bias_from_internal(1.0),
                true,
            ),
            AllanCurve {
                label: "fitted model (±1 standard error)".into(),
                role: Role::Theory,
                tau_s: model.tau_s.clone(),
                adev: deg_h(&model.adev),
                lo: deg_h(&model.lo),
                hi: deg_h(&model.hi),
                n: Vec::new(),
            },
        ],
        guides: Vec::new(),
    });
    let residuals = ChartSpec::Residuals(ResidualChart {
        title: format!("{name}: residuals"),
        label: name.to_string(),
        role,
        tau_s: model.tau_s.clone(),
        residual_sigma: model.residual_sigma.clone(),
    });
    let mut caption = format!("{name}: {}.", s.fit_statement());
    // The verdict says where a range is chosen; the field's own words, where one fits.
    if let (false, Some(t)) = (s.noise.fit_summary.adequate, s.noise.suggested_tau_min_s) {
        caption.push_str(&format!(
            " For a loaded log, section 2's field “fit the noise terms from τ” takes that range: {} s.",
            format::sig(t, 3)
        ));
    }
    let mut table = Table::new(&[
        "τ (s)",
        "Allan deviation (°/h)",
        "model (°/h)",
        "model −1 se (°/h)",
        "model +1 se (°/h)",
        "residual (standard errors)",
    ])
    .captioned(format!("{name}: the fitted model at each τ of the fit"));
    let at = |t: f64| data.tau_s.iter().position(|&d| d == t);
    for (k, &t) in model.tau_s.iter().enumerate() {
        let h = units::bias_from_internal;
        table.row(vec![
            Cell::number(t),
            at(t).map_or_else(Cell::missing, |j| Cell::number(h(data.adev[j]))),
            Cell::number(h(model.adev[k])),
            Cell::number(h(model.lo[k])),
            Cell::number(h(model.hi[k])),
            Cell::number(model.residual_sigma[k]),
        ]);
    }
    ModelFit {
        name: name.to_string(),
        fit,
        residuals,
        caption,
        table,
    }
}

/// The model view of `run`.
pub fn model_view(run: &RunAnalysis) -> ModelView {
    let fits = run
        .channels
        .iter()
        .enumerate()
        .map(|(i, c)| fit_of(i, &c.name, &c.output.summary))
        .collect();
    let first = run.channels.first();
    ModelView {
        fits,
        resolution_of: first.map_or_else(String::new, |c| c.name.clone()),
        resolution: first
            .map(|c| resolution(&c.output.summary, run.record.sample_rate_hz))
            .unwrap_or_default()
            .into_iter()
            .map(|r| r.text)
            .collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gyroarray::analysis::run::{analyse, ModelChoice};

    #[test]
    fn each_channel_gets_its_model_over_its_data_and_the_verdict() {
        let mut c = gyroarray::model::presets::table1(-0.1);
        c.gyros = 2;
        c.duration_s = 1200.0;
        let model = c.validate().unwrap();
        let rec = gyroarray::sim::simulate(&model);
        let run = analyse(&rec, ModelChoice::Simulated(&model)).unwrap();
        let v = model_view(&run);
        assert_eq!(v.fits.len(), 2);
        for (f, ch) in v.fits.iter().zip(&run.channels) {
            let m = &ch.output.summary.noise.model;
            let ChartSpec::Allan(AllanChart { curves, .. }) = &f.fit else {
                panic!("an Allan chart")
            };
            assert_eq!(curves[1].tau_s, m.tau_s);
            assert_eq!(curves[1].adev, deg_h(&m.adev));
            assert_eq!(
                (&curves[1].lo, &curves[1].hi),
                (&deg_h(&m.lo), &deg_h(&m.hi))
            );
            let ChartSpec::Residuals(ResidualChart { residual_sigma, .. }) = &f.residuals else {
                panic!("a residual chart")
            };
            assert_eq!(residual_sigma, &m.residual_sigma);
            assert!(f.caption.contains(&ch.output.summary.noise.verdict()));
            assert_eq!(f.table.rows.len(), m.tau_s.len());
        }
        assert_eq!(v.resolution.len(), 3);
        assert!(
            v.resolution[0].starts_with("ARW: resolved"),
            "{:?}",
            v.resolution
        );
    }
}
