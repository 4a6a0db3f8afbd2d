"""Reads a meltdem log into columns of floats, for the plot helpers (plain Python, no numpy).

    from thermo_csv import read_log
    log = read_log("out")            # or "out/thermo.csv"
    log.columns, log.data["time"], log.units["time"]

A folder reads thermo.csv and then its continuations thermo_STEP.csv (a later status_style)
in step order; a file reads that file only. Comment lines (`# resumed from ...`) are
skipped, an empty field (a value that does not exist, such as the mean temperature of no
particles) is NaN, a column a file lacks is NaN in its rows. Units and meanings come from
the sidecar of each CSV (thermo.csv -> thermo.units: column,unit,meaning), when present.
"""
import csv
import glob
import math
import os
import re


class Log:
    def __init__(self):
        self.columns = []  # in the order they first appear
        self.data = {}  # name -> list of floats, one per row
        self.units = {}  # name -> unit ("" when unknown)
        self.meanings = {}
        self.rows = 0

    def has(self, name):
        return name in self.data and any(not math.isnan(v) for v in self.data[name])

    def label(self, name):
        unit = self.units.get(name, "")
        return f"{name} ({unit})" if unit and unit != "1" else name


def log_files(path):
    """The CSVs a path names: a folder's thermo.csv then thermo_STEP.csv by STEP, or a file."""
    if not os.path.isdir(path):
        return [path]
    steps = []
    for p in glob.glob(os.path.join(path, "thermo_*.csv")):
        m = re.fullmatch(r"thermo_(\d+)\.csv", os.path.basename(p))
        if m:
            steps.append((int(m.group(1)), p))
    first = os.path.join(path, "thermo.csv")
    files = ([first] if os.path.exists(first) else []) + [p for _, p in sorted(steps)]
    if not files:
        raise SystemExit(f"{path}: no thermo.csv in this folder")
    return files


def units_file(csv_path):
    return csv_path[:-4] + ".units" if csv_path.endswith(".csv") else csv_path + ".units"


def read_log(path):
    log = Log()
    for name in log_files(path):
        with open(name, newline="") as f:
            lines = [(n, line) for n, line in enumerate(f, 1) if not line.startswith("#")]
        if not lines:
            continue
        header = next(csv.reader([lines[0][1]]))
        for col in header:
            if col not in log.data:
                log.columns.append(col)
                log.data[col] = [math.nan] * log.rows
        for n, line in lines[1:]:
            cells = next(csv.reader([line]), [])
            if not cells:
                continue
            if len(cells) != len(header):
                raise SystemExit(f"{name}:{n}: {len(cells)} fields, the header has {len(header)}")
            seen = set()
            for col, cell in zip(header, cells):
                if col in seen:  # a column listed twice in status_style: the first one
                    continue
                seen.add(col)
                try:
                    log.data[col].append(float(cell) if cell.strip() != "" else math.nan)
                except ValueError:
                    raise SystemExit(f"{name}:{n}: column {col}: '{cell}' is not a number") from None
            for col in log.columns:
                if col not in header:
                    log.data[col].append(math.nan)
            log.rows += 1
        sidecar = units_file(name)
        if os.path.exists(sidecar):
            with open(sidecar, newline="") as f:
                for r in csv.DictReader(f):
                    log.units.setdefault(r["column"], r["unit"])
                    log.meanings.setdefault(r["column"], r["meaning"])
    return log
