//! Spikes: samples far from their block's median level (more than [`THRESHOLD`]·1.4826·MAD)
//! that arrive or leave by a jump beyond [`THRESHOLD`] times the differences' own robust
//! scale, a drift never does (docs/model.md §5, "Spikes", derives the false-alarm rate);
//! reported, and each channel analysed again without its own.

use core::ops::Range;

use serde::Serialize;

use super::identify::{FitPlan, Method, TauRange};
use super::measure::Value;
use super::run::{ChannelAnalysis, RowTerm};
use super::AnalysisError;
use crate::format::{count, sig, value_se};
use crate::record::select::nth_smallest;
use crate::record::{Gap, Record, RecordError, Series};

/// How many robust standard deviations a spike stands out, in its rate and in a difference.
pub(crate) const THRESHOLD: f64 = 7.0;
/// Fewest samples of a block whose median is the local level.
pub(crate) const BLOCK: usize = 64;
/// Spikes listed per channel (time and rate); the count covers them all.
const LISTED: usize = 1000;
/// Spike times a statement names per channel.
const NAMED: usize = 5;
/// A term changes when its two estimates differ by more than this many combined std errors.
pub(crate) const CHANGE_Z: f64 = 2.0;

/// The median of `v` (the upper one for an even length), reordering `v`; `None` when empty.
pub(crate) fn median(v: &mut [f64]) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    let k = v.len() / 2;
    Some(*v.select_nth_unstable_by(k, f64::total_cmp).1)
}

/// The (upper) median m of the values `values()` yields (the same on each call) and the normal
/// standard deviation 1.4826·median|x − m|, by [`nth_smallest`]; `None` for none.
pub(crate) fn median_and_scale<I: Iterator<Item = f64>>(
    values: impl Fn() -> I,
) -> Option<(f64, f64)> {
    let n = values().count();
    if n == 0 {
        return None;
    }
    let k = n / 2;
    let m = nth_smallest(&values, k);
    Some((
        m,
        1.4826 * nth_smallest(|| values().map(|x| (x - m).abs()), k),
    ))
}

/// The differences y_k − y_{k−1} of `y` within each gap-free stretch.
fn differences<'a>(y: Series<'a>) -> impl Iterator<Item = f64> + 'a {
    let v = y.samples();
    y.stretches()
        .flat_map(move |r| v[r].windows(2).map(|w| w[1] - w[0]))
}

/// The blocks of a stretch `r`, each of [`BLOCK`]–2·[`BLOCK`] samples unless it is shorter.
fn blocks(r: Range<usize>) -> impl Iterator<Item = Range<usize>> {
    let n = r.len();
    let nb = (n / BLOCK).max(1);
    let edge = move |b: usize| r.start + crate::record::part_edge(b, n, nb);
    (0..nb).map(move |b| edge(b)..edge(b + 1))
}

/// The median and normal standard deviation (1.4826·MAD) of `y`'s [`differences`] (`None` for
/// none), on which the spikes' rule and the motion check's white noise both rest.
pub(crate) fn difference_scale(y: Series<'_>) -> Option<(f64, f64)> {
    median_and_scale(|| differences(y))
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
    let mut scratch = Vec::with_capacity(2 * BLOCK);
    for r in y.stretches() {
        let mut of_stretch = Vec::new();
        for b in blocks(r.clone()) {
            scratch.clear();
            scratch.extend_from_slice(&v[b.clone()]);
            let level = median(&mut scratch).expect("a block has samples");
            of_stretch.push((b, level));
        }
        levels.push((r, of_stretch));
    }
    let deviations = || {
        levels.iter().flat_map(|(_, of_stretch)| {
            of_stretch
                .iter()
                .flat_map(|(b, level)| v[b.clone()].iter().map(move |x| x - level))
        })
    };
    let Some((_, s_r)) = median_and_scale(deviations) else {
        return Vec::new();
    };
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

/// Channel `i` of `record` alone without its samples at `removed` (sorted indices), each
/// run of them (with any gap it touches) one gap; samples removed at either end shorten it.
///
/// # Errors
/// A channel left with fewer than two samples.
pub(crate) fn without(record: &Record, i: usize, removed: &[usize]) -> Result<Record, RecordError> {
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
    let y = &record.channels()[i];
    let channel = keep.iter().map(|&k| y[k]).collect();
    let t0_s = keep.first().map_or(0.0, |&k| record.time_s(k));
    Record::new(
        record.sample_rate_hz(),
        vec![record.names()[i].clone()],
        vec![channel],
    )?
    .starting_at(t0_s)
    .with_gaps(gaps)
}

/// One channel's spikes, and how it was analysed again without them.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ChannelSpikes {
    /// The channel.
    pub channel: String,
    /// How many samples are spikes.
    pub count: usize,
    /// The first [`LISTED`]: their times, s from the record's first sample.
    pub time_s: Vec<f64>,
    /// And their rates, °/s.
    pub rate_deg_s: Vec<f64>,
    /// Its longest Allan τ as recorded and without the spikes (s), if analysed again.
    pub(crate) longest_tau_s: Option<[f64; 2]>,
    /// Where that cut the run's fit range: the τ (s) both analyses were fitted up to.
    pub(crate) fitted_to_s: Option<f64>,
    /// Why it could not be analysed again.
    pub(crate) failed: Option<String>,
}

/// A term as recorded against without the spikes: within [`CHANGE_Z`] combined standard
/// errors, beyond them, or read (a read-out, the Allan minimum) beyond the longest τ without.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(rename_all = "snake_case")]
pub(crate) enum Verdict {
    Unchanged,
    Changed,
    NotComparable,
}

/// One row term of a channel, as recorded and with the spikes removed.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TermChange {
    /// The channel.
    pub(crate) channel: String,
    /// The term.
    pub(crate) term: RowTerm,
    /// As recorded (fitted up to the channel's `fitted_to_s`, where it has one).
    pub(crate) recorded: Value,
    /// With the spikes removed as gaps.
    pub(crate) removed: Value,
    /// (recorded − removed) / √(se² + se²).
    pub(crate) z: f64,
    /// Whether the term changes.
    pub(crate) verdict: Verdict,
}

/// The spikes of a record and what removing them changes.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Spikes {
    /// The rule's threshold, robust standard deviations ([`THRESHOLD`]).
    pub(crate) threshold: f64,
    /// The channels with spikes.
    pub channels: Vec<ChannelSpikes>,
    /// Each row term of the channels with spikes that both of their analyses resolve.
    pub(crate) terms: Vec<TermChange>,
    /// What was found and done, in words.
    pub(crate) statement: String,
}

/// Each channel's spikes ([`find`]) given its [`difference_scale`]; `None` when there are none.
pub(crate) fn find_all(
    record: &Record,
    differences: &[Option<(f64, f64)>],
) -> Option<Vec<Vec<usize>>> {
    let found: Vec<Vec<usize>> = crate::par::map_indexed(record.gyros(), |i| {
        find_with(record.channel(i), differences[i])
    });
    found.iter().any(|f| !f.is_empty()).then_some(found)
}

/// A run's analysis of a channel (name, series, the record's fit plan, the fit's τ range).
pub(crate) type Analyse<'a> = &'a (dyn Fn(&str, Series<'_>, &FitPlan, TauRange) -> Analysed + Sync);
type Analysed = Result<ChannelAnalysis, AnalysisError>;
type Again = ([f64; 2], Option<f64>, Vec<TermChange>);

impl Spikes {
    /// The spikes `found` in `record`, each channel's against its analysis `recorded` ([`again`]).
    pub(crate) fn new(
        record: &Record,
        found: &[Vec<usize>],
        recorded: &[ChannelAnalysis],
        plan: &FitPlan,
        range: TauRange,
        analyse: Analyse<'_>,
    ) -> Spikes {
        let with: Vec<usize> = (0..found.len()).filter(|&i| !found[i].is_empty()).collect();
        let each = crate::par::map_indexed(with.len(), |j| {
            let (i, f) = (with[j], &found[with[j]]);
            let y = record.channel(i).samples();
            let again = again(record, i, f, &recorded[i], plan, range, analyse);
            let (longest_tau_s, fitted_to_s, terms, failed) = match again {
                Ok((longest, fitted, terms)) => (Some(longest), fitted, terms, None),
                Err(e) => (None, None, Vec::new(), Some(e.to_string())),
            };
            let time_s = f.iter().take(LISTED);
            let c = ChannelSpikes {
                channel: record.names()[i].clone(),
                count: f.len(),
                time_s: time_s.map(|&k| record.time_s(k) - record.t0_s()).collect(),
                rate_deg_s: f.iter().take(LISTED).map(|&k| y[k]).collect(),
                longest_tau_s,
                fitted_to_s,
                failed,
            };
            (c, terms)
        });
        let (channels, terms): (Vec<ChannelSpikes>, Vec<Vec<TermChange>>) =
            each.into_iter().unzip();
        let terms = terms.concat();
        let statement = statement(&channels, &terms);
        Spikes {
            threshold: THRESHOLD,
            channels,
            terms,
            statement,
        }
    }
}

/// Channel `i` again without its spikes `found`: its longest τ as `recorded` and without, the
/// τ both were fitted up to where that cuts the fit range, and each term ([`compare`]).
fn again(
    record: &Record,
    i: usize,
    found: &[usize],
    recorded: &ChannelAnalysis,
    plan: &FitPlan,
    range: TauRange,
    analyse: Analyse<'_>,
) -> Result<Again, AnalysisError> {
    let r = without(record, i, found)?;
    let r_plan = super::measure::plan_of(&r);
    let longest = |p: &FitPlan| {
        p.cluster_sizes()
            .last()
            .map_or(0.0, |&m| m as f64 * r.period_s())
    };
    let longest_tau_s = [longest(plan), longest(&r_plan)];
    let reach = longest_tau_s[1];
    let fitted_to_s =
        (reach < longest_tau_s[0] && range.max_s.is_none_or(|t| t > reach)).then_some(reach);
    let shared = TauRange {
        max_s: fitted_to_s.or(range.max_s),
        ..range
    };
    let name = &recorded.name;
    let removed = analyse(name, r.channel(0), &r_plan, shared)?;
    let refitted;
    let recorded = match fitted_to_s {
        Some(_) => {
            refitted = analyse(name, record.channel(i), plan, shared)?;
            &refitted
        }
        None => recorded,
    };
    Ok((
        longest_tau_s,
        fitted_to_s,
        compare(recorded, &removed, reach),
    ))
}

/// The τ (s) `term` of `a` was read at: a read-out's, the Allan minimum's; `None` for a fit.
fn read_at_s(term: RowTerm, a: &ChannelAnalysis) -> Option<f64> {
    let term = match term.term() {
        Some(t) => t,
        None if term == RowTerm::BiasDrift => return Some(a.output.bias_drift_tau_s),
        None => return None,
    };
    match a.output.summary.best.get(term)?.method {
        Method::SlopeReadout { tau_s, .. } | Method::AllanMinimum { tau_s } => Some(tau_s),
        Method::WeightedFit => None,
    }
}

/// Each row term both resolve; one read beyond `reach_s` (`again`'s longest τ) is not compared.
fn compare(recorded: &ChannelAnalysis, again: &ChannelAnalysis, reach_s: f64) -> Vec<TermChange> {
    let mut out = Vec::new();
    for term in RowTerm::ALL {
        let (Some(r), Some(s)) = (
            recorded.output.terms.get(term).copied(),
            again.output.terms.get(term).copied(),
        ) else {
            continue;
        };
        let se = libm::sqrt(r.std_err * r.std_err + s.std_err * s.std_err);
        let z = (r.value - s.value) / se;
        let verdict = match read_at_s(term, recorded) {
            Some(t) if t > reach_s => Verdict::NotComparable,
            _ if z.abs() > CHANGE_Z => Verdict::Changed,
            _ => Verdict::Unchanged,
        };
        out.push(TermChange {
            channel: recorded.name.clone(),
            term,
            recorded: r,
            removed: s,
            z,
            verdict,
        });
    }
    out
}

fn statement(channels: &[ChannelSpikes], terms: &[TermChange]) -> String {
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
        "Spikes (samples more than {} robust standard deviations from their neighbourhood, arriving or leaving abruptly): {}. The analysis is of the record as recorded; each channel with spikes was analysed again with its own removed as gaps (the other channels, the combiners and the correlation were not).",
        sig(THRESHOLD, 2),
        each.join("; "),
    );
    let of = |c: &ChannelSpikes, v: Verdict| -> Vec<&TermChange> {
        let t = terms
            .iter()
            .filter(|t| t.channel == c.channel && t.verdict == v);
        t.collect()
    };
    for c in channels {
        if let Some(e) = &c.failed {
            s.push_str(&format!(" Without its spikes, {e}."));
        }
        let Some([recorded, removed]) = c.longest_tau_s.filter(|[a, b]| b < a) else {
            continue;
        };
        s.push_str(&format!(
            " {}'s gaps shorten its longest τ from {} to {} s",
            c.channel,
            sig(recorded, 4),
            sig(removed, 4)
        ));
        if let Some(t) = c.fitted_to_s {
            s.push_str(&format!(": both analyses are fitted up to {} s", sig(t, 4)));
        }
        let cut: Vec<&str> = of(c, Verdict::NotComparable)
            .iter()
            .map(|t| t.term.in_words())
            .collect();
        if !cut.is_empty() {
            s.push_str(&format!(
                "; not comparable, read beyond {} s: {}",
                sig(removed, 4),
                cut.join(", ")
            ));
        }
        s.push('.');
    }
    let changed: Vec<String> = channels
        .iter()
        .flat_map(|c| of(c, Verdict::Changed))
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
    let z = sig(CHANGE_Z, 1);
    match changed.is_empty() {
        true => s.push_str(&format!(
            " No term changes by more than {z} combined standard errors."
        )),
        false => s.push_str(&format!(
            " These change by more than {z} combined standard errors: {}.",
            changed.join("; ")
        )),
    }
    s
}

#[cfg(test)]
mod tests;
