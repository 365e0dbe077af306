//! cargo fuzz target: [cfdem_vof::fuzzing::foam_dict].
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| cfdem_vof::fuzzing::foam_dict(data));
