#!/usr/bin/env python3
"""Turns a finished run's state about the capillary axis by a multiple of 90 degrees, as the start
of new runs (`mpcflow run SCENE --from OUT`, or `flow_sweep.py --start OUT`).

    scripts/rotate_checkpoint.py runs/p0 runs/p0-180 --degrees 180

A symmetry test: if the physics is axisymmetric, what a run does from the turned state is what it
does from the original turned by the same angle; a direction that stays put in the lab (the tilt
of a bell, a drift off the axis) is a bias of the code. Multiples of 90 degrees about the box
centre map the square box and its collision grid onto themselves, so they change nothing but the
orientation (90 and 270 need box.lx = box.ly). Every particle's and vertex's position, velocity and
force turns (solvent.x, solvent.v, membrane.x, membrane.v, membrane.f, the neighbour list's build
positions and pending snapshots); the excluded-volume list is marked stale, so the run rebuilds it;
the topology, the labels and the run's accumulated averages (radial and in the cell's frame,
unchanged by the turn) are copied. OUT gets the turned checkpoint and the scene.toml of IN.
"""
import argparse
import array
import os
import shutil
import sys
import tomllib

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from read_checkpoint import read_checkpoint, write_checkpoint  # noqa: E402

VEC3 = ("solvent.x", "solvent.v", "membrane.x", "membrane.v", "membrane.f", "membrane.list_x")  # all x, all y, all z
POINTS = ("membrane.snapshot_x",)  # x, y, z per point
POSITIONS = ("solvent.x", "membrane.x", "membrane.list_x", "membrane.snapshot_x")


def turn(x, y, quarter, cx, cy, position):
    """(x, y) turned by quarter x 90 degrees about (cx, cy); vectors (position False) about 0."""
    dx, dy = (x - cx, y - cy) if position else (x, y)
    dx, dy = [(dx, dy), (-dy, dx), (-dx, -dy), (dy, -dx)][quarter]
    return (cx + dx, cy + dy) if position else (dx, dy)


def rotate(records, degrees):
    if degrees % 90:
        raise ValueError(f"--degrees {degrees}: a multiple of 90 is allowed (the symmetries of the square box)")
    box = tomllib.loads(records["mpcflow.scene"])["box"]
    lx, ly, quarter = float(box["lx"]), float(box["ly"]), (degrees // 90) % 4
    if quarter % 2 and lx != ly:
        raise ValueError(f"--degrees {degrees}: a quarter turn needs box.lx = box.ly (here {lx} and {ly})")
    out = dict(records)
    for name in VEC3 + POINTS:
        if name not in records:
            continue
        a = records[name]
        n = len(a) // 3
        if name in VEC3:
            ix, iy = range(0, n), range(n, 2 * n)
        else:
            ix, iy = range(0, 3 * n, 3), range(1, 3 * n, 3)
        b = array.array(a.typecode, a)
        for i, j in zip(ix, iy):
            b[i], b[j] = turn(a[i], a[j], quarter, lx / 2, ly / 2, name in POSITIONS)
        out[name] = b
    if "membrane.list_valid" in records:
        out["membrane.list_valid"] = array.array(records["membrane.list_valid"].typecode, [0] * len(records["membrane.list_valid"]))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run", help="a finished run (its checkpoint and scene.toml)")
    ap.add_argument("out", help="the new start directory (created; must not hold a checkpoint)")
    ap.add_argument("--degrees", type=int, required=True, help="anticlockwise seen from +z: 90, 180 or 270")
    args = ap.parse_args()
    src = os.path.join(args.run, "checkpoint")
    if not os.path.exists(src) or not os.path.exists(os.path.join(args.run, "scene.toml")):
        sys.exit(f"rotate_checkpoint: {args.run} is not a finished run (needs its checkpoint and scene.toml)")
    if os.path.exists(os.path.join(args.out, "checkpoint")):
        sys.exit(f"rotate_checkpoint: {args.out} already holds a checkpoint; give a new directory")
    try:
        turned = rotate(read_checkpoint(src), args.degrees)
    except ValueError as e:
        sys.exit(f"rotate_checkpoint: {e}")
    os.makedirs(args.out, exist_ok=True)
    shutil.copy(os.path.join(args.run, "scene.toml"), os.path.join(args.out, "scene.toml"))
    write_checkpoint(os.path.join(args.out, "checkpoint"), turned)
    print(f"{args.out}: {args.run} turned by {args.degrees} degrees about the capillary axis")


if __name__ == "__main__":
    main()
