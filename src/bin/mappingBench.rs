//! `mappingBench`: the mapping benchmark and the check of the walking locate
//! (benchmarks/mapping/run.sh, docs/parallel.md "Mapping and locate").
//!
//! ```text
//! mappingBench bench  -case DIR [--particles 1000,10000] [--sr 1,4] [--models centre,divided,porousSphere,kernel]
//!                               [--steps 5] [--move 0.1] [--a 4] [--locator walk|foam] [--order sorted|random] [--seed 1]
//! mappingBench verify -case DIR [--points 20000] [--seed 1]
//! ```
//!
//! `bench`: random particles in the mesh's bounding box (d = cell size / SR; in spatial
//! order, bins of one cell by z, y, x, as LIGGGHTS' atom sort keeps them, or in random
//! order with `--order random`), located once
//! without hints, then `--steps` coupling steps, each moving every particle by up to
//! `--move` cell sizes: locate (from the last cell), map (the model's weights and solid
//! volume), eps_f, and the fluid at the particles plus the momentum exchange (implicit, a
//! unit drag coefficient). One line per model, SR and count: particle-cell contributions
//! (weights) per particle, CPU milliseconds per step of each part, contributions per second of
//! the whole step. `verify`: the walking locate against OpenFOAM's findCell (the old
//! locate) on random points with hints near, far and none, on face and cell centres, and the
//! mappings of every model with either locator, bit for bit; exit status 1 on a difference.
//! `mapping hash after MODEL`: FNV-1a of the bits of the weights, solid volumes and eps_f of
//! every step of the models up to MODEL (in the order of `MODEL_NAMES`).

use std::process::ExitCode;

use cfdem_vof::coupling::cycle::{momentum_exchange, topology, FoamLocator};
use cfdem_vof::coupling::forces::ParticleForce;
use cfdem_vof::coupling::locate::{locate_particles, LocateStats, MeshWalk, WalkLocator};
use cfdem_vof::coupling::properties::MomCouple;
use cfdem_vof::coupling::rng::Rng;
use cfdem_vof::coupling::void_fraction::{
    locate_periodic, new_model, CellLocator, KernelShape, Mapping, MeshTopology, Particle,
    VoidFractionProps, MODEL_NAMES,
};
use cfdem_vof::error::{Error, Result};
use cfdem_vof::foam::{Case, CouplingFields};

/// The options after the mode.
struct Options {
    case_args: Vec<String>,
    values: Vec<(String, String)>,
}

impl Options {
    fn parse(args: &[String]) -> Result<Options> {
        let mut case_args = vec![args[0].clone()];
        let mut values = Vec::new();
        let mut i = 2;
        while i < args.len() {
            let a = &args[i];
            let v = args
                .get(i + 1)
                .cloned()
                .ok_or_else(|| usage(&format!("{a} needs a value")))?;
            if let Some(name) = a.strip_prefix("--") {
                values.push((name.to_string(), v));
            } else {
                case_args.push(a.clone());
                case_args.push(v);
            }
            i += 2;
        }
        Ok(Options { case_args, values })
    }

    fn text(&self, name: &str, default: &str) -> String {
        self.values
            .iter()
            .rev()
            .find(|(k, _)| k == name)
            .map_or(default.to_string(), |(_, v)| v.clone())
    }

    fn number<T: std::str::FromStr>(&self, name: &str, default: &str) -> Result<T> {
        let t = self.text(name, default);
        t.parse()
            .map_err(|_| usage(&format!("--{name}: `{t}` is not a number")))
    }

    fn list<T: std::str::FromStr>(&self, name: &str, default: &str) -> Result<Vec<T>> {
        self.text(name, default)
            .split(',')
            .map(|w| {
                w.trim()
                    .parse()
                    .map_err(|_| usage(&format!("--{name}: `{w}` is not a number")))
            })
            .collect()
    }
}

fn usage(problem: &str) -> Error {
    Error::Usage(format!(
        "{problem}\n    usage: mappingBench bench|verify -case DIR [--particles N,N] [--sr S,S] \
         [--models m,m] [--steps N] [--move H] [--a A] [--locator walk|foam] [--order sorted|random] [--points N] [--seed N]"
    ))
}

/// The mesh's bounding box (of the face centres) and its mean cell size.
fn extent(case: &Case) -> ([f64; 3], [f64; 3], f64) {
    let m = case.mesh();
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for x in m.face_centres {
        for a in 0..3 {
            lo[a] = lo[a].min(x[a]);
            hi[a] = hi[a].max(x[a]);
        }
    }
    let volume: f64 = m.cell_volumes.iter().sum();
    (lo, hi, (volume / m.n_cells.max(1) as f64).cbrt())
}

fn props(a: f64) -> VoidFractionProps {
    VoidFractionProps {
        a,
        max_cells_per_particle: 1000,
        sub_samples: 4,
        shape: KernelShape::Quadratic,
    }
}

/// Move every centre by up to `step` per direction, kept `margin` inside the box.
fn shake(x: &mut [[f64; 3]], rng: &mut Rng, step: f64, lo: [f64; 3], hi: [f64; 3], margin: f64) {
    for p in x.iter_mut() {
        for a in 0..3 {
            let q = p[a] + rng.uniform(-step, step);
            p[a] = q.clamp(lo[a] + margin, hi[a] - margin);
        }
    }
}

/// The fluid at the particles and the momentum exchange of one step (implicit, unit drag
/// coefficient): the per-particle work of the coupling after the mapping.
fn exchange(topo: &MeshTopology, mapping: &Mapping, u: &[[f64; 3]], work: &mut Exchange) {
    work.forces.clear();
    for w in &mapping.weights {
        let mut uf = [0.0; 3];
        for &(c, wc) in w {
            for d in 0..3 {
                uf[d] += wc * u[c][d];
            }
        }
        work.forces.push(ParticleForce {
            drag: uf,
            k: 1.0,
            other: [0.0; 3],
        });
    }
    work.v.resize(mapping.weights.len(), [0.0; 3]);
    momentum_exchange(
        MomCouple::Implicit,
        &mapping.weights,
        &work.forces,
        &work.v,
        &topo.volumes,
        CouplingFields {
            ksl: &mut work.ksl,
            us: &mut work.us,
            f_explicit: &mut work.f,
        },
    );
}

struct Exchange {
    forces: Vec<ParticleForce>,
    v: Vec<[f64; 3]>,
    ksl: Vec<f64>,
    us: Vec<[f64; 3]>,
    f: Vec<[f64; 3]>,
}

/// CPU seconds of this thread (the machine is shared: wall time would count the others).
fn cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid timespec to fill.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) };
    t.tv_sec as f64 + 1e-9 * t.tv_nsec as f64
}

/// CPU seconds of one call.
fn timed(f: impl FnOnce()) -> f64 {
    let t = cpu_seconds();
    f();
    cpu_seconds() - t
}

fn bench(case: &Case, o: &Options) -> Result<()> {
    let counts: Vec<usize> = o.list("particles", "1000,10000,100000,250000")?;
    let srs: Vec<f64> = o.list("sr", "1,4")?;
    let models = o.text("models", "centre,divided,porousSphere,kernel");
    let (steps, step): (usize, f64) = (o.number("steps", "5")?, o.number("move", "0.1")?);
    let (a, seed): (f64, u64) = (o.number("a", "4")?, o.number("seed", "1")?);
    let sorted = match o.text("order", "sorted").as_str() {
        "sorted" => true,
        "random" => false,
        other => return Err(usage(&format!("--order: `{other}`: sorted or random"))),
    };
    let use_walk = match o.text("locator", "walk").as_str() {
        "walk" => true,
        "foam" => false,
        other => return Err(usage(&format!("--locator: `{other}`: walk or foam"))),
    };
    let topo = topology(case.mesh());
    let walk = MeshWalk::new(case)?;
    let foam = FoamLocator(case);
    let (lo, hi, h) = extent(case);
    let n_cells = topo.n_cells();
    let u: Vec<[f64; 3]> = (0..n_cells)
        .map(|c| [1e-3 * (c % 7) as f64, 0.0, 0.0])
        .collect();
    println!(
        "mesh: {n_cells} cells, cell size {h:.4e} m; {steps} steps of up to {step} cells per \
         direction; locator {}; particles in {} order",
        if use_walk { "walk" } else { "foam (findCell)" },
        if sorted { "spatial" } else { "random" }
    );
    println!(
        "{:<13} {:>3} {:>7} {:>7} {:>9} {:>9} {:>9} {:>9} {:>9} {:>10} {:>8}",
        "model",
        "SR",
        "n",
        "cells/p",
        "first ms",
        "locate ms",
        "map ms",
        "eps ms",
        "exch ms",
        "contrib/s",
        "fallback"
    );
    for name in models.split(',') {
        let name = name.trim();
        for &sr in &srs {
            for &n in &counts {
                let r = 0.5 * h / sr;
                let mut rng = Rng::new(seed);
                let mut x: Vec<[f64; 3]> = (0..n)
                    .map(|_| [0, 1, 2].map(|i| rng.uniform(lo[i] + r, hi[i] - r)))
                    .collect();
                if sorted {
                    // LIGGGHTS keeps its atoms sorted by space (atom_modify sort): by bins
                    // of one cell, z, then y, then x
                    let bin = |p: &[f64; 3]| [2, 1, 0].map(|i| ((p[i] - lo[i]) / h) as i64);
                    x.sort_by_key(bin);
                }
                let radius = vec![r; n];
                let mut model = new_model(name, &props(a))
                    .map_err(|e| usage(&format!("--models {name}: {e}")))?;
                let walker = WalkLocator::new(&walk, &foam);
                let locator: &dyn CellLocator = if use_walk { &walker } else { &foam };
                let (mut located, mut mapping) = (Vec::new(), Mapping::new());
                let mut eps = vec![1.0; n_cells];
                let mut work = Exchange {
                    forces: Vec::new(),
                    v: Vec::new(),
                    ksl: vec![0.0; n_cells],
                    us: vec![[0.0; 3]; n_cells],
                    f: vec![[0.0; 3]; n_cells],
                };
                let tr = &topo.translations;
                let first =
                    timed(|| locate_particles(locator, tr, &x, &radius, |_| None, &mut located));
                let before = walker.stats();
                let (mut t, mut contributions) = ([0.0f64; 4], 0usize);
                for _ in 0..steps {
                    shake(&mut x, &mut rng, step * h, lo, hi, r);
                    let hints: Vec<Option<usize>> = located.iter().map(|p| p.cell).collect();
                    t[0] += timed(|| {
                        locate_particles(locator, tr, &x, &radius, |i| hints[i], &mut located)
                    });
                    t[1] += timed(|| model.map(&topo, locator, &located, &mut mapping));
                    t[2] += timed(|| {
                        mapping.void_fraction(&topo.volumes, 0.3, &mut eps);
                    });
                    t[3] += timed(|| exchange(&topo, &mapping, &u, &mut work));
                    contributions += mapping.weights.iter().map(Vec::len).sum::<usize>();
                }
                let s = walker.stats();
                let calls = (s.in_hint + s.walked + s.fallback)
                    - (before.in_hint + before.walked + before.fallback);
                let fallback = (s.fallback - before.fallback) as f64 / calls.max(1) as f64;
                let total: f64 = t.iter().sum();
                let per = |x: f64| 1e3 * x / steps.max(1) as f64;
                println!(
                    "{:<13} {:>3} {:>7} {:>7.2} {:>9.2} {:>9.2} {:>9.2} {:>9.2} {:>9.2} {:>10.3e} {:>7.2}%",
                    name,
                    sr,
                    n,
                    contributions as f64 / (n * steps.max(1)) as f64,
                    1e3 * first,
                    per(t[0]),
                    per(t[1]),
                    per(t[2]),
                    per(t[3]),
                    contributions as f64 / total.max(1e-12),
                    100.0 * if use_walk { fallback } else { 1.0 },
                );
            }
        }
    }
    Ok(())
}

/// Differences found by [`verify`].
#[derive(Default)]
struct Tally {
    checked: usize,
    differ: usize,
}

impl Tally {
    fn check<T: PartialEq + std::fmt::Debug>(&mut self, what: &str, new: T, old: T) {
        self.checked += 1;
        if new != old {
            self.differ += 1;
            if self.differ <= 20 {
                println!("DIFFER {what}: walk {new:?}, findCell {old:?}");
            }
        }
    }
}

/// FNV-1a's offset basis.
const FNV_OFFSET: u64 = 0xcbf2_9ce4_8422_2325;

/// FNV-1a over the bytes of `words`, from `hash`.
fn fnv(mut hash: u64, words: impl Iterator<Item = u64>) -> u64 {
    for w in words {
        for b in w.to_le_bytes() {
            hash = (hash ^ b as u64).wrapping_mul(0x0100_0000_01b3);
        }
    }
    hash
}

/// A mapping as bits: (skipped, capped, weights, solid volume).
type MappingBits = (usize, usize, Vec<Vec<(usize, u64)>>, Vec<u64>);

fn bits(m: &Mapping) -> MappingBits {
    (
        m.skipped,
        m.capped,
        m.weights
            .iter()
            .map(|w| w.iter().map(|&(c, f)| (c, f.to_bits())).collect())
            .collect(),
        m.solid_volume.iter().map(|v| v.to_bits()).collect(),
    )
}

fn verify(case: &Case, o: &Options) -> Result<bool> {
    let (points, seed): (usize, u64) = (o.number("points", "20000")?, o.number("seed", "1")?);
    let mesh = case.mesh();
    let topo = topology(mesh);
    let walk = MeshWalk::new(case)?;
    let foam = FoamLocator(case);
    let walker = WalkLocator::new(&walk, &foam);
    let (lo, hi, h) = extent(case);
    let tr = &topo.translations;
    let mut rng = Rng::new(seed);
    let mut tally = Tally::default();
    let one = |p: [f64; 3], hint: Option<usize>, tally: &mut Tally| {
        let before = tally.differ;
        tally.check("cell", walker.find_cell(p, hint), foam.find_cell(p, hint));
        if tally.differ > before && tally.differ <= 5 {
            println!(
                "    at {p:?} from hint {hint:?}; findCell without hint: {:?}",
                foam.find_cell(p, None)
            );
        }
        if !tr.is_empty() {
            let new = locate_periodic(&walker, tr, p, hint);
            let old = locate_periodic(&foam, tr, p, hint);
            tally.check("periodic cell", new.map(|x| x.0), old.map(|x| x.0));
            tally.check(
                "periodic image",
                new.map(|x| x.1.map(f64::to_bits)),
                old.map(|x| x.1.map(f64::to_bits)),
            );
        }
    };
    // random points in the box grown by 5 %, hints near (up to 3 cells away), far, none
    for _ in 0..points {
        let p = [0, 1, 2].map(|i| {
            let pad = 0.05 * (hi[i] - lo[i]);
            rng.uniform(lo[i] - pad, hi[i] + pad)
        });
        let near = [0, 1, 2].map(|i| p[i] + rng.uniform(-3.0, 3.0) * h);
        let hint = foam.find_cell(near, None);
        one(p, hint, &mut tally);
        one(p, Some(rng.below(mesh.n_cells)), &mut tally);
        one(p, None, &mut tally);
    }
    // on and next to faces (1e-13 m: inside findCell's reach of other cells), cell centres
    let owner = case.face_owner_all();
    for (f, &o) in owner.iter().enumerate() {
        let (c, s) = (mesh.face_centres[f], mesh.face_areas[f]);
        let m = (s[0] * s[0] + s[1] * s[1] + s[2] * s[2]).sqrt().max(1e-300);
        let o = o as usize;
        for off in [0.0, 1e-13, -1e-13, 1e-9 * h, -1e-9 * h] {
            let p = [0, 1, 2].map(|i| c[i] + off * s[i] / m);
            one(p, Some(o), &mut tally);
            if f < mesh.n_internal_faces {
                one(p, Some(mesh.neighbour[f] as usize), &mut tally);
            }
        }
    }
    for (c, &x) in mesh.cell_centres.iter().enumerate() {
        let nb = topo.neighbours(c).first().copied();
        one(x, nb, &mut tally);
    }
    let locate_checked = tally.checked;
    let mut hash = FNV_OFFSET;
    // every model with either locator over three steps of moving particles, SR 1 and 4
    for name in MODEL_NAMES {
        for sr in [1.0, 4.0] {
            let r = 0.5 * h / sr;
            let n = 2000;
            let mut x: Vec<[f64; 3]> = (0..n)
                .map(|_| [0, 1, 2].map(|i| rng.uniform(lo[i] - r, hi[i] + r)))
                .collect();
            let radius = vec![r; n];
            let (mut model_new, mut model_old) = (
                new_model(name, &props(3.0)).expect("a model name"),
                new_model(name, &props(3.0)).expect("a model name"),
            );
            let (mut pa, mut pb) = (Vec::<Particle>::new(), Vec::<Particle>::new());
            let (mut ma, mut mb) = (Mapping::new(), Mapping::new());
            let (mut ea, mut eb) = (vec![0.0; topo.n_cells()], vec![0.0; topo.n_cells()]);
            for step in 0..3 {
                let ha: Vec<Option<usize>> = pa.iter().map(|p| p.cell).collect();
                let hb: Vec<Option<usize>> = pb.iter().map(|p| p.cell).collect();
                let hint = |v: &Vec<Option<usize>>, i: usize| v.get(i).copied().flatten();
                locate_particles(&walker, tr, &x, &radius, |i| hint(&ha, i), &mut pa);
                locate_particles(&foam, tr, &x, &radius, |i| hint(&hb, i), &mut pb);
                let what = format!("{name} SR {sr} step {step}");
                let cells = |v: &[Particle]| -> Vec<(Option<usize>, [u64; 3])> {
                    v.iter()
                        .map(|p| (p.cell, p.position.map(f64::to_bits)))
                        .collect()
                };
                tally.check(&format!("{what}: particles"), cells(&pa), cells(&pb));
                model_new.map(&topo, &walker, &pa, &mut ma);
                model_old.map(&topo, &foam, &pb, &mut mb);
                tally.check(&format!("{what}: mapping"), bits(&ma), bits(&mb));
                ma.void_fraction(&topo.volumes, 0.3, &mut ea);
                mb.void_fraction(&topo.volumes, 0.3, &mut eb);
                let eps = |e: &[f64]| e.iter().map(|v| v.to_bits()).collect::<Vec<u64>>();
                tally.check(&format!("{what}: eps_f"), eps(&ea), eps(&eb));
                let (_, _, w, solid) = bits(&ma);
                let words = w.iter().flatten().flat_map(|&(c, f)| [c as u64, f]);
                hash = fnv(hash, words.chain(solid).chain(eps(&ea)));
                shake(&mut x, &mut rng, 0.7 * h, lo, hi, -r);
            }
        }
        println!("mapping hash after {name}: {hash:016x}");
    }
    let LocateStats {
        in_hint,
        walked,
        steps,
        fallback,
    } = walker.stats();
    println!(
        "verify: {} cells located ({locate_checked} point checks), {} mapping checks of {} models at SR 1 and 4: {} differences",
        mesh.n_cells,
        tally.checked - locate_checked,
        MODEL_NAMES.len(),
        tally.differ
    );
    println!(
        "walk: {in_hint} in the hint cell, {walked} walked ({steps} steps), {fallback} left to findCell"
    );
    Ok(tally.differ == 0)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().collect();
    let run = || -> Result<bool> {
        let mode = args.get(1).map(String::as_str);
        if !matches!(mode, Some("bench" | "verify")) {
            return Err(usage("the first argument is bench or verify"));
        }
        let o = Options::parse(&args)?;
        let case = Case::open(&o.case_args)?;
        cfdem_vof::foam::flush();
        if mode == Some("bench") {
            bench(&case, &o).map(|()| true)
        } else {
            verify(&case, &o)
        }
    };
    match run() {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::FAILURE,
        Err(e) => {
            cfdem_vof::foam::flush();
            eprintln!(
                "\n--> mappingBench: error:\n    {}\n",
                e.to_string().replace('\n', "\n    ")
            );
            ExitCode::FAILURE
        }
    }
}
