//! The motor guide: a rocket flown on every motor that fits one of its mounts (a one-motor
//! rocket's, or one stage's of a staged rocket), each judged by the rules below and ranked by
//! apogee.

use crate::checks::{
    DANGER_RAIL_EXIT_SPEED_MPS, DANGER_THRUST_TO_WEIGHT, EJECTION_DANGER_S, MIN_THRUST_TO_WEIGHT,
    stack_thrust_to_weight,
};
use crate::{MIN_RAIL_EXIT_SPEED_MPS, PropulsionSpec, Scenario, ScenarioError};
use rayon::prelude::*;
use serde::Serialize;
use thrust_interp::{AnyThrust, ImpulseClass, ModelKind, MotorStatistics};
use thrust_library::LoadedMotor;
use thrust_sim::{Deploy, Propulsion, SimError, Stage, StagePropulsion, Stop};

/// What a guide over a library is asked.
pub struct GuideRequest<'a> {
    /// The user library's folder (the bundled motors are always searched).
    pub library: Option<&'a std::path::Path>,
    /// The impulse classes to fly, lowest and highest.
    pub classes: Option<(ImpulseClass, ImpulseClass)>,
    /// In a staged rocket, the stage whose motor is replaced (see [`guide_stage`]).
    pub stage: Option<&'a str>,
    /// An OpenRocket design's stored simulation to take.
    pub simulation: Option<&'a str>,
}

/// The guide of the rocket of `source` over the bundled motors and the library of
/// `request`, and how many library files were skipped because they do not parse; `flown`
/// is called after each motor with the count of motors to fly (for progress).
pub fn guide_rocket(
    source: crate::RocketSource<'_>,
    request: &GuideRequest<'_>,
    flown: &(dyn Fn(usize) + Sync),
) -> Result<(Guide, usize), ScenarioError> {
    // The file's own motor only gives the mount: found among the bundled motors first (a
    // big library such as a whole corpus makes short names ambiguous), else in the library.
    let (bundled, library) = (
        thrust_library::Library { user_dir: None },
        thrust_library::Library {
            user_dir: request.library,
        },
    );
    let options = |resolver| crate::Overrides::new(resolver).simulation(request.simulation);
    let scenario = crate::prepare_from(source, &[], &options(&bundled))
        .or_else(|_| crate::prepare_from(source, &[], &options(&library)))?;
    let origin = match source {
        crate::RocketSource::File(path) => path.display().to_string(),
        crate::RocketSource::Text { origin, .. } => origin.to_string(),
    };
    let in_file = |e: ScenarioError| ScenarioError::Invalid(format!("{origin}: {e}"));
    let scan = thrust_library::scan_library(request.library);
    let stage = guide_stage(&scenario, request.stage).map_err(in_file)?;
    let candidates =
        guide_candidates(&scenario, stage, &scan.motors, request.classes).map_err(in_file)?;
    let total = candidates.motors.len();
    let guide = guide(&scenario, &candidates, &|| flown(total));
    Ok((guide, scan.skipped.len()))
}

/// A delay further than this from the optimum opens the parachute too far from apogee, s.
pub const MAX_DELAY_ERROR_S: f64 = 1.0;

/// What the guide makes of a motor.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// No objection.
    Good,
    /// Flies, with the objections listed.
    Marginal,
    /// Should not be flown (no usable delay, no lift-off, no model).
    Unsuitable,
}

impl Verdict {
    /// `good`, `marginal`, `unsuitable`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Good => "good",
            Verdict::Marginal => "marginal",
            Verdict::Unsuitable => "unsuitable",
        }
    }
}

/// One motor's result (the JSON object of `thrust guide`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GuideEntry {
    /// `Manufacturer Designation`.
    pub motor: String,
    /// The stage whose motor it replaces, in a staged rocket (`None` for one stage).
    pub stage: Option<String>,
    /// The file it came from (and, comma-separated, the other files holding the same curve).
    pub source: String,
    /// Impulse class letter.
    pub impulse_class: String,
    /// Total impulse, N·s.
    pub total_impulse_ns: f64,
    /// Apogee with the best delay, m.
    pub apogee_m: Option<f64>,
    /// Highest speed, m/s.
    pub max_speed_mps: Option<f64>,
    /// Highest acceleration, m/s².
    pub max_acceleration_mps2: Option<f64>,
    /// Speed leaving the rail, m/s.
    pub rail_exit_speed_mps: Option<f64>,
    /// Average thrust over the weight it lifts (the lift-off weight, or an upper stage's
    /// stack at its ignition).
    pub thrust_to_weight: f64,
    /// Burnout to apogee, s (in a staged rocket, of the stage whose ejection opens its
    /// recovery).
    pub optimal_delay_s: Option<f64>,
    /// The listed delay nearest the optimum, s (when the replaced motor is another stage's
    /// than the ejecting one, that stage's delay as the file gives it).
    pub best_delay_s: Option<f64>,
    /// Best minus optimum, s.
    pub delay_error_s: Option<f64>,
    /// Static margin at rail exit with this motor, calibers (a rocket described by parts:
    /// the motor's mass moves the CG).
    pub rail_exit_stability_cal: Option<f64>,
    /// The judgement.
    pub verdict: Verdict,
    /// Why, when not good.
    pub reasons: Vec<String>,
}

/// True when `motor` fits a mount of `mount_diameter_mm` (within 0.5 mm) and, when given,
/// `mount_length_mm`, and lies in the impulse `classes`.
///
/// ```
/// use thrust_parser::read_eng;
/// let c6 = read_eng("C6 18 70 0-3-5 0.0108 0.0231 Estes\n0.1 10\n1.8 4\n1.86 0\n")?.remove(0).value;
/// assert!(thrust_design::fits_mount(&c6, 18.0, Some(70.0), None));
/// assert!(!thrust_design::fits_mount(&c6, 24.0, None, None));
/// assert!(!thrust_design::fits_mount(&c6, 18.0, Some(60.0), None));
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn fits_mount(
    motor: &thrust_parser::Motor,
    mount_diameter_mm: f64,
    mount_length_mm: Option<f64>,
    classes: Option<(ImpulseClass, ImpulseClass)>,
) -> bool {
    (motor.diameter_m * 1000.0 - mount_diameter_mm).abs() <= 0.5
        && mount_length_mm.is_none_or(|length| motor.length_m * 1000.0 <= length + 0.5)
        && classes.is_none_or(|(low, high)| {
            let class = MotorStatistics::of(motor).impulse_class;
            class >= low && class <= high
        })
}

/// The ranking of a guide run.
#[derive(Debug, Clone, PartialEq)]
pub struct Guide {
    /// `NAME: N motors of D mm[, up to L mm long]`.
    pub title: String,
    /// Every motor flown, by apogee (highest first), then name.
    pub entries: Vec<GuideEntry>,
    /// How many motors were flown (the entries may be filtered afterwards).
    pub flown: usize,
}

/// The mount of the motor the guide replaces and the motors of `library` that fit it (and
/// lie in `classes`), for [`guide`].
pub struct Candidates<'a> {
    /// The stage whose motor is replaced (0 for a one-stage rocket).
    pub stage: usize,
    /// Its name, in a staged rocket.
    pub stage_name: Option<String>,
    /// The mount's diameter, mm.
    pub mount_diameter_mm: f64,
    /// The mount's length, mm, when given.
    pub mount_length_mm: Option<f64>,
    /// The thrust model the rocket file asks for.
    pub kind: ModelKind,
    /// The motors that fit, each distinct curve once, with the other files that hold it.
    pub motors: Vec<(&'a LoadedMotor, Vec<String>)>,
}

/// The stage whose motor the guide replaces: `booster` (the default: the first stage with a
/// motor), `sustainer` (the last), or a stage's name.
pub fn guide_stage(scenario: &Scenario, stage: Option<&str>) -> Result<usize, ScenarioError> {
    let stages = &scenario.spec.stages;
    let motor_stages: Vec<usize> = (0..stages.len())
        .filter(|&j| matches!(stages[j].propulsion, PropulsionSpec::Motors { .. }))
        .collect();
    let found = match stage {
        None | Some("booster") => motor_stages.first().copied(),
        Some("sustainer") if motor_stages.len() > 1 => motor_stages.last().copied(),
        Some(name) => (0..stages.len()).find(|&j| stages[j].name == name),
    };
    found.ok_or_else(|| {
        let names: Vec<&str> = stages.iter().map(|s| s.name.as_str()).collect();
        ScenarioError::Invalid(match stage {
            Some(name) => format!(
                "--stage {name}: no such stage with a motor; this rocket's stages are {} (or booster, sustainer)",
                names.join(", ")
            ),
            None => "thrust guide replaces a motor; this rocket has none".into(),
        })
    })
}

/// The motors of `library` that fit the mount of `stage`'s motor: `mount_diameter_mm`, else
/// the configured motor's diameter, and `mount_length_mm` when given.
pub fn guide_candidates<'a>(
    scenario: &Scenario,
    stage: usize,
    library: &'a [LoadedMotor],
    classes: Option<(ImpulseClass, ImpulseClass)>,
) -> Result<Candidates<'a>, ScenarioError> {
    let spec_stage = scenario.spec.stages.get(stage);
    let (
        Some(PropulsionSpec::Motors {
            motor: spec_motor,
            count: 1,
        }),
        Some(Some(configured)),
    ) = (
        spec_stage.map(|s| &s.propulsion),
        scenario.motors.get(stage),
    )
    else {
        return Err(ScenarioError::Invalid(format!(
            "thrust guide replaces one motor; {} has a cluster, an engine or no motor",
            spec_stage.map_or("the stage", |s| s.name.as_str())
        )));
    };
    let mount_diameter_mm = spec_motor
        .mount_diameter_mm
        .unwrap_or(configured.loaded.parsed.value.diameter_m * 1000.0);
    let kind = spec_motor.thrust_model;
    let mut motors: Vec<(&LoadedMotor, Vec<String>)> = Vec::new();
    for candidate in library.iter().filter(|m| {
        fits_mount(
            &m.parsed.value,
            mount_diameter_mm,
            spec_motor.mount_length_mm,
            classes,
        )
    }) {
        let copy_of = motors.iter_mut().find(|(kept, _)| {
            thrust_library::same_motor(&kept.parsed.value, &candidate.parsed.value)
        });
        match copy_of {
            Some((_, copies)) => copies.push(candidate.origin.clone()),
            None => motors.push((candidate, Vec::new())),
        }
    }
    Ok(Candidates {
        stage,
        stage_name: (scenario.spec.stages.len() > 1)
            .then(|| scenario.spec.stages[stage].name.clone()),
        mount_diameter_mm,
        mount_length_mm: spec_motor.mount_length_mm,
        kind,
        motors,
    })
}

/// Flies `scenario` on every candidate in parallel, calling `flown` after each, and ranks
/// them by apogee.
pub fn guide(scenario: &Scenario, candidates: &Candidates<'_>, flown: &(dyn Fn() + Sync)) -> Guide {
    let mut entries: Vec<GuideEntry> = candidates
        .motors
        .par_iter()
        .map(|(loaded, copies)| {
            let mut entry = assess(scenario, candidates.stage, loaded, candidates.kind);
            for copy in copies {
                entry.source.push_str(", ");
                entry.source.push_str(copy);
            }
            flown();
            entry
        })
        .collect();
    entries.sort_by(|a, b| {
        b.apogee_m
            .unwrap_or(f64::NEG_INFINITY)
            .total_cmp(&a.apogee_m.unwrap_or(f64::NEG_INFINITY))
            .then_with(|| a.motor.cmp(&b.motor))
    });
    let title = format!(
        "{}{}: {} motors of {:.0} mm{}",
        scenario.spec.name.as_deref().unwrap_or("rocket"),
        candidates
            .stage_name
            .as_ref()
            .map_or(String::new(), |stage| format!(", {stage} motor")),
        entries.len(),
        candidates.mount_diameter_mm,
        candidates
            .mount_length_mm
            .map_or(String::new(), |l| format!(", up to {l:.0} mm long"))
    );
    let flown = entries.len();
    Guide {
        title,
        entries,
        flown,
    }
}

/// The rocket flown with `loaded` as stage `stage`'s motor: once without ejection for the
/// optimum delay, then with the delays it would fly: when that stage's ejection opens the
/// recovery, the motor's listed delay nearest the optimum, exactly as `thrust sim --motor
/// NAME-DELAY` flies it; for another stage's motor (a booster), the ejecting stage keeps its
/// own delay and is judged by it. Judged by [`judge`].
pub fn assess(
    scenario: &Scenario,
    stage: usize,
    loaded: &LoadedMotor,
    kind: ModelKind,
) -> GuideEntry {
    let motor = &loaded.parsed.value;
    let stats = MotorStatistics::of(motor);
    let mut entry = GuideEntry {
        motor: format!("{} {}", motor.manufacturer, motor.designation),
        stage: (scenario.stages.len() > 1)
            .then(|| scenario.stages.get(stage).map(|s| s.name.clone()))
            .flatten(),
        source: loaded.origin.clone(),
        impulse_class: stats.impulse_class.to_string(),
        total_impulse_ns: stats.total_impulse_ns,
        apogee_m: None,
        max_speed_mps: None,
        max_acceleration_mps2: None,
        rail_exit_speed_mps: None,
        thrust_to_weight: 0.0,
        optimal_delay_s: None,
        best_delay_s: None,
        delay_error_s: None,
        rail_exit_stability_cal: None,
        verdict: Verdict::Unsuitable,
        reasons: Vec::new(),
    };
    let model = match AnyThrust::new(motor, kind) {
        Ok(model) => model,
        Err(error) => {
            entry.reasons.push(format!("no thrust model: {error}"));
            return entry;
        }
    };
    // A rocket described by parts is flown recorded: its margin is read off the flight.
    let described = scenario.spec.stacks.iter().any(Option::is_some);
    let settings = thrust_sim::Settings {
        stop: Stop::Apogee,
        record: described,
        ..scenario.settings
    };
    let ejects = |s: &Stage| {
        s.airframe
            .recovery
            .iter()
            .any(|d| d.deploy == Deploy::Ejection)
    };
    // The stage whose ejection charge opens the recovery: the highest motor stage with a device
    // at ejection.
    let ejecting = (0..scenario.stages.len()).rev().find(|&j| {
        matches!(
            scenario.stages[j].propulsion,
            StagePropulsion::Motors { .. }
        ) && ejects(&scenario.stages[j])
    });
    // `delay_s` for the candidate; `keep_others` keeps the other stages' delays.
    let stack_with = |delay_s: Option<f64>, keep_others: bool| -> Vec<Stage> {
        let mut stages = scenario.stages.clone();
        for (j, s) in stages.iter_mut().enumerate() {
            if let StagePropulsion::Motors { propulsion, .. } = &mut s.propulsion {
                if j == stage {
                    // A candidate from the library burns as solids do.
                    *propulsion = Propulsion {
                        motor: motor.clone(),
                        model: model.clone(),
                        delay_s,
                        mass_flow: thrust_sim::MassFlow::Impulse,
                    };
                } else if !keep_others {
                    propulsion.delay_s = None;
                }
            }
        }
        stages
    };
    let quiet = stack_with(None, false);
    entry.thrust_to_weight = stack_thrust_to_weight(&quiet, stage).unwrap_or(0.0);
    let first = match scenario.fly_stages(&quiet, &settings) {
        Ok(flight) => flight,
        Err(SimError::NeverLeavesPad { .. }) => {
            entry
                .reasons
                .push("never leaves the pad: peak thrust below the weight".into());
            return entry;
        }
        Err(error) => {
            entry.reasons.push(error.to_string());
            return entry;
        }
    };
    let optimal = first.optimal_delay_s;
    // A rocket that peaks before its motor burns out has no optimum delay: no delay can work.
    let peaks_under_thrust = optimal < 0.0;
    let nearest = |delays: &[f64]| {
        delays
            .iter()
            .copied()
            .filter(|_| !peaks_under_thrust)
            .min_by(|a, b| (a - optimal).abs().total_cmp(&(b - optimal).abs()))
    };
    let (best, candidate_delay) = if ejecting == Some(stage) || ejecting.is_none() {
        let best = nearest(&motor.delays.seconds);
        (best, best)
    } else {
        // A booster: its own charge (if its stage has a device at ejection) fires at its
        // shortest delay; the ejecting stage's delay is the file's.
        let own = ejects(&scenario.stages[stage])
            .then(|| motor.delays.seconds.iter().copied().reduce(f64::min))
            .flatten();
        let file_delay = ejecting
            .and_then(|j| scenario.motors.get(j))
            .and_then(|m| m.as_ref())
            .and_then(|m| m.delay_s)
            .filter(|_| !peaks_under_thrust);
        (file_delay, own)
    };
    let at_ejection = ejecting.is_some();
    let flown_stack = stack_with(candidate_delay, true);
    let flight = if at_ejection {
        scenario
            .fly_stages(&flown_stack, &settings)
            .unwrap_or(first)
    } else {
        first
    };
    if described {
        let candidate = Scenario {
            spec: scenario.spec.clone(),
            motors: Vec::new(),
            stages: flown_stack,
            environment: scenario.environment.clone(),
            launch: scenario.launch,
            settings,
            openrocket: None,
        };
        entry.rail_exit_stability_cal =
            crate::stability(&candidate, &flight).map(|s| s.rail_exit_cal.unwrap_or(s.liftoff_cal));
    }
    entry.apogee_m = Some(flight.apogee_m);
    entry.max_speed_mps = Some(flight.max_speed_mps);
    entry.max_acceleration_mps2 = Some(flight.max_acceleration_mps2);
    entry.rail_exit_speed_mps = flight.rail_exit_speed_mps;
    entry.optimal_delay_s = (!peaks_under_thrust).then_some(optimal);
    entry.best_delay_s = best;
    entry.delay_error_s = best.map(|d| d - optimal);
    let (verdict, mut reasons) = judge(&Judged {
        rail_exit_speed_mps: flight.rail_exit_speed_mps,
        thrust_to_weight: entry.thrust_to_weight,
        optimal_delay_s: optimal,
        best_delay_s: best,
        opens_at_ejection: at_ejection,
        plugged: motor.delays.plugged && ejecting == Some(stage),
        stability_cal: entry.rail_exit_stability_cal,
    });
    if peaks_under_thrust {
        reasons.push(format!(
            "it peaks {:.2} s before burnout: no delay can open the parachute near apogee",
            -optimal
        ));
    }
    entry.verdict = if peaks_under_thrust {
        Verdict::Unsuitable
    } else {
        verdict
    };
    entry.reasons = reasons;
    entry
}

/// What the guide's rules look at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Judged {
    /// Speed leaving the rail; `None` if it never did, m/s.
    pub rail_exit_speed_mps: Option<f64>,
    /// Average thrust over the lift-off weight.
    pub thrust_to_weight: f64,
    /// Burnout to apogee, s.
    pub optimal_delay_s: f64,
    /// The listed delay nearest the optimum, s.
    pub best_delay_s: Option<f64>,
    /// A recovery device opens at ejection.
    pub opens_at_ejection: bool,
    /// The motor comes plugged.
    pub plugged: bool,
    /// Static margin at rail exit with this motor, calibers (a rocket described by parts).
    pub stability_cal: Option<f64>,
}

/// The guide's rules: rail exit below [`MIN_RAIL_EXIT_SPEED_MPS`], thrust-to-weight below
/// [`MIN_THRUST_TO_WEIGHT`] and a best delay more than [`MAX_DELAY_ERROR_S`] from the optimum
/// make a motor marginal; what the flight checks call a danger makes it unsuitable: rail exit
/// below 10 m/s (or none), thrust-to-weight below 3, the best delay more than 2 s from the
/// optimum, or no usable delay with a device at ejection.
///
/// ```
/// use thrust_design::{Judged, Verdict, judge};
/// let fine = Judged { rail_exit_speed_mps: Some(18.0), thrust_to_weight: 8.0, optimal_delay_s: 5.4,
///     best_delay_s: Some(5.0), opens_at_ejection: true, plugged: false, stability_cal: Some(1.8) };
/// assert_eq!(judge(&fine), (Verdict::Good, vec![]));
/// let (verdict, reasons) = judge(&Judged { best_delay_s: Some(7.0), ..fine });
/// assert_eq!(verdict, Verdict::Marginal);
/// assert_eq!(reasons, ["best delay 7 s opens 1.6 s after apogee"]);
/// ```
pub fn judge(judged: &Judged) -> (Verdict, Vec<String>) {
    let mut reasons = Vec::new();
    let mut unsuitable = false;
    match judged.rail_exit_speed_mps {
        Some(speed) if speed < DANGER_RAIL_EXIT_SPEED_MPS => {
            unsuitable = true;
            reasons.push(format!(
                "rail exit {speed:.2} m/s below {DANGER_RAIL_EXIT_SPEED_MPS} m/s"
            ));
        }
        Some(speed) if speed < MIN_RAIL_EXIT_SPEED_MPS => reasons.push(format!(
            "rail exit {speed:.2} m/s below {MIN_RAIL_EXIT_SPEED_MPS} m/s"
        )),
        None => {
            unsuitable = true;
            reasons.push("does not clear the rail".into());
        }
        _ => {}
    }
    let thrust_to_weight = judged.thrust_to_weight;
    if thrust_to_weight < MIN_THRUST_TO_WEIGHT {
        unsuitable |= thrust_to_weight < DANGER_THRUST_TO_WEIGHT;
        let limit = if thrust_to_weight < DANGER_THRUST_TO_WEIGHT {
            DANGER_THRUST_TO_WEIGHT
        } else {
            MIN_THRUST_TO_WEIGHT
        };
        reasons.push(format!(
            "thrust-to-weight {thrust_to_weight:.2} below {limit}"
        ));
    }
    let optimal = judged.optimal_delay_s;
    match (judged.best_delay_s, judged.opens_at_ejection) {
        (None, true) => {
            unsuitable = true;
            reasons.push(if judged.plugged {
                "no usable delay: plugged, and a parachute opens at ejection".into()
            } else {
                "no usable delay: none listed".into()
            });
        }
        (Some(delay), true) if (delay - optimal).abs() > MAX_DELAY_ERROR_S => {
            // As the ejection checks: more than 2 s from the optimum is a danger.
            unsuitable |= (delay - optimal).abs() > EJECTION_DANGER_S;
            reasons.push(format!(
                "best delay {delay} s opens {:.1} s {} apogee",
                (delay - optimal).abs(),
                if delay < optimal { "before" } else { "after" }
            ));
        }
        _ => {}
    }
    match judged.stability_cal {
        Some(margin) if margin < 0.0 => {
            unsuitable = true;
            reasons.push(format!(
                "static margin {margin:.2} cal at rail exit: unstable"
            ));
        }
        Some(margin) if margin < crate::MIN_STABILITY_CAL => reasons.push(format!(
            "static margin {margin:.2} cal at rail exit, below {}",
            crate::MIN_STABILITY_CAL
        )),
        _ => {}
    }
    let verdict = if unsuitable {
        Verdict::Unsuitable
    } else if reasons.is_empty() {
        Verdict::Good
    } else {
        Verdict::Marginal
    };
    (verdict, reasons)
}

#[cfg(test)]
mod tests {
    use super::*;

    const FINE: Judged = Judged {
        rail_exit_speed_mps: Some(18.0),
        thrust_to_weight: 8.0,
        optimal_delay_s: 5.4,
        best_delay_s: Some(5.0),
        opens_at_ejection: true,
        plugged: false,
        stability_cal: None,
    };

    #[test]
    fn each_rule_at_its_limit() {
        assert_eq!(judge(&FINE).0, Verdict::Good);
        // Stability by parts: one caliber is enough, below it marginal, below 0 unsuitable.
        let margin = |m| {
            judge(&Judged {
                stability_cal: Some(m),
                ..FINE
            })
            .0
        };
        assert_eq!(margin(1.0), Verdict::Good);
        assert_eq!(margin(0.99), Verdict::Marginal);
        assert_eq!(margin(-0.01), Verdict::Unsuitable);
        // 15 m/s is enough; just below is not.
        let at_limit = Judged {
            rail_exit_speed_mps: Some(15.0),
            ..FINE
        };
        assert_eq!(judge(&at_limit).0, Verdict::Good);
        let slow = Judged {
            rail_exit_speed_mps: Some(14.96),
            ..FINE
        };
        assert_eq!(
            judge(&slow),
            (
                Verdict::Marginal,
                // Two decimals: a rounding that reads "15.0 below 15" contradicts itself.
                vec!["rail exit 14.96 m/s below 15 m/s".to_string()]
            )
        );
        let stuck = Judged {
            rail_exit_speed_mps: None,
            ..FINE
        };
        assert_eq!(judge(&stuck).1, ["does not clear the rail"]);
        let sluggish = Judged {
            thrust_to_weight: 4.99,
            ..FINE
        };
        assert_eq!(judge(&sluggish).1, ["thrust-to-weight 4.99 below 5"]);
        assert_eq!(judge(&sluggish).0, Verdict::Marginal);
        // What the flight checks call a danger makes the motor unsuitable.
        for danger in [
            Judged {
                thrust_to_weight: 2.9,
                ..FINE
            },
            Judged {
                rail_exit_speed_mps: Some(9.9),
                ..FINE
            },
            Judged {
                rail_exit_speed_mps: None,
                ..FINE
            },
            Judged {
                best_delay_s: Some(3.3),
                ..FINE
            },
        ] {
            assert_eq!(judge(&danger).0, Verdict::Unsuitable, "{danger:?}");
        }
        assert_eq!(
            judge(&Judged {
                thrust_to_weight: 2.9,
                ..FINE
            })
            .1,
            ["thrust-to-weight 2.90 below 3"]
        );
        // A delay 1 s early is fine; 1.1 s early is not.
        let early = Judged {
            best_delay_s: Some(4.4),
            ..FINE
        };
        assert_eq!(judge(&early).0, Verdict::Good);
        let too_early = Judged {
            best_delay_s: Some(4.3),
            ..FINE
        };
        assert_eq!(
            judge(&too_early).1,
            ["best delay 4.3 s opens 1.1 s before apogee"]
        );
    }

    #[test]
    fn no_usable_delay_is_unsuitable_only_with_a_device_at_ejection() {
        let none = Judged {
            best_delay_s: None,
            ..FINE
        };
        assert_eq!(
            judge(&none),
            (
                Verdict::Unsuitable,
                vec!["no usable delay: none listed".to_string()]
            )
        );
        let plugged = Judged {
            plugged: true,
            ..none
        };
        assert!(judge(&plugged).1[0].contains("plugged"));
        let apogee_deploy = Judged {
            opens_at_ejection: false,
            ..none
        };
        assert_eq!(judge(&apogee_deploy).0, Verdict::Good);
    }
}
