//! The `gyroarray` binary: contracts of its JSON output, exit codes, and published values.

use std::process::{Command, Stdio};

mod common;
use common::{gyroarray, json, temp};

#[test]
fn bad_input_exits_2_with_the_field_named() {
    let cfg = temp(
        "bad.json",
        r#"{"sample_rate_hz": 10, "duration_s": 1, "gyros": 8, "rrw_correlation": -0.2}"#,
    );
    let out = gyroarray(&["simulate", "--config", cfg.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("rrw_correlation") && err.contains("-0.142857 < ρ < 1"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
    let csv = temp("bad.csv", "time_s,g\n0,1\n0.1,oops\n");
    let out = gyroarray(&["allan", csv.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("line 3, column 2"));
    for args in [
        &["simulate"][..],
        &["simulate", "--preset", "nope"],
        &["frobnicate"],
        &["theory", "--gyros", "8", "--rho", "-0.2"],
    ] {
        assert_eq!(gyroarray(args).status.code(), Some(2), "{args:?}");
    }
}

#[test]
fn a_closed_pipe_is_not_a_crash() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_gyroarray"))
        .args(["simulate", "--preset", "experiment"])
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    std::io::Read::read_exact(child.stdout.as_mut().unwrap(), &mut first).unwrap();
    drop(child.stdout.take());
    assert_eq!(child.wait().unwrap().code(), Some(0));
    assert_eq!(&first, b"time_s,gyro_1,gy");
}

#[test]
fn allan_json_reproduces_the_nbs14_vectors() {
    // NBS14 rate data, τ0 = 1 s (docs/model.md §5): ADEV(1) = 91.22945, OADEV(2) = 85.95287,
    // non-overlapping ADEV(2) = 115.8082.
    let csv = temp("nbs14.csv", "892\n809\n823\n798\n671\n644\n883\n903\n677\n");
    let path = csv.to_str().unwrap();
    let over = json(&gyroarray(&[
        "allan", path, "--rate", "1", "--taus", "1,2", "--json",
    ]));
    let adev = &over["channels"]["gyro_1"]["adev"];
    assert!((adev[0].as_f64().unwrap() - 91.22945).abs() < 1e-5);
    assert!((adev[1].as_f64().unwrap() - 85.95287).abs() < 1e-5);
    for key in ["tau_s", "lo", "hi", "n_terms"] {
        let values = &over["channels"]["gyro_1"][key];
        assert_eq!(values.as_array().unwrap().len(), 2, "{key}");
    }
    let non = json(&gyroarray(&[
        "allan",
        path,
        "--rate",
        "1",
        "--taus",
        "1,2",
        "--non-overlapping",
        "--json",
    ]));
    assert!((non["channels"]["gyro_1"]["adev"][1].as_f64().unwrap() - 115.8082).abs() < 1e-4);
}

#[test]
fn theory_and_gain_json_contracts() {
    let t = json(&gyroarray(&[
        "theory", "--gyros", "8", "--rho", "-0.13", "--json",
    ]));
    // eq. (27): RF = √(8/(1 + 7ρ)).
    assert!((t["rf"].as_f64().unwrap() - (8.0f64 / (1.0 - 0.91)).sqrt()).abs() < 1e-12);
    assert!((t["rho_min"].as_f64().unwrap() + 1.0 / 7.0).abs() < 1e-15);
    assert_eq!(t["weights"].as_array().unwrap().len(), 8);
    assert!(t["d_vg_deg2_h3"].is_f64());
    let g = json(&gyroarray(&["gain", "--preset", "experiment", "--json"]));
    let gain = g["gain"].as_array().unwrap();
    assert_eq!((gain.len(), gain[0].as_array().unwrap().len()), (5, 4));
    assert!(g["iterations"].as_u64().unwrap() > 1);
    let bw = g["bandwidth_hz"].as_f64().unwrap();
    assert!((30.0..50.0).contains(&bw), "{bw}");
    let w: f64 = g["weights"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .sum();
    assert!((w - 1.0).abs() < 1e-12);
}

#[test]
fn simulate_then_fuse_identify_psd_correlate() {
    let cfg = temp(
        "small.json",
        r#"{"sample_rate_hz": 10, "duration_s": 600, "seed": 3, "gyros": 3,
            "arw_deg_rt_h": 0.5, "rrw_deg_h_rt_h": 600, "rrw_correlation": 0.2}"#,
    );
    let data = temp("small.csv", "");
    let c = cfg.to_str().unwrap();
    let d = data.to_str().unwrap();
    assert!(gyroarray(&["simulate", "--config", c, "--out", d])
        .status
        .success());
    for method in ["kalman", "kalman-tv", "olc", "mean"] {
        let out = gyroarray(&["fuse", d, "--config", c, "--method", method]);
        assert!(
            out.status.success(),
            "{method}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8(out.stdout).unwrap();
        assert!(text.starts_with("time_s,virtual_gyro\n0,"), "{method}");
        assert_eq!(text.lines().count(), 6001, "{method}");
    }
    // Each fitted term lies within 5 standard errors of what the config simulated (no B).
    let id = json(&gyroarray(&["identify", d, "--json"]));
    for g in ["gyro_1", "gyro_2", "gyro_3"] {
        let best = &id["channels"][g]["best"];
        for (term, truth) in [("arw_deg_rt_h", 0.5), ("rrw_deg_h_rt_h", 600.0)] {
            let (v, se) = (&best[term]["value"], &best[term]["std_err"]);
            let (v, se) = (v.as_f64().unwrap(), se.as_f64().unwrap());
            assert!((v - truth).abs() < 5.0 * se, "{g} {term}: {v} ± {se}");
        }
        let b = &best["bias_instability_deg_h"];
        let num = |k: &str| b[k].as_f64().unwrap();
        assert!(
            b.is_null() || num("value") <= 5.0 * num("std_err"),
            "{g}: B {b}"
        );
    }
    let p = json(&gyroarray(&["psd", d, "--json"]));
    let spectrum = &p["channels"]["gyro_1"];
    assert_eq!(
        spectrum["psd"]["psd"].as_array().unwrap().len(),
        spectrum["psd"]["freq_hz"].as_array().unwrap().len()
    );
    // The noise density comes with its standard error, the run analysis' own.
    let nd = &spectrum["noise_density_deg_s_rt_hz"];
    let run = json(&gyroarray(&["analyse", d, "--json"]));
    let channel = &run["channels"]["gyro_1"]["noise_density_deg_s_rt_hz"];
    assert_eq!(nd["value"], channel["value"], "{nd} vs {channel}");
    assert_eq!(nd["std_err"], channel["std_err"], "{nd} vs {channel}");
    assert!(nd["std_err"].as_f64().unwrap() > 0.0);
    for method in ["paper", "allan"] {
        let r = json(&gyroarray(&["correlate", d, "--method", method, "--json"]));
        let m = r["estimate"]["rrw_correlation"].as_array().unwrap();
        assert_eq!(m.len(), 3);
        assert_eq!(m[1][1].as_f64(), Some(1.0));
    }
}

#[test]
fn reproduce_fig4_and_a_bad_name() {
    let v = json(&gyroarray(&["reproduce", "fig4", "--json"]));
    let curves = v.as_array().unwrap();
    assert_eq!(curves.len(), 5);
    // ρ = −0.1 stops at N = 10, where eq. (27) gives RF = √(10/(1 − 0.9)) = 10.
    let first = &curves[0];
    assert_eq!(first["rho"].as_f64(), Some(-0.1));
    let last = first["points"].as_array().unwrap().last().unwrap();
    assert_eq!(last[0].as_u64(), Some(10));
    assert!((last[1].as_f64().unwrap() - 10.0).abs() < 1e-9);
    assert_eq!(gyroarray(&["reproduce", "table9"]).status.code(), Some(2));
}

#[test]
fn every_named_choice_is_offered_and_a_bad_one_lists_them() {
    use gyroarray::model::presets::Preset;
    use gyroarray::reproduce::Reproduction;
    use gyroarray::Catalogue;
    let help = gyroarray(&["preset", "--help"]);
    let text = String::from_utf8_lossy(&help.stdout);
    for p in Preset::ALL {
        assert!(text.contains(&format!("{}:", p.name())), "{p}: {text}");
        assert!(text.contains(p.label()), "{p}: {text}");
    }
    let bad = gyroarray(&["reproduce", "table9"]);
    assert_eq!(bad.status.code(), Some(2));
    let err = String::from_utf8_lossy(&bad.stderr);
    let names: Vec<&str> = Reproduction::ALL.iter().map(|r| r.name()).collect();
    assert!(err.contains(&names.join(", ")), "{err}");
    // Every result the catalogue offers runs.
    for r in Reproduction::ALL {
        if matches!(
            r,
            Reproduction::Table1 | Reproduction::Table5 | Reproduction::Tables2To4
        ) {
            continue; // simulations, checked by the core's tests and the golden outputs
        }
        json(&gyroarray(&["reproduce", r.name(), "--json"]));
    }
}

#[test]
fn reproduce_fig11_is_near_the_papers_40_hz() {
    let v = json(&gyroarray(&["reproduce", "fig11", "--json"]));
    let ours = v["bandwidth_hz"].as_f64().unwrap();
    assert!((ours / 40.0 - 1.0).abs() < 0.1, "{ours}");
    let fig2 = json(&gyroarray(&["reproduce", "fig2", "--json"]));
    assert_eq!(
        fig2["gain"]["trace"]["time_s"].as_array().unwrap().len(),
        100
    );
}
