//! The run a reproduction used, and the two-term theory of an output.

use serde::Serialize;

use super::ReproduceError;
use crate::analysis::identify::FitPlan;
use crate::analysis::measure::{Output, SingleGyro};
use crate::analysis::run::{simulated_combiners, Combiners, GAIN_TRACE_LEN};
use crate::fusion::freq::bandwidth_below_nyquist;
use crate::fusion::{filter_for, FusionError};
use crate::model::config::{ArrayConfig, PerGyro};
use crate::model::ArrayModel;
use crate::record::Record;
use crate::sim::simulate;
use crate::units;
use nalgebra::DMatrix;

/// The run a reproduction used: its config (of the first row, for Table 1), whose gyros are
/// equal, as the paper's tables assume.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(transparent)]
pub(crate) struct Setup {
    pub(crate) config: ArrayConfig,
    #[serde(skip)]
    arw_deg_rt_h: f64,
    #[serde(skip)]
    rrw_deg_h_rt_h: f64,
}

fn shared(p: &PerGyro, message: &'static str) -> Result<f64, ReproduceError> {
    match p {
        PerGyro::Shared(v) => Ok(*v),
        PerGyro::Each(v) if !v.is_empty() && v.windows(2).all(|w| w[0] == w[1]) => Ok(v[0]),
        PerGyro::Each(_) => Err(ReproduceError::Unsupported(message)),
    }
}

impl Setup {
    /// The setup of `config` (equal gyros required).
    pub(crate) fn of(config: &ArrayConfig) -> Result<Setup, ReproduceError> {
        Ok(Setup {
            arw_deg_rt_h: shared(
                &config.arw_deg_rt_h,
                "arw_deg_rt_h differs between gyros: the paper's tables assume equal gyros",
            )?,
            rrw_deg_h_rt_h: shared(
                &config.rrw_deg_h_rt_h,
                "rrw_deg_h_rt_h differs between gyros: the paper's tables assume equal gyros",
            )?,
            config: config.clone(),
        })
    }

    /// One line: "N = 8 gyros, 10 Hz, 3600 s, ARW …, RRW …, √q_ω …, seed 1".
    pub(crate) fn line(&self) -> String {
        let c = &self.config;
        format!(
            "N = {} gyros, {} Hz, {} s record, ARW {} °/√h, RRW {} °/h/√h, √q_ω {} °/h/√s, seed {}",
            c.gyros,
            c.sample_rate_hz,
            c.duration_s,
            self.arw_deg_rt_h,
            self.rrw_deg_h_rt_h,
            c.filter.sqrt_q_omega_deg_h_rt_s,
            c.seed
        )
    }
}

/// What the two-term model σ²(τ) = N²/τ + K²τ/3 gives for an output with ARW N and RRW K.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub(crate) struct TheoryTerms {
    /// N, °/√h.
    pub(crate) arw_deg_rt_h: f64,
    /// Allan minimum √(2NK/√3), at τ = √3·N/K, °/h.
    pub(crate) bias_drift_deg_h: f64,
    /// K, °/h/√h.
    pub(crate) rrw_deg_h_rt_h: f64,
}

impl TheoryTerms {
    /// From N (°/√s) and K (°/s/√s), internal units.
    pub(crate) fn two_term(n: f64, k: f64) -> TheoryTerms {
        TheoryTerms {
            arw_deg_rt_h: units::arw_from_internal(n),
            bias_drift_deg_h: units::bias_from_internal(libm::sqrt(2.0 * n * k / libm::sqrt(3.0))),
            rrw_deg_h_rt_h: units::rrw_from_internal(k),
        }
    }

    /// Single gyro (mean variances) and the best virtual gyro of `model` as q_ω → ∞: RRW
    /// √D_vg = 1/√(1ᵀQ_b⁻¹1) (eq 27 in general form) and ARW 1/√(1ᵀR⁻¹1), the least white
    /// noise any combination with weights summing to 1 can have.
    pub(crate) fn single_and_best(
        model: &ArrayModel,
    ) -> Result<(TheoryTerms, TheoryTerms), ReproduceError> {
        let qb = model.rrw_covariance();
        let r = model.arw_covariance();
        let n = model.gyros() as f64;
        let k_single = libm::sqrt(qb.trace() / n);
        let n_single = libm::sqrt(r.trace() / n);
        let k_vg = libm::sqrt(crate::fusion::theory::d_vg(&qb)?);
        let n_vg = libm::sqrt(crate::fusion::theory::d_vg(&r)?);
        Ok((
            TheoryTerms::two_term(n_single, k_single),
            TheoryTerms::two_term(n_vg, k_vg),
        ))
    }
}

type Fused = (Record, Vec<Output>, SingleGyro, Combiners);

/// `model` simulated, each gyro analysed and the mean taken, and the record fused by the
/// run's combiners ([`Combiners`]: the Kalman virtual gyro, the optimal combination and the
/// mean, with their reduction factors), every output fitted with `plan`.
pub(crate) fn simulate_and_fuse(
    model: &ArrayModel,
    plan: &FitPlan,
) -> Result<Fused, ReproduceError> {
    let rec = simulate(model);
    let (gyros, single) = SingleGyro::measure(&rec, model, plan)?;
    let gain = crate::fusion::gain_report(model, GAIN_TRACE_LEN)?;
    let combined = simulated_combiners(&rec, model, &gain, &single, plan)?;
    Ok((rec, gyros, single, combined))
}

/// The steady Kalman gain of `model`'s filter and its −3 dB bandwidth, Hz (`None` > Nyquist).
pub(crate) fn kalman_gain(
    model: &ArrayModel,
) -> Result<(DMatrix<f64>, Option<f64>), ReproduceError> {
    let gain = filter_for(model)?
        .steady_gain_doubling()
        .map_err(FusionError::from)?;
    let bandwidth = bandwidth_below_nyquist(&gain, model.period_s()).map_err(FusionError::from)?;
    Ok((gain, bandwidth))
}
