#!/usr/bin/env python3
"""Generates src/coupling/fluid_velocity/lattice.rs: the impulse response of the discrete
Stokes equations of a uniform hexahedral mesh (OpenFOAM's collocated operators: 7-point
Laplacian, central gradient and divergence, exact projection; docs/coupling.md, "The
undisturbed fluid velocity"), between two cells at offset d (in cells, |d| = rho), as
amplitudes of 13 exponential modes exp(-T / beta_k), T = nu t / h^2.

The response is a tensor: the velocity u_i at offset d to a unit force along j. Its
isotropic form, the one of the continuum's (transient) Stokeslet,

    G_ij(d) = A(rho) delta_ij + B(rho) d_i d_j / rho^2,

is fitted by least squares, for every lattice distance rho <= 8 (rho^2 integer), to the
lattice's G_xx and G_xy at every offset of that shell (the shell average of G_xx, the
isotropic scalar of earlier versions, is A + B / 3). A settling particle's old impulses
lie along its force, where the response is A + B: 1.5 times the shell average in the
continuum's far field (A = B = 1 / (8 pi mu rho)).

Both are computed by FFT on a 128^3 periodic lattice for T <= 60 (the images are 64 cells
away), continued by the continuum tail (A: A_inf - (2/3) 2 / (4 pi)^1.5 T^(-1/2), the
isotropic deficit of the diffusing far field; B: B_inf), and fitted by least squares with
the steady values imposed; A_inf has the periodic offset removed (the self value is
Watson's 0.252731 x 2/3 = 0.168487).

    python3 scripts/lattice_response.py > src/coupling/fluid_velocity/lattice.rs   # numpy, ~4 min
"""
import itertools
import sys
import numpy as np

N = 128
R = 8
BETA = 10 ** (-2 + 0.625 * np.arange(13))
k = 2 * np.pi * np.fft.fftfreq(N)
kx, ky, kz = np.meshgrid(k, k, k, indexing="ij")
lam = (2 - 2 * np.cos(kx)) + (2 - 2 * np.cos(ky)) + (2 - 2 * np.cos(kz))
lam[0, 0, 0] = 1
sx, sy = np.sin(kx), np.sin(ky)
s2 = sx**2 + sy**2 + np.sin(kz) ** 2
safe = np.where(s2 > 0, s2, 1)
PXX = np.where(s2 > 0, 1 - sx**2 / safe, 1.0)
PXX[0, 0, 0] = 0
PXY = np.where(s2 > 0, -sx * sy / safe, 0.0)
del kx, ky, kz, sx, sy, s2, safe
shift = 2 / 3 * 0.252731 - np.real(np.fft.ifftn(PXX / lam))[0, 0, 0]
shells = {}
for d in itertools.product(range(-R, R + 1), repeat=3):
    r2 = d[0] ** 2 + d[1] ** 2 + d[2] ** 2
    if r2 <= R * R:
        shells.setdefault(r2, []).append(d)
r2s = sorted(shells)


def fit_ab(gxx, gxy, r2, diag_shift=0.0):
    """(A, B) of the shell r2 by least squares over its offsets (B = 0 at rho = 0)."""
    ds = shells[r2]
    if r2 == 0:
        return gxx[ds[0]] + diag_shift, 0.0
    rows, rhs = [], []
    for d in ds:
        rows.append([1.0, d[0] ** 2 / r2])
        rhs.append(gxx[d] + diag_shift)
        rows.append([0.0, d[0] * d[1] / r2])
        rhs.append(gxy[d])
    (a, b), *_ = np.linalg.lstsq(np.array(rows), np.array(rhs), rcond=None)
    return a, b


gxx = np.real(np.fft.ifftn(PXX / lam))
gxy = np.real(np.fft.ifftn(PXY / lam))
steady = {r2: fit_ab(gxx, gxy, r2, shift) for r2 in r2s}
shell_mean = {r2: np.mean([gxx[d] + shift for d in shells[r2]]) for r2 in r2s}
Ts = np.logspace(-3, np.log10(60), 120)
steps = {r2: [] for r2 in r2s}
for i, T in enumerate(Ts):
    f = (1 - np.exp(-lam * T)) / lam
    gxx = np.real(np.fft.ifftn(PXX * f))
    gxy = np.real(np.fft.ifftn(PXY * f))
    for r2 in r2s:
        steps[r2].append(fit_ab(gxx, gxy, r2))
    print(f"T {i + 1}/{len(Ts)}", file=sys.stderr)
tail_T = np.logspace(np.log10(60), 6, 60)[1:]
c = (2 / 3) * 2 / (4 * np.pi) ** 1.5
T_all = np.concatenate([Ts, tail_T])
M = BETA[None, :] * (1 - np.exp(-T_all[:, None] / BETA[None, :]))


def fit_modes(series, s_inf, scale):
    """Mode amplitudes of the step response `series` (on T_all) with the steady value
    s_inf imposed; errors relative to `scale`."""
    A2 = np.vstack([M / scale, 1e4 * BETA[None, :] / scale])
    b2 = np.concatenate([series / scale, [1e4 * s_inf / scale]])
    a, *_ = np.linalg.lstsq(A2, b2, rcond=None)
    return a, np.max(np.abs(M @ a - series)) / scale


rows = []
worst = 0.0
for r2 in r2s:
    a_inf, b_inf = steady[r2]
    sa = np.array([s[0] for s in steps[r2]])
    sb = np.array([s[1] for s in steps[r2]])
    sa = np.concatenate([sa, a_inf - c * tail_T**-0.5])
    sb = np.concatenate([sb, np.full(len(tail_T), b_inf)])
    scale = shell_mean[r2]
    am, ea = fit_modes(sa, a_inf, scale)
    if r2 == 0:
        bm, eb = np.zeros(13), 0.0
    else:
        bm, eb = fit_modes(sb, b_inf, scale)
    worst = max(worst, ea, eb)
    rows.append((np.sqrt(r2), a_inf, am, b_inf, bm))
    print(f"rho^2 {r2}: A {a_inf:.6e} B {b_inf:.6e} A+B/3 {a_inf + b_inf / 3:.6e} shell "
          f"{shell_mean[r2]:.6e} fit errors {ea:.4f} {eb:.4f}", file=sys.stderr)

# The last row, at rho = 8, is the far field that the table continues as 1 / rho beyond 8:
# the mean of the rows with rho^2 >= 49 scaled as 1 / rho to rho = 8 (the shell rho^2 = 64
# alone is the axial offsets only, whose lattice anisotropy, B / A = 1.25, is not the far
# field's).
far = [r for r in rows if r[0] ** 2 >= 49]
rows[-1] = (float(R),) + tuple(np.mean([r[i] * r[0] for r in far], axis=0) / R for i in (1, 2, 3, 4))
print(f"far row: A {rows[-1][1]:.6e} B {rows[-1][3]:.6e} (Stokeslet 1/(8 pi 8) = "
      f"{1 / (8 * np.pi * 8):.6e})", file=sys.stderr)

print("//! Generated by scripts/lattice_response.py: do not edit. The step response of a uniform")
print("//! hexahedral mesh's cell at offset d (cells, rho = |d|) to a force in another, as the")
print("//! tensor A(rho) delta_ij + B(rho) d_i d_j / rho^2, each part as amplitudes of")
print("//! exp(-T / beta_k) (T = nu t / h^2): `(rho, steady A, [a_k], steady B, [b_k])`, fitted")
print(f"//! with the steady values exact and the step responses within {worst:.3f} of the")
print("//! shell-averaged response A + B / 3.")
print()
print("/// The modes' time constants beta_k, in h^2 / nu.")
print("#[rustfmt::skip]")
print("pub const BETA: [f64; 13] = [" + ", ".join(f"{b:.10e}" for b in BETA) + "];")
print()
print("/// A row of the table: distance, steady isotropic part and its modes, steady")
print("/// longitudinal part and its modes.")
print("pub type Row = (f64, f64, [f64; 13], f64, [f64; 13]);")
print()
print("/// `(rho, A_inf, [a_k], B_inf, [b_k])` for every lattice distance rho < 8, and at 8 the")
print("/// far field (the mean of the rows from rho = 7 scaled as 1 / rho).")
print("#[rustfmt::skip]")
print(f"pub const RESPONSE: [Row; {len(rows)}] = [")
for rho, a_inf, am, b_inf, bm in rows:
    print(f"    ({rho:.10e}, {a_inf:.10e}, [" + ", ".join(f"{x:.10e}" for x in am)
          + f"], {b_inf:.10e}, [" + ", ".join(f"{x:.10e}" for x in bm) + "]),")
print("];")
