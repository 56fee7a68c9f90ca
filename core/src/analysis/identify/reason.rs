//! Why a term is not resolved, in words that print the tested number with its own error.

use core::fmt;
use serde::{Deserialize, Serialize};

use super::*;

/// Why a term is not resolved.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub(crate) enum Reason {
    /// The paper's read-out method does not give this term (use [`fit`]).
    FitOnly,
    /// No curve point has a slope within [`SLOPE_TOLERANCE`] of the term's slope.
    NoSlopeRegion {
        /// The term's slope in log σ against log τ.
        target_slope: f64,
        /// Closest slope found.
        nearest_slope: f64,
    },
    /// The curve's minimum is at the first or last τ, so no floor is seen.
    MinimumAtEdge {
        /// τ of the minimum, s.
        tau_s: f64,
    },
    /// The non-negative fit sets the coefficient to zero.
    ZeroInFit,
    /// The fitted σ² coefficient (the parameter the fit is linear in, e.g. B²) is below
    /// [`SIGNIFICANCE`] of its standard errors.
    NotSignificant {
        /// The coefficient, the paper's unit squared.
        coef: f64,
        /// Its standard error, the paper's unit squared.
        coef_std_err: f64,
    },
    /// The model that holds the term does not fit the curve (χ²/dof above its limit).
    ModelInadequate {
        /// The term's value in that model, paper units.
        value: f64,
        /// Its standard error, paper units.
        std_err: f64,
        /// The model's χ²/dof.
        chi2_per_dof: f64,
        /// The largest χ²/dof of a model that fits ([`ADEQUACY`] quantile).
        limit_per_dof: f64,
    },
    /// Fewer curve points than the method needs.
    TooFewPoints {
        /// Points available.
        points: usize,
        /// Points needed.
        needed: usize,
    },
}

/// A term that was not resolved, and why.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Unresolved {
    /// Which term.
    pub(crate) term: Term,
    /// Why.
    pub(crate) reason: Reason,
}

impl fmt::Display for Unresolved {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (t, u) = (self.term, self.term.unit());
        match self.reason {
            Reason::FitOnly => write!(f, "{t}: not read out by the paper's method; see the fit"),
            Reason::NoSlopeRegion { target_slope, nearest_slope } => write!(
                f,
                "{t}: no region of slope {target_slope} in the τ range (closest slope {nearest_slope:.3})"
            ),
            Reason::MinimumAtEdge { tau_s } => write!(
                f,
                "{t}: the Allan minimum is at the edge of the τ range ({tau_s} s); record longer or widen the τ grid"
            ),
            Reason::ZeroInFit => write!(f, "{t}: the non-negative fit gives zero"),
            Reason::NotSignificant { coef, coef_std_err } => write!(
                f,
                "{t}: {s}² = {} ({u})² is below {SIGNIFICANCE} standard errors",
                crate::format::value_se(coef, coef_std_err, 3),
                s = self.term.symbol(),
            ),
            Reason::ModelInadequate {
                value,
                std_err,
                chi2_per_dof,
                limit_per_dof,
            } => write!(
                f,
                "{t}: {} {u} in a model that does not fit the curve (χ²/dof = {} above its {} % limit {}), so not resolved",
                crate::format::value_se(value, std_err, 3),
                crate::format::sig(chi2_per_dof, 3),
                ADEQUACY * 100.0,
                crate::format::sig(limit_per_dof, 3),
            ),
            Reason::TooFewPoints { points, needed } => {
                write!(f, "{t}: {points} curve points, at least {needed} needed")
            }
        }
    }
}
