//! `gyroarray export`: a noise model (identified from a log, typed in a config, or read off
//! a datasheet) as the file a tool reads, or its whole passport.

use gyroarray::error_kind::ErrorKind;
use std::path::{Path, PathBuf};

use gyroarray::analysis::run::{self, ModelChoice};
use gyroarray::format::{sig, Surface};
use gyroarray::io::choose::{ColumnChoice, ColumnRef};
use gyroarray::io::log::Sensor;
use gyroarray::model::config::sqrt_q_omega_or_default;
use gyroarray::passport::from_log::{self, json, Outputs};
use gyroarray::passport::{
    datasheet, tables, tools, Coefficient, ImuModel, Origin, Passport, PassportOptions,
    SensorModel, Tool,
};

use crate::data;
use crate::io;

/// What to write.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Target {
    /// One tool's file.
    Tool(Tool),
    /// Every term and every tool's field.
    Passport,
}

fn parse_target(s: &str) -> Result<Target, String> {
    if s.trim() == "passport" {
        return Ok(Target::Passport);
    }
    s.parse().map(Target::Tool)
}

#[derive(clap::Args)]
#[group(id = "model", required = true, multiple = false, args = ["data", "config", "datasheet"])]
pub(crate) struct Args {
    /// A static log to identify the terms from (any format the analysis commands read).
    data: Option<PathBuf>,
    /// The gyro output of DATA to describe: a channel, kalman, olc or mean, by name or by
    /// its number in the list on stderr; default the first channel.
    #[arg(long, requires = "data")]
    gyro: Option<String>,
    /// A config file (JSON): the first gyro's terms, as typed in.
    #[arg(long)]
    config: Option<PathBuf>,
    /// A datasheet file (JSON; see README, "Noise parameters for other tools").
    #[arg(long)]
    datasheet: Option<PathBuf>,
    /// kalibr, vins, matlab, gnss-ins-sim, ros-cov, or passport (every term and field).
    #[arg(long, value_parser = parse_target)]
    to: Target,
    /// The rate the filter runs at (Hz); default the log's (the config's, the datasheet's).
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::Rate))]
    rate: Option<f64>,
    /// Sample rate (Hz) of a DATA file that stores no time (.npy, CSV without a time column).
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::SampleRate))]
    log_rate: Option<f64>,
    /// The accelerometer channel (a name or 1-based number); default the one on the gyro's
    /// axis.
    #[arg(long, value_parser = parse_columns)]
    accel_columns: Option<ColumnChoice>,
    /// Raise each estimated term to its one-sided upper confidence bound at this level
    /// (e.g. 0.95); the level is written in the file.
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::Conservative))]
    conservative: Option<f64>,
    /// Print JSON (the tool's fields, or the whole passport) instead of the file.
    #[arg(long)]
    json: bool,
    /// Output file (stdout when omitted or '-').
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    read: data::ReadArgs,
}

fn parse_columns(s: &str) -> Result<ColumnChoice, String> {
    s.parse()
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let (model, default_rate) = model(args)?;
    let opts = PassportOptions {
        rate_hz: args.rate.or(default_rate),
        conservative: args.conservative,
    };
    let p = Passport::new(&model, &opts).map_err(|e| e.to_string())?;
    let text = match (args.to, args.json) {
        (Target::Passport, true) => json(&p),
        (Target::Tool(t), true) => json(p.tool(t)),
        (Target::Passport, false) => render(&p),
        (Target::Tool(t), false) => tools::file(&p, t),
    };
    let mut out = io::output(args.out.as_deref())?;
    let text = Surface::Cli.render(&text);
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(io::write_err(e)),
        _ => Ok(()),
    }
}

/// The model the arguments name, and the rate it implies.
fn model(args: &Args) -> Result<(ImuModel, Option<f64>), String> {
    if let Some(path) = &args.datasheet {
        let d = datasheet::read(&io::read_text(path)?)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        return Ok((d.model, d.rate_hz));
    }
    if let Some(path) = &args.config {
        return from_config(path);
    }
    let path = args.data.as_deref().expect("clap requires one source");
    from_log(path, args)
}

fn from_config(path: &Path) -> Result<(ImuModel, Option<f64>), String> {
    let cfg = io::load_config(Some(path), None)?;
    let m = cfg
        .validate()
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let given = |v: f64| (v > 0.0).then(|| Coefficient::given(v));
    let mut missing = Vec::new();
    let (n, b, k) = (
        given(m.arw()[0]),
        given(m.bias_instability()[0]),
        given(m.rrw()[0]),
    );
    for (what, c) in [
        ("angle random walk", n),
        ("bias instability", b),
        ("rate random walk", k),
    ] {
        if c.is_none() {
            missing.push(format!("{what}: zero in the config (absent)"));
        }
    }
    if m.gyros() > 1 {
        missing.push(format!(
            "the config describes {} gyros; these are gyro 1's terms",
            m.gyros()
        ));
    }
    let gyro = SensorModel {
        sensor: Sensor::Gyro,
        channel: "gyro 1".into(),
        white: n,
        bias_instability: b,
        bias_instability_tau_s: None,
        random_walk: k,
        missing,
    };
    let rate = m.sample_rate_hz();
    Ok((
        ImuModel {
            origin: Origin::Config(path.display().to_string()),
            gyro: Some(gyro),
            accel: None,
            log_rate_hz: Some(rate),
        },
        Some(rate),
    ))
}

fn from_log(path: &Path, args: &Args) -> Result<(ImuModel, Option<f64>), String> {
    let gyros = data::load_record(path, args.log_rate, None, &args.read)?;
    let choice = ModelChoice::Identify {
        sqrt_q_omega_deg_h_rt_s: sqrt_q_omega_or_default(None),
        typed_rrw_deg_h_rt_h: None,
    };
    let run = run::analyse(&gyros.record, choice).map_err(|e| e.to_string())?;
    let origin = Origin::Log(path.display().to_string());
    let mut outputs =
        Outputs::of_run(origin, &run, Vec::new()).ok_or("the record has no channel")?;
    let k = match &args.gyro {
        Some(g) => outputs.find(g)?,
        None => 0,
    };
    let ids: Vec<String> = (outputs.gyros.iter().enumerate())
        .map(|(i, g)| format!("{} {}", i + 1, g.id))
        .collect();
    eprintln!(
        "{}: gyro outputs: {}; the files describe {}",
        path.display(),
        ids.join(", "),
        outputs.gyros[k].id
    );
    let axis_of = &outputs.gyros[k].axis_of;
    let on_axis =
        from_log::accel_channels_for(&gyros.report.channels, std::slice::from_ref(axis_of));
    drop(gyros);
    let listed = (!on_axis.is_empty())
        .then(|| ColumnChoice::Listed(on_axis.into_iter().map(ColumnRef::Name).collect()));
    let accel_read = data::ReadArgs {
        columns: args.accel_columns.clone().or(listed),
        units: None,
        ..args.read.clone()
    };
    match data::load_as(
        path,
        args.log_rate,
        None,
        &accel_read,
        Sensor::Accelerometer,
    ) {
        Ok(d) => {
            let a = from_log::log_accel(&d.record, axis_of).map_err(|e| e.to_string())?;
            eprintln!(
                "{}: accelerometer {} ({} Hz) analysed in m/s²",
                path.display(),
                a.model.channel,
                sig(d.record.sample_rate_hz(), 6)
            );
            outputs.accels.push(a.model);
        }
        Err(e) if args.accel_columns.is_none() => {
            eprintln!(
                "{}: no accelerometer terms ({})",
                path.display(),
                Surface::Cli.render(&e)
            );
        }
        Err(e) => return Err(e),
    }
    Ok((outputs.model(k), None))
}

/// The passport as text: the page's tables of its terms and of every tool's fields.
fn render(p: &Passport) -> String {
    let mut out = tables::terms(p).text();
    out.push('\n');
    out += &tables::tools(p).text();
    for c in &p.caveats {
        out += &format!("\nnote: {c}\n");
    }
    out
}
