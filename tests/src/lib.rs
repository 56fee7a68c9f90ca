//! Checks of the gyroarray core that run on both targets: `tests/native.rs` calls each one
//! under `cargo test`, and `web/tests/wasm.rs` calls the same functions under
//! wasm-bindgen-test in headless Chromium, so a difference between the two builds fails.
//!
//! Each check returns `Err(description)` on failure, so the caller's harness reports it.

pub mod allan_checks;
pub mod bad_configs;
pub mod bad_inputs;
pub mod csv_files;
pub mod flicker_checks;
pub mod log_files;
pub mod npy_files;
pub mod rng_checks;
pub mod statistics;

/// A check: `Ok` or what went wrong.
pub type Check = fn() -> Result<(), String>;

/// Every check, by name.
pub const ALL: &[(&str, Check)] = &[
    ("bad configs give their messages", bad_configs::check_all),
    (
        "RRW increments have the requested covariance",
        statistics::rrw_increment_covariance,
    ),
    (
        "ARW noise has the requested covariance",
        statistics::arw_covariance,
    ),
    (
        "Gauss–Markov bias has its variance and correlation",
        statistics::gauss_markov_bias,
    ),
    (
        "Gauss–Markov bias follows IEEE 952's Markov Allan curve",
        statistics::gauss_markov_allan,
    ),
    (
        "angle quantization gives 3Q²/τ²",
        statistics::angle_quantization_allan,
    ),
    (
        "rate quantization is white rate noise",
        statistics::rate_quantization_is_white,
    ),
    ("rate ramp gives R²τ²/2", statistics::rate_ramp_allan),
    (
        "flicker's Allan floor is 0.664 B",
        flicker_checks::flicker_allan_floor,
    ),
    (
        "flicker's spectrum is B²/(πf)",
        flicker_checks::flicker_spectrum,
    ),
    (
        "allantools on simulated flicker",
        flicker_checks::allantools_on_flicker,
    ),
    (".npy files written by NumPy", npy_files::check_all),
    ("CSV logs written by pandas and NumPy", csv_files::check_all),
    ("bad input files give their errors", bad_inputs::check_all),
    (
        "ROS bags, MCAP and ULogs written by other tools",
        log_files::check_all,
    ),
    (
        "Allan deviation at m ≥ 65 536 matches its definition",
        allan_checks::large_cluster_sizes,
    ),
    (
        "the simulator's generator draws rand_chacha's ChaCha8 stream",
        rng_checks::streams_match_rand_chacha,
    ),
];

/// Runs the check named `name`, panicking with its failure (for the test harnesses).
///
/// # Panics
/// If the check fails or no check has that name.
pub fn run(name: &str) {
    let (_, check) = ALL
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("no check named {name}"));
    if let Err(e) = check() {
        panic!("{name}: {e}");
    }
}

/// The checks of [`ALL`] that `harness`, a test file's source, never passes to [`run`]
/// outside a comment.
pub fn checks_not_run(harness: &str) -> Vec<&'static str> {
    let code: String = harness
        .lines()
        .map(str::trim)
        .filter(|l| !l.starts_with("//"))
        .collect();
    ALL.iter()
        .map(|(name, _)| *name)
        .filter(|name| !code.contains(&format!("run(\"{name}\"")))
        .collect()
}
