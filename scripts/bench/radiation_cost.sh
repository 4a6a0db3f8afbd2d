#!/usr/bin/env bash
# CPU cost of radiation on the settled 20,000-bead benchmark bed, as CPU seconds (user +
# sys) rather than wall time, so that it holds on a loaded machine: each configuration runs
# from the same settled bed for STEPS + 200 and for 200 steps, and the difference is the
# cost of STEPS steps without the set-up (reading the bed, the view-factor table). Configs
# alternate within each repetition: no heat, conduction (batchelor), conduction and
# radiation at max_relative_radius 2.5 and 4 (emissivity 0.8; the default radiation_interval,
# 100 steps on this bed) and at 4 with radiation_interval 1 (rates every step). 1 rank,
# taskset -c 1 (CORE=N: core N, when core 1 is taken).
#   scripts/bench/radiation_cost.sh                      # REPS=2, STEPS=2000, N=20000
#   SETTLED=/path/settled.h5 MELTDEM_BIN=/path/meltdem scripts/bench/radiation_cost.sh
# Needs /usr/bin/python3 with h5py (the settled positions go through a CSV).
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
REPO="$(cd "$HERE/../.." && pwd)"
N="${N:-20000}"; REPS="${REPS:-2}"; STEPS="${STEPS:-2000}"
BIN="${MELTDEM_BIN:-$REPO/build/release/meltdem}"
WORK="$(mktemp -d /tmp/meltdem_radiation_cost.XXXXXX)"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "work folder: $WORK; binary: $BIN; $(lscpu | grep 'Model name' | sed 's/  */ /g'); load $(cut -d' ' -f1-3 /proc/loadavg)"
cd "$WORK"
python3 "$HERE/bed_deck.py" "$N" on --timed mech+heat --settle 0.1 --steps 1 --out bed > bed.log
if [ -z "${SETTLED:-}" ]; then
  # The bed deck up to its settling, then a restart file.
  awk '/^simulate time_steps/ {exit} {print}' bed/meltdem.in > bed/settle.in
  echo "write_restart settled.h5" >> bed/settle.in
  (cd bed && taskset -c 1 "$BIN" run settle.in --var px=1 --out ../settle --quiet)
  SETTLED="$WORK/settle/settled.h5"
fi
/usr/bin/python3 - "$SETTLED" "$STEPS" <<'EOF'
import sys
import h5py
import numpy as np
settled, steps = sys.argv[1], int(sys.argv[2])
with h5py.File(settled, "r") as f:
    g = f["particles"]
    order = np.argsort(g["id"][:])
    ids, x, v, r = (g[k][:][order] for k in ("id", "x", "v", "radius"))
x, v = x.reshape(-1, 3), v.reshape(-1, 3)
with open("settled.csv", "w") as f:
    f.write("id,x,y,z,vx,vy,vz,radius\n")
    for i in range(len(ids)):
        f.write("%d,%r,%r,%r,%r,%r,%r,%r\n" % (ids[i], *x[i], *v[i], r[i]))
src = open("bed/meltdem.in").read()
head = src[:src.index("enable_gravity")].replace("particles.csv", "settled.csv")
tail = "enable_gravity direction (0,0,-1) magnitude 9.81\nsimulation_timestep 1e-05\nwrite_to_terminal_timestep 1e9\n"
heat = "enable_heat_transfer initial_particle_temperature 300"
for name, h in [("mech", ""), ("batchelor", heat + "\n"),
                ("rad2.5", heat + " enable_radiation yes emissivity 0.8 max_relative_radius 2.5\n"),
                ("rad4", heat + " enable_radiation yes emissivity 0.8 max_relative_radius 4\n"),
                ("rad4every", heat + " enable_radiation yes emissivity 0.8 max_relative_radius 4 radiation_interval 1\n")]:
    for n in (200, steps + 200):
        open(f"{name}_{n}.in", "w").write(head + h + tail + f"simulate time_steps {n}\n")
EOF
for rep in $(seq 1 "$REPS"); do
  for name in mech batchelor rad2.5 rad4 rad4every; do
    for n in 200 $((STEPS + 200)); do
      /usr/bin/time -f "%U %S" -o t.txt taskset -c "${CORE:-1}" "$BIN" run "${name}_${n}.in" --var px=1 --out "out_${name}_${n}_$rep" --quiet > /dev/null
      echo "$rep $name $n $(cat t.txt)" >> cpu.txt
    done
  done
done
python3 - "$STEPS" <<'EOF'
import sys
from collections import defaultdict
steps = int(sys.argv[1])
cpu = defaultdict(dict)
for line in open("cpu.txt"):
    rep, name, n, u, s = line.split()
    cpu[(name, rep)][int(n)] = float(u) + float(s)
per = defaultdict(list)
for (name, rep), d in cpu.items():
    per[name].append(d[steps + 200] - d[200])
base = sorted(per["batchelor"])[len(per["batchelor"]) // 2]
mech = sorted(per["mech"])[len(per["mech"]) // 2]
print(f"CPU seconds of {steps} steps (each repetition; medians' differences):")
for name in ("mech", "batchelor", "rad2.5", "rad4", "rad4every"):
    v = sorted(per[name])
    med = v[len(v) // 2]
    extra = med - (base if name.startswith("rad") else mech)
    print(f"  {name:9s} {' '.join(f'{x:.2f}' for x in per[name])}  median {med:.2f}  "
          f"{'over conduction' if name.startswith('rad') else 'over no heat'} {extra:+.2f} s")
EOF
echo "load at the end $(cut -d' ' -f1-3 /proc/loadavg)"
