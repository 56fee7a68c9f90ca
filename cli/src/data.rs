//! Reading gyro records from CSV or `.npy` files.

use std::fs::File;
use std::io::{BufRead, BufReader, Read, Seek, SeekFrom};
use std::path::Path;

use gyroarray::csv::{CsvError, LineSource, LinesError};
use gyroarray::input::{load, load_csv_lines, LoadError, LoadOptions};
use gyroarray::record::Record;

/// Reads `path` (`.npy` by its magic number, else CSV). The rate is the CSV's time column,
/// else `rate`, else `fallback` (e.g. the config's rate). Errors name the file.
///
/// A CSV is read a line at a time, twice (rows counted, then parsed), so the text is never
/// held whole; an `.npy` file is read whole.
pub fn load_record(
    path: &Path,
    rate: Option<f64>,
    fallback: Option<f64>,
) -> Result<Record, String> {
    let name = path.display();
    let io = |e: std::io::Error| format!("{name}: {e}");
    let mut file = File::open(path).map_err(io)?;
    let mut opts = LoadOptions {
        sample_rate_hz: rate,
        non_finite: Default::default(),
        max_values: gyroarray::model::MAX_RECORD_VALUES,
    };
    let load_once = |opts: &LoadOptions, file: &mut File| -> Result<Record, Failure> {
        if is_npy(file).map_err(Failure::Io)? {
            let mut bytes = Vec::new();
            file.read_to_end(&mut bytes).map_err(Failure::Io)?;
            return load(&bytes, opts).map(|l| l.record).map_err(Failure::Load);
        }
        let mut lines = FileLines(BufReader::with_capacity(1 << 20, file));
        load_csv_lines(&mut lines, opts)
            .map(|l| l.record)
            .map_err(|e| match e {
                LinesError::Csv(e) => Failure::Load(LoadError::Csv(e)),
                LinesError::Source(e) => e,
            })
    };
    let no_rate = |e: &Failure| {
        matches!(
            e,
            Failure::Load(LoadError::NoRate | LoadError::Csv(CsvError::NoRate))
        )
    };
    let result = match load_once(&opts, &mut file) {
        Err(e) if no_rate(&e) && rate.is_none() && fallback.is_some() => {
            opts.sample_rate_hz = fallback;
            load_once(&opts, &mut file)
        }
        other => other,
    };
    result.map_err(|e| match e {
        e if no_rate(&e) => format!("{name}: the file stores no time; give --rate HZ"),
        Failure::Io(e) => io(e),
        Failure::Load(e) => format!("{name}: {e}"),
    })
}

/// Why a file could not be loaded.
enum Failure {
    Io(std::io::Error),
    Load(LoadError),
}

/// Whether `file` starts with the `.npy` magic number; leaves it at its start.
fn is_npy(file: &mut File) -> std::io::Result<bool> {
    const MAGIC: &[u8] = b"\x93NUMPY";
    file.seek(SeekFrom::Start(0))?;
    let mut head = Vec::with_capacity(MAGIC.len());
    file.by_ref()
        .take(MAGIC.len() as u64)
        .read_to_end(&mut head)?;
    file.seek(SeekFrom::Start(0))?;
    Ok(head == MAGIC)
}

/// A file's lines, read from its start on each pass; invalid UTF-8 is reported at the byte
/// offset of its first bad byte, as for a file read whole.
struct FileLines<'a>(BufReader<&'a mut File>);

impl LineSource for FileLines<'_> {
    type Error = Failure;

    fn each_line(
        &mut self,
        line: &mut dyn FnMut(&str) -> Result<(), CsvError>,
    ) -> Result<(), LinesError<Failure>> {
        let io = |e| LinesError::Source(Failure::Io(e));
        self.0.seek(SeekFrom::Start(0)).map_err(io)?;
        let mut buf = Vec::new();
        let mut offset = 0usize;
        loop {
            buf.clear();
            let n = self.0.read_until(b'\n', &mut buf).map_err(io)?;
            if n == 0 {
                return Ok(());
            }
            let ends_line = buf.last() == Some(&b'\n');
            let text = &buf[..buf.len() - usize::from(ends_line)];
            let text = std::str::from_utf8(text).map_err(|e| {
                LinesError::Source(Failure::Load(LoadError::NotText {
                    offset: offset + e.valid_up_to(),
                }))
            })?;
            line(text).map_err(LinesError::Csv)?;
            offset += n;
            if !ends_line {
                return Ok(());
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gyroarray::csv::{to_csv, NonFinite};
    use gyroarray::record::Record;

    /// What `load_record` gave before it streamed: the whole file through `input::load`.
    fn whole(path: &Path, bytes: &[u8], rate: Option<f64>) -> Result<Record, String> {
        let opts = LoadOptions {
            sample_rate_hz: rate,
            non_finite: NonFinite::Reject,
            max_values: gyroarray::model::MAX_RECORD_VALUES,
        };
        load(bytes, &opts).map(|l| l.record).map_err(|e| match e {
            LoadError::NoRate | LoadError::Csv(CsvError::NoRate) => {
                format!(
                    "{}: the file stores no time; give --rate HZ",
                    path.display()
                )
            }
            e => format!("{}: {e}", path.display()),
        })
    }

    /// Every bad-input case of the corpus, and files with the line-end, BOM, comment and
    /// UTF-8 details a line-by-line reader could get wrong: the same record or the same
    /// message as the whole file read at once.
    #[test]
    fn a_file_read_line_by_line_reads_as_the_whole_file() {
        let dir = std::env::temp_dir().join(format!("gyroarray-data-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let rec = Record {
            sample_rate_hz: 4.0,
            t0_s: 0.0,
            names: vec!["a".into(), "b".into()],
            channels: vec![vec![0.5, -1.25, 3.0, 1e-9], vec![2.0, 2.5, -0.0, 7.0]],
            true_rate: Some(vec![0.0, 0.1, 0.2, 0.3]),
        };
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
                load_record(&path, *rate, None),
                whole(&path, bytes, *rate),
                "{what}"
            );
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
