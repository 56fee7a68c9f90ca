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


EPOCH_NS = 1_403_636_579_758_555_392
GRAVITY = (0.0, 0.0, 9.81)  # m/s², and the accelerometers' white noise per sample:
ACCEL_NOISE = 0.02


def gyro_noise(rate):
    """Per sample at `rate` Hz: the white noise (rad/s, 0.2 °/√h), the random walk's step
    (rad/s, 3 °/h/√h) and gyro k's bias (k + 1) · 1e-4 rad/s."""
    return 0.2 * np.pi / 180 / 60 * np.sqrt(rate), 3.0 * np.pi / 180 / 3600 ** 1.5 / np.sqrt(rate), 1e-4


def arguments(doc, duration_s):
    """OUT, --rate (400 Hz), --duration (`duration_s`) and --seed (7) from the command line."""
    p = argparse.ArgumentParser(description=doc.splitlines()[0])
    p.add_argument("out")
    p.add_argument("--rate", type=float, default=400.0)
    p.add_argument("--duration", type=float, default=duration_s)
    p.add_argument("--seed", type=int, default=7)
    return p.parse_args()


def main():
    a = arguments(__doc__, 3600.0)
    rng = np.random.default_rng(a.seed)
    n = int(round(a.rate * a.duration))
    period_ns = 1e9 / a.rate
    # The offsets in float64, the epoch added in int64: 1.4e18 as a float64 is only good to
    # 256 ns, which would make every step a multiple of 256 ns.
    stamps = EPOCH_NS + np.round(
        np.arange(n) * period_ns + rng.uniform(-0.1, 0.1, n) * period_ns).astype(np.int64)
    white, walk, bias = gyro_noise(a.rate)
    cols = {"#timestamp [ns]": stamps}
    for k, axis in enumerate("xyz"):
        cols[f"w_RS_S_{axis} [rad s^-1]"] = (
            bias * (k + 1) + white * rng.standard_normal(n) + np.cumsum(walk * rng.standard_normal(n)))
    for axis, g in zip("xyz", GRAVITY):
        cols[f"a_RS_S_{axis} [m s^-2]"] = g + ACCEL_NOISE * rng.standard_normal(n)
    pd.DataFrame(cols).to_csv(a.out, index=False, float_format="%.10g")


if __name__ == "__main__":
    main()
