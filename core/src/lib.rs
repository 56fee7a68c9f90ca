//! # gyroarray
//!
//! Simulation, fusion and analysis of a correlated MEMS gyroscope array, after
//! L. Xue et al., "Analysis of Correlation in MEMS Gyroscope Array and its Influence on
//! Accuracy Improvement for the Combined Angular Rate Signal", Micromachines 2018, 9(1), 22.
//! Equation numbers in the docs are the paper's.
//!
//! ## Conventions
//! - **Units.** Internally time is in s and rate in °/s. Noise terms are given and reported
//!   in the paper's units (ARW °/√h, RRW °/h^1.5, bias °/h, √q_ω °/h/√s); [`units`] is the
//!   only place that converts between them.
//! - **Spectra** are one-sided; noise density is √PSD in °/s/√Hz.
//! - **Allan deviation** uses the overlapping estimator (IEEE Std 952, NIST SP 1065) with
//!   τ = m·τ₀ in seconds.
//! - **Random numbers** come from ChaCha8 ([`rng::SimRng`], the stream of
//!   `rand_chacha::ChaCha8Rng`) seeded with a `u64`,
//!   normal draws from `rand_distr::StandardNormal` (ziggurat, computed with `libm`), so the
//!   same seed gives the same numbers natively and in WebAssembly.
//! - **Rates in records** are stored channel-major: one `Vec<f64>` per gyro.

pub mod allan;
pub mod array_fit;
pub mod combine;
pub mod config;
pub mod correlation;
pub mod csv;
pub mod export;
pub mod freq;
pub mod fusion;
pub mod identify;
pub mod input;
pub mod kf;
pub mod model;
pub mod npy;
pub mod presets;
pub mod psd;
pub mod record;
pub mod reproduce;
pub mod rng;
pub mod sim;
pub mod summary;
pub mod theory;
pub mod units;
