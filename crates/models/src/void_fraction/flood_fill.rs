//! The flood fill of the models that weigh cells by their centres.

use super::MeshTopology;

/// A breadth-first flood fill over the cells around a particle, shared by the models that
/// weigh cells by their centres (porous sphere, B-spline): from the particle's cell over face
/// neighbours and cyclic faces, taking each cell once (by the shortest path in face hops) and
/// going on only from the cells taken (and from the particle's cell, always).
#[derive(Debug, Clone, Default)]
pub(crate) struct FloodFill {
    /// Per cell: the pass that last queued it.
    seen: Vec<u32>,
    /// Current pass.
    pass: u32,
    /// Queue: cells and the shift of their images (non-zero once the fill has crossed a
    /// cyclic face).
    queue: Vec<(usize, [f64; 3])>,
}

impl FloodFill {
    /// A fresh pass mark for `n` cells.
    fn next_pass(&mut self, n: usize) -> u32 {
        if self.seen.len() != n || self.pass == u32::MAX {
            self.seen.clear();
            self.seen.resize(n, 0);
            self.pass = 0;
        }
        self.pass += 1;
        self.pass
    }

    /// Fills `weights` (empty) from `cell`: `weight(c, x)` is the raw weight of cell `c`
    /// whose centre (or its periodic image next to the particle) is `x`, `None` for a cell
    /// outside the model's reach. The weights are then divided by their sum; if no cell is
    /// taken the whole volume goes to `cell`. Stops at `max_cells` cells (the first in
    /// breadth-first order, roughly the nearest) and returns whether it did.
    pub(crate) fn fill(
        &mut self,
        topo: &MeshTopology,
        cell: usize,
        max_cells: usize,
        weights: &mut Vec<(usize, f64)>,
        weight: impl FnMut(usize, [f64; 3]) -> Option<f64>,
    ) -> bool {
        let (capped, total) = self.collect(topo, &[(cell, [0.0; 3])], max_cells, weights, weight);
        if weights.is_empty() {
            weights.push((cell, 1.0));
        } else {
            weights.iter_mut().for_each(|(_, w)| *w /= total);
        }
        capped
    }

    /// The raw weights of the cells reached from `seeds` (cells and the shifts of their
    /// images), appended to `weights` (empty) in breadth-first order, and their sum: a seed
    /// is always searched from, the other cells only if taken. Stops at `max_cells` cells and
    /// returns whether it did.
    pub(crate) fn collect(
        &mut self,
        topo: &MeshTopology,
        seeds: &[(usize, [f64; 3])],
        max_cells: usize,
        weights: &mut Vec<(usize, f64)>,
        mut weight: impl FnMut(usize, [f64; 3]) -> Option<f64>,
    ) -> (bool, f64) {
        let pass = self.next_pass(topo.n_cells());
        let mut capped = false;
        let mut total = 0.0;
        self.queue.clear();
        for &(c, shift) in seeds {
            if self.seen[c] != pass {
                self.seen[c] = pass;
                self.queue.push((c, shift));
            }
        }
        let n_seeds = self.queue.len();
        let mut head = 0;
        while head < self.queue.len() {
            let (c, shift) = self.queue[head];
            let seed = head < n_seeds;
            head += 1;
            let x = topo.centres[c];
            match weight(c, [0, 1, 2].map(|i| x[i] + shift[i])) {
                Some(w) => {
                    if weights.len() == max_cells {
                        capped = true;
                        break;
                    }
                    weights.push((c, w));
                    total += w;
                }
                None if !seed => continue,
                None => {}
            }
            for &nb in topo.neighbours(c) {
                if self.seen[nb] != pass {
                    self.seen[nb] = pass;
                    self.queue.push((nb, shift));
                }
            }
            for &(nb, s) in topo.periodic_neighbours(c) {
                if self.seen[nb] != pass {
                    self.seen[nb] = pass;
                    self.queue.push((nb, [0, 1, 2].map(|i| shift[i] + s[i])));
                }
            }
        }
        (capped, total)
    }
}

/// The shifts of a cell centre's periodic images: 0 and the distinct sums of up to three of
/// `translations` (both directions of each cyclic pair are in the list).
pub(crate) fn image_shifts(translations: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let scale: f64 = translations
        .iter()
        .map(|t| t.iter().map(|x| x * x).sum::<f64>())
        .fold(0.0, f64::max);
    let mut shifts = vec![[0.0; 3]];
    for _ in 0..3 {
        let mut next = shifts.clone();
        for s in &shifts {
            for t in translations {
                let u = [0, 1, 2].map(|i| s[i] + t[i]);
                let known = next
                    .iter()
                    .any(|v| (0..3).map(|i| (v[i] - u[i]).powi(2)).sum::<f64>() <= 1e-18 * scale);
                if !known {
                    next.push(u);
                }
            }
        }
        shifts = next;
    }
    shifts
}

/// A [`FloodFill`] for the models that sum each cell's periodic images (kernel, overlap): the
/// image shifts of the mesh's translations, rebuilt when the mesh changes, and the cell cap.
#[derive(Debug, Clone)]
pub(crate) struct ImageFill {
    /// Cell cap per particle.
    max_cells: usize,
    /// The flood fill over the cells.
    fill: FloodFill,
    /// The periodic image shifts (zero first) and the translations they were built from.
    images: (Vec<[f64; 3]>, Vec<[f64; 3]>),
}

impl ImageFill {
    /// A fill of at most `max_cells` cells (at least 1).
    pub(crate) fn new(max_cells: usize) -> Self {
        ImageFill {
            max_cells: max_cells.max(1),
            fill: FloodFill::default(),
            images: (vec![[0.0; 3]], Vec::new()),
        }
    }

    /// The cell cap.
    pub(crate) fn max_cells(&self) -> usize {
        self.max_cells
    }

    /// [`FloodFill::fill`] from `cell` with `weight(c, shifts)`, the raw weight of cell `c`
    /// summed over its images at the given shifts of its centre.
    pub(crate) fn fill(
        &mut self,
        topo: &MeshTopology,
        cell: usize,
        weights: &mut Vec<(usize, f64)>,
        mut weight: impl FnMut(usize, &[[f64; 3]]) -> Option<f64>,
    ) -> bool {
        if self.images.1 != topo.translations {
            self.images = (image_shifts(&topo.translations), topo.translations.clone());
        }
        let shifts = &self.images.0;
        self.fill.fill(topo, cell, self.max_cells, weights, |c, _| {
            weight(c, shifts)
        })
    }
}
