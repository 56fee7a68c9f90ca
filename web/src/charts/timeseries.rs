//! Long time series reduced for drawing: the worker's min/max [`envelope`] of a record, and
//! the drawing's decimation to pixel columns ([`decimate_minmax`]), joined into one polyline
//! per series.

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
            let (lo, hi) = gyroarray::record::extremes(&values[first..end])?;
            let (min, max) = (values[first + lo], values[first + hi]);
            Some(MinMax {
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

pub use gyroarray::record::{envelope, part_edge};

#[cfg(test)]
mod tests {
    use super::*;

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
}
