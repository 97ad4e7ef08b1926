//! `thrust compare` and `thrust motors`: motor comparison reports and library search.

use crate::emit;
use crate::output::write_atomically;
use crate::summary::Summary;
use anyhow::{Result, anyhow, bail};
use serde_json::Value;
use std::path::Path;
use thrust_interp::{AnyThrust, ImpulseClass, ModelKind, ThrustModel};
use thrust_library::{LoadedMotor, library_motors};
use thrust_parser::manufacturer_matches;
use thrust_report::{
    MotorRow, Series, SeriesStyle, Span, html_page, plot_curves, table_csv, table_markdown,
    table_text,
};

/// Output formats of `compare` and `motors`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ReportFormat {
    /// Aligned text table.
    Text,
    /// Markdown table.
    Markdown,
    /// CSV, one row per motor.
    Csv,
    /// JSON array of `info` objects.
    Json,
    /// Self-contained HTML page with the plot.
    Html,
}

fn rows(summaries: &[Summary<'_>]) -> Vec<MotorRow> {
    let first = summaries
        .first()
        .map(|s| (s.stats.total_impulse_ns, s.stats.average_thrust_n));
    summaries
        .iter()
        .map(|s| {
            let motor = &s.loaded.parsed.value;
            let ratio = |value: f64, reference: f64| {
                if reference > 0.0 {
                    value / reference
                } else {
                    f64::NAN
                }
            };
            let (impulse0, thrust0) = first.unwrap_or((1.0, 1.0));
            MotorRow {
                label: format!("{} {}", motor.manufacturer, motor.designation),
                designation: motor.designation.clone(),
                manufacturer: motor.manufacturer.clone(),
                diameter_mm: motor.diameter_m * 1000.0,
                length_mm: motor.length_m * 1000.0,
                total_impulse_ns: s.stats.total_impulse_ns,
                impulse_class: s.stats.impulse_class.to_string(),
                class_percent: s.stats.class_percent,
                average_thrust_n: s.stats.average_thrust_n,
                peak_thrust_n: s.stats.peak_thrust_n,
                burn_time_s: s.stats.burn_time_s,
                isp_s: s.stats.isp_s,
                propellant_mass_kg: motor.propellant_mass_kg,
                total_mass_kg: motor.total_mass_kg,
                delays: s.loaded.parsed.value.delays.listed("P"),
                total_impulse_ratio: ratio(s.stats.total_impulse_ns, impulse0),
                average_thrust_ratio: ratio(s.stats.average_thrust_n, thrust0),
            }
        })
        .collect()
}

fn plot(summaries: &[Summary<'_>], kind: ModelKind) -> Result<String> {
    let mut series = Vec::new();
    let mut spans = Vec::new();
    for s in summaries {
        let motor = &s.loaded.parsed.value;
        let model = AnyThrust::new(motor, kind).map_err(|e| anyhow!("{}: {e}", s.loaded.origin))?;
        let end = model.burn_end_s();
        let points = (0..=1000).map(|i| {
            let t = end * f64::from(i) / 1000.0;
            (t, model.thrust_n(t))
        });
        let label = format!("{} {}", motor.manufacturer, motor.designation);
        series.push(Series {
            label: label.clone(),
            points: points.collect(),
            style: SeriesStyle::Line,
        });
        spans.push(Span {
            label: format!("{label} burn (5% of peak)"),
            from: s.stats.burn_start_s,
            to: s.stats.burn_stop_s,
        });
    }
    let title = format!("Thrust curves ({} model)", kind.name());
    // Burn windows only for a handful of motors: beyond that they would hide the curves.
    let spans = if summaries.len() <= 4 {
        spans
    } else {
        Vec::new()
    };
    Ok(plot_curves(
        &title,
        "time (s)",
        "thrust (N)",
        &series,
        &spans,
    )?)
}

fn json_rows(summaries: &[Summary<'_>], rows: &[MotorRow]) -> Value {
    Value::Array(
        summaries
            .iter()
            .zip(rows)
            .map(|(s, row)| {
                let mut object = s.to_json();
                if let Some(map) = object.as_object_mut() {
                    map.insert(
                        "relative".into(),
                        serde_json::json!({
                            "total_impulse_ratio": row.total_impulse_ratio,
                            "average_thrust_ratio": row.average_thrust_ratio,
                        }),
                    );
                }
                object
            })
            .collect(),
    )
}

fn render(
    summaries: &[Summary<'_>],
    format: ReportFormat,
    kind: ModelKind,
    title: &str,
) -> Result<String> {
    let rows = rows(summaries);
    Ok(match format {
        ReportFormat::Text => table_text(&rows),
        ReportFormat::Markdown => table_markdown(&rows),
        ReportFormat::Csv => table_csv(&rows)?,
        ReportFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&json_rows(summaries, &rows))?
        ),
        ReportFormat::Html => html_page(title, &rows, &plot(summaries, kind)?),
    })
}

/// Everything `compare` was asked to write.
pub struct CompareOutput<'a> {
    pub format: ReportFormat,
    pub kind: ModelKind,
    pub plot: Option<&'a Path>,
    pub output: Option<&'a Path>,
    pub force: bool,
}

pub fn compare(motors: &[LoadedMotor], out: &CompareOutput<'_>) -> Result<()> {
    if motors.is_empty() {
        bail!("no motor to compare");
    }
    let progress = crate::output::progress(motors.len(), 50, "computing statistics");
    let summaries: Vec<Summary<'_>> = motors
        .iter()
        .map(|m| {
            if let Some(bar) = &progress {
                bar.inc(1);
            }
            Summary::new(m)
        })
        .collect();
    if let Some(bar) = progress {
        bar.finish_and_clear();
    }
    let text = render(&summaries, out.format, out.kind, "Motor comparison")?;
    match out.output {
        Some(path) => {
            write_atomically(path, text.as_bytes(), out.force)?;
            eprintln!("{}: written", path.display());
        }
        None => emit(&text),
    }
    if let Some(path) = out.plot {
        write_atomically(path, plot(&summaries, out.kind)?.as_bytes(), out.force)?;
        eprintln!("{}: plot written", path.display());
    }
    Ok(())
}

/// `C` or `C..G` (inclusive) as impulse classes.
pub fn class_range(text: &str) -> Result<(ImpulseClass, ImpulseClass)> {
    let parse = |letter: &str| {
        ImpulseClass::from_letter(letter).ok_or_else(|| {
            anyhow!("--class {text}: use a letter (C), a fraction (1/2A) or a range (C..G)")
        })
    };
    match text.split_once("..") {
        Some((low, high)) => Ok((parse(low)?, parse(high)?)),
        None => {
            let class = parse(text)?;
            Ok((class, class))
        }
    }
}

/// Library motors matching every filter given, sorted by total impulse.
pub fn motors(
    class: Option<&str>,
    diameter_mm: Option<f64>,
    manufacturer: Option<&str>,
    format: ReportFormat,
    user_dir: Option<&Path>,
) -> Result<bool> {
    let classes = class.map(class_range).transpose()?;
    let all = library_motors(user_dir);
    let mut summaries: Vec<Summary<'_>> = all
        .iter()
        .filter(|m| {
            manufacturer
                .is_none_or(|wanted| manufacturer_matches(wanted, &m.parsed.value.manufacturer))
        })
        .filter(|m| {
            diameter_mm.is_none_or(|d| (m.parsed.value.diameter_m * 1000.0 - d).abs() <= 0.5)
        })
        .map(Summary::new)
        .filter(|s| {
            classes.is_none_or(|(low, high)| {
                s.stats.impulse_class >= low && s.stats.impulse_class <= high
            })
        })
        .collect();
    summaries.sort_by(|a, b| {
        a.stats
            .total_impulse_ns
            .total_cmp(&b.stats.total_impulse_ns)
    });
    emit(&render(&summaries, format, ModelKind::Linear, "Motors")?);
    Ok(true)
}
