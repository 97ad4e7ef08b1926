//! Fields of delimited text, the one splitter behind every numeric table the project reads
//! (CSV thrust curves, drag tables, soundings, flight logs): comma, semicolon or tab
//! separated through the `csv` crate (quotes allowed), else runs of whitespace.

use crate::error::{Error, ErrorKind, Result, Span};
use crate::number::split_fields;
use crate::text::to_u32;

/// The separator a line uses: `,`, `;` or tab, the first of them it holds; `None` for runs
/// of whitespace.
///
/// ```
/// use thrust_parser::delimiter_of;
/// assert_eq!(delimiter_of("0.1;5,5"), Some(b','));
/// assert_eq!(delimiter_of("0.1\t5"), Some(b'\t'));
/// assert_eq!(delimiter_of("0.1 5"), None);
/// ```
pub fn delimiter_of(line: &str) -> Option<u8> {
    [b',', b';', b'\t']
        .into_iter()
        .find(|d| line.as_bytes().contains(d))
}

/// The fields of `line_text` (line `number`, from 1), trimmed and unquoted, each with its
/// position; empty fields at the end of the line are dropped.
///
/// ```
/// use thrust_parser::{Span, line_fields};
/// let fields = line_fields("0.5, \"12\",", Some(b','), 3)?;
/// assert_eq!(fields, [("0.5", Span::new(3, 1)), ("12", Span::new(3, 6))]);
/// assert_eq!(line_fields("  1  2", None, 1)?[1], ("2", Span::new(1, 6)));
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn line_fields(
    line_text: &str,
    delimiter: Option<u8>,
    number: u32,
) -> Result<Vec<(&str, Span)>> {
    let mut fields = Vec::new();
    match delimiter {
        Some(delimiter) => {
            let mut reader = csv::ReaderBuilder::new()
                .has_headers(false)
                .flexible(true)
                .delimiter(delimiter)
                .from_reader(line_text.as_bytes());
            let mut record = csv::StringRecord::new();
            let read = reader.read_record(&mut record).map_err(|e| {
                Error::new(
                    ErrorKind::Csv {
                        message: e.to_string(),
                    },
                    Some(Span::new(number, 1)),
                )
            })?;
            if read {
                let mut offset = 0;
                for raw in line_text.split(char::from(delimiter)) {
                    let value = raw.trim().trim_matches('"').trim();
                    let start = offset + (raw.len() - raw.trim_start().len());
                    offset += raw.len() + 1;
                    let column =
                        to_u32(line_text[..start.min(line_text.len())].chars().count() + 1);
                    fields.push((value, Span::new(number, column)));
                }
                fields.truncate(record.len().max(1));
            }
        }
        None => {
            let split = split_fields(line_text);
            for token in split.stored() {
                let start = token.as_ptr() as usize - line_text.as_ptr() as usize;
                let column = to_u32(line_text[..start].chars().count() + 1);
                fields.push((*token, Span::new(number, column)));
            }
        }
    }
    while fields.last().is_some_and(|(v, _)| v.is_empty()) {
        fields.pop();
    }
    while fields
        .last()
        .is_some_and(|(v, _): &(&str, Span)| v.is_empty())
    {
        fields.pop();
    }
    Ok(fields)
}
