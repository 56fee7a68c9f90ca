//! # gyroarray
//!
//! Simulation, fusion and analysis of a correlated MEMS gyroscope array, after
//! L. Xue et al., "Analysis of Correlation in MEMS Gyroscope Array and its Influence on
//! Accuracy Improvement for the Combined Angular Rate Signal", Micromachines 2018, 9(1), 22.
//! Equation numbers in the docs are the paper's.
//!
//! ## Conventions
//! - **Units.** Internally time is in s and rate in °/s. Noise terms are given and reported
//!   in the paper's units (ARW °/√h, RRW °/h/√h, bias °/h, √q_ω °/h/√s); [`units`] is the
//!   only place that converts between them.
//! - **Spectra** are one-sided; noise density is √PSD in °/s/√Hz.
//! - **Allan deviation** uses the overlapping estimator (IEEE Std 952, NIST SP 1065) with
//!   τ = m·τ₀ in seconds.
//! - **Random numbers** come from ChaCha8 ([`sim::rng::SimRng`], the stream of
//!   `rand_chacha::ChaCha8Rng`) seeded with a `u64`,
//!   normal draws from `rand_distr::StandardNormal` (ziggurat, computed with `libm`), so the
//!   same seed gives the same numbers natively and in WebAssembly.
//! - **Rates in records** are stored channel-major: one `Vec<f64>` per gyro.
//!
//! ## Layout
//! The modules follow the paper's pipeline:
//! - [`units`]: the only conversions between the paper's units and the internal ones.
//! - [`model`]: the array's config (JSON, units in the key names), its validation into an
//!   [`model::ArrayModel`], and the [`model::presets`] of the paper's runs.
//! - [`sim`]: the correlated-array simulator (Section 5.1) and its generator.
//! - [`record`]: a record of gyro outputs, simulated or read.
//! - [`fusion`]: the Kalman filter of eqs (3)–(10) ([`fusion::kf`]), the combiners
//!   ([`fusion::combine`]), the frequency response ([`fusion::freq`]) and the theory of
//!   Section 4 ([`fusion::theory`]).
//! - [`analysis`]: Allan deviation, noise density, noise terms and correlation estimates.
//! - [`io`]: readers and writers of records, and exports for other tools.
//! - [`reproduce`]: the paper's tables and figures as data, beside its numbers.
//! - [`passport`]: a noise model's terms in IEEE 952 units, per sample, and in the fields
//!   of Kalibr, VINS, MATLAB, gnss-ins-sim and ROS.
//! - [`format`]: numbers and tables as the CLI and the page show them.
//! - [`catalogue`]: the named choices (presets, results, methods) as enums.
//! - [`error_kind`]: which input a refusal names, for a form to show it there.
//! - [`classroom`]: the page's exercises, their answers computed for the settings at hand.
//! - `par`: independent work (channels, τ, replicas) on every core with the `parallel`
//!   feature, one after the other without it; the same bits either way.

// The core computes; printing is the CLI's job.
#![cfg_attr(not(test), deny(clippy::print_stdout, clippy::print_stderr))]

pub mod analysis;
pub mod catalogue;
pub mod classroom;
pub mod error_kind;
pub mod format;
pub mod fusion;
pub mod io;
pub mod model;
pub(crate) mod par;
pub mod passport;
pub mod record;
pub mod reproduce;
pub mod sim;
pub mod units;

pub use catalogue::Catalogue;
