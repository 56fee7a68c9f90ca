//! Readers that hand over bytes in pieces, the comparisons every test makes, `.npy` files
//! built byte by byte, and what such a file must read to, worked out from the format.

use std::io;
use std::path::Path;

use super::super::*;

/// Hands over at most `sizes[i]` bytes on the i-th call (cycling), and, when `interrupt`,
/// an `Interrupted` error before every other piece.
pub(super) struct Pieces<'a> {
    pub(super) data: &'a [u8],
    pub(super) sizes: &'a [usize],
    pub(super) calls: usize,
    pub(super) interrupt: bool,
}

impl Read for Pieces<'_> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        self.calls += 1;
        if self.interrupt && self.calls % 2 == 1 {
            return Err(io::ErrorKind::Interrupted.into());
        }
        let n = self.sizes[self.calls % self.sizes.len()]
            .min(buf.len())
            .min(self.data.len());
        buf[..n].copy_from_slice(&self.data[..n]);
        self.data = &self.data[n..];
        Ok(n)
    }
}

/// The piece sizes every comparison goes through (plus a plain slice).
pub(super) const PIECES: &[&[usize]] = &[&[1], &[1, 3, 7], &[2, 5, 8, 13, 64, 4093], &[70_000, 9]];

/// [`read_from`], with an I/O error a test failure.
pub(super) fn streamed<R: Read>(
    reader: &mut R,
    rate: f64,
    limit: usize,
) -> Result<Record, NpyError> {
    read_from(reader, rate, limit).map_err(|e| match e {
        ReadFromError::File(e) => e,
        ReadFromError::Io(e) => panic!("an I/O error from a reader that has none: {e}"),
    })
}

/// `read_from` (a slice, then every kind of [`Pieces`]) gives what [`read`] of the same
/// bytes gives; returns that. Compared with `==` and, so that a NaN rate and -0.0 count too,
/// by their debug text.
pub(super) fn alike(bytes: &[u8], rate: f64, limit: usize, what: &str) -> Result<Record, NpyError> {
    let want = read(bytes, rate, limit);
    let check = |got: Result<Record, NpyError>, how: &str| {
        if !rate.is_nan() {
            assert_eq!(got, want, "{what}, rate {rate}, limit {limit}: {how}");
        }
        assert_eq!(
            format!("{got:?}"),
            format!("{want:?}"),
            "{what}, rate {rate}, limit {limit}: {how}"
        );
    };
    check(streamed(&mut &bytes[..], rate, limit), "read_from a slice");
    for sizes in PIECES {
        for interrupt in [false, true] {
            let mut r = Pieces {
                data: bytes,
                sizes,
                calls: 0,
                interrupt,
            };
            check(
                streamed(&mut r, rate, limit),
                &format!("read_from pieces of {sizes:?}, interrupted {interrupt}"),
            );
        }
    }
    want
}

/// [`alike`] at rates that are refused (before anything else) or just allowed, and at
/// limits around the sizes of the test files; whether the file is accepted at 200 Hz with
/// no limit.
pub(super) fn same_everywhere(bytes: &[u8], what: &str) -> bool {
    for rate in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let got = alike(bytes, rate, usize::MAX, what);
        assert!(
            matches!(got, Err(NpyError::Rate(RateError::NotAllowed(_)))),
            "{what}, rate {rate}"
        );
    }
    let _ = alike(bytes, 1e-300, usize::MAX, what);
    for limit in [0, 1, 2, 14, 15, 16, 1000] {
        let _ = alike(bytes, 200.0, limit, what);
    }
    alike(bytes, 200.0, usize::MAX, what).is_ok()
}

/// An `.npy` file as NumPy lays it out: magic, version, header length, the dict padded with
/// spaces to a multiple of 64 bytes and ended by a newline, then `data`.
pub(super) fn npy(version: u8, dict: &str, data: &[u8]) -> Vec<u8> {
    let lead = if version == 1 { 10 } else { 12 };
    let mut header = dict.to_string();
    while (lead + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = b"\x93NUMPY".to_vec();
    bytes.extend_from_slice(&[version, 0]);
    if version == 1 {
        bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    } else {
        bytes.extend_from_slice(&(header.len() as u32).to_le_bytes());
    }
    bytes.extend_from_slice(header.as_bytes());
    bytes.extend_from_slice(data);
    bytes
}

pub(super) fn dict(descr: &str, fortran: bool, shape: &str) -> String {
    let order = if fortran { "True" } else { "False" };
    format!("{{'descr': '{descr}', 'fortran_order': {order}, 'shape': {shape}, }}")
}

/// `values` (in file order) as `descr` bytes.
pub(super) fn encode(descr: &str, values: &[f64]) -> Vec<u8> {
    values
        .iter()
        .flat_map(|&v| match descr {
            "<f8" | "=f8" => v.to_le_bytes().to_vec(),
            ">f8" => v.to_be_bytes().to_vec(),
            "<f4" | "=f4" => (v as f32).to_le_bytes().to_vec(),
            _ => panic!("no encoding for {descr}"),
        })
        .collect()
}

/// Where a well-formed `.npy` file's data starts: after the magic, the version, the header
/// length (2 bytes in version 1, else 4) and the header.
pub(super) fn data_start(bytes: &[u8]) -> usize {
    if bytes[6] == 1 {
        10 + usize::from(u16::from_le_bytes([bytes[8], bytes[9]]))
    } else {
        12 + u32::from_le_bytes([bytes[8], bytes[9], bytes[10], bytes[11]]) as usize
    }
}

/// A file made here: the parts of its header and its values in file order.
#[derive(Clone)]
pub(super) struct Gen {
    pub(super) version: u8,
    pub(super) descr: &'static str,
    pub(super) fortran: bool,
    pub(super) shape: Vec<usize>,
    pub(super) values: Vec<f64>,
}

impl Gen {
    /// `rows` × `cols` (1-D when `cols` is `None`) with distinct values in file order.
    pub(super) fn new(
        version: u8,
        descr: &'static str,
        fortran: bool,
        rows: usize,
        cols: Option<usize>,
    ) -> Gen {
        let shape = match cols {
            None => vec![rows],
            Some(n) => vec![rows, n],
        };
        let values = (0..rows * cols.unwrap_or(1))
            .map(|i| i as f64 * 0.37 - 2.5)
            .collect();
        Gen {
            version,
            descr,
            fortran,
            shape,
            values,
        }
    }

    /// The same file with the value at `index` (in file order) replaced by `v`.
    pub(super) fn with(mut self, index: usize, v: f64) -> Gen {
        self.values[index] = v;
        self
    }

    pub(super) fn bytes(&self) -> Vec<u8> {
        let dims: Vec<String> = self.shape.iter().map(usize::to_string).collect();
        let shape = match dims.len() {
            1 => format!("({},)", dims[0]),
            _ => format!("({})", dims.join(", ")),
        };
        npy(
            self.version,
            &dict(self.descr, self.fortran, &shape),
            &encode(self.descr, &self.values),
        )
    }

    /// What the file, cut or lengthened to `data_bytes` bytes of data, must read to.
    pub(super) fn expect(&self, data_bytes: usize, limit: usize) -> Expect {
        let size = if self.descr.ends_with("f4") { 4 } else { 8 };
        let rows = self.shape.first().copied().unwrap_or(0);
        let cols = self.shape.get(1).copied().unwrap_or(1);
        expect_data(&self.shape, limit, size, data_bytes, |r, c| {
            let i = if self.fortran {
                c * rows + r
            } else {
                r * cols + c
            };
            let v = self.values[i];
            if size == 4 {
                f64::from(v as f32)
            } else {
                v
            }
        })
    }
}

/// What a record must be, or why it is refused.
#[derive(Debug, Clone, PartialEq)]
pub(super) enum Expect {
    /// These channels (compared bit for bit).
    Channels(Vec<Vec<f64>>),
    /// A shape error (the message is pinned where it matters, not here).
    Shape,
    /// This error.
    Error(NpyError),
}

/// What a file with a valid dict, `shape` and `size`-byte elements, holding `data_bytes`
/// bytes of data with `value(row, channel)` at each place, must read to: the header's checks
/// in the module's order (dimensions, channels, at least 2 samples, the limit), then the
/// data length, then the first NaN or infinity in channel order (lowest channel, then
/// lowest sample).
pub(super) fn expect_data(
    shape: &[usize],
    limit: usize,
    size: usize,
    data_bytes: usize,
    value: impl Fn(usize, usize) -> f64,
) -> Expect {
    let (rows, cols) = match *shape {
        [m] => (m, 1),
        [m, n] => (m, n),
        _ => return Expect::Shape,
    };
    if cols == 0 || cols > MAX_GYROS || rows < 2 {
        return Expect::Shape;
    }
    let count = rows.saturating_mul(cols);
    if count > limit {
        return Expect::Error(NpyError::TooLarge {
            values: count,
            limit,
        });
    }
    if data_bytes != count.saturating_mul(size) {
        return Expect::Error(NpyError::Length {
            expected: count.saturating_mul(size),
            got: data_bytes,
        });
    }
    let channels: Vec<Vec<f64>> = (0..cols)
        .map(|c| (0..rows).map(|r| value(r, c)).collect())
        .collect();
    for (c, ch) in channels.iter().enumerate() {
        if let Some(r) = ch.iter().position(|v| !v.is_finite()) {
            return Expect::Error(NpyError::NotFinite {
                sample: r + 1,
                channel: c + 1,
            });
        }
    }
    Expect::Channels(channels)
}

/// Asserts that `got` is `want`.
pub(super) fn check(got: &Result<Record, NpyError>, want: &Expect, what: &str) {
    match (got, want) {
        (Ok(rec), Expect::Channels(channels)) => {
            let bits = |chs: &[Vec<f64>]| -> Vec<Vec<u64>> {
                chs.iter()
                    .map(|c| c.iter().map(|v| v.to_bits()).collect())
                    .collect()
            };
            assert_eq!(bits(rec.channels()), bits(channels), "{what}");
            assert_eq!(rec.names(), default_names(channels.len()), "{what}");
            assert_eq!(
                (rec.t0_s(), rec.true_rate().is_none()),
                (0.0, true),
                "{what}"
            );
        }
        (Err(NpyError::Shape(_)), Expect::Shape) => {}
        (Err(e), Expect::Error(want)) => assert_eq!(e, want, "{what}"),
        _ => panic!("{what}: got {got:?}, want {want:?}"),
    }
}

/// [`alike`] (read_from in pieces against read), then `want`.
pub(super) fn verify(bytes: &[u8], limit: usize, want: &Expect, what: &str) {
    check(&alike(bytes, 200.0, limit, what), want, what);
}

/// The error of a well-formed file cut to its first `cut` bytes (short of its end): under
/// 10 bytes it is not an `.npy` file; versions 2 and 3 need 12 bytes to be known; then the
/// header must be whole; then the data is short.
pub(super) fn cut_error(bytes: &[u8], cut: usize) -> NpyError {
    let start = data_start(bytes);
    let header = |m: String| NpyError::Header(m);
    if cut < 10 {
        header("not an .npy file (it does not start with \\x93NUMPY)".into())
    } else if bytes[6] != 1 && cut < 12 {
        header(format!("format version {} is not known", bytes[6]))
    } else if cut < start {
        header("the header is cut short".into())
    } else {
        NpyError::Length {
            expected: bytes.len() - start,
            got: cut - start,
        }
    }
}

pub(super) fn files_in(dir: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.is_file())
        .map(|p| {
            (
                p.display().to_string(),
                std::fs::read(&p).expect("readable"),
            )
        })
        .collect();
    out.sort();
    out
}

pub(super) fn repo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}
