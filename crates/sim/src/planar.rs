//! Planar (3-DOF) point-mass flight over a round body (DESIGN §4): tilted rails, pitch
//! programmes and gravity turns, stacks of stages that separate, each spent stage flown on
//! to its own landing. The flight itself (events, recovery, maxima) is the engine's.
//!
//! The state is local Cartesian (x along the surface, h, horizontal speed u, vertical speed
//! w). The mass is not integrated: every stage's propellant flow is fixed by its motor curve
//! or by ṁ and its throttle schedule, so the mass is a known function of time, evaluated
//! exactly (a landing reserve is then exactly what is left at cut-off).

use crate::engine::{
    self, Dynamics, Evaluation, Happenings, Kinematics, Mode, SteadyFall, Track, canopy_descent_mps,
};
use crate::environment::gravity_mps2;
use crate::flight::{
    Environment, Event, EventKind, Flight, Launch, Sample, Settings, SimError, StageFlight,
    along_heading,
};
use crate::stage::{Guidance, Stage, StagePropulsion, Timeline, direction, timelines};
use crate::vehicle::{Deploy, RecoveryDevice};

const ALTITUDE_MARKS: [(EventKind, f64); 2] = [
    (EventKind::KarmanLine, 100_000.0),
    (EventKind::Altitude80Km, 80_000.0),
];

/// The 3-DOF state.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlanarState {
    /// Distance along the surface, m.
    pub downrange_m: f64,
    /// Height above the site, m.
    pub altitude_m: f64,
    /// Horizontal velocity in the plane, m/s.
    pub horizontal_velocity_mps: f64,
    /// Vertical velocity, m/s.
    pub vertical_velocity_mps: f64,
}

impl From<[f64; 4]> for PlanarState {
    fn from([x, h, u, w]: [f64; 4]) -> PlanarState {
        PlanarState {
            downrange_m: x,
            altitude_m: h,
            horizontal_velocity_mps: u,
            vertical_velocity_mps: w,
        }
    }
}

impl From<PlanarState> for [f64; 4] {
    fn from(y: PlanarState) -> [f64; 4] {
        [
            y.downrange_m,
            y.altitude_m,
            y.horizontal_velocity_mps,
            y.vertical_velocity_mps,
        ]
    }
}

/// The stages flying together: `low` (the lowest attached) up to, not including, `high`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stack {
    low: usize,
    high: usize,
}

/// A stage dropped from the stack, to be flown on alone.
struct Dropped {
    stage: usize,
    time_s: f64,
    state: PlanarState,
    mode: Mode,
}

struct Planar<'a> {
    stages: &'a [Stage],
    timelines: &'a [Timeline],
    /// First recovery-device index of each stage.
    device_offsets: &'a [usize],
    stack: Stack,
    environment: &'a Environment,
    guidance: Guidance,
    rail: (f64, f64),
    /// Constant wind (no sounding): in the plane and across it (to the right), m/s.
    wind_in_plane_mps: f64,
    wind_cross_mps: f64,
    heading_deg: f64,
    /// Body radius plus the site's altitude, m.
    site_radius_m: f64,
    /// The air pressure at the site (what the thrust on the pad is taken at), Pa.
    site_pressure_pa: f64,
    final_burnout_s: f64,
    /// After this instant nothing in the stack burns or drains: no thrust, and this mass (s,
    /// kg; see [`spent`]).
    spent: (f64, f64),
    dropped: Vec<Dropped>,
}

impl Planar<'_> {
    /// The thrust's unit direction in the plane: along the rail, else the pitch program's,
    /// else along the air velocity (`u_air`, `w_air`, its size `v_air`).
    fn thrust_direction(
        &self,
        on_rail: bool,
        t: f64,
        (u_air, w_air, v_air): (f64, f64, f64),
    ) -> (f64, f64) {
        if on_rail {
            return self.rail;
        }
        match self.guidance.pitch_deg(t) {
            Some(pitch) => direction(pitch),
            None if v_air > 0.0 => (u_air / v_air, w_air / v_air),
            None => self.rail,
        }
    }

    /// When the pitch program starts and ends its turn (a gravity turn has no such instants).
    fn turn_times(&self) -> Option<[f64; 2]> {
        match self.guidance {
            Guidance::PitchProgram { start_s, end_s, .. } => Some([start_s, end_s]),
            Guidance::GravityTurn => None,
        }
    }

    /// The wind at height `h` above the site: (in the launch plane, across it), m/s.
    fn wind_at(&self, h: f64) -> (f64, f64) {
        if self.environment.wind_varies() {
            along_heading(
                self.environment
                    .wind_east_north_mps(self.environment.site_altitude_m + h),
                self.heading_deg,
            )
        } else {
            (self.wind_in_plane_mps, self.wind_cross_mps)
        }
    }

    /// A stage's name for its events when there is more than one stage.
    fn stage_label(&self, j: usize) -> Option<String> {
        (self.stages.len() > 1).then(|| self.stages[j].name.clone())
    }

    fn stage_devices(&self, j: usize) -> impl Iterator<Item = (usize, &RecoveryDevice)> {
        let first = self.device_offsets[j];
        self.stages[j]
            .airframe
            .recovery
            .iter()
            .enumerate()
            .map(move |(k, device)| (first + k, device))
    }
}

impl Planar<'_> {
    /// The lowest stage leaves the stack at `t`, to be flown on from `mode`; its devices no
    /// longer count for the stack.
    fn drop_lowest(&mut self, t: f64, y: &PlanarState, mode: Mode, happenings: &mut Happenings) {
        let low = self.stack.low;
        self.dropped.push(Dropped {
            stage: low,
            time_s: t,
            state: *y,
            mode,
        });
        happenings.event(EventKind::StageSeparation, self.stage_label(low));
        self.stack.low += 1;
        self.spent = spent(self.stages, self.timelines, self.stack);
        let first = self.device_offsets[low];
        for k in 0..self.stages[low].airframe.recovery.len() {
            happenings.mode().deployed &= !(1 << (first + k));
        }
    }
}

impl Dynamics<4> for Planar<'_> {
    type State = PlanarState;

    fn kinematics(&self, y: &PlanarState) -> Kinematics {
        Kinematics {
            downrange_m: y.downrange_m,
            altitude_m: y.altitude_m,
            horizontal_velocity_mps: y.horizontal_velocity_mps,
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
        y: &PlanarState,
        thrust_time_s: f64,
    ) -> Evaluation<PlanarState> {
        let (x, h, u, w) = (
            y.downrange_m,
            y.altitude_m,
            y.horizontal_velocity_mps,
            y.vertical_velocity_mps,
        );
        let environment = self.environment;
        let altitude_asl = environment.site_altitude_m + h;
        let air = environment.atmosphere.air(altitude_asl);
        let g = gravity_mps2(environment.body, environment.gravity, altitude_asl);
        let r = self.site_radius_m + h;
        let (thrust, mass) = if thrust_time_s > self.spent.0 {
            (0.0, self.spent.1)
        } else {
            // The mass is continuous: taken where the thrust is (a step's end seen from
            // inside), the curve is looked up once.
            stack_thrust_and_mass_kg(
                self.stages,
                self.timelines,
                self.stack,
                thrust_time_s,
                air.pressure_pa,
            )
        };
        let (u_air, w_air) = (u - self.wind_at(h).0, w);
        let v_air = (u_air * u_air + w_air * w_air).sqrt();
        let mach = air.speed_of_sound_mps.map(|a| v_air / a);
        let bottom = &self.stages[self.stack.low];
        let drag_model = match &bottom.airframe.power_on_drag {
            Some(power_on) if thrust > 0.0 => power_on,
            _ => &bottom.airframe.drag,
        };
        let mut drag_area = drag_model.cd(mach) * bottom.airframe.reference_area_m2;
        if mode.deployed != 0 {
            for (index, device) in self.devices() {
                if mode.is_deployed(index) {
                    drag_area += device.drag_area_m2;
                }
            }
        }
        let q = 0.5 * air.density_kgpm3 * v_air * v_air;
        let drag = q * drag_area;
        // Until apogee the ground holds the rocket up (pad, rail).
        let held = mode.apogee.is_none() && h <= 0.0;
        let (mut du, mut dw);
        if mode.on_rail {
            let (c, s) = self.rail;
            let along = u * c + w * s;
            let mut a = (thrust - drag * along.signum()) / mass - g * s;
            if held && along <= 0.0 && a < 0.0 {
                a = 0.0;
            }
            du = a * c;
            dw = a * s;
        } else {
            let (tx, tz) = self.thrust_direction(false, t, (u_air, w_air, v_air));
            let (dx, dz) = if v_air > 0.0 {
                (-u_air / v_air, -w_air / v_air)
            } else {
                (0.0, 0.0)
            };
            du = (thrust * tx + drag * dx) / mass - u * w / r;
            dw = (thrust * tz + drag * dz) / mass - g + u * u / r;
            if held && w <= 0.0 && dw < 0.0 {
                dw = 0.0;
                du = 0.0;
            }
        }
        let (dx_dt, dh_dt) = if held && w < 0.0 {
            (0.0, 0.0)
        } else {
            (u * self.site_radius_m / r, w)
        };
        Evaluation {
            derivative: PlanarState::from([dx_dt, dh_dt, du, dw]),
            sample: Sample {
                t_s: t,
                altitude_m: h,
                vertical_velocity_mps: w,
                acceleration_mps2: dw,
                mass_kg: mass,
                thrust_n: thrust,
                drag_n: drag,
                mach,
                dynamic_pressure_pa: q,
                downrange_m: x,
                crossrange_m: 0.0,
                horizontal_velocity_mps: u,
                attitude: None,
            },
        }
    }

    fn speed_rate(&self, y: &PlanarState, f: &PlanarState) -> f64 {
        let (u, w) = (y.horizontal_velocity_mps, y.vertical_velocity_mps);
        let (du, dw) = (f.horizontal_velocity_mps, f.vertical_velocity_mps);
        let speed = (u * u + w * w).sqrt();
        if speed > 0.0 {
            (u * du + w * dw) / speed
        } else {
            du * self.rail.0 + dw * self.rail.1
        }
    }

    fn q_rate(&self, y: &PlanarState, f: &PlanarState) -> f64 {
        let (h, u, w) = (
            y.altitude_m,
            y.horizontal_velocity_mps,
            y.vertical_velocity_mps,
        );
        let (du, dw) = (f.horizontal_velocity_mps, f.vertical_velocity_mps);
        let (density, slope) = self
            .environment
            .atmosphere
            .density_and_slope(self.environment.site_altitude_m + h);
        let (u_air, w_air) = (u - self.wind_at(h).0, w);
        let v_air_squared = u_air * u_air + w_air * w_air;
        0.5 * slope * w * v_air_squared + density * (u_air * du + w_air * dw)
    }

    fn rail_distance_m(&self, y: &PlanarState) -> f64 {
        y.downrange_m * self.rail.0 + y.altitude_m * self.rail.1
    }

    fn breakpoints(&self) -> Vec<f64> {
        let turn = self.turn_times();
        let Stack { low, high } = self.stack;
        let mut times = Vec::with_capacity(
            (low..high)
                .map(|j| self.stages[j].breakpoint_count())
                .sum::<usize>()
                + turn.map_or(0, |turn| turn.len()),
        );
        for j in low..high {
            self.stages[j].push_breakpoints(&self.timelines[j], j + 1 < high, &mut times);
        }
        times.extend(turn.into_iter().flatten());
        times
    }

    fn devices(&self) -> impl Iterator<Item = (usize, &RecoveryDevice)> {
        (self.stack.low..self.stack.high).flat_map(move |j| self.stage_devices(j))
    }

    /// Ignition, burnout, cut-off, ejection and separation.
    fn at_breakpoint(&mut self, t: f64, y: &PlanarState, happenings: &mut Happenings) -> bool {
        let Stack { low, high } = self.stack;
        for j in low..high {
            let (stage, timeline) = (&self.stages[j], &self.timelines[j]);
            if j > 0 && t == timeline.ignition_s && timeline.powered {
                happenings.event(EventKind::Ignition, self.stage_label(j));
            }
            if t == timeline.burnout_s && timeline.powered {
                let kind = match stage.propulsion {
                    StagePropulsion::Liquid { .. } => EventKind::Meco,
                    _ => EventKind::Burnout,
                };
                happenings.event(kind, self.stage_label(j));
            }
            if Some(t) == timeline.ejection_s {
                happenings.eject(self.stage_label(j));
                happenings.open(self.stage_devices(j), |_, device| {
                    device.deploy == Deploy::Ejection
                });
            }
        }
        if !(low + 1 < high && t == self.timelines[low].separation_s) {
            return false;
        }
        let mode = *happenings.mode();
        self.drop_lowest(t, y, mode, happenings);
        // The next stage lighting at this instant was announced by the loop above.
        true
    }

    /// A payload released at apogee: the stage below it drops and falls on its own.
    fn at_apogee(&mut self, t: f64, y: &PlanarState, happenings: &mut Happenings) -> bool {
        if !self.acts_at_apogee() {
            return false;
        }
        // Its own flight passes apogee again at its start, opening its own devices there.
        let mode = Mode {
            apogee: None,
            ..*happenings.mode()
        };
        self.drop_lowest(t, y, mode, happenings);
        true
    }

    fn acts_at_apogee(&self) -> bool {
        let Stack { low, high } = self.stack;
        low + 1 < high && self.stages[low].separates_at_apogee
    }

    fn final_burnout_s(&self) -> f64 {
        self.final_burnout_s
    }

    fn drift_mps(&self, y: &PlanarState) -> (f64, f64) {
        // Downrange drift is in the state; only the cross wind is not.
        (0.0, self.wind_at(y.altitude_m).1)
    }

    fn continuous_at(&self, t: f64) -> bool {
        if self.turn_times().is_some_and(|turn| turn.contains(&t)) {
            return false;
        }
        let Stack { low, high } = self.stack;
        (low..high).all(|j| {
            let (stage, timeline) = (&self.stages[j], &self.timelines[j]);
            if timeline.event_times().any(|event| event == t) {
                return false;
            }
            match &stage.propulsion {
                StagePropulsion::Motors { propulsion, .. } => {
                    let tau = t - timeline.ignition_s;
                    tau <= 0.0 || tau >= propulsion.burnout_s() || propulsion.continuous_at(tau)
                }
                StagePropulsion::Liquid { .. } => t > timeline.burnout_s,
                StagePropulsion::Unpowered => true,
            }
        })
    }

    fn kinks(&self) -> Vec<f64> {
        let Stack { low, high } = self.stack;
        let mut events = Vec::with_capacity(4 * (high - low) + 2);
        for timeline in &self.timelines[low..high] {
            events.extend(timeline.event_times());
        }
        events.extend(self.turn_times().into_iter().flatten());
        let mut kinks =
            Vec::with_capacity((low..high).map(|j| self.stages[j].breakpoint_count()).sum());
        for j in low..high {
            self.stages[j].push_kinks(&self.timelines[j], &mut kinks);
        }
        kinks.retain(|t| !events.contains(t));
        kinks
    }

    fn thrust_acceleration_mps2(&self, t: f64, pressure_pa: f64) -> f64 {
        let (thrust, mass) =
            stack_thrust_and_mass_kg(self.stages, self.timelines, self.stack, t, pressure_pa);
        thrust / mass
    }

    fn thrust_push(
        &self,
        mode: &Mode,
        t: f64,
        y: &PlanarState,
        f: &PlanarState,
    ) -> Option<[PlanarState; 4]> {
        let u_air = y.horizontal_velocity_mps - self.wind_at(y.altitude_m).0;
        let w_air = y.vertical_velocity_mps;
        let v_air = (u_air * u_air + w_air * w_air).sqrt();
        let (c, s) = self.thrust_direction(mode.on_rail, t, (u_air, w_air, v_air));
        // Along the air velocity, the direction turns with the acceleration across it over
        // the speed (the wind's change with height left to the integrator).
        let along_air = !mode.on_rail && self.guidance.pitch_deg(t).is_none() && v_air > 0.0;
        let (dc, ds) = if along_air {
            let (du, dw) = (f.horizontal_velocity_mps, f.vertical_velocity_mps);
            let along = du * c + dw * s;
            ((du - along * c) / v_air, (dw - along * s) / v_air)
        } else {
            (0.0, 0.0)
        };
        Some([
            PlanarState::from([c, s, 0.0, 0.0]),
            PlanarState::from([0.0, 0.0, c, s]),
            PlanarState::from([dc, ds, 0.0, 0.0]),
            PlanarState::from([0.0, 0.0, dc, ds]),
        ])
    }

    fn steady_fall(&self, mode: &Mode, t: f64, altitude_m: f64) -> Option<SteadyFall> {
        let Stack { low, high } = self.stack;
        let mass: f64 = if t > self.spent.0 {
            self.spent.1
        } else {
            (low..high)
                .map(|j| self.stages[j].mass_kg(&self.timelines[j], t))
                .sum()
        };
        let canopies: f64 = self
            .devices()
            .filter(|(index, _)| mode.is_deployed(*index))
            .map(|(_, device)| device.drag_area_m2)
            .sum();
        let airframe = &self.stages[low].airframe;
        let descent_mps = canopy_descent_mps(
            self.environment,
            altitude_m,
            mass,
            (&airframe.drag, airframe.reference_area_m2),
            canopies,
        )?;
        Some(SteadyFall {
            descent_mps,
            drift_mps: self.wind_at(altitude_m),
        })
    }

    fn settled(&self, y: &PlanarState, altitude_m: f64, fall: &SteadyFall) -> PlanarState {
        PlanarState {
            downrange_m: y.downrange_m,
            altitude_m,
            horizontal_velocity_mps: fall.drift_mps.0,
            vertical_velocity_mps: -fall.descent_mps,
        }
    }

    fn altitude_marks(&self) -> &[(EventKind, f64)] {
        &ALTITUDE_MARKS
    }

    fn ignition_label(&self) -> Option<String> {
        self.stage_label(0)
    }

    fn pad_times(&self) -> Vec<f64> {
        let first = &self.timelines[0];
        let mut times: Vec<f64> = self.stages[0]
            .breakpoints(first, false)
            .into_iter()
            .filter(|&t| t <= first.burnout_s)
            .collect();
        times.sort_by(f64::total_cmp);
        times.dedup();
        times
    }

    fn pad_thrust_and_mass_kg(&self, t: f64) -> (f64, f64) {
        let everything = Stack {
            low: 0,
            high: self.stages.len(),
        };
        stack_thrust_and_mass_kg(
            self.stages,
            self.timelines,
            everything,
            t,
            self.site_pressure_pa,
        )
    }

    fn rail_sine(&self) -> f64 {
        self.rail.1
    }
}

/// What every flight of one stack shares: the stages' timetables and device numbering.
struct Plan {
    timelines: Vec<Timeline>,
    device_offsets: Vec<usize>,
}

impl Plan {
    fn new(stages: &[Stage], start_s: f64) -> Result<Plan, SimError> {
        if stages.is_empty() {
            return Err(SimError::Input("a vehicle needs at least one stage".into()));
        }
        let device_count: usize = stages.iter().map(|s| s.airframe.recovery.len()).sum();
        if device_count > 64 {
            return Err(SimError::Input("at most 64 recovery devices".into()));
        }
        for stage in stages {
            if stage.airframe.dry_mass_kg.is_nan() || stage.airframe.dry_mass_kg <= 0.0 {
                return Err(SimError::Input(format!(
                    "stage {}: the dry mass must be above 0",
                    stage.name
                )));
            }
        }
        let timelines = timelines(stages, start_s);
        let mut device_offsets = Vec::with_capacity(stages.len());
        let mut offset = 0;
        for stage in stages {
            device_offsets.push(offset);
            offset += stage.airframe.recovery.len();
        }
        Ok(Plan {
            timelines,
            device_offsets,
        })
    }

    fn model<'a>(
        &'a self,
        stages: &'a [Stage],
        stack: Stack,
        guidance: Guidance,
        environment: &'a Environment,
        launch: &Launch,
    ) -> Planar<'a> {
        let towards = (environment.wind_from_deg + 180.0 - launch.heading_deg).to_radians();
        Planar {
            stages,
            timelines: &self.timelines,
            device_offsets: &self.device_offsets,
            stack,
            environment,
            guidance,
            rail: direction(launch.elevation_deg),
            wind_in_plane_mps: environment.wind_mps * towards.cos(),
            wind_cross_mps: environment.wind_mps * towards.sin(),
            heading_deg: launch.heading_deg,
            site_radius_m: environment.body.radius_m + environment.site_altitude_m,
            site_pressure_pa: environment
                .atmosphere
                .air(environment.site_altitude_m)
                .pressure_pa,
            // A stage flown on alone after separation coasts from there: the stack's last
            // burnout is not its own.
            final_burnout_s: final_burnout_s(&self.timelines[stack.low..stack.high]),
            spent: spent(stages, &self.timelines, stack),
            dropped: Vec::new(),
        }
    }
}

/// The thrust (N) and mass (kg) of `stack` at `t`, the air's pressure `pressure_pa` there.
fn stack_thrust_and_mass_kg(
    stages: &[Stage],
    timelines: &[Timeline],
    Stack { low, high }: Stack,
    t: f64,
    pressure_pa: f64,
) -> (f64, f64) {
    let (mut thrust, mut mass) = (0.0, 0.0);
    for j in low..high {
        let (stage_thrust, stage_mass) =
            stages[j].thrust_and_mass_kg(&timelines[j], t, pressure_pa);
        mass += stage_mass;
        thrust += stage_thrust;
    }
    (thrust, mass)
}

/// The instant after which no stage of `stack` burns or drains any more (a motor's curve
/// ended and a hybrid's tank empty, a liquid engine cut off), s, and the stack's mass from
/// then on, kg: what a coasting evaluation takes without looking anything up.
fn spent(stages: &[Stage], timelines: &[Timeline], stack: Stack) -> (f64, f64) {
    let after_s = (stack.low..stack.high)
        .map(|j| match &stages[j].propulsion {
            StagePropulsion::Motors { propulsion, .. } => {
                timelines[j].ignition_s + propulsion.spent_s()
            }
            StagePropulsion::Liquid { .. } => timelines[j].burnout_s,
            StagePropulsion::Unpowered => f64::NEG_INFINITY,
        })
        // An instant that is no number never passes: no shortcut then.
        .map(|t| if t.is_nan() { f64::INFINITY } else { t })
        .fold(f64::NEG_INFINITY, f64::max);
    // Any instant past it gives the same values.
    let (_, mass_kg) =
        stack_thrust_and_mass_kg(stages, timelines, stack, after_s.max(0.0) + 1.0, 0.0);
    (after_s, mass_kg)
}

/// The last burnout among the powered stages of `timelines`, s (0 when none is powered).
fn final_burnout_s(timelines: &[Timeline]) -> f64 {
    timelines
        .iter()
        .filter(|t| t.powered)
        .map(|t| t.burnout_s)
        .fold(0.0, f64::max)
}

/// Flies a stack of stages in the vertical plane (3-DOF) from the launch rail to landing:
/// thrust along the rail, then along the pitch programme or the air-relative velocity;
/// spent stages drop at their separation time and fly on, each to its own landing.
///
/// ```
/// use thrust_sim::*;
/// let engine = LiquidEngine { mass_flow_kgps: 260.0, isp_sea_level_s: 285.0, isp_vacuum_s: 320.0, throttle: vec![] };
/// let stage = Stage {
///     name: "launcher".into(),
///     airframe: Vehicle { dry_mass_kg: 21_000.0, reference_area_m2: 3.8, drag: Drag::Constant(0.3), ..Vehicle::default() },
///     ignition_delay_s: 0.0, separation_delay_s: 0.0, separates_at_apogee: false,
///     propulsion: StagePropulsion::Liquid { engine, propellant_kg: 31_000.0, landing_reserve_kg: 0.0 },
/// };
/// let environment = Environment {
///     body: Body::EARTH, gravity: GravityModel::InverseSquare,
///     atmosphere: Atmosphere::Us1976 { temperature_offset_k: 0.0 },
///     site_altitude_m: 0.0, wind_mps: 0.0, wind_from_deg: 0.0,
/// };
/// let launch = Launch { guided_length_m: 0.0, elevation_deg: 90.0, heading_deg: 90.0, hold_down_s: 0.0 };
/// let turn = Guidance::PitchProgram { initial_deg: 90.0, start_s: 12.0, final_deg: 15.0, end_s: 140.0 };
/// let flight = fly_planar(&[stage], turn, &environment, &launch, &Settings::default())?;
/// assert!(flight.apogee_m > 50_000.0 && flight.downrange_m > 100_000.0);
/// assert!((flight.burnout_time_s - 31_000.0 / 260.0).abs() < 1e-6);
/// # Ok::<(), SimError>(())
/// ```
pub fn fly_planar(
    stages: &[Stage],
    guidance: Guidance,
    environment: &Environment,
    launch: &Launch,
    settings: &Settings,
) -> Result<Flight, SimError> {
    let plan = Plan::new(stages, 0.0)?;
    let everything = Stack {
        low: 0,
        high: stages.len(),
    };
    let mut model = plan.model(stages, everything, guidance, environment, launch);
    let flown = engine::fly_from_pad(&mut model, environment, launch, settings)?;
    let conditions = engine::Conditions {
        environment,
        launch,
        settings,
    };
    let dropped = std::mem::take(&mut model.dropped);
    finish(&plan, stages, guidance, &conditions, dropped, flown)
}

/// Flies a stack of stages in the plane from `start` at `start_s`, off the rail (a stage
/// that has separated, a coast, an orbit). The first stage lights its `ignition_delay_s`
/// after `start_s`. At the time guard the flight so far is returned (with no landing).
///
/// ```
/// use thrust_sim::*;
/// let capsule = Stage { name: "capsule".into(),
///     airframe: Vehicle { dry_mass_kg: 1000.0, reference_area_m2: 1.0, ..Vehicle::default() },
///     propulsion: StagePropulsion::Unpowered,
///     ignition_delay_s: 0.0, separation_delay_s: 0.0, separates_at_apogee: false };
/// let moon = Environment { body: Body::MOON, gravity: GravityModel::Constant, atmosphere: Atmosphere::Vacuum,
///     site_altitude_m: 0.0, wind_mps: 0.0, wind_from_deg: 0.0 };
/// let launch = Launch { guided_length_m: 0.0, elevation_deg: 90.0, heading_deg: 0.0, hold_down_s: 0.0 };
/// let start = PlanarState { vertical_velocity_mps: 16.2, ..PlanarState::default() };
/// let flight = fly_planar_from(&[capsule], Guidance::GravityTurn, &moon, &launch, &Settings::default(), 0.0, start)?;
/// assert!((flight.apogee_m - 16.2f64.powi(2) / (2.0 * 1.62)).abs() < 1e-6);
/// # Ok::<(), SimError>(())
/// ```
pub fn fly_planar_from(
    stages: &[Stage],
    guidance: Guidance,
    environment: &Environment,
    launch: &Launch,
    settings: &Settings,
    start_s: f64,
    start: PlanarState,
) -> Result<Flight, SimError> {
    let plan = Plan::new(stages, start_s)?;
    engine::check_settings(settings)?;
    let everything = Stack {
        low: 0,
        high: stages.len(),
    };
    let mut model = plan.model(stages, everything, guidance, environment, launch);
    let falling = start.vertical_velocity_mps <= 0.0 && start.altitude_m > 0.0;
    let mode = Mode {
        deployed: 0,
        on_rail: false,
        apogee: falling.then_some((start_s, start.altitude_m)),
    };
    let conditions = engine::Conditions {
        environment,
        launch,
        settings,
    };
    let track = engine::run(&mut model, mode, (start_s, start), &conditions, false)?;
    let dropped = std::mem::take(&mut model.dropped);
    finish(
        &plan,
        stages,
        guidance,
        &conditions,
        dropped,
        (track, start_s, Vec::new()),
    )
}

/// The flight's summary from the stack's track (flown from `t0` after the `opening`
/// events), with the spent stages flown on.
fn finish(
    plan: &Plan,
    stages: &[Stage],
    guidance: Guidance,
    conditions: &engine::Conditions<'_>,
    dropped: Vec<Dropped>,
    (track, t0, opening): (Track, f64, Vec<Event>),
) -> Result<Flight, SimError> {
    let (environment, launch) = (conditions.environment, conditions.launch);
    let burnout_s = final_burnout_s(&plan.timelines);
    let mut flight = engine::assemble(track, t0, opening, burnout_s, environment);
    for drop in dropped {
        let alone = Stack {
            low: drop.stage,
            high: drop.stage + 1,
        };
        let mut model = plan.model(stages, alone, guidance, environment, launch);
        let flown = engine::run(
            &mut model,
            drop.mode,
            (drop.time_s, drop.state),
            conditions,
            false,
        )?;
        flight.stats.accepted += flown.stats.accepted;
        flight.stats.rejected += flown.stats.rejected;
        flight.stats.evaluations += flown.stats.evaluations;
        // The drift under a canopy that the state does not carry (the steady descent's
        // along the heading too), as for the top stage.
        let (drift_along_m, crossrange_m) = if flown.landing.is_some() {
            flown.drift_m
        } else {
            (0.0, 0.0)
        };
        flight.stages.push(StageFlight {
            name: stages[drop.stage].name.clone(),
            separation_time_s: drop.time_s,
            apogee_m: flown.apogee.map_or(flown.end.1.altitude_m, |a| a.1),
            landing_time_s: flown.landing.map(|l| l.0),
            landing_speed_mps: flown.landing.map(|l| l.1),
            downrange_m: flown.end.1.downrange_m + drift_along_m,
            crossrange_m,
            events: flown.events,
        });
    }
    Ok(flight)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::{Drag, MassFlow, Propulsion, Vehicle};
    use thrust_interp::{AnyThrust, ModelKind};

    /// A stage on a triangle curve (10 N at 1 s, out at 2 s: 10 N·s) of `mass_flow`.
    fn stage(name: &str, mass_flow: MassFlow, ignition_delay_s: f64) -> Result<Stage, String> {
        let text = "X 24 70 0 0.3 0.4 T\n1 10\n2 0\n";
        let motor = thrust_parser::read_eng(text)
            .map_err(|e| e.to_string())?
            .remove(0)
            .value;
        let model = AnyThrust::new(&motor, ModelKind::Linear).map_err(|e| e.to_string())?;
        let airframe = Vehicle {
            dry_mass_kg: 0.5,
            reference_area_m2: 1e-3,
            drag: Drag::Constant(0.5),
            power_on_drag: None,
            recovery: Vec::new(),
        };
        let propulsion = Propulsion {
            motor,
            model,
            delay_s: None,
            mass_flow,
        };
        Ok(Stage {
            ignition_delay_s,
            ..Stage::single_owned(name, airframe, propulsion)
        })
    }

    #[test]
    fn past_the_spent_instant_a_stack_neither_pushes_nor_drains() -> Result<(), String> {
        // A hybrid booster whose tank drains until 3 s (its curve ends at 2 s), under an
        // upper stage lit 0.5 s after the booster's curve ends: 2.5 + 2 = 4.5 s.
        let hybrid = MassFlow::Hybrid {
            oxidizer_kg: 0.2,
            tank_time_s: 3.0,
            grain_kg: 0.1,
        };
        let stages = [
            stage("booster", hybrid, 0.0)?,
            stage("upper", MassFlow::Impulse, 0.5)?,
        ];
        let plan = Plan::new(&stages, 0.0).map_err(|e| e.to_string())?;
        let both = Stack { low: 0, high: 2 };
        let (after_s, mass_kg) = spent(&stages, &plan.timelines, both);
        assert_eq!(after_s, plan.timelines[1].ignition_s + 2.0);
        // Both spent: dry masses and motor cases, 2 · (0.5 + 0.4 − 0.3) kg.
        assert!((mass_kg - 1.2).abs() < 1e-12, "{mass_kg}");
        for t in [after_s + 1e-9, after_s + 1.0, after_s + 1e4] {
            let looked_up = stack_thrust_and_mass_kg(&stages, &plan.timelines, both, t, 1e5);
            assert_eq!(looked_up, (0.0, mass_kg), "at {t} s");
        }
        let burning = stack_thrust_and_mass_kg(&stages, &plan.timelines, both, after_s - 0.1, 1e5);
        assert!(burning.0 > 0.0 && burning.1 > mass_kg, "{burning:?}");
        // The booster alone is spent when its tank is empty, not at its curve's end.
        let booster = Stack { low: 0, high: 1 };
        let (booster_after_s, booster_kg) = spent(&stages, &plan.timelines, booster);
        assert_eq!(booster_after_s, 3.0);
        let draining = stack_thrust_and_mass_kg(&stages, &plan.timelines, booster, 2.5, 1e5);
        assert_eq!(draining.0, 0.0);
        assert!(draining.1 > booster_kg + 0.01, "{draining:?} {booster_kg}");
        Ok(())
    }
}
