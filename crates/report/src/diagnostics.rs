//! Findings as data and as text: the JSON object `{code, severity, message, line, column}`
//! (position null where none) and the line `file:line:col: SEVERITY: message`.

use serde_json::{Value, json};
use thrust_parser::Diagnostic;

/// The JSON object of a finding.
///
/// ```
/// use thrust_parser::{Diagnostic, Severity, Span};
/// let d = Diagnostic::new("times_sorted", Severity::Warning, "sorted").at(Some(Span::new(4, 1)));
/// let object = thrust_report::diagnostic_json(&d);
/// assert_eq!(object, serde_json::json!({"code": "times_sorted", "severity": "warning",
///     "message": "sorted", "line": 4, "column": 1}));
/// ```
pub fn diagnostic_json(d: &Diagnostic) -> Value {
    json!({
        "code": d.code,
        "severity": d.severity.name(),
        "message": d.message,
        "line": d.span.map(|s| s.line),
        "column": d.span.map(|s| s.column),
    })
}

/// Serialises findings as an array of [`diagnostic_json`] objects (for `serialize_with`).
pub fn serialize_diagnostics<S: serde::Serializer>(
    diagnostics: &[Diagnostic],
    serializer: S,
) -> Result<S::Ok, S::Error> {
    serializer.collect_seq(diagnostics.iter().map(diagnostic_json))
}

/// `origin:line:col: severity: message`, the position and origin where there are any.
///
/// ```
/// use thrust_parser::{Diagnostic, Severity, Span};
/// let d = Diagnostic::new("curve_starts_late", Severity::Note, "late").at(Some(Span::new(10, 1)));
/// assert_eq!(thrust_report::diagnostic_line(Some("a8.eng"), &d), "a8.eng:10:1: note: late");
/// assert_eq!(thrust_report::diagnostic_line(None, &Diagnostic { span: None, ..d }), "note: late");
/// ```
pub fn diagnostic_line(origin: Option<&str>, d: &Diagnostic) -> String {
    let place = match (origin, d.span) {
        (Some(origin), Some(span)) => format!("{origin}:{span}: "),
        (Some(origin), None) => format!("{origin}: "),
        (None, Some(span)) => format!("{span}: "),
        (None, None) => String::new(),
    };
    format!("{place}{}: {}", d.severity, d.message)
}
