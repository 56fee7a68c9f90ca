//! The noise terms of one identification, keyed by [`Term`], and their JSON: one key per term
//! ([`Term::key`]), then `unresolved` (the power-law terms not resolved, with the reason) and
//! `gauss_markov_unresolved` (the Gauss–Markov σ's reason).

use serde::ser::SerializeStruct;
use serde::{Serialize, Serializer};

use super::{Estimate, Reason, Term, Unresolved};

/// What an identification says of one term.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
enum Slot {
    /// Not part of what was estimated (the read-outs' Gauss–Markov pair; a fit without it).
    #[default]
    Absent,
    /// Resolved.
    Resolved(Estimate),
    /// Not resolved, and why.
    Unresolved(Reason),
}

/// The noise terms: an estimate where resolved, else the reason ([`NoiseTerms::unresolved`]),
/// or nothing for a term the method does not estimate. The Gauss–Markov τc is resolved with
/// its σ or absent: a σ not resolved carries the pair's reason.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NoiseTerms {
    slots: [Slot; Term::ALL.len()],
}

impl NoiseTerms {
    /// The estimate of `term`, if resolved.
    pub fn get(&self, term: Term) -> Option<&Estimate> {
        match &self.slots[term as usize] {
            Slot::Resolved(e) => Some(e),
            _ => None,
        }
    }

    /// Why `term` is not resolved, if it was estimated and is not.
    pub(crate) fn reason(&self, term: Term) -> Option<&Reason> {
        match &self.slots[term as usize] {
            Slot::Unresolved(r) => Some(r),
            _ => None,
        }
    }

    /// The terms not resolved, with the reason, in model order.
    pub fn unresolved(&self) -> impl Iterator<Item = Unresolved> + '_ {
        Term::ALL
            .into_iter()
            .filter_map(|term| self.reason(term).map(|&reason| Unresolved { term, reason }))
    }

    /// Records `result` for `term`: its estimate, or the reason it is missing.
    pub(crate) fn set(&mut self, term: Term, result: Result<Estimate, Reason>) {
        self.slots[term as usize] = match result {
            Ok(e) => Slot::Resolved(e),
            Err(r) => Slot::Unresolved(r),
        };
    }
}

impl Serialize for NoiseTerms {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        let mut s = serializer.serialize_struct("NoiseTerms", Term::ALL.len() + 2)?;
        for term in Term::ALL {
            s.serialize_field(term.key(), &self.get(term))?;
        }
        let listed: Vec<Unresolved> = self
            .unresolved()
            .filter(|u| Term::POWER_LAW.contains(&u.term))
            .collect();
        s.serialize_field("unresolved", &listed)?;
        s.serialize_field(
            "gauss_markov_unresolved",
            &self.reason(Term::GaussMarkovSigma),
        )?;
        s.end()
    }
}

/// The schema of what [`Serialize`] writes: each term's estimate or null under its key, the
/// power-law terms not resolved, and the Gauss–Markov σ's reason.
#[cfg(feature = "schema")]
impl schemars::JsonSchema for NoiseTerms {
    fn schema_name() -> std::borrow::Cow<'static, str> {
        "NoiseTerms".into()
    }

    fn json_schema(g: &mut schemars::SchemaGenerator) -> schemars::Schema {
        let mut properties = serde_json::Map::new();
        for term in Term::ALL {
            properties.insert(
                term.key().into(),
                g.subschema_for::<Option<Estimate>>().into(),
            );
        }
        properties.insert(
            "unresolved".into(),
            g.subschema_for::<Vec<Unresolved>>().into(),
        );
        properties.insert(
            "gauss_markov_unresolved".into(),
            g.subschema_for::<Option<Reason>>().into(),
        );
        let required: Vec<&String> = properties.keys().collect();
        schemars::json_schema!({
            "type": "object",
            "properties": properties,
            "required": required,
            "additionalProperties": false,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::allan::{oadev, TauGrid};
    use crate::analysis::identify::{identify, FitPlan, Identification};
    use crate::model::config::ArrayConfig;

    /// A Gauss–Markov record's identification: the fit resolves N, σ and τc and leaves the
    /// other power-law terms out with their reasons; the read-outs hold N, B and K.
    fn gauss_markov_identification() -> Identification {
        let cfg = ArrayConfig::from_json(
            r#"{"sample_rate_hz": 10, "duration_s": 20000, "gyros": 1, "seed": 3,
                "arw_deg_rt_h": 0.1, "gauss_markov_sigma_deg_h": 30, "gauss_markov_time_s": 40}"#,
        )
        .unwrap();
        let record = crate::sim::simulate(&cfg.validate().unwrap());
        let curve = oadev(record.channel(0), &TauGrid::Octave).unwrap();
        identify(&curve, &FitPlan::for_curve(&curve).unwrap()).unwrap()
    }

    #[test]
    fn the_json_keeps_the_published_keys_in_their_order() {
        // The keys `identify --json`, `analyse --json` and the page's analysis have always
        // written, in that order.
        assert_eq!(
            serde_json::to_string(&NoiseTerms::default()).unwrap(),
            r#"{"quantization_deg":null,"arw_deg_rt_h":null,"bias_instability_deg_h":null,"#
                .to_owned()
                + r#""rrw_deg_h_rt_h":null,"rate_ramp_deg_h2":null,"gauss_markov_sigma_deg_h":null,"#
                + r#""gauss_markov_time_s":null,"unresolved":[],"gauss_markov_unresolved":null}"#
        );
    }

    #[test]
    fn each_term_is_written_under_its_own_key() {
        // A record of N = 0.1 °/√h and a Gauss–Markov rate of σ = 30 °/h, τc = 40 s: each
        // value under its key is within 5 of its standard errors of the truth.
        let json = serde_json::to_value(gauss_markov_identification()).unwrap();
        for (key, truth) in [
            ("arw_deg_rt_h", 0.1),
            ("gauss_markov_sigma_deg_h", 30.0),
            ("gauss_markov_time_s", 40.0),
        ] {
            let e = &json["fit"][key];
            let z = (e["value"].as_f64().unwrap() - truth) / e["std_err"].as_f64().unwrap();
            assert!(z.abs() < 5.0, "{key}: {e}");
        }
        let listed = json["fit"]["unresolved"].as_array().unwrap();
        for u in listed {
            assert!(json["fit"][u["term"].as_str().unwrap()].is_null(), "{u}");
        }
        assert!(
            json["readout"]["rrw_deg_h_rt_h"]["value"].is_number(),
            "{json}"
        );
    }

    #[test]
    fn an_unresolved_gauss_markov_sigma_is_written_under_its_own_key() {
        let mut terms = gauss_markov_identification().fit;
        let sigma = *terms.get(Term::GaussMarkovSigma).unwrap();
        let reason = Reason::ModelInadequate {
            value: sigma.value,
            std_err: sigma.std_err,
            chi2_per_dof: 3.0,
            limit_per_dof: 2.0,
        };
        terms.set(Term::GaussMarkovSigma, Err(reason));
        terms.slots[Term::GaussMarkovTime as usize] = Slot::Absent;
        let json = serde_json::to_value(&terms).unwrap();
        assert_eq!(
            json["gauss_markov_unresolved"],
            serde_json::to_value(reason).unwrap()
        );
        assert!(json["gauss_markov_sigma_deg_h"].is_null(), "{json}");
        let power_law: Vec<Unresolved> = terms
            .unresolved()
            .filter(|u| u.term != Term::GaussMarkovSigma)
            .collect();
        assert_eq!(json["unresolved"], serde_json::to_value(power_law).unwrap());
    }
}
