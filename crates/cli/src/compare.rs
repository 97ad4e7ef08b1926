//! `thrust compare` and `thrust motors`: motor comparison reports and library search.

use crate::emit;
use crate::output::write_file;
use anyhow::{Result, anyhow, bail};
use std::path::Path;
use thrust_interp::{ImpulseClass, ModelKind};
use thrust_library::{LoadedMotor, library_motors};
use thrust_report::{
    MotorFilter, Summary, comparison_html, comparison_json, comparison_plot, comparison_table,
    comparison_values,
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

fn render(
    summaries: &[Summary<'_>],
    format: ReportFormat,
    kind: ModelKind,
    title: &str,
) -> Result<String> {
    Ok(match format {
        ReportFormat::Text => comparison_table(summaries).text(),
        ReportFormat::Markdown => comparison_table(summaries).markdown(),
        ReportFormat::Csv => comparison_values(summaries).csv()?,
        ReportFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&comparison_json(summaries))?
        ),
        ReportFormat::Html => comparison_html(title, summaries, kind)?,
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
        Some(path) => write_file(path, &text, out.force, "report")?,
        None => emit(&text),
    }
    if let Some(path) = out.plot {
        write_file(
            path,
            &comparison_plot(&summaries, out.kind)?,
            out.force,
            "plot",
        )?;
    }
    Ok(())
}

/// `C` or `C..G` (inclusive) as impulse classes.
pub fn class_range(text: &str) -> Result<(ImpulseClass, ImpulseClass)> {
    ImpulseClass::range(text).map_err(|e| anyhow!(e))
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
    let filter = MotorFilter {
        classes,
        diameter_mm,
        manufacturer,
    };
    let mut summaries: Vec<Summary<'_>> = (all.iter())
        .filter(|m| filter.fits(&m.parsed.value))
        .map(Summary::new)
        .filter(|s| filter.keeps(s))
        .collect();
    summaries.sort_by(|a, b| {
        a.stats
            .total_impulse_ns
            .total_cmp(&b.stats.total_impulse_ns)
    });
    emit(&render(&summaries, format, ModelKind::Linear, "Motors")?);
    Ok(true)
}
