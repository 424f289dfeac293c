#!/usr/bin/python3
"""A sweep of the flow velocity from a finished run's end state: each stage continues the
previous stage's state (`mpcflow run SCENE --from PREV`) at the next vm tau / Rcap, so a sweep
up from a discoid and one down from a parachute trace the two branches of the shape transition
and its hysteresis (Noguchi & Gompper, PNAS 102 (2005) 14159, Fig. 2B: discocytes for
increasing, parachutes for decreasing flow).

  /usr/bin/python3 scripts/flow_sweep.py --start runs/acceptance/rbc52 --flows 80 150 --name up
  /usr/bin/python3 scripts/flow_sweep.py --start runs/acceptance/rbc218 --flows 80 48 --name down
  /usr/bin/python3 scripts/flow_sweep.py --start ... --flows ... --name up --check-only  # the table

Stage k goes to OUT/NAME-vFLOW (the flow as given); rerunning the script resumes an unfinished
stage and skips a finished one, so Ctrl-C is safe. Each stage runs --warmup steps (the transient
into the new flow, not sampled) and --steps sampled steps. The table gives per stage the
measured vm tau / Rcap, the shape classes over the samples, lmax / (2 rmax), ldmp / lmax, the
azimuthal spread, HT/HD, dP_ves / vm (block-averaged errors from summary.json) and the leaks.
Exit status: 0 done, 2 a stage is missing or unfinished (--check-only), 3 a run failed.
"""
import argparse
import os
import sys

import capillary_acceptance as acc  # run_in_turn (progress relay, resume), observables, fmt

ROOT = acc.ROOT


def stages(args):
    prev, out = os.path.abspath(args.start), []
    for v in args.flows:
        d = os.path.join(args.out, f"{args.name}-v{v:g}")
        out.append({"name": f"{args.name}-v{v:g}", "dir": d, "from": prev, "path": os.path.join(prev, "scene.toml"),
                    "sets": [f"solvent.vm_tau_over_rcap={v:g}", f"run.warmup={args.warmup}", f"run.steps={args.steps}",
                             f"run.name={args.name}-v{v:g}"] + args.set})
        prev = d
    return out


def table(runs):
    print("\nstage              vm tau/Rcap       lmax/(2rmax)     ldmp/lmax        spread           HT/HD"
          "            dP/vm          leaks, classes")
    missing = 0
    for r in runs:
        try:
            o = acc.observables(r)
        except acc.MissingKey as e:
            print(f"{r['name']:18s} {e}")
            missing += 1
            continue
        classes = ", ".join(f"{k} {v:.2f}" for k, v in sorted(o["fractions"].items(), key=lambda kv: -kv[1]))
        print(f"{r['name']:18s} {acc.fmt(o['vm_tau_over_Rcap']):17s} {acc.fmt(o['aspect']):16s} {acc.fmt(o['dimple']):16s} "
              f"{acc.fmt(o['spread']):16s} {acc.fmt(o['HT_over_HD']):16s} {acc.fmt(o['dP_over_vm']):14s} "
              f"{o['leak_count']:.0f}/{o['leak_bounces']:.3g}, {classes}")
    return 2 if missing else 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", default=os.path.join(ROOT, "build", "mpcflow"))
    ap.add_argument("--start", required=True, metavar="DIR", help="a finished run (its checkpoint and scene.toml)")
    ap.add_argument("--flows", required=True, nargs="+", type=float, metavar="VM_TAU_OVER_RCAP",
                    help="the stages' mean velocities (solvent.vm_tau_over_rcap), in order")
    ap.add_argument("--name", required=True, help="the sweep's name: stages go to OUT/NAME-vFLOW")
    ap.add_argument("--out", default=os.path.join(ROOT, "runs", "sweeps"))
    ap.add_argument("--warmup", type=int, default=20000, help="steps into each new flow before sampling")
    ap.add_argument("--steps", type=int, default=100000, help="sampled steps per stage")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="another scene key for every stage")
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--progress-every", type=float, default=30.0, metavar="SECONDS")
    ap.add_argument("--check-only", action="store_true")
    args = ap.parse_args()
    if not os.access(args.exe, os.X_OK):
        sys.exit(f"flow_sweep: no mpcflow at {args.exe} (build it: bash scripts/build.sh, or --exe)")
    if not os.path.exists(os.path.join(args.start, "checkpoint")) or not os.path.exists(os.path.join(args.start, "scene.toml")):
        sys.exit(f"flow_sweep: --start {args.start} is not a finished run (needs its checkpoint and scene.toml)")
    runs = stages(args)
    if not args.check_only:
        os.makedirs(args.out, exist_ok=True)
        st = acc.run_in_turn(args.exe, runs, args.threads, args.progress_every, lambda k, r: print(
            f"[{args.name}] stage {k + 1} of {len(runs)}: vm tau/Rcap {args.flows[k]:g} from {r['from']}", flush=True))
        if st:
            return st
    return table(runs)


if __name__ == "__main__":
    sys.exit(main())
