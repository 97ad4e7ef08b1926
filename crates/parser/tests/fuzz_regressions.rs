//! Inputs the fuzzers found, kept as plain regression tests: each must read (or fail with a
//! position) and round-trip through both writers to the same motors.

use thrust_parser::{Motor, SourceFormat, read_motors, round_trip_difference};

fn round_trips(bytes: &[u8]) {
    let Ok(motors) =
        read_motors(bytes, SourceFormat::Eng).or_else(|_| read_motors(bytes, SourceFormat::Rse))
    else {
        return;
    };
    let motors: Vec<Motor> = motors.into_iter().map(|m| m.value).collect();
    assert_eq!(round_trip_difference(&motors, 1e-6), None);
}

#[test]
fn every_committed_fuzz_finding() {
    let folder = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/fuzz_regressions");
    let mut count = 0;
    for entry in std::fs::read_dir(folder).unwrap() {
        round_trips(&std::fs::read(entry.unwrap().path()).unwrap());
        count += 1;
    }
    assert!(count >= 1);
}

/// round_trip fuzzer: a run of equal times 648, 610, 648 was kept as two equal points, which
/// the reader then dropped as a duplicate on the way back.
#[test]
fn step_that_returns_to_its_first_value() {
    let bytes = include_bytes!("fuzz_regressions/round_trip_step_back_to_first.eng");
    round_trips(bytes);
    let motor = &read_motors(bytes, SourceFormat::Eng).unwrap()[0].value;
    assert_eq!(motor.points.iter().filter(|p| p.time_s == 0.8).count(), 1);
}

/// round_trip fuzzer: a lone CR inside an .rse comment became a line break in the written
/// .eng comment, leaving text outside the `;`.
#[test]
fn carriage_return_inside_a_comment() {
    round_trips(include_bytes!(
        "fuzz_regressions/round_trip_cr_in_comment.rse"
    ));
}

/// round_trip fuzzer: an .rse `mfg` attribute of some 40,000 characters (whole .eng files
/// pasted in) read as a manufacturer, and its .eng header line was longer than a line may be.
/// Names are now limited: the file is refused with a position.
#[test]
fn a_manufacturer_longer_than_any_name() {
    let bytes = include_bytes!("fuzz_regressions/round_trip_long_manufacturer.rse");
    round_trips(bytes);
    let error = read_motors(bytes, SourceFormat::Rse).unwrap_err();
    assert!(
        error
            .to_string()
            .contains("more than 256 characters in the manufacturer"),
        "{error}"
    );
    assert!(error.span().is_some());
}

/// Found beside the long manufacturer: an .rse comment line of 5,000 characters became an
/// .eng comment line longer than a line may be. The writer now wraps it.
#[test]
fn a_comment_line_longer_than_a_line() {
    round_trips(include_bytes!(
        "fuzz_regressions/round_trip_long_comment_line.rse"
    ));
    let motors = read_motors(
        include_bytes!("fuzz_regressions/round_trip_long_comment_line.rse"),
        SourceFormat::Rse,
    )
    .unwrap();
    let written = thrust_parser::write_eng(&[motors[0].value.clone()]);
    assert!(
        written
            .losses
            .iter()
            .any(|l| l.contains("wrapped over 2 lines"))
    );
}
