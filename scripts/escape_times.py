#!/usr/bin/python3
"""Escape times out of a shape, and the flow at which it becomes short: the statistics a
stochastic shape transition needs (bench/RESULTS.md, "The way up, resolved": the RBC's discoid
at vm tau/Rcap ~ 74 leaves after 10^4-10^5 steps in one noise realisation and stays 1.2e5 in
another, so one run per flow cannot place the transition).

  /usr/bin/python3 scripts/escape_times.py runs/up74-seed7-v80+runs/up74-seed7-cont-v80 \\
      runs/up74-seed11-v80 runs/up74-v95 ... [--from-class discocyte] [--window 10000] \\
      [--keep 0.2] [--transits 10] [--plot escape.png] [--json escape.json]

Each argument is one trajectory: a run directory of `mpcflow run --from` (or flow_sweep.py), or
several joined by '+' when a trajectory was continued in stages at the same flow (each stage
must start where the previous one ended). Every trajectory must start in the shape it is to
leave (the start state's class; the samples begin after the stage's warm-up).

Escape (from coupled_timeseries.csv, one shape class per sample): the first sample t that is not
FROM_CLASS and opens a window [t, t + W] whose samples are FROM_CLASS at most a fraction KEEP of
the time; excursions shorter than that (the discoid curling into a cup and back) do not count.
A trajectory whose first sample already qualifies escaped during the warm-up, at an unknown
time in (0, t_first]; one that never qualifies before T_end - W (the last window that can still
be judged) is right-censored there. After an escape, a return to FROM_CLASS for a whole window
is counted (the model below takes the escape as final: a return says it is not).

Rate per flow (trajectories grouped by their input vm tau/Rcap): the waiting times are taken as
exponential with rate k (a memoryless escape over a barrier, as in a Kramers picture), and k is
the maximum of the censored likelihood
    ln L(k) = n ln k - k (sum of escape times + sum of censored times) + sum_l ln(1 - exp(-k w_l))
(w_l the warm-ups of the trajectories that escaped in them), with the 68% interval where
ln L > ln L_max - 1/2 (profile likelihood; for no escape k = 0 and the upper end 0.5 / sum T).
Rates are given per step and per transit Rcap / vm (from the measured vm), and the mean residence
time 1 / k in transits.

Transition flow: ln(k transit) is fitted linearly in the measured vm tau/Rcap over the flows with
a finite, non-zero k (weights from the intervals), and v* is where the mean residence time is
TRANSITS transits; its error by the delta method from the fit's covariance. Exit status: 0, 2 bad
input (named).
"""
import argparse
import csv
import json
import math
import os
import sys
import tomllib


class InputError(Exception):
    pass


def read_stage(d):
    """One run directory: its start step t0, warm-up, steps, input and measured flow, transit
    Rcap / vm in steps and its samples [(step, shape class)]."""
    try:
        with open(os.path.join(d, "summary.json")) as f:
            s = json.load(f)
        with open(os.path.join(d, "scene.toml"), "rb") as f:
            scene = tomllib.load(f)
        with open(os.path.join(d, "coupled_timeseries.csv")) as f:
            rows = [(int(r["step"]), r["shape_class"]) for r in csv.DictReader(f)]
    except (OSError, KeyError, ValueError) as e:
        raise InputError(f"{d}: not a finished coupled run ({e})")
    if not s.get("completed"):
        raise InputError(f"{d}: the run is unfinished")
    if not rows:
        raise InputError(f"{d}: coupled_timeseries.csv has no samples")
    warm, steps = int(scene["run"]["warmup"]), int(scene["run"]["steps"])
    fd, cap = s["flow_drive"], s["capillary"]
    vm = cap["vm"]["value"]
    # the first sample is taken after step warmup + 1 of the stage (src/pipeline/run.cpp)
    return {"dir": d, "t0": rows[0][0] - warm - 1, "warmup": warm, "steps": steps, "flow": float(fd["vm_tau_over_Rcap_input"]),
            "measured": (cap["vm_tau_over_Rcap"]["value"], cap["vm_tau_over_Rcap"]["error"]),
            "transit": fd["transit_steps"] * fd["poiseuille_vm"] / vm, "rows": rows}


def read_trajectory(arg):
    stages = [read_stage(d) for d in arg.split("+")]
    for a, b in zip(stages, stages[1:]):
        if b["flow"] != a["flow"]:
            raise InputError(f"{b['dir']}: flow {b['flow']:g}, the stage before it {a['flow']:g}: one trajectory is one flow")
        if b["t0"] != a["t0"] + a["warmup"] + a["steps"]:
            raise InputError(f"{b['dir']}: starts at step {b['t0']}, not where {a['dir']} ended "
                             f"({a['t0'] + a['warmup'] + a['steps']})")
    t0 = stages[0]["t0"]
    samples = [(step - t0, c) for st in stages for step, c in st["rows"]]
    n = sum(st["warmup"] + st["steps"] for st in stages)
    return {"name": arg, "flow": stages[0]["flow"], "samples": samples, "end": n,
            **weighted_flow(stages, [st["steps"] for st in stages])}


def weighted_flow(parts, weights):
    """The measured flow (value, error of independent parts) and the transit, weighted by steps."""
    w = sum(weights)
    value = sum(p["measured"][0] * x for p, x in zip(parts, weights)) / w
    error = math.sqrt(sum((p["measured"][1] * x) ** 2 for p, x in zip(parts, weights))) / w
    return {"measured": (value, error), "transit": sum(p["transit"] * x for p, x in zip(parts, weights)) / w}


def escape(samples, end, from_class, window, keep):
    """('event', t) | ('left', t_first) | ('censored', T_end - W), and the returns after it."""
    t = [s for s, _ in samples]
    inside = [c == from_class for _, c in samples]
    n = len(t)
    upto, acc = [], 0  # prefix sums of `inside`, then the end index of each sample's window
    for x in inside:
        upto.append(acc)
        acc += x
    upto.append(acc)
    stop, j = [], 0
    for i in range(n):
        while j < n and t[j] <= t[i] + window:
            j += 1
        stop.append(j)

    def fraction(i):  # of the window opened at sample i in the shape; None if it runs past the end
        return None if t[i] + window > end else (upto[stop[i]] - upto[i]) / (stop[i] - i)

    found = next((i for i in range(n) if not inside[i] and fraction(i) is not None and fraction(i) <= keep), None)
    if found is None:
        return ("censored", max(0, end - window)), 0
    returns, out = 0, True
    for i in range(found + 1, n):
        f = fraction(i)
        if f is None:
            break
        if out and inside[i] and f >= 1 - keep:
            returns, out = returns + 1, False
        elif not out and not inside[i] and f <= keep:
            out = True
    return ("left" if found == 0 else "event", t[found]), returns


def log_likelihood(k, events, censored, left):
    """ln L(k) for k > 0."""
    ll = len(events) * math.log(k) - k * (sum(events) + sum(censored))
    for w in left:
        ll += math.log(-math.expm1(-k * w))
    return ll


def rate_estimate(events, censored, left):
    """(k_hat, lo, hi): maximum likelihood and 68% profile interval (k in 1/step); k_hat = inf if
    every trajectory escaped in its warm-up (then hi = inf and lo is the bound)."""
    exposure = sum(events) + sum(censored)
    if not events and not left:
        return 0.0, 0.0, (0.5 / exposure if exposure > 0 else math.inf)
    f = lambda x: log_likelihood(math.exp(x), events, censored, left)
    if exposure == 0:  # only escapes in the warm-up: ln L rises to 0 as k -> inf; the lower end only
        x = bisect(lambda x: f(x) + 0.5, -math.log(max(left)) - 40, -math.log(min(left)) + 40)
        return math.inf, math.exp(x), math.inf
    # the maximum of the concave ln L(e^x): the root of its derivative in x = ln k, which falls
    # monotonically, by bisection (to round-off, where a search on ln L itself stops at sqrt(eps))
    def score(x):
        k = math.exp(x)
        return len(events) - k * exposure + sum(k * w / math.expm1(k * w) for w in left if k * w < 700)

    scale = math.log((len(events) + len(left)) / exposure)
    x_hat = bisect(lambda x: score(x), scale + 40, scale - 40)
    top = f(x_hat)
    lo = bisect(lambda x: f(x) - (top - 0.5), x_hat - 40, x_hat)
    hi = bisect(lambda x: f(x) - (top - 0.5), x_hat + 40, x_hat)
    return math.exp(x_hat), math.exp(lo), math.exp(hi)


def bisect(h, out, inn):
    """Root of h between `out` (h < 0) and `inn` (h >= 0), by bisection."""
    for _ in range(200):
        mid = 0.5 * (out + inn)
        if h(mid) >= 0:
            inn = mid
        else:
            out = mid
    return 0.5 * (out + inn)


def transition_flow(groups, transits):
    """Weighted straight line ln(k transit) = a + b v over the groups with 0 < k < inf; v* where
    1 / (k transit) = transits. Returns (a, b, v*, error) or None."""
    pts = []
    for g in groups:
        k, lo, hi = g["rate_transit"]
        if 0 < k < math.inf and lo > 0 and hi < math.inf:
            pts.append((g["measured"][0], math.log(k), max(1e-3, 0.5 * (math.log(hi) - math.log(lo)))))
    if len(pts) < 2 or len({p[0] for p in pts}) < 2:
        return None
    sw = sum(1 / s**2 for _, _, s in pts)
    sx = sum(v / s**2 for v, _, s in pts)
    sy = sum(y / s**2 for _, y, s in pts)
    sxx = sum(v * v / s**2 for v, _, s in pts)
    sxy = sum(v * y / s**2 for v, y, s in pts)
    det = sw * sxx - sx * sx
    a, b = (sxx * sy - sx * sxy) / det, (sw * sxy - sx * sy) / det
    caa, cbb, cab = sxx / det, sw / det, -sx / det
    if b <= 0:
        return a, b, math.nan, math.nan
    y = -math.log(transits)
    v = (y - a) / b
    # dv/da = -1/b, dv/db = -(y - a)/b^2
    da, db = -1 / b, -(y - a) / b**2
    return a, b, v, math.sqrt(max(0.0, da * da * caa + db * db * cbb + 2 * da * db * cab))


def analyse(trajectories, from_class, window, keep):
    by_flow = {}
    for tr in trajectories:
        (kind, t), ret = escape(tr["samples"], tr["end"], from_class, window, keep)
        tr.update(kind=kind, time=t, returns=ret)
        by_flow.setdefault(tr["flow"], []).append(tr)
    groups = []
    for flow in sorted(by_flow):
        trs = by_flow[flow]
        events = [t["time"] for t in trs if t["kind"] == "event"]
        censored = [t["time"] for t in trs if t["kind"] == "censored"]
        left = [t["time"] for t in trs if t["kind"] == "left"]
        k = rate_estimate(events, censored, left)
        w = [t["end"] for t in trs]
        g = {"flow": flow, **weighted_flow(trs, w)}
        g.update(trajectories=trs, n=len(trs), escaped=len(events) + len(left), in_warmup=len(left),
                 returns=sum(t["returns"] for t in trs), observed_steps=sum(w), rate_step=k,
                 rate_transit=tuple(x * g["transit"] for x in k))
        groups.append(g)
    return groups


def fmt_rate(k):
    v, lo, hi = k
    s = lambda x: "inf" if x == math.inf else f"{x:.3g}"
    return f"{s(v)} [{s(lo)}, {s(hi)}]"


def residence(k):
    v, lo, hi = k
    s = lambda x: "inf" if x == 0 else ("0" if x == math.inf else f"{1 / x:.3g}")
    return f"{s(v)} [{s(hi)}, {s(lo)}]"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("trajectories", nargs="+", metavar="RUN[+RUN...]")
    ap.add_argument("--from-class", default="discocyte", help="the shape left (a shape_class of coupled_timeseries.csv)")
    ap.add_argument("--window", type=float, default=10000, help="W in steps (default 10000, ~2 transits at 74)")
    ap.add_argument("--keep", type=float, default=0.2, help="largest fraction of FROM_CLASS in a window after an escape")
    ap.add_argument("--transits", type=float, default=10, help="mean residence time that defines v* (default 10)")
    ap.add_argument("--plot", metavar="PNG")
    ap.add_argument("--json", metavar="FILE")
    args = ap.parse_args(argv)
    for key, val, ok, allowed in (("--window", args.window, args.window > 0, "> 0"),
                                  ("--keep", args.keep, 0 <= args.keep < 0.5, "in [0, 0.5)"),
                                  ("--transits", args.transits, args.transits > 0, "> 0")):
        if not ok:
            print(f"escape_times: {key} = {val:g} is not allowed: must be {allowed}", file=sys.stderr)
            return 2
    try:
        trs = [read_trajectory(a) for a in args.trajectories]
    except InputError as e:
        print(f"escape_times: {e}", file=sys.stderr)
        return 2
    groups = analyse(trs, args.from_class, args.window, args.keep)
    print(f"escape from '{args.from_class}': window {args.window:g} steps, at most {args.keep:g} of it back in the shape")
    for g in groups:
        for t in g["trajectories"]:
            what = {"event": f"escaped at {t['time']:.0f}", "left": f"escaped in the warm-up (<= {t['time']:.0f})",
                    "censored": f"stayed (judged to {t['time']:.0f})"}[t["kind"]]
            ret = f", {t['returns']} return(s)" if t["returns"] else ""
            print(f"  {t['name']}: vm tau/Rcap {t['measured'][0]:.1f}, {t['end']} steps, {what}{ret}")
    print("\ninput  measured vm tau/Rcap  runs  escaped (in warm-up)  returns  steps     rate per transit [68%]       "
          "residence / transits [68%]")
    for g in groups:
        print(f"{g['flow']:5g}  {g['measured'][0]:7.2f} +- {g['measured'][1]:.2f}      {g['n']:4d}  {g['escaped']:3d} ({g['in_warmup']})"
              f"               {g['returns']:3d}    {g['observed_steps']:8d}  {fmt_rate(g['rate_transit']):27s}  "
              f"{residence(g['rate_transit'])}")
    fit = transition_flow(groups, args.transits)
    if fit is None:
        print(f"\nv*: needs two flows with a finite, non-zero rate")
    else:
        a, b, v, e = fit
        print(f"\nln(k transit) = {a:.3g} + {b:.3g} v; v* (residence {args.transits:g} transits) = {v:.1f} +- {e:.1f}")
    if args.json:
        out = {"from_class": args.from_class, "window": args.window, "keep": args.keep, "transits": args.transits,
               "groups": [{k: g[k] for k in ("flow", "measured", "transit", "n", "escaped", "in_warmup", "returns",
                                             "observed_steps", "rate_step", "rate_transit")} |
                          {"trajectories": [{k: t[k] for k in ("name", "kind", "time", "returns", "end")} for t in g["trajectories"]]}
                          for g in groups],
               "fit": None if fit is None else dict(zip(("a", "b", "v_star", "v_star_error"), fit))}
        with open(args.json + ".tmp", "w") as f:
            json.dump(out, f, indent=1, default=lambda x: None)
        os.replace(args.json + ".tmp", args.json)
    if args.plot:
        plot(groups, fit, args.transits, args.plot)
    return 0


def plot(groups, fit, transits, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(5, 3.6))
    for g in groups:
        k, lo, hi = g["rate_transit"]
        v = g["measured"][0]
        if k == 0:
            ax.errorbar([v], [hi], yerr=[[hi * 0.5], [0]], uplims=True, fmt="v", color="C0")
        elif k == math.inf:
            ax.errorbar([v], [lo], yerr=[[0], [lo]], lolims=True, fmt="^", color="C0")
        else:
            ax.errorbar([v], [k], yerr=[[k - lo], [hi - k]], fmt="o", color="C0", capsize=3)
        ax.annotate(f"{g['escaped']}/{g['n']}", (v, max(lo, 1e-12) if k else hi), textcoords="offset points", xytext=(4, 4), fontsize=7)
    if fit is not None and math.isfinite(fit[2]):
        vs = [g["measured"][0] for g in groups]
        xs = [min(vs), max(vs)]
        ax.plot(xs, [math.exp(fit[0] + fit[1] * x) for x in xs], "--", color="C1", label=f"v* = {fit[2]:.1f} +- {fit[3]:.1f}")
        ax.legend(fontsize=8)
    ax.axhline(1 / transits, color="0.6", lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel("vm tau / Rcap (measured)")
    ax.set_ylabel("escape rate per transit Rcap / vm")
    fig.tight_layout()
    fig.savefig(path + ".tmp.png", dpi=130)
    os.replace(path + ".tmp.png", path)


if __name__ == "__main__":
    sys.exit(main())
