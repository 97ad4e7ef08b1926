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

/// A rocket-file error as a person reads it: `file:line:col: message`, then the line with a
/// caret under the column (rendered by `annotate-snippets`).
///
/// ```
/// let error = thrust_design::read_rocket_file("[rocket]\ndry_mass_kg = -1\n").unwrap_err();
/// let text = thrust_report::rocket_file_error_text("rocket.toml", &error);
/// assert!(text.starts_with("rocket.toml:2:15: "));
/// assert!(text.contains("dry_mass_kg = -1") && text.contains('^'));
/// ```
pub fn rocket_file_error_text(origin: &str, error: &thrust_design::RocketFileError) -> String {
    use annotate_snippets::{AnnotationKind, Group, Level, Renderer, Snippet};
    let headline = format!("{origin}:{error}");
    let line = error.line_text.trim_end();
    if line.is_empty() {
        return headline;
    }
    // The column counts characters; the snippet wants a byte range.
    let start = line
        .char_indices()
        .nth(error.span.column.saturating_sub(1) as usize)
        .map_or(line.len(), |(at, _)| at);
    let end = line[start..]
        .char_indices()
        .nth(1)
        .map_or(line.len(), |(at, _)| start + at)
        .max(start + usize::from(start < line.len()));
    // The headline says what; the snippet only shows where.
    let report = &[Group::with_level(Level::ERROR).element(
        Snippet::source(line)
            .line_start(error.span.line as usize)
            .path(origin)
            .annotation(AnnotationKind::Primary.span(start..end.min(line.len()))),
    )];
    format!("{headline}\n{}", Renderer::plain().render(report))
}
