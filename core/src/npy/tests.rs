//! [`read`] and [`read_from`] against the reader as it was before it streamed (kept here,
//! verbatim, as [`reference`]), over the NumPy fixtures, the fuzz corpus and generated
//! edge cases, through readers that hand over the bytes in small and irregular pieces.

use std::io;
use std::path::Path;

use proptest::prelude::*;

use super::*;

/// `split` as it was before [`read_from`]: the header dict and the data bytes.
fn reference_split(bytes: &[u8]) -> Result<(&str, &[u8]), NpyError> {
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

/// `read` as it was before [`read_from`] (channel-major, stopping at the first NaN).
fn reference(bytes: &[u8], sample_rate_hz: f64, max_values: usize) -> Result<Record, NpyError> {
    if !(sample_rate_hz.is_finite() && sample_rate_hz > 0.0) {
        return Err(NpyError::BadRate(sample_rate_hz));
    }
    let (dict, data) = reference_split(bytes)?;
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

/// Hands over at most `sizes[i]` bytes on the i-th call (cycling), and, when `interrupt`,
/// an `Interrupted` error before every other piece.
struct Pieces<'a> {
    data: &'a [u8],
    sizes: &'a [usize],
    calls: usize,
    interrupt: bool,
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
const PIECES: &[&[usize]] = &[&[1], &[1, 3, 7], &[2, 5, 8, 13, 64, 4093], &[70_000, 9]];

/// [`read_from`], with an I/O error a test failure.
fn streamed<R: Read>(reader: &mut R, rate: f64, limit: usize) -> Result<Record, NpyError> {
    read_from(reader, rate, limit).map_err(|e| match e {
        ReadFromError::Npy(e) => e,
        ReadFromError::Io(e) => panic!("an I/O error from a reader that has none: {e}"),
    })
}

/// [`alike`], for the checks alone.
fn same(bytes: &[u8], rate: f64, limit: usize, what: &str) {
    let _ = alike(bytes, rate, limit, what);
}

/// `read` and `read_from` (a slice, then every kind of [`Pieces`]) give what [`reference`]
/// gives; returns that. Compared with `==` and, so that a NaN rate and -0.0 count too, by
/// their debug text.
fn alike(bytes: &[u8], rate: f64, limit: usize, what: &str) -> Result<Record, NpyError> {
    let want = reference(bytes, rate, limit);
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
    check(read(bytes, rate, limit), "read");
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

/// [`same`] at the usual rate and no limit, and at rates and limits that are refused or
/// just allowed; whether the file is accepted at the usual rate.
fn same_everywhere(bytes: &[u8], what: &str) -> bool {
    for rate in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e-300] {
        same(bytes, rate, usize::MAX, what);
    }
    for limit in [0, 1, 2, 14, 15, 16, 1000] {
        same(bytes, 200.0, limit, what);
    }
    alike(bytes, 200.0, usize::MAX, what).is_ok()
}

/// An `.npy` file as NumPy lays it out: magic, version, header length, the dict padded with
/// spaces to a multiple of 64 bytes and ended by a newline, then `data`.
fn npy(version: u8, dict: &str, data: &[u8]) -> Vec<u8> {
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

fn dict(descr: &str, fortran: bool, shape: &str) -> String {
    let order = if fortran { "True" } else { "False" };
    format!("{{'descr': '{descr}', 'fortran_order': {order}, 'shape': {shape}, }}")
}

/// `values` (in file order) as `descr` bytes.
fn encode(descr: &str, values: &[f64]) -> Vec<u8> {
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

/// A file of `rows` × `cols` (1-D when `cols` is `None`) with distinct values in file order.
fn file(version: u8, descr: &str, fortran: bool, rows: usize, cols: Option<usize>) -> Vec<u8> {
    let shape = match cols {
        None => format!("({rows},)"),
        Some(n) => format!("({rows}, {n})"),
    };
    let count = rows * cols.unwrap_or(1);
    let values: Vec<f64> = (0..count).map(|i| i as f64 * 0.37 - 2.5).collect();
    npy(
        version,
        &dict(descr, fortran, &shape),
        &encode(descr, &values),
    )
}

/// Where an `.npy` file's data starts.
fn data_start(bytes: &[u8]) -> usize {
    let (dict, _) = reference_split(bytes).expect("a valid header");
    (if bytes[6] == 1 { 10 } else { 12 }) + dict.len()
}

/// `bytes` with the value at `index` (in file order) replaced by `v`.
fn with_value(bytes: &[u8], descr: &str, index: usize, v: f64) -> Vec<u8> {
    let mut out = bytes.to_vec();
    let enc = encode(descr, &[v]);
    let at = data_start(bytes) + index * enc.len();
    out[at..at + enc.len()].copy_from_slice(&enc);
    out
}

fn files_in(dir: &Path) -> Vec<(String, Vec<u8>)> {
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

fn repo() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

#[test]
fn numpy_fixtures_read_alike() {
    let fixtures: Vec<_> = files_in(&repo().join("tests/fixtures/npy"))
        .into_iter()
        .filter(|(name, _)| name.ends_with(".npy"))
        .collect();
    assert!(fixtures.len() >= 11, "{} fixtures", fixtures.len());
    let mut accepted = 0;
    for (name, bytes) in &fixtures {
        accepted += usize::from(same_everywhere(bytes, name));
        // One byte too many, and the same file cut one byte short.
        same(&[bytes.as_slice(), &[0]].concat(), 200.0, usize::MAX, name);
        same(&bytes[..bytes.len() - 1], 200.0, usize::MAX, name);
    }
    // C order, Fortran order, 1-D, big-endian, format 2.0, float32.
    assert_eq!(accepted, 6);
}

/// The saved fuzz inputs (their first two bytes pick the rate and limit of `fuzz_npy`; read
/// here both as files whole and without those bytes).
#[test]
fn fuzz_corpus_reads_alike() {
    let mut inputs = files_in(&repo().join("tests/fuzz/corpus/fuzz_npy"));
    assert!(!inputs.is_empty(), "no fuzz_npy corpus");
    let artifacts = repo().join("tests/fuzz/artifacts/fuzz_npy");
    if artifacts.is_dir() {
        inputs.extend(files_in(&artifacts));
    }
    for (name, bytes) in &inputs {
        same_everywhere(bytes, name);
        if bytes.len() >= 2 {
            same_everywhere(&bytes[2..], name);
        }
    }
}

#[test]
fn cut_at_every_byte_or_longer() {
    let cases = [
        ("C 5x3 <f8 v1", file(1, "<f8", false, 5, Some(3))),
        ("F 4x2 <f4 v2", file(2, "<f4", true, 4, Some(2))),
        ("1-D 3 >f8 v3", file(3, ">f8", false, 3, None)),
    ];
    for (what, bytes) in &cases {
        assert!(alike(bytes, 200.0, usize::MAX, what).is_ok(), "{what}");
        for cut in 0..bytes.len() {
            let err = alike(&bytes[..cut], 200.0, usize::MAX, what);
            assert!(err.is_err(), "{what} cut at {cut}");
        }
        for extra in [1, 3, 8, 100, 70_000] {
            let long = [bytes.as_slice(), &vec![0x7f; extra]].concat();
            let err = alike(&long, 200.0, usize::MAX, what);
            assert!(
                matches!(err, Err(NpyError::Length { .. })),
                "{what} +{extra}"
            );
        }
    }
}

#[test]
fn the_first_non_finite_value_in_channel_order() {
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for descr in ["<f8", ">f8", "<f4"] {
        for fortran in [false, true] {
            let base = file(1, descr, fortran, 6, Some(3));
            let what = format!("{descr} fortran {fortran}");
            for i in 0..18 {
                let one = with_value(&base, descr, i, bad[i % 3]);
                let err = alike(&one, 200.0, usize::MAX, &what);
                assert!(matches!(err, Err(NpyError::NotFinite { .. })), "{what} {i}");
                // Cut, or one byte over: the length is refused first.
                same(&one[..one.len() - 1], 200.0, usize::MAX, &what);
                same(&[one.as_slice(), &[1]].concat(), 200.0, usize::MAX, &what);
                for j in i + 1..18 {
                    let two = with_value(&one, descr, j, bad[j % 3]);
                    same(&two, 200.0, usize::MAX, &what);
                }
            }
        }
    }
}

/// Headers refused, or accepted at their edge, one check at a time.
#[test]
fn header_and_shape_cases() {
    let pairs = encode("<f8", &[1.0, 2.0, 3.0, 4.0]);
    let mut cases: Vec<(String, Vec<u8>)> = Vec::new();
    let mut add = |what: &str, bytes: Vec<u8>| cases.push((what.to_string(), bytes));
    add("empty", Vec::new());
    add("magic only", b"\x93NUMPY".to_vec());
    add("nine bytes", b"\x93NUMPY\x01\x00\x00".to_vec());
    add(
        "ten bytes, no header",
        b"\x93NUMPY\x01\x00\x00\x00".to_vec(),
    );
    add("zip", b"PK\x03\x04 not npy at all".to_vec());
    add(
        "bad magic",
        b"\x93NUMPX\x01\x00\x10\x00{'descr': '<f8'}".to_vec(),
    );
    for v in [0u8, 2, 3, 4, 9, 255] {
        let mut b = b"\x93NUMPY".to_vec();
        b.extend_from_slice(&[v, 0, 4, 0]);
        add(&format!("version {v}, 10 bytes"), b.clone());
        b.push(0);
        add(&format!("version {v}, 11 bytes"), b.clone());
        b.push(0);
        add(&format!("version {v}, 12 bytes"), b);
    }
    let good = dict("<f8", false, "(2, 2)");
    for v in [1, 2, 3] {
        add(&format!("version {v}"), npy(v, &good, &pairs));
        let mut minor = npy(v, &good, &pairs);
        minor[7] = 9;
        add(&format!("version {v}.9"), minor);
    }
    let mut long = b"\x93NUMPY\x02\x00\xff\xff\xff\xff{'descr'".to_vec();
    add("version 2, 4 GiB header claimed", long.clone());
    long[6] = 1;
    add("version 1, 64 KiB header claimed", long);
    let mut not_text = npy(1, &good, &pairs);
    not_text[20] = 0xff;
    add("header not UTF-8", not_text);
    for d in [
        "{'fortran_order': False, 'shape': (2, 2), }",
        "{'descr': '<f8', 'shape': (2, 2), }",
        "{'descr': '<f8', 'fortran_order': False, }",
        "{'descr': '<f8', 'fortran_order': 0, 'shape': (2, 2), }",
        "{'descr': '<f8', 'fortran_order': False, 'shape': [2, 2], }",
        "{'descr': '<f8', 'fortran_order': False, 'shape': (2, x), }",
        "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2",
        "{'descr': '<f8', 'fortran_order': False, 'shape': (-2, 2), }",
        "{'descr': '<f8', 'fortran_order': False, 'shape': (2,2,), }",
        "{'descr': \"<f8\", 'fortran_order': False, 'shape': (2, 2)}",
        "{'descr': '<f8'",
        "",
    ] {
        add(d, npy(1, d, &pairs));
    }
    for descr in [
        "<f8", "=f8", ">f8", "<f4", "=f4", ">f4", "<i8", "|u1", "<f2", "<c16", "O",
    ] {
        add(descr, npy(1, &dict(descr, false, "(2, 2)"), &pairs));
        add(descr, npy(1, &dict(descr, false, "(4,)"), &pairs[..16]));
    }
    for shape in [
        "()",
        "(0,)",
        "(1,)",
        "(2,)",
        "(4,)",
        "(1, 4)",
        "(4, 1)",
        "(2, 0)",
        "(0, 2)",
        "(1, 3)",
        "(2, 64)",
        "(2, 65)",
        "(64, 65)",
        "(65, 65)",
        "(65, 0)",
        "(2, 2, 1)",
        "(1, 1, 1, 1)",
    ] {
        for fortran in [false, true] {
            add(shape, npy(1, &dict("<f8", fortran, shape), &pairs));
        }
    }
    for (what, bytes) in &cases {
        same_everywhere(bytes, what);
    }
}

/// A header that calls for far more data than the file holds is a length error, without
/// the room for its samples being allocated up front (which would abort).
#[test]
fn huge_shapes_in_a_small_file() {
    let data = encode("<f8", &[1.0, 2.0, 3.0]);
    for shape in [
        format!("({},)", 1u64 << 40),
        format!("({}, 64)", 1u64 << 40),
        format!("({}, 3)", usize::MAX / 3),
        format!("({}, 2)", usize::MAX / 2 + 1),
        format!("({},)", usize::MAX),
        format!("({}, 1)", usize::MAX / 8 + 1),
    ] {
        for fortran in [false, true] {
            let bytes = npy(1, &dict("<f8", fortran, &shape), &data);
            let err = alike(&bytes, 200.0, usize::MAX, &shape);
            assert!(matches!(err, Err(NpyError::Length { .. })), "{shape}");
        }
    }
}

/// Enough data to span many of `read_from`'s buffers, with values cut across them.
#[test]
fn large_files_across_buffers() {
    for (descr, fortran, rows, cols) in [
        ("<f8", false, 30_001, 3),
        ("<f8", true, 30_001, 3),
        (">f8", false, 9_000, 7),
        ("<f4", true, 40_001, 1),
        ("<f4", false, 20_001, 5),
    ] {
        let what = format!("{descr} fortran {fortran} {rows}x{cols}");
        let base = file(1, descr, fortran, rows, Some(cols));
        let rec = alike(&base, 200.0, usize::MAX, &what).expect("valid");
        // Read whole or streamed, each channel ends with room for its samples and one
        // more value (for an Allan estimator's cumulative sum), no more.
        let whole = read(&base, 200.0, usize::MAX).unwrap();
        let streamed = streamed(&mut &base[..], 200.0, usize::MAX).unwrap();
        for r in [&whole, &streamed] {
            assert!(
                r.channels.iter().all(|c| c.capacity() == rows + 1),
                "{what}"
            );
        }
        assert_eq!(rec.channels.len(), cols);
        let values = rows * cols;
        for index in [values - 1, values / 2, 8191, 8192] {
            same(
                &with_value(&base, descr, index, f64::NAN),
                200.0,
                usize::MAX,
                &what,
            );
        }
        let two = with_value(
            &with_value(&base, descr, values - 1, f64::NAN),
            descr,
            1,
            f64::NAN,
        );
        same(&two, 200.0, usize::MAX, &what);
        same(&two[..two.len() - 3], 200.0, usize::MAX, &what);
        same(&base[..base.len() - 1], 200.0, usize::MAX, &what);
        same(
            &[base.as_slice(), &[0; 100_001]].concat(),
            200.0,
            usize::MAX,
            &what,
        );
    }
}

/// A reader that hands over `data` and then fails.
struct FailsAfter<'a>(&'a [u8]);

impl Read for FailsAfter<'_> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        if self.0.is_empty() {
            return Err(io::Error::other("the disk is gone"));
        }
        let n = buf.len().min(self.0.len()).min(5);
        buf[..n].copy_from_slice(&self.0[..n]);
        self.0 = &self.0[n..];
        Ok(n)
    }
}

#[test]
fn reader_failures_come_back_as_io_errors() {
    let bytes = file(1, "<f8", false, 40_000, Some(2));
    for at in (0..200).chain([bytes.len() / 2, bytes.len() - 1, bytes.len()]) {
        match read_from(&mut FailsAfter(&bytes[..at]), 200.0, usize::MAX) {
            Err(ReadFromError::Io(e)) => assert_eq!(e.to_string(), "the disk is gone"),
            other => panic!("failing after {at} bytes: {other:?}"),
        }
    }
    // The rate is checked before anything is read, a refused header before the data.
    assert!(matches!(
        read_from(&mut FailsAfter(&[]), 0.0, usize::MAX),
        Err(ReadFromError::Npy(NpyError::BadRate(_)))
    ));
    let ints = npy(1, &dict("<i8", false, "(2,)"), &[]);
    assert!(matches!(
        read_from(&mut FailsAfter(&ints), 1.0, usize::MAX),
        Err(ReadFromError::Npy(NpyError::Dtype(_)))
    ));
}

const POOL: [f64; 8] = [
    0.5,
    -1.25,
    -0.0,
    1e-310,
    3.4e38,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
];

proptest! {
    #[test]
    fn random_files_read_alike(
        version in 1u8..=3,
        descr in prop::sample::select(vec!["<f8", ">f8", "<f4"]),
        fortran in any::<bool>(),
        rows in 0usize..40,
        cols in prop::option::of(0usize..6),
        picks in prop::collection::vec(0usize..40, 0..300),
        change in -20isize..20,
        sizes in prop::collection::vec(1usize..70, 1..6),
        limit in prop::sample::select(vec![usize::MAX, 7, 40, 100]),
    ) {
        let shape = match cols {
            None => format!("({rows},)"),
            Some(n) => format!("({rows}, {n})"),
        };
        // Mostly ordinary values, sometimes from the pool (NaN, infinities, edges).
        let count = rows * cols.unwrap_or(1);
        let values: Vec<f64> = (0..count)
            .map(|i| match picks.get(i) {
                Some(&p) if p < POOL.len() => POOL[p],
                _ => i as f64 / 7.0 - 3.0,
            })
            .collect();
        let mut bytes = npy(version, &dict(descr, fortran, &shape), &encode(descr, &values));
        if change < 0 {
            bytes.truncate(bytes.len().saturating_sub(change.unsigned_abs()));
        } else {
            bytes.extend(std::iter::repeat_n(0x3f, change as usize));
        }
        let want = reference(&bytes, 200.0, limit);
        prop_assert_eq!(&read(&bytes, 200.0, limit), &want);
        let mut r = Pieces { data: &bytes, sizes: &sizes, calls: 0, interrupt: false };
        prop_assert_eq!(&streamed(&mut r, 200.0, limit), &want);
    }
}

/// Times `read` of a 1e6 × 8 float64 file in memory against the reader before it streamed
/// and `read_from` of a slice. `cargo test --release -p gyroarray npy::tests::timing --
/// --ignored --nocapture`.
#[test]
#[ignore]
fn timing() {
    use std::time::Instant;
    let (rows, cols) = (1_000_000, 8);
    let values: Vec<f64> = (0..rows * cols)
        .map(|i| (i % 1013) as f64 * 0.001)
        .collect();
    let bytes = npy(
        1,
        &dict("<f8", false, &format!("({rows}, {cols})")),
        &encode("<f8", &values),
    );
    let best = |f: &dyn Fn() -> Record| {
        (0..7)
            .map(|_| {
                let t = Instant::now();
                let rec = f();
                let dt = t.elapsed().as_secs_f64() * 1e3;
                assert_eq!(rec.channels.len(), cols);
                dt
            })
            .fold(f64::INFINITY, f64::min)
    };
    let old = best(&|| reference(&bytes, 100.0, usize::MAX).unwrap());
    let new = best(&|| read(&bytes, 100.0, usize::MAX).unwrap());
    let from = best(&|| read_from(&mut &bytes[..], 100.0, usize::MAX).unwrap());
    println!("1e6 x 8 <f8, best of 7: before {old:.1} ms, read {new:.1} ms, read_from(slice) {from:.1} ms");
}
