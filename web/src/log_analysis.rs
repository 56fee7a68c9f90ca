//! The page's analysis of a user's log file, native so its document can be compared with
//! the CLI's: what `analyseData` and `analyseFile` return, and the accelerometer record the
//! units passport pairs with the file's gyros.

use gyroarray::analysis::run::{self, ModelChoice};
use gyroarray::io::choose::{ColumnChoice, ColumnRef};
use gyroarray::io::csv::ByteSource;
use gyroarray::io::input::{self, LoadFromError, LoadOptions, Loaded};
use gyroarray::io::log::Sensor;
use gyroarray::model::config::sqrt_q_omega_or_default;
use gyroarray::passport::from_log;
use gyroarray::record::Record;

use crate::data_options::DataOptions;
use crate::refusal::Refusal;
use crate::views;

/// The page's analysis of the file in `source` (`analyseData`, `analyseFile`) with `options`
/// as JSON [`DataOptions`]; `on_read` is called once the record is read. An error is the
/// core's message, with the input at fault if there is one.
pub fn analyse_source<S: ByteSource>(
    source: &mut S,
    options: &str,
    on_read: impl FnOnce(),
) -> Result<String, Refusal> {
    let o = DataOptions::from_json(options)?;
    let opts = o.load_options()?;
    let mut loaded = match input::read(source, &opts) {
        Ok(loaded) => loaded,
        Err(LoadFromError::File(e)) => {
            return refused(&e, || input::csv_channels_from(source, &opts).ok())
        }
        Err(LoadFromError::Io(e)) => return Err(e.to_string().into()),
    };
    let accels = accel_record(&mut loaded, &opts, |a| {
        input::read(source, a).map_err(|e| e.to_string())
    });
    on_read();
    analysed(&o, &loaded, accels)
}

/// The analysis of a loaded file, as [`analyse_source`] returns it; `accels` is the file's
/// accelerometer record, for the passport ([`accel_record`]).
fn analysed(
    o: &DataOptions,
    loaded: &input::Loaded,
    accels: Result<Option<gyroarray::record::Record>, String>,
) -> Result<String, Refusal> {
    let record = &loaded.record;
    // The accelerometer's terms first, and its samples let go before the run.
    let accel = views::passport::log_accel(accels, record);
    let choice = ModelChoice::Identify {
        sqrt_q_omega_deg_h_rt_s: sqrt_q_omega_or_default(o.sqrt_q_omega),
        typed_rrw_deg_h_rt_h: o.typed_rrw,
    };
    let range = gyroarray::analysis::identify::TauRange {
        min_s: o.tau_min,
        max_s: o.tau_max,
    };
    let run = match run::analyse_in(record, choice, range) {
        Ok(run) => run,
        // The file was read but a channel cannot be analysed: its channels go back with the
        // error, so the page can list them to untick the one at fault (a constant channel,
        // say) instead of ending at the error.
        Err(e @ gyroarray::analysis::AnalysisError::Channel { .. }) => {
            let report = &loaded.report;
            return Ok(not_analysed(
                "analysis",
                &Refusal::new(e.kind(), &e),
                &report.notes,
                &report.channels,
                report.channel_rates(),
            ));
        }
        Err(e) => return Err(Refusal::new(e.kind(), e)),
    };
    let summary = views::data_summary(&o.name, loaded, &run);
    let mut view = views::page_view(record, run)?;
    view.passport = views::passport::of_log(&o.name, accel, &view.analysis);
    Ok(
        serde_json::json!({"view": view, "summary": summary, "read": loaded.report,
                          "lines": loaded.report.lines(),
                          "channels": loaded.report.channel_lines(),
                          "rates": loaded.report.channel_rates()})
        .to_string(),
    )
}

/// The answer to a file the reader refused: the topics to choose from ([`topic_question`]),
/// else, for an error another choice of channels can avoid (a bad value in a column, too
/// many values) and where `found()` gives the channels of a CSV's first lines, those with the
/// error ([`not_analysed`]), else the error.
fn refused(
    e: &input::LoadError,
    found: impl FnOnce() -> Option<Vec<gyroarray::io::report::ChannelFound>>,
) -> Result<String, Refusal> {
    use gyroarray::io::csv::CsvError;
    use input::LoadError;
    if let Some(question) = topic_question(e) {
        return Ok(question);
    }
    let choice_helps = matches!(
        e,
        LoadError::Csv(
            CsvError::NotANumber { .. }
                | CsvError::NotFinite { .. }
                | CsvError::TooLarge { .. }
                | CsvError::Record(_)
        )
    );
    match if choice_helps { found() } else { None } {
        Some(found) => {
            let rates = vec![None; found.len()];
            let error = Refusal::new(e.kind(), e);
            Ok(not_analysed("read", &error, &[], &found, rates))
        }
        None => Err(Refusal::new(e.kind(), e)),
    }
}

/// What the page shows when a file's channels cannot be analysed as chosen (one of them
/// cannot be analysed, or the CSV was refused at a value of one): JSON
/// `{"not_analysed": {"stage": "read" | "analysis", "message": the core's error, "kind": the
/// input at fault or null, "notes": the read's notes, "read": {"channels": [...]}, "channels": [...in words...], "rates": [...]}}`,
/// so it can list the channels found to untick the one at fault.
fn not_analysed(
    stage: &str,
    error: &Refusal,
    notes: &[String],
    found: &[gyroarray::io::report::ChannelFound],
    rates: Vec<Option<String>>,
) -> String {
    serde_json::json!({"not_analysed": {
        "stage": stage, "message": error.message, "kind": error.kind, "notes": notes,
        "read": {"channels": found},
        "channels": gyroarray::io::report::channel_lines(found), "rates": rates}})
    .to_string()
}

/// What the page asks when a bag holds several IMU topics and none was chosen, or a chosen
/// one is not there: JSON `{"choose_topics": {"message": the core's error, "topics": [{"name",
/// "messages"}…]}}` (`messages` null where the error does not count them), so the page can
/// list the topics to tick instead of ending at the error. `None` for every other error.
fn topic_question(e: &input::LoadError) -> Option<String> {
    use gyroarray::io::binlog::BinLogError;
    use input::LoadError;
    let topics: Vec<serde_json::Value> = match e {
        LoadError::Binary(BinLogError::SeveralTopics { topics, .. }) => topics
            .iter()
            .map(|(name, n)| serde_json::json!({"name": name, "messages": n}))
            .collect(),
        LoadError::Binary(BinLogError::NoSuchTopic { imu_topics, .. })
            if !imu_topics.is_empty() =>
        {
            imu_topics
                .iter()
                .map(|name| serde_json::json!({"name": name, "messages": null}))
                .collect()
        }
        _ => return None,
    };
    Some(
        serde_json::json!({"choose_topics": {"message": e.to_string(), "topics": topics}})
            .to_string(),
    )
}

/// The accelerometers on the axes of the gyros `loaded` read ([`from_log::accel_channels_for`]),
/// in m/s²: for one gyro, the one its pass read; else read again by `load`; `Ok(None)` when
/// the file lists none, so a gyro-only file is read once.
pub fn accel_record(
    loaded: &mut Loaded,
    opts: &LoadOptions,
    load: impl FnOnce(&LoadOptions) -> Result<Loaded, String>,
) -> Result<Option<Record>, String> {
    let gyros = loaded.record.names();
    let paired = loaded.accelerometers.take();
    if paired.is_some() && gyros.len() == 1 {
        return Ok(paired);
    }
    let names = from_log::accel_channels_for(&loaded.report.channels, gyros);
    if names.is_empty() {
        return Ok(None);
    }
    let accel = LoadOptions {
        sensor: Sensor::Accelerometer,
        columns: ColumnChoice::Listed(names.into_iter().map(ColumnRef::Name).collect()),
        units: None,
        with_accelerometers: false,
        ..opts.clone()
    };
    load(&accel).map(|l| Some(l.record))
}

#[cfg(test)]
mod tests {
    use super::*;
    use gyroarray::error_kind::ErrorKind;
    use gyroarray::Catalogue;

    /// The page's options for `name` with `extra` set (JSON [`DataOptions`]).
    fn options(name: &str, extra: serde_json::Value) -> String {
        let mut o = serde_json::json!({"name": name, "rate_hz": null, "drop_rows": false,
            "sqrt_q_omega": 11500.0, "columns": "", "units": "", "typed_rrw": null});
        o.as_object_mut()
            .unwrap()
            .extend(extra.as_object().unwrap().clone());
        o.to_string()
    }

    fn refusal_of(bytes: &[u8], name: &str, extra: serde_json::Value) -> Refusal {
        match analyse_source(&mut &bytes[..], &options(name, extra), || ()) {
            Ok(_) => panic!("{name} analysed"),
            Err(r) => r,
        }
    }

    fn refusal(fixture: &str, extra: serde_json::Value) -> Refusal {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/").to_string() + fixture;
        refusal_of(&std::fs::read(&path).unwrap(), fixture, extra)
    }

    /// A refusal names the input that mends it by kind (what the page puts the message
    /// beside); one no input mends names none.
    #[test]
    fn a_refusal_names_the_input_at_fault_by_kind() {
        let npy = "npy/c_order_5x3.npy";
        let r = refusal(npy, serde_json::json!({}));
        assert_eq!(r.kind, Some(ErrorKind::SampleRate), "{}", r.message);
        let euroc = "logs/euroc_imu0.csv";
        for (key, kind) in [
            ("tau_min", ErrorKind::TauMin),
            ("tau_max", ErrorKind::TauMax),
        ] {
            let r = refusal(euroc, serde_json::json!({key: -1.0}));
            assert_eq!(r.kind, Some(kind), "{}", r.message);
            assert!(r.message.starts_with(kind.name()), "{}", r.message);
        }
        // Neither .npy nor text: no input of the form mends it.
        let r = refusal_of(
            b"a\n\xff\xfe\n",
            "bad.csv",
            serde_json::json!({"rate_hz": 1.0}),
        );
        assert_eq!(r.kind, None, "{}", r.message);
    }

    /// A CSV of `rows` rows at 100 Hz: the time, then `gyro_k` (`header`'s names) from `f(row, k)`.
    fn csv(header: &str, rows: usize, f: impl Fn(usize, usize) -> f64) -> Vec<u8> {
        let n = header.split(',').count();
        let mut out = format!("time_s,{header}\n");
        for i in 0..rows {
            let row: Vec<String> = (0..n).map(|k| f(i, k).to_string()).collect();
            out += &format!("{},{}\n", i as f64 / 100.0, row.join(","));
        }
        out.into_bytes()
    }

    /// Every note and error the fixtures' logs and files made to raise each note give (the
    /// documents `analyseData` returns, and the messages it throws) reach the page in its
    /// words ([`crate::page`]): no CLI flag, no marker; and the actions were there to put.
    #[test]
    fn every_note_and_error_reaches_the_page_without_a_cli_flag() {
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/fixtures/logs");
        let mut files: Vec<(String, Vec<u8>)> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| {
                !matches!(
                    p.extension().and_then(|e| e.to_str()),
                    Some("json" | "md" | "py" | "expected")
                )
            })
            .map(|p| {
                (
                    p.file_name().unwrap().to_string_lossy().into(),
                    std::fs::read(&p).unwrap(),
                )
            })
            .collect();
        let noise = |i: usize, k: usize| (((i * 7919 + k * 104_729) % 1000) as f64 - 500.0) * 1e-3;
        files.extend([
            (
                "constant.csv".into(),
                csv(
                    "gyro_1,gyro_2",
                    400,
                    |i, k| if k == 1 { 2.5 } else { noise(i, k) },
                ),
            ),
            (
                "timelike.csv".into(),
                csv("gyro_1,gyro_2", 400, |i, k| {
                    if k == 1 {
                        i as f64
                    } else {
                        noise(i, k)
                    }
                }),
            ),
            (
                "huge.csv".into(),
                csv("gyro_1", 400, |i, k| noise(i, k) * 1e5),
            ),
            (
                "small.csv".into(),
                csv("gyro_1", 400, |i, k| noise(i, k) * 1e-2),
            ),
        ]);
        let mut raw = String::new();
        for (name, bytes) in &files {
            let text = match analyse_source(
                &mut &bytes[..],
                &options(name, serde_json::json!({})),
                || (),
            ) {
                Ok(doc) => doc,
                Err(r) => r.message,
            };
            let shown = crate::page(text.clone());
            let flag = shown
                .as_bytes()
                .windows(3)
                .position(|w| w.starts_with(b"--") && w[2].is_ascii_lowercase());
            if let Some(at) = flag {
                panic!(
                    "{name}: a flag on the page: …{}…",
                    &shown[at.saturating_sub(80)..(at + 40).min(shown.len())]
                );
            }
            assert!(!shown.contains('⟦'), "{name}: a marker left");
            raw += &text;
        }
        use gyroarray::format::Action as A;
        for action in [
            A::GiveUnit,
            A::SayRadS,
            A::CheckUnit,
            A::LeaveOut,
            A::ChooseChannels,
            A::ChooseOne,
            A::ChooseTopics,
        ] {
            assert!(
                raw.contains(&action.to_string()),
                "no {action:?} in the fixtures' notes"
            );
        }
        assert!(
            raw.contains("⟦FitFrom("),
            "no FitFrom in the fixtures' notes"
        );
    }
}
