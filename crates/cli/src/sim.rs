//! `thrust sim` and `thrust chute`.

use crate::output::write_file;
use crate::{TextOrJson, emit};
use anyhow::{Context, Result, anyhow, bail};
use std::path::Path;
use thrust_design::{Overrides, prepare};
use thrust_report::{FlightReport, Units};

/// What `thrust sim` writes besides standard output.
pub struct SimOutputs<'a> {
    pub format: TextOrJson,
    pub units: Units,
    pub csv: Option<&'a Path>,
    pub csv_step_s: f64,
    pub plot: Option<&'a Path>,
    pub html: Option<&'a Path>,
    pub force: bool,
    pub deny_warnings: bool,
    pub compare: Option<CompareOptions<'a>>,
}

/// `--compare LOG.csv` and its options.
pub struct CompareOptions<'a> {
    pub log: &'a Path,
    pub log_options: thrust_sim::LogOptions,
    pub offset_s: Option<f64>,
    pub plot: Option<&'a Path>,
}

pub fn sim(rocket_file: &Path, options: &Overrides<'_>, outputs: &SimOutputs<'_>) -> Result<bool> {
    let mut prepared = prepare(rocket_file, options)?;
    prepared.settings.record |= outputs.csv.is_some()
        || outputs.plot.is_some()
        || outputs.html.is_some()
        || outputs.compare.is_some();
    if outputs.csv_step_s.is_nan() || outputs.csv_step_s <= 0.0 {
        bail!("--csv-step must be above 0 s");
    }
    let mut report = FlightReport::fly(&prepared, &rocket_file.display().to_string())?;
    if let Some(compare) = &outputs.compare {
        let origin = compare.log.display().to_string();
        let bytes = std::fs::read(compare.log).with_context(|| format!("{origin}: cannot read"))?;
        let log_options = thrust_sim::LogOptions {
            site_altitude_m: Some(prepared.spec.site_altitude_m),
            ..compare.log_options.clone()
        };
        let log = thrust_sim::read_flight_log(&String::from_utf8_lossy(&bytes), &log_options)
            .map_err(|e| anyhow!("{origin}: {e}"))?;
        report
            .compare_with(&log, &origin, compare.offset_s)
            .map_err(|e| anyhow!("{origin}: {e}"))?;
    }
    match outputs.format {
        TextOrJson::Json => emit(&format!("{}\n", report.json()?)),
        TextOrJson::Text => emit(&report.text(outputs.units)),
    }
    let write = |path, text: String, what| write_file(path, &text, outputs.force, what);
    if let Some(path) = outputs.compare.as_ref().and_then(|c| c.plot)
        && let Some(svg) = report.comparison_plot().transpose()?
    {
        write(path, svg, "comparison plot")?;
    }
    if let Some(path) = outputs.csv {
        write(path, report.csv(outputs.csv_step_s), "time series")?;
    }
    if let Some(path) = outputs.plot {
        write(path, report.plot()?, "plot")?;
    }
    if let Some(path) = outputs.html {
        write(
            path,
            thrust_report::flight_html(&report, &prepared)?,
            "report",
        )?;
    }
    Ok(!outputs.deny_warnings || !report.warnings.iter().any(|w| w.is_actionable()))
}

/// `thrust aero`: the airframe figures of a rocket described by parts.
#[allow(clippy::too_many_arguments)]
pub fn aero(
    rocket_file: &Path,
    simulation: Option<&str>,
    mach: f64,
    format: TextOrJson,
    csv: Option<&Path>,
    plot: Option<&Path>,
    force: bool,
    library: Option<&Path>,
) -> Result<bool> {
    let resolver = thrust_library::Library { user_dir: library };
    let options = Overrides::new(&resolver).simulation(simulation);
    let prepared = prepare(rocket_file, &options)?;
    let figures = thrust_design::aero_report(&prepared, mach, &rocket_file.display().to_string())?;
    let Some(Some(airframe)) = prepared.spec.stacks.first() else {
        bail!("{}: no airframe", rocket_file.display());
    };
    match format {
        TextOrJson::Json => emit(&format!("{}\n", serde_json::to_string_pretty(&figures)?)),
        TextOrJson::Text => emit(&thrust_report::aero_text(&figures)),
    }
    let write = |path, text: String, what| write_file(path, &text, force, what);
    if let Some(path) = csv {
        write(path, thrust_report::aero_csv(&figures), "drag table")?;
    }
    if let Some(path) = plot {
        write(
            path,
            thrust_report::profile_svg(airframe, &figures),
            "side profile",
        )?;
    }
    Ok(true)
}

/// `thrust ork`: a design's configurations and stored simulations.
pub fn ork(design: &Path, format: TextOrJson) -> Result<bool> {
    let read = thrust_design::ork::read_ork_file(design)?;
    match format {
        TextOrJson::Json => emit(&format!("{}\n", thrust_report::ork_json(&read))),
        TextOrJson::Text => emit(&thrust_report::ork_text(&read)),
    }
    Ok(true)
}

/// `thrust convert design.ork --to toml`: the equivalent rocket file.
pub fn ork_to_toml(
    design: &Path,
    simulation: Option<&str>,
    output: Option<&Path>,
    force: bool,
) -> Result<bool> {
    let origin = design.display().to_string();
    if !thrust_design::ork::is_ork_path(design) {
        bail!("{origin}: --to toml converts an OpenRocket design (.ork)");
    }
    let conversion = (thrust_design::ork::read_ork_file(design)?.to_toml(simulation))
        .map_err(|e| anyhow!("{origin}: {e}"))?;
    for warning in &conversion.warnings {
        eprintln!("{}", thrust_report::diagnostic_line(Some(&origin), warning));
    }
    match output {
        None => emit(&conversion.toml),
        Some(path) => {
            write_file(path, &conversion.toml, force, "rocket file")?;
        }
    }
    Ok(true)
}

/// `thrust chute`: the diameter for a descent speed, or the speed under a diameter.
pub fn chute(
    mass_kg: f64,
    speed_mps: Option<f64>,
    diameter_m: Option<f64>,
    cd: f64,
    altitude_m: f64,
    format: TextOrJson,
) -> Result<bool> {
    let sized = thrust_sim::size_chute(mass_kg, speed_mps, diameter_m, cd, altitude_m)?;
    match format {
        TextOrJson::Json => emit(&format!(
            "{}\n",
            serde_json::to_string_pretty(&thrust_report::chute_json(
                &sized, mass_kg, cd, altitude_m
            ))?
        )),
        TextOrJson::Text => emit(&thrust_report::chute_text(&sized, mass_kg, cd, altitude_m)),
    }
    Ok(true)
}
