//! Link libm eagerly into this crate's own test binaries.
//!
//! Loading `libliggghts.so.3` into a process that has not loaded `libm.so.6`
//! yet crashes inside ld.so ("Relink libvtkkissfft ... for IFUNC symbol
//! sincos", then SIGSEGV). `rustc-link-arg` only reaches this package's own
//! tests/examples/binaries, so downstream binaries must do the same in their
//! own build script (see the crate docs). The crate additionally preloads
//! libm at run time before it loads LIGGGHTS.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    println!("cargo:rustc-link-arg=-Wl,--no-as-needed");
    println!("cargo:rustc-link-arg=-lm");
    println!("cargo:rustc-link-lib=m");
}
