//! Number and field tokens shared by the text formats.

use crate::error::{Error, ErrorKind, Result, Span};
use nom::Parser;
use nom::bytes::complete::take_till1;
use nom::character::complete::space0;
use nom::combinator::all_consuming;
use nom::number::complete::recognize_float;

/// Parses a whole token as a decimal number (`12`, `.5`, `5.`, `+1`, `1.5e-3`); refuses
/// `NaN`, `inf`, suffixes and anything left over.
pub(crate) fn parse_number(token: &str) -> Option<f64> {
    let recognized: nom::IResult<&str, &str> = all_consuming(recognize_float).parse(token);
    recognized
        .ok()
        .and_then(|(_, text)| text.parse::<f64>().ok())
}

/// Parses `token` as a finite number for `field`, with an error at `span` otherwise.
pub(crate) fn number_field(token: &str, field: &'static str, span: Span) -> Result<f64> {
    match parse_number(token) {
        Some(value) if value.is_finite() => Ok(value),
        Some(value) => Err(Error::at(
            ErrorKind::OutOfRange {
                field,
                value,
                reason: "the number is too large".into(),
            },
            span,
        )),
        None => Err(Error::at(
            ErrorKind::InvalidNumber {
                field,
                found: token.into(),
            },
            span,
        )),
    }
}

/// Up to [`Fields::CAPACITY`] whitespace-separated fields of a line, without allocating.
pub(crate) struct Fields<'a> {
    items: [&'a str; Fields::CAPACITY],
    /// How many fields the line has (may exceed the stored ones).
    pub count: usize,
    /// A `;` comment after the fields, if any (text after the `;`).
    pub comment: Option<&'a str>,
}

impl<'a> Fields<'a> {
    pub const CAPACITY: usize = 16;

    /// The stored fields.
    pub fn stored(&self) -> &[&'a str] {
        &self.items[..self.count.min(Self::CAPACITY)]
    }
}

fn is_separator(byte: u8) -> bool {
    matches!(byte, b' ' | b'\t' | b'\x0B' | b'\x0C')
}

fn field(input: &[u8]) -> nom::IResult<&[u8], &[u8]> {
    take_till1(|b: u8| is_separator(b) || b == b';').parse(input)
}

fn separators(input: &[u8]) -> nom::IResult<&[u8], &[u8]> {
    nom::bytes::complete::take_while(is_separator).parse(input)
}

/// Splits a line into whitespace-separated fields and an optional trailing `;` comment.
/// The scan runs over bytes (every separator is ASCII), and fields are cut from `line`.
pub(crate) fn split_fields(line: &str) -> Fields<'_> {
    let mut fields = Fields {
        items: [""; Fields::CAPACITY],
        count: 0,
        comment: None,
    };
    let bytes = line.as_bytes();
    let offset = |rest: &[u8]| bytes.len() - rest.len();
    let mut rest = bytes;
    while let Ok((after_space, _)) = separators(rest) {
        rest = after_space;
        if rest.first() == Some(&b';') {
            fields.comment = line.get(offset(rest) + 1..);
            break;
        }
        match field(rest) {
            Ok((after, _)) => {
                if fields.count < Fields::CAPACITY {
                    fields.items[fields.count] =
                        line.get(offset(rest)..offset(after)).unwrap_or("");
                }
                fields.count += 1;
                rest = after;
            }
            Err(_) => break,
        }
    }
    fields
}

/// True when the line is empty or only spaces and tabs.
pub(crate) fn is_blank(line: &str) -> bool {
    let spaces: nom::IResult<&str, &str> = all_consuming(space0).parse(line);
    spaces.is_ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_every_real_style() {
        for (text, value) in [
            ("12", 12.0),
            (".0377", 0.0377),
            ("38.", 38.0),
            ("5.0E-4", 5.0e-4),
            ("+2", 2.0),
        ] {
            assert_eq!(parse_number(text), Some(value), "{text}");
        }
        for text in ["NaN", "inf", "1.0f", "1,5", "", "1e", "--1", "0x10"] {
            assert_eq!(parse_number(text), None, "{text}");
        }
    }

    #[test]
    fn fast_path_agrees_with_nom() {
        let recognize = |t: &str| -> Option<f64> {
            let r: nom::IResult<&str, &str> = all_consuming(recognize_float).parse(t);
            r.ok().and_then(|(_, text)| text.parse::<f64>().ok())
        };
        for text in [
            "1", "-1", "+.5", "5.", ".", "e5", "1e5", "1e+5", "1.5E-3", "--1", "1-2", "1e", "+", "",
        ] {
            assert_eq!(parse_number(text), recognize(text), "{text}");
        }
    }

    #[test]
    fn fields_and_inline_comment() {
        let fields = split_fields("  4.0\t0; note");
        assert_eq!(fields.stored(), ["4.0", "0"]);
        assert_eq!(fields.comment, Some(" note"));
        assert!(is_blank(" \t"));
        assert!(!is_blank(" x"));
    }

    #[test]
    fn overflow_is_out_of_range() {
        let error = number_field("1e400", "thrust", Span::new(1, 1)).unwrap_err();
        assert!(matches!(error.kind(), ErrorKind::OutOfRange { .. }));
    }
}
