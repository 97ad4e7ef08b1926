//! One table type and its four renderings: aligned text, Markdown, CSV and HTML (with a
//! self-contained page around it). The motor comparison, the library listing and the motor
//! guide all build one.

use std::fmt::Write as _;

/// How a column's cells line up in text and HTML.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Align {
    /// Words.
    Left,
    /// Numbers.
    Right,
}

/// The widest a text table is printed, in characters: a wider one is cut into blocks.
pub const TEXT_WIDTH: usize = 100;

/// Rows of cells under headers.
///
/// ```
/// use thrust_report::{Align, Table};
/// let mut table = Table::new(&["motor", "impulse (N·s)"]).aligned(&[Align::Left, Align::Right]);
/// table.push(vec!["C6".into(), "8.82".into()]);
/// table.push(vec!["A8".into(), "2.3".into()]);
/// assert_eq!(table.text(), "motor  impulse (N·s)\nC6              8.82\nA8               2.3\n");
/// assert_eq!(table.markdown().lines().nth(2), Some("| C6 | 8.82 |"));
/// assert_eq!(table.csv()?, "motor,impulse (N·s)\nC6,8.82\nA8,2.3\n");
/// assert!(table.html().contains("<td class=\"n\">8.82</td>"));
/// # Ok::<(), thrust_report::ReportError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Table {
    /// Column headers.
    pub headers: Vec<String>,
    /// Each column's alignment.
    pub align: Vec<Align>,
    /// The cells, row by row.
    pub rows: Vec<Vec<String>>,
    /// An HTML class for each row (empty: none).
    pub row_classes: Vec<String>,
}

impl Table {
    /// An empty table with these headers, every column left-aligned.
    pub fn new(headers: &[&str]) -> Table {
        Table {
            headers: headers.iter().map(|h| h.to_string()).collect(),
            align: vec![Align::Left; headers.len()],
            rows: Vec::new(),
            row_classes: Vec::new(),
        }
    }

    /// The same table with these alignments.
    pub fn aligned(mut self, align: &[Align]) -> Table {
        self.align = align.to_vec();
        self
    }

    /// Adds a row.
    pub fn push(&mut self, cells: Vec<String>) {
        self.push_with_class(cells, String::new());
    }

    /// Adds a row with an HTML class (`good`, `marginal`...).
    pub fn push_with_class(&mut self, cells: Vec<String>, class: String) {
        self.rows.push(cells);
        self.row_classes.push(class);
    }

    fn align_of(&self, column: usize) -> Align {
        self.align.get(column).copied().unwrap_or(Align::Left)
    }

    /// Columns padded to their widest cell, two spaces apart, lines trimmed; a table wider
    /// than [`TEXT_WIDTH`] columns is cut into blocks of columns that fit, one under the
    /// other, each beginning with the first column (nothing is dropped).
    pub fn text(&self) -> String {
        let widths: Vec<usize> = (0..self.headers.len())
            .map(|c| {
                self.rows
                    .iter()
                    .filter_map(|r| r.get(c))
                    .chain([&self.headers[c]])
                    .map(|cell| cell.chars().count())
                    .max()
                    .unwrap_or(0)
            })
            .collect();
        // Blocks of columns: the first, then as many as fit beside it.
        let mut blocks: Vec<Vec<usize>> = Vec::new();
        let first = widths.first().copied().unwrap_or(0);
        let mut block = vec![0];
        let mut used = first;
        for (c, &width) in widths.iter().enumerate().skip(1) {
            if used + 2 + width > TEXT_WIDTH && block.len() > 1 {
                blocks.push(std::mem::replace(&mut block, vec![0]));
                used = first;
            }
            block.push(c);
            used += 2 + width;
        }
        blocks.push(block);
        let mut text = String::new();
        for (b, columns) in blocks.iter().enumerate() {
            if b > 0 {
                text.push('\n');
            }
            for row in std::iter::once(&self.headers).chain(&self.rows) {
                let padded: Vec<String> = columns
                    .iter()
                    .map(|&c| {
                        let (cell, width) = (row.get(c).map_or("", String::as_str), widths[c]);
                        match self.align_of(c) {
                            Align::Left => format!("{cell:<width$}"),
                            Align::Right => format!("{cell:>width$}"),
                        }
                    })
                    .collect();
                text.push_str(padded.join("  ").trim_end());
                text.push('\n');
            }
        }
        text
    }

    /// A Markdown table (`|` in cells escaped).
    pub fn markdown(&self) -> String {
        let escape = |s: &String| s.replace('|', "\\|");
        let line = |row: &Vec<String>| {
            let cells: Vec<String> = row.iter().map(escape).collect();
            format!("| {} |\n", cells.join(" | "))
        };
        let mut text = line(&self.headers);
        let _ = writeln!(text, "|{}", "---|".repeat(self.headers.len()));
        for row in &self.rows {
            text.push_str(&line(row));
        }
        text
    }

    /// CSV with the headers as the first record.
    pub fn csv(&self) -> Result<String, crate::ReportError> {
        let error = |e: csv::Error| crate::ReportError::Table(e.to_string());
        let mut writer = csv::Writer::from_writer(Vec::new());
        writer.write_record(&self.headers).map_err(error)?;
        for row in &self.rows {
            writer.write_record(row).map_err(error)?;
        }
        let bytes = writer
            .into_inner()
            .map_err(|e| crate::ReportError::Table(e.to_string()))?;
        Ok(String::from_utf8_lossy(&bytes).into_owned())
    }

    /// An HTML `<table>` (right-aligned cells with class `n`, rows with their class).
    pub fn html(&self) -> String {
        let mut html = String::from("<table>\n<thead><tr>");
        for header in &self.headers {
            let _ = write!(html, "<th>{}</th>", html_escape(header));
        }
        html.push_str("</tr></thead>\n<tbody>\n");
        for (i, row) in self.rows.iter().enumerate() {
            match self.row_classes.get(i).filter(|c| !c.is_empty()) {
                Some(class) => {
                    let _ = write!(html, "<tr class=\"{}\">", html_escape(class));
                }
                None => html.push_str("<tr>"),
            }
            for (c, cell) in row.iter().enumerate() {
                let class = match self.align_of(c) {
                    Align::Right => " class=\"n\"",
                    Align::Left => "",
                };
                // File names and paths may break after their separators, so that a long
                // one wraps instead of widening the table past the page.
                let breakable = html_escape(cell)
                    .replace(':', ":<wbr/>")
                    .replace('_', "_<wbr/>")
                    .replace('/', "/<wbr/>");
                let _ = write!(html, "<td{class}>{breakable}</td>");
            }
            html.push_str("</tr>\n");
        }
        html.push_str("</tbody>\n</table>\n");
        html
    }
}

/// `&`, `<`, `>` and `"` escaped for HTML text and attributes.
pub fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A self-contained HTML page (no scripts, nothing fetched): the title, then `body` (tables
/// from [`Table::html`], an inline SVG — its XML declaration dropped — and paragraphs).
///
/// ```
/// let page = thrust_report::html_page("Motors", "<?xml version=\"1.0\"?><svg xmlns=\"http://www.w3.org/2000/svg\"></svg>");
/// assert!(page.starts_with("<!DOCTYPE html>") && page.contains("<svg") && !page.contains("<?xml"));
/// ```
pub fn html_page(title: &str, body: &str) -> String {
    let mut page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>{0}</title>\n<style>\n\
         body {{ font-family: sans-serif; margin: 2em; }}\n\
         .scroll {{ overflow-x: auto; max-width: 100%; }}\n\
         svg {{ max-width: 100%; height: auto; display: block; }}\n\
         table {{ border-collapse: collapse; margin-bottom: 2em; }}\n\
         th, td {{ border: 1px solid #ccc; padding: 4px 8px; text-align: left; }}\n\
         td.n {{ white-space: nowrap; }}\n\
         tr.danger {{ background: #fbecec; }}\n\
         tr.warning {{ background: #fff8e6; }}\n\
         tr.note {{ background: #eef4fb; }}\n\
         th {{ background: #f0f0f0; }}\n\
         td.n {{ text-align: right; }}\n\
         tr.good {{ background: #eef8ee; }}\n\
         tr.marginal {{ background: #fff8e6; }}\n\
         tr.unsuitable {{ background: #fbecec; }}\n\
         </style>\n</head>\n<body>\n<h1>{0}</h1>\n",
        html_escape(title)
    );
    let mut rest = body;
    while let Some(start) = rest.find("<?xml") {
        page.push_str(&rest[..start]);
        rest = rest[start..]
            .split_once("?>")
            .map_or("", |(_, after)| after);
    }
    page.push_str(rest.trim());
    page.push_str("\n</body>\n</html>\n");
    page
}
