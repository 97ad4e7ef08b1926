//! A rocket described by its parts, with its motors: mass and CG over the flight, the static
//! margin at each instant, the `thrust aero` figures, and the stability findings.

use crate::Scenario;
use serde::Serialize;
use thrust_aero::{Airframe, MassProperties};
use thrust_parser::{Diagnostic, Severity};
use thrust_sim::{EventKind, Flight, StagePropulsion};

/// A margin below this many calibers is a warning (`marginal_stability`).
pub const MIN_STABILITY_CAL: f64 = 1.0;
/// A margin above this many calibers is a note (`overstable`: it weathercocks hard).
pub const MAX_STABILITY_CAL: f64 = 3.0;
/// Stability counts while the air speed exceeds this, m/s.
pub const STABILITY_MIN_SPEED_MPS: f64 = 10.0;
/// The Mach `thrust aero` reports at unless asked.
pub const DEFAULT_AERO_MACH: f64 = 0.3;

/// One motor's hardware and propellant as bodies along the axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MotorBody {
    /// The casing and nozzle.
    pub hardware: MassProperties,
    /// The propellant, full (a hybrid's grain).
    pub propellant: MassProperties,
    /// A hybrid's oxidiser, full; massless for any other motor.
    pub oxidizer: MassProperties,
    /// How many of them (a cluster, on the axis).
    pub count: u32,
    /// Its fore end, from the nose tip, m.
    pub fore_m: f64,
    /// Its aft end (the nozzle exit), from the nose tip, m.
    pub aft_m: f64,
    /// Its diameter, m.
    pub diameter_m: f64,
}

impl MotorBody {
    /// With `(oxidizer, rest)` kg of propellant left in each motor, as
    /// [`thrust_sim::Propulsion::propellant_left_kg`] gives them (each body keeps its place
    /// and shape, lighter).
    pub fn with_propellant(&self, (oxidizer_kg, rest_kg): (f64, f64)) -> MassProperties {
        let ratio = |left_kg: f64, full: &MassProperties| {
            if full.mass_kg > 0.0 {
                (left_kg / full.mass_kg).clamp(0.0, 1.0)
            } else {
                0.0
            }
        };
        let n = f64::from(self.count);
        MassProperties::combine(&[
            self.hardware.scaled(n),
            self.propellant.scaled(n * ratio(rest_kg, &self.propellant)),
            self.oxidizer.scaled(n * ratio(oxidizer_kg, &self.oxidizer)),
        ])
    }

    /// Every propellant body full: (oxidizer, rest) kg.
    pub fn full_kg(&self) -> (f64, f64) {
        (self.oxidizer.mass_kg, self.propellant.mass_kg)
    }
}

/// The stages' own dry bodies (parts, packed devices, overrides) and motors, for the mass and
/// CG of whatever stack flies at an instant.
#[derive(Debug, Clone, PartialEq)]
pub struct RocketBody {
    /// Each stage's dry body.
    pub stages: Vec<MassProperties>,
    /// Each stage's motors, if any.
    pub motors: Vec<Option<MotorBody>>,
}

impl RocketBody {
    /// The stack from stage `low` up, with each stage's motors holding the propellant
    /// `left_kg(stage)` gives: (oxidizer, rest), kg.
    pub fn stack(&self, low: usize, left_kg: &dyn Fn(usize) -> (f64, f64)) -> MassProperties {
        let mut items = Vec::new();
        for j in low..self.stages.len() {
            items.push(self.stages[j]);
            if let Some(Some(motor)) = self.motors.get(j) {
                items.push(motor.with_propellant(left_kg(j)));
            }
        }
        MassProperties::combine(&items)
    }

    /// Loaded (every motor full) from stage `low` up.
    pub fn loaded(&self, low: usize) -> MassProperties {
        self.stack(low, &|j| self.motors[j].map_or((0.0, 0.0), |m| m.full_kg()))
    }

    /// Every motor spent, from stage `low` up.
    pub fn burnt(&self, low: usize) -> MassProperties {
        self.stack(low, &|_| (0.0, 0.0))
    }
}

/// The bodies of `scenario`'s stages and motors; `None` unless it is described by parts.
pub fn rocket_body(scenario: &Scenario) -> Option<RocketBody> {
    let full = scenario.spec.stacks.first()?.as_ref()?;
    let counts: Vec<usize> = scenario
        .spec
        .stages
        .iter()
        .map(|s| s.parts.as_ref().map_or(0, |p| p.airframe.parts.len()))
        .collect();
    let mut stages = Vec::new();
    let mut motors = Vec::new();
    for (j, spec) in scenario.spec.stages.iter().enumerate() {
        let own = spec.parts.as_ref()?;
        let offset: usize = counts[j + 1..].iter().sum();
        let mut items: Vec<MassProperties> = full
            .part_masses()
            .iter()
            .skip(offset)
            .take(counts[j])
            .map(|m| m.mass)
            .collect();
        items.extend(own.packed.iter().map(|&(mass_kg, cg_m)| MassProperties {
            mass_kg,
            cg_m,
            ..MassProperties::default()
        }));
        let mut body = MassProperties::combine(&items);
        if let Some(mass) = own.dry_mass_override_kg {
            body = body.with_mass(mass);
        }
        if let Some(cg) = own.cg_override_m {
            body.cg_m = cg;
        }
        if let Some([longitudinal, roll]) = own.inertia_override_kgm2 {
            body.inertia_longitudinal_kgm2 = longitudinal;
            body.inertia_roll_kgm2 = roll;
        }
        stages.push(body);
        let stack = scenario.spec.stacks.get(j)?.as_ref()?;
        motors.push(motor_body(scenario, j, stack));
    }
    Some(RocketBody { stages, motors })
}

/// Stage `j`'s motors as bodies: aft end at `[motor] position_m` (else flush with the
/// stack's aft end), the hardware a thin tube of the motor's size (or `dry_inertia_kgm2`),
/// the propellant a solid cylinder of the motor's size, each at its CG (else mid-length).
fn motor_body(scenario: &Scenario, j: usize, stack: &Airframe) -> Option<MotorBody> {
    motor_body_of(scenario, j, &scenario.stages.get(j)?.propulsion, stack)
}

/// [`motor_body`] for the propulsion `flown` in stage `j` (another motor than the file's, say).
fn motor_body_of(
    scenario: &Scenario,
    j: usize,
    flown: &StagePropulsion,
    stack: &Airframe,
) -> Option<MotorBody> {
    let StagePropulsion::Motors { propulsion, count } = flown else {
        return None;
    };
    let crate::PropulsionSpec::Motors { motor: spec, .. } =
        &scenario.spec.stages.get(j)?.propulsion
    else {
        return None;
    };
    let motor = &propulsion.motor;
    let placement = spec.placement;
    let length = placement.length_m.unwrap_or(motor.length_m).max(1e-3);
    let radius = motor.diameter_m / 2.0;
    let aft = placement.position_m.unwrap_or(stack.length_m());
    let fore = aft - length;
    let middle = fore + length / 2.0;
    let hardware_kg = (motor.total_mass_kg - motor.propellant_mass_kg).max(0.0);
    let tube = MassProperties::cylinder(hardware_kg, fore, length, radius, radius);
    let hardware = match placement.dry_inertia_kgm2 {
        Some([longitudinal, roll]) => MassProperties {
            inertia_longitudinal_kgm2: longitudinal,
            inertia_roll_kgm2: roll,
            ..tube
        },
        None => tube,
    };
    // A hybrid's tank and grain apart, each a solid cylinder of the motor's size at its CG.
    let (oxidizer_kg, grain_kg) = match propulsion.mass_flow {
        thrust_sim::MassFlow::Hybrid {
            oxidizer_kg,
            grain_kg,
            ..
        } => (oxidizer_kg, grain_kg),
        _ => (0.0, motor.propellant_mass_kg),
    };
    let solid = |kg: f64, cg_m: Option<f64>| MassProperties {
        cg_m: cg_m.unwrap_or(middle),
        ..MassProperties::cylinder(kg, fore, length, radius, 0.0)
    };
    Some(MotorBody {
        hardware: MassProperties {
            cg_m: placement.dry_cg_m.unwrap_or(middle),
            ..hardware
        },
        propellant: solid(grain_kg, placement.propellant_cg_m),
        oxidizer: solid(oxidizer_kg, placement.oxidizer_cg_m),
        count: *count,
        fore_m: fore,
        aft_m: aft,
        diameter_m: motor.diameter_m,
    })
}

/// The one-stage rocket of `scenario`, flying `stages` (its motor perhaps another), as the
/// 6-DOF model's rigid body: each part's C_Nα and CP against Mach, the drag tables, the dry
/// body with the motor's hardware and the propellant apart.
pub fn rigid_rocket(
    scenario: &Scenario,
    stages: &[thrust_sim::Stage],
) -> Option<thrust_sim::RigidRocket> {
    let [stage] = stages else { return None };
    let stack = scenario.spec.stacks.first()?.as_ref()?;
    let body = rocket_body(scenario)?;
    let motor = motor_body_of(scenario, 0, &stage.propulsion, stack)?;
    let n = f64::from(motor.count);
    // The stage's dry mass as flown (a Monte Carlo sample's may differ from the parts'):
    // scaled, the CG kept.
    let own = body.stages[0];
    let own = if own.mass_kg > 0.0 {
        own.with_mass(stage.airframe.dry_mass_kg)
    } else {
        own
    };
    let dry = MassProperties::combine(&[own, motor.hardware.scaled(n)]);
    let steps = (crate::rocket::BUILD_UP_MAX_MACH / 0.05).round() as usize;
    let machs: Vec<f64> = (0..=steps).map(|i| i as f64 * 0.05).collect();
    // Each part's share keeps its place in the list at every Mach.
    let tables: Vec<_> = machs.iter().map(|&mach| stack.aerodynamics(mach)).collect();
    let parts = (0..tables.first().map_or(0, |a| a.parts.len()))
        .map(|k| thrust_sim::NormalForce {
            rows: tables
                .iter()
                .filter_map(|a| a.parts.get(k).map(|p| (a.mach, p.cn_alpha_per_rad, p.cp_m)))
                .collect(),
        })
        // A body tube or a button carries no normal force: no need to ask it each step.
        .filter(|force: &thrust_sim::NormalForce| force.rows.iter().any(|row| row.1 != 0.0))
        .collect();
    Some(thrust_sim::RigidRocket {
        reference_area_m2: stage.airframe.reference_area_m2,
        drag: stage.airframe.drag.clone(),
        power_on_drag: stage.airframe.power_on_drag.clone(),
        parts,
        dry,
        propellant: motor.propellant.scaled(n),
        oxidizer: motor.oxidizer.scaled(n),
        recovery: stage.airframe.recovery.clone(),
        motor_count: motor.count,
        nozzle_m: motor.aft_m,
        thrust_misalignment_rad: (0.0, 0.0),
        roll: if stack.fin_sets().iter().any(|f| f.cant_rad != 0.0) {
            machs
                .iter()
                .map(|&mach| {
                    let (forcing, damping) = stack.roll(mach);
                    (mach, forcing, damping)
                })
                .collect()
        } else {
            Vec::new()
        },
    })
}

/// The static margins of a flight, in calibers, each at α → 0 with that instant's Mach and CG.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Stability {
    /// On the pad.
    pub liftoff_cal: f64,
    /// Leaving the rail.
    pub rail_exit_cal: Option<f64>,
    /// At the highest speed.
    pub max_speed_cal: Option<f64>,
    /// At (the last) burnout.
    pub burnout_cal: Option<f64>,
    /// The lowest from rail exit to apogee while the air speed exceeds 10 m/s.
    pub minimum_cal: Option<f64>,
    /// When it was lowest, s.
    pub minimum_time_s: Option<f64>,
}

/// The margin of the stack flying at `time_s` with Mach `mach`.
fn margin_at(
    scenario: &Scenario,
    body: &RocketBody,
    flight: &Flight,
    time_s: f64,
    mach: f64,
) -> f64 {
    let separations = flight
        .events
        .iter()
        .filter(|e| e.kind == EventKind::StageSeparation && e.time_s <= time_s)
        .count();
    let low = separations.min(body.stages.len().saturating_sub(1));
    let ignitions: Vec<f64> = flight
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Ignition)
        .map(|e| e.time_s)
        .collect();
    // The k-th ignition lights the k-th stage with motors.
    let mut ignition_of = vec![f64::INFINITY; body.stages.len()];
    let mut k = 0;
    for (j, stage) in scenario.stages.iter().enumerate() {
        if matches!(stage.propulsion, StagePropulsion::Motors { .. }) {
            ignition_of[j] =
                ignitions
                    .get(k)
                    .copied()
                    .unwrap_or(if k == 0 { 0.0 } else { f64::INFINITY });
            k += 1;
        }
    }
    let left = |j: usize| -> (f64, f64) {
        match (&scenario.stages[j].propulsion, body.motors[j]) {
            (StagePropulsion::Motors { propulsion, .. }, Some(motor)) => {
                let since = time_s - ignition_of[j];
                if since < 0.0 {
                    motor.full_kg()
                } else {
                    propulsion.propellant_left_kg(since)
                }
            }
            _ => (0.0, 0.0),
        }
    };
    let mass = body.stack(low, &left);
    let Some(Some(stack)) = scenario.spec.stacks.get(low) else {
        return f64::NAN;
    };
    stack.static_margin_cal(mach, mass.cg_m)
}

/// The margins of `flight` (recorded), or `None` for a rocket not described by parts.
pub fn stability(scenario: &Scenario, flight: &Flight) -> Option<Stability> {
    let body = rocket_body(scenario)?;
    let mach_at = |t: f64| -> f64 {
        let samples = &flight.samples;
        let index = samples.partition_point(|s| s.t_s < t);
        samples
            .get(index.min(samples.len().saturating_sub(1)))
            .and_then(|s| s.mach)
            .unwrap_or(0.0)
    };
    let event = |kind: EventKind, last: bool| {
        let mut found = flight.events.iter().filter(|e| e.kind == kind);
        if last {
            found.next_back()
        } else {
            found.next()
        }
        .map(|e| e.time_s)
    };
    let at = |t: Option<f64>| t.map(|t| margin_at(scenario, &body, flight, t, mach_at(t)));
    let rail_exit = event(EventKind::RailExit, false);
    let apogee = event(EventKind::Apogee, false).unwrap_or(f64::INFINITY);
    let mut minimum: Option<(f64, f64)> = None;
    for s in &flight.samples {
        if rail_exit.is_none_or(|r| s.t_s < r) || s.t_s > apogee {
            continue;
        }
        let speed = s.vertical_velocity_mps.hypot(s.horizontal_velocity_mps);
        if speed <= STABILITY_MIN_SPEED_MPS {
            continue;
        }
        let margin = margin_at(scenario, &body, flight, s.t_s, s.mach.unwrap_or(0.0));
        if minimum.is_none_or(|(m, _)| margin < m) {
            minimum = Some((margin, s.t_s));
        }
    }
    Some(Stability {
        liftoff_cal: margin_at(scenario, &body, flight, 0.0, 0.0),
        rail_exit_cal: at(rail_exit),
        max_speed_cal: at(event(EventKind::MaxSpeed, false)),
        burnout_cal: at(event(EventKind::Burnout, true)),
        minimum_cal: minimum.map(|m| m.0),
        minimum_time_s: minimum.map(|m| m.1),
    })
}

/// The stability margin from lift-off to apogee at about `points` instants (the Mach number
/// of the recorded flight at each), for a plot: `(time_s, margin_cal)`; `None` unless the
/// rocket is described by parts and the flight was recorded.
pub fn stability_series(
    scenario: &Scenario,
    flight: &Flight,
    points: usize,
) -> Option<Vec<(f64, f64)>> {
    let body = rocket_body(scenario)?;
    let start = flight.samples.first()?.t_s;
    let apogee = flight
        .events
        .iter()
        .find(|e| e.kind == EventKind::Apogee)
        .map_or(flight.apogee_time_s, |e| e.time_s);
    let step = (apogee - start).max(0.0) / points.max(1) as f64;
    if step.is_nan() || step <= 0.0 {
        return None;
    }
    let series = (0..=points.max(1))
        .filter_map(|i| flight.sample_at(start + i as f64 * step))
        .map(|s| {
            let margin = margin_at(scenario, &body, flight, s.t_s, s.mach.unwrap_or(0.0));
            (s.t_s, margin)
        })
        .collect();
    Some(series)
}

/// `unstable` (danger), `marginal_stability` (warning) or `overstable` (note) by the margin
/// at rail exit (at lift-off when the flight has no rail exit).
pub fn stability_warnings(stability: &Stability) -> Vec<Diagnostic> {
    let (margin, when) = match stability.rail_exit_cal {
        Some(m) => (m, "at rail exit"),
        None => (stability.liftoff_cal, "at lift-off"),
    };
    let finding = if margin < 0.0 {
        Some((
            "unstable",
            Severity::Danger,
            format!(
                "static margin {margin:.2} calibers {when}: the CP is ahead of the CG and the rocket will tumble (move the CG forward with nose weight, or enlarge the fins)"
            ),
        ))
    } else if margin < MIN_STABILITY_CAL {
        Some((
            "marginal_stability",
            Severity::Warning,
            format!(
                "static margin {margin:.2} calibers {when}, below {MIN_STABILITY_CAL}: a gust may turn it (nose weight or larger fins)"
            ),
        ))
    } else if margin > MAX_STABILITY_CAL {
        Some((
            "overstable",
            Severity::Note,
            format!(
                "static margin {margin:.2} calibers {when}, above {MAX_STABILITY_CAL}: it will weathercock strongly into the wind"
            ),
        ))
    } else {
        None
    };
    finding
        .map(|(code, severity, message)| vec![Diagnostic::new(code, severity, message)])
        .unwrap_or_default()
}

/// One part's figures in `thrust aero`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PartFigures {
    /// Its name.
    pub name: String,
    /// Its kind.
    pub kind: String,
    /// Mass, kg.
    pub mass_kg: f64,
    /// CG, m.
    pub cg_m: f64,
    /// Its normal-force slope, per radian (0 for parts that carry none).
    pub cn_alpha_per_rad: f64,
    /// Where that acts, m (null when it carries none).
    pub cp_m: Option<f64>,
}

/// The rocket's figures at one state (loaded, or after burnout).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StateFigures {
    /// Mass, kg.
    pub mass_kg: f64,
    /// CG from the nose tip, m.
    pub cg_m: f64,
    /// Static margin, calibers.
    pub static_margin_cal: f64,
    /// About a transverse axis through the CG, kg·m².
    pub inertia_longitudinal_kgm2: f64,
    /// About the axis, kg·m².
    pub inertia_roll_kgm2: f64,
}

/// One row of `vs_mach`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MachFigures {
    /// Mach number.
    pub mach: f64,
    /// CP, m.
    pub cp_m: f64,
    /// Normal-force slope, per radian.
    pub cn_alpha_per_rad: f64,
    /// Margin with the motor loaded, calibers.
    pub static_margin_cal: f64,
    /// Drag coefficient coasting.
    pub cd_power_off: f64,
    /// Drag coefficient with the motor firing.
    pub cd_power_on: f64,
}

/// `thrust aero`: the whole stack with its motors at lift-off (DESIGN §7's JSON).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AeroFigures {
    /// The rocket's name.
    pub name: Option<String>,
    /// The Mach the figures are at.
    pub mach: f64,
    /// Loaded mass, kg.
    pub mass_kg: f64,
    /// Loaded CG, m.
    pub cg_m: f64,
    /// CP at α → 0, m.
    pub cp_m: f64,
    /// Static margin, calibers.
    pub static_margin_cal: f64,
    /// Normal-force slope, per radian.
    pub cn_alpha_per_rad: f64,
    /// Reference diameter, m.
    pub reference_diameter_m: f64,
    /// Nose tip to the aft end, m.
    pub length_m: f64,
    /// About a transverse axis through the CG, kg·m².
    pub inertia_longitudinal_kgm2: f64,
    /// About the axis, kg·m².
    pub inertia_roll_kgm2: f64,
    /// With the spent casings.
    pub burnout: StateFigures,
    /// Each part.
    pub parts: Vec<PartFigures>,
    /// From Mach 0.05 in steps of 0.05 to 2.0.
    pub vs_mach: Vec<MachFigures>,
    /// The first stage's motor for drawing: fore end, aft end and diameter, m.
    #[serde(skip)]
    pub motor_outline_m: Option<(f64, f64, f64)>,
}

/// The highest Mach of `thrust aero`'s table.
pub const AERO_TABLE_MAX_MACH: f64 = 2.0;

/// The figures of `thrust aero` for `scenario` (named `origin` in errors) at `mach`: an
/// error for a Mach number outside 0–5 or a rocket not described by parts.
pub fn aero_report(
    scenario: &Scenario,
    mach: f64,
    origin: &str,
) -> Result<AeroFigures, crate::ScenarioError> {
    if !(0.0..=5.0).contains(&mach) {
        return Err(crate::ScenarioError::Invalid(
            "--mach lies between 0 and 5".into(),
        ));
    }
    aero_figures(scenario, mach).ok_or_else(|| {
        crate::ScenarioError::Invalid(format!(
            "{origin}: thrust aero needs a rocket described by [[part]] tables (nose, body, fins...)"
        ))
    })
}

/// The figures of `thrust aero` for `scenario` at `mach`; `None` unless it is described by
/// parts.
pub fn aero_figures(scenario: &Scenario, mach: f64) -> Option<AeroFigures> {
    let body = rocket_body(scenario)?;
    let stack = scenario.spec.stacks.first()?.as_ref()?;
    let loaded = body.loaded(0);
    let burnt = body.burnt(0);
    let aero = stack.aerodynamics(mach);
    let diameter = stack.reference_diameter_m();
    let margin = |cg: f64| (aero.cp_m - cg) / diameter;
    let parts = stack
        .part_masses()
        .iter()
        .map(|m| {
            let (name, kind) = stack.part_label(m.part);
            let share = aero.parts.iter().find(|p| p.part == m.part);
            PartFigures {
                name: name.to_string(),
                kind: kind.to_string(),
                mass_kg: m.mass.mass_kg,
                cg_m: m.mass.cg_m,
                cn_alpha_per_rad: share.map_or(0.0, |p| p.cn_alpha_per_rad),
                cp_m: share.map(|p| p.cp_m),
            }
        })
        .collect();
    let thrusting = thrusting_area_m2(scenario, 0);
    let vs_mach = stack
        .vs_mach(AERO_TABLE_MAX_MACH, thrusting)
        .into_iter()
        .map(|row| MachFigures {
            mach: row.mach,
            cp_m: row.cp_m,
            cn_alpha_per_rad: row.cn_alpha_per_rad,
            static_margin_cal: (row.cp_m - loaded.cg_m) / diameter,
            cd_power_off: row.cd_power_off,
            cd_power_on: row.cd_power_on,
        })
        .collect();
    Some(AeroFigures {
        name: scenario.spec.name.clone(),
        mach,
        mass_kg: loaded.mass_kg,
        cg_m: loaded.cg_m,
        cp_m: aero.cp_m,
        static_margin_cal: margin(loaded.cg_m),
        cn_alpha_per_rad: aero.cn_alpha_per_rad,
        reference_diameter_m: diameter,
        length_m: stack.length_m(),
        inertia_longitudinal_kgm2: loaded.inertia_longitudinal_kgm2,
        inertia_roll_kgm2: loaded.inertia_roll_kgm2,
        burnout: StateFigures {
            mass_kg: burnt.mass_kg,
            cg_m: burnt.cg_m,
            static_margin_cal: margin(burnt.cg_m),
            inertia_longitudinal_kgm2: burnt.inertia_longitudinal_kgm2,
            inertia_roll_kgm2: burnt.inertia_roll_kgm2,
        },
        parts,
        vs_mach,
        motor_outline_m: motor_body(scenario, 0, stack).map(|m| (m.fore_m, m.aft_m, m.diameter_m)),
    })
}

/// The exit area of stage `j`'s motors, m² (the base area their jet fills).
pub fn thrusting_area_m2(scenario: &Scenario, j: usize) -> f64 {
    match scenario.stages.get(j).map(|s| &s.propulsion) {
        Some(StagePropulsion::Motors { propulsion, count }) => {
            f64::from(*count) * std::f64::consts::PI * (propulsion.motor.diameter_m / 2.0).powi(2)
        }
        _ => 0.0,
    }
}

/// The drag of stage `j`'s stack with its motors firing, from the build-up (for a stage
/// described by parts whose file gives no drag).
pub(crate) fn power_on_drag(scenario: &Scenario, j: usize) -> Option<thrust_sim::Drag> {
    let own = scenario.spec.stages.get(j)?.parts.as_ref()?;
    if own.drag_given {
        return None;
    }
    let stack = scenario.spec.stacks.get(j)?.as_ref()?;
    let area = thrusting_area_m2(scenario, j);
    Some(thrust_sim::Drag::MachTable(
        stack
            .vs_mach(crate::rocket::BUILD_UP_MAX_MACH, area)
            .into_iter()
            .map(|row| (row.mach, row.cd_power_on))
            .collect(),
    ))
}
