//! Single-particle settling (model.md, "Single particle sedimentation", Table I): measures
//! the terminal velocity of the particle of a coupled run from the particle track that
//! cfdemSolverVOF writes, and compares it with the reference solutions of the drag law of the
//! run ([`cfdem_models::forces::settling`]).
//!
//! Inputs, all read from the case:
//! - the track `postProcessing/particles/<startTime>/particleTrack.dat`: a `#` header line
//!   naming the columns, then one line per particle per CFD step; columns are taken by their
//!   header names: `time id x y z vx vy vz` are needed, `Fx Fy Fz eps Ufx Ufy Ufz` are used
//!   when present (see [`read_track`]);
//! - `constant/couplingProperties`: `forceModels` (the drag law), `DiFeliceDragProps/model`,
//!   `momCoupleModel`, `liggghtsScript` (see [`read_case`]);
//! - `constant/transportProperties`: `phases`, and `rho` and `nu` of each phase (the first
//!   phase is the liquid of `alpha.<phase>`); `constant/g`;
//! - the LIGGGHTS script: `set ... diameter D density RHO` and `create_atoms 1 single X Y Z`
//!   (see [`read_dem_script`]).
//!
//! # Measuring the terminal velocity
//! Velocities are settling speeds `s = -v_z` (positive downward, gravity along -z).
//! 1. Candidate samples: after the release (or, with a free surface, from the first sample
//!    whose centre is below the surface), while the centre stays more than
//!    `floor_clearance` above the floor (default 1.5 d), and before the first floor contact.
//! 2. The plateau speed is the median speed of the later half (in time) of the candidates.
//!    The steady window starts at the first candidate whose speed is within `window_tol`
//!    (default 1 %) of the plateau, whether the particle accelerates towards it (released at
//!    rest) or decelerates (entering water faster than its terminal velocity), and ends at
//!    the last candidate. The median makes the start insensitive to the short dips and
//!    spikes of the speed when the particle changes cell (the void fraction jumps). The
//!    transient of the reference solutions decays to 1 % within about 5 relaxation times
//!    `m v_t / W'`.
//! 3. The measured terminal velocity is the time average (trapezoid) of `s` over the window;
//!    the local void fraction `eps` and the fluid velocity at the particle are averaged the
//!    same way.
//!
//! The reference is the terminal velocity of the run's drag law for the fluid at rest
//! (`u_f = 0`) at the mean `eps` of the window, and Schiller-Naumann's for comparison. The
//! reference histories are integrated from rest at the release time, or, with a free surface,
//! in the liquid only: from the measured entry (time and speed when the centre crosses the

mod analysis;
mod inputs;
mod output;
mod report;
mod track;

#[cfg(test)]
mod tests;

pub use analysis::*;
pub use inputs::*;
pub use output::*;
pub use report::*;
pub use track::*;
