//! What a flight is given (environment, launch, settings) and what it gives back: events,
//! samples, summary figures.

use crate::environment::{Atmosphere, Body, GravityModel};
use crate::integrator::{Method, StepStats, hermite};
use crate::vector::{cross, dot, norm, scale};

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
            _ => wind_components_mps(self.wind_mps, self.wind_from_deg),
        }
    }

    /// True when the wind changes with height (a sounding).
    pub fn wind_varies(&self) -> bool {
        matches!(self.atmosphere, Atmosphere::Sounding(_))
    }
}

/// The (towards east, towards north) components of a wind of `speed_mps` blowing from
/// `from_deg` (clockwise from north), m/s.
///
/// ```
/// let (east, north) = thrust_sim::wind_components_mps(4.0, 270.0);
/// assert!((east - 4.0).abs() < 1e-12 && north.abs() < 1e-12);
/// ```
pub fn wind_components_mps(speed_mps: f64, from_deg: f64) -> (f64, f64) {
    let (sin, cos) = (from_deg + 180.0).to_radians().sin_cos();
    (speed_mps * sin, speed_mps * cos)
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
    /// How far the rail guides the rocket, m: the rail's length, or the effective length
    /// when the upper button leaves before the nozzle reaches the rail's end.
    pub guided_length_m: f64,
    /// Rail angle above the horizon, degrees (90: vertical; the 1-DOF model needs 90).
    pub elevation_deg: f64,
    /// Azimuth of the launch plane, degrees (downrange direction).
    pub heading_deg: f64,
    /// The rocket is held on the pad until this long after ignition, however early its
    /// thrust would lift it, s (`[launch] hold_down_s`).
    pub hold_down_s: f64,
}

/// Which equations of motion fly a rocket.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FlightModel {
    /// Vertical, one degree of freedom (height).
    OneDof,
    /// Planar point mass over a round body (downrange, height).
    ThreeDof,
    /// A rigid body: position, velocity, attitude and rates (a rocket described by parts).
    SixDof,
}

impl serde::Serialize for FlightModel {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
}

impl FlightModel {
    /// `1dof`, `3dof` or `6dof`.
    pub fn name(self) -> &'static str {
        match self {
            FlightModel::OneDof => "1dof",
            FlightModel::ThreeDof => "3dof",
            FlightModel::SixDof => "6dof",
        }
    }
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
    /// The integrator after the last burnout, when not `method`: a thrust curve's many
    /// points cut the burn into short steps a low-order method takes cheaply, while the
    /// smooth coast and descent favour a high order.
    pub coast_method: Option<Method>,
    /// (rtol, atol) after the last burnout, when not `rtol` and `atol`: a burn cut short by
    /// its curve's points is stepped as finely at a looser tolerance.
    pub coast_tolerances: Option<(f64, f64)>,
    /// Take an event's state (rail exit, a peak, apogee) from the step's cubic Hermite
    /// interpolant rather than integrate the step again to its instant: a few evaluations
    /// fewer an event, to the interpolant's accuracy (what a Monte Carlo run needs).
    pub interpolated_events: bool,
    /// Step the burn in the frame of the thrust's known impulse (adaptive methods, the models
    /// that offer it: 1-DOF and 3-DOF): a piecewise-linear curve's points then no longer end
    /// the steps (what a Monte Carlo run needs; see the engine's `impulse_frame`).
    pub impulse_frame: bool,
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
    /// Once a canopy is open past apogee, fly its transient by a settling model (the air
    /// velocity relaxing under quadratic drag towards the steady fall, weight and drag
    /// balanced, the drift the wind's) and integrate the rest of the descent by quadrature
    /// over height instead of stepping it (the models that have a steady fall; not while
    /// recording).
    pub steady_descent: bool,
    /// Track the dynamic-pressure, Mach, acceleration and angle-of-attack maxima (each step
    /// then evaluates the model once more); without, those figures read 0 or `None` and only
    /// the highest speed is kept (what a Monte Carlo run reports).
    pub maxima: bool,
    /// When to give up (a server's time limit): past it the flight stops with
    /// [`SimError::OutOfTime`]. `None`: never.
    pub deadline: Option<std::time::Instant>,
}

impl Default for Settings {
    /// DP45 at rtol = atol = 1e-8, first step 1 ms, to landing, 3600 s guard, no recording,
    /// the descent stepped to the ground, every maximum tracked.
    fn default() -> Settings {
        Settings {
            method: Method::Dp45,
            coast_method: None,
            coast_tolerances: None,
            interpolated_events: false,
            impulse_frame: false,
            dt_s: 0.001,
            rtol: 1e-8,
            atol: 1e-8,
            stop: Stop::Landing,
            max_time_s: 3600.0,
            record: false,
            steady_descent: false,
            maxima: true,
            deadline: None,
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

impl serde::Serialize for EventKind {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.name())
    }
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

/// Something that happened, and the state then (serialised as `{name, time_s, altitude_m,
/// speed_mps, device}`, the device only for a deployment).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Event {
    /// What.
    #[serde(rename = "name")]
    pub kind: EventKind,
    /// The device, for a deployment.
    #[serde(skip_serializing_if = "Option::is_none")]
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
    pub vertical_velocity_mps: f64,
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
    /// Distance across the launch plane, to the right of the heading (the drift under a
    /// canopy in every model, the flight's own in 6-DOF), m.
    pub crossrange_m: f64,
    /// Where the rocket points and how it turns (6-DOF only, off a canopy).
    pub attitude: Option<Attitude>,
}

/// A rigid rocket's attitude and turning at one instant (6-DOF), as vectors: the angles the
/// methods give cost trigonometry, which a step does not need.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Attitude {
    /// The rocket's axis toward the nose (east, north, up), unit.
    pub axis: [f64; 3],
    /// The air's velocity relative to the rocket (east, north, up), m/s.
    pub air_velocity_mps: [f64; 3],
    /// The axis' turning rate (east, north, up), rad/s: the body's angular velocity without
    /// its spin.
    pub turn_rate_radps: [f64; 3],
    /// The body's spin about its axis, rad/s.
    pub roll_rate_radps: f64,
}

impl Attitude {
    /// The angle between the axis and the air the rocket meets, degrees; `None` in still air.
    ///
    /// ```
    /// let a = thrust_sim::Attitude { axis: [0.0, 0.0, 1.0], air_velocity_mps: [1.0, 0.0, 1.0], ..Default::default() };
    /// assert!((a.angle_of_attack_deg().unwrap() - 45.0).abs() < 1e-12);
    /// ```
    pub fn angle_of_attack_deg(&self) -> Option<f64> {
        let speed = norm(self.air_velocity_mps);
        let along = dot(self.axis, self.air_velocity_mps);
        (speed > 0.0).then(|| (along / speed).clamp(-1.0, 1.0).acos().to_degrees())
    }

    /// The axis' elevation above the horizon, degrees (90: straight up).
    pub fn pitch_deg(&self) -> f64 {
        self.axis[2].clamp(-1.0, 1.0).asin().to_degrees()
    }

    /// The axis' azimuth, clockwise from north, degrees in [0, 360).
    ///
    /// ```
    /// let east = thrust_sim::Attitude { axis: [1.0, 0.0, 0.0], ..Default::default() };
    /// assert!((east.yaw_deg() - 90.0).abs() < 1e-12);
    /// ```
    pub fn yaw_deg(&self) -> f64 {
        self.axis[0]
            .atan2(self.axis[1])
            .to_degrees()
            .rem_euclid(360.0)
    }

    /// How fast the elevation changes, degrees per second.
    pub fn pitch_rate_degps(&self) -> f64 {
        let [e, n, _] = self.axis;
        let horizontal = e.hypot(n);
        let rate = cross(self.turn_rate_radps, self.axis);
        if horizontal == 0.0 {
            // Straight up, any turn lowers the nose.
            return -rate[0].hypot(rate[1]).to_degrees();
        }
        (rate[2] / horizontal).to_degrees()
    }

    /// How fast the azimuth changes, degrees per second (0 while the axis is vertical).
    pub fn yaw_rate_degps(&self) -> f64 {
        let [e, n, _] = self.axis;
        let horizontal_sq = e * e + n * n;
        if horizontal_sq == 0.0 {
            return 0.0;
        }
        let rate = cross(self.turn_rate_radps, self.axis);
        ((n * rate[0] - e * rate[1]) / horizontal_sq).to_degrees()
    }

    /// The spin about the axis, degrees per second.
    pub fn roll_rate_degps(&self) -> f64 {
        self.roll_rate_radps.to_degrees()
    }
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
    /// The flight was stopped at its deadline ([`Settings::deadline`]).
    #[error("the flight was stopped: it took longer than its time limit")]
    OutOfTime,
    /// An input that cannot be flown.
    #[error("{0}")]
    Input(String),
}

/// A spent stage flown on its own from separation (3-DOF).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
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

/// A flown flight: summary figures, events and (when recorded) every step. Serialised
/// without the step counts and the samples (the figures of `thrust sim --format json`).
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize)]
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
    /// Highest angle of attack from rail exit to apogee while the air speed exceeds 10 m/s
    /// (6-DOF; `None` for the point-mass models), degrees.
    pub max_angle_of_attack_deg: Option<f64>,
    /// Where apogee was: along the launch heading and across it to the right, m.
    pub apogee_downrange_m: f64,
    /// See [`Flight::apogee_downrange_m`].
    pub apogee_crossrange_m: f64,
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
    #[serde(skip)]
    pub stats: StepStats,
    /// Every accepted step and event (when `record` was set).
    #[serde(skip)]
    pub samples: Vec<Sample>,
    /// Spent stages flown on from their separation (3-DOF).
    pub stages: Vec<StageFlight>,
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

impl Flight {
    /// The recorded flight at a fixed interval from lift-off, plus a row at every event:
    /// altitude and velocity by cubic Hermite interpolation between steps, the rest linear.
    /// Empty unless the flight was flown with `record`.
    ///
    /// A capsule thrown up at 16.2 m/s on the Moon (no air, g = 1.62 m/s²) is at
    /// h = v₀t − g t²/2, which cubic Hermite pieces reproduce exactly; apogee gets its row:
    ///
    /// ```
    /// use thrust_sim::*;
    /// let capsule = Stage { name: "capsule".into(),
    ///     airframe: Vehicle { dry_mass_kg: 10.0, reference_area_m2: 0.1, ..Vehicle::default() },
    ///     propulsion: StagePropulsion::Unpowered, ignition_delay_s: 0.0, separation_delay_s: 0.0, separates_at_apogee: false };
    /// let moon = Environment { body: Body::MOON, gravity: GravityModel::Constant,
    ///     atmosphere: Atmosphere::Vacuum, site_altitude_m: 0.0, wind_mps: 0.0, wind_from_deg: 0.0 };
    /// let launch = Launch { guided_length_m: 0.0, elevation_deg: 90.0, heading_deg: 0.0, hold_down_s: 0.0 };
    /// let settings = Settings { record: true, ..Settings::default() };
    /// let start = PlanarState { vertical_velocity_mps: 16.2, ..PlanarState::default() };
    /// let flight = fly_planar_from(&[capsule], Guidance::GravityTurn, &moon, &launch, &settings, 0.0, start)?;
    /// let rows = flight.resample(0.25);
    /// let at = |t: f64| rows.iter().find(|s| (s.t_s - t).abs() < 1e-9).map(|s| s.altitude_m);
    /// for t in [1.0, 4.5, 13.25] {
    ///     let exact = 16.2 * t - 0.5 * 1.62 * t * t;
    ///     assert!((at(t).unwrap() - exact).abs() < 1e-6, "{t} s");
    /// }
    /// assert!((at(10.0).unwrap() - 81.0).abs() < 1e-6); // apogee, v₀²/2g
    /// assert!(rows.len() > 80 && rows.windows(2).all(|w| w[0].t_s < w[1].t_s));
    /// assert!(Flight { samples: vec![], ..flight }.resample(0.01).is_empty());
    /// # Ok::<(), SimError>(())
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
                a.vertical_velocity_mps,
                b.vertical_velocity_mps,
                t,
            ),
            vertical_velocity_mps: hermite(
                a.t_s,
                b.t_s,
                a.vertical_velocity_mps,
                b.vertical_velocity_mps,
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
            crossrange_m: lerp(a.crossrange_m, b.crossrange_m),
            horizontal_velocity_mps: lerp(a.horizontal_velocity_mps, b.horizontal_velocity_mps),
            attitude: a.attitude.zip(b.attitude).map(|(x, y)| {
                let lerp3 = |p: [f64; 3], q: [f64; 3]| {
                    [lerp(p[0], q[0]), lerp(p[1], q[1]), lerp(p[2], q[2])]
                };
                let axis = lerp3(x.axis, y.axis);
                let length = norm(axis);
                Attitude {
                    axis: if length > 0.0 {
                        scale(axis, 1.0 / length)
                    } else {
                        x.axis
                    },
                    air_velocity_mps: lerp3(x.air_velocity_mps, y.air_velocity_mps),
                    turn_rate_radps: lerp3(x.turn_rate_radps, y.turn_rate_radps),
                    roll_rate_radps: lerp(x.roll_rate_radps, y.roll_rate_radps),
                }
            }),
        })
    }
}
