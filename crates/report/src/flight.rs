//! The flight report: what `thrust sim --format json` prints, as a type (serde), built from
//! a [`Scenario`] and its [`Flight`]; its text, CSV and plots render from it.

use crate::{Panel, ReportError, Series, SeriesStyle, Units, plot_curves, plot_panels};
use serde::Serialize;
use thrust_design::{PropulsionSpec, Scenario, ScenarioError};
use thrust_parser::Diagnostic;
use thrust_sim::{
    Body, Comparison, EventKind, Flight, FlightLog, FlightModel, G0_MPS2, GravityModel, Guidance,
    Stop,
};

/// The motor flown (a one-motor rocket's, or the first stage's).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotorInput {
    /// Designation.
    pub designation: String,
    /// Manufacturer.
    pub manufacturer: String,
    /// The file it came from (`bundled:NAME` for a bundled one).
    pub source: String,
}

/// What drives a stage, as flown.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum PropulsionInput {
    /// Solid motors.
    Motor {
        /// How many, lit together.
        count: u32,
        /// The motor's designation.
        designation: Option<String>,
        /// Its manufacturer.
        manufacturer: Option<String>,
        /// Its file.
        source: Option<String>,
        /// `linear`, `spline`, `quartic`.
        thrust_model: String,
        /// The ejection delay, s.
        delay_s: Option<f64>,
    },
    /// A liquid engine.
    Liquid {
        /// Full-throttle mass flow, kg/s.
        mass_flow_kgps: f64,
        /// Sea-level Isp, s.
        isp_sea_level_s: f64,
        /// Vacuum Isp, s.
        isp_vacuum_s: f64,
        /// `[time_s, fraction]` points.
        throttle: Vec<[f64; 2]>,
        /// Propellant loaded, kg.
        propellant_kg: f64,
        /// Kept back, kg.
        landing_reserve_kg: f64,
    },
}

/// One stage as flown.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StageInput {
    /// Its name.
    pub name: String,
    /// Dry mass, kg.
    pub dry_mass_kg: f64,
    /// Reference area, m².
    pub reference_area_m2: f64,
    /// Motors, engine, or null.
    pub propulsion: Option<PropulsionInput>,
    /// When it drops: `burnout` (then `separation_delay_s`) or `apogee`.
    pub separation: &'static str,
    /// After its burnout, s.
    pub separation_delay_s: f64,
    /// After the stage below drops, s.
    pub ignition_delay_s: f64,
}

/// Where the thrust points off the rail.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "mode")]
pub enum GuidanceInput {
    /// Along the air-relative velocity.
    #[serde(rename = "gravity-turn")]
    GravityTurn,
    /// A pitch programme.
    #[serde(rename = "pitch-programme")]
    PitchProgramme {
        /// Before the turn, deg.
        initial_pitch_deg: f64,
        /// Start of the turn, s.
        start_s: f64,
        /// After the turn, deg.
        final_pitch_deg: f64,
        /// End of the turn, s.
        end_s: f64,
    },
}

/// The inputs the flight resolved.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Inputs {
    /// The motor flown.
    pub motor: Option<MotorInput>,
    /// Its delay, s.
    pub delay_s: Option<f64>,
    /// Which rule gave the delay.
    pub delay_from: Option<&'static str>,
    /// A one-motor rocket's thrust model.
    pub thrust_model: Option<String>,
    /// Every stage.
    pub stages: Vec<StageInput>,
    /// Thrust direction.
    pub guidance: GuidanceInput,
    /// `1dof` or `3dof`.
    pub flight_model: FlightModel,
    /// `euler`, `rk4`, `dp45`.
    pub integrator: String,
    /// Step, s.
    pub dt_s: f64,
    /// Relative tolerance.
    pub rtol: f64,
    /// Absolute tolerance.
    pub atol: f64,
    /// `apogee` or `landing`.
    pub stop: &'static str,
    /// `earth`, `moon`, `mars`.
    pub body: String,
    /// The atmosphere's name.
    pub atmosphere: String,
    /// `constant` or `inverse-square`.
    pub gravity: &'static str,
    /// Site above sea level, m.
    pub site_altitude_m: f64,
    /// The rail's length, m.
    pub rail_length_m: f64,
    /// Rail angle above the horizon, deg.
    pub elevation_deg: f64,
    /// Launch azimuth, deg.
    pub heading_deg: f64,
}

/// Integrator bookkeeping (not a result).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stats {
    /// Steps kept.
    pub accepted_steps: u64,
    /// Steps refused.
    pub rejected_steps: u64,
    /// Derivative evaluations.
    pub evaluations: u64,
}

/// The flight held against a log (`--compare`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparisonReport {
    /// The log file.
    pub log: String,
    /// Its time column.
    pub time_column: String,
    /// Its altitude column.
    pub altitude_column: String,
    /// `m` or `ft`.
    pub altitude_unit: &'static str,
    /// The figures.
    #[serde(flatten)]
    pub comparison: Comparison,
    /// The log, aligned (time on the flight's clock, height above the pad), for the plot.
    #[serde(skip)]
    pub logged: Vec<(f64, f64)>,
}

/// Apogee and landing east and north of the pad, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Positions {
    /// Apogee, east of the pad, m.
    pub apogee_east_m: f64,
    /// Apogee, north of the pad, m.
    pub apogee_north_m: f64,
    /// Landing, east of the pad, m.
    pub landing_east_m: f64,
    /// Landing, north of the pad, m.
    pub landing_north_m: f64,
}

/// `thrust sim --format json`: every figure of the flight, its events, its spent stages, the
/// inputs it resolved and the warnings (heights above the site unless `_asl_m`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FlightReport {
    /// The rocket's name.
    pub name: Option<String>,
    /// Apogee above sea level, m.
    pub apogee_asl_m: f64,
    /// The delay flown, s.
    pub delay_s: Option<f64>,
    /// Delay minus optimum, s.
    pub delay_error_s: Option<f64>,
    /// The flight's figures (apogee, maxima, burnout, landing, drift), its events and its
    /// spent stages; with its recorded samples, which are not serialised.
    #[serde(flatten)]
    pub flight: Flight,
    /// What the flight resolved.
    pub inputs: Inputs,
    /// Step counts.
    pub stats: Stats,
    /// What a rocketeer should know: `{code, severity, message, line, column}` each.
    #[serde(serialize_with = "crate::serialize_diagnostics")]
    pub warnings: Vec<Diagnostic>,
    /// The static margins (a rocket described by parts; null otherwise).
    pub stability: Option<thrust_design::Stability>,
    /// Where apogee and landing were, east and north of the pad (6-DOF), m.
    #[serde(flatten)]
    pub positions: Option<Positions>,
    /// An OpenRocket design flown with `--simulation`: OpenRocket's stored results beside ours.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub openrocket: Option<crate::OpenRocketComparison>,
    /// The log comparison, with `--compare`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub comparison: Option<ComparisonReport>,
    /// "Alpha on Estes C6" or "Launcher (2 stages)": titles of text and plots.
    #[serde(skip)]
    pub label: String,
    /// The body flown from (for the specific energy of the plots).
    #[serde(skip)]
    pub body: Body,
    /// The stability margin from lift-off to apogee (rockets described by parts, recorded
    /// flights): `(time_s, margin_cal)`, for the plot.
    #[serde(skip)]
    pub stability_series: Option<Vec<(f64, f64)>>,
}

/// A flight's recorded samples as columns (the CSV's, named the same), NaN where the CSV
/// leaves a cell empty (no Mach number in vacuum, no attitude under a canopy).
#[derive(Debug, Clone, PartialEq)]
pub struct SampleColumns {
    /// Each column's name, as the CSV's header gives it.
    pub names: Vec<&'static str>,
    /// Each column's values, one per row.
    pub values: Vec<Vec<f64>>,
}

impl SampleColumns {
    /// The rows' count.
    pub fn rows(&self) -> usize {
        self.values.first().map_or(0, Vec::len)
    }
}

const SAMPLE_COLUMNS: [&str; 13] = [
    "t_s",
    "altitude_m",
    "speed_mps",
    "acceleration_mps2",
    "mass_kg",
    "thrust_n",
    "drag_n",
    "mach",
    "dynamic_pressure_pa",
    "downrange_m",
    "horizontal_velocity_mps",
    "vertical_velocity_mps",
    "crossrange_m",
];

const ATTITUDE_COLUMNS: [&str; 6] = [
    "angle_of_attack_deg",
    "pitch_deg",
    "yaw_deg",
    "roll_rate_degps",
    "pitch_rate_degps",
    "yaw_rate_degps",
];

impl FlightReport {
    /// Flies `scenario` (errors name `origin`) and reports the flight with its warnings: what
    /// `thrust sim` prints.
    pub fn fly(scenario: &Scenario, origin: &str) -> Result<FlightReport, ScenarioError> {
        let flight = scenario.fly_explained(origin)?;
        let warnings = thrust_design::flight_warnings(scenario, &flight);
        Ok(FlightReport::new(scenario, flight, warnings))
    }

    /// The report of `flight`, flown from `scenario`, with `warnings`.
    pub fn new(scenario: &Scenario, flight: Flight, warnings: Vec<Diagnostic>) -> FlightReport {
        let spec = &scenario.spec;
        let settings = &scenario.settings;
        let first = scenario.first_motor();
        // The delay that matters is the one whose charge opens the recovery (a sustainer's).
        let ejecting = scenario.ejection_motor();
        let delay_s = ejecting.and_then(|m| m.delay_s);
        let inputs = Inputs {
            motor: first.map(|m| MotorInput {
                designation: m.loaded.parsed.value.designation.clone(),
                manufacturer: m.loaded.parsed.value.manufacturer.clone(),
                source: m.loaded.origin.clone(),
            }),
            delay_s,
            delay_from: ejecting.map(|m| m.delay_reason),
            thrust_model: spec
                .single_motor()
                .map(|m| m.thrust_model.name().to_string()),
            stages: stage_inputs(scenario),
            guidance: match spec.guidance {
                Guidance::GravityTurn => GuidanceInput::GravityTurn,
                Guidance::PitchProgram {
                    initial_deg,
                    start_s,
                    final_deg,
                    end_s,
                } => GuidanceInput::PitchProgramme {
                    initial_pitch_deg: initial_deg,
                    start_s,
                    final_pitch_deg: final_deg,
                    end_s,
                },
            },
            flight_model: spec.flight_model,
            integrator: settings.method.to_string(),
            dt_s: settings.dt_s,
            rtol: settings.rtol,
            atol: settings.atol,
            stop: match settings.stop {
                Stop::Apogee => "apogee",
                Stop::Landing => "landing",
            },
            body: spec.body.name().to_string(),
            atmosphere: spec.atmosphere.name().to_string(),
            gravity: match spec.gravity {
                GravityModel::Constant => "constant",
                GravityModel::InverseSquare => "inverse-square",
                GravityModel::FreeAir => "latitude",
            },
            site_altitude_m: spec.site_altitude_m,
            rail_length_m: spec.rail_length_m,
            elevation_deg: spec.elevation_deg,
            heading_deg: spec.heading_deg,
        };
        FlightReport {
            name: spec.name.clone(),
            apogee_asl_m: flight.apogee_m + spec.site_altitude_m,
            delay_s,
            delay_error_s: delay_s.map(|d| d - flight.optimal_delay_s),
            inputs,
            stats: Stats {
                accepted_steps: flight.stats.accepted,
                rejected_steps: flight.stats.rejected,
                evaluations: flight.stats.evaluations,
            },
            warnings,
            stability: thrust_design::stability(scenario, &flight),
            positions: (spec.flight_model == FlightModel::SixDof).then(|| {
                let east_north = |down: f64, cross: f64| {
                    thrust_design::east_north_m(down, cross, spec.heading_deg)
                };
                let apogee = east_north(flight.apogee_downrange_m, flight.apogee_crossrange_m);
                let landing = east_north(flight.downrange_m, flight.crossrange_m);
                Positions {
                    apogee_east_m: apogee.0,
                    apogee_north_m: apogee.1,
                    landing_east_m: landing.0,
                    landing_north_m: landing.1,
                }
            }),
            openrocket: scenario.openrocket.as_ref().and_then(|run| {
                run.stored
                    .as_ref()
                    .map(|stored| crate::OpenRocketComparison::new(run.simulation, stored, &flight))
            }),
            comparison: None,
            label: vehicle_label(scenario),
            body: scenario.environment.body,
            stability_series: thrust_design::stability_series(scenario, &flight, 200),
            flight,
        }
    }

    /// Holds the flight against `log` (read from `file`), shifted by `offset_s` or aligned at
    /// lift-off.
    pub fn compare_with(
        &mut self,
        log: &FlightLog,
        file: &str,
        offset_s: Option<f64>,
    ) -> Result<(), thrust_sim::DataError> {
        let comparison = thrust_sim::compare_flight(&self.flight, log, offset_s)?;
        let implausible = thrust_sim::log_plausibility(&comparison, log);
        for note in log.notes.iter().chain(&implausible) {
            let mut finding = note.clone();
            finding.message = format!("{file}: {}", note.message);
            self.warnings.push(finding);
        }
        let logged = log
            .times_s
            .iter()
            .zip(&log.altitudes_m)
            .map(|(t, h)| (t + comparison.offset_s, *h))
            .filter(|(t, _)| *t >= 0.0)
            .collect();
        self.comparison = Some(ComparisonReport {
            log: file.to_string(),
            time_column: log.time_column.clone(),
            altitude_column: log.altitude_column.clone(),
            altitude_unit: log.altitude_unit,
            comparison,
            logged,
        });
        Ok(())
    }

    /// The JSON text of `thrust sim --format json` (keys in alphabetical order).
    pub fn json(&self) -> Result<String, ReportError> {
        let value = serde_json::to_value(self).map_err(|e| ReportError::Table(e.to_string()))?;
        serde_json::to_string_pretty(&value).map_err(|e| ReportError::Table(e.to_string()))
    }

    /// The simulated altitude and the log's on one plot; `None` without a comparison.
    pub fn comparison_plot(&self) -> Option<Result<String, ReportError>> {
        let compared = self.comparison.as_ref()?;
        let simulated: Vec<(f64, f64)> = self
            .flight
            .resample(0.05)
            .iter()
            .map(|s| (s.t_s, s.altitude_m))
            .collect();
        let series = [
            Series {
                label: "thrust sim".into(),
                points: simulated,
                style: SeriesStyle::Line,
            },
            Series {
                label: format!("log ({})", compared.altitude_column),
                points: compared.logged.clone(),
                style: SeriesStyle::Line,
            },
        ];
        let c = &compared.comparison;
        let title = format!(
            "{}: apogee {:.1} m simulated, {:.1} m measured ({:+.2} %)",
            self.name.as_deref().unwrap_or("rocket"),
            c.simulated_apogee_m,
            c.measured_apogee_m,
            c.apogee_difference_percent
        );
        Some(plot_curves(
            &title,
            "time (s)",
            "altitude above the pad (m)",
            &series,
            &[],
            None,
        ))
    }

    /// The flight for a terminal: summary lines, the spent stages, the events, the warnings
    /// and the log comparison.
    pub fn text(&self, units: Units) -> String {
        let (flight, inputs) = (&self.flight, &self.inputs);
        let (length, length_unit, speed_unit) = match units {
            Units::Si => (1.0, "m", "m/s"),
            Units::Imperial => (1.0 / 0.3048, "ft", "ft/s"),
        };
        let l = |m: f64| format!("{} {length_unit}", crate::fixed(m * length, 1));
        let v = |mps: f64| format!("{} {speed_unit}", crate::fixed(mps * length, 1));
        let option =
            |value: Option<f64>, f: &dyn Fn(f64) -> String| value.map_or("none".to_string(), f);
        let mut text = format!(
            "{}  [{} model, {} {}, {}]\n",
            self.label,
            inputs.thrust_model.as_deref().unwrap_or("per-stage"),
            inputs.flight_model.name(),
            inputs.integrator,
            inputs.atmosphere,
        );
        text.push_str(&format!(
            "  apogee         {} at {:.2} s\n",
            l(flight.apogee_m),
            flight.apogee_time_s
        ));
        text.push_str(&format!(
            "  max speed      {} (Mach {}), max acceleration {:.1} {}/s² ({:.1} g)\n",
            v(flight.max_speed_mps),
            flight.max_mach.map_or("n/a".into(), |m| format!("{m:.3}")),
            flight.max_acceleration_mps2 * length,
            length_unit,
            flight.max_acceleration_mps2 / G0_MPS2
        ));
        text.push_str(&match units {
            Units::Si => format!("  max q          {:.0} Pa\n", flight.max_q_pa),
            Units::Imperial => format!(
                "  max q          {:.2} psi\n",
                flight.max_q_pa / PASCALS_PER_PSI
            ),
        });
        text.push_str(&format!(
            "  rail exit      {}\n",
            option(flight.rail_exit_speed_mps, &v)
        ));
        text.push_str(&format!(
            "  burnout        {:.3} s\n",
            flight.burnout_time_s
        ));
        if let (Some(h), Some(speed), Some(gamma)) = (
            flight.burnout_altitude_m,
            flight.burnout_speed_mps,
            flight.burnout_flight_path_deg,
        ) && inputs.flight_model == FlightModel::ThreeDof
        {
            text.push_str(&format!(
                "  at burnout     {} altitude, {}, flight path {gamma:.1}°, energy {:.3} MJ/kg\n",
                l(h),
                v(speed),
                flight.specific_energy_jpkg.unwrap_or(f64::NAN) / 1e6
            ));
            text.push_str(&format!(
                "  max q at       {:.1} s; downrange {}\n",
                flight.max_q_time_s,
                l(flight.downrange_m)
            ));
        }
        let delay = match (&inputs.motor, inputs.delay_s, inputs.delay_from) {
            (Some(_), Some(d), Some(reason)) => format!(
                "{d} s ({reason}), {:+.2} s from the optimum",
                d - flight.optimal_delay_s
            ),
            (Some(_), _, Some(reason)) => format!("none ({reason})"),
            _ => "none (no motor)".into(),
        };
        text.push_str(&format!(
            "  optimum delay  {:.2} s; chosen {delay}\n",
            flight.optimal_delay_s
        ));
        if let Some(t) = flight.landing_time_s {
            text.push_str(&format!(
                "  landing        at {t:.1} s, {}; max descent {}\n",
                option(flight.landing_speed_mps, &v),
                option(flight.max_descent_speed_mps, &v)
            ));
            text.push_str(&format!(
                "  drift          {} ({} downrange, {} crossrange)\n",
                l(flight.landing_distance_m),
                l(flight.downrange_m),
                l(flight.crossrange_m)
            ));
        }
        for stage in &flight.stages {
            text.push_str(&format!(
                "  stage {:<9} dropped at {:.1} s, apogee {}, {}\n",
                stage.name,
                stage.separation_time_s,
                l(stage.apogee_m),
                match (stage.landing_time_s, stage.landing_speed_mps) {
                    (Some(t), Some(speed)) => format!(
                        "lands at {t:.1} s, {}, {} from the pad ({} downrange, {} crossrange)",
                        v(speed),
                        l(stage.downrange_m.hypot(stage.crossrange_m)),
                        l(stage.downrange_m),
                        l(stage.crossrange_m)
                    ),
                    _ => "not landed by the time guard".into(),
                }
            ));
        }
        text.push_str("  events:\n");
        let names: Vec<String> = flight
            .events
            .iter()
            .map(|e| match &e.device {
                Some(device) => format!("{} ({device})", e.kind.name()),
                None => e.kind.name().to_string(),
            })
            .collect();
        // One column as wide as the longest name, so that the numbers line up.
        let width = names.iter().map(|n| n.chars().count()).max().unwrap_or(0);
        for (e, name) in flight.events.iter().zip(&names) {
            text.push_str(&format!(
                "    {:>9.3} s  {name:<width$} {:>10}  {:>10}\n",
                e.time_s,
                l(e.altitude_m),
                v(e.speed_mps)
            ));
        }
        for warning in &self.warnings {
            text.push_str(&format!("  {}\n", crate::diagnostic_line(None, warning)));
        }
        if let Some(comparison) = &self.comparison {
            text.push_str(&comparison_text(&comparison.comparison));
        }
        if let Some(openrocket) = &self.openrocket {
            text.push_str(&openrocket.text());
        }
        text
    }

    /// The recorded flight at `step_s` intervals (and every event) as CSV: `t_s`,
    /// `altitude_m`, `speed_mps`, `acceleration_mps2` (vertical in 3-DOF, where
    /// `max_acceleration_mps2` is along the path), mass, thrust, drag, Mach, q, downrange and
    /// the two velocity components; a 6-DOF flight adds the angle of attack, the axis' pitch
    /// (elevation) and yaw (azimuth from north), and the roll, pitch and yaw rates (empty
    /// under a canopy). Empty but for the header unless flown with `record`.
    pub fn csv(&self, step_s: f64) -> String {
        let columns = self.sample_columns(step_s);
        let mut text = columns.names.join(",");
        text.push('\n');
        for row in 0..columns.rows() {
            for (i, column) in columns.values.iter().enumerate() {
                if i > 0 {
                    text.push(',');
                }
                if !column[row].is_nan() {
                    text.push_str(&column[row].to_string());
                }
            }
            text.push('\n');
        }
        text
    }

    /// The samples every `step_s` (and at every event) as the CSV's columns: what
    /// [`FlightReport::csv`] writes and the Python package's `Flight.samples` holds.
    pub fn sample_columns(&self, step_s: f64) -> SampleColumns {
        let flight = &self.flight;
        let six_dof = flight.samples.iter().any(|s| s.attitude.is_some());
        let mut names = SAMPLE_COLUMNS.to_vec();
        if six_dof {
            names.extend(ATTITUDE_COLUMNS);
        }
        let samples = flight.resample(step_s);
        let mut values = vec![Vec::with_capacity(samples.len()); names.len()];
        for s in &samples {
            let mut row = vec![
                s.t_s,
                s.altitude_m,
                s.horizontal_velocity_mps.hypot(s.vertical_velocity_mps),
                s.acceleration_mps2,
                s.mass_kg,
                s.thrust_n,
                s.drag_n,
                s.mach.unwrap_or(f64::NAN),
                s.dynamic_pressure_pa,
                s.downrange_m,
                s.horizontal_velocity_mps,
                s.vertical_velocity_mps,
                s.crossrange_m,
            ];
            if six_dof {
                match s.attitude {
                    None => row.extend([f64::NAN; 6]),
                    Some(a) => row.extend([
                        a.angle_of_attack_deg().unwrap_or(f64::NAN),
                        a.pitch_deg(),
                        a.yaw_deg(),
                        a.roll_rate_degps(),
                        a.pitch_rate_degps(),
                        a.yaw_rate_degps(),
                    ]),
                }
            }
            for (column, value) in values.iter_mut().zip(row) {
                column.push(value);
            }
        }
        SampleColumns { names, values }
    }

    /// True for a launch vehicle (10 kg or more at lift-off and an apogee of 10 km or more):
    /// its plot keeps the orbital panels (tonnes, kilometres, specific energy).
    pub fn is_launch_vehicle(&self) -> bool {
        let liftoff_mass_kg = self.flight.samples.first().map_or(0.0, |s| s.mass_kg);
        liftoff_mass_kg >= HOBBY_MAX_MASS_KG && self.flight.apogee_m >= HOBBY_MAX_APOGEE_M
    }

    /// Stacked panels against time with the events marked. A hobby rocket (under 10 kg or
    /// below 10 km) gets altitude, speed and acceleration, Mach when it passes 0.3, its mass
    /// in g or kg, the ground track (downrange and crossrange) when it drifts, the stability
    /// margin when it is described by parts, and in 6-DOF the angle of attack, the pitch of
    /// its axis beside the flight path's and its roll rate when it spins; a launch vehicle
    /// gets altitude, speed, Mach, downrange, flight-path angle, mass, q and specific energy.
    pub fn plot(&self) -> Result<String, ReportError> {
        let flight = &self.flight;
        // About 2,000 points per curve: 10 ms for a model rocket, coarser for a long flight.
        let duration_s = flight.samples.last().map_or(0.0, |s| s.t_s);
        let samples = flight.resample((duration_s / 2000.0).max(0.01));
        let series = |label: &str, f: &dyn Fn(&thrust_sim::Sample) -> f64| Series {
            label: label.into(),
            points: samples.iter().map(|s| (s.t_s, f(s))).collect(),
            style: SeriesStyle::Line,
        };
        let panel = |y_label: &str, series: Vec<Series>| Panel {
            y_label: y_label.into(),
            series,
        };
        // Only the instants that have an attitude (a 6-DOF flight off its canopies).
        let attitude_series =
            |label: &str, f: &dyn Fn(&thrust_sim::Attitude) -> Option<f64>| Series {
                label: label.into(),
                points: samples
                    .iter()
                    .filter_map(|s| s.attitude.and_then(|a| f(&a)).map(|y| (s.t_s, y)))
                    .collect(),
                style: SeriesStyle::Line,
            };
        let path_deg = |s: &thrust_sim::Sample| {
            if s.horizontal_velocity_mps == 0.0 && s.vertical_velocity_mps == 0.0 {
                90.0
            } else {
                s.vertical_velocity_mps
                    .atan2(s.horizontal_velocity_mps)
                    .to_degrees()
            }
        };
        let speed = || {
            panel(
                "speed (m/s)",
                vec![series("speed", &|s| {
                    s.horizontal_velocity_mps.hypot(s.vertical_velocity_mps)
                })],
            )
        };
        let max_mass_kg = samples.iter().map(|s| s.mass_kg).fold(0.0, f64::max);
        let panels = if self.is_launch_vehicle() {
            let (body, site) = (self.body, self.inputs.site_altitude_m);
            let (mass_label, mass_unit) = mass_unit(max_mass_kg);
            vec![
                panel(
                    "altitude (km)",
                    vec![series("altitude", &|s| s.altitude_m / 1e3)],
                ),
                speed(),
                panel("Mach", vec![series("Mach", &|s| s.mach.unwrap_or(0.0))]),
                panel(
                    "downrange (km)",
                    vec![series("downrange", &|s| s.downrange_m / 1e3)],
                ),
                panel(
                    "flight path (deg)",
                    vec![series("flight-path angle", &path_deg)],
                ),
                panel(
                    &format!("mass ({mass_label})"),
                    vec![series("mass", &|s| s.mass_kg / mass_unit)],
                ),
                panel(
                    "dynamic pressure (kPa)",
                    vec![series("q", &|s| s.dynamic_pressure_pa / 1e3)],
                ),
                panel(
                    "specific energy (MJ/kg)",
                    vec![series("v²/2 − μ/r", &|s| {
                        thrust_sim::specific_energy_jpkg(
                            body,
                            site + s.altitude_m,
                            s.horizontal_velocity_mps.hypot(s.vertical_velocity_mps),
                        ) / 1e6
                    })],
                ),
            ]
        } else {
            let (altitude_label, altitude_unit) = if flight.apogee_m >= HOBBY_MAX_APOGEE_M {
                ("altitude (km)", 1e3)
            } else {
                ("altitude (m)", 1.0)
            };
            let mut panels = vec![
                panel(
                    altitude_label,
                    vec![series("altitude", &|s| s.altitude_m / altitude_unit)],
                ),
                speed(),
                panel(
                    "acceleration (m/s²)",
                    vec![series("acceleration", &|s| s.acceleration_mps2)],
                ),
            ];
            if flight.max_mach.is_some_and(|m| m > 0.3) {
                panels.push(panel(
                    "Mach",
                    vec![series("Mach", &|s| s.mach.unwrap_or(0.0))],
                ));
            }
            let (mass_label, mass_unit) = mass_unit(max_mass_kg);
            panels.push(panel(
                &format!("mass ({mass_label})"),
                vec![series("mass", &|s| s.mass_kg / mass_unit)],
            ));
            let drift_m = samples
                .iter()
                .map(|s| s.downrange_m.abs().max(s.crossrange_m.abs()))
                .fold(0.0, f64::max);
            if drift_m > GROUND_TRACK_MIN_M {
                panels.push(panel(
                    "ground track (m)",
                    vec![
                        series("downrange", &|s| s.downrange_m),
                        series("crossrange (right)", &|s| s.crossrange_m),
                    ],
                ));
            }
            if let Some(margins) = &self.stability_series {
                panels.push(panel(
                    "stability margin (cal)",
                    vec![Series {
                        label: "margin".into(),
                        points: margins.clone(),
                        style: SeriesStyle::Line,
                    }],
                ));
            }
            if self.inputs.flight_model == FlightModel::SixDof {
                // A panel of a quantity that never moves from its value says nothing.
                let varies = |one: &Series| {
                    let (low, high) = one
                        .points
                        .iter()
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                            (lo.min(p.1), hi.max(p.1))
                        });
                    high - low > ATTITUDE_MIN_CHANGE
                };
                let angle = attitude_series("angle of attack", &|a| a.angle_of_attack_deg());
                if varies(&angle) {
                    panels.push(panel("angle of attack (deg)", vec![angle]));
                }
                let axis = attitude_series("axis", &|a| Some(a.pitch_deg()));
                if varies(&axis) {
                    let path = Series {
                        label: "flight path".into(),
                        points: samples
                            .iter()
                            .filter(|s| s.attitude.is_some())
                            .map(|s| (s.t_s, path_deg(s)))
                            .collect(),
                        style: SeriesStyle::Line,
                    };
                    panels.push(panel("pitch (deg)", vec![axis, path]));
                }
                let roll = attitude_series("roll rate", &|a| Some(a.roll_rate_degps()));
                if varies(&roll) {
                    panels.push(panel("roll rate (deg/s)", vec![roll]));
                }
            }
            panels
        };
        let markers: Vec<(f64, String)> = flight
            .events
            .iter()
            .filter(|e| !matches!(e.kind, EventKind::Ignition | EventKind::MaxQ))
            .map(|e| {
                let kind = e.kind.name().replace('_', " ");
                let label = e
                    .device
                    .as_ref()
                    .map_or(kind.clone(), |d| format!("{kind} {d}"));
                (e.time_s, label)
            })
            .collect();
        plot_panels(&self.label, "time (s)", &panels, &markers)
    }
}

/// Pascals in a pound per square inch.
pub const PASCALS_PER_PSI: f64 = 6894.757293168;

/// A rocket lighter than this at lift-off gets the hobby plot, kg.
pub const HOBBY_MAX_MASS_KG: f64 = 10.0;
/// A rocket whose apogee stays below this gets the hobby plot, m.
pub const HOBBY_MAX_APOGEE_M: f64 = 10_000.0;
/// A 6-DOF attitude panel is drawn when its quantity changes by more than this (deg or
/// deg/s).
const ATTITUDE_MIN_CHANGE: f64 = 0.05;
/// The hobby plot shows the ground track when the rocket drifts farther than this, m.
const GROUND_TRACK_MIN_M: f64 = 0.5;

/// The unit that keeps a mass's ticks readable: g below 1 kg, t from 1,000 kg.
fn mass_unit(max_mass_kg: f64) -> (&'static str, f64) {
    if max_mass_kg < 1.0 {
        ("g", 1e-3)
    } else if max_mass_kg < 1e3 {
        ("kg", 1.0)
    } else {
        ("t", 1e3)
    }
}

fn stage_inputs(scenario: &Scenario) -> Vec<StageInput> {
    scenario
        .spec
        .stages
        .iter()
        .zip(&scenario.motors)
        .map(|(stage, motor)| StageInput {
            name: stage.name.clone(),
            dry_mass_kg: stage.airframe.dry_mass_kg,
            reference_area_m2: stage.airframe.reference_area_m2,
            propulsion: match &stage.propulsion {
                PropulsionSpec::Unpowered => None,
                PropulsionSpec::Motors { motor: spec, count } => Some(PropulsionInput::Motor {
                    count: *count,
                    designation: motor
                        .as_ref()
                        .map(|m| m.loaded.parsed.value.designation.clone()),
                    manufacturer: motor
                        .as_ref()
                        .map(|m| m.loaded.parsed.value.manufacturer.clone()),
                    source: motor.as_ref().map(|m| m.loaded.origin.clone()),
                    thrust_model: spec.thrust_model.name().to_string(),
                    delay_s: motor.as_ref().and_then(|m| m.delay_s),
                }),
                PropulsionSpec::Liquid {
                    engine,
                    propellant_kg,
                    landing_reserve_kg,
                } => Some(PropulsionInput::Liquid {
                    mass_flow_kgps: engine.mass_flow_kgps,
                    isp_sea_level_s: engine.isp_sea_level_s,
                    isp_vacuum_s: engine.isp_vacuum_s,
                    throttle: engine.throttle.iter().map(|p| [p.0, p.1]).collect(),
                    propellant_kg: *propellant_kg,
                    landing_reserve_kg: *landing_reserve_kg,
                }),
            },
            separation: if stage.separates_at_apogee {
                "apogee"
            } else {
                "burnout"
            },
            separation_delay_s: stage.separation_delay_s,
            ignition_delay_s: stage.ignition_delay_s,
        })
        .collect()
}

/// "Alpha on Estes C6" or "Launcher (2 stages)".
/// "Alpha on Estes C6-5": the rocket's name (without the motor a name like "Alpha on C6-5"
/// states, which `--motor` may have replaced) and the motor flown with its delay.
fn vehicle_label(prepared: &Scenario) -> String {
    let name = prepared.spec.name.as_deref().unwrap_or("rocket");
    match (prepared.spec.single_motor(), prepared.first_motor()) {
        (Some(_), Some(flown)) => {
            let rocket = name.split(" on ").next().unwrap_or(name).trim();
            let motor = &flown.loaded.parsed.value;
            let delay = flown.delay_s.map_or(String::new(), |d| format!("-{d}"));
            format!(
                "{rocket} on {} {}{delay}",
                motor.manufacturer, motor.designation
            )
        }
        _ => {
            let count = prepared.stages.len();
            format!(
                "{name} ({count} stage{})",
                if count == 1 { "" } else { "s" }
            )
        }
    }
}

fn comparison_text(c: &Comparison) -> String {
    let speed = match c.measured_max_speed_mps {
        Some(measured) => format!(
            "; max speed {:.1} m/s simulated, {measured:.1} m/s logged",
            c.simulated_max_speed_mps
        ),
        None => String::new(),
    };
    format!(
        "  compared with the log: apogee {:.1} m simulated, {:.1} m measured ({:+.1} m, {:+.2} %); apogee at {:.2} s vs {:.2} s{speed}; ascent RMS {:.2} m over {} points (log shifted {:+.3} s: {})\n",
        c.simulated_apogee_m,
        c.measured_apogee_m,
        c.apogee_difference_m,
        c.apogee_difference_percent,
        c.simulated_apogee_time_s,
        c.measured_apogee_time_s,
        c.ascent_rms_m,
        c.compared_points,
        c.offset_s,
        c.alignment
    )
}
