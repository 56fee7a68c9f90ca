//! `fuzz_db3`: see `tests/src/fuzz_binlog.rs` for the input layout and the invariants.
#![no_main]

#[allow(dead_code)]
#[path = "../../src/fuzz_checks.rs"]
mod fuzz_checks;

libfuzzer_sys::fuzz_target!(|data: &[u8]| fuzz_checks::check_db3(data));
