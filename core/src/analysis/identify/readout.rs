//! The paper's read-outs (IEEE Std 952 Annex C): straight lines of known slope on the
//! log-log Allan deviation plot.

use super::BIAS_INSTABILITY_FACTOR;
use super::{check_curve, Estimate, IdentifyError, Method, NoiseTerms, Reason, Term};
use crate::analysis::allan::AllanCurve;

/// Largest distance between a curve point's local slope and a term's slope for the
/// read-out to use it: halfway to the neighbouring terms' slopes (which are ½ apart).
pub(crate) const SLOPE_TOLERANCE: f64 = 0.25;

/// Local slopes d ln σ / d ln τ: central differences inside, one-sided at the ends.
fn log_slopes(curve: &AllanCurve) -> Vec<f64> {
    let n = curve.len();
    let (lt, ls): (Vec<f64>, Vec<f64>) = (0..n)
        .map(|i| (libm::log(curve.tau_s[i]), libm::log(curve.adev[i])))
        .unzip();
    (0..n)
        .map(|i| {
            let (a, b) = (i.saturating_sub(1), (i + 1).min(n - 1));
            (ls[b] - ls[a]) / (lt[b] - lt[a])
        })
        .collect()
}

/// Estimate scaled from curve point `i` by `factor` (internal → paper units applied).
fn scaled(curve: &AllanCurve, i: usize, term: Term, factor: f64, method: Method) -> Estimate {
    let conv = |s: f64| term.to_paper_units(s * factor);
    let (lo, hi) = (conv(curve.lo[i]), conv(curve.hi[i]));
    Estimate {
        value: conv(curve.adev[i]),
        std_err: 0.5 * (hi - lo),
        lo,
        hi,
        method,
    }
}

/// Line of slope `target` through the point whose slope is closest to it; the term
/// is σ·`factor(τ)` there.
fn slope_readout(
    curve: &AllanCurve,
    slopes: &[f64],
    term: Term,
    target: f64,
    factor: impl Fn(f64) -> f64,
) -> Result<Estimate, Reason> {
    let dist = |i: usize| (slopes[i] - target).abs();
    let i = (0..slopes.len())
        .min_by(|&a, &b| dist(a).total_cmp(&dist(b)))
        .unwrap_or(0);
    if dist(i) > SLOPE_TOLERANCE {
        return Err(Reason::NoSlopeRegion {
            target_slope: target,
            nearest_slope: slopes[i],
        });
    }
    let tau_s = curve.tau_s[i];
    let method = Method::SlopeReadout {
        tau_s,
        slope: slopes[i],
    };
    Ok(scaled(curve, i, term, factor(tau_s), method))
}

/// B = σ_min / 0.664 at the curve's minimum, unless it lies at either end of the τ
/// range (then the floor is not seen).
fn minimum_readout(curve: &AllanCurve) -> Result<Estimate, Reason> {
    let i = (0..curve.len())
        .min_by(|&a, &b| curve.adev[a].total_cmp(&curve.adev[b]))
        .unwrap_or(0);
    let tau_s = curve.tau_s[i];
    if i == 0 || i + 1 == curve.len() {
        return Err(Reason::MinimumAtEdge { tau_s });
    }
    let method = Method::AllanMinimum { tau_s };
    Ok(scaled(
        curve,
        i,
        Term::BiasInstability,
        1.0 / BIAS_INSTABILITY_FACTOR,
        method,
    ))
}

/// The paper's read-outs from an Allan deviation curve (IEEE Std 952 Annex C):
/// - N: σ = N/√τ, the −½ line through the point of slope closest to −½, read at
///   τ = 1 s: N = σ(τᵢ)·√τᵢ;
/// - K: σ = K√(τ/3), the +½ line read at τ = 3 s: K = σ(τᵢ)·√(3/τᵢ);
/// - B: σ_min/0.664 (0.664 = √(2 ln 2/π)), the paper's "bias drift".
///
/// A slope term needs a point whose slope is within [`SLOPE_TOLERANCE`] of the target;
/// B needs the minimum away from both ends. Each interval is the curve's confidence
/// interval at the τ used, scaled the same way. Q and R are left to [`super::fit`].
///
/// ```
/// use gyroarray::analysis::allan::{AllanCurve, NoiseBasis, NoiseType};
/// use gyroarray::analysis::identify::{read_out, Term};
/// // An ideal white-noise curve σ = 0.01/√τ: N = 0.01 °/√s = 0.6 °/√h.
/// let tau_s = vec![0.1, 1.0, 10.0];
/// let adev: Vec<f64> = tau_s.iter().map(|t: &f64| 0.01 / t.sqrt()).collect();
/// let curve = AllanCurve {
///     lo: adev.iter().map(|a| 0.9 * a).collect(),
///     hi: adev.iter().map(|a| 1.1 * a).collect(),
///     tau_s, adev, m: vec![1, 10, 100], n_terms: vec![10; 3], edf: vec![50.0; 3],
///     noise: vec![NoiseType::WhiteFm; 3], noise_basis: vec![NoiseBasis::Given; 3],
/// };
/// let terms = read_out(&curve).unwrap();
/// let arw = terms.get(Term::AngleRandomWalk).unwrap();
/// assert!((arw.value - 0.6).abs() < 1e-12);
/// assert!(terms.get(Term::RateRandomWalk).is_none());
/// ```
///
/// # Errors
/// An empty or inconsistent curve ([`IdentifyError`]).
pub fn read_out(curve: &AllanCurve) -> Result<NoiseTerms, IdentifyError> {
    check_curve(curve)?;
    let mut out = NoiseTerms::default();
    if curve.len() < 3 {
        let reason = Reason::TooFewPoints {
            points: curve.len(),
            needed: 3,
        };
        for term in Term::POWER_LAW {
            out.set(term, Err(reason));
        }
        return Ok(out);
    }
    let slopes = log_slopes(curve);
    out.set(Term::Quantization, Err(Reason::FitOnly));
    let arw = slope_readout(curve, &slopes, Term::AngleRandomWalk, -0.5, libm::sqrt);
    out.set(Term::AngleRandomWalk, arw);
    out.set(Term::BiasInstability, minimum_readout(curve));
    let rrw = slope_readout(curve, &slopes, Term::RateRandomWalk, 0.5, |t| {
        libm::sqrt(3.0 / t)
    });
    out.set(Term::RateRandomWalk, rrw);
    out.set(Term::RateRamp, Err(Reason::FitOnly));
    Ok(out)
}
