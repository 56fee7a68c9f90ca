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

use super::figures::{allan_chart, allan_curve, deg_h, tau_axis};
use crate::charts::xy::{AxisKind, AxisSpec, Curve, Dots, Line, Mark, XyChart};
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
    let data_curve = allan_curve(
        format!("{name} (68 % band)"),
        role,
        data,
        units::bias_from_internal(1.0),
        true,
    );
    let model_curve = Curve {
        lo: deg_h(&model.lo),
        hi: deg_h(&model.hi),
        ..Curve::new(
            "fitted model (±1 standard error)",
            Role::Theory,
            model.tau_s.clone(),
            deg_h(&model.adev),
        )
    };
    let title = format!("{name}: data and fitted model");
    let fit = allan_chart(&title, "°/h", vec![data_curve, model_curve], Vec::new());
    let residuals = residual_chart(name, role, &model.tau_s, &model.residual_sigma);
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

/// Where most residuals of a model that fits lie: within ± this many standard errors.
const BAND_SIGMA: f64 = 2.0;

/// A fit's residuals in standard errors against τ, as dots on a thin line, with a solid line
/// at 0 and dashed ones at ±[`BAND_SIGMA`]; the axis spans at least ±3, so they stay in view.
fn residual_chart(name: &str, role: Role, tau_s: &[f64], sigma: &[f64]) -> ChartSpec {
    let curve = Curve {
        dots: Dots::OnThinLine,
        ..Curve::new(name, role, tau_s.to_vec(), sigma.to_vec())
    };
    // Labelled at the right end.
    let level = |y, label| Mark::new(Line::Slope(0.0), f64::MAX, y, label, Role::Guide);
    let marks = vec![
        Mark {
            solid: true,
            ..level(0.0, "")
        },
        level(BAND_SIGMA, "+2"),
        level(-BAND_SIGMA, "−2"),
    ];
    let y = AxisSpec::new(
        AxisKind::Linear,
        "residual (standard errors)",
        "residual_sigma",
    )
    .including(&[-(BAND_SIGMA + 1.0), BAND_SIGMA + 1.0]);
    let title = format!("{name}: residuals");
    ChartSpec::Xy(XyChart::single(&title, tau_axis(), y, vec![curve], marks))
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
            let ChartSpec::Xy(XyChart { panels, .. }) = &f.fit else {
                panic!("an Allan chart")
            };
            let curves = &panels[0].curves;
            assert_eq!(
                curves[1].x,
                crate::charts::xy::Abscissa::Values(m.tau_s.clone())
            );
            assert_eq!(curves[1].y, deg_h(&m.adev));
            assert_eq!(
                (&curves[1].lo, &curves[1].hi),
                (&deg_h(&m.lo), &deg_h(&m.hi))
            );
            let ChartSpec::Xy(XyChart { panels, .. }) = &f.residuals else {
                panic!("a residual chart")
            };
            assert_eq!(panels[0].curves[0].y, m.residual_sigma);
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
