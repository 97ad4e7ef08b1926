//! The pad: the rocket rests until its thrust along the rail exceeds its weight there, and
//! the engine flies it from that instant.

use crate::engine::{Conditions, Dynamics, Mode, Track, check_settings, event_at, run};
use crate::environment::gravity_mps2;
use crate::flight::{Environment, Event, EventKind, Launch, Settings, SimError};

/// Flies `model` from the pad: it rests until thrust exceeds the weight along the rail,
/// then [`run`]s to the end.
pub fn fly_from_pad<const N: usize, D: Dynamics<N>>(
    model: &mut D,
    environment: &Environment,
    launch: &Launch,
    settings: &Settings,
) -> Result<(Track, f64, Vec<Event>), SimError> {
    check_settings(settings)?;
    let g = gravity_mps2(
        environment.body,
        environment.gravity,
        environment.site_altitude_m,
    );
    let times = model.pad_times();
    let sine = model.rail_sine();
    let excess = |t: f64| {
        let (thrust, mass) = model.pad_thrust_and_mass_kg(t);
        thrust - mass * g * sine
    };
    let t0 = first_positive(excess, &times).ok_or_else(|| SimError::NeverLeavesPad {
        peak_thrust_n: peak_between(|t| model.pad_thrust_and_mass_kg(t).0, &times),
        weight_n: model.pad_thrust_and_mass_kg(0.0).1 * g * sine,
    })?;
    // Held down: released then, if the thrust still lifts it.
    let t0 = if launch.hold_down_s > t0 {
        let release = launch.hold_down_s;
        let (thrust, mass) = model.pad_thrust_and_mass_kg(release);
        let weight = mass * g * sine;
        if thrust <= weight {
            return Err(SimError::Input(format!(
                "released from the hold-down at {release} s, the thrust ({thrust:.2} N) no longer lifts the rocket ({weight:.2} N)"
            )));
        }
        release
    } else {
        t0
    };
    let mode = Mode {
        deployed: 0,
        on_rail: launch.guided_length_m > 0.0,
        apogee: None,
    };
    let y0 = model.initial_state();
    let opening = vec![
        Event {
            kind: EventKind::Ignition,
            device: model.ignition_label(),
            time_s: 0.0,
            altitude_m: 0.0,
            speed_mps: 0.0,
        },
        event_at(EventKind::Liftoff, None, t0, &model.kinematics(&y0)),
    ];
    let conditions = Conditions {
        environment,
        launch,
        settings,
    };
    let track = run(model, mode, (t0, y0), &conditions, true)?;
    Ok((track, t0, opening))
}

/// The sample instants of the lift-off search: each interval of `times` in 16 parts (the
/// spline and polynomial curves bend between points).
fn search_grid(times: &[f64]) -> impl Iterator<Item = f64> + '_ {
    times
        .windows(2)
        .flat_map(|pair| interval_grid(pair[0], pair[1], 1..=16))
}

/// The instants `parts` sixteenths of the way from `a` to `b`.
fn interval_grid(a: f64, b: f64, parts: impl Iterator<Item = u8>) -> impl Iterator<Item = f64> {
    parts.map(move |k| a + (b - a) * f64::from(k) / 16.0)
}

/// The first time `excess` turns positive, from 0 through `times`, by the Illinois method to
/// 1e-13 s. An interval of `times` whose end is above zero holds one crossing (a curve less
/// a slowly falling weight bends too little for more), bracketed at once; one whose end is
/// not is searched on its 16 grid samples for a rise above zero inside it. `None` if it
/// never turns positive.
fn first_positive(excess: impl Fn(f64) -> f64, times: &[f64]) -> Option<f64> {
    let start = excess(0.0);
    if start > 0.0 {
        return Some(0.0);
    }
    // Illinois rather than bisection: a handful of evaluations where bisection took 40.
    let root = |(a, at_a): (f64, f64), (b, at_b): (f64, f64)| {
        a + crate::integrator::find_root_to(|tau| excess(a + tau), b - a, at_a, at_b, 1e-13)
    };
    let mut before = (0.0, start);
    for pair in times.windows(2) {
        let end = (pair[1], excess(pair[1]));
        if end.1 > 0.0 && end.0 > before.0 {
            return Some(root(before, end));
        }
        for sample in interval_grid(pair[0], pair[1], 1..=15) {
            let after = (sample, excess(sample));
            if after.1 > 0.0 {
                return Some(root(before, after));
            }
            before = after;
        }
        before = end;
    }
    None
}

/// The highest value of `thrust` on the lift-off search grid, N (for the error message).
fn peak_between(thrust: impl Fn(f64) -> f64, times: &[f64]) -> f64 {
    search_grid(times).map(thrust).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lift_off_is_bisected_inside_the_first_positive_interval() {
        // Thrust 10·t against a weight of 3: lift-off at 0.3 s exactly.
        let t = first_positive(|t| 10.0 * t - 3.0, &[0.0, 1.0]).unwrap_or(f64::NAN);
        assert!((t - 0.3).abs() < 1e-12, "{t}");
        assert_eq!(first_positive(|_| -1.0, &[0.0, 1.0]), None);
        assert_eq!(first_positive(|_| 1.0, &[0.0, 1.0]), Some(0.0));
        assert_eq!(peak_between(|t| 5.0 - (t - 0.5).abs(), &[0.0, 1.0]), 5.0);
    }
}
