//! `gyroarray analyse --json` and the page's analysis of the same file with the same options
//! (`analyseData` of `gyroarray-web`: `log_analysis::analyse_source`) are the same document,
//! each in its surface's words for what the user can do (the page's here in the CLI's).

use std::path::Path;

use gyroarray::format::Surface;
use gyroarray::model::config::DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S;
use serde_json::{json, Value};

mod common;
use common::{assert_valid, gyroarray, json, schema_validator};

/// The CLI's document and the page's for `file` (a fixture under `tests/fixtures/logs`), the
/// CLI given `args` and the page the same options as its JSON `options`.
fn both(file: &str, args: &[&str], options: &Value) -> (Value, Value) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/fixtures/logs")
        .join(file);
    let mut cli_args = vec!["analyse", path.to_str().unwrap(), "--json"];
    cli_args.extend(args);
    let cli = json(&gyroarray(&cli_args));
    let bytes = std::fs::read(&path).unwrap();
    let page =
        gyroarray_web::log_analysis::analyse_source(&mut &bytes[..], &options.to_string(), || ())
            .unwrap_or_else(|_| panic!("the page analyses {file}"));
    (
        cli,
        serde_json::from_str(&Surface::Cli.render(&page)).unwrap(),
    )
}

/// The page's document holds the CLI's and more: `view.analysis` is the same `RunAnalysis`
/// (the rest of `view` is the page's charts and tables made from it), and `read.gaps` the
/// gaps the CLI puts beside it (`WithGaps`; the rest of `read` the CLI prints on stderr).
/// Both documents are valid against `gyroarray schema analyse`.
#[test]
fn analyse_json_is_the_pages_analysis_of_the_same_file() {
    let cases = [
        // Gaps, a typed RRW so the filter runs, √q_ω and a fit range that are not the defaults.
        (
            "euroc_imu0.csv",
            &["--rrw", "20", "--sqrt-q-omega", "5000", "--tau-min", "0.02"][..],
            json!({"typed_rrw": 20.0, "sqrt_q_omega": 5000.0, "tau_min": 0.02}),
        ),
        // A ROS bag without gaps, the CLI's defaults.
        (
            "rosbags_ros1_static.bag",
            &[],
            json!({"typed_rrw": null, "sqrt_q_omega": DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S}),
        ),
    ];
    let mut judged = 0;
    for (file, args, opts) in cases {
        let mut options = json!({"name": file, "rate_hz": null, "drop_rows": false,
            "columns": "", "units": "", "topics": ""});
        options
            .as_object_mut()
            .unwrap()
            .extend(opts.as_object().unwrap().clone());
        let (mut cli, page) = both(file, args, &options);
        let schema = schema_validator("analyse");
        assert_valid(&schema, &cli, &format!("the CLI's {file}"));
        let mut pages = page["view"]["analysis"].clone();
        if !page["read"]["gaps"].as_array().unwrap().is_empty() {
            pages["gaps"] = page["read"]["gaps"].clone();
        }
        assert_valid(&schema, &pages, &format!("the page's {file}"));
        let gaps = cli.as_object_mut().unwrap().remove("gaps");
        assert_eq!(cli, page["view"]["analysis"], "{file}");
        let page_gaps = page["read"]["gaps"].as_array().unwrap();
        match gaps {
            Some(gaps) => assert_eq!(&gaps, &page["read"]["gaps"], "{file}"),
            None => assert!(page_gaps.is_empty(), "{file}: {page_gaps:?}"),
        }
        assert_eq!(cli["channels"].as_object().unwrap().len(), 3, "{file}");
        // Only the typed RRW completes a model: the filter's part is compared too.
        assert_eq!(cli["model"].is_null(), args.is_empty(), "{file}");
        judged += same_verdicts(file, args, &page["view"]["noise_terms"]);
    }
    assert!(judged > 0, "no verdict to compare");
}

/// The page's table "noise-terms" (`table`) is the CLI's on the same file, row by row and
/// cell by cell, each cell's verdict (its `verdict` on the page) after its text; returns how
/// many cells have one.
fn same_verdicts(file: &str, args: &[&str], table: &Value) -> usize {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../tests/fixtures/logs")
        .join(file);
    let mut cli_args = vec!["analyse", path.to_str().unwrap()];
    cli_args.extend(args);
    let out = String::from_utf8(gyroarray(&cli_args).stdout).unwrap();
    let mut judged = 0;
    for row in table["rows"].as_array().unwrap() {
        let page: Vec<String> = row
            .as_array()
            .unwrap()
            .iter()
            .map(|c| {
                let text = c["text"].as_str().unwrap();
                match c["verdict"]["words"].as_str() {
                    Some(words) => {
                        judged += 1;
                        format!("{text} ({words})")
                    }
                    None => text.to_string(),
                }
            })
            .collect();
        let line = out
            .lines()
            .find(|l| l.starts_with(&format!("{}  ", page[0])))
            .unwrap_or_else(|| panic!("{file}: no row '{}' in\n{out}", page[0]));
        let cli: Vec<&str> = line
            .split("  ")
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .collect();
        assert_eq!(cli, page, "{file}");
    }
    judged
}

/// What the CLI and the page make of `path` read with `args` (CLI) and `options` (page, the
/// same choices): the same analysis with the same channels, or, for a file refused (or a
/// channel that cannot be analysed, or topics to choose from), the CLI's error is the page's
/// message on that file.
fn same_reading(path: &Path, args: &[&str], options: &Value) {
    let what = path.display().to_string();
    let mut cli_args = vec!["analyse", path.to_str().unwrap(), "--json"];
    cli_args.extend(args);
    let cli = gyroarray(&cli_args);
    let bytes = std::fs::read(path).unwrap();
    let page =
        gyroarray_web::log_analysis::analyse_source(&mut &bytes[..], &options.to_string(), || ());
    let refusal = match &page {
        Ok(doc) => {
            let doc: Value = serde_json::from_str(&Surface::Cli.render(doc)).unwrap();
            match doc.get("not_analysed").or(doc.get("choose_topics")) {
                Some(n) => n["message"].as_str().unwrap().to_string(),
                None => {
                    let mut cli = json(&cli);
                    cli.as_object_mut().unwrap().remove("gaps");
                    let page = &doc["view"]["analysis"];
                    let names = |v: &Value| -> Vec<String> {
                        v["channels"].as_object().unwrap().keys().cloned().collect()
                    };
                    assert!(!names(&cli).is_empty(), "{what}: no channel");
                    assert_eq!(names(&cli), names(page), "{what}: the channels");
                    assert_eq!(&cli, page, "{what}");
                    return;
                }
            }
        }
        Err(r) => Surface::Cli.render(&r.message).into_owned(),
    };
    let stderr = String::from_utf8_lossy(&cli.stderr);
    assert!(
        !cli.status.success(),
        "{what}: the CLI reads what the page refuses"
    );
    assert!(
        stderr.contains(&format!("{what}: {refusal}")),
        "{what}: the CLI says\n{stderr}\nthe page says\n{refusal}"
    );
}

/// An `.npy` file of `rows` × 3 little-endian float64 samples (a fixed pseudo-random walk).
fn npy(rows: usize) -> Vec<u8> {
    let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, 3), }}");
    let mut header = dict.into_bytes();
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(b' ');
    }
    header.push(b'\n');
    let mut out = b"\x93NUMPY\x01\x00".to_vec();
    out.extend((header.len() as u16).to_le_bytes());
    out.extend(header);
    let mut state = 0x2545_f491_4f6c_dd1du64;
    for _ in 0..rows * 3 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        out.extend(((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5).to_le_bytes());
    }
    out
}

/// Every fixture format (CSV variants, `.npy`, ROS 1 bags, MCAP plain, zstd and lz4, ULog,
/// rosbag2 `.db3`) read by the CLI and by the page's reading path: the same channels and the
/// same analysis, and for each bad file (cut, no IMU topic, no gyro, a bad `.npy` header)
/// the same error.
#[test]
fn every_format_reads_alike_in_the_cli_and_the_page() {
    let logs = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/logs");
    let dir = std::env::temp_dir().join(format!("gyroarray-formats-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let options = |rate: Value, topics: &str| {
        json!({"name": "f", "rate_hz": rate, "drop_rows": false, "columns": "", "units": "",
            "topics": topics, "typed_rrw": null, "sqrt_q_omega": DEFAULT_SQRT_Q_OMEGA_DEG_H_RT_S})
    };
    let good = [
        "euroc_imu0.csv",
        "numpy_savetxt.txt",
        "pandas_quoted.csv",
        "rosbags_ros1_none.bag",
        "rosbags_ros1_bz2.bag",
        "rosbags_ros1_lz4.bag",
        "rosbags_ros2_none.mcap",
        "mcap_ros2_none.mcap",
        "mcap_ros2_zstd.mcap",
        "mcap_ros2_lz4.mcap",
        "px4_sample_log_small.ulg",
        "rosbags_ros2_v8.db3",
        "sqlite3_humble_small_zstd.db3",
        // Refused as they are, or asking which of two IMU topics.
        "rosbags_ros1_no_imu.bag",
        "pyulog_no_gyro.ulg",
        "rosbags_ros2_static_two_imus.mcap",
    ];
    for file in good {
        same_reading(&logs.join(file), &[], &options(Value::Null, ""));
    }
    // Topics chosen: one of two, one that is not there, one of a zstd MCAP's two.
    for (file, topic) in [
        ("rosbags_ros2_static_two_imus.mcap", "/imu0"),
        ("rosbags_ros2_static_two_imus.mcap", "/imu9"),
        ("rosbags_ros2_zstd.mcap", "/imu1"),
    ] {
        let args = ["--topic", topic];
        same_reading(&logs.join(file), &args, &options(Value::Null, topic));
    }
    let npy_path = dir.join("walk.npy");
    std::fs::write(&npy_path, npy(4000)).unwrap();
    same_reading(&npy_path, &["--rate", "100"], &options(json!(100.0), ""));
    // Bad files: every binary format cut in half, and an `.npy` with a dtype it does not read.
    let cut = [
        "rosbags_ros1_none.bag",
        "rosbags_ros2_zstd.mcap",
        "mcap_ros2_lz4.mcap",
        "px4_sample_log_small.ulg",
        "rosbags_ros2_v8.db3",
    ];
    for file in cut {
        let bytes = std::fs::read(logs.join(file)).unwrap();
        let path = dir.join(format!("cut_{file}"));
        std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
        same_reading(&path, &[], &options(Value::Null, ""));
    }
    let bad_npy = dir.join("bad.npy");
    let bytes = npy(10);
    let at = bytes.windows(3).position(|w| w == b"<f8").unwrap();
    let mut bad = bytes.clone();
    bad[at..at + 3].copy_from_slice(b"<c8");
    std::fs::write(&bad_npy, bad).unwrap();
    same_reading(&bad_npy, &["--rate", "100"], &options(json!(100.0), ""));
    std::fs::remove_dir_all(&dir).unwrap();
}
