//! Stages: what each one weighs and pushes over time (solid motors, clusters, liquid
//! engines with altitude-dependent Isp and a throttle schedule), their timetable on the
//! flight clock, and where the thrust points once off the rail.

use crate::environment::G0_MPS2;
use crate::vehicle::{Propulsion, Vehicle};

/// Sea-level standard pressure p0 of the Isp law, Pa.
pub const STANDARD_PRESSURE_PA: f64 = 101_325.0;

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
    /// Drops at the stack's apogee instead (a payload section released there, each part
    /// flown to its own landing); the stages above it carry no propulsion.
    pub separates_at_apogee: bool,
}

impl Stage {
    /// A one-motor rocket as a stage: lit at 0, never separating.
    pub fn single(name: &str, airframe: &Vehicle, propulsion: &Propulsion) -> Stage {
        Stage::single_owned(name, airframe.clone(), propulsion.clone())
    }

    /// [`Stage::single`] of an airframe and motor handed over.
    pub fn single_owned(name: &str, airframe: Vehicle, propulsion: Propulsion) -> Stage {
        Stage {
            name: name.into(),
            airframe,
            propulsion: StagePropulsion::Motors {
                propulsion,
                count: 1,
            },
            ignition_delay_s: 0.0,
            separation_delay_s: 0.0,
            separates_at_apogee: false,
        }
    }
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
pub(crate) fn direction(degrees: f64) -> (f64, f64) {
    if degrees == 90.0 {
        (0.0, 1.0)
    } else {
        let radians = degrees.to_radians();
        (radians.cos(), radians.sin())
    }
}

/// A stage's timetable on the flight clock.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Timeline {
    pub ignition_s: f64,
    pub burnout_s: f64,
    /// Propellant a liquid stage has used at cut-off, kg.
    pub used_at_cutoff_kg: f64,
    pub separation_s: f64,
    pub ejection_s: Option<f64>,
    pub powered: bool,
}

impl Timeline {
    /// The instants the stage's forces jump whatever its curve: ignition, burnout,
    /// separation, the ejection charge.
    pub(crate) fn event_times(&self) -> impl Iterator<Item = f64> {
        [self.ignition_s, self.burnout_s, self.separation_s]
            .into_iter()
            .chain(self.ejection_s)
    }
}

impl Stage {
    pub(crate) fn thrust_n(&self, timeline: &Timeline, t: f64, pressure_pa: f64) -> f64 {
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

    /// Thrust and mass at `t` together: [`Stage::thrust_n`] and [`Stage::mass_kg`], a motor's
    /// curve looked up once.
    pub(crate) fn thrust_and_mass_kg(
        &self,
        timeline: &Timeline,
        t: f64,
        pressure_pa: f64,
    ) -> (f64, f64) {
        match &self.propulsion {
            StagePropulsion::Motors { propulsion, count } if t >= timeline.ignition_s => {
                let (thrust, mass) = propulsion.thrust_and_mass_kg(t - timeline.ignition_s);
                let n = f64::from(*count);
                (n * thrust, self.airframe.dry_mass_kg + n * mass)
            }
            _ => (
                self.thrust_n(timeline, t, pressure_pa),
                self.mass_kg(timeline, t),
            ),
        }
    }

    pub(crate) fn mass_kg(&self, timeline: &Timeline, t: f64) -> f64 {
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

    /// A motor's curve points where its thrust only bends (see [`Propulsion::kinks`]) on the
    /// flight clock, appended to `times` (the stack takes out those at any stage's events).
    pub(crate) fn push_kinks(&self, timeline: &Timeline, times: &mut Vec<f64>) {
        if let StagePropulsion::Motors { propulsion, .. } = &self.propulsion {
            times.extend(propulsion.kinks().map(|t| timeline.ignition_s + t));
        }
    }

    /// Instants where the stage's forces change abruptly: ignition, curve points, throttle
    /// points, burnout, ejection, separation (in that order, so mostly increasing).
    pub(crate) fn breakpoints(&self, timeline: &Timeline, separates: bool) -> Vec<f64> {
        let mut times = Vec::with_capacity(self.breakpoint_count());
        self.push_breakpoints(timeline, separates, &mut times);
        times
    }

    /// At most how many breakpoints [`Stage::breakpoints`] gives.
    pub(crate) fn breakpoint_count(&self) -> usize {
        4 + match &self.propulsion {
            StagePropulsion::Motors { propulsion, .. } => propulsion.motor.points.len(),
            StagePropulsion::Liquid { engine, .. } => engine.throttle.len(),
            StagePropulsion::Unpowered => 0,
        }
    }

    /// [`Stage::breakpoints`] appended to `times`.
    pub(crate) fn push_breakpoints(
        &self,
        timeline: &Timeline,
        separates: bool,
        times: &mut Vec<f64>,
    ) {
        times.push(timeline.ignition_s);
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
        times.push(timeline.burnout_s);
        times.extend(timeline.ejection_s);
        if separates && timeline.separation_s.is_finite() {
            times.push(timeline.separation_s);
        }
    }
}

/// Each stage's timetable; the first stage lights `start_s + ignition_delay_s` (0 from the
/// pad), each later one its delay after the one below separates.
pub(crate) fn timelines(stages: &[Stage], start_s: f64) -> Vec<Timeline> {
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
        // At apogee: no instant known in advance (the engine's apogee drops it).
        let separation_s = if stage.separates_at_apogee {
            f64::INFINITY
        } else {
            burnout_s + stage.separation_delay_s
        };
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
