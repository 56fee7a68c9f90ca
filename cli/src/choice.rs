//! The core's catalogues ([`Catalogue`]: presets, results, methods) as clap arguments: clap
//! parses the value, refuses an unknown one with the list of names, and generates the help
//! (the names, and each one's label under `--help`) from the catalogue itself.

use std::ffi::OsStr;
use std::marker::PhantomData;

use clap::builder::{PossibleValue, PossibleValuesParser, TypedValueParser};
use gyroarray::Catalogue;

/// A clap value parser for the entries of catalogue `T`: `#[arg(value_parser =
/// Choice::<T>::new())]` on a field of type `T`.
pub(crate) struct Choice<T>(PhantomData<fn() -> T>);

impl<T> Clone for Choice<T> {
    fn clone(&self) -> Self {
        Choice(PhantomData)
    }
}

impl<T: Catalogue> Choice<T> {
    pub(crate) fn new() -> Self {
        Choice(PhantomData)
    }

    fn values() -> impl Iterator<Item = PossibleValue> {
        T::ALL
            .iter()
            .map(|e| PossibleValue::new(e.name()).help(e.label()))
    }
}

impl<T: Catalogue + Send + Sync> TypedValueParser for Choice<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<T, clap::Error> {
        // clap's own check gives its usual message, with the names allowed.
        let name = PossibleValuesParser::new(Self::values()).parse_ref(cmd, arg, value)?;
        Ok(*T::ALL
            .iter()
            .find(|e| e.name() == name)
            .expect("the parser accepts only the catalogue's names"))
    }

    fn possible_values(&self) -> Option<Box<dyn Iterator<Item = PossibleValue> + '_>> {
        Some(Box::new(Self::values()))
    }
}

/// A clap value parser for a number read by the core's rule for the page's input of the same
/// meaning ([`ErrorKind::read`]): `#[arg(value_parser = typed(ErrorKind::SampleRate))]`, so
/// the flag and the field refuse the same text with the same message.
pub(crate) fn typed(
    kind: gyroarray::error_kind::ErrorKind,
) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    move |text| {
        kind.read(text)?
            .ok_or_else(|| format!("{}: give a value, or leave the flag out", kind.name()))
    }
}
