#!/usr/bin/python3
"""Test of scripts/tilt_statistics.py (tests/CMakeLists.txt: ctest tilt-statistics) on synthetic
tilt-vector series of known law: a 2D Ornstein-Uhlenbeck process about the axis (ratio 4/pi,
mean vector ~0, correlation time as set) and a ring of fixed length whose direction diffuses
(ratio ~1); the sampling window from summary.json, padded rows skipped, bad input refused."""
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "scripts", "tilt_statistics.py")
sys.path.insert(0, os.path.join(HERE, "..", "scripts"))
import tilt_statistics as ts  # noqa: E402

EVERY = 50  # steps between samples


def write_run(d, t, warmup_rows=0, padded_rows=0):
    """A run directory whose coupled_timeseries.csv holds warm-up rows, rows of an older mpcflow
    (rim_tilt_x empty, as a resume pads them) and then the sampled tilt vectors t."""
    os.makedirs(d)
    n = warmup_rows + padded_rows + len(t)
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"sampled_steps": len(t) * EVERY}, f)
    with open(os.path.join(d, "coupled_timeseries.csv"), "w") as f:
        f.write("step,rim_tilt,rim_tilt_x,rim_tilt_y\n")
        for k in range(n):
            step = 1000 + (k + 1) * EVERY
            if k < padded_rows:
                f.write(f"{step},3.0,,\n")
            elif k < padded_rows + warmup_rows:
                f.write(f"{step},99.0,99.0,99.0\n")  # before the window: must not count
            else:
                x, y = t[k - padded_rows - warmup_rows]
                f.write(f"{step},{math.hypot(x, y)},{x},{y}\n")


def ou(rng, n, tau, sigma):
    """2D OU samples with correlation time tau (in samples), stationary deviation sigma per component."""
    a = math.exp(-1 / tau)
    t = np.zeros((n, 2))
    t[0] = rng.normal(0, sigma, 2)
    for k in range(1, n):
        t[k] = a * t[k - 1] + rng.normal(0, sigma * math.sqrt(1 - a * a), 2)
    return t


def ring(rng, n, radius, width, angle_step):
    phi = np.cumsum(rng.normal(0, angle_step, n))
    r = radius + width * rng.normal(size=n)
    return np.stack([r * np.cos(phi), r * np.sin(phi)], axis=1)


def main():
    rng = np.random.default_rng(7)
    with tempfile.TemporaryDirectory() as tmp:
        # about the axis: 20,000 samples, correlation time 50 samples = 2500 steps
        d = os.path.join(tmp, "ou")
        write_run(d, ou(rng, 20000, 50.0, 10.0), warmup_rows=300, padded_rows=40)
        steps, t = ts.read_run(d)
        assert len(t) == 20000 and (t != 99.0).all(), "warm-up or padded rows read"
        s = ts.run_statistics(steps, t, 6)
        assert abs(s["ratio"] - ts.GAUSSIAN_RATIO) < 0.04, s
        assert s["mean_vector_length"][0] < 5 * s["mean_vector_length"][1], s
        assert abs(s["mean_length"][0] - 10.0 * math.sqrt(math.pi / 2)) < 4 * s["mean_length"][1] + 0.3, s
        assert abs(s["correlation_steps"] - 2500) < 0.2 * 2500, s
        # a ring of 15 degrees: ratio ~1 + (width / radius)^2
        d = os.path.join(tmp, "ring")
        write_run(d, ring(rng, 5000, 15.0, 1.0, 0.02))
        s = ts.run_statistics(*ts.read_run(d), 6)
        assert s["ratio"] < 1.02, s
        assert abs(s["mean_length"][0] - 15.0) < 0.2, s
        # the command line over several runs: the ensemble of last samples, and the Gaussian's share
        runs = []
        for k in range(8):
            runs.append(os.path.join(tmp, f"r{k}"))
            write_run(runs[-1], ring(rng, 200, 15.0, 2.0, 0.05))
        r = subprocess.run([sys.executable, TOOL] + runs, capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + r.stderr
        assert "over the 8 runs' last samples" in r.stdout and "of draws" in r.stdout, r.stdout
        assert ts.gaussian_fraction(1.02, 8) < 0.01 and ts.gaussian_fraction(1.4, 8) > 0.7
        # a series without the tilt vector, and too few blocks: refused with the reason
        old = os.path.join(tmp, "old")
        os.makedirs(old)
        with open(os.path.join(old, "summary.json"), "w") as f:
            json.dump({"sampled_steps": 100}, f)
        with open(os.path.join(old, "coupled_timeseries.csv"), "w") as f:
            f.write("step,rim_tilt\n1,2\n")
        r = subprocess.run([sys.executable, TOOL, old], capture_output=True, text=True)
        assert r.returncode != 0 and "no rim_tilt_x" in r.stderr, r.stderr
        r = subprocess.run([sys.executable, TOOL, runs[0], "--blocks", "1"], capture_output=True, text=True)
        assert r.returncode != 0 and "--blocks 1" in r.stderr, r.stderr
    print("tilt_statistics: ok")


if __name__ == "__main__":
    main()
