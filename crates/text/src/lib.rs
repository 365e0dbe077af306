//! The text formats that several crates of cfdemSolverVOF read or write, and what they
//! share: the one reader of OpenFOAM text (`foam_text`), the one tokenizer of LIGGGHTS input
//! scripts (`liggghts_script`), the particle output for ParaView (`vtk`), the columns of
//! particleTrack.dat (`particle_track`), the error type (`error`), the conversion of entries
//! to typed values (`dict`) and the atomic write (`atomic`). No FFI: the crates that depend
//! on it build without the OpenFOAM headers.

pub mod atomic;
pub mod dict;
pub mod error;
pub mod foam_text;
pub mod liggghts_script;
pub mod particle_track;
pub mod vtk;
