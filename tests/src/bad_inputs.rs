//! Hostile and malformed files through the one loader the CLI and the page use
//! (`gyroarray::io::input::load`): each case names its exact error, or, for inputs that are
//! accepted, what is made of them. Binary logs (ROS bags, MCAP, ULog) go through their
//! reader, `gyroarray::io::binlog::read`, each with its exact message ([`binary_logs`]).
//! Together with `bad_configs` this is the bad-input corpus.

use gyroarray::io::binlog;
use gyroarray::io::choose::ChooseError;
use gyroarray::io::csv::CsvError;
use gyroarray::io::input::{load, LoadError, LoadOptions};
use gyroarray::io::log::{Quantity, Unit, UnitSource};
use gyroarray::io::npy::NpyError;
use gyroarray::io::options::{NonFinite, RateError, StampOrder, TopicChoice};
use gyroarray::record::Gap;

fn opts(rate: Option<f64>) -> LoadOptions {
    LoadOptions::new(rate, 1000)
}

type Expect = fn(&LoadError) -> bool;

/// (what, bytes, rate, the error it must give).
pub const REFUSED: &[(&str, &[u8], Option<f64>, Expect)] = &[
    ("empty file", b"", Some(1.0), |e| {
        *e == LoadError::Csv(CsvError::Empty)
    }),
    (
        "only blank and comment lines",
        b"\n# note\n\r\n",
        Some(1.0),
        |e| *e == LoadError::Csv(CsvError::Empty),
    ),
    ("a single row", b"time_s,g\n0,1\n", None, |e| {
        *e == LoadError::Csv(CsvError::TooFewRows(1))
    }),
    ("header only", b"time_s,g\n", None, |e| {
        *e == LoadError::Csv(CsvError::TooFewRows(0))
    }),
    (
        "no time column and no rate",
        b"a,b\n1,2\n3,4\n",
        None,
        |e| matches!(e, LoadError::Csv(CsvError::Rate(RateError::Missing(_)))),
    ),
    ("a time column only", b"time_s\n0\n1\n", None, |e| {
        *e == LoadError::Csv(CsvError::NoChannels)
    }),
    ("NaN", b"time_s,g\n0,1\n1,NaN\n", None, |e| {
        *e == LoadError::Csv(CsvError::NotFinite { line: 3, column: 2 })
    }),
    ("infinity", b"time_s,g\n0,inf\n1,1\n", None, |e| {
        *e == LoadError::Csv(CsvError::NotFinite { line: 2, column: 2 })
    }),
    ("a word in the data", b"time_s,g\n0,1\n1,one\n", None, |e| {
        matches!(
            e,
            LoadError::Csv(CsvError::NotANumber {
                line: 3,
                column: 2,
                ..
            })
        )
    }),
    ("a missing value", b"time_s,g,h\n0,1,2\n1,,2\n", None, |e| {
        matches!(
            e,
            LoadError::Csv(CsvError::NotANumber {
                line: 3,
                column: 2,
                ..
            })
        )
    }),
    ("a short row", b"time_s,g,h\n0,1,2\n1,1\n", None, |e| {
        *e == LoadError::Csv(CsvError::FieldCount {
            line: 3,
            expected: 3,
            got: 2,
        })
    }),
    ("mixed delimiters", b"a;b\n1;2\n3,4\n", Some(1.0), |e| {
        *e == LoadError::Csv(CsvError::FieldCount {
            line: 3,
            expected: 2,
            got: 1,
        })
    }),
    (
        "a header in the wrong place",
        b"1,2\n3,4\na,b\n",
        Some(1.0),
        |e| {
            matches!(
                e,
                LoadError::Csv(CsvError::NotANumber {
                    line: 3,
                    column: 1,
                    ..
                })
            )
        },
    ),
    ("time going back", b"t,g\n0,1\n1,1\n0.5,1\n", None, |e| {
        matches!(e, LoadError::Csv(CsvError::Time { line: 4, .. }))
    }),
    (
        "a repeated time stamp",
        b"t,g\n0,1\n1,1\n1,1\n2,1\n",
        None,
        |e| matches!(e, LoadError::Csv(CsvError::Time { line: 4, .. })),
    ),
    (
        "ns stamps going back",
        b"#timestamp [ns],w_RS_S_x [rad s^-1]\n1000000000,0\n1010000000,0\n1005000000,0\n",
        None,
        |e| matches!(e, LoadError::Csv(CsvError::Time { line: 4, .. })),
    ),
    (
        "columns asked for that are not in the file",
        b"time_s,gx,gy\n0,1,2\n1,1,2\n",
        None,
        |e| {
            e.to_string() == "columns: no channel is named 'gz'; the channels are 1 gx, 2 gy"
                && matches!(
                    e,
                    LoadError::Csv(CsvError::Columns(ChooseError::NoSuchName { .. }))
                )
        },
    ),
    (
        "an accelerometer column asked for as a gyro",
        b"#timestamp [ns],w_RS_S_x [rad s^-1],a_RS_S_x [m s^-2]\n0,1,9\n10000000,1,9\n",
        None,
        |e| {
            matches!(
                e,
                LoadError::Csv(CsvError::Columns(ChooseError::NotARate { .. }))
            )
        },
    ),
    (
        "accelerometers only",
        b"time_s,acc_x [m/s^2],acc_y [m/s^2]\n0,9.8,0\n0.1,9.8,0\n",
        None,
        |e| {
            matches!(
                e,
                LoadError::Csv(CsvError::Columns(ChooseError::NoGyro { .. }))
            )
        },
    ),
    (
        "a rate that contradicts the time column",
        b"t,g\n0,1\n1,1\n2,1\n",
        Some(10.0),
        |e| {
            matches!(
                e,
                LoadError::Csv(CsvError::Rate(RateError::Disagrees { .. }))
            )
        },
    ),
    ("a negative rate", b"a\n1\n2\n", Some(-5.0), |e| {
        *e == LoadError::Csv(CsvError::Rate(RateError::NotAllowed(-5.0)))
    }),
    (
        "binary that is not text",
        b"\x00\xff\xfe\x01garbage",
        Some(1.0),
        |e| matches!(e, LoadError::Csv(CsvError::NotText { .. })),
    ),
    (
        "an .npy without a rate",
        b"\x93NUMPY\x01\x00\x10\x00{'descr': '<f8'}",
        None,
        |e| matches!(e, LoadError::Rate(RateError::Missing(_))),
    ),
    (
        "a cut .npy header",
        b"\x93NUMPY\x01\x00\xff\x00{'descr'",
        Some(1.0),
        |e| matches!(e, LoadError::Npy(NpyError::Header(_))),
    ),
    (
        "an .npy of unknown version",
        b"\x93NUMPY\x09\x00\x00\x00",
        Some(1.0),
        |e| matches!(e, LoadError::Npy(NpyError::Header(_))),
    ),
];

/// The options each refused case is read with: its rate, and `--columns gz` or `a_RS_S_x`
/// where the case is about a choice.
fn opts_for(what: &str, rate: Option<f64>) -> LoadOptions {
    let columns = match what {
        "columns asked for that are not in the file" => "gz",
        "an accelerometer column asked for as a gyro" => "a_RS_S_x",
        _ => "",
    };
    LoadOptions {
        columns: columns.parse().expect("a column list"),
        ..opts(rate)
    }
}

/// Inputs that are accepted, and what must be read from them.
pub fn accepted() -> Result<(), String> {
    plain_accepted()?;
    log_accepted()
}

/// Real logs' ways: gaps, jitter, quoted names, EuRoC, units, rows left out on request.
fn log_accepted() -> Result<(), String> {
    let ok = |bytes: &[u8], o: LoadOptions| load(bytes, &o).map_err(|e| e.to_string());
    let gap = ok(b"t,g\n0,1\n1,1\n2,1\n5,1\n6,1\n", opts(None))?;
    if gap.record.gaps() != [Gap { at: 3, missing: 2 }] || gap.report.gaps[0].line != 5 {
        return Err(format!("a gap: {:?}", gap.report.gaps));
    }
    let jitter = ok(b"time_s,g\n0,1\n1,2\n2.05,1\n3,2\n4,1\n", opts(None))?;
    let j = jitter.report.jitter.ok_or("no jitter reported")?;
    if j.off_by_1pct != 2 || (j.max_s - 0.05).abs() > 1e-9 || jitter.record.sample_rate_hz() != 1.0
    {
        return Err(format!(
            "jitter: {j:?}, {} Hz",
            jitter.record.sample_rate_hz()
        ));
    }
    let quoted = ok(b"time_s,\"gyro, x\",h\n0,1,2\n0.5,3,4\n", opts(None))?;
    if quoted.record.names() != ["gyro, x", "h"] || quoted.record.channels()[0] != vec![1.0, 3.0] {
        return Err(format!(
            "quoted header with a comma: {:?}",
            quoted.record.names()
        ));
    }
    let euroc = ok(
        b"#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n\
          1403636579758555392,0.1,0.2,0.3,9.8,0,0\n1403636579763555328,0.1,0.2,0.3,9.8,0,0\n1403636579768555520,0.1,0.2,0.3,9.8,0,0\n",
        opts(None),
    )?;
    let r = &euroc.report;
    let acc = r
        .channels
        .iter()
        .filter(|c| c.quantity == Quantity::Acceleration && !c.chosen)
        .count();
    if euroc.record.names() != ["w_RS_S_x", "w_RS_S_y", "w_RS_S_z"]
        || acc != 3
        || r.channels[0].unit != Unit::RadPerS
        || r.channels[0].unit_source != UnitSource::Header
        || (euroc.record.sample_rate_hz() - 200.0).abs() > 0.01
        || (euroc.record.channels()[0][0] - 0.1f64.to_degrees()).abs() > 1e-12
    {
        return Err(format!("EuRoC misread: {:?}", r.lines()));
    }
    let two = ok(
        b"time_s,gx [rad/s],gy [deg/s]\n0,1,1\n0.5,2,2\n",
        opts(None),
    )?;
    if two.record.channels()[1] != vec![1.0, 2.0]
        || !two
            .report
            .notes
            .iter()
            .any(|n| n.contains("different units"))
    {
        return Err("two labelled units in one file".into());
    }
    let chosen = ok(
        b"a,b\n1,2\n3,4\n",
        LoadOptions {
            units: Some(Unit::MilliDegPerS),
            columns: "2".parse().map_err(|e: String| e)?,
            ..opts(Some(1.0))
        },
    )?;
    if chosen.record.names() != ["b"] || chosen.record.channels()[0] != vec![2e-3, 4e-3] {
        return Err(format!(
            "--columns 2 --units mdps: {:?}",
            chosen.record.channels()
        ));
    }
    let back = ok(
        b"t,g\n0,1\n0.1,2\n0.05,3\n0.2,4\n",
        LoadOptions {
            stamp_order: StampOrder::DropRows,
            ..opts(None)
        },
    )?;
    let dropped: Vec<usize> = back
        .report
        .rows_dropped
        .iter()
        .flat_map(|r| r.lines.clone())
        .collect();
    if dropped != [4] || back.record.channels()[0] != vec![1.0, 2.0, 4.0] {
        return Err(format!("time going back, dropped on request: {dropped:?}"));
    }
    Ok(())
}

fn plain_accepted() -> Result<(), String> {
    let ok = |bytes: &[u8], rate| load(bytes, &opts(rate)).map_err(|e| e.to_string());
    let bom_crlf = ok(b"\xef\xbb\xbftime_s,g\r\n0,1\r\n0.5,2\r\n", None)?;
    if bom_crlf.record.channels() != vec![vec![1.0, 2.0]] || bom_crlf.record.sample_rate_hz() != 2.0
    {
        return Err("BOM + CRLF misread".into());
    }
    let constant = ok(b"a\n1\n1\n1\n", Some(1.0))?;
    if constant.record.channels()[0] != vec![1.0; 3] {
        return Err(
            "a constant column is data, not an error, until an analysis needs variation".into(),
        );
    }
    let quoted = ok(b"\"time_s\",\"g 1\"\n\"0\",\"1\"\n\"1\",\"2\"\n", None)?;
    if quoted.record.names() != vec!["g 1".to_string()] {
        return Err(format!(
            "quoted header misread: {:?}",
            quoted.record.names()
        ));
    }
    let dropped = load(
        b"a\n1\nnan\n3\n",
        &LoadOptions {
            non_finite: NonFinite::DropRows,
            ..opts(Some(1.0))
        },
    )
    .map_err(|e| e.to_string())?;
    let lines: Vec<usize> = dropped
        .report
        .rows_dropped
        .iter()
        .flat_map(|r| r.lines.clone())
        .collect();
    if lines != [3] || dropped.record.channels()[0] != vec![1.0, 3.0] {
        return Err("dropping NaN rows on request".into());
    }
    Ok(())
}

/// Every refused case gives its error (and a message that is not empty).
pub fn check_all() -> Result<(), String> {
    for &(what, bytes, rate, expect) in REFUSED {
        match load(bytes, &opts_for(what, rate)) {
            Ok(_) => return Err(format!("{what}: accepted")),
            Err(e) if expect(&e) && !e.to_string().is_empty() => {}
            Err(e) => return Err(format!("{what}: wrong error {e:?}")),
        }
    }
    // Oversized: 1001 rows of one value against a limit of 1000, refused before storing.
    let many = "1\n".repeat(1001);
    match load(many.as_bytes(), &opts(Some(1.0))) {
        Err(LoadError::Csv(CsvError::TooLarge {
            values: 1001,
            limit: 1000,
        })) => {}
        other => return Err(format!("oversized: {other:?}")),
    }
    accepted()?;
    binary_logs()
}

macro_rules! log_fixture {
    ($name:literal) => {
        include_bytes!(concat!("../fixtures/logs/", $name)).as_slice()
    };
}

/// `bytes` with the first `from` replaced by `to` (of the same length).
fn patched(bytes: &[u8], from: &[u8], to: &[u8]) -> Vec<u8> {
    let at = bytes
        .windows(from.len())
        .position(|w| w == from)
        .expect("the bytes to patch");
    let mut out = bytes.to_vec();
    out[at..at + to.len()].copy_from_slice(to);
    out
}

/// Binary logs refused, each with its whole message: (what, bytes, topics, message).
fn binary_cases() -> Vec<(&'static str, Vec<u8>, TopicChoice, String)> {
    let mcap = log_fixture!("mcap_ros2_zstd.mcap");
    let bag = log_fixture!("rosbags_ros1_lz4.bag");
    let ulog = log_fixture!("pyulog_imus.ulg");
    // A ULog cut 10 bytes into the message that starts at its 200th message boundary.
    let start = crate::log_files::ulog_boundaries(ulog)[200];
    let size = u16::from_le_bytes([ulog[start], ulog[start + 1]]);
    let kind = char::from(ulog[start + 2]);
    // rosbags writes the version line (13 bytes) and a bag header record of 4096 bytes, so the
    // first chunk starts at byte 4109.
    let default = TopicChoice::Default;
    let named = |t: &str| TopicChoice::Named(vec![t.into()]);
    vec![
        (
            "a truncated MCAP",
            mcap[..5000].to_vec(),
            default.clone(),
            "MCAP: the file ends at byte 5000, before its footer and closing magic bytes: it is \
             truncated"
                .into(),
        ),
        (
            "a truncated ROS bag",
            bag[..5000].to_vec(),
            default.clone(),
            "ROS bag: the file ends at byte 5000, inside the chunk record that starts at byte \
             4109: it is truncated"
                .into(),
        ),
        (
            "a truncated ULog",
            ulog[..start + 10].to_vec(),
            default.clone(),
            format!(
                "ULog: the file ends at byte {}, inside the '{kind}' message of {size} bytes that \
                 starts at byte {start}: it is truncated",
                start + 10
            ),
        ),
        (
            "a ROS bag with no IMU topic",
            log_fixture!("rosbags_ros1_no_imu.bag").to_vec(),
            default.clone(),
            "ROS bag: no IMU topic: the file has /status (std_msgs/String); gyro data must be \
             sensor_msgs/Imu messages"
                .into(),
        ),
        (
            "a topic of another message type",
            mcap.to_vec(),
            named("/status"),
            "MCAP: topic /status holds std_msgs/msg/String messages, not sensor_msgs/Imu; the \
             IMU topics are /imu/data"
                .into(),
        ),
        (
            "an IMU topic in JSON",
            log_fixture!("mcap_imu_json.mcap").to_vec(),
            default.clone(),
            "MCAP: topic /imu/data: its messages are in 'json' encoding; sensor_msgs/msg/Imu is \
             read in 'cdr' (ROS 2) or 'ros1'"
                .into(),
        ),
        (
            "a topic not in the file",
            bag.to_vec(),
            named("/imu"),
            "ROS bag: there is no topic /imu; the IMU topics are /imu/data".into(),
        ),
        (
            "several IMU topics, none chosen",
            log_fixture!("rosbags_ros1_two_imus.bag").to_vec(),
            default.clone(),
            format!(
                "ROS bag: 2 IMU topics: /imu0 (120 messages), /imu1 (120 messages); choose one \
                 or more ({})",
                gyroarray::format::Action::ChooseTopics
            ),
        ),
        (
            "a ULog with no gyro",
            log_fixture!("pyulog_no_gyro.ulg").to_vec(),
            default.clone(),
            "ULog: no gyro data: the log has no sensor_combined or sensor_gyro messages; it logs \
             battery_status, vehicle_status"
                .into(),
        ),
        (
            "an MCAP chunk in a compression no decoder reads",
            patched(mcap, b"\x04\x00\x00\x00zstd", b"\x04\x00\x00\x00bzip"),
            default.clone(),
            "MCAP: chunk 1 is compressed with 'bzip', which this build cannot decode; it reads \
             zstd, lz4 and uncompressed chunks"
                .into(),
        ),
        (
            "a ROS bag chunk in a compression no decoder reads",
            patched(bag, b"compression=lz4", b"compression=zst"),
            default,
            "ROS bag: the chunk at byte 4109 is compressed with 'zst', which this build cannot \
             decode; it reads none, bz2 and lz4"
                .into(),
        ),
    ]
}

/// Every refused binary log gives its message, read whole and from a reader.
pub fn binary_logs() -> Result<(), String> {
    for (what, bytes, topics, message) in binary_cases() {
        let opts = LoadOptions {
            topics,
            ..LoadOptions::new(None, usize::MAX)
        };
        match binlog::read(&bytes, &opts) {
            Ok(_) => return Err(format!("{what}: accepted")),
            Err(e) if e.to_string() == message => {}
            Err(e) => return Err(format!("{what}: '{e}', not '{message}'")),
        }
        match binlog::read_from(&bytes[..], &opts) {
            Err(binlog::ReadFromError::File(e)) if e.to_string() == message => {}
            other => return Err(format!("{what} from a reader: {other:?}")),
        }
    }
    // The value limit: 120 messages of 3 gyro values each (the accelerometers not kept)
    // are over 300.
    let opts = LoadOptions {
        topics: TopicChoice::Default,
        ..LoadOptions::new(None, 300)
    };
    let e = binlog::read(log_fixture!("mcap_ros2_lz4.mcap"), &opts).map(|_| ());
    let want = "MCAP: more than 300 values (gyro and accelerometer samples of the topics read); \
                read fewer topics, split the log or decimate it";
    let shown = e.as_ref().map_err(|e| {
        gyroarray::format::Surface::Cli
            .render(&e.to_string())
            .into_owned()
    });
    if shown != Err(want.to_string()) {
        return Err(format!("the value limit: {e:?}"));
    }
    Ok(())
}
