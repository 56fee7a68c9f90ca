//! Running the fusion filter over a record: state update eq (10) with Φ = I,
//! X̂_k = X̂_(k−1) + K (Z_k − H X̂_(k−1)), with the steady gain K_s or the time-varying K_k.
//!
//! The steady run is the fast path: no allocation per sample, no nalgebra temporaries, and
//! for N ≤ 16 a kernel specialised on N (fixed-size arrays the compiler unrolls). It uses the
//! innovation form above, which is algebraically the same as X̂_k = A X̂_(k−1) + K_s Z_k with
//! A = I − K_s H but costs (N+1)·N multiply-adds per sample instead of (N+1)(2N+1).
//! Summation order is fixed and Rust does not contract to FMA, so results are bit-identical
//! natively and in WebAssembly.
//!
//! A record with gaps is run one gap-free stretch at a time, each from x̂₀ (and P₀ for the
//! time-varying run), as a record of its own: the state is not carried over a gap, where the
//! biases and the rate went on moving by amounts the filter never saw, so each stretch has
//! the start transient a record has. The output has the record's length and gaps. Without
//! gaps this is one run over the record.
#![allow(non_snake_case)]

use core::ops::Range;

use super::{check_gain, FusionFilter, KfError};
use crate::record::Record;
use nalgebra::{DMatrix, DVector};

/// Output of a steady-gain run.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct FilterOutput {
    /// Virtual-gyro rate ω̂_k (°/s), one per sample.
    pub(crate) omega: Vec<f64>,
    /// Bias estimates b̂_i,k (°/s), channel-major; empty unless requested.
    pub(crate) biases: Vec<Vec<f64>>,
}

/// Output of a time-varying run (gain K_k from eqs (7)–(9) at every sample).
#[derive(Debug, Clone, PartialEq)]
#[cfg(test)]
pub(crate) struct TimeVaryingOutput {
    /// Virtual-gyro rate ω̂_k (°/s).
    pub(crate) omega: Vec<f64>,
    /// Bias estimates b̂_i,k (°/s), channel-major.
    pub(crate) biases: Vec<Vec<f64>>,
    /// Gain K_k at the last sample (P₀ if the record is empty: then the zero matrix).
    pub(crate) final_gain: DMatrix<f64>,
    /// Covariance P_k at the last sample.
    pub(crate) final_covariance: DMatrix<f64>,
}

impl FusionFilter {
    /// Virtual-gyro rate ω̂_k from eq (10) with the steady gain `gain` = K_s ((N+1)×N),
    /// starting from x̂₀, over `record` (°/s); from x̂₀ again at each gap-free stretch (module
    /// docs).
    ///
    /// # Errors
    /// Gain of the wrong shape or non-finite; a record with another channel count than the
    /// filter has gyros.
    pub(crate) fn run_steady(
        &self,
        gain: &DMatrix<f64>,
        record: &Record,
    ) -> Result<Vec<f64>, KfError> {
        Ok(self.run_steady_inner(gain, record, false)?.omega)
    }

    /// As [`FusionFilter::run_steady`], also returning the bias estimates b̂_k.
    ///
    /// # Errors
    /// As [`FusionFilter::run_steady`].
    #[cfg(test)]
    pub(crate) fn run_steady_with_biases(
        &self,
        gain: &DMatrix<f64>,
        record: &Record,
    ) -> Result<FilterOutput, KfError> {
        self.run_steady_inner(gain, record, true)
    }

    fn run_steady_inner(
        &self,
        gain: &DMatrix<f64>,
        record: &Record,
        with_biases: bool,
    ) -> Result<FilterOutput, KfError> {
        check_gain(gain, self.n_gyros())?;
        let len = self.check_record(record)?;
        let n = self.n_gyros();
        let mut out = FilterOutput {
            omega: vec![0.0; len],
            biases: if with_biases {
                vec![vec![0.0; len]; n]
            } else {
                Vec::new()
            },
        };
        for stretch in record.stretches() {
            self.steady_kernel(gain, record.channels(), stretch, &mut out);
        }
        Ok(out)
    }

    /// Eq (10) with a constant gain from x̂₀ over the samples `range` of `channels`, into the
    /// same samples of `out`.
    fn steady_kernel(
        &self,
        gain: &DMatrix<f64>,
        channels: &[Vec<f64>],
        range: Range<usize>,
        out: &mut FilterOutput,
    ) {
        let n = self.n_gyros();
        let mut xb: Vec<f64> = self.x0.rows(0, n).iter().copied().collect();
        let mut xw = self.x0[n];
        let (omega, biases) = (&mut out.omega, &mut out.biases);
        macro_rules! dispatch {
            ($($m:literal)*) => {
                match n {
                    $($m => fixed::<$m>(gain, &mut xb, &mut xw, channels, range, omega, biases),)*
                    _ => dynamic(gain, &mut xb, &mut xw, channels, range, omega, biases),
                }
            };
        }
        dispatch!(1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16);
    }

    /// Virtual-gyro rate with the time-varying gain K_k: eqs (7)–(10) at every sample from
    /// x̂₀, P₀, and from x̂₀, P₀ again at each gap-free stretch (module docs).
    ///
    /// # Errors
    /// As [`FusionFilter::run_time_varying_full`].
    pub(crate) fn run_time_varying(&self, record: &Record) -> Result<Vec<f64>, KfError> {
        let mut omega = Vec::with_capacity(record.len());
        let n = self.n_gyros();
        self.time_varying(record, |x| omega.push(x[n]))?;
        Ok(omega)
    }

    /// Time-varying run returning ω̂, b̂, and the final K_k and P_k. Slow path: allocates per
    /// sample (eqs 7–9 on (N+1)×(N+1) matrices).
    ///
    /// # Errors
    /// A record with another channel count than the filter has gyros;
    /// [`KfError::InnovationNotPositiveDefinite`].
    #[cfg(test)]
    pub(crate) fn run_time_varying_full(
        &self,
        record: &Record,
    ) -> Result<TimeVaryingOutput, KfError> {
        let n = self.n_gyros();
        let len = record.len();
        let mut omega = Vec::with_capacity(len);
        let mut biases: Vec<Vec<f64>> = (0..n).map(|_| Vec::with_capacity(len)).collect();
        let (final_gain, final_covariance) = self.time_varying(record, |x| {
            omega.push(x[n]);
            for (i, b) in biases.iter_mut().enumerate() {
                b.push(x[i]);
            }
        })?;
        Ok(TimeVaryingOutput {
            omega,
            biases,
            final_gain,
            final_covariance,
        })
    }

    /// Eqs (7)–(10) at every sample from x̂₀, P₀ (again at each gap-free stretch), handing
    /// each state x̂_k = [b̂; ω̂] to `sample`; returns the final K_k and P_k.
    fn time_varying(
        &self,
        record: &Record,
        mut sample: impl FnMut(&DVector<f64>),
    ) -> Result<(DMatrix<f64>, DMatrix<f64>), KfError> {
        let n = self.n_gyros();
        self.check_record(record)?;
        let channels = record.channels();
        let mut K = DMatrix::zeros(n + 1, n);
        let mut P = self.P0.clone();
        let mut z = DVector::zeros(n);
        for stretch in record.stretches() {
            let mut x = self.x0.clone();
            P = self.P0.clone();
            for (iteration, k) in stretch.enumerate() {
                let step = self.covariance_step(&P, iteration + 1)?;
                for (i, c) in channels.iter().enumerate() {
                    z[i] = c[k];
                }
                let innovation = &z - &self.H * &x;
                x += &step.K * innovation;
                sample(&x);
                K = step.K;
                P = step.P;
            }
        }
        Ok((K, P))
    }
}

/// Steady kernel specialised on N: K_b (N×N) and the ω-row k_ω as fixed arrays; over the
/// samples `range` of `channels`, into the same samples of `omega` (and `biases`, unless
/// empty).
pub(super) fn fixed<const N: usize>(
    gain: &DMatrix<f64>,
    xb_v: &mut [f64],
    xw: &mut f64,
    channels: &[Vec<f64>],
    range: Range<usize>,
    omega: &mut [f64],
    biases: &mut [Vec<f64>],
) {
    let kb: [[f64; N]; N] = core::array::from_fn(|j| core::array::from_fn(|i| gain[(j, i)]));
    let kw: [f64; N] = core::array::from_fn(|i| gain[(N, i)]);
    let mut xb: [f64; N] = core::array::from_fn(|i| xb_v[i]);
    let start = range.start;
    let omega = &mut omega[range.clone()];
    let len = omega.len();
    let cols: [&[f64]; N] = core::array::from_fn(|i| &channels[i][range.clone()]);
    let mut w = *xw;
    for k in 0..len {
        let mut e = [0.0; N];
        for i in 0..N {
            e[i] = cols[i][k] - xb[i] - w;
        }
        let mut dw = 0.0;
        for i in 0..N {
            dw += kw[i] * e[i];
        }
        for j in 0..N {
            let mut acc = 0.0;
            for i in 0..N {
                acc += kb[j][i] * e[i];
            }
            xb[j] += acc;
        }
        w += dw;
        omega[k] = w;
        if !biases.is_empty() {
            for j in 0..N {
                biases[j][start + k] = xb[j];
            }
        }
    }
    xb_v.copy_from_slice(&xb);
    *xw = w;
}

/// Steady kernel for any N (plain slices, one scratch buffer), over the samples `range`, as
/// [`fixed`].
pub(super) fn dynamic(
    gain: &DMatrix<f64>,
    xb: &mut [f64],
    xw: &mut f64,
    channels: &[Vec<f64>],
    range: Range<usize>,
    omega: &mut [f64],
    biases: &mut [Vec<f64>],
) {
    let n = xb.len();
    // Row-major copy: kb[j·n + i] = K[j, i] for j < n; kw[i] = K[n, i].
    let kb: Vec<f64> = (0..n * n).map(|t| gain[(t / n, t % n)]).collect();
    let kw: Vec<f64> = (0..n).map(|i| gain[(n, i)]).collect();
    let mut e = vec![0.0; n];
    let mut w = *xw;
    for k in range {
        for ((ei, c), b) in e.iter_mut().zip(channels).zip(xb.iter()) {
            *ei = c[k] - b - w;
        }
        let dw: f64 = kw.iter().zip(&e).fold(0.0, |a, (g, v)| a + g * v);
        for (xj, row) in xb.iter_mut().zip(kb.chunks_exact(n)) {
            *xj += row.iter().zip(&e).fold(0.0, |a, (g, v)| a + g * v);
        }
        w += dw;
        omega[k] = w;
        if !biases.is_empty() {
            for (b, x) in biases.iter_mut().zip(xb.iter()) {
                b[k] = *x;
            }
        }
    }
    *xw = w;
}
