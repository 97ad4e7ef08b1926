//! One Alpha flight on the Estes A8-3 (`examples/alpha_a8.toml`), to apogee and to landing,
//! with DP45 (rtol 1e-6) and RK4 (dt 1 ms); the Alpha off a tilted rail and a liquid launcher
//! in 3-DOF. Run: `cargo bench -p thrust-sim --bench flight`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use thrust_interp::{AnyThrust, ModelKind};
use thrust_parser::{SourceFormat, read_motors};
use thrust_sim::{
    Atmosphere, Body, Deploy, Drag, Environment, GravityModel, Guidance, Launch, LiquidEngine,
    Method, Propulsion, RecoveryDevice, Stage, StagePropulsion, Stop, Vehicle, fly, fly_planar,
};

fn flights(c: &mut Criterion) {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let bytes = std::fs::read(format!("{root}/motors/Estes_A8.eng")).expect("motors/Estes_A8.eng");
    let motor = read_motors(&bytes, SourceFormat::Eng)
        .expect("the A8 reads")
        .remove(0)
        .value;
    let model = AnyThrust::new(&motor, ModelKind::Linear).expect("a linear model of the A8");
    let propulsion = Propulsion {
        motor,
        model,
        delay_s: Some(3.0),
        mass_flow: thrust_sim::MassFlow::Impulse,
    };
    // examples/alpha_a8.toml: 34 g, 24.8 mm, C_D 0.75, a 0.9 m rod, a 12 in parachute (C_D 0.8).
    let vehicle = Vehicle {
        dry_mass_kg: 0.034,
        reference_area_m2: std::f64::consts::PI * 0.0248f64.powi(2) / 4.0,
        drag: Drag::Constant(0.75),
        power_on_drag: None,
        recovery: vec![RecoveryDevice {
            name: "parachute".into(),
            drag_area_m2: 0.8 * std::f64::consts::PI * 0.305f64.powi(2) / 4.0,
            deploy: Deploy::Ejection,
            streamer: false,
            lag_s: 0.0,
        }],
    };
    let environment = Environment {
        body: Body::EARTH,
        gravity: GravityModel::Constant,
        atmosphere: Atmosphere::Us1976 {
            temperature_offset_k: 0.0,
        },
        site_altitude_m: 0.0,
        wind_mps: 0.0,
        wind_from_deg: 0.0,
    };
    let launch = Launch {
        guided_length_m: 0.9,
        elevation_deg: 90.0,
        heading_deg: 0.0,
        hold_down_s: 0.0,
    };
    let mut group = c.benchmark_group("flight_a8_3");
    for (label, method, dt_s, rtol) in [
        ("dp45_rtol1e-6", Method::Dp45, 1e-3, 1e-6),
        ("dp45_rtol1e-8", Method::Dp45, 1e-3, 1e-8),
        ("rk4_dt1ms", Method::Rk4, 1e-3, 1e-8),
    ] {
        for stop in [Stop::Apogee, Stop::Landing] {
            let settings = thrust_sim::Settings {
                method,
                dt_s,
                rtol,
                atol: rtol,
                stop,
                ..thrust_sim::Settings::default()
            };
            let name = format!(
                "{label}/{}",
                if stop == Stop::Apogee {
                    "apogee"
                } else {
                    "landing"
                }
            );
            group.bench_function(name, |b| {
                b.iter(|| {
                    fly(
                        &vehicle,
                        black_box(&propulsion),
                        &environment,
                        &launch,
                        &settings,
                    )
                    .map(|f| f.apogee_m)
                })
            });
        }
    }
    group.finish();

    // The same Alpha off a rail tilted 5 degrees (3-DOF), and a liquid launcher's pitch
    // programme to apogee (the `fly_planar` doc example).
    let mut group = c.benchmark_group("flight_planar");
    let tilted = Launch {
        elevation_deg: 85.0,
        ..launch
    };
    let alpha = Stage::single("alpha", &vehicle, &propulsion);
    let settings = thrust_sim::Settings {
        rtol: 1e-8,
        atol: 1e-8,
        ..thrust_sim::Settings::default()
    };
    group.bench_function("alpha_a8_tilted/landing", |b| {
        b.iter(|| {
            fly_planar(
                black_box(std::slice::from_ref(&alpha)),
                Guidance::GravityTurn,
                &environment,
                &tilted,
                &settings,
            )
            .map(|f| f.apogee_m)
        })
    });
    let engine = LiquidEngine {
        mass_flow_kgps: 260.0,
        isp_sea_level_s: 285.0,
        isp_vacuum_s: 320.0,
        throttle: vec![],
    };
    let launcher = Stage {
        name: "launcher".into(),
        airframe: Vehicle {
            dry_mass_kg: 21_000.0,
            reference_area_m2: 3.8,
            drag: Drag::Constant(0.3),
            ..Vehicle::default()
        },
        ignition_delay_s: 0.0,
        separation_delay_s: 0.0,
        separates_at_apogee: false,
        propulsion: StagePropulsion::Liquid {
            engine,
            propellant_kg: 31_000.0,
            landing_reserve_kg: 0.0,
        },
    };
    let earth = Environment {
        body: Body::EARTH,
        gravity: GravityModel::InverseSquare,
        atmosphere: Atmosphere::Us1976 {
            temperature_offset_k: 0.0,
        },
        site_altitude_m: 0.0,
        wind_mps: 0.0,
        wind_from_deg: 0.0,
    };
    let pad = Launch {
        guided_length_m: 0.0,
        elevation_deg: 90.0,
        heading_deg: 90.0,
        hold_down_s: 0.0,
    };
    let turn = Guidance::PitchProgram {
        initial_deg: 90.0,
        start_s: 12.0,
        final_deg: 15.0,
        end_s: 140.0,
    };
    let to_apogee = thrust_sim::Settings {
        stop: Stop::Apogee,
        ..thrust_sim::Settings::default()
    };
    group.bench_function("launcher/apogee", |b| {
        b.iter(|| {
            fly_planar(
                black_box(std::slice::from_ref(&launcher)),
                turn,
                &earth,
                &pad,
                &to_apogee,
            )
            .map(|f| f.apogee_m)
        })
    });
    group.finish();
}

criterion_group!(benches, flights);
criterion_main!(benches);
