//! cfdemSolverVOF: a free-surface CFD-DEM solver. OpenFOAM v1912 (through the C++ shim in
//! foam-lib/) solves momentum and pressure; the three-phase VOF is computed here in Rust;
//! LIGGGHTS 3.8 (liggghts-bridge) moves the particles.
//!
//! This crate is the solver: the shim's safe types (`foam`), the VOF, the coupling cycle,
//! the probes and the time loop. The crates without FFI are re-exported under their old
//! paths (`cfdem_vof::post`, `cfdem_vof::study`, `cfdem_vof::foam_text`, ...), for the
//! tests and the fuzz targets: cfdem-text (OpenFOAM text, VTK, errors), cfdem-models
//! (forces, void fraction), cfdem-post (the analyses) and cfdem-study (the studies).

pub use cfdem_text::atomic;
#[allow(clippy::needless_range_loop)]
pub mod coupling;
#[allow(clippy::needless_range_loop)]
pub mod courant;
pub use cfdem_text::{dict, error};
pub mod foam;
pub use cfdem_text::foam_text;
pub mod fuzzing;
pub mod input;
pub mod parallel_run;
pub use cfdem_post as post;
pub mod probes;
pub mod progress;
pub mod restart;
pub mod solver;
pub use cfdem_study as study;
// Face and cell loops index several parallel arrays at once, as OpenFOAM's forAll does.
#[allow(clippy::needless_range_loop)]
pub mod vof;
