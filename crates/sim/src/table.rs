//! Numeric tables from text files (drag tables, soundings, flight logs): each line split by
//! thrust-parser's one field splitter (comma, semicolon, tab or spaces, through the `csv`
//! crate), an optional header row (also as a `#` comment, as OpenRocket writes it), columns
//! found by name.

/// Why a data file (drag table, sounding, flight log) cannot be used: the line it is on,
/// when there is one, and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DataError {
    /// The line, from 1.
    pub line: Option<u32>,
    /// What is wrong.
    pub message: String,
}

impl DataError {
    /// A problem on `line` (from 1).
    pub fn at(line: usize, message: impl Into<String>) -> DataError {
        DataError {
            line: Some(u32::try_from(line).unwrap_or(u32::MAX)),
            message: message.into(),
        }
    }
}

impl std::fmt::Display for DataError {
    /// `line N: message`, or the message alone.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(line) => write!(f, "line {line}: {}", self.message),
            None => f.write_str(&self.message),
        }
    }
}

impl std::error::Error for DataError {}

impl From<String> for DataError {
    fn from(message: String) -> DataError {
        DataError {
            line: None,
            message,
        }
    }
}

impl From<&str> for DataError {
    fn from(message: &str) -> DataError {
        DataError::from(message.to_string())
    }
}

/// Largest table read, in rows (a 10 Hz log of a day-long flight is under 10⁶).
const MAX_ROWS: usize = 2_000_000;

/// A table: its header (when the first row is not numbers) and its numeric rows.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names, lower-cased and trimmed; empty when the file has no header.
    pub header: Vec<String>,
    /// (line number from 1, values; NaN where a field is not a number).
    pub rows: Vec<(usize, Vec<f64>)>,
}

fn number(field: &str) -> f64 {
    if field.is_empty() {
        return f64::NAN;
    }
    field.parse::<f64>().unwrap_or(f64::NAN)
}

impl Table {
    /// Reads `text`. A line of names before the first numeric row is the header; `#`
    /// lines are comments unless they hold that header.
    ///
    /// ```
    /// let table = thrust_sim::Table::parse("mach,cd\n0.1,0.5\n0.5,0.55\n")?;
    /// assert_eq!(table.header, ["mach", "cd"]);
    /// assert_eq!(table.rows[1], (3, vec![0.5, 0.55]));
    /// assert_eq!(table.column(&["cd"]), Some(1));
    /// # Ok::<(), thrust_sim::DataError>(())
    /// ```
    pub fn parse(text: &str) -> Result<Table, DataError> {
        let mut header = Vec::new();
        let mut rows = Vec::new();
        for (index, raw) in text.lines().enumerate() {
            let line = raw.trim().trim_start_matches('\u{feff}');
            if line.is_empty() {
                continue;
            }
            let (comment, body) = match line.strip_prefix('#') {
                Some(rest) => (true, rest.trim()),
                None => (false, line),
            };
            let line_number = u32::try_from(index + 1).unwrap_or(u32::MAX);
            let fields: Vec<&str> =
                thrust_parser::line_fields(body, thrust_parser::delimiter_of(body), line_number)
                    .map_err(|e| DataError::at(index + 1, e.kind().to_string()))?
                    .into_iter()
                    .map(|(field, _)| field)
                    .collect();
            let values: Vec<f64> = fields.iter().map(|f| number(f)).collect();
            let numeric = values.iter().any(|v| !v.is_nan());
            if !numeric {
                // Names: the header if it comes before the data (a `#` line only when it
                // names several columns).
                if rows.is_empty() && (!comment || fields.len() > 1) {
                    header = fields.iter().map(|f| f.to_lowercase()).collect();
                }
                continue;
            }
            if comment {
                continue;
            }
            if rows.len() >= MAX_ROWS {
                return Err(DataError::at(
                    index + 1,
                    format!("more than {MAX_ROWS} rows"),
                ));
            }
            rows.push((index + 1, values));
        }
        Ok(Table { header, rows })
    }

    /// The first column whose name contains one of `names` (in the order given), as an
    /// index.
    pub fn column(&self, names: &[&str]) -> Option<usize> {
        names
            .iter()
            .find_map(|name| self.header.iter().position(|h| h.contains(name)))
    }
}

/// `rows.partition_point(pred)` for rows sorted by `key` (what `pred` tests), first trying
/// the index an evenly spaced table would give for `x`: the tables flown against Mach are
/// mostly evenly spaced, and a step asks them many times.
pub(crate) fn partition_point_near<T>(
    rows: &[T],
    key: impl Fn(&T) -> f64,
    x: f64,
    pred: impl Fn(&T) -> bool,
) -> usize {
    if let (Some(first), Some(last)) = (rows.first(), rows.last()) {
        let span = key(last) - key(first);
        if span > 0.0 {
            let guess = (x - key(first)) / span * (rows.len() - 1) as f64;
            if guess.is_finite() && guess >= 0.0 {
                // The cell's upper row, or (x on a row) the next; `as` truncates.
                let below = guess as usize;
                for i in [below + 1, below] {
                    let i = i.min(rows.len());
                    let before = i == 0 || rows.get(i - 1).is_some_and(&pred);
                    let after = rows.get(i).is_none_or(|r| !pred(r));
                    if before && after {
                        return i;
                    }
                }
            }
        }
    }
    rows.partition_point(pred)
}

#[cfg(test)]
mod near_tests {
    use super::partition_point_near;

    #[test]
    fn it_finds_what_partition_point_finds() {
        let even: Vec<f64> = (0..=40).map(|i| f64::from(i) * 0.05).collect();
        let uneven = [0.0, 0.1, 0.1, 0.35, 0.9, 2.0];
        for rows in [&even[..], &uneven[..]] {
            for k in -10..=250 {
                let x = f64::from(k) * 0.01;
                for strict in [true, false] {
                    let pred = |r: &f64| if strict { *r < x } else { *r <= x };
                    assert_eq!(
                        partition_point_near(rows, |r| *r, x, pred),
                        rows.partition_point(pred),
                        "{x} in {rows:?}"
                    );
                }
            }
        }
    }
}
