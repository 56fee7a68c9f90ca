//! A record from a file: a ROS 2 bag in MCAP, a ROS 1 bag or a PX4 ULog when it starts with
//! their magic bytes ([`binlog::detect`]), NumPy `.npy` when it starts with the `.npy` magic
//! number, CSV text (UTF-8, EuRoC among it) otherwise. [`read`] is the one entry the CLI and
//! the page use: it takes the file as a [`ByteSource`] (read a piece at a time, never whole),
//! tells its format once, gives a file that stores no time the fallback rate, and returns the
//! record with a [`ReadReport`] of what was read, or a typed error. Every format ends in the
//! shared step ([`crate::io::assemble`]): the channels chosen, units converted, stamps on a
//! grid.

use crate::error_kind::ErrorKind;
use crate::io::assemble::{self, AssembleError};
use crate::io::binlog::{self, BinLogError};
use crate::io::choose::{self, ChooseError};
use crate::io::csv::{self, ByteSource, CsvError};
use crate::io::log::{Format, Log, LogChannel, LogGroup, Quantity, Sensor, Unit, UnitSource};
use crate::io::npy::{self, NpyError};
use crate::io::options::RateError;
use crate::io::report::ChannelFound;
use crate::model::{MAX_RECORD_VALUES, PAGE_MAX_FILE_BYTES, PAGE_MAX_RECORD_VALUES};
use crate::record::{default_names, Record};

pub use crate::io::options::LoadOptions;
pub use crate::io::report::Loaded;

/// Why a file could not be read.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum LoadError {
    /// The CSV reader refused it.
    #[error(transparent)]
    Csv(CsvError),
    /// The `.npy` reader refused it.
    #[error(transparent)]
    Npy(NpyError),
    /// An `.npy` file without a sample rate.
    #[error(transparent)]
    Rate(RateError),
    /// The channels asked for are not in the file.
    #[error(transparent)]
    Columns(ChooseError),
    /// The chosen channels do not make a record.
    #[error(transparent)]
    Assemble(AssembleError),
    /// The MCAP, ROS bag or ULog reader refused it.
    #[error(transparent)]
    Binary(BinLogError),
}

impl LoadError {
    fn rate(&self) -> Option<&RateError> {
        match self {
            LoadError::Rate(r)
            | LoadError::Csv(CsvError::Rate(r))
            | LoadError::Npy(NpyError::Rate(r))
            | LoadError::Assemble(AssembleError::Rate(r)) => Some(r),
            _ => None,
        }
    }

    /// Whether the file stores no time and no rate was given: the refusal a rate mends.
    pub fn wants_rate(&self) -> bool {
        matches!(self.rate(), Some(RateError::Missing(_)))
    }

    /// The input the refusal names: the sample rate for a file that needs one
    /// ([`LoadError::wants_rate`]), a rate that is not allowed, or one its stamps contradict.
    pub fn kind(&self) -> Option<ErrorKind> {
        self.rate().map(|_| ErrorKind::SampleRate)
    }
}

/// A file larger than [`PAGE_MAX_FILE_BYTES`], which the page refuses before reading it
/// ([`check_page_file_size`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "{} GiB is above the page's limit of {} GiB per file (and {} values per record): `gyroarray analyse FILE` reads it (limit {} values), or cut the log to a shorter time range",
    crate::format::sig(*.bytes as f64 / GIB, 3),
    crate::format::number(PAGE_MAX_FILE_BYTES as f64 / GIB, 3),
    crate::format::number(PAGE_MAX_RECORD_VALUES as f64, 3),
    crate::format::number(MAX_RECORD_VALUES as f64, 3)
)]
pub struct FileTooLarge {
    /// The file's size, bytes.
    pub(crate) bytes: u64,
}

const GIB: f64 = (1u64 << 30) as f64;

/// Refuses a file of `bytes` above the page's [`PAGE_MAX_FILE_BYTES`].
///
/// # Errors
/// [`FileTooLarge`].
pub fn check_page_file_size(bytes: u64) -> Result<(), FileTooLarge> {
    if bytes > PAGE_MAX_FILE_BYTES {
        Err(FileTooLarge { bytes })
    } else {
        Ok(())
    }
}

/// Why [`read`] failed: the file (as [`load`] refuses its bytes) or its source.
pub type LoadFromError = crate::io::ReadFromError<LoadError>;

/// What a file is, by its first [`HEAD_LEN`] bytes.
#[derive(Clone, Copy)]
enum Kind {
    Binary,
    Npy,
    Csv,
}

const HEAD_LEN: usize = if binlog::DETECT_LEN > npy::MAGIC.len() {
    binlog::DETECT_LEN
} else {
    npy::MAGIC.len()
};

fn sniff(head: &[u8]) -> Kind {
    if binlog::detect(head).is_some() {
        Kind::Binary
    } else if head.starts_with(npy::MAGIC) {
        Kind::Npy
    } else {
        Kind::Csv
    }
}

/// Reads the file in `source` (see the module docs): a CSV three times (the first lines, the
/// records counted, the rows parsed), an `.npy` file or a binary log once; a file that
/// stores no time once more at [`LoadOptions::fallback_rate_hz`] when no rate is given.
///
/// # Errors
/// The file's refusal ([`LoadError`]; [`LoadError::wants_rate`] where a rate would mend
/// it), or the source's.
pub fn read<S: ByteSource>(source: &mut S, opts: &LoadOptions) -> Result<Loaded, LoadFromError> {
    let kind = sniff(&source.head(HEAD_LEN)?);
    match (read_as(kind, source, opts), opts.fallback_rate_hz) {
        (Err(LoadFromError::File(e)), Some(rate)) if e.wants_rate() => {
            let opts = LoadOptions {
                sample_rate_hz: Some(rate),
                ..opts.clone()
            };
            read_as(kind, source, &opts)
        }
        (result, _) => result,
    }
}

/// [`read`] of a file's bytes.
pub fn load(bytes: &[u8], opts: &LoadOptions) -> Result<Loaded, LoadError> {
    read(&mut &bytes[..], opts).map_err(LoadFromError::in_memory)
}

fn read_as<S: ByteSource>(
    kind: Kind,
    source: &mut S,
    opts: &LoadOptions,
) -> Result<Loaded, LoadFromError> {
    match kind {
        Kind::Binary => {
            let log =
                binlog::read_from(source.open()?, opts).map_err(|e| e.map(LoadError::Binary))?;
            log_loaded(log, opts).map_err(LoadFromError::File)
        }
        Kind::Npy => {
            let rate = opts
                .sample_rate_hz
                .ok_or(LoadFromError::File(LoadError::Rate(RateError::Missing(
                    "an .npy file stores no time",
                ))))?;
            let channels = npy::channels_from(&mut source.open()?, rate, opts.max_values)
                .map_err(|e| e.map(LoadError::Npy))?;
            log_loaded(npy_log(channels), opts).map_err(LoadFromError::File)
        }
        Kind::Csv => csv::read_source(source, opts).map_err(|e| e.map(LoadError::Csv)),
    }
}

/// The channels of a CSV in `source` as [`read`] with `opts` would list them in
/// [`Loaded::report`] (the chosen ones marked; no rates), from its first lines only: for a
/// list to choose from when the read fails further on.
///
/// # Errors
/// As [`read`], where those first lines give no channels to choose from.
pub fn csv_channels_from<S: ByteSource>(
    source: &mut S,
    opts: &LoadOptions,
) -> Result<Vec<ChannelFound>, LoadFromError> {
    csv::channels_in(source, opts).map_err(|e| e.map(LoadError::Csv))
}

/// A binary or `.npy` log through the shared step; a sample is named by its 1-based number.
fn log_loaded(log: Log, opts: &LoadOptions) -> Result<Loaded, LoadError> {
    let chosen =
        choose::resolve_for(&log, &opts.columns, opts.sensor).map_err(LoadError::Columns)?;
    let left_out = match opts.columns {
        choose::ColumnChoice::Default if opts.sensor == Sensor::Gyro => {
            choose::default_note(&log, &chosen)
        }
        _ => None,
    };
    let accelerometers = (opts.with_accelerometers && opts.sensor == Sensor::Gyro)
        .then(|| paired_accel_record(&log, chosen[0], opts))
        .flatten();
    let mut a =
        assemble::assemble(log, &chosen, opts, None, &|_, k| k + 1).map_err(LoadError::Assemble)?;
    a.report.notes.extend(left_out);
    Ok(Loaded {
        record: a.record,
        report: a.report,
        accelerometers,
    })
}

/// The accelerometer channel of the binary log `log` paired with the gyro `gyro`
/// ([`choose::paired_accelerometer`]), as a read of it alone would give it: that channel and
/// its group's stamps, assembled on their own; `None` when there is none, or when it cannot
/// be assembled (a read of its own says why).
fn paired_accel_record(log: &Log, gyro: choose::ChannelRef, opts: &LoadOptions) -> Option<Record> {
    let r = choose::paired_accelerometer(log, gyro)?;
    let g = &log.groups[r.group];
    let one = Log {
        format: log.format,
        groups: vec![LogGroup {
            name: g.name.clone(),
            stamps_s: g.stamps_s.clone(),
            stamps_origin_s: g.stamps_origin_s,
            stamps_from: g.stamps_from.clone(),
            channels: vec![g.channels[r.channel].clone()],
        }],
    };
    let only = [choose::ChannelRef {
        group: 0,
        channel: 0,
    }];
    let options = LoadOptions {
        units: None,
        ..opts.clone()
    };
    assemble::assemble(one, &only, &options, None, &|_, k| k + 1)
        .ok()
        .map(|a| a.record)
}

/// An `.npy` file's columns as a log: `gyro_1`… in °/s, assumed, without stamps.
fn npy_log(columns: Vec<Vec<f64>>) -> Log {
    let names = default_names(columns.len());
    let channels = names
        .into_iter()
        .zip(columns)
        .map(|(name, values)| LogChannel {
            name,
            quantity: Quantity::AngularRate,
            unit: Unit::DegPerS,
            unit_source: UnitSource::Assumed,
            values,
        })
        .collect();
    Log {
        format: Format::Npy,
        groups: vec![LogGroup {
            name: "file".into(),
            stamps_s: None,
            stamps_origin_s: 0.0,
            stamps_from: None,
            channels,
        }],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn opts(rate: Option<f64>) -> LoadOptions {
        LoadOptions::new(rate, usize::MAX)
    }

    #[test]
    fn picks_the_reader_by_content() {
        let csv = load(b"time_s,a\n0,1\n0.5,2\n", &opts(None)).unwrap();
        assert_eq!(
            (csv.report.format, csv.record.sample_rate_hz()),
            (Format::Csv, 2.0)
        );
        assert!(
            csv.report.period_s.is_some(),
            "the rate is from the time column"
        );
        let mut npy = b"\x93NUMPY\x01\x00".to_vec();
        let mut header = "{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }".to_string();
        while (10 + header.len() + 1) % 64 != 0 {
            header.push(' ');
        }
        header.push('\n');
        npy.extend_from_slice(&(header.len() as u16).to_le_bytes());
        npy.extend_from_slice(header.as_bytes());
        for v in [1.0f64, 2.0] {
            npy.extend_from_slice(&v.to_le_bytes());
        }
        assert!(matches!(
            load(&npy, &opts(None)).unwrap_err(),
            LoadError::Rate(RateError::Missing(_))
        ));
        assert_eq!(
            load(&npy, &opts(Some(5.0))).unwrap().report.format,
            Format::Npy
        );
        // A file that stores no time takes the fallback rate; a given rate or a time column
        // comes first.
        let fallback = |rate| LoadOptions {
            fallback_rate_hz: Some(7.0),
            ..opts(rate)
        };
        let rate_of =
            |bytes: &[u8], o: &LoadOptions| load(bytes, o).unwrap().record.sample_rate_hz();
        assert_eq!(rate_of(&npy, &fallback(None)), 7.0);
        assert_eq!(rate_of(&npy, &fallback(Some(5.0))), 5.0);
        assert_eq!(rate_of(b"a\n1\n2\n", &fallback(None)), 7.0);
        assert_eq!(rate_of(b"time_s,a\n0,1\n0.5,2\n", &fallback(None)), 2.0);
        assert!(load(b"a\n1\n2\n", &opts(None)).unwrap_err().wants_rate());
        assert!(load(&npy, &opts(None)).unwrap_err().wants_rate());
        assert!(!load(&npy[..npy.len() - 1], &opts(Some(5.0)))
            .unwrap_err()
            .wants_rate());
        assert_eq!(
            load(b"a\n\xff\xfe\n", &opts(Some(1.0))).unwrap_err(),
            LoadError::Csv(CsvError::NotText { offset: 2 })
        );
    }

    /// The refusals a sample rate mends, and only those, are of kind `SampleRate`: a file
    /// without time and no rate, a rate that is not positive, one the stamps contradict.
    #[test]
    fn the_refusals_about_the_rate_are_of_its_kind() {
        let stamped = b"time_s,a\n0,1\n0.5,2\n0.75,3\n";
        for (bytes, rate) in [
            (&b"a\n1\n2\n"[..], None),
            (&b"a\n1\n2\n"[..], Some(-1.0)),
            (&stamped[..], Some(5.0)),
        ] {
            let e = load(bytes, &opts(rate)).unwrap_err();
            assert_eq!(e.kind(), Some(ErrorKind::SampleRate), "{e}");
        }
        for bytes in [&b"a\n\xff\xfe\n"[..], b"time_s,a\n0,x\n1,2\n", b"a\n1\n"] {
            let e = load(bytes, &opts(Some(1.0))).unwrap_err();
            assert_eq!(e.kind(), None, "{e}");
        }
    }

    #[test]
    fn the_page_refuses_a_file_above_its_size_limit_and_says_both_limits() {
        assert_eq!(check_page_file_size(PAGE_MAX_FILE_BYTES), Ok(()));
        let e = check_page_file_size(3 * PAGE_MAX_FILE_BYTES / 2).unwrap_err();
        assert_eq!(
            e.to_string(),
            "3.00 GiB is above the page's limit of 2 GiB per file (and 50,000,000 values per \
             record): `gyroarray analyse FILE` reads it (limit 250,000,000 values), or cut the \
             log to a shorter time range"
        );
        assert!(check_page_file_size(PAGE_MAX_FILE_BYTES + 1).is_err());
    }

    /// The channels a read lists, with their rates taken out.
    fn unrated(mut found: Vec<ChannelFound>) -> Vec<ChannelFound> {
        for c in &mut found {
            c.rate_hz = None;
        }
        found
    }

    #[test]
    fn the_channels_from_the_first_lines_are_those_a_read_lists() {
        let euroc = std::fs::read(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../tests/fixtures/logs/euroc_imu0.csv"
        ))
        .unwrap();
        let plain =
            b"# a comment\ntime_s,gx [rad/s],gy,gz,true_rate\n0,1,2,3,0\n0.5,2,3,4,0\n1,3,4,5,0\n";
        for bytes in [&euroc[..], &plain[..]] {
            for (columns, units) in [("", None), ("2", None), ("1,3", Some(Unit::MilliDegPerS))] {
                let o = LoadOptions {
                    columns: columns.parse().unwrap(),
                    units,
                    ..opts(None)
                };
                let read = load(bytes, &o).unwrap().report.channels;
                let listed = csv_channels_from(&mut &bytes[..], &o).unwrap();
                assert!(listed.iter().all(|c| c.rate_hz.is_none()));
                assert_eq!(listed, unrated(read), "columns {columns:?}");
            }
        }
        // A read that fails far into the file: the same list as the file without the fault.
        let good = String::from_utf8(euroc.clone()).unwrap();
        let lines: Vec<&str> = good.lines().collect();
        let mut fields: Vec<&str> = lines[1500].split(',').collect();
        fields[2] = "x";
        let bad_line = fields.join(",");
        let mut bad = lines.clone();
        bad[1500] = &bad_line;
        let bad = bad.join("\n");
        let o = opts(None);
        assert!(matches!(
            load(bad.as_bytes(), &o),
            Err(LoadError::Csv(CsvError::NotANumber { line: 1501, .. }))
        ));
        let listed = csv_channels_from(&mut bad.as_bytes(), &o).unwrap();
        assert_eq!(
            listed,
            unrated(load(good.as_bytes(), &o).unwrap().report.channels)
        );
        // No layout, no list: the read's own error.
        assert!(matches!(
            csv_channels_from(&mut &b"a,b\n1,2\n"[..], &o),
            Err(LoadFromError::File(LoadError::Csv(CsvError::Rate(
                RateError::Missing(_)
            ))))
        ));
    }
}
