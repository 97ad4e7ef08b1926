//! The delay field, with one rule for `.eng` and `.rse`.

use crate::error::{Span, Warning, WarningKind};
use crate::motor::Delays;
use crate::number::parse_number;

/// Delays of 90 s or more are the files' way to say "plugged" (`99`, `100`, `1000`).
pub const PLUGGED_THRESHOLD_S: f64 = 90.0;

/// Reads a delay field: `None`, `-` or empty mean no delays; tokens are separated by runs of
/// `-` and `,`; `P` or `plugged` (any case) and numbers of 90 or more mean plugged; other
/// numbers are delays in seconds; anything else is warned about and ignored.
///
/// ```
/// use thrust_parser::parse_delays;
/// let (delays, warnings) = parse_delays("13-10-8-6-4", None);
/// assert_eq!(delays.seconds, [4.0, 6.0, 8.0, 10.0, 13.0]);
/// assert!(!delays.plugged && warnings.is_empty());
/// let (delays, _) = parse_delays("3,100", None);
/// assert_eq!((delays.seconds.as_slice(), delays.plugged), (&[3.0][..], true));
/// let (delays, warnings) = parse_delays("NE-1", None);
/// assert_eq!((delays.seconds.as_slice(), warnings.len()), (&[1.0][..], 1));
/// ```
pub fn parse_delays(field: &str, span: Option<Span>) -> (Delays, Vec<Warning>) {
    let mut delays = Delays::default();
    let mut warnings = Vec::new();
    if field.trim().eq_ignore_ascii_case("none") {
        return (delays, warnings);
    }
    for token in field
        .split(['-', ','])
        .map(str::trim)
        .filter(|t| !t.is_empty())
    {
        if token.eq_ignore_ascii_case("p") || token.eq_ignore_ascii_case("plugged") {
            delays.plugged = true;
            continue;
        }
        match parse_number(token) {
            Some(seconds) if seconds.is_finite() && seconds >= PLUGGED_THRESHOLD_S => {
                delays.plugged = true
            }
            Some(seconds) if seconds.is_finite() && seconds >= 0.0 => delays.seconds.push(seconds),
            _ => warnings.push(Warning::new(
                WarningKind::UnknownDelayToken,
                span,
                format!("delay token \"{token}\" means nothing and was ignored"),
            )),
        }
    }
    delays.seconds.sort_by(f64::total_cmp);
    delays.seconds.dedup();
    (delays, warnings)
}

/// Writes delays the way both formats read them back: `3-5-P` style with `separator`.
pub(crate) fn format_delays(delays: &Delays, separator: &str, plugged_token: &str) -> String {
    let mut tokens: Vec<String> = delays
        .seconds
        .iter()
        .map(|s| crate::write::number(*s))
        .collect();
    if delays.plugged {
        tokens.push(plugged_token.into());
    }
    tokens.join(separator)
}
