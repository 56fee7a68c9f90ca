//! One function per [`Exercise`]: its [`Answer`] for the settings given, computed by the
//! theory (eqs. 26–27), the steady-state filter, the Monte Carlo of both correlation
//! estimators, or the analysis of a log.

use nalgebra::DMatrix;

use super::{Answer, Choice, ClassroomError, Exercise, Expected, Mistake, Part, Tolerance};
use crate::analysis::correlation::MonteCarlo;
use crate::analysis::run::RunAnalysis;
use crate::format::{number, sig};
use crate::fusion::{self, freq, theory};
use crate::model::config::{ArrayConfig, Correlation};
use crate::model::{ArrayModel, MAX_GYROS};
use crate::reproduce::{Table5Term, TheoryTerms, PAPER_TABLE5};
use crate::units;

/// The pair of gyros (0-based, i < j) whose ρ the Monte Carlo exercise asks about.
pub const MC_PAIR: (usize, usize) = (0, 1);

/// The channel of the log the real-log exercise asks about (0-based).
pub const REAL_LOG_CHANNEL: usize = 0;

fn err(text: impl Into<String>) -> ClassroomError {
    ClassroomError(text.into())
}

fn number_part(
    key: &str,
    label: String,
    value: f64,
    tolerance: Tolerance,
    unit: &str,
    mistakes: Vec<Mistake>,
    hint: &str,
) -> Part {
    Part {
        key: key.into(),
        label,
        expected: Expected::Number {
            value,
            tolerance,
            unit: unit.into(),
            mistakes,
        },
        hint: hint.into(),
    }
}

fn mistake(value: f64, hint: &str) -> Mistake {
    Mistake {
        value,
        hint: hint.into(),
    }
}

fn yes_no(correct_yes: bool) -> Expected {
    Expected::Choice {
        options: vec![
            Choice {
                name: "yes".into(),
                label: "yes".into(),
            },
            Choice {
                name: "no".into(),
                label: "no".into(),
            },
        ],
        correct: if correct_yes { "yes" } else { "no" }.into(),
    }
}

/// The positive-definite limit: the most negative constant ρ for the config's N gyros,
/// −1/(N−1) ([`theory::rho_range`]); and, when the config's ρ is a negative constant, the
/// largest array that ρ allows. The config need not be valid (a ρ beyond the limit is the
/// point of the exercise); only its N must be an array's.
///
/// # Errors
/// N below 2 or above [`MAX_GYROS`].
pub fn pd_limit(config: &ArrayConfig) -> Result<Answer, ClassroomError> {
    let n = config.gyros;
    if !(2..=MAX_GYROS).contains(&n) {
        return Err(err(format!(
            "this exercise needs an array of 2 to {MAX_GYROS} gyros: set gyros N in section 1 (it is {n})"
        )));
    }
    let lower = theory::rho_range(n).map_err(|e| err(e.to_string()))?.lower;
    let nf = n as f64;
    let mut parts = vec![number_part(
        "rho",
        format!("The most negative constant ρ that {n} gyros can have (the open bound):"),
        lower,
        Tolerance::Relative(0.005),
        "",
        vec![
            mistake(
                -1.0 / nf,
                "that is −1/N. Write the eigenvalue of the all-ones direction: the matrix times 1 is (1 + (N−1)ρ)·1.",
            ),
            mistake(
                -1.0,
                "ρ = −1 is the limit of a single pair only; with more gyros they cannot all be opposed to one another.",
            ),
            mistake(
                -lower,
                "check the sign: the bound is for negative ρ.",
            ),
        ],
        "the correlation matrix (1 − ρ)I + ρ11ᵀ has eigenvalues 1 + (N−1)ρ (once) and 1 − ρ (N−1 times): which reaches zero as ρ falls?",
    )];
    let mut steps = vec![
        format!(
            "The constant-ρ correlation matrix of eq. 26 is (1 − ρ)I + ρ11ᵀ. Its eigenvalues are \
             1 + (N−1)ρ, along 1 = (1, …, 1), and 1 − ρ, {} times, along every direction with zero sum.",
            n - 1
        ),
        "Positive definite means every eigenvalue > 0: 1 − ρ > 0 gives ρ < 1, and 1 + (N−1)ρ > 0 gives ρ > −1/(N−1).".into(),
        format!(
            "For N = {n}: ρ > −1/{} = {}. At the bound the sum of the gyros' drifts has zero \
             variance: every drift cancels in the sum, which no real array does.",
            n - 1,
            number(lower, 6)
        ),
    ];
    if let Correlation::Constant(rho) = config.rrw_correlation {
        if rho < 0.0 && rho > -1.0 {
            let largest = (2usize..)
                .take_while(|&m| 1.0 + (m as f64 - 1.0) * rho > 0.0)
                .last()
                .unwrap_or(1);
            parts.push(number_part(
                "n_max",
                format!("The largest number of gyros that can share section 1's ρ = {rho}:"),
                largest as f64,
                Tolerance::Absolute(1e-9),
                "gyros",
                vec![mistake(
                    largest as f64 + 1.0,
                    "at that N, 1 + (N−1)ρ is ≤ 0: the bound is strict.",
                )],
                "solve 1 + (N−1)ρ > 0 for N, then take the largest whole number that satisfies it strictly.",
            ));
            steps.push(format!(
                "For ρ = {rho}: 1 + (N−1)ρ > 0 needs N < 1 − 1/ρ = {}, so at most {largest} gyros.",
                number(1.0 - 1.0 / rho, 5)
            ));
        }
    }
    Ok(Answer {
        exercise: Exercise::PdLimit,
        question: format!(
            "Section 1 has N = {n} gyros, and it refuses a constant ρ that is too negative. Find \
             the limit from the correlation matrix, not by trying values."
        ),
        parts,
        steps,
    })
}

/// Drift reduction factor against √N: RF of the model's gyros with their RRW correlation
/// removed (√N for equal gyros) and with it (eq. 27, or 1/(1ᵀQ_b⁻¹1) for a matrix).
///
/// # Errors
/// A gyro without RRW (Q_b singular).
pub fn rf_sqrt_n(model: &ArrayModel) -> Result<Answer, ClassroomError> {
    let n = model.gyros();
    let qb = model.rrw_covariance();
    let uncorrelated = DMatrix::from_diagonal(&qb.diagonal());
    let th =
        |e: theory::TheoryError| err(format!("{e}; give every gyro a positive RRW in section 1"));
    let rf0 = theory::reduction_factors(&uncorrelated).map_err(th)?;
    let rf = theory::reduction_factors(&qb).map_err(th)?;
    let nf = n as f64;
    let constant = match model.config().rrw_correlation {
        Correlation::Constant(r) => Some(r),
        Correlation::Matrix(_) => None,
    };
    let rho_words = constant.map_or("section 1's correlation matrix".to_string(), |r| {
        format!("section 1's ρ = {r}")
    });
    let parts = vec![
        number_part(
            "rf0",
            format!("RF of the {n} gyros if their drifts were uncorrelated (ρ = 0):"),
            rf0.rf_vs_mean,
            Tolerance::Relative(0.01),
            "",
            vec![mistake(
                nf,
                "that is the ratio of variances; RF is the ratio of deviations (RRW), √(σ_b²/D_vg).",
            )],
            "with independent drifts the mean's variance is σ_b²/N.",
        ),
        number_part(
            "rf",
            format!("RF of the same gyros with {rho_words}:"),
            rf.rf_vs_mean,
            Tolerance::Relative(0.01),
            "",
            vec![
                mistake(
                    rf0.rf_vs_mean,
                    "that is the uncorrelated value: correlation changes the variance of the combination.",
                ),
                mistake(
                    rf.rf_vs_mean * rf.rf_vs_mean,
                    "that is RF², the number of uncorrelated gyros the array is worth; take the square root.",
                ),
            ],
            "eq. 27: D_vg = σ_b²(1 + (N−1)ρ)/N and RF = √(σ_b²/D_vg).",
        ),
    ];
    let mut steps = vec![
        format!(
            "Without correlation Q_b is diagonal and D_vg = 1/Σ(1/σ_i²); for equal gyros D_vg = σ_b²/N, \
             so RF = √N = {} for N = {n}.",
            sig(nf.sqrt(), 4)
        ),
        format!(
            "Here RF without correlation = {} (the gyros' own RRWs, their correlation removed).",
            sig(rf0.rf_vs_mean, 4)
        ),
    ];
    match constant {
        Some(r) => steps.push(format!(
            "With constant ρ = {r} (eq. 27): RF = √(N/(1 + (N−1)ρ)) = √({n}/{}) = {}.",
            sig(1.0 + (nf - 1.0) * r, 4),
            sig(rf.rf_vs_mean, 4)
        )),
        None => steps.push(format!(
            "With a correlation matrix: D_vg = 1/(1ᵀQ_b⁻¹1) and RF = √(mean σ_i²/D_vg) = {}.",
            sig(rf.rf_vs_mean, 4)
        )),
    }
    steps.push(format!(
        "So the array is worth RF² = {} uncorrelated gyros: {} than √N.",
        sig(rf.rf_vs_mean * rf.rf_vs_mean, 4),
        if rf.rf_vs_mean > rf0.rf_vs_mean * (1.0 + 1e-9) {
            "negative correlation does better"
        } else if rf.rf_vs_mean < rf0.rf_vs_mean * (1.0 - 1e-9) {
            "positive correlation does worse"
        } else {
            "no better and no worse"
        }
    ));
    Ok(Answer {
        exercise: Exercise::RfSqrtN,
        question: format!(
            "Section 1's {n} gyros are fused into one virtual gyro (q_ω → ∞). By how much does \
             the fusion reduce the drift (RRW) against one gyro?"
        ),
        parts,
        steps,
    })
}

/// The estimator spread: over `mc`'s runs (seeds from `seed` on), which estimator of ρ for the pair [`MC_PAIR`] lands
/// nearer the truth (root-mean-square error √(bias² + spread²)), and the paper method's RMS
/// error.
///
/// # Errors
/// Fewer than two gyros, or a method that gave no estimate of the pair.
pub fn estimator_spread(mc: &MonteCarlo, seed: u64) -> Result<Answer, ClassroomError> {
    let (i, j) = MC_PAIR;
    if mc.truth.len() <= j {
        return Err(err("this exercise needs at least 2 gyros in section 1"));
    }
    let truth = mc.truth[j][i];
    let rms = |s: &crate::analysis::correlation::Spread| {
        let bias = s.mean[j][i] - truth;
        (
            bias,
            s.std[j][i],
            libm::sqrt(bias * bias + s.std[j][i] * s.std[j][i]),
        )
    };
    let (pb, ps, prms) = rms(&mc.paper);
    let (ab, aspread, arms) = rms(&mc.allan);
    if !(prms.is_finite() && arms.is_finite()) {
        return Err(err(
            "the Monte Carlo gave no estimate of ρ12 for one of the methods: lengthen section 1's record so the drift shows",
        ));
    }
    let pair = format!("ρ{}{}", i + 1, j + 1);
    let better = if arms <= prms { "allan" } else { "paper" };
    let parts = vec![
        Part {
            key: "better".into(),
            label: format!("Which estimator of {pair} lands nearer the truth over the runs?"),
            expected: Expected::Choice {
                options: vec![
                    Choice {
                        name: "paper".into(),
                        label: "the paper's method (eqs. 12–17)".into(),
                    },
                    Choice {
                        name: "allan".into(),
                        label: "the Allan covariance".into(),
                    },
                ],
                correct: better.into(),
            },
            hint: "compare √(bias² + spread²) of the two, with bias = mean − truth.".into(),
        },
        number_part(
            "rms",
            format!("The paper method's root-mean-square error of {pair}:"),
            prms,
            Tolerance::Relative(0.05),
            "",
            vec![
                mistake(
                    ps,
                    "that is the spread alone: add the bias (mean − truth) in quadrature.",
                ),
                mistake(
                    pb.abs(),
                    "that is the bias alone: add the spread in quadrature.",
                ),
            ],
            "RMS error = √((mean − truth)² + spread²), from the Monte Carlo table's row.",
        ),
    ];
    let steps = vec![
        format!(
            "The Monte Carlo simulated section 1's array once per seed from {seed} on and estimated ρ \
             each time ({} estimates by the paper's method, {} by the Allan covariance); the truth is {pair} = {}.",
            mc.paper.runs,
            mc.allan.runs,
            number(truth, 4)
        ),
        format!(
            "Paper method: bias {} and spread {}, so RMS error √({}² + {}²) = {}.",
            number(pb, 3),
            number(ps, 3),
            number(pb, 3),
            number(ps, 3),
            number(prms, 3)
        ),
        format!(
            "Allan covariance: bias {} and spread {}, RMS error {}.",
            number(ab, 3),
            number(aspread, 3),
            number(arms, 3)
        ),
        format!(
            "One record's estimate is one draw from these spreads: trust {}, whose error is {} times smaller.",
            if better == "allan" {
                "the Allan covariance"
            } else {
                "the paper's method"
            },
            sig(prms.max(arms) / prms.min(arms), 3)
        ),
    ];
    Ok(Answer {
        exercise: Exercise::EstimatorSpread,
        question: format!(
            "Run section 7's Monte Carlo for section 1's array (your seed) and read the row of {pair}."
        ),
        parts,
        steps,
    })
}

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
    let bw_text = |b: f64| {
        if b.is_finite() {
            format!("{} Hz", sig(b, 3))
        } else {
            "above Nyquist".into()
        }
    };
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
            bw_text(bw_now),
            number(rate, 4)
        ),
        format!(
            "The bandwidth rises with q_ω; searching √q_ω for {} Hz gives √q_ω = {} °/h/√s (bandwidth {}).",
            sig(target, 3),
            number(sqrt_q, 4),
            bw_text(bw)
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

/// A real log: the ARW of its channel [`REAL_LOG_CHANNEL`], as the analysis reads it off the
/// Allan curve, and whether the log resolves that gyro's RRW.
///
/// # Errors
/// The channel's ARW is not resolved.
pub fn real_log(run: &RunAnalysis, file: &str) -> Result<Answer, ClassroomError> {
    let c = run
        .channels
        .get(REAL_LOG_CHANNEL)
        .ok_or_else(|| err(format!("{file} has no gyro channel")))?;
    let arw = c.output.arw_deg_rt_h.as_ref().ok_or_else(|| {
        err(format!(
            "the analysis does not resolve the ARW of {}",
            c.name
        ))
    })?;
    let rrw = c.output.rrw_deg_h_rt_h.as_ref();
    let duration = run.record.duration_s;
    let sigma1 = 60.0 * arw.value;
    let parts = vec![
        number_part(
            "arw",
            format!("The ARW of channel {} (°/√h):", c.name),
            arw.value,
            Tolerance::Relative(0.1),
            "°/√h",
            vec![
                mistake(sigma1, "that is σ(1 s) in °/h; the ARW in °/√h is σ(1 s) in °/h divided by 60."),
                mistake(arw.value / 60.0, "divide σ(1 s) in °/h by 60 once, not twice."),
            ],
            "on the −½ slope of the Allan curve, N = σ(τ)·√τ; at τ = 1 s read σ in °/h and divide by 60 (√h = 60 √s).",
        ),
        Part {
            key: "rrw_resolved".into(),
            label: format!("Does this {}-second log resolve the RRW of {}?", sig(duration, 2), c.name),
            expected: yes_no(rrw.is_some()),
            hint: "the RRW shows as a +½ slope at long τ: does the Allan curve of this log reach one?".into(),
        },
    ];
    let steps = vec![
        format!(
            "The log {file}: {} samples at {} Hz, {} s.",
            number(run.record.samples as f64, 6),
            sig(run.record.sample_rate_hz, 5),
            sig(duration, 3)
        ),
        format!(
            "The Allan curve of {} falls as τ^−½: σ(1 s) ≈ {} °/h, so N = σ(1 s)·√(1 s) = {} °/h·√s = {} °/√h \
             (the analysis: {} ± {} °/√h).",
            c.name,
            sig(sigma1, 3),
            sig(sigma1, 3),
            sig(arw.value, 3),
            sig(arw.value, 4),
            sig(arw.std_err, 2)
        ),
        match rrw {
            Some(k) => format!(
                "The curve turns up as τ^+½ within the log: RRW {} ± {} °/h^1.5.",
                sig(k.value, 3),
                sig(k.std_err, 2)
            ),
            None => format!(
                "A log of {} s has no +½ slope in its Allan curve: a MEMS gyro's RRW shows at τ of \
                 minutes or more, so the analysis cannot resolve it. A log of hours would; until \
                 then a datasheet's RRW can stand in for the filter's.",
                sig(duration, 2)
            ),
        },
    ];
    Ok(Answer {
        exercise: Exercise::RealLog,
        question: format!(
            "Load the sample log into section 2 with the button, then read section 5's Allan curve of {}.",
            c.name
        ),
        parts,
        steps,
    })
}

/// The theory's reduction factors of `model` for ARW, bias drift and RRW (the ARW's is the
/// best linear combination's bound 1/√(1ᵀR⁻¹1), the bias drift's that of √(2NK/√3)).
fn theory_rfs(model: &ArrayModel) -> Result<(f64, f64, f64), ClassroomError> {
    let (s, v) = TheoryTerms::single_and_best(model).map_err(|e| {
        err(format!(
            "{e}; give every gyro a positive ARW and RRW in section 1"
        ))
    })?;
    Ok((
        s.arw_deg_rt_h / v.arw_deg_rt_h,
        s.bias_drift_deg_h / v.bias_drift_deg_h,
        s.rrw_deg_h_rt_h / v.rrw_deg_h_rt_h,
    ))
}

/// The paper's Table 5 claim, for section 1's array: which terms a drift correlation lifts
/// (found by removing the model's RRW correlation and comparing the theory's factors), and
/// the constant ρ that would give the paper's bias-drift factor of 4.69, whose Allan minimum
/// √(2NK/√3) gains √(RF_ARW·RF_RRW).
///
/// # Errors
/// A gyro without ARW or RRW, or no constant ρ reaching the paper's factor for this N.
pub fn table5_claim(model: &ArrayModel) -> Result<Answer, ClassroomError> {
    let n = model.gyros();
    let (arw_rf, bias_rf, rrw_rf) = theory_rfs(model)?;
    let lower = theory::rho_range(n).map_err(|e| err(e.to_string()))?.lower;
    // What a drift correlation can lift: the theory with ρ = 0 against a negative ρ halfway
    // to the limit.
    let with_rho = |rho: f64| {
        let mut c = model.config().clone();
        c.rrw_correlation = Correlation::Constant(rho);
        theory_rfs(&c.validate().map_err(|e| err(e.to_string()))?)
    };
    let (arw0, _, rrw0) = with_rho(0.0)?;
    let (arw_neg, _, rrw_neg) = with_rho(0.5 * lower)?;
    let lifts_white = arw_neg > arw0 * (1.0 + 1e-9);
    let lifts_drift = rrw_neg > rrw0 * (1.0 + 1e-9);
    let paper = |t: Table5Term| {
        PAPER_TABLE5
            .iter()
            .find(|p| p.term == t)
            .map_or(f64::NAN, |p| p.rf)
    };
    let paper_b = paper(Table5Term::BiasDrift);
    let needed_rrw_rf = paper_b * paper_b / arw_rf;
    let rho = theory::rho_for_equivalent_uncorrelated(n, needed_rrw_rf * needed_rrw_rf).map_err(
        |e| {
            err(format!(
                "for section 1's {n} gyros no constant ρ gives a bias-drift factor of {paper_b} ({e}); \
                 the experiment preset (4 gyros) is the paper's array"
            ))
        },
    )?;
    let naive = theory::rho_for_equivalent_uncorrelated(n, paper_b * paper_b).ok();
    let correct = match (lifts_white, lifts_drift) {
        (false, true) => "drift",
        (true, _) => "all",
        (false, false) => "none",
    };
    let mut mistakes = Vec::new();
    if let Some(r) = naive {
        mistakes.push(mistake(
            r,
            "that ρ makes the RRW's factor 4.69; the bias drift √(2NK/√3) gains only √(RF_ARW·RF_RRW).",
        ));
    }
    let parts = vec![
        Part {
            key: "which".into(),
            label: format!(
                "In the model, which terms can a negative drift correlation lift above the white-noise bound {}?",
                sig(arw_rf, 3)
            ),
            expected: Expected::Choice {
                options: vec![
                    Choice {
                        name: "all".into(),
                        label: "all four: noise density, ARW, bias drift and RRW".into(),
                    },
                    Choice {
                        name: "drift".into(),
                        label: "the drift terms only: the RRW, and the bias drift through it".into(),
                    },
                    Choice {
                        name: "none".into(),
                        label: "none of them".into(),
                    },
                ],
                correct: correct.into(),
            },
            hint: "ρ is the correlation of the RRW's driving noise (eq. 6); the white noise n is independent between gyros in the paper's model.".into(),
        },
        number_part(
            "rho",
            format!("The constant ρ that would give {n} gyros the paper's bias-drift factor {paper_b}:"),
            rho,
            Tolerance::Absolute(0.005),
            "",
            mistakes,
            "the Allan minimum is √(2NK/√3), so its factor is √(RF_ARW·RF_RRW): find the RRW factor it needs, then ρ from eq. 27, RF² = N/(1 + (N−1)ρ).",
        ),
    ];
    let steps = vec![
        format!(
            "The paper reads reduction factors of {}, {} and {} (noise density, ARW, bias drift) \
             with 4 gyros as the effect of negative correlations, above √4 = 2.",
            paper(Table5Term::NoiseDensity),
            paper(Table5Term::Arw),
            paper_b
        ),
        format!(
            "In the model the gyros' white noise has its own correlation (section 1's ARW \
             correlation), not ρ: the best combination's ARW factor, 1/√(1ᵀR⁻¹1) relative to one \
             gyro, is {} whatever ρ is. The drift's (RRW) factor, eq. 27/28, is {} with section \
             1's correlation, {} with ρ = 0 and {} with ρ = {}.",
            sig(arw_rf, 4),
            sig(rrw_rf, 4),
            sig(rrw0, 4),
            sig(rrw_neg, 4),
            number(0.5 * lower, 4)
        ),
        format!(
            "The bias drift (the Allan minimum √(2NK/√3)) gains √(RF_ARW·RF_RRW) = √({}·{}) = {}.",
            sig(arw_rf, 4),
            sig(rrw_rf, 4),
            sig(bias_rf, 4)
        ),
        format!(
            "A bias-drift factor of {paper_b} needs RF_RRW = {paper_b}²/{} = {}, i.e. RF² = {} \
             uncorrelated gyros' worth: ρ = (N/RF² − 1)/(N − 1) = {}, against the bound −1/(N−1) = {}.",
            sig(arw_rf, 4),
            sig(needed_rrw_rf, 4),
            sig(needed_rrw_rf * needed_rrw_rf, 4),
            number(rho, 4),
            number(lower, 4)
        ),
        "So negative correlations cannot explain the paper's white-noise factors above 2, and would \
         explain its bias drift only with a correlation close to the positive-definite limit."
            .into(),
    ];
    Ok(Answer {
        exercise: Exercise::Table5Claim,
        question: format!(
            "The paper credits negative correlations with Table 5's reduction factors of about 4.7 \
             from 4 gyros. Test the claim with the model for section 1's {n} gyros (the experiment \
             preset is the paper's array)."
        ),
        parts,
        steps,
    })
}
