//! `thrust curve`: a thrust model sampled in time, with its mass, and how well it fits.

use crate::{CsvOrJson, MassChoice, emit};
use anyhow::{Result, anyhow, bail};
use serde_json::{Value, json};
use std::path::Path;
use thrust_interp::{
    AnyThrust, DEGREES, FitReport, MassModel, MassSource, ModelKind, ThrustModel,
    point_mass_difference_kg,
};
use thrust_library::LoadedMotor;
use thrust_library::write_atomically;
use thrust_report::{Series, SeriesStyle, plot_curves};

/// Most samples one run prints (a day-long burn at 1 ms is 86 million: ask for a longer step).
const MAX_SAMPLES: f64 = 10_000_000.0;

/// Times from 0 to the burn end inclusive, `step_s` apart.
fn sample_times(end_s: f64, step_s: f64) -> Result<Vec<f64>> {
    if step_s.is_nan() || step_s <= 0.0 {
        bail!("--step must be above 0 s, not {step_s}");
    }
    let count = (end_s / step_s).floor();
    if count > MAX_SAMPLES {
        bail!("--step {step_s} s gives {count} samples over {end_s} s; use a longer step");
    }
    let mut times: Vec<f64> = (0..=count as usize).map(|i| i as f64 * step_s).collect();
    if times.last().is_some_and(|&t| end_s - t > 1e-9 * step_s) {
        times.push(end_s);
    }
    Ok(times)
}

fn report_json(
    report: &FitReport,
    mass_source: MassSource,
    mass_difference_kg: Option<f64>,
) -> Value {
    json!({
        "model": report.model,
        "degree": report.degree,
        "total_impulse_ns": report.total_impulse_ns,
        "trapezoid_impulse_ns": report.trapezoid_impulse_ns,
        "impulse_error_ns": report.impulse_error_ns,
        "impulse_error_percent": report.impulse_error_percent,
        "rms_error_n": report.rms_error_n,
        "max_error_n": report.max_error_n,
        "r_squared": report.r_squared,
        "burn_time_s": report.burn_time_s,
        "peak_thrust_n": report.peak_thrust_n,
        "peak_time_s": report.peak_time_s,
        "linear_spans_s": report.linear_spans_s,
        "mass_source": match mass_source { MassSource::Impulse => "impulse", MassSource::FilePoints => "file" },
        "point_mass_difference_kg": mass_difference_kg,
    })
}

fn report_text(report: &FitReport, mass_difference_kg: Option<f64>) -> String {
    let degree = report
        .degree
        .map(|d| format!(" (degree {d})"))
        .unwrap_or_default();
    let mut text = format!(
        "model {}{degree}: impulse {:.4} N·s, trapezoid {:.4} N·s, difference {:+.4} N·s ({:+.3} %)\n  \
         at the data points: RMS error {:.4} N, max {:.4} N, R² {:.6}\n  \
         burn time {:.4} s, peak {:.3} N at {:.4} s\n",
        report.model,
        report.total_impulse_ns,
        report.trapezoid_impulse_ns,
        report.impulse_error_ns,
        report.impulse_error_percent,
        report.rms_error_n,
        report.max_error_n,
        report.r_squared,
        report.burn_time_s,
        report.peak_thrust_n,
        report.peak_time_s,
    );
    for (from, to) in &report.linear_spans_s {
        text.push_str(&format!(
            "  linear between the peaks at {from} s and {to} s (the fit dips there)\n"
        ));
    }
    if let Some(kg) = mass_difference_kg {
        text.push_str(&format!(
            "  the file's per-point masses differ from the impulse-based mass by up to {:.3} g\n",
            kg * 1000.0
        ));
    }
    text
}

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
    let motor = &loaded.parsed.value;
    let kind = ModelKind::from_name(model_name, degree).map_err(|e| anyhow!(e))?;
    let model = AnyThrust::new(motor, kind).map_err(|e| anyhow!("{}: {e}", loaded.origin))?;
    let source = match mass {
        MassChoice::Impulse => MassSource::Impulse,
        MassChoice::File => MassSource::FilePoints,
    };
    let masses = MassModel::new(motor, &model, source).ok_or_else(|| {
        anyhow!(
            "{}: {} has no per-point masses (only some .rse files do); use --mass impulse",
            loaded.origin,
            motor.designation
        )
    })?;
    let times = sample_times(model.burn_end_s(), step_s)?;
    let report = FitReport::new(motor, &model);
    let difference = point_mass_difference_kg(motor, &model);
    match format {
        CsvOrJson::Csv => {
            let mut text = String::from("t_s,thrust_n,propellant_mass_kg,motor_mass_kg\n");
            for &t in &times {
                text.push_str(&format!(
                    "{t},{},{},{}\n",
                    model.thrust_n(t),
                    masses.propellant_mass_kg(t),
                    masses.motor_mass_kg(t)
                ));
            }
            emit(&text);
            eprint!("{}", report_text(&report, difference));
        }
        CsvOrJson::Json => {
            let samples: Vec<Value> = times
                .iter()
                .map(|&t| {
                    json!({
                        "t_s": t,
                        "thrust_n": model.thrust_n(t),
                        "propellant_mass_kg": masses.propellant_mass_kg(t),
                        "motor_mass_kg": masses.motor_mass_kg(t),
                    })
                })
                .collect();
            let document = json!({
                "motor": format!("{} {}", motor.manufacturer, motor.designation),
                "source": loaded.origin,
                "samples": samples,
                "report": report_json(&report, source, difference),
            });
            emit(&format!("{}\n", serde_json::to_string_pretty(&document)?));
        }
    }
    if report.impulse_error_percent.abs() > 5.0 {
        eprintln!(
            "warning: the {} model's impulse is {:+.1} % off the data's; it misrepresents this curve",
            report.model, report.impulse_error_percent
        );
    }
    if let Some(path) = plot {
        let data = Series {
            label: "data points".into(),
            points: motor
                .points
                .iter()
                .map(|p| (p.time_s, p.thrust_n))
                .collect(),
            style: SeriesStyle::Markers,
        };
        let line = Series {
            label: format!("{} model", report.model),
            points: times.iter().map(|&t| (t, model.thrust_n(t))).collect(),
            style: SeriesStyle::Line,
        };
        let title = format!(
            "{} {}: {} model",
            motor.manufacturer, motor.designation, report.model
        );
        let svg = plot_curves(&title, "time (s)", "thrust (N)", &[line, data], &[])?;
        write_atomically(path, svg.as_bytes(), force)?;
        eprintln!("{}: plot written", path.display());
    }
    Ok(())
}
