//! Named configurations that set up the paper's runs (docs/model.md §7).
//!
//! The paper leaves some settings out; the choices made here are:
//! - **Table 1** (`table1-rho…`): N = 8, T = 0.1 s, RRW 600 °/h/√h, ARW 0.0833 °/√h,
//!   constant ρ, as in Section 5.1. Not stated in the paper and chosen here: a record of
//!   3600 s (36 000 samples per gyro, long enough for the +½ slope at τ = 3 s and beyond to be
//!   well sampled) and √q_ω = 11 500 °/h/√s, the value the paper gives for its experiment.
//! - **experiment**: the four-gyro array of Section 5.2: 200 Hz, 0.5 h, ARW 1.57 °/√h and the
//!   Test 1 RRW correlation matrix (Table 2), √q_ω = 11 500 °/h/√s. The paper does not give the
//!   single gyro's RRW; it is chosen so that the model's Allan minimum equals Table 5's single-
//!   gyro bias drift of 224.2 °/h: for σ²(τ) = N²/τ + K²τ/3 the minimum is 2NK/√3, so
//!   K = √3·B²/(2N), which is [`EXPERIMENT_RRW_DEG_H_RT_H`] (checked in the tests).

use crate::catalogue::{name_traits, Catalogue};
use crate::model::config::{ArrayConfig, Correlation, FilterConfig, InputProfile, PerGyro};

/// Table 1's four correlation factors, in the paper's row order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Table1Rho {
    /// ρ = 0.
    Zero,
    /// ρ = 0.2.
    Plus0_2,
    /// ρ = −0.130.
    Minus0_130,
    /// ρ = −0.142, just inside the bound −1/7 for eight gyros.
    Minus0_142,
}

impl Table1Rho {
    /// The four, in the paper's row order.
    pub(crate) const ALL: [Table1Rho; 4] = [
        Table1Rho::Zero,
        Table1Rho::Plus0_2,
        Table1Rho::Minus0_130,
        Table1Rho::Minus0_142,
    ];

    /// The correlation factor ρ.
    pub(crate) fn rho(self) -> f64 {
        match self {
            Table1Rho::Zero => 0.0,
            Table1Rho::Plus0_2 => 0.2,
            Table1Rho::Minus0_130 => -0.130,
            Table1Rho::Minus0_142 => -0.142,
        }
    }

    /// Table 1's four ρ as numbers, in the paper's row order.
    pub fn values() -> [f64; 4] {
        Table1Rho::ALL.map(Table1Rho::rho)
    }
}

/// A named configuration of the paper's runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Preset {
    /// Table 1's simulation with one of its correlations ([`table1`]).
    Table1(Table1Rho),
    /// The four-gyro experiment of Section 5.2 ([`experiment`]).
    Experiment,
    /// Figure 2's filter ([`figure2`]).
    Figure2,
}

impl Catalogue for Preset {
    const KIND: &'static str = "preset";
    const ALL: &'static [Preset] = &[
        Preset::Table1(Table1Rho::Zero),
        Preset::Table1(Table1Rho::Plus0_2),
        Preset::Table1(Table1Rho::Minus0_130),
        Preset::Table1(Table1Rho::Minus0_142),
        Preset::Experiment,
        Preset::Figure2,
    ];

    fn name(self) -> &'static str {
        match self {
            Preset::Table1(Table1Rho::Zero) => "table1-rho0",
            Preset::Table1(Table1Rho::Plus0_2) => "table1-rho0.2",
            Preset::Table1(Table1Rho::Minus0_130) => "table1-rho-0.13",
            Preset::Table1(Table1Rho::Minus0_142) => "table1-rho-0.142",
            Preset::Experiment => "experiment",
            Preset::Figure2 => "figure2",
        }
    }

    fn label(self) -> &'static str {
        match self {
            Preset::Table1(Table1Rho::Zero) => "Table 1, ρ = 0",
            Preset::Table1(Table1Rho::Plus0_2) => "Table 1, ρ = 0.2",
            Preset::Table1(Table1Rho::Minus0_130) => "Table 1, ρ = −0.130",
            Preset::Table1(Table1Rho::Minus0_142) => "Table 1, ρ = −0.142",
            Preset::Experiment => "Experiment: 4 gyros, Table 2 correlations",
            Preset::Figure2 => "Figure 2: ARW 0.1667, RRW 600, 100 Hz",
        }
    }
}

name_traits!(Preset);

impl Preset {
    /// The preset's configuration.
    pub fn config(self) -> ArrayConfig {
        match self {
            Preset::Table1(rho) => table1(rho.rho()),
            Preset::Experiment => experiment(),
            Preset::Figure2 => figure2(),
        }
    }
}

/// Table 2 (Test 1): measured RRW correlation matrix of the four-gyro array.
pub(crate) const TABLE2_CORRELATION: [[f64; 4]; 4] = [
    [1.0, 0.2761, -0.4165, -0.0209],
    [0.2761, 1.0, -0.0800, 0.0295],
    [-0.4165, -0.0800, 1.0, 0.0864],
    [-0.0209, 0.0295, 0.0864, 1.0],
];

/// Single-gyro ARW of the experiment (Table 5), °/√h.
pub(crate) const EXPERIMENT_ARW_DEG_RT_H: f64 = 1.57;
/// Single-gyro bias drift (Allan minimum) of the experiment (Table 5), °/h.
#[cfg(test)]
pub(crate) const EXPERIMENT_BIAS_DRIFT_DEG_H: f64 = 224.2;
/// Single-gyro RRW chosen for the experiment preset, °/h/√h: √3·B²/(2N) with B and N of
/// Table 5 in internal units, converted back (see the module docs).
pub(crate) const EXPERIMENT_RRW_DEG_H_RT_H: f64 = 27_727.0;

/// The Table 1 configuration for correlation `rho`.
pub fn table1(rho: f64) -> ArrayConfig {
    ArrayConfig {
        sample_rate_hz: 10.0,
        duration_s: 3600.0,
        seed: 1,
        gyros: 8,
        arw_deg_rt_h: PerGyro::Shared(0.0833),
        rrw_deg_h_rt_h: PerGyro::Shared(600.0),
        rrw_correlation: Correlation::Constant(rho),
        arw_correlation: Correlation::Constant(0.0),
        bias_instability_deg_h: PerGyro::Shared(0.0),
        gauss_markov_sigma_deg_h: PerGyro::Shared(0.0),
        gauss_markov_time_s: PerGyro::Shared(0.0),
        rate_ramp_deg_h2: PerGyro::Shared(0.0),
        constant_bias_deg_h: PerGyro::Shared(0.0),
        angle_quantization_deg: PerGyro::Shared(0.0),
        quantization_deg_s: PerGyro::Shared(0.0),
        range_deg_s: None,
        input: InputProfile::Zero,
        filter: FilterConfig::default(),
    }
}

/// The four-gyro experiment of Section 5.2 with the Table 2 correlations.
pub fn experiment() -> ArrayConfig {
    ArrayConfig {
        sample_rate_hz: 200.0,
        duration_s: 1800.0,
        gyros: 4,
        arw_deg_rt_h: PerGyro::Shared(EXPERIMENT_ARW_DEG_RT_H),
        rrw_deg_h_rt_h: PerGyro::Shared(EXPERIMENT_RRW_DEG_H_RT_H),
        rrw_correlation: Correlation::Matrix(
            TABLE2_CORRELATION.iter().map(|r| r.to_vec()).collect(),
        ),
        ..table1(0.0)
    }
}

/// Figure 2's filter (Section 2): ARW 0.1667 °/√h, RRW 600 °/h/√h, T = 0.01 s, shown over 100
/// steps. The paper does not give N or q_ω; this uses N = 8 (its simulation's array, constant
/// ρ = 0) and the default √q_ω, over a 10 s record.
pub fn figure2() -> ArrayConfig {
    ArrayConfig {
        sample_rate_hz: 100.0,
        duration_s: 10.0,
        arw_deg_rt_h: PerGyro::Shared(0.1667),
        ..table1(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units;

    #[test]
    fn every_preset_validates() {
        for &preset in Preset::ALL {
            let cfg = preset.config();
            cfg.validate().unwrap_or_else(|e| panic!("{preset}: {e}"));
        }
    }

    #[test]
    fn names_parse_and_table1_presets_carry_their_rho() {
        crate::catalogue::check_round_trip::<Preset>();
        assert!("table1".parse::<Preset>().is_err());
        for (name, rho) in [
            ("table1-rho0", 0.0),
            ("table1-rho0.2", 0.2),
            ("table1-rho-0.13", -0.13),
            ("table1-rho-0.142", -0.142),
        ] {
            let preset: Preset = name.parse().unwrap();
            assert_eq!(
                preset.config().rrw_correlation,
                Correlation::Constant(rho),
                "{name}"
            );
        }
        assert_eq!(Table1Rho::values(), [0.0, 0.2, -0.13, -0.142]);
    }

    #[test]
    fn experiment_rrw_gives_the_table5_allan_minimum() {
        let n = units::arw_to_internal(EXPERIMENT_ARW_DEG_RT_H);
        let k = units::rrw_to_internal(EXPERIMENT_RRW_DEG_H_RT_H);
        let sigma_min = libm::sqrt(2.0 * n * k / libm::sqrt(3.0));
        let b = units::bias_from_internal(sigma_min);
        assert!((b - EXPERIMENT_BIAS_DRIFT_DEG_H).abs() < 0.01, "{b}");
    }
}
