#!/usr/bin/python3
"""One piece of steel scrap in the steel bath: the frozen shell grows, remelts, and the piece
melts away. The shell model with enable_liquid_solidification against the sphere Stefan
reference (stefan_sphere.py), over the shell count and the time step.

  /usr/bin/python3 scripts/verify/scrap_piece.py --binary build/release/meltdem --out DIR          full study
  /usr/bin/python3 scripts/verify/scrap_piece.py --binary build/release/meltdem --out DIR --quick  CI subset

Case (the bath scene's parameters): a fixed steel sphere R0 = 20 mm (rho 7800, k 30, c 700,
L 2.7e5 J/kg, Tm 1800 K) at T0 = 300 K, immersed at once in its melt held at 1900 K, h =
20000 W/(m^2 K) (Bi = h R0 / k = 13.3), the melt removed at once. No radiation and no
contacts: the reference problem of stefan_sphere.py exactly. Reference: Richardson value of
n = 100, 200 cells of stefan_sphere.py at time-step factors 1/2 and 1/4, the same in --quick
as in the full study; the full study also prints its ladder n = 50 .. 400
(every quantity's Richardson value must move by <= 1e-4 relative between the last two
pairs, t_smax, the time of a flat maximum, by <= 1e-3).
Measured from each run's log (interval t_gone / 8000):
  shell_max  the largest frozen mass, solidified - molten (kg), and t_smax its time
  t_back     the time the mass is back to M0 (the shell remelted)
  t50        half of M0 melted
  t_gone     the time the piece is gone: summary.json's melt_out_time (below minimum_radius
             the remnant melts on out of the contacts until its mass is gone; the reference
             extrapolates its last 0.1 % of the radius at the front's steady end speed)
Runs: shells 2, 5, 10, 20, 40, 80 at dt0 = t_smax / 4000; the time step dt0 x 8 .. dt0 / 4 at
80 shells. Writes OUT/scrap_piece.csv, OUT/scrap_piece.png (error against wall time),
OUT/scrap_piece.md; exit 1 when a band fails (3 % at 5 shells, 1 % at 10, 0.5 % at 20, on
shell_max, t_back, t50 and t_gone; the books of every run closed to 1e-10). The threshold:
10 shells at minimum_radius 5 mm (the ladle scene's) and 0.5 mm, each within the 1 % band,
and t_gone of the two within 0.5 % of each other (in --quick too).
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

sys.dont_write_bytecode = True
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import meltrun  # noqa: E402
import stefan_sphere as ref  # noqa: E402

R0, RHO, K, C, L, TM, T0, TF, H = 0.020, 7800.0, 30.0, 700.0, 2.7e5, 1800.0, 300.0, 1900.0, 20000.0
M0 = RHO * 4.0 / 3.0 * math.pi * R0 ** 3
RMIN = 1e-5
KEYS = ("shell_max", "t_smax", "t_back", "t50", "t_gone")

DECK = """\
# One piece of steel scrap in its melt: frozen shell, remelt, gone (scripts/verify/scrap_piece.py)
simulation_domain low (-0.1,-0.1,-0.1) high (0.1,0.1,0.1)
materials {{steel}}
material_properties steel density 7800 youngsModulus 1e-3 poissonsRatio 0.3 coefficientRestitution 0.5 &
    coefficientFriction 0.5 thermalConductivity 30 thermalCapacity 700 latentHeat 270000 Tmelt 1800
enable_heat_transfer initial_particle_temperature 300 id heat internal_temperature_model shell number_of_shells {n}
enable_particle_melting minimum_radius {rmin!r} enable_liquid_solidification yes
enable_cfd_coupling fluid_temperature 1900 heat_transfer_coefficient 20000 cell_size 0.2 initial_liquid_mass 1000
particle_template id s material steel radius 0.02
create_particle template s position (0,0,0) fixed yes
simulation_timestep {dt!r}
status_style {{time,particles,id_heat.molten_mass,id_heat.solidified_mass,id_heat.removed_mass,id_heat.mass_error,id_heat.energy_error}}
write_to_terminal_timestep {log!r}
simulate time {t2!r}
"""


def params():
    return ref.params("steel", H * R0 / K, True, R0=R0, rho=RHO)


def reference(check):
    """Richardson values of n = 100, 200 (time-step factors 1/2, 1/4: the second and third rungs
    of the ladder n = 50 .. 400, so --quick measures against the same reference as the full
    study); with check, the whole ladder and its bands."""
    p = params()
    broken = []
    if check:
        rs = ref.ladder(p, 50, 4)
        for k in ("shell_max", "t_smax", "t_back", "t50", "t_melt"):
            r = ref.richardson([x[k] for x in rs])
            rel = r["err"] / abs(r["rich"])
            tol = 1e-3 if k == "t_smax" else 1e-4
            print(f"  reference {k:10s} n=50..400 {' '.join(f'{v:.10g}' for v in r['values'])}  order {r['order']:.2f}  "
                  f"R {r['rich']:.10g}  err(R) {rel:.1e} (tol {tol:g})")
            if not rel <= tol:
                broken.append(f"reference {k}: Richardson error {rel:.1e} > {tol:g}")
        rs = rs[1:3]
    else:
        rs = [ref.solve(p, n=50 * 2 ** j, kappa=2.0 ** -j) for j in (1, 2)]
    out = {k: ref.richardson([x[k] for x in rs])["rich"] for k in ("shell_max", "t_smax", "t_back", "t50", "t_melt")}
    out["t_gone"] = out.pop("t_melt")
    return out, broken


def crossing(t, y, level):
    j = int(np.argmax(y >= level))
    if y[j] < level or j == 0:
        return math.nan
    return t[j - 1] + (level - y[j - 1]) * (t[j] - t[j - 1]) / (y[j] - y[j - 1])


def measure(binary, n, dt, r, folder, rmin=RMIN):
    log = r["t_gone"] / 8000
    text = DECK.format(n=n, rmin=rmin, dt=dt, log=log, t2=1.2 * r["t_gone"])
    run = meltrun.run_deck(binary, text, folder)
    t = run.column("time")
    lost = (run.column("id_heat.molten_mass") + run.column("id_heat.removed_mass") - run.column("id_heat.solidified_mass")) / M0
    jmax = int(np.argmin(lost))
    # The flat maximum's time: the vertex of the parabola through the three rows around it.
    tsm = t[jmax]
    if 0 < jmax < len(t) - 1:
        y0, y1, y2 = lost[jmax - 1], lost[jmax], lost[jmax + 1]
        den = y0 - 2 * y1 + y2
        if den > 0:
            tsm = t[jmax] + 0.5 * (y0 - y2) / den * (t[jmax + 1] - t[jmax])
    gone = run.summary.get("melt_out_time")  # null: not melted out by the end (a coarse grid)
    gone = math.nan if gone is None else float(gone)
    row = dict(shells=n, dt=dt, rmin=rmin, wall_s=run.wall_s, steps=run.costs()["steps"],
               shell_max=-lost[jmax] * M0, t_smax=tsm, t_back=crossing(t[jmax:], lost[jmax:], 0.0),
               t50=crossing(t, lost, 0.5), t_gone=gone,
               mass_error=float(np.nanmax(np.abs(run.column("id_heat.mass_error")))),
               energy_error=float(np.nanmax(np.abs(run.column("id_heat.energy_error")))))
    for key in KEYS:
        row["err_" + key] = row[key] / r[key] - 1
    return row


def order(rows, key, by, a, b):
    e = {x[by]: abs(x["err_" + key]) for x in rows}
    if a not in e or b not in e or not (e[a] > 0 and e[b] > 0):
        return math.nan
    return math.log(e[a] / e[b]) / math.log(max(a, b) / min(a, b))


def plot(shell_rows, dt_rows, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    # One particle costs the same per step whatever its shell count (the wall times, in the
    # table, are load noise): the shell panel is drawn against N, the time-step panel against
    # the wall time, which the step count sets.
    for ax, rows, xkey, lab, title, xlabel in (
            (axes[0], shell_rows, "shells", None, "shell count (dt = t_smax/4000)", "shells"),
            (axes[1], dt_rows, "wall_s", "dt", "time step (80 shells; labels: dt in s)", "wall time of the run (s)")):
        for key, mk in zip(KEYS, "osv^D"):
            ax.loglog([x[xkey] for x in rows], [max(abs(x["err_" + key]), 1e-7) for x in rows], mk + "-", label=key)
        if lab:
            for x in rows:
                ax.annotate(f"{x[lab]:.3g}", (x[xkey], max(abs(x["err_t_gone"]), 1e-7)), fontsize=7)
        ax.set_title(title)
        ax.set_xlabel(xlabel)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].set_ylabel("|relative error| against the reference")
    axes[0].legend(fontsize=8)
    fig.suptitle("Steel scrap piece in its bath (Bi = 13.3): frozen shell and melting vs the sphere Stefan reference")
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--quick", action="store_true", help="5 and 20 shells at dt0: the bands only")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    r, broken = reference(check=not a.quick)
    print(f"reference: shell_max {r['shell_max']:.6g} kg (M0 {M0:.5g} kg), t_smax {r['t_smax']:.5g} s, t_back {r['t_back']:.6g} s, "
          f"t50 {r['t50']:.6g} s, t_gone {r['t_gone']:.6g} s")
    dt0 = r["t_smax"] / 4000
    head = f"{'shells':>6}{'dt s':>10}{'wall s':>8}" + "".join(f"{k:>11}" for k in KEYS) + f"{'mass err':>10}{'energy err':>11}"

    def show(x):
        print(f"{x['shells']:6d}{x['dt']:10.3g}{x['wall_s']:8.2f}" + "".join(f"{x['err_' + k]:+11.2e}" for k in KEYS)
              + f"{x['mass_error']:10.1e}{x['energy_error']:11.1e}", flush=True)
        # Books: the run's own mass and energy errors at round-off (1e-10 relative is what the
        # melting tests hold them to).
        if not (x["mass_error"] <= 1e-10 and x["energy_error"] <= 1e-10):
            broken.append(f"{x['shells']} shells dt {x['dt']:.3g}: books {x['mass_error']:.1e} {x['energy_error']:.1e}")

    print(head)
    shell_rows = []
    for n in ((5, 10, 20) if a.quick else (2, 5, 10, 20, 40, 80)):
        x = measure(a.binary, n, dt0, r, os.path.join(a.out, f"n{n}"))
        shell_rows.append(x)
        show(x)
        # Bands: 3 % at 5 shells, 1 % at 10 and 0.5 % at 20 (first order in the shell width,
        # see the report), on all but t_smax, the time of a flat maximum (a 1e-3 change of the
        # shell mass moves it by several per cent).
        band = {5: 0.03, 10: 0.01, 20: 0.005}.get(n)
        if band:
            for k in ("shell_max", "t_back", "t50", "t_gone"):
                if not abs(x["err_" + k]) <= band:
                    broken.append(f"{n} shells: {k} error {x['err_' + k]:+.2e} > {band:g}")
    # The threshold: a remnant below minimum_radius leaves the contacts and melts on, so the
    # answer must not depend on it: the scene's 5 mm and a tenth of it, at 10 shells.
    thr_rows = []
    for rmin in (5e-3, 5e-4):
        x = measure(a.binary, 10, dt0, r, os.path.join(a.out, f"n10_rmin{rmin:g}"), rmin)
        thr_rows.append(x)
        print(f"minimum_radius {rmin:g} m:", end="")
        show(x)
        for k in ("shell_max", "t_back", "t50", "t_gone"):
            if not abs(x["err_" + k]) <= 0.01:
                broken.append(f"10 shells, minimum_radius {rmin:g}: {k} error {x['err_' + k]:+.2e} > 0.01")
    dep = thr_rows[0]["t_gone"] / thr_rows[1]["t_gone"] - 1
    print(f"t_gone at minimum_radius 5 mm against 0.5 mm: {dep:+.2e} (band 5e-3)")
    if not abs(dep) <= 5e-3:
        broken.append(f"t_gone depends on minimum_radius: {dep:+.2e} > 5e-3")
    dt_rows = []
    if not a.quick:
        for f in (8, 4, 2, 1, 0.5, 0.25):
            x = measure(a.binary, 80, dt0 * f, r, os.path.join(a.out, f"n80_dt{f:g}"))
            dt_rows.append(x)
            show(x)
    rows = shell_rows + [dict(x, study="minimum_radius") for x in thr_rows] + [dict(x, study="dt") for x in dt_rows]
    with open(os.path.join(a.out, "scrap_piece.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[-1].keys()) if dt_rows else list(rows[0].keys()), extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(a.out, "scrap_piece.md"), "w") as f:
        f.write(f"Reference: shell_max {r['shell_max']:.5g} kg on M0 = {M0:.4g} kg at t_smax {r['t_smax']:.4g} s, "
                f"t_back {r['t_back']:.5g} s, t50 {r['t50']:.5g} s, t_gone {r['t_gone']:.5g} s.\n\n")
        f.write("| shells | minimum_radius (m) | dt (s) | steps | wall (s) | " + " | ".join(f"{k} err" for k in KEYS) + " |\n")
        f.write("|---|---|---|---|---|" + "---|" * len(KEYS) + "\n")
        for x in shell_rows + thr_rows + dt_rows:
            f.write(f"| {x['shells']} | {x['rmin']:g} | {x['dt']:.3g} | {x['steps']} | {x['wall_s']:.2f} | "
                    + " | ".join(f"{x['err_' + k]:+.2e}" for k in KEYS) + " |\n")
        if not a.quick:
            f.write("\nObserved orders (log of the error ratio over log of the refinement ratio):\n\n")
            for k in KEYS:
                f.write(f"- {k}: in N, 5 to 10 {order(shell_rows, k, 'shells', 5, 10):.2f}, 10 to 20 "
                        f"{order(shell_rows, k, 'shells', 10, 20):.2f}, 20 to 40 {order(shell_rows, k, 'shells', 20, 40):.2f}; "
                        f"in dt (80 shells), 8 to 4 dt0 {order(dt_rows, k, 'dt', dt0 * 8, dt0 * 4):.2f}, "
                        f"2 to 1 dt0 {order(dt_rows, k, 'dt', dt0 * 2, dt0):.2f}\n")
    if not a.quick:
        plot(shell_rows, dt_rows, os.path.join(a.out, "scrap_piece.png"))
    for b in broken:
        print("FAILED:", b)
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main())
