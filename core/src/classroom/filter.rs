//! The filter's exercise: the √q_ω of a bandwidth, found on the steady-state filter, and the
//! virtual gyro's ARW there.

use nalgebra::DMatrix;

use super::exercises::{err, mistake, number_part};
use super::{Answer, ClassroomError, Exercise, Mistake, Tolerance};
use crate::format::{bandwidth, number, sig};
use crate::fusion::{self, freq, theory};
use crate::model::config::ArrayConfig;
use crate::model::ArrayModel;
use crate::units;

/// The steady-state filter of `config` with √q_ω = `sqrt_q`: its model, gain and −3 dB
/// bandwidth (0 where even the DC gain is below −3 dB, ∞ where it is reached only above
/// Nyquist).
fn filter_at(
    config: &ArrayConfig,
    sqrt_q: f64,
) -> Result<(ArrayModel, DMatrix<f64>, f64), ClassroomError> {
    let mut c = config.clone();
    c.filter.sqrt_q_omega_deg_h_rt_s = sqrt_q;
    let model = c.validate().map_err(|e| err(e.to_string()))?;
    let gain = fusion::filter_for(&model)
        .and_then(|f| Ok(f.steady_gain_doubling()?))
        .map_err(|e| err(e.to_string()))?;
    let bw = match freq::bandwidth_3db(&gain, model.period_s()) {
        Ok(f) => f,
        Err(freq::FreqError::DcGainBelowHalfPower { .. }) => 0.0,
        Err(freq::FreqError::NotReachedBelowNyquist { .. }) => f64::INFINITY,
        Err(e) => return Err(err(e.to_string())),
    };
    Ok((model, gain, bw))
}

/// The virtual gyro's ARW (°/√h) below the filter's bandwidth: white noise passes with the
/// filter's zero-frequency weights g = G(1)·c ([`theory::kalman_dc_weights`]), so its level
/// is √(gᵀRg) with R the ARW covariance.
pub fn virtual_gyro_arw(model: &ArrayModel) -> Result<f64, ClassroomError> {
    let g = theory::kalman_dc_weights(&model.rrw_covariance(), model.q_omega())
        .map_err(|e| err(e.to_string()))?;
    let r = model.arw_covariance();
    Ok(units::arw_from_internal(libm::sqrt(
        (g.transpose() * &r * &g)[(0, 0)],
    )))
}

/// The wrong ARWs a student is likely to give: one gyro's, and the virtual gyro's scaled
/// with the bandwidth (as if the ARW were the total noise), where the bandwidth is one.
fn arw_mistakes(single: f64, arw: f64, target_hz: f64, bw_now_hz: f64) -> Vec<Mistake> {
    let mut m = vec![mistake(
        single,
        "that is one gyro's ARW: the filter still averages the gyros below its bandwidth.",
    )];
    let scaled = arw * libm::sqrt(target_hz / bw_now_hz);
    if scaled.is_finite() && bw_now_hz > 0.0 {
        m.push(mistake(
            scaled,
            "the bandwidth sets how much noise above it passes, but the ARW is the white-noise level below it.",
        ));
    }
    m
}

/// The bandwidth/ARW trade-off: the √q_ω that gives a −3 dB bandwidth of a tenth of Nyquist
/// (found by bisection on the steady-state filter), and the virtual gyro's ARW there.
///
/// # Errors
/// A model the filter cannot run (a gyro without ARW or RRW), or no √q_ω up to 10⁹ °/h/√s
/// reaching the bandwidth.
pub fn bandwidth_arw(model: &ArrayModel) -> Result<Answer, ClassroomError> {
    let config = model.config();
    let rate = model.sample_rate_hz();
    let target = rate / 20.0;
    let (_, gain_now, bw_now) = filter_at(config, config.filter.sqrt_q_omega_deg_h_rt_s)?;
    let arw_now = virtual_gyro_arw(model)?;
    // Bisection on log √q_ω: the bandwidth grows with q_ω.
    let (mut lo, mut hi) = (0.0f64, 9.0f64);
    if filter_at(config, 10f64.powf(hi))?.2 < target {
        return Err(err("no √q_ω up to 10⁹ °/h/√s gives this bandwidth"));
    }
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if filter_at(config, 10f64.powf(mid))?.2 < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let sqrt_q = 10f64.powf(hi);
    let (m, gain, bw) = filter_at(config, sqrt_q)?;
    let arw = virtual_gyro_arw(&m)?;
    let single = model
        .arw()
        .iter()
        .map(|&a| units::arw_from_internal(a))
        .sum::<f64>()
        / model.gyros() as f64;
    let probe = 2.0 * target;
    let amp = |g: &DMatrix<f64>| {
        freq::response(g, model.period_s(), probe)
            .map(|c| libm::hypot(c.re, c.im))
            .map_err(|e| err(e.to_string()))
    };
    let (amp_now, amp_new) = (amp(&gain_now)?, amp(&gain)?);
    let n = model.gyros();
    let parts = vec![
        number_part(
            "sqrt_q",
            format!("The √q_ω (°/h/√s) that gives a −3 dB bandwidth of {} Hz:", sig(target, 3)),
            sqrt_q,
            Tolerance::Relative(0.05),
            "°/h/√s",
            vec![],
            "the bandwidth grows with √q_ω: move the what-if panel's √q_ω slider and watch its −3 dB bandwidth.",
        ),
        number_part(
            "arw",
            "The virtual gyro's ARW (°/√h) with that √q_ω:".into(),
            arw,
            Tolerance::Relative(0.03),
            "°/√h",
            arw_mistakes(single, arw, target, bw_now.min(rate / 2.0)),
            "the ARW is the white-noise level at frequencies well below the bandwidth, where the filter weighs each gyro with its zero-frequency weights g = G(1)·c (c the optimal weights).",
        ),
    ];
    let steps = vec![
        format!(
            "Now: √q_ω = {} °/h/√s gives a −3 dB bandwidth of {} at {} Hz sampling.",
            number(config.filter.sqrt_q_omega_deg_h_rt_s, 4),
            bandwidth(Some(bw_now)),
            number(rate, 4)
        ),
        format!(
            "The bandwidth rises with q_ω; searching √q_ω for {} Hz gives √q_ω = {} °/h/√s (bandwidth {}).",
            sig(target, 3),
            number(sqrt_q, 4),
            bandwidth(Some(bw))
        ),
        format!(
            "Below the bandwidth the filter weighs the gyros with g = G(1)·c, G(1) = q_ω/(q_ω + D_vg): \
             its ARW is √(gᵀRg) = {} °/√h, against {} °/√h now and {} °/√h for one gyro (√N = {} for \
             {n} independent equal gyros).",
            sig(arw, 4),
            sig(arw_now, 4),
            sig(single, 4),
            sig((n as f64).sqrt(), 4)
        ),
        format!(
            "So the ARW hardly moves (G(1) stays near 1): the bandwidth decides how much of the noise \
             above it passes, and of a fast input with it (a {} Hz input passes with amplitude {} \
             instead of {}), not the white-noise level below it.",
            sig(probe, 3),
            sig(amp_new, 3),
            sig(amp_now, 3)
        ),
    ];
    Ok(Answer {
        exercise: Exercise::BandwidthArw,
        question: format!(
            "Section 1's filter samples at {} Hz. Tune √q_ω for a −3 dB bandwidth of {} Hz (a tenth of \
             Nyquist) and say what the virtual gyro's ARW becomes.",
            number(rate, 4),
            sig(target, 3)
        ),
        parts,
        steps,
    })
}
