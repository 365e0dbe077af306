//! Post-processing and validation of OpenFOAM cases: compare the fields written by two
//! solvers on the same mesh, and measure the water front and column height of a dam break
//! against Martin & Moyce (1952); settling and pouring validations of coupled runs.
//!
//! Used by the `foamCompare` binary. All readers take OpenFOAM ascii files as written with
//! `writeFormat ascii;` (see [`foamfile`]); cell volumes and centres come from
//! `postProcess -func writeCellVolumes -time 0` and `postProcess -func writeCellCentres -time 0`.

pub mod case;
pub mod check;
pub mod disturbance;
pub mod ergun;
pub mod error;
pub mod fields;
pub mod foamfile;
pub mod front;
pub mod plot;
pub mod pouring;
pub mod report;
pub mod settling;
pub mod table;

pub use error::{Error, Result};
