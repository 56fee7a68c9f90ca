//! The time column: its stamps as they are read, and the lines the rows came from (kept
//! only where a row does not follow on the next line).

use super::decimal::{parse_f64, parse_i64};
use crate::io::timing::nth_step;

/// Time stamps in row order, counted from the first one's whole part, and the 1-based
/// line of each.
///
/// A Unix time in ns (1.4·10¹⁸) as one float64 is only good to 256 ns, and in s (1.4·10⁹) to
/// 0.24 µs: the steps of a 400 Hz log would come out in multiples of that. So the whole part
/// of each stamp is taken from its text as an integer and the first one's subtracted before
/// the stamp becomes a float, which keeps every step to the last digit written.
///
/// Lines are stored as runs: a run starts at a row whose line is not the previous row's
/// line + 1 (after a comment, a blank line or a dropped row), so a file without such lines
/// keeps one pair, not a line number per row.
#[derive(Default)]
pub(super) struct TimeStamps {
    /// Each stamp less [`TimeStamps::origin`], in the column's unit.
    times: Vec<f64>,
    /// The whole part of the first stamp, in the column's unit.
    origin: Option<i64>,
    /// (first row of the run, its line), rows ascending.
    runs: Vec<(usize, usize)>,
    /// Rows marked.
    rows: usize,
}

impl TimeStamps {
    pub(super) fn with_capacity(rows: usize) -> TimeStamps {
        TimeStamps {
            times: Vec::with_capacity(rows),
            origin: None,
            runs: Vec::new(),
            rows: 0,
        }
    }

    /// Room for `rows` stamps in all.
    pub(super) fn reserve(&mut self, rows: usize) {
        self.times
            .reserve_exact(rows.saturating_sub(self.times.len()));
    }

    /// Adds a stamp written as a plain decimal, split by [`whole_part`], on `line`.
    pub(super) fn push_whole(&mut self, (whole, fraction): (i64, f64), line: usize) {
        let origin = *self.origin.get_or_insert(whole);
        // Exact while the difference is below 2⁵³ units.
        self.times
            .push(whole.wrapping_sub(origin) as f64 + fraction);
        self.mark(line);
    }

    /// Adds a stamp in another form (an exponent), whose value is `time`, on `line`.
    pub(super) fn push_float(&mut self, time: f64, line: usize) {
        let origin = *self.origin.get_or_insert(if time.abs() < 9e18 {
            time.trunc() as i64
        } else {
            0
        });
        self.times.push(time - origin as f64);
        self.mark(line);
    }

    /// The whole part of the first stamp, in the column's unit (0 before any).
    pub(super) fn origin(&self) -> f64 {
        self.origin.map_or(0.0, |o| o as f64)
    }

    /// Notes that the next row is on `line`, without a stamp.
    pub(super) fn mark(&mut self, line: usize) {
        let row = self.rows;
        let follows = self
            .runs
            .last()
            .is_some_and(|&(r, l)| l + (row - r) == line);
        if !follows {
            self.runs.push((row, line));
        }
        self.rows += 1;
    }

    /// The line of row `row`.
    fn line(&self, row: usize) -> usize {
        let run = self.runs.partition_point(|&(r, _)| r <= row) - 1;
        let (r, l) = self.runs[run];
        l + (row - r)
    }

    /// The stamps less [`TimeStamps::origin`], in row order.
    pub(super) fn values(&self) -> &[f64] {
        &self.times
    }

    /// The stamps, given up.
    pub(super) fn take_values(&mut self) -> Vec<f64> {
        core::mem::take(&mut self.times)
    }

    /// The line of row `row`.
    pub(super) fn line_of(&self, row: usize) -> usize {
        self.line(row)
    }
}

/// A decimal `[+-]digits[.digits]` whose whole part fits an `i64`, as that whole part and
/// the signed fraction (`-12.25` → (−12, −0.25)); `None` for any other form (exponents), whose
/// float value is used as it is.
pub(super) fn whole_part(text: &str) -> Option<(i64, f64)> {
    let (int, frac) = text.split_once('.').unwrap_or((text, ""));
    let digits = int.strip_prefix(['-', '+']).unwrap_or(int);
    let plain = |d: &str| d.bytes().all(|b| b.is_ascii_digit());
    if !(plain(digits) && plain(frac)) || (digits.is_empty() && frac.is_empty()) {
        return None;
    }
    let whole: i64 = if digits.is_empty() {
        0
    } else {
        parse_i64(int)?
    };
    let negative = int.starts_with('-');
    let fraction = if frac.is_empty() {
        0.0
    } else {
        // `.digits`, as Rust's float grammar allows.
        let f = parse_f64(&text[int.len()..])?;
        if negative {
            -f
        } else {
            f
        }
    };
    Some((whole, fraction))
}

/// The median step of `times` (at least 2 stamps): the ⌊(n−1)/2⌋-th smallest of its n − 1
/// steps `times[k+1] − times[k]` ([`nth_step`]).
pub(crate) fn median_step(times: &[f64]) -> f64 {
    nth_step(times, (times.len() - 1) / 2)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn sorted_median(times: &[f64]) -> f64 {
        let mut steps: Vec<f64> = times.windows(2).map(|w| w[1] - w[0]).collect();
        steps.sort_by(f64::total_cmp);
        steps[(times.len() - 1) / 2]
    }

    #[test]
    fn median_step_of_hand_cases() {
        assert_eq!(median_step(&[0.0, 0.5]), 0.5);
        assert_eq!(median_step(&[0.0, 1.0, 3.0, 3.5]), 1.0);
        assert_eq!(
            median_step(&[0.0, 0.1, 0.2, 0.3]).to_bits(),
            sorted_median(&[0.0, 0.1, 0.2, 0.3]).to_bits()
        );
        // Equal steps, a repeat (0), a decrease and NaN.
        let times = [1.0, 2.0, 3.0, 3.0, 2.5, f64::NAN, 4.0, 5.0];
        assert_eq!(
            median_step(&times).to_bits(),
            sorted_median(&times).to_bits()
        );
    }

    #[test]
    fn stamps_keep_their_steps_to_the_last_digit() {
        let mut t = TimeStamps::default();
        // EuRoC ns stamps: as one float64 each, steps come in multiples of 256 ns.
        for (k, text) in [
            "1403636579758555392",
            "1403636579761055404",
            "1403636579763555391",
        ]
        .iter()
        .enumerate()
        {
            t.push_whole(whole_part(text).unwrap(), k + 2);
        }
        assert_eq!(t.origin(), 1403636579758555392.0);
        assert_eq!(t.values(), [0.0, 2_500_012.0, 4_999_999.0]);
        // Seconds with 9 decimals, a sign, and forms without a whole part or with an exponent.
        let mut s = TimeStamps::default();
        for (k, text) in [
            "1403636579.758555392",
            "1403636579.761055404",
            "+1403636579.7635",
            "1.4036365797660554e9",
        ]
        .iter()
        .enumerate()
        {
            match whole_part(text) {
                Some(w) => s.push_whole(w, k + 1),
                None => s.push_float(text.parse().unwrap(), k + 1),
            }
        }
        let v = s.values();
        assert_eq!(s.origin(), 1403636579.0);
        assert!((v[1] - v[0] - 0.002500012).abs() < 1e-15, "{}", v[1] - v[0]);
        assert!((v[2] - 0.7635).abs() < 1e-15);
        assert!((v[3] - 0.7660554).abs() < 1e-6);
        assert_eq!(whole_part("-0.25"), Some((0, -0.25)));
        assert_eq!(whole_part("-.5"), Some((0, -0.5)));
        assert_eq!(whole_part("7."), Some((7, 0.0)));
        assert_eq!(whole_part("1e3"), None);
        assert_eq!(whole_part("99999999999999999999"), None);
    }

    proptest! {
        #[test]
        fn median_step_is_the_sorted_median(
            times in prop::collection::vec(
                prop_oneof![
                    -1e6f64..1e6,
                    (0u32..50).prop_map(|k| f64::from(k) * 0.1),
                    Just(f64::NAN),
                    Just(f64::INFINITY),
                    Just(-0.0),
                ],
                2..300,
            )
        ) {
            prop_assert_eq!(median_step(&times).to_bits(), sorted_median(&times).to_bits());
        }
    }

    #[test]
    fn lines_come_back_from_their_runs() {
        let lines = [2, 3, 4, 7, 8, 10, 11, 12, 20];
        let mut col = TimeStamps::with_capacity(lines.len());
        for (k, &l) in lines.iter().enumerate() {
            col.push_float(k as f64, l);
        }
        assert_eq!(col.runs, vec![(0, 2), (3, 7), (5, 10), (8, 20)]);
        for (k, &l) in lines.iter().enumerate() {
            assert_eq!(col.line(k), l);
        }
    }
}
