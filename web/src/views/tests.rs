use gyroarray::analysis::run::{analyse, ModelChoice, RunAnalysis};
use gyroarray::model::config::{ArrayConfig, PerGyro};
use gyroarray::model::ArrayModel;
use gyroarray::sim::simulate;

use super::*;
use crate::charts::heatmap::HeatmapChart;
use crate::charts::testutil::assert_draws_data;

fn small() -> ArrayModel {
    let mut c: ArrayConfig = gyroarray::model::presets::table1(-0.1);
    c.gyros = 4;
    c.duration_s = 1200.0;
    c.arw_deg_rt_h = PerGyro::Shared(0.5);
    c.validate().unwrap()
}

fn view_of(model: &ArrayModel) -> PageView {
    let rec = simulate(model);
    let run: RunAnalysis = analyse(&rec, ModelChoice::Simulated(model)).unwrap();
    page_view(&rec, run).unwrap()
}

/// Every figure a run can draw.
const ALL: [Figure; 9] = [
    Figure::Fig5a,
    Figure::Fig5b,
    Figure::Fig2,
    Figure::Fig11,
    Figure::Fig9,
    Figure::Fig12,
    Figure::CorrTruth,
    Figure::CorrPaper,
    Figure::CorrAllan,
];

/// The id of a figure's canvas.
fn id(figure: Figure) -> String {
    serde_json::to_value(figure)
        .unwrap()
        .as_str()
        .unwrap()
        .to_string()
}

#[test]
fn every_figure_is_built_and_renders() {
    let ids: Vec<String> = ALL.into_iter().map(id).collect();
    assert_eq!(
        ids,
        [
            "fig5a",
            "fig5b",
            "fig2",
            "fig11",
            "fig9",
            "fig12",
            "corr-truth",
            "corr-paper",
            "corr-allan"
        ]
    );
    let v = view_of(&small());
    for figure in ALL {
        let spec = v
            .charts
            .get(figure)
            .unwrap_or_else(|| panic!("{} missing: notes {:?}", id(figure), v.analysis.notes));
        assert_draws_data(spec, &id(figure));
    }
    // Long series arrive as envelopes, not whole records.
    let Some(ChartSpec::Xy(c)) = v.charts.get(Figure::Fig5a) else {
        panic!("fig5a is an x-y chart")
    };
    assert_eq!(c.panels[0].curves.len(), 4);
    for s in &c.panels[0].curves {
        assert_eq!(s.y.len(), 2 * ENVELOPE_BUCKETS);
    }
    // The JSON keys the charts by canvas id.
    let json = serde_json::to_value(&v).unwrap();
    for figure in ALL {
        assert!(json["charts"][id(figure)].is_object(), "{}", id(figure));
    }
}

/// The numbers of a row of table "noise-terms", by its label.
fn row<'a>(t: &'a Table, label: &str) -> &'a [Cell] {
    &t.rows
        .iter()
        .find(|r| r[0].text == label)
        .unwrap_or_else(|| panic!("no row '{label}'"))[1..]
}

#[test]
fn the_noise_table_recovers_the_simulated_single_gyro() {
    let v = view_of(&small());
    let t = &v.noise_terms;
    assert_eq!(
        t.rows.len(),
        8,
        "single gyro + kalman + optimal + mean + 4 gyros"
    );
    assert!(t.rows.iter().all(|r| r.len() == t.head.len()));
    let single = row(t, "single gyro (mean of 4)");
    // Mean of 4 ARW estimates, each with ~0.4 % standard error here: within 5 % of 0.5 °/√h.
    let arw = single[0].value.unwrap();
    assert!((arw - 0.5).abs() < 0.025, "ARW {arw}");
    // RRW: the fit's standard error on a 1200 s record is a few percent; 15 % covers 4 of them.
    let rrw = single[2].value.unwrap();
    assert!((rrw - 600.0).abs() < 90.0, "RRW {rrw}");
    // Measured cells show "value ± standard error".
    assert!(single[0].text.contains(" ± ") && single[0].std_err.unwrap() > 0.0);
    // The Kalibr export carries gyro 1's ARW in rad/s/√Hz: N = 0.5/60 °/√s in rad, ±5 %.
    let pv = passport::passport_view(&v.passport, &Default::default());
    let yaml = &pv.downloads.iter().find(|d| d.id == "kalibr").unwrap().text;
    let nd: f64 = yaml
        .lines()
        .find_map(|l| l.strip_prefix("gyroscope_noise_density: "))
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let want = (0.5f64 / 60.0).to_radians();
    assert!((nd / want - 1.0).abs() < 0.05, "{nd} vs {want}");
    assert!(pv.gyros.iter().any(|g| g.contains("Kalman virtual gyro")));
    // Optimal combination's theory RF for ρ = −0.1, N = 4: √(4/(1 − 0.3)).
    let theory = row(t, "optimal combination")[6].value.unwrap();
    assert!((theory - (4.0f64 / 0.7).sqrt()).abs() < 1e-9, "{theory}");
}

#[test]
fn figure4_stops_where_the_matrix_stops_being_positive_definite() {
    let v = figure4(&[-0.1, 0.3], 20.0).unwrap();
    let last_n: Vec<f64> = v.table.rows.iter().map(|r| r[1].value.unwrap()).collect();
    assert_eq!(last_n, [10.0, 20.0]);
    // −1/(N−1) at N = 10 and N = 20.
    assert_eq!(v.table.rows[0][3].value, Some(-1.0 / 9.0));
    assert_eq!(v.table.rows[1][3].value, Some(-1.0 / 19.0));
    assert_draws_data(&v.chart, "fig4");
    // N past the core's range, or not whole, is refused as the largest N.
    for n in [201.0, 1.0, 12.5] {
        let e = figure4(&[0.0], n).unwrap_err();
        assert_eq!(e.kind(), gyroarray::error_kind::ErrorKind::NMax, "{n}");
        assert!(
            e.to_string().contains("a whole number from 2 to 200"),
            "{e}"
        );
    }
}

/// No column of a table mixes e-notation with fixed notation among its plain numbers: a
/// table built with 6.966e-4 beside 27 904, and every table of a simulated run's page.
#[test]
fn no_column_mixes_e_notation_with_fixed_notation() {
    fn check(t: &Table) {
        for j in 0..t.head.len() {
            let plain: Vec<&str> = t
                .rows
                .iter()
                .map(|r| &r[j])
                .filter(|c| c.value.is_some() && c.std_err.is_none())
                .map(|c| c.text.as_str())
                .filter(|s| *s != "0" && *s != "—")
                .collect();
            let sci = plain.iter().filter(|s| s.contains('e')).count();
            assert!(
                sci == 0 || sci == plain.len(),
                "column '{}' of {:?}: {plain:?}",
                t.head[j],
                t.caption
            );
        }
    }
    let mut t = Table::new(&["what", "value"]);
    t.row(vec![Cell::text("small"), Cell::number(6.9661e-4)]);
    t.row(vec![Cell::text("large"), Cell::number(27_904.3)]);
    t.row(vec![Cell::text("count"), Cell::number(36_000.0)]);
    check(&t);
    assert_eq!(t.rows[0][1].text, "6.966e-4");
    assert_eq!(t.rows[0][1].value, Some(6.9661e-4));
    let view = view_of(&small());
    for t in [
        Some(&view.noise_terms),
        view.gain.as_ref(),
        view.correlation.as_ref(),
    ]
    .into_iter()
    .flatten()
    {
        check(t);
    }
}

/// An estimate's heatmap says how uncertain its numbers are: its title gives the range of
/// the pairs' standard errors (as the run's estimate has them), and its cells are written to
/// the smallest error's second significant digit, not to 4 decimals whatever the error.
#[test]
fn an_estimated_heatmap_states_its_standard_errors() {
    let mut c: ArrayConfig = gyroarray::model::presets::table1(-0.13);
    c.duration_s = 3600.0;
    let model = c.validate().unwrap();
    let view = view_of(&model);
    let est = view
        .analysis
        .correlation
        .as_ref()
        .unwrap()
        .allan
        .ok()
        .unwrap();
    assert!(est.resolved, "{:?}", est.unresolved_reason);
    let se = est.std_err.as_ref().unwrap();
    let lo = (0..8)
        .flat_map(|i| (0..8).filter(move |&j| j != i).map(move |j| (i, j)))
        .map(|(i, j)| se[i][j])
        .fold(f64::INFINITY, f64::min);
    let Some(ChartSpec::Heatmap(HeatmapChart {
        title, decimals, ..
    })) = view.charts.get(Figure::CorrAllan)
    else {
        panic!("no Allan-covariance heatmap");
    };
    assert!(title.contains("standard errors "), "{title}");
    assert!(
        title.contains(&gyroarray::format::sig(lo, 2)),
        "{title}: smallest {lo}"
    );
    let want = (1 - lo.log10().floor() as i32) as usize;
    assert_eq!(*decimals, want, "{title}");
}

#[test]
fn the_rho_slider_stops_inside_the_positive_definite_range_of_n() {
    for n in [2, 3, 8, 15, 64] {
        let s = what_if_sliders(Some(n));
        let rho = s.iter().find(|s| s.key == "rrw_correlation").unwrap();
        let range = gyroarray::model::rho_range(n);
        assert!(
            range.contains(rho.min) && (rho.min - range.lower <= 2e-3 || rho.min == -0.99),
            "N = {n}: {rho:?}"
        );
        assert!(range.contains(rho.max), "N = {n}: {rho:?}");
    }
    let none = what_if_sliders(None);
    assert_eq!(
        none.iter()
            .find(|s| s.key == "rrw_correlation")
            .unwrap()
            .min,
        -0.99
    );
    // Every log track has positive ends; every linear one a step.
    for s in &none {
        assert!(s.min < s.max && (s.step.is_some() || s.min > 0.0), "{s:?}");
    }
}

#[test]
fn the_what_if_caption_names_the_curves_the_rf_chart_draws() {
    let mut c = gyroarray::model::presets::table1(0.3);
    c.gyros = 4;
    let v = what_if(&c.validate().unwrap()).unwrap();
    let labels = serde_json::to_string(&v.rf_chart.as_ref().unwrap().chart).unwrap();
    assert!(
        labels.contains(r#""label":"ρ = 0.3""#) && labels.contains(r#""label":"ρ = 0""#),
        "{labels}"
    );
    assert!(
        v.rf_caption
            .contains("ρ = 0.3 and for uncorrelated gyros (ρ = 0)"),
        "{}",
        v.rf_caption
    );
    assert!(
        v.rf_caption.ends_with("the array has 4 gyros."),
        "{}",
        v.rf_caption
    );
    c.rrw_correlation = gyroarray::model::config::Correlation::Constant(0.0);
    let v = what_if(&c.validate().unwrap()).unwrap();
    assert!(v.rf_chart.is_some());
    assert!(
        !v.rf_caption.contains("uncorrelated gyros (ρ = 0)"),
        "{}",
        v.rf_caption
    );
}

/// The figures' own words, as the page draws them: axis labels with units, panel titles,
/// guide and read-out labels; Figure 11 of the paper's experiment, whose phase lag is about
/// 10⁻⁴ °, on a phase axis of whole degrees from 0 to −10.
#[test]
fn each_figure_draws_its_labels() {
    use crate::charts::testutil::{assert_texts, render_ok, texts};
    let svg = |spec: &ChartSpec| render_ok(|a| crate::charts::render(a, spec));
    let v = view_of(&small());
    let wanted: [(Figure, &[&str]); 6] = [
        (Figure::Fig5b, &["time (s)", "rate (°/s)", "gyro_1"]),
        (
            Figure::Fig2,
            &[
                "(a) covariance P",
                "(b) gain K",
                "P ((°/s)²)",
                "K (dimensionless)",
                "P ω,ω",
                "K b1,1",
            ],
        ),
        (
            Figure::Fig11,
            &[
                "frequency (Hz)",
                "magnitude (dB)",
                "phase (°)",
                "−3 dB",
                "|G(f)|",
            ],
        ),
        (
            Figure::Fig9,
            &["τ (s)", "Allan deviation (°/h)", "−½ ARW", "+½ RRW"],
        ),
        (
            Figure::Fig12,
            &["frequency (Hz)", "noise density (°/s/√Hz)"],
        ),
        (Figure::CorrAllan, &["ρ"]),
    ];
    for (figure, texts) in wanted {
        assert_texts(&svg(v.charts.get(figure).unwrap()), texts);
    }
    let fig12 = texts(&svg(v.charts.get(Figure::Fig12).unwrap()));
    assert!(
        fig12.iter().any(|t| t.starts_with("virtual gyro: ")),
        "{fig12:?}"
    );
    let fit = &v.model.fits[0];
    assert_texts(
        &svg(&fit.fit),
        &[
            "gyro_1: data and fitted model",
            "fitted model (±1 standard error)",
        ],
    );
    assert_texts(
        &svg(&fit.residuals),
        &["τ (s)", "residual (standard errors)", "+2", "−2"],
    );
    let fig4 = figure4(&[-0.1, 0.0], 12.0).unwrap().chart;
    assert_texts(
        &svg(&fig4),
        &["number of gyros N (count)", "RF (×)", "ρ = −0.1", "ρ = 0"],
    );

    let experiment = gyroarray::model::presets::experiment().validate().unwrap();
    let charts = gain_views(&experiment).unwrap().charts;
    let fig11 = charts.get(Figure::Fig11).unwrap();
    let t = texts(&svg(fig11));
    assert!(
        t.iter()
            .any(|s| s.starts_with("−3 dB at ") && s.ends_with(" Hz")),
        "{t:?}"
    );
    // The phase panel alone: its ticks.
    let ChartSpec::Xy(mut phase) = fig11.clone() else {
        panic!("an x-y chart")
    };
    phase.panels.remove(0);
    let t = texts(&svg(&ChartSpec::Xy(phase)));
    assert_texts(&svg(fig11), &["phase (°)"]);
    assert!(
        t.iter().any(|s| s == "0") && t.iter().any(|s| s == "−10"),
        "{t:?}"
    );
    assert!(
        !t.iter().any(|s| s.contains("e-") || s.contains("0.0001")),
        "{t:?}"
    );
}

#[test]
fn the_time_series_marks_the_spikes_with_dots() {
    use crate::charts::testutil::{render_ok, texts};
    use crate::charts::xy::Dots;
    let model = small();
    let clean = simulate(&model);
    let mut channels = clean.channels().to_vec();
    let at = [1000, 5000, 9000];
    for &k in &at {
        channels[1][k] += 10.0;
    }
    let rec =
        gyroarray::record::Record::new(clean.sample_rate_hz(), clean.names().to_vec(), channels)
            .unwrap();
    let run = analyse(&rec, ModelChoice::Simulated(&model)).unwrap();
    let v = page_view(&rec, run).unwrap();
    for figure in [Figure::Fig5a, Figure::Fig5b] {
        let Some(spec @ ChartSpec::Xy(c)) = v.charts.get(figure) else {
            panic!("{} is an x-y chart", id(figure))
        };
        let dots: Vec<_> = c.panels[0]
            .curves
            .iter()
            .filter(|c| c.dots == Dots::Only)
            .collect();
        assert_eq!(dots.len(), 1, "{}", id(figure));
        let times: Vec<f64> = at.iter().map(|&k| rec.time_s(k)).collect();
        assert_eq!(dots[0].xs(), times);
        let rates: Vec<f64> = at.iter().map(|&k| rec.channels()[1][k]).collect();
        assert_eq!(dots[0].y, rates);
        let svg = render_ok(|a| crate::charts::render(a, spec));
        assert!(texts(&svg).contains(&"gyro_2: 3 spikes".to_string()));
        // A dot per spike, and one in the legend.
        assert_eq!(
            svg.matches("<circle").count(),
            at.len() + 1,
            "{}",
            id(figure)
        );
    }
}
