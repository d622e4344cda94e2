//! Fuzz target: events input (see marsim_cli::fuzzing::events for the properties).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| marsim_cli::fuzzing::events(data));
