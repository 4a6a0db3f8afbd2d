#!/usr/bin/python3
"""Plot columns of a meltdem log against time into a PNG.

    meltdem-plot-thermo OUT [COLUMN ...] [-o plot.png] [--x time] [--title T] [--list]

OUT is the run's --out folder (thermo.csv and its continuations thermo_STEP.csv) or one
CSV. COLUMN may be a comma-separated list (time,ke,id_heat.molten_mass); without one every
column but the x axis, step, wall_s and steps_per_s is plotted. Each column gets its own
panel sharing the x axis, labelled with its unit from the sidecar thermo.units. Empty fields
(a value that does not exist yet, such as the temperature of a deck that starts empty) are
gaps. --list prints the columns with their units and meanings. Needs python3-matplotlib.
"""
import argparse
import os
import sys

sys.path.insert(1, os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", "share", "meltdem", "python"))
from thermo_csv import read_log  # noqa: E402

SKIPPED_BY_DEFAULT = ("step", "wall_s", "steps_per_s")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("log", help="the --out folder or a thermo CSV")
    ap.add_argument("columns", nargs="*", help="columns to plot, also comma-separated")
    ap.add_argument("-o", "--output", default="thermo.png")
    ap.add_argument("--x", default="time", help="the column of the x axis (default time)")
    ap.add_argument("--title", default="")
    ap.add_argument("--list", action="store_true", help="print the columns and exit")
    a = ap.parse_args()
    log = read_log(a.log)
    if a.list:
        for c in log.columns:
            print(f"{c}\t{log.units.get(c, '')}\t{log.meanings.get(c, '')}")
        return 0
    if log.rows == 0:
        sys.exit(f"{a.log}: no rows")
    wanted = [c for arg in a.columns for c in arg.split(",") if c]
    if not wanted:
        wanted = [c for c in log.columns if c != a.x and c not in SKIPPED_BY_DEFAULT]
    missing = [c for c in wanted + [a.x] if c not in log.data]
    if missing:
        sys.exit(f"{a.log}: no column {', '.join(missing)}; columns are {', '.join(log.columns)}")
    if not wanted:
        sys.exit(f"{a.log}: nothing to plot besides {a.x}; columns are {', '.join(log.columns)}")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = log.data[a.x]
    fig, axes = plt.subplots(len(wanted), 1, sharex=True, figsize=(7, 2.4 * len(wanted)), squeeze=False)
    for ax, col in zip(axes[:, 0], wanted):
        ax.plot(x, log.data[col], lw=1.5)
        ax.set_ylabel(log.label(col))
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel(log.label(a.x))
    if a.title:
        axes[0, 0].set_title(a.title)
    fig.tight_layout()
    fig.savefig(a.output, dpi=120)
    print(f"wrote {a.output}: {len(wanted)} panel(s), {log.rows} rows")
    return 0


if __name__ == "__main__":
    sys.exit(main())
