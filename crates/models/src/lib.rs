//! The CFD-DEM models of cfdemSolverVOF that need no fluid solver: the forceModels
//! (`forces`) and the voidFractionModels (`void_fraction`), on plain data (the fluid at a
//! particle, the mesh topology through a trait), and a small deterministic generator for
//! their property tests (`rng`). No FFI: the analyses (cfdem-post) use the same laws.

#[allow(clippy::needless_range_loop)]
pub mod forces;
pub mod rng;
#[allow(clippy::needless_range_loop)]
pub mod void_fraction;
