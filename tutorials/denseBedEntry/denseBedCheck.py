#!/usr/bin/env python3
"""Checks of one denseBedEntry run (CASE = CFD or CFD-<variant>), written to
CASE/postProcessing/foamCompare/denseBed.log and printed; exit status 1 if a check failed or
its data is missing (a missing series prints FAIL).

  CHECK alphaBounds     max over the steps of max(-min alpha, max alpha - 1), from the
                        solver's per-step "Phase-1 volume fraction ... Min ... Max" line;
                        reference 0, tol 1e-6 (absolute).
  CHECK liquidVolume    max_t |V(t) - V(0)| / V(0) of liquidVolume = sum(eps_f alpha V)
                        (postProcessing/surfaceElevation/0/surfaceElevation.dat, every
                        step); tol 1e-8.
  CHECK smoothingIntegrals (smoothing on) the largest relative change of an integral
                        (solid volume, Ksl, Ksl Us, f) by the smoothing, from the log lines
                        "smoothing ... kept to X relative"; tol 1e-12.
  CHECK pRghSteadiness  max over the probes in the bottom cell layer and over all windows
                        of 10 consecutive steps of the standard deviation of p_rgh
                        (postProcessing/probes/0/p_rgh), against 5 % of rho_w g H_bed,
                        H_bed = the block's height (--bed-height).
  CHECK pRghStepNoise   the same windows, the standard deviation of the 9 step-to-step
                        changes of p_rgh in each: the step-to-step swings (the issue's
                        6-10 kPa), without the smooth change of the pressure over the window
                        (a steady ramp of r Pa per step gives 0 here and r sqrt(33/4) =
                        2.87 r in pRghSteadiness); same limit.
  INFO  solidVolume     max_t |sum (1 - eps_f) V - N Vp| / (N Vp): what the mapping's
                        clipping at alphaMin removes (with or without smoothing).
  INFO  maxFluidForce   the largest fluid force on a grain over its weight rho_p Vp g.
  INFO  continuity      the largest "sum local" and the last "cumulative" continuity error.
  INFO  cost            wall time per CFD step of the run and of its smoothing phase
                        (postProcessing/timers/0/timers.dat).
"""
import argparse
import math
import os
import re
import statistics
import sys

ap = argparse.ArgumentParser()
ap.add_argument("case")
ap.add_argument("--rho-water", type=float, required=True)
ap.add_argument("--rho-particle", type=float, required=True)
ap.add_argument("--diameter", type=float, required=True)
ap.add_argument("--bed-height", type=float, required=True)
ap.add_argument("--g", type=float, default=9.81)
ap.add_argument("--window", type=int, default=10)
a = ap.parse_args()

out_dir = os.path.join(a.case, "postProcessing", "foamCompare")
os.makedirs(out_dir, exist_ok=True)
lines_out = []
failed = False


def emit(line):
    print(line)
    lines_out.append(line)


def check(name, measured, reference, tol, ok):
    global failed
    if measured is None or (isinstance(measured, float) and math.isnan(measured)):
        ok = False
        measured = "missing"
    else:
        measured = f"{measured:.6g}"
    failed |= not ok
    emit(f"CHECK {name} measured={measured} reference={reference} tol={tol} {'PASS' if ok else 'FAIL'}")


def read(path):
    try:
        with open(path) as f:
            return f.read()
    except OSError:
        return None


log = read(os.path.join(a.case, "log.cfdemSolverVOF")) or ""
num = r"([-+0-9.eE]+|nan|inf)"

# alpha bounds, per step
rng = re.findall(r"Phase-1 volume fraction = \S+\s+Min\(\S+\) = " + num + r"\s+Max\(\S+\) = " + num, log)
if rng:
    excursion = max(max(-float(lo), float(hi) - 1.0) for lo, hi in rng)
    worst_hi = max(float(hi) for _, hi in rng)
    check("alphaBounds", max(excursion, 0.0), 0, 1e-6, excursion <= 1e-6)
    emit(f"INFO alphaBounds steps={len(rng)} maxAlpha={worst_hi:.6g} "
         f"minAlpha={min(float(lo) for lo, _ in rng):.6g}")
else:
    check("alphaBounds", None, 0, 1e-6, False)

# liquid and solid volume, per step
elev = read(os.path.join(a.case, "postProcessing", "surfaceElevation", "0", "surfaceElevation.dat"))
rows = []
if elev:
    head = [l for l in elev.splitlines() if l.startswith("#")][0].lstrip("#").split()
    for l in elev.splitlines():
        if l.startswith("#") or not l.strip():
            continue
        rows.append(dict(zip(head, map(float, l.split()))))
vp = math.pi / 6.0 * a.diameter ** 3
if rows:
    v0 = rows[0]["liquidVolume"]
    dv = max(abs(r["liquidVolume"] - v0) / v0 for r in rows)
    check("liquidVolume", dv, 0, 1e-8, dv <= 1e-8)
    n0 = rows[0]["nParticles"]
    full = [r for r in rows if r["nParticles"] == n0]
    ds = max(abs(r["solidVolume"] - n0 * vp) / (n0 * vp) for r in full)
    clipped = [int(x) for x in re.findall(r"^voidfraction: (\d+) cells clipped at alphaMin", log, re.M)]
    emit(f"INFO solidVolume maxDeficit={ds:.3e} of N Vp (clipping of the mapping at alphaMin: "
         f"{len(clipped)} steps, up to {max(clipped) if clipped else 0} cells)")
    emit(f"INFO levels initial={rows[0]['centre']:.6g} m final={rows[-1]['centre']:.6g} m")
else:
    check("liquidVolume", None, 0, 1e-8, False)

# p_rgh steadiness in the liquid under the bed
probes = read(os.path.join(a.case, "postProcessing", "probes", "0", "p_rgh"))
limit = 0.05 * a.rho_water * a.g * a.bed_height
if probes:
    series = []
    for l in probes.splitlines():
        if l.startswith("#") or not l.strip():
            continue
        series.append(list(map(float, l.split())))
    n_probes = len(series[0]) - 1
    worst, where = 0.0, (0, 0.0)
    noise, noise_where = 0.0, (0, 0.0)
    jumps = 0.0
    for p in range(n_probes):
        x = [s[p + 1] for s in series]
        for i in range(len(x) - a.window + 1):
            sd = statistics.pstdev(x[i:i + a.window])
            if sd > worst:
                worst, where = sd, (p, series[i][0])
            w = x[i:i + a.window]
            sdd = statistics.pstdev([w[k + 1] - w[k] for k in range(len(w) - 1)])
            if sdd > noise:
                noise, noise_where = sdd, (p, series[i][0])
        jumps = max(jumps, max(abs(x[i + 1] - x[i]) for i in range(len(x) - 1)))
    check("pRghSteadiness", worst, f"{limit:.6g}", "(below)", worst < limit)
    emit(f"INFO pRghSteadiness worstWindow probe={where[0]} start={where[1]:.6g} s "
         f"largestStepJump={jumps:.6g} Pa limit=0.05*rho_w*g*H_bed={limit:.6g} Pa "
         f"(H_bed={a.bed_height} m)")
    check("pRghStepNoise", noise, f"{limit:.6g}", "(below)", noise < limit)
    emit(f"INFO pRghStepNoise worstWindow probe={noise_where[0]} start={noise_where[1]:.6g} s")
else:
    check("pRghSteadiness", None, f"{limit:.6g}", "(below)", False)
    check("pRghStepNoise", None, f"{limit:.6g}", "(below)", False)

smoothing_on = re.search(r"^Coupling:.*smoothingModel constDiffSmoothing", log, re.M) is not None
sm = [float(x) for x in re.findall(r"^smoothing .*kept to " + num, log, re.M)]
if smoothing_on:
    worst_sm = max(sm) if sm else None
    check("smoothingIntegrals", worst_sm, 0, 1e-12, bool(sm) and worst_sm <= 1e-12)
    clipped = [int(x) for x in re.findall(r"relative; (\d+) cells clipped", log)]
    emit(f"INFO smoothingIntegrals reports={len(sm)} clippedCellsMax={max(clipped) if clipped else 0}")

forces = re.findall(r"Fluid force: max \|F\| = " + num + r" N on particle \d+ \(d = " + num, log)
if forces:
    ratio = max(float(f) / (a.rho_particle * math.pi / 6.0 * float(d) ** 3 * a.g) for f, d in forces)
    emit(f"INFO maxFluidForce maxOverWeight={ratio:.4g} (weight rho_p Vp g, rho_p={a.rho_particle})")
else:
    emit("INFO maxFluidForce missing")

cont = re.findall(r"time step continuity errors : sum local = " + num + r", global = " + num
                  + r", cumulative = " + num, log)
if cont:
    emit(f"INFO continuity maxSumLocal={max(float(c[0]) for c in cont):.3e} "
         f"finalCumulative={float(cont[-1][2]):.3e}")

timers = read(os.path.join(a.case, "postProcessing", "timers", "0", "timers.dat"))
steps = len(re.findall(r"^Time = ", log, re.M))
if timers and steps:
    t = {m.group(1).strip(): float(m.group(2)) for m in re.finditer(r"^  (.+?)\s+([0-9.]+) s", timers, re.M)}
    total = t.get("total", float("nan"))
    smooth = t.get("smoothing (smoothingModel)", 0.0)
    emit(f"INFO cost steps={steps} totalPerStep={total / steps * 1e3:.4g} ms "
         f"couplingPerStep={t.get('coupling (locate, porosity, forces)', float('nan')) / steps * 1e3:.4g} ms "
         f"smoothingPerStep={smooth / steps * 1e3:.4g} ms")

with open(os.path.join(out_dir, "denseBed.log"), "w") as f:
    f.write("\n".join(lines_out) + "\n")
sys.exit(1 if failed else 0)
