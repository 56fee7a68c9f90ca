//! The data a chart plots, as CSV text: the page's "CSV data" download of each chart.
//! Numbers are written unrounded (Rust's shortest round-trip form); a value that is missing
//! or not finite is an empty field.

use super::ChartSpec;

use gyroarray::format::{csv_number as num, csv_row as row};

/// The CSV of `spec`'s data: a column per series against time or frequency, or one tidy
/// table (a row per curve and point) where the curves have their own abscissae.
pub fn csv(spec: &ChartSpec) -> String {
    let mut out = String::new();
    match spec {
        ChartSpec::Timeseries(c) => {
            row(
                &mut out,
                ["time_s"]
                    .into_iter()
                    .chain(c.series.iter().map(|s| s.label.as_str())),
            );
            let len = c.series.iter().map(|s| s.values.len()).max().unwrap_or(0);
            for k in 0..len {
                let t = c.t0_s + k as f64 * c.dt_s;
                let values = c.series.iter().map(|s| num(s.values.get(k)));
                row(&mut out, std::iter::once(num(Some(&t))).chain(values));
            }
        }
        // n: the number of terms averaged; lo and hi empty for a curve drawn without a band.
        ChartSpec::Allan(c) => {
            row(&mut out, ["column", "tau_s", "adev", "lo", "hi", "n"]);
            for curve in &c.curves {
                for (k, t) in curve.tau_s.iter().enumerate() {
                    let n = curve.n.get(k).map_or_else(String::new, usize::to_string);
                    let values = [&curve.adev, &curve.lo, &curve.hi].map(|v| num(v.get(k)));
                    let label = curve.label.clone();
                    row(
                        &mut out,
                        [label, num(Some(t))].into_iter().chain(values).chain([n]),
                    );
                }
            }
        }
        ChartSpec::Psd(c) => {
            let heads = c.curves.iter().map(|s| format!("{} ({})", s.label, c.unit));
            row(
                &mut out,
                std::iter::once("freq_hz".to_string()).chain(heads),
            );
            let freqs = c.curves.first().map_or(&[][..], |s| &s.freq_hz);
            for (k, f) in freqs.iter().enumerate() {
                let values = c.curves.iter().map(|s| num(s.density.get(k)));
                row(&mut out, std::iter::once(num(Some(f))).chain(values));
            }
        }
        // One table per curve, separated by an empty line.
        ChartSpec::Freqresp(c) => {
            for (i, curve) in c.curves.iter().enumerate() {
                if i > 0 {
                    out.push('\n');
                }
                row(&mut out, ["freq_hz", "magnitude_db", "phase_deg"]);
                for (k, f) in curve.freq_hz.iter().enumerate() {
                    let phase = curve.phase_deg.as_ref().and_then(|p| p.get(k));
                    row(
                        &mut out,
                        [num(Some(f)), num(curve.magnitude_db.get(k)), num(phase)],
                    );
                }
            }
        }
        ChartSpec::Covtrace(c) => {
            let traces: Vec<_> = c.p.iter().chain(&c.k).collect();
            let heads = traces.iter().map(|s| s.label.as_str());
            row(&mut out, std::iter::once("time_s").chain(heads));
            let len = c.p.first().map_or(0, |s| s.values.len());
            for k in 0..len {
                let t = (k + 1) as f64 * c.dt_s;
                let values = traces.iter().map(|s| num(s.values.get(k)));
                row(&mut out, std::iter::once(num(Some(&t))).chain(values));
            }
        }
        ChartSpec::Theory(c) => {
            row(&mut out, ["rho", "N", "RF"]);
            for curve in &c.curves {
                for (n, rf) in curve.n.iter().zip(&curve.rf) {
                    row(
                        &mut out,
                        [num(Some(&curve.rho)), n.to_string(), num(Some(rf))],
                    );
                }
            }
        }
        ChartSpec::Residuals(c) => {
            row(&mut out, ["tau_s", "residual_sigma"]);
            for (t, r) in c.tau_s.iter().zip(&c.residual_sigma) {
                row(&mut out, [num(Some(t)), num(Some(r))]);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::allan::{AllanChart, AllanCurve};
    use crate::charts::timeseries::TimeseriesChart;
    use crate::charts::{Role, Series};

    fn lines(csv: &str) -> Vec<Vec<&str>> {
        csv.lines().map(|l| l.split(',').collect()).collect()
    }

    #[test]
    fn the_allan_csv_has_a_row_per_curve_and_tau_with_the_charts_numbers() {
        let curve = |label: &str, band: bool| AllanCurve {
            label: label.into(),
            role: Role::Gyro(0),
            tau_s: vec![0.1, 0.2, 0.4],
            adev: vec![3.0, 2.5e-7, f64::NAN],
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
        };
        let spec = ChartSpec::Allan(AllanChart {
            title: "A".into(),
            unit: "°/h".into(),
            curves: vec![curve("gyro_1", true), curve("mean", false)],
            guides: Vec::new(),
        });
        let text = csv(&spec);
        let rows = lines(&text);
        assert_eq!(rows[0], ["column", "tau_s", "adev", "lo", "hi", "n"]);
        assert_eq!(rows.len(), 1 + 6);
        let ChartSpec::Allan(a) = &spec else {
            unreachable!()
        };
        for (r, (c, k)) in rows[1..]
            .iter()
            .zip(a.curves.iter().flat_map(|c| (0..3).map(move |k| (c, k))))
        {
            assert_eq!(r.len(), 6);
            assert_eq!(r[0], c.label);
            let parsed = |i: usize| r[i].parse::<f64>().ok();
            assert_eq!(parsed(1), Some(c.tau_s[k]));
            assert_eq!(
                parsed(2),
                Some(c.adev[k]).filter(|v| v.is_finite()),
                "NaN is empty"
            );
            assert_eq!(parsed(3), c.lo.get(k).copied(), "no band: empty");
            assert_eq!(parsed(4), c.hi.get(k).copied());
            assert_eq!(r[5].parse::<usize>().ok(), Some(c.n[k]));
        }
    }

    #[test]
    fn a_time_series_csv_has_the_time_and_a_quoted_column_per_series() {
        let s = |label: &str, values: Vec<f64>| Series {
            label: label.into(),
            role: Role::Gyro(0),
            values,
        };
        let spec = ChartSpec::Timeseries(TimeseriesChart {
            title: "T".into(),
            t0_s: 5.0,
            dt_s: 0.25,
            series: vec![s("gyro \"x\", 1", vec![1.0, 2.0, 3.0]), s("g2", vec![4.0])],
        });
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
}
