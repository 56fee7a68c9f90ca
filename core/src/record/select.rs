//! The k-th smallest of values computed on the fly (a log's time steps, a channel's
//! differences), in [`f64::total_cmp`]'s order as a sort gives it, without an array of them.

/// The key of `x` in [`f64::total_cmp`]'s order, as an unsigned number.
pub(crate) fn order_key(x: f64) -> u64 {
    let bits = x.to_bits();
    if bits >> 63 == 1 {
        !bits
    } else {
        bits | 1 << 63
    }
}

/// The `f64` whose [`order_key`] is `key`.
pub(crate) fn from_order_key(key: u64) -> f64 {
    f64::from_bits(if key >> 63 == 1 {
        key & !(1 << 63)
    } else {
        !key
    })
}

/// Digit width of the radix selection, and how few candidates are copied and selected among.
const DIGIT_BITS: u32 = 16;
const COPIED: usize = 1 << DIGIT_BITS;

/// The `rank`-th smallest (0-based) of the values `values()` yields (the same on each call),
/// by radix selection on their order keys, 16 bits a pass, until at most 65 536 candidates
/// are left to copy and select among: at most five passes and 512 KiB of counts.
pub(crate) fn nth_smallest<I: Iterator<Item = f64>>(values: impl Fn() -> I, rank: usize) -> f64 {
    let mut rank = rank;
    let (mut prefix, mut fixed) = (0u64, 0u32);
    let mut counts = vec![0usize; 1 << DIGIT_BITS];
    let starts = |key: u64, prefix: u64, fixed: u32| fixed == 0 || key >> (64 - fixed) == prefix;
    while fixed < 64 {
        counts.fill(0);
        let shift = 64 - fixed - DIGIT_BITS;
        for key in values().map(order_key) {
            if starts(key, prefix, fixed) {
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
        if fixed < 64 && counts[digit] <= COPIED {
            let mut left: Vec<u64> = values()
                .map(order_key)
                .filter(|&key| starts(key, prefix, fixed))
                .collect();
            return from_order_key(*left.select_nth_unstable(rank).1);
        }
    }
    from_order_key(prefix)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fusion::kf::testutil::{normal, rng};
    use rand::RngExt;

    fn sorted_nth(v: &[f64], rank: usize) -> f64 {
        let mut s = v.to_vec();
        s.sort_by(f64::total_cmp);
        s[rank]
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
    fn every_rank_is_the_sorted_one() {
        // Few values (copied at once), and up to 300 000 (past the copy limit, so the passes
        // run): normal, a handful of distinct values (ties across the limit), values that
        // share their leading bits, and signed zeros.
        let mut r = rng(11);
        for n in [1, 2, 3, 10, 257, 70_000, 300_000] {
            let kinds: [Vec<f64>; 4] = [
                (0..n).map(|_| normal(&mut r)).collect(),
                (0..n).map(|_| f64::from(r.random_range(0..5u8))).collect(),
                (0..n).map(|_| 1.0 + 1e-9 * normal(&mut r)).collect(),
                (0..n)
                    .map(|k| if k % 3 == 0 { -0.0 } else { 0.0 })
                    .collect(),
            ];
            for v in &kinds {
                for rank in [0, n / 3, n / 2, n - 1] {
                    let got = nth_smallest(|| v.iter().copied(), rank);
                    assert_eq!(
                        got.to_bits(),
                        sorted_nth(v, rank).to_bits(),
                        "n {n}, rank {rank}"
                    );
                }
            }
        }
    }
}
