//! Turning bytes into text and text into numbered lines.

use crate::error::{Error, ErrorKind, Result, Span, Warning, WarningKind};
use crate::limits::{MAX_FILE_BYTES, MAX_LINE_CHARS};
use std::borrow::Cow;

/// Decodes a file's bytes: strips a UTF-8 byte-order mark, takes UTF-8 as is and falls back
/// to Latin-1 (every byte a character), so no input fails to decode.
pub(crate) fn decode(bytes: &[u8]) -> Result<(Cow<'_, str>, Vec<Warning>)> {
    if bytes.len() > MAX_FILE_BYTES {
        return Err(Error::new(
            ErrorKind::TooLarge {
                what: "bytes",
                limit: MAX_FILE_BYTES,
            },
            None,
        ));
    }
    let mut warnings = Vec::new();
    let body = match bytes.strip_prefix(b"\xEF\xBB\xBF") {
        Some(rest) => {
            warnings.push(Warning::new(
                WarningKind::ByteOrderMark,
                Some(Span::new(1, 1)),
                "a UTF-8 byte-order mark was removed",
            ));
            rest
        }
        None => bytes,
    };
    let text = match std::str::from_utf8(body) {
        Ok(text) => Cow::Borrowed(text),
        Err(error) => {
            let offset = error.valid_up_to();
            let (line, column) = line_column(&body[..offset]);
            warnings.push(Warning::new(
                WarningKind::NotUtf8,
                Some(Span::new(line, column)),
                "the file is not valid UTF-8; it was read as Latin-1",
            ));
            Cow::Owned(body.iter().map(|&b| char::from(b)).collect())
        }
    };
    Ok((text, warnings))
}

fn line_column(prefix: &[u8]) -> (u32, u32) {
    let line = 1 + prefix.iter().filter(|&&b| b == b'\n').count();
    let start = prefix
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let column = 1 + String::from_utf8_lossy(&prefix[start..]).chars().count();
    (to_u32(line), to_u32(column))
}

pub(crate) fn to_u32(value: usize) -> u32 {
    u32::try_from(value).unwrap_or(u32::MAX)
}

/// One line of text with its number (from 1), without its line ending.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Line<'a> {
    pub number: u32,
    pub text: &'a str,
    /// True when the line is ASCII, so byte offsets are columns.
    pub ascii: bool,
}

impl Line<'_> {
    /// The position of the byte `offset` within this line.
    pub fn span_at(&self, offset: usize) -> Span {
        let prefix = self.text.get(..offset).unwrap_or(self.text);
        let column = if self.ascii {
            prefix.len()
        } else {
            prefix.chars().count()
        };
        Span::new(self.number, to_u32(column + 1))
    }

    /// The position of `part`, which must be a sub-slice of this line.
    pub fn span_of(&self, part: &str) -> Span {
        let offset = (part.as_ptr() as usize).saturating_sub(self.text.as_ptr() as usize);
        self.span_at(offset)
    }
}

/// Splits text into lines at LF, CRLF or a lone CR; refuses over-long lines.
pub(crate) fn lines(text: &str) -> impl Iterator<Item = Result<Line<'_>>> {
    let mut rest = text;
    let mut number = 0u32;
    std::iter::from_fn(move || {
        if rest.is_empty() {
            return None;
        }
        number = number.saturating_add(1);
        let bytes = rest.as_bytes();
        let end = memchr::memchr2(b'\n', b'\r', bytes).unwrap_or(bytes.len());
        let line = &rest[..end];
        let after = match bytes.get(end) {
            Some(b'\r') if bytes.get(end + 1) == Some(&b'\n') => end + 2,
            Some(_) => end + 1,
            None => end,
        };
        rest = &rest[after..];
        if line.len() > MAX_LINE_CHARS && line.chars().count() > MAX_LINE_CHARS {
            rest = "";
            return Some(Err(Error::new(
                ErrorKind::TooLarge {
                    what: "characters on one line",
                    limit: MAX_LINE_CHARS,
                },
                Some(Span::new(number, 1)),
            )));
        }
        Some(Ok(Line {
            number,
            text: line,
            ascii: line.is_ascii(),
        }))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splits_every_line_ending() {
        let got: Vec<_> = lines("a\r\nb\rc\nd").map(|l| l.unwrap().text).collect();
        assert_eq!(got, ["a", "b", "c", "d"]);
    }

    #[test]
    fn latin1_fallback_and_bom() {
        let (text, warnings) = decode(b"\xEF\xBB\xBFab\xE9").unwrap();
        assert_eq!(text, "ab\u{e9}");
        assert_eq!(warnings.len(), 2);
        assert_eq!(warnings[1].span, Some(Span::new(1, 3)));
    }

    #[test]
    fn columns_count_characters() {
        let line = Line {
            number: 2,
            text: "é 12",
            ascii: false,
        };
        assert_eq!(line.span_at(3), Span::new(2, 3));
    }
}
