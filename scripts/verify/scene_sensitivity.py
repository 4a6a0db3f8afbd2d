#!/usr/bin/python3
"""Sensitivity of the steel-scrap scene's total melting time to the shell count and the time step.

    scripts/verify/scene_sensitivity.py [--binary build/release/meltdem] [--scale 0.1]
        [--shells 3 5 10 20] [--dt 6e-5] [--dts 3e-5 6e-5] [--out verification/scene_sensitivity.csv]

Runs inputs/scrap_charge.in at --var scale (one rank, log every 0.05 s) for each shell count
at the deck's step (--dt, 6e-5 s) and for each time step of --dts at 5 shells, and reads from each thermo.csv the time
the last piece is gone and the time half the final molten mass has melted (t50). The finest
run (most shells, smallest dt) is the reference of the differences; every row also gives the
run's wall time, so error stands against cost as in the rest of verification/REPORT.md.
The scene has no closed form: these are convergence figures, not errors against an answer.
"""
import argparse
import csv
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run(binary, scale, shells, dt, out):
    cmd = [binary, "run", os.path.join(ROOT, "inputs", "scrap_charge.in"), "--out", out, "--quiet",
           "--var", f"scale={scale}", "--var", f"shells={shells}", "--var", f"dt={dt}", "--var", "log_dt=0.05"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "thermo.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out, "summary.json")) as f:
        wall = json.load(f)["wall_s"]
    t = [float(r["time"]) for r in rows]
    n = [int(float(r["particles"])) for r in rows]
    molten = [float(r["id_heat.molten_mass"]) for r in rows]
    charged_at = next(i for i in range(len(t)) if n[i] > 0)
    last = max(i for i in range(len(t)) if n[i] > 0)
    gone = t[last + 1] if last + 1 < len(t) else float("nan")
    t50 = next(t[i] for i in range(charged_at, len(t)) if molten[i] >= 0.5 * molten[-1])
    return {"shells": shells, "dt": dt, "t_gone": gone, "t50": t50, "molten_kg": molten[-1], "wall_s": wall}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", default=os.path.join(ROOT, "build", "release", "meltdem"))
    ap.add_argument("--scale", type=float, default=0.1)
    ap.add_argument("--shells", type=int, nargs="+", default=[3, 5, 10, 20])
    ap.add_argument("--dt", type=float, default=6e-5, help="the step of the shell rows (the deck's)")
    ap.add_argument("--dts", type=float, nargs="+", default=[3e-5, 6e-5])
    ap.add_argument("--out", default=os.path.join(ROOT, "verification", "scene_sensitivity.csv"))
    a = ap.parse_args()
    cases = [(s, a.dt) for s in a.shells] + [(5, dt) for dt in a.dts if dt != a.dt]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for k, (s, dt) in enumerate(cases):
            r = run(a.binary, a.scale, s, dt, os.path.join(tmp, str(k)))
            print(f"shells {s:3d} dt {dt:g}: last piece gone {r['t_gone']:.2f} s, t50 {r['t50']:.2f} s, "
                  f"molten {r['molten_kg']:.4f} kg, wall {r['wall_s']:.1f} s", flush=True)
            rows.append(r)
    ref_s = max(rows, key=lambda r: (r["shells"], -r["dt"]) if r["dt"] == a.dt else (-1, 0))
    ref_dt = min((r for r in rows if r["shells"] == 5), key=lambda r: r["dt"])
    with open(a.out, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["shells", "dt_s", "t_gone_s", "t50_s", "molten_kg", "wall_s", "t50_vs_finest_rel"])
        for r in rows:
            ref = ref_dt if r["shells"] == 5 and r["dt"] != a.dt else ref_s
            w.writerow([r["shells"], r["dt"], r["t_gone"], r["t50"], r["molten_kg"], r["wall_s"],
                        (r["t50"] - ref["t50"]) / ref["t50"]])
    print(f"-> {a.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
