#!/usr/bin/env python3
"""Hours-long logs, whole process: `gyroarray analyse` on an 8 h, 400 Hz EuRoC CSV and on
3 h, 400 Hz ROS 1 and ROS 2 (MCAP) bags, beside pandas.read_csv + allantools.oadev on the CSV
and rosbags + allantools.oadev on the bags (octave τ, the three gyros in °/s).

    python3 tests/bench/big_files.py [--dir target/tmp] [--repeat 1] [--keep] [--only NAME]
                                     [--no-reference] [--bin target/release/gyroarray]
                                     [--python PY] [--out FILE]

Writes each file with tests/bench/euroc_big.py or tests/bench/imu_bags.py (never committed),
one at a time, and deletes it after its runs unless --keep. Prints, per file and tool: the
file's size, its rows (messages), the wall time and the peak RSS (medians of the runs, from
/usr/bin/time), and for gyroarray the budget of issue 24: 1.3 × the three f64 gyro series
plus 64 MB. Runs the Python side in the `bench` venv (target/bench/venv, made by
tests/bench/compare.py), installing numpy, pandas, allantools and rosbags into it where missing.
--no-reference runs gyroarray alone. The page is measured by tests/bench/big_page.mjs. Not a test: the numbers vary with the
machine's load.
"""
import argparse
import glob
import json
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
from big_csv import PANDAS_ALLANTOOLS, median_runs  # noqa: E402

ROSBAGS_ALLANTOOLS = r"""
import sys
from pathlib import Path
import numpy as np, allantools
from rosbags.highlevel import AnyReader
with AnyReader([Path(sys.argv[1])]) as r:
    imu = [c for c in r.connections if c.msgtype == 'sensor_msgs/msg/Imu']
    w = []
    for c, _, raw in r.messages(connections=imu):
        v = r.deserialize(raw, c.msgtype).angular_velocity
        w.append((v.x, v.y, v.z))
w = np.degrees(np.array(w))
for k in range(3):
    allantools.oadev(w[:, k], rate=400.0, data_type='freq', taus='octave')
"""

RATE_HZ = 400.0
FILES = [
    # name, writer arguments, rows, the reference tool and its script
    ("euroc_8h_400hz.csv", ["euroc_big.py", "--duration", "28800"], 11_520_000,
     "pandas + allantools", PANDAS_ALLANTOOLS),
    ("imu_3h_400hz_ros2", ["imu_bags.py", "--duration", "10800"], 4_320_000,
     "rosbags + allantools", ROSBAGS_ALLANTOOLS),
    ("imu_3h_400hz.bag", ["imu_bags.py", "--duration", "10800"], 4_320_000,
     "rosbags + allantools", ROSBAGS_ALLANTOOLS),
]


PACKAGES = {"numpy": "numpy", "pandas": "pandas", "allantools": "allantools", "rosbags": "rosbags==0.11.9"}


def ensure_packages(python):
    """The venv of `python` (made if missing) with PACKAGES importable."""
    if not os.path.exists(python):
        import venv
        venv.create(os.path.dirname(os.path.dirname(python)), with_pip=True)
    missing = [spec for mod, spec in PACKAGES.items()
               if subprocess.run([python, "-c", f"import {mod}"], capture_output=True).returncode]
    if missing:
        subprocess.run([python, "-m", "pip", "install", "-q", *missing], check=True)


def size_of(path):
    if os.path.isdir(path):
        return sum(os.path.getsize(f) for f in glob.glob(os.path.join(path, "*")))
    return os.path.getsize(path)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--dir", default=os.path.join(ROOT, "target", "tmp"))
    p.add_argument("--repeat", type=int, default=1)
    p.add_argument("--keep", action="store_true")
    p.add_argument("--bin", default=os.path.join(ROOT, "target", "release", "gyroarray"))
    p.add_argument("--python", default=os.path.join(ROOT, "target", "bench", "venv", "bin", "python"))
    p.add_argument("--only", help="run only the files whose name contains this")
    p.add_argument("--no-reference", action="store_true", help="run gyroarray alone")
    p.add_argument("--out")
    a = p.parse_args()
    os.makedirs(a.dir, exist_ok=True)
    ensure_packages(a.python)
    rows_out = []
    for name, writer, rows, tool, script in FILES:
        if a.only and a.only not in name:
            continue
        path = os.path.join(a.dir, name)
        if not os.path.exists(path):
            subprocess.run([a.python, os.path.join(HERE, writer[0]), path, *writer[1:]], check=True)
        # gyroarray reads the .mcap itself; rosbags the bag's directory.
        data = (glob.glob(os.path.join(path, "*.mcap")) or [path])[0]
        py = os.path.join(a.dir, "reference.py")
        with open(py, "w") as f:
            f.write(script)
        ref = [a.python, py, path] + ([os.devnull] if script is PANDAS_ALLANTOOLS else [])
        cmds = {"gyroarray CLI": [a.bin, "analyse", data], tool: ref}
        if a.no_reference:
            del cmds[tool]
        runs = median_runs(cmds, a.repeat)
        os.unlink(py)
        budget = 1.3 * 3 * rows * 8 + 64e6
        for t, r in runs.items():
            rows_out.append({"file": name, "file_bytes": size_of(path), "rows": rows, "tool": t,
                             "wall_s": r["wall_s"], "cpu_s": r["cpu_s"],
                             "peak_rss_bytes": r["peak_rss_bytes"],
                             "budget_bytes": budget if t == "gyroarray CLI" else None})
        if not a.keep:
            shutil.rmtree(path) if os.path.isdir(path) else os.unlink(path)
    print(f"| file | size MB | rows | tool | wall s | CPU s | peak RSS MB | budget MB |")
    print("|---|---:|---:|---|---:|---:|---:|---:|")
    for r in rows_out:
        budget = f"{r['budget_bytes'] / 1e6:.0f}" if r["budget_bytes"] else ""
        print(f"| {r['file']} | {r['file_bytes'] / 1e6:.0f} | {r['rows']:,} | {r['tool']} | "
              f"{r['wall_s']:.1f} | {r['cpu_s']:.1f} | {r['peak_rss_bytes'] / 1e6:.0f} | {budget} |")
    if a.out:
        with open(a.out, "w") as f:
            json.dump(rows_out, f, indent=1)


if __name__ == "__main__":
    main()
