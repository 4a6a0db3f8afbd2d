#!/usr/bin/env bash
# meltdem vs LIGGGHTS 3.8 (Debian package 'liggghts', installed if missing) on one scene
# description (bed_deck.py): glass beads r = 1 mm, rho 2500, E 5e6, nu 0.25, e 0.9, mu 0.5,
# Hertz + tangential history for particles and walls, gravity, floor + 4 frictional side walls,
# a bed about 20 diameters deep, dt = 1e-5, the same skin and a P x 1 x 1 rank grid in both.
# Per N, LIGGGHTS settles the lattice once (SETTLE s, untimed, not part of any timing) and dumps
# it; every timed launch of either code starts from that settled bed at rest and runs STEPS
# steps, timed by the code itself (meltdem summary.json "runs", LIGGGHTS "Loop time").
# Cases: mech, and heat (meltdem 'conduction_model liggghts' vs fix heat/gran/conduction: the
# LIGGGHTS formula on both, k = 1 W/(m K), floor at 400 K). Ranks 1 and 2; the codes alternate
# within every repetition. Prints per row: code, case, N, ranks, median wall s,
# particle-steps/s, contacts per particle, peak RSS per rank, meltdem/LIGGGHTS speed; then
# checks that both codes see the same contacts per particle (within 2 %).
#   scripts/bench/compare.sh                  # N = 20000 and 100000, 5 reps, 2000 steps
#   scripts/bench/compare.sh --quick          # N = 20000, 1 rep, 500 steps (development)
#   scripts/bench/compare.sh --reps 3 --n "20000" --ranks "1 2" --steps 2000 --settle 0.1
#   MELTDEM_BIN=/path/meltdem or BENCH_NO_BUILD=1: see common.sh
source "$(dirname "$0")/common.sh"

NS="20000 100000"; REPS=5; STEPS=2000; SETTLE=0.1; RANKS="1 2"; CASES="mech heat"
while [ $# -gt 0 ]; do
  case "$1" in
    --reps) REPS="$2"; shift 2 ;;
    --n) NS="$2"; shift 2 ;;
    --ranks) RANKS="$2"; shift 2 ;;
    --steps) STEPS="$2"; shift 2 ;;
    --settle) SETTLE="$2"; shift 2 ;;
    --cases) CASES="$2"; shift 2 ;;
    --quick) NS=20000; REPS=1; STEPS=500; shift ;;
    -h|--help) sed -n '2,20p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[ "$REPS" -ge 1 ] 2>/dev/null || die "--reps must be a positive integer"

bench_init compare
need_gnu_time
need_liggghts
build_meltdem
machine_note
maxrank=$(echo "$RANKS" | tr ' ' '\n' | sort -n | tail -1)
note "N: $NS; settle $SETTLE s once per N (LIGGGHTS, $maxrank rank(s), untimed), then $STEPS timed steps;" \
     "ranks: $RANKS; cases: $CASES; $REPS repetitions, codes alternating"

for n in $NS; do
  make_bed "$WORK/settle_$n" "$n" off --settle "$SETTLE" --steps 0
  note "N=$n: settling with LIGGGHTS on $maxrank rank(s) (untimed)"
  run_liggghts "$maxrank" "$WORK/settle_$n" "$WORK/settle_${n}_run" || die "the LIGGGHTS settle failed"
  dump="$WORK/settle_${n}_run/final.dump"
  for c in $CASES; do
    case "$c" in mech) h=off ;; heat) h=liggghts ;; *) die "unknown case '$c' (mech|heat)" ;; esac
    make_bed "$WORK/bed_${n}_$c" "$n" "$h" --from-dump "$dump" --settle 0 --steps "$STEPS"
  done
done

for rep in $(seq 1 "$REPS"); do
  for n in $NS; do
    for np in $RANKS; do
      for c in $CASES; do
        bed="$WORK/bed_${n}_$c"
        for code in meltdem liggghts; do
          # Alternate which code goes first, so neither always runs on the warmer machine.
          [ $((rep % 2)) -eq 0 ] && code=$([ "$code" = meltdem ] && echo liggghts || echo meltdem)
          note "rep $rep/$REPS, N=$n, $np rank(s), $c: $code"
          run="$WORK/run_${code}_${n}_${c}_r${np}_rep${rep}"
          "run_$code" "$np" "$bed" "$run" || die "$code failed (see above)"
          record code="$code" ranks="$np" rep="$rep" dir="$run" bed="$bed" launch="$run"
        done
      done
    done
  done
done

python3 "$BENCH_DIR/bench_util.py" compare "$RESULTS"
python3 "$BENCH_DIR/bench_util.py" physics "$RESULTS"
python3 "$BENCH_DIR/bench_util.py" warnings "$RESULTS"
machine_note
note "results: $RESULTS"
python3 "$BENCH_DIR/bench_util.py" contacts "$RESULTS" || die "the two codes do not see the same contacts per particle"
