//! `thrust curve`: a thrust model sampled in time, with its mass, and how well it fits.

use crate::{CsvOrJson, MassChoice, emit};
use anyhow::{Result, anyhow, bail};
use std::path::Path;
use thrust_interp::{DEGREES, MassSource, ModelKind};
use thrust_library::LoadedMotor;
use thrust_report::CurveReport;

/// Prints the sampled model of one motor.
#[allow(clippy::too_many_arguments)]
pub fn curve(
    loaded: &LoadedMotor,
    model_name: &str,
    degree: usize,
    step_s: f64,
    format: CsvOrJson,
    mass: MassChoice,
    plot: Option<&Path>,
    force: bool,
) -> Result<()> {
    if !DEGREES.contains(&degree) {
        bail!("--degree must be 1 to 8, not {degree}");
    }
    let kind = ModelKind::from_name(model_name, degree).map_err(|e| anyhow!(e))?;
    let source = match mass {
        MassChoice::Impulse => MassSource::Impulse,
        MassChoice::File => MassSource::FilePoints,
    };
    let report = CurveReport::new(loaded, kind, source, step_s)?;
    match format {
        CsvOrJson::Csv => {
            emit(&report.csv());
            eprint!("{}", report.fit_text());
        }
        CsvOrJson::Json => emit(&format!(
            "{}\n",
            serde_json::to_string_pretty(&report.json())?
        )),
    }
    if let Some(warning) = report.warning() {
        eprintln!("warning: {warning}");
    }
    if let Some(path) = plot {
        crate::output::write_file(path, &report.plot()?, force, "plot")?;
    }
    Ok(())
}
