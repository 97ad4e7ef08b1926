//! `thrust sim` and `thrust chute`.

use crate::library::{LoadedMotor, resolve};
use crate::output::write_atomically;
use crate::summary::Units;
use crate::{TextOrJson, emit};
use anyhow::{Context, Result, anyhow, bail};
use serde_json::{Value, json};
use std::path::Path;
use thrust_interp::{AnyThrust, ModelKind};
use thrust_parser::{Motor, SelectedDelay, manufacturer_matches};
use thrust_report::{Panel, Series, SeriesStyle, plot_panels};
use thrust_sim::{
    Atmosphere, Deploy, Environment, EventKind, Flight, G0_MPS2, GravityModel, Launch, Method,
    MotorSource, Propulsion, RocketSpec, Settings, Stop, Vehicle, descent_speed_mps, fly,
    parachute_diameter_m, read_rocket_file,
};

/// Overrides from the command line.
pub struct SimOptions<'a> {
    pub motor: Option<&'a str>,
    pub integrator: Option<&'a str>,
    pub dt_s: Option<f64>,
    pub rtol: Option<f64>,
    pub library: Option<&'a Path>,
}

/// A rocket file read, its motor found, ready to fly.
pub struct Prepared {
    pub spec: RocketSpec,
    pub motor: LoadedMotor,
    pub propulsion: Propulsion,
    pub vehicle: Vehicle,
    pub environment: Environment,
    pub launch: Launch,
    pub settings: Settings,
    pub delay_reason: &'static str,
}

fn pick_motor(
    spec: &RocketSpec,
    rocket_dir: &Path,
    options: &SimOptions<'_>,
) -> Result<LoadedMotor> {
    let argument = match (options.motor, &spec.motor.source) {
        (Some(motor), _) => motor.to_string(),
        (None, MotorSource::File(file)) => rocket_dir.join(file).display().to_string(),
        (None, MotorSource::Name(name)) => match &spec.motor.manufacturer {
            Some(maker) if !name.contains(' ') => format!("{maker} {name}"),
            _ => name.clone(),
        },
    };
    let file = resolve(&argument, options.library).with_context(|| "[motor]".to_string())?;
    if let Some(error) = file.errors.first() {
        bail!("{error}");
    }
    let mut motors = file.motors;
    if let Some(designation) = &spec.motor.designation {
        motors.retain(|m| {
            let motor = &m.parsed.value;
            motor.designation.eq_ignore_ascii_case(designation)
                || motor.common_name.eq_ignore_ascii_case(designation)
        });
    }
    if let Some(maker) = &spec.motor.manufacturer {
        motors.retain(|m| manufacturer_matches(maker, &m.parsed.value.manufacturer));
    }
    match motors.len() {
        1 => Ok(motors.remove(0)),
        0 => bail!("{argument}: no motor matches [motor] designation / manufacturer"),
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
            bail!(
                "{argument} holds {n} motors ({}); pick one with [motor] designation",
                names.join(", ")
            )
        }
    }
}

/// The ejection delay by the rocket-file rules: `delay_s`; else the delay in the name; else
/// the motor's only delay; else (only when a device opens at ejection) an error.
fn resolve_delay(spec: &RocketSpec, loaded: &LoadedMotor) -> Result<(Option<f64>, &'static str)> {
    let motor = &loaded.parsed.value;
    let at_ejection = spec.recovery.iter().any(|d| d.deploy == Deploy::Ejection);
    let listed = || motor.delays.listed("P");
    if let Some(delay) = spec.motor.delay_s {
        return Ok((Some(delay), "[motor] delay_s"));
    }
    match loaded.delay {
        Some(SelectedDelay::Seconds(s)) => return Ok((Some(s), "the motor name")),
        Some(SelectedDelay::Plugged) if at_ejection => {
            bail!(
                "{} is plugged (no ejection charge) but a recovery device deploys at ejection; use deploy = \"apogee\"",
                motor.designation
            )
        }
        Some(SelectedDelay::Plugged) => return Ok((None, "plugged")),
        None => {}
    }
    if !at_ejection {
        return Ok((None, "no device deploys at ejection"));
    }
    match (motor.delays.seconds.as_slice(), motor.delays.plugged) {
        ([only], _) => Ok((Some(*only), "the motor's only delay")),
        ([], true) => bail!(
            "{} is plugged (no ejection charge) but a recovery device deploys at ejection; use deploy = \"apogee\"",
            motor.designation
        ),
        ([], false) => bail!(
            "{} lists no delays; give [motor] delay_s",
            motor.designation
        ),
        _ => bail!(
            "{} comes with delays {}; choose one with [motor] delay_s or a name like {}-{}",
            motor.designation,
            listed(),
            motor.designation,
            motor.delays.seconds[0]
        ),
    }
}

pub fn prepare(rocket_file: &Path, options: &SimOptions<'_>) -> Result<Prepared> {
    let origin = rocket_file.display().to_string();
    let text =
        std::fs::read_to_string(rocket_file).with_context(|| format!("{origin}: cannot read"))?;
    let spec = read_rocket_file(&text).map_err(|e| anyhow!("{origin}:{e}"))?;
    let rocket_dir = rocket_file.parent().unwrap_or(Path::new("."));
    let motor = pick_motor(&spec, rocket_dir, options).with_context(|| origin.to_string())?;
    let (delay_s, delay_reason) =
        resolve_delay(&spec, &motor).with_context(|| origin.to_string())?;
    let kind = ModelKind::from_name(&spec.motor.thrust_model, spec.motor.degree)
        .map_err(|e| anyhow!(e))?;
    let model =
        AnyThrust::new(&motor.parsed.value, kind).map_err(|e| anyhow!("{}: {e}", motor.origin))?;
    let propulsion = Propulsion {
        motor: motor.parsed.value.clone(),
        model,
        delay_s,
    };
    let (vehicle, environment, launch) = (spec.vehicle(), spec.environment(), spec.launch());
    let method = match options.integrator {
        Some(name) => name.parse::<Method>().map_err(|e| anyhow!(e))?,
        None => spec.method,
    };
    let settings = Settings {
        method,
        dt_s: options.dt_s.unwrap_or(spec.dt_s),
        rtol: options.rtol.unwrap_or(spec.rtol),
        ..spec.settings()
    };
    Ok(Prepared {
        spec,
        motor,
        propulsion,
        vehicle,
        environment,
        launch,
        settings,
        delay_reason,
    })
}

fn motor_label(motor: &Motor) -> String {
    format!("{} {}", motor.manufacturer, motor.designation)
}

/// Warnings a rocketeer should see.
fn warnings(prepared: &Prepared, flight: &Flight) -> Vec<String> {
    let mut warnings = Vec::new();
    if let Some(speed) = flight.rail_exit_speed_mps.filter(|s| *s < 15.0) {
        warnings.push(format!(
            "rail exit speed {speed:.1} m/s is below 15 m/s: the rocket may weathercock or tip"
        ));
    }
    let ejection_devices: Vec<&str> = prepared
        .vehicle
        .recovery
        .iter()
        .filter(|d| d.deploy == Deploy::Ejection)
        .map(|d| d.name.as_str())
        .collect();
    if prepared.propulsion.delay_s == Some(0.0) && !ejection_devices.is_empty() {
        warnings
            .push("a 0-second delay with a parachute: it opens at burnout, at full speed".into());
    }
    for event in flight
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Deployment)
    {
        let name = event.device.as_deref().unwrap_or("");
        if !ejection_devices.contains(&name) {
            continue;
        }
        let from_apogee = event.time_s - flight.apogee_time_s;
        if event.speed_mps > 20.0 || from_apogee.abs() > 1.0 {
            warnings.push(format!(
                "{name} opens at {:.1} m/s, {:.2} s {} apogee (optimum delay {:.2} s)",
                event.speed_mps,
                from_apogee.abs(),
                if from_apogee < 0.0 { "before" } else { "after" },
                flight.optimal_delay_s
            ));
        }
    }
    warnings
}

fn json_of(prepared: &Prepared, flight: &Flight, warnings: &[String]) -> Value {
    let spec = &prepared.spec;
    let settings = &prepared.settings;
    let events: Vec<Value> = flight
        .events
        .iter()
        .map(|e| {
            let mut object = json!({"name": e.kind.name(), "time_s": e.time_s, "altitude_m": e.altitude_m, "speed_mps": e.speed_mps});
            if let (Some(device), Some(map)) = (&e.device, object.as_object_mut()) {
                map.insert("device".into(), json!(device));
            }
            object
        })
        .collect();
    json!({
        "name": spec.name,
        "apogee_m": flight.apogee_m,
        "apogee_asl_m": flight.apogee_m + spec.site_altitude_m,
        "apogee_time_s": flight.apogee_time_s,
        "max_speed_mps": flight.max_speed_mps,
        "max_acceleration_mps2": flight.max_acceleration_mps2,
        "max_mach": flight.max_mach,
        "max_q_pa": flight.max_q_pa,
        "liftoff_time_s": flight.liftoff_time_s,
        "burnout_time_s": flight.burnout_time_s,
        "rail_exit_speed_mps": flight.rail_exit_speed_mps,
        "optimal_delay_s": flight.optimal_delay_s,
        "delay_s": prepared.propulsion.delay_s,
        "delay_error_s": prepared.propulsion.delay_s.map(|d| d - flight.optimal_delay_s),
        "ejection_time_s": flight.ejection_time_s,
        "landing_time_s": flight.landing_time_s,
        "landing_speed_mps": flight.landing_speed_mps,
        "max_descent_speed_mps": flight.max_descent_speed_mps,
        "downrange_m": flight.downrange_m,
        "crossrange_m": flight.crossrange_m,
        "landing_distance_m": flight.landing_distance_m,
        "events": events,
        "inputs": {
            "motor": {
                "designation": prepared.propulsion.motor.designation,
                "manufacturer": prepared.propulsion.motor.manufacturer,
                "source": prepared.motor.origin,
            },
            "delay_s": prepared.propulsion.delay_s,
            "delay_from": prepared.delay_reason,
            "thrust_model": spec.motor.thrust_model,
            "flight_model": spec.flight_model,
            "integrator": settings.method.to_string(),
            "dt_s": settings.dt_s,
            "rtol": settings.rtol,
            "atol": settings.atol,
            "stop": match settings.stop { Stop::Apogee => "apogee", Stop::Landing => "landing" },
            "body": spec.body_name,
            "atmosphere": spec.atmosphere_name,
            "gravity": match spec.gravity { GravityModel::Constant => "constant", GravityModel::InverseSquare => "inverse-square" },
            "site_altitude_m": spec.site_altitude_m,
            "rail_length_m": spec.rail_length_m,
        },
        "stats": {
            "accepted_steps": flight.stats.accepted,
            "rejected_steps": flight.stats.rejected,
            "evaluations": flight.stats.evaluations,
        },
        "warnings": warnings,
    })
}

fn text_of(prepared: &Prepared, flight: &Flight, warnings: &[String], units: Units) -> String {
    let (length, length_unit, speed_unit) = match units {
        Units::Si => (1.0, "m", "m/s"),
        Units::Imperial => (1.0 / 0.3048, "ft", "ft/s"),
    };
    // (+ 0.0 turns a -0.0 into 0.0 before printing.)
    let l = |m: f64| format!("{:.1} {length_unit}", m * length + 0.0);
    let v = |mps: f64| format!("{:.1} {speed_unit}", mps * length + 0.0);
    let option =
        |value: Option<f64>, f: &dyn Fn(f64) -> String| value.map_or("none".to_string(), f);
    let mut text = format!(
        "{} on {}  [{} model, {} {}, {}]\n",
        prepared.spec.name.as_deref().unwrap_or("rocket"),
        motor_label(&prepared.propulsion.motor),
        prepared.spec.motor.thrust_model,
        prepared.spec.flight_model,
        prepared.settings.method,
        prepared.spec.atmosphere_name,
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
    text.push_str(&format!("  max q          {:.0} Pa\n", flight.max_q_pa));
    text.push_str(&format!(
        "  rail exit      {}\n",
        option(flight.rail_exit_speed_mps, &v)
    ));
    text.push_str(&format!(
        "  burnout        {:.3} s\n",
        flight.burnout_time_s
    ));
    let delay = match prepared.propulsion.delay_s {
        Some(d) => format!(
            "{d} s ({}), {:+.2} s from the optimum",
            prepared.delay_reason,
            d - flight.optimal_delay_s
        ),
        None => format!("none ({})", prepared.delay_reason),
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
    text.push_str("  events:\n");
    for e in &flight.events {
        let device = e
            .device
            .as_ref()
            .map(|d| format!(" ({d})"))
            .unwrap_or_default();
        text.push_str(&format!(
            "    {:>9.3} s  {:<17} {:>10}  {:>10}\n",
            e.time_s,
            format!("{}{device}", e.kind.name()),
            l(e.altitude_m),
            v(e.speed_mps)
        ));
    }
    for warning in warnings {
        text.push_str(&format!("  warning: {warning}\n"));
    }
    text
}

fn csv_of(flight: &Flight, step_s: f64) -> String {
    let mut text = String::from(
        "t_s,altitude_m,speed_mps,acceleration_mps2,mass_kg,thrust_n,drag_n,mach,dynamic_pressure_pa\n",
    );
    for s in flight.resample(step_s) {
        let mach = s.mach.map(|m| m.to_string()).unwrap_or_default();
        text.push_str(&format!(
            "{},{},{},{},{},{},{},{mach},{}\n",
            s.t_s,
            s.altitude_m,
            s.velocity_mps.abs(),
            s.acceleration_mps2,
            s.mass_kg,
            s.thrust_n,
            s.drag_n,
            s.dynamic_pressure_pa
        ));
    }
    text
}

fn plot_of(prepared: &Prepared, flight: &Flight) -> Result<String> {
    let samples = flight.resample(0.01);
    let series = |label: &str, f: &dyn Fn(&thrust_sim::Sample) -> f64| Series {
        label: label.into(),
        points: samples.iter().map(|s| (s.t_s, f(s))).collect(),
        style: SeriesStyle::Line,
    };
    let panels = [
        Panel {
            y_label: "altitude (m)".into(),
            series: vec![series("altitude", &|s| s.altitude_m)],
        },
        Panel {
            y_label: "speed (m/s)".into(),
            series: vec![series("speed", &|s| s.velocity_mps.abs())],
        },
        Panel {
            y_label: "acceleration (m/s²)".into(),
            series: vec![series("acceleration", &|s| s.acceleration_mps2)],
        },
    ];
    let markers: Vec<(f64, String)> = flight
        .events
        .iter()
        .filter(|e| !matches!(e.kind, EventKind::Ignition | EventKind::MaxQ))
        .map(|e| {
            (
                e.time_s,
                e.device.clone().map_or(e.kind.name().to_string(), |d| {
                    format!("{} {d}", e.kind.name())
                }),
            )
        })
        .collect();
    let title = format!(
        "{} on {}",
        prepared.spec.name.as_deref().unwrap_or("rocket"),
        motor_label(&prepared.propulsion.motor)
    );
    Ok(plot_panels(&title, "time (s)", &panels, &markers)?)
}

/// What `thrust sim` writes besides standard output.
pub struct SimOutputs<'a> {
    pub format: TextOrJson,
    pub units: Units,
    pub csv: Option<&'a Path>,
    pub csv_step_s: f64,
    pub plot: Option<&'a Path>,
    pub force: bool,
}

pub fn sim(rocket_file: &Path, options: &SimOptions<'_>, outputs: &SimOutputs<'_>) -> Result<bool> {
    let mut prepared = prepare(rocket_file, options)?;
    prepared.settings.record = outputs.csv.is_some() || outputs.plot.is_some();
    if outputs.csv_step_s.is_nan() || outputs.csv_step_s <= 0.0 {
        bail!("--csv-step must be above 0 s");
    }
    let flight = fly(
        &prepared.vehicle,
        &prepared.propulsion,
        &prepared.environment,
        &prepared.launch,
        &prepared.settings,
    )
    .map_err(|e| anyhow!("{}: {e}", rocket_file.display()))?;
    let warnings = warnings(&prepared, &flight);
    match outputs.format {
        TextOrJson::Json => emit(&format!(
            "{}\n",
            serde_json::to_string_pretty(&json_of(&prepared, &flight, &warnings))?
        )),
        TextOrJson::Text => emit(&text_of(&prepared, &flight, &warnings, outputs.units)),
    }
    if let Some(path) = outputs.csv {
        write_atomically(
            path,
            csv_of(&flight, outputs.csv_step_s).as_bytes(),
            outputs.force,
        )?;
        eprintln!("{}: time series written", path.display());
    }
    if let Some(path) = outputs.plot {
        write_atomically(path, plot_of(&prepared, &flight)?.as_bytes(), outputs.force)?;
        eprintln!("{}: plot written", path.display());
    }
    Ok(true)
}

/// `thrust chute`: the diameter for a descent speed, or the speed under a diameter.
pub fn chute(
    mass_kg: f64,
    speed_mps: Option<f64>,
    diameter_m: Option<f64>,
    cd: f64,
    altitude_m: f64,
    format: TextOrJson,
) -> Result<bool> {
    for (name, value) in [
        ("--mass", Some(mass_kg)),
        ("--speed", speed_mps),
        ("--diameter", diameter_m),
        ("--cd", Some(cd)),
    ] {
        if let Some(v) = value
            && (v.is_nan() || v <= 0.0 || v.is_infinite())
        {
            bail!("{name} must be above 0, not {v}");
        }
    }
    if !(-1000.0..=80_000.0).contains(&altitude_m) {
        bail!("--altitude must lie between -1,000 and 80,000 m");
    }
    let density = Atmosphere::Us1976 {
        temperature_offset_k: 0.0,
    }
    .air(altitude_m)
    .density_kgpm3;
    let (diameter, speed) = match (speed_mps, diameter_m) {
        (Some(v), None) => (parachute_diameter_m(mass_kg, v, cd, density, G0_MPS2), v),
        (None, Some(d)) => (d, descent_speed_mps(mass_kg, d, cd, density, G0_MPS2)),
        _ => bail!(
            "give --speed (to size a canopy) or --diameter (to get its descent speed), not both"
        ),
    };
    match format {
        TextOrJson::Json => emit(&format!(
            "{}\n",
            serde_json::to_string_pretty(&json!({
                "mass_kg": mass_kg, "cd": cd, "altitude_m": altitude_m,
                "diameter_m": diameter, "descent_speed_mps": speed, "air_density_kgpm3": density,
            }))?
        )),
        TextOrJson::Text => emit(&format!(
            "canopy diameter {diameter:.3} m ({:.1} in) for {speed:.2} m/s ({:.1} ft/s) with {mass_kg} kg, C_D {cd}, air {density:.4} kg/m³ at {altitude_m} m\n",
            diameter / 0.0254,
            speed / 0.3048
        )),
    }
    Ok(true)
}
