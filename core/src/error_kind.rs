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
        }
    }
}

impl serde::Serialize for ErrorKind {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name())
    }
}
