//! The noise density's standard error: the distribution of the band-averaged Welch level.
//!
//! The level is S/(K·M) with S = Σ_s Σ_k |X_{s,k}|² over the K segments and the M bins of
//! the band, X_{s,k} the windowed DFT of segment s. For a spectrum flat over the band
//! (the noise density's premise) of Gaussian noise, X is circular complex Gaussian away from
//! DC and Nyquist, and cov(|X|², |Y|²) = |E[X Ȳ]|² (Isserlis). With the periodic Hann
//! window w and the step h = L − ⌊L/2⌋:
//! - within a segment, E[X_k X̄_k′] = σ² W(k − k′) with W(d) = Σ_n w_n² e^{−2πi d n/L}
//!   (W(0) = 3L/8, |W(±1)| = L/4, |W(±2)| = L/16, zero beyond);
//! - for segments h apart in one gap-free stretch, |E[X_{s,k} X̄_{s+1,k′}]| = σ² |V(k − k′)|
//!   with V(d) = Σ_{n<L−h} w_{n+h} w_n e^{−2πi d n/L}; segments further apart, or in
//!   different stretches, share no sample.
//!
//! So var S = σ⁴ [K Σ_d c_d |W(d)|² + 2P Σ_d c_d |V(d)|²], with P the adjacent pairs,
//! c_d = M − |d| the bin pairs d apart in the band, and E S = K M σ² W(0). The equivalent
//! degrees of freedom are ν = 2 (E S)²/var S (Welch 1967, eq. 11, with the bins' overlap
//! added), and by the delta method the noise density √(level) has relative standard error
//! √(var S)/(2 E S) = 1/√(2ν). |V(d)| falls as d⁻³ (w_{n+h} w_n = sin²(2πn/L)/4 vanishes
//! smoothly at both ends), so |d| ≤ [`MAX_BIN_LAG`] is summed.

use super::{hann_periodic, segment_starts, Psd, PsdError};
use crate::record::Series;

/// The largest bin separation summed for adjacent segments (|V(65)|²/|V(0)|² < 10⁻¹⁰).
pub(crate) const MAX_BIN_LAG: usize = 64;

/// The noise density with its standard error.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct NoiseDensity {
    /// √(mean PSD over the band), °/s/√Hz.
    pub value: f64,
    /// One standard error, °/s/√Hz.
    pub std_err: f64,
    /// Equivalent degrees of freedom of the band-averaged level.
    pub edf: f64,
}

/// Equivalent degrees of freedom of the mean of `bins` adjacent bins of a Welch PSD with
/// segments of `nperseg` samples starting at `starts` (adjacent ones `step` apart), for a
/// spectrum flat over those bins (see the module docs).
pub(crate) fn band_edf(nperseg: usize, starts: &[usize], bins: usize) -> f64 {
    let n = nperseg;
    let step = n - n / 2;
    let w = hann_periodic(n);
    let k = starts.len() as f64;
    let pairs = starts.windows(2).filter(|p| p[1] - p[0] == step).count() as f64;
    let transform = |d: usize, len: usize, f: &dyn Fn(usize) -> f64| {
        let (mut re, mut im) = (0.0, 0.0);
        for t in 0..len {
            let phase = 2.0 * core::f64::consts::PI * (d * t % n) as f64 / n as f64;
            re += f(t) * libm::cos(phase);
            im -= f(t) * libm::sin(phase);
        }
        re * re + im * im
    };
    let w0 = w.iter().map(|v| v * v).sum::<f64>();
    let (mut same, mut adjacent) = (0.0, 0.0);
    for d in 0..bins.min(MAX_BIN_LAG + 1) {
        let c = if d == 0 { bins } else { 2 * (bins - d) } as f64;
        // W vanishes beyond |d| = 2 for the Hann window.
        if d <= 2 {
            same += c * transform(d, n, &|t| w[t] * w[t]);
        }
        adjacent += c * transform(d, n - step, &|t| w[t + step] * w[t]);
    }
    let mean = k * bins as f64 * w0;
    2.0 * mean * mean / (k * same + 2.0 * pairs * adjacent)
}

/// [`super::noise_density`] of `psd`, the Welch PSD of `y` by [`super::welch`], with its
/// standard error from the estimator's equivalent degrees of freedom (see the module docs).
///
/// # Errors
/// As [`super::noise_density`].
pub(crate) fn noise_density_with_error(
    y: Series<'_>,
    psd: &Psd,
    band_hz: Option<(f64, f64)>,
) -> Result<NoiseDensity, PsdError> {
    let value = super::noise_density(psd, band_hz)?;
    let bins = super::band_bins(psd, band_hz)?;
    let n = psd.nperseg;
    let starts = segment_starts(&y, n, n - n / 2);
    let edf = band_edf(n, &starts, bins);
    Ok(NoiseDensity {
        value,
        std_err: value / libm::sqrt(2.0 * edf),
        edf,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::psd::welch;
    use crate::units::{arw_to_internal, noise_density_from_arw};

    /// Gaussian white samples of standard deviation `sd` (Box–Muller on a fixed LCG).
    fn white(len: usize, sd: f64, seed: u64) -> Vec<f64> {
        let mut s = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let mut u = move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        (0..len)
            .map(|_| {
                sd * libm::sqrt(-2.0 * libm::log(u()))
                    * libm::cos(2.0 * core::f64::consts::PI * u())
            })
            .collect()
    }

    #[test]
    fn one_bin_of_many_segments_has_welchs_hann_overlap_factor() {
        // Welch (1967): for 50 % overlap with a Hann window, var ≈ (1 + 2ρ²)/K with
        // ρ = 1/6 the windows' overlap correlation, for K large.
        let k = 4000;
        let starts: Vec<usize> = (0..k).map(|s| s * 128).collect();
        let edf = band_edf(256, &starts, 1);
        let want = 2.0 * k as f64 / (1.0 + 2.0 / 36.0);
        assert!((edf / want - 1.0).abs() < 1e-3, "{edf} vs {want}");
    }

    #[test]
    fn the_edf_matches_the_spread_of_the_level_over_seeds() {
        // The level's variance over 400 white records against 2·level²/ν.
        let (len, rate) = (4096, 100.0);
        let mut levels = Vec::new();
        let mut edf = 0.0;
        for seed in 0..400 {
            let x = white(len, 1.0, seed);
            let y = Series::at_rate("y", &x, rate).unwrap();
            let p = welch(y, None).unwrap();
            let nd = noise_density_with_error(y, &p, None).unwrap();
            levels.push(nd.value * nd.value);
            edf = nd.edf;
        }
        let n = levels.len() as f64;
        let mean = levels.iter().sum::<f64>() / n;
        let var = levels.iter().map(|l| (l - mean) * (l - mean)).sum::<f64>() / (n - 1.0);
        let measured = 2.0 * mean * mean / var;
        // The sample variance of 400 draws has relative sd √(2/399) ≈ 7 %: 3 of those.
        assert!(
            (measured / edf - 1.0).abs() < 0.21,
            "ν measured {measured}, predicted {edf}"
        );
    }

    #[test]
    fn sixty_eight_percent_intervals_cover_the_true_density() {
        // White noise of ARW N has density √2·N; 60 seeds of a 20 000-sample record.
        let (rate, arw) = (200.0, 0.5);
        let sd = arw_to_internal(arw) * libm::sqrt(rate);
        let truth = noise_density_from_arw(arw_to_internal(arw));
        let seeds = 60;
        let covered = (0..seeds)
            .filter(|&seed| {
                let x = white(20_000, sd, 1000 + seed);
                let y = Series::at_rate("y", &x, rate).unwrap();
                let p = welch(y, None).unwrap();
                let nd = noise_density_with_error(y, &p, None).unwrap();
                (nd.value - truth).abs() <= nd.std_err
            })
            .count();
        let fraction = covered as f64 / seeds as f64;
        assert!(
            (0.55..=0.80).contains(&fraction),
            "{covered} of {seeds} covered"
        );
    }
}
