//! Native side: best of 5 runs of 16 M draws each.
type Draws = extern "C" fn(u32) -> f64;

fn main() {
    let n = 16_000_000;
    for (name, f) in [
        ("u64s", rngbench::u64s as Draws),
        ("sim_u64s", rngbench::sim_u64s),
        ("normals", rngbench::normals),
        ("sim_normals", rngbench::sim_normals),
    ] {
        let mut best = f64::MAX;
        for _ in 0..5 {
            let t = std::time::Instant::now();
            let v = std::hint::black_box(f(n));
            if best == f64::MAX {
                println!("native {name}: value {v}");
            }
            best = best.min(t.elapsed().as_secs_f64());
        }
        println!("native {name}: {:.2} ns each", best * 1e9 / n as f64);
    }
}
