//! Helpers shared by the writers.

/// Text written by a writer and what the target format could not carry.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Written {
    /// The file's text.
    pub text: String,
    /// One line per thing left out or changed (`"C6: per-point centres of gravity"`).
    pub losses: Vec<String>,
}

/// Formats a number with at most 12 significant digits, in the shortest form that reads
/// back to that value, so unit conversions leave no float noise (`17.999999999999996` → `18`).
pub(crate) fn number(value: f64) -> String {
    if !value.is_finite() {
        return "0".into();
    }
    let rounded: f64 = format!("{value:.11e}").parse().unwrap_or(value);
    let text = format!("{rounded}");
    if text == "-0" { "0".into() } else { text }
}

/// Writes a curve value (time or thrust) exactly: these come from files unconverted, and
/// rounding could merge two close points.
pub(crate) fn exact(value: f64) -> String {
    if value == 0.0 || !value.is_finite() {
        "0".into()
    } else {
        format!("{value}")
    }
}

/// How a name is written as one `.eng` field: every character the reader splits fields or
/// lines on (space, tab, VT, FF, CR, LF, `;`) becomes `_`; an empty name becomes `unknown`.
///
/// ```
/// assert_eq!(thrust_parser::eng_token("Animal Motor Works"), "Animal_Motor_Works");
/// assert_eq!(thrust_parser::eng_token(""), "unknown");
/// ```
pub fn eng_token(text: &str) -> String {
    if text.is_empty() {
        return "unknown".into();
    }
    text.chars()
        .map(|c| {
            if matches!(c, ' ' | '\t' | '\x0B' | '\x0C' | '\r' | '\n' | ';') {
                '_'
            } else {
                c
            }
        })
        .collect()
}

/// Makes `text` a single `.eng` field (see [`eng_token`]), noting any change.
pub(crate) fn one_token(text: &str, what: &str, motor: &str, losses: &mut Vec<String>) -> String {
    let token = eng_token(text);
    if text.is_empty() {
        losses.push(format!("{motor}: empty {what} written as \"unknown\""));
        return "unknown".into();
    }
    if token != text {
        losses.push(format!("{motor}: {what} \"{text}\" written as \"{token}\""));
    }
    token
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_lose_float_noise_only() {
        assert_eq!(number(0.018 * 1000.0), "18");
        assert_eq!(number(17.999999999999996), "18");
        assert_eq!(number(0.012480000000000002), "0.01248");
        assert_eq!(number(1.51982e-8), "0.0000000151982");
        assert_eq!(number(-0.0), "0");
    }
}
