//! Spikes: samples far from their block's median level (more than [`THRESHOLD`]·1.4826·MAD)
//! that arrive or leave by a jump beyond [`THRESHOLD`] times the differences' own robust
//! scale, a drift never does (docs/model.md §5, "Spikes", derives the false-alarm rate);
//! reported, and the channels analysed again without them.

use core::ops::Range;

use serde::Serialize;

use super::measure::Value;
use super::run::{ChannelAnalysis, RowTerm};
use crate::format::{count, sig, value_se};
use crate::record::{Gap, Record, RecordError, Series};

/// How many robust standard deviations a spike stands out, in its rate and in a difference.
pub(crate) const THRESHOLD: f64 = 7.0;
/// Fewest samples of a block whose median is the local level.
pub(crate) const BLOCK: usize = 64;
/// Spikes listed per channel (time and rate); the count covers them all.
const LISTED: usize = 1000;
/// Spike times a statement names per channel.
const NAMED: usize = 5;
/// A term changes when the two estimates differ by more than this many combined standard
/// errors.
pub(crate) const CHANGE_Z: f64 = 2.0;

/// The median of `v` (the upper one for an even length), reordering `v`; `None` when empty.
pub(crate) fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let k = v.len() / 2;
    Some(*v.select_nth_unstable_by(k, f64::total_cmp).1)
}

/// The median m of `v` and the normal standard deviation 1.4826·median|v − m|, reordering
/// and overwriting `v`.
pub(crate) fn median_and_scale(v: &mut [f64]) -> Option<(f64, f64)> {
    let m = median(v)?;
    v.iter_mut().for_each(|x| *x = (*x - m).abs());
    Some((m, 1.4826 * median(v)?))
}

/// The differences y_k − y_{k−1} of `y` within each gap-free stretch.
pub(crate) fn differences(y: Series<'_>) -> Vec<f64> {
    let v = y.samples();
    let mut d = Vec::with_capacity(v.len());
    for r in y.stretches() {
        d.extend(v[r].windows(2).map(|w| w[1] - w[0]));
    }
    d
}

/// The blocks of a stretch `r`, each of [`BLOCK`]–2·[`BLOCK`] samples unless it is shorter.
fn blocks(r: Range<usize>) -> impl Iterator<Item = Range<usize>> {
    let n = r.len();
    let nb = (n / BLOCK).max(1);
    let edge = move |b: usize| r.start + crate::record::part_edge(b, n, nb);
    (0..nb).map(move |b| edge(b)..edge(b + 1))
}

/// The median and the normal standard deviation (1.4826·MAD) of the differences of `y`
/// ([`differences`]); `None` for fewer than two samples in a stretch. The spikes' rule and
/// the motion check's white noise both rest on it: a run computes it once per channel.
pub(crate) fn difference_scale(y: Series<'_>) -> Option<(f64, f64)> {
    median_and_scale(&mut differences(y))
}

/// The indices of the spikes of `y` (module docs), in order; none where a MAD is 0.
pub fn find(y: Series<'_>) -> Vec<usize> {
    find_with(y, difference_scale(y))
}

/// [`find`] given the differences' median and scale ([`difference_scale`]).
fn find_with(y: Series<'_>, differences: Option<(f64, f64)>) -> Vec<usize> {
    let v = y.samples();
    // Each stretch with its blocks' levels.
    let mut levels = Vec::new();
    let mut dev = Vec::with_capacity(v.len());
    let mut scratch = Vec::with_capacity(2 * BLOCK);
    for r in y.stretches() {
        let mut of_stretch = Vec::new();
        for b in blocks(r.clone()) {
            scratch.clear();
            scratch.extend_from_slice(&v[b.clone()]);
            let level = median(&mut scratch).expect("a block has samples");
            dev.extend(v[b.clone()].iter().map(|x| x - level));
            of_stretch.push((b, level));
        }
        levels.push((r, of_stretch));
    }
    let Some((_, s_r)) = median_and_scale(&mut dev) else {
        return Vec::new();
    };
    drop(dev);
    let Some((m_d, s_d)) = differences else {
        return Vec::new();
    };
    if !(s_r > 0.0 && s_d > 0.0) {
        return Vec::new();
    }
    let far = |k: usize, level: f64| (v[k] - level).abs() > THRESHOLD * s_r;
    let jump = |k: usize| (v[k] - v[k - 1] - m_d).abs() > THRESHOLD * s_d;
    let mut spikes = Vec::new();
    for (r, of_stretch) in &levels {
        let (start, end) = (r.start, r.end);
        let mut run: Option<usize> = None;
        for (b, level) in of_stretch {
            for k in b.clone() {
                match (far(k, *level), run) {
                    (true, None) => run = Some(k),
                    (false, Some(a)) => {
                        if (a > start && jump(a)) || jump(k) {
                            spikes.extend(a..k);
                        }
                        run = None;
                    }
                    _ => {}
                }
            }
        }
        if let Some(a) = run {
            if a > start && jump(a) {
                spikes.extend(a..end);
            }
        }
    }
    spikes
}

/// `record` without the samples at `removed` (sorted indices), each run of them (with any
/// gap it touches) one gap; samples removed at either end shorten the record.
///
/// # Errors
/// A record left with fewer than two samples.
pub(crate) fn without(record: &Record, removed: &[usize]) -> Result<Record, RecordError> {
    let mut keep = Vec::with_capacity(record.len());
    let mut gaps = Vec::new();
    let (mut old_gaps, mut removed) = (record.gaps().iter().peekable(), removed.iter().peekable());
    let mut missing = 0;
    for k in 0..record.len() {
        if let Some(g) = old_gaps.next_if(|g| g.at == k) {
            missing += g.missing;
        }
        if removed.next_if(|&&r| r == k).is_some() {
            missing += 1;
            continue;
        }
        if missing > 0 && !keep.is_empty() {
            gaps.push(Gap {
                at: keep.len(),
                missing,
            });
        }
        missing = 0;
        keep.push(k);
    }
    let channels = record
        .channels()
        .iter()
        .map(|c| keep.iter().map(|&k| c[k]).collect())
        .collect();
    let t0_s = keep.first().map_or(0.0, |&k| record.time_s(k));
    Record::new(record.sample_rate_hz(), record.names().to_vec(), channels)?
        .starting_at(t0_s)
        .with_gaps(gaps)
}

/// One channel's spikes.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ChannelSpikes {
    /// The channel.
    pub channel: String,
    /// How many samples are spikes.
    pub count: usize,
    /// The first [`LISTED`]: their times, s from the record's first sample (as the time
    /// series is drawn).
    pub time_s: Vec<f64>,
    /// And their rates, °/s.
    pub rate_deg_s: Vec<f64>,
}

/// One row term of a channel, as recorded and with the spikes removed.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TermChange {
    /// The channel.
    pub(crate) channel: String,
    /// The term.
    pub(crate) term: RowTerm,
    /// As recorded (the analysis reported).
    pub(crate) recorded: Value,
    /// With the spikes removed as gaps.
    pub(crate) removed: Value,
    /// (recorded − removed) / √(se² + se²).
    pub(crate) z: f64,
    /// |z| > [`CHANGE_Z`].
    pub(crate) changed: bool,
}

/// The spikes of a record and what removing them changes.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Spikes {
    /// The rule's threshold, robust standard deviations ([`THRESHOLD`]).
    pub(crate) threshold: f64,
    /// The channels with spikes.
    pub channels: Vec<ChannelSpikes>,
    /// Samples removed from every channel for the comparison (a spike in any channel).
    pub(crate) removed_samples: usize,
    /// Every row term of every channel, as recorded and without the spikes; empty when
    /// the channels could not be analysed again (`statement` says why).
    pub(crate) terms: Vec<TermChange>,
    /// What was found and done, in words.
    pub(crate) statement: String,
}

/// The spikes of each channel of `record` ([`find`]), given each channel's
/// [`difference_scale`], or `None` when there are none.
pub(crate) fn find_all(
    record: &Record,
    differences: &[Option<(f64, f64)>],
) -> Option<Vec<Vec<usize>>> {
    let found: Vec<Vec<usize>> = crate::par::map_indexed(record.gyros(), |i| {
        find_with(record.channel(i), differences[i])
    });
    found.iter().any(|f| !f.is_empty()).then_some(found)
}

/// The union of `found`, sorted.
pub(crate) fn union(found: &[Vec<usize>]) -> Vec<usize> {
    let mut all: Vec<usize> = found.iter().flatten().copied().collect();
    all.sort_unstable();
    all.dedup();
    all
}

impl Spikes {
    /// The spikes `found` in `record` (per channel), with the channels as recorded
    /// (`recorded`) and analysed again without them (`removed`, or why that failed).
    pub(crate) fn new(
        record: &Record,
        found: &[Vec<usize>],
        recorded: &[ChannelAnalysis],
        removed: Result<Vec<ChannelAnalysis>, String>,
    ) -> Spikes {
        let channels: Vec<ChannelSpikes> = found
            .iter()
            .zip(record.series())
            .filter(|(f, _)| !f.is_empty())
            .map(|(f, (name, y))| ChannelSpikes {
                channel: name.to_string(),
                count: f.len(),
                time_s: f
                    .iter()
                    .take(LISTED)
                    .map(|&k| record.time_s(k) - record.t0_s())
                    .collect(),
                rate_deg_s: f.iter().take(LISTED).map(|&k| y.samples()[k]).collect(),
            })
            .collect();
        let removed_samples = union(found).len();
        let (terms, failed) = match removed {
            Ok(again) => (compare(recorded, &again), None),
            Err(e) => (Vec::new(), Some(e)),
        };
        let statement = statement(&channels, removed_samples, &terms, failed);
        Spikes {
            threshold: THRESHOLD,
            channels,
            removed_samples,
            terms,
            statement,
        }
    }
}

/// Each row term of each channel in `recorded` and `again`, where both resolve it.
fn compare(recorded: &[ChannelAnalysis], again: &[ChannelAnalysis]) -> Vec<TermChange> {
    let mut out = Vec::new();
    for (a, b) in recorded.iter().zip(again) {
        for term in RowTerm::ALL {
            let (Some(&r), Some(&s)) = (a.output.terms.get(term), b.output.terms.get(term)) else {
                continue;
            };
            let se = libm::sqrt(r.std_err * r.std_err + s.std_err * s.std_err);
            let z = (r.value - s.value) / se;
            out.push(TermChange {
                channel: a.name.clone(),
                term,
                recorded: r,
                removed: s,
                z,
                changed: z.abs() > CHANGE_Z,
            });
        }
    }
    out
}

fn statement(
    channels: &[ChannelSpikes],
    removed_samples: usize,
    terms: &[TermChange],
    failed: Option<String>,
) -> String {
    let each: Vec<String> = channels
        .iter()
        .map(|c| {
            let mut at: Vec<String> = c.time_s.iter().take(NAMED).map(|t| sig(*t, 6)).collect();
            if c.count > NAMED {
                at.push("…".into());
            }
            format!(
                "{} {} (at {} s)",
                c.channel,
                count(c.count, "spike", "spikes"),
                at.join(", ")
            )
        })
        .collect();
    let mut s = format!(
        "Spikes (samples more than {} robust standard deviations from their neighbourhood, arriving or leaving abruptly): {}. The analysis is of the record as recorded; with the {} removed as gaps, each channel was analysed again (the combiners and the correlation were not)",
        sig(THRESHOLD, 2),
        each.join("; "),
        count(removed_samples, "sample", "samples"),
    );
    let changed: Vec<String> = terms
        .iter()
        .filter(|t| t.changed)
        .map(|t| {
            format!(
                "{} {} {} → {}",
                t.channel,
                t.term.in_words(),
                value_se(t.recorded.value, t.recorded.std_err, 3),
                value_se(t.removed.value, t.removed.std_err, 3)
            )
        })
        .collect();
    match (failed, changed.is_empty()) {
        (Some(e), _) => s.push_str(&format!(", but that failed: {e}.")),
        (None, true) => s.push_str(&format!(
            ": no term changes by more than {} combined standard errors.",
            sig(CHANGE_Z, 1)
        )),
        (None, false) => s.push_str(&format!(
            ": these change by more than {} combined standard errors: {}.",
            sig(CHANGE_Z, 1),
            changed.join("; ")
        )),
    }
    s
}

#[cfg(test)]
mod tests;
