#!/usr/bin/env bash
# meltdem vs LIGGGHTS 3.8 (Debian package 'liggghts', installed if missing) on one scene
# description (bed_deck.py): glass beads r = 1 mm, rho 2500, E 5e6, nu 0.25, e 0.9, mu 0.5,
# Hertz + tangential history for particles and walls, gravity, floor + 4 frictional side walls,
# a bed about 20 diameters deep, dt = 1e-5 and a P x 1 x 1 rank grid in both.
# Per N, LIGGGHTS settles the lattice once (SETTLE s, untimed) and dumps it; every launch of
# either code starts from that settled bed at rest, runs WARMUP untimed steps in the same
# process (neighbour lists, contact histories, LIGGGHTS's atom sort in their steady state),
# then STEPS timed steps, timed by the code itself (meltdem summary.json "runs", LIGGGHTS
# "Loop time" of the timed run only).
# Skin: a sweep over SKINS (fractions of the radius, the same values for both codes) with
# SWEEP_REPS repetitions picks each code's own fastest skin per row (case, N, ranks); then
# REPS repetitions at those skins give the table. Cases: mech, and heat (meltdem
# 'conduction_model liggghts' vs fix heat/gran/conduction: the same formula, k = 1 W/(m K),
# the floor held at 400 K in both, the side walls adiabatic in both). 1-rank runs of both
# codes are pinned with 'taskset -c 1'; both codes are launched by the same mpirun line.
# The codes alternate in every repetition (which goes first alternates too); `uptime` is
# printed before every run and its load kept with the run. Prints the sweep, the table with
# each run's wall time and spread, the equal-contacts check (exit 1 unless within 2 %), and
# the README table (markdown) with the lscpu model name.
#   scripts/bench/compare.sh                  # N = 20000 and 100000, ranks 1 2, 5 skins, 3 reps
#   scripts/bench/compare.sh --quick          # N = 20000, 1 rank, skins 0.2 0.5, 1 rep, 500 steps
#   scripts/bench/compare.sh --reps 3 --sweep-reps 1 --n "20000" --ranks "1 2" --steps 2000 \
#       --warmup 1000 --skins "0.1 0.2 0.3 0.4 0.5" --cases "mech heat" --settle 0.1
#   MELTDEM_BIN=/path/meltdem or BENCH_NO_BUILD=1: see common.sh
source "$(dirname "$0")/common.sh"

NS="20000 100000"; REPS=3; SWEEP_REPS=1; STEPS=2000; WARMUP=1000; SETTLE=0.1; RANKS="1 2"; CASES="mech heat"
SKINS="0.1 0.2 0.3 0.4 0.5"
while [ $# -gt 0 ]; do
  case "$1" in
    --reps) REPS="$2"; shift 2 ;;
    --sweep-reps) SWEEP_REPS="$2"; shift 2 ;;
    --n) NS="$2"; shift 2 ;;
    --ranks) RANKS="$2"; shift 2 ;;
    --steps) STEPS="$2"; shift 2 ;;
    --warmup) WARMUP="$2"; shift 2 ;;
    --skins) SKINS="$2"; shift 2 ;;
    --settle) SETTLE="$2"; shift 2 ;;
    --cases) CASES="$2"; shift 2 ;;
    --quick) NS=20000; RANKS=1; REPS=1; SWEEP_REPS=1; STEPS=500; SKINS="0.2 0.5"; shift ;;
    -h|--help) sed -n '2,27p' "$0"; exit 0 ;;
    *) die "unknown option '$1' (see --help)" ;;
  esac
done
[ "$REPS" -ge 1 ] 2>/dev/null || die "--reps must be a positive integer"
[ "$SWEEP_REPS" -ge 1 ] 2>/dev/null || die "--sweep-reps must be a positive integer"
[ "$WARMUP" -ge 1000 ] 2>/dev/null || die "--warmup must be at least 1000 steps (LIGGGHTS sorts atoms every 1000 steps)"

R_BEAD=0.001  # bed_deck.py's radius (m): the skins are fractions of it
bench_init compare
need_gnu_time
need_liggghts
build_meltdem
machine_note
MACHINE="$(cpu_name), $(nproc) cores, $(free -g | awk '/^Mem:/{print $2}') GiB"
maxrank=$(echo "$RANKS" | tr ' ' '\n' | sort -n | tail -1)
note "N: $NS; settle $SETTLE s once per N (LIGGGHTS, $maxrank rank(s), untimed); every launch: $WARMUP untimed" \
     "warm-up steps, then $STEPS timed steps; ranks: $RANKS; cases: $CASES"
note "skin sweep: $SKINS x r ($SWEEP_REPS repetition(s)), then $REPS repetitions at each code's fastest skin; codes alternating"
note "settings, both codes: dt 1e-5 s, P x 1 x 1 ranks, the same skin values, 1 rank pinned 'taskset -c $PIN_CPU'," \
     "launched as '${MPIRUN[*]} -np P'"
note "  meltdem: 'neighbor_skin S' (rebuild when a particle moved S/2, the list holds pairs within 2r + S)," \
     "heat: enable_heat_transfer conduction_model liggghts, floor 'temperature 400'"
note "  LIGGGHTS: 'neighbor S bin', 'neigh_modify delay 0' (every 1, check yes: the same S/2 rule), newton off," \
     "'communicate single vel yes', atom sort every 1000 steps (default); heat: fix heat/gran/conduction," \
     "floor 'temperature 400'"

for n in $NS; do
  make_bed "$WORK/settle_$n" "$n" off --settle "$SETTLE" --steps 0
  note "N=$n: settling with LIGGGHTS on $maxrank rank(s) (untimed)"
  run_liggghts "$maxrank" "$WORK/settle_$n" "$WORK/settle_${n}_run" || die "the LIGGGHTS settle failed"
  dump="$WORK/settle_${n}_run/final.dump"
  for c in $CASES; do
    case "$c" in mech) h=off ;; heat) h=liggghts ;; *) die "unknown case '$c' (mech|heat)" ;; esac
    for sk in $SKINS; do
      make_bed "$WORK/bed_${n}_${c}_s$sk" "$n" "$h" --from-dump "$dump" --settle 0 --warmup "$WARMUP" \
        --steps "$STEPS" --skin "$(python3 -c "print(repr($sk * $R_BEAD))")"
    done
  done
done

# one_run STAGE REP N NP CASE SKIN CODE RESULTS
one_run() {
  local stage="$1" rep="$2" n="$3" np="$4" c="$5" sk="$6" code="$7" res="$8"
  local bed="$WORK/bed_${n}_${c}_s$sk" run="$WORK/${stage}_${code}_${n}_${c}_r${np}_s${sk}_rep${rep}"
  note "$stage rep $rep, N=$n, $np rank(s), $c, skin $sk r: $code; uptime:$(uptime)"
  local load; load=$(cut -d' ' -f1 /proc/loadavg)
  "run_$code" "$np" "$bed" "$run" || die "$code failed (see above)"
  python3 "$BENCH_DIR/bench_util.py" record "$res" code="$code" ranks="$np" rep="$rep" dir="$run" bed="$bed" \
    launch="$run" stage="$stage" load_before="$load"
}
codes_for() {  # alternate which code goes first, so neither always runs on the warmer machine
  [ $(($1 % 2)) -eq 1 ] && echo "meltdem liggghts" || echo "liggghts meltdem"
}

SWEEP="$WORK/sweep.jsonl"; : >"$SWEEP"
k=0
for rep in $(seq 1 "$SWEEP_REPS"); do
  for n in $NS; do for np in $RANKS; do for c in $CASES; do for sk in $SKINS; do
    k=$((k + 1))
    for code in $(codes_for "$k"); do one_run sweep "$rep" "$n" "$np" "$c" "$sk" "$code" "$SWEEP"; done
  done; done; done; done
done
python3 "$BENCH_DIR/bench_util.py" sweep "$SWEEP"

for rep in $(seq 1 "$REPS"); do
  for n in $NS; do for np in $RANKS; do for c in $CASES; do
    case "$c" in mech) case_name=mech ;; heat) case_name=heat:liggghts ;; esac
    k=$((k + 1))
    for code in $(codes_for "$k"); do
      best=$(python3 "$BENCH_DIR/bench_util.py" bestskin "$SWEEP" "$code" "$case_name" "$n" "$np")
      sk=$(python3 -c "print(f'{$best / $R_BEAD:g}')")
      one_run timed "$rep" "$n" "$np" "$c" "$sk" "$code" "$RESULTS"
    done
  done; done; done
done

python3 "$BENCH_DIR/bench_util.py" sweep "$SWEEP"
python3 "$BENCH_DIR/bench_util.py" compare "$RESULTS"
python3 "$BENCH_DIR/bench_util.py" physics "$RESULTS"
python3 "$BENCH_DIR/bench_util.py" warnings "$RESULTS"
machine_note
note "results: $RESULTS (sweep: $SWEEP)"
python3 "$BENCH_DIR/bench_util.py" readme "$RESULTS" "$MACHINE, $(date -u '+%Y-%m-%d %H:%M UTC'), meltdem $("$MELTDEM" version | head -1)"
python3 "$BENCH_DIR/bench_util.py" contacts "$RESULTS" || die "the two codes do not see the same contacts per particle"
