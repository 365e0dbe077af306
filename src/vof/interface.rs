//! Interface normal flux nHatf (interfaceProperties::calculateK of OpenFOAM v1912): the
//! linear face interpolate of the Gauss linear gradient of alpha1, normalised with the
//! stabilisation deltaN = 1e-8/cbrt(mean cell volume), dotted with Sf.

use super::interpolation::{coupling_faces, linear_vector, Gradient};
use crate::foam::parallel::Op;
use crate::foam::{Mesh, Result};

/// Stabilisation of the normal: 1e-8/cbrt(average(V)), the average over all ranks' cells
/// (gAverage: gSum(V)/nTotalCells); cbrt as interfaceProperties (pow(x, 1/3) differs from
/// it in the last digit).
pub fn delta_n(mesh: &Mesh) -> Result<f64> {
    let mut sums = [mesh.cell_volumes.iter().sum(), mesh.n_cells as f64];
    mesh.comms.reduce(&mut sums, Op::Sum)?;
    let mean = sums[0] / sums[1];
    Ok(1e-8 / mean.cbrt())
}

/// nHatf on the internal and the coupled faces (face-indexed) from the cell gradient of
/// alpha1 (non-coupled boundary faces carry no compression flux, so their normal is not
/// needed and their entries are left as they are).
pub fn n_hatf(
    mesh: &Mesh,
    grad: Gradient<'_>,
    delta_n: f64,
    gradf: &mut [[f64; 3]],
    out: &mut [f64],
) {
    linear_vector(mesh, grad.cells, grad.halo, gradf);
    for f in coupling_faces(mesh) {
        let g = &gradf[f];
        let m = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt() + delta_n;
        let n = [g[0] / m, g[1] / m, g[2] / m];
        let sf = &mesh.face_areas[f];
        out[f] = n[0] * sf[0] + n[1] * sf[1] + n[2] * sf[2];
    }
}
