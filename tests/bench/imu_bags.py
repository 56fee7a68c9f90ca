#!/usr/bin/env python3
"""Writes a ROS 1 bag, or a ROS 2 bag in MCAP storage (a directory holding one .mcap), with
rosbags' writers (uncompressed chunks), of one static IMU's sensor_msgs/Imu messages on
/imu0: 3 h at 400 Hz by default (4.32 M messages, about 1.6 GB), for the big-file benchmark
(tests/bench/big_files.py) and never committed.

    python3 tests/bench/imu_bags.py OUT.bag|OUT_DIR [--rate 400] [--duration 10800] [--seed 7]

The signal is tests/bench/euroc_big.py's (its noise levels; ns stamps with ±0.1 T jitter),
made a block at a time.
"""
import os
import shutil
from pathlib import Path

import numpy as np

from euroc_big import ACCEL_NOISE, EPOCH_NS, GRAVITY, arguments, gyro_noise

BLOCK = 1 << 16


def blocks(rate, duration, seed):
    """(stamps ns, gyros rad/s, accelerometers m/s²) in blocks of BLOCK messages."""
    rng = np.random.default_rng(seed)
    n = int(round(rate * duration))
    period_ns = 1e9 / rate
    white, walk, bias = gyro_noise(rate)
    level = np.zeros(3)
    for start in range(0, n, BLOCK):
        k = min(BLOCK, n - start)
        stamps = EPOCH_NS + np.round(
            np.arange(start, start + k) * period_ns + rng.uniform(-0.1, 0.1, k) * period_ns).astype(np.int64)
        steps = np.cumsum(walk * rng.standard_normal((k, 3)), axis=0) + level
        level = steps[-1]
        gyro = bias * np.arange(1, 4) + white * rng.standard_normal((k, 3)) + steps
        accel = np.array(GRAVITY) + ACCEL_NOISE * rng.standard_normal((k, 3))
        yield stamps, gyro, accel


def main():
    a = arguments(__doc__, 10800.0)
    from rosbags.typesys import Stores, get_typestore

    ros1 = a.out.endswith(".bag")
    ts = get_typestore(Stores.ROS1_NOETIC if ros1 else Stores.ROS2_HUMBLE)
    T = ts.types
    Imu, Header, Time = T["sensor_msgs/msg/Imu"], T["std_msgs/msg/Header"], T["builtin_interfaces/msg/Time"]
    Quaternion, Vector3 = T["geometry_msgs/msg/Quaternion"], T["geometry_msgs/msg/Vector3"]
    serialize = ts.serialize_ros1 if ros1 else ts.serialize_cdr
    seq = "seq" in Header.__dataclass_fields__
    still = Quaternion(x=0.0, y=0.0, z=0.0, w=1.0)
    unknown, zeros = np.full(9, -1.0), np.zeros(9)

    def write_all(w):
        conn = w.add_connection("/imu0", "sensor_msgs/msg/Imu", typestore=ts)
        i = 0
        for stamps, gyro, accel in blocks(a.rate, a.duration, a.seed):
            for ns, g, f in zip(stamps.tolist(), gyro.tolist(), accel.tolist()):
                kw = {"stamp": Time(sec=ns // 1_000_000_000, nanosec=ns % 1_000_000_000), "frame_id": "imu"}
                if seq:
                    kw["seq"] = i
                msg = Imu(header=Header(**kw), orientation=still, orientation_covariance=unknown,
                          angular_velocity=Vector3(x=g[0], y=g[1], z=g[2]), angular_velocity_covariance=zeros,
                          linear_acceleration=Vector3(x=f[0], y=f[1], z=f[2]),
                          linear_acceleration_covariance=zeros)
                w.write(conn, ns, serialize(msg, "sensor_msgs/msg/Imu"))
                i += 1

    if ros1:
        from rosbags.rosbag1 import Writer
        if os.path.exists(a.out):
            os.unlink(a.out)
        with Writer(Path(a.out)) as w:
            write_all(w)
        return
    from rosbags.rosbag2 import StoragePlugin, Writer
    shutil.rmtree(a.out, ignore_errors=True)
    with Writer(Path(a.out), version=9, storage_plugin=StoragePlugin.MCAP) as w:
        write_all(w)


if __name__ == "__main__":
    main()
