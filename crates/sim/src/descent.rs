//! A canopy's steady fall: the speed where weight and drag balance, and the rest of a
//! descent integrated over height once the body has settled into it (the engine's
//! `Settings::steady_descent`).

use crate::engine::{Dynamics, Kinematics, Mode};
use crate::environment::{Atmosphere, gravity_mps2};
use crate::flight::{Environment, Settings, Stop};
use crate::integrator::{dense, find_root};
use crate::vehicle::{Deploy, Drag};

/// A body's steady fall under its canopies at one height: weight and drag balanced, carried
/// along by the wind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyFall {
    /// Descent speed, m/s.
    pub descent_mps: f64,
    /// Ground velocity along the launch heading and across it to the right (the wind's), m/s.
    pub drift_mps: (f64, f64),
}

/// The air speed at which `weight_n` is held by the drag of `drag_area_m2(mach)` in air of
/// `density_kgpm3` (and speed of sound `speed_of_sound_mps`, where there is one), m/s;
/// `None` when nothing holds it (no air, no drag area).
///
/// ```
/// // 1 N on 0.1 m² in sea-level air: √(2·1 / (1.225·0.1)) ≈ 4.04 m/s.
/// let v = thrust_sim::engine::terminal_speed_mps(1.0, 1.225, Some(340.0), |_| 0.1).unwrap();
/// assert!((v - (2.0f64 / 0.1225).sqrt()).abs() < 1e-12);
/// ```
pub fn terminal_speed_mps(
    weight_n: f64,
    density_kgpm3: f64,
    speed_of_sound_mps: Option<f64>,
    drag_area_m2: impl Fn(Option<f64>) -> f64,
) -> Option<f64> {
    let mut speed = 0.0f64;
    // The drag area changes little with Mach at a canopy's speeds: a few fixed-point passes.
    for _ in 0..8 {
        let area = drag_area_m2(speed_of_sound_mps.map(|a| speed / a));
        let next = (2.0 * weight_n / (density_kgpm3 * area)).sqrt();
        if !next.is_finite() || next <= 0.0 {
            return None;
        }
        let settled = (next - speed).abs() <= 1e-13 * next;
        speed = next;
        if settled {
            break;
        }
    }
    Some(speed)
}

/// The steady descent speed at `altitude_m` above the site of `mass_kg` under open canopies
/// of `canopies_m2` (C_D·area) with its body's `drag` on `reference_area_m2`, m/s: the one
/// rule every model's [`Dynamics::steady_fall`] applies.
pub(crate) fn canopy_descent_mps(
    environment: &Environment,
    altitude_m: f64,
    mass_kg: f64,
    (drag, reference_area_m2): (&Drag, f64),
    canopies_m2: f64,
) -> Option<f64> {
    let altitude_asl = environment.site_altitude_m + altitude_m;
    let air = environment.atmosphere.air(altitude_asl);
    let g = gravity_mps2(environment.body, environment.gravity, altitude_asl);
    terminal_speed_mps(
        mass_kg * g,
        air.density_kgpm3,
        air.speed_of_sound_mps,
        |mach| drag.cd(mach) * reference_area_m2 + canopies_m2,
    )
}

/// The end of a steady fall: when and where the body gets there, the drift on the way, the
/// highest ground speed met, the device whose deployment height it reached (`None`: the
/// ground), and the apogee when the canopy opened on the way up: its instant and the body's
/// motion there.
pub(crate) struct Fell<S> {
    pub t: f64,
    pub y: S,
    pub drift_m: (f64, f64),
    pub max_speed_mps: f64,
    pub opens: Option<usize>,
    pub apogee: Option<(f64, Kinematics)>,
}

/// Gauss–Legendre nodes and weights on [-1, 1], four points (exact for degree-7
/// polynomials).
const GAUSS_4: [(f64, f64); 4] = [
    (-0.861_136_311_594_052_6, 0.347_854_845_137_453_85),
    (-0.339_981_043_584_856_3, 0.652_145_154_862_546_2),
    (0.339_981_043_584_856_3, 0.652_145_154_862_546_2),
    (0.861_136_311_594_052_6, 0.347_854_845_137_453_85),
];

/// Longest height interval of one quadrature panel, m: the density changes by about 3 % over
/// it, so four nodes integrate 1/v and the wind's drift far below a millimetre.
const PANEL_M: f64 = 250.0;

/// How close to its steady fall a state must be before the rest is integrated over height.
/// The rest of the transient is added to first order (see [`fall_steadily`]); what that
/// leaves out is about offset²/g (the first-order term offset · v/g, times the linearisation's
/// relative error offset/v). So every velocity component must lie within √(g · this) of the
/// steady fall's, and within [`STEADY_FRACTION`] of its speed for the linearisation to hold:
/// 0.7 m/s for 5 cm.
const STEADY_MISS_M: f64 = 0.05;

/// The largest offset from the steady fall, as a fraction of its speed, that the first-order
/// correction is trusted with.
const STEADY_FRACTION: f64 = 0.25;

/// The descent from `(t, y)` by quadrature over height, when every velocity is close enough
/// to the steady fall's ([`STEADY_MISS_M`]) and nothing but an altitude deployment waits on the
/// way down: dt = dh / v(h), drift = wind(h) dh / v(h), panels cut at the sounding's levels.
/// `None` leaves the descent to the stepper.
pub(crate) fn fall_steadily<const N: usize, D: Dynamics<N>>(
    model: &D,
    mode: &Mode,
    (t, y): (f64, &D::State),
    environment: &Environment,
    settings: &Settings,
) -> Option<Fell<D::State>> {
    let here = model.kinematics(y);
    let top = here.altitude_m;
    if top.is_nan() || top <= 0.0 {
        return None;
    }
    if mode.apogee.is_none() && !apogee_changes_nothing(model, mode, &here, environment, settings) {
        return None;
    }
    let fall = model.steady_fall(mode, t, top)?;
    let steady = model.kinematics(&model.settled(y, top, &fall));
    // The velocity's offset from the steady fall: (along, across, up), m/s.
    let offset = [
        here.horizontal_velocity_mps - steady.horizontal_velocity_mps,
        here.crossrange_velocity_mps - steady.crossrange_velocity_mps,
        here.vertical_velocity_mps - steady.vertical_velocity_mps,
    ];
    let off = offset.iter().fold(0.0f64, |worst, d| worst.max(d.abs()));
    let g_here = gravity_mps2(
        environment.body,
        environment.gravity,
        environment.site_altitude_m + top,
    );
    let allowed = (STEADY_MISS_M * g_here)
        .sqrt()
        .min(STEADY_FRACTION * fall.descent_mps);
    let settled = if off <= allowed {
        Settling {
            elapsed_s: 0.0,
            moved_m: [0.0; 3],
            offset,
            fall,
            max_speed_mps: here.speed_mps(),
            apogee: None,
        }
    } else {
        settle(model, mode, (t, top), offset, g_here, allowed)?
    };
    let apogee = match (mode.apogee, settled.apogee) {
        (Some(_), _) => None,
        (None, Some(crest)) => Some((
            t + crest.after_s,
            Kinematics {
                downrange_m: here.downrange_m + crest.moved_m.0,
                altitude_m: top + crest.moved_m.2,
                horizontal_velocity_mps: crest.velocity_mps.0,
                vertical_velocity_mps: 0.0,
                crossrange_m: here.crossrange_m + crest.moved_m.1,
                crossrange_velocity_mps: crest.velocity_mps.1,
            },
        )),
        // Rising, yet no apogee on the way to the steady fall: left to the stepper.
        (None, None) => return None,
    };
    let (t, fall) = (t + settled.elapsed_s, settled.fall);
    let offset = settled.offset;
    // The transient's remainder, linearised about the steady fall (drag ∝ v², so a
    // horizontal offset decays at g/v and a vertical one at 2g/v): it carries the body a
    // further offset · v/g sideways and offset · v/(2g) down.
    let decay_s = fall.descent_mps / g_here;
    let lead_m = (
        settled.moved_m[0] + offset[0] * decay_s,
        settled.moved_m[1] + offset[1] * decay_s,
    );
    let top = top + settled.moved_m[2] + offset[2] * 0.5 * decay_s;
    let (bottom, opens) = next_deployment(model, mode, top)?;
    if top.is_nan() || top <= bottom {
        // The transient's remainder reaches the ground (or the next deployment) first.
        return None;
    }
    let site = environment.site_altitude_m;
    let mut cuts: Vec<f64> = vec![top, bottom];
    if let Atmosphere::Sounding(sounding) = &environment.atmosphere {
        cuts.extend(
            sounding
                .levels()
                .iter()
                .map(|level| level.height_asl_m - site)
                .filter(|&h| h > bottom && h < top),
        );
    }
    cuts.sort_by(|a, b| b.total_cmp(a));
    let (mut elapsed, mut drift, mut max_speed) = (0.0, lead_m, settled.max_speed_mps);
    for pair in cuts.windows(2) {
        let (upper, lower) = (pair[0], pair[1]);
        let panels = ((upper - lower) / PANEL_M).ceil().max(1.0) as usize;
        let width = (upper - lower) / panels as f64;
        for panel in 0..panels {
            let middle = upper - (panel as f64 + 0.5) * width;
            for (node, weight) in GAUSS_4 {
                let h = middle + 0.5 * width * node;
                let fall = model.steady_fall(mode, t, h)?;
                let dh = 0.5 * width * weight;
                elapsed += dh / fall.descent_mps;
                drift.0 += dh * fall.drift_mps.0 / fall.descent_mps;
                drift.1 += dh * fall.drift_mps.1 / fall.descent_mps;
            }
            let lower_edge = upper - (panel as f64 + 1.0) * width;
            let fall = model.steady_fall(mode, t, lower_edge)?;
            max_speed = max_speed.max(
                model
                    .kinematics(&model.settled(y, lower_edge, &fall))
                    .speed_mps(),
            );
        }
    }
    if !elapsed.is_finite() || t + elapsed > settings.max_time_s {
        return None;
    }
    let end = model.steady_fall(mode, t, bottom)?;
    Some(Fell {
        t: t + elapsed,
        y: model.settled(y, bottom, &end),
        drift_m: drift,
        max_speed_mps: max_speed,
        opens,
        apogee,
    })
}

/// True when the apogee ahead of a body climbing now would only be the apogee: no stage
/// separates there, no device waits to open there (each one left opens at a height below
/// the body), and no altitude mark lies within the body's reach (w²/2g above it, drag only
/// shortening the climb). Never when the flight stops at apogee.
pub(crate) fn apogee_changes_nothing<const N: usize, D: Dynamics<N>>(
    model: &D,
    mode: &Mode,
    here: &Kinematics,
    environment: &Environment,
    settings: &Settings,
) -> bool {
    let (height, climb) = (here.altitude_m, here.vertical_velocity_mps);
    let site = environment.site_altitude_m;
    let g = gravity_mps2(environment.body, environment.gravity, site + height);
    let reach = height + climb * climb / (2.0 * g);
    settings.stop != Stop::Apogee
        && climb > 0.0
        && !model.acts_at_apogee()
        && devices_wait_below(model, mode, height)
        && model
            .altitude_marks()
            .iter()
            .all(|&(_, mark)| site + height >= mark || site + reach < mark)
}

/// True when every device of `model` not yet open waits for the ejection or for a height
/// below `height_m` (above the site) on the way down: none opens at apogee there.
pub(crate) fn devices_wait_below<const N: usize, D: Dynamics<N>>(
    model: &D,
    mode: &Mode,
    height_m: f64,
) -> bool {
    model.devices().all(|(index, device)| {
        mode.is_deployed(index)
            || match device.deploy {
                Deploy::Altitude(below) => below < height_m,
                Deploy::Ejection => true,
                Deploy::Apogee | Deploy::Trigger { .. } => false,
            }
    })
}

/// The next deployment on the way down from `top` m above the site: the highest altitude
/// rule below it, with its device (the ground, 0 m and `None`, when there is none). `None`
/// while any other rule waits: it is judged on the state, so the stepper keeps the descent.
fn next_deployment<const N: usize, D: Dynamics<N>>(
    model: &D,
    mode: &Mode,
    top: f64,
) -> Option<(f64, Option<usize>)> {
    let mut floor = (0.0, None);
    for (index, device) in model.devices() {
        if mode.is_deployed(index) {
            continue;
        }
        match device.deploy {
            Deploy::Altitude(height) if height < top => {
                if height > floor.0 {
                    floor = (height, Some(index));
                }
            }
            Deploy::Altitude(_) | Deploy::Ejection | Deploy::Apogee => {}
            Deploy::Trigger { .. } => return None,
        }
    }
    Some(floor)
}

/// Where a canopy's transient leaves the body: the time it took, how far it moved (along,
/// across, up; m), its velocity's offset from the steady fall there, that steady fall, the
/// highest ground speed on the way, and the apogee it passed, if it started rising.
struct Settling {
    elapsed_s: f64,
    moved_m: [f64; 3],
    offset: [f64; 3],
    fall: SteadyFall,
    max_speed_mps: f64,
    apogee: Option<Crest>,
}

/// The top of a transient that starts on the way up: when, after its start (s), how far the
/// body had moved (along, across, up; m), and its ground velocity there (along, across; m/s).
struct Crest {
    after_s: f64,
    moved_m: (f64, f64, f64),
    velocity_mps: (f64, f64),
}

/// The most steps [`settle`] takes before it leaves the descent to the stepper.
const SETTLE_STEPS: usize = 2000;

/// The settling step while the body still climbs, as a fraction of v/g: short enough that
/// the apogee met on the way (found on the steps' cubic interpolant) agrees with the stepped
/// flight's to 1e-6 (4e-7 at most on the examples; a fifth of v/g left it 3e-6 off; tested).
const CLIMB_STEP_FRACTION: f64 = 0.1;

/// How far [`settle`] lets the body drop before it reads the steady fall again, m: the air's
/// density changes by about 0.025 % over it, the descent speed by half that.
const SETTLE_REFRESH_M: f64 = 2.0;

/// A canopy's transient from `top` m above the site, its velocity `offset` from the steady
/// fall there, flown to within a quarter of `allowed` of it: the air velocity a obeys
/// a' = g − (g/v²)|a|a, v the steady descent speed, with v and the wind the model's own,
/// read again every [`SETTLE_REFRESH_M`] of height (`g_mps2` held: the transient lasts a few
/// v/g). Classic Runge–Kutta, steps of a fifth of the settling time v/g
/// ([`CLIMB_STEP_FRACTION`] of it while the body still climbs) and shorter while the body is
/// faster than v (|a|·h·g/v² ≤ that fraction); a climb's end is its apogee. `None` when it
/// reaches the ground or the next deployment ([`next_deployment`]) first, or does not
/// settle.
fn settle<const N: usize, D: Dynamics<N>>(
    model: &D,
    mode: &Mode,
    (t, top): (f64, f64),
    offset: [f64; 3],
    g_mps2: f64,
    allowed: f64,
) -> Option<Settling> {
    let (mut fall, mut fall_height) = (model.steady_fall(mode, t, top)?, top);
    let mut velocity = [offset[0], offset[1], offset[2] - fall.descent_mps];
    let (mut elapsed, mut moved, mut max_speed) = (0.0, [0.0; 3], 0.0f64);
    let mut apogee = None;
    let (floor, _) = next_deployment(model, mode, top)?;
    for _ in 0..SETTLE_STEPS {
        let v = fall.descent_mps;
        let ground = |a: [f64; 3]| [a[0] + fall.drift_mps.0, a[1] + fall.drift_mps.1, a[2]];
        let speed_of = |a: [f64; 3]| (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
        if velocity[2] < 0.0 {
            // The descent's speed (a climb under the canopy is no descent).
            max_speed = max_speed.max(speed_of(ground(velocity)));
        }
        let off = (velocity[0].abs())
            .max(velocity[1].abs())
            .max((velocity[2] + v).abs());
        if off <= 0.25 * allowed {
            return Some(Settling {
                elapsed_s: elapsed,
                moved_m: moved,
                offset: [velocity[0], velocity[1], velocity[2] + v],
                fall,
                max_speed_mps: max_speed,
                apogee,
            });
        }
        let k = g_mps2 / (v * v);
        let fraction = if velocity[2] > 0.0 {
            CLIMB_STEP_FRACTION
        } else {
            0.2
        };
        let h = fraction * v / g_mps2 / (speed_of(velocity) / v).max(1.0);
        let rate = |a: [f64; 3]| {
            let drag = k * speed_of(a);
            [-drag * a[0], -drag * a[1], -g_mps2 - drag * a[2]]
        };
        let along = |a: [f64; 3], r: [f64; 3], f: f64| std::array::from_fn(|i| a[i] + f * r[i]);
        let k1 = rate(velocity);
        let a2 = along(velocity, k1, 0.5 * h);
        let k2 = rate(a2);
        let a3 = along(velocity, k2, 0.5 * h);
        let k3 = rate(a3);
        let a4 = along(velocity, k3, h);
        let k4 = rate(a4);
        let (moved_before, velocity_before) = (moved, velocity);
        for i in 0..3 {
            // The displacement integrates the velocity the stages met (ground: plus wind).
            let wind = [fall.drift_mps.0, fall.drift_mps.1, 0.0][i];
            moved[i] += h * ((velocity[i] + 2.0 * a2[i] + 2.0 * a3[i] + a4[i]) / 6.0 + wind);
            velocity[i] += h * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]) / 6.0;
        }
        if apogee.is_none() && velocity_before[2] > 0.0 && velocity[2] <= 0.0 {
            // The climb ends inside this step: its instant and place from the cubic Hermite
            // interpolant of (position, velocity) over the step, to 1e-10 s.
            // (position, air velocity), its rate (ground velocity, the air's acceleration).
            let pack = |m: [f64; 3], a: [f64; 3]| [m[0], m[1], m[2], a[0], a[1], a[2]];
            let start = pack(moved_before, velocity_before);
            let end = pack(moved, velocity);
            let start_rate = pack(ground(velocity_before), k1);
            let end_rate = pack(ground(velocity), rate(velocity));
            let at = |tau: f64| dense(&start, &start_rate, &end, &end_rate, h, tau);
            let tau = find_root(|tau| at(tau)[5], h, velocity_before[2], velocity[2]);
            let crest = at(tau);
            let crest_ground = ground([crest[3], crest[4], crest[5]]);
            apogee = Some(Crest {
                after_s: elapsed + tau,
                moved_m: (crest[0], crest[1], crest[2]),
                velocity_mps: (crest_ground[0], crest_ground[1]),
            });
        }
        elapsed += h;
        let height = top + moved[2];
        if height.is_nan() || height <= floor {
            return None;
        }
        // The steady fall where the body is now, once it has dropped far enough for the air
        // to have changed: denser air, perhaps another wind (the ground velocity carries on,
        // so the air velocity takes the wind's change).
        if (height - fall_height).abs() >= SETTLE_REFRESH_M {
            let now = model.steady_fall(mode, t + elapsed, height)?;
            velocity[0] += fall.drift_mps.0 - now.drift_mps.0;
            velocity[1] += fall.drift_mps.1 - now.drift_mps.1;
            (fall, fall_height) = (now, height);
        }
    }
    None
}
