//! Invariants of the core's input readers, shared by the fuzz targets in `tests/fuzz/` and
//! their replay under `cargo test` (`tests/fuzz_replay.rs`), which both include this file
//! with `#[path]`.
//!
//! Each target's `check_*` function takes the fuzzer's bytes, decodes them the same way on
//! both sides, and panics when an invariant is broken:
//! - no panic inside the core;
//! - on `Ok`, a record has at least one channel, every channel (and the true rate) has the
//!   same length ≥ 2, every value is finite, and the sample rate is positive and finite;
//! - on `Err`, the message (`Display`) is not empty.
//!
//! Input layout (the first bytes choose the options, the rest is the file):
//! - `fuzz_csv`: `[time column, non-finite rows and stamp order, sample rate, limit, units
//!   and columns]` then the CSV text (lossy UTF-8). Besides the record's invariants: the
//!   text read from a source that hands over one byte at a time gives the same result as
//!   the text in memory, and the report's gaps are the record's;
//! - `fuzz_npy`: `[sample rate, limit]` then the `.npy` bytes;
//! - `fuzz_allan`: `[τ₀, grid, sample form]`, then grid parameters and samples as
//!   [`Reader`] reads them (see [`check_allan`]);
//! - `fuzz_config`: `[mode, limit]`, then for mode 0 the JSON text, for mode 1 bytes that
//!   [`Reader`] turns into an [`ArrayConfig`] field by field (so the fuzzer reaches
//!   validated configs and the simulation, which random JSON rarely does);
//! - `fuzz_mcap`, `fuzz_db3`, `fuzz_rosbag`, `fuzz_ulog`: `[topic choice, limit, piece size]`, then the
//!   file (see `fuzz_binlog.rs`, which also states their invariants).
//!
//! Options are indices into small tables (taken modulo their length) so that a seed file is
//! easy to write by hand and its meaning is plain.

use gyroarray::analysis::allan::TauGrid;
use gyroarray::io::choose::ColumnChoice;
use gyroarray::io::log::Unit;
use gyroarray::io::options::{LoadOptions, NonFinite, StampOrder, TimeColumn};
use gyroarray::model::config::{ArrayConfig, Correlation, FilterConfig, InputProfile, PerGyro};
use gyroarray::model::{rho_range, MAX_GYROS, MAX_RECORD_VALUES, PAGE_MAX_RECORD_VALUES};
use gyroarray::record::Record;

/// Validated configs up to this many values (gyros × samples) are also simulated.
pub(crate) const SIMULATE_MAX_VALUES: usize = 20_000;

#[path = "fuzz_binlog.rs"]
mod binlog;

pub(crate) use binlog::{check_db3, check_mcap, check_rosbag, check_ulog};

/// A target's check: panics when an invariant breaks on these bytes.
pub(crate) type Check = fn(&[u8]);

/// Each target's name (its corpus folder) and check.
pub(crate) const TARGETS: [(&str, Check); 8] = [
    ("fuzz_csv", check_csv),
    ("fuzz_npy", check_npy),
    ("fuzz_config", check_config),
    ("fuzz_allan", check_allan),
    ("fuzz_mcap", check_mcap),
    ("fuzz_db3", check_db3),
    ("fuzz_rosbag", check_rosbag),
    ("fuzz_ulog", check_ulog),
];

/// The `TimeColumn` choices of `fuzz_csv`'s first byte.
pub(crate) const TIME_COLUMNS: [TimeColumn; 3] =
    [TimeColumn::Auto, TimeColumn::First, TimeColumn::Absent];

/// The `NonFinite` choices, from `fuzz_csv`'s first byte divided by 3.
pub(crate) const NON_FINITE: [NonFinite; 2] = [NonFinite::Reject, NonFinite::DropRows];

/// The `StampOrder` choices, from `fuzz_csv`'s first byte divided by 6.
pub(crate) const STAMP_ORDER: [StampOrder; 2] = [StampOrder::Refuse, StampOrder::DropRows];

/// The unit overrides, from `fuzz_csv`'s fourth byte.
pub(crate) const UNITS: [Option<Unit>; 4] = [
    None,
    Some(Unit::DegPerS),
    Some(Unit::RadPerS),
    Some(Unit::MilliDegPerS),
];

/// The `--columns` lists, from `fuzz_csv`'s fourth byte divided by 4 (names the dictionary
/// offers, numbers, and one of each).
pub(crate) const COLUMNS: [&str; 6] = ["", "1", "2,1", "w_RS_S_x", "gyro_1,3", "a_RS_S_x"];

/// Sample rates given by the caller (`None`: from the time column), for `fuzz_csv`'s second
/// byte and `fuzz_npy`'s first byte; the bad ones must be refused.
pub(crate) const RATES_HZ: [Option<f64>; 14] = [
    None,
    Some(5.0),
    Some(1.0),
    Some(10.0),
    Some(200.0),
    Some(0.5),
    Some(1e6),
    Some(1e-300),
    Some(1e300),
    Some(f64::MIN_POSITIVE),
    Some(f64::NAN),
    Some(f64::INFINITY),
    Some(0.0),
    Some(-1.0),
];

/// Limits on channels × samples, for the last option byte of every target.
pub(crate) const LIMITS: [usize; 7] = [
    MAX_RECORD_VALUES,
    usize::MAX,
    SIMULATE_MAX_VALUES,
    PAGE_MAX_RECORD_VALUES,
    3,
    14,
    0,
];

fn pick<T: Copy>(table: &[T], byte: u8) -> T {
    table[usize::from(byte) % table.len()]
}

/// Panics unless `rec` is a usable record: ≥ 1 channel, equal lengths ≥ 2, finite values,
/// positive finite rate, one name per channel.
pub(crate) fn check_record(rec: &Record) {
    let fs = rec.sample_rate_hz();
    assert!(fs.is_finite() && fs > 0.0, "sample rate {fs} Hz");
    assert!(rec.t0_s().is_finite(), "t0 {} s", rec.t0_s());
    assert!(!rec.channels().is_empty(), "no channel");
    assert_eq!(
        rec.names().len(),
        rec.channels().len(),
        "one name per channel"
    );
    let n = rec.channels()[0].len();
    assert!(n >= 2, "{n} samples");
    for (c, ch) in rec.channels().iter().enumerate() {
        assert_eq!(ch.len(), n, "channel {} length", c + 1);
        finite_values(ch, &format!("channel {}", c + 1));
    }
    if let Some(truth) = rec.true_rate() {
        assert_eq!(truth.len(), n, "true rate length");
        finite_values(truth, "true rate");
    }
}

fn finite_values(values: &[f64], what: &str) {
    if let Some(k) = values.iter().position(|v| !v.is_finite()) {
        panic!("{what}: sample {} is {}", k + 1, values[k]);
    }
}

/// Panics if an error's message is empty.
pub(crate) fn check_message(e: &dyn std::fmt::Display) {
    assert!(
        !e.to_string().trim().is_empty(),
        "an error with an empty message"
    );
}

/// `fuzz_csv`: `gyroarray::io::csv::read` with the options of the first four bytes, and
/// `read_source` of the same text a byte at a time.
pub(crate) fn check_csv(data: &[u8]) {
    let Some((opts, text)) = decode_csv(data) else {
        return;
    };
    let result = gyroarray::io::csv::read(&text, &opts);
    let streamed = gyroarray::io::csv::read_source(&mut Trickle(text.as_bytes()), &opts);
    match (&result, streamed) {
        (Ok(a), Ok(b)) => assert_eq!(a, &b, "streamed differently"),
        (Err(a), Err(gyroarray::io::csv::ReadError::File(b))) => {
            assert_eq!(a, &b, "streamed error differs");
        }
        (a, b) => panic!("in memory {a:?}, streamed {b:?}"),
    }
    match result {
        Ok(d) => {
            check_record(&d.record);
            // Timed (by a time column) exactly when the grid's jitter is measured.
            let has_time = d.report.jitter.is_some();
            let stored = d.record.len() * (d.record.channels().len() + usize::from(has_time));
            assert!(stored <= opts.max_values, "{stored} values over the limit");
            if let (Some(given), true) = (opts.sample_rate_hz, !has_time) {
                assert_eq!(d.record.sample_rate_hz(), given, "rate given");
            }
            let mut dropped: Vec<usize> = d
                .report
                .rows_dropped
                .iter()
                .flat_map(|r| r.lines.clone())
                .collect();
            dropped.sort_unstable();
            if opts.non_finite == NonFinite::Reject && opts.stamp_order == StampOrder::Refuse {
                assert!(dropped.is_empty(), "rows dropped without DropRows");
            }
            let lines = dropped.windows(2).all(|w| w[0] < w[1]);
            assert!(lines, "dropped lines not increasing: {dropped:?}");
            let gaps: Vec<(usize, usize)> = d
                .report
                .gaps
                .iter()
                .map(|g| (g.at_sample, g.missing))
                .collect();
            let want: Vec<(usize, usize)> =
                d.record.gaps().iter().map(|g| (g.at, g.missing)).collect();
            assert_eq!(gaps, want, "the report's gaps are the record's");
            assert_eq!(d.report.samples, d.record.len());
            assert!(!d.report.lines().is_empty());
        }
        Err(e) => check_message(&e),
    }
}

/// A source that hands its bytes over one at a time, so that every UTF-8 sequence, field
/// and line end is cut by a read.
struct Trickle<'a>(&'a [u8]);

impl gyroarray::io::csv::ByteSource for Trickle<'_> {
    fn open(&mut self) -> std::io::Result<Box<dyn std::io::Read + '_>> {
        struct OneByte<'b>(&'b [u8]);
        impl std::io::Read for OneByte<'_> {
            fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
                match (self.0.split_first(), buf.is_empty()) {
                    (Some((&b, rest)), false) => {
                        buf[0] = b;
                        self.0 = rest;
                        Ok(1)
                    }
                    _ => Ok(0),
                }
            }
        }
        Ok(Box::new(OneByte(self.0)))
    }
}

/// The options and text of a `fuzz_csv` input (`None` when shorter than the options).
pub(crate) fn decode_csv(data: &[u8]) -> Option<(LoadOptions, String)> {
    let [t, r, l, u, rest @ ..] = data else {
        return None;
    };
    let opts = LoadOptions {
        sample_rate_hz: pick(&RATES_HZ, *r),
        time_column: pick(&TIME_COLUMNS, *t),
        max_values: pick(&LIMITS, *l),
        non_finite: pick(&NON_FINITE, *t / 3),
        stamp_order: pick(&STAMP_ORDER, *t / 6),
        units: pick(&UNITS, *u),
        columns: pick(&COLUMNS, *u / 4)
            .parse::<ColumnChoice>()
            .expect("a column list"),
        ..LoadOptions::default()
    };
    Some((opts, String::from_utf8_lossy(rest).into_owned()))
}

/// `fuzz_npy`: `gyroarray::io::npy::read` at the rate and limit of the first two bytes.
pub(crate) fn check_npy(data: &[u8]) {
    let [r, l, bytes @ ..] = data else {
        return;
    };
    // A caller always has a rate: `None` stands for the usual 200 Hz here.
    let rate = pick(&RATES_HZ, *r).unwrap_or(200.0);
    let limit = pick(&LIMITS, *l);
    match gyroarray::io::npy::read(bytes, rate, limit) {
        Ok(rec) => {
            check_record(&rec);
            assert_eq!(rec.sample_rate_hz(), rate, "rate given");
            assert!(rec.true_rate().is_none(), "an .npy file has no true rate");
            let values = rec.len() * rec.channels().len();
            assert!(values <= limit, "{values} values over the limit");
        }
        Err(e) => check_message(&e),
    }
}

/// `fuzz_config`: parse (mode 0) or build (mode 1) a config, validate it with the limit of
/// the second byte, and simulate it when small.
pub(crate) fn check_config(data: &[u8]) {
    let [mode, l, rest @ ..] = data else {
        return;
    };
    let limit = pick(&LIMITS, *l);
    let cfg = if mode % 2 == 0 {
        match ArrayConfig::from_json(&String::from_utf8_lossy(rest)) {
            Ok(cfg) => cfg,
            Err(e) => {
                check_message(&e);
                return;
            }
        }
    } else {
        Reader::new(rest).config()
    };
    check_array_config(&cfg, limit);
}

/// Whether a config must read back from its JSON bit for bit. serde_json without its
/// `float_roundtrip` feature may parse the shortest text that `to_json` wrote to a number a
/// few ulps away (fuzz_config found `11.45634438465544`; serde-rs/json#707), with no stated
/// bound, so until that feature is on only "reads back and validates to the same shape" is
/// checked.
pub(crate) const EXACT_JSON_ROUND_TRIP: bool = true;

/// Validates `cfg`; a validated config must round-trip through JSON, keep its size within
/// `limit`, and (when small) simulate to a finite record of the right shape.
pub(crate) fn check_array_config(cfg: &ArrayConfig, limit: usize) {
    let model = match cfg.validate_with_limit(limit) {
        Ok(m) => m,
        Err(e) => {
            check_message(&e);
            assert!(!e.field().is_empty(), "error without a field: {e}");
            return;
        }
    };
    let (n, m) = (model.gyros(), model.samples());
    assert!(n == cfg.gyros && (1..=MAX_GYROS).contains(&n), "{n} gyros");
    assert!(m >= 2, "{m} samples");
    let values = n.checked_mul(m).expect("gyros × samples fits a usize");
    assert!(values <= limit, "{values} values over the limit {limit}");
    let back = ArrayConfig::from_json(&cfg.to_json())
        .unwrap_or_else(|e| panic!("a validated config does not read back: {e}"));
    if EXACT_JSON_ROUND_TRIP {
        assert_eq!(&back, cfg, "a validated config changes through JSON");
    }
    let again = back
        .validate_with_limit(limit)
        .unwrap_or_else(|e| panic!("a validated config fails after JSON: {e}"));
    assert_eq!((again.gyros(), again.samples()), (n, m), "shape after JSON");
    if values <= SIMULATE_MAX_VALUES {
        let rec = gyroarray::sim::simulate(&model);
        check_record(&rec);
        assert_eq!(rec.channels().len(), n, "one channel per gyro");
        assert_eq!(rec.len(), m, "samples");
        assert!(
            rec.true_rate().is_some(),
            "a simulation knows its true rate"
        );
    }
}

/// Sample periods τ₀ (s) for `fuzz_allan`'s first byte; the last ones must be refused.
pub(crate) const TAU0_S: [f64; 9] = [1.0, 0.1, 0.005, 1e-6, 1e-300, 1e300, f64::NAN, 0.0, -1.0];

/// `fuzz_allan`: `gyroarray::analysis::allan::oadev` on the samples, with the τ₀ and grid chosen by the
/// first bytes. Samples are raw f64 bits (form 0), small integers (form 1) or numbers as
/// [`Reader`] makes them (form 2), at most 4096 of them.
pub(crate) fn check_allan(data: &[u8]) {
    let [t, g, form, rest @ ..] = data else {
        return;
    };
    let tau0_s = pick(&TAU0_S, *t);
    let mut r = Reader::new(rest);
    let grid = match g % 4 {
        0 => TauGrid::Octave,
        1 => TauGrid::Decade,
        2 => TauGrid::PerDecade(u32::from(r.u16() % 1100)),
        _ => TauGrid::Explicit((0..r.u8() % 6).map(|_| r.num()).collect()),
    };
    let y: Vec<f64> = match form % 3 {
        0 => r
            .bytes
            .chunks_exact(8)
            .map(|c| f64::from_le_bytes(c.try_into().unwrap()))
            .collect(),
        1 => r.bytes.iter().map(|&b| f64::from(b as i8)).collect(),
        _ => (0..r.bytes.len() / 2).map(|_| r.num()).collect(),
    };
    let y = &y[..y.len().min(4096)];
    // A series of these samples, or the message that refuses them; then the curve, or its
    // message.
    let series = match gyroarray::record::Series::new("y", y, tau0_s) {
        Ok(s) => s,
        Err(e) => {
            check_message(&e);
            return;
        }
    };
    let curve = match gyroarray::analysis::allan::oadev(series, &grid) {
        Ok(c) => c,
        Err(e) => {
            check_message(&e);
            return;
        }
    };
    let k = curve.len();
    assert!(k >= 1, "an empty curve");
    for (name, len) in [
        ("m", curve.m.len()),
        ("adev", curve.adev.len()),
        ("lo", curve.lo.len()),
        ("hi", curve.hi.len()),
        ("n_terms", curve.n_terms.len()),
        ("edf", curve.edf.len()),
    ] {
        assert_eq!(len, k, "{name} has {len} points, tau_s {k}");
    }
    for i in 0..k {
        let m = curve.m[i];
        assert!(m >= 1 && 2 * m < y.len(), "m = {m} for {} samples", y.len());
        assert!(i == 0 || m > curve.m[i - 1], "m not increasing at {i}");
        assert_eq!(curve.n_terms[i], y.len() - 2 * m + 1, "terms at m = {m}");
        let tau = curve.tau_s[i];
        assert!(tau.is_finite() && tau > 0.0, "tau {tau} s at m = {m}");
        let (dev, lo, hi, edf) = (curve.adev[i], curve.lo[i], curve.hi[i], curve.edf[i]);
        assert!(dev.is_finite() && dev >= 0.0, "adev {dev} at m = {m}");
        assert!(edf.is_finite() && edf > 0.0, "edf {edf} at m = {m}");
        assert!(
            lo.is_finite() && hi.is_finite(),
            "interval {lo}..{hi} at m = {m}"
        );
        assert!(
            lo <= dev && dev <= hi,
            "interval {lo}..{hi} misses {dev} at m = {m}"
        );
    }
}

/// Numbers that sit on the edges of the checks: zeros, subnormals, huge, non-finite.
const SPECIAL: [f64; 16] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    0.5,
    5e-324,
    f64::MIN_POSITIVE,
    1e-300,
    1e-9,
    1e9,
    1e300,
    f64::MAX,
    -f64::MAX,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

/// Turns bytes into config fields, one after another; past the end every byte reads as 0.
pub(crate) struct Reader<'a> {
    bytes: &'a [u8],
}

impl<'a> Reader<'a> {
    /// A reader over `bytes`.
    pub(crate) fn new(bytes: &'a [u8]) -> Reader<'a> {
        Reader { bytes }
    }

    fn u8(&mut self) -> u8 {
        match self.bytes.split_first() {
            Some((&b, rest)) => {
                self.bytes = rest;
                b
            }
            None => 0,
        }
    }

    fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }

    fn f64_bits(&mut self) -> f64 {
        f64::from_bits(u64::from_le_bytes(core::array::from_fn(|_| self.u8())))
    }

    /// A number: small integers and decimals most often, edge values and raw bits too.
    fn num(&mut self) -> f64 {
        match self.u8() % 8 {
            0 => f64::from(self.u8() as i8),
            1 | 2 => f64::from(self.u16()) / 100.0,
            3 => -f64::from(self.u16()) / 100.0,
            4 => f64::from(self.u16()) * f64::from(self.u16()),
            5 => pick(&SPECIAL, self.u8()),
            6 => f64::from(self.u16()) / f64::from(self.u16()).max(1.0) * 1e-3,
            _ => self.f64_bits(),
        }
    }

    fn per_gyro(&mut self, n: usize) -> PerGyro {
        match self.u8() % 4 {
            0 | 1 => PerGyro::Shared(self.num()),
            2 => PerGyro::Each((0..n).map(|_| self.num()).collect()),
            _ => {
                let len = (n + usize::from(self.u8() % 3)).saturating_sub(1);
                PerGyro::Each((0..len).map(|_| self.num()).collect())
            }
        }
    }

    fn correlation(&mut self, n: usize) -> Correlation {
        match self.u8() % 5 {
            0 | 1 => Correlation::Constant(self.num()),
            2 => {
                // Inside (−1/(N−1), 1), edges included by the rounding of the map.
                let lo = rho_range(n).lower.max(-1.0);
                let u = f64::from(self.u16()) / f64::from(u16::MAX);
                Correlation::Constant(lo + (1.0 - lo) * u)
            }
            3 => Correlation::Matrix(self.gram_matrix(n)),
            _ => Correlation::Matrix(
                (0..n)
                    .map(|_| (0..n).map(|_| self.num()).collect())
                    .collect(),
            ),
        }
    }

    /// A correlation matrix L Lᵀ from a random lower-triangular L with unit rows: symmetric
    /// and unit-diagonal up to rounding, positive semi-definite, often nearly singular.
    fn gram_matrix(&mut self, n: usize) -> Vec<Vec<f64>> {
        let rows: Vec<Vec<f64>> = (0..n)
            .map(|i| {
                let mut row: Vec<f64> = (0..=i).map(|_| f64::from(self.u8() as i8)).collect();
                let norm = row.iter().map(|v| v * v).sum::<f64>().sqrt();
                if norm == 0.0 {
                    row[i] = 1.0;
                } else {
                    row.iter_mut().for_each(|v| *v /= norm);
                }
                row
            })
            .collect();
        let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
        (0..n)
            .map(|i| (0..n).map(|j| dot(&rows[i], &rows[j])).collect())
            .collect()
    }

    fn input(&mut self, rate_hz: f64) -> InputProfile {
        // Frequencies as a fraction of the Nyquist frequency, or any number.
        let freq = |r: &mut Reader| match r.u8() % 3 {
            0 => rate_hz / 2.0 * f64::from(r.u16()) / f64::from(u16::MAX),
            _ => r.num(),
        };
        match self.u8() % 5 {
            0 => InputProfile::Zero,
            1 => InputProfile::Constant {
                rate_deg_s: self.num(),
            },
            2 => InputProfile::Sine {
                amplitude_deg_s: self.num(),
                frequency_hz: freq(self),
                phase_deg: self.num(),
                offset_deg_s: self.num(),
            },
            3 => InputProfile::Step {
                rate_deg_s: self.num(),
                at_s: self.num(),
            },
            _ => InputProfile::Chirp {
                amplitude_deg_s: self.num(),
                f0_hz: freq(self),
                f1_hz: freq(self),
            },
        }
    }

    /// A whole config, fields in declaration order.
    pub(crate) fn config(&mut self) -> ArrayConfig {
        let sample_rate_hz = self.num();
        let duration_s = match self.u8() % 3 {
            // A whole number of samples, the common case.
            0 | 1 => f64::from(2 + self.u16() % 4000) / sample_rate_hz,
            _ => self.num(),
        };
        let seed = u64::from(self.u16());
        let gyros = match self.u8() {
            255 => 0,
            254 => MAX_GYROS + 1,
            b => 1 + usize::from(b) % MAX_GYROS,
        };
        // Lists and matrices are sized for the array (clamped so a bad count stays cheap).
        let n = gyros.clamp(1, MAX_GYROS);
        ArrayConfig {
            sample_rate_hz,
            duration_s,
            seed,
            gyros,
            arw_deg_rt_h: self.per_gyro(n),
            rrw_deg_h_rt_h: self.per_gyro(n),
            rrw_correlation: self.correlation(n),
            arw_correlation: self.correlation(n),
            bias_instability_deg_h: self.per_gyro(n),
            gauss_markov_sigma_deg_h: self.per_gyro(n),
            gauss_markov_time_s: self.per_gyro(n),
            rate_ramp_deg_h2: self.per_gyro(n),
            constant_bias_deg_h: self.per_gyro(n),
            angle_quantization_deg: self.per_gyro(n),
            quantization_deg_s: self.per_gyro(n),
            range_deg_s: (self.u8() % 2 == 1).then(|| self.per_gyro(n)),
            input: self.input(sample_rate_hz),
            filter: FilterConfig {
                sqrt_q_omega_deg_h_rt_s: match self.u8() % 2 {
                    0 => gyroarray::model::config::DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S,
                    _ => self.num(),
                },
            },
        }
    }
}
