//! `thrust guide`: fly one rocket on every library motor that fits its mount and rank them.

use crate::compare::class_range;
use crate::emit;
use crate::output::{progress, write_atomically};
use anyhow::{Result, bail};
use rayon::prelude::*;
use serde_json::{Value, json};
use std::path::Path;
use thrust_design::{MIN_RAIL_EXIT_SPEED_MPS, Overrides, Scenario, fly_single, prepare};
use thrust_interp::{AnyThrust, ModelKind, MotorStatistics};
use thrust_library::Library;
use thrust_library::{LoadedMotor, scan_library};
use thrust_sim::{Deploy, G0_MPS2, Propulsion, SimError, Stop};

/// How `thrust guide` prints its ranking.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum GuideFormat {
    Text,
    Json,
    Csv,
    Html,
}

/// Below this rail exit speed the rocket may weathercock or tip, m/s.
/// Below this average thrust-to-weight ratio the rocket is sluggish off the pad.
const MIN_THRUST_TO_WEIGHT: f64 = 5.0;
/// A delay further than this from the optimum opens the parachute too far from apogee, s.
const MAX_DELAY_ERROR_S: f64 = 1.0;

/// One motor's result.
struct Row {
    motor: String,
    source: String,
    class: String,
    total_impulse_ns: f64,
    apogee_m: Option<f64>,
    max_speed_mps: Option<f64>,
    max_acceleration_mps2: Option<f64>,
    rail_exit_speed_mps: Option<f64>,
    thrust_to_weight: f64,
    optimal_delay_s: Option<f64>,
    best_delay_s: Option<f64>,
    delay_error_s: Option<f64>,
    verdict: &'static str,
    reasons: Vec<String>,
}

impl Row {
    fn to_json(&self) -> Value {
        json!({
            "motor": self.motor,
            "source": self.source,
            "impulse_class": self.class,
            "total_impulse_ns": self.total_impulse_ns,
            "apogee_m": self.apogee_m,
            "max_speed_mps": self.max_speed_mps,
            "max_acceleration_mps2": self.max_acceleration_mps2,
            "rail_exit_speed_mps": self.rail_exit_speed_mps,
            "thrust_to_weight": self.thrust_to_weight,
            "optimal_delay_s": self.optimal_delay_s,
            "best_delay_s": self.best_delay_s,
            "delay_error_s": self.delay_error_s,
            "verdict": self.verdict,
            "reasons": self.reasons,
        })
    }
}

/// The motor flown in the rocket, with its own delays: once without ejection for the
/// optimum delay, then (when a device opens at ejection) with the listed delay nearest it,
/// exactly as `thrust sim --motor NAME-DELAY` flies it.
fn assess(prepared: &Scenario, loaded: &LoadedMotor, kind: ModelKind) -> Row {
    let motor = &loaded.parsed.value;
    let stats = MotorStatistics::of(motor);
    let vehicle = prepared.spec.vehicle();
    let liftoff_mass_kg = vehicle.dry_mass_kg + motor.total_mass_kg;
    let thrust_to_weight = stats.average_thrust_n / (liftoff_mass_kg * G0_MPS2);
    let mut row = Row {
        motor: format!("{} {}", motor.manufacturer, motor.designation),
        source: loaded.origin.clone(),
        class: stats.impulse_class.to_string(),
        total_impulse_ns: stats.total_impulse_ns,
        apogee_m: None,
        max_speed_mps: None,
        max_acceleration_mps2: None,
        rail_exit_speed_mps: None,
        thrust_to_weight,
        optimal_delay_s: None,
        best_delay_s: None,
        delay_error_s: None,
        verdict: "unsuitable",
        reasons: Vec::new(),
    };
    let model = match AnyThrust::new(motor, kind) {
        Ok(model) => model,
        Err(error) => {
            row.reasons.push(format!("no thrust model: {error}"));
            return row;
        }
    };
    let settings = thrust_sim::Settings {
        stop: Stop::Apogee,
        record: false,
        ..prepared.settings
    };
    let fly_with = |delay_s: Option<f64>| {
        let propulsion = Propulsion {
            motor: motor.clone(),
            model: model.clone(),
            delay_s,
        };
        fly_single(
            &vehicle,
            &propulsion,
            &prepared.environment,
            &prepared.launch,
            &settings,
            prepared.planar(),
            prepared.spec.guidance,
        )
    };
    let first = match fly_with(None) {
        Ok(flight) => flight,
        Err(SimError::NeverLeavesPad { .. }) => {
            row.reasons
                .push("never leaves the pad: peak thrust below the weight".into());
            return row;
        }
        Err(error) => {
            row.reasons.push(error.to_string());
            return row;
        }
    };
    let optimal = first.optimal_delay_s;
    let best = motor
        .delays
        .seconds
        .iter()
        .copied()
        .min_by(|a, b| (a - optimal).abs().total_cmp(&(b - optimal).abs()));
    let at_ejection = vehicle
        .recovery
        .iter()
        .any(|d| d.deploy == Deploy::Ejection);
    let flight = match best {
        Some(delay) if at_ejection => fly_with(Some(delay)).unwrap_or(first),
        _ => first,
    };
    row.apogee_m = Some(flight.apogee_m);
    row.max_speed_mps = Some(flight.max_speed_mps);
    row.max_acceleration_mps2 = Some(flight.max_acceleration_mps2);
    row.rail_exit_speed_mps = flight.rail_exit_speed_mps;
    row.optimal_delay_s = Some(optimal);
    row.best_delay_s = best;
    row.delay_error_s = best.map(|d| d - optimal);
    let mut unsuitable = false;
    match flight.rail_exit_speed_mps {
        Some(speed) if speed < MIN_RAIL_EXIT_SPEED_MPS => row.reasons.push(format!(
            "rail exit {speed:.1} m/s below {MIN_RAIL_EXIT_SPEED_MPS} m/s"
        )),
        None => row.reasons.push("does not clear the rail".into()),
        _ => {}
    }
    if thrust_to_weight < MIN_THRUST_TO_WEIGHT {
        row.reasons.push(format!(
            "thrust-to-weight {thrust_to_weight:.1} below {MIN_THRUST_TO_WEIGHT}"
        ));
    }
    match (best, at_ejection) {
        (None, true) => {
            unsuitable = true;
            row.reasons.push(if motor.delays.plugged {
                "no usable delay: plugged, and a parachute opens at ejection".into()
            } else {
                "no usable delay: none listed".into()
            });
        }
        (Some(delay), true) if (delay - optimal).abs() > MAX_DELAY_ERROR_S => {
            row.reasons.push(format!(
                "best delay {delay} s opens {:.1} s {} apogee",
                (delay - optimal).abs(),
                if delay < optimal { "before" } else { "after" }
            ));
        }
        _ => {}
    }
    row.verdict = if unsuitable {
        "unsuitable"
    } else if row.reasons.is_empty() {
        "good"
    } else {
        "marginal"
    };
    row
}

fn number(value: Option<f64>, decimals: usize) -> String {
    value.map_or("-".into(), |v| format!("{v:.decimals$}"))
}

const HEADERS: [&str; 11] = [
    "motor",
    "class",
    "apogee (m)",
    "max speed (m/s)",
    "max accel (m/s²)",
    "rail exit (m/s)",
    "T/W",
    "optimum delay (s)",
    "best delay (s)",
    "verdict",
    "reasons",
];

fn cells(row: &Row) -> [String; 11] {
    [
        row.motor.clone(),
        row.class.clone(),
        number(row.apogee_m, 1),
        number(row.max_speed_mps, 1),
        number(row.max_acceleration_mps2, 1),
        number(row.rail_exit_speed_mps, 1),
        format!("{:.1}", row.thrust_to_weight),
        number(row.optimal_delay_s, 2),
        number(row.best_delay_s, 0),
        row.verdict.to_string(),
        row.reasons.join("; "),
    ]
}

fn text(rows: &[Row], title: &str, skipped: usize) -> String {
    let table: Vec<[String; 11]> = rows.iter().map(cells).collect();
    let mut widths: Vec<usize> = HEADERS.iter().map(|h| h.chars().count()).collect();
    for line in &table {
        for (width, cell) in widths.iter_mut().zip(line) {
            *width = (*width).max(cell.chars().count());
        }
    }
    let format_line = |line: &[String]| {
        let mut out = String::new();
        for (i, (cell, width)) in line.iter().zip(&widths).enumerate() {
            if i == 0 || i + 2 >= line.len() {
                out.push_str(&format!("{cell:<width$}  "));
            } else {
                out.push_str(&format!("{cell:>width$}  "));
            }
        }
        format!("{}\n", out.trim_end())
    };
    let header: Vec<String> = HEADERS.iter().map(|h| h.to_string()).collect();
    let mut out = format!("{title}\n{}", format_line(&header));
    for line in &table {
        out.push_str(&format_line(line));
    }
    out.push_str(&format!(
        "{} motors flown; {skipped} files skipped (they do not parse)\n",
        rows.len()
    ));
    out
}

fn csv(rows: &[Row]) -> Result<String> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    writer.write_record([
        "motor",
        "impulse_class",
        "apogee_m",
        "max_speed_mps",
        "max_acceleration_mps2",
        "rail_exit_speed_mps",
        "thrust_to_weight",
        "optimal_delay_s",
        "best_delay_s",
        "delay_error_s",
        "verdict",
        "reasons",
    ])?;
    let value = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    for row in rows {
        writer.write_record([
            row.motor.clone(),
            row.class.clone(),
            value(row.apogee_m),
            value(row.max_speed_mps),
            value(row.max_acceleration_mps2),
            value(row.rail_exit_speed_mps),
            row.thrust_to_weight.to_string(),
            value(row.optimal_delay_s),
            value(row.best_delay_s),
            value(row.delay_error_s),
            row.verdict.to_string(),
            row.reasons.join("; "),
        ])?;
    }
    Ok(String::from_utf8(writer.into_inner()?)?)
}

fn escape(text: &str) -> String {
    text.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn html(rows: &[Row], title: &str, skipped: usize) -> String {
    let mut out = format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>{0}</title>\n<style>body{{font-family:sans-serif}}table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:3px 6px}}td.n{{text-align:right}}tr.good{{background:#eef8ee}}tr.marginal{{background:#fff8e6}}tr.unsuitable{{background:#fbecec}}</style></head><body>\n<h1>{0}</h1>\n<table>\n<tr>",
        escape(title)
    );
    for header in HEADERS {
        out.push_str(&format!("<th>{}</th>", escape(header)));
    }
    out.push_str("</tr>\n");
    for row in rows {
        out.push_str(&format!("<tr class=\"{}\">", row.verdict));
        for (i, cell) in cells(row).iter().enumerate() {
            let class = if (2..9).contains(&i) {
                " class=\"n\""
            } else {
                ""
            };
            out.push_str(&format!("<td{class}>{}</td>", escape(cell)));
        }
        out.push_str("</tr>\n");
    }
    out.push_str(&format!(
        "</table>\n<p>{} motors flown; {skipped} files skipped (they do not parse).</p>\n</body></html>\n",
        rows.len()
    ));
    out
}

/// What `thrust guide` was asked.
pub struct GuideOptions<'a> {
    pub library: Option<&'a Path>,
    pub class: Option<&'a str>,
    pub format: GuideFormat,
    pub output: Option<&'a Path>,
    pub force: bool,
}

pub fn guide(rocket_file: &Path, options: &GuideOptions<'_>) -> Result<bool> {
    let classes = options.class.map(class_range).transpose()?;
    // The file's own motor only gives the mount: found among the bundled motors first (a
    // big library such as a whole corpus makes short names ambiguous), else in the library.
    let (bundled, library) = (
        Library { user_dir: None },
        Library {
            user_dir: options.library,
        },
    );
    let sim_options = |resolver| Overrides {
        motor: None,
        integrator: None,
        dt_s: None,
        rtol: None,
        resolver,
    };
    let prepared = prepare(rocket_file, &sim_options(&bundled))
        .or_else(|_| prepare(rocket_file, &sim_options(&library)))?;
    let (Some(spec_motor), Some(configured)) =
        (prepared.spec.single_motor(), prepared.first_motor())
    else {
        bail!(
            "{}: thrust guide flies one-motor rockets ([rocket] and [motor]); this file has stages, an engine or a cluster",
            rocket_file.display()
        );
    };
    let mount_mm = spec_motor
        .mount_diameter_mm
        .unwrap_or(configured.loaded.parsed.value.diameter_m * 1000.0);
    let kind = ModelKind::from_name(&spec_motor.thrust_model, spec_motor.degree)
        .map_err(|e| anyhow::anyhow!(e))?;
    let scan = scan_library(options.library);
    let candidates: Vec<&LoadedMotor> = scan
        .motors
        .iter()
        .filter(|m| (m.parsed.value.diameter_m * 1000.0 - mount_mm).abs() <= 0.5)
        .filter(|m| {
            spec_motor
                .mount_length_mm
                .is_none_or(|length| m.parsed.value.length_m * 1000.0 <= length + 0.5)
        })
        .filter(|m| {
            classes.is_none_or(|(low, high)| {
                let class = MotorStatistics::of(&m.parsed.value).impulse_class;
                class >= low && class <= high
            })
        })
        .collect();
    let bar = progress(candidates.len(), 50, "flying");
    let mut rows: Vec<Row> = candidates
        .par_iter()
        .map(|loaded| {
            let row = assess(&prepared, loaded, kind);
            if let Some(bar) = &bar {
                bar.inc(1);
            }
            row
        })
        .collect();
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    rows.sort_by(|a, b| {
        b.apogee_m
            .unwrap_or(f64::NEG_INFINITY)
            .total_cmp(&a.apogee_m.unwrap_or(f64::NEG_INFINITY))
            .then_with(|| a.motor.cmp(&b.motor))
    });
    let title = format!(
        "{}: {} motors of {mount_mm:.0} mm{}",
        prepared.spec.name.as_deref().unwrap_or("rocket"),
        rows.len(),
        spec_motor
            .mount_length_mm
            .map_or(String::new(), |l| format!(", up to {l:.0} mm long"))
    );
    let skipped = scan.skipped.len();
    if skipped > 0 {
        eprintln!("{skipped} files skipped (they do not parse)");
    }
    let report = match options.format {
        GuideFormat::Text => text(&rows, &title, skipped),
        GuideFormat::Json => format!(
            "{}\n",
            serde_json::to_string_pretty(&rows.iter().map(Row::to_json).collect::<Vec<_>>())?
        ),
        GuideFormat::Csv => csv(&rows)?,
        GuideFormat::Html => html(&rows, &title, skipped),
    };
    match options.output {
        Some(path) => {
            write_atomically(path, report.as_bytes(), options.force)?;
            eprintln!("{}: guide written", path.display());
        }
        None => emit(&report),
    }
    Ok(true)
}
