#!/usr/bin/env python3
"""The CLI's jobs on one core and on two: wall time, CPU time and peak RSS of whole
processes with RAYON_NUM_THREADS=1 and =2, and the same output on both.

    python3 tests/bench/cores.py [--repeat 7] [--bin target/release/gyroarray]
                                 [--mc-bin target/release/examples/monte_carlo] [--out FILE]

Jobs: `allan` of one channel × 10⁷ samples (.npy, octave τ: the τ spread over the cores),
`allan` and `analyse` of the 1 h, 400 Hz EuRoC CSV (three gyros: the channels spread),
`correlate --method paper --bootstrap 30` of Table 1's array (ρ = 0.2, 8 gyros × 36 000
samples: the replicas spread) and the Monte Carlo of the page's correlation section
(`core/examples/monte_carlo.rs`, 100 runs of the same array: the runs spread). The data are
written under target/bench/ if missing: the .npy as tests/bench/compare.py writes it (numpy),
the CSV by tests/bench/euroc_big.py (numpy, pandas), Table 1's record by `gyroarray
simulate`. Each job runs `repeat` times per thread count, the two counts taking turns, after
one untimed run of each; the table gives the medians and the spread (min–max) of the wall
time. Not a test: it prints a table and exits 1 if the outputs differ.
"""
import argparse
import hashlib
import json
import os
import statistics
import subprocess
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BENCH = os.path.join(ROOT, "target", "bench")


def run(cmd, threads):
    """cmd with RAYON_NUM_THREADS=threads: (wall s, CPU s, peak RSS bytes, sha256 of stdout)."""
    env = dict(os.environ, RAYON_NUM_THREADS=str(threads))
    start = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env)
    out = p.stdout.read()
    _, status, usage = os.wait4(p.pid, 0)
    wall = time.perf_counter() - start
    if status != 0:
        sys.exit(f"{' '.join(cmd)} failed ({status})")
    return wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss * 1024, hashlib.sha256(out).hexdigest()


def data(a):
    """The jobs' input files, written if missing."""
    os.makedirs(BENCH, exist_ok=True)
    npy = os.path.join(BENCH, "compare-10000000.npy")
    if not os.path.exists(npy):
        import numpy as np  # as tests/bench/compare.py's make_data
        rng = np.random.default_rng(20261212)
        n, rate = 10_000_000, 100.0
        np.save(npy, 0.05 * rng.standard_normal(n)
                + np.cumsum(2e-5 / np.sqrt(rate) * rng.standard_normal(n)) + 0.3)
    euroc = os.path.join(BENCH, "euroc_1h_400hz.csv")
    if not os.path.exists(euroc):
        subprocess.run([sys.executable, os.path.join(ROOT, "tests", "bench", "euroc_big.py"), euroc],
                       check=True)
    config = os.path.join(BENCH, "table1-rho0.2.json")
    table1 = os.path.join(BENCH, "table1-rho0.2.csv")
    if not os.path.exists(table1):
        with open(config, "w") as f:
            subprocess.run([a.bin, "preset", "table1-rho0.2"], stdout=f, check=True)
        subprocess.run([a.bin, "simulate", "--config", config, "--out", table1], check=True)
    return npy, euroc, config, table1


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=7)
    p.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "gyroarray"))
    p.add_argument("--mc-bin", default=os.path.join(ROOT, "target", "release", "examples", "monte_carlo"))
    p.add_argument("--mc-runs", type=int, default=100)
    p.add_argument("--out")
    a = p.parse_args()
    npy, euroc, config, table1 = data(a)
    jobs = {
        "allan, 1 × 10⁷ .npy": [a.bin, "allan", "--rate", "100", "--json", npy],
        "allan, EuRoC 1 h (3 gyros)": [a.bin, "allan", "--json", euroc],
        "analyse, EuRoC 1 h (3 gyros)": [a.bin, "analyse", "--json", euroc],
        "correlate paper, bootstrap 30": [a.bin, "correlate", "--method", "paper", "--bootstrap", "30",
                                          "--json", table1],
        f"Monte Carlo, {a.mc_runs} runs": [a.mc_bin, config, str(a.mc_runs)],
    }
    report, same = {}, True
    for name, cmd in jobs.items():
        runs = {1: [], 2: []}
        for t in runs:
            run(cmd, t)
        for _ in range(a.repeat):
            for t in runs:
                runs[t].append(run(cmd, t))
        digests = {r[3] for rs in runs.values() for r in rs}
        same &= len(digests) == 1
        report[name] = {
            "command": cmd, "same_output": len(digests) == 1,
            **{f"threads_{t}": {
                "wall_s": statistics.median(r[0] for r in rs),
                "wall_min_s": min(r[0] for r in rs), "wall_max_s": max(r[0] for r in rs),
                "cpu_s": statistics.median(r[1] for r in rs),
                "peak_rss_bytes": statistics.median(r[2] for r in rs)} for t, rs in runs.items()},
        }
    print(f"{'':32}{'1 thread: wall (min–max) / CPU / RSS':>42}{'2 threads: wall (min–max) / CPU / RSS':>44}"
          f"{'wall 1/2':>10}  same output")
    for name, r in report.items():
        cells = []
        for t in (1, 2):
            x = r[f"threads_{t}"]
            cells.append(f"{x['wall_s']:.2f} s ({x['wall_min_s']:.2f}–{x['wall_max_s']:.2f}) / "
                         f"{x['cpu_s']:.2f} s / {x['peak_rss_bytes'] / 1e6:.0f} MB")
        ratio = r["threads_1"]["wall_s"] / r["threads_2"]["wall_s"]
        print(f"{name:32}{cells[0]:>42}{cells[1]:>44}{ratio:10.2f}  {'yes' if r['same_output'] else 'NO'}")
    with open("/proc/loadavg") as f:
        print(f"load average at the end: {f.read().split()[0]} (2 cores)")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(report, f, indent=1)
    sys.exit(0 if same else 1)


if __name__ == "__main__":
    main()
