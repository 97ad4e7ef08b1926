//! Monte Carlo's integration shortcuts against the full integration: the statistics of the
//! dispersion example at Monte Carlo's settings against the same samples flown at rtol 1e-10
//! with every step of the descent integrated.

use std::path::{Path, PathBuf};
use thrust_design::{MonteCarlo, Outcome, Overrides, Statistics, prepare};
use thrust_sim::{Method, Settings};

fn example(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

fn scenario(name: &str) -> thrust_design::Scenario {
    let library = thrust_library::Library { user_dir: None };
    let overrides = Overrides::new(&library);
    prepare(&example(name), &overrides).expect("the example prepares")
}

/// The full integration: Dormand–Prince at 1e-10 all the way, the descent stepped.
fn reference(settings: &Settings) -> Settings {
    Settings {
        method: Method::Dp45,
        coast_method: None,
        coast_tolerances: None,
        interpolated_events: false,
        impulse_frame: false,
        rtol: 1e-10,
        atol: 1e-10,
        steady_descent: false,
        ..*settings
    }
}

/// One result of a sample, where it has one.
type Quantity = fn(&Outcome) -> Option<f64>;

fn column(outcomes: &[Outcome], f: Quantity) -> Vec<f64> {
    outcomes.iter().filter_map(f).collect()
}

#[test]
fn monte_carlo_statistics_match_the_full_integration() {
    let prepared = scenario("alpha_a8_dispersion.toml");
    let fast = MonteCarlo::new(&prepared).expect("a Monte Carlo of the example");
    let mut full = MonteCarlo::new(&prepared).expect("a Monte Carlo of the example");
    full.settings = reference(&fast.settings);
    let samples = 10_000;
    let runs = [&fast, &full].map(|mc| mc.run(samples, 1, None, &|_| {}).flown());
    assert_eq!(runs[0].len(), samples);
    assert_eq!(runs[1].len(), samples);
    let quantities: [(&str, Quantity); 5] = [
        ("apogee_m", |o| Some(o.apogee_m)),
        // Read off a step's interpolant where the step passes the peak.
        ("max_speed_mps", |o| Some(o.max_speed_mps)),
        ("landing_distance_m", |o| o.landing_distance_m),
        ("crossrange_m", |o| Some(o.crossrange_m)),
        ("landing_speed_mps", |o| o.landing_speed_mps),
    ];
    for (name, f) in quantities {
        let (a, b) = (
            Statistics::of(&column(&runs[0], f)),
            Statistics::of(&column(&runs[1], f)),
        );
        for (what, x, y) in [
            ("mean", a.mean, b.mean),
            ("p05", a.p05, b.p05),
            ("p50", a.p50, b.p50),
            ("p95", a.p95, b.p95),
        ] {
            // 0.1 % of the value, and never more than 1 m.
            let tolerance = (1e-3 * y.abs()).min(1.0);
            assert!(
                (x - y).abs() <= tolerance,
                "{name} {what}: Monte Carlo {x}, full integration {y}"
            );
        }
    }
}

/// Monte Carlo's settings for `prepared` with the flight after burnout stepped at 1e-10,
/// with the descent's shortcut or without it: what tells them apart is the shortcut alone.
fn shortcut_and_stepped(prepared: &thrust_design::Scenario) -> [MonteCarlo<'_>; 2] {
    [true, false].map(|steady_descent| {
        let mut mc = MonteCarlo::new(prepared).expect("a Monte Carlo of the example");
        mc.settings.coast_tolerances = Some((1e-10, 1e-10));
        mc.settings.steady_descent = steady_descent;
        mc
    })
}

#[test]
fn the_steady_descent_lands_where_the_stepped_one_does() {
    // Sample by sample: the shortcut against every step of the same flight, landing point
    // within 1 m (here millimetres), apogee to 1e-6 (most of these samples eject before
    // apogee, so the shortcut flies the end of the climb under the canopy too).
    let prepared = scenario("alpha_a8_dispersion.toml");
    let [shortcut, stepped] = shortcut_and_stepped(&prepared);
    let runs = [&shortcut, &stepped].map(|mc| mc.run(500, 7, None, &|_| {}).flown());
    for (a, b) in runs[0].iter().zip(&runs[1]) {
        assert!((a.apogee_m - b.apogee_m).abs() <= 1e-6 * b.apogee_m);
        let miss = (a.downrange_m - b.downrange_m).hypot(a.crossrange_m - b.crossrange_m);
        assert!(miss < 0.05, "landing points {miss} m apart");
        let (speed_a, speed_b) = (a.landing_speed_mps.unwrap(), b.landing_speed_mps.unwrap());
        assert!((speed_a - speed_b).abs() < 1e-3 * speed_b);
        assert!(a.evaluations < b.evaluations);
    }
}

#[test]
fn a_dual_deploy_descent_by_quadrature_opens_the_main_at_its_height() {
    // The drogue's fall is integrated down to the main's deployment height, the main's
    // transient stepped, then its fall integrated: the landing as the stepped descent's.
    let prepared = scenario("l850_dual_deploy.toml");
    let shortcut = MonteCarlo::new(&prepared).expect("a Monte Carlo of the example");
    let mut stepped = MonteCarlo::new(&prepared).expect("a Monte Carlo of the example");
    stepped.settings.steady_descent = false;
    let p = thrust_design::Perturbation::default();
    let (a, b) = (shortcut.fly(&p).unwrap(), stepped.fly(&p).unwrap());
    let miss = (a.downrange_m - b.downrange_m).hypot(a.crossrange_m - b.crossrange_m);
    assert!(miss < 1.0, "landing points {miss} m apart");
    let (speed_a, speed_b) = (a.landing_speed_mps.unwrap(), b.landing_speed_mps.unwrap());
    assert!((speed_a - speed_b).abs() < 1e-3 * speed_b);
    assert!(a.evaluations < b.evaluations);
}

#[test]
fn six_dof_and_staged_descents_by_quadrature_land_where_the_stepped_ones_do() {
    // The 6-DOF model (a point mass under its canopy) and a two-stage rocket whose booster
    // is flown on to its own landing: the shortcut against every step of the same flight.
    for name in ["alpha_parts_c6.toml", "two_stage_c6.toml"] {
        let prepared = scenario(name);
        let [shortcut, stepped] = shortcut_and_stepped(&prepared);
        let runs = [&shortcut, &stepped].map(|mc| mc.run(40, 3, None, &|_| {}).flown());
        for (a, b) in runs[0].iter().zip(&runs[1]) {
            assert!(
                (a.apogee_m - b.apogee_m).abs() <= 1e-6 * b.apogee_m,
                "{name}: apogee {} vs {} m",
                a.apogee_m,
                b.apogee_m
            );
            let miss = (a.downrange_m - b.downrange_m).hypot(a.crossrange_m - b.crossrange_m);
            assert!(miss < 0.1, "{name}: landing points {miss} m apart");
            for (x, y) in a.stage_landings.iter().zip(&b.stage_landings) {
                let (x, y) = (x.landing_distance_m.unwrap(), y.landing_distance_m.unwrap());
                assert!((x - y).abs() < 0.1, "{name}: a dropped stage {x} vs {y} m");
            }
            assert!(a.evaluations < b.evaluations, "{name}");
        }
    }
}

#[test]
fn a_staged_rockets_statistics_match_its_full_integration() {
    // Two motors, a booster flown on to its own landing: Monte Carlo's settings against the
    // file's (rtol 1e-8, the descents stepped), 2,000 samples. (At rtol 1e-3 the mean apogee
    // is 0.15 % high: the reason for 1e-4.)
    let prepared = scenario("two_stage_c6.toml");
    let fast = MonteCarlo::new(&prepared).expect("a Monte Carlo of the example");
    let mut full = MonteCarlo::new(&prepared).expect("a Monte Carlo of the example");
    full.settings = thrust_design::full_integration_settings(&prepared.settings);
    let runs = [&fast, &full].map(|mc| mc.run(2000, 4, None, &|_| {}).flown());
    let quantities: [(&str, Quantity); 3] = [
        ("apogee_m", |o| Some(o.apogee_m)),
        ("landing_distance_m", |o| o.landing_distance_m),
        ("booster landing_distance_m", |o| {
            o.stage_landings.first().and_then(|s| s.landing_distance_m)
        }),
    ];
    for (name, f) in quantities {
        let (a, b) = (
            Statistics::of(&column(&runs[0], f)),
            Statistics::of(&column(&runs[1], f)),
        );
        for (what, x, y) in [
            ("mean", a.mean, b.mean),
            ("p50", a.p50, b.p50),
            ("p95", a.p95, b.p95),
        ] {
            let tolerance = (1e-3 * y.abs()).clamp(0.05, 1.0);
            assert!(
                (x - y).abs() <= tolerance,
                "{name} {what}: Monte Carlo {x}, full integration {y}"
            );
        }
    }
}
