//! CSV reader (RFC 4180, by the `csv` crate) with errors that name the line and column.
//!
//! Read a piece at a time from a [`ByteSource`]: the first lines (for the delimiter and a
//! `#` header line), then every record once, of which only the columns chosen
//! ([`crate::io::choose`]), the time column and a `true_rate` column are parsed. The size
//! limit is checked as rows come (past it, rows are only counted, for the error), and the
//! channels are sized from the source's size once the first rows show how long a row is.
//! The result is a [`Log`] of one group, made a record by the step every
//! reader shares ([`crate::io::assemble`]).

use std::io::{BufRead, BufReader, Read};

use crate::format::Action;
use crate::io::assemble::{self, AssembleError, Assembled};
use crate::io::choose::{self, ChannelRef, ChooseError};
use crate::io::header::{self, Column};
use crate::io::log::{Format, Log, LogChannel, LogGroup, Quantity, Sensor, TimeUnit, Unit};
use crate::io::options::{check_rate, LoadOptions, NonFinite, RateError, TimeColumn};
use crate::io::report::{Loaded, RowsDropped};
use crate::record::{channel_capacity, Record, RecordError};

use super::source::{source_error, ByteSource, LineEnded, Utf8Checked};
use layout::{layout, Layout};
use records::{csv_reader, detect, each_record, fields_all, is_number, number, peek, Peek, Row};
use rows::Rows;
use time::{median_step, whole_part, TimeStamps};
use time_unit::infer_time_unit;

/// The field separator found in the file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Delimiter {
    /// `,`
    Comma,
    /// `;`
    Semicolon,
    /// a tab
    Tab,
    /// one or more spaces
    Whitespace,
}

impl Delimiter {
    /// The delimiter in words: `comma`, `semicolon`, `tab`, `whitespace`.
    pub fn name(self) -> &'static str {
        match self {
            Delimiter::Comma => "comma",
            Delimiter::Semicolon => "semicolon",
            Delimiter::Tab => "tab",
            Delimiter::Whitespace => "whitespace",
        }
    }

    fn byte(self) -> u8 {
        match self {
            Delimiter::Comma => b',',
            Delimiter::Semicolon => b';',
            Delimiter::Tab => b'\t',
            Delimiter::Whitespace => b' ',
        }
    }
}

/// Why a CSV text was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum CsvError {
    /// The columns read do not make a record (two channels of one name, a rate beyond
    /// ±1e100).
    #[error(transparent)]
    Record(#[from] RecordError),
    /// No data lines at all.
    #[error("the file has no data rows")]
    Empty,
    /// A field is not a number.
    #[error("line {line}, column {column}: '{text}' is not a number")]
    NotANumber {
        /// 1-based line number in the text.
        line: usize,
        /// 1-based column (field) number.
        column: usize,
        /// The text found.
        text: String,
    },
    /// A field is NaN or infinite.
    #[error(
        "line {line}, column {column}: NaN or infinity is not a rate; remove or repair the row"
    )]
    NotFinite {
        /// 1-based line.
        line: usize,
        /// 1-based column.
        column: usize,
    },
    /// A row has a different number of fields from the first row.
    #[error(
        "line {line}: has {got} fields but the first row has {expected} (missing values or mixed delimiters)"
    )]
    FieldCount {
        /// 1-based line.
        line: usize,
        /// Fields in the first row.
        expected: usize,
        /// Fields in this row.
        got: usize,
    },
    /// No time column and no rate, a rate not allowed, or one the time column contradicts.
    #[error(transparent)]
    Rate(#[from] RateError),
    /// Fewer than two samples.
    #[error(
        "the file has {}; a record needs at least 2",
        crate::format::count(*.0, "data row", "data rows")
    )]
    TooFewRows(usize),
    /// The header names only a time column (and perhaps `true_rate`).
    #[error("the header has no gyro column besides time")]
    NoChannels,
    /// The time column does not increase.
    #[error("line {line}: {message}")]
    Time {
        /// 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// More values than the limit.
    #[error(
        "the file holds {values} values, above the limit of {limit}; {}",
        Action::Shorten
    )]
    TooLarge {
        /// rows × columns read.
        values: usize,
        /// The limit.
        limit: usize,
    },
    /// The columns asked for are not in the file.
    #[error(transparent)]
    Columns(#[from] ChooseError),
    /// The stamps do not make a grid.
    #[error(transparent)]
    Assemble(AssembleError),
    /// Not UTF-8 text (and, being read as CSV, neither `.npy` nor a binary log).
    #[error(
        "the file is neither .npy nor text (invalid UTF-8 at byte {offset}); give a CSV or an .npy file"
    )]
    NotText {
        /// Byte offset of the first invalid UTF-8 sequence.
        offset: usize,
    },
}

/// Why [`read_source`] failed: the CSV or its source.
pub type ReadError = crate::io::ReadFromError<CsvError>;

impl From<CsvError> for ReadError {
    fn from(e: CsvError) -> Self {
        ReadError::File(e)
    }
}

/// Reads a record from CSV text.
///
/// ```
/// use gyroarray::io::{csv::read, options::LoadOptions};
/// let data = read("time_s;gyro_a\n0;0.5\n0.5;0.25\n1;1\n", &LoadOptions::default()).unwrap();
/// assert_eq!(data.record.sample_rate_hz(), 2.0);
/// assert_eq!(data.record.names(), ["gyro_a".to_string()]);
/// assert_eq!(data.record.channels()[0], vec![0.5, 0.25, 1.0]);
/// // EuRoC: the header on a `#` line, ns stamps, rad/s.
/// let euroc = "#timestamp [ns],w_RS_S_x [rad s^-1],a_RS_S_x [m s^-2]\n\
///              1000000000,0.01,9.8\n1010000000,0.02,9.8\n1020000000,0.03,9.8\n";
/// let d = read(euroc, &LoadOptions::default()).unwrap();
/// assert_eq!(d.record.names(), ["w_RS_S_x".to_string()]);
/// assert!((d.record.sample_rate_hz() - 100.0).abs() < 1e-9);
/// assert!((d.record.channels()[0][0] - 0.01f64.to_degrees()).abs() < 1e-15);
/// ```
///
/// # Errors
/// See [`CsvError`].
pub fn read(text: &str, opts: &LoadOptions) -> Result<Loaded, CsvError> {
    read_source(&mut text.as_bytes(), opts).map_err(ReadError::in_memory)
}

/// [`read`] from any [`ByteSource`], with the same results and the same errors in the same
/// order; the source's own errors (invalid UTF-8 among them) come first (the whole source
/// is read once before any check of its content).
///
/// # Errors
/// As [`read`], or the source's.
pub fn read_source<S: ByteSource>(src: &mut S, opts: &LoadOptions) -> Result<Loaded, ReadError> {
    let mut parsed = read_log(src, opts)?;
    let log = core::mem::replace(
        &mut parsed.log,
        Log {
            format: Format::Csv,
            groups: Vec::new(),
        },
    );
    let accel = parsed.accel.take();
    let a = &parsed;
    let locate = |_: usize, row: usize| a.stamps.line_of(row);
    let details = Some(format!(
        "{} delimiter, {}",
        parsed.delimiter.name(),
        match (parsed.has_header, parsed.hash_header) {
            (true, true) => "the header on a # line",
            (true, false) => "with a header",
            _ => "without a header",
        }
    ));
    let assembled = assemble::assemble(log, &parsed.chosen, opts, details, &locate)
        .map_err(|e| CsvError::from_assemble(e, parsed.first_line))?;
    // The accelerometer in the file's units, as a read of its own would give it.
    let accelerometers = accel.and_then(|accel| accel.on_grid_of(&assembled));
    let mut data = finish(parsed, assembled);
    data.accelerometers = accelerometers;
    Ok(data)
}

/// The channels of the CSV in `src` as a read with `opts` would list them (the chosen ones
/// marked; no rates), from its header and first content line only: what the page lists when
/// a read fails further on, so a channel at fault can be left out.
///
/// # Errors
/// Where those first lines cannot be read, or give no layout or no channel choice, the
/// error a read would give.
pub fn channels_in<S: ByteSource>(
    src: &mut S,
    opts: &LoadOptions,
) -> Result<Vec<crate::io::report::ChannelFound>, ReadError> {
    let peek = peek(src)?;
    let delimiter = peek.content.as_deref().map_or(Delimiter::Comma, detect);
    let first = peek.content.as_deref().and_then(|line| {
        let mut r = csv_reader(line.as_bytes(), delimiter);
        let mut rec = csv::StringRecord::new();
        r.read_record(&mut rec)
            .unwrap_or(false)
            .then(|| fields_all(&rec, delimiter))
            .flatten()
    });
    let l = layout(&peek, first.as_deref(), delimiter, opts)?;
    let log = l.empty_log();
    let chosen = choose::resolve_for(&log, &opts.columns, opts.sensor).map_err(CsvError::from)?;
    Ok(assemble::channels_unread(&log, &chosen, opts.units))
}

impl CsvError {
    fn from_assemble(e: AssembleError, first_line: usize) -> CsvError {
        match e {
            AssembleError::Time { line, message, .. } => CsvError::Time { line, message },
            AssembleError::Rate(RateError::Disagrees {
                stamps_hz,
                given_hz,
                ..
            }) => CsvError::Rate(RateError::Disagrees {
                line: Some(first_line),
                stamps_hz,
                given_hz,
            }),
            AssembleError::Rate(r) => CsvError::Rate(r),
            AssembleError::Record(e) => CsvError::Record(e),
            e => CsvError::Assemble(e),
        }
    }
}

fn finish(parsed: Parsed, a: Assembled) -> Loaded {
    let mut report = a.report;
    if !parsed.dropped_lines.is_empty() {
        let lines = parsed.dropped_lines;
        let reason = "NaN or infinity".into();
        report.rows_dropped.insert(0, RowsDropped { reason, lines });
    }
    Loaded {
        record: a.record,
        report,
        accelerometers: None,
    }
}

/// What the reader made of the file, before the shared step.
struct Parsed {
    log: Log,
    chosen: Vec<ChannelRef>,
    delimiter: Delimiter,
    has_header: bool,
    hash_header: bool,
    stamps: TimeStamps,
    dropped_lines: Vec<usize>,
    /// The line of the first data row.
    first_line: usize,
    /// The accelerometer channel read in the same pass.
    accel: Option<AccelLog>,
}

/// The accelerometer channel of a gyro read ([`LoadOptions::with_accelerometers`]), one
/// value per row kept.
struct AccelLog {
    name: String,
    unit: Unit,
    values: Vec<f64>,
}

impl AccelLog {
    /// The channel as a record on the grid of `gyros`, assembled from the same rows: their
    /// stamps are its stamps, so a read of it alone gives the same rate, start and gaps.
    /// `None` when a row was left out by time (which the gyros' kept rows would have to say).
    fn on_grid_of(self, gyros: &Assembled) -> Option<Record> {
        let r = &gyros.record;
        if !gyros.report.rows_dropped.is_empty() || self.values.len() != r.len() {
            return None;
        }
        let values = assemble::in_record_units(self.values, self.unit);
        Record::new(r.sample_rate_hz(), vec![self.name], vec![values])
            .ok()?
            .starting_at(r.t0_s())
            .with_gaps(r.gaps().to_vec())
            .ok()
    }
}

fn read_log<S: ByteSource>(src: &mut S, opts: &LoadOptions) -> Result<Parsed, ReadError> {
    let peek = peek(src)?;
    let delimiter = peek.content.as_deref().map_or(Delimiter::Comma, detect);
    let size = src.size_hint();
    // One pass over the records: the first gives the layout, each later one a row.
    let mut rows: Option<Rows> = None;
    each_record(src, delimiter, |line, byte, row| match &mut rows {
        Some(r) => r.take(line, byte, row),
        None => {
            let l = layout(&peek, Some(&row.to_strings()), delimiter, opts)?;
            let header_here = l.has_header && !l.hash_header;
            let r = rows.insert(Rows::new(l, opts, size)?);
            if header_here {
                r.data_start = byte;
                Ok(())
            } else {
                r.take(line, byte, row)
            }
        }
    })?;
    let Some(r) = rows else {
        return Err(match layout(&peek, None, delimiter, opts) {
            Err(e) => e,
            Ok(_) => CsvError::Empty,
        }
        .into());
    };
    r.finish(delimiter)
}

mod decimal;
mod layout;
mod records;
mod rows;
#[cfg(test)]
mod tests;
mod time;
mod time_unit;
