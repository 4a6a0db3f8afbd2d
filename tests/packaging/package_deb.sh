#!/usr/bin/env bash
# The Debian package of this build (cpack -G DEB), unpacked into a scratch root: its control
# file names the MPI and HDF5 runtime it needs, its docs, licence, man page and bash
# completion are in place, and its meltdem runs an installed example deck to the end.
# Usage: package_deb.sh BUILD_DIR SCRATCH_DIR
set -euo pipefail
build="$1"
scratch="$2"
rm -rf "$scratch"
mkdir -p "$scratch"
(cd "$build" && cpack -G DEB -B "$scratch/pkg" >"$scratch/cpack.log")
deb=$(ls "$scratch"/pkg/meltdem_*.deb)
echo "package: $(basename "$deb"), $(stat -c %s "$deb") bytes"
depends=$(dpkg-deb -f "$deb" Depends)
echo "Depends: $depends"
grep -q openmpi <<<"$depends"
grep -q hdf5 <<<"$depends"
dpkg-deb -x "$deb" "$scratch/root"
usr="$scratch/root/usr"
test -f "$usr/share/doc/meltdem/LICENSE"
test -f "$usr/share/doc/meltdem/deck.md"
test -x "$usr/bin/meltdem-plot-thermo"
test -f "$usr/share/bash-completion/completions/meltdem"
grep -q '^\.SS "\\fBmesh\\fR"' "$usr/share/man/man1/meltdem.1"  # the man page carries the reference
"$usr/bin/meltdem" --version
"$usr/bin/meltdem" run "$usr/share/meltdem/inputs/impact.in" --out "$scratch/out" >"$scratch/run.log"
grep -q '"status": "done"' "$scratch/out/summary.json" || { cat "$scratch/run.log"; cat "$scratch/out/summary.json"; exit 1; }
echo "the packaged meltdem ran impact.in: $(grep -o '"steps": [0-9]*' "$scratch/out/summary.json")"
