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

/// Index of the first NaN or ±∞ in `y`. Block by block: 0·v is ±0 for a finite v and NaN
/// otherwise, so a block's sum of them is 0 exactly when the block is finite, and that sum
/// (unlike a search that stops early) compiles to SIMD.
pub(crate) fn first_non_finite(y: &[f64]) -> Option<usize> {
    const BLOCK: usize = 1024;
    y.chunks(BLOCK).enumerate().find_map(|(b, block)| {
        let mut acc = [0.0f64; 4];
        let mut quads = block.chunks_exact(4);
        for q in &mut quads {
            for j in 0..4 {
                acc[j] += q[j] * 0.0;
            }
        }
        let rest: f64 = quads.remainder().iter().map(|v| v * 0.0).sum();
        if acc.iter().sum::<f64>() + rest == 0.0 {
            None
        } else {
            block
                .iter()
                .position(|v| !v.is_finite())
                .map(|k| b * BLOCK + k)
        }
    })
}

/// The capacity the readers give a channel of `rows` samples: one value more, so that an
/// Allan estimator given the channel (`allan::oadev_owned`) turns it into its cumulative
/// sum (`rows + 1` values) without reallocating.
pub(crate) fn channel_capacity(rows: usize) -> usize {
    rows.saturating_add(1)
}
