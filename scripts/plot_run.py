#!/usr/bin/python3
"""Plots a run directory: DIR/profile.png (velocity profile with error bars against the SRD-theory
Poiseuille profile, and the density profile) and DIR/timeseries.png (temperature and mean velocity).

    scripts/plot_run.py runs/default
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def main(run_dir):
    summary = json.load(open(os.path.join(run_dir, "summary.json")))
    ts = read_csv(os.path.join(run_dir, "timeseries.csv"))
    fig, ax = plt.subplots(2, 1, figsize=(6, 5), sharex=True)
    ax[0].plot(ts["time"], ts["temperature"], lw=0.8)
    ax[0].axhline(summary["temperature"]["target"], color="k", ls=":", lw=0.8)
    ax[0].set_ylabel("kinetic temperature")
    ax[1].plot(ts["time"], ts["mean_vz"], lw=0.8)
    ax[1].set_ylabel("mean $v_z$")
    ax[1].set_xlabel("time")
    fig.suptitle(summary["scene"])
    fig.tight_layout()
    fig.savefig(os.path.join(run_dir, "timeseries.png"), dpi=120)

    path = os.path.join(run_dir, "profile.csv")
    if os.path.exists(path):
        p = read_csv(path)
        q = "r" if "r" in p else "y"
        fig, ax = plt.subplots(2, 1, figsize=(6, 6), sharex=True)
        ax[0].errorbar(p[q], p["vz"], yerr=p["vz_error"], fmt="o", ms=3, label="simulation")
        ax[0].plot(p[q], p["vz_theory"], "k-", lw=1, label="Poiseuille, SRD theory $\\eta$")
        eta = summary["viscosity"]
        if q == "r" and "fit_q_max" in eta:  # the wall layer the viscosity fit leaves out
            for a in ax:
                a.axvspan(eta["fit_q_max"], max(p[q]) + (p[q][1] - p[q][0]) / 2, color="0.85", zorder=0,
                          label="wall layer, not fitted" if a is ax[0] else None)
        ax[0].set_title(f"$\\eta$ = {eta['value']:.3f} $\\pm$ {eta['error']:.3f} (theory {eta['theory']:.3f}), "
                        f"slip {summary['slip_fraction']:.1%}", fontsize=10)
        ax[0].set_ylabel("$v_z$")
        ax[0].legend()
        ax[1].plot(p[q], p["density"], "o-", ms=3)
        ax[1].set_ylabel("number density")
        ax[1].set_xlabel(q)
        fig.tight_layout()
        fig.savefig(os.path.join(run_dir, "profile.png"), dpi=120)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    sys.exit(main(sys.argv[1]))
