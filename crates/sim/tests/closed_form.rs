//! The simulator against closed forms derived here, not from its own functions, and the
//! integrators' orders of convergence.

use thrust_interp::{AnyThrust, ModelKind};
use thrust_parser::{CurvePoint, Delays, Motor, MotorType, SourceFormat};
use thrust_sim::*;

const G: f64 = 9.80665;

/// A motor of constant thrust `thrust_n` for `burn_s`, then nothing.
fn constant_thrust(thrust_n: f64, burn_s: f64, propellant_kg: f64, total_kg: f64) -> Propulsion {
    let motor = Motor {
        designation: "K1".into(),
        common_name: "K1".into(),
        manufacturer: "Test".into(),
        diameter_m: 0.05,
        length_m: 0.5,
        delays: Delays::default(),
        propellant_mass_kg: propellant_kg,
        total_mass_kg: total_kg,
        points: vec![
            CurvePoint::new(0.0, thrust_n),
            CurvePoint::new(burn_s, thrust_n),
        ],
        comments: String::new(),
        motor_type: MotorType::Unknown,
        source_format: SourceFormat::Eng,
    };
    let model = AnyThrust::new(&motor, ModelKind::Linear).unwrap();
    Propulsion {
        motor,
        model,
        delay_s: None,
        mass_flow: thrust_sim::MassFlow::Impulse,
    }
}

fn environment(atmosphere: Atmosphere) -> Environment {
    Environment {
        body: Body::EARTH,
        gravity: GravityModel::Constant,
        atmosphere,
        site_altitude_m: 0.0,
        wind_mps: 0.0,
        wind_from_deg: 0.0,
    }
}

fn vehicle(dry_kg: f64, cd: f64, area_m2: f64, recovery: Vec<RecoveryDevice>) -> Vehicle {
    Vehicle {
        dry_mass_kg: dry_kg,
        reference_area_m2: area_m2,
        drag: Drag::Constant(cd),
        power_on_drag: None,
        recovery,
    }
}

const LAUNCH: Launch = Launch {
    elevation_deg: 90.0,
    guided_length_m: 1.0,
    heading_deg: 0.0,
    hold_down_s: 0.0,
};

fn settings(method: Method, dt_s: f64, rtol: f64, stop: Stop) -> Settings {
    Settings {
        method,
        dt_s,
        rtol,
        atol: rtol,
        stop,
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

fn relative(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// The highest speed (at burnout, for these flights) and the apogee, each within `rtol`.
fn assert_burnout_and_apogee(flight: &Flight, burnout_mps: f64, apogee_m: f64, rtol: f64) {
    assert!(
        relative(flight.max_speed_mps, burnout_mps) < rtol,
        "{} vs {burnout_mps}",
        flight.max_speed_mps
    );
    assert!(
        relative(flight.apogee_m, apogee_m) < rtol,
        "{} vs {apogee_m}",
        flight.apogee_m
    );
}

#[test]
fn vacuum_rocket_equation() {
    // 2000 N for 5 s, 4 kg of propellant in a 6 kg motor, 10 kg airframe: m0 16, mb 12 kg.
    let (thrust, burn, propellant, motor_total, dry) = (2000.0, 5.0, 4.0, 6.0, 10.0);
    let m0: f64 = dry + motor_total;
    let mb = m0 - propellant;
    let mdot = propellant / burn;
    let ve = thrust / mdot;
    let vb = ve * (m0 / mb).ln() - G * burn;
    let zb = ve * ((mb / mdot) * (mb / m0).ln() + burn) - 0.5 * G * burn * burn;
    let apogee = zb + vb * vb / (2.0 * G);
    let propulsion = constant_thrust(thrust, burn, propellant, motor_total);
    let flight = fly(
        &vehicle(dry, 0.5, 0.01, vec![]),
        &propulsion,
        &environment(Atmosphere::Vacuum),
        &LAUNCH,
        &settings(Method::Dp45, 1e-3, 1e-12, Stop::Apogee),
    )
    .unwrap();
    assert_burnout_and_apogee(&flight, vb, apogee, 1e-6);
    assert!(relative(flight.apogee_time_s, burn + vb / G) < 1e-6);
    assert_eq!(flight.max_mach, None, "no Mach in vacuum");
}

/// Constant mass (no propellant mass), constant thrust, quadratic drag in constant air.
fn drag_case() -> (Vehicle, Propulsion, f64, f64, f64) {
    let (thrust, burn, mass, cd, area) = (60.0, 2.0, 1.5, 0.6, 0.005);
    let b = 0.5 * 1.225 * cd * area;
    let beta = (thrust / mass - G).sqrt();
    let gamma = (b / mass).sqrt();
    let eta2 = b / (mass * G);
    let vb = beta / gamma * (beta * gamma * burn).tanh();
    let zb = (beta * gamma * burn).cosh().ln() / (gamma * gamma);
    let apogee = zb + (1.0 + eta2 * vb * vb).ln() / (2.0 * G * eta2);
    // The motor weighs nothing and burns nothing: the whole mass is the airframe.
    (
        vehicle(mass, cd, area, vec![]),
        constant_thrust(thrust, burn, 0.0, 0.0),
        vb,
        zb,
        apogee,
    )
}

#[test]
fn quadratic_drag_tanh_and_coast_apogee() {
    let (vehicle, propulsion, vb, _zb, apogee) = drag_case();
    let flight = fly(
        &vehicle,
        &propulsion,
        &environment(Atmosphere::Constant),
        &LAUNCH,
        &settings(Method::Dp45, 1e-3, 1e-12, Stop::Apogee),
    )
    .unwrap();
    assert!(
        relative(flight.max_speed_mps, vb) < 1e-6,
        "{} vs {vb}",
        flight.max_speed_mps
    );
    assert!(
        relative(flight.apogee_m, apogee) < 1e-6,
        "{} vs {apogee}",
        flight.apogee_m
    );
}

/// Up on a short burn, down under a 1.2 m parachute (C_D 0.8) opened at apogee: the airframe,
/// the motor, and the terminal speed in sea-level air.
fn parachute_case() -> (Vehicle, Propulsion, f64) {
    let (mass, cd, diameter) = (2.0, 0.8, 1.2);
    let area = std::f64::consts::PI * diameter * diameter / 4.0;
    let chute = RecoveryDevice {
        name: "main".into(),
        drag_area_m2: cd * area,
        deploy: Deploy::Apogee,
        streamer: false,
        lag_s: 0.0,
    };
    let terminal = (2.0 * mass * G / (1.225 * (cd * area + 0.5 * 0.002))).sqrt();
    let airframe = vehicle(mass, 0.5, 0.002, vec![chute]);
    (airframe, constant_thrust(100.0, 1.5, 0.0, 0.0), terminal)
}

#[test]
fn terminal_speed_under_a_canopy() {
    let (airframe, motor, terminal) = parachute_case();
    let flight = fly(
        &airframe,
        &motor,
        &environment(Atmosphere::Constant),
        &LAUNCH,
        &settings(Method::Dp45, 1e-3, 1e-10, Stop::Landing),
    )
    .unwrap();
    let landing = flight.landing_speed_mps.unwrap();
    assert!(
        relative(landing, terminal) < 1e-6,
        "{landing} vs {terminal}"
    );
    let deployment = flight
        .events
        .iter()
        .find(|e| e.kind == EventKind::Deployment)
        .unwrap();
    assert_eq!(deployment.device.as_deref(), Some("main"));
    assert!((deployment.time_s - flight.apogee_time_s).abs() < 1e-12);
}

/// The drag case's apogee error with a fixed step.
fn fixed_step_error(method: Method, dt_s: f64) -> f64 {
    let (vehicle, propulsion, _, _, apogee) = drag_case();
    let flight = fly(
        &vehicle,
        &propulsion,
        &environment(Atmosphere::Constant),
        &LAUNCH,
        &settings(method, dt_s, 1e-8, Stop::Apogee),
    )
    .unwrap();
    (flight.apogee_m - apogee).abs()
}

#[test]
fn euler_converges_at_order_one_and_rk4_at_order_four() {
    let euler = fixed_step_error(Method::Euler, 0.002) / fixed_step_error(Method::Euler, 0.001);
    assert!((euler - 2.0).abs() < 0.1, "Euler ratio {euler}");
    let rk4 = fixed_step_error(Method::Rk4, 0.04) / fixed_step_error(Method::Rk4, 0.02);
    assert!((rk4 - 16.0).abs() < 2.0, "RK4 ratio {rk4}");
}

#[test]
fn dp45_agrees_with_fine_rk4_on_a_real_motor() {
    let text = std::fs::read(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../motors/Estes_C6_1.eng"
    ))
    .unwrap();
    let motor = thrust_parser::read_motors(&text, SourceFormat::Eng)
        .unwrap()
        .remove(0)
        .value;
    let model = AnyThrust::new(&motor, ModelKind::Linear).unwrap();
    let propulsion = Propulsion {
        motor,
        model,
        delay_s: None,
        mass_flow: thrust_sim::MassFlow::Impulse,
    };
    let alpha = vehicle(
        0.034,
        0.75,
        std::f64::consts::PI * 0.0248f64.powi(2) / 4.0,
        vec![],
    );
    let earth = environment(Atmosphere::Us1976 {
        temperature_offset_k: 0.0,
    });
    let fine = fly(
        &alpha,
        &propulsion,
        &earth,
        &LAUNCH,
        &settings(Method::Rk4, 1e-5, 1e-8, Stop::Apogee),
    )
    .unwrap();
    let adaptive = fly(
        &alpha,
        &propulsion,
        &earth,
        &LAUNCH,
        &settings(Method::Dp45, 1e-3, 1e-10, Stop::Apogee),
    )
    .unwrap();
    assert!(
        relative(adaptive.apogee_m, fine.apogee_m) < 1e-7,
        "{} vs {}",
        adaptive.apogee_m,
        fine.apogee_m
    );
    assert!(relative(adaptive.max_speed_mps, fine.max_speed_mps) < 1e-7);
}

#[test]
fn a_rocket_too_heavy_never_leaves_the_pad() {
    let error = fly(
        &vehicle(50.0, 0.5, 0.01, vec![]),
        &constant_thrust(100.0, 1.0, 0.1, 0.2),
        &environment(Atmosphere::Constant),
        &LAUNCH,
        &Settings::default(),
    )
    .unwrap_err();
    assert!(
        error
            .to_string()
            .starts_with("the rocket never leaves the pad: peak thrust 100.00 N < weight 492.29 N"),
        "{error}"
    );
}

#[test]
fn a_flight_without_end_hits_the_guard() {
    // In vacuum on the Moon with no recovery a 10 s guard ends it before landing.
    let mut moon = environment(Atmosphere::Vacuum);
    moon.body = Body::MOON;
    let mut guard = settings(Method::Dp45, 1e-3, 1e-8, Stop::Landing);
    guard.max_time_s = 10.0;
    let error = fly(
        &vehicle(1.0, 0.5, 0.01, vec![]),
        &constant_thrust(100.0, 2.0, 0.0, 0.0),
        &moon,
        &LAUNCH,
        &guard,
    )
    .unwrap_err();
    assert_eq!(error, SimError::DoesNotEnd { max_time_s: 10.0 });
}

#[test]
fn a_flight_past_its_deadline_stops() {
    // The same flight as above, stepped finely (thousands of steps), with a deadline already
    // past: it stops with OutOfTime; without one it flies.
    let propulsion = constant_thrust(2000.0, 5.0, 4.0, 6.0);
    let fine = Settings {
        deadline: Some(std::time::Instant::now()),
        ..settings(Method::Rk4, 1e-3, 1e-12, Stop::Apogee)
    };
    let flown = |settings: &Settings| {
        fly(
            &vehicle(10.0, 0.5, 0.01, vec![]),
            &propulsion,
            &environment(Atmosphere::Vacuum),
            &LAUNCH,
            settings,
        )
    };
    assert!(matches!(flown(&fine), Err(thrust_sim::SimError::OutOfTime)));
    assert!(
        flown(&Settings {
            deadline: None,
            ..fine
        })
        .is_ok()
    );
}

/// A zigzag curve of `points` thrusts around 100 N, 0.05 s apart, cut off at the last, with no
/// propellant (so the mass, 2 kg, stays put and the thrust's acceleration is exactly
/// piecewise linear): the motor, and its ∫T dt and ∫∫T dt² to burnout worked segment by
/// segment here (a linear piece from T₀ to T₁ over w adds w(T₀+T₁)/2 to the first and
/// I₀w + w²(T₀/3 + T₁/6) to the second).
fn zigzag(points: usize) -> (Propulsion, f64, f64, f64) {
    let curve: Vec<(f64, f64)> = (0..points)
        .map(|k| {
            let thrust = if k % 2 == 0 { 130.0 } else { 70.0 };
            (0.05 * k as f64, thrust)
        })
        .collect();
    let (mut impulse, mut second) = (0.0, 0.0);
    for pair in curve.windows(2) {
        let ((t0, f0), (t1, f1)) = (pair[0], pair[1]);
        let w = t1 - t0;
        second += impulse * w + w * w * (f0 / 3.0 + f1 / 6.0);
        impulse += 0.5 * w * (f0 + f1);
    }
    let mut propulsion = constant_thrust(100.0, 1.0, 0.0, 0.5);
    propulsion.motor.points = curve.iter().map(|&(t, f)| CurvePoint::new(t, f)).collect();
    propulsion.model = AnyThrust::new(&propulsion.motor, ModelKind::Linear).unwrap();
    let burn_s = curve.last().map_or(0.0, |p| p.0);
    (propulsion, impulse, second, burn_s)
}

#[test]
fn the_impulse_frame_flies_a_zigzag_curve_exactly_in_a_few_steps() {
    // In vacuum, straight up, a constant mass, the thrust above the weight to the cut-off
    // (the highest speed there): v_b = I/m − g t_b, z_b = (∫∫T)/m − g t_b²/2,
    // apogee z_b + v_b²/2g. In the impulse frame only gravity is left to integrate, which
    // Bogacki–Shampine does exactly however long the steps: at a loose tolerance, only
    // every fourth of the curve's 20 bends ends a step. (Flown in the rocket's own state, a step ends at each
    // bend, and is exact too: straight lines are what a third-order method integrates
    // exactly.)
    let (propulsion, impulse, second, burn_s) = zigzag(21);
    let mass = 2.0;
    let v_b = impulse / mass - G * burn_s;
    let z_b = second / mass - 0.5 * G * burn_s * burn_s;
    let apogee = z_b + v_b * v_b / (2.0 * G);
    let airframe = vehicle(mass - 0.5, 0.5, 0.01, vec![]);
    let framed = Settings {
        impulse_frame: true,
        ..settings(Method::Bs23, 1e-3, 1e-3, Stop::Apogee)
    };
    let plain = Settings {
        impulse_frame: false,
        ..framed
    };
    let vacuum = environment(Atmosphere::Vacuum);
    let flights =
        [framed, plain].map(|s| fly(&airframe, &propulsion, &vacuum, &LAUNCH, &s).unwrap());
    for flight in &flights {
        assert_burnout_and_apogee(flight, v_b, apogee, 1e-9);
    }
    // Stepped in the rocket's own state, every segment costs a step of three evaluations;
    // in the frame a step crosses up to four bends.
    let (framed_steps, plain_steps) = (flights[0].stats, flights[1].stats);
    assert!(plain_steps.accepted > 20, "{plain_steps:?}");
    assert!(
        2 * framed_steps.evaluations < plain_steps.evaluations,
        "{framed_steps:?} against {plain_steps:?}"
    );
    // The same in 3-DOF, off a rail tilted 10°: the thrust along the velocity (the air is
    // gone, so along the flight path) turns with it, which the frame leaves to the
    // integrator. Against Dormand–Prince at 1e-11: within the loose tolerance in a few
    // steps, and converging with it (the frame changes the variables, not the equations).
    let tilted = Launch {
        elevation_deg: 80.0,
        ..LAUNCH
    };
    let stage = Stage::single("zigzag", &airframe, &propulsion);
    let tight = Settings {
        rtol: 1e-9,
        atol: 1e-9,
        ..framed
    };
    let reference = settings(Method::Dp45, 1e-3, 1e-11, Stop::Apogee);
    let planar = [framed, tight, reference].map(|s| {
        fly_planar(
            std::slice::from_ref(&stage),
            Guidance::GravityTurn,
            &vacuum,
            &tilted,
            &s,
        )
        .unwrap()
    });
    assert!(relative(planar[0].apogee_m, planar[2].apogee_m) < 1e-3);
    assert!(planar[0].stats.accepted < 15, "{:?}", planar[0].stats);
    assert!(relative(planar[1].apogee_m, planar[2].apogee_m) < 1e-8);
    assert!(relative(planar[1].max_speed_mps, planar[2].max_speed_mps) < 1e-8);
}

/// From rest at apogee H in constant air, quadratic drag of terminal speed v: the height
/// fallen by t is (v²/g) ln cosh(g t / v), so the ground comes (v/g) arcosh(exp(g H / v²))
/// after apogee (to `tolerance_s`).
fn assert_fall_from_apogee(name: &str, flight: &Flight, terminal: f64, tolerance_s: f64) {
    let fall_s = terminal / G * (G * flight.apogee_m / (terminal * terminal)).exp().acosh();
    let landing_s = flight.landing_time_s.unwrap();
    assert!(
        (landing_s - flight.apogee_time_s - fall_s).abs() < tolerance_s,
        "{name}: lands {landing_s} s, apogee {} s + fall {fall_s} s",
        flight.apogee_time_s
    );
}

#[test]
fn a_fall_from_apogee_under_a_canopy_takes_the_closed_form_time() {
    // From rest at apogee H in constant air, quadratic drag: the height fallen by t is
    // (v²/g) ln cosh(g t / v), so the ground comes after (v/g) arcosh(exp(g H / v²)). The
    // descent stepped to the ground (to 1e-9 s), and the Monte Carlo shortcut (the
    // transient flown by the settling model, then quadrature over height: to 0.1 ms of a
    // 37 s fall), against it.
    let (airframe, motor, terminal) = parachute_case();
    let stepped = settings(Method::Dp45, 1e-3, 1e-10, Stop::Landing);
    let shortcut = Settings {
        steady_descent: true,
        ..stepped
    };
    let air = environment(Atmosphere::Constant);
    for (name, s, tolerance_s) in [("stepped", stepped, 1e-9), ("shortcut", shortcut, 1e-4)] {
        let flight = fly(&airframe, &motor, &air, &LAUNCH, &s).unwrap();
        assert_fall_from_apogee(name, &flight, terminal, tolerance_s);
    }
}

#[test]
fn a_canopy_opened_on_the_way_up_tops_out_at_the_closed_form_height() {
    // The charge fires 3 s after burnout, still climbing at w₀: from there quadratic drag
    // with terminal speed v (canopy and body) stops the climb after (v/g) atan(w₀/v), at
    // (v²/2g) ln(1 + w₀²/v²) above, and the fall from that apogee takes the closed-form
    // time above. Stepped to 1e-10, and by the Monte Carlo shortcut (the climb and the
    // transient by the settling model; opened at over five times v, its apogee 2.5e-7 off),
    // each against it.
    let (mut airframe, mut motor, terminal) = parachute_case();
    airframe.recovery[0].deploy = Deploy::Ejection;
    motor.delay_s = Some(3.0);
    let stepped = settings(Method::Dp45, 1e-3, 1e-10, Stop::Landing);
    let shortcut = Settings {
        steady_descent: true,
        ..stepped
    };
    let air = environment(Atmosphere::Constant);
    // (apogee, relative; apogee time, s; landing time, s)
    let cases = [
        ("stepped", stepped, (1e-9, 1e-9, 1e-9)),
        ("shortcut", shortcut, (1e-6, 1e-5, 1e-4)),
    ];
    for (name, s, (apogee_rtol, apogee_s, tolerance_s)) in cases {
        let flight = fly(&airframe, &motor, &air, &LAUNCH, &s).unwrap();
        let opened = flight
            .events
            .iter()
            .find(|e| e.kind == EventKind::Deployment)
            .unwrap();
        let climb = opened.speed_mps;
        assert!(climb > terminal, "{name}: opens at {climb} m/s");
        let rise_s = terminal / G * (climb / terminal).atan();
        let rise_m = terminal * terminal / (2.0 * G) * (1.0 + (climb / terminal).powi(2)).ln();
        assert!(
            relative(flight.apogee_m, opened.altitude_m + rise_m) < apogee_rtol,
            "{name}: apogee {} m, opened at {} m + {rise_m} m",
            flight.apogee_m,
            opened.altitude_m
        );
        assert!(
            (flight.apogee_time_s - opened.time_s - rise_s).abs() < apogee_s,
            "{name}: apogee at {} s, opened at {} s + {rise_s} s",
            flight.apogee_time_s,
            opened.time_s
        );
        assert_fall_from_apogee(name, &flight, terminal, tolerance_s);
    }
}
