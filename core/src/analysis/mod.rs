//! Analyses of a record: the Allan deviation and covariance ([`allan`]), the noise density
//! ([`psd`]), the noise terms ([`identify`]) and one channel's summary of them
//! ([`summary`]), the RRW correlation between channels ([`correlation`]), and an array model
//! identified from a record ([`array_fit`]); measured values with their standard errors
//! ([`measure`]), a record's channels analysed one by one ([`channels`]) and the whole
//! analysis of a run ([`run`]).

pub mod allan;
pub mod array_fit;
pub mod channels;
pub mod correlation;
pub mod identify;
pub mod measure;
pub mod motion;
pub mod plan;
pub mod psd;
pub mod run;
pub mod spikes;
pub mod summary;

use crate::fusion::theory::TheoryError;
use crate::fusion::FusionError;
use correlation::CorrelationError;
use psd::PsdError;
use summary::SummaryError;

/// Why an output or a run could not be analysed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum AnalysisError {
    /// The Allan analysis of an output failed.
    #[error(transparent)]
    Summary(#[from] SummaryError),
    /// The noise density could not be computed.
    #[error("noise density: {0}")]
    Psd(#[from] PsdError),
    /// The fusion filter or a combiner refused the model or the record.
    #[error(transparent)]
    Fusion(#[from] FusionError),
    /// The theory could not be evaluated.
    #[error("theory: {0}")]
    Theory(#[from] TheoryError),
    /// The correlation estimate failed.
    #[error(transparent)]
    Correlation(#[from] CorrelationError),
    /// A combined output is not a valid series (a sample beyond ±1e100).
    #[error(transparent)]
    Record(#[from] crate::record::RecordError),
    /// The τ range of the noise-term fits does not fit the record.
    #[error(transparent)]
    TauRange(#[from] run::TauRangeError),
    /// One channel of a run could not be analysed.
    #[error("{name}: {error}")]
    Channel {
        /// The channel's name.
        name: String,
        /// What failed.
        error: Box<AnalysisError>,
    },
}

impl AnalysisError {
    /// The input the refusal names: an end of the fit's τ range
    /// ([`run::TauRangeError::kind`]), of the run or of one of its channels.
    pub fn kind(&self) -> Option<crate::error_kind::ErrorKind> {
        match self {
            AnalysisError::TauRange(e) => Some(e.kind()),
            AnalysisError::Channel { error, .. } => error.kind(),
            _ => None,
        }
    }
}
