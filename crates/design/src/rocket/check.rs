//! From the raw file to checked values: each key's value tested with its position, data
//! files read, the hints a rocketeer needs.

use super::raw::*;
use super::*;
use thrust_interp::ModelKind;
use thrust_parser::{Diagnostic, Severity};

pub(crate) fn position(text: &str, offset: usize) -> (u32, u32) {
    let prefix = &text[..offset.min(text.len())];
    let line = 1 + prefix.matches('\n').count();
    let column = 1 + prefix.rsplit('\n').next().map_or(0, |l| l.chars().count());
    (
        u32::try_from(line).unwrap_or(u32::MAX),
        u32::try_from(column).unwrap_or(u32::MAX),
    )
}

pub(crate) struct Checker<'a> {
    pub(crate) text: &'a str,
    /// Where the data files it names come from.
    pub(crate) files: Option<&'a dyn crate::DataFiles>,
    /// Fix-ups made while reading data files.
    pub(crate) warnings: std::cell::RefCell<Vec<Diagnostic>>,
}

impl Checker<'_> {
    /// The text of a data file named at `key`, relative to the rocket file.
    pub(crate) fn data_file(
        &self,
        value: &Spanned<String>,
        key: &str,
    ) -> Result<String, RocketFileError> {
        let name = value.get_ref();
        let Some(files) = self.files else {
            return self.error(
                value.span(),
                format!("{key} = \"{name}\": data files are read with the rocket file's folder (load_rocket_file)"),
            );
        };
        files
            .read(name)
            .or_else(|why| self.error(value.span(), format!("{key} = \"{name}\": {why}")))
    }

    /// A finding at the key `span` points at.
    pub(crate) fn warn(
        &self,
        code: &'static str,
        severity: Severity,
        span: std::ops::Range<usize>,
        message: String,
    ) {
        let (line, column) = position(self.text, span.start);
        self.warnings.borrow_mut().push(
            Diagnostic::new(code, severity, message)
                .at(Some(thrust_parser::Span::new(line, column))),
        );
    }

    /// A drag table from the file named at `key`.
    pub(crate) fn drag_file(
        &self,
        value: &Spanned<String>,
        key: &str,
        power_on: bool,
        columns: &thrust_sim::DragColumns<'_>,
    ) -> Result<Drag, RocketFileError> {
        let text = self.data_file(value, key)?;
        match thrust_sim::read_drag_table_with(&text, power_on, columns) {
            Ok(table) => {
                for warning in table.warnings {
                    self.warn(
                        "drag_table_fixed",
                        Severity::Note,
                        value.span(),
                        format!("{key} \"{}\": {warning}", value.get_ref()),
                    );
                }
                Ok(Drag::MachTable(table.points))
            }
            Err(message) => self.error(
                value.span(),
                format!("{key} \"{}\": {message}", value.get_ref()),
            ),
        }
    }

    pub(crate) fn error<T>(
        &self,
        span: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> Result<T, RocketFileError> {
        Err(self.positioned(span, message))
    }

    /// The error `message` at `span`.
    pub(crate) fn positioned(
        &self,
        span: std::ops::Range<usize>,
        message: impl Into<String>,
    ) -> RocketFileError {
        let (line, column) = position(self.text, span.start);
        RocketFileError {
            span: thrust_parser::Span::new(line, column),
            message: message.into(),
            line_text: self
                .text
                .lines()
                .nth(line.saturating_sub(1) as usize)
                .unwrap_or("")
                .to_string(),
        }
    }

    /// A number that must lie in `range` (with `what` for the message).
    pub(crate) fn number(
        &self,
        value: &Spanned<f64>,
        key: &str,
        low: f64,
        high: f64,
        what: &str,
    ) -> Result<f64, RocketFileError> {
        let v = *value.get_ref();
        if v.is_nan() || v < low || v > high {
            return self.error(value.span(), format!("{key} = {}: {what}", shown(v)));
        }
        Ok(v)
    }

    pub(crate) fn positive(
        &self,
        value: &Spanned<f64>,
        key: &str,
        unit: &str,
    ) -> Result<f64, RocketFileError> {
        let v = *value.get_ref();
        if v.is_nan() || v <= 0.0 || v.is_infinite() {
            return self.error(
                value.span(),
                format!("{key} = {}: must be above 0 {unit}", shown(v)),
            );
        }
        Ok(v)
    }

    pub(crate) fn choice<'v>(
        &self,
        value: &'v Spanned<String>,
        key: &str,
        allowed: &[&str],
    ) -> Result<&'v str, RocketFileError> {
        let v = value.get_ref().as_str();
        if allowed.contains(&v) {
            Ok(v)
        } else {
            let hint = super::nearest(v, allowed)
                .map_or(String::new(), |k| format!("; did you mean \"{k}\"?"));
            self.error(
                value.span(),
                format!("{key} = \"{v}\": use one of {}{hint}", allowed.join(", ")),
            )
        }
    }
}

/// A number as a message shows it: as written for ordinary values, in exponent form for the
/// absurd ones (1e300 rather than 301 digits).
fn shown(v: f64) -> String {
    if v.is_finite() && v.abs() >= 1e16 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

pub(crate) fn optional(
    value: &Option<Spanned<f64>>,
    default: f64,
    check: impl Fn(&Spanned<f64>) -> Result<f64, RocketFileError>,
) -> Result<f64, RocketFileError> {
    value.as_ref().map_or(Ok(default), check)
}

/// The table given in one of two places (under `[rocket]` or at the top), not both.
pub(crate) fn one_of<'r, T>(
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

/// The tables a stage's checks read besides its own: motor, engine, recovery and parts (at
/// the top of a one-stage file, inside a `[[stage]]` otherwise).
pub(crate) struct StageTables<'a> {
    pub(crate) motor: Option<&'a Spanned<RawMotor>>,
    pub(crate) engine: Option<&'a Spanned<RawEngine>>,
    pub(crate) recovery: &'a [Spanned<RawRecovery>],
    pub(crate) parts: &'a [Spanned<RawPart>],
}

pub(crate) fn check_stage(
    c: &Checker<'_>,
    raw: &Spanned<RawStage>,
    name: String,
    tables: StageTables<'_>,
    first: bool,
) -> Result<StageSpec, RocketFileError> {
    let StageTables {
        motor,
        engine,
        recovery,
        parts,
    } = tables;
    let stage = raw.get_ref();
    let described = !parts.is_empty();
    if !described {
        for (value, key) in [
            (stage.cg_m.as_ref().map(Spanned::span), "cg_m"),
            (
                stage.inertia_kgm2.as_ref().map(Spanned::span),
                "inertia_kgm2",
            ),
            (stage.finish.as_ref().map(Spanned::span), "finish"),
        ] {
            if let Some(span) = value {
                return c.error(
                    span,
                    format!("{key} applies to a rocket described by [[part]] tables"),
                );
            }
        }
    }
    let dry_mass_kg = match &stage.dry_mass_kg {
        Some(value) => {
            let mass = c.positive(value, "dry_mass_kg", "kg")?;
            if mass > 1e7 {
                return c.error(
                    value.span(),
                    format!("dry_mass_kg = {mass}: above 10,000 t; the unit is kg"),
                );
            }
            Some(mass)
        }
        None if described => None,
        None => {
            return c.error(
                raw.span(),
                format!("{name}: needs dry_mass_kg (or [[part]] tables to compute it)"),
            );
        }
    };
    let reference_area_m2 = match (&stage.diameter_m, &stage.reference_area_m2) {
        (Some(diameter), None) => {
            let d = c.positive(diameter, "diameter_m", "m")?;
            if d > 100.0 {
                return c.error(
                    diameter.span(),
                    format!("diameter_m = {d}: the unit is metres (24.8 mm is 0.0248)"),
                );
            }
            Some(std::f64::consts::PI * d * d / 4.0)
        }
        (None, Some(area)) => Some(c.number(
            area,
            "reference_area_m2",
            1e-8,
            1e4,
            "a reference area lies between 1e-8 and 10,000 m²",
        )?),
        (Some(diameter), Some(_)) => {
            return c.error(
                diameter.span(),
                "give diameter_m or reference_area_m2, not both",
            );
        }
        (None, None) if described => None,
        (None, None) => {
            return c.error(
                raw.span(),
                format!("{name}: needs diameter_m (or reference_area_m2)"),
            );
        }
    };
    // Mass over frontal area: a model rocket carries about 100 kg/m², a launcher 10,000.
    if let (Some(diameter), Some(dry_mass_kg), Some(reference_area_m2), Some(mass_value)) = (
        &stage.diameter_m,
        dry_mass_kg,
        reference_area_m2,
        &stage.dry_mass_kg,
    ) {
        let per_area = dry_mass_kg / reference_area_m2;
        let d = *diameter.get_ref();
        if per_area < 2.0 && d >= 1.0 {
            c.warn(
                "implausible_input",
                Severity::Warning,
                diameter.span(),
                format!(
                    "diameter_m = {d}: {dry_mass_kg} kg over {reference_area_m2:.1} m² of frontal area is lighter than any rocket; the unit is metres ({d} mm would be {})",
                    d / 1000.0
                ),
            );
        } else if per_area > 20_000.0 && d < 0.3 {
            c.warn(
                "implausible_input",
                Severity::Warning,
                mass_value.span(),
                format!(
                    "dry_mass_kg = {dry_mass_kg}: {per_area:.0} kg/m² over a {:.1} mm body is denser than any rocket; the unit is kg ({dry_mass_kg} g would be {})",
                    d * 1000.0,
                    dry_mass_kg / 1000.0
                ),
            );
        }
    }
    // The rows of a headed drag file to fly (both files), where its names alone do not say.
    let rows = thrust_sim::DragColumns {
        cd_column: None,
        alpha_deg: stage.alpha_deg.as_ref().map(|v| *v.get_ref()),
        deployment_level: stage.deployment_level.as_ref().map(|v| *v.get_ref()),
    };
    let drag = match (&stage.cd, &stage.cd_mach, &stage.cd_mach_file) {
        (Some(cd), None, None) => {
            let value = c.number(
                cd,
                "cd",
                0.0,
                100.0,
                "a drag coefficient lies between 0 and 100",
            )?;
            if !(0.1..=2.0).contains(&value) {
                c.warn(
                    "implausible_input",
                    Severity::Warning,
                    cd.span(),
                    format!(
                        "cd = {value}: a rocket's drag coefficient lies between 0.1 and 2 (0.75 is typical of a model rocket)"
                    ),
                );
            }
            Some(Drag::Constant(value))
        }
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
            Some(Drag::MachTable(
                points.into_iter().map(|p| (p[0], p[1])).collect(),
            ))
        }
        (None, None, Some(file)) => Some(c.drag_file(
            file,
            "cd_mach_file",
            false,
            &thrust_sim::DragColumns {
                cd_column: stage.cd_column.as_deref(),
                ..rows
            },
        )?),
        (None, None, None) if described => None,
        (None, None, None) => {
            return c.error(
                raw.span(),
                format!("{name}: needs cd (a constant), cd_mach (a Mach table) or cd_mach_file (or [[part]] tables for the drag build-up)"),
            );
        }
        (Some(cd), _, _) => {
            return c.error(cd.span(), "give one of cd, cd_mach and cd_mach_file");
        }
        (None, Some(table), Some(_)) => {
            return c.error(table.span(), "give one of cd, cd_mach and cd_mach_file");
        }
    };
    let stage_parts = if described {
        let cg_override_m = stage
            .cg_m
            .as_ref()
            .map(|v| {
                c.number(
                    v,
                    "cg_m",
                    -1e4,
                    1e4,
                    "a CG lies within 10 km of the nose tip",
                )
            })
            .transpose()?;
        let inertia_override_kgm2 = match &stage.inertia_kgm2 {
            Some(value) => {
                let [longitudinal, roll] = *value.get_ref();
                if !(longitudinal.is_finite()
                    && roll.is_finite()
                    && longitudinal > 0.0
                    && roll > 0.0)
                {
                    return c.error(
                        value.span(),
                        "inertia_kgm2 = [longitudinal, roll]: both above 0 kg·m²",
                    );
                }
                if roll > 2.0 * longitudinal {
                    return c.error(
                        value.span(),
                        format!("inertia_kgm2: a roll inertia of {roll} kg·m² above twice the longitudinal {longitudinal} breaks the triangle inequality (hint: the order is [longitudinal, roll])"),
                    );
                }
                Some([longitudinal, roll])
            }
            None => None,
        };
        let mut packed = Vec::new();
        for device in recovery {
            let d = device.get_ref();
            match (&d.mass_kg, &d.position_m) {
                (Some(mass), Some(position)) => packed.push((
                    c.number(
                        mass,
                        "mass_kg",
                        0.0,
                        1e5,
                        "a packed device's mass lies between 0 and 100 t",
                    )?,
                    c.number(
                        position,
                        "position_m",
                        -1e4,
                        1e4,
                        "a position lies within 10 km of the nose tip",
                    )?,
                )),
                (None, None) => {}
                (Some(value), None) | (None, Some(value)) => {
                    return c.error(
                        value.span(),
                        "a packed device takes mass_kg and position_m together",
                    );
                }
            }
        }
        Some(StageParts {
            airframe: super::parts::check_parts(c, parts, &stage.finish)?,
            packed,
            dry_mass_override_kg: dry_mass_kg,
            cg_override_m,
            inertia_override_kgm2,
            drag_given: drag.is_some(),
            diameter_given: reference_area_m2.is_some(),
        })
    } else {
        None
    };
    let dry_mass_kg = dry_mass_kg.unwrap_or(0.0);
    let reference_area_m2 = reference_area_m2.unwrap_or(0.0);
    let drag = drag.unwrap_or(Drag::Constant(0.0));
    let drag_labels = [
        match (&stage.cd_mach_file, &stage.cd_mach) {
            (Some(file), _) => format!("power-off drag table cd_mach_file \"{}\"", file.get_ref()),
            (None, Some(_)) => "drag table cd_mach".to_string(),
            _ => "power-off drag build-up".to_string(),
        },
        match &stage.cd_mach_power_on_file {
            Some(file) => format!(
                "power-on drag table cd_mach_power_on_file \"{}\"",
                file.get_ref()
            ),
            None => "power-on drag build-up".to_string(),
        },
    ];
    let power_on_drag = stage
        .cd_mach_power_on_file
        .as_ref()
        .map(|file| c.drag_file(file, "cd_mach_power_on_file", true, &rows))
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
        separates_at_apogee: match &stage.separation {
            Some(value) => c.choice(value, "separation", &["burnout", "apogee"])? == "apogee",
            None => false,
        },
        dispersion: check_stage_dispersion(c, &stage.dispersion, first)?,
        parts: stage_parts,
        drag_labels,
        recovery_spans: recovery
            .iter()
            .map(|device| {
                let (line, column) = position(c.text, device.span().start);
                thrust_parser::Span::new(line, column)
            })
            .collect(),
    })
}

/// `separation = "apogee"` releases a payload: only the stage just below the top one takes
/// it, without a separation delay, and the payload above it carries no propulsion.
pub(crate) fn check_apogee_separation(
    c: &Checker<'_>,
    raw: &[Spanned<RawStage>],
    stages: &[StageSpec],
) -> Result<(), RocketFileError> {
    for (index, (table, stage)) in raw.iter().zip(stages).enumerate() {
        let Some(value) = table.get_ref().separation.as_ref() else {
            continue;
        };
        if !stage.separates_at_apogee {
            continue;
        }
        if index + 2 != stages.len() {
            return c.error(
                value.span(),
                "separation = \"apogee\" belongs to the stage just below the top one (the payload it releases)",
            );
        }
        if let Some(delay) = &table.get_ref().separation_delay_s {
            return c.error(
                delay.span(),
                "separation_delay_s counts from burnout: a stage with separation = \"apogee\" drops at apogee",
            );
        }
        if !matches!(stages[index + 1].propulsion, PropulsionSpec::Unpowered) {
            return c.error(
                value.span(),
                format!(
                    "separation = \"apogee\" releases a payload: the stage above ({}) must have no motor or engine",
                    stages[index + 1].name
                ),
            );
        }
    }
    Ok(())
}

pub(crate) fn check_recovery(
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
            Some(value) => match c.choice(
                value,
                "deploy",
                &["ejection", "apogee", "altitude", "trigger"],
            )? {
                "apogee" => Deploy::Apogee,
                "trigger" => {
                    let below_altitude_m = device
                        .below_altitude_m
                        .as_ref()
                        .map(|v| c.positive(v, "below_altitude_m", "m"))
                        .transpose()?;
                    let below_descent_speed_mps = device
                        .below_descent_speed_mps
                        .as_ref()
                        .map(|v| c.positive(v, "below_descent_speed_mps", "m/s"))
                        .transpose()?;
                    if below_altitude_m.is_none() && below_descent_speed_mps.is_none() {
                        return c.error(
                            value.span(),
                            "deploy = \"trigger\" needs below_altitude_m, below_descent_speed_mps or both",
                        );
                    }
                    Deploy::Trigger {
                        below_altitude_m,
                        below_descent_speed_mps,
                    }
                }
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
        let lag_s = match &device.lag_s {
            Some(value) => c.number(value, "lag_s", 0.0, 60.0, "a lag between 0 and 60 s")?,
            None => 0.0,
        };
        recovery.push(RecoveryDevice {
            name,
            drag_area_m2,
            deploy,
            streamer: device.drag_area_m2.is_some(),
            lag_s,
        });
    }
    Ok(recovery)
}

pub(crate) fn check_dispersion(
    c: &Checker<'_>,
    raw: Option<&RawDispersion>,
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
        ignition_delay_s: spread(&raw.ignition_delay_s, "ignition_delay_s", 1e4)?,
        separation_delay_s: spread(&raw.separation_delay_s, "separation_delay_s", 1e4)?,
        thrust_misalignment_deg: spread(
            &raw.thrust_misalignment_deg,
            "thrust_misalignment_deg",
            10.0,
        )?,
        cg_offset_m: spread(&raw.cg_offset_m, "cg_offset_m", 10.0)?,
    })
}

/// A stage's own `[stage.dispersion]`: the keys that belong to one stage (the launch and the
/// wind are the file's `[dispersion]`).
pub(crate) fn check_stage_dispersion(
    c: &Checker<'_>,
    raw: &Option<Spanned<RawDispersion>>,
    first: bool,
) -> Result<crate::dispersion::Dispersion, RocketFileError> {
    let Some(table) = raw else {
        return Ok(crate::dispersion::Dispersion::default());
    };
    let own = table.get_ref();
    for (key, value) in [
        ("rail_angle_deg", &own.rail_angle_deg),
        ("wind_mps", &own.wind_mps),
        ("wind_from_deg", &own.wind_from_deg),
    ] {
        if let Some(value) = value {
            return c.error(
                value.span(),
                format!("{key} is the launch's: give its spread in the file's [dispersion], not a stage's"),
            );
        }
    }
    if first && let Some(value) = &own.ignition_delay_s {
        return c.error(
            value.span(),
            "the first stage lights at 0 s: an ignition_delay_s spread belongs to upper stages",
        );
    }
    check_dispersion(c, Some(own))
}

pub(crate) fn check_motor(
    c: &Checker<'_>,
    table: &Spanned<RawMotor>,
) -> Result<PropulsionSpec, RocketFileError> {
    let motor = table.get_ref();
    let source = match (&motor.file, &motor.name, &motor.source) {
        (Some(file), None, None) => MotorSource::File(file.get_ref().clone()),
        (None, Some(name), None) => MotorSource::Name(name.get_ref().clone()),
        // A library file as `thrust info` names it (`bundled:Estes_C6_1.eng`, `user:C6.eng`).
        (None, None, Some(source)) => {
            let named = source.get_ref();
            if !named.starts_with("bundled:") && !named.starts_with("user:") {
                return c.error(
                    source.span(),
                    "source names a library file as thrust info prints it (\"bundled:Estes_C6_1.eng\" or \"user:FILE\"); a file elsewhere is given by file = \"path\"",
                );
            }
            MotorSource::Name(source.get_ref().clone())
        }
        (None, None, None) => {
            return c.error(
                table.span(),
                "[motor] needs file = \"path.eng\" or name = \"C6-5\"",
            );
        }
        (first, second, _) => {
            let span = first
                .as_ref()
                .or(second.as_ref())
                .map_or(table.span(), |v| v.span());
            return c.error(span, "[motor] takes one of file, name and source");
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
    let thrust_model_name = match &motor.thrust_model {
        Some(value) => c.choice(value, "thrust_model", &["linear", "spline", "quartic"])?,
        None => "linear",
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
    let seconds = |value: &Option<Spanned<f64>>, key: &str| {
        value
            .as_ref()
            .map(|v| c.number(v, key, 0.0, 1e4, "a time between 0 and 10,000 s"))
            .transpose()
    };
    let factor = |value: &Option<Spanned<f64>>, key: &str| {
        value
            .as_ref()
            .map(|v| c.number(v, key, 1e-3, 1e3, "a factor between 0.001 and 1000"))
            .transpose()
    };
    let format = match &motor.format {
        Some(value) => Some(match c.choice(value, "format", &["eng", "rse", "csv"])? {
            "rse" => thrust_parser::SourceFormat::Rse,
            "csv" => thrust_parser::SourceFormat::Csv,
            _ => thrust_parser::SourceFormat::Eng,
        }),
        None => None,
    };
    Ok(PropulsionSpec::Motors {
        motor: MotorSpec {
            source,
            designation: motor.designation.clone(),
            manufacturer: motor.manufacturer.clone(),
            delay_s,
            mount_diameter_mm: mount(&motor.mount_diameter_mm, "mount_diameter_mm")?,
            mount_length_mm: mount(&motor.mount_length_mm, "mount_length_mm")?,
            thrust_model: ModelKind::from_name(thrust_model_name, degree)
                .unwrap_or(ModelKind::Linear),
            propellant_mass_kg: masses.0,
            total_mass_kg: masses.1,
            placement: check_placement(c, motor)?,
            format,
            diameter_mm: mount(&motor.diameter_mm, "diameter_mm")?,
            mass_flow: check_mass_flow(c, motor)?,
            clamp_negative: motor.clamp_negative.unwrap_or(false),
            curve_edit: thrust_interp::CurveEdit {
                clip_time_s: seconds(&motor.clip_time_s, "clip_time_s")?,
                thrust_start_s: seconds(&motor.thrust_start_s, "thrust_start_s")?,
                hold_until_first_point: motor.hold_until_first_point.unwrap_or(false),
                impulse_factor: factor(&motor.impulse_factor, "impulse_factor")?,
                burn_time_factor: factor(&motor.burn_time_factor, "burn_time_factor")?,
            },
        },
        count,
    })
}

/// `[motor] mass_flow` and a hybrid's `oxidizer_kg`, `tank_time_s`, `grain_kg`.
fn check_mass_flow(
    c: &Checker<'_>,
    motor: &RawMotor,
) -> Result<thrust_sim::MassFlow, RocketFileError> {
    let hybrid_keys = [
        (&motor.oxidizer_kg, "oxidizer_kg"),
        (&motor.tank_time_s, "tank_time_s"),
        (&motor.grain_kg, "grain_kg"),
    ];
    let kind = match &motor.mass_flow {
        Some(value) => c.choice(value, "mass_flow", &["impulse", "linear", "hybrid"])?,
        None => "impulse",
    };
    if kind != "hybrid"
        && let Some((Some(value), key)) = hybrid_keys.iter().find(|(v, _)| v.is_some())
    {
        return c.error(
            value.span(),
            format!("{key} belongs to mass_flow = \"hybrid\""),
        );
    }
    Ok(match kind {
        "linear" => thrust_sim::MassFlow::Linear,
        "hybrid" => {
            let mut values = [0.0; 3];
            for (slot, (value, key)) in values.iter_mut().zip(hybrid_keys) {
                let Some(value) = value else {
                    return c.error(
                        motor.mass_flow.as_ref().map_or(0..0, |v| v.span()),
                        format!("mass_flow = \"hybrid\" needs oxidizer_kg, tank_time_s and grain_kg ({key} missing)"),
                    );
                };
                *slot = c.number(value, key, 0.0, 1e5, "a mass in kg or a time in s above 0")?;
            }
            thrust_sim::MassFlow::Hybrid {
                oxidizer_kg: values[0],
                tank_time_s: values[1],
                grain_kg: values[2],
            }
        }
        _ => thrust_sim::MassFlow::Impulse,
    })
}

/// `[motor] position_m`, `length_m`, `dry_cg_m`, `propellant_cg_m` (a hybrid's
/// `oxidizer_cg_m` and `grain_cg_m` instead), `dry_inertia_kgm2`.
fn check_placement(c: &Checker<'_>, motor: &RawMotor) -> Result<MotorPlacement, RocketFileError> {
    let hybrid = motor
        .mass_flow
        .as_ref()
        .is_some_and(|kind| kind.get_ref() == "hybrid");
    let misplaced = if hybrid {
        motor.propellant_cg_m.as_ref().map(|v| {
            (
                v,
                "a hybrid takes oxidizer_cg_m and grain_cg_m in place of propellant_cg_m",
            )
        })
    } else {
        [(&motor.oxidizer_cg_m, "oxidizer_cg_m"), (&motor.grain_cg_m, "grain_cg_m")]
            .into_iter()
            .find_map(|(v, _)| v.as_ref())
            .map(|v| (v, "oxidizer_cg_m and grain_cg_m belong to mass_flow = \"hybrid\" (a solid's is propellant_cg_m)"))
    };
    if let Some((value, message)) = misplaced {
        return c.error(value.span(), message);
    }
    let place = |value: &Option<Spanned<f64>>, key: &str| {
        value
            .as_ref()
            .map(|v| {
                c.number(
                    v,
                    key,
                    -1e4,
                    1e4,
                    "a position lies within 10 km of the nose tip",
                )
            })
            .transpose()
    };
    let length_m = motor
        .length_m
        .as_ref()
        .map(|v| c.number(v, "length_m", 1e-3, 100.0, "a motor is 1 mm to 100 m long"))
        .transpose()?;
    let dry_inertia_kgm2 = match &motor.dry_inertia_kgm2 {
        Some(value) => {
            let [longitudinal, roll] = *value.get_ref();
            if !(longitudinal.is_finite() && roll.is_finite() && longitudinal > 0.0 && roll > 0.0)
                || roll > 2.0 * longitudinal
            {
                return c.error(
                    value.span(),
                    "dry_inertia_kgm2 = [longitudinal, roll]: both above 0, roll at most twice the longitudinal",
                );
            }
            Some([longitudinal, roll])
        }
        None => None,
    };
    Ok(MotorPlacement {
        position_m: place(&motor.position_m, "position_m")?,
        length_m,
        dry_cg_m: place(&motor.dry_cg_m, "dry_cg_m")?,
        propellant_cg_m: match &motor.grain_cg_m {
            Some(_) => place(&motor.grain_cg_m, "grain_cg_m")?,
            None => place(&motor.propellant_cg_m, "propellant_cg_m")?,
        },
        oxidizer_cg_m: place(&motor.oxidizer_cg_m, "oxidizer_cg_m")?,
        dry_inertia_kgm2,
    })
}

pub(crate) fn check_engine(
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

pub(crate) fn check_guidance(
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
