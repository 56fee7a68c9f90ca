//! What a refusal asks the user to change ([`ErrorKind`]), so that a form shows the message
//! beside the input at fault without reading the message: each error type that has such an
//! input says which through its `kind()` ([`crate::io::input::LoadError::kind`],
//! [`crate::analysis::AnalysisError::kind`], [`crate::reproduce::Figure4Error::kind`]).

crate::catalogue::catalogue! {
    /// The input a refusal names, or a number is typed into. Serialised as its name, the
    /// input's name in the page's forms; its label names it in messages.
    pub enum ErrorKind: "input" {
        /// Missing for a file that stores no time, not a positive number, or contradicted by
        /// the file's time stamps.
        SampleRate => "sample_rate", "sample rate";
        /// The lower end of the noise terms' fit range.
        TauMin => "tau_min", "shortest τ";
        /// The upper end of the noise terms' fit range.
        TauMax => "tau_max", "longest τ";
        /// Figure 4's.
        NMax => "n_max", "largest N";
        /// Figure 4's correlations.
        Rhos => "rhos", "ρ";
        /// The RRW typed, °/h/√h, for the gyros whose RRW a record does not resolve.
        Rrw => "rrw", "RRW";
        /// The Monte Carlo's number of runs.
        Runs => "runs", "runs";
        /// The record-length planner's.
        Precision => "precision", "standard error";
        /// The number of uncorrelated gyros an array is to match.
        M => "m", "M";
        /// The passport's.
        Rate => "rate", "filter rate";
        /// The passport's.
        Conservative => "conservative", "conservative level";
    }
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

use crate::Catalogue;

impl ErrorKind {
    /// The number typed into this input (space around it ignored), as the CLI's flag and the
    /// page's field both read it: `Ok(None)` when it is empty and may be, else a message that
    /// names the input, what was typed and what it takes. What the number must be beyond its
    /// form (a τ range the curve holds, a ρ the model allows) the job that uses it says.
    ///
    /// # Errors
    /// Text that is not a number of the kind the input takes; an empty required input.
    pub fn read(self, text: &str) -> Result<Option<f64>, String> {
        use crate::analysis::correlation::{MAX_RUNS, MIN_RUNS};
        let takes = match self {
            ErrorKind::SampleRate => {
                Takes::Positive("a positive number of Hz, or nothing for a file with time stamps")
            }
            ErrorKind::TauMin | ErrorKind::TauMax => {
                Takes::Number("a number of seconds, or nothing")
            }
            ErrorKind::NMax => Takes::Number("a whole number of gyros"),
            ErrorKind::Rhos => Takes::Number("a number"),
            ErrorKind::Rrw => Takes::Positive("a positive number of °/h/√h, or nothing"),
            ErrorKind::Runs => Takes::Whole(MIN_RUNS, MAX_RUNS),
            ErrorKind::Precision => Takes::Number("a number, e.g. 0.05 for 5 %"),
            ErrorKind::M => Takes::Number("a number of gyros"),
            ErrorKind::Rate => Takes::Number("a number of Hz, or nothing"),
            ErrorKind::Conservative => Takes::Number("a number, or nothing"),
        };
        let what = self.label();
        let optional = matches!(
            self,
            ErrorKind::SampleRate
                | ErrorKind::TauMin
                | ErrorKind::TauMax
                | ErrorKind::Rrw
                | ErrorKind::Rate
                | ErrorKind::Conservative
        );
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

#[cfg(test)]
mod tests {
    use super::ErrorKind::{self, *};
    use crate::analysis::correlation::{MAX_RUNS, MIN_RUNS};
    use crate::Catalogue;

    #[test]
    fn every_name_reads_back_to_its_input() {
        for &k in ErrorKind::ALL {
            assert_eq!(k.name().parse::<ErrorKind>(), Ok(k));
        }
        let mut names: Vec<_> = ErrorKind::ALL.iter().map(|k| k.name()).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), ErrorKind::ALL.len(), "two inputs share a name");
        assert!("sample rate".parse::<ErrorKind>().is_err());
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
                "RRW: '-3' is not allowed; give a positive number of °/h/√h",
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
