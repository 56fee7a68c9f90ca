//! [`read_from`] against [`read`] and against what each file must read to: the files NumPy
//! wrote (`tests/fixtures/npy/`), the fuzz corpus and files made here (every cut, every
//! place of a NaN or infinity, trailing bytes, odd headers, random files), through readers
//! that hand over the bytes in small and irregular pieces.

use std::io;

use proptest::prelude::*;

use super::*;

mod support;

use support::*;

/// What each fixture, with `data_bytes` bytes of data, must read to. NumPy wrote
/// `arange(M·N)/3 − 1.5` reshaped to (M, N) in C order (the fixtures' README); the shapes
/// and types are in the file names.
fn fixture_expect(name: &str, data_bytes: usize) -> Expect {
    let numpy = |shape: &[usize], size: usize| {
        let n = shape.get(1).copied().unwrap_or(1);
        expect_data(shape, usize::MAX, size, data_bytes, |r, c| {
            let v = (r * n + c) as f64 / 3.0 - 1.5;
            if size == 4 {
                f64::from(v as f32)
            } else {
                v
            }
        })
    };
    match name {
        "big_endian_4x2.npy" => numpy(&[4, 2], 8),
        "c_order_5x3.npy" | "fortran_5x3.npy" | "truncated.npy" => numpy(&[5, 3], 8),
        "channels_by_samples.npy" => numpy(&[4, 100], 8),
        "float32_6.npy" => numpy(&[6], 4),
        "int64_3.npy" => Expect::Error(NpyError::Dtype("<i8".into())),
        // NumPy's values with a NaN put at sample 3 of channel 2.
        "nan_4x2.npy" if data_bytes == 64 => Expect::Error(NpyError::NotFinite {
            sample: 3,
            channel: 2,
        }),
        "nan_4x2.npy" => numpy(&[4, 2], 8),
        "one_d_7.npy" => numpy(&[7], 8),
        "three_d.npy" => numpy(&[2, 2, 2], 8),
        "version2_3x2.npy" => numpy(&[3, 2], 8),
        other => panic!("no expectation for the fixture {other}"),
    }
}

fn fixtures() -> Vec<(String, Vec<u8>)> {
    files_in(&repo().join("tests/fixtures/npy"))
        .into_iter()
        .filter(|(path, _)| path.ends_with(".npy"))
        .map(|(path, bytes)| {
            let name = path.rsplit('/').next().expect("a file name").to_string();
            (name, bytes)
        })
        .collect()
}

fn fixture(name: &str) -> Vec<u8> {
    let (_, bytes) = fixtures()
        .into_iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("no fixture {name}"));
    bytes
}

#[test]
fn numpy_fixtures() {
    let fixtures = fixtures();
    assert!(fixtures.len() >= 11, "{} fixtures", fixtures.len());
    let mut accepted = 0;
    for (name, bytes) in &fixtures {
        accepted += usize::from(same_everywhere(bytes, name));
        let data = bytes.len() - data_start(bytes);
        verify(bytes, usize::MAX, &fixture_expect(name, data), name);
        // One byte too many, and the same file cut one byte short.
        let longer = [bytes.as_slice(), &[0]].concat();
        verify(&longer, usize::MAX, &fixture_expect(name, data + 1), name);
        let shorter = &bytes[..bytes.len() - 1];
        verify(shorter, usize::MAX, &fixture_expect(name, data - 1), name);
    }
    // C order, Fortran order, 1-D, big-endian, format 2.0, float32.
    assert_eq!(accepted, 6);
    let wide = read(&fixture("channels_by_samples.npy"), 200.0, usize::MAX).unwrap_err();
    assert!(wide.to_string().contains("save the transpose"), "{wide}");
}

/// The saved fuzz inputs (their first two bytes pick the rate and limit of `fuzz_npy`; read
/// here both as files whole and without those bytes).
#[test]
fn fuzz_corpus_streams_alike() {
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
    let made = [
        ("C 5x3 <f8 v1", Gen::new(1, "<f8", false, 5, Some(3))),
        ("F 4x2 <f4 v2", Gen::new(2, "<f4", true, 4, Some(2))),
        ("1-D 3 >f8 v3", Gen::new(3, ">f8", false, 3, None)),
    ];
    let mut cases: Vec<(String, Vec<u8>, Expect)> = made
        .iter()
        .map(|(what, g)| {
            let bytes = g.bytes();
            let data = bytes.len() - data_start(&bytes);
            (what.to_string(), bytes, g.expect(data, usize::MAX))
        })
        .collect();
    for name in ["c_order_5x3.npy", "version2_3x2.npy"] {
        let bytes = fixture(name);
        let data = bytes.len() - data_start(&bytes);
        cases.push((name.to_string(), bytes, fixture_expect(name, data)));
    }
    for (what, bytes, whole) in &cases {
        assert!(matches!(whole, Expect::Channels(_)), "{what}");
        verify(bytes, usize::MAX, whole, what);
        for cut in 0..bytes.len() {
            let want = Expect::Error(cut_error(bytes, cut));
            verify(
                &bytes[..cut],
                usize::MAX,
                &want,
                &format!("{what} cut at {cut}"),
            );
        }
        let data = bytes.len() - data_start(bytes);
        for extra in [1, 3, 8, 100, 70_000] {
            let long = [bytes.as_slice(), &vec![0x7f; extra]].concat();
            let want = Expect::Error(NpyError::Length {
                expected: data,
                got: data + extra,
            });
            verify(&long, usize::MAX, &want, &format!("{what} +{extra}"));
        }
    }
}

#[test]
fn the_first_non_finite_value_in_channel_order() {
    let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
    for descr in ["<f8", ">f8", "<f4"] {
        for fortran in [false, true] {
            let base = Gen::new(1, descr, fortran, 6, Some(3));
            let data = base.values.len() * if descr == "<f4" { 4 } else { 8 };
            let what = format!("{descr} fortran {fortran}");
            for i in 0..18 {
                let one = base.clone().with(i, bad[i % 3]);
                let want = one.expect(data, usize::MAX);
                assert!(
                    matches!(want, Expect::Error(NpyError::NotFinite { .. })),
                    "{what} {i}"
                );
                let bytes = one.bytes();
                verify(&bytes, usize::MAX, &want, &format!("{what} {i}"));
                // Cut, or one byte over: the length is refused first.
                let cut = &bytes[..bytes.len() - 1];
                verify(cut, usize::MAX, &one.expect(data - 1, usize::MAX), &what);
                let over = [bytes.as_slice(), &[1]].concat();
                verify(&over, usize::MAX, &one.expect(data + 1, usize::MAX), &what);
                for j in i + 1..18 {
                    let two = one.clone().with(j, bad[j % 3]);
                    let want = two.expect(data, usize::MAX);
                    verify(&two.bytes(), usize::MAX, &want, &format!("{what} {i} {j}"));
                }
            }
        }
    }
}

/// Headers refused, or accepted at their edge, one check at a time.
#[test]
fn header_and_shape_cases() {
    let values = [1.0, 2.0, 3.0, 4.0];
    let pairs = encode("<f8", &values);
    let header = |m: &str| Expect::Error(NpyError::Header(m.to_string()));
    let not_npy = header("not an .npy file (it does not start with \\x93NUMPY)");
    let cut = header("the header is cut short");
    let version = |v: u8| header(&format!("format version {v} is not known"));
    // A file of `values` with this shape, element size and data length, as it must read.
    let of_values = |shape: &[usize], fortran: bool, size: usize, data: usize| {
        let rows = shape.first().copied().unwrap_or(0);
        let cols = shape.get(1).copied().unwrap_or(1);
        expect_data(shape, usize::MAX, size, data, |r, c| {
            values[if fortran { c * rows + r } else { r * cols + c }]
        })
    };
    let two_by_two = of_values(&[2, 2], false, 8, 32);
    let mut cases: Vec<(String, Vec<u8>, Expect)> = Vec::new();
    let mut add = |what: &str, bytes: Vec<u8>, want: &Expect| {
        cases.push((what.to_string(), bytes, want.clone()));
    };
    add("empty", Vec::new(), &not_npy);
    add("magic only", b"\x93NUMPY".to_vec(), &not_npy);
    add("nine bytes", b"\x93NUMPY\x01\x00\x00".to_vec(), &not_npy);
    add(
        "ten bytes, no header",
        b"\x93NUMPY\x01\x00\x00\x00".to_vec(),
        &header("no 'descr' entry"),
    );
    add("zip", b"PK\x03\x04 not npy at all".to_vec(), &not_npy);
    add(
        "bad magic",
        b"\x93NUMPX\x01\x00\x10\x00{'descr': '<f8'}".to_vec(),
        &not_npy,
    );
    // A 4-byte header length; versions 2 and 3 take two more bytes of it.
    for v in [0u8, 2, 3, 4, 9, 255] {
        let mut b = b"\x93NUMPY".to_vec();
        b.extend_from_slice(&[v, 0, 4, 0]);
        add(&format!("version {v}, 10 bytes"), b.clone(), &version(v));
        b.push(0);
        add(&format!("version {v}, 11 bytes"), b.clone(), &version(v));
        b.push(0);
        let twelve = if v == 2 || v == 3 { &cut } else { &version(v) };
        add(&format!("version {v}, 12 bytes"), b, twelve);
    }
    let good = dict("<f8", false, "(2, 2)");
    for v in [1, 2, 3] {
        add(&format!("version {v}"), npy(v, &good, &pairs), &two_by_two);
        let mut minor = npy(v, &good, &pairs);
        minor[7] = 9;
        add(&format!("version {v}.9"), minor, &two_by_two);
    }
    let mut long = b"\x93NUMPY\x02\x00\xff\xff\xff\xff{'descr'".to_vec();
    add("version 2, 4 GiB header claimed", long.clone(), &cut);
    long[6] = 1;
    add("version 1, 64 KiB header claimed", long, &cut);
    let mut not_text = npy(1, &good, &pairs);
    not_text[20] = 0xff;
    add(
        "header not UTF-8",
        not_text,
        &header("the header is not text"),
    );
    for (d, want) in [
        (
            "{'fortran_order': False, 'shape': (2, 2), }",
            header("no 'descr' entry"),
        ),
        (
            "{'descr': '<f8', 'shape': (2, 2), }",
            header("no 'fortran_order' entry"),
        ),
        (
            "{'descr': '<f8', 'fortran_order': False, }",
            header("no 'shape' entry"),
        ),
        (
            "{'descr': '<f8', 'fortran_order': 0, 'shape': (2, 2), }",
            header("fortran_order is '0'"),
        ),
        (
            "{'descr': '<f8', 'fortran_order': False, 'shape': [2, 2], }",
            header("shape '[2' is not a tuple"),
        ),
        (
            "{'descr': '<f8', 'fortran_order': False, 'shape': (2, x), }",
            header("shape entry 'x' is not a size"),
        ),
        (
            "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2",
            header("'shape' entry is not closed"),
        ),
        (
            "{'descr': '<f8', 'fortran_order': False, 'shape': (-2, 2), }",
            header("shape entry '-2' is not a size"),
        ),
        (
            "{'descr': '<f8', 'fortran_order': False, 'shape': (2,2,), }",
            two_by_two.clone(),
        ),
        (
            "{'descr': \"<f8\", 'fortran_order': False, 'shape': (2, 2)}",
            two_by_two.clone(),
        ),
        ("{'descr': '<f8'", header("'descr' entry is not closed")),
        ("", header("no 'descr' entry")),
    ] {
        add(d, npy(1, d, &pairs), &want);
    }
    for descr in ["<f8", "=f8", ">f8", "<f4", "=f4"] {
        let size = if descr.ends_with("f4") { 4 } else { 8 };
        let whole = encode(descr, &values);
        let want = of_values(&[2, 2], false, size, 4 * size);
        add(descr, npy(1, &dict(descr, false, "(2, 2)"), &whole), &want);
        let half = &whole[..2 * size];
        let want = of_values(&[4], false, size, 2 * size);
        add(descr, npy(1, &dict(descr, false, "(4,)"), half), &want);
    }
    for descr in [">f4", "<i8", "|u1", "<f2", "<c16", "O"] {
        let want = Expect::Error(NpyError::Dtype(descr.to_string()));
        add(descr, npy(1, &dict(descr, false, "(2, 2)"), &pairs), &want);
        add(
            descr,
            npy(1, &dict(descr, false, "(4,)"), &pairs[..16]),
            &want,
        );
    }
    for (shape, dims) in [
        ("()", &[][..]),
        ("(0,)", &[0]),
        ("(1,)", &[1]),
        ("(2,)", &[2]),
        ("(4,)", &[4]),
        ("(1, 4)", &[1, 4]),
        ("(4, 1)", &[4, 1]),
        ("(2, 0)", &[2, 0]),
        ("(0, 2)", &[0, 2]),
        ("(1, 3)", &[1, 3]),
        ("(2, 64)", &[2, 64]),
        ("(2, 65)", &[2, 65]),
        ("(64, 65)", &[64, 65]),
        ("(65, 65)", &[65, 65]),
        ("(65, 0)", &[65, 0]),
        ("(2, 2, 1)", &[2, 2, 1]),
        ("(1, 1, 1, 1)", &[1, 1, 1, 1]),
    ] {
        for fortran in [false, true] {
            let bytes = npy(1, &dict("<f8", fortran, shape), &pairs);
            add(shape, bytes, &of_values(dims, fortran, 8, 32));
        }
    }
    for (what, bytes, want) in &cases {
        same_everywhere(bytes, what);
        verify(bytes, usize::MAX, want, what);
    }
    // The shape messages say what to do.
    let shape = |s: &str| {
        read(&npy(1, &dict("<f8", false, s), &pairs), 1.0, usize::MAX)
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        shape("(2, 2, 1)"),
        "npy shape: [2, 2, 1] has 3 dimensions; give (samples,) or (samples, channels)"
    );
    assert_eq!(
        shape("(1, 4)"),
        "npy shape: 1 sample; a record needs at least 2"
    );
    assert_eq!(
        shape("(2, 65)"),
        "npy shape: (2, 65) has 65 channels; 1 to 64 are allowed (rows are samples); it looks \
         like channels × samples: save the transpose"
    );
    assert_eq!(
        shape("(65, 65)"),
        "npy shape: (65, 65) has 65 channels; 1 to 64 are allowed (rows are samples)"
    );
}

/// A header that calls for far more data than the file holds is a length error, without
/// the room for its samples being allocated up front (which would abort).
#[test]
fn huge_shapes_in_a_small_file() {
    let data = encode("<f8", &[1.0, 2.0, 3.0]);
    for (rows, cols) in [
        (1usize << 40, None),
        (1 << 40, Some(64)),
        (usize::MAX / 3, Some(3)),
        (usize::MAX / 2 + 1, Some(2)),
        (usize::MAX, None),
        (usize::MAX / 8 + 1, Some(1)),
    ] {
        let (shape, dims) = match cols {
            None => (format!("({rows},)"), vec![rows]),
            Some(n) => (format!("({rows}, {n})"), vec![rows, n]),
        };
        let want = expect_data(&dims, usize::MAX, 8, data.len(), |_, _| f64::NAN);
        assert!(
            matches!(want, Expect::Error(NpyError::Length { got: 24, .. })),
            "{shape}"
        );
        for fortran in [false, true] {
            let bytes = npy(1, &dict("<f8", fortran, &shape), &data);
            verify(&bytes, usize::MAX, &want, &shape);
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
        let base = Gen::new(1, descr, fortran, rows, Some(cols));
        let values = rows * cols;
        let data = values * if descr == "<f4" { 4 } else { 8 };
        let bytes = base.bytes();
        let want = base.expect(data, usize::MAX);
        assert!(matches!(want, Expect::Channels(_)), "{what}");
        verify(&bytes, usize::MAX, &want, &what);
        // Read whole or streamed, each channel ends with room for its samples and one
        // more value (for an Allan estimator's cumulative sum), no more.
        let whole = read(&bytes, 200.0, usize::MAX).unwrap();
        let streamed = streamed(&mut &bytes[..], 200.0, usize::MAX).unwrap();
        for r in [&whole, &streamed] {
            assert!(
                r.channels().iter().all(|c| c.capacity() == rows + 1),
                "{what}"
            );
        }
        for index in [values - 1, values / 2, 8191, 8192] {
            let one = base.clone().with(index, f64::NAN);
            let want = one.expect(data, usize::MAX);
            verify(
                &one.bytes(),
                usize::MAX,
                &want,
                &format!("{what} NaN at {index}"),
            );
        }
        let two = base.clone().with(values - 1, f64::NAN).with(1, f64::NAN);
        let two_bytes = two.bytes();
        verify(&two_bytes, usize::MAX, &two.expect(data, usize::MAX), &what);
        let cut = &two_bytes[..two_bytes.len() - 3];
        verify(cut, usize::MAX, &two.expect(data - 3, usize::MAX), &what);
        let cut = &bytes[..bytes.len() - 1];
        verify(cut, usize::MAX, &base.expect(data - 1, usize::MAX), &what);
        let long = [bytes.as_slice(), &[0; 100_001]].concat();
        let want = base.expect(data + 100_001, usize::MAX);
        verify(&long, usize::MAX, &want, &what);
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
    let bytes = Gen::new(1, "<f8", false, 40_000, Some(2)).bytes();
    for at in (0..200).chain([bytes.len() / 2, bytes.len() - 1, bytes.len()]) {
        match read_from(&mut FailsAfter(&bytes[..at]), 200.0, usize::MAX) {
            Err(ReadFromError::Io(e)) => assert_eq!(e.to_string(), "the disk is gone"),
            other => panic!("failing after {at} bytes: {other:?}"),
        }
    }
    // The rate is checked before anything is read, a refused header before the data.
    assert!(matches!(
        read_from(&mut FailsAfter(&[]), 0.0, usize::MAX),
        Err(ReadFromError::File(NpyError::Rate(RateError::NotAllowed(
            _
        ))))
    ));
    let ints = npy(1, &dict("<i8", false, "(2,)"), &[]);
    assert!(matches!(
        read_from(&mut FailsAfter(&ints), 1.0, usize::MAX),
        Err(ReadFromError::File(NpyError::Dtype(_)))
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
    fn random_files_read_as_they_must(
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
        // Mostly ordinary values, sometimes from the pool (NaN, infinities, edges).
        let mut g = Gen::new(version, descr, fortran, rows, cols);
        for (i, v) in g.values.iter_mut().enumerate() {
            match picks.get(i) {
                Some(&p) if p < POOL.len() => *v = POOL[p],
                _ => *v = i as f64 / 7.0 - 3.0,
            }
        }
        let mut bytes = g.bytes();
        let start = data_start(&bytes);
        if change < 0 {
            bytes.truncate(bytes.len().saturating_sub(change.unsigned_abs()));
        } else {
            bytes.extend(std::iter::repeat_n(0x3f, change as usize));
        }
        let want = match bytes.len().checked_sub(start) {
            Some(data) => g.expect(data, limit),
            None => Expect::Error(NpyError::Header("the header is cut short".into())),
        };
        check(&read(&bytes, 200.0, limit), &want, "read");
        let mut r = Pieces { data: &bytes, sizes: &sizes, calls: 0, interrupt: false };
        check(&streamed(&mut r, 200.0, limit), &want, "read_from");
    }
}

/// Times `read` of a 1e6 × 8 float64 file in memory and `read_from` of a slice.
/// `cargo test --release -p gyroarray npy::tests::timing -- --ignored --nocapture`.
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
                assert_eq!(rec.channels().len(), cols);
                dt
            })
            .fold(f64::INFINITY, f64::min)
    };
    let whole = best(&|| read(&bytes, 100.0, usize::MAX).unwrap());
    let from = best(&|| read_from(&mut &bytes[..], 100.0, usize::MAX).unwrap());
    println!("1e6 x 8 <f8, best of 7: read {whole:.1} ms, read_from(slice) {from:.1} ms");
}
