//! The catalogue of bad inputs in `tests/bad-inputs/`: for each file, `thrust lint` prints
//! exactly the line in `expected.txt` (position, message, hint), and exits 1 on an error.

use std::collections::BTreeMap;
use std::path::Path;
use std::process::Command;

const CSV_FLAGS: [&str; 12] = [
    "--designation",
    "F10",
    "--manufacturer",
    "Test",
    "--diameter-mm",
    "29",
    "--length-mm",
    "100",
    "--propellant-mass-kg",
    "0.03",
    "--total-mass-kg",
    "0.08",
];

#[test]
fn every_bad_input_gets_its_exact_message() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("bad-inputs");
    let expected_text = std::fs::read_to_string(folder.join("expected.txt")).unwrap();
    let expected: BTreeMap<String, String> = expected_text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.is_empty())
        .map(|l| (l.split(':').next().unwrap().to_string(), l.to_string()))
        .collect();
    let files = crate::util::files_in(&folder);
    let inputs: Vec<&String> = files.iter().filter(|f| *f != "expected.txt").collect();
    assert!(inputs.len() >= 40, "{} bad inputs", inputs.len());
    assert_eq!(
        inputs.len(),
        expected.len(),
        "every input has one expected line"
    );
    for file in inputs {
        let line = expected
            .get(file)
            .unwrap_or_else(|| panic!("{file}: no expected line"));
        let output = Command::new(crate::util::binary())
            .arg("lint")
            .arg(file)
            .args(CSV_FLAGS)
            .current_dir(&folder)
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&output.stdout);
        assert!(
            stdout.lines().any(|l| l == line),
            "{file}: expected\n{line}\ngot\n{stdout}"
        );
        let is_error = line.contains(": error: ");
        assert_eq!(
            output.status.code(),
            Some(if is_error { 1 } else { 0 }),
            "{file}"
        );
        if is_error {
            assert!(line.contains("(hint: "), "{file}: an error names a fix");
        }
        let position = line.split(':').nth(1).and_then(|n| n.parse::<u32>().ok());
        assert!(position.is_some(), "{file}: the message names a line");
    }
}
