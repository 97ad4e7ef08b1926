//! End-to-end tests of the `thrust` binary: exit codes, JSON fields, positions in messages,
//! no overwrite, atomic writes.

use crate::util::{Sandbox, binary, corpus, files_in, number, repo};
use std::path::Path;
use std::process::Command;

const TWO_MOTORS: &str = "; first\nT1 18 70 3-5 0.01 0.03 Test\n0.1 10\n1.0 0\n;\n\
                          T2 24 95 P 0.02 0.05 Test\n0 20\n0.5 20\n0.5 0\n";

#[test]
fn info_json_has_every_contract_field_with_independent_values() {
    let sandbox = Sandbox::new();
    let json = sandbox.json(&["info", "A8-3", "--format", "json"]);
    let a8 = &json[0];
    for field in [
        "designation",
        "common_name",
        "manufacturer",
        "diameter_mm",
        "length_mm",
        "delays_s",
        "plugged",
        "propellant_mass_kg",
        "total_mass_kg",
        "total_impulse_ns",
        "average_thrust_n",
        "peak_thrust_n",
        "burn_time_s",
        "impulse_class",
        "class_percent",
        "isp_s",
        "points",
        "warnings",
    ] {
        assert!(a8.get(field).is_some(), "{field} missing");
    }
    assert_eq!(a8["designation"], "A8");
    assert_eq!(a8["delays_s"], serde_json::json!([3.0, 5.0]));
    assert_eq!(a8["selected_delay_s"], 3.0);
    assert_eq!(a8["plugged"], false);
    assert_eq!(a8["impulse_class"], "A");
    assert!((number(a8, "total_impulse_ns") - 2.3202).abs() < 1e-4);
    assert!((number(a8, "burn_time_s") - 0.663).abs() < 5e-4);
    // (2.3202 − 1.25) / 1.25 of the way through A.
    assert!((number(a8, "class_percent") - 100.0 * (2.3202 - 1.25) / 1.25).abs() < 0.01);
    assert!(
        (number(a8, "isp_s") - number(a8, "total_impulse_ns") / (0.0033 * 9.80665)).abs() < 1e-9
    );
    assert_eq!(a8["points"][0], serde_json::json!([0.0, 0.0]));
    // The late start is a note, with its code and position.
    assert_eq!(a8["warnings"][0]["code"], "curve_starts_late");
    assert_eq!(a8["warnings"][0]["severity"], "note");
    assert_eq!(
        (&a8["warnings"][0]["line"], &a8["warnings"][0]["column"]),
        (&serde_json::json!(10), &serde_json::json!(1))
    );
}

#[test]
fn info_reads_every_motor_of_a_file_and_a_plugged_delay() {
    let sandbox = Sandbox::new();
    let file = sandbox.write("two.eng", TWO_MOTORS);
    let json = sandbox.json(&["info", file.to_str().unwrap(), "--format", "json"]);
    assert_eq!(json.as_array().unwrap().len(), 2);
    assert_eq!(json[1]["plugged"], true);
    assert_eq!(json[1]["delays_s"], serde_json::json!([]));
    // T2: 20 N for 0.5 s, a step down to 0 at 0.5 s: 10 N·s.
    assert!((number(&json[1], "total_impulse_ns") - 10.0).abs() < 1e-12);
    // T1: (0,0) inserted, triangle 0 → 10 N at 0.1 s → 0 at 1 s: 5 N·s.
    assert!((number(&json[0], "total_impulse_ns") - 5.0).abs() < 1e-12);
}

#[test]
fn names_resolve_by_the_lookup_rules() {
    let sandbox = Sandbox::new();
    for (name, designation, delay) in [
        ("C6-5", "C6", Some(5.0)),
        ("estes c6", "C6", None),
        ("B6-2", "B6", Some(2.0)),
        ("B6-4", "B6", Some(4.0)),
        ("A10", "A10T", None),
    ] {
        let json = sandbox.json(&["info", name, "--format", "json"]);
        assert_eq!(json[0]["designation"], designation, "{name}");
        assert_eq!(json[0]["selected_delay_s"].as_f64(), delay, "{name}");
    }
    let run = sandbox.run(&["info", "C6-9"]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr.contains("no delay \"9\"") && run.stderr.contains("0, 3, 5, 7"),
        "{}",
        run.stderr
    );
    // An A8 in the user library wins over the bundled one of that name.
    std::fs::create_dir_all(sandbox.library()).unwrap();
    std::fs::copy(
        corpus("eng/Quest_A8.eng"),
        sandbox.library().join("Quest_A8.eng"),
    )
    .unwrap();
    let json = sandbox.json(&["info", "A8", "--format", "json"]);
    assert_eq!(json[0]["manufacturer"], "QU");
    let json = sandbox.json(&["info", "Quest A8", "--format", "json"]);
    assert_eq!(json[0]["manufacturer"], "QU");
    // Two user A8s: an error that lists both with their files and how to pick one.
    std::fs::copy(
        corpus("rse/Estes_A8.rse"),
        sandbox.library().join("Estes_A8.rse"),
    )
    .unwrap();
    let run = sandbox.run(&["info", "A8"]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr.contains("Estes A8 (")
            && run.stderr.contains("QU A8 (")
            && run.stderr.contains("--motor FILE")
            && run.stderr.contains("(user:Estes_A8.rse)")
            && run.stderr.contains("source = \"user:FILE\""),
        "{}",
        run.stderr
    );
    // Each is reachable by its source as the error and `motors` list it, from the command line
    // and from a rocket file.
    let json = sandbox.json(&["info", "user:Quest_A8.eng", "--format", "json"]);
    assert_eq!(
        (&json[0]["manufacturer"], &json[0]["source"]),
        (
            &serde_json::json!("QU"),
            &serde_json::json!("user:Quest_A8.eng")
        )
    );
    let listed = sandbox.run(&["motors", "--format", "csv"]);
    assert!(
        listed.stdout.contains("user:Estes_A8.rse") && listed.stdout.contains("user:Quest_A8.eng"),
        "{}",
        listed.stdout
    );
    let rocket = sandbox.write(
        "alpha.toml",
        "[rocket]\ndry_mass_kg = 0.034\ndiameter_m = 0.0248\ncd = 0.75\n\n[motor]\nsource = \"user:Estes_A8.rse\"\ndelay_s = 3\n",
    );
    let flight = sandbox.json(&["sim", rocket.to_str().unwrap(), "--format", "json"]);
    assert_eq!(flight["inputs"]["motor"]["source"], "user:Estes_A8.rse");
    for (argument, says) in [
        ("user:../Quest_A8.eng", "its path inside the library"),
        (
            "user:Nothing.eng",
            "no file \"Nothing.eng\" in the user library",
        ),
    ] {
        let run = sandbox.run(&["info", argument]);
        assert_eq!(run.code, Some(1));
        assert!(run.stderr.contains(says), "{argument}: {}", run.stderr);
    }
    // The bundled one is still reachable by its source, as info prints it.
    let json = sandbox.json(&["info", "bundled:Estes_A8.eng", "--format", "json"]);
    assert_eq!(
        (&json[0]["manufacturer"], &json[0]["source"]),
        (
            &serde_json::json!("Estes"),
            &serde_json::json!("bundled:Estes_A8.eng")
        )
    );
    // The README's own commands keep working: C6-5 is still the bundled one.
    let json = sandbox.json(&["info", "C6-5", "--format", "json"]);
    assert_eq!(json[0]["source"], "bundled:Estes_C6_1.eng");
}

#[test]
fn bad_input_exits_1_with_file_line_column() {
    let sandbox = Sandbox::new();
    let bad = sandbox.write("bad.eng", "A8 18 70 3 0.0033 0.01635 Estes\n0.1 five\n");
    let run = sandbox.run(&["info", bad.to_str().unwrap()]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr
            .contains("bad.eng:2:5: expected a number for thrust, found \"five\""),
        "{}",
        run.stderr
    );
    let run = sandbox.run(&["info", "missing.eng"]);
    assert_eq!(
        (run.code, run.stderr.trim()),
        (Some(1), "missing.eng: no such file")
    );
    assert_eq!(
        sandbox.run(&["info", "--format", "yaml", "C6"]).code,
        Some(2)
    );
}

#[test]
fn lint_reports_positions_and_exit_codes() {
    let sandbox = Sandbox::new();
    let run = sandbox.run(&["lint", &corpus("eng/AeroTech_G101.eng")]);
    assert_eq!(run.code, Some(0), "{}", run.stdout);
    assert!(
        run.stdout
            .contains("AeroTech_G101.eng:5:4: warning: two thrusts at time 0.02"),
        "{}",
        run.stdout
    );
    let run = sandbox.run(&["lint", "--deny-warnings", &corpus("eng/AeroTech_G101.eng")]);
    assert_eq!(run.code, Some(1));
    let run = sandbox.run(&[
        "lint",
        &corpus("eng/or_KBA_I280.eng"),
        &corpus("eng/Estes_A8.eng"),
    ]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stdout
            .contains("or_KBA_I280.eng:3:17: error: propellant mass 100.182 kg"),
        "{}",
        run.stdout
    );
    assert!(run.stdout.contains("looks like grams"));
    let json = sandbox.json(&["lint", "--format", "json", &corpus("eng/Estes_A8.eng")]);
    assert_eq!(json[0]["problems"][0]["line"], 10);
    assert_eq!(json[0]["problems"][0]["severity"], "note");
    assert_eq!(json[0]["problems"][0]["code"], "curve_starts_late");
    // Notes never fail --deny-warnings; a warning (G101's thrust step) does, above.
    let run = sandbox.run(&["lint", "--deny-warnings", &corpus("eng/Estes_A8.eng")]);
    assert_eq!(run.code, Some(0), "{}", run.stdout);
    assert!(
        run.stdout
            .contains("Estes_A8.eng:10:1: note: the curve starts at 0.041 s")
    );
}

#[test]
fn convert_round_trips_and_says_what_it_cannot_carry() {
    let sandbox = Sandbox::new();
    let out = sandbox.path("b6.eng");
    let run = sandbox.run(&[
        "convert",
        &repo("motors/Estes_B6.rse"),
        "--to",
        "eng",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(
        run.stderr
            .contains("not carried: B6: per-point propellant masses"),
        "{}",
        run.stderr
    );
    let original = &thrust_parser::read_motors(
        &std::fs::read(repo("motors/Estes_B6.rse")).unwrap(),
        thrust_parser::SourceFormat::Rse,
    )
    .unwrap()[0]
        .value;
    let again = &thrust_parser::read_eng(&std::fs::read_to_string(&out).unwrap()).unwrap()[0].value;
    assert_eq!(
        again
            .points
            .iter()
            .map(|p| (p.time_s, p.thrust_n))
            .collect::<Vec<_>>(),
        original
            .points
            .iter()
            .map(|p| (p.time_s, p.thrust_n))
            .collect::<Vec<_>>()
    );
    assert_eq!(again.delays, original.delays);
    // CSV: one row per point under a header, readable by the csv crate.
    let run = sandbox.run(&["convert", "C6", "--to", "csv"]);
    let mut reader = csv::Reader::from_reader(run.stdout.as_bytes());
    assert_eq!(reader.headers().unwrap(), vec!["time_s", "thrust_n"]);
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let c6 = sandbox.json(&["info", "C6", "--format", "json"]);
    assert_eq!(rows.len(), c6[0]["points"].as_array().unwrap().len());
    // JSON is `info`'s.
    assert_eq!(sandbox.json(&["convert", "C6", "--to", "json"]), c6);
    // Several motors do not fit one CSV.
    let two = sandbox.write("two.eng", TWO_MOTORS);
    let run = sandbox.run(&["convert", two.to_str().unwrap(), "--to", "csv"]);
    assert_eq!(run.code, Some(1));
    assert!(run.stderr.contains("--designation"));
    let run = sandbox.run(&[
        "convert",
        two.to_str().unwrap(),
        "--to",
        "csv",
        "--designation",
        "T2",
    ]);
    assert_eq!(run.code, Some(0));
}

#[test]
fn convert_never_overwrites_a_different_file_without_force() {
    let sandbox = Sandbox::new();
    let target = sandbox.write("out.eng", "precious\n");
    let run = sandbox.run(&["convert", "C6", "--to", "eng", "-o", "out.eng"]);
    assert_eq!(run.code, Some(1));
    assert!(run.stderr.contains("use --force"), "{}", run.stderr);
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "precious\n");
    assert_eq!(
        sandbox
            .run(&["convert", "C6", "--to", "eng", "-o", "out.eng", "--force"])
            .code,
        Some(0)
    );
    assert!(
        std::fs::read_to_string(&target)
            .unwrap()
            .starts_with(";Estes C6")
    );
    let run = sandbox.run(&["convert", "C6", "--to", "eng", "-o", "out.eng"]);
    assert_eq!(run.code, Some(0));
    assert!(run.stderr.contains("unchanged"));
    assert_eq!(
        files_in(sandbox.dir.path()),
        ["out.eng"],
        "no temporary file left behind"
    );
}

/// The corpus's RockSim Estes A8 with its peak thrust 9.74 N instead of 9.73 (the file as it
/// is carries the bundled Estes_A8.eng curve), written into the sandbox as `Estes_A8.rse`.
fn changed_rse_a8(sandbox: &Sandbox) -> String {
    let text = std::fs::read_to_string(corpus("rse/Estes_A8.rse")).unwrap();
    let changed = text.replacen("f=\"9.73\"", "f=\"9.74\"", 1);
    assert_ne!(text, changed);
    std::fs::create_dir_all(sandbox.path("changed")).unwrap();
    let path = sandbox.path("changed/Estes_A8.rse");
    std::fs::write(&path, changed).unwrap();
    path.display().to_string()
}

#[test]
fn import_adds_refuses_replaces_and_reports_bad_files() {
    let sandbox = Sandbox::new();
    let library = sandbox.library();
    // The RockSim A8 with its peak changed (the file as it is holds the bundled .eng curve,
    // per-point masses aside, and is refused below) and a non-bundled C6.
    let a8 = changed_rse_a8(&sandbox);
    let bad = corpus("eng/or_KBA_I280.eng");
    let run = sandbox.run(&["import", &a8, &bad, &corpus("eng/Estes_C6.eng")]);
    assert_eq!(run.code, Some(1), "one bad file");
    assert!(
        run.stdout.contains("Estes A8, class A (86%), 2.32 N·s"),
        "{}",
        run.stdout
    );
    assert!(
        run.stderr.contains("or_KBA_I280.eng:3:17:") && run.stderr.contains("1 failed"),
        "{}",
        run.stderr
    );
    assert_eq!(files_in(&library), ["Estes_A8.rse", "Estes_C6.eng"]);
    assert_eq!(
        std::fs::read(library.join("Estes_A8.rse")).unwrap(),
        std::fs::read(&a8).unwrap()
    );
    // A copy of a motor already in the library (the bundled A8) is refused, naming it.
    let run = sandbox.run(&["import", &corpus("eng/Estes_A8.eng")]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr
            .contains("already in the library as bundled:Estes_A8.eng"),
        "{}",
        run.stderr
    );
    // So is the RockSim file of that curve: the same times, thrusts and masses (its per-point
    // masses and CGs are no part of a flight).
    let run = sandbox.run(&["import", &corpus("rse/Estes_A8.rse")]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr
            .contains("already in the library as bundled:Estes_A8.eng"),
        "{}",
        run.stderr
    );
    // The same file again is fine; a different file of that name is refused, then forced.
    assert_eq!(sandbox.run(&["import", &a8]).code, Some(0));
    let other = sandbox.write(
        "Estes_A8.rse",
        &std::fs::read_to_string(&a8)
            .unwrap()
            .replace("initWt=\"16.35\"", "initWt=\"16.45\""),
    );
    let run = sandbox.run(&["import", other.to_str().unwrap()]);
    assert_eq!(run.code, Some(1));
    assert_eq!(
        std::fs::read(library.join("Estes_A8.rse")).unwrap(),
        std::fs::read(&a8).unwrap()
    );
    assert_eq!(
        sandbox
            .run(&["import", "--force", other.to_str().unwrap()])
            .code,
        Some(0)
    );
    assert_eq!(
        std::fs::read(library.join("Estes_A8.rse")).unwrap(),
        std::fs::read(&other).unwrap()
    );
    assert_eq!(
        files_in(&library),
        ["Estes_A8.rse", "Estes_C6.eng"],
        "no temporary file left behind"
    );
    // --dry-run writes nothing; --library overrides the environment.
    let elsewhere = sandbox.path("elsewhere");
    let run = sandbox.run(&[
        "import",
        "--dry-run",
        "--library",
        elsewhere.to_str().unwrap(),
        &a8,
    ]);
    assert_eq!(run.code, Some(0));
    assert!(!elsewhere.exists());
}

#[test]
fn import_of_a_csv_curve_takes_metadata_from_flags_and_stores_eng() {
    let sandbox = Sandbox::new();
    let curve = sandbox.write(
        "static_test.csv",
        "time (s),thrust (N)\n0.1,90\n1.5,80\n1.6,0\n",
    );
    let run = sandbox.run(&[
        "import",
        curve.to_str().unwrap(),
        "--designation",
        "G85",
        "--manufacturer",
        "Club",
    ]);
    assert_eq!(run.code, Some(1));
    assert!(
        // The casing is optional (it enters no flight); the masses are not.
        run.stderr
            .contains("--propellant-mass-kg and --total-mass-kg on the command line"),
        "{}",
        run.stderr
    );
    let run = sandbox.run(&[
        "import",
        curve.to_str().unwrap(),
        "--designation",
        "G85",
        "--manufacturer",
        "Club",
        "--diameter-mm",
        "29",
        "--length-mm",
        "124",
        "--propellant-mass-kg",
        "0.06",
        "--total-mass-kg",
        "0.12",
        "--delays",
        "4-7",
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert_eq!(files_in(&sandbox.library()), ["Club_G85.eng"]);
    // Trapezoids: ½·0.1·90 + ½·1.4·(90+80) + ½·0.1·80 = 4.5 + 119 + 4 = 127.5 N·s.
    let json = sandbox.json(&["info", "club g85-7", "--format", "json"]);
    assert!((number(&json[0], "total_impulse_ns") - 127.5).abs() < 1e-9);
    assert_eq!(json[0]["delays_s"], serde_json::json!([4.0, 7.0]));
    assert!((number(&json[0], "diameter_mm") - 29.0).abs() < 1e-9);
}

#[test]
fn import_into_a_folder_it_cannot_write_fails_cleanly_and_keeps_earlier_imports() {
    use std::os::unix::fs::PermissionsExt;
    let sandbox = Sandbox::new();
    let library = sandbox.library();
    std::fs::create_dir_all(&library).unwrap();
    let a8 = changed_rse_a8(&sandbox);
    assert_eq!(sandbox.run(&["import", &a8]).code, Some(0));
    std::fs::set_permissions(&library, std::fs::Permissions::from_mode(0o555)).unwrap();
    let writable = std::fs::File::create(library.join("probe")).is_ok();
    let _ = std::fs::remove_file(library.join("probe"));
    if writable {
        // Root ignores permission bits: make the target unusable another way, a file where
        // the library folder should be.
        std::fs::set_permissions(&library, std::fs::Permissions::from_mode(0o755)).unwrap();
    }
    let blocked = if writable {
        sandbox.write("not-a-folder", "x")
    } else {
        library.clone()
    };
    let target = if writable {
        blocked.join("inner")
    } else {
        library.clone()
    };
    let run = sandbox.run(&[
        "import",
        "--library",
        target.to_str().unwrap(),
        &corpus("rse/Estes_B6.rse"),
        &corpus("eng/Estes_C6_1.eng"),
    ]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(
        run.stderr.contains("cannot create") || run.stderr.contains("cannot"),
        "{}",
        run.stderr
    );
    std::fs::set_permissions(&library, std::fs::Permissions::from_mode(0o755)).unwrap();
    // The earlier import is intact, nothing half-written is left.
    assert_eq!(files_in(&library), ["Estes_A8.rse"]);
    assert_eq!(
        std::fs::read(library.join("Estes_A8.rse")).unwrap(),
        std::fs::read(&a8).unwrap()
    );
}

#[test]
fn written_files_are_readable_by_others_like_any_new_file() {
    use std::os::unix::fs::PermissionsExt;
    let sandbox = Sandbox::new();
    assert_eq!(
        sandbox
            .run(&["convert", "C6", "--to", "rse", "-o", "c6.rse"])
            .code,
        Some(0)
    );
    let mode = std::fs::metadata(sandbox.path("c6.rse"))
        .unwrap()
        .permissions()
        .mode()
        & 0o777;
    assert_eq!(mode, 0o644);
}

#[test]
fn import_refuses_a_copy_of_a_file_imported_earlier_in_the_same_run() {
    let sandbox = Sandbox::new();
    let first = sandbox.path("first.eng");
    let second = sandbox.path("second.eng");
    std::fs::copy(corpus("eng/Quest_A8.eng"), &first).unwrap();
    std::fs::copy(corpus("eng/Quest_A8.eng"), &second).unwrap();
    let run = sandbox.run(&["import", first.to_str().unwrap(), second.to_str().unwrap()]);
    assert_eq!(run.code, Some(1), "{}", run.stderr);
    assert!(
        run.stderr.contains("second.eng: already in the library as")
            && run.stderr.contains("first.eng"),
        "{}",
        run.stderr
    );
    assert_eq!(files_in(&sandbox.library()), ["first.eng"]);
}

/// The commands the README shows (`$ thrust ...` and the quick start's), as arguments; files
/// they would write go into `sandbox` instead of the checkout.
fn readme_commands(sandbox: &Sandbox) -> Vec<Vec<String>> {
    let readme = std::fs::read_to_string(repo("README.md")).unwrap();
    let mut commands = Vec::new();
    for line in readme.lines() {
        let arguments = if let Some(rest) = line.strip_prefix("$ thrust ") {
            rest
        } else if let Some(rest) = line
            .strip_prefix("cargo run --release -p thrust-cli -- ")
            .filter(|_| !line.ends_with('\\'))
        {
            rest
        } else {
            continue;
        };
        // Words split at spaces, a double-quoted one kept whole.
        let mut words: Vec<String> = Vec::new();
        let mut quoted = false;
        let mut word = String::new();
        for c in arguments.chars() {
            match c {
                '"' => quoted = !quoted,
                ' ' if !quoted => {
                    if !word.is_empty() {
                        words.push(std::mem::take(&mut word));
                    }
                }
                _ => word.push(c),
            }
        }
        if !word.is_empty() {
            words.push(word);
        }
        for j in 1..words.len() {
            if ["--plot", "--csv", "-o", "--output"].contains(&words[j - 1].as_str()) {
                let name = Path::new(&words[j]).file_name().unwrap().to_owned();
                words[j] = sandbox.dir.path().join(name).display().to_string();
            }
        }
        commands.push(words);
    }
    commands
}

#[test]
fn the_readme_commands_work_after_importing_a_changed_copy_and_a_duplicate() {
    let sandbox = Sandbox::new();
    // A changed copy of the bundled C6 (one thrust point different) is kept and marked; a
    // duplicate of the bundled A8 is refused.
    let c6 = std::fs::read_to_string(repo("motors/Estes_C6_1.eng")).unwrap();
    let changed = sandbox.write("Estes_C6_1.eng", &c6.replace("0.092 4.826", "0.092 4.9"));
    assert_ne!(c6, std::fs::read_to_string(&changed).unwrap());
    let run = sandbox.run(&["import", changed.to_str().unwrap()]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let run = sandbox.run(&["import", &repo("motors/Estes_A8.eng")]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr
            .contains("already in the library as bundled:Estes_A8.eng"),
        "{}",
        run.stderr
    );
    let listed = sandbox.run(&["motors", "--format", "csv"]);
    let c6_sources: Vec<&str> = listed
        .stdout
        .lines()
        .filter(|l| l.starts_with("C6,Estes,"))
        .collect();
    assert!(
        c6_sources.iter().any(|l| l.contains("user:Estes_C6_1.eng"))
            && c6_sources
                .iter()
                .any(|l| l.contains("bundled:Estes_C6_1.eng")),
        "{}",
        listed.stdout
    );
    let commands = readme_commands(&sandbox);
    assert!(commands.len() >= 5, "{commands:?}");
    for words in commands {
        if words.iter().any(|w| w.starts_with("../shared")) {
            println!("skipped (needs ../shared): thrust {}", words.join(" "));
            continue;
        }
        let output = Command::new(binary())
            .args(&words)
            .current_dir(repo(""))
            .env("THRUST_LIBRARY", sandbox.library())
            .output()
            .unwrap();
        assert_eq!(
            output.status.code(),
            Some(0),
            "thrust {}: {}",
            words.join(" "),
            String::from_utf8_lossy(&output.stderr)
        );
    }
    // A name resolves to the user library's motor over the bundled one.
    let json = sandbox.json(&["info", "C6-5", "--format", "json"]);
    assert_eq!(json[0]["source"], "user:Estes_C6_1.eng");
}

#[test]
fn lint_over_the_corpus_gives_the_late_start_only_as_a_note() {
    let sandbox = Sandbox::new();
    let sample = std::path::PathBuf::from(repo("tests/corpus-sample"));
    let root = thrust_testdata::full_corpus("lint_late_start").unwrap_or(sample);
    let mut files: Vec<String> = ["eng", "rse"]
        .iter()
        .flat_map(|folder| {
            files_in(&root.join(folder))
                .into_iter()
                .map(move |f| (folder, f))
        })
        .map(|(folder, f)| root.join(folder).join(f).display().to_string())
        .collect();
    files.sort();
    let mut args = vec!["lint".to_string()];
    args.extend(files);
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let run = sandbox.run(&args);
    let late: Vec<&str> = run
        .stdout
        .lines()
        .filter(|l| l.contains("a (0, 0) point was put first"))
        .collect();
    assert!(late.len() > 100, "{} late starts", late.len());
    for line in &late {
        assert!(line.contains(": note: the curve starts at"), "{line}");
    }
    // A file whose only finding is a late start passes --deny-warnings; sim too.
    let only_late = files_with_only_late_start(&run.stdout);
    assert!(!only_late.is_empty());
    let run = sandbox.run(&["lint", "--deny-warnings", &only_late[0]]);
    assert_eq!(run.code, Some(0), "{}", run.stdout);
}

/// The files of a `lint` listing whose every finding is the late-start note.
fn files_with_only_late_start(listing: &str) -> Vec<String> {
    let mut by_file: std::collections::BTreeMap<&str, Vec<&str>> = Default::default();
    for line in listing.lines() {
        if let Some((place, finding)) = line.split_once(": ")
            && let Some((file, _)) = place.split_once(':')
        {
            by_file.entry(file).or_default().push(finding);
        }
    }
    by_file
        .into_iter()
        .filter(|(_, findings)| {
            findings
                .iter()
                .all(|f| f.starts_with("note: the curve starts at"))
        })
        .map(|(file, _)| file.to_string())
        .collect()
}

#[test]
fn import_honours_a_forced_reader() {
    let sandbox = Sandbox::new();
    let metadata = [
        "--designation",
        "X1",
        "--manufacturer",
        "Me",
        "--propellant-mass-kg",
        "0.01",
        "--total-mass-kg",
        "0.02",
        "--dry-run",
    ];
    // A CSV curve under any name reads as CSV when told so.
    let curve = sandbox.write(
        "static-fire.txt",
        "time,thrust\n0,0\n0.1,10\n0.5,10\n0.6,0\n",
    );
    let mut args = vec!["import", curve.to_str().unwrap(), "--input-format", "csv"];
    args.extend(metadata);
    let run = sandbox.run(&args);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(
        run.stdout.contains("Me X1") && run.stdout.contains("would write"),
        "{}",
        run.stdout
    );
    // An .eng file forced through the CSV reader is refused with a position, not read as
    // the .eng it is.
    let a8 = repo("motors/Estes_A8.eng");
    let mut args = vec!["import", a8.as_str(), "--input-format", "csv"];
    args.extend(metadata);
    let run = sandbox.run(&args);
    assert_eq!(run.code, Some(1), "{}", run.stdout);
    assert!(
        run.stderr.contains("Estes_A8.eng:") && run.stderr.contains("expected two columns"),
        "{}",
        run.stderr
    );
}
