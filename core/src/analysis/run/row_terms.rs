//! An output's row terms keyed by [`RowTerm`] (a new term: a variant and its value).

use nalgebra::DMatrix;
use serde::{Serialize, Serializer};

use crate::analysis::identify::Term;
use crate::analysis::measure::Value;
use crate::model::ArrayModel;

/// A quantity of an output's row.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub enum RowTerm {
    /// ARW, °/√h.
    Arw,
    /// The Allan minimum, °/h.
    BiasDrift,
    /// RRW, °/h/√h.
    Rrw,
    /// Bias instability, °/h.
    BiasInstability,
    /// Noise density, °/s/√Hz.
    NoiseDensity,
}

impl RowTerm {
    pub(crate) const ALL: [RowTerm; 5] = [
        RowTerm::Arw,
        RowTerm::BiasDrift,
        RowTerm::Rrw,
        RowTerm::BiasInstability,
        RowTerm::NoiseDensity,
    ];

    /// The noise term of the model it is, if it is one (the Allan minimum and the noise
    /// density are not).
    pub(crate) fn term(self) -> Option<Term> {
        match self {
            RowTerm::Arw => Some(Term::AngleRandomWalk),
            RowTerm::Rrw => Some(Term::RateRandomWalk),
            RowTerm::BiasInstability => Some(Term::BiasInstability),
            RowTerm::BiasDrift | RowTerm::NoiseDensity => None,
        }
    }

    /// The row term that is the model's `term`, if one is.
    pub(crate) fn of(term: Term) -> Option<RowTerm> {
        RowTerm::ALL.into_iter().find(|r| r.term() == Some(term))
    }

    pub(crate) fn in_words(self) -> &'static str {
        match self {
            RowTerm::Arw => "ARW (°/√h)",
            RowTerm::BiasDrift => "bias drift (°/h)",
            RowTerm::Rrw => "RRW (°/h/√h)",
            RowTerm::BiasInstability => "bias instability (°/h)",
            RowTerm::NoiseDensity => "noise density (°/s/√Hz)",
        }
    }

    /// Its JSON key: the model term's ([`Term::key`]) where it is one.
    pub(crate) fn key(self) -> &'static str {
        match (self, self.term()) {
            (_, Some(t)) => t.key(),
            (RowTerm::BiasDrift, None) => "bias_drift_deg_h",
            (_, None) => "noise_density_deg_s_rt_hz",
        }
    }

    /// The gyros' correlation its mean carries ([`crate::analysis::measure::mean_of`]).
    pub(crate) fn correlation(self, model: Option<&ArrayModel>, n: usize) -> DMatrix<f64> {
        let Some(m) = model else {
            return DMatrix::identity(n, n);
        };
        let (arw, rrw) = (m.arw_correlation(), m.rrw_correlation());
        match self {
            RowTerm::Arw | RowTerm::NoiseDensity => arw.clone(),
            RowTerm::Rrw => rrw.clone(),
            // The Allan minimum, where both terms are equal: the larger of the two.
            RowTerm::BiasDrift => arw.zip_map(rrw, |a, r| a.abs().max(r.abs())),
            // Bias instability has no correlation in the model.
            RowTerm::BiasInstability => DMatrix::identity(n, n),
        }
    }

    #[cfg(feature = "schema")]
    fn always(self) -> bool {
        matches!(self, RowTerm::BiasDrift | RowTerm::NoiseDensity)
    }
}

/// Each row term's value, where resolved, serialized under its [`RowTerm::key`].
#[derive(Clone, Debug, PartialEq)]
pub struct RowTerms(pub(crate) [Option<Value>; RowTerm::ALL.len()]);

impl RowTerms {
    /// The value of `term`, where resolved.
    pub fn get(&self, term: RowTerm) -> Option<&Value> {
        self.0[term as usize].as_ref()
    }
}

impl Serialize for RowTerms {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_map(RowTerm::ALL.map(|t| (t.key(), self.get(t))))
    }
}

#[cfg(feature = "schema")]
impl schemars::JsonSchema for RowTerms {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "RowTerms".into()
    }

    fn json_schema(g: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let mut properties = serde_json::Map::new();
        for term in RowTerm::ALL {
            let schema = match term.always() {
                true => g.subschema_for::<Value>(),
                false => g.subschema_for::<Option<Value>>(),
            };
            properties.insert(term.key().into(), schema.into());
        }
        let required: Vec<&String> = properties.keys().collect();
        schemars::json_schema!({
            "type": "object",
            "properties": properties,
            "required": required,
        })
    }
}
