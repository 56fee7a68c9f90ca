//! The header and the first data record: which columns there are, which is time.

use super::*;

/// The header and the first data record: the columns.
pub(super) struct Layout {
    pub(super) width: usize,
    pub(super) has_header: bool,
    pub(super) hash_header: bool,
    pub(super) time: Option<Option<TimeUnit>>,
    pub(super) columns: Vec<Column>,
}

pub(super) fn layout(
    peek: &Peek,
    first: Option<&[String]>,
    delimiter: Delimiter,
    opts: &LoadOptions,
) -> Result<Layout, CsvError> {
    opts.sample_rate_hz.map(check_rate).transpose()?;
    let first = first.ok_or(CsvError::Empty)?;
    let in_data = first.iter().any(|f| !is_number(f));
    let hash: Option<Vec<String>> = match (&peek.hash_line, in_data) {
        (Some(line), false) => {
            let mut r = csv_reader(line.as_bytes(), delimiter);
            let mut rec = csv::StringRecord::new();
            let ok = r.read_record(&mut rec).unwrap_or(false);
            ok.then(|| fields_all(&rec, delimiter))
                .flatten()
                .filter(|out| out.len() == first.len() && out.iter().any(|f| !is_number(f)))
        }
        _ => None,
    };
    let names: Option<&[String]> = if in_data {
        Some(first)
    } else {
        hash.as_deref()
    };
    let width = first.len();
    let time = match (opts.time_column, names) {
        (TimeColumn::Absent, _) => None,
        (TimeColumn::First, n) => Some(n.and_then(|n| header::time_column(&n[0])).flatten()),
        (TimeColumn::Auto, Some(n)) => header::time_column(&n[0]),
        (TimeColumn::Auto, None) => None,
    };
    let skip = usize::from(time.is_some());
    let columns: Vec<Column> = match names {
        Some(n) => n[skip..].iter().map(|f| header::column(f)).collect(),
        None => (1..=width - skip)
            .map(|k| header::unnamed(format!("gyro_{k}")))
            .collect(),
    };
    if columns.iter().all(|c| c.quantity == Quantity::TrueRate) {
        return Err(CsvError::NoChannels);
    }
    if time.is_none() && opts.sample_rate_hz.is_none() {
        return Err(RateError::Missing("the file has no time column").into());
    }
    Ok(Layout {
        width,
        has_header: names.is_some(),
        hash_header: hash.is_some(),
        time,
        columns,
    })
}

impl Layout {
    /// The file as a log of its columns, with no values yet.
    pub(super) fn empty_log(&self) -> Log {
        let format = if header::is_euroc(&self.columns) {
            Format::Euroc
        } else {
            Format::Csv
        };
        Log {
            format,
            groups: vec![LogGroup {
                name: "file".into(),
                stamps_s: None,
                stamps_origin_s: 0.0,
                stamps_from: None,
                channels: self
                    .columns
                    .iter()
                    .map(|c| LogChannel {
                        name: c.name.clone(),
                        quantity: c.quantity,
                        unit: c.unit,
                        unit_source: c.unit_source,
                        values: Vec::new(),
                    })
                    .collect(),
            }],
        }
    }
}
