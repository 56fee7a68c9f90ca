use super::*;
use crate::io::log::{Format, LogChannel, LogGroup, Unit, UnitSource};

fn log(groups: &[(&str, &[(&str, Quantity)])]) -> Log {
    Log {
        format: Format::Csv,
        groups: groups
            .iter()
            .map(|(g, chans)| LogGroup {
                name: g.to_string(),
                stamps_s: None,
                stamps_origin_s: 0.0,
                stamps_from: None,
                channels: chans
                    .iter()
                    .map(|&(n, quantity)| LogChannel {
                        name: n.into(),
                        quantity,
                        unit: Unit::DegPerS,
                        unit_source: UnitSource::Assumed,
                        values: Vec::new(),
                    })
                    .collect(),
            })
            .collect(),
    }
}

fn names(l: &Log, refs: &[ChannelRef]) -> Vec<String> {
    refs.iter()
        .map(|r| l.groups[r.group].channels[r.channel].name.clone())
        .collect()
}

const G: Quantity = Quantity::AngularRate;
const A: Quantity = Quantity::Acceleration;

#[test]
fn accelerometers_are_chosen_by_the_same_rule_and_only_accelerometers() {
    let euroc = log(&[(
        "imu0",
        &[
            ("w_RS_S_x", G),
            ("w_RS_S_y", G),
            ("a_RS_S_x", A),
            ("a_RS_S_y", A),
        ],
    )]);
    let acc = Sensor::Accelerometer;
    let d = resolve_for(&euroc, &ColumnChoice::Default, acc).unwrap();
    assert_eq!(names(&euroc, &d), ["a_RS_S_x", "a_RS_S_y"]);
    let pick = |s: &str| resolve_for(&euroc, &s.parse().unwrap(), acc);
    assert_eq!(names(&euroc, &pick("a_RS_S_y").unwrap()), ["a_RS_S_y"]);
    assert_eq!(names(&euroc, &pick("4").unwrap()), ["a_RS_S_y"]);
    assert_eq!(
        pick("w_RS_S_x").unwrap_err().to_string(),
        "accel columns: 'w_RS_S_x' is an angular rate, not an acceleration; choose accelerometer channels"
    );
    // The gyro choice is unchanged by the accelerometers beside it.
    assert_eq!(
        resolve(&euroc, &"a_RS_S_x".parse().unwrap()).unwrap_err(),
        ChooseError::NotARate {
            name: "a_RS_S_x".into(),
            what: "an acceleration"
        }
    );
    let gyros = log(&[("csv", &[("gyro_1", G)])]);
    assert_eq!(
        resolve_for(&gyros, &ColumnChoice::Default, acc)
            .unwrap_err()
            .to_string(),
        "the file has no accelerometer channel (the channels are 1 gyro_1); choose the accelerometer columns by name or number"
    );
}

#[test]
fn the_default_is_one_imus_gyros_or_the_first_axis_of_several() {
    let euroc = log(&[(
        "imu0",
        &[
            ("w_RS_S_x", G),
            ("w_RS_S_y", G),
            ("w_RS_S_z", G),
            ("a_RS_S_x", A),
            ("a_RS_S_y", A),
            ("a_RS_S_z", A),
        ],
    )]);
    let d = resolve(&euroc, &ColumnChoice::Default).unwrap();
    assert_eq!(names(&euroc, &d), ["w_RS_S_x", "w_RS_S_y", "w_RS_S_z"]);
    let units = log(&[(
        "csv",
        &[
            ("dot1_wx", G),
            ("dot1_wy", G),
            ("dot1_wz", G),
            ("dot2_wx", G),
            ("dot2_wy", G),
            ("dot2_wz", G),
        ],
    )]);
    let d = resolve(&units, &ColumnChoice::Default).unwrap();
    assert_eq!(names(&units, &d), ["dot1_wx", "dot2_wx"]);
    let ulog = log(&[
        (
            "sensor_gyro[0]",
            &[("sensor_gyro[0]:x", G), ("sensor_gyro[0]:y", G)],
        ),
        (
            "sensor_gyro[1]",
            &[("sensor_gyro[1]:x", G), ("sensor_gyro[1]:y", G)],
        ),
    ]);
    let d = resolve(&ulog, &ColumnChoice::Default).unwrap();
    assert_eq!(names(&ulog, &d), ["sensor_gyro[0]:x", "sensor_gyro[1]:x"]);
    let plain = log(&[(
        "csv",
        &[("gyro_1", G), ("gyro_2", G), ("temp", Quantity::Other)],
    )]);
    let d = resolve(&plain, &ColumnChoice::Default).unwrap();
    assert_eq!(names(&plain, &d), ["gyro_1", "gyro_2"]);
    let none = log(&[("csv", &[("acc_x", A)])]);
    assert!(matches!(
        resolve(&none, &ColumnChoice::Default),
        Err(ChooseError::NoGyro { .. })
    ));
}

#[test]
fn listed_channels_by_name_or_number_and_their_errors() {
    let l = log(&[("csv", &[("gx", G), ("gy", G), ("ax", A), ("3", G)])]);
    let pick = |s: &str| resolve(&l, &s.parse().unwrap()).map(|r| names(&l, &r));
    assert_eq!(pick("gy,1").unwrap(), ["gy", "gx"]);
    // A name wins over a number: channel "3" is the fourth.
    assert_eq!(pick("3").unwrap(), ["3"]);
    assert_eq!(
        pick("gz").unwrap_err().to_string(),
        "columns: no channel is named 'gz'; the channels are 1 gx, 2 gy, 3 ax, 4 3"
    );
    assert!(matches!(
        pick("9"),
        Err(ChooseError::NoSuchNumber { number: 9, .. })
    ));
    assert_eq!(
        pick("ax").unwrap_err().to_string(),
        "columns: 'ax' is an acceleration, not an angular rate; choose gyro channels"
    );
    assert!(matches!(pick("gx,1"), Err(ChooseError::Twice { .. })));
    assert!("a,,b".parse::<ColumnChoice>().is_err());
    assert!("0".parse::<ColumnChoice>().is_err());
    assert_eq!(" ".parse::<ColumnChoice>().unwrap(), ColumnChoice::Default);
}

/// A ULog's sensor_combined (many samples) beside sensor_gyro instances logged rarely:
/// the default takes sensor_combined's x only and the note names the others.
#[test]
fn the_default_leaves_out_groups_of_another_length() {
    let mut l = log(&[
        (
            "sensor_combined",
            &[
                ("sensor_combined:gyro_rad[0]", Quantity::AngularRate),
                ("sensor_combined:gyro_rad[1]", Quantity::AngularRate),
            ],
        ),
        (
            "sensor_gyro[0]",
            &[("sensor_gyro[0]:x", Quantity::AngularRate)],
        ),
        (
            "sensor_gyro[1]",
            &[("sensor_gyro[1]:x", Quantity::AngularRate)],
        ),
    ]);
    // 100 Hz over 10 s against 6 samples over the same 10 s.
    for (g, n) in [(0, 1000), (1, 6), (2, 6)] {
        l.groups[g].stamps_s = Some((0..n).map(|k| k as f64 * 10.0 / (n - 1) as f64).collect());
        for c in &mut l.groups[g].channels {
            c.values = vec![0.0; n];
        }
    }
    let chosen = resolve(&l, &ColumnChoice::Default).unwrap();
    assert_eq!(names(&l, &chosen), ["sensor_combined:gyro_rad[0]"]);
    let note = default_note(&l, &chosen).unwrap();
    assert!(
        note.contains("sensor_gyro[0] (6 samples), sensor_gyro[1] (6 samples)")
            && note.contains("sensor_combined (1000 samples)"),
        "{note}"
    );
    // Groups at one rate stay together, with no note.
    l.groups[0].stamps_s = l.groups[1].stamps_s.clone();
    for c in &mut l.groups[0].channels {
        c.values = vec![0.0; 6];
    }
    let chosen = resolve(&l, &ColumnChoice::Default).unwrap();
    assert_eq!(chosen.len(), 3);
    assert!(default_note(&l, &chosen).is_none());
}
