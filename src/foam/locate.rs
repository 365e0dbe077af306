//! The mesh data of the walking locate (src/coupling/locate.rs) that the finite-volume
//! arrays of [`super::Mesh`] do not hold: the owner of every face and the shape of the
//! cells about their face planes.

use super::{check, sh, slice, Case, Result};

impl Case {
    /// The owner cell of every face, internal and boundary (polyMesh::faceOwner; the
    /// boundary faces of empty patches included, which the fvPatches leave out).
    pub fn face_owner_all(&self) -> &'static [i32] {
        // SAFETY: n_faces labels of the static mesh, alive for the process.
        unsafe { slice(sh().foam_face_owner_all(self.ptr()), self.mesh().n_faces) }
    }

    /// Per face: its warp (the largest distance of its points from the plane through its
    /// centre normal to its area vector, 0 for a planar face), and how far the points of its
    /// owner and of its neighbour reach beyond that plane, outwards from each (the
    /// neighbour's is -GREAT for a boundary face); GREAT (1e300) for all three for a face of
    /// zero area.
    pub fn face_planes(&self) -> Result<FacePlanes> {
        let n = self.mesh().n_faces;
        let (mut warp, mut own_out, mut nei_out) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
        // SAFETY: three buffers of n_faces values.
        check(unsafe {
            sh().foam_face_planes(
                self.ptr(),
                warp.as_mut_ptr(),
                own_out.as_mut_ptr(),
                nei_out.as_mut_ptr(),
            )
        })?;
        Ok(FacePlanes {
            warp,
            own_out,
            nei_out,
        })
    }
}

/// Per face: the warp and the reach of the two cells' points beyond the face plane
/// ([`Case::face_planes`]).
#[derive(Debug, Clone, Default)]
pub struct FacePlanes {
    /// The largest distance of the face's points from its plane.
    pub warp: Vec<f64>,
    /// How far the owner's points reach beyond the plane, outwards from the owner.
    pub own_out: Vec<f64>,
    /// How far the neighbour's points reach beyond the plane, outwards from the neighbour.
    pub nei_out: Vec<f64>,
}
