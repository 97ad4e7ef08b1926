//! The stable JSON object of one motor (`thrust info`, `compare`, `motors`, `convert --to json`).

use serde_json::{Value, json};
use thrust_interp::MotorStatistics;
use thrust_parser::{Diagnostic, Motor, Warning};

/// A motor's JSON object: metadata and statistics in SI units, units in every field name,
/// the normalised points, the warnings (`{code, severity, message, line, column}`), and where it
/// came from. `selected_delay` is a number
/// of seconds, `"plugged"` or null.
///
/// ```
/// let text = "A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n";
/// let motor = &thrust_parser::read_eng(text)?[0].value;
/// let stats = thrust_interp::MotorStatistics::of(motor);
/// let object = thrust_report::motor_json(motor, &stats, &[], "a8.eng", serde_json::Value::Null);
/// assert_eq!(object["diameter_mm"], 18.0);
/// assert_eq!(object["delays_s"], serde_json::json!([3.0, 5.0]));
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn motor_json(
    motor: &Motor,
    stats: &MotorStatistics,
    warnings: &[Warning],
    source: &str,
    selected_delay: Value,
) -> Value {
    json!({
        "designation": motor.designation,
        "common_name": motor.common_name,
        "manufacturer": motor.manufacturer,
        "source": source,
        "source_format": motor.source_format.extension(),
        "motor_type": motor.motor_type.as_str(),
        "diameter_mm": motor.diameter_m * 1000.0,
        "length_mm": motor.length_m * 1000.0,
        "delays_s": motor.delays.seconds,
        "plugged": motor.delays.plugged,
        "selected_delay_s": selected_delay,
        "propellant_mass_kg": motor.propellant_mass_kg,
        "total_mass_kg": motor.total_mass_kg,
        "burnout_mass_kg": motor.burnout_mass_kg(),
        "total_impulse_ns": stats.total_impulse_ns,
        "average_thrust_n": stats.average_thrust_n,
        "peak_thrust_n": stats.peak_thrust_n,
        "peak_time_s": stats.peak_time_s,
        "burn_time_s": stats.burn_time_s,
        "burn_start_s": stats.burn_start_s,
        "burn_stop_s": stats.burn_stop_s,
        "burn_end_s": motor.burn_end_s(),
        "impulse_class": stats.impulse_class.to_string(),
        "class_percent": stats.class_percent,
        "isp_s": stats.isp_s,
        "comments": motor.comments,
        "points": motor.points.iter().map(|p| [p.time_s, p.thrust_n]).collect::<Vec<_>>(),
        "warnings": warnings
            .iter()
            .map(|w| crate::diagnostic_json(&Diagnostic::from(w)))
            .collect::<Vec<_>>(),
    })
}
