//! cargo fuzz target: [cfdem_vof::fuzzing::settling_dict].
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| cfdem_vof::fuzzing::settling_dict(data));
