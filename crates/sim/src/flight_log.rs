//! Flight logs (altimeter or GPS exports) read by column name, aligned at lift-off and held
//! against a simulated flight.

use crate::flight::Flight;
use crate::table::{DataError, Table};

const FOOT_M: f64 = 0.3048;
/// The rise above the pad's reading that marks lift-off in a log, m.
const RISE_M: f64 = 3.0;
/// How long the log must stay above that rise, s.
const SUSTAINED_S: f64 = 0.5;

/// How to read a log: columns and units when the names do not say.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LogOptions {
    /// The time column's name (else found by name).
    pub time_column: Option<String>,
    /// The altitude column's name (else found by name).
    pub altitude_column: Option<String>,
    /// Altitudes in feet (`Some(true)`), metres (`Some(false)`), or by the column's name.
    pub feet: Option<bool>,
    /// The log's altitudes are above sea level; the site's altitude, m, is taken off.
    pub site_asl_m: Option<f64>,
    /// The flight's site altitude, m: a log whose first altitude sits near it (or whose
    /// column says `asl`/`msl`) is read as above sea level, with a note.
    pub site_altitude_m: Option<f64>,
}

/// A logged sample further than this from the median of it and its two neighbours is a
/// glitch (altitude, m; speed, m/s): a real climb or fall of one sample never is, since the
/// median of a monotonic triple is its middle value.
pub const GLITCH_ALTITUDE_M: f64 = 50.0;
/// The same for a speed column, m/s.
pub const GLITCH_SPEED_MPS: f64 = 50.0;

/// Replaces each one-sample spike (further than `threshold` from the median of it and its
/// neighbours) by that median; returns how many.
fn remove_glitches(values: &mut [f64], threshold: f64) -> usize {
    let mut count = 0;
    for i in 1..values.len().saturating_sub(1) {
        let (a, b, c) = (values[i - 1], values[i], values[i + 1]);
        if !(a.is_finite() && b.is_finite() && c.is_finite()) {
            continue;
        }
        let median = a.max(c).min(b).max(a.min(c));
        if (b - median).abs() > threshold {
            values[i] = median;
            count += 1;
        }
    }
    count
}

/// A log: times, altitudes above the pad and, when it has them, speeds.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightLog {
    /// Seconds, as logged.
    pub times_s: Vec<f64>,
    /// Metres above the pad.
    pub altitudes_m: Vec<f64>,
    /// Speed or vertical velocity, m/s, when logged.
    pub speeds_mps: Option<Vec<f64>>,
    /// The columns used (names as in the file, lower-cased).
    pub time_column: String,
    /// The altitude column.
    pub altitude_column: String,
    /// `m` or `ft`, as read.
    pub altitude_unit: &'static str,
    /// What reading it did beyond the columns' names: above sea level, a column skipped,
    /// glitches removed (`log_*` codes).
    pub notes: Vec<thrust_parser::Diagnostic>,
}

/// The best-scoring column, by `score` of its name (above 0 only).
fn pick(header: &[String], score: impl Fn(&str) -> i32) -> Option<usize> {
    header
        .iter()
        .enumerate()
        .map(|(i, name)| (score(name), i))
        .filter(|(s, _)| *s > 0)
        .max_by_key(|(s, i)| (*s, -(*i as i64)))
        .map(|(_, i)| i)
}

fn named(header: &[String], wanted: &str) -> Result<usize, DataError> {
    let wanted = wanted.trim().to_lowercase();
    header
        .iter()
        .position(|h| *h == wanted)
        .or_else(|| header.iter().position(|h| h.contains(&wanted)))
        .ok_or_else(|| {
            DataError::from(format!(
                "no column named \"{wanted}\" (columns: {})",
                header.join(", ")
            ))
        })
}

fn time_score(name: &str) -> i32 {
    let mut score = 0;
    if name.contains("time") || name == "t" || name == "ts" || name == "t_s" {
        score += 2;
    }
    if name.contains("(s)") || name.ends_with("_s") || name == "ts" {
        score += 2;
    }
    if name.contains("accel") || name.contains("not s") || name.contains("(ms)") {
        score -= 10;
    }
    score
}

fn altitude_score(name: &str) -> i32 {
    let mut score = 0;
    if name.contains("altitude") {
        score += 3;
    } else if name.contains("alt")
        || name.contains("height")
        || name == "z"
        || name.starts_with("z ")
        || name.starts_with("z(")
    {
        score += 2;
    }
    if name.contains("baro") || name.contains("agl") {
        score += 1;
    }
    if name.contains("time") || name.contains("rate") || name.contains("velocity") {
        score -= 10;
    }
    score
}

fn speed_score(name: &str) -> i32 {
    let mut score = 0;
    if name.contains("vertical_velocity") || name.contains("vertical velocity") {
        score += 4;
    } else if name.contains("velocity") || name.contains("speed") {
        score += 3;
    } else if name == "v" || name.starts_with("v ") || name.starts_with("v(") {
        score += 2;
    }
    if name.contains("horizontal") || name.contains("wind") || name.contains("sound") {
        score -= 10;
    }
    score
}

/// Reads a log. Columns are found by name (time: `time (s)`, `t_s`, `ts`...; altitude:
/// `altitude`, `alt`, `height`, `z`; speed: `velocity`, `speed`, `v`), or named in
/// `options`; altitudes in feet when the column's name says `ft` or `feet` (or
/// `options.feet`).
///
/// ```
/// let log = thrust_sim::read_flight_log("Time (s),Altitude (Ft-AGL)\n0,0\n1,100\n2,150\n", &Default::default())?;
/// assert_eq!(log.altitude_unit, "ft");
/// assert!((log.altitudes_m[1] - 30.48).abs() < 1e-12);
/// # Ok::<(), thrust_sim::DataError>(())
/// ```
pub fn read_flight_log(text: &str, options: &LogOptions) -> Result<FlightLog, DataError> {
    let table = Table::parse(text)?;
    if table.header.is_empty() {
        return Err("a log needs a header naming its columns (time, altitude)".into());
    }
    let header = &table.header;
    let time = match &options.time_column {
        Some(name) => named(header, name)?,
        None => pick(header, time_score).ok_or("no time column found (name it with --log-time)")?,
    };
    let altitude = match &options.altitude_column {
        Some(name) => named(header, name)?,
        None => pick(header, altitude_score)
            .ok_or("no altitude column found (name it with --log-altitude)")?,
    };
    let mut speed = pick(header, speed_score).filter(|&s| s != altitude && s != time);
    let altitude_name = header[altitude].as_str();
    let feet = options
        .feet
        .unwrap_or(altitude_name.contains("ft") || altitude_name.contains("feet"));
    let speed_in_feet = speed.is_some_and(|s| header[s].contains("ft"));
    let scale = if feet { FOOT_M } else { 1.0 };
    let mut notes = Vec::new();
    let note = |code: &'static str, message: String| {
        thrust_parser::Diagnostic::new(code, thrust_parser::Severity::Note, message)
    };
    // A speed column that is mostly empty says nothing about the flight.
    if let Some(s) = speed {
        let filled = table
            .rows
            .iter()
            .filter(|(_, row)| row.get(s).is_some_and(|v| v.is_finite()))
            .count();
        if 2 * filled < table.rows.len() {
            notes.push(note(
                "log_column_skipped",
                format!(
                    "log column \"{}\": {filled} of {} rows hold a number; not used",
                    header[s],
                    table.rows.len()
                ),
            ));
            speed = None;
        }
    }
    let first_altitude_m = table
        .rows
        .iter()
        .filter_map(|(_, row)| row.get(altitude).copied())
        .find(|h| h.is_finite())
        .map(|h| h * scale);
    let named_asl = ["asl", "msl", "sea"]
        .iter()
        .any(|t| altitude_name.contains(t));
    let site = match (
        options.site_asl_m,
        options.site_altitude_m,
        first_altitude_m,
    ) {
        (Some(site), _, _) => site,
        (None, Some(site), Some(first))
            if site.abs() > 50.0
                && (named_asl || (first - site).abs() < (0.02 * site.abs()).max(30.0)) =>
        {
            notes.push(note(
                "log_altitude_asl",
                format!(
                    "log column \"{altitude_name}\" starts at {first:.1} m, at the site's {site} m{}: read as above sea level, the site taken off (--log-asl M says so outright)",
                    if named_asl { " and its name says so" } else { "" }
                ),
            ));
            site
        }
        _ => 0.0,
    };
    let (mut times_s, mut altitudes_m, mut speeds) = (Vec::new(), Vec::new(), Vec::new());
    for (_, row) in &table.rows {
        let (t, h) = (
            row.get(time).copied().unwrap_or(f64::NAN),
            row.get(altitude).copied().unwrap_or(f64::NAN),
        );
        if !t.is_finite() || !h.is_finite() {
            continue;
        }
        if times_s.last().is_some_and(|&last| t <= last) {
            continue;
        }
        times_s.push(t);
        altitudes_m.push(h * scale - site);
        let v = speed.and_then(|s| row.get(s).copied()).unwrap_or(f64::NAN);
        speeds.push(if speed_in_feet { v * FOOT_M } else { v });
    }
    if times_s.len() < 3 {
        return Err("fewer than three rows with a time and an altitude".into());
    }
    let glitches = remove_glitches(&mut altitudes_m, GLITCH_ALTITUDE_M)
        + if speed.is_some() {
            remove_glitches(&mut speeds, GLITCH_SPEED_MPS)
        } else {
            0
        };
    if glitches > 0 {
        notes.push(note(
            "log_glitches_removed",
            format!(
                "{glitches} one-sample spikes (more than {GLITCH_ALTITUDE_M} m or {GLITCH_SPEED_MPS} m/s from the median of the sample and its neighbours) replaced by that median"
            ),
        ));
    }
    Ok(FlightLog {
        times_s,
        altitudes_m,
        speeds_mps: speed.map(|_| speeds),
        time_column: header[time].clone(),
        altitude_column: header[altitude].clone(),
        altitude_unit: if feet { "ft" } else { "m" },
        notes,
    })
}

/// A simulated flight held against a log.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
pub struct Comparison {
    /// Highest logged altitude above the pad, m.
    pub measured_apogee_m: f64,
    /// The simulation's apogee, m.
    pub simulated_apogee_m: f64,
    /// Simulated less measured, m.
    pub apogee_difference_m: f64,
    /// The same, % of the measured apogee.
    pub apogee_difference_percent: f64,
    /// When the log peaks, on the simulation's clock, s.
    pub measured_apogee_time_s: f64,
    /// When the simulation peaks, s.
    pub simulated_apogee_time_s: f64,
    /// Simulated less measured, s.
    pub apogee_time_difference_s: f64,
    /// The log's highest speed before apogee, m/s, when it has speeds.
    pub measured_max_speed_mps: Option<f64>,
    /// The simulation's, m/s.
    pub simulated_max_speed_mps: f64,
    /// Root-mean-square of simulated less logged altitude from lift-off to the measured
    /// apogee, m.
    pub ascent_rms_m: f64,
    /// Log rows in that RMS.
    pub compared_points: usize,
    /// Added to the log's times to put them on the simulation's clock, s.
    pub offset_s: f64,
    /// How the offset was found.
    pub alignment: String,
}

/// When `heights` (over `times`) first rises `RISE_M` above its first reading and stays
/// there for `SUSTAINED_S`: linear between the rows around the crossing.
fn rise_time(times: &[f64], heights: &[f64]) -> Option<f64> {
    let base = *heights.first()?;
    let level = base + RISE_M;
    (1..times.len()).find_map(|i| {
        if heights[i] < level || heights[i - 1] >= level {
            return None;
        }
        let stays = times[i..]
            .iter()
            .zip(&heights[i..])
            .take_while(|(t, _)| **t <= times[i] + SUSTAINED_S)
            .all(|(_, h)| *h >= level);
        if !stays {
            return None;
        }
        let f = (level - heights[i - 1]) / (heights[i] - heights[i - 1]);
        Some(times[i - 1] + f * (times[i] - times[i - 1]))
    })
}

/// Holds a recorded flight (flown with `record`) against `log`: aligned at lift-off by the
/// time each first rises 3 m (sustained for 0.5 s in the log), or by `offset_s`.
///
/// ```
/// # use thrust_sim::*;
/// let log = FlightLog { times_s: vec![0.0, 1.0, 2.0], altitudes_m: vec![0.0, 5.0, 4.0], speeds_mps: None,
///     time_column: "t".into(), altitude_column: "h".into(), altitude_unit: "m", notes: Vec::new() };
/// assert!(compare_flight(&Flight::default(), &log, None).is_err());
/// ```
pub fn compare_flight(
    flight: &Flight,
    log: &FlightLog,
    offset_s: Option<f64>,
) -> Result<Comparison, DataError> {
    if flight.samples.len() < 2 {
        return Err("the flight was not recorded".into());
    }
    let rows = log.times_s.len();
    if rows == 0
        || log.altitudes_m.len() != rows
        || log.speeds_mps.as_ref().is_some_and(|s| s.len() != rows)
    {
        return Err("the log's columns are empty or of different lengths".into());
    }
    let (offset_s, alignment) = match offset_s {
        Some(offset) => (offset, "given (--log-offset)".to_string()),
        None => {
            let sim_times: Vec<f64> = flight.samples.iter().map(|s| s.t_s).collect();
            let sim_heights: Vec<f64> = flight.samples.iter().map(|s| s.altitude_m).collect();
            let sim_rise = rise_time(&sim_times, &sim_heights)
                .ok_or("the simulated flight never rises 3 m")?;
            let log_rise = rise_time(&log.times_s, &log.altitudes_m).ok_or(
                "the log never rises 3 m above its first reading for 0.5 s; give --log-offset",
            )?;
            (
                sim_rise - log_rise,
                format!("both rise {RISE_M} m above the pad (log sustained {SUSTAINED_S} s)"),
            )
        }
    };
    let (peak, measured_apogee_m) =
        log.altitudes_m
            .iter()
            .copied()
            .enumerate()
            .fold((0, f64::NEG_INFINITY), |best, (i, h)| {
                if h > best.1 { (i, h) } else { best }
            });
    let measured_apogee_time_s = log.times_s.get(peak).copied().unwrap_or(f64::NAN) + offset_s;
    let measured_max_speed_mps = log.speeds_mps.as_ref().map(|speeds| {
        speeds
            .iter()
            .take(peak + 1)
            .copied()
            .filter(|v| v.is_finite())
            .map(f64::abs)
            .fold(0.0, f64::max)
    });
    let mut squares = 0.0;
    let mut compared_points = 0usize;
    for (t, h) in log.times_s.iter().zip(&log.altitudes_m) {
        let t = t + offset_s;
        if t < flight.liftoff_time_s || t > measured_apogee_time_s {
            continue;
        }
        if let Some(sample) = flight.sample_at(t) {
            squares += (sample.altitude_m - h).powi(2);
            compared_points += 1;
        }
    }
    let ascent_rms_m = if compared_points > 0 {
        (squares / compared_points as f64).sqrt()
    } else {
        f64::NAN
    };
    let difference = flight.apogee_m - measured_apogee_m;
    Ok(Comparison {
        measured_apogee_m,
        simulated_apogee_m: flight.apogee_m,
        apogee_difference_m: difference,
        apogee_difference_percent: 100.0 * difference / measured_apogee_m,
        measured_apogee_time_s,
        simulated_apogee_time_s: flight.apogee_time_s,
        apogee_time_difference_s: flight.apogee_time_s - measured_apogee_time_s,
        measured_max_speed_mps,
        simulated_max_speed_mps: flight.max_speed_mps,
        ascent_rms_m,
        compared_points,
        offset_s,
        alignment,
    })
}

/// The log's apogee against the flight's beyond which it is called implausible (either way).
pub const IMPLAUSIBLE_APOGEE_RATIO: f64 = 2.0;

/// A logged speed this many times the fastest climb of the logged altitude is implausible.
pub const IMPLAUSIBLE_SPEED_RATIO: f64 = 3.0;

/// Warnings (`implausible_input`) about a log that its comparison with the flight makes
/// implausible: an apogee 3.28 times the flight's or its inverse (feet read as metres, or the
/// reverse), an apogee more than twice or under half the flight's, a speed column peaking at
/// more than three times the fastest climb of the log's own altitude (a unit or a column
/// mistaken).
///
/// ```
/// use thrust_sim::{Comparison, FlightLog, log_plausibility};
/// let log = FlightLog {
///     times_s: vec![0.0, 1.0, 2.0, 3.0], altitudes_m: vec![0.0, 50.0, 90.0, 100.0],
///     speeds_mps: None, time_column: "t".into(), altitude_column: "alt".into(),
///     altitude_unit: "m", notes: vec![],
/// };
/// let mut c = Comparison { measured_apogee_m: 328.1, simulated_apogee_m: 100.0, ..Comparison::default() };
/// assert!(log_plausibility(&c, &log)[0].message.contains("feet"));
/// c.measured_apogee_m = 104.0;
/// assert!(log_plausibility(&c, &log).is_empty());
/// ```
pub fn log_plausibility(
    comparison: &Comparison,
    log: &FlightLog,
) -> Vec<thrust_parser::Diagnostic> {
    let warn = |message: String| {
        thrust_parser::Diagnostic::new(
            "implausible_input",
            thrust_parser::Severity::Warning,
            message,
        )
    };
    let mut found = Vec::new();
    let (logged, flown) = (comparison.measured_apogee_m, comparison.simulated_apogee_m);
    let column = &log.altitude_column;
    if logged > 0.0 && flown > 0.0 {
        let ratio = logged / flown;
        let near = |target: f64| (ratio / target - 1.0).abs() < 0.05;
        if near(1.0 / FOOT_M) {
            found.push(warn(format!(
                "the log's apogee {logged:.1} m is {ratio:.2} times the flight's {flown:.1} m: its column \"{column}\" looks like feet read as metres (give --log-units ft)"
            )));
        } else if near(FOOT_M) {
            found.push(warn(format!(
                "the log's apogee {logged:.1} m is {ratio:.2} times the flight's {flown:.1} m: its column \"{column}\" looks like metres read as feet (give --log-units m)"
            )));
        } else if !(1.0 / IMPLAUSIBLE_APOGEE_RATIO..=IMPLAUSIBLE_APOGEE_RATIO).contains(&ratio) {
            found.push(warn(format!(
                "the log's apogee {logged:.1} m is {ratio:.2} times the flight's {flown:.1} m: check the log's column \"{column}\" and its units, and the rocket's motor and masses"
            )));
        }
    }
    if let Some(speed) = comparison.measured_max_speed_mps.filter(|s| *s > 0.0) {
        // The fastest climb over 0.2 s or more, so that one sample's noise does not count.
        let mut climb = 0.0f64;
        for (i, (&t, &h)) in log.times_s.iter().zip(&log.altitudes_m).enumerate() {
            let later = (log.times_s[i..].iter().zip(&log.altitudes_m[i..]))
                .find(|(later_t, _)| **later_t - t >= 0.2);
            if let Some((later_t, later_h)) = later {
                climb = climb.max((later_h - h) / (later_t - t));
            }
        }
        if climb > 0.0 && speed > IMPLAUSIBLE_SPEED_RATIO * climb {
            found.push(warn(format!(
                "the log's speed peaks at {speed:.1} m/s, but its altitude climbs at most {climb:.1} m/s: check the speed column's units"
            )));
        }
    }
    found
}
