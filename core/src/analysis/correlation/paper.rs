//! The paper's method, eqs. (12)–(17): the sample correlation of two outputs, with each
//! output's white part (from its Allan analysis) taken out.

use crate::analysis::allan::{oadev, AllanCurve, TauGrid};
use crate::analysis::identify::{identify, FitPlan, Term};
use crate::record::{Record, Series};
use crate::units;

use super::*;

/// The grid of the channels' Allan analyses in [`paper_method`].
const PAPER_GRID: TauGrid = TauGrid::Octave;

/// White-noise variance per sample, σ_n² = N²/T, from the channel's Allan analysis `curve`
/// (the fit's ARW, else the paper-style read-out).
fn white_variance(
    curve: &AllanCurve,
    period_s: f64,
    channel: usize,
    plan: &FitPlan,
) -> Result<f64, CorrelationError> {
    let id = identify(curve, plan).map_err(CorrelationError::Identify)?;
    let arw = id
        .fit
        .get(Term::AngleRandomWalk)
        .or(id.readout.get(Term::AngleRandomWalk))
        .ok_or(CorrelationError::ArwNotResolved { channel })?;
    let n = units::arw_to_internal(arw.value);
    Ok(n * n / period_s)
}

/// The fit plan [`paper_method_with`] needs for records of `len` samples at `period_s`.
pub(crate) fn paper_method_plan(len: usize, period_s: f64) -> FitPlan {
    FitPlan::for_record(len, period_s, &PAPER_GRID)
}

/// The paper's method, eqs. (12)–(17) with ρ_wb = ρ_b (see the module docs).
///
/// # Errors
/// Fewer than two channels, a channel whose Allan analysis fails or has no drift.
#[cfg(test)]
pub(crate) fn paper_method(record: &Record) -> Result<Estimate, CorrelationError> {
    paper_method_with(record, &paper_method_plan(record.len(), record.period_s()))
}

/// [`paper_method`] with the fit plan of its channels' Allan analyses, from
/// [`paper_method_plan`]: records of one length and period share it.
///
/// # Errors
/// As [`paper_method`].
///
/// # Panics
/// If `plan` is for records of another length or period (see
/// [`crate::analysis::identify::fit`]).
pub(crate) fn paper_method_with(
    record: &Record,
    plan: &FitPlan,
) -> Result<Estimate, CorrelationError> {
    paper_method_from(record, |i, y: Series<'_>| {
        white_variance(&oadev(y, &PAPER_GRID)?, y.period_s(), i + 1, plan)
    })
}

/// [`paper_method_with`] on the channels' octave Allan curves already computed
/// (`curves[i]` of channel i, as [`oadev`] with [`TauGrid::Octave`] gives them, e.g. a run
/// analysis's): the same estimate, without computing them again.
///
/// # Errors
/// As [`paper_method`].
///
/// # Panics
/// As [`paper_method_with`], and if `curves` has fewer entries than the record channels.
pub(crate) fn paper_method_on(
    record: &Record,
    curves: &[&AllanCurve],
    plan: &FitPlan,
) -> Result<Estimate, CorrelationError> {
    paper_method_from(record, |i, y: Series<'_>| {
        white_variance(curves[i], y.period_s(), i + 1, plan)
    })
}

/// The paper's method with channel i's white-noise variance per sample from `white(i, y)`.
fn paper_method_from(
    record: &Record,
    mut white: impl FnMut(usize, Series<'_>) -> Result<f64, CorrelationError>,
) -> Result<Estimate, CorrelationError> {
    let channels = record.channels();
    let n = check(channels)?;
    let mut stats = Vec::with_capacity(n);
    for (i, y) in channels.iter().enumerate() {
        let (mean, var_y) = mean_var(y);
        let var_d = var_y - white(i, record.channel(i))?;
        if var_d <= 0.0 {
            return Err(CorrelationError::NoDrift { channel: i + 1 });
        }
        stats.push((mean, var_y, var_d));
    }
    let len = channels[0].len() as f64;
    let mut rho = vec![vec![1.0; n]; n];
    for i in 0..n {
        for j in 0..i {
            let (mi, vi, di) = stats[i];
            let (mj, vj, dj) = stats[j];
            let cov = channels[i]
                .iter()
                .zip(&channels[j])
                .map(|(a, b)| (a - mi) * (b - mj))
                .sum::<f64>()
                / len;
            let rho_y = cov / libm::sqrt(vi * vj);
            let r = rho_y * libm::sqrt(vi * vj) / libm::sqrt(di * dj);
            rho[i][j] = r;
            rho[j][i] = r;
        }
    }
    Ok(Estimate::from_raw(
        rho,
        None,
        "not computed here: the paper's method has no closed-form error; see bootstrap_paper_method".into(),
        None,
        None,
    ))
}
