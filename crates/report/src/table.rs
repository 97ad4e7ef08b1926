//! Motor comparison tables: text, Markdown, CSV and a self-contained HTML page.

use std::fmt::Write as _;

/// One motor's row of a comparison (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct MotorRow {
    /// `Manufacturer Designation`.
    pub label: String,
    /// Designation.
    pub designation: String,
    /// Manufacturer.
    pub manufacturer: String,
    /// Casing diameter, mm.
    pub diameter_mm: f64,
    /// Casing length, mm.
    pub length_mm: f64,
    /// Total impulse, N·s.
    pub total_impulse_ns: f64,
    /// Impulse class letter.
    pub impulse_class: String,
    /// Percent into the class.
    pub class_percent: f64,
    /// Average thrust, N.
    pub average_thrust_n: f64,
    /// Peak thrust, N.
    pub peak_thrust_n: f64,
    /// Burn time (5 % window), s.
    pub burn_time_s: f64,
    /// Specific impulse, s.
    pub isp_s: Option<f64>,
    /// Propellant mass, kg.
    pub propellant_mass_kg: f64,
    /// Loaded mass, kg.
    pub total_mass_kg: f64,
    /// Delays as text (`3, 5` or `P`).
    pub delays: String,
    /// Total impulse over the first motor's.
    pub total_impulse_ratio: f64,
    /// Average thrust over the first motor's.
    pub average_thrust_ratio: f64,
}

const HEADERS: [&str; 15] = [
    "motor",
    "diameter (mm)",
    "length (mm)",
    "impulse (N·s)",
    "class",
    "avg thrust (N)",
    "peak thrust (N)",
    "burn time (s)",
    "Isp (s)",
    "propellant (g)",
    "total (g)",
    "delays (s)",
    "impulse ratio",
    "thrust ratio",
    "manufacturer",
];

fn cells(row: &MotorRow) -> [String; 15] {
    [
        row.designation.clone(),
        format!("{:.1}", row.diameter_mm),
        format!("{:.1}", row.length_mm),
        format!("{:.2}", row.total_impulse_ns),
        format!("{} {:.0}%", row.impulse_class, row.class_percent),
        format!("{:.2}", row.average_thrust_n),
        format!("{:.2}", row.peak_thrust_n),
        format!("{:.3}", row.burn_time_s),
        row.isp_s.map_or("—".into(), |i| format!("{i:.1}")),
        format!("{:.1}", row.propellant_mass_kg * 1000.0),
        format!("{:.1}", row.total_mass_kg * 1000.0),
        if row.delays.is_empty() {
            "—".into()
        } else {
            row.delays.clone()
        },
        format!("{:.3}", row.total_impulse_ratio),
        format!("{:.3}", row.average_thrust_ratio),
        row.manufacturer.clone(),
    ]
}

/// An aligned text table.
///
/// ```
/// # use thrust_report::MotorRow;
/// # let row = MotorRow { label: "Estes C6".into(), designation: "C6".into(), manufacturer: "Estes".into(), diameter_mm: 18.0, length_mm: 70.0, total_impulse_ns: 8.8, impulse_class: "C".into(), class_percent: 76.0, average_thrust_n: 4.8, peak_thrust_n: 14.1, burn_time_s: 1.83, isp_s: Some(83.3), propellant_mass_kg: 0.0108, total_mass_kg: 0.0231, delays: "0, 3, 5, 7".into(), total_impulse_ratio: 1.0, average_thrust_ratio: 1.0 };
/// let text = thrust_report::table_text(&[row]);
/// assert!(text.lines().nth(1).unwrap().starts_with("C6 "));
/// ```
pub fn table_text(rows: &[MotorRow]) -> String {
    let all: Vec<[String; 15]> = rows.iter().map(cells).collect();
    let widths: Vec<usize> = (0..15)
        .map(|c| {
            all.iter()
                .map(|r| r[c].chars().count())
                .chain([HEADERS[c].chars().count()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut text = String::new();
    let line = |values: &[String], text: &mut String| {
        let padded: Vec<String> = values
            .iter()
            .zip(&widths)
            .map(|(v, w)| format!("{v:<w$}"))
            .collect();
        text.push_str(padded.join("  ").trim_end());
        text.push('\n');
    };
    line(&HEADERS.map(String::from), &mut text);
    for row in &all {
        line(row, &mut text);
    }
    text
}

/// A Markdown table.
///
/// ```
/// # use thrust_report::MotorRow;
/// # let row = MotorRow { label: "Estes C6".into(), designation: "C6".into(), manufacturer: "Estes".into(), diameter_mm: 18.0, length_mm: 70.0, total_impulse_ns: 8.8, impulse_class: "C".into(), class_percent: 76.0, average_thrust_n: 4.8, peak_thrust_n: 14.1, burn_time_s: 1.83, isp_s: None, propellant_mass_kg: 0.0108, total_mass_kg: 0.0231, delays: "".into(), total_impulse_ratio: 1.0, average_thrust_ratio: 1.0 };
/// let markdown = thrust_report::table_markdown(&[row]);
/// assert_eq!(markdown.lines().count(), 3);
/// ```
pub fn table_markdown(rows: &[MotorRow]) -> String {
    let escape = |s: &str| s.replace('|', "\\|");
    let mut text = format!("| {} |\n|{}\n", HEADERS.join(" | "), "---|".repeat(15));
    for row in rows {
        let values: Vec<String> = cells(row).iter().map(|c| escape(c)).collect();
        let _ = writeln!(text, "| {} |", values.join(" | "));
    }
    text
}

/// A CSV table with SI column names, one row per motor.
///
/// ```
/// # use thrust_report::MotorRow;
/// # let row = MotorRow { label: "Estes C6".into(), designation: "C6".into(), manufacturer: "Estes".into(), diameter_mm: 18.0, length_mm: 70.0, total_impulse_ns: 8.8, impulse_class: "C".into(), class_percent: 76.0, average_thrust_n: 4.8, peak_thrust_n: 14.1, burn_time_s: 1.83, isp_s: None, propellant_mass_kg: 0.0108, total_mass_kg: 0.0231, delays: "0-3".into(), total_impulse_ratio: 1.0, average_thrust_ratio: 1.0 };
/// let csv = thrust_report::table_csv(&[row])?;
/// assert!(csv.starts_with("designation,manufacturer,diameter_mm"));
/// # Ok::<(), thrust_report::ReportError>(())
/// ```
pub fn table_csv(rows: &[MotorRow]) -> Result<String, crate::ReportError> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    let error = |e: csv::Error| crate::ReportError::Plot(e.to_string());
    writer
        .write_record([
            "designation",
            "manufacturer",
            "diameter_mm",
            "length_mm",
            "total_impulse_ns",
            "impulse_class",
            "class_percent",
            "average_thrust_n",
            "peak_thrust_n",
            "burn_time_s",
            "isp_s",
            "propellant_mass_kg",
            "total_mass_kg",
            "delays_s",
            "total_impulse_ratio",
            "average_thrust_ratio",
        ])
        .map_err(error)?;
    for row in rows {
        writer
            .write_record([
                row.designation.clone(),
                row.manufacturer.clone(),
                row.diameter_mm.to_string(),
                row.length_mm.to_string(),
                row.total_impulse_ns.to_string(),
                row.impulse_class.clone(),
                row.class_percent.to_string(),
                row.average_thrust_n.to_string(),
                row.peak_thrust_n.to_string(),
                row.burn_time_s.to_string(),
                row.isp_s.map(|i| i.to_string()).unwrap_or_default(),
                row.propellant_mass_kg.to_string(),
                row.total_mass_kg.to_string(),
                row.delays.clone(),
                row.total_impulse_ratio.to_string(),
                row.average_thrust_ratio.to_string(),
            ])
            .map_err(error)?;
    }
    let bytes = writer
        .into_inner()
        .map_err(|e| crate::ReportError::Plot(e.to_string()))?;
    Ok(String::from_utf8_lossy(&bytes).into_owned())
}

fn html_escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// A self-contained HTML page: the table and the inline SVG plot, no external assets.
///
/// ```
/// let page = thrust_report::html_page("Motors", &[], "<svg xmlns=\"http://www.w3.org/2000/svg\"></svg>");
/// assert!(page.starts_with("<!DOCTYPE html>") && page.contains("<svg"));
/// ```
pub fn html_page(title: &str, rows: &[MotorRow], svg: &str) -> String {
    let mut page = format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n<title>{0}</title>\n<style>\n\
         body {{ font-family: sans-serif; margin: 2em; }}\n\
         table {{ border-collapse: collapse; margin-bottom: 2em; }}\n\
         th, td {{ border: 1px solid #ccc; padding: 4px 8px; text-align: right; white-space: nowrap; }}\n\
         th {{ background: #f0f0f0; }}\n\
         td:first-child, th:first-child {{ text-align: left; }}\n\
         </style>\n</head>\n<body>\n<h1>{0}</h1>\n<table>\n<thead><tr>",
        html_escape(title)
    );
    for header in HEADERS {
        let _ = write!(page, "<th>{}</th>", html_escape(header));
    }
    page.push_str("</tr></thead>\n<tbody>\n");
    for row in rows {
        page.push_str("<tr>");
        for cell in cells(row) {
            let _ = write!(page, "<td>{}</td>", html_escape(&cell));
        }
        page.push_str("</tr>\n");
    }
    page.push_str("</tbody>\n</table>\n");
    // The SVG's own XML declaration would be invalid inside HTML.
    let inline = svg
        .trim_start()
        .strip_prefix("<?xml")
        .and_then(|rest| rest.split_once("?>"))
        .map_or(svg, |(_, body)| body);
    page.push_str(inline.trim());
    page.push_str("\n</body>\n</html>\n");
    page
}
