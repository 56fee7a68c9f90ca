//! Binary robot logs read into a [`Log`]: ROS 2 bags in MCAP ([`mcap`]) and in rosbag2's
//! sqlite3 storage ([`db3`]), ROS 1 bags ([`rosbag`]) and PX4 ULog ([`ulog`]), with no ROS install and no C code, so the same
//! readers run natively and in the page's wasm build.
//!
//! - **ROS (MCAP, .db3 and bag).** Every `sensor_msgs/Imu` topic is a [`crate::io::log::LogGroup`]
//!   named after the topic, with its stamps from `header.stamp` and six channels:
//!   `TOPIC:x|y|z` from `angular_velocity` (rad/s) and `TOPIC:linear_acceleration.x|y|z`
//!   (m/s²), both units fixed by the message definition ([`UnitSource::Format`]). Which
//!   topics are read is [`LoadOptions::topics`]: by default the only IMU topic; with several
//!   and none chosen the reader refuses and lists them.
//! - **ULog.** `sensor_combined` (`gyro_rad[0..2]`, `accelerometer_m_s2[0..2]`) and every
//!   instance of `sensor_gyro` and `sensor_accel` (`x|y|z`) is a group (`sensor_gyro[1]` and
//!   channels `sensor_gyro[1]:x`, …): a flight controller's redundant IMUs are an array, so
//!   all are read unless [`LoadOptions::topics`] names some.
//!
//! Stamps are seconds. ULog's are its µs timestamps (`timestamp_sample` where the message
//! has it, else `timestamp`) divided by 10⁶. ROS stamps are integer nanoseconds counted
//! from the first stamp kept in the file (one origin for every topic, so topics can be
//! paired), then divided by 10⁹: epoch seconds as f64 would round each stamp to 0.24 µs.
//!
//! Each reader takes a [`Read`] and reads it a piece at a time: a record, a chunk (at most
//! [`MAX_CHUNK_BYTES`] unpacked) or a ULog message at a time, so memory is the samples kept
//! plus one chunk; a `.db3` is read whole first (an SQLite b-tree is read by page number,
//! not front to back), so it costs its size in memory too. [`read`] takes the file's bytes (the page). Nothing is patched: a cut file,
//! a corrupt chunk or an unreadable message is an [`BinLogError`] that says where.

pub mod db3;
pub mod mcap;
pub mod rosbag;
pub mod ulog;

mod chunk;
mod error;
mod imu;
mod source;
mod sqlite;

use std::io::Read;

pub use error::{BinLogError, ReadFromError};

#[cfg(doc)]
use crate::io::log::UnitSource;
use crate::io::log::{Format, Log};
use crate::io::options::LoadOptions;
#[cfg(doc)]
use crate::io::options::TopicChoice;

/// The first bytes of an MCAP file.
pub(crate) const MCAP_MAGIC: &[u8] = b"\x89MCAP0\r\n";
/// The first bytes of a ROS 1 bag (any version; the reader takes 2.0).
pub(crate) const ROSBAG_MAGIC: &[u8] = b"#ROSBAG V";
/// The first bytes of a PX4 ULog file (before the version byte).
pub(crate) const ULOG_MAGIC: &[u8] = b"ULog\x01\x12\x35";
/// The first bytes of a rosbag2 `.db3` (an SQLite 3 database).
pub(crate) const DB3_MAGIC: &[u8] = sqlite::MAGIC;
/// How many leading bytes [`detect`] needs to tell every format apart.
pub(crate) const DETECT_LEN: usize = 16;

/// A compressed chunk unpacking to more bytes than this is refused (writers use 0.75–4 MiB),
/// so a corrupt size cannot take the memory of the machine.
pub(crate) const MAX_CHUNK_BYTES: usize = 256 << 20;

/// The binary format `prefix` (the file's first [`DETECT_LEN`] bytes or more) starts with,
/// by its magic bytes; `None` for anything else (CSV, `.npy`, a cut magic).
pub(crate) fn detect(prefix: &[u8]) -> Option<Format> {
    if prefix.starts_with(MCAP_MAGIC) {
        Some(Format::Mcap)
    } else if prefix.starts_with(ROSBAG_MAGIC) {
        Some(Format::RosBag)
    } else if prefix.starts_with(ULOG_MAGIC) {
        Some(Format::Ulog)
    } else if prefix.starts_with(DB3_MAGIC) {
        Some(Format::Db3)
    } else {
        None
    }
}

/// Reads a binary log from the start of `reader`, a piece at a time, by the format its
/// first bytes name ([`detect`]).
///
/// # Errors
/// [`ReadFromError::File`] when the file is refused ([`BinLogError::NotBinary`] when it is
/// none of these formats), [`ReadFromError::Io`] when the reader fails.
pub fn read_from<R: Read>(reader: R, opts: &LoadOptions) -> Result<Log, ReadFromError> {
    let mut src = source::Source::new(reader);
    match detect(src.peek(DETECT_LEN)?) {
        Some(format) => read_source(format, &mut src, opts),
        None => Err(BinLogError::NotBinary.into()),
    }
}

/// Reads `reader` as a log of `format`, whatever its first bytes say (the fuzz targets
/// feed each reader bytes of any kind).
///
/// # Errors
/// As [`read_from`].
pub fn read_as<R: Read>(
    format: Format,
    reader: R,
    opts: &LoadOptions,
) -> Result<Log, ReadFromError> {
    read_source(format, &mut source::Source::new(reader), opts)
}

fn read_source<R: Read>(
    format: Format,
    src: &mut source::Source<R>,
    opts: &LoadOptions,
) -> Result<Log, ReadFromError> {
    match format {
        Format::Mcap => mcap::read_source(src, opts),
        Format::RosBag => rosbag::read_source(src, opts),
        Format::Ulog => ulog::read_source(src, opts),
        Format::Db3 => db3::read_source(src, opts),
        _ => Err(BinLogError::NotBinary.into()),
    }
}

/// [`read_from`] of a file's bytes.
///
/// # Errors
/// As [`read_from`].
pub fn read(bytes: &[u8], opts: &LoadOptions) -> Result<Log, BinLogError> {
    read_from(bytes, opts).map_err(ReadFromError::in_memory)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::io::options::TopicChoice;

    #[test]
    fn formats_are_told_by_their_magic() {
        assert_eq!(detect(b"\x89MCAP0\r\n\x01"), Some(Format::Mcap));
        assert_eq!(detect(b"#ROSBAG V2.0\n"), Some(Format::RosBag));
        assert_eq!(detect(b"ULog\x01\x12\x35\x01"), Some(Format::Ulog));
        assert_eq!(detect(b"SQLite format 3\0\x10"), Some(Format::Db3));
        assert_eq!(detect(b"SQLite format 3"), None);
        assert_eq!(detect(b"\x89MCAP"), None);
        assert_eq!(detect(b"time_s,gyro_1\n"), None);
        assert_eq!(detect(b"\x93NUMPY"), None);
        assert_eq!(
            read(b"time_s\n", &opts(TopicChoice::Default)),
            Err(BinLogError::NotBinary)
        );
    }

    pub(super) fn opts(topics: TopicChoice) -> LoadOptions {
        LoadOptions {
            topics,
            ..LoadOptions::new(None, usize::MAX)
        }
    }
}
