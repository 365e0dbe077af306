//! CFD-DEM coupling with LIGGGHTS, in CFDEMcoupling's model families, each selected at run
//! time from constant/couplingProperties with a `<model>Props` sub-dictionary.

pub mod auto;
pub mod cfdem;
pub mod cfdem_piso;
pub mod cfdem_script;
pub mod cfdem_transport;
pub mod clipping;
pub mod cycle;
pub mod dem;
pub mod dem_script;
pub mod exchange;
pub mod fluid_velocity;
pub use cfdem_models::forces;
pub mod health;
pub mod locate;
pub mod particle_state;
pub mod preflight;
pub mod properties;
pub use cfdem_models::rng;
pub mod smoothing;
pub mod timers;
pub mod track;
pub use cfdem_models::void_fraction;
pub use cfdem_text::vtk;
