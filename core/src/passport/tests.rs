//! Each tool's fields against the tool's own documented definition (quoted), round trips
//! through the datasheet reader, and simulated sensors recovered through the passport.

use core::f64::consts::PI;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use super::tools::{file, gauss_markov_adev_ratio, gauss_markov_peak, sci};
use super::*;

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

/// ARW 0.66 °/√h, B 5 °/h at 30 s, RRW 20 °/h/√h; VRW 0.11 m/s/√h, B 0.2 mg, AcRW 1e-4
/// m/s²/√s, with standard errors of 2 % (as an identified model has).
fn model(log_hz: Option<f64>) -> ImuModel {
    let c = |v: f64| Coefficient {
        value: v,
        std_err: Some(0.02 * v),
    };
    ImuModel {
        origin: Origin::Log("test.csv".into()),
        gyro: Some(SensorModel {
            sensor: Sensor::Gyro,
            channel: "w_RS_S_x".into(),
            white: Some(c(0.66 / 60.0)),
            bias_instability: Some(c(5.0 / 3600.0)),
            bias_instability_tau_s: Some(30.0),
            random_walk: Some(c(20.0 / 216_000.0)),
            missing: vec![],
        }),
        accel: Some(SensorModel {
            sensor: Sensor::Accelerometer,
            channel: "a_RS_S_x".into(),
            white: Some(c(0.11 / 60.0)),
            bias_instability: Some(c(0.2e-3 * 9.80665)),
            bias_instability_tau_s: Some(50.0),
            random_walk: Some(c(1e-4)),
            missing: vec![],
        }),
        log_rate_hz: log_hz,
    }
}

fn value(p: &Passport, tool: Tool, name: &str) -> Num {
    p.tool(tool)
        .get(name)
        .unwrap_or_else(|| panic!("{name}"))
        .value
        .unwrap_or_else(|| panic!("{name} has no value"))
}

#[test]
fn kalibr_fields_follow_the_kalibr_wiki() {
    // Kalibr wiki, "IMU Noise Model": "The parameters gyroscope_noise_density and
    // accelerometer_noise_density in the YAML file specify exactly these noise strengths σ_g
    // (gyro) and σ_a (accel) for the continuous-time model", E[n(t₁)n(t₂)] = σ_g²δ(t₁−t₂),
    // simulated as "σ_gd = σ_g·1/√Δt"; the bias "σ_bgd = σ_bg·√Δt", with
    // gyroscope_random_walk σ_bg in rad/s²/√Hz.
    let p = Passport::new(&model(Some(200.0)), &PassportOptions::default()).unwrap();
    let nd = value(&p, Tool::Kalibr, "gyroscope_noise_density");
    assert!(close(nd.value, 0.66 / 60.0 * PI / 180.0, 1e-12));
    assert_eq!(nd.unit, "rad/s/√Hz");
    // The 2 % error follows the value.
    assert!(close(nd.std_err.unwrap(), 0.02 * nd.value, 1e-12));
    let rw = value(&p, Tool::Kalibr, "gyroscope_random_walk");
    assert!(close(rw.value, 20.0 / 216_000.0 * PI / 180.0, 1e-12));
    let a = value(&p, Tool::Kalibr, "accelerometer_noise_density");
    assert!(close(a.value, 0.11 / 60.0, 1e-12));
    let arw = value(&p, Tool::Kalibr, "accelerometer_random_walk");
    assert!(close(arw.value, 1e-4, 1e-12));
    assert_eq!(value(&p, Tool::Kalibr, "update_rate").value, 200.0);
    // Our per-sample σ at the log's rate is Kalibr's discrete σ.
    let dt: f64 = 1.0 / 200.0;
    let g = &p.sensors[0];
    let n = g.terms.iter().find(|t| t.symbol == "N").unwrap();
    assert!(close(
        n.per_sample_log.unwrap().value,
        nd.value / dt.sqrt(),
        1e-12
    ));
    let k = g.terms.iter().find(|t| t.symbol == "K").unwrap();
    assert!(close(
        k.per_sample_log.unwrap().value,
        rw.value * dt.sqrt(),
        1e-12
    ));
    // VINS takes the same numbers (imu_utils writes them so).
    for (v, kal) in [
        ("gyr_n", "gyroscope_noise_density"),
        ("gyr_w", "gyroscope_random_walk"),
        ("acc_n", "accelerometer_noise_density"),
        ("acc_w", "accelerometer_random_walk"),
    ] {
        assert_eq!(value(&p, Tool::Vins, v), value(&p, Tool::Kalibr, kal));
    }
}

#[test]
fn matlab_fields_follow_gyroparams() {
    // MATLAB IMU block / gyroparams: "NoiseDensity — Power spectral density of sensor
    // noise ((rad/s)/√Hz)", "BiasInstability — Instability of the bias offset (rad/s)",
    // "RandomWalk — Integrated white noise of sensor ((rad/s)(√Hz))", and "Noise Type:
    // double-sided (default) — Random noise coefficients have a scale factor of 2": the
    // per-sample variance is ND²·2·(fs/2), which must be our N²·fs. Its Allan example sets
    // BiasInstability to the Allan minimum over scfB = sqrt(2*log(2)/pi).
    let fs = 100.0;
    let p = Passport::new(&model(Some(fs)), &PassportOptions::default()).unwrap();
    let nd = value(&p, Tool::Matlab, "gyroparams.NoiseDensity").value;
    let n_rad = 0.66 / 60.0 * PI / 180.0;
    assert!(close(nd * nd * 2.0 * (fs / 2.0), n_rad * n_rad * fs, 1e-12));
    let b = value(&p, Tool::Matlab, "gyroparams.BiasInstability").value;
    let floor_rad = 5.0 / 3600.0 * PI / 180.0 * (2.0 * 2f64.ln() / PI).sqrt();
    assert!(close(b * (2.0 * 2f64.ln() / PI).sqrt(), floor_rad, 1e-12));
    let k = value(&p, Tool::Matlab, "gyroparams.RandomWalk");
    assert!(close(k.value, 20.0 / 216_000.0 * PI / 180.0, 1e-12));
    assert_eq!(k.unit, "(rad/s)·√Hz");
    let ab = value(&p, Tool::Matlab, "accelparams.BiasInstability");
    assert!(close(ab.value, 0.2e-3 * 9.80665, 1e-12));
    let text = file(&p, Tool::Matlab);
    assert!(
        text.contains("gyro = gyroparams('NoiseDensity', "),
        "{text}"
    );
    assert!(
        text.contains("accel = accelparams('NoiseDensity', "),
        "{text}"
    );
}

#[test]
fn gnss_ins_sim_fields_follow_its_source() {
    // gnss-ins-sim imu_model.py: "self.gyro_err['arw'] = accuracy['gyro_arw'] * D2R / 60.0",
    // "self.gyro_err['b_drift'] = accuracy['gyro_b_stability'] * D2R / 3600.0",
    // "self.accel_err['vrw'] = accuracy['accel_vrw'] /60.0"; pathgen.py draws
    // "gyro_err['arw'] / math.sqrt(dt) * randn" and a first-order Gauss–Markov bias
    // "a = 1 - 1/fs/corr_time", "b = drift * np.sqrt(1.0 - np.exp(-2/(fs * corr_time)))"
    // (stationary σ = drift, correlation time corr_time).
    let fs = 100.0;
    let p = Passport::new(&model(Some(fs)), &PassportOptions::default()).unwrap();
    let arw = value(&p, Tool::GnssInsSim, "gyro_arw");
    assert!(close(arw.value, 0.66, 1e-12));
    assert_eq!(arw.unit, "°/√h");
    let per_sample = arw.value * PI / 180.0 / 60.0 / (1.0 / fs).sqrt();
    let n = p.sensors[0].terms.iter().find(|t| t.symbol == "N").unwrap();
    assert!(close(n.per_sample_log.unwrap().value, per_sample, 1e-12));
    assert!(close(
        value(&p, Tool::GnssInsSim, "accel_vrw").value,
        0.11,
        1e-12
    ));
    // The Gauss–Markov it draws has an Allan peak of 0.618·σ at 1.89·τc (IEEE 952 Annex
    // C); ours puts that peak on B's floor 0.664·B, at the floor's τ.
    let (x, r) = gauss_markov_peak();
    assert!(
        (x - 1.89).abs() < 0.01 && (r - 0.618).abs() < 0.001,
        "{x} {r}"
    );
    let sigma = value(&p, Tool::GnssInsSim, "gyro_b_stability").value;
    let tc = value(&p, Tool::GnssInsSim, "gyro_b_corr").value;
    let peak = sigma * gauss_markov_adev_ratio(30.0 / tc);
    assert!(close(peak, 0.664_282 * 5.0, 1e-5), "{peak}");
    assert!(gauss_markov_adev_ratio(25.0 / tc) < gauss_markov_adev_ratio(30.0 / tc));
    assert!(gauss_markov_adev_ratio(35.0 / tc) < gauss_markov_adev_ratio(30.0 / tc));
    // The random walk has no field, and the note says so.
    let note = p
        .tool(Tool::GnssInsSim)
        .get("gyro_b_stability")
        .unwrap()
        .note
        .clone();
    assert!(note.unwrap().contains("random walk has no field"));
    let text = file(&p, Tool::GnssInsSim);
    assert!(
        text.contains("'gyro_arw': np.array([6.600000e-01, 6.600000e-01, 6.600000e-01]),"),
        "{text}"
    );
}

#[test]
fn ros_covariance_is_the_per_sample_variance() {
    // sensor_msgs/Imu: "float64[9] angular_velocity_covariance # Row major about x, y, z
    // axes", in (rad/s)²: the white noise's per-sample variance (N·√f)² on the diagonal.
    let p = Passport::new(&model(Some(400.0)), &PassportOptions::default()).unwrap();
    let v = value(&p, Tool::RosCov, "angular_velocity_covariance");
    let sd = 0.66 / 60.0 * PI / 180.0 * 400f64.sqrt();
    assert!(close(v.value, sd * sd, 1e-12));
    // First-order error: 2·σ·s.
    assert!(close(v.std_err.unwrap(), 2.0 * v.value * 0.02, 1e-12));
    let text = file(&p, Tool::RosCov);
    let line = text
        .lines()
        .find(|l| l.starts_with("angular_velocity_covariance: ["))
        .unwrap();
    let inner = &line[line.find('[').unwrap() + 1..line.find(']').unwrap()];
    let xs: Vec<f64> = inner
        .split(',')
        .map(|x| x.trim().parse().unwrap())
        .collect();
    assert_eq!(xs.len(), 9);
    for (i, x) in xs.iter().enumerate() {
        if i % 4 == 0 {
            assert!(close(*x, sd * sd, 1e-6));
        } else {
            assert_eq!(*x, 0.0);
        }
    }
}

#[test]
fn a_rate_of_its_own_rescales_only_per_sample_values() {
    let log = Passport::new(&model(Some(100.0)), &PassportOptions::default()).unwrap();
    let opts = PassportOptions {
        rate_hz: Some(400.0),
        conservative: None,
    };
    let p = Passport::new(&model(Some(100.0)), &opts).unwrap();
    let n = p.sensors[0].terms.iter().find(|t| t.symbol == "N").unwrap();
    let (at_log, at_rate) = (
        n.per_sample_log.unwrap().value,
        n.per_sample_rate.unwrap().value,
    );
    assert!(close(at_rate, 2.0 * at_log, 1e-12));
    assert_eq!(
        value(&p, Tool::Kalibr, "gyroscope_noise_density"),
        value(&log, Tool::Kalibr, "gyroscope_noise_density")
    );
    assert_eq!(value(&p, Tool::Kalibr, "update_rate").value, 400.0);
    let cov = |p: &Passport| value(p, Tool::RosCov, "angular_velocity_covariance").value;
    assert!(close(cov(&p), 4.0 * cov(&log), 1e-12));
    let caveat = p
        .caveats
        .iter()
        .find(|c| c.contains("The filter runs at 400 Hz"))
        .unwrap();
    assert!(caveat.contains("do not change with the rate") && caveat.contains("decimation"));
    assert!(!log.caveats.iter().any(|c| c.contains("The filter runs at")));
    assert!(
        file(&p, Tool::Kalibr).contains("# note: The filter runs at 400 Hz, the log at 100 Hz.")
    );
}

#[test]
fn conservative_values_raise_estimated_terms_and_say_so() {
    let opts = PassportOptions {
        rate_hz: None,
        conservative: Some(0.95),
    };
    let p = Passport::new(&model(Some(200.0)), &opts).unwrap();
    let plain = Passport::new(&model(Some(200.0)), &PassportOptions::default()).unwrap();
    let up = value(&p, Tool::Kalibr, "gyroscope_noise_density").value;
    let v = value(&plain, Tool::Kalibr, "gyroscope_noise_density").value;
    // √(v² + 2·1.6449·v·0.02v) = v·√1.065794.
    assert!(close(
        up,
        v * (1.0 + 2.0 * 1.644_854 * 0.02f64).sqrt(),
        1e-6
    ));
    let text = file(&p, Tool::Kalibr);
    assert!(
        text.contains("one-sided 95 % upper confidence bound"),
        "{text}"
    );
    // A datasheet's terms have no error: kept as given.
    let mut given = model(None);
    given.gyro.as_mut().unwrap().white = Some(Coefficient::given(0.01));
    let p = Passport::new(&given, &opts).unwrap();
    assert!(close(
        value(&p, Tool::Kalibr, "gyroscope_noise_density").value,
        0.01 * PI / 180.0,
        1e-12
    ));
    assert_eq!(
        Passport::new(
            &given,
            &PassportOptions {
                rate_hz: None,
                conservative: Some(95.0)
            }
        ),
        Err(PassportError::BadLevel(95.0))
    );
}

/// The datasheet text of `p`'s terms in `unit_of` the tool's own numbers.
fn as_datasheet(p: &Passport) -> String {
    let k = |n: &str| sci(value(p, Tool::Kalibr, n).value);
    let m = |n: &str| sci(value(p, Tool::Matlab, n).value);
    format!(
        r#"{{"name": "round trip", "rate_hz": {},
            "gyro": {{"angle_random_walk": "{} rad/s/√Hz", "bias_instability": "{} rad/s",
                      "rate_random_walk": "{} rad/s²/√Hz", "bias_instability_tau_s": 30}},
            "accel": {{"velocity_random_walk": "{} m/s²/√Hz", "bias_instability": "{} m/s²",
                       "acceleration_random_walk": "{} m/s³/√Hz", "bias_instability_tau_s": 50}}}}"#,
        value(p, Tool::Kalibr, "update_rate").value,
        k("gyroscope_noise_density"),
        m("gyroparams.BiasInstability"),
        k("gyroscope_random_walk"),
        k("accelerometer_noise_density"),
        m("accelparams.BiasInstability"),
        k("accelerometer_random_walk"),
    )
}

#[test]
fn tool_values_round_trip_through_a_datasheet() {
    let p = Passport::new(&model(Some(200.0)), &PassportOptions::default()).unwrap();
    let d = datasheet::read(&as_datasheet(&p)).unwrap();
    let q = Passport::new(
        &d.model,
        &PassportOptions {
            rate_hz: d.rate_hz,
            conservative: None,
        },
    )
    .unwrap();
    for t in Tool::ALL {
        for (a, b) in p.tool(t).fields.iter().zip(&q.tool(t).fields) {
            let (a, b) = (a.value.unwrap(), b.value.unwrap());
            // Seven significant digits written.
            assert!(close(b.value, a.value, 1e-6), "{t:?} {a:?} {b:?}");
            assert_eq!(b.std_err, None);
        }
    }
    // And in IEEE units as a datasheet prints them.
    let g = &p.sensors[0].terms;
    let text = format!(
        r#"{{"gyro": {{"angle_random_walk": "{} °/√h", "in_run_bias_stability": "{} °/h",
                     "rate_random_walk": "{} °/h/√h"}}}}"#,
        sci(g[0].ieee.value),
        sci(g[1].ieee.value * 0.664_282_082_272_089_4),
        sci(g[2].ieee.value)
    );
    let d = datasheet::read(&text).unwrap();
    let back = d.model.gyro.unwrap();
    let orig = model(None).gyro.unwrap();
    assert!(close(
        back.white.unwrap().value,
        orig.white.unwrap().value,
        1e-6
    ));
    assert!(close(
        back.bias_instability.unwrap().value,
        orig.bias_instability.unwrap().value,
        1e-6
    ));
    assert!(close(
        back.random_walk.unwrap().value,
        orig.random_walk.unwrap().value,
        1e-6
    ));
}

/// Samples by Kalibr's discrete model: n_d = σ_gd·w, b_d[k] = b_d[k−1] + σ_bgd·w.
fn kalibr_discrete(len: usize, sigma_gd: f64, sigma_bgd: f64, seed: u64) -> Vec<f64> {
    let mut r = ChaCha8Rng::seed_from_u64(seed);
    let mut b = 0.0;
    (0..len)
        .map(|_| {
            let (w1, w2): (f64, f64) =
                (StandardNormal.sample(&mut r), StandardNormal.sample(&mut r));
            b += sigma_bgd * w2;
            b + sigma_gd * w1
        })
        .collect()
}

#[test]
fn kalibr_values_fed_to_kalibrs_model_identify_back() {
    // Draw with Kalibr's own discrete model from the Kalibr values of a model, identify the
    // result, and land within three standard errors of those values.
    let fs = 100.0;
    let (n_rad, k_rad) = (0.3 / 60.0 * PI / 180.0, 200.0 / 216_000.0 * PI / 180.0);
    let dt: f64 = 1.0 / fs;
    let y: Vec<f64> = kalibr_discrete(1 << 17, n_rad / dt.sqrt(), k_rad * dt.sqrt(), 11)
        .into_iter()
        .map(crate::units::rad_s_to_deg_s)
        .collect();
    let s = crate::record::Series::new("kalibr", &y, dt).unwrap();
    let m = from_log::identify(Sensor::Gyro, "kalibr", s).unwrap().model;
    let model = ImuModel {
        origin: Origin::Log("simulated".into()),
        gyro: Some(m),
        accel: None,
        log_rate_hz: Some(fs),
    };
    let p = Passport::new(&model, &PassportOptions::default()).unwrap();
    for (name, truth) in [
        ("gyroscope_noise_density", n_rad),
        ("gyroscope_random_walk", k_rad),
    ] {
        let v = value(&p, Tool::Kalibr, name);
        let se = v.std_err.unwrap();
        assert!(
            (v.value - truth).abs() < 3.0 * se,
            "{name}: {} ± {se} against {truth}",
            v.value
        );
        assert!(se < 0.2 * truth, "{name}: {se}");
    }
    assert!(p
        .caveats
        .iter()
        .any(|c| c.contains("No accelerometer terms")));
    // Kalibr refuses a file without the accelerometer keys: they are typical values,
    // marked as placeholders in the file and in the words shown before the download.
    let text = file(&p, Tool::Kalibr);
    let line = |key: &str| text.lines().find(|l| l.starts_with(key)).unwrap_or("");
    let typical = value(
        &typical_passport(),
        Tool::Kalibr,
        "accelerometer_noise_density",
    );
    assert!(
        line("accelerometer_noise_density: ").starts_with(&format!(
            "accelerometer_noise_density: {}   # PLACEHOLDER",
            sci(typical.value)
        )),
        "{text}"
    );
    let words = p.tool(Tool::Kalibr).placeholders().unwrap();
    assert!(
        words.ends_with(": accelerometer_noise_density, accelerometer_random_walk."),
        "{words}"
    );
    assert!(text.contains(&words), "{text}");
    assert_eq!(
        p.tool(Tool::Matlab).placeholders(),
        None,
        "MATLAB's keys are optional"
    );
}

/// The passport of the typical MEMS sensor the placeholders come from.
fn typical_passport() -> Passport {
    let m = ImuModel {
        origin: Origin::Config("typical".into()),
        gyro: Some(tools::typical(Sensor::Gyro)),
        accel: Some(tools::typical(Sensor::Accelerometer)),
        log_rate_hz: Some(200.0),
    };
    Passport::new(&m, &PassportOptions::default()).unwrap()
}

#[test]
fn a_model_without_a_random_walk_still_gives_files_the_tools_accept() {
    // A virtual gyro whose Allan fit resolved no RRW, no accelerometer, no rate: Kalibr
    // needs gyroscope_random_walk and update_rate, gnss-ins-sim gyro_b and accel_*.
    let mut m = model(None);
    m.accel = None;
    m.gyro.as_mut().unwrap().random_walk = None;
    let p = Passport::new(&m, &PassportOptions::default()).unwrap();
    let typical = typical_passport();
    for (tool, key) in [
        (Tool::Kalibr, "gyroscope_random_walk"),
        (Tool::Kalibr, "update_rate"),
        (Tool::Vins, "acc_w"),
        (Tool::GnssInsSim, "accel_vrw"),
    ] {
        let f = p.tool(tool).get(key).unwrap();
        assert_eq!(f.value, None, "{key}");
        assert_eq!(f.placeholder, Some(value(&typical, tool, key)), "{key}");
        assert!(p.tool(tool).placeholders().unwrap().contains(key));
    }
    // Estimated terms stay estimates; a constant bias is zero, not a placeholder.
    let kalibr = p.tool(Tool::Kalibr);
    assert!(kalibr
        .get("gyroscope_noise_density")
        .unwrap()
        .placeholder
        .is_none());
    let b = p.tool(Tool::GnssInsSim).get("gyro_b").unwrap();
    assert_eq!((b.value.unwrap().value, b.placeholder), (0.0, None));
    // The optional correlation time is left out without its term.
    assert!(
        file(&p, Tool::GnssInsSim).contains("# accel_b_corr: not written (no accelerometer model)")
    );
}

#[test]
fn model_adev_is_the_ieee_sum() {
    let g = model(None).gyro.unwrap();
    let (n, b, k): (f64, f64, f64) = (0.66 / 60.0, 5.0 / 3600.0, 20.0 / 216_000.0);
    for tau in [0.01f64, 1.0, 100.0] {
        let want = (n * n / tau + (0.664_282_082_272_089_4 * b).powi(2) + k * k * tau / 3.0).sqrt();
        assert!(close(g.adev(tau), want, 1e-12));
    }
}

#[test]
fn scientific_numbers_have_a_signed_exponent() {
    assert_eq!(sci(1.5e2), "1.500000e+02");
    assert_eq!(sci(1.745_329e-2), "1.745329e-02");
    assert_eq!(sci(0.0), "0.000000e+00");
}
