#!/usr/bin/env bash
# meltdem vs LIGGGHTS 3.8 (Debian package 'liggghts', for comparison only) on the same scene:
# the same initial beads (bed_deck.py), material, contact laws (Hertz + tangential history,
# particles and walls), dt = 1e-5, neighbour skin and P x 1 x 1 rank grid. Each launch
# settles, then times STEPS steps: meltdem's summary.json "runs", LIGGGHTS's
# "Loop time of X on P procs". Cases: mech, and heat (meltdem 'conduction_model liggghts' vs
# fix heat/gran/conduction, floor at 400 K). 1 and 2 ranks, codes alternating, REPS reps.
# Prints: code, case, N, ranks, median wall s, particle-steps/s, contacts per particle, peak
# RSS per rank, meltdem/LIGGGHTS speed; then the physics observables of both codes.
#   scripts/bench/compare_liggghts.sh      # N=20000, REPS=3, SETTLE=0.1, STEPS=2000
#   MELTDEM_MODE=separate ...              # meltdem mech and heat in separate launches
#                                          # (default same-run: settle, mech block, then
#                                          # enable_heat_transfer and the heat block)
source "$(dirname "$0")/common.sh"

N="${N:-20000}"; REPS="${REPS:-3}"; SETTLE="${SETTLE:-0.1}"; STEPS="${STEPS:-2000}"; RANKS="${RANKS:-1 2}"
MELTDEM_MODE="${MELTDEM_MODE:-same-run}"
case "$MELTDEM_MODE" in same-run|separate) ;; *) die "MELTDEM_MODE must be same-run or separate" ;; esac

bench_init compare_liggghts
need_gnu_time
if ! command -v liggghts >/dev/null; then
  note "installing LIGGGHTS (apt-get install liggghts)"
  sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends liggghts >"$WORK/apt.log" 2>&1 ||
    { $sudo apt-get update -q >>"$WORK/apt.log" 2>&1 &&
      DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends liggghts >>"$WORK/apt.log" 2>&1; } ||
    { tail -5 "$WORK/apt.log" >&2; die "could not install liggghts"; }
fi
command -v liggghts >/dev/null || die "no liggghts binary after the install (dpkg -L liggghts | grep bin)"
note "LIGGGHTS: $(command -v liggghts), package $(dpkg-query -W -f='${Version}' liggghts 2>/dev/null || echo '?')"
build_meltdem
machine_note

common_opts=(--settle "$SETTLE" --steps "$STEPS")
make_bed "$WORK/lig_mech" "$N" off "${common_opts[@]}"
make_bed "$WORK/lig_heat" "$N" liggghts "${common_opts[@]}"
if [ "$MELTDEM_MODE" = same-run ]; then
  make_bed "$WORK/md_both" "$N" liggghts --timed mech+heat "${common_opts[@]}"
  md_beds=(md_both)
else
  make_bed "$WORK/md_mech" "$N" off --timed mech "${common_opts[@]}"
  make_bed "$WORK/md_heat" "$N" liggghts --timed heat "${common_opts[@]}"
  md_beds=(md_mech md_heat)
fi
cmp -s "$WORK/lig_mech/particles.csv" "$WORK/${md_beds[0]}/particles.csv" || die "the two codes' initial beads differ"
note "N=$N, settle $SETTLE s then $STEPS timed steps; ranks: $RANKS; $REPS repetitions; meltdem mode $MELTDEM_MODE"

for rep in $(seq 1 "$REPS"); do
  for np in $RANKS; do
    for bed in "${md_beds[@]}"; do
      note "rep $rep/$REPS, $np rank(s): meltdem ($bed)"
      run="$WORK/run_${bed}_r${np}_rep${rep}"
      run_meltdem "$np" "$WORK/$bed" "$run" || die "meltdem failed (see above)"
      record code=meltdem ranks="$np" rep="$rep" dir="$run" bed="$WORK/$bed" launch="$run"
    done
    for bed in lig_mech lig_heat; do
      note "rep $rep/$REPS, $np rank(s): LIGGGHTS ($bed)"
      run="$WORK/run_${bed}_r${np}_rep${rep}"
      run_liggghts "$np" "$WORK/$bed" "$run" || die "liggghts failed (see above)"
      record code=liggghts ranks="$np" rep="$rep" dir="$run" bed="$WORK/$bed" launch="$run"
    done
  done
done

python3 "$BENCH_DIR/bench_util.py" compare "$RESULTS"
python3 "$BENCH_DIR/bench_util.py" physics "$RESULTS"
python3 "$BENCH_DIR/bench_util.py" warnings "$RESULTS"
machine_note
note "results: $RESULTS"
