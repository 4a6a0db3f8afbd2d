#!/usr/bin/env bash
# Stability case 7: the deck parser under libFuzzer (clang, -fsanitize=fuzzer,address,undefined).
#   tests/stability/fuzz_deck.sh SOURCE_DIR BUILD_DIR [SECONDS]     (default 60; CTest runs 30)
# Builds BUILD_DIR/fuzz/deck_fuzzer from the parser sources with clang (only when a source
# changed), seeds it with the repo's decks and the regression inputs in
# tests/stability/fuzz/regressions, and runs it for SECONDS. Longer by hand:
#   MELTDEM_FUZZ_SECONDS=3600 tests/stability/fuzz_deck.sh . build/release
# A crash leaves BUILD_DIR/fuzz/crash-*; copy it to tests/stability/fuzz/regressions/ (it is
# then parsed by stability.BadInput.FuzzRegressions in every CI run) and fix the parser.
# Without clang and libFuzzer this test FAILS: scripts/setup.sh installs them.
set -euo pipefail
src="$(cd "${1:?source dir}" && pwd)"
build="$(mkdir -p "${2:?build dir}" && cd "$2" && pwd)"
seconds="${MELTDEM_FUZZ_SECONDS:-${3:-60}}"
out="$build/fuzz"
mkdir -p "$out/obj" "$out/corpus"

cxx=""
for c in clang++ clang++-19 clang++-18 clang++-17 clang++-16 clang++-15 clang++-14; do
  if command -v "$c" >/dev/null 2>&1; then cxx="$c"; break; fi
done
if [ -z "$cxx" ]; then
  echo "FAIL: no clang++ found; the deck fuzzer needs clang and libFuzzer (Debian: clang libclang-rt-14-dev; scripts/setup.sh installs them)" >&2
  exit 1
fi
flags=(-std=c++20 -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -I"$src/src" -isystem /usr/include/eigen3 -DOMPI_SKIP_MPICXX=1)
if ! echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' |
     "$cxx" -x c++ - -fsanitize=fuzzer -o "$out/probe" 2>"$out/probe.log"; then
  echo "FAIL: $cxx cannot link -fsanitize=fuzzer (install libclang-rt-14-dev or newer):" >&2
  cat "$out/probe.log" >&2
  exit 1
fi

# The parser and what it reads: the deck, its lexer and expressions, the command parsers and
# the particle CSV reader. No MPI, HDF5 or engine code is involved in parsing.
# The module src/deck depends on src/config and src/core only (CMakeLists.txt enforces it).
sources=("$src"/src/deck/*.cpp "$src"/tests/stability/fuzz/deck_fuzzer.cpp)
headers_newest=$(ls -t "$src"/src/deck/*.hpp "$src"/src/config/*.hpp "$src"/src/core/*.hpp | head -1)
objs=()
todo=()
for s in "${sources[@]}"; do
  o="$out/obj/$(basename "$s" .cpp).o"
  objs+=("$o")
  if [ ! -f "$o" ] || [ "$s" -nt "$o" ] || [ "$headers_newest" -nt "$o" ]; then todo+=("$s"); fi
done
start=$(date +%s)
if [ ${#todo[@]} -gt 0 ]; then
  printf '%s\n' "${todo[@]}" | xargs -P 2 -I{} sh -c '"$0" "$@" -c "{}" -o "'"$out"'/obj/$(basename "{}" .cpp).o"' "$cxx" "${flags[@]}"
  "$cxx" "${flags[@]}" "${objs[@]}" -o "$out/deck_fuzzer"
fi
echo "fuzz_deck: built with $cxx in $(( $(date +%s) - start )) s (${#todo[@]} of ${#sources[@]} sources recompiled)"

# Seeds: every deck of the repo, the regression inputs, and a dictionary of the decks' words.
seeds="$out/seeds"
rm -rf "$seeds" && mkdir -p "$seeds"
n=0
for f in "$src"/inputs/*.in "$src"/scripts/bench/*.in.template "$src"/tests/stability/fuzz/regressions/*; do
  [ -f "$f" ] || continue
  cp "$f" "$seeds/seed_$n" && n=$((n + 1))
done
cat "$src"/inputs/*.in | tr -c 'A-Za-z_' '\n' | grep -E '^[a-z_]{3,}$' | sort -u | sed 's/.*/"&"/' > "$out/deck.dict"
echo "fuzz_deck: $n seed decks, $(wc -l < "$out/deck.dict") dictionary words, $seconds s budget"

# No standard input (a deck may `include /dev/stdin`); -timeout turns a hang into a failure.
cd "$out"
set +e
./deck_fuzzer -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
  -dict="$out/deck.dict" -artifact_prefix="$out/" "$out/corpus" "$seeds" </dev/null 2>"$out/fuzz.log"
rc=$?
set -e
grep -E '^(#[0-9]+.*DONE|stat::number_of_executed_units|stat::peak_rss_mb)' "$out/fuzz.log" || true
if [ $rc -ne 0 ]; then
  tail -60 "$out/fuzz.log" >&2
  echo "FAIL: the deck fuzzer found a crash (rc $rc); the input is in $out/crash-* (or leak-/timeout-/oom-*)." >&2
  echo "Reproduce: $out/deck_fuzzer FILE; then add FILE to tests/stability/fuzz/regressions/ and fix the parser." >&2
  exit 1
fi
echo "fuzz_deck: no crash in $seconds s; corpus $(ls "$out/corpus" | wc -l) inputs"
