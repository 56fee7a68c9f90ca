use gyroarray::analysis::run::{analyse, ModelChoice};
use gyroarray::model::config::{ArrayConfig, PerGyro};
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
            "passport",
            "virtual-kalibr"
        ]
    );
    for tool in Tool::ALL {
        let d = v.downloads.iter().find(|d| d.id == tool.name()).unwrap();
        assert_eq!(d.text, tools::file(p, tool));
        assert_eq!(d.file, tool.file_name());
    }
    // A row per term of the model, a row per tool field.
    let terms = v.terms.as_ref().unwrap();
    assert_eq!(terms.rows.len(), p.sensors[0].terms.len());
    let fields: usize = p.tools.iter().map(|t| t.fields.len()).sum();
    assert_eq!(v.tools.as_ref().unwrap().rows.len(), fields);
    // The record's curve, and no datasheet's.
    assert_eq!(v.charts.0.len(), 1);
    // The virtual gyro's file has the Kalman output's terms.
    let virt = v
        .downloads
        .iter()
        .find(|d| d.id == "virtual-kalibr")
        .unwrap();
    assert!(virt.text.contains("# gyro: virtual gyro"), "{}", virt.text);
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
