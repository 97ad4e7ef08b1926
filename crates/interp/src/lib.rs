//! Thrust models, impulse-based propellant mass and motor statistics.
//!
//! Brief overview: a [`ThrustModel`] gives thrust and cumulative impulse at any time, with
//! three implementations: [`LinearThrust`] (straight lines through the points, what
//! OpenRocket and RocketPy use), [`SplineThrust`] (a monotone cubic spline through the
//! points, never negative) and [`PolynomialFit`] (a least-squares quartic with a linear
//! fallback where it dips); [`AnyThrust`] picks one by [`ModelKind`] and [`FitReport`] says
//! what each costs. [`propellant_mass_kg`] makes mass fall with the impulse the model has
//! delivered. [`MotorStatistics`] computes the thrustcurve.org / NFPA 1125 figures: total
//! impulse, 5 %-of-peak burn time, average thrust, peak, [`ImpulseClass`] and Isp.
//!
//! ```
//! use thrust_interp::{LinearThrust, MotorStatistics, ThrustModel};
//! let text = "T1 18 70 3 0.01 0.02 Test\n0 10\n1 10\n1 0\n";
//! let motor = &thrust_parser::read_eng(text)?[0].value;
//! let model = LinearThrust::new(motor);
//! assert_eq!(model.thrust_n(0.5), 10.0);
//! let stats = MotorStatistics::of(motor);
//! assert_eq!(stats.total_impulse_ns, 10.0);
//! assert_eq!(stats.impulse_class.to_string(), "C"); // upper bounds are inclusive
//! # Ok::<(), thrust_parser::Error>(())
//! ```
#![deny(missing_docs)]
#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod class;
mod edit;
mod linear;
mod model;
mod polyfit;
mod spline;
mod stats;

pub use class::{ImpulseClass, designation_class};
pub use edit::CurveEdit;
pub use linear::LinearThrust;
pub use model::{AnyThrust, FitReport, MassModel, MassSource, ModelKind, point_mass_difference_kg};
pub use polyfit::{DEGREES, FitError, PolynomialFit};
pub use spline::SplineThrust;
pub use stats::{MotorStatistics, designation_warning};

pub use thrust_parser::STANDARD_GRAVITY_MPS2;

/// Thrust as a function of time since ignition.
///
/// Thrust is zero before 0 and after [`ThrustModel::burn_end_s`]; `impulse_ns` is the
/// integral of the model's own thrust from 0, so it is consistent with `thrust_n`.
pub trait ThrustModel {
    /// Thrust at `time_s`, N.
    fn thrust_n(&self, time_s: f64) -> f64;
    /// Impulse delivered from ignition to `time_s`, N·s.
    fn impulse_ns(&self, time_s: f64) -> f64;
    /// Time of the last curve point, after which thrust is zero, s.
    fn burn_end_s(&self) -> f64;
    /// Impulse of the whole burn, N·s.
    fn total_impulse_ns(&self) -> f64 {
        self.impulse_ns(self.burn_end_s())
    }
    /// Thrust and impulse at `time_s` together (a model may find its place on the curve once
    /// for both), the same values as [`ThrustModel::thrust_n`] and
    /// [`ThrustModel::impulse_ns`].
    fn thrust_and_impulse(&self, time_s: f64) -> (f64, f64) {
        (self.thrust_n(time_s), self.impulse_ns(time_s))
    }
}

/// Propellant left at `time_s`, kg: m_p0 · (1 − I(t)/I_total), with I the model's own
/// impulse. This assumes a constant effective exhaust velocity (as OpenRocket does), so the
/// mass reaches exactly zero propellant at burn end whatever the model.
///
/// ```
/// use thrust_interp::{LinearThrust, propellant_mass_kg};
/// let text = "T1 18 70 3 0.01 0.02 Test\n0 10\n1 10\n1 0\n";
/// let motor = &thrust_parser::read_eng(text)?[0].value;
/// let model = LinearThrust::new(motor);
/// assert!((propellant_mass_kg(&model, 0.01, 0.25) - 0.0075).abs() < 1e-15);
/// assert_eq!(propellant_mass_kg(&model, 0.01, 2.0), 0.0);
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn propellant_mass_kg(
    model: &impl ThrustModel,
    initial_propellant_kg: f64,
    time_s: f64,
) -> f64 {
    propellant_left_kg(
        initial_propellant_kg,
        model.impulse_ns(time_s),
        model.total_impulse_ns(),
    )
}

/// [`propellant_mass_kg`] from the impulse delivered so far and the burn's, N·s.
///
/// ```
/// assert_eq!(thrust_interp::propellant_left_kg(0.01, 2.5, 10.0), 0.0075);
/// ```
pub fn propellant_left_kg(initial_propellant_kg: f64, impulse_ns: f64, total_ns: f64) -> f64 {
    if total_ns <= 0.0 {
        return initial_propellant_kg;
    }
    let fraction = (impulse_ns / total_ns).clamp(0.0, 1.0);
    initial_propellant_kg * (1.0 - fraction)
}
