//! One flight of the Alpha described by parts to apogee in each model, and of RocketPy's Calisto
//! in 6-DOF (scripts/peer-rocketpy.sh sets this beside RocketPy's time), the airframe's tables
//! built once beforehand (as `thrust sim` builds them when it reads the file).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use thrust_design::{Overrides, prepare};
use thrust_sim::{FlightModel, Stop};

fn bench(c: &mut Criterion) {
    let library = thrust_library::Library { user_dir: None };
    let options = Overrides::new(&library);
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/alpha_parts_c6.toml");
    let Ok(mut scenario) = prepare(&path, &options) else {
        return;
    };
    scenario.settings.stop = Stop::Apogee;
    scenario.settings.record = false;
    for (name, model) in [("6dof", FlightModel::SixDof), ("1dof", FlightModel::OneDof)] {
        scenario.spec.flight_model = model;
        c.bench_function(
            &format!("alpha by parts to apogee, {name}, rtol 1e-8"),
            |b| b.iter(|| black_box(scenario.fly().map(|f| f.apogee_m).unwrap_or(0.0))),
        );
    }
    let calisto = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/calisto/calisto.toml");
    if let Ok(mut calisto) = prepare(&calisto, &options) {
        calisto.settings.record = false;
        c.bench_function("calisto to apogee, 6dof, its file's rtol", |b| {
            b.iter(|| black_box(calisto.fly().map(|f| f.apogee_m).unwrap_or(0.0)))
        });
        c.bench_function("calisto rigid body built from the airframe", |b| {
            b.iter(|| {
                black_box(
                    thrust_design::rigid_rocket(&calisto, &calisto.stages).map(|r| r.parts.len()),
                )
            })
        });
    }
    c.bench_function(
        "6dof rigid body built from the airframe (tables once per rocket)",
        |b| {
            b.iter(|| {
                black_box(
                    thrust_design::rigid_rocket(&scenario, &scenario.stages).map(|r| r.parts.len()),
                )
            })
        },
    );
}

criterion_group!(benches, bench);
criterion_main!(benches);
