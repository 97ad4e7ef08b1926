//! Rocket flight simulation.
//!
//! Brief overview: a [`Vehicle`] (airframe, [`Drag`], [`RecoveryDevice`]s) with a
//! [`Propulsion`] (a motor and its thrust model from `thrust-interp`), or a stack of
//! [`Stage`]s, flies in an [`Environment`] ([`Atmosphere`], [`Body`], [`GravityModel`], wind)
//! off a [`Launch`] rail; [`fly`] (1-DOF, vertical) or [`fly_planar`] (3-DOF, in the vertical
//! plane) integrates it with a [`Method`] (Euler, RK4, Dormand–Prince 5(4)) and returns a
//! [`Flight`]: summary figures, [`Event`]s and, when asked, every step.
//!
//! Both run on one flight engine ([`engine`]): a model supplies its named `Copy` state, its
//! derivative and what happens at its breakpoints through [`engine::Dynamics`]; lift-off,
//! step control, event location, maxima, recovery, drift, recording and the [`Flight`] are
//! the engine's. A model is one more implementation of the trait, never a copy of the loop.
#![deny(missing_docs)]
#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod descent;
mod drag_table;
pub mod engine;
mod environment;
mod flight;
mod flight_log;
mod impulse_frame;
mod integrator;
mod pad;
mod planar;
mod sixdof;
mod sounding;
mod stage;
mod table;
mod vector;
mod vehicle;
mod vertical;

pub use drag_table::{DragColumns, DragTable, read_drag_table, read_drag_table_with};
pub use environment::{
    Air, Atmosphere, Body, FREE_AIR_GRADIENT_PER_S2, G0_MPS2, GravityModel, gravity_mps2,
    normal_gravity_mps2,
};
pub use flight::{
    Attitude, Environment, Event, EventKind, Flight, FlightModel, Launch, Sample, Settings,
    SimError, StageFlight, Stop, specific_energy_jpkg, wind_components_mps,
};
pub use flight_log::{
    Comparison, FlightLog, IMPLAUSIBLE_APOGEE_RATIO, IMPLAUSIBLE_SPEED_RATIO, LogOptions,
    compare_flight, log_plausibility, read_flight_log,
};
pub use integrator::{Method, StepStats};
pub use planar::{PlanarState, fly_planar, fly_planar_from};
pub use sixdof::{NormalForce, RigidRocket, RigidState, attitude_along, fly_six_dof};
pub use sounding::{Level, Sounding, read_sounding};
pub use stage::{Guidance, LiquidEngine, STANDARD_PRESSURE_PA, Stage, StagePropulsion};
pub use table::{DataError, Table};
pub use vehicle::{Deploy, Drag, MassFlow, Propulsion, RecoveryDevice, Vehicle};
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

/// A canopy sized for a descent speed, or the speed under a canopy, at a height in the US
/// 1976 atmosphere (`thrust chute`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChuteSizing {
    /// Canopy diameter, m.
    pub diameter_m: f64,
    /// Descent speed, m/s.
    pub descent_speed_mps: f64,
    /// Air density there, kg/m³.
    pub air_density_kgpm3: f64,
}

/// Sizes a canopy of drag coefficient `cd` for `mass_kg` at `altitude_m` above sea level:
/// give the descent speed for the diameter, or the diameter for the speed (not both).
///
/// ```
/// let sized = thrust_sim::size_chute(1.0, Some(5.0), None, 0.8, 0.0)?;
/// let back = thrust_sim::size_chute(1.0, None, Some(sized.diameter_m), 0.8, 0.0)?;
/// assert!((back.descent_speed_mps - 5.0).abs() < 1e-12);
/// assert!(thrust_sim::size_chute(1.0, Some(5.0), Some(1.0), 0.8, 0.0).is_err());
/// # Ok::<(), thrust_sim::SimError>(())
/// ```
pub fn size_chute(
    mass_kg: f64,
    speed_mps: Option<f64>,
    diameter_m: Option<f64>,
    cd: f64,
    altitude_m: f64,
) -> Result<ChuteSizing, SimError> {
    for (name, value) in [
        ("--mass", Some(mass_kg)),
        ("--speed", speed_mps),
        ("--diameter", diameter_m),
        ("--cd", Some(cd)),
    ] {
        if let Some(v) = value
            && (v.is_nan() || v <= 0.0 || v.is_infinite())
        {
            return Err(SimError::Input(format!("{name} must be above 0, not {v}")));
        }
    }
    if !(-1000.0..=80_000.0).contains(&altitude_m) {
        return Err(SimError::Input(
            "--altitude must lie between -1,000 and 80,000 m".into(),
        ));
    }
    let density = Atmosphere::Us1976 {
        temperature_offset_k: 0.0,
    }
    .air(altitude_m)
    .density_kgpm3;
    let (diameter_m, descent_speed_mps) = match (speed_mps, diameter_m) {
        (Some(v), None) => (parachute_diameter_m(mass_kg, v, cd, density, G0_MPS2), v),
        (None, Some(d)) => (d, descent_speed_mps(mass_kg, d, cd, density, G0_MPS2)),
        _ => {
            return Err(SimError::Input(
                "give --speed (to size a canopy) or --diameter (to get its descent speed), not both"
                    .into(),
            ));
        }
    };
    Ok(ChuteSizing {
        diameter_m,
        descent_speed_mps,
        air_density_kgpm3: density,
    })
}
