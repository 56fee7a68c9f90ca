//! `gyroarray fuse`: one virtual-gyro series from an array's record.

use gyroarray::error_kind::ErrorKind;
use std::io::Write;
use std::path::PathBuf;

use gyroarray::fusion::{self, FusionMethod};

use crate::choice::Choice;
use crate::{data, io};

#[derive(clap::Args)]
pub(crate) struct Args {
    /// The array's record: CSV (time_s, gyro columns) or .npy (needs --rate).
    data: PathBuf,
    /// Config giving the array's noise model and filter tuning.
    #[arg(long)]
    config: PathBuf,
    /// How to fuse the gyros.
    #[arg(long, default_value = "kalman", value_parser = Choice::<FusionMethod>::new())]
    method: FusionMethod,
    /// Sample rate (Hz) of a file without a time column (default: the config's).
    #[arg(long, value_parser = crate::choice::typed(ErrorKind::SampleRate))]
    rate: Option<f64>,
    /// Output CSV (stdout when omitted or '-').
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    read: data::ReadArgs,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let cfg = io::load_config(Some(&args.config), None)?;
    let model = cfg
        .validate()
        .map_err(|e| format!("{}: {e}", args.config.display()))?;
    // A file without time stamps is taken at --rate, else at the config's rate.
    let rec = data::load_record(
        &args.data,
        args.rate,
        Some(model.sample_rate_hz()),
        &args.read,
    )?
    .record;
    data::check_fits(&args.data, &rec, &model)?;
    let omega = fusion::fuse(&model, args.method.combiner(), &rec).map_err(|e| e.to_string())?;
    let mut text = String::with_capacity(omega.len() * 48);
    text.push_str("time_s,virtual_gyro\n");
    for (k, w) in omega.iter().enumerate() {
        text.push_str(&format!("{},{w}\n", rec.time_s(k)));
    }
    let mut out = io::output(args.out.as_deref())?;
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(io::write_err)
}
