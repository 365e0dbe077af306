//! The flood fill of the models that weigh cells by their centres.

use super::MeshTopology;
use std::collections::HashMap;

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
        normalise(weights, cell, total);
        capped
    }

    /// The cells the last [`collect`](Self::collect) visited: those it took and those it
    /// tried and left (all of them evaluated unless it stopped at its cap).
    fn visited(&self) -> impl Iterator<Item = usize> + '_ {
        self.queue.iter().map(|&(c, _)| c)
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

/// Divides the raw weights of a fill by their sum `total`, or gives the whole volume to
/// `cell` when no cell was taken.
fn normalise(weights: &mut Vec<(usize, f64)>, cell: usize, total: f64) {
    if weights.is_empty() {
        weights.push((cell, 1.0));
    } else {
        weights.iter_mut().for_each(|(_, w)| *w /= total);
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
    /// [`fill_again`](Self::fill_again)'s memos.
    memos: Memos,
    /// The fills reused (unit tests).
    #[cfg(test)]
    reused: usize,
}

/// A fill remembered for the particle of one key: valid for a particle whose centre is in
/// the same cell, with the same scale (bit for bit), and within `reach` of `p` along every
/// axis. Within that reach no cell the fill visited can change between weighing something
/// and nothing, so a new fill would visit the same cells in the same order and take the same
/// ones: only their weights need computing again.
#[derive(Debug, Clone, Copy)]
struct Memo {
    /// The particle's key.
    key: u64,
    /// The fill's start cell (the particle's cell); `usize::MAX` for no memo.
    cell: usize,
    /// The particle's scale.
    scale: f64,
    /// The centre the fill was made for.
    p: [f64; 3],
    /// How far the centre may move along each axis (see [`ImageFill::fill_again`]).
    reach: f64,
    /// The cells taken, in the fill's order: `cells[start..start + len]` of its mapping's
    /// [`Memos`].
    start: usize,
    /// See `start`.
    len: usize,
}

impl Memo {
    /// No memo.
    const NONE: Memo = Memo {
        key: 0,
        cell: usize::MAX,
        scale: 0.0,
        p: [0.0; 3],
        reach: 0.0,
        start: 0,
        len: 0,
    };
}

/// The memos of the current mapping and of the last one, each in the order of its fills
/// (the particles' order: read in sequence while the order stays, found by key when the list
/// was reordered) with their cells in one array, and the cell count of the mesh they were
/// made on.
#[derive(Debug, Clone, Default)]
struct Memos {
    /// This mapping's memos, one per fill so far, and their cells.
    now: (Vec<Memo>, Vec<usize>),
    /// The last mapping's.
    last: (Vec<Memo>, Vec<usize>),
    /// The place in `last` of each key, built when a key is not at its place.
    places: Places,
    /// The mesh's cell count.
    n_cells: usize,
}

impl Memos {
    /// Starts a mapping: this mapping's memos become the last.
    fn begin(&mut self) {
        std::mem::swap(&mut self.now, &mut self.last);
        self.now.0.clear();
        self.now.1.clear();
        self.places.built = false;
    }

    /// Drops every memo.
    fn clear(&mut self) {
        *self = Memos {
            n_cells: self.n_cells,
            ..Memos::default()
        };
    }

    /// The last mapping's memo of `key` ([`Memo::NONE`] if none), looked for first at the
    /// place of this mapping's next fill.
    fn find(&mut self, key: u64) -> Memo {
        let (place, last) = (self.now.0.len(), &self.last.0);
        let found = match last.get(place) {
            // a key keeps its place while the list keeps its order (an unusable memo too)
            Some(m) if m.key == key => Some(place),
            _ => self.places.find(last, key),
        };
        found.map_or(Memo::NONE, |i| last[i])
    }
}

/// The place of each key in a list of memos, built at the first key not at its place in a
/// mapping (LIGGGHTS sorts its atoms at every `run`, so in most mappings of a moving bed):
/// a table indexed by the key when the keys are small (DEM ids are 1 ... N), a hash map
/// otherwise. Of equal keys the last place counts.
#[derive(Debug, Clone, Default)]
struct Places {
    /// Whether `table` or `map` holds the places of the current list.
    built: bool,
    /// place + 1 by key (0: none), when the keys are small.
    table: Vec<usize>,
    /// The places by key, when they are not.
    map: HashMap<u64, usize>,
}

impl Places {
    /// The place of `key` in `list` (built from it unless built since the last reset).
    fn find(&mut self, list: &[Memo], key: u64) -> Option<usize> {
        if !self.built {
            self.table.clear();
            self.map.clear();
            let largest = list.iter().map(|m| m.key).max().unwrap_or(0);
            if largest <= 4 * list.len() as u64 + 64 {
                self.table.resize(largest as usize + 1, 0);
                for (i, m) in list.iter().enumerate() {
                    self.table[m.key as usize] = i + 1;
                }
            } else {
                self.map
                    .extend(list.iter().enumerate().map(|(i, m)| (m.key, i)));
            }
            self.built = true;
        }
        if self.table.is_empty() {
            self.map.get(&key).copied()
        } else {
            let place = usize::try_from(key).map_or(0, |k| self.table.get(k).map_or(0, |&p| p));
            place.checked_sub(1)
        }
    }
}

impl ImageFill {
    /// A fill of at most `max_cells` cells (at least 1).
    pub(crate) fn new(max_cells: usize) -> Self {
        ImageFill {
            max_cells: max_cells.max(1),
            fill: FloodFill::default(),
            images: (vec![[0.0; 3]], Vec::new()),
            memos: Memos::default(),
            #[cfg(test)]
            reused: 0,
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
        self.update_images(topo);
        let shifts = &self.images.0;
        self.fill.fill(topo, cell, self.max_cells, weights, |c, _| {
            weight(c, shifts)
        })
    }

    /// The fills reused so far.
    #[cfg(test)]
    pub(crate) fn reused(&self) -> usize {
        self.reused
    }

    /// The image shifts of `topo`'s translations (the memos are dropped when they change).
    fn update_images(&mut self, topo: &MeshTopology) {
        if self.images.1 != topo.translations {
            self.images = (image_shifts(&topo.translations), topo.translations.clone());
            self.memos.clear();
        }
    }

    /// Starts a mapping of all particles: the fills of the last one are kept for
    /// [`fill_again`](Self::fill_again).
    pub(crate) fn begin(&mut self) {
        self.memos.begin();
    }

    /// [`fill`](Self::fill) for the particle of key `key` (see [`super::Particle::key`]),
    /// centre `p`, scale `scale`, with the same result bit for bit, made cheaper by
    /// remembering each particle's fill of the last mapping: a particle that moves little
    /// between two mappings is weighed on the cells it had, without trying the cells around
    /// them again. `reach(c, shifts)` is how far the centre may move along any axis with cell
    /// `c` sure to keep weighing something (or nothing), conservatively; negative for no
    /// reuse.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn fill_again(
        &mut self,
        topo: &MeshTopology,
        key: u64,
        cell: usize,
        (p, scale): ([f64; 3], f64),
        weights: &mut Vec<(usize, f64)>,
        mut weight: impl FnMut(usize, &[[f64; 3]]) -> Option<f64>,
        mut reach: impl FnMut(usize, &[[f64; 3]]) -> f64,
    ) -> bool {
        self.update_images(topo);
        if self.memos.n_cells != topo.n_cells() {
            self.memos.clear();
            self.memos.n_cells = topo.n_cells();
        }
        let mut memo = self.memos.find(key);
        let capped = self.fill_memo(
            topo,
            key,
            cell,
            (p, scale),
            &mut memo,
            weights,
            &mut weight,
            &mut reach,
        );
        self.memos.now.0.push(memo);
        capped
    }

    /// [`fill_again`](Self::fill_again) with the particle's memo (updated).
    #[allow(clippy::too_many_arguments)]
    fn fill_memo(
        &mut self,
        topo: &MeshTopology,
        key: u64,
        cell: usize,
        (p, scale): ([f64; 3], f64),
        memo: &mut Memo,
        weights: &mut Vec<(usize, f64)>,
        weight: &mut impl FnMut(usize, &[[f64; 3]]) -> Option<f64>,
        reach: &mut impl FnMut(usize, &[[f64; 3]]) -> f64,
    ) -> bool {
        let shifts = &self.images.0;
        let (last, now) = (&self.memos.last.1, &mut self.memos.now.1);
        let start = now.len();
        if memo.cell == cell
            && memo.scale.to_bits() == scale.to_bits()
            && (0..3).all(|i| (p[i] - memo.p[i]).abs() < memo.reach)
        {
            let mut total = 0.0;
            for &c in &last[memo.start..memo.start + memo.len] {
                match weight(c, shifts) {
                    Some(w) => {
                        weights.push((c, w));
                        now.push(c);
                        total += w;
                    }
                    // not expected within the reach; the fill decides
                    None => break,
                }
            }
            if weights.len() == memo.len {
                memo.start = start;
                normalise(weights, cell, total);
                #[cfg(test)]
                {
                    self.reused += 1;
                }
                return false;
            }
            weights.clear();
            now.truncate(start);
        }
        let seed = [(cell, [0.0; 3])];
        let (capped, total) = self
            .fill
            .collect(topo, &seed, self.max_cells, weights, |c, _| {
                weight(c, shifts)
            });
        *memo = Memo { key, ..Memo::NONE };
        if !capped {
            let reach = self
                .fill
                .visited()
                .map(|c| reach(c, shifts))
                .fold(f64::INFINITY, f64::min);
            if reach > 0.0 {
                now.extend(weights.iter().map(|&(c, _)| c));
                *memo = Memo {
                    key,
                    cell,
                    scale,
                    p,
                    reach,
                    start,
                    len: weights.len(),
                };
            }
        }
        normalise(weights, cell, total);
        capped
    }
}
