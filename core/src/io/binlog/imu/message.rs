//! `sensor_msgs/Imu` in both ROS serializations, decoded to the samples the log keeps.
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

/// The ROS 1 message type, and its definition's MD5 sum (`rosmsg md5 sensor_msgs/Imu`).
pub(crate) const ROS1_IMU: &str = "sensor_msgs/Imu";
pub(crate) const ROS1_IMU_MD5: &str = "6a62c6daae103f4ff57a132d6f95cec2";
/// The ROS 2 message type.
pub(crate) const ROS2_IMU: &str = "sensor_msgs/msg/Imu";

/// Whether `type_name` is the IMU message of ROS 1 or ROS 2.
pub(crate) fn is_imu_type(type_name: &str) -> bool {
    type_name == ROS1_IMU || type_name == ROS2_IMU
}

/// float64s after the header: orientation 4 + 9, angular velocity 3 + 9, acceleration 3 + 9.
pub(super) const DOUBLES: usize = 37;
pub(super) const W_AT: usize = 13;
pub(super) const A_AT: usize = 25;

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
