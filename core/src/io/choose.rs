//! Which channels of a log form the array: the user's list (`--columns NAME,NAME,…`, names
//! or 1-based numbers in the order the channels are listed), or the default:
//! - the gyro channels carry axis labels (`…x|y|z`, `…[0]|[1]|[2]`) and there are several
//!   units (`dot1_wx, dot1_wy, dot1_wz, dot2_wx, …`, or one ULog `sensor_gyro` instance per
//!   IMU): the first axis of every unit, the array of gyros on one axis the paper analyses;
//! - otherwise (one 3-axis IMU such as a EuRoC file, or columns without axis labels): every
//!   gyro channel, each analysed on its own.
//!
//! Accelerometer, other and true-rate channels are listed but never chosen by default for
//! the gyro array; [`resolve_for`] with [`Sensor::Accelerometer`] chooses accelerometer
//! channels by the same rule (for their noise terms, `gyroarray export`).
//!
//! ```
//! use gyroarray::io::choose::{axis, ColumnChoice};
//! assert_eq!(axis("w_RS_S_x"), Some(("w_RS_S_", 0)));
//! assert_eq!(axis("dot3_wz"), Some(("dot3_w", 2)));
//! assert_eq!(axis("sensor_gyro[1]:y"), Some(("sensor_gyro[1]:", 1)));
//! assert_eq!(axis("gyro_rad[2]"), Some(("gyro_rad", 2)));
//! assert_eq!(axis("gyro_1"), None);
//! let c: ColumnChoice = "w_RS_S_x, 3".parse().unwrap();
//! assert_eq!(c.to_string(), "w_RS_S_x,3");
//! ```

use core::fmt;
use core::str::FromStr;

use thiserror::Error;

use super::log::{Log, Quantity, Sensor};

/// A channel named by the user: its name, or its 1-based number in the list of channels.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ColumnRef {
    /// A channel's name as the source gives it.
    Name(String),
    /// A 1-based number in the order the channels are listed.
    Number(usize),
}

/// Which channels to analyse.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub enum ColumnChoice {
    /// The default (see the module docs).
    #[default]
    Default,
    /// These, in this order.
    Listed(Vec<ColumnRef>),
}

impl FromStr for ColumnChoice {
    type Err = String;

    /// A comma-separated list; an item is a name, else a positive number. An empty list is
    /// the default.
    fn from_str(s: &str) -> Result<ColumnChoice, String> {
        let items: Vec<&str> = s.split(',').map(str::trim).collect();
        if items.iter().all(|i| i.is_empty()) {
            return Ok(ColumnChoice::Default);
        }
        items
            .iter()
            .map(|&i| match i.parse::<usize>() {
                _ if i.is_empty() => Err(format!(
                    "columns '{s}': an empty item; give names or 1-based numbers separated by commas"
                )),
                Ok(0) => Err(format!("columns '{s}': numbers start at 1")),
                Ok(n) => Ok(ColumnRef::Number(n)),
                Err(_) => Ok(ColumnRef::Name(i.to_string())),
            })
            .collect::<Result<_, _>>()
            .map(ColumnChoice::Listed)
    }
}

impl fmt::Display for ColumnChoice {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ColumnChoice::Default => Ok(()),
            ColumnChoice::Listed(refs) => {
                for (k, r) in refs.iter().enumerate() {
                    if k > 0 {
                        f.write_str(",")?;
                    }
                    match r {
                        ColumnRef::Name(n) => f.write_str(n)?,
                        ColumnRef::Number(n) => write!(f, "{n}")?,
                    }
                }
                Ok(())
            }
        }
    }
}

/// A channel of a [`Log`]: group and channel index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub(crate) struct ChannelRef {
    /// Index of the group.
    pub(crate) group: usize,
    /// Index of the channel in its group.
    pub(crate) channel: usize,
}

/// Why the channels cannot be chosen.
#[derive(Clone, Debug, PartialEq, Error)]
pub enum ChooseError {
    /// A name that no channel has.
    #[error("columns: no channel is named '{name}'; the channels are {listed}")]
    NoSuchName {
        /// The name given.
        name: String,
        /// The channels, numbered.
        listed: String,
    },
    /// A number past the last channel.
    #[error("columns: there is no channel {number}; the channels are {listed}")]
    NoSuchNumber {
        /// The number given.
        number: usize,
        /// The channels, numbered.
        listed: String,
    },
    /// A channel given twice.
    #[error("columns: '{name}' is chosen twice")]
    Twice {
        /// Its name.
        name: String,
    },
    /// A channel that is not an angular rate.
    #[error("columns: '{name}' is {what}, not an angular rate; choose gyro channels")]
    NotARate {
        /// Its name.
        name: String,
        /// What it is, in words.
        what: &'static str,
    },
    /// A channel that is not an acceleration, where accelerometers are chosen.
    #[error(
        "accel columns: '{name}' is {what}, not an acceleration; choose accelerometer channels"
    )]
    NotAnAcceleration {
        /// Its name.
        name: String,
        /// What it is, in words.
        what: &'static str,
    },
    /// No accelerometer channel to choose by default.
    #[error("the file has no accelerometer channel (the channels are {listed}); choose the accelerometer columns by name or number")]
    NoAccelerometer {
        /// The channels, numbered.
        listed: String,
    },
    /// Nothing to analyse.
    #[error("the file has no gyro channel (the channels are {listed}); choose the gyro columns by name or number")]
    NoGyro {
        /// The channels, numbered.
        listed: String,
    },
}

/// `x`, `y`, `z` as 0, 1, 2.
fn axis_index(c: u8) -> Option<usize> {
    match c.to_ascii_lowercase() {
        b'x' => Some(0),
        b'y' => Some(1),
        b'z' => Some(2),
        _ => None,
    }
}

/// The axis a channel's name labels, with the rest of the name (the unit it belongs to):
/// a final `x|y|z` after a separator (`_ : . - space`) or after `w`/`g` that follows one
/// (`dot1_wx`, `gx`), or a final `[0]|[1]|[2]`.
pub fn axis(name: &str) -> Option<(&str, usize)> {
    let b = name.as_bytes();
    let n = b.len();
    if n >= 3 && b[n - 1] == b']' && b[n - 3] == b'[' {
        let a = match b[n - 2] {
            b'0' => 0,
            b'1' => 1,
            b'2' => 2,
            _ => return None,
        };
        return Some((&name[..n - 3], a));
    }
    let a = axis_index(*b.last()?)?;
    let sep = |c: u8| matches!(c, b'_' | b':' | b'.' | b'-' | b' ' | b'/');
    let before = if n >= 2 { Some(b[n - 2]) } else { None };
    let ok = match before {
        None => false,
        Some(c) if sep(c) => true,
        Some(c) if matches!(c.to_ascii_lowercase(), b'w' | b'g') => {
            n == 2 || sep(b[n - 3]) || b[n - 3].is_ascii_digit()
        }
        _ => false,
    };
    ok.then(|| (&name[..n - 1], a))
}

/// The channels of `log` numbered as they are listed: `1 w_RS_S_x, 2 w_RS_S_y, …`.
pub(crate) fn numbered(log: &Log) -> String {
    all(log)
        .enumerate()
        .map(|(k, (_, name, _))| format!("{} {name}", k + 1))
        .collect::<Vec<_>>()
        .join(", ")
}

/// Every channel in listing order: reference, name, quantity.
fn all(log: &Log) -> impl Iterator<Item = (ChannelRef, &str, Quantity)> {
    log.groups.iter().enumerate().flat_map(|(g, group)| {
        group.channels.iter().enumerate().map(move |(c, ch)| {
            (
                ChannelRef {
                    group: g,
                    channel: c,
                },
                ch.name.as_str(),
                ch.quantity,
            )
        })
    })
}

/// The channels `choice` picks from `log`, in order (see the module docs).
///
/// # Errors
/// A name or number that is not a channel, one given twice, an accelerometer or true-rate
/// channel, or (by default) a log without a gyro channel.
#[cfg(test)]
pub(crate) fn resolve(log: &Log, choice: &ColumnChoice) -> Result<Vec<ChannelRef>, ChooseError> {
    resolve_for(log, choice, Sensor::Gyro)
}

/// Of the channels `names`, the one a passport pairs with the channel `like`: the first
/// whose name has `like`'s axis (`a_RS_S_x` for `w_RS_S_x`), else the first; `None` when
/// `names` is empty.
pub fn on_axis_of<'a>(like: &str, names: impl IntoIterator<Item = &'a str>) -> Option<usize> {
    let want = axis(like).map(|(_, a)| a);
    let mut first = None;
    for (k, n) in names.into_iter().enumerate() {
        first.get_or_insert(k);
        if want.is_some() && axis(n).map(|(_, b)| b) == want {
            return Some(k);
        }
    }
    first
}

/// The accelerometer channel a passport pairs with the gyro channel `gyro`: of the default
/// accelerometer channels ([`resolve_for`]), the one [`on_axis_of`] the gyro; `None` when the
/// log has none.
pub(crate) fn paired_accelerometer(log: &Log, gyro: ChannelRef) -> Option<ChannelRef> {
    let accels = resolve_for(log, &ColumnChoice::Default, Sensor::Accelerometer).ok()?;
    let name = |r: &ChannelRef| log.groups[r.group].channels[r.channel].name.as_str();
    on_axis_of(name(&gyro), accels.iter().map(name)).map(|k| accels[k])
}

/// [`resolve`] for the channels of `sensor`: the default takes that sensor's channels by
/// the same rule as the gyros', and a listed channel of another quantity is refused.
///
/// # Errors
/// As [`resolve`], for the quantity of `sensor`.
pub(crate) fn resolve_for(
    log: &Log,
    choice: &ColumnChoice,
    sensor: Sensor,
) -> Result<Vec<ChannelRef>, ChooseError> {
    let listed: Vec<(ChannelRef, &str, Quantity)> = all(log).collect();
    match choice {
        ColumnChoice::Default => {
            let gyros: Vec<(ChannelRef, &str)> = listed
                .iter()
                .filter(|(_, _, q)| *q == sensor.quantity())
                .map(|&(r, n, _)| (r, n))
                .collect();
            if gyros.is_empty() {
                let listed = numbered(log);
                return Err(match sensor {
                    Sensor::Gyro => ChooseError::NoGyro { listed },
                    Sensor::Accelerometer => ChooseError::NoAccelerometer { listed },
                });
            }
            let chosen = default_choice(&gyros);
            // Units whose groups are sampled at another rate (a ULog's sensor_combined at
            // 200 Hz beside a sensor_gyro logged at 1 Hz) cannot share a time grid: the
            // default keeps the groups at the first one's rate (within 10 %), and
            // `default_note` says which were left out.
            let r0 = chosen.first().and_then(|r| mean_rate(&log.groups[r.group]));
            let like = |g: usize| match (r0, mean_rate(&log.groups[g])) {
                (Some(r0), Some(r)) => (r / r0 - 1.0).abs() <= 0.1,
                _ => true,
            };
            Ok(chosen.into_iter().filter(|r| like(r.group)).collect())
        }
        ColumnChoice::Listed(refs) => {
            let mut out: Vec<ChannelRef> = Vec::with_capacity(refs.len());
            for r in refs {
                let found = match r {
                    ColumnRef::Name(name) => {
                        listed.iter().find(|(_, n, _)| n == name).ok_or_else(|| {
                            ChooseError::NoSuchName {
                                name: name.clone(),
                                listed: numbered(log),
                            }
                        })?
                    }
                    // A channel named like the number is that channel.
                    ColumnRef::Number(k) => listed
                        .iter()
                        .find(|(_, n, _)| *n == k.to_string())
                        .or_else(|| listed.get(k - 1))
                        .ok_or_else(|| ChooseError::NoSuchNumber {
                            number: *k,
                            listed: numbered(log),
                        })?,
                };
                let (at, name, q) = *found;
                match sensor {
                    Sensor::Gyro => {
                        let what = match q {
                            Quantity::Acceleration => Some("an acceleration"),
                            Quantity::TrueRate => Some("the true input rate"),
                            _ => None,
                        };
                        if let Some(what) = what {
                            return Err(ChooseError::NotARate {
                                name: name.to_string(),
                                what,
                            });
                        }
                    }
                    Sensor::Accelerometer if q != Quantity::Acceleration => {
                        let what = match q {
                            Quantity::AngularRate => "an angular rate",
                            Quantity::TrueRate => "the true input rate",
                            _ => "a channel of unknown quantity",
                        };
                        return Err(ChooseError::NotAnAcceleration {
                            name: name.to_string(),
                            what,
                        });
                    }
                    Sensor::Accelerometer => {}
                }
                if out.contains(&at) {
                    return Err(ChooseError::Twice {
                        name: name.to_string(),
                    });
                }
                out.push(at);
            }
            Ok(out)
        }
    }
}

/// A group's mean sample rate from its stamps (Hz), where it has two or more.
fn mean_rate(g: &super::log::LogGroup) -> Option<f64> {
    let t = g.stamps_s.as_ref()?;
    let (first, last) = (t.first()?, t.last()?);
    (t.len() > 1 && last > first).then(|| (t.len() - 1) as f64 / (last - first))
}

/// What the default choice left out, in words: the groups with gyro channels of which none
/// was chosen, with their sample counts against the chosen group's; `None` when every group
/// with a gyro is in.
pub(crate) fn default_note(log: &Log, chosen: &[ChannelRef]) -> Option<String> {
    let count = |g: &super::log::LogGroup| g.channels.first().map_or(0, |c| c.values.len());
    let first = chosen.first().map(|r| &log.groups[r.group])?;
    let out: Vec<String> = log
        .groups
        .iter()
        .enumerate()
        .filter(|(g, group)| {
            !chosen.iter().any(|r| r.group == *g)
                && group
                    .channels
                    .iter()
                    .any(|c| c.quantity == Quantity::AngularRate)
        })
        .map(|(_, group)| format!("{} ({} samples)", group.name, count(group)))
        .collect();
    (!out.is_empty()).then(|| {
        format!(
            "left out by default: {}, sampled at another rate than {} ({} samples), so they cannot share its time grid; choose channels {} to analyse them apart",
            out.join(", "),
            first.name,
            count(first),
            crate::format::Action::ChooseChannels
        )
    })
}

/// The default among the gyro channels (module docs): the first axis of every unit when
/// every channel has an axis label and there are several units, else all.
fn default_choice(gyros: &[(ChannelRef, &str)]) -> Vec<ChannelRef> {
    let axes: Option<Vec<(&str, usize)>> = gyros.iter().map(|(_, n)| axis(n)).collect();
    if let Some(axes) = axes {
        let mut units: Vec<(usize, &str)> = gyros
            .iter()
            .zip(&axes)
            .map(|((r, _), (stem, _))| (r.group, *stem))
            .collect();
        units.sort_unstable();
        units.dedup();
        if units.len() > 1 {
            let first = axes.iter().map(|&(_, a)| a).min().unwrap_or(0);
            return gyros
                .iter()
                .zip(&axes)
                .filter(|(_, (_, a))| *a == first)
                .map(|((r, _), _)| *r)
                .collect();
        }
    }
    gyros.iter().map(|(r, _)| *r).collect()
}

#[cfg(test)]
mod tests;
