#!/usr/bin/env python3
"""A 1 h, 400 Hz EuRoC CSV (1.44 M rows × 7 columns): `gyroarray allan` against
pandas.read_csv + allantools.oadev on the same file, and the page (tests/bench/big_page.mjs).

    python3 tests/bench/big_csv.py [--file target/bench/euroc_1h_400hz.csv] [--repeat 3]
                                   [--bin target/release/gyroarray] [--no-page] [--out FILE]

Writes the file with tests/bench/euroc_big.py if it is missing (never committed). Checks
that allantools (data_type='freq', taus='octave', in °/s) gives gyroarray's Allan deviation
of the three gyros to 1e-9 relative at every τ, then times both sides as whole processes,
taking turns (median of the runs): wall time, CPU time (user + sys) and peak RSS from /usr/bin/time -v.
Needs numpy, pandas and allantools (pip). Not a test: it prints a table, exits 1 if a check
fails.
"""
import argparse
import json
import math
import os
import re
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
GYROS = ["w_RS_S_x", "w_RS_S_y", "w_RS_S_z"]

PANDAS_ALLANTOOLS = r"""
import json, sys
import numpy as np, pandas as pd, allantools
df = pd.read_csv(sys.argv[1])
out = {}
for name in %r:
    col = next(c for c in df.columns if c.startswith(name))
    taus, adev, _, _ = allantools.oadev(np.degrees(df[col].to_numpy()), rate=400.0,
                                        data_type='freq', taus='octave')
    out[name] = {"tau": taus.tolist(), "adev": adev.tolist()}
json.dump(out, open(sys.argv[2], 'w'))
""" % (GYROS,)


def timed(cmd, stdout=subprocess.DEVNULL):
    """Runs cmd under /usr/bin/time -v: (wall s, cpu s, peak RSS bytes)."""
    r = subprocess.run(["/usr/bin/time", "-v", *cmd], stdout=stdout, stderr=subprocess.PIPE,
                       text=True, check=True)
    field = lambda name: re.search(rf"{name}: (.*)", r.stderr).group(1).strip()
    parts = [float(p) for p in field(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\)").split(":")]
    wall = sum(p * 60 ** i for i, p in enumerate(reversed(parts)))
    cpu = float(field("User time \\(seconds\\)")) + float(field("System time \\(seconds\\)"))
    return wall, cpu, int(field("Maximum resident set size \\(kbytes\\)")) * 1024


def median_runs(cmds, repeat):
    """Each of cmds (name: command) `repeat` times, taking turns (a busier or quieter spell of
    the machine falls on both sides): the medians of each's wall, CPU and peak RSS."""
    runs = {name: [] for name in cmds}
    for _ in range(repeat):
        for name, cmd in cmds.items():
            runs[name].append(timed(cmd))
    return {name: {k: statistics.median(r[i] for r in rs) for i, k in enumerate(["wall_s", "cpu_s", "peak_rss_bytes"])}
            for name, rs in runs.items()}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--file", default=os.path.join(ROOT, "target", "bench", "euroc_1h_400hz.csv"))
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "gyroarray"))
    p.add_argument("--no-page", action="store_true")
    p.add_argument("--out")
    a = p.parse_args()
    if not os.path.exists(a.file):
        os.makedirs(os.path.dirname(a.file), exist_ok=True)
        subprocess.run([sys.executable, os.path.join(ROOT, "tests", "bench", "euroc_big.py"), a.file], check=True)
    tmp = tempfile.mkdtemp()
    ours_json, theirs_json, script = (os.path.join(tmp, n) for n in ("ours.json", "theirs.json", "pa.py"))
    with open(script, "w") as f:
        f.write(PANDAS_ALLANTOOLS)
    with open(ours_json, "w") as f:
        subprocess.run([a.bin, "allan", a.file, "--json"], stdout=f, stderr=subprocess.DEVNULL, check=True)
    subprocess.run([sys.executable, script, a.file, theirs_json], check=True)
    ours, theirs = json.load(open(ours_json))["channels"], json.load(open(theirs_json))
    worst = 0.0
    for g in GYROS:
        # Both octave grids hold m = 1, 2, 4, …; our τ = m·T with T the stamps' median step
        # (2.4999998 ms: the float64 ns stamps), allantools' m/400 Hz: the same m by position.
        common = list(zip(ours[g]["tau_s"], ours[g]["adev"], theirs[g]["tau"], theirs[g]["adev"]))
        if len(common) < 10 or any(abs(t1 / t2 - 1) > 1e-6 for t1, _, t2, _ in common):
            sys.exit(f"{g}: the τ grids differ: {ours[g]['tau_s'][:3]} vs {theirs[g]['tau'][:3]}")
        worst = max(worst, max(abs(x / y - 1) for _, x, _, y in common))
    ok = worst <= 1e-9
    n = 1_440_000
    parsed = 4 * n * 8  # the stamps and three gyros as f64
    report = {
        "file": a.file, "file_bytes": os.path.getsize(a.file), "rows": n,
        "parsed_series_bytes": parsed, "max_rel_diff": worst,
        **median_runs({"gyroarray": [a.bin, "allan", a.file, "--json"],
                       "pandas_allantools": [sys.executable, script, a.file, os.devnull]}, a.repeat),
    }
    if not a.no_page:
        out = subprocess.run(["node", os.path.join(ROOT, "tests", "bench", "big_page.mjs"), a.file,
                              "--repeat", str(a.repeat)], capture_output=True, text=True, check=True)
        report["page"] = json.loads(out.stdout)
    g, pa = report["gyroarray"], report["pandas_allantools"]
    print(f"{a.file}: {report['file_bytes'] / 1e6:.0f} MB, {n} rows; parsed series {parsed / 1e6:.1f} MB; "
          f"allantools vs gyroarray: max relative difference {worst:.1e} ({'ok' if ok else 'FAILED'})")
    print(f"{'':28}{'wall s':>8}{'CPU s':>8}{'peak MB':>9}")
    for name, r in (("gyroarray allan --json", g), ("pandas + allantools", pa)):
        print(f"{name:28}{r['wall_s']:8.2f}{r['cpu_s']:8.2f}{r['peak_rss_bytes'] / 1e6:9.1f}")
    print(f"speed-up: {pa['wall_s'] / g['wall_s']:.2f}× wall, {pa['cpu_s'] / g['cpu_s']:.2f}× CPU; "
          f"gyroarray peak RSS = {g['peak_rss_bytes'] / parsed:.2f}× the parsed series")
    if "page" in report:
        pg = report["page"]
        mem = pg["runs"][-1]["wasm_memory_bytes"]
        print(f"page (Chromium, worker): median {pg['median_ms'] / 1e3:.2f} s from the drop to the results "
              f"(reading {pg['runs'][-1]['read_ms'] / 1e3:.2f} s); "
              f"wasm memory {mem / 1e6:.0f} MB = {mem / parsed:.2f}× the parsed series; "
              f"progress shown {len(pg['runs'][-1]['progress'])} times")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(report, f, indent=1)
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
