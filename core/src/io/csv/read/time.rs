//! The time column: its stamps as they are read, and the lines the rows came from (kept
//! only where a row does not follow on the next line).

/// Time stamps in row order and the 1-based line of each.
///
/// Lines are stored as runs: a run starts at a row whose line is not the previous row's
/// line + 1 (after a comment, a blank line or a dropped row), so a file without such lines
/// keeps one pair, not a line number per row.
#[derive(Default)]
pub(super) struct TimeStamps {
    times: Vec<f64>,
    /// (first row of the run, its line), rows ascending.
    runs: Vec<(usize, usize)>,
    /// Rows marked.
    rows: usize,
}

impl TimeStamps {
    pub(super) fn with_capacity(rows: usize) -> TimeStamps {
        TimeStamps {
            times: Vec::with_capacity(rows),
            runs: Vec::new(),
            rows: 0,
        }
    }

    /// Room for `rows` stamps in all.
    pub(super) fn reserve(&mut self, rows: usize) {
        self.times
            .reserve_exact(rows.saturating_sub(self.times.len()));
    }

    pub(super) fn push(&mut self, time: f64, line: usize) {
        self.times.push(time);
        self.mark(line);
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

    /// The stamps as read, in row order.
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

/// The key of `x` in [`f64::total_cmp`]'s order, as an unsigned number.
fn order_key(x: f64) -> u64 {
    let bits = x.to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    }
}

/// The `f64` whose [`order_key`] is `key`.
fn from_order_key(key: u64) -> f64 {
    f64::from_bits(if key >> 63 == 1 {
        key & !(1 << 63)
    } else {
        !key
    })
}

/// Digit width of the radix selection.
const DIGIT_BITS: u32 = 16;

/// The median step of `times` (at least 2 stamps): the ⌊(n−1)/2⌋-th smallest of the n − 1
/// steps `times[k+1] − times[k]` in [`f64::total_cmp`]'s order, as a sort would give.
///
/// Found by radix selection on the steps' order keys, 16 bits at a time: each pass counts
/// the steps whose key starts with the digits fixed so far, computing them again from the
/// stamps, so no array of steps is made: four passes over the stamps and 512 KiB of counts
/// (more than an array of steps for files under 64 Ki rows, where either is small).
pub(crate) fn median_step(times: &[f64]) -> f64 {
    let steps = || times.windows(2).map(|w| w[1] - w[0]);
    let mut rank = (times.len() - 1) / 2;
    let (mut prefix, mut fixed) = (0u64, 0u32);
    let mut counts = vec![0usize; 1 << DIGIT_BITS];
    while fixed < 64 {
        counts.fill(0);
        let shift = 64 - fixed - DIGIT_BITS;
        for s in steps() {
            let key = order_key(s);
            if fixed == 0 || key >> (64 - fixed) == prefix {
                counts[((key >> shift) & 0xFFFF) as usize] += 1;
            }
        }
        let mut digit = 0;
        while rank >= counts[digit] {
            rank -= counts[digit];
            digit += 1;
        }
        prefix = prefix << DIGIT_BITS | digit as u64;
        fixed += DIGIT_BITS;
    }
    from_order_key(prefix)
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
    fn order_keys_sort_as_total_cmp() {
        let xs = [
            f64::NEG_INFINITY,
            -1e300,
            -1.0,
            -f64::MIN_POSITIVE,
            -0.0,
            0.0,
            5e-324,
            1.0,
            f64::INFINITY,
            f64::NAN,
        ];
        for a in xs {
            assert_eq!(from_order_key(order_key(a)).to_bits(), a.to_bits(), "{a}");
            assert_eq!(
                from_order_key(order_key(-a)).to_bits(),
                (-a).to_bits(),
                "{}",
                -a
            );
            for b in xs {
                assert_eq!(order_key(a).cmp(&order_key(b)), a.total_cmp(&b), "{a} {b}");
            }
        }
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
            col.push(k as f64, l);
        }
        assert_eq!(col.runs, vec![(0, 2), (3, 7), (5, 10), (8, 20)]);
        for (k, &l) in lines.iter().enumerate() {
            assert_eq!(col.line(k), l);
        }
    }
}
