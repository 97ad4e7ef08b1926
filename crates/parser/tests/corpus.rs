//! Every real motor file of the committed sample and (when it is there) of the full corpus: it parses (warnings allowed) or fails with a
//! positioned error listed in `corpus_failures.txt`; every motor that parses round-trips
//! through both writers; CRLF and LF copies of one curve give the same motors.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};
use thrust_parser::{Motor, SourceFormat, read_motor_entries, round_trip_difference};
use thrust_testdata::{full_corpus, motor_files, sample_dir};

fn expected_failures() -> BTreeMap<String, String> {
    let text = include_str!("corpus_failures.txt");
    text.lines()
        .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
        .map(|l| {
            let (file, reason) = l.split_once('\t').unwrap_or((l, ""));
            (file.to_string(), reason.to_string())
        })
        .collect()
}

#[test]
fn every_sample_file_parses_or_fails_as_expected_and_round_trips() {
    let files = motor_files(&sample_dir());
    assert_eq!(files.len(), 300, "the committed sample");
    parses_or_fails_as_expected(&files);
}

#[test]
fn every_corpus_file_parses_or_fails_as_expected_and_round_trips() {
    let Some(root) = full_corpus("every_corpus_file_parses") else {
        return;
    };
    let files = motor_files(&root);
    assert!(files.len() > 3000, "corpus holds {} files", files.len());
    let failures = parses_or_fails_as_expected(&files);
    assert!(
        failures * 100 < files.len(),
        "{failures} of {} files fail",
        files.len()
    );
}

/// Checks `files` against `corpus_failures.txt` (the entries for files among them) and the
/// round trip; the number of files that fail.
fn parses_or_fails_as_expected(files: &[(String, PathBuf)]) -> usize {
    let mut failures = BTreeMap::new();
    let mut motors_read = 0;
    let mut round_trip_problems = Vec::new();
    for (name, path) in files {
        let bytes = std::fs::read(path).unwrap();
        let format = SourceFormat::from_path(name).unwrap();
        match read_motor_entries(&bytes, format) {
            Ok(entries) => {
                let mut motors: Vec<Motor> = Vec::new();
                for entry in entries {
                    match entry {
                        Ok(parsed) => motors.push(parsed.value),
                        Err(error) => {
                            assert!(error.span().is_some(), "{name}: no position: {error}");
                            failures
                                .entry(name.clone())
                                .or_insert_with(|| error.to_string());
                        }
                    }
                }
                motors_read += motors.len();
                if motors.is_empty() {
                    continue;
                }
                if let Some(why) = round_trip_difference(&motors, 1e-6) {
                    round_trip_problems.push(format!("{name} {why}"));
                }
            }
            Err(error) => {
                assert!(
                    error.span().is_some(),
                    "{name}: error without a position: {error}"
                );
                failures.insert(name.clone(), error.to_string());
            }
        }
    }
    assert!(
        round_trip_problems.is_empty(),
        "{}",
        round_trip_problems.join("\n")
    );
    let mut expected = expected_failures();
    expected.retain(|file, _| files.iter().any(|(name, _)| name == file));
    let got: BTreeSet<_> = failures.keys().collect();
    let want: BTreeSet<_> = expected.keys().collect();
    let listing: Vec<String> = failures.iter().map(|(f, e)| format!("{f}\t{e}")).collect();
    assert_eq!(got, want, "failures now:\n{}", listing.join("\n"));
    for (file, message) in &failures {
        let reason = &expected[file];
        assert!(
            message.starts_with(reason.as_str()),
            "{file}: {message} (expected {reason})"
        );
    }
    assert!(motors_read > files.len() + 800, "{motors_read} motors read");
    failures.len()
}

/// The 889-motor RASAero file: one entry has grams in a kilogram field; the other 888 read.
#[test]
fn one_bad_entry_does_not_hide_the_other_motors() {
    let bytes = thrust_testdata::sample_file("eng/RASAero_Motors.eng");
    let entries = read_motor_entries(&bytes, SourceFormat::Eng).unwrap();
    assert_eq!(entries.len(), 889);
    let bad: Vec<_> = entries.iter().filter_map(|e| e.as_ref().err()).collect();
    assert_eq!(bad.len(), 1, "{bad:?}");
    assert_eq!(bad[0].span(), Some(thrust_parser::Span::new(9585, 24)));
}

/// Files with the same `norm_group` in MANIFEST.csv differ only in line endings and trailing
/// whitespace: they must give the same motors.
#[test]
fn crlf_and_lf_copies_give_the_same_motors() {
    assert!(
        twins_read_alike(&sample_dir()) > 0,
        "the sample holds twins"
    );
    if let Some(root) = full_corpus("crlf_and_lf_copies") {
        let compared = twins_read_alike(&root);
        assert!(compared > 1000, "{compared} twins compared");
    }
}

/// Reads every pair of files in one `norm_group` of `root`'s manifest alike; how many.
fn twins_read_alike(root: &Path) -> usize {
    let manifest = std::fs::read_to_string(root.join("MANIFEST.csv")).unwrap();
    let mut groups: BTreeMap<String, Vec<String>> = BTreeMap::new();
    let mut lines = manifest.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let file_column = header.iter().position(|c| *c == "file").unwrap();
    let group_column = header.iter().position(|c| *c == "norm_group").unwrap();
    for line in lines {
        let columns: Vec<&str> = line.split(',').collect();
        groups
            .entry(columns[group_column].to_string())
            .or_default()
            .push(columns[file_column].to_string());
    }
    let mut compared = 0;
    for files in groups.values().filter(|f| f.len() > 1) {
        let read = |file: &String| {
            let bytes = std::fs::read(root.join(file)).unwrap();
            read_motor_entries(&bytes, SourceFormat::from_path(file).unwrap()).map(|entries| {
                entries
                    .into_iter()
                    .map(|e| e.map(|p| p.value))
                    .collect::<Vec<_>>()
            })
        };
        let first = read(&files[0]);
        for other in &files[1..] {
            assert_eq!(read(other), first, "{} vs {other}", files[0]);
            compared += 1;
        }
    }
    compared
}
