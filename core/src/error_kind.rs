//! What a refusal asks the user to change ([`ErrorKind`]), so that a form shows the message
//! beside the input at fault without reading the message: each error type that has such an
//! input says which through its `kind()` ([`crate::io::input::LoadError::kind`],
//! [`crate::analysis::AnalysisError::kind`], [`crate::reproduce::Figure4Error::kind`]).

/// The input a refusal names. Serialised as its [`ErrorKind::name`], the input's name in
/// the CLI's flags and the page's forms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// A log's sample rate: missing for a file that stores no time, not a positive number,
    /// or contradicted by the file's time stamps.
    SampleRate,
    /// The lower end of the noise terms' fit range.
    TauMin,
    /// Its upper end.
    TauMax,
    /// Figure 4's largest N.
    NMax,
    /// Figure 4's ρ values.
    Rhos,
    /// The RRW typed for the gyros whose RRW a record does not resolve.
    Rrw,
    /// The Monte Carlo's number of runs.
    Runs,
    /// The standard error the record-length planner is asked for.
    Precision,
    /// The number M of uncorrelated gyros an array is to match.
    M,
    /// The passport's filter rate.
    Rate,
    /// The passport's conservative level.
    Conservative,
}

/// What an input takes, for [`ErrorKind::read`].
enum Takes {
    /// A finite number above zero, in words with its unit.
    Positive(&'static str),
    /// Any finite number, in words.
    Number(&'static str),
    /// A whole number in a range.
    Whole(usize, usize),
}

impl ErrorKind {
    /// The input's name: `sample_rate`, `tau_min`, `tau_max`, `n_max`, `rhos`.
    pub fn name(self) -> &'static str {
        match self {
            ErrorKind::SampleRate => "sample_rate",
            ErrorKind::TauMin => "tau_min",
            ErrorKind::TauMax => "tau_max",
            ErrorKind::NMax => "n_max",
            ErrorKind::Rhos => "rhos",
            ErrorKind::Rrw => "rrw",
            ErrorKind::Runs => "runs",
            ErrorKind::Precision => "precision",
            ErrorKind::M => "m",
            ErrorKind::Rate => "rate",
            ErrorKind::Conservative => "conservative",
        }
    }

    /// The input named `name` ([`ErrorKind::name`]), if there is one.
    pub fn from_name(name: &str) -> Option<ErrorKind> {
        use ErrorKind::*;
        [
            SampleRate,
            TauMin,
            TauMax,
            NMax,
            Rhos,
            Rrw,
            Runs,
            Precision,
            M,
            Rate,
            Conservative,
        ]
        .into_iter()
        .find(|k| k.name() == name)
    }

    /// The number typed into this input (space around it ignored), as the CLI's flag and the
    /// page's field both read it: `Ok(None)` when it is empty and may be, else a message that
    /// names the input, what was typed and what it takes. What the number must be beyond its
    /// form (a τ range the curve holds, a ρ the model allows) the job that uses it says.
    ///
    /// # Errors
    /// Text that is not a number of the kind the input takes; an empty required input.
    pub fn read(self, text: &str) -> Result<Option<f64>, String> {
        use crate::analysis::correlation::{MAX_RUNS, MIN_RUNS};
        let (what, takes, optional) = match self {
            ErrorKind::SampleRate => (
                "sample rate",
                Takes::Positive("a positive number of Hz, or nothing for a file with time stamps"),
                true,
            ),
            ErrorKind::TauMin => (
                "shortest τ",
                Takes::Number("a number of seconds, or nothing"),
                true,
            ),
            ErrorKind::TauMax => (
                "longest τ",
                Takes::Number("a number of seconds, or nothing"),
                true,
            ),
            ErrorKind::NMax => ("largest N", Takes::Number("a whole number of gyros"), false),
            ErrorKind::Rhos => ("ρ", Takes::Number("a number"), false),
            ErrorKind::Rrw => (
                "RRW",
                Takes::Positive("a positive number of °/h^1.5, or nothing"),
                true,
            ),
            ErrorKind::Runs => ("runs", Takes::Whole(MIN_RUNS, MAX_RUNS), false),
            ErrorKind::Precision => (
                "standard error",
                Takes::Number("a number, e.g. 0.05 for 5 %"),
                false,
            ),
            ErrorKind::M => ("M", Takes::Number("a number of gyros"), false),
            ErrorKind::Rate => (
                "filter rate",
                Takes::Number("a number of Hz, or nothing"),
                true,
            ),
            ErrorKind::Conservative => (
                "conservative level",
                Takes::Number("a number, or nothing"),
                true,
            ),
        };
        let text = text.trim();
        if text.is_empty() && optional {
            return Ok(None);
        }
        let v = text.parse::<f64>().ok().filter(|v| v.is_finite());
        let (ok, allowed) = match takes {
            Takes::Positive(words) => (v.is_some_and(|v| v > 0.0), words.to_string()),
            Takes::Number(words) => (v.is_some(), words.to_string()),
            Takes::Whole(lo, hi) => (
                v.is_some_and(|v| v.fract() == 0.0 && v >= lo as f64 && v <= hi as f64),
                format!("a whole number from {lo} to {hi}"),
            ),
        };
        match (ok, text.is_empty()) {
            (true, _) => Ok(v),
            (false, true) => Err(format!("{what}: give {allowed}")),
            (false, false) => Err(format!("{what}: '{text}' is not allowed; give {allowed}")),
        }
    }
}

impl serde::Serialize for ErrorKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::ErrorKind::{self, *};
    use crate::analysis::correlation::{MAX_RUNS, MIN_RUNS};

    #[test]
    fn every_name_reads_back_to_its_input() {
        let all = [
            SampleRate,
            TauMin,
            TauMax,
            NMax,
            Rhos,
            Rrw,
            Runs,
            Precision,
            M,
            Rate,
            Conservative,
        ];
        for k in all {
            assert_eq!(ErrorKind::from_name(k.name()), Some(k));
        }
        let mut names: Vec<_> = all.iter().map(|k| k.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), all.len(), "two inputs share a name");
        assert_eq!(ErrorKind::from_name("sample rate"), None);
    }

    #[test]
    fn an_input_takes_its_kind_of_number_and_names_itself_otherwise() {
        assert_eq!(SampleRate.read(" 200 "), Ok(Some(200.0)));
        assert_eq!(SampleRate.read(""), Ok(None));
        assert_eq!(
            TauMin.read("-1e-3"),
            Ok(Some(-1e-3)),
            "the τ range's own check says more"
        );
        assert_eq!(Runs.read(&MIN_RUNS.to_string()), Ok(Some(MIN_RUNS as f64)));
        assert_eq!(Runs.read(&MAX_RUNS.to_string()), Ok(Some(MAX_RUNS as f64)));
        for (kind, text, named) in [
            (
                SampleRate,
                "0",
                "sample rate: '0' is not allowed; give a positive number of Hz",
            ),
            (SampleRate, "abc", "sample rate: 'abc'"),
            (SampleRate, "inf", "sample rate: 'inf'"),
            (
                Rrw,
                "-3",
                "RRW: '-3' is not allowed; give a positive number of °/h^1.5",
            ),
            (
                TauMax,
                "1 s",
                "longest τ: '1 s' is not allowed; give a number of seconds",
            ),
            (
                Runs,
                "2.5",
                "runs: '2.5' is not allowed; give a whole number from",
            ),
            (Runs, &(MAX_RUNS + 1).to_string(), "runs: '"),
            (Runs, "", "runs: give a whole number from"),
            (Precision, "", "standard error: give a number"),
            (M, "NaN", "M: 'NaN' is not allowed"),
        ] {
            let e = kind.read(text).expect_err(text);
            assert!(e.starts_with(named), "{kind:?} {text:?}: {e}");
        }
    }
}
