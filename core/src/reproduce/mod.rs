//! The paper's results as data ([`Reproduction`] names them): Tables 1–5 and Figures 2, 4
//! and 11, each with the paper's numbers, ours (simulated with the presets of
//! [`crate::model::presets`] and analysed with this crate) and the theory of Section 4, side
//! by side (docs/model.md §7).
//!
//! - [`table1`]: the eight-gyro simulation of Section 5.1, fused by the Kalman virtual gyro
//!   (steady gain, eq 10), the optimal linear combination and the plain mean; RF = RRW ratio
//!   (eq 28) against eq (27).
//! - [`figure4`]: RF against N for the correlations of Figure 4 (eq 27).
//! - [`tables2_4`]: the four-gyro experiment simulated with Table 2 as the truth, three seeds
//!   standing for the paper's three tests, the RRW correlation estimated back by the paper's
//!   method (eqs 12–17) and by the Allan covariance.
//! - [`table5`]: the four-gyro experiment in silico, single gyro against virtual gyro, with what
//!   the model predicts for the reduction factors next to what the paper measured.
//! - [`figure2`] and [`figure11`]: the filter of the paper's settings on its own: P(t) and
//!   K(t) of Section 2, and the experiment's −3 dB bandwidth beside the paper's reading.
//!
//! How each number is obtained: every output (a gyro or a combined signal) gets an overlapping
//! Allan deviation on the octave grid and both identifications of [`crate::analysis::identify`]; a
//! reported ARW or RRW is the weighted fit where it resolves the term, else the paper's
//! read-out, and says which ([`Basis`]); the "bias drift" is the Allan minimum in °/h, as in
//! the paper. The "single gyro" is the mean over the array's gyros of each term.
//!
//! Nothing here does I/O; every result is `serde::Serialize` and has a plain-text rendering
//! (`Display`) for the CLI.

mod figure4;
mod filter_figures;
mod reproduction;
mod setup;
mod table1;
mod table5;
mod tables2_4;

pub use crate::analysis::measure::{Output, Value};
pub use figure4::{
    figure4, figure4_for, figure4_text, Figure4Error, FIGURE4_N_MAX, FIGURE4_N_RANGE,
};
pub use filter_figures::{
    figure11, figure2, Figure11, Figure2, FIGURE2_STEPS, PAPER_FIGURE11_BANDWIDTH_HZ,
};
pub use reproduction::Reproduction;
pub(crate) use setup::TheoryTerms;
pub use table1::{
    table1, table1_with, PaperTable1Row, Table1, Table1Row, Table1Theory, PAPER_TABLE1,
};
pub use table5::{
    table5, table5_with, Claim, PaperTable5Row, Table5, Table5Row, Table5Term, PAPER_TABLE5,
    TABLE5_ND_BAND_HZ,
};
pub use tables2_4::{tables2_4, tables2_4_with, PairRow, Tables24, PAPER_TABLE3, PAPER_TABLE4};

use crate::analysis::correlation::CorrelationError;
use crate::analysis::psd::PsdError;
use crate::analysis::summary::SummaryError;
use crate::analysis::AnalysisError;
use crate::fusion::theory::TheoryError;
use crate::fusion::FusionError;
use crate::model::ModelError;

/// Why a reproduction could not be computed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReproduceError {
    /// The configuration was refused (e.g. a ρ outside −1/(N−1) < ρ < 1).
    #[error("reproduce: {0}")]
    Model(#[from] ModelError),
    /// The fusion filter or a combiner refused the model or the record.
    #[error("reproduce: {0}")]
    Fusion(#[from] FusionError),
    /// The Allan analysis of an output failed.
    #[error("reproduce: {0}")]
    Summary(#[from] SummaryError),
    /// The noise density could not be computed.
    #[error("reproduce: noise density: {0}")]
    Psd(#[from] PsdError),
    /// The correlation estimate failed.
    #[error("reproduce: {0}")]
    Correlation(#[from] CorrelationError),
    /// The theory could not be evaluated.
    #[error("reproduce: theory: {0}")]
    Theory(#[from] TheoryError),
    /// A combined output is not a valid series.
    #[error("reproduce: {0}")]
    Record(#[from] crate::record::RecordError),
    /// The configuration has a shape this reproduction cannot use.
    #[error("reproduce: {0}")]
    Unsupported(&'static str),
}

impl From<AnalysisError> for ReproduceError {
    fn from(e: AnalysisError) -> Self {
        match e {
            AnalysisError::Summary(e) => ReproduceError::Summary(e),
            AnalysisError::Psd(e) => ReproduceError::Psd(e),
            AnalysisError::Fusion(e) => ReproduceError::Fusion(e),
            AnalysisError::Theory(e) => ReproduceError::Theory(e),
            AnalysisError::Correlation(e) => ReproduceError::Correlation(e),
            AnalysisError::Record(e) => ReproduceError::Record(e),
            AnalysisError::Channel { error, .. } => ReproduceError::from(*error),
            // The reproductions fit every τ: they never give a range.
            AnalysisError::TauRange(_) => {
                ReproduceError::Unsupported("a τ range (the paper's analyses fit every τ)")
            }
        }
    }
}

#[cfg(test)]
mod testutil;
