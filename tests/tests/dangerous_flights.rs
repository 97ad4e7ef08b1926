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
