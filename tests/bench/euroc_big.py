#!/usr/bin/env python3
"""Writes a EuRoC / Kalibr imu0/data.csv of a static IMU: 1 h at 400 Hz (1.44 M rows × 7
columns, about 140 MB), for the big-file benchmark (tests/bench/big_csv.py) and never
committed.

    python3 tests/bench/euroc_big.py OUT.csv [--rate 400] [--duration 3600] [--seed 7]

Stamps are ns with ±0.1 T uniform jitter; the gyros (rad/s) carry white noise (ARW about
0.2 °/√h), a random walk and a small bias; the accelerometers (m/s²) gravity plus noise.
"""
import argparse

import numpy as np
import pandas as pd


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("out")
    p.add_argument("--rate", type=float, default=400.0)
    p.add_argument("--duration", type=float, default=3600.0)
    p.add_argument("--seed", type=int, default=7)
    a = p.parse_args()
    rng = np.random.default_rng(a.seed)
    n = int(round(a.rate * a.duration))
    period_ns = 1e9 / a.rate
    # The offsets in float64, the epoch added in int64: 1.4e18 as a float64 is only good to
    # 256 ns, which would make every step a multiple of 256 ns.
    stamps = 1_403_636_579_758_555_392 + np.round(
        np.arange(n) * period_ns + rng.uniform(-0.1, 0.1, n) * period_ns).astype(np.int64)
    white = 0.2 * np.pi / 180 / 60 * np.sqrt(a.rate)        # rad/s per sample for 0.2 °/√h
    walk = 3.0 * np.pi / 180 / 3600 ** 1.5 / np.sqrt(a.rate)  # rad/s per step for 3 °/h^1.5
    cols = {"#timestamp [ns]": stamps}
    for k, axis in enumerate("xyz"):
        cols[f"w_RS_S_{axis} [rad s^-1]"] = (
            1e-4 * (k + 1) + white * rng.standard_normal(n) + np.cumsum(walk * rng.standard_normal(n)))
    for axis, g in zip("xyz", (0.0, 0.0, 9.81)):
        cols[f"a_RS_S_{axis} [m s^-2]"] = g + 0.02 * rng.standard_normal(n)
    pd.DataFrame(cols).to_csv(a.out, index=False, float_format="%.10g")


if __name__ == "__main__":
    main()
