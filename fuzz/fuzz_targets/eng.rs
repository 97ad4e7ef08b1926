//! Any bytes read as `.eng`: never a panic; every error carries a position unless it is about
//! the file as a whole (no motor, too large).
#![no_main]

use libfuzzer_sys::fuzz_target;
use thrust_parser::{ErrorKind, SourceFormat, read_motor_entries};

fuzz_target!(|data: &[u8]| {
    let check = |error: &thrust_parser::Error| {
        assert!(
            error.span().is_some()
                || matches!(
                    error.kind(),
                    ErrorKind::NoMotors | ErrorKind::TooLarge { .. }
                ),
            "{error}"
        );
    };
    match read_motor_entries(data, SourceFormat::Eng) {
        Ok(entries) => entries
            .iter()
            .filter_map(|e| e.as_ref().err())
            .for_each(check),
        Err(error) => check(&error),
    }
});
