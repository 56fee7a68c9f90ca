//! The Gauss–Markov term's correlation time: a scan over trial τc, then Gauss–Newton steps.

use super::*;

/// The correlation time of the Gauss–Markov term that fits best: a scan over trial τc
/// ([`SCAN_PER_OCTAVE`] per octave, the Allan peak 1.89 τc inside the curve's τ range) with
/// few weight rounds and the power-law correlation, then a parabola through the best three.
fn scan_tau_c(data: &Data) -> Option<f64> {
    let (first, last) = (data.tau[0], *data.tau.last()?);
    let (lo, hi) = (libm::log(2.0 * first / 1.89), libm::log(0.5 * last / 1.89));
    if hi <= lo {
        return None;
    }
    let step = core::f64::consts::LN_2 / SCAN_PER_OCTAVE as f64;
    let count = ((hi - lo) / step) as usize + 1;
    let ssr = |log_tc: f64| {
        let a = design(data, Some(libm::exp(log_tc)));
        let (sol, _, _) = weighted_fit(data, &a, POWER_LAW | 1 << GM, None, SCAN_ITERATIONS);
        (sol.coef[GM] > 0.0).then_some(sol.ssr)
    };
    let trials: Vec<(f64, f64)> = (0..count)
        .map(|k| lo + step * k as f64)
        .filter_map(|x| ssr(x).map(|s| (x, s)))
        .collect();
    let best = trials
        .iter()
        .enumerate()
        .min_by(|a, b| a.1 .1.total_cmp(&b.1 .1))?
        .0;
    let (x, s) = trials[best];
    if best == 0 || best + 1 == trials.len() {
        return Some(libm::exp(x));
    }
    let (s0, s2) = (trials[best - 1].1, trials[best + 1].1);
    let curvature = s0 - 2.0 * s + s2;
    let shift = if curvature > 0.0 {
        (0.5 * (s0 - s2) / curvature).clamp(-1.0, 1.0) * step
    } else {
        0.0
    };
    Some(libm::exp(x + shift))
}

/// Gauss–Newton steps on ln τc at most.
const NEWTON_STEPS: usize = 6;

/// ln τc refined from `tau_c` by Gauss–Newton steps on the full weighted fit (the design's
/// derivative in ln τc beside the other columns); the correlation's integrals stay those
/// of `markov` (their τc changes little, and they are the costly part).
fn refine_tau_c(data: &Data, markov: &mut Markov) {
    for _ in 0..NEWTON_STEPS {
        let a = design(data, Some(markov.tau_c));
        let (sol, sys, _) = weighted_fit(
            data,
            &a,
            POWER_LAW | 1 << GM,
            Some(markov),
            MAX_WEIGHT_ITERATIONS,
        );
        if sol.coef[GM] <= 0.0 {
            return;
        }
        let jac: Vec<f64> = data
            .m
            .iter()
            .map(|&m| sol.coef[GM] * markov::avar_dlog_tau_c(m, data.tau0, markov.tau_c))
            .collect();
        let Some(jw) = sys.whiten(&jac) else { return };
        let cols: Vec<usize> = (0..COLUMNS).filter(|&j| sol.coef[j] > 0.0).collect();
        let mut aug = DMatrix::zeros(jw.len(), cols.len() + 1);
        for (c, &j) in cols.iter().enumerate() {
            aug.set_column(c, &sys.column(j));
        }
        aug.set_column(cols.len(), &jw);
        let Some((step, _, _)) = least_squares(&aug, &sys.residual(&sol.coef)) else {
            return;
        };
        let d = step[cols.len()].clamp(-0.5, 0.5);
        markov.tau_c *= libm::exp(d);
        if d.abs() < 1e-4 {
            return;
        }
    }
}

/// The fit with a Gauss–Markov term, if the scan finds one.
pub(super) fn fit_gauss_markov(data: &Data) -> Option<Final> {
    let tau_c = scan_tau_c(data)?;
    let mut markov = Markov {
        tau_c,
        integrals: markov_integrals(data.m, data.tau0, data.tau0 / tau_c),
    };
    refine_tau_c(data, &mut markov);
    let f = eliminate(
        data,
        FitModel::GaussMarkov,
        Some(&markov),
        POWER_LAW | 1 << GM,
    );
    f.tau_c.is_some().then_some(f)
}
