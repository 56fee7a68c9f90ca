//! ROS 2 bags in MCAP (<https://mcap.dev/spec>), read with the `mcap` crate's sans-io
//! [`LinearReader`]: this module hands it the file a piece at a time and takes back its
//! records. The crate's own chunk decoders are C (zstd-sys, lz4-sys), which the page's
//! wasm32 build cannot link, so the reader is built without them and asked to hand over
//! each chunk whole (`emit_chunks`); [`super::chunk`] unpacks it with pure-Rust decoders
//! (zstd, lz4, or none) and this module walks the records inside (opcode `u8`, length
//! `u64`, body, as in the data section).
//!
//! Read: Schema, Channel and Message records in the data section, in chunks or not. A
//! channel whose schema is `sensor_msgs/msg/Imu` (or ROS 1's `sensor_msgs/Imu`) is an IMU
//! topic; its messages are decoded in `cdr` (ROS 2) or `ros1` message encoding
//! ([`super::imu`]). Everything after the Data End record (the summary, which repeats the
//! schemas and channels) and every other record is passed over. Checked: the magic bytes at
//! both ends, the data section's CRC when the file has one, each chunk's CRC of its
//! unpacked records when it has one.

use std::collections::HashMap;
use std::io::Read;

use mcap::records::{op, Record};
use mcap::sans_io::{LinearReadEvent, LinearReader, LinearReaderOptions};

use super::chunk::{unpack, Codec};
use super::imu::{self, Encoding, TopicId, Topics};
use super::source::Source;
use super::{BinLogError, ReadFromError, MAX_CHUNK_BYTES};
use crate::io::log::{Format, Log};
use crate::io::options::LoadOptions;

/// What a chunk may be compressed with, in messages.
const CHUNK_CODECS: &str = "zstd, lz4 and uncompressed chunks";

/// The longest record (a chunk whole, with its header) read: without a limit the linear
/// reader's `9 + length` overflows on a corrupt length near `u64::MAX` (found by fuzz_mcap).
const MAX_RECORD_BYTES: usize = MAX_CHUNK_BYTES + (1 << 20);

/// Bytes handed to the linear reader at a time, whatever it asks for (a corrupt length asks
/// for more than the file holds).
const FEED: usize = 1 << 20;

pub(crate) fn read_source<R: Read>(
    src: &mut Source<R>,
    opts: &LoadOptions,
) -> Result<Log, ReadFromError> {
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_emit_chunks(true)
            .with_validate_data_section_crc(true)
            .with_record_length_limit(MAX_RECORD_BYTES),
    );
    let mut file = File::new(opts);
    while let Some(event) = reader.next_event() {
        match event.map_err(|e| crate_error(e, src.offset()))? {
            LinearReadEvent::ReadRequest(need) => {
                let n = src.read_into(reader.insert(need.clamp(1, FEED)))?;
                reader.notify_read(n);
            }
            LinearReadEvent::Record { opcode, data } => file.record(opcode, data)?,
        }
    }
    Ok(Log {
        format: Format::Mcap,
        groups: file.topics.finish()?,
    })
}

fn corrupt(at: impl Into<String>, what: impl Into<String>) -> BinLogError {
    BinLogError::Corrupt {
        format: Format::Mcap,
        at: at.into(),
        what: what.into(),
    }
}

fn crate_error(e: mcap::McapError, offset: u64) -> BinLogError {
    match e {
        mcap::McapError::UnexpectedEof => BinLogError::Truncated {
            format: Format::Mcap,
            offset,
            part: "before its footer and closing magic bytes".into(),
        },
        mcap::McapError::BadMagic => corrupt(
            "magic bytes",
            "an MCAP file starts and ends with \\x89MCAP0\\r\\n; these are not",
        ),
        mcap::McapError::RecordTooLarge { opcode, len } => corrupt(
            format!("near byte {offset}"),
            format!(
                "a record (opcode {opcode:#04x}) of {len} bytes, above this reader's limit of \
                 {MAX_RECORD_BYTES}"
            ),
        ),
        other => corrupt(format!("near byte {offset}"), other.to_string()),
    }
}

/// What is known of the file so far.
struct File {
    topics: Topics,
    /// Schema id → (name, encoding).
    schemas: HashMap<u16, String>,
    channels: HashMap<u16, TopicId>,
    chunks: u64,
    past_data_end: bool,
    /// A chunk's unpacked records, kept between chunks.
    unpacked: Vec<u8>,
}

impl File {
    fn new(opts: &LoadOptions) -> Self {
        File {
            topics: Topics::new(Format::Mcap, opts),
            schemas: HashMap::new(),
            channels: HashMap::new(),
            chunks: 0,
            past_data_end: false,
            unpacked: Vec::new(),
        }
    }

    fn record(&mut self, opcode: u8, data: &[u8]) -> Result<(), BinLogError> {
        if self.past_data_end {
            return Ok(());
        }
        match opcode {
            op::DATA_END => self.past_data_end = true,
            op::CHUNK => self.chunk(data)?,
            _ => self.data_record(opcode, data, "the data section")?,
        }
        Ok(())
    }

    /// A Schema, Channel or Message record (in a chunk or not); others are passed over.
    fn data_record(&mut self, opcode: u8, data: &[u8], at: &str) -> Result<(), BinLogError> {
        match opcode {
            op::MESSAGE => {
                // channel_id u16, sequence u32, log_time u64, publish_time u64, then the data.
                let (Some(id), Some(body)) = (data.get(..2), data.get(22..)) else {
                    return Err(corrupt(
                        at,
                        "a message record shorter than its 22-byte header",
                    ));
                };
                let id = u16::from_le_bytes([id[0], id[1]]);
                let topic = *self.channels.get(&id).ok_or_else(|| {
                    corrupt(
                        at,
                        format!(
                            "a message on channel {id}, which no channel record before it defines"
                        ),
                    )
                })?;
                self.topics.message(topic, body)
            }
            op::SCHEMA => match mcap::parse_record(opcode, data) {
                Ok(Record::Schema { header, .. }) => {
                    self.schemas.insert(header.id, header.name);
                    Ok(())
                }
                _ => Err(corrupt(at, "a schema record that does not parse")),
            },
            op::CHANNEL => match mcap::parse_record(opcode, data) {
                Ok(Record::Channel(c)) => self.channel(c, at),
                _ => Err(corrupt(at, "a channel record that does not parse")),
            },
            _ => Ok(()),
        }
    }

    fn channel(&mut self, c: mcap::records::Channel, at: &str) -> Result<(), BinLogError> {
        let type_name = match c.schema_id {
            0 => String::new(),
            id => self.schemas.get(&id).cloned().ok_or_else(|| {
                corrupt(
                    at,
                    format!("channel {} refers to schema {id}, which no schema record before it defines", c.topic),
                )
            })?,
        };
        let is_imu = imu::is_imu_type(&type_name);
        let (encoding, unreadable) = match c.message_encoding.as_str() {
            "cdr" => (Encoding::Cdr, None),
            "ros1" => (Encoding::Ros1, None),
            other => (
                Encoding::Cdr,
                is_imu.then(|| {
                    format!(
                        "its messages are in '{other}' encoding; sensor_msgs/msg/Imu is read in \
                         'cdr' (ROS 2) or 'ros1'"
                    )
                }),
            ),
        };
        let topic = self.topics.add(&c.topic, &type_name, encoding, unreadable);
        self.channels.insert(c.id, topic);
        Ok(())
    }

    fn chunk(&mut self, data: &[u8]) -> Result<(), BinLogError> {
        self.chunks += 1;
        let at = format!("chunk {}", self.chunks);
        let Ok(Record::Chunk { header, data }) = mcap::parse_record(op::CHUNK, data) else {
            return Err(corrupt(at, "the chunk record does not parse"));
        };
        let codec = match header.compression.as_str() {
            "" => None,
            "zstd" => Some(Codec::Zstd),
            "lz4" => Some(Codec::Lz4),
            other => {
                return Err(BinLogError::Compression {
                    format: Format::Mcap,
                    at,
                    compression: other.into(),
                    allowed: CHUNK_CODECS,
                })
            }
        };
        let mut unpacked = std::mem::take(&mut self.unpacked);
        let records: &[u8] = match codec {
            None => &data,
            Some(codec) => {
                let size = usize::try_from(header.uncompressed_size)
                    .ok()
                    .filter(|&s| s <= MAX_CHUNK_BYTES)
                    .ok_or_else(|| {
                        corrupt(
                            &at,
                            format!(
                                "it unpacks to {} bytes, above this reader's limit of {MAX_CHUNK_BYTES}; \
                                 write the file with smaller chunks",
                                header.uncompressed_size
                            ),
                        )
                    })?;
                unpack(codec, &data, size, &mut unpacked).map_err(|what| corrupt(&at, what))?;
                &unpacked
            }
        };
        if header.uncompressed_crc != 0 {
            let crc = crc32fast::hash(records);
            if crc != header.uncompressed_crc {
                return Err(corrupt(
                    at,
                    format!(
                        "the CRC of its records is {crc:#010x} where the chunk says {:#010x} (corrupt)",
                        header.uncompressed_crc
                    ),
                ));
            }
        }
        let result = self.chunk_records(records, &at);
        self.unpacked = unpacked;
        result
    }

    fn chunk_records(&mut self, mut rest: &[u8], at: &str) -> Result<(), BinLogError> {
        while !rest.is_empty() {
            let Some(head) = rest.get(..9) else {
                return Err(corrupt(at, "its records end inside a record header"));
            };
            let len = u64::from_le_bytes(head[1..9].try_into().expect("8 bytes"));
            let body = usize::try_from(len)
                .ok()
                .and_then(|len| rest.get(9..9usize.checked_add(len)?))
                .ok_or_else(|| {
                    corrupt(
                        at,
                        format!("a record of {len} bytes runs past the end of the chunk"),
                    )
                })?;
            self.data_record(head[0], body, at)?;
            rest = &rest[9 + body.len()..];
        }
        Ok(())
    }
}
