#!/usr/bin/python3
"""Bending rigidity of the membrane model from the thermal fluctuations of quasi-spherical
vesicles (Milner & Safran, PRA 36 (1987) 4371).

The radius r = R (1 + u(theta, phi)) of each .vtp snapshot about the vertex centroid is fitted
by least squares with real orthonormal spherical harmonics up to lmax; the spectrum
S_l = <a_lm^2> (mean over m and snapshots) is compared with
    S_l = kBT / (kappa (l - 1)(l + 2)(l (l + 1) + sigma_bar)),
kappa and the reduced tension sigma_bar fitted over l = 3..7 (chi^2 with the block errors of
S_l). Error bars: jackknife over blocks of consecutive snapshots.

Usage (runs vesicle_relax with initial_shape = "sphere" and V* = 0.99 for each kappa and N):
  scripts/validate_bending_rigidity.py --kappa 10 20 40 --vertices 500 --steps 40000
  scripts/validate_bending_rigidity.py --analyse RUN_DIR --kappa 20   (existing run)
The analysis itself is tested on synthetic surfaces (tests/bending_spectrum_test.py).
"""
import argparse
import glob
import json
import math
import os
import re
import subprocess
import sys
import time

import numpy as np

from membrane_vtp import read_points as read_vtp_points


def real_sph_harm(lmax, theta, phi):
    """Real orthonormal spherical harmonics, columns ordered (l, m) with l = 0..lmax and
    m = -l..l: Y_lm = N_lm P_l^|m|(cos theta) * (sqrt2 cos(m phi) | 1 | sqrt2 sin(|m| phi))."""
    x = np.cos(theta)
    s = np.sqrt(np.maximum(0.0, 1.0 - x * x))
    p = {}  # P_l^m by the standard upward recursions
    for m in range(lmax + 1):
        p[(m, m)] = (-1) ** m * math.prod(range(1, 2 * m, 2)) * s ** m
        if m < lmax:
            p[(m + 1, m)] = x * (2 * m + 1) * p[(m, m)]
        for l in range(m + 2, lmax + 1):
            p[(l, m)] = (x * (2 * l - 1) * p[(l - 1, m)] - (l + m - 1) * p[(l - 2, m)]) / (l - m)
    cols = []
    for l in range(lmax + 1):
        for m in range(-l, l + 1):
            am = abs(m)
            n = math.sqrt((2 * l + 1) / (4 * math.pi) * math.factorial(l - am) / math.factorial(l + am))
            if m == 0:
                cols.append(n * p[(l, 0)])
            elif m > 0:
                cols.append(math.sqrt(2) * n * p[(l, am)] * np.cos(am * phi))
            else:
                cols.append(math.sqrt(2) * n * p[(l, am)] * np.sin(am * phi))
    return np.stack(cols, axis=1)


def mode_spectrum(points, lmax):
    """S_l = mean over m of a_lm^2 for u = r / <r> - 1 about the centroid, l = 0..lmax."""
    d = points - points.mean(axis=0)
    r = np.linalg.norm(d, axis=1)
    theta = np.arccos(np.clip(d[:, 2] / r, -1, 1))
    phi = np.arctan2(d[:, 1], d[:, 0])
    u = r / r.mean() - 1.0
    a, *_ = np.linalg.lstsq(real_sph_harm(lmax, theta, phi), u, rcond=None)
    return np.array([np.mean(a[l * l:(l + 1) ** 2] ** 2) for l in range(lmax + 1)])


def theory(ls, kappa, sigma, kT=1.0):
    ls = np.asarray(ls, dtype=float)
    return kT / (kappa * (ls - 1) * (ls + 2) * (ls * (ls + 1) + sigma))


def fit_kappa(ls, s, err, kT=1.0):
    """Least-squares (weights 1/err^2) fit of theory(ls, kappa, sigma): for each sigma the best
    kT/kappa is linear; sigma by a scan over (-l_min(l_min+1) + 0.5, 1000] and golden refinement."""
    ls = np.asarray(ls, dtype=float)
    w = 1.0 / np.asarray(err) ** 2

    def best(sig):
        g = theory(ls, 1.0, sig, 1.0)
        c = np.sum(w * s * g) / np.sum(w * g * g)
        return np.sum(w * (s - c * g) ** 2), c

    lo = -ls.min() * (ls.min() + 1) + 0.5
    grid = np.concatenate([np.linspace(lo, 50, 400), np.geomspace(50, 1000, 100)])
    chi = [best(g)[0] for g in grid]
    k = int(np.argmin(chi))
    a, b = grid[max(k - 1, 0)], grid[min(k + 1, len(grid) - 1)]
    q = (math.sqrt(5) - 1) / 2
    for _ in range(60):
        c1, c2 = b - q * (b - a), a + q * (b - a)
        if best(c1)[0] < best(c2)[0]:
            b = c2
        else:
            a = c1
    sig = 0.5 * (a + b)
    chi2, c = best(sig)
    return kT / c, sig, chi2


def spectrum_fit(spectra, ls, blocks, kT=1.0):
    """kappa, sigma_bar and their jackknife errors from per-snapshot spectra (rows), with the
    mean spectrum and its block error per l."""
    spectra = np.asarray(spectra)
    nb = min(blocks, len(spectra))
    parts = np.array_split(np.arange(len(spectra)), nb)
    block_means = np.array([spectra[p][:, ls].mean(axis=0) for p in parts])
    mean = block_means.mean(axis=0)
    err = block_means.std(axis=0, ddof=1) / math.sqrt(nb)
    kappa, sigma, chi2 = fit_kappa(ls, mean, err, kT)
    jk = []
    for j in range(nb):
        keep = np.delete(block_means, j, axis=0)
        jk.append(fit_kappa(ls, keep.mean(axis=0), err, kT)[:2])
    jk = np.array(jk)
    jerr = np.sqrt((nb - 1) / nb * np.sum((jk - jk.mean(axis=0)) ** 2, axis=0))
    return {"kappa": kappa, "kappa_err": jerr[0], "sigma_bar": sigma, "sigma_bar_err": jerr[1],
            "chi2": chi2, "dof": len(ls) - 2, "spectrum": mean.tolist(), "spectrum_err": err.tolist()}


def snapshot_spectra(run_dir, first_step, lmax):
    files = []
    for f in glob.glob(os.path.join(run_dir, "membrane_*.vtp")):
        step = int(re.search(r"membrane_(\d+)\.vtp$", f).group(1))
        if step >= first_step:
            files.append((step, f))
    files.sort()
    return [mode_spectrum(read_vtp_points(f), lmax) for _, f in files]


def run_vesicle(args, n, kappa, out):
    s0 = args.area / (2 * 500 - 4)  # the paper's triangle area: the bond length stays ~1 a
    area = s0 * (2 * n - 4)
    volume = args.reduced_volume * area ** 1.5 / (6 * math.sqrt(math.pi))
    sets = {"membrane.initial_shape": '"sphere"', "membrane.vertices": n, "membrane.area": area,
            "membrane.volume": volume, "membrane.kappa": kappa, "membrane.volume_ramp_steps": args.ramp,
            "membrane.snapshot_every": args.snapshot_every, "run.warmup": args.warmup,
            "run.steps": args.steps, "run.seed": args.seed, "run.sample_every": args.snapshot_every,
            "run.blocks": args.blocks, "membrane.dt": args.dt}
    cmd = [args.mpcflow, "run", os.path.join(args.root, "configs/vesicle_relax.toml"), "--out", out]
    for k, v in sets.items():
        cmd += ["--set", f"{k}={v}"]
    t0 = time.time()
    env = dict(os.environ, OMP_NUM_THREADS=str(args.threads))
    subprocess.run(cmd, check=True, env=env, stdout=subprocess.DEVNULL)
    return time.time() - t0


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--kappa", type=float, nargs="+", default=[10, 20, 40])
    ap.add_argument("--vertices", type=int, nargs="+", default=[500])
    ap.add_argument("--area", type=float, default=407.0, help="area at N = 500 (S0 kept for other N)")
    ap.add_argument("--reduced-volume", type=float, default=0.99)
    ap.add_argument("--warmup", type=int, default=4000)
    ap.add_argument("--steps", type=int, default=40000)
    ap.add_argument("--snapshot-every", type=int, default=200)
    ap.add_argument("--ramp", type=int, default=1000)
    ap.add_argument("--dt", type=float, default=0.01)
    ap.add_argument("--blocks", type=int, default=8)
    ap.add_argument("--lmax", type=int, default=10)
    ap.add_argument("--lfit", type=int, nargs=2, default=[3, 7])
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--threads", type=int, default=1)
    ap.add_argument("--mpcflow", default=os.path.join(root, "build/mpcflow"))
    ap.add_argument("--out", default="/tmp/bending_rigidity")
    ap.add_argument("--analyse", help="analyse this existing run directory (one kappa) instead of running")
    ap.add_argument("--json", help="write the results here")
    args = ap.parse_args()
    args.root = root
    ls = list(range(args.lfit[0], args.lfit[1] + 1))
    results = []
    jobs = [(None, args.kappa[0], args.analyse)] if args.analyse else \
        [(n, k, os.path.join(args.out, f"N{n}_kappa{k:g}")) for n in args.vertices for k in args.kappa]
    for n, kappa, out in jobs:
        wall = None
        if n is not None:
            print(f"[run] N = {n}, kappa = {kappa:g}: {args.warmup} + {args.steps} steps -> {out}", flush=True)
            wall = run_vesicle(args, n, kappa, out)
            print(f"[run] done in {wall:.0f} s", flush=True)
        spectra = snapshot_spectra(out, args.warmup + args.snapshot_every, args.lmax)
        r = spectrum_fit(spectra, ls, args.blocks)
        r.update({"N": n, "kappa_input": kappa, "snapshots": len(spectra), "wall_s": wall,
                  "ratio": r["kappa"] / kappa, "ratio_err": r["kappa_err"] / kappa})
        results.append(r)
        print(f"[fit] N = {n}, kappa = {kappa:g}: {len(spectra)} snapshots, kappa_eff = {r['kappa']:.2f} +- "
              f"{r['kappa_err']:.2f} (ratio {r['ratio']:.3f} +- {r['ratio_err']:.3f}), sigma_bar = "
              f"{r['sigma_bar']:.1f} +- {r['sigma_bar_err']:.1f}, chi2 = {r['chi2']:.1f} for {r['dof']} dof", flush=True)
        for l, s, e in zip(ls, r["spectrum"], r["spectrum_err"]):
            print(f"       l = {l}: S_l = {s:.3e} +- {e:.1e}, kappa_l = kBT / (S_l (l-1)(l+2)(l(l+1) + sigma_bar)) "
                  f"= {float(theory(l, 1.0, r['sigma_bar'])) / s:.2f}", flush=True)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
