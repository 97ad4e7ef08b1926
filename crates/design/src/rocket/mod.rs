//! The rocket file (TOML): every key of the documented table, unknown keys refused with
//! their line, every value checked with its position.

use thrust_interp::ModelKind;
use thrust_parser::Span;
use thrust_sim::{
    Atmosphere, Body, Deploy, Drag, Environment, FlightModel, G0_MPS2, GravityModel, Guidance,
    Launch, LiquidEngine, Method, RecoveryDevice, Settings, Stop, Vehicle,
};
use toml::Spanned;

/// A problem in a rocket file, with its position.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{span}: {message}")]
pub struct RocketFileError {
    /// Where (line and column from 1), the motor files' `Span`.
    pub span: Span,
    /// What is wrong and how to fix it.
    pub message: String,
    /// The text of the line it is on (empty where there is none), for a caret display.
    pub line_text: String,
}

mod check;
mod parts;
mod raw;

use check::*;
use raw::*;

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
    /// The thrust model (`linear`, `spline`, or `quartic` with its degree).
    pub thrust_model: ModelKind,
    /// Replaces the file's propellant mass (as weighed), kg.
    pub propellant_mass_kg: Option<f64>,
    /// Replaces the file's loaded motor mass (as weighed), kg.
    pub total_mass_kg: Option<f64>,
    /// Where it sits among the parts.
    pub placement: MotorPlacement,
    /// `format = "eng" | "rse" | "csv"`: how the file is read; `None`: by its content.
    pub format: Option<thrust_parser::SourceFormat>,
    /// A CSV curve's casing diameter (`diameter_mm`, metadata only; its length is
    /// `length_m`), mm.
    pub diameter_mm: Option<f64>,
    /// The curve edits asked for (`clip_time_s`, `thrust_start_s`,
    /// `hold_until_first_point`, `impulse_factor`, `burn_time_factor`).
    pub curve_edit: thrust_interp::CurveEdit,
    /// A CSV curve's negative thrusts read as zero (`clamp_negative`; the CSV reader does it,
    /// with a note).
    pub clamp_negative: bool,
    /// How the propellant leaves (`mass_flow`, with a hybrid's `oxidizer_kg`, `tank_time_s`,
    /// `grain_kg`).
    pub mass_flow: thrust_sim::MassFlow,
}

/// What drives a stage, as the file gives it (motors are found by the caller).
#[derive(Debug, Clone, PartialEq)]
// One value per stage: the size of the motor variant does not matter.
#[allow(clippy::large_enum_variant)]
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

/// A stage described by its parts, with what the file gives besides them.
#[derive(Debug, Clone, PartialEq)]
pub struct StageParts {
    /// The stage's own parts.
    pub airframe: thrust_aero::AirframeSpec,
    /// Its packed recovery devices (`[[recovery]] mass_kg`, `position_m`): mass, kg, and CG,
    /// m from the nose tip.
    pub packed: Vec<(f64, f64)>,
    /// `dry_mass_kg` as given: it overrides the parts' total.
    pub dry_mass_override_kg: Option<f64>,
    /// `cg_m` as given: it overrides the parts' CG.
    pub cg_override_m: Option<f64>,
    /// `inertia_kgm2 = [longitudinal, roll]` as given, about the CG.
    pub inertia_override_kgm2: Option<[f64; 2]>,
    /// The file gives the drag (`cd`, `cd_mach`, `cd_mach_file`): the build-up is not used.
    pub drag_given: bool,
    /// The file gives the reference diameter.
    pub diameter_given: bool,
}

/// Where a motor sits in an airframe described by parts, and its own mass distribution.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MotorPlacement {
    /// The motor's aft end (nozzle exit) from the nose tip, m; `None`: flush with the
    /// airframe's aft end.
    pub position_m: Option<f64>,
    /// Its length, m; `None`: the motor file's.
    pub length_m: Option<f64>,
    /// CG of its hardware from the nose tip, m; `None`: mid-length.
    pub dry_cg_m: Option<f64>,
    /// CG of its propellant from the nose tip, m; `None`: mid-length. A hybrid
    /// (`mass_flow = "hybrid"`) gives its grain's here (`grain_cg_m`).
    pub propellant_cg_m: Option<f64>,
    /// CG of a hybrid's oxidiser from the nose tip, m; `None`: mid-length.
    pub oxidizer_cg_m: Option<f64>,
    /// `[longitudinal, roll]` of the hardware about its CG, kg·m²; `None`: a thin tube.
    pub dry_inertia_kgm2: Option<[f64; 2]>,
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
    /// Drops at apogee (`separation = "apogee"`: the stage below a payload) instead.
    pub separates_at_apogee: bool,
    /// Its own Monte Carlo spreads (`[stage.dispersion]`), over the file's `[dispersion]`.
    pub dispersion: crate::dispersion::Dispersion,
    /// The stage's parts, when it is described by them (`[[part]]`).
    pub parts: Option<StageParts>,
    /// Where each of its `[[recovery]]` tables starts in the file (for findings about them).
    pub recovery_spans: Vec<Span>,
    /// What its power-off and power-on drag tables are, for findings about them.
    pub drag_labels: [String; 2],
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
    /// Held on the pad until this long after ignition, s (`[launch] hold_down_s`).
    pub hold_down_s: f64,
    /// The pad's latitude, degrees north (`[launch] latitude_deg`).
    pub latitude_deg: Option<f64>,
    /// The pad's longitude, degrees east (`[launch] longitude_deg`).
    pub longitude_deg: Option<f64>,
    /// The body.
    pub body: Body,
    /// Atmosphere model.
    pub atmosphere: Atmosphere,
    /// Gravity model.
    pub gravity: GravityModel,
    /// Wind speed, m/s.
    pub wind_mps: f64,
    /// Wind from, degrees.
    pub wind_from_deg: f64,
    /// The equations of motion.
    pub flight_model: FlightModel,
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
    pub warnings: Vec<thrust_parser::Diagnostic>,
    /// For each stage, the airframe of the stack it carries (that stage and those above it),
    /// when the stages are described by parts.
    pub stacks: Vec<Option<thrust_aero::Airframe>>,
}

/// Reads and checks a rocket file's text.
///
/// ```
/// let text = "[rocket]\ndry_mass_kg = 0.034\ndiameter_m = 0.0248\ncd = 0.75\n\n[motor]\nname = \"C6-5\"\n";
/// let spec = thrust_design::read_rocket_file(text)?;
/// assert_eq!((spec.stages[0].airframe.dry_mass_kg, spec.rail_length_m), (0.034, 1.0));
/// assert_eq!(spec.single_motor().map(|m| m.thrust_model.name()), Some("linear"));
/// assert_eq!(spec.flight_model, thrust_sim::FlightModel::OneDof);
/// let error = thrust_design::read_rocket_file(&text.replace("0.034", "-1")).unwrap_err();
/// assert_eq!((error.span.line, error.span.column), (2, 15));
/// # Ok::<(), thrust_design::RocketFileError>(())
/// ```
pub fn read_rocket_file(text: &str) -> Result<RocketSpec, RocketFileError> {
    read_rocket_file_in(text, None)
}

/// Reads a rocket file from disk with the data files it names (drag tables, a sounding),
/// relative to its folder.
pub fn load_rocket_file(path: &std::path::Path) -> Result<RocketSpec, RocketFileError> {
    let text = std::fs::read_to_string(path).map_err(|error| RocketFileError {
        span: Span::new(1, 1),
        message: format!("cannot read: {error}"),
        line_text: String::new(),
    })?;
    read_rocket_file_in(
        &text,
        Some(path.parent().unwrap_or(std::path::Path::new("."))),
    )
}

/// A TOML error made actionable: the nearest known key for a misspelt one, and a table of
/// devices or stages written with single brackets.
///
/// ```
/// # use thrust_design::explain_toml_error as explained;
/// let misspelt = "unknown key `dry_mass`, expected one of `name`, `dry_mass_kg`, `diameter_m`";
/// assert!(explained(misspelt, "dry_mass = 0.1").ends_with("did you mean `dry_mass_kg`?"));
/// let single = explained("invalid type: map, expected a sequence", "[recovery]");
/// assert!(single.contains("[[recovery]]"));
/// ```
pub fn explain_toml_error(message: &str, line_text: &str) -> String {
    if let Some(rest) = message.strip_prefix("unknown key `")
        && let Some((key, expected)) = rest.split_once("`, expected one of ")
    {
        let known: Vec<&str> = expected.split(", ").map(|k| k.trim_matches('`')).collect();
        return match nearest(key, &known) {
            Some(k) => format!("{message}; did you mean `{k}`?"),
            None => message.to_string(),
        };
    }
    if message.starts_with("invalid type: map, expected a sequence")
        && let Some(name) = line_text
            .strip_prefix('[')
            .and_then(|t| t.strip_suffix(']'))
            .filter(|t| !t.starts_with('['))
    {
        return format!(
            "[{name}] is a list of tables: write [[{name}]] (double brackets), once per item"
        );
    }
    message.to_string()
}

/// Levenshtein distance between two short names.
/// The known word nearest a misspelt one, if any is near enough.
pub(crate) fn nearest<'k>(word: &str, known: &[&'k str]) -> Option<&'k str> {
    // A word that runs on past a known one ("balsawood") or stops short of it ("dry_mass")
    // means that one.
    let affix = |k: &str| word.starts_with(k) || k.starts_with(word);
    known
        .iter()
        .map(|k| (if affix(k) { 0 } else { edit_distance(word, k) }, *k))
        .min()
        .filter(|(distance, k)| *distance <= 3.max(k.len() / 3))
        .map(|(_, k)| k)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut previous = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let substitution = previous + usize::from(ca != *cb);
            previous = row[j + 1];
            row[j + 1] = substitution.min(row[j] + 1).min(row[j + 1] + 1);
        }
    }
    row[b.len()]
}

/// Reads and checks a rocket file's text; data files are read from `folder`.
pub fn read_rocket_file_in(
    text: &str,
    folder: Option<&std::path::Path>,
) -> Result<RocketSpec, RocketFileError> {
    match folder {
        Some(folder) => read_rocket_file_with(text, &crate::Folder(folder)),
        None => read_rocket_text(text, None),
    }
}

/// Reads and checks a rocket file's text, its data files from `files` (bytes a caller
/// holds, or a folder).
///
/// ```
/// use thrust_design::{InMemory, read_rocket_file_with};
/// let text = "[rocket]\ndry_mass_kg = 0.034\ndiameter_m = 0.0248\ncd_mach_file = \"drag.csv\"\n[motor]\nname = \"C6-5\"\n";
/// let files = InMemory::from([("drag.csv".to_string(), b"0.1,0.5\n0.5,0.6\n".to_vec())]);
/// let spec = read_rocket_file_with(text, &files)?;
/// assert_eq!(spec.stages[0].airframe.drag, thrust_sim::Drag::MachTable(vec![(0.1, 0.5), (0.5, 0.6)]));
/// let missing = read_rocket_file_with(text, &InMemory::default()).unwrap_err();
/// assert_eq!(missing.span.line, 4);
/// # Ok::<(), thrust_design::RocketFileError>(())
/// ```
pub fn read_rocket_file_with(
    text: &str,
    files: &dyn crate::DataFiles,
) -> Result<RocketSpec, RocketFileError> {
    read_rocket_text(text, Some(files))
}

fn read_rocket_text(
    text: &str,
    files: Option<&dyn crate::DataFiles>,
) -> Result<RocketSpec, RocketFileError> {
    let checker = Checker {
        text,
        files,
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
        let line_text = text
            .lines()
            .nth(line.saturating_sub(1) as usize)
            .unwrap_or("");
        RocketFileError {
            span: Span::new(line, column),
            message: explain_toml_error(&message, line_text.trim()),
            line_text: line_text.to_string(),
        }
    })?;
    let c = &checker;
    // The first value error found, in file order, is reported.
    let mut stages = match (&raw.rocket, raw.stage.is_empty()) {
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
            let stages = vec![check_stage(
                c,
                rocket,
                "rocket".into(),
                StageTables {
                    motor,
                    engine,
                    recovery,
                    parts: &raw.part,
                },
                true,
            )?];
            check_apogee_separation(c, std::slice::from_ref(rocket), &stages)?;
            stages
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
                    StageTables {
                        motor: inner.motor.as_ref(),
                        engine: inner.engine.as_ref(),
                        recovery: &inner.recovery,
                        parts: &inner.part,
                    },
                    index == 0,
                )?);
            }
            check_apogee_separation(c, &raw.stage, &stages)?;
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
    let degrees = |value: &Option<Spanned<f64>>, key: &str, limit: f64| {
        value
            .as_ref()
            .map(|v| {
                c.number(
                    v,
                    key,
                    -limit,
                    limit,
                    &format!("use -{limit} to {limit} degrees"),
                )
            })
            .transpose()
    };
    let latitude_deg = degrees(&launch.latitude_deg, "latitude_deg", 90.0)?;
    let hold_down_s = optional(&launch.hold_down_s, 0.0, |v| {
        c.number(
            v,
            "hold_down_s",
            0.0,
            60.0,
            "a hold-down between 0 and 60 s",
        )
    })?;
    let longitude_deg = degrees(&launch.longitude_deg, "longitude_deg", 180.0)?;
    let environment = &raw.environment;
    let body_name = match &environment.body {
        Some(value) => c
            .choice(value, "body", &["earth", "moon", "mars"])?
            .to_string(),
        None => "earth".into(),
    };
    let mut body = match body_name.as_str() {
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
                c.warn(
                    "sounding_extended",
                    thrust_parser::Severity::Note,
                    file.span(),
                    format!(
                    "sounding \"{}\": the pad ({site_altitude_m} m) is below its lowest level ({} m): extrapolated down by the US 1976 shape",
                    file.get_ref(),
                    lowest.height_asl_m
                ),
                );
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
    let mut gravity = match &environment.gravity {
        Some(value) => match c.choice(
            value,
            "gravity",
            &["constant", "inverse-square", "latitude"],
        )? {
            "inverse-square" => GravityModel::InverseSquare,
            "latitude" => {
                let Some(latitude) = latitude_deg else {
                    return c.error(
                        value.span(),
                        "gravity = \"latitude\" needs the pad's [launch] latitude_deg",
                    );
                };
                if body_name != "earth" {
                    return c.error(
                        value.span(),
                        "gravity = \"latitude\" is Earth's normal gravity",
                    );
                }
                body.surface_gravity_mps2 = thrust_sim::normal_gravity_mps2(latitude);
                GravityModel::FreeAir
            }
            _ => GravityModel::Constant,
        },
        None => GravityModel::Constant,
    };
    // A fixed value wins over the model.
    if let Some(value) = &environment.gravity_mps2 {
        body.surface_gravity_mps2 = c.number(
            value,
            "gravity_mps2",
            0.01,
            100.0,
            "a gravity between 0.01 and 100 m/s² (Earth's is about 9.81)",
        )?;
        gravity = GravityModel::Constant;
    }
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
    // A weather observation at the pad: one level, the US 1976 shape above it.
    let atmosphere = match (
        &environment.surface_pressure_pa,
        &environment.surface_temperature_k,
    ) {
        (None, None) => atmosphere,
        (Some(pressure), Some(temperature)) => {
            if let Some(value) = environment
                .atmosphere
                .as_ref()
                .or(environment.sounding.as_ref())
            {
                return c.error(
                    value.span(),
                    "a surface observation (surface_pressure_pa, surface_temperature_k) is the atmosphere: leave out atmosphere and sounding",
                );
            }
            let pressure_pa = c.number(
                pressure,
                "surface_pressure_pa",
                1000.0,
                120_000.0,
                "a pressure in pascals between 1,000 and 120,000 (1013 hPa is 101300 Pa)",
            )?;
            let temperature_k = c.number(
                temperature,
                "surface_temperature_k",
                150.0,
                350.0,
                "a temperature in kelvin between 150 and 350 (15 °C is 288.15 K)",
            )?;
            let (wind_east_mps, wind_north_mps) =
                thrust_sim::wind_components_mps(wind_mps, wind_from_deg);
            let level = thrust_sim::Level {
                height_asl_m: site_altitude_m,
                pressure_pa,
                temperature_k,
                wind_east_mps,
                wind_north_mps,
            };
            match thrust_sim::Sounding::new(vec![level]) {
                Ok(sounding) => Atmosphere::Sounding(std::sync::Arc::new(sounding)),
                Err(error) => return c.error(pressure.span(), error.to_string()),
            }
        }
        (Some(one), None) | (None, Some(one)) => {
            return c.error(
                one.span(),
                "a surface observation needs both surface_pressure_pa and surface_temperature_k",
            );
        }
    };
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
    let mut flight_model = match &simulation.model {
        Some(value) => {
            let model = c.choice(value, "model", &["1dof", "3dof", "6dof"])?;
            if let (Some(reason), "1dof") = (needs_plane, model) {
                return c.error(
                    value.span(),
                    format!("{reason} needs the planar model: use model = \"3dof\""),
                );
            }
            match model {
                "3dof" => FlightModel::ThreeDof,
                "6dof" => FlightModel::SixDof,
                _ => FlightModel::OneDof,
            }
        }
        None if needs_plane.is_some() => FlightModel::ThreeDof,
        None => FlightModel::OneDof,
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
    let stacks = resolve_stacks(c, &raw, &mut stages)?;
    // A one-stage rocket described by parts with fins flies as a rigid body unless the file
    // names a model (DESIGN §8).
    if simulation.model.is_none()
        && stages.len() == 1
        && matches!(stages[0].propulsion, PropulsionSpec::Motors { .. })
        && stacks
            .first()
            .and_then(Option::as_ref)
            .is_some_and(|stack| !stack.fin_sets().is_empty())
    {
        flight_model = FlightModel::SixDof;
    }
    if flight_model == FlightModel::SixDof {
        let span = raw.simulation.model.as_ref().map_or(0..0, Spanned::span);
        if stacks.first().is_none_or(Option::is_none) || stages.len() != 1 {
            return c.error(
                span,
                "model = \"6dof\" flies a one-stage rocket described by its parts ([[part]] tables)",
            );
        }
        if !matches!(stages[0].propulsion, PropulsionSpec::Motors { .. }) {
            return c.error(span, "model = \"6dof\" flies a rocket on solid motors");
        }
    }
    Ok(RocketSpec {
        stacks,
        name: raw.name,
        stages,
        guidance,
        rail_length_m,
        rail_effective_length_m,
        elevation_deg,
        heading_deg,
        site_altitude_m,
        hold_down_s,
        latitude_deg,
        longitude_deg,
        body,
        atmosphere,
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
        dispersion: check_dispersion(c, raw.dispersion.as_ref())?,
        warnings: checker.warnings.take(),
    })
}

/// The highest Mach of the drag table a rocket described by parts flies with.
pub const BUILD_UP_MAX_MACH: f64 = 5.0;

/// For each stage of a rocket described by parts, the airframe of the stack it carries (its
/// parts and those of the stages above, the top stage's first), and the stage's dry mass,
/// reference area and drag from it where the file gives none.
fn resolve_stacks(
    c: &Checker<'_>,
    raw: &RawFile,
    stages: &mut [StageSpec],
) -> Result<Vec<Option<thrust_aero::Airframe>>, RocketFileError> {
    let raw_parts: Vec<(&[Spanned<RawPart>], std::ops::Range<usize>)> = if raw.stage.is_empty() {
        vec![(
            raw.part.as_slice(),
            raw.rocket.as_ref().map_or(0..0, Spanned::span),
        )]
    } else {
        raw.stage
            .iter()
            .map(|s| (s.get_ref().part.as_slice(), s.span()))
            .collect()
    };
    if !raw.stage.is_empty() && !raw.part.is_empty() {
        return c.error(
            raw.part[0].span(),
            "with [[stage]] tables, give each stage's parts as [[stage.part]]",
        );
    }
    if stages.iter().all(|s| s.parts.is_none()) {
        return Ok(vec![None; stages.len()]);
    }
    if let Some(j) = stages.iter().position(|s| s.parts.is_none()) {
        return c.error(
            raw_parts[j].1.clone(),
            format!(
                "{}: describe every stage by its parts ([[stage.part]]) or none",
                stages[j].name
            ),
        );
    }
    let top = stages.len() - 1;
    let mut stacks = Vec::with_capacity(stages.len());
    for j in 0..stages.len() {
        // The stack from the top stage down to stage j: (stage, part index) of each part.
        let mut owners = Vec::new();
        let mut parts = Vec::new();
        for k in (j..=top).rev() {
            if let Some(own) = &stages[k].parts {
                for (index, part) in own.airframe.parts.iter().enumerate() {
                    owners.push((k, index));
                    parts.push(part.clone());
                }
            }
        }
        let own = stages[j].parts.as_ref();
        let spec = thrust_aero::AirframeSpec {
            parts,
            finish: stages[top]
                .parts
                .as_ref()
                .map_or_else(Default::default, |p| p.airframe.finish),
            reference_diameter_m: own.filter(|p| p.diameter_given).map(|_| {
                (4.0 * stages[j].airframe.reference_area_m2 / std::f64::consts::PI).sqrt()
            }),
        };
        let airframe = thrust_aero::Airframe::new(&spec).map_err(|error| {
            let at = error.part.and_then(|i| owners.get(i)).copied();
            match at {
                Some((k, index)) => parts::airframe_error(
                    c,
                    raw_parts[k].0,
                    &thrust_aero::AeroError {
                        part: Some(index),
                        ..error.clone()
                    },
                    raw_parts[k].1.clone(),
                ),
                None => c.positioned(
                    raw_parts[j].1.clone(),
                    format!("{}: {}", stages[j].name, error.message),
                ),
            }
        })?;
        stacks.push(airframe);
    }
    let counts: Vec<usize> = stages
        .iter()
        .map(|s| s.parts.as_ref().map_or(0, |p| p.airframe.parts.len()))
        .collect();
    for (j, stage) in stages.iter_mut().enumerate() {
        let Some(own) = &stage.parts else { continue };
        let stack = &stacks[j];
        if own.dry_mass_override_kg.is_none() {
            // This stage's parts within the full stack (the stages above come first), and its
            // packed devices.
            let first = &stacks[0];
            let offset: usize = counts[j + 1..].iter().sum();
            let count = own.airframe.parts.len();
            let parts_kg: f64 = first.part_masses()[offset.min(first.part_masses().len())..]
                .iter()
                .take(count)
                .map(|m| m.mass.mass_kg)
                .sum();
            let packed_kg: f64 = own.packed.iter().map(|(m, _)| m).sum();
            stage.airframe.dry_mass_kg = parts_kg + packed_kg;
        }
        if !own.diameter_given {
            stage.airframe.reference_area_m2 = stack.reference_area_m2();
        }
        if !own.drag_given {
            stage.airframe.drag = Drag::MachTable(
                stack
                    .vs_mach(BUILD_UP_MAX_MACH, 0.0)
                    .into_iter()
                    .map(|row| (row.mach, row.cd_power_off))
                    .collect(),
            );
        }
        if stage.airframe.dry_mass_kg <= 0.0 {
            return c.error(
                raw_parts[j].1.clone(),
                format!(
                    "{}: its parts weigh nothing; give materials, mass_kg or dry_mass_kg",
                    stage.name
                ),
            );
        }
    }
    Ok(stacks.into_iter().map(Some).collect())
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
            guided_length_m: self.guided_length_m(),
            elevation_deg: self.elevation_deg,
            heading_deg: self.heading_deg,
            hold_down_s: self.hold_down_s,
        }
    }

    /// How far the rocket slides along the rail before it flies free, m: `rail_effective_length_m`
    /// when given; else, for a rocket described by parts with lugs or rail buttons, until the
    /// foremost guide passes the rail's end, the rocket starting with its aft end (or the
    /// nozzle, if it stands out) at the rail's foot, as RocketPy takes it; else the rail's
    /// length.
    pub fn guided_length_m(&self) -> f64 {
        if let Some(given) = self.rail_effective_length_m {
            return given;
        }
        let Some(Some(stack)) = self.stacks.first() else {
            return self.rail_length_m;
        };
        let Some(forward_m) = stack.forward_guide_m() else {
            return self.rail_length_m;
        };
        let nozzle_m = match self.stages.first().map(|s| &s.propulsion) {
            Some(PropulsionSpec::Motors { motor, .. }) => motor.placement.position_m,
            _ => None,
        };
        let aft_m = nozzle_m.map_or(stack.length_m(), |n| n.max(stack.length_m()));
        (self.rail_length_m - (aft_m - forward_m)).max(0.0)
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
            steady_descent: false,
            coast_method: None,
            coast_tolerances: None,
            interpolated_events: false,
            impulse_frame: false,
            maxima: true,
            deadline: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "name = \"Alpha\"\n[rocket]\ndry_mass_kg = 0.034\ndiameter_m = 0.0248\ncd = 0.75\n[motor]\nname = \"C6-5\"\n";

    #[test]
    fn rail_buttons_end_the_guided_travel_when_the_forward_one_leaves_the_rail() {
        let parts = "[rocket]\ndry_mass_kg = 1.0\ncd = 0.5\n[motor]\nname = \"C6-5\"\n\
                     [[part]]\nkind = \"nose\"\nlength_m = 0.2\ndiameter_m = 0.05\n\
                     [[part]]\nkind = \"body\"\nlength_m = 0.8\ndiameter_m = 0.05\n\
                     [[part]]\nkind = \"fins\"\ncount = 3\nroot_chord_m = 0.1\ntip_chord_m = 0.05\nspan_m = 0.05\nposition_m = 0.9\n";
        let with = |extra: &str| {
            read_rocket_file(&format!("{parts}{extra}"))
                .unwrap()
                .guided_length_m()
        };
        // Aft end at 1.0 m from the tip, the forward button at 0.55 m: 2.0 - 0.45 of travel.
        let buttons = "[[part]]\nkind = \"rail_button\"\npositions_m = [0.9, 0.55]\n[launch]\nrail_length_m = 2.0\n";
        assert!((with(buttons) - 1.55).abs() < 1e-12);
        // A motor standing 0.03 m out of the airframe starts at the rail's foot.
        let stand_out = read_rocket_file(
            &format!("{parts}{buttons}").replace("\"C6-5\"\n", "\"C6-5\"\nposition_m = 1.03\n"),
        )
        .unwrap()
        .guided_length_m();
        assert!((stand_out - 1.52).abs() < 1e-12);
        // A lug holds until its aft end passes: fore end 0.5 m, 0.1 m long.
        let lug = "[[part]]\nkind = \"lug\"\nlength_m = 0.1\ndiameter_m = 0.005\nposition_m = 0.5\n[launch]\nrail_length_m = 2.0\n";
        assert!((with(lug) - 1.6).abs() < 1e-12);
        // Without guides, or with the effective length given, as before.
        assert_eq!(with("[launch]\nrail_length_m = 2.0\n"), 2.0);
        let given = buttons.replace(
            "rail_length_m = 2.0\n",
            "rail_length_m = 2.0\nrail_effective_length_m = 1.9\n",
        );
        assert_eq!(with(&given), 1.9);
        // A rail shorter than the buttons' reach guides nothing.
        assert_eq!(with(&buttons.replace("2.0", "0.3")), 0.0);
    }

    #[test]
    fn unknown_keys_name_the_key_and_line() {
        let error = read_rocket_file(&format!("{GOOD}colour = \"red\"\n")).unwrap_err();
        assert_eq!(error.span.line, 8);
        assert!(
            error.message.contains("unknown key `colour`"),
            "{}",
            error.message
        );
    }

    #[test]
    fn values_are_checked_where_they_stand() {
        let error = read_rocket_file(&GOOD.replace("0.0248", "0")).unwrap_err();
        assert_eq!((error.span.line, error.span.column), (4, 14));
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
        assert_eq!((missing.span.line, missing.span.column), (1, 1));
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
