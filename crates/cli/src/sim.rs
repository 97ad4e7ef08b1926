//! `thrust sim` and `thrust chute`.

use crate::{TextOrJson, emit};
use anyhow::{Context, Result, anyhow, bail};
use serde_json::json;
use std::path::Path;
use thrust_design::{Overrides, prepare};
use thrust_library::write_atomically;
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
    let write = |path: &Path, text: String, what: &str| -> Result<()> {
        write_atomically(path, text.as_bytes(), outputs.force)?;
        eprintln!("{}: {what} written", path.display());
        Ok(())
    };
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
    let options = Overrides {
        simulation,
        motor: None,
        integrator: None,
        dt_s: None,
        rtol: None,
        resolver: &resolver,
    };
    let prepared = prepare(rocket_file, &options)?;
    let figures = thrust_design::aero_report(&prepared, mach, &rocket_file.display().to_string())?;
    let Some(Some(airframe)) = prepared.spec.stacks.first() else {
        bail!("{}: no airframe", rocket_file.display());
    };
    match format {
        TextOrJson::Json => emit(&format!("{}\n", serde_json::to_string_pretty(&figures)?)),
        TextOrJson::Text => emit(&thrust_report::aero_text(&figures)),
    }
    let write = |path: &Path, text: String, what: &str| -> Result<()> {
        write_atomically(path, text.as_bytes(), force)?;
        eprintln!("{}: {what} written", path.display());
        Ok(())
    };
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
    let origin = design.display().to_string();
    let bytes = std::fs::read(design).with_context(|| format!("{origin}: cannot read"))?;
    let read = thrust_design::ork::read_ork(&bytes).map_err(|e| anyhow!("{origin}: {e}"))?;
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
    let bytes = std::fs::read(design).with_context(|| format!("{origin}: cannot read"))?;
    let conversion = thrust_design::ork::read_ork(&bytes)
        .and_then(|d| d.to_toml(simulation))
        .map_err(|e| anyhow!("{origin}: {e}"))?;
    for warning in &conversion.warnings {
        eprintln!("{}", thrust_report::diagnostic_line(Some(&origin), warning));
    }
    match output {
        None => emit(&conversion.toml),
        Some(path) => {
            write_atomically(path, conversion.toml.as_bytes(), force)?;
            eprintln!("{}: rocket file written", path.display());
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
    let (diameter, speed, density) = (
        sized.diameter_m,
        sized.descent_speed_mps,
        sized.air_density_kgpm3,
    );
    match format {
        TextOrJson::Json => emit(&format!(
            "{}\n",
            serde_json::to_string_pretty(&json!({
                "mass_kg": mass_kg, "cd": cd, "altitude_m": altitude_m,
                "diameter_m": diameter, "descent_speed_mps": speed, "air_density_kgpm3": density,
            }))?
        )),
        TextOrJson::Text => emit(&format!(
            "canopy diameter {diameter:.3} m ({:.1} in) for {speed:.2} m/s ({:.1} ft/s) with {mass_kg} kg, C_D {cd}, air {density:.4} kg/m³ at {altitude_m} m\n",
            diameter / 0.0254,
            speed / 0.3048
        )),
    }
    Ok(true)
}
