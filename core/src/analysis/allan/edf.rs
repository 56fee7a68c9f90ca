//! Equivalent degrees of freedom (EDF) of Allan variance estimates, and the power-law noise
//! types they depend on.
//!
//! The curves' intervals use Greenhall's algorithm (`greenhall`); this module also keeps the
//! simple approximations of NIST SP 1065 Table 5 (after Howe, Allan & Barnes 1981 and Stein
//! 1985) for the fully overlapping Allan variance. In frequency-stability language a gyro's
//! *rate* is the "frequency" and its integrated *angle* the "phase", so:
//!
//! | gyro noise term | slope of σ(τ) | SP 1065 noise type | α |
//! |---|---|---|---|
//! | quantization (angle white) | −1 | white PM | +2 |
//! | (angle flicker) | −1 | flicker PM | +1 |
//! | angle random walk (rate white) | −½ | white FM | 0 |
//! | bias instability (flicker rate) | 0 | flicker FM | −1 |
//! | rate random walk | +½ | random-walk FM | −2 |
//!
//! α is the exponent of the rate's power spectrum, S_y(f) ∝ f^α.

use serde::{Deserialize, Serialize};

/// A power-law noise type, by the exponent α of the rate's spectrum S_y(f) ∝ f^α.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum NoiseType {
    /// White phase (angle) noise, α = +2: quantization noise.
    WhitePm,
    /// Flicker phase (angle) noise, α = +1.
    FlickerPm,
    /// White frequency (rate) noise, α = 0: angle random walk.
    #[default]
    WhiteFm,
    /// Flicker frequency (rate) noise, α = −1: bias instability.
    FlickerFm,
    /// Random-walk frequency (rate) noise, α = −2: rate random walk.
    RandomWalkFm,
}

impl NoiseType {
    /// Every type, from α = +2 down to −2.
    pub(crate) const ALL: [NoiseType; 5] = [
        NoiseType::WhitePm,
        NoiseType::FlickerPm,
        NoiseType::WhiteFm,
        NoiseType::FlickerFm,
        NoiseType::RandomWalkFm,
    ];

    /// α, the exponent of the rate's power spectrum.
    pub(crate) fn alpha(self) -> i32 {
        match self {
            NoiseType::WhitePm => 2,
            NoiseType::FlickerPm => 1,
            NoiseType::WhiteFm => 0,
            NoiseType::FlickerFm => -1,
            NoiseType::RandomWalkFm => -2,
        }
    }

    /// The type of exponent `alpha`, held to +2 … −2: the Allan variance has an EDF for
    /// these only, and an identification can return one step beyond either end.
    pub(crate) fn of_alpha(alpha: i32) -> NoiseType {
        NoiseType::ALL[(2 - alpha.clamp(-2, 2)) as usize]
    }

    /// Its name in words, with the gyro term it is.
    pub fn label(self) -> &'static str {
        match self {
            NoiseType::WhitePm => "white PM (quantization)",
            NoiseType::FlickerPm => "flicker PM",
            NoiseType::WhiteFm => "white FM (angle random walk)",
            NoiseType::FlickerFm => "flicker FM (bias instability)",
            NoiseType::RandomWalkFm => "random-walk FM (rate random walk)",
        }
    }
}

/// EDF of the overlapping Allan variance at cluster size `m` from `n_phase` phase
/// (angle) points, i.e. `n_phase − 1` rate samples (NIST SP 1065 Table 5).
///
/// With N = `n_phase`:
/// - white PM: (N+1)(N−2m) / (2(N−m))
/// - flicker PM: exp(√(ln((N−1)/(2m)) · ln((2m+1)(N−1)/4)))
/// - white FM: (3(N−1)/(2m) − 2(N−2)/N) · 4m²/(4m²+5)
/// - flicker FM: 2(N−2)/(2.3N−4.9) for m = 1, 5N²/(4m(N+3m)) for m ≥ 2
/// - random-walk FM: (N−2)/(m(N−3)²) · ((N−1)² − 3m(N−1) + 4m²)
///
/// Valid for 1 ≤ m ≤ (N−2)/2 and N ≥ 4.
///
/// ```
/// use gyroarray::analysis::allan::{edf_overlapping, NoiseType};
/// // 1001 phase points (1000 rate samples), m = 1, white FM: ≈ 2(N−2)/3 ≈ 665.
/// let edf = edf_overlapping(NoiseType::WhiteFm, 1001, 1);
/// assert!((edf - 665.0).abs() < 1.0);
/// ```
pub fn edf_overlapping(noise: NoiseType, n_phase: usize, m: usize) -> f64 {
    let n = n_phase as f64;
    let m = m as f64;
    match noise {
        NoiseType::WhitePm => (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m)),
        NoiseType::FlickerPm => {
            let a = libm::log((n - 1.0) / (2.0 * m));
            let b = libm::log((2.0 * m + 1.0) * (n - 1.0) / 4.0);
            libm::exp(libm::sqrt(a * b))
        }
        NoiseType::WhiteFm => {
            (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n) * (4.0 * m * m)
                / (4.0 * m * m + 5.0)
        }
        NoiseType::FlickerFm if m < 1.5 => 2.0 * (n - 2.0) / (2.3 * n - 4.9),
        NoiseType::FlickerFm => 5.0 * n * n / (4.0 * m * (n + 3.0 * m)),
        NoiseType::RandomWalkFm => {
            let d = n - 3.0;
            (n - 2.0) / (m * d * d) * ((n - 1.0) * (n - 1.0) - 3.0 * m * (n - 1.0) + 4.0 * m * m)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alpha_names_each_type_once() {
        for (i, t) in NoiseType::ALL.into_iter().enumerate() {
            assert_eq!(t.alpha(), 2 - i as i32);
            assert_eq!(NoiseType::of_alpha(t.alpha()), t);
        }
        assert_eq!(NoiseType::of_alpha(3), NoiseType::WhitePm);
        assert_eq!(NoiseType::of_alpha(-3), NoiseType::RandomWalkFm);
    }

    #[test]
    fn white_fm_m1_close_to_exact() {
        // Exact EDF for white rate noise at m = 1 with n = M − 1 first differences
        // (lag-1 correlation −½): 2E²/Var = 8n²/(12n − 4) = 2n²/(3n − 1).
        // Table 5's approximation differs by O(1), i.e. < 0.5 % for n ≥ 200.
        for &len in &[200usize, 1000, 100_000] {
            let n = (len - 1) as f64;
            let exact = 2.0 * n * n / (3.0 * n - 1.0);
            let got = edf_overlapping(NoiseType::WhiteFm, len + 1, 1);
            assert!(
                (got / exact - 1.0).abs() < 5e-3,
                "len {len}: {got} vs {exact}"
            );
        }
    }

    #[test]
    fn random_walk_fm_m1_close_to_exact() {
        // For a discrete random-walk rate, first differences of the rate are the
        // independent steps, so the m = 1 estimate has exactly M − 1 degrees of freedom.
        for &len in &[200usize, 1000, 100_000] {
            let exact = (len - 1) as f64;
            let got = edf_overlapping(NoiseType::RandomWalkFm, len + 1, 1);
            assert!(
                (got / exact - 1.0).abs() < 1e-2,
                "len {len}: {got} vs {exact}"
            );
        }
    }

    #[test]
    fn positive_over_the_whole_allowed_range() {
        for len in 3usize..120 {
            for m in 1..=(len - 1) / 2 {
                for t in NoiseType::ALL {
                    let e = edf_overlapping(t, len + 1, m);
                    assert!(e.is_finite() && e > 0.0, "{t:?} len {len} m {m}: {e}");
                }
            }
        }
    }
}
