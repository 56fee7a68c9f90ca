#!/usr/bin/env python3
"""Allan deviation and Welch PSD: gyroarray against allantools and scipy, same data, one run.

    python3 tests/bench/compare.py [--sizes 1e6,1e7] [--rate 100] [--repeat 5]
                                   [--py-repeat 3] [--venv DIR] [--bin PATH] [--out FILE]

Creates a virtual environment (default target/bench/venv, never committed), installs
allantools, scipy and numpy from PyPI into it, and re-runs itself there. For each size it
writes one record (white rate noise + a random walk + an offset, fixed seed) to .npy, checks
that gyroarray's oadev (octave grid) agrees with allantools.oadev(data_type='freq',
taus='octave') to 1e-9 relative on every τ both report, and that its Welch PSD agrees with
scipy.signal.welch(window='hann', nperseg=256) to 1e-9 relative on every bin; only then
times both sides (median of the runs). Not a test: it prints a table and exits 1 if a check
fails.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import time
import venv

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
PACKAGES = ["allantools", "scipy", "numpy"]
TOLERANCE = 1e-9


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--sizes", default="1e6,1e7", help="samples, comma-separated")
    p.add_argument("--rate", type=float, default=100.0, help="sample rate, Hz")
    p.add_argument("--repeat", type=int, default=5, help="timed runs of gyroarray")
    p.add_argument("--py-repeat", type=int, default=3, help="timed runs of allantools/scipy")
    p.add_argument("--venv", default=os.path.join(ROOT, "target", "bench", "venv"))
    p.add_argument("--bin", default=os.environ.get(
        "GYROARRAY_BENCH", os.path.join(ROOT, "target", "release", "gyroarray-bench")))
    p.add_argument("--data-dir", default=os.path.join(ROOT, "target", "bench"))
    p.add_argument("--out", help="also write the report as JSON")
    p.add_argument("--in-venv", action="store_true", help=argparse.SUPPRESS)
    return p.parse_args()


def enter_venv(args):
    """Creates the venv with the packages if needed and re-executes this script in it."""
    python = os.path.join(args.venv, "bin", "python")
    if not os.path.exists(python):
        print(f"creating {args.venv} and installing {', '.join(PACKAGES)} from PyPI", flush=True)
        venv.create(args.venv, with_pip=True)
    check = subprocess.run([python, "-c", "import allantools, scipy, numpy"], capture_output=True)
    if check.returncode != 0:
        subprocess.run([python, "-m", "pip", "install", "--quiet", *PACKAGES], check=True)
    os.execv(python, [python, os.path.abspath(__file__), *sys.argv[1:], "--in-venv"])


def make_data(np, n, rate, path):
    """White rate noise (σ 0.05 °/s), a rate random walk and a 0.3 °/s offset; seed 20261212."""
    rng = np.random.default_rng(20261212)
    y = 0.05 * rng.standard_normal(n) + np.cumsum(2e-5 / np.sqrt(rate) * rng.standard_normal(n)) + 0.3
    np.save(path, y)
    return y


def ours(args, path, extra):
    out = subprocess.run([args.bin, "--compare", path, "--rate", str(args.rate), *extra],
                         check=True, capture_output=True, text=True).stdout
    return json.loads(out)


def max_rel(a, b):
    return max(abs(x - y) / abs(y) for x, y in zip(a, b))


def timed(f, runs, warm_up_s=1.0):
    """Untimed runs for warm_up_s (at least one), as `gyroarray-bench` does, then the runs."""
    start = time.perf_counter()
    f()
    while time.perf_counter() - start < warm_up_s:
        f()
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times), min(times), max(times)


def compare_size(args, np, allantools, signal, n):
    path = os.path.join(args.data_dir, f"compare-{n}.npy")
    y = make_data(np, n, args.rate, path)
    values = ours(args, path, ["--check"])
    # Check first: oadev on every shared τ, Welch on every bin.
    taus, adev, _, _ = allantools.oadev(y, rate=args.rate, data_type="freq", taus="octave")
    theirs = dict(zip(np.round(taus * args.rate).astype(int).tolist(), adev.tolist()))
    mine = dict(zip((round(t * args.rate) for t in values["oadev"]["tau"]), values["oadev"]["adev"]))
    shared = sorted(set(theirs) & set(mine))
    allan_rel = max_rel([mine[m] for m in shared], [theirs[m] for m in shared])
    f, p = signal.welch(y, fs=args.rate, window="hann", nperseg=256)
    welch_rel = max_rel(values["welch"]["psd"], p.tolist())
    freq_rel = max(abs(a - b) for a, b in zip(values["welch"]["freq"], f.tolist()))
    row = {
        "samples": n,
        "rate_hz": args.rate,
        "oadev": {"shared_tau": len(shared), "only_allantools": sorted(set(theirs) - set(mine)),
                  "only_gyroarray": sorted(set(mine) - set(theirs)), "max_rel_diff": allan_rel,
                  "equal": allan_rel <= TOLERANCE},
        "welch": {"bins": len(p), "max_rel_diff": welch_rel, "max_abs_freq_diff_hz": freq_rel,
                  "equal": welch_rel <= TOLERANCE and len(p) == len(values["welch"]["psd"])},
    }
    if not (row["oadev"]["equal"] and row["welch"]["equal"]):
        return row
    # Then time both sides.
    timing = ours(args, path, ["--repeat", str(args.repeat)])
    at = timed(lambda: allantools.oadev(y, rate=args.rate, data_type="freq", taus="octave"), args.py_repeat)
    st = timed(lambda: signal.welch(y, fs=args.rate, window="hann", nperseg=256), max(args.py_repeat, 5))
    ps = timed(lambda: np.sum(y), 5)
    for key, theirs_t, tool in (("oadev", at, "allantools"), ("welch", st, "scipy")):
        row[key].update({
            "gyroarray_median_s": timing[key]["median_s"],
            "gyroarray_spread_s": [timing[key]["min_s"], timing[key]["max_s"]],
            "gyroarray_runs": timing[key]["runs"],
            f"{tool}_median_s": theirs_t[0],
            f"{tool}_spread_s": [theirs_t[1], theirs_t[2]],
            f"{tool}_runs": args.py_repeat if tool == "allantools" else max(args.py_repeat, 5),
            "speedup": theirs_t[0] / timing[key]["median_s"],
        })
    row["numpy_sum_median_s"] = ps[0]
    return row


def report(rows):
    print(f"{'':18}{'samples':>10} {'check (max rel)':>16} {'gyroarray':>11} {'python':>11} {'speedup':>8}")
    for r in rows:
        for key, tool in (("oadev", "allantools.oadev"), ("welch", "scipy welch")):
            v = r[key]
            mine = v.get("gyroarray_median_s")
            theirs = v.get("allantools_median_s", v.get("scipy_median_s"))
            cells = (f"{mine * 1e3:9.1f} ms {theirs * 1e3:9.1f} ms {v['speedup']:7.1f}×"
                     if mine is not None else "   not timed: results differ")
            ok = "equal" if v["equal"] else "DIFFER"
            print(f"{tool:18}{r['samples']:>10} {v['max_rel_diff']:9.1e} {ok:>6} {cells}")
        extra = r["oadev"]
        print(f"{'':28}oadev: {extra['shared_tau']} shared τ; only allantools m={extra['only_allantools']}, "
              f"only gyroarray m={extra['only_gyroarray']}")


def main():
    args = parse_args()
    if not args.in_venv:
        enter_venv(args)
    import allantools
    import numpy as np
    import scipy
    from scipy import signal

    os.makedirs(args.data_dir, exist_ok=True)
    sizes = [int(float(s)) for s in args.sizes.split(",")]
    rows = [compare_size(args, np, allantools, signal, n) for n in sizes]
    versions = {"python": sys.version.split()[0], "allantools": allantools.__version__,
                "scipy": scipy.__version__, "numpy": np.__version__}
    print("versions: " + ", ".join(f"{k} {v}" for k, v in versions.items()))
    report(rows)
    if args.out:
        with open(args.out, "w") as f:
            json.dump({"versions": versions, "results": rows}, f, indent=2)
    sys.exit(0 if all(r["oadev"]["equal"] and r["welch"]["equal"] for r in rows) else 1)


if __name__ == "__main__":
    main()
