//! `gyroarray theory`: drift of the combined gyro from eq. (27) or 1/(1ᵀQ_b⁻¹1).

use std::path::PathBuf;

use gyroarray::model::presets::Preset;
use gyroarray::{fusion::theory, units};

use crate::choice::Choice;
use crate::io;

#[derive(clap::Args)]
pub(crate) struct Args {
    /// Number of gyros (with --rho).
    #[arg(long, requires = "rho", conflicts_with_all = ["config", "preset"])]
    gyros: Option<usize>,
    /// Constant correlation of the RRW noises (with --gyros).
    #[arg(long, requires = "gyros", allow_hyphen_values = true)]
    rho: Option<f64>,
    /// Single-gyro RRW (°/h/√h) with --gyros/--rho; 1 gives the relative variance.
    #[arg(long, default_value_t = 1.0)]
    rrw: f64,
    /// Config file: the full RRW covariance of its array.
    #[arg(long, conflicts_with = "preset")]
    config: Option<PathBuf>,
    /// A named preset.
    #[arg(long, value_parser = Choice::<Preset>::new())]
    preset: Option<Preset>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let qb = match (args.gyros, args.rho) {
        (Some(n), Some(rho)) => {
            if !(args.rrw.is_finite() && args.rrw > 0.0) {
                return Err(format!(
                    "--rrw: {} is not allowed; it must be a positive RRW in °/h/√h",
                    args.rrw
                ));
            }
            let k = units::rrw_to_internal(args.rrw);
            theory::constant_rho_matrix(k * k, n, rho).map_err(|e| format!("--gyros/--rho: {e}"))?
        }
        _ => {
            if args.config.is_none() && args.preset.is_none() {
                return Err("give --gyros N --rho R, or --config FILE, or --preset NAME".into());
            }
            let cfg = io::load_config(args.config.as_deref(), args.preset)?;
            cfg.validate().map_err(|e| e.to_string())?.rrw_covariance()
        }
    };
    let t = theory::array_theory(&qb).map_err(|e| e.to_string())?;
    if args.json {
        say!("{}", serde_json::to_string_pretty(&t).expect("json"));
    } else {
        say!("gyros: {}", t.gyros);
        say!(
            "D_vg: {:.6e} (°/h/√h)², virtual gyro RRW {:.6} °/h/√h",
            t.d_vg_deg2_h3,
            t.rrw_vg_deg_h_rt_h
        );
        say!(
            "drift reduction factor RF: {:.4} (against the best gyro: {:.4})",
            t.rf,
            t.rf_vs_best
        );
        say!("optimal weights: {}", weights(&t.weights));
        say!(
            "positive-definite range of a constant ρ: {:.6} < ρ < 1",
            t.rho_min.unwrap_or(f64::NEG_INFINITY)
        );
    }
    Ok(())
}

/// The optimal weights, four decimals each (`gyroarray theory` and `gyroarray gain`).
pub(crate) fn weights(w: &[f64]) -> String {
    let w: Vec<String> = w.iter().map(|w| format!("{w:.4}")).collect();
    w.join(", ")
}
