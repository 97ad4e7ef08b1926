//! Thrust curves as CSV (`time,thrust`), with the motor's metadata given separately.

use crate::build::{At, RawMotor, RawPoint};
use crate::error::{Error, ErrorKind, Parsed, Result, Span, Warning, WarningKind};
use crate::fields::{delimiter_of, line_fields};
use crate::motor::{CurvePoint, Motor, MotorType, SourceFormat};
use crate::number::{is_blank, number_field, parse_number};
use crate::text::{lines, to_u32};
use crate::write::{Written, number};

/// What a CSV curve cannot say about its motor; the CLI takes it from flags.
#[derive(Debug, Clone, PartialEq)]
pub struct CurveMetadata {
    /// Designation (`G80`).
    pub designation: String,
    /// Manufacturer (`Estes`).
    pub manufacturer: String,
    /// Casing diameter, mm.
    pub diameter_mm: f64,
    /// Casing length, mm.
    pub length_mm: f64,
    /// Propellant mass, kg.
    pub propellant_mass_kg: f64,
    /// Loaded mass, kg.
    pub total_mass_kg: f64,
    /// Delay field as in `.eng` (`3-5-7`, `P`, empty for none).
    pub delays: String,
    /// Negative thrusts (a load cell's drift at the end of a static fire) read as zero, with
    /// a note, instead of refused.
    pub clamp_negative: bool,
}

/// Unit factors to SI found in a header row (`time (ms)`, `thrust [lbf]`).
fn unit_factor(name: &str, time_column: bool) -> Option<(f64, &'static str)> {
    let lower = name.to_ascii_lowercase();
    let tokens: Vec<&str> = lower
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|t| !t.is_empty())
        .collect();
    let has = |unit: &str| tokens.iter().skip(1).any(|t| *t == unit) || lower == unit;
    if time_column {
        if has("ms") {
            return Some((1e-3, "ms"));
        }
    } else if has("lbf") || has("lb") || has("lbs") {
        return Some((4.4482216152605, "lbf"));
    } else if has("kgf") {
        return Some((crate::STANDARD_GRAVITY_MPS2, "kgf"));
    } else if has("kn") {
        return Some((1000.0, "kN"));
    }
    None
}

struct Row<'a> {
    fields: Vec<(&'a str, Span)>,
    line: u32,
}

/// Splits CSV text into rows of fields with positions: comma, semicolon or tab separated
/// (through the `csv` crate, quotes allowed), else runs of whitespace.
fn rows(text: &str) -> Result<Vec<Row<'_>>> {
    let mut line_texts = Vec::new();
    for line in lines(text) {
        line_texts.push(line?.text);
    }
    let first = line_texts
        .iter()
        .find(|l| !is_blank(l) && !l.trim_start().starts_with('#'));
    let delimiter = first.and_then(|l| delimiter_of(l));
    let mut rows = Vec::new();
    for (index, line_text) in line_texts.iter().enumerate() {
        let number = to_u32(index + 1);
        let content = line_text.trim_start();
        if is_blank(line_text) || content.starts_with('#') || content.starts_with(';') {
            continue;
        }
        let fields = line_fields(line_text, delimiter, number)?;
        rows.push(Row {
            fields,
            line: number,
        });
    }
    Ok(rows)
}

/// Reads a CSV thrust curve and builds a motor from it and `metadata`, with the curve
/// conventions of the other formats. A header row is optional; units in it (`ms`, `lbf`,
/// `kgf`, `kN`) are converted to s and N, with a warning.
///
/// ```
/// use thrust_parser::{CurveMetadata, read_csv_curve};
/// let metadata = CurveMetadata {
///     designation: "G80".into(), manufacturer: "Estes".into(), diameter_mm: 29.0,
///     length_mm: 124.0, propellant_mass_kg: 0.0625, total_mass_kg: 0.1246,
///     delays: "4-7".into(), clamp_negative: false,
/// };
/// let motor = read_csv_curve("time_s,thrust_n\n0.1,90\n1.5,80\n1.6,0\n", &metadata)?;
/// assert_eq!(motor.value.points.len(), 4);
/// assert_eq!(motor.value.delays.seconds, [4.0, 7.0]);
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn read_csv_curve(text: &str, metadata: &CurveMetadata) -> Result<Parsed<Motor>> {
    let mut warnings = Vec::new();
    let rows = rows(text)?;
    let mut factors = (1.0, 1.0);
    let mut points = Vec::new();
    let mut warned_columns = false;
    for (index, row) in rows.iter().enumerate() {
        let first_span = row.fields.first().map_or(Span::new(row.line, 1), |f| f.1);
        if row.fields.len() < 2 {
            return Err(Error::new(
                ErrorKind::Csv {
                    message: format!(
                        "expected two columns (time, thrust), found {}",
                        row.fields.len()
                    ),
                },
                Some(first_span),
            ));
        }
        let (time, thrust) = (row.fields[0], row.fields[1]);
        if index == 0 && (parse_number(time.0).is_none() || parse_number(thrust.0).is_none()) {
            for (column, field, time_column) in [(0, time, true), (1, thrust, false)] {
                if let Some((factor, unit)) = unit_factor(field.0, time_column) {
                    warnings.push(Warning::new(
                        WarningKind::UnitConverted,
                        Some(field.1),
                        format!("column \"{}\" is in {unit}; converted to SI", field.0),
                    ));
                    if column == 0 {
                        factors.0 = factor
                    } else {
                        factors.1 = factor
                    }
                }
            }
            continue;
        }
        if row.fields.len() > 2 && !warned_columns {
            warned_columns = true;
            warnings.push(Warning::new(
                WarningKind::UnknownContent,
                Some(row.fields[2].1),
                format!(
                    "{} columns; only the first two (time, thrust) are read",
                    row.fields.len()
                ),
            ));
        }
        let thrust_n = number_field(thrust.0, "thrust", thrust.1)? * factors.1;
        points.push(RawPoint {
            point: CurvePoint::new(number_field(time.0, "time", time.1)? * factors.0, thrust_n),
            span: time.1,
            thrust_span: thrust.1,
        });
    }
    let (delays, delay_warnings) = crate::delays::parse_delays(&metadata.delays, None);
    warnings.extend(delay_warnings);
    let flag = |value: f64| At { value, span: None };
    let raw = RawMotor {
        // Curve-wide problems (too few points, no thrust) point at the curve's first line.
        designation: At {
            value: metadata.designation.clone(),
            span: Some(
                rows.first()
                    .map_or(Span::new(1, 1), |r| Span::new(r.line, 1)),
            ),
        },
        manufacturer: metadata.manufacturer.clone(),
        diameter_mm: flag(metadata.diameter_mm),
        length_mm: flag(metadata.length_mm),
        delays,
        propellant_kg: flag(metadata.propellant_mass_kg),
        total_kg: flag(metadata.total_mass_kg),
        points,
        comments: String::new(),
        motor_type: MotorType::Unknown,
        source_format: SourceFormat::Csv,
        clamp_negative: metadata.clamp_negative,
    };
    let value = raw.build(&mut warnings)?;
    // A CSV curve's casing of 0 is the caller saying "unknown" (it enters no flight).
    warnings.retain(|w| {
        !(w.kind == WarningKind::ZeroValue
            && (w.message == "diameter is 0" || w.message == "length is 0"))
    });
    Ok(Parsed { value, warnings })
}

/// Writes a motor's curve as CSV with a `time_s,thrust_n` header; everything else is listed
/// as lost.
///
/// ```
/// let text = "A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n";
/// let motor = &thrust_parser::read_eng(text)?[0].value;
/// let written = thrust_parser::write_csv_curve(motor);
/// assert_eq!(written.text, "time_s,thrust_n\n0,0\n0.1,5\n0.5,0\n");
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn write_csv_curve(motor: &Motor) -> Written {
    let mut text = String::from("time_s,thrust_n\n");
    for point in &motor.points {
        text.push_str(&number(point.time_s));
        text.push(',');
        text.push_str(&number(point.thrust_n));
        text.push('\n');
    }
    let losses = vec![format!(
        "{}: CSV carries only the curve (designation, manufacturer, dimensions, masses and \
         delays are left out)",
        motor.designation
    )];
    Written { text, losses }
}
