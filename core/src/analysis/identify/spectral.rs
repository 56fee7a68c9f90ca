//! Correlation between overlapping Allan variance estimates at different τ, for the
//! generalized least-squares fit.
//!
//! For Gaussian noise and records much longer than τ, Isserlis' theorem gives
//! Cov(σ̂²(m_a), σ̂²(m_b)) ∝ ∫₀^{π/2} P(x)² g(m_a, x) g(m_b, x) dx, with x = ω/2,
//! g(m, x) = sin⁴(m x)/(m² sin² x) the Allan filter of rate samples and P the rate
//! spectrum of the model: P = Q²·4 sin²x/τ₀² + N²/τ₀ + B²/(2x) + K²τ₀/(4 sin²x)
//! (white angle, white rate, flicker rate, random-walk rate; the normalization makes
//! each term give its σ² term of the model). The common factor cancels in the
//! correlation ρ_ab = I_ab/√(I_aa I_bb). The rate ramp is deterministic and adds none.
//!
//! Quadrature: where sin⁴(m x) oscillates fast compared with everything else
//! (m x > Wπ) it is replaced by its low-pass part (integration limits at multiples
//! of π/m keep the error second order); elsewhere Gauss–Legendre on geometric
//! pieces, each short compared with the fastest remaining oscillation, except that the
//! low-pass part's cosine terms, where a piece is long against their period, go to
//! Filon's rule ([`integrate_cosine`]), whose cost does not grow with the frequency.

use nalgebra::DMatrix;

/// Oscillation periods kept exact before low-pass averaging.
const W: f64 = 16.0;
/// Ratio of consecutive geometric pieces.
const GROWTH: f64 = 1.1;
/// Pairs with m_b/m_a up to this ratio are integrated without averaging m_b alone.
const EXACT_RATIO: f64 = 16.0;
/// Number of source products (s ≤ t over the 4 noise sources).
const PRODUCTS: usize = 10;

pub(crate) type Acc = [f64; PRODUCTS];

/// Index of the angle random walk among the sources of [`sources_with`].
pub(crate) const SOURCE_ARW: usize = 1;
/// Index of the rate random walk among the sources.
pub(crate) const SOURCE_RRW: usize = 3;

/// Index in an [`Acc`] of the product of sources `s` and `t` (either order).
pub(crate) fn product_index(s: usize, t: usize) -> usize {
    let (s, t) = (s.min(t), s.max(t));
    // Rows of the upper triangle of the 4 × 4 source products, s ≤ t.
    (0..s).map(|r| 4 - r).sum::<usize>() + (t - s)
}

/// Spectral shapes p_s(x) of quantization, ARW, bias instability and RRW.
#[cfg(test)]
fn sources(x: f64, tau0: f64) -> [f64; 4] {
    let s = libm::sin(x);
    sources_with(x, s * s, tau0)
}

/// [`sources`] given s2 = sin²x (the integrands need sin x for more than this).
fn sources_with(x: f64, s2: f64, tau0: f64) -> [f64; 4] {
    [
        4.0 * s2 / (tau0 * tau0),
        1.0 / tau0,
        0.5 / x,
        tau0 / (4.0 * s2),
    ]
}

/// All products p_s p_t (s ≤ t) times `w`.
fn products(p: [f64; 4], w: f64) -> Acc {
    let mut out = [0.0; PRODUCTS];
    let mut k = 0;
    for s in 0..4 {
        for t in s..4 {
            out[k] = w * p[s] * p[t];
            k += 1;
        }
    }
    out
}

#[cfg(test)]
fn allan_filter(m: f64, x: f64) -> f64 {
    let s = libm::sin(x);
    allan_filter_with(m, x, s * s)
}

/// [`allan_filter`] given s2 = sin²x.
fn allan_filter_with(m: f64, x: f64, s2: f64) -> f64 {
    let sm = libm::sin(m * x);
    let sm2 = sm * sm;
    sm2 * sm2 / (m * m * s2)
}

/// 3-point Gauss–Legendre on [a, b], accumulated into `acc`.
fn gauss3<const K: usize>(f: &impl Fn(f64) -> [f64; K], a: f64, b: f64, acc: &mut [f64; K]) {
    const NODE: f64 = 0.774_596_669_241_483_4; // √(3/5)
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    for (x, w) in [
        (c - h * NODE, 5.0 / 9.0),
        (c, 8.0 / 9.0),
        (c + h * NODE, 5.0 / 9.0),
    ] {
        for (a, v) in acc.iter_mut().zip(f(x)) {
            *a += h * w * v;
        }
    }
}

/// ∫_a^b f on geometric pieces (ratio ≤ `GROWTH`), each cut to width ≤ `max_width`.
/// For a = 0 the first piece is [0, 1e-6·b], where the integrand has a finite limit.
fn integrate<const K: usize>(
    f: &impl Fn(f64) -> [f64; K],
    a: f64,
    b: f64,
    max_width: f64,
    acc: &mut [f64; K],
) {
    if b <= a {
        return;
    }
    let mut lo = a;
    if a == 0.0 {
        lo = 1e-6 * b;
        gauss3(f, 0.0, lo, acc);
    }
    while lo < b {
        let hi = (lo * GROWTH).min(b);
        let pieces = libm::ceil((hi - lo) / max_width).max(1.0);
        let h = (hi - lo) / pieces;
        for i in 0..pieces as usize {
            let x0 = lo + i as f64 * h;
            gauss3(
                f,
                x0,
                if i + 1 == pieces as usize { hi } else { x0 + h },
                acc,
            );
        }
        lo = hi;
    }
}

/// Low-pass part of sin⁴(m_a x) sin⁴(m_b x) (both fast) as (frequency, coefficient) cosine
/// terms: 9/64 plus the difference-frequency terms slow enough to matter (frequency below
/// 2 m_a).
fn lowpass_product(ma: f64, mb: f64) -> Vec<(f64, f64)> {
    let terms = [
        (0.0, 9.0 / 64.0),
        (mb - ma, 1.0 / 8.0),
        (mb - ma, 1.0 / 128.0),
        (mb - 2.0 * ma, -1.0 / 32.0),
    ];
    let freq = [0.0, 2.0, 4.0, 2.0];
    terms
        .iter()
        .zip(freq)
        .map(|(&(d, c), f)| (f * d.abs(), c))
        .filter(|&(w, _)| w < 2.0 * ma)
        .collect()
}

/// The ten source-product integrals J_ab for cluster sizes m_a ≤ m_b.
fn pair_integrals(ma: f64, mb: f64, tau0: f64) -> Acc {
    pair_integrals_of(ma, mb, |x, s2, w| products(sources_with(x, s2, tau0), w))
}

/// ∫₀^{π/2} g(m_a, x) g(m_b, x) q(x) dx for m_a ≤ m_b, for each entry of the products q that
/// `weighted(x, sin²x, w)` returns times w (the weight is applied inside, so that the power-law
/// products are formed in one order whatever the region).
fn pair_integrals_of<const K: usize>(
    ma: f64,
    mb: f64,
    weighted: impl Fn(f64, f64, f64) -> [f64; K],
) -> [f64; K] {
    use core::f64::consts::{FRAC_PI_2, PI};
    let mut acc = [0.0; K];
    let exact = |x: f64| {
        let s = libm::sin(x);
        let s2 = s * s;
        let g = allan_filter_with(ma, x, s2) * allan_filter_with(mb, x, s2);
        weighted(x, s2, g)
    };
    let xa = (W * PI / mb).min(FRAC_PI_2);
    let xb = (W * PI / ma).min(FRAC_PI_2);
    integrate(&exact, 0.0, xa, PI / (16.0 * mb), &mut acc);
    if mb <= EXACT_RATIO * ma {
        integrate(&exact, xa, xb, PI / (16.0 * mb), &mut acc);
    } else {
        let half = |x: f64| {
            let s = libm::sin(x);
            let s2 = s * s;
            weighted(x, s2, allan_filter_with(ma, x, s2) * 0.375 / (mb * mb * s2))
        };
        integrate(&half, xa, xb, PI / (16.0 * ma), &mut acc);
    }
    let kept = lowpass_product(ma, mb);
    let amplitude = |x: f64| {
        let s = libm::sin(x);
        let s2 = s * s;
        weighted(x, s2, 1.0 / (ma * ma * mb * mb * s2 * s2))
    };
    for (w, c) in kept {
        integrate_cosine(&amplitude, w, c, xb, FRAC_PI_2, &mut acc);
    }
    acc
}

/// Filon panels per geometric piece.
const FILON_PANELS: usize = 16;

/// ∫_a^b c·A(x)·cos(w x) dx, added into `acc`, for an amplitude A that is smooth on the
/// geometric pieces of [`integrate`] (ratio ≤ [`GROWTH`]). A piece over which cos(w x) turns
/// less than 4 rad goes to Gauss–Legendre with ≤ π/4 rad per sub-piece; a longer one to
/// Filon's rule (A quadratic on each of [`FILON_PANELS`] panels, times cos(w x) exactly), so
/// the cost does not grow with w.
fn integrate_cosine<const K: usize>(
    amplitude: &impl Fn(f64) -> [f64; K],
    w: f64,
    c: f64,
    a: f64,
    b: f64,
    acc: &mut [f64; K],
) {
    use core::f64::consts::PI;
    if b <= a {
        return;
    }
    let mut lo = a;
    while lo < b {
        let hi = (lo * GROWTH).min(b);
        let turn = w * (hi - lo);
        if turn < 4.0 {
            let f = |x: f64| {
                let k = c * libm::cos(w * x);
                amplitude(x).map(|v| k * v)
            };
            integrate(&f, lo, hi, PI / (4.0 * w), acc);
        } else {
            let width = (hi - lo) / FILON_PANELS as f64;
            let mut left = amplitude(lo);
            for i in 0..FILON_PANELS {
                let x0 = lo + i as f64 * width;
                let x2 = if i + 1 == FILON_PANELS {
                    hi
                } else {
                    x0 + width
                };
                let (mid, right) = (amplitude(0.5 * (x0 + x2)), amplitude(x2));
                filon_panel(&left, &mid, &right, w, c, x0, x2, acc);
                left = right;
            }
        }
        lo = hi;
    }
}

/// ∫_{x0}^{x2} c·q(x)·cos(w x) dx for the quadratic q through the amplitudes at x0, the
/// midpoint and x2, exactly; with x = m + h t: h[cos(wm)(q₀C₀ + q₂C₂) − sin(wm) q₁S₁], the
/// moments C₀ = ∫cos θt, C₂ = ∫t² cos θt, S₁ = ∫t sin θt over t ∈ [−1, 1], θ = w h ≥ 1/8
/// here (so the closed forms lose at most ~4 digits to cancellation).
#[allow(clippy::too_many_arguments)]
fn filon_panel<const K: usize>(
    left: &[f64; K],
    mid: &[f64; K],
    right: &[f64; K],
    w: f64,
    c: f64,
    x0: f64,
    x2: f64,
    acc: &mut [f64; K],
) {
    let (m, h) = (0.5 * (x0 + x2), 0.5 * (x2 - x0));
    let theta = w * h;
    let (s, co) = (libm::sin(theta), libm::cos(theta));
    let c0 = 2.0 * s / theta;
    let c2 = 2.0 * ((theta * theta - 2.0) * s + 2.0 * theta * co) / (theta * theta * theta);
    let s1 = 2.0 * (s - theta * co) / (theta * theta);
    let (cm, sm) = (c * h * libm::cos(w * m), c * h * libm::sin(w * m));
    for k in 0..K {
        let q0 = mid[k];
        let q1 = 0.5 * (right[k] - left[k]);
        let q2 = 0.5 * (right[k] + left[k]) - mid[k];
        acc[k] += cm * (q0 * c0 + q2 * c2) - sm * q1 * s1;
    }
}

/// Source-product integrals for all pairs of cluster sizes `m`, row-major n × n, taking the
/// pairs already in `cache` from it and leaving the new ones there. A pair's integrals depend on its two cluster sizes and τ₀ only, so grids that
/// share cluster sizes (the octave grids of records of different lengths: the planner's
/// search) share them; the values are the same bits as computed afresh.
pub(crate) fn spectral_integrals_in(m: &[usize], tau0: f64, cache: &mut PairIntegrals) -> Vec<Acc> {
    if cache.tau0_bits != Some(tau0.to_bits()) {
        *cache = PairIntegrals {
            tau0_bits: Some(tau0.to_bits()),
            ..PairIntegrals::default()
        };
    }
    let n = m.len();
    let mut out = vec![[0.0; PRODUCTS]; n * n];
    for a in 0..n {
        for b in a..n {
            let (lo, hi) = (m[a].min(m[b]), m[a].max(m[b]));
            let j = *cache
                .pairs
                .entry((lo, hi))
                .or_insert_with(|| pair_integrals(lo as f64, hi as f64, tau0));
            out[a * n + b] = j;
            out[b * n + a] = j;
        }
    }
    out
}

/// The integrals of pairs of cluster sizes at one τ₀, kept for [`spectral_integrals_in`].
#[derive(Clone, Debug, Default)]
pub(crate) struct PairIntegrals {
    tau0_bits: Option<u64>,
    pairs: std::collections::BTreeMap<(usize, usize), Acc>,
}

/// Products of the Gauss–Markov source with each of the four sources and with itself.
pub(crate) const MARKOV_PRODUCTS: usize = 5;

/// The [`MARKOV_PRODUCTS`] integrals of one pair of τ points.
pub(crate) type MarkovAcc = [f64; MARKOV_PRODUCTS];

/// Spectral shape of a first-order Gauss–Markov rate of unit variance sampled at τ₀, an AR(1)
/// series with φ = e^(−a), a = τ₀/τc: p(x) = (1 − φ²)/((1 − φ)² + 4φ sin²x), the sampled
/// series' two-sided PSD over τ₀ as for the other sources (for φ → 0 it is white of variance 1
/// per sample, N² = τ₀). `s2` is sin²x.
fn markov_source(s2: f64, a: f64) -> f64 {
    let one_minus_phi = -libm::expm1(-a);
    -libm::expm1(-2.0 * a) / (one_minus_phi * one_minus_phi + 4.0 * libm::exp(-a) * s2)
}

/// For every pair of cluster sizes `m` (row-major n × n), the integrals of the Gauss–Markov
/// source of correlation time τ₀/`a` times each source of [`sources_with`] and times itself,
/// for the correlation of a model with that term ([`correlation`]). Their cost is that of a
/// plan's integrals with half the products, so a fit computes them once per τc it settles on.
pub(crate) fn markov_integrals(m: &[usize], tau0: f64, a: f64) -> Vec<MarkovAcc> {
    let n = m.len();
    let mut out = vec![[0.0; MARKOV_PRODUCTS]; n * n];
    for i in 0..n {
        for k in i..n {
            let (lo, hi) = (m[i].min(m[k]) as f64, m[i].max(m[k]) as f64);
            let j = pair_integrals_of(lo, hi, |x, s2, w| {
                let p = sources_with(x, s2, tau0);
                let g = w * markov_source(s2, a);
                [
                    g * p[0],
                    g * p[1],
                    g * p[2],
                    g * p[3],
                    g * markov_source(s2, a),
                ]
            });
            out[i * n + k] = j;
            out[k * n + i] = j;
        }
    }
    out
}

/// A Gauss–Markov term of a model for [`correlation`]: its σ² coefficient and the integrals
/// of [`markov_integrals`] for its correlation time, for the same points.
#[derive(Clone, Copy)]
pub(crate) struct MarkovPart<'a> {
    /// σ² of the term, (°/s)².
    pub(crate) variance: f64,
    /// [`markov_integrals`] at the term's correlation time.
    pub(crate) integrals: &'a [MarkovAcc],
}

/// Correlation matrix of the Allan variance estimates for σ² coefficients `coef`
/// ([Q², N², B², K², R²]) and, if present, a Gauss–Markov term; `None` if the model has no
/// noise term.
pub(crate) fn correlation(
    j: &[Acc],
    n: usize,
    coef: &[f64; 5],
    markov: Option<MarkovPart<'_>>,
) -> Option<DMatrix<f64>> {
    let mut weights = [0.0; PRODUCTS];
    let mut k = 0;
    for s in 0..4 {
        for t in s..4 {
            weights[k] = coef[s] * coef[t] * if s == t { 1.0 } else { 2.0 };
            k += 1;
        }
    }
    let markov_weights = markov.map(|g| {
        let v = g.variance;
        [
            2.0 * coef[0] * v,
            2.0 * coef[1] * v,
            2.0 * coef[2] * v,
            2.0 * coef[3] * v,
            v * v,
        ]
    });
    let cov = |a: usize, b: usize| -> f64 {
        let power_law: f64 = j[a * n + b].iter().zip(&weights).map(|(x, w)| x * w).sum();
        match (markov, &markov_weights) {
            (Some(g), Some(w)) => {
                power_law
                    + g.integrals[a * n + b]
                        .iter()
                        .zip(w)
                        .map(|(x, w)| x * w)
                        .sum::<f64>()
            }
            _ => power_law,
        }
    };
    let diag: Vec<f64> = (0..n).map(|a| cov(a, a)).collect();
    if diag.iter().any(|&d| !(d > 0.0 && d.is_finite())) {
        return None;
    }
    Some(DMatrix::from_fn(n, n, |a, b| {
        if a == b {
            1.0
        } else {
            cov(a, b) / libm::sqrt(diag[a] * diag[b])
        }
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn product_indices_follow_the_accumulation_order() {
        let mut k = 0;
        for s in 0..4 {
            for t in s..4 {
                assert_eq!((product_index(s, t), product_index(t, s)), (k, k));
                k += 1;
            }
        }
    }

    /// (4/π)∫ p g dx is the source's Allan variance: checks the normalization of the
    /// spectral shapes against the model's closed forms (and the quadrature).
    fn avar(source: usize, m: f64, tau0: f64) -> f64 {
        let mut acc = [0.0; PRODUCTS];
        let f = |x: f64| {
            let mut out = [0.0; PRODUCTS];
            out[0] = sources(x, tau0)[source] * allan_filter(m, x);
            out
        };
        integrate(
            &f,
            0.0,
            core::f64::consts::FRAC_PI_2,
            core::f64::consts::PI / (16.0 * m),
            &mut acc,
        );
        4.0 / core::f64::consts::PI * acc[0]
    }

    #[test]
    fn filon_matches_dense_quadrature_in_the_low_pass_region() {
        use core::f64::consts::{FRAC_PI_2, PI};
        let tau0 = 0.01;
        for &ma in &[40.0, 300.0, 2000.0, 20000.0] {
            for ratio in [1.0, 1.26, 1.58, 1.99, 2.5] {
                let mb = libm::round(ma * ratio);
                let kept = lowpass_product(ma, mb);
                let fastest = kept.iter().map(|k| k.0).fold(0.0, f64::max);
                let amplitude = |x: f64| {
                    let s2 = libm::sin(x) * libm::sin(x);
                    products(sources(x, tau0), 1.0 / (ma * ma * mb * mb * s2 * s2))
                };
                let xb = (W * PI / ma).min(FRAC_PI_2);
                let mut fast = [0.0; PRODUCTS];
                for &(w, c) in &kept {
                    integrate_cosine(&amplitude, w, c, xb, FRAC_PI_2, &mut fast);
                }
                // The obvious way: the whole low-pass sum on pieces ≤ π/64 rad of its
                // fastest term, and the constant term alone for the scale. The bound is
                // that of 3-point Gauss on the ratio-1.1 pieces for the steepest product
                // (RRW², ∝ sin⁻⁸x): 4.5e-7 measured, with or without Filon.
                let both = |x: f64| {
                    let lp: f64 = kept.iter().map(|&(w, c)| c * libm::cos(w * x)).sum();
                    amplitude(x).map(|v| lp * v)
                };
                let (mut dense, mut scale) = ([0.0; PRODUCTS], [0.0; PRODUCTS]);
                integrate(
                    &both,
                    xb,
                    FRAC_PI_2,
                    PI / (64.0 * fastest.max(1.0)),
                    &mut dense,
                );
                integrate(&amplitude, xb, FRAC_PI_2, f64::INFINITY, &mut scale);
                for k in 0..PRODUCTS {
                    let err = (fast[k] - dense[k]).abs() / (9.0 / 64.0 * scale[k]);
                    assert!(err < 1e-6, "ma {ma} mb {mb} product {k}: {err:e}");
                }
            }
        }
    }

    #[test]
    fn the_gauss_markov_shape_gives_the_sampled_ar1_allan_variance() {
        // (4/π)∫ p g dx against the AR(1) closed form of the simulator's Gauss–Markov bias,
        // from τc well below τ₀ (nearly white) to far above the cluster time (nearly a
        // random walk).
        use crate::sim::flicker::ar1_allan_variance;
        for &a in &[3.0, 0.5, 1e-2, 1e-4] {
            for &m in &[1.0, 4.0, 64.0, 1024.0] {
                let mut acc = [0.0];
                let f = |x: f64| {
                    let s2 = libm::sin(x) * libm::sin(x);
                    [markov_source(s2, a) * allan_filter(m, x)]
                };
                integrate(
                    &f,
                    0.0,
                    core::f64::consts::FRAC_PI_2,
                    core::f64::consts::PI / (16.0 * m),
                    &mut acc,
                );
                let got = 4.0 / core::f64::consts::PI * acc[0];
                let want = ar1_allan_variance(1.0, a, m as usize);
                assert!(
                    (got / want - 1.0).abs() < 1e-6,
                    "a {a} m {m}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn spectral_shapes_give_the_model_terms() {
        let tau0 = 0.1;
        for &m in &[1.0, 3.0, 16.0, 200.0] {
            let tau = m * tau0;
            // White angle: 3Q²/τ² exactly; white rate: N²/τ exactly; discrete random
            // walk: K²τ/3·(1 + 1/(2m²)); flicker: → (2 ln 2/π)B² for m ≫ 1.
            // The quadrature is good to ~1e-9 here; correlations need only ~1e-3.
            let q = avar(0, m, tau0) / (3.0 / (tau * tau));
            assert!((q - 1.0).abs() < 1e-6, "m {m}: {q}");
            assert!((avar(1, m, tau0) / (1.0 / tau) - 1.0).abs() < 1e-6, "m {m}");
            let rw = tau / 3.0 * (1.0 + 0.5 / (m * m));
            assert!((avar(3, m, tau0) / rw - 1.0).abs() < 1e-6, "m {m}");
        }
        let fl = avar(2, 1000.0, tau0) / (2.0 * core::f64::consts::LN_2 / core::f64::consts::PI);
        assert!((fl - 1.0).abs() < 1e-3, "{fl}");
    }
}
