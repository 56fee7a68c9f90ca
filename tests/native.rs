//! Runs every shared check of `gyroarray-tests` natively.

use gyroarray_tests::run;

mod citations;

#[test]
fn bad_configs() {
    run("bad configs give their messages");
}

#[test]
fn rrw_increment_covariance() {
    run("RRW increments have the requested covariance");
}

#[test]
fn arw_covariance() {
    run("ARW noise has the requested covariance");
}

#[test]
fn gauss_markov_bias() {
    run("Gauss–Markov bias has its variance and correlation");
}

#[test]
fn gauss_markov_allan() {
    run("Gauss–Markov bias follows IEEE 952's Markov Allan curve");
}

#[test]
fn angle_quantization_allan() {
    run("angle quantization gives 3Q²/τ²");
}

#[test]
fn rate_quantization_is_white() {
    run("rate quantization is white rate noise");
}

#[test]
fn rate_ramp_allan() {
    run("rate ramp gives R²τ²/2");
}

#[test]
fn flicker_allan_floor() {
    run("flicker's Allan floor is 0.664 B");
}

#[test]
fn flicker_spectrum() {
    run("flicker's spectrum is B²/(πf)");
}

#[test]
fn allantools_on_flicker() {
    run("allantools on simulated flicker");
}

#[test]
fn npy_files() {
    run(".npy files written by NumPy");
}

#[test]
fn csv_files() {
    run("CSV logs written by pandas and NumPy");
}

#[test]
fn bad_inputs() {
    run("bad input files give their errors");
}

#[test]
fn log_files() {
    run("ROS bags, MCAP and ULogs written by other tools");
}

#[test]
fn allan_large_cluster_sizes() {
    run("Allan deviation at m ≥ 65 536 matches its definition");
}

#[test]
fn rng_streams() {
    run("the simulator's generator draws rand_chacha's ChaCha8 stream");
}

#[test]
fn every_check_has_a_test() {
    let missing = gyroarray_tests::checks_not_run(include_str!("native.rs"));
    assert!(missing.is_empty(), "add a #[test] for {missing:?}");
}
