//! The kick of the displaced fluid: with `useDDTvoidfraction on` the pressure equation has
//! the source d(eps_f)/dt, so a grain whose mapped solid volume jumps from one cell to the
//! next as it crosses a face pushes the jump's volume dV through the fluid within one CFD
//! step. A grain that lingers near a face (a neutrally buoyant grain drifting with a shear)
//! can lock into that return flow: its speed grows over some 10 steps and then holds at
//! about `dV / (2 D A eps_f deltaT)` (A the face area, D the mesh's dimensions, eps_f what
//! the grain leaves of its cell: the flow is interstitial), crossing faces again and again.
//!
//! Measured (docs/stability.md, "The displaced fluid's kick"), the Couette shear, the largest
//! speed of a grain relative to the shear over the estimate: on the study's 2D mesh, centre at
//! SR 1, deltaT 2.5e-3 ... 1e-2 s: 0.87-0.91 (1.19 over 4 s at 1e-2 s); centre at SR 2.5: 0.96,
//! at SR 5: 0.69; divided at SR 1: 0.34, at SR 2.5: 0.65; the porous sphere (a = 4) at SR 1:
//! 1.31. On a 3D mesh (4 cells across z, cyclic), centre at SR 1, deltaT 2.5e-3, 3e-3, 3.75e-3
//! s: 0.87, 0.87, 0.88 where a grain locked in (at 5e-3 s none did over 2 s).

use super::super::void_fraction::{CellLocator, Mapping, MeshTopology, Particle};
use super::CouplingProperties;

/// Placements of a grain along the line between two cell centres in [`largest_jump`]'s finer
/// scan (the coarser one has half as many).
const SCAN: usize = 128;

/// A jump of a grain's mapped solid volume where it crosses a face.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jump {
    /// The solid volume that moves at once, m3.
    pub volume: f64,
    /// The face's area, m2.
    pub area: f64,
    /// The void fraction the grain leaves in the smaller of the two cells.
    pub eps: f64,
    /// The volume over the grain's: 1 when the whole grain moves into the next cell at once
    /// (centre), a part of it for the divided model's sub-volumes or a kernel's edge cells.
    pub fraction: f64,
}

impl Jump {
    /// The whole grain (at least half of it) moves at once: the centre model's jump, the one
    /// measured to fail (docs/stability.md, "The displaced fluid's kick"; the divided model,
    /// 0.375 of the grain, ran at every deltaT tried).
    pub fn whole(&self) -> bool {
        self.fraction >= 0.5
    }
}

/// The largest jump of one grain's mapped solid volume in a cell (relative to the face area
/// and the void fraction left), as the grain of `radius` moves from the centre of cell `c` to
/// the centre of a neighbour (each neighbour in turn). The jump is the part of the largest change between two placements that
/// does not shrink with their spacing: with `d1` the largest change at [`SCAN`] / 2 steps
/// and `d2` at [`SCAN`] steps, `2 d2 - d1` (a step J plus a slope G: `d = J + G delta`).
/// The centre model jumps by the whole V_p, the divided model by its sub-volumes, a
/// smooth kernel not at all.
pub fn largest_jump(
    props: &mut CouplingProperties,
    topo: &MeshTopology,
    locator: &dyn CellLocator,
    c: usize,
    radius: f64,
) -> Option<Jump> {
    let alpha_min = props.alpha_min;
    let mut worst: Option<Jump> = None;
    let mut mapped = Mapping::new();
    let mut key = 0;
    for &n in &topo.adjacency[topo.offsets[c]..topo.offsets[c + 1]] {
        let (a, b) = (topo.centres[c], topo.centres[n]);
        // the solid volume per cell with the grain at fraction f of the way (sparse)
        let mut place = |f: f64| -> Option<Vec<(usize, f64)>> {
            let position: [f64; 3] = std::array::from_fn(|d| a[d] + f * (b[d] - a[d]));
            let hint = if f < 0.5 { c } else { n };
            let cell = locator.find_cell(position, Some(hint))?;
            // distinct keys: nothing remembered from one placement is reused for another
            key += 1;
            let grain = Particle {
                position,
                radius,
                cell: Some(cell),
                key,
            };
            props
                .void_fraction
                .map(topo, locator, &[grain], &mut mapped);
            Some(mapped.weights[0].clone())
        };
        let Some(placements) = (0..=SCAN)
            .map(|i| place(i as f64 / SCAN as f64))
            .collect::<Option<Vec<_>>>()
        else {
            continue;
        };
        let largest_change = |stride: usize| {
            placements
                .iter()
                .step_by(stride)
                .zip(placements.iter().step_by(stride).skip(1))
                .map(|(p, q)| change(topo, p, q))
                .fold(0.0, f64::max)
        };
        let vp = 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3);
        let jump = (2.0 * largest_change(1) - largest_change(2)).max(0.0) * vp;
        // a hexahedron's face: its volume over the centre distance (from the smaller cell:
        // the smaller estimate, the larger kick)
        let distance = a
            .iter()
            .zip(&b)
            .map(|(x, y)| (x - y) * (x - y))
            .sum::<f64>()
            .sqrt();
        let area = topo.volumes[c].min(topo.volumes[n]) / distance;
        // the fluid left in the grain's cell: the flow through it is interstitial
        let eps = (1.0 - vp / topo.volumes[c].min(topo.volumes[n])).max(alpha_min);
        let this = Jump {
            volume: jump,
            area,
            eps,
            fraction: jump / vp,
        };
        if worst.is_none_or(|w| this.flux() > w.flux()) {
            worst = Some(this);
        }
    }
    worst
}

/// The largest change of a cell's weight between two sparse weight lists `p` and `q`, times
/// the share of the grain (after the move, `q`) in that cell and its face neighbours: the
/// return flow of a jump passes through those cells, and the drag sees the cell velocities
/// weighted as the grain's volume is (1 for the centre model, whose whole grain jumps into
/// the next cell; a few kernel cells' weights for a porous sphere's edge cell).
fn change(topo: &MeshTopology, p: &[(usize, f64)], q: &[(usize, f64)]) -> f64 {
    let weight = |list: &[(usize, f64)], cell: usize| {
        list.iter()
            .filter(|(c, _)| *c == cell)
            .map(|(_, w)| w)
            .sum::<f64>()
    };
    p.iter()
        .chain(q)
        .map(|&(cell, _)| {
            let around = &topo.adjacency[topo.offsets[cell]..topo.offsets[cell + 1]];
            let seen = weight(q, cell) + around.iter().map(|&n| weight(q, n)).sum::<f64>();
            (weight(q, cell) - weight(p, cell)).abs() * seen.min(1.0)
        })
        .fold(0.0, f64::max)
}

impl Jump {
    /// Volume over area and void fraction: the interstitial return flow times D deltaT.
    fn flux(&self) -> f64 {
        self.volume / (self.area * self.eps)
    }

    /// The speed at which the displaced fluid carries a grain back across the face: the
    /// return flow `volume / (2 dims area eps delta_t)` of the CFD step, as much of it as a
    /// grain of response time `tau` follows within the `coupling_time` the DEM holds that
    /// fluid velocity (implicit drag: 1 - exp(-coupling_time / tau)).
    pub fn kick_speed(&self, dims: usize, delta_t: f64, coupling_time: f64, tau: f64) -> f64 {
        let flow = self.flux() / (2.0 * dims as f64 * delta_t);
        flow * (1.0 - (-coupling_time / tau).exp())
    }
}

#[cfg(test)]
mod tests {
    use super::Jump;

    /// The Couette centre run at SR 1 (module docs): V_p = pi/6 1e-12 m3 through a face of
    /// 1e-8 m2, eps_f 0.476, a 2D mesh, deltaT 5e-3 s, a grain of tau 5.7e-5 s: 5.495e-3 m/s
    /// (measured 5.0e-3); at 2.5e-3 s twice that; a heavy grain follows a fraction.
    #[test]
    fn the_couette_centre_kick() {
        let vp = std::f64::consts::PI / 6.0 * 1e-12;
        let jump = Jump {
            volume: vp,
            area: 1e-8,
            eps: 1.0 - vp / 1e-12,
            fraction: 1.0,
        };
        assert!(jump.whole());
        let k = jump.kick_speed(2, 5e-3, 5e-3, 5.7e-5);
        // V_p / (2 D A eps_f deltaT) = 5.23599e-13 / (4 x 1e-8 x 0.476401 x 5e-3)
        assert!((k - 5.49536e-3).abs() < 1e-8, "{k}");
        let k2 = jump.kick_speed(2, 2.5e-3, 2.5e-3, 5.7e-5);
        assert!((k2 / k - 2.0).abs() < 1e-9);
        // tau 100 deltaT: 1 - exp(-0.01) of it
        let slow = jump.kick_speed(2, 5e-3, 5e-3, 0.5);
        assert!((slow / k - 0.00995).abs() < 1e-4, "{}", slow / k);
        // a 3D mesh: two thirds of the 2D value
        assert!((jump.kick_speed(3, 5e-3, 5e-3, 5.7e-5) / k - 2.0 / 3.0).abs() < 1e-12);
    }
}
