//! Which power-law noise each τ's EDF assumes, and how it was chosen: identified from the
//! data by the lag-1 autocorrelation (the default), one type given by the caller, or the
//! dominant term of a model the caller gives (e.g. the identify fit's).

use core::ops::Range;

use serde::{Deserialize, Serialize};

use super::noise_id;
use super::NoiseType;

/// How the noise type behind each τ's EDF is chosen ([`super::AllanOptions::noise`]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EdfNoise {
    /// Identified at each τ from the data by the lag-1 autocorrelation (Riley & Greenhall
    /// 2004; at least 30 phase points at that τ). A τ where that is not possible (fewer
    /// points, or no variation) takes the type of the nearest shorter τ that was identified,
    /// and white FM before any was.
    #[default]
    Identified,
    /// This type at every τ.
    Fixed(NoiseType),
    /// The term of this model that contributes most to σ²(τ) at each τ.
    Model(PowerLawModel),
}

/// An Allan variance model as a sum of power laws in τ (s), each coefficient in (°/s)²:
/// σ²(τ) = quantization/τ² + white/τ + flicker + random_walk·τ + ramp·τ². IEEE Std 952
/// Annex C's terms are 3Q², N², (2 ln 2/π)B², K²/3 and R²/2 (internal units).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct PowerLawModel {
    /// Coefficient of τ⁻² (quantization, white PM), (°/s)²·s².
    pub(crate) quantization: f64,
    /// Coefficient of τ⁻¹ (angle random walk, white FM), (°/s)²·s.
    pub(crate) white: f64,
    /// Constant (bias instability, flicker FM), (°/s)².
    pub(crate) flicker: f64,
    /// Coefficient of τ (rate random walk, random-walk FM), (°/s)²/s.
    pub(crate) random_walk: f64,
    /// Coefficient of τ² (rate ramp), (°/s)²/s².
    pub(crate) ramp: f64,
}

impl PowerLawModel {
    /// The noise type of the term that contributes most at `tau_s`, or `None` if every term
    /// is zero. A rate ramp (σ ∝ τ) is not a power-law noise the Allan variance has an EDF
    /// for: it is given random-walk FM's, the most divergent type there is.
    pub(crate) fn dominant(&self, tau_s: f64) -> Option<NoiseType> {
        let terms = [
            (self.quantization / (tau_s * tau_s), NoiseType::WhitePm),
            (self.white / tau_s, NoiseType::WhiteFm),
            (self.flicker, NoiseType::FlickerFm),
            (self.random_walk * tau_s, NoiseType::RandomWalkFm),
            (self.ramp * tau_s * tau_s, NoiseType::RandomWalkFm),
        ];
        terms
            .into_iter()
            .filter(|(v, _)| *v > 0.0)
            .fold(None, |best: Option<(f64, NoiseType)>, (v, t)| match best {
                Some((b, _)) if b >= v => best,
                _ => Some((v, t)),
            })
            .map(|(_, t)| t)
    }
}

/// How the noise type of one τ was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum NoiseBasis {
    /// Identified at this τ by the lag-1 autocorrelation.
    Lag1Autocorrelation,
    /// Not identifiable at this τ (fewer than 30 phase points, or no variation): the type
    /// identified at the nearest shorter τ.
    CarriedFromShorterTau,
    /// Not identifiable at this τ or any shorter one: white FM assumed.
    AssumedWhiteFm,
    /// Given by the caller ([`EdfNoise::Fixed`]).
    Given,
    /// The dominant term of the caller's model ([`EdfNoise::Model`]).
    Model,
}

impl NoiseBasis {
    /// In words, for a person.
    pub fn label(self) -> &'static str {
        match self {
            NoiseBasis::Lag1Autocorrelation => "identified by the lag-1 autocorrelation",
            NoiseBasis::CarriedFromShorterTau => {
                "that of the nearest shorter τ (too few points to identify)"
            }
            NoiseBasis::AssumedWhiteFm => "white FM assumed (nothing to identify it from)",
            NoiseBasis::Given => "given",
            NoiseBasis::Model => "the model's dominant term",
        }
    }
}

/// The noise type and its basis at each cluster size of `ms` (ascending), for the centred
/// cumulative sum `s` over the gap-free `stretches` at period `tau0_s`.
pub(crate) fn per_tau(
    choice: &EdfNoise,
    s: &[f64],
    stretches: &[Range<usize>],
    ms: &[usize],
    tau0_s: f64,
) -> Vec<(NoiseType, NoiseBasis)> {
    match choice {
        EdfNoise::Fixed(t) => vec![(*t, NoiseBasis::Given); ms.len()],
        EdfNoise::Model(model) => ms
            .iter()
            .map(|&m| match model.dominant(m as f64 * tau0_s) {
                Some(t) => (t, NoiseBasis::Model),
                None => (NoiseType::WhiteFm, NoiseBasis::AssumedWhiteFm),
            })
            .collect(),
        EdfNoise::Identified => {
            // The shortest τ (on the octave grid as many points as all others) on one core,
            // the others together on another; the carrying from shorter τ after, in order.
            let groups = [&ms[..ms.len().min(1)], &ms[ms.len().min(1)..]];
            let found: Vec<_> =
                crate::par::map_indexed(2, |g| noise_id::identify_all(s, stretches, groups[g]))
                    .concat();
            let mut last: Option<NoiseType> = None;
            found
                .into_iter()
                .map(|found| match found {
                    Some(found) => {
                        let t = NoiseType::of_alpha(found.alpha);
                        last = Some(t);
                        (t, NoiseBasis::Lag1Autocorrelation)
                    }
                    None => match last {
                        Some(t) => (t, NoiseBasis::CarriedFromShorterTau),
                        None => (NoiseType::WhiteFm, NoiseBasis::AssumedWhiteFm),
                    },
                })
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_largest_term_dominates() {
        let m = PowerLawModel {
            quantization: 1.0,
            white: 1.0,
            flicker: 0.0,
            random_walk: 1e-4,
            ramp: 0.0,
        };
        // 1/τ² > 1/τ below τ = 1; 1/τ > 1e-4 τ below τ = 100.
        assert_eq!(m.dominant(0.5), Some(NoiseType::WhitePm));
        assert_eq!(m.dominant(10.0), Some(NoiseType::WhiteFm));
        assert_eq!(m.dominant(1000.0), Some(NoiseType::RandomWalkFm));
        let ramp = PowerLawModel {
            ramp: 1.0,
            ..PowerLawModel::default()
        };
        assert_eq!(ramp.dominant(3.0), Some(NoiseType::RandomWalkFm));
        assert_eq!(PowerLawModel::default().dominant(1.0), None);
    }
}
