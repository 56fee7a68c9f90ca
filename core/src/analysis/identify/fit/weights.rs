//! The weights of the generalized least-squares fit: each point's EDF from the model's
//! dominant noise, and the estimates' correlation across τ from the model's spectra.

use super::*;

/// The power-law noise that contributes most to the model σ² at point `i` (a rate ramp
/// counts as random-walk FM, the steepest type with an EDF; a Gauss–Markov term as the
/// type of its local slope).
fn dominant(data: &Data, a: &DMatrix<f64>, coef: &Coef, tau_c: Option<f64>, i: usize) -> NoiseType {
    let (j, _) = (0..COLUMNS)
        .map(|j| (j, a[(i, j)] * coef[j]))
        .fold((1, f64::NEG_INFINITY), |b, c| if c.1 > b.1 { c } else { b });
    match j {
        0 => NoiseType::WhitePm,
        1 => NoiseType::WhiteFm,
        2 => NoiseType::FlickerFm,
        GM => {
            let tc = tau_c.unwrap_or(1.0);
            let at = |t: f64| libm::log(markov::ieee952_avar(1.0, tc, t));
            let t = data.tau[i];
            let slope = (at(t * 1.01) - at(t / 1.01)) / (2.0 * libm::log(1.01));
            if slope > 0.5 {
                NoiseType::RandomWalkFm
            } else if slope > -0.5 {
                NoiseType::FlickerFm
            } else {
                NoiseType::WhiteFm
            }
        }
        _ => NoiseType::RandomWalkFm,
    }
}

/// EDF of point `i` for the noise the model `coef` makes dominant there (Greenhall's
/// algorithm, overlapping estimator, the point's windows as one stretch of
/// n_terms + 2m phase points). The curve's own EDF assumes the noise identified from the
/// data at each τ, which at long τ rests on few points and can be far off (white FM taken
/// for flicker PM multiplies the EDF by ~20); the fit's weights use the model's instead.
pub(super) fn model_edf(
    data: &Data,
    a: &DMatrix<f64>,
    coef: &Coef,
    tau_c: Option<f64>,
    i: usize,
) -> f64 {
    let m = data.m[i];
    let noise = dominant(data, a, coef, tau_c, i);
    greenhall_edf(noise, data.n_terms[i] + 2 * m, m, Stride::Overlapping)
}

/// Design of the fit: the five power-law bases and, for correlation time `tau_c`, the
/// Gauss–Markov column (the Allan variance of a unit-variance rate).
pub(super) fn design(data: &Data, tau_c: Option<f64>) -> DMatrix<f64> {
    DMatrix::from_fn(data.tau.len(), COLUMNS, |i, j| match (j, tau_c) {
        (GM, Some(tc)) => markov::avar(data.m[i], data.tau0, tc),
        (GM, None) => 0.0,
        _ => Term::POWER_LAW[j].basis(data.tau[i]),
    })
}

pub(super) fn model_at(a: &DMatrix<f64>, coef: &Coef, i: usize) -> f64 {
    (0..COLUMNS).map(|j| a[(i, j)] * coef[j]).sum()
}

/// The Gauss–Markov term's integrals for the correlation, when the fit holds one.
pub(super) struct Markov {
    pub(super) tau_c: f64,
    pub(super) integrals: Vec<crate::analysis::identify::spectral::MarkovAcc>,
}

/// Generalized least squares with covariance D ρ D: D from var(σ̂²) ≈ 2σ⁴/ν and ρ
/// from the spectrum of the current model, both re-estimated from the fitted model
/// (not the noisy data, which would favour low points) until they settle or `rounds` pass.
/// Returns the solution, its system and the rounds used.
pub(super) fn weighted_fit(
    data: &Data,
    a: &DMatrix<f64>,
    allowed: u32,
    markov: Option<&Markov>,
    rounds: usize,
) -> (Solution, System, usize) {
    let n = data.tau.len();
    let mut reference = data.avar.clone();
    let mut previous: Option<Coef> = None;
    let mut round = 0;
    let tau_c = markov.map(|g| g.tau_c);
    loop {
        round += 1;
        let edf: Vec<f64> = match &previous {
            Some(c) => (0..n).map(|i| model_edf(data, a, c, tau_c, i)).collect(),
            None => data.edf.to_vec(),
        };
        let sd: Vec<f64> = (0..n)
            .map(|i| {
                let ramp = previous.map_or(0.0, |c| a[(i, RAMP)] * c[RAMP]);
                sd_of(reference[i], ramp, edf[i])
            })
            .collect();
        let rho = previous.and_then(|c| {
            let power = [c[0], c[1], c[2], c[3], c[4]];
            let part = markov.filter(|_| c[GM] > 0.0).map(|g| MarkovPart {
                variance: c[GM],
                integrals: &g.integrals,
            });
            correlation(data.plan.integrals(), n, &power, part)
        });
        let sys = System::new(a, &data.avar, &sd, rho.as_ref());
        let sol = best_subset(&sys, allowed);
        let mut change: f64 = 0.0;
        for (i, r) in reference.iter_mut().enumerate() {
            let m = model_at(a, &sol.coef, i) - a[(i, RAMP)] * sol.coef[RAMP];
            let next = if m > 0.0 { m } else { data.avar[i] };
            change = change.max((next - *r).abs() / *r);
            *r = next;
        }
        let settled = previous.is_some() && change < 1e-9;
        previous = Some(sol.coef);
        if settled || round >= rounds {
            return (sol, sys, round);
        }
    }
}

/// Standard deviation of σ̂² at a point whose random part of the model is `random`, its
/// rate ramp part R²τ²/2 = `ramp` and its EDF `edf`. The random part gives 2σ_r⁴/ν. A ramp
/// makes every Allan difference Rτ + d_k, so σ̂² gains Rτ·mean(d_k) as well; over
/// overlapping windows that mean telescopes (to the difference of the last and first m
/// cluster means over n), so its variance is of order 1/ν² rather than 1/ν: taken as
/// 4σ_R²σ_r²/ν² with σ_R² the ramp part.
pub(super) fn sd_of(random: f64, ramp: f64, edf: f64) -> f64 {
    libm::sqrt(2.0 * random * random / edf + 4.0 * ramp * random / (edf * edf))
}
