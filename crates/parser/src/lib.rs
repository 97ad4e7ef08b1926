//! Readers and writers for rocket-motor thrust curves.
//!
//! Brief overview: [`read_eng`] (RASP `.eng`, parsed with `nom`), [`read_rse`] (RockSim
//! `.rse`, parsed with `quick-xml`) and [`read_csv_curve`] turn a file into [`Motor`]s: plain
//! data in SI units with a normalised thrust curve. Reading happens in two steps: a raw
//! document keeps the fields as written with their positions ([`parse_eng_document`],
//! [`parse_rse_document`]); interpreting it validates, converts units and applies the curve
//! conventions, returning every fix-up as a [`Warning`] with its line and column. Errors are
//! [`Error`]s with a [`Span`] and a hint. [`write_eng`], [`write_rse`] and
//! [`write_csv_curve`] write motors back and list what the target cannot carry.
//! [`find_motor`] resolves names such as `Estes C6-5`.
//!
//! ```
//! let text = "; Estes A8\nA8 18 70 3-5 0.0033 0.01635 Estes\n0.041 0.512\n0.5 0.0\n";
//! let motors = thrust_parser::read_motors(text.as_bytes(), thrust_parser::SourceFormat::Eng)?;
//! let a8 = &motors[0].value;
//! assert_eq!((a8.designation.as_str(), a8.diameter_m), ("A8", 0.018));
//! assert_eq!(a8.points[0].time_s, 0.0); // (0, 0) put first ...
//! assert_eq!(motors[0].warnings[0].span, Some(thrust_parser::Span::new(3, 1))); // ... and said
//! # Ok::<(), thrust_parser::Error>(())
//! ```
#![deny(missing_docs)]
#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod build;
mod csv_curve;
mod delays;
mod eng;
mod error;
mod fields;
pub mod limits;

/// Standard gravity g0, m/s² (kilogram-force, specific impulse, the Isp law): the one
/// definition every crate uses.
pub const STANDARD_GRAVITY_MPS2: f64 = 9.80665;
mod lookup;
mod motor;
mod number;
mod rse;
mod text;
mod write;

pub use build::{ReadOptions, common_name, split_designation_delay};
pub use csv_curve::{CurveMetadata, read_csv_curve, write_csv_curve};
pub use delays::{PLUGGED_THRESHOLD_S, parse_delays};
pub use eng::{EngDocument, EngEntry, Field, parse_eng_document, read_eng, write_eng};
pub use error::{
    Diagnostic, Error, ErrorKind, Parsed, Result, Severity, Span, Warning, WarningKind,
};
pub use fields::{delimiter_of, line_fields};
pub use lookup::{Found, LookupError, SelectedDelay, find_motor, manufacturer_matches};
pub use motor::{CurvePoint, Delays, Motor, MotorType, SourceFormat, motor_difference};
pub use rse::{
    Attribute, RseDocument, RseEngine, RsePoint, parse_rse_document, read_rse, write_rse,
};
pub use write::{Written, eng_token};

/// Reads every motor of a `.eng` or `.rse` file from its bytes: a UTF-8 byte-order mark is
/// removed, non-UTF-8 text is read as Latin-1 (both warned, on the first motor).
///
/// ```
/// use thrust_parser::{read_motors, SourceFormat};
/// let motors = read_motors(b"\xEF\xBB\xBFA8 18 70 3 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n", SourceFormat::Eng)?;
/// assert_eq!(motors[0].warnings[0].kind, thrust_parser::WarningKind::ByteOrderMark);
/// # Ok::<(), thrust_parser::Error>(())
/// ```
///
/// # Errors
/// The first problem that stops a motor from being read; a CSV curve needs
/// [`read_csv_curve`] with its metadata and fails here.
pub fn read_motors(bytes: &[u8], format: SourceFormat) -> Result<Vec<Parsed<Motor>>> {
    read_motor_entries(bytes, format)?.into_iter().collect()
}

/// Like [`read_motors`], but a bad entry of a multi-motor file does not hide the good ones:
/// the outer error is for the file as a whole (bad XML, no header), the inner ones per motor.
///
/// ```
/// use thrust_parser::{read_motor_entries, SourceFormat};
/// let text = "A8 18 70 3 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n;\n\
///             B4 18 70 2-4 6 0.0189 Estes\n0.2 4\n0.9 0\n";
/// let entries = read_motor_entries(text.as_bytes(), SourceFormat::Eng)?;
/// assert!(entries[0].is_ok());
/// let error = entries[1].as_ref().unwrap_err();
/// assert_eq!(error.span(), Some(thrust_parser::Span::new(5, 14)));
/// # Ok::<(), thrust_parser::Error>(())
/// ```
///
/// # Errors
/// A problem with the file as a whole; see [`read_motors`].
pub fn read_motor_entries(
    bytes: &[u8],
    format: SourceFormat,
) -> Result<Vec<Result<Parsed<Motor>>>> {
    read_motor_entries_with(bytes, format, ReadOptions::default())
}

/// [`read_motor_entries`] with `options`: a static fire's negative tail clamped, say.
///
/// ```
/// use thrust_parser::{ReadOptions, SourceFormat, read_motor_entries_with};
/// let text = "S1 38 300 0 0.1 0.3 Test\n0.1 100\n1 100\n1.1 -2\n1.2 0\n";
/// assert!(read_motor_entries_with(text.as_bytes(), SourceFormat::Eng, ReadOptions::default())?[0].is_err());
/// let clamped = read_motor_entries_with(text.as_bytes(), SourceFormat::Eng, ReadOptions { clamp_negative: true })?;
/// let motor = clamped[0].as_ref().unwrap();
/// assert_eq!(motor.value.points[3].thrust_n, 0.0);
/// // The trapezoids around the clamped point lose 2 × 0.1 / 2 twice: +0.2 N·s.
/// assert!(motor.warnings.iter().any(|w| w.message.contains("impulse +0.200 N·s")));
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn read_motor_entries_with(
    bytes: &[u8],
    format: SourceFormat,
    options: ReadOptions,
) -> Result<Vec<Result<Parsed<Motor>>>> {
    let (text, file_warnings) = text::decode(bytes)?;
    let mut motors: Vec<Result<Parsed<Motor>>> = match format {
        SourceFormat::Eng => parse_eng_document(&text)?
            .entries
            .iter()
            .map(|entry| entry.to_motor_with(options))
            .collect(),
        SourceFormat::Rse => parse_rse_document(&text)?
            .engines
            .iter()
            .map(|engine| engine.to_motor_with(options))
            .collect(),
        SourceFormat::Csv => {
            return Err(Error::new(
                ErrorKind::Csv {
                    message: "a CSV curve needs its metadata (designation, dimensions, masses)"
                        .into(),
                },
                None,
            ));
        }
    };
    if let Some(Ok(first)) = motors.first_mut() {
        first.warnings.splice(0..0, file_warnings);
    }
    Ok(motors)
}

/// Decodes bytes the way [`read_motors`] does (BOM removed, Latin-1 fallback), for formats
/// read from text such as CSV.
///
/// ```
/// let (text, warnings) = thrust_parser::decode_text(b"0.1,5\n");
/// assert_eq!((text.as_str(), warnings.len()), ("0.1,5\n", 0));
/// ```
pub fn decode_text(bytes: &[u8]) -> (String, Vec<Warning>) {
    match text::decode(bytes) {
        Ok((text, warnings)) => (text.into_owned(), warnings),
        Err(_) => (String::new(), Vec::new()),
    }
}

/// Writes `motors` as `.eng` and as `.rse`, reads each back and returns the first way the
/// result differs from the original (numbers to `relative`; `.eng` names compared as the
/// writer must spell them, see [`eng_token`]); `None` when both round trips are faithful.
///
/// ```
/// let text = "A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n";
/// let motors: Vec<_> = thrust_parser::read_eng(text)?.into_iter().map(|m| m.value).collect();
/// assert_eq!(thrust_parser::round_trip_difference(&motors, 1e-6), None);
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn round_trip_difference(motors: &[Motor], relative: f64) -> Option<String> {
    let as_eng = |motor: &Motor| Motor {
        designation: eng_token(&motor.designation),
        manufacturer: eng_token(&motor.manufacturer),
        ..motor.clone()
    };
    let written = [
        ("eng", read_eng(&write_eng(motors).text)),
        ("rse", read_rse(&write_rse(motors).text)),
    ];
    for (writer, again) in written {
        let again = match again {
            Ok(again) if again.len() == motors.len() => again,
            Ok(again) => {
                return Some(format!(
                    "via {writer}: {} motors, not {}",
                    again.len(),
                    motors.len()
                ));
            }
            Err(error) => return Some(format!("via {writer}: {error}")),
        };
        for (motor, back) in motors.iter().zip(&again) {
            let expected = if writer == "eng" {
                as_eng(motor)
            } else {
                motor.clone()
            };
            if let Some(why) = motor_difference(&expected, &back.value, relative) {
                return Some(format!("via {writer}: {why}"));
            }
        }
    }
    None
}
