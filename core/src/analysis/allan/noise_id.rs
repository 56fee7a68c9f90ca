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
//! The sums run in a fixed order over the decimated points, so native and wasm agree to the
//! bit; nothing the length of the record is allocated.

use core::ops::Range;

/// Points the identification needs at one τ, in each stretch it uses (Riley and Greenhall).
pub(crate) const MIN_POINTS: usize = 30;

/// Differences of the phase the Allan variance takes.
const D_MAX: usize = 2;

/// What the identification found at one τ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Lag1 {
    /// α = −round(2δ) − 2d + 2, not yet held to the types that have an EDF (it can be 3 or
    /// −3).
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
    /// The phase points s[a], s[a + m], … of the stretch `samples` (its cumulative sum runs
    /// over s[a ..= b]), and their quadratic by projection on the polynomials 1, t and
    /// t² − mean(t²) in t = j − (n − 1)/2, which are orthogonal on the points.
    fn new(s: &'a [f64], samples: &Range<usize>, m: usize) -> Decimated<'a> {
        let n = (samples.end - samples.start) / m + 1;
        let mid = 0.5 * (n - 1) as f64;
        let mut p2_offset = 0.0;
        for j in 0..n {
            let t = j as f64 - mid;
            p2_offset += t * t;
        }
        p2_offset /= n as f64;
        let mut d = Decimated {
            s,
            start: samples.start,
            m,
            n,
            mid,
            c: [0.0; 3],
            p2_offset,
        };
        let (mut sx, mut sx1, mut sx2, mut s11, mut s22) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for j in 0..n {
            let (x, [p1, p2]) = (d.x(j), d.p(j));
            sx += x;
            sx1 += x * p1;
            sx2 += x * p2;
            s11 += p1 * p1;
            s22 += p2 * p2;
        }
        let ratio = |num: f64, den: f64| if den > 0.0 { num / den } else { 0.0 };
        d.c = [sx / n as f64, ratio(sx1, s11), ratio(sx2, s22)];
        d
    }

    fn x(&self, j: usize) -> f64 {
        self.s[self.start + j * self.m]
    }

    /// The first- and second-degree polynomials at point j.
    fn p(&self, j: usize) -> [f64; 2] {
        let t = j as f64 - self.mid;
        [t, t * t - self.p2_offset]
    }

    /// The detrended phase at point j.
    fn residual(&self, j: usize) -> f64 {
        let [p1, p2] = self.p(j);
        self.x(j) - self.c[0] - self.c[1] * p1 - self.c[2] * p2
    }

    /// (Σ lag-1 products, Σ squares) of the residuals differenced d = 0, 1 and 2 times (as
    /// numpy's `diff`), each about its own mean, entry d: one pass over the points, each
    /// residual computed once. Each level's sums take its values in order, as a pass of its
    /// own would ([`Level`]), so they have the bits of `lag1_sums_one` in the tests.
    fn lag1_sums(&self) -> [(f64, f64); D_MAX + 1] {
        let mut levels = [Level::default(); D_MAX + 1];
        let (mut e0, mut e1) = (0.0, 0.0);
        for j in 0..self.n {
            let e2 = self.residual(j);
            levels[0].add(e2);
            if j >= 1 {
                levels[1].add(e2 - e1);
            }
            if j >= 2 {
                levels[2].add((e2 - e1) - (e1 - e0));
            }
            (e0, e1) = (e1, e2);
        }
        levels.map(|l| l.sums())
    }
}

/// The running sums of one differenced series for [`Decimated::lag1_sums`]: with S = Σv,
/// Q = Σv², P = Σ v_j v_{j−1} over `len` values, Σ(v − μ)² = Q − μS and
/// Σ(v_j − μ)(v_{j−1} − μ) = P − μ(2S − v_first − v_last) + (len − 1)μ². The residuals'
/// mean is small against their spread (a constant is fitted, and differences of residuals
/// telescope), so little cancels.
#[derive(Clone, Copy, Default)]
struct Level {
    sum: f64,
    squares: f64,
    products: f64,
    first: f64,
    last: f64,
    len: usize,
}

impl Level {
    #[inline(always)]
    fn add(&mut self, v: f64) {
        self.sum += v;
        self.squares += v * v;
        if self.len == 0 {
            self.first = v;
        } else {
            self.products += self.last * v;
        }
        self.last = v;
        self.len += 1;
    }

    /// (Σ lag-1 products, Σ squares) about the mean.
    fn sums(&self) -> (f64, f64) {
        let mean = self.sum / self.len as f64;
        (
            self.products - mean * (2.0 * self.sum - self.first - self.last)
                + (self.len - 1) as f64 * mean * mean,
            self.squares - mean * self.sum,
        )
    }
}

/// The noise at cluster size `m` from the centred cumulative sum `s` of the rates (M + 1
/// values) over the gap-free `stretches` of samples (module docs), or `None` if no stretch
/// has [`MIN_POINTS`] points or the series has no variation.
pub(super) fn identify(s: &[f64], stretches: &[Range<usize>], m: usize) -> Option<Lag1> {
    let parts: Vec<Decimated<'_>> = stretches
        .iter()
        .filter(|r| (r.end - r.start) / m + 1 >= MIN_POINTS)
        .map(|r| Decimated::new(s, r, m))
        .collect();
    if parts.is_empty() {
        return None;
    }
    let sums: Vec<[(f64, f64); D_MAX + 1]> = parts.iter().map(Decimated::lag1_sums).collect();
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
// Lists of one stretch, `[0..len]`, are meant.
#[allow(clippy::single_range_in_vec_init)]
mod tests {
    use super::*;
    use crate::analysis::allan::sums::centred_cumsum;
    use crate::analysis::allan::testdata::{random_walk, white};

    fn id(y: &[f64], m: usize) -> Option<Lag1> {
        let mean = y.iter().sum::<f64>() / y.len() as f64;
        identify(&centred_cumsum(y, mean), &[0..y.len()], m)
    }

    /// One level's sums in a pass of its own, as the identification ran before the passes
    /// were fused: the reference for [`Decimated::lag1_sums`].
    fn lag1_sums_one(p: &Decimated<'_>, d: usize) -> (f64, f64) {
        let e: Vec<f64> = (0..p.n).map(|j| p.residual(j)).collect();
        let v: Vec<f64> = match d {
            0 => e,
            1 => e.windows(2).map(|w| w[1] - w[0]).collect(),
            _ => e
                .windows(3)
                .map(|w| (w[2] - w[1]) - (w[1] - w[0]))
                .collect(),
        };
        let (mut sum, mut squares, mut products) = (0.0, 0.0, 0.0);
        for (j, &x) in v.iter().enumerate() {
            sum += x;
            squares += x * x;
            if j > 0 {
                products += v[j - 1] * x;
            }
        }
        let (first, last, len) = (v[0], v[v.len() - 1], v.len());
        let mean = sum / len as f64;
        (
            products - mean * (2.0 * sum - first - last) + (len - 1) as f64 * mean * mean,
            squares - mean * sum,
        )
    }

    #[test]
    fn one_pass_gives_each_levels_own_pass_to_the_bit() {
        for (y, stretch) in [
            (white(5_000, 1.0, 21), 0..5_000),
            (random_walk(5_000, 1.0, 22), 0..5_000),
            (random_walk(5_000, 1.0, 23), 1_234..4_321),
        ] {
            let mean = y.iter().sum::<f64>() / y.len() as f64;
            let s = centred_cumsum(&y, mean);
            for m in [1, 2, 7, 64, 100] {
                let p = Decimated::new(&s, &stretch, m);
                let fused = p.lag1_sums();
                for (d, &got) in fused.iter().enumerate() {
                    let want = lag1_sums_one(&p, d);
                    assert_eq!(
                        (got.0.to_bits(), got.1.to_bits()),
                        (want.0.to_bits(), want.1.to_bits()),
                        "m {m} d {d}"
                    );
                }
            }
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
