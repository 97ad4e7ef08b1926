//! Parses the whole motor-file corpus, `.eng` and `.rse` separately, and reports MB/s.
//! Run: `cargo bench -p thrust-parser --bench parse_corpus` (the corpus is `../shared/corpus`,
//! or `$THRUST_CORPUS`).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use thrust_parser::{SourceFormat, read_motor_entries};

fn corpus_dir() -> PathBuf {
    match std::env::var_os("THRUST_CORPUS") {
        Some(dir) => PathBuf::from(dir),
        None => Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/corpus"),
    }
}

fn files(folder: &str) -> Vec<Vec<u8>> {
    let Ok(entries) = std::fs::read_dir(corpus_dir().join(folder)) else {
        eprintln!("no corpus at {}", corpus_dir().display());
        return Vec::new();
    };
    entries
        .filter_map(Result::ok)
        .filter_map(|e| std::fs::read(e.path()).ok())
        .collect()
}

fn parse_corpus(c: &mut Criterion) {
    let mut group = c.benchmark_group("parse_corpus");
    for (folder, format) in [("eng", SourceFormat::Eng), ("rse", SourceFormat::Rse)] {
        let files = files(folder);
        if files.is_empty() {
            continue;
        }
        let bytes: usize = files.iter().map(Vec::len).sum();
        group.throughput(Throughput::Bytes(bytes as u64));
        group.bench_function(folder, |b| {
            b.iter(|| {
                let mut motors = 0;
                for file in &files {
                    if let Ok(entries) = read_motor_entries(black_box(file), format) {
                        motors += entries.len();
                    }
                }
                motors
            })
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = parse_corpus
}
criterion_main!(benches);
