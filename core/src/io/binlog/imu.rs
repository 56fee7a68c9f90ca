//! The topics of a ROS file: which are IMU topics (`sensor_msgs/Imu`, decoded by
//! [`message`]), which are kept ([`crate::io::options::TopicChoice`]), and their samples.

mod message;

use super::BinLogError;
use crate::io::choose::ColumnChoice;
use crate::io::log::Sensor;
use crate::io::log::{Format, LogChannel, LogGroup, Quantity, Unit, UnitSource};
use crate::io::options::{LoadOptions, TopicChoice};
use message::{decode_cdr, decode_ros1, DecodeError};
pub(crate) use message::{is_imu_type, Encoding, ROS1_IMU, ROS1_IMU_MD5, ROS2_IMU};

/// One topic's samples, column by column.
#[derive(Default)]
struct Series {
    stamps_s: Vec<f64>,
    w: [Vec<f64>; 3],
    a: [Vec<f64>; 3],
}

struct Topic {
    name: String,
    type_name: String,
    /// The reason it cannot be read, for a topic with an IMU type (an encoding, a definition).
    unreadable: Option<String>,
    encoding: Encoding,
    messages: u64,
    /// Its samples while it is kept.
    series: Option<Series>,
}

impl Topic {
    fn is_imu(&self) -> bool {
        is_imu_type(&self.type_name)
    }
}

/// The topics of a ROS file as they are met, and the samples of those kept.
pub(crate) struct Topics {
    format: Format,
    choice: TopicChoice,
    max_values: usize,
    values: usize,
    store_accelerometers: bool,
    topics: Vec<Topic>,
    /// Nanoseconds of the first stamp kept: every topic's stamps count from it.
    origin_ns: Option<i64>,
}

/// A topic's index in [`Topics`].
pub(crate) type TopicId = usize;

impl Topics {
    pub(super) fn new(format: Format, opts: &LoadOptions) -> Self {
        Topics {
            format,
            choice: opts.topics.clone(),
            max_values: opts.max_values,
            values: 0,
            store_accelerometers: opts.sensor == Sensor::Accelerometer
                || opts.with_accelerometers
                || opts.columns != ColumnChoice::Default,
            topics: Vec::new(),
            origin_ns: None,
        }
    }

    /// Registers a topic (a connection, a channel) and returns its id; the same name and type
    /// again (ROS bags repeat connections; MCAP may repeat channels) return the first id.
    /// `unreadable` says why an IMU topic cannot be decoded (its encoding, its definition).
    pub(crate) fn add(
        &mut self,
        name: &str,
        type_name: &str,
        encoding: Encoding,
        unreadable: Option<String>,
    ) -> TopicId {
        if let Some(i) = self
            .topics
            .iter()
            .position(|t| t.name == name && t.type_name == type_name)
        {
            return i;
        }
        let mut topic = Topic {
            name: name.into(),
            type_name: type_name.into(),
            unreadable,
            encoding,
            messages: 0,
            series: None,
        };
        let keep = topic.is_imu()
            && topic.unreadable.is_none()
            && match &self.choice {
                TopicChoice::Named(names) => names.contains(&topic.name),
                TopicChoice::Default => {
                    // The first IMU topic is kept; a second one makes the choice ambiguous, and
                    // nothing more is stored (the file is refused at its end, listing both).
                    let imu_before = self.topics.iter().filter(|t| t.is_imu()).count();
                    if imu_before == 1 {
                        for t in &mut self.topics {
                            t.series = None;
                        }
                        self.values = 0;
                    }
                    imu_before == 0
                }
            };
        if keep {
            topic.series = Some(Series::default());
        }
        self.topics.push(topic);
        self.topics.len() - 1
    }

    /// Whether the topic's messages are decoded (else only counted).
    pub(crate) fn wants(&self, id: TopicId) -> bool {
        self.topics[id].series.is_some()
    }

    /// Counts a message of `id`, and decodes and keeps it when the topic is kept.
    ///
    /// # Errors
    /// A message that does not decode, or the value limit reached.
    pub(crate) fn message(&mut self, id: TopicId, data: &[u8]) -> Result<(), BinLogError> {
        let format = self.format;
        let t = &mut self.topics[id];
        t.messages += 1;
        let Some(series) = t.series.as_mut() else {
            return Ok(());
        };
        let decoded = match t.encoding {
            Encoding::Ros1 => decode_ros1(data),
            Encoding::Cdr => decode_cdr(data),
        };
        let s = decoded.map_err(|e| match e {
            DecodeError::Short { need } => BinLogError::ShortMessage {
                format,
                topic: t.name.clone(),
                index: t.messages,
                len: data.len(),
                need,
            },
            DecodeError::Encapsulation(kind) => BinLogError::Encoding {
                format,
                topic: t.name.clone(),
                what: format!(
                    "message {} has CDR encapsulation {kind:#06x}; this reader takes plain CDR, \
                     0x0000 (big-endian) or 0x0001 (little-endian)",
                    t.messages
                ),
            },
        })?;
        self.values += if self.store_accelerometers { 6 } else { 3 };
        if self.values > self.max_values {
            return Err(BinLogError::TooLarge {
                format,
                limit: self.max_values,
            });
        }
        let origin = *self.origin_ns.get_or_insert(s.stamp_ns);
        series.stamps_s.push((s.stamp_ns - origin) as f64 / 1e9);
        for i in 0..3 {
            series.w[i].push(s.w[i]);
        }
        if self.store_accelerometers {
            for i in 0..3 {
                series.a[i].push(s.a[i]);
            }
        }
        Ok(())
    }

    fn imu_names(&self) -> Vec<String> {
        self.topics
            .iter()
            .filter(|t| t.is_imu())
            .map(|t| t.name.clone())
            .collect()
    }

    /// The kept topics as groups, in the order met.
    ///
    /// # Errors
    /// No IMU topic; several and none chosen; a chosen topic missing, of another type or
    /// unreadable.
    pub(crate) fn finish(self) -> Result<Vec<LogGroup>, BinLogError> {
        let format = self.format;
        match &self.choice {
            TopicChoice::Default => {
                let imu: Vec<&Topic> = self.topics.iter().filter(|t| t.is_imu()).collect();
                match imu.as_slice() {
                    [] => {
                        return Err(BinLogError::NoImuTopic {
                            format,
                            topics: self
                                .topics
                                .iter()
                                .map(|t| (t.name.clone(), t.type_name.clone()))
                                .collect(),
                        })
                    }
                    [one] => one.check_readable(format)?,
                    several => {
                        return Err(BinLogError::SeveralTopics {
                            format,
                            topics: several
                                .iter()
                                .map(|t| (t.name.clone(), t.messages))
                                .collect(),
                        })
                    }
                }
            }
            TopicChoice::Named(names) => {
                for name in names {
                    let mut same = self.topics.iter().filter(|t| t.name == *name);
                    let Some(t) = same.clone().find(|t| t.is_imu()).or(same.next()) else {
                        return Err(BinLogError::NoSuchTopic {
                            format,
                            topic: name.clone(),
                            imu_topics: self.imu_names(),
                        });
                    };
                    if !t.is_imu() {
                        return Err(BinLogError::NotImu {
                            format,
                            topic: name.clone(),
                            type_name: if t.type_name.is_empty() {
                                "untyped".into()
                            } else {
                                t.type_name.clone()
                            },
                            imu_topics: self.imu_names(),
                        });
                    }
                    t.check_readable(format)?;
                }
            }
        }
        Ok(self
            .topics
            .into_iter()
            .filter_map(|t| t.series.map(|s| group(&t.name, s)))
            .collect())
    }
}

impl Topic {
    fn check_readable(&self, format: Format) -> Result<(), BinLogError> {
        match &self.unreadable {
            Some(what) => Err(BinLogError::Encoding {
                format,
                topic: self.name.clone(),
                what: what.clone(),
            }),
            None => Ok(()),
        }
    }
}

fn group(topic: &str, s: Series) -> LogGroup {
    let channel = |name: String, quantity, unit, values| LogChannel {
        name,
        quantity,
        unit,
        unit_source: UnitSource::Format,
        values,
    };
    let [wx, wy, wz] = s.w;
    let [ax, ay, az] = s.a;
    let mut channels = Vec::with_capacity(6);
    for (axis, values) in ["x", "y", "z"].into_iter().zip([wx, wy, wz]) {
        channels.push(channel(
            format!("{topic}:{axis}"),
            Quantity::AngularRate,
            Unit::RadPerS,
            values,
        ));
    }
    for (axis, values) in ["x", "y", "z"].into_iter().zip([ax, ay, az]) {
        channels.push(channel(
            format!("{topic}:linear_acceleration.{axis}"),
            Quantity::Acceleration,
            Unit::MPerS2,
            values,
        ));
    }
    LogGroup {
        name: topic.into(),
        stamps_s: Some(s.stamps_s),
        stamps_origin_s: 0.0,
        stamps_from: Some("header.stamp".into()),
        channels,
    }
}

#[cfg(test)]
mod tests;
