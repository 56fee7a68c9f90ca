//! What was read from a log, for the user: the format, every channel found (name, quantity,
//! unit and how the unit is known, whether it is analysed), the sample rate and where it
//! came from, the jitter of the stamps, the gaps, the rows left out, and the sanity notes.
//! The CLI prints [`ReadReport::lines`] on stderr and puts [`ReadReport::gaps`] in its JSON
//! ([`WithGaps`]); the page lists the channels and shows the same lines.

use serde::Serialize;

use super::log::{Format, Quantity, Unit, UnitSource};
use super::timing::Jitter;
use crate::format::number;
use crate::record::Record;

/// A channel found in the log.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ChannelFound {
    /// Its 1-based number in the list (what `--columns` takes besides names).
    pub(crate) number: usize,
    /// The group it belongs to (a ROS topic, a ULog instance; the file for a CSV).
    pub(crate) group: String,
    /// Its name in the source.
    pub name: String,
    /// What it measures.
    pub quantity: Quantity,
    /// Its unit in the file (after a user's choice, for the analysed channels).
    pub unit: Unit,
    /// How that unit is known.
    pub unit_source: UnitSource,
    /// Whether it is one of the record's channels.
    pub chosen: bool,
    /// Its group's sample rate from the stamps, Hz, where it has stamps.
    pub(crate) rate_hz: Option<f64>,
}

/// A gap in the record's stamps.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct GapFound {
    /// 0-based index, in the record, of the first sample after the gap.
    pub at_sample: usize,
    /// Where the gap starts, s after the first sample.
    pub(crate) at_s: f64,
    /// Samples missing.
    pub missing: usize,
    /// How long it lasts, s (missing × T).
    pub(crate) duration_s: f64,
    /// The line (text logs) or 1-based message number of the first sample after it.
    pub line: usize,
}

/// Rows left out, and why.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RowsDropped {
    /// Why, in words.
    pub(crate) reason: String,
    /// Their lines (text logs) or 1-based message numbers.
    pub lines: Vec<usize>,
}

/// Everything the user is told about what was read.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ReadReport {
    /// The format.
    pub format: Format,
    /// Details of the format (`comma delimiter, with a header`).
    pub(crate) details: Option<String>,
    /// Every channel found, in listing order.
    pub channels: Vec<ChannelFound>,
    /// The record's sample rate, Hz.
    pub(crate) rate_hz: f64,
    /// Where it came from, in words (`from ns stamps`, `as given`).
    pub(crate) rate_from: String,
    /// Samples per channel in the record.
    pub samples: usize,
    /// The median step of the stamps, s, where there are stamps.
    pub(crate) period_s: Option<f64>,
    /// The jitter of the stamps, where there are stamps.
    pub jitter: Option<Jitter>,
    /// The gaps, in order.
    pub gaps: Vec<GapFound>,
    /// Rows left out on request.
    pub rows_dropped: Vec<RowsDropped>,
    /// What the user should know before any analysis: assumed units, channels that look
    /// like time, constant or implausible channels, each with what to do.
    pub notes: Vec<String>,
}

/// A result of a log's record with the gaps the read found (the CLI's `--json`).
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct WithGaps<T> {
    /// The result.
    #[serde(flatten)]
    pub result: T,
    /// The gaps ([`ReadReport::gaps`]); left out when there are none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub gaps: Vec<GapFound>,
}

/// `items` joined by `, `, the first `max` of them, then `…` and how many more.
pub(crate) fn list_some(items: &[String], max: usize) -> String {
    let mut s = items[..items.len().min(max)].join(", ");
    if items.len() > max {
        s.push_str(&format!(", … ({} more)", items.len() - max));
    }
    s
}

impl ReadReport {
    /// Missing samples over all gaps.
    pub fn missing(&self) -> usize {
        self.gaps.iter().map(|g| g.missing).sum()
    }

    /// The channels found, in words: `1 w_RS_S_x (rad/s, header; analysed)`,
    /// `4 a_RS_S_x (acceleration, m/s², header)`.
    pub fn channel_lines(&self) -> Vec<String> {
        channel_lines(&self.channels)
    }

    /// Each channel's rate as the rate line writes it (`400.000`), where it has one.
    pub fn channel_rates(&self) -> Vec<Option<String>> {
        self.channels
            .iter()
            .map(|c| c.rate_hz.map(|r| number(r, 6)))
            .collect()
    }

    /// The rate, in words: `100 Hz, from ns stamps`.
    pub(crate) fn rate_line(&self) -> String {
        format!("{} Hz, {}", number(self.rate_hz, 6), self.rate_from)
    }

    /// The jitter, in words, where there are stamps.
    pub(crate) fn jitter_line(&self) -> Option<String> {
        let (j, t) = (self.jitter?, self.period_s?);
        Some(format!(
            "jitter: rms {} s, max {} s ({} % of T = {} s); {} of {} steps off T by more than 1 %",
            number(j.rms_s, 3),
            number(j.max_s, 3),
            number(100.0 * j.max_s / t, 3),
            number(t, 6),
            j.off_by_1pct,
            j.steps
        ))
    }

    /// The gaps, in words: `2 gaps, 5 samples missing: at 12.3 s (line 1234) 3 missing (0.03 s), …`.
    pub(crate) fn gaps_line(&self) -> String {
        if self.gaps.is_empty() {
            return "gaps: none".into();
        }
        let each: Vec<String> = self
            .gaps
            .iter()
            .map(|g| {
                format!(
                    "at {} s (line {}) {} missing ({} s)",
                    number(g.at_s, 6),
                    g.line,
                    g.missing,
                    number(g.duration_s, 3)
                )
            })
            .collect();
        format!(
            "gaps: {}, {} missing: {}",
            self.gaps.len(),
            crate::format::count(self.missing(), "sample", "samples"),
            list_some(&each, 8)
        )
    }

    /// Everything, one line per item, for the CLI's stderr and the page's summary.
    pub fn lines(&self) -> Vec<String> {
        let mut out = vec![format!(
            "read: {}{}",
            self.format.label(),
            self.details
                .as_ref()
                .map_or_else(String::new, |d| format!(" ({d})"))
        )];
        out.push(format!("channels: {}", self.channel_lines().join("; ")));
        out.push(format!(
            "rate: {}; {} samples per channel",
            self.rate_line(),
            self.samples
        ));
        if let Some(j) = self.jitter_line() {
            out.push(j);
        }
        if self.jitter.is_some() {
            out.push(self.gaps_line());
        }
        for d in &self.rows_dropped {
            let lines: Vec<String> = d.lines.iter().map(|l| l.to_string()).collect();
            out.push(format!(
                "rows left out ({}): {}, lines {}",
                d.reason,
                d.lines.len(),
                list_some(&lines, 12)
            ));
        }
        out.extend(self.notes.iter().map(|n| format!("note: {n}")));
        out
    }
}

/// The channels `channels` in words, as [`ReadReport::channel_lines`] gives them.
pub fn channel_lines(channels: &[ChannelFound]) -> Vec<String> {
    channels
        .iter()
        .map(|c| {
            let mut parts = Vec::new();
            if c.quantity != Quantity::AngularRate {
                parts.push(c.quantity.label().to_string());
            }
            if c.unit != Unit::Unknown {
                parts.push(format!("{}, {}", c.unit.label(), c.unit_source.short()));
            }
            format!(
                "{} {} ({}{})",
                c.number,
                c.name,
                parts.join(", "),
                if c.chosen { "; analysed" } else { "" }
            )
        })
        .collect()
}
/// The record and how it was read.
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded {
    /// The record (°/s).
    pub record: Record,
    /// What was read, for the user: the format, where the rate came from, the rows left out.
    pub report: ReadReport,
    /// With [`super::options::LoadOptions::with_accelerometers`]: the accelerometer channel
    /// paired with the first gyro (m/s², the file's units), the very record a read of that
    /// channel alone would give. `None` where one pass cannot promise that (no such
    /// channel, a row left out or a field refused in either set, a `true_rate` column,
    /// `.npy`): read the file again for it, which also says why it cannot be read.
    pub accelerometers: Option<Record>,
}

impl Loaded {
    /// What was read, in words: `.npy`, or `CSV (comma delimiter, with a header)`.
    pub(crate) fn describe(&self) -> String {
        match &self.report.details {
            Some(d) => format!("{} ({d})", self.report.format.label()),
            None => self.report.format.label().into(),
        }
    }
}
