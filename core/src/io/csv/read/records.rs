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

/// [`row`], or `None` for a blank record or one whose first field starts with `#`.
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
/// (last) 1-based line and the byte offset after it.
pub(super) fn each_record<S: ByteSource>(
    src: &mut S,
    delimiter: Delimiter,
    mut f: impl FnMut(usize, u64, &Row<'_>) -> Result<(), CsvError>,
) -> Result<(), ReadError> {
    let input = Utf8Checked::new(
        src.open()
            .map_err(|e| ReadError::Source(SourceError::Io(e)))?,
    );
    let mut reader = csv_reader(Uncommented::new(input), delimiter);
    // Text records: each record is checked as UTF-8 once (it always is, behind
    // `Utf8Checked`), and its fields are borrowed as text.
    let mut record = csv::StringRecord::new();
    let mut kept = Vec::new();
    loop {
        match reader.read_record(&mut record) {
            Ok(false) => return Ok(()),
            Ok(true) => {}
            Err(e) => {
                let at = e.position().map_or(0, |p| p.byte() as usize);
                return Err(match e.into_kind() {
                    csv::ErrorKind::Io(e) => ReadError::Source(source_error(e)),
                    csv::ErrorKind::Utf8 { .. } => {
                        ReadError::Source(SourceError::NotText { offset: at })
                    }
                    other => {
                        unreachable!("a flexible reader fails only on I/O or UTF-8: {other:?}")
                    }
                });
            }
        }
        if let Some(row) = keep(&record, delimiter, &mut kept) {
            // Every record ends with a line end: the reader is now on the next line. (A
            // quoted field across line ends names the record's last line.)
            let at = reader.position();
            f(at.line() as usize - 1, at.byte(), &row)?;
        }
    }
}

/// Every field of `rec`, trimmed (without empty ones for whitespace); none for a record
/// with no field.
pub(super) fn fields_all(rec: &csv::StringRecord, delimiter: Delimiter) -> Option<Vec<String>> {
    let mut kept = Vec::new();
    let row = row(rec, delimiter, &mut kept);
    (row.len() > 0).then(|| row.to_strings())
}
