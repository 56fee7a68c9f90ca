//! The noise terms, how each was estimated, and an estimate with its standard error.

use core::fmt;
use serde::{Deserialize, Serialize};

use crate::units;

/// √(2 ln 2/π) ≈ 0.664: σ at the flat bias-instability floor is this times B.
pub const BIAS_INSTABILITY_FACTOR: f64 = 0.664_282_082_272_089_4;

/// A noise term of the model: the five power-law terms of σ²(τ) ([`Term::POWER_LAW`]), then
/// the σ and τc of the fit's first-order Gauss–Markov rate ([`super::markov`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Term {
    /// Quantization Q, °.
    Quantization,
    /// Angle random walk N, °/√h.
    AngleRandomWalk,
    /// Bias instability B, °/h.
    BiasInstability,
    /// Rate random walk K, °/h/√h.
    RateRandomWalk,
    /// Rate ramp R, °/h².
    RateRamp,
    /// Stationary σ of a first-order Gauss–Markov rate, °/h.
    GaussMarkovSigma,
    /// Its correlation time τc, s.
    GaussMarkovTime,
}

impl Term {
    /// All terms, in model order (the power-law terms, then the Gauss–Markov pair).
    pub const ALL: [Term; 7] = [
        Term::Quantization,
        Term::AngleRandomWalk,
        Term::BiasInstability,
        Term::RateRandomWalk,
        Term::RateRamp,
        Term::GaussMarkovSigma,
        Term::GaussMarkovTime,
    ];

    /// The five power-law terms, in model order: the columns of the five-term fit.
    pub const POWER_LAW: [Term; 5] = [
        Term::Quantization,
        Term::AngleRandomWalk,
        Term::BiasInstability,
        Term::RateRandomWalk,
        Term::RateRamp,
    ];

    /// The term's contribution to σ²(τ) per unit squared coefficient (internal units).
    ///
    /// # Panics
    /// For the Gauss–Markov terms, whose Allan variance depends on τc and τ₀ as well
    /// ([`super::markov`]).
    pub(crate) fn basis(self, tau_s: f64) -> f64 {
        match self {
            Term::Quantization => 3.0 / (tau_s * tau_s),
            Term::AngleRandomWalk => 1.0 / tau_s,
            Term::BiasInstability => BIAS_INSTABILITY_FACTOR * BIAS_INSTABILITY_FACTOR,
            Term::RateRandomWalk => tau_s / 3.0,
            Term::RateRamp => 0.5 * tau_s * tau_s,
            Term::GaussMarkovSigma | Term::GaussMarkovTime => {
                panic!("{self} has no power-law basis; see identify::markov")
            }
        }
    }

    /// Internal units (°, °/√s, °/s, °/s/√s, °/s², °/s, s) → the paper's units. Linear, so
    /// it also converts standard errors.
    pub(crate) fn to_paper_units(self, internal: f64) -> f64 {
        match self {
            Term::Quantization | Term::GaussMarkovTime => internal,
            Term::AngleRandomWalk => units::arw_from_internal(internal),
            Term::BiasInstability | Term::GaussMarkovSigma => units::bias_from_internal(internal),
            Term::RateRandomWalk => units::rrw_from_internal(internal),
            Term::RateRamp => units::rate_ramp_from_internal(internal),
        }
    }

    /// The term's symbol in IEEE Std 952 (σ and τc for the Gauss–Markov rate).
    pub(crate) fn symbol(self) -> &'static str {
        match self {
            Term::Quantization => "Q",
            Term::AngleRandomWalk => "N",
            Term::BiasInstability => "B",
            Term::RateRandomWalk => "K",
            Term::RateRamp => "R",
            Term::GaussMarkovSigma => "σ",
            Term::GaussMarkovTime => "τc",
        }
    }

    /// The paper's unit of the term.
    pub fn unit(self) -> &'static str {
        match self {
            Term::Quantization => "°",
            Term::AngleRandomWalk => "°/√h",
            Term::BiasInstability | Term::GaussMarkovSigma => "°/h",
            Term::RateRandomWalk => "°/h/√h",
            Term::RateRamp => "°/h²",
            Term::GaussMarkovTime => "s",
        }
    }

    /// The term's name in words.
    pub fn name(self) -> &'static str {
        match self {
            Term::Quantization => "quantization",
            Term::AngleRandomWalk => "angle random walk",
            Term::BiasInstability => "bias instability",
            Term::RateRandomWalk => "rate random walk",
            Term::RateRamp => "rate ramp",
            Term::GaussMarkovSigma => "Gauss–Markov σ",
            Term::GaussMarkovTime => "Gauss–Markov τc",
        }
    }

    /// Its key in the JSON of [`super::NoiseTerms`], with the unit in the name.
    pub(crate) fn key(self) -> &'static str {
        match self {
            Term::Quantization => "quantization_deg",
            Term::AngleRandomWalk => "arw_deg_rt_h",
            Term::BiasInstability => "bias_instability_deg_h",
            Term::RateRandomWalk => "rrw_deg_h_rt_h",
            Term::RateRamp => "rate_ramp_deg_h2",
            Term::GaussMarkovSigma => "gauss_markov_sigma_deg_h",
            Term::GaussMarkovTime => "gauss_markov_time_s",
        }
    }
}

impl fmt::Display for Term {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// How an estimate was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub enum Method {
    /// Read off the curve point at `tau_s`, whose local log-log slope is `slope`.
    SlopeReadout {
        /// τ of the curve point used, s.
        tau_s: f64,
        /// Local log-log slope there.
        slope: f64,
    },
    /// The minimum of the curve, at `tau_s`.
    AllanMinimum {
        /// τ of the minimum, s.
        tau_s: f64,
    },
    /// Weighted non-negative least-squares fit of the model.
    WeightedFit,
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Method::SlopeReadout { tau_s, slope } => write!(
                f,
                "slope read-out at τ = {} s, slope {}",
                crate::format::sig(*tau_s, 3),
                crate::format::sig(*slope, 2).replace('-', "−")
            ),
            Method::AllanMinimum { tau_s } => write!(
                f,
                "Allan minimum at τ = {} s",
                crate::format::sig(*tau_s, 3)
            ),
            Method::WeightedFit => f.write_str("weighted fit"),
        }
    }
}

/// A noise-term estimate in the paper's units ([`Term::unit`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Estimate {
    /// Estimated value.
    pub value: f64,
    /// Standard error. Fit: from the coefficient covariance. Read-out: half the width
    /// of the curve's confidence interval at the τ used (one standard error for the
    /// default 68.3 % curve).
    pub std_err: f64,
    /// Lower end of the one-standard-error interval: for the fit, the σ² coefficient's
    /// interval c ± se(c) in the term's parameter (√(c − se(c)), so not symmetric about the
    /// value); for read-outs, the curve's interval.
    pub(crate) lo: f64,
    /// Upper end of the interval.
    pub(crate) hi: f64,
    /// How it was obtained.
    pub method: Method,
}
