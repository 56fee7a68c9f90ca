//! ROS 2 bags in rosbag2's sqlite3 storage (`.db3`, as Humble and later write them), read
//! with [`super::sqlite`], this crate's read-only reader of SQLite's file format.
//!
//! Read: the tables `topics(id, name, type, serialization_format, offered_qos_profiles, …)`
//! and `messages(id, topic_id, timestamp, data)`, by column position as every rosbag2
//! schema (versions 3 to 9 of the writer's metadata) lays them out; later columns
//! (`type_description_hash`) are passed over. A topic whose type is `sensor_msgs/msg/Imu`
//! is an IMU topic; its messages are decoded in `cdr` ([`super::imu`]). Messages are read
//! in rowid order, the order they were written; each topic's stamps are its messages'
//! `header.stamp`, as in MCAP.
//!
//! rosbag2's per-message compression (`compression_mode: message`) zstd-compresses each
//! message's data, and only `metadata.yaml` says so; a `.db3` alone is read by the data
//! itself: a message that starts with the zstd frame magic `28 b5 2f fd` is unpacked (a CDR
//! message starts with its encapsulation header, `00 00` or `00 01`, so the two cannot be
//! confused). Whole-file compression (`compression_mode: file`, a `.db3.zstd`) is not an
//! SQLite file; unpack it first (`zstd -d`).

use std::collections::HashMap;
use std::io::Read;

use super::chunk::unzstd;
use super::imu::{self, Encoding, Topics};
use super::source::Source;
use super::sqlite::{corrupt, Db, Value};
use super::{BinLogError, ReadFromError, MAX_CHUNK_BYTES};
use crate::io::log::{Format, Log};
use crate::io::options::LoadOptions;

/// The first bytes of a zstd frame (RFC 8878 §3.1.1).
const ZSTD_MAGIC: [u8; 4] = [0x28, 0xb5, 0x2f, 0xfd];

pub(crate) fn read_source<R: Read>(
    src: &mut Source<R>,
    opts: &LoadOptions,
) -> Result<Log, ReadFromError> {
    let mut bytes = Vec::new();
    src.take_into(u64::MAX, &mut bytes)?;
    Ok(read_bytes(&bytes, opts)?)
}

fn read_bytes(bytes: &[u8], opts: &LoadOptions) -> Result<Log, BinLogError> {
    let db = Db::open(bytes)?;
    let root = |name: &str| {
        db.table_root(name)?.ok_or_else(|| {
            corrupt(
                "sqlite_schema (page 1)",
                format!("no table '{name}'; a rosbag2 .db3 has the tables topics and messages"),
            )
        })
    };
    let (topics_root, messages_root) = (root("topics")?, root("messages")?);
    let mut topics = Topics::new(Format::Db3, opts);
    let mut ids = HashMap::new();
    db.scan(topics_root, "topics", |rowid, row, at| {
        let text = |i: usize, what: &str| match row.get(i) {
            Some(Value::Text(t)) => Ok(String::from_utf8_lossy(t).into_owned()),
            other => Err(corrupt(
                at,
                format!("a topic's {what} (column {}) is {other:?}, not text", i + 1),
            )),
        };
        let id = match row.first() {
            Some(Value::Int(id)) => *id,
            _ => rowid,
        };
        let (name, type_name) = (text(1, "name")?, text(2, "type")?);
        let format = text(3, "serialization_format")?;
        let unreadable = (type_name == imu::ROS2_IMU && format != "cdr").then(|| {
            format!(
                "its messages are serialized as '{format}'; sensor_msgs/msg/Imu is read in 'cdr'"
            )
        });
        ids.insert(id, topics.add(&name, &type_name, Encoding::Cdr, unreadable));
        Ok(())
    })?;
    let mut unpacked = Vec::new();
    db.scan(messages_root, "messages", |_, row, at| {
        let (Some(Value::Int(topic_id)), Some(Value::Blob(data))) = (row.get(1), row.get(3)) else {
            return Err(corrupt(
                at,
                format!(
                    "a message row ({} columns) without an integer topic_id and a blob of data",
                    row.len()
                ),
            ));
        };
        let topic = *ids.get(topic_id).ok_or_else(|| {
            corrupt(
                at,
                format!("a message on topic_id {topic_id}, which the topics table does not define"),
            )
        })?;
        if !topics.wants(topic) || !data.starts_with(&ZSTD_MAGIC) {
            return topics.message(topic, data);
        }
        unzstd(data, MAX_CHUNK_BYTES, &mut unpacked)
            .map_err(|what| corrupt(format!("the message at {at}"), what))?;
        topics.message(topic, &unpacked)
    })?;
    Ok(Log {
        format: Format::Db3,
        groups: topics.finish()?,
    })
}
