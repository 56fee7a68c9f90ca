//! Conservative noise terms: each term raised to its one-sided upper confidence bound.
//!
//! A filter tuned with noise terms below the truth is overconfident, which is worse than
//! one tuned slightly above it; Lethander & Taylor ("Conservative Estimation of Inertial
//! Sensor Errors Using Allan Variance Data", NAVIGATION 70(3), 2023) argue for terms that
//! overbound the truth, and for saying how. Here each term is raised independently: the
//! Allan fit estimates the σ² coefficients c = N², B², K² with standard errors s_c, and
//! the bound at one-sided level p is c_U = c + z_p·s_c (the fit's estimate taken as
//! normal), so the term's bound is √(N² + 2·z_p·N·s_N), since s_c = 2·N·s_N. That is a
//! per-term bound, not Lethander & Taylor's joint fit of a model that overbounds the Allan
//! curve's confidence limit at every τ. Terms given without uncertainty (typed in, from a
//! datasheet) are kept as given, and the files say so.

use serde::Serialize;

use super::{Coefficient, PassportError, SensorModel};
use crate::analysis::allan::chi2::chi2_quantile;

/// The level and what it does.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub(crate) struct Conservative {
    /// One-sided confidence level p (0.5 < p < 1).
    pub(crate) level: f64,
    /// The standard normal quantile z_p.
    pub(crate) z: f64,
}

impl Conservative {
    /// The bounds at `level`.
    ///
    /// # Errors
    /// A level outside (0.5, 1).
    pub(crate) fn at(level: f64) -> Result<Conservative, PassportError> {
        if !(level > 0.5 && level < 1.0) {
            return Err(PassportError::BadLevel(level));
        }
        Ok(Conservative {
            level,
            z: normal_quantile(level),
        })
    }

    /// The upper bound of `c`: √(v² + 2·z·v·s); `c` itself without an error.
    pub(crate) fn bound(&self, c: Coefficient) -> Coefficient {
        match c.std_err {
            Some(s) => Coefficient {
                value: libm::sqrt(c.value * c.value + 2.0 * self.z * c.value * s),
                std_err: Some(s),
            },
            None => c,
        }
    }

    /// `m` with every term at its bound.
    pub(crate) fn apply(&self, m: &SensorModel) -> SensorModel {
        SensorModel {
            white: m.white.map(|c| self.bound(c)),
            bias_instability: m.bias_instability.map(|c| self.bound(c)),
            random_walk: m.random_walk.map(|c| self.bound(c)),
            ..m.clone()
        }
    }

    /// What was done, in words (written in every file).
    pub(crate) fn describe(&self) -> String {
        format!(
            "Conservative values: each estimated term is its one-sided {} % upper confidence bound, √(v² + 2·{}·v·s) for a term v with standard error s (the σ² coefficient v² raised by z = {} of its standard errors 2·v·s; after Lethander & Taylor, NAVIGATION 2023, one term at a time). Terms given without uncertainty are kept as given.",
            crate::format::number(self.level * 100.0, 6),
            crate::format::sig(self.z, 4),
            crate::format::sig(self.z, 4),
        )
    }
}

/// The standard normal quantile for p > 0.5, from χ²₁ = Z²: z_p = √χ²_{2p−1}(1).
fn normal_quantile(p: f64) -> f64 {
    libm::sqrt(chi2_quantile(2.0 * p - 1.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_quantiles_match_the_table() {
        // Standard normal table: z(0.8413) = 1.000, z(0.95) = 1.6449, z(0.975) = 1.9600,
        // z(0.99) = 2.3263.
        for (p, z) in [
            (0.841_344_746, 1.0),
            (0.95, 1.644_854),
            (0.975, 1.959_964),
            (0.99, 2.326_348),
        ] {
            assert!(
                (normal_quantile(p) - z).abs() < 1e-5,
                "{p}: {}",
                normal_quantile(p)
            );
        }
    }

    #[test]
    fn bound_raises_the_variance_coefficient_by_z_errors() {
        let c = Conservative::at(0.95).unwrap();
        let v = Coefficient {
            value: 2.0,
            std_err: Some(0.1),
        };
        let b = c.bound(v);
        // c = 4, s_c = 2·2·0.1 = 0.4: c_U = 4 + 1.644854·0.4.
        assert!((b.value * b.value - (4.0 + 1.644_854 * 0.4)).abs() < 1e-5);
        assert!(b.value > v.value && b.value < v.value + 1.645 * 0.1 + 1e-12);
        assert_eq!(c.bound(Coefficient::given(3.0)), Coefficient::given(3.0));
        let higher = Conservative::at(0.99).unwrap().bound(v);
        assert!(higher.value > b.value);
        for bad in [0.5, 1.0, 0.2, f64::NAN, 95.0] {
            assert!(Conservative::at(bad).is_err(), "{bad}");
        }
    }
}
