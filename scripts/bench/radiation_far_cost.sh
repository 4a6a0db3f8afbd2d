#!/usr/bin/env bash
# What radiation's far field costs on inputs/radiating_bed.in (2,000 beads settling onto a
# hot floor, 0.5 s): CPU seconds (user + sys) and wall seconds of the whole run for
#   base   a meltdem without the far field (BASE_BIN: walls as half of the view within the
#          cutoff gap, the rest the surroundings; build one from an earlier commit),
#   rays0  this meltdem with radiation_rays 0 (no far field: the same near field),
#   far    this meltdem with the default far field (radiation_rays 64),
# alternating within each repetition, 1 rank pinned to one core (CORE, default 1), and the
# medians of the ratios far / base and far / rays0.
#   BASE_BIN=/path/old/meltdem scripts/bench/radiation_far_cost.sh          # REPS=3
#   REPS=5 T_END=0.2 MELTDEM_BIN=/path/meltdem BASE_BIN=... scripts/bench/radiation_far_cost.sh
set -euo pipefail
HERE="$(cd "$(dirname "$0")" && pwd)"
REPO="$(cd "$HERE/../.." && pwd)"
REPS="${REPS:-3}"; T_END="${T_END:-0.5}"; CORE="${CORE:-1}"
BIN="${MELTDEM_BIN:-$REPO/build/release/meltdem}"
BASE="${BASE_BIN:-}"
WORK="$(mktemp -d /tmp/meltdem_far_cost.XXXXXX)"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
echo "work folder: $WORK; binary: $BIN; base: ${BASE:-none}; $(lscpu | grep 'Model name' | sed 's/  */ /g'); load $(cut -d' ' -f1-3 /proc/loadavg)"
cd "$WORK"
sed 's/enable_radiation yes/enable_radiation yes radiation_rays ${rays}/' "$REPO/inputs/radiating_bed.in" > bed.in
configs=(rays0 far)
[ -n "$BASE" ] && configs=(base "${configs[@]}")
for rep in $(seq 1 "$REPS"); do
  for c in "${configs[@]}"; do
    case $c in
      base) cmd=("$BASE" run "$REPO/inputs/radiating_bed.in" --var t_end="$T_END") ;;
      rays0) cmd=("$BIN" run bed.in --var rays=0 --var t_end="$T_END") ;;
      far) cmd=("$BIN" run bed.in --var rays=64 --var t_end="$T_END") ;;
    esac
    /usr/bin/time -f "%U %S %e" -o t.txt taskset -c "$CORE" "${cmd[@]}" --out "out_${c}_$rep" --quiet > /dev/null
    echo "$rep $c $(cat t.txt)" >> times.txt
    echo "rep $rep $c: $(cat t.txt) (user sys wall)"
  done
done
/usr/bin/python3 - <<'PY'
import statistics as st
rows = [l.split() for l in open("times.txt")]
t = {}
for rep, c, u, s, w in rows:
    t.setdefault(c, {})[rep] = (float(u) + float(s), float(w))
def med(c, k): return st.median(v[k] for v in t[c].values())
print("| configuration | CPU s (median) | wall s (median) |")
print("|---|---:|---:|")
for c in t: print(f"| {c} | {med(c, 0):.2f} | {med(c, 1):.2f} |")
for ref in ("base", "rays0"):
    if ref in t:
        r = [t["far"][k][0] / t[ref][k][0] for k in t["far"]]
        w = [t["far"][k][1] / t[ref][k][1] for k in t["far"]]
        print(f"far / {ref}: CPU {st.median(r):.3f}x (runs {', '.join(f'{x:.3f}' for x in r)}), wall {st.median(w):.3f}x")
PY
