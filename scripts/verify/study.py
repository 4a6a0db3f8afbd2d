"""What a verification case is, how its ladder runs, and how its results are judged.

A Case has Methods; a Method is one line of the error-against-wall-time plot: a ladder of
settings, a function that runs one setting through the binary and returns its error, and
what theory expects (the observed order of convergence within [lo, hi], and/or every error
or the finest error below a bound). run_case() runs every rung (each a real run of the
binary) and judge() returns the list of broken expectations, each as a sentence.
"""
import math
import os
from dataclasses import dataclass, field
from typing import Callable, List, Optional, Tuple


@dataclass
class Method:
    label: str                      # legend text, e.g. "implicit, N shells (dFo = 1e-5)"
    param: str                      # the resolution parameter: "dt", "shells", ...
    full: list                      # ladder of settings for the full study
    quick: list                     # reduced ladder for --quick (CI)
    run: Callable                   # run(setting, folder) -> dict(error=..., h=..., setting=..., ...)
    order: Optional[Tuple[float, float]] = None   # expected observed order (lo, hi) in h
    order_why: str = ""
    max_error: Optional[float] = None             # every rung below this
    finest_error: Optional[float] = None          # the finest rung below this
    error_why: str = ""
    also: list = field(default_factory=list)      # [(column, bound, why)]: every rung's column below bound


@dataclass
class Case:
    name: str
    title: str
    about: str                      # markdown: setup, reference answer, error measure
    methods: List[Method] = field(default_factory=list)
    one_quantity: bool = True       # all methods measure the same answer (so one cheapest run)


def observed_order(points):
    """Least-squares slope of log(error) against log(h) over the rungs (h falls with cost);
    None when fewer than two rungs have a positive error."""
    pts = [(p["h"], p["error"]) for p in points if p["error"] > 0 and p["h"] > 0]
    if len(pts) < 2:
        return None
    xs = [math.log(h) for h, _ in pts]
    ys = [math.log(e) for _, e in pts]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx == 0:
        return None
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx


def run_case(case, quick, out, log=print):
    """Runs every rung of every method; returns a list of point dicts (one per run)."""
    points = []
    for mi, m in enumerate(case.methods):
        for si, setting in enumerate(m.quick if quick else m.full):
            folder = os.path.join(out, "runs", case.name, f"m{mi}_{si}")
            p = m.run(setting, folder)
            p["method"] = m.label
            p["param"] = m.param
            points.append(p)
            log(f"  {case.name} | {m.label} | {p['setting']}: error {p['error']:.3e}, wall {p['wall_s']:.2g} s, {p['steps']} steps")
    return points


def count_checks(case):
    return sum((m.order is not None) + (m.max_error is not None) + (m.finest_error is not None) + len(m.also)
               for m in case.methods)


def judge(case, points):
    """Broken expectations of one case, as sentences (empty when all hold)."""
    broken = []
    for m in case.methods:
        pts = [p for p in points if p["method"] == m.label]
        if not pts:
            continue
        if m.order is not None:
            p = observed_order(pts)
            lo, hi = m.order
            if p is None or not (lo <= p <= hi):
                shown = "none" if p is None else f"{p:.2f}"
                broken.append(f"{case.name} / {m.label}: observed order {shown}, expected [{lo}, {hi}] ({m.order_why})")
        if m.max_error is not None:
            worst = max(pts, key=lambda q: q["error"])
            if not worst["error"] < m.max_error:
                broken.append(f"{case.name} / {m.label}: error {worst['error']:.3e} at {worst['setting']}, "
                              f"expected below {m.max_error:g} ({m.error_why})")
        for key, bound, why in m.also:
            worst = max(pts, key=lambda q: abs(q[key]))
            if not abs(worst[key]) < bound:
                broken.append(f"{case.name} / {m.label}: {key} {worst[key]:.3e} at {worst['setting']}, "
                              f"expected below {bound:g} ({why})")
        if m.finest_error is not None:
            finest = min(pts, key=lambda q: q["h"])
            if not finest["error"] < m.finest_error:
                broken.append(f"{case.name} / {m.label}: finest error {finest['error']:.3e} at {finest['setting']}, "
                              f"expected below {m.finest_error:g} ({m.error_why})")
    return broken
