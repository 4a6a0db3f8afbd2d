"""Writes a case's results: <case>.csv, <case>.png (error against wall time, log-log, one
line per method, observed order in the legend) and the REPORT.md section that states the
cheapest setting reaching 1 % and 0.1 % error. Nothing here runs the binary.
"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from study import observed_order  # noqa: E402

FLOOR = 1e-17  # plotted in place of an error of exactly 0 (log axes)
BASE = ["method", "param", "setting", "dt", "shells", "h", "steps", "wall_s", "total_wall_s", "process_s", "error"]


def write_csv(path, points):
    extra = sorted({k for p in points for k in p} - set(BASE))
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(BASE + extra)
        for p in points:
            w.writerow([_fmt(p.get(k, "")) for k in BASE + extra])


def _fmt(v):
    return repr(v) if isinstance(v, float) else v


def order_text(case_method, pts):
    p = observed_order(pts)
    if p is None:
        return "order n/a"
    if case_method.order is None and case_method.max_error is not None and case_method.max_error <= 1e-9:
        return f"exact up to round-off (worst {max(q['error'] for q in pts):.1e})"
    if case_method.order is None:
        return f"slope {p:.2f} in {case_method.param} (no order expected)"
    return f"order {p:.2f} in {'1/N' if case_method.param == 'shells' else case_method.param}"


def plot(path, case, points):
    fig, ax = plt.subplots(figsize=(7, 4.8))
    for m, marker in zip(case.methods, "osd^v<>"):
        pts = [p for p in points if p["method"] == m.label]  # ladder order, coarse to fine
        if not pts:
            continue
        ax.loglog([p["wall_s"] for p in pts], [max(p["error"], FLOOR) for p in pts], marker=marker,
                  label=f"{m.label}: {order_text(m, pts)}")
    for level in (1e-2, 1e-3):
        ax.axhline(level, color="grey", lw=0.6, ls=":")
    ax.set_xlabel("wall time spent stepping, s (summary.json runs[].wall_s)")
    ax.set_ylabel("relative error")
    ax.set_title(case.title, fontsize=9)
    ax.grid(True, which="both", lw=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def cheapest(points, level):
    """Within a method, the first rung of its ladder (each ladder refines, so costs more, from
    rung to rung) whose error is at or below level: noise-free. Across methods, the least
    measured wall time of those."""
    first = {}
    for p in points:  # points are in ladder order
        if p["error"] <= level and p["method"] not in first:
            first[p["method"]] = p
    return min(first.values(), key=lambda p: p["wall_s"]) if first else None


def overall(points, level):
    c = cheapest(points, level)
    return ("none in this ladder" if c is None else
            f"{c['method']}, {c['setting']} (error {c['error']:.2e}, {c['wall_s']:.2g} s)")


def summary(results):
    """REPORT.md's overview table: one row per case (results: list of (case, points))."""
    lines = ["| case | cheapest run reaching 1 % | cheapest run reaching 0.1 % |", "|---|---|---|"]
    for case, points in results:
        if case.one_quantity:
            lines.append(f"| [{case.name}](#{anchor(case.title)}) | {overall(points, 1e-2)} | {overall(points, 1e-3)} |")
        else:
            for m in case.methods:
                pts = [p for p in points if p["method"] == m.label]
                if pts:
                    lines.append(f"| [{case.name}](#{anchor(case.title)}): {m.label} | {overall(pts, 1e-2)} | "
                                 f"{overall(pts, 1e-3)} |")
    return "\n".join(lines) + "\n"


def anchor(title):
    """GitHub's heading anchor."""
    keep = "".join(ch for ch in title.lower() if ch.isalnum() or ch in " -_")
    return keep.replace(" ", "-")


def section(case, points, broken):
    lines = [f"## {case.title}", "", case.about, "", f"![{case.name}]({case.name}.png)", "",
             f"Data: [{case.name}.csv]({case.name}.csv).", "",
             "| method | observed order | expected | 1 % reached by (cheapest) | 0.1 % reached by (cheapest) |",
             "|---|---|---|---|---|"]
    for m in case.methods:
        pts = [p for p in points if p["method"] == m.label]
        if not pts:
            continue
        p = observed_order(pts)
        shown = "n/a" if p is None else f"{p:.2f}"
        if m.order is None and m.max_error is not None and m.max_error <= 1e-9:
            shown = f"none (round-off; slope {shown})"
        if m.order is not None:
            expected = f"[{m.order[0]}, {m.order[1]}]: {m.order_why}"
        else:
            expected = f"every error < {m.max_error:g}: {m.error_why}" if m.max_error else "-"
        if m.finest_error is not None:
            expected += f"; finest error < {m.finest_error:g}: {m.error_why}"
        for key, bound, why in m.also:
            worst = max(abs(q[key]) for q in pts)
            expected += f"; every {key} < {bound:g} ({why}; worst {worst:.1e})"

        def cell(level):
            c = cheapest(pts, level)
            if c is None:
                return "not reached"
            fr = [f"dt = {c[k]:g} x {name}" for k, name in (("dt_over_rayleigh", "Rayleigh time"),
                                                          ("dt_over_thermal", "thermal limit")) if k in c]
            parts = [f"{c['error']:.2e}", f"{c['wall_s']:.2g} s", f"{c['steps']} steps"] + fr
            return f"{c['setting']} ({', '.join(parts)})"

        lines.append(f"| {m.label} | {shown} | {expected} | {cell(1e-2)} | {cell(1e-3)} |")
    lines.append("")
    if case.one_quantity:
        for level, name in ((1e-2, "1 %"), (1e-3, "0.1 %")):
            lines.append(f"- Cheapest run reaching {name}: {overall(points, level)}.")
    else:
        lines.append("- The methods measure different quantities: the cheapest settings are per row above.")
    if broken:
        lines += ["", "**Expectations not met:**", ""] + [f"- {b}" for b in broken]
    lines.append("")
    return "\n".join(lines)
