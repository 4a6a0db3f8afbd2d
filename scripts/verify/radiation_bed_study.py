#!/usr/bin/python3
"""Effective radiative conductivity of a packed bed against Breitbach-Barthels.

  /usr/bin/python3 scripts/verify/radiation_bed_study.py --binary build/release/meltdem --out DIR
  /usr/bin/python3 scripts/verify/radiation_bed_study.py --binary build/release/meltdem --out DIR --quick

Bed: steel-like beads, d = 2 mm, settled under gravity in a box periodic in x and y (10 d x
10 d), then cut flat at 24 d and fixed in place between two plane walls (z = 0 and just
above the highest bead), both held at Tw with the bed's emissivity. A heat source q per bead
in the middle slab (2 d thick) drives a steady flux to both walls; the surroundings are at
Tw. Conduction is switched off in effect (k = 1e-6 W/(m K): contact conductance 2 k a is
1e-6 of the radiative one), and the uniform model makes every bead isothermal, the
correlation's limit of a perfectly conducting solid (Lambda_s -> infinity).
Measured (steady state, checked below): the slopes g_lo, g_hi of a least-squares line of
bead temperature against height in each half, 2 d from the source slab and 3 d from the
walls (the bed interior), and

    k_eff = Q / (A (|g_lo| + |g_hi|)),   Q = N_source q,  A = 10 d x 10 d,

which holds without symmetry between the halves, as long as no heat leaves between the
source and the walls: the share of the beads' view that reaches the plates and the
surroundings past the neighbours (printed by the run, and here reported as `f_env`) is that leak, and what a too short max_relative_radius
costs.
Reference: Breitbach and Barthels (Nucl. Technol. 49, 1980, 392-399), the radiation term
of the Zehner-Schluender model as given in KTA 3102.2 and reviewed by van Antwerpen, du
Toit and Rousseau (Nucl. Eng. Des. 240, 2010, 1803-1818):

    k_r = 4 sigma T^3 d [ (1 - sqrt(1 - psi)) psi
                          + sqrt(1 - psi) / (2/eps - 1) (B + 1)/B / (1 + 1/((2/eps - 1) Lambda_s)) ]
    B = 1.25 ((1 - psi)/psi)^(10/9),  Lambda_s = k_s / (4 sigma T^3 d)  (here infinite)

with psi the interior porosity measured from the bed itself. Its stated accuracy against
the SANA and other pebble-bed experiments is of order 20 %.
Rungs: max_relative_radius R = 2.5, 3, 4, 5, 6 (eps 0.8, 1200 K); eps = 1, 0.5 (R = 4,
1200 K); T = 800, 1600 K (R = 4, eps 0.8). --quick: R = 4, eps 0.8, 1200 K only (minutes:
not a CTest test). A rung whose folder holds the same deck run to its end is reused.
--radii-only: the R rungs alone. --before CSV: the radiation_bed.csv of another binary (say, before a change to the model);
its rungs are printed beside this run's (surroundings share, leak length, k_sim / k_BB).
The fit: theta = T - Tw follows k theta'' = h theta in each half when the beads leak h
theta per volume to the surroundings (at Tw): a cosh/sinh fit with the leak length
L = sqrt(k/h) fitted too gives the gradient at the source faces, hence k_sim; a straight
line (no leak) is printed beside it.
Writes DIR/radiation_bed.csv and prints a Markdown table.
"""
import argparse
import csv
import math
import os
import sys

import numpy as np

sys.dont_write_bytecode = True
HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import decks  # noqa: E402
import meltrun  # noqa: E402

SIGMA = 5.670374419e-8
R_BEAD = 1e-3
D = 2 * R_BEAD
SIDE = 10 * D
CUT = 24 * D
RHO, C = 7800.0, 0.05  # tiny c: the steady state comes within a second of simulated time
N_BEADS = 2900

MATERIAL = ("material_properties steel density 7800 youngsModulus 5e6 poissonsRatio 0.3 "
            "coefficientRestitution 0.3 coefficientFriction 0.5 thermalConductivity {k} thermalCapacity {c} emissivity {eps}")

SETTLE = """\
# Settling the bed for the radiation packed-bed study
simulation_domain low (0,0,0) high ({side!r},{side!r},0.12)
boundary_conditions x periodic y periodic z fixed
materials {{steel}}
{material}
primitive_wall id floor material steel type plane normal_axis z offset 0
particle_template id bead material steel radius {r!r}
particle_distribution id beads templates {{bead}} fractions {{1}}
region id fill type block low (0,0,0) high ({side!r},{side!r},0.12)
insertion mode pack region fill particle_distribution beads target_particle_count {n} seed 11
neighbor_skin 0.0005
enable_gravity
simulation_timestep 2e-5
write_to_terminal_timestep 1e9
simulate time 0.35
write_restart settled.h5
"""

HEAT = """\
# Radiation through a packed bed between two plates (radiation_bed_study.py)
simulation_domain low (0,0,0) high ({side!r},{side!r},{top!r})
boundary_conditions x periodic y periodic z fixed
materials {{steel}}
{material}
enable_heat_transfer initial_particle_temperature {tw!r} enable_radiation yes max_relative_radius {R!r} surroundings_temperature {tw!r}
primitive_wall id floor material steel type plane normal_axis z offset 0 temperature {tw!r}
primitive_wall id lid material steel type plane normal_axis z offset {top!r} direction - temperature {tw!r}
particle_template id bead material steel radius {r!r}
{beads}
region id source type block low (0,0,{s_lo!r}) high ({side!r},{side!r},{s_hi!r})
set particle_property heat_source {q!r} region source
neighbor_skin {skin!r}
simulation_timestep {dt!r}
write_to_terminal_timestep {every!r}
status_style {{time,step,particles,id_heat.thermal_energy}}
simulate time {t_end!r}
write_restart final.h5
"""


def breitbach_barthels(T, d, psi, eps, lam=math.inf):
    B = 1.25 * ((1 - psi) / psi) ** (10.0 / 9.0)
    e = 2 / eps - 1
    tail = 1 / (1 + 1 / (e * lam)) if math.isfinite(lam) else 1.0
    factor = (1 - math.sqrt(1 - psi)) * psi + math.sqrt(1 - psi) / e * (B + 1) / B * tail
    return 4 * SIGMA * T ** 3 * d * factor, factor


def fin_fit(z, theta, z_source, z_wall):
    """theta(z) = a cosh((z - zc)/L) + b sinh((z - zc)/L), least squares over L (a leak to
    the surroundings, h theta per volume, gives L = sqrt(k/h); L -> infinity: a straight
    line). Returns the gradient at the source face, at the wall end, and L."""
    zc = 0.5 * (z_source + z_wall)
    best = None
    for L in np.concatenate([np.geomspace(0.5 * D, 2000 * D, 400), [math.inf]]):
        if math.isinf(L):
            A = np.stack([np.ones_like(z), z - zc], axis=1)
        else:
            u = (z - zc) / L
            A = np.stack([np.cosh(u), np.sinh(u)], axis=1)
        coef, res, *_ = np.linalg.lstsq(A, theta, rcond=None)
        r = float(np.sum((A @ coef - theta) ** 2))
        if best is None or r < best[0]:
            best = (r, L, coef)
    _, L, (a, b) = best

    def grad(x):
        if math.isinf(L):
            return b
        u = (x - zc) / L
        return (a * math.sinh(u) + b * math.cosh(u)) / L
    return grad(z_source), grad(z_wall), L


def settle(binary, out):
    folder = os.path.join(out, "settle")
    path = os.path.join(folder, "settled.h5")
    if not os.path.exists(path):
        deck = SETTLE.format(side=SIDE, material=MATERIAL.format(k=1, c=500, eps=0.8), r=R_BEAD, n=N_BEADS)
        meltrun.run_deck(binary, deck, folder, timeout=3000)
    c = meltrun.read_checkpoint(path)
    x = np.asarray(c["x"]).reshape(-1, 3)
    keep = x[:, 2] <= CUT
    return x[keep]


def run_case(binary, out, x, R, eps, tw):
    top = float(x[:, 2].max() + R_BEAD)
    mid = 0.5 * top
    s_lo, s_hi = mid - D, mid + D
    n_src = int(np.count_nonzero((x[:, 2] >= s_lo) & (x[:, 2] <= s_hi)))
    psi_guess = 0.4
    k_guess, _ = breitbach_barthels(tw, D, psi_guess, eps)
    # A source that raises the slab about 3 % above the walls: linear in T^4 - Tw^4 to a few %.
    Q = k_guess * SIDE * SIDE * 2 * (0.03 * tw) / (0.5 * top)
    q = Q / n_src
    # Time constant of one bead, C / (4 sigma eps^2 A T^3), for the step; the bed's slowest
    # mode (walls held at both ends, the source in the middle: a quarter wave over each half
    # H) decays with rho c (1 - psi) (2 H / pi)^2 / k, and 24 of those (12 before the half-way
    # row the drift is measured from) reach the steady state to about 1e-5.
    m = RHO * 4.0 / 3.0 * math.pi * R_BEAD ** 3
    tau = m * C / (4 * SIGMA * eps * eps * 4 * math.pi * R_BEAD ** 2 * (1.1 * tw) ** 3)
    tau_bed = RHO * C * (1 - psi_guess) * (2 * (0.5 * top) / math.pi) ** 2 / k_guess
    t_end = 24 * tau_bed
    dt = 0.5 * tau
    skin = 0.0005  # fixed beads: the list is built once
    beads = "\n".join(decks.particle("bead", p, fixed=True) for p in x)
    deck = HEAT.format(side=SIDE, top=top, material=MATERIAL.format(k=1e-6, c=C, eps=eps), tw=tw, R=R, r=R_BEAD,
                       beads=beads, s_lo=s_lo, s_hi=s_hi, q=q, skin=skin, dt=dt, t_end=t_end, every=t_end / 20)
    folder = os.path.join(out, f"R{R:g}_eps{eps:g}_T{tw:g}")
    done = os.path.join(folder, "final.h5")
    if os.path.exists(done) and open(os.path.join(folder, "deck.in")).read() == deck:
        rows = meltrun.read_thermo(folder)  # this very deck ran to the end before: reuse it
        stdout = open(os.path.join(folder, "meltdem.log")).read()
        steps = 0
    else:
        run = meltrun.run_deck(binary, deck, folder, timeout=3000)
        rows, stdout, steps = run.rows, run.stdout, run.summary.get("steps", 0)
    # The mean share of the view that leaves the bed: to the plates (walls) and the
    # surroundings, from the start-up line "radiation: on average the particles' view is
    # F neighbours, W walls (absorbed there), S surroundings (up to ...), ...".
    f_env = None
    for line in stdout.splitlines():
        if "particles' view is" in line:
            words = line.split("view is")[1].split(";")[0].split(",")
            share = {w.split()[1]: float(w.split()[0]) for w in words if len(w.split()) > 1}
            f_env = f"{share.get('walls', 0.0) + share.get('surroundings', 0.0):.4g}"
    c = meltrun.read_checkpoint(done)
    z = np.asarray(c["x"]).reshape(-1, 3)[:, 2]
    T = np.asarray(c["temperature"])
    lo = (z > 3 * D) & (z < s_lo - D)
    hi = (z > s_hi + D) & (z < top - 3 * D)
    glo, flo, L_lo = fin_fit(z[lo], T[lo] - tw, s_lo, 3 * D)
    ghi, fhi, L_hi = fin_fit(z[hi], T[hi] - tw, s_hi, top - 3 * D)
    k = Q / (SIDE * SIDE * (abs(glo) + abs(ghi)))
    # A straight line through each half instead (no leak): the upper bound of the method.
    k_line = Q / (SIDE * SIDE * (abs(np.polyfit(z[lo], T[lo], 1)[0]) + abs(np.polyfit(z[hi], T[hi], 1)[0])))
    # Interior porosity: bead centres in the two fitted slabs, whole beads.
    vol = SIDE * SIDE * ((s_lo - D - 3 * D) + (top - 3 * D - s_hi - D))
    psi = 1 - (np.count_nonzero(lo) + np.count_nonzero(hi)) * 4.0 / 3.0 * math.pi * R_BEAD ** 3 / vol
    Tm = float(np.mean(np.concatenate([T[lo], T[hi]]) ** 3)) ** (1.0 / 3.0)
    k_bb, factor = breitbach_barthels(Tm, D, psi, eps)
    # Steady: the energy in the bed no longer changes (relative to the heat delivered).
    E = np.array([r["id_heat.thermal_energy"] for r in rows])
    t = np.array([r["time"] for r in rows])
    drift = (E[-1] - E[len(E) // 2]) / (Q * (t[-1] - t[len(t) // 2])) if len(E) > 2 else float("nan")
    return {"R": R, "eps": eps, "Tw": tw, "T_mean": Tm, "psi": psi, "f_env": f_env, "k_sim": k, "k_line": k_line, "k_bb": k_bb,
            "ratio": k / k_bb, "factor_sim": k / (4 * SIGMA * Tm ** 3 * D), "factor_bb": factor,
            "slab_rise": float(T[(z >= s_lo) & (z <= s_hi)].mean() - tw), "steady_drift": drift,
            "leak_length_mm": 1e3 * 2 / (1 / L_lo + 1 / L_hi), "flux_reaching_walls": (abs(flo) + abs(fhi)) / (abs(glo) + abs(ghi)),
            "steps": steps}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--binary", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--radii", type=float, nargs="+", default=[2.5, 3.0, 4.0, 5.0, 6.0],
                    help="max_relative_radius rungs (eps 0.8, 1200 K)")
    ap.add_argument("--at", type=float, default=4.0, help="max_relative_radius of the emissivity and temperature rungs")
    ap.add_argument("--radii-only", action="store_true", help="only the max_relative_radius rungs")
    ap.add_argument("--before", help="radiation_bed.csv of another binary, compared rung by rung")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    x = settle(a.binary, a.out)
    if a.quick:
        rungs = [(4.0, 0.8, 1200.0)]
    else:
        rungs = [(R, 0.8, 1200.0) for R in a.radii]
        if not a.radii_only:
            rungs += [(a.at, e, 1200.0) for e in (1.0, 0.5)] + [(a.at, 0.8, T) for T in (800.0, 1600.0)]
    rows = []
    for R, eps, tw in rungs:
        r = run_case(a.binary, a.out, x, R, eps, tw)
        rows.append(r)
        print(f"R {R:g} eps {eps:g} Tw {tw:g}: k_sim {r['k_sim']:.4g} W/(m K), Breitbach-Barthels {r['k_bb']:.4g} "
              f"(ratio {r['ratio']:.3f}), psi {r['psi']:.3f}, f_env {r['f_env']}, drift {r['steady_drift']:.2g}", flush=True)
    with open(os.path.join(a.out, "radiation_bed.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    print("\n| R | eps | T (K) | view past the neighbours (mean of all beads) | leak length L (d) | flux reaching 3 d from the walls | "
          "k_sim (W/(m K)) | straight-line k (W/(m K)) | k_BB (W/(m K)) | k_sim / k_BB |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['R']:g} | {r['eps']:g} | {r['T_mean']:.0f} | {r['f_env']} | {r['leak_length_mm'] / 2:.2g} | "
              f"{r['flux_reaching_walls']:.3f} | {r['k_sim']:.3g} | {r['k_line']:.3g} | {r['k_bb']:.3g} | {r['ratio']:.2f} |")
    if a.before:
        with open(a.before) as f:
            old = {(float(r["R"]), float(r["eps"]), float(r["Tw"])): r for r in csv.DictReader(f)}
        print("\n| R | eps | T (K) | surroundings share, before / now | leak length L (d), before / now | "
              "flux reaching 3 d from the walls, before / now | k_sim / k_BB, before / now |")
        print("|---|---|---|---|---|---|---|")
        for r in rows:
            b = old.get((r["R"], r["eps"], r["Tw"]))
            if b is None:
                continue
            print(f"| {r['R']:g} | {r['eps']:g} | {r['Tw']:g} | {b['f_env']} / {r['f_env']} | "
                  f"{float(b['leak_length_mm']) / 2:.2g} / {r['leak_length_mm'] / 2:.2g} | "
                  f"{float(b['flux_reaching_walls']):.3f} / {r['flux_reaching_walls']:.3f} | "
                  f"{float(b['ratio']):.2f} / {r['ratio']:.2f} |")
    if a.quick:
        # The quick rung's target: within the correlation's own scatter (about 20 %) of it.
        ok = all(0.75 < r["ratio"] < 1.25 and abs(r["steady_drift"]) < 1e-3 for r in rows)
        return 0 if ok else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
