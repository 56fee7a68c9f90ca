//! Tests of the CSV reader.

use super::*;
use crate::io::csv::to_csv;
use crate::record::default_names;

fn opts(rate: Option<f64>) -> LoadOptions {
    LoadOptions {
        sample_rate_hz: rate,
        ..LoadOptions::default()
    }
}

#[test]
fn round_trip_of_written_csv() {
    let rec = Record::new(
        200.0,
        default_names(2),
        vec![vec![0.1, -2.5e-7, 3.0], vec![1e10, 0.0, -0.0]],
    )
    .unwrap()
    .with_true_rate(vec![0.0, 1.5, 2.0])
    .unwrap();
    let back = read(&to_csv(&rec), &opts(None)).unwrap();
    assert_eq!(back.record, rec);
    assert!(back.report.jitter.is_some(), "timed by its time column");
    assert_eq!(
        back.report.details.as_deref(),
        Some("comma delimiter, with a header")
    );
}

#[test]
fn delimiters_bom_crlf_comments_and_no_time_column() {
    for text in [
        "\u{feff}a;b\r\n1;2\r\n3;4\r\n",
        "# logged by hand\na\tb\n1\t2\n\n3\t4\n",
        "a   b\n 1  2\n3 4\n",
        "1,2\n3,4\n",
    ] {
        let d = read(text, &opts(Some(5.0))).unwrap();
        assert_eq!(
            d.record.channels(),
            vec![vec![1.0, 3.0], vec![2.0, 4.0]],
            "{text:?}"
        );
        assert_eq!(d.record.sample_rate_hz(), 5.0);
    }
}

#[test]
fn non_finite_rows_are_dropped_only_on_request_and_listed() {
    let text = "a,b\n1,2\nnan,4\n5,inf\n7,8\n";
    assert_eq!(
        read(text, &opts(Some(1.0))).unwrap_err(),
        CsvError::NotFinite { line: 3, column: 1 }
    );
    let drop = LoadOptions {
        non_finite: NonFinite::DropRows,
        ..opts(Some(1.0))
    };
    let d = read(text, &drop).unwrap();
    assert_eq!(d.report.rows_dropped[0].lines, vec![3, 4]);
    assert_eq!(d.record.channels(), vec![vec![1.0, 7.0], vec![2.0, 8.0]]);
    // A text that is not a number is still refused.
    assert!(matches!(
        read("a\n1\nx\n2\n", &drop),
        Err(CsvError::NotANumber { line: 3, .. })
    ));
}

#[test]
fn errors_name_line_and_column() {
    let e = read("time_s,g\n0,1\n0.1,x1\n", &opts(None)).unwrap_err();
    assert_eq!(
        e,
        CsvError::NotANumber {
            line: 3,
            column: 2,
            text: "x1".into()
        }
    );
    assert!(e.to_string().starts_with("line 3, column 2:"));
    assert_eq!(
        read("time_s,g\n0,1\n0.1,NaN\n", &opts(None)).unwrap_err(),
        CsvError::NotFinite { line: 3, column: 2 }
    );
    assert_eq!(
        read("a,b\n1,2\n3\n", &opts(Some(1.0))).unwrap_err(),
        CsvError::FieldCount {
            line: 3,
            expected: 2,
            got: 1
        }
    );
    assert!(matches!(
        read("a,b\n1,2\n3,4\n", &opts(None)).unwrap_err(),
        CsvError::Rate(RateError::Missing(_))
    ));
    assert_eq!(read("\n\n", &opts(None)).unwrap_err(), CsvError::Empty);
    assert_eq!(
        read("a\n1\n", &opts(Some(1.0))).unwrap_err(),
        CsvError::TooFewRows(1)
    );
    // A gap is kept and reported at its line, not refused.
    let gap = read("t,g\n0,1\n0.1,2\n0.3,3\n0.4,4\n", &opts(None)).unwrap();
    assert_eq!(
        gap.record.gaps(),
        [crate::record::Gap { at: 2, missing: 1 }]
    );
    assert_eq!(gap.report.gaps[0].line, 4);
    assert!(matches!(
        read("t,g\n0,1\n0.1,1\n0.1,1\n", &opts(None)).unwrap_err(),
        CsvError::Time { line: 4, .. }
    ));
    let big = LoadOptions {
        max_values: 3,
        ..opts(Some(1.0))
    };
    assert!(matches!(
        read("1,2\n3,4\n", &big).unwrap_err(),
        CsvError::TooLarge {
            values: 4,
            limit: 3
        }
    ));
}

#[test]
fn time_errors_name_their_line_past_comments_blanks_and_dropped_rows() {
    let drop = LoadOptions {
        non_finite: NonFinite::DropRows,
        ..opts(None)
    };
    // Rows on lines 2, 5, 6, 8, 10 (comment, blank, dropped NaN row, comment between).
    let text = "t,g\n0,1\n# note\n\n0.1,1\n0.2,1\n0.25,nan\n0.3,1\n# gap next\n0.5,1\n";
    assert_eq!(read(text, &drop).unwrap().report.gaps[0].line, 10);
    let back = text.replace("0.5,1", "0.25,1");
    assert!(matches!(
        read(&back, &drop).unwrap_err(),
        CsvError::Time { line: 10, .. }
    ));
    let repeat = "t,g\n# a\n0,1\n\n0.1,1\n0.1,1\n";
    assert!(matches!(
        read(repeat, &drop).unwrap_err(),
        CsvError::Time { line: 6, .. }
    ));
    // The rate check names the first row's line.
    let rate = LoadOptions {
        sample_rate_hz: Some(20.0),
        ..drop
    };
    assert!(matches!(
        read("t,g\n\n# x\n0,1\n0.1,1\n0.2,1\n", &rate).unwrap_err(),
        CsvError::Rate(RateError::Disagrees { line: Some(4), .. })
    ));
    assert_eq!(
        read("t,g\n0,1\n# x\n0.1,1\n0.2,1\n", &opts(None))
            .unwrap()
            .record
            .sample_rate_hz(),
        10.0
    );
}

#[test]
fn channels_have_room_for_their_cumulative_sum() {
    // `allan::oadev_owned` turns a channel into its M + 1 sums in place.
    let d = read("t,a,b\n0,1,2\n0.1,3,4\n0.2,5,6\n", &opts(None)).unwrap();
    for ch in d.record.channels() {
        assert!(ch.capacity() > ch.len(), "{} ≤ {}", ch.capacity(), ch.len());
    }
}

#[test]
fn rfc4180_quotes_delimiters_and_line_ends_inside_fields() {
    let text = "time_s,\"gyro, x\",\"gyro \"\"y\"\"\"\r\n0,\"1.5\",2\r\n0.5,3,4\r\n1,5,6\r\n";
    let d = read(text, &opts(None)).unwrap();
    assert_eq!(
        d.record.names(),
        ["gyro, x".to_string(), "gyro \"y\"".to_string()]
    );
    assert_eq!(
        d.record.channels(),
        vec![vec![1.5, 3.0, 5.0], vec![2.0, 4.0, 6.0]]
    );
    // A quoted field across a line end: the next record's line counts it.
    let e = read("a,\"b\nc\"\n1,2\n\n# c\n3,x", &opts(Some(1.0))).unwrap_err();
    assert_eq!(
        e,
        CsvError::NotANumber {
            line: 6,
            column: 2,
            text: "x".into()
        }
    );
    // A comment with an unbalanced quote does not swallow the rows after it.
    let d = read("a\n# a \"note\n1\n2\n", &opts(Some(1.0))).unwrap();
    assert_eq!(d.record.channels()[0], vec![1.0, 2.0]);
}

/// A `"` inside a field (a unit such as `rate ["/s]`) is a character, not a quote, for the
/// delimiter as for the records; and a comment holding a field that opens with a `"`, or
/// one after spaces, swallows no rows.
#[test]
fn a_lone_quote_in_a_header_unit_or_a_comment_is_a_character() {
    let text = "x [\"/s],y [\"/s]\n# x,\"y\n1,2\n  # by hand\n3,4\n# \"\n5,6";
    let d = read(text, &opts(Some(1.0))).unwrap();
    assert!(d.report.details.unwrap().starts_with("comma delimiter"));
    assert_eq!(d.record.names(), ["x [\"/s]", "y [\"/s]"]);
    assert_eq!(
        d.record.channels(),
        vec![vec![1.0, 3.0, 5.0], vec![2.0, 4.0, 6.0]]
    );
    let e = read(&text.replace("5,6", "5,z"), &opts(Some(1.0))).unwrap_err();
    assert_eq!(
        e,
        CsvError::NotANumber {
            line: 7,
            column: 2,
            text: "z".into()
        }
    );
}

#[test]
fn euroc_header_line_ns_stamps_rad_s_and_accelerometers_kept_apart() {
    let mut text = String::from(
        "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n",
    );
    let t0: u64 = 1_403_636_579_758_555_392;
    for k in 0..50u64 {
        let jitter = if k % 2 == 0 { 150_000 } else { 0 };
        if k == 20 {
            continue;
        }
        text.push_str(&format!(
            "{},0.01,-0.02,0.03,9.8,0.1,0.2\n",
            t0 + k * 5_000_000 + jitter
        ));
    }
    let d = read(&text, &opts(None)).unwrap();
    assert_eq!(d.report.format, crate::io::log::Format::Euroc);
    assert_eq!(d.record.names(), ["w_RS_S_x", "w_RS_S_y", "w_RS_S_z"]);
    assert!(
        (d.record.sample_rate_hz() - 200.0).abs() < 0.2,
        "{}",
        d.record.sample_rate_hz()
    );
    assert_eq!(d.record.gaps(), [crate::record::Gap { at: 20, missing: 1 }]);
    assert_eq!(
        d.record.channels()[1][0],
        crate::units::rad_s_to_deg_s(-0.02)
    );
    assert!(
        d.report
            .rate_from
            .starts_with("from ns stamps (the header says ns)"),
        "{}",
        d.report.rate_from
    );
    let acc = &d.report.channels[3];
    assert_eq!(
        (acc.name.as_str(), acc.quantity, acc.chosen),
        ("a_RS_S_x", crate::io::log::Quantity::Acceleration, false)
    );
    assert!(d.report.jitter.unwrap().off_by_1pct > 20);
    // A column named only `timestamp` holding ns is read as ns, from the stamps' size.
    let plain = text.replacen("#timestamp [ns]", "timestamp", 1);
    let d = read(&plain, &opts(None)).unwrap();
    assert!((d.record.sample_rate_hz() - 200.0).abs() < 0.2);
    assert!(
        d.report.rate_from.contains("Unix time in ns"),
        "{}",
        d.report.rate_from
    );
}

#[test]
fn time_units_from_the_name_or_the_steps() {
    let rate = |text: &str| read(text, &opts(None)).unwrap().record.sample_rate_hz();
    assert_eq!(rate("t_ms,g\n0,1\n10,2\n20,3\n"), 100.0);
    assert_eq!(rate("time [us],g\n0,1\n1000,2\n2000,3\n"), 1000.0);
    // Steps of 1 µs-like size from boot: 2500 → µs (400 Hz).
    assert_eq!(rate("timestamp,g\n1000,1\n3500,2\n6000,3\n"), 400.0);
    assert_eq!(rate("t,g\n0,1\n0.01,2\n0.02,3\n"), 100.0);
}

#[test]
fn units_in_the_header_and_the_users_choice() {
    let text = "time_s,gx [rad/s],gy (deg/s),gz_mdps\n0,1,1,1000\n0.1,2,2,2000\n0.2,3,3,3000\n";
    let d = read(text, &opts(None)).unwrap();
    let deg = crate::units::rad_s_to_deg_s;
    assert_eq!(d.record.channels()[0], vec![deg(1.0), deg(2.0), deg(3.0)]);
    assert_eq!(d.record.channels()[1], vec![1.0, 2.0, 3.0]);
    assert_eq!(d.record.channels()[2], vec![1.0, 2.0, 3.0]);
    assert!(d
        .report
        .notes
        .iter()
        .any(|n| n.starts_with("the channels are in different units")));
    let chosen = LoadOptions {
        columns: "gy (deg/s),2".parse().unwrap(),
        ..opts(None)
    };
    assert!(
        matches!(read(text, &chosen), Err(CsvError::Columns(_))),
        "a name with its unit is not the name"
    );
    let chosen = LoadOptions {
        columns: "gy,1".parse().unwrap(),
        units: Some(crate::io::log::Unit::RadPerS),
        ..opts(None)
    };
    let d = read(text, &chosen).unwrap();
    assert_eq!(d.record.names(), ["gy", "gx"]);
    assert_eq!(d.record.channels()[0], vec![deg(1.0), deg(2.0), deg(3.0)]);
}

#[test]
fn the_paired_accelerometer_read_in_the_same_pass_equals_a_read_of_its_own() {
    let euroc = "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2]\n\
                 1000000000,0.01,0.02,9.8,0.1\n1010000000,0.02,0.01,9.7,0.2\n\
                 1020000000,0.03,0.00,9.9,0.3\n1040000000,0.01,0.05,9.8,0.1\n";
    let both = LoadOptions {
        with_accelerometers: true,
        ..LoadOptions::default()
    };
    let only = |name: &str| LoadOptions {
        sensor: Sensor::Accelerometer,
        columns: name.parse().unwrap(),
        ..LoadOptions::default()
    };
    let alone = only("a_RS_S_x");
    let d = read(euroc, &both).unwrap();
    assert_eq!(
        d.record,
        read(euroc, &LoadOptions::default()).unwrap().record
    );
    let want = read(euroc, &alone).unwrap().record;
    assert_eq!(d.accelerometers.as_ref(), Some(&want));
    assert_eq!(want.names(), ["a_RS_S_x".to_string()]);
    // The one on the first gyro's axis: y for a record that starts with w_RS_S_y.
    let y_first = LoadOptions {
        columns: "w_RS_S_y,w_RS_S_x".parse().unwrap(),
        ..both.clone()
    };
    let d = read(euroc, &y_first).unwrap();
    let want = read(euroc, &only("a_RS_S_y")).unwrap().record;
    assert_eq!(d.accelerometers.as_ref(), Some(&want));
    // No axis in the gyro's name: the first accelerometer.
    let plain = euroc.replacen("w_RS_S_x [rad s^-1]", "gyro [rad s^-1]", 1);
    let d = read(&plain, &both).unwrap();
    assert_eq!(d.accelerometers.unwrap().names(), ["a_RS_S_x".to_string()]);
    // Not asked for, or no accelerometer channel: none.
    assert_eq!(
        read(euroc, &LoadOptions::default()).unwrap().accelerometers,
        None
    );
    let gyros_only = "t,g\n0,1\n0.1,2\n0.2,3\n";
    assert_eq!(read(gyros_only, &both).unwrap().accelerometers, None);
    // A refused accelerometer field leaves the gyros read and the accelerometers to a read
    // of their own (which says why); so does a row the gyro read leaves out.
    let bad_accel = euroc.replace("9.7,", "x,");
    let d = read(&bad_accel, &both).unwrap();
    assert_eq!(d.accelerometers, None);
    assert!(matches!(
        read(&bad_accel, &alone),
        Err(CsvError::NotANumber { line: 3, .. })
    ));
    let dropped = LoadOptions {
        non_finite: NonFinite::DropRows,
        ..both.clone()
    };
    let nan_gyro = euroc.replace("0.02,0.01", "nan,0.01");
    let d = read(&nan_gyro, &dropped).unwrap();
    assert_eq!(d.report.rows_dropped[0].lines, vec![3]);
    assert_eq!(d.accelerometers, None);
}

#[test]
fn epoch_stamps_keep_their_steps_and_the_channel_list_shows_the_records_rate() {
    // 400 Hz EuRoC stamps (ns since 1970) with up to ±0.1 T of jitter. As float64 seconds
    // their steps would come in multiples of 0.24 µs and the median step read 0.00250006 s.
    let t0: i64 = 1_403_636_579_758_555_392;
    let mut state = 12345u64;
    let stamps: Vec<i64> = (0..4001i64)
        .map(|k| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            t0 + k * 2_500_000 + ((state >> 33) % 500_001) as i64 - 250_000
        })
        .collect();
    let mut text = String::from("#timestamp [ns],w_RS_S_x [rad s^-1]\n");
    for (k, t) in stamps.iter().enumerate() {
        text.push_str(&format!("{t},{}\n", 1e-3 * (k % 3) as f64));
    }
    let d = read(&text, &opts(None)).unwrap();
    let rate = d.record.sample_rate_hz();
    let span_ns = (stamps[stamps.len() - 1] - stamps[0]) as f64;
    let mean = (stamps.len() - 1) as f64 / (span_ns * 1e-9);
    assert!((rate - mean).abs() < 1e-12 * mean, "{rate} {mean}");
    assert_eq!(d.report.channels[0].rate_hz, Some(rate));
    // The median step (4000 steps: the mean of the middle two) is the integers' own.
    let mut steps: Vec<i64> = stamps.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_unstable();
    let middle = (steps[1999] + steps[2000]) as f64 * 0.5e-9;
    let t = d.report.period_s.unwrap();
    assert!((t - middle).abs() < 1e-15, "{t} {middle}");
    // The record still starts at the file's first stamp.
    assert!((d.record.t0_s() - stamps[0] as f64 * 1e-9).abs() < 1e-6);
}

/// A source that does not say its size: read on one thread.
struct Unsized<'a>(&'a [u8]);

impl ByteSource for Unsized<'_> {
    fn open(&mut self) -> std::io::Result<Box<dyn Read + '_>> {
        Ok(Box::new(self.0))
    }
}

#[test]
fn two_threads_read_what_one_thread_reads_with_the_same_first_error() {
    // A EuRoC log of 6 MiB (threaded natively) with jitter, a gap and a comment line.
    let mut text =
        String::from("#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],a_RS_S_x [m s^-2]\n");
    let t0: u64 = 1_403_636_579_758_555_392;
    let mut k = 0u64;
    while (text.len() as u64) < super::records::PARALLEL_FROM + (2 << 20) {
        if k != 5000 {
            let jitter = (k * 7919) % 200_000;
            text.push_str(&format!(
                "{},{:.9},{:.9},9.81\n",
                t0 + k * 5_000_000 + jitter,
                1e-3 * ((k % 17) as f64),
                -2e-3 * ((k % 5) as f64)
            ));
        }
        if k == 20_000 {
            text.push_str("# a comment in the middle\n");
        }
        k += 1;
    }
    let both = LoadOptions {
        with_accelerometers: true,
        ..LoadOptions::default()
    };
    let read_both = |bytes: &[u8]| {
        let mut sized = bytes;
        assert!(sized.size_hint().unwrap() >= super::records::PARALLEL_FROM);
        (
            read_source(&mut sized, &both).map_err(|e| e.to_string()),
            read_source(&mut Unsized(bytes), &both).map_err(|e| e.to_string()),
        )
    };
    let (two, one) = read_both(text.as_bytes());
    let two = two.unwrap();
    assert_eq!(Ok(two.clone()), one);
    assert_eq!(two.record.len(), k as usize - 1);
    assert_eq!(two.record.gaps().len(), 1);
    assert!(two.accelerometers.is_some());
    // A bad number in the middle; then also bytes that are not UTF-8 near the end (the bad
    // number comes first in the file, and first in both); then those bytes alone.
    let row = text.lines().nth(60_000).unwrap().to_string();
    let bad = text.replacen(
        &row,
        &row.replacen(",9.81", ",9.8x", 1).replacen(",0.", ",abc", 1),
        1,
    );
    let (two, one) = read_both(bad.as_bytes());
    assert!(two.as_ref().unwrap_err().contains("line 60001"), "{two:?}");
    assert_eq!(two.map(|_| ()), one.map(|_| ()));
    let mut late = bad.clone().into_bytes();
    let n = late.len();
    late[n - 100] = 0xff;
    let (two, one) = read_both(&late);
    assert!(two.as_ref().unwrap_err().contains("line 60001"), "{two:?}");
    assert_eq!(two.map(|_| ()), one.map(|_| ()));
    let mut only = text.into_bytes();
    only[n - 100] = 0xff;
    let (two, one) = read_both(&only);
    assert!(two.is_err(), "{two:?}");
    assert_eq!(two.map(|_| ()), one.map(|_| ()));
}
