//! Any bytes read as a CSV curve with fixed metadata: never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use thrust_parser::{CurveMetadata, decode_text, read_csv_curve};

fuzz_target!(|data: &[u8]| {
    let metadata = CurveMetadata {
        designation: "F10".into(),
        manufacturer: "Fuzz".into(),
        diameter_mm: 29.0,
        length_mm: 100.0,
        propellant_mass_kg: 0.03,
        total_mass_kg: 0.08,
        delays: "4-P".into(),
        clamp_negative: data.first().is_some_and(|b| b % 2 == 1),
    };
    let (text, _) = decode_text(data);
    let _ = read_csv_curve(&text, &metadata);
});
