//! Fuzz target: experiment input (see marsim_cli::fuzzing::experiment for the properties).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| marsim_cli::fuzzing::experiment(data));
