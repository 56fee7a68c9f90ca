//! NumPy `.npy` arrays of rate samples (format versions 1.0, 2.0 and 3.0).
//!
//! Accepted: dtype `<f8`, `>f8` or `<f4` (widened exactly to f64); shape `(M,)`, one channel
//! of M samples, or `(M, N)`, M samples of N channels (rows are samples, as in a CSV file),
//! in C or Fortran order. The sample rate is not stored in the file and must be given.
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
//! let rec = gyroarray::npy::read(&bytes, 100.0, usize::MAX).unwrap();
//! assert_eq!(rec.channels, vec![vec![0.5, -1.0]]);
//! ```

use core::fmt;

use crate::model::MAX_GYROS;
use crate::record::{default_names, Record};

/// Why an `.npy` file was refused.
#[derive(Clone, Debug, PartialEq)]
pub enum NpyError {
    /// Not an `.npy` file, or its header is cut or malformed.
    Header(String),
    /// The element type is not one this reader takes.
    Dtype(String),
    /// The shape is not (M,) or (M, N) with sensible N.
    Shape(String),
    /// The data part is shorter or longer than the header says.
    Length {
        /// Bytes the header calls for.
        expected: usize,
        /// Bytes present.
        got: usize,
    },
    /// A sample is NaN or infinite.
    NotFinite {
        /// 1-based sample (row) number.
        sample: usize,
        /// 1-based channel number.
        channel: usize,
    },
    /// The sample rate is not a positive finite number.
    BadRate(f64),
    /// More values than the limit.
    TooLarge {
        /// Values in the file.
        values: usize,
        /// The limit.
        limit: usize,
    },
}

impl fmt::Display for NpyError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            NpyError::Header(m) => write!(f, "npy header: {m}"),
            NpyError::Dtype(d) => write!(
                f,
                "npy dtype: '{d}' is not supported; save the array as float64 ('<f8') or float32 ('<f4')"
            ),
            NpyError::Shape(m) => write!(f, "npy shape: {m}"),
            NpyError::Length { expected, got } => write!(
                f,
                "npy data: the header calls for {expected} bytes of data but the file has {got} (truncated?)"
            ),
            NpyError::NotFinite { sample, channel } => write!(
                f,
                "npy data: sample {sample} of channel {channel} is NaN or infinite; remove or repair it"
            ),
            NpyError::BadRate(r) => {
                write!(f, "sample rate: {r} is not allowed; it must be a positive number of Hz")
            }
            NpyError::TooLarge { values, limit } => write!(
                f,
                "npy data: {values} values is above the limit of {limit}; split the log or decimate it"
            ),
        }
    }
}

impl std::error::Error for NpyError {}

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

/// Splits the file into its header dict and its data bytes.
fn split(bytes: &[u8]) -> Result<(&str, &[u8]), NpyError> {
    if bytes.len() < 10 || &bytes[..6] != b"\x93NUMPY" {
        return Err(NpyError::Header(
            "not an .npy file (it does not start with \\x93NUMPY)".into(),
        ));
    }
    let (len, start) = match bytes[6] {
        1 => (u16::from_le_bytes([bytes[8], bytes[9]]) as usize, 10usize),
        2 | 3 if bytes.len() >= 12 => (
            u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize,
            12,
        ),
        v => return Err(NpyError::Header(format!("format version {v} is not known"))),
    };
    let end = start
        .checked_add(len)
        .filter(|&e| e <= bytes.len())
        .ok_or_else(|| NpyError::Header("the header is cut short".into()))?;
    let dict = core::str::from_utf8(&bytes[start..end])
        .map_err(|_| NpyError::Header("the header is not text".into()))?;
    Ok((dict, &bytes[end..]))
}

/// Reads an `.npy` file's bytes into a record at `sample_rate_hz`, refusing more than
/// `max_values` values before storing any.
pub fn read(bytes: &[u8], sample_rate_hz: f64, max_values: usize) -> Result<Record, NpyError> {
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(NpyError::BadRate(sample_rate_hz));
    }
    let (dict, data) = split(bytes)?;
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
            "{rows} sample(s); a record needs at least 2"
        )));
    }
    let values = rows.saturating_mul(cols);
    if values > max_values {
        return Err(NpyError::TooLarge {
            values,
            limit: max_values,
        });
    }
    let size = h.dtype.size();
    if data.len() != values.saturating_mul(size) {
        return Err(NpyError::Length {
            expected: values.saturating_mul(size),
            got: data.len(),
        });
    }
    let mut channels = vec![Vec::with_capacity(rows); cols];
    for (c, ch) in channels.iter_mut().enumerate() {
        for r in 0..rows {
            let index = if h.fortran {
                c * rows + r
            } else {
                r * cols + c
            };
            let v = h.dtype.value(&data[index * size..(index + 1) * size]);
            if !v.is_finite() {
                return Err(NpyError::NotFinite {
                    sample: r + 1,
                    channel: c + 1,
                });
            }
            ch.push(v);
        }
    }
    Ok(Record {
        sample_rate_hz,
        t0_s: 0.0,
        names: default_names(cols),
        channels,
        true_rate: None,
    })
}
