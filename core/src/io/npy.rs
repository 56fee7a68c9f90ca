//! NumPy `.npy` arrays of rate samples (format versions 1.0, 2.0 and 3.0).
//!
//! Accepted: dtype `<f8`, `>f8` or `<f4` (widened exactly to f64); shape `(M,)`, one channel
//! of M samples, or `(M, N)`, M samples of N channels (rows are samples, as in a CSV file),
//! in C or Fortran order. The sample rate is not stored in the file and must be given.
//!
//! [`read`] takes the file's bytes; [`read_from`] takes a reader and reads it a piece at a
//! time, to the same record or the same error.
//!
//! ```
//! // A 1-D float64 array [0.5, -1.0] as numpy.save writes it (version 1.0).
//! let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
//! let mut header = "{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }".to_string();
//! while (10 + header.len() + 1) % 64 != 0 { header.push(' '); }
//! header.push('\n');
//! bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
//! bytes.extend_from_slice(header.as_bytes());
//! for v in [0.5f64, -1.0] { bytes.extend_from_slice(&v.to_le_bytes()); }
//! let rec = gyroarray::io::npy::read(&bytes, 100.0, usize::MAX).unwrap();
//! assert_eq!(rec.channels(), [vec![0.5, -1.0]]);
//! ```

use std::io::{self, Read};

use crate::format::Action;
use crate::io::options::{check_rate, RateError};
use crate::model::MAX_GYROS;
use crate::record::{channel_capacity, default_names, Record, RecordError};

/// Why an `.npy` file was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum NpyError {
    /// The array does not make a record (a value beyond ±1e100, a bad sample rate).
    #[error(transparent)]
    Record(#[from] RecordError),
    /// Not an `.npy` file, or its header is cut or malformed.
    #[error("npy header: {0}")]
    Header(String),
    /// The element type is not one this reader takes.
    #[error(
        "npy dtype: '{0}' is not supported; save the array as float64 ('<f8') or float32 ('<f4')"
    )]
    Dtype(String),
    /// The shape is not (M,) or (M, N) with sensible N.
    #[error("npy shape: {0}")]
    Shape(String),
    /// The data part is shorter or longer than the header says.
    #[error(
        "npy data: the header calls for {expected} bytes of data but the file has {got} (truncated?)"
    )]
    Length {
        /// Bytes the header calls for.
        expected: usize,
        /// Bytes present.
        got: usize,
    },
    /// A sample is NaN or infinite.
    #[error(
        "npy data: sample {sample} of channel {channel} is NaN or infinite; remove or repair it"
    )]
    NotFinite {
        /// 1-based sample (row) number.
        sample: usize,
        /// 1-based channel number.
        channel: usize,
    },
    /// The sample rate is not a positive finite number.
    #[error(transparent)]
    Rate(#[from] RateError),
    /// More values than the limit.
    #[error(
        "npy data: {values} values is above the limit of {limit}; {}",
        Action::Shorten
    )]
    TooLarge {
        /// Values in the file.
        values: usize,
        /// The limit.
        limit: usize,
    },
}

#[derive(Clone, Copy)]
enum Dtype {
    F8Le,
    F8Be,
    F4Le,
}

impl Dtype {
    fn size(self) -> usize {
        match self {
            Dtype::F8Le | Dtype::F8Be => 8,
            Dtype::F4Le => 4,
        }
    }

    fn value(self, b: &[u8]) -> f64 {
        match self {
            Dtype::F8Le => f64::from_le_bytes(b.try_into().expect("8 bytes")),
            Dtype::F8Be => f64::from_be_bytes(b.try_into().expect("8 bytes")),
            Dtype::F4Le => f64::from(f32::from_le_bytes(b.try_into().expect("4 bytes"))),
        }
    }
}

struct Header {
    dtype: Dtype,
    fortran: bool,
    shape: Vec<usize>,
}

/// The text after `'key':` in a header dict, up to the next top-level comma or brace.
fn entry<'a>(dict: &'a str, key: &str) -> Result<&'a str, NpyError> {
    let needle = format!("'{key}':");
    let start = dict
        .find(&needle)
        .ok_or_else(|| NpyError::Header(format!("no '{key}' entry")))?
        + needle.len();
    let rest = dict[start..].trim_start();
    let end = if rest.starts_with('(') {
        rest.find(')').map(|i| i + 1)
    } else {
        rest.find([',', '}'])
    }
    .ok_or_else(|| NpyError::Header(format!("'{key}' entry is not closed")))?;
    Ok(rest[..end].trim())
}

fn parse_header(dict: &str) -> Result<Header, NpyError> {
    let descr = entry(dict, "descr")?.trim_matches(['\'', '"']);
    let dtype = match descr {
        "<f8" | "=f8" => Dtype::F8Le,
        ">f8" => Dtype::F8Be,
        "<f4" | "=f4" => Dtype::F4Le,
        other => return Err(NpyError::Dtype(other.to_string())),
    };
    let fortran = match entry(dict, "fortran_order")? {
        "True" => true,
        "False" => false,
        other => return Err(NpyError::Header(format!("fortran_order is '{other}'"))),
    };
    let shape_text = entry(dict, "shape")?;
    let inner = shape_text
        .strip_prefix('(')
        .and_then(|s| s.strip_suffix(')'))
        .ok_or_else(|| NpyError::Header(format!("shape '{shape_text}' is not a tuple")))?;
    let shape = inner
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            s.parse::<usize>()
                .map_err(|_| NpyError::Header(format!("shape entry '{s}' is not a size")))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Header {
        dtype,
        fortran,
        shape,
    })
}

/// The first bytes of every `.npy` file.
pub(crate) const MAGIC: &[u8] = b"\x93NUMPY";

/// Bytes [`read_from`] takes from its reader at a time (a multiple of every element size).
const CHUNK: usize = 1 << 16;

/// Samples per channel [`read_from`] makes room for at first; it then doubles the room as
/// the data arrives, up to the rows the header gives (see [`Fill::new`]).
const FIRST_ROOM: usize = 1 << 12;

/// Why [`read_from`] failed: the file or its reader.
pub type ReadFromError = crate::io::ReadFromError<NpyError>;

impl From<NpyError> for ReadFromError {
    fn from(e: NpyError) -> Self {
        ReadFromError::File(e)
    }
}

/// One `read` call that is retried when interrupted, as `read_to_end` does.
fn read_some<R: Read + ?Sized>(reader: &mut R, buf: &mut [u8]) -> io::Result<usize> {
    loop {
        match reader.read(buf) {
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            other => return other,
        }
    }
}

/// Reads the magic number, version, header length and header dict, leaving the reader at
/// the first data byte. The checks and messages are those of the file read whole: a file
/// under 10 bytes or without the magic is "not an .npy file", version 2 or 3 needs 12 bytes
/// before its version counts as known, and a header longer than the rest is "cut short"
/// (read as it arrives, so a header length the file does not have is never allocated).
fn read_header<R: Read + ?Sized>(reader: &mut R) -> Result<String, ReadFromError> {
    let mut head = Vec::with_capacity(12);
    Read::take(&mut *reader, 10).read_to_end(&mut head)?;
    if head.len() < 10 || &head[..6] != MAGIC {
        return Err(NpyError::Header(
            "not an .npy file (it does not start with \\x93NUMPY)".into(),
        )
        .into());
    }
    let version = head[6];
    let (len, start) = match version {
        1 => (u16::from_le_bytes([head[8], head[9]]) as usize, 10usize),
        2 | 3 if Read::take(&mut *reader, 2).read_to_end(&mut head)? == 2 => (
            u32::from_le_bytes([head[8], head[9], head[10], head[11]]) as usize,
            12,
        ),
        // Also 2 or 3 with fewer than 12 bytes, as for the file read whole.
        v => return Err(NpyError::Header(format!("format version {v} is not known")).into()),
    };
    let cut = || NpyError::Header("the header is cut short".into());
    start.checked_add(len).ok_or_else(cut)?;
    let mut dict = Vec::new();
    // Grows as bytes arrive, so a length the file does not have is never allocated.
    Read::take(&mut *reader, len as u64).read_to_end(&mut dict)?;
    if dict.len() < len {
        return Err(cut().into());
    }
    String::from_utf8(dict).map_err(|_| NpyError::Header("the header is not text".into()).into())
}

/// What a valid header says about the data that follows it.
struct Layout {
    dtype: Dtype,
    fortran: bool,
    rows: usize,
    cols: usize,
    /// Bytes of data the header calls for (saturated).
    data_bytes: usize,
}

/// Checks the header dict as [`read`] does, in its order: the dict, the dimensions, the
/// channel count, at least 2 samples, then `max_values`.
fn layout(dict: &str, max_values: usize) -> Result<Layout, NpyError> {
    let h = parse_header(dict)?;
    let (rows, cols) = match h.shape[..] {
        [m] => (m, 1),
        [m, n] => (m, n),
        _ => {
            return Err(NpyError::Shape(format!(
                "{:?} has {} dimensions; give (samples,) or (samples, channels)",
                h.shape,
                h.shape.len()
            )))
        }
    };
    if cols == 0 || cols > MAX_GYROS {
        let hint = if rows <= MAX_GYROS && cols > MAX_GYROS {
            "; it looks like channels × samples: save the transpose"
        } else {
            ""
        };
        return Err(NpyError::Shape(format!(
            "({rows}, {cols}) has {cols} channels; 1 to {MAX_GYROS} are allowed (rows are samples){hint}"
        )));
    }
    if rows < 2 {
        return Err(NpyError::Shape(format!(
            "{}; a record needs at least 2",
            crate::format::count(rows, "sample", "samples")
        )));
    }
    let values = rows.saturating_mul(cols);
    if values > max_values {
        return Err(NpyError::TooLarge {
            values,
            limit: max_values,
        });
    }
    Ok(Layout {
        dtype: h.dtype,
        fortran: h.fortran,
        rows,
        cols,
        data_bytes: values.saturating_mul(h.dtype.size()),
    })
}

/// The channels filled from the data bytes in file order (C order row by row, Fortran
/// order channel by channel), with the first NaN or infinity of each channel noted rather
/// than returned, so that [`Fill::finish`] can report the one [`read`] reports (the lowest
/// channel, then the lowest sample in it) and a length error before it.
struct Fill {
    dtype: Dtype,
    fortran: bool,
    rows: usize,
    cols: usize,
    channels: Vec<Vec<f64>>,
    /// The first non-finite row of each channel (0-based).
    bad: Vec<Option<usize>>,
    /// Row and channel of the next value.
    row: usize,
    col: usize,
}

impl Fill {
    /// Room for [`FIRST_ROOM`] samples per channel, doubled as samples arrive, so that a
    /// header calling for more data than the file holds allocates no more than that or
    /// twice what is there (not what the header claims, which could be terabytes).
    fn new(l: &Layout) -> Fill {
        let room = l.rows.min(FIRST_ROOM);
        Fill {
            dtype: l.dtype,
            fortran: l.fortran,
            rows: l.rows,
            cols: l.cols,
            channels: (0..l.cols).map(|_| Vec::with_capacity(room)).collect(),
            bad: vec![None; l.cols],
            row: 0,
            col: 0,
        }
    }

    /// Takes whole values in file order; never more than the layout's rows × cols.
    fn feed(&mut self, data: &[u8]) {
        match self.dtype {
            Dtype::F8Le => self.feed_as::<8>(data, |b| Dtype::F8Le.value(b)),
            Dtype::F8Be => self.feed_as::<8>(data, |b| Dtype::F8Be.value(b)),
            Dtype::F4Le => self.feed_as::<4>(data, |b| Dtype::F4Le.value(b)),
        }
    }

    #[inline(always)]
    fn feed_as<const N: usize>(&mut self, data: &[u8], value: impl Fn(&[u8]) -> f64) {
        debug_assert_eq!(data.len() % N, 0);
        let rows = self.rows;
        if self.fortran {
            let mut rest = data;
            while !rest.is_empty() {
                let take = (rows - self.row).min(rest.len() / N);
                let (now, later) = rest.split_at(take * N);
                let ch = &mut self.channels[self.col];
                reserve(ch, take, rows);
                for (i, b) in now.chunks_exact(N).enumerate() {
                    let v = value(b);
                    if !v.is_finite() && self.bad[self.col].is_none() {
                        self.bad[self.col] = Some(self.row + i);
                    }
                    ch.push(v);
                }
                self.row += take;
                if self.row == rows {
                    self.row = 0;
                    self.col += 1;
                }
                rest = later;
            }
        } else {
            let cols = self.cols;
            let mut col = self.col;
            let mut row = self.row;
            let ahead = (data.len() / N).div_ceil(cols);
            for ch in &mut self.channels {
                reserve(ch, ahead, rows);
            }
            for b in data.chunks_exact(N) {
                let v = value(b);
                if !v.is_finite() && self.bad[col].is_none() {
                    self.bad[col] = Some(row);
                }
                self.channels[col].push(v);
                col += 1;
                if col == cols {
                    col = 0;
                    row += 1;
                }
            }
            self.col = col;
            self.row = row;
        }
    }

    /// The channels, or why not: a length other than the header's first, then the first
    /// non-finite value in channel-major order.
    fn finish(self, expected: usize, got: usize) -> Result<Vec<Vec<f64>>, NpyError> {
        if got != expected {
            return Err(NpyError::Length { expected, got });
        }
        if let Some((c, r)) = self
            .bad
            .iter()
            .enumerate()
            .find_map(|(c, b)| b.map(|r| (c, r)))
        {
            return Err(NpyError::NotFinite {
                sample: r + 1,
                channel: c + 1,
            });
        }
        Ok(self.channels)
    }
}

/// Room in `ch` for `more` samples (at most up to `rows`), doubling it when short, so a
/// channel ends with [`channel_capacity`] exactly when all its samples come (see
/// [`Fill::new`]).
fn reserve(ch: &mut Vec<f64>, more: usize, rows: usize) {
    let full = channel_capacity(rows);
    let need = ch.len() + more;
    let need = if need >= rows { full } else { need };
    if need > ch.capacity() {
        let target = need.max(ch.capacity().saturating_mul(2)).min(full);
        ch.reserve_exact(target - ch.len());
    }
}

/// Reads an `.npy` file's bytes into a record at `sample_rate_hz`, refusing more than
/// `max_values` values before storing any.
pub fn read(bytes: &[u8], sample_rate_hz: f64, max_values: usize) -> Result<Record, NpyError> {
    read_from(&mut &bytes[..], sample_rate_hz, max_values).map_err(ReadFromError::in_memory)
}

/// [`read`] of an `.npy` file from `reader`, a piece at a time (e.g. a file never held
/// whole): the same record and the same errors as `read` of the same bytes, the reader's
/// own failures as [`ReadFromError::Io`]. Besides the record it holds the header and a
/// buffer of 64 KiB. The rate is checked before anything is read; the header is checked
/// before any sample is stored; the rest is read to its end, past the data the header
/// calls for, to count the bytes of a file too long (as `read` reports them).
///
/// # Errors
/// As [`read`], or the reader's.
pub fn read_from<R: Read + ?Sized>(
    reader: &mut R,
    sample_rate_hz: f64,
    max_values: usize,
) -> Result<Record, ReadFromError> {
    let channels = channels_from(reader, sample_rate_hz, max_values)?;
    let names = default_names(channels.len());
    Ok(Record::new(sample_rate_hz, names, channels).map_err(NpyError::from)?)
}

/// [`read_from`]'s channels, with its checks but [`Record::new`]'s (the shared step's).
pub(crate) fn channels_from<R: Read + ?Sized>(
    reader: &mut R,
    sample_rate_hz: f64,
    max_values: usize,
) -> Result<Vec<Vec<f64>>, ReadFromError> {
    check_rate(sample_rate_hz).map_err(NpyError::from)?;
    let dict = read_header(reader)?;
    let l = layout(&dict, max_values)?;
    drop(dict);
    let size = l.dtype.size();
    let mut fill = Fill::new(&l);
    let mut buf = vec![0u8; CHUNK];
    // Data bytes read (at most the header's), and those in `buf` not fed yet (part of a value).
    let (mut taken, mut pending) = (0usize, 0usize);
    while taken < l.data_bytes {
        let room = (CHUNK - pending).min(l.data_bytes - taken);
        let n = read_some(reader, &mut buf[pending..pending + room])?;
        if n == 0 {
            break;
        }
        taken += n;
        pending += n;
        let whole = pending - pending % size;
        fill.feed(&buf[..whole]);
        buf.copy_within(whole..pending, 0);
        pending -= whole;
    }
    // A file longer than the header says: its extra bytes are counted, not kept.
    let extra = if taken == l.data_bytes {
        io::copy(reader, &mut io::sink())?
    } else {
        0
    };
    let got = taken.saturating_add(usize::try_from(extra).unwrap_or(usize::MAX));
    Ok(fill.finish(l.data_bytes, got)?)
}

#[cfg(test)]
mod tests;
