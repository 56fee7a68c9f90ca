//! The summation kernels behind every Allan estimator: the centred cumulative sum, and the
//! sums of second differences over many cluster sizes, in [`crate::record::sum`]'s order.

use crate::record::sum::{total, Partials, EMPTY, K_LANES};

/// Cluster sizes whose sums share one sweep over the cumulative sums (the sweep writes
/// the four lanes out).
const LANES: usize = 4;

/// Cumulative sum S_0 = 0, S_{k+1} = S_k + (y_k − `mean`): the angle θ_k/τ₀ without the
/// mean rate. A running sum, so S_k is the same however many cluster sizes read it.
pub(crate) fn centred_cumsum(y: &[f64], mean: f64) -> Vec<f64> {
    let mut s = Vec::with_capacity(y.len() + 1);
    let mut acc = 0.0;
    s.push(acc);
    for &v in y {
        acc += v - mean;
        s.push(acc);
    }
    s
}

/// [`centred_cumsum`] written over `y` (the same additions in the same order, so the
/// same bits): y_k becomes S_k, and S_M is pushed (no reallocation if `y` has room, as
/// the readers leave: `record::channel_capacity`).
pub(crate) fn centred_cumsum_in_place(y: &mut Vec<f64>, mean: f64) {
    let mut acc = 0.0;
    for v in y.iter_mut() {
        let x = *v;
        *v = acc;
        acc += x - mean;
    }
    y.reserve_exact(1);
    y.push(acc);
}

/// Second difference S_{k+2m} − 2S_{k+m} + S_k = m·(ȳ_{k+m} − ȳ_k) of the cumulative sum.
#[inline]
pub(crate) fn second_difference(s: &[f64], k: usize, m: usize) -> f64 {
    s[k + 2 * m] - 2.0 * s[k + m] + s[k]
}

/// Σ_k d_k(m)² over k = 0 … M − 2m (d the [`second_difference`] of `s`, M = len(s) − 1)
/// for each m of `ms` (ascending), in the fixed summation order.
pub(super) fn overlapping_sums(s: &[f64], ms: &[usize]) -> Vec<f64> {
    sweeps([s], ms)
}

/// Σ_k d¹_k(m)·d²_k(m) over k = 0 … M − 2m (d the second differences of `s1`, `s2`, of
/// equal length M + 1) for each m of `ms` (ascending), in the fixed summation order.
pub(super) fn cross_sums(s1: &[f64], s2: &[f64], ms: &[usize]) -> Vec<f64> {
    sweeps([s1, s2], ms)
}

/// Σ_k Π_c d^c_k(m) over the `C` (1 or 2) cumulative sums, for each m of `ms`, as
/// `sweeps_portable` (the tests' one-thread statement) sums them: its groups of [`LANES`] cluster sizes are independent sweeps, so they
/// run on every core ([`crate::par`]) and are put together in order, each in AVX where the
/// CPU has it ([`with_avx`]).
fn sweeps<const C: usize>(s: [&[f64]; C], ms: &[usize]) -> Vec<f64> {
    let groups: Vec<&[usize]> = ms.chunks(LANES).collect();
    crate::par::map_indexed(groups.len(), |g| sweep(s, groups[g]))
        .into_iter()
        .flatten()
        .collect()
}

/// One group's sweep ([`sweep_portable`]), in AVX where the CPU has it.
fn sweep<const C: usize>(s: [&[f64]; C], group: &[usize]) -> Vec<f64> {
    struct Sweep<'a, const C: usize>([&'a [f64]; C], &'a [usize]);
    impl<const C: usize> Kernel for Sweep<'_, C> {
        type Output = Vec<f64>;
        #[inline(always)]
        fn run(self) -> Vec<f64> {
            sweep_portable(self.0, self.1)
        }
    }
    with_avx(Sweep(s, group))
}

/// Work for [`with_avx`]: `run`, `#[inline(always)]`, compiles into the AVX code (a closure not).
pub(super) trait Kernel {
    type Output;
    fn run(self) -> Self::Output;
}

/// `k.run()`, compiled for AVX on x86-64 CPUs with it (the same operations, so bits: no FMA).
pub(super) fn with_avx<K: Kernel>(k: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        #[allow(unsafe_code)]
        // SAFETY: `avx` only needs AVX, which the CPU has (checked just above).
        return unsafe { avx(k) };
    }
    k.run()
}

/// `k.run()` compiled with AVX enabled.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn avx<K: Kernel>(k: K) -> K::Output {
    k.run()
}

/// Every group's [`sweep_portable`] in turn, on one thread: the statement of the order
/// [`overlapping_sums`] and [`cross_sums`] keep.
#[cfg(test)]
pub(super) fn sweeps_portable<const C: usize>(s: [&[f64]; C], ms: &[usize]) -> Vec<f64> {
    ms.chunks(LANES)
        .flat_map(|g| sweep_portable(s, g))
        .collect()
}

/// The sums of one group of up to [`LANES`] cluster sizes (ascending), which share one sweep
/// over the sums (they share the reads of S_k, and octave neighbours share more: 2m = m′),
/// [`K_LANES`] consecutive k at a time. The terms that only the smaller m of the group have
/// are summed one m at a time, `tail`.
#[inline(always)]
fn sweep_portable<const C: usize>(s: [&[f64]; C], group: &[usize]) -> Vec<f64> {
    let len = s[0].len() - 1;
    // A short last group repeats its largest m; the extra sums are dropped.
    let m: [usize; LANES] = core::array::from_fn(|i| group[i.min(group.len() - 1)]);
    // Terms every m of the group has, in whole blocks of K_LANES.
    let common = len - 2 * m[LANES - 1] + 1;
    let whole = common - common % K_LANES;
    // Slices of exactly `whole` values, so the loop below needs no bounds checks.
    let s0: [&[f64]; C] = core::array::from_fn(|c| &s[c][..whole]);
    let s1: [[&[f64]; C]; LANES] =
        core::array::from_fn(|i| core::array::from_fn(|c| &s[c][m[i]..][..whole]));
    let s2: [[&[f64]; C]; LANES] =
        core::array::from_fn(|i| core::array::from_fn(|c| &s[c][2 * m[i]..][..whole]));
    let mut acc = [EMPTY; LANES];
    for k0 in (0..whole).step_by(K_LANES) {
        let x0 = blocks(&s0, k0);
        // The lanes written out: as a loop over `LANES` the compiler keeps `acc` in
        // memory for C = 2 (measured 2× slower).
        let [p0, p1, p2, p3] = &mut acc;
        add_terms(p0, &x0, &blocks(&s1[0], k0), &blocks(&s2[0], k0));
        add_terms(p1, &x0, &blocks(&s1[1], k0), &blocks(&s2[1], k0));
        add_terms(p2, &x0, &blocks(&s1[2], k0), &blocks(&s2[2], k0));
        add_terms(p3, &x0, &blocks(&s1[3], k0), &blocks(&s2[3], k0));
    }
    for (p, &m) in acc.iter_mut().zip(group) {
        tail(p, s, m, whole, len - 2 * m + 1);
    }
    acc[..group.len()].iter().map(total).collect()
}

/// Adds the terms k = `from` … `to` − 1 of cluster size m to `p` (`from` a multiple of
/// [`K_LANES`], so partial j still takes the k ≡ j).
#[inline(always)]
fn tail<const C: usize>(p: &mut Partials, s: [&[f64]; C], m: usize, from: usize, to: usize) {
    let n = to - from;
    let whole = n - n % K_LANES;
    let at =
        |offset: usize| -> [&[f64]; C] { core::array::from_fn(|c| &s[c][from + offset..][..n]) };
    let (s0, s1, s2) = (at(0), at(m), at(2 * m));
    for k0 in (0..whole).step_by(K_LANES) {
        add_terms(p, &blocks(&s0, k0), &blocks(&s1, k0), &blocks(&s2, k0));
    }
    for k in whole..n {
        let d: [f64; C] = core::array::from_fn(|c| s2[c][k] - 2.0 * s1[c][k] + s0[c][k]);
        p[k % K_LANES] += d[0] * d[C - 1];
    }
}

/// Adds the [`K_LANES`] terms Π_c (x2 − 2·x1 + x0)_c, one per partial.
#[inline(always)]
fn add_terms<const C: usize>(
    p: &mut Partials,
    x0: &[&[f64; K_LANES]; C],
    x1: &[&[f64; K_LANES]; C],
    x2: &[&[f64; K_LANES]; C],
) {
    // Second differences of each sum across the K_LANES indices first, so that they
    // vectorise along the indices, not across the C sums.
    let d: [[f64; K_LANES]; C] =
        core::array::from_fn(|c| core::array::from_fn(|j| x2[c][j] - 2.0 * x1[c][j] + x0[c][j]));
    for j in 0..K_LANES {
        p[j] += d[0][j] * d[C - 1][j];
    }
}

/// The [`K_LANES`] values from `k0` on of each of the `C` sums.
#[inline(always)]
fn blocks<'a, const C: usize>(s: &[&'a [f64]; C], k0: usize) -> [&'a [f64; K_LANES]; C] {
    core::array::from_fn(|c| block(s[c], k0))
}

/// The [`K_LANES`] values of `s` from `k0` on.
#[inline(always)]
fn block(s: &[f64], k0: usize) -> &[f64; K_LANES] {
    s[k0..k0 + K_LANES].try_into().expect("K_LANES values")
}
