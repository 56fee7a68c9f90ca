use super::*;
use crate::charts::testutil::{
    assert_texts, count, count_long, gyro_like, render, render_ok, texts, write_preview,
};
use crate::charts::ChartError;

fn log(label: &str) -> AxisSpec {
    AxisSpec::new(AxisKind::Log, label, "v")
}

fn lin(label: &str) -> AxisSpec {
    AxisSpec::new(AxisKind::Linear, label, "v")
}

/// ARW + RRW model curve σ(τ) = √(N²/τ + K²τ/3) in °/h, with ±20 % / ±25 % limits.
fn model(label: &str, role: Role, n: f64, k: f64, band: bool) -> Curve {
    let tau: Vec<f64> = (0..40)
        .map(|i| 0.1 * 10f64.powf(f64::from(i) / 10.0))
        .collect();
    let adev: Vec<f64> = tau
        .iter()
        .map(|t| (n * n / t + k * k * t / 3.0).sqrt())
        .collect();
    Curve {
        lo: if band {
            adev.iter().map(|s| s * 0.8).collect()
        } else {
            Vec::new()
        },
        hi: if band {
            adev.iter().map(|s| s * 1.25).collect()
        } else {
            Vec::new()
        },
        ..Curve::new(label, role, tau, adev)
    }
}

fn allan(curves: Vec<Curve>, marks: Vec<Mark>) -> XyChart {
    XyChart::single(
        "Allan deviation",
        log("τ (s)"),
        log("Allan deviation (°/h)"),
        curves,
        marks,
    )
}

#[test]
fn draws_curves_bands_guides_and_labels() {
    let chart = allan(
        vec![
            model("virtual gyro (Kalman)", Role::Kalman, 25.0, 4.0, true),
            model("gyro 1", Role::Gyro(0), 100.0, 20.0, true),
            model("theory", Role::Theory, 25.0, 4.0, false),
        ],
        vec![
            Mark::new(Line::Slope(-0.5), 1.0, 100.0, "−½ ARW", Role::Guide),
            Mark::new(Line::Slope(0.5), 3.0, 20.0, "+½ RRW", Role::Guide),
        ],
    );
    let svg = render_ok(|a| draw_xy(a, &chart));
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
        count(&svg, "polyline", style::GUIDE_COLOR) > 4,
        "two dashed guides"
    );
}

#[test]
fn skipped_points_and_bad_input() {
    let empty = allan(Vec::new(), Vec::new());
    assert_texts(&render_ok(|a| draw_xy(a, &empty)), &["no data"]);
    let tau = vec![0.0, -1.0, 1.0, 2.0, f64::NAN, 4.0];
    let s = vec![1.0, 1.0, 5.0, 0.0, 3.0, 5.0];
    let with = |c: Curve| allan(vec![c], Vec::new());
    let g = |tau: &[f64], s: &[f64]| Curve::new("g", Role::Gyro(2), tau.to_vec(), s.to_vec());
    let svg = render_ok(|a| draw_xy(a, &with(g(&tau, &s))));
    // Only (1, 5) and (4, 5) survive, separately: two dots, no polyline.
    assert_eq!(count(&svg, "polyline", style::GYRO_COLORS[2]), 0);
    assert_eq!(count(&svg, "circle", style::GYRO_COLORS[2]), 2);
    render_ok(|a| draw_xy(a, &with(g(&tau[2..3], &s[2..3]))));
    let err = render((900, 420), |a| draw_xy(a, &with(g(&tau[..3], &s))));
    assert!(matches!(err, Err(ChartError::InvalidInput(m)) if m.contains("\"g\"")));
    let short_band = Curve {
        lo: s[..5].to_vec(),
        hi: s.clone(),
        ..g(&tau, &s)
    };
    let err = render((900, 420), |a| draw_xy(a, &with(short_band)));
    assert!(matches!(err, Err(ChartError::InvalidInput(m)) if m.contains("band (lo)")));
    let marks = vec![
        Mark::new(Line::Slope(-0.5), -1.0, 3.0, "a", Role::Guide),
        Mark::new(Line::Slope(0.5), 1.0, f64::NAN, "b", Role::Guide),
        Mark::new(Line::Slope(0.0), 1.0, -1.0, "neg", Role::Theory),
    ];
    let svg = render_ok(|a| draw_xy(a, &allan(Vec::new(), marks)));
    assert_texts(&svg, &["no data"]);
    assert!(
        !texts(&svg).iter().any(|t| t == "neg"),
        "a level a log axis cannot show"
    );
    let bad_step = Curve::steps("t", Role::Gyro(0), 0.0, 0.0, vec![1.0; 5]);
    let chart = XyChart::single("", lin("t"), lin("y"), vec![bad_step], Vec::new());
    let err = render((900, 420), |a| draw_xy(a, &chart));
    assert!(matches!(err, Err(ChartError::InvalidInput(_))));
}

/// A white level plus a 1/f rise: density(f) = w·√(1 + (f_c/f)²), from a DC bin.
fn density(label: &str, role: Role, w: f64, fc: f64) -> Curve {
    let f: Vec<f64> = (0..=500).map(|k| f64::from(k) * 0.2).collect();
    let d = f
        .iter()
        .map(|&f| w * (1.0 + (fc / f).powi(2)).sqrt())
        .collect();
    Curve::new(label, role, f, d)
}

#[test]
fn draws_levels_labelled_at_their_ends() {
    let chart = XyChart::single(
        "Noise density",
        log("frequency (Hz)"),
        log("noise density (°/s/√Hz)"),
        vec![
            density("virtual gyro (Kalman)", Role::Kalman, 0.009, 0.2),
            density("gyro 1", Role::Gyro(0), 0.040, 0.5),
        ],
        vec![
            Mark::new(
                Line::Slope(0.0),
                100.0,
                0.040,
                "0.040 °/s/√Hz",
                Role::Gyro(0),
            ),
            Mark::new(
                Line::Slope(0.0),
                100.0,
                0.009,
                "0.009 °/s/√Hz",
                Role::Kalman,
            ),
        ],
    );
    let svg = render_ok(|a| draw_xy(a, &chart));
    write_preview("psd", &svg);
    assert_texts(
        &svg,
        &[
            "Noise density",
            "frequency (Hz)",
            "0.040 °/s/√Hz",
            "0.009 °/s/√Hz",
        ],
    );
    // One curve each (the DC bin is skipped, not a break), plus the dashes of the levels.
    assert_eq!(count_long(&svg, style::KALMAN_COLOR, 3), 1);
    assert_eq!(count_long(&svg, style::GYRO_COLORS[0], 3), 1);
    assert!(count(&svg, "polyline", style::KALMAN_COLOR) > 5);
    assert!(count(&svg, "polyline", style::GYRO_COLORS[0]) > 5);
}

#[test]
fn a_time_series_is_decimated_to_one_path_per_series() {
    let g1 = gyro_like(100_000, 1, 0.05, 0.002);
    let g2 = gyro_like(100_000, 2, 0.05, 0.002);
    let kf: Vec<f64> = g1
        .iter()
        .zip(&g2)
        .map(|(a, b)| 0.5 * (a + b) * 0.3)
        .collect();
    let s = |label: &str, role, y: &[f64]| Curve::steps(label, role, 0.0, 0.01, y.to_vec());
    let curves = vec![
        s("virtual gyro (Kalman)", Role::Kalman, &kf),
        s("gyro 1", Role::Gyro(0), &g1),
        s("gyro 2", Role::Gyro(1), &g2),
    ];
    let chart = XyChart::single(
        "Combined output",
        lin("time (s)"),
        lin("rate (°/s)"),
        curves,
        Vec::new(),
    );
    let svg = render_ok(|a| draw_xy(a, &chart));
    write_preview("timeseries", &svg);
    assert_texts(
        &svg,
        &[
            "Combined output",
            "rate (°/s)",
            "time (s)",
            "gyro 2",
            "0",
            "900",
        ],
    );
    assert_eq!(count(&svg, "polyline", style::KALMAN_COLOR), 1);
    assert_eq!(count(&svg, "polyline", style::GYRO_COLORS[0]), 1);
    assert_eq!(count(&svg, "polyline", style::GYRO_COLORS[1]), 1);
    // Decimated: at most two points per pixel column.
    let longest = svg
        .split("<polyline")
        .skip(1)
        .map(|p| p.split("points=\"").nth(1).unwrap_or("").split(' ').count())
        .max()
        .unwrap_or(0);
    assert!(longest <= 2 * 900 + 2, "{longest} points in one polyline");
    // The time axis ends at the last sample, 999.99 s: no padded tick beyond.
    assert!(
        !texts(&svg).iter().any(|t| t == "1100" || t == "−100"),
        "{:?}",
        texts(&svg)
    );
    let mixed = vec![1.0, f64::NAN, f64::INFINITY, 2.0, 3.0];
    for y in [
        vec![f64::NAN; 10],
        vec![2.5],
        vec![1.0; 50],
        mixed.clone(),
        Vec::new(),
    ] {
        let c = vec![s("g", Role::Gyro(0), &y)];
        render_ok(|a| draw_xy(a, &XyChart::single("t", lin("t"), lin("y"), c, Vec::new())));
    }
    let c = vec![s("g", Role::Gyro(0), &mixed)];
    let svg = render_ok(|a| draw_xy(a, &XyChart::single("", lin("t"), lin("y"), c, Vec::new())));
    assert_eq!(
        count(&svg, "polyline", style::GYRO_COLORS[0]),
        1,
        "1.0 alone is a dot"
    );
}

fn side_by_side(p: Vec<Curve>, k: Vec<Curve>) -> XyChart {
    let panel = |title: &str, curves| Panel {
        title: title.into(),
        y: lin(title),
        curves,
        marks: Vec::new(),
    };
    XyChart {
        title: "Covariance and gain".into(),
        x: lin("time (s)"),
        panels: vec![panel("(a) P", p), panel("(b) K", k)],
        layout: Layout::SideBySide,
        caption: String::new(),
    }
}

#[test]
fn panels_side_by_side_each_have_a_title_a_legend_and_no_data() {
    let t = |label: &str, i, y: Vec<f64>| Curve::steps(label, Role::Series(i), 0.01, 0.01, y);
    let rise: Vec<f64> = (0..100)
        .map(|k| 1e-3 * (1.0 + 0.02 * f64::from(k)))
        .collect();
    let fall: Vec<f64> = (0..100)
        .map(|k| 0.25 - 0.2 * (-f64::from(k) / 10.0).exp())
        .collect();
    let chart = side_by_side(
        vec![t("P(ω,ω)", 0, rise.clone()), t("P(b₁,b₁)", 1, rise)],
        vec![t("K(ω,1)", 0, fall.clone()), t("K(b₁,1)", 1, fall)],
    );
    let svg = render_ok(|a| draw_xy(a, &chart));
    write_preview("covtrace", &svg);
    assert_texts(
        &svg,
        &["Covariance and gain", "(a) P", "(b) K", "P(ω,ω)", "K(b₁,1)"],
    );
    assert_eq!(texts(&svg).iter().filter(|t| *t == "time (s)").count(), 2);
    assert_eq!(count(&svg, "polyline", style::SERIES_COLORS[0]), 2);
    assert_eq!(count(&svg, "polyline", style::SERIES_COLORS[1]), 2);
    let svg = render_ok(|a| draw_xy(a, &side_by_side(Vec::new(), Vec::new())));
    assert_eq!(texts(&svg).iter().filter(|t| *t == "no data").count(), 2);
}

/// On a phone's width panels meant to stand side by side are stacked, each with its own
/// legend, and a legend label wider than the chart is broken into lines.
#[test]
fn a_narrow_chart_stacks_its_side_by_side_panels_and_wraps_long_labels() {
    let t = |label: &str, i, y: Vec<f64>| Curve::steps(label, Role::Series(i), 0.01, 0.01, y);
    let y: Vec<f64> = (0..50).map(f64::from).collect();
    let long = "mean of gyros (under virtual gyro (Kalman), within 3 %)";
    let chart = side_by_side(vec![t(long, 0, y.clone())], vec![t("K(ω,1)", 1, y.clone())]);
    let svg = crate::charts::testutil::render((340, 480), |a| draw_xy(a, &chart)).unwrap();
    let words = texts(&svg);
    assert!(words.iter().all(|w| w != long), "{words:?}");
    let pieces: Vec<_> = words
        .iter()
        .filter(|w| long.contains(w.as_str()) && w.len() > 3)
        .collect();
    assert!(pieces.len() >= 2, "{words:?}");
    assert_eq!(
        pieces
            .iter()
            .map(|w| w.as_str())
            .collect::<Vec<_>>()
            .join(" "),
        long
    );
    assert!(words.iter().any(|w| w == "K(ω,1)"), "{words:?}");
    let wide = crate::charts::testutil::render((960, 480), |a| draw_xy(a, &chart)).unwrap();
    assert!(
        texts(&wide).iter().any(|w| w == long),
        "one line where it fits"
    );
    // Stacked: the second panel's legend below the first panel; side by side, beside it.
    let y_of = |svg: &str, text: &str| -> f64 {
        let t = svg
            .split("<text")
            .find(|t| {
                let inner = t.split_once('>').map(|(_, r)| r.split("</text>").next());
                inner.flatten().map(str::trim) == Some(text)
            })
            .unwrap();
        t.split("y=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let first = pieces[0].as_str();
    assert!(y_of(&svg, "K(ω,1)") - y_of(&svg, first) > 150.0);
    assert!((y_of(&wide, "K(ω,1)") - y_of(&wide, long)).abs() < 1.0);
}

/// Stacked panels: the legend and title over the first, the x label under the last only.
#[test]
fn stacked_panels_share_the_abscissa() {
    let f: Vec<f64> = (0..300)
        .map(|k| 0.1 * 10f64.powf(f64::from(k) / 100.0))
        .collect();
    let mag = f
        .iter()
        .map(|f| -10.0 * (1.0 + (f / 40.0f64).powi(2)).log10())
        .collect();
    let ph = f.iter().map(|f| -(f / 40.0).atan().to_degrees()).collect();
    let panel = |y, curve, marks| Panel {
        title: String::new(),
        y,
        curves: vec![curve],
        marks,
    };
    let marks = vec![Mark::new(
        Line::Vertical,
        40.0,
        -3.0,
        "at 40 Hz",
        Role::Kalman,
    )];
    let chart = XyChart {
        title: "Response".into(),
        x: log("frequency (Hz)"),
        panels: vec![
            panel(
                lin("magnitude (dB)"),
                Curve::new("G", Role::Kalman, f.clone(), mag),
                marks,
            ),
            panel(
                lin("phase (°)"),
                Curve::new("G", Role::Kalman, f, ph),
                Vec::new(),
            ),
        ],
        layout: Layout::Stacked,
        caption: String::new(),
    };
    let svg = render_ok(|a| draw_xy(a, &chart));
    write_preview("freqresp", &svg);
    let t = texts(&svg);
    for (text, n) in [
        ("frequency (Hz)", 1),
        ("G", 1),
        ("Response", 1),
        ("at 40 Hz", 1),
        ("phase (°)", 1),
    ] {
        assert_eq!(t.iter().filter(|s| *s == text).count(), n, "{text}: {t:?}");
    }
    assert_eq!(
        count_long(&svg, style::KALMAN_COLOR, 3),
        2,
        "magnitude and phase"
    );
    assert!(
        count(&svg, "polyline", style::KALMAN_COLOR) > 4,
        "dashed marker line"
    );
}

#[test]
fn a_count_axis_has_whole_ticks_and_dots_at_every_point() {
    let curve = |i: usize, n: usize| Curve {
        dots: Dots::OnLine,
        ..Curve::new(
            format!("c{i}"),
            Role::Series(i),
            (1..=n).map(|n| n as f64).collect(),
            vec![1.5; n],
        )
    };
    let n = AxisSpec::new(AxisKind::Count, "N (count)", "N");
    let chart = XyChart::single(
        "RF",
        n,
        lin("RF (×)").including(&[0.0]),
        vec![curve(0, 10), curve(1, 4)],
        Vec::new(),
    );
    let svg = render_ok(|a| draw_xy(a, &chart));
    write_preview("theory", &svg);
    for (i, n) in [(0, 10), (1, 4)] {
        let color = style::SERIES_COLORS[i];
        assert_eq!(count(&svg, "polyline", color), 1, "curve {i}");
        assert_eq!(
            count(&svg, "circle", color),
            n + 1,
            "dots of curve {i} + legend"
        );
    }
    let t = texts(&svg);
    assert!(
        t.iter().any(|s| s == "0") && t.iter().any(|s| s == "10"),
        "{t:?}"
    );
    assert!(
        !t.iter()
            .any(|s| s.contains('.') && s.parse::<f64>().is_ok_and(|v| v > 1.9)),
        "{t:?}"
    );
}
