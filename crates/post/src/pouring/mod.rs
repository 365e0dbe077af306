//! Water level rise by particle pouring (model.md, "Water level rise by particle pouring",
//! Table II): grains inserted into a tank push their own volume of liquid up, so the free
//! surface rises by `N Vp / A` (N grains of volume Vp in a tank of cross-section A).
//!
//! Input: the series of the surface elevation probe of cfdemSolverVOF
//! (`postProcessing/surfaceElevation/<startTime>/surfaceElevation.dat`, see
//! cfdemSolverVOF's `probes::surface_elevation`): a `# Time <probe names...> liquidVolume
//! solidVolume nParticles alphaMin alphaMax` header (the last two optional), then one line
//! per CFD step. Columns are taken by their header names (see [`read_series`]).
//!
//! # What is measured
//! - The theoretical level `z0 + N(t - delay) Vp / A`, with `N` the particle count of the
//!   series (the grains inserted so far: LIGGGHTS' insertion is the only source) and
//!   `delay` the time a grain takes to reach the liquid (0 when it is inserted under
//!   water); the nominal line `z0 + min(rate (t - delay), N_total) Vp / A` of the insertion
//!   settings is drawn as a second reference.
//! - During pouring (from the first sample to the end of pouring plus the delay): the
//!   worst `|z - theory|` of the probe's elevation `z`.
//! - Final level: the mean of `z` over the last `final_window` seconds, with its min and
//!   max, against the level of the particles present at the end (or a given reference).
//! - Liquid volume `sum(eps_f alpha V)`: the worst `|V - V0| / V0` over the run, `V0` the
//!   first sample.
//! - Waves after pouring: the largest `|z - final mean|` after the pouring window and the
//!   time from which `z` stays within a band around the final mean.

mod analysis;
mod inputs;
mod output;
mod report;
mod series;

#[cfg(test)]
mod tests;

pub use analysis::*;
pub use inputs::*;
pub use output::*;
pub use report::*;
pub use series::*;
