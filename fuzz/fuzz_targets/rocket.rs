//! Any bytes read as a rocket file (TOML): never a panic; an error always has a position.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Err(error) = thrust_design::read_rocket_file(&text) {
        assert!(error.span.line >= 1 && error.span.column >= 1, "{error}");
    }
});
