//! Simulation of the correlated gyro array (eqs. 1–2, Section 5.1 of the paper).
//!
//! For gyro i at sample k (t_k = k/f_s, period T):
//!
//! y_i,k = A( Q_r( sat( ω(t_k) + c_i + R_i t_k + b_i,k + g_i,k + f_i,k + n_i,k ) ) )
//!
//! - n (ARW): n_k = diag(N/√T) · L_n · z_k, z_k ~ N(0, I), L_n the lower Cholesky factor of
//!   the ARW correlation C^n;
//! - b (RRW): b_0 = 0, b_{k+1} = b_k + diag(K·√T) · L_b · z'_k, L_b the Cholesky factor of ρ
//!   (eq. 6; the paper's upper factor Δ is L_bᵀ);
//! - g (Gauss–Markov bias): first-order, g_{k+1} = φ g_k + σ√(1−φ²) z″, φ = exp(−T/τ_c),
//!   started from its stationary law N(0, σ²), independent between gyros;
//! - f (bias instability): flicker rate noise of coefficient B, a bank of Gauss–Markov
//!   processes over the record's band ([`flicker`]), independent between gyros;
//! - R t: the rate ramp, deterministic, zero at t = 0;
//! - c: constant bias; sat: saturation at ±range;
//! - Q_r: rounding of the rate to its quantization step (`quantization_deg_s`);
//! - A: angle quantization. The angle θ_{k+1} = θ_k + T·(rate), θ_0 = 0, is rounded to the
//!   step s = √12·Q, and the output is the difference of consecutive rounded angles over T,
//!   as an angle-output (pulse-counting) gyro gives. When the angle moves by more than about
//!   half a step per sample in a random way, the rounding error e is uniform and white with
//!   variance s²/12 = Q², and the output carries white angle noise of Allan variance 3Q²/τ²
//!   (IEEE Std 952's quantization term).
//!
//! Normal draws come in a fixed order from ChaCha8 seeded with the config's seed, each block
//! only when its term is present: before sample 0 the Gauss–Markov start (one per gyro),
//! then the flicker bank's start (one per pole of each gyro with B > 0, gyro by gyro); at
//! each sample the ARW block, the RRW block, the Gauss–Markov block, then the flicker drives
//! (gyro by gyro, pole by pole). So a seed gives the same record on every platform, and a
//! term that is absent leaves the others' numbers as they are.

pub mod flicker;
pub mod rng;

use crate::sim::flicker::FlickerState;
use crate::sim::rng::SimRng;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

use crate::model::ArrayModel;
use crate::record::{default_names, Record};

/// A lower-triangular correlation factor, or the identity (no multiply needed).
struct Mixer {
    lower: Option<Vec<f64>>,
    n: usize,
}

impl Mixer {
    fn new(l: &nalgebra::DMatrix<f64>) -> Mixer {
        let n = l.nrows();
        let identity = (0..n).all(|i| (0..n).all(|j| l[(i, j)] == if i == j { 1.0 } else { 0.0 }));
        let lower = (!identity).then(|| {
            let mut v = Vec::with_capacity(n * (n + 1) / 2);
            for i in 0..n {
                for j in 0..=i {
                    v.push(l[(i, j)]);
                }
            }
            v
        });
        Mixer { lower, n }
    }

    /// out_i = scale_i · (L z)_i.
    fn mix(&self, z: &[f64], scale: &[f64], out: &mut [f64]) {
        match &self.lower {
            None => {
                for i in 0..self.n {
                    out[i] = scale[i] * z[i];
                }
            }
            Some(l) => {
                let mut at = 0;
                for i in 0..self.n {
                    let mut acc = 0.0;
                    for zj in &z[..=i] {
                        acc += l[at] * zj;
                        at += 1;
                    }
                    out[i] = scale[i] * acc;
                }
            }
        }
    }
}

/// √12: the angle step of an angle quantization Q (IEEE Std 952: Q = step/√12, the
/// standard deviation of a uniform rounding error).
pub const ANGLE_STEP_PER_Q: f64 = 3.464_101_615_137_754_6;

/// Angle quantization of each gyro: the running angle and its last rounded value.
struct AngleQuantizer {
    /// Angle step of each gyro (°; 0 for none).
    step: Vec<f64>,
    /// θ_k, the unrounded angle (°).
    theta: Vec<f64>,
    /// The rounded θ_k (°).
    rounded: Vec<f64>,
}

impl AngleQuantizer {
    fn new(q: &[f64]) -> Option<AngleQuantizer> {
        q.iter().any(|&q| q > 0.0).then(|| AngleQuantizer {
            step: q.iter().map(|&q| q * ANGLE_STEP_PER_Q).collect(),
            theta: vec![0.0; q.len()],
            rounded: vec![0.0; q.len()],
        })
    }

    /// The output of gyro `i` for its rate `y` over one period at `rate_hz`: the change of
    /// the rounded angle, over the period.
    fn apply(&mut self, i: usize, y: f64, rate_hz: f64) -> f64 {
        let s = self.step[i];
        if s == 0.0 {
            return y;
        }
        self.theta[i] += y / rate_hz;
        let next = libm::round(self.theta[i] / s) * s;
        let out = (next - self.rounded[i]) * rate_hz;
        self.rounded[i] = next;
        out
    }
}

/// A running simulation: produces a record chunk by chunk with no per-sample allocation.
pub struct Simulator<'a> {
    model: &'a ArrayModel,
    rng: SimRng,
    next: usize,
    arw_mix: Mixer,
    rrw_mix: Mixer,
    arw_step: Vec<f64>,
    rrw_step: Vec<f64>,
    gm_phi: Vec<f64>,
    gm_drive: Vec<f64>,
    bias_rw: Vec<f64>,
    bias_gm: Vec<f64>,
    flicker: Option<FlickerState>,
    angle: Option<AngleQuantizer>,
    z: Vec<f64>,
    noise: Vec<f64>,
    has_arw: bool,
    has_rrw: bool,
    has_gm: bool,
    has_ramp: bool,
}

impl<'a> Simulator<'a> {
    /// Starts a simulation of `model` at sample 0 with the model's seed.
    pub fn new(model: &'a ArrayModel) -> Simulator<'a> {
        let n = model.gyros();
        let t = model.period_s();
        let sqrt_t = libm::sqrt(t);
        let arw_step: Vec<f64> = model.arw().iter().map(|&a| a / sqrt_t).collect();
        let rrw_step: Vec<f64> = model.rrw().iter().map(|&k| k * sqrt_t).collect();
        let gm_phi: Vec<f64> = model
            .gauss_markov_time_s()
            .iter()
            .map(|&tc| if tc > 0.0 { libm::exp(-t / tc) } else { 0.0 })
            .collect();
        let gm_drive: Vec<f64> = model
            .gauss_markov_sigma()
            .iter()
            .zip(&gm_phi)
            .map(|(&s, &phi)| s * libm::sqrt(1.0 - phi * phi))
            .collect();
        let has_gm = model.gauss_markov_sigma().iter().any(|&s| s > 0.0);
        let mut rng = SimRng::seed_from_u64(model.seed());
        // Stationary start of the Gauss–Markov bias: drawn before sample 0.
        let bias_gm = if has_gm {
            model
                .gauss_markov_sigma()
                .iter()
                .map(|&s| {
                    let z: f64 = StandardNormal.sample(&mut rng);
                    s * z
                })
                .collect()
        } else {
            vec![0.0; n]
        };
        let flicker = FlickerState::start(
            model.bias_instability(),
            model.sample_rate_hz(),
            model.samples(),
            &mut rng,
        );
        Simulator {
            model,
            rng,
            next: 0,
            arw_mix: Mixer::new(model.arw_cholesky()),
            rrw_mix: Mixer::new(model.rrw_cholesky()),
            has_arw: arw_step.iter().any(|&s| s > 0.0),
            has_rrw: rrw_step.iter().any(|&s| s > 0.0),
            has_ramp: model.rate_ramp().iter().any(|&r| r != 0.0),
            arw_step,
            rrw_step,
            gm_phi,
            gm_drive,
            bias_rw: vec![0.0; n],
            bias_gm,
            flicker,
            angle: AngleQuantizer::new(model.angle_quantization()),
            z: vec![0.0; n],
            noise: vec![0.0; n],
            has_gm,
        }
    }

    /// Samples not yet produced.
    pub(crate) fn remaining(&self) -> usize {
        self.model.samples() - self.next
    }

    /// Index of the next sample to be produced.
    pub fn position(&self) -> usize {
        self.next
    }

    fn draw(&mut self) {
        for z in self.z.iter_mut() {
            *z = StandardNormal.sample(&mut self.rng);
        }
    }

    /// Appends up to `max_len` samples to each of `channels` (one `Vec` per gyro) and the
    /// true rate to `truth`; returns how many were produced (0 when the record is done).
    ///
    /// # Panics
    /// If `channels.len()` differs from the number of gyros.
    pub fn fill(
        &mut self,
        channels: &mut [Vec<f64>],
        truth: &mut Vec<f64>,
        max_len: usize,
    ) -> usize {
        let n = self.model.gyros();
        assert_eq!(channels.len(), n, "one output channel per gyro");
        let len = max_len.min(self.remaining());
        let rate = self.model.sample_rate_hz();
        let quant = self.model.rate_quantization();
        let range = self.model.range();
        let bias = self.model.constant_bias();
        let ramp = self.model.rate_ramp();
        for k in self.next..self.next + len {
            let t = k as f64 / rate;
            let omega = self.model.true_rate(t);
            truth.push(omega);
            if self.has_arw {
                self.draw();
                self.arw_mix.mix(&self.z, &self.arw_step, &mut self.noise);
            }
            for i in 0..n {
                let mut y = omega + bias[i] + self.bias_rw[i] + self.bias_gm[i];
                if self.has_ramp {
                    y += ramp[i] * t;
                }
                if let Some(f) = &self.flicker {
                    y += f.now()[i];
                }
                if self.has_arw {
                    y += self.noise[i];
                }
                if let Some(r) = range {
                    y = y.clamp(-r[i], r[i]);
                }
                if quant[i] > 0.0 {
                    y = libm::round(y / quant[i]) * quant[i];
                }
                if let Some(a) = &mut self.angle {
                    y = a.apply(i, y, rate);
                }
                channels[i].push(y);
            }
            self.advance_biases();
        }
        self.next += len;
        len
    }

    fn advance_biases(&mut self) {
        let n = self.model.gyros();
        if self.has_rrw {
            self.draw();
            self.rrw_mix.mix(&self.z, &self.rrw_step, &mut self.noise);
            for i in 0..n {
                self.bias_rw[i] += self.noise[i];
            }
        }
        if self.has_gm {
            self.draw();
            for i in 0..n {
                self.bias_gm[i] = self.gm_phi[i] * self.bias_gm[i] + self.gm_drive[i] * self.z[i];
            }
        }
        if let Some(f) = &mut self.flicker {
            f.advance(&mut self.rng);
        }
    }
}

/// Simulates the whole record of `model`.
///
/// ```
/// let cfg = gyroarray::model::config::ArrayConfig::from_json(
///     r#"{"sample_rate_hz": 10, "duration_s": 2, "gyros": 3, "arw_deg_rt_h": 1}"#).unwrap();
/// let rec = gyroarray::sim::simulate(&cfg.validate().unwrap());
/// assert_eq!(rec.gyros(), 3);
/// assert_eq!(rec.len(), 20);
/// ```
///
/// # Panics
/// If a simulated sample is not finite or beyond ±1e100 °/s, which a validated model's
/// bounded terms cannot give (an internal contract).
pub fn simulate(model: &ArrayModel) -> Record {
    let n = model.gyros();
    let m = model.samples();
    let mut channels: Vec<Vec<f64>> = (0..n).map(|_| Vec::with_capacity(m)).collect();
    let mut truth = Vec::with_capacity(m);
    let mut sim = Simulator::new(model);
    sim.fill(&mut channels, &mut truth, m);
    Record::new(model.sample_rate_hz(), default_names(n), channels)
        .and_then(|r| r.with_true_rate(truth))
        .expect("a simulation of a validated model is a valid record")
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::config::ArrayConfig;

    fn model(json: &str) -> ArrayModel {
        ArrayConfig::from_json(json).unwrap().validate().unwrap()
    }

    #[test]
    fn chunked_equals_whole() {
        let m = model(
            r#"{"sample_rate_hz": 10, "duration_s": 100, "gyros": 4, "seed": 7,
                "arw_deg_rt_h": 0.5, "rrw_deg_h_rt_h": 60, "rrw_correlation": 0.3,
                "gauss_markov_sigma_deg_h": 10, "gauss_markov_time_s": 5,
                "bias_instability_deg_h": [3, 0, 1, 2], "rate_ramp_deg_h2": [0, 5e4, -1e5, 0],
                "angle_quantization_deg": [0, 0, 1e-4, 2e-4]}"#,
        );
        let whole = simulate(&m);
        let mut sim = Simulator::new(&m);
        let mut ch = vec![Vec::new(); 4];
        let mut truth = Vec::new();
        while sim.fill(&mut ch, &mut truth, 37) > 0 {}
        assert_eq!(ch, whole.channels());
    }

    #[test]
    fn same_seed_same_record_other_seed_differs() {
        let a =
            r#"{"sample_rate_hz": 10, "duration_s": 10, "gyros": 2, "seed": 1, "arw_deg_rt_h": 1}"#;
        let b = a.replace("\"seed\": 1", "\"seed\": 2");
        assert_eq!(
            simulate(&model(a)).channels(),
            simulate(&model(a)).channels()
        );
        assert_ne!(
            simulate(&model(a)).channels(),
            simulate(&model(&b)).channels()
        );
    }

    #[test]
    fn noise_free_output_is_input_plus_bias_then_saturated_and_quantized() {
        let m = model(
            r#"{"sample_rate_hz": 100, "duration_s": 1, "gyros": 2, "constant_bias_deg_h": [3600, -7200],
                "range_deg_s": 2.5, "quantization_deg_s": 0.25,
                "input": {"kind": "sine", "amplitude_deg_s": 3, "frequency_hz": 1}}"#,
        );
        let rec = simulate(&m);
        for (k, &w) in rec.true_rate().as_ref().unwrap().iter().enumerate() {
            let expect = |c: f64| ((w + c).clamp(-2.5, 2.5) / 0.25).round() * 0.25;
            assert_eq!(rec.channels()[0][k], expect(1.0));
            assert_eq!(rec.channels()[1][k], expect(-2.0));
        }
    }
}
