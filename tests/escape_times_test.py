#!/usr/bin/python3
"""Tests of scripts/escape_times.py (ctest escape-times): the censored-exponential rate estimate
against closed forms and against synthetic waiting times of known rate (its 68% interval must
cover the true rate in ~68% of replicas), the escape criterion on constructed shape series, the
transition flow on exact log-linear rates, and the command line on fabricated run directories."""
import contextlib
import io
import json
import math
import os
import random
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "scripts"))
import escape_times as et  # noqa: E402


def close(a, b, rel):
    assert abs(a - b) <= rel * abs(b), (a, b)


def synthetic(rng, n, k, warm, end):
    """Exact exponential escape times seen as a run sees them: in the warm-up (left-censored at
    warm), during the sampled steps (exact), or not before `end` (right-censored)."""
    events, censored, left = [], [], []
    for _ in range(n):
        t = rng.expovariate(k)
        (left if t <= warm else events if t <= end else censored).append(warm if t <= warm else min(t, end))
    return events, censored, left


def test_closed_forms():
    # no escape: k = 0, upper end where -k S = -1/2
    assert et.rate_estimate([], [5e4, 7e4], []) == (0.0, 0.0, 0.5 / 1.2e5)
    # exact events only: k = n / S
    k, lo, hi = et.rate_estimate([1e4, 3e4, 2e4], [], [])
    close(k, 3 / 6e4, 1e-9)
    assert lo < k < hi
    # n escapes in equal warm-ups w: k = inf, lower end where n ln(1 - exp(-k w)) = -1/2
    k, lo, hi = et.rate_estimate([], [], [2e4] * 3)
    assert k == math.inf and hi == math.inf
    close(lo, -math.log(-math.expm1(-0.5 / 3)) / 2e4, 1e-9)
    # one event and one censored: the maximum of ln k - k (t + T)
    k, _, _ = et.rate_estimate([4e4], [6e4], [])
    close(k, 1 / 1e5, 1e-9)


def test_rate_of_synthetic_waiting_times():
    rng = random.Random(2026)
    k_true, warm, end = 1 / 4e4, 5e3, 1e5
    # many trajectories: the estimate within 3 of its own 68% half-widths of the truth
    k, lo, hi = et.rate_estimate(*synthetic(rng, 400, k_true, warm, end))
    assert abs(k - k_true) <= 3 * 0.5 * (hi - lo), (k, lo, hi)
    # few trajectories, many replicas: the interval covers k_true in 68% of them; 300 replicas
    # give a binomial error sqrt(0.68 0.32 / 300) = 0.027, so +-0.09 is 3.3 sigma
    hits = 0
    for _ in range(300):
        _, lo, hi = et.rate_estimate(*synthetic(rng, 12, k_true, warm, end))
        hits += lo <= k_true <= hi
    assert abs(hits / 300 - 0.68) <= 0.09, hits


def series(t_first, end, every, out_intervals):
    """Shape samples every `every` steps from t_first: discocyte except in the given intervals."""
    return [(t, "slipper" if any(a <= t < b for a, b in out_intervals) else "discocyte")
            for t in range(t_first, end + 1, every)]


def test_escape_criterion():
    W, keep, end = 1e4, 0.2, 100000
    # a 3000-step excursion is not an escape; the departure at 60000 for good is
    s = series(20001, end, 50, [(40001, 43001), (60001, 10**9)])
    assert et.escape(s, end, "discocyte", W, keep) == (("event", 60001), 0)
    # leaving at 30000 and coming back for good at 50000: the escape and one return
    s = series(20001, end, 50, [(30001, 50001)])
    assert et.escape(s, end, "discocyte", W, keep) == (("event", 30001), 1)
    # out from the first sample: escaped in the warm-up
    s = series(20001, end, 50, [(0, 10**9)])
    assert et.escape(s, end, "discocyte", W, keep) == (("left", 20001), 0)
    # leaving 5000 steps before the end cannot be judged: censored at T - W
    s = series(20001, end, 50, [(95001, 10**9)])
    assert et.escape(s, end, "discocyte", W, keep) == (("censored", end - W), 0)


def test_transition_flow():
    a, b = -10.0, 0.1
    groups = [{"measured": (v, 0.1), "rate_transit": (math.exp(a + b * v),) * 3} for v in (70.0, 80.0, 90.0)]
    groups = [dict(g, rate_transit=(g["rate_transit"][0], 0.9 * g["rate_transit"][0], 1.1 * g["rate_transit"][0]))
              for g in groups]
    fa, fb, v, e = et.transition_flow(groups, 10)
    close(fa, a, 1e-9)
    close(fb, b, 1e-9)
    close(v, (-math.log(10) - a) / b, 1e-9)
    assert e > 0
    assert et.transition_flow(groups[:1], 10) is None


def fake_run(d, t0, warm, steps, flow, classes, origin=None):
    """A finished stage from step t0; classes(t) at trajectory time t = step - origin (default t0)."""
    origin = t0 if origin is None else origin
    os.makedirs(d)
    with open(os.path.join(d, "scene.toml"), "w") as f:
        f.write(f"[run]\nwarmup = {warm}\nsteps = {steps}\n")
    summary = {"completed": True,
               "flow_drive": {"vm_tau_over_Rcap_input": flow, "transit_steps": 5000.0, "poiseuille_vm": 0.06},
               "capillary": {"vm": {"value": 0.05, "error": 1e-4}, "vm_tau_over_Rcap": {"value": flow * 0.93, "error": 0.1}}}
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f)
    with open(os.path.join(d, "coupled_timeseries.csv"), "w") as f:
        f.write("step,shape_class\n")
        for step in range(t0 + warm + 1, t0 + warm + steps + 1, 50):
            f.write(f"{step},{classes(step - origin)}\n")


def run_cli(args):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = et.main(args)
    return status, out.getvalue(), err.getvalue()


def test_command_line():
    with tempfile.TemporaryDirectory() as tmp:
        a, b, c = (os.path.join(tmp, x) for x in "abc")
        # a trajectory in two stages that leaves at 70000 (in the second), and one that stays
        leaves = lambda t: "discocyte" if t < 70000 else "stomatocyte"
        fake_run(a, 1000, 20000, 40000, 80.0, leaves)
        fake_run(b, 61000, 0, 40000, 80.0, leaves, origin=1000)
        fake_run(c, 1000, 20000, 80000, 80.0, lambda t: "discocyte")
        js = os.path.join(tmp, "e.json")
        png = os.path.join(tmp, "e.png")
        status, out, _ = run_cli([f"{a}+{b}", c, "--json", js, "--plot", png])
        assert status == 0 and os.path.getsize(png) > 0, out
        g = json.load(open(js))["groups"][0]
        assert (g["n"], g["escaped"]) == (2, 1), g
        assert [t["kind"] for t in g["trajectories"]] == ["event", "censored"]
        assert abs(g["trajectories"][0]["time"] - 70001) <= 50
        close(g["rate_step"][0], 1 / (70001 + 90000), 1e-6)
        # a second stage that does not continue the first
        status, _, err = run_cli([f"{a}+{c}"])
        assert status == 2 and "not where" in err, err
        status, _, err = run_cli([c, "--keep", "0.7"])
        assert status == 2 and "--keep" in err and "0.7" in err, err
        status, _, err = run_cli([os.path.join(tmp, "nothing")])
        assert status == 2 and "not a finished coupled run" in err, err


if __name__ == "__main__":
    for name, f in list(globals().items()):
        if name.startswith("test_"):
            f()
    print("escape_times: ok")
