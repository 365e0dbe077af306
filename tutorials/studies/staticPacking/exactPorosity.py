#!/usr/bin/env python3
"""Exact porosity of the cells of the porosity line, from the packing itself.

    python3 ../exactPorosity.py PACKING [CASE]

Run in (or for) a CFD case of the static-packing study after the solver: reads the line of
the `sets` function object (lineStart, lineEnd, lineCells of system/controlDict) and the mesh
(L, n of system/blockMeshDict: a uniform n^3 box of side L), and for each sample point the
fluid fraction of the cell holding it, 1 - (volume of the spheres inside the cell) / (cell
volume), from the particles of the LIGGGHTS data file PACKING (in.pack's write_data). The
volume is integrated column by column: on m x m points (x, y) of the cell, the exact length
of the union of the spheres' chords along z inside the cell (m = 64: error well below 1e-3).
This is the reference the porosity models approximate on this mesh: a cell of size d_p
holds about one particle volume, so the exact cell porosity itself fluctuates from cell to
cell (the mean porosity 1 - N Vp / V is a property of the whole cube).

Writes CASE/postProcessing/exactPorosity/centreline.xy: `# x eps_exact` and one line per
sample, and prints the mean and standard deviation along the line.
"""

import math
import os
import re
import sys


def entry(text, key):
    m = re.search(r"^\s*" + key + r"\s+([^;]+);", text, re.M)
    if not m:
        sys.exit(f"exactPorosity: no `{key}` entry")
    return m.group(1).strip()


def vector(s):
    return [float(v) for v in s.strip("()").split()]


def read_particles(path):
    particles = []
    with open(path) as f:
        lines = f.read().split("\nAtoms")[1].split("\n")
    for line in lines[1:]:
        w = line.split()
        if not w:
            if particles:
                break
            continue
        if not w[0].isdigit():
            break
        # id type diameter density x y z ...
        particles.append((float(w[4]), float(w[5]), float(w[6]), 0.5 * float(w[2])))
    return particles


def cell_porosity(lo, h, near, m=64):
    z0, z1 = lo[2], lo[2] + h
    solid = 0.0
    for a in range(m):
        x = lo[0] + (a + 0.5) * h / m
        for b in range(m):
            y = lo[1] + (b + 0.5) * h / m
            chords = []
            for (px, py, pz, r) in near:
                rho2 = (x - px) ** 2 + (y - py) ** 2
                if rho2 < r * r:
                    c = math.sqrt(r * r - rho2)
                    lo_z, hi_z = max(pz - c, z0), min(pz + c, z1)
                    if hi_z > lo_z:
                        chords.append((lo_z, hi_z))
            chords.sort()
            end = z0
            for (s, e) in chords:  # union of the chords
                s = max(s, end)
                if e > s:
                    solid += e - s
                    end = e
    return 1.0 - solid / (m * m * h)


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    packing = sys.argv[1]
    case = sys.argv[2] if len(sys.argv) == 3 else "."
    control = open(os.path.join(case, "system/controlDict")).read()
    block = open(os.path.join(case, "system/blockMeshDict")).read()
    start, end = vector(entry(control, "lineStart")), vector(entry(control, "lineEnd"))
    npts = int(entry(control, "lineCells"))
    L, n = float(entry(block, "L")), int(entry(block, "n"))
    h = L / n
    particles = read_particles(packing)
    out = []
    for k in range(npts):
        p = [start[i] + (end[i] - start[i]) * k / (npts - 1) for i in range(3)]
        ijk = [min(max(int(p[i] / h), 0), n - 1) for i in range(3)]
        lo = [ijk[i] * h for i in range(3)]
        near = [q for q in particles
                if all(lo[i] - q[3] < q[i] < lo[i] + h + q[3] for i in range(3))]
        out.append((p[0], cell_porosity(lo, h, near)))
    d = os.path.join(case, "postProcessing/exactPorosity")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "centreline.xy"), "w") as f:
        f.write("# x eps_exact\n")
        for x, e in out:
            f.write(f"{x:.9g} {e:.9f}\n")
    v = [e for _, e in out]
    mean = sum(v) / len(v)
    std = math.sqrt(sum((e - mean) ** 2 for e in v) / len(v))
    print(f"exactPorosity: {len(particles)} particles, {len(v)} cells of {h:g} m on the line: "
          f"mean {mean:.5f}, std {std:.5f}, min {min(v):.5f}, max {max(v):.5f}")


if __name__ == "__main__":
    main()
