//! Figure 4: drift reduction factor against the number of gyros (eq 27).

use crate::error_kind::ErrorKind;
use crate::fusion::theory::{figure4_curves, RfCurve, TheoryError, FIGURE4_RHOS};

use crate::format::{sig, Cell, Table};

/// The largest N Figure 4 is drawn to here, by the CLI and the page.
pub const FIGURE4_N_MAX: usize = 20;

/// The range of the largest N the page's Figure 4 is drawn to on request.
pub const FIGURE4_N_RANGE: core::ops::RangeInclusive<usize> = 2..=200;

/// Why Figure 4 cannot be drawn as asked ([`figure4_for`]).
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum Figure4Error {
    /// A largest N that is not a whole number in [`FIGURE4_N_RANGE`].
    #[error(
        "largest N: {}; give a whole number from {} to {}",
        if .0.is_nan() { "not a number".into() } else { .0.to_string() },
        FIGURE4_N_RANGE.start(),
        FIGURE4_N_RANGE.end()
    )]
    NMax(f64),
    /// No ρ at all.
    #[error("ρ values: give one or more numbers below 1, separated by commas")]
    NoRhos,
    /// A ρ that is not finite or not below 1 ([`figure4_curves`]).
    #[error("ρ values: {0}")]
    Rho(TheoryError),
}

impl Figure4Error {
    /// The input at fault: [`ErrorKind::NMax`] or [`ErrorKind::Rhos`].
    pub fn kind(&self) -> ErrorKind {
        match self {
            Figure4Error::NMax(_) => ErrorKind::NMax,
            Figure4Error::NoRhos | Figure4Error::Rho(_) => ErrorKind::Rhos,
        }
    }
}

/// Figure 4 as asked for: the curves of `rhos` (one or more; [`figure4_curves`]) up to
/// `n_max` gyros, a whole number in [`FIGURE4_N_RANGE`].
///
/// ```
/// use gyroarray::reproduce::{figure4_for, Figure4Error};
/// assert_eq!(figure4_for(&[0.0], 10.0).unwrap()[0].points.len(), 10);
/// assert_eq!(figure4_for(&[0.0], 201.0), Err(Figure4Error::NMax(201.0)));
/// ```
///
/// # Errors
/// [`Figure4Error`]: `n_max` outside the range or not whole, no ρ, or a ρ that is not
/// finite or not below 1.
pub fn figure4_for(rhos: &[f64], n_max: f64) -> Result<Vec<RfCurve>, Figure4Error> {
    // `as` saturates: a negative or huge N lands outside the range too.
    let n = n_max as usize;
    if !(n_max.fract() == 0.0 && FIGURE4_N_RANGE.contains(&n)) {
        return Err(Figure4Error::NMax(n_max));
    }
    if rhos.is_empty() {
        return Err(Figure4Error::NoRhos);
    }
    figure4_curves(rhos, n).map_err(Figure4Error::Rho)
}

/// Figure 4 for N = 1 … `n_max`: one curve per ρ of [`FIGURE4_RHOS`], each stopping at the
/// last N for which the constant-ρ matrix is positive definite (ρ = −0.1 ends at N = 10).
/// A thin wrapper of [`figure4_curves`].
///
/// ```
/// let curves = gyroarray::reproduce::figure4(12);
/// assert_eq!(curves[0].points.last().unwrap().0, 10); // ρ = −0.1
/// ```
///
/// # Panics
/// Never: every ρ of [`FIGURE4_RHOS`] is below 1.
pub fn figure4(n_max: usize) -> Vec<RfCurve> {
    figure4_curves(&FIGURE4_RHOS, n_max).expect("FIGURE4_RHOS are all below 1")
}

/// The curves as a table: one row per N, one column per ρ, "—" past the positive-definite
/// range.
pub fn figure4_text(curves: &[RfCurve]) -> String {
    let n_max = curves
        .iter()
        .filter_map(|c| c.points.last().map(|p| p.0))
        .max()
        .unwrap_or(0);
    let mut header = vec!["N".to_string()];
    header.extend(curves.iter().map(|c| format!("ρ = {}", c.rho)));
    let mut tab = Table::new(&header);
    for n in 1..=n_max {
        let mut row = vec![Cell::text(n.to_string())];
        for c in curves {
            let rf = c.points.iter().find(|p| p.0 == n).map(|p| p.1);
            row.push(rf.map_or_else(Cell::missing, |v| Cell::text(sig(v, 4))));
        }
        tab.row(row);
    }
    let mut out = String::from(
        "Figure 4 — drift reduction factor RF = √(N/(1 + (N−1)ρ)) against the number of gyros N\n\
         source: theory, eq (27); — = ρ ≤ −1/(N−1), the correlation matrix is not positive definite\n",
    );
    out.push_str(&tab.text());
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rho_range;

    #[test]
    fn curves_stop_where_the_matrix_stops_being_positive_definite() {
        let curves = figure4(30);
        let last: Vec<usize> = curves.iter().map(|c| c.points.last().unwrap().0).collect();
        // ρ = −0.1: −1/(N−1) < −0.1 ⇔ N < 11; ρ = −0.05: N < 21; the others reach 30.
        assert_eq!(last, vec![10, 20, 30, 30, 30]);
        for c in &curves {
            let n_last = c.points.last().unwrap().0;
            assert!(rho_range(n_last).contains(c.rho));
            if n_last < 30 {
                assert!(!rho_range(n_last + 1).contains(c.rho));
            }
            for &(n, rf) in &c.points {
                let eq27 = (n as f64 / (1.0 + (n as f64 - 1.0) * c.rho)).sqrt();
                assert!((rf - eq27).abs() < 1e-12 * eq27);
            }
        }
    }

    /// The ends of the range draw; a whole number past either end, a fraction and a value
    /// that is no number are refused as the largest N, a ρ of 1 as the ρ values.
    #[test]
    fn figure4_for_refuses_an_n_outside_its_range() {
        let (lo, hi) = (
            *FIGURE4_N_RANGE.start() as f64,
            *FIGURE4_N_RANGE.end() as f64,
        );
        for n in [lo, hi] {
            assert_eq!(figure4_for(&[0.0], n).unwrap()[0].points.len(), n as usize);
        }
        for n in [lo - 1.0, hi + 1.0, 2.5, -3.0, f64::NAN, f64::INFINITY] {
            let e = figure4_for(&[0.0], n).unwrap_err();
            assert_eq!(e.kind(), ErrorKind::NMax, "{n}");
            assert!(e.to_string().starts_with("largest N: "), "{e}");
        }
        for rhos in [&[1.0][..], &[f64::NAN], &[]] {
            let e = figure4_for(rhos, 10.0).unwrap_err();
            assert_eq!(e.kind(), ErrorKind::Rhos, "{rhos:?}");
            assert!(e.to_string().starts_with("ρ values: "), "{e}");
        }
    }

    #[test]
    fn text_has_one_row_per_n_and_dashes_past_the_bound() {
        let s = figure4_text(&figure4(12));
        let row11 = s.lines().find(|l| l.starts_with("11 ")).unwrap();
        assert!(row11.contains('—'), "{row11}");
        assert_eq!(
            s.lines()
                .filter(|l| l.starts_with(char::is_numeric))
                .count(),
            12
        );
    }
}
