//! A noise model's passport: each term in IEEE Std 952 continuous-time units, the
//! per-sample σ at the log's rate and at the rate a filter runs at, and the fields of the
//! tools people feed these numbers into (Kalibr, VINS, MATLAB, gnss-ins-sim, ROS), each
//! with its unit and the one-line formula from our terms.
//!
//! ## The model
//! One sensor axis (a gyro, or an accelerometer) is
//! y(t) = x(t) + b(t) + n(t), with
//! - n white, of two-sided density N (IEEE 952's angle random walk for a gyro, velocity
//!   random walk for an accelerometer): E[n(t₁)n(t₂)] = N²·δ(t₁ − t₂); its Allan deviation
//!   is N/√τ, its per-sample σ at rate f is N·√f, its one-sided √PSD √2·N;
//! - b a random walk of density K (rate random walk; acceleration random walk):
//!   ḃ = w, E[w(t₁)w(t₂)] = K²·δ(t₁ − t₂); Allan deviation K·√(τ/3); per-sample bias step
//!   σ K/√f;
//! - a flicker bias of coefficient B (bias instability): one-sided PSD B²/(2πf), Allan
//!   floor √(2 ln 2/π)·B ≈ 0.664·B. It has no per-sample σ: it is not white at any rate.
//!
//! ## Units
//! Coefficients are held in the internal units ([`crate::units`]): for a gyro N in °/√s,
//! B in °/s, K in °/s/√s; for an accelerometer N in m/s/√s (= m/s²/√Hz), B in m/s², K in
//! m/s²/√s (= m/s³/√Hz). The passport shows them in IEEE 952 units (°/√h, °/h, °/h/√h;
//! m/s/√h, mg, m/s²/√s) and in SI (rad or m, s, Hz), as the tools want them.
//!
//! ## Uncertainty
//! A model identified from a log carries each term's standard error (the Allan fit's,
//! [`crate::analysis::identify`]); every converted value carries it too (all conversions
//! are linear in the term, except the ROS covariance N²·f, whose error is propagated to
//! first order). A typed-in or datasheet model has none, and says so.
//!
//! ## Conservative values
//! See [`conservative`]: each term raised to its one-sided upper confidence bound at a
//! level the user picks, with the level written in every file.

pub mod conservative;
pub mod datasheet;
pub mod from_log;
pub mod tables;
mod terms;
#[cfg(test)]
mod tests;
pub mod tools;

use serde::{Deserialize, Serialize};

use crate::analysis::identify::{NoiseTerms, Term, BIAS_INSTABILITY_FACTOR};

pub use crate::io::log::Sensor;
pub(crate) use conservative::Conservative;
pub(crate) use terms::{Num, TermEntry};
pub use tools::{Tool, ToolFields};

/// A term's value in internal units and, where it was estimated, its standard error.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Coefficient {
    /// The value (internal units, see the module docs).
    pub(crate) value: f64,
    /// One standard error, same unit; `None` for a value typed in or read off a datasheet.
    pub(crate) std_err: Option<f64>,
}

impl Coefficient {
    /// A value given without uncertainty.
    pub fn given(value: f64) -> Coefficient {
        Coefficient {
            value,
            std_err: None,
        }
    }

    /// `self` times `k` (a linear conversion; the error scales with it).
    pub(crate) fn scaled(self, k: f64) -> Coefficient {
        Coefficient {
            value: self.value * k,
            std_err: self.std_err.map(|s| s * k.abs()),
        }
    }
}

/// The noise terms of one sensor axis.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SensorModel {
    /// Gyro or accelerometer.
    pub sensor: Sensor,
    /// The channel the terms describe (`w_RS_S_x`, `gyro 1`, a datasheet's part number).
    pub channel: String,
    /// White-noise density N (angle or velocity random walk), internal units.
    pub white: Option<Coefficient>,
    /// Bias instability B, internal units.
    pub bias_instability: Option<Coefficient>,
    /// τ (s) at which the bias-instability floor is seen (the Allan minimum), where known.
    pub bias_instability_tau_s: Option<f64>,
    /// Random-walk density K (rate or acceleration random walk), internal units.
    pub random_walk: Option<Coefficient>,
    /// Why a term is missing, in words.
    pub missing: Vec<String>,
}

impl SensorModel {
    /// The terms of an Allan identification ([`NoiseTerms`], as
    /// [`crate::analysis::summary::summarize`] gives them) of a channel of `sensor`, in the
    /// record's own units: °/s for a gyro, m/s² for an accelerometer. `floor_tau_s` is the τ
    /// of the Allan minimum.
    pub(crate) fn from_terms(
        sensor: Sensor,
        channel: &str,
        terms: &NoiseTerms,
        floor_tau_s: Option<f64>,
    ) -> SensorModel {
        // The estimates are in the paper's units of °-based channels; the conversion is
        // linear, so dividing by the factor of 1 internal unit undoes it for any channel.
        let back = |term: Term| {
            terms.get(term).map(|e| {
                let k = 1.0 / term.to_paper_units(1.0);
                Coefficient {
                    value: e.value * k,
                    std_err: Some(e.std_err * k),
                }
            })
        };
        const MODELLED: [Term; 3] = [
            Term::AngleRandomWalk,
            Term::BiasInstability,
            Term::RateRandomWalk,
        ];
        let [white, bias, walk] = MODELLED.map(back);
        let missing = MODELLED
            .into_iter()
            .filter(|&term| terms.get(term).is_none())
            .map(|term| {
                let name = terms::name(sensor, term);
                format!("{name}: not resolved by the Allan fit of {channel}")
            })
            .collect();
        SensorModel {
            sensor,
            channel: channel.to_string(),
            white,
            bias_instability: bias,
            bias_instability_tau_s: bias.and(floor_tau_s),
            random_walk: walk,
            missing,
        }
    }
}

impl SensorModel {
    /// The model's Allan deviation at `tau_s` (internal units):
    /// √(N²/τ + (0.664·B)² + K²·τ/3), the terms it has (IEEE Std 952 Annex C).
    pub fn adev(&self, tau_s: f64) -> f64 {
        let sq = |c: Option<Coefficient>| c.map_or(0.0, |c| c.value * c.value);
        libm::sqrt(
            sq(self.white) / tau_s
                + sq(self.bias_instability) * BIAS_INSTABILITY_FACTOR * BIAS_INSTABILITY_FACTOR
                + sq(self.random_walk) * tau_s / 3.0,
        )
    }
}

/// Where a model came from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind", content = "what")]
pub enum Origin {
    /// Identified from a log (its name).
    Log(String),
    /// Typed in (a config file's name).
    Config(String),
    /// Read off a datasheet (its name).
    Datasheet(String),
}

impl Origin {
    /// In words: `identified from imu0.csv`.
    pub fn label(&self) -> String {
        match self {
            Origin::Log(f) => format!("identified from {f} (Allan fit, with standard errors)"),
            Origin::Config(f) => format!("typed in ({f}; no uncertainty)"),
            Origin::Datasheet(f) => format!("from the datasheet {f} (no uncertainty)"),
        }
    }
}

/// A gyro and an accelerometer axis, where known, and the rate of the log they came from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ImuModel {
    /// Where the terms came from.
    pub origin: Origin,
    /// The gyro axis.
    pub gyro: Option<SensorModel>,
    /// The accelerometer axis.
    pub accel: Option<SensorModel>,
    /// The sample rate of the log (Hz), where there is one.
    pub log_rate_hz: Option<f64>,
}

/// Choices for a passport.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PassportOptions {
    /// The rate the user's filter runs at (Hz); default the log's.
    pub rate_hz: Option<f64>,
    /// Raise each term to its upper confidence bound at this one-sided level.
    pub conservative: Option<f64>,
}

/// Why a passport cannot be made.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum PassportError {
    /// A rate that is not a positive number.
    #[error("rate: {0} is not allowed; give the filter's rate as a positive number of Hz")]
    BadRate(f64),
    /// A confidence level outside (0.5, 1).
    #[error("conservative: level {0} is not allowed; give a one-sided confidence level above 0.5 and below 1 (e.g. 0.95)")]
    BadLevel(f64),
    /// Nothing to describe.
    #[error("the model has no gyro or accelerometer term")]
    Empty,
}

/// Everything a user needs to configure a filter from one model.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Passport {
    /// Where the terms came from, in words.
    pub origin: String,
    /// The log's rate (Hz), where there is a log.
    pub(crate) log_rate_hz: Option<f64>,
    /// The rate the tool fields are for (Hz): the user's, else the log's.
    pub rate_hz: Option<f64>,
    /// The level and method of the conservative values, where asked for.
    pub(crate) conservative: Option<Conservative>,
    /// Each sensor's terms.
    pub sensors: Vec<SensorTerms>,
    /// Each tool's fields.
    pub tools: Vec<ToolFields>,
    /// What to keep in mind, in words (discretisation, missing terms, conventions).
    pub caveats: Vec<String>,
}

/// One sensor axis in the passport.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SensorTerms {
    /// Gyro or accelerometer.
    pub(crate) sensor: Sensor,
    /// The channel.
    pub(crate) channel: String,
    /// The terms present.
    pub terms: Vec<TermEntry>,
    /// Why terms are missing.
    pub(crate) missing: Vec<String>,
}

impl Passport {
    /// The passport of `model` (see the module docs).
    ///
    /// # Errors
    /// A rate or level that is not allowed, or a model with neither sensor.
    pub fn new(model: &ImuModel, opts: &PassportOptions) -> Result<Passport, PassportError> {
        if let Some(r) = opts.rate_hz {
            if !(r.is_finite() && r > 0.0) {
                return Err(PassportError::BadRate(r));
            }
        }
        let conservative = opts.conservative.map(Conservative::at).transpose()?;
        let raise = |m: &Option<SensorModel>| {
            m.as_ref().map(|m| match &conservative {
                Some(c) => c.apply(m),
                None => m.clone(),
            })
        };
        let (gyro, accel) = (raise(&model.gyro), raise(&model.accel));
        if gyro.is_none() && accel.is_none() {
            return Err(PassportError::Empty);
        }
        let rate_hz = opts.rate_hz.or(model.log_rate_hz);
        let sensors: Vec<SensorTerms> = [&gyro, &accel]
            .into_iter()
            .flatten()
            .map(|m| SensorTerms {
                sensor: m.sensor,
                channel: m.channel.clone(),
                terms: terms::entries(m, model.log_rate_hz, opts.rate_hz),
                missing: m.missing.clone(),
            })
            .collect();
        let tools = Tool::ALL
            .iter()
            .map(|t| t.fields(gyro.as_ref(), accel.as_ref(), rate_hz))
            .collect();
        let mut caveats = Vec::new();
        caveats.extend(discretisation_caveat(model.log_rate_hz, opts.rate_hz));
        if rate_hz.is_none() {
            caveats.push(
                "No rate is known (no log, and no rate given): the per-sample σ, Kalibr's update_rate and the ROS covariance need one; give the filter's rate."
                    .into(),
            );
        }
        if let Some(c) = &conservative {
            caveats.push(c.describe());
        }
        for m in [&gyro, &accel].into_iter().flatten() {
            caveats.extend(m.missing.iter().cloned());
        }
        if accel.is_none() {
            caveats.push(
                "No accelerometer terms: the accelerometer fields are left out, and the files of the tools that need them (Kalibr, VINS, gnss-ins-sim) have placeholders to replace; analyse the log's accelerometer channels or give them in a datasheet."
                    .into(),
            );
        }
        if gyro.is_none() {
            caveats.push("No gyro terms: the gyro fields are left out.".into());
        }
        Ok(Passport {
            origin: model.origin.label(),
            log_rate_hz: model.log_rate_hz,
            rate_hz,
            conservative,
            sensors,
            tools,
            caveats,
        })
    }

    /// The fields of `tool`.
    pub fn tool(&self, tool: Tool) -> &ToolFields {
        self.tools
            .iter()
            .find(|t| t.tool == tool)
            .expect("every tool is in the passport")
    }
}

/// What changes, and what does not, when the filter's rate `rate_hz` differs from the
/// log's `log_hz` (by more than 0.1 %), in words.
pub(crate) fn discretisation_caveat(log_hz: Option<f64>, rate_hz: Option<f64>) -> Option<String> {
    let (log, rate) = (log_hz?, rate_hz?);
    if (rate / log - 1.0).abs() <= 1e-3 {
        return None;
    }
    Some(format!(
        "The filter runs at {} Hz, the log at {} Hz. The continuous-time densities (N, K, B; Kalibr's, VINS's, MATLAB's and gnss-ins-sim's fields) do not change with the rate. The per-sample values do: the white-noise σ is N·√f ({} times the log's), the bias random-walk step K/√f ({} times), and the ROS covariance N²·f. This holds only if the samples the filter sees are averages over their period (an ideal decimation, as Kalibr's model assumes); samples picked from a faster stream without averaging keep the log's per-sample σ, and the density must be recomputed from that σ at the new rate.",
        crate::format::number(rate, 6),
        crate::format::number(log, 6),
        crate::format::sig(libm::sqrt(rate / log), 4),
        crate::format::sig(libm::sqrt(log / rate), 4),
    ))
}
