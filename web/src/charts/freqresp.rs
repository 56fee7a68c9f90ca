//! Frequency response of the fusion filter, from a common input rate to the virtual gyro's
//! output (paper, Figure 11): magnitude in dB against log frequency with the −3 dB line and
//! the bandwidth marked, and optionally the phase in degrees in a second panel below.

use gyroarray::format;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::axis::{Axis, Bounds, Scale};
use super::frame::{self, LegendEntry, Panel};
use super::style::{self, LineLook, Role};
use super::{check_same_len, ChartError};
use serde::{Deserialize, Serialize};

/// One filter's response.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Response {
    /// Legend text (empty: no legend entry).
    pub label: String,
    /// Which filter, which fixes its colour and line.
    pub role: Role,
    /// Frequencies in Hz.
    pub freq_hz: Vec<f64>,
    /// |G(e^{j2πfT})| in dB at each frequency.
    pub magnitude_db: Vec<f64>,
    /// arg G in degrees at each frequency; any curve with a phase adds the phase panel.
    #[serde(default)]
    pub phase_deg: Option<Vec<f64>>,
    /// The −3 dB bandwidth in Hz, marked with a vertical line and "−3 dB at … Hz".
    #[serde(default)]
    pub bandwidth_hz: Option<f64>,
}

/// Everything the frequency-response chart shows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FreqRespChart {
    /// Title above the plot (empty: none).
    pub title: String,
    /// The responses, drawn in this order.
    pub curves: Vec<Response>,
    /// The figure's caption, for the page's figcaption (empty: the page keeps its own).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub caption: String,
}

const REFERENCE_LOOK: LineLook = LineLook {
    color: RGBColor(0x55, 0x55, 0x55),
    width: 1,
    dashed: true,
};

/// The phase axis spans at least 0 to minus this (°).
const MIN_PHASE_SPAN_DEG: f64 = 10.0;

/// Share of the height given to the magnitude panel when a phase panel is drawn.
const MAGNITUDE_SHARE: f64 = 0.6;

/// Draws the frequency response (magnitude, and phase below it when any curve has one).
///
/// Points with a non-positive or non-finite frequency, or a non-finite magnitude or phase,
/// are skipped (a line breaks there); a bandwidth that is not positive and finite, or lies
/// outside the frequency range, is not marked. With no drawable point the frame and
/// "no data" are drawn.
///
/// # Errors
/// [`ChartError::InvalidInput`] if a curve's `freq_hz`, `magnitude_db` and `phase_deg` differ
/// in length; [`ChartError::Backend`] if drawing fails.
pub fn draw_freqresp<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &FreqRespChart,
) -> Result<(), ChartError> {
    for c in &chart.curves {
        check_same_len(
            "frequency response",
            &c.label,
            c.freq_hz.len(),
            c.magnitude_db.len(),
        )?;
        if let Some(p) = &c.phase_deg {
            check_same_len("phase response", &c.label, c.freq_hz.len(), p.len())?;
        }
    }
    let order = frame::draw_order(&chart.curves, |c| c.role);
    let mut xb = Bounds::new(Scale::Log);
    let (mut mb, mut pb) = (Bounds::new(Scale::Linear), Bounds::new(Scale::Linear));
    let mut legend = Vec::new();
    for &i in &order {
        let c = &chart.curves[i];
        let mut any = false;
        for (k, (&f, &m)) in c.freq_hz.iter().zip(&c.magnitude_db).enumerate() {
            if Scale::Log.accepts(f) && m.is_finite() {
                any = true;
                xb.add(f);
                mb.add(m);
            }
            if let Some(p) = &c.phase_deg {
                if Scale::Log.accepts(f) {
                    pb.add(p[k]);
                }
            }
        }
        if any && !c.label.is_empty() {
            legend.push(LegendEntry::new(&c.label, style::look(c.role)));
        }
    }
    let empty = xb.get().is_none();
    mb.add(-3.0);
    let x = Axis::fit(&xb, 10);
    let magnitude = Axis::fit(&mb, 6);
    let with_phase = chart.curves.iter().any(|c| c.phase_deg.is_some());
    let (top, bottom) = if with_phase {
        let h = (f64::from(area.dim_in_pixel().1) * MAGNITUDE_SHARE).round() as u32;
        let (a, b) = area.split_vertically(h);
        (a, Some(b))
    } else {
        (area.clone(), None)
    };
    // The phase axis spans at least 0 to −MIN_PHASE_SPAN_DEG: a lag of 10⁻⁴ ° is drawn as the
    // flat line it is, not blown up on an axis of 10⁻⁴ ° ticks.
    if pb.get().is_some() {
        pb.add(0.0);
        pb.add(-MIN_PHASE_SPAN_DEG);
    }
    let phase = Axis::fit(&pb, 4);
    let y_label_px = frame::y_label_area_px(&magnitude).max(frame::y_label_area_px(&phase));
    let top_panel = Panel {
        title: chart.title.clone(),
        title_px: style::TITLE_PX,
        legend,
        x: x.clone(),
        y: magnitude,
        x_desc: if with_phase {
            String::new()
        } else {
            "frequency (Hz)".into()
        },
        y_desc: "magnitude (dB)".into(),
        empty,
        y_label_px: Some(y_label_px),
    };
    frame::draw_panel(&top, top_panel, |ctx| {
        let (x, y) = frame::axes(ctx);
        for &i in &order {
            let c = &chart.curves[i];
            let pts = c
                .freq_hz
                .iter()
                .copied()
                .zip(c.magnitude_db.iter().copied());
            for run in frame::runs(pts, &x, &y) {
                frame::draw_run(ctx, &run, style::look(c.role))?;
            }
        }
        frame::draw_run(ctx, &[(x.lo(), -3.0), (x.hi(), -3.0)], REFERENCE_LOOK)?;
        let left_top = Pos::new(HPos::Left, VPos::Bottom);
        frame::draw_note(
            ctx,
            "−3 dB",
            (x.lo(), -3.0),
            (6, -3),
            left_top,
            REFERENCE_LOOK.color,
        )?;
        let marked = order
            .iter()
            .filter_map(|&i| Some((chart.curves[i].bandwidth_hz?, chart.curves[i].role)))
            .filter(|(bw, _)| x.shows(*bw));
        for (k, (bw, role)) in marked.enumerate() {
            let look = LineLook {
                width: 1,
                dashed: true,
                ..style::look(role)
            };
            frame::draw_run(ctx, &[(bw, y.lo()), (bw, y.hi())], look)?;
            let (dx, h) = if x.fraction(bw) > 0.7 {
                (-8, HPos::Right)
            } else {
                (6, HPos::Left)
            };
            let text = format!("−3 dB at {} Hz", format::sig(bw, 3));
            let dy = 8 + 18 * k as i32;
            frame::draw_note(
                ctx,
                &text,
                (bw, -3.0),
                (dx, dy),
                Pos::new(h, VPos::Top),
                look.color,
            )?;
        }
        Ok(())
    })?;
    let Some(bottom) = bottom else { return Ok(()) };
    let phase_panel = Panel {
        title: String::new(),
        title_px: style::TITLE_PX,
        legend: Vec::new(),
        x,
        y: phase,
        x_desc: "frequency (Hz)".into(),
        y_desc: "phase (°)".into(),
        empty: pb.get().is_none(),
        y_label_px: Some(y_label_px),
    };
    frame::draw_panel(&bottom, phase_panel, |ctx| {
        let (x, y) = frame::axes(ctx);
        for &i in &order {
            let c = &chart.curves[i];
            let Some(p) = &c.phase_deg else { continue };
            let pts = c.freq_hz.iter().copied().zip(p.iter().copied());
            for run in frame::runs(pts, &x, &y) {
                frame::draw_run(ctx, &run, style::look(c.role))?;
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::testutil::{
        assert_texts, count, count_long, render, render_ok, texts, write_preview,
    };

    /// First-order low-pass at `fc`: magnitude in dB and phase in degrees.
    fn low_pass(fc: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
        let f: Vec<f64> = (0..300)
            .map(|k| 0.1 * 10f64.powf(f64::from(k) / 100.0))
            .collect();
        let mag = f
            .iter()
            .map(|f| -10.0 * (1.0 + (f / fc).powi(2)).log10())
            .collect();
        let ph = f.iter().map(|f| -(f / fc).atan().to_degrees()).collect();
        (f, mag, ph)
    }

    fn response(role: Role, f: &[f64], mag: &[f64], phase: Option<&[f64]>) -> Response {
        Response {
            label: "virtual gyro (Kalman)".into(),
            role,
            freq_hz: f.to_vec(),
            magnitude_db: mag.to_vec(),
            phase_deg: phase.map(<[f64]>::to_vec),
            bandwidth_hz: None,
        }
    }

    fn chart(title: &str, curves: Vec<Response>) -> FreqRespChart {
        FreqRespChart {
            title: title.into(),
            curves,
            caption: String::new(),
        }
    }

    /// A response with almost no phase lag (the paper's default Figure 11 has about 10⁻⁴ °)
    /// gets a phase axis whose ticks span degrees, with 0 and −10 ° among them.
    #[test]
    fn a_tiny_phase_lag_is_drawn_on_an_axis_of_degrees() {
        let f: Vec<f64> = (0..50).map(|k| 0.1 * 1.2f64.powi(k)).collect();
        let mag = vec![-0.001; f.len()];
        let ph: Vec<f64> = f.iter().map(|x| -1e-4 * x / 100.0).collect();
        let curves = vec![response(Role::Kalman, &f, &mag, Some(&ph))];
        let svg = render_ok(|a| draw_freqresp(a, &chart("Frequency response", curves)));
        let t = texts(&svg);
        assert!(t.iter().any(|s| s == "0"), "{t:?}");
        assert!(t.iter().any(|s| s == "−10" || s == "-10"), "{t:?}");
        assert!(
            !t.iter().any(|s| s.contains("e-") || s.contains("0.0001")),
            "{t:?}"
        );
    }

    #[test]
    fn draws_magnitude_phase_and_bandwidth() {
        let (f, mag, ph) = low_pass(40.2);
        let curves = vec![Response {
            bandwidth_hz: Some(40.2),
            ..response(Role::Kalman, &f, &mag, Some(&ph))
        }];
        let svg = render_ok(|a| draw_freqresp(a, &chart("Frequency response", curves)));
        write_preview("freqresp", &svg);
        assert_texts(
            &svg,
            &[
                "Frequency response",
                "frequency (Hz)",
                "magnitude (dB)",
                "phase (°)",
                "−3 dB at 40.2 Hz",
                "−3 dB",
                "virtual gyro (Kalman)",
            ],
        );
        assert_eq!(
            count_long(&svg, style::KALMAN_COLOR, 3),
            2,
            "magnitude and phase"
        );
        assert!(
            count(&svg, "polyline", style::KALMAN_COLOR) > 4,
            "dashed bandwidth line"
        );
    }

    #[test]
    fn magnitude_only_and_edge_cases() {
        let (f, mag, _) = low_pass(5.0);
        let curve = Response {
            label: String::new(),
            bandwidth_hz: Some(-1.0),
            ..response(Role::Series(0), &f, &mag, None)
        };
        let svg = render_ok(|a| draw_freqresp(a, &chart("", vec![curve.clone()])));
        assert_texts(&svg, &["frequency (Hz)", "magnitude (dB)"]);
        assert!(!svg.contains("phase (°)"));
        assert_eq!(count(&svg, "polyline", style::SERIES_COLORS[0]), 1);
        assert_texts(
            &render_ok(|a| draw_freqresp(a, &chart("", Vec::new()))),
            &["no data"],
        );
        let flat = Response {
            freq_hz: vec![1.0; 3],
            magnitude_db: vec![0.0; 3],
            phase_deg: Some(vec![f64::NAN; 3]),
            ..curve
        };
        render_ok(|a| draw_freqresp(a, &chart("", vec![flat.clone()])));
        let bad = Response {
            phase_deg: Some(vec![0.0; 2]),
            ..flat
        };
        let err = render((900, 420), |a| draw_freqresp(a, &chart("", vec![bad])));
        assert!(matches!(err, Err(ChartError::InvalidInput(_))));
    }
}
