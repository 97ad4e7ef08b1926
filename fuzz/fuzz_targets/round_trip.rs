//! Any input that reads (as `.eng`, else `.rse`) is written as `.eng` and as `.rse`, and each
//! must read back to the same motors.
#![no_main]

use libfuzzer_sys::fuzz_target;
use thrust_parser::{Motor, SourceFormat, read_motors, round_trip_difference};

fn motors(data: &[u8]) -> Option<Vec<Motor>> {
    let read =
        read_motors(data, SourceFormat::Eng).or_else(|_| read_motors(data, SourceFormat::Rse));
    read.ok()
        .map(|motors| motors.into_iter().map(|m| m.value).collect())
}

fuzz_target!(|data: &[u8]| {
    let Some(motors) = motors(data) else { return };
    if let Some(why) = round_trip_difference(&motors, 1e-6) {
        panic!("round trip: {why}");
    }
});
