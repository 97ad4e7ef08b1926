//! Monte Carlo dispersion of a one-motor rocket: sample i draws its offsets from its own
//! generator seeded by (seed, i), so a seed gives the same samples on any number of threads.

use crate::{Dispersion, Perturbation, Scenario, ScenarioError, Statistics, fly_single_owned};
use rayon::prelude::*;
use std::borrow::Cow;
use thrust_interp::{AnyThrust, ModelKind};
use thrust_sim::{
    Drag, Environment, Flight, Launch, Method, Propulsion, Settings, SimError, Vehicle,
};

/// Samples flown between two checks of a confidence target.
pub const BATCH: usize = 1000;

/// The most samples one run may ask for.
pub const MAX_SAMPLES: usize = 10_000_000;

/// What a Monte Carlo run is asked, for [`check_request`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct McRequest {
    /// The sample count.
    pub samples: usize,
    /// The confidence target of the mean apogee, m.
    pub until_ci_m: Option<f64>,
    /// The keep-out radius, m.
    pub radius_m: Option<f64>,
    /// One shard of a run, not the whole run.
    pub shard: bool,
    /// A plot or a map asked for.
    pub pictures: bool,
}

/// An error for a request that cannot be run: a sample count out of range, a target or
/// radius not above zero, a shard with a confidence target (it cannot know when the whole
/// run is done) or with pictures (they are made of the merged run).
pub fn check_request(request: &McRequest) -> Result<(), ScenarioError> {
    let refuse = |message: &str| Err(ScenarioError::Invalid(message.into()));
    check_sample_count(request.samples)?;
    let positive = |value: Option<f64>| value.is_none_or(|v| v.is_finite() && v > 0.0);
    if !positive(request.until_ci_m) {
        return refuse("--until-ci must be above 0 m");
    }
    check_radius(request.radius_m)?;
    if request.shard && request.until_ci_m.is_some() {
        return refuse(
            "--shard excludes --until-ci: a shard cannot know when the whole run is done",
        );
    }
    if request.shard && request.pictures {
        return refuse(
            "a shard writes its samples only: make the plot and the maps with thrust mc-merge",
        );
    }
    Ok(())
}

/// The threads a run is flown on: `threads` of them (at least one), else one a core.
pub fn worker_pool(threads: Option<usize>) -> Result<rayon::ThreadPool, ScenarioError> {
    let mut builder = rayon::ThreadPoolBuilder::new();
    if let Some(threads) = threads {
        builder = builder.num_threads(threads.max(1));
    }
    (builder.build())
        .map_err(|e| ScenarioError::Invalid(format!("cannot start the worker threads: {e}")))
}

/// An error unless the keep-out radius, when one is given, is above 0 m (a merged run's
/// report takes one too).
pub fn check_radius(radius_m: Option<f64>) -> Result<(), ScenarioError> {
    match radius_m {
        Some(r) if !(r.is_finite() && r > 0.0) => Err(ScenarioError::Invalid(
            "--radius-m must be above 0 m".into(),
        )),
        _ => Ok(()),
    }
}

/// An error unless `samples` lies between 1 and [`MAX_SAMPLES`].
///
/// ```
/// assert!(thrust_design::check_sample_count(1000).is_ok());
/// assert!(thrust_design::check_sample_count(0).is_err());
/// ```
pub fn check_sample_count(samples: usize) -> Result<(), ScenarioError> {
    if samples == 0 || samples > MAX_SAMPLES {
        return Err(ScenarioError::Invalid(
            "--samples must lie between 1 and 10,000,000".into(),
        ));
    }
    Ok(())
}

/// The tolerance (rtol = atol) a Monte Carlo sample is flown at after the last burnout. Its
/// statistics agree with flights at 1e-10 to better than 0.1 % and 1 m (a test), while the
/// spreads themselves move the results by percents (at 1e-3 a staged booster's mean landing
/// distance moves 0.4 %).
pub const MONTE_CARLO_RTOL: f64 = 1e-4;

/// Monte Carlo's rtol = atol through the burn, stepped in the frame of the thrust's impulse
/// (its statistics agree with an rtol 1e-10 run to 0.1 %: tested).
pub const MONTE_CARLO_BURN_RTOL: f64 = 1e-3;

/// The first step Monte Carlo's adaptive integrators try, s (1 ms by default for `sim`).
pub const MONTE_CARLO_FIRST_STEP_S: f64 = 0.005;

/// How Monte Carlo flies a sample of a rocket whose own flights use `flight`: Bogacki–
/// Shampine 3(2) through the burn at [`MONTE_CARLO_BURN_RTOL`], in the frame of the thrust's
/// known impulse (a piecewise-linear curve's points then end no step:
/// [`Settings::impulse_frame`]; the first step [`MONTE_CARLO_FIRST_STEP_S`]),
/// Dormand–Prince 5(4) after it at [`MONTE_CARLO_RTOL`], the
/// events' states from the steps' interpolants, the canopy's steady fall integrated
/// over height, only the maxima it reports tracked, nothing recorded. A fixed-step
/// integrator chosen in the file is kept.
///
/// ```
/// use thrust_sim::{Method, Settings};
/// let settings = thrust_design::monte_carlo_settings(&Settings::default());
/// assert_eq!((settings.method, settings.coast_method), (Method::Bs23, Some(Method::Dp45)));
/// assert_eq!((settings.rtol, settings.coast_tolerances), (1e-3, Some((1e-4, 1e-4))));
/// assert!(settings.interpolated_events && settings.impulse_frame);
/// assert!(settings.steady_descent && !settings.maxima && !settings.record);
/// ```
pub fn monte_carlo_settings(flight: &Settings) -> Settings {
    let adaptive = flight.method.is_adaptive();
    Settings {
        method: if adaptive {
            Method::Bs23
        } else {
            flight.method
        },
        coast_method: adaptive.then_some(Method::Dp45),
        rtol: MONTE_CARLO_BURN_RTOL,
        atol: MONTE_CARLO_BURN_RTOL,
        coast_tolerances: Some((MONTE_CARLO_RTOL, MONTE_CARLO_RTOL)),
        interpolated_events: adaptive,
        impulse_frame: adaptive,
        // The first step: with the thrust's impulse taken out, lift-off is no jolt.
        dt_s: if adaptive {
            flight.dt_s.max(MONTE_CARLO_FIRST_STEP_S)
        } else {
            flight.dt_s
        },
        record: false,
        steady_descent: true,
        maxima: false,
        deadline: None,
        ..*flight
    }
}

/// Where a dropped stage of a sample came down.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StageLanding {
    /// The stage's name.
    pub name: String,
    /// Distance from the pad; `None` if it had not landed by the time guard, m.
    pub landing_distance_m: Option<f64>,
    /// Its speed at landing, m/s.
    pub landing_speed_mps: Option<f64>,
}

/// What one sample gives.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Outcome {
    /// Apogee, m.
    pub apogee_m: f64,
    /// Highest speed, m/s.
    pub max_speed_mps: f64,
    /// Distance from the pad at landing; `None` without a landing, m.
    pub landing_distance_m: Option<f64>,
    /// Speed at landing, m/s.
    pub landing_speed_mps: Option<f64>,
    /// Along the nominal heading, m.
    pub downrange_m: f64,
    /// Across it, to the right, m.
    pub crossrange_m: f64,
    /// Where it came down (where it was at the time guard, without a landing), east of the
    /// pad, m.
    pub landing_east_m: f64,
    /// The same, north of the pad, m.
    pub landing_north_m: f64,
    /// Each dropped stage's landing (staged rockets), in the order they dropped.
    pub stage_landings: Vec<StageLanding>,
    /// Evaluations of the equations of motion the flight took (its cost).
    pub evaluations: u64,
}

impl Outcome {
    fn of(flight: &Flight) -> Outcome {
        let landed = flight.landing_time_s.is_some();
        Outcome {
            apogee_m: flight.apogee_m,
            max_speed_mps: flight.max_speed_mps,
            landing_distance_m: landed.then_some(flight.landing_distance_m),
            landing_speed_mps: flight.landing_speed_mps,
            downrange_m: flight.downrange_m,
            crossrange_m: flight.crossrange_m,
            landing_east_m: 0.0,
            landing_north_m: 0.0,
            stage_landings: flight
                .stages
                .iter()
                .map(|stage| StageLanding {
                    name: stage.name.clone(),
                    landing_distance_m: stage
                        .landing_time_s
                        .map(|_| stage.downrange_m.hypot(stage.crossrange_m)),
                    landing_speed_mps: stage.landing_speed_mps,
                })
                .collect(),
            evaluations: flight.stats.evaluations,
        }
    }
}

/// C_D with `offset` added (every point of a Mach table), clamped at 0.
///
/// ```
/// use thrust_sim::Drag;
/// assert_eq!(thrust_design::offset_drag(&Drag::Constant(0.5), -0.7), Drag::Constant(0.0));
/// let table = Drag::MachTable(vec![(0.1, 0.4), (1.0, 0.6)]);
/// assert_eq!(thrust_design::offset_drag(&table, 0.1), Drag::MachTable(vec![(0.1, 0.5), (1.0, 0.7)]));
/// ```
pub fn offset_drag(drag: &Drag, offset: f64) -> Drag {
    match drag {
        Drag::Constant(cd) => Drag::Constant((cd + offset).max(0.0)),
        Drag::MachTable(table) => Drag::MachTable(
            table
                .iter()
                .map(|&(m, cd)| (m, (cd + offset).max(0.0)))
                .collect(),
        ),
    }
}

/// The airframe of sample `p`: its dry mass offset, and its C_D offset in every drag table
/// (power off and, where the file gives one, power on).
///
/// ```
/// use thrust_design::{Perturbation, perturbed_vehicle};
/// use thrust_sim::{Drag, Vehicle};
/// let nominal = Vehicle { dry_mass_kg: 1.0, drag: Drag::Constant(0.5),
///     power_on_drag: Some(Drag::MachTable(vec![(0.1, 0.4), (1.0, 0.6)])), ..Vehicle::default() };
/// let p = Perturbation { dry_mass_kg: 0.1, cd: 0.05, ..Perturbation::default() };
/// let sampled = perturbed_vehicle(&nominal, &p)?;
/// assert_eq!(sampled.dry_mass_kg, 1.1);
/// assert_eq!(sampled.drag, Drag::Constant(0.55));
/// assert_eq!(sampled.power_on_drag, Some(Drag::MachTable(vec![(0.1, 0.45), (1.0, 0.65)])));
/// # Ok::<(), thrust_sim::SimError>(())
/// ```
pub fn perturbed_vehicle(nominal: &Vehicle, p: &Perturbation) -> Result<Vehicle, SimError> {
    let mut vehicle = nominal.clone();
    vehicle.dry_mass_kg += p.dry_mass_kg;
    if vehicle.dry_mass_kg.is_nan() || vehicle.dry_mass_kg <= 0.0 {
        return Err(SimError::Input("a sampled dry mass is not above 0".into()));
    }
    if p.cd != 0.0 {
        vehicle.drag = offset_drag(&vehicle.drag, p.cd);
        vehicle.power_on_drag = vehicle
            .power_on_drag
            .as_ref()
            .map(|drag| offset_drag(drag, p.cd));
    }
    Ok(vehicle)
}

/// A motor with its curve scaled by the total-impulse offset of `p` (its propellant mass
/// kept) and its delay offset; `None` when `p` changes neither. The sample's motor carries
/// what flies (its curve, masses and size), not the names and comments of its file.
fn scaled_propulsion(
    propulsion: &Propulsion,
    kind: ModelKind,
    p: &Perturbation,
) -> Result<Option<Propulsion>, SimError> {
    if p.total_impulse_percent == 0.0 && p.delay_s == 0.0 {
        return Ok(None);
    }
    let factor: f64 = (1.0 + p.total_impulse_percent / 100.0).max(0.0);
    let nominal = &propulsion.motor;
    let mut motor = thrust_parser::Motor {
        designation: String::new(),
        common_name: String::new(),
        manufacturer: String::new(),
        comments: String::new(),
        delays: thrust_parser::Delays::default(),
        points: nominal.points.clone(),
        ..*nominal
    };
    for point in &mut motor.points {
        point.thrust_n *= factor;
    }
    let model = match &propulsion.model {
        _ if p.total_impulse_percent == 0.0 => propulsion.model.clone(),
        // The curve's own arrays scaled: no model built again from the points.
        AnyThrust::Linear(linear) => AnyThrust::Linear(linear.scaled(factor)),
        _ => AnyThrust::new(&motor, kind).map_err(|e| SimError::Input(e.to_string()))?,
    };
    Ok(Some(Propulsion {
        motor,
        model,
        delay_s: propulsion.delay_s.map(|d| (d + p.delay_s).max(0.0)),
        mass_flow: propulsion.mass_flow,
    }))
}

/// The wind and the rail of sample `p`, and whether the rail was tilted past the vertical
/// (the flight then runs in the reversed plane).
fn perturbed_conditions(scenario: &Scenario, p: &Perturbation) -> (Environment, Launch, bool) {
    let mut environment: Environment = scenario.environment.clone();
    environment.wind_mps = (environment.wind_mps + p.wind_mps).max(0.0);
    environment.wind_from_deg += p.wind_from_deg;
    let mut launch: Launch = scenario.launch;
    let mut flipped = false;
    if p.rail_angle_deg != 0.0 {
        // Tilted past the vertical: the same angle on the other side of it.
        let elevation = launch.elevation_deg - p.rail_angle_deg;
        if elevation > 90.0 {
            launch.elevation_deg = 180.0 - elevation;
            launch.heading_deg += 180.0;
            flipped = true;
        } else {
            launch.elevation_deg = elevation.max(1.0);
        }
    }
    (environment, launch, flipped)
}

/// How a reference Monte Carlo run flies a sample (`--full-integration`): as `thrust sim`
/// does, the file's integrator and tolerances, the descent stepped, nothing recorded.
///
/// ```
/// use thrust_sim::Settings;
/// let full = thrust_design::full_integration_settings(&Settings::default());
/// assert_eq!((full.rtol, full.steady_descent, full.record), (1e-8, false, false));
/// ```
pub fn full_integration_settings(flight: &Settings) -> Settings {
    Settings {
        record: false,
        maxima: false,
        deadline: None,
        steady_descent: false,
        ..*flight
    }
}

/// The nominal rocket, and everything a sample varies.
pub struct MonteCarlo<'a> {
    /// The rocket as the file gives it.
    pub scenario: &'a Scenario,
    /// Its airframe.
    pub vehicle: Vehicle,
    /// Its motor, for a one-motor rocket; `None` for a staged one (each stage's own).
    pub propulsion: Option<&'a Propulsion>,
    /// The thrust model a scaled curve is rebuilt with.
    pub kind: ModelKind,
    /// How each sample is flown: [`monte_carlo_settings`] of the file's.
    pub settings: Settings,
}

/// A Monte Carlo run: each sample's offsets and what it gave.
pub struct Run {
    /// The offsets of each sample, in order: one per stage (the first stage's first).
    pub draws: Vec<Vec<Perturbation>>,
    /// Each sample's outcome, or why it could not be flown.
    pub outcomes: Vec<Result<Outcome, SimError>>,
    /// True when the confidence target stopped the run before the sample count.
    pub stopped_by_ci: bool,
}

impl<'a> MonteCarlo<'a> {
    /// The nominal rocket of `scenario`, each sample flown at Monte Carlo's settings or, with
    /// `full_integration`, as `thrust sim` flies it ([`full_integration_settings`]).
    pub fn flown(
        scenario: &'a Scenario,
        full_integration: bool,
    ) -> Result<MonteCarlo<'a>, ScenarioError> {
        let mut mc = MonteCarlo::new(scenario)?;
        if full_integration {
            mc.settings = full_integration_settings(&scenario.settings);
        }
        Ok(mc)
    }

    /// The nominal rocket of `scenario`.
    pub fn new(scenario: &'a Scenario) -> Result<MonteCarlo<'a>, ScenarioError> {
        let propulsion = scenario.single_propulsion();
        let kind = scenario
            .spec
            .single_motor()
            .map_or(ModelKind::Linear, |m| m.thrust_model);
        Ok(MonteCarlo {
            scenario,
            vehicle: scenario.spec.vehicle(),
            propulsion,
            kind,
            settings: monte_carlo_settings(&scenario.settings),
        })
    }

    /// The spreads of the rocket file.
    pub fn dispersion(&self) -> &Dispersion {
        &self.scenario.spec.dispersion
    }

    /// Flies sample `p`: offsets added to the nominal inputs (a zero offset leaves an input
    /// exactly as it is, so spreads of zero give the nominal flight bit for bit).
    pub fn fly(&self, p: &Perturbation) -> Result<Outcome, SimError> {
        self.fly_stages(std::slice::from_ref(p))
    }

    /// The delay the nominal rocket ejects with (the charge that opens its recovery), s.
    pub fn delay_s(&self) -> Option<f64> {
        self.scenario.ejection_motor().and_then(|m| m.delay_s)
    }

    /// The spreads stage `j` draws from: the file's `[dispersion]` with the stage's own
    /// `[stage.dispersion]` over it.
    pub fn stage_dispersion(&self, j: usize) -> Dispersion {
        let all = self.dispersion();
        self.scenario
            .spec
            .stages
            .get(j)
            .map_or(*all, |stage| all.overridden_by(&stage.dispersion))
    }

    /// True when no stage's input varies.
    pub fn is_nominal(&self) -> bool {
        (0..self.scenario.spec.stages.len().max(1)).all(|j| self.stage_dispersion(j).is_empty())
    }

    /// The offsets of sample `index`: one draw per stage, each from its own generator (the
    /// first stage's, and a one-stage rocket's, seeded by (seed, index) alone).
    pub fn draws(&self, seed: u64, index: u64) -> Vec<Perturbation> {
        (0..self.scenario.stages.len().max(1))
            .map(|stage| {
                let stage_seed =
                    seed.wrapping_add((stage as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15));
                self.stage_dispersion(stage).draw(stage_seed, index)
            })
            .collect()
    }

    /// Flies a sample with offsets `draws` (one per stage; the launch and the wind from the
    /// first): dry mass, C_D, total impulse, delay, ignition and separation delays per stage.
    pub fn fly_stages(&self, draws: &[Perturbation]) -> Result<Outcome, SimError> {
        let scenario = self.scenario;
        let Some(p) = draws.first() else {
            return Err(SimError::Input("no draw for the first stage".into()));
        };
        let (environment, launch, flipped) = perturbed_conditions(scenario, p);
        // The statistics need no recorded samples (a rocket by parts records for its margins).
        let settings = self.settings;
        let six_dof = scenario.spec.flight_model == thrust_sim::FlightModel::SixDof;
        let flight = match self.propulsion.filter(|_| !six_dof) {
            Some(propulsion) => {
                let vehicle = perturbed_vehicle(&self.vehicle, p)?;
                let scaled = scaled_propulsion(propulsion, self.kind, p)?;
                let motor = scaled.map_or(Cow::Borrowed(propulsion), Cow::Owned);
                fly_single_owned(
                    (Cow::Owned(vehicle), motor),
                    (&environment, &launch, &settings),
                    scenario.planar(),
                    scenario.spec.guidance,
                )?
            }
            None => {
                let mut stages = scenario.stages.clone();
                for ((stage, spec), p) in stages.iter_mut().zip(&scenario.spec.stages).zip(draws) {
                    stage.airframe = perturbed_vehicle(&stage.airframe, p)?;
                    if p.ignition_delay_s != 0.0 {
                        stage.ignition_delay_s =
                            (stage.ignition_delay_s + p.ignition_delay_s).max(0.0);
                    }
                    if p.separation_delay_s != 0.0 {
                        stage.separation_delay_s =
                            (stage.separation_delay_s + p.separation_delay_s).max(0.0);
                    }
                    if let (
                        thrust_sim::StagePropulsion::Motors { propulsion, .. },
                        crate::PropulsionSpec::Motors { motor, .. },
                    ) = (&mut stage.propulsion, &spec.propulsion)
                        && let Some(scaled) = scaled_propulsion(propulsion, motor.thrust_model, p)?
                    {
                        *propulsion = scaled;
                    }
                }
                if six_dof {
                    let trim = crate::scenario::Trim {
                        thrust_misalignment_deg: p.thrust_misalignment_deg,
                        thrust_misalignment_azimuth_rad: p.thrust_misalignment_azimuth_rad,
                        cg_offset_m: p.cg_offset_m,
                    };
                    scenario.fly_rigid_in(&stages, &environment, &launch, &settings, trim)?
                } else {
                    thrust_sim::fly_planar(
                        &stages,
                        scenario.spec.guidance,
                        &environment,
                        &launch,
                        &settings,
                    )?
                }
            }
        };
        let mut outcome = Outcome::of(&flight);
        if flipped {
            // Flown in the reversed plane: back to the nominal heading's axes.
            outcome.downrange_m = -outcome.downrange_m;
            outcome.crossrange_m = -outcome.crossrange_m;
        }
        (outcome.landing_east_m, outcome.landing_north_m) = crate::east_north_m(
            outcome.downrange_m,
            outcome.crossrange_m,
            scenario.launch.heading_deg,
        );
        Ok(outcome)
    }

    /// Flies `samples` samples of `seed` on the current rayon pool (batches of [`BATCH`]
    /// until the 95 % half-width of the mean apogee is below `until_ci_m`, when given),
    /// calling `flown(index)` as samples finish.
    pub fn run(
        &self,
        samples: usize,
        seed: u64,
        until_ci_m: Option<f64>,
        flown: &(dyn Fn(usize) + Sync),
    ) -> Run {
        let mut run = Run {
            draws: Vec::new(),
            outcomes: Vec::new(),
            stopped_by_ci: false,
        };
        while run.outcomes.len() < samples {
            let start = run.outcomes.len();
            let end = match until_ci_m {
                Some(_) => (start + BATCH).min(samples),
                None => samples,
            };
            run.extend(self.run_range(start..end, seed, flown));
            if let Some(target) = until_ci_m {
                let apogees: Vec<f64> = run
                    .outcomes
                    .iter()
                    .filter_map(|o| o.as_ref().ok().map(|o| o.apogee_m))
                    .collect();
                if Statistics::of(&apogees).mean_half_width_95() < target {
                    run.stopped_by_ci = true;
                    break;
                }
            }
        }
        run
    }

    /// Flies samples `range` of `seed` (the same samples, draw for draw, as those indices of a
    /// whole run), calling `flown(index)` as they finish.
    pub fn run_range(
        &self,
        range: std::ops::Range<usize>,
        seed: u64,
        flown: &(dyn Fn(usize) + Sync),
    ) -> Run {
        let batch: Vec<(Vec<Perturbation>, Result<Outcome, SimError>)> = range
            .into_par_iter()
            .map(|index| {
                let draws = self.draws(seed, index as u64);
                let outcome = self.fly_stages(&draws);
                flown(index);
                (draws, outcome)
            })
            .collect();
        let (draws, outcomes) = batch.into_iter().unzip();
        Run {
            draws,
            outcomes,
            stopped_by_ci: false,
        }
    }
}

impl Run {
    /// `other`'s samples after these.
    pub fn extend(&mut self, other: Run) {
        self.draws.extend(other.draws);
        self.outcomes.extend(other.outcomes);
    }

    /// The samples that flew.
    pub fn flown(&self) -> Vec<Outcome> {
        self.outcomes
            .iter()
            .filter_map(|o| o.as_ref().ok().cloned())
            .collect()
    }
}

/// The samples of shard `shard` (1-based) of `shards` in a run of `samples`: an even slice,
/// the slices in order covering every sample once.
///
/// ```
/// use thrust_design::shard_range;
/// assert_eq!(shard_range(10, 1, 3), Some(0..3));
/// assert_eq!(shard_range(10, 3, 3), Some(6..10));
/// assert_eq!(shard_range(10, 4, 3), None);
/// ```
pub fn shard_range(samples: usize, shard: usize, shards: usize) -> Option<std::ops::Range<usize>> {
    if shards == 0 || shard == 0 || shard > shards {
        return None;
    }
    let edge = |k: usize| ((samples as u128 * k as u128) / shards as u128) as usize;
    Some(edge(shard - 1)..edge(shard))
}

/// Which run a shard belongs to: every shard of one run says the same.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShardRun {
    /// The rocket file as `mc` was given it, made absolute.
    pub rocket: String,
    /// FNV-1a 64 of the rocket file's bytes, hex: a changed file is refused.
    pub rocket_fnv1a64: String,
    /// The seed.
    pub seed: u64,
    /// The whole run's sample count.
    pub samples: usize,
    /// How many shards it is cut into.
    pub shards: usize,
    /// Flown at `thrust sim`'s settings (`--full-integration`).
    pub full_integration: bool,
    /// The OpenRocket simulation taken, if any.
    pub simulation: Option<String>,
}

impl ShardRun {
    /// The header of a sharded run of the rocket file at `rocket_file`: its absolute path
    /// and fingerprint with the run's settings.
    pub fn of_file(
        rocket_file: &std::path::Path,
        seed: u64,
        samples: usize,
        shards: usize,
        full_integration: bool,
        simulation: Option<&str>,
    ) -> Result<ShardRun, ScenarioError> {
        let origin = rocket_file.display();
        let bytes = std::fs::read(rocket_file)
            .map_err(|e| ScenarioError::Invalid(format!("cannot read {origin}: {e}")))?;
        let absolute = std::path::absolute(rocket_file)
            .map_err(|e| ScenarioError::Invalid(format!("cannot resolve {origin}: {e}")))?;
        Ok(ShardRun {
            rocket: absolute.to_string_lossy().into_owned(),
            rocket_fnv1a64: fnv1a64_hex(&bytes),
            seed,
            samples,
            shards,
            full_integration,
            simulation: simulation.map(str::to_string),
        })
    }

    /// An error unless the rocket file the shards flew is still there, unchanged.
    pub fn check_rocket_unchanged(&self) -> Result<(), ScenarioError> {
        let bytes = std::fs::read(&self.rocket).map_err(|e| {
            ScenarioError::Invalid(format!(
                "cannot read {}, the rocket the shards flew: {e}",
                self.rocket
            ))
        })?;
        if fnv1a64_hex(&bytes) != self.rocket_fnv1a64 {
            return Err(ScenarioError::Invalid(format!(
                "{}: the rocket file changed since the shards were flown",
                self.rocket
            )));
        }
        Ok(())
    }
}

/// An error unless `scenario` (from `origin`) gives the pad's position, which the landing
/// maps asked for with `flag` need.
pub fn require_pad(scenario: &Scenario, origin: &str, flag: &str) -> Result<(), ScenarioError> {
    match (scenario.spec.latitude_deg, scenario.spec.longitude_deg) {
        (Some(_), Some(_)) => Ok(()),
        _ => Err(ScenarioError::Invalid(format!(
            "{origin}: {flag} needs the pad's position: add latitude_deg and longitude_deg to [launch]"
        ))),
    }
}

/// One sample's draws and what it gave (or why it failed).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShardSample {
    /// Its index in the whole run.
    pub index: usize,
    /// Its offsets, one per stage.
    pub draws: Vec<Perturbation>,
    /// What it gave, if it flew.
    pub outcome: Option<Outcome>,
    /// Why it did not.
    pub error: Option<String>,
}

/// What `mc --shard I/N` writes: the run it belongs to, which slice, every sample's values.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Shard {
    /// `thrust-mc-shard/1`.
    pub format: String,
    /// The run.
    pub run: ShardRun,
    /// This shard's number, 1-based.
    pub shard: usize,
    /// Its samples, in order.
    pub values: Vec<ShardSample>,
}

/// The format tag of a shard file.
pub const SHARD_FORMAT: &str = "thrust-mc-shard/1";

/// Why shards do not make one run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShardError {
    /// Not a shard file of this version.
    #[error("not a thrust mc shard (format {0:?}, expected {SHARD_FORMAT:?})")]
    Format(String),
    /// Shards of different runs.
    #[error("shard {shard} belongs to another run than shard {first} ({what} differs)")]
    Mismatch {
        /// The first shard's number.
        first: usize,
        /// The odd one's.
        shard: usize,
        /// The setting that differs.
        what: &'static str,
    },
    /// A shard given twice, or missing.
    #[error("shard {0} of {1} is {2}")]
    Coverage(usize, usize, &'static str),
    /// Sample or shard counts no run has.
    #[error(
        "a run of {0} samples in {1} shards is not one mc makes (at most 10,000,000 samples, no more shards than samples)"
    )]
    Counts(usize, usize),
    /// A shard whose samples are not its slice.
    #[error("shard {0} does not hold samples {1}..{2} in order")]
    Slice(usize, usize, usize),
}

impl Shard {
    /// Shard `shard` of `run`, holding `flown` (its slice's samples, in order).
    pub fn new(run: ShardRun, shard: usize, range: std::ops::Range<usize>, flown: Run) -> Shard {
        let values = range
            .zip(flown.draws.into_iter().zip(flown.outcomes))
            .map(|(index, (draws, outcome))| {
                let (outcome, error) = match outcome {
                    Ok(o) => (Some(o), None),
                    Err(e) => (None, Some(e.to_string())),
                };
                ShardSample {
                    index,
                    draws,
                    outcome,
                    error,
                }
            })
            .collect();
        Shard {
            format: SHARD_FORMAT.to_string(),
            run,
            shard,
            values,
        }
    }

    /// The whole run from all its shards, in any order: every shard of the same run, each
    /// once, each holding exactly its slice; the samples then in sample order.
    pub fn merge(mut shards: Vec<Shard>) -> Result<(ShardRun, Run), ShardError> {
        let Some(first) = shards.first() else {
            return Err(ShardError::Coverage(1, 1, "missing"));
        };
        let header = first.run.clone();
        let first_number = first.shard;
        if header.samples > MAX_SAMPLES || header.shards > header.samples.max(1) {
            return Err(ShardError::Counts(header.samples, header.shards));
        }
        for shard in &shards {
            if shard.format != SHARD_FORMAT {
                return Err(ShardError::Format(shard.format.clone()));
            }
            let r = &shard.run;
            let what = if r.rocket_fnv1a64 != header.rocket_fnv1a64 || r.rocket != header.rocket {
                Some("the rocket file")
            } else if r.seed != header.seed {
                Some("the seed")
            } else if r.samples != header.samples {
                Some("the sample count")
            } else if r.shards != header.shards {
                Some("the shard count")
            } else if r.full_integration != header.full_integration
                || r.simulation != header.simulation
            {
                Some("the integration")
            } else {
                None
            };
            if shard.shard == 0 || shard.shard > header.shards {
                return Err(ShardError::Coverage(
                    shard.shard,
                    header.shards,
                    "out of range",
                ));
            }
            if let Some(what) = what {
                return Err(ShardError::Mismatch {
                    first: first_number,
                    shard: shard.shard,
                    what,
                });
            }
        }
        shards.sort_by_key(|s| s.shard);
        for (k, shard) in shards.iter().enumerate() {
            if shard.shard != k + 1 {
                let (number, what) = if shard.shard <= k {
                    (shard.shard, "given twice")
                } else {
                    (k + 1, "missing")
                };
                return Err(ShardError::Coverage(number, header.shards, what));
            }
        }
        if shards.len() != header.shards {
            return Err(ShardError::Coverage(
                shards.len() + 1,
                header.shards,
                "missing",
            ));
        }
        let mut run = Run {
            draws: Vec::with_capacity(header.samples),
            outcomes: Vec::with_capacity(header.samples),
            stopped_by_ci: false,
        };
        for shard in shards {
            let Some(range) = shard_range(header.samples, shard.shard, header.shards) else {
                return Err(ShardError::Coverage(
                    shard.shard,
                    header.shards,
                    "out of range",
                ));
            };
            let in_order = shard.values.len() == range.len()
                && shard
                    .values
                    .iter()
                    .zip(range.clone())
                    .all(|(v, i)| v.index == i);
            if !in_order {
                return Err(ShardError::Slice(shard.shard, range.start, range.end));
            }
            for value in shard.values {
                run.draws.push(value.draws);
                run.outcomes.push(match value.outcome {
                    Some(o) => Ok(o),
                    None => Err(SimError::Input(value.error.unwrap_or_default())),
                });
            }
        }
        Ok((header, run))
    }
}

/// FNV-1a 64 of `bytes`, as 16 hex digits: the fingerprint a shard keeps of its rocket file.
///
/// ```
/// // The published test vector: FNV-1a 64 of "a".
/// assert_eq!(thrust_design::fnv1a64_hex(b"a"), "af63dc4c8601ec8c");
/// ```
pub fn fnv1a64_hex(bytes: &[u8]) -> String {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        hash ^= u64::from(b);
        hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{hash:016x}")
}
