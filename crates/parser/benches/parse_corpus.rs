//! Parses the whole motor-file corpus, `.eng` and `.rse` separately, and reports MB/s.
//! Run: `cargo bench -p thrust-parser --bench parse_corpus` (the corpus is `$THRUST_CORPUS`,
//! else `../shared/corpus`, else the committed sample).

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use std::hint::black_box;
use thrust_parser::{SourceFormat, read_motor_entries};

/// The files of `folder` in the full corpus, else in the committed sample (which is said).
fn files(folder: &str) -> Vec<Vec<u8>> {
    let root =
        thrust_testdata::full_corpus("parse_corpus").unwrap_or_else(thrust_testdata::sample_dir);
    let files: Vec<Vec<u8>> = thrust_testdata::motor_files(&root)
        .into_iter()
        .filter(|(name, _)| name.starts_with(folder))
        .map(|(name, path)| std::fs::read(&path).unwrap_or_else(|e| panic!("{name}: {e}")))
        .collect();
    assert!(
        !files.is_empty(),
        "no {folder} files under {}",
        root.display()
    );
    files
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
