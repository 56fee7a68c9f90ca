//! The fit's plan: the spectral integrals of one τ grid, computed once and shared by every
//! curve on that grid.

use super::spectral::{spectral_integrals_in, Acc, PairIntegrals};
use super::{check_curve, same_tau0, IdentifyError};
use crate::analysis::allan::{oadev_cluster_sizes, oadev_cluster_sizes_of, AllanCurve, TauGrid};
use crate::record::Series;

/// The spectral integrals a [`fit`](super::fit) needs for one τ grid: the correlations between the
/// Allan variance estimates at its cluster sizes (see the `correlation` module) depend only
/// on the cluster sizes m and τ₀, not on the data, and cost far more than the fit itself. A
/// plan computes them once; every curve on that grid (the channels of one record, its
/// combined outputs, the runs of a Monte Carlo) is then fitted with the same plan.
///
/// ```
/// use gyroarray::analysis::allan::{oadev, TauGrid};
/// use gyroarray::analysis::identify::{fit, FitPlan, Term};
/// let mut config = gyroarray::model::presets::table1(0.0);
/// config.duration_s = 600.0;
/// let record = gyroarray::sim::simulate(&config.validate().unwrap());
/// let plan = FitPlan::for_record(record.len(), record.period_s(), &TauGrid::Octave);
/// let mut resolved = 0;
/// for (_, y) in record.series() {
///     let curve = oadev(y, &TauGrid::Octave).unwrap();
///     assert!(plan.serves(&curve));
///     let (terms, _) = fit(&curve, &plan).unwrap();
///     resolved += usize::from(terms.get(Term::AngleRandomWalk).is_some());
/// }
/// // A term is reported only where the five-term model fits (at 99 %, so about one
/// // channel in a hundred is refused by chance).
/// assert!(resolved >= 7, "{resolved} of 8");
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FitPlan {
    /// Cluster sizes of the curves it serves.
    pub(super) m: Vec<usize>,
    /// τ₀ as [`fit`](super::fit) reads it off such a curve, τ/m of its first point (s).
    pub(super) tau0_s: f64,
    /// [`spectral_integrals_in`] of `m` at `tau0_s`.
    integrals: Vec<Acc>,
}

impl FitPlan {
    /// The plan for curves at cluster sizes `m` whose first point gives τ₀ = `tau0_s`
    /// (τ/m, as [`fit`](super::fit) reads it).
    ///
    /// # Panics
    /// If a cluster size is 0 or `tau0_s` is not finite and positive.
    pub fn new(m: &[usize], tau0_s: f64) -> FitPlan {
        FitPlan::new_in(m, tau0_s, &mut PairIntegrals::default())
    }

    /// [`FitPlan::new`], the integrals of the pairs in `cache` taken from it.
    fn new_in(m: &[usize], tau0_s: f64, cache: &mut PairIntegrals) -> FitPlan {
        assert!(
            m.iter().all(|&m| m > 0) && tau0_s.is_finite() && tau0_s > 0.0,
            "a fit plan needs cluster sizes ≥ 1 and a positive τ₀"
        );
        FitPlan {
            m: m.to_vec(),
            tau0_s,
            integrals: spectral_integrals_in(m, tau0_s, cache),
        }
    }

    /// The plan for `curve` and every curve on its grid.
    ///
    /// # Errors
    /// An empty or inconsistent curve, as [`fit`](super::fit) would report it.
    pub fn for_curve(curve: &AllanCurve) -> Result<FitPlan, IdentifyError> {
        Ok(FitPlan::new(&curve.m, check_curve(curve)?))
    }

    /// The plan for the overlapping Allan curves ([`oadev`]) of records of `len` samples at
    /// period `tau0_s` on `grid`. A record `oadev` refuses (fewer than 3 samples, a bad τ₀
    /// or grid) gets an empty plan, which serves no curve: its Allan analysis fails first,
    /// and says why.
    ///
    /// [`oadev`]: crate::analysis::allan::oadev
    pub fn for_record(len: usize, tau0_s: f64, grid: &TauGrid) -> FitPlan {
        FitPlan::for_sizes(oadev_cluster_sizes(len, tau0_s, grid), tau0_s)
    }

    /// [`FitPlan::for_record`], with the integrals of the pairs of cluster sizes already in
    /// `cache` taken from it (the same bits), and the new ones left there: for many plans
    /// at one τ₀ (the record planner's search over lengths).
    pub(crate) fn for_record_in(
        len: usize,
        tau0_s: f64,
        grid: &TauGrid,
        cache: &mut PairIntegrals,
    ) -> FitPlan {
        FitPlan::for_sizes_in(oadev_cluster_sizes(len, tau0_s, grid), tau0_s, cache)
    }

    /// [`FitPlan::for_record`] of the series `y`, gaps included (with gaps the largest τ is
    /// set by the gap-free stretches).
    pub(crate) fn for_series(y: Series<'_>, grid: &TauGrid) -> FitPlan {
        FitPlan::for_sizes(oadev_cluster_sizes_of(y, grid), y.period_s())
    }

    fn for_sizes(m: Option<Vec<usize>>, tau0_s: f64) -> FitPlan {
        FitPlan::for_sizes_in(m, tau0_s, &mut PairIntegrals::default())
    }

    fn for_sizes_in(m: Option<Vec<usize>>, tau0_s: f64, cache: &mut PairIntegrals) -> FitPlan {
        match m {
            // The curve's τ is m·τ₀ and the fit reads τ₀ back as τ/m: the same rounding here.
            Some(m) if !m.is_empty() => {
                FitPlan::new_in(&m, m[0] as f64 * tau0_s / m[0] as f64, cache)
            }
            _ => FitPlan::default(),
        }
    }

    /// The cluster sizes it serves.
    pub(crate) fn cluster_sizes(&self) -> &[usize] {
        &self.m
    }

    /// ∫ g_a g_b p_s p_t for every pair of the plan's τ points (row-major), for other
    /// estimators' covariances ([`crate::analysis::correlation`]).
    pub(crate) fn integrals(&self) -> &[Acc] {
        &self.integrals
    }

    /// The plan of the points `keep` (indices into its cluster sizes, increasing): its
    /// integrals are those of the pairs kept, so nothing is recomputed.
    pub(super) fn subset(&self, keep: &[usize]) -> FitPlan {
        let n = self.m.len();
        FitPlan {
            m: keep.iter().map(|&i| self.m[i]).collect(),
            tau0_s: self.tau0_s,
            integrals: keep
                .iter()
                .flat_map(|&i| keep.iter().map(move |&k| self.integrals[i * n + k]))
                .collect(),
        }
    }

    /// Whether it serves `curve`: the same cluster sizes and τ₀ (to 1e-9 relative).
    pub fn serves(&self, curve: &AllanCurve) -> bool {
        check_curve(curve).is_ok_and(|tau0| self.serves_checked(curve, tau0))
    }

    pub(super) fn serves_checked(&self, curve: &AllanCurve, tau0_s: f64) -> bool {
        curve.m == self.m && same_tau0(tau0_s, self.tau0_s)
    }
}
