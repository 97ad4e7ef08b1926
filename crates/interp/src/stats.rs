//! Motor statistics by the thrustcurve.org / NFPA 1125 conventions.

use crate::class::{ImpulseClass, designation_class};
use crate::linear::LinearThrust;
use crate::{STANDARD_GRAVITY_MPS2, ThrustModel};
use thrust_parser::{Motor, Warning, WarningKind};

/// The standard figures of a motor, from its linear curve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorStatistics {
    /// Area under the whole curve (trapezoids), N·s.
    pub total_impulse_ns: f64,
    /// Highest thrust, N.
    pub peak_thrust_n: f64,
    /// When the highest thrust is first reached, s.
    pub peak_time_s: f64,
    /// Where thrust first reaches 5 % of peak, s.
    pub burn_start_s: f64,
    /// Where thrust last falls below 5 % of peak, s.
    pub burn_stop_s: f64,
    /// `burn_stop_s − burn_start_s`, s.
    pub burn_time_s: f64,
    /// Impulse inside the 5 % window divided by its length, N.
    pub average_thrust_n: f64,
    /// Impulse class of the total impulse.
    pub impulse_class: ImpulseClass,
    /// How far into its class the total impulse lies, percent.
    pub class_percent: f64,
    /// Specific impulse I_total / (m_p · g0), s; `None` without propellant mass.
    pub isp_s: Option<f64>,
}

/// Fraction of peak thrust that bounds the burn (NFPA 1125, thrustcurve.org).
const BURN_THRESHOLD: f64 = 0.05;

fn crossing(t0: f64, f0: f64, t1: f64, f1: f64, level: f64) -> f64 {
    if f1 == f0 {
        t1
    } else {
        t0 + (level - f0) / (f1 - f0) * (t1 - t0)
    }
}

impl MotorStatistics {
    /// Statistics of `motor`'s linear curve.
    ///
    /// ```
    /// // A triangle: 0 → 10 N at 1 s → 0 at 2 s. Impulse 10 N·s, 5 % crossings at 0.05 s and
    /// // 1.95 s, window impulse 10 − 2·(½·0.05·0.5) N·s.
    /// let text = "T1 18 70 3 0.008 0.02 Test\n1 10\n2 0\n";
    /// let motor = &thrust_parser::read_eng(text)?[0].value;
    /// let s = thrust_interp::MotorStatistics::of(motor);
    /// assert!((s.burn_time_s - 1.9).abs() < 1e-12);
    /// assert!((s.average_thrust_n - (10.0 - 0.025) / 1.9).abs() < 1e-12);
    /// assert!((s.isp_s.unwrap() - 10.0 / (0.008 * 9.80665)).abs() < 1e-9);
    /// # Ok::<(), thrust_parser::Error>(())
    /// ```
    pub fn of(motor: &Motor) -> MotorStatistics {
        let model = LinearThrust::new(motor);
        let times = model.times_s();
        let thrusts = model.thrusts_n();
        let total_impulse_ns = model.total_impulse_ns();
        let (mut peak_index, mut peak_thrust_n) = (0, 0.0);
        for (i, &f) in thrusts.iter().enumerate() {
            if f > peak_thrust_n {
                (peak_index, peak_thrust_n) = (i, f);
            }
        }
        let level = BURN_THRESHOLD * peak_thrust_n;
        let first = thrusts.iter().position(|&f| f >= level).unwrap_or(0);
        let last = thrusts.iter().rposition(|&f| f >= level).unwrap_or(0);
        let burn_start_s = match first {
            0 => times.first().copied().unwrap_or(0.0),
            i => crossing(times[i - 1], thrusts[i - 1], times[i], thrusts[i], level),
        };
        let burn_stop_s = match (times.get(last + 1), thrusts.get(last + 1)) {
            (Some(&t1), Some(&f1)) => crossing(times[last], thrusts[last], t1, f1, level),
            _ => times.get(last).copied().unwrap_or(0.0),
        };
        let burn_time_s = burn_stop_s - burn_start_s;
        let window_ns = model.impulse_ns(burn_stop_s) - model.impulse_ns(burn_start_s);
        let average_thrust_n = if burn_time_s > 0.0 {
            window_ns / burn_time_s
        } else {
            0.0
        };
        let impulse_class = ImpulseClass::of_impulse(total_impulse_ns);
        let isp_s = (motor.propellant_mass_kg > 0.0)
            .then(|| total_impulse_ns / (motor.propellant_mass_kg * STANDARD_GRAVITY_MPS2));
        MotorStatistics {
            total_impulse_ns,
            peak_thrust_n,
            peak_time_s: times.get(peak_index).copied().unwrap_or(0.0),
            burn_start_s,
            burn_stop_s,
            burn_time_s,
            average_thrust_n,
            impulse_class,
            class_percent: impulse_class.percent_into(total_impulse_ns),
            isp_s,
        }
    }
}

/// Tolerance outside a class's range before a designation is called wrong (5 %).
const DESIGNATION_TOLERANCE: f64 = 0.05;

/// A warning when the designation's class letter differs from the computed class and the
/// impulse lies more than 5 % outside the letter's range.
///
/// ```
/// use thrust_interp::{MotorStatistics, designation_warning};
/// let text = "G80 29 124 7 0.06 0.12 Test\n0.1 30\n1 30\n1.01 0\n"; // ≈ 29.8 N·s: an E
/// let motor = &thrust_parser::read_eng(text)?[0].value;
/// let warning = designation_warning(motor, &MotorStatistics::of(motor));
/// assert!(warning.unwrap().message.contains("class E"));
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn designation_warning(motor: &Motor, stats: &MotorStatistics) -> Option<Warning> {
    let claimed = designation_class(&motor.designation)?;
    let impulse = stats.total_impulse_ns;
    let outside = impulse < claimed.lower_ns() * (1.0 - DESIGNATION_TOLERANCE)
        || impulse > claimed.upper_ns() * (1.0 + DESIGNATION_TOLERANCE);
    (claimed != stats.impulse_class && outside).then(|| {
        Warning::new(
            WarningKind::DesignationMismatch,
            None,
            format!(
                "designation {} says class {claimed} ({:.2}–{:.2} N·s) but the curve gives \
                 {impulse:.2} N·s, class {}",
                motor.designation,
                claimed.lower_ns(),
                claimed.upper_ns(),
                stats.impulse_class
            ),
        )
    })
}
