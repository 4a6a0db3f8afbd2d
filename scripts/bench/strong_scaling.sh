#!/usr/bin/env bash
# Strong scaling of meltdem on a settled bed: 1 and 2 ranks, REPS launches each, alternating
# (1,2,1,2,...). Each launch settles the bed (simulate time SETTLE) and then runs STEPS
# timed steps; only the timed run (summary.json "runs"[1]) is reported. Prints a table.
# A benchmark, not a test: nothing is asserted about wall times.
#   scripts/bench/strong_scaling.sh            # N=20000, REPS=3, SETTLE=0.1, STEPS=2000
#   N=5000 REPS=2 RANKS="1 2" scripts/bench/strong_scaling.sh
#   BENCH_NO_BUILD=1 ...                       # use the existing build/release/meltdem
source "$(dirname "$0")/common.sh"

N="${N:-20000}"; REPS="${REPS:-3}"; SETTLE="${SETTLE:-0.1}"; STEPS="${STEPS:-2000}"; RANKS="${RANKS:-1 2}"

bench_init strong_scaling
need_gnu_time
build_meltdem
machine_note
note "bed: N=$N, settle $SETTLE s, then $STEPS timed steps; ranks: $RANKS; $REPS repetitions, alternating"
make_bed "$WORK/bed" "$N" off --timed mech --settle "$SETTLE" --steps "$STEPS"

for rep in $(seq 1 "$REPS"); do
  for np in $RANKS; do
    note "rep $rep/$REPS: meltdem on $np rank(s)"
    run="$WORK/run_r${np}_rep${rep}"
    run_meltdem "$np" "$WORK/bed" "$run" || die "meltdem failed (see above)"
    record code=meltdem ranks="$np" rep="$rep" dir="$run" bed="$WORK/bed"
  done
done

python3 "$BENCH_DIR/bench_util.py" scaling "$RESULTS"
python3 "$BENCH_DIR/bench_util.py" warnings "$RESULTS"
machine_note
note "results: $RESULTS"
