//! Fuzz target: checkpoint input (see marsim_cli::fuzzing::checkpoint for the properties).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| marsim_cli::fuzzing::checkpoint(data));
