//! `thrust sim` and `thrust chute`.

use crate::output::write_atomically;
use crate::{TextOrJson, emit};
use anyhow::{Context, Result, anyhow, bail};
use serde_json::{Value, json};
use std::path::Path;
use thrust_design::{Overrides, PropulsionSpec, Scenario, flight_warnings, prepare};
use thrust_parser::Motor;
use thrust_report::Units;
use thrust_report::{Panel, Series, SeriesStyle, plot_panels};
use thrust_sim::{
    Atmosphere, EventKind, Flight, G0_MPS2, GravityModel, Guidance, Stop, descent_speed_mps,
    parachute_diameter_m,
};

fn motor_label(motor: &Motor) -> String {
    format!("{} {}", motor.manufacturer, motor.designation)
}

fn events_json(events: &[thrust_sim::Event]) -> Vec<Value> {
    events
        .iter()
        .map(|e| {
            let mut object = json!({"name": e.kind.name(), "time_s": e.time_s, "altitude_m": e.altitude_m, "speed_mps": e.speed_mps});
            if let (Some(device), Some(map)) = (&e.device, object.as_object_mut()) {
                map.insert("device".into(), json!(device));
            }
            object
        })
        .collect()
}

fn stage_inputs_json(prepared: &Scenario) -> Vec<Value> {
    prepared
        .spec
        .stages
        .iter()
        .zip(&prepared.motors)
        .map(|(stage, motor)| {
            let propulsion = match &stage.propulsion {
                PropulsionSpec::Unpowered => json!(null),
                PropulsionSpec::Motors { motor: spec, count } => json!({
                    "kind": "motor",
                    "count": count,
                    "designation": motor.as_ref().map(|m| &m.loaded.parsed.value.designation),
                    "manufacturer": motor.as_ref().map(|m| &m.loaded.parsed.value.manufacturer),
                    "source": motor.as_ref().map(|m| &m.loaded.origin),
                    "thrust_model": spec.thrust_model,
                    "delay_s": motor.as_ref().and_then(|m| m.delay_s),
                }),
                PropulsionSpec::Liquid {
                    engine,
                    propellant_kg,
                    landing_reserve_kg,
                } => json!({
                    "kind": "liquid",
                    "mass_flow_kgps": engine.mass_flow_kgps,
                    "isp_sea_level_s": engine.isp_sea_level_s,
                    "isp_vacuum_s": engine.isp_vacuum_s,
                    "throttle": engine.throttle.iter().map(|p| [p.0, p.1]).collect::<Vec<_>>(),
                    "propellant_kg": propellant_kg,
                    "landing_reserve_kg": landing_reserve_kg,
                }),
            };
            json!({
                "name": stage.name,
                "dry_mass_kg": stage.airframe.dry_mass_kg,
                "reference_area_m2": stage.airframe.reference_area_m2,
                "propulsion": propulsion,
                "separation_delay_s": stage.separation_delay_s,
                "ignition_delay_s": stage.ignition_delay_s,
            })
        })
        .collect()
}

fn json_of(prepared: &Scenario, flight: &Flight, warnings: &[String]) -> Value {
    let spec = &prepared.spec;
    let settings = &prepared.settings;
    let first = prepared.first_motor();
    let delay_s = first.and_then(|m| m.delay_s);
    let stages: Vec<Value> = flight
        .stages
        .iter()
        .map(|stage| {
            json!({
                "name": stage.name,
                "separation_time_s": stage.separation_time_s,
                "apogee_m": stage.apogee_m,
                "landing_time_s": stage.landing_time_s,
                "landing_speed_mps": stage.landing_speed_mps,
                "downrange_m": stage.downrange_m,
                "crossrange_m": stage.crossrange_m,
                "events": events_json(&stage.events),
            })
        })
        .collect();
    let guidance = match spec.guidance {
        Guidance::GravityTurn => json!({"mode": "gravity-turn"}),
        Guidance::PitchProgram {
            initial_deg,
            start_s,
            final_deg,
            end_s,
        } => json!({
            "mode": "pitch-programme", "initial_pitch_deg": initial_deg, "start_s": start_s,
            "final_pitch_deg": final_deg, "end_s": end_s,
        }),
    };
    json!({
        "name": spec.name,
        "apogee_m": flight.apogee_m,
        "apogee_asl_m": flight.apogee_m + spec.site_altitude_m,
        "apogee_time_s": flight.apogee_time_s,
        "max_speed_mps": flight.max_speed_mps,
        "max_acceleration_mps2": flight.max_acceleration_mps2,
        "max_mach": flight.max_mach,
        "max_q_pa": flight.max_q_pa,
        "max_q_time_s": flight.max_q_time_s,
        "liftoff_time_s": flight.liftoff_time_s,
        "burnout_time_s": flight.burnout_time_s,
        "burnout_altitude_m": flight.burnout_altitude_m,
        "burnout_speed_mps": flight.burnout_speed_mps,
        "burnout_flight_path_deg": flight.burnout_flight_path_deg,
        "specific_energy_jpkg": flight.specific_energy_jpkg,
        "rail_exit_speed_mps": flight.rail_exit_speed_mps,
        "optimal_delay_s": flight.optimal_delay_s,
        "delay_s": delay_s,
        "delay_error_s": delay_s.map(|d| d - flight.optimal_delay_s),
        "ejection_time_s": flight.ejection_time_s,
        "landing_time_s": flight.landing_time_s,
        "landing_speed_mps": flight.landing_speed_mps,
        "max_descent_speed_mps": flight.max_descent_speed_mps,
        "downrange_m": flight.downrange_m,
        "crossrange_m": flight.crossrange_m,
        "landing_distance_m": flight.landing_distance_m,
        "events": events_json(&flight.events),
        "stages": stages,
        "inputs": {
            "motor": first.map(|m| json!({
                "designation": m.loaded.parsed.value.designation,
                "manufacturer": m.loaded.parsed.value.manufacturer,
                "source": m.loaded.origin,
            })),
            "delay_s": delay_s,
            "delay_from": first.map(|m| m.delay_reason),
            "thrust_model": spec.single_motor().map(|m| m.thrust_model.as_str()),
            "stages": stage_inputs_json(prepared),
            "guidance": guidance,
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
            "elevation_deg": spec.elevation_deg,
            "heading_deg": spec.heading_deg,
        },
        "stats": {
            "accepted_steps": flight.stats.accepted,
            "rejected_steps": flight.stats.rejected,
            "evaluations": flight.stats.evaluations,
        },
        "warnings": warnings,
    })
}

/// "Alpha on Estes C6-5" or "Launcher (2 stages, liquid)".
fn vehicle_label(prepared: &Scenario) -> String {
    let name = prepared.spec.name.as_deref().unwrap_or("rocket");
    match (prepared.spec.single_motor(), prepared.first_motor()) {
        (Some(_), Some(motor)) => format!("{name} on {}", motor_label(&motor.loaded.parsed.value)),
        _ => {
            let count = prepared.stages.len();
            format!(
                "{name} ({count} stage{})",
                if count == 1 { "" } else { "s" }
            )
        }
    }
}

fn text_of(prepared: &Scenario, flight: &Flight, warnings: &[String], units: Units) -> String {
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
        "{}  [{} model, {} {}, {}]\n",
        vehicle_label(prepared),
        prepared
            .spec
            .single_motor()
            .map_or("per-stage", |m| m.thrust_model.as_str()),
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
    if let (Some(h), Some(speed), Some(gamma)) = (
        flight.burnout_altitude_m,
        flight.burnout_speed_mps,
        flight.burnout_flight_path_deg,
    ) && prepared.spec.flight_model == "3dof"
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
    let first = prepared.first_motor();
    let delay = match first.map(|m| (m.delay_s, m.delay_reason)) {
        Some((Some(d), reason)) => format!(
            "{d} s ({reason}), {:+.2} s from the optimum",
            d - flight.optimal_delay_s
        ),
        Some((None, reason)) => format!("none ({reason})"),
        None => "none (no motor)".into(),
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
                    "lands at {t:.1} s, {}, {} downrange",
                    v(speed),
                    l(stage.downrange_m)
                ),
                _ => "not landed by the time guard".into(),
            }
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
        "t_s,altitude_m,speed_mps,acceleration_mps2,mass_kg,thrust_n,drag_n,mach,dynamic_pressure_pa,downrange_m,horizontal_velocity_mps,vertical_velocity_mps\n",
    );
    for s in flight.resample(step_s) {
        let mach = s.mach.map(|m| m.to_string()).unwrap_or_default();
        text.push_str(&format!(
            "{},{},{},{},{},{},{},{mach},{},{},{},{}\n",
            s.t_s,
            s.altitude_m,
            s.horizontal_velocity_mps.hypot(s.vertical_velocity_mps),
            s.acceleration_mps2,
            s.mass_kg,
            s.thrust_n,
            s.drag_n,
            s.dynamic_pressure_pa,
            s.downrange_m,
            s.horizontal_velocity_mps,
            s.vertical_velocity_mps
        ));
    }
    text
}

fn plot_of(prepared: &Scenario, flight: &Flight) -> Result<String> {
    // About 2,000 points per curve: 10 ms for a model rocket, coarser for a long flight.
    let duration_s = flight.samples.last().map_or(0.0, |s| s.t_s);
    let samples = flight.resample((duration_s / 2000.0).max(0.01));
    let series = |label: &str, f: &dyn Fn(&thrust_sim::Sample) -> f64| Series {
        label: label.into(),
        points: samples.iter().map(|s| (s.t_s, f(s))).collect(),
        style: SeriesStyle::Line,
    };
    let panels = if prepared.spec.flight_model == "3dof" {
        let body = prepared.environment.body;
        let site = prepared.environment.site_altitude_m;
        vec![
            Panel {
                y_label: "altitude (km)".into(),
                series: vec![series("altitude", &|s| s.altitude_m / 1e3)],
            },
            Panel {
                y_label: "speed (m/s)".into(),
                series: vec![series("speed", &|s| {
                    s.horizontal_velocity_mps.hypot(s.vertical_velocity_mps)
                })],
            },
            Panel {
                y_label: "Mach".into(),
                series: vec![series("Mach", &|s| s.mach.unwrap_or(0.0))],
            },
            Panel {
                y_label: "downrange (km)".into(),
                series: vec![series("downrange", &|s| s.downrange_m / 1e3)],
            },
            Panel {
                y_label: "flight path (deg)".into(),
                series: vec![series("flight-path angle", &|s| {
                    if s.horizontal_velocity_mps == 0.0 && s.vertical_velocity_mps == 0.0 {
                        90.0
                    } else {
                        s.vertical_velocity_mps
                            .atan2(s.horizontal_velocity_mps)
                            .to_degrees()
                    }
                })],
            },
            Panel {
                y_label: "mass (t)".into(),
                series: vec![series("mass", &|s| s.mass_kg / 1e3)],
            },
            Panel {
                y_label: "dynamic pressure (kPa)".into(),
                series: vec![series("q", &|s| s.dynamic_pressure_pa / 1e3)],
            },
            Panel {
                y_label: "specific energy (MJ/kg)".into(),
                series: vec![series("v²/2 − μ/r", &|s| {
                    thrust_sim::specific_energy_jpkg(
                        body,
                        site + s.altitude_m,
                        s.horizontal_velocity_mps.hypot(s.vertical_velocity_mps),
                    ) / 1e6
                })],
            },
        ]
    } else {
        vec![
            Panel {
                y_label: "altitude (m)".into(),
                series: vec![series("altitude", &|s| s.altitude_m)],
            },
            Panel {
                y_label: "speed (m/s)".into(),
                series: vec![series("speed", &|s| s.vertical_velocity_mps.abs())],
            },
            Panel {
                y_label: "acceleration (m/s²)".into(),
                series: vec![series("acceleration", &|s| s.acceleration_mps2)],
            },
        ]
    };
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
    let title = vehicle_label(prepared);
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
    pub compare: Option<CompareOptions<'a>>,
}

/// `--compare LOG.csv` and its options.
pub struct CompareOptions<'a> {
    pub log: &'a Path,
    pub log_options: thrust_sim::LogOptions,
    pub offset_s: Option<f64>,
    pub plot: Option<&'a Path>,
}

fn comparison_json(c: &thrust_sim::Comparison, log: &thrust_sim::FlightLog, file: &Path) -> Value {
    json!({
        "log": file.display().to_string(),
        "time_column": log.time_column,
        "altitude_column": log.altitude_column,
        "altitude_unit": log.altitude_unit,
        "measured_apogee_m": c.measured_apogee_m,
        "simulated_apogee_m": c.simulated_apogee_m,
        "apogee_difference_m": c.apogee_difference_m,
        "apogee_difference_percent": c.apogee_difference_percent,
        "measured_apogee_time_s": c.measured_apogee_time_s,
        "simulated_apogee_time_s": c.simulated_apogee_time_s,
        "apogee_time_difference_s": c.apogee_time_difference_s,
        "measured_max_speed_mps": c.measured_max_speed_mps,
        "simulated_max_speed_mps": c.simulated_max_speed_mps,
        "ascent_rms_m": c.ascent_rms_m,
        "compared_points": c.compared_points,
        "offset_s": c.offset_s,
        "alignment": c.alignment,
    })
}

fn comparison_text(c: &thrust_sim::Comparison) -> String {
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

pub fn sim(rocket_file: &Path, options: &Overrides<'_>, outputs: &SimOutputs<'_>) -> Result<bool> {
    let mut prepared = prepare(rocket_file, options)?;
    prepared.settings.record =
        outputs.csv.is_some() || outputs.plot.is_some() || outputs.compare.is_some();
    if outputs.csv_step_s.is_nan() || outputs.csv_step_s <= 0.0 {
        bail!("--csv-step must be above 0 s");
    }
    let flight = prepared
        .fly()
        .map_err(|e| anyhow!("{}: {e}", rocket_file.display()))?;
    let warnings = flight_warnings(&prepared, &flight);
    let compared = match &outputs.compare {
        Some(compare) => {
            let origin = compare.log.display();
            let bytes =
                std::fs::read(compare.log).with_context(|| format!("{origin}: cannot read"))?;
            let log =
                thrust_sim::read_flight_log(&String::from_utf8_lossy(&bytes), &compare.log_options)
                    .map_err(|e| anyhow!("{origin}: {e}"))?;
            let comparison = thrust_sim::compare_flight(&flight, &log, compare.offset_s)
                .map_err(|e| anyhow!("{origin}: {e}"))?;
            Some((log, comparison))
        }
        None => None,
    };
    match outputs.format {
        TextOrJson::Json => {
            let mut value = json_of(&prepared, &flight, &warnings);
            if let (Some((log, comparison)), Some(compare), Some(map)) =
                (&compared, &outputs.compare, value.as_object_mut())
            {
                map.insert(
                    "comparison".into(),
                    comparison_json(comparison, log, compare.log),
                );
            }
            emit(&format!("{}\n", serde_json::to_string_pretty(&value)?))
        }
        TextOrJson::Text => {
            let mut text = text_of(&prepared, &flight, &warnings, outputs.units);
            if let Some((_, comparison)) = &compared {
                text.push_str(&comparison_text(comparison));
            }
            emit(&text)
        }
    }
    if let (
        Some((log, comparison)),
        Some(CompareOptions {
            plot: Some(path), ..
        }),
    ) = (&compared, &outputs.compare)
    {
        let simulated: Vec<(f64, f64)> = flight
            .resample(0.05)
            .iter()
            .map(|s| (s.t_s, s.altitude_m))
            .collect();
        let logged: Vec<(f64, f64)> = log
            .times_s
            .iter()
            .zip(&log.altitudes_m)
            .map(|(t, h)| (t + comparison.offset_s, *h))
            .filter(|(t, _)| *t >= 0.0)
            .collect();
        let series = [
            Series {
                label: "thrust sim".into(),
                points: simulated,
                style: SeriesStyle::Line,
            },
            Series {
                label: format!("log ({})", log.altitude_column),
                points: logged,
                style: SeriesStyle::Line,
            },
        ];
        let title = format!(
            "{}: apogee {:.1} m simulated, {:.1} m measured ({:+.2} %)",
            prepared.spec.name.as_deref().unwrap_or("rocket"),
            comparison.simulated_apogee_m,
            comparison.measured_apogee_m,
            comparison.apogee_difference_percent
        );
        let svg = thrust_report::plot_curves(
            &title,
            "time (s)",
            "altitude above the pad (m)",
            &series,
            &[],
        )?;
        write_atomically(path, svg.as_bytes(), outputs.force)?;
        eprintln!("{}: comparison plot written", path.display());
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
