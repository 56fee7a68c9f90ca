//! Rate against time for several named series: the component gyros' outputs and the combined
//! output against them (paper, Figure 5(a)/(b)).
//!
//! Long records are decimated before drawing: each pixel column shows the minimum and the
//! maximum of the samples that fall in it ([`decimate_minmax`]), joined into one polyline per
//! series, so the drawing cost is O(pixels) whatever the record length, and no spike is lost.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::axis::{Axis, Bounds, Scale};
use super::frame::{self, LegendEntry, Panel};
use super::style;
use super::{ChartError, Series};
use serde::{Deserialize, Serialize};

/// Everything the time-series chart shows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeseriesChart {
    /// Title above the plot (empty: none).
    pub title: String,
    /// Time of each series' first value, s.
    pub t0_s: f64,
    /// Time between values, s.
    pub dt_s: f64,
    /// The series in °/s (they may differ in length).
    pub series: Vec<Series>,
}

/// Minimum and maximum of the finite samples `first..end` (one pixel column).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MinMax {
    /// Index of the bin's first sample.
    pub first: usize,
    /// One past the bin's last sample.
    pub end: usize,
    /// Smallest finite sample of the bin.
    pub min: f64,
    /// Largest finite sample of the bin.
    pub max: f64,
}

/// Splits `values` into `min(columns, len)` bins of consecutive samples (bin `b` covers
/// indices `b·len/n .. (b+1)·len/n`) and returns the minimum and maximum finite sample of each.
///
/// Bins without a finite sample are left out, so a gap shows as a missing bin (the next bin's
/// `first` differs from the previous bin's `end`). With `len <= columns` every bin holds one
/// sample. `columns == 0` or an empty slice gives an empty vector.
///
/// ```
/// # use gyroarray_web::charts::timeseries::decimate_minmax;
/// let bins = decimate_minmax(&[1.0, 5.0, -2.0, 0.0], 2);
/// assert_eq!((bins[0].min, bins[0].max), (1.0, 5.0));
/// assert_eq!((bins[1].min, bins[1].max), (-2.0, 0.0));
/// ```
pub fn decimate_minmax(values: &[f64], columns: usize) -> Vec<MinMax> {
    let len = values.len();
    let n = columns.min(len);
    let edge = |b: usize| part_edge(b, len, n);
    (0..n)
        .filter_map(|b| {
            let (first, end) = (edge(b), edge(b + 1));
            let (min, max) = values[first..end]
                .iter()
                .filter(|v| v.is_finite())
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                });
            (min <= max).then_some(MinMax {
                first,
                end,
                min,
                max,
            })
        })
        .collect()
}

/// Polylines (split at missing bins) through the bins' extremes, at the time of each bin's
/// middle sample. Within a bin, the extreme nearer the previous point comes first, so the
/// joins between columns stay short.
pub(crate) fn envelope_runs(
    bins: &[MinMax],
    x_of_index: impl Fn(f64) -> f64,
) -> Vec<Vec<(f64, f64)>> {
    let mut runs: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut prev_end = usize::MAX;
    for b in bins {
        if b.first != prev_end || runs.is_empty() {
            runs.push(Vec::new());
        }
        prev_end = b.end;
        let x = x_of_index((b.first + b.end - 1) as f64 / 2.0);
        let run = runs.last_mut().expect("a run was just pushed");
        let last_y = run.last().map(|p| p.1);
        let (a, c) = match last_y {
            Some(y) if (y - b.max).abs() < (y - b.min).abs() => (b.max, b.min),
            _ => (b.min, b.max),
        };
        run.push((x, a));
        if c != a {
            run.push((x, c));
        }
    }
    runs
}

/// Draws rate against time, one line per series, decimated to the plot's pixel columns.
///
/// Sample `i` of a series is at `t0_s + i·dt_s`. An empty `series`, or series without finite
/// values, draw the frame and "no data". Series without finite values get no legend entry.
///
/// # Errors
/// [`ChartError::InvalidInput`] if `dt_s` is not positive and finite or `t0_s` is not
/// finite; [`ChartError::Backend`] if drawing fails.
pub fn draw_timeseries<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &TimeseriesChart,
) -> Result<(), ChartError> {
    let (t0_s, dt_s, series) = (chart.t0_s, chart.dt_s, &chart.series);
    if !(dt_s > 0.0 && dt_s.is_finite() && t0_s.is_finite()) {
        return Err(ChartError::InvalidInput(format!(
            "time series: t0 = {t0_s} s, dt = {dt_s} s (dt must be positive, both finite)"
        )));
    }
    let order = frame::draw_order(series, |s| s.role);
    let mut yb = Bounds::new(Scale::Linear);
    let mut legend = Vec::new();
    let mut longest = 0;
    for &i in &order {
        let s = &series[i];
        yb.add_all(&s.values);
        if s.values.iter().any(|v| v.is_finite()) {
            longest = longest.max(s.values.len());
            if !s.label.is_empty() {
                legend.push(LegendEntry::new(&s.label, style::look(s.role)));
            }
        }
    }
    let empty = yb.get().is_none();
    let x = time_axis(t0_s, dt_s, longest, 10);
    let panel = Panel {
        title: chart.title.clone(),
        title_px: style::TITLE_PX,
        legend,
        x,
        y: Axis::fit(&yb, 7),
        x_desc: "time (s)".into(),
        y_desc: "rate (°/s)".into(),
        empty,
        y_label_px: None,
    };
    frame::draw_panel(area, panel, |ctx| {
        let width = ctx.plotting_area().dim_in_pixel().0 as usize;
        for &i in &order {
            let s = &series[i];
            // In u64: width·len passes a 32-bit usize (wasm32) for long series.
            let columns = (width as u64 * s.values.len() as u64)
                .div_ceil(longest.max(1) as u64)
                .max(1) as usize;
            let bins = decimate_minmax(&s.values, columns);
            for run in envelope_runs(&bins, |k| t0_s + k * dt_s) {
                frame::draw_run(ctx, &run, style::look(s.role))?;
            }
        }
        Ok(())
    })
}

/// The time axis of `len` samples with at most `max_ticks` labels; one sample gets a padded
/// range, none a unit range from `t0_s`.
pub(crate) fn time_axis(t0_s: f64, dt_s: f64, len: usize, max_ticks: usize) -> Axis {
    let t1 = t0_s + dt_s * len.saturating_sub(1) as f64;
    if len >= 2 && t1 > t0_s {
        Axis::linear(t0_s, t1, max_ticks, 0.0)
    } else if len == 0 {
        Axis::linear(t0_s, t0_s + 1.0, max_ticks, 0.0)
    } else {
        let mut b = Bounds::new(Scale::Linear);
        b.add(t0_s);
        Axis::fit(&b, max_ticks)
    }
}

/// The min/max envelope of `values` in `buckets` equal parts: for each part its minimum and
/// maximum in the order they occur, 2·buckets values in all (the values themselves when
/// there are at most 2·buckets). Drawn at spacing duration/(2·buckets), it looks the same as
/// the full series at any width up to `buckets` pixels, so the worker sends it instead of a
/// long record.
pub fn envelope(values: &[f64], buckets: usize) -> Vec<f64> {
    if values.len() <= 2 * buckets || buckets == 0 {
        return values.to_vec();
    }
    let mut out = Vec::with_capacity(2 * buckets);
    for b in 0..buckets {
        let (start, end) = (
            part_edge(b, values.len(), buckets),
            part_edge(b + 1, values.len(), buckets),
        );
        let part = &values[start..end];
        let (mut lo, mut hi) = (0, 0);
        for (i, v) in part.iter().enumerate() {
            if *v < part[lo] {
                lo = i;
            }
            if *v > part[hi] {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(part[a]);
        out.push(part[b]);
    }
    out
}

/// Where part `b` of `len` values cut into `parts` equal parts starts: ⌊b·len/parts⌋, in u64
/// because b·len passes a 32-bit usize (wasm32) from 2³² (a 5·10⁷-sample series in 86 parts).
pub fn part_edge(b: usize, len: usize, parts: usize) -> usize {
    (b as u64 * len as u64 / parts as u64) as usize
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::charts::testutil::{assert_texts, count, gyro_like, render_ok, write_preview};
    use crate::charts::Role;

    /// The obvious implementation: per bin, scan the bin.
    fn brute_force(values: &[f64], columns: usize) -> Vec<MinMax> {
        let n = columns.min(values.len());
        let mut out = Vec::new();
        for b in 0..n {
            let first = b * values.len() / n;
            let end = (b + 1) * values.len() / n;
            let finite: Vec<f64> = values[first..end]
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .collect();
            if finite.is_empty() {
                continue;
            }
            let min = finite.iter().copied().fold(f64::INFINITY, f64::min);
            let max = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            out.push(MinMax {
                first,
                end,
                min,
                max,
            });
        }
        out
    }

    /// Deterministic pseudo-random values (xorshift), with some NaNs and infinities.
    fn noisy(len: usize, seed: u64) -> Vec<f64> {
        let mut s = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1;
        (0..len)
            .map(|i| {
                s ^= s << 13;
                s ^= s >> 7;
                s ^= s << 17;
                match s % 97 {
                    0 => f64::NAN,
                    1 => f64::INFINITY,
                    _ => (s % 10_000) as f64 / 100.0 - 50.0 + (i as f64).sin(),
                }
            })
            .collect()
    }

    #[test]
    fn decimation_matches_brute_force() {
        for len in [0, 1, 2, 3, 7, 10, 99, 100, 101, 640, 1000, 4097] {
            for columns in [0, 1, 2, 3, 5, 64, 100, 799, 900, 5000] {
                let v = noisy(len, (len * 7919 + columns) as u64);
                assert_eq!(
                    decimate_minmax(&v, columns),
                    brute_force(&v, columns),
                    "len {len}, columns {columns}"
                );
            }
        }
    }

    #[test]
    fn decimation_covers_every_sample_once() {
        let v: Vec<f64> = (0..1234).map(f64::from).collect();
        let bins = decimate_minmax(&v, 100);
        assert_eq!(bins.len(), 100);
        assert_eq!(bins[0].first, 0);
        assert_eq!(bins[99].end, 1234);
        assert!(bins.windows(2).all(|w| w[0].end == w[1].first));
    }

    #[test]
    fn short_series_keep_every_sample() {
        let v = [3.0, 1.0, 2.0];
        let bins = decimate_minmax(&v, 900);
        assert_eq!(bins.len(), 3);
        assert!(bins.iter().zip(v).all(|(b, x)| b.min == x && b.max == x));
    }

    #[test]
    fn all_nan_bins_split_the_line() {
        let v = [1.0, 2.0, f64::NAN, f64::NAN, 3.0, 4.0];
        let bins = decimate_minmax(&v, 3);
        assert_eq!(bins.len(), 2);
        let runs = envelope_runs(&bins, |k| k);
        assert_eq!(runs.len(), 2);
    }

    fn series(label: &str, values: &[f64], role: Role) -> Series {
        Series {
            label: label.into(),
            role,
            values: values.to_vec(),
        }
    }

    fn chart(title: &str, t0_s: f64, dt_s: f64, series: Vec<Series>) -> TimeseriesChart {
        TimeseriesChart {
            title: title.into(),
            t0_s,
            dt_s,
            series,
        }
    }

    #[test]
    fn draws_labels_legend_and_one_path_per_series() {
        let g1 = gyro_like(100_000, 1, 0.05, 0.002);
        let g2 = gyro_like(100_000, 2, 0.05, 0.002);
        let kf: Vec<f64> = g1
            .iter()
            .zip(&g2)
            .map(|(a, b)| 0.5 * (a + b) * 0.3)
            .collect();
        let all = vec![
            series("virtual gyro (Kalman)", &kf, Role::Kalman),
            series("gyro 1", &g1, Role::Gyro(0)),
            series("gyro 2", &g2, Role::Gyro(1)),
        ];
        let svg = render_ok(|a| draw_timeseries(a, &chart("Combined output", 0.0, 0.01, all)));
        write_preview("timeseries", &svg);
        assert_texts(
            &svg,
            &[
                "Combined output",
                "rate (°/s)",
                "time (s)",
                "gyro 1",
                "gyro 2",
                "virtual gyro (Kalman)",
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
    }

    #[test]
    fn edge_cases_draw_without_error() {
        let svg = render_ok(|a| draw_timeseries(a, &chart("", 0.0, 0.1, Vec::new())));
        write_preview("timeseries_empty", &svg);
        assert_texts(&svg, &["no data", "rate (°/s)"]);
        let nan = [f64::NAN; 10];
        let one = [2.5];
        let flat = [1.0; 50];
        let mixed = [1.0, f64::NAN, f64::INFINITY, 2.0, 3.0];
        for values in [&nan[..], &one[..], &flat[..], &mixed[..], &[][..]] {
            let s = vec![series("g", values, Role::Gyro(0))];
            render_ok(|a| draw_timeseries(a, &chart("t", 5.0, 0.1, s)));
        }
        let s = vec![series("g", &mixed, Role::Gyro(0))];
        let svg = render_ok(|a| draw_timeseries(a, &chart("", 0.0, 0.1, s)));
        assert_eq!(
            count(&svg, "polyline", style::GYRO_COLORS[0]),
            1,
            "1.0 alone is a dot"
        );
        let s = vec![series("g", &flat, Role::Gyro(0))];
        let err = crate::charts::testutil::render((900, 420), |a| {
            draw_timeseries(a, &chart("", 0.0, 0.0, s))
        });
        assert!(matches!(err, Err(ChartError::InvalidInput(_))));
    }

    #[test]
    fn envelope_keeps_every_bucket_extreme_in_order() {
        let values: Vec<f64> = (0..10_000)
            .map(|i| f64::from((i * 7919) % 1000) - 500.0)
            .collect();
        let env = envelope(&values, 100);
        assert_eq!(env.len(), 200);
        for b in 0..100 {
            let part = &values[b * 100..(b + 1) * 100];
            let lo = part.iter().cloned().fold(f64::INFINITY, f64::min);
            let hi = part.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
            let pair = [env[2 * b], env[2 * b + 1]];
            assert!(pair.contains(&lo) && pair.contains(&hi), "bucket {b}");
            let (ilo, ihi) = (
                part.iter().position(|&v| v == lo).unwrap(),
                part.iter().position(|&v| v == hi).unwrap(),
            );
            assert_eq!(
                pair[0],
                if ilo <= ihi { lo } else { hi },
                "order in bucket {b}"
            );
        }
        assert_eq!(envelope(&values[..150], 100), values[..150].to_vec());
    }
}
