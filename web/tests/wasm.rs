//! The shared core checks and the wasm API, run in headless Chromium by wasm-bindgen-test.
#![cfg(target_arch = "wasm32")]

use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

use gyroarray_tests::run;

#[wasm_bindgen_test]
fn bad_configs() {
    run("bad configs give their messages");
}

#[wasm_bindgen_test]
fn rrw_increment_covariance() {
    run("RRW increments have the requested covariance");
}

#[wasm_bindgen_test]
fn arw_covariance() {
    run("ARW noise has the requested covariance");
}

#[wasm_bindgen_test]
fn gauss_markov_bias() {
    run("Gauss–Markov bias has its variance and correlation");
}

#[wasm_bindgen_test]
fn gauss_markov_allan() {
    run("Gauss–Markov bias follows IEEE 952's Markov Allan curve");
}

#[wasm_bindgen_test]
fn angle_quantization_allan() {
    run("angle quantization gives 3Q²/τ²");
}

#[wasm_bindgen_test]
fn rate_quantization_is_white() {
    run("rate quantization is white rate noise");
}

#[wasm_bindgen_test]
fn rate_ramp_allan() {
    run("rate ramp gives R²τ²/2");
}

#[wasm_bindgen_test]
fn flicker_allan_floor() {
    run("flicker's Allan floor is 0.664 B");
}

#[wasm_bindgen_test]
fn flicker_spectrum() {
    run("flicker's spectrum is B²/(πf)");
}

#[wasm_bindgen_test]
fn allantools_on_flicker() {
    run("allantools on simulated flicker");
}

#[wasm_bindgen_test]
fn npy_files() {
    run(".npy files written by NumPy");
}

#[wasm_bindgen_test]
fn csv_files() {
    run("CSV logs written by pandas and NumPy");
}

#[wasm_bindgen_test]
fn bad_inputs() {
    run("bad input files give their errors");
}

#[wasm_bindgen_test]
fn log_files() {
    run("ROS bags, MCAP and ULogs written by other tools");
}

#[wasm_bindgen_test]
fn allan_large_cluster_sizes() {
    run("Allan deviation at m ≥ 65 536 matches its definition");
}

#[wasm_bindgen_test]
fn rng_streams() {
    run("the simulator's generator draws rand_chacha's ChaCha8 stream");
}

#[wasm_bindgen_test]
fn rng_simd_blocks() {
    if let Err(e) = gyroarray_tests::rng_checks::blocks_match_rand_chacha() {
        panic!("SIMD ChaCha8 blocks: {e}");
    }
}

#[wasm_bindgen_test]
fn every_check_has_a_wasm_test() {
    let missing = gyroarray_tests::checks_not_run(include_str!("wasm.rs"));
    assert!(
        missing.is_empty(),
        "add a #[wasm_bindgen_test] for {missing:?}"
    );
}

/// The page's envelope of a series longer than 2³²/2048 samples: b·len passes a 32-bit
/// usize there, so the parts are cut in u64 (checked against u128 arithmetic).
#[wasm_bindgen_test]
fn envelope_of_a_long_series() {
    use gyroarray_web::charts::timeseries::{envelope, part_edge};
    use gyroarray_web::views::ENVELOPE_BUCKETS;
    let len = 3_000_000usize;
    for b in [1, 1000, ENVELOPE_BUCKETS - 1, ENVELOPE_BUCKETS] {
        let exact = (b as u128 * len as u128 / ENVELOPE_BUCKETS as u128) as usize;
        assert_eq!(part_edge(b, len, ENVELOPE_BUCKETS), exact, "part {b}");
    }
    let values: Vec<f64> = (0..len).map(|i| (i % 1000) as f64).collect();
    let env = envelope(&values, ENVELOPE_BUCKETS);
    assert_eq!(env.len(), 2 * ENVELOPE_BUCKETS);
    assert!(env.iter().all(|v| (0.0..1000.0).contains(v)));
    assert_eq!(env.iter().cloned().fold(f64::MIN, f64::max), 999.0);
}
