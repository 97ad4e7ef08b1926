//! OpenRocket designs end to end: every design of `tests/ork` loads, every stored simulation
//! flies beside what OpenRocket stored (apogee, max speed, time to apogee), each design's mass
//! and margin against OpenRocket's, the rocket file `convert --to toml` writes flies the same,
//! and hostile files get clear errors.

use crate::util::{Sandbox, number, repo};
use serde_json::Value;

fn designs() -> Vec<Value> {
    let text = std::fs::read_to_string(repo("tests/ork/openrocket-results.json")).unwrap();
    serde_json::from_str::<Vec<Value>>(&text).unwrap()
}

/// The one stored simulation whose motor the corpus does not hold as OpenRocket flew it: the
/// corpus's only AeroTech G80T (`AeroTech_G80.rse`) has 99.7 N·s, while OpenRocket's flight
/// (488 m, 106 m/s, against 308 m on the 99 N·s G40W of the same rocket) needs far more.
const OTHER_MOTOR: (&str, &str) = ("Chute release.ork", "Simulation 3");

#[test]
fn every_stored_simulation_flies_near_openrockets_result() {
    let sandbox = Sandbox::new();
    let motors = repo("tests/ork/motors");
    let mut differences = Vec::new();
    let mut lines = Vec::new();
    for design in designs() {
        let file = repo(&format!("tests/ork/{}", design["file"].as_str().unwrap()));
        let listed = sandbox.json(&["ork", &file, "--format", "json"]);
        let simulations = design["simulations"].as_array().unwrap();
        assert_eq!(
            listed["simulations"].as_array().unwrap().len(),
            simulations.len()
        );
        let goal = design["format_version"] == "1.10";
        for (i, simulation) in simulations.iter().enumerate() {
            let index = (i + 1).to_string();
            let flight = sandbox.json(&[
                "sim",
                &file,
                "--simulation",
                &index,
                "--library",
                &motors,
                "--format",
                "json",
            ]);
            let stored = &simulation["flightdata"];
            let theirs = number(stored, "maxaltitude");
            let beside = &flight["openrocket"]["apogee_m"];
            assert_eq!(number(beside, "openrocket"), theirs);
            let ours = number(&flight, "apogee_m");
            let off = (ours - theirs) / theirs * 100.0;
            let name = simulation["simulation"].as_str().unwrap();
            let other = (design["file"].as_str().unwrap(), name) == OTHER_MOTOR;
            lines.push(format!(
                "{} / {name}: apogee {ours:.1} vs {theirs:.1} m ({off:+.1} %), max speed {:.1} vs {:.1} m/s, apogee at {:.2} vs {:.2} s{}",
                design["file"].as_str().unwrap(),
                number(&flight, "max_speed_mps"),
                number(stored, "maxvelocity"),
                number(&flight, "apogee_time_s"),
                number(stored, "timetoapogee"),
                if !goal { " [for information]" } else if other { " [another motor]" } else { "" }
            ));
            if goal && !other {
                differences.push(off.abs());
            }
        }
    }
    eprintln!("{}", lines.join("\n"));
    differences.sort_by(f64::total_cmp);
    let median = differences[differences.len() / 2];
    assert!(differences.len() >= 20, "{}", differences.len());
    assert!(median <= 3.0, "median |apogee difference| {median:.2} %");
    let worst = differences[differences.len() - 1];
    assert!(worst <= 8.0, "worst |apogee difference| {worst:.2} %");
}

#[test]
fn each_designs_mass_and_margin_match_openrockets() {
    let sandbox = Sandbox::new();
    let motors = repo("tests/ork/motors");
    for design in designs().iter().filter(|d| d["format_version"] == "1.10") {
        let file = repo(&format!("tests/ork/{}", design["file"].as_str().unwrap()));
        for (i, simulation) in design["simulations"].as_array().unwrap().iter().enumerate() {
            let branch = &simulation["first_branch"];
            let (Some(mass), Some(margin)) = (
                branch["Mass"].as_f64(),
                branch["stability_alpha0_liftoff_cal"].as_f64(),
            ) else {
                continue;
            };
            let index = (i + 1).to_string();
            let aero = sandbox.json(&[
                "aero",
                &file,
                "--simulation",
                &index,
                "--library",
                &motors,
                "--mach",
                "0.1",
                "--format",
                "json",
            ]);
            let label = format!("{} {}", design["file"], simulation["simulation"]);
            let ours = number(&aero, "mass_kg");
            assert!(
                (ours - mass).abs() <= 0.02 * mass,
                "{label}: mass {ours} vs {mass}"
            );
            let ours = number(&aero, "static_margin_cal");
            assert!(
                (ours - margin).abs() <= 0.3,
                "{label}: margin {ours} vs {margin}"
            );
        }
    }
}

#[test]
fn the_converted_rocket_file_flies_like_the_design() {
    let sandbox = Sandbox::new();
    let motors = repo("tests/ork/motors");
    for design in designs() {
        let name = design["file"].as_str().unwrap();
        let file = repo(&format!("tests/ork/{name}"));
        let converted = sandbox.path("converted.toml");
        let run = sandbox.run(&[
            "convert",
            &file,
            "--to",
            "toml",
            "--simulation",
            "1",
            "-o",
            converted.to_str().unwrap(),
            "--force",
        ]);
        assert_eq!(run.code, Some(0), "{name}: {}", run.stderr);
        let from_design = sandbox.json(&[
            "sim",
            &file,
            "--simulation",
            "1",
            "--library",
            &motors,
            "--format",
            "json",
        ]);
        let from_file = sandbox.json(&[
            "sim",
            converted.to_str().unwrap(),
            "--library",
            &motors,
            "--format",
            "json",
        ]);
        for field in ["apogee_m", "max_speed_mps", "apogee_time_s"] {
            let (a, b) = (number(&from_design, field), number(&from_file, field));
            assert!(
                (a - b).abs() <= 1e-9 * a.abs().max(1.0),
                "{name} {field}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn hostile_designs_get_clear_errors_or_warnings() {
    let sandbox = Sandbox::new();
    for (file, code, says) in [
        ("corrupt.ork", 1, "not a readable zip"),
        ("zip_bomb.ork", 1, "refused as a zip bomb"),
        ("xml_bomb.ork", 1, "no stage"),
        ("deep_tree.ork", 1, "nested deeper than 64 levels"),
        ("no_rocket.ork", 1, "has no <rocket>"),
        ("not_openrocket.ork", 1, "not an OpenRocket design"),
        ("absurd_length.ork", 1, "position_m = 1e300"),
        ("missing_motor.ork", 1, "import its motor file"),
        (
            "unknown_component.ork",
            0,
            "line 26: Gadget (flux-capacitor) is not flown",
        ),
    ] {
        let path = repo(&format!("tests/ork/hostile/{file}"));
        let run = sandbox.run(&["sim", &path]);
        assert_eq!(run.code, Some(code), "{file}: {}", run.stderr);
        let output = format!("{}{}", run.stdout, run.stderr);
        assert!(output.contains(says), "{file}: {output}");
    }
}

#[test]
fn one_stage_designs_flown_in_six_dof_come_within_openrockets_results() {
    // OpenRocket flies 6-DOF: the same designs as rigid bodies (its converted rocket files
    // with model = "6dof"), one-stage ones (the 6-DOF model's), the other-motor one left out.
    let sandbox = Sandbox::new();
    let motors = repo("tests/ork/motors");
    let mut differences = Vec::new();
    for design in designs().iter().filter(|d| d["format_version"] == "1.10") {
        let name = design["file"].as_str().unwrap();
        let file = repo(&format!("tests/ork/{name}"));
        for (i, simulation) in design["simulations"].as_array().unwrap().iter().enumerate() {
            if (name, simulation["simulation"].as_str().unwrap()) == OTHER_MOTOR {
                continue;
            }
            let index = (i + 1).to_string();
            let converted =
                sandbox.run(&["convert", &file, "--to", "toml", "--simulation", &index]);
            if converted.stdout.contains("[[stage]]") {
                continue;
            }
            let rocket = sandbox.write(
                "six.toml",
                &format!("{}\n[simulation]\nmodel = \"6dof\"\n", converted.stdout),
            );
            let flight = sandbox.json(&[
                "sim",
                rocket.to_str().unwrap(),
                "--library",
                &motors,
                "--format",
                "json",
            ]);
            let theirs = number(&simulation["flightdata"], "maxaltitude");
            differences.push(((number(&flight, "apogee_m") - theirs) / theirs * 100.0).abs());
        }
    }
    differences.sort_by(f64::total_cmp);
    assert!(differences.len() >= 20, "{}", differences.len());
    let median = differences[differences.len() / 2];
    eprintln!(
        "6-DOF median |apogee difference| {median:.2} % over {}",
        differences.len()
    );
    assert!(
        median <= 1.5,
        "6-DOF median |apogee difference| {median:.2} %"
    );
}
