//! PX4 ULog (`.ulg`), as `docs.px4.io/main/en/dev_log/ulog_file_format` specifies it:
//!
//! - A 16-byte header: the magic `ULog\x01\x12\x35`, a version byte, a `u64` start time (µs).
//! - Then messages, each `u16` payload size, `u8` type, payload (integers little-endian).
//!   Read: 'B' flag bits (refused when an incompatible flag other than DATA_APPENDED is
//!   set), 'F' formats, 'A' subscriptions (`u8 multi_id`, `u16 msg_id`, the message name),
//!   'R' unsubscriptions and 'D' data (`u16 msg_id`, the fields). Every other type is passed
//!   over (info, parameters, log strings, sync, dropouts, and types to come).
//! - With DATA_APPENDED, the flag bits give up to three offsets where appended data starts;
//!   a message that runs past such an offset is cut and skipped, and reading goes on at the
//!   offset (as pyulog does).
//!
//! Read as gyros: `sensor_combined` (`gyro_rad[0..2]`, with `accelerometer_m_s2[0..2]` as
//! accelerometers; stamps from `timestamp`) and every instance of `sensor_gyro` (`x|y|z`);
//! as accelerometers, every instance of `sensor_accel`. Their stamps are `timestamp_sample`
//! where the format has it (when the sensor sampled), else `timestamp`, in µs.

mod format;

use std::collections::HashMap;
use std::io::Read;

use self::format::{FieldAt, Formats, Layout, Prim};
use super::source::Source;
use super::{BinLogError, ReadFromError};
use crate::io::log::{Format, Log, LogChannel, LogGroup, Quantity, Unit, UnitSource};
use crate::io::options::{LoadOptions, TopicChoice};

/// The incompatible flag bit this reader knows: data appended at the offsets given.
const DATA_APPENDED: u8 = 1;

fn corrupt(at: impl Into<String>, what: impl Into<String>) -> BinLogError {
    BinLogError::Corrupt {
        format: Format::Ulog,
        at: at.into(),
        what: what.into(),
    }
}

fn truncated<R: Read>(src: &mut Source<R>, part: String) -> Result<BinLogError, ReadFromError> {
    src.skip(u64::MAX)?;
    Ok(BinLogError::Truncated {
        format: Format::Ulog,
        offset: src.offset(),
        part,
    })
}

pub(crate) fn read_source<R: Read>(
    src: &mut Source<R>,
    opts: &LoadOptions,
) -> Result<Log, ReadFromError> {
    match src.take(16)? {
        Some(h) if h.starts_with(super::ULOG_MAGIC) => {}
        Some(_) => {
            return Err(corrupt("the header", "it does not start with ULog's magic bytes").into())
        }
        None => return Err(truncated(src, "inside its 16-byte header".into())?.into()),
    }
    let mut log = Ulog::new(opts);
    let mut appended: Vec<u64> = Vec::new();
    let mut first = true;
    loop {
        let start = src.offset();
        appended.retain(|&o| o > start);
        let (size, kind) = match *src.peek(3)? {
            [] => break,
            [lo, hi, kind] => (usize::from(u16::from_le_bytes([lo, hi])), kind),
            _ => {
                let part = format!("inside the message header at byte {start}");
                return Err(truncated(src, part)?.into());
            }
        };
        let end = start + 3 + size as u64;
        if let Some(&next) = appended.first() {
            if end > next {
                // Cut where the appended data begins.
                src.skip(next - start)?;
                continue;
            }
        }
        let Some(msg) = src.take(3 + size)? else {
            let part = format!(
                "inside the '{}' message of {size} bytes that starts at byte {start}",
                char::from(kind).escape_default()
            );
            return Err(truncated(src, part)?.into());
        };
        let body = &msg[3..];
        let at = format!(
            "the '{}' message at byte {start}",
            char::from(kind).escape_default()
        );
        match kind {
            b'B' if first => appended = flag_bits(body).map_err(|what| corrupt(&at, what))?,
            b'F' => {
                let text = String::from_utf8_lossy(body);
                log.formats.add(&text).map_err(|what| corrupt(&at, what))?;
            }
            b'A' => log.subscribe(body).map_err(|what| corrupt(&at, what))?,
            b'R' => {
                let id = body
                    .get(..2)
                    .ok_or_else(|| corrupt(&at, "shorter than its msg_id"))?;
                log.subs.remove(&u16::from_le_bytes([id[0], id[1]]));
            }
            b'D' => log.data(body, &at)?,
            _ => {}
        }
        first = false;
    }
    Ok(Log {
        format: Format::Ulog,
        groups: log.finish()?,
    })
}

/// The appended-data offsets of a 'B' message; refuses incompatible flags it does not know.
fn flag_bits(body: &[u8]) -> Result<Vec<u64>, String> {
    if body.len() < 40 {
        return Err(format!("{} bytes, where flag bits take 40", body.len()));
    }
    let incompat = &body[8..16];
    if incompat[0] & !DATA_APPENDED != 0 || incompat[1..].iter().any(|&b| b != 0) {
        return Err(format!(
            "incompatible flags {incompat:02x?} are set; this reader knows only DATA_APPENDED \
             (bit 0 of the first byte), and a log with others cannot be read safely"
        ));
    }
    if incompat[0] & DATA_APPENDED == 0 {
        return Ok(Vec::new());
    }
    let mut offsets: Vec<u64> = body[16..40]
        .chunks_exact(8)
        .map(|c| u64::from_le_bytes(c.try_into().expect("8 bytes")))
        .filter(|&o| o != 0)
        .collect();
    offsets.sort_unstable();
    Ok(offsets)
}

/// Which PX4 message a group comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Combined,
    Gyro,
    Accel,
}

impl Kind {
    fn of(name: &str) -> Option<Kind> {
        match name {
            "sensor_combined" => Some(Kind::Combined),
            "sensor_gyro" => Some(Kind::Gyro),
            "sensor_accel" => Some(Kind::Accel),
            _ => None,
        }
    }
}

/// One read channel: where its value sits.
struct Column {
    name: String,
    quantity: Quantity,
    unit: Unit,
    offset: usize,
    prim: Prim,
}

/// A subscription read as a group.
struct Group {
    name: String,
    message: String,
    kind: Kind,
    layout_min: usize,
    layout_size: usize,
    stamp_offset: usize,
    stamps_from: &'static str,
    columns: Vec<Column>,
    samples: u64,
    /// Stamps (s) and each column's values, while the group is kept.
    kept: Option<(Vec<f64>, Vec<Vec<f64>>)>,
}

/// What a 'D' message with this `msg_id` feeds.
enum Sub {
    Group(usize),
    /// Counted only, for the list of what the log holds: its index in `Ulog::other`.
    Other(usize),
}

struct Ulog {
    choice: TopicChoice,
    max_values: usize,
    values: usize,
    formats: Formats,
    subs: HashMap<u16, Sub>,
    groups: Vec<Group>,
    /// Other subscriptions: message name and data messages seen.
    other: Vec<(String, u64)>,
}

fn field<'a>(
    layout: &'a Layout,
    name: &str,
    message: &str,
    want: &str,
) -> Result<&'a FieldAt, String> {
    layout.fields.get(name).ok_or_else(|| {
        format!("{message} has no field {name}; this reader takes PX4's {message} with {want}")
    })
}

fn value_prim(f: &FieldAt, name: &str, message: &str, len: usize) -> Result<Prim, String> {
    match f.prim {
        Some(p @ (Prim::F32 | Prim::F64)) if f.len >= len => Ok(p),
        _ => Err(format!(
            "the field {name} of {message} is not float or double{}",
            if len > 1 {
                format!("[{len}]")
            } else {
                String::new()
            }
        )),
    }
}

impl Ulog {
    fn new(opts: &LoadOptions) -> Self {
        Ulog {
            choice: opts.topics.clone(),
            max_values: opts.max_values,
            values: 0,
            formats: Formats::default(),
            subs: HashMap::new(),
            groups: Vec::new(),
            other: Vec::new(),
        }
    }

    /// An 'A' message: `u8 multi_id`, `u16 msg_id`, the message name.
    fn subscribe(&mut self, body: &[u8]) -> Result<(), String> {
        if body.len() < 4 {
            return Err(format!(
                "{} bytes, shorter than multi_id, msg_id and a name",
                body.len()
            ));
        }
        let multi_id = body[0];
        let msg_id = u16::from_le_bytes([body[1], body[2]]);
        let message = String::from_utf8_lossy(&body[3..]).into_owned();
        let Some(kind) = Kind::of(&message) else {
            self.other.push((message, 0));
            self.subs.insert(msg_id, Sub::Other(self.other.len() - 1));
            return Ok(());
        };
        let name = match (kind, multi_id) {
            (Kind::Combined, 0) => message.clone(),
            _ => format!("{message}[{multi_id}]"),
        };
        let group = self.group(name, message, kind)?;
        self.groups.push(group);
        self.subs.insert(msg_id, Sub::Group(self.groups.len() - 1));
        Ok(())
    }

    fn group(&self, name: String, message: String, kind: Kind) -> Result<Group, String> {
        let layout = self.formats.layout(&message)?;
        let stamp_name = match layout.fields.get("timestamp_sample") {
            Some(_) if kind != Kind::Combined => "timestamp_sample",
            _ => "timestamp",
        };
        let stamp = field(&layout, stamp_name, &message, "a uint64_t timestamp")?;
        if stamp.prim != Some(Prim::U64) || stamp.len != 1 {
            return Err(format!(
                "the field {stamp_name} of {message} is not uint64_t"
            ));
        }
        let mut columns = Vec::new();
        let mut add =
            |field_name: &str, index: Option<usize>, quantity, unit, f: &FieldAt, prim: Prim| {
                let label = match index {
                    Some(i) => format!("{field_name}[{i}]"),
                    None => field_name.to_string(),
                };
                columns.push(Column {
                    name: format!("{name}:{label}"),
                    quantity,
                    unit,
                    offset: f.offset + index.unwrap_or(0) * prim.size(),
                    prim,
                });
            };
        match kind {
            Kind::Combined => {
                let g = field(&layout, "gyro_rad", &message, "gyro_rad[3]")?;
                let p = value_prim(g, "gyro_rad", &message, 3)?;
                for i in 0..3 {
                    add(
                        "gyro_rad",
                        Some(i),
                        Quantity::AngularRate,
                        Unit::RadPerS,
                        g,
                        p,
                    );
                }
                if let Some(a) = layout.fields.get("accelerometer_m_s2") {
                    let p = value_prim(a, "accelerometer_m_s2", &message, 3)?;
                    for i in 0..3 {
                        add(
                            "accelerometer_m_s2",
                            Some(i),
                            Quantity::Acceleration,
                            Unit::MPerS2,
                            a,
                            p,
                        );
                    }
                }
            }
            Kind::Gyro | Kind::Accel => {
                let (quantity, unit) = match kind {
                    Kind::Gyro => (Quantity::AngularRate, Unit::RadPerS),
                    _ => (Quantity::Acceleration, Unit::MPerS2),
                };
                for axis in ["x", "y", "z"] {
                    let f = field(&layout, axis, &message, "x, y and z")?;
                    let p = value_prim(f, axis, &message, 1)?;
                    add(axis, None, quantity, unit, f, p);
                }
            }
        }
        let keep = match &self.choice {
            TopicChoice::Default => true,
            TopicChoice::Named(names) => names.iter().any(|n| *n == name || *n == message),
        };
        let width = columns.len();
        Ok(Group {
            name,
            message,
            kind,
            layout_min: layout.min_size,
            layout_size: layout.size,
            stamp_offset: stamp.offset,
            stamps_from: if stamp_name == "timestamp" {
                "µs timestamp"
            } else {
                "µs timestamp_sample"
            },
            columns,
            samples: 0,
            kept: keep.then(|| (Vec::new(), vec![Vec::new(); width])),
        })
    }

    /// A 'D' message: `u16 msg_id`, then the fields.
    fn data(&mut self, body: &[u8], at: &str) -> Result<(), BinLogError> {
        let id = body
            .get(..2)
            .ok_or_else(|| corrupt(at, "shorter than its msg_id"))?;
        let id = u16::from_le_bytes([id[0], id[1]]);
        let g = match self.subs.get(&id) {
            Some(Sub::Group(g)) => &mut self.groups[*g],
            Some(Sub::Other(o)) => {
                self.other[*o].1 += 1;
                return Ok(());
            }
            None => {
                return Err(corrupt(
                    at,
                    format!("data for msg_id {id}, which no 'A' message subscribed"),
                ))
            }
        };
        let fields = &body[2..];
        if fields.len() < g.layout_min || fields.len() > g.layout_size {
            return Err(corrupt(
                at,
                format!(
                    "{} holds {} bytes of fields; its format takes {} to {}",
                    g.name,
                    fields.len(),
                    g.layout_min,
                    g.layout_size
                ),
            ));
        }
        g.samples += 1;
        let Some((stamps, columns)) = g.kept.as_mut() else {
            return Ok(());
        };
        self.values += columns.len();
        if self.values > self.max_values {
            return Err(BinLogError::TooLarge {
                format: Format::Ulog,
                limit: self.max_values,
            });
        }
        // The layout's fields lie within min_size (only padding follows them).
        let us = u64::from_le_bytes(
            fields[g.stamp_offset..g.stamp_offset + 8]
                .try_into()
                .expect("8 bytes"),
        );
        stamps.push(us as f64 / 1e6);
        for (c, values) in g.columns.iter().zip(columns.iter_mut()) {
            let b = &fields[c.offset..c.offset + c.prim.size()];
            values.push(match c.prim {
                Prim::F32 => f64::from(f32::from_le_bytes(b.try_into().expect("4 bytes"))),
                _ => f64::from_le_bytes(b.try_into().expect("8 bytes")),
            });
        }
        Ok(())
    }

    fn finish(self) -> Result<Vec<LogGroup>, BinLogError> {
        let with_data: Vec<&Group> = self.groups.iter().filter(|g| g.samples > 0).collect();
        if !with_data.iter().any(|g| g.kind != Kind::Accel) {
            let mut logged: Vec<String> = Vec::new();
            let names = self
                .groups
                .iter()
                .filter(|g| g.samples > 0)
                .map(|g| &g.message)
                .chain(self.other.iter().filter(|o| o.1 > 0).map(|o| &o.0));
            for n in names {
                if !logged.contains(n) {
                    logged.push(n.clone());
                }
            }
            logged.sort();
            return Err(BinLogError::NoGyro { logged });
        }
        if let TopicChoice::Named(names) = &self.choice {
            for n in names {
                if !with_data.iter().any(|g| g.name == *n || g.message == *n) {
                    return Err(BinLogError::NoSuchTopic {
                        format: Format::Ulog,
                        topic: n.clone(),
                        imu_topics: with_data.iter().map(|g| g.name.clone()).collect(),
                    });
                }
            }
        }
        Ok(self
            .groups
            .into_iter()
            .filter(|g| g.samples > 0)
            .filter_map(|g| {
                let (stamps, values) = g.kept?;
                let channels = g
                    .columns
                    .into_iter()
                    .zip(values)
                    .map(|(c, values)| LogChannel {
                        name: c.name,
                        quantity: c.quantity,
                        unit: c.unit,
                        unit_source: UnitSource::Format,
                        values,
                    })
                    .collect();
                Some(LogGroup {
                    name: g.name,
                    stamps_s: Some(stamps),
                    stamps_origin_s: 0.0,
                    stamps_from: Some(g.stamps_from.into()),
                    channels,
                })
            })
            .collect())
    }
}

#[cfg(test)]
mod tests;
