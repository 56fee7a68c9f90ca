//! File input and output for the subcommands.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use gyroarray::format::Surface;
use gyroarray::model::config::ArrayConfig;
use gyroarray::model::presets::Preset;

use crate::choice::Choice;

/// Reads a text file, with an error that names it.
pub(crate) fn read_text(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// `--config FILE | --preset NAME`, exactly one (clap checks), for the commands that take a
/// whole array.
#[derive(clap::Args)]
#[group(required = true, multiple = false)]
pub(crate) struct Source {
    /// Config file (JSON, see README).
    #[arg(long)]
    pub config: Option<std::path::PathBuf>,
    /// A named preset (`gyroarray preset NAME` prints its config).
    #[arg(long, value_parser = Choice::<Preset>::new())]
    pub preset: Option<Preset>,
}

impl Source {
    /// The config it names.
    pub(crate) fn load(&self) -> Result<ArrayConfig, String> {
        load_config(self.config.as_deref(), self.preset)
    }
}

/// The config from `--config FILE` or `--preset NAME`.
pub(crate) fn load_config(
    config: Option<&Path>,
    preset: Option<Preset>,
) -> Result<ArrayConfig, String> {
    match (config, preset) {
        (Some(path), _) => ArrayConfig::from_json(&read_text(path)?)
            .map_err(|e| format!("{}: {e}", path.display())),
        (None, Some(preset)) => Ok(preset.config()),
        (None, None) => Err("give --config FILE or --preset NAME".into()),
    }
}

/// A buffered writer to `path`, or to stdout when `path` is `None` or `-`.
pub(crate) fn output(path: Option<&Path>) -> Result<Box<dyn Write>, String> {
    match path {
        Some(p) if p != Path::new("-") => {
            let f = File::create(p).map_err(|e| format!("{}: {e}", p.display()))?;
            Ok(Box::new(BufWriter::with_capacity(1 << 20, f)))
        }
        _ => Ok(Box::new(BufWriter::with_capacity(
            1 << 20,
            io::stdout().lock(),
        ))),
    }
}

/// Maps a write error to a message; a closed pipe (`| head`) is not an error.
pub(crate) fn write_err(e: io::Error) -> String {
    format!("writing output: {e}")
}

/// Writes one line to stdout, in the CLI's words ([`Surface::Cli`]). A closed pipe (`gyroarray
/// … | head`) ends the program quietly with success; any other write error with exit code 2.
pub(crate) fn say(args: std::fmt::Arguments<'_>) {
    let text = args.to_string();
    let mut out = io::stdout().lock();
    let line = Surface::Cli.render(&text);
    if let Err(e) = out
        .write_all(line.as_bytes())
        .and_then(|_| out.write_all(b"\n"))
    {
        if e.kind() == io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("gyroarray: {}", write_err(e));
        std::process::exit(2);
    }
}
