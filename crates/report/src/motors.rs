//! Motors as a person reads them: one motor's summary (the JSON object of `thrust info`
//! and its text form) and the comparison of several (`thrust compare`, `thrust motors`):
//! tables, JSON and the overlaid thrust curves.

use crate::{Align, ReportError, Series, SeriesStyle, Span, Table, plot_curves};
use serde_json::{Value, json};
use thrust_interp::{AnyThrust, ModelKind, MotorStatistics, ThrustModel, designation_warning};
use thrust_library::LoadedMotor;
use thrust_parser::{Motor, SelectedDelay, Warning};

/// Units for human-readable output (JSON and CSV are always SI).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Units {
    /// SI: m, mm, kg, g, N, N·s.
    #[default]
    Si,
    /// ft, in, lb, oz, lbf, lbf·s.
    Imperial,
}

impl std::str::FromStr for Units {
    type Err = String;

    /// ```
    /// assert_eq!("imperial".parse(), Ok(thrust_report::Units::Imperial));
    /// assert!("cubits".parse::<thrust_report::Units>().is_err());
    /// ```
    fn from_str(text: &str) -> Result<Units, String> {
        match text.to_ascii_lowercase().as_str() {
            "si" => Ok(Units::Si),
            "imperial" => Ok(Units::Imperial),
            _ => Err(format!("unknown units \"{text}\"; use si or imperial")),
        }
    }
}

/// A motor with its statistics and every warning (reader's and designation check's).
pub struct Summary<'a> {
    /// The motor and where it came from.
    pub loaded: &'a LoadedMotor,
    /// Its statistics.
    pub stats: MotorStatistics,
    /// The reader's warnings and the designation check's.
    pub warnings: Vec<Warning>,
}

impl<'a> Summary<'a> {
    /// The summary of `loaded`.
    pub fn new(loaded: &'a LoadedMotor) -> Summary<'a> {
        let motor = &loaded.parsed.value;
        let stats = MotorStatistics::of(motor);
        let mut warnings = loaded.parsed.warnings.clone();
        if let Some(warning) = designation_warning(motor, &stats) {
            warnings.push(warning);
        }
        Summary {
            loaded,
            stats,
            warnings,
        }
    }

    fn motor(&self) -> &Motor {
        &self.loaded.parsed.value
    }

    /// The stable JSON object (SI units, units in every field name).
    pub fn to_json(&self) -> Value {
        let selected_delay = match self.loaded.delay {
            Some(SelectedDelay::Seconds(seconds)) => json!(seconds),
            Some(SelectedDelay::Plugged) => json!("plugged"),
            None => Value::Null,
        };
        crate::motor_json(
            self.motor(),
            &self.stats,
            &self.warnings,
            &self.loaded.origin,
            selected_delay,
        )
    }

    /// A few aligned lines for a terminal.
    pub fn to_text(&self, units: Units) -> String {
        let motor = self.motor();
        let s = &self.stats;
        let (length, small_mass, force, impulse) = match units {
            Units::Si => (
                format!(
                    "diameter {:.1} mm, length {:.1} mm",
                    motor.diameter_m * 1e3,
                    motor.length_m * 1e3
                ),
                (|kg: f64| format!("{:.1} g", kg * 1e3)) as fn(f64) -> String,
                (|n: f64| format!("{n:.2} N")) as fn(f64) -> String,
                format!("{:.2} N·s", s.total_impulse_ns),
            ),
            Units::Imperial => (
                format!(
                    "diameter {:.2} in, length {:.2} in",
                    motor.diameter_m / 0.0254,
                    motor.length_m / 0.0254
                ),
                (|kg: f64| format!("{:.2} oz", kg / 0.028349523125)) as fn(f64) -> String,
                (|n: f64| format!("{:.2} lbf", n / 4.4482216152605)) as fn(f64) -> String,
                format!("{:.2} lbf·s", s.total_impulse_ns / 4.4482216152605),
            ),
        };
        let delays = motor.delays.listed("plugged");
        let delays = if delays.is_empty() {
            "none listed".into()
        } else {
            delays
        };
        let selected = match self.loaded.delay {
            Some(SelectedDelay::Seconds(d)) => format!(" (selected: {d} s)"),
            Some(SelectedDelay::Plugged) => " (selected: plugged)".into(),
            None => String::new(),
        };
        let mut text = format!(
            "{} {}  [{}]\n  class          {} ({:.0}%), total impulse {impulse}\n  \
             average thrust {}, peak {} at {:.3} s\n  burn time      {:.3} s (5% of peak), \
             curve ends at {:.3} s\n  size           {length}\n  mass           propellant \
             {}, total {}\n  delays         {delays}{selected}\n  Isp            {}\n",
            motor.manufacturer,
            motor.designation,
            self.loaded.origin,
            s.impulse_class,
            s.class_percent,
            force(s.average_thrust_n),
            force(s.peak_thrust_n),
            s.peak_time_s,
            s.burn_time_s,
            motor.burn_end_s(),
            small_mass(motor.propellant_mass_kg),
            small_mass(motor.total_mass_kg),
            s.isp_s
                .map_or("unknown (no propellant mass)".into(), |isp| format!(
                    "{isp:.1} s"
                )),
        );
        for warning in &self.warnings {
            text.push_str(&format!(
                "  {}\n",
                crate::diagnostic_line(Some(&self.loaded.origin), &warning.into())
            ));
        }
        text
    }
}

/// Display headers of the comparison table.
const HEADERS: [&str; 16] = [
    "motor",
    "diameter (mm)",
    "length (mm)",
    "impulse (N·s)",
    "class",
    "avg thrust (N)",
    "peak thrust (N)",
    "burn time (s)",
    "Isp (s)",
    "propellant (g)",
    "total (g)",
    "delays (s)",
    "impulse ratio",
    "thrust ratio",
    "manufacturer",
    "source",
];

/// Columns of the comparison CSV (SI, units in the names).
const CSV_HEADERS: [&str; 17] = [
    "designation",
    "manufacturer",
    "diameter_mm",
    "length_mm",
    "total_impulse_ns",
    "impulse_class",
    "class_percent",
    "average_thrust_n",
    "peak_thrust_n",
    "burn_time_s",
    "isp_s",
    "propellant_mass_kg",
    "total_mass_kg",
    "delays_s",
    "total_impulse_ratio",
    "average_thrust_ratio",
    "source",
];

/// Each motor's total impulse and average thrust over the first motor's (NaN where the
/// first has none).
fn ratios(summaries: &[Summary<'_>]) -> Vec<(f64, f64)> {
    let (impulse0, thrust0) = summaries.first().map_or((1.0, 1.0), |s| {
        (s.stats.total_impulse_ns, s.stats.average_thrust_n)
    });
    let ratio = |value: f64, reference: f64| {
        if reference > 0.0 {
            value / reference
        } else {
            f64::NAN
        }
    };
    summaries
        .iter()
        .map(|s| {
            (
                ratio(s.stats.total_impulse_ns, impulse0),
                ratio(s.stats.average_thrust_n, thrust0),
            )
        })
        .collect()
}

/// The comparison as a person reads it (text, Markdown, HTML): one row per motor.
pub fn comparison_table(summaries: &[Summary<'_>]) -> Table {
    let mut table = Table::new(&HEADERS);
    for (s, (impulse_ratio, thrust_ratio)) in summaries.iter().zip(ratios(summaries)) {
        let motor = &s.loaded.parsed.value;
        let delays = motor.delays.listed("P");
        table.push(vec![
            motor.designation.clone(),
            format!("{:.1}", motor.diameter_m * 1000.0),
            format!("{:.1}", motor.length_m * 1000.0),
            format!("{:.2}", s.stats.total_impulse_ns),
            format!("{} {:.0}%", s.stats.impulse_class, s.stats.class_percent),
            format!("{:.2}", s.stats.average_thrust_n),
            format!("{:.2}", s.stats.peak_thrust_n),
            format!("{:.3}", s.stats.burn_time_s),
            s.stats.isp_s.map_or("—".into(), |i| format!("{i:.1}")),
            format!("{:.1}", motor.propellant_mass_kg * 1000.0),
            format!("{:.1}", motor.total_mass_kg * 1000.0),
            if delays.is_empty() {
                "—".into()
            } else {
                delays
            },
            format!("{impulse_ratio:.3}"),
            format!("{thrust_ratio:.3}"),
            motor.manufacturer.clone(),
            s.loaded.origin.clone(),
        ]);
    }
    table
}

/// The comparison as data (CSV): SI values at full precision.
pub fn comparison_values(summaries: &[Summary<'_>]) -> Table {
    let mut table = Table::new(&CSV_HEADERS);
    for (s, (impulse_ratio, thrust_ratio)) in summaries.iter().zip(ratios(summaries)) {
        let motor = &s.loaded.parsed.value;
        table.push(vec![
            motor.designation.clone(),
            motor.manufacturer.clone(),
            (motor.diameter_m * 1000.0).to_string(),
            (motor.length_m * 1000.0).to_string(),
            s.stats.total_impulse_ns.to_string(),
            s.stats.impulse_class.to_string(),
            s.stats.class_percent.to_string(),
            s.stats.average_thrust_n.to_string(),
            s.stats.peak_thrust_n.to_string(),
            s.stats.burn_time_s.to_string(),
            s.stats.isp_s.map(|i| i.to_string()).unwrap_or_default(),
            motor.propellant_mass_kg.to_string(),
            motor.total_mass_kg.to_string(),
            motor.delays.listed("P"),
            impulse_ratio.to_string(),
            thrust_ratio.to_string(),
            s.loaded.origin.clone(),
        ]);
    }
    table
}

/// The comparison as JSON: `info`'s objects, each with its `relative` ratios.
pub fn comparison_json(summaries: &[Summary<'_>]) -> Value {
    Value::Array(
        summaries
            .iter()
            .zip(ratios(summaries))
            .map(|(s, (impulse_ratio, thrust_ratio))| {
                let mut object = s.to_json();
                if let Some(map) = object.as_object_mut() {
                    map.insert(
                        "relative".into(),
                        json!({
                            "total_impulse_ratio": impulse_ratio,
                            "average_thrust_ratio": thrust_ratio,
                        }),
                    );
                }
                object
            })
            .collect(),
    )
}

/// The thrust curves overlaid (each model sampled at 1,001 points), with the 5 %-of-peak
/// burn windows for up to four motors.
pub fn comparison_plot(summaries: &[Summary<'_>], kind: ModelKind) -> Result<String, ReportError> {
    let mut series = Vec::new();
    let mut spans = Vec::new();
    for s in summaries {
        let motor = &s.loaded.parsed.value;
        let model = AnyThrust::new(motor, kind)
            .map_err(|e| ReportError::Model(format!("{}: {e}", s.loaded.origin)))?;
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
    // Beyond a dozen the windows' bars would squeeze the curves: the plot says so.
    let note = if spans.len() > MAX_BURN_WINDOWS {
        spans.clear();
        format!(
            "burn windows not drawn for {} motors (at most {MAX_BURN_WINDOWS})",
            summaries.len()
        )
    } else {
        "bars along the top: burn windows (5 % of peak thrust)".into()
    };
    plot_curves(
        &title,
        "time (s)",
        "thrust (N)",
        &series,
        &spans,
        Some(&note),
    )
}

/// The most motors whose burn windows a comparison plot draws.
pub const MAX_BURN_WINDOWS: usize = 12;

/// Which library motors `thrust motors` (and the page's picker) lists: those in the class
/// range, of the diameter (within 0.5 mm) and of the manufacturer (or one of its aliases)
/// given.
#[derive(Debug, Clone, Copy, Default)]
pub struct MotorFilter<'a> {
    /// Lowest and highest impulse class.
    pub classes: Option<(thrust_interp::ImpulseClass, thrust_interp::ImpulseClass)>,
    /// Diameter, mm.
    pub diameter_mm: Option<f64>,
    /// Manufacturer.
    pub manufacturer: Option<&'a str>,
}

impl MotorFilter<'_> {
    /// True when `motor` passes the filters its file gives (manufacturer and diameter): the
    /// cheap test, before its statistics are computed for [`MotorFilter::keeps`].
    pub fn fits(&self, motor: &thrust_parser::Motor) -> bool {
        (self.manufacturer)
            .is_none_or(|wanted| thrust_parser::manufacturer_matches(wanted, &motor.manufacturer))
            && (self.diameter_mm).is_none_or(|d| (motor.diameter_m * 1000.0 - d).abs() <= 0.5)
    }

    /// True when `summary`'s motor passes every filter given.
    pub fn keeps(&self, summary: &Summary<'_>) -> bool {
        let class = summary.stats.impulse_class;
        self.fits(summary.motor())
            && (self.classes).is_none_or(|(low, high)| class >= low && class <= high)
    }
}

/// One self-contained page: the comparison table (numbers right-aligned) and the plot.
pub fn comparison_html(
    title: &str,
    summaries: &[Summary<'_>],
    kind: ModelKind,
) -> Result<String, ReportError> {
    let mut align = vec![Align::Right; HEADERS.len()];
    align[0] = Align::Left;
    align[HEADERS.len() - 2] = Align::Left;
    align[HEADERS.len() - 1] = Align::Left;
    let table = comparison_table(summaries).aligned(&align);
    Ok(crate::html_page(
        title,
        &format!("{}{}", table.html(), comparison_plot(summaries, kind)?),
    ))
}
