//! The work spread over the cores gives the bits of one thread: each job runs in a rayon pool
//! of one thread and of 2, 3 and 4 (more threads than this machine's cores, so the pieces
//! finish in a different order from run to run), and its JSON must be the same string.
//! serde_json writes each f64 as the shortest decimal that reads back to the same bits, so
//! equal strings are equal numbers to the bit (a NaN is written `null` whatever its bits).

use serde::Serialize;

use crate::analysis::allan::{oadev, Estimator, TauGrid};
use crate::analysis::channels;
use crate::analysis::correlation::{correlate, monte_carlo, CorrelationMethod};
use crate::analysis::identify::TauRange;
use crate::analysis::run::{analyse, ModelChoice};
use crate::model::config::{ArrayConfig, Correlation, PerGyro};
use crate::record::Record;
use crate::sim::simulate;

/// Three gyros of Table 1 with correlated drifts, `duration_s` at 10 Hz.
fn array(duration_s: f64, seed: u64) -> ArrayConfig {
    let mut c = crate::model::presets::table1(0.0);
    (c.gyros, c.duration_s, c.seed) = (3, duration_s, seed);
    c.arw_deg_rt_h = PerGyro::Shared(0.2);
    c.rrw_correlation = Correlation::Matrix(vec![
        vec![1.0, 0.5, -0.3],
        vec![0.5, 1.0, 0.1],
        vec![-0.3, 0.1, 1.0],
    ]);
    c
}

fn record(duration_s: f64, seed: u64) -> Record {
    simulate(&array(duration_s, seed).validate().unwrap())
}

/// `job`'s result as JSON, computed in a pool of `threads` threads.
fn on_threads<T: Serialize>(threads: usize, job: &(dyn Fn() -> T + Sync)) -> String {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        assert_eq!(rayon::current_num_threads(), threads);
        serde_json::to_string(&job()).unwrap()
    })
}

/// `job` gives the same JSON on 2, 3 and 4 threads as on one.
fn same_bits_on_any_pool<T: Serialize>(what: &str, job: impl Fn() -> T + Sync) {
    let one = on_threads(1, &job);
    for threads in [2, 3, 4] {
        let many = on_threads(threads, &job);
        assert!(
            many == one,
            "{what}: {threads} threads give other numbers than one thread"
        );
    }
}

#[test]
fn the_paper_method_s_bootstrap_is_the_same_on_any_number_of_threads() {
    let rec = record(3600.0, 9);
    same_bits_on_any_pool("bootstrap", || {
        correlate(&rec, CorrelationMethod::Paper, 12).unwrap()
    });
}

#[test]
fn the_monte_carlo_is_the_same_on_any_number_of_threads() {
    let config = array(1800.0, 10);
    same_bits_on_any_pool("monte carlo", || monte_carlo(&config, 12).unwrap());
}

#[test]
fn a_run_analysis_and_the_per_channel_commands_are_the_same_on_any_number_of_threads() {
    let model = array(1800.0, 11).validate().unwrap();
    let rec = simulate(&model);
    same_bits_on_any_pool("run analysis", || {
        analyse(&rec, ModelChoice::Simulated(&model)).unwrap()
    });
    same_bits_on_any_pool("allan", || {
        channels::allan_curves(rec.clone(), &TauGrid::Octave, Estimator::Overlapping).unwrap()
    });
    same_bits_on_any_pool("identify", || {
        channels::identifications(&rec, TauRange::default()).unwrap()
    });
    same_bits_on_any_pool("psd", || channels::spectra(&rec, None).unwrap());
}

#[test]
fn one_long_curve_is_the_same_on_any_number_of_threads() {
    // Its τ are spread over the cores (the Allan sums and the noise identification).
    let rec = record(200_000.0, 12);
    same_bits_on_any_pool("oadev", || {
        oadev(rec.channel(0), &TauGrid::PerDecade(10)).unwrap()
    });
}
