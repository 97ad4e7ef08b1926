//! The planar (3-DOF) model against closed forms derived here, against the 1-DOF model, and
//! staging, throttle and reserve bookkeeping checked by hand.

use thrust_interp::{AnyThrust, ModelKind};
use thrust_sim::*;

const G0: f64 = 9.80665;
const R_EARTH: f64 = 6_371_000.0;

fn vacuum(body: Body, gravity: GravityModel) -> Environment {
    Environment {
        body,
        gravity,
        atmosphere: Atmosphere::Vacuum,
        site_altitude_m: 0.0,
        wind_mps: 0.0,
        wind_from_deg: 0.0,
    }
}

fn us1976() -> Environment {
    Environment {
        atmosphere: Atmosphere::Us1976 {
            temperature_offset_k: 0.0,
        },
        ..vacuum(Body::EARTH, GravityModel::Constant)
    }
}

const VERTICAL: Launch = Launch {
    guided_length_m: 1.0,
    elevation_deg: 90.0,
    heading_deg: 0.0,
    hold_down_s: 0.0,
};

fn tight(method: Method, dt_s: f64, tolerance: f64) -> Settings {
    Settings {
        method,
        dt_s,
        rtol: tolerance,
        atol: tolerance,
        stop: Stop::Landing,
        max_time_s: 3600.0,
        record: false,
        steady_descent: false,
        coast_method: None,
        coast_tolerances: None,
        interpolated_events: false,
        impulse_frame: false,
        maxima: true,
        deadline: None,
    }
}

fn unpowered(name: &str, dry_kg: f64, cd: f64, recovery: Vec<RecoveryDevice>) -> Stage {
    Stage {
        name: name.into(),
        airframe: Vehicle {
            dry_mass_kg: dry_kg,
            reference_area_m2: 1.0,
            drag: Drag::Constant(cd),
            power_on_drag: None,
            recovery,
        },
        propulsion: StagePropulsion::Unpowered,
        ignition_delay_s: 0.0,
        separation_delay_s: 0.0,
        separates_at_apogee: false,
    }
}

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn vertical_coast_reaches_the_inverse_square_apogee() {
    // Energy: v0²/2 − μ/R = −μ/(R + h)  ⇒  h = v0² R / (2μ/R − v0²), μ = g0 R².
    let v0 = 3000.0;
    let mu = G0 * R_EARTH * R_EARTH;
    let expected = v0 * v0 * R_EARTH / (2.0 * mu / R_EARTH - v0 * v0);
    let start = PlanarState {
        vertical_velocity_mps: v0,
        ..PlanarState::default()
    };
    let flight = fly_planar_from(
        &[unpowered("probe", 100.0, 0.0, vec![])],
        Guidance::GravityTurn,
        &vacuum(Body::EARTH, GravityModel::InverseSquare),
        &VERTICAL,
        &tight(Method::Dp45, 0.01, 1e-11),
        0.0,
        start,
    )
    .unwrap();
    assert!(
        relative(flight.apogee_m, expected) < 1e-9,
        "{} vs {expected}",
        flight.apogee_m
    );
    assert!(flight.downrange_m.abs() < 1e-9);
    // And it falls back at the speed it left with.
    assert!(relative(flight.landing_speed_mps.unwrap(), v0) < 1e-8);
}

#[test]
fn specific_energy_is_conserved_in_a_vacuum_coast() {
    let body = Body::EARTH;
    let start = PlanarState {
        horizontal_velocity_mps: 2500.0,
        vertical_velocity_mps: 1500.0,
        ..PlanarState::default()
    };
    let settings = Settings {
        record: true,
        steady_descent: false,
        coast_method: None,
        coast_tolerances: None,
        interpolated_events: false,
        impulse_frame: false,
        maxima: true,
        deadline: None,
        ..tight(Method::Dp45, 0.01, 1e-12)
    };
    let flight = fly_planar_from(
        &[unpowered("probe", 100.0, 0.0, vec![])],
        Guidance::GravityTurn,
        &vacuum(body, GravityModel::InverseSquare),
        &VERTICAL,
        &settings,
        0.0,
        start,
    )
    .unwrap();
    let energy = |s: &Sample| {
        // Independent of the crate's helper: v²/2 − g0 R² / (R + h).
        let v2 = s.horizontal_velocity_mps.powi(2) + s.vertical_velocity_mps.powi(2);
        0.5 * v2 - G0 * R_EARTH * R_EARTH / (R_EARTH + s.altitude_m)
    };
    let initial = energy(&flight.samples[0]);
    assert!(flight.samples.len() > 20);
    let worst = flight
        .samples
        .iter()
        .map(|s| relative(energy(s), initial))
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "energy drifts by {worst:e}");
    assert!(flight.downrange_m > 100_000.0);
}

#[test]
fn a_circular_orbit_keeps_its_altitude_for_one_orbit() {
    let h0 = 200_000.0;
    let mu = G0 * R_EARTH * R_EARTH;
    let r = R_EARTH + h0;
    let speed = (mu / r).sqrt();
    let period = 2.0 * std::f64::consts::PI * (r * r * r / mu).sqrt();
    let settings = Settings {
        record: true,
        steady_descent: false,
        coast_method: None,
        coast_tolerances: None,
        interpolated_events: false,
        impulse_frame: false,
        maxima: true,
        deadline: None,
        max_time_s: period,
        ..tight(Method::Dp45, 1.0, 1e-10)
    };
    let start = PlanarState {
        altitude_m: h0,
        horizontal_velocity_mps: speed,
        ..PlanarState::default()
    };
    let flight = fly_planar_from(
        &[unpowered("satellite", 500.0, 0.0, vec![])],
        Guidance::GravityTurn,
        &vacuum(Body::EARTH, GravityModel::InverseSquare),
        &VERTICAL,
        &settings,
        0.0,
        start,
    )
    .unwrap();
    assert!(flight.landing_time_s.is_none());
    let last = flight.samples.last().unwrap();
    assert!((last.t_s - period).abs() < 1e-6);
    let worst = flight
        .samples
        .iter()
        .map(|s| (s.altitude_m - h0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1.0, "altitude strays {worst} m");
    // One orbit along the surface at radius R: 2πR of downrange.
    assert!(relative(last.downrange_m, 2.0 * std::f64::consts::PI * R_EARTH) < 1e-6);
}

fn c6() -> Propulsion {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../motors/Estes_C6_1.eng"
    ))
    .unwrap();
    let motor = thrust_parser::read_eng(&text).unwrap().remove(0).value;
    let model = AnyThrust::new(&motor, ModelKind::Linear).unwrap();
    Propulsion {
        motor,
        model,
        delay_s: Some(5.0),
        mass_flow: thrust_sim::MassFlow::Impulse,
    }
}

fn alpha(propulsion: Propulsion) -> (Vehicle, Stage) {
    let recovery = vec![RecoveryDevice {
        name: "parachute".into(),
        drag_area_m2: 0.8 * std::f64::consts::PI * 0.305f64.powi(2) / 4.0,
        deploy: Deploy::Ejection,
        streamer: false,
        lag_s: 0.0,
    }];
    let vehicle = Vehicle {
        dry_mass_kg: 0.034,
        reference_area_m2: std::f64::consts::PI * 0.0248f64.powi(2) / 4.0,
        drag: Drag::Constant(0.75),
        power_on_drag: None,
        recovery,
    };
    let stage = Stage {
        name: "alpha".into(),
        airframe: vehicle.clone(),
        propulsion: StagePropulsion::Motors {
            propulsion,
            count: 1,
        },
        ignition_delay_s: 0.0,
        separation_delay_s: 0.0,
        separates_at_apogee: false,
    };
    (vehicle, stage)
}

#[test]
fn vertical_three_dof_equals_one_dof_through_apogee_and_descent() {
    let propulsion = c6();
    let (vehicle, stage) = alpha(propulsion.clone());
    for settings in [
        tight(Method::Rk4, 0.001, 1e-8),
        tight(Method::Dp45, 0.001, 1e-12),
    ] {
        let one = fly(&vehicle, &propulsion, &us1976(), &VERTICAL, &settings).unwrap();
        let three = fly_planar(
            std::slice::from_ref(&stage),
            Guidance::GravityTurn,
            &us1976(),
            &VERTICAL,
            &settings,
        )
        .unwrap();
        let pairs = [
            ("apogee", one.apogee_m, three.apogee_m),
            ("apogee time", one.apogee_time_s, three.apogee_time_s),
            ("max speed", one.max_speed_mps, three.max_speed_mps),
            ("max q", one.max_q_pa, three.max_q_pa),
            (
                "max acceleration",
                one.max_acceleration_mps2,
                three.max_acceleration_mps2,
            ),
            (
                "rail exit",
                one.rail_exit_speed_mps.unwrap(),
                three.rail_exit_speed_mps.unwrap(),
            ),
            (
                "landing time",
                one.landing_time_s.unwrap(),
                three.landing_time_s.unwrap(),
            ),
            (
                "landing speed",
                one.landing_speed_mps.unwrap(),
                three.landing_speed_mps.unwrap(),
            ),
            (
                "burnout altitude",
                one.burnout_altitude_m.unwrap(),
                three.burnout_altitude_m.unwrap(),
            ),
        ];
        for (what, a, b) in pairs {
            assert!(
                relative(b, a) < 1e-9,
                "{what}: 1-DOF {a} vs 3-DOF {b} ({})",
                settings.method
            );
        }
        assert_eq!(one.events.len(), three.events.len());
        for (a, b) in one.events.iter().zip(&three.events) {
            assert_eq!(a.kind, b.kind);
            // A peak's instant is the root of the step interpolant's slope (no model
            // evaluation): good to O(h³) of the step, not to the root-finder's tolerance.
            let tolerance = match a.kind {
                EventKind::MaxQ | EventKind::MaxSpeed => 1e-7,
                _ => 1e-9,
            };
            assert!(
                (a.time_s - b.time_s).abs() < tolerance * a.time_s.max(1.0),
                "{:?}: {} vs {}",
                a.kind,
                a.time_s,
                b.time_s
            );
        }
        assert_eq!(three.downrange_m, 0.0);
        assert_eq!(three.burnout_flight_path_deg, Some(90.0));
    }
}

#[test]
fn a_tilted_rail_flies_downrange_and_lower() {
    let propulsion = c6();
    let (_, stage) = alpha(propulsion);
    let settings = tight(Method::Dp45, 0.001, 1e-9);
    let fly_at = |elevation_deg: f64| {
        fly_planar(
            std::slice::from_ref(&stage),
            Guidance::GravityTurn,
            &us1976(),
            &Launch {
                elevation_deg,
                ..VERTICAL
            },
            &settings,
        )
        .unwrap()
    };
    let (straight, tilted) = (fly_at(90.0), fly_at(80.0));
    assert!(tilted.apogee_m < straight.apogee_m);
    assert!(tilted.downrange_m > 10.0, "{}", tilted.downrange_m);
    // Lift-off needs thrust above the weight along the rail: m g sin ε.
    assert!(tilted.liftoff_time_s < straight.liftoff_time_s);
}

fn liquid(
    name: &str,
    dry_kg: f64,
    propellant_kg: f64,
    reserve_kg: f64,
    engine: LiquidEngine,
) -> Stage {
    Stage {
        name: name.into(),
        airframe: Vehicle {
            dry_mass_kg: dry_kg,
            reference_area_m2: 1.0,
            drag: Drag::Constant(0.3),
            ..Vehicle::default()
        },
        propulsion: StagePropulsion::Liquid {
            engine,
            propellant_kg,
            landing_reserve_kg: reserve_kg,
        },
        ignition_delay_s: 0.0,
        separation_delay_s: 0.0,
        separates_at_apogee: false,
    }
}

#[test]
fn a_throttle_schedule_scales_impulse_and_propellant_by_its_integral() {
    // Full throttle, down to half at 10 s, held: ∫₀ᵗ = t − t²/40 up to 10 s, then
    // 7.5 + 0.5 (t − 10). 1,000 kg usable at 10 kg/s: 100 s of full-throttle flow, so
    // 7.5 + 0.5 (t − 10) = 100 gives cut-off at t = 195 s.
    let engine = LiquidEngine {
        mass_flow_kgps: 10.0,
        isp_sea_level_s: 250.0,
        isp_vacuum_s: 300.0,
        throttle: vec![(0.0, 1.0), (10.0, 0.5)],
    };
    let by_hand = |t: f64| {
        if t <= 10.0 {
            t - t * t / 40.0
        } else {
            7.5 + 0.5 * (t - 10.0)
        }
    };
    for t in [3.0, 10.0, 50.0, 195.0] {
        assert!((engine.throttle_integral_s(t) - by_hand(t)).abs() < 1e-12);
    }
    // Impulse in vacuum by Simpson's rule on the thrust itself.
    let n = 20_000;
    let (a, b) = (0.0, 195.0);
    let step = (b - a) / n as f64;
    let mut impulse = engine.thrust_n(a, 0.0) + engine.thrust_n(b - 1e-12, 0.0);
    for i in 1..n {
        let weight = if i % 2 == 1 { 4.0 } else { 2.0 };
        impulse += weight * engine.thrust_n(a + i as f64 * step, 0.0);
    }
    impulse *= step / 3.0;
    let expected = 10.0 * G0 * 300.0 * by_hand(195.0);
    assert!(
        relative(impulse, expected) < 1e-6,
        "{impulse} vs {expected}"
    );

    // Flown on the Moon (vacuum, constant gravity) straight up: cut-off at 195 s, and the
    // rocket equation holds whatever the throttle: v = g0 Isp ln(m0/m) − g t.
    let stage = liquid("lander", 500.0, 1200.0, 200.0, engine);
    let settings = Settings {
        record: true,
        steady_descent: false,
        coast_method: None,
        coast_tolerances: None,
        interpolated_events: false,
        impulse_frame: false,
        maxima: true,
        deadline: None,
        ..tight(Method::Dp45, 0.01, 1e-11)
    };
    let moon = vacuum(Body::MOON, GravityModel::Constant);
    let flight = fly_planar(&[stage], Guidance::GravityTurn, &moon, &VERTICAL, &settings).unwrap();
    let meco = flight
        .events
        .iter()
        .find(|e| e.kind == EventKind::Meco)
        .unwrap();
    assert!((meco.time_s - 195.0).abs() < 1e-9, "{}", meco.time_s);
    let m0: f64 = 500.0 + 1200.0;
    let m_meco = 500.0 + 200.0;
    let v_expected = G0 * 300.0 * (m0 / m_meco).ln() - 1.62 * 195.0;
    assert!(relative(meco.speed_mps, v_expected) < 1e-8);
    // The reserve is exactly what is left at cut-off.
    let after: Vec<&Sample> = flight
        .samples
        .iter()
        .filter(|s| s.t_s >= 195.0 && s.t_s < 300.0)
        .collect();
    assert!(!after.is_empty());
    for s in after {
        assert_eq!(s.mass_kg, 700.0);
        assert_eq!(s.thrust_n, 0.0);
    }
}

/// The engine of [`liquid_booster`]: 50 kg/s.
fn booster_engine() -> LiquidEngine {
    LiquidEngine {
        mass_flow_kgps: 50.0,
        isp_sea_level_s: 260.0,
        isp_vacuum_s: 290.0,
        throttle: vec![],
    }
}

/// A liquid booster, 1.5 t dry with 4 t of propellant (300 kg of it kept for landing), that
/// separates 2 s after its burnout: at [`BOOSTER_SEPARATION_S`].
fn liquid_booster() -> Stage {
    Stage {
        separation_delay_s: 2.0,
        ..liquid("booster", 1500.0, 4000.0, 300.0, booster_engine())
    }
}

const BOOSTER_SEPARATION_S: f64 = (4000.0 - 300.0) / 50.0 + 2.0;

/// `stack` flown up from the vertical rail in US 1976 air, turning with gravity.
fn fly_vertical(stack: &[Stage], settings: &Settings) -> Flight {
    fly_planar(stack, Guidance::GravityTurn, &us1976(), &VERTICAL, settings).unwrap()
}

/// A recorded sample's 3-DOF state.
fn state_of(sample: &Sample) -> PlanarState {
    PlanarState {
        downrange_m: sample.downrange_m,
        altitude_m: sample.altitude_m,
        horizontal_velocity_mps: sample.horizontal_velocity_mps,
        vertical_velocity_mps: sample.vertical_velocity_mps,
    }
}

#[test]
fn staging_drops_exactly_the_spent_stage_and_the_rest_flies_on() {
    let booster = liquid_booster();
    let capsule = unpowered(
        "capsule",
        800.0,
        0.5,
        vec![RecoveryDevice {
            name: "main".into(),
            drag_area_m2: 100.0,
            deploy: Deploy::Altitude(3000.0),
            streamer: false,
            lag_s: 0.0,
        }],
    );
    let settings = Settings {
        record: true,
        steady_descent: false,
        coast_method: None,
        coast_tolerances: None,
        interpolated_events: false,
        impulse_frame: false,
        maxima: true,
        deadline: None,
        ..tight(Method::Dp45, 0.01, 1e-13)
    };
    let flight = fly_vertical(&[booster, capsule.clone()], &settings);
    let separation_s = BOOSTER_SEPARATION_S;
    let separation = flight
        .events
        .iter()
        .find(|e| e.kind == EventKind::StageSeparation)
        .unwrap();
    assert_eq!(separation.time_s, separation_s);
    let at: Vec<&Sample> = flight
        .samples
        .iter()
        .filter(|s| s.t_s == separation_s)
        .collect();
    assert_eq!(at.len(), 2, "left and right limits at separation");
    assert!((at[0].mass_kg - at[1].mass_kg - (1500.0 + 300.0)).abs() < 1e-9);
    assert_eq!(at[1].mass_kg, 800.0);
    // The capsule alone, from the state at separation, flies the same flight.
    let alone = fly_planar_from(
        &[capsule],
        Guidance::GravityTurn,
        &us1976(),
        &VERTICAL,
        &settings,
        separation_s,
        state_of(at[1]),
    )
    .unwrap();
    assert!(relative(alone.apogee_m, flight.apogee_m) < 1e-9);
    assert!(
        relative(
            alone.landing_time_s.unwrap(),
            flight.landing_time_s.unwrap()
        ) < 1e-9
    );
    assert!(
        relative(
            alone.landing_speed_mps.unwrap(),
            flight.landing_speed_mps.unwrap()
        ) < 1e-8
    );
    // The booster flies on to its own (ballistic) landing.
    assert_eq!(flight.stages.len(), 1);
    let booster = &flight.stages[0];
    assert_eq!(booster.separation_time_s, separation_s);
    assert!(booster.landing_time_s.unwrap() < flight.landing_time_s.unwrap());
}

#[test]
fn a_booster_flown_on_after_separation_coasts_at_the_coast_settings() {
    // The booster separates 2 s after its burnout while the upper stage burns on for 20 s
    // more. From its separation the booster only coasts: the coast's method and tolerances
    // fly it (rtol 1e-11), not the burn's (loose here), so it lands where an unpowered body
    // of its mass flown from the same state at 1e-11 does.
    let upper = liquid("upper", 500.0, 1000.0, 0.0, booster_engine());
    let settings = Settings {
        record: true,
        coast_method: Some(Method::Dp45),
        coast_tolerances: Some((1e-11, 1e-11)),
        ..tight(Method::Bs23, 0.01, 1e-3)
    };
    let flight = fly_vertical(&[liquid_booster(), upper], &settings);
    let separation_s = BOOSTER_SEPARATION_S;
    let at = flight
        .samples
        .iter()
        .find(|s| s.t_s == separation_s)
        .unwrap();
    let twin = fly_planar_from(
        &[unpowered("booster", 1500.0 + 300.0, 0.3, vec![])],
        Guidance::GravityTurn,
        &us1976(),
        &VERTICAL,
        &tight(Method::Dp45, 0.01, 1e-11),
        separation_s,
        state_of(at),
    )
    .unwrap();
    let booster = &flight.stages[0];
    assert!(flight.landing_time_s.unwrap() > separation_s + 20.0);
    let error = relative(
        booster.landing_time_s.unwrap(),
        twin.landing_time_s.unwrap(),
    );
    assert!(error < 1e-8, "{error}");
    let apogee_error = relative(booster.apogee_m, twin.apogee_m);
    assert!(apogee_error < 1e-8, "{apogee_error}");
}

#[test]
fn moon_and_mars_gravity_and_the_mars_atmosphere() {
    assert_eq!(gravity_mps2(Body::MOON, GravityModel::Constant, 0.0), 1.62);
    assert_eq!(
        gravity_mps2(Body::MARS, GravityModel::InverseSquare, 0.0),
        3.71
    );
    let mars_10km = gravity_mps2(Body::MARS, GravityModel::InverseSquare, 10_000.0);
    assert!(relative(mars_10km, 3.71 * (3_389_500.0f64 / 3_399_500.0).powi(2)) < 1e-14);
    // NASA Glenn Research Center, "Mars Atmosphere Model" (grc.nasa.gov/www/k-12/airplane/
    // atmosmrm.html): below 7,000 m T = −31 − 0.000998 h °C, above it T = −23.4 − 0.00222 h;
    // p = 0.699 exp(−0.00009 h) kPa; ρ = p / (0.1921 (T + 273.1)).
    let datum = Atmosphere::Mars.air(0.0);
    assert!((datum.temperature_k - 242.1).abs() < 1e-12);
    assert!((datum.pressure_pa - 699.0).abs() < 1e-9);
    assert!((datum.density_kgpm3 - 0.699 / (0.1921 * 242.1)).abs() < 1e-12);
    let high = Atmosphere::Mars.air(10_000.0);
    assert!((high.temperature_k - (-23.4 - 22.2 + 273.1)).abs() < 1e-9);
    assert!((high.pressure_pa - 699.0 * (-0.9f64).exp()).abs() < 1e-9);
    assert!((high.density_kgpm3 - 0.699 * (-0.9f64).exp() / (0.1921 * (227.5))).abs() < 1e-12);
}

#[test]
fn a_payload_released_at_apogee_and_its_booster_each_land_at_their_own_terminal_speed() {
    // Constant air (1.225 kg/m³) and gravity: a body falling long enough under its canopy
    // lands at v = √(2 m g / (ρ C_D·A)), its airframe's drag area counted with the canopy's.
    let air = Environment {
        atmosphere: Atmosphere::Constant,
        ..vacuum(Body::EARTH, GravityModel::Constant)
    };
    let chute = |name: &str, area_m2: f64| RecoveryDevice {
        name: name.into(),
        drag_area_m2: area_m2,
        deploy: Deploy::Apogee,
        streamer: false,
        lag_s: 0.0,
    };
    let booster = Stage {
        separates_at_apogee: true,
        ..unpowered("booster", 3.0, 0.002, vec![chute("booster chute", 0.5)])
    };
    let payload = unpowered("payload", 1.0, 0.001, vec![chute("payload chute", 0.2)]);
    let settings = tight(Method::Dp45, 0.01, 1e-10);
    let start = PlanarState {
        vertical_velocity_mps: 120.0,
        ..PlanarState::default()
    };
    let flight = fly_planar_from(
        &[booster, payload],
        Guidance::GravityTurn,
        &air,
        &VERTICAL,
        &settings,
        0.0,
        start,
    )
    .unwrap();
    // Up to apogee the stack is one body: its mass, the lowest stage's drag, no canopy.
    let together = unpowered("stack", 4.0, 0.002, vec![]);
    let climb = fly_planar_from(
        &[together],
        Guidance::GravityTurn,
        &air,
        &VERTICAL,
        &Settings {
            stop: Stop::Apogee,
            ..settings
        },
        0.0,
        start,
    )
    .unwrap();
    assert!(relative(flight.apogee_m, climb.apogee_m) < 1e-9);
    let separation = flight
        .events
        .iter()
        .find(|e| e.kind == EventKind::StageSeparation)
        .unwrap();
    assert!((separation.time_s - climb.apogee_time_s).abs() < 1e-6);
    let terminal =
        |mass_kg: f64, drag_area_m2: f64| (2.0 * mass_kg * G0 / (1.225 * drag_area_m2)).sqrt();
    let payload_speed = flight.landing_speed_mps.unwrap();
    assert!(
        relative(payload_speed, terminal(1.0, 0.201)) < 1e-6,
        "{payload_speed}"
    );
    assert_eq!(flight.stages.len(), 1);
    let dropped = &flight.stages[0];
    assert_eq!(dropped.name, "booster");
    assert!((dropped.apogee_m - flight.apogee_m).abs() < 1e-6);
    let booster_speed = dropped.landing_speed_mps.unwrap();
    assert!(
        relative(booster_speed, terminal(3.0, 0.502)) < 1e-6,
        "{booster_speed}"
    );
    // The booster's own canopy opened at its release, and the payload's not before it.
    assert!(
        dropped
            .events
            .iter()
            .any(|e| e.kind == EventKind::Deployment
                && e.device.as_deref() == Some("booster chute")
                && (e.time_s - separation.time_s).abs() < 1e-6)
    );
    assert!(
        !flight
            .events
            .iter()
            .any(|e| e.device.as_deref() == Some("booster chute"))
    );
    // The faster booster lands first, after a fall of roughly apogee / terminal speed.
    let booster_landing_s = dropped.landing_time_s.unwrap();
    assert!(booster_landing_s < flight.landing_time_s.unwrap());
    let fall_s = booster_landing_s - separation.time_s;
    assert!(
        relative(fall_s, flight.apogee_m / terminal(3.0, 0.502)) < 0.05,
        "{fall_s}"
    );
}

#[test]
fn peaks_read_off_the_interpolant_match_the_steps_cut_at_them() {
    // The C6 Alpha off a 5° tilted rail, DP45 at 1e-10: its speed and dynamic pressure peak
    // inside the burn (the thrust falls below the drag before burnout). Stepped exactly to
    // each peak, and with interpolated events, where a step passes a peak and reads it off
    // its interpolant: the same maxima to the cubic interpolant's accuracy (1e-9 here), at
    // the same instant.
    let (_, stage) = alpha(c6());
    let tilted = Launch {
        elevation_deg: 85.0,
        ..VERTICAL
    };
    let exact = Settings {
        // A sample at every step's end.
        record: true,
        ..tight(Method::Dp45, 0.001, 1e-10)
    };
    let interpolated = Settings {
        interpolated_events: true,
        ..exact
    };
    let [cut, passed] = [exact, interpolated].map(|settings| {
        fly_planar(
            std::slice::from_ref(&stage),
            Guidance::GravityTurn,
            &us1976(),
            &tilted,
            &settings,
        )
        .unwrap()
    });
    assert!(
        cut.max_q_time_s < cut.burnout_time_s,
        "{}",
        cut.max_q_time_s
    );
    assert!(relative(passed.max_speed_mps, cut.max_speed_mps) < 1e-8);
    assert!(relative(passed.max_q_pa, cut.max_q_pa) < 1e-8);
    assert!((passed.max_q_time_s - cut.max_q_time_s).abs() < 1e-9);
    // The apogee, under the canopy opened 0.27 s before it, changes nothing either: passed
    // and read off the interpolant too, the flight going on from the step's end (the landing
    // within 3e-11).
    assert!(cut.ejection_time_s.unwrap() < cut.apogee_time_s);
    let step_ends_at = |f: &Flight, t: f64| f.samples.iter().any(|s| s.t_s == t);
    assert!(step_ends_at(&cut, cut.apogee_time_s));
    assert!(!step_ends_at(&passed, passed.apogee_time_s));
    assert!(relative(passed.apogee_m, cut.apogee_m) < 1e-9);
    assert!((passed.apogee_time_s - cut.apogee_time_s).abs() < 1e-9);
    let landing = |f: &Flight| f.landing_time_s.unwrap();
    assert!(relative(landing(&passed), landing(&cut)) < 1e-9);
    // Passing the peaks and the apogee saves the steps that ended there.
    assert!(passed.stats.evaluations < cut.stats.evaluations);
}
