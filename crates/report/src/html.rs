//! One self-contained HTML page for a flight (`thrust sim --html`): the summary, the
//! warnings, the events, the plots, the rocket's profile with its CG and CP, the stability
//! margins, the inputs as resolved and the log comparison, with inline SVG and CSS only.

use crate::{Align, FlightReport, ReportError, Table, fixed, html_escape};
use serde_json::Value;
use thrust_design::Scenario;

/// The page of `report`, flown from `scenario` (for the profile of a rocket described by
/// parts): nothing on it is fetched from anywhere.
pub fn flight_html(report: &FlightReport, scenario: &Scenario) -> Result<String, ReportError> {
    let flight = &report.flight;
    let mut body = String::new();
    let section = |body: &mut String, title: &str, content: &str| {
        body.push_str(&format!(
            "<h2>{}</h2>\n<div class=\"scroll\">{content}</div>\n",
            html_escape(title)
        ));
    };
    let m = |value: f64| format!("{} m ({} ft)", fixed(value, 1), fixed(value / 0.3048, 0));
    let mps = |value: f64| format!("{:.1} m/s ({:.0} ft/s)", value, value / 0.3048);
    let or_none = |value: Option<String>| value.unwrap_or_else(|| "none".into());

    let mut summary = Table::new(&["quantity", "value"]).aligned(&[Align::Left, Align::Right]);
    let mut row = |what: &str, value: String| summary.push(vec![what.into(), value]);
    row(
        "apogee",
        format!("{} at {:.2} s", m(flight.apogee_m), flight.apogee_time_s),
    );
    row("max speed", mps(flight.max_speed_mps));
    row(
        "max Mach",
        or_none(flight.max_mach.map(|mach| format!("{mach:.3}"))),
    );
    row(
        "max acceleration",
        format!(
            "{:.1} m/s² ({:.1} g)",
            flight.max_acceleration_mps2,
            flight.max_acceleration_mps2 / thrust_sim::G0_MPS2
        ),
    );
    row(
        "max q",
        format!(
            "{:.0} Pa ({:.2} psi) at {:.2} s",
            flight.max_q_pa,
            flight.max_q_pa / crate::flight::PASCALS_PER_PSI,
            flight.max_q_time_s
        ),
    );
    row(
        "rail exit speed",
        or_none(flight.rail_exit_speed_mps.map(mps)),
    );
    row("burnout", format!("{:.3} s", flight.burnout_time_s));
    row(
        "ejection delay",
        match report.delay_s {
            Some(delay) => format!(
                "{delay} s, {:+.2} s from the optimum {:.2} s",
                delay - flight.optimal_delay_s,
                flight.optimal_delay_s
            ),
            None => format!("none (optimum {:.2} s)", flight.optimal_delay_s),
        },
    );
    if let Some(t) = flight.landing_time_s {
        row(
            "landing",
            format!(
                "at {t:.1} s, {}",
                or_none(flight.landing_speed_mps.map(mps))
            ),
        );
        row(
            "drift",
            format!(
                "{} ({} m downrange, {} m crossrange)",
                m(flight.landing_distance_m),
                fixed(flight.downrange_m, 1),
                fixed(flight.crossrange_m, 1)
            ),
        );
    }
    section(&mut body, "Summary", &summary.html());

    let mut warnings = Table::new(&["severity", "code", "message"]);
    for w in &report.warnings {
        let severity = w.severity.to_string();
        warnings.push_with_class(
            vec![severity.clone(), w.code.to_string(), w.message.clone()],
            severity,
        );
    }
    let warnings_html = if report.warnings.is_empty() {
        "<p>None: nothing to warn about.</p>".to_string()
    } else {
        warnings.html()
    };
    section(&mut body, "Warnings", &warnings_html);

    let mut events = Table::new(&["event", "of", "time (s)", "altitude (m)", "speed (m/s)"])
        .aligned(&[
            Align::Left,
            Align::Left,
            Align::Right,
            Align::Right,
            Align::Right,
        ]);
    for e in &flight.events {
        events.push(vec![
            e.kind.name().replace('_', " "),
            e.device.clone().unwrap_or_default(),
            format!("{:.3}", e.time_s),
            fixed(e.altitude_m, 1),
            format!("{:.1}", e.speed_mps),
        ]);
    }
    section(&mut body, "Events", &events.html());

    if !flight.samples.is_empty() {
        section(&mut body, "Flight", &report.plot()?);
    }
    if let (Some(Some(airframe)), Some(figures)) = (
        scenario.spec.stacks.first(),
        thrust_design::aero_figures(scenario, thrust_design::DEFAULT_AERO_MACH),
    ) {
        section(
            &mut body,
            "The rocket, with its CG and CP",
            &crate::profile_svg(airframe, &figures),
        );
    }
    if let Some(s) = &report.stability {
        let cal = |value: Option<f64>| or_none(value.map(|v| format!("{v:.2} cal")));
        let mut stability = Table::new(&["when", "margin"]).aligned(&[Align::Left, Align::Right]);
        stability.push(vec![
            "on the pad".into(),
            format!("{:.2} cal", s.liftoff_cal),
        ]);
        stability.push(vec!["leaving the rail".into(), cal(s.rail_exit_cal)]);
        stability.push(vec!["at the highest speed".into(), cal(s.max_speed_cal)]);
        stability.push(vec!["at burnout".into(), cal(s.burnout_cal)]);
        stability.push(vec![
            "lowest, rail exit to apogee".into(),
            match (s.minimum_cal, s.minimum_time_s) {
                (Some(margin), Some(t)) => format!("{margin:.2} cal at {t:.2} s"),
                _ => "none".into(),
            },
        ]);
        section(&mut body, "Stability margins", &stability.html());
    }
    if let Some(c) = &report.comparison {
        let figures = &c.comparison;
        let mut table = Table::new(&["quantity", "simulated", "logged", "difference"]).aligned(&[
            Align::Left,
            Align::Right,
            Align::Right,
            Align::Right,
        ]);
        table.push(vec![
            "apogee (m)".into(),
            format!("{:.1}", figures.simulated_apogee_m),
            format!("{:.1}", figures.measured_apogee_m),
            format!(
                "{:+.1} ({:+.2} %)",
                figures.apogee_difference_m, figures.apogee_difference_percent
            ),
        ]);
        table.push(vec![
            "apogee time (s)".into(),
            format!("{:.2}", figures.simulated_apogee_time_s),
            format!("{:.2}", figures.measured_apogee_time_s),
            format!("{:+.2}", figures.apogee_time_difference_s),
        ]);
        if let Some(logged) = figures.measured_max_speed_mps {
            table.push(vec![
                "max speed (m/s)".into(),
                format!("{:.1}", figures.simulated_max_speed_mps),
                format!("{logged:.1}"),
                format!("{:+.1}", figures.simulated_max_speed_mps - logged),
            ]);
        }
        let mut content = table.html();
        content.push_str(&format!(
            "<p>Ascent RMS {:.2} m over {} points; the log ({}) shifted {:+.3} s ({}).</p>\n",
            figures.ascent_rms_m,
            figures.compared_points,
            html_escape(&c.log),
            figures.offset_s,
            html_escape(&figures.alignment)
        ));
        if let Some(plot) = report.comparison_plot() {
            content.push_str(&plot?);
        }
        section(&mut body, "Against the flight log", &content);
    }
    let inputs =
        serde_json::to_value(&report.inputs).map_err(|e| ReportError::Plot(e.to_string()))?;
    let mut resolved = Table::new(&["input", "value"]);
    flatten("", &inputs, &mut resolved);
    section(&mut body, "Inputs as resolved", &resolved.html());
    Ok(crate::html_page(&report.label, &body))
}

/// One row per leaf of `value`, named by its dotted path.
fn flatten(path: &str, value: &Value, table: &mut Table) {
    let join = |key: &str| {
        if path.is_empty() {
            key.to_string()
        } else {
            format!("{path}.{key}")
        }
    };
    match value {
        Value::Object(map) => {
            for (key, inner) in map {
                flatten(&join(key), inner, table);
            }
        }
        Value::Array(items) if items.iter().any(|i| i.is_object()) => {
            for (index, inner) in items.iter().enumerate() {
                flatten(&join(&index.to_string()), inner, table);
            }
        }
        Value::Null => table.push(vec![path.into(), "none".into()]),
        Value::String(text) => table.push(vec![path.into(), text.clone()]),
        other => table.push(vec![path.into(), other.to_string()]),
    }
}
