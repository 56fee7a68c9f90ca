//! A record of gyro outputs: N channels of rate samples at one sample period.

/// Rate samples of one or more gyros (°/s), channel-major, at a fixed period.
#[derive(Clone, Debug, PartialEq)]
pub struct Record {
    /// Sample rate (Hz); the period is its inverse.
    pub sample_rate_hz: f64,
    /// Time of the first sample (s).
    pub t0_s: f64,
    /// Channel names, one per channel (`gyro_1`… for simulated records).
    pub names: Vec<String>,
    /// One `Vec` of rate samples (°/s) per channel, all of equal length.
    pub channels: Vec<Vec<f64>>,
    /// The true input rate (°/s) at each sample, when known.
    pub true_rate: Option<Vec<f64>>,
}

impl Record {
    /// A simulated record starting at t = 0, channels named `gyro_1`…`gyro_N`.
    pub fn simulated(sample_rate_hz: f64, channels: Vec<Vec<f64>>, true_rate: Vec<f64>) -> Record {
        Record {
            sample_rate_hz,
            t0_s: 0.0,
            names: default_names(channels.len()),
            channels,
            true_rate: Some(true_rate),
        }
    }

    /// Samples per channel.
    pub fn len(&self) -> usize {
        self.channels.first().map_or(0, Vec::len)
    }

    /// True when the record has no samples.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Sample period T (s).
    pub fn period_s(&self) -> f64 {
        1.0 / self.sample_rate_hz
    }

    /// Time of sample `k` (s): t0 + k / f_s.
    pub fn time_s(&self, k: usize) -> f64 {
        self.t0_s + k as f64 / self.sample_rate_hz
    }

    /// Record length (s).
    pub fn duration_s(&self) -> f64 {
        self.len() as f64 / self.sample_rate_hz
    }
}

/// `gyro_1` … `gyro_n`.
pub fn default_names(n: usize) -> Vec<String> {
    (1..=n).map(|i| format!("gyro_{i}")).collect()
}
