# Sourced by the scripts in scripts/bench/: build, binary snapshot, MPI launch with a
# per-rank /usr/bin/time -v, and a results folder under /tmp. Not meant to be run.
# shellcheck shell=bash
set -euo pipefail

BENCH_DIR="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
REPO="$(cd "$BENCH_DIR/../.." && pwd)"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# --bind-to none: the machine is shared, so let the scheduler move a rank off a busy core
# (the same for both codes).
MPIRUN=(mpirun --oversubscribe --bind-to none)
# 1-rank runs of every code are pinned to one core (the same core for all), so that a 1-rank
# figure does not depend on where the scheduler happened to put the process.
PIN_CPU="${BENCH_PIN_CPU:-1}"

die() { echo "$(basename "$0"): error: $*" >&2; exit 1; }
note() { echo "[$(date +%H:%M:%S)] $*"; }

# bench_init NAME: makes WORK (a fresh folder under /tmp, kept afterwards) and RESULTS.
bench_init() {
  command -v python3 >/dev/null || die "python3 is required"
  command -v mpirun >/dev/null || die "mpirun is missing (scripts/setup.sh installs openmpi-bin)"
  WORK="$(mktemp -d "/tmp/meltdem_bench_$1.XXXXXX")"
  RESULTS="$WORK/results.jsonl"
  : >"$RESULTS"
  note "work folder: $WORK (kept; logs of every run are there)"
}

# need_gnu_time: /usr/bin/time -v gives the peak RSS ("Maximum resident set size").
need_gnu_time() {
  if [ ! -x /usr/bin/time ]; then
    note "installing GNU time (apt-get install time)"
    local sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends time >/dev/null ||
      die "could not install GNU time"
  fi
}

# need_liggghts: Debian's LIGGGHTS 3.8 (apt-get install liggghts) unless it is on PATH.
need_liggghts() {
  if ! command -v liggghts >/dev/null; then
    note "installing LIGGGHTS (apt-get install liggghts)"
    local sudo=""; [ "$(id -u)" -ne 0 ] && sudo="sudo"
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends liggghts >"$WORK/apt.log" 2>&1 ||
      { $sudo apt-get update -q >>"$WORK/apt.log" 2>&1 &&
        DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends liggghts >>"$WORK/apt.log" 2>&1; } ||
      { tail -5 "$WORK/apt.log" >&2; die "could not install liggghts"; }
  fi
  command -v liggghts >/dev/null || die "no liggghts binary after the install (dpkg -L liggghts | grep bin)"
  note "LIGGGHTS: $(command -v liggghts), package $(dpkg-query -W -f='${Version}' liggghts 2>/dev/null || echo '?')"
}

# build_meltdem: scripts/setup.sh (installs what is missing; ninja rebuilds only if sources
# changed), then copies the binary into WORK so that a concurrent rebuild cannot change it
# under the benchmark. BENCH_NO_BUILD=1 skips setup.sh when build/release/meltdem exists;
# MELTDEM_BIN=PATH benchmarks that binary instead (no build), e.g. one snapshot for all scripts.
build_meltdem() {
  local src="$REPO/build/release/meltdem"
  if [ -n "${MELTDEM_BIN:-}" ]; then
    [ -x "$MELTDEM_BIN" ] || die "MELTDEM_BIN=$MELTDEM_BIN is not an executable"
    src="$MELTDEM_BIN"
    note "MELTDEM_BIN: using $MELTDEM_BIN (no build)"
  elif [ "${BENCH_NO_BUILD:-0}" = 1 ] && [ -x "$REPO/build/release/meltdem" ]; then
    note "BENCH_NO_BUILD=1: using the existing build/release/meltdem"
  else
    note "building (scripts/setup.sh; log in $WORK/setup.log)"
    "$REPO/scripts/setup.sh" >"$WORK/setup.log" 2>&1 || { tail -20 "$WORK/setup.log" >&2; die "scripts/setup.sh failed"; }
  fi
  [ -x "$src" ] || die "no $src after the build"
  mkdir -p "$WORK/bin"
  cp "$src" "$WORK/bin/meltdem"
  MELTDEM="$WORK/bin/meltdem"
  note "meltdem: $("$MELTDEM" version | head -1) (snapshot $MELTDEM)"
}

# make_bed DIR N HEAT [bed_deck.py options...]
make_bed() {
  local dir="$1"; shift
  python3 "$BENCH_DIR/bed_deck.py" "$1" "$2" --out "$dir" "${@:3}" >"$dir.gen.log" ||
    { cat "$dir.gen.log" >&2; die "bed_deck.py failed"; }
  sed 's/^/  /' "$dir.gen.log"
}

# launch NP RUNDIR CMD...: runs CMD on NP ranks inside RUNDIR (NP = 1: pinned to PIN_CPU), each rank under
# /usr/bin/time -v (RUNDIR/time.RANK); stdout+stderr in RUNDIR/log.txt. Returns CMD's status.
launch() {
  local np="$1" dir="$2"; shift 2
  mkdir -p "$dir"
  local rc=0
  local pin=()
  [ "$np" -eq 1 ] && pin=(taskset -c "$PIN_CPU")
  (cd "$dir" && "${pin[@]}" "${MPIRUN[@]}" -np "$np" "$BENCH_DIR/rank_time.sh" "$dir/time" "$@" >"$dir/log.txt" 2>&1) || rc=$?
  return $rc
}

# run_meltdem NP BEDDIR RUNDIR: meltdem on the bed deck, P x 1 x 1 ranks.
run_meltdem() {
  local np="$1" bed="$2" dir="$3" rc=0
  launch "$np" "$dir" "$MELTDEM" run "$bed/meltdem.in" --var "px=$np" --out "$dir/out" --quiet || rc=$?
  if [ $rc -ne 0 ]; then
    echo "---- meltdem failed (exit $rc) on $np rank(s): $dir/log.txt" >&2
    tail -20 "$dir/log.txt" >&2
    return $rc
  fi
}

# run_liggghts NP BEDDIR RUNDIR
run_liggghts() {
  local np="$1" bed="$2" dir="$3" rc=0
  mkdir -p "$dir"
  cp "$bed/liggghts.in" "$bed/particles.data" "$dir/"
  launch "$np" "$dir" liggghts -in liggghts.in -log "$dir/log.liggghts" || rc=$?
  if [ $rc -ne 0 ]; then
    echo "---- liggghts failed (exit $rc) on $np rank(s): $dir/log.txt" >&2
    tail -20 "$dir/log.txt" >&2
    return $rc
  fi
}

# record KEY=VALUE... : parses a finished run into one line of RESULTS
record() { python3 "$BENCH_DIR/bench_util.py" record "$RESULTS" "$@"; }

# cpu_name: the lscpu model name with the CPU family, model and widest SIMD. A virtual
# machine may report only "AMD EPYC" for parts as different as Zen 3 and Zen 5 (family 25
# and 26), which run the same binary at different speeds.
cpu_name() {
  local fam mod simd=SSE2
  fam=$(lscpu | sed -n 's/^CPU family: *//p' | head -1)
  mod=$(lscpu | sed -n 's/^Model: *//p' | head -1)
  grep -qw avx2 /proc/cpuinfo && simd=AVX2
  grep -qw avx512f /proc/cpuinfo && simd=AVX-512
  echo "$(lscpu | sed -n 's/^Model name: *//p' | head -1) (family $fam model $mod, $simd)"
}

machine_note() {
  note "machine: $(cpu_name), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg)"
}
