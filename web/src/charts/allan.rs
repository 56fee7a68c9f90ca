//! Log–log Allan deviation curves (paper, Figures 9 and 13), with optional confidence bands,
//! and slope guide lines (−½ for angle random walk, +½ for rate random walk).

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{Axis, Bounds, Scale};
use super::frame::{self, Chart, LegendEntry, Panel};
use super::style::{self, LineLook, Role};
use super::{check_same_len, ChartError};
use serde::{Deserialize, Serialize};

/// One Allan deviation curve.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AllanCurve {
    /// Legend text (empty: no legend entry).
    pub label: String,
    /// What the curve is, which fixes its colour and line.
    pub role: Role,
    /// Cluster times τ in seconds.
    pub tau_s: Vec<f64>,
    /// Allan deviation at each τ, in the chart's unit.
    pub adev: Vec<f64>,
    /// Lower confidence limit at each τ (empty: no band), drawn with `hi` as a translucent
    /// area.
    #[serde(default)]
    pub lo: Vec<f64>,
    /// Upper confidence limit at each τ.
    #[serde(default)]
    pub hi: Vec<f64>,
    /// Number of terms in each τ's sum (for exports; the chart does not draw it).
    #[serde(default)]
    pub n: Vec<usize>,
}

impl AllanCurve {
    /// The confidence band (lower, upper), if the curve has one.
    fn band(&self) -> Option<(&[f64], &[f64])> {
        (!self.lo.is_empty()).then_some((&self.lo, &self.hi))
    }
}

/// A straight guide line of log–log slope `slope` through (`tau_s`, `value`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Guide {
    /// Log–log slope (−½ for ARW, +½ for RRW).
    pub slope: f64,
    /// τ of the point the line goes through, s.
    pub tau_s: f64,
    /// Deviation there, in the chart's unit.
    pub value: f64,
    /// Text written at that point.
    pub label: String,
}

impl Guide {
    /// The −½ slope of angle random walk through (τ, σ), e.g. the ARW read-out at τ = 1 s.
    pub fn arw(tau_s: f64, value: f64) -> Self {
        Guide {
            slope: -0.5,
            tau_s,
            value,
            label: "−½ ARW".into(),
        }
    }

    /// The +½ slope of rate random walk through (τ, σ), e.g. the RRW read-out at τ = 3 s.
    pub fn rrw(tau_s: f64, value: f64) -> Self {
        Guide {
            slope: 0.5,
            tau_s,
            value,
            label: "+½ RRW".into(),
        }
    }
}

/// Everything the Allan chart shows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AllanChart {
    /// Title above the plot (empty: none).
    pub title: String,
    /// Unit of the deviations, shown in the y label, e.g. "°/h".
    pub unit: String,
    /// The curves, drawn in this order.
    pub curves: Vec<AllanCurve>,
    /// Slope guide lines.
    #[serde(default)]
    pub guides: Vec<Guide>,
}

const GUIDE_LOOK: LineLook = LineLook {
    color: RGBColor(0x55, 0x55, 0x55),
    width: 1,
    dashed: true,
};

/// Draws the Allan deviation chart.
///
/// Points with τ ≤ 0, σ ≤ 0 or non-finite values are skipped (a line breaks there); a band
/// is drawn where τ, lo and hi are all valid. Guides with non-positive or non-finite
/// coordinates are skipped. With no drawable curve point the frame and "no data" are drawn
/// (guides alone do not count as data).
///
/// # Errors
/// [`ChartError::InvalidInput`] if a curve's `tau_s`, `adev` and (with a band) `lo` and `hi`
/// differ in length; [`ChartError::Backend`] if drawing fails.
pub fn draw_allan<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &AllanChart,
) -> Result<(), ChartError> {
    for c in &chart.curves {
        check_same_len("Allan curve", &c.label, c.tau_s.len(), c.adev.len())?;
        if let Some((lo, hi)) = c.band() {
            check_same_len("Allan band (lo)", &c.label, c.tau_s.len(), lo.len())?;
            check_same_len("Allan band (hi)", &c.label, c.tau_s.len(), hi.len())?;
        }
    }
    let order = frame::draw_order(&chart.curves, |c| c.role);
    let (mut xb, mut yb) = (Bounds::new(Scale::Log), Bounds::new(Scale::Log));
    let mut legend = Vec::new();
    for &i in &order {
        let c = &chart.curves[i];
        let mut any = false;
        for (k, (&t, &s)) in c.tau_s.iter().zip(&c.adev).enumerate() {
            if Scale::Log.accepts(t) && Scale::Log.accepts(s) {
                any = true;
                xb.add(t);
                yb.add(s);
            }
            if let Some((lo, hi)) = c.band() {
                if Scale::Log.accepts(t) {
                    yb.add(lo[k]);
                    yb.add(hi[k]);
                }
            }
        }
        if any && !c.label.is_empty() {
            legend.push(LegendEntry::new(&c.label, style::look(c.role)));
        }
    }
    let empty = xb.get().is_none();
    for g in &chart.guides {
        if Scale::Log.accepts(g.tau_s) && Scale::Log.accepts(g.value) {
            xb.add(g.tau_s);
            yb.add(g.value);
        }
    }
    let panel = Panel {
        title: chart.title.clone(),
        title_px: style::TITLE_PX,
        legend,
        x: Axis::fit(&xb, 10),
        y: Axis::fit(&yb, 7),
        x_desc: "τ (s)".into(),
        y_desc: format!("Allan deviation ({})", chart.unit),
        empty,
        y_label_px: None,
    };
    frame::draw_panel(area, panel, |ctx| {
        for &i in &order {
            draw_band(ctx, &chart.curves[i])?;
        }
        for &i in &order {
            let c = &chart.curves[i];
            let (x, y) = frame::axes(ctx);
            let pts = c.tau_s.iter().copied().zip(c.adev.iter().copied());
            for run in &frame::runs(pts, &x, &y) {
                frame::draw_run(ctx, run, style::look(c.role))?;
            }
        }
        for g in &chart.guides {
            draw_guide(ctx, g)?;
        }
        Ok(())
    })
}

/// The band as translucent polygons, one per run of valid points.
fn draw_band<DB: DrawingBackend>(
    ctx: &mut Chart<'_, DB>,
    c: &AllanCurve,
) -> Result<(), ChartError> {
    let Some((lo, hi)) = c.band() else {
        return Ok(());
    };
    let valid = |k: usize| {
        Scale::Log.accepts(c.tau_s[k]) && Scale::Log.accepts(lo[k]) && Scale::Log.accepts(hi[k])
    };
    let fill = style::look(c.role).color.mix(style::BAND_OPACITY).filled();
    let mut k = 0;
    while k < c.tau_s.len() {
        if !valid(k) {
            k += 1;
            continue;
        }
        let start = k;
        while k < c.tau_s.len() && valid(k) {
            k += 1;
        }
        let upper = (start..k).map(|j| (c.tau_s[j], hi[j]));
        let lower = (start..k).rev().map(|j| (c.tau_s[j], lo[j]));
        let outline: Vec<(f64, f64)> = upper.chain(lower).collect();
        ctx.draw_series(std::iter::once(Polygon::new(outline, fill)))?;
    }
    Ok(())
}

fn draw_guide<DB: DrawingBackend>(ctx: &mut Chart<'_, DB>, g: &Guide) -> Result<(), ChartError> {
    if !(Scale::Log.accepts(g.tau_s) && Scale::Log.accepts(g.value) && g.slope.is_finite()) {
        return Ok(());
    }
    let (x, y) = frame::axes(ctx);
    let at = |t: f64| (t, g.value * (t / g.tau_s).powf(g.slope));
    let Some((a, b)) = frame::clip_line(&x, &y, at(x.lo()), at(x.hi())) else {
        return Ok(());
    };
    frame::draw_run(ctx, &[a, b], GUIDE_LOOK)?;
    let (offset, h) = if g.slope < 0.0 {
        ((8, -6), HPos::Left)
    } else {
        ((-8, -6), HPos::Right)
    };
    frame::draw_note(
        ctx,
        &g.label,
        (g.tau_s, g.value),
        offset,
        Pos::new(h, VPos::Bottom),
        GUIDE_LOOK.color,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::testutil::{assert_texts, count, render, render_ok, write_preview};

    /// ARW + RRW model curve σ(τ) = √(N²/τ + K²τ/3) in °/h, with ±20 % / ±25 % limits.
    fn model(n: f64, k: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>, Vec<f64>) {
        let tau: Vec<f64> = (0..40)
            .map(|i| 0.1 * 10f64.powf(f64::from(i) / 10.0))
            .collect();
        let adev: Vec<f64> = tau
            .iter()
            .map(|t| (n * n / t + k * k * t / 3.0).sqrt())
            .collect();
        let lo = adev.iter().map(|s| s * 0.8).collect();
        let hi = adev.iter().map(|s| s * 1.25).collect();
        (tau, adev, lo, hi)
    }

    fn curve(label: &str, role: Role, tau_s: &[f64], adev: &[f64]) -> AllanCurve {
        AllanCurve {
            label: label.into(),
            role,
            tau_s: tau_s.to_vec(),
            adev: adev.to_vec(),
            lo: Vec::new(),
            hi: Vec::new(),
            n: Vec::new(),
        }
    }

    #[test]
    fn draws_curves_bands_guides_and_labels() {
        let (tau, g, glo, ghi) = model(100.0, 20.0);
        let (_, kf, klo, khi) = model(25.0, 4.0);
        let chart = AllanChart {
            title: "Allan deviation".into(),
            unit: "°/h".into(),
            curves: vec![
                AllanCurve {
                    lo: klo,
                    hi: khi,
                    ..curve("virtual gyro (Kalman)", Role::Kalman, &tau, &kf)
                },
                AllanCurve {
                    lo: glo,
                    hi: ghi,
                    ..curve("gyro 1", Role::Gyro(0), &tau, &g)
                },
                curve("theory", Role::Theory, &tau, &kf),
            ],
            guides: vec![Guide::arw(1.0, 100.0), Guide::rrw(3.0, 20.0)],
        };
        let svg = render_ok(|a| draw_allan(a, &chart));
        write_preview("allan", &svg);
        assert_texts(
            &svg,
            &[
                "Allan deviation",
                "τ (s)",
                "Allan deviation (°/h)",
                "gyro 1",
                "theory",
                "virtual gyro (Kalman)",
                "−½ ARW",
                "+½ RRW",
                "1",
                "10",
            ],
        );
        assert_eq!(count(&svg, "polyline", style::KALMAN_COLOR), 1);
        assert_eq!(count(&svg, "polyline", style::GYRO_COLORS[0]), 1);
        assert_eq!(count(&svg, "polygon", style::KALMAN_COLOR), 1);
        assert_eq!(count(&svg, "polygon", style::GYRO_COLORS[0]), 1);
        assert!(
            count(&svg, "polyline", style::THEORY_COLOR) > 3,
            "theory is dashed"
        );
        assert!(
            count(&svg, "polyline", GUIDE_LOOK.color) > 4,
            "two dashed guides"
        );
    }

    #[test]
    fn edge_cases() {
        let empty = AllanChart {
            title: String::new(),
            unit: "°/h".into(),
            curves: Vec::new(),
            guides: Vec::new(),
        };
        assert_texts(&render_ok(|a| draw_allan(a, &empty)), &["no data"]);
        let tau = [0.0, -1.0, 1.0, 2.0, f64::NAN, 4.0];
        let s = [1.0, 1.0, 5.0, 0.0, 3.0, 5.0];
        let with = |c: AllanCurve| AllanChart {
            curves: vec![c],
            ..empty.clone()
        };
        let svg = render_ok(|a| draw_allan(a, &with(curve("g", Role::Gyro(2), &tau, &s))));
        // Only (1, 5) and (4, 5) survive, separately: two dots, no polyline.
        assert_eq!(count(&svg, "polyline", style::GYRO_COLORS[2]), 0);
        assert_eq!(count(&svg, "circle", style::GYRO_COLORS[2]), 2);
        let one = curve("g", Role::Gyro(2), &tau[2..3], &s[2..3]);
        render_ok(|a| draw_allan(a, &with(one)));
        let bad = curve("g", Role::Gyro(2), &tau[..3], &s);
        let err = render((900, 420), |a| draw_allan(a, &with(bad)));
        assert!(matches!(err, Err(ChartError::InvalidInput(m)) if m.contains("\"g\"")));
        let short_band = AllanCurve {
            lo: s[..5].to_vec(),
            hi: s.to_vec(),
            ..curve("b", Role::Gyro(2), &tau, &s)
        };
        let err = render((900, 420), |a| draw_allan(a, &with(short_band)));
        assert!(matches!(err, Err(ChartError::InvalidInput(m)) if m.contains("band (lo)")));
        let guides = vec![Guide::arw(-1.0, 3.0), Guide::rrw(1.0, f64::NAN)];
        render_ok(|a| {
            draw_allan(
                a,
                &AllanChart {
                    guides,
                    ..empty.clone()
                },
            )
        });
    }
}
