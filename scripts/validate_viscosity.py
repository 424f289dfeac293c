#!/usr/bin/python3
"""Error against run time: viscosity from gravity-driven Poiseuille flow in the R = 8 capillary
against SRD theory, for float and double and two time steps, at several run lengths.

Each line is one (precision, time step, run length): the wall time of one run, and over --seeds
independent runs the error a single run of that length makes (rms of eta/eta_theory - 1), the bias
(mean over seeds, with the standard error from their spread), the spread itself next to the mean
block error bar the runs report, and the slip. A user sees what accuracy each second buys, and
whether the block error bars are honest.

    scripts/validate_viscosity.py [--lz 20] [--steps 1000,4000,12000] [--seeds 4] [--out runs/validate]
"""
import argparse
import json
import math
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Per time step: gravity for a centre velocity of ~0.2 (eta = 20.1 at h = 0.025, 5.43 at h = 0.1)
# and warm-up steps for 1.7 viscous times R^2 rho / eta (slowest start-up mode decayed by e^-10).
CASES = {0.025: {"gravity": 0.025, "warmup": 2500}, 0.1: {"gravity": 0.0068, "warmup": 2000}}


def run(exe, out, dt, precision, steps, lz, seed):
    case = CASES[dt]
    cmd = [exe, "run", os.path.join(ROOT, "configs", "poiseuille_cylinder.toml"), "--out", out, "-q",
           "--steps", str(steps), "--set", f"run.warmup={case['warmup']}", "--set", f"solvent.dt={dt}",
           "--set", f"solvent.gravity={case['gravity']}", "--set", f"run.precision=\"{precision}\"",
           "--set", f"box.lz={lz}", "--set", f"run.seed={seed}"]
    subprocess.run(cmd, check=True)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def mean_sd(xs):
    m = sum(xs) / len(xs)
    sd = math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1)) if len(xs) > 1 else float("nan")
    return m, sd


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "mpcflow"))
    ap.add_argument("--lz", type=int, default=20, help="tube length (80 is the paper's)")
    ap.add_argument("--steps", default="1000,4000,12000", help="sampled steps, comma separated")
    ap.add_argument("--seeds", type=int, default=4, help="independent runs per line (run.seed = 1..N)")
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "validate"))
    args = ap.parse_args()
    steps = [int(s) for s in args.steps.split(",")]
    print(f"# cylinder R = 8, L = {args.lz}, M = 10, alpha = 90 deg, MBS thermostat, mirror virtual particles;"
          f" {args.seeds} seeds per line")
    print(f"{'precision':>9} {'dt':>6} {'steps':>6} {'wall_s':>7} {'theory':>8} {'run_err':>8} {'bias':>8} "
          f"{'+-':>6} {'spread':>7} {'block':>6} {'slip':>7} {'Mps/s':>6}")
    for precision in ("double", "float"):
        for dt in CASES:
            for n in steps:
                runs = [run(args.exe, os.path.join(args.out, f"{precision}_dt{dt}_n{n}_s{k}"), dt, precision, n,
                            args.lz, k) for k in range(1, args.seeds + 1)]
                th = runs[0]["viscosity"]["theory"]
                rel = [r["viscosity"]["value"] / th - 1 for r in runs]
                bias, spread = mean_sd(rel)
                rms = math.sqrt(sum(x * x for x in rel) / len(rel))
                block = sum(r["viscosity"]["error"] for r in runs) / len(runs) / th
                slip = sum(r["slip_fraction"] for r in runs) / len(runs)
                wall = sum(r["wall_time_s"] for r in runs) / len(runs)
                rate = sum(r["particle_steps_per_s"] for r in runs) / len(runs)
                print(f"{precision:>9} {dt:>6} {n:>6} {wall:7.1f} {th:8.3f} {rms:8.2%} {bias:+8.2%} "
                      f"{spread / math.sqrt(len(rel)):6.2%} {spread:7.2%} {block:6.2%} {slip:+7.2%} "
                      f"{rate / 1e6:6.1f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
