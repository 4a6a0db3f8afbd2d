#!/usr/bin/env bash
# The benchmark bed (bed_deck.py: glass beads r = 1 mm, floor + 4 side walls, Hertz + history)
# in three scenes: meltdem with five primitive planes, meltdem with a box of 12 STL triangles
# (scripts/mesh/box.py, the lid well above the bed), and LIGGGHTS 3.8 with the same STL box
# (fix mesh/surface + fix wall/gran ... mesh), the same particles, material, dt, skin, settle
# and timed steps. All on 1 rank pinned to one core (taskset -c CORE), the scenes one after
# the other, their order rotated every repetition, REPS times. Every run settles SETTLE s,
# then times STEPS steps in the same process; per scene the median of REPS runs of the timed
# part in particle-steps per second (meltdem: summary.json "runs"; LIGGGHTS: the "Loop time" of
# its timed run), and the CPU seconds (user + sys, GNU time) of each whole run (settle + timed)
# per particle-step, which a busy shared machine disturbs less than the wall clock. Ratios:
# mesh / planes, and LIGGGHTS / meltdem on the mesh box (per core, both clocks).
# LIGGGHTS gets the conditions of compare.sh and drum_mesh.sh: the settle runs in the same
# process as its timed run, so that its neighbour lists, contact histories and atom sort
# (every 1000 steps) are in their steady state; 'neighbor SKIN bin', 'neigh_modify delay 0'
# (the skin of meltdem, 0.5 mm unless --skin, the same rebuild rule); newton off, 'communicate single vel yes'; no
# dump; contact/atom is computed only after the timed run. Its simulation box is 2 mm larger
# than the STL box on every side (LIGGGHTS deletes mesh elements with nodes outside it).
# Same physics: the particle-particle contacts per particle at the end (meltdem summary.json
# "contacts_per_particle", LIGGGHTS compute contact/atom) are printed; exit 1 if the mesh box
# of the two codes differs by more than 5 %. The settle's own wall-clock ratio is printed too:
# the settle is most of a whole run, and the cost ratio depends on the contacts per bead.
#   scripts/bench/mesh_vs_planes.sh                     # N = 20000, settle 0.02 s, 1000 steps, 3 reps
#   scripts/bench/mesh_vs_planes.sh --n 5000 --reps 1   # quick
#   scripts/bench/mesh_vs_planes.sh --settle 0.1        # the settled bed (bed_deck.py's default settle)
#   scripts/bench/mesh_vs_planes.sh --skin 0.0002       # neighbour skin of both codes (m)
#   MELTDEM_BIN=/path/meltdem: that binary (else build/release/meltdem, BENCH_NO_BUILD=1 implied)
source "$(dirname "$0")/common.sh"

N=20000; REPS=3; STEPS=1000; SETTLE=0.02; CORE=1; SKIN=0.0005
while [ $# -gt 0 ]; do
  case "$1" in
    --n) N="$2"; shift 2 ;;
    --reps) REPS="$2"; shift 2 ;;
    --steps) STEPS="$2"; shift 2 ;;
    --settle) SETTLE="$2"; shift 2 ;;
    --core) CORE="$2"; shift 2 ;;
    --skin) SKIN="$2"; shift 2 ;;
    -h|--help) sed -n '2,28p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
command -v taskset >/dev/null || die "taskset is missing (util-linux)"
[ -x /usr/bin/time ] || die "GNU time is missing (apt-get install time)"

bench_init mesh
export BENCH_NO_BUILD=1
build_meltdem
need_liggghts
machine_note
note "N=$N, settle $SETTLE s, $STEPS timed steps, skin $SKIN m, $REPS repetitions, pinned to core $CORE"

make_bed "$WORK/planes" "$N" off --settle "$SETTLE" --steps "$STEPS" --skin "$SKIN"
mkdir -p "$WORK/mesh" "$WORK/liggghts"
side=$(python3 -c "import json;print(json.load(open('$WORK/planes/bed.json'))['side'])")
height=$(python3 -c "import json;print(json.load(open('$WORK/planes/bed.json'))['height'])")
# ASCII, which both codes read: the one file for both.
python3 "$REPO/scripts/mesh/box.py" --lo 0 0 0 --hi "$side" "$side" "$height" --ascii --out "$WORK/mesh/box.stl" 2>/dev/null
cp "$WORK/planes/particles.csv" "$WORK/mesh/"
# The five planes become one mesh (its lid at the top of the domain touches nothing).
awk -v stl="$WORK/mesh/box.stl" '
  /^primitive_wall/ { if (!done) { print "mesh id box file " stl " material glass"; done = 1 } next }
  { print }' "$WORK/planes/meltdem.in" >"$WORK/mesh/meltdem.in"
grep -q "^mesh id box" "$WORK/mesh/meltdem.in" || die "no primitive_wall lines to replace in meltdem.in"
# LIGGGHTS: bed_deck.py's deck with the five primitive walls replaced by the STL box, no dump.
cp "$WORK/mesh/box.stl" "$WORK/liggghts/"
awk '
  /^fix [a-z]+ +all wall\/gran .* primitive / {
    if (!done) { print "fix box all mesh/surface file box.stl type 1"
                 print "fix walls all wall/gran model hertz tangential history mesh n_meshes 1 meshes box"; done = 1 }
    next }
  /^dump |^undump / { next }
  { print }' "$WORK/planes/liggghts.in" >"$WORK/liggghts/liggghts.in"
grep -q "^fix walls all wall/gran .* mesh" "$WORK/liggghts/liggghts.in" || die "no primitive walls to replace in liggghts.in"
awk -v m=0.002 '$3 == "xlo" || $3 == "ylo" || $3 == "zlo" { printf "%.17g %.17g %s %s\n", $1 - m, $2 + m, $3, $4; next }
  { print }' "$WORK/planes/particles.data" >"$WORK/liggghts/particles.data"
total=$(python3 -c "import json;print(json.load(open('$WORK/planes/bed.json'))['settle_steps'] + $STEPS)")

declare -A RATE CPU CONT SETW
scenes=(planes mesh liggghts)
for rep in $(seq 1 "$REPS"); do
  for k in 0 1 2; do
    c=${scenes[$(( (rep - 1 + k) % 3 ))]}
    dir="$WORK/run_${c}_$rep"
    mkdir -p "$dir"
    if [ "$c" = liggghts ]; then
      (cd "$WORK/liggghts" && /usr/bin/time -f "%U %S" -o "$dir/cpu.txt" taskset -c "$CORE" liggghts -in liggghts.in -echo none -log "$dir/log.liggghts" >"$dir/log.txt" 2>&1) ||
        { tail -20 "$dir/log.txt" >&2; die "liggghts failed on the mesh box"; }
      read -r r cn sw < <(python3 - "$dir/log.liggghts" "$STEPS" "$N" <<'PY'
import re, sys
rx = re.compile(r"Loop time of ([0-9.eE+-]+) on \d+ procs for (\d+) steps with (\d+) atoms")
lines = open(sys.argv[1]).read().split("\n")
loops = [m for m in map(rx.match, lines) if m and int(m.group(2)) == int(sys.argv[2])]
if not loops or int(loops[-1].group(3)) != int(sys.argv[3]):
    sys.exit(f"{sys.argv[1]}: no timed 'Loop time' line with all {sys.argv[3]} atoms")
t = loops[-1]
k = max(i for i, l in enumerate(lines) if l.split()[:2] == ["Step", "Atoms"])
row = dict(zip(lines[k].split(), lines[k + 1].split()))
settle = [m for m in map(rx.match, lines) if m][0]  # the first run: the settle
print(int(t.group(2)) * int(t.group(3)) / float(t.group(1)), row["cnavg"], settle.group(1))
PY
      ) || die "could not read $dir/log.liggghts"
    else
      (cd "$WORK/$c" && /usr/bin/time -f "%U %S" -o "$dir/cpu.txt" taskset -c "$CORE" "$MELTDEM" run meltdem.in --var px=1 --out "$dir/out" --quiet >"$dir/log.txt" 2>&1) ||
        { tail -20 "$dir/log.txt" >&2; die "meltdem failed on the $c bed"; }
      read -r r cn sw < <(python3 -c "
import json
s = json.load(open('$dir/out/summary.json'))
assert s['particles'] == $N, f\"{s['particles']} particles left of $N\"
print(s['runs'][-1]['particle_steps_per_s'], s['runs'][-1]['contacts_per_particle'], s['runs'][0]['wall_s'])") || die "could not read $dir/out/summary.json"
    fi
    RATE[$c]="${RATE[$c]:-} $r"
    CONT[$c]="${CONT[$c]:-} $cn"
    SETW[$c]="${SETW[$c]:-} $sw"
    cpu=$(python3 -c "u,s=open('$dir/cpu.txt').read().split()[-2:];print((float(u)+float(s))/($N*$total)*1e6)")
    CPU[$c]="${CPU[$c]:-} $cpu"
    note "rep $rep $c: $r particle-steps/s (timed part, wall); $cpu CPU us per particle-step (whole run);" \
         "$cn contacts per particle; load $(cut -d' ' -f1-3 /proc/loadavg)"
  done
done
machine_note
python3 - "${RATE[planes]}" "${RATE[mesh]}" "${RATE[liggghts]}" "${CPU[planes]}" "${CPU[mesh]}" "${CPU[liggghts]}" \
  "${CONT[planes]}" "${CONT[mesh]}" "${CONT[liggghts]}" "${SETW[planes]}" "${SETW[mesh]}" "${SETW[liggghts]}" <<'PY'
import statistics, sys
p, m, l, cp, cm, cl, np_, nm, nl, sp, sm, sl = (statistics.median(float(v) for v in a.split()) for a in sys.argv[1:13])
print("wall clock, timed part:")
print(f"planes:          {p:.4g} particle-steps/s ({1e6 / p:.4f} us per particle-step)")
print(f"mesh:            {m:.4g} particle-steps/s ({1e6 / m:.4f} us per particle-step)")
print(f"LIGGGHTS mesh:   {l:.4g} particle-steps/s ({1e6 / l:.4f} us per particle-step)")
print(f"mesh / planes cost: {p / m:.3f}x (target <= 1.2x)")
print(f"LIGGGHTS / meltdem (mesh box) cost per core: {m / l:.3f}x (target >= 2x) [wall clock, timed part]")
print(f"settle part (wall, s): planes {sp:.3f}, mesh {sm:.3f}, LIGGGHTS mesh {sl:.3f}; LIGGGHTS / meltdem (mesh box) {sl / sm:.3f}x")
print(f"CPU per particle-step, whole run: planes {cp:.4f} us, mesh {cm:.4f} us, LIGGGHTS mesh {cl:.4f} us, "
      f"mesh / planes {cm / cp:.3f}x")
print(f"LIGGGHTS / meltdem (mesh box) cost per core: {cl / cm:.3f}x (target >= 2x) [CPU time, whole run]")
d = nl / nm - 1
print(f"contacts per particle at the end (particle-particle, medians): planes {np_:.4f}, mesh {nm:.4f}, "
      f"LIGGGHTS mesh {nl:.4f}; LIGGGHTS / meltdem mesh {d:+.2%}")
if abs(d) > 0.05:
    sys.exit("the two codes do not simulate the same bed: contacts per particle differ by more than 5 %")
PY
