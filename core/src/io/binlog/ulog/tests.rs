use super::*;
use crate::io::binlog::read;

fn msg(kind: u8, body: &[u8]) -> Vec<u8> {
    let mut m = (body.len() as u16).to_le_bytes().to_vec();
    m.push(kind);
    m.extend_from_slice(body);
    m
}

fn flags(incompat: [u8; 8], offsets: [u64; 3]) -> Vec<u8> {
    let mut b = vec![0u8; 8];
    b.extend_from_slice(&incompat);
    for o in offsets {
        b.extend_from_slice(&o.to_le_bytes());
    }
    msg(b'B', &b)
}

fn gyro_data(t_us: u64, x: f32) -> Vec<u8> {
    let mut b = 7u16.to_le_bytes().to_vec();
    b.extend_from_slice(&t_us.to_le_bytes());
    for v in [x, 0.5, -0.5] {
        b.extend_from_slice(&v.to_le_bytes());
    }
    msg(b'D', &b)
}

/// A log laid out by the specification: header, flag bits, the sensor_gyro format, one
/// subscription, then `data`.
fn log(flag_bits: Vec<u8>, data: &[Vec<u8>]) -> Vec<u8> {
    let mut f = b"ULog\x01\x12\x35\x01".to_vec();
    f.extend_from_slice(&0u64.to_le_bytes());
    f.extend(flag_bits);
    f.extend(msg(
        b'F',
        b"sensor_gyro:uint64_t timestamp;float x;float y;float z;uint8_t[4] _padding0;",
    ));
    let mut a = vec![2u8];
    a.extend_from_slice(&7u16.to_le_bytes());
    a.extend_from_slice(b"sensor_gyro");
    f.extend(msg(b'A', &a));
    for d in data {
        f.extend_from_slice(d);
    }
    f
}

fn opts() -> LoadOptions {
    LoadOptions::new(None, usize::MAX)
}

#[test]
fn appended_data_skips_the_message_cut_at_its_offset() {
    let plain = log(
        flags([0; 8], [0; 3]),
        &[gyro_data(1000, 1.0), gyro_data(2000, 2.0)],
    );
    let got = read(&plain, &opts()).unwrap();
    let g = &got.groups[0];
    assert_eq!(g.name, "sensor_gyro[2]");
    assert_eq!(g.stamps_s, Some(vec![0.001, 0.002]));
    assert_eq!(g.stamps_from.as_deref(), Some("µs timestamp"));
    assert_eq!(g.channels[0].name, "sensor_gyro[2]:x");
    assert_eq!(g.channels[0].values, [1.0, 2.0]);

    // The logger was cut 5 bytes into the second message, and appended data follows at
    // that offset: the cut message is skipped, the appended one read.
    let first = gyro_data(1000, 1.0);
    let cut = &gyro_data(2000, 2.0)[..5];
    let head = log(flags([0; 8], [0; 3]), std::slice::from_ref(&first)).len();
    let offset = (head + cut.len()) as u64;
    let appended = log(
        flags([1, 0, 0, 0, 0, 0, 0, 0], [offset, 0, 0]),
        &[first, cut.to_vec(), gyro_data(3000, 3.0)],
    );
    let got = read(&appended, &opts()).unwrap();
    assert_eq!(got.groups[0].channels[0].values, [1.0, 3.0]);
    assert_eq!(got.groups[0].stamps_s, Some(vec![0.001, 0.003]));
    // Without the flag the cut message is read as a message, and the log is corrupt.
    let unflagged = log(
        flags([0; 8], [offset, 0, 0]),
        &[gyro_data(1000, 1.0), cut.to_vec(), gyro_data(3000, 3.0)],
    );
    assert!(read(&unflagged, &opts()).is_err());
}

#[test]
fn refuses_unknown_incompatible_flags_and_data_without_a_subscription() {
    let e = read(&log(flags([2, 0, 0, 0, 0, 0, 0, 0], [0; 3]), &[]), &opts()).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("ULog: the 'B' message at byte 16: incompatible flags"),
        "{e}"
    );
    let mut stray = 9u16.to_le_bytes().to_vec();
    stray.extend_from_slice(&[0; 20]);
    let e = read(&log(flags([0; 8], [0; 3]), &[msg(b'D', &stray)]), &opts()).unwrap_err();
    assert!(e
        .to_string()
        .ends_with("data for msg_id 9, which no 'A' message subscribed"));
    // Fields shorter than the format without its padding.
    let short = &gyro_data(1, 1.0)[..3 + 2 + 8 + 8];
    let mut m = short.to_vec();
    m[..2].copy_from_slice(&18u16.to_le_bytes());
    let e = read(&log(flags([0; 8], [0; 3]), &[m]), &opts()).unwrap_err();
    assert!(
        e.to_string()
            .ends_with("sensor_gyro[2] holds 16 bytes of fields; its format takes 20 to 24"),
        "{e}"
    );
}
