#!/usr/bin/env bash
# The bash completion of meltdem, driven as bash drives it: COMP_WORDS in, COMPREPLY out.
# Usage: completion.sh COMPLETION_SCRIPT MELTDEM_BINARY SCRATCH_DIR
set -euo pipefail
source "$1"
bin="$2"
scratch="$3"
rm -rf "$scratch" && mkdir -p "$scratch/decks" && cd "$scratch"
touch a.in b.h5 notes.txt
complete_words() {  # the words typed so far; prints the candidates sorted
  COMP_WORDS=("$@")
  COMP_CWORD=$(($# - 1))
  COMPREPLY=()
  _meltdem
  printf '%s\n' "${COMPREPLY[@]}" | sort | tr '\n' ' '
}
expect() {  # what, got
  [ "$2" = "$1" ] || { echo "expected '$1', got '$2'"; exit 1; }
}
expect "resume run " "$(complete_words "$bin" r)"
expect "a.in decks " "$(complete_words "$bin" run "")"
expect "b.h5 decks " "$(complete_words "$bin" resume "")"
expect "--out " "$(complete_words "$bin" run --o)"
expect "--allow-changed-files " "$(complete_words "$bin" resume --a)"
expect "mesh mesh_module " "$(complete_words "$bin" help mesh)"
expect "simulate simulation_domain simulation_timestep " "$(complete_words "$bin" help simul)"
echo "completion: ok"
