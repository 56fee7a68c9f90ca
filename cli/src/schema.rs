//! `gyroarray schema COMMAND`: the JSON Schema (2020-12) of what `COMMAND --json` prints,
//! generated from the core's types by schemars; the format's one description.

use gyroarray::analysis::allan::AllanCurve;
use gyroarray::analysis::channels::{Channels, Identified, Spectrum};
use gyroarray::analysis::correlation::Correlated;
use gyroarray::analysis::plan::ArrayPlan;
use gyroarray::analysis::run::RunAnalysis;
use gyroarray::fusion::theory::ArrayTheory;
use gyroarray::fusion::GainReport;
use gyroarray::io::report::WithGaps;
use schemars::generate::SchemaSettings;
use schemars::{JsonSchema, Schema};

/// The commands whose `--json` has a schema.
#[derive(Clone, Copy, clap::ValueEnum)]
pub(crate) enum Document {
    /// `analyse --json`: the run's analysis with the read's gaps (the page's
    /// `view.analysis` is its `RunAnalysis`).
    Analyse,
    /// `allan --json`.
    Allan,
    /// `identify --json`.
    Identify,
    /// `psd --json`.
    Psd,
    /// `correlate --json`.
    Correlate,
    /// `theory --json`.
    Theory,
    /// `plan --json`.
    Plan,
    /// `gain --json`.
    Gain,
}

#[derive(clap::Args)]
pub(crate) struct Args {
    /// The command whose `--json` to describe.
    #[arg(value_enum)]
    command: Document,
}

/// The schema of `T`'s serialisation.
fn of<T: JsonSchema>() -> Schema {
    SchemaSettings::draft2020_12()
        .for_serialize()
        .into_generator()
        .into_root_schema_for::<T>()
}

/// The schema of `document`.
pub(crate) fn schema(document: Document) -> Schema {
    match document {
        Document::Analyse => of::<WithGaps<RunAnalysis>>(),
        Document::Allan => of::<WithGaps<Channels<AllanCurve>>>(),
        Document::Identify => of::<WithGaps<Channels<Identified>>>(),
        Document::Psd => of::<WithGaps<Channels<Spectrum>>>(),
        Document::Correlate => of::<WithGaps<Correlated>>(),
        Document::Theory => of::<ArrayTheory>(),
        Document::Plan => of::<ArrayPlan>(),
        Document::Gain => of::<GainReport>(),
    }
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    say!(
        "{}",
        serde_json::to_string_pretty(&schema(args.command)).expect("a schema serializes")
    );
    Ok(())
}
