//! The dominant power-law noise at one τ, by the lag-1 autocorrelation (W. J. Riley and
//! C. A. Greenhall, "Power law noise identification using the lag 1 autocorrelation", Proc.
//! 18th EFTF, 2004; allantools' `autocorr_noise_id` with phase data).
//!
//! At cluster size m the phase (the cumulative angle, the centred cumulative sum of the rates)
//! is decimated to every m-th point and its least-squares quadratic removed. Then, with
//! d = 0: r₁ is the lag-1 autocorrelation of the series and δ = r₁/(1 + r₁); if δ < ¼ or
//! d = d_max = 2 (the Allan variance's two differences), the phase exponent is
//! β = −2(δ + d) and α = β + 2, rounded as α = −round(2δ) − 2d + 2; otherwise the series is
//! differenced and d grows by one. Riley and Greenhall ask for at least 30 points; fewer give
//! no answer here.
//!
//! A record with gaps: each gap-free stretch is decimated, detrended and differenced on its
//! own (no difference spans a gap), and r₁ pools the stretches: Σ over stretches of the
//! lag-1 products about each stretch's mean, over the sum of its squares. The 30 points are
//! asked of each stretch used, and shorter stretches are left out: the quadratic removed
//! from a few points takes the slow part of the noise with it, and the residuals of a
//! random-walk rate over 10 to 15 points looked like white phase noise (measured), whose
//! EDF was 580 times larger. With one stretch this is the published method.
//!
//! Sums in [`crate::record::sum`]'s order (native and wasm agree to the bit), all m per pass.

use core::ops::Range;

use super::sums::{with_avx, Kernel};
use crate::record::sum::{total, Partials, EMPTY, K_LANES};

/// Points taken at a time (a multiple of [`K_LANES`]).
const BLOCK: usize = 256;

/// Points the identification needs at one τ, in each stretch it uses (Riley and Greenhall).
pub(crate) const MIN_POINTS: usize = 30;

/// Differences of the phase the Allan variance takes.
const D_MAX: usize = 2;

/// What the identification found at one τ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lag1 {
    /// α = −round(2δ) − 2d + 2, not yet held to the types with an EDF (it can be ±3).
    pub(crate) alpha: i32,
    /// α = −2(δ + d) + 2 before rounding.
    pub(crate) alpha_real: f64,
    /// Differences taken.
    pub(crate) d: usize,
    /// δ = r₁/(1 + r₁) of the last series.
    pub(crate) delta: f64,
}

/// One stretch's phase at cluster size m, decimated and without its quadratic.
struct Decimated<'a> {
    s: &'a [f64],
    start: usize,
    m: usize,
    n: usize,
    mid: f64,
    c: [f64; 3],
    p2_offset: f64,
}

impl<'a> Decimated<'a> {
    /// The points s[a], s[a + m], … of the stretch `samples` (its sum over s[a ..= b]); their
    /// quadratic projects on 1, t, t² − mean(t²), t = j − (n − 1)/2 ([`abscissa_moments`]).
    fn new(s: &'a [f64], samples: &Range<usize>, m: usize) -> Decimated<'a> {
        let n = (samples.end - samples.start) / m + 1;
        Decimated {
            s,
            start: samples.start,
            m,
            n,
            mid: 0.5 * (n as f64 - 1.0),
            c: [0.0; 3],
            p2_offset: abscissa_moments(n)[0],
        }
    }

    fn set_fit(&mut self, [sx, sx1, sx2]: [f64; 3]) {
        let [_, s11, s22] = abscissa_moments(self.n);
        let ratio = |num: f64, den: f64| if den > 0.0 { num / den } else { 0.0 };
        self.c = [sx / self.n as f64, ratio(sx1, s11), ratio(sx2, s22)];
    }

    fn x(&self, j: usize) -> f64 {
        self.s[self.start + j * self.m]
    }

    fn t(&self, j: usize) -> f64 {
        j as f64 - self.mid
    }

    /// t at the K_LANES points from j0 on; + K_LANES gives the next ones exactly.
    #[inline(always)]
    fn t_lanes(&self, j0: usize) -> [f64; K_LANES] {
        core::array::from_fn(|l| self.t(j0 + l))
    }

    #[inline(always)]
    fn residual(&self, x: f64, t: f64) -> f64 {
        x - self.c[0] - self.c[1] * t - self.c[2] * (t * t - self.p2_offset)
    }

    fn sample_of(&self, j0: usize) -> usize {
        self.start + j0 * self.m
    }

    /// The points j0, j0 + 1, … (up to [`BLOCK`]): in place at m = 1, else copied to `buf`.
    #[inline(always)]
    fn block<'b>(&'b self, j0: usize, buf: &'b mut [f64; BLOCK]) -> &'b [f64] {
        let len = BLOCK.min(self.n - j0);
        let from = self.sample_of(j0);
        if self.m == 1 {
            return &self.s[from..][..len];
        }
        for (b, &x) in buf[..len]
            .iter_mut()
            .zip(self.s[from..].iter().step_by(self.m))
        {
            *b = x;
        }
        &buf[..len]
    }

    /// Adds the block from point j0 to the fit's sums Σ x, Σ x·t, Σ x·(t² − mean(t²)).
    #[inline(always)]
    fn fit_block(&self, j0: usize, p: &mut [Partials; 3]) {
        let off = self.p2_offset;
        let mut buf = [0.0; BLOCK];
        let x = self.block(j0, &mut buf);
        let mut t = self.t_lanes(j0);
        let mut chunks = x.chunks_exact(K_LANES);
        for c in &mut chunks {
            for l in 0..K_LANES {
                add_fit(p, l, c[l], t[l], off);
            }
            t = t.map(|t| t + K_LANES as f64);
        }
        for (l, &x) in chunks.remainder().iter().enumerate() {
            add_fit(p, l, x, t[l], off);
        }
    }

    /// Adds the block from j0 to each level's Σv, Σv², Σ v_j v_{j−1}; `carry`: the last 3 e.
    #[inline(always)]
    fn lag1_block(&self, j0: usize, acc: &mut [[Partials; 3]; D_MAX + 1], carry: &mut [f64; 3]) {
        let mut buf = [0.0; BLOCK];
        let x = self.block(j0, &mut buf);
        let mut e = [0.0; BLOCK + 3];
        e[..3].copy_from_slice(carry);
        let mut t = self.t_lanes(j0);
        let mut chunks = x.chunks_exact(K_LANES);
        for (c, e) in (&mut chunks).zip(e[3..].chunks_exact_mut(K_LANES)) {
            for l in 0..K_LANES {
                e[l] = self.residual(c[l], t[l]);
            }
            t = t.map(|t| t + K_LANES as f64);
        }
        let done = x.len() - chunks.remainder().len();
        for (l, &x) in chunks.remainder().iter().enumerate() {
            e[3 + done + l] = self.residual(x, t[l]);
        }
        let head = if j0 == 0 { K_LANES.min(x.len()) } else { 0 };
        let whole = head + (x.len() - head) / K_LANES * K_LANES;
        for i in 0..head {
            add_point(acc, i, j0 + i, &e[i..i + 4]);
        }
        for i in (head..whole).step_by(K_LANES) {
            add_block(acc, &e[i..i + K_LANES + 3]);
        }
        for i in whole..x.len() {
            add_point(acc, i % K_LANES, j0 + i, &e[i..i + 4]);
        }
        carry.copy_from_slice(&e[x.len()..x.len() + 3]);
    }

    /// (Σ lag-1 products, Σ squares) about the mean of the residuals differenced d times, entry
    /// d, from [`Self::lag1_block`]'s sums (terms at j ≥ d, j > d): `lag1_sums_plain`'s bits.
    fn lag1_sums(&self, acc: &[[Partials; 3]; D_MAX + 1]) -> [(f64, f64); D_MAX + 1] {
        let n = self.n;
        debug_assert!(n > D_MAX);
        let r: Vec<f64> = [0, 1, 2, n - 3, n - 2, n - 1]
            .iter()
            .map(|&j| self.residual(self.x(j), self.t(j)))
            .collect();
        let ends = [
            (r[0], r[5]),
            (r[1] - r[0], r[5] - r[4]),
            ((r[2] - r[1]) - (r[1] - r[0]), (r[5] - r[4]) - (r[4] - r[3])),
        ];
        core::array::from_fn(|d| {
            let [sum, squares, products] = acc[d].map(|p| total(&p));
            let (first, last) = ends[d];
            let len = (n - d) as f64;
            let mean = sum / len;
            (
                products - mean * (2.0 * sum - first - last) + (len - 1.0) * mean * mean,
                squares - mean * sum,
            )
        })
    }
}

enum Block<'p, 'a> {
    Fit(&'p Decimated<'a>, usize, &'p mut [Partials; 3]),
    Lag1(
        &'p Decimated<'a>,
        usize,
        &'p mut [[Partials; 3]; D_MAX + 1],
        &'p mut [f64; 3],
    ),
}

impl Kernel for Block<'_, '_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        match self {
            Block::Fit(d, j0, p) => d.fit_block(j0, p),
            Block::Lag1(d, j0, acc, carry) => d.lag1_block(j0, acc, carry),
        }
    }
}

const CHUNK: usize = 1 << 14;

/// `block(i, j0)` for each part's blocks in order, those in one [`CHUNK`] of samples together.
fn stream(parts: &[Decimated<'_>], mut block: impl FnMut(usize, usize)) {
    let mut next = vec![0; parts.len()];
    let mut end = 0;
    while next.iter().zip(parts).any(|(&j0, d)| j0 < d.n) {
        end += CHUNK;
        for (i, d) in parts.iter().enumerate() {
            while next[i] < d.n && d.sample_of(next[i]) < end {
                block(i, next[i]);
                next[i] += BLOCK;
            }
        }
    }
}

/// [`Decimated::lag1_sums`] of each of `parts` (their fits set on the way), in two passes.
fn sums_of(parts: &mut [Decimated<'_>]) -> Vec<[(f64, f64); D_MAX + 1]> {
    let mut fit = vec![[EMPTY; 3]; parts.len()];
    stream(parts, |i, j0| {
        with_avx(Block::Fit(&parts[i], j0, &mut fit[i]))
    });
    for (d, p) in parts.iter_mut().zip(&fit) {
        d.set_fit(p.map(|p| total(&p)));
    }
    let mut lag1 = vec![([[EMPTY; 3]; D_MAX + 1], [0.0; 3]); parts.len()];
    stream(parts, |i, j0| {
        let (acc, carry) = &mut lag1[i];
        with_avx(Block::Lag1(&parts[i], j0, acc, carry));
    });
    parts
        .iter()
        .zip(&lag1)
        .map(|(d, (acc, _))| d.lag1_sums(acc))
        .collect()
}

/// [mean(t²), Σt², Σ(t² − mean(t²))²] over n points: (n²−1)/12, n(n²−1)/12, n(n²−1)(n²−4)/180.
fn abscissa_moments(n: usize) -> [f64; 3] {
    let (nf, n2) = (n as f64, n as f64 * n as f64);
    let mean = (n2 - 1.0) / 12.0;
    [mean, nf * mean, nf * (n2 - 1.0) * (n2 - 4.0) / 180.0]
}

#[inline(always)]
fn add_fit(p: &mut [Partials; 3], l: usize, x: f64, t: f64, p2_offset: f64) {
    p[0][l] += x;
    p[1][l] += x * t;
    p[2][l] += x * (t * t - p2_offset);
}

/// Each level's (v_j, v_{j−1}) from the residuals `w` = e_{j−3} … e_j.
#[inline(always)]
fn levels(w: &[f64]) -> [(f64, f64); D_MAX + 1] {
    let (e3, e2, e1, e0) = (w[0], w[1], w[2], w[3]);
    let (v1, v1p, v1pp) = (e0 - e1, e1 - e2, e2 - e3);
    [(e0, e1), (v1, v1p), (v1 - v1p, v1p - v1pp)]
}

/// Adds point j's defined terms to lane `l`; `w` = e_{j−3} … e_j.
fn add_point(acc: &mut [[Partials; 3]; D_MAX + 1], l: usize, j: usize, w: &[f64]) {
    for (d, (a, (v, prev))) in acc.iter_mut().zip(levels(w)).enumerate() {
        if j >= d {
            a[0][l] += v;
            a[1][l] += v * v;
        }
        if j > d {
            a[2][l] += prev * v;
        }
    }
}

/// Adds [`K_LANES`] points' terms, all defined; `w` = e from three before the first on.
#[inline(always)]
fn add_block(acc: &mut [[Partials; 3]; D_MAX + 1], w: &[f64]) {
    let lv: [[(f64, f64); D_MAX + 1]; K_LANES] = core::array::from_fn(|l| levels(&w[l..l + 4]));
    for (d, a) in acc.iter_mut().enumerate() {
        for (l, lv) in lv.iter().enumerate() {
            let (v, prev) = lv[d];
            a[0][l] += v;
            a[1][l] += v * v;
            a[2][l] += prev * v;
        }
    }
}

/// The noise at each m of `ms`, as alone, from the centred cumulative sum `s` over `stretches`:
/// `None` where no stretch has [`MIN_POINTS`] points or the series has no variation.
pub(super) fn identify_all(
    s: &[f64],
    stretches: &[Range<usize>],
    ms: &[usize],
) -> Vec<Option<Lag1>> {
    let mut parts: Vec<Decimated<'_>> = ms
        .iter()
        .flat_map(|&m| {
            stretches
                .iter()
                .filter(move |r| (r.end - r.start) / m + 1 >= MIN_POINTS)
                .map(move |r| Decimated::new(s, r, m))
        })
        .collect();
    let sums = sums_of(&mut parts);
    ms.iter()
        .map(|&m| {
            let of_m: Vec<_> = parts
                .iter()
                .zip(&sums)
                .filter(|(d, _)| d.m == m)
                .map(|(_, s)| *s)
                .collect();
            lag1_of(&of_m)
        })
        .collect()
}

#[cfg(test)]
pub(super) fn identify(s: &[f64], stretches: &[Range<usize>], m: usize) -> Option<Lag1> {
    identify_all(s, stretches, &[m])[0]
}

fn lag1_of(sums: &[[(f64, f64); D_MAX + 1]]) -> Option<Lag1> {
    if sums.is_empty() {
        return None;
    }
    for d in 0..=D_MAX {
        let (products, squares) = sums.iter().fold((0.0, 0.0), |(a, b), p| {
            let (pa, pb) = p[d];
            (a + pa, b + pb)
        });
        let r1 = products / squares;
        if !(squares > 0.0 && r1.is_finite()) {
            return None;
        }
        let delta = r1 / (1.0 + r1);
        if delta < 0.25 || d == D_MAX {
            let d_f = d as f64;
            // A float-to-int cast saturates: δ → −∞ (r₁ = −1) gives the largest α.
            let alpha = (-libm::round(2.0 * delta) - 2.0 * d_f + 2.0) as i32;
            return Some(Lag1 {
                alpha,
                alpha_real: -2.0 * (delta + d_f) + 2.0,
                d,
                delta,
            });
        }
    }
    unreachable!("d = D_MAX returns")
}

#[cfg(test)]
mod tests {
    // Lists of one stretch, `[0..len]`, are meant.
    #![allow(clippy::single_range_in_vec_init)]
    use super::*;
    use crate::analysis::allan::sums::centred_cumsum;
    use crate::analysis::allan::testdata::{random_walk, white};
    use crate::record::sum::lane_sum_of;

    fn id(y: &[f64], m: usize) -> Option<Lag1> {
        let mean = y.iter().sum::<f64>() / y.len() as f64;
        identify(&centred_cumsum(y, mean), &[0..y.len()], m)
    }

    /// [`Decimated::lag1_sums`] at level d one term at a time (−0.0 adds nothing).
    fn lag1_sums_plain(p: &Decimated<'_>, d: usize) -> (f64, f64) {
        let e: Vec<f64> = (0..p.n).map(|j| p.residual(p.x(j), p.t(j))).collect();
        let v = |j: usize| match d {
            0 => e[j],
            1 => e[j] - e[j - 1],
            _ => (e[j] - e[j - 1]) - (e[j - 1] - e[j - 2]),
        };
        let sum = lane_sum_of(p.n, |j| if j >= d { v(j) } else { -0.0 });
        let squares = lane_sum_of(p.n, |j| if j >= d { v(j) * v(j) } else { -0.0 });
        let products = lane_sum_of(p.n, |j| if j > d { v(j - 1) * v(j) } else { -0.0 });
        let (first, last, len) = (v(d), v(p.n - 1), (p.n - d) as f64);
        let mean = sum / len;
        (
            products - mean * (2.0 * sum - first - last) + (len - 1.0) * mean * mean,
            squares - mean * sum,
        )
    }

    #[test]
    fn fast_sums_give_the_plain_ones_to_the_bit() {
        // Lengths about the block and lane sizes; m = 1 is read in place, larger m copied.
        let y = random_walk(5_000, 1.0, 22);
        let mean = y.iter().sum::<f64>() / y.len() as f64;
        let s = centred_cumsum(&y, mean);
        for (stretch, ms) in [
            (0..5_000, &[1, 2, 7, 64, 100][..]),
            (1_234..4_321, &[1, 3][..]),
            (0..29, &[1][..]),
            (7..7 + BLOCK, &[1][..]),
            (0..BLOCK + 2, &[1, 2][..]),
            (0..BLOCK * 2 + 1, &[1][..]),
        ] {
            for &m in ms {
                let mut parts = [Decimated::new(&s, &stretch, m)];
                let sums = sums_of(&mut parts)[0];
                let p = &parts[0];
                let mut plain = Decimated::new(&s, &stretch, m);
                plain.set_fit([
                    lane_sum_of(p.n, |j| p.x(j)),
                    lane_sum_of(p.n, |j| p.x(j) * p.t(j)),
                    lane_sum_of(p.n, |j| p.x(j) * (p.t(j) * p.t(j) - p.p2_offset)),
                ]);
                assert_eq!(
                    p.c.map(f64::to_bits),
                    plain.c.map(f64::to_bits),
                    "{stretch:?} m {m}"
                );
                for (d, &got) in sums.iter().enumerate() {
                    let want = lag1_sums_plain(p, d);
                    assert_eq!(
                        (got.0.to_bits(), got.1.to_bits()),
                        (want.0.to_bits(), want.1.to_bits()),
                        "{stretch:?} m {m} d {d}"
                    );
                }
            }
        }
    }

    #[test]
    fn cluster_sizes_found_together_are_each_found_alone() {
        let y = white(40_000, 1.0, 31);
        let s = centred_cumsum(&y, y.iter().sum::<f64>() / y.len() as f64);
        let ms = [1, 2, 3, 4, 8, 16, 32, 64, 100, 128, 256, 512, 1024];
        for stretches in [vec![0..40_000], vec![0..9_000, 9_000..9_500, 9_500..40_000]] {
            let all = identify_all(&s, &stretches, &ms);
            for (&m, got) in ms.iter().zip(&all) {
                assert_eq!(*got, identify(&s, &stretches, m), "m {m} {stretches:?}");
            }
        }
    }

    #[test]
    fn closed_forms_are_the_sums_over_the_points() {
        // Exact in i128 with u = (2j − n + 1)² = 4t²: 4Σt² = Σu, 144Σp₂² = Σ(3u − n² + 1)².
        for n in [3i128, 4, 30, 31, 1_000, 99_999, 1 << 20] {
            let (mut t2, mut p22) = (0i128, 0i128);
            for j in 0..n {
                let u = (2 * j - n + 1) * (2 * j - n + 1);
                t2 += u;
                p22 += (3 * u - n * n + 1) * (3 * u - n * n + 1);
            }
            let (t2, p22) = (t2 as f64 / 4.0, p22 as f64 / 144.0);
            let [_, s11, s22] = abscissa_moments(n as usize);
            let rel = |a: f64, b: f64| ((a - b) / b).abs();
            assert!(rel(s11, t2) < 4.0 * f64::EPSILON, "Σt² n {n}");
            assert!(rel(s22, p22) < 4.0 * f64::EPSILON, "Σp₂² n {n}");
        }
    }

    #[test]
    fn thirty_points_are_needed() {
        // 290 samples: 290/m + 1 points, 30 at m = 10, 27 at m = 11.
        let y = white(290, 1.0, 3);
        assert!(id(&y, 10).is_some());
        assert!(id(&y, 11).is_none());
        assert!(id(&[2.0; 100], 1).is_none(), "no variation, no answer");
    }

    #[test]
    fn clear_cases_are_named() {
        // 10⁴ samples: white rate noise is white FM (α = 0) and its running sum random-walk
        // FM (α = −2), at every m with ≥ 30 points, for these seeds. For random-walk FM the
        // twice-differenced phase (the Allan differences at stride m) has lag-1 correlation
        // ¼, δ = 0.2, near the rounding edge ¼: α = −3 is found too, and held to −2.
        for seed in 0..5 {
            let w = white(10_000, 1.0, seed);
            let rw = random_walk(10_000, 1.0, 100 + seed);
            for m in [1, 4, 32, 256] {
                assert_eq!(id(&w, m).unwrap().alpha, 0, "white seed {seed} m {m}");
                let walk = id(&rw, m).unwrap();
                assert!(
                    [-2, -3].contains(&walk.alpha),
                    "walk seed {seed} m {m}: {walk:?}"
                );
                assert_eq!(walk.d, 2);
            }
        }
    }

    #[test]
    fn stretches_pool_and_short_ones_drop_out() {
        // Two stretches of 200: the pooled answer uses both. A stretch of 50 samples has
        // 50/2 + 1 = 26 points at m = 2 and is left out, so the answer is the other's.
        let y = white(400, 1.0, 8);
        let s = centred_cumsum(&y, y.iter().sum::<f64>() / 400.0);
        let one = identify(&s, &[0..350], 1).unwrap();
        let with_short = identify(&s, &[0..350, 350..400], 2).unwrap();
        assert_eq!(with_short, identify(&s, &[0..350], 2).unwrap());
        assert_ne!(
            identify(&s, &[0..350, 350..400], 1).unwrap(),
            identify(&s, &[0..350], 1).unwrap()
        );
        let halves = identify(&s, &[0..200, 200..400], 1).unwrap();
        assert_eq!((one.alpha, halves.alpha), (0, 0));
        assert_ne!(one.delta, halves.delta);
        // Stretches of 290 samples each: 30 points at m = 10, 27 at m = 11, in each.
        assert!(identify(&s, &[0..290], 10).is_some());
        assert!(identify(&s, &[0..200, 200..400], 11).is_none());
    }
}
