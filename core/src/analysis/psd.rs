//! One-sided power spectral density of rate samples by Welch's method, and the noise
//! density read from it (paper Figure 12, Table 5).
//!
//! Conventions, chosen to match `scipy.signal.welch` defaults to rounding:
//! - periodic Hann window w_n = ½ − ½ cos(2πn/L), n = 0 … L−1 (L = `nperseg`);
//! - 50 % overlap: step L − ⌊L/2⌋; K = ⌊(M − ⌊L/2⌋)/step⌋ segments, samples after the
//!   last full segment are not used (as in scipy);
//! - each segment's mean is removed (`detrend='constant'`), then windowed;
//! - density scaling P_k = |X_k|²/(f_s Σ w²), doubled for 0 < k < L/2 (one-sided;
//!   DC and, for even L, the Nyquist bin are not doubled); the K periodograms are
//!   averaged (`average='mean'`).
//!
//! Units: rate in °/s and f_s in Hz give PSD in (°/s)²/Hz. For white rate noise of
//! angle random walk N (sample std N/√T), the one-sided PSD is 2N² = 2σ²/f_s and the
//! noise density √PSD = √2·N ([`crate::units::noise_density_from_arw`]).
//!
//! Default `nperseg`: 256 samples, as scipy, or the record length if shorter. Any
//! length works: powers of two use a radix-2 FFT, others Bluestein's algorithm.
//!
//! A record with gaps ([`crate::record::Gap`]): the segments are laid out from the start of
//! each gap-free stretch as in a record of its own, so only segments that cross no gap are
//! averaged (`segments` counts them), in the order of the stretches. The default `nperseg`
//! is then 256 or the longest stretch if shorter, and a stretch shorter than a segment adds
//! nothing. Without gaps this is the plain estimate, bit for bit.
//!
//! ```
//! use gyroarray::analysis::psd::{noise_density, welch};
//! use gyroarray::record::Series;
//! // A constant record has no power once each segment's mean is removed.
//! let psd = welch(Series::new("y", &[3.0; 1024], 0.01).unwrap(), None).unwrap();
//! assert_eq!((psd.nperseg, psd.segments), (256, 7));
//! assert!(psd.psd.iter().all(|&p| p == 0.0));
//! assert_eq!(noise_density(&psd, None).unwrap(), 0.0);
//! ```

pub mod fft;
pub mod level;
#[cfg(test)]
mod tests;

use fft::{Complex, Fft};

use crate::record::Series;
use serde::{Deserialize, Serialize};

/// Default segment length (scipy's default).
pub(crate) const DEFAULT_NPERSEG: usize = 256;

/// A one-sided power spectral density.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Psd {
    /// Bin frequencies k·f_s/L, k = 0 … ⌊L/2⌋, Hz.
    pub freq_hz: Vec<f64>,
    /// One-sided PSD, (°/s)²/Hz.
    pub psd: Vec<f64>,
    /// Segment length L actually used, samples.
    pub nperseg: usize,
    /// Number of segments averaged.
    pub segments: usize,
}

/// Why a PSD or noise density could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PsdError {
    /// The segment length is below 2 or above the record length.
    #[error(
        "nperseg: {nperseg} samples per segment with {len} samples; it must be at least 2 and at most the record length"
    )]
    InvalidNperseg {
        /// The segment length given or defaulted.
        nperseg: usize,
        /// Number of samples.
        len: usize,
    },
    /// The segment length is above the longest gap-free stretch of a record with gaps.
    #[error(
        "nperseg: {nperseg} samples per segment, but the record's longest gap-free stretch has {longest} samples; give at most that"
    )]
    NpersegAboveStretches {
        /// The segment length given.
        nperseg: usize,
        /// Samples in the longest stretch.
        longest: usize,
    },
    /// The frequency band is not 0 ≤ lo < hi ≤ Nyquist.
    #[error("band: {lo_hz}–{hi_hz} Hz; it must satisfy 0 ≤ lo < hi ≤ Nyquist = {nyquist_hz} Hz")]
    InvalidBand {
        /// Lower edge, Hz.
        lo_hz: f64,
        /// Upper edge, Hz.
        hi_hz: f64,
        /// Nyquist frequency of the PSD, Hz.
        nyquist_hz: f64,
    },
    /// No frequency bin lies in the band.
    #[error(
        "band: {lo_hz}–{hi_hz} Hz contains no frequency bin (bin spacing {df_hz} Hz); widen it or use a longer nperseg"
    )]
    EmptyBand {
        /// Lower edge, Hz.
        lo_hz: f64,
        /// Upper edge, Hz.
        hi_hz: f64,
        /// Bin spacing, Hz.
        df_hz: f64,
    },
    /// The PSD has fewer than two bins (not produced by [`welch`]).
    #[error("psd: fewer than two frequency bins; compute it with welch()")]
    MalformedPsd,
}

/// Periodic Hann window of length `n` (scipy `get_window('hann', n)`).
pub(crate) fn hann_periodic(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 0.5 - 0.5 * libm::cos(2.0 * core::f64::consts::PI * i as f64 / n as f64))
        .collect()
}

/// The segment length for `len` samples, checked.
fn segment_length(len: usize, nperseg: Option<usize>) -> Result<usize, PsdError> {
    let n = nperseg.unwrap_or(DEFAULT_NPERSEG.min(len));
    if n < 2 || n > len {
        return Err(PsdError::InvalidNperseg { nperseg: n, len });
    }
    Ok(n)
}

/// Adds |FFT(w·(x − x̄))|² of one segment to `acc`.
fn accumulate_segment(
    x: &[f64],
    window: &[f64],
    fft: &mut Fft,
    buf: &mut [Complex],
    acc: &mut [f64],
) {
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    for ((b, &v), &w) in buf.iter_mut().zip(x).zip(window) {
        *b = Complex::new((v - mean) * w, 0.0);
    }
    fft.process(buf);
    for (a, b) in acc.iter_mut().zip(buf.iter()) {
        *a += b.norm_sqr();
    }
}

/// Adds |FFT(w·(a − ā))|² + |FFT(w·(b − b̄))|² of two segments to `acc` with one
/// complex FFT: for z = a′ + i·b′ (a′, b′ the windowed segments, real),
/// A_k = (Z_k + Z̄_{n−k})/2 and B_k = (Z_k − Z̄_{n−k})/(2i), so
/// |A_k|² + |B_k|² = (|Z_k|² + |Z_{n−k}|²)/2.
fn accumulate_pair(
    a: &[f64],
    b: &[f64],
    window: &[f64],
    fft: &mut Fft,
    buf: &mut [Complex],
    acc: &mut [f64],
) {
    let (mean_a, mean_b) = (
        a.iter().sum::<f64>() / a.len() as f64,
        b.iter().sum::<f64>() / b.len() as f64,
    );
    for (((z, &u), &v), &w) in buf.iter_mut().zip(a).zip(b).zip(window) {
        *z = Complex::new((u - mean_a) * w, (v - mean_b) * w);
    }
    fft.process(buf);
    let n = buf.len();
    for (k, s) in acc.iter_mut().enumerate() {
        *s += 0.5 * (buf[k].norm_sqr() + buf[(n - k) % n].norm_sqr());
    }
}

/// The segment length for `y`, checked against its longest gap-free stretch.
fn segment_length_of(y: &Series<'_>, nperseg: Option<usize>) -> Result<usize, PsdError> {
    if y.gaps().is_empty() {
        return segment_length(y.len(), nperseg);
    }
    let longest = y.stretches().map(|r| r.len()).max().unwrap_or(0);
    match segment_length(longest, nperseg) {
        Err(PsdError::InvalidNperseg { nperseg, .. }) if nperseg >= 2 => {
            Err(PsdError::NpersegAboveStretches { nperseg, longest })
        }
        other => other,
    }
}

/// The first sample of every segment of length `n` at step `step`, stretch by stretch.
fn segment_starts(y: &Series<'_>, n: usize, step: usize) -> Vec<usize> {
    y.stretches()
        .flat_map(|r| {
            let count = if r.len() >= n {
                (r.len() - n / 2) / step
            } else {
                0
            };
            (0..count).map(move |s| r.start + s * step)
        })
        .collect()
}

/// Welch one-sided PSD of the rate series `y` (°/s), with the conventions of the module
/// docs (periodic Hann, 50 % overlap, per-segment mean removal, scipy's density scaling;
/// with gaps, the segments inside one gap-free stretch). `nperseg = None` uses 256 or the
/// record length (the longest stretch) if shorter. Welch, IEEE Trans. Audio Electroacoust.
/// 15(2), 1967.
///
/// # Errors
/// `nperseg` below 2 or above the record length (the longest stretch).
pub fn welch(y: Series<'_>, nperseg: Option<usize>) -> Result<Psd, PsdError> {
    let fs_hz = y.rate_hz();
    let n = segment_length_of(&y, nperseg)?;
    let step = n - n / 2;
    let starts = segment_starts(&y, n, step);
    let y = y.samples();
    let segments = starts.len();
    let window = hann_periodic(n);
    let mut fft = Fft::new(n);
    let mut buf = vec![Complex::default(); n];
    let mut acc = vec![0.0; n / 2 + 1];
    let segment = |s: usize| &y[starts[s]..starts[s] + n];
    for s in (0..segments - segments % 2).step_by(2) {
        accumulate_pair(
            segment(s),
            segment(s + 1),
            &window,
            &mut fft,
            &mut buf,
            &mut acc,
        );
    }
    if segments % 2 == 1 {
        accumulate_segment(segment(segments - 1), &window, &mut fft, &mut buf, &mut acc);
    }
    let scale = 1.0 / (fs_hz * window.iter().map(|w| w * w).sum::<f64>() * segments as f64);
    // Bins 1 … ⌈L/2⌉−1 have a negative-frequency twin; for odd L that includes ⌊L/2⌋.
    let doubled_end = n.div_ceil(2);
    let psd = acc
        .iter()
        .enumerate()
        .map(|(k, &a)| a * scale * if k > 0 && k < doubled_end { 2.0 } else { 1.0 })
        .collect();
    let freq_hz = (0..=n / 2).map(|k| k as f64 * fs_hz / n as f64).collect();
    Ok(Psd {
        freq_hz,
        psd,
        nperseg: n,
        segments,
    })
}

/// Noise density √(mean PSD over `band_hz`), °/s/√Hz, for the flat (white) part of
/// the spectrum. Bins with lo ≤ f ≤ hi are averaged; the mean (not the median) is
/// used because it is unbiased for averaged periodograms. Default band: 10 % to 40 %
/// of the Nyquist frequency, away from the DC and Nyquist edges and from anti-alias
/// roll-off. For white noise of ARW N it estimates √2·N.
///
/// # Errors
/// A band outside 0 ≤ lo < hi ≤ Nyquist, a band with no bin, or a malformed `psd`.
pub fn noise_density(psd: &Psd, band_hz: Option<(f64, f64)>) -> Result<f64, PsdError> {
    let in_band = &psd.psd[band(psd, band_hz)?];
    Ok(libm::sqrt(
        in_band.iter().sum::<f64>() / in_band.len() as f64,
    ))
}

/// Number of bins [`noise_density`] averages over `band_hz` of `psd`.
///
/// # Errors
/// As [`noise_density`].
pub(crate) fn band_bins(psd: &Psd, band_hz: Option<(f64, f64)>) -> Result<usize, PsdError> {
    band(psd, band_hz).map(|r| r.len())
}

/// The indices of the bins with lo ≤ f ≤ hi (the default band of [`noise_density`] when
/// `band_hz` is `None`), checked.
fn band(psd: &Psd, band_hz: Option<(f64, f64)>) -> Result<core::ops::Range<usize>, PsdError> {
    if psd.freq_hz.len() < 2 || psd.freq_hz.len() != psd.psd.len() {
        return Err(PsdError::MalformedPsd);
    }
    let df_hz = psd.freq_hz[1] - psd.freq_hz[0];
    let nyquist_hz = 0.5 * df_hz * psd.nperseg as f64;
    let (lo_hz, hi_hz) = band_hz.unwrap_or((0.1 * nyquist_hz, 0.4 * nyquist_hz));
    if !(lo_hz >= 0.0 && lo_hz < hi_hz && hi_hz <= nyquist_hz) {
        return Err(PsdError::InvalidBand {
            lo_hz,
            hi_hz,
            nyquist_hz,
        });
    }
    // The frequencies increase, so the bins inside form one run.
    let start = psd.freq_hz.iter().position(|f| *f >= lo_hz);
    let end = psd.freq_hz.iter().rposition(|f| *f <= hi_hz);
    match (start, end) {
        (Some(a), Some(b)) if a <= b => Ok(a..b + 1),
        _ => Err(PsdError::EmptyBand {
            lo_hz,
            hi_hz,
            df_hz,
        }),
    }
}
