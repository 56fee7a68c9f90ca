use gyroarray::analysis::run::{analyse, ModelChoice};
use gyroarray::model::config::{ArrayConfig, PerGyro};
use gyroarray::record::Record;
use gyroarray::sim::simulate;

use super::*;
use crate::charts::{xy::XyChart, ChartSpec};

fn source() -> PassportSource {
    let mut c: ArrayConfig = gyroarray::model::presets::table1(-0.1);
    c.gyros = 3;
    c.duration_s = 1200.0;
    c.arw_deg_rt_h = PerGyro::Shared(0.5);
    let model = c.validate().unwrap();
    let rec = simulate(&model);
    let run = analyse(&rec, ModelChoice::Simulated(&model)).unwrap();
    of_run(&run, "the simulated run")
}

const SHEET: &str = r#"{"name": "ADIS16448", "rate_hz": 200,
    "gyro": {"angle_random_walk": "0.66 °/√h", "in_run_bias_stability": "14.5 °/h"}}"#;

#[test]
fn the_runs_passport_has_every_tools_file_and_the_cores_text() {
    let s = source();
    let v = passport_view(&s, &ViewOptions::default());
    assert_eq!(v.shown, Shown::Record);
    assert!(v.errors.is_empty(), "{:?}", v.errors);
    let p = v.passport.as_ref().unwrap();
    let ids: Vec<&str> = v.downloads.iter().map(|d| d.id.as_str()).collect();
    assert_eq!(
        ids,
        [
            "kalibr",
            "vins",
            "matlab",
            "gnss-ins-sim",
            "ros-cov",
            "passport"
        ]
    );
    let first = &s.outputs.as_ref().unwrap().gyros[0].id;
    for tool in Tool::ALL {
        let d = v.downloads.iter().find(|d| d.id == tool.name()).unwrap();
        assert_eq!(d.text, tools::file(p, tool));
        assert_eq!(d.file, tool.file_name_of(first));
    }
    // A row per term of the model, a row per tool field.
    let terms = v.terms.as_ref().unwrap();
    assert_eq!(terms.rows.len(), p.sensors[0].terms.len());
    let fields: usize = p.tools.iter().map(|t| t.fields.len()).sum();
    assert_eq!(v.tools.as_ref().unwrap().rows.len(), fields);
    // The record's curve, and no datasheet's.
    assert_eq!(v.charts.0.len(), 1);
}

/// The gyro chart's record curve of `v`.
fn record_curve_of(v: &PassportView) -> Curve {
    let ChartSpec::Xy(XyChart { panels, .. }) = &v.charts.0[0].1 else {
        panic!("an Allan chart")
    };
    panels[0].curves[0].clone()
}

#[test]
fn each_gyro_output_has_its_own_files_terms_and_curve() {
    let s = source();
    let outputs = s.outputs.as_ref().unwrap();
    let default = passport_view(&s, &ViewOptions::default());
    // Every channel, then the array's outputs, the Kalman virtual gyro among them.
    let labels: Vec<&str> = outputs.gyros.iter().map(|g| g.label.as_str()).collect();
    assert_eq!(default.gyros, labels);
    assert_eq!(&labels[..3], ["gyro_1", "gyro_2", "gyro_3"]);
    assert!(
        labels[3..]
            .iter()
            .any(|l| l.contains("Kalman virtual gyro")),
        "{labels:?}"
    );
    let mut names = std::collections::BTreeSet::new();
    for (k, g) in outputs.gyros.iter().enumerate() {
        let opts = ViewOptions {
            gyro: k,
            ..ViewOptions::default()
        };
        let v = passport_view(&s, &opts);
        assert_eq!(v.gyro, k);
        let p = v.passport.as_ref().unwrap();
        let want = Passport::new(&outputs.model(k), &PassportOptions::default()).unwrap();
        assert_eq!(p, &want, "{}", g.id);
        let j = serde_json::to_value(p).unwrap();
        assert_eq!(j["sensors"][0]["channel"], g.model.channel.as_str());
        for d in &v.downloads {
            assert!(names.insert(d.file.clone()), "{} twice", d.file);
        }
        let kalibr = &v.downloads[0].text;
        assert_eq!(kalibr, &tools::file(&want, Tool::Kalibr));
        if k > 0 {
            assert_ne!(kalibr, &default.downloads[0].text, "{}", g.id);
        }
        // The chart's record curve is this output's.
        let curve = record_curve_of(&v);
        assert!(curve.label.starts_with(&g.model.channel), "{}", curve.label);
    }
    // The datasheet's files have names of their own too.
    let sheet = ViewOptions {
        show: Shown::Datasheet,
        datasheet: Some(SHEET.into()),
        ..ViewOptions::default()
    };
    for d in passport_view(&s, &sheet).downloads {
        assert!(names.insert(d.file.clone()), "{} twice", d.file);
    }
    // A choice beyond the list (a new record with fewer outputs) shows the first.
    let beyond = ViewOptions {
        gyro: outputs.gyros.len(),
        ..ViewOptions::default()
    };
    assert_eq!(passport_view(&s, &beyond).passport, default.passport);
}

#[test]
fn a_logs_accelerometer_follows_the_gyro_chosen() {
    let s = source();
    let sim = s.outputs.unwrap();
    // The simulated record as a log of three axes, and its channels as accelerometers.
    let mut c: ArrayConfig = gyroarray::model::presets::table1(-0.1);
    c.gyros = 3;
    c.duration_s = 1200.0;
    let rec = simulate(&c.validate().unwrap());
    let names = |p: &str| ["x", "y", "z"].map(|a| format!("{p}_{a}")).to_vec();
    let gyros = Record::new(rec.sample_rate_hz(), names("w"), rec.channels().to_vec()).unwrap();
    let accels = Record::new(rec.sample_rate_hz(), names("a"), rec.channels().to_vec()).unwrap();
    let run = analyse(
        &gyros,
        ModelChoice::Identify {
            sqrt_q_omega_deg_h_rt_s: 11_500.0,
            typed_rrw_deg_h_rt_h: None,
        },
    )
    .unwrap();
    let accel = log_accel(Ok(Some(accels)), &gyros);
    let src = of_log("imu.csv", accel, &run);
    let outputs = src.outputs.as_ref().unwrap();
    assert_eq!(outputs.accels.len(), 3);
    assert!(sim.gyros.len() > 3 && outputs.gyros.len() > 3);
    for (k, g) in outputs.gyros.iter().enumerate() {
        let v = passport_view(
            &src,
            &ViewOptions {
                gyro: k,
                ..ViewOptions::default()
            },
        );
        let p = v.passport.unwrap();
        let axis = g.axis_of.replace("w_", "a_");
        let j = serde_json::to_value(&p).unwrap();
        assert_eq!(j["sensors"][1]["channel"], axis.as_str(), "{}", g.id);
        let ChartSpec::Xy(XyChart { panels, .. }) = &v.charts.0[1].1 else {
            panic!("an Allan chart")
        };
        assert!(panels[0].curves[0].label.starts_with(&axis), "{}", g.id);
    }
}

#[test]
fn a_datasheet_gives_its_passport_and_its_curve_over_the_records() {
    let s = source();
    let opts = ViewOptions {
        show: Shown::Datasheet,
        datasheet: Some(SHEET.into()),
        ..ViewOptions::default()
    };
    let v = passport_view(&s, &opts);
    assert_eq!(v.shown, Shown::Datasheet);
    let p = v.passport.unwrap();
    assert_eq!(p.rate_hz, Some(200.0));
    assert!(p.origin.contains("ADIS16448"));
    let ChartSpec::Xy(XyChart { panels, .. }) = &v.charts.0[0].1 else {
        panic!("an Allan chart")
    };
    let curves = &panels[0].curves;
    assert_eq!(curves.len(), 2);
    let sheet = &curves[1];
    assert_eq!(sheet.label, "datasheet (ADIS16448)");
    assert_eq!(sheet.x, curves[0].x);
    // √(N²/τ + (0.664·B)²) in °/h: N = 0.66 °/√h = 39.6 °/h·√s, the floor 14.5 °/h.
    for (t, a) in sheet.xs().iter().zip(&sheet.y) {
        let want = (39.6f64 * 39.6 / t + 14.5 * 14.5).sqrt();
        assert!((a / want - 1.0).abs() < 1e-12, "τ {t}: {a} vs {want}");
    }
}

#[test]
fn bad_input_names_its_field_and_keeps_the_records_passport() {
    let s = source();
    let plain = passport_view(&s, &ViewOptions::default());
    let bad = SHEET.replace("0.66 °/√h", "0.66 °/h");
    let v = passport_view(
        &s,
        &ViewOptions {
            show: Shown::Datasheet,
            datasheet: Some(bad),
            ..ViewOptions::default()
        },
    );
    assert_eq!(v.shown, Shown::Record);
    assert_eq!(v.passport, plain.passport);
    assert_eq!(v.errors.len(), 1);
    assert_eq!(v.errors[0].field, "gyro.angle_random_walk");
    assert!(v.errors[0].message.contains("give one of °/√h"));
    let v = passport_view(
        &s,
        &ViewOptions {
            rate_hz: Some(-5.0),
            ..ViewOptions::default()
        },
    );
    assert_eq!(v.errors[0].field, "rate");
    assert!(v.passport.is_none() && v.downloads.is_empty());
    let v = passport_view(
        &s,
        &ViewOptions {
            show: Shown::Datasheet,
            ..ViewOptions::default()
        },
    );
    assert_eq!(v.errors[0].field, "datasheet");
    assert_eq!(v.passport, plain.passport);
}

#[test]
fn the_source_survives_its_json() {
    // The page sends the source back as JSON: the model must come back to the bit.
    let s = source();
    let back: PassportSource = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(back, s);
}
