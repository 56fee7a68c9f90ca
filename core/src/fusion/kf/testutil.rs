//! Test helpers shared by the fusion, frequency, theory and combiner tests: fixed seeds
//! (ChaCha8), random SPD matrices, the paper's configurations.

use crate::fusion::kf::FusionFilter;
use crate::units;
use nalgebra::DMatrix;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// Seeded generator; every test names its seed.
pub(crate) fn rng(seed: u64) -> ChaCha8Rng {
    ChaCha8Rng::seed_from_u64(seed)
}

/// One standard normal draw.
pub(crate) fn normal(rng: &mut ChaCha8Rng) -> f64 {
    StandardNormal.sample(rng)
}

/// Random SPD matrix scale·(AAᵀ/n + I/2), A with standard normal entries: eigenvalues in
/// about [scale/2, scale(½ + 4)], so well conditioned.
pub(crate) fn random_spd(rng: &mut ChaCha8Rng, n: usize, scale: f64) -> DMatrix<f64> {
    let a = DMatrix::from_fn(n, n, |_, _| normal(rng));
    let m = (&a * a.transpose()) / n as f64 + DMatrix::identity(n, n) * 0.5;
    (&m + m.transpose()) * (0.5 * scale)
}

/// Log-uniform draw in [lo, hi].
pub(crate) fn log_uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    let u: f64 = rng.random();
    libm::exp(libm::log(lo) + u * (libm::log(hi) - libm::log(lo)))
}

/// RRW correlation of the paper's four-gyro array, Table 2 (Test 1).
pub(crate) fn table2() -> DMatrix<f64> {
    DMatrix::from_row_slice(
        4,
        4,
        &[
            1.0, 0.2761, -0.4165, -0.0209, //
            0.2761, 1.0, -0.0800, 0.0295, //
            -0.4165, -0.0800, 1.0, 0.0864, //
            -0.0209, 0.0295, 0.0864, 1.0,
        ],
    )
}

/// Section 5.2.2: N = 4, 200 Hz, ARW 1.57 °/√h each, √q_ω = 11,500 °/h/√s, RRW correlation
/// of Table 2, RRW `rrw_deg_h_rt_h` (°/h/√h; the paper does not state it).
pub(crate) fn paper_522(rrw_deg_h_rt_h: f64) -> FusionFilter {
    let k = units::rrw_to_internal(rrw_deg_h_rt_h);
    let n = units::arw_to_internal(1.57);
    FusionFilter::new(
        table2() * (k * k),
        DMatrix::identity(4, 4) * (n * n),
        units::q_omega_to_internal(11_500.0),
        1.0 / 200.0,
    )
    .expect("paper configuration is valid")
}

/// Equal gyros with constant ρ: Q_b = K²[(1−ρ)I + ρ11ᵀ], R = N²I (internal units).
pub(crate) fn constant_rho_filter(
    n: usize,
    rho: f64,
    k: f64,
    arw: f64,
    q_omega: f64,
    t: f64,
) -> FusionFilter {
    let qb = DMatrix::from_fn(n, n, |i, j| if i == j { k * k } else { rho * k * k });
    FusionFilter::new(qb, DMatrix::identity(n, n) * (arw * arw), q_omega, t).expect("valid filter")
}

/// Max-norm relative difference max|a − b| / max|b|.
pub(crate) fn rel_diff(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / b.amax()
}
