use super::*;

fn names(n: usize) -> Vec<String> {
    default_names(n)
}

#[test]
fn every_check_names_what_is_wrong() {
    let ok = || vec![vec![1.0, 2.0, 3.0], vec![0.0, 0.0, 1.0]];
    let e = |r: Result<Record, RecordError>| r.unwrap_err();
    assert_eq!(
        e(Record::new(0.0, names(2), ok())),
        RecordError::InvalidRate { rate_hz: 0.0 }
    );
    assert!(matches!(
        e(Record::new(f64::NAN, names(2), ok())),
        RecordError::InvalidRate { .. }
    ));
    assert_eq!(e(Record::new(1.0, vec![], vec![])), RecordError::NoChannels);
    assert_eq!(
        e(Record::new(1.0, names(1), ok())),
        RecordError::NameCount {
            names: 1,
            channels: 2
        }
    );
    let short = vec![vec![1.0, 2.0, 3.0], vec![0.0, 1.0]];
    assert_eq!(
        e(Record::new(1.0, names(2), short)).to_string(),
        "gyro_2 has 2 samples but gyro_1 has 3; every channel needs one sample per time"
    );
    assert_eq!(
        e(Record::new(1.0, names(1), vec![vec![1.0]])),
        RecordError::TooFewSamples { len: 1 }
    );
    for bad in [f64::NAN, f64::INFINITY, -2e100] {
        let r = Record::new(
            1.0,
            names(2),
            vec![vec![1.0, 2.0, 3.0], vec![0.0, bad, 1.0]],
        );
        match e(r) {
            RecordError::NonFinite { name, index, value } => {
                assert_eq!((name.as_str(), index), ("gyro_2", 1));
                assert!(value.is_nan() || value == bad);
            }
            other => panic!("{other:?}"),
        }
    }
    // The bound itself is allowed.
    assert!(Record::new(1.0, names(1), vec![vec![MAX_ABS_RATE, -MAX_ABS_RATE]]).is_ok());
    let dup = vec!["x".to_string(), "y".into(), "x".into()];
    assert_eq!(
        e(Record::new(1.0, dup, vec![vec![0.0, 1.0]; 3])),
        RecordError::DuplicateName {
            name: "x".into(),
            first: 1,
            second: 3
        }
    );
}

/// The kept max |y| against a plain maximum: lengths ending mid-lane, the largest negative.
#[test]
fn records_keep_each_channels_largest_magnitude() {
    for n in [2usize, 3, 4, 5, 7, 8, 9, 1001] {
        let y: Vec<f64> = (0..n)
            .map(|k| (k as f64 * 0.37).sin() * 1e3 - 0.5 * (k % 3) as f64)
            .collect();
        let mut z = y.clone();
        z[n - 1] = -2e3;
        let rec = Record::new(4.0, names(2), vec![y.clone(), z.clone()]).unwrap();
        for (i, c) in [y, z].iter().enumerate() {
            let plain = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            assert_eq!(rec.peak_abs(i), plain, "n {n}, channel {i}");
        }
    }
}

#[test]
fn series_keep_the_mean_in_the_allan_order() {
    let y: Vec<f64> = (0..1001)
        .map(|k| (f64::from(k) * 0.37).sin() * 1e3 + 0.1)
        .collect();
    let rec = Record::new(4.0, names(1), vec![y.clone()]).unwrap();
    let s = rec.channel(0);
    assert_eq!(s.mean(), sum::sum_and_peak(&y).0 / y.len() as f64);
    assert_eq!(s, Series::at_rate("y", &y, 4.0).unwrap());
    assert_eq!(s, Series::new("y", &y, 0.25).unwrap());
    assert_eq!((s.len(), s.rate_hz()), (1001, 4.0));
    let owned: Vec<_> = rec.into_series().collect();
    assert_eq!(
        owned[0].1.as_series(),
        Series::at_rate("y", &y, 4.0).unwrap()
    );
    assert!(matches!(
        Series::new("y", &y, 0.0),
        Err(RecordError::InvalidPeriod { .. })
    ));
    assert_eq!(Series::new("y", &[], 1.0).unwrap().mean(), 0.0);
}

#[test]
fn gaps_split_the_record_into_stretches_and_keep_time() {
    let r = Record::new(10.0, names(1), vec![(0..10).map(f64::from).collect()]).unwrap();
    assert_eq!(r.stretches().collect::<Vec<_>>(), vec![0..10]);
    let g = r
        .clone()
        .with_gaps(vec![Gap { at: 3, missing: 2 }, Gap { at: 7, missing: 1 }])
        .unwrap();
    assert_eq!(g.stretches().collect::<Vec<_>>(), [0..3, 3..7, 7..10]);
    assert_eq!(
        g.channel(0).stretches().collect::<Vec<_>>(),
        [0..3, 3..7, 7..10]
    );
    assert_eq!((g.time_s(2), g.time_s(3), g.time_s(9)), (0.2, 0.5, 1.2));
    assert!((g.duration_s() - 1.3).abs() < 1e-12);
    for bad in [
        vec![Gap { at: 0, missing: 1 }],
        vec![Gap { at: 10, missing: 1 }],
        vec![Gap { at: 3, missing: 0 }],
        vec![Gap { at: 5, missing: 1 }, Gap { at: 5, missing: 1 }],
    ] {
        assert!(matches!(
            r.clone().with_gaps(bad),
            Err(RecordError::BadGap { .. })
        ));
    }
}

#[test]
fn true_rate_is_checked_too() {
    let rec = || Record::new(1.0, names(1), vec![vec![0.0, 1.0]]).unwrap();
    assert!(rec().with_true_rate(vec![0.0]).is_err());
    assert!(rec().with_true_rate(vec![0.0, f64::NAN]).is_err());
    assert_eq!(
        rec().with_true_rate(vec![0.5, 0.5]).unwrap().true_rate(),
        Some(&[0.5, 0.5][..])
    );
}
