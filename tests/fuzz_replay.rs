//! Replays the fuzz corpora and crash artifacts (`tests/fuzz/corpus/<target>/`,
//! `tests/fuzz/artifacts/<target>/`) through the same checks as the fuzz targets, on stable
//! and without libFuzzer, so a regression on any saved input fails `cargo test`. Crashes
//! not fixed yet are listed in `tests/fuzz/artifacts/OPEN` (see [`open_artifacts`]).
//!
//! `cargo test -p gyroarray-tests --test fuzz_replay -- --ignored write_seeds` rewrites the
//! seed files from the project's own inputs (see [`write_seeds`]); `cargo fuzz cmin` then
//! folds them into the corpus.

use std::fs;
use std::panic::{self, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use gyroarray::model::config::ArrayConfig;
use gyroarray::record::Record;

#[path = "src/fuzz_checks.rs"]
mod fuzz_checks;

use fuzz_checks::{LIMITS, RATES_HZ, TARGETS};

fn fuzz_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz")
}

/// Files directly in `dir`, sorted; none when it does not exist.
fn files(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut out: Vec<PathBuf> = entries
        .map(|e| e.expect("a readable directory entry").path())
        .filter(|p| p.is_file())
        .collect();
    out.sort();
    out
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "a panic without a message".into())
}

/// Crash artifacts not fixed yet: `<target>/<file>` per line in `tests/fuzz/artifacts/OPEN`
/// (`#` starts a comment). They are run and reported, but only fail the test once removed
/// from the list, which is the step that marks the bug fixed.
fn open_artifacts(root: &Path) -> Vec<String> {
    fs::read_to_string(root.join("artifacts/OPEN"))
        .unwrap_or_default()
        .lines()
        .map(|l| l.split('#').next().unwrap_or("").trim().to_string())
        .filter(|l| !l.is_empty())
        .collect()
}

#[test]
fn corpora_and_artifacts_keep_the_invariants() {
    let root = fuzz_dir();
    for kind in ["corpus", "artifacts"] {
        for dir in files_or_dirs(&root.join(kind)) {
            let name = dir.file_name().unwrap().to_string_lossy().into_owned();
            assert!(
                TARGETS.iter().any(|(t, _)| *t == name),
                "{}: no fuzz target of that name",
                dir.display()
            );
        }
    }
    let open = open_artifacts(&root);
    // Silence the default hook while inputs run; failures are listed at the end.
    let hook = panic::take_hook();
    panic::set_hook(Box::new(|_| {}));
    let mut failures = Vec::new();
    let mut count = 0;
    for (target, check) in TARGETS {
        for kind in ["corpus", "artifacts"] {
            for file in files(&root.join(kind).join(target)) {
                let data = fs::read(&file).expect("a readable input");
                count += 1;
                let name = format!("{target}/{}", file.file_name().unwrap().to_string_lossy());
                let known = kind == "artifacts" && open.contains(&name);
                match panic::catch_unwind(AssertUnwindSafe(|| check(&data))) {
                    Err(p) if known => eprintln!("open bug {name}: {}", panic_message(&*p)),
                    Err(p) => failures.push(format!("{}: {}", file.display(), panic_message(&*p))),
                    Ok(()) if known => {
                        eprintln!("{name} passes now: remove it from artifacts/OPEN")
                    }
                    Ok(()) => {}
                }
            }
        }
    }
    panic::set_hook(hook);
    assert!(count > 0, "no corpus found under {}", root.display());
    assert!(
        failures.is_empty(),
        "{} of {count} fuzz inputs fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

fn files_or_dirs(dir: &Path) -> Vec<PathBuf> {
    fs::read_dir(dir)
        .map(|it| {
            it.map(|e| e.expect("a readable directory entry").path())
                .filter(|p| p.is_dir())
                .collect()
        })
        .unwrap_or_default()
}

fn index<T: PartialEq + Copy>(table: &[T], value: T) -> u8 {
    table
        .iter()
        .position(|&v| v == value)
        .expect("in the table") as u8
}

/// The CSV texts of the reader's unit tests (core/src/csv/read.rs), with the rate each used.
const CSV_CASES: &[(&str, Option<f64>)] = &[
    ("time_s;gyro_a\n0;0.5\n0.5;0.25\n1;1\n", None),
    ("\u{feff}a;b\r\n1;2\r\n3;4\r\n", Some(5.0)),
    ("# logged by hand\na\tb\n1\t2\n\n3\t4\n", Some(5.0)),
    ("a   b\n 1  2\n3 4\n", Some(5.0)),
    ("1,2\n3,4\n", Some(5.0)),
    ("time_s,g\n0,1\n0.1,x1\n", None),
    ("time_s,g\n0,1\n0.1,NaN\n", None),
    ("a,b\n1,2\n3\n", Some(1.0)),
    ("a,b\n1,2\n3,4\n", None),
    ("\n\n", None),
    ("a\n1\n", Some(1.0)),
    ("t,g\n0,1\n0.1,1\n0.3,1\n0.4,1\n", None),
    ("t,g\n0,1\n0.1,1\n0.1,1\n", None),
    ("\"t\",\"g\",\"true_rate\"\n0,\"1\",2\n0.1,1,2\n", None),
];

/// The seeds: CSV texts of the unit tests and of written records, the `.npy` fixtures, the
/// bad-config table, the presets, a small simulated config as JSON, and the small binary log
/// fixtures.
#[test]
#[ignore = "writes files; run by hand to refresh the seeds"]
fn write_seeds() {
    let root = fuzz_dir().join("corpus");
    let write = |target: &str, name: &str, bytes: Vec<u8>| {
        let dir = root.join(target);
        fs::create_dir_all(&dir).unwrap();
        fs::write(dir.join(format!("seed-{name}")), bytes).unwrap();
    };
    let auto = 0u8;
    let default_limit = index(&LIMITS, gyroarray::model::MAX_RECORD_VALUES);
    for (i, (text, rate)) in CSV_CASES.iter().enumerate() {
        let head = [auto, index(&RATES_HZ, *rate), default_limit];
        write(
            "fuzz_csv",
            &format!("unit-{i}"),
            [&head, text.as_bytes()].concat(),
        );
    }
    let small = gyroarray::io::csv::to_csv(
        &Record::new(
            200.0,
            gyroarray::record::default_names(2),
            vec![vec![0.1, -2.5e-7, 3.0], vec![1e10, 0.0, -0.0]],
        )
        .and_then(|r| r.with_true_rate(vec![0.0, 1.5, 2.0]))
        .unwrap(),
    );
    write(
        "fuzz_csv",
        "written",
        [&[auto, 0, 4][..], small.as_bytes()].concat(),
    );
    let cfg = ArrayConfig::from_json(
        r#"{"sample_rate_hz": 10, "duration_s": 2, "gyros": 3, "arw_deg_rt_h": 1,
            "rrw_deg_h_rt_h": 600, "rrw_correlation": 0.2, "quantization_deg_s": 0.001,
            "input": {"kind": "sine", "amplitude_deg_s": 1, "frequency_hz": 1}}"#,
    )
    .unwrap();
    let sim = gyroarray::io::csv::to_csv(&gyroarray::sim::simulate(&cfg.validate().unwrap()));
    write(
        "fuzz_csv",
        "simulated",
        [&[auto, 0, 0][..], sim.as_bytes()].concat(),
    );

    let npy = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/npy");
    for file in files(&npy)
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "npy"))
    {
        let name = file.file_stem().unwrap().to_string_lossy().into_owned();
        let head = [index(&RATES_HZ, Some(200.0)), index(&LIMITS, usize::MAX)];
        write(
            "fuzz_npy",
            &name,
            [&head[..], &fs::read(&file).unwrap()].concat(),
        );
    }

    let json = |text: &str| [&[0u8, 0][..], text.as_bytes()].concat();
    for (i, (members, _, _)) in gyroarray_tests::bad_configs::CASES.iter().enumerate() {
        write(
            "fuzz_config",
            &format!("bad-{i}"),
            json(&gyroarray_tests::bad_configs::case_json(members)),
        );
    }
    for &preset in <gyroarray::model::presets::Preset as gyroarray::Catalogue>::ALL {
        let config = preset.config().to_json();
        write("fuzz_config", &format!("preset-{preset}"), json(&config));
    }
    // NBS14 (the Allan module's doc example) and a simulated gyro, as raw f64 samples.
    let nbs14 = [
        892.0, 809.0, 823.0, 798.0, 671.0, 644.0, 883.0, 903.0, 677.0,
    ];
    let simulated = gyroarray::sim::simulate(&cfg.validate().unwrap()).channels()[0].clone();
    for (name, tau0, y) in [("nbs14", 1.0, &nbs14[..]), ("simulated", 0.1, &simulated)] {
        for grid in 0..2u8 {
            let head = [index(&fuzz_checks::TAU0_S, tau0), grid, 0];
            let samples: Vec<u8> = y.iter().flat_map(|v| v.to_le_bytes()).collect();
            write(
                "fuzz_allan",
                &format!("{name}-{grid}"),
                [&head[..], &samples].concat(),
            );
        }
    }
    // The small binary log fixtures (default topics, no limit, pieces of 38 bytes), and the
    // first 16 KiB of the ULogs, cut at a message boundary (the 16-byte header, then u16 size,
    // u8 type, payload).
    let logs = Path::new(env!("CARGO_MANIFEST_DIR")).join("fixtures/logs");
    let head = [0u8, index(&LIMITS, usize::MAX), 1];
    let read = |name: &str| fs::read(logs.join(name)).unwrap();
    for (target, name) in [
        ("fuzz_mcap", "mcap_ros2_zstd.mcap"),
        ("fuzz_mcap", "mcap_ros2_lz4.mcap"),
        ("fuzz_mcap", "mcap_imu_json.mcap"),
        ("fuzz_db3", "sqlite3_humble_small_zstd.db3"),
        ("fuzz_rosbag", "rosbags_ros1_bz2.bag"),
        ("fuzz_rosbag", "rosbags_ros1_lz4.bag"),
        ("fuzz_rosbag", "rosbags_ros1_no_imu.bag"),
    ] {
        write(target, name, [&head[..], &read(name)].concat());
    }
    for name in ["pyulog_imus.ulg", "px4_sample_log_small.ulg"] {
        let bytes = read(name);
        let mut end = 16;
        while end + 3 <= bytes.len() {
            let next = end + 3 + usize::from(u16::from_le_bytes([bytes[end], bytes[end + 1]]));
            if next > 16 << 10 {
                break;
            }
            end = next;
        }
        write("fuzz_ulog", name, [&head[..], &bytes[..end]].concat());
    }
    // Simulated within the fuzz limit.
    let head = [0u8, index(&LIMITS, fuzz_checks::SIMULATE_MAX_VALUES)];
    write(
        "fuzz_config",
        "small",
        [&head[..], cfg.to_json().as_bytes()].concat(),
    );
}
