//! ROS 1 bags, format 2.0, read with no ROS install. The `rosbag` crate needs C bzip2 and
//! lz4 and memory-maps a file, neither of which the page's wasm32 build has, so this is a
//! small reader of the format as the ROS wiki specifies it (`wiki.ros.org/Bags/Format/2.0`):
//!
//! - The version line `#ROSBAG V2.0\n`, then records: `u32` header length, the header, `u32`
//!   data length, the data (integers little-endian).
//! - A header is fields, each a `u32` length then `name=value` (the value binary); the `op`
//!   field (one byte) is the record's type: 0x03 bag header, 0x05 chunk, 0x07 connection,
//!   0x02 message data, 0x04 index data, 0x06 chunk info.
//! - A chunk (`compression` = `none`, `bz2` or `lz4`; `size`, the unpacked length) holds
//!   connection and message records. A connection (`conn`, `topic`) has as data a header
//!   whose fields give the message `type` and its definition's `md5sum`; a message (`conn`,
//!   `time`) has the serialized message as data.
//!
//! Read: every connection and message record, in chunks or not, in file order. The index
//! (index data, chunk info, the connections repeated at the end) is not needed to read a bag
//! from its start; it is only counted, to tell a whole bag from a cut one, since a bag has
//! no end marker: when the bag header gives the index's position (`index_pos`), the file
//! must reach it and hold `conn_count` connections and `chunk_count` chunk infos from there.
//! A bag whose recording stopped before its index was written (`index_pos` 0) is read as far
//! as its records are whole. A connection of type `sensor_msgs/Imu` is an IMU topic, read if
//! its md5sum is the standard definition's ([`super::imu`]).

use std::collections::HashMap;
use std::io::Read;

use super::chunk::{unpack, Codec};
use super::imu::{self, Encoding, TopicId, Topics};
use super::source::Source;
use super::{BinLogError, ReadFromError, MAX_CHUNK_BYTES};
use crate::io::log::{Format, Log};
use crate::io::options::LoadOptions;

/// The version line this reader takes.
pub(crate) const VERSION_LINE: &[u8] = b"#ROSBAG V2.0\n";

const OP_MESSAGE: u8 = 0x02;
const OP_BAG_HEADER: u8 = 0x03;
const OP_INDEX: u8 = 0x04;
const OP_CHUNK: u8 = 0x05;
const OP_CHUNK_INFO: u8 = 0x06;
const OP_CONNECTION: u8 = 0x07;

/// What a chunk may be compressed with, in messages.
const CHUNK_CODECS: &str = "none, bz2 and lz4";

pub(crate) fn read_source<R: Read>(
    src: &mut Source<R>,
    opts: &LoadOptions,
) -> Result<Log, ReadFromError> {
    match src.take(VERSION_LINE.len())? {
        Some(line) if line == VERSION_LINE => {}
        Some(line) => {
            let line = String::from_utf8_lossy(line.strip_suffix(b"\n").unwrap_or(line));
            return Err(corrupt(
                "the version line",
                format!("'{line}' is not read; this reader takes bag format 2.0 (#ROSBAG V2.0)"),
            )
            .into());
        }
        None => return Err(truncated(src, "inside the version line".into())?.into()),
    }
    let mut bag = Bag::new(opts);
    let mut index = Index::default();
    let (mut header, mut data) = (Vec::new(), Vec::new());
    loop {
        let start = src.offset();
        if src.peek(1)?.is_empty() {
            if start == VERSION_LINE.len() as u64 {
                return Err(truncated(src, "before its bag header record".into())?.into());
            }
            break;
        }
        let cut = |src: &mut Source<R>, kind: &str| {
            truncated(
                src,
                format!("inside the {kind}record that starts at byte {start}"),
            )
        };
        header.clear();
        if !read_sized(src, &mut header)? {
            return Err(cut(src, "")?.into());
        }
        let at = format!("the record at byte {start}");
        let fields = Fields::parse(&header).map_err(|what| corrupt(&at, what))?;
        let op = fields.op().map_err(|what| corrupt(&at, what))?;
        if start == VERSION_LINE.len() as u64 && op != OP_BAG_HEADER {
            return Err(corrupt(
                &at,
                format!(
                    "the first record has op {op:#04x}; a bag starts with its bag header (op 0x03)"
                ),
            )
            .into());
        }
        let kind = match op {
            OP_CHUNK => "chunk ",
            OP_CONNECTION => "connection ",
            OP_MESSAGE => "message ",
            OP_BAG_HEADER => "bag header ",
            _ => "",
        };
        let Some(len) = src.take(4)?.map(le_u32) else {
            return Err(cut(src, kind)?.into());
        };
        data.clear();
        let complete = if matches!(op, OP_INDEX | OP_CHUNK_INFO | OP_BAG_HEADER) {
            src.skip(u64::from(len))?
        } else {
            src.take_into(u64::from(len), &mut data)?
        };
        if !complete {
            return Err(cut(src, kind)?.into());
        }
        match op {
            OP_CHUNK => bag.chunk(&fields, &data, &format!("the chunk at byte {start}"))?,
            OP_BAG_HEADER => index = Index::of(&fields).map_err(|what| corrupt(&at, what))?,
            _ => bag.record(op, &fields, &data, &at)?,
        }
        if index.pos > 0 && start >= index.pos {
            match op {
                OP_CONNECTION => index.connections_seen += 1,
                OP_CHUNK_INFO => index.chunk_infos_seen += 1,
                _ => {}
            }
        }
    }
    if let Some(part) = index.missing(src.offset()) {
        return Err(truncated(src, part)?.into());
    }
    Ok(Log {
        format: Format::RosBag,
        groups: bag.topics.finish()?,
    })
}

fn corrupt(at: impl Into<String>, what: impl Into<String>) -> BinLogError {
    BinLogError::Corrupt {
        format: Format::RosBag,
        at: at.into(),
        what: what.into(),
    }
}

/// The error for a file that ends inside `part`, at the file's end.
fn truncated<R: Read>(src: &mut Source<R>, part: String) -> Result<BinLogError, ReadFromError> {
    src.skip(u64::MAX)?;
    Ok(BinLogError::Truncated {
        format: Format::RosBag,
        offset: src.offset(),
        part,
    })
}

fn le_u32(b: &[u8]) -> u32 {
    u32::from_le_bytes(b[..4].try_into().expect("4 bytes"))
}

/// A `u32` length and that many bytes, appended to `out`; `false` when the file ends first.
fn read_sized<R: Read>(src: &mut Source<R>, out: &mut Vec<u8>) -> Result<bool, ReadFromError> {
    let Some(len) = src.take(4)?.map(le_u32) else {
        return Ok(false);
    };
    Ok(src.take_into(u64::from(len), out)?)
}

/// Where the bag header puts the index, and what of it was read. A bag whose recording
/// was cut before the index was written has `index_pos` 0: it is read as far as its records
/// are whole. Otherwise the index must be all there, or the file was cut.
#[derive(Default)]
struct Index {
    pos: u64,
    connections: u32,
    chunk_infos: u32,
    connections_seen: u32,
    chunk_infos_seen: u32,
}

impl Index {
    fn of(fields: &Fields) -> Result<Index, String> {
        Ok(Index {
            pos: fields.u64("index_pos")?,
            connections: fields.u32("conn_count")?,
            chunk_infos: fields.u32("chunk_count")?,
            ..Index::default()
        })
    }

    /// What the file lacks of its index when it ends at `end`, if anything.
    fn missing(&self, end: u64) -> Option<String> {
        if self.pos == 0 {
            return None;
        }
        if end < self.pos {
            return Some(format!(
                "before its index, which the bag header puts at byte {}",
                self.pos
            ));
        }
        (self.connections_seen < self.connections || self.chunk_infos_seen < self.chunk_infos).then(
            || {
                format!(
                    "inside its index, after {} of its {} connections and {} of its {} chunk infos",
                    self.connections_seen,
                    self.connections,
                    self.chunk_infos_seen,
                    self.chunk_infos
                )
            },
        )
    }
}

/// A record header's fields.
struct Fields<'a>(Vec<(&'a [u8], &'a [u8])>);

impl<'a> Fields<'a> {
    fn parse(mut b: &'a [u8]) -> Result<Self, String> {
        let mut fields = Vec::new();
        while !b.is_empty() {
            let len = b
                .get(..4)
                .map(le_u32)
                .ok_or("its header ends inside a field length")?;
            let field = usize::try_from(len)
                .ok()
                .and_then(|len| b.get(4..4usize.checked_add(len)?))
                .ok_or_else(|| {
                    format!("a header field of {len} bytes runs past the header's end")
                })?;
            let eq = field
                .iter()
                .position(|&c| c == b'=')
                .ok_or("a header field has no '='")?;
            fields.push((&field[..eq], &field[eq + 1..]));
            b = &b[4 + field.len()..];
        }
        Ok(Fields(fields))
    }

    fn get(&self, name: &str) -> Option<&'a [u8]> {
        self.0
            .iter()
            .find(|(n, _)| *n == name.as_bytes())
            .map(|&(_, v)| v)
    }

    fn op(&self) -> Result<u8, String> {
        match self.get("op") {
            Some([op]) => Ok(*op),
            Some(_) => Err("its op field is not one byte".into()),
            None => Err("its header has no op field".into()),
        }
    }

    fn u32(&self, name: &str) -> Result<u32, String> {
        match self.get(name) {
            Some(v) if v.len() == 4 => Ok(le_u32(v)),
            Some(_) => Err(format!("its {name} field is not 4 bytes")),
            None => Err(format!("its header has no {name} field")),
        }
    }

    fn u64(&self, name: &str) -> Result<u64, String> {
        match self.get(name) {
            Some(v) if v.len() == 8 => Ok(u64::from_le_bytes(v.try_into().expect("8 bytes"))),
            Some(_) => Err(format!("its {name} field is not 8 bytes")),
            None => Err(format!("its header has no {name} field")),
        }
    }

    fn text(&self, name: &str) -> Result<String, String> {
        self.get(name)
            .map(|v| String::from_utf8_lossy(v).into_owned())
            .ok_or_else(|| format!("its header has no {name} field"))
    }
}

/// What is known of the bag so far.
struct Bag {
    topics: Topics,
    connections: HashMap<u32, TopicId>,
    unpacked: Vec<u8>,
}

impl Bag {
    fn new(opts: &LoadOptions) -> Self {
        Bag {
            topics: Topics::new(Format::RosBag, opts),
            connections: HashMap::new(),
            unpacked: Vec::new(),
        }
    }

    /// A connection or a message; other records are passed over.
    fn record(
        &mut self,
        op: u8,
        fields: &Fields,
        data: &[u8],
        at: &str,
    ) -> Result<(), BinLogError> {
        match op {
            OP_CONNECTION => self
                .connection(fields, data)
                .map_err(|what| corrupt(at, what)),
            OP_MESSAGE => {
                let conn = fields.u32("conn").map_err(|what| corrupt(at, what))?;
                let topic = *self.connections.get(&conn).ok_or_else(|| {
                    corrupt(at, format!("a message on connection {conn}, which no connection record before it defines"))
                })?;
                self.topics.message(topic, data)
            }
            _ => Ok(()),
        }
    }

    fn connection(&mut self, fields: &Fields, data: &[u8]) -> Result<(), String> {
        let conn = fields.u32("conn")?;
        let topic = fields.text("topic")?;
        let info = Fields::parse(data).map_err(|e| format!("its connection header: {e}"))?;
        let type_name = info
            .text("type")
            .map_err(|e| format!("its connection header: {e}"))?;
        let md5 = info.text("md5sum").unwrap_or_default();
        let unreadable = (type_name == imu::ROS1_IMU && md5 != imu::ROS1_IMU_MD5).then(|| {
            format!(
                "its sensor_msgs/Imu definition has md5sum '{md5}', not the standard one's {}; \
                 this reader takes the standard message",
                imu::ROS1_IMU_MD5
            )
        });
        let id = self
            .topics
            .add(&topic, &type_name, Encoding::Ros1, unreadable);
        self.connections.insert(conn, id);
        Ok(())
    }

    fn chunk(&mut self, fields: &Fields, data: &[u8], at: &str) -> Result<(), BinLogError> {
        let compression = fields
            .text("compression")
            .map_err(|what| corrupt(at, what))?;
        let size = fields.u32("size").map_err(|what| corrupt(at, what))?;
        let codec = match compression.as_str() {
            "none" => None,
            "bz2" => Some(Codec::Bz2),
            "lz4" => Some(Codec::Lz4),
            _ => {
                return Err(BinLogError::Compression {
                    format: Format::RosBag,
                    at: at.into(),
                    compression,
                    allowed: CHUNK_CODECS,
                })
            }
        };
        let mut unpacked = std::mem::take(&mut self.unpacked);
        let records: &[u8] = match codec {
            None => data,
            Some(codec) => {
                let size = usize::try_from(size)
                    .ok()
                    .filter(|&s| s <= MAX_CHUNK_BYTES)
                    .ok_or_else(|| {
                        corrupt(
                            at,
                            format!(
                                "it unpacks to {size} bytes, above this reader's limit of \
                                 {MAX_CHUNK_BYTES}; record the bag with smaller chunks"
                            ),
                        )
                    })?;
                unpack(codec, data, size, &mut unpacked).map_err(|what| corrupt(at, what))?;
                &unpacked
            }
        };
        let result = self.chunk_records(records, at);
        self.unpacked = unpacked;
        result
    }

    fn chunk_records(&mut self, mut rest: &[u8], at: &str) -> Result<(), BinLogError> {
        let cut = |what: &str| corrupt(at, format!("its records end inside a record's {what}"));
        while !rest.is_empty() {
            let header = split_sized(&mut rest).ok_or_else(|| cut("header"))?;
            let fields = Fields::parse(header).map_err(|what| corrupt(at, what))?;
            let op = fields.op().map_err(|what| corrupt(at, what))?;
            let data = split_sized(&mut rest).ok_or_else(|| cut("data"))?;
            self.record(op, &fields, data, at)?;
        }
        Ok(())
    }
}

/// A `u32` length and that many bytes, split off the front of `rest`.
fn split_sized<'a>(rest: &mut &'a [u8]) -> Option<&'a [u8]> {
    let len = usize::try_from(le_u32(rest.get(..4)?)).ok()?;
    let part = rest.get(4..4usize.checked_add(len)?)?;
    *rest = &rest[4 + len..];
    Some(part)
}
