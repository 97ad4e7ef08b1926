//! `thrust guide`: fly one rocket on every library motor that fits its mount and rank them.

use crate::compare::class_range;
use crate::emit;
use crate::output::progress;
use anyhow::Result;
use std::path::Path;
use thrust_design::{GuideRequest, RocketSource, guide_rocket};
use thrust_report::{guide_html, guide_text, guide_values};

/// How `thrust guide` prints its ranking.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum GuideFormat {
    Text,
    Json,
    Csv,
    Html,
}

/// What `thrust guide` was asked.
pub struct GuideOptions<'a> {
    pub library: Option<&'a Path>,
    pub class: Option<&'a str>,
    pub verdicts: &'a [String],
    pub stage: Option<&'a str>,
    pub simulation: Option<&'a str>,
    pub format: GuideFormat,
    pub output: Option<&'a Path>,
    pub force: bool,
}

pub fn guide(rocket_file: &Path, options: &GuideOptions<'_>) -> Result<bool> {
    let classes = options.class.map(class_range).transpose()?;
    let request = GuideRequest {
        library: options.library,
        classes,
        stage: options.stage,
        simulation: options.simulation,
    };
    let bar = std::sync::OnceLock::new();
    let flown = |total: usize| {
        if let Some(bar) = bar.get_or_init(|| progress(total, 50, "flying")) {
            bar.inc(1);
        }
    };
    let (mut guide, skipped) = guide_rocket(RocketSource::File(rocket_file), &request, &flown)?;
    if !options.verdicts.is_empty() {
        guide
            .entries
            .retain(|e| options.verdicts.iter().any(|v| v == e.verdict.name()));
    }
    if let Some(Some(bar)) = bar.get() {
        bar.finish_and_clear();
    }
    if skipped > 0 {
        eprintln!("{skipped} files skipped (they do not parse)");
    }
    let report = match options.format {
        GuideFormat::Text => guide_text(&guide, skipped),
        GuideFormat::Json => format!("{}\n", serde_json::to_string_pretty(&guide.entries)?),
        GuideFormat::Csv => guide_values(&guide.entries).csv()?,
        GuideFormat::Html => guide_html(&guide, skipped),
    };
    match options.output {
        Some(path) => {
            crate::output::write_file(path, &report, options.force, "guide")?;
        }
        None => emit(&report),
    }
    Ok(true)
}
