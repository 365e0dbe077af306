#!/usr/bin/env python3
"""profileError.py: run in the CFD case after cfdemSolverVOF (a run command of
../couette.toml). Compares the velocity profile of the last write time with the linear
profile of the pure fluid, u = U_wall (2 y / gap - 1), and writes

    postProcessing/profileError/0/profileError.dat

with the header `# y linear ux dev ux_now dev_now`, one row per sampled cell centre across
the gap: `ux` is U_x averaged over x and over profileStart ... the last write time, `ux_now`
averaged over x at the last write time only (system/controlDict, function objects UColumn
and profile); `dev` and `dev_now` are (ux - linear) / U_wall and (ux_now - linear) / U_wall.

U_wall is the velocity of the top wall in 0/U, the gap is `gap` x `dp` of
system/blockMeshDict.
"""
import glob
import os
import re
import sys


def entry(path, key):
    """The number of a top-level `key value;` line of an OpenFOAM dictionary."""
    with open(path) as f:
        m = re.search(rf"^\s*{key}\s+([-+0-9.eE]+)\s*;", f.read(), re.M)
    if not m:
        sys.exit(f"profileError.py: no `{key}` in {path}")
    return float(m.group(1))


def top_wall_velocity(path):
    """U_x of the `top` patch of 0/U (`value uniform (u 0 0);`)."""
    with open(path) as f:
        text = f.read()
    m = re.search(r"\btop\s*\{[^}]*value\s+uniform\s+\(\s*([-+0-9.eE]+)", text)
    if not m:
        sys.exit(f"profileError.py: no uniform value of patch `top` in {path}")
    return float(m.group(1))


def latest_profile():
    """The sampled profile file of the highest write time."""
    files = glob.glob("postProcessing/profile/*/gap_*.xy")
    if not files:
        sys.exit("profileError.py: no postProcessing/profile/<time>/gap_*.xy (did the run reach profileStart?)")
    return max(files, key=lambda f: float(f.split("/")[-2]))


def main():
    u_wall = top_wall_velocity("0/U")
    gap = entry("system/blockMeshDict", "gap") * entry("system/blockMeshDict", "dp")
    rows = []
    with open(latest_profile()) as f:
        for line in f:
            v = [float(x) for x in line.split()]
            if len(v) != 7:
                sys.exit(f"profileError.py: expected 7 columns (y, U, UMean), found {len(v)}")
            y, ux_now, ux = v[0], v[1], v[4]
            linear = u_wall * (2.0 * y / gap - 1.0)
            rows.append((y, linear, ux, (ux - linear) / u_wall, ux_now, (ux_now - linear) / u_wall))
    out = "postProcessing/profileError/0"
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "profileError.dat"), "w") as f:
        f.write("# y linear ux dev ux_now dev_now\n")
        for r in rows:
            f.write(" ".join(f"{x:.12g}" for x in r) + "\n")
    worst = max(abs(r[3]) for r in rows)
    worst_now = max(abs(r[5]) for r in rows)
    print(f"profileError: {len(rows)} points, max |dev| = {worst:.4g} (mean profile), "
          f"{worst_now:.4g} (last write time)")


main()
