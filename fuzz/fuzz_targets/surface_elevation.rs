//! cargo fuzz target: [cfdem_vof::fuzzing::surface_elevation].
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| cfdem_vof::fuzzing::surface_elevation(data));
