"""Loads each file `gyroarray export` writes as its tool loads it, and checks the keys and
values the tool checks, and the values against the datasheet they came from.

    python tests/exports/check_exports.py target/debug/gyroarray

Kalibr (not on PyPI; it needs ROS): its ImuParameters reads imu.yaml with yaml.safe_load
and refuses a missing key (a KeyError) or a value <= 0 of update_rate and the four noise
keys; rostopic must be a string. Those checks are repeated here on PyYAML's load.
gnss-ins-sim (not on PyPI): its IMU(accuracy=dict) needs the keys gyro_b, gyro_b_stability,
gyro_arw, accel_b, accel_b_stability, accel_vrw (gyro_b_corr, accel_b_corr optional), each
an array per axis; the file is run as Python and the dict checked so. VINS reads its keys
with OpenCV's cv::FileStorage: here OpenCV's own (opencv-python-headless) reads the file and
its keys. The ROS covariances are float64[9]. MATLAB's file is not run (no MATLAB or Octave
here).
"""

import math
import runpy
import subprocess
import sys
import tempfile
from pathlib import Path

import cv2
import numpy as np
import yaml

D2R = math.pi / 180

# ADIS16448-like figures (Kalibr's issue #63) and, alone, a gyro that lacks every other term.
FULL = """{"name": "full", "rate_hz": 200,
  "gyro": {"angle_random_walk": "0.66 °/√h", "bias_instability": "5 °/h",
           "bias_instability_tau_s": 30, "rate_random_walk": "20 °/h/√h"},
  "accel": {"velocity_random_walk": "0.11 m/s/√h", "bias_instability": "0.002 m/s²",
            "bias_instability_tau_s": 50, "acceleration_random_walk": "1e-4 m/s²/√s"}}"""
GYRO_ONLY = '{"name": "gyro only", "gyro": {"angle_random_walk": "0.66 °/√h"}}'

failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def close(a, b, rel=1e-6):
    return abs(a - b) <= rel * abs(b)


def export(gyroarray, sheet, tool, json=False, source="--datasheet"):
    """The file (or JSON) of `tool` from a datasheet, or from a log (`source` [path, --gyro, G])."""
    args = [gyroarray, "export", *([source, str(sheet)] if isinstance(source, str) else source), "--to", tool]
    return subprocess.run(args + (["--json"] if json else []), check=True,
                          capture_output=True, text=True).stdout


def fields(gyroarray, sheet, tool, source="--datasheet"):
    """The tool's fields as the passport has them: name -> (number written, placeholder?)."""
    import json
    out = {}
    for f in json.loads(export(gyroarray, sheet, tool, json=True, source=source))["fields"]:
        v = f["value"] or f.get("placeholder")
        if v is not None:
            out[f["name"]] = (v["value"], f["value"] is None)
    return out


def kalibr(data, name):
    """ImuParameters' checks: the key must be there, rostopic a string, the rest > 0."""
    check(isinstance(data.get("rostopic"), str), f"{name}: rostopic is a string")
    for key in ["update_rate", "accelerometer_noise_density", "accelerometer_random_walk",
                "gyroscope_noise_density", "gyroscope_random_walk"]:
        v = data.get(key)
        check(isinstance(v, (int, float)) and v > 0, f"{name}: {key} = {v!r} is a number > 0")
    # Kalibr's discrete σ = density / sqrt(1/rate) is computed without an error.
    math.sqrt(1.0 / data["update_rate"])


def gnss_ins_sim(imu_err, name):
    """IMU(accuracy=imu_err)'s checks: the required keys, each an array of three."""
    for key in ["gyro_b", "gyro_b_stability", "gyro_arw", "accel_b", "accel_b_stability",
                "accel_vrw"]:
        check(key in imu_err, f"{name}: {key} is there")
    for key, v in imu_err.items():
        check(isinstance(v, np.ndarray) and v.shape == (3,) and np.all(np.isfinite(v)),
              f"{name}: {key} is an array of 3 finite numbers")
    # The conversions it applies, which must not fail.
    _ = imu_err["gyro_arw"] * D2R / 60.0, imu_err["gyro_b_stability"] * D2R / 3600.0


def file_storage(text, tmp):
    """The top-level keys and numbers of `text` as cv::FileStorage reads them (VINS's
    readParameters: fsSettings["acc_n"] and so on)."""
    path = Path(tmp) / "vins.yaml"
    path.write_text(text, encoding="utf-8")
    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
    check(fs.isOpened(), "vins: cv::FileStorage opens the file")
    out = {k: fs.getNode(k).real() for k in fs.root().keys() if fs.getNode(k).isReal()}
    fs.release()
    return out


def same_values(loaded, want, name):
    for key, (v, placeholder) in want.items():
        got = loaded.get(key)
        got = got if np.isscalar(got) or got is None else np.ravel(got)[0]
        check(got is not None and close(float(got), v),
              f"{name}: {key} = {got} is the passport's {'placeholder ' if placeholder else ''}{v}")


def log_outputs(gyroarray, tmp):
    """A EuRoC imu0.csv written here (numpy): each gyro output's files (--gyro), each loaded as
    its tool loads it, with that output's values and the accelerometer on its axis."""
    rng = np.random.default_rng(7)
    n, axes = 120_000, "xyz"
    t = 1403636579758555392 + np.arange(n, dtype=np.int64) * 10_000_000
    # Axis k's white noise is (k + 1) times the first's, so each axis has terms of its own.
    cols = [np.cumsum(rng.normal(0, 2e-5, n)) + rng.normal(0, 0.005 * (k % 3 + 1), n) for k in range(6)]
    head = "#timestamp [ns]," + ",".join([f"w_RS_S_{a} [rad s^-1]" for a in axes] + [f"a_RS_S_{a} [m s^-2]" for a in axes])
    path = Path(tmp) / "imu0.csv"
    with path.open("w", encoding="utf-8") as f:
        f.write(head + "\n")
        for i in range(n):
            f.write(f"{t[i]}," + ",".join(f"{c[i]:.9g}" for c in cols) + "\n")
    seen = {}
    for gyro in ["w_RS_S_x", "w_RS_S_y", "w_RS_S_z", "mean"]:
        source = [str(path), "--gyro", gyro]
        name = f"kalibr (log, --gyro {gyro})"
        text = export(gyroarray, None, "kalibr", source=source)
        data = yaml.safe_load(text)
        kalibr(data, name)
        same_values(data, fields(gyroarray, None, "kalibr", source=source), name)
        axis = gyro[-1] if gyro != "mean" else "x"
        check(f"# accelerometer: a_RS_S_{axis}\n" in text, f"{name}: the accelerometer on its axis")
        seen[gyro] = (data["gyroscope_noise_density"], data["accelerometer_noise_density"])
        imu_err = Path(tmp) / "imu_err_log.py"
        imu_err.write_text(export(gyroarray, None, "gnss-ins-sim", source=source), encoding="utf-8")
        gnss_ins_sim(runpy.run_path(str(imu_err))["imu_err"], f"gnss-ins-sim (log, --gyro {gyro})")
    gyros = [v[0] for v in seen.values()]
    check(len(set(gyros)) == len(gyros), f"kalibr (log): each output its own gyroscope_noise_density {gyros}")
    accels = [seen[g][1] for g in ["w_RS_S_x", "w_RS_S_y", "w_RS_S_z"]]
    check(len(set(accels)) == 3, f"kalibr (log): each axis its own accelerometer_noise_density {accels}")


def main(gyroarray):
    with tempfile.TemporaryDirectory() as tmp:
        sheets = {}
        for label, text in [("full", FULL), ("gyro only", GYRO_ONLY)]:
            sheets[label] = Path(tmp) / f"{label.replace(' ', '_')}.json"
            sheets[label].write_text(text, encoding="utf-8")
        for label, sheet in sheets.items():
            name = f"kalibr ({label})"
            text = export(gyroarray, sheet, "kalibr")
            data = yaml.safe_load(text)
            kalibr(data, name)
            want = fields(gyroarray, sheet, "kalibr")
            same_values(data, want, name)
            placeholders = [k for k, (_, p) in want.items() if p]
            for k in placeholders:
                line = next(l for l in text.splitlines() if l.startswith(k + ":"))
                check("PLACEHOLDER" in line, f"{name}: {k} is marked a placeholder")
            check((label == "full") == (not placeholders),
                  f"{name}: placeholders only where the datasheet lacks the term: {placeholders}")

            name = f"vins ({label})"
            data = file_storage(export(gyroarray, sheet, "vins"), tmp)
            for key in ["acc_n", "acc_w", "gyr_n", "gyr_w"]:
                check(isinstance(data.get(key), float) and data[key] > 0, f"{name}: {key} > 0")
            same_values(data, fields(gyroarray, sheet, "vins"), name)

            name = f"gnss-ins-sim ({label})"
            py = Path(tmp) / "imu_err.py"
            py.write_text(export(gyroarray, sheet, "gnss-ins-sim"), encoding="utf-8")
            imu_err = runpy.run_path(str(py))["imu_err"]
            gnss_ins_sim(imu_err, name)
            same_values(imu_err, fields(gyroarray, sheet, "gnss-ins-sim"), name)

            name = f"ros-cov ({label})"
            text = export(gyroarray, sheet, "ros-cov")
            data = yaml.safe_load(text) or {}
            # Without a rate there is no per-sample variance: no key, and the file says why.
            check(len(data) == 2 or "not written (no rate" in text, f"{name}: both covariances, or why not")
            for key, v in data.items():
                check(len(v) == 9 and v[0] == v[4] == v[8] > 0 and v[1] == 0.0,
                      f"{name}: {key} is a 3×3 diagonal")

        # The full datasheet's figures, converted here: Kalibr in SI, gnss-ins-sim in its units.
        data = yaml.safe_load(export(gyroarray, sheets["full"], "kalibr"))
        check(close(data["gyroscope_noise_density"], 0.66 / 60 * D2R), "kalibr: N = 0.66 °/√h in rad/s/√Hz")
        check(close(data["gyroscope_random_walk"], 20 / 3600 / 60 * D2R), "kalibr: K = 20 °/h/√h in rad/s²/√Hz")
        check(close(data["accelerometer_noise_density"], 0.11 / 60), "kalibr: VRW 0.11 m/s/√h in m/s²/√Hz")
        check(close(data["accelerometer_random_walk"], 1e-4), "kalibr: AcRW 1e-4 m/s³/√Hz")
        check(data["update_rate"] == 200, "kalibr: the datasheet's rate")
        py = Path(tmp) / "imu_err.py"
        py.write_text(export(gyroarray, sheets["full"], "gnss-ins-sim"), encoding="utf-8")
        imu_err = runpy.run_path(str(py))["imu_err"]
        check(close(imu_err["gyro_arw"][0], 0.66), "gnss-ins-sim: gyro_arw in °/√h")
        check(close(imu_err["accel_vrw"][2], 0.11), "gnss-ins-sim: accel_vrw in m/s/√h")
        log_outputs(gyroarray, tmp)
    print(f"{len(failures)} failed")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else "target/debug/gyroarray"))
