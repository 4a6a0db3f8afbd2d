#!/usr/bin/python3
"""Plot the books of any meltdem run from its log, one panel per group the log holds.

    meltdem-plot-scene OUT [-o scene.png] [--heat-id ID] [--title T]

OUT is the run's --out folder (thermo.csv and its continuations) or one CSV. Panels, each
drawn when its columns are in the log: the particle count; the masses (charged by the
insertions, molten, frozen on, deleted remnants, and what is left in the pieces); the bath
(its liquid inventory and level); the particle temperatures; the heat the particles took
(convection, conduction from walls, radiation received, the gas, all sources); the book
errors; the mechanics (ke, mech_energy) when the log has no heat columns. ID is the id of
enable_heat_transfer, found from the columns when not given. Prints the final figures of
each panel. Needs python3-matplotlib (Debian).
"""
import argparse
import math
import os
import sys

sys.path.insert(1, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "share", "meltdem", "python"))
from thermo_csv import read_log  # noqa: E402

HEAT_MEMBERS = ("energy_error", "thermal_energy", "mean_temperature", "max_temperature", "heat_in")


def heat_id(log):
    for c in log.columns:
        if c.startswith("id_") and "." in c and c.rsplit(".", 1)[1] in HEAT_MEMBERS:
            return c[3:].rsplit(".", 1)[0]
    return None


def last(values):
    return next((v for v in reversed(values) if not math.isnan(v)), math.nan)


def panels(log, h):
    """(ylabel, [(label, values)], log_y) of each group the log holds."""
    out = []
    col = lambda name: log.data[name]  # noqa: E731
    n = log.rows
    if log.has("particles"):
        out.append(("particles", [("particles", col("particles"))], False))
    charged_cols = [c for c in log.columns if c.startswith("id_") and c.endswith(".inserted_mass")]
    charged = [sum(log.data[c][i] for c in charged_cols) for i in range(n)] if charged_cols else None
    m = {k: col(h + k) for k in ("molten_mass", "solidified_mass", "removed_mass") if h and log.has(h + k)}
    lines = [("charged", charged)] if charged else []
    lines += [(label, m[k]) for k, label in (("molten_mass", "molten"), ("solidified_mass", "frozen on"),
                                             ("removed_mass", "deleted remnants")) if k in m]
    if charged and "molten_mass" in m:
        # What is left in the pieces: charged, plus the shells frozen on, minus what melted and the remnants.
        zero = [0.0] * n
        pieces = [c + s - mo - d for c, s, mo, d in zip(charged, m.get("solidified_mass", zero), m["molten_mass"],
                                                          m.get("removed_mass", zero))]
        lines.append(("in the pieces", pieces))
    if lines:
        out.append(("mass (kg)", lines, False))
    lines = []
    if h and log.has(h + "liquid_mass"):
        liquid = col(h + "liquid_mass")
        start = next((v for v in liquid if not math.isnan(v)), 0.0)
        lines.append((f"liquid - start ({start:.4g} kg)", [v - start for v in liquid]))
    if lines:
        out.append(("bath inventory (kg)", lines, False))
    if log.has("liquid_level"):
        out.append(("liquid level (m)", [("level", col("liquid_level"))], False))
    lines = [(k.split("_")[0], col(h + k)) for k in ("min_temperature", "mean_temperature", "max_temperature")
             if h and log.has(h + k)]
    if lines:
        out.append(("particle temperature (K)", lines, False))
    lines = [(label, [sign * v for v in col(h + k)]) for k, label, sign in (
        ("convected", "convection from the liquid", 1), ("wall_heat", "conduction from walls", 1),
        ("radiated", "radiation received", -1), ("gas_heat", "convection from the gas", 1),
        ("heat_in", "all sources (heat_in)", 1)) if h and log.has(h + k)]
    if lines:
        out.append(("heat into the particles (J)", lines, False))
    lines = [(f"|{k.replace('_', ' ')}|", [abs(v) if v != 0 else math.nan for v in col(h + k)])
             for k in ("mass_error", "energy_error") if h and log.has(h + k)]
    if lines:
        out.append(("book errors", lines, True))
    if not h:
        lines = [(k, col(k)) for k in ("ke", "mech_energy") if log.has(k)]
        if lines:
            out.append(("energy (J)", lines, False))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log", help="the --out folder or a thermo CSV")
    ap.add_argument("-o", "--output", default="scene.png")
    ap.add_argument("--heat-id", default=None, help="the id of enable_heat_transfer (default: from the columns)")
    ap.add_argument("--title", default=None)
    a = ap.parse_args()
    log = read_log(a.log)
    if log.rows == 0:
        sys.exit(f"{a.log}: no rows")
    if "time" not in log.data:
        sys.exit(f"{a.log}: no time column; columns are {', '.join(log.columns)}")
    hid = a.heat_id or heat_id(log)
    h = f"id_{hid}." if hid else ""
    groups = panels(log, h)
    if not groups:
        sys.exit(f"{a.log}: none of the columns this plot draws; columns are {', '.join(log.columns)}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = log.data["time"]
    fig, axes = plt.subplots(len(groups), 1, sharex=True, figsize=(7.5, 2.4 * len(groups) + 0.6), squeeze=False)
    for ax, (ylabel, lines, log_y) in zip(axes[:, 0], groups):
        for label, values in lines:
            (ax.semilogy if log_y else ax.plot)(t, values, lw=1.4, label=label)
        ax.set_ylabel(ylabel)
        ax.grid(alpha=0.3)
        if len(lines) > 1:
            ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("time (s)")
    axes[0, 0].set_title(a.title if a.title is not None else f"meltdem: {a.log}")
    fig.tight_layout()
    fig.savefig(a.output, dpi=110)
    print(f"{a.output}: {len(groups)} panel(s), {log.rows} rows to t = {last(t):g} s")
    for ylabel, lines, _ in groups:
        print(f"  {ylabel}: " + ", ".join(f"{label} {last(values):.6g}" for label, values in lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
