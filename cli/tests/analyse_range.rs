//! `gyroarray analyse --tau-min/--tau-max`: the same fit as `identify` over the same range,
//! identify's verdict in the notes, and bad ranges refused naming the field.

use std::fmt::Write;
use std::process::Output;

mod common;
use common::{gyroarray, json, temp};

fn text(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout.clone()).unwrap()
}

/// Two channels at 10 Hz for 2000 s: white noise (sd 0.05 °/s) with a sinusoid of period 20 s
/// and amplitude 0.05 °/s on it, an Allan curve whose bump no power-law model follows.
fn bumpy_csv() -> std::path::PathBuf {
    let mut state: u64 = 12345;
    let mut uniform = move || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    let mut gauss =
        move || (-2.0 * uniform().ln()).sqrt() * (2.0 * std::f64::consts::PI * uniform()).cos();
    let mut csv = String::from("time_s,gyro_1,gyro_2\n");
    for i in 0..20_000_u32 {
        let t = f64::from(i) / 10.0;
        let bump = 0.05 * (2.0 * std::f64::consts::PI * t / 20.0).sin();
        writeln!(
            csv,
            "{t},{},{}",
            0.05 * gauss() + bump,
            0.05 * gauss() + bump
        )
        .unwrap();
    }
    temp("bumpy.csv", &csv)
}

#[test]
fn analyse_with_a_tau_range_fits_as_identify_does() {
    let data = bumpy_csv();
    let d = data.to_str().unwrap();
    for range in [
        vec!["--tau-min", "0.4"],
        vec!["--tau-max", "5"],
        vec!["--tau-min", "0.2", "--tau-max", "400"],
    ] {
        let mut a_args = vec!["analyse", d, "--json"];
        a_args.extend(&range);
        let mut i_args = vec!["identify", d, "--json"];
        i_args.extend(&range);
        let (a, id) = (json(&gyroarray(&a_args)), json(&gyroarray(&i_args)));
        for g in ["gyro_1", "gyro_2"] {
            // identify's channel is the run's channel summary, with the fit's verdict.
            let (ch, mut idg) = (&a["channels"][g], id["channels"][g].clone());
            let verdict = idg.as_object_mut().unwrap().remove("verdict").unwrap();
            assert!(
                verdict.as_str().unwrap().starts_with("fit over τ = "),
                "{verdict}"
            );
            assert_eq!(ch["summary"], idg, "{range:?} {g}");
            let noise = &ch["summary"]["noise"];
            let first = noise["model"]["tau_s"][0].as_f64().unwrap();
            if range[0] == "--tau-min" {
                assert!(first >= range[1].parse::<f64>().unwrap(), "{first}");
            }
        }
    }
}

#[test]
fn analyse_notes_say_identify_s_verdict_where_the_model_does_not_fit() {
    let data = bumpy_csv();
    let d = data.to_str().unwrap();
    let id = text(&gyroarray(&["identify", d]));
    let an = text(&gyroarray(&["analyse", d]));
    let mut verdicts = 0;
    for (name, line) in ["gyro_1", "gyro_2"].iter().zip(
        id.lines()
            .filter(|l| l.trim_start().starts_with("fit over τ")),
    ) {
        if !line.contains("does not fit") || line.contains(" fits (") {
            continue;
        }
        verdicts += 1;
        let note = format!("note: {name}: {}", line.trim_start());
        assert!(an.lines().any(|l| l == note), "{note}\n{an}");
    }
    assert!(verdicts > 0, "the bumpy record fits the model:\n{id}");
    let json = json(&gyroarray(&["analyse", d, "--json"]));
    let notes = json["notes"].as_array().unwrap();
    assert!(
        notes
            .iter()
            .any(|n| n.as_str().unwrap().starts_with("gyro_1: fit over τ = ")),
        "{notes:?}"
    );
}

#[test]
fn a_bad_tau_range_is_refused_naming_its_field() {
    let data = bumpy_csv();
    let d = data.to_str().unwrap();
    for (args, field) in [
        (vec!["--tau-min", "-1"], "tau_min"),
        (vec!["--tau-max", "0"], "tau_max"),
        (vec!["--tau-min", "5", "--tau-max", "2"], "tau_min"),
        (vec!["--tau-min", "1e6"], "tau_min"),
        (vec!["--tau-max", "0.001"], "tau_max"),
        (vec!["--tau-min", "0.15", "--tau-max", "0.3"], "tau_min"),
    ] {
        let mut all = vec!["analyse", d];
        all.extend(&args);
        let out = gyroarray(&all);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        let last = err.lines().last().unwrap_or("");
        assert!(
            last.starts_with(&format!("gyroarray: {field}")),
            "{args:?}: {err}"
        );
    }
}
