//! Vertical (1-DOF) flight: height and vertical velocity, one motor, drift under a canopy
//! only. The flight itself (events, recovery, maxima) is the engine's.

use crate::engine::{
    self, Dynamics, Evaluation, Happenings, Kinematics, Mode, SteadyFall, canopy_descent_mps,
};
use crate::environment::gravity_mps2;
use crate::flight::{Environment, Flight, Launch, Sample, Settings, SimError, along_heading};
use crate::vehicle::{Propulsion, RecoveryDevice, Vehicle};

/// The 1-DOF state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct VerticalState {
    /// Height above the site, m.
    pub altitude_m: f64,
    /// Vertical velocity (up positive), m/s.
    pub vertical_velocity_mps: f64,
}

impl From<[f64; 2]> for VerticalState {
    fn from([altitude_m, vertical_velocity_mps]: [f64; 2]) -> VerticalState {
        VerticalState {
            altitude_m,
            vertical_velocity_mps,
        }
    }
}

impl From<VerticalState> for [f64; 2] {
    fn from(y: VerticalState) -> [f64; 2] {
        [y.altitude_m, y.vertical_velocity_mps]
    }
}

/// A rocket on one motor going straight up and down.
struct Vertical<'a> {
    vehicle: &'a Vehicle,
    propulsion: &'a Propulsion,
    environment: &'a Environment,
    heading_deg: f64,
    /// The wind when it does not vary with height (worked out once), east and north.
    constant_wind: Option<(f64, f64)>,
}

impl Dynamics<2> for Vertical<'_> {
    type State = VerticalState;

    fn kinematics(&self, y: &VerticalState) -> Kinematics {
        Kinematics {
            downrange_m: 0.0,
            altitude_m: y.altitude_m,
            horizontal_velocity_mps: 0.0,
            vertical_velocity_mps: y.vertical_velocity_mps,
            ..Kinematics::default()
        }
    }

    // Inlined into each call, so that a step's derivative-only calls drop the sample.
    #[inline(always)]
    fn evaluate(
        &self,
        mode: &Mode,
        t: f64,
        y: &VerticalState,
        thrust_time_s: f64,
    ) -> Evaluation<VerticalState> {
        let (h, v) = (y.altitude_m, y.vertical_velocity_mps);
        let environment = self.environment;
        let altitude_asl = environment.site_altitude_m + h;
        let air = environment.atmosphere.air(altitude_asl);
        let g = gravity_mps2(environment.body, environment.gravity, altitude_asl);
        // The mass is continuous: taken where the thrust is, the curve is looked up once.
        let (thrust, motor_mass) = self.propulsion.thrust_and_mass_kg(thrust_time_s);
        let mass = self.vehicle.dry_mass_kg + motor_mass;
        let mach = air.speed_of_sound_mps.map(|a| v.abs() / a);
        let drag_model = match &self.vehicle.power_on_drag {
            Some(power_on) if thrust > 0.0 => power_on,
            _ => &self.vehicle.drag,
        };
        let mut drag_area = drag_model.cd(mach) * self.vehicle.reference_area_m2;
        for (i, device) in self.vehicle.recovery.iter().enumerate() {
            if mode.is_deployed(i) {
                drag_area += device.drag_area_m2;
            }
        }
        let q = 0.5 * air.density_kgpm3 * v * v;
        let drag = q * drag_area;
        let ascending = mode.apogee.is_none();
        let mut acceleration = (thrust - drag * v.signum()) / mass - g;
        // Until apogee the ground holds the rocket up (pad, rail).
        if ascending && h <= 0.0 && v <= 0.0 && acceleration < 0.0 {
            acceleration = 0.0;
        }
        let climb = if ascending && h <= 0.0 && v < 0.0 {
            0.0
        } else {
            v
        };
        Evaluation {
            derivative: VerticalState {
                altitude_m: climb,
                vertical_velocity_mps: acceleration,
            },
            sample: Sample {
                t_s: t,
                altitude_m: h,
                vertical_velocity_mps: v,
                acceleration_mps2: acceleration,
                mass_kg: mass,
                thrust_n: thrust,
                drag_n: drag,
                mach,
                dynamic_pressure_pa: q,
                downrange_m: 0.0,
                crossrange_m: 0.0,
                horizontal_velocity_mps: 0.0,
                attitude: None,
            },
        }
    }

    fn speed_rate(&self, _y: &VerticalState, f: &VerticalState) -> f64 {
        f.vertical_velocity_mps
    }

    fn q_rate(&self, y: &VerticalState, f: &VerticalState) -> f64 {
        let (density, slope) = self
            .environment
            .atmosphere
            .density_and_slope(self.environment.site_altitude_m + y.altitude_m);
        let v = y.vertical_velocity_mps;
        0.5 * slope * v.powi(3) + density * v * f.vertical_velocity_mps
    }

    fn rail_distance_m(&self, y: &VerticalState) -> f64 {
        y.altitude_m
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.propulsion.breakpoints()
    }

    fn devices(&self) -> impl Iterator<Item = (usize, &RecoveryDevice)> {
        self.vehicle.recovery.iter().enumerate()
    }

    fn at_breakpoint(&mut self, t: f64, _y: &VerticalState, happenings: &mut Happenings) -> bool {
        self.propulsion.at_breakpoint(t, self.devices(), happenings);
        false
    }

    fn final_burnout_s(&self) -> f64 {
        self.propulsion.burnout_s()
    }

    fn drift_mps(&self, y: &VerticalState) -> (f64, f64) {
        let wind = self.constant_wind.unwrap_or_else(|| {
            self.environment
                .wind_east_north_mps(self.environment.site_altitude_m + y.altitude_m)
        });
        along_heading(wind, self.heading_deg)
    }

    fn continuous_at(&self, t: f64) -> bool {
        self.propulsion.continuous_at(t)
    }

    fn kinks(&self) -> Vec<f64> {
        self.propulsion.kinks().collect()
    }

    fn thrust_acceleration_mps2(&self, t: f64, _pressure_pa: f64) -> f64 {
        let (thrust, motor_mass) = self.propulsion.thrust_and_mass_kg(t);
        thrust / (self.vehicle.dry_mass_kg + motor_mass)
    }

    fn thrust_push(
        &self,
        _: &Mode,
        _: f64,
        _: &VerticalState,
        _: &VerticalState,
    ) -> Option<[VerticalState; 4]> {
        // Straight up, on the rail and off it, never turning.
        let still = VerticalState::default();
        Some([
            VerticalState::from([1.0, 0.0]),
            VerticalState::from([0.0, 1.0]),
            still,
            still,
        ])
    }

    fn steady_fall(&self, mode: &Mode, t: f64, altitude_m: f64) -> Option<SteadyFall> {
        let vehicle = self.vehicle;
        let canopies: f64 = (vehicle.recovery.iter().enumerate())
            .filter(|(index, _)| mode.is_deployed(*index))
            .map(|(_, device)| device.drag_area_m2)
            .sum();
        let descent_mps = canopy_descent_mps(
            self.environment,
            altitude_m,
            vehicle.dry_mass_kg + self.propulsion.mass_kg(t),
            (&vehicle.drag, vehicle.reference_area_m2),
            canopies,
        )?;
        Some(SteadyFall {
            descent_mps,
            drift_mps: self.drift_mps(&VerticalState {
                altitude_m,
                vertical_velocity_mps: -descent_mps,
            }),
        })
    }

    fn settled(&self, _y: &VerticalState, altitude_m: f64, fall: &SteadyFall) -> VerticalState {
        VerticalState {
            altitude_m,
            vertical_velocity_mps: -fall.descent_mps,
        }
    }

    fn rail_exit_keeps_forces(&self) -> bool {
        true
    }

    fn pad_times(&self) -> Vec<f64> {
        self.propulsion.curve_times()
    }

    fn pad_thrust_and_mass_kg(&self, t: f64) -> (f64, f64) {
        let (thrust, mass) = self.propulsion.thrust_and_mass_kg(t);
        (thrust, self.vehicle.dry_mass_kg + mass)
    }

    fn rail_sine(&self) -> f64 {
        1.0
    }
}

/// Flies the rocket. Burnout, each curve point and ejection end a step exactly; rail exit,
/// apogee, altitude deployments and landing are root-found inside the step (to 1e-10 s).
///
/// ```
/// use thrust_interp::{AnyThrust, ModelKind};
/// use thrust_sim::*;
/// let text = "C6 18 70 0-3-5-7 0.0108 0.0231 Estes\n0.031 0.946\n0.092 4.826\n0.139 9.936\n\
///             0.192 14.09\n0.209 11.446\n0.231 7.381\n0.248 6.151\n0.292 5.489\n0.37 4.921\n\
///             0.475 4.448\n0.671 4.258\n0.702 4.542\n0.723 4.164\n0.85 4.448\n1.063 4.353\n\
///             1.211 4.353\n1.242 4.069\n1.303 4.258\n1.468 4.353\n1.656 4.448\n1.821 4.448\n\
///             1.834 2.933\n1.847 1.325\n1.86 0.0\n";
/// let motor = thrust_parser::read_eng(text)?.remove(0).value;
/// let model = AnyThrust::new(&motor, ModelKind::Linear)?;
/// let propulsion = Propulsion { motor, model, delay_s: Some(5.0), mass_flow: Default::default() };
/// let vehicle = Vehicle {
///     dry_mass_kg: 0.034, reference_area_m2: std::f64::consts::PI * 0.0248f64.powi(2) / 4.0,
///     drag: Drag::Constant(0.75), power_on_drag: None,
///     recovery: vec![RecoveryDevice { name: "chute".into(), drag_area_m2: 0.8 * 0.07, deploy: Deploy::Ejection, streamer: false, lag_s: 0.0 }],
/// };
/// let environment = Environment {
///     body: Body::EARTH, gravity: GravityModel::Constant,
///     atmosphere: Atmosphere::Us1976 { temperature_offset_k: 0.0 },
///     site_altitude_m: 0.0, wind_mps: 0.0, wind_from_deg: 0.0,
/// };
/// let launch = Launch { guided_length_m: 1.0, elevation_deg: 90.0, heading_deg: 0.0, hold_down_s: 0.0 };
/// let flight = fly(&vehicle, &propulsion, &environment, &launch, &Settings::default())?;
/// assert!(flight.apogee_m > 200.0 && flight.apogee_m < 400.0);
/// assert!(flight.landing_time_s.is_some());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn fly(
    vehicle: &Vehicle,
    propulsion: &Propulsion,
    environment: &Environment,
    launch: &Launch,
    settings: &Settings,
) -> Result<Flight, SimError> {
    if vehicle.recovery.len() > 64 {
        return Err(SimError::Input("at most 64 recovery devices".into()));
    }
    if launch.elevation_deg != 90.0 {
        return Err(SimError::Input(format!(
            "the 1-DOF model flies off a vertical rail only (elevation {} degrees); use the 3-DOF model",
            launch.elevation_deg
        )));
    }
    if vehicle.dry_mass_kg.is_nan() || vehicle.dry_mass_kg <= 0.0 {
        return Err(SimError::Input(format!(
            "the dry mass must be above 0, not {}",
            vehicle.dry_mass_kg
        )));
    }
    let burnout_s = propulsion.burnout_s();
    let mut model = Vertical {
        vehicle,
        propulsion,
        environment,
        heading_deg: launch.heading_deg,
        constant_wind: (!environment.wind_varies()).then(|| environment.wind_east_north_mps(0.0)),
    };
    let (track, t0, opening) = engine::fly_from_pad(&mut model, environment, launch, settings)?;
    Ok(engine::assemble(track, t0, opening, burnout_s, environment))
}
