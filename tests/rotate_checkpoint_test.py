#!/usr/bin/python3
"""Test of scripts/rotate_checkpoint.py (tests/CMakeLists.txt: ctest rotate-checkpoint): a short
default scene's end state turned by 90 degrees must have every position turned about the box
centre and every velocity and force turned, the rest unchanged; turned back by 270 it must be the
original to round-off; mpcflow must run from the turned state; bad angles and a non-square box for
a quarter turn are refused without output; the records as read, written back, are the file byte for
byte. Usage: rotate_checkpoint_test.py MPCFLOW_EXE"""
import os
import subprocess
import sys
import tempfile
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "scripts", "rotate_checkpoint.py")
sys.path.insert(0, os.path.join(HERE, "..", "scripts"))
from read_checkpoint import read_checkpoint, write_checkpoint  # noqa: E402
import rotate_checkpoint  # noqa: E402

SHORT = ["--set", "run.sample_every=5", "--set", "run.blocks=2", "--set", "run.warmup=0", "-q"]
TURNED = ("solvent.x", "solvent.v", "membrane.x", "membrane.v", "membrane.f", "membrane.list_x")


def xyz(a):
    n = len(a) // 3
    return a[:n], a[n:2 * n], a[2 * n:]


def main(exe):
    env = dict(os.environ, OMP_NUM_THREADS="2")
    with tempfile.TemporaryDirectory() as tmp:
        start, quarter, back = (os.path.join(tmp, d) for d in ("start", "q", "back"))
        subprocess.run([exe, "run", "--out", start, "--steps", "10", "--set", "membrane.relax_steps=50"] + SHORT,
                       check=True, env=env)
        run = lambda *a: subprocess.run([sys.executable, TOOL, *a], capture_output=True, text=True)  # noqa: E731
        assert run(start, quarter, "--degrees", "90").returncode == 0
        assert run(quarter, back, "--degrees", "270").returncode == 0
        orig, q, b = (read_checkpoint(os.path.join(d, "checkpoint")) for d in (start, quarter, back))
        # the writer: the records as read, written back, are the file byte for byte
        write_checkpoint(os.path.join(tmp, "copy"), orig)
        with open(os.path.join(tmp, "copy"), "rb") as f, open(os.path.join(start, "checkpoint"), "rb") as g:
            assert f.read() == g.read(), "read + write changed the checkpoint"
        assert list(q) == list(orig), "records added, dropped or reordered"
        box = tomllib.loads(orig["mpcflow.scene"])["box"]
        cx, cy = box["lx"] / 2, box["ly"] / 2
        for name in TURNED:
            (x, y, z), (qx, qy, qz) = xyz(orig[name]), xyz(q[name])
            pos = name in rotate_checkpoint.POSITIONS
            ox, oy = (cx, cy) if pos else (0.0, 0.0)
            # a quarter turn anticlockwise: (dx, dy) -> (-dy, dx)
            err = max(max(abs(qx[i] - (ox - (y[i] - oy))), abs(qy[i] - (oy + (x[i] - ox)))) for i in range(len(x)))
            assert err < 1e-12, (name, err)
            assert qz == z, name
            err = max(abs(u - w) for u, w in zip(b[name], orig[name]))
            assert err < 1e-12, ("turned back", name, err)
        assert list(q["membrane.list_valid"]) == [0] * len(orig["membrane.list_valid"])
        for name in orig:
            if name not in TURNED and name != "membrane.list_valid" and name != "membrane.snapshot_x":
                assert q[name] == orig[name], name
        # mpcflow reads the written file (format and checksum) and runs on
        r = subprocess.run([exe, "run", os.path.join(quarter, "scene.toml"), "--from", quarter, "--out",
                            os.path.join(tmp, "go"), "--steps", "5"] + SHORT, env=env, capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + r.stderr
        # refused: not a multiple of 90, an existing checkpoint, a quarter turn of a non-square box
        for args, what in (((start, os.path.join(tmp, "bad"), "--degrees", "45"), "multiple of 90"),
                           ((start, quarter, "--degrees", "180"), "already holds a checkpoint")):
            r = run(*args)
            assert r.returncode != 0 and what in r.stderr, r.stderr
        assert not os.path.exists(os.path.join(tmp, "bad"))
        flat = dict(orig, **{"mpcflow.scene": orig["mpcflow.scene"].replace(f"ly = {box['ly']}", "ly = 20.0")})
        assert flat["mpcflow.scene"] != orig["mpcflow.scene"]
        try:
            rotate_checkpoint.rotate(flat, 90)
            raise AssertionError("a quarter turn of a non-square box was accepted")
        except ValueError as e:
            assert "box.lx = box.ly" in str(e), e
        rotate_checkpoint.rotate(flat, 180)  # a half turn maps any box onto itself
    print("rotate_checkpoint: ok")


if __name__ == "__main__":
    main(sys.argv[1])
