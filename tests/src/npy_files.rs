//! The `.npy` reader against files written by NumPy (`tests/fixtures/npy/`, see its README).

use gyroarray::io::npy::{read, NpyError};
use gyroarray::io::options::RateError;

macro_rules! fixture {
    ($name:literal) => {
        include_bytes!(concat!("../fixtures/npy/", $name)).as_slice()
    };
}

/// NumPy's `arange(m·n)/3 − 1.5` reshaped to (m, n), as channels.
fn expected(m: usize, n: usize) -> Vec<Vec<f64>> {
    (0..n)
        .map(|c| (0..m).map(|r| (r * n + c) as f64 / 3.0 - 1.5).collect())
        .collect()
}

fn ok(bytes: &[u8], m: usize, n: usize, what: &str) -> Result<(), String> {
    let rec = read(bytes, 200.0, usize::MAX).map_err(|e| format!("{what}: {e}"))?;
    if rec.channels() != expected(m, n) {
        return Err(format!("{what}: values differ from NumPy's"));
    }
    Ok(())
}

fn refused(bytes: &[u8], want: fn(&NpyError) -> bool, what: &str) -> Result<(), String> {
    match read(bytes, 200.0, usize::MAX) {
        Err(e) if want(&e) => Ok(()),
        Err(e) => Err(format!("{what}: wrong error: {e}")),
        Ok(_) => Err(format!("{what}: accepted")),
    }
}

/// Every fixture reads to NumPy's values or is refused with the right error.
pub fn check_all() -> Result<(), String> {
    ok(fixture!("c_order_5x3.npy"), 5, 3, "C order")?;
    ok(fixture!("fortran_5x3.npy"), 5, 3, "Fortran order")?;
    ok(fixture!("one_d_7.npy"), 7, 1, "1-D")?;
    ok(fixture!("big_endian_4x2.npy"), 4, 2, "big-endian")?;
    ok(fixture!("version2_3x2.npy"), 3, 2, "format 2.0")?;
    let f32s = read(fixture!("float32_6.npy"), 1.0, usize::MAX).map_err(|e| e.to_string())?;
    let want: Vec<f64> = expected(6, 1)[0]
        .iter()
        .map(|&v| f64::from(v as f32))
        .collect();
    if f32s.channels()[0] != want {
        return Err("float32: not widened exactly".into());
    }
    refused(
        fixture!("int64_3.npy"),
        |e| matches!(e, NpyError::Dtype(d) if d == "<i8"),
        "int64",
    )?;
    refused(
        fixture!("three_d.npy"),
        |e| matches!(e, NpyError::Shape(_)),
        "3-D",
    )?;
    refused(
        fixture!("channels_by_samples.npy"),
        |e| e.to_string().contains("save the transpose"),
        "channels × samples",
    )?;
    refused(
        fixture!("nan_4x2.npy"),
        |e| {
            *e == NpyError::NotFinite {
                sample: 3,
                channel: 2,
            }
        },
        "NaN",
    )?;
    refused(
        fixture!("truncated.npy"),
        |e| matches!(e, NpyError::Length { got, expected } if *got + 5 == *expected),
        "truncated",
    )?;
    refused(
        b"PK\x03\x04 not npy",
        |e| matches!(e, NpyError::Header(_)),
        "zip",
    )?;
    refused(
        &fixture!("c_order_5x3.npy")[..20],
        |e| matches!(e, NpyError::Header(_)),
        "cut header",
    )?;
    match read(fixture!("c_order_5x3.npy"), 200.0, 14) {
        Err(NpyError::TooLarge {
            values: 15,
            limit: 14,
        }) => {}
        other => return Err(format!("limit: {other:?}")),
    }
    match read(fixture!("c_order_5x3.npy"), 0.0, usize::MAX) {
        Err(NpyError::Rate(RateError::NotAllowed(_))) => Ok(()),
        other => Err(format!("rate 0: {other:?}")),
    }
}
