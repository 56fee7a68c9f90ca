//! Reading gyro records from CSV (EuRoC among them), `.npy`, ROS bag, MCAP or ULog files, with the options every
//! command that takes DATA shares, and the summary of what was read on stderr.

use std::fs::File;
use std::io::{BufReader, IsTerminal, Read, Seek, SeekFrom};
use std::path::Path;
use std::time::{Duration, Instant};

use gyroarray::format::Surface;
use gyroarray::io::choose::ColumnChoice;
use gyroarray::io::csv::ByteSource;
use gyroarray::io::input::{self, LoadFromError, LoadOptions};
use gyroarray::io::log::{Sensor, Unit};
use gyroarray::io::options::TopicChoice;
use gyroarray::io::report::ReadReport;
use gyroarray::model::ArrayModel;
use gyroarray::record::Record;

/// How to read DATA, shared by every command that takes it.
#[derive(clap::Args, Clone, Debug, Default)]
pub(crate) struct ReadArgs {
    /// The channels that form the array: names or 1-based numbers (as the summary on stderr
    /// lists them), comma-separated. Default: one IMU's gyro channels, or the first axis of
    /// each IMU when the file holds several (see README, "Your logs").
    #[arg(long, value_parser = parse_columns)]
    pub columns: Option<ColumnChoice>,
    /// The unit of the chosen gyro channels, overriding the file: deg/s, rad/s or mdps.
    #[arg(long, value_parser = parse_unit)]
    pub units: Option<Unit>,
    /// Leave out rows holding NaN or infinity, and rows whose time does not increase; they
    /// are listed on stderr.
    #[arg(long)]
    pub drop_rows: bool,
    /// ROS bags and MCAP: the IMU topics to read, comma-separated (default: the only one).
    /// ULog: messages (sensor_gyro, every instance) or instances (sensor_gyro[1]); default all.
    #[arg(long)]
    pub topic: Option<String>,
}

fn parse_columns(s: &str) -> Result<ColumnChoice, String> {
    s.parse()
}

fn parse_unit(s: &str) -> Result<Unit, String> {
    s.parse()
}

/// A record and what was read.
pub(crate) struct Data {
    /// The record (°/s).
    pub record: Record,
    /// What was read (already printed on stderr).
    pub report: ReadReport,
}

/// Reads `path` through `gyroarray::io::input::read`, a piece at a time, never whole. The
/// rate is the file's time, else `rate`, else `fallback` (e.g. the config's rate). Errors
/// name the file ([`message`]). What was read is printed on stderr, one `path: …` line per
/// item.
pub(crate) fn load_record(
    path: &Path,
    rate: Option<f64>,
    fallback: Option<f64>,
    read: &ReadArgs,
) -> Result<Data, String> {
    let loaded = load_quietly(path, rate, fallback, read)?;
    for line in loaded.report.lines() {
        eprintln!("{}: {}", path.display(), Surface::Cli.render(&line));
    }
    Ok(loaded)
}

/// [`load_record`] without the summary on stderr.
pub(crate) fn load_quietly(
    path: &Path,
    rate: Option<f64>,
    fallback: Option<f64>,
    read: &ReadArgs,
) -> Result<Data, String> {
    load_as(path, rate, fallback, read, Sensor::Gyro)
}

/// [`load_quietly`] of the channels of `sensor` (accelerometers in m/s²).
pub(crate) fn load_as(
    path: &Path,
    rate: Option<f64>,
    fallback: Option<f64>,
    read: &ReadArgs,
    sensor: Sensor,
) -> Result<Data, String> {
    let mut file = File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let opts = LoadOptions {
        fallback_rate_hz: fallback,
        columns: read.columns.clone().unwrap_or_default(),
        units: read.units,
        topics: read
            .topic
            .as_deref()
            .map_or(TopicChoice::Default, TopicChoice::from_list),
        sensor,
        ..LoadOptions::new(rate, gyroarray::model::MAX_RECORD_VALUES).dropping_rows(read.drop_rows)
    };
    input::read(&mut FileBytes(&mut file), &opts)
        .map(|l| Data {
            record: l.record,
            report: l.report,
        })
        .map_err(|e| message(path, &e))
}

/// Why `path` could not be read, in the CLI's words: the core's message after the file's
/// name, and the flag that gives a rate where one would mend it.
pub(crate) fn message(path: &Path, e: &LoadFromError) -> String {
    match e {
        LoadFromError::File(e) if e.wants_rate() => {
            format!(
                "{}: the file stores no time; give --rate HZ",
                path.display()
            )
        }
        e => format!("{}: {e}", path.display()),
    }
}

/// Checks that the record read from `path` is the array `model` describes: as many gyros,
/// and the filter's sample rate.
pub(crate) fn check_fits(path: &Path, rec: &Record, model: &ArrayModel) -> Result<(), String> {
    if rec.gyros() != model.gyros() {
        return Err(format!(
            "{}: has {} gyro columns but the config describes {} gyros",
            path.display(),
            rec.gyros(),
            model.gyros()
        ));
    }
    let (got, want) = (rec.sample_rate_hz(), model.sample_rate_hz());
    if (got - want).abs() > 1e-6 * want {
        return Err(format!(
            "{}: sampled at {got} Hz but the config's filter is for {want} Hz",
            path.display()
        ));
    }
    Ok(())
}

/// A file read from its start on each pass, 1 MiB at a time ([`Progress`] to a terminal).
struct FileBytes<'a>(&'a mut File);

impl ByteSource for FileBytes<'_> {
    fn open(&mut self) -> std::io::Result<Box<dyn Read + '_>> {
        self.0.seek(SeekFrom::Start(0))?;
        let total = self.size_hint().unwrap_or(0);
        let file = BufReader::with_capacity(1 << 20, &mut *self.0);
        Ok(if std::io::stderr().is_terminal() {
            Box::new(Progress::new(file, total))
        } else {
            Box::new(file)
        })
    }

    fn size_hint(&self) -> Option<u64> {
        self.0.metadata().ok().map(|m| m.len())
    }
}

/// A pass over a file showing bytes read, rate and time left on stderr (≤ 4/s after 0.5 s).
struct Progress<R> {
    inner: R,
    read: u64,
    total: u64,
    start: Instant,
    shown: Option<Instant>,
}

impl<R> Progress<R> {
    fn new(inner: R, total: u64) -> Self {
        Progress {
            inner,
            read: 0,
            total,
            start: Instant::now(),
            shown: None,
        }
    }

    fn clear(&mut self) {
        if self.shown.take().is_some() {
            eprint!("\r\x1b[K");
        }
    }
}

impl<R: Read> Read for Progress<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        if n == 0 {
            self.clear();
            return Ok(0);
        }
        self.read += n as u64;
        let now = Instant::now();
        let due = match self.shown {
            None => now - self.start >= Duration::from_millis(500),
            Some(t) => now - t >= Duration::from_millis(250),
        };
        if due {
            self.shown = Some(now);
            eprint!(
                "\r{}\x1b[K",
                gyroarray::format::progress(
                    self.read,
                    self.total,
                    (now - self.start).as_secs_f64()
                )
            );
        }
        Ok(n)
    }
}

impl<R> Drop for Progress<R> {
    fn drop(&mut self) {
        self.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gyroarray::io::csv::to_csv;
    use gyroarray::io::input::load;
    use gyroarray::model::MAX_RECORD_VALUES;
    use gyroarray::record::Record;

    #[test]
    fn progress_passes_the_bytes_through() {
        let bytes: Vec<u8> = (0..100_000u32).map(|i| (i % 251) as u8).collect();
        let mut out = Vec::new();
        Progress::new(&bytes[..], bytes.len() as u64)
            .read_to_end(&mut out)
            .unwrap();
        assert_eq!(out, bytes);
    }

    /// The whole file through `input::load`: what the streaming `load_record` must give.
    fn whole(path: &Path, bytes: &[u8], rate: Option<f64>) -> Result<Record, String> {
        let opts = LoadOptions::new(rate, gyroarray::model::MAX_RECORD_VALUES);
        load(bytes, &opts)
            .map(|l| l.record)
            .map_err(|e| message(path, &LoadFromError::File(e)))
    }

    /// Every bad-input case of the corpus, and files with the line-end, BOM, comment and
    /// UTF-8 details a line-by-line reader could get wrong: the same record or the same
    /// message as the whole file read at once.
    #[test]
    fn a_file_read_line_by_line_reads_as_the_whole_file() {
        let dir = std::env::temp_dir().join(format!("gyroarray-data-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let rec = Record::new(
            4.0,
            vec!["a".into(), "b".into()],
            vec![vec![0.5, -1.25, 3.0, 1e-9], vec![2.0, 2.5, -0.0, 7.0]],
        )
        .and_then(|r| r.with_true_rate(vec![0.0, 0.1, 0.2, 0.3]))
        .unwrap();
        let written = to_csv(&rec);
        let mut cases: Vec<(String, Vec<u8>, Option<f64>)> = gyroarray_tests::bad_inputs::REFUSED
            .iter()
            .map(|&(what, bytes, rate, _)| (what.to_string(), bytes.to_vec(), rate))
            .collect();
        let extra: [(&str, &[u8], Option<f64>); 12] = [
            ("written csv", written.as_bytes(), None),
            ("no final newline", b"a\n1\n2\n3", Some(1.0)),
            (
                "crlf and bom",
                b"\xef\xbb\xbftime_s,g\r\n0,1\r\n0.5,2\r\n",
                None,
            ),
            (
                "comments and blanks",
                b"# c\n\na;b\n1;2\n\n# x\n3;4\n",
                Some(2.0),
            ),
            ("bom only", b"\xef\xbb\xbf", Some(1.0)),
            ("bad utf-8 on line 3", b"a\n1\n\xff2\n3\n", Some(1.0)),
            (
                "bad utf-8 after a bad row",
                b"a\n1\nx\n3\n\xc3\n",
                Some(1.0),
            ),
            (
                "split sequence at a line end",
                b"a\n1\n\xe2\x82\n3\n",
                Some(1.0),
            ),
            ("bad field on the last line", b"a,b\n1,2\n3,oops", Some(1.0)),
            ("time gap", b"time_s,g\n0,1\n1,2\n3,3\n4,4\n", None),
            (
                "npy",
                include_bytes!("../../tests/fixtures/npy/c_order_5x3.npy"),
                Some(10.0),
            ),
            ("no rate for a csv", b"a\n1\n2\n", None),
        ];
        cases.extend(
            extra
                .iter()
                .map(|&(w, b, r)| (w.to_string(), b.to_vec(), r)),
        );
        for (i, (what, bytes, rate)) in cases.iter().enumerate() {
            let path = dir.join(format!("case{i}"));
            std::fs::write(&path, bytes).unwrap();
            assert_eq!(
                load_quietly(&path, *rate, None, &ReadArgs::default()).map(|d| d.record),
                whole(&path, bytes, *rate),
                "{what}"
            );
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Every fixture (CSV variants, EuRoC, `.npy`, ROS 1 bags, MCAP plain, zstd and lz4,
    /// ULog; their notes and expected outputs as files that are no log) and every refused case
    /// of the corpus, with and without a rate or a topic: the CLI's read and the page's (its options
    /// through `gyroarray_web::data_options` into the same reader) give the same record and
    /// report, or the same error.
    #[test]
    fn the_cli_and_the_page_read_every_file_alike() {
        use gyroarray_web::data_options::DataOptions;
        let dir = std::env::temp_dir().join(format!("gyroarray-alike-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures");
        let mut files: Vec<(String, Vec<u8>)> = ["logs", "npy"]
            .iter()
            .flat_map(|d| std::fs::read_dir(fixtures.join(d)).unwrap())
            .map(|e| e.unwrap().path())
            .map(|p| {
                (
                    p.file_name().unwrap().to_string_lossy().into(),
                    std::fs::read(&p).unwrap(),
                )
            })
            .collect();
        files.extend(
            gyroarray_tests::bad_inputs::REFUSED
                .iter()
                .map(|&(what, bytes, _, _)| (what.to_string(), bytes.to_vec())),
        );
        let (mut read, mut refusals) = (std::collections::BTreeSet::new(), Vec::new());
        for (i, (what, bytes)) in files.iter().enumerate() {
            let path = dir.join(format!("file{i}"));
            std::fs::write(&path, bytes).unwrap();
            for (rate, topic) in [
                (None, ""),
                (Some(200.0), ""),
                (None, "/imu0"),
                (None, "sensor_combined"),
            ] {
                let args = ReadArgs {
                    topic: Some(topic.into()).filter(|t: &String| !t.is_empty()),
                    ..ReadArgs::default()
                };
                let cli = load_quietly(&path, rate, None, &args);
                let options = DataOptions {
                    name: what.clone(),
                    rate_hz: rate,
                    drop_rows: false,
                    sqrt_q_omega: Some(1.0),
                    columns: String::new(),
                    units: String::new(),
                    typed_rrw: None,
                    topics: topic.into(),
                    tau_min: None,
                    tau_max: None,
                };
                let opts = options.load_options().unwrap();
                match (cli, input::read(&mut &bytes[..], &opts)) {
                    (Ok(c), Ok(p)) => {
                        assert_eq!((c.record, c.report), (p.record, p.report), "{what}");
                        read.insert(what.as_str());
                    }
                    (Err(c), Err(p)) => {
                        assert_eq!(c, message(&path, &p), "{what}");
                        refusals.push((what.clone(), c));
                    }
                    (c, p) => panic!(
                        "{what}, rate {rate:?}, topic {topic:?}: the CLI {:?}, the page {:?}",
                        c.map(|d| d.report.lines()),
                        p.map(|l| l.report.lines())
                    ),
                }
            }
        }
        // Every fixture log reads (each format and compression, both paths) or is refused for
        // the reason it was made for: a decoder broken on both sides must not pass as "refused
        // alike". The fixtures with an infinite sample are refused only after every message was
        // decompressed and decoded.
        let refused_for = [
            ("mcap_imu_json.mcap", "'json' encoding"),
            ("mcap_ros2_lz4.mcap", "/imu/data:z[0] = inf"),
            ("mcap_ros2_none.mcap", "/imu/data:z[0] = inf"),
            ("mcap_ros2_zstd.mcap", "/imu/data:z[0] = inf"),
            ("rosbags_ros2_none.mcap", "/imu/data:z[0] = inf"),
            ("rosbags_ros2_zstd.mcap", "/imu0:z[0] = inf"),
            ("rosbags_ros1_bz2.bag", "/imu/data:z[0] = inf"),
            ("rosbags_ros1_lz4.bag", "/imu/data:z[0] = inf"),
            ("rosbags_ros1_none.bag", "/imu/data:z[0] = inf"),
            ("rosbags_ros1_two_imus.bag", "/imu0:z[0] = inf"),
            ("rosbags_ros1_no_imu.bag", "no IMU topic"),
            ("pyulog_no_gyro.ulg", "no gyro data"),
            ("nan_4x2.npy", "is NaN or infinite"),
            ("int64_3.npy", "'<i8' is not supported"),
            ("channels_by_samples.npy", "save the transpose"),
            ("three_d.npy", "dimensions"),
            ("truncated.npy", "truncated"),
        ];
        let sidecar = |f: &str| {
            [".json", ".expected", ".md", ".py"]
                .iter()
                .any(|s| f.ends_with(s))
        };
        for (f, _) in &files[..files.len() - gyroarray_tests::bad_inputs::REFUSED.len()] {
            if sidecar(f) {
                continue;
            }
            match refused_for.iter().find(|(name, _)| name == f) {
                Some((_, why)) => assert!(
                    !read.contains(f.as_str())
                        && refusals.iter().any(|(w, m)| w == f && m.contains(why)),
                    "{f} was not refused for '{why}': {:?}",
                    refusals.iter().filter(|(w, _)| w == f).collect::<Vec<_>>()
                ),
                None => assert!(
                    read.contains(f.as_str()),
                    "{f} was not read; read: {read:?}"
                ),
            }
        }
        assert!(
            refusals.len() > gyroarray_tests::bad_inputs::REFUSED.len(),
            "{} refused",
            refusals.len()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// An `.npy` file (version 1.0, dict padded as NumPy pads it) of `values` in file order.
    fn npy(descr: &str, fortran: bool, shape: &str, values: &[f64]) -> Vec<u8> {
        let order = if fortran { "True" } else { "False" };
        let mut header =
            format!("{{'descr': '{descr}', 'fortran_order': {order}, 'shape': {shape}, }}");
        while (10 + header.len() + 1) % 64 != 0 {
            header.push(' ');
        }
        header.push('\n');
        let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
        bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
        bytes.extend_from_slice(header.as_bytes());
        for &v in values {
            match descr {
                "<f4" => bytes.extend_from_slice(&(v as f32).to_le_bytes()),
                ">f8" => bytes.extend_from_slice(&v.to_be_bytes()),
                _ => bytes.extend_from_slice(&v.to_le_bytes()),
            }
        }
        bytes
    }

    /// The NumPy fixtures and generated files (many read buffers long, cut, too long, with
    /// NaNs, too large, a header calling for far more than the file holds), at a given, a
    /// missing, a fallback and a refused rate: the same record or the same message as the
    /// whole file read at once.
    #[test]
    fn an_npy_file_read_a_piece_at_a_time_reads_as_the_whole_file() {
        let dir = std::env::temp_dir().join(format!("gyroarray-npy-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let fixtures = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/npy");
        let mut cases: Vec<(String, Vec<u8>)> = std::fs::read_dir(&fixtures)
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|x| x == "npy"))
            .map(|p| (p.display().to_string(), std::fs::read(&p).unwrap()))
            .collect();
        assert!(cases.len() >= 11, "{} fixtures", cases.len());
        for (descr, fortran, rows, cols) in [
            ("<f8", false, 100_003, 3),
            ("<f4", true, 50_001, 2),
            (">f8", false, 20_000, 5),
        ] {
            let what = format!("{descr} fortran {fortran} {rows}x{cols}");
            let shape = format!("({rows}, {cols})");
            let mut values: Vec<f64> = (0..rows * cols).map(|i| i as f64 * 0.01 - 7.0).collect();
            // Independently of `gyroarray::io::npy`: the values as written, channel by channel.
            let at = |c: usize, r: usize| if fortran { c * rows + r } else { r * cols + c };
            let widen = |v: f64| {
                if descr == "<f4" {
                    f64::from(v as f32)
                } else {
                    v
                }
            };
            let channels = |values: &[f64]| -> Vec<Vec<f64>> {
                (0..cols)
                    .map(|c| (0..rows).map(|r| widen(values[at(c, r)])).collect())
                    .collect()
            };
            let good = npy(descr, fortran, &shape, &values);
            let path = dir.join("known.npy");
            std::fs::write(&path, &good).unwrap();
            let rec = load_quietly(&path, Some(200.0), None, &ReadArgs::default())
                .unwrap()
                .record;
            assert_eq!(rec.channels(), channels(&values), "{what}");
            let header = good.len() - values.len() * if descr == "<f4" { 4 } else { 8 };
            cases.push((what.clone(), good.clone()));
            cases.push((format!("{what} cut"), good[..good.len() - 1].to_vec()));
            cases.push((format!("{what} header only"), good[..header].to_vec()));
            cases.push((format!("{what} +1"), [good.as_slice(), &[0]].concat()));
            cases.push((
                format!("{what} +70000"),
                [good.as_slice(), &[1; 70_000]].concat(),
            ));
            values[rows * cols - 1] = f64::NAN;
            values[rows * cols / 2 + 777] = f64::INFINITY;
            let bad = npy(descr, fortran, &shape, &values);
            let split = channels(&values);
            let (c, r) = (0..cols)
                .flat_map(|c| (0..rows).map(move |r| (c, r)))
                .find(|&(c, r)| !split[c][r].is_finite())
                .unwrap();
            std::fs::write(&path, &bad).unwrap();
            assert_eq!(
                load_quietly(&path, Some(200.0), None, &ReadArgs::default()).map(|d| d.record),
                Err(format!(
                    "{}: npy data: sample {} of channel {} is NaN or infinite; remove or repair it",
                    path.display(),
                    r + 1,
                    c + 1
                )),
                "{what}"
            );
            cases.push((format!("{what} NaN"), bad.clone()));
            cases.push((format!("{what} NaN cut"), bad[..bad.len() - 5].to_vec()));
        }
        let max = MAX_RECORD_VALUES;
        cases.push((
            "too large".into(),
            npy("<f8", false, &format!("({}, 2)", max / 2 + 1), &[]),
        ));
        cases.push((
            "a huge claim".into(),
            npy("<f8", true, &format!("({}, 64)", max / 64), &[1.0; 9]),
        ));
        for (i, (what, bytes)) in cases.iter().enumerate() {
            let path = dir.join(format!("npy{i}"));
            std::fs::write(&path, bytes).unwrap();
            for rate in [Some(200.0), None, Some(0.0), Some(-1.0)] {
                assert_eq!(
                    load_quietly(&path, rate, None, &ReadArgs::default()).map(|d| d.record),
                    whole(&path, bytes, rate),
                    "{what}, rate {rate:?}"
                );
            }
            assert_eq!(
                load_quietly(&path, None, Some(50.0), &ReadArgs::default()).map(|d| d.record),
                whole(&path, bytes, Some(50.0)),
                "{what}, fallback rate"
            );
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
