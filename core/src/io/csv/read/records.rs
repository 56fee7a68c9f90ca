//! The record layer under the reader (RFC 4180 by the `csv` crate): the delimiter, the
//! first lines, comment and blank lines, fields as trimmed text, numbers with their line and
//! column.

use super::*;

/// The delimiter of the first content line: tab, else `;`, else `,`, else whitespace,
/// looking only outside quotes.
pub(super) fn detect(first: &str) -> Delimiter {
    let mut quoted = false;
    let (mut tab, mut semi, mut comma) = (false, false, false);
    for c in first.chars() {
        match c {
            '"' => quoted = !quoted,
            '\t' if !quoted => tab = true,
            ';' if !quoted => semi = true,
            ',' if !quoted => comma = true,
            _ => {}
        }
    }
    if tab {
        Delimiter::Tab
    } else if semi {
        Delimiter::Semicolon
    } else if comma {
        Delimiter::Comma
    } else {
        Delimiter::Whitespace
    }
}

pub(super) fn is_number(text: &str) -> bool {
    text.parse::<f64>().is_ok()
}

pub(super) fn number(text: &str, line: usize, column: usize) -> Result<f64, CsvError> {
    match text.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(CsvError::NotFinite { line, column }),
        Err(_) => Err(CsvError::NotANumber {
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
    let io = |e| ReadError::Source(source_error(e));
    let mut r = BufReader::new(Utf8Checked::new(
        src.open()
            .map_err(|e| ReadError::Source(SourceError::Io(e)))?,
    ));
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

/// A CSV reader of `delimiter` over `input`.
pub(super) fn csv_reader<R: Read>(input: R, delimiter: Delimiter) -> csv::Reader<R> {
    csv::ReaderBuilder::new()
        .delimiter(delimiter.byte())
        .has_headers(false)
        .flexible(true)
        .from_reader(input)
}

/// The fields of `record`, trimmed (and, for whitespace, without the empty ones), or `None`
/// for a blank record or one whose first field starts with `#`.
///
/// The strings of `out` are reused (a file's rows have the same width), so a row costs no
/// allocation.
fn fields(record: &csv::ByteRecord, delimiter: Delimiter, out: &mut Vec<String>) -> bool {
    let mut kept = 0;
    for f in record.iter() {
        let f = text(f);
        let f = f.trim();
        if delimiter == Delimiter::Whitespace && f.is_empty() {
            continue;
        }
        match out.get_mut(kept) {
            Some(s) => {
                s.clear();
                s.push_str(f);
            }
            None => out.push(f.to_string()),
        }
        kept += 1;
    }
    out.truncate(kept);
    let blank = out.is_empty() || (out.len() == 1 && out[0].is_empty());
    !(blank || out[0].starts_with('#'))
}

/// A field as text: borrowed when it is UTF-8 (always, behind [`Utf8Checked`]), with
/// replacement characters otherwise.
fn text(field: &[u8]) -> std::borrow::Cow<'_, str> {
    match core::str::from_utf8(field) {
        Ok(s) => s.into(),
        Err(_) => String::from_utf8_lossy(field),
    }
}

/// Whether [`fields`] would take `record` for content, without copying its fields.
fn is_content(record: &csv::ByteRecord, delimiter: Delimiter) -> bool {
    let (mut kept, mut first_empty, mut first_hash) = (0, false, false);
    for f in record.iter() {
        let f = text(f);
        let f = f.trim();
        if delimiter == Delimiter::Whitespace && f.is_empty() {
            continue;
        }
        if kept == 0 {
            (first_empty, first_hash) = (f.is_empty(), f.starts_with('#'));
        }
        kept += 1;
        if kept == 2 {
            break;
        }
    }
    let blank = kept == 0 || (kept == 1 && first_empty);
    !(blank || first_hash)
}

/// The first content record of the source and how many there are, reading the fields of
/// that one record only.
pub(super) fn count_records<S: ByteSource>(
    src: &mut S,
    delimiter: Delimiter,
) -> Result<(Option<Vec<String>>, usize), ReadError> {
    let input = Utf8Checked::new(
        src.open()
            .map_err(|e| ReadError::Source(SourceError::Io(e)))?,
    );
    let mut reader = csv_reader(Uncommented::new(input), delimiter);
    let mut record = csv::ByteRecord::new();
    let (mut first, mut content) = (None, 0usize);
    loop {
        match reader.read_byte_record(&mut record) {
            Ok(false) => return Ok((first, content)),
            Ok(true) => {}
            Err(e) => {
                return Err(match e.into_kind() {
                    csv::ErrorKind::Io(e) => ReadError::Source(source_error(e)),
                    other => unreachable!("a flexible byte reader fails only on I/O: {other:?}"),
                })
            }
        }
        if first.is_none() {
            let mut row = Vec::new();
            if fields(&record, delimiter, &mut row) {
                first = Some(row);
                content += 1;
            }
        } else if is_content(&record, delimiter) {
            content += 1;
        }
    }
}

/// Every content record of the source, with its line.
pub(super) fn each_record<S: ByteSource>(
    src: &mut S,
    delimiter: Delimiter,
    mut f: impl FnMut(usize, &[String]) -> Result<(), CsvError>,
) -> Result<(), ReadError> {
    let input = Utf8Checked::new(
        src.open()
            .map_err(|e| ReadError::Source(SourceError::Io(e)))?,
    );
    let mut reader = csv_reader(Uncommented::new(input), delimiter);
    let mut record = csv::ByteRecord::new();
    let mut row = Vec::new();
    loop {
        match reader.read_byte_record(&mut record) {
            Ok(false) => return Ok(()),
            Ok(true) => {}
            Err(e) => {
                return Err(match e.into_kind() {
                    csv::ErrorKind::Io(e) => ReadError::Source(source_error(e)),
                    other => unreachable!("a flexible byte reader fails only on I/O: {other:?}"),
                })
            }
        }
        if fields(&record, delimiter, &mut row) {
            // Every record ends with a line end: the reader is now on the next line. (A
            // quoted field across line ends names the record's last line.)
            let line = reader.position().line() as usize - 1;
            f(line, &row)?;
        }
    }
}

/// Every field of `rec`, trimmed (without empty ones for whitespace); false for none.
pub(super) fn fields_all(
    rec: &csv::ByteRecord,
    delimiter: Delimiter,
    out: &mut Vec<String>,
) -> bool {
    fields(rec, delimiter, out) || !out.is_empty()
}
