//! What a run analysis is made of: the model it used, each channel, the single gyro, the
//! combined outputs, the correlation estimates.

use super::*;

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
        /// The RRW (°/h/√h) of a gyro whose RRW the record does not resolve (the user's or a
        /// datasheet's); without it such a record gets no Kalman filter.
        typed_rrw_deg_h_rt_h: Option<f64>,
    },
}

/// Where the model the filter used came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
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
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ModelUsed {
    /// Where it came from.
    pub source: ModelSource,
    /// Its config (the paper's units).
    pub(crate) config: ArrayConfig,
    /// What had to be assumed to complete it, in words (a typed RRW, a correlation taken
    /// as 0); empty when nothing was.
    pub(crate) assumed: Vec<String>,
}

/// What the optimal combination's weights minimise.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub(crate) enum OlcBasis {
    /// The drift: c = Q_b⁻¹1/(1ᵀQ_b⁻¹1) with the model's RRW covariance (Section 4).
    RrwCovariance,
    /// The white noise: c = R⁻¹1/(1ᵀR⁻¹1) with the ARW covariance, when there is no RRW
    /// model (a record too short to resolve the RRW).
    WhiteNoiseCovariance,
}

/// What the record is.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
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
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ChannelAnalysis {
    /// The channel's name (a combined output's label).
    pub name: String,
    /// Its row terms, each with its standard error, and the Allan curve with both
    /// identifications.
    #[serde(flatten)]
    pub output: Output,
    /// The noise density set against the one the row's Allan terms predict
    /// ([`checks::noise_density_check`]); `None` without an ARW.
    pub(crate) noise_density_check: Option<checks::NoiseDensityCheck>,
    /// The Welch PSD.
    pub psd: Psd,
}

/// One combiner's output analysed, with its reduction factor.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct CombinedAnalysis {
    /// The fusion method (serialized by its name: `kalman`, `olc`, `mean`).
    pub method: FusionMethod,
    /// The combiner.
    pub(crate) combiner: Combiner,
    /// Its output analysed (named by the combiner's label).
    #[serde(flatten)]
    pub analysis: ChannelAnalysis,
    /// Its reduction factors.
    pub rf: ReductionFactors,
    /// The optimal combination only: each term it measures above the plain mean, with why
    /// ([`checks::versus_mean`]); empty otherwise.
    pub(crate) worse_than_mean: Vec<checks::WorseThanMean>,
    /// The combined rate series' [`crate::record::envelope`], °/s (not serialized).
    #[serde(skip)]
    pub envelope: Vec<f64>,
}

/// Which reduction factor: a term of the single gyro over the output's.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reduction {
    /// The drift's, RRW_single / RRW_output (eq 28); in theory √(mean σ_b² / D_vg) for the
    /// optimal combination and the Kalman filter (eq 27 in general form),
    /// √((tr Q_b/N) / (1ᵀQ_b1/N²)) for the plain mean.
    Drift,
    /// The white noise's, ARW_single / ARW_output; in theory √((tr R/N) / gᵀRg), g the output's
    /// low-frequency weights (1/N, c, or the Kalman filter's G(1)·c), R the covariance used.
    White,
}

impl Reduction {
    pub(crate) const ALL: [Reduction; 2] = [Reduction::Drift, Reduction::White];

    /// The row term it is the ratio of.
    pub(crate) fn term(self) -> RowTerm {
        match self {
            Reduction::Drift => RowTerm::Rrw,
            Reduction::White => RowTerm::Arw,
        }
    }

    /// What it is, in words, and the noise-terms table's headings of it measured and in theory.
    pub(crate) fn in_words(self) -> [&'static str; 3] {
        match self {
            Reduction::Drift => [
                "drift reduction factor (RRW ratio)",
                "RF (RRW ratio)",
                "RF theory",
            ],
            Reduction::White => ["ARW reduction factor", "ARW RF", "ARW RF theory"],
        }
    }
}

/// One reduction factor of an output.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ReductionFactor {
    /// Measured ([`crate::analysis::measure::ratio_of`]).
    pub(crate) measured: Option<Value>,
    /// In theory; `None` without a model of the term.
    pub theory: Option<f64>,
    /// One standard error of `theory` by the delta method when its model was estimated from
    /// the record; `None` for an exact theory (a given or simulated model) or an input without one.
    pub(crate) theory_std_err: Option<f64>,
    /// `measured` against `theory` ([`checks::versus_theory`]); `None` without both.
    pub(crate) versus_theory: Option<checks::VersusTheory>,
}

/// An output's reduction factors, one per [`Reduction`].
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ReductionFactors {
    pub(crate) drift: ReductionFactor,
    pub(crate) white: ReductionFactor,
}

impl ReductionFactors {
    /// The reduction factor `r`.
    pub fn get(&self, r: Reduction) -> &ReductionFactor {
        match r {
            Reduction::Drift => &self.drift,
            Reduction::White => &self.white,
        }
    }
}

/// The combiners over the same record: the mean whenever there are two or more channels,
/// the optimal combination when the weights' covariance is known, the Kalman filter when
/// there is a model.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Combiners {
    /// The plain mean of the gyros.
    pub(crate) mean: CombinedAnalysis,
    /// The optimal linear combination; `None` when a channel's ARW is not resolved either.
    pub(crate) olc: Option<CombinedAnalysis>,
    /// What the optimal combination minimises.
    pub(crate) olc_basis: OlcBasis,
    /// The Kalman virtual gyro, steady-state gain (eq 10); `None` without a model or when
    /// its filter cannot be designed for the model.
    pub kalman: Option<CombinedAnalysis>,
    /// Why there is no Kalman virtual gyro, in words for a reader, whenever `kalman` is
    /// `None` (no model, or a filter that cannot be designed, e.g. a DC gain below 1/√2).
    pub(crate) kalman_not_available: Option<String>,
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

/// The RRW correlation of a record with two or more channels.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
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
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct RunAnalysis {
    /// What the record is.
    pub record: RecordFacts,
    /// Each channel analysed, in the record's order (serialized as an object keyed by name).
    #[serde(serialize_with = "by_name")]
    #[cfg_attr(
        feature = "schema",
        schemars(with = "std::collections::BTreeMap<String, ChannelAnalysis>")
    )]
    pub channels: Vec<ChannelAnalysis>,
    /// The channels that do not look static, with what gave each away (Allan analysis
    /// assumes a sensor at rest; [`crate::analysis::motion`]); empty for a static record.
    pub(crate) not_static: Vec<crate::analysis::motion::NotStatic>,
    /// The spikes and each channel's terms without them ([`crate::analysis::spikes`]);
    /// `None` when there are none.
    pub spikes: Option<Spikes>,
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
