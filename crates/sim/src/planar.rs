//! Planar (3-DOF) point-mass flight over a round body (DESIGN §4): tilted rails, pitch
//! programmes and gravity turns, liquid engines with altitude-dependent Isp and a throttle
//! schedule, clusters, and stages that separate and fly on to their own landing.
//!
//! The state is local Cartesian (x along the surface, h, horizontal speed u, vertical speed
//! w). The mass is not integrated: every stage's propellant flow is fixed by its motor curve
//! or by ṁ and its throttle schedule, so the mass is a known function of time, evaluated
//! exactly (a landing reserve is then exactly what is left at cut-off).

use crate::environment::{G0_MPS2, gravity_mps2};
use crate::flight::{
    Environment, Event, EventKind, Flight, Launch, Sample, Settings, SimError, StageFlight, Stop,
    along_heading, first_positive, flight_path_deg, peak_between, push_maxima,
    specific_energy_jpkg,
};
use crate::integrator::{Breakpoints, Control, StepStats, Stepper};
use crate::vehicle::{Deploy, Propulsion, RecoveryDevice, Vehicle};

/// Sea-level standard pressure p0 of the Isp law, Pa.
pub const STANDARD_PRESSURE_PA: f64 = 101_325.0;

const KARMAN_LINE_M: f64 = 100_000.0;
const ALTITUDE_80_KM_M: f64 = 80_000.0;

/// A liquid engine: mass flow, specific impulse at sea level and in vacuum, throttle.
#[derive(Debug, Clone, PartialEq)]
pub struct LiquidEngine {
    /// Mass flow at full throttle, kg/s.
    pub mass_flow_kgps: f64,
    /// Specific impulse at sea level (p = p0), s.
    pub isp_sea_level_s: f64,
    /// Specific impulse in vacuum, s.
    pub isp_vacuum_s: f64,
    /// `(time since ignition s, fraction)`, linear between points and held beyond the ends;
    /// empty for full throttle throughout. Scales thrust and mass flow together.
    pub throttle: Vec<(f64, f64)>,
}

impl LiquidEngine {
    /// Isp(p) = Isp_vac + (Isp_sl − Isp_vac)·p/p0, s.
    ///
    /// ```
    /// let engine = thrust_sim::LiquidEngine { mass_flow_kgps: 1.0, isp_sea_level_s: 285.0, isp_vacuum_s: 320.0, throttle: vec![] };
    /// assert_eq!(engine.isp_s(101_325.0), 285.0);
    /// assert_eq!(engine.isp_s(0.0), 320.0);
    /// ```
    pub fn isp_s(&self, pressure_pa: f64) -> f64 {
        self.isp_vacuum_s
            + (self.isp_sea_level_s - self.isp_vacuum_s) * pressure_pa / STANDARD_PRESSURE_PA
    }

    /// The throttle fraction at `time_s` after ignition.
    ///
    /// ```
    /// let engine = thrust_sim::LiquidEngine { mass_flow_kgps: 1.0, isp_sea_level_s: 300.0, isp_vacuum_s: 300.0, throttle: vec![(0.0, 1.0), (10.0, 0.5)] };
    /// assert_eq!(engine.throttle_at(5.0), 0.75);
    /// assert_eq!(engine.throttle_at(20.0), 0.5);
    /// ```
    pub fn throttle_at(&self, time_s: f64) -> f64 {
        let (Some(first), Some(last)) = (self.throttle.first(), self.throttle.last()) else {
            return 1.0;
        };
        if time_s <= first.0 {
            return first.1;
        }
        if time_s >= last.0 {
            return last.1;
        }
        let i = self
            .throttle
            .partition_point(|p| p.0 <= time_s)
            .saturating_sub(1);
        match (self.throttle.get(i), self.throttle.get(i + 1)) {
            (Some(a), Some(b)) if b.0 > a.0 => a.1 + (b.1 - a.1) * (time_s - a.0) / (b.0 - a.0),
            (_, Some(b)) => b.1,
            _ => last.1,
        }
    }

    /// ∫₀ᵗ throttle dt, s: exact for the piecewise-linear schedule.
    ///
    /// ```
    /// let engine = thrust_sim::LiquidEngine { mass_flow_kgps: 1.0, isp_sea_level_s: 300.0, isp_vacuum_s: 300.0, throttle: vec![(0.0, 1.0), (10.0, 0.5)] };
    /// assert_eq!(engine.throttle_integral_s(10.0), 7.5);
    /// assert_eq!(engine.throttle_integral_s(12.0), 8.5);
    /// ```
    pub fn throttle_integral_s(&self, time_s: f64) -> f64 {
        let t = time_s.max(0.0);
        let (Some(first), Some(last)) = (self.throttle.first(), self.throttle.last()) else {
            return t;
        };
        let mut total = first.1 * t.min(first.0.max(0.0));
        for pair in self.throttle.windows(2) {
            let (a, b) = (pair[0], pair[1]);
            let (low, high) = (a.0.max(0.0), b.0.min(t));
            if high > low && b.0 > a.0 {
                let at = |time: f64| a.1 + (b.1 - a.1) * (time - a.0) / (b.0 - a.0);
                total += 0.5 * (at(low) + at(high)) * (high - low);
            }
        }
        total + last.1 * (t - last.0.max(0.0)).max(0.0)
    }

    /// Thrust at `time_s` after ignition and ambient `pressure_pa`: throttle·ṁ·g0·Isp(p), N.
    pub fn thrust_n(&self, time_s: f64, pressure_pa: f64) -> f64 {
        self.throttle_at(time_s) * self.mass_flow_kgps * G0_MPS2 * self.isp_s(pressure_pa)
    }

    /// When `usable_kg` of propellant is spent, s after ignition; or the end of the
    /// schedule if it throttles to zero first.
    ///
    /// ```
    /// let engine = thrust_sim::LiquidEngine { mass_flow_kgps: 260.0, isp_sea_level_s: 285.0, isp_vacuum_s: 320.0, throttle: vec![] };
    /// assert!((engine.burn_time_s(31_000.0) - 31_000.0 / 260.0).abs() < 1e-9);
    /// ```
    pub fn burn_time_s(&self, usable_kg: f64) -> f64 {
        let needed = usable_kg / self.mass_flow_kgps;
        if needed.is_nan() || needed <= 0.0 {
            return 0.0;
        }
        let ends_at_zero = self.throttle.last().is_some_and(|p| p.1 <= 0.0);
        let mut high = 1.0;
        while self.throttle_integral_s(high) < needed {
            high *= 2.0;
            if high > 1e8 {
                return if ends_at_zero {
                    self.throttle.last().map_or(high, |p| p.0)
                } else {
                    high
                };
            }
        }
        let mut low = 0.0;
        for _ in 0..200 {
            let middle = 0.5 * (low + high);
            if self.throttle_integral_s(middle) < needed {
                low = middle;
            } else {
                high = middle;
            }
            if high - low <= 1e-12 * high {
                break;
            }
        }
        high
    }
}

/// What drives a stage.
// A vehicle holds a handful of stages: the motor variant's size does not matter.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum StagePropulsion {
    /// Nothing (a capsule, a payload).
    Unpowered,
    /// `count` identical solid motors lit together (a cluster).
    Motors {
        /// The motor, its thrust model and ejection delay.
        propulsion: Propulsion,
        /// How many.
        count: u32,
    },
    /// A liquid engine burning the stage's propellant, keeping a reserve.
    Liquid {
        /// The engine.
        engine: LiquidEngine,
        /// Propellant loaded, kg.
        propellant_kg: f64,
        /// Propellant kept back (for a landing burn), kg; cut-off when the rest is spent.
        landing_reserve_kg: f64,
    },
}

/// One stage: its structure, drag, recovery and propulsion. A stack flies with the drag of
/// its lowest stage and the recovery devices of all its stages.
#[derive(Debug, Clone)]
pub struct Stage {
    /// Its name (`booster`, `capsule`).
    pub name: String,
    /// Its structure (everything but propellant and motors), drag and recovery; the power-on
    /// drag applies while the stack's thrust is on.
    pub airframe: Vehicle,
    /// Motors, engine or nothing.
    pub propulsion: StagePropulsion,
    /// Ignition after the stage below separates, s (the first stage lights at 0).
    pub ignition_delay_s: f64,
    /// Separation after this stage's burnout, s (the top stage never separates).
    pub separation_delay_s: f64,
}

/// Where the thrust points once off the rail.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Guidance {
    /// Along the air-relative velocity (zero angle of attack): a pure gravity turn.
    GravityTurn,
    /// Pitch above the horizon: `initial_deg` until `start_s`, linear to `final_deg` at
    /// `end_s`, then held (times from ignition).
    PitchProgram {
        /// Pitch before the turn, degrees.
        initial_deg: f64,
        /// Start of the turn, s.
        start_s: f64,
        /// Pitch after the turn, degrees.
        final_deg: f64,
        /// End of the turn, s.
        end_s: f64,
    },
}

impl Guidance {
    /// The commanded pitch at `time_s`, degrees; `None` for the gravity turn.
    ///
    /// ```
    /// use thrust_sim::Guidance;
    /// let programme = Guidance::PitchProgram { initial_deg: 90.0, start_s: 12.0, final_deg: 15.0, end_s: 140.0 };
    /// assert_eq!(programme.pitch_deg(5.0), Some(90.0));
    /// assert_eq!(programme.pitch_deg(76.0), Some(52.5));
    /// assert_eq!(programme.pitch_deg(500.0), Some(15.0));
    /// assert_eq!(Guidance::GravityTurn.pitch_deg(1.0), None);
    /// ```
    pub fn pitch_deg(&self, time_s: f64) -> Option<f64> {
        match *self {
            Guidance::GravityTurn => None,
            Guidance::PitchProgram {
                initial_deg,
                start_s,
                final_deg,
                end_s,
            } => Some(if time_s <= start_s {
                initial_deg
            } else if time_s >= end_s {
                final_deg
            } else {
                initial_deg + (final_deg - initial_deg) * (time_s - start_s) / (end_s - start_s)
            }),
        }
    }
}

/// A unit vector `(horizontal, vertical)` at `degrees` above the horizon; exactly (0, 1)
/// straight up, so a vertical flight stays exactly in the vertical.
fn direction(degrees: f64) -> (f64, f64) {
    if degrees == 90.0 {
        (0.0, 1.0)
    } else {
        let radians = degrees.to_radians();
        (radians.cos(), radians.sin())
    }
}

/// A stage's timetable on the flight clock.
#[derive(Debug, Clone, Copy)]
struct Timeline {
    ignition_s: f64,
    burnout_s: f64,
    /// Propellant a liquid stage has used at cut-off, kg.
    used_at_cutoff_kg: f64,
    separation_s: f64,
    ejection_s: Option<f64>,
    powered: bool,
}

impl Stage {
    fn thrust_n(&self, timeline: &Timeline, t: f64, pressure_pa: f64) -> f64 {
        let tau = t - timeline.ignition_s;
        match &self.propulsion {
            StagePropulsion::Unpowered => 0.0,
            StagePropulsion::Motors { propulsion, count } => {
                if tau < 0.0 {
                    0.0
                } else {
                    f64::from(*count) * propulsion.thrust_n(tau)
                }
            }
            StagePropulsion::Liquid { engine, .. } => {
                if tau < 0.0 || t >= timeline.burnout_s {
                    0.0
                } else {
                    engine.thrust_n(tau, pressure_pa)
                }
            }
        }
    }

    fn mass_kg(&self, timeline: &Timeline, t: f64) -> f64 {
        let tau = (t - timeline.ignition_s).max(0.0);
        self.airframe.dry_mass_kg
            + match &self.propulsion {
                StagePropulsion::Unpowered => 0.0,
                StagePropulsion::Motors { propulsion, count } => {
                    f64::from(*count) * propulsion.mass_kg(tau)
                }
                StagePropulsion::Liquid {
                    engine,
                    propellant_kg,
                    ..
                } => {
                    let used = if t >= timeline.burnout_s {
                        timeline.used_at_cutoff_kg
                    } else {
                        engine.mass_flow_kgps * engine.throttle_integral_s(tau)
                    };
                    propellant_kg - used
                }
            }
    }

    /// Instants where the stage's forces change abruptly: ignition, curve points, throttle
    /// points, burnout, ejection, separation.
    fn breakpoints(&self, timeline: &Timeline, separates: bool) -> Vec<f64> {
        let mut times = vec![timeline.ignition_s, timeline.burnout_s];
        match &self.propulsion {
            StagePropulsion::Motors { propulsion, .. } => times.extend(
                propulsion
                    .motor
                    .points
                    .iter()
                    .map(|p| timeline.ignition_s + p.time_s),
            ),
            StagePropulsion::Liquid { engine, .. } => times.extend(
                engine
                    .throttle
                    .iter()
                    .map(|p| timeline.ignition_s + p.0)
                    .filter(|&t| t < timeline.burnout_s),
            ),
            StagePropulsion::Unpowered => {}
        }
        times.extend(timeline.ejection_s);
        if separates {
            times.push(timeline.separation_s);
        }
        times
    }
}

/// Each stage's timetable; the first stage lights `start_s + ignition_delay_s` (0 from the
/// pad), each later one its delay after the one below separates.
fn timelines(stages: &[Stage], start_s: f64) -> Vec<Timeline> {
    let mut result: Vec<Timeline> = Vec::with_capacity(stages.len());
    let mut previous_separation = start_s;
    for stage in stages {
        let ignition_s = previous_separation + stage.ignition_delay_s;
        let (burn_s, used_at_cutoff_kg, powered, delay) = match &stage.propulsion {
            StagePropulsion::Unpowered => (0.0, 0.0, false, None),
            StagePropulsion::Motors { propulsion, .. } => {
                (propulsion.burnout_s(), 0.0, true, propulsion.delay_s)
            }
            StagePropulsion::Liquid {
                engine,
                propellant_kg,
                landing_reserve_kg,
            } => {
                let usable = propellant_kg - landing_reserve_kg;
                let burn = engine.burn_time_s(usable);
                let scheduled = engine.mass_flow_kgps * engine.throttle_integral_s(burn);
                // Spent down to the reserve: exactly the usable propellant (the bisection's
                // last bit does not leak into the reserve).
                let used = if scheduled >= usable * (1.0 - 1e-9) {
                    usable
                } else {
                    scheduled
                };
                (burn, used, true, None)
            }
        };
        let burnout_s = ignition_s + burn_s;
        let separation_s = burnout_s + stage.separation_delay_s;
        previous_separation = separation_s;
        result.push(Timeline {
            ignition_s,
            burnout_s,
            used_at_cutoff_kg,
            separation_s,
            ejection_s: delay.map(|d| burnout_s + d),
            powered,
        });
    }
    result
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Crossing {
    RailExit,
    Apogee,
    SpeedPeak,
    QPeak,
    KarmanLine,
    Altitude80Km,
    /// A recovery device, by its index over all stages.
    Deploy(usize),
    Landing,
}

/// Which stages fly together and what has happened to them.
#[derive(Debug, Clone, Copy)]
struct Phase {
    /// Lowest attached stage.
    low: usize,
    /// One past the top stage.
    high: usize,
    /// Bit i: recovery device i (numbered over all stages) is open.
    deployed: u64,
    on_rail: bool,
    apogee: Option<(f64, f64)>,
}

struct Evaluation {
    derivative: [f64; 4],
    sample: Sample,
    /// Rate of change of speed (along the rail at rest), m/s².
    tangential_mps2: f64,
}

struct Planar<'a> {
    stages: &'a [Stage],
    timelines: Vec<Timeline>,
    /// First recovery-device index of each stage.
    device_offsets: Vec<usize>,
    environment: &'a Environment,
    launch: &'a Launch,
    guidance: Guidance,
    settings: &'a Settings,
    rail: (f64, f64),
    /// Constant wind (no sounding): in the plane and across it (to the right), m/s.
    wind_in_plane_mps: f64,
    wind_cross_mps: f64,
    /// Body radius plus the site's altitude, m.
    site_radius_m: f64,
    final_burnout_s: f64,
}

/// A flown body between its start and its end.
#[derive(Default)]
struct Track {
    events: Vec<Event>,
    samples: Vec<Sample>,
    stats: StepStats,
    apogee: Option<(f64, f64)>,
    landing: Option<(f64, f64)>,
    end: (f64, [f64; 4]),
    max_speed: (f64, f64, f64),
    max_q: (f64, f64, f64),
    max_acceleration: f64,
    max_mach: Option<f64>,
    max_descent: Option<f64>,
    rail_exit_speed: Option<f64>,
    canopy_since: Option<f64>,
    /// Drift across the plane under a canopy, m.
    cross_drift_m: f64,
    ejection_time: Option<f64>,
    burnout_state: Option<[f64; 4]>,
    /// Stage index, time, state, phase at the moment a stage dropped.
    dropped: Vec<(usize, f64, [f64; 4], Phase)>,
}

impl Planar<'_> {
    fn devices(&self, phase: &Phase) -> impl Iterator<Item = (usize, &RecoveryDevice)> {
        (phase.low..phase.high).flat_map(move |j| {
            self.stages[j]
                .airframe
                .recovery
                .iter()
                .enumerate()
                .map(move |(k, device)| (self.device_offsets[j] + k, device))
        })
    }

    fn evaluate(&self, phase: &Phase, t: f64, y: &[f64; 4], thrust_time: f64) -> Evaluation {
        let [x, h, u, w] = *y;
        let environment = self.environment;
        let altitude_asl = environment.site_altitude_m + h;
        let air = environment.atmosphere.air(altitude_asl);
        let g = gravity_mps2(environment.body, environment.gravity, altitude_asl);
        let r = self.site_radius_m + h;
        let mut mass = 0.0;
        let mut thrust = 0.0;
        for j in phase.low..phase.high {
            let (stage, timeline) = (&self.stages[j], &self.timelines[j]);
            mass += stage.mass_kg(timeline, t);
            thrust += stage.thrust_n(timeline, thrust_time, air.pressure_pa);
        }
        let (u_air, w_air) = (u - self.wind_at(h).0, w);
        let v_air = u_air.hypot(w_air);
        let mach = air.speed_of_sound_mps.map(|a| v_air / a);
        let bottom = &self.stages[phase.low];
        let drag_model = match &bottom.airframe.power_on_drag {
            Some(power_on) if thrust > 0.0 => power_on,
            _ => &bottom.airframe.drag,
        };
        let mut drag_area = drag_model.cd(mach) * bottom.airframe.reference_area_m2;
        for (index, device) in self.devices(phase) {
            if phase.deployed & (1 << index) != 0 {
                drag_area += device.drag_area_m2;
            }
        }
        let q = 0.5 * air.density_kgpm3 * v_air * v_air;
        let drag = q * drag_area;
        let held = phase.apogee.is_none() && h <= 0.0;
        let (mut du, mut dw);
        if phase.on_rail {
            let (c, s) = self.rail;
            let along = u * c + w * s;
            let mut a = (thrust - drag * along.signum()) / mass - g * s;
            if held && along <= 0.0 && a < 0.0 {
                a = 0.0;
            }
            du = a * c;
            dw = a * s;
        } else {
            let (tx, tz) = match self.guidance.pitch_deg(t) {
                Some(pitch) => direction(pitch),
                None if v_air > 0.0 => (u_air / v_air, w_air / v_air),
                None => self.rail,
            };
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
        let derivative = [dx_dt, dh_dt, du, dw];
        Evaluation {
            tangential_mps2: self.speed_rate(y, &derivative),
            derivative,
            sample: Sample {
                t_s: t,
                altitude_m: h,
                velocity_mps: w,
                acceleration_mps2: dw,
                mass_kg: mass,
                thrust_n: thrust,
                drag_n: drag,
                mach,
                dynamic_pressure_pa: q,
                downrange_m: x,
                horizontal_velocity_mps: u,
            },
        }
    }

    /// The derivative for a stage of a step over [start, end], thrust taken a hair inside the
    /// step (the side of a discontinuity the step lies on).
    fn derivative(&self, phase: &Phase, t: f64, y: &[f64; 4], start: f64, end: f64) -> [f64; 4] {
        let inset = 1e-9 * (end - start);
        self.evaluate(phase, t, y, t.clamp(start + inset, end - inset))
            .derivative
    }

    /// d|v|/dt at a state with derivative `f` (along the rail at rest): its fall through
    /// zero while climbing is a speed maximum.
    fn speed_rate(&self, y: &[f64; 4], f: &[f64; 4]) -> f64 {
        let ([_, _, u, w], [_, _, du, dw]) = (*y, *f);
        let speed = u.hypot(w);
        if speed > 0.0 {
            (u * du + w * dw) / speed
        } else {
            du * self.rail.0 + dw * self.rail.1
        }
    }

    /// dq/dt (q = ½ρv_air²) at a state with derivative `f`: a dynamic-pressure maximum.
    fn q_rate(&self, y: &[f64; 4], f: &[f64; 4]) -> f64 {
        let ([_, h, u, w], [_, _, du, dw]) = (*y, *f);
        let (density, slope) = self
            .environment
            .atmosphere
            .density_and_slope(self.environment.site_altitude_m + h);
        let (u_air, w_air) = (u - self.wind_at(h).0, w);
        let v_air_squared = u_air * u_air + w_air * w_air;
        0.5 * slope * w * v_air_squared + density * (u_air * du + w_air * dw)
    }

    fn crossing_value(
        &self,
        phase: &Phase,
        crossing: Crossing,
        t: f64,
        y: &[f64; 4],
        bounds: (f64, f64),
    ) -> f64 {
        let site = self.environment.site_altitude_m;
        match crossing {
            Crossing::RailExit => {
                y[0] * self.rail.0 + y[1] * self.rail.1 - self.launch.rail_length_m
            }
            Crossing::Apogee => y[3],
            Crossing::SpeedPeak => {
                self.speed_rate(y, &self.derivative(phase, t, y, bounds.0, bounds.1))
            }
            Crossing::QPeak => self.q_rate(y, &self.derivative(phase, t, y, bounds.0, bounds.1)),
            Crossing::KarmanLine => site + y[1] - KARMAN_LINE_M,
            Crossing::Altitude80Km => site + y[1] - ALTITUDE_80_KM_M,
            Crossing::Deploy(index) => match self.device(index).map(|d| d.deploy) {
                Some(Deploy::Altitude(height)) => y[1] - height,
                _ => 1.0,
            },
            Crossing::Landing => y[1],
        }
    }

    /// The wind at height `h` above the site: (in the launch plane, across it), m/s.
    fn wind_at(&self, h: f64) -> (f64, f64) {
        if self.environment.wind_varies() {
            along_heading(
                self.environment
                    .wind_east_north_mps(self.environment.site_altitude_m + h),
                self.launch.heading_deg,
            )
        } else {
            (self.wind_in_plane_mps, self.wind_cross_mps)
        }
    }

    fn device(&self, index: usize) -> Option<&RecoveryDevice> {
        let stage = self
            .device_offsets
            .partition_point(|&o| o <= index)
            .checked_sub(1)?;
        self.stages
            .get(stage)?
            .airframe
            .recovery
            .get(index - self.device_offsets[stage])
    }

    fn event(&self, kind: EventKind, device: Option<String>, t: f64, y: &[f64; 4]) -> Event {
        Event {
            kind,
            device,
            time_s: t,
            altitude_m: y[1],
            speed_mps: y[2].hypot(y[3]),
        }
    }

    /// A stage's name for its events when there is more than one stage.
    fn stage_label(&self, j: usize) -> Option<String> {
        (self.stages.len() > 1).then(|| self.stages[j].name.clone())
    }

    fn open(
        &self,
        phase: &mut Phase,
        track: &mut Track,
        t: f64,
        y: &[f64; 4],
        opens: impl Fn(&RecoveryDevice) -> bool,
    ) {
        let devices: Vec<(usize, String)> = self
            .devices(phase)
            .filter(|(index, device)| phase.deployed & (1 << index) == 0 && opens(device))
            .map(|(index, device)| (index, device.name.clone()))
            .collect();
        for (index, name) in devices {
            phase.deployed |= 1 << index;
            track.canopy_since.get_or_insert(t);
            track
                .events
                .push(self.event(EventKind::Deployment, Some(name), t, y));
        }
    }

    /// Flies `phase`'s stack from (t0, y0) to landing (or apogee, or the guard: an error
    /// when `strict`, else the track so far).
    fn run(
        &self,
        mut phase: Phase,
        t0: f64,
        y0: [f64; 4],
        strict: bool,
    ) -> Result<Track, SimError> {
        let settings = self.settings;
        let turn = match self.guidance {
            Guidance::PitchProgram { start_s, end_s, .. } => vec![start_s, end_s],
            Guidance::GravityTurn => Vec::new(),
        };
        let mut breakpoints = Breakpoints::new(
            (phase.low..phase.high)
                .flat_map(|j| self.stages[j].breakpoints(&self.timelines[j], j + 1 < phase.high))
                .chain(turn),
            t0,
            settings.max_time_s,
        );
        let mut stepper = Stepper::<4, Crossing>::new(
            Control {
                method: settings.method,
                tolerances: (settings.rtol, settings.atol),
            },
            settings.dt_s,
        );
        let mut track = Track {
            max_speed: (0.0, t0, y0[1]),
            max_q: (0.0, t0, y0[1]),
            apogee: phase.apogee,
            ..Track::default()
        };
        let (mut t, mut y) = (t0, y0);
        if settings.record {
            track.samples.push(self.evaluate(&phase, t, &y, t).sample);
        }
        loop {
            if track.landing.is_some() || (settings.stop == Stop::Apogee && phase.apogee.is_some())
            {
                break;
            }
            if t >= settings.max_time_s {
                if strict {
                    return Err(SimError::DoesNotEnd {
                        max_time_s: settings.max_time_s,
                    });
                }
                break;
            }
            let target = breakpoints.after(t);
            let site = self.environment.site_altitude_m;
            let climbing = phase.apogee.is_none() && y[3] > 0.0;
            let watched = [
                Crossing::RailExit,
                Crossing::Apogee,
                Crossing::SpeedPeak,
                Crossing::QPeak,
                Crossing::KarmanLine,
                Crossing::Altitude80Km,
                Crossing::Landing,
            ]
            .into_iter()
            .chain(
                self.devices(&phase)
                    .map(|(index, _)| Crossing::Deploy(index)),
            )
            .filter(|crossing| match *crossing {
                Crossing::RailExit => phase.on_rail,
                Crossing::Apogee => phase.apogee.is_none(),
                Crossing::SpeedPeak | Crossing::QPeak => climbing,
                Crossing::KarmanLine => climbing && site + y[1] < KARMAN_LINE_M,
                Crossing::Altitude80Km => climbing && site + y[1] < ALTITUDE_80_KM_M,
                Crossing::Landing => phase.apogee.is_some(),
                Crossing::Deploy(index) => {
                    phase.apogee.is_some()
                        && phase.deployed & (1 << index) == 0
                        && matches!(
                            self.device(index).map(|d| d.deploy),
                            Some(Deploy::Altitude(_))
                        )
                }
            });
            let frozen = phase;
            let advanced = stepper.advance(
                t,
                &y,
                target,
                &|time, state, bounds| self.derivative(&frozen, time, state, bounds.0, bounds.1),
                watched,
                &|crossing, time, state, f, bounds| match (crossing, f) {
                    // The maxima from a derivative already known (the step's ends).
                    (Crossing::SpeedPeak, Some(f)) => self.speed_rate(state, f),
                    (Crossing::QPeak, Some(f)) => self.q_rate(state, f),
                    _ => self.crossing_value(&frozen, crossing, time, state, bounds),
                },
                &|crossing| {
                    matches!(
                        crossing,
                        Crossing::RailExit | Crossing::KarmanLine | Crossing::Altitude80Km
                    )
                },
            );
            let earliest = advanced.event;
            if matches!(earliest, Some(Crossing::SpeedPeak | Crossing::QPeak)) {
                // Nothing in the forces changes there.
                stepper.keep(advanced.f_end);
            }
            let t_before = t;
            t = advanced.t;
            if track.canopy_since.is_some() {
                // Drift across the plane: the trapezoid of the cross wind over the step.
                let cross = 0.5 * (self.wind_at(y[1]).1 + self.wind_at(advanced.y[1]).1);
                track.cross_drift_m += cross * (t - t_before);
            }
            y = advanced.y;
            // The full evaluation only where it is used: the ascent's maxima, or the recording.
            let now = (phase.apogee.is_none() || settings.record)
                .then(|| self.evaluate(&phase, t, &y, t));
            if let (None, Some(now)) = (phase.apogee, &now) {
                let speed = y[2].hypot(y[3]);
                if speed > track.max_speed.0 {
                    track.max_speed = (speed, t, y[1]);
                }
                if now.sample.dynamic_pressure_pa > track.max_q.0 {
                    track.max_q = (now.sample.dynamic_pressure_pa, t, y[1]);
                }
                track.max_acceleration = track.max_acceleration.max(now.tangential_mps2);
                if let Some(mach) = now.sample.mach {
                    track.max_mach = Some(track.max_mach.map_or(mach, |m| m.max(mach)));
                }
            } else if y[3] < 0.0 {
                let descent = y[2].hypot(y[3]);
                track.max_descent = Some(track.max_descent.map_or(descent, |m| m.max(descent)));
            }
            if let (true, Some(now)) = (settings.record, now) {
                track.samples.push(now.sample);
            }
            let (deployed_before, low_before) = (phase.deployed, phase.low);
            match earliest {
                Some(Crossing::SpeedPeak | Crossing::QPeak) => {}
                Some(Crossing::RailExit) => {
                    phase.on_rail = false;
                    track.rail_exit_speed = Some(y[2].hypot(y[3]));
                    track
                        .events
                        .push(self.event(EventKind::RailExit, None, t, &y));
                }
                Some(Crossing::KarmanLine) => {
                    track
                        .events
                        .push(self.event(EventKind::KarmanLine, None, t, &y));
                }
                Some(Crossing::Altitude80Km) => {
                    track
                        .events
                        .push(self.event(EventKind::Altitude80Km, None, t, &y));
                }
                Some(Crossing::Apogee) => {
                    phase.apogee = Some((t, y[1]));
                    track.apogee = phase.apogee;
                    track
                        .events
                        .push(self.event(EventKind::Apogee, None, t, &y));
                    let height = y[1];
                    self.open(&mut phase, &mut track, t, &y, |device| {
                        match device.deploy {
                            Deploy::Apogee => true,
                            Deploy::Altitude(at) => height <= at,
                            Deploy::Ejection => false,
                        }
                    });
                }
                Some(Crossing::Deploy(index)) => {
                    self.open(&mut phase, &mut track, t, &y, |device| {
                        self.device(index).is_some_and(|d| std::ptr::eq(d, device))
                    });
                }
                Some(Crossing::Landing) => {
                    track.landing = Some((t, y[2].hypot(y[3])));
                    track
                        .events
                        .push(self.event(EventKind::Landing, None, t, &y));
                }
                None => self.at_breakpoint(&mut phase, &mut track, t, &y),
            }
            if settings.record && (phase.deployed != deployed_before || phase.low != low_before) {
                // A device opened or a stage dropped: the sample above is the left limit,
                // this the right one.
                track.samples.push(self.evaluate(&phase, t, &y, t).sample);
            }
        }
        track.end = (t, y);
        track.stats = stepper.stats;
        Ok(track)
    }

    /// Burnout, cut-off, ejection, separation and ignition at a breakpoint.
    fn at_breakpoint(&self, phase: &mut Phase, track: &mut Track, t: f64, y: &[f64; 4]) {
        for j in phase.low..phase.high {
            let (stage, timeline) = (&self.stages[j], &self.timelines[j]);
            if j > 0 && t == timeline.ignition_s && timeline.powered {
                track
                    .events
                    .push(self.event(EventKind::Ignition, self.stage_label(j), t, y));
            }
            if t == timeline.burnout_s && timeline.powered {
                let kind = match stage.propulsion {
                    StagePropulsion::Liquid { .. } => EventKind::Meco,
                    _ => EventKind::Burnout,
                };
                track
                    .events
                    .push(self.event(kind, self.stage_label(j), t, y));
            }
            if Some(t) == timeline.ejection_s {
                track.ejection_time = Some(t);
                track
                    .events
                    .push(self.event(EventKind::Ejection, self.stage_label(j), t, y));
                self.open(phase, track, t, y, |device| {
                    device.deploy == Deploy::Ejection
                        && stage
                            .airframe
                            .recovery
                            .iter()
                            .any(|d| std::ptr::eq(d, device))
                });
            }
        }
        if t == self.final_burnout_s {
            track.burnout_state = Some(*y);
        }
        let j = phase.low;
        if j + 1 < phase.high && t == self.timelines[j].separation_s {
            track.dropped.push((j, t, *y, *phase));
            track
                .events
                .push(self.event(EventKind::StageSeparation, self.stage_label(j), t, y));
            phase.low += 1;
            let first = self.device_offsets[j];
            for k in 0..self.stages[j].airframe.recovery.len() {
                phase.deployed &= !(1 << (first + k));
            }
            // The next stage may light at the same instant.
            let next = &self.timelines[phase.low];
            if t == next.ignition_s && next.powered {
                track.events.push(self.event(
                    EventKind::Ignition,
                    self.stage_label(phase.low),
                    t,
                    y,
                ));
            }
        }
    }
}

/// A state of the planar model, for [`fly_planar_from`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlanarState {
    /// Time on the flight clock, s.
    pub t_s: f64,
    /// Distance along the surface, m.
    pub downrange_m: f64,
    /// Height above the site, m.
    pub altitude_m: f64,
    /// Horizontal velocity in the plane, m/s.
    pub horizontal_velocity_mps: f64,
    /// Vertical velocity, m/s.
    pub vertical_velocity_mps: f64,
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
///     ignition_delay_s: 0.0, separation_delay_s: 0.0,
///     propulsion: StagePropulsion::Liquid { engine, propellant_kg: 31_000.0, landing_reserve_kg: 0.0 },
/// };
/// let environment = Environment {
///     body: Body::EARTH, gravity: GravityModel::InverseSquare,
///     atmosphere: Atmosphere::Us1976 { temperature_offset_k: 0.0 },
///     site_altitude_m: 0.0, wind_mps: 0.0, wind_from_deg: 0.0,
/// };
/// let launch = Launch { rail_length_m: 0.0, elevation_deg: 90.0, heading_deg: 90.0 };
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
    let planar = Planar::new(stages, guidance, environment, launch, settings, 0.0)?;
    // Lift-off: the first time thrust exceeds the weight along the rail.
    let g = gravity_mps2(
        environment.body,
        environment.gravity,
        environment.site_altitude_m,
    );
    let site_pressure = environment
        .atmosphere
        .air(environment.site_altitude_m)
        .pressure_pa;
    let first_timeline = planar.timelines[0];
    let mut times: Vec<f64> = stages[0]
        .breakpoints(&first_timeline, false)
        .into_iter()
        .filter(|&t| t <= first_timeline.burnout_s)
        .collect();
    times.sort_by(f64::total_cmp);
    times.dedup();
    let thrust = |t: f64| -> f64 {
        (0..stages.len())
            .map(|j| stages[j].thrust_n(&planar.timelines[j], t, site_pressure))
            .sum()
    };
    let mass = |t: f64| -> f64 {
        (0..stages.len())
            .map(|j| stages[j].mass_kg(&planar.timelines[j], t))
            .sum()
    };
    let t0 =
        first_positive(|t| thrust(t) - mass(t) * g * planar.rail.1, &times).ok_or_else(|| {
            SimError::NeverLeavesPad {
                peak_thrust_n: peak_between(thrust, &times),
                weight_n: mass(0.0) * g * planar.rail.1,
            }
        })?;
    let everything = Phase {
        low: 0,
        high: stages.len(),
        deployed: 0,
        on_rail: launch.rail_length_m > 0.0,
        apogee: None,
    };
    let track = planar.run(everything, t0, [0.0; 4], true)?;
    let opening = vec![
        Event {
            kind: EventKind::Ignition,
            device: planar.stage_label(0),
            time_s: 0.0,
            altitude_m: 0.0,
            speed_mps: 0.0,
        },
        planar.event(EventKind::Liftoff, None, t0, &[0.0; 4]),
    ];
    planar.finish(track, t0, opening)
}

/// Flies a stack of stages in the plane from a given state, off the rail (a stage that
/// has separated, a coast, an orbit). The first stage lights its `ignition_delay_s` after
/// `start.t_s`. At the time guard the flight so far is returned (with no landing).
///
/// ```
/// use thrust_sim::*;
/// let capsule = Stage { name: "capsule".into(),
///     airframe: Vehicle { dry_mass_kg: 1000.0, reference_area_m2: 1.0, ..Vehicle::default() },
///     propulsion: StagePropulsion::Unpowered,
///     ignition_delay_s: 0.0, separation_delay_s: 0.0 };
/// let moon = Environment { body: Body::MOON, gravity: GravityModel::Constant, atmosphere: Atmosphere::Vacuum,
///     site_altitude_m: 0.0, wind_mps: 0.0, wind_from_deg: 0.0 };
/// let launch = Launch { rail_length_m: 0.0, elevation_deg: 90.0, heading_deg: 0.0 };
/// let start = PlanarState { vertical_velocity_mps: 16.2, ..PlanarState::default() };
/// let flight = fly_planar_from(&[capsule], Guidance::GravityTurn, &moon, &launch, &Settings::default(), start)?;
/// assert!((flight.apogee_m - 16.2f64.powi(2) / (2.0 * 1.62)).abs() < 1e-6);
/// # Ok::<(), SimError>(())
/// ```
pub fn fly_planar_from(
    stages: &[Stage],
    guidance: Guidance,
    environment: &Environment,
    launch: &Launch,
    settings: &Settings,
    start: PlanarState,
) -> Result<Flight, SimError> {
    let planar = Planar::new(stages, guidance, environment, launch, settings, start.t_s)?;
    let y = [
        start.downrange_m,
        start.altitude_m,
        start.horizontal_velocity_mps,
        start.vertical_velocity_mps,
    ];
    let falling = start.vertical_velocity_mps <= 0.0 && start.altitude_m > 0.0;
    let phase = Phase {
        low: 0,
        high: stages.len(),
        deployed: 0,
        on_rail: false,
        apogee: falling.then_some((start.t_s, start.altitude_m)),
    };
    let track = planar.run(phase, start.t_s, y, false)?;
    planar.finish(track, start.t_s, Vec::new())
}

impl<'a> Planar<'a> {
    fn new(
        stages: &'a [Stage],
        guidance: Guidance,
        environment: &'a Environment,
        launch: &'a Launch,
        settings: &'a Settings,
        start_s: f64,
    ) -> Result<Planar<'a>, SimError> {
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
        for (what, value) in [("step", settings.dt_s), ("time guard", settings.max_time_s)] {
            if value.is_nan() || value <= 0.0 {
                return Err(SimError::Input(format!(
                    "the {what} must be above 0, not {value}"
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
        let final_burnout_s = timelines
            .iter()
            .filter(|t| t.powered)
            .map(|t| t.burnout_s)
            .fold(0.0, f64::max);
        let towards = (environment.wind_from_deg + 180.0 - launch.heading_deg).to_radians();
        Ok(Planar {
            stages,
            device_offsets,
            environment,
            launch,
            guidance,
            settings,
            rail: direction(launch.elevation_deg),
            wind_in_plane_mps: environment.wind_mps * towards.cos(),
            wind_cross_mps: environment.wind_mps * towards.sin(),
            site_radius_m: environment.body.radius_m + environment.site_altitude_m,
            final_burnout_s,
            timelines,
        })
    }

    /// The flight's summary from the vehicle's track, with the spent stages flown on.
    fn finish(
        &self,
        mut track: Track,
        t0: f64,
        mut events: Vec<Event>,
    ) -> Result<Flight, SimError> {
        let (stages, environment) = (self.stages, self.environment);
        let final_burnout_s = self.final_burnout_s;
        events.append(&mut track.events);
        let (apogee_time_s, apogee_m) = track.apogee.unwrap_or((track.end.0, track.end.1[1]));
        push_maxima(&mut events, track.max_speed, track.max_q, environment);
        events.sort_by(|a, b| a.time_s.total_cmp(&b.time_s));
        let mut stats = track.stats;
        let mut stage_flights = Vec::new();
        for (j, t, y, phase) in std::mem::take(&mut track.dropped) {
            let alone = Phase {
                low: j,
                high: j + 1,
                ..phase
            };
            let flown = self.run(alone, t, y, false)?;
            stats.accepted += flown.stats.accepted;
            stats.rejected += flown.stats.rejected;
            stats.evaluations += flown.stats.evaluations;
            let cross = self.cross_drift(&flown);
            stage_flights.push(StageFlight {
                name: stages[j].name.clone(),
                separation_time_s: t,
                apogee_m: flown.apogee.map_or(flown.end.1[1], |a| a.1),
                landing_time_s: flown.landing.map(|l| l.0),
                landing_speed_mps: flown.landing.map(|l| l.1),
                downrange_m: flown.end.1[0],
                crossrange_m: cross,
                events: flown.events,
            });
        }
        let crossrange_m = self.cross_drift(&track);
        let downrange_m = track.end.1[0];
        let burnout = track.burnout_state;
        Ok(Flight {
            events,
            apogee_m,
            apogee_time_s,
            max_speed_mps: track.max_speed.0,
            max_acceleration_mps2: track.max_acceleration,
            max_mach: track.max_mach,
            max_q_pa: track.max_q.0,
            max_q_time_s: track.max_q.1,
            liftoff_time_s: t0,
            burnout_time_s: final_burnout_s,
            burnout_altitude_m: burnout.map(|y| y[1]),
            burnout_speed_mps: burnout.map(|y| y[2].hypot(y[3])),
            burnout_flight_path_deg: burnout.map(|y| flight_path_deg(y[2], y[3])),
            specific_energy_jpkg: burnout.map(|y| {
                specific_energy_jpkg(
                    environment.body,
                    environment.site_altitude_m + y[1],
                    y[2].hypot(y[3]),
                )
            }),
            rail_exit_speed_mps: track.rail_exit_speed,
            optimal_delay_s: apogee_time_s - final_burnout_s,
            ejection_time_s: track.ejection_time,
            landing_time_s: track.landing.map(|l| l.0),
            landing_speed_mps: track.landing.map(|l| l.1),
            max_descent_speed_mps: track.max_descent,
            downrange_m,
            crossrange_m,
            landing_distance_m: downrange_m.hypot(crossrange_m),
            stats,
            samples: track.samples,
            stages: stage_flights,
        })
    }
}

impl Planar<'_> {
    /// Drift across the launch plane under a canopy, m.
    fn cross_drift(&self, track: &Track) -> f64 {
        if track.landing.is_some() {
            track.cross_drift_m
        } else {
            0.0
        }
    }
}
