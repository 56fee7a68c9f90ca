//! # gyroarray-bench
//!
//! The benchmarks of the core, written once for both places they run: `gyroarray-bench`
//! (natively, `tests/bench/native/`) and the bench page (inside WebAssembly in Chromium,
//! `tests/bench/web/` and `www/bench.html`). Both time the same [`Op`]s on the same
//! [`Workload`] with the same rule ([`measure`]); each side supplies only its [`Clock`], its
//! memory [`Probe`] and its input and output, so their times can be divided.

mod op;
mod timing;
mod workload;

pub use op::{Op, Unit, UnknownOp};
pub use timing::{measure, Clock, Measurement, Probe, MIN_BATCH_S, SLOW_REPEAT, SLOW_S, WARM_UP_S};
pub use workload::{bench_config, Workload, GYROS, RATE_HZ};

use serde_json::{json, Value};

/// The fields of a result row that both sides report: `op`, `samples` (per gyro; a preset
/// run's own), `gyros` (channels of raw data), `median_s`, `min_s`, `max_s`, `runs`,
/// `calls_per_run`, `unit` and `throughput` (per second, by [`Op::count`]). Each side adds
/// its memory fields (`row["field"] = …`).
pub fn row<M>(op: Op, samples: usize, m: &Measurement<M>) -> Value {
    let samples = op.preset_size().map_or(samples, |(_, s)| s);
    json!({
        "op": op.name(),
        "samples": samples,
        "gyros": op.channels(),
        "median_s": m.median_s,
        "runs": m.runs,
        "min_s": m.min_s,
        "max_s": m.max_s,
        "calls_per_run": m.calls_per_run,
        "unit": op.unit().as_str(),
        "throughput": op.count(samples).map(|c| c / m.median_s),
    })
}
