//! RockSim `.rse`: a raw document of attributes as written, its interpretation, the writer.

use crate::build::{At, RawMotor, RawPoint, ReadOptions};
use crate::error::{Error, ErrorKind, Parsed, Result, Span, Warning, WarningKind};
use crate::limits::{MAX_MOTORS_PER_FILE, MAX_POINTS_PER_MOTOR, MAX_XML_ATTRIBUTES, MAX_XML_DEPTH};
use crate::motor::{CurvePoint, Motor, MotorType, SourceFormat};
use crate::number::number_field;
use crate::text::to_u32;
use crate::write::{Written, exact, number};
use quick_xml::events::{BytesStart, Event};
use quick_xml::reader::Reader;
use std::borrow::Cow;

/// An attribute as written (value unescaped), with the position of its element.
#[derive(Debug, Clone, PartialEq)]
pub struct Attribute {
    /// The attribute's name, case as written.
    pub name: String,
    /// Its value.
    pub value: String,
}

/// One `<eng-data>` element as written.
#[derive(Debug, Clone, PartialEq)]
pub struct RsePoint {
    /// Its attributes (`t`, `f`, `m`, `cg`, ...).
    pub attributes: Vec<Attribute>,
    /// Where the element starts.
    pub span: Span,
}

/// One `<engine>` element as written.
#[derive(Debug, Clone, PartialEq)]
pub struct RseEngine {
    /// All attributes of `<engine>`, in file order.
    pub attributes: Vec<Attribute>,
    /// Where the element starts.
    pub span: Span,
    /// Text of `<comments>` (CDATA included); several are joined by a blank line.
    pub comments: String,
    /// The `<eng-data>` points of the first `<data>` element.
    pub points: Vec<RsePoint>,
    /// Oddities found while reading this engine.
    pub warnings: Vec<Warning>,
}

/// A `.rse` file: every engine of it; numbers are not yet interpreted.
#[derive(Debug, Clone, PartialEq)]
pub struct RseDocument {
    /// Every `<engine>`, in file order.
    pub engines: Vec<RseEngine>,
}

/// Byte offsets of line starts, to turn XML positions into line:column.
struct LineIndex<'a> {
    text: &'a str,
    starts: Vec<usize>,
}

impl<'a> LineIndex<'a> {
    fn new(text: &'a str) -> LineIndex<'a> {
        let bytes = text.as_bytes();
        let mut starts = vec![0];
        for (i, &b) in bytes.iter().enumerate() {
            let ends_line = b == b'\n' || (b == b'\r' && bytes.get(i + 1) != Some(&b'\n'));
            if ends_line {
                starts.push(i + 1);
            }
        }
        LineIndex { text, starts }
    }

    fn span(&self, offset: u64) -> Span {
        let offset = usize::try_from(offset)
            .unwrap_or(usize::MAX)
            .min(self.text.len());
        let line = self.starts.partition_point(|&s| s <= offset).max(1);
        let start = self.starts[line - 1];
        let prefix = self.text.get(start..offset).unwrap_or("");
        let column = if prefix.is_ascii() {
            prefix.len()
        } else {
            prefix.chars().count()
        };
        Span::new(to_u32(line), to_u32(column + 1))
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Context {
    Database,
    List,
    Engine,
    Comments,
    Data,
    Point,
    Skipped,
}

fn name_of<'b>(element: &'b BytesStart<'_>) -> Cow<'b, str> {
    String::from_utf8_lossy(element.name().into_inner())
}

fn attributes_of<'a>(element: &BytesStart<'a>, span: Span) -> Result<Vec<Attribute>> {
    let mut attributes = Vec::new();
    for attribute in element.attributes() {
        if attributes.len() >= MAX_XML_ATTRIBUTES {
            return Err(Error::at(
                ErrorKind::TooLarge {
                    what: "attributes on one element",
                    limit: MAX_XML_ATTRIBUTES,
                },
                span,
            ));
        }
        let attribute = attribute.map_err(|e| xml_error(e.to_string(), span))?;
        let name = String::from_utf8_lossy(attribute.key.into_inner()).into_owned();
        let value = attribute
            .unescape_value()
            .map_err(|e| xml_error(e.to_string(), span))?
            .into_owned();
        attributes.push(Attribute { name, value });
    }
    Ok(attributes)
}

fn xml_error(message: String, span: Span) -> Error {
    Error::at(ErrorKind::Xml { message }, span)
}

/// Reads the XML structure of a `.rse` text: `engine-database/engine-list/engine` (or a bare
/// `<engine>`), with comments and data points; unknown elements are skipped with a warning.
///
/// ```
/// let text = r#"<engine-database><engine-list>
/// <engine code="B6" mfg="Estes" dia="18." len="70." initWt="18.22" propWt="5.6" delays="0,2">
/// <data><eng-data t="0." f="0."/><eng-data t="0.5" f="5."/><eng-data t="0.9" f="0."/></data>
/// </engine></engine-list></engine-database>"#;
/// let document = thrust_parser::parse_rse_document(text)?;
/// assert_eq!(document.engines[0].points.len(), 3);
/// assert_eq!(document.engines[0].span, thrust_parser::Span::new(2, 1));
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn parse_rse_document(text: &str) -> Result<RseDocument> {
    let index = LineIndex::new(text);
    let mut reader = Reader::from_str(text);
    let mut stack: Vec<(Context, String, Span)> = Vec::new();
    let mut engines: Vec<RseEngine> = Vec::new();
    let mut data_seen = false;
    loop {
        let start = reader.buffer_position();
        let event = reader
            .read_event()
            .map_err(|error| xml_error(error.to_string(), index.span(reader.error_position())))?;
        let span = index.span(start);
        let (element, empty) = match event {
            Event::Start(element) => (element, false),
            Event::Empty(element) => (element, true),
            Event::End(_) => {
                stack.pop();
                continue;
            }
            Event::Text(content) => {
                if let Some((Context::Comments, ..)) = stack.last()
                    && let Some(engine) = engines.last_mut()
                {
                    let content = content
                        .xml_content()
                        .map_err(|e| xml_error(e.to_string(), span))?;
                    engine.comments.push_str(&content);
                }
                continue;
            }
            Event::CData(content) => {
                if let Some((Context::Comments, ..)) = stack.last()
                    && let Some(engine) = engines.last_mut()
                {
                    engine.comments.push_str(&String::from_utf8_lossy(&content));
                }
                continue;
            }
            Event::GeneralRef(reference) => {
                let resolved = match reference.resolve_char_ref() {
                    Ok(Some(c)) => c.to_string(),
                    _ => {
                        let name = reference
                            .decode()
                            .map_err(|e| xml_error(e.to_string(), span))?;
                        match quick_xml::escape::resolve_predefined_entity(&name) {
                            Some(value) => value.to_string(),
                            None => {
                                return Err(xml_error(
                                    format!(
                                        "unknown entity &{name}; (only the five XML entities are allowed)"
                                    ),
                                    span,
                                ));
                            }
                        }
                    }
                };
                if let (Some((Context::Comments, ..)), Some(engine)) =
                    (stack.last(), engines.last_mut())
                {
                    engine.comments.push_str(&resolved);
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        if stack.len() >= MAX_XML_DEPTH {
            return Err(Error::at(
                ErrorKind::TooLarge {
                    what: "levels of nested XML elements",
                    limit: MAX_XML_DEPTH,
                },
                span,
            ));
        }
        let name = name_of(&element).into_owned();
        let parent = stack.last().map(|(context, ..)| *context);
        let context = match (parent, name.as_str()) {
            (None, "engine-database") => Context::Database,
            (Some(Context::Database), "engine-list") => Context::List,
            (None | Some(Context::List), "engine") => {
                if engines.len() >= MAX_MOTORS_PER_FILE {
                    return Err(Error::at(
                        ErrorKind::TooLarge {
                            what: "motors in one file",
                            limit: MAX_MOTORS_PER_FILE,
                        },
                        span,
                    ));
                }
                engines.push(RseEngine {
                    attributes: attributes_of(&element, span)?,
                    span,
                    comments: String::new(),
                    points: Vec::new(),
                    warnings: Vec::new(),
                });
                data_seen = false;
                Context::Engine
            }
            (Some(Context::Engine), "comments") => {
                if let Some(engine) = engines.last_mut()
                    && !engine.comments.is_empty()
                {
                    engine.comments.push_str("\n\n");
                }
                Context::Comments
            }
            (Some(Context::Engine), "data") if !data_seen => {
                data_seen = true;
                Context::Data
            }
            (Some(Context::Data), "eng-data") => {
                if let Some(engine) = engines.last_mut() {
                    if engine.points.len() >= MAX_POINTS_PER_MOTOR {
                        return Err(Error::at(
                            ErrorKind::TooLarge {
                                what: "points in one motor",
                                limit: MAX_POINTS_PER_MOTOR,
                            },
                            span,
                        ));
                    }
                    engine.points.push(RsePoint {
                        attributes: attributes_of(&element, span)?,
                        span,
                    });
                }
                Context::Point
            }
            (Some(Context::Skipped), _) => Context::Skipped,
            (None, _) => {
                return Err(xml_error(
                    format!("the root element is <{name}>, expected <engine-database> or <engine>"),
                    span,
                ));
            }
            _ => {
                let message = format!(
                    "unknown element <{name}> inside <{}> was skipped",
                    stack.last().map_or("", |(_, n, _)| n.as_str())
                );
                if let Some(engine) = engines.last_mut() {
                    engine.warnings.push(Warning::new(
                        WarningKind::UnknownContent,
                        Some(span),
                        message,
                    ));
                }
                Context::Skipped
            }
        };
        if !empty {
            stack.push((context, name, span));
        }
    }
    if let Some((_, name, span)) = stack.last() {
        return Err(xml_error(format!("<{name}> is never closed"), *span));
    }
    if engines.is_empty() {
        return Err(Error::new(ErrorKind::NoMotors, Some(Span::new(1, 1))));
    }
    Ok(RseDocument { engines })
}

fn trim_ascii(text: &str) -> &str {
    text.trim_matches(|c: char| c.is_ascii_whitespace())
}

fn find<'b>(attributes: &'b [Attribute], name: &str) -> Option<&'b str> {
    attributes
        .iter()
        .find(|a| a.name == name)
        .map(|a| a.value.as_ref())
}

impl RseEngine {
    fn required(&self, name: &'static str) -> Result<&str> {
        find(&self.attributes, name).ok_or_else(|| {
            Error::at(
                ErrorKind::MissingAttribute {
                    element: "engine",
                    attribute: name,
                },
                self.span,
            )
        })
    }

    fn number(&self, name: &'static str) -> Result<At<f64>> {
        Ok(At {
            value: number_field(self.required(name)?.trim(), name, self.span)?,
            span: Some(self.span),
        })
    }

    /// Interprets the engine: grams → kg, mm → m, delays, per-point mass and CG, curve
    /// conventions.
    ///
    /// ```
    /// let text = r#"<engine code="B6-4" mfg="Estes" dia="18." len="70." initWt="18.22"
    ///   propWt="5.6" delays="0,2,4,6" Type="single-use"><data>
    ///   <eng-data t="0." f="0." m="5.6" cg="35."/><eng-data t="0.9" f="0." m="0." cg="35."/>
    ///   <eng-data t="0.2" f="12." m="4.1" cg="35."/></data></engine>"#;
    /// let document = thrust_parser::parse_rse_document(text)?;
    /// let motor = document.engines[0].to_motor()?.value;
    /// assert_eq!(motor.designation, "B6");
    /// assert!((motor.total_mass_kg - 0.01822).abs() < 1e-15);
    /// assert!((motor.points[1].propellant_mass_kg.unwrap_or(0.0) - 0.0041).abs() < 1e-12);
    /// # Ok::<(), thrust_parser::Error>(())
    /// ```
    pub fn to_motor(&self) -> Result<Parsed<Motor>> {
        self.to_motor_with(ReadOptions::default())
    }

    /// [`RseEngine::to_motor`] with `options` (negative thrusts clamped).
    pub fn to_motor_with(&self, options: ReadOptions) -> Result<Parsed<Motor>> {
        let mut warnings = self.warnings.clone();
        let designation = trim_ascii(self.required("code")?).to_string();
        let manufacturer = trim_ascii(self.required("mfg")?).to_string();
        let diameter_mm = self.number("dia")?;
        let length_mm = self.number("len")?;
        let grams_to_kg = |at: At<f64>| At {
            value: at.value / 1000.0,
            span: at.span,
        };
        let total_kg = grams_to_kg(self.number("initWt")?);
        let propellant_kg = grams_to_kg(self.number("propWt")?);
        let (delays, delay_warnings) = match find(&self.attributes, "delays") {
            Some(field) => crate::delays::parse_delays(field, Some(self.span)),
            None => Default::default(),
        };
        warnings.extend(delay_warnings);
        let motor_type = match find(&self.attributes, "Type").map(str::to_ascii_lowercase) {
            Some(t) if t.starts_with("single") => MotorType::SingleUse,
            Some(t) if t.starts_with("reload") => MotorType::Reloadable,
            Some(t) if t.starts_with("hybrid") => MotorType::Hybrid,
            _ => MotorType::Unknown,
        };
        let mut points = Vec::with_capacity(self.points.len() + 1);
        for point in &self.points {
            let value = |name: &'static str| -> Result<f64> {
                let text = find(&point.attributes, name).ok_or_else(|| {
                    Error::at(
                        ErrorKind::MissingAttribute {
                            element: "eng-data",
                            attribute: name,
                        },
                        point.span,
                    )
                })?;
                number_field(text.trim(), name, point.span)
            };
            let optional = |name: &str| {
                find(&point.attributes, name)
                    .and_then(|text| crate::number::parse_number(text.trim()))
            };
            points.push(RawPoint {
                point: CurvePoint {
                    time_s: value("t")?,
                    thrust_n: value("f")?,
                    propellant_mass_kg: optional("m").map(|grams| grams / 1000.0),
                    cg_m: optional("cg").map(|mm| mm / 1000.0),
                },
                span: point.span,
                thrust_span: point.span,
            });
        }
        check_point_data(
            &mut points,
            propellant_kg.value,
            length_mm.value / 1000.0,
            self.span,
            &mut warnings,
        );
        let raw = RawMotor {
            designation: At {
                value: designation,
                span: Some(self.span),
            },
            manufacturer,
            diameter_mm,
            length_mm,
            delays,
            propellant_kg,
            total_kg,
            points,
            comments: self.comments.trim().to_string(),
            motor_type,
            source_format: SourceFormat::Rse,
            clamp_negative: options.clamp_negative,
        };
        let value = raw.build(&mut warnings)?;
        Ok(Parsed { value, warnings })
    }
}

/// Keeps per-point masses and CGs only when every point has a plausible one.
fn check_point_data(
    points: &mut [RawPoint],
    propellant_kg: f64,
    length_m: f64,
    span: Span,
    warnings: &mut Vec<Warning>,
) {
    let masses: Vec<Option<f64>> = points.iter().map(|p| p.point.propellant_mass_kg).collect();
    let tolerance_kg = 1e-6 + propellant_kg * 1e-3;
    let mass_problem = if masses.iter().any(Option::is_none) {
        Some("not every point has a valid m")
    } else if masses.iter().flatten().all(|&m| m == 0.0) {
        Some("every m is 0 (placeholders)")
    } else if masses
        .iter()
        .flatten()
        .any(|&m| !(0.0..=propellant_kg + tolerance_kg).contains(&m))
    {
        Some("an m lies outside 0 to propWt")
    } else {
        None
    };
    let cgs: Vec<Option<f64>> = points.iter().map(|p| p.point.cg_m).collect();
    let cg_problem = if cgs.iter().any(Option::is_none) {
        Some("not every point has a valid cg")
    } else if cgs.iter().flatten().all(|&c| c == 0.0) {
        Some("every cg is 0 (placeholders)")
    } else if cgs
        .iter()
        .flatten()
        .any(|&c| !(0.0..=length_m * (1.0 + 1e-9)).contains(&c))
    {
        Some("a cg lies outside the motor's length")
    } else {
        None
    };
    let any_mass = masses.iter().any(Option::is_some);
    let any_cg = cgs.iter().any(Option::is_some);
    if let (Some(problem), true) = (mass_problem, any_mass) {
        warnings.push(Warning::new(
            WarningKind::PointDataDropped,
            Some(span),
            format!("per-point masses left out: {problem}"),
        ));
    }
    if let (Some(problem), true) = (cg_problem, any_cg) {
        warnings.push(Warning::new(
            WarningKind::PointDataDropped,
            Some(span),
            format!("per-point CGs left out: {problem}"),
        ));
    }
    for raw in points.iter_mut() {
        if mass_problem.is_some() {
            raw.point.propellant_mass_kg = None;
        }
        if cg_problem.is_some() {
            raw.point.cg_m = None;
        }
    }
}

/// Reads every engine of a `.rse` text; the first bad engine fails the file.
///
/// ```
/// let text = r#"<engine-database><engine-list><engine code="A8" mfg="Estes" dia="18."
///   len="70." initWt="16.15" propWt="3.12" delays="3,5"><data><eng-data t="0." f="0."/>
///   <eng-data t="0.2" f="10."/><eng-data t="0.7" f="0."/></data></engine>
///   </engine-list></engine-database>"#;
/// let motors = thrust_parser::read_rse(text)?;
/// assert_eq!(motors[0].value.delays.seconds, [3.0, 5.0]);
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn read_rse(text: &str) -> Result<Vec<Parsed<Motor>>> {
    parse_rse_document(text)?
        .engines
        .iter()
        .map(RseEngine::to_motor)
        .collect()
}

fn attribute(text: &mut String, name: &str, value: &str) {
    text.push(' ');
    text.push_str(name);
    text.push_str("=\"");
    text.push_str(&quick_xml::escape::escape(value));
    text.push('"');
}

/// Writes motors as one `.rse` document that [`read_rse`] reads back to the same motors.
///
/// ```
/// let text = "A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n";
/// let motors: Vec<_> = thrust_parser::read_eng(text)?.into_iter().map(|m| m.value).collect();
/// let written = thrust_parser::write_rse(&motors);
/// let again = thrust_parser::read_rse(&written.text)?;
/// assert_eq!(again[0].value.points, motors[0].points);
/// assert_eq!(again[0].value.delays, motors[0].delays);
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn write_rse(motors: &[Motor]) -> Written {
    let mut written = Written::default();
    let text = &mut written.text;
    text.push_str("<engine-database>\n  <engine-list>\n");
    for motor in motors {
        text.push_str("    <engine");
        attribute(text, "code", &motor.designation);
        attribute(text, "mfg", &motor.manufacturer);
        attribute(text, "Type", motor.motor_type.as_str());
        attribute(text, "dia", &number(motor.diameter_m * 1000.0));
        attribute(text, "len", &number(motor.length_m * 1000.0));
        attribute(text, "initWt", &number(motor.total_mass_kg * 1000.0));
        attribute(text, "propWt", &number(motor.propellant_mass_kg * 1000.0));
        attribute(
            text,
            "delays",
            &crate::delays::format_delays(&motor.delays, ",", "1000"),
        );
        attribute(text, "auto-calc-mass", "1");
        attribute(text, "auto-calc-cg", "1");
        text.push_str(">\n");
        if !motor.comments.is_empty() {
            text.push_str("      <comments>");
            text.push_str(&quick_xml::escape::escape(motor.comments.as_str()));
            text.push_str("</comments>\n");
        }
        text.push_str("      <data>\n");
        for point in &motor.points {
            text.push_str("        <eng-data");
            attribute(text, "t", &exact(point.time_s));
            attribute(text, "f", &exact(point.thrust_n));
            if let Some(mass) = point
                .propellant_mass_kg
                .filter(|_| motor.has_point_masses())
            {
                attribute(text, "m", &number(mass * 1000.0));
            }
            if let Some(cg) = point.cg_m.filter(|_| motor.has_point_cgs()) {
                attribute(text, "cg", &number(cg * 1000.0));
            }
            text.push_str("/>\n");
        }
        text.push_str("      </data>\n    </engine>\n");
    }
    text.push_str("  </engine-list>\n</engine-database>\n");
    written
}
