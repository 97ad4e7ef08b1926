//! `thrust sim` and `thrust chute` end to end: the JSON contract, independent checks of the
//! numbers, the CSV, and bad rocket files.

use crate::util::{Sandbox, number, repo};

fn event<'a>(flight: &'a serde_json::Value, name: &str) -> &'a serde_json::Value {
    flight["events"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["name"] == name)
        .unwrap_or_else(|| panic!("no {name}"))
}

#[test]
fn alpha_on_c6_5_json_contract_and_physics() {
    let sandbox = Sandbox::new();
    let flight = sandbox.json(&["sim", &repo("examples/alpha_c6.toml"), "--format", "json"]);
    for field in [
        "apogee_m",
        "apogee_time_s",
        "max_speed_mps",
        "max_acceleration_mps2",
        "max_mach",
        "max_q_pa",
        "burnout_time_s",
        "rail_exit_speed_mps",
        "optimal_delay_s",
        "ejection_time_s",
        "landing_time_s",
        "landing_speed_mps",
        "max_descent_speed_mps",
        "downrange_m",
        "crossrange_m",
        "landing_distance_m",
        "events",
        "inputs",
    ] {
        assert!(flight.get(field).is_some(), "{field} missing");
    }
    let inputs = &flight["inputs"];
    assert_eq!(inputs["motor"]["designation"], "C6");
    assert_eq!(inputs["delay_s"], 5.0);
    assert_eq!(
        (
            inputs["integrator"].as_str(),
            inputs["thrust_model"].as_str()
        ),
        (Some("dp45"), Some("linear"))
    );
    assert_eq!(
        number(&flight, "burnout_time_s"),
        1.86,
        "the C6 curve's last point"
    );
    assert!((number(&flight, "ejection_time_s") - 6.86).abs() < 1e-12);
    let optimal = number(&flight, "apogee_time_s") - 1.86;
    assert!((number(&flight, "optimal_delay_s") - optimal).abs() < 1e-12);
    for name in [
        "ignition",
        "liftoff",
        "rail_exit",
        "burnout",
        "max_q",
        "max_speed",
        "apogee",
        "ejection",
        "deployment",
        "landing",
    ] {
        event(&flight, name);
    }
    assert!(
        (event(&flight, "apogee")["altitude_m"].as_f64().unwrap() - number(&flight, "apogee_m"))
            .abs()
            < 1e-9
    );
    // Under the canopy the descent ends at terminal speed: m g = ½ ρ v² (C_D A)_total, with the
    // burnt-out C6 (23.1 − 10.8 g) and the US 1976 density near the ground.
    let mass = 0.034 + 0.0231 - 0.0108;
    let drag_area = 0.8 * std::f64::consts::PI * 0.305f64.powi(2) / 4.0
        + 0.75 * std::f64::consts::PI * 0.0248f64.powi(2) / 4.0;
    let terminal = (2.0 * mass * 9.80665 / (1.225 * drag_area)).sqrt();
    assert!(
        (number(&flight, "landing_speed_mps") / terminal - 1.0).abs() < 2e-3,
        "{} vs {terminal}",
        number(&flight, "landing_speed_mps")
    );
    // Speed of sound 340.29 m/s at the ground, less aloft: Mach at least max speed / 340.29.
    assert!(number(&flight, "max_mach") >= number(&flight, "max_speed_mps") / 340.3);
    assert_eq!(number(&flight, "landing_distance_m"), 0.0, "no wind");
}

#[test]
fn dual_deploy_on_l850_has_no_ejection_and_drifts_with_the_wind() {
    let sandbox = Sandbox::new();
    let flight = sandbox.json(&[
        "sim",
        &repo("examples/l850_dual_deploy.toml"),
        "--format",
        "json",
    ]);
    assert!(flight["ejection_time_s"].is_null());
    let deployments: Vec<&serde_json::Value> = flight["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| e["name"] == "deployment")
        .collect();
    assert_eq!(deployments.len(), 2);
    assert_eq!(deployments[0]["device"], "drogue");
    assert!(
        (deployments[0]["time_s"].as_f64().unwrap() - number(&flight, "apogee_time_s")).abs()
            < 1e-12
    );
    assert_eq!(deployments[1]["device"], "main");
    assert!((deployments[1]["altitude_m"].as_f64().unwrap() - 150.0).abs() < 1e-6);
    // A 4 m/s west wind for the whole time under canopy: drift east, crossrange of a north heading.
    let under_canopy = number(&flight, "landing_time_s") - number(&flight, "apogee_time_s");
    assert!((number(&flight, "landing_distance_m") - 4.0 * under_canopy).abs() < 1e-6);
    assert!((number(&flight, "crossrange_m") - 4.0 * under_canopy).abs() < 1e-6);
    assert!(number(&flight, "downrange_m").abs() < 1e-6);
}

#[test]
fn csv_time_series_and_imperial_text() {
    let sandbox = Sandbox::new();
    let csv_path = sandbox.path("a8.csv");
    let run = sandbox.run(&[
        "sim",
        &repo("examples/alpha_a8.toml"),
        "--csv",
        csv_path.to_str().unwrap(),
        "--units",
        "imperial",
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(
        run.stdout.contains(" ft at ") && run.stdout.contains("ft/s"),
        "{}",
        run.stdout
    );
    let mut reader = csv::Reader::from_path(&csv_path).unwrap();
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_string)
        .collect();
    assert_eq!(
        header,
        [
            "t_s",
            "altitude_m",
            "speed_mps",
            "acceleration_mps2",
            "mass_kg",
            "thrust_n",
            "drag_n",
            "mach",
            "dynamic_pressure_pa",
            "downrange_m",
            "horizontal_velocity_mps",
            "vertical_velocity_mps",
            "crossrange_m"
        ]
    );
    let rows: Vec<Vec<f64>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    let json = sandbox.json(&["sim", &repo("examples/alpha_a8.toml"), "--format", "json"]);
    let apogee_time = number(&json, "apogee_time_s");
    let apogee_row = rows
        .iter()
        .find(|r| (r[0] - apogee_time).abs() < 1e-9)
        .expect("a row at apogee");
    assert!((apogee_row[1] - number(&json, "apogee_m")).abs() < 1e-6);
    // 10 ms rows from lift-off to landing, plus the events.
    let span = number(&json, "landing_time_s") - rows[0][0];
    assert!(rows.len() as f64 >= span / 0.01, "{} rows", rows.len());
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]));
    // Mass falls from lift-off to burnout mass and stays.
    assert!((rows.last().unwrap()[4] - (0.034 + 0.01635 - 0.0033)).abs() < 1e-12);
}

#[test]
fn the_csv_track_drifts_with_the_canopy_to_the_landing_point() {
    // A 1-DOF Alpha under its parachute in a west wind: the state holds no horizontal
    // position, so the drift is the engine's; the rows carry it down to the landing.
    let sandbox = Sandbox::new();
    let csv_path = sandbox.path("drift.csv");
    let example = repo("examples/alpha_a8_dispersion.toml");
    let run = sandbox.run(&["sim", &example, "--csv", &csv_path.display().to_string()]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let json = sandbox.json(&["sim", &example, "--format", "json"]);
    let mut reader = csv::Reader::from_path(&csv_path).unwrap();
    let header = reader.headers().unwrap().clone();
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (down, cross) = (column("downrange_m"), column("crossrange_m"));
    let rows: Vec<Vec<f64>> = reader
        .records()
        .map(|r| r.unwrap().iter().map(|v| v.parse().unwrap()).collect())
        .collect();
    let last = rows.last().unwrap();
    let crossrange = number(&json, "crossrange_m");
    assert!(crossrange > 30.0, "{crossrange}");
    assert!((last[cross] - crossrange).abs() < 1e-9);
    assert!((last[down] - number(&json, "downrange_m")).abs() < 1e-9);
    // Nothing drifts before the parachute opens; it grows steadily after.
    let ejection = number(&json, "ejection_time_s");
    assert!(
        rows.iter()
            .filter(|r| r[0] < ejection)
            .all(|r| r[cross] == 0.0)
    );
    assert!(rows.windows(2).all(|w| w[1][cross] >= w[0][cross]));
}

fn rocket(sandbox: &Sandbox, body: &str) -> String {
    sandbox.write("rocket.toml", body).display().to_string()
}

const ALPHA: &str = "[rocket]\ndry_mass_kg = 0.034\ndiameter_m = 0.0248\ncd = 0.75\n[motor]\nname = \"C6-5\"\n[[recovery]]\ncd = 0.8\ndiameter_m = 0.3\n";

#[test]
fn bad_rocket_files_get_clear_errors() {
    let sandbox = Sandbox::new();
    for (body, expected) in [
        (
            ALPHA.replace("0.034", "-0.034"),
            "rocket.toml:2:15: dry_mass_kg = -0.034: must be above 0 kg",
        ),
        (
            ALPHA.replace("0.0248", "0"),
            "rocket.toml:3:14: diameter_m = 0: must be above 0 m",
        ),
        (
            ALPHA.replace("dry_mass_kg = 0.034\n", ""),
            "rocket: needs dry_mass_kg (or [[part]] tables to compute it)",
        ),
        (ALPHA.replace("C6-5", "Q99"), "no motor named \"Q99\""),
        (
            ALPHA.replace("C6-5", "C6"),
            "comes with delays 0, 3, 5, 7; choose one with [motor] delay_s",
        ),
        (
            format!("{ALPHA}colour = \"red\"\n"),
            "rocket.toml:10:1: unknown key `colour`",
        ),
        (
            ALPHA.replace("0.034", "5.0"),
            "never leaves the pad: peak thrust 14.09 N < weight 49.26 N",
        ),
        (
            format!("{ALPHA}[simulation]\nmax_time_s = 2\n"),
            "had not ended after 2 s",
        ),
        (
            ALPHA.replace("name = \"C6-5\"", "file = \"missing.eng\""),
            "missing.eng: no such file",
        ),
    ] {
        let path = rocket(&sandbox, &body);
        let run = sandbox.run(&["sim", &path]);
        assert_eq!(run.code, Some(1), "{expected}: {}", run.stdout);
        assert!(
            run.stderr.contains(expected),
            "expected {expected:?} in\n{}",
            run.stderr
        );
    }
}

#[test]
fn chute_sizes_a_canopy_by_the_formula() {
    let sandbox = Sandbox::new();
    let json = sandbox.json(&["chute", "--mass", "1.5", "--speed", "5", "--format", "json"]);
    // d = sqrt(8 m g / (π ρ C_D v²)) with sea-level 1.225 kg/m³ and the default C_D 0.8.
    let expected = (8.0 * 1.5 * 9.80665 / (std::f64::consts::PI * 1.225 * 0.8 * 25.0)).sqrt();
    assert!((number(&json, "diameter_m") - expected).abs() < 1e-5 * expected);
    assert!((number(&json, "air_density_kgpm3") - 1.225).abs() < 1e-4);
    let diameter = number(&json, "diameter_m").to_string();
    let back = sandbox.json(&[
        "chute",
        "--mass",
        "1.5",
        "--diameter",
        &diameter,
        "--format",
        "json",
    ]);
    assert!((number(&back, "descent_speed_mps") - 5.0).abs() < 1e-9);
    // Thinner air at 1,500 m needs a bigger canopy: ρ 1.0581 kg/m³ (US 1976).
    let high = sandbox.json(&[
        "chute",
        "--mass",
        "1.5",
        "--speed",
        "5",
        "--altitude",
        "1500",
        "--format",
        "json",
    ]);
    assert!((number(&high, "air_density_kgpm3") - 1.0581).abs() < 1e-4);
    assert!(
        (number(&high, "diameter_m") / expected
            - (1.225f64 / number(&high, "air_density_kgpm3")).sqrt())
        .abs()
            < 1e-3
    );
    assert_eq!(
        sandbox
            .run(&["chute", "--mass", "1", "--speed", "5", "--diameter", "1"])
            .code,
        Some(1)
    );
    assert_eq!(
        sandbox.run(&["chute", "--mass=-1", "--speed", "5"]).code,
        Some(1)
    );
}

#[test]
fn a_plugged_motor_with_an_ejection_parachute_is_a_no_recovery_danger() {
    let sandbox = Sandbox::new();
    sandbox.write(
        "plugged.eng",
        "K1000T-P 54 400 P 0.9 1.5 Test\n0.1 1100\n2.0 900\n2.1 0\n",
    );
    let body = "[rocket]\ndry_mass_kg = 5\ndiameter_m = 0.1\ncd = 0.5\n[motor]\nfile = \"plugged.eng\"\n[[recovery]]\ncd = 0.8\ndiameter_m = 1.0\n";
    let path = sandbox.write("rocket.toml", body);
    // It flies; nothing opens, and that is said as the danger it is.
    let flight = sandbox.json(&["sim", path.to_str().unwrap(), "--format", "json"]);
    assert!(flight["ejection_time_s"].is_null());
    assert_eq!(flight["inputs"]["delay_from"], "plugged");
    let codes: Vec<&str> = flight["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["code"].as_str().unwrap())
        .collect();
    assert!(codes.contains(&"no_recovery"), "{codes:?}");
    let run = sandbox.run(&["sim", path.to_str().unwrap(), "--deny-warnings"]);
    assert_eq!(run.code, Some(1));
    // At apogee instead, it flies.
    let path = sandbox.write("rocket.toml", &format!("{body}deploy = \"apogee\"\n"));
    let flight = sandbox.json(&["sim", path.to_str().unwrap(), "--format", "json"]);
    assert!(flight["ejection_time_s"].is_null());
    assert_eq!(
        flight["inputs"]["delay_from"],
        "no device deploys at ejection"
    );
}

#[test]
fn the_launcher_reports_burnout_state_max_q_energy_and_downrange() {
    let sandbox = Sandbox::new();
    let flight = sandbox.json(&[
        "sim",
        &repo("examples/launcher-3dof.toml"),
        "--format",
        "json",
    ]);
    assert_eq!(flight["inputs"]["flight_model"], "3dof");
    for field in [
        "burnout_altitude_m",
        "burnout_speed_mps",
        "burnout_flight_path_deg",
        "max_q_time_s",
        "specific_energy_jpkg",
        "downrange_m",
        "apogee_m",
        "landing_time_s",
    ] {
        number(&flight, field);
    }
    // Cut-off when 31,000 kg at 260 kg/s is spent.
    let meco = event(&flight, "meco");
    assert!((number(meco, "time_s") - 31_000.0 / 260.0).abs() < 1e-6);
    assert!((number(&flight, "burnout_time_s") - 31_000.0 / 260.0).abs() < 1e-6);
    // Specific energy from the reported burnout state, by the formula.
    let (h, v) = (
        number(&flight, "burnout_altitude_m"),
        number(&flight, "burnout_speed_mps"),
    );
    let r = 6_371_000.0;
    let energy = 0.5 * v * v - 9.80665 * r * r / (r + h);
    assert!((number(&flight, "specific_energy_jpkg") - energy).abs() < 1e-6 * energy.abs());
    // The pitch programme holds 90° for 12 s and ends at 15°: the path is turned but climbing.
    let gamma = number(&flight, "burnout_flight_path_deg");
    assert!(gamma > 15.0 && gamma < 90.0, "{gamma}");
    assert!(number(&flight, "downrange_m") > 100_000.0);
    for name in ["max_q", "apogee", "altitude_80km", "landing"] {
        event(&flight, name);
        let count = flight["events"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["name"] == name)
            .count();
        assert_eq!(count, 1, "{name} reported {count} times");
    }
    let max_q = event(&flight, "max_q");
    assert_eq!(number(max_q, "time_s"), number(&flight, "max_q_time_s"));
    assert!(number(max_q, "time_s") < number(meco, "time_s"));
}

#[test]
fn the_crew_vehicle_and_mercury_redstone_come_near_their_flights() {
    let sandbox = Sandbox::new();
    // (file, recorded apogee above sea level, recorded range) — figures in the files' comments.
    for (file, apogee_asl_m, range_m) in [
        ("examples/suborbital-crew.toml", 106_000.0, None),
        ("examples/mercury-redstone.toml", 187_000.0, Some(486_000.0)),
    ] {
        let flight = sandbox.json(&["sim", &repo(file), "--format", "json"]);
        let apogee = number(&flight, "apogee_asl_m");
        assert!(
            (apogee - apogee_asl_m).abs() < 0.05 * apogee_asl_m,
            "{file}: {apogee}"
        );
        if let Some(range) = range_m {
            let downrange = number(&flight, "downrange_m");
            assert!(
                (downrange - range).abs() < 0.05 * range,
                "{file}: {downrange}"
            );
        }
        for name in [
            "stage_separation",
            "karman_line",
            "altitude_80km",
            "apogee",
            "landing",
        ] {
            event(&flight, name);
        }
        // The spent booster flies on to its own landing; the capsule lands under its mains.
        let stages = flight["stages"].as_array().unwrap();
        assert_eq!(stages.len(), 1);
        assert!(stages[0]["landing_time_s"].as_f64().is_some());
        assert!(number(&flight, "landing_speed_mps") < 12.0);
    }
    // The crew vehicle's booster keeps its landing reserve: cut-off before the tank is dry.
    let crew = sandbox.json(&[
        "sim",
        &repo("examples/suborbital-crew.toml"),
        "--format",
        "json",
        "--csv",
        "crew.csv",
    ]);
    let meco = number(event(&crew, "meco"), "time_s");
    let separation = number(event(&crew, "stage_separation"), "time_s");
    assert!((separation - meco - 15.0).abs() < 1e-9);
    let text = std::fs::read_to_string(sandbox.path("crew.csv")).unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    let mass_at = |t: f64| {
        rows.iter()
            .find(|r| r[0].parse::<f64>().unwrap() >= t)
            .map(|r| r[4].parse::<f64>().unwrap())
            .unwrap()
    };
    // Booster dry 11,300 + reserve 2,000 + capsule 4,500 between cut-off and separation.
    assert!((mass_at(meco + 5.0) - 17_800.0).abs() < 1e-6);
    assert!((mass_at(separation + 5.0) - 4_500.0).abs() < 1e-6);
}

/// Each rocket text of `cases`, written as `{stem}N.toml`, is refused (exit 1) with its
/// message, positioned in that file.
fn each_refused(sandbox: &Sandbox, stem: &str, cases: &[(String, &str)]) {
    for (index, (text, message)) in cases.iter().enumerate() {
        let name = format!("{stem}{index}.toml");
        sandbox.write(&name, text);
        let run = sandbox.run(&["sim", &name]);
        assert_eq!(run.code, Some(1), "{text}");
        assert!(run.stderr.contains(message), "{message}\n{}", run.stderr);
        assert!(run.stderr.contains(&format!("{name}:")), "{}", run.stderr);
    }
}

#[test]
fn stage_and_engine_tables_are_checked_with_positions() {
    let sandbox = Sandbox::new();
    let base = "[rocket]\ndry_mass_kg = 100.0\nreference_area_m2 = 0.2\ncd = 0.3\n[engine]\nmass_flow_kgps = 5.0\nisp_s = 250.0\npropellant_kg = 300.0\n";
    let cases = [
        (
            base.replace("isp_s = 250.0\n", ""),
            "needs isp_s, or isp_sea_level_s and isp_vacuum_s",
        ),
        (
            format!("{base}landing_reserve_kg = 400.0\n"),
            "landing_reserve_kg = 400: the reserve lies between 0 and the propellant loaded",
        ),
        (
            format!("{base}throttle = [[10.0, 1.0], [5.0, 0.5]]\n"),
            "throttle: give [[time_s, fraction], ...]",
        ),
        (
            format!("{base}[simulation]\nmodel = \"1dof\"\n"),
            "needs the planar model: use model = \"3dof\"",
        ),
        (
            format!("{base}[guidance]\nstart_s = 10.0\nend_s = 5.0\nfinal_pitch_deg = 20.0\n"),
            "end_s = 5: must come after start_s = 10",
        ),
        (
            format!("{base}[[recovery]]\ncd = 1.0\ndiameter_m = 2.0\n"),
            "deploy = \"ejection\" (the default) needs a motor",
        ),
    ];
    each_refused(&sandbox, "bad", &cases);
}

#[test]
fn a_staged_rocket_by_parts_weighs_each_stage_by_its_own_parts() {
    let sandbox = Sandbox::new();
    let rocket = crate::util::repo("examples/two_stage_parts.toml");
    let flight = sandbox.json(&["sim", &rocket, "--format", "json"]);
    let stages = flight["inputs"]["stages"].as_array().unwrap();
    // Booster: a 0.2 m cardboard tube, 24.8 mm across with a 0.4 mm wall, and three 3 mm balsa
    // fins of (0.06 + 0.03)/2 × 0.05 m.
    let (outer, inner): (f64, f64) = (0.0124, 0.0120);
    let tube = 680.0 * std::f64::consts::PI * (outer * outer - inner * inner) * 0.2;
    let fins = 3.0 * 170.0 * 0.003 * (0.06 + 0.03) / 2.0 * 0.05;
    let booster = number(&stages[0], "dry_mass_kg");
    assert!(
        (booster - (tube + fins)).abs() < 1e-4 * booster,
        "{booster} vs {}",
        tube + fins
    );
    // The whole stack at lift-off: both stages and both C6 motors (23.1 g each).
    let aero = sandbox.json(&["aero", &rocket, "--format", "json"]);
    let sustainer = number(&stages[1], "dry_mass_kg");
    let total = number(&aero, "mass_kg");
    assert!(
        (total - (booster + sustainer + 2.0 * 0.0231)).abs() < 1e-9,
        "{total}"
    );
    // Stability through the flight, the sustainer alone after separation included.
    let stability = &flight["stability"];
    assert!(number(stability, "rail_exit_cal") > 1.0);
    assert!(number(stability, "minimum_cal") > 1.0);
}

/// examples/alpha_parts_c6.toml with `extra` appended.
fn alpha_parts_with(sandbox: &Sandbox, name: &str, extra: &str) -> String {
    let text = std::fs::read_to_string(crate::util::repo("examples/alpha_parts_c6.toml")).unwrap();
    sandbox
        .write(name, &format!("{text}\n{extra}"))
        .display()
        .to_string()
}

#[test]
fn a_vertical_six_dof_flight_without_wind_is_the_one_dof_flight() {
    let sandbox = Sandbox::new();
    let six = alpha_parts_with(&sandbox, "six.toml", "[simulation]\nmodel = \"6dof\"\n");
    let one = alpha_parts_with(&sandbox, "one.toml", "[simulation]\nmodel = \"1dof\"\n");
    let fly = |file: &str| sandbox.json(&["sim", file, "--rtol", "1e-12", "--format", "json"]);
    let (a, b) = (fly(&six), fly(&one));
    assert_eq!(a["inputs"]["flight_model"], "6dof");
    for field in [
        "apogee_m",
        "apogee_time_s",
        "max_speed_mps",
        "rail_exit_speed_mps",
        "landing_time_s",
    ] {
        let (x, y) = (number(&a, field), number(&b, field));
        assert!(
            (x - y).abs() <= 1e-6 * y.abs(),
            "{field}: 6-DOF {x} vs 1-DOF {y}"
        );
    }
}

#[test]
fn a_six_dof_rocket_turns_into_a_cross_wind_where_the_point_mass_does_not() {
    let sandbox = Sandbox::new();
    // A 5 m/s wind from the west across a northward launch plane, flown to apogee.
    let wind = "[environment]\nwind_mps = 5\nwind_from_deg = 270\n";
    let six = alpha_parts_with(
        &sandbox,
        "six.toml",
        &format!("{wind}\n[simulation]\nmodel = \"6dof\"\nstop = \"apogee\"\n"),
    );
    let three = alpha_parts_with(
        &sandbox,
        "three.toml",
        &format!("{wind}\n[simulation]\nmodel = \"3dof\"\nstop = \"apogee\"\n"),
    );
    let still = alpha_parts_with(
        &sandbox,
        "still.toml",
        "[simulation]\nmodel = \"6dof\"\nstop = \"apogee\"\n",
    );
    let (six, three, still) = (
        sandbox.json(&["sim", &six, "--format", "json"]),
        sandbox.json(&["sim", &three, "--format", "json"]),
        sandbox.json(&["sim", &still, "--format", "json"]),
    );
    // It weathercocks: its apogee lies upwind (west, left of north: negative crossrange) and
    // lower than in still air; the point mass feels no cross wind on the way up.
    assert!(
        number(&six, "crossrange_m") < -10.0,
        "{}",
        six["crossrange_m"]
    );
    assert!(number(&six, "apogee_m") < number(&still, "apogee_m"));
    assert_eq!(number(&three, "crossrange_m"), 0.0);
}

#[test]
fn six_dof_needs_a_rocket_described_by_parts() {
    let sandbox = Sandbox::new();
    let text = std::fs::read_to_string(crate::util::repo("examples/alpha_c6.toml")).unwrap();
    let file = sandbox.write(
        "cd_only.toml",
        &format!("{text}\n[simulation]\nmodel = \"6dof\"\n"),
    );
    let run = sandbox.run(&["sim", file.to_str().unwrap()]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr.contains("described by its parts"),
        "{}",
        run.stderr
    );
}

/// Coasting up in vacuum, the energy v_b²/2 goes into ∫ g dh: with g = a − b·h (h above sea
/// level) the apogee solves a·Δh − b/2·(h_a² − h_b²) = v_b²/2; with b = 0 it is v_b²/(2a).
#[test]
fn local_gravity_is_a_fixed_value_or_the_latitudes_normal_gravity_with_height() {
    let sandbox = Sandbox::new();
    let base = "[rocket]\ndry_mass_kg = 0.05\ndiameter_m = 0.025\ncd = 0.6\n[motor]\nname = \"C6-5\"\n[simulation]\nstop = \"apogee\"\nrtol = 1e-12\natol = 1e-12\n";
    let fly = |name: &str, extra: &str| {
        let path = sandbox.write(name, &format!("{base}{extra}"));
        sandbox.json(&["sim", path.to_str().unwrap(), "--format", "json"])
    };
    let coast = |flight: &serde_json::Value, site_m: f64, a: f64, b: f64| {
        let (hb, vb) = (
            flight["burnout_altitude_m"].as_f64().unwrap() + site_m,
            flight["burnout_speed_mps"].as_f64().unwrap(),
        );
        let expected = if b == 0.0 {
            hb + vb * vb / (2.0 * a)
        } else {
            // b/2·h² − a·h + (a·hb − b/2·hb² + vb²/2) = 0, the smaller root.
            let (qa, qb, qc) = (b / 2.0, -a, a * hb - b / 2.0 * hb * hb + vb * vb / 2.0);
            (-qb - (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa)
        };
        let got = flight["apogee_m"].as_f64().unwrap() + site_m;
        assert!((got - expected).abs() < 1e-6, "{got} vs {expected}");
    };
    let fixed = fly(
        "fixed.toml",
        "[environment]\natmosphere = \"vacuum\"\ngravity_mps2 = 9.791\n",
    );
    assert_eq!(fixed["inputs"]["gravity"], "constant");
    coast(&fixed, 0.0, 9.791, 0.0);
    let site = 1480.0;
    let latitude = fly(
        "latitude.toml",
        &format!(
            "[environment]\natmosphere = \"vacuum\"\ngravity = \"latitude\"\n[launch]\nlatitude_deg = 32.99\nsite_altitude_m = {site}\n"
        ),
    );
    assert_eq!(latitude["inputs"]["gravity"], "latitude");
    // Somigliana at 32.99°, by hand: 9.7803253359·(1 + 0.00193185265·s²)/√(1 − 0.00669438·s²).
    let s2 = 32.99f64.to_radians().sin().powi(2);
    let g0 = 9.780_325_335_9 * (1.0 + 0.001_931_852_652_41 * s2)
        / (1.0 - 0.006_694_379_990_13 * s2).sqrt();
    // 9.791 m/s² at the 1,480 m pad, as the desert site has it.
    assert!((g0 - 3.086e-6 * site - 9.791).abs() < 2e-4, "{g0}");
    coast(&latitude, site, g0, 3.086e-6);
    // Latitude gravity needs the latitude.
    let path = sandbox.write(
        "no_latitude.toml",
        &format!("{base}[environment]\ngravity = \"latitude\"\n"),
    );
    let run = sandbox.run(&["sim", path.to_str().unwrap()]);
    assert_eq!(run.code, Some(1));
    assert!(run.stderr.contains("latitude_deg"), "{}", run.stderr);
}

#[test]
fn a_surface_observation_extends_up_by_the_standard_lapse() {
    let sandbox = Sandbox::new();
    let base = "[rocket]\ndry_mass_kg = 0.05\ndiameter_m = 0.025\ncd = 0.6\n[motor]\nname = \"C6-5\"\n[[recovery]]\ncd = 0.8\ndiameter_m = 0.3\ndeploy = \"apogee\"\n[launch]\nelevation_deg = 85\nsite_altitude_m = 1400\n";
    let fly = |name: &str, environment: &str| {
        let path = sandbox.write(name, &format!("{base}[environment]\n{environment}"));
        sandbox.json(&["sim", path.to_str().unwrap(), "--format", "json"])
    };
    // US 1976 at 1,400 m (geopotential 1,399.7 m), by hand: T = 288.15 − 0.0065·H,
    // p = 101,325·(T/288.15)^5.25588.
    let h = 6_356_766.0 * 1400.0 / (6_356_766.0 + 1400.0);
    let t = 288.15 - 0.0065 * h;
    let p = 101_325.0 * (t / 288.15f64).powf(5.255_88);
    let wind = "wind_mps = 5\nwind_from_deg = 270\n";
    let standard = fly("standard.toml", wind);
    let observed = fly(
        "observed.toml",
        &format!("surface_pressure_pa = {p}\nsurface_temperature_k = {t}\n{wind}"),
    );
    for field in ["apogee_m", "landing_distance_m", "landing_time_s"] {
        let (a, b) = (number(&observed, field), number(&standard, field));
        assert!((a - b).abs() <= 1e-5 * b, "{field}: {a} vs {b}");
    }
    // A day 20 K warmer at the same pressure: thinner air, a higher flight.
    let hot = fly(
        "hot.toml",
        &format!(
            "surface_pressure_pa = {p}\nsurface_temperature_k = {}\n{wind}",
            t + 20.0
        ),
    );
    assert!(number(&hot, "apogee_m") > number(&standard, "apogee_m"));
    let path = sandbox.write(
        "half.toml",
        &format!("{base}[environment]\nsurface_pressure_pa = 90000\n"),
    );
    let run = sandbox.run(&["sim", path.to_str().unwrap()]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr.contains("surface_temperature_k"),
        "{}",
        run.stderr
    );
}

#[test]
fn a_parachute_opens_its_lag_after_its_trigger() {
    let sandbox = Sandbox::new();
    let base = "[rocket]\ndry_mass_kg = 0.05\ndiameter_m = 0.025\ncd = 0.6\n[motor]\nname = \"C6-5\"\n[[recovery]]\nname = \"main\"\ncd = 0.8\ndiameter_m = 0.3\ndeploy = \"apogee\"\n";
    let fly = |name: &str, extra: &str| {
        let path = sandbox.write(name, &format!("{base}{extra}"));
        sandbox.json(&["sim", path.to_str().unwrap(), "--format", "json"])
    };
    let at_once = fly("now.toml", "");
    let lagged = fly("lag.toml", "lag_s = 1.5\n");
    let opened = |flight: &serde_json::Value| {
        flight["events"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["name"] == "deployment")
            .map(|e| e["time_s"].as_f64().unwrap())
            .unwrap()
    };
    let apogee = lagged["apogee_time_s"].as_f64().unwrap();
    assert!((opened(&at_once) - apogee).abs() < 1e-9);
    assert!(
        (opened(&lagged) - (apogee + 1.5)).abs() < 1e-9,
        "{}",
        opened(&lagged)
    );
    // Falling 1.5 s first, it lands sooner than under the canopy from apogee.
    assert!(number(&lagged, "landing_time_s") < number(&at_once, "landing_time_s"));
}

#[test]
fn propellant_leaves_with_the_impulse_linearly_or_as_a_hybrids_tank_and_grain() {
    let sandbox = Sandbox::new();
    // 100 N for 3 s: the impulse grows linearly, 3 kg of propellant in 5 kg.
    sandbox.write(
        "h100.eng",
        "H100 38 300 P 3.0 5.0 Test\n0 100\n3 100\n3 0\n",
    );
    let fly = |name: &str, flow: &str| {
        let path = sandbox.write(
            name,
            &format!("[rocket]\ndry_mass_kg = 2.0\ndiameter_m = 0.1\ncd = 0.5\n[motor]\nfile = \"h100.eng\"\n{flow}"),
        );
        let csv = format!("{name}.csv");
        let run = sandbox.run(&[
            "sim",
            path.to_str().unwrap(),
            "--csv",
            &csv,
            "--csv-step",
            "0.25",
        ]);
        assert_eq!(run.code, Some(0), "{}", run.stderr);
        let text = std::fs::read_to_string(sandbox.path(&csv)).unwrap();
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let rows: Vec<(f64, f64)> = reader
            .records()
            .map(|r| {
                let r = r.unwrap();
                (r[0].parse().unwrap(), r[4].parse().unwrap())
            })
            .collect();
        (rows, run.stderr)
    };
    let mass_at = |rows: &[(f64, f64)], t: f64| {
        rows.iter()
            .find(|(time, _)| (time - t).abs() < 1e-9)
            .map(|r| r.1)
            .unwrap_or_else(|| panic!("no row at {t}"))
    };
    // Lift-off mass 7 kg; the engine's clock starts at ignition, as the CSV's.
    let (linear, _) = fly("linear.toml", "mass_flow = \"linear\"\n");
    assert!((mass_at(&linear, 1.5) - (7.0 - 1.5)).abs() < 1e-6);
    let (impulse, _) = fly("impulse.toml", "");
    // Constant thrust: impulse and linear agree.
    assert!((mass_at(&impulse, 1.5) - (7.0 - 1.5)).abs() < 1e-6);
    // The oxidiser (2 kg) empties in 2 s, the grain (1 kg) burns over the 3 s of impulse.
    let (hybrid, _) = fly(
        "hybrid.toml",
        "mass_flow = \"hybrid\"\noxidizer_kg = 2.0\ntank_time_s = 2.0\ngrain_kg = 1.0\n",
    );
    for (t, burned) in [(1.0, 1.0 + 1.0 / 3.0), (2.5, 2.0 + 2.5 / 3.0)] {
        assert!(
            (mass_at(&hybrid, t) - (7.0 - burned)).abs() < 1e-6,
            "t = {t}"
        );
    }
    // Oxidiser and grain that disagree with the file's propellant are warned about, and flown.
    let (off, _) = fly(
        "off.toml",
        "mass_flow = \"hybrid\"\noxidizer_kg = 2.5\ntank_time_s = 2.0\ngrain_kg = 1.0\n",
    );
    // 3.5 kg of propellant now: lift-off at 7.5 kg.
    assert!((mass_at(&off, 0.0) - 7.5).abs() < 1e-9);
    let path = sandbox.path("off.toml");
    let json = sandbox.json(&["sim", path.to_str().unwrap(), "--format", "json"]);
    assert!(
        json["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w["code"] == "propellant_mass_mismatch"),
        "{}",
        json["warnings"]
    );
}

#[test]
fn a_triggered_main_opens_when_every_condition_holds() {
    let sandbox = Sandbox::new();
    // A drogue at apogee (C_D·A = 0.0063 m²: about 11 m/s down) and a main.
    let base = "[rocket]\ndry_mass_kg = 0.05\ndiameter_m = 0.025\ncd = 0.6\n[motor]\nname = \"C6-5\"\n[[recovery]]\nname = \"drogue\"\ncd = 0.8\ndiameter_m = 0.1\ndeploy = \"apogee\"\n[[recovery]]\nname = \"main\"\ncd = 0.8\ndiameter_m = 0.3\n";
    let fly = |name: &str, main: &str| {
        let path = sandbox.write(name, &format!("{base}{main}"));
        sandbox.json(&["sim", path.to_str().unwrap(), "--format", "json"])
    };
    let openings = |flight: &serde_json::Value| -> Vec<(String, f64)> {
        flight["events"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["name"] == "deployment")
            .map(|e| {
                (
                    e["device"].as_str().unwrap_or("").to_string(),
                    e["time_s"].as_f64().unwrap(),
                )
            })
            .collect()
    };
    let altitude = fly(
        "altitude.toml",
        "deploy = \"altitude\"\ndeploy_altitude_m = 100\n",
    );
    let trigger = fly(
        "trigger.toml",
        "deploy = \"trigger\"\nbelow_altitude_m = 100\n",
    );
    let (a, b) = (openings(&altitude), openings(&trigger));
    assert_eq!(a.len(), 2);
    assert_eq!(b.len(), 2);
    assert!((a[1].1 - b[1].1).abs() < 1e-9, "{a:?} {b:?}");
    // Below 100 m and slower than 5 m/s never holds under an 11 m/s drogue: it stays closed.
    let both = fly(
        "both.toml",
        "deploy = \"trigger\"\nbelow_altitude_m = 100\nbelow_descent_speed_mps = 5\n",
    );
    assert_eq!(openings(&both).len(), 1, "{:?}", openings(&both));
    // Slower than 20 m/s holds at once below 100 m: as the altitude rule.
    let loose = fly(
        "loose.toml",
        "deploy = \"trigger\"\nbelow_altitude_m = 100\nbelow_descent_speed_mps = 20\n",
    );
    assert!((openings(&loose)[1].1 - a[1].1).abs() < 1e-9);
}

#[test]
fn a_hold_down_releases_the_rocket_at_its_time_on_a_thrust_that_still_lifts_it() {
    let sandbox = Sandbox::new();
    let base = "[rocket]\ndry_mass_kg = 0.05\ndiameter_m = 0.025\ncd = 0.6\n[motor]\nname = \"C6-5\"\n[launch]\nrail_length_m = 1.0\n";
    let fly = |name: &str, extra: &str| {
        let path = sandbox.write(name, &format!("{base}{extra}"));
        sandbox.run(&["sim", path.to_str().unwrap(), "--format", "json"])
    };
    let free = fly("free.toml", "");
    let held = fly("held.toml", "hold_down_s = 0.25\n");
    let json = |run: &crate::util::Run| -> serde_json::Value {
        serde_json::from_str(&run.stdout).unwrap()
    };
    let (free, held_json) = (json(&free), json(&held));
    assert!(number(&free, "liftoff_time_s") < 0.25);
    assert!((number(&held_json, "liftoff_time_s") - 0.25).abs() < 1e-12);
    // The impulse spent while held (the C6's peak among it) is lost to the flight.
    assert!(number(&held_json, "apogee_m") < number(&free, "apogee_m"));
    // Held past the burn, it never flies: said.
    let late = fly("late.toml", "hold_down_s = 5\n");
    assert_eq!(late.code, Some(1));
    assert!(late.stderr.contains("hold-down"), "{}", late.stderr);
}

#[test]
fn a_payload_released_at_apogee_and_its_booster_both_land_under_their_own_canopies() {
    let sandbox = Sandbox::new();
    let rocket = repo("examples/payload_apogee_h128.toml");
    let flight = sandbox.json(&["sim", &rocket, "--format", "json"]);
    let apogee_s = number(&flight, "apogee_time_s");
    let separation = event(&flight, "stage_separation");
    assert!((separation["time_s"].as_f64().unwrap() - apogee_s).abs() < 1e-6);
    assert_eq!(flight["inputs"]["stages"][0]["separation"], "apogee");
    let booster = &flight["stages"][0];
    assert_eq!(booster["name"], "booster");
    // Both fall from apogee to the ground density (1.225 kg/m³ at sea level in US 1976)
    // and land near their steady speed √(2 m g / (ρ ΣC_D·A)), body and canopy together.
    let area = |cd: f64, diameter_m: f64| cd * std::f64::consts::PI * diameter_m * diameter_m / 4.0;
    let terminal =
        |mass_kg: f64, drag_area_m2: f64| (2.0 * mass_kg * 9.80665 / (1.225 * drag_area_m2)).sqrt();
    let payload_speed = number(&flight, "landing_speed_mps");
    let payload_expected = terminal(0.35, area(1.5, 0.46) + area(0.6, 0.054));
    assert!(
        (payload_speed / payload_expected - 1.0).abs() < 0.005,
        "{payload_speed} vs {payload_expected}"
    );
    let motor = &sandbox.json(&["info", "AeroTech H128W", "--format", "json"])[0];
    let casing_kg = number(motor, "total_mass_kg") - number(motor, "propellant_mass_kg");
    let booster_speed = number(booster, "landing_speed_mps");
    let booster_expected = terminal(0.9 + casing_kg, area(1.5, 0.61) + area(0.5, 0.054));
    assert!(
        (booster_speed / booster_expected - 1.0).abs() < 0.005,
        "{booster_speed} vs {booster_expected}"
    );
    // A 3 m/s west wind drifts each east (to the right of a north heading) for its fall.
    for (drift_m, landing_s) in [
        (
            number(&flight, "crossrange_m"),
            number(&flight, "landing_time_s"),
        ),
        (
            number(booster, "crossrange_m"),
            number(booster, "landing_time_s"),
        ),
    ] {
        let expected = 3.0 * (landing_s - apogee_s);
        assert!(
            (drift_m / expected - 1.0).abs() < 0.01,
            "{drift_m} vs {expected}"
        );
    }
    // The text names both landings.
    let text = sandbox.run(&["sim", &rocket]);
    assert!(text.stdout.contains("stage booster"), "{}", text.stdout);
    assert!(text.stdout.contains("lands at"), "{}", text.stdout);
}

#[test]
fn apogee_separation_is_refused_where_it_cannot_release_a_payload() {
    let sandbox = Sandbox::new();
    let booster = "[[stage]]\nname = \"booster\"\ndry_mass_kg = 0.9\ndiameter_m = 0.054\ncd = 0.5\nSEP\n[stage.motor]\nname = \"AeroTech H128W\"\n[[stage.recovery]]\ndeploy = \"apogee\"\ncd = 1.5\ndiameter_m = 0.6\n";
    let payload =
        "[[stage]]\nname = \"payload\"\ndry_mass_kg = 0.3\ndiameter_m = 0.054\ncd = 0.6\n";
    let cases = [
        (
            format!(
                "{}{payload}",
                booster.replace("SEP", "separation = \"apogee\"\nseparation_delay_s = 1.0")
            ),
            "separation_delay_s counts from burnout",
        ),
        (
            format!(
                "{}{payload}[stage.motor]\nname = \"C6-5\"\n",
                booster.replace("SEP", "separation = \"apogee\"")
            ),
            "the stage above (payload) must have no motor or engine",
        ),
        (
            format!(
                "{}{}",
                booster.replace("SEP", ""),
                payload.replace("cd = 0.6\n", "cd = 0.6\nseparation = \"apogee\"\n")
            ),
            "belongs to the stage just below the top one",
        ),
        (
            format!(
                "{}{payload}",
                booster.replace("SEP", "separation = \"apex\"")
            ),
            "separation = \"apex\": use one of burnout, apogee",
        ),
    ];
    each_refused(&sandbox, "payload", &cases);
}

#[test]
fn a_hybrids_oxidiser_and_grain_sit_at_their_own_cgs_in_an_airframe_by_parts() {
    let sandbox = Sandbox::new();
    // 100 N for 3 s; 3 kg of propellant: 2 kg of oxidiser, 1 kg of grain.
    sandbox.write(
        "h100.eng",
        "H100 38 300 P 3.0 5.0 Test\n0 100\n3 100\n3 0\n",
    );
    let rocket = |name: &str, cgs: &str| {
        let text = format!(
            "[rocket]\nfinish = \"regular_paint\"\n[[part]]\nkind = \"nose\"\nshape = \"ogive\"\nlength_m = 0.2\ndiameter_m = 0.1\nwall_m = 0.002\nmaterial = \"fiberglass\"\n\
             [[part]]\nkind = \"body\"\nlength_m = 1.2\ndiameter_m = 0.1\nwall_m = 0.002\nmaterial = \"fiberglass\"\n\
             [[part]]\nkind = \"fins\"\ncount = 4\nroot_chord_m = 0.15\ntip_chord_m = 0.06\nspan_m = 0.1\nsweep_m = 0.08\nthickness_m = 0.004\nmaterial = \"fiberglass\"\nposition_m = 1.25\n\
             [motor]\nfile = \"h100.eng\"\nmass_flow = \"hybrid\"\noxidizer_kg = 2.0\ntank_time_s = 2.0\ngrain_kg = 1.0\n{cgs}\
             [[recovery]]\ncd = 1.5\ndiameter_m = 1.0\ndeploy = \"apogee\"\n"
        );
        sandbox.write(name, &text).to_str().unwrap().to_string()
    };
    let base = rocket("base.toml", "oxidizer_cg_m = 1.15\ngrain_cg_m = 1.3\n");
    let tank_aft = rocket("tank.toml", "oxidizer_cg_m = 1.25\ngrain_cg_m = 1.3\n");
    let grain_aft = rocket("grain.toml", "oxidizer_cg_m = 1.15\ngrain_cg_m = 1.35\n");
    let aero = |path: &str| sandbox.json(&["aero", path, "--format", "json"]);
    let (a, b, c) = (aero(&base), aero(&tank_aft), aero(&grain_aft));
    let mass_kg = number(&a, "mass_kg");
    // Moving one body by Δ moves the loaded CG by its mass·Δ / M.
    let moved = |other: &serde_json::Value| number(other, "cg_m") - number(&a, "cg_m");
    assert!(
        (moved(&b) - 2.0 * 0.1 / mass_kg).abs() < 1e-12,
        "{}",
        moved(&b)
    );
    assert!(
        (moved(&c) - 1.0 * 0.05 / mass_kg).abs() < 1e-12,
        "{}",
        moved(&c)
    );
    // Spent, neither is there.
    for other in [&b, &c] {
        assert!((number(&other["burnout"], "cg_m") - number(&a["burnout"], "cg_m")).abs() < 1e-12);
    }
    // In flight the margin at lift-off (all propellant aboard) moves by −ΔCG / d.
    let liftoff_cal = |path: &str| {
        let flight = sandbox.json(&["sim", path, "--format", "json"]);
        number(&flight["stability"], "liftoff_cal")
    };
    let shift = liftoff_cal(&tank_aft) - liftoff_cal(&base);
    assert!((shift + 2.0 * 0.1 / mass_kg / 0.1).abs() < 1e-9, "{shift}");
    // The keys belong to a hybrid, and a hybrid takes them in place of propellant_cg_m.
    for (name, cgs, message) in [
        (
            "mixed.toml",
            "propellant_cg_m = 1.2\n",
            "a hybrid takes oxidizer_cg_m and grain_cg_m in place of propellant_cg_m",
        ),
        (
            "solid.toml",
            "",
            "oxidizer_cg_m and grain_cg_m belong to mass_flow = \"hybrid\"",
        ),
    ] {
        let mut path = rocket(name, cgs);
        if name == "solid.toml" {
            let text = std::fs::read_to_string(&path).unwrap().replace(
                "mass_flow = \"hybrid\"\noxidizer_kg = 2.0\ntank_time_s = 2.0\ngrain_kg = 1.0\n",
                "grain_cg_m = 1.3\n",
            );
            path = sandbox.write(name, &text).to_str().unwrap().to_string();
        }
        let run = sandbox.run(&["sim", &path]);
        assert_eq!(run.code, Some(1), "{}", run.stderr);
        assert!(run.stderr.contains(message), "{}", run.stderr);
    }
}
