//! The coupling's view of the mesh: OpenFOAM's cell search, the cyclic pairs, the void
//! fraction models' topology, its dimension and its extent.

use crate::coupling::void_fraction::{self, CellLocator, MeshTopology, PeriodicFace};
use crate::foam::{Case, Mesh};

/// Locates points with OpenFOAM's fvMesh::findCell.
pub struct FoamLocator<'a>(pub &'a Case);

impl CellLocator for FoamLocator<'_> {
    fn find_cell(&self, p: [f64; 3], hint: Option<usize>) -> Option<usize> {
        self.0.find_cell(p, hint).ok().flatten()
    }
}

/// The faces of the translational cyclic patches of `mesh`, each seen from its own side,
/// with the translation of its pair (the partner's face centre minus this one's).
fn periodic_faces(mesh: &Mesh) -> Vec<PeriodicFace> {
    let mut faces = Vec::new();
    for p in &mesh.patches {
        let Some(cyclic) = p.cyclic.filter(|c| c.parallel) else {
            continue;
        };
        let other = &mesh.patches[cyclic.neighbour_patch];
        for i in 0..p.size {
            let (a, b) = (
                mesh.face_centres[p.start + i],
                mesh.face_centres[other.start + i],
            );
            faces.push(PeriodicFace {
                cell: p.face_cells[i] as usize,
                across: cyclic.neighbour_cells[i] as usize,
                t: [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
            });
        }
    }
    faces
}

/// Whether the mesh is 3D (no empty patch).
pub fn is_3d(mesh: &Mesh) -> bool {
    !mesh.patches.iter().any(|p| p.kind == "empty")
}

/// The void fraction models' view of the mesh: cells, faces and cyclic pairs.
pub fn topology(mesh: &Mesh) -> MeshTopology {
    let ni = mesh.n_internal_faces;
    let internal = (0..ni).flat_map(|f| {
        [mesh.owner[f], mesh.neighbour[f]]
            .map(|c| (c as usize, mesh.face_centres[f], mesh.face_areas[f]))
    });
    let boundary = mesh.patches.iter().flat_map(|p| {
        p.face_cells.iter().enumerate().map(|(i, &c)| {
            let f = p.start + i;
            (c as usize, mesh.face_centres[f], mesh.face_areas[f])
        })
    });
    let boxes = void_fraction::cell_boxes(
        mesh.cell_centres,
        mesh.cell_volumes,
        internal.chain(boundary),
    );
    MeshTopology::new(
        mesh.cell_centres.to_vec(),
        mesh.cell_volumes.to_vec(),
        &mesh.owner[..ni],
        mesh.neighbour,
    )
    .with_periodic(&periodic_faces(mesh))
    .with_boxes(boxes)
}

/// The mesh's extent along `g` (the largest minus the smallest face-centre height, all ranks).
pub fn extent_along(mesh: &crate::foam::Mesh, g: [f64; 3]) -> f64 {
    let (lo, hi) = mesh
        .face_centres
        .iter()
        .map(|x| x[0] * g[0] + x[1] * g[1] + x[2] * g[2])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), h| {
            (lo.min(h), hi.max(h))
        });
    // over all ranks' subdomains (collective in a parallel run)
    use crate::foam::parallel::Op;
    let (lo, hi) = (
        mesh.comms.reduced(lo, Op::Min).unwrap_or(lo),
        mesh.comms.reduced(hi, Op::Max).unwrap_or(hi),
    );
    let mag = (g[0] * g[0] + g[1] * g[1] + g[2] * g[2]).sqrt();
    if mag > 0.0 && hi > lo {
        (hi - lo) / mag
    } else {
        0.0
    }
}
