//! The columns of the particle track that cfdemSolverVOF writes (src/coupling/track.rs) and
//! the studies read.

/// The columns of the particle track (postProcessing/particles/<start>/particleTrack.dat):
/// Uf is the fluid velocity the drag law saw, Us the self-induced disturbance added to the
/// cell velocity (fluidVelocityModel; 0 for cellAverage).
pub const TRACK_COLUMNS: &[&str] = &[
    "time", "id", "x", "y", "z", "vx", "vy", "vz", "Fx", "Fy", "Fz", "eps", "Ufx", "Ufy", "Ufz",
    "Usx", "Usy", "Usz",
];
