//! What flies: the airframe, its drag, its recovery devices and its motor.

use thrust_interp::{AnyThrust, ThrustModel, propellant_left_kg};
use thrust_parser::Motor;

/// Drag coefficient of the airframe.
#[derive(Debug, Clone, PartialEq)]
pub enum Drag {
    /// The same C_D at every speed.
    Constant(f64),
    /// `(mach, cd)` points, linear between them and constant beyond the ends.
    MachTable(Vec<(f64, f64)>),
}

impl Default for Drag {
    /// No drag.
    fn default() -> Drag {
        Drag::Constant(0.0)
    }
}

impl Drag {
    /// C_D at `mach` (`None`, in vacuum, takes the subsonic end).
    ///
    /// ```
    /// use thrust_sim::Drag;
    /// let table = Drag::MachTable(vec![(0.0, 0.5), (1.0, 0.9), (2.0, 0.7)]);
    /// assert_eq!(table.cd(Some(0.5)), 0.7);
    /// assert_eq!(table.cd(Some(3.0)), 0.7);
    /// assert_eq!(Drag::Constant(0.75).cd(None), 0.75);
    /// ```
    // Inlined, so that a constant C_D leaves the Mach number (a division and the speed of
    // sound's square root) unworked where nothing else reads it.
    #[inline]
    pub fn cd(&self, mach: Option<f64>) -> f64 {
        match self {
            Drag::Constant(cd) => *cd,
            Drag::MachTable(table) => table_cd(table, mach),
        }
    }
}

/// C_D at `mach` from a table of (Mach, C_D), clamped at its ends.
fn table_cd(table: &[(f64, f64)], mach: Option<f64>) -> f64 {
    let mach = mach.unwrap_or(0.0);
    let (Some(first), Some(last)) = (table.first(), table.last()) else {
        return 0.0;
    };
    if mach <= first.0 {
        return first.1;
    }
    if mach >= last.0 {
        return last.1;
    }
    let i =
        crate::table::partition_point_near(table, |p| p.0, mach, |p| p.0 <= mach).saturating_sub(1);
    let ((m0, c0), (m1, c1)) = (table[i], table[i + 1]);
    if m1 == m0 {
        c1
    } else {
        c0 + (c1 - c0) * (mach - m0) / (m1 - m0)
    }
}

/// When a recovery device opens.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Deploy {
    /// At the motor's ejection charge (burnout + delay).
    Ejection,
    /// At apogee (an altimeter).
    Apogee,
    /// On the way down, when passing this height above the site (m); at apogee if the flight
    /// never reaches it.
    Altitude(f64),
    /// On the way down, once every condition given holds (an altimeter's trigger): below a
    /// height above the site, m, and falling slower than a speed, m/s; at apogee if they
    /// already hold there.
    Trigger {
        /// Below this height above the site, m.
        below_altitude_m: Option<f64>,
        /// Falling slower than this, m/s (positive).
        below_descent_speed_mps: Option<f64>,
    },
}

impl Deploy {
    /// Where a device of this rule stands against opening at a state of height `altitude_m`
    /// and vertical velocity `vertical_mps`: at or below zero it opens; `None` for rules not
    /// judged on the state (ejection, apogee).
    pub(crate) fn margin(self, altitude_m: f64, vertical_mps: f64) -> Option<f64> {
        match self {
            Deploy::Altitude(height) => Some(altitude_m - height),
            Deploy::Trigger {
                below_altitude_m,
                below_descent_speed_mps,
            } => Some(
                below_altitude_m
                    .map_or(f64::NEG_INFINITY, |h| altitude_m - h)
                    .max(below_descent_speed_mps.map_or(f64::NEG_INFINITY, |v| -vertical_mps - v)),
            ),
            Deploy::Ejection | Deploy::Apogee => None,
        }
    }
}

/// A parachute or streamer.
#[derive(Debug, Clone, PartialEq)]
pub struct RecoveryDevice {
    /// Its name (`main`, `drogue`).
    pub name: String,
    /// C_D · area, m² (a parachute: C_D · π d²/4).
    pub drag_area_m2: f64,
    /// When it opens.
    pub deploy: Deploy,
    /// A streamer (given by its drag area), not a parachute: it may land faster.
    pub streamer: bool,
    /// Time from its trigger to its opening (inflation, a line cutter's delay), s.
    pub lag_s: f64,
}

/// The rocket without its motor, plus recovery.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Vehicle {
    /// Everything but the motor, kg.
    pub dry_mass_kg: f64,
    /// Reference area π d²/4, m².
    pub reference_area_m2: f64,
    /// Airframe drag (power off: coasting).
    pub drag: Drag,
    /// Drag while the motor burns, when it differs (base drag is lower with the jet).
    pub power_on_drag: Option<Drag>,
    /// Parachutes and streamers.
    pub recovery: Vec<RecoveryDevice>,
}

/// The motor as flown: its thrust model and its ejection delay.
#[derive(Debug, Clone)]
pub struct Propulsion {
    /// The motor (masses, curve).
    pub motor: Motor,
    /// Its thrust model.
    pub model: AnyThrust,
    /// Ejection delay after burnout, s; `None` for no ejection charge.
    pub delay_s: Option<f64>,
    /// How the propellant leaves.
    pub mass_flow: MassFlow,
}

/// How a motor's propellant leaves it (`[motor] mass_flow`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum MassFlow {
    /// In proportion to the impulse delivered (a constant exhaust velocity): a solid motor.
    #[default]
    Impulse,
    /// At a constant rate from ignition to the curve's last point: a pressure-fed liquid.
    Linear,
    /// A hybrid: the oxidiser drains at a constant rate over its tank time, the grain burns
    /// with the impulse; the motor's propellant mass is their sum.
    Hybrid {
        /// Oxidiser loaded, kg.
        oxidizer_kg: f64,
        /// Time the tank takes to empty, s.
        tank_time_s: f64,
        /// Fuel grain, kg.
        grain_kg: f64,
    },
}

impl Propulsion {
    /// Thrust at `time_s`, N.
    pub fn thrust_n(&self, time_s: f64) -> f64 {
        self.model.thrust_n(time_s)
    }

    /// Motor mass at `time_s` (propellant leaving as [`MassFlow`] says), kg.
    pub fn mass_kg(&self, time_s: f64) -> f64 {
        if self.mass_flow == MassFlow::Impulse && time_s >= self.model.burn_end_s() {
            // Spent: the whole propellant gone (the coast and descent's every evaluation).
            return self.motor.total_mass_kg - self.motor.propellant_mass_kg;
        }
        let (oxidizer, rest) = self.burned_kg(time_s);
        self.motor.total_mass_kg - (oxidizer + rest)
    }

    /// Propellant left at `time_s`, kg: (a hybrid's oxidiser, the rest: its grain, or the
    /// whole load of any other motor), for where each sits in the airframe.
    ///
    /// ```
    /// use thrust_interp::{AnyThrust, ModelKind};
    /// use thrust_sim::{MassFlow, Propulsion};
    /// // A triangle: up to 10 N at 2 s, down to 0 at 4 s (20 N·s; 2.5 N·s by 1 s).
    /// let motor = thrust_parser::read_eng("X 24 70 0 0.3 0.4 T\n2 10\n4 0\n")?.remove(0).value;
    /// let model = AnyThrust::new(&motor, ModelKind::Linear)?;
    /// let hybrid = MassFlow::Hybrid { oxidizer_kg: 0.2, tank_time_s: 2.0, grain_kg: 0.1 };
    /// let motor = Propulsion { motor, model, delay_s: None, mass_flow: hybrid };
    /// // At 1 s: half the tank drained, an eighth of the impulse (and of the grain) burnt.
    /// let (oxidizer, grain) = motor.propellant_left_kg(1.0);
    /// assert!((oxidizer - 0.1).abs() < 1e-12 && (grain - 0.0875).abs() < 1e-12);
    /// assert!((motor.mass_kg(1.0) - (0.1 + 0.1875)).abs() < 1e-12);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn propellant_left_kg(&self, time_s: f64) -> (f64, f64) {
        let (oxidizer, rest) = self.burned_kg(time_s);
        match self.mass_flow {
            MassFlow::Hybrid {
                oxidizer_kg,
                grain_kg,
                ..
            } => (oxidizer_kg - oxidizer, grain_kg - rest),
            _ => (0.0, self.motor.propellant_mass_kg - rest),
        }
    }

    /// Thrust and motor mass at `time_s` together (the curve looked up once), the values of
    /// [`Propulsion::thrust_n`] and [`Propulsion::mass_kg`].
    pub fn thrust_and_mass_kg(&self, time_s: f64) -> (f64, f64) {
        let burn_end = self.model.burn_end_s();
        if time_s > burn_end && !matches!(self.mass_flow, MassFlow::Hybrid { .. }) {
            // Spent: no thrust past the curve's end, every kilogram of propellant gone.
            return (
                0.0,
                self.motor.total_mass_kg - (0.0 + self.motor.propellant_mass_kg),
            );
        }
        if self.mass_flow == MassFlow::Impulse && time_s >= burn_end {
            return (self.thrust_n(time_s), self.mass_kg(time_s));
        }
        let (thrust, impulse) = self.model.thrust_and_impulse(time_s);
        let (oxidizer, rest) = self.burned_given(time_s, || impulse);
        (thrust, self.motor.total_mass_kg - (oxidizer + rest))
    }

    /// Propellant burnt by `time_s`, kg: (a hybrid's oxidiser, the rest).
    fn burned_kg(&self, time_s: f64) -> (f64, f64) {
        self.burned_given(time_s, || self.model.impulse_ns(time_s))
    }

    /// [`Propulsion::burned_kg`] with the impulse delivered by then, N·s, from `impulse_ns`.
    fn burned_given(&self, time_s: f64, impulse_ns: impl Fn() -> f64) -> (f64, f64) {
        let total = self.model.total_impulse_ns();
        let with_impulse = |kg: f64| kg - propellant_left_kg(kg, impulse_ns(), total);
        let share = |t: f64, over: f64| {
            if over > 0.0 {
                (t / over).clamp(0.0, 1.0)
            } else {
                1.0
            }
        };
        match self.mass_flow {
            MassFlow::Impulse => (0.0, with_impulse(self.motor.propellant_mass_kg)),
            MassFlow::Linear => (
                0.0,
                self.motor.propellant_mass_kg * share(time_s, self.model.burn_end_s()),
            ),
            MassFlow::Hybrid {
                oxidizer_kg,
                tank_time_s,
                grain_kg,
            } => (
                oxidizer_kg * share(time_s, tank_time_s),
                with_impulse(grain_kg),
            ),
        }
    }

    /// When the last propellant is gone, s: the curve's end, or a hybrid's tank time if later.
    pub fn spent_s(&self) -> f64 {
        match self.mass_flow {
            MassFlow::Hybrid { tank_time_s, .. } => self.model.burn_end_s().max(tank_time_s),
            _ => self.model.burn_end_s(),
        }
    }

    /// Time of the last curve point, s.
    pub fn burnout_s(&self) -> f64 {
        self.model.burn_end_s()
    }

    /// When its ejection charge fires, s; `None` without one.
    pub(crate) fn ejection_s(&self) -> Option<f64> {
        self.delay_s.map(|d| self.burnout_s() + d)
    }

    /// The curve's points, where a one-motor model's steps end (and its lift-off search looks).
    pub(crate) fn curve_times(&self) -> Vec<f64> {
        self.motor.points.iter().map(|p| p.time_s).collect()
    }

    /// True when the thrust is continuous through `time_s` inside the burn: no step there
    /// (at most one curve point at that time, where it only bends), no ejection charge.
    pub(crate) fn continuous_at(&self, time_s: f64) -> bool {
        let points = &self.motor.points;
        time_s > 0.0
            && time_s < self.burnout_s()
            && points.iter().filter(|p| p.time_s == time_s).count() <= 1
            && self.ejection_s() != Some(time_s)
    }

    /// The curve's points inside the burn where a piecewise-linear thrust only bends (where
    /// [`Propulsion::continuous_at`] holds), increasing; none for the smooth models, whose
    /// curves do not bend there.
    pub(crate) fn kinks(&self) -> impl Iterator<Item = f64> + '_ {
        let points = &self.motor.points;
        let linear = matches!(self.model, AnyThrust::Linear(_));
        let (burnout, ejection) = (self.burnout_s(), self.ejection_s());
        (0..if linear { points.len() } else { 0 })
            .filter(move |&i| {
                let t = points[i].time_s;
                let alone = (i == 0 || points[i - 1].time_s != t)
                    && points.get(i + 1).is_none_or(|next| next.time_s != t);
                alone && t > 0.0 && t < burnout && ejection != Some(t)
            })
            .map(|i| points[i].time_s)
    }

    /// A one-motor model's breakpoints: the curve's points, burnout and the ejection charge.
    pub(crate) fn breakpoints(&self) -> Vec<f64> {
        let mut times = self.curve_times();
        times.push(self.burnout_s());
        times.extend(self.ejection_s());
        times
    }

    /// What happens at breakpoint `t` of a one-motor model: burnout, and the ejection charge
    /// opening the devices of `devices` that deploy at ejection.
    pub(crate) fn at_breakpoint<'d>(
        &self,
        t: f64,
        devices: impl Iterator<Item = (usize, &'d RecoveryDevice)>,
        happenings: &mut crate::engine::Happenings,
    ) {
        if t == self.burnout_s() {
            happenings.event(crate::flight::EventKind::Burnout, None);
        }
        if Some(t) == self.ejection_s() {
            happenings.eject(None);
            happenings.open(devices, |_, device| device.deploy == Deploy::Ejection);
        }
    }
}
