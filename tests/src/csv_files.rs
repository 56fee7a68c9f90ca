//! The CSV reader against files written by pandas and NumPy (`tests/fixtures/logs/`, written
//! by its `make_fixtures.py`): every name and every value as pandas reads it back (the
//! `.expected` files), converted from the unit the header states, and the stamps' rate,
//! jitter and gaps worked out here from pandas' stamps.

use gyroarray::io::input::{load, LoadOptions};
use gyroarray::io::log::{Format, Quantity, Unit};
use gyroarray::record::Gap;
use gyroarray::units::{mdeg_s_to_deg_s, rad_s_to_deg_s};

macro_rules! fixture {
    ($name:literal) => {
        (
            include_bytes!(concat!("../fixtures/logs/", $name)).as_slice(),
            include_str!(concat!("../fixtures/logs/", $name, ".expected")),
        )
    };
}

/// pandas' reading: the column names and the columns of values.
fn pandas(expected: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut lines = expected.lines();
    let names: Vec<String> = lines
        .next()
        .expect("a header")
        .split('\t')
        .map(String::from)
        .collect();
    let mut columns = vec![Vec::new(); names.len()];
    for line in lines {
        for (c, v) in line.split('\t').enumerate() {
            columns[c].push(v.parse::<f64>().expect("pandas wrote a number"));
        }
    }
    (names, columns)
}

fn same(what: &str, got: &[f64], want: impl Iterator<Item = f64>) -> Result<(), String> {
    let want: Vec<f64> = want.collect();
    if got.len() != want.len() {
        return Err(format!(
            "{what}: {} values, pandas {}",
            got.len(),
            want.len()
        ));
    }
    match got
        .iter()
        .zip(&want)
        .position(|(a, b)| a.to_bits() != b.to_bits())
    {
        Some(k) => Err(format!(
            "{what}[{k}]: {} against pandas' {}",
            got[k], want[k]
        )),
        None => Ok(()),
    }
}

/// EuRoC: ns stamps with jitter and 5 dropped samples, rad/s gyros, accelerometers listed.
fn euroc() -> Result<(), String> {
    let (bytes, expected) = fixture!("euroc_imu0.csv");
    let (names, cols) = pandas(expected);
    let l = load(bytes, &LoadOptions::new(None, usize::MAX)).map_err(|e| e.to_string())?;
    let r = &l.record;
    if l.report.format != Format::Euroc || r.names() != ["w_RS_S_x", "w_RS_S_y", "w_RS_S_z"] {
        return Err(format!(
            "EuRoC read as {:?}: {:?}",
            l.report.format,
            r.names()
        ));
    }
    for c in 0..3 {
        same(
            &names[c + 1],
            &r.channels()[c],
            cols[c + 1].iter().map(|&v| rad_s_to_deg_s(v)),
        )?;
    }
    for (name, ch) in names[4..7].iter().zip(&l.report.channels[3..6]) {
        if ch.quantity != Quantity::Acceleration || ch.unit != Unit::MPerS2 || ch.chosen {
            return Err(format!("{name}: {ch:?}"));
        }
    }
    // The gaps and the rate from pandas' stamps: a step over 1.5 T is round(step/T) − 1
    // missing samples, T = 10 ms the nominal step. pandas reads the stamps as int64; as
    // float64 ns (256 ns apart at 1.4·10¹⁸) the span would be off by 10⁻⁸.
    let ns: Vec<i64> = expected
        .lines()
        .skip(1)
        .map(|l| l.split('\t').next().and_then(|v| v.parse().ok()))
        .collect::<Option<_>>()
        .ok_or("pandas wrote stamps that are not int64")?;
    let t: Vec<f64> = ns.iter().map(|&v| (v - ns[0]) as f64 / 1e9).collect();
    let mut gaps = Vec::new();
    for k in 1..t.len() {
        let step = t[k] - t[k - 1];
        if step > 0.015 {
            gaps.push(Gap {
                at: k,
                missing: (step / 0.01).round() as usize - 1,
            });
        }
    }
    if r.gaps() != gaps
        || gaps
            != [
                Gap {
                    at: 600,
                    missing: 3,
                },
                Gap {
                    at: 1497,
                    missing: 2,
                },
            ]
    {
        return Err(format!("gaps {:?}, from pandas' stamps {gaps:?}", r.gaps()));
    }
    let want = (t.len() - 1 + 5) as f64 / (t[t.len() - 1] - t[0]);
    if (r.sample_rate_hz() - want).abs() > 1e-9 * want || (want - 100.0).abs() > 0.01 {
        return Err(format!(
            "rate {} Hz, from pandas' stamps {want}",
            r.sample_rate_hz()
        ));
    }
    let j = l.report.jitter.ok_or("no jitter")?;
    if !(j.max_s > 3e-4 && j.max_s < 4.1e-4 && j.off_by_1pct > t.len() / 2) {
        return Err(format!("jitter of ±0.2 ms read as {j:?}"));
    }
    Ok(())
}

/// pandas' QUOTE_ALL with a comma and quotes in names, CRLF, a BOM; units in brackets.
fn quoted() -> Result<(), String> {
    let (bytes, expected) = fixture!("pandas_quoted.csv");
    let (names, cols) = pandas(expected);
    let l = load(bytes, &LoadOptions::new(None, usize::MAX)).map_err(|e| e.to_string())?;
    let r = &l.record;
    if r.names() != ["gyro, x", "gyro \"y\""] || names[1] != "gyro, x [deg/s]" {
        return Err(format!("names {:?}, pandas {names:?}", r.names()));
    }
    same("gyro, x", &r.channels()[0], cols[1].iter().copied())?;
    same(
        "gyro \"y\"",
        &r.channels()[1],
        cols[2].iter().map(|&v| rad_s_to_deg_s(v)),
    )?;
    let want = (cols[0].len() - 1) as f64 / (cols[0][cols[0].len() - 1] - cols[0][0]);
    if r.sample_rate_hz() != want {
        return Err(format!("rate {} against {want}", r.sample_rate_hz()));
    }
    Ok(())
}

/// NumPy's savetxt: a `# ` header line, spaces, ms stamps, mdps.
fn savetxt() -> Result<(), String> {
    let (bytes, expected) = fixture!("numpy_savetxt.txt");
    let (_, cols) = pandas(expected);
    let l = load(bytes, &LoadOptions::new(None, usize::MAX)).map_err(|e| e.to_string())?;
    let r = &l.record;
    if r.names() != ["gx_mdps", "gy_mdps"] || (r.sample_rate_hz() - 400.0).abs() > 1e-9 {
        return Err(format!("{:?} at {} Hz", r.names(), r.sample_rate_hz()));
    }
    same(
        "gx_mdps",
        &r.channels()[0],
        cols[1].iter().map(|&v| mdeg_s_to_deg_s(v)),
    )?;
    same(
        "gy_mdps",
        &r.channels()[1],
        cols[2].iter().map(|&v| mdeg_s_to_deg_s(v)),
    )
}

/// Every fixture.
pub fn check_all() -> Result<(), String> {
    euroc()?;
    quoted()?;
    savetxt()
}
