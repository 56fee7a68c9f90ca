//! Named choices that users pick by name: the presets ([`crate::model::presets::Preset`]), the
//! paper's results ([`crate::reproduce::Reproduction`]), the fusion methods
//! ([`crate::fusion::FusionMethod`]) and the correlation estimators
//! ([`crate::analysis::correlation::CorrelationMethod`]).
//!
//! Each is an enum listing every entry once in [`Catalogue::ALL`], with a stable
//! [`Catalogue::name`] (what the CLI and the page's URLs and buttons use) and a
//! [`Catalogue::label`] for people. `FromStr` reads a name and refuses anything else with an
//! [`UnknownName`] that lists the names allowed; `Display` writes the name; serde writes it as
//! a string. The CLI builds its choices and their help from the same lists, and the page gets
//! them through the glue.

/// A closed list of named choices.
pub trait Catalogue: Copy + Eq + 'static {
    /// What one entry is called in messages: "preset", "method", …
    const KIND: &'static str;
    /// Every entry, in the order they are offered.
    const ALL: &'static [Self];
    /// The entry's stable name (CLI argument, URL value, button id).
    fn name(self) -> &'static str;
    /// A short description for people.
    fn label(self) -> &'static str;
}

/// A name that is not in a catalogue.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("'{given}' is not a {kind}; choose one of {}", .allowed.join(", "))]
pub struct UnknownName {
    /// What was looked for ([`Catalogue::KIND`]).
    pub(crate) kind: &'static str,
    /// The name given.
    pub(crate) given: String,
    /// The names allowed.
    pub(crate) allowed: Vec<&'static str>,
}

/// The entry of `T` named `name`.
///
/// ```
/// use gyroarray::catalogue::{parse, Catalogue};
/// use gyroarray::fusion::FusionMethod;
/// assert_eq!(parse::<FusionMethod>("olc"), Ok(FusionMethod::Optimal));
/// let e = parse::<FusionMethod>("median").unwrap_err();
/// assert_eq!(e.to_string(), "'median' is not a method; choose one of kalman, kalman-tv, olc, mean");
/// ```
///
/// # Errors
/// [`UnknownName`] for a name not in [`Catalogue::ALL`].
pub fn parse<T: Catalogue>(name: &str) -> Result<T, UnknownName> {
    T::ALL
        .iter()
        .copied()
        .find(|e| e.name() == name)
        .ok_or_else(|| UnknownName {
            kind: T::KIND,
            given: name.to_string(),
            allowed: T::ALL.iter().map(|e| e.name()).collect(),
        })
}

/// Declares a catalogue enum: its variants, each with its name and label (also its doc),
/// deriving `Clone, Copy, Debug, PartialEq, Eq, Hash`, with [`Catalogue`] (`ALL` in the order
/// given) and the [`name_traits`].
macro_rules! catalogue {
    ($(#[$m:meta])* $vis:vis enum $t:ident: $kind:literal {
        $($(#[$vm:meta])* $v:ident => $name:literal, $label:literal;)*
    }) => {
        $(#[$m])*
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        $vis enum $t {
            $($(#[$vm])* #[doc = $label] $v,)*
        }
        impl $crate::catalogue::Catalogue for $t {
            const KIND: &'static str = $kind;
            const ALL: &'static [$t] = &[$($t::$v),*];
            fn name(self) -> &'static str {
                match self {
                    $($t::$v => $name,)*
                }
            }
            fn label(self) -> &'static str {
                match self {
                    $($t::$v => $label,)*
                }
            }
        }
        $crate::catalogue::name_traits!($t);
    };
}
pub(crate) use catalogue;

/// `FromStr` (by [`parse`]), `Display` (the name) and `Serialize` (the name as a string) for
/// a type that implements [`Catalogue`].
macro_rules! name_traits {
    ($t:ty) => {
        impl core::str::FromStr for $t {
            type Err = $crate::catalogue::UnknownName;
            fn from_str(name: &str) -> Result<Self, Self::Err> {
                $crate::catalogue::parse(name)
            }
        }
        impl core::fmt::Display for $t {
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                f.write_str($crate::catalogue::Catalogue::name(*self))
            }
        }
        impl serde::Serialize for $t {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str($crate::catalogue::Catalogue::name(*self))
            }
        }
        /// One of the catalogue's names, as serialised.
        #[cfg(feature = "schema")]
        impl schemars::JsonSchema for $t {
            fn schema_name() -> std::borrow::Cow<'static, str> {
                stringify!($t).into()
            }
            fn json_schema(_: &mut schemars::SchemaGenerator) -> schemars::Schema {
                let names: Vec<&str> = <$t as $crate::catalogue::Catalogue>::ALL
                    .iter()
                    .map(|e| $crate::catalogue::Catalogue::name(*e))
                    .collect();
                schemars::json_schema!({"type": "string", "enum": names})
            }
        }
    };
}
pub(crate) use name_traits;

/// Checks that the names of `T` are distinct and that each parses back to its entry.
#[cfg(test)]
pub(crate) fn check_round_trip<T: Catalogue + core::fmt::Debug>() {
    for (i, &e) in T::ALL.iter().enumerate() {
        assert_eq!(parse::<T>(e.name()), Ok(e), "{e:?}");
        assert!(!e.label().is_empty(), "{e:?} has no label");
        for &other in &T::ALL[..i] {
            assert_ne!(e.name(), other.name(), "{e:?} and {other:?} share a name");
        }
    }
    let bad = parse::<T>("no-such-name").unwrap_err();
    assert_eq!(bad.kind, T::KIND);
    assert_eq!(bad.allowed.len(), T::ALL.len());
    assert!(
        bad.to_string().starts_with("'no-such-name' is not a "),
        "{bad}"
    );
}
