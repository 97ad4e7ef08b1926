//! Rocket flight simulation.
//!
//! Brief overview: a [`Vehicle`] (airframe, [`Drag`], [`RecoveryDevice`]s) with a
//! [`Propulsion`] (a motor and its thrust model from `thrust-interp`) flies in an
//! [`Environment`] ([`Atmosphere`], [`Body`], [`GravityModel`], wind) off a [`Launch`] rail;
//! [`fly`] integrates it with a [`Method`] (Euler, RK4, Dormand–Prince 5(4)) and returns a
//! [`Flight`]: summary figures, [`Event`]s and, when asked, every step.
#![deny(missing_docs)]
#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod drag_table;
pub mod engine;
mod environment;
mod flight;
mod flight_log;
mod integrator;
mod planar;
mod sounding;
mod stage;
mod table;
mod vehicle;
mod vertical;

pub use drag_table::{DragTable, read_drag_table};
pub use environment::{Air, Atmosphere, Body, G0_MPS2, GravityModel, gravity_mps2};
pub use flight::{
    Environment, Event, EventKind, Flight, FlightModel, Launch, Sample, Settings, SimError,
    StageFlight, Stop, specific_energy_jpkg,
};
pub use flight_log::{Comparison, FlightLog, LogOptions, compare_flight, read_flight_log};
pub use integrator::{Method, StepStats};
pub use planar::{PlanarState, fly_planar, fly_planar_from};
pub use sounding::{Level, Sounding, read_sounding};
pub use stage::{Guidance, LiquidEngine, STANDARD_PRESSURE_PA, Stage, StagePropulsion};
pub use table::Table;
pub use vehicle::{Deploy, Drag, Propulsion, RecoveryDevice, Vehicle};
pub use vertical::{VerticalState, fly};

/// The canopy diameter that gives `descent_speed_mps` for `mass_kg` at air density
/// `density_kgpm3`: d = sqrt(8 m g / (π ρ C_D v²)), m.
///
/// ```
/// let d = thrust_sim::parachute_diameter_m(1.0, 5.0, 0.8, 1.225, 9.80665);
/// assert!((d - (8.0 * 9.80665 / (std::f64::consts::PI * 1.225 * 0.8 * 25.0)).sqrt()).abs() < 1e-12);
/// ```
pub fn parachute_diameter_m(
    mass_kg: f64,
    descent_speed_mps: f64,
    cd: f64,
    density_kgpm3: f64,
    gravity_mps2: f64,
) -> f64 {
    (8.0 * mass_kg * gravity_mps2
        / (std::f64::consts::PI * density_kgpm3 * cd * descent_speed_mps.powi(2)))
    .sqrt()
}

/// The descent speed under a canopy of `diameter_m`: v = sqrt(8 m g / (π ρ C_D d²)), m/s.
///
/// ```
/// let v = thrust_sim::descent_speed_mps(1.0, 0.9, 0.8, 1.225, 9.80665);
/// let d = thrust_sim::parachute_diameter_m(1.0, v, 0.8, 1.225, 9.80665);
/// assert!((d - 0.9).abs() < 1e-12);
/// ```
pub fn descent_speed_mps(
    mass_kg: f64,
    diameter_m: f64,
    cd: f64,
    density_kgpm3: f64,
    gravity_mps2: f64,
) -> f64 {
    (8.0 * mass_kg * gravity_mps2
        / (std::f64::consts::PI * density_kgpm3 * cd * diameter_m.powi(2)))
    .sqrt()
}
