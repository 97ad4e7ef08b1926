//! What a person reads, from the data the libraries return: the [`FlightReport`] (the
//! `thrust sim --format json` contract as a type, with its text, CSV and plots), motor
//! summaries and comparisons ([`Summary`]), the motor guide and Monte Carlo reports, the
//! sampled curve ([`CurveReport`]), one [`Table`] type with text, Markdown, CSV and HTML
//! renderers, and SVG plots (with `plotters`).
//!
//! Brief overview: [`plot_curves`] draws one or more [`Series`] (lines, or data points as
//! markers) on axes with units and a legend, and returns self-contained SVG text.
//!
//! ```
//! use thrust_report::{Series, SeriesStyle, plot_curves};
//! let data = Series { label: "data".into(), points: vec![(0.0, 0.0), (0.5, 10.0), (1.0, 0.0)], style: SeriesStyle::Markers };
//! let svg = plot_curves("Test", "time (s)", "thrust (N)", &[data], &[], None)?;
//! assert!(svg.starts_with("<svg") && svg.contains("thrust (N)"));
//! # Ok::<(), thrust_report::ReportError>(())
//! ```
#![deny(missing_docs)]
#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use plotters::prelude::*;

mod aero;
mod curve;
mod diagnostics;
mod flight;
mod guide;
mod html;
mod json;
mod monte_carlo;
mod motors;
mod ork;
mod table;

pub use aero::{aero_csv, aero_text, chute_json, chute_text, profile_svg};
pub use curve::{CurveReport, CurveSample, MAX_IMPULSE_ERROR_PERCENT};
pub use diagnostics::{
    diagnostic_json, diagnostic_line, rocket_file_error_text, serialize_diagnostics,
};
pub use flight::{
    ComparisonReport, FlightReport, GuidanceInput, Inputs, MotorInput, PropulsionInput,
    SampleColumns, StageInput, Stats,
};
pub use flight::{HOBBY_MAX_APOGEE_M, HOBBY_MAX_MASS_KG, PASCALS_PER_PSI};
pub use guide::{guide_html, guide_table, guide_text, guide_values};
pub use html::flight_html;
pub use json::motor_json;
pub use monte_carlo::{
    MonteCarloReport, landing_geojson, landing_kml, monte_carlo_json, monte_carlo_plot,
    monte_carlo_report, monte_carlo_text,
};
pub use motors::{
    MAX_BURN_WINDOWS, MotorFilter, Summary, Units, comparison_html, comparison_json,
    comparison_plot, comparison_table, comparison_values,
};
pub use ork::{Beside, OpenRocketComparison, ork_json, ork_text};

pub use table::{Align, TEXT_WIDTH, Table, html_escape, html_page};

/// Why a report could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReportError {
    /// The plotting library failed.
    #[error("cannot draw the plot: {0}")]
    Plot(String),
    /// A table that cannot be written.
    #[error("cannot write the table: {0}")]
    Table(String),
    /// A motor that cannot be modelled.
    #[error("{0}")]
    Model(String),
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A line through the points.
    Line,
    /// A marker at each point.
    Markers,
}

/// One labelled set of (x, y) points.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// The points, in x order for lines.
    pub points: Vec<(f64, f64)>,
    /// Line or markers.
    pub style: SeriesStyle,
}

/// A shaded span of x (a burn window), with its label.
#[derive(Debug, Clone, PartialEq)]
pub struct Span {
    /// Legend text.
    pub label: String,
    /// Start and end of the span, in x units.
    pub from: f64,
    /// End of the span.
    pub to: f64,
}

fn plot_error(error: impl std::fmt::Display) -> ReportError {
    ReportError::Plot(error.to_string())
}

/// Draws `series` on one chart with axis labels, each span of `spans` (a burn window) as a
/// bar along the top in the colour of the series of the same index, an optional `note`
/// under the chart, and the legend beside it (in as many columns as it needs, so it always
/// fits). Series take 12 distinct colours, then the same colours dashed. The SVG is 500 px
/// high (524 with a note), 900 px plus the legend wide, and needs nothing outside itself.
///
/// ```
/// use thrust_report::{Series, SeriesStyle, Span, plot_curves};
/// let line = |i: usize| Series { label: format!("motor {i}"), points: vec![(0.0, 0.0), (1.0, i as f64)], style: SeriesStyle::Line };
/// let many: Vec<Series> = (1..=14).map(line).collect();
/// let svg = plot_curves("Curves", "time (s)", "thrust (N)", &many, &[], Some("no windows"))?;
/// assert!(svg.contains(">\nmotor 14\n<") && svg.contains(">\nno windows\n<"));
/// // Twelve colours, then the same colours dashed.
/// use thrust_report::{series_colour, series_dash};
/// let colours: std::collections::HashSet<_> = (0..12).map(series_colour).collect();
/// assert_eq!(colours.len(), 12);
/// assert_eq!((series_dash(11), series_colour(12)), (None, series_colour(0)));
/// assert!(series_dash(12).is_some() && series_dash(24) != series_dash(12));
/// # Ok::<(), thrust_report::ReportError>(())
/// ```
pub fn plot_curves(
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    spans: &[Span],
    note: Option<&str>,
) -> Result<String, ReportError> {
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    let x_max = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| finite(p.0)))
        .fold(0.0, f64::max);
    let y_max = series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| finite(p.1)))
        .fold(0.0, f64::max);
    let x_max = if x_max > 0.0 { x_max * 1.05 } else { 1.0 };
    let bar_share = 0.025;
    let y_max = if y_max > 0.0 {
        y_max * (1.08 + bar_share * spans.len() as f64)
    } else {
        1.0
    };
    const HEIGHT: u32 = 500;
    const CHART_WIDTH: u32 = 900;
    const LEGEND_ROW_PX: u32 = 16;
    const LEGEND_FONT_PX: u32 = 12;
    let rows_per_column = ((HEIGHT - 70) / LEGEND_ROW_PX).max(1) as usize;
    let columns = series.len().div_ceil(rows_per_column).max(1);
    let longest = series
        .iter()
        .map(|s| s.label.chars().count())
        .max()
        .unwrap_or(0);
    let column_width = (0.6 * LEGEND_FONT_PX as f64 * longest as f64) as u32 + 40;
    let width = CHART_WIDTH + column_width * columns as u32 + 10;
    let note_height = if note.is_some() { 24 } else { 0 };
    let mut svg = String::new();
    {
        let canvas =
            SVGBackend::with_string(&mut svg, (width, HEIGHT + note_height)).into_drawing_area();
        canvas.fill(&WHITE).map_err(plot_error)?;
        let (root, note_area) = canvas.split_vertically(HEIGHT);
        let (chart_area, legend_area) = root.split_horizontally(CHART_WIDTH);
        let mut chart = ChartBuilder::on(&chart_area)
            .caption(title, ("sans-serif", 22))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..x_max, 0.0..y_max)
            .map_err(plot_error)?;
        let x_ticks = move |v: &f64| tick_text(*v, x_max);
        let y_ticks = move |v: &f64| tick_text(*v, y_max);
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .x_label_formatter(&x_ticks)
            .y_label_formatter(&y_ticks)
            .draw()
            .map_err(plot_error)?;
        if let Some(note) = note {
            note_area
                .draw(&Text::new(
                    note.to_string(),
                    (85, 2),
                    ("sans-serif", LEGEND_FONT_PX)
                        .into_font()
                        .color(&BLACK.mix(0.7)),
                ))
                .map_err(plot_error)?;
        }
        // A span is a bar along the top in its series' colour: shading the whole height
        // would hide the curves where windows overlap.
        for (index, span) in spans.iter().enumerate() {
            let colour = series_colour(index).mix(0.75);
            let top = y_max * (0.99 - bar_share * index as f64);
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(span.from, top - 0.6 * bar_share * y_max), (span.to, top)],
                    colour.filled(),
                )))
                .map_err(plot_error)?;
        }
        for (index, one) in series.iter().enumerate() {
            let colour = series_colour(index);
            let points: Vec<(f64, f64)> = one
                .points
                .iter()
                .map(|&(x, y)| (finite(x), finite(y)))
                .collect();
            match (one.style, series_dash(index)) {
                (SeriesStyle::Line, None) => {
                    chart
                        .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                        .map_err(plot_error)?;
                }
                (SeriesStyle::Line, Some((dash, gap))) => {
                    chart
                        .draw_series(DashedLineSeries::new(
                            points,
                            dash,
                            gap,
                            colour.stroke_width(2),
                        ))
                        .map_err(plot_error)?;
                }
                (SeriesStyle::Markers, _) => {
                    chart
                        .draw_series(
                            points
                                .into_iter()
                                .map(|p| Circle::new(p, 3, colour.filled())),
                        )
                        .map_err(plot_error)?;
                }
            }
        }
        for (index, one) in series.iter().enumerate() {
            let (column, row) = (index / rows_per_column, index % rows_per_column);
            let x = 5 + (column as u32 * column_width) as i32;
            let y = 60 + (row as u32 * LEGEND_ROW_PX) as i32;
            let colour = series_colour(index);
            let swatch: ShapeStyle = colour.stroke_width(2);
            match (one.style, series_dash(index)) {
                (SeriesStyle::Markers, _) => legend_area
                    .draw(&Circle::new((x + 12, y), 3, colour.filled()))
                    .map_err(plot_error)?,
                (SeriesStyle::Line, None) => legend_area
                    .draw(&PathElement::new(vec![(x, y), (x + 24, y)], swatch))
                    .map_err(plot_error)?,
                (SeriesStyle::Line, Some(_)) => {
                    for k in 0..3 {
                        legend_area
                            .draw(&PathElement::new(
                                vec![(x + 9 * k, y), (x + 9 * k + 5, y)],
                                swatch,
                            ))
                            .map_err(plot_error)?;
                    }
                }
            }
            legend_area
                .draw(&Text::new(
                    one.label.clone(),
                    (x + 30, y - 6),
                    ("sans-serif", LEGEND_FONT_PX),
                ))
                .map_err(plot_error)?;
        }
        canvas.present().map_err(plot_error)?;
    }
    Ok(svg)
}

/// Twelve colours told apart at a glance (Tableau's ten, black and maroon).
const PALETTE: [RGBColor; 12] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
    RGBColor(0, 0, 0),
    RGBColor(128, 0, 64),
];

/// The colour of series `index`: the palette's, round again after twelve.
pub fn series_colour(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

/// The dash (length, gap in px) of series `index`: none for the first twelve, then a
/// different dash for each round of the palette.
pub fn series_dash(index: usize) -> Option<(u32, u32)> {
    match index / PALETTE.len() {
        0 => None,
        round => Some((4 + 4 * (round as u32 % 3), 4)),
    }
}

/// One panel of a stacked plot: a y-axis label and its series.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Y-axis label with its unit.
    pub y_label: String,
    /// The series drawn in it.
    pub series: Vec<Series>,
}

/// Panels stacked over one time axis, with vertical event markers labelled in a strip above
/// the panels (in the marker's colour, staggered into rows so that no two labels overlap and
/// none leaves the canvas); 900 px wide, 260 px a panel (200 px from five panels on).
///
/// ```
/// use thrust_report::{Panel, Series, SeriesStyle, plot_panels};
/// let line = |label: &str| Series { label: label.into(), points: vec![(0.0, 0.0), (1.0, 2.0)], style: SeriesStyle::Line };
/// let panels = [Panel { y_label: "altitude (m)".into(), series: vec![line("altitude")] },
///               Panel { y_label: "speed (m/s)".into(), series: vec![line("speed")] }];
/// let svg = plot_panels("Flight", "time (s)", &panels, &[(0.5, "burnout".into())])?;
/// assert!(svg.contains("burnout") && svg.contains("speed (m/s)"));
/// # Ok::<(), thrust_report::ReportError>(())
/// ```
pub fn plot_panels(
    title: &str,
    x_label: &str,
    panels: &[Panel],
    markers: &[(f64, String)],
) -> Result<String, ReportError> {
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    let x_max = panels
        .iter()
        .flat_map(|p| {
            p.series
                .iter()
                .flat_map(|s| s.points.iter().map(|q| finite(q.0)))
        })
        .fold(0.0, f64::max);
    let x_max = if x_max > 0.0 { x_max * 1.02 } else { 1.0 };
    let panel_height: u32 = if panels.len() >= 5 { 200 } else { 260 };
    let count = u32::try_from(panels.len().max(1)).unwrap_or(1);
    let placed = place_labels(markers, x_max);
    let rows = placed.iter().map(|l| l.row + 1).max().unwrap_or(0);
    let strip_height = if rows == 0 {
        0
    } else {
        MARKER_ROW_PX * rows + 6
    };
    let height = TITLE_PX + strip_height + panel_height * count;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (PANEL_WIDTH_PX, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let (top, body) = root.split_vertically(TITLE_PX + strip_height);
        top.draw(&Text::new(
            title.to_string(),
            (PANEL_WIDTH_PX as i32 / 2, 8),
            ("sans-serif", 22).into_font().into_text_style(&top).pos(
                plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Top,
                ),
            ),
        ))
        .map_err(plot_error)?;
        for label in &placed {
            let colour = series_colour(label.index + 3);
            let y = (TITLE_PX + MARKER_ROW_PX * label.row + 2) as i32;
            top.draw(&Text::new(
                label.text.clone(),
                (label.x_px, y),
                ("sans-serif", MARKER_FONT_PX).into_font().color(&colour),
            ))
            .map_err(plot_error)?;
        }
        let areas = body.split_evenly((panels.len().max(1), 1));
        for (index, (panel, area)) in panels.iter().zip(areas.iter()).enumerate() {
            let values = panel
                .series
                .iter()
                .flat_map(|s| s.points.iter().map(|q| finite(q.1)));
            // The data's own range (a specific energy near −60 MJ/kg should not be squeezed
            // against zero).
            let (low, high) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            });
            let (low, high) = if low <= high { (low, high) } else { (0.0, 1.0) };
            // A flat series gets a range around its value that ticks can tell apart.
            let pad = ((high - low) * 0.08).max(1e-6 * high.abs().max(low.abs()).max(1.0));
            let last = index + 1 == panels.len();
            let mut chart = ChartBuilder::on(area)
                .margin(PANEL_MARGIN_PX)
                .x_label_area_size(if last { 40 } else { 20 })
                .y_label_area_size(Y_LABEL_AREA_PX)
                .build_cartesian_2d(0.0..x_max, (low - pad)..(high + pad))
                .map_err(plot_error)?;
            let (x_span, y_span) = (x_max, high - low + 2.0 * pad);
            let x_ticks = move |v: &f64| tick_text(*v, x_span);
            let y_ticks = move |v: &f64| tick_text(*v, y_span);
            let mut mesh = chart.configure_mesh();
            mesh.y_desc(panel.y_label.as_str())
                .x_label_formatter(&x_ticks)
                .y_label_formatter(&y_ticks)
                .y_labels(6);
            if last {
                mesh.x_desc(x_label);
            }
            mesh.draw().map_err(plot_error)?;
            for (k, (time, _)) in markers.iter().enumerate() {
                let colour = series_colour(k + 3);
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(*time, low - pad), (*time, high + pad)],
                        colour.mix(0.6).stroke_width(1),
                    )))
                    .map_err(plot_error)?;
            }
            for (k, one) in panel.series.iter().enumerate() {
                let colour = series_colour(k);
                let points = one.points.iter().map(|&(x, y)| (finite(x), finite(y)));
                chart
                    .draw_series(LineSeries::new(points, colour.stroke_width(2)))
                    .map_err(plot_error)?
                    .label(one.label.clone())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                    });
            }
            if panel.series.len() > 1 {
                chart
                    .configure_series_labels()
                    .position(SeriesLabelPosition::UpperRight)
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .draw()
                    .map_err(plot_error)?;
            }
        }
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

const PANEL_WIDTH_PX: u32 = 900;
const PANEL_MARGIN_PX: u32 = 10;
const Y_LABEL_AREA_PX: u32 = 70;
const TITLE_PX: u32 = 40;
const MARKER_FONT_PX: u32 = 12;
const MARKER_ROW_PX: u32 = 17;

/// An event label's place in the strip above the panels.
struct PlacedLabel {
    /// The marker's index (its colour).
    index: usize,
    text: String,
    /// The label's left edge, px.
    x_px: i32,
    /// Its row, from 0 at the top.
    row: u32,
}

/// The labels of `markers` (time, text) over an axis from 0 to `x_max`: each starts at its
/// marker's x (pulled left where it would leave the canvas) in the first row where it
/// overlaps no other label, widths taken as 0.6 × the font size a character.
fn place_labels(markers: &[(f64, String)], x_max: f64) -> Vec<PlacedLabel> {
    let left = (PANEL_MARGIN_PX + Y_LABEL_AREA_PX) as f64;
    let right = (PANEL_WIDTH_PX - PANEL_MARGIN_PX) as f64;
    let mut order: Vec<usize> = (0..markers.len()).collect();
    order.sort_by(|&a, &b| markers[a].0.total_cmp(&markers[b].0));
    let mut rows: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut placed = Vec::with_capacity(markers.len());
    for index in order {
        let (time, text) = &markers[index];
        let width = 0.6 * MARKER_FONT_PX as f64 * text.chars().count() as f64;
        let x = left + (time / x_max).clamp(0.0, 1.0) * (right - left);
        let x0 = x.min(PANEL_WIDTH_PX as f64 - 4.0 - width).max(2.0);
        let span = (x0 - 3.0, x0 + width + 3.0);
        let row = rows
            .iter()
            .position(|taken| taken.iter().all(|&(a, b)| span.1 <= a || span.0 >= b))
            .unwrap_or(rows.len());
        if row == rows.len() {
            rows.push(Vec::new());
        }
        rows[row].push(span);
        placed.push(PlacedLabel {
            index,
            text: text.clone(),
            x_px: x0.round() as i32,
            row: row as u32,
        });
    }
    placed
}

/// `value` with `decimals` decimals, a value that rounds to zero written without a sign
/// (`0.0`, never `-0.0`).
///
/// ```
/// assert_eq!(thrust_report::fixed(-1e-14, 1), "0.0");
/// assert_eq!(thrust_report::fixed(-0.06, 1), "-0.1");
/// assert_eq!(thrust_report::fixed(352.46, 1), "352.5");
/// ```
pub fn fixed(value: f64, decimals: usize) -> String {
    let text = format!("{value:.decimals$}");
    if text.starts_with('-') && text[1..].chars().all(|c| c == '0' || c == '.') {
        text[1..].to_string()
    } else {
        text
    }
}

/// A tick's value with the fewest decimals that still give it within a millionth of the
/// axis' span (so `0.25` and `0.5`, never `0.30000000000000004` or two ticks reading
/// alike), and `0` rather than `-0`.
///
/// ```
/// # use thrust_report::tick_text;
/// assert_eq!(tick_text(0.30000000000000004, 1.0), "0.3");
/// assert_eq!(tick_text(0.25, 1.0), "0.25");
/// assert_eq!(tick_text(-0.00000001, 1.0), "0");
/// assert_eq!(tick_text(1500.0, 2000.0), "1500");
/// ```
pub fn tick_text(value: f64, span: f64) -> String {
    let tolerance = (span.abs() * 1e-6).max(f64::MIN_POSITIVE);
    let decimals = (0..=9)
        .find(|&d| {
            let scale = 10f64.powi(d);
            ((value * scale).round() / scale - value).abs() <= tolerance
        })
        .unwrap_or(9);
    fixed(value, decimals as usize)
}

/// A labelled sample for a histogram.
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    /// X-axis label with its unit.
    pub label: String,
    /// The values.
    pub values: Vec<f64>,
}

/// What the landing map of a Monte Carlo plot shows, east and north of the pad in metres.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LandingMap {
    /// The landing points.
    pub points_m: Vec<(f64, f64)>,
    /// Ellipses as (legend label, closed outline).
    pub ellipses: Vec<(String, Vec<(f64, f64)>)>,
    /// The nominal rocket's landing.
    pub nominal_m: Option<(f64, f64)>,
    /// The mean landing.
    pub mean_m: Option<(f64, f64)>,
    /// The surface wind, toward (east, north), m/s.
    pub wind_mps: (f64, f64),
    /// A keep-out radius about the pad, m.
    pub radius_m: Option<f64>,
}

/// Histograms of Monte Carlo results in a grid, and the landing map beneath them: east to
/// the right and north up at equal scales, the pad, the landings, the ellipses, the nominal
/// and mean landings, a keep-out circle and an arrow the way the wind blows.
///
/// ```
/// use thrust_report::{Histogram, LandingMap, plot_dispersion};
/// let h = Histogram { label: "apogee (m)".into(), values: vec![70.0, 71.0, 71.5, 73.0] };
/// let map = LandingMap { points_m: vec![(1.0, 2.0), (-3.0, 0.5)], wind_mps: (3.0, 0.0),
///     ..LandingMap::default() };
/// let svg = plot_dispersion("Monte Carlo", &[h], &map)?;
/// assert!(svg.contains("apogee (m)") && svg.contains("north of the pad (m)"));
/// # Ok::<(), thrust_report::ReportError>(())
/// ```
pub fn plot_dispersion(
    title: &str,
    histograms: &[Histogram],
    map: &LandingMap,
) -> Result<String, ReportError> {
    let columns = 2usize;
    let rows = histograms.len().div_ceil(columns).max(1);
    let map_height = 620u32;
    let height = 60 + 300 * u32::try_from(rows).unwrap_or(1) + map_height;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, height)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_error)?;
        let root = root.titled(title, ("sans-serif", 22)).map_err(plot_error)?;
        let (top, bottom) = root.split_vertically(300 * u32::try_from(rows).unwrap_or(1));
        let cells = top.split_evenly((rows, columns));
        for (histogram, area) in histograms.iter().zip(cells.iter()) {
            draw_histogram(histogram, area)?;
        }
        draw_landing_map(map, &bottom)?;
        root.present().map_err(plot_error)?;
    }
    Ok(svg)
}

fn draw_histogram<DB: DrawingBackend>(
    histogram: &Histogram,
    area: &DrawingArea<DB, plotters::coord::Shift>,
) -> Result<(), ReportError> {
    let finite: Vec<f64> = histogram
        .values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .collect();
    let low = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let high = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let (low, high) = if low < high {
        (low, high)
    } else if low.is_finite() {
        (low - 0.5, low + 0.5)
    } else {
        (0.0, 1.0)
    };
    let bins = 30usize;
    let width = (high - low) / bins as f64;
    let mut counts = vec![0u32; bins];
    for v in &finite {
        let bin = (((v - low) / width) as usize).min(bins - 1);
        counts[bin] += 1;
    }
    let top_count = counts.iter().copied().max().unwrap_or(1).max(1);
    let mut chart = ChartBuilder::on(area)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(low..high, 0u32..(top_count + top_count / 10 + 1))
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc(histogram.label.as_str())
        .y_desc("samples")
        .x_labels(6)
        .draw()
        .map_err(plot_error)?;
    chart
        .draw_series(counts.iter().enumerate().map(|(i, &count)| {
            let x0 = low + i as f64 * width;
            Rectangle::new(
                [(x0, 0), (x0 + width, count)],
                series_colour(0).mix(0.7).filled(),
            )
        }))
        .map_err(plot_error)?;
    Ok(())
}

fn draw_landing_map<DB: DrawingBackend>(
    map: &LandingMap,
    area: &DrawingArea<DB, plotters::coord::Shift>,
) -> Result<(), ReportError> {
    let finite = |p: &(f64, f64)| p.0.is_finite() && p.1.is_finite();
    // Everything drawn, the pad included, inside a square of equal scales.
    let mut extent: Vec<(f64, f64)> = vec![(0.0, 0.0)];
    extent.extend(map.points_m.iter().copied().filter(finite));
    extent.extend(
        map.ellipses
            .iter()
            .flat_map(|e| e.1.iter().copied())
            .filter(finite),
    );
    extent.extend(
        map.nominal_m
            .iter()
            .chain(map.mean_m.iter())
            .copied()
            .filter(finite),
    );
    if let Some(r) = map.radius_m.filter(|r| r.is_finite()) {
        extent.extend([(r, r), (-r, -r)]);
    }
    let (min_e, max_e, min_n, max_n) = extent.iter().fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), p| (a.min(p.0), b.max(p.0), c.min(p.1), d.max(p.1)),
    );
    let half = (0.5 * (max_e - min_e).max(max_n - min_n)).max(1.0) * 1.12;
    let (mid_e, mid_n) = (0.5 * (min_e + max_e), 0.5 * (min_n + max_n));
    let (east_range, north_range) = (mid_e - half..mid_e + half, mid_n - half..mid_n + half);
    let (left, right) = area.split_horizontally(130);
    let _ = left;
    // 640 wide less the 60 of labels and 20 of margins: 560 square with the 620 high area.
    let (square, _) = right.split_horizontally(640);
    let mut chart = ChartBuilder::on(&square)
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(east_range, north_range)
        .map_err(plot_error)?;
    chart
        .configure_mesh()
        .x_desc("east of the pad (m)")
        .y_desc("north of the pad (m)")
        .draw()
        .map_err(plot_error)?;
    chart
        .draw_series(
            map.points_m
                .iter()
                .filter(|p| finite(p))
                .map(|&p| Circle::new(p, 2, series_colour(1).mix(0.45).filled())),
        )
        .map_err(plot_error)?
        .label("landings")
        .legend(|(x, y)| Circle::new((x + 10, y), 3, series_colour(1).filled()));
    for (k, (label, outline)) in map.ellipses.iter().enumerate() {
        let colour = series_colour(k + 2);
        chart
            .draw_series(LineSeries::new(
                outline.iter().copied(),
                colour.stroke_width(2),
            ))
            .map_err(plot_error)?
            .label(label.as_str())
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
            });
    }
    if let Some(r) = map.radius_m.filter(|r| r.is_finite() && *r > 0.0) {
        let circle: Vec<(f64, f64)> = (0..=120)
            .map(|k| {
                let a = std::f64::consts::TAU * f64::from(k) / 120.0;
                (r * a.sin(), r * a.cos())
            })
            .collect();
        chart
            .draw_series(LineSeries::new(circle, BLACK.mix(0.6).stroke_width(1)))
            .map_err(plot_error)?
            .label(format!("{r:.0} m radius"))
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.mix(0.6)));
    }
    chart
        .draw_series(std::iter::once(TriangleMarker::new(
            (0.0, 0.0),
            7,
            BLACK.filled(),
        )))
        .map_err(plot_error)?
        .label("pad")
        .legend(|(x, y)| TriangleMarker::new((x + 10, y), 5, BLACK.filled()));
    if let Some(nominal) = map.nominal_m.filter(finite) {
        chart
            .draw_series(std::iter::once(Cross::new(
                nominal,
                7,
                BLACK.stroke_width(3),
            )))
            .map_err(plot_error)?
            .label("nominal landing")
            .legend(|(x, y)| Cross::new((x + 10, y), 5, BLACK.stroke_width(3)));
    }
    if let Some(mean) = map.mean_m.filter(finite) {
        let colour = series_colour(0);
        chart
            .draw_series(std::iter::once(Rectangle::new(
                [
                    (mean.0 - 0.012 * half, mean.1 - 0.012 * half),
                    (mean.0 + 0.012 * half, mean.1 + 0.012 * half),
                ],
                colour.filled(),
            )))
            .map_err(plot_error)?
            .label("mean landing")
            .legend(move |(x, y)| {
                Rectangle::new([(x + 6, y - 4), (x + 14, y + 4)], colour.filled())
            });
    }
    // The wind arrow, in the top-left corner, pointing the way the wind blows.
    let speed = map.wind_mps.0.hypot(map.wind_mps.1);
    if speed > 0.0 && speed.is_finite() {
        let (ue, un) = (map.wind_mps.0 / speed, map.wind_mps.1 / speed);
        let length = 0.16 * half;
        let centre = (mid_e - 0.78 * half, mid_n + 0.72 * half);
        let tail = (centre.0 - 0.5 * length * ue, centre.1 - 0.5 * length * un);
        let head = (centre.0 + 0.5 * length * ue, centre.1 + 0.5 * length * un);
        let barb = 0.35 * length;
        let side = |turn: f64| {
            let (s, c) = turn.sin_cos();
            let (be, bn) = (-(ue * c - un * s), -(ue * s + un * c));
            (head.0 + barb * be, head.1 + barb * bn)
        };
        let colour = RGBColor(40, 40, 160);
        chart
            .draw_series(std::iter::once(PathElement::new(
                vec![tail, head],
                colour.stroke_width(3),
            )))
            .map_err(plot_error)?;
        chart
            .draw_series(std::iter::once(Polygon::new(
                vec![head, side(0.45), side(-0.45)],
                colour.filled(),
            )))
            .map_err(plot_error)?;
        let from = (-map.wind_mps.0)
            .atan2(-map.wind_mps.1)
            .to_degrees()
            .rem_euclid(360.0);
        chart
            .draw_series(std::iter::once(Text::new(
                format!("wind {speed:.1} m/s from {from:.0}°"),
                (mid_e - 0.95 * half, mid_n + 0.9 * half),
                ("sans-serif", 14).into_font().color(&colour),
            )))
            .map_err(plot_error)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.3))
        .draw()
        .map_err(plot_error)?;
    Ok(())
}
