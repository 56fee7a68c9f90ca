//! `sensor_msgs/Imu` in both ROS serializations, and the topics of a ROS file: which are
//! IMU topics, which are kept ([`crate::io::options::TopicChoice`]), and their samples.
//!
//! The message (ROS 1 `sensor_msgs/Imu`, ROS 2 `sensor_msgs/msg/Imu`, the same fields):
//! `std_msgs/Header header` (ROS 1: `uint32 seq`, `time stamp`, `string frame_id`; ROS 2:
//! `builtin_interfaces/Time stamp`, `string frame_id`), then `orientation` (4 float64),
//! `orientation_covariance` (9), `angular_velocity` (3, rad/s), its covariance (9),
//! `linear_acceleration` (3, m/s²) and its covariance (9).
//! - ROS 1 (`rosbag` and MCAP `ros1` encoding): little-endian, packed; a time is `uint32 sec,
//!   uint32 nsec`; a string is a `uint32` length and its bytes.
//! - ROS 2 (MCAP `cdr` encoding): a 4-byte encapsulation header (`00 00` big-endian CDR, `00 01`
//!   little-endian CDR, then two option bytes), then OMG CDR (XCDR1): each primitive aligned to
//!   its size from the end of that header; a time is `int32 sec, uint32 nanosec`; a string is a
//!   `uint32` length that counts its terminating NUL, then the bytes.

use super::BinLogError;
use crate::io::choose::ColumnChoice;
use crate::io::log::Sensor;
use crate::io::log::{Format, LogChannel, LogGroup, Quantity, Unit, UnitSource};
use crate::io::options::{LoadOptions, TopicChoice};

/// The ROS 1 message type, and its definition's MD5 sum (`rosmsg md5 sensor_msgs/Imu`).
pub(crate) const ROS1_IMU: &str = "sensor_msgs/Imu";
pub(crate) const ROS1_IMU_MD5: &str = "6a62c6daae103f4ff57a132d6f95cec2";
/// The ROS 2 message type.
pub(crate) const ROS2_IMU: &str = "sensor_msgs/msg/Imu";

/// float64s after the header: orientation 4 + 9, angular velocity 3 + 9, acceleration 3 + 9.
const DOUBLES: usize = 37;
const W_AT: usize = 13;
const A_AT: usize = 25;

/// How a topic's messages are serialized.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Encoding {
    Ros1,
    Cdr,
}

/// What one message holds that is kept.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct ImuSample {
    pub(crate) stamp_ns: i64,
    pub(crate) w: [f64; 3],
    pub(crate) a: [f64; 3],
}

/// Why a message could not be decoded.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum DecodeError {
    Short { need: usize },
    Encapsulation(u16),
}

fn f64_at(b: &[u8], at: usize, le: bool) -> f64 {
    let w: [u8; 8] = b[at..at + 8].try_into().expect("8 bytes");
    if le {
        f64::from_le_bytes(w)
    } else {
        f64::from_be_bytes(w)
    }
}

fn u32_at(b: &[u8], at: usize, le: bool) -> Option<u32> {
    let w: [u8; 4] = b.get(at..at + 4)?.try_into().ok()?;
    Some(if le {
        u32::from_le_bytes(w)
    } else {
        u32::from_be_bytes(w)
    })
}

fn vectors(b: &[u8], at: usize, le: bool) -> ([f64; 3], [f64; 3]) {
    let v = |k: usize| core::array::from_fn(|i| f64_at(b, at + 8 * (k + i), le));
    (v(W_AT), v(A_AT))
}

/// Decodes a ROS 1 `sensor_msgs/Imu`.
pub(crate) fn decode_ros1(b: &[u8]) -> Result<ImuSample, DecodeError> {
    let short = |need| DecodeError::Short { need };
    let sec = u32_at(b, 4, true).ok_or(short(16))?;
    let nsec = u32_at(b, 8, true).ok_or(short(16))?;
    let len = u32_at(b, 12, true).ok_or(short(16))? as usize;
    let at = 16usize.saturating_add(len);
    let need = at.saturating_add(8 * DOUBLES);
    if b.len() < need {
        return Err(short(need));
    }
    let (w, a) = vectors(b, at, true);
    Ok(ImuSample {
        stamp_ns: i64::from(sec) * 1_000_000_000 + i64::from(nsec),
        w,
        a,
    })
}

/// Decodes a ROS 2 `sensor_msgs/msg/Imu` in CDR.
pub(crate) fn decode_cdr(b: &[u8]) -> Result<ImuSample, DecodeError> {
    let short = |need| DecodeError::Short { need };
    let head = b.get(..4).ok_or(short(16))?;
    let le = match u16::from_be_bytes([head[0], head[1]]) {
        0x0000 => false,
        0x0001 => true,
        other => return Err(DecodeError::Encapsulation(other)),
    };
    let body = &b[4..];
    let sec = u32_at(body, 0, le).ok_or(short(16))? as i32;
    let nsec = u32_at(body, 4, le).ok_or(short(16))?;
    let len = u32_at(body, 8, le).ok_or(short(16))? as usize;
    let at = 12usize.saturating_add(len).saturating_add(7) & !7;
    let need = at.saturating_add(8 * DOUBLES);
    if body.len() < need {
        return Err(short(need.saturating_add(4)));
    }
    let (w, a) = vectors(body, at, le);
    Ok(ImuSample {
        stamp_ns: i64::from(sec) * 1_000_000_000 + i64::from(nsec),
        w,
        a,
    })
}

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
        self.type_name == ROS1_IMU || self.type_name == ROS2_IMU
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
mod tests {
    use super::*;

    /// A message laid out by the module docs, field by field.
    fn ros1_message(frame: &str, sec: u32, nsec: u32, w: [f64; 3], a: [f64; 3]) -> Vec<u8> {
        let mut b = Vec::new();
        b.extend_from_slice(&7u32.to_le_bytes());
        b.extend_from_slice(&sec.to_le_bytes());
        b.extend_from_slice(&nsec.to_le_bytes());
        b.extend_from_slice(&(frame.len() as u32).to_le_bytes());
        b.extend_from_slice(frame.as_bytes());
        let mut doubles = [0.5f64; DOUBLES];
        doubles[W_AT..W_AT + 3].copy_from_slice(&w);
        doubles[A_AT..A_AT + 3].copy_from_slice(&a);
        for d in doubles {
            b.extend_from_slice(&d.to_le_bytes());
        }
        b
    }

    fn cdr_message(le: bool, frame: &str, sec: i32, nsec: u32, w: [f64; 3]) -> Vec<u8> {
        let put4 = |b: &mut Vec<u8>, v: u32| {
            b.extend_from_slice(&if le { v.to_le_bytes() } else { v.to_be_bytes() })
        };
        let mut b = vec![0, u8::from(le), 0, 0];
        put4(&mut b, sec as u32);
        put4(&mut b, nsec);
        put4(&mut b, frame.len() as u32 + 1);
        b.extend_from_slice(frame.as_bytes());
        b.push(0);
        while (b.len() - 4) % 8 != 0 {
            b.push(0xee);
        }
        let mut doubles = [0.25f64; DOUBLES];
        doubles[W_AT..W_AT + 3].copy_from_slice(&w);
        for d in doubles {
            b.extend_from_slice(&if le { d.to_le_bytes() } else { d.to_be_bytes() });
        }
        b
    }

    #[test]
    fn decodes_both_serializations() {
        let m = ros1_message("imu_link", 3, 5, [1.0, -2.0, 3.5], [0.1, 9.8, -0.2]);
        let s = decode_ros1(&m).unwrap();
        assert_eq!(s.stamp_ns, 3_000_000_005);
        assert_eq!((s.w, s.a), ([1.0, -2.0, 3.5], [0.1, 9.8, -0.2]));
        assert_eq!(
            decode_ros1(&m[..m.len() - 1]),
            Err(DecodeError::Short { need: m.len() })
        );
        // Frame ids of every length mod 8 move the doubles' alignment.
        for frame in ["", "a", "ab", "abc", "abcd", "abcde", "abcdef", "abcdefg"] {
            for le in [true, false] {
                let m = cdr_message(le, frame, -1, 999_999_999, [0.5, 1e-3, -7.0]);
                let s = decode_cdr(&m).unwrap();
                assert_eq!(s.stamp_ns, -1, "{frame} {le}");
                assert_eq!(s.w, [0.5, 1e-3, -7.0]);
                assert_eq!(s.a, [0.25; 3]);
                assert_eq!(
                    decode_cdr(&m[..m.len() - 1]),
                    Err(DecodeError::Short { need: m.len() })
                );
            }
        }
        let mut xcdr2 = cdr_message(true, "", 0, 0, [0.0; 3]);
        xcdr2[1] = 0x07;
        assert_eq!(decode_cdr(&xcdr2), Err(DecodeError::Encapsulation(7)));
        // A frame_id length near u32::MAX is a short message, not an overflow.
        let mut huge = ros1_message("", 0, 0, [0.0; 3], [0.0; 3]);
        huge[12..16].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(matches!(decode_ros1(&huge), Err(DecodeError::Short { .. })));
    }

    use crate::io::binlog::tests::opts;

    #[test]
    fn keeps_the_only_imu_topic_and_refuses_an_ambiguous_choice() {
        let m = |sec| ros1_message("", sec, 0, [1.0, 2.0, 3.0], [4.0, 5.0, 6.0]);
        let mut t = Topics::new(Format::RosBag, &opts(TopicChoice::Default));
        let s = t.add("/status", "std_msgs/String", Encoding::Ros1, None);
        let i = t.add("/imu", ROS1_IMU, Encoding::Ros1, None);
        assert_eq!(t.add("/imu", ROS1_IMU, Encoding::Ros1, None), i);
        assert!(!t.wants(s) && t.wants(i));
        t.message(s, b"ok").unwrap();
        t.message(i, &m(100)).unwrap();
        t.message(i, &m(101)).unwrap();
        let groups = t.finish().unwrap();
        assert_eq!(groups.len(), 1);
        assert_eq!(groups[0].stamps_s, Some(vec![0.0, 1.0]));
        let names: Vec<&str> = groups[0].channels.iter().map(|c| &c.name[..]).collect();
        assert_eq!(
            names,
            [
                "/imu:x",
                "/imu:y",
                "/imu:z",
                "/imu:linear_acceleration.x",
                "/imu:linear_acceleration.y",
                "/imu:linear_acceleration.z"
            ]
        );
        assert_eq!(groups[0].channels[2].values, [3.0, 3.0]);

        let mut t = Topics::new(Format::RosBag, &opts(TopicChoice::Default));
        let a = t.add("/a", ROS1_IMU, Encoding::Ros1, None);
        t.message(a, &m(1)).unwrap();
        let b = t.add("/b", ROS1_IMU, Encoding::Ros1, None);
        assert!(
            !t.wants(a) && !t.wants(b),
            "nothing is stored once ambiguous"
        );
        t.message(b, &m(1)).unwrap();
        t.message(b, &m(2)).unwrap();
        let e = t.finish().unwrap_err();
        assert_eq!(
            e.to_string(),
            "ROS bag: 2 IMU topics: /a (1 messages), /b (2 messages); choose one or more \
             (--topic NAME, or several separated by commas)"
        );
    }

    #[test]
    fn named_topics_share_one_time_origin_and_are_checked() {
        let m = |sec, nsec| ros1_message("", sec, nsec, [0.0; 3], [0.0; 3]);
        let choice = TopicChoice::Named(vec!["/b".into(), "/a".into()]);
        let mut t = Topics::new(Format::Mcap, &opts(choice));
        let a = t.add("/a", ROS1_IMU, Encoding::Ros1, None);
        let b = t.add("/b", ROS1_IMU, Encoding::Ros1, None);
        t.message(a, &m(10, 500_000_000)).unwrap();
        t.message(b, &m(10, 0)).unwrap();
        let g = t.finish().unwrap();
        assert_eq!(g[0].name, "/a");
        assert_eq!(g[1].stamps_s, Some(vec![-0.5]));

        let named = |n: &str| TopicChoice::Named(vec![n.into()]);
        let mut t = Topics::new(Format::Mcap, &opts(named("/s")));
        t.add("/s", "std_msgs/msg/String", Encoding::Cdr, None);
        t.add("/imu", ROS2_IMU, Encoding::Cdr, None);
        assert_eq!(
            t.finish().unwrap_err().to_string(),
            "MCAP: topic /s holds std_msgs/msg/String messages, not sensor_msgs/Imu; the IMU \
             topics are /imu"
        );
        let mut t = Topics::new(Format::Mcap, &opts(named("/x")));
        t.add("/imu", ROS2_IMU, Encoding::Cdr, None);
        assert_eq!(
            t.finish().unwrap_err().to_string(),
            "MCAP: there is no topic /x; the IMU topics are /imu"
        );
        let t = Topics::new(Format::Mcap, &opts(TopicChoice::Default));
        assert_eq!(
            t.finish().unwrap_err().to_string(),
            "MCAP: no IMU topic: the file has no topics; gyro data must be sensor_msgs/Imu messages"
        );
        let mut t = Topics::new(Format::Mcap, &opts(TopicChoice::Default));
        let why = "messages in 'json' encoding; sensor_msgs/msg/Imu is read in CDR".to_string();
        t.add("/imu", ROS2_IMU, Encoding::Cdr, Some(why));
        assert_eq!(
            t.finish().unwrap_err().to_string(),
            "MCAP: topic /imu: messages in 'json' encoding; sensor_msgs/msg/Imu is read in CDR"
        );
    }

    /// The values kept count toward the limit (the accelerometers only when asked for).
    #[test]
    fn stops_at_the_value_limit() {
        let with = LoadOptions {
            with_accelerometers: true,
            ..LoadOptions::new(None, 12)
        };
        for (o, fit) in [(LoadOptions::new(None, 12), 4), (with, 2)] {
            let mut t = Topics::new(Format::RosBag, &o);
            let i = t.add("/imu", ROS1_IMU, Encoding::Ros1, None);
            let m = ros1_message("", 0, 0, [0.0; 3], [0.0; 3]);
            for _ in 0..fit {
                t.message(i, &m).unwrap();
            }
            assert_eq!(
                t.message(i, &m),
                Err(BinLogError::TooLarge {
                    format: Format::RosBag,
                    limit: 12
                })
            );
        }
    }

    /// The accelerometers are stored only when asked for (sensor, alongside, --columns).
    #[test]
    fn keeps_the_accelerometers_only_when_asked() {
        let gyro = LoadOptions::new(None, 100);
        let asked = [
            LoadOptions {
                sensor: Sensor::Accelerometer,
                ..gyro.clone()
            },
            LoadOptions {
                with_accelerometers: true,
                ..gyro.clone()
            },
            LoadOptions {
                columns: "1,4".parse().unwrap(),
                ..gyro.clone()
            },
        ];
        for (o, kept) in [(gyro.clone(), false)]
            .into_iter()
            .chain(asked.into_iter().map(|o| (o, true)))
        {
            let mut t = Topics::new(Format::RosBag, &o);
            let i = t.add("/imu", ROS1_IMU, Encoding::Ros1, None);
            for k in 0..3 {
                let m = ros1_message("", k, 0, [1.0, 2.0, 3.0], [4.0, 5.0, 6.0]);
                t.message(i, &m).unwrap();
            }
            let groups = t.finish().unwrap();
            let lens: Vec<usize> = groups[0].channels.iter().map(|c| c.values.len()).collect();
            let a = if kept { 3 } else { 0 };
            assert_eq!(lens, [3, 3, 3, a, a, a], "kept {kept}");
            assert_eq!(groups[0].channels[0].values, [1.0; 3]);
            assert_eq!(groups[0].channels[5].values, vec![6.0; a]);
        }
    }
}
