//! cfdemSolverVOF: a free-surface CFD-DEM solver. OpenFOAM v1912 (through the C++ shim in
//! foam-lib/) solves momentum and pressure; the three-phase VOF is computed here in Rust;
//! LIGGGHTS 3.8 (liggghts-bridge) moves the particles.

pub mod atomic;
#[allow(clippy::needless_range_loop)]
pub mod coupling;
#[allow(clippy::needless_range_loop)]
pub mod courant;
pub mod dict;
pub mod error;
pub mod foam;
pub mod foam_text;
pub mod fuzzing;
pub mod input;
pub mod parallel_run;
pub mod post;
pub mod probes;
pub mod progress;
pub mod restart;
pub mod solver;
pub mod study;
// Face and cell loops index several parallel arrays at once, as OpenFOAM's forAll does.
#[allow(clippy::needless_range_loop)]
pub mod vof;
