//! RASP `.eng`: a raw document of fields as written, its interpretation, and the writer.

use crate::build::{At, RawMotor, RawPoint, ReadOptions};
use crate::error::{Error, ErrorKind, Parsed, Result, Span, Warning, WarningKind};
use crate::limits::MAX_MOTORS_PER_FILE;
use crate::motor::{CurvePoint, Motor, MotorType, SourceFormat};
use crate::number::{is_blank, number_field, split_fields};
use crate::text::{Line, lines};
use crate::write::{Written, exact, number, one_token};

/// A field as written, with its position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field<'a> {
    /// The text.
    pub text: &'a str,
    /// Where it starts.
    pub span: Span,
}

/// One motor entry of a `.eng` file, fields as written.
#[derive(Debug, Clone, PartialEq)]
pub struct EngEntry<'a> {
    /// Comment lines before the header, without the `;`.
    pub comments: Vec<&'a str>,
    /// The seven header fields in file order.
    pub header: [Field<'a>; 7],
    /// Data lines: time and thrust text.
    pub data: Vec<(Field<'a>, Field<'a>)>,
    /// Oddities found while splitting this entry (positions included).
    pub warnings: Vec<Warning>,
}

/// A `.eng` file split into entries; numbers are not yet interpreted.
#[derive(Debug, Clone, PartialEq)]
pub struct EngDocument<'a> {
    /// Every motor entry, in file order.
    pub entries: Vec<EngEntry<'a>>,
}

const HEADER_NAMES: [&str; 7] = [
    "designation",
    "diameter",
    "length",
    "delays",
    "propellant mass",
    "total mass",
    "manufacturer",
];

fn field<'a>(line: &Line<'a>, text: &'a str) -> Field<'a> {
    Field {
        text,
        span: line.span_of(text),
    }
}

fn trimmed(line: &str) -> &str {
    line.trim_matches(|c: char| c == ' ' || c == '\t')
}

/// Splits `.eng` text into entries (comments, header, data), without reading numbers.
///
/// ```
/// let text = "; my motor\nA8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n;\n";
/// let document = thrust_parser::parse_eng_document(text)?;
/// assert_eq!(document.entries[0].header[6].text, "Estes");
/// assert_eq!(document.entries[0].data.len(), 2);
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn parse_eng_document(text: &str) -> Result<EngDocument<'_>> {
    let mut entries: Vec<EngEntry<'_>> = Vec::new();
    let mut comments: Vec<&str> = Vec::new();
    let mut blank_line: Option<Span> = None;
    let mut comment_line: Option<Span> = None;
    for line in lines(text) {
        let line = line?;
        if is_blank(line.text) {
            blank_line.get_or_insert(Span::new(line.number, 1));
            continue;
        }
        let content = trimmed(line.text);
        if let Some(comment) = content.strip_prefix(';') {
            comment_line.get_or_insert(line.span_of(content));
            comments.push(comment.trim());
            continue;
        }
        let fields = split_fields(line.text);
        let stored = fields.stored();
        // Two fields after a header are data, even past a comment line (with a warning).
        if let (2, Some(entry)) = (fields.count, entries.last_mut()) {
            if let Some(span) = comment_line.take() {
                entry.warnings.push(Warning::new(
                    WarningKind::CommentInData,
                    Some(span),
                    "a comment line inside the data; the data goes on after it",
                ));
                entry.comments.append(&mut comments);
            }
            if let Some(span) = blank_line.take() {
                entry.warnings.push(Warning::new(
                    WarningKind::BlankLineInData,
                    Some(span),
                    "a blank line inside the data was skipped",
                ));
            }
            if let Some(comment) = fields.comment {
                entry.warnings.push(Warning::new(
                    WarningKind::InlineComment,
                    Some(line.span_of(comment).with_column_offset(-1)),
                    "a ';' comment after the data on this line was ignored",
                ));
            }
            entry
                .data
                .push((field(&line, stored[0]), field(&line, stored[1])));
            continue;
        }
        blank_line = None;
        let after_comment = comment_line.take().is_some();
        if fields.count >= 7 {
            if entries.len() >= MAX_MOTORS_PER_FILE {
                return Err(Error::at(
                    ErrorKind::TooLarge {
                        what: "motors in one file",
                        limit: MAX_MOTORS_PER_FILE,
                    },
                    Span::new(line.number, 1),
                ));
            }
            let mut warnings = Vec::new();
            let last = fields.count.min(stored.len()) - 1;
            if fields.count > 7 {
                warnings.push(Warning::new(
                    WarningKind::ExtraHeaderFields,
                    Some(line.span_of(stored[6])),
                    format!(
                        "the header has {} fields, not 7; the last one is taken as the \
                         manufacturer and the ones before it are ignored",
                        fields.count
                    ),
                ));
            }
            let header = [
                field(&line, stored[0]),
                field(&line, stored[1]),
                field(&line, stored[2]),
                field(&line, stored[3]),
                field(&line, stored[4]),
                field(&line, stored[5]),
                field(&line, stored[last]),
            ];
            if let Some(comment) = fields.comment {
                warnings.push(Warning::new(
                    WarningKind::InlineComment,
                    Some(line.span_of(comment).with_column_offset(-1)),
                    "a ';' comment after the header on this line was ignored",
                ));
            }
            entries.push(EngEntry {
                comments: std::mem::take(&mut comments),
                header,
                data: Vec::new(),
                warnings,
            });
            continue;
        }
        let line_text = content.to_string();
        let kind = if entries.is_empty() && fields.count == 2 {
            ErrorKind::MissingHeader { line_text }
        } else if entries.is_empty() || after_comment {
            ErrorKind::HeaderFields {
                found: fields.count,
                line_text,
            }
        } else {
            ErrorKind::DataFields {
                found: fields.count,
                line_text,
            }
        };
        return Err(Error::at(kind, line.span_of(content)));
    }
    if entries.is_empty() {
        return Err(Error::new(ErrorKind::NoMotors, Some(Span::new(1, 1))));
    }
    Ok(EngDocument { entries })
}

impl Span {
    fn with_column_offset(self, offset: i64) -> Span {
        let column = (i64::from(self.column) + offset).max(1);
        Span::new(self.line, u32::try_from(column).unwrap_or(1))
    }
}

impl EngEntry<'_> {
    /// Interprets the entry: numbers, units (mm → m), delays, curve conventions.
    ///
    /// ```
    /// let text = "B4-4 18 70 - 0.006 0.0189 Estes\n0.1 4\n0.9 0\n";
    /// let document = thrust_parser::parse_eng_document(text)?;
    /// let motor = document.entries[0].to_motor()?;
    /// assert_eq!(motor.value.designation, "B4");
    /// assert_eq!(motor.value.delays.seconds, [4.0]);
    /// assert_eq!(motor.value.points.len(), 3);
    /// # Ok::<(), thrust_parser::Error>(())
    /// ```
    pub fn to_motor(&self) -> Result<Parsed<Motor>> {
        self.to_motor_with(ReadOptions::default())
    }

    /// [`EngEntry::to_motor`] with `options` (negative thrusts clamped).
    pub fn to_motor_with(&self, options: ReadOptions) -> Result<Parsed<Motor>> {
        let mut warnings = self.warnings.clone();
        let number_at = |index: usize| -> Result<At<f64>> {
            let field = self.header[index];
            Ok(At {
                value: number_field(field.text, HEADER_NAMES[index], field.span)?,
                span: Some(field.span),
            })
        };
        let diameter_mm = number_at(1)?;
        let length_mm = number_at(2)?;
        let propellant_kg = number_at(4)?;
        let total_kg = number_at(5)?;
        let (delays, delay_warnings) =
            crate::delays::parse_delays(self.header[3].text, Some(self.header[3].span));
        warnings.extend(delay_warnings);
        let mut points = Vec::with_capacity(self.data.len() + 1);
        for (time, thrust) in &self.data {
            points.push(RawPoint {
                point: CurvePoint::new(
                    number_field(time.text, "time", time.span)?,
                    number_field(thrust.text, "thrust", thrust.span)?,
                ),
                span: time.span,
                thrust_span: thrust.span,
            });
        }
        let comments = self.comments.join("\n").trim_matches('\n').to_string();
        let raw = RawMotor {
            designation: At {
                value: self.header[0].text.to_string(),
                span: Some(self.header[0].span),
            },
            manufacturer: self.header[6].text.to_string(),
            diameter_mm,
            length_mm,
            delays,
            propellant_kg,
            total_kg,
            points,
            comments,
            motor_type: MotorType::Unknown,
            source_format: SourceFormat::Eng,
            clamp_negative: options.clamp_negative,
        };
        let value = raw.build(&mut warnings)?;
        Ok(Parsed { value, warnings })
    }
}

/// Reads every motor of a `.eng` text; the first bad entry fails the file.
///
/// ```
/// let text = "A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n;\n\
///             B4 18 70 2-4 0.006 0.0189 Estes\n0.2 4\n0.9 0\n";
/// let motors = thrust_parser::read_eng(text)?;
/// assert_eq!(motors.len(), 2);
/// assert_eq!(motors[1].value.delays.seconds, [2.0, 4.0]);
/// assert_eq!(motors[0].value.diameter_m, 0.018);
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn read_eng(text: &str) -> Result<Vec<Parsed<Motor>>> {
    parse_eng_document(text)?
        .entries
        .iter()
        .map(EngEntry::to_motor)
        .collect()
}

/// Writes motors as `.eng` text that [`read_eng`] reads back to the same motors, and says
/// what the format cannot carry.
///
/// ```
/// let text = "A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n";
/// let motors: Vec<_> = thrust_parser::read_eng(text)?.into_iter().map(|m| m.value).collect();
/// let written = thrust_parser::write_eng(&motors);
/// let again = thrust_parser::read_eng(&written.text)?;
/// assert_eq!(again[0].value, motors[0]);
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn write_eng(motors: &[Motor]) -> Written {
    let mut written = Written::default();
    for motor in motors {
        let name = &motor.designation;
        for line in motor.comments.split(['\r', '\n']) {
            // A comment line longer than a `.eng` line may be is wrapped over several.
            let chars: Vec<char> = line.chars().collect();
            let pieces: Vec<String> = if chars.is_empty() {
                vec![String::new()]
            } else {
                chars
                    .chunks(crate::limits::MAX_LINE_CHARS - 2)
                    .map(|piece| piece.iter().collect())
                    .collect()
            };
            if pieces.len() > 1 {
                written.losses.push(format!(
                    "{name}: a comment line of {} characters wrapped over {} lines",
                    chars.len(),
                    pieces.len()
                ));
            }
            for piece in pieces {
                written.text.push(';');
                written.text.push_str(&piece);
                written.text.push('\n');
            }
        }
        let designation = one_token(&motor.designation, "designation", name, &mut written.losses);
        let manufacturer = one_token(
            &motor.manufacturer,
            "manufacturer",
            name,
            &mut written.losses,
        );
        let delays = crate::delays::format_delays(&motor.delays, "-", "P");
        let delays = if delays.is_empty() {
            "-".to_string()
        } else {
            delays
        };
        written.text.push_str(&format!(
            "{designation} {} {} {delays} {} {} {manufacturer}\n",
            number(motor.diameter_m * 1000.0),
            number(motor.length_m * 1000.0),
            number(motor.propellant_mass_kg),
            number(motor.total_mass_kg),
        ));
        for point in &motor.points {
            written.text.push_str(&format!(
                "   {} {}\n",
                exact(point.time_s),
                exact(point.thrust_n)
            ));
        }
        written.text.push_str(";\n");
        if motor.has_point_masses() {
            written
                .losses
                .push(format!("{name}: per-point propellant masses"));
        }
        if motor.has_point_cgs() {
            written
                .losses
                .push(format!("{name}: per-point centres of gravity"));
        }
        if motor.motor_type != MotorType::Unknown {
            written.losses.push(format!(
                "{name}: motor type ({})",
                motor.motor_type.as_str()
            ));
        }
    }
    written
}
