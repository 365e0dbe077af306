#!/bin/bash
# run.sh [N] [mappingBench bench options]: the mapping benchmark (docs/parallel.md, "Mapping
#   and locate") on an N^3 block mesh (default 60: 216 000 cells of 1 mm), built in a
#   temporary folder. Needs the release build (cargo build --release --bins).
#   Example: benchmarks/mapping/run.sh 60 --particles 1000,10000,100000,250000 --sr 1,4
set -e
here="$(cd "${0%/*}" && pwd)"
bin="${MAPPING_BENCH:-$here/../../target/release/mappingBench}"
n="${1:-60}"; shift || true
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$here/mesh.sh" "$tmp/case" "$n"
export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
"$bin" bench -case "$tmp/case" "$@" | grep --line-buffered -v '^\(/\*\|\\\\\|  \\\\\| *\\\\/\|[|]\|Build\|Arch\|Exec\|Date\|Time\|Host\|PID\|I/O\|Case\|nProcs\|trapFpe\|fileModificationChecking\|allowSystemOperations\|Create\|$\)'
