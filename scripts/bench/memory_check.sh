#!/usr/bin/env bash
# Memory check: N = 1,000,000 beads (the bed_deck.py scene) with heat transfer and the shell
# model with 10 shells, STEPS steps; peak RSS per rank from /usr/bin/time -v against the 2 GB
# target (the whole run: setup, neighbour lists, steps). The start is a face-centred cubic
# packing with FCC m overlap (default 1e-6: 0.1 % of the radius), so every inner bead has 12
# contacts and 12 list partners: contact storage at or above any settled bed's (about 4.6
# contacts and 9 list partners per bead), without settling a million beads first.
# FCC=lattice starts from bed_deck.py's gapped lattice instead (no contacts, a lower bound).
#   scripts/bench/memory_check.sh                 # N=1000000, STEPS=20, RANKS="1", FCC=1e-6
#   N=200000 RANKS="1 2" scripts/bench/memory_check.sh
source "$(dirname "$0")/common.sh"

N="${N:-1000000}"; STEPS="${STEPS:-20}"; RANKS="${RANKS:-1}"; SHELLS="${SHELLS:-10}"; LIMIT_MIB="${LIMIT_MIB:-2048}"; FCC="${FCC:-1e-6}"

bench_init memory
need_gnu_time
build_meltdem
machine_note
start=(); [ "$FCC" != lattice ] && start=(--fcc "$FCC")
make_bed "$WORK/bed" "$N" on --shells "$SHELLS" --settle 0 --steps "$STEPS" "${start[@]}"
status=0
for np in $RANKS; do
  run="$WORK/run_r$np"
  note "$N beads ($([ "$FCC" = lattice ] && echo "gapped lattice" || echo "FCC, overlap $FCC m")), heat with $SHELLS shells, $STEPS steps on $np rank(s)"
  run_meltdem "$np" "$WORK/bed" "$run" || die "meltdem failed (see above)"
  total=0; peak=0
  for f in "$run"/time.*; do
    kb=$(sed -n 's/.*Maximum resident set size (kbytes): //p' "$f")
    total=$((total + kb)); [ "$kb" -gt "$peak" ] && peak=$kb
  done
  verdict="fits"; [ $((total / 1024)) -gt "$LIMIT_MIB" ] && { verdict="does NOT fit"; status=1; }
  note "peak RSS on $np rank(s): largest rank $((peak / 1024)) MiB, all ranks $((total / 1024)) MiB" \
       "($((total * 1024 / N)) B per particle): $verdict in $LIMIT_MIB MiB"
  python3 - "$run" <<'PY'
import json, sys
d = json.load(open(sys.argv[1] + "/out/summary.json"))
print(f"  contacts per particle at the end: {d['runs'][-1]['contacts_per_particle']:.2f}")
PY
done
machine_note
exit $status
