//! `thrust mc`: Monte Carlo dispersion of a one-motor rocket over the spreads of its
//! `[dispersion]` table.

use crate::output::{progress, write_atomically};
use crate::{TextOrJson, emit};
use anyhow::{Context, Result, anyhow, bail};
use rayon::prelude::*;
use serde_json::{Value, json};
use std::path::Path;
use thrust_design::{Dispersion, Perturbation, Spread, Statistics};
use thrust_design::{Overrides, Scenario, fly_single, prepare};
use thrust_interp::{AnyThrust, ModelKind};
use thrust_parser::Motor;
use thrust_report::{Histogram, plot_dispersion};
use thrust_sim::{
    Drag, Environment, Flight, Launch, Propulsion, SimError, Stage, StagePropulsion, Vehicle,
};

/// Samples flown between two checks of `--until-ci`.
const BATCH: usize = 1000;

/// What one sample gives.
#[derive(Debug, Clone, Copy)]
struct Outcome {
    apogee_m: f64,
    max_speed_mps: f64,
    landing_distance_m: Option<f64>,
    landing_speed_mps: Option<f64>,
    downrange_m: f64,
    crossrange_m: f64,
}

impl Outcome {
    fn of(flight: &Flight) -> Outcome {
        let landed = flight.landing_time_s.is_some();
        Outcome {
            apogee_m: flight.apogee_m,
            max_speed_mps: flight.max_speed_mps,
            landing_distance_m: landed.then_some(flight.landing_distance_m),
            landing_speed_mps: flight.landing_speed_mps,
            downrange_m: flight.downrange_m,
            crossrange_m: flight.crossrange_m,
        }
    }
}

/// The nominal rocket, everything a sample varies.
struct Nominal<'a> {
    prepared: &'a Scenario,
    vehicle: Vehicle,
    propulsion: &'a Propulsion,
    kind: ModelKind,
}

impl Nominal<'_> {
    /// Flies sample `p`: offsets added to the nominal inputs (a zero offset leaves an input
    /// exactly as it is, so spreads of zero give the nominal flight bit for bit).
    fn fly(&self, p: &Perturbation) -> Result<Outcome, SimError> {
        let prepared = self.prepared;
        let mut vehicle = self.vehicle.clone();
        vehicle.dry_mass_kg += p.dry_mass_kg;
        if vehicle.dry_mass_kg.is_nan() || vehicle.dry_mass_kg <= 0.0 {
            return Err(SimError::Input("a sampled dry mass is not above 0".into()));
        }
        if p.cd != 0.0 {
            vehicle.drag = match &vehicle.drag {
                Drag::Constant(cd) => Drag::Constant((cd + p.cd).max(0.0)),
                Drag::MachTable(table) => Drag::MachTable(
                    table
                        .iter()
                        .map(|&(m, cd)| (m, (cd + p.cd).max(0.0)))
                        .collect(),
                ),
            };
        }
        let scaled;
        let mut propulsion = self.propulsion;
        if p.total_impulse_percent != 0.0 || p.delay_s != 0.0 {
            let factor = 1.0 + p.total_impulse_percent / 100.0;
            let mut motor: Motor = propulsion.motor.clone();
            for point in &mut motor.points {
                point.thrust_n *= factor.max(0.0);
            }
            let model = if p.total_impulse_percent != 0.0 {
                AnyThrust::new(&motor, self.kind).map_err(|e| SimError::Input(e.to_string()))?
            } else {
                propulsion.model.clone()
            };
            scaled = Propulsion {
                motor,
                model,
                delay_s: propulsion.delay_s.map(|d| (d + p.delay_s).max(0.0)),
            };
            propulsion = &scaled;
        }
        let mut environment: Environment = prepared.environment.clone();
        environment.wind_mps = (environment.wind_mps + p.wind_mps).max(0.0);
        environment.wind_from_deg += p.wind_from_deg;
        let mut launch: Launch = prepared.launch;
        let mut flipped = false;
        if p.rail_angle_deg != 0.0 {
            // Tilted past the vertical: the same angle on the other side of it.
            let elevation = launch.elevation_deg - p.rail_angle_deg;
            if elevation > 90.0 {
                launch.elevation_deg = 180.0 - elevation;
                launch.heading_deg += 180.0;
                flipped = true;
            } else {
                launch.elevation_deg = elevation.max(1.0);
            }
        }
        let flight = fly_single(
            &vehicle,
            propulsion,
            &environment,
            &launch,
            &prepared.settings,
            prepared.planar(),
            prepared.spec.guidance,
        )?;
        let mut outcome = Outcome::of(&flight);
        if flipped {
            // Flown in the reversed plane: back to the nominal heading's axes.
            outcome.downrange_m = -outcome.downrange_m;
            outcome.crossrange_m = -outcome.crossrange_m;
        }
        Ok(outcome)
    }
}

/// What `thrust mc` was asked.
pub struct McOptions<'a> {
    pub samples: usize,
    pub seed: u64,
    pub until_ci_m: Option<f64>,
    pub threads: Option<usize>,
    pub format: TextOrJson,
    pub plot: Option<&'a Path>,
    pub force: bool,
    pub library: Option<&'a Path>,
}

fn statistics_json(values: &[f64]) -> Value {
    if values.is_empty() {
        return Value::Null;
    }
    let s = Statistics::of(values);
    json!({"mean": s.mean, "std": s.std, "min": s.min, "p05": s.p05, "p50": s.p50, "p95": s.p95, "max": s.max})
}

fn spread_json(spread: &Spread) -> Value {
    match *spread {
        Spread::Normal { sd } => json!({"distribution": "normal", "sd": sd}),
        Spread::Uniform { half_width } => {
            json!({"distribution": "uniform", "half_width": half_width, "sd": spread.sd()})
        }
    }
}

/// An input's name, spread, nominal value and offset in a draw.
type InputEntry = (&'static str, Option<Spread>, f64, fn(&Perturbation) -> f64);

/// Each declared input: its nominal value, its spread, and the mean and standard deviation
/// of the values drawn.
fn inputs_json(dispersion: &Dispersion, nominal: &Nominal<'_>, draws: &[Perturbation]) -> Value {
    let prepared = nominal.prepared;
    let cd = match &nominal.vehicle.drag {
        Drag::Constant(cd) => *cd,
        Drag::MachTable(table) => table.first().map_or(0.0, |p| p.1),
    };
    let entries: [InputEntry; 7] = [
        (
            "dry_mass_kg",
            dispersion.dry_mass_kg,
            nominal.vehicle.dry_mass_kg,
            |p| p.dry_mass_kg,
        ),
        ("cd", dispersion.cd, cd, |p| p.cd),
        (
            "total_impulse_percent",
            dispersion.total_impulse_percent,
            0.0,
            |p| p.total_impulse_percent,
        ),
        (
            "delay_s",
            dispersion.delay_s,
            nominal.propulsion.delay_s.unwrap_or(0.0),
            |p| p.delay_s,
        ),
        ("rail_angle_deg", dispersion.rail_angle_deg, 0.0, |p| {
            p.rail_angle_deg
        }),
        (
            "wind_mps",
            dispersion.wind_mps,
            prepared.environment.wind_mps,
            |p| p.wind_mps,
        ),
        (
            "wind_from_deg",
            dispersion.wind_from_deg,
            prepared.environment.wind_from_deg,
            |p| p.wind_from_deg,
        ),
    ];
    let mut object = serde_json::Map::new();
    for (name, spread, base, offset) in entries {
        let Some(spread) = spread else { continue };
        let values: Vec<f64> = draws.iter().map(|p| base + offset(p)).collect();
        let s = Statistics::of(&values);
        let mut entry = spread_json(&spread);
        if let Some(map) = entry.as_object_mut() {
            map.insert("nominal".into(), json!(base));
            map.insert("sampled_mean".into(), json!(s.mean));
            map.insert("sampled_std".into(), json!(s.std));
        }
        object.insert(name.into(), entry);
    }
    Value::Object(object)
}

pub fn mc(rocket_file: &Path, options: &McOptions<'_>) -> Result<bool> {
    if options.samples == 0 || options.samples > 10_000_000 {
        bail!("--samples must lie between 1 and 10,000,000");
    }
    if let Some(m) = options.until_ci_m
        && (m.is_nan() || m <= 0.0)
    {
        bail!("--until-ci must be above 0 m");
    }
    let library = thrust_library::Library {
        user_dir: options.library,
    };
    let sim_options = Overrides {
        motor: None,
        integrator: None,
        dt_s: None,
        rtol: None,
        resolver: &library,
    };
    let prepared = prepare(rocket_file, &sim_options)?;
    let propulsion = match prepared.stages.as_slice() {
        [
            Stage {
                propulsion:
                    StagePropulsion::Motors {
                        propulsion,
                        count: 1,
                    },
                ..
            },
        ] => propulsion,
        _ => bail!(
            "{}: thrust mc flies one-motor rockets ([rocket] and [motor]); this file has stages, an engine or a cluster",
            rocket_file.display()
        ),
    };
    let dispersion = prepared.spec.dispersion;
    if dispersion.is_empty() {
        eprintln!(
            "{}: no [dispersion] table: every sample is the nominal flight",
            rocket_file.display()
        );
    }
    let kind = prepared
        .spec
        .single_motor()
        .map(|m| ModelKind::from_name(&m.thrust_model, m.degree))
        .transpose()
        .map_err(|e| anyhow!(e))?
        .unwrap_or(ModelKind::Linear);
    let nominal = Nominal {
        prepared: &prepared,
        vehicle: prepared.spec.vehicle(),
        propulsion,
        kind,
    };
    let nominal_flight = nominal
        .fly(&Perturbation::default())
        .map_err(|e| anyhow!("{}: {e}", rocket_file.display()))?;
    let pool = {
        let mut builder = rayon::ThreadPoolBuilder::new();
        if let Some(threads) = options.threads {
            builder = builder.num_threads(threads.max(1));
        }
        builder.build().context("cannot start the worker threads")?
    };
    let started = std::time::Instant::now();
    let bar = progress(options.samples, 10_000, "flying");
    let mut draws: Vec<Perturbation> = Vec::new();
    let mut outcomes: Vec<Result<Outcome, SimError>> = Vec::new();
    let mut stopped_by_ci = false;
    while outcomes.len() < options.samples {
        let start = outcomes.len();
        let end = match options.until_ci_m {
            Some(_) => (start + BATCH).min(options.samples),
            None => options.samples,
        };
        let batch: Vec<(Perturbation, Result<Outcome, SimError>)> = pool.install(|| {
            (start..end)
                .into_par_iter()
                .map(|index| {
                    let draw = dispersion.draw(options.seed, index as u64);
                    let outcome = nominal.fly(&draw);
                    if let Some(bar) = &bar
                        && index % 256 == 0
                    {
                        bar.set_position(index as u64);
                    }
                    (draw, outcome)
                })
                .collect()
        });
        for (draw, outcome) in batch {
            draws.push(draw);
            outcomes.push(outcome);
        }
        if let Some(target) = options.until_ci_m {
            let apogees: Vec<f64> = outcomes
                .iter()
                .filter_map(|o| o.as_ref().ok().map(|o| o.apogee_m))
                .collect();
            if Statistics::of(&apogees).mean_half_width_95() < target {
                stopped_by_ci = true;
                break;
            }
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let elapsed = started.elapsed().as_secs_f64();
    let flown: Vec<Outcome> = outcomes
        .iter()
        .filter_map(|o| o.as_ref().ok().copied())
        .collect();
    let failed = outcomes.len() - flown.len();
    let column =
        |f: fn(&Outcome) -> Option<f64>| -> Vec<f64> { flown.iter().filter_map(f).collect() };
    let apogees = column(|o| Some(o.apogee_m));
    let apogee_stats = Statistics::of(&apogees);
    eprintln!(
        "{} flights in {elapsed:.3} s ({:.0} flights/s, {} threads)",
        outcomes.len(),
        outcomes.len() as f64 / elapsed.max(1e-9),
        pool.current_num_threads()
    );
    let report = json!({
        "name": prepared.spec.name,
        "samples": outcomes.len(),
        "seed": options.seed,
        "failed": failed,
        "stopped_by": if stopped_by_ci { "until_ci" } else { "samples" },
        "apogee_ci95_half_width_m": if apogee_stats.count > 1 { json!(apogee_stats.mean_half_width_95()) } else { Value::Null },
        "apogee_m": statistics_json(&apogees),
        "max_speed_mps": statistics_json(&column(|o| Some(o.max_speed_mps))),
        "landing_distance_m": statistics_json(&column(|o| o.landing_distance_m)),
        "landing_speed_mps": statistics_json(&column(|o| o.landing_speed_mps)),
        "downrange_m": statistics_json(&column(|o| o.landing_distance_m.map(|_| o.downrange_m))),
        "crossrange_m": statistics_json(&column(|o| o.landing_distance_m.map(|_| o.crossrange_m))),
        "nominal": {
            "apogee_m": nominal_flight.apogee_m,
            "max_speed_mps": nominal_flight.max_speed_mps,
            "landing_distance_m": nominal_flight.landing_distance_m,
            "landing_speed_mps": nominal_flight.landing_speed_mps,
        },
        "inputs": inputs_json(&dispersion, &nominal, &draws),
    });
    match options.format {
        TextOrJson::Json => emit(&format!("{}\n", serde_json::to_string_pretty(&report)?)),
        TextOrJson::Text => emit(&text_of(&report)),
    }
    if let Some(path) = options.plot {
        let histograms = [
            ("apogee (m)", apogees.clone()),
            ("max speed (m/s)", column(|o| Some(o.max_speed_mps))),
            ("landing distance (m)", column(|o| o.landing_distance_m)),
            ("landing speed (m/s)", column(|o| o.landing_speed_mps)),
        ]
        .map(|(label, values)| Histogram {
            label: label.into(),
            values,
        });
        let points: Vec<(f64, f64)> = flown
            .iter()
            .filter(|o| o.landing_distance_m.is_some())
            .map(|o| (o.downrange_m, o.crossrange_m))
            .collect();
        let title = format!(
            "{}: {} samples, seed {}",
            prepared.spec.name.as_deref().unwrap_or("rocket"),
            outcomes.len(),
            options.seed
        );
        let svg = plot_dispersion(
            &title,
            &histograms,
            "downrange (m)",
            "crossrange (m, right of the heading)",
            &points,
        )?;
        write_atomically(path, svg.as_bytes(), options.force)?;
        eprintln!("{}: plot written", path.display());
    }
    Ok(true)
}

fn text_of(report: &Value) -> String {
    let mut text = format!(
        "{}: {} samples (seed {}, {} failed, stopped by {})\n",
        report["name"].as_str().unwrap_or("rocket"),
        report["samples"],
        report["seed"],
        report["failed"],
        report["stopped_by"].as_str().unwrap_or("")
    );
    text.push_str(&format!(
        "  {:<22} {:>10} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10}\n",
        "", "mean", "std", "min", "p05", "p50", "p95", "max"
    ));
    for (key, label) in [
        ("apogee_m", "apogee (m)"),
        ("max_speed_mps", "max speed (m/s)"),
        ("landing_distance_m", "landing distance (m)"),
        ("landing_speed_mps", "landing speed (m/s)"),
    ] {
        let s = &report[key];
        if s.is_null() {
            text.push_str(&format!("  {label:<22} (none)\n"));
            continue;
        }
        let v = |field: &str| s[field].as_f64().unwrap_or(f64::NAN);
        text.push_str(&format!(
            "  {label:<22} {:>10.2} {:>9.2} {:>10.2} {:>10.2} {:>10.2} {:>10.2} {:>10.2}\n",
            v("mean"),
            v("std"),
            v("min"),
            v("p05"),
            v("p50"),
            v("p95"),
            v("max")
        ));
    }
    if let Some(half) = report["apogee_ci95_half_width_m"].as_f64() {
        text.push_str(&format!("  mean apogee ± {half:.2} m (95 % confidence)\n"));
    }
    text
}
