//! A motor's summary: the JSON object of `thrust info` and its text form.

use serde_json::{Value, json};
use thrust_interp::{MotorStatistics, designation_warning};
use thrust_library::LoadedMotor;
use thrust_parser::{Motor, SelectedDelay, Warning};

/// Units for human-readable output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Units {
    /// SI: m, mm, kg, g, N, N·s.
    Si,
    /// ft, in, lb, oz, lbf, lbf·s.
    Imperial,
}

/// A motor with its statistics and every warning (reader's and designation check's).
pub struct Summary<'a> {
    pub loaded: &'a LoadedMotor,
    pub stats: MotorStatistics,
    pub warnings: Vec<Warning>,
}

impl<'a> Summary<'a> {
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
        thrust_report::motor_json(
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
                "  warning: {}\n",
                positioned(&self.loaded.origin, warning)
            ));
        }
        text
    }
}

/// `file:line:col: message`, or `file: message` without a position.
pub fn positioned(origin: &str, warning: &Warning) -> String {
    match warning.span {
        Some(span) => format!("{origin}:{span}: {}", warning.message),
        None => format!("{origin}: {}", warning.message),
    }
}
