#!/bin/bash
# mesh.sh DIR N [GRADING] [cyclic] [warp]: a copy of benchmarks/mapping/case in DIR with a
#   block mesh of N x N x N cells on [0, 0.06] m^3 (N = 60: cells of 1 mm), run through
#   blockMesh. GRADING: blockMesh's simpleGrading, e.g. "4 0.25 2" (default "1 1 1");
#   cyclic: the x ends are a cyclic pair (left/right), else walls; warp: the top corner
#   (0.06 0.06 0.06) raised by 30 %, so that the cells' faces are not planar.
set -e
dir="$1"; n="${2:-60}"; grading="${3:-1 1 1}"; cyclic="$4"; warp="$5"
here="$(cd "${0%/*}" && pwd)"
mkdir -p "$dir"
cp -r "$here/case/." "$dir/"
top="0.06"
[ "$warp" = warp ] && top="0.078"
if [ "$cyclic" = cyclic ]
then
    ends="    left { type cyclic; neighbourPatch right; faces ((0 4 7 3)); }
    right { type cyclic; neighbourPatch left; faces ((1 2 6 5)); }
    walls { type wall; faces ((0 1 5 4) (3 7 6 2) (0 3 2 1) (4 5 6 7)); }"
else
    ends="    walls { type wall; faces ((0 4 7 3) (1 2 6 5) (0 1 5 4) (3 7 6 2) (0 3 2 1) (4 5 6 7)); }"
fi
cat > "$dir/system/blockMeshDict" <<EOD
FoamFile { version 2.0; format ascii; class dictionary; object blockMeshDict; }
scale 1;
vertices
(
    (0 0 0) (0.06 0 0) (0.06 0.06 0) (0 0.06 0)
    (0 0 0.06) (0.06 0 0.06) (0.06 0.06 $top) (0 0.06 0.06)
);
blocks ( hex (0 1 2 3 4 5 6 7) ($n $n $n) simpleGrading ($grading) );
boundary
(
$ends
);
EOD
(cd "$dir" && WM_PROJECT_DIR="${WM_PROJECT_DIR:-/usr/share/openfoam}" blockMesh > log.blockMesh)
