//! Time per `thrust_n(t)` evaluation of each model in a 1-kHz sweep over a burn (the
//! Cesaroni M1670 and the Estes C6). Run: `cargo bench -p thrust-interp --bench thrust_eval`.
//! Each iteration evaluates the whole sweep; divide by the element count for ns/evaluation
//! (criterion reports it as elements/s).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::Path;
use thrust_interp::{AnyThrust, ModelKind, ThrustModel};
use thrust_parser::{SourceFormat, read_motors};

fn sweep(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../motors");
    let mut group = c.benchmark_group("thrust_eval");
    for file in ["Cesaroni_M1670.eng", "Estes_C6_1.eng"] {
        let bytes = std::fs::read(root.join(file)).unwrap_or_else(|e| panic!("motors/{file}: {e}"));
        let motor = read_motors(&bytes, SourceFormat::Eng)
            .unwrap_or_else(|e| panic!("motors/{file}: {e}"))
            .remove(0)
            .value;
        let times: Vec<f64> = (0..=(motor.burn_end_s() * 1000.0) as usize)
            .map(|i| i as f64 * 1e-3)
            .collect();
        group.throughput(Throughput::Elements(times.len() as u64));
        for kind in [
            ModelKind::Linear,
            ModelKind::Spline,
            ModelKind::Polynomial { degree: 4 },
        ] {
            let model = AnyThrust::new(&motor, kind)
                .unwrap_or_else(|e| panic!("{} of motors/{file}: {e}", kind.name()));
            group.bench_function(format!("{}/{}", kind.name(), motor.designation), |b| {
                b.iter(|| {
                    times
                        .iter()
                        .map(|&t| model.thrust_n(black_box(t)))
                        .sum::<f64>()
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, sweep);
criterion_main!(benches);
