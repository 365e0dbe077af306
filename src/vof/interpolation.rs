//! Finite-volume interpolation and gradient on the shim's arrays, operation for operation as
//! OpenFOAM v1912 computes them (surfaceInterpolationScheme, limitedSurfaceInterpolationScheme
//! with the vanLeer limiter of NVDTVD, gaussGrad with linear interpolation).
//!
//! Face fields are indexed by global face: internal faces first, then each patch's faces at
//! `patch.start..patch.start + patch.size`. Boundary values of a cell field are given in the
//! same face-indexed layout (only the patch entries are read). Coupled patch faces (cyclic,
//! and the processor patches of a decomposed case) couple the cells on either side as
//! internal faces do: there a face value is interpolated from the two cells (the patch's own
//! weights and deltas), as OpenFOAM does on coupled patches (patchInternalField and
//! patchNeighbourField). The cell across a cyclic face is on this rank; across a processor
//! face its value is the processor patch value, which OpenFOAM's evaluation of the patch
//! (Pstream) made the neighbour cell's.

use crate::foam::{Mesh, Patch};

/// OpenFOAM's pos0: 1 for x >= 0, else 0.
#[inline]
pub fn pos0(x: f64) -> f64 {
    if x >= 0.0 {
        1.0
    } else {
        0.0
    }
}

#[inline]
fn sign(x: f64) -> f64 {
    if x >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

#[inline]
fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Interpolation scheme of a convection term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Central (linear) interpolation.
    Linear,
    /// TVD vanLeer limited interpolation.
    VanLeer,
}

impl Scheme {
    /// Parse the interpolation part of a `Gauss <scheme>` convection scheme.
    pub fn from_gauss(text: &str) -> Option<Scheme> {
        let words: Vec<&str> = text.split_whitespace().collect();
        match words.as_slice() {
            ["Gauss", "linear"] => Some(Scheme::Linear),
            ["Gauss", "vanLeer"] => Some(Scheme::VanLeer),
            _ => None,
        }
    }
}

/// Whether the VOF treats the patch as coupled: a cyclic or a processor patch.
pub fn couples(p: &Patch) -> bool {
    p.cyclic.is_some() || p.processor.is_some()
}

/// The value of the cell across face `i` (face index `f`) of a coupled patch: the partner
/// cell's on a cyclic patch, `remote[f]` on a processor patch (for a field's boundary values
/// after OpenFOAM evaluated them, or the exchange of [`crate::foam::Comms`]).
#[inline]
pub fn across<T: Copy>(p: &Patch, i: usize, f: usize, cells: &[T], remote: &[T]) -> T {
    match &p.cyclic {
        Some(c) => cells[c.neighbour_cells[i] as usize],
        None => remote[f],
    }
}

/// The owner and neighbour cells of the internal faces, face by face.
pub fn internal_faces(mesh: &Mesh) -> impl Iterator<Item = (&i32, &i32)> + '_ {
    let ni = mesh.n_internal_faces;
    mesh.owner[..ni].iter().zip(&mesh.neighbour[..ni])
}

/// The faces that couple two cells: the internal faces, then the faces of the coupled
/// patches (face indices).
pub fn coupling_faces(mesh: &Mesh) -> impl Iterator<Item = usize> + '_ {
    let coupled = mesh.patches.iter().filter(|p| couples(p));
    std::iter::once(0..mesh.n_internal_faces)
        .chain(coupled.map(Patch::faces))
        .flatten()
}

/// The patch faces of a face field: non-coupled patches take the boundary values; on
/// coupled patches `lambda(patch, i)` weighs the face cell of face `i` against the cell
/// across, lambda*vP + (1 - lambda)*vN (surfaceInterpolationScheme on coupled patches).
fn patch_values(
    mesh: &Mesh,
    cells: &[f64],
    bvals: &[f64],
    lambda: impl Fn(&Patch, usize, usize) -> f64,
    out: &mut [f64],
) {
    for p in &mesh.patches {
        if !couples(p) {
            let r = p.faces();
            out[r.clone()].copy_from_slice(&bvals[r]);
            continue;
        }
        for (i, f) in p.faces().enumerate() {
            let (vp, vn) = (
                cells[p.face_cells[i] as usize],
                across(p, i, f, cells, bvals),
            );
            let l = lambda(p, i, f);
            out[f] = l * vp + (1.0 - l) * vn;
        }
    }
}

/// Linear interpolation to faces: w*(vP - vN) + vN; non-coupled boundary faces take the
/// patch values, coupled faces w*vP + (1 - w)*vN.
pub fn linear(mesh: &Mesh, cells: &[f64], bvals: &[f64], out: &mut [f64]) {
    for ((o, (&p, &n)), &w) in out.iter_mut().zip(internal_faces(mesh)).zip(mesh.weights) {
        let (p, n) = (p as usize, n as usize);
        *o = w * (cells[p] - cells[n]) + cells[n];
    }
    patch_values(mesh, cells, bvals, |p, i, _| p.weights[i], out);
}

/// Linear interpolation of a vector field to the internal and the coupled faces (the
/// entries of the other patch faces are left as they are); `halo`: the values across the
/// processor patches (face-indexed).
pub fn linear_vector(mesh: &Mesh, cells: &[[f64; 3]], halo: &[[f64; 3]], out: &mut [[f64; 3]]) {
    for ((o, (&p, &n)), &w) in out.iter_mut().zip(internal_faces(mesh)).zip(mesh.weights) {
        let (cp, cn) = (&cells[p as usize], &cells[n as usize]);
        for k in 0..3 {
            o[k] = w * (cp[k] - cn[k]) + cn[k];
        }
    }
    for p in mesh.patches.iter().filter(|p| couples(p)) {
        for (i, f) in p.faces().enumerate() {
            let (cp, cn) = (
                &cells[p.face_cells[i] as usize],
                &across(p, i, f, cells, halo),
            );
            let w = p.weights[i];
            for k in 0..3 {
                out[f][k] = w * cp[k] + (1.0 - w) * cn[k];
            }
        }
    }
}

/// Gauss gradient from face values (all faces): sum(Sf*v_f)/V.
pub fn gauss_grad(mesh: &Mesh, faces: &[f64], out: &mut [[f64; 3]]) {
    out.fill([0.0; 3]);
    for (((&p, &n), sf), &v) in internal_faces(mesh).zip(mesh.face_areas).zip(faces) {
        let s = [sf[0] * v, sf[1] * v, sf[2] * v];
        let gp = &mut out[p as usize];
        for k in 0..3 {
            gp[k] += s[k];
        }
        let gn = &mut out[n as usize];
        for k in 0..3 {
            gn[k] -= s[k];
        }
    }
    for patch in &mesh.patches {
        let r = patch.faces();
        let (sfs, vs) = (&mesh.face_areas[r.clone()], &faces[r]);
        for ((&c, sf), &v) in patch.face_cells.iter().zip(sfs).zip(vs) {
            let g = &mut out[c as usize];
            for k in 0..3 {
                g[k] += sf[k] * v;
            }
        }
    }
    for (g, v) in out.iter_mut().zip(mesh.cell_volumes) {
        for gk in g.iter_mut() {
            *gk /= v;
        }
    }
}

/// vanLeer limiter of OpenFOAM's NVDTVD form.
#[inline]
fn van_leer_limiter(
    flux: f64,
    phi_p: f64,
    phi_n: f64,
    grad_p: &[f64; 3],
    grad_n: &[f64; 3],
    d: &[f64; 3],
) -> f64 {
    let gradf = phi_n - phi_p;
    let gradcf = if flux > 0.0 {
        dot(d, grad_p)
    } else {
        dot(d, grad_n)
    };
    let r = if gradcf.abs() >= 1000.0 * gradf.abs() {
        2.0 * 1000.0 * sign(gradcf) * sign(gradf) - 1.0
    } else {
        2.0 * (gradcf / gradf) - 1.0
    };
    (r + r.abs()) / (1.0 + r.abs())
}

/// A cell field with its boundary values (face-indexed; on processor patches the values
/// of the cells across).
#[derive(Clone, Copy)]
pub struct CellField<'a> {
    /// Cell values.
    pub cells: &'a [f64],
    /// Boundary values (face-indexed).
    pub bvals: &'a [f64],
}

/// The Gauss linear gradient of a cell field and its values across the processor patches
/// (face-indexed).
#[derive(Clone, Copy)]
pub struct Gradient<'a> {
    /// Cell gradients.
    pub cells: &'a [[f64; 3]],
    /// The gradients of the cells across the processor patches (face-indexed).
    pub halo: &'a [[f64; 3]],
}

/// Interpolation of `field` to faces with `scheme`, upwinded by `flux` where the scheme
/// needs it. `grad` is the Gauss linear gradient of the field (used by vanLeer).
pub fn interpolate(
    mesh: &Mesh,
    scheme: Scheme,
    flux: &[f64],
    field: CellField<'_>,
    grad: Gradient<'_>,
    out: &mut [f64],
) {
    let (cells, bvals) = (field.cells, field.bvals);
    match scheme {
        Scheme::Linear => linear(mesh, cells, bvals, out),
        Scheme::VanLeer => {
            let (c, g) = (mesh.cell_centres, grad.cells);
            let faces = internal_faces(mesh).zip(mesh.weights).zip(flux);
            for (o, (((&p, &n), &wf), &fl)) in out.iter_mut().zip(faces) {
                let (p, n) = (p as usize, n as usize);
                let (cp, cn) = (&c[p], &c[n]);
                let d = [cn[0] - cp[0], cn[1] - cp[1], cn[2] - cp[2]];
                let lim = van_leer_limiter(fl, cells[p], cells[n], &g[p], &g[n], &d);
                let w = lim * wf + (1.0 - lim) * pos0(fl);
                *o = w * (cells[p] - cells[n]) + cells[n];
            }
            // Coupled faces: the limiter of the two cells with the patch's delta vector
            let lambda = |p: &Patch, i: usize, f: usize| {
                let cp = p.face_cells[i] as usize;
                let lim = van_leer_limiter(
                    flux[f],
                    cells[cp],
                    across(p, i, f, cells, bvals),
                    &grad.cells[cp],
                    &across(p, i, f, grad.cells, grad.halo),
                    &p.delta[i],
                );
                lim * p.weights[i] + (1.0 - lim) * pos0(flux[f])
            };
            patch_values(mesh, cells, bvals, lambda, out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn van_leer_limits() {
        let z = [0.0; 3];
        // smooth monotone profile: r = 1 -> limiter 1 (central)
        let g = [1.0, 0.0, 0.0];
        let d = [1.0, 0.0, 0.0];
        let l = van_leer_limiter(1.0, 0.0, 1.0, &g, &z, &d);
        assert!((l - 1.0).abs() < 1e-15);
        // local extremum: gradient opposite to the face difference -> limiter 0 (upwind)
        let g = [-1.0, 0.0, 0.0];
        assert_eq!(van_leer_limiter(1.0, 0.0, 1.0, &g, &z, &d), 0.0);
        // flat face difference: r capped, limiter close to 2
        let g = [1.0, 0.0, 0.0];
        let l = van_leer_limiter(1.0, 0.5, 0.5, &g, &z, &d);
        assert!(l > 1.99 && l < 2.0);
    }

    #[test]
    fn scheme_names() {
        assert_eq!(Scheme::from_gauss("Gauss vanLeer"), Some(Scheme::VanLeer));
        assert_eq!(Scheme::from_gauss("Gauss  linear"), Some(Scheme::Linear));
        assert_eq!(
            Scheme::from_gauss("Gauss interfaceCompression vanLeer 1"),
            None
        );
        assert_eq!(Scheme::from_gauss("bounded Gauss upwind"), None);
    }
}
