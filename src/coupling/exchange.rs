//! The particle exchange of a parallel coupled run (`mpirun -np N cfdemSolverVOF
//! -parallel`): all-to-all, as CFDEMcoupling's twoWayMPI (docs/parallel.md, "Coupled
//! runs").
//!
//! LIGGGHTS runs on the same ranks with its own spatial decomposition (its `processors`
//! grid), OpenFOAM on decomposePar's. Each coupling step:
//!
//! 1. every rank gathers all particles (id, position, velocity, radius) from all DEM ranks
//!    ([`gather`], Pstream's gatherList/scatterList through the shim), in the order of their
//!    ids, so all ranks hold the same arrays whatever the two decompositions;
//! 2. every rank locates them in its own subdomain; a particle found by several ranks (a
//!    centre on a processor face) belongs to the lowest of them, a particle found by none
//!    has left the mesh ([`settle_owners`]);
//! 3. every rank maps every particle onto its own cells: the centre model only the particle
//!    it owns; the models that spread a particle (divided, porous sphere, kernel, overlap)
//!    with the few numbers that tie a particle's cells together agreed over the ranks
//!    ([`spread_mapper`], src/coupling/void_fraction/spread.rs);
//! 4. each rank computes its cells' part of the fluid state at every particle (u, eps, rho,
//!    mu, grad p, ... weighted by its own weights) and the parts are summed over the ranks
//!    ([`sum_fluid`], listCombineGather/Scatter: the same bits everywhere), so that every
//!    rank computes every particle's forces alike — a force with a history per particle
//!    (virtualMassForce's slip) keeps it alike on every rank — and spreads them over its own
//!    cells (Ksl, Us) with its own weights;
//! 5. each DEM rank writes the forces of its own atoms (by id) into LIGGGHTS.
//!
//! Cost per rank and coupling step: memory and traffic O(N_particles) (8 doubles a particle
//! gathered, 15 summed, N flags gathered from each rank; divided: one cell per sample point
//! gathered from each rank; the cell models: 2 doubles a particle summed; all spreading
//! models: 6 doubles a particle summed), and a locate of every particle in the subdomain (a
//! particle of another subdomain costs this rank an octree search; divided: also its sample
//! points, unless the particle's box misses the subdomain's; the cell models: a test of the
//! cells next to the processor patches per particle).
//!
//! Only what can be done exactly this way runs in parallel ([`refuse_unsupported`]):
//! `fluidVelocityModel cellAverage` (and either smoothingModel).

use std::path::PathBuf;

use super::dem::ParticleData;
use super::fluid_velocity::{kernel_cells, KernelCell};
use super::forces::FluidAtParticle;
use super::properties::{CouplingProperties, FILE};
use super::void_fraction::{MeshTopology, Particle, Ranks, SpreadMapper};
use crate::error::{Error, Result};
use crate::foam::parallel::{allgather, par_run, rank, sum_list, Op};
use crate::foam::{Case, Mesh};

/// Doubles per particle gathered: id, x, v, radius.
const GATHERED: usize = 8;

/// Doubles per particle summed: the fluid state (u, eps, rho, mu, grad p, div tau, surface
/// tension).
const SUMMED: usize = 15;

/// The case folder that holds the undecomposed case (constant/, the DEM script's relative
/// path): the case itself, or in a parallel run the parent of this rank's `processor<N>`.
pub fn case_root(case: &Case) -> PathBuf {
    let dir = PathBuf::from(case.path());
    if par_run() {
        if let Some(parent) = dir.parent() {
            return parent.to_path_buf();
        }
    }
    dir
}

/// The folder of the master's time directories (LIGGGHTS' restart files are written by the
/// master alone): the case, or `processor0` in a parallel run.
pub fn master_dir(case: &Case) -> PathBuf {
    if par_run() {
        case_root(case).join("processor0")
    } else {
        PathBuf::from(case.path())
    }
}

/// Whether this process is the master (rank 0, or a serial run).
pub fn is_master() -> bool {
    !par_run() || rank() == 0
}

/// All particles of all DEM ranks from this rank's `local` ones, ordered by id, and for
/// each local particle its index in them. Collective.
pub fn gather(local: &ParticleData) -> Result<(ParticleData, Vec<usize>)> {
    let mut packed = Vec::with_capacity(GATHERED * local.id.len());
    for i in 0..local.id.len() {
        packed.push(f64::from(local.id[i]));
        packed.extend_from_slice(&local.x[i]);
        packed.extend_from_slice(&local.v[i]);
        packed.push(local.radius[i]);
    }
    let all = allgather(&packed)?;
    let mut rows: Vec<&[f64]> = all.chunks_exact(GATHERED).collect();
    rows.sort_by(|a, b| a[0].total_cmp(&b[0]));
    let mut out = ParticleData::default();
    for r in &rows {
        out.id.push(r[0] as i32);
        out.x.push([r[1], r[2], r[3]]);
        out.v.push([r[4], r[5], r[6]]);
        out.radius.push(r[7]);
    }
    let index = local
        .id
        .iter()
        .map(|id| {
            out.id.binary_search(id).map_err(|_| {
                Error::Usage(format!(
                    "particle {id} is missing from the gathered particles"
                ))
            })
        })
        .collect::<Result<Vec<usize>>>()?;
    Ok((out, index))
}

/// After each rank located every particle in its subdomain: a particle found by several
/// ranks is kept by the lowest (its cell is cleared on the others), and the ids of the
/// particles no rank found (they left the mesh) are returned. In a serial run: the ids of
/// the particles without a cell. Collective.
pub fn settle_owners(located: &mut [Particle], ids: &[i32]) -> Result<Vec<i32>> {
    let unfound = |located: &[Particle]| -> Vec<i32> {
        located
            .iter()
            .zip(ids)
            .filter(|(p, _)| p.cell.is_none())
            .map(|(_, id)| *id)
            .collect()
    };
    if !par_run() {
        return Ok(unfound(located));
    }
    let n = located.len();
    let flags: Vec<f64> = located
        .iter()
        .map(|p| f64::from(u8::from(p.cell.is_some())))
        .collect();
    let all = allgather(&flags)?;
    if n > 0 && all.len() % n != 0 {
        return Err(Error::Usage(format!(
            "the ranks located different particle counts ({} flags for {n} particles)",
            all.len()
        )));
    }
    let me = usize::try_from(rank()).unwrap_or(0);
    let mut lost = Vec::new();
    for (i, p) in located.iter_mut().enumerate() {
        let owner = (0..all.len() / n.max(1)).find(|r| all[r * n + i] > 0.0);
        match owner {
            None => lost.push(ids[i]),
            Some(r) if r != me => p.cell = None,
            Some(_) => {}
        }
    }
    Ok(lost)
}

/// [`settle_owners`] at the start of a run: the index of the first particle no rank
/// found (it starts outside the mesh), if any.
pub fn first_unlocated(located: &mut [Particle], ids: &[i32]) -> Result<Option<usize>> {
    let outside = settle_owners(located, ids)?;
    Ok(outside
        .first()
        .and_then(|id| ids.iter().position(|j| j == id)))
}

/// The largest fluid speed |U| over the cells of all ranks.
pub fn max_speed(case: &Case) -> Result<f64> {
    let local = case
        .u()
        .iter()
        .map(|u| (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt())
        .fold(0.0, f64::max);
    Ok(case.mesh().comms.reduced(local, Op::Max)?)
}

/// Sum the fluid states at the particles over the ranks (each rank's part from its own
/// cells, zero where a particle has none), the same bits on every rank, so that every rank
/// computes every particle's forces alike. Nothing in a serial run. Collective.
pub fn sum_fluid(fluid: &mut [FluidAtParticle]) -> Result<()> {
    if !par_run() {
        return Ok(());
    }
    let mut v = Vec::with_capacity(SUMMED * fluid.len());
    for u in fluid.iter() {
        v.extend_from_slice(&u.u);
        v.extend_from_slice(&[u.eps, u.rho, u.mu]);
        v.extend_from_slice(&u.grad_p);
        v.extend_from_slice(&u.div_tau);
        v.extend_from_slice(&u.surface_tension);
    }
    sum_list(&mut v)?;
    for (i, u) in fluid.iter_mut().enumerate() {
        let r = &v[SUMMED * i..SUMMED * (i + 1)];
        u.u = [r[0], r[1], r[2]];
        (u.eps, u.rho, u.mu) = (r[3], r[4], r[5]);
        u.grad_p = [r[6], r[7], r[8]];
        u.div_tau = [r[9], r[10], r[11]];
        u.surface_tension = [r[12], r[13], r[14]];
    }
    Ok(())
}

/// Every particle's kernel cells from every rank that holds some, on every rank, in rank
/// order (each rank's cells as its mapping lists them), so that every rank builds the same
/// kernels and keeps the same disturbance history of every particle (fluidVelocityModel
/// undisturbed): `weights[i]` are particle i's weights over this rank's cells. Collective.
pub fn gather_kernel_cells(
    topo: &MeshTopology,
    positions: &[[f64; 3]],
    weights: &[Vec<(usize, f64)>],
) -> Result<Vec<Vec<KernelCell>>> {
    const PER_CELL: usize = 5;
    let mut local = Vec::new();
    for (i, (x, w)) in positions.iter().zip(weights).enumerate() {
        if w.is_empty() {
            continue;
        }
        local.extend_from_slice(&[i as f64, w.len() as f64]);
        for c in kernel_cells(topo, *x, w) {
            local.extend_from_slice(&c.centre);
            local.extend_from_slice(&[c.weight, c.volume]);
        }
    }
    let all = allgather(&local)?;
    let mut out = vec![Vec::new(); positions.len()];
    let mut k = 0;
    while k + 2 <= all.len() {
        let (i, n) = (all[k] as usize, all[k + 1] as usize);
        k += 2;
        let cells = all.get(k..k + PER_CELL * n).ok_or_else(|| {
            Error::Usage("fluidVelocityModel: the gathered kernel cells are truncated (an exchange between the ranks failed)".into())
        })?;
        let list = out.get_mut(i).ok_or_else(|| {
            Error::Usage("fluidVelocityModel: a gathered kernel names an unknown particle (an exchange between the ranks failed)".into())
        })?;
        list.extend(cells.chunks_exact(PER_CELL).map(|c| KernelCell {
            centre: [c[0], c[1], c[2]],
            weight: c[3],
            volume: c[4],
        }));
        k += PER_CELL * n;
    }
    Ok(out)
}

/// OpenFOAM's ranks for the void fraction models' parallel mapping.
struct FoamRanks;

impl Ranks for FoamRanks {
    fn rank(&self) -> usize {
        usize::try_from(rank()).unwrap_or(0)
    }
    fn allgather(&self, local: &[f64]) -> Result<Vec<f64>> {
        Ok(allgather(local)?)
    }
    fn sum(&self, values: &mut [f64]) -> Result<()> {
        Ok(sum_list(values)?)
    }
}

/// The mapping across subdomains of the models that spread a particle over cells (divided,
/// porous sphere), in a parallel run with such a model: `None` in a serial run and for the
/// centre model. Refuses a mesh whose cyclic patches are cut by the decomposition
/// (processorCyclic) or that only some subdomains hold. Collective.
pub fn spread_mapper(
    props: &CouplingProperties,
    mesh: &Mesh,
    topo: &MeshTopology,
) -> Result<Option<SpreadMapper>> {
    if !par_run() || props.void_fraction.spread().is_none() {
        return Ok(None);
    }
    let processor = mesh.patches.iter().filter(|p| p.processor.is_some());
    let cut_cyclic = processor.clone().any(|p| p.kind != "processor");
    let comms = mesh.comms;
    let cut_cyclic = comms.reduced(f64::from(u8::from(cut_cyclic)), Op::Max)? > 0.0;
    let n_t = topo.translations.len() as f64;
    let uneven = comms.reduced(n_t, Op::Max)? != comms.reduced(n_t, Op::Min)?;
    if cut_cyclic || uneven {
        return Err(Error::input(
            FILE,
            "voidFractionModel",
            format!(
                "`-parallel`: voidFractionModel {} spreads a particle across the subdomains, \
                 which is not done across a cyclic patch that the decomposition cuts or that \
                 only some subdomains hold",
                props.void_fraction.name()
            ),
            "decompose along a direction without cyclic patches (system/decomposeParDict), \
             select `voidFractionModel centre;`, or run without -parallel",
        ));
    }
    let boundary = processor
        .flat_map(|p| p.face_cells.iter().map(|&c| c as usize))
        .collect();
    Ok(Some(SpreadMapper::new(topo, boundary)))
}

/// [`SpreadMapper::map`] on OpenFOAM's ranks. Collective.
pub fn map_across(
    mapper: &mut SpreadMapper,
    props: &CouplingProperties,
    topo: &MeshTopology,
    locator: &dyn super::void_fraction::CellLocator,
    particles: &[Particle],
    found: &[bool],
    out: &mut super::void_fraction::Mapping,
) -> Result<()> {
    let Some(spread) = props.void_fraction.spread() else {
        return Ok(());
    };
    mapper.map(spread, topo, locator, &FoamRanks, particles, found, out)
}

/// In a parallel run, refuse the models that the exchange cannot do exactly: the disturbance
/// fluid velocity models (a kernel description and history per particle over the cells of
/// several ranks). The smoothing runs in parallel (src/coupling/smoothing: the processor
/// faces and the reduced sums of its conjugate gradients).
pub fn refuse_unsupported(props: &CouplingProperties) -> Result<()> {
    if !par_run() {
        return Ok(());
    }
    let refuse = |key: &str, problem: String, fix: &str| {
        Err(Error::input(
            FILE,
            key,
            format!("`-parallel`: {problem}"),
            fix,
        ))
    };
    let vf = props.void_fraction.name();
    if vf != "centre" && props.void_fraction.spread().is_none() {
        return refuse(
            "voidFractionModel",
            format!(
                "voidFractionModel {vf} spreads a particle over cells of several subdomains, \
                 which the parallel exchange does not do for this model yet"
            ),
            "select voidFractionModel centre, divided, porousSphere, kernel or overlap, or run without -parallel (on the undecomposed case)",
        );
    }
    Ok(())
}

/// Remove Open MPI's launcher variables from a child process' environment, so that a
/// LIGGGHTS child started by a rank runs as a serial singleton instead of trying to join
/// the job of mpirun.
pub fn detach_from_mpirun(cmd: &mut std::process::Command) {
    for (k, _) in std::env::vars_os() {
        let k = k.to_string_lossy();
        if ["OMPI_", "PMIX_", "OPAL_", "PRTE_"]
            .iter()
            .any(|p| k.starts_with(p))
        {
            cmd.env_remove(&*k);
        }
    }
}
