//! The binary log readers against files written by other tools (`tests/fixtures/logs/`, see
//! its README): ROS 1 bags and rosbag2 MCAP and `.db3` by rosbags, a `.db3` by Python's
//! sqlite3, MCAP by mcap-ros2-support, ULogs by pyulog, and a real PX4 flight log. Every stamp and value is checked against what that
//! tool reads back from its own file (the `.json` beside each fixture); each file also
//! reads the same from a reader that hands it over in small pieces, and every cut of it is
//! refused as truncated, at the length it was cut to.

use std::io::{self, Read};

use gyroarray::io::binlog::{self, BinLogError};
use gyroarray::io::log::{Format, Log, LogGroup, Quantity, Unit, UnitSource};
use gyroarray::io::options::{LoadOptions, TopicChoice};
use serde_json::Value;

macro_rules! fixture {
    ($name:literal) => {
        (
            $name,
            include_bytes!(concat!("../fixtures/logs/", $name)).as_slice(),
            include_str!(concat!("../fixtures/logs/", $name, ".json")),
        )
    };
}

type Fixture = (&'static str, &'static [u8], &'static str);

/// ROS files with one IMU topic, as each writer made them.
const ROS_ONE_TOPIC: [(Fixture, Format); 11] = [
    (fixture!("rosbags_ros1_none.bag"), Format::RosBag),
    (fixture!("rosbags_ros1_static.bag"), Format::RosBag),
    (fixture!("rosbags_ros1_bz2.bag"), Format::RosBag),
    (fixture!("rosbags_ros1_lz4.bag"), Format::RosBag),
    (fixture!("rosbags_ros2_none.mcap"), Format::Mcap),
    (fixture!("mcap_ros2_zstd.mcap"), Format::Mcap),
    (fixture!("mcap_ros2_lz4.mcap"), Format::Mcap),
    (fixture!("mcap_ros2_none.mcap"), Format::Mcap),
    (fixture!("rosbags_ros2_v8.db3"), Format::Db3),
    (fixture!("sqlite3_humble_deep.db3"), Format::Db3),
    (fixture!("sqlite3_humble_small_zstd.db3"), Format::Db3),
];
/// ROS files with the IMU topics /imu0 and /imu1.
const ROS_TWO_TOPICS: [(Fixture, Format); 4] = [
    (fixture!("rosbags_ros1_two_imus.bag"), Format::RosBag),
    (fixture!("rosbags_ros2_zstd.mcap"), Format::Mcap),
    (fixture!("rosbags_ros2_static_two_imus.mcap"), Format::Mcap),
    (fixture!("rosbags_ros2_v9_zstd_two_imus.db3"), Format::Db3),
];
const ROS_NO_IMU: Fixture = fixture!("rosbags_ros1_no_imu.bag");
const ULOGS: [Fixture; 2] = [
    fixture!("pyulog_imus.ulg"),
    fixture!("px4_sample_log_small.ulg"),
];
const ULOG_NO_GYRO: Fixture = fixture!("pyulog_no_gyro.ulg");

/// Every channel kept, the accelerometers too, to hold each against what the tool read.
fn opts(topics: TopicChoice) -> LoadOptions {
    LoadOptions {
        topics,
        with_accelerometers: true,
        ..LoadOptions::new(None, usize::MAX)
    }
}

fn json(f: &Fixture) -> Result<Value, String> {
    serde_json::from_str(f.2).map_err(|e| format!("{}.json: {e}", f.0))
}

fn num(v: &Value) -> Result<f64, String> {
    v.as_f64().ok_or_else(|| format!("{v} is not a number"))
}

fn int(v: &Value) -> Result<i64, String> {
    v.as_i64().ok_or_else(|| format!("{v} is not an integer"))
}

fn array(v: &Value) -> Result<&Vec<Value>, String> {
    v.as_array().ok_or_else(|| format!("{v} is not an array"))
}

/// `got` equals `want` bit for bit (−0.0, subnormals and extremes included).
fn same(got: &[f64], want: &[f64], what: &str) -> Result<(), String> {
    if got.len() != want.len() {
        return Err(format!(
            "{what}: {} values, the tool read {}",
            got.len(),
            want.len()
        ));
    }
    match got
        .iter()
        .zip(want)
        .position(|(g, w)| g.to_bits() != w.to_bits())
    {
        Some(i) => Err(format!(
            "{what}[{i}]: {} where the tool read {}",
            got[i], want[i]
        )),
        None => Ok(()),
    }
}

fn group<'a>(log: &'a Log, name: &str) -> Result<&'a LogGroup, String> {
    log.groups
        .iter()
        .find(|g| g.name == name)
        .ok_or_else(|| format!("no group {name}"))
}

/// The ROS groups of `log` against the tool's topics: names, units, stamps from the first
/// stamp read (the group whose first stamp is 0 gives it), every value.
fn check_ros(log: &Log, want: &Value, what: &str) -> Result<(), String> {
    let topics = want["topics"].as_object().ok_or("no topics in the JSON")?;
    let mut names: Vec<&str> = log.groups.iter().map(|g| &g.name[..]).collect();
    let mut expected: Vec<&str> = topics.keys().map(|k| &k[..]).collect();
    names.sort_unstable();
    expected.sort_unstable();
    if names != expected {
        return Err(format!(
            "{what}: groups {names:?}, the tool has {expected:?}"
        ));
    }
    let stamps = |g: &LogGroup| {
        g.stamps_s
            .clone()
            .ok_or(format!("{what}: {} has no stamps", g.name))
    };
    let first = log
        .groups
        .iter()
        .find(|g| stamps(g).is_ok_and(|s| s.first() == Some(&0.0)))
        .ok_or(format!("{what}: no group starts at 0 s"))?;
    let origin = int(&topics[&first.name]["stamps_ns"][0])?;
    for g in &log.groups {
        let w = &topics[&g.name];
        let t = &format!("{what} {}", g.name);
        let want_s: Vec<f64> = array(&w["stamps_ns"])?
            .iter()
            .map(|v| int(v).map(|ns| (ns - origin) as f64 / 1e9))
            .collect::<Result<_, _>>()?;
        same(&stamps(g)?, &want_s, &format!("{t} stamps"))?;
        if g.stamps_from.as_deref() != Some("header.stamp") {
            return Err(format!("{t}: stamps from {:?}", g.stamps_from));
        }
        let columns = [
            ("x", "angular_velocity", 0),
            ("y", "angular_velocity", 1),
            ("z", "angular_velocity", 2),
            ("linear_acceleration.x", "linear_acceleration", 0),
            ("linear_acceleration.y", "linear_acceleration", 1),
            ("linear_acceleration.z", "linear_acceleration", 2),
        ];
        if g.channels.len() != columns.len() {
            return Err(format!("{t}: {} channels", g.channels.len()));
        }
        for (c, (suffix, field, axis)) in g.channels.iter().zip(columns) {
            if c.name != format!("{}:{suffix}", g.name) {
                return Err(format!("{t}: channel {} where {suffix} was due", c.name));
            }
            let gyro = field == "angular_velocity";
            let kind = if gyro {
                (Quantity::AngularRate, Unit::RadPerS)
            } else {
                (Quantity::Acceleration, Unit::MPerS2)
            };
            if (c.quantity, c.unit, c.unit_source) != (kind.0, kind.1, UnitSource::Format) {
                return Err(format!("{t}: {} is {:?} {:?}", c.name, c.quantity, c.unit));
            }
            let values: Vec<f64> = array(&w[field])?
                .iter()
                .map(|v| num(&v[axis]))
                .collect::<Result<_, _>>()?;
            same(&c.values, &values, &format!("{t} {}", c.name))?;
        }
    }
    Ok(())
}

/// The ULog groups of `log` against pyulog's: names, stamps (µs → s), every field.
fn check_ulog(log: &Log, want: &Value, only: Option<&str>, what: &str) -> Result<(), String> {
    let groups = want["groups"].as_object().ok_or("no groups in the JSON")?;
    let mut expected: Vec<&str> = groups
        .keys()
        .map(|k| &k[..])
        .filter(|k| only.is_none_or(|o| k.starts_with(&format!("{o}["))))
        .collect();
    let mut names: Vec<&str> = log.groups.iter().map(|g| &g.name[..]).collect();
    names.sort_unstable();
    expected.sort_unstable();
    if names != expected {
        return Err(format!("{what}: groups {names:?}, pyulog has {expected:?}"));
    }
    for name in expected {
        let (g, w) = (group(log, name)?, &groups[name]);
        let t = &format!("{what} {name}");
        let field = w["stamp_field"].as_str().ok_or("no stamp field")?;
        if g.stamps_from.as_deref() != Some(&format!("µs {field}")[..]) {
            return Err(format!(
                "{t}: stamps from {:?}, pyulog's field is {field}",
                g.stamps_from
            ));
        }
        let want_s: Vec<f64> = array(&w["stamps_us"])?
            .iter()
            .map(|v| int(v).map(|us| us as f64 / 1e6))
            .collect::<Result<_, _>>()?;
        same(
            g.stamps_s.as_deref().unwrap_or(&[]),
            &want_s,
            &format!("{t} stamps"),
        )?;
        let fields = w["fields"].as_object().ok_or("no fields")?;
        if g.channels.len() != fields.len() {
            return Err(format!(
                "{t}: {} channels, pyulog has {} fields",
                g.channels.len(),
                fields.len()
            ));
        }
        for (f, values) in fields {
            let c = g
                .channels
                .iter()
                .find(|c| c.name == format!("{name}:{f}"))
                .ok_or(format!("{t}: no channel for {f}"))?;
            let gyro = f.starts_with("gyro_rad") || name.starts_with("sensor_gyro");
            let kind = if gyro {
                (Quantity::AngularRate, Unit::RadPerS)
            } else {
                (Quantity::Acceleration, Unit::MPerS2)
            };
            if (c.quantity, c.unit, c.unit_source) != (kind.0, kind.1, UnitSource::Format) {
                return Err(format!("{t}: {} is {:?} {:?}", c.name, c.quantity, c.unit));
            }
            let values: Vec<f64> = array(values)?.iter().map(num).collect::<Result<_, _>>()?;
            same(&c.values, &values, &format!("{t} {}", c.name))?;
        }
    }
    Ok(())
}

/// A reader that hands over `step` bytes per call, with an interruption between calls.
struct Pieces<'a> {
    bytes: &'a [u8],
    step: usize,
    interrupt: bool,
}

impl Read for Pieces<'_> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        self.interrupt = !self.interrupt;
        if self.interrupt {
            return Err(io::ErrorKind::Interrupted.into());
        }
        let k = self.step.min(buf.len()).min(self.bytes.len());
        buf[..k].copy_from_slice(&self.bytes[..k]);
        self.bytes = &self.bytes[k..];
        Ok(k)
    }
}

/// `read` of the bytes, and the same from readers that hand them over in pieces.
fn read_all_ways(f: &Fixture, choice: TopicChoice) -> Result<Result<Log, BinLogError>, String> {
    let whole = binlog::read(f.1, &opts(choice.clone()));
    for step in [1, 13, 4096] {
        let pieces = Pieces {
            bytes: f.1,
            step,
            interrupt: false,
        };
        let streamed = match binlog::read_from(pieces, &opts(choice.clone())) {
            Ok(log) => Ok(log),
            Err(binlog::ReadFromError::File(e)) => Err(e),
            Err(binlog::ReadFromError::Io(e)) => return Err(format!("{}: {e}", f.0)),
        };
        if streamed != whole {
            return Err(format!(
                "{}: read in pieces of {step} differs from read whole",
                f.0
            ));
        }
    }
    Ok(whole)
}

/// ULog message boundaries by the format's framing (a 16-byte header, then `u16` size,
/// `u8` type, payload): a ULog cut there is a shorter log, not a cut one.
pub(crate) fn ulog_boundaries(b: &[u8]) -> Vec<usize> {
    let mut at = vec![16];
    let mut p = 16;
    while p + 3 <= b.len() {
        p += 3 + usize::from(u16::from_le_bytes([b[p], b[p + 1]]));
        at.push(p);
    }
    at
}

/// Cuts of `f` (every length up to 80, then 60 spread over the file): refused as truncated
/// at the cut's length; cuts inside the magic bytes are no longer recognised.
fn cuts_are_truncated(f: &Fixture, format: Format, magic: usize) -> Result<(), String> {
    let n = f.1.len();
    let boundaries = if format == Format::Ulog {
        ulog_boundaries(f.1)
    } else {
        Vec::new()
    };
    let cuts = (0..80.min(n))
        .chain((1..60).map(|k| k * n / 60))
        .chain([n - 1]);
    for cut in cuts {
        let got = binlog::read(&f.1[..cut], &opts(TopicChoice::Default));
        let ok = match &got {
            Err(BinLogError::NotBinary) => cut < magic,
            Err(BinLogError::Truncated {
                format: fmt,
                offset,
                ..
            }) => *fmt == format && *offset == cut as u64 && !boundaries.contains(&cut),
            // A ULog cut between messages is a shorter log.
            _ => boundaries.contains(&cut),
        };
        if !ok {
            return Err(format!("{} cut to {cut} bytes: {got:?}", f.0));
        }
    }
    Ok(())
}

/// Every fixture reads to its tool's values, or is refused as the tool's reading implies.
pub fn check_all() -> Result<(), String> {
    for (f, format) in ROS_ONE_TOPIC.iter().chain(&ROS_TWO_TOPICS) {
        let want = json(f)?;
        let two = want["topics"].as_object().is_some_and(|t| t.len() == 2);
        if two {
            let several = read_all_ways(f, TopicChoice::Default)?;
            let count = |t: &str| {
                want["topics"][t]["stamps_ns"]
                    .as_array()
                    .map_or(0, Vec::len) as u64
            };
            let counts = vec![
                ("/imu0".to_string(), count("/imu0")),
                ("/imu1".to_string(), count("/imu1")),
            ];
            if several
                != Err(BinLogError::SeveralTopics {
                    format: *format,
                    topics: counts,
                })
            {
                return Err(format!("{}: {several:?}", f.0));
            }
            let one = read_all_ways(f, TopicChoice::Named(vec!["/imu1".into()]))?
                .map_err(|e| format!("{}: {e}", f.0))?;
            let mut only = want.clone();
            only["topics"]
                .as_object_mut()
                .expect("topics")
                .remove("/imu0");
            check_ros(&one, &only, f.0)?;
        }
        let choice = if two {
            TopicChoice::from_list("/imu0,/imu1")
        } else {
            TopicChoice::Default
        };
        let log = read_all_ways(f, choice)?.map_err(|e| format!("{}: {e}", f.0))?;
        if log.format != *format {
            return Err(format!("{}: read as {:?}", f.0, log.format));
        }
        check_ros(&log, &want, f.0)?;
        let magic = match format {
            Format::Mcap => 8,
            Format::Db3 => 16,
            _ => 9,
        };
        cuts_are_truncated(f, *format, magic)?;
    }
    match read_all_ways(&ROS_NO_IMU, TopicChoice::Default)? {
        Err(BinLogError::NoImuTopic { topics, .. })
            if topics == [("/status".to_string(), "std_msgs/String".to_string())] => {}
        other => return Err(format!("{}: {other:?}", ROS_NO_IMU.0)),
    }
    for f in &ULOGS {
        let want = json(f)?;
        let log = read_all_ways(f, TopicChoice::Default)?.map_err(|e| format!("{}: {e}", f.0))?;
        check_ulog(&log, &want, None, f.0)?;
        let gyros = read_all_ways(f, TopicChoice::from_list("sensor_gyro"))?
            .map_err(|e| format!("{}: {e}", f.0))?;
        check_ulog(&gyros, &want, Some("sensor_gyro"), f.0)?;
        cuts_are_truncated(f, Format::Ulog, 7)?;
    }
    let want = json(&ULOG_NO_GYRO)?;
    let logged: Vec<String> = array(&want["logged"])?
        .iter()
        .map(|v| v.as_str().unwrap_or_default().to_string())
        .collect();
    match read_all_ways(&ULOG_NO_GYRO, TopicChoice::Default)? {
        Err(BinLogError::NoGyro { logged: got }) if got == logged => {}
        other => return Err(format!("{}: {other:?}", ULOG_NO_GYRO.0)),
    }
    db3_pages_are_located()?;
    through_load()
}

/// Each page of the deep `.db3` (512-byte pages) with its first byte 7 (no b-tree page's
/// type; an overflow page's pointer to the next far past the file's end): the file still
/// reads where the page is not read (an index page, the last page of an overflow chain),
/// else it is refused naming that page and its byte offset; both happen.
fn db3_pages_are_located() -> Result<(), String> {
    let (f, _) = ROS_ONE_TOPIC
        .iter()
        .find(|(f, _)| f.0 == "sqlite3_humble_deep.db3")
        .ok_or("no deep .db3")?;
    let whole = binlog::read(f.1, &opts(TopicChoice::Default)).map_err(|e| e.to_string())?;
    let (mut read, mut refused) = (0, 0);
    for k in 2..f.1.len() / 512 {
        let mut b = f.1.to_vec();
        b[(k - 1) * 512] = 7;
        match binlog::read(&b, &opts(TopicChoice::Default)) {
            Ok(log) if log == whole => read += 1,
            // A b-tree page's type, or an overflow page's pointer to the next.
            Err(BinLogError::Corrupt { at, .. })
                if at.ends_with(&format!("page {k} (byte {})", (k - 1) * 512)) =>
            {
                refused += 1
            }
            other => return Err(format!("{} with page {k}'s type 7: {other:?}", f.0)),
        }
    }
    if read == 0 || refused == 0 {
        return Err(format!("{}: {read} pages read, {refused} refused", f.0));
    }
    // Text of the same length swapped in place in sqlite_schema and topics (record bodies
    // hold a row's texts one after another).
    let swapped = |from: &[u8], to: &[u8]| {
        let mut b = f.1.to_vec();
        let at = b.windows(from.len()).position(|w| w == from);
        let at = at.ok_or(format!("{}: no {}", f.0, String::from_utf8_lossy(from)))?;
        b[at..at + to.len()].copy_from_slice(to);
        Ok::<_, String>(binlog::read(&b, &opts(TopicChoice::Default)))
    };
    match swapped(b"tablemessages", b"tablemassages")? {
        Err(e @ BinLogError::Corrupt { .. })
            if e.to_string()
                == "rosbag2 .db3: sqlite_schema (page 1): no table 'messages'; a rosbag2 .db3 \
                    has the tables topics and messages" => {}
        other => return Err(format!("{}: no messages table: {other:?}", f.0)),
    }
    match swapped(b"sensor_msgs/msg/Imucdr", b"sensor_msgs/msg/Imuxyz")? {
        Err(BinLogError::Encoding { topic, what, .. })
            if topic == "/imu/data" && what.contains("serialized as 'xyz'") => {}
        other => return Err(format!("{}: IMU topic in xyz: {other:?}", f.0)),
    }
    Ok(())
}

/// The binary logs through the loader the CLI and the page use (`io::input::load`, the
/// shared Log → Record step): PX4's sensor_combined gyros become °/s, the topic choice and
/// the readers' refusals pass through.
pub fn through_load() -> Result<(), String> {
    use gyroarray::io::input::{load, LoadError, LoadOptions};
    let f = &ULOGS[1];
    let want = json(f)?;
    let opts = LoadOptions {
        topics: TopicChoice::from_list("sensor_combined"),
        ..LoadOptions::new(None, usize::MAX)
    };
    let loaded = load(f.1, &opts).map_err(|e| format!("{}: {e}", f.0))?;
    let names: Vec<String> = (0..3)
        .map(|i| format!("sensor_combined:gyro_rad[{i}]"))
        .collect();
    if loaded.record.names() != names || loaded.report.format != Format::Ulog {
        return Err(format!(
            "{}: {:?} as {:?}",
            f.0,
            loaded.record.names(),
            loaded.report.format
        ));
    }
    for (i, ch) in loaded.record.channels().iter().enumerate() {
        let rad: Vec<f64> = array(
            &want["groups"]["sensor_combined"]["fields"][&names[i]["sensor_combined:".len()..]],
        )?
        .iter()
        .map(num)
        .collect::<Result<_, _>>()?;
        let deg: Vec<f64> = rad
            .iter()
            .map(|&v| gyroarray::units::rad_s_to_deg_s(v))
            .collect();
        same(ch, &deg, &format!("{} {} in °/s", f.0, names[i]))?;
    }
    // The accelerometer kept from the same pass equals a read of it alone, on the first
    // gyro's axis.
    let mut paired = 0;
    let files = ROS_ONE_TOPIC.iter().map(|(f, _)| (f, ""));
    let two = ROS_TWO_TOPICS.iter().map(|(f, _)| (f, "/imu0"));
    let ulogs = ULOGS.iter().map(|f| (f, "sensor_combined"));
    for (f, topics) in files.chain(two).chain(ulogs) {
        let both = LoadOptions {
            topics: TopicChoice::from_list(topics),
            with_accelerometers: true,
            ..LoadOptions::new(None, usize::MAX)
        };
        // Some writers' files start with extreme values (f64::MAX rad/s) to test the reader:
        // as °/s they are refused, and there is nothing to pair.
        let Ok(l) = load(f.1, &both) else {
            continue;
        };
        paired += 1;
        let a = l
            .accelerometers
            .ok_or_else(|| format!("{}: no accelerometer from the same pass", f.0))?;
        let name = a.names()[0].clone();
        let alone = LoadOptions {
            sensor: gyroarray::io::log::Sensor::Accelerometer,
            columns: name.parse()?,
            with_accelerometers: false,
            ..both.clone()
        };
        let want = load(f.1, &alone)
            .map_err(|e| format!("{}: {e}", f.0))?
            .record;
        let axis = |n: &str| gyroarray::io::choose::axis(n).map(|(_, a)| a);
        if a != want || axis(&name) != axis(&l.record.names()[0]) {
            return Err(format!(
                "{}: the accelerometer {name} of the same pass differs from a read of its own, or is off the axis of {}",
                f.0,
                l.record.names()[0]
            ));
        }
    }
    if paired < 4 {
        return Err(format!("only {paired} files to pair an accelerometer in"));
    }
    let two = &ROS_TWO_TOPICS[0].0;
    match load(two.1, &LoadOptions::new(None, usize::MAX)) {
        Err(LoadError::Binary(BinLogError::SeveralTopics { .. })) => Ok(()),
        other => Err(format!(
            "{} through load: {:?}",
            two.0,
            other.map(|l| l.report.format)
        )),
    }
}
