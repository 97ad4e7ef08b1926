//! A rocket file made ready to fly: its motors found (through a [`MotorResolver`]) with
//! their as-weighed masses and ejection delays by the rocket-file rules, the integrator
//! overrides applied, the flight model chosen; and the warnings a rocketeer should see
//! about the flight it gave.

use crate::{
    MotorSource, MotorSpec, PropulsionSpec, RocketFileError, RocketSpec, read_rocket_file_in,
};
use std::borrow::Cow;
use std::path::Path;
use thrust_interp::AnyThrust;
use thrust_library::{LoadedMotor, MotorResolver};
use thrust_parser::{SelectedDelay, manufacturer_matches};
use thrust_sim::{
    Deploy, Environment, Flight, FlightModel, Guidance, Launch, Method, Propulsion, RecoveryDevice,
    Settings, SimError, Stage, StagePropulsion, Vehicle, fly, fly_planar,
};

/// Why a rocket file cannot be made ready to fly.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// A problem in the rocket file, with its position.
    #[error("{origin}:{error}")]
    RocketFile {
        /// The file.
        origin: String,
        /// The problem.
        error: RocketFileError,
    },
    /// A motor, delay or override that cannot be used (the message says why and how).
    #[error("{0}")]
    Invalid(String),
}

fn invalid(message: String) -> ScenarioError {
    ScenarioError::Invalid(message)
}

/// What a caller changes in a rocket file before flying it.
pub struct Overrides<'a> {
    /// Another motor for a one-motor rocket (`--motor`).
    pub motor: Option<&'a str>,
    /// Another integrator, by name.
    pub integrator: Option<&'a str>,
    /// Another step, s.
    pub dt_s: Option<f64>,
    /// Another relative tolerance.
    pub rtol: Option<f64>,
    /// Where motor arguments are looked up.
    pub resolver: &'a dyn MotorResolver,
    /// An OpenRocket design's stored simulation to take (1-based index or name).
    pub simulation: Option<&'a str>,
}

impl<'a> Overrides<'a> {
    /// Nothing changed; motors looked up through `resolver`.
    pub fn new(resolver: &'a dyn MotorResolver) -> Overrides<'a> {
        Overrides {
            motor: None,
            integrator: None,
            dt_s: None,
            rtol: None,
            resolver,
            simulation: None,
        }
    }

    /// The same with an OpenRocket design's stored simulation picked.
    pub fn simulation(self, simulation: Option<&'a str>) -> Overrides<'a> {
        Overrides { simulation, ..self }
    }
}

/// A stage's motor as found: the file it came from and where its delay came from.
pub struct StageMotor {
    /// The motor and the file it came from.
    pub loaded: LoadedMotor,
    /// Its ejection delay, s.
    pub delay_s: Option<f64>,
    /// Which rule gave the delay.
    pub delay_reason: &'static str,
}

/// A rocket file read, its motors found, ready to fly.
pub struct Scenario {
    /// The rocket file, checked.
    pub spec: RocketSpec,
    /// The motor of each stage that has motors, by stage.
    pub motors: Vec<Option<StageMotor>>,
    /// The stages with their propulsion.
    pub stages: Vec<Stage>,
    /// Where it flies.
    pub environment: Environment,
    /// The rail.
    pub launch: Launch,
    /// The integrator and when to stop.
    pub settings: Settings,
    /// For an OpenRocket design flown with `--simulation`: that simulation and what
    /// OpenRocket stored of it.
    pub openrocket: Option<OpenRocketRun>,
}

/// A rigid body's thrust leaning off its axis and its CG moved (a Monte Carlo sample's).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Trim {
    /// The thrust's angle off the axis, degrees.
    pub thrust_misalignment_deg: f64,
    /// The direction it leans to, around the axis, rad.
    pub thrust_misalignment_azimuth_rad: f64,
    /// Added to the dry CG's distance from the tip, m.
    pub cg_offset_m: f64,
}

/// The stored simulation an OpenRocket design flies.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct OpenRocketRun {
    /// Its 1-based index.
    pub simulation: usize,
    /// OpenRocket's results.
    pub stored: Option<crate::ork::StoredResults>,
}

impl Scenario {
    /// The first motor (a model rocket's only one).
    pub fn first_motor(&self) -> Option<&StageMotor> {
        self.motors.iter().flatten().next()
    }

    /// The motor whose ejection charge opens the recovery: the highest stage's motor with a
    /// delay and a device that deploys at ejection (a sustainer's, not its booster's); else
    /// the first motor.
    pub fn ejection_motor(&self) -> Option<&StageMotor> {
        self.motors
            .iter()
            .zip(&self.stages)
            .rev()
            .find_map(|(motor, stage)| {
                let motor = motor.as_ref()?;
                let ejects = stage
                    .airframe
                    .recovery
                    .iter()
                    .any(|d| d.deploy == Deploy::Ejection);
                (motor.delay_s.is_some() && ejects).then_some(motor)
            })
            .or_else(|| self.first_motor())
    }

    /// The motor of a one-stage, one-motor rocket.
    pub fn single_propulsion(&self) -> Option<&Propulsion> {
        single_motor_propulsion(&self.stages)
    }

    /// Flies it with the model the file asks for.
    pub fn fly(&self) -> Result<Flight, SimError> {
        self.fly_stages(&self.stages, &self.settings)
    }

    /// Flies `stages` (one stage by parts) as a rigid body in 6-DOF.
    pub fn fly_rigid(&self, stages: &[Stage], settings: &Settings) -> Result<Flight, SimError> {
        self.fly_rigid_in(
            stages,
            &self.environment,
            &self.launch,
            settings,
            Trim::default(),
        )
    }

    /// [`Scenario::fly_rigid`] in other air and off another rail, its thrust and CG trimmed (a
    /// Monte Carlo sample's).
    pub fn fly_rigid_in(
        &self,
        stages: &[Stage],
        environment: &Environment,
        launch: &Launch,
        settings: &Settings,
        trim: Trim,
    ) -> Result<Flight, SimError> {
        let (Some(propulsion), Some(rocket)) = (
            match stages {
                [
                    Stage {
                        propulsion: StagePropulsion::Motors { propulsion, .. },
                        ..
                    },
                ] => Some(propulsion),
                _ => None,
            },
            crate::airframe::rigid_rocket(self, stages),
        ) else {
            return Err(SimError::Input(
                "6-DOF flies a one-stage rocket described by its parts, on solid motors".into(),
            ));
        };
        let mut rocket = rocket;
        rocket.thrust_misalignment_rad = (
            trim.thrust_misalignment_deg.to_radians(),
            trim.thrust_misalignment_azimuth_rad,
        );
        rocket.dry.cg_m += trim.cg_offset_m;
        thrust_sim::fly_six_dof(&rocket, propulsion, environment, launch, settings)
    }

    /// Flies `stages` (this rocket's, with other motors or delays) where this rocket flies,
    /// with `settings`: a one-motor rocket by [`fly_single`], a stack in the vertical plane.
    pub fn fly_stages(&self, stages: &[Stage], settings: &Settings) -> Result<Flight, SimError> {
        if self.spec.flight_model == FlightModel::SixDof {
            return self.fly_rigid(stages, settings);
        }
        match single_motor_propulsion(stages) {
            Some(propulsion) => fly_single(
                &self.spec.vehicle(),
                propulsion,
                &self.environment,
                &self.launch,
                settings,
                self.planar(),
                self.spec.guidance,
            ),
            None => fly_planar(
                stages,
                self.spec.guidance,
                &self.environment,
                &self.launch,
                settings,
            ),
        }
    }

    /// Flies it; a flight that cannot leave the pad names the input most likely at fault,
    /// with its position in the rocket file `origin` (a mass typed in grams, say).
    pub fn fly_explained(&self, origin: &str) -> Result<Flight, ScenarioError> {
        self.fly().map_err(|error| {
            let suspect = crate::input_checks(self)
                .into_iter()
                .find(|d| d.code == "implausible_input" && d.span.is_some());
            match (&error, suspect) {
                (SimError::NeverLeavesPad { .. }, Some(d)) => invalid(format!(
                    "{origin}:{}: {error} (hint: {})",
                    d.span.map_or(String::new(), |s| s.to_string()),
                    d.message
                )),
                (SimError::NeverLeavesPad { .. }, None) => invalid(format!(
                    "{origin}: {error} (hint: check dry_mass_kg, the motor's masses, and that the motor is the one meant)"
                )),
                _ => invalid(format!("{origin}: {error}")),
            }
        })
    }

    /// The same rocket flown with no ejection charge (every motor's delay removed): the
    /// apogee its ejection is measured against.
    pub fn fly_without_ejection(&self) -> Result<Flight, SimError> {
        let mut quiet = Scenario {
            spec: self.spec.clone(),
            motors: Vec::new(),
            stages: self.stages.clone(),
            environment: self.environment.clone(),
            launch: self.launch,
            settings: Settings {
                record: false,
                ..self.settings
            },
            openrocket: None,
        };
        for stage in &mut quiet.stages {
            if let StagePropulsion::Motors { propulsion, .. } = &mut stage.propulsion {
                propulsion.delay_s = None;
            }
        }
        quiet.fly()
    }

    /// True when the file asks for the 3-DOF model.
    pub fn planar(&self) -> bool {
        self.spec.flight_model == FlightModel::ThreeDof
    }
}

/// The motor of a one-stage, one-motor stack.
fn single_motor_propulsion(stages: &[Stage]) -> Option<&Propulsion> {
    match stages {
        [
            Stage {
                propulsion:
                    StagePropulsion::Motors {
                        propulsion,
                        count: 1,
                    },
                ..
            },
        ] => Some(propulsion),
        _ => None,
    }
}

/// Flies a one-motor rocket: the 1-DOF model, or (`planar`, or a tilted rail) the 3-DOF one.
pub fn fly_single(
    vehicle: &Vehicle,
    propulsion: &Propulsion,
    environment: &Environment,
    launch: &Launch,
    settings: &Settings,
    planar: bool,
    guidance: Guidance,
) -> Result<Flight, SimError> {
    let conditions = (environment, launch, settings);
    fly_single_owned(
        (Cow::Borrowed(vehicle), Cow::Borrowed(propulsion)),
        conditions,
        planar,
        guidance,
    )
}

/// [`fly_single`] of a vehicle and motor that may be handed over (a Monte Carlo sample's),
/// copied only where a 3-DOF stage needs them owned.
pub fn fly_single_owned(
    (vehicle, propulsion): (Cow<'_, Vehicle>, Cow<'_, Propulsion>),
    (environment, launch, settings): (&Environment, &Launch, &Settings),
    planar: bool,
    guidance: Guidance,
) -> Result<Flight, SimError> {
    if !planar && launch.elevation_deg == 90.0 {
        return fly(&vehicle, &propulsion, environment, launch, settings);
    }
    let stage = Stage::single_owned("rocket", vehicle.into_owned(), propulsion.into_owned());
    fly_planar(&[stage], guidance, environment, launch, settings)
}

/// The one motor a stage's `[motor]` table names.
fn pick_motor(
    spec: &MotorSpec,
    rocket_dir: &Path,
    options: &Overrides<'_>,
) -> Result<LoadedMotor, ScenarioError> {
    let argument = match (options.motor, &spec.source) {
        (Some(motor), _) => motor.to_string(),
        (None, MotorSource::File(file)) => rocket_dir.join(file).display().to_string(),
        (None, MotorSource::Name(name)) => match &spec.manufacturer {
            Some(maker) if !name.contains(' ') => format!("{maker} {name}"),
            _ => name.clone(),
        },
    };
    let from_file = options.motor.is_none() && matches!(spec.source, MotorSource::File(_));
    // A CSV curve, what it does not carry from the `[motor]` table.
    let read_csv = || {
        let read = thrust_library::CurveInfo {
            designation: spec.designation.clone(),
            manufacturer: spec.manufacturer.clone(),
            diameter_mm: spec.diameter_mm,
            length_mm: spec.placement.length_m.map(|m| m * 1000.0),
            propellant_mass_kg: spec.propellant_mass_kg,
            total_mass_kg: spec.total_mass_kg,
            delays: None,
            clamp_negative: spec.clamp_negative,
        }
        .metadata(&argument, true)
        .and_then(|metadata| options.resolver.resolve_csv(&argument, &metadata));
        read.map_err(|e| invalid(format!("[motor]: {e}")))
    };
    let named_csv = thrust_library::is_csv(&argument);
    let read_options = thrust_parser::ReadOptions {
        clamp_negative: spec.clamp_negative,
    };
    let file = match spec.format {
        Some(thrust_parser::SourceFormat::Csv) if from_file => read_csv()?,
        None if from_file && named_csv => read_csv()?,
        // A reader forced, or negative thrusts clamped: the file read with those options (a
        // CSV curve found by its content only when no reader is forced).
        format if from_file && (format.is_some() || spec.clamp_negative) => {
            match options
                .resolver
                .resolve_file_with(&argument, format, read_options)
            {
                Err(thrust_library::LibraryError::CsvCurve { .. }) => read_csv()?,
                other => other.map_err(|e| invalid(format!("[motor]: {e}")))?,
            }
        }
        _ => match options.resolver.resolve(&argument) {
            // A CSV curve by its content, whatever its name says.
            Err(thrust_library::LibraryError::CsvCurve { .. }) if from_file => read_csv()?,
            other => other.map_err(|e| invalid(format!("[motor]: {e}")))?,
        },
    };
    if let Some(error) = file.errors.first() {
        return Err(invalid(error.to_string()));
    }
    let mut motors = file.motors;
    if let Some(designation) = &spec.designation {
        motors.retain(|m| {
            let motor = &m.parsed.value;
            motor.designation.eq_ignore_ascii_case(designation)
                || motor.common_name.eq_ignore_ascii_case(designation)
        });
    }
    if let Some(maker) = &spec.manufacturer {
        motors.retain(|m| manufacturer_matches(maker, &m.parsed.value.manufacturer));
    }
    match motors.len() {
        1 => Ok(motors.remove(0)),
        0 => Err(invalid(format!(
            "{argument}: no motor matches [motor] designation / manufacturer"
        ))),
        n => {
            let names: Vec<String> = motors
                .iter()
                .map(|m| {
                    format!(
                        "{} {}",
                        m.parsed.value.manufacturer, m.parsed.value.designation
                    )
                })
                .collect();
            Err(invalid(format!(
                "{argument} holds {n} motors ({}); pick one with [motor] designation",
                names.join(", ")
            )))
        }
    }
}

/// The ejection delay by the rocket-file rules: `delay_s`; else the delay in the name; else
/// the motor's only delay; else (only when a device opens at ejection) an error.
fn resolve_delay(
    spec: &MotorSpec,
    recovery: &[RecoveryDevice],
    loaded: &LoadedMotor,
) -> Result<(Option<f64>, &'static str), ScenarioError> {
    let motor = &loaded.parsed.value;
    let at_ejection = recovery.iter().any(|d| d.deploy == Deploy::Ejection);
    let listed = || motor.delays.listed("P");
    if let Some(delay) = spec.delay_s {
        return Ok((Some(delay), "[motor] delay_s"));
    }
    match loaded.delay {
        Some(SelectedDelay::Seconds(s)) => return Ok((Some(s), "the motor name")),
        // A plugged motor flies: that nothing opens is the flight's no_recovery danger.
        Some(SelectedDelay::Plugged) => return Ok((None, "plugged")),
        None => {}
    }
    if !at_ejection {
        return Ok((None, "no device deploys at ejection"));
    }
    match (motor.delays.seconds.as_slice(), motor.delays.plugged) {
        ([only], _) => Ok((Some(*only), "the motor's only delay")),
        ([], true) => Ok((None, "plugged")),
        ([], false) => Err(invalid(format!(
            "{} lists no delays; give [motor] delay_s",
            motor.designation
        ))),
        _ => Err(invalid(format!(
            "{} comes with delays {}; choose one with [motor] delay_s or a name like {}-{}",
            motor.designation,
            listed(),
            motor.designation,
            motor.delays.seconds[0]
        ))),
    }
}

/// Where a rocket to fly comes from.
#[derive(Clone, Copy)]
pub enum RocketSource<'a> {
    /// A rocket file (`.toml`) or an OpenRocket design (`.ork`) on disk; its data files
    /// and motor files resolve against its folder.
    File(&'a Path),
    /// A rocket file's text: `origin` names it in messages (as `<text>`), its data files and
    /// motor files resolve against `base_dir`.
    Text {
        /// The rocket file.
        text: &'a str,
        /// Its name in messages.
        origin: &'a str,
        /// The folder its relative paths start from.
        base_dir: &'a Path,
        /// Where its data files (drag tables, soundings) are read: `None` from `base_dir`
        /// on disk, else from these (a server's embedded files), by the names the rocket
        /// file writes. Its motor files come through the [`Overrides`]' resolver, as
        /// `base_dir` joined with the name.
        files: Option<&'a dyn crate::DataFiles>,
    },
}

/// Reads the rocket file at `rocket_file` and makes it ready to fly with `options`.
pub fn prepare(rocket_file: &Path, options: &Overrides<'_>) -> Result<Scenario, ScenarioError> {
    prepare_from(RocketSource::File(rocket_file), &[], options)
}

/// Reads the rocket of `source`, sets the keys of `keys` in its text (see
/// [`crate::set_keys`]; an unknown key is an error that names it), and makes it ready to
/// fly with `options`.
///
/// ```
/// use thrust_design::{KeyValue, Overrides, RocketSource, prepare_from};
/// let library = thrust_library::Library { user_dir: None };
/// let options = Overrides::new(&library);
/// let text = "[rocket]\ndry_mass_kg = 0.034\ndiameter_m = 0.0248\ncd = 0.45\n[motor]\nname = \"C6-5\"\n";
/// let source = RocketSource::Text { text, origin: "<text>", base_dir: std::path::Path::new("."), files: None };
/// let scenario = prepare_from(source, &[("rocket.cd".into(), KeyValue::Float(0.6))], &options)?;
/// assert_eq!(scenario.stages[0].airframe.drag, thrust_sim::Drag::Constant(0.6));
/// let typo = prepare_from(source, &[("rocket.cdd".into(), KeyValue::Float(0.6))], &options);
/// assert!(typo.is_err_and(|e| e.to_string().starts_with("overrides: `rocket.cdd` is no key")));
/// # Ok::<(), thrust_design::ScenarioError>(())
/// ```
pub fn prepare_from(
    source: RocketSource<'_>,
    keys: &[crate::KeySetting],
    options: &Overrides<'_>,
) -> Result<Scenario, ScenarioError> {
    let (origin, rocket_dir, is_ork) = match source {
        RocketSource::File(path) => (
            path.display().to_string(),
            path.parent().unwrap_or(Path::new(".")),
            crate::ork::is_ork_path(path),
        ),
        RocketSource::Text {
            origin, base_dir, ..
        } => (origin.to_string(), base_dir, false),
    };
    let (text, conversion) = if is_ork {
        let bytes = match source {
            RocketSource::File(path) => {
                std::fs::read(path).map_err(|e| invalid(format!("{origin}: cannot read: {e}")))?
            }
            RocketSource::Text { text, .. } => text.as_bytes().to_vec(),
        };
        let conversion = crate::ork::read_ork(&bytes)
            .and_then(|design| design.to_toml(options.simulation))
            .map_err(|e| invalid(format!("{origin}: {e}")))?;
        (conversion.toml.clone(), Some(conversion))
    } else {
        if options.simulation.is_some() {
            return Err(invalid(format!(
                "{origin}: --simulation picks a stored simulation of an OpenRocket design (.ork)"
            )));
        }
        let text = match source {
            RocketSource::File(path) => std::fs::read_to_string(path)
                .map_err(|e| invalid(format!("{origin}: cannot read: {e}")))?,
            RocketSource::Text { text, .. } => text.to_string(),
        };
        (text, None)
    };
    let edited = crate::set_keys(&text, keys)?;
    let files = match source {
        RocketSource::Text { files, .. } => files,
        RocketSource::File(_) => None,
    };
    let read = match files {
        Some(files) => crate::read_rocket_file_with(&edited, files),
        None => read_rocket_file_in(&edited, Some(rocket_dir)),
    };
    let mut spec = read.map_err(|error| {
        if let Some(message) = crate::keys::added_key_refused(&text, keys, &error.message) {
            return invalid(message);
        }
        ScenarioError::RocketFile {
            origin: match (conversion.is_some(), keys.is_empty()) {
                (true, _) => format!("{origin} (as converted: thrust convert {origin} --to toml)"),
                (false, false) => format!("{origin} (with overrides)"),
                (false, true) => origin.clone(),
            },
            error,
        }
    })?;
    if let Some(conversion) = &conversion {
        spec.warnings.extend(conversion.warnings.iter().cloned());
    }
    let from_ork = conversion.is_some();
    if options.motor.is_some() && spec.single_motor().is_none() {
        return Err(invalid(format!(
            "{origin}: --motor replaces the motor of a one-motor rocket; this file has stages, an engine or a cluster"
        )));
    }
    let mut motors = Vec::new();
    let mut stages = Vec::new();
    let mut edit_notes = Vec::new();
    for stage in &spec.stages {
        let (propulsion, motor) = match &stage.propulsion {
            PropulsionSpec::Unpowered => (StagePropulsion::Unpowered, None),
            PropulsionSpec::Liquid {
                engine,
                propellant_kg,
                landing_reserve_kg,
            } => (
                StagePropulsion::Liquid {
                    engine: engine.clone(),
                    propellant_kg: *propellant_kg,
                    landing_reserve_kg: *landing_reserve_kg,
                },
                None,
            ),
            PropulsionSpec::Motors { motor, count } => {
                let mut loaded = pick_motor(motor, rocket_dir, options).map_err(|e| {
                    let hint = if from_ork && e.to_string().contains("no motor named") {
                        " (the design names it; import its motor file with thrust import FILE, or point --library at a folder that holds it)"
                    } else {
                        ""
                    };
                    invalid(format!("{origin}: {e}{hint}"))
                })?;
                let weighed = &mut loaded.parsed.value;
                // Masses as weighed belong to the file's motor, not to a --motor stand-in.
                let as_weighed = options.motor.is_none();
                if let Some(propellant) = motor.propellant_mass_kg.filter(|_| as_weighed) {
                    weighed.propellant_mass_kg = propellant;
                }
                if let Some(total) = motor.total_mass_kg.filter(|_| as_weighed) {
                    weighed.total_mass_kg = total;
                }
                if !motor.curve_edit.is_empty() {
                    let (edited, notes) = motor
                        .curve_edit
                        .apply(weighed)
                        .map_err(|e| invalid(format!("{origin}: [motor] {e}")))?;
                    *weighed = edited;
                    edit_notes.extend(notes.into_iter().map(|note| {
                        thrust_parser::Diagnostic::new(
                            "curve_modified",
                            thrust_parser::Severity::Note,
                            format!("{}: {} {note}", stage.name, weighed.designation),
                        )
                    }));
                }
                if let thrust_sim::MassFlow::Hybrid {
                    oxidizer_kg,
                    grain_kg,
                    ..
                } = motor.mass_flow
                {
                    // The oxidiser and the grain are the propellant; the hardware stays.
                    let (sum, file) = (oxidizer_kg + grain_kg, weighed.propellant_mass_kg);
                    if (sum - file).abs() > 0.01 * file {
                        edit_notes.push(thrust_parser::Diagnostic::new(
                            "propellant_mass_mismatch",
                            thrust_parser::Severity::Warning,
                            format!(
                                "{}: oxidizer_kg + grain_kg = {sum} kg, the motor's propellant {file} kg ({:+.1} %): flown with {sum} kg",
                                stage.name,
                                if file > 0.0 { 100.0 * (sum - file) / file } else { 0.0 }
                            ),
                        ));
                    }
                    weighed.total_mass_kg += sum - file;
                    weighed.propellant_mass_kg = sum;
                }
                if weighed.total_mass_kg < weighed.propellant_mass_kg {
                    return Err(invalid(format!(
                        "{origin}: [motor] the motor's total mass {} kg is below its propellant mass {} kg",
                        weighed.total_mass_kg, weighed.propellant_mass_kg
                    )));
                }
                let (delay_s, delay_reason) =
                    resolve_delay(motor, &stage.airframe.recovery, &loaded)
                        .map_err(|e| invalid(format!("{origin}: {e}")))?;
                let model = AnyThrust::new(&loaded.parsed.value, motor.thrust_model)
                    .map_err(|e| invalid(format!("{}: {e}", loaded.origin)))?;
                let propulsion = Propulsion {
                    motor: loaded.parsed.value.clone(),
                    model,
                    delay_s,
                    mass_flow: motor.mass_flow,
                };
                (
                    StagePropulsion::Motors {
                        propulsion,
                        count: *count,
                    },
                    Some(StageMotor {
                        loaded,
                        delay_s,
                        delay_reason,
                    }),
                )
            }
        };
        motors.push(motor);
        stages.push(Stage {
            name: stage.name.clone(),
            airframe: stage.airframe.clone(),
            propulsion,
            ignition_delay_s: stage.ignition_delay_s,
            separation_delay_s: stage.separation_delay_s,
            separates_at_apogee: stage.separates_at_apogee,
        });
    }
    spec.warnings.extend(edit_notes);
    let (environment, launch) = (spec.environment(), spec.launch());
    let method = match options.integrator {
        Some(name) => name.parse::<Method>().map_err(invalid)?,
        None => spec.method,
    };
    let settings = Settings {
        method,
        dt_s: options.dt_s.unwrap_or(spec.dt_s),
        rtol: options.rtol.unwrap_or(spec.rtol),
        ..spec.settings()
    };
    let described = spec.stacks.iter().any(Option::is_some);
    let mut scenario = Scenario {
        spec,
        motors,
        stages,
        environment,
        launch,
        settings: Settings {
            // The stability margins are read off the recorded flight.
            record: described,
            ..settings
        },
        openrocket: conversion.and_then(|c| {
            c.simulation.map(|simulation| OpenRocketRun {
                simulation,
                stored: c.stored,
            })
        }),
    };
    for j in 0..scenario.stages.len() {
        if scenario.stages[j].airframe.power_on_drag.is_none()
            && let Some(drag) = crate::airframe::power_on_drag(&scenario, j)
        {
            // Both copies: a one-motor rocket flies its spec's vehicle.
            scenario.spec.stages[j].airframe.power_on_drag = Some(drag.clone());
            scenario.stages[j].airframe.power_on_drag = Some(drag);
        }
    }
    Ok(scenario)
}

#[cfg(test)]
#[allow(clippy::panic)]
mod tests {
    use super::*;
    use crate::{MIN_RAIL_EXIT_SPEED_MPS, flight_warnings};
    use thrust_interp::ModelKind;
    use thrust_parser::Severity;

    fn loaded(delays: &str, delay: Option<SelectedDelay>) -> LoadedMotor {
        let text = format!("C6 18 70 {delays} 0.0108 0.0231 Estes\n0.1 10.0\n1.0 5.0\n1.2 0.0\n");
        let parsed = match thrust_parser::read_eng(&text) {
            Ok(mut motors) => motors.remove(0),
            Err(error) => panic!("{error}"),
        };
        LoadedMotor {
            origin: "test.eng".into(),
            parsed,
            delay,
        }
    }

    fn spec(delay_s: Option<f64>) -> MotorSpec {
        MotorSpec {
            source: MotorSource::Name("C6".into()),
            designation: None,
            manufacturer: None,
            delay_s,
            mount_diameter_mm: None,
            mount_length_mm: None,
            thrust_model: ModelKind::Linear,
            propellant_mass_kg: None,
            total_mass_kg: None,
            placement: crate::MotorPlacement::default(),
            format: None,
            diameter_mm: None,
            curve_edit: thrust_interp::CurveEdit::default(),
            mass_flow: thrust_sim::MassFlow::Impulse,
            clamp_negative: false,
        }
    }

    fn device(deploy: Deploy) -> Vec<RecoveryDevice> {
        vec![RecoveryDevice {
            name: "chute".into(),
            drag_area_m2: 0.05,
            deploy,
            streamer: false,
            lag_s: 0.0,
        }]
    }

    #[test]
    fn the_delay_rules_in_order() {
        let ejection = device(Deploy::Ejection);
        let several = loaded("3-5-7", None);
        // delay_s wins over everything.
        assert_eq!(
            resolve_delay(&spec(Some(4.0)), &ejection, &several),
            Ok((Some(4.0), "[motor] delay_s"))
        );
        // Then the delay in the name.
        let named = loaded("3-5-7", Some(SelectedDelay::Seconds(5.0)));
        assert_eq!(
            resolve_delay(&spec(None), &ejection, &named),
            Ok((Some(5.0), "the motor name"))
        );
        // Then the motor's only delay.
        assert_eq!(
            resolve_delay(&spec(None), &ejection, &loaded("7", None)),
            Ok((Some(7.0), "the motor's only delay"))
        );
        // Several and none chosen: an error listing them, asked only with a device at ejection.
        let Err(ScenarioError::Invalid(message)) = resolve_delay(&spec(None), &ejection, &several)
        else {
            panic!("several delays need a choice");
        };
        assert!(
            message.contains("3, 5, 7") && message.contains("C6-3"),
            "{message}"
        );
        assert_eq!(
            resolve_delay(&spec(None), &device(Deploy::Apogee), &several),
            Ok((None, "no device deploys at ejection"))
        );
        // A plugged motor flies with no charge (the flight checks report no_recovery).
        let plugged = loaded("P", None);
        assert_eq!(
            resolve_delay(&spec(None), &ejection, &plugged),
            Ok((None, "plugged"))
        );
        let named_plugged = loaded("3-P", Some(SelectedDelay::Plugged));
        assert_eq!(
            resolve_delay(&spec(None), &ejection, &named_plugged),
            Ok((None, "plugged"))
        );
        assert_eq!(
            resolve_delay(&spec(None), &device(Deploy::Apogee), &named_plugged),
            Ok((None, "plugged"))
        );
    }

    /// A rocket file in its own folder, made ready with the bundled motors.
    fn scenario(text: &str, motor: Option<&str>) -> Result<Scenario, ScenarioError> {
        let folder = tempfile::tempdir().map_err(|e| invalid(e.to_string()))?;
        let path = folder.path().join("rocket.toml");
        std::fs::write(&path, text).map_err(|e| invalid(e.to_string()))?;
        let library = thrust_library::Library { user_dir: None };
        prepare(
            &path,
            &Overrides {
                motor,
                ..Overrides::new(&library)
            },
        )
    }

    const ALPHA: &str = "[rocket]\ndry_mass_kg = 0.034\ndiameter_m = 0.0248\ncd = 0.75\n\
        [motor]\nname = \"C6-5\"\n[launch]\nrail_length_m = 0.9\n\
        [[recovery]]\ncd = 0.8\ndiameter_m = 0.305\n";

    #[test]
    fn masses_as_weighed_replace_the_files_but_not_a_stand_ins() {
        let weighed = ALPHA.replace(
            "name = \"C6-5\"",
            "name = \"C6-5\"\npropellant_mass_kg = 0.0125\ntotal_mass_kg = 0.0245",
        );
        let file = scenario(&weighed, None).unwrap_or_else(|e| panic!("{e}"));
        let motor = &file.single_propulsion().map(|p| p.motor.clone());
        assert_eq!(
            motor
                .as_ref()
                .map(|m| (m.propellant_mass_kg, m.total_mass_kg)),
            Some((0.0125, 0.0245))
        );
        // A --motor stand-in keeps its own file's masses (the A8: 3.12 g of 16.35 g).
        let stand_in = scenario(&weighed, Some("A8-3")).unwrap_or_else(|e| panic!("{e}"));
        let a8 = stand_in.single_propulsion().map(|p| p.motor.clone());
        assert_eq!(
            a8.map(|m| (m.designation, m.total_mass_kg)),
            Some(("A8".to_string(), 0.01635))
        );
        let heavier = ALPHA.replace("name = \"C6-5\"", "name = \"C6-5\"\ntotal_mass_kg = 0.005");
        assert!(
            scenario(&heavier, None)
                .err()
                .is_some_and(|e| e.to_string().contains("below its propellant mass"))
        );
    }

    #[test]
    fn a_tilted_rail_or_a_named_model_chooses_three_dof() {
        let vertical = scenario(ALPHA, None).unwrap_or_else(|e| panic!("{e}"));
        assert!(!vertical.planar());
        let tilted = ALPHA.replace(
            "rail_length_m = 0.9",
            "rail_length_m = 0.9\nelevation_deg = 85",
        );
        assert!(scenario(&tilted, None).is_ok_and(|s| s.planar()));
        let named = format!("{ALPHA}[simulation]\nmodel = \"3dof\"\n");
        assert!(scenario(&named, None).is_ok_and(|s| s.planar()));
    }

    #[test]
    fn a_short_rail_is_warned_about_and_a_long_one_is_not() {
        // On a 0.2 m rod the Alpha leaves at about 11 m/s; on a 3 m rail above 15 m/s.
        let short = ALPHA.replace("rail_length_m = 0.9", "rail_length_m = 0.2");
        let long = ALPHA.replace("rail_length_m = 0.9", "rail_length_m = 3.0");
        let warned = |text: &str| {
            let ready = scenario(text, None).unwrap_or_else(|e| panic!("{e}"));
            let flight = ready.fly().unwrap_or_else(|e| panic!("{e}"));
            let speed = flight.rail_exit_speed_mps.unwrap_or(0.0);
            let warnings = flight_warnings(&ready, &flight);
            (
                speed,
                warnings.iter().any(|w| w.code == "low_rail_exit_speed"),
            )
        };
        let (slow, slow_warned) = warned(&short);
        let (fast, fast_warned) = warned(&long);
        assert!(slow < MIN_RAIL_EXIT_SPEED_MPS && slow_warned, "{slow} m/s");
        assert!(fast > MIN_RAIL_EXIT_SPEED_MPS && !fast_warned, "{fast} m/s");
    }

    #[test]
    fn a_zero_delay_with_a_parachute_is_an_early_ejection() {
        // The C6-0 fires at burnout (1.86 s); flown without ejection the Alpha peaks about
        // 5.5 s later: more than 2 s early, a danger.
        let zero = ALPHA.replace("name = \"C6-5\"", "name = \"C6-0\"");
        let ready = scenario(&zero, None).unwrap_or_else(|e| panic!("{e}"));
        let flight = ready.fly().unwrap_or_else(|e| panic!("{e}"));
        let warnings = flight_warnings(&ready, &flight);
        let early = warnings.iter().find(|w| w.code == "early_ejection");
        assert_eq!(
            early.map(|w| w.severity),
            Some(Severity::Danger),
            "{warnings:?}"
        );
        // The C6-5 fires within a second of apogee: no ejection finding.
        let five = scenario(ALPHA, None).unwrap_or_else(|e| panic!("{e}"));
        let flight = five.fly().unwrap_or_else(|e| panic!("{e}"));
        assert!(
            !flight_warnings(&five, &flight)
                .iter()
                .any(|w| w.code.ends_with("_ejection"))
        );
    }
}
