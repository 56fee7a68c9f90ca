#!/usr/bin/env python3
"""`gyroarray allan` against allantools, each as a whole process on the same .npy.

    python3 tests/bench/allan_process.py [--repeat 7] [--file FILE.npy] [--also OTHER_BINARY]

Runs `gyroarray allan --rate 100 --json FILE` (23 octave τ, each with its noise type, EDF and
interval) and a Python process that imports numpy and allantools, loads the file and calls
`allantools.oadev(y, rate=100, data_type='freq', taus='octave')` (deviations and allantools'
simple error bars), taking turns run by run, each under `/usr/bin/time` (wall, CPU = user +
system, peak RSS), and prints the medians and the ratio. The file is compare.py's (run it
first: it writes the file and the venv with allantools). Not a test: the numbers vary with
the machine's load.
"""
import argparse
import os
import statistics
import subprocess
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

PY = ("import sys, numpy as np, allantools; y = np.load(sys.argv[1]); "
      "allantools.oadev(y, rate=100.0, data_type='freq', taus='octave')")


def timed(cmd):
    """(wall s, CPU s, peak RSS MB) of one run of `cmd`, its output discarded."""
    with tempfile.NamedTemporaryFile("r") as f:
        subprocess.run(["/usr/bin/time", "-o", f.name, "-f", "%e %U %S %M", *cmd],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        wall, user, system, rss = f.read().split()[-4:]
    return float(wall), float(user) + float(system), int(rss) / 1024


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--repeat", type=int, default=7)
    p.add_argument("--file", default=os.path.join(ROOT, "target", "bench", "compare-10000000.npy"))
    p.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "gyroarray"))
    p.add_argument("--also", help="another gyroarray binary, timed in the same turns")
    p.add_argument("--python", default=os.path.join(ROOT, "target", "bench", "venv", "bin", "python"))
    args = p.parse_args()
    sides = {
        "gyroarray allan --json": [args.bin, "allan", "--rate", "100", "--json", args.file],
        "numpy + allantools.oadev": [args.python, "-c", PY, args.file],
    }
    if args.also:
        sides[f"{args.also} allan --json"] = [args.also, *sides["gyroarray allan --json"][1:]]
    runs = {k: [] for k in sides}
    for _ in range(args.repeat):
        for k, cmd in sides.items():
            runs[k].append(timed(cmd))
    med = {k: [statistics.median(r[i] for r in v) for i in range(3)] for k, v in runs.items()}
    for k, (wall, cpu, rss) in med.items():
        lo, hi = min(r[0] for r in runs[k]), max(r[0] for r in runs[k])
        print(f"{k:26} wall {wall:.3f} s ({lo:.3f}–{hi:.3f})  CPU {cpu:.3f} s  peak RSS {rss:.1f} MB")
    (g, a) = (med["gyroarray allan --json"], med["numpy + allantools.oadev"])
    print(f"speed-up: wall {a[0] / g[0]:.1f}×, CPU {a[1] / g[1]:.1f}× "
          f"(medians of {args.repeat} turns)")


if __name__ == "__main__":
    main()
