#!/usr/bin/env bash
# rank_time.sh PREFIX CMD...: runs CMD under /usr/bin/time -v, writing PREFIX.RANK (the MPI
# rank from Open MPI's environment). Used by scripts/bench/common.sh for per-rank peak RSS.
set -euo pipefail
prefix="$1"; shift
rank="${OMPI_COMM_WORLD_RANK:-${PMI_RANK:-0}}"
exec /usr/bin/time -v -o "$prefix.$rank" "$@"
