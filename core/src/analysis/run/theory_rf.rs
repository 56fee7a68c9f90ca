//! The theory's reduction factors for an identified model, with their standard errors by the
//! delta method over the model's estimated parameters.

use super::*;

/// An identified model as parameters with their standard errors: each gyro's ARW and RRW
/// (internal units) and the RRW correlation ρ_ij, i > j.
pub(super) struct EstimatedModel {
    /// ARW N_i, °/√s, and its standard error.
    arw: Vec<(f64, f64)>,
    /// RRW K_i, °/s/√s, and its standard error (0 for a typed RRW, taken as exact).
    rrw: Vec<(f64, f64)>,
    /// ρ_ij and its standard error, row by row below the diagonal.
    rho: Vec<(f64, f64)>,
}

/// The parameters of an [`EstimatedModel`] as matrices.
pub(super) struct ModelMatrices {
    qb: DMatrix<f64>,
    r: DMatrix<f64>,
}

impl EstimatedModel {
    fn params(&self) -> Vec<(f64, f64)> {
        self.arw
            .iter()
            .chain(&self.rrw)
            .chain(&self.rho)
            .copied()
            .collect()
    }

    fn matrices(&self, p: &[f64]) -> ModelMatrices {
        let n = self.arw.len();
        let (arw, rest) = p.split_at(n);
        let (rrw, rho) = rest.split_at(n);
        let mut corr = DMatrix::identity(n, n);
        let mut k = 0;
        for i in 0..n {
            for j in 0..i {
                corr[(i, j)] = rho[k];
                corr[(j, i)] = rho[k];
                k += 1;
            }
        }
        ModelMatrices {
            qb: DMatrix::from_fn(n, n, |i, j| rrw[i] * rrw[j] * corr[(i, j)]),
            r: DMatrix::from_fn(n, n, |i, j| if i == j { arw[i] * arw[i] } else { 0.0 }),
        }
    }

    /// One standard error of `f` of the model, by the delta method with central differences
    /// (the parameters' errors taken as independent); `None` if `f` cannot be evaluated.
    pub(super) fn std_err(&self, f: impl Fn(&ModelMatrices) -> Option<f64>) -> Option<f64> {
        let p = self.params();
        let values: Vec<f64> = p.iter().map(|x| x.0).collect();
        let mut var = 0.0;
        for (k, &(v, se)) in p.iter().enumerate() {
            if se == 0.0 {
                continue;
            }
            let h = (1e-4 * v.abs()).max(1e-3 * se);
            let at = |d: f64| {
                let mut q = values.clone();
                q[k] = v + d;
                f(&self.matrices(&q))
            };
            let g = (at(h)? - at(-h)?) / (2.0 * h);
            var += g * g * se * se;
        }
        Some(libm::sqrt(var))
    }
}

/// The theory's (RRW, ARW) reduction factors of `method` for the matrices `m`.
pub(super) fn theory_rfs(
    method: FusionMethod,
    m: &ModelMatrices,
    q_omega: f64,
) -> (Option<f64>, Option<f64>) {
    let n = m.qb.nrows();
    let weights = match method {
        FusionMethod::Mean => Some(DVector::from_element(n, 1.0 / n as f64)),
        FusionMethod::Optimal => theory::optimal_weights(&m.qb).ok(),
        FusionMethod::Kalman | FusionMethod::KalmanTimeVarying => {
            theory::kalman_dc_weights(&m.qb, q_omega).ok()
        }
    };
    let rrw = match method {
        FusionMethod::Mean => Some(theory::mean_reduction_factor(&m.qb)),
        _ => theory::reduction_factors(&m.qb).ok().map(|r| r.rf_vs_mean),
    };
    (rrw, weights.map(|w| arw_rf(&m.r, &w)))
}

/// The identified model's parameters with their errors: each channel's ARW and RRW (a typed
/// RRW has no error) and the Allan covariance's ρ (no error where it was assumed, or where
/// independence replaced an estimate not fit for a model).
pub(super) fn estimated_model(
    channels: &[ChannelAnalysis],
    config: &ArrayConfig,
    allan: Option<Result<&Estimate, &CorrelationError>>,
) -> Option<EstimatedModel> {
    use crate::model::config::{Correlation, PerGyro};
    let n = channels.len();
    let each = |p: &PerGyro| match p {
        PerGyro::Shared(v) => vec![*v; n],
        PerGyro::Each(v) => v.clone(),
    };
    let (arw_cfg, rrw_cfg) = (each(&config.arw_deg_rt_h), each(&config.rrw_deg_h_rt_h));
    let arw = channels
        .iter()
        .zip(&arw_cfg)
        .map(|(c, &v)| {
            let se = c.output.arw_deg_rt_h.map_or(0.0, |a| a.std_err);
            (units::arw_to_internal(v), units::arw_to_internal(se))
        })
        .collect();
    let rrw = channels
        .iter()
        .zip(&rrw_cfg)
        .map(|(c, &v)| {
            let se = c
                .output
                .rrw_deg_h_rt_h
                .filter(|r| r.value == v)
                .map_or(0.0, |r| r.std_err);
            (units::rrw_to_internal(v), units::rrw_to_internal(se))
        })
        .collect();
    let corr: Vec<Vec<f64>> = match &config.rrw_correlation {
        Correlation::Matrix(m) => m.clone(),
        Correlation::Constant(c) => (0..n)
            .map(|i| (0..n).map(|j| if i == j { 1.0 } else { *c }).collect())
            .collect(),
    };
    // The estimate's errors only where the model uses the estimate itself.
    let se = allan
        .and_then(|a| a.ok())
        .filter(|e| e.usable_for_model())
        .and_then(|e| e.std_err.clone());
    let mut rho = Vec::new();
    for i in 0..n {
        for j in 0..i {
            let s = se.as_ref().map_or(0.0, |s| s[i][j]);
            rho.push((corr[i][j], if s.is_finite() { s } else { 0.0 }));
        }
    }
    Some(EstimatedModel { arw, rrw, rho })
}

/// √((tr R/N) / gᵀRg): how much less white noise an output with low-frequency weights `g`
/// has than the mean single gyro.
pub(super) fn arw_rf(r: &DMatrix<f64>, g: &DVector<f64>) -> f64 {
    let n = r.nrows() as f64;
    libm::sqrt((r.trace() / n) / (g.transpose() * r * g)[(0, 0)])
}
