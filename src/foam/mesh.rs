//! The plain data the shim hands out: the mesh and its patches, views of field patches and
//! of the coupling fields, solver performance, the time state and an LDU system.

use super::Comms;

/// Geometry of one boundary patch as the finite-volume discretisation sees it.
#[derive(Debug, Clone)]
pub struct Patch {
    /// Patch name (boundary file).
    pub name: String,
    /// fvPatch type: wall, patch, empty, symmetryPlane, wedge, cyclic, ...
    pub kind: String,
    /// First face of the patch in the global face numbering.
    pub start: usize,
    /// Number of finite-volume faces (0 for empty patches).
    pub size: usize,
    /// Processor or cyclic patch.
    pub coupled: bool,
    /// Cell next to each face.
    pub face_cells: &'static [i32],
    /// Linear interpolation weights of the face cell (the owner side) of each face.
    pub weights: &'static [f64],
    /// A cyclic patch: its partner patch and how the two are related (else `None`).
    pub cyclic: Option<Cyclic>,
    /// Coupled patches: the vectors from the face cell to the cell across each face
    /// (fvPatch::delta); empty for the other patches.
    pub delta: &'static [[f64; 3]],
    /// A processor (or processorCyclic) patch of a decomposed case: the cells across are on
    /// another rank, their values come from OpenFOAM's processor patch evaluation.
    pub processor: Option<Processor>,
}

/// A processor patch: how the two sides are related.
#[derive(Debug, Clone, Copy)]
pub struct Processor {
    /// The two sides are related by a translation or coincide (no rotation).
    pub parallel: bool,
}

/// The pairing of a cyclic patch with its partner: face `i` of the two patches is the same
/// face seen from either side.
#[derive(Debug, Clone, Copy)]
pub struct Cyclic {
    /// Index of the partner patch.
    pub neighbour_patch: usize,
    /// The partner is a translation of this patch (no rotation).
    pub parallel: bool,
    /// The cell across each face (the partner's face cells).
    pub neighbour_cells: &'static [i32],
}

impl Patch {
    /// Global face indices of the patch.
    pub fn faces(&self) -> std::ops::Range<usize> {
        self.start..self.start + self.size
    }
}

/// The static mesh: borrowed arrays of the fvMesh (OpenFOAM numbering).
#[derive(Debug, Clone)]
pub struct Mesh {
    /// Number of cells.
    pub n_cells: usize,
    /// Number of internal faces.
    pub n_internal_faces: usize,
    /// Number of faces (internal and boundary).
    pub n_faces: usize,
    /// Cell centres.
    pub cell_centres: &'static [[f64; 3]],
    /// Cell volumes.
    pub cell_volumes: &'static [f64],
    /// Owner cell of each internal face.
    pub owner: &'static [i32],
    /// Neighbour cell of each internal face.
    pub neighbour: &'static [i32],
    /// Face area vectors (Sf) of all faces.
    pub face_areas: &'static [[f64; 3]],
    /// Face centres of all faces.
    pub face_centres: &'static [[f64; 3]],
    /// |Sf| of all faces (0 on empty patches).
    pub mag_face_areas: &'static [f64],
    /// Linear interpolation weights (owner side) of the internal faces.
    pub weights: &'static [f64],
    /// Boundary patches in order.
    pub patches: Vec<Patch>,
    /// The other ranks of a parallel run (processor patches, reductions).
    pub comms: Comms,
}

/// One boundary patch of a volume or surface field.
#[derive(Debug)]
pub struct FieldPatch<'a> {
    /// fvPatchField type (zeroGradient, fixedValue, inletOutlet, ...).
    pub kind: String,
    /// Face values.
    pub values: &'a mut [f64],
    /// Whether the condition fixes the face value.
    pub fixes_value: bool,
    /// Processor/cyclic condition.
    pub coupled: bool,
    /// A wetting (alphaContactAngle) condition.
    pub contact_angle: bool,
}

/// The momentum exchange fields of UEqn (see [`Case::coupling_fields_mut`]).
pub struct CouplingFields<'a> {
    /// Implicit drag coefficient per unit volume, kg/(m3 s).
    pub ksl: &'a mut [f64],
    /// Drag-weighted mean particle velocity.
    pub us: &'a mut [[f64; 3]],
    /// Explicit force density on the fluid, N/m3.
    pub f_explicit: &'a mut [[f64; 3]],
}

/// Performance of a linear solve.
#[derive(Debug, Clone, Copy)]
pub struct SolverPerf {
    /// Initial residual.
    pub initial_residual: f64,
    /// Final residual.
    pub final_residual: f64,
    /// Iterations.
    pub n_iterations: i32,
}

/// Time state of the case.
#[derive(Debug, Clone, Copy)]
pub struct TimeInfo {
    /// Current time value.
    pub value: f64,
    /// Current time step.
    pub delta_t: f64,
    /// endTime of controlDict.
    pub end_time: f64,
    /// Time index (0 at start of a fresh run).
    pub time_index: i32,
    /// Time index at start.
    pub start_time_index: i32,
    /// The current time is a write time.
    pub write_time: bool,
    /// CPU time used.
    pub elapsed_cpu: f64,
    /// Wall clock time used.
    pub elapsed_clock: f64,
}

/// Matrix of a scalar equation in OpenFOAM's LDU layout with the patch coefficients of
/// fvMatrix.
pub struct LduSystem<'a> {
    /// Diagonal (cells), without the patch terms.
    pub diag: &'a [f64],
    /// Upper coefficients (internal faces).
    pub upper: &'a [f64],
    /// Lower coefficients (internal faces).
    pub lower: &'a [f64],
    /// Source (cells), without the patch terms.
    pub source: &'a [f64],
    /// fvMatrix::internalCoeffs of the patch faces (face-indexed, all faces; the
    /// internal-face entries are not read): added to the diagonal of the face cell.
    pub internal_coeffs: &'a [f64],
    /// fvMatrix::boundaryCoeffs of the patch faces (face-indexed): added to the source on
    /// non-coupled patches, the coupling to the cell across on cyclic ones.
    pub boundary_coeffs: &'a [f64],
}
