//! cfdemSolverVOF: a free-surface CFD-DEM solver. OpenFOAM v1912 (through the C++ shim in
//! foam-lib/) solves momentum and pressure; the three-phase VOF is computed here in Rust;
//! LIGGGHTS 3.8 (liggghts-bridge) moves the particles.

pub mod courant;
pub mod dict;
pub mod error;
pub mod foam;
pub mod solver;
pub mod vof;
pub mod post;
