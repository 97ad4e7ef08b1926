//! The one flight engine: every model (1-DOF vertical, 3-DOF planar, and any later one)
//! supplies its state, its derivative and its structural events through [`Dynamics`]; the
//! engine does the rest once — lift-off, the stepper and its breakpoints, the watched
//! crossings (rail exit, the speed and dynamic-pressure maxima, apogee, altitude marks,
//! altitude deployments, landing), running maxima, recovery devices, drift under a canopy,
//! recording and the assembly of the [`Flight`].

pub(crate) use crate::descent::canopy_descent_mps;
pub use crate::descent::{SteadyFall, terminal_speed_mps};
use crate::descent::{apogee_changes_nothing, devices_wait_below, fall_steadily};
use crate::environment::gravity_mps2;
use crate::flight::{
    Environment, Event, EventKind, Flight, Launch, Sample, Settings, SimError, Stop,
    flight_path_deg, specific_energy_jpkg,
};
use crate::impulse_frame::{Burn, Framed, minus, plus};
use crate::integrator::{Breakpoints, Control, StepStats, Stepped, Stepper};
pub use crate::pad::fly_from_pad;
use crate::vehicle::{Deploy, RecoveryDevice};

/// What the engine reads off any model's state: position and velocity in the launch plane.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics {
    /// Distance along the surface in the launch plane, m.
    pub downrange_m: f64,
    /// Height above the site, m.
    pub altitude_m: f64,
    /// Horizontal velocity in the launch plane, m/s.
    pub horizontal_velocity_mps: f64,
    /// Vertical velocity (up positive), m/s.
    pub vertical_velocity_mps: f64,
    /// Distance across the launch plane, to the right of the heading (6-DOF; 0 otherwise), m.
    pub crossrange_m: f64,
    /// Velocity across the launch plane (6-DOF; 0 otherwise), m/s.
    pub crossrange_velocity_mps: f64,
}

impl Kinematics {
    /// The speed, m/s.
    pub fn speed_mps(&self) -> f64 {
        // Not `hypot`: no overflow can occur at these magnitudes, and it is several times
        // slower on the hot path.
        (self.horizontal_velocity_mps * self.horizontal_velocity_mps
            + self.vertical_velocity_mps * self.vertical_velocity_mps
            + self.crossrange_velocity_mps * self.crossrange_velocity_mps)
            .sqrt()
    }
}

/// What has happened to the vehicle that changes its forces, kept by the engine.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Mode {
    /// Bit i: recovery device i (the model's numbering) is open.
    pub deployed: u64,
    /// Still guided by the rail.
    pub on_rail: bool,
    /// (time, height) of apogee once passed; until then the ground holds the rocket up.
    pub apogee: Option<(f64, f64)>,
}

impl Mode {
    /// True while recovery device `index` is open.
    pub fn is_deployed(&self, index: usize) -> bool {
        self.deployed & (1 << index) != 0
    }
}

/// A model's derivative at one instant, with the quantities reported for it.
#[derive(Debug, Clone, Copy)]
pub struct Evaluation<S> {
    /// d(state)/dt.
    pub derivative: S,
    /// The state and its forces as reported.
    pub sample: Sample,
}

/// A flight model: its state, its derivative and what happens at its breakpoints. The
/// engine owns time, the stepper, the [`Mode`], the crossings and the bookkeeping.
pub trait Dynamics<const N: usize> {
    /// The model's state, by name; the stepper works on its `[f64; N]` form.
    type State: Copy + From<[f64; N]> + Into<[f64; N]>;

    /// Position and velocity in the launch plane.
    fn kinematics(&self, y: &Self::State) -> Kinematics;

    /// The derivative at (t, y) under `mode`, with thrust taken at `thrust_time_s` (a step
    /// at a discontinuity sees the side it lies on).
    fn evaluate(
        &self,
        mode: &Mode,
        t: f64,
        y: &Self::State,
        thrust_time_s: f64,
    ) -> Evaluation<Self::State>;

    /// d|v|/dt given the derivative `f`: its fall through zero while climbing is a speed
    /// maximum; also the acceleration whose maximum is reported.
    fn speed_rate(&self, y: &Self::State, f: &Self::State) -> f64;

    /// dq/dt (q = ½ρv²) given the derivative `f`: a dynamic-pressure maximum.
    fn q_rate(&self, y: &Self::State, f: &Self::State) -> f64;

    /// Distance travelled along the rail, m.
    fn rail_distance_m(&self, y: &Self::State) -> f64;

    /// Instants where the forces change abruptly: each ends a step exactly.
    fn breakpoints(&self) -> Vec<f64>;

    /// The recovery devices flying now, with their indices (at most 64).
    fn devices(&self) -> impl Iterator<Item = (usize, &RecoveryDevice)>;

    /// What happens at breakpoint `t` (burnout, ejection, separation, ignition). Returns
    /// true when the vehicle itself changed (a stage dropped).
    fn at_breakpoint(&mut self, t: f64, y: &Self::State, happenings: &mut Happenings) -> bool;

    /// What happens at apogee besides the engine's own (a payload released there), before
    /// the devices that open at apogee do. Returns true when the vehicle itself changed.
    fn at_apogee(&mut self, _t: f64, _y: &Self::State, _happenings: &mut Happenings) -> bool {
        false
    }

    /// True when [`Dynamics::at_apogee`] would change something at the next apogee.
    fn acts_at_apogee(&self) -> bool {
        false
    }

    /// When powered flight ends, s.
    fn final_burnout_s(&self) -> f64;

    /// Drift velocity under a canopy that the state does not carry: (along the launch
    /// heading, across it to the right), m/s.
    fn drift_mps(&self, y: &Self::State) -> (f64, f64);

    /// Heights above sea level whose crossing on the way up is an event.
    fn altitude_marks(&self) -> &[(EventKind, f64)] {
        &[]
    }

    /// False when leaving the rail changes the equations of motion.
    fn rail_exit_keeps_forces(&self) -> bool {
        false
    }

    /// The label of the first ignition event (the stage's name when there are several).
    fn ignition_label(&self) -> Option<String> {
        None
    }

    /// Lift-off search: the instants bracketing the thrust curve on the pad.
    fn pad_times(&self) -> Vec<f64>;

    /// Thrust (N) and mass (kg) on the pad at `t`.
    fn pad_thrust_and_mass_kg(&self, t: f64) -> (f64, f64);

    /// The sine of the rail's elevation (the part of the weight along the rail).
    fn rail_sine(&self) -> f64;

    /// Brings an accepted step's state back onto its constraints (a quaternion to unit
    /// length); the default leaves it as it is.
    fn project(&self, _y: &mut Self::State) {}

    /// True when the forces are continuous through breakpoint `t` (a thrust curve's point
    /// where it only bends): the step ending there hands its last derivative to the next.
    /// The default says no.
    fn continuous_at(&self, _t: f64) -> bool {
        false
    }

    /// Breakpoints where the thrust only bends, a piecewise-linear curve's points (each one
    /// where [`Dynamics::continuous_at`] holds): in the impulse frame
    /// ([`Settings::impulse_frame`]) a step may cross them. The default has none.
    fn kinks(&self) -> Vec<f64> {
        Vec::new()
    }

    /// The thrust's acceleration (thrust over mass) of what flies now at `t`, as a function
    /// of time alone (at ambient pressure `pressure_pa`), m/s²: the impulse frame's table.
    fn thrust_acceleration_mps2(&self, _t: f64, _pressure_pa: f64) -> f64 {
        0.0
    }

    /// The thrust's direction at state `y` (its derivative `f`) under `mode` at `t`, as
    /// state-space vectors: its unit vector in the position components, in the velocity
    /// components, and the rates both turn at. `None` (the default): no impulse frame for
    /// this model.
    fn thrust_push(
        &self,
        _mode: &Mode,
        _t: f64,
        _y: &Self::State,
        _f: &Self::State,
    ) -> Option<[Self::State; 4]> {
        None
    }

    /// The steady fall at `altitude_m` above the site under `mode` once the motor is spent:
    /// `None` for a model that has none (the default; the engine then steps the descent).
    fn steady_fall(&self, _mode: &Mode, _t: f64, _altitude_m: f64) -> Option<SteadyFall> {
        None
    }

    /// `y` moved to `altitude_m`, falling as `fall` says; its horizontal position is kept
    /// (the engine adds the drift on the way down to the track's).
    fn settled(&self, y: &Self::State, _altitude_m: f64, _fall: &SteadyFall) -> Self::State {
        *y
    }

    /// The state on the pad (all zeros unless the model carries an attitude).
    fn initial_state(&self) -> Self::State {
        Self::State::from([0.0; N])
    }
}

/// What a breakpoint or a crossing changes: events, the mode, deployments.
pub struct Happenings<'a> {
    mode: &'a mut Mode,
    events: &'a mut Vec<Event>,
    canopy_open: &'a mut bool,
    ejection_time_s: &'a mut Option<f64>,
    /// Devices triggered that open later (their lag): (when, index).
    pending: &'a mut Vec<(f64, usize)>,
    t: f64,
    kinematics: Kinematics,
}

impl Happenings<'_> {
    /// The mode as it stands.
    pub fn mode(&mut self) -> &mut Mode {
        self.mode
    }

    /// Records an event now.
    pub fn event(&mut self, kind: EventKind, device: Option<String>) {
        self.events
            .push(event_at(kind, device, self.t, &self.kinematics));
    }

    /// An ejection charge fires now.
    pub fn eject(&mut self, label: Option<String>) {
        *self.ejection_time_s = Some(self.t);
        self.event(EventKind::Ejection, label);
    }

    /// Opens every closed device of `devices` for which `opens` holds, in order.
    pub fn open<'d>(
        &mut self,
        devices: impl Iterator<Item = (usize, &'d RecoveryDevice)>,
        opens: impl Fn(usize, &RecoveryDevice) -> bool,
    ) {
        for (index, device) in devices {
            let waiting = self.pending.iter().any(|&(_, i)| i == index);
            if !self.mode.is_deployed(index) && !waiting && opens(index, device) {
                if device.lag_s > 0.0 {
                    self.pending.push((self.t + device.lag_s, index));
                } else {
                    self.deploy(index, &device.name);
                }
            }
        }
    }

    fn deploy(&mut self, index: usize, name: &str) {
        self.mode.deployed |= 1 << index;
        *self.canopy_open = true;
        self.event(EventKind::Deployment, Some(name.to_string()));
    }

    /// Opens the devices whose lag ends at or before now.
    fn open_due<'d>(&mut self, devices: impl Iterator<Item = (usize, &'d RecoveryDevice)>) {
        let now = self.t;
        let due = |&(at, _): &(f64, usize)| at <= now + 1e-12 * now.abs().max(1.0);
        if !self.pending.iter().any(due) {
            return;
        }
        for (index, device) in devices {
            if self.pending.iter().any(|p| p.1 == index && due(p)) {
                self.pending.retain(|p| p.1 != index);
                self.deploy(index, &device.name);
            }
        }
    }
}

pub(crate) fn event_at(kind: EventKind, device: Option<String>, t: f64, k: &Kinematics) -> Event {
    Event {
        kind,
        device,
        time_s: t,
        altitude_m: k.altitude_m,
        speed_mps: k.speed_mps(),
    }
}

/// A state event watched inside each step.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Crossing {
    RailExit,
    Apogee,
    /// d|v|/dt falls through zero while climbing.
    SpeedPeak,
    /// dq/dt falls through zero while climbing.
    QPeak,
    /// An altitude mark of the model, by index.
    Mark(usize),
    Deploy(usize),
    Landing,
}

/// A model under a fixed mode, as the stepper sees it during one step.
struct Frozen<'a, D, const N: usize> {
    model: &'a D,
    mode: Mode,
    guided_length_m: f64,
    site_altitude_m: f64,
    /// The apogee changes nothing but itself (see [`apogee_changes_nothing`]): with
    /// interpolated events a step passes it, as it passes a peak, unless the step's end is
    /// on the ground or below a device's opening height.
    apogee_passes: bool,
}

impl<'a, const N: usize, D: Dynamics<N>> Frozen<'a, D, N> {
    fn derivative_over(&self, t: f64, y: &D::State, bounds: (f64, f64)) -> D::State {
        let inset = 1e-9 * (bounds.1 - bounds.0);
        self.model
            .evaluate(
                &self.mode,
                t,
                y,
                t.clamp(bounds.0 + inset, bounds.1 - inset),
            )
            .derivative
    }

    fn device(&self, index: usize) -> Option<&'a RecoveryDevice> {
        let model: &'a D = self.model;
        model.devices().find(|(i, _)| *i == index).map(|(_, d)| d)
    }
}

impl<const N: usize, D: Dynamics<N>> Stepped<N> for Frozen<'_, D, N> {
    type Event = Crossing;

    fn derivative(&self, t: f64, y: &[f64; N], bounds: (f64, f64)) -> [f64; N] {
        self.derivative_over(t, &D::State::from(*y), bounds).into()
    }

    fn event_value(
        &self,
        crossing: Crossing,
        t: f64,
        y: &[f64; N],
        f: Option<&[f64; N]>,
        bounds: (f64, f64),
    ) -> f64 {
        let state = D::State::from(*y);
        let known = |f: Option<&[f64; N]>| match f {
            Some(f) => D::State::from(*f),
            None => self.derivative_over(t, &state, bounds),
        };
        let k = || self.model.kinematics(&state);
        match crossing {
            Crossing::RailExit => self.model.rail_distance_m(&state) - self.guided_length_m,
            Crossing::Apogee => k().vertical_velocity_mps,
            Crossing::SpeedPeak => self.model.speed_rate(&state, &known(f)),
            Crossing::QPeak => self.model.q_rate(&state, &known(f)),
            Crossing::Mark(i) => {
                let height = self.model.altitude_marks().get(i).map_or(0.0, |m| m.1);
                self.site_altitude_m + k().altitude_m - height
            }
            Crossing::Deploy(index) => self
                .device(index)
                .and_then(|d| {
                    let k = k();
                    d.deploy.margin(k.altitude_m, k.vertical_velocity_mps)
                })
                .unwrap_or(1.0),
            Crossing::Landing => k().altitude_m,
        }
    }

    fn rising(&self, crossing: Crossing) -> bool {
        matches!(crossing, Crossing::RailExit | Crossing::Mark(_))
    }

    fn ends_step(&self, crossing: Crossing) -> bool {
        // A peak is only read off; nothing in the forces changes there.
        match crossing {
            Crossing::SpeedPeak | Crossing::QPeak => false,
            Crossing::Apogee => !self.apogee_passes,
            _ => true,
        }
    }

    fn may_pass(&self, crossing: Crossing, _t: f64, y: &[f64; N], _bounds: (f64, f64)) -> bool {
        if crossing != Crossing::Apogee {
            return true;
        }
        // The landing and the devices are watched only after apogee: passed, it must leave
        // them ahead.
        let end = self.model.kinematics(&D::State::from(*y)).altitude_m;
        end > 0.0 && devices_wait_below(self.model, &self.mode, end)
    }
}

/// One body flown from its start to its end.
#[derive(Debug, Clone, Default)]
pub struct Track {
    /// Events in the order they happened.
    pub events: Vec<Event>,
    /// Recorded samples.
    pub samples: Vec<Sample>,
    /// Step counts.
    pub stats: StepStats,
    /// (time, height) of apogee.
    pub apogee: Option<(f64, f64)>,
    /// (time, speed) at landing.
    pub landing: Option<(f64, f64)>,
    /// Time and position at the end.
    pub end: (f64, Kinematics),
    /// (speed, time, height) at the highest speed before apogee.
    pub max_speed: (f64, f64, f64),
    /// (q, time, height) at the highest dynamic pressure before apogee.
    pub max_q: (f64, f64, f64),
    /// Highest acceleration before apogee, m/s².
    pub max_acceleration_mps2: f64,
    /// Highest Mach before apogee.
    pub max_mach: Option<f64>,
    /// Highest descent speed, m/s.
    pub max_descent_mps: Option<f64>,
    /// Speed leaving the rail, m/s.
    pub rail_exit_speed_mps: Option<f64>,
    /// Drift under a canopy (along the heading, across it), m.
    pub drift_m: (f64, f64),
    /// The last ejection, s.
    pub ejection_time_s: Option<f64>,
    /// The state at the final burnout.
    pub burnout: Option<Kinematics>,
    /// Highest angle of attack (6-DOF), degrees.
    pub max_angle_of_attack_deg: Option<f64>,
    /// (downrange, crossrange) at apogee, m.
    pub apogee_position_m: (f64, f64),
}

/// What every flight is flown in and with.
#[derive(Debug, Clone, Copy)]
pub struct Conditions<'a> {
    /// The air, gravity and wind.
    pub environment: &'a Environment,
    /// The rail.
    pub launch: &'a Launch,
    /// The integrator and when to stop.
    pub settings: &'a Settings,
}

/// The first step after a canopy opens, as a fraction of its fall's settling time v/g.
const STEP_PER_SETTLING: f64 = 0.3;

/// The first step of a run that starts coasting with a coast method of its own (Monte
/// Carlo's), as a fraction of the time v/g in which gravity would take its speed away. A
/// booster flown on after separation at 0.1: 43 → 25 evaluations (0.005 s, 0.025 s,
/// 0.125 s... before).
const FIRST_COAST_STEP_PER_SPEED: f64 = 0.1;

/// Flies `model` from (t0, y0) under `mode` to landing (or apogee, per `settings.stop`). At
/// the time guard: an error when `strict`, else the track so far.
pub fn run<const N: usize, D: Dynamics<N>>(
    model: &mut D,
    mut mode: Mode,
    (t0, y0): (f64, D::State),
    conditions: &Conditions<'_>,
    strict: bool,
) -> Result<Track, SimError> {
    let Conditions {
        environment,
        launch,
        settings,
    } = *conditions;
    let mut breakpoints =
        Breakpoints::new(model.breakpoints().into_iter(), t0, settings.max_time_s);
    // In the impulse frame a curve's points where the thrust only bends end no step.
    let mut burn = Burn::new(
        if settings.impulse_frame && settings.method.is_adaptive() {
            model.kinks()
        } else {
            Vec::new()
        },
        &mut breakpoints,
    );
    let coasting = |t: f64| t >= model.final_burnout_s();
    let mut stepper = Stepper::<N, Crossing>::new(
        Control {
            method: match settings.coast_method {
                Some(coast) if coasting(t0) => coast,
                _ => settings.method,
            },
            tolerances: match settings.coast_tolerances {
                Some(coast) if coasting(t0) => coast,
                _ => (settings.rtol, settings.atol),
            },
            interpolated_events: settings.interpolated_events,
        },
        settings.dt_s,
    );
    let start = model.kinematics(&y0);
    if settings.coast_method.is_some() && coasting(t0) {
        // Coasting from the start (a stage flown on after separation): the first step is the
        // coast's own, not the one meant for lift-off.
        let altitude_asl_m = environment.site_altitude_m + start.altitude_m;
        let g = gravity_mps2(environment.body, environment.gravity, altitude_asl_m);
        stepper.try_step(FIRST_COAST_STEP_PER_SPEED * start.speed_mps() / g);
    }
    let mut track = Track {
        // Rail exit, burnout, ejection, apogee, a deployment, landing: room for most flights.
        events: Vec::with_capacity(8),
        max_speed: (0.0, t0, start.altitude_m),
        max_q: (0.0, t0, start.altitude_m),
        apogee: mode.apogee,
        ..Track::default()
    };
    let mut canopy_open = false;
    let mut pending: Vec<(f64, usize)> = Vec::new();
    // What a breakpoint, a crossing or the descent may change, at `t` in state `k`.
    macro_rules! happenings {
        ($t:expr, $k:expr) => {
            Happenings {
                mode: &mut mode,
                events: &mut track.events,
                canopy_open: &mut canopy_open,
                ejection_time_s: &mut track.ejection_time_s,
                pending: &mut pending,
                t: $t,
                kinematics: $k,
            }
        };
    }
    // The running maxima live in locals (registers) while stepping; the track gets them at
    // the end.
    let (mut max_speed, mut max_q) = (track.max_speed, track.max_q);
    let (mut max_acceleration, mut max_mach, mut max_descent) = (0.0f64, None::<f64>, None::<f64>);
    let (mut t, mut y) = (t0, y0);
    if settings.record {
        let sample = model.evaluate(&mode, t, &y, t).sample;
        track.samples.push(drifted(sample, track.drift_m));
    }
    if mode.apogee.is_none() && start.vertical_velocity_mps <= 0.0 && start.altitude_m > 0.0 {
        // Falling in the air from the start (a part released at its stack's apogee): its
        // apogee is now.
        (track.apogee, track.apogee_position_m) = apogee_at(t, &start);
        let mut happenings = happenings!(t, start);
        pass_apogee(model, &y, &mut happenings);
    }
    let site = environment.site_altitude_m;
    // What the frame's table takes the thrust at (a motor's does not depend on it).
    let site_pressure_pa = if burn.is_on() {
        environment.atmosphere.air(site).pressure_pa
    } else {
        0.0
    };
    let mark_count = model.altitude_marks().len();
    let mut steps: u32 = 0;
    loop {
        if track.landing.is_some() || (settings.stop == Stop::Apogee && mode.apogee.is_some()) {
            break;
        }
        steps = steps.wrapping_add(1);
        // The clock read every 256 steps: a few nanoseconds a step.
        if let Some(deadline) = settings.deadline
            && steps.is_multiple_of(256)
            && std::time::Instant::now() >= deadline
        {
            return Err(SimError::OutOfTime);
        }
        if t >= settings.max_time_s {
            if strict {
                return Err(SimError::DoesNotEnd {
                    max_time_s: settings.max_time_s,
                });
            }
            break;
        }
        if settings.steady_descent
            && !settings.record
            && canopy_open
            && pending.is_empty()
            && t >= model.final_burnout_s()
            && breakpoints.after(t) >= settings.max_time_s
            && let Some(fell) = fall_steadily(&*model, &mode, (t, &y), environment, settings)
        {
            t = fell.t;
            y = fell.y;
            track.drift_m.0 += fell.drift_m.0;
            track.drift_m.1 += fell.drift_m.1;
            raise(&mut max_descent, fell.max_speed_mps);
            // The stepper starts afresh from the new state.
            stepper.forget();
            if let Some((at, crest)) = fell.apogee {
                // Passed in the canopy's transient (only where it changes nothing else).
                (track.apogee, track.apogee_position_m) = apogee_at(at, &crest);
                reach_apogee(&mut happenings!(at, crest));
            }
            let k = model.kinematics(&y);
            let mut happenings = happenings!(t, k);
            match fell.opens {
                Some(index) => happenings.open(model.devices(), |i, _| i == index),
                None => {
                    track.landing = Some((t, k.speed_mps()));
                    happenings.event(EventKind::Landing, None);
                }
            }
            continue;
        }
        // A device's lag ends a step where it opens.
        let target = pending
            .iter()
            .map(|p| p.0)
            .filter(|&at| at > t)
            .fold(breakpoints.after(t), f64::min);
        let target = if burn.is_on() {
            burn.limit(t, target)
        } else {
            target
        };
        let here = model.kinematics(&y);
        let climbing = mode.apogee.is_none() && here.vertical_velocity_mps > 0.0;
        let apogee_passes = settings.interpolated_events
            && climbing
            && t >= model.final_burnout_s()
            && apogee_changes_nothing(&*model, &mode, &here, environment, settings);
        let marks = model.altitude_marks();
        let device_crossings = model
            .devices()
            .filter(|(index, device)| {
                mode.apogee.is_some()
                    && !mode.is_deployed(*index)
                    && matches!(device.deploy, Deploy::Altitude(_) | Deploy::Trigger { .. })
            })
            .map(|(index, _)| Crossing::Deploy(index));
        let watched = [
            Crossing::RailExit,
            Crossing::Apogee,
            Crossing::SpeedPeak,
            Crossing::QPeak,
        ]
        .into_iter()
        .chain((0..mark_count).map(Crossing::Mark))
        .chain([Crossing::Landing])
        .filter(|crossing| match *crossing {
            Crossing::RailExit => mode.on_rail,
            Crossing::Apogee => mode.apogee.is_none(),
            Crossing::SpeedPeak => climbing,
            Crossing::QPeak => climbing && settings.maxima,
            Crossing::Mark(i) => {
                climbing && marks.get(i).is_some_and(|m| site + here.altitude_m < m.1)
            }
            Crossing::Landing => mode.apogee.is_some(),
            Crossing::Deploy(_) => true,
        })
        .chain(device_crossings);
        let frozen = Frozen::<D, N> {
            model: &*model,
            mode,
            guided_length_m: launch.guided_length_m,
            site_altitude_m: site,
            apogee_passes,
        };
        let frame = if burn.is_on() && t < model.final_burnout_s() {
            // The step's first derivative, which the frame's turn is read from.
            let f = D::State::from(stepper.derivative_here(t, &y.into(), &frozen, (t, target)));
            model.thrust_push(&mode, t, &y, &f).map(|push| {
                burn.frame(t, model.final_burnout_s(), push.map(Into::into), |at| {
                    model.thrust_acceleration_mps2(at, site_pressure_pa)
                })
            })
        } else {
            None
        };
        if let Some(frame) = &frame {
            let start = frame.rate_at_start();
            stepper.map_kept(|f| minus(f, &start));
        }
        let framed = Framed {
            inner: &frozen,
            frame: frame.as_ref(),
        };
        let mut advanced = stepper.advance(t, &y.into(), target, &framed, watched);
        if let Some(frame) = &frame {
            for (_, at, state) in &mut advanced.passed {
                *state = plus(state, &frame.shift(*at, (t, advanced.t)).0);
            }
            // The step's end as the step saw it (the thrust's left-hand limit there).
            let (gamma, rate) = frame.shift(advanced.t, (t, advanced.t));
            advanced.y = plus(&advanced.y, &gamma);
            advanced.f_end = plus(&advanced.f_end, &rate);
            stepper.map_kept(|f| plus(f, &rate));
        }
        // The peaks and the apogee the step passed, read off its interpolant.
        for &(crossing, at, state) in &advanced.passed {
            let state = D::State::from(state);
            let k = model.kinematics(&state);
            match crossing {
                Crossing::Apogee => {
                    (track.apogee, track.apogee_position_m) = apogee_at(at, &k);
                    reach_apogee(&mut happenings!(at, k));
                }
                Crossing::SpeedPeak => {
                    raise_peak(&mut max_speed, (k.speed_mps(), at, k.altitude_m))
                }
                Crossing::QPeak => {
                    let peak = model.evaluate(&mode, at, &state, at).sample;
                    raise_peak(&mut max_q, (peak.dynamic_pressure_pa, at, k.altitude_m));
                    if let Some(mach) = peak.mach {
                        raise(&mut max_mach, mach);
                    }
                }
                _ => {}
            }
        }

        let earliest = advanced.event;
        let keeps = match earliest {
            Some(Crossing::SpeedPeak | Crossing::QPeak) => true,
            Some(Crossing::RailExit) => model.rail_exit_keeps_forces(),
            _ => false,
        };
        // An interpolated event's slope is the interpolant's, not the model's: not handed on.
        if keeps && !settings.interpolated_events {
            // Nothing in the forces changes there.
            stepper.keep(advanced.f_end);
        }
        let t_before = t;
        t = advanced.t;
        let mut next = D::State::from(advanced.y);
        model.project(&mut next);
        if canopy_open {
            // The trapezoid of the drift velocity met between the step's ends.
            let (a, b) = (model.drift_mps(&y), model.drift_mps(&next));
            let dt = t - t_before;
            track.drift_m.0 += 0.5 * (a.0 + b.0) * dt;
            track.drift_m.1 += 0.5 * (a.1 + b.1) * dt;
        }
        y = next;
        let k = model.kinematics(&y);
        // The full evaluation only where it is used: the ascent's maxima, or the recording.
        let now = ((mode.apogee.is_none() && settings.maxima) || settings.record)
            .then(|| model.evaluate(&mode, t, &y, t));
        if mode.apogee.is_none() {
            raise_peak(&mut max_speed, (k.speed_mps(), t, k.altitude_m));
        }
        if let (None, Some(now)) = (mode.apogee, &now) {
            raise_peak(
                &mut max_q,
                (now.sample.dynamic_pressure_pa, t, k.altitude_m),
            );
            max_acceleration = max_acceleration.max(model.speed_rate(&y, &now.derivative));
            if let Some(mach) = now.sample.mach {
                raise(&mut max_mach, mach);
            }
            // Off the rail, while the air speed counts (the dynamic pressure of 10 m/s).
            let air_speed = || {
                let rho = environment
                    .atmosphere
                    .air(site + k.altitude_m)
                    .density_kgpm3;
                if rho > 0.0 {
                    (2.0 * now.sample.dynamic_pressure_pa / rho).sqrt()
                } else {
                    0.0
                }
            };
            if let Some(angle) = now.sample.attitude.and_then(|a| a.angle_of_attack_deg())
                && !mode.on_rail
                && air_speed() > 10.0
            {
                raise(&mut track.max_angle_of_attack_deg, angle);
            }
        } else if k.vertical_velocity_mps < 0.0 {
            raise(&mut max_descent, k.speed_mps());
        }
        if let (true, Some(now)) = (settings.record, now) {
            track.samples.push(drifted(now.sample, track.drift_m));
        }
        let deployed_before = mode.deployed;
        let mut happenings = happenings!(t, k);
        let mut reshaped = false;
        match earliest {
            // Cutting the step there was the point: the maxima above saw the peak.
            Some(Crossing::SpeedPeak | Crossing::QPeak) => {}
            Some(Crossing::RailExit) => {
                happenings.mode.on_rail = false;
                track.rail_exit_speed_mps = Some(k.speed_mps());
                happenings.event(EventKind::RailExit, None);
            }
            Some(Crossing::Mark(i)) => {
                if let Some(&(kind, _)) = model.altitude_marks().get(i) {
                    happenings.event(kind, None);
                }
            }
            Some(Crossing::Apogee) => {
                (track.apogee, track.apogee_position_m) = apogee_at(t, &k);
                reshaped = pass_apogee(model, &y, &mut happenings);
            }
            Some(Crossing::Deploy(index)) => {
                happenings.open(model.devices(), |i, _| i == index);
            }
            Some(Crossing::Landing) => {
                track.landing = Some((t, k.speed_mps()));
                happenings.event(EventKind::Landing, None);
            }
            None => {
                if t == model.final_burnout_s() {
                    track.burnout = Some(k);
                    if let Some(coast) = settings.coast_method {
                        stepper.switch_to(coast);
                    }
                    if let Some(coast) = settings.coast_tolerances {
                        stepper.set_tolerances(coast);
                    }
                }
                reshaped = model.at_breakpoint(t, &y, &mut happenings);
                if !reshaped && model.continuous_at(t) {
                    stepper.keep(advanced.f_end);
                }
            }
        }
        happenings.open_due(model.devices());
        if mode.deployed != deployed_before
            && let Some(fall) = model.steady_fall(&mode, t, k.altitude_m)
        {
            // A canopy opened: the fall settles over about v/g (drag ∝ v²), a scale the step
            // before it knew nothing of.
            let g = gravity_mps2(environment.body, environment.gravity, site + k.altitude_m);
            stepper.try_step(STEP_PER_SETTLING * fall.descent_mps / g);
        }
        if reshaped {
            // What flies on has its own thrust over mass.
            burn.restack();
        }
        if settings.record && (mode.deployed != deployed_before || reshaped) {
            // A device opened or a stage dropped: the sample above is the left limit, this
            // the right one, so interpolation never spans the change.
            let sample = model.evaluate(&mode, t, &y, t).sample;
            track.samples.push(drifted(sample, track.drift_m));
        }
    }
    track.end = (t, model.kinematics(&y));
    track.stats = stepper.stats;
    (track.max_speed, track.max_q) = (max_speed, max_q);
    track.max_acceleration_mps2 = max_acceleration;
    (track.max_mach, track.max_descent_mps) = (max_mach, max_descent);
    Ok(track)
}

/// Apogee under `happenings`: the event, the model's own change, then the devices that open
/// there. Returns true when the vehicle changed.
fn pass_apogee<const N: usize, D: Dynamics<N>>(
    model: &mut D,
    y: &D::State,
    happenings: &mut Happenings,
) -> bool {
    reach_apogee(happenings);
    let k = happenings.kinematics;
    let reshaped = model.at_apogee(happenings.t, y, happenings);
    let (height, vertical) = (k.altitude_m, k.vertical_velocity_mps);
    happenings.open(model.devices(), |_, device| match device.deploy {
        Deploy::Apogee => true,
        Deploy::Ejection => false,
        rule => rule.margin(height, vertical).is_some_and(|m| m <= 0.0),
    });
    reshaped
}

/// `highest` becomes `value` if that is higher (or the first).
fn raise(highest: &mut Option<f64>, value: f64) {
    *highest = Some(highest.map_or(value, |h| h.max(value)));
}

/// `highest` (value, time, height) becomes `peak` if its value is higher.
fn raise_peak(highest: &mut (f64, f64, f64), peak: (f64, f64, f64)) {
    if peak.0 > highest.0 {
        *highest = peak;
    }
}

/// A [`Track`]'s apogee and its position (downrange, crossrange) for an apogee at `t`, the
/// body at `k`.
fn apogee_at(t: f64, k: &Kinematics) -> (Option<(f64, f64)>, (f64, f64)) {
    (Some((t, k.altitude_m)), (k.downrange_m, k.crossrange_m))
}

/// The apogee itself under `happenings`: the mode knows it, the event is recorded.
fn reach_apogee(happenings: &mut Happenings) {
    happenings.mode.apogee = Some((happenings.t, happenings.kinematics.altitude_m));
    happenings.event(EventKind::Apogee, None);
}

/// The integration settings every model needs.
pub fn check_settings(settings: &Settings) -> Result<(), SimError> {
    for (what, value) in [("step", settings.dt_s), ("time guard", settings.max_time_s)] {
        if value.is_nan() || value <= 0.0 {
            return Err(SimError::Input(format!(
                "the {what} must be above 0, not {value}"
            )));
        }
    }
    Ok(())
}

/// A recorded sample placed where the rocket is: the drift under a canopy so far (which the
/// point-mass models' states do not carry) added to its position.
fn drifted(mut sample: Sample, drift_m: (f64, f64)) -> Sample {
    sample.downrange_m += drift_m.0;
    sample.crossrange_m += drift_m.1;
    sample
}

/// The [`Flight`] of a track flown from `t0`, after the `opening` events (ignition,
/// lift-off), with powered flight ending at `burnout_s`.
pub fn assemble(
    mut track: Track,
    t0: f64,
    opening: Vec<Event>,
    burnout_s: f64,
    environment: &Environment,
) -> Flight {
    // The opening events, the track's and the two maxima, in one list sized once.
    let mut events = Vec::with_capacity(opening.len() + track.events.len() + 2);
    events.extend(opening);
    events.append(&mut track.events);
    let (apogee_time_s, apogee_m) = track
        .apogee
        .unwrap_or((track.end.0, track.end.1.altitude_m));
    push_maxima(&mut events, track.max_speed, track.max_q, environment);
    events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
    let landed = track.landing.is_some();
    let drift = if landed { track.drift_m } else { (0.0, 0.0) };
    let downrange_m = track.end.1.downrange_m + drift.0;
    let crossrange_m = track.end.1.crossrange_m + drift.1;
    let burnout = track.burnout;
    Flight {
        events,
        apogee_m,
        apogee_time_s,
        max_speed_mps: track.max_speed.0,
        max_acceleration_mps2: track.max_acceleration_mps2,
        max_mach: track.max_mach,
        max_angle_of_attack_deg: track.max_angle_of_attack_deg,
        apogee_downrange_m: track.apogee_position_m.0,
        apogee_crossrange_m: track.apogee_position_m.1,
        max_q_pa: track.max_q.0,
        max_q_time_s: track.max_q.1,
        liftoff_time_s: t0,
        burnout_time_s: burnout_s,
        burnout_altitude_m: burnout.map(|k| k.altitude_m),
        burnout_speed_mps: burnout.map(|k| k.speed_mps()),
        burnout_flight_path_deg: burnout
            .map(|k| flight_path_deg(k.horizontal_velocity_mps, k.vertical_velocity_mps)),
        specific_energy_jpkg: burnout.map(|k| {
            specific_energy_jpkg(
                environment.body,
                environment.site_altitude_m + k.altitude_m,
                k.speed_mps(),
            )
        }),
        rail_exit_speed_mps: track.rail_exit_speed_mps,
        optimal_delay_s: apogee_time_s - burnout_s,
        ejection_time_s: track.ejection_time_s,
        landing_time_s: track.landing.map(|l| l.0),
        landing_speed_mps: track.landing.map(|l| l.1),
        max_descent_speed_mps: track.max_descent_mps,
        downrange_m,
        crossrange_m,
        landing_distance_m: downrange_m.hypot(crossrange_m),
        stats: track.stats,
        samples: track.samples,
        stages: Vec::new(),
    }
}

/// Adds the `max_speed` and `max_q` events, from (value, time, altitude) of each maximum;
/// the speed at max-q is the air speed that gives that q there.
fn push_maxima(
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::environment::{Atmosphere, Body, GravityModel};

    /// A third model written against the trait alone: a ball thrown straight up in vacuum.
    struct Ball {
        g_mps2: f64,
    }

    #[derive(Debug, Clone, Copy)]
    struct BallState {
        height_m: f64,
        velocity_mps: f64,
    }

    impl From<[f64; 2]> for BallState {
        fn from([height_m, velocity_mps]: [f64; 2]) -> BallState {
            BallState {
                height_m,
                velocity_mps,
            }
        }
    }

    impl From<BallState> for [f64; 2] {
        fn from(y: BallState) -> [f64; 2] {
            [y.height_m, y.velocity_mps]
        }
    }

    impl Dynamics<2> for Ball {
        type State = BallState;
        fn kinematics(&self, y: &BallState) -> Kinematics {
            Kinematics {
                altitude_m: y.height_m,
                vertical_velocity_mps: y.velocity_mps,
                ..Kinematics::default()
            }
        }
        fn evaluate(&self, _: &Mode, t: f64, y: &BallState, _: f64) -> Evaluation<BallState> {
            Evaluation {
                derivative: BallState {
                    height_m: y.velocity_mps,
                    velocity_mps: -self.g_mps2,
                },
                sample: Sample {
                    t_s: t,
                    altitude_m: y.height_m,
                    vertical_velocity_mps: y.velocity_mps,
                    acceleration_mps2: -self.g_mps2,
                    mass_kg: 1.0,
                    thrust_n: 0.0,
                    drag_n: 0.0,
                    mach: None,
                    dynamic_pressure_pa: 0.0,
                    downrange_m: 0.0,
                    crossrange_m: 0.0,
                    horizontal_velocity_mps: 0.0,
                    attitude: None,
                },
            }
        }
        fn speed_rate(&self, _: &BallState, f: &BallState) -> f64 {
            f.velocity_mps
        }
        fn q_rate(&self, _: &BallState, _: &BallState) -> f64 {
            0.0
        }
        fn rail_distance_m(&self, y: &BallState) -> f64 {
            y.height_m
        }
        fn breakpoints(&self) -> Vec<f64> {
            Vec::new()
        }
        fn devices(&self) -> impl Iterator<Item = (usize, &RecoveryDevice)> {
            std::iter::empty()
        }
        fn at_breakpoint(&mut self, _: f64, _: &BallState, _: &mut Happenings) -> bool {
            false
        }
        fn final_burnout_s(&self) -> f64 {
            0.0
        }
        fn drift_mps(&self, _: &BallState) -> (f64, f64) {
            (0.0, 0.0)
        }
        fn pad_times(&self) -> Vec<f64> {
            Vec::new()
        }
        fn pad_thrust_and_mass_kg(&self, _: f64) -> (f64, f64) {
            (0.0, 1.0)
        }
        fn rail_sine(&self) -> f64 {
            1.0
        }
    }

    #[test]
    fn a_new_model_flies_on_the_engine_alone() {
        // Thrown up at 20 m/s under 9.8 m/s²: apogee v²/2g = 20.408 m at v/g = 2.0408 s,
        // back down at 2v/g with the speed it left with.
        let environment = Environment {
            body: Body::EARTH,
            gravity: GravityModel::Constant,
            atmosphere: Atmosphere::Vacuum,
            site_altitude_m: 0.0,
            wind_mps: 0.0,
            wind_from_deg: 0.0,
        };
        let launch = Launch {
            guided_length_m: 0.0,
            elevation_deg: 90.0,
            heading_deg: 0.0,
            hold_down_s: 0.0,
        };
        let settings = Settings::default();
        let conditions = Conditions {
            environment: &environment,
            launch: &launch,
            settings: &settings,
        };
        let start = BallState {
            height_m: 0.0,
            velocity_mps: 20.0,
        };
        let track = run(
            &mut Ball { g_mps2: 9.8 },
            Mode::default(),
            (0.0, start),
            &conditions,
            true,
        )
        .unwrap_or_default();
        let (g, v) = (9.8, 20.0);
        let apogee = track.apogee.unwrap_or_default();
        assert!((apogee.0 - v / g).abs() < 1e-9 && (apogee.1 - v * v / (2.0 * g)).abs() < 1e-9);
        let landing = track.landing.unwrap_or_default();
        assert!((landing.0 - 2.0 * v / g).abs() < 1e-9 && (landing.1 - v).abs() < 1e-9);
        let flight = assemble(track, 0.0, Vec::new(), 0.0, &environment);
        let names: Vec<&str> = flight.events.iter().map(|e| e.kind.name()).collect();
        assert_eq!(names, ["max_q", "max_speed", "apogee", "landing"]);
    }
}
