//! Choosing a thrust model by name, the fit report, and the mass sources.

use crate::linear::LinearThrust;
use crate::polyfit::{FitError, PolynomialFit};
use crate::spline::SplineThrust;
use crate::{ThrustModel, propellant_mass_kg};
use thrust_parser::Motor;

/// Which thrust model to build.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ModelKind {
    /// Straight lines between the points.
    Linear,
    /// Monotone cubic spline through the points.
    Spline,
    /// Least-squares polynomial of this degree (1–8), with the linear fallback.
    Polynomial {
        /// The degree.
        degree: usize,
    },
}

impl ModelKind {
    /// The names [`ModelKind::from_name`] accepts.
    pub const NAMES: [&'static str; 3] = ["linear", "spline", "quartic"];

    /// `linear`, `spline` or `quartic` (a polynomial of `degree`).
    ///
    /// ```
    /// use thrust_interp::ModelKind;
    /// assert_eq!(ModelKind::from_name("quartic", 4), Ok(ModelKind::Polynomial { degree: 4 }));
    /// assert!(ModelKind::from_name("cubic", 4).unwrap_err().contains("linear, spline, quartic"));
    /// ```
    pub fn from_name(name: &str, degree: usize) -> Result<ModelKind, String> {
        match name.to_ascii_lowercase().as_str() {
            "linear" => Ok(ModelKind::Linear),
            "spline" => Ok(ModelKind::Spline),
            "quartic" | "polynomial" => Ok(ModelKind::Polynomial { degree }),
            _ => Err(format!(
                "unknown model \"{name}\"; use one of {}",
                ModelKind::NAMES.join(", ")
            )),
        }
    }

    /// The model's name (`quartic` for any polynomial).
    pub fn name(self) -> &'static str {
        match self {
            ModelKind::Linear => "linear",
            ModelKind::Spline => "spline",
            ModelKind::Polynomial { .. } => "quartic",
        }
    }

    /// The model as a title names it: its name, a polynomial of another degree than 4 by
    /// its degree.
    ///
    /// ```
    /// use thrust_interp::ModelKind;
    /// assert_eq!(ModelKind::Polynomial { degree: 4 }.label(), "quartic");
    /// assert_eq!(ModelKind::Polynomial { degree: 8 }.label(), "degree-8 polynomial");
    /// assert_eq!(ModelKind::Spline.label(), "spline");
    /// ```
    pub fn label(self) -> String {
        match self {
            ModelKind::Polynomial { degree } if degree != 4 => {
                format!("degree-{degree} polynomial")
            }
            other => other.name().to_string(),
        }
    }
}

/// Any of the three models, dispatched without allocation.
#[derive(Debug, Clone)]
pub enum AnyThrust {
    /// See [`LinearThrust`].
    Linear(LinearThrust),
    /// See [`SplineThrust`].
    Spline(SplineThrust),
    /// See [`PolynomialFit`].
    Polynomial(PolynomialFit),
}

impl AnyThrust {
    /// Builds the model of `kind` for `motor`.
    ///
    /// ```
    /// use thrust_interp::{AnyThrust, ModelKind, ThrustModel};
    /// let text = "T1 18 70 3 0.01 0.02 Test\n0.1 8\n0.3 10\n0.6 2\n0.8 0\n";
    /// let motor = &thrust_parser::read_eng(text)?[0].value;
    /// let model = AnyThrust::new(motor, ModelKind::Spline)?;
    /// assert_eq!(model.burn_end_s(), 0.8);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(motor: &Motor, kind: ModelKind) -> Result<AnyThrust, FitError> {
        Ok(match kind {
            ModelKind::Linear => AnyThrust::Linear(LinearThrust::new(motor)),
            ModelKind::Spline => AnyThrust::Spline(SplineThrust::new(motor)),
            ModelKind::Polynomial { degree } => {
                AnyThrust::Polynomial(PolynomialFit::new(motor, degree)?)
            }
        })
    }
}

impl ThrustModel for AnyThrust {
    fn thrust_n(&self, time_s: f64) -> f64 {
        match self {
            AnyThrust::Linear(m) => m.thrust_n(time_s),
            AnyThrust::Spline(m) => m.thrust_n(time_s),
            AnyThrust::Polynomial(m) => m.thrust_n(time_s),
        }
    }

    fn impulse_ns(&self, time_s: f64) -> f64 {
        match self {
            AnyThrust::Linear(m) => m.impulse_ns(time_s),
            AnyThrust::Spline(m) => m.impulse_ns(time_s),
            AnyThrust::Polynomial(m) => m.impulse_ns(time_s),
        }
    }

    fn burn_end_s(&self) -> f64 {
        match self {
            AnyThrust::Linear(m) => m.burn_end_s(),
            AnyThrust::Spline(m) => m.burn_end_s(),
            AnyThrust::Polynomial(m) => m.burn_end_s(),
        }
    }
    fn thrust_and_impulse(&self, time_s: f64) -> (f64, f64) {
        match self {
            AnyThrust::Linear(m) => m.thrust_and_impulse(time_s),
            AnyThrust::Spline(m) => m.thrust_and_impulse(time_s),
            AnyThrust::Polynomial(m) => m.thrust_and_impulse(time_s),
        }
    }

    fn total_impulse_ns(&self) -> f64 {
        match self {
            AnyThrust::Linear(m) => m.total_impulse_ns(),
            AnyThrust::Spline(m) => m.total_impulse_ns(),
            AnyThrust::Polynomial(m) => m.total_impulse_ns(),
        }
    }
}

/// How well a model represents its data, in numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct FitReport {
    /// `linear`, `spline` or `quartic`.
    pub model: &'static str,
    /// Polynomial degree, for the polynomial model.
    pub degree: Option<usize>,
    /// The model's total impulse, N·s.
    pub total_impulse_ns: f64,
    /// The trapezoid sum over the data, N·s.
    pub trapezoid_impulse_ns: f64,
    /// Model minus trapezoid, N·s.
    pub impulse_error_ns: f64,
    /// Model minus trapezoid, percent of the trapezoid.
    pub impulse_error_percent: f64,
    /// RMS of model − data at the data points, N.
    pub rms_error_n: f64,
    /// Largest |model − data| at the data points, N.
    pub max_error_n: f64,
    /// Coefficient of determination at the data points.
    pub r_squared: f64,
    /// The model's burn time between its 5 %-of-peak crossings, s.
    pub burn_time_s: f64,
    /// The model's peak thrust, N.
    pub peak_thrust_n: f64,
    /// When the model peaks, s.
    pub peak_time_s: f64,
    /// Spans where the polynomial model uses the linear fallback, s.
    pub linear_spans_s: Vec<(f64, f64)>,
}

/// Samples per burn used to find a model's peak and 5 % crossings.
const REPORT_SAMPLES: u32 = 4000;

impl FitReport {
    /// The report of `model` built for `motor`.
    ///
    /// ```
    /// use thrust_interp::{AnyThrust, FitReport, ModelKind};
    /// let text = "T1 18 70 3 0.01 0.02 Test\n0.1 8\n0.3 10\n0.6 2\n0.8 0\n";
    /// let motor = &thrust_parser::read_eng(text)?[0].value;
    /// let model = AnyThrust::new(motor, ModelKind::Linear)?;
    /// let report = FitReport::new(motor, &model);
    /// assert_eq!((report.rms_error_n, report.r_squared), (0.0, 1.0));
    /// assert_eq!(report.impulse_error_ns, 0.0);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(motor: &Motor, model: &AnyThrust) -> FitReport {
        let points = &motor.points;
        let trapezoid = LinearThrust::new(motor).total_impulse_ns();
        let total = model.total_impulse_ns();
        let end = model.burn_end_s();
        // At a step the first point is the left limit: compare with the model just before.
        let residuals: Vec<f64> = points
            .iter()
            .map(|p| {
                let at = model.thrust_n(p.time_s) - p.thrust_n;
                let before = model.thrust_n(p.time_s - 1e-9 * end.max(1e-9)) - p.thrust_n;
                if at.abs() <= before.abs() || p.time_s == 0.0 {
                    at
                } else {
                    before
                }
            })
            .collect();
        let n = points.len().max(1) as f64;
        let mean = points.iter().map(|p| p.thrust_n).sum::<f64>() / n;
        let total_squares: f64 = points.iter().map(|p| (p.thrust_n - mean).powi(2)).sum();
        let residual_squares: f64 = residuals.iter().map(|r| r * r).sum();
        let (mut peak_thrust_n, mut peak_time_s) = (0.0, 0.0);
        let samples: Vec<(f64, f64)> = (0..=REPORT_SAMPLES)
            .map(|k| {
                let t = end * f64::from(k) / f64::from(REPORT_SAMPLES);
                (t, model.thrust_n(t))
            })
            .collect();
        for &(t, f) in &samples {
            if f > peak_thrust_n {
                (peak_thrust_n, peak_time_s) = (f, t);
            }
        }
        let level = 0.05 * peak_thrust_n;
        // Crossings interpolated between samples, as for the data's own statistics.
        let cross = |a: (f64, f64), b: (f64, f64)| {
            if b.1 == a.1 {
                b.0
            } else {
                a.0 + (level - a.1) / (b.1 - a.1) * (b.0 - a.0)
            }
        };
        let first = samples.iter().position(|s| s.1 >= level).unwrap_or(0);
        let last = samples.iter().rposition(|s| s.1 >= level).unwrap_or(0);
        let start = if first == 0 {
            samples[0].0
        } else {
            cross(samples[first - 1], samples[first])
        };
        let stop = match samples.get(last + 1) {
            Some(&next) => cross(samples[last], next),
            None => samples[last].0,
        };
        let burn_time_s = stop - start;
        FitReport {
            model: match model {
                AnyThrust::Linear(_) => "linear",
                AnyThrust::Spline(_) => "spline",
                AnyThrust::Polynomial(_) => "quartic",
            },
            degree: match model {
                AnyThrust::Polynomial(fit) => Some(fit.degree()),
                _ => None,
            },
            total_impulse_ns: total,
            trapezoid_impulse_ns: trapezoid,
            impulse_error_ns: total - trapezoid,
            impulse_error_percent: if trapezoid > 0.0 {
                100.0 * (total - trapezoid) / trapezoid
            } else {
                0.0
            },
            rms_error_n: (residual_squares / n).sqrt(),
            max_error_n: residuals.iter().fold(0.0, |m: f64, r| m.max(r.abs())),
            r_squared: if total_squares > 0.0 {
                1.0 - residual_squares / total_squares
            } else {
                1.0
            },
            burn_time_s,
            peak_thrust_n,
            peak_time_s,
            linear_spans_s: match model {
                AnyThrust::Polynomial(fit) => fit.linear_spans_s().to_vec(),
                _ => Vec::new(),
            },
        }
    }
}

/// Where the propellant mass over time comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MassSource {
    /// m_p(t) = m_p0 · (1 − I(t)/I_total) with the thrust model's own impulse.
    Impulse,
    /// The per-point propellant masses of a `.rse` file, linear between points.
    FilePoints,
}

/// Propellant and motor mass over time for a motor and its thrust model.
#[derive(Debug, Clone)]
pub struct MassModel<'a> {
    motor: &'a Motor,
    model: &'a AnyThrust,
    /// The file's per-point masses as a curve, for [`MassSource::FilePoints`].
    file_masses: Option<LinearThrust>,
}

impl<'a> MassModel<'a> {
    /// Mass from `source`; [`MassSource::FilePoints`] needs per-point masses (else `None`).
    ///
    /// ```
    /// use thrust_interp::{AnyThrust, MassModel, MassSource, ModelKind};
    /// let text = "T1 18 70 3 0.01 0.03 Test\n0 10\n1 10\n1 0\n";
    /// let motor = &thrust_parser::read_eng(text)?[0].value;
    /// let model = AnyThrust::new(motor, ModelKind::Linear)?;
    /// let mass = MassModel::new(motor, &model, MassSource::Impulse).unwrap();
    /// assert!((mass.propellant_mass_kg(0.5) - 0.005).abs() < 1e-15);
    /// assert!((mass.motor_mass_kg(1.0) - 0.02).abs() < 1e-15); // burnout mass
    /// assert!(MassModel::new(motor, &model, MassSource::FilePoints).is_none());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(
        motor: &'a Motor,
        model: &'a AnyThrust,
        source: MassSource,
    ) -> Option<MassModel<'a>> {
        let file_masses = match source {
            MassSource::Impulse => None,
            MassSource::FilePoints if motor.has_point_masses() => Some(LinearThrust::from_points(
                motor
                    .points
                    .iter()
                    .map(|p| (p.time_s, p.propellant_mass_kg.unwrap_or(0.0))),
            )),
            MassSource::FilePoints => return None,
        };
        Some(MassModel {
            motor,
            model,
            file_masses,
        })
    }

    /// Propellant left at `time_s`, kg (the file's values hold before and after the curve).
    pub fn propellant_mass_kg(&self, time_s: f64) -> f64 {
        let Some(masses) = &self.file_masses else {
            return propellant_mass_kg(self.model, self.motor.propellant_mass_kg, time_s);
        };
        let times = masses.times_s();
        let values = masses.thrusts_n();
        match (times.first(), times.last()) {
            (Some(&first), _) if time_s <= first => values.first().copied().unwrap_or(0.0),
            (_, Some(&last)) if time_s >= last => values.last().copied().unwrap_or(0.0),
            _ => masses.thrust_n(time_s),
        }
    }

    /// Motor mass at `time_s`: total − propellant burned, kg.
    pub fn motor_mass_kg(&self, time_s: f64) -> f64 {
        self.motor.total_mass_kg - (self.motor.propellant_mass_kg - self.propellant_mass_kg(time_s))
    }
}

/// Largest difference between a file's per-point propellant masses and the impulse-based
/// mass of `model` at those points, kg; `None` without per-point masses.
///
/// ```
/// use thrust_interp::{AnyThrust, ModelKind, point_mass_difference_kg};
/// let text = r#"<engine code="B6" mfg="Estes" dia="18." len="70." initWt="18" propWt="6"><data>
///   <eng-data t="0." f="10." m="6."/><eng-data t="1." f="10." m="2."/><eng-data t="1." f="0." m="0."/>
///   </data></engine>"#;
/// let motor = &thrust_parser::read_rse(text)?[0].value;
/// let model = AnyThrust::new(motor, ModelKind::Linear)?;
/// // At 1 s the impulse says 0 g left, the file 2 g.
/// assert!((point_mass_difference_kg(motor, &model).unwrap() - 0.002).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn point_mass_difference_kg(motor: &Motor, model: &AnyThrust) -> Option<f64> {
    motor.has_point_masses().then(|| {
        motor
            .points
            .iter()
            .map(|p| {
                let by_impulse = propellant_mass_kg(model, motor.propellant_mass_kg, p.time_s);
                (p.propellant_mass_kg.unwrap_or(0.0) - by_impulse).abs()
            })
            .fold(0.0, f64::max)
    })
}
