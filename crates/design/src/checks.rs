//! What a rocketeer must know about a flight before flying it (DESIGN §10): each check a
//! [`Diagnostic`] with its stable code and severity.

use crate::Scenario;
use thrust_interp::MotorStatistics;
use thrust_parser::{Diagnostic, Severity};
use thrust_sim::{Deploy, EventKind, Flight, G0_MPS2, Stop};

/// Below this rail-exit speed a rocket may weathercock or tip, m/s (a warning).
pub const MIN_RAIL_EXIT_SPEED_MPS: f64 = 15.0;
/// Below this rail-exit speed the flight is unsafe, m/s (a danger).
pub const DANGER_RAIL_EXIT_SPEED_MPS: f64 = 10.0;
/// The NAR/TRA rule: average thrust at least five times the lift-off weight (a warning).
pub const MIN_THRUST_TO_WEIGHT: f64 = 5.0;
/// Below this thrust-to-weight ratio the flight is unsafe (a danger).
pub const DANGER_THRUST_TO_WEIGHT: f64 = 3.0;
/// An ejection further than this from apogee is early or late, s (a warning).
pub const EJECTION_WARNING_S: f64 = 1.0;
/// An ejection further than this from apogee is unsafe, s (a danger).
pub const EJECTION_DANGER_S: f64 = 2.0;
/// A device opening faster than this may tear, m/s.
pub const MAX_DEPLOY_SPEED_MPS: f64 = 20.0;
/// Landing faster than this under a parachute (or with nothing open) is unsafe, m/s.
pub const MAX_LANDING_SPEED_MPS: f64 = 10.0;
/// Landing faster than this under streamers only is unsafe, m/s.
pub const MAX_STREAMER_LANDING_SPEED_MPS: f64 = 15.0;

fn finding(code: &'static str, severity: Severity, message: String) -> Diagnostic {
    Diagnostic::new(code, severity, message)
}

/// A danger when `dangerous`, else a warning (for a check with two limits).
fn graded(dangerous: bool) -> Severity {
    if dangerous {
        Severity::Danger
    } else {
        Severity::Warning
    }
}

/// Average thrust (over the 5 %-of-peak burn) of the first stage's motors over the lift-off
/// weight; `None` without motors.
pub fn thrust_to_weight(scenario: &Scenario) -> Option<f64> {
    stage_thrust_to_weight(scenario, 0)
}

/// Average thrust of stage `j`'s motors over the weight of the stack it lifts at its
/// ignition (that stage and those above it, loaded); `None` for a stage without motors.
pub fn stage_thrust_to_weight(scenario: &Scenario, j: usize) -> Option<f64> {
    stack_thrust_to_weight(&scenario.stages, j)
}

/// [`stage_thrust_to_weight`] for any stack (a rocket with another motor in one stage).
pub fn stack_thrust_to_weight(stages: &[thrust_sim::Stage], j: usize) -> Option<f64> {
    let thrust_sim::StagePropulsion::Motors { propulsion, count } = &stages.get(j)?.propulsion
    else {
        return None;
    };
    let stats = MotorStatistics::of(&propulsion.motor);
    let mass_kg: f64 = stages[j..]
        .iter()
        .map(|stage| stage_mass_kg(stage, true))
        .sum();
    Some(f64::from(*count) * stats.average_thrust_n / (mass_kg * G0_MPS2))
}

/// A stage's mass with its propellant `loaded`, else burnt (a liquid stage taken empty).
fn stage_mass_kg(stage: &thrust_sim::Stage, loaded: bool) -> f64 {
    stage.airframe.dry_mass_kg
        + match &stage.propulsion {
            thrust_sim::StagePropulsion::Motors { propulsion, count } => {
                let motor = &propulsion.motor;
                f64::from(*count)
                    * if loaded {
                        motor.total_mass_kg
                    } else {
                        motor.burnout_mass_kg()
                    }
            }
            thrust_sim::StagePropulsion::Liquid { propellant_kg, .. } if loaded => *propellant_kg,
            _ => 0.0,
        }
}

/// What reading each stage's motor found (the rules of DESIGN §2 and the designation check),
/// each message led by the motor file and the position in it; the finding itself carries no
/// position, since positions in a report belong to the rocket file.
fn motor_file_findings(scenario: &Scenario) -> Vec<Diagnostic> {
    let mut found = Vec::new();
    for motor in scenario.motors.iter().flatten() {
        let loaded = &motor.loaded;
        let flown = &loaded.parsed.value;
        let designation = thrust_interp::designation_warning(flown, &MotorStatistics::of(flown));
        for warning in loaded.parsed.warnings.iter().chain(&designation) {
            let place = match warning.span {
                Some(span) => format!("{}:{span}", loaded.origin),
                None => loaded.origin.clone(),
            };
            let read = Diagnostic::from(warning);
            found.push(finding(
                read.code,
                read.severity,
                format!("{place}: {}", warning.message),
            ));
        }
    }
    found
}

/// `value` with enough decimals to tell it from `other` (at least 2, at most 6).
fn distinct_digits(value: f64, other: f64) -> String {
    (2..=6)
        .map(|d| format!("{value:.d$}"))
        .find(|text| text.parse::<f64>().is_ok_and(|v| v > other))
        .unwrap_or_else(|| format!("{value:.6}"))
}

/// One finding of `thrust lint` about a rocket file.
#[derive(Debug, Clone, PartialEq)]
pub struct LintFinding {
    /// `error`, `danger`, `warning` or `note`.
    pub severity: &'static str,
    /// The finding's stable code (none for an error).
    pub code: Option<&'static str>,
    /// Where, when it has a place in the file.
    pub span: Option<thrust_parser::Span>,
    /// What is wrong.
    pub message: String,
    /// How to fix it.
    pub hint: Option<String>,
}

/// `thrust lint` of the rocket file at `path` (named `origin` in its messages): its first
/// error with its position, else the input checks of the rocket made ready to fly; and the
/// motors it found (`Manufacturer Designation (origin)`).
pub fn lint_rocket(
    path: &std::path::Path,
    origin: &str,
    resolver: &dyn thrust_library::MotorResolver,
) -> (Vec<LintFinding>, Vec<String>) {
    let error = |span, message: String, hint: Option<String>| LintFinding {
        severity: "error",
        code: None,
        span,
        message,
        hint,
    };
    match crate::prepare(path, &crate::Overrides::new(resolver)) {
        Ok(scenario) => {
            let motors = (scenario.motors.iter().flatten())
                .map(|m| {
                    let motor = &m.loaded.parsed.value;
                    let (maker, name) = (&motor.manufacturer, &motor.designation);
                    format!("{maker} {name} ({})", m.loaded.origin)
                })
                .collect();
            let found = (input_checks(&scenario).into_iter())
                .map(|d| LintFinding {
                    severity: d.severity.name(),
                    code: Some(d.code),
                    span: d.span,
                    message: d.message,
                    hint: None,
                })
                .collect();
            (found, motors)
        }
        Err(crate::ScenarioError::RocketFile { error: e, .. }) => {
            let hint = "the rocket-file keys, units and defaults are listed in the README";
            (
                vec![error(Some(e.span), e.message, Some(hint.into()))],
                Vec::new(),
            )
        }
        Err(e) => {
            let message = e.to_string();
            let message = (message.strip_prefix(&format!("{origin}: ")))
                .map_or(message.clone(), str::to_string);
            (vec![error(None, message, None)], Vec::new())
        }
    }
}

/// The checks that need no flight: the motor fits its mount, thrust-to-weight.
pub fn input_checks(scenario: &Scenario) -> Vec<Diagnostic> {
    let mut found = scenario.spec.warnings.clone();
    found.extend(motor_file_findings(scenario));
    for (stage, motor) in scenario.spec.stages.iter().zip(&scenario.motors) {
        let (crate::PropulsionSpec::Motors { motor: spec, .. }, Some(motor)) =
            (&stage.propulsion, motor)
        else {
            continue;
        };
        let flown = &motor.loaded.parsed.value;
        let (diameter_mm, length_mm) = (flown.diameter_m * 1000.0, flown.length_m * 1000.0);
        if let Some(mount) = spec.mount_diameter_mm
            && diameter_mm > mount + 0.5
        {
            found.push(finding(
                "motor_does_not_fit",
                Severity::Warning,
                format!(
                    "{}: the {} is {diameter_mm:.0} mm across, the mount {mount:.0} mm",
                    stage.name, flown.designation
                ),
            ));
        }
        if let Some(mount) = spec.mount_length_mm
            && length_mm > mount + 0.5
        {
            found.push(finding(
                "motor_does_not_fit",
                Severity::Warning,
                format!(
                    "{}: the {} is {length_mm:.0} mm long, the mount {mount:.0} mm",
                    stage.name, flown.designation
                ),
            ));
        }
    }
    found.extend(descent_checks(scenario));
    for (j, stage) in scenario.spec.stages.iter().enumerate() {
        let Some(ratio) = stage_thrust_to_weight(scenario, j).filter(|r| *r < MIN_THRUST_TO_WEIGHT)
        else {
            continue;
        };
        // An upper stage is judged on the stack it lifts, at its own ignition.
        let which = if scenario.spec.stages.len() > 1 {
            format!("{}: ", stage.name)
        } else {
            String::new()
        };
        found.push(finding(
            "low_thrust_to_weight",
            graded(ratio < DANGER_THRUST_TO_WEIGHT),
            format!(
                "{which}thrust-to-weight {ratio:.2}: below {MIN_THRUST_TO_WEIGHT} the rocket leaves the rail slowly and arcs (NAR/TRA rule of 5:1)"
            ),
        ));
    }
    found
}

/// The terminal speed under each recovery device alone (without the body's drag), for its stage
/// and those above it after burnout, at the site's air density: below 1 m/s a unit slip is
/// likely (a diameter in inches typed as metres); above 15 m/s under a stage's only canopy too
/// (a drogue of a dual deployment is meant to fall fast).
fn descent_checks(scenario: &Scenario) -> Vec<Diagnostic> {
    let environment = &scenario.environment;
    let density = environment
        .atmosphere
        .air(environment.site_altitude_m)
        .density_kgpm3;
    let g = thrust_sim::gravity_mps2(
        environment.body,
        environment.gravity,
        environment.site_altitude_m,
    );
    let mut found = Vec::new();
    if density <= 0.0 {
        return found;
    }
    for (j, (stage, spec)) in scenario
        .stages
        .iter()
        .zip(&scenario.spec.stages)
        .enumerate()
    {
        // The mass under a stage's devices: that stage and every one above it, burnt out;
        // a stage that releases its payload at apogee comes down alone.
        let carried = if stage.separates_at_apogee {
            &scenario.stages[j..=j]
        } else {
            &scenario.stages[j..]
        };
        let burnout_mass_kg: f64 = carried
            .iter()
            .map(|stage| stage_mass_kg(stage, false))
            .sum();
        let lone = stage.airframe.recovery.len() == 1;
        for (device, span) in stage.airframe.recovery.iter().zip(&spec.recovery_spans) {
            // The device alone: a body's drag (itself perhaps a unit slip) left out.
            let area = device.drag_area_m2;
            let speed = (2.0 * burnout_mass_kg * g / (density * area)).sqrt();
            let hint = if speed < 1.0 {
                "a canopy that large would barely fall: is diameter_m in inches or cm?"
            } else if speed > 15.0 && lone && !device.streamer {
                "a canopy that small would not slow it: is diameter_m in feet, or cd too small?"
            } else {
                continue;
            };
            found.push(
                finding(
                    "implausible_input",
                    Severity::Warning,
                    format!(
                        "[[recovery]] {}: {burnout_mass_kg:.3} kg would descend at {speed:.2} m/s under it ({hint})",
                        device.name
                    ),
                )
                .at(Some(*span)),
            );
        }
    }
    found
}

/// The last ejection of the flight: the top stage's, in a staged rocket.
fn last_ejection_s(flight: &Flight) -> Option<f64> {
    flight
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Ejection)
        .map(|e| e.time_s)
        .next_back()
}

/// Everything a rocketeer should know about `flight`, flown from `scenario`: the input
/// checks, then the flight's (recovery, ejection against the apogee of the same flight flown
/// without ejection, deployment and landing speeds, the rail exit, the data beyond its tables).
pub fn flight_warnings(scenario: &Scenario, flight: &Flight) -> Vec<Diagnostic> {
    let mut found = input_checks(scenario);
    if let Some(stability) = crate::stability(scenario, flight) {
        found.extend(crate::stability_warnings(&stability));
    }
    if let thrust_sim::Atmosphere::Sounding(sounding) = &scenario.environment.atmosphere
        && let Some(top) = sounding.levels().last()
        && flight.apogee_m + scenario.environment.site_altitude_m > top.height_asl_m
    {
        found.push(finding(
            "sounding_extended",
            Severity::Note,
            format!(
                "the flight climbs above the sounding's highest level ({} m): extrapolated up by the US 1976 shape",
                top.height_asl_m
            ),
        ));
    }
    for (stage, spec) in scenario.stages.iter().zip(&scenario.spec.stages) {
        let airframe = &stage.airframe;
        let tables = [Some(&airframe.drag), airframe.power_on_drag.as_ref()];
        for (drag, label) in tables.into_iter().zip(&spec.drag_labels) {
            if let (Some(thrust_sim::Drag::MachTable(table)), Some(mach)) = (drag, flight.max_mach)
                && let Some(&(last, cd)) = table.last()
                && mach > last
            {
                found.push(finding(
                    "beyond_drag_table",
                    Severity::Note,
                    format!(
                        "{}: the flight reaches Mach {}, beyond the last point of its {label} (Mach {last}): C_D held at {cd} above it",
                        stage.name,
                        distinct_digits(mach, last)
                    ),
                ));
            }
        }
    }
    match flight.rail_exit_speed_mps {
        Some(speed) if speed < MIN_RAIL_EXIT_SPEED_MPS => {
            found.push(finding(
                "low_rail_exit_speed",
                graded(speed < DANGER_RAIL_EXIT_SPEED_MPS),
                format!(
                    "rail exit speed {speed:.2} m/s is below {MIN_RAIL_EXIT_SPEED_MPS} m/s: the rocket may weathercock or tip (a longer rail or a stronger motor)"
                ),
            ));
        }
        _ => {}
    }
    let devices: Vec<&thrust_sim::RecoveryDevice> = scenario
        .stages
        .iter()
        .flat_map(|stage| &stage.airframe.recovery)
        .collect();
    for device in &devices {
        if let Deploy::Altitude(height) = device.deploy
            && height > flight.apogee_m
        {
            found.push(finding(
                "deploy_above_apogee",
                Severity::Warning,
                format!(
                    "{} is set to open at {height:.0} m, above the apogee ({:.0} m): it opens at apogee",
                    device.name, flight.apogee_m
                ),
            ));
        }
    }
    let deployments: Vec<&thrust_sim::Event> = flight
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Deployment)
        .collect();
    for event in &deployments {
        if event.speed_mps > MAX_DEPLOY_SPEED_MPS {
            found.push(finding(
                "fast_deployment",
                Severity::Warning,
                format!(
                    "{} opens at {:.1} m/s, faster than {MAX_DEPLOY_SPEED_MPS} m/s: it may tear or strip",
                    event.device.as_deref().unwrap_or("a device"),
                    event.speed_mps
                ),
            ));
        }
    }
    let ejects = devices.iter().any(|d| d.deploy == Deploy::Ejection);
    if ejects && let Some(ejection_s) = last_ejection_s(flight) {
        let reference = scenario.fly_without_ejection().ok();
        let apogee_s = reference.map_or(flight.apogee_time_s, |f| f.apogee_time_s);
        let early_by = apogee_s - ejection_s;
        if early_by.abs() > EJECTION_WARNING_S {
            let severity = graded(early_by.abs() > EJECTION_DANGER_S);
            let (code, side) = if early_by > 0.0 {
                ("early_ejection", "before")
            } else {
                ("late_ejection", "after")
            };
            found.push(finding(
                code,
                severity,
                format!(
                    "the ejection charge fires {:.2} s {side} apogee (at {ejection_s:.2} s; apogee at {apogee_s:.2} s without it): choose a delay near {:.2} s",
                    early_by.abs(),
                    apogee_s - flight.burnout_time_s
                ),
            ));
        }
    }
    if scenario.settings.stop == Stop::Landing {
        if let (Some(landing_s), Some(speed)) = (flight.landing_time_s, flight.landing_speed_mps) {
            found.extend(landing_findings(
                None,
                &devices,
                &deployments,
                landing_s,
                speed,
            ));
        }
        // A spent stage or a released booster that carries its own recovery comes down on
        // it. Stages drop lowest first: the k-th dropped is the k-th stage.
        for (dropped, stage) in flight.stages.iter().zip(&scenario.stages) {
            let own: Vec<&thrust_sim::RecoveryDevice> = stage.airframe.recovery.iter().collect();
            let (false, Some(landing_s), Some(speed)) = (
                own.is_empty(),
                dropped.landing_time_s,
                dropped.landing_speed_mps,
            ) else {
                continue;
            };
            let opened: Vec<&thrust_sim::Event> = dropped
                .events
                .iter()
                .filter(|e| e.kind == EventKind::Deployment)
                .collect();
            found.extend(landing_findings(
                Some(&dropped.name),
                &own,
                &opened,
                landing_s,
                speed,
            ));
        }
    }
    found
}

/// `no_recovery` and `fast_landing` for one body landing at `landing_s` with `speed`:
/// the flight itself (`stage` `None`) or a dropped stage, named in the messages.
fn landing_findings(
    stage: Option<&str>,
    devices: &[&thrust_sim::RecoveryDevice],
    deployments: &[&thrust_sim::Event],
    landing_s: f64,
    speed: f64,
) -> Vec<Diagnostic> {
    let mut found = Vec::new();
    let who = stage.map_or(String::new(), |name| format!("{name}: "));
    let open: Vec<&&thrust_sim::RecoveryDevice> = devices
        .iter()
        .filter(|d| {
            deployments
                .iter()
                .any(|e| e.time_s <= landing_s && e.device.as_deref() == Some(&d.name))
        })
        .collect();
    if open.is_empty() && !devices.is_empty() {
        found.push(finding(
            "no_recovery",
            Severity::Danger,
            format!(
                "{who}no recovery device opens before landing (at {landing_s:.1} s, {speed:.1} m/s): check the delay, the deploy event and a plugged motor"
            ),
        ));
    }
    let limit = if !open.is_empty() && open.iter().all(|d| d.streamer) {
        MAX_STREAMER_LANDING_SPEED_MPS
    } else {
        MAX_LANDING_SPEED_MPS
    };
    if speed > limit {
        let under = match (open.is_empty(), limit == MAX_STREAMER_LANDING_SPEED_MPS) {
            (true, _) => "with nothing open",
            (false, true) => "under streamers",
            (false, false) => "under its parachute",
        };
        found.push(finding(
            "fast_landing",
            Severity::Danger,
            format!(
                "{who}lands at {speed:.1} m/s {under}, faster than {limit} m/s: a bigger canopy (thrust chute sizes one)"
            ),
        ));
    }
    found
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_flight_mach_prints_with_the_digits_that_tell_it_from_the_table_end() {
        // "Mach 0.89 is beyond the drag table's last point (Mach 0.89227)" read as a contradiction.
        assert_eq!(super::distinct_digits(0.89231, 0.89227), "0.8923");
        assert_eq!(super::distinct_digits(1.5, 0.9), "1.50");
    }
}
