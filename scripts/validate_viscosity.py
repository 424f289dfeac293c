#!/usr/bin/python3
"""Error against run time: viscosity from gravity-driven Poiseuille flow in the R = 8 capillary
against SRD theory, for float and double and two time steps, at several run lengths.

Each line is one run: its wall time and the relative viscosity error |eta/eta_theory - 1| with the
run's own statistical error bar, so a user sees what accuracy each second buys.

    scripts/validate_viscosity.py [--lz 20] [--steps 1000,3000,10000] [--out runs/validate]
"""
import argparse
import json
import os
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

# Per time step: gravity for a centre velocity of ~0.2 (eta = 20.1 at h = 0.025, 5.43 at h = 0.1)
# and warm-up steps for 1.7 viscous times R^2 rho / eta (slowest start-up mode decayed by e^-10).
CASES = {0.025: {"gravity": 0.025, "warmup": 2500}, 0.1: {"gravity": 0.0068, "warmup": 2000}}


def run(exe, out, dt, precision, steps, lz):
    case = CASES[dt]
    cmd = [exe, "run", os.path.join(ROOT, "configs", "poiseuille_cylinder.toml"), "--out", out, "-q",
           "--steps", str(steps), "--set", f"run.warmup={case['warmup']}", "--set", f"solvent.dt={dt}",
           "--set", f"solvent.gravity={case['gravity']}", "--set", f"run.precision=\"{precision}\"",
           "--set", f"box.lz={lz}"]
    subprocess.run(cmd, check=True)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "mpcflow"))
    ap.add_argument("--lz", type=int, default=20, help="tube length (80 is the paper's)")
    ap.add_argument("--steps", default="1000,3000,10000", help="sampled steps, comma separated")
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "validate"))
    args = ap.parse_args()
    steps = [int(s) for s in args.steps.split(",")]
    print(f"# cylinder R = 8, L = {args.lz}, M = 10, alpha = 90 deg, MBS thermostat, mirror virtual particles")
    print(f"{'precision':>9} {'dt':>6} {'steps':>6} {'wall_s':>7} {'eta':>8} {'theory':>8} {'rel_err':>8} "
          f"{'stat_err':>8} {'slip':>7} {'Mps/s':>6}")
    for precision in ("double", "float"):
        for dt in CASES:
            for n in steps:
                out = os.path.join(args.out, f"{precision}_dt{dt}_n{n}")
                s = run(args.exe, out, dt, precision, n, args.lz)
                eta, th = s["viscosity"]["value"], s["viscosity"]["theory"]
                print(f"{precision:>9} {dt:>6} {n:>6} {s['wall_time_s']:7.1f} {eta:8.3f} {th:8.3f} "
                      f"{abs(eta / th - 1):8.2%} {s['viscosity']['error'] / th:8.2%} {s['slip_fraction']:7.2%} "
                      f"{s['particle_steps_per_s'] / 1e6:6.1f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
