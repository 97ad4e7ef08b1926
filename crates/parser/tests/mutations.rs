//! 10,000 randomly mutated corpus files (seeded) for each reader: each returns `Ok` or an
//! error with a position (or one about the whole file), never a panic. A watchdog aborts the
//! run if one input takes more than 10 s: it only catches hangs, it is not a speed test.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{Duration, Instant};
use thrust_parser::{
    CurveMetadata, ErrorKind, SourceFormat, decode_text, read_csv_curve, read_motor_entries,
};

const INPUTS_PER_READER: usize = 10_000;

/// xorshift64*: small, seeded, reproducible.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

const TOKENS: &[&[u8]] = &[
    b";",
    b"\n",
    b"\r\n",
    b"\r",
    b" ",
    b"\t",
    b"-",
    b",",
    b"P",
    b"100",
    b"0",
    b".",
    b"e",
    b"E-4",
    b"NaN",
    b"inf",
    b"-1",
    b"1e400",
    b"\xEF\xBB\xBF",
    b"\xFF",
    b"<",
    b">",
    b"/>",
    b"\"",
    b"&amp;",
    b"&bomb;",
    b"<engine",
    b"<data>",
    b"<eng-data t=\"0.1\" f=\"5\"/>",
    b"<![CDATA[",
    b"]]>",
    b"A8 18 70 3-5 0.0033 0.01635 Estes\n",
    b"0.1 5\n",
];

fn mutate(rng: &mut Rng, input: &[u8]) -> Vec<u8> {
    let mut bytes = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let at = rng.below(bytes.len() + 1);
        match rng.below(6) {
            0 if !bytes.is_empty() => {
                let i = rng.below(bytes.len());
                bytes[i] ^= 1 << rng.below(8);
            }
            1 => {
                let token = TOKENS[rng.below(TOKENS.len())];
                bytes.splice(at..at, token.iter().copied());
            }
            2 => {
                let end = (at + rng.below(64)).min(bytes.len());
                bytes.drain(at..end);
            }
            3 => {
                let end = (at + rng.below(256)).min(bytes.len());
                let copy = bytes[at..end].to_vec();
                let to = rng.below(bytes.len() + 1);
                bytes.splice(to..to, copy);
            }
            4 => bytes.truncate(at),
            _ => bytes.insert(at.min(bytes.len()), rng.next() as u8),
        }
    }
    bytes
}

/// The seeds: the committed sample's files of `folder` (the full corpus when it is there).
fn corpus(folder: &str) -> Vec<Vec<u8>> {
    let root =
        thrust_testdata::full_corpus("mutations").unwrap_or_else(thrust_testdata::sample_dir);
    let mut paths: Vec<PathBuf> = thrust_testdata::motor_files(&root)
        .into_iter()
        .filter(|(name, _)| name.starts_with(folder))
        .map(|(_, path)| path)
        .collect();
    paths.sort();
    // The 889-motor files make slow seeds without adding cases; the rest cover every quirk.
    paths
        .into_iter()
        .map(|p| std::fs::read(p).unwrap())
        .filter(|b| b.len() < 64 * 1024)
        .collect()
}

fn acceptable(error: &thrust_parser::Error) -> bool {
    error.span().is_some()
        || matches!(
            error.kind(),
            ErrorKind::NoMotors | ErrorKind::TooLarge { .. }
        )
}

fn watchdog() -> Arc<AtomicU64> {
    let started = Instant::now();
    let progress = Arc::new(AtomicU64::new(0));
    let seen = Arc::clone(&progress);
    std::thread::spawn(move || {
        loop {
            std::thread::sleep(Duration::from_secs(1));
            let last = seen.load(Ordering::Relaxed);
            if started.elapsed().as_secs().saturating_sub(last) > 10 {
                eprintln!("an input has run for more than 10 s: a hang");
                std::process::abort();
            }
        }
    });
    progress
}

fn run(name: &str, seeds: &[Vec<u8>], seed: u64, read: impl Fn(&[u8]) -> Result<(), String>) {
    let started = Instant::now();
    let progress = watchdog();
    let mut rng = Rng(seed);
    let (mut ok, mut errors) = (0, 0);
    for index in 0..INPUTS_PER_READER {
        let pick = rng.below(seeds.len());
        let input = mutate(&mut rng, &seeds[pick]);
        progress.store(started.elapsed().as_secs(), Ordering::Relaxed);
        match read(&input) {
            Ok(()) => ok += 1,
            Err(message) if message.is_empty() => errors += 1,
            Err(message) => panic!("{name} input {index}: error without a position: {message}"),
        }
    }
    assert_eq!(ok + errors, INPUTS_PER_READER);
    assert!(
        ok > 0 && errors > 0,
        "{name}: {ok} read, {errors} refused: the mutations test nothing"
    );
}

fn motor_file(format: SourceFormat) -> impl Fn(&[u8]) -> Result<(), String> {
    move |input| match read_motor_entries(input, format) {
        Ok(entries) => match entries
            .iter()
            .filter_map(|e| e.as_ref().err())
            .find(|e| !acceptable(e))
        {
            Some(error) => Err(error.to_string()),
            None => Ok(()),
        },
        Err(error) if acceptable(&error) => Err(String::new()),
        Err(error) => Err(error.to_string()),
    }
}

#[test]
fn mutated_eng_files() {
    run(
        "eng",
        &corpus("eng"),
        0x5EED_0001,
        motor_file(SourceFormat::Eng),
    );
}

#[test]
fn mutated_rse_files() {
    run(
        "rse",
        &corpus("rse"),
        0x5EED_0002,
        motor_file(SourceFormat::Rse),
    );
}

#[test]
fn mutated_csv_curves() {
    let metadata = CurveMetadata {
        designation: "F10".into(),
        manufacturer: "Test".into(),
        diameter_mm: 29.0,
        length_mm: 100.0,
        propellant_mass_kg: 0.03,
        total_mass_kg: 0.08,
        delays: "4".into(),
        clamp_negative: false,
    };
    // The data lines of the .eng corpus are whitespace-separated curves; commas make CSV.
    let seeds: Vec<Vec<u8>> = corpus("eng")
        .iter()
        .enumerate()
        .map(|(i, file)| {
            let text = String::from_utf8_lossy(file);
            let data: Vec<&str> = text
                .lines()
                .filter(|l| l.split_whitespace().count() == 2)
                .collect();
            let joined = data.join("\n");
            if i % 2 == 0 {
                joined.replace([' ', '\t'], ",").into_bytes()
            } else {
                joined.into_bytes()
            }
        })
        .collect();
    run("csv", &seeds, 0x5EED_0003, |input| {
        let (text, _) = decode_text(input);
        match read_csv_curve(&text, &metadata) {
            Ok(_) => Ok(()),
            Err(error) if acceptable(&error) => Err(String::new()),
            Err(error) => Err(error.to_string()),
        }
    });
}
