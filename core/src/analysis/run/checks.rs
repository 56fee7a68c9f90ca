//! Verdicts on one row of a run: two estimates of one quantity cross-checked within their
//! errors ([`noise_density_check`]), a reduction factor measured against its theory
//! ([`versus_theory`]), and the optimal combination set against the plain mean
//! ([`versus_mean`]), so that no row shows a number its neighbours deny without a word.

use super::*;
use crate::analysis::identify::Term;

/// Standard errors beyond which two estimates of one quantity disagree.
pub(crate) const DISAGREE_Z: f64 = 3.0;

/// A row's noise density measured (Welch) and predicted from its Allan terms.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub(crate) struct NoiseDensityCheck {
    /// What the Allan terms predict for the mean one-sided PSD over the Welch band, square
    /// rooted, °/s/√Hz: √(mean over the band's bins of 2N² + B²/(πf) + K²/(2π²f²)) with the
    /// row's ARW N, bias instability B (where resolved) and RRW K (where resolved); its error
    /// from theirs (taken as independent).
    pub(crate) from_terms_deg_s_rt_hz: Value,
    /// (measured − predicted) / √(se² + se²).
    pub(crate) z: f64,
    /// |z| ≤ [`DISAGREE_Z`].
    pub(crate) agrees: bool,
    /// When they disagree, in words.
    pub(crate) statement: Option<String>,
}

/// [`NoiseDensityCheck`] of the row `name` with its `terms` and `psd`; `None` without an ARW.
pub(super) fn noise_density_check(
    name: &str,
    terms: &RowTerms,
    psd: &Psd,
) -> Option<NoiseDensityCheck> {
    let (arw, nd) = (terms.get(RowTerm::Arw)?, terms.get(RowTerm::NoiseDensity)?);
    let bins: Vec<f64> = {
        let nyquist = psd.freq_hz.last().copied()?;
        psd.freq_hz
            .iter()
            .copied()
            .filter(|&f| f >= 0.1 * nyquist && f <= 0.4 * nyquist && f > 0.0)
            .collect()
    };
    if bins.is_empty() {
        return None;
    }
    let n_bins = bins.len() as f64;
    let inv_f = bins.iter().map(|f| 1.0 / f).sum::<f64>() / n_bins;
    let inv_f2 = bins.iter().map(|f| 1.0 / (f * f)).sum::<f64>() / n_bins;
    let pi = core::f64::consts::PI;
    // Internal units: N °/√s, B °/s, K °/s/√s.
    let n = units::arw_to_internal(arw.value);
    let n_se = units::arw_to_internal(arw.std_err);
    let (b, b_se) = terms.get(RowTerm::BiasInstability).map_or((0.0, 0.0), |v| {
        (
            units::bias_to_internal(v.value),
            units::bias_to_internal(v.std_err),
        )
    });
    let (k, k_se) = terms.get(RowTerm::Rrw).map_or((0.0, 0.0), |v| {
        (
            units::rrw_to_internal(v.value),
            units::rrw_to_internal(v.std_err),
        )
    });
    let s = 2.0 * n * n + b * b * inv_f / pi + k * k * inv_f2 / (2.0 * pi * pi);
    // d S = 4N dN + 2B dB /π ⟨1/f⟩ + K dK/π² ⟨1/f²⟩; √S has half the relative error.
    let s_se = libm::sqrt(
        (4.0 * n * n_se).powi(2)
            + (2.0 * b * b_se * inv_f / pi).powi(2)
            + (k * k_se * inv_f2 / (pi * pi)).powi(2),
    );
    let predicted = Value {
        value: libm::sqrt(s),
        std_err: s_se / (2.0 * libm::sqrt(s)),
        basis: arw.basis,
    };
    let z = (nd.value - predicted.value) / libm::hypot(nd.std_err, predicted.std_err);
    let agrees = z.abs() <= DISAGREE_Z;
    let statement = (!agrees).then(|| {
        use crate::format::{sig, value_se};
        format!(
            "{name}: the noise density measured, {} °/s/√Hz, and the one its Allan terms predict over the same band, {} °/s/√Hz, differ by {} standard errors: {}",
            value_se(nd.value, nd.std_err, 2),
            value_se(predicted.value, predicted.std_err, 2),
            sig(z.abs(), 2),
            if z < 0.0 {
                "the spectrum is below its white noise there, as after a low-pass filter (the sensor's own, or a fusion filter's bandwidth), so the ARW of the Allan curve and the noise density do not measure one white noise"
            } else {
                "the spectrum holds more than the Allan terms there (a term the model lacks, or content that is not noise)"
            }
        )
    });
    Some(NoiseDensityCheck {
        from_terms_deg_s_rt_hz: predicted,
        z,
        agrees,
        statement,
    })
}

/// Whether a measured value and its theory agree.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub(crate) enum Verdict {
    /// Within [`DISAGREE_Z`] standard errors of their difference.
    Agrees,
    /// Beyond them.
    Differs,
    /// The theory's input has no standard error, so the difference has none.
    CannotCompare,
}

/// A value measured on a row set against its theory.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub(crate) struct VersusTheory {
    /// Agrees, differs, or cannot be compared.
    pub(crate) verdict: Verdict,
    /// (measured − theory) / √(se_measured² + se_theory²), se_theory = 0 for an exact
    /// theory; `None` when it cannot be formed.
    pub(crate) z: Option<f64>,
    /// Unless they agree, in words.
    pub(crate) statement: Option<String>,
}

/// The `what` of row `name`, `measured` against its `theory` value with `spread`: they agree
/// when |z| ≤ [`DISAGREE_Z`] with z = (measured − theory)/√(se_m² + se_t²) (the two errors
/// taken as independent: the theory's come from other estimates than the measurement's);
/// `None` without both values.
pub(super) fn versus_theory(
    name: &str,
    what: &str,
    measured: Option<&Value>,
    theory: Option<f64>,
    spread: &Spread,
) -> Option<VersusTheory> {
    use crate::format::{sig, value_se};
    let (m, t) = (measured?, theory?);
    let shown = value_se(m.value, m.std_err, 2);
    let t_se = match spread {
        Spread::Exact => 0.0,
        Spread::StdErr(se) => *se,
        Spread::Unknown(why) => {
            return Some(VersusTheory {
                verdict: Verdict::CannotCompare,
                z: None,
                statement: Some(format!(
                    "{name}: the {what} measured, {shown}, cannot be set against its theory, {}: {why}, so their difference has no error",
                    sig(t, 4)
                )),
            })
        }
    };
    let scale = libm::hypot(m.std_err, t_se);
    let z = if scale > 0.0 {
        (m.value - t) / scale
    } else if m.value == t {
        0.0
    } else {
        f64::INFINITY.copysign(m.value - t)
    };
    let agrees = z.abs() <= DISAGREE_Z;
    let theory_text = match spread {
        Spread::StdErr(se) => value_se(t, *se, 2),
        _ => format!("{} (exact for its model)", sig(t, 4)),
    };
    Some(VersusTheory {
        verdict: if agrees {
            Verdict::Agrees
        } else {
            Verdict::Differs
        },
        z: Some(z),
        statement: (!agrees).then(|| {
            format!(
                "{name}: the {what} measured, {shown}, and its theory, {theory_text}, differ by {} standard errors: the record's noise is not the model the theory assumes ({} than it predicts)",
                sig(z.abs(), 2),
                if z < 0.0 { "less reduction" } else { "more reduction" }
            )
        }),
    })
}

/// The optimal combination's term measured above the plain mean's, with why.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub(crate) struct WorseThanMean {
    /// ARW or RRW.
    pub(crate) term: Term,
    /// (optimal − mean) / √(se² + se²).
    pub(crate) z: f64,
    /// Why, in words.
    pub(crate) reason: String,
}

/// Each of ARW and RRW where the optimal combination `olc` (weights minimising what `basis`
/// says) measures above the mean `mean`, with the reason: within their errors; the term its
/// weights do not minimise; or weights optimal for a covariance that does not describe the
/// record (`source` says where the covariance came from).
pub(super) fn versus_mean(
    olc: &CombinedAnalysis,
    mean: &CombinedAnalysis,
    basis: OlcBasis,
    source: Option<ModelSource>,
) -> Vec<WorseThanMean> {
    let pick = |c: &CombinedAnalysis, t| c.analysis.output.terms.get(RowTerm::of(t)?).copied();
    let minimised = match basis {
        OlcBasis::RrwCovariance => Term::RateRandomWalk,
        OlcBasis::WhiteNoiseCovariance => Term::AngleRandomWalk,
    };
    let words = |t: Term| match t {
        Term::AngleRandomWalk => "ARW (white noise)",
        _ => "RRW (drift)",
    };
    let mut out = Vec::new();
    for term in [Term::AngleRandomWalk, Term::RateRandomWalk] {
        let (Some(o), Some(m)) = (pick(olc, term), pick(mean, term)) else {
            continue;
        };
        if o.value <= m.value {
            continue;
        }
        let z = (o.value - m.value) / libm::hypot(o.std_err, m.std_err);
        let reason = if z <= 2.0 {
            format!(
                "its {} is above the mean's by {} standard errors, within their errors: on this record the two do not differ",
                words(term),
                crate::format::sig(z, 2)
            )
        } else if term != minimised {
            format!(
                "its {} is above the mean's by {} standard errors: its weights minimise the {}, not the {}, and the mean spreads the white noise most evenly",
                words(term),
                crate::format::sig(z, 2),
                words(minimised),
                words(term)
            )
        } else {
            let covariance = match basis {
                OlcBasis::RrwCovariance => "RRW covariance",
                OlcBasis::WhiteNoiseCovariance => "white-noise covariance",
            };
            let whence = match source {
                Some(ModelSource::Simulated) => "of the simulated model",
                Some(ModelSource::Given) => "of the given model",
                _ => "estimated from this record (by fits that may not describe its noise)",
            };
            format!(
                "its {} is above the mean's by {} standard errors: its weights are optimal for the {covariance} {whence}, and the record's own noise is not that",
                words(term),
                crate::format::sig(z, 2)
            )
        };
        out.push(WorseThanMean {
            term,
            z,
            reason: format!("The optimal combination: {reason}."),
        });
    }
    out
}

#[cfg(test)]
mod tests;

/// Samples per block whose own mean [`output_filter`] removes, so that a drift slower than
/// a block does not pass for a filter.
const FILTER_BLOCK: usize = 1024;

/// Fewest blocks of [`FILTER_BLOCK`] samples from whose spread [`output_filter`] measures
/// its estimate's standard error (a shorter record cannot tell).
const FILTER_MIN_BLOCKS: usize = 8;

/// Why the fit of channel `name` (series `y`) had to start above the shortest τ, in words:
/// the rate's lag-1 autocorrelation ρ₁ (pairs within blocks of [`FILTER_BLOCK`] samples of a
/// stretch, each block's mean removed), where white noise gives 0 ± 1/√n, with the
/// correlation time −τ₀/ln ρ₁ of the first-order low-pass that would give it. `None` unless
/// ρ₁ stands [`DISAGREE_Z`] standard errors and 0.05 above zero, and the same ρ₁ with the
/// whole record's mean removed agrees within 10 % (else the drift, not a filter, makes
/// neighbours alike, and the record cannot tell), and there are [`FILTER_MIN_BLOCKS`]
/// blocks to measure the estimate's own standard error by.
///
/// That error is the ratio estimator's: ρ₁ = Σc_b/Σv_b over blocks b (c_b the block's sum
/// of neighbour products, v_b its sum of squares), so var ρ₁ ≈ B/(B−1)·Σ(c_b − ρ₁v_b)²/(Σv_b)²,
/// from the blocks' own spread whatever the filter; τ_c's follows by the delta method,
/// se(τ_c) = τ₀·se(ρ₁)/(ρ₁·ln²ρ₁).
pub(super) fn output_filter(name: &str, y: Series<'_>) -> Option<String> {
    let x = y.samples();
    // (c_b, v_b, pairs) of each block of `len` samples, each less its own mean.
    let blocks = |len: usize| -> Vec<(f64, f64, usize)> {
        y.stretches()
            .flat_map(|s| x[s].chunks(len).filter(|b| b.len() > 1))
            .map(|b| {
                let m = b.iter().sum::<f64>() / b.len() as f64;
                let v = b.iter().map(|u| (u - m) * (u - m)).sum::<f64>();
                let c = b.windows(2).map(|w| (w[0] - m) * (w[1] - m)).sum::<f64>();
                (c, v, b.len() - 1)
            })
            .collect()
    };
    let ratio = |bs: &[(f64, f64, usize)]| {
        let (c, v) = bs.iter().fold((0.0, 0.0), |(c, v), b| (c + b.0, v + b.1));
        (c / v, v)
    };
    let (parts, whole) = (blocks(FILTER_BLOCK), ratio(&blocks(x.len())).0);
    let ((rho, v), pairs) = (ratio(&parts), parts.iter().map(|b| b.2).sum::<usize>());
    let null_se = 1.0 / (pairs as f64).sqrt();
    let filtered = rho > 0.05 && rho > DISAGREE_Z * null_se && rho < 1.0;
    let b = parts.len();
    if !(filtered && (whole - rho).abs() <= 0.1 * rho && b >= FILTER_MIN_BLOCKS) {
        return None;
    }
    let spread = parts.iter().map(|p| (p.0 - rho * p.1).powi(2)).sum::<f64>();
    let se = libm::sqrt(spread * b as f64 / (b - 1) as f64) / v;
    let ln = libm::log(rho);
    let (tau_c_ms, tau_c_se) = (
        -1e3 * y.period_s() / ln,
        1e3 * y.period_s() * se / (rho * ln * ln),
    );
    Some(format!(
        "{name}: output filtered, correlation time ≈ {} ms: neighbouring samples correlate \
         (lag-1 autocorrelation {}, where white noise gives 0 ± {}), as after a first-order \
         low-pass with that time; the Allan curve's shortest τ show the filter, not the noise",
        crate::format::value_se(tau_c_ms, tau_c_se, 2),
        crate::format::value_se(rho, se, 3),
        crate::format::sig(null_se, 1),
    ))
}
