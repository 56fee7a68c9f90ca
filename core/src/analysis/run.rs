//! The whole analysis of a run, as one value that the page draws and `gyroarray analyse`
//! prints: every channel's Allan curve, noise terms and noise density; the single gyro (each
//! term averaged over the array); the three combiners over the same record (the plain mean,
//! the optimal linear combination and the Kalman virtual gyro) with their reduction factors
//! measured and in theory; the filter's gain; and both estimates of the RRW correlation.
//!
//! Every reported term is a [`Value`]: the number, its standard error and how it was
//! obtained ([`super::measure`]). Nothing here formats numbers or knows about charts.
//!
//! ```
//! use gyroarray::analysis::run::{analyse, ModelChoice};
//! let mut config = gyroarray::model::presets::table1(-0.1);
//! config.gyros = 3;
//! config.duration_s = 1200.0;
//! let model = config.validate().unwrap();
//! let record = gyroarray::sim::simulate(&model);
//! let run = analyse(&record, ModelChoice::Simulated(&model)).unwrap();
//! assert_eq!(run.channels.len(), 3);
//! let combined = run.combined.as_ref().unwrap();
//! assert!(combined.kalman.as_ref().unwrap().rf_theory.unwrap() > 1.0);
//! ```

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use super::array_fit;
use super::correlation::{self, CorrelationError, Estimate};
use super::identify::{FitPlan, TauRange};
use super::measure::{self, mean_of, Output, Value};
use super::psd::{self, Psd};
use super::AnalysisError;
use crate::fusion::combine::{self, Combiner};
use crate::fusion::{self, theory, FusionError, FusionMethod, GainReport};
use crate::model::config::ArrayConfig;
use crate::model::ArrayModel;
use crate::record::{Record, Series};
use crate::units;
use nalgebra::{DMatrix, DVector};

pub mod range;
pub use range::TauRangeError;

/// Iterations of P_k and K_k kept for Figure 2.
pub const GAIN_TRACE_LEN: usize = 100;

/// Where the fusion filter's model comes from.
#[derive(Clone, Copy, Debug)]
pub enum ModelChoice<'a> {
    /// The record was simulated from this model: the filter uses it, and its correlation is
    /// the truth the estimates are shown against.
    Simulated(&'a ArrayModel),
    /// The user gave this model (a config): the filter uses it.
    Given(&'a ArrayModel),
    /// A model identified from the record itself (each gyro's ARW and RRW from its Allan
    /// curve, ρ from the Allan covariance), with this √q_ω (°/h/√s) for the filter.
    Identify {
        /// √q_ω of the filter, °/h/√s.
        sqrt_q_omega_deg_h_rt_s: f64,
        /// The RRW (°/h^1.5) of a gyro whose RRW the record does not resolve (the user's or a
        /// datasheet's); without it such a record gets no Kalman filter.
        typed_rrw_deg_h_rt_h: Option<f64>,
    },
}

/// Where the model the filter used came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelSource {
    /// The model the record was simulated from.
    Simulated,
    /// A model the user gave.
    Given,
    /// A model identified from the record.
    Identified,
}

/// The model the combiners used.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ModelUsed {
    /// Where it came from.
    pub source: ModelSource,
    /// Its config (the paper's units).
    pub config: ArrayConfig,
    /// What had to be assumed to complete it, in words (a typed RRW, a correlation taken
    /// as 0); empty when nothing was.
    pub assumed: Vec<String>,
}

/// What the optimal combination's weights minimise.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum OlcBasis {
    /// The drift: c = Q_b⁻¹1/(1ᵀQ_b⁻¹1) with the model's RRW covariance (Section 4).
    RrwCovariance,
    /// The white noise: c = R⁻¹1/(1ᵀR⁻¹1) with the ARW covariance, when there is no RRW
    /// model (a record too short to resolve the RRW).
    WhiteNoiseCovariance,
}

/// What the record is.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RecordFacts {
    /// Channel names, in the record's order.
    pub names: Vec<String>,
    /// Number of channels.
    pub gyros: usize,
    /// Samples per channel.
    pub samples: usize,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Record length, s.
    pub duration_s: f64,
}

/// One output (a gyro or a combined signal) analysed.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChannelAnalysis {
    /// The channel's name (a combined output's label).
    pub name: String,
    /// ARW, the paper's bias drift and RRW, each with its standard error, and the Allan curve
    /// with both identifications.
    #[serde(flatten)]
    pub output: Output,
    /// Bias instability from the weighted fit, °/h, where it resolves it.
    pub bias_instability_deg_h: Option<Value>,
    /// Noise density: the mean Welch PSD over 10–40 % of Nyquist, square-rooted, °/s/√Hz,
    /// with its standard error from the Welch estimator's degrees of freedom
    /// ([`psd::level`]).
    pub noise_density_deg_s_rt_hz: Value,
    /// The Welch PSD.
    pub psd: Psd,
}

/// The single gyro: each term averaged over the array's gyros.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct SingleGyro {
    /// Number of gyros averaged.
    pub gyros: usize,
    /// Mean ARW, °/√h (`None` if any gyro's is unresolved).
    pub arw_deg_rt_h: Option<Value>,
    /// Mean Allan minimum, °/h.
    pub bias_drift_deg_h: Value,
    /// Mean RRW, °/h^1.5 (`None` if any gyro's is unresolved).
    pub rrw_deg_h_rt_h: Option<Value>,
    /// Mean bias instability, °/h (`None` if any gyro's is unresolved).
    pub bias_instability_deg_h: Option<Value>,
    /// Mean noise density, °/s/√Hz (its standard error with the ARW correlations).
    pub noise_density_deg_s_rt_hz: Value,
    /// What the standard errors of the means assume about the gyros' correlation.
    pub std_err_basis: String,
}

/// One combiner's output analysed, with its reduction factor.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CombinedAnalysis {
    /// The fusion method (serialized by its name: `kalman`, `olc`, `mean`).
    pub method: FusionMethod,
    /// The combiner.
    pub combiner: Combiner,
    /// Its output analysed (named by the combiner's label).
    #[serde(flatten)]
    pub analysis: ChannelAnalysis,
    /// RF = RRW_single / RRW_output (eq 28), measured; `None` if either RRW is unresolved.
    pub rf_measured: Option<Value>,
    /// RF in theory: √(mean σ_b² / D_vg) for the optimal combination and the Kalman filter
    /// (eq 27 in general form), √((tr Q_b/N) / (1ᵀQ_b1/N²)) for the plain mean; `None`
    /// without an RRW model.
    pub rf_theory: Option<f64>,
    /// ARW reduction, ARW_single / ARW_output, measured; `None` if either is unresolved.
    pub arw_rf_measured: Option<Value>,
    /// ARW reduction in theory, √((tr R/N) / gᵀRg) with g the output's weights at low
    /// frequency (1/N, c, or the Kalman filter's DC weights G(1)·c) and R the white-noise
    /// covariance used.
    pub arw_rf_theory: Option<f64>,
    /// One standard error of `rf_theory` when its model was estimated from the record (the
    /// identified RRWs' and ρ's errors carried through by the delta method); `None` for a
    /// given or simulated model, whose theory is exact.
    pub rf_theory_std_err: Option<f64>,
    /// One standard error of `arw_rf_theory`, likewise.
    pub arw_rf_theory_std_err: Option<f64>,
    /// The combined rate series, °/s (not serialized: the page draws an envelope of it).
    #[serde(skip)]
    pub series: Vec<f64>,
}

/// The combiners over the same record: the mean whenever there are two or more channels,
/// the optimal combination when the weights' covariance is known, the Kalman filter when
/// there is a model.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Combiners {
    /// The plain mean of the gyros.
    pub mean: CombinedAnalysis,
    /// The optimal linear combination; `None` when a channel's ARW is not resolved either.
    pub olc: Option<CombinedAnalysis>,
    /// What the optimal combination minimises.
    pub olc_basis: OlcBasis,
    /// The Kalman virtual gyro, steady-state gain (eq 10); `None` without a model.
    pub kalman: Option<CombinedAnalysis>,
}

impl Combiners {
    /// Those that ran, the Kalman virtual gyro first (the paper's method), then the optimal
    /// combination and the mean.
    pub fn all(&self) -> Vec<&CombinedAnalysis> {
        [self.kalman.as_ref(), self.olc.as_ref(), Some(&self.mean)]
            .into_iter()
            .flatten()
            .collect()
    }
}

/// An estimate that could be made, or why not.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Estimated<T> {
    /// The estimate.
    Estimate(T),
    /// Why there is none, in words.
    Failed(String),
}

impl<T> Estimated<T> {
    /// The estimate, if there is one.
    pub fn ok(&self) -> Option<&T> {
        match self {
            Estimated::Estimate(t) => Some(t),
            Estimated::Failed(_) => None,
        }
    }
}

/// The RRW correlation of a record with two or more channels.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CorrelationAnalysis {
    /// The simulated correlation, for a simulated record.
    pub truth: Option<Vec<Vec<f64>>>,
    /// The paper's method (eqs 12–17).
    pub paper: Estimated<Estimate>,
    /// The Allan covariance (Vaccaro & Zaki 2017).
    pub allan: Estimated<Estimate>,
}

/// Everything known about one run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RunAnalysis {
    /// What the record is.
    pub record: RecordFacts,
    /// Each channel analysed, in the record's order (serialized as an object keyed by name).
    #[serde(serialize_with = "by_name")]
    pub channels: Vec<ChannelAnalysis>,
    /// Each term averaged over the channels.
    pub single: SingleGyro,
    /// The model the combiners and the filter used, if there was one.
    pub model: Option<ModelUsed>,
    /// The combiners: for two or more channels, or one with a model.
    pub combined: Option<Combiners>,
    /// The steady-state filter's gain, bandwidth and weights, when there is a model.
    pub gain: Option<GainReport>,
    /// Both correlation estimates, for two or more channels.
    pub correlation: Option<CorrelationAnalysis>,
    /// What the user should know: terms not resolved, estimates that failed, why there is
    /// no fusion.
    pub notes: Vec<String>,
}

fn by_name<S: Serializer>(channels: &[ChannelAnalysis], s: S) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(channels.len()))?;
    for c in channels {
        map.serialize_entry(&c.name, c)?;
    }
    map.end()
}

/// Allan curve (octave grid), noise terms (fitted over `range`), Allan minimum and Welch noise
/// density of `y`, with the record's fit `plan`.
fn analyse_channel(
    name: &str,
    y: Series<'_>,
    plan: &FitPlan,
    range: TauRange,
) -> Result<ChannelAnalysis, AnalysisError> {
    let channel = |error: AnalysisError| AnalysisError::Channel {
        name: name.to_string(),
        error: Box::new(error),
    };
    let output = measure::analyse_in(y, plan, range).map_err(channel)?;
    let psd = psd::welch(y, None).map_err(|e| channel(e.into()))?;
    let nd = psd::level::noise_density_with_error(y, &psd, None).map_err(|e| channel(e.into()))?;
    Ok(ChannelAnalysis {
        name: name.to_string(),
        bias_instability_deg_h: output
            .summary
            .best
            .bias_instability_deg_h
            .as_ref()
            .map(measure::value),
        output,
        noise_density_deg_s_rt_hz: Value {
            value: nd.value,
            std_err: nd.std_err,
            basis: measure::Basis::Welch,
        },
        psd,
    })
}

/// Each term of `channels` averaged. With a model, the standard errors of the means carry the
/// model's correlations between the gyros ([`measure::mean_of`]); without one they assume
/// independent gyros, and say so.
fn single_gyro(channels: &[ChannelAnalysis], model: Option<&ArrayModel>) -> SingleGyro {
    let n = channels.len();
    let identity = nalgebra::DMatrix::identity(n, n);
    let (arw_corr, rrw_corr) = match model {
        Some(m) => (m.arw_correlation().clone(), m.rrw_correlation().clone()),
        None => (identity.clone(), identity.clone()),
    };
    let both = arw_corr.zip_map(&rrw_corr, |a, r| a.abs().max(r.abs()));
    let pick = |f: &dyn Fn(&ChannelAnalysis) -> Option<Value>| -> Vec<Option<Value>> {
        channels.iter().map(f).collect()
    };
    SingleGyro {
        gyros: n,
        arw_deg_rt_h: mean_of(&pick(&|c| c.output.arw_deg_rt_h), &arw_corr),
        bias_drift_deg_h: mean_of(&pick(&|c| Some(c.output.bias_drift_deg_h)), &both)
            .expect("every output has an Allan minimum"),
        rrw_deg_h_rt_h: mean_of(&pick(&|c| c.output.rrw_deg_h_rt_h), &rrw_corr),
        // Bias instability has no correlation in the model: its means assume independence.
        bias_instability_deg_h: mean_of(&pick(&|c| c.bias_instability_deg_h), &identity),
        noise_density_deg_s_rt_hz: mean_of(
            &pick(&|c| Some(c.noise_density_deg_s_rt_hz)),
            &arw_corr,
        )
        .expect("every output has a noise density"),
        std_err_basis: match model {
            Some(_) => "the model's ARW and RRW correlations between the gyros".into(),
            None => "independent gyros (there is no model of their correlation)".into(),
        },
    }
}

/// The model of `choice` for `record` and what was assumed, or why there is none (a note).
fn choose_model(
    record: &Record,
    choice: ModelChoice<'_>,
    channels: &[ChannelAnalysis],
    allan: Option<Result<&Estimate, &CorrelationError>>,
) -> Result<(ArrayModel, ModelSource, Vec<String>), String> {
    match choice {
        ModelChoice::Simulated(m) => Ok((m.clone(), ModelSource::Simulated, Vec::new())),
        ModelChoice::Given(m) => Ok((m.clone(), ModelSource::Given, Vec::new())),
        ModelChoice::Identify {
            sqrt_q_omega_deg_h_rt_s,
            typed_rrw_deg_h_rt_h,
        } => {
            let terms: Vec<_> = channels
                .iter()
                .map(|c| (c.name.as_str(), &c.output.summary.best))
                .collect();
            array_fit::model_from_terms(
                record,
                &terms,
                allan,
                sqrt_q_omega_deg_h_rt_s,
                typed_rrw_deg_h_rt_h,
            )
            .map(|(m, assumed)| (m, ModelSource::Identified, assumed))
            .map_err(|e| format!("No Kalman filter: {e}"))
        }
    }
}

/// The white-noise (ARW) covariance R of the channels, (°/√s)², when there is no model: the
/// Allan covariance's estimate where it succeeded and is positive definite, else each
/// channel's identified ARW² on the diagonal (the gyros' white noise taken as independent,
/// which `assumed` then says). `None` when a channel's ARW is not resolved.
fn white_covariance(
    channels: &[ChannelAnalysis],
    allan: Option<Result<&Estimate, &CorrelationError>>,
    assumed: &mut Vec<String>,
) -> Option<DMatrix<f64>> {
    let n = channels.len();
    if let Some(Ok(est)) = allan {
        if let Some(r) = &est.arw_covariance {
            let m = DMatrix::from_fn(n, n, |i, j| r[i][j]);
            if m.clone().cholesky().is_some() {
                return Some(m);
            }
        }
    }
    let arw: Vec<f64> = channels
        .iter()
        .map(|c| {
            c.output
                .arw_deg_rt_h
                .map(|v| units::arw_to_internal(v.value))
        })
        .collect::<Option<_>>()?;
    assumed.push(
        "the gyros' white noise is taken as independent (its covariance could not be estimated)"
            .into(),
    );
    Some(DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            arw[i] * arw[i]
        } else {
            0.0
        }
    }))
}

/// The paper method's standard errors by its bootstrap, within the run's budget; without
/// them the estimate says why.
fn bootstrap_paper(
    record: &Record,
    est: &mut Estimate,
    channels: &[ChannelAnalysis],
    plan: &FitPlan,
) {
    let values = record.gyros() * record.len();
    let terms: Option<Vec<(f64, Option<f64>)>> = channels
        .iter()
        .map(|c| {
            c.output
                .arw_deg_rt_h
                .map(|a| (a.value, c.output.rrw_deg_h_rt_h.map(|r| r.value)))
        })
        .collect();
    let Some(terms) = terms else {
        est.std_err_basis =
            "not computed: a channel's ARW is not resolved, so there is no model to simulate"
                .into();
        return;
    };
    match correlation::bootstrap_runs_within_budget(values) {
        Some(runs) => {
            // A fixed seed: the same record gets the same errors.
            let seed = 0x5eed_0000 ^ values as u64;
            if let Err(e) =
                correlation::bootstrap_paper_method(record, est, &terms, plan, runs, seed)
            {
                est.std_err_basis = format!("not computed: {e}");
            }
        }
        None => {
            est.std_err_basis = format!(
                "not computed in the page's run: its bootstrap would simulate more than {} values; `gyroarray correlate --method paper` computes it",
                crate::format::number(correlation::BOOTSTRAP_BUDGET_VALUES as f64, 2)
            );
        }
    }
}

/// An identified model as parameters with their standard errors: each gyro's ARW and RRW
/// (internal units) and the RRW correlation ρ_ij, i > j.
struct EstimatedModel {
    /// ARW N_i, °/√s, and its standard error.
    arw: Vec<(f64, f64)>,
    /// RRW K_i, °/s/√s, and its standard error (0 for a typed RRW, taken as exact).
    rrw: Vec<(f64, f64)>,
    /// ρ_ij and its standard error, row by row below the diagonal.
    rho: Vec<(f64, f64)>,
}

/// The parameters of an [`EstimatedModel`] as matrices.
struct ModelMatrices {
    qb: DMatrix<f64>,
    r: DMatrix<f64>,
}

impl EstimatedModel {
    fn params(&self) -> Vec<(f64, f64)> {
        self.arw
            .iter()
            .chain(&self.rrw)
            .chain(&self.rho)
            .copied()
            .collect()
    }

    fn matrices(&self, p: &[f64]) -> ModelMatrices {
        let n = self.arw.len();
        let (arw, rest) = p.split_at(n);
        let (rrw, rho) = rest.split_at(n);
        let mut corr = DMatrix::identity(n, n);
        let mut k = 0;
        for i in 0..n {
            for j in 0..i {
                corr[(i, j)] = rho[k];
                corr[(j, i)] = rho[k];
                k += 1;
            }
        }
        ModelMatrices {
            qb: DMatrix::from_fn(n, n, |i, j| rrw[i] * rrw[j] * corr[(i, j)]),
            r: DMatrix::from_fn(n, n, |i, j| if i == j { arw[i] * arw[i] } else { 0.0 }),
        }
    }

    /// One standard error of `f` of the model, by the delta method with central differences
    /// (the parameters' errors taken as independent); `None` if `f` cannot be evaluated.
    fn std_err(&self, f: impl Fn(&ModelMatrices) -> Option<f64>) -> Option<f64> {
        let p = self.params();
        let values: Vec<f64> = p.iter().map(|x| x.0).collect();
        let mut var = 0.0;
        for (k, &(v, se)) in p.iter().enumerate() {
            if se == 0.0 {
                continue;
            }
            let h = (1e-4 * v.abs()).max(1e-3 * se);
            let at = |d: f64| {
                let mut q = values.clone();
                q[k] = v + d;
                f(&self.matrices(&q))
            };
            let g = (at(h)? - at(-h)?) / (2.0 * h);
            var += g * g * se * se;
        }
        Some(libm::sqrt(var))
    }
}

/// The theory's (RRW, ARW) reduction factors of `method` for the matrices `m`.
fn theory_rfs(method: FusionMethod, m: &ModelMatrices, q_omega: f64) -> (Option<f64>, Option<f64>) {
    let n = m.qb.nrows();
    let weights = match method {
        FusionMethod::Mean => Some(DVector::from_element(n, 1.0 / n as f64)),
        FusionMethod::Optimal => theory::optimal_weights(&m.qb).ok(),
        FusionMethod::Kalman | FusionMethod::KalmanTimeVarying => {
            theory::kalman_dc_weights(&m.qb, q_omega).ok()
        }
    };
    let rrw = match method {
        FusionMethod::Mean => Some(theory::mean_reduction_factor(&m.qb)),
        _ => theory::reduction_factors(&m.qb).ok().map(|r| r.rf_vs_mean),
    };
    (rrw, weights.map(|w| arw_rf(&m.r, &w)))
}

/// The identified model's parameters with their errors: each channel's ARW and RRW (a typed
/// RRW has no error) and the Allan covariance's ρ (no error where it was assumed, or where
/// the nearest definite matrix replaced the estimate).
fn estimated_model(
    channels: &[ChannelAnalysis],
    config: &ArrayConfig,
    allan: Option<Result<&Estimate, &CorrelationError>>,
) -> Option<EstimatedModel> {
    use crate::model::config::{Correlation, PerGyro};
    let n = channels.len();
    let each = |p: &PerGyro| match p {
        PerGyro::Shared(v) => vec![*v; n],
        PerGyro::Each(v) => v.clone(),
    };
    let (arw_cfg, rrw_cfg) = (each(&config.arw_deg_rt_h), each(&config.rrw_deg_h_rt_h));
    let arw = channels
        .iter()
        .zip(&arw_cfg)
        .map(|(c, &v)| {
            let se = c.output.arw_deg_rt_h.map_or(0.0, |a| a.std_err);
            (units::arw_to_internal(v), units::arw_to_internal(se))
        })
        .collect();
    let rrw = channels
        .iter()
        .zip(&rrw_cfg)
        .map(|(c, &v)| {
            let se = c
                .output
                .rrw_deg_h_rt_h
                .filter(|r| r.value == v)
                .map_or(0.0, |r| r.std_err);
            (units::rrw_to_internal(v), units::rrw_to_internal(se))
        })
        .collect();
    let corr: Vec<Vec<f64>> = match &config.rrw_correlation {
        Correlation::Matrix(m) => m.clone(),
        Correlation::Constant(c) => (0..n)
            .map(|i| (0..n).map(|j| if i == j { 1.0 } else { *c }).collect())
            .collect(),
    };
    let se = allan.and_then(|a| a.ok()).and_then(|e| {
        e.std_err
            .clone()
            .filter(|_| e.nearest_positive_definite.is_none())
    });
    let mut rho = Vec::new();
    for i in 0..n {
        for j in 0..i {
            let s = se.as_ref().map_or(0.0, |s| s[i][j]);
            rho.push((corr[i][j], if s.is_finite() { s } else { 0.0 }));
        }
    }
    Some(EstimatedModel { arw, rrw, rho })
}

/// √((tr R/N) / gᵀRg): how much less white noise an output with low-frequency weights `g`
/// has than the mean single gyro.
fn arw_rf(r: &DMatrix<f64>, g: &DVector<f64>) -> f64 {
    let n = r.nrows() as f64;
    libm::sqrt((r.trace() / n) / (g.transpose() * r * g)[(0, 0)])
}

/// The combiners over `record`: with a model, the mean, the optimal combination (Q_b) and
/// the Kalman filter; without one, the mean and the optimal combination on the white-noise
/// covariance `white`, if known.
fn combined(
    record: &Record,
    model: Option<(&ArrayModel, &GainReport)>,
    white: Option<&DMatrix<f64>>,
    estimated: Option<&EstimatedModel>,
    single: &SingleGyro,
    plan: &FitPlan,
    range: TauRange,
) -> Result<Combiners, AnalysisError> {
    let rate = record.sample_rate_hz();
    let n = record.gyros();
    let analyse_output = |method: FusionMethod, label: &str, series: Vec<f64>| {
        let y = Series::at_rate(label, &series, rate)?.with_gaps(record.gaps())?;
        let analysis = analyse_channel(label, y, plan, range)?;
        let ratio = |s: &Option<Value>, o: &Option<Value>| match (s, o) {
            (Some(s), Some(v)) if v.value > 0.0 => Some(s.ratio(v)),
            _ => None,
        };
        Ok::<_, AnalysisError>(CombinedAnalysis {
            method,
            combiner: method.combiner(),
            rf_measured: ratio(&single.rrw_deg_h_rt_h, &analysis.output.rrw_deg_h_rt_h),
            arw_rf_measured: ratio(&single.arw_deg_rt_h, &analysis.output.arw_deg_rt_h),
            analysis,
            rf_theory: None,
            arw_rf_theory: None,
            rf_theory_std_err: None,
            arw_rf_theory_std_err: None,
            series,
        })
    };
    let mean_weights = DVector::from_element(n, 1.0 / n as f64);
    match model {
        Some((model, gain)) => {
            let run = |method: FusionMethod, label: &str| {
                analyse_output(
                    method,
                    label,
                    fusion::fuse(model, method.combiner(), record)?,
                )
            };
            let (qb, r) = (model.rrw_covariance(), model.arw_covariance());
            let c = theory::optimal_weights(&qb)?;
            let g = theory::kalman_dc_weights(&qb, model.q_omega())?;
            let q_omega = model.q_omega();
            let with = |mut a: CombinedAnalysis, rrw: f64, w: &DVector<f64>| {
                a.rf_theory = Some(rrw);
                a.arw_rf_theory = Some(arw_rf(&r, w));
                if let Some(e) = estimated {
                    a.rf_theory_std_err = e.std_err(|m| theory_rfs(a.method, m, q_omega).0);
                    a.arw_rf_theory_std_err = e.std_err(|m| theory_rfs(a.method, m, q_omega).1);
                }
                a
            };
            Ok(Combiners {
                kalman: Some(with(
                    run(FusionMethod::Kalman, "virtual gyro (Kalman)")?,
                    gain.rf,
                    &g,
                )),
                olc: Some(with(
                    run(FusionMethod::Optimal, "optimal combination")?,
                    gain.rf,
                    &c,
                )),
                olc_basis: OlcBasis::RrwCovariance,
                mean: with(
                    run(FusionMethod::Mean, "mean of gyros")?,
                    theory::mean_reduction_factor(&qb),
                    &mean_weights,
                ),
            })
        }
        None => {
            let weighted = |w: &DVector<f64>| {
                combine::weighted_sum(w.as_slice(), record).map_err(FusionError::from)
            };
            let mut mean = analyse_output(
                FusionMethod::Mean,
                "mean of gyros",
                weighted(&mean_weights)?,
            )?;
            let olc = match white {
                Some(r) => {
                    mean.arw_rf_theory = Some(arw_rf(r, &mean_weights));
                    let c = theory::optimal_weights(r)?;
                    let mut o = analyse_output(
                        FusionMethod::Optimal,
                        "optimal combination (white noise)",
                        weighted(&c)?,
                    )?;
                    o.arw_rf_theory = Some(arw_rf(r, &c));
                    Some(o)
                }
                None => None,
            };
            Ok(Combiners {
                mean,
                olc,
                olc_basis: OlcBasis::WhiteNoiseCovariance,
                kalman: None,
            })
        }
    }
}

/// Analyses `record` (see the module docs), with the filter's model from `choice`: [`analyse_in`]
/// over every τ.
///
/// # Errors
/// As [`analyse_in`].
pub fn analyse(record: &Record, choice: ModelChoice<'_>) -> Result<RunAnalysis, AnalysisError> {
    analyse_in(record, choice, TauRange::default())
}

/// Analyses `record` (see the module docs), with the filter's model from `choice` and every
/// output's noise terms fitted over the Allan points in `range` (the range `gyroarray identify
/// --tau-min/--tau-max` fits; the read-outs, the Allan minimum and the correlation estimates
/// use the whole curve). An identified model is built from the terms of that fit.
///
/// Notes, in this order: the fit's verdict ([`crate::analysis::summary::ChannelSummary::fit_statement`])
/// of every channel and of the Kalman virtual gyro whose model does not fit, the terms not
/// resolved for the first channel and for the Kalman virtual gyro, the correlation estimates that failed, why there is no fusion, and, for a
/// record with gaps, how they were handled (every estimate uses the gap-free stretches; the
/// combiners' rule is [`combine::ACROSS_GAPS`]).
///
/// # Errors
/// A τ range that does not fit the record's Allan curve ([`TauRangeError`], naming the
/// field), a channel or a combined output that cannot be analysed (too short a record, a
/// constant channel), or a model the filter refuses.
pub fn analyse_in(
    record: &Record,
    choice: ModelChoice<'_>,
    range: TauRange,
) -> Result<RunAnalysis, AnalysisError> {
    let rate = record.sample_rate_hz();
    // The channels, the combined outputs and the paper method's channel analyses are all
    // octave curves of series of this length, period and gaps: one fit plan serves every fit.
    let plan = measure::plan_of(record);
    let taus: Vec<f64> = plan
        .cluster_sizes()
        .iter()
        .map(|&m| m as f64 * record.period_s())
        .collect();
    range::check(range, &taus)?;
    let channels: Vec<ChannelAnalysis> = record
        .series()
        .map(|(name, y)| analyse_channel(name, y, &plan, range))
        .collect::<Result<_, _>>()?;
    let estimates = (record.gyros() >= 2).then(|| {
        let mut paper = correlation::paper_method_with(record, &plan);
        if let Ok(e) = &mut paper {
            bootstrap_paper(record, e, &channels, &plan);
        }
        let mut allan = correlation::allan_method_with(record, &plan);
        // A correlation of RRWs is an answer only where each channel resolves its own RRW.
        for e in [paper.as_mut(), allan.as_mut()].into_iter().flatten() {
            let summaries = channels.iter().map(|c| &c.output.summary);
            correlation::require_channel_rrw(e, record.names(), summaries);
        }
        (paper, allan)
    });
    let allan = estimates.as_ref().map(|(_, a)| a.as_ref());
    let (model, mut fusion_notes) = match choose_model(record, choice, &channels, allan) {
        Ok((m, source, assumed)) => (Some((m, source, assumed)), Vec::new()),
        Err(note) => (None, vec![note]),
    };
    let single = single_gyro(&channels, model.as_ref().map(|(m, _, _)| m));
    let gain = match &model {
        Some((m, _, _)) => Some(fusion::gain_report(m, GAIN_TRACE_LEN)?),
        None => None,
    };
    // One channel without a model has nothing to combine; with a model it still gets the
    // filter (a one-gyro virtual gyro low-passes its gyro).
    let combined = if record.gyros() < 2 && model.is_none() {
        None
    } else {
        let mut assumed = Vec::new();
        let white = match &model {
            Some(_) => None,
            None => white_covariance(&channels, allan, &mut assumed),
        };
        let estimated = match &model {
            Some((m, ModelSource::Identified, _)) => estimated_model(&channels, m.config(), allan),
            _ => None,
        };
        let c = self::combined(
            record,
            model
                .as_ref()
                .zip(gain.as_ref())
                .map(|((m, _, _), g)| (m, g)),
            white.as_ref(),
            estimated.as_ref(),
            &single,
            &plan,
            range,
        )?;
        if c.kalman.is_none() {
            fusion_notes.push(match c.olc {
                Some(_) => "Without a model of the drift the mean and the optimal combination on the white-noise covariance are shown; type an RRW (a datasheet's) to run the Kalman filter.".into(),
                None => "Without a model only the mean of the gyros is shown (a gyro's ARW is not resolved either).".into(),
            });
            fusion_notes.extend(assumed);
        }
        Some(c)
    };
    let correlation = estimates.map(|(paper, allan)| {
        let est = |r: Result<Estimate, CorrelationError>| match r {
            Ok(e) => Estimated::Estimate(e),
            Err(e) => Estimated::Failed(e.to_string()),
        };
        CorrelationAnalysis {
            truth: match choice {
                ModelChoice::Simulated(m) => Some(matrix_rows(m.rrw_correlation())),
                _ => None,
            },
            paper: est(paper),
            allan: est(allan),
        }
    });
    let mut notes = Vec::new();
    let kalman = combined
        .as_ref()
        .and_then(|c| c.kalman.as_ref())
        .map(|k| ("virtual gyro", &k.analysis.output));
    for (name, o) in channels
        .iter()
        .map(|c| (c.name.as_str(), &c.output))
        .chain(kalman)
    {
        if !o.summary.noise.fit_summary.adequate {
            notes.push(format!("{name}: {}", o.summary.fit_statement()));
        }
    }
    let watched = channels
        .first()
        .map(|c| ("gyro 1", &c.output))
        .into_iter()
        .chain(
            combined
                .as_ref()
                .and_then(|c| c.kalman.as_ref())
                .map(|k| ("virtual gyro", &k.analysis.output)),
        );
    for (name, o) in watched {
        notes.extend(
            o.summary
                .best
                .unresolved
                .iter()
                .map(|u| format!("{name}: {u}")),
        );
    }
    if let Some(c) = &correlation {
        for (method, e) in [("paper method", &c.paper), ("Allan covariance", &c.allan)] {
            match e {
                Estimated::Failed(reason) => notes.push(reason.clone()),
                Estimated::Estimate(est) => {
                    if let Some(why) = &est.unresolved_reason {
                        notes.push(format!("correlation ({method}): not resolved: {why}"));
                    }
                    for p in &est.invalid {
                        notes.push(format!(
                            "correlation ({method}): {}–{}: {}",
                            record.names()[p.j],
                            record.names()[p.i],
                            p.reason
                        ));
                    }
                    if est.resolved && !est.positive_definite {
                        notes.push(format!(
                            "correlation ({method}): the estimated matrix is not positive definite (smallest eigenvalue {:.3}); the nearest positive definite correlation matrix is offered{}",
                            est.smallest_eigenvalue,
                            if method == "Allan covariance" { " and used for an identified model" } else { "" }
                        ));
                    }
                }
            }
        }
    }
    if let Some((_, _, assumed)) = &model {
        notes.extend(assumed.iter().map(|a| format!("Filter model: {a}.")));
    }
    notes.extend(fusion_notes);
    notes.extend(gap_note(record, combined.is_some()));
    Ok(RunAnalysis {
        record: RecordFacts {
            names: record.names().to_vec(),
            gyros: record.gyros(),
            samples: record.len(),
            sample_rate_hz: rate,
            duration_s: record.duration_s(),
        },
        channels,
        single,
        model: model.map(|(m, source, assumed)| ModelUsed {
            source,
            config: m.config().clone(),
            assumed,
        }),
        combined,
        gain,
        correlation,
        notes,
    })
}

/// What the gaps of `record` changed, if it has any.
fn gap_note(record: &Record, combined: bool) -> Option<String> {
    let gaps = record.gaps();
    if gaps.is_empty() {
        return None;
    }
    let missing: usize = gaps.iter().map(|g| g.missing).sum();
    let stretches = gaps.len() + 1;
    let longest = record.stretches().map(|r| r.len()).max().unwrap_or(0);
    let mut note = format!(
        "The record has {}, {} missing: its {stretches} gap-free stretches (the longest {longest} samples) were analysed, the Allan deviations and covariances from the windows inside one stretch and the spectra from the segments inside one",
        crate::format::count(gaps.len(), "gap", "gaps"),
        crate::format::count(missing, "sample", "samples"),
    );
    if combined {
        note.push_str("; ");
        note.push_str(combine::ACROSS_GAPS);
    }
    note.push('.');
    Some(note)
}

fn matrix_rows(m: &nalgebra::DMatrix<f64>) -> Vec<Vec<f64>> {
    (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect()
}

#[cfg(test)]
mod tests;
