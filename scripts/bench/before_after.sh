#!/usr/bin/env bash
# Two meltdem binaries on the same 20,000-bead bed (an FCC packing at 1e-6 overlap, so every
# run starts from the same contacts with no settling), mechanical and with heat conduction,
# on 1 rank (pinned to core 1 with taskset) and 2 ranks (mpirun), the binaries alternating
# within every repetition. Prints per row the median wall time of the timed steps (as each
# run's summary.json reports it) and new/old; a refactor that must not slow meltdem down
# shows ratios within the noise of repeated rows.
#   scripts/bench/before_after.sh OLD_BIN NEW_BIN [REPS] [STEPS]
set -euo pipefail
old="$1"; new="$2"; reps="${3:-3}"; steps="${4:-1000}"
here="$(cd "$(dirname "$0")" && pwd)"
py=/usr/bin/python3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
lscpu | grep -E "Model name|^CPU\(s\)|^CPU family|^Model:" | sed 's/^/# /'
echo "# $(date -u +%FT%TZ), $reps repetitions, $steps steps, 20,000 beads"
"$py" "$here/bed_deck.py" 20000 off --fcc 1e-6 --settle 0 --steps "$steps" --out "$work/mech" >/dev/null
"$py" "$here/bed_deck.py" 20000 liggghts --fcc 1e-6 --settle 0 --steps "$steps" --out "$work/heat" >/dev/null
wall() {  # summary.json -> wall seconds of the last simulate
  "$py" -c 'import json,sys; print(json.load(open(sys.argv[1]))["runs"][-1]["wall_s"])' "$1"
}
runone() {  # bin case ranks out
  local bin="$1" case="$2" ranks="$3" out="$4"
  if [ "$ranks" = 1 ]; then
    (cd "$work/$case" && taskset -c 1 "$bin" run meltdem.in --var px=1 --out "$out" >"$out.log" 2>&1)
  else
    (cd "$work/$case" && mpirun --allow-run-as-root --oversubscribe -np "$ranks" "$bin" run meltdem.in --var px="$ranks" --out "$out" >"$out.log" 2>&1)
  fi
  wall "$out/summary.json"
}
printf "%-5s %-5s %10s %10s %8s\n" case ranks old_s new_s new/old
for case in mech heat; do
  for ranks in 1 2; do
    to=(); tn=()
    for r in $(seq "$reps"); do
      to+=("$(runone "$old" "$case" "$ranks" "$work/o_${case}_${ranks}_$r")")
      tn+=("$(runone "$new" "$case" "$ranks" "$work/n_${case}_${ranks}_$r")")
    done
    "$py" - "$case" "$ranks" "${to[*]}" "${tn[*]}" <<'PY'
import statistics, sys
case, ranks, o, n = sys.argv[1], sys.argv[2], list(map(float, sys.argv[3].split())), list(map(float, sys.argv[4].split()))
mo, mn = statistics.median(o), statistics.median(n)
print(f"{case:5s} {ranks:5s} {mo:10.3f} {mn:10.3f} {mn / mo:8.3f}   (old {o}, new {n})")
PY
  done
done
