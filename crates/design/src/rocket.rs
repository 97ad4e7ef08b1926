//! The rocket file (TOML): every key of the documented table, unknown keys refused with
//! their line, every value checked with its position.

use serde::Deserialize;
use thrust_sim::{
    Atmosphere, Body, Deploy, Drag, Environment, G0_MPS2, GravityModel, Guidance, Launch,
    LiquidEngine, Method, RecoveryDevice, Settings, Stop, Vehicle,
};
use toml::Spanned;

/// A problem in a rocket file, with its position.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{line}:{column}: {message}")]
pub struct RocketFileError {
    /// Line, from 1.
    pub line: u32,
    /// Column, from 1.
    pub column: u32,
    /// What is wrong and how to fix it.
    pub message: String,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    name: Option<String>,
    rocket: Option<Spanned<RawStage>>,
    motor: Option<Spanned<RawMotor>>,
    engine: Option<Spanned<RawEngine>>,
    #[serde(default)]
    stage: Vec<Spanned<RawStage>>,
    guidance: Option<Spanned<RawGuidance>>,
    #[serde(default)]
    launch: RawLaunch,
    #[serde(default)]
    environment: RawEnvironment,
    #[serde(default)]
    recovery: Vec<Spanned<RawRecovery>>,
    #[serde(default)]
    simulation: RawSimulation,
    dispersion: Option<RawDispersion>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpread {
    normal: Option<Spanned<f64>>,
    uniform: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDispersion {
    dry_mass_kg: Option<Spanned<RawSpread>>,
    cd: Option<Spanned<RawSpread>>,
    total_impulse_percent: Option<Spanned<RawSpread>>,
    delay_s: Option<Spanned<RawSpread>>,
    rail_angle_deg: Option<Spanned<RawSpread>>,
    wind_mps: Option<Spanned<RawSpread>>,
    wind_from_deg: Option<Spanned<RawSpread>>,
}

/// `[rocket]` (a one-stage vehicle) and each `[[stage]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStage {
    name: Option<String>,
    dry_mass_kg: Spanned<f64>,
    diameter_m: Option<Spanned<f64>>,
    reference_area_m2: Option<Spanned<f64>>,
    cd: Option<Spanned<f64>>,
    cd_mach: Option<Spanned<Vec<[f64; 2]>>>,
    cd_mach_file: Option<Spanned<String>>,
    cd_mach_power_on_file: Option<Spanned<String>>,
    motor: Option<Spanned<RawMotor>>,
    engine: Option<Spanned<RawEngine>>,
    #[serde(default)]
    recovery: Vec<Spanned<RawRecovery>>,
    ignition_delay_s: Option<Spanned<f64>>,
    separation_delay_s: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEngine {
    mass_flow_kgps: Option<Spanned<f64>>,
    thrust_n: Option<Spanned<f64>>,
    isp_s: Option<Spanned<f64>>,
    isp_sea_level_s: Option<Spanned<f64>>,
    isp_vacuum_s: Option<Spanned<f64>>,
    throttle: Option<Spanned<Vec<[f64; 2]>>>,
    propellant_kg: Spanned<f64>,
    landing_reserve_kg: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawGuidance {
    mode: Option<Spanned<String>>,
    initial_pitch_deg: Option<Spanned<f64>>,
    start_s: Option<Spanned<f64>>,
    final_pitch_deg: Option<Spanned<f64>>,
    end_s: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMotor {
    file: Option<Spanned<String>>,
    name: Option<Spanned<String>>,
    designation: Option<String>,
    manufacturer: Option<String>,
    delay_s: Option<Spanned<f64>>,
    mount_diameter_mm: Option<Spanned<f64>>,
    mount_length_mm: Option<Spanned<f64>>,
    thrust_model: Option<Spanned<String>>,
    degree: Option<Spanned<i64>>,
    count: Option<Spanned<i64>>,
    propellant_mass_kg: Option<Spanned<f64>>,
    total_mass_kg: Option<Spanned<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLaunch {
    rail_length_m: Option<Spanned<f64>>,
    rail_effective_length_m: Option<Spanned<f64>>,
    elevation_deg: Option<Spanned<f64>>,
    heading_deg: Option<Spanned<f64>>,
    site_altitude_m: Option<Spanned<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawEnvironment {
    body: Option<Spanned<String>>,
    atmosphere: Option<Spanned<String>>,
    gravity: Option<Spanned<String>>,
    wind_mps: Option<Spanned<f64>>,
    wind_from_deg: Option<Spanned<f64>>,
    temperature_offset_k: Option<Spanned<f64>>,
    scale_height_m: Option<Spanned<f64>>,
    sounding: Option<Spanned<String>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRecovery {
    name: Option<String>,
    cd: Option<Spanned<f64>>,
    diameter_m: Option<Spanned<f64>>,
    drag_area_m2: Option<Spanned<f64>>,
    deploy: Option<Spanned<String>>,
    deploy_altitude_m: Option<Spanned<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSimulation {
    model: Option<Spanned<String>>,
    integrator: Option<Spanned<String>>,
    dt_s: Option<Spanned<f64>>,
    rtol: Option<Spanned<f64>>,
    atol: Option<Spanned<f64>>,
    stop: Option<Spanned<String>>,
    max_time_s: Option<Spanned<f64>>,
}

/// Where the motor comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum MotorSource {
    /// A path, relative to the rocket file.
    File(String),
    /// A library name (`C6-5`, `Estes C6`).
    Name(String),
}

/// The motor table, checked.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorSpec {
    /// File or name.
    pub source: MotorSource,
    /// Picks one motor of a multi-motor file, or narrows a name.
    pub designation: Option<String>,
    /// Narrows a name or a file to one maker.
    pub manufacturer: Option<String>,
    /// Ejection delay, s.
    pub delay_s: Option<f64>,
    /// What fits (motor guide), mm.
    pub mount_diameter_mm: Option<f64>,
    /// What fits (motor guide), mm.
    pub mount_length_mm: Option<f64>,
    /// `linear`, `spline` or `quartic`.
    pub thrust_model: String,
    /// Polynomial degree for `quartic`.
    pub degree: usize,
    /// Replaces the file's propellant mass (as weighed), kg.
    pub propellant_mass_kg: Option<f64>,
    /// Replaces the file's loaded motor mass (as weighed), kg.
    pub total_mass_kg: Option<f64>,
}

/// What drives a stage, as the file gives it (motors are found by the caller).
#[derive(Debug, Clone, PartialEq)]
pub enum PropulsionSpec {
    /// Nothing (a capsule).
    Unpowered,
    /// `count` identical solid motors.
    Motors {
        /// The motor table.
        motor: MotorSpec,
        /// How many, lit together.
        count: u32,
    },
    /// A liquid engine and its tanks.
    Liquid {
        /// The engine.
        engine: LiquidEngine,
        /// Propellant loaded, kg.
        propellant_kg: f64,
        /// Kept back at cut-off, kg.
        landing_reserve_kg: f64,
    },
}

/// One stage of the file (`[rocket]` is a one-stage vehicle).
#[derive(Debug, Clone, PartialEq)]
pub struct StageSpec {
    /// Its name (`[[stage]] name`, else `stage N`; `rocket` for `[rocket]`).
    pub name: String,
    /// Dry mass, reference area (π d²/4 from `diameter_m`, or `reference_area_m2`), drag
    /// (`cd_mach_power_on_file` as the power-on drag) and recovery.
    pub airframe: Vehicle,
    /// Motors, engine or nothing.
    pub propulsion: PropulsionSpec,
    /// Ignition after the stage below separates, s.
    pub ignition_delay_s: f64,
    /// Separation after this stage's burnout, s.
    pub separation_delay_s: f64,
}

/// A rocket file, checked: everything a flight needs except the motors themselves.
#[derive(Debug, Clone, PartialEq)]
pub struct RocketSpec {
    /// Label.
    pub name: Option<String>,
    /// The stages, first to fire first.
    pub stages: Vec<StageSpec>,
    /// Thrust direction off the rail (3-DOF).
    pub guidance: Guidance,
    /// Rail length, m.
    pub rail_length_m: f64,
    /// Guided travel when the upper rail button leaves before the nozzle reaches the rail's
    /// end, m.
    pub rail_effective_length_m: Option<f64>,
    /// Rail angle above the horizon, degrees.
    pub elevation_deg: f64,
    /// Launch azimuth, degrees.
    pub heading_deg: f64,
    /// Site above sea level, m.
    pub site_altitude_m: f64,
    /// The body.
    pub body: Body,
    /// Its name (`earth`, `moon`, `mars`).
    pub body_name: String,
    /// Atmosphere model.
    pub atmosphere: Atmosphere,
    /// Its name.
    pub atmosphere_name: String,
    /// Gravity model.
    pub gravity: GravityModel,
    /// Wind speed, m/s.
    pub wind_mps: f64,
    /// Wind from, degrees.
    pub wind_from_deg: f64,
    /// `1dof` or `3dof`.
    pub flight_model: String,
    /// Integrator.
    pub method: Method,
    /// Step, s.
    pub dt_s: f64,
    /// DP45 tolerances.
    pub rtol: f64,
    /// DP45 tolerances.
    pub atol: f64,
    /// Apogee or landing.
    pub stop: Stop,
    /// Time guard, s.
    pub max_time_s: f64,
    /// Monte Carlo spreads (`[dispersion]`).
    pub dispersion: crate::dispersion::Dispersion,
    /// What was fixed in the data files the rocket file names.
    pub warnings: Vec<String>,
}

fn position(text: &str, offset: usize) -> (u32, u32) {
    let prefix = &text[..offset.min(text.len())];
    let line = 1 + prefix.matches('\n').count();
    let column = 1 + prefix.rsplit('\n').next().map_or(0, |l| l.chars().count());
    (
        u32::try_from(line).unwrap_or(u32::MAX),
        u32::try_from(column).unwrap_or(u32::MAX),
    )
}

struct Checker<'a> {
    text: &'a str,
    /// The rocket file's folder, for the data files it names.
    folder: Option<&'a std::path::Path>,
    /// Fix-ups made while reading data files.
    warnings: std::cell::RefCell<Vec<String>>,
}

impl Checker<'_> {
    /// The text of a data file named at `key`, relative to the rocket file.
    fn data_file(&self, value: &Spanned<String>, key: &str) -> Result<String, RocketFileError> {
        let name = value.get_ref();
        let Some(folder) = self.folder else {
            return self.error(
                value.span(),
                format!("{key} = \"{name}\": data files are read with the rocket file's folder (load_rocket_file)"),
            );
        };
        let path = folder.join(name);
        let too_big = std::fs::metadata(&path).is_ok_and(|m| m.len() > 64 << 20);
        if too_big {
            return self.error(
                value.span(),
                format!("{key} = \"{name}\": larger than 64 MiB"),
            );
        }
        match std::fs::read(&path) {
            Ok(bytes) => Ok(String::from_utf8_lossy(&bytes).into_owned()),
            Err(error) => self.error(
                value.span(),
                format!(
                    "{key} = \"{name}\": cannot read {}: {error}",
                    path.display()
                ),
            ),
        }
    }

    fn warn(&self, message: String) {
        self.warnings.borrow_mut().push(message);
    }

    /// A drag table from the file named at `key`.
    fn drag_file(
        &self,
        value: &Spanned<String>,
        key: &str,
        power_on: bool,
    ) -> Result<Drag, RocketFileError> {
        let text = self.data_file(value, key)?;
        match thrust_sim::read_drag_table(&text, power_on) {
            Ok(table) => {
                for warning in table.warnings {
                    self.warn(format!("{key} \"{}\": {warning}", value.get_ref()));
                }
                Ok(Drag::MachTable(table.points))
            }
            Err(message) => self.error(
                value.span(),
                format!("{key} \"{}\": {message}", value.get_ref()),
            ),
        }
    }

    fn error<T>(
        &self,
        span: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> Result<T, RocketFileError> {
        let (line, column) = position(self.text, span.start);
        Err(RocketFileError {
            line,
            column,
            message: message.into(),
        })
    }

    /// A number that must lie in `range` (with `what` for the message).
    fn number(
        &self,
        value: &Spanned<f64>,
        key: &str,
        low: f64,
        high: f64,
        what: &str,
    ) -> Result<f64, RocketFileError> {
        let v = *value.get_ref();
        if v.is_nan() || v < low || v > high {
            return self.error(value.span(), format!("{key} = {v}: {what}"));
        }
        Ok(v)
    }

    fn positive(
        &self,
        value: &Spanned<f64>,
        key: &str,
        unit: &str,
    ) -> Result<f64, RocketFileError> {
        let v = *value.get_ref();
        if v.is_nan() || v <= 0.0 || v.is_infinite() {
            return self.error(value.span(), format!("{key} = {v}: must be above 0 {unit}"));
        }
        Ok(v)
    }

    fn choice<'v>(
        &self,
        value: &'v Spanned<String>,
        key: &str,
        allowed: &[&str],
    ) -> Result<&'v str, RocketFileError> {
        let v = value.get_ref().as_str();
        if allowed.contains(&v) {
            Ok(v)
        } else {
            self.error(
                value.span(),
                format!("{key} = \"{v}\": use one of {}", allowed.join(", ")),
            )
        }
    }
}

fn optional(
    value: &Option<Spanned<f64>>,
    default: f64,
    check: impl Fn(&Spanned<f64>) -> Result<f64, RocketFileError>,
) -> Result<f64, RocketFileError> {
    value.as_ref().map_or(Ok(default), check)
}

/// The table given in one of two places (under `[rocket]` or at the top), not both.
fn one_of<'r, T>(
    c: &Checker<'_>,
    inner: &'r Option<Spanned<T>>,
    outer: &'r Option<Spanned<T>>,
    what: &str,
) -> Result<Option<&'r Spanned<T>>, RocketFileError> {
    match (inner, outer) {
        (Some(table), Some(_)) => c.error(
            table.span(),
            format!("{what} is given twice: at the top and under [rocket]"),
        ),
        (Some(table), None) | (None, Some(table)) => Ok(Some(table)),
        (None, None) => Ok(None),
    }
}

fn check_stage(
    c: &Checker<'_>,
    raw: &Spanned<RawStage>,
    name: String,
    motor: Option<&Spanned<RawMotor>>,
    engine: Option<&Spanned<RawEngine>>,
    recovery: &[Spanned<RawRecovery>],
    first: bool,
) -> Result<StageSpec, RocketFileError> {
    let stage = raw.get_ref();
    let dry_mass_kg = c.positive(&stage.dry_mass_kg, "dry_mass_kg", "kg")?;
    if dry_mass_kg > 1e7 {
        return c.error(
            stage.dry_mass_kg.span(),
            format!("dry_mass_kg = {dry_mass_kg}: above 10,000 t; the unit is kg"),
        );
    }
    let reference_area_m2 = match (&stage.diameter_m, &stage.reference_area_m2) {
        (Some(diameter), None) => {
            let d = c.positive(diameter, "diameter_m", "m")?;
            if d > 100.0 {
                return c.error(
                    diameter.span(),
                    format!("diameter_m = {d}: the unit is metres (24.8 mm is 0.0248)"),
                );
            }
            std::f64::consts::PI * d * d / 4.0
        }
        (None, Some(area)) => c.number(
            area,
            "reference_area_m2",
            1e-8,
            1e4,
            "a reference area lies between 1e-8 and 10,000 m²",
        )?,
        (Some(diameter), Some(_)) => {
            return c.error(
                diameter.span(),
                "give diameter_m or reference_area_m2, not both",
            );
        }
        (None, None) => {
            return c.error(
                raw.span(),
                format!("{name}: needs diameter_m (or reference_area_m2)"),
            );
        }
    };
    let drag = match (&stage.cd, &stage.cd_mach, &stage.cd_mach_file) {
        (Some(cd), None, None) => Drag::Constant(c.number(
            cd,
            "cd",
            0.0,
            100.0,
            "a drag coefficient lies between 0 and 100",
        )?),
        (None, Some(table), None) => {
            let points = table.get_ref().clone();
            let sorted = points.windows(2).all(|w| w[1][0] > w[0][0]);
            let valid = points
                .iter()
                .all(|p| p[0] >= 0.0 && p[1] >= 0.0 && p[0].is_finite() && p[1].is_finite());
            if points.is_empty() || !sorted || !valid {
                return c.error(
                    table.span(),
                    "cd_mach: give [[mach, cd], ...] with increasing Mach numbers and values >= 0",
                );
            }
            Drag::MachTable(points.into_iter().map(|p| (p[0], p[1])).collect())
        }
        (None, None, Some(file)) => c.drag_file(file, "cd_mach_file", false)?,
        (None, None, None) => {
            return c.error(
                stage.dry_mass_kg.span(),
                format!("{name}: needs cd (a constant), cd_mach (a Mach table) or cd_mach_file"),
            );
        }
        (Some(cd), _, _) => {
            return c.error(cd.span(), "give one of cd, cd_mach and cd_mach_file");
        }
        (None, Some(table), Some(_)) => {
            return c.error(table.span(), "give one of cd, cd_mach and cd_mach_file");
        }
    };
    let power_on_drag = stage
        .cd_mach_power_on_file
        .as_ref()
        .map(|file| c.drag_file(file, "cd_mach_power_on_file", true))
        .transpose()?;
    let propulsion = match (motor, engine) {
        (Some(motor), None) => check_motor(c, motor)?,
        (None, Some(engine)) => check_engine(c, engine)?,
        (Some(motor), Some(_)) => {
            return c.error(motor.span(), "a stage takes [motor] or [engine], not both");
        }
        (None, None) if first => {
            return c.error(
                raw.span(),
                "[motor] needs file = \"path.eng\" or name = \"C6-5\" (or give a liquid [engine])",
            );
        }
        (None, None) => PropulsionSpec::Unpowered,
    };
    let delay = |value: &Option<Spanned<f64>>, key: &str| {
        optional(value, 0.0, |v| {
            c.number(v, key, 0.0, 1e5, "a delay lies between 0 and 100,000 s")
        })
    };
    if first && let Some(value) = &stage.ignition_delay_s {
        return c.error(
            value.span(),
            "the first stage lights at 0 s: ignition_delay_s belongs to upper stages",
        );
    }
    let devices = check_recovery(c, recovery)?;
    if !matches!(propulsion, PropulsionSpec::Motors { .. })
        && let Some((raw_device, _)) = recovery
            .iter()
            .zip(&devices)
            .find(|(_, device)| device.deploy == Deploy::Ejection)
    {
        return c.error(
            raw_device.span(),
            format!("{name}: deploy = \"ejection\" (the default) needs a motor with an ejection charge; use \"apogee\" or \"altitude\""),
        );
    }
    Ok(StageSpec {
        name,
        airframe: Vehicle {
            dry_mass_kg,
            reference_area_m2,
            drag,
            power_on_drag,
            recovery: devices,
        },
        propulsion,
        ignition_delay_s: delay(&stage.ignition_delay_s, "ignition_delay_s")?,
        separation_delay_s: delay(&stage.separation_delay_s, "separation_delay_s")?,
    })
}

fn check_recovery(
    c: &Checker<'_>,
    list: &[Spanned<RawRecovery>],
) -> Result<Vec<RecoveryDevice>, RocketFileError> {
    let mut recovery = Vec::new();
    for (index, device) in list.iter().enumerate() {
        let span = device.span();
        let device = device.get_ref();
        let drag_area_m2 = match (&device.cd, &device.diameter_m, &device.drag_area_m2) {
            (Some(cd), Some(diameter), None) => {
                let cd = c.number(cd, "cd", 0.0, 10.0, "a canopy drag coefficient lies between 0 and 10")?;
                let d = c.positive(diameter, "diameter_m", "m")?;
                cd * std::f64::consts::PI * d * d / 4.0
            }
            (None, None, Some(area)) => c.number(area, "drag_area_m2", 0.0, 1e4, "a drag area lies between 0 and 10,000 m²")?,
            _ => return c.error(span, "a [[recovery]] device needs cd and diameter_m (a parachute) or drag_area_m2 (a streamer)"),
        };
        let deploy = match &device.deploy {
            Some(value) => match c.choice(value, "deploy", &["ejection", "apogee", "altitude"])? {
                "apogee" => Deploy::Apogee,
                "altitude" => match &device.deploy_altitude_m {
                    Some(height) => {
                        Deploy::Altitude(c.positive(height, "deploy_altitude_m", "m")?)
                    }
                    None => {
                        return c.error(
                            value.span(),
                            "deploy = \"altitude\" needs deploy_altitude_m",
                        );
                    }
                },
                _ => Deploy::Ejection,
            },
            None => Deploy::Ejection,
        };
        let name = device
            .name
            .clone()
            .unwrap_or_else(|| format!("recovery {}", index + 1));
        recovery.push(RecoveryDevice {
            name,
            drag_area_m2,
            deploy,
        });
    }
    Ok(recovery)
}

fn check_dispersion(
    c: &Checker<'_>,
    raw: &Option<RawDispersion>,
) -> Result<crate::dispersion::Dispersion, RocketFileError> {
    use crate::dispersion::{Dispersion, Spread};
    let Some(raw) = raw else {
        return Ok(Dispersion::default());
    };
    let spread = |value: &Option<Spanned<RawSpread>>, key: &str, high: f64| {
        let Some(table) = value else {
            return Ok(None);
        };
        let what = format!("a spread lies between 0 and {high}");
        match (&table.get_ref().normal, &table.get_ref().uniform) {
            (Some(sd), None) => Ok(Some(Spread::Normal {
                sd: c.number(sd, &format!("{key}.normal"), 0.0, high, &what)?,
            })),
            (None, Some(width)) => Ok(Some(Spread::Uniform {
                half_width: c.number(width, &format!("{key}.uniform"), 0.0, high, &what)?,
            })),
            _ => c.error(
                table.span(),
                format!("{key}: give {{ normal = SD }} or {{ uniform = HALF_WIDTH }}"),
            ),
        }
    };
    Ok(Dispersion {
        dry_mass_kg: spread(&raw.dry_mass_kg, "dry_mass_kg", 1e6)?,
        cd: spread(&raw.cd, "cd", 10.0)?,
        total_impulse_percent: spread(&raw.total_impulse_percent, "total_impulse_percent", 50.0)?,
        delay_s: spread(&raw.delay_s, "delay_s", 100.0)?,
        rail_angle_deg: spread(&raw.rail_angle_deg, "rail_angle_deg", 45.0)?,
        wind_mps: spread(&raw.wind_mps, "wind_mps", 100.0)?,
        wind_from_deg: spread(&raw.wind_from_deg, "wind_from_deg", 360.0)?,
    })
}

fn check_motor(
    c: &Checker<'_>,
    table: &Spanned<RawMotor>,
) -> Result<PropulsionSpec, RocketFileError> {
    let motor = table.get_ref();
    let source = match (&motor.file, &motor.name) {
        (Some(file), None) => MotorSource::File(file.get_ref().clone()),
        (None, Some(name)) => MotorSource::Name(name.get_ref().clone()),
        (Some(file), Some(_)) => {
            return c.error(file.span(), "[motor] takes file or name, not both");
        }
        (None, None) => {
            return c.error(
                table.span(),
                "[motor] needs file = \"path.eng\" or name = \"C6-5\"",
            );
        }
    };
    let delay_s = match &motor.delay_s {
        Some(value) => Some(c.number(
            value,
            "delay_s",
            0.0,
            1000.0,
            "a delay lies between 0 and 1000 s",
        )?),
        None => None,
    };
    let thrust_model = match &motor.thrust_model {
        Some(value) => c
            .choice(value, "thrust_model", &["linear", "spline", "quartic"])?
            .to_string(),
        None => "linear".into(),
    };
    let whole = |value: &Option<Spanned<i64>>,
                 key: &str,
                 range: std::ops::RangeInclusive<i64>,
                 default: i64| match value {
        Some(v) if range.contains(v.get_ref()) => Ok(*v.get_ref()),
        Some(v) => c.error(
            v.span(),
            format!(
                "{key} = {}: use {} to {}",
                v.get_ref(),
                range.start(),
                range.end()
            ),
        ),
        None => Ok(default),
    };
    let degree = usize::try_from(whole(&motor.degree, "degree", 1..=8, 4)?).unwrap_or(4);
    let count = u32::try_from(whole(&motor.count, "count", 1..=64, 1)?).unwrap_or(1);
    let mass = |value: &Option<Spanned<f64>>, key: &str| {
        value
            .as_ref()
            .map(|v| {
                c.number(
                    v,
                    key,
                    0.0,
                    1e5,
                    "a motor mass lies between 0 and 100,000 kg",
                )
            })
            .transpose()
    };
    let masses = (
        mass(&motor.propellant_mass_kg, "propellant_mass_kg")?,
        mass(&motor.total_mass_kg, "total_mass_kg")?,
    );
    if let (Some(propellant), Some(total), Some(value)) = (masses.0, masses.1, &motor.total_mass_kg)
        && total < propellant
    {
        return c.error(
            value.span(),
            format!("total_mass_kg = {total}: below propellant_mass_kg = {propellant}"),
        );
    }
    let mount = |value: &Option<Spanned<f64>>, key| {
        value.as_ref().map(|v| c.positive(v, key, "mm")).transpose()
    };
    Ok(PropulsionSpec::Motors {
        motor: MotorSpec {
            source,
            designation: motor.designation.clone(),
            manufacturer: motor.manufacturer.clone(),
            delay_s,
            mount_diameter_mm: mount(&motor.mount_diameter_mm, "mount_diameter_mm")?,
            mount_length_mm: mount(&motor.mount_length_mm, "mount_length_mm")?,
            thrust_model,
            degree,
            propellant_mass_kg: masses.0,
            total_mass_kg: masses.1,
        },
        count,
    })
}

fn check_engine(
    c: &Checker<'_>,
    table: &Spanned<RawEngine>,
) -> Result<PropulsionSpec, RocketFileError> {
    let engine = table.get_ref();
    let isp = |value: &Spanned<f64>, key: &str| {
        c.number(
            value,
            key,
            1.0,
            10_000.0,
            "a specific impulse lies between 1 and 10,000 s",
        )
    };
    let (isp_sea_level_s, isp_vacuum_s) =
        match (&engine.isp_s, &engine.isp_sea_level_s, &engine.isp_vacuum_s) {
            (Some(one), None, None) => {
                let value = isp(one, "isp_s")?;
                (value, value)
            }
            (None, Some(sea_level), Some(vacuum)) => (
                isp(sea_level, "isp_sea_level_s")?,
                isp(vacuum, "isp_vacuum_s")?,
            ),
            _ => {
                return c.error(
                    table.span(),
                    "[engine] needs isp_s, or isp_sea_level_s and isp_vacuum_s",
                );
            }
        };
    let mass_flow_kgps = match (&engine.mass_flow_kgps, &engine.thrust_n) {
        (Some(flow), None) => c.positive(flow, "mass_flow_kgps", "kg/s")?,
        (None, Some(thrust)) => c.positive(thrust, "thrust_n", "N")? / (G0_MPS2 * isp_sea_level_s),
        _ => {
            return c.error(
                table.span(),
                "[engine] needs mass_flow_kgps or thrust_n (sea-level thrust), one of them",
            );
        }
    };
    let throttle = match &engine.throttle {
        Some(points) => {
            let list = points.get_ref().clone();
            let sorted = list.windows(2).all(|w| w[1][0] >= w[0][0]);
            let valid = list.iter().all(|p| {
                p[0].is_finite() && p[0] >= 0.0 && p[1].is_finite() && (0.0..=2.0).contains(&p[1])
            });
            if list.is_empty() || list.len() > 10_000 || !sorted || !valid {
                return c.error(
                    points.span(),
                    "throttle: give [[time_s, fraction], ...] with times >= 0 in order and fractions from 0 to 2",
                );
            }
            list.into_iter().map(|p| (p[0], p[1])).collect()
        }
        None => Vec::new(),
    };
    let propellant_kg = c.positive(&engine.propellant_kg, "propellant_kg", "kg")?;
    let landing_reserve_kg = optional(&engine.landing_reserve_kg, 0.0, |v| {
        c.number(
            v,
            "landing_reserve_kg",
            0.0,
            propellant_kg,
            "the reserve lies between 0 and the propellant loaded",
        )
    })?;
    Ok(PropulsionSpec::Liquid {
        engine: LiquidEngine {
            mass_flow_kgps,
            isp_sea_level_s,
            isp_vacuum_s,
            throttle,
        },
        propellant_kg,
        landing_reserve_kg,
    })
}

fn check_guidance(
    c: &Checker<'_>,
    table: &Spanned<RawGuidance>,
    elevation_deg: f64,
) -> Result<Guidance, RocketFileError> {
    let guidance = table.get_ref();
    let mode = match &guidance.mode {
        Some(value) => c.choice(value, "mode", &["pitch-programme", "gravity-turn"])?,
        None => "pitch-programme",
    };
    if mode == "gravity-turn" {
        return Ok(Guidance::GravityTurn);
    }
    let angle = |value: &Spanned<f64>, key: &str| {
        c.number(
            value,
            key,
            -90.0,
            90.0,
            "a pitch lies between -90 and 90 degrees",
        )
    };
    let time = |value: &Spanned<f64>, key: &str| {
        c.number(value, key, 0.0, 1e6, "a time lies between 0 and 10^6 s")
    };
    let (Some(start), Some(end), Some(final_pitch)) = (
        &guidance.start_s,
        &guidance.end_s,
        &guidance.final_pitch_deg,
    ) else {
        return c.error(
            table.span(),
            "a pitch programme needs start_s, end_s and final_pitch_deg (initial_pitch_deg defaults to the rail's elevation)",
        );
    };
    let (start_s, end_s) = (time(start, "start_s")?, time(end, "end_s")?);
    if end_s <= start_s {
        return c.error(
            end.span(),
            format!("end_s = {end_s}: must come after start_s = {start_s}"),
        );
    }
    Ok(Guidance::PitchProgram {
        initial_deg: optional(&guidance.initial_pitch_deg, elevation_deg, |v| {
            angle(v, "initial_pitch_deg")
        })?,
        start_s,
        final_deg: angle(final_pitch, "final_pitch_deg")?,
        end_s,
    })
}

/// Reads and checks a rocket file's text.
///
/// ```
/// let text = "[rocket]\ndry_mass_kg = 0.034\ndiameter_m = 0.0248\ncd = 0.75\n\n[motor]\nname = \"C6-5\"\n";
/// let spec = thrust_design::read_rocket_file(text)?;
/// assert_eq!((spec.stages[0].airframe.dry_mass_kg, spec.rail_length_m), (0.034, 1.0));
/// assert_eq!(spec.single_motor().map(|m| m.thrust_model.as_str()), Some("linear"));
/// assert_eq!(spec.flight_model, "1dof");
/// let error = thrust_design::read_rocket_file(&text.replace("0.034", "-1")).unwrap_err();
/// assert_eq!((error.line, error.column), (2, 15));
/// # Ok::<(), thrust_design::RocketFileError>(())
/// ```
pub fn read_rocket_file(text: &str) -> Result<RocketSpec, RocketFileError> {
    read_rocket_file_in(text, None)
}

/// Reads a rocket file from disk with the data files it names (drag tables, a sounding),
/// relative to its folder.
pub fn load_rocket_file(path: &std::path::Path) -> Result<RocketSpec, RocketFileError> {
    let text = std::fs::read_to_string(path).map_err(|error| RocketFileError {
        line: 1,
        column: 1,
        message: format!("cannot read: {error}"),
    })?;
    read_rocket_file_in(
        &text,
        Some(path.parent().unwrap_or(std::path::Path::new("."))),
    )
}

/// Reads and checks a rocket file's text; data files are read from `folder`.
pub fn read_rocket_file_in(
    text: &str,
    folder: Option<&std::path::Path>,
) -> Result<RocketSpec, RocketFileError> {
    let checker = Checker {
        text,
        folder,
        warnings: std::cell::RefCell::new(Vec::new()),
    };
    let raw: RawFile = toml::from_str(text).map_err(|error| {
        let (line, column) = error
            .span()
            .map_or((1, 1), |span| position(text, span.start));
        let message = error
            .message()
            .trim()
            .replace("unknown field", "unknown key")
            .replace("missing field", "missing key")
            .replace("expected f64", "expected a number")
            .replace("expected i64", "expected a whole number");
        RocketFileError {
            line,
            column,
            message,
        }
    })?;
    let c = &checker;
    // The first value error found, in file order, is reported.
    let stages = match (&raw.rocket, raw.stage.is_empty()) {
        (Some(rocket), true) => {
            let motor = one_of(c, &rocket.get_ref().motor, &raw.motor, "[motor]")?;
            let engine = one_of(c, &rocket.get_ref().engine, &raw.engine, "[engine]")?;
            let recovery = if rocket.get_ref().recovery.is_empty() {
                &raw.recovery
            } else if raw.recovery.is_empty() {
                &rocket.get_ref().recovery
            } else {
                return c.error(
                    raw.recovery[0].span(),
                    "[[recovery]] is given twice: at the top and under [rocket]",
                );
            };
            vec![check_stage(
                c,
                rocket,
                "rocket".into(),
                motor,
                engine,
                recovery,
                true,
            )?]
        }
        (None, false) => {
            for (table, what) in [
                (raw.motor.as_ref().map(Spanned::span), "[motor]"),
                (raw.engine.as_ref().map(Spanned::span), "[engine]"),
                (raw.recovery.first().map(Spanned::span), "[[recovery]]"),
            ] {
                if let Some(span) = table {
                    return c.error(
                        span,
                        format!("with [[stage]] tables, give {what} inside a stage ([stage.motor], [stage.engine], [[stage.recovery]])"),
                    );
                }
            }
            if raw.stage.len() > 16 {
                return c.error(raw.stage[16].span(), "at most 16 stages");
            }
            let mut stages = Vec::new();
            for (index, stage) in raw.stage.iter().enumerate() {
                let inner = stage.get_ref();
                let name = inner
                    .name
                    .clone()
                    .unwrap_or_else(|| format!("stage {}", index + 1));
                stages.push(check_stage(
                    c,
                    stage,
                    name,
                    inner.motor.as_ref(),
                    inner.engine.as_ref(),
                    &inner.recovery,
                    index == 0,
                )?);
            }
            stages
        }
        (Some(rocket), false) => {
            return c.error(
                rocket.span(),
                "give [rocket] (one stage) or [[stage]] tables, not both",
            );
        }
        (None, true) => {
            return c.error(
                0..0,
                "missing key `rocket`: describe the vehicle in [rocket] (one stage) or in [[stage]] tables",
            );
        }
    };
    let launch = &raw.launch;
    let rail_length_m = optional(&launch.rail_length_m, 1.0, |v| {
        c.number(
            v,
            "rail_length_m",
            0.0,
            1e4,
            "a rail length lies between 0 and 10 km",
        )
    })?;
    let rail_effective_length_m = launch
        .rail_effective_length_m
        .as_ref()
        .map(|v| {
            c.number(
                v,
                "rail_effective_length_m",
                0.0,
                rail_length_m,
                "the effective length lies between 0 and rail_length_m",
            )
        })
        .transpose()?;
    let elevation_deg = optional(&launch.elevation_deg, 90.0, |v| {
        c.number(
            v,
            "elevation_deg",
            0.0,
            90.0,
            "the rail angle above the horizon lies between 0 and 90",
        )
    })?;
    let heading_deg = optional(&launch.heading_deg, 0.0, |v| {
        c.number(v, "heading_deg", -360.0, 360.0, "use -360 to 360 degrees")
    })?;
    let site_altitude_m = optional(&launch.site_altitude_m, 0.0, |v| {
        c.number(
            v,
            "site_altitude_m",
            -1000.0,
            1e5,
            "a site lies between -1,000 and 100,000 m",
        )
    })?;
    let environment = &raw.environment;
    let body_name = match &environment.body {
        Some(value) => c
            .choice(value, "body", &["earth", "moon", "mars"])?
            .to_string(),
        None => "earth".into(),
    };
    let body = match body_name.as_str() {
        "moon" => Body::MOON,
        "mars" => Body::MARS,
        _ => Body::EARTH,
    };
    let atmosphere_name = match (&environment.atmosphere, &environment.sounding) {
        (Some(value), Some(_)) => {
            return c.error(
                value.span(),
                "give atmosphere or sounding, not both (a sounding is the atmosphere)",
            );
        }
        (None, Some(_)) => "sounding".to_string(),
        (Some(value), None) => c
            .choice(
                value,
                "atmosphere",
                &["us1976", "isothermal", "constant", "mars", "vacuum"],
            )?
            .to_string(),
        (None, None) => match body_name.as_str() {
            "moon" => "vacuum".into(),
            "mars" => "mars".into(),
            _ => "us1976".into(),
        },
    };
    let temperature_offset_k = optional(&environment.temperature_offset_k, 0.0, |v| {
        c.number(
            v,
            "temperature_offset_k",
            -100.0,
            100.0,
            "use -100 to 100 K",
        )
    })?;
    let scale_height_m = optional(&environment.scale_height_m, 8500.0, |v| {
        c.positive(v, "scale_height_m", "m")
    })?;
    let sounding = match &environment.sounding {
        Some(file) => {
            let text = c.data_file(file, "sounding")?;
            let sounding = match thrust_sim::read_sounding(&text) {
                Ok(sounding) => sounding,
                Err(message) => {
                    return c.error(
                        file.span(),
                        format!("sounding \"{}\": {message}", file.get_ref()),
                    );
                }
            };
            if let Some(value) = environment
                .wind_mps
                .as_ref()
                .or(environment.wind_from_deg.as_ref())
            {
                return c.error(
                    value.span(),
                    "the sounding gives the wind: leave out wind_mps and wind_from_deg",
                );
            }
            if let Some(lowest) = sounding.levels().first()
                && site_altitude_m < lowest.height_asl_m
            {
                c.warn(format!(
                    "sounding \"{}\": the pad ({site_altitude_m} m) is below its lowest level ({} m): extrapolated down by the US 1976 shape",
                    file.get_ref(),
                    lowest.height_asl_m
                ));
            }
            Some(std::sync::Arc::new(sounding))
        }
        None => None,
    };
    let atmosphere = match atmosphere_name.as_str() {
        "sounding" => match sounding {
            Some(sounding) => Atmosphere::Sounding(sounding),
            None => Atmosphere::Vacuum,
        },
        "isothermal" => Atmosphere::Isothermal { scale_height_m },
        "constant" => Atmosphere::Constant,
        "mars" => Atmosphere::Mars,
        "vacuum" => Atmosphere::Vacuum,
        _ => Atmosphere::Us1976 {
            temperature_offset_k,
        },
    };
    let gravity = match &environment.gravity {
        Some(value) => match c.choice(value, "gravity", &["constant", "inverse-square"])? {
            "inverse-square" => GravityModel::InverseSquare,
            _ => GravityModel::Constant,
        },
        None => GravityModel::Constant,
    };
    let wind_mps = optional(&environment.wind_mps, 0.0, |v| {
        c.number(
            v,
            "wind_mps",
            0.0,
            200.0,
            "a wind speed lies between 0 and 200 m/s",
        )
    })?;
    let wind_from_deg = optional(&environment.wind_from_deg, 0.0, |v| {
        c.number(v, "wind_from_deg", -360.0, 360.0, "use -360 to 360 degrees")
    })?;
    let simulation = &raw.simulation;
    let guidance = match &raw.guidance {
        Some(table) => check_guidance(c, table, elevation_deg)?,
        None => Guidance::GravityTurn,
    };
    let single_motor = stages.len() == 1
        && matches!(
            stages[0].propulsion,
            PropulsionSpec::Motors { count: 1, .. }
        );
    let needs_plane = if !single_motor {
        Some("a vehicle with stages, an engine or a cluster")
    } else if elevation_deg != 90.0 {
        Some("a tilted rail")
    } else if raw.guidance.is_some() {
        Some("[guidance]")
    } else {
        None
    };
    let flight_model = match &simulation.model {
        Some(value) => {
            let model = c.choice(value, "model", &["1dof", "3dof"])?;
            if let (Some(reason), "1dof") = (needs_plane, model) {
                return c.error(
                    value.span(),
                    format!("{reason} needs the planar model: use model = \"3dof\""),
                );
            }
            model.to_string()
        }
        None if needs_plane.is_some() => "3dof".into(),
        None => "1dof".into(),
    };
    let method = match &simulation.integrator {
        Some(value) => c
            .choice(value, "integrator", &Method::NAMES)?
            .parse::<Method>()
            .unwrap_or(Method::Dp45),
        None => Method::Dp45,
    };
    let tolerance = |v: &Spanned<f64>, key| {
        c.number(v, key, 1e-15, 1.0, "a tolerance lies between 1e-15 and 1")
    };
    let stop = match &simulation.stop {
        Some(value) => match c.choice(value, "stop", &["apogee", "landing"])? {
            "apogee" => Stop::Apogee,
            _ => Stop::Landing,
        },
        None => Stop::Landing,
    };
    Ok(RocketSpec {
        name: raw.name,
        stages,
        guidance,
        rail_length_m,
        rail_effective_length_m,
        elevation_deg,
        heading_deg,
        site_altitude_m,
        body,
        body_name,
        atmosphere,
        atmosphere_name,
        gravity,
        wind_mps,
        wind_from_deg,
        flight_model,
        method,
        dt_s: optional(&simulation.dt_s, 0.001, |v| {
            c.number(v, "dt_s", 1e-9, 10.0, "a step lies between 1e-9 and 10 s")
        })?,
        rtol: optional(&simulation.rtol, 1e-8, |v| tolerance(v, "rtol"))?,
        atol: optional(&simulation.atol, 1e-8, |v| tolerance(v, "atol"))?,
        stop,
        max_time_s: optional(&simulation.max_time_s, 3600.0, |v| {
            c.number(
                v,
                "max_time_s",
                1e-3,
                1e7,
                "a time guard lies between 0.001 s and 10^7 s",
            )
        })?,
        dispersion: check_dispersion(c, &raw.dispersion)?,
        warnings: checker.warnings.take(),
    })
}

impl RocketSpec {
    /// The motor table of a one-stage rocket with one motor (what the 1-DOF model, the
    /// motor guide and the Monte Carlo fly); `None` for stages, engines and clusters.
    pub fn single_motor(&self) -> Option<&MotorSpec> {
        match self.stages.as_slice() {
            [
                StageSpec {
                    propulsion: PropulsionSpec::Motors { motor, count: 1 },
                    ..
                },
            ] => Some(motor),
            _ => None,
        }
    }

    /// The first stage's airframe and recovery.
    pub fn vehicle(&self) -> Vehicle {
        self.stages
            .first()
            .map_or_else(Vehicle::default, |stage| stage.airframe.clone())
    }

    /// Body, atmosphere, gravity, site and wind of this file.
    pub fn environment(&self) -> Environment {
        Environment {
            body: self.body,
            gravity: self.gravity,
            atmosphere: self.atmosphere.clone(),
            site_altitude_m: self.site_altitude_m,
            wind_mps: self.wind_mps,
            wind_from_deg: self.wind_from_deg,
        }
    }

    /// The launch rail of this file.
    pub fn launch(&self) -> Launch {
        Launch {
            rail_length_m: self.rail_effective_length_m.unwrap_or(self.rail_length_m),
            elevation_deg: self.elevation_deg,
            heading_deg: self.heading_deg,
        }
    }

    /// The integration settings of this file (no recording).
    pub fn settings(&self) -> Settings {
        Settings {
            method: self.method,
            dt_s: self.dt_s,
            rtol: self.rtol,
            atol: self.atol,
            stop: self.stop,
            max_time_s: self.max_time_s,
            record: false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "name = \"Alpha\"\n[rocket]\ndry_mass_kg = 0.034\ndiameter_m = 0.0248\ncd = 0.75\n[motor]\nname = \"C6-5\"\n";

    #[test]
    fn unknown_keys_name_the_key_and_line() {
        let error = read_rocket_file(&format!("{GOOD}colour = \"red\"\n")).unwrap_err();
        assert_eq!(error.line, 8);
        assert!(
            error.message.contains("unknown key `colour`"),
            "{}",
            error.message
        );
    }

    #[test]
    fn values_are_checked_where_they_stand() {
        let error = read_rocket_file(&GOOD.replace("0.0248", "0")).unwrap_err();
        assert_eq!((error.line, error.column), (4, 14));
        assert!(error.message.contains("diameter_m = 0: must be above 0 m"));
        let error = read_rocket_file(&format!("{GOOD}[[recovery]]\ncd = 0.8\n")).unwrap_err();
        assert!(
            error.message.contains("needs cd and diameter_m"),
            "{}",
            error.message
        );
        let missing = read_rocket_file("[rocket]\ndry_mass_kg = 1\ndiameter_m = 0.1\ncd = 0.5\n")
            .unwrap_err();
        assert!(
            missing.message.contains("[motor] needs file"),
            "{}",
            missing.message
        );
        assert_eq!((missing.line, missing.column), (1, 1));
    }

    #[test]
    fn defaults_follow_the_table() {
        let spec = read_rocket_file(GOOD).unwrap();
        assert_eq!(spec.rail_length_m, 1.0);
        assert_eq!(spec.elevation_deg, 90.0);
        assert_eq!(
            spec.atmosphere,
            Atmosphere::Us1976 {
                temperature_offset_k: 0.0
            }
        );
        assert_eq!(spec.method, Method::Dp45);
        assert_eq!(
            (spec.dt_s, spec.rtol, spec.atol, spec.max_time_s),
            (0.001, 1e-8, 1e-8, 3600.0)
        );
        assert_eq!(spec.stop, Stop::Landing);
        let moon = read_rocket_file(&format!("{GOOD}[environment]\nbody = \"moon\"\n")).unwrap();
        assert_eq!(moon.atmosphere, Atmosphere::Vacuum);
    }
}
