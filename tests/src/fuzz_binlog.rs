//! The binary log readers' fuzz checks (`fuzz_mcap`, `fuzz_db3`, `fuzz_rosbag`, `fuzz_ulog`), part of
//! `fuzz_checks.rs`.
//!
//! Input layout: `[topic choice, limit, piece size]`, then the file, given to that format's
//! reader whole and from a reader that hands it over in pieces. Invariants, beyond no panic
//! and a message on every error:
//! - both reads give the same log or the same error;
//! - a log is of the reader's format, each group has stamps and at least one channel, every
//!   channel is named after its group and has one value per stamp, every stamp is finite,
//!   and the values kept are within the limit.

use std::io::{self, Read};

use gyroarray::io::binlog::{self, ReadFromError};
use gyroarray::io::log::{Format, Log, Quantity};
use gyroarray::io::options::{LoadOptions, TopicChoice};

use super::{check_message, pick, LIMITS};

/// The topic choices of the first byte.
pub(crate) fn topic_choice(byte: u8) -> TopicChoice {
    let named = |names: &[&str]| TopicChoice::Named(names.iter().map(|n| n.to_string()).collect());
    match byte % 5 {
        0 | 1 => TopicChoice::Default,
        2 => named(&["/imu/data"]),
        3 => named(&["/imu0", "/imu1"]),
        _ => named(&["sensor_gyro", "sensor_combined"]),
    }
}

struct Pieces<'a> {
    bytes: &'a [u8],
    step: usize,
}

impl Read for Pieces<'_> {
    fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
        let k = self.step.min(buf.len()).min(self.bytes.len());
        buf[..k].copy_from_slice(&self.bytes[..k]);
        self.bytes = &self.bytes[k..];
        Ok(k)
    }
}

fn check_binlog(format: Format, data: &[u8]) {
    let [c, l, p, file @ ..] = data else {
        return;
    };
    let opts = LoadOptions {
        topics: topic_choice(*c),
        ..LoadOptions::new(None, pick(&LIMITS, *l))
    };
    let no_io = |r: Result<Log, ReadFromError>| match r {
        Ok(log) => Ok(log),
        Err(ReadFromError::File(e)) => Err(e),
        Err(ReadFromError::Io(e)) => panic!("reading bytes failed: {e}"),
    };
    let whole = no_io(binlog::read_as(format, file, &opts));
    let step = 1 + usize::from(*p) * 37;
    let pieces = no_io(binlog::read_as(format, Pieces { bytes: file, step }, &opts));
    assert_eq!(whole, pieces, "read whole and in pieces of {step}");
    match whole {
        Ok(log) => check_log(&log, format, opts.max_values),
        Err(e) => check_message(&e),
    }
}

fn check_log(log: &Log, format: Format, limit: usize) {
    assert_eq!(log.format, format, "the log's format");
    let mut values = 0usize;
    for g in &log.groups {
        let stamps = g
            .stamps_s
            .as_ref()
            .expect("a binary log's groups have stamps");
        assert!(!g.channels.is_empty(), "{}: no channels", g.name);
        if let Some(i) = stamps.iter().position(|t| !t.is_finite()) {
            panic!("{}: stamp {i} is {}", g.name, stamps[i]);
        }
        for c in &g.channels {
            assert!(
                c.name.starts_with(&format!("{}:", g.name)),
                "channel {} of group {}",
                c.name,
                g.name
            );
            // An accelerometer not asked for is listed without its values.
            let listed = c.values.is_empty() && c.quantity == Quantity::Acceleration;
            assert!(
                c.values.len() == stamps.len() || listed,
                "{}: {} values for {} stamps",
                c.name,
                c.values.len(),
                stamps.len()
            );
            values += c.values.len();
        }
    }
    assert!(values <= limit, "{values} values over the limit {limit}");
}

/// `fuzz_mcap`: [`binlog::read_as`].
pub(crate) fn check_mcap(data: &[u8]) {
    check_binlog(Format::Mcap, data);
}

/// `fuzz_db3`: [`binlog::read_as`].
pub(crate) fn check_db3(data: &[u8]) {
    check_binlog(Format::Db3, data);
}

/// `fuzz_rosbag`: [`binlog::read_as`].
pub(crate) fn check_rosbag(data: &[u8]) {
    check_binlog(Format::RosBag, data);
}

/// `fuzz_ulog`: [`binlog::read_as`].
pub(crate) fn check_ulog(data: &[u8]) {
    check_binlog(Format::Ulog, data);
}
