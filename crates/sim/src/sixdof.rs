//! Six-degree-of-freedom flight (DESIGN §8): position and velocity (east, north, up), the
//! attitude as a unit quaternion (body to world), body angular rates. Forces: thrust along the
//! body axis, drag against the air-relative velocity, each part's normal force C_Nα·α at its
//! CP from the air it meets (the body's rotation included, which is what damps pitch and yaw),
//! gravity; wind from any direction, by height. On the rail the rocket slides without turning;
//! under a canopy it is a point mass. Mass, CG and inertia fall with the propellant.

use crate::engine::{
    self, Dynamics, Evaluation, Happenings, Kinematics, Mode, SteadyFall, canopy_descent_mps,
};
use crate::environment::gravity_mps2;
use crate::flight::{Attitude, Environment, Flight, Launch, Sample, Settings, SimError};
use crate::vector::{V3, add, cross, dot, norm, scale, sub};
use crate::vehicle::{Drag, Propulsion, RecoveryDevice};
use thrust_aero::MassProperties;

/// One part's normal-force slope (per radian, on the reference area) and CP (m from the
/// tip), tabulated against Mach (linear between rows, held beyond the ends).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NormalForce {
    /// (Mach, C_Nα, CP) rows in increasing Mach.
    pub rows: Vec<(f64, f64, f64)>,
}

/// A rigid rocket for the 6-DOF model: its aerodynamics and its mass.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidRocket {
    /// Reference area, m².
    pub reference_area_m2: f64,
    /// Drag coasting.
    pub drag: Drag,
    /// Drag with the motor firing.
    pub power_on_drag: Option<Drag>,
    /// Each part that carries normal force.
    pub parts: Vec<NormalForce>,
    /// Everything but the propellant (the motor's hardware included).
    pub dry: MassProperties,
    /// The propellant, loaded (it keeps its place and shape, lighter as it burns); a
    /// hybrid's grain.
    pub propellant: MassProperties,
    /// A hybrid's oxidiser, loaded (draining in place); massless for any other motor.
    pub oxidizer: MassProperties,
    /// Parachutes and streamers.
    pub recovery: Vec<RecoveryDevice>,
    /// Identical motors firing together (a cluster on the axis).
    pub motor_count: u32,
    /// The nozzle exit, from the nose tip, m (where a misaligned thrust acts).
    pub nozzle_m: f64,
    /// The thrust's angle off the axis, rad, and the body-frame direction it leans to, rad.
    pub thrust_misalignment_rad: (f64, f64),
    /// Canted fins' roll against Mach: (Mach, forcing moment per dynamic pressure, m³,
    /// damping moment per ½ρ·v·ω, m⁴).
    pub roll: Vec<(f64, f64, f64)>,
}

/// The 6-DOF state.
///
/// The attitude follows the rocket's axis in a frame that does not spin with the body (an
/// axisymmetric rocket's forces do not depend on how far it has rolled), so a spinning rocket
/// does not force the integrator to resolve every turn; the roll rate is kept, and the roll
/// angle only where a misaligned thrust makes it matter.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RigidState {
    /// East, north, up of the CG from the pad, m.
    pub position_m: [f64; 3],
    /// Velocity (east, north, up), m/s.
    pub velocity_mps: [f64; 3],
    /// Attitude: the unit quaternion (w, x, y, z) taking the non-rolling frame's vectors to
    /// the world; its x is the rocket's axis, toward the nose.
    pub attitude: [f64; 4],
    /// The body's angular velocity in that frame: roll rate about x, pitch and yaw rates
    /// about y and z, rad/s.
    pub rate_radps: [f64; 3],
    /// How far the body has rolled from that frame, rad (tracked with a misaligned thrust
    /// only; else 0).
    pub roll_rad: f64,
}

impl From<[f64; 14]> for RigidState {
    fn from(a: [f64; 14]) -> RigidState {
        RigidState {
            position_m: [a[0], a[1], a[2]],
            velocity_mps: [a[3], a[4], a[5]],
            attitude: [a[6], a[7], a[8], a[9]],
            rate_radps: [a[10], a[11], a[12]],
            roll_rad: a[13],
        }
    }
}

impl From<RigidState> for [f64; 14] {
    fn from(y: RigidState) -> [f64; 14] {
        let (p, v, q, w) = (y.position_m, y.velocity_mps, y.attitude, y.rate_radps);
        [
            p[0], p[1], p[2], v[0], v[1], v[2], q[0], q[1], q[2], q[3], w[0], w[1], w[2],
            y.roll_rad,
        ]
    }
}

/// The rotation matrix of the quaternion `q` (rows: world east, north, up), which turns
/// several vectors an evaluation needs more cheaply than the quaternion itself. For a
/// quaternion off unit length it scales by |q|², as the quaternion product q·v·q* does.
fn matrix(q: [f64; 4]) -> [V3; 3] {
    let [w, x, y, z] = q;
    let (xx, yy, zz, ww) = (x * x, y * y, z * z, w * w);
    let (xy, xz, yz, wx, wy, wz) = (x * y, x * z, y * z, w * x, w * y, w * z);
    [
        [ww + xx - yy - zz, 2.0 * (xy - wz), 2.0 * (xz + wy)],
        [2.0 * (xy + wz), ww - xx + yy - zz, 2.0 * (yz - wx)],
        [2.0 * (xz - wy), 2.0 * (yz + wx), ww - xx - yy + zz],
    ]
}

fn times(m: &[V3; 3], v: V3) -> V3 {
    [dot(m[0], v), dot(m[1], v), dot(m[2], v)]
}

fn transpose_times(m: &[V3; 3], v: V3) -> V3 {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// The attitude whose body x points along `d` (unit), turning by the shortest arc from east.
pub fn attitude_along(d: V3) -> [f64; 4] {
    let x = [1.0, 0.0, 0.0];
    let c = dot(x, d);
    if c < -1.0 + 1e-12 {
        return [0.0, 0.0, 0.0, 1.0];
    }
    let axis = cross(x, d);
    let w = 1.0 + c;
    let n = (w * w + dot(axis, axis)).sqrt();
    [w / n, axis[0] / n, axis[1] / n, axis[2] / n]
}

/// The two figures of (Mach, a, b) rows at `mach`: linear between rows, held beyond the
/// ends; `None` without rows.
fn interpolated(rows: &[(f64, f64, f64)], mach: f64) -> Option<(f64, f64)> {
    mach_cell(rows, mach).and_then(|cell| read_cell(rows, cell))
}

/// Where a Mach number falls among rows of (Mach, a, b): at or before the first row, between
/// rows i − 1 and i at this fraction of the way, or past the last.
#[derive(Debug, Clone, Copy, PartialEq)]
enum MachCell {
    First,
    Between(usize, f64),
    Last,
}

/// The cell of `mach` in `rows`; `None` without rows.
fn mach_cell(rows: &[(f64, f64, f64)], mach: f64) -> Option<MachCell> {
    let first = rows.first()?;
    if mach <= first.0 {
        return Some(MachCell::First);
    }
    let i = crate::table::partition_point_near(rows, |r| r.0, mach, |r| r.0 < mach);
    Some(match (rows.get(i.wrapping_sub(1)), rows.get(i)) {
        (Some(a), Some(b)) if b.0 > a.0 => MachCell::Between(i, (mach - a.0) / (b.0 - a.0)),
        _ => MachCell::Last,
    })
}

/// The two figures of `rows` in `cell` (found in these rows, or in rows of the same Machs).
fn read_cell(rows: &[(f64, f64, f64)], cell: MachCell) -> Option<(f64, f64)> {
    let held = |row: Option<&(f64, f64, f64)>| row.map(|r| (r.1, r.2));
    match cell {
        MachCell::First => held(rows.first()),
        MachCell::Between(i, f) => match (rows.get(i.wrapping_sub(1)), rows.get(i)) {
            (Some(a), Some(b)) => Some((a.1 + f * (b.1 - a.1), a.2 + f * (b.2 - a.2))),
            _ => held(rows.last()),
        },
        MachCell::Last => held(rows.last()),
    }
}

/// True when every table of `tables` has the Machs of the first: one look-up serves all.
fn same_machs<'t>(mut tables: impl Iterator<Item = &'t [(f64, f64, f64)]>) -> bool {
    let Some(first) = tables.next() else {
        return true;
    };
    tables.all(|rows| rows.len() == first.len() && rows.iter().zip(first).all(|(r, f)| r.0 == f.0))
}

/// The rail's direction (east, north, up) for `launch`.
fn rail_direction(launch: &Launch) -> V3 {
    let (el, hd) = (
        launch.elevation_deg.to_radians(),
        launch.heading_deg.to_radians(),
    );
    [el.cos() * hd.sin(), el.cos() * hd.cos(), el.sin()]
}

struct SixDof<'a> {
    rocket: &'a RigidRocket,
    propulsion: &'a Propulsion,
    environment: &'a Environment,
    /// Sine and cosine of the launch heading.
    heading: (f64, f64),
    rail: V3,
    /// Cosine and sine of the thrust's tilt off the axis, and the body direction it leans
    /// to, rad; `None` when it is aligned.
    misalignment: Option<(f64, f64, f64)>,
    /// Rescale the quaternion to unit length after each accepted step (always, but in the
    /// test that measures the drift without it).
    keep_unit: bool,
    /// The wind (east, north, up) when it does not change with height, m/s.
    steady_wind: Option<V3>,
    /// The rocket once its propellant is gone, and from when.
    burnt_out: (f64, MassProperties),
    /// Every part's normal-force table is against the same Machs (the airframe's are): each
    /// evaluation finds its Mach's place once, in the first.
    parts_share_machs: bool,
}

impl<'a> SixDof<'a> {
    /// The model of `rocket` flown off `launch`'s rail.
    fn new(
        rocket: &'a RigidRocket,
        propulsion: &'a Propulsion,
        environment: &'a Environment,
        launch: &Launch,
    ) -> SixDof<'a> {
        let (tilt, toward) = rocket.thrust_misalignment_rad;
        SixDof {
            rocket,
            propulsion,
            environment,
            heading: launch.heading_deg.to_radians().sin_cos(),
            rail: rail_direction(launch),
            misalignment: (tilt != 0.0).then(|| (tilt.cos(), tilt.sin(), toward)),
            keep_unit: true,
            steady_wind: (!environment.wind_varies()).then(|| {
                let (east, north) = environment.wind_east_north_mps(environment.site_altitude_m);
                [east, north, 0.0]
            }),
            burnt_out: (
                propulsion.spent_s(),
                MassProperties::combine(&[rocket.dry, rocket.propellant.scaled(0.0)]),
            ),
            parts_share_machs: same_machs(rocket.parts.iter().map(|p| p.rows.as_slice())),
        }
    }

    fn count(&self) -> f64 {
        f64::from(self.rocket.motor_count.max(1))
    }

    fn thrust_n(&self, t: f64) -> f64 {
        self.propulsion.thrust_n(t) * self.count()
    }

    fn mass_at(&self, t: f64) -> MassProperties {
        if t >= self.burnt_out.0 {
            return self.burnt_out.1;
        }
        let (oxidizer_kg, rest_kg) = self.propulsion.propellant_left_kg(t);
        let share = |left_kg: f64, full: &MassProperties| {
            if full.mass_kg > 0.0 {
                (left_kg.max(0.0) * self.count() / full.mass_kg).clamp(0.0, 1.0)
            } else {
                0.0
            }
        };
        let (rocket, rest) = (self.rocket, share(rest_kg, &self.rocket.propellant));
        if rocket.oxidizer.mass_kg > 0.0 {
            let oxidizer = share(oxidizer_kg, &rocket.oxidizer);
            MassProperties::combine(&[
                rocket.dry,
                rocket.propellant.scaled(rest),
                rocket.oxidizer.scaled(oxidizer),
            ])
        } else {
            MassProperties::combine(&[rocket.dry, rocket.propellant.scaled(rest)])
        }
    }

    fn wind(&self, up_m: f64) -> V3 {
        if let Some(wind) = self.steady_wind {
            return wind;
        }
        let (e, n) = self
            .environment
            .wind_east_north_mps(self.environment.site_altitude_m + up_m);
        [e, n, 0.0]
    }

    fn plane(&self, east: f64, north: f64) -> (f64, f64) {
        let (sin, cos) = self.heading;
        (east * sin + north * cos, east * cos - north * sin)
    }
}

impl Dynamics<14> for SixDof<'_> {
    type State = RigidState;

    fn kinematics(&self, y: &RigidState) -> Kinematics {
        let (p, v) = (y.position_m, y.velocity_mps);
        let (down, cross) = self.plane(p[0], p[1]);
        let (down_v, cross_v) = self.plane(v[0], v[1]);
        Kinematics {
            downrange_m: down,
            altitude_m: p[2],
            horizontal_velocity_mps: down_v,
            vertical_velocity_mps: v[2],
            crossrange_m: cross,
            crossrange_velocity_mps: cross_v,
        }
    }

    fn evaluate(
        &self,
        mode: &Mode,
        t: f64,
        y: &RigidState,
        thrust_time_s: f64,
    ) -> Evaluation<RigidState> {
        let environment = self.environment;
        let (p, v, q, w) = (y.position_m, y.velocity_mps, y.attitude, y.rate_radps);
        let altitude_asl = environment.site_altitude_m + p[2];
        let air = environment.atmosphere.air(altitude_asl);
        let g = gravity_mps2(environment.body, environment.gravity, altitude_asl);
        let body = self.mass_at(t);
        let m = body.mass_kg;
        let thrust = self.thrust_n(thrust_time_s);
        let air_velocity = sub(v, self.wind(p[2]));
        let air_speed = norm(air_velocity);
        let mach = air.speed_of_sound_mps.map(|a| air_speed / a);
        let rho = air.density_kgpm3;
        let dynamic = 0.5 * rho * air_speed * air_speed;
        let area = self.rocket.reference_area_m2;
        let drag_model = match &self.rocket.power_on_drag {
            Some(power_on) if thrust > 0.0 => power_on,
            _ => &self.rocket.drag,
        };
        let mut drag_area = drag_model.cd(mach) * area;
        let canopy = self
            .rocket
            .recovery
            .iter()
            .enumerate()
            .any(|(i, _)| mode.is_deployed(i));
        for (i, device) in self.rocket.recovery.iter().enumerate() {
            if mode.is_deployed(i) {
                drag_area += device.drag_area_m2;
            }
        }
        let drag = dynamic * drag_area;
        let turn_matrix = matrix(q);
        let axis = [turn_matrix[0][0], turn_matrix[1][0], turn_matrix[2][0]];
        let mut force = scale(air_velocity, -0.5 * rho * air_speed * drag_area);
        let mut torque_world = [0.0; 3];
        let (mut dq, mut dw, mut droll) = ([0.0; 4], [0.0; 3], 0.0);
        let on_rail = mode.on_rail;
        if !on_rail && !canopy {
            if let Some((cos_tilt, sin_tilt, toward)) = self.misalignment {
                // The lean turns with the body.
                let (sin, cos) = (toward + y.roll_rad).sin_cos();
                let push = scale(
                    times(&turn_matrix, [cos_tilt, sin_tilt * cos, sin_tilt * sin]),
                    thrust,
                );
                force = add(force, push);
                let nozzle = scale(axis, -(self.rocket.nozzle_m - body.cg_m));
                torque_world = add(torque_world, cross(nozzle, push));
                droll = w[0];
            } else {
                force = add(force, scale(axis, thrust));
            }
            let omega_world = times(&turn_matrix, w);
            let mach_now = mach.unwrap_or(0.0);
            let shared_cell = match self.rocket.parts.first() {
                Some(first) if self.parts_share_machs => mach_cell(&first.rows, mach_now),
                _ => None,
            };
            for part in &self.rocket.parts {
                let cell = shared_cell.or_else(|| mach_cell(&part.rows, mach_now));
                let (cna, cp) = cell
                    .and_then(|cell| read_cell(&part.rows, cell))
                    .unwrap_or((0.0, 0.0));
                // The part's CP relative to the CG (aft of the CG is against the axis).
                let r = scale(axis, -(cp - body.cg_m));
                let local = add(air_velocity, cross(omega_world, r));
                let along = dot(local, axis);
                let across = sub(local, scale(axis, along));
                // Normal force C_Nα·sin α·q·A against the cross-flow of the air it meets.
                let n = scale(across, -0.5 * rho * area * cna * norm(local));
                force = add(force, n);
                torque_world = add(torque_world, cross(r, n));
            }
            let mut torque = transpose_times(&turn_matrix, torque_world);
            // Canted fins: a roll forcing against the damping of the spin itself.
            if let Some((forcing, damping)) = interpolated(&self.rocket.roll, mach_now) {
                let v_along = dot(air_velocity, axis).abs();
                torque[0] += dynamic * forcing - 0.5 * rho * v_along * damping * w[0];
            }
            let (ix, it) = (
                body.inertia_roll_kgm2.max(1e-12),
                body.inertia_longitudinal_kgm2.max(1e-12),
            );
            // Euler's equations in the frame, which turns at (0, w1, w2): the body's
            // angular momentum I·w changes by the torque less frame × momentum.
            let iw = [ix * w[0], it * w[1], it * w[2]];
            let frame = [0.0, w[1], w[2]];
            let gyro = cross(frame, iw);
            dw = [
                (torque[0] - gyro[0]) / ix,
                (torque[1] - gyro[1]) / it,
                (torque[2] - gyro[2]) / it,
            ];
            dq = [
                0.5 * (-q[2] * w[1] - q[3] * w[2]),
                0.5 * (q[2] * w[2] - q[3] * w[1]),
                0.5 * (q[0] * w[1] - q[1] * w[2]),
                0.5 * (q[0] * w[2] + q[1] * w[1]),
            ];
        } else if on_rail {
            force = add(force, scale(self.rail, thrust));
        } else {
            force = add(force, scale(axis, thrust));
        }
        let mut acceleration = add(scale(force, 1.0 / m), [0.0, 0.0, -g]);
        if on_rail {
            // Guided: only the part along the rail moves it.
            acceleration = scale(self.rail, dot(acceleration, self.rail));
        }
        let ascending = mode.apogee.is_none();
        let mut velocity = v;
        if ascending && p[2] <= 0.0 && v[2] <= 0.0 && acceleration[2] < 0.0 {
            acceleration = [0.0; 3];
            velocity = [0.0; 3];
        }
        let speed = norm(v);
        let along = if speed > 0.0 {
            dot(acceleration, v) / speed
        } else {
            acceleration[2]
        };
        let (down, cross) = self.plane(p[0], p[1]);
        let (down_v, _) = self.plane(v[0], v[1]);
        Evaluation {
            derivative: RigidState {
                position_m: velocity,
                velocity_mps: acceleration,
                attitude: dq,
                rate_radps: dw,
                roll_rad: droll,
            },
            sample: Sample {
                t_s: t,
                altitude_m: p[2],
                vertical_velocity_mps: v[2],
                acceleration_mps2: along,
                mass_kg: m,
                thrust_n: thrust,
                drag_n: drag,
                mach,
                dynamic_pressure_pa: dynamic,
                downrange_m: down,
                crossrange_m: cross,
                horizontal_velocity_mps: down_v,
                attitude: (!canopy).then(|| {
                    let turn = if on_rail {
                        [0.0; 3]
                    } else {
                        times(&turn_matrix, [0.0, w[1], w[2]])
                    };
                    Attitude {
                        axis,
                        air_velocity_mps: air_velocity,
                        turn_rate_radps: turn,
                        roll_rate_radps: if on_rail { 0.0 } else { w[0] },
                    }
                }),
            },
        }
    }

    fn speed_rate(&self, y: &RigidState, f: &RigidState) -> f64 {
        let speed = norm(y.velocity_mps);
        if speed > 0.0 {
            dot(y.velocity_mps, f.velocity_mps) / speed
        } else {
            norm(f.velocity_mps)
        }
    }

    fn q_rate(&self, y: &RigidState, f: &RigidState) -> f64 {
        let (density, slope) = self
            .environment
            .atmosphere
            .density_and_slope(self.environment.site_altitude_m + y.position_m[2]);
        let air = sub(y.velocity_mps, self.wind(y.position_m[2]));
        0.5 * slope * y.velocity_mps[2] * dot(air, air) + density * dot(air, f.velocity_mps)
    }

    fn rail_distance_m(&self, y: &RigidState) -> f64 {
        dot(y.position_m, self.rail)
    }

    fn breakpoints(&self) -> Vec<f64> {
        self.propulsion.breakpoints()
    }

    fn devices(&self) -> impl Iterator<Item = (usize, &RecoveryDevice)> {
        self.rocket.recovery.iter().enumerate()
    }

    fn at_breakpoint(&mut self, t: f64, _y: &RigidState, happenings: &mut Happenings) -> bool {
        self.propulsion.at_breakpoint(t, self.devices(), happenings);
        false
    }

    fn final_burnout_s(&self) -> f64 {
        self.propulsion.burnout_s()
    }

    fn drift_mps(&self, _y: &RigidState) -> (f64, f64) {
        // The state carries the horizontal motion under a canopy itself.
        (0.0, 0.0)
    }

    fn steady_fall(&self, mode: &Mode, t: f64, altitude_m: f64) -> Option<SteadyFall> {
        // Under a canopy the body is a point mass: weight against its drag and the canopies'.
        let mut canopies = 0.0;
        let mut any = false;
        for (i, device) in self.rocket.recovery.iter().enumerate() {
            if mode.is_deployed(i) {
                canopies += device.drag_area_m2;
                any = true;
            }
        }
        if !any {
            return None;
        }
        let descent_mps = canopy_descent_mps(
            self.environment,
            altitude_m,
            self.mass_at(t).mass_kg,
            (&self.rocket.drag, self.rocket.reference_area_m2),
            canopies,
        )?;
        let wind = self.wind(altitude_m);
        Some(SteadyFall {
            descent_mps,
            drift_mps: self.plane(wind[0], wind[1]),
        })
    }

    fn settled(&self, y: &RigidState, altitude_m: f64, fall: &SteadyFall) -> RigidState {
        let wind = self.wind(altitude_m);
        let mut settled = *y;
        settled.position_m[2] = altitude_m;
        settled.velocity_mps = [wind[0], wind[1], -fall.descent_mps];
        settled
    }

    fn pad_times(&self) -> Vec<f64> {
        self.propulsion.curve_times()
    }

    fn pad_thrust_and_mass_kg(&self, t: f64) -> (f64, f64) {
        (self.thrust_n(t), self.mass_at(t).mass_kg)
    }

    fn rail_sine(&self) -> f64 {
        self.rail[2]
    }

    fn project(&self, y: &mut RigidState) {
        if !self.keep_unit {
            return;
        }
        let q = y.attitude;
        let n = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        if n > 0.0 {
            y.attitude = [q[0] / n, q[1] / n, q[2] / n, q[3] / n];
        }
    }

    fn initial_state(&self) -> RigidState {
        RigidState {
            attitude: attitude_along(self.rail),
            ..RigidState::default()
        }
    }
}

/// Flies a rigid rocket in 6-DOF: on the rail until it has run `launch.guided_length_m`,
/// then free; a canopy makes it a point mass.
pub fn fly_six_dof(
    rocket: &RigidRocket,
    propulsion: &Propulsion,
    environment: &Environment,
    launch: &Launch,
    settings: &Settings,
) -> Result<Flight, SimError> {
    if rocket.recovery.len() > 64 {
        return Err(SimError::Input("at most 64 recovery devices".into()));
    }
    let positive = |x: f64| x.is_finite() && x > 0.0;
    if !positive(rocket.dry.mass_kg) || !positive(rocket.reference_area_m2) {
        return Err(SimError::Input(
            "a 6-DOF rocket needs a mass and a reference area above 0".into(),
        ));
    }
    let burnout_s = propulsion.burnout_s();
    let mut model = SixDof::new(rocket, propulsion, environment, launch);
    let (track, t0, opening) = engine::fly_from_pad(&mut model, environment, launch, settings)?;
    Ok(engine::assemble(track, t0, opening, burnout_s, environment))
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use crate::environment::{Atmosphere, Body, GravityModel};

    #[test]
    fn one_mach_look_up_reads_every_table_on_the_same_machs() {
        // A nose's and a fin set's (Mach, C_Nα, CP) rows on one grid, as the airframe builds.
        let nose = [(0.0, 2.0, 0.02), (0.5, 2.1, 0.021), (1.0, 2.4, 0.025)];
        let fins = [(0.0, 9.0, 0.30), (0.5, 9.6, 0.31), (1.0, 7.5, 0.29)];
        assert!(same_machs([&nose[..], &fins[..]].into_iter()));
        for mach in [-0.1, 0.0, 0.2, 0.5, 0.75, 1.0, 1.4] {
            let cell = mach_cell(&nose, mach);
            for rows in [&nose[..], &fins[..]] {
                let shared = cell.and_then(|c| read_cell(rows, c));
                let own = interpolated(rows, mach);
                assert_eq!(shared, own, "Mach {mach}");
            }
        }
        // By hand, a quarter of the way from Mach 0.5 to 1: the fins' C_Nα 9.6 − 0.25 · 2.1.
        let quarter = mach_cell(&nose, 0.625).and_then(|c| read_cell(&fins, c));
        assert_eq!(quarter.map(|(cna, _)| cna), Some(9.6 - 0.25 * 2.1));
        // Another grid, or another length: each table looks up its own.
        let coarse = [(0.0, 9.0, 0.30), (1.0, 7.5, 0.29)];
        let shifted = [(0.0, 9.0, 0.30), (0.6, 9.6, 0.31), (1.0, 7.5, 0.29)];
        assert!(!same_machs([&nose[..], &coarse[..]].into_iter()));
        assert!(!same_machs([&nose[..], &shifted[..]].into_iter()));
        assert!(same_machs(std::iter::empty()));
        assert_eq!(mach_cell(&[], 0.3), None);
    }

    // The quaternion's own rotation, to check the matrix against.
    /// `v` (body) in the world, by the unit quaternion `q`.
    fn rotate(q: [f64; 4], v: V3) -> V3 {
        let u = [q[1], q[2], q[3]];
        let t = scale(cross(u, v), 2.0);
        add(add(v, scale(t, q[0])), cross(u, t))
    }

    /// `v` (world) in the body, by the unit quaternion `q`.
    fn unrotate(q: [f64; 4], v: V3) -> V3 {
        rotate([q[0], -q[1], -q[2], -q[3]], v)
    }

    #[test]
    fn the_matrix_turns_vectors_as_the_quaternion_does() {
        let n = (0.3f64 * 0.3 + 0.5 * 0.5 + 0.7 * 0.7 + 0.2 * 0.2).sqrt();
        let q = [0.3 / n, -0.5 / n, 0.7 / n, 0.2 / n];
        let m = matrix(q);
        for v in [[1.0, 0.0, 0.0], [0.2, -1.3, 0.7]] {
            let (a, b) = (rotate(q, v), times(&m, v));
            assert!(norm(sub(a, b)) < 1e-14, "{a:?} {b:?}");
            let (c, d) = (unrotate(q, v), transpose_times(&m, v));
            assert!(norm(sub(c, d)) < 1e-14, "{c:?} {d:?}");
        }
    }

    #[test]
    fn quaternions_turn_vectors_as_rotations_do() {
        let up = attitude_along([0.0, 0.0, 1.0]);
        let axis = rotate(up, [1.0, 0.0, 0.0]);
        assert!((axis[2] - 1.0).abs() < 1e-15 && axis[0].abs() < 1e-15);
        let back = unrotate(up, axis);
        assert!((back[0] - 1.0).abs() < 1e-15);
    }

    /// A one-second motor (long spent by the time the tests look).
    fn propulsion() -> Propulsion {
        let motor = thrust_parser::read_eng("T1 18 70 0 0.01 0.03 Test\n0.1 10\n1.0 0\n")
            .unwrap()
            .remove(0)
            .value;
        let model =
            thrust_interp::AnyThrust::new(&motor, thrust_interp::ModelKind::Linear).unwrap();
        Propulsion {
            motor,
            model,
            delay_s: None,
            mass_flow: crate::MassFlow::Impulse,
        }
    }

    fn environment(atmosphere: Atmosphere, g: f64) -> Environment {
        Environment {
            body: Body {
                radius_m: 6.371e6,
                surface_gravity_mps2: g,
            },
            gravity: GravityModel::Constant,
            atmosphere,
            site_altitude_m: 0.0,
            wind_mps: 0.0,
            wind_from_deg: 0.0,
        }
    }

    fn rocket(parts: Vec<NormalForce>, mass_kg: f64, longitudinal: f64, roll: f64) -> RigidRocket {
        RigidRocket {
            reference_area_m2: 0.01,
            drag: Drag::Constant(0.0),
            power_on_drag: None,
            parts,
            dry: MassProperties {
                mass_kg,
                cg_m: 1.0,
                inertia_longitudinal_kgm2: longitudinal,
                inertia_roll_kgm2: roll,
            },
            propellant: MassProperties::default(),
            oxidizer: MassProperties::default(),
            recovery: Vec::new(),
            motor_count: 1,
            nozzle_m: 2.0,
            thrust_misalignment_rad: (0.0, 0.0),
            roll: Vec::new(),
        }
    }

    /// RK4 on the model's own derivative, free flight (off the rail, no canopy).
    fn integrate(
        model: &SixDof<'_>,
        mut y: RigidState,
        t0: f64,
        dt: f64,
        steps: usize,
        mut each: impl FnMut(f64, &RigidState),
    ) -> RigidState {
        let mode = Mode {
            deployed: 0,
            on_rail: false,
            apogee: Some((0.0, 0.0)),
        };
        let f = |t: f64, y: &RigidState| -> [f64; 14] {
            model.evaluate(&mode, t, y, t).derivative.into()
        };
        let mut t = t0;
        for _ in 0..steps {
            let a: [f64; 14] = y.into();
            let k1 = f(t, &y);
            let at = |k: &[f64; 14], h: f64| -> RigidState {
                let mut out = a;
                for i in 0..14 {
                    out[i] += h * k[i];
                }
                RigidState::from(out)
            };
            let k2 = f(t + dt / 2.0, &at(&k1, dt / 2.0));
            let k3 = f(t + dt / 2.0, &at(&k2, dt / 2.0));
            let k4 = f(t + dt, &at(&k3, dt));
            let mut next = a;
            for i in 0..14 {
                next[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            y = RigidState::from(next);
            t += dt;
            each(t, &y);
        }
        y
    }

    #[test]
    fn a_free_rigid_body_keeps_its_angular_momentum_and_energy() {
        // In vacuum, long after burnout: only Euler's equations turn it.
        let environment = environment(Atmosphere::Vacuum, 9.80665);
        let propulsion = propulsion();
        let body = rocket(Vec::new(), 2.0, 0.5, 0.1);
        let launch = Launch {
            guided_length_m: 0.0,
            elevation_deg: 80.0,
            heading_deg: 30.0,
            hold_down_s: 0.0,
        };
        let model = SixDof::new(&body, &propulsion, &environment, &launch);
        let start = RigidState {
            attitude: attitude_along(rail_direction(&launch)),
            rate_radps: [3.0, 0.4, -0.2],
            ..RigidState::default()
        };
        let inertia = [0.1, 0.5, 0.5];
        let momentum = |y: &RigidState| {
            rotate(
                y.attitude,
                [
                    inertia[0] * y.rate_radps[0],
                    inertia[1] * y.rate_radps[1],
                    inertia[2] * y.rate_radps[2],
                ],
            )
        };
        let energy = |y: &RigidState| {
            0.5 * (0..3)
                .map(|i| inertia[i] * y.rate_radps[i].powi(2))
                .sum::<f64>()
        };
        let (l0, e0) = (momentum(&start), energy(&start));
        let end = integrate(&model, start, 5.0, 1e-4, 50_000, |_, _| {});
        let (l1, e1) = (momentum(&end), energy(&end));
        assert!(norm(sub(l1, l0)) < 1e-8 * norm(l0), "{l0:?} -> {l1:?}");
        assert!((e1 - e0).abs() < 1e-8 * e0, "{e0} -> {e1}");
        let q = end.attitude;
        let length = (q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]).sqrt();
        assert!((length - 1.0).abs() < 1e-9, "{length}");
    }

    #[test]
    fn a_stable_rocket_oscillates_in_pitch_as_the_linearised_equations_say() {
        // 200 m/s through sea-level air of 1.225 kg/m³ (set by hand: an isothermal layer),
        // no gravity, no drag; one part of C_Nα 10/rad acting 0.3 m behind the CG. Heavy,
        // so the flight path hardly turns: pitch alone, ω² = q A C_Nα ℓ / I with the
        // rotation's own damping c = ρ V A C_Nα ℓ² / (2 I).
        let environment = environment(
            Atmosphere::Us1976 {
                temperature_offset_k: 0.0,
            },
            0.0,
        );
        let propulsion = propulsion();
        let (cna, arm, inertia, speed) = (10.0, 0.3, 5.0, 200.0);
        let part = NormalForce {
            rows: vec![(0.0, cna, 1.0 + arm), (5.0, cna, 1.0 + arm)],
        };
        let body = rocket(vec![part], 1e5, inertia, 1.0);
        let launch = Launch {
            guided_length_m: 0.0,
            elevation_deg: 0.0,
            heading_deg: 90.0,
            hold_down_s: 0.0,
        };
        let model = SixDof::new(&body, &propulsion, &environment, &launch);
        // Flying east at 200 m/s, the nose 0.02 rad up.
        let tilt = 0.02f64;
        let start = RigidState {
            position_m: [0.0, 0.0, 0.0],
            velocity_mps: [speed, 0.0, 0.0],
            attitude: attitude_along([tilt.cos(), 0.0, tilt.sin()]),
            rate_radps: [0.0; 3],
            roll_rad: 0.0,
        };
        let air = environment.atmosphere.air(0.0);
        let q = 0.5 * air.density_kgpm3 * speed * speed;
        let omega_n = (q * 0.01 * cna * arm / inertia).sqrt();
        let damping = air.density_kgpm3 * speed * 0.01 * cna * arm * arm / (2.0 * inertia);
        let omega_d = (omega_n * omega_n - damping * damping / 4.0).sqrt();
        let mut crossings = Vec::new();
        let mut previous = 0.0f64;
        integrate(&model, start, 2.0, 1e-4, 20_000, |t, y| {
            let pitch = rotate(y.attitude, [1.0, 0.0, 0.0])[2];
            if previous > 0.0 && pitch <= 0.0 {
                crossings.push(t);
            }
            previous = pitch;
        });
        assert!(crossings.len() >= 3, "{crossings:?}");
        let period = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
        let expected = 2.0 * std::f64::consts::PI / omega_d;
        assert!(
            (period - expected).abs() < 0.01 * expected,
            "period {period} vs {expected}"
        );
    }

    #[test]
    fn the_quaternion_drifts_within_the_tolerance_unprojected_and_not_at_all_projected() {
        // A spinning, weathercocking flight to apogee under DP45: the recorded axis is
        // q·x·q*, whose length is |q|² for any quaternion.
        let environment = environment(
            Atmosphere::Us1976 {
                temperature_offset_k: 0.0,
            },
            9.80665,
        );
        let propulsion = propulsion();
        let part = NormalForce {
            rows: vec![(0.0, 8.0, 1.15), (2.0, 8.0, 1.15)],
        };
        let mut body = rocket(vec![part], 0.05, 2e-3, 2e-5);
        body.drag = Drag::Constant(0.5);
        body.roll = vec![(0.0, 2e-6, 2e-6), (2.0, 2e-6, 2e-6)];
        body.thrust_misalignment_rad = (0.01, 0.3);
        let launch = Launch {
            guided_length_m: 0.5,
            elevation_deg: 80.0,
            heading_deg: 30.0,
            hold_down_s: 0.0,
        };
        let rtol = 1e-8;
        let settings = Settings {
            method: crate::integrator::Method::Dp45,
            dt_s: 1e-3,
            rtol,
            atol: rtol,
            stop: crate::flight::Stop::Apogee,
            max_time_s: 100.0,
            record: true,
            steady_descent: false,
            coast_method: None,
            coast_tolerances: None,
            interpolated_events: false,
            impulse_frame: false,
            maxima: true,
            deadline: None,
        };
        let drift = |keep_unit: bool| {
            let mut model = SixDof::new(&body, &propulsion, &environment, &launch);
            model.keep_unit = keep_unit;
            let (track, _, _) =
                engine::fly_from_pad(&mut model, &environment, &launch, &settings).unwrap();
            let attitudes: Vec<_> = track.samples.iter().filter_map(|s| s.attitude).collect();
            assert!(attitudes.len() > 50, "{}", attitudes.len());
            let spin = attitudes
                .iter()
                .map(|a| a.roll_rate_radps.abs())
                .fold(0.0, f64::max);
            assert!(spin > 1.0, "the fins spin it: {spin} rad/s");
            attitudes
                .iter()
                .map(|a| (norm(a.axis).sqrt() - 1.0).abs())
                .fold(0.0, f64::max)
        };
        let (free, kept) = (drift(false), drift(true));
        assert!(free < 100.0 * rtol, "unprojected |q| drifts by {free}");
        assert!(kept < 1e-12, "projected |q| drifts by {kept}");
        assert!(free > kept, "{free} vs {kept}");
    }

    #[test]
    fn canted_fins_spin_it_up_to_the_rate_forcing_and_damping_balance_at() {
        // Flying level at 200 m/s, no gravity, drag or normal force: the roll moment
        // ½ρv²F − ½ρvDω settles at ω = vF/D.
        let environment = environment(
            Atmosphere::Us1976 {
                temperature_offset_k: 0.0,
            },
            0.0,
        );
        let propulsion = propulsion();
        let (forcing, damping, speed) = (1e-5, 1e-4, 200.0);
        let mut body = rocket(Vec::new(), 10.0, 1.0, 0.01);
        body.roll = vec![(0.0, forcing, damping), (5.0, forcing, damping)];
        let launch = Launch {
            guided_length_m: 0.0,
            elevation_deg: 0.0,
            heading_deg: 90.0,
            hold_down_s: 0.0,
        };
        let model = SixDof::new(&body, &propulsion, &environment, &launch);
        let start = RigidState {
            velocity_mps: [speed, 0.0, 0.0],
            attitude: attitude_along([1.0, 0.0, 0.0]),
            ..RigidState::default()
        };
        let end = integrate(&model, start, 2.0, 1e-3, 10_000, |_, _| {});
        let expected = speed * forcing / damping;
        assert!(
            (end.rate_radps[0] - expected).abs() < 1e-3 * expected,
            "{} vs {expected}",
            end.rate_radps[0]
        );
    }
}
