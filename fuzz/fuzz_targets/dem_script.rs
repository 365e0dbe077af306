//! cargo fuzz target: [cfdem_vof::fuzzing::dem_script].
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| cfdem_vof::fuzzing::dem_script(data));
