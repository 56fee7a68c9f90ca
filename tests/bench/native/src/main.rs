//! `gyroarray-bench`: wall time, throughput and peak memory of the core's operations at
//! several record lengths, and (`--compare FILE.npy`) Allan deviation and Welch PSD timed
//! on a given file for `tests/bench/compare.py`.
//!
//! The operations, their data and the timing rule are `gyroarray-bench`'s (the bench page
//! runs the same in wasm); this binary supplies the clock ([`Instant`]), the memory probe
//! and the report.
//!
//! Memory: a counting global allocator around [`System`](std::alloc::System) (installed in
//! this binary only, not in the shipped `gyroarray`) tracks the
//! live heap bytes and their peak, reset before each operation; the reported peak is the
//! operation's own data (the input it reads plus everything it allocates), compared with
//! the raw data it reads or produces (channels × samples × 8 bytes). The process's peak
//! resident set (VmHWM in /proc/self/status, reset through /proc/self/clear_refs) is
//! reported beside it; it also counts the inputs the benchmark holds for the other
//! operations.

use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::atomic::Ordering::Relaxed;
use std::time::Instant;

use clap::Parser;
use gyroarray::analysis::allan::{oadev, TauGrid};
use gyroarray::analysis::psd;
use gyroarray::io::choose::ColumnChoice;
use gyroarray::io::input::{load, LoadOptions};
use gyroarray_bench::{
    measure, row, Clock, Measurement, Op, Probe, Workload, MIN_BATCH_S, SLOW_REPEAT, SLOW_S,
};
use serde_json::{json, Value};

/// Time, throughput and peak memory of simulate, fuse, Allan, PSD and identify.
#[derive(Parser)]
#[command(name = "gyroarray-bench", version, about)]
struct Args {
    /// Samples per gyro, comma-separated (1e5 and 100000 both work).
    #[arg(long, value_delimiter = ',', value_parser = parse_size,
          default_value = "1e5,1e6,1e7")]
    sizes: Vec<usize>,
    /// Timed runs per operation (after 1 s of untimed runs); the median is reported.
    #[arg(long, default_value_t = 5)]
    repeat: usize,
    /// Only these operations, comma-separated (default: all).
    #[arg(long, value_delimiter = ',')]
    ops: Vec<Op>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
    /// Also write the JSON report to this file.
    #[arg(long)]
    save: Option<PathBuf>,
    /// Time oadev (octave grid) and welch (nperseg 256) on this file's first channel instead
    /// (.npy, or a CSV or EuRoC log).
    #[arg(long)]
    compare: Option<PathBuf>,
    /// Sample rate of the --compare file, Hz (needed for .npy and CSV without time).
    #[arg(long, requires = "compare")]
    rate: Option<f64>,
    /// With --compare: print the results (τ, ADEV, frequencies, PSD) as JSON, untimed.
    #[arg(long, requires = "compare")]
    check: bool,
    /// With --compare: the channels to read, as `gyroarray --columns` takes them (the first
    /// is timed).
    #[arg(long, requires = "compare", value_parser = |s: &str| s.parse::<ColumnChoice>())]
    columns: Option<ColumnChoice>,
}

fn parse_size(text: &str) -> Result<usize, String> {
    let v: f64 = text
        .trim()
        .parse()
        .map_err(|_| format!("'{text}' is not a number of samples"))?;
    if (3.0..=1e9).contains(&v) && v.fract() == 0.0 {
        Ok(v as usize)
    } else {
        Err(format!(
            "'{text}': give a whole number of samples from 3 to 1e9"
        ))
    }
}

mod alloc;

use alloc::{proc_status_bytes, reset_peaks, PEAK};

/// [`Instant`] since the benchmark started.
struct Wall(Instant);

impl Clock for Wall {
    fn now_s(&self) -> f64 {
        self.0.elapsed().as_secs_f64()
    }
    /// A nanosecond: a call this clock reads as 0 s is batched by the million.
    fn floor_s(&self) -> f64 {
        1e-9
    }
}

/// The counting allocator's peak over the first call, plus the input the operation reads
/// (held before it starts), and the process's VmHWM after it.
struct Heap {
    input_bytes: usize,
    live: usize,
}

/// What [`Heap`] reads.
struct HeapReading {
    peak_heap: usize,
    vm_hwm: Option<usize>,
}

impl Probe for Heap {
    type Reading = HeapReading;
    fn start(&mut self) {
        self.live = reset_peaks();
    }
    fn read(&mut self) -> HeapReading {
        HeapReading {
            peak_heap: PEAK.load(Relaxed) - self.live + self.input_bytes,
            vm_hwm: proc_status_bytes("VmHWM:"),
        }
    }
}

/// [`measure`] with the [`Heap`] probe, for an operation that reads `input_bytes`.
fn time(
    clock: &Wall,
    repeat: usize,
    input_bytes: usize,
    f: impl FnMut() -> f64,
) -> Measurement<HeapReading> {
    let mut heap = Heap {
        input_bytes,
        live: 0,
    };
    measure(clock, &mut heap, repeat, f)
}

// ---------------------------------------------------------------- the command

fn main() -> ExitCode {
    match run(&Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("gyroarray-bench: {message}");
            ExitCode::from(2)
        }
    }
}

fn run(args: &Args) -> Result<(), String> {
    if let Some(path) = &args.compare {
        return compare(path, args);
    }
    let ops = selected(&args.ops);
    let (fixed, scaled): (Vec<Op>, Vec<Op>) =
        ops.into_iter().partition(|op| op.preset_size().is_some());
    let mut rows: Vec<Value> = Vec::new();
    let mut emit = |row: Value, header: bool| {
        if !args.json {
            print_row(&row, header);
        }
        rows.push(row);
    };
    let clock = Wall(Instant::now());
    let input = |op: Op, samples| {
        if op.reads_input() {
            op.raw_bytes(samples)
        } else {
            0
        }
    };
    for &samples in args.sizes.iter().filter(|_| !scaled.is_empty()) {
        let w = Workload::new(samples)?;
        let mut pass_s = None;
        for (i, &op) in scaled.iter().enumerate() {
            let m = time(&clock, args.repeat, input(op, samples), || op.run(&w));
            if op == Op::Pass {
                pass_s = Some(m.median_s);
            }
            emit(row_json(op, samples, &m, op.tau_points(&w), pass_s), i == 0);
        }
    }
    for (i, &op) in fixed.iter().enumerate() {
        let m = time(&clock, args.repeat, input(op, 0), || op.run_fixed());
        emit(row_json(op, 0, &m, 0, None), i == 0);
    }
    let cpu = std::fs::read_to_string("/proc/cpuinfo").ok().and_then(|t| {
        let line = t.lines().find(|l| l.starts_with("model name"))?;
        Some(line.split_once(':')?.1.trim().to_string())
    });
    let report = json!({
        "cpu": cpu,
        "threads": std::thread::available_parallelism().map_or(0, |n| n.get()),
        "repeat": args.repeat,
        "slow_repeat": SLOW_REPEAT,
        "slow_s": SLOW_S,
        "min_batch_s": MIN_BATCH_S,
        "vm_hwm_bytes_at_end": proc_status_bytes("VmHWM:"),
        "results": rows,
    });
    let text = serde_json::to_string_pretty(&report).expect("json");
    if let Some(path) = &args.save {
        std::fs::write(path, format!("{text}\n"))
            .map_err(|e| format!("{}: {e}", path.display()))?;
    }
    if args.json {
        println!("{text}");
    }
    Ok(())
}

/// The operations named in `--ops` (all when empty), in the order of [`Op::ALL`].
fn selected(names: &[Op]) -> Vec<Op> {
    Op::ALL
        .into_iter()
        .filter(|op| names.is_empty() || names.contains(op))
        .collect()
}

/// The report's row: the fields both sides give, and the heap, VmHWM and Allan-per-τ ones.
fn row_json(
    op: Op,
    samples: usize,
    m: &Measurement<HeapReading>,
    n_tau: usize,
    pass_s: Option<f64>,
) -> Value {
    let raw = op.raw_bytes(samples);
    let peak = m.memory.peak_heap;
    let mut r = row(op, samples, m);
    r["raw_bytes"] = json!(raw);
    r["peak_heap_bytes"] = json!(peak);
    r["peak_over_raw"] = json!((raw > 0).then(|| peak as f64 / raw as f64));
    r["memory_target_met"] =
        json!((raw > 0).then_some(peak as f64 <= 1.5 * raw as f64 + 16.0 * MIB));
    r["vm_hwm_bytes"] = json!(m.memory.vm_hwm);
    r["n_tau"] = json!((n_tau > 0).then_some(n_tau));
    r["per_tau_vs_pass"] = json!(match (n_tau, pass_s) {
        (0, _) | (_, None) => None,
        (n, Some(p)) => Some(m.median_s / n as f64 / p),
    });
    r
}

const MIB: f64 = 1024.0 * 1024.0;

fn print_row(r: &Value, header: bool) {
    if header {
        println!("\noperation          samples     median    spread (min–max)    throughput  peak heap  /raw    VmHWM τ/pass");
    }
    let f = |k: &str| r[k].as_f64();
    let throughput = match (f("throughput"), r["unit"].as_str()) {
        (Some(t), Some("gyro-samples/s")) => format!("{:.1} M g-s/s", t / 1e6),
        (Some(t), _) => format!("{:.1} M s/s", t / 1e6),
        _ => "—".into(),
    };
    let opt = |v: Option<f64>, fmt: &dyn Fn(f64) -> String| v.map_or("—".into(), fmt);
    println!(
        "{:<16} {:>9} {:>10} {:>19} {:>13} {:>10} {:>5} {:>8} {:>6}",
        r["op"].as_str().unwrap_or(""),
        r["samples"],
        ms(f("median_s").unwrap_or(0.0)),
        format!(
            "{}–{}",
            ms(f("min_s").unwrap_or(0.0)),
            ms(f("max_s").unwrap_or(0.0))
        ),
        throughput,
        format!("{:.1} MiB", f("peak_heap_bytes").unwrap_or(0.0) / MIB),
        opt(f("peak_over_raw"), &|v| format!("{v:.2}")),
        opt(f("vm_hwm_bytes"), &|v| format!("{:.0} MiB", v / MIB)),
        opt(f("per_tau_vs_pass"), &|v| format!("{v:.2}")),
    );
}

fn ms(s: f64) -> String {
    if s < 1e-3 {
        format!("{:.1} µs", s * 1e6)
    } else {
        format!("{:.2} ms", s * 1e3)
    }
}

/// `--compare FILE [--rate R]`: oadev (octave) and welch (nperseg 256) on the file's first
/// chosen channel (an `.npy` file, or a CSV without time stamps, needs the rate). The file
/// is read whole, before anything is timed.
fn compare(path: &std::path::Path, args: &Args) -> Result<(), String> {
    let failed = |e: &dyn std::fmt::Display| format!("{}: {e}", path.display());
    let bytes = std::fs::read(path).map_err(|e| failed(&e))?;
    let opts = LoadOptions {
        columns: args.columns.clone().unwrap_or_default(),
        ..LoadOptions::new(args.rate, gyroarray::model::MAX_RECORD_VALUES)
    };
    let loaded = load(&bytes, &opts).map_err(|e| failed(&e))?;
    drop(bytes);
    for line in loaded.report.lines() {
        eprintln!("{}: {line}", path.display());
    }
    let rec = loaded.record;
    let y = rec.channel(0);
    let allan = || oadev(y, &TauGrid::Octave).map_err(|e| e.to_string());
    let welch = || psd::welch(y, None).map_err(|e| e.to_string());
    let report = if args.check {
        let (c, p) = (allan()?, welch()?);
        json!({"samples": y.len(), "oadev": {"tau": c.tau_s, "adev": c.adev},
               "welch": {"freq": p.freq_hz, "psd": p.psd}})
    } else {
        allan()?;
        welch()?;
        let clock = Wall(Instant::now());
        let timed = |f: &dyn Fn() -> f64| {
            let m = time(&clock, args.repeat, 8 * y.len(), f);
            json!({"median_s": m.median_s, "min_s": m.min_s, "max_s": m.max_s,
                   "runs": args.repeat, "peak_heap_bytes": m.memory.peak_heap})
        };
        let oadev_t = timed(&|| allan().map_or(f64::NAN, |c| c.adev[c.adev.len() - 1]));
        let welch_t = timed(&|| welch().map_or(f64::NAN, |p| p.psd[1]));
        json!({"samples": y.len(), "oadev": oadev_t, "welch": welch_t})
    };
    println!("{}", serde_json::to_string_pretty(&report).expect("json"));
    Ok(())
}
