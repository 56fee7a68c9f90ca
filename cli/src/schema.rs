//! `gyroarray schema COMMAND`: the JSON Schema (2020-12) of what `COMMAND --json` prints,
//! generated from the core's types by schemars; the format's one description.

use gyroarray::analysis::allan::AllanCurve;
use gyroarray::analysis::channels::{Channels, Identified, Spectrum};
use gyroarray::analysis::correlation::Correlated;
use gyroarray::analysis::plan::ArrayPlan;
use gyroarray::analysis::run::RunAnalysis;
use gyroarray::fusion::theory::ArrayTheory;
use gyroarray::fusion::theory::RfCurve;
use gyroarray::fusion::GainReport;
use gyroarray::io::report::WithGaps;
use gyroarray::passport::tools::ToolFields;
use gyroarray::passport::Passport;
use gyroarray::reproduce::{Figure11, Figure2, Reproduction, Table1, Table5, Tables24};
use schemars::generate::SchemaSettings;
use schemars::{JsonSchema, Schema};

use gyroarray::Catalogue;

use crate::choice::Choice;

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
    /// `reproduce RESULT --json` (the result named after the command).
    Reproduce,
    /// `export --json`: the whole passport.
    Export,
    /// `export --to TOOL --json`: one tool's fields.
    ExportTool,
}

#[derive(clap::Args)]
pub(crate) struct Args {
    /// The command whose `--json` to describe.
    #[arg(value_enum)]
    command: Document,
    /// With `reproduce`: the result.
    #[arg(value_parser = Choice::<Reproduction>::new())]
    result: Option<Reproduction>,
}

/// The schema of `T`'s serialisation.
fn of<T: JsonSchema>() -> Schema {
    SchemaSettings::draft2020_12()
        .for_serialize()
        .into_generator()
        .into_root_schema_for::<T>()
}

/// The schema of `document` (of `result`, for `reproduce`).
///
/// # Errors
/// `reproduce` without its result.
pub(crate) fn schema(document: Document, result: Option<Reproduction>) -> Result<Schema, String> {
    Ok(match document {
        Document::Analyse => of::<WithGaps<RunAnalysis>>(),
        Document::Allan => of::<WithGaps<Channels<AllanCurve>>>(),
        Document::Identify => of::<WithGaps<Channels<Identified>>>(),
        Document::Psd => of::<WithGaps<Channels<Spectrum>>>(),
        Document::Correlate => of::<WithGaps<Correlated>>(),
        Document::Theory => of::<ArrayTheory>(),
        Document::Plan => of::<ArrayPlan>(),
        Document::Gain => of::<GainReport>(),
        Document::Reproduce => match result {
            Some(Reproduction::Table1) => of::<Table1>(),
            Some(Reproduction::Table5) => of::<Table5>(),
            Some(Reproduction::Tables2To4) => of::<Tables24>(),
            Some(Reproduction::Figure4) => of::<Vec<RfCurve>>(),
            Some(Reproduction::Figure11) => of::<Figure11>(),
            Some(Reproduction::Figure2) => of::<Figure2>(),
            None => {
                let names: Vec<&str> = Reproduction::ALL.iter().map(|r| r.name()).collect();
                return Err(format!(
                    "schema reproduce: name the result: one of {}",
                    names.join(", ")
                ));
            }
        },
        Document::Export => of::<Passport>(),
        Document::ExportTool => of::<ToolFields>(),
    })
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    say!(
        "{}",
        serde_json::to_string_pretty(&schema(args.command, args.result)?)
            .expect("a schema serializes")
    );
    Ok(())
}
