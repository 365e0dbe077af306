# Shared by the benchmark scripts, sourced from the repository root after `set -euo pipefail`:
# builds cfdemSolverVOF ($ours; $CFDEM_SOLVER, if set, is run instead: another build, e.g.
# main's), makes a scratch folder ($work, removed on exit) and defines the preparation of
# the upstream damBreak and damBreakWithObstacle and the runs on a fresh copy of a case.
export WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}"
if [ -n "${CFDEM_SOLVER:-}" ]; then
    ours="$(command -v "$CFDEM_SOLVER")"
else
    cargo build --release --bin cfdemSolverVOF >/dev/null
    ours="$PWD/target/release/cfdemSolverVOF"
fi
upstream=/usr/share/doc/openfoam-examples/examples/multiphase/interFoam/laminar/damBreak/damBreak
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# prepare_dam_break DIR coarse|fine [SED_ARGS...]: the upstream damBreak copied to DIR, refined
# to damBreakFine (twice the cells, deltaT 5e-4) if fine, system/controlDict edited by
# `sed -i SED_ARGS` if given, then alpha.water from alpha.water.orig, blockMesh and setFields.
prepare_dam_break() {
    local d="$1" mesh="$2"
    shift 2
    cp -r "$upstream" "$d"; chmod -R u+w "$d"
    (
        cd "$d"
        if [ "$mesh" = fine ]; then
            sed -i -e s/"23 8"/"46 10"/g -e s/"19 8"/"40 10"/g \
                -e s/"23 42\(.*\) 1 1)"/"46 76\1 2 1)"/g -e s/"4 42\(.*\) 1 1)"/"4 76\1 2 1)"/g \
                -e s/"19 42\(.*\) 1 1)"/"40 76\1 2 1)"/g system/blockMeshDict
            sed -i -e s/"\(deltaT[ \t]*\) 0.001;"/"\1 5e-04;"/g system/controlDict
        fi
        if [ "$#" -gt 0 ]; then
            sed -i "$@" system/controlDict
        fi
        cp 0/alpha.water.orig 0/alpha.water
        blockMesh >/dev/null 2>&1 && setFields >/dev/null 2>&1
    )
}

# prepare_obstacle DIR [SED_ARGS...]: tutorials/damBreakWithObstacle (OpenFOAM's case on the
# static 32^3 mesh) copied to DIR, system/controlDict edited by `sed -i SED_ARGS` if given,
# then its Allrun.pre (blockMesh, topoSet, subsetMesh, setFields).
prepare_obstacle() {
    local d="$1"
    shift
    cp -r tutorials/damBreakWithObstacle "$d"
    rm -f "$d"/log.*
    if [ "$#" -gt 0 ]; then
        sed -i "$@" "$d/system/controlDict"
    fi
    tutorials/damBreakWithObstacle/Allrun.pre "$d" >/dev/null 2>&1
}

# prepare CASE DIR END: the benchmark case CASE (damBreak, damBreakFine or
# damBreakWithObstacle) prepared in DIR with endTime END.
prepare() {
    local end=s/"^endTime .*"/"endTime $3;"/
    case "$1" in
        damBreak) prepare_dam_break "$2" coarse -e "$end" ;;
        damBreakFine) prepare_dam_break "$2" fine -e "$end" ;;
        damBreakWithObstacle) prepare_obstacle "$2" -e "$end" ;;
        *) echo "unknown case $1" >&2; return 1 ;;
    esac
}

# fresh_copy CASE: a copy of the case folder CASE at $work/run (the previous one removed).
fresh_copy() {
    rm -rf "$work/run"; cp -r "$1" "$work/run"
}

# seconds DIR PROGRAM: runs PROGRAM in DIR (output discarded) and prints its wall time in
# seconds; the status is PROGRAM's.
seconds() {
    local t0 t1 rc=0
    t0=$(date +%s.%N)
    (cd "$1" && "$2" >/dev/null 2>&1) || rc=$?
    t1=$(date +%s.%N)
    awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.4f", b - a }'
    return "$rc"
}

# wall_user DIR PROGRAM: as seconds, but prints "WALL USER": the wall time and the user CPU
# time (GNU time; the user time is less sensitive to the other jobs of a loaded machine).
wall_user() {
    local rc=0
    (cd "$1" && /usr/bin/time -f "%e %U" -o "$work/time.txt" "$2" >/dev/null 2>&1) || rc=$?
    cat "$work/time.txt"
    return "$rc"
}
