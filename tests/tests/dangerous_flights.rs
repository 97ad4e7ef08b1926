//! The catalogue of dangerous (and sound) flights under `tests/dangerous-flights/`: each rocket
//! file with the findings `thrust sim` must give, as `code:severity`. Each file's comment says
//! what it is built to show; the figures behind the expectations are worked by hand in
//! `tests/dangerous-flights/README.md` (thrust-to-weight, rail-exit and descent speeds, the
//! delay against the optimum).

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

#[test]
fn every_catalogued_flight_gives_its_findings() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("dangerous-flights");
    let expected_text = std::fs::read_to_string(folder.join("expected.txt")).unwrap();
    let expected: BTreeMap<String, Vec<String>> = expected_text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .map(|l| {
            let (file, codes) = l.split_once(':').unwrap();
            let mut codes: Vec<String> = codes.split_whitespace().map(str::to_string).collect();
            codes.sort();
            (file.to_string(), codes)
        })
        .collect();
    let files: Vec<String> = crate::util::files_in(&folder)
        .into_iter()
        .filter(|f| f.ends_with(".toml"))
        .collect();
    assert_eq!(
        files,
        expected.keys().cloned().collect::<Vec<_>>(),
        "every file listed"
    );
    for (file, want) in &expected {
        let output = Command::new(crate::util::binary())
            .args(["sim", file, "--format", "json"])
            .current_dir(&folder)
            .output()
            .unwrap();
        if want == &["error".to_string()] {
            // A flight that cannot be flown: exit 1, the error positioned in the file, a hint.
            let stderr = String::from_utf8_lossy(&output.stderr);
            assert_eq!(output.status.code(), Some(1), "{file}: {stderr}");
            let position = stderr
                .strip_prefix(&format!("{file}:"))
                .and_then(|rest| rest.split(':').next())
                .and_then(|line| line.parse::<u32>().ok());
            assert!(
                position.is_some() && stderr.contains("(hint: "),
                "{file}: {stderr}"
            );
            continue;
        }
        assert!(
            output.status.success(),
            "{file}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        let mut got: Vec<String> = report["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| {
                format!(
                    "{}:{}",
                    w["code"].as_str().unwrap(),
                    w["severity"].as_str().unwrap()
                )
            })
            .collect();
        got.sort();
        assert_eq!(&got, want, "{file}");
        // --deny-warnings fails exactly when there is a warning or a danger.
        let denied = Command::new(crate::util::binary())
            .args(["sim", file, "--deny-warnings"])
            .current_dir(&folder)
            .output()
            .unwrap();
        let actionable = want.iter().any(|c| !c.ends_with(":note"));
        assert_eq!(denied.status.code(), Some(i32::from(actionable)), "{file}");
    }
}

/// The codes of DESIGN §10 that exist today, each of which some catalogued rocket file must
/// give. Left out: `unsupported_component` comes with OpenRocket designs, the `log_*` codes
/// with a flight log (`--compare`, tested in `flights.rs`).
const CATALOGUED_CODES: &[&str] = &[
    "no_recovery",
    "deploy_above_apogee",
    "early_ejection",
    "late_ejection",
    "fast_deployment",
    "fast_landing",
    "low_rail_exit_speed",
    "low_thrust_to_weight",
    "implausible_input",
    "motor_does_not_fit",
    "unstable",
    "marginal_stability",
    "overstable",
    "beyond_drag_table",
    "curve_starts_late",
    "curve_modified",
    "propellant_mass_mismatch",
    "unit_converted",
    "sounding_extended",
    "times_sorted",
    "duplicate_point",
    "thrust_step",
    "no_final_zero",
    "unknown_delay_token",
    "designation_mismatch",
    "comment_in_data",
    "extra_header_fields",
    "latin1_text",
];

#[test]
fn every_existing_code_is_catalogued() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("dangerous-flights");
    let expected_text = std::fs::read_to_string(folder.join("expected.txt")).unwrap();
    let given: std::collections::BTreeSet<&str> = expected_text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .filter_map(|l| l.split_once(':'))
        .flat_map(|(_, codes)| codes.split_whitespace())
        .filter_map(|c| c.split_once(':').map(|(code, _)| code))
        .collect();
    let missing: Vec<&&str> = CATALOGUED_CODES
        .iter()
        .filter(|c| !given.contains(**c))
        .collect();
    assert!(missing.is_empty(), "no catalogued file gives {missing:?}");
}

#[test]
fn a_csv_curve_in_lbf_and_ms_gives_unit_notes_only() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("dangerous-flights");
    let output = Command::new(crate::util::binary())
        .args([
            "lint",
            "motors/lbf_c6.csv",
            "--format",
            "json",
            "--deny-warnings",
            "--designation",
            "C6",
            "--manufacturer",
            "Estes",
            "--diameter-mm",
            "18",
            "--length-mm",
            "70",
            "--propellant-mass-kg",
            "0.0108",
            "--total-mass-kg",
            "0.0231",
        ])
        .current_dir(&folder)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(0));
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    let mut got: Vec<String> = report[0]["problems"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            format!(
                "{}:{}",
                p["code"].as_str().unwrap(),
                p["severity"].as_str().unwrap()
            )
        })
        .collect();
    got.sort();
    assert_eq!(
        got,
        [
            "curve_starts_late:note",
            "unit_converted:note",
            "unit_converted:note"
        ]
    );
}
