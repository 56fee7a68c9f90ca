//! The record layer under the reader (RFC 4180 by the `csv` crate): the delimiter, the
//! first lines, comment and blank lines, fields as trimmed text, numbers with their line and
//! column.

use super::decimal::parse_f64;
use super::*;

/// The delimiter of the first content line: tab, else `;`, else `,`, whichever splits it as
/// the CSV parser reads it (so a `"` opens a quoted field only at a field's start, and one
/// inside a field, as in a unit `rate ["/s]`, is a character), else whitespace.
pub(super) fn detect(first: &str) -> Delimiter {
    let mut rec = csv::ByteRecord::new();
    [Delimiter::Tab, Delimiter::Semicolon, Delimiter::Comma]
        .into_iter()
        .find(|&d| {
            let mut r = csv_reader(first.as_bytes(), d);
            r.read_byte_record(&mut rec).is_ok_and(|_| rec.len() > 1)
        })
        .unwrap_or(Delimiter::Whitespace)
}

pub(super) fn is_number(text: &str) -> bool {
    parse_f64(text).is_some()
}

pub(super) fn number(text: &str, line: usize, column: usize) -> Result<f64, CsvError> {
    match parse_f64(text) {
        Some(v) if v.is_finite() => Ok(v),
        Some(_) => Err(CsvError::NotFinite { line, column }),
        None => Err(CsvError::NotANumber {
            line,
            column,
            text: text.chars().take(40).collect(),
        }),
    }
}

/// The first lines: the first non-blank one if it starts with `#`, and the first content
/// line (neither blank nor `#`).
pub(super) struct Peek {
    pub(super) hash_line: Option<String>,
    pub(super) content: Option<String>,
}

pub(super) fn peek<S: ByteSource>(src: &mut S) -> Result<Peek, ReadError> {
    let io = source_error;
    let mut r = BufReader::new(Utf8Checked::new(src.open().map_err(ReadError::Io)?));
    let (mut hash_line, mut first) = (None, true);
    let mut buf = Vec::new();
    loop {
        buf.clear();
        if r.read_until(b'\n', &mut buf).map_err(io)? == 0 {
            return Ok(Peek {
                hash_line,
                content: None,
            });
        }
        let line = String::from_utf8_lossy(&buf);
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(rest) = line.strip_prefix('#') {
            if std::mem::take(&mut first) {
                hash_line = Some(rest.to_string());
            }
            continue;
        }
        return Ok(Peek {
            hash_line,
            content: Some(line.to_string()),
        });
    }
}

/// A CSV reader of `delimiter` over `input` that skips a `#` at a record's first byte up to
/// the line end, quotes and all. The `csv` crate has no option for a `#` after spaces: [`keep`]
/// drops that record, right unless a field of it opens with a `"` (quoted past the line end).
pub(super) fn csv_reader<R: Read>(input: R, delimiter: Delimiter) -> csv::Reader<R> {
    csv::ReaderBuilder::new()
        .delimiter(delimiter.byte())
        .has_headers(false)
        .flexible(true)
        .comment(Some(b'#'))
        .from_reader(input)
}

/// `field` trimmed.
fn trimmed(field: &str) -> &str {
    // Most fields start and end with a visible ASCII byte: no character of theirs to trim
    // (every whitespace `str::trim` removes is a control, a space or non-ASCII).
    let visible = |b: Option<&u8>| b.is_some_and(|&b| b > b' ' && b < 0x7f);
    let bytes = field.as_bytes();
    if visible(bytes.first()) && visible(bytes.last()) {
        field
    } else {
        field.trim()
    }
}

/// A content record's fields, trimmed (and, for whitespace, without the empty ones), read
/// from the record where they lie.
pub(super) struct Row<'r> {
    record: &'r csv::StringRecord,
    /// The record's index of each field kept; `None`: every field (a delimiter other
    /// than whitespace).
    kept: Option<&'r [usize]>,
}

impl<'r> Row<'r> {
    /// How many fields.
    pub(super) fn len(&self) -> usize {
        self.kept.map_or(self.record.len(), <[usize]>::len)
    }

    /// Field `k` (0-based), trimmed.
    pub(super) fn get(&self, k: usize) -> &'r str {
        trimmed(&self.record[self.kept.map_or(k, |kept| kept[k])])
    }

    /// Every field, as owned text.
    pub(super) fn to_strings(&self) -> Vec<String> {
        (0..self.len()).map(|k| self.get(k).to_string()).collect()
    }
}

/// The fields of `record` (trimmed; for whitespace, the non-empty ones, their record
/// indices in `kept`).
fn row<'r>(
    record: &'r csv::StringRecord,
    delimiter: Delimiter,
    kept: &'r mut Vec<usize>,
) -> Row<'r> {
    if delimiter == Delimiter::Whitespace {
        kept.clear();
        kept.extend((0..record.len()).filter(|&i| !trimmed(&record[i]).is_empty()));
        Row {
            record,
            kept: Some(kept),
        }
    } else {
        Row { record, kept: None }
    }
}

/// [`row`], or `None` for a blank record or one whose first field starts with `#` (a
/// comment after spaces or tabs, which [`csv_reader`] does not skip).
fn keep<'r>(
    record: &'r csv::StringRecord,
    delimiter: Delimiter,
    kept: &'r mut Vec<usize>,
) -> Option<Row<'r>> {
    let row = row(record, delimiter, kept);
    let n = row.len();
    let first = (n > 0).then(|| row.get(0))?;
    (!((n == 1 && first.is_empty()) || first.starts_with('#'))).then_some(row)
}

/// Every content record of the source, in one pass: `f(line, byte, row)` with the record's
/// (last) 1-based line and the byte offset after it, in the file's order.
///
/// Natively, for a source of [`PARALLEL_FROM`] bytes or more, the records are split on this
/// thread and `f` runs on another, a batch of records behind (the two halves of the work
/// take about as long on a large CSV); the calls, their order and the first error are those
/// of the one-thread loop the page's WebAssembly runs.
pub(super) fn each_record<S: ByteSource>(
    src: &mut S,
    delimiter: Delimiter,
    f: impl FnMut(usize, u64, &Row<'_>) -> Result<(), CsvError> + Send,
) -> Result<(), ReadError> {
    let size = src.size_hint();
    let input = Utf8Checked::new(src.open().map_err(ReadError::Io)?);
    let mut reader = csv_reader(LineEnded::new(input), delimiter);
    #[cfg(not(target_arch = "wasm32"))]
    if size.is_some_and(|s| s >= PARALLEL_FROM) {
        return split_here_parse_there(&mut reader, delimiter, f);
    }
    #[cfg(target_arch = "wasm32")]
    let _ = size;
    one_thread(&mut reader, delimiter, f)
}

/// Sources from this size (bytes) are split and parsed on two threads (native builds).
#[cfg(not(target_arch = "wasm32"))]
pub(super) const PARALLEL_FROM: u64 = 4 << 20;

/// The next record into `record`: the reader's line and byte after it, or `None` at the end.
fn next_record<R: Read>(
    reader: &mut csv::Reader<R>,
    record: &mut csv::StringRecord,
) -> Result<Option<(usize, u64)>, ReadError> {
    let read = reader.read_record(record);
    after_read(reader, read)
}

/// [`next_record`] as bytes, unchecked: for a record checked later (on another thread).
#[cfg(not(target_arch = "wasm32"))]
fn next_byte_record<R: Read>(
    reader: &mut csv::Reader<R>,
    record: &mut csv::ByteRecord,
) -> Result<Option<(usize, u64)>, ReadError> {
    let read = reader.read_byte_record(record);
    after_read(reader, read)
}

/// The outcome of a read: the line and byte after the record, `None` at the end, or the
/// error as the reader's.
fn after_read<R: Read>(
    reader: &csv::Reader<R>,
    read: csv::Result<bool>,
) -> Result<Option<(usize, u64)>, ReadError> {
    match read {
        Ok(false) => Ok(None),
        // Every record ends with a line end: the reader is now on the next line. (A quoted
        // field across line ends names the record's last line.)
        Ok(true) => {
            let at = reader.position();
            Ok(Some((at.line() as usize - 1, at.byte())))
        }
        Err(e) => {
            let at = e.position().map_or(0, |p| p.byte() as usize);
            Err(match e.into_kind() {
                csv::ErrorKind::Io(e) => source_error(e),
                csv::ErrorKind::Utf8 { .. } => ReadError::File(CsvError::NotText { offset: at }),
                other => {
                    unreachable!("a flexible reader fails only on I/O or UTF-8: {other:?}")
                }
            })
        }
    }
}

fn one_thread<R: Read>(
    reader: &mut csv::Reader<R>,
    delimiter: Delimiter,
    mut f: impl FnMut(usize, u64, &Row<'_>) -> Result<(), CsvError>,
) -> Result<(), ReadError> {
    // Text records: each record is checked as UTF-8 once (it always is, behind
    // `Utf8Checked`), and its fields are borrowed as text.
    let mut record = csv::StringRecord::new();
    let mut kept = Vec::new();
    while let Some((line, byte)) = next_record(reader, &mut record)? {
        if let Some(row) = keep(&record, delimiter, &mut kept) {
            f(line, byte, &row)?;
        }
    }
    Ok(())
}

/// Records handed from the splitting thread to the parsing one at a time.
#[cfg(not(target_arch = "wasm32"))]
const BATCH: usize = 1024;

/// A batch of records with the line and byte after each; `len` of them are filled. The
/// records are split as bytes and checked as text on the parsing thread (the check is about
/// a seventh of the splitting thread's work on a large CSV).
#[cfg(not(target_arch = "wasm32"))]
#[derive(Default)]
struct Batch {
    records: Vec<csv::ByteRecord>,
    at: Vec<(usize, u64)>,
    len: usize,
}

/// [`one_thread`], with the records split here and `f` called on a scoped thread. A read
/// error is raised after `f` has seen every record before it, and an error of `f` wins over
/// a read error further on, as in one thread.
#[cfg(not(target_arch = "wasm32"))]
fn split_here_parse_there<R: Read>(
    reader: &mut csv::Reader<R>,
    delimiter: Delimiter,
    mut f: impl FnMut(usize, u64, &Row<'_>) -> Result<(), CsvError> + Send,
) -> Result<(), ReadError> {
    use std::sync::mpsc::{channel, sync_channel};
    let (full, filled) = sync_channel::<Batch>(4);
    let (give_back, returned) = channel::<Batch>();
    std::thread::scope(|s| {
        let parser = s.spawn(move || -> Result<(), ReadError> {
            let mut kept = Vec::new();
            // Swapped with each record checked, so no record is allocated anew.
            let mut spare = csv::ByteRecord::new();
            for mut b in filled {
                for (slot, &(line, byte)) in b.records[..b.len].iter_mut().zip(&b.at) {
                    let bytes = core::mem::replace(slot, spare);
                    let record = csv::StringRecord::from_byte_record(bytes).map_err(not_text)?;
                    if let Some(row) = keep(&record, delimiter, &mut kept) {
                        f(line, byte, &row)?;
                    }
                    spare = record.into_byte_record();
                }
                // The splitter may have finished: then the batch is simply dropped.
                let _ = give_back.send(b);
            }
            Ok(())
        });
        let split = (|| -> Result<(), ReadError> {
            loop {
                let mut b = returned.try_recv().unwrap_or_default();
                b.len = 0;
                let mut end = false;
                while b.len < BATCH {
                    if b.records.len() == b.len {
                        b.records.push(csv::ByteRecord::new());
                        b.at.push((0, 0));
                    }
                    let read = next_byte_record(reader, &mut b.records[b.len]);
                    match read {
                        Ok(Some(at)) => {
                            b.at[b.len] = at;
                            b.len += 1;
                        }
                        Ok(None) => {
                            end = true;
                            break;
                        }
                        Err(e) => {
                            // The records before it go first, as in one thread.
                            let _ = full.send(b);
                            return Err(e);
                        }
                    }
                }
                // A send fails only when the parser has stopped at an error of `f`.
                if full.send(b).is_err() || end {
                    return Ok(());
                }
            }
        })();
        drop(full);
        let parsed = parser.join().expect("the row parser does not panic");
        parsed.and(split)
    })
}

/// The error of a record that is not UTF-8, at the record's first byte. (Not met behind
/// [`Utf8Checked`], which stops the read at the first byte that is not, with its offset.)
#[cfg(not(target_arch = "wasm32"))]
fn not_text(e: csv::FromUtf8Error) -> ReadError {
    let record = e.into_byte_record();
    ReadError::File(CsvError::NotText {
        offset: record.position().map_or(0, |p| p.byte() as usize),
    })
}

/// Every field of `rec`, trimmed (without empty ones for whitespace); none for a record
/// with no field.
pub(super) fn fields_all(rec: &csv::StringRecord, delimiter: Delimiter) -> Option<Vec<String>> {
    let mut kept = Vec::new();
    let row = row(rec, delimiter, &mut kept);
    (row.len() > 0).then(|| row.to_strings())
}
