//! Why a binary log was refused: each message names the format, the part of the file (a byte
//! offset, a chunk, a topic, a message) and what is allowed.

use crate::format::Action;
use crate::io::log::Format;

/// Why a binary log was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum BinLogError {
    /// None of MCAP, `.db3`, ROS bag or ULog.
    #[error(
        "the file is not an MCAP file, a rosbag2 .db3, a ROS bag or a ULog (none of their magic bytes)"
    )]
    NotBinary,
    /// The file ends inside a record, a chunk or a message.
    #[error("{}: the file ends at byte {offset}, {part}: it is truncated", .format.short())]
    Truncated {
        /// The format.
        format: Format,
        /// The file's length.
        offset: u64,
        /// What it ends inside ("inside the record that starts at byte 4096").
        part: String,
    },
    /// A structure of the format is malformed.
    #[error("{}: {at}: {what}", .format.short())]
    Corrupt {
        /// The format.
        format: Format,
        /// Where ("the record at byte 4096", "chunk 3", "the flag bits").
        at: String,
        /// What is wrong, and what is allowed.
        what: String,
    },
    /// A chunk compressed in a way this build does not decode.
    #[error(
        "{}: {at} is compressed with '{compression}', which this build cannot decode; it reads {allowed}",
        .format.short()
    )]
    Compression {
        /// The format.
        format: Format,
        /// Which chunk.
        at: String,
        /// The chunk's compression string.
        compression: String,
        /// What is read ("zstd, lz4 and uncompressed chunks").
        allowed: &'static str,
    },
    /// A ROS file with no `sensor_msgs/Imu` topic.
    #[error(
        "{}: no IMU topic: {}; gyro data must be sensor_msgs/Imu messages",
        .format.short(),
        topic_list(.topics)
    )]
    NoImuTopic {
        /// The format.
        format: Format,
        /// Every topic and its message type.
        topics: Vec<(String, String)>,
    },
    /// A chosen topic whose messages are not `sensor_msgs/Imu`.
    #[error(
        "{}: topic {topic} holds {type_name} messages, not sensor_msgs/Imu; {}",
        .format.short(),
        imu_list(.imu_topics)
    )]
    NotImu {
        /// The format.
        format: Format,
        /// The topic chosen.
        topic: String,
        /// Its message type.
        type_name: String,
        /// The IMU topics there are.
        imu_topics: Vec<String>,
    },
    /// A chosen topic that is not in the file.
    #[error("{}: there is no topic {topic}; {}", .format.short(), imu_list(.imu_topics))]
    NoSuchTopic {
        /// The format.
        format: Format,
        /// The topic chosen.
        topic: String,
        /// The IMU topics (ROS) or gyro and accelerometer groups (ULog) there are.
        imu_topics: Vec<String>,
    },
    /// Several IMU topics and none chosen.
    #[error(
        "{}: {} IMU topics: {}; choose one or more ({})",
        .format.short(),
        .topics.len(),
        .topics.iter().map(|(t, n)| format!("{t} ({n} messages)")).collect::<Vec<_>>().join(", "),
        crate::format::Action::ChooseTopics
    )]
    SeveralTopics {
        /// The format.
        format: Format,
        /// Each IMU topic and its message count.
        topics: Vec<(String, u64)>,
    },
    /// An IMU topic in an encoding this reader does not decode.
    #[error("{}: topic {topic}: {what}", .format.short())]
    Encoding {
        /// The format.
        format: Format,
        /// The topic.
        topic: String,
        /// The encoding found and the ones read.
        what: String,
    },
    /// An IMU message too short for its definition.
    #[error(
        "{}: message {index} on {topic} has {len} bytes; a sensor_msgs/Imu with its frame_id needs {need}",
        .format.short()
    )]
    ShortMessage {
        /// The format.
        format: Format,
        /// The topic.
        topic: String,
        /// 1-based message number on the topic.
        index: u64,
        /// Its length.
        len: usize,
        /// The length its definition needs.
        need: usize,
    },
    /// A ULog with no gyro messages.
    #[error(
        "ULog: no gyro data: the log has no sensor_combined or sensor_gyro messages; {}",
        if .logged.is_empty() { "it logs no messages at all".to_string() } else { format!("it logs {}", .logged.join(", ")) }
    )]
    NoGyro {
        /// The messages it logs.
        logged: Vec<String>,
    },
    /// More values than the limit.
    #[error(
        "{}: more than {limit} values (gyro and accelerometer samples of the topics read); read fewer topics, {}",
        .format.short(),
        Action::Shorten
    )]
    TooLarge {
        /// The format.
        format: Format,
        /// The limit.
        limit: usize,
    },
}

/// Why [`super::read_from`] failed: the file or its reader.
pub type ReadFromError = crate::io::ReadFromError<BinLogError>;

impl From<BinLogError> for ReadFromError {
    fn from(e: BinLogError) -> Self {
        ReadFromError::File(e)
    }
}

fn topic_list(topics: &[(String, String)]) -> String {
    if topics.is_empty() {
        return "the file has no topics".into();
    }
    let list: Vec<String> = topics
        .iter()
        .map(|(t, ty)| {
            if ty.is_empty() {
                format!("{t} (no message type)")
            } else {
                format!("{t} ({ty})")
            }
        })
        .collect();
    format!("the file has {}", list.join(", "))
}

fn imu_list(topics: &[String]) -> String {
    if topics.is_empty() {
        "the file has no IMU topic".into()
    } else {
        format!("the IMU topics are {}", topics.join(", "))
    }
}
