//! Vertical (1-DOF) flight from the pad to landing: phases, events, recovery, drift.

use crate::environment::{Atmosphere, Body, GravityModel, gravity_mps2};
use crate::integrator::{Breakpoints, Control, Method, StepStats, Stepper};
use crate::vehicle::{Deploy, Propulsion, Vehicle};

/// Where and in what the rocket flies.
#[derive(Debug, Clone, PartialEq)]
pub struct Environment {
    /// The body.
    pub body: Body,
    /// Gravity model.
    pub gravity: GravityModel,
    /// Atmosphere model.
    pub atmosphere: Atmosphere,
    /// Launch site above sea level, m.
    pub site_altitude_m: f64,
    /// Horizontal wind speed, m/s.
    pub wind_mps: f64,
    /// Direction the wind blows from, degrees clockwise from north.
    pub wind_from_deg: f64,
}

impl Environment {
    /// The wind at `altitude_asl_m` as (towards east, towards north), m/s: the sounding's
    /// at that height, else `wind_mps` from `wind_from_deg`.
    ///
    /// ```
    /// use thrust_sim::*;
    /// let env = Environment { body: Body::EARTH, gravity: GravityModel::Constant,
    ///     atmosphere: Atmosphere::Constant, site_altitude_m: 0.0, wind_mps: 4.0, wind_from_deg: 270.0 };
    /// let (east, north) = env.wind_east_north_mps(100.0);
    /// assert!((east - 4.0).abs() < 1e-12 && north.abs() < 1e-12);
    /// ```
    pub fn wind_east_north_mps(&self, altitude_asl_m: f64) -> (f64, f64) {
        match &self.atmosphere {
            Atmosphere::Sounding(sounding) => sounding.wind_east_north_mps(altitude_asl_m),
            _ => {
                let towards = (self.wind_from_deg + 180.0).to_radians();
                (self.wind_mps * towards.sin(), self.wind_mps * towards.cos())
            }
        }
    }

    /// True when the wind changes with height (a sounding).
    pub fn wind_varies(&self) -> bool {
        matches!(self.atmosphere, Atmosphere::Sounding(_))
    }
}

/// (downrange, crossrange to the right) components of an (east, north) vector for a launch
/// plane heading `heading_deg`.
pub(crate) fn along_heading((east, north): (f64, f64), heading_deg: f64) -> (f64, f64) {
    let heading = heading_deg.to_radians();
    (
        east * heading.sin() + north * heading.cos(),
        east * heading.cos() - north * heading.sin(),
    )
}

/// The launch rail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Launch {
    /// Rail length, m.
    pub rail_length_m: f64,
    /// Rail angle above the horizon, degrees (90: vertical; the 1-DOF model needs 90).
    pub elevation_deg: f64,
    /// Azimuth of the launch plane, degrees (downrange direction).
    pub heading_deg: f64,
}

/// When the simulation ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// At apogee.
    Apogee,
    /// At landing.
    Landing,
}

/// Integration settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    /// The integrator.
    pub method: Method,
    /// Fixed step (Euler, RK4) or first step (DP45), s.
    pub dt_s: f64,
    /// DP45 relative tolerance.
    pub rtol: f64,
    /// DP45 absolute tolerance.
    pub atol: f64,
    /// Apogee or landing.
    pub stop: Stop,
    /// Simulated-time guard, s.
    pub max_time_s: f64,
    /// Keep every step's state (for CSV and plots).
    pub record: bool,
}

impl Default for Settings {
    /// DP45 at rtol = atol = 1e-8, first step 1 ms, to landing, 3600 s guard, no recording.
    fn default() -> Settings {
        Settings {
            method: Method::Dp45,
            dt_s: 0.001,
            rtol: 1e-8,
            atol: 1e-8,
            stop: Stop::Landing,
            max_time_s: 3600.0,
            record: false,
        }
    }
}

/// What an event is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum EventKind {
    /// t = 0.
    Ignition,
    /// Thrust first exceeds weight.
    Liftoff,
    /// The rocket leaves the rail.
    RailExit,
    /// The last curve point of a stage's motors.
    Burnout,
    /// Main engine cut-off: a liquid stage's usable propellant is spent.
    Meco,
    /// A spent stage drops.
    StageSeparation,
    /// 100 km above sea level, climbing.
    KarmanLine,
    /// 80 km above sea level, climbing (the US astronaut-wings boundary).
    Altitude80Km,
    /// Highest dynamic pressure (lift-off to apogee).
    MaxQ,
    /// Highest speed (lift-off to apogee).
    MaxSpeed,
    /// Vertical speed zero.
    Apogee,
    /// The motor's ejection charge.
    Ejection,
    /// A recovery device opens.
    Deployment,
    /// Back on the ground.
    Landing,
}

impl EventKind {
    /// The contract name (`rail_exit`, `max_q`, ...).
    pub fn name(self) -> &'static str {
        match self {
            EventKind::Ignition => "ignition",
            EventKind::Liftoff => "liftoff",
            EventKind::RailExit => "rail_exit",
            EventKind::Burnout => "burnout",
            EventKind::Meco => "meco",
            EventKind::StageSeparation => "stage_separation",
            EventKind::KarmanLine => "karman_line",
            EventKind::Altitude80Km => "altitude_80km",
            EventKind::MaxQ => "max_q",
            EventKind::MaxSpeed => "max_speed",
            EventKind::Apogee => "apogee",
            EventKind::Ejection => "ejection",
            EventKind::Deployment => "deployment",
            EventKind::Landing => "landing",
        }
    }
}

/// Something that happened, and the state then.
#[derive(Debug, Clone, PartialEq)]
pub struct Event {
    /// What.
    pub kind: EventKind,
    /// The device, for a deployment.
    pub device: Option<String>,
    /// When, s.
    pub time_s: f64,
    /// Height above the site, m.
    pub altitude_m: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
}

/// The state and derived quantities at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t_s: f64,
    /// Height above the site, m.
    pub altitude_m: f64,
    /// Vertical velocity (up positive), m/s.
    pub velocity_mps: f64,
    /// Vertical acceleration, m/s².
    pub acceleration_mps2: f64,
    /// Rocket mass, kg.
    pub mass_kg: f64,
    /// Thrust, N.
    pub thrust_n: f64,
    /// Drag (magnitude), N.
    pub drag_n: f64,
    /// Mach number; `None` in vacuum.
    pub mach: Option<f64>,
    /// ½ ρ v², Pa.
    pub dynamic_pressure_pa: f64,
    /// Distance along the surface in the launch plane (3-DOF; 0 in 1-DOF), m.
    pub downrange_m: f64,
    /// Horizontal velocity in the launch plane (3-DOF; 0 in 1-DOF), m/s.
    pub horizontal_velocity_mps: f64,
}

/// Why a flight could not be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// Thrust never exceeds weight.
    #[error(
        "the rocket never leaves the pad: peak thrust {peak_thrust_n:.2} N < weight {weight_n:.2} N"
    )]
    NeverLeavesPad {
        /// Peak thrust, N.
        peak_thrust_n: f64,
        /// Lift-off weight, N.
        weight_n: f64,
    },
    /// The flight had not ended by the time guard.
    #[error(
        "the flight had not ended after {max_time_s} s of simulated time (raise [simulation] max_time_s, or add recovery)"
    )]
    DoesNotEnd {
        /// The guard, s.
        max_time_s: f64,
    },
    /// An input that cannot be flown.
    #[error("{0}")]
    Input(String),
}

/// A spent stage flown on its own from separation (3-DOF).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct StageFlight {
    /// The stage's name.
    pub name: String,
    /// When it dropped, s.
    pub separation_time_s: f64,
    /// Its highest point above the site, m.
    pub apogee_m: f64,
    /// Its landing time; `None` if it had not landed by the time guard.
    pub landing_time_s: Option<f64>,
    /// Its speed at landing, m/s.
    pub landing_speed_mps: Option<f64>,
    /// Where it came down, along the launch heading, m.
    pub downrange_m: f64,
    /// Where it came down, across the heading (right positive), m.
    pub crossrange_m: f64,
    /// Its own events (apogee, deployments, landing).
    pub events: Vec<Event>,
}

/// A flown flight: summary figures, events and (when recorded) every step.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Flight {
    /// Events in time order.
    pub events: Vec<Event>,
    /// Highest point above the site, m.
    pub apogee_m: f64,
    /// When, s.
    pub apogee_time_s: f64,
    /// Lift-off to apogee maxima.
    pub max_speed_mps: f64,
    /// Highest acceleration, m/s².
    pub max_acceleration_mps2: f64,
    /// Highest Mach; `None` in vacuum.
    pub max_mach: Option<f64>,
    /// Highest dynamic pressure, Pa.
    pub max_q_pa: f64,
    /// When, s.
    pub max_q_time_s: f64,
    /// Lift-off time, s.
    pub liftoff_time_s: f64,
    /// Burnout time (the end of powered flight: the last stage's last curve point or cut-off), s.
    pub burnout_time_s: f64,
    /// Height above the site at burnout, m; `None` if the flight ended first.
    pub burnout_altitude_m: Option<f64>,
    /// Speed at burnout, m/s.
    pub burnout_speed_mps: Option<f64>,
    /// Flight-path angle γ = atan2(w, u) at burnout, degrees.
    pub burnout_flight_path_deg: Option<f64>,
    /// Specific orbital energy v²/2 − μ/r at burnout, J/kg.
    pub specific_energy_jpkg: Option<f64>,
    /// Speed leaving the rail; `None` if it never did.
    pub rail_exit_speed_mps: Option<f64>,
    /// Burnout to apogee, s.
    pub optimal_delay_s: f64,
    /// Ejection time; `None` without ejection.
    pub ejection_time_s: Option<f64>,
    /// Landing time; `None` when stopped at apogee.
    pub landing_time_s: Option<f64>,
    /// Speed at landing, m/s.
    pub landing_speed_mps: Option<f64>,
    /// Highest descent speed after apogee, m/s.
    pub max_descent_speed_mps: Option<f64>,
    /// Drift along the launch heading, m.
    pub downrange_m: f64,
    /// Drift across it (to the right positive), m.
    pub crossrange_m: f64,
    /// Distance from the pad, m.
    pub landing_distance_m: f64,
    /// Integrator statistics.
    pub stats: StepStats,
    /// Every accepted step and event (when `record` was set).
    pub samples: Vec<Sample>,
    /// Spent stages flown on from their separation (3-DOF).
    pub stages: Vec<StageFlight>,
}

/// A state event watched inside each step.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Crossing {
    RailExit,
    Apogee,
    /// Acceleration falls through zero while climbing: a speed maximum.
    SpeedPeak,
    /// dq/dt falls through zero while climbing: a dynamic-pressure maximum.
    QPeak,
    Deploy(usize),
    Landing,
}

struct Simulator<'a> {
    vehicle: &'a Vehicle,
    propulsion: &'a Propulsion,
    environment: &'a Environment,
    /// Bit i set: recovery device i is open.
    deployed: u64,
    /// Until apogee the ground holds the rocket up (pad, rail).
    ascending: bool,
}

impl Simulator<'_> {
    fn sample(&self, t: f64, y: &[f64; 2]) -> Sample {
        self.sample_with_thrust_at(t, y, t)
    }

    fn sample_with_thrust_at(&self, t: f64, y: &[f64; 2], thrust_time: f64) -> Sample {
        let (h, v) = (y[0], y[1]);
        let altitude_asl = self.environment.site_altitude_m + h;
        let air = self.environment.atmosphere.air(altitude_asl);
        let g = gravity_mps2(
            self.environment.body,
            self.environment.gravity,
            altitude_asl,
        );
        let mass = self.vehicle.dry_mass_kg + self.propulsion.mass_kg(t);
        let thrust = self.propulsion.thrust_n(thrust_time);
        let mach = air.speed_of_sound_mps.map(|a| v.abs() / a);
        let drag_model = match &self.vehicle.power_on_drag {
            Some(power_on) if thrust > 0.0 => power_on,
            _ => &self.vehicle.drag,
        };
        let mut drag_area = drag_model.cd(mach) * self.vehicle.reference_area_m2;
        for (i, device) in self.vehicle.recovery.iter().enumerate() {
            if self.deployed & (1 << i) != 0 {
                drag_area += device.drag_area_m2;
            }
        }
        let q = 0.5 * air.density_kgpm3 * v * v;
        let drag = q * drag_area;
        let mut acceleration = (thrust - drag * v.signum()) / mass - g;
        if self.ascending && h <= 0.0 && v <= 0.0 && acceleration < 0.0 {
            acceleration = 0.0;
        }
        Sample {
            t_s: t,
            altitude_m: h,
            velocity_mps: v,
            acceleration_mps2: acceleration,
            mass_kg: mass,
            thrust_n: thrust,
            drag_n: drag,
            mach,
            dynamic_pressure_pa: q,
            downrange_m: 0.0,
            horizontal_velocity_mps: 0.0,
        }
    }

    /// The derivative for a stage of a step over [start, end]: thrust is taken a hair inside
    /// the step, so a stage at a discontinuity (burnout, a step in the curve) sees the value
    /// of the side the step lies on.
    fn derivative(&self, t: f64, y: &[f64; 2], start: f64, end: f64) -> [f64; 2] {
        let inset = 1e-9 * (end - start);
        let s = self.sample_with_thrust_at(t, y, t.clamp(start + inset, end - inset));
        let v = if self.ascending && y[0] <= 0.0 && y[1] < 0.0 {
            0.0
        } else {
            y[1]
        };
        [v, s.acceleration_mps2]
    }

    /// dq/dt (q = ½ρv²) at a state with derivative `f`: its fall through zero while
    /// climbing is a dynamic-pressure maximum (the acceleration's is a speed maximum).
    fn q_rate(&self, y: &[f64; 2], f: &[f64; 2]) -> f64 {
        let (density, slope) = self
            .environment
            .atmosphere
            .density_and_slope(self.environment.site_altitude_m + y[0]);
        0.5 * slope * y[1].powi(3) + density * y[1] * f[1]
    }

    fn crossing_value(
        &self,
        crossing: Crossing,
        t: f64,
        y: &[f64; 2],
        rail_length_m: f64,
        step: (f64, f64),
    ) -> f64 {
        match crossing {
            Crossing::RailExit => y[0] - rail_length_m,
            Crossing::Apogee => y[1],
            Crossing::SpeedPeak => self.derivative(t, y, step.0, step.1)[1],
            Crossing::QPeak => self.q_rate(y, &self.derivative(t, y, step.0, step.1)),
            Crossing::Deploy(i) => match self.vehicle.recovery[i].deploy {
                Deploy::Altitude(height) => y[0] - height,
                _ => 1.0,
            },
            Crossing::Landing => y[0],
        }
    }
}

/// Lift-off: the first time thrust exceeds the rocket's weight.
fn liftoff_time(
    vehicle: &Vehicle,
    propulsion: &Propulsion,
    environment: &Environment,
) -> Result<f64, SimError> {
    let g = gravity_mps2(
        environment.body,
        environment.gravity,
        environment.site_altitude_m,
    );
    let times: Vec<f64> = propulsion.motor.points.iter().map(|p| p.time_s).collect();
    first_positive(
        |t| propulsion.thrust_n(t) - (vehicle.dry_mass_kg + propulsion.mass_kg(t)) * g,
        &times,
    )
    .ok_or_else(|| SimError::NeverLeavesPad {
        peak_thrust_n: peak_between(|t| propulsion.thrust_n(t), &times),
        weight_n: (vehicle.dry_mass_kg + propulsion.motor.total_mass_kg) * g,
    })
}

/// The sample instants of the lift-off search: each interval of `times` in 16 parts (the
/// spline and polynomial curves bend between points).
fn search_grid(times: &[f64]) -> impl Iterator<Item = f64> + '_ {
    times
        .windows(2)
        .flat_map(|pair| (1..=16).map(move |k| pair[0] + (pair[1] - pair[0]) * f64::from(k) / 16.0))
}

/// The first time `excess` turns positive, from 0 through `times`: the first grid sample above
/// zero brackets it with the one before, then bisection to 1e-13 s. `None` if it never does.
pub(crate) fn first_positive(excess: impl Fn(f64) -> f64, times: &[f64]) -> Option<f64> {
    if excess(0.0) > 0.0 {
        return Some(0.0);
    }
    let mut previous = 0.0;
    for sample in search_grid(times) {
        if excess(sample) > 0.0 {
            let (mut low, mut high) = (previous, sample);
            for _ in 0..200 {
                let middle = 0.5 * (low + high);
                if excess(middle) > 0.0 {
                    high = middle
                } else {
                    low = middle
                }
                if high - low < 1e-13 {
                    break;
                }
            }
            return Some(high);
        }
        previous = sample;
    }
    None
}

/// The highest value of `thrust` on the lift-off search grid, N (for the error message).
pub(crate) fn peak_between(thrust: impl Fn(f64) -> f64, times: &[f64]) -> f64 {
    search_grid(times).map(thrust).fold(0.0, f64::max)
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
/// let propulsion = Propulsion { motor, model, delay_s: Some(5.0) };
/// let vehicle = Vehicle {
///     dry_mass_kg: 0.034, reference_area_m2: std::f64::consts::PI * 0.0248f64.powi(2) / 4.0,
///     drag: Drag::Constant(0.75), power_on_drag: None,
///     recovery: vec![RecoveryDevice { name: "chute".into(), drag_area_m2: 0.8 * 0.07, deploy: Deploy::Ejection }],
/// };
/// let environment = Environment {
///     body: Body::EARTH, gravity: GravityModel::Constant,
///     atmosphere: Atmosphere::Us1976 { temperature_offset_k: 0.0 },
///     site_altitude_m: 0.0, wind_mps: 0.0, wind_from_deg: 0.0,
/// };
/// let launch = Launch { rail_length_m: 1.0, elevation_deg: 90.0, heading_deg: 0.0 };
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
    for (what, value) in [
        ("dry mass", vehicle.dry_mass_kg),
        ("step", settings.dt_s),
        ("time guard", settings.max_time_s),
    ] {
        if value.is_nan() || value <= 0.0 {
            return Err(SimError::Input(format!(
                "the {what} must be above 0, not {value}"
            )));
        }
    }
    let burnout = propulsion.burnout_s();
    let t0 = liftoff_time(vehicle, propulsion, environment)?;
    let ejection = propulsion.delay_s.map(|d| burnout + d);
    let mut breakpoints = Breakpoints::new(
        propulsion
            .motor
            .points
            .iter()
            .map(|p| p.time_s)
            .chain([burnout])
            .chain(ejection),
        t0,
        settings.max_time_s,
    );
    let mut sim = Simulator {
        vehicle,
        propulsion,
        environment,
        deployed: 0,
        ascending: true,
    };
    let mut stepper = Stepper::<2, Crossing>::new(
        Control {
            method: settings.method,
            tolerances: (settings.rtol, settings.atol),
        },
        settings.dt_s,
    );
    let mut events = Vec::new();
    let mut samples = Vec::new();
    let mut t = t0;
    let mut y = [0.0f64, 0.0];
    let (mut rail_cleared, mut apogee) = (false, None::<(f64, f64)>);
    let mut rail_exit_speed = None;
    let (mut max_speed, mut max_accel, mut max_q, mut max_mach) =
        ((0.0, t0, 0.0), 0.0f64, (0.0, t0, 0.0), None::<f64>);
    let mut max_descent: Option<f64> = None;
    let (mut landing, mut canopy_since) = (None::<(f64, f64)>, None::<f64>);
    let mut ejection_time = None;
    let mut burnout_state = None::<[f64; 2]>;
    // Drift (east, north) under a canopy; a constant wind is worked out once.
    let mut drift = (0.0, 0.0);
    let constant_wind = (!environment.wind_varies()).then(|| environment.wind_east_north_mps(0.0));
    let wind_at = |h: f64| {
        constant_wind
            .unwrap_or_else(|| environment.wind_east_north_mps(environment.site_altitude_m + h))
    };
    let event_at = |kind, device: Option<String>, t: f64, y: &[f64; 2]| Event {
        kind,
        device,
        time_s: t,
        altitude_m: y[0],
        speed_mps: y[1].abs(),
    };
    events.push(Event {
        kind: EventKind::Ignition,
        device: None,
        time_s: 0.0,
        altitude_m: 0.0,
        speed_mps: 0.0,
    });
    events.push(event_at(EventKind::Liftoff, None, t0, &y));
    if settings.record {
        samples.push(sim.sample(t0, &y));
    }
    loop {
        if landing.is_some() || (settings.stop == Stop::Apogee && apogee.is_some()) {
            break;
        }
        if t >= settings.max_time_s {
            return Err(SimError::DoesNotEnd {
                max_time_s: settings.max_time_s,
            });
        }
        let target = breakpoints.after(t);
        // The state events watched in this step (chained, not collected: no allocation).
        let deployed = sim.deployed;
        let climbing = apogee.is_none() && y[1] > 0.0;
        let watched = [
            Crossing::RailExit,
            Crossing::Apogee,
            Crossing::SpeedPeak,
            Crossing::QPeak,
            Crossing::Landing,
        ]
        .into_iter()
        .chain((0..vehicle.recovery.len()).map(Crossing::Deploy))
        .filter(|crossing| match *crossing {
            Crossing::RailExit => !rail_cleared,
            Crossing::Apogee => apogee.is_none(),
            Crossing::SpeedPeak | Crossing::QPeak => climbing,
            Crossing::Landing => apogee.is_some(),
            Crossing::Deploy(i) => {
                apogee.is_some()
                    && deployed & (1 << i) == 0
                    && matches!(vehicle.recovery[i].deploy, Deploy::Altitude(_))
            }
        });
        let rail_length_m = launch.rail_length_m;
        let model = &sim;
        let advanced = stepper.advance(
            t,
            &y,
            target,
            &|time, state, bounds| model.derivative(time, state, bounds.0, bounds.1),
            watched,
            &|crossing, time, state, f, bounds| match (crossing, f) {
                // The maxima from a derivative already known (the step's ends).
                (Crossing::SpeedPeak, Some(f)) => f[1],
                (Crossing::QPeak, Some(f)) => model.q_rate(state, f),
                _ => model.crossing_value(crossing, time, state, rail_length_m, bounds),
            },
            &|crossing| crossing == Crossing::RailExit,
        );
        let earliest = advanced.event;
        if matches!(
            earliest,
            Some(Crossing::SpeedPeak | Crossing::QPeak | Crossing::RailExit)
        ) {
            // Nothing in the forces changes there.
            stepper.keep(advanced.f_end);
        }
        let t_before = t;
        t = advanced.t;
        if canopy_since.is_some() {
            // The trapezoid of the wind met between the step's ends.
            let (a, b) = (wind_at(y[0]), wind_at(advanced.y[0]));
            let dt = t - t_before;
            drift.0 += 0.5 * (a.0 + b.0) * dt;
            drift.1 += 0.5 * (a.1 + b.1) * dt;
        }
        y = advanced.y;
        // The full sample only where it is used: the ascent's maxima, or the recording.
        let now = (apogee.is_none() || settings.record).then(|| sim.sample(t, &y));
        if let (None, Some(now)) = (apogee, &now) {
            let speed = y[1].abs();
            if speed > max_speed.0 {
                max_speed = (speed, t, y[0]);
            }
            if now.dynamic_pressure_pa > max_q.0 {
                max_q = (now.dynamic_pressure_pa, t, y[0]);
            }
            max_accel = max_accel.max(now.acceleration_mps2);
            if let Some(mach) = now.mach {
                max_mach = Some(max_mach.map_or(mach, |m| m.max(mach)));
            }
        } else if y[1] < 0.0 {
            max_descent = Some(max_descent.map_or(-y[1], |m| m.max(-y[1])));
        }
        if let (true, Some(now)) = (settings.record, now) {
            samples.push(now);
        }
        let deployed_before = sim.deployed;
        match earliest {
            // Cutting the step there was the point: the maxima above saw the peak.
            Some(Crossing::SpeedPeak | Crossing::QPeak) => {}
            Some(Crossing::RailExit) => {
                rail_cleared = true;
                rail_exit_speed = Some(y[1].abs());
                events.push(event_at(EventKind::RailExit, None, t, &y));
            }
            Some(Crossing::Apogee) => {
                apogee = Some((t, y[0]));
                sim.ascending = false;
                events.push(event_at(EventKind::Apogee, None, t, &y));
                for (i, device) in vehicle.recovery.iter().enumerate() {
                    let opens = match device.deploy {
                        Deploy::Apogee => true,
                        Deploy::Altitude(height) => y[0] <= height,
                        Deploy::Ejection => false,
                    };
                    if opens && sim.deployed & (1 << i) == 0 {
                        sim.deployed |= 1 << i;
                        canopy_since.get_or_insert(t);
                        events.push(event_at(
                            EventKind::Deployment,
                            Some(device.name.clone()),
                            t,
                            &y,
                        ));
                    }
                }
            }
            Some(Crossing::Deploy(i)) => {
                sim.deployed |= 1 << i;
                canopy_since.get_or_insert(t);
                events.push(event_at(
                    EventKind::Deployment,
                    Some(vehicle.recovery[i].name.clone()),
                    t,
                    &y,
                ));
            }
            Some(Crossing::Landing) => {
                landing = Some((t, y[1].abs()));
                events.push(event_at(EventKind::Landing, None, t, &y));
            }
            None => {
                if t == burnout {
                    burnout_state = Some(y);
                    events.push(event_at(EventKind::Burnout, None, t, &y));
                }
                if Some(t) == ejection {
                    ejection_time = Some(t);
                    events.push(event_at(EventKind::Ejection, None, t, &y));
                    for (i, device) in vehicle.recovery.iter().enumerate() {
                        if device.deploy == Deploy::Ejection && sim.deployed & (1 << i) == 0 {
                            sim.deployed |= 1 << i;
                            canopy_since.get_or_insert(t);
                            events.push(event_at(
                                EventKind::Deployment,
                                Some(device.name.clone()),
                                t,
                                &y,
                            ));
                        }
                    }
                }
            }
        }
        if settings.record && sim.deployed != deployed_before {
            // A device opened: the sample above is the left limit, this the right one, so
            // interpolation never spans a deployment.
            samples.push(sim.sample(t, &y));
        }
    }
    let (apogee_time_s, apogee_m) = apogee.unwrap_or((t, y[0]));
    push_maxima(&mut events, max_speed, max_q, environment);
    events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    let (downrange_m, crossrange_m) = match landing {
        Some(_) => along_heading(drift, launch.heading_deg),
        None => (0.0, 0.0),
    };
    Ok(Flight {
        events,
        apogee_m,
        apogee_time_s,
        max_speed_mps: max_speed.0,
        max_acceleration_mps2: max_accel,
        max_mach,
        max_q_pa: max_q.0,
        max_q_time_s: max_q.1,
        liftoff_time_s: t0,
        burnout_time_s: burnout,
        burnout_altitude_m: burnout_state.map(|y| y[0]),
        burnout_speed_mps: burnout_state.map(|y| y[1].abs()),
        burnout_flight_path_deg: burnout_state.map(|y| flight_path_deg(0.0, y[1])),
        specific_energy_jpkg: burnout_state.map(|y| {
            specific_energy_jpkg(environment.body, environment.site_altitude_m + y[0], y[1])
        }),
        rail_exit_speed_mps: rail_exit_speed,
        optimal_delay_s: apogee_time_s - burnout,
        ejection_time_s: ejection_time,
        landing_time_s: landing.map(|l| l.0),
        landing_speed_mps: landing.map(|l| l.1),
        max_descent_speed_mps: max_descent,
        downrange_m,
        crossrange_m,
        landing_distance_m: downrange_m.hypot(crossrange_m),
        stats: stepper.stats,
        samples,
        stages: Vec::new(),
    })
}

/// Adds the `max_speed` and `max_q` events, from (value, time, altitude) of each maximum;
/// the speed at max-q is the air speed that gives that q there.
pub(crate) fn push_maxima(
    events: &mut Vec<Event>,
    max_speed: (f64, f64, f64),
    max_q: (f64, f64, f64),
    environment: &Environment,
) {
    events.push(Event {
        kind: EventKind::MaxSpeed,
        device: None,
        time_s: max_speed.1,
        altitude_m: max_speed.2,
        speed_mps: max_speed.0,
    });
    let q_speed = if max_q.0 > 0.0 {
        (2.0 * max_q.0
            / environment
                .atmosphere
                .air(environment.site_altitude_m + max_q.2)
                .density_kgpm3)
            .sqrt()
    } else {
        0.0
    };
    events.push(Event {
        kind: EventKind::MaxQ,
        device: None,
        time_s: max_q.1,
        altitude_m: max_q.2,
        speed_mps: q_speed,
    });
}

/// The flight-path angle γ = atan2(w, u), degrees (straight up, 90, when at rest).
pub(crate) fn flight_path_deg(u_mps: f64, w_mps: f64) -> f64 {
    if u_mps == 0.0 && w_mps == 0.0 {
        90.0
    } else {
        w_mps.atan2(u_mps).to_degrees()
    }
}

/// Specific orbital energy v²/2 − μ/r at `altitude_asl_m`, with μ = g_s·R², J/kg.
///
/// ```
/// use thrust_sim::{Body, specific_energy_jpkg};
/// let surface = specific_energy_jpkg(Body::EARTH, 0.0, 0.0);
/// assert!((surface + 9.80665 * 6_371_000.0).abs() < 1e-6);
/// ```
pub fn specific_energy_jpkg(
    body: crate::environment::Body,
    altitude_asl_m: f64,
    speed_mps: f64,
) -> f64 {
    let mu = body.surface_gravity_mps2 * body.radius_m * body.radius_m;
    0.5 * speed_mps * speed_mps - mu / (body.radius_m + altitude_asl_m)
}

pub(crate) fn hermite(t0: f64, t1: f64, y0: f64, y1: f64, m0: f64, m1: f64, t: f64) -> f64 {
    let h = t1 - t0;
    if h <= 0.0 {
        return y1;
    }
    let s = (t - t0) / h;
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * y0
        + (s3 - 2.0 * s2 + s) * h * m0
        + (-2.0 * s3 + 3.0 * s2) * y1
        + (s3 - s2) * h * m1
}

impl Flight {
    /// The recorded flight at a fixed interval from lift-off, plus a row at every event:
    /// altitude and velocity by cubic Hermite interpolation between steps, the rest linear.
    /// Empty unless the flight was flown with `record`.
    ///
    /// ```
    /// # use thrust_sim::*;
    /// let flight = Flight { samples: vec![], ..example_flight() };
    /// # fn example_flight() -> Flight { Flight::default() }
    /// assert!(flight.resample(0.01).is_empty());
    /// ```
    pub fn resample(&self, step_s: f64) -> Vec<Sample> {
        let (Some(first), Some(last)) = (self.samples.first(), self.samples.last()) else {
            return Vec::new();
        };
        if step_s.is_nan() || step_s <= 0.0 {
            return Vec::new();
        }
        let count = ((last.t_s - first.t_s) / step_s).floor().min(1e7) as usize;
        let mut times: Vec<f64> = (0..=count).map(|i| first.t_s + i as f64 * step_s).collect();
        times.extend(
            self.events
                .iter()
                .map(|e| e.time_s)
                .filter(|&t| t >= first.t_s && t <= last.t_s),
        );
        times.push(last.t_s);
        times.sort_by(f64::total_cmp);
        times.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        times
            .into_iter()
            .filter_map(|t| self.sample_at(t))
            .collect()
    }

    /// The recorded flight at time `t_s` (altitude and velocity by cubic Hermite between
    /// the steps around it, the rest linear); `None` outside the recording.
    pub fn sample_at(&self, t_s: f64) -> Option<Sample> {
        let (Some(first), Some(last)) = (self.samples.first(), self.samples.last()) else {
            return None;
        };
        if !(t_s >= first.t_s && t_s <= last.t_s) {
            return None;
        }
        let t = t_s;
        let i = self
            .samples
            .partition_point(|s| s.t_s <= t)
            .clamp(1, self.samples.len().max(2) - 1);
        let (a, b) = match (self.samples.get(i - 1), self.samples.get(i)) {
            (Some(a), Some(b)) => (a, b),
            _ => (first, first),
        };
        let f = if b.t_s > a.t_s {
            ((t - a.t_s) / (b.t_s - a.t_s)).clamp(0.0, 1.0)
        } else {
            1.0
        };
        let lerp = |x: f64, y: f64| x + (y - x) * f;
        Some(Sample {
            t_s: t,
            altitude_m: hermite(
                a.t_s,
                b.t_s,
                a.altitude_m,
                b.altitude_m,
                a.velocity_mps,
                b.velocity_mps,
                t,
            ),
            velocity_mps: hermite(
                a.t_s,
                b.t_s,
                a.velocity_mps,
                b.velocity_mps,
                a.acceleration_mps2,
                b.acceleration_mps2,
                t,
            ),
            acceleration_mps2: lerp(a.acceleration_mps2, b.acceleration_mps2),
            mass_kg: lerp(a.mass_kg, b.mass_kg),
            thrust_n: lerp(a.thrust_n, b.thrust_n),
            drag_n: lerp(a.drag_n, b.drag_n),
            mach: a.mach.zip(b.mach).map(|(x, y)| lerp(x, y)),
            dynamic_pressure_pa: lerp(a.dynamic_pressure_pa, b.dynamic_pressure_pa),
            downrange_m: lerp(a.downrange_m, b.downrange_m),
            horizontal_velocity_mps: lerp(a.horizontal_velocity_mps, b.horizontal_velocity_mps),
        })
    }
}
