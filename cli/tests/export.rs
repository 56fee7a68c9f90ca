//! `gyroarray export`: a simulated static IMU written as a EuRoC CSV gives back its gyro
//! and accelerometer terms within their standard errors, the Kalibr file reads in PyYAML
//! with the passport's numbers, and datasheets and configs give the same fields.

use std::io::Write;
use std::process::{Command, Output, Stdio};

use serde_json::Value;

mod common;
use common::{gyroarray, temp};

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

/// SplitMix64 and Box–Muller: normal draws for the simulated log.
struct Normal(u64);

impl Normal {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn draw(&mut self) -> f64 {
        let (u, v) = (1.0 - self.uniform(), self.uniform());
        (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
    }
}

const FS: f64 = 100.0;
const SAMPLES: usize = 1 << 16;
/// Gyro: N rad/s/√Hz, K rad/s²/√Hz. Accelerometer: N m/s²/√Hz, K m/s³/√Hz.
const GYRO: (f64, f64) = (2e-4, 6e-5);
const ACCEL: (f64, f64) = (2e-3, 6e-4);

/// A static IMU as a EuRoC `imu0/data.csv`: each axis white noise of density N plus a
/// bias random walk of density K (per sample σ N·√f and step K/√f), gravity on z.
fn euroc() -> String {
    let mut r = Normal(7);
    let mut out = String::from("#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n");
    let mut bias = [0.0f64; 6];
    for k in 0..SAMPLES {
        let t_ns = 1_403_636_579_758_713_774u64 + (k as u64) * 10_000_000;
        out += &t_ns.to_string();
        for (i, b) in bias.iter_mut().enumerate() {
            let (n, kk) = if i < 3 { GYRO } else { ACCEL };
            *b += kk / FS.sqrt() * r.draw();
            let g = if i == 5 { 9.80665 } else { 0.0 };
            out += &format!(",{}", g + *b + n * FS.sqrt() * r.draw());
        }
        out.push('\n');
    }
    out
}

fn field<'a>(p: &'a Value, tool: &str, name: &str) -> &'a Value {
    let t = p["tools"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["tool"] == tool)
        .unwrap();
    let f = t["fields"]
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["name"] == name)
        .unwrap_or_else(|| panic!("{name}"));
    &f["value"]
}

#[test]
fn a_simulated_euroc_imu_gives_its_terms_back() {
    let csv = temp("imu0.csv", &euroc());
    let csv = csv.to_str().unwrap();
    let p: Value = serde_json::from_str(&ok(&gyroarray(&[
        "export", csv, "--to", "passport", "--json",
    ])))
    .unwrap();
    for (name, truth) in [
        ("gyroscope_noise_density", GYRO.0),
        ("gyroscope_random_walk", GYRO.1),
        ("accelerometer_noise_density", ACCEL.0),
        ("accelerometer_random_walk", ACCEL.1),
    ] {
        let v = field(&p, "kalibr", name);
        let (x, se) = (v["value"].as_f64().unwrap(), v["std_err"].as_f64().unwrap());
        assert!(
            (x - truth).abs() < 3.0 * se && se < 0.2 * truth,
            "{name}: {x} ± {se} against {truth}"
        );
    }
    // The accelerometer is analysed in its own units: VRW in m/s/√h is N·60.
    let accel = &p["sensors"][1];
    assert_eq!(accel["sensor"], "accelerometer");
    assert_eq!(accel["channel"], "a_RS_S_x");
    assert_eq!(accel["terms"][0]["ieee"]["unit"], "m/s/√h");
    let vrw = accel["terms"][0]["ieee"]["value"].as_f64().unwrap();
    let nd = field(&p, "kalibr", "accelerometer_noise_density")["value"]
        .as_f64()
        .unwrap();
    assert!((vrw - 60.0 * nd).abs() < 1e-12 * vrw);

    // The Kalibr file, read by PyYAML, holds the passport's numbers and the rate.
    let yaml = ok(&gyroarray(&["export", csv, "--to", "kalibr"]));
    let mut py = Command::new("python3")
        .args([
            "-c",
            "import sys, json, yaml; print(json.dumps(yaml.safe_load(sys.stdin)))",
        ])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("python3 with PyYAML (pip install pyyaml)");
    py.stdin.take().unwrap().write_all(yaml.as_bytes()).unwrap();
    let parsed: Value = serde_json::from_slice(&py.wait_with_output().unwrap().stdout)
        .unwrap_or_else(|e| panic!("PyYAML did not read the file ({e}):\n{yaml}"));
    for name in [
        "gyroscope_noise_density",
        "gyroscope_random_walk",
        "accelerometer_noise_density",
        "accelerometer_random_walk",
    ] {
        let from_yaml = parsed[name]
            .as_f64()
            .unwrap_or_else(|| panic!("{name}: {parsed}"));
        let want = field(&p, "kalibr", name)["value"].as_f64().unwrap();
        assert!((from_yaml - want).abs() < 1e-6 * want, "{name}");
    }
    assert_eq!(parsed["update_rate"].as_f64(), Some(100.0));

    // A filter at 400 Hz: the densities stay, the caveat says what changes.
    let p400: Value = serde_json::from_str(&ok(&gyroarray(&[
        "export", csv, "--to", "passport", "--json", "--rate", "400",
    ])))
    .unwrap();
    assert_eq!(
        field(&p400, "kalibr", "gyroscope_noise_density"),
        field(&p, "kalibr", "gyroscope_noise_density")
    );
    let caveat = p400["caveats"][0].as_str().unwrap();
    assert!(
        caveat.starts_with("The filter runs at 400 Hz, the log at 100"),
        "{caveat}"
    );
    // Conservative values: raised, and the level is in the file.
    let c = ok(&gyroarray(&[
        "export",
        csv,
        "--to",
        "vins",
        "--conservative",
        "0.9",
    ]));
    assert!(c.contains("one-sided 90 % upper confidence bound"), "{c}");
    let out = gyroarray(&["export", csv, "--to", "vins", "--conservative", "90"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("conservative: level 90 is not allowed"));
    // Choosing a gyro as the accelerometer is refused with the channel named.
    let out = gyroarray(&[
        "export",
        csv,
        "--to",
        "kalibr",
        "--accel-columns",
        "w_RS_S_y",
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr)
        .contains("accel columns: 'w_RS_S_y' is an angular rate, not an acceleration"));
}

#[test]
fn datasheets_and_configs_give_the_same_fields() {
    // ADIS16448 (Kalibr issue #63): ARW 0.66 °/√h, VRW 0.11 m/s/√h.
    let sheet = temp(
        "adis.json",
        r#"{"name": "ADIS16448", "rate_hz": 200,
            "gyro": {"angle_random_walk": "0.66 deg/sqrt(hr)"},
            "accel": {"velocity_random_walk": "0.11 m/s/√h"}}"#,
    );
    let yaml = ok(&gyroarray(&[
        "export",
        "--datasheet",
        sheet.to_str().unwrap(),
        "--to",
        "kalibr",
    ]));
    // 0.66/60 °/√s in rad: 1.919862e-4; 0.11/60 m/s/√s: 1.833333e-3.
    assert!(
        yaml.contains("gyroscope_noise_density: 1.919862e-04"),
        "{yaml}"
    );
    assert!(
        yaml.contains("accelerometer_noise_density: 1.833333e-03"),
        "{yaml}"
    );
    assert!(yaml.contains("update_rate: 2.000000e+02"), "{yaml}");
    let cfg = temp(
        "cfg.json",
        r#"{"sample_rate_hz": 200, "duration_s": 10, "gyros": 1, "arw_deg_rt_h": 0.66}"#,
    );
    let from_cfg = ok(&gyroarray(&[
        "export",
        "--config",
        cfg.to_str().unwrap(),
        "--to",
        "kalibr",
    ]));
    assert!(
        from_cfg.contains("gyroscope_noise_density: 1.919862e-04"),
        "{from_cfg}"
    );
    // Without accelerometer terms the keys Kalibr needs are there, marked as placeholders.
    let accel = from_cfg
        .lines()
        .find(|l| l.starts_with("accelerometer_noise_density: "))
        .unwrap_or_default();
    assert!(accel.contains("# PLACEHOLDER"), "{from_cfg}");
    let bad = temp(
        "bad.json",
        r#"{"gyro": {"angle_random_walk": "0.66 deg/h"}}"#,
    );
    let out = gyroarray(&[
        "export",
        "--datasheet",
        bad.to_str().unwrap(),
        "--to",
        "kalibr",
    ]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(
            "datasheet: gyro.angle_random_walk: unit 'deg/h' is not allowed; give one of °/√h"
        ),
        "{err}"
    );
}
