use super::message::*;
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
        format!(
            "ROS bag: 2 IMU topics: /a (1 messages), /b (2 messages); choose one or more ({})",
            crate::format::Action::ChooseTopics
        )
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
