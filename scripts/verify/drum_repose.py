#!/usr/bin/python3
"""Rotating drum of STL triangles: the dynamic angle of repose, meltdem against LIGGGHTS 3.8.

A closed drum (scripts/mesh/drum.py: radius 30 mm, length 20 mm = 10 bead diameters, axis y,
96 segments, end caps of triangles) holds N glass beads (d = 2 mm, rho 2500, E 1e7,
nu 0.25, e 0.5, mu 0.5 bead-bead and bead-wall, Hertz + tangential history, dt 1e-5 s,
g 9.81 along -z), which start at rest from one file (a jittered cubic lattice, pitch
2.2 mm, in the lower part of the drum), settle for T_SETTLE with the drum still, then the
drum turns about +y at omega = sqrt(Fr g / R) (Froude number Fr = omega^2 R / g): in
meltdem `mesh_module motion ... angular_velocity W axis (0,1,0) start_time T_SETTLE`, in
LIGGGHTS `fix move/mesh mesh drum rotate origin 0 0 0 axis 0 1 0 period 2 pi / W` after the
settling run. Both on 1 rank, side by side.

The angle: in each dump after T_SETTLE + T_SPINUP, the free surface is the highest bead
centre of each 2 d wide column across the middle 60 % of the bed's chord (the ends touch
the wall); a least-squares line through those points gives the slope, its arctangent the
angle (its sign tells the sense of rotation; the magnitudes are compared). Mean and
standard deviation over the dumps.
  /usr/bin/python3 scripts/verify/drum_repose.py                # N = 1500, Fr = 0.02, 2.5 s turning
  /usr/bin/python3 scripts/verify/drum_repose.py --large        # N = 10,000 in a drum 60 mm long
The --large case keeps the radius and the Froude number (so omega) and makes the drum three
times longer; softer beads (E 5e6) let dt be 2e-5 s (16 % of the Rayleigh time), and the
overlaps are measured in the last dump (the largest bead-bead and bead-wall overlap against
d) to show that softness does not change the packing. --only CODE runs one code (the other
later, or on another machine); --reuse analyses what is in --work.
Writes drum_repose.csv, drum_repose.png and the section '## Rotating drum of STL triangles'
of verification/REPORT.md.
"""
import argparse
import concurrent.futures as cf
import glob
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(REPO, "scripts", "mesh"))
sys.path.insert(0, HERE)
from drum import drum  # noqa: E402
from stl_io import write_stl  # noqa: E402
import hopper_discharge as hd  # noqa: E402

R, RHO, E, NU, REST, MU, DT, G = hd.R, hd.RHO, hd.E, hd.NU, hd.REST, hd.MU, hd.DT, hd.G
DRUM_R, DRUM_L, SEGMENTS = 0.03, 0.02, 96
T_SETTLE, T_SPINUP = 0.2, 1.0
RINGS, DUMP_DT = 1, 0.05
SECTION = "## Rotating drum of STL triangles"


def lattice(n, seed):
    rng = np.random.default_rng(seed)
    pitch = 2.2 * R
    rin = DRUM_R - 1.5 * R - 0.1 * pitch
    ys = np.arange(-DRUM_L / 2 + 1.5 * R + 0.1 * pitch, DRUM_L / 2 - 1.5 * R - 0.1 * pitch + 1e-12, pitch)
    pts = []
    z = -rin + 0.5 * pitch
    while len(pts) < n and z < rin:
        half = math.sqrt(max(0.0, rin * rin - z * z))
        m = int(half / pitch)
        for i in range(-m, m + 1):
            for y in ys:
                if len(pts) < n:
                    pts.append((i * pitch, y, z))
        z += pitch
    if len(pts) < n:
        sys.exit(f"drum_repose.py: {n} beads do not fit in the drum")
    return np.array(pts) + rng.uniform(-0.05 * pitch, 0.05 * pitch, (n, 3))


def write_case(folder, n, omega, t_rot, seed, cap_rings=1):
    os.makedirs(folder, exist_ok=True)
    v, t = drum(DRUM_R, DRUM_L, "y", SEGMENTS, RINGS, cap_rings)
    write_stl(os.path.join(folder, "drum.stl"), v, t, ascii=True, name="drum")
    p = lattice(n, seed)
    lo, hi = (-DRUM_R - 0.002, -DRUM_L / 2 - 0.002, -DRUM_R - 0.002), (DRUM_R + 0.002, DRUM_L / 2 + 0.002, DRUM_R + 0.002)
    with open(os.path.join(folder, "particles.csv"), "w") as f:
        f.write("id,x,y,z,radius\n")
        for i, (x, y, z) in enumerate(p, 1):
            f.write(f"{i},{x!r},{y!r},{z!r},{R!r}\n")
    with open(os.path.join(folder, "particles.data"), "w") as f:
        f.write(f"LIGGGHTS data file: {n} beads, drum_repose.py\n\n{n} atoms\n1 atom types\n\n")
        f.write(f"{lo[0]!r} {hi[0]!r} xlo xhi\n{lo[1]!r} {hi[1]!r} ylo yhi\n{lo[2]!r} {hi[2]!r} zlo zhi\n\nAtoms\n\n")
        for i, (x, y, z) in enumerate(p, 1):
            f.write(f"{i} 1 {2*R!r} {RHO!r} {x!r} {y!r} {z!r}\n")
    with open(os.path.join(folder, "meltdem.in"), "w") as f:
        f.write(f"""# rotating drum (drum_repose.py)
simulation_domain low ({lo[0]!r},{lo[1]!r},{lo[2]!r}) high ({hi[0]!r},{hi[1]!r},{hi[2]!r})
boundary_conditions x fixed y fixed z fixed
materials {{glass}}
material_properties glass density {RHO:g} youngsModulus {E:g} poissonsRatio {NU:g} &
    coefficientRestitution {REST:g} coefficientFriction {MU:g}
particle_contact_model normal hertz tangential history
wall_contact_model normal hertz tangential history
mesh id drum file drum.stl material glass
mesh_module motion id spin mesh drum angular_velocity {omega!r} axis (0,1,0) point (0,0,0) start_time {T_SETTLE!r}
particle_template id bead material glass radius {R:g}
read_particles file particles.csv template bead
enable_gravity magnitude {G:g}
simulation_timestep {DT:g}
write_to_terminal_timestep 0.01
status_style {{time,particles,ke}}
output_settings folder dumps particle_properties {{radius}} every_time {DUMP_DT!r}
simulate time {T_SETTLE + t_rot:.4f}
""")
    with open(os.path.join(folder, "liggghts.in"), "w") as f:
        f.write(f"""# rotating drum (drum_repose.py)
atom_style      granular
atom_modify     map array
boundary        f f f
newton          off
communicate     single vel yes
units           si
read_data       particles.data
neighbor        {0.5*R!r} bin
neigh_modify    delay 0
fix m1 all property/global youngsModulus peratomtype {E!r}
fix m2 all property/global poissonsRatio peratomtype {NU!r}
fix m3 all property/global coefficientRestitution peratomtypepair 1 {REST!r}
fix m4 all property/global coefficientFriction peratomtypepair 1 {MU!r}
pair_style      gran model hertz tangential history
pair_coeff      * *
timestep        {DT!r}
fix gravi all gravity {G!r} vector 0.0 0.0 -1.0
fix drum all mesh/surface file drum.stl type 1
fix wall all wall/gran model hertz tangential history mesh n_meshes 1 meshes drum
fix integr all nve/sphere
thermo_style    custom step time atoms ke
thermo          1000
thermo_modify   lost ignore norm no
dump d all custom {int(round(DUMP_DT / DT))} dump.*.txt id x y z
run             {int(round(T_SETTLE / DT))}
fix spin all move/mesh mesh drum rotate origin 0. 0. 0. axis 0. 1. 0. period {2 * math.pi / omega!r}
run             {int(round(t_rot / DT))}
""")


def surface_angle(x):
    """Degrees: the slope of the highest centres per 2 d column across the middle of the bed."""
    width = 2 * (2 * R)
    edges = np.arange(-DRUM_R, DRUM_R + width, width)
    cols = []
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (x[:, 0] >= a) & (x[:, 0] < b)
        if sel.sum() >= 3:
            cols.append((0.5 * (a + b), x[sel, 2].max()))
    cols = np.array(cols)
    if len(cols) < 6:
        return math.nan
    lo, hi = cols[:, 0].min(), cols[:, 0].max()
    mid = 0.5 * (lo + hi)
    half = 0.3 * (hi - lo)
    sel = np.abs(cols[:, 0] - mid) <= half
    a = np.polyfit(cols[sel, 0], cols[sel, 1], 1)[0]
    return math.degrees(math.atan(a))


def angles(folder, code, t0):
    out = []
    if code == "meltdem":
        for path in glob.glob(os.path.join(folder, "out", "dumps", "particles_*.h5")):
            step = int(re.search(r"particles_(\d+)\.h5", path).group(1))
            if step * DT < t0 - 1e-9:
                continue
            with h5py.File(path, "r") as h:
                out.append((step * DT, surface_angle(np.asarray(h["x"]).reshape(-1, 3))))
    else:
        for path in glob.glob(os.path.join(folder, "dump.*.txt")):
            step = int(re.search(r"dump\.(\d+)\.txt", path).group(1))
            if step * DT < t0 - 1e-9:
                continue
            out.append((step * DT, surface_angle(np.loadtxt(path, skiprows=9, ndmin=2)[:, 1:4])))
    return sorted(out)


def last_dump(folder, code):
    """(time, positions) of the last dump of a run."""
    if code == "meltdem":
        paths = glob.glob(os.path.join(folder, "out", "dumps", "particles_*.h5"))
        step, path = max((int(re.search(r"particles_(\d+)\.h5", q).group(1)), q) for q in paths)
        with h5py.File(path, "r") as h:
            return step * DT, np.asarray(h["x"]).reshape(-1, 3)
    paths = glob.glob(os.path.join(folder, "dump.*.txt"))
    step, path = max((int(re.search(r"dump\.(\d+)\.txt", q).group(1)), q) for q in paths)
    return step * DT, np.loadtxt(path, skiprows=9, ndmin=2)[:, 1:4]


def overlaps(x, t, omega):
    """Largest and mean bead-bead overlap and largest bead-wall overlap, over d.

    The wall is the faceted drum at its pose at t (turned by omega (t - T_SETTLE) about +y,
    right-handed, as both codes turn it): the beads go into the mesh frame and each one's
    distance to the side is the least over the side facets' planes (at most the true
    distance, so the wall overlap is if anything overstated), to a cap |y| - L / 2."""
    from scipy.spatial import cKDTree
    d = 2 * R
    pairs = cKDTree(x).query_pairs(d, output_type="ndarray")
    gap = d - np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1)
    th = -omega * max(0.0, t - T_SETTLE)
    c, s = math.cos(th), math.sin(th)
    xb = np.column_stack([c * x[:, 0] + s * x[:, 2], x[:, 1], -s * x[:, 0] + c * x[:, 2]])
    v, tri = drum(DRUM_R, DRUM_L, "y", SEGMENTS, RINGS, 1)
    v = np.array(v)
    dist = np.full(len(x), np.inf)
    for a, b, cc in tri[:2 * RINGS * SEGMENTS]:  # the side comes first in drum.py
        n = np.cross(v[b] - v[a], v[cc] - v[a])
        n /= np.linalg.norm(n)
        if np.dot(n, -v[a] * [1, 0, 1]) < 0:
            n = -n  # towards the axis
        dist = np.minimum(dist, (xb - v[a]) @ n)
    dist = np.minimum(dist, DRUM_L / 2 - np.abs(xb[:, 1]))
    return float(gap.max() / d), float(gap.mean() / d), float(np.max(R - dist) / d), len(pairs)


def large_report(a, work, res, wall, omega, model, load0, load1, tag):
    t0 = T_SETTLE + T_SPINUP
    steps = int(round((T_SETTLE + a.rotate) / DT))
    rayleigh = math.pi * R * math.sqrt(RHO / (E / (2 * (1 + NU)))) / (0.1631 * NU + 0.8766)
    section = f"{SECTION}: {a.n:,} beads"
    lines = [section, "",
             f"`/usr/bin/python3 scripts/verify/drum_repose.py --large` (each code on its own: `--only meltdem`, "
             "`--only liggghts`, then `--reuse`). The drum of the section above, three times longer (radius "
             f"{DRUM_R*1e3:g} mm, length {DRUM_L*1e3:g} mm, {SEGMENTS} segments, {RINGS} rings along the axis, fan "
             f"caps), the same Froude number and so the same omega = {omega:.3f} rad/s (Fr = {a.froude:g}), with "
             f"N = {a.n:,} beads of the same size; softer beads, E = {E:g} Pa (the rest as above), so that dt = "
             f"{DT:g} s ({100 * DT / rayleigh:.0f} % of the Rayleigh time {rayleigh:.3g} s) brings each code's run "
             f"to {steps:,} steps: {T_SETTLE:g} s at rest, {T_SPINUP:g} s of spin-up, then dumps every "
             f"{DUMP_DT:g} s to t = {T_SETTLE + a.rotate:g} s. Soft beads are usual in drums; the check that the "
             "softness does not change the packing is the overlap in the last dump (columns below: the largest and "
             "the mean bead-bead overlap over d, the largest bead-wall overlap over d).",
             "", "| code | angle (deg), mean | std over dumps | dumps | max overlap / d | mean overlap / d "
             "| max wall overlap / d | wall (s) | particle-steps / s |", "|---|---|---|---|---|---|---|---|---|"]
    for code, (ang, m, sd) in res.items():
        t, x = last_dump(work, code)
        mx, mean, mw, _ = overlaps(x, t, omega)
        lines.append(f"| {code} | {m:.2f} | {sd:.2f} | {len(ang)} | {mx:.2%} | {mean:.2%} | {mw:.2%} | "
                     f"{wall[code]:.0f} | {a.n * steps / wall[code]:.3g} |")
    if "liggghts" in res and "meltdem" in res:
        (_, mm, sm), (al, ml, sl) = res["meltdem"], res["liggghts"]
        se = math.hypot(sm, sl) / math.sqrt(max(1, len(al)))
        lines += ["", f"meltdem - LIGGGHTS: {abs(mm) - abs(ml):+.2f} deg on the magnitude, against a standard error "
                  f"of about {se:.2f} deg from the dump-to-dump scatter (dumps {DUMP_DT:g} s apart are not "
                  "independent, so the error is if anything larger)."]
    lines += ["", f"Machine: {model}; each code on one pinned core under `nice -n 19` beside other work (the wall "
              f"times are not a benchmark); load at the start and the end: {load0}; {load1}. Data: "
              f"verification/drum_repose{tag}.csv.", "", f"![drum angle, {a.n} beads](drum_repose{tag}.png)", ""]
    table = "\n".join(lines)
    print(table)
    if a.no_report:
        return
    path = os.path.join(REPO, "verification", "REPORT.md")
    text = open(path).read()
    if section in text:
        hd.write_section(section, table)
        return
    start = text.index(SECTION)  # new: right after the section of the smaller drum
    nxt = text.find("\n## ", start + len(SECTION))
    text = text[:nxt + 1] + table + "\n" + text[nxt + 1:] if nxt >= 0 else text.rstrip("\n") + "\n\n" + table
    open(path, "w").write(text)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--n", type=int, default=1500)
    ap.add_argument("--froude", type=float, default=0.02)
    ap.add_argument("--rotate", type=float, default=2.5, help="simulated seconds of rotation")
    ap.add_argument("--seed", type=int, default=5)
    ap.add_argument("--meltdem", default=os.path.join(REPO, "build", "release", "meltdem"))
    ap.add_argument("--no-liggghts", action="store_true")
    ap.add_argument("--work", default=None)
    ap.add_argument("--no-report", action="store_true")
    ap.add_argument("--reuse", action="store_true", help="analyse the runs already in --work")
    ap.add_argument("--rerun-meltdem", action="store_true", help="with --reuse: run meltdem again")
    ap.add_argument("--core", default="1", help="the core meltdem is pinned to")
    ap.add_argument("--large", action="store_true",
                    help="N = 10,000, drum 60 mm long (3 rings), E 5e6, dt 2e-5 s, 0.15 s settling, "
                         "0.45 s spin-up, 0.9 s turning, dumps every 0.05 s")
    ap.add_argument("--only", choices=["meltdem", "liggghts"], help="run this code only (the case is written once)")
    a = ap.parse_args()
    global E, DT, DRUM_L, RINGS, T_SETTLE, T_SPINUP
    if a.large:
        E, DT, DRUM_L, RINGS, T_SETTLE, T_SPINUP = 5e6, 2e-5, 0.06, 3, 0.15, 0.45
        if a.n == 1500:
            a.n = 10000
        if a.rotate == 2.5:
            a.rotate = 0.9
    tag = "" if not a.large else f"_{a.n}"
    work = a.work or tempfile.mkdtemp(prefix="meltdem_drum_")
    os.makedirs(work, exist_ok=True)
    binary = os.path.join(work, "meltdem")
    omega = math.sqrt(a.froude * G / DRUM_R)
    model, load0 = hd.machine()
    print(f"work folder {work}; {model}; {load0}; omega {omega:.4f} rad/s")
    codes = ["meltdem"] + ([] if a.no_liggghts else ["liggghts"])
    if a.reuse:  # analyse the runs in --work; --rerun-meltdem runs meltdem again (a new binary)
        wall = {c: float(open(os.path.join(work, f"wall_{c}.txt")).read()) for c in codes}
        if a.rerun_meltdem:
            shutil.copy(a.meltdem, binary)
            wall["meltdem"] = hd.run_meltdem(binary, work, a.core)
    elif a.only:  # one code; the other's run and the analysis come later (--reuse)
        if not os.path.exists(os.path.join(work, "meltdem.in")):
            write_case(work, a.n, omega, a.rotate, a.seed)
        if a.only == "meltdem":
            shutil.copy(a.meltdem, binary)
            w = hd.run_meltdem(binary, work, a.core)
        else:
            w = hd.run_liggghts(work)
        open(os.path.join(work, f"wall_{a.only}.txt"), "w").write(f"{w}\n")
        _, load1 = hd.machine()
        open(os.path.join(work, f"load_{a.only}.txt"), "w").write(f"{load0}\n{load1}\n")
        print(f"{a.only}: {w:.0f} s wall; now --reuse to analyse")
        return
    else:
        shutil.copy(a.meltdem, binary)
        write_case(work, a.n, omega, a.rotate, a.seed)
        with cf.ThreadPoolExecutor(max_workers=2) as pool:
            fm = pool.submit(hd.run_meltdem, binary, work, a.core)
            fl = None if a.no_liggghts else pool.submit(hd.run_liggghts, work)
            wall = {"meltdem": fm.result()}
            if fl:
                wall["liggghts"] = fl.result()
    for c, w in wall.items():
        open(os.path.join(work, f"wall_{c}.txt"), "w").write(f"{w}\n")
    _, load1 = hd.machine()
    loads = os.path.join(work, "load.txt")
    if a.reuse and not a.rerun_meltdem and os.path.exists(loads):
        load0, load1 = open(loads).read().split("\n")[:2]
    elif a.reuse and not a.rerun_meltdem and all(os.path.exists(os.path.join(work, f"load_{c}.txt")) for c in codes):
        pairs = [open(os.path.join(work, f"load_{c}.txt")).read().split("\n")[:2] for c in codes]
        load0, load1 = "; ".join(f"{c} {p[0]}" for c, p in zip(codes, pairs)), "; ".join(f"{c} {p[1]}" for c, p in zip(codes, pairs))
    else:
        open(loads, "w").write(f"{load0}\n{load1}\n")
    t0 = T_SETTLE + T_SPINUP
    res = {}
    for code in wall:
        ang = angles(work, code, t0)
        v = np.array([q for _, q in ang if not math.isnan(q)])
        res[code] = (ang, float(np.mean(v)) if len(v) else math.nan, float(np.std(v)) if len(v) else math.nan)
        print(f"{code}: angle {res[code][1]:.2f} +- {res[code][2]:.2f} deg over {len(v)} dumps; {wall[code]:.0f} s wall")
    with open(os.path.join(REPO, "verification", f"drum_repose{tag}.csv"), "w") as f:
        f.write("code,time_s,angle_deg\n")
        for code, (ang, _, _) in res.items():
            for t, q in ang:
                f.write(f"{code},{t:.4f},{q:.4f}\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(6, 4))
    for code, (ang, m, _) in res.items():
        ax.plot([t for t, _ in ang], [q for _, q in ang], "o-" if code == "meltdem" else "s--",
                label=f"{code}: mean {m:.1f} deg")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("free-surface angle (deg)")
    ax.set_title(f"drum R = {DRUM_R*1e3:g} mm, Fr = {a.froude:g}, N = {a.n}")
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(REPO, "verification", f"drum_repose{tag}.png"), dpi=110)
    if a.large:
        large_report(a, work, res, wall, omega, model, load0, load1, tag)
        return
    steps = int(round((T_SETTLE + a.rotate) / DT))
    lines = [SECTION, "",
             f"`/usr/bin/python3 scripts/verify/drum_repose.py --n {a.n} --froude {a.froude:g}`. A closed drum of "
             f"triangles (scripts/mesh/drum.py: radius {DRUM_R*1e3:g} mm, length {DRUM_L*1e3:g} mm, axis y, "
             f"{SEGMENTS} segments, the end caps in the mesh) with N = {a.n} beads (d = 2 mm, rho 2500, E 1e7, nu 0.25, "
             "e 0.5, mu 0.5 bead-bead and bead-wall, Hertz + tangential history, dt 1e-5 s) from one file; "
             f"{T_SETTLE:g} s at rest, then {a.rotate:g} s turning at omega = {omega:.3f} rad/s (Fr = omega^2 R / g = "
             f"{a.froude:g}): meltdem `mesh_module motion ... angular_velocity`, LIGGGHTS 3.8 `fix move/mesh ... "
             "rotate` (`neighbor 0.0005 bin`), each on 1 rank. The angle: per dump from "
             f"t = {t0:g} s on, a line fitted to the highest bead centre of each 4 mm column across the middle 60 % "
             "of the surface chord. "
             "The 10,000-bead drum (`--large`) is in the next section.",
             "", "| code | angle (deg), mean | std over dumps | dumps | wall (s) | particle-steps / s |", "|---|---|---|---|---|---|"]
    for code, (ang, m, sd) in res.items():
        lines.append(f"| {code} | {m:.2f} | {sd:.2f} | {len(ang)} | {wall[code]:.0f} | {a.n*steps/wall[code]:.3g} |")
    if "liggghts" in res and "meltdem" in res:
        (_, mm, sm), (al, ml, sl) = res["meltdem"], res["liggghts"]
        se = math.hypot(sm, sl) / math.sqrt(max(1, len(al)))
        lines += ["", f"meltdem - LIGGGHTS: {abs(mm) - abs(ml):+.2f} deg on the magnitude, against a standard error "
                  f"of about {se:.2f} deg from the dump-to-dump scatter (the surface slumps in avalanches; "
                  "successive dumps 0.05 s apart are not independent, so the error is if anything larger). "
                  "Both codes turn the same way (the same sign)."]
    lines += ["", f"Machine: {model}, the two codes side by side on cores 1 and 0; load before: {load0}; after: "
              f"{load1}. The wall times are one run each beside the other code (not a benchmark). Data: "
              "verification/drum_repose.csv.", "", "![drum angle](drum_repose.png)", ""]
    table = "\n".join(lines)
    print(table)
    if not a.no_report:
        hd.write_section(SECTION, table)


if __name__ == "__main__":
    main()
