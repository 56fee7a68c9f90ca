//! The step every reader shares: a [`Log`] and the channels chosen from it
//! ([`super::choose`]) become a [`Record`] and a [`ReadReport`].
//!
//! 1. Stamps that do not increase are an error at their sample, or, on request
//!    ([`StampOrder::DropRows`]), those samples are left out and listed.
//! 2. Each group's stamps are put on a grid ([`super::timing::regularize`]): jitter is
//!    measured, steps over 1.5 T are gaps, kept in the record ([`Record::with_gaps`]).
//! 3. Channels from different groups share one grid only when their stamps pair one to one
//!    within one period T over the time both cover; otherwise the error says why.
//! 4. The sample rate is the mean over the record, (samples − 1 + missing) / (last − first
//!    stamp), or the rate given (which must agree with the stamps within 1 %), or, without
//!    stamps, the rate given.
//! 5. Each channel is converted from its unit (or the user's, [`LoadOptions::units`]) to
//!    the internal unit of its quantity (°/s; m/s² for accelerometers); a `true_rate` channel of the same group becomes the record's true rate.
//! 6. Sanity notes ([`super::sanity`]) name channels that look like time, are constant, or
//!    hold implausible rates, with what to do.

use thiserror::Error;

use super::choose::ChannelRef;
use super::log::{Log, LogChannel, Quantity, Unit, UnitSource};
use super::options::{check_rate, LoadOptions, RateError, StampOrder};
use super::report::{ChannelFound, GapFound, ReadReport, RowsDropped};
use super::sanity;
use super::timing::{regularize, Timing, TimingError};
use crate::format::number;
use crate::record::{Record, RecordError};

/// Largest relative difference between a given sample rate and the stamps' rate.
pub(crate) const RATE_TOLERANCE: f64 = 0.01;

/// Why the chosen channels do not make a record.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum AssembleError {
    /// A stamp that does not increase, or is not finite.
    #[error("{group}, sample {line}: {message}")]
    Time {
        /// The group's name.
        group: String,
        /// 0-based sample index in the group as read.
        sample: usize,
        /// Its line (text) or 1-based message number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// No stamps and no rate, a rate that is not allowed, or one the stamps contradict.
    #[error(transparent)]
    Rate(#[from] RateError),
    /// Stamps that cannot be put on a grid (too few).
    #[error("{group}: {source}")]
    Timing {
        /// The group.
        group: String,
        /// Why.
        source: TimingError,
    },
    /// Two groups whose stamps do not pair.
    #[error("{first} and {other} cannot be put on one time grid: {reason}")]
    NotPaired {
        /// The first chosen group.
        first: String,
        /// The other.
        other: String,
        /// Why.
        reason: String,
    },
    /// The channels do not make a record.
    #[error(transparent)]
    Record(#[from] RecordError),
}

/// The record and what the user is told about it.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Assembled {
    /// The record (°/s).
    pub(crate) record: Record,
    /// What was read.
    pub(crate) report: ReadReport,
}

/// Where a group's sample is: its line (text) or 1-based message number.
pub(crate) type Locate<'a> = &'a dyn Fn(usize, usize) -> usize;

/// One group's part in the record.
struct Part {
    group: usize,
    channels: Vec<usize>,
    /// Stamps (s) of the kept samples, and the original index of each (`None`: all kept).
    stamps: Option<Vec<f64>>,
    kept: Option<Vec<usize>>,
    timing: Option<Timing>,
    /// The range of kept samples that pair with the other groups.
    range: core::ops::Range<usize>,
}

/// Builds the record of the channels `chosen` (in order) from `log` (see the module docs).
/// `details` describes the format for the report; `locate(group, sample)` names a sample's
/// line or message number in errors and lists.
///
/// # Errors
/// See [`AssembleError`].
///
/// # Panics
/// If `chosen` is empty or names a channel that `log` does not have, or a chosen channel's
/// samples are not one per stamp.
pub(crate) fn assemble(
    mut log: Log,
    chosen: &[ChannelRef],
    opts: &LoadOptions,
    details: Option<String>,
    locate: Locate<'_>,
) -> Result<Assembled, AssembleError> {
    assert!(!chosen.is_empty(), "no channel chosen");
    opts.sample_rate_hz.map(check_rate).transpose()?;
    let mut parts = parts_of(&log, chosen);
    let mut dropped = Vec::new();
    for p in &mut parts {
        let g = &mut log.groups[p.group];
        let Some(stamps) = g.stamps_s.take() else {
            continue;
        };
        let (stamps, kept) = ordered(
            stamps,
            g.stamps_origin_s,
            p.group,
            &g.name,
            opts.stamp_order,
            locate,
        )?;
        if let Some(kept) = &kept {
            dropped.extend(
                missing_from(kept, g.channels.iter().map(|c| c.values.len()).max())
                    .map(|k| locate(p.group, k)),
            );
        }
        let original = |index: usize| kept.as_ref().map_or(index, |k| k[index]);
        let timing = regularize(&stamps).map_err(|source| match source {
            TimingError::NotFinite { index, value } => AssembleError::Time {
                group: g.name.clone(),
                sample: original(index),
                line: locate(p.group, original(index)),
                message: format!("time stamp {value} is not a number of seconds"),
            },
            source => AssembleError::Timing {
                group: g.name.clone(),
                source,
            },
        })?;
        p.range = 0..stamps.len();
        p.stamps = Some(stamps);
        p.kept = kept;
        p.timing = Some(timing);
    }
    pair(&log, &mut parts)?;
    // The reference grid: the first part's stamps over the paired range.
    let first = &parts[0];
    let (rate_hz, t0_s, timing, rate_from) = match (&first.stamps, opts.sample_rate_hz) {
        (Some(stamps), given) => {
            let s = &stamps[first.range.clone()];
            let t = if first.range == (0..stamps.len()) {
                first.timing.clone().expect("timed")
            } else {
                regularize(s).map_err(|source| AssembleError::Timing {
                    group: log.groups[first.group].name.clone(),
                    source,
                })?
            };
            let mean = grid_rate(s, &t);
            if !(mean.is_finite() && mean > 0.0) {
                return Err(AssembleError::Timing {
                    group: log.groups[first.group].name.clone(),
                    source: TimingError::TooFew { len: s.len() },
                });
            }
            let t0 = log.groups[first.group].stamps_origin_s + s[0];
            let from = log.groups[first.group]
                .stamps_from
                .clone()
                .unwrap_or_else(|| "stamps".into());
            match given {
                Some(g) if (g - mean).abs() > RATE_TOLERANCE * mean => {
                    return Err(RateError::Disagrees {
                        line: None,
                        stamps_hz: mean,
                        given_hz: g,
                    }
                    .into())
                }
                Some(g) => (g, t0, Some(t), format!("as given (the {from} agree)")),
                None => (mean, t0, Some(t), format!("from {from}")),
            }
        }
        (None, Some(g)) => (g, 0.0, None, "as given (the file stores no time)".into()),
        (None, None) => return Err(RateError::Missing("the file stores no time").into()),
    };
    let found = channels_found(&log, chosen, &parts, opts.units, rate_hz);
    let mut names = Vec::with_capacity(chosen.len());
    let mut channels = Vec::with_capacity(chosen.len());
    let mut notes = Vec::new();
    let mut truth = None;
    for p in &parts {
        let g = &mut log.groups[p.group];
        for &c in &p.channels {
            let ch = &mut g.channels[c];
            let unit = opts.units.unwrap_or(ch.unit);
            names.push(ch.name.clone());
            channels.push(converted(ch, unit, p));
        }
        if parts.len() == 1 {
            let t = g
                .channels
                .iter_mut()
                .find(|c| c.quantity == Quantity::TrueRate && !c.values.is_empty());
            if let Some(t) = t {
                truth = Some(converted(t, t.unit, p));
            }
        }
    }
    let gaps = timing.as_ref().map(|t| t.gaps.clone()).unwrap_or_default();
    let mut record = Record::new(rate_hz, names, channels)?.starting_at(t0_s);
    notes.extend(sanity::notes(&record, &found));
    if let Some(truth) = truth {
        record = record.with_true_rate(truth)?;
    }
    let record = record.with_gaps(gaps)?;
    let gaps = gap_report(&record, &parts[0], locate);
    let mut rows_dropped = Vec::new();
    if !dropped.is_empty() {
        rows_dropped.push(RowsDropped {
            reason: "time does not increase".into(),
            lines: dropped,
        });
    }
    let report = ReadReport {
        format: log.format,
        details,
        channels: found,
        rate_hz,
        rate_from,
        samples: record.len(),
        period_s: timing.as_ref().map(|t| t.period_s),
        jitter: timing.as_ref().map(|t| t.jitter),
        gaps,
        rows_dropped,
        notes,
    };
    Ok(Assembled { record, report })
}

/// The chosen channels grouped by group, in the order of their first channel.
fn parts_of(log: &Log, chosen: &[ChannelRef]) -> Vec<Part> {
    let mut parts: Vec<Part> = Vec::new();
    for r in chosen {
        assert!(
            r.group < log.groups.len() && r.channel < log.groups[r.group].channels.len(),
            "a chosen channel the log does not have"
        );
        match parts.iter_mut().find(|p| p.group == r.group) {
            Some(p) => p.channels.push(r.channel),
            None => parts.push(Part {
                group: r.group,
                channels: vec![r.channel],
                stamps: None,
                kept: None,
                timing: None,
                range: 0..log.groups[r.group].channels[r.channel].values.len(),
            }),
        }
    }
    parts
}

/// The indices in `0..len` that `kept` (ascending) leaves out.
fn missing_from(kept: &[usize], len: Option<usize>) -> impl Iterator<Item = usize> + '_ {
    let len = len.unwrap_or(0);
    let mut next = kept.iter().peekable();
    (0..len).filter(move |k| {
        if next.peek() == Some(&k) {
            next.next();
            false
        } else {
            true
        }
    })
}

/// The stamps with every one that does not come after the last kept left out (on
/// request), and the original index of each kept stamp (`None` when all are kept).
fn ordered(
    stamps: Vec<f64>,
    origin_s: f64,
    group: usize,
    name: &str,
    order: StampOrder,
    locate: Locate<'_>,
) -> Result<(Vec<f64>, Option<Vec<usize>>), AssembleError> {
    let bad = (1..stamps.len()).find(|&k| stamps[k] <= stamps[k - 1]);
    let Some(k) = bad else {
        return Ok((stamps, None));
    };
    if order == StampOrder::Refuse {
        return Err(AssembleError::Time {
            group: name.to_string(),
            sample: k,
            line: locate(group, k),
            message: format!(
                "time {} s does not come after the previous {} s (time must increase)",
                origin_s + stamps[k],
                origin_s + stamps[k - 1]
            ),
        });
    }
    let mut kept = Vec::with_capacity(stamps.len());
    let mut out = Vec::with_capacity(stamps.len());
    for (k, &t) in stamps.iter().enumerate() {
        if out.last().is_none_or(|&last| t > last) {
            out.push(t);
            kept.push(k);
        }
    }
    Ok((out, Some(kept)))
}

/// Checks that the parts' stamps pair one to one within one period over the time they all
/// cover, and narrows each part's range to that time.
fn pair(log: &Log, parts: &mut [Part]) -> Result<(), AssembleError> {
    if parts.len() < 2 {
        return Ok(());
    }
    let name = |p: &Part| log.groups[p.group].name.clone();
    let not_paired = |a: &Part, b: &Part, reason: String| AssembleError::NotPaired {
        first: name(a),
        other: name(b),
        reason,
    };
    let timed = parts.iter().filter(|p| p.stamps.is_some()).count();
    if timed == 0 {
        return Ok(());
    }
    if timed < parts.len() {
        let (a, b) = (
            &parts[0],
            parts
                .iter()
                .find(|p| p.stamps.is_some() != parts[0].stamps.is_some())
                .expect("mixed"),
        );
        return Err(not_paired(
            a,
            b,
            "one has time stamps and the other has none".into(),
        ));
    }
    let period = parts[0].timing.as_ref().expect("timed").period_s;
    let lo = parts
        .iter()
        .map(|p| p.stamps.as_ref().expect("timed")[0])
        .fold(f64::NEG_INFINITY, f64::max);
    let hi = parts
        .iter()
        .map(|p| *p.stamps.as_ref().expect("timed").last().expect("2 stamps"))
        .fold(f64::INFINITY, f64::min);
    for p in parts.iter_mut() {
        let s = p.stamps.as_ref().expect("timed");
        let a = s.partition_point(|&t| t < lo - 0.5 * period);
        let b = s.partition_point(|&t| t <= hi + 0.5 * period);
        p.range = a..b.max(a);
    }
    let (first, rest) = parts.split_first().expect("two parts");
    let s0 = &first.stamps.as_ref().expect("timed")[first.range.clone()];
    for p in rest {
        let s = &p.stamps.as_ref().expect("timed")[p.range.clone()];
        if s.len() != s0.len() {
            return Err(not_paired(
                first,
                p,
                format!(
                    "over the {} s both cover, one has {} samples and the other {} (different rates or dropped samples); analyse them apart",
                    number(hi - lo, 6),
                    s0.len(),
                    s.len()
                ),
            ));
        }
        if let Some(k) = (0..s.len()).find(|&k| (s[k] - s0[k]).abs() > period) {
            return Err(not_paired(
                first,
                p,
                format!(
                    "their stamps differ by {} s at {} s, more than one period ({} s); analyse them apart",
                    number((s[k] - s0[k]).abs(), 4),
                    number(s0[k], 10),
                    number(period, 4)
                ),
            ));
        }
    }
    Ok(())
}

/// The samples of `ch` that `p` keeps, in °/s from `unit`.
fn converted(ch: &mut LogChannel, unit: Unit, p: &Part) -> Vec<f64> {
    let mut v = core::mem::take(&mut ch.values);
    if let Some(kept) = &p.kept {
        if kept.len() < v.len() {
            v = kept.iter().map(|&k| v[k]).collect();
        }
    }
    if p.range != (0..v.len()) {
        v.truncate(p.range.end);
        v.drain(..p.range.start);
    }
    in_record_units(v, unit)
}

/// The values `v` in `unit` as a record keeps them: °/s or m/s², with room for the
/// cumulative sum an Allan estimator makes of the channel in place.
pub(crate) fn in_record_units(mut v: Vec<f64>, unit: Unit) -> Vec<f64> {
    if !matches!(unit, Unit::DegPerS | Unit::Unknown | Unit::MPerS2) {
        for x in &mut v {
            *x = unit.to_internal(*x);
        }
    }
    let room = crate::record::channel_capacity(v.len());
    if v.capacity() < room {
        v.reserve_exact(room - v.len());
    }
    v
}

/// The rate of the grid that `stamps` (s) with `timing`'s gaps are put on: its samples,
/// missing ones included, over its span. The rate the record takes, and the one the channel
/// list shows (the median step's 1/T can differ in the 5th digit under jitter).
fn grid_rate(stamps: &[f64], timing: &Timing) -> f64 {
    let n = stamps.len() - 1 + timing.missing();
    n as f64 / (stamps[stamps.len() - 1] - stamps[0])
}

/// Every channel of `log` as the report lists them, before any is read: no rates.
pub(crate) fn channels_unread(
    log: &Log,
    chosen: &[ChannelRef],
    units: Option<Unit>,
) -> Vec<ChannelFound> {
    channels_found(log, chosen, &[], units, 0.0)
}

/// Every channel of `log` for the report; the first part's group at the record's rate
/// `rate_hz`, other timed groups at the rate of their own grid (no rate without `parts`).
fn channels_found(
    log: &Log,
    chosen: &[ChannelRef],
    parts: &[Part],
    units: Option<Unit>,
    rate_hz: f64,
) -> Vec<ChannelFound> {
    let mut out = Vec::new();
    for (g, group) in log.groups.iter().enumerate() {
        let rate = parts.iter().find(|p| p.group == g).and_then(|p| {
            if p.group == parts[0].group {
                return p.timing.as_ref().map(|_| rate_hz);
            }
            let (s, t) = (p.stamps.as_ref()?, p.timing.as_ref()?);
            Some(grid_rate(s, t))
        });
        for (c, ch) in group.channels.iter().enumerate() {
            let is_chosen = chosen.contains(&ChannelRef {
                group: g,
                channel: c,
            });
            out.push(ChannelFound {
                number: out.len() + 1,
                group: group.name.clone(),
                name: ch.name.clone(),
                quantity: ch.quantity,
                // The user's unit for the chosen channels.
                unit: if is_chosen {
                    units.unwrap_or(ch.unit)
                } else {
                    ch.unit
                },
                unit_source: if is_chosen && units.is_some() {
                    UnitSource::User
                } else {
                    ch.unit_source
                },
                chosen: is_chosen,
                rate_hz: rate,
            });
        }
    }
    out
}

/// The record's gaps for the report.
fn gap_report(record: &Record, first: &Part, locate: Locate<'_>) -> Vec<GapFound> {
    let t = record.period_s();
    record
        .gaps()
        .iter()
        .map(|g| {
            let original = first
                .kept
                .as_ref()
                .map_or(first.range.start + g.at, |kept| {
                    kept[first.range.start + g.at]
                });
            GapFound {
                at_sample: g.at,
                at_s: record.time_s(g.at) - record.t0_s() - g.missing as f64 * t,
                missing: g.missing,
                duration_s: g.missing as f64 * t,
                line: locate(first.group, original),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests;
