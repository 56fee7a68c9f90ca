//! A long series' min/max [`envelope`]: all a run keeps of a combined output, and what the page draws.

use super::part_edge;

/// Buckets of the min/max envelope of drawn time series (≥ the canvas width in pixels).
pub const ENVELOPE_BUCKETS: usize = 2048;

/// The indices of the first smallest and the first largest finite value of `part`.
pub fn extremes(part: &[f64]) -> Option<(usize, usize)> {
    let mut finite = part.iter().enumerate().filter(|(_, v)| v.is_finite());
    let first = finite.next()?;
    let (lo, hi) = finite.fold((first, first), |(lo, hi), p| {
        (
            if p.1 < lo.1 { p } else { lo },
            if p.1 > hi.1 { p } else { hi },
        )
    });
    Some((lo.0, hi.0))
}

/// The min/max envelope of `values` in `buckets` equal parts: for each part its minimum and
/// maximum in the order they occur, 2·buckets values in all (the values themselves when
/// there are at most 2·buckets). Drawn at spacing duration/(2·buckets), it looks the same as
/// the full series at any width up to `buckets` pixels.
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
        // A part without a finite value keeps its place (its first value twice).
        let (lo, hi) = extremes(part).unwrap_or((0, 0));
        out.push(part[lo.min(hi)]);
        out.push(part[lo.max(hi)]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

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
