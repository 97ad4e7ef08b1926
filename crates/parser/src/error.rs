//! Errors, warnings and source positions.

use std::fmt;

/// A position in a source file: line and column (both from 1, columns in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Span {
    /// Line number, from 1.
    pub line: u32,
    /// Column in characters, from 1.
    pub column: u32,
}

impl Span {
    /// A span at `line:column`.
    ///
    /// ```
    /// assert_eq!(thrust_parser::Span::new(3, 14).to_string(), "3:14");
    /// ```
    pub fn new(line: u32, column: u32) -> Span {
        Span { line, column }
    }
}

impl fmt::Display for Span {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// What went wrong while reading a motor file.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ErrorKind {
    /// A field that must be a number is not one (`found` is the text).
    InvalidNumber {
        /// Which field (`time`, `thrust`, `diameter`, ...).
        field: &'static str,
        /// The offending text.
        found: String,
    },
    /// A number is NaN, infinite or outside what the field allows.
    OutOfRange {
        /// Which field.
        field: &'static str,
        /// The value read, in the file's units.
        value: f64,
        /// Why it is refused and what to do.
        reason: String,
    },
    /// A `.eng` header line with fewer than 7 fields.
    HeaderFields {
        /// How many fields the line has.
        found: usize,
        /// The offending line.
        line_text: String,
    },
    /// A `.eng` data line that is not two numbers.
    DataFields {
        /// How many fields the line has.
        found: usize,
        /// The offending line.
        line_text: String,
    },
    /// Data lines before any header line.
    MissingHeader {
        /// The first data line.
        line_text: String,
    },
    /// A file without any motor in it.
    NoMotors,
    /// A motor with fewer than two curve points.
    TooFewPoints {
        /// The motor's designation.
        designation: String,
        /// How many points it has.
        found: usize,
    },
    /// A curve without impulse: zero thrust everywhere, or every point at one time.
    ZeroImpulse {
        /// The motor's designation.
        designation: String,
    },
    /// A negative time or thrust.
    Negative {
        /// `time` or `thrust`.
        field: &'static str,
        /// The value read.
        value: f64,
    },
    /// Propellant mass above the loaded mass.
    PropellantAboveTotal {
        /// Propellant mass as read, kg.
        propellant_kg: f64,
        /// Total mass as read, kg.
        total_kg: f64,
    },
    /// A malformed XML document.
    Xml {
        /// The XML reader's message.
        message: String,
    },
    /// An XML element lacks an attribute the format requires.
    MissingAttribute {
        /// The element's name.
        element: &'static str,
        /// The attribute's name.
        attribute: &'static str,
    },
    /// A CSV curve that cannot be read.
    Csv {
        /// What is wrong.
        message: String,
    },
    /// A document larger than the reader accepts (see [`crate::limits`]).
    TooLarge {
        /// What exceeded its limit.
        what: &'static str,
        /// The limit.
        limit: usize,
    },
}

/// An error with the position it was found at.
///
/// `Display` gives `line:column: message (hint)`; the CLI puts the file name in front.
#[derive(Debug, Clone, PartialEq)]
pub struct Error {
    inner: Box<(ErrorKind, Option<Span>)>,
}

impl Error {
    /// An error of `kind` at `span`.
    ///
    /// ```
    /// use thrust_parser::{Error, ErrorKind, Span};
    /// let error = Error::new(ErrorKind::NoMotors, Some(Span::new(1, 1)));
    /// assert_eq!(error.span(), Some(Span::new(1, 1)));
    /// ```
    pub fn new(kind: ErrorKind, span: Option<Span>) -> Error {
        Error {
            inner: Box::new((kind, span)),
        }
    }

    /// What went wrong.
    ///
    /// ```
    /// let error = thrust_parser::read_eng("").unwrap_err();
    /// assert_eq!(error.kind(), &thrust_parser::ErrorKind::NoMotors);
    /// ```
    pub fn kind(&self) -> &ErrorKind {
        &self.inner.0
    }

    /// Where it went wrong, when a position is known.
    ///
    /// ```
    /// let error = thrust_parser::read_eng("A8 18 70\n").unwrap_err();
    /// assert_eq!(error.span(), Some(thrust_parser::Span::new(1, 1)));
    /// ```
    pub fn span(&self) -> Option<Span> {
        self.inner.1
    }

    /// A likely fix, in words.
    ///
    /// ```
    /// let error = thrust_parser::read_eng("A8 18 70\n").unwrap_err();
    /// assert!(error.hint().contains("7 fields"));
    /// ```
    pub fn hint(&self) -> String {
        match self.kind() {
            ErrorKind::InvalidNumber { .. } => {
                "write a plain decimal number such as 0.25, 12 or 1.5e-3".into()
            }
            ErrorKind::OutOfRange { reason, .. } => reason.clone(),
            ErrorKind::HeaderFields { .. } => {
                "a header has 7 fields: designation diameter_mm length_mm delays \
                 propellant_kg total_kg manufacturer"
                    .into()
            }
            ErrorKind::MissingHeader { .. } => {
                "a header has 7 fields: designation diameter_mm length_mm delays \
                 propellant_kg total_kg manufacturer; a bare curve reads as CSV with \
                 --input-format csv or [motor] format = \"csv\", and its masses"
                    .into()
            }
            ErrorKind::DataFields { .. } => {
                "a data line holds two numbers, time (s) and thrust (N); start comments with ';'"
                    .into()
            }
            ErrorKind::NoMotors => "the file holds no motor entry".into(),
            ErrorKind::TooFewPoints { .. } => "a thrust curve needs at least two points".into(),
            ErrorKind::ZeroImpulse { .. } => {
                "give the curve's non-zero thrust values at increasing times".into()
            }
            ErrorKind::Negative { field: "thrust", .. } => {
                "thrusts are never negative; a static fire's load-cell drift reads as 0 with --clamp-negative or [motor] clamp_negative = true".into()
            }
            ErrorKind::Negative { .. } => "times are never negative".into(),
            ErrorKind::PropellantAboveTotal { propellant_kg, .. } => {
                if *propellant_kg > 1.0 {
                    "masses are in kilograms; this looks like grams (divide by 1000)".into()
                } else {
                    "the propellant mass is part of the total mass; check the two fields' order"
                        .into()
                }
            }
            ErrorKind::Xml { .. } => "the file must be well-formed XML".into(),
            ErrorKind::MissingAttribute { element, attribute } => {
                format!("add {attribute}=\"...\" to <{element}>")
            }
            ErrorKind::Csv { .. } => {
                "a curve CSV has two columns, time (s) and thrust (N), optionally under a header"
                    .into()
            }
            ErrorKind::TooLarge { .. } => "split the file or shorten it".into(),
        }
    }

    pub(crate) fn at(kind: ErrorKind, span: Span) -> Error {
        Error::new(kind, Some(span))
    }
}

impl fmt::Display for ErrorKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ErrorKind::InvalidNumber { field, found } => {
                write!(f, "expected a number for {field}, found \"{found}\"")
            }
            ErrorKind::OutOfRange { field, value, .. } => {
                write!(f, "{field} {value} is not acceptable")
            }
            ErrorKind::HeaderFields { found, line_text } => write!(
                f,
                "expected a header line of 7 fields, found {found}: \"{line_text}\""
            ),
            ErrorKind::DataFields { found, line_text } => write!(
                f,
                "expected a data line of 2 numbers (time thrust), found {found} fields: \
                 \"{line_text}\""
            ),
            ErrorKind::MissingHeader { line_text } => {
                write!(f, "data before any header line: \"{line_text}\"")
            }
            ErrorKind::NoMotors => write!(f, "no motor found"),
            ErrorKind::TooFewPoints { designation, found } => {
                write!(f, "motor {designation} has {found} curve point(s)")
            }
            ErrorKind::ZeroImpulse { designation } => {
                write!(
                    f,
                    "motor {designation} has no impulse (zero thrust, or no duration)"
                )
            }
            ErrorKind::Negative { field, value } => write!(f, "negative {field} {value}"),
            ErrorKind::PropellantAboveTotal {
                propellant_kg,
                total_kg,
            } => write!(
                f,
                "propellant mass {propellant_kg} kg is above the total mass {total_kg} kg"
            ),
            ErrorKind::Xml { message } => write!(f, "XML error: {message}"),
            ErrorKind::MissingAttribute { element, attribute } => {
                write!(f, "<{element}> has no {attribute} attribute")
            }
            ErrorKind::Csv { message } => write!(f, "{message}"),
            ErrorKind::TooLarge { what, limit } => write!(f, "more than {limit} {what}"),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if let Some(span) = self.span() {
            write!(f, "{span}: ")?;
        }
        write!(f, "{} (hint: {})", self.kind(), self.hint())
    }
}

impl std::error::Error for Error {}

/// What a non-fatal fix-up or oddity was.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum WarningKind {
    /// A UTF-8 byte-order mark was removed.
    ByteOrderMark,
    /// The file is not UTF-8 and was read as Latin-1.
    NotUtf8,
    /// A `;` comment after the data on a line.
    InlineComment,
    /// A comment line between data lines of one motor.
    CommentInData,
    /// A blank line inside a data block.
    BlankLineInData,
    /// A header with more than 7 fields.
    ExtraHeaderFields,
    /// A delay token that means nothing and was ignored.
    UnknownDelayToken,
    /// The designation carried a delay that the delay field did not list.
    DelayFromDesignation,
    /// A `(0, 0)` point was put first.
    InsertedZeroPoint,
    /// An exact duplicate point was dropped.
    DuplicatePoint,
    /// Two thrusts at one time: kept as a step.
    StepInCurve,
    /// Points of one run of equal times beyond its first and last were dropped.
    StepPointsDropped,
    /// Points were out of time order and were sorted.
    Sorted,
    /// The curve does not end at zero thrust.
    NoFinalZero,
    /// Thrust falls to zero before the end of the curve.
    ZeroThrustInside,
    /// A dimension or mass is zero.
    ZeroValue,
    /// Per-point masses or CGs that cannot be right were left out.
    PointDataDropped,
    /// An element or attribute the reader does not know.
    UnknownContent,
    /// The designation's class letter does not match the computed impulse.
    DesignationMismatch,
    /// A CSV header's unit (`ms`, `lbf`, `kgf`, `kN`) was converted to SI.
    UnitConverted,
    /// The curve was changed as asked (negative thrusts clamped to zero).
    CurveModified,
}

/// How much a finding matters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Severity {
    /// A rule applied as documented; nothing to act on.
    Note,
    /// Something to check: the input is odd or the flight is off.
    Warning,
    /// The flight is unsafe as given.
    Danger,
}

impl Severity {
    /// `note`, `warning`, `danger`.
    pub fn name(self) -> &'static str {
        match self {
            Severity::Note => "note",
            Severity::Warning => "warning",
            Severity::Danger => "danger",
        }
    }
}

impl fmt::Display for Severity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl WarningKind {
    /// The stable code of the finding (DESIGN §10; README "Warning codes").
    ///
    /// ```
    /// use thrust_parser::{Severity, WarningKind};
    /// assert_eq!(WarningKind::InsertedZeroPoint.code(), "curve_starts_late");
    /// assert_eq!(WarningKind::InsertedZeroPoint.severity(), Severity::Note);
    /// assert_eq!(WarningKind::Sorted.severity(), Severity::Warning);
    /// ```
    pub fn code(self) -> &'static str {
        match self {
            WarningKind::ByteOrderMark => "byte_order_mark",
            WarningKind::NotUtf8 => "latin1_text",
            WarningKind::InlineComment | WarningKind::CommentInData => "comment_in_data",
            WarningKind::BlankLineInData => "blank_line_in_data",
            WarningKind::ExtraHeaderFields => "extra_header_fields",
            WarningKind::UnknownDelayToken => "unknown_delay_token",
            WarningKind::DelayFromDesignation => "delay_from_designation",
            WarningKind::InsertedZeroPoint => "curve_starts_late",
            WarningKind::DuplicatePoint => "duplicate_point",
            WarningKind::StepInCurve | WarningKind::StepPointsDropped => "thrust_step",
            WarningKind::Sorted => "times_sorted",
            WarningKind::NoFinalZero => "no_final_zero",
            WarningKind::ZeroThrustInside => "zero_thrust_inside",
            WarningKind::ZeroValue => "zero_value",
            WarningKind::PointDataDropped => "point_data_dropped",
            WarningKind::UnknownContent => "unknown_content",
            WarningKind::DesignationMismatch => "designation_mismatch",
            WarningKind::UnitConverted => "unit_converted",
            WarningKind::CurveModified => "curve_modified",
        }
    }

    /// Notes for the documented rules that change nothing a user must check (a BOM, a late
    /// start, a blank line, a delay read from the designation, a converted unit); warnings
    /// for the rest.
    pub fn severity(self) -> Severity {
        match self {
            WarningKind::ByteOrderMark
            | WarningKind::BlankLineInData
            | WarningKind::DelayFromDesignation
            | WarningKind::InsertedZeroPoint
            | WarningKind::UnitConverted
            | WarningKind::CurveModified => Severity::Note,
            _ => Severity::Warning,
        }
    }
}

/// A finding of any part of `thrust` (a reader, the rocket-file checks, a flight), as data:
/// a stable code, its severity, the message and, where known, its position.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// Stable code (`curve_starts_late`, `no_recovery`...).
    pub code: &'static str,
    /// How much it matters.
    pub severity: Severity,
    /// What happened, in words.
    pub message: String,
    /// Where, when a position is known.
    pub span: Option<Span>,
}

impl Diagnostic {
    /// A finding without a position.
    pub fn new(code: &'static str, severity: Severity, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            code,
            severity,
            message: message.into(),
            span: None,
        }
    }

    /// The same finding at `span`.
    pub fn at(self, span: Option<Span>) -> Diagnostic {
        Diagnostic { span, ..self }
    }

    /// True for a warning or a danger (what `--deny-warnings` fails on).
    pub fn is_actionable(&self) -> bool {
        self.severity >= Severity::Warning
    }
}

impl From<&Warning> for Diagnostic {
    /// ```
    /// use thrust_parser::{Diagnostic, Severity, Span, Warning, WarningKind};
    /// let warning = Warning::new(WarningKind::Sorted, Some(Span::new(4, 1)), "sorted");
    /// let d = Diagnostic::from(&warning);
    /// assert_eq!((d.code, d.severity, d.span), ("times_sorted", Severity::Warning, Some(Span::new(4, 1))));
    /// ```
    fn from(warning: &Warning) -> Diagnostic {
        Diagnostic {
            code: warning.kind.code(),
            severity: warning.kind.severity(),
            message: warning.message.clone(),
            span: warning.span,
        }
    }
}

/// A non-fatal finding: something the reader fixed up or the user should know.
#[derive(Debug, Clone, PartialEq)]
pub struct Warning {
    /// What kind of finding.
    pub kind: WarningKind,
    /// Where, when a position is known.
    pub span: Option<Span>,
    /// What happened, in words.
    pub message: String,
}

impl Warning {
    /// A warning of `kind` at `span`.
    ///
    /// ```
    /// use thrust_parser::{Span, Warning, WarningKind};
    /// let warning = Warning::new(WarningKind::Sorted, Some(Span::new(4, 1)), "sorted");
    /// assert_eq!(warning.to_string(), "4:1: sorted");
    /// ```
    pub fn new(kind: WarningKind, span: Option<Span>, message: impl Into<String>) -> Warning {
        Warning {
            kind,
            span,
            message: message.into(),
        }
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.span {
            Some(span) => write!(f, "{span}: {}", self.message),
            None => write!(f, "{}", self.message),
        }
    }
}

/// A value together with the warnings found while producing it.
#[derive(Debug, Clone, PartialEq)]
pub struct Parsed<T> {
    /// The result.
    pub value: T,
    /// Fix-ups applied and oddities found, in file order.
    pub warnings: Vec<Warning>,
}

/// The parser's result type.
pub type Result<T> = std::result::Result<T, Error>;
