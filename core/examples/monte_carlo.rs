//! The Monte Carlo of the two RRW correlation estimators (`correlation::monte_carlo`, which
//! the page runs in its worker; the CLI has no command for it), run natively to time it:
//!
//! ```sh
//! cargo build --release -p gyroarray --features parallel,schema --example monte_carlo
//! RAYON_NUM_THREADS=1 target/release/examples/monte_carlo CONFIG.json RUNS > result.json
//! ```
//!
//! Prints the result as JSON.

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let [_, config, runs] = args.as_slice() else {
        eprintln!("usage: monte_carlo CONFIG.json RUNS");
        std::process::exit(2);
    };
    let text = std::fs::read_to_string(config).unwrap_or_else(|e| panic!("{config}: {e}"));
    let config = gyroarray::model::config::ArrayConfig::from_json(&text)
        .unwrap_or_else(|e| panic!("{config}: {e}"));
    let runs: usize = runs.parse().expect("RUNS is a whole number");
    let mc = gyroarray::analysis::correlation::monte_carlo(&config, runs)
        .unwrap_or_else(|e| panic!("{e}"));
    println!(
        "{}",
        serde_json::to_string(&mc).expect("a result serializes")
    );
}
