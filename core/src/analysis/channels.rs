//! A record's channels analysed one by one, each result under the channel's name: the Allan
//! curves, the noise identifications and the spectra (`gyroarray allan`, `identify`, `psd`).

use serde::ser::{SerializeMap, Serializer};
use serde::Serialize;

use super::allan::{allan_curve_owned, AllanCurve, AllanOptions, Estimator, TauGrid};
use super::identify::TauRange;
use super::psd::{self, level::NoiseDensity, Psd, PsdError};
use super::summary::{summarize_in, ChannelSummary, SummaryError};
use super::{measure, AnalysisError};
use crate::par;
use crate::record::{OwnedSeries, Record, Series};

/// One result per channel, in the record's order.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
#[serde(bound = "T: Serialize")]
pub struct Channels<T> {
    /// Each channel's name and result (serialized as an object keyed by name).
    #[serde(serialize_with = "by_name")]
    #[cfg_attr(
        feature = "schema",
        schemars(with = "std::collections::BTreeMap<String, T>")
    )]
    pub channels: Vec<(String, T)>,
}

fn by_name<T: Serialize, S: Serializer>(channels: &[(String, T)], s: S) -> Result<S::Ok, S::Error> {
    let mut map = s.serialize_map(Some(channels.len()))?;
    for (name, t) in channels {
        map.serialize_entry(name, t)?;
    }
    map.end()
}

/// `error` of channel `name`.
fn of_channel(name: &str, error: AnalysisError) -> AnalysisError {
    AnalysisError::Channel {
        name: name.to_string(),
        error: Box::new(error),
    }
}

/// The Allan deviation of each channel of `record` on `grid` by `estimator`, each channel
/// given up to it (summed in place: the peak memory is the record); the channels on every
/// core ([`crate::par`]).
///
/// # Errors
/// The first channel the estimator refuses ([`AllanError`](super::allan::AllanError), named).
pub fn allan_curves(
    record: Record,
    grid: &TauGrid,
    estimator: Estimator,
) -> Result<Channels<AllanCurve>, AnalysisError> {
    let curve = |y: OwnedSeries| allan_curve_owned(estimator, y, grid, &AllanOptions::default());
    let series: Vec<(String, OwnedSeries)> = record.into_series().collect();
    par::map_owned(series, |(name, y)| (name, curve(y)))
        .into_iter()
        .map(|(name, c)| match c {
            Ok(c) => Ok((name, c)),
            Err(e) => Err(of_channel(&name, SummaryError::Allan(e).into())),
        })
        .collect::<Result<_, _>>()
        .map(|channels| Channels { channels })
}

/// `f` of each channel of `record` with its name, the channels on every core, in the
/// record's order: the first error in that order, or every channel's result.
fn each_channel<T: Send>(
    record: &Record,
    f: impl Fn(&str, Series<'_>) -> Result<T, AnalysisError> + Sync + Send,
) -> Result<Channels<T>, AnalysisError> {
    let names = record.names();
    par::map_indexed(record.gyros(), |i| f(&names[i], record.channel(i)))
        .into_iter()
        .zip(names)
        .map(|(t, name)| t.map(|t| (name.clone(), t)))
        .collect::<Result<_, _>>()
        .map(|channels| Channels { channels })
}

/// One channel's noise identification and its verdict.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Identified {
    /// The Allan curve, both identifications, the preferred terms and the Allan minimum.
    #[serde(flatten)]
    pub summary: ChannelSummary,
    /// The fit's τ range and verdict in words ([`ChannelSummary::fit_statement`]).
    pub verdict: String,
}

/// The noise terms of each channel of `record` ([`summarize_in`], octave grid, fitted over
/// `range`) with the run analysis' fit plan.
///
/// # Errors
/// The first channel that cannot be summarized (named).
pub fn identifications(
    record: &Record,
    range: TauRange,
) -> Result<Channels<Identified>, AnalysisError> {
    let plan = measure::plan_of(record);
    each_channel(record, |name, y| {
        let summary = summarize_in(y, &TauGrid::Octave, &plan, range)
            .map_err(|e| of_channel(name, e.into()))?;
        let verdict = summary.fit_statement();
        Ok(Identified { summary, verdict })
    })
}

/// One channel's Welch PSD and noise density.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Spectrum {
    /// The one-sided Welch PSD.
    pub psd: Psd,
    /// √(mean PSD over 10–40 % of Nyquist), °/s/√Hz, with its error ([`psd::level`]).
    pub noise_density_deg_s_rt_hz: NoiseDensity,
}

/// The Welch PSD (segments of `nperseg` samples, default [`psd::DEFAULT_NPERSEG`] or the
/// record's length) and the noise density of each channel of `record`.
///
/// # Errors
/// The first channel refused ([`PsdError`], named).
pub fn spectra(
    record: &Record,
    nperseg: Option<usize>,
) -> Result<Channels<Spectrum>, AnalysisError> {
    each_channel(record, |name, y| {
        let spectrum = psd::welch(y, nperseg).and_then(|psd| {
            let nd = psd::level::noise_density_with_error(y, &psd, None)?;
            Ok(Spectrum {
                psd,
                noise_density_deg_s_rt_hz: nd,
            })
        });
        spectrum.map_err(|e: PsdError| of_channel(name, e.into()))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analysis::allan::{adev, oadev, AllanError};
    use crate::analysis::summary::summarize_in;

    fn record() -> Record {
        let mut c = crate::model::presets::table1(0.2);
        (c.gyros, c.duration_s) = (3, 600.0);
        crate::sim::simulate(&c.validate().unwrap())
    }

    #[test]
    fn each_channel_s_curve_is_its_own_estimator_s_in_the_record_s_order() {
        let rec = record();
        type One = fn(crate::record::Series<'_>, &TauGrid) -> Result<AllanCurve, AllanError>;
        for (estimator, one) in [
            (Estimator::Overlapping, oadev as One),
            (Estimator::NonOverlapping, adev),
        ] {
            let all = allan_curves(rec.clone(), &TauGrid::Octave, estimator).unwrap();
            let names: Vec<&str> = all.channels.iter().map(|(n, _)| n.as_str()).collect();
            assert_eq!(names, rec.names());
            for ((_, c), (_, y)) in all.channels.iter().zip(rec.series()) {
                assert_eq!(c, &one(y, &TauGrid::Octave).unwrap(), "{estimator:?}");
            }
        }
    }

    #[test]
    fn identify_and_psd_are_per_channel_and_a_refusal_names_the_channel() {
        let rec = record();
        let range = TauRange {
            min_s: Some(0.4),
            max_s: None,
        };
        let ids = identifications(&rec, range).unwrap();
        let plan = measure::plan_of(&rec);
        for ((name, id), (_, y)) in ids.channels.iter().zip(rec.series()) {
            let own = summarize_in(y, &TauGrid::Octave, &plan, range).unwrap();
            assert_eq!(id.summary, own, "{name}");
            assert_eq!(id.verdict, own.fit_statement());
        }
        let all = spectra(&rec, Some(128)).unwrap();
        let (_, first) = &all.channels[0];
        assert_eq!(first.psd, psd::welch(rec.channel(0), Some(128)).unwrap());
        let e = spectra(&rec, Some(rec.len() + 1)).unwrap_err().to_string();
        let welch = psd::welch(rec.channel(0), Some(rec.len() + 1)).unwrap_err();
        assert_eq!(e, format!("gyro_1: noise density: {welch}"));
    }
}
