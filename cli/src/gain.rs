//! `gyroarray gain`: the steady-state gain, its bandwidth and the combination weights.

use gyroarray::fusion;

use crate::io;

#[derive(clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    source: io::Source,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Include P(t) and K(t) for the first N iterations (Figure 2).
    #[arg(long, default_value_t = 0)]
    trace: usize,
}

pub(crate) fn run(args: &Args) -> Result<(), String> {
    let cfg = args.source.load()?;
    let model = cfg.validate().map_err(|e| e.to_string())?;
    let r = fusion::gain_report(&model, args.trace).map_err(|e| e.to_string())?;
    if args.json {
        say!(
            "{}",
            serde_json::to_string_pretty(&r).expect("report serializes")
        );
        return Ok(());
    }
    let n = model.gyros();
    say!(
        "Steady-state gain K_s ({} × {n}, row {} is ω):",
        n + 1,
        n + 1
    );
    for row in &r.gain {
        say!(
            "  {}",
            row.iter()
                .map(|v| format!("{v:>12.6e}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
    say!("{}", gyroarray::analysis::run::tables::gain(&r).text());
    Ok(())
}
