#!/usr/bin/env bash
# "Nothing is paid for what is not used": the same mechanical scene (bed_deck.py, no heat)
# with the default binary and with one built with -DMELTDEM_THERMAL=OFF (build/nothermal,
# configured and built here if missing). Both must agree bit for bit (summary checksum);
# the cost is compared two ways: callgrind instruction counts of the step loop (exact,
# repeatable on a loaded machine) and the median wall time of REPS alternating launches.
# Checks that enable_heat_transfer is refused by the OFF binary. Target: within 2 %.
#   scripts/bench/thermal_off.sh            # N=20000, 2000 steps, REPS=5, callgrind 50 steps
#   N=5000 STEPS=500 REPS=3 scripts/bench/thermal_off.sh
source "$(dirname "$0")/common.sh"

N="${N:-20000}"; STEPS="${STEPS:-2000}"; REPS="${REPS:-5}"; CG_STEPS="${CG_STEPS:-50}"; SETTLE="${SETTLE:-0.1}"

bench_init thermal_off
need_gnu_time
build_meltdem
OFF="$REPO/build/nothermal/meltdem"
if [ -z "${MELTDEM_OFF_BIN:-}" ]; then
  note "building $OFF (MELTDEM_THERMAL=OFF; log in $WORK/off.log)"
  { cmake -S "$REPO" -B "$REPO/build/nothermal" -G Ninja -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_CXX_FLAGS_RELEASE="-O3 -DNDEBUG" -DMELTDEM_THERMAL=OFF &&
    cmake --build "$REPO/build/nothermal" --target meltdem; } >"$WORK/off.log" 2>&1 ||
    { tail -20 "$WORK/off.log" >&2; die "the MELTDEM_THERMAL=OFF build failed"; }
else
  OFF="$MELTDEM_OFF_BIN"
fi
cp "$OFF" "$WORK/bin/meltdem_off"
ON="$MELTDEM"; OFF="$WORK/bin/meltdem_off"
machine_note

# The OFF binary refuses heat at the deck line.
make_bed "$WORK/heatbed" 200 liggghts --settle 0 --steps 1
if "$OFF" check "$WORK/heatbed/meltdem.in" >"$WORK/refusal.txt" 2>&1; then
  die "the OFF binary accepted enable_heat_transfer"
fi
grep -q "without the thermal module" "$WORK/refusal.txt" || { cat "$WORK/refusal.txt" >&2; die "no clear refusal"; }
note "OFF binary refuses heat: $(grep -m1 error "$WORK/refusal.txt")"

# A settled bed (LIGGGHTS, as compare.sh) when liggghts is there, else meltdem's own settle.
if command -v liggghts >/dev/null; then
  make_bed "$WORK/settle" "$N" off --settle "$SETTLE" --steps 0
  note "settling $N beads with LIGGGHTS (untimed)"
  run_liggghts 1 "$WORK/settle" "$WORK/settle_run" || die "the LIGGGHTS settle failed"
  from=(--from-dump "$WORK/settle_run/final.dump" --settle 0)
else
  from=(--settle "$SETTLE")
fi
make_bed "$WORK/bed" "$N" off "${from[@]}" --steps "$STEPS"
make_bed "$WORK/cgbed" "$N" off "${from[@]}" --steps "$CG_STEPS"

if command -v valgrind >/dev/null; then
  for v in on off; do
    bin="$ON"; [ $v = off ] && bin="$OFF"
    note "callgrind, $v, $CG_STEPS steps"
    (cd "$WORK/cgbed" && valgrind --tool=callgrind --callgrind-out-file="$WORK/cg_$v.out" \
       --toggle-collect='meltdem::StepLoop::runSteps*' "$bin" run meltdem.in --out "$WORK/cg_$v" --quiet \
       >"$WORK/cg_$v.log" 2>&1) || die "callgrind run failed ($WORK/cg_$v.log)"
    eval "ir_$v=$(sed -n 's/.*I *refs: *//p' "$WORK/cg_$v.log" | tr -d ,)"
  done
  note "instructions in the step loop: ON $ir_on, OFF $ir_off ($(python3 -c "print(f'{100*($ir_on/$ir_off-1):+.2f} %')"))"
fi

: >"$WORK/times.txt"
for rep in $(seq 1 "$REPS"); do
  for v in on off; do
    [ $((rep % 2)) -eq 0 ] && v=$([ $v = on ] && echo off || echo on)
    bin="$ON"; [ $v = off ] && bin="$OFF"
    run="$WORK/run_${v}_$rep"
    MELTDEM="$bin" run_meltdem 1 "$WORK/bed" "$run" || die "meltdem ($v) failed"
    python3 - "$run/out/summary.json" "$v" "$rep" >>"$WORK/times.txt" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))
print(sys.argv[2], sys.argv[3], s["runs"][-1]["wall_s"], s["checksum"])
PY
    note "rep $rep: $v $(tail -1 "$WORK/times.txt" | cut -d' ' -f3) s"
  done
done
python3 - "$WORK/times.txt" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
t = {v: [float(r[2]) for r in rows if r[0] == v] for v in ("on", "off")}
sums = {r[3] for r in rows}
on, off = statistics.median(t["on"]), statistics.median(t["off"])
print(f"median wall s of the timed block: ON {on:.3f} ({' '.join(f'{x:.3f}' for x in t['on'])}), "
      f"OFF {off:.3f} ({' '.join(f'{x:.3f}' for x in t['off'])}): ON/OFF - 1 = {100 * (on / off - 1):+.2f} %")
print("final states: " + ("bit-identical (one checksum)" if len(sums) == 1 else f"DIFFER: {sorted(sums)}"))
sys.exit(0 if len(sums) == 1 else 1)
PY
machine_note
