#!/usr/bin/python3
"""Bond-flip rate and in-plane fluidity of a membrane run (docs/physics.md §6, "Flip rate").

From a run directory of `mpcflow run` with a [membrane] section and .vtp snapshots
(`membrane.snapshot_every`), for the snapshots from --first-step on:
  - flips per sweep: proposals and acceptances from membrane_timeseries.csv (cumulative counts),
    with block errors;
  - bond survival: the fraction of the bonds of a snapshot still present `lag` snapshots later,
    and the bond-loss rate per bond and time unit from its initial decay;
  - vertex diffusion on the surface: the mean-square displacement of the vertices' directions
    n_i = (x_i - c) / |x_i - c| about the centroid c, after removing the vesicle's rigid
    rotation (Kabsch fit of each snapshot onto the earlier one); for a quasi-spherical vesicle
    of radius R, <|n(t) - n(0)|^2> R^2 = 4 D t at short times (2D diffusion), fitted over the
    given lags; the long-time D from MSD = c + 4 D t over the longest half of the lags. Errors: the standard deviation over blocks of time origins / sqrt(blocks).
Usage: scripts/membrane_fluidity.py RUN_DIR [--first-step 4000] [--lags 1 2 4 8 16]
"""
import argparse
import glob
import math
import os
import re
import sys

import numpy as np

from membrane_vtp import read_vtp


def bonds(tri):
    e = np.sort(np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]]), axis=1)
    return set(map(tuple, np.unique(e, axis=0)))


def kabsch(a, b):
    """Rotation r minimising |a r^T - b| (rows are points, both centred)."""
    u, _, vt = np.linalg.svd(b.T @ a)
    d = np.sign(np.linalg.det(u @ vt))
    return u @ np.diag([1, 1, d]) @ vt


def block_mean(x, blocks):
    parts = np.array_split(np.asarray(x, dtype=float), blocks)
    m = np.array([p.mean() for p in parts if len(p)])
    return m.mean(), m.std(ddof=1) / math.sqrt(len(m)) if len(m) > 1 else float("nan")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--first-step", type=int, default=0)
    ap.add_argument("--lags", type=int, nargs="+", default=[1, 2, 4, 8, 16, 32, 64])
    ap.add_argument("--blocks", type=int, default=5)
    args = ap.parse_args()

    rows = [l.strip().split(",") for l in open(os.path.join(args.run, "membrane_timeseries.csv"))]
    head, rows = rows[0], [r for r in rows[1:] if int(r[0]) >= args.first_step]
    step = np.array([int(r[head.index("step")]) for r in rows])
    time_ = np.array([float(r[head.index("time")]) for r in rows])
    acc = np.array([int(r[head.index("flips_accepted")]) for r in rows])
    prop = np.array([int(r[head.index("flips_proposed")]) for r in rows])
    dt = (time_[-1] - time_[0]) / (step[-1] - step[0])
    d_acc, d_prop, d_step = np.diff(acc), np.diff(prop), np.diff(step)
    a_ps, a_err = block_mean(d_acc / d_step, args.blocks)
    p_ps, p_err = block_mean(d_prop / d_step, args.blocks)
    print(f"[flips] {args.run}: from step {step[0]}, dt = {dt:g}; per step (one sweep when flip_every = 1): "
          f"proposed {p_ps:.2f} +- {p_err:.2f}, accepted {a_ps:.3f} +- {a_err:.3f}, "
          f"acceptance {a_ps / p_ps:.4f}", flush=True)

    files = []
    for f in glob.glob(os.path.join(args.run, "membrane_*.vtp")):
        s = int(re.search(r"membrane_(\d+)\.vtp$", f).group(1))
        if s >= args.first_step:
            files.append((s, f))
    files.sort()
    snaps = [read_vtp(f)[:2] for _, f in files]  # (vertices, triangles)
    steps = np.array([s for s, _ in files])
    if len(snaps) < max(args.lags) + 2:
        sys.exit(f"need more than {max(args.lags) + 1} snapshots, have {len(snaps)}")
    dts = (steps[1] - steps[0]) * dt
    nb = len(bonds(snaps[0][1]))
    print(f"[snapshots] {len(snaps)} from step {steps[0]} every {steps[1] - steps[0]} steps ({dts:g} time), "
          f"{len(snaps[0][0])} vertices, {nb} bonds", flush=True)
    bond_sets = [bonds(t) for _, t in snaps]
    # directions about the centroid, each snapshot rotated onto the previous one (rigid rotation
    # of the whole vesicle removed step by step)
    radius = np.mean([np.linalg.norm(x - x.mean(axis=0), axis=1).mean() for x, _ in snaps])
    dirs, prev = [], None
    for x, _ in snaps:
        d = x - x.mean(axis=0)
        n = d / np.linalg.norm(d, axis=1)[:, None]
        if prev is not None:
            n = n @ kabsch(n, prev).T
        dirs.append(n)
        prev = n
    lag_t, msd = [], []
    for lag in args.lags:
        surv = [len(bond_sets[i] & bond_sets[i + lag]) / nb for i in range(len(snaps) - lag)]
        m2 = [np.mean(np.sum((dirs[i + lag] - dirs[i]) ** 2, axis=1)) * radius ** 2 for i in range(len(snaps) - lag)]
        s_m, s_e = block_mean(surv, args.blocks)
        d_m, d_e = block_mean(m2, args.blocks)
        lag_t.append(lag * dts)
        msd.append((d_m, d_e))
        print(f"  lag {lag * dts:8.1f}: bonds kept {s_m:.4f} +- {s_e:.4f} (loss rate per bond "
              f"{-math.log(s_m) / (lag * dts):.2e} per time), MSD on the surface {d_m:.3f} +- {d_e:.3f} a^2 "
              f"(MSD / 4t = {d_m / (4 * lag * dts):.2e})", flush=True)
    # long-time diffusion: MSD = c + 4 D t (c: the shape-fluctuation plateau and the short-time
    # caging of a tethered vertex) by weighted least squares over the longest half of the lags
    k = len(lag_t) // 2
    t, y = np.array(lag_t[k:]), np.array([m for m, _ in msd[k:]])
    w = 1 / np.array([s for _, s in msd[k:]]) ** 2
    a = np.array([[np.sum(w), np.sum(w * t)], [np.sum(w * t), np.sum(w * t * t)]])
    cov = np.linalg.inv(a)
    c, slope = cov @ np.array([np.sum(w * y), np.sum(w * t * y)])
    print(f"[diffusion] R = {radius:.2f}: MSD = c + 4 D t over lags {lag_t[k]:g}..{lag_t[-1]:g}: "
          f"D = {slope / 4:.2e} +- {math.sqrt(cov[1, 1]) / 4:.1e} a^2 per time, c = {c:.3f} a^2", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
