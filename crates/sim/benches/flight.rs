//! One Alpha flight on the Estes A8-3 (`examples/alpha_a8.toml`), to apogee and to landing,
//! with DP45 (rtol 1e-6) and RK4 (dt 1 ms). Run: `cargo bench -p thrust-sim --bench flight`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use thrust_interp::{AnyThrust, ModelKind};
use thrust_parser::{SourceFormat, read_motors};
use thrust_sim::{Method, Propulsion, Stop, fly, read_rocket_file};

fn flights(c: &mut Criterion) {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let (Ok(text), Ok(bytes)) = (
        std::fs::read_to_string(format!("{root}/examples/alpha_a8.toml")),
        std::fs::read(format!("{root}/motors/Estes_A8.eng")),
    ) else {
        return;
    };
    let (Ok(spec), Ok(mut motors)) = (
        read_rocket_file(&text),
        read_motors(&bytes, SourceFormat::Eng),
    ) else {
        return;
    };
    let motor = motors.remove(0).value;
    let Ok(model) = AnyThrust::new(&motor, ModelKind::Linear) else {
        return;
    };
    let propulsion = Propulsion {
        motor,
        model,
        delay_s: Some(3.0),
    };
    let (vehicle, environment, launch) = (spec.vehicle(), spec.environment(), spec.launch());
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
                ..spec.settings()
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
}

criterion_group!(benches, flights);
criterion_main!(benches);
