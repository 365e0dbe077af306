//! Run-time probes written every CFD step in OpenFOAM's `postProcessing/<name>/<startTime>/`
//! layout.

pub mod surface_elevation;

pub use surface_elevation::SurfaceElevation;
