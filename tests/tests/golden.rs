//! Golden outputs: what the binary printed for every example, the guide, a seeded Monte
//! Carlo, curves, comparisons and motor summaries, kept under `tests/golden/`. Each run is
//! compared with its file, numbers to 1e-9 (|a − b| ≤ 1e-9·max(1, |b|)); the integrator's
//! step counts (`stats`) are bookkeeping, not results, and are left out.
//!
//! `THRUST_BLESS=1 cargo test -p thrust-tests golden` writes the files anew: a change that
//! moves a result must say which values changed and why in its commit.

use crate::util::{binary, repo};
use serde_json::Value;
use std::path::Path;
use std::process::Command;

const TOLERANCE: f64 = 1e-9;

/// Every golden run: the file it is kept in and the arguments (from the repository root;
/// `{csv}` stands for a file the run writes, whose text is what is compared).
fn runs() -> Vec<(String, Vec<String>)> {
    let mut runs = Vec::new();
    let mut rockets = vec![
        "examples/alpha_a8.toml",
        "examples/alpha_a8_dispersion.toml",
        "examples/alpha_c6.toml",
        "examples/l850_dual_deploy.toml",
        "examples/launcher-3dof.toml",
        "examples/mercury-redstone.toml",
        "examples/suborbital-crew.toml",
        "examples/two_stage_c6.toml",
        "examples/flights/bella-lui-2020/bella-lui.toml",
        "examples/flights/cavour-2023/cavour.toml",
        "examples/flights/ndrt-2020/ndrt.toml",
        "examples/flights/valetudo-2019/valetudo.toml",
        "examples/hybrid/hybrid_i130.toml",
    ];
    rockets.sort();
    for rocket in rockets {
        let stem = Path::new(rocket)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        runs.push((
            format!("sim-{stem}.json"),
            args(&["sim", rocket, "--format", "json"]),
        ));
        // Launch vehicles fly for minutes: a coarser row interval keeps their files small.
        let step = if rocket.contains("-3dof")
            || rocket.contains("-crew")
            || rocket.contains("redstone")
        {
            "2"
        } else {
            "0.05"
        };
        runs.push((
            format!("sim-{stem}.csv"),
            args(&["sim", rocket, "--csv", "{csv}", "--csv-step", step]),
        ));
        for integrator in ["euler", "rk4"] {
            if stem == "alpha_c6" {
                runs.push((
                    format!("sim-{stem}-{integrator}.json"),
                    args(&[
                        "sim",
                        rocket,
                        "--integrator",
                        integrator,
                        "--dt",
                        "0.001",
                        "--format",
                        "json",
                    ]),
                ));
            }
        }
    }
    for (name, rocket, log) in [
        (
            "ndrt",
            "examples/flights/ndrt-2020/ndrt.toml",
            "examples/flights/ndrt-2020/ndrt_2020_flight_data.csv",
        ),
        (
            "bella-lui",
            "examples/flights/bella-lui-2020/bella-lui.toml",
            "examples/flights/bella-lui-2020/bella_lui_flight_data_filtered.csv",
        ),
        (
            "cavour",
            "examples/flights/cavour-2023/cavour.toml",
            "examples/flights/cavour-2023/altimeter_cavour.csv",
        ),
    ] {
        runs.push((
            format!("sim-compare-{name}.json"),
            args(&["sim", rocket, "--compare", log, "--format", "json"]),
        ));
    }
    runs.push((
        "sim-alpha_c6-f15.json".into(),
        args(&[
            "sim",
            "examples/alpha_c6.toml",
            "--motor",
            "F15-4",
            "--format",
            "json",
        ]),
    ));
    for rocket in ["examples/alpha_a8.toml", "examples/l850_dual_deploy.toml"] {
        let stem = Path::new(rocket)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        runs.push((
            format!("guide-{stem}.json"),
            args(&["guide", rocket, "--format", "json"]),
        ));
        runs.push((
            format!("guide-{stem}.csv"),
            args(&["guide", rocket, "--format", "csv"]),
        ));
    }
    runs.push((
        "mc-alpha_a8_dispersion.json".into(),
        args(&[
            "mc",
            "examples/alpha_a8_dispersion.toml",
            "--samples",
            "300",
            "--seed",
            "7",
            "--format",
            "json",
        ]),
    ));
    runs.push((
        "mc-two_stage_c6.json".into(),
        args(&[
            "mc",
            "examples/two_stage_c6.toml",
            "--samples",
            "200",
            "--seed",
            "3",
            "--format",
            "json",
        ]),
    ));
    for model in ["linear", "spline", "quartic"] {
        runs.push((
            format!("curve-c6-{model}.csv"),
            args(&["curve", "C6-5", "--model", model, "--step", "0.01"]),
        ));
        runs.push((
            format!("curve-k1200-{model}.json"),
            args(&[
                "curve", "K1200", "--model", model, "--step", "0.05", "--format", "json",
            ]),
        ));
    }
    runs.push((
        "compare-a8-b6-c6.json".into(),
        args(&["compare", "A8-3", "B6-4", "C6-5", "--format", "json"]),
    ));
    runs.push((
        "compare-a8-b6-c6.csv".into(),
        args(&["compare", "A8-3", "B6-4", "C6-5", "--format", "csv"]),
    ));
    runs.push((
        "info-bundled.json".into(),
        args(&[
            "info",
            "motors/Estes_C6_1.eng",
            "motors/Estes_B6.rse",
            "motors/Cesaroni_K1200.rse",
            "motors/AeroTech_L850.eng",
            "--format",
            "json",
        ]),
    ));
    // Text as a person reads it (tables, summaries): compared line by line.
    for (name, list) in [
        (
            "compare-a8-b6-c6.txt",
            vec!["compare", "A8-3", "B6-4", "C6-5"],
        ),
        (
            "compare-a8-b6-c6.md",
            vec!["compare", "A8-3", "B6-4", "C6-5", "--format", "markdown"],
        ),
        (
            "guide-alpha_a8.txt",
            vec!["guide", "examples/alpha_a8.toml"],
        ),
        ("sim-alpha_c6.txt", vec!["sim", "examples/alpha_c6.toml"]),
        (
            "sim-two_stage_c6.txt",
            vec!["sim", "examples/two_stage_c6.toml"],
        ),
        (
            "sim-suborbital-crew.txt",
            vec!["sim", "examples/suborbital-crew.toml"],
        ),
        ("info-c6.txt", vec!["info", "C6-5"]),
        ("motors-18mm.txt", vec!["motors", "--diameter", "18"]),
        (
            "mc-alpha_a8_dispersion.txt",
            vec![
                "mc",
                "examples/alpha_a8_dispersion.toml",
                "--samples",
                "300",
                "--seed",
                "7",
            ],
        ),
    ] {
        runs.push((name.into(), args(&list)));
    }
    runs.push((
        "motors-all.csv".into(),
        args(&["motors", "--format", "csv"]),
    ));
    runs
}

fn args(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// What a run printed (or wrote to `{csv}`).
fn output_of(arguments: &[String]) -> String {
    let work = tempfile::tempdir().unwrap();
    let csv = work.path().join("out.csv");
    let arguments: Vec<String> = arguments
        .iter()
        .map(|a| a.replace("{csv}", &csv.display().to_string()))
        .collect();
    let output = Command::new(binary())
        .args(&arguments)
        .current_dir(repo(""))
        .env("THRUST_LIBRARY", work.path().join("library"))
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{arguments:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    if arguments.iter().any(|a| a == &csv.display().to_string()) {
        std::fs::read_to_string(&csv).unwrap()
    } else {
        String::from_utf8_lossy(&output.stdout).into_owned()
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= TOLERANCE * b.abs().max(1.0) || (a.is_nan() && b.is_nan())
}

/// Every difference between two JSON values, by path.
fn json_differences(path: &str, got: &Value, want: &Value, out: &mut Vec<String>) {
    match (got, want) {
        (Value::Number(a), Value::Number(b)) => {
            let (a, b) = (
                a.as_f64().unwrap_or(f64::NAN),
                b.as_f64().unwrap_or(f64::NAN),
            );
            if !close(a, b) {
                out.push(format!("{path}: {a} (was {b})"));
            }
        }
        (Value::Object(a), Value::Object(b)) => {
            for key in a.keys().chain(b.keys().filter(|k| !a.contains_key(*k))) {
                if key == "stats" {
                    continue;
                }
                match (a.get(key), b.get(key)) {
                    (Some(x), Some(y)) => json_differences(&format!("{path}.{key}"), x, y, out),
                    (Some(_), None) => out.push(format!("{path}.{key}: new")),
                    (None, _) => out.push(format!("{path}.{key}: missing")),
                }
            }
        }
        (Value::Array(a), Value::Array(b)) => {
            if a.len() != b.len() {
                out.push(format!("{path}: {} items (was {})", a.len(), b.len()));
            }
            for (i, (x, y)) in a.iter().zip(b).enumerate() {
                json_differences(&format!("{path}[{i}]"), x, y, out);
            }
        }
        _ if got != want => out.push(format!("{path}: {got} (was {want})")),
        _ => {}
    }
}

/// Every difference between two texts (CSV or tables): field by field, numbers to 1e-9.
fn text_differences(got: &str, want: &str, out: &mut Vec<String>) {
    let (got_lines, want_lines): (Vec<&str>, Vec<&str>) =
        (got.lines().collect(), want.lines().collect());
    if got_lines.len() != want_lines.len() {
        out.push(format!(
            "{} lines (was {})",
            got_lines.len(),
            want_lines.len()
        ));
    }
    for (n, (a, b)) in got_lines.iter().zip(&want_lines).enumerate() {
        let (fields_a, fields_b): (Vec<&str>, Vec<&str>) =
            (a.split(',').collect(), b.split(',').collect());
        let same = fields_a.len() == fields_b.len()
            && fields_a.iter().zip(&fields_b).all(|(x, y)| {
                x == y
                    || matches!((x.trim().parse::<f64>(), y.trim().parse::<f64>()), (Ok(p), Ok(q)) if close(p, q))
            });
        if !same {
            out.push(format!("line {}: {a} (was {b})", n + 1));
        }
    }
}

#[test]
fn golden_outputs_are_unchanged() {
    let dir = Path::new(&repo("tests/golden")).to_path_buf();
    let bless = std::env::var_os("THRUST_BLESS").is_some();
    let mut report = Vec::new();
    for (name, arguments) in runs() {
        let got = output_of(&arguments);
        let path = dir.join(&name);
        if bless {
            std::fs::create_dir_all(&dir).unwrap();
            std::fs::write(&path, &got).unwrap();
            continue;
        }
        let want = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: {e} (THRUST_BLESS=1 writes it)", path.display()));
        let mut differences = Vec::new();
        if name.ends_with(".json") {
            let (a, b): (Value, Value) = (
                serde_json::from_str(&got).unwrap(),
                serde_json::from_str(&want).unwrap(),
            );
            json_differences("", &a, &b, &mut differences);
        } else {
            text_differences(&got, &want, &mut differences);
        }
        if !differences.is_empty() {
            differences.truncate(20);
            report.push(format!(
                "{name} ({arguments:?}):\n  {}",
                differences.join("\n  ")
            ));
        }
    }
    assert!(
        report.is_empty(),
        "golden outputs changed:\n{}",
        report.join("\n")
    );
}

#[test]
fn the_comparison_sees_a_change_beyond_the_tolerance() {
    let mut out = Vec::new();
    let a: Value = serde_json::json!({"apogee_m": 100.0 + 2e-7, "stats": {"accepted": 3}});
    let b: Value = serde_json::json!({"apogee_m": 100.0, "stats": {"accepted": 4}});
    json_differences("", &a, &b, &mut out);
    assert_eq!(out.len(), 1, "{out:?}");
    out.clear();
    let c: Value = serde_json::json!({"apogee_m": 100.0 + 5e-8});
    json_differences("", &c, &b, &mut out);
    assert!(out.is_empty(), "{out:?}");
    text_differences("t,x\n1,2.0000000001\n", "t,x\n1,2\n", &mut out);
    assert!(out.is_empty(), "{out:?}");
    text_differences("t,x\n1,2.001\n", "t,x\n1,2\n", &mut out);
    assert_eq!(out.len(), 1);
}
