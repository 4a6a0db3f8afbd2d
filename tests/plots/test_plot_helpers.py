#!/usr/bin/python3
"""The plot helpers on logs they must read (plot_thermo.py, plot_scene.py, thermo_csv.py).

    test_plot_helpers.py MELTDEM SOURCE_DIR WORK_DIR

1. A deck that starts empty and charges glass beads with heat transfer on: its first log
   row has no temperatures (empty fields). The reader gives NaN there, the time column is
   step x dt as Python computes it (exact to the last bit, the log writes the shortest text
   of a double), the sidecar thermo.units gives the units docs/deck.md lists, and both plot
   helpers draw the log of the folder (exit 0, a PNG written).
2. A hand-written log: a comment line, an empty field, a continuation thermo_20.csv with
   other columns: rows follow in step order, a column a file lacks is NaN, and a column list
   (comma-separated) plots; a missing column is refused naming it.
Headless: matplotlib's Agg backend. A few seconds.
"""
import math
import os
import shutil
import subprocess
import sys

meltdem, source, work = sys.argv[1:4]
scripts = os.path.join(source, "scripts")
sys.path.insert(0, scripts)
from thermo_csv import read_log  # noqa: E402

DT = 1e-5
DECK = f"""\
simulation_domain low (-0.02,-0.02,0) high (0.02,0.02,0.04)
boundary_conditions x fixed y fixed z fixed
materials {{glass}}
material_properties glass density 2500 youngsModulus 5e6 poissonsRatio 0.25 &
    coefficientRestitution 0.5 coefficientFriction 0.5 thermalConductivity 1 thermalCapacity 800
enable_heat_transfer initial_particle_temperature 300 id heat
particle_template id bead material glass radius 0.002
particle_distribution id beads templates {{bead}} fractions {{1}}
region id inlet type block low (-0.01,-0.01,0.03) high (0.01,0.01,0.04)
insertion mode rate_in_region id feed region inlet particle_distribution beads particle_rate 2000 &
    insert_every_time 0.002 seed 3
enable_gravity
simulation_timestep {DT!r}
write_to_terminal_timestep 0.001
status_style {{time,step,particles,ke,id_heat.mean_temperature,id_heat.max_temperature,id_heat.energy_error,id_feed.inserted_mass}}
simulate time 0.01
"""
failures = []


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def run(args, **kw):
    return subprocess.run(args, capture_output=True, text=True, **kw)


shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
with open(os.path.join(work, "empty_start.in"), "w") as f:
    f.write(DECK)
out = os.path.join(work, "out")
r = run([meltdem, "run", "empty_start.in", "--quiet", "--out", out], cwd=work)
check(r.returncode == 0, f"the deck runs (exit {r.returncode}) {r.stdout[-400:]}{r.stderr[-400:]}")
log = read_log(out)
check(log.rows >= 10, f"{log.rows} rows")
check(log.data["particles"][0] == 0 and math.isnan(log.data["id_heat.mean_temperature"][0]),
      "the first row: no particles, the mean temperature an empty field (NaN)")
check(log.data["particles"][-1] > 0, f"beads charged: {log.data['particles'][-1]:g}")
bead = 2500 * 4 / 3 * math.pi * 0.002 ** 3
mass = log.data["id_feed.inserted_mass"][-1]
check(abs(mass / (log.data["particles"][-1] * bead) - 1) < 1e-12, f"charged mass {mass!r} = beads x {bead!r} kg (to rounding)")
steps = log.data["step"]
times = [s * DT for s in steps]
# The run's time is step / (1/dt) when 1/dt is whole (docs/outputs.md): 1e5 here.
exact = [s / 100000.0 for s in steps]
check(log.data["time"] == exact, f"time is step / 1e5 to the last bit: {log.data['time'][:3]} vs {exact[:3]}")
check(all(abs(a - b) <= 1e-15 * max(b, 1e-300) for a, b in zip(log.data["time"], times)), "and step x dt within 1 ulp")
with open(os.path.join(out, "thermo.csv")) as f:
    second = f.read().splitlines()[2]
check(second.startswith("0.001,100,"), f"shortest round-trip text: second row '{second[:40]}'")
want = {"time": "s", "step": "1", "particles": "1", "ke": "J", "id_heat.mean_temperature": "K",
        "id_heat.max_temperature": "K", "id_heat.energy_error": "1", "id_feed.inserted_mass": "kg"}
check(log.units == want, f"units from thermo.units: {log.units}")
check(log.columns == list(want), f"exactly the columns asked, in order: {log.columns}")

for script, extra in (("plot_thermo.py", []), ("plot_scene.py", [])):
    png = os.path.join(work, script.replace(".py", ".png"))
    r = run([sys.executable, os.path.join(scripts, script), out, "-o", png] + extra)
    check(r.returncode == 0 and os.path.getsize(png) > 1000, f"{script} on the folder: exit {r.returncode} {r.stderr[-300:]}")
    print(r.stdout.strip())
r = run([sys.executable, os.path.join(scripts, "plot_thermo.py"), out, "--list"])
check(r.returncode == 0 and "id_heat.mean_temperature\tK\tmean particle" in r.stdout, "--list prints units and meanings")

# 2. A hand-written log with a resume marker, an empty field and a continuation.
hand = os.path.join(work, "hand")
os.makedirs(hand)
with open(os.path.join(hand, "thermo.csv"), "w") as f:
    f.write("time,step,ke\n0,0,\n0.5,10,2.5\n# resumed from cp_10.h5 at step 10\n1,20,3\n")
with open(os.path.join(hand, "thermo_20.csv"), "w") as f:
    f.write("time,step,particles\n1,20,4\n1.5,30,5\n")
with open(os.path.join(hand, "thermo_3.csv"), "w") as f:
    f.write("time,step,particles\n0.1,3,1\n")
h = read_log(hand)
check(h.data["step"] == [0, 10, 20, 3, 20, 30], f"files in step order: {h.data['step']}")
check(math.isnan(h.data["ke"][0]) and h.data["ke"][2] == 3.0 and math.isnan(h.data["ke"][5]),
      "empty field and missing column are NaN")
png = os.path.join(work, "hand.png")
r = run([sys.executable, os.path.join(scripts, "plot_thermo.py"), hand, "ke,particles", "-o", png])
check(r.returncode == 0 and "2 panel(s)" in r.stdout, f"a column list: {r.stdout.strip()} {r.stderr[-200:]}")
r = run([sys.executable, os.path.join(scripts, "plot_thermo.py"), hand, "kee", "-o", png])
check(r.returncode != 0 and "no column kee" in r.stderr, f"a missing column named: {r.stderr.strip()}")
r = run([sys.executable, os.path.join(scripts, "plot_scene.py"), os.path.join(hand, "thermo.csv"), "-o", png])
check(r.returncode == 0, f"plot_scene on a log without heat: {r.stdout.strip()} {r.stderr[-200:]}")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
