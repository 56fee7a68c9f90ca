//! The data a chart plots, as CSV text: the page's "CSV data" download of each chart.
//! Numbers are written unrounded (Rust's shortest round-trip form); a value that is missing
//! or not finite is an empty field.

use super::xy::{Abscissa, Curve, Panel};
use super::ChartSpec;

use gyroarray::format::{csv_number as num, csv_row as row};

/// The CSV of `spec`'s data, one table a spreadsheet or `pandas.read_csv` loads: where every
/// curve of the chart has the same abscissae (time series, panels over one frequency grid),
/// a column per curve (named by its label, with its panel's column where labels repeat);
/// else, for one panel, a tidy table (a row per curve and point, with the band and the
/// number of terms where a curve has them). Panels over different abscissae are tables of
/// their own, separated by an empty line.
pub fn csv(spec: &ChartSpec) -> String {
    let mut out = String::new();
    match spec {
        ChartSpec::Xy(c) if enveloped(c.panels.iter().flat_map(|p| &p.curves)) => {
            envelopes(
                &mut out,
                &c.x.column,
                c.panels.iter().flat_map(|p| &p.curves),
            );
        }
        ChartSpec::Xy(c)
            if c.panels.len() > 1 && shared_x(c.panels.iter().flat_map(|p| &p.curves)) =>
        {
            wide(&mut out, &c.x.column, &c.panels);
        }
        ChartSpec::Xy(c) => {
            for (i, p) in c.panels.iter().enumerate() {
                if i > 0 {
                    out.push('\n');
                }
                panel(&mut out, &c.x.column, p);
            }
        }
        ChartSpec::Heatmap(c) => {
            for r in c.values.chunks(c.n.max(1)) {
                row(&mut out, r.iter().map(|v| num(Some(v))));
            }
        }
    }
    out
}

fn enveloped<'a>(mut curves: impl Iterator<Item = &'a Curve> + Clone) -> bool {
    curves.clone().next().is_some() && curves.all(|c| c.envelope_of.is_some())
}

/// Whether `curves` are time series, or all have one list of abscissae.
fn shared_x<'a>(curves: impl Iterator<Item = &'a Curve> + Clone) -> bool {
    let steps = |c: &Curve| matches!(c.x, Abscissa::Steps { .. });
    let mut first = curves.clone().map(|c| &c.x);
    let one = first.next().is_some_and(|x0| first.all(|x| x == x0));
    curves.clone().all(steps) || one
}

/// A column per curve of `panels` against the first curve's abscissae.
fn wide(out: &mut String, x: &str, panels: &[Panel]) {
    let curves: Vec<(&Panel, &Curve)> = panels
        .iter()
        .flat_map(|p| p.curves.iter().map(move |c| (p, c)))
        .collect();
    let repeated = |c: &Curve| curves.iter().filter(|(_, d)| d.label == c.label).count() > 1;
    let heads = curves.iter().map(|(p, c)| match repeated(c) {
        true => format!("{}: {}", c.label, p.y.column),
        false => c.label.clone(),
    });
    row(out, std::iter::once(x.to_string()).chain(heads));
    let Some((_, first)) = curves.first() else {
        return;
    };
    let len = curves.iter().map(|(_, c)| c.y.len()).max().unwrap_or(0);
    for k in 0..len {
        let values = curves.iter().map(|(_, c)| num(c.y.get(k)));
        row(
            out,
            std::iter::once(num(Some(&first.x_at(k)))).chain(values),
        );
    }
}

/// Envelopes: a line saying so, a row per part with its start and each series' min and max.
fn envelopes<'a>(out: &mut String, x: &str, curves: impl Iterator<Item = &'a Curve> + Clone) {
    let Some(first) = curves.clone().next() else {
        return;
    };
    let parts = first.y.len() / 2;
    out.push_str(&format!(
        "# per-pixel min/max envelope: the {} samples of each series in {parts} equal parts, a row per part ({x} its start)\n",
        first.envelope_of.unwrap_or(0)
    ));
    let heads = curves
        .clone()
        .flat_map(|c| [format!("{} min", c.label), format!("{} max", c.label)]);
    row(out, std::iter::once(x.to_string()).chain(heads));
    for b in 0..parts {
        let pair = |c: &Curve| match (c.y.get(2 * b), c.y.get(2 * b + 1)) {
            (Some(a), Some(z)) => [num(Some(&a.min(*z))), num(Some(&a.max(*z)))],
            _ => [String::new(), String::new()],
        };
        let values = curves.clone().flat_map(pair);
        row(
            out,
            std::iter::once(num(Some(&first.x_at(2 * b)))).chain(values),
        );
    }
}

fn panel(out: &mut String, x: &str, p: &Panel) {
    if !p.curves.is_empty()
        && shared_x(p.curves.iter())
        && p.curves.iter().all(|c| c.lo.is_empty() && c.n.is_empty())
    {
        return wide(out, x, std::slice::from_ref(p));
    }
    // lo and hi empty for a curve drawn without a band.
    let extra = p.curves.iter().any(|c| !c.lo.is_empty() || !c.n.is_empty());
    let more: &[&str] = if extra { &["lo", "hi", "n"] } else { &[] };
    row(out, ["column", x, &p.y.column].iter().chain(more));
    for c in &p.curves {
        for k in 0..c.y.len() {
            let head = [c.label.clone(), num(Some(&c.x_at(k))), num(c.y.get(k))];
            let n = c.n.get(k).map_or_else(String::new, usize::to_string);
            let band = [num(c.lo.get(k)), num(c.hi.get(k)), n];
            row(
                out,
                head.into_iter().chain(band.into_iter().filter(|_| extra)),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::xy::{AxisKind, AxisSpec, Layout, XyChart};
    use crate::charts::Role;

    fn lines(csv: &str) -> Vec<Vec<&str>> {
        csv.lines().map(|l| l.split(',').collect()).collect()
    }

    #[test]
    fn the_allan_csv_has_a_row_per_curve_and_tau_with_the_charts_numbers() {
        let curve = |label: &str, band: bool| Curve {
            lo: if band {
                vec![2.0, 1e-7, 1.0]
            } else {
                Vec::new()
            },
            hi: if band {
                vec![4.0, 5e-7, 2.0]
            } else {
                Vec::new()
            },
            n: vec![99, 49, 24],
            ..Curve::new(
                label,
                Role::Gyro(0),
                vec![0.1, 0.2, 0.4],
                vec![3.0, 2.5e-7, f64::NAN],
            )
        };
        let curves = vec![curve("gyro_1", true), curve("mean", false)];
        let tau = AxisSpec::new(AxisKind::Log, "τ (s)", "tau_s");
        let adev = AxisSpec::new(AxisKind::Log, "Allan deviation (°/h)", "adev");
        let spec = ChartSpec::Xy(XyChart::single("A", tau, adev, curves, Vec::new()));
        let text = csv(&spec);
        let rows = lines(&text);
        assert_eq!(rows[0], ["column", "tau_s", "adev", "lo", "hi", "n"]);
        assert_eq!(rows.len(), 1 + 6);
        let ChartSpec::Xy(a) = &spec else {
            unreachable!()
        };
        let all = a.panels[0].curves.iter();
        for (r, (c, k)) in rows[1..]
            .iter()
            .zip(all.flat_map(|c| (0..3).map(move |k| (c, k))))
        {
            assert_eq!(r.len(), 6);
            assert_eq!(r[0], c.label);
            let parsed = |i: usize| r[i].parse::<f64>().ok();
            assert_eq!(parsed(1), Some(c.x_at(k)));
            assert_eq!(
                parsed(2),
                Some(c.y[k]).filter(|v| v.is_finite()),
                "NaN is empty"
            );
            assert_eq!(parsed(3), c.lo.get(k).copied(), "no band: empty");
            assert_eq!(parsed(4), c.hi.get(k).copied());
            assert_eq!(r[5].parse::<usize>().ok(), Some(c.n[k]));
        }
    }

    #[test]
    fn a_time_series_csv_has_the_time_and_a_quoted_column_per_series() {
        let s =
            |label: &str, values: Vec<f64>| Curve::steps(label, Role::Gyro(0), 5.0, 0.25, values);
        let time = AxisSpec::new(AxisKind::Linear, "time (s)", "time_s");
        let rate = AxisSpec::new(AxisKind::Linear, "rate (°/s)", "rate");
        let series = vec![s("gyro \"x\", 1", vec![1.0, 2.0, 3.0]), s("g2", vec![4.0])];
        let spec = ChartSpec::Xy(XyChart::single("T", time, rate, series, Vec::new()));
        let text = csv(&spec);
        let mut rows = text.lines();
        assert_eq!(rows.next(), Some("time_s,\"gyro \"\"x\"\", 1\",g2"));
        let rows: Vec<Vec<&str>> = rows.map(|l| l.split(',').collect()).collect();
        assert_eq!(rows.len(), 3);
        for (k, r) in rows.iter().enumerate() {
            assert_eq!(r[0].parse::<f64>().ok(), Some(5.0 + 0.25 * k as f64));
            assert_eq!(r[1].parse::<f64>().ok(), Some(1.0 + k as f64));
            assert_eq!(r[2].is_empty(), k > 0, "the shorter series ends");
        }
    }

    /// A long record's envelope is written as a row per part: its start, then each series'
    /// minimum and maximum over the samples of that part, under a line saying so.
    #[test]
    fn an_envelope_csv_has_each_parts_start_minimum_and_maximum() {
        use crate::charts::timeseries::{envelope, part_edge};
        let (len, parts, dt) = (1000, 10, 0.01);
        let samples: Vec<f64> = (0..len).map(|k| ((k * 37) % 101) as f64 - 50.0).collect();
        let step = len as f64 * dt / (2 * parts) as f64;
        let curve = Curve::steps(
            "gyro_1",
            Role::Gyro(0),
            0.0,
            step,
            envelope(&samples, parts),
        )
        .enveloping(len);
        let time = AxisSpec::new(AxisKind::Linear, "time (s)", "time_s");
        let rate = AxisSpec::new(AxisKind::Linear, "rate (°/s)", "rate");
        let spec = ChartSpec::Xy(XyChart::single("T", time, rate, vec![curve], Vec::new()));
        let text = csv(&spec);
        let mut rows = text.lines();
        assert!(rows.next().unwrap().starts_with(&format!(
            "# per-pixel min/max envelope: the {len} samples of each series in {parts} equal parts"
        )));
        assert_eq!(rows.next(), Some("time_s,gyro_1 min,gyro_1 max"));
        let rows: Vec<Vec<f64>> = rows
            .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
            .collect();
        assert_eq!(rows.len(), parts);
        for (b, r) in rows.iter().enumerate() {
            let part = &samples[part_edge(b, len, parts)..part_edge(b + 1, len, parts)];
            let (lo, hi) = part
                .iter()
                .fold((f64::MAX, f64::MIN), |(l, h), &v| (l.min(v), h.max(v)));
            assert_eq!(
                r[..],
                [part_edge(b, len, parts) as f64 * dt, lo, hi],
                "part {b}"
            );
        }
    }

    /// Two panels over one grid give one table, a column per curve, named with its panel's
    /// column where labels repeat; over different grids, a table each, separated by an empty
    /// line, and curves without bands or counts get no lo, hi or n column.
    #[test]
    fn panels_over_one_grid_are_one_table_and_others_a_table_each() {
        let f = AxisSpec::new(AxisKind::Log, "frequency (Hz)", "freq_hz");
        let mut chart = XyChart::single(
            "F",
            f,
            AxisSpec::new(AxisKind::Linear, "magnitude (dB)", "magnitude_db"),
            vec![Curve::new(
                "|G|",
                Role::Kalman,
                vec![1.0, 2.0],
                vec![0.0, -3.5],
            )],
            Vec::new(),
        );
        let mut phase = chart.panels[0].clone();
        phase.y.column = "phase_deg".into();
        phase.curves[0].y = vec![-1.0, -2.0];
        chart.panels.push(phase);
        chart.layout = Layout::Stacked;
        let text = csv(&ChartSpec::Xy(chart.clone()));
        assert_eq!(
            lines(&text),
            [
                vec!["freq_hz", "|G|: magnitude_db", "|G|: phase_deg"],
                vec!["1", "0", "-1"],
                vec!["2", "-3.5", "-2"]
            ]
        );
        chart.panels[1].curves[0].x = Abscissa::Values(vec![1.0, 4.0]);
        chart.panels[1]
            .curves
            .push(Curve::new("H", Role::Mean, vec![1.0, 4.0], vec![5.0, 6.0]));
        let text = csv(&ChartSpec::Xy(chart));
        let tables: Vec<&str> = text.split("\n\n").collect();
        assert_eq!(tables.len(), 2, "{text}");
        assert_eq!(
            lines(tables[0]),
            [vec!["freq_hz", "|G|"], vec!["1", "0"], vec!["2", "-3.5"]]
        );
        assert_eq!(
            lines(tables[1]),
            [
                vec!["freq_hz", "|G|", "H"],
                vec!["1", "-1", "5"],
                vec!["4", "-2", "6"]
            ]
        );
    }
}
