//! Tests of the shared step.

use super::*;
use crate::io::choose::{resolve, ColumnChoice};
use crate::io::log::{Format, LogGroup};
use crate::record::Gap;

fn channel(name: &str, unit: Unit, values: Vec<f64>) -> LogChannel {
    LogChannel {
        name: name.into(),
        quantity: Quantity::AngularRate,
        unit,
        unit_source: UnitSource::Header,
        values,
    }
}

fn group(name: &str, stamps: Option<Vec<f64>>, channels: Vec<LogChannel>) -> LogGroup {
    LogGroup {
        name: name.into(),
        stamps_s: stamps,
        stamps_origin_s: 0.0,
        stamps_from: Some("ns stamps".into()),
        channels,
    }
}

fn build(log: Log, opts: &LoadOptions) -> Result<Assembled, AssembleError> {
    let chosen = resolve(&log, &ColumnChoice::Default).unwrap();
    assemble(log, &chosen, opts, None, &|_, k| k + 2)
}

/// 100 Hz stamps with ±0.2 ms of jitter, without the samples in `drop`.
fn jittered(n: usize, drop: &[usize]) -> Vec<f64> {
    (0..n)
        .filter(|k| !drop.contains(k))
        .map(|k| 5.0 + k as f64 * 0.01 + 2e-4 * (k as f64 * 1.3).sin())
        .collect()
}

#[test]
fn jitter_is_accepted_gaps_are_kept_and_units_converted() {
    let stamps = jittered(1000, &[300, 301, 302, 800]);
    let n = stamps.len();
    let values: Vec<f64> = (0..n).map(|k| (k as f64 * 0.1).sin() * 0.01).collect();
    let log = Log {
        format: Format::Euroc,
        groups: vec![group(
            "imu0",
            Some(stamps.clone()),
            vec![channel("w_x", Unit::RadPerS, values.clone())],
        )],
    };
    let a = build(log, &LoadOptions::default()).unwrap();
    let r = &a.record;
    assert_eq!(
        r.gaps(),
        [
            Gap {
                at: 300,
                missing: 3
            },
            Gap {
                at: 797,
                missing: 1
            }
        ]
    );
    // The mean rate over the record, the missing samples counted.
    let want = (n - 1 + 4) as f64 / (stamps[n - 1] - stamps[0]);
    assert_eq!(r.sample_rate_hz(), want);
    assert!((want - 100.0).abs() < 1e-2, "{want}");
    assert_eq!(r.t0_s(), 5.0);
    for (got, v) in r.channels()[0].iter().zip(&values) {
        assert_eq!(*got, crate::units::rad_s_to_deg_s(*v));
    }
    let rep = &a.report;
    assert_eq!(rep.rate_from, "from ns stamps");
    assert_eq!(rep.gaps.len(), 2);
    assert_eq!((rep.gaps[0].missing, rep.gaps[0].line), (3, 302));
    assert!(
        (rep.gaps[0].at_s - 3.0).abs() < 1e-3,
        "{}",
        rep.gaps[0].at_s
    );
    let j = rep.jitter.unwrap();
    assert!(j.max_s > 1.5e-4 && j.max_s < 4.5e-4, "{}", j.max_s);
    assert!(j.off_by_1pct > 0);
    // The user's unit wins, and is reported as chosen.
    let log = Log {
        format: Format::Euroc,
        groups: vec![group(
            "imu0",
            Some(stamps),
            vec![channel("w_x", Unit::RadPerS, values.clone())],
        )],
    };
    let opts = LoadOptions {
        units: Some(Unit::MilliDegPerS),
        ..LoadOptions::default()
    };
    let a = build(log, &opts).unwrap();
    assert_eq!(a.record.channels()[0][1], values[1] * 1e-3);
    assert_eq!(a.report.channels[0].unit_source, UnitSource::User);
}

#[test]
fn stamps_that_do_not_increase_are_refused_or_dropped_on_request() {
    let stamps = vec![0.0, 0.1, 0.2, 0.15, 0.3, 0.3, 0.4];
    let log = || Log {
        format: Format::Csv,
        groups: vec![group(
            "file",
            Some(stamps.clone()),
            vec![channel("g", Unit::DegPerS, (0..7).map(f64::from).collect())],
        )],
    };
    match build(log(), &LoadOptions::default()).unwrap_err() {
        AssembleError::Time { sample, line, .. } => assert_eq!((sample, line), (3, 5)),
        e => panic!("{e}"),
    }
    let opts = LoadOptions {
        stamp_order: StampOrder::DropRows,
        ..LoadOptions::default()
    };
    let a = build(log(), &opts).unwrap();
    assert_eq!(a.record.channels()[0], vec![0.0, 1.0, 2.0, 4.0, 6.0]);
    assert_eq!(a.report.rows_dropped[0].lines, vec![5, 7]);
}

#[test]
fn groups_pair_only_when_their_stamps_agree_within_a_period() {
    let t: Vec<f64> = (0..200).map(|k| f64::from(k) * 0.01).collect();
    let shifted = |dt: f64, from: usize| -> Vec<f64> { t[from..].iter().map(|x| x + dt).collect() };
    let two = |b: Vec<f64>| Log {
        format: Format::Ulog,
        groups: vec![
            group(
                "a",
                Some(t.clone()),
                vec![channel("a:x", Unit::RadPerS, vec![0.0; 200])],
            ),
            group(
                "b",
                Some(b.clone()),
                vec![channel("b:x", Unit::RadPerS, vec![1.0; b.len()])],
            ),
        ],
    };
    // 3 ms apart and starting 5 samples later: paired over the time both cover.
    let a = build(two(shifted(0.003, 5)), &LoadOptions::default()).unwrap();
    assert_eq!(a.record.len(), 195);
    assert_eq!(a.record.names(), ["a:x", "b:x"]);
    assert!((a.record.t0_s() - 0.05).abs() < 1e-12);
    // Half a period apart at every sample … still one period or less.
    assert!(build(two(shifted(0.0049, 0)), &LoadOptions::default()).is_ok());
    // A different rate cannot pair (chosen by the user: the default leaves it out).
    let slow: Vec<f64> = (0..100).map(|k| f64::from(k) * 0.02).collect();
    let both: ColumnChoice = "a:x,b:x".parse().unwrap();
    let log = two(slow);
    let chosen = resolve(&log, &both).unwrap();
    let e = assemble(log, &chosen, &LoadOptions::default(), None, &|_, k| k).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("a and b cannot be put on one time grid: over the"),
        "{e}"
    );
    // As many samples, but gaps in different places: two periods apart in between.
    let drop = |skip: [usize; 2]| -> Vec<f64> {
        (0..200)
            .filter(|k| !skip.contains(k))
            .map(|k| t[k])
            .collect()
    };
    let mut log = two(drop([150, 151]));
    log.groups[0].stamps_s = Some(drop([100, 101]));
    log.groups[0].channels[0].values.truncate(198);
    let chosen = resolve(&log, &ColumnChoice::Default).unwrap();
    let e = assemble(log, &chosen, &LoadOptions::default(), None, &|_, k| k).unwrap_err();
    assert!(e.to_string().contains("more than one period"), "{e}");
}

#[test]
fn a_rate_is_needed_without_stamps_and_must_agree_with_them() {
    let log = |stamps: Option<Vec<f64>>| Log {
        format: Format::Csv,
        groups: vec![group(
            "file",
            stamps,
            vec![channel("g", Unit::DegPerS, vec![1.0, 2.0, 3.0])],
        )],
    };
    assert!(matches!(
        build(log(None), &LoadOptions::default()).unwrap_err(),
        AssembleError::Rate(RateError::Missing(_))
    ));
    let given = |r| LoadOptions {
        sample_rate_hz: Some(r),
        ..LoadOptions::default()
    };
    let a = build(log(None), &given(4.0)).unwrap();
    assert_eq!(a.record.sample_rate_hz(), 4.0);
    assert_eq!(a.report.rate_from, "as given (the file stores no time)");
    let stamps = Some(vec![0.0, 0.1, 0.2]);
    assert!(matches!(
        build(log(stamps.clone()), &given(20.0)).unwrap_err(),
        AssembleError::Rate(RateError::Disagrees { .. })
    ));
    assert_eq!(
        build(log(stamps), &given(10.05))
            .unwrap()
            .record
            .sample_rate_hz(),
        10.05
    );
    assert_eq!(
        build(log(None), &given(-1.0)).unwrap_err(),
        AssembleError::Rate(RateError::NotAllowed(-1.0))
    );
}
