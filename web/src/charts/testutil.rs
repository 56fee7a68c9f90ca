//! Test helpers: render a chart to an SVG string and look inside it.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::RGBColor;
use plotters_svg::SVGBackend;

use super::style::{self, look};
use super::{ChartError, ChartSpec};

/// Canvas size of the page's charts.
pub(crate) const SIZE: (u32, u32) = (900, 420);

/// Renders `draw` on an SVG canvas of `size` and returns the SVG text.
pub(crate) fn render<F, T>(size: (u32, u32), draw: F) -> Result<String, ChartError>
where
    F: FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<T, ChartError>,
{
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        root.fill(&WHITE)?;
        draw(&root)?;
        root.present()?;
    }
    Ok(svg)
}

/// Renders and unwraps, for charts that must succeed.
pub(crate) fn render_ok<F, T>(draw: F) -> String
where
    F: FnOnce(&DrawingArea<SVGBackend<'_>, Shift>) -> Result<T, ChartError>,
{
    render(SIZE, draw).expect("chart renders")
}

/// The text content of every `<text>` element, unescaped.
pub(crate) fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|chunk| {
            let start = chunk.find('>')? + 1;
            let end = chunk.find("</text>")?;
            Some(
                chunk[start..end]
                    .trim()
                    .replace("&lt;", "<")
                    .replace("&gt;", ">")
                    .replace("&quot;", "\"")
                    .replace("&apos;", "'")
                    .replace("&amp;", "&"),
            )
        })
        .collect()
}

/// Asserts that every string in `wanted` is the text of some `<text>` element.
pub(crate) fn assert_texts(svg: &str, wanted: &[&str]) {
    let found = texts(svg);
    for w in wanted {
        assert!(
            found.iter().any(|t| t == w),
            "text {w:?} not drawn; texts are {found:?}"
        );
    }
}

/// Number of `<tag` elements whose stroke (or fill, for filled shapes) is `color`.
pub(crate) fn count(svg: &str, tag: &str, color: RGBColor) -> usize {
    let hex = format!("\"#{:02X}{:02X}{:02X}\"", color.0, color.1, color.2);
    svg.split('<')
        .filter(|el| el.starts_with(tag) && el[tag.len()..].starts_with(' '))
        .filter(|el| el.contains(&format!("stroke={hex}")) || el.contains(&format!("fill={hex}")))
        .count()
}

/// Number of polylines of `color` with at least `min_points` points (tells curves from the
/// two-point dashes of straight dashed lines).
pub(crate) fn count_long(svg: &str, color: RGBColor, min_points: usize) -> usize {
    let hex = format!("stroke=\"#{:02X}{:02X}{:02X}\"", color.0, color.1, color.2);
    svg.split("<polyline ")
        .skip(1)
        .filter(|el| el.contains(&hex))
        .filter(|el| {
            let points = el.split("points=\"").nth(1).unwrap_or("");
            let points = points.split('"').next().unwrap_or("");
            points.split_whitespace().count() >= min_points
        })
        .count()
}

/// Asserts that `spec` draws its data, not only its frame: drawn with its legend texts
/// blanked (so no legend swatch is drawn), each curve leaves a mark in its role's colour, a
/// heatmap outlines every cell, and nothing says "no data".
pub(crate) fn assert_draws_data(spec: &ChartSpec, what: &str) {
    let mut spec = spec.clone();
    let mut roles = Vec::new();
    if let ChartSpec::Xy(c) = &mut spec {
        for curve in c.panels.iter_mut().flat_map(|p| &mut p.curves) {
            curve.label.clear();
            roles.push(curve.role);
        }
    }
    let svg = render(SIZE, |a| super::render(a, &spec)).expect(what);
    assert!(
        !texts(&svg).iter().any(|t| t == "no data"),
        "{what}: no data"
    );
    if let ChartSpec::Heatmap(h) = &spec {
        let cells = count(&svg, "rect", style::GRID_BOLD);
        assert_eq!(cells, h.n * h.n, "{what}: cells drawn");
    }
    for role in roles {
        let color = look(role).color;
        let marks: usize = ["polyline", "polygon", "circle"]
            .iter()
            .map(|tag| count(&svg, tag, color))
            .sum();
        assert!(marks > 0, "{what}: nothing drawn for {role:?}");
    }
}

/// When `CHART_PREVIEW_DIR` is set, writes the chart to `$CHART_PREVIEW_DIR/NAME.svg`, with
/// font sizes scaled back to what the canvas backend draws (plotters' SVG backend divides
/// them by 1.24), for a person to look at.
pub(crate) fn write_preview(name: &str, svg: &str) {
    let Some(dir) = std::env::var_os("CHART_PREVIEW_DIR") else {
        return;
    };
    let dir = std::path::PathBuf::from(dir);
    if std::fs::create_dir_all(&dir).is_err() {
        return;
    }
    let scaled = scale_font_sizes(svg, 1.24);
    let _ = std::fs::write(dir.join(format!("{name}.svg")), scaled);
}

fn scale_font_sizes(svg: &str, factor: f64) -> String {
    let key = "font-size=\"";
    let mut out = String::with_capacity(svg.len());
    let mut rest = svg;
    while let Some(i) = rest.find(key) {
        let (head, tail) = rest.split_at(i + key.len());
        out.push_str(head);
        let end = tail.find('"').unwrap_or(0);
        match tail[..end].parse::<f64>() {
            Ok(v) => out.push_str(&format!("{:.1}", v * factor)),
            Err(_) => out.push_str(&tail[..end]),
        }
        rest = &tail[end..];
    }
    out.push_str(rest);
    out
}

/// A deterministic gyro-like record: white noise of std `white` plus a random walk with
/// step std `walk` (xorshift64 and a 12-uniform sum for the normal draws).
pub(crate) fn gyro_like(n: usize, seed: u64, white: f64, walk: f64) -> Vec<f64> {
    let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
    let mut normal = move || {
        let mut sum = 0.0;
        for _ in 0..12 {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            sum += (s >> 11) as f64 / (1u64 << 53) as f64;
        }
        sum - 6.0
    };
    let mut bias = 0.0;
    (0..n)
        .map(|_| {
            bias += walk * normal();
            bias + white * normal()
        })
        .collect()
}
