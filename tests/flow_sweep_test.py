#!/usr/bin/python3
"""Smoke test of scripts/flow_sweep.py (tests/CMakeLists.txt: ctest flow-sweep): a short default
scene, then a two-stage sweep from its end state; each stage must start from the previous one's
checkpoint at its own flow, a rerun must skip the finished stages, and the table must list both.
Usage: flow_sweep_test.py MPCFLOW_EXE"""
import json
import math
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SWEEP = os.path.join(HERE, "..", "scripts", "flow_sweep.py")
sys.path.insert(0, os.path.join(HERE, "..", "scripts"))
import flow_sweep  # noqa: E402  (mean_sem)
SHORT = ["--set", "run.sample_every=5", "--set", "run.blocks=2"]


def main(exe):
    with tempfile.TemporaryDirectory() as tmp:
        start = os.path.join(tmp, "start")
        subprocess.run([exe, "run", "--out", start, "--steps", "10", "--set", "run.warmup=0", "--set",
                        "membrane.relax_steps=50", "-q"] + SHORT, check=True, env=dict(os.environ, OMP_NUM_THREADS="2"))
        cmd = [sys.executable, SWEEP, "--exe", exe, "--start", start, "--flows", "100", "60", "--name", "s", "--out", tmp,
               "--warmup", "5", "--steps", "10", "--threads", "2", "--progress-every", "0"] + SHORT
        first = subprocess.run(cmd, capture_output=True, text=True)
        assert first.returncode == 0, first.stdout + first.stderr
        for v, prev in (("100", start), ("60", os.path.join(tmp, "s-v100"))):
            with open(os.path.join(tmp, f"s-v{v}", "summary.json")) as f:
                s = json.load(f)
            assert s["completed"], v
            assert s["flow_drive"]["vm_tau_over_Rcap_input"] == float(v), s["flow_drive"]
            assert f"vm tau/Rcap {v} from {os.path.abspath(prev)}" in first.stdout, first.stdout
        rows = [line for line in first.stdout.splitlines() if line.startswith("s-v")]
        assert len(rows) == 2 and all("+-" in r for r in rows), first.stdout
        again = subprocess.run(cmd, capture_output=True, text=True)
        assert again.returncode == 0 and again.stdout.count("complete in") == 2, again.stdout
        # one sweep per seed from the same start, two at once
        seeds = [sys.executable, SWEEP, "--exe", exe, "--start", start, "--flows", "100", "--name", "m", "--out", tmp,
                 "--warmup", "5", "--steps", "10", "--threads", "1", "--progress-every", "0", "--seeds", "3", "4",
                 "--jobs", "2"] + SHORT
        both = subprocess.run(seeds, capture_output=True, text=True)
        assert both.returncode == 0, both.stdout + both.stderr
        series = []
        for seed in (3, 4):
            d = os.path.join(tmp, f"m-s{seed}-v100")
            with open(os.path.join(d, "scene.toml")) as f:
                assert f"seed = {seed}\n" in f.read()
            assert f"vm tau/Rcap 100 from {os.path.abspath(start)}" in both.stdout, both.stdout
            with open(os.path.join(d, "coupled_timeseries.csv")) as f:
                series.append(f.read())
        assert series[0] != series[1], "two seeds gave the same trajectory"
        assert sum(line.startswith("m-s") for line in both.stdout.splitlines()) == 2, both.stdout
        # the ensemble line: the mean of the two seeds' measured vm tau / Rcap and its standard
        # error |a - b| / 2 (two values: s = |a - b| / sqrt 2, s / sqrt 2)
        vm = []
        for seed in (3, 4):
            with open(os.path.join(tmp, f"m-s{seed}-v100", "summary.json")) as f:
                vm.append(json.load(f)["capillary"]["vm_tau_over_Rcap"]["value"])
        line = [x for x in both.stdout.splitlines() if x.startswith("vm tau/Rcap 100, 2 seeds:")]
        assert len(line) == 1, both.stdout
        assert f"vm tau/Rcap {(vm[0] + vm[1]) / 2:.3g} +- {abs(vm[0] - vm[1]) / 2:.2g}" in line[0], (vm, line[0])
        bad = subprocess.run(seeds + ["--set", "run.seed=9"], capture_output=True, text=True)
        assert bad.returncode != 0 and "--seeds" in bad.stderr, bad.stderr
    m, e = flow_sweep.mean_sem([1.0, 2.0, 6.0])  # mean 3, s^2 = (4 + 1 + 9) / 2 = 7
    assert abs(m - 3.0) < 1e-12 and abs(e - math.sqrt(7.0 / 3.0)) < 1e-12, (m, e)
    print("flow_sweep: ok")


if __name__ == "__main__":
    main(sys.argv[1])
