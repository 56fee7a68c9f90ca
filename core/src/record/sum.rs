//! The summation order of a record's means and the Allan sums, fixed so native and wasm give
//! the same bits: a sum over k is kept as [`K_LANES`] partial sums, partial j taking the
//! terms with k ≡ j (mod [`K_LANES`]) in increasing k, and the partials are added as
//! (p₀ + p₁) + (p₂ + p₃). That order lets the compiler keep the partials in SIMD registers
//! and hides the latency of the add that bounds a single running sum. [`lane_sum_of`] is the
//! plain, one-term-at-a-time statement of the order; the fast sweeps are tested bit-identical.

/// Interleaved partial sums per sum (see the module docs).
pub(crate) const K_LANES: usize = 4;
// `total` adds exactly four partials.
const _: () = assert!(K_LANES == 4);

/// Partial sums of one sum, one per residue k mod [`K_LANES`].
pub(crate) type Partials = [f64; K_LANES];

/// −0.0 is where `Iterator::sum` starts for f64 (so an empty sum is −0.0).
pub(crate) const EMPTY: Partials = [-0.0; K_LANES];

/// Total of the partials, in the fixed order (p₀ + p₁) + (p₂ + p₃).
#[inline]
pub(crate) fn total(p: &Partials) -> f64 {
    (p[0] + p[1]) + (p[2] + p[3])
}

/// Σ_k term(k) for k in 0..n in the fixed summation order, one term at a time: the
/// reference the fast kernels must reproduce bit for bit.
pub(crate) fn lane_sum_of(n: usize, term: impl Fn(usize) -> f64) -> f64 {
    let mut p = EMPTY;
    for k in 0..n {
        p[k % K_LANES] += term(k);
    }
    total(&p)
}

/// Σ y in the fixed order and the largest |y_k|, in one pass. Only a NaN or ±∞ sample makes
/// the sum non-finite while max |y_k| · len(y) is finite (the maximum skips NaN).
pub(crate) fn sum_and_peak(y: &[f64]) -> (f64, f64) {
    let mut p = EMPTY;
    let mut largest = [0.0f64; K_LANES];
    let mut chunks = y.chunks_exact(K_LANES);
    for c in &mut chunks {
        for j in 0..K_LANES {
            p[j] += c[j];
            // Not f64::max: this form compiles to one SIMD max; NaN is caught by the sum.
            if c[j].abs() > largest[j] {
                largest[j] = c[j].abs();
            }
        }
    }
    for (j, &v) in chunks.remainder().iter().enumerate() {
        p[j] += v;
        if v.abs() > largest[j] {
            largest[j] = v.abs();
        }
    }
    let peak = largest.iter().fold(0.0f64, |m, &a| m.max(a));
    (total(&p), peak)
}

#[cfg(test)]
pub(crate) fn sum_and_bounded(y: &[f64], max_abs: f64) -> (f64, bool) {
    let (sum, peak) = sum_and_peak(y);
    (sum, sum.is_finite() && peak <= max_abs)
}
