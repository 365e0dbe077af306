//! The clip at eps_min that keeps the solid volume (docs/stability.md, "Clipping at alphaMin").
//!
//! A cell whose grains leave less than eps_min of it to the fluid holds more solid than
//! (1 - eps_min) V. Dropping the excess (the clip of CFDEMcoupling) changes the mesh's fluid
//! volume as the grains move, which a closed incompressible box cannot follow: alpha left
//! [0, 1] (stabilityPourAlphaMinLimit, stabilityPourSRLimit). Here the excess is passed on
//! instead: breadth-first over face neighbours and cyclic faces from the full cell, ring by
//! ring (the cells one face hop away, then two, ...), each ring's cells taking it in
//! proportion to their room (1 - eps_min) V - solid until the excess is placed. Full cells
//! are passed through. The cells are done in index order, each against the room the earlier
//! ones left, so a cell that receives never exceeds its room and a full cell never receives:
//! every transfer is one hop from the solid the models mapped.
//!
//! The particles' weights follow the same transfers (a particle holding the share w of a full
//! cell that sends the fraction t_d of its solid to cell d gets w t_d more in d and w (1 -
//! sum t_d) left in the full cell), so the fluid seen by a particle and the forces it gives
//! the fluid (Ksl, the explicit force) are spread over the cells that hold its volume, and
//! the solid volume stays the weighted sum of the particles' volumes. Only what finds no room
//! (every cell reachable is full) stays in its cell and is clipped as before,
//! [`super::Mapping::dropped_volume`]. A mapping whose cells none exceed the room is not
//! touched: runs that never clip are unchanged bit for bit.

use super::{add_weight, MeshTopology};

/// The face and periodic neighbours of the cells, copied from the mesh by the models' `map`
/// (the mesh is static: later maps only compare), so that the clip can pass the excess on.
/// A cache, not part of the mapping's value: two mappings compare equal whatever it holds.
#[derive(Debug, Clone, Default)]
pub struct Neighbourhood {
    /// CSR offsets of the face neighbours ([`MeshTopology::offsets`]).
    offsets: Vec<usize>,
    /// Face neighbours ([`MeshTopology::adjacency`]).
    adjacency: Vec<usize>,
    /// CSR offsets of the periodic links ([`MeshTopology::periodic_offsets`]).
    periodic_offsets: Vec<usize>,
    /// The cells across cyclic faces.
    periodic: Vec<usize>,
}

impl PartialEq for Neighbourhood {
    /// Always equal: a cache of the mesh, not part of a mapping.
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl Neighbourhood {
    /// Takes `topo`'s neighbours if they differ from those held.
    pub fn update(&mut self, topo: &MeshTopology) {
        let same = self.offsets == topo.offsets
            && self.adjacency == topo.adjacency
            && self.periodic_offsets == topo.periodic_offsets
            && self.periodic.len() == topo.periodic.len()
            && self
                .periodic
                .iter()
                .zip(&topo.periodic)
                .all(|(a, b)| *a == b.0);
        if !same {
            self.offsets.clone_from(&topo.offsets);
            self.adjacency.clone_from(&topo.adjacency);
            self.periodic_offsets.clone_from(&topo.periodic_offsets);
            self.periodic.clear();
            self.periodic.extend(topo.periodic.iter().map(|l| l.0));
        }
    }

    /// Whether the neighbours are those of a mesh of `n` cells.
    fn fits(&self, n: usize) -> bool {
        self.offsets.len() == n + 1 && self.periodic_offsets.len() == n + 1
    }

    /// The cells sharing a face or a cyclic face with `c`.
    fn of(&self, c: usize) -> impl Iterator<Item = usize> + '_ {
        let faces = &self.adjacency[self.offsets[c]..self.offsets[c + 1]];
        let cyclic = &self.periodic[self.periodic_offsets[c]..self.periodic_offsets[c + 1]];
        faces.iter().chain(cyclic).copied()
    }
}

/// Passes the solid volume above (1 - eps_min) V of every cell on to its neighbours (see the
/// module documentation), moving the particles' weights with it; returns the volume that
/// found no room (left in its cell, to be clipped). `solid` and `weights` are the mapping's;
/// `full` lists the cells above their room, ascending.
pub(super) fn pass_on(
    near: &Neighbourhood,
    volumes: &[f64],
    eps_min: f64,
    full: &[usize],
    solid: &mut [f64],
    weights: &mut [Vec<(usize, f64)>],
) -> f64 {
    let n = volumes.len();
    let room = |s: &[f64], c: usize| ((1.0 - eps_min) * volumes[c] - s[c]).max(0.0);
    if !near.fits(n) {
        return full
            .iter()
            .map(|&c| -room_signed(solid, volumes, eps_min, c))
            .sum();
    }
    // the particles holding a share of each full cell
    let mut slot = vec![usize::MAX; n];
    for (k, &c) in full.iter().enumerate() {
        slot[c] = k;
    }
    let mut holders: Vec<Vec<usize>> = vec![Vec::new(); full.len()];
    for (p, w) in weights.iter().enumerate() {
        for &(c, _) in w {
            if slot[c] != usize::MAX {
                holders[slot[c]].push(p);
            }
        }
    }
    let mut seen = vec![false; n];
    let (mut ring, mut next, mut given, mut visited) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut dropped = 0.0;
    for (k, &c) in full.iter().enumerate() {
        let before = solid[c];
        let mut excess = -room_signed(solid, volumes, eps_min, c);
        given.clear();
        ring.clear();
        ring.push(c);
        visited.clear();
        visited.push(c);
        seen[c] = true;
        while excess > 0.0 && !ring.is_empty() {
            next.clear();
            for &r in &ring {
                for nb in near.of(r) {
                    if !seen[nb] {
                        seen[nb] = true;
                        visited.push(nb);
                        next.push(nb);
                    }
                }
            }
            let total: f64 = next.iter().map(|&d| room(solid, d)).sum();
            if total <= 0.0 {
                std::mem::swap(&mut ring, &mut next);
                continue;
            }
            let share = (excess / total).min(1.0);
            for &d in &next {
                let t = share * room(solid, d);
                if t > 0.0 {
                    solid[d] += t;
                    given.push((d, t));
                }
            }
            excess = if share < 1.0 { 0.0 } else { excess - total };
            std::mem::swap(&mut ring, &mut next);
        }
        for &v in &visited {
            seen[v] = false;
        }
        dropped += excess.max(0.0);
        let moved: f64 = given.iter().map(|&(_, t)| t).sum();
        if moved <= 0.0 {
            continue;
        }
        solid[c] = before - moved;
        let kept = 1.0 - moved / before;
        for &p in &holders[k] {
            let w = &mut weights[p];
            let Some(i) = w.iter().position(|&(cell, _)| cell == c) else {
                continue;
            };
            let share = w[i].1;
            w[i].1 = share * kept;
            for &(d, t) in &given {
                add_weight(w, d, share * t / before);
            }
        }
    }
    dropped
}

/// eps_f = max(1 - solid / V, eps_min) into `out`; the number of cells below eps_min.
pub(super) fn fluid_fraction(
    solid: &[f64],
    volumes: &[f64],
    eps_min: f64,
    out: &mut [f64],
) -> usize {
    let mut clipped = 0;
    for ((e, &s), &v) in out.iter_mut().zip(solid).zip(volumes) {
        let eps = 1.0 - s / v;
        if eps < eps_min {
            clipped += 1;
            *e = eps_min;
        } else {
            *e = eps;
        }
    }
    clipped
}

/// (1 - eps_min) V - solid of cell `c`: negative in a cell above its room.
fn room_signed(solid: &[f64], volumes: &[f64], eps_min: f64, c: usize) -> f64 {
    (1.0 - eps_min) * volumes[c] - solid[c]
}

#[cfg(test)]
mod tests {
    use super::super::test_mesh::{assert_sound_weights, BoxMesh, Rng};
    use super::super::{
        new_model, Mapping, MeshTopology, Particle, VoidFractionProps, MODEL_NAMES,
    };

    /// The checks of a kept clip: no cell below `eps_min`, the solid volume sum (1 - eps_f) V
    /// equal to the located particles' volume to 1e-12 relative, each cell's solid the sum of
    /// the particles' volumes times their weights (1e-12 of the largest cell's room), and the
    /// weights positive, each cell once, summing to 1.
    fn assert_kept(
        what: &str,
        m: &Mapping,
        particles: &[Particle],
        volumes: &[f64],
        eps: &[f64],
        eps_min: f64,
    ) {
        let located: f64 = particles
            .iter()
            .filter(|p| p.cell.is_some())
            .map(Particle::volume)
            .sum();
        let kept: f64 = eps.iter().zip(volumes).map(|(e, v)| (1.0 - e) * v).sum();
        assert!(
            (kept - located).abs() <= 1e-12 * located,
            "{what}: sum (1 - eps_f) V = {kept}, the particles' volume {located} (dropped {})",
            m.dropped_volume
        );
        assert!(
            eps.iter().all(|&e| e >= eps_min),
            "{what}: a cell below eps_min"
        );
        assert_eq!(m.dropped_volume, 0.0, "{what}");
        let mut from_weights = vec![0.0; volumes.len()];
        for (p, w) in particles.iter().zip(&m.weights) {
            for &(c, f) in w {
                from_weights[c] += p.volume() * f;
            }
            if !w.is_empty() {
                assert_sound_weights(what, w);
            }
        }
        let scale = volumes.iter().fold(0.0, |a: f64, &v| a.max(v));
        for (c, (a, b)) in from_weights.iter().zip(&m.solid_volume).enumerate() {
            assert!(
                (a - b).abs() <= 1e-12 * scale,
                "{what}: cell {c}: {a} vs {b}"
            );
        }
    }

    /// `n` grains of radius `r` at random in the box [lo, hi].
    fn grains(
        mesh: &BoxMesh,
        rng: &mut Rng,
        n: usize,
        r: f64,
        lo: [f64; 3],
        hi: [f64; 3],
    ) -> Vec<Particle> {
        (0..n)
            .map(|_| mesh.particle([0, 1, 2].map(|i| rng.uniform(lo[i], hi[i])), r))
            .collect()
    }

    /// A cube of n^3 cells of 0.1 and `count` grains of radius `r` at random (seed `seed`)
    /// in its corner [0, hi]^3.
    fn cube(
        n: usize,
        seed: u64,
        count: usize,
        r: f64,
        hi: f64,
    ) -> (BoxMesh, MeshTopology, Vec<Particle>) {
        let side = 0.1 * n as f64;
        let mesh = BoxMesh::uniform([n; 3], [0.0; 3], [side; 3]);
        let topo = mesh.topology();
        let mut rng = Rng::new(seed);
        let particles = grains(&mesh, &mut rng, count, r, [0.0; 3], [hi; 3]);
        (mesh, topo, particles)
    }

    /// 60 grains of radius 0.03 at random in the corner [0, 0.2]^3 of a 6^3 box of cells of
    /// 0.1, mapped by the centre model: the topology, the grains, the mapping.
    fn centre_pile() -> (MeshTopology, Vec<Particle>, Mapping) {
        let (mesh, topo, particles) = cube(6, 11, 60, 0.03, 0.2);
        let mut model = new_model("centre", &VoidFractionProps::default()).unwrap();
        let mut m = Mapping::new();
        model.map(&topo, &mesh, &particles, &mut m);
        (topo, particles, m)
    }

    /// 60 grains piled by the centre model into the 8 cells of one corner of a 6^3 box (solid
    /// fraction up to 2.5 there): every cell keeps eps_min or more, the volume is kept, and
    /// the particles' weights follow it into the cells that took it.
    #[test]
    fn a_pile_passes_its_excess_to_the_neighbours() {
        let (topo, particles, mut m) = centre_pile();
        let mut eps = vec![0.0; topo.n_cells()];
        let clipped = m.void_fraction(&topo.volumes, 0.3, &mut eps);
        assert!(clipped >= 4, "{clipped} full cells");
        assert_kept("centre pile", &m, &particles, &topo.volumes, &eps, 0.3);
        let spread = m.weights.iter().filter(|w| w.len() > 1).count();
        assert!(
            spread > 10,
            "{spread} particles spread over more than their cell"
        );
    }

    /// The same pile with the excess dropped (a mapping without the mesh's neighbours: the
    /// clip before this fix) breaks the volume check, so the check above can fail.
    #[test]
    fn dropping_the_excess_is_caught() {
        let (topo, particles, mut m) = centre_pile();
        m.neighbourhood = Default::default();
        let total = m.total_solid_volume();
        let mut eps = vec![0.0; topo.n_cells()];
        m.void_fraction(&topo.volumes, 0.3, &mut eps);
        let kept: f64 = eps
            .iter()
            .zip(&topo.volumes)
            .map(|(e, v)| (1.0 - e) * v)
            .sum();
        assert!(
            m.dropped_volume > 0.1 * total,
            "dropped {}",
            m.dropped_volume
        );
        assert!(
            (kept + m.dropped_volume - total).abs() <= 1e-12 * total,
            "what is kept and what is dropped make the whole"
        );
        let caught = std::panic::catch_unwind(|| {
            assert_kept("dropped", &m, &particles, &topo.volumes, &eps, 0.3)
        });
        assert!(caught.is_err(), "the volume check misses a dropped excess");
    }

    /// Every model, dense random piles (up to 3 times the room of their cells) on a graded
    /// mesh and on a mesh periodic in x and y (the excess crosses the cyclic faces): the
    /// checks of [`assert_kept`].
    #[test]
    fn every_model_keeps_the_volume_of_dense_piles() {
        let graded = BoxMesh::graded([7, 6, 5], [0.0; 3], [0.7, 0.6, 0.5], [1.5, 0.7, 1.2]);
        let cyclic = BoxMesh::uniform([6, 6, 4], [0.0; 3], [0.6, 0.6, 0.4]);
        let meshes: [(&str, &BoxMesh, MeshTopology); 2] = [
            ("graded", &graded, graded.topology()),
            (
                "cyclic",
                &cyclic,
                cyclic
                    .topology()
                    .with_periodic(&cyclic.periodic_faces(&[0, 1])),
            ),
        ];
        let props = VoidFractionProps {
            a: 2.0,
            ..VoidFractionProps::default()
        };
        let mut rng = Rng::new(0xc11b);
        for (mesh_name, mesh, topo) in &meshes {
            for name in MODEL_NAMES {
                let mut model = new_model(name, &props).unwrap();
                for (n, eps_min) in [(120, 0.3), (200, 0.5), (400, 0.1)] {
                    // a pile in one corner, across the cyclic planes of the periodic mesh
                    let particles = grains(mesh, &mut rng, n, 0.025, [0.0; 3], [0.18; 3]);
                    let mut m = Mapping::new();
                    model.map(topo, *mesh, &particles, &mut m);
                    let mut eps = vec![0.0; topo.n_cells()];
                    let clipped = m.void_fraction(&topo.volumes, eps_min, &mut eps);
                    let what = format!("{mesh_name}, {name}, {n} grains, eps_min {eps_min}");
                    assert!(clipped > 0, "{what}: nothing to pass on");
                    assert_kept(&what, &m, &particles, &topo.volumes, &eps, eps_min);
                }
            }
        }
    }

    /// A mapping without a cell below eps_min is not touched: eps_f, the solid volume and the
    /// weights are those of the plain formula, bit for bit.
    #[test]
    fn without_a_full_cell_nothing_changes() {
        let (mesh, topo, particles) = cube(5, 3, 30, 0.02, 0.5);
        for name in MODEL_NAMES {
            let mut model = new_model(name, &VoidFractionProps::default()).unwrap();
            let mut m = Mapping::new();
            model.map(&topo, &mesh, &particles, &mut m);
            let before = m.clone();
            let mut eps = vec![0.0; topo.n_cells()];
            assert_eq!(m.void_fraction(&topo.volumes, 0.3, &mut eps), 0, "{name}");
            assert_eq!(m, before, "{name}");
            for ((e, s), v) in eps.iter().zip(&m.solid_volume).zip(&topo.volumes) {
                assert_eq!(e.to_bits(), (1.0 - s / v).to_bits(), "{name}");
            }
        }
    }

    /// More solid than the room of the whole mesh: every cell ends at eps_min and what is
    /// left over is dropped, counted in `dropped_volume`.
    #[test]
    fn a_mesh_without_room_drops_the_rest() {
        let (mesh, topo, particles) = cube(3, 5, 250, 0.03, 0.3);
        let total: f64 = particles.iter().map(Particle::volume).sum();
        let room = 0.7 * topo.volumes.iter().sum::<f64>();
        assert!(total > room, "{total} fits in {room}");
        let mut m = Mapping::new();
        new_model("centre", &VoidFractionProps::default())
            .unwrap()
            .map(&topo, &mesh, &particles, &mut m);
        let mut eps = vec![0.0; topo.n_cells()];
        m.void_fraction(&topo.volumes, 0.3, &mut eps);
        assert!(eps.iter().all(|&e| (e - 0.3).abs() < 1e-12), "{eps:?}");
        assert!(
            (m.dropped_volume - (total - room)).abs() <= 1e-12 * total,
            "dropped {} of {}",
            m.dropped_volume,
            total - room
        );
    }

    /// A hand-built mapping (no neighbours): the excess is clipped.
    #[test]
    fn void_fraction_clips_at_eps_min() {
        let mut mapping = Mapping {
            solid_volume: vec![0.0, 0.25, 0.7, 2.0],
            ..Mapping::new()
        };
        let mut eps = [0.0; 4];
        let clipped = mapping.void_fraction(&[1.0, 0.5, 1.0, 1.0], 0.35, &mut eps);
        assert_eq!(clipped, 2);
        assert_eq!(eps, [1.0, 0.5, 0.35, 0.35]);
    }
}
