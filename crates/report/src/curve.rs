//! A thrust model sampled in time, with its mass, and how well it fits the data
//! (`thrust curve`): CSV, JSON, the fit report and the plot.

use crate::{ReportError, Series, SeriesStyle, plot_curves};
use serde_json::{Value, json};
use thrust_interp::{
    AnyThrust, FitReport, MassModel, MassSource, ModelKind, ThrustModel, point_mass_difference_kg,
};
use thrust_library::LoadedMotor;

/// A model more than this far from the data's impulse misrepresents the curve, %.
pub const MAX_IMPULSE_ERROR_PERCENT: f64 = 5.0;

/// Most samples one run prints (a day-long burn at 1 ms is 86 million: ask for a longer step).
const MAX_SAMPLES: f64 = 10_000_000.0;

/// Times from 0 to the burn end inclusive, `step_s` apart.
fn sample_times(end_s: f64, step_s: f64) -> Result<Vec<f64>, ReportError> {
    if step_s.is_nan() || step_s <= 0.0 {
        return Err(ReportError::Model(format!(
            "--step must be above 0 s, not {step_s}"
        )));
    }
    let count = (end_s / step_s).floor();
    if count > MAX_SAMPLES {
        return Err(ReportError::Model(format!(
            "--step {step_s} s gives {count} samples over {end_s} s; use a longer step"
        )));
    }
    // In decimal: i·step rounded to the step's decimals, so 0.3 and not 0.30000000000000004.
    let decimals = (0..=12)
        .find(|&d| {
            let scaled = step_s * 10f64.powi(d);
            (scaled - scaled.round()).abs() < 1e-9 * scaled.max(1.0)
        })
        .unwrap_or(12);
    let scale = 10f64.powi(decimals);
    let mut times: Vec<f64> = (0..=count as usize)
        .map(|i| (i as f64 * step_s * scale).round() / scale)
        .collect();
    if times.last().is_some_and(|&t| end_s - t > 1e-9 * step_s) {
        times.push(end_s);
    }
    Ok(times)
}

/// One instant of a sampled model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurveSample {
    /// Time, s.
    pub t_s: f64,
    /// Thrust, N.
    pub thrust_n: f64,
    /// Propellant left, kg.
    pub propellant_mass_kg: f64,
    /// Motor mass, kg.
    pub motor_mass_kg: f64,
}

/// A motor's model sampled from 0 to its burn end, and its fit report.
#[derive(Debug, Clone)]
pub struct CurveReport {
    /// `Manufacturer Designation`.
    pub motor: String,
    /// Where the motor came from.
    pub source: String,
    /// The samples, `step_s` apart and at the burn end.
    pub samples: Vec<CurveSample>,
    /// How well the model fits the data.
    pub fit: FitReport,
    /// Where the mass came from.
    pub mass_source: MassSource,
    /// The largest difference between the file's per-point masses and the impulse-based
    /// mass, kg (files with per-point masses).
    pub point_mass_difference_kg: Option<f64>,
    /// The file's points.
    pub points: Vec<(f64, f64)>,
    /// The model sampled finely for the plot (2,000 instants and every point's), whatever
    /// the step of `samples`.
    pub model_line: Vec<(f64, f64)>,
    /// The model, as a title names it.
    pub model_label: String,
}

/// Instants of the plot's model line over the burn.
const PLOT_SAMPLES: usize = 2000;

impl CurveReport {
    /// Samples `loaded` under `kind` every `step_s`, its mass from `mass_source`.
    pub fn new(
        loaded: &LoadedMotor,
        kind: ModelKind,
        mass_source: MassSource,
        step_s: f64,
    ) -> Result<CurveReport, ReportError> {
        let motor = &loaded.parsed.value;
        let model = AnyThrust::new(motor, kind)
            .map_err(|e| ReportError::Model(format!("{}: {e}", loaded.origin)))?;
        let masses = MassModel::new(motor, &model, mass_source).ok_or_else(|| {
            ReportError::Model(format!(
                "{}: {} has no per-point masses (only some .rse files do); use --mass impulse",
                loaded.origin, motor.designation
            ))
        })?;
        let samples = sample_times(model.burn_end_s(), step_s)?
            .into_iter()
            .map(|t| CurveSample {
                t_s: t,
                thrust_n: model.thrust_n(t),
                propellant_mass_kg: masses.propellant_mass_kg(t),
                motor_mass_kg: masses.motor_mass_kg(t),
            })
            .collect();
        let end_s = model.burn_end_s();
        let mut line_times: Vec<f64> = (0..=PLOT_SAMPLES)
            .map(|i| end_s * i as f64 / PLOT_SAMPLES as f64)
            .chain(motor.points.iter().map(|p| p.time_s))
            .filter(|t| (0.0..=end_s).contains(t))
            .collect();
        line_times.sort_by(f64::total_cmp);
        line_times.dedup();
        Ok(CurveReport {
            model_line: line_times
                .into_iter()
                .map(|t| (t, model.thrust_n(t)))
                .collect(),
            model_label: kind.label(),
            motor: format!("{} {}", motor.manufacturer, motor.designation),
            source: loaded.origin.clone(),
            samples,
            fit: FitReport::new(motor, &model),
            mass_source,
            point_mass_difference_kg: point_mass_difference_kg(motor, &model),
            points: motor
                .points
                .iter()
                .map(|p| (p.time_s, p.thrust_n))
                .collect(),
        })
    }

    /// `t_s,thrust_n,propellant_mass_kg,motor_mass_kg`.
    pub fn csv(&self) -> String {
        let mut text = String::from("t_s,thrust_n,propellant_mass_kg,motor_mass_kg\n");
        for s in &self.samples {
            text.push_str(&format!(
                "{},{},{},{}\n",
                s.t_s, s.thrust_n, s.propellant_mass_kg, s.motor_mass_kg
            ));
        }
        text
    }

    /// `{motor, source, samples, report}`.
    pub fn json(&self) -> Value {
        let samples: Vec<Value> = self
            .samples
            .iter()
            .map(|s| {
                json!({
                    "t_s": s.t_s,
                    "thrust_n": s.thrust_n,
                    "propellant_mass_kg": s.propellant_mass_kg,
                    "motor_mass_kg": s.motor_mass_kg,
                })
            })
            .collect();
        let report = &self.fit;
        json!({
            "motor": self.motor,
            "source": self.source,
            "samples": samples,
            "report": {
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
                "mass_source": match self.mass_source { MassSource::Impulse => "impulse", MassSource::FilePoints => "file" },
                "point_mass_difference_kg": self.point_mass_difference_kg,
            },
        })
    }

    /// The fit report for a terminal.
    pub fn fit_text(&self) -> String {
        let report = &self.fit;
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
        if let Some(kg) = self.point_mass_difference_kg {
            text.push_str(&format!(
                "  the file's per-point masses differ from the impulse-based mass by up to {:.3} g\n",
                kg * 1000.0
            ));
        }
        text
    }

    /// A warning when the model's impulse is more than [`MAX_IMPULSE_ERROR_PERCENT`] off.
    pub fn warning(&self) -> Option<String> {
        (self.fit.impulse_error_percent.abs() > MAX_IMPULSE_ERROR_PERCENT).then(|| {
            format!(
                "the {} model's impulse is {:+.1} % off the data's; it misrepresents this curve",
                self.fit.model, self.fit.impulse_error_percent
            )
        })
    }

    /// The model over the data points.
    pub fn plot(&self) -> Result<String, ReportError> {
        let data = Series {
            label: "data points".into(),
            points: self.points.clone(),
            style: SeriesStyle::Markers,
        };
        let line = Series {
            label: format!("{} model", self.model_label),
            points: self.model_line.clone(),
            style: SeriesStyle::Line,
        };
        let title = format!("{}: {} model", self.motor, self.model_label);
        plot_curves(&title, "time (s)", "thrust (N)", &[line, data], &[], None)
    }
}
