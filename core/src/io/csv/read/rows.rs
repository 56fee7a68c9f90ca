//! The rows as they are read: the layout and the channels chosen, the values stored so far,
//! the size limit, the accelerometers read alongside.

use super::*;

/// Rows read after the count given by the source's size is estimated (and the channels
/// sized for it).
const ESTIMATE_AFTER: usize = 1024;

/// The rows as they are read: the layout and the channels chosen, the values stored so far.
pub(super) struct Rows {
    l: Layout,
    log: Log,
    chosen: Vec<ChannelRef>,
    /// The columns stored: (field index, channel index), in field order.
    stored: Vec<(usize, usize)>,
    /// 1 when the first field is time.
    skip: usize,
    columns: Vec<Vec<f64>>,
    stamps: TimeStamps,
    lines: TimeStamps,
    dropped_lines: Vec<usize>,
    drop_non_finite: bool,
    parsed: Vec<f64>,
    first_line: usize,
    /// Data rows seen (kept or not).
    seen: usize,
    /// Values a data row counts against the limit.
    per_row: usize,
    max_values: usize,
    /// Past the limit: rows are only counted, for the error.
    over: bool,
    /// The source's size in bytes, if known, and the byte offset where data rows start.
    size: Option<u64>,
    pub(super) data_start: u64,
    /// The accelerometer channel also read; dropped at the first row that would make it
    /// differ from a read of its own ([`Loaded::accelerometers`]).
    accel: Option<AccelRows>,
}

/// The accelerometer channel as it is read: its (field index, channel index) and values.
struct AccelRows {
    fields: Vec<(usize, usize)>,
    values: Vec<Vec<f64>>,
}

impl Rows {
    pub(super) fn new(l: Layout, opts: &LoadOptions, size: Option<u64>) -> Result<Rows, CsvError> {
        let log = l.empty_log();
        let chosen = choose::resolve_for(&log, &opts.columns, opts.sensor)?;
        let skip = usize::from(l.time.is_some());
        let truth = l
            .columns
            .iter()
            .position(|c| c.quantity == Quantity::TrueRate);
        let mut stored: Vec<(usize, usize)> = chosen
            .iter()
            .map(|r| (r.channel + skip, r.channel))
            .collect();
        if let Some(t) = truth {
            stored.push((t + skip, t));
        }
        stored.sort_unstable();
        let accel = (opts.with_accelerometers && opts.sensor == Sensor::Gyro && truth.is_none())
            .then(|| choose::paired_accelerometer(&log, *chosen.first()?))
            .flatten()
            .map(|paired| AccelRows {
                fields: vec![(paired.channel + skip, paired.channel)],
                values: vec![Vec::new()],
            });
        let start = ESTIMATE_AFTER + 1;
        Ok(Rows {
            columns: stored.iter().map(|_| Vec::with_capacity(start)).collect(),
            per_row: stored.len() + skip,
            stamps: TimeStamps::with_capacity(if skip == 1 { start } else { 0 }),
            lines: TimeStamps::with_capacity(0),
            parsed: Vec::with_capacity(stored.len() + 1),
            l,
            log,
            chosen,
            stored,
            skip,
            dropped_lines: Vec::new(),
            drop_non_finite: opts.non_finite == NonFinite::DropRows,
            first_line: 0,
            seen: 0,
            max_values: opts.max_values,
            over: false,
            size,
            data_start: 0,
            accel,
        })
    }

    /// Room for the rows still to come, by the bytes left and the bytes a row took so far
    /// (2 % more, and one value more: [`channel_capacity`]), never more than the limit lets
    /// in: so the channels are not copied as they grow.
    fn reserve(&mut self, byte: u64) {
        let Some(size) = self.size else { return };
        let per_row = (byte.saturating_sub(self.data_start)) as f64 / self.seen as f64;
        let left = size.saturating_sub(byte) as f64;
        let allowed = (self.max_values / self.per_row.max(1)).saturating_sub(self.seen);
        let more = ((left / per_row.max(1.0)) * 1.02 + 16.0).min(allowed as f64) as usize;
        let room = channel_capacity(self.seen + more);
        let accel = self.accel.iter_mut().flat_map(|a| a.values.iter_mut());
        for c in self.columns.iter_mut().chain(accel) {
            c.reserve_exact(room.saturating_sub(c.len()));
        }
        if self.skip == 1 {
            self.stamps.reserve(room);
        }
    }

    /// One data row.
    pub(super) fn take(&mut self, line: usize, byte: u64, row: &Row<'_>) -> Result<(), CsvError> {
        self.seen += 1;
        if self.over || self.seen.saturating_mul(self.per_row) > self.max_values {
            self.over = true;
            return Ok(());
        }
        if self.seen == ESTIMATE_AFTER {
            self.reserve(byte);
        }
        if row.len() != self.l.width {
            return Err(CsvError::FieldCount {
                line,
                expected: self.l.width,
                got: row.len(),
            });
        }
        self.parsed.clear();
        let mut finite = true;
        // A plain decimal stamp is split into its whole part and fraction, not parsed as
        // one float (see `TimeStamps`); another form goes through `number` below.
        let whole = if self.skip == 1 {
            whole_part(row.get(0))
        } else {
            None
        };
        if whole.is_some() {
            self.parsed.push(0.0);
        }
        let time_field = (self.skip == 1 && whole.is_none()).then_some(0);
        for c in time_field
            .into_iter()
            .chain(self.stored.iter().map(|&(f, _)| f))
        {
            match number(row.get(c), line, c + 1) {
                Ok(v) => self.parsed.push(v),
                Err(CsvError::NotFinite { .. }) if self.drop_non_finite => {
                    finite = false;
                    self.parsed.push(f64::NAN);
                }
                Err(e) => return Err(e),
            }
        }
        if !finite {
            self.dropped_lines.push(line);
            self.accel = None;
            return Ok(());
        }
        if let Some(a) = &mut self.accel {
            for (&(f, _), col) in a.fields.iter().zip(a.values.iter_mut()) {
                match number(row.get(f), line, f + 1) {
                    Ok(v) => col.push(v),
                    Err(_) => {
                        self.accel = None;
                        break;
                    }
                }
            }
        }
        if self.first_line == 0 {
            self.first_line = line;
        }
        if self.skip == 1 {
            match whole {
                Some(w) => self.stamps.push_whole(w, line),
                None => self.stamps.push_float(self.parsed[0], line),
            }
        } else {
            self.lines.mark(line);
        }
        for (col, v) in self.columns.iter_mut().zip(&self.parsed[self.skip..]) {
            col.push(*v);
        }
        Ok(())
    }

    /// The rows read: the log, or why not.
    pub(super) fn finish(mut self, delimiter: Delimiter) -> Result<Parsed, ReadError> {
        if self.over {
            return Err(CsvError::TooLarge {
                values: self.seen.saturating_mul(self.per_row),
                limit: self.max_values,
            }
            .into());
        }
        let n = self.columns.first().map_or(0, Vec::len);
        if n < 2 {
            return Err(CsvError::TooFewRows(n).into());
        }
        // The accelerometer (a read of its own would refuse it above the limit), its values
        // put on the gyros' grid once they are assembled (`AccelLog::on_grid_of`).
        let (n_rows, limit, skip) = (n, self.max_values, self.skip);
        let within =
            |fields: &[(usize, usize)]| n_rows.saturating_mul(fields.len() + skip) <= limit;
        let accel = self.accel.take().filter(|a| within(&a.fields));
        let group = &mut self.log.groups[0];
        let accel = accel.and_then(|a| {
            let (_, ch) = a.fields[0];
            let values = a.values.into_iter().next()?;
            let c = &group.channels[ch];
            Some(AccelLog {
                name: c.name.clone(),
                unit: c.unit,
                values,
            })
        });
        for ((_, ch), values) in self.stored.iter().zip(self.columns) {
            group.channels[*ch].values = values;
        }
        if let Some(named) = self.l.time {
            let origin = self.stamps.origin();
            let (unit, how) = match named {
                Some(u) => (u, format!("the header says {}", u.label())),
                None => infer_time_unit(origin, self.stamps.values()),
            };
            let raw = self.stamps.take_values();
            group.stamps_s = Some(if unit == TimeUnit::S {
                raw
            } else {
                raw.into_iter().map(|t| unit.to_seconds(t)).collect()
            });
            group.stamps_origin_s = unit.to_seconds(origin);
            group.stamps_from = Some(format!("{} stamps ({how})", unit.label()));
        }
        Ok(Parsed {
            log: self.log,
            chosen: self.chosen,
            delimiter,
            has_header: self.l.has_header,
            hash_header: self.l.hash_header,
            stamps: if self.skip == 1 {
                self.stamps
            } else {
                self.lines
            },
            dropped_lines: self.dropped_lines,
            first_line: self.first_line,
            accel,
        })
    }
}
