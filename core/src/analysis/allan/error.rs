//! Errors of the Allan analysis.

/// Why an Allan deviation or covariance could not be computed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AllanError {
    /// Fewer rate samples than the estimator needs.
    #[error(
        "rate samples: {len} given, at least {min} are needed (two Allan differences at τ = τ0)"
    )]
    TooFewSamples {
        /// Samples given.
        len: usize,
        /// Samples needed.
        min: usize,
    },
    /// A model curve was asked of a model with no term.
    #[error("Allan model: every term is zero; there is no curve to predict")]
    ZeroModel,
    /// Two channels of a covariance have different sample periods.
    #[error("sample periods differ: {period1_s} s and {period2_s} s; a covariance needs channels sampled together")]
    PeriodMismatch {
        /// Period of the first channel, s.
        period1_s: f64,
        /// Period of the second, s.
        period2_s: f64,
    },
    /// The confidence level is not strictly between 0 and 1.
    #[error("confidence: {confidence}; it must be strictly between 0 and 1 (e.g. 0.683)")]
    InvalidConfidence {
        /// The value given.
        confidence: f64,
    },
    /// `TauGrid::Explicit` with no τ.
    #[error("tau grid: the explicit list is empty; give at least one τ in s")]
    EmptyTauGrid,
    /// A τ in `TauGrid::Explicit` is NaN, infinite or not positive.
    #[error("tau grid: {tau_s} s is not a finite positive time")]
    InvalidTau {
        /// The value given, s.
        tau_s: f64,
    },
    /// A τ in `TauGrid::Explicit` is shorter than the sample period.
    #[error("tau grid: {tau_s} s is below the sample period {tau0_s} s")]
    TauBelowSamplePeriod {
        /// The value given, s.
        tau_s: f64,
        /// The sample period, s.
        tau0_s: f64,
    },
    /// A τ in `TauGrid::Explicit` needs more samples than the record has.
    #[error(
        "tau grid: {tau_s} s needs m = {m} samples per cluster, but {len} samples allow at most m = {m_max} (τ ≤ {max_tau_s} s)"
    )]
    TauAboveMaximum {
        /// The value given, s.
        tau_s: f64,
        /// Cluster size it rounds to.
        m: usize,
        /// Largest allowed cluster size.
        m_max: usize,
        /// Largest allowed τ, s.
        max_tau_s: f64,
        /// Number of rate samples.
        len: usize,
    },
    /// A τ in `TauGrid::Explicit` needs longer gap-free stretches than the record has.
    #[error(
        "tau grid: {tau_s} s needs m = {m} samples per cluster, but the record's gap-free stretches (the longest has {longest} samples) allow at most m = {m_max} (τ ≤ {max_tau_s} s)"
    )]
    TauAboveStretches {
        /// The value given, s.
        tau_s: f64,
        /// Cluster size it rounds to.
        m: usize,
        /// Largest allowed cluster size.
        m_max: usize,
        /// Largest allowed τ, s.
        max_tau_s: f64,
        /// Samples in the longest gap-free stretch.
        longest: usize,
    },
    /// A record with gaps whose stretches hold fewer than two Allan differences at τ = τ0.
    #[error(
        "rate samples: {len} in {} (the longest has {longest}) give {} at τ = τ0; at least two are needed",
        crate::format::count(*stretches, "gap-free stretch", "gap-free stretches"),
        crate::format::count(*windows, "Allan difference", "Allan differences")
    )]
    StretchesTooShort {
        /// Samples in all.
        len: usize,
        /// Gap-free stretches.
        stretches: usize,
        /// Samples in the longest.
        longest: usize,
        /// Allan differences they hold at m = 1.
        windows: usize,
    },
    /// The two channels of an Allan covariance have different gaps.
    #[error(
        "allan covariance: the two channels have different gaps; both must come from one record"
    )]
    GapMismatch,
    /// A τ in `TauGrid::Explicit` rounds to a cluster size not above the previous one.
    #[error(
        "tau grid: {tau_s} s rounds to m = {m} samples per cluster, not above the previous m = {previous_m}; give strictly increasing τ at least one sample period apart"
    )]
    TauNotIncreasing {
        /// The value given, s.
        tau_s: f64,
        /// Cluster size it rounds to.
        m: usize,
        /// Cluster size of the previous τ.
        previous_m: usize,
    },
    /// `TauGrid::PerDecade(k)` with k outside 1..=1000.
    #[error(
        "tau grid: PerDecade({per_decade}); points per decade must be 1 to {}",
        super::grid::MAX_PER_DECADE
    )]
    InvalidPerDecade {
        /// The value given.
        per_decade: u32,
    },
    /// The two channels of an Allan covariance differ in length.
    #[error(
        "allan covariance: y1 has {len1} samples and y2 has {len2}; both channels must cover the same samples"
    )]
    LengthMismatch {
        /// Length of `y1`.
        len1: usize,
        /// Length of `y2`.
        len2: usize,
    },
}
