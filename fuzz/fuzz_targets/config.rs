//! Fuzz target: config input (see marsim_cli::fuzzing::config for the properties).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| marsim_cli::fuzzing::config(data));
