//! Drag tables from files, weather soundings and flight-log comparison, end to end.

use crate::util::{Sandbox, number, repo};
use serde_json::Value;

/// The L850 rocket without wind (a sounding brings its own), its motor by path.
fn l850_without_wind() -> String {
    let text = std::fs::read_to_string(repo("examples/l850_dual_deploy.toml")).unwrap();
    text.replace("wind_mps = 4.0\n", "")
        .replace(
            "wind_from_deg = 270      # a west wind drifts the rocket east\n",
            "",
        )
        .replace(
            "name = \"AeroTech L850W\"",
            &format!("file = \"{}\"", repo("motors/AeroTech_L850.eng")),
        )
}

#[test]
fn a_one_value_drag_table_flies_exactly_like_that_constant() {
    let sandbox = Sandbox::new();
    let constant = l850_without_wind();
    sandbox.write("constant.toml", &constant);
    // Headerless, and as a RASAero-style export with a header and two angles of attack.
    sandbox.write("drag.csv", "0.3,0.45\n");
    sandbox.write(
        "rasaero.csv",
        "Mach,Alpha,CD,CD Power-Off,CD Power-On\n0.3,0,0.9,0.45,0.40\n0.3,2,0.9,0.6,0.55\n",
    );
    sandbox.write(
        "table.toml",
        &constant.replace("cd = 0.45", "cd_mach_file = \"drag.csv\""),
    );
    sandbox.write(
        "rasaero.toml",
        &constant.replace("cd = 0.45", "cd_mach_file = \"rasaero.csv\""),
    );
    let reference = sandbox.json(&["sim", "constant.toml", "--format", "json"]);
    for file in ["table.toml", "rasaero.toml"] {
        let flight = sandbox.json(&["sim", file, "--format", "json"]);
        for field in ["apogee_m", "max_speed_mps", "max_q_pa", "landing_time_s"] {
            assert_eq!(
                number(&flight, field),
                number(&reference, field),
                "{file} {field}"
            );
        }
    }
    // Power-on drag while burning lowers the drag of the boost: a higher apogee.
    sandbox.write(
        "power_on.toml",
        &constant.replace(
            "cd = 0.45",
            "cd_mach_file = \"rasaero.csv\"\ncd_mach_power_on_file = \"rasaero.csv\"",
        ),
    );
    let powered = sandbox.json(&["sim", "power_on.toml", "--format", "json"]);
    assert!(number(&powered, "apogee_m") > number(&reference, "apogee_m"));
    // A bad row names its line; unsorted and repeated rows are fixed and warned.
    sandbox.write("bad.csv", "0.1,0.5\n0.2,x\n");
    sandbox.write(
        "bad.toml",
        &constant.replace("cd = 0.45", "cd_mach_file = \"bad.csv\""),
    );
    let run = sandbox.run(&["sim", "bad.toml"]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr
            .contains("bad.toml:8:16: cd_mach_file \"bad.csv\": line 2"),
        "{}",
        run.stderr
    );
    sandbox.write("messy.csv", "0.5,0.5\n0.1,0.45\n0.1,0.47\n");
    sandbox.write(
        "messy.toml",
        &constant.replace("cd = 0.45", "cd_mach_file = \"messy.csv\""),
    );
    let messy = sandbox.json(&["sim", "messy.toml", "--format", "json"]);
    let warnings = messy["warnings"].to_string();
    assert!(
        warnings.contains("sorted") && warnings.contains("averaged"),
        "{warnings}"
    );
}

/// US 1976 in the troposphere, from its formulas: T = 288.15 − 6.5 K/km · H,
/// p = 101,325 (T/288.15)^(g0 M/(R* L)), H geopotential.
fn us1976(z: f64) -> (f64, f64) {
    let h = 6_356_766.0 * z / (6_356_766.0 + z);
    let t = 288.15 - 0.0065 * h;
    let exponent = 9.80665 * 0.0289644 / (8.31432 * 0.0065);
    (t, 101_325.0 * (t / 288.15).powf(exponent))
}

#[test]
fn a_us1976_sounding_flies_like_the_us1976_atmosphere() {
    let sandbox = Sandbox::new();
    let plain = l850_without_wind();
    let mut profile = String::from("pressure_hPa,height_m_ASL,temperature_K\n");
    for level in 0..20 {
        let z = f64::from(level) * 200.0;
        let (t, p) = us1976(z);
        profile.push_str(&format!("{:.4},{z},{t:.4}\n", p / 100.0));
    }
    sandbox.write("profile.csv", &profile);
    sandbox.write("plain.toml", &plain);
    sandbox.write(
        "sounding.toml",
        &plain.replace(
            "[environment]\n",
            "[environment]\nsounding = \"profile.csv\"\n",
        ),
    );
    let reference = sandbox.json(&["sim", "plain.toml", "--format", "json"]);
    let flight = sandbox.json(&["sim", "sounding.toml", "--format", "json"]);
    assert_eq!(flight["inputs"]["atmosphere"], "sounding");
    let (a, b) = (number(&flight, "apogee_m"), number(&reference, "apogee_m"));
    assert!((a - b).abs() < 1e-3 * b, "{a} vs {b}");
    // A wind profile drifts the rocket under its canopies: 5 m/s from the west everywhere
    // carries it east by the same amount as the constant wind of the same speed.
    let windy: String = profile
        .lines()
        .enumerate()
        .map(|(i, line)| {
            if i == 0 {
                format!("{line},wind_speed_m_s,wind_from_deg\n")
            } else {
                format!("{line},5.0,270\n")
            }
        })
        .collect();
    sandbox.write("windy.csv", &windy);
    sandbox.write(
        "windy.toml",
        &plain.replace(
            "[environment]\n",
            "[environment]\nsounding = \"windy.csv\"\n",
        ),
    );
    sandbox.write(
        "constant_wind.toml",
        &plain.replace(
            "[environment]\n",
            "[environment]\nwind_mps = 5.0\nwind_from_deg = 270\n",
        ),
    );
    let windy = sandbox.json(&["sim", "windy.toml", "--format", "json"]);
    let constant = sandbox.json(&["sim", "constant_wind.toml", "--format", "json"]);
    let (d1, d2) = (
        number(&windy, "crossrange_m"),
        number(&constant, "crossrange_m"),
    );
    assert!(d2 > 100.0 && (d1 - d2).abs() < 1e-3 * d2, "{d1} vs {d2}");
}

/// `rocket` flown with `--csv flight.csv` in `sandbox`: each row's time, altitude and
/// vertical velocity.
fn flown_rows(sandbox: &Sandbox, rocket: &str) -> Vec<(f64, f64, f64)> {
    let run = sandbox.run(&["sim", rocket, "--csv", "flight.csv"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let mut reader = csv::Reader::from_path(sandbox.path("flight.csv")).unwrap();
    let header = reader.headers().unwrap().clone();
    let column = |name: &str| header.iter().position(|h| h == name).unwrap();
    let (t, h, v) = (
        column("t_s"),
        column("altitude_m"),
        column("vertical_velocity_mps"),
    );
    (reader.records())
        .map(|row| {
            let row = row.unwrap();
            let number = |i: usize| row[i].parse::<f64>().unwrap();
            (number(t), number(h), number(v))
        })
        .collect()
}

#[test]
fn a_log_of_the_simulation_itself_matches_it_in_metres_and_in_feet() {
    let sandbox = Sandbox::new();
    let rocket = repo("examples/alpha_c6.toml");
    let mut feet = String::from("Time (s), Altitude (Ft-AGL)\n");
    for (t, h, _) in flown_rows(&sandbox, &rocket) {
        feet.push_str(&format!("{t},{:.5}\n", h / 0.3048));
    }
    sandbox.write("feet.csv", &feet);
    for log in ["flight.csv", "feet.csv"] {
        let flight = sandbox.json(&[
            "sim",
            &rocket,
            "--format",
            "json",
            "--compare",
            log,
            "--compare-plot",
            &format!("{log}.svg"),
        ]);
        let c = &flight["comparison"];
        assert!(
            number(c, "apogee_difference_percent").abs() < 0.1,
            "{log}: {c}"
        );
        assert!(number(c, "ascent_rms_m") < 0.5, "{log}: {c}");
        assert!(number(c, "compared_points") > 100.0);
        assert!(
            (number(c, "measured_apogee_time_s") - number(&flight, "apogee_time_s")).abs() < 0.05
        );
        let svg = std::fs::read_to_string(sandbox.path(&format!("{log}.svg"))).unwrap();
        assert!(svg.contains("thrust sim") && svg.contains("log ("));
    }
    // The feet were read as feet (by the column's name), and --log-units overrides it.
    let wrong = sandbox.json(&[
        "sim",
        &rocket,
        "--format",
        "json",
        "--compare",
        "feet.csv",
        "--log-units",
        "m",
    ]);
    assert!(number(&wrong["comparison"], "apogee_difference_percent") < -60.0);
}

#[test]
fn the_four_real_flights_come_within_their_measured_apogees() {
    let sandbox = Sandbox::new();
    // (rocket file, log, measured apogee above the pad in m; from each spec.json).
    let flights = [
        (
            "examples/flights/bella-lui-2020/bella-lui.toml",
            Some("examples/flights/bella-lui-2020/bella_lui_flight_data_filtered.csv"),
            458.97,
        ),
        (
            "examples/flights/ndrt-2020/ndrt.toml",
            Some("examples/flights/ndrt-2020/ndrt_2020_flight_data.csv"),
            1316.736,
        ),
        (
            "examples/flights/cavour-2023/cavour.toml",
            Some("examples/flights/cavour-2023/altimeter_cavour.csv"),
            2789.0,
        ),
        ("examples/flights/valetudo-2019/valetudo.toml", None, 860.0),
    ];
    let mut errors = Vec::new();
    for (file, log, measured) in flights {
        let mut args = vec!["sim", file, "--format", "json"];
        let log_path = log.map(repo);
        if let Some(log) = &log_path {
            args.extend(["--compare", log.as_str()]);
        }
        let rocket = repo(file);
        args[1] = rocket.as_str();
        let flight = sandbox.json(&args);
        let apogee = number(&flight, "apogee_m");
        let error = 100.0 * (apogee - measured) / measured;
        assert!(error.abs() < 6.0, "{file}: {apogee} m vs {measured} m");
        errors.push(error.abs());
        if log.is_some() {
            let c = &flight["comparison"];
            assert!(number(c, "compared_points") > 100.0, "{file}: {c}");
            // The log's own peak, and the simulation's within the same 6 %.
            assert!(
                number(c, "apogee_difference_percent").abs() < 6.0,
                "{file}: {c}"
            );
        }
    }
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    assert!(
        mean <= 4.0,
        "mean absolute apogee error {mean:.2} % ({errors:?})"
    );
}

#[test]
fn flights_by_parts_have_rocketpys_barrowman_cp_and_margin() {
    // RocketPy's CP at Mach 0 (its surfaces' C_Nα and CP summed) and lift-off margin, as
    // ../shared/flights/*/spec.json "airframe.checks" records them (RocketPy @ d41dd11e).
    let sandbox = crate::util::Sandbox::new();
    for (file, cp_m, margin_cal) in [
        (
            "bella-lui-2020/bella-lui-parts.toml",
            2.011382666699,
            2.776966165585,
        ),
        (
            "cavour-2023/cavour-parts.toml",
            2.156864575105,
            4.279860429595,
        ),
        ("ndrt-2020/ndrt-parts.toml", 2.438053534463, 4.016381564609),
        (
            "valetudo-2019/valetudo-parts.toml",
            1.460827539185,
            2.951130333277,
        ),
    ] {
        let path = crate::util::repo(&format!("examples/flights/{file}"));
        let aero = sandbox.json(&["aero", &path, "--mach", "0", "--format", "json"]);
        let (cp, margin) = (
            aero["cp_m"].as_f64().unwrap(),
            aero["static_margin_cal"].as_f64().unwrap(),
        );
        assert!(
            (cp - cp_m).abs() < 1e-3,
            "{file}: CP {cp} vs RocketPy {cp_m}"
        );
        assert!(
            (margin - margin_cal).abs() < 0.01,
            "{file}: margin {margin} vs RocketPy {margin_cal}"
        );
    }
}

/// RocketPy's getting-started Calisto, flown by RocketPy 1.13's 6-DOF model on the inputs of
/// `examples/calisto/calisto.toml` (its numbers written by `scripts/peer-rocketpy.sh` into
/// `examples/calisto/rocketpy.json`).
#[test]
fn calisto_flies_as_rocketpy_6dof_flies_it() {
    let sandbox = Sandbox::new();
    let rocket = repo("examples/calisto/calisto.toml");
    let peer: Value = serde_json::from_str(
        &std::fs::read_to_string(repo("examples/calisto/rocketpy.json")).unwrap(),
    )
    .unwrap();
    let flight = sandbox.json(&["sim", &rocket, "--format", "json"]);
    assert_eq!(flight["inputs"]["flight_model"], "6dof");
    for (field, tolerance) in [
        ("apogee_m", 0.01),
        ("apogee_time_s", 0.02),
        ("max_speed_mps", 0.02),
        ("rail_exit_speed_mps", 0.02),
    ] {
        let (ours, theirs) = (number(&flight, field), number(&peer, field));
        assert!(
            (ours - theirs).abs() <= tolerance * theirs,
            "{field}: thrust {ours}, RocketPy {theirs}"
        );
    }
    let aero = sandbox.json(&["aero", &rocket, "--mach", "0", "--format", "json"]);
    let margin = number(&aero, "static_margin_cal");
    let theirs = number(&peer, "static_margin_liftoff_cal");
    assert!(
        (margin - theirs).abs() <= 0.1,
        "margin {margin} cal, RocketPy {theirs} cal"
    );
}

/// The four real flights flown as rigid bodies with their airframes and the teams' drag,
/// against the measured apogees of `../shared/flights/README.md`.
#[test]
fn real_flights_in_6dof_land_near_their_measured_apogees() {
    let sandbox = Sandbox::new();
    let mut errors = Vec::new();
    for (file, measured_m) in [
        ("bella-lui-2020/bella-lui-6dof.toml", 458.97),
        ("cavour-2023/cavour-6dof.toml", 2789.0),
        ("ndrt-2020/ndrt-6dof.toml", 1316.74),
        ("valetudo-2019/valetudo-6dof.toml", 860.0),
    ] {
        let flight = sandbox.json(&[
            "sim",
            &repo(&format!("examples/flights/{file}")),
            "--format",
            "json",
        ]);
        assert_eq!(flight["inputs"]["flight_model"], "6dof", "{file}");
        let error = (number(&flight, "apogee_m") - measured_m) / measured_m;
        if file.starts_with("ndrt") {
            // The flight whose wind a point mass cannot fly (it comes out 23 % low in 3-DOF).
            assert!(error.abs() <= 0.03, "NDRT: {:+.2} %", 100.0 * error);
        }
        errors.push(error.abs());
    }
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    assert!(
        mean <= 0.03,
        "mean absolute error {:.2} % ({errors:?})",
        100.0 * mean
    );
}

/// A rocket on a motor given by `motor_table` (the `[motor]` lines), as JSON.
fn fly_on(sandbox: &Sandbox, name: &str, motor_table: &str) -> Value {
    let rocket = sandbox.write(
        name,
        &format!(
            "[rocket]\ndry_mass_kg = 0.05\ndiameter_m = 0.025\ncd = 0.6\n[motor]\n{motor_table}"
        ),
    );
    sandbox.json(&["sim", rocket.to_str().unwrap(), "--format", "json"])
}

#[test]
fn a_csv_curve_flies_by_its_content_with_masses_from_the_rocket_file() {
    let sandbox = Sandbox::new();
    // The same curve as a RASP file and as a CSV file misnamed .eng.
    sandbox.write(
        "curve.eng",
        "T10 18 70 P 0.0108 0.0231 Test\n0.1 12\n0.5 6\n1.6 4.5\n1.7 0\n",
    );
    sandbox.write("static_fire.eng", "0.1,12\n0.5,6\n1.6,4.5\n1.7,0\n");
    sandbox.write("bare.txt", "0.1 12\n0.5 6\n1.6 4.5\n1.7 0\n");
    let reference = fly_on(&sandbox, "eng.toml", "file = \"curve.eng\"\n");
    let masses = "propellant_mass_kg = 0.0108\ntotal_mass_kg = 0.0231\n";
    // A RASP file whose name says .rse reads as what `format` says, not as its name says.
    sandbox.write(
        "misnamed.rse",
        "T10 18 70 P 0.0108 0.0231 Test\n0.1 12\n0.5 6\n1.6 4.5\n1.7 0\n",
    );
    let forced = fly_on(
        &sandbox,
        "forced.toml",
        "file = \"misnamed.rse\"\nformat = \"eng\"\n",
    );
    assert_eq!(number(&forced, "apogee_m"), number(&reference, "apogee_m"));
    for motor in [
        format!("file = \"static_fire.eng\"\n{masses}"),
        format!("file = \"bare.txt\"\nformat = \"csv\"\n{masses}"),
    ] {
        let flight = fly_on(&sandbox, "csv.toml", &motor);
        for field in ["apogee_m", "max_speed_mps", "burnout_time_s"] {
            let (ours, theirs) = (number(&flight, field), number(&reference, field));
            assert!(
                (ours - theirs).abs() <= 1e-9 * theirs,
                "{field}: {ours} vs {theirs}"
            );
        }
        // The file's name stands in for the designation it does not carry.
        assert!(
            flight["inputs"]["motor"]["designation"]
                .as_str()
                .is_some_and(|d| d == "static_fire" || d == "bare"),
            "{}",
            flight["inputs"]["motor"]
        );
    }
    // Without its masses: said, with the keys to give.
    let rocket = sandbox.write(
        "no_masses.toml",
        "[rocket]\ndry_mass_kg = 0.05\ndiameter_m = 0.025\ncd = 0.6\n[motor]\nfile = \"static_fire.eng\"\n",
    );
    let run = sandbox.run(&["sim", rocket.to_str().unwrap()]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr.contains("a CSV curve") && run.stderr.contains("propellant_mass_kg"),
        "{}",
        run.stderr
    );
    // On the command line: info reads it without flags, --input-format forces a reader.
    let path = |name: &str| sandbox.path(name).display().to_string();
    let info = sandbox.json(&["info", &path("static_fire.eng"), "--format", "json"]);
    let eng = sandbox.json(&["info", &path("curve.eng"), "--format", "json"]);
    // ½·0.1·12 (the ramp from (0, 0)) + ½·0.4·18 + ½·1.1·10.5 + ½·0.1·4.5 = 10.2 N·s.
    assert!((number(&info[0], "total_impulse_ns") - 10.2).abs() < 1e-9);
    assert!((number(&eng[0], "total_impulse_ns") - 10.2).abs() < 1e-9);
    let forced = sandbox.json(&[
        "info",
        &path("bare.txt"),
        "--input-format",
        "csv",
        "--designation",
        "T10",
        "--format",
        "json",
    ]);
    assert_eq!(forced[0]["designation"], "T10");
    assert!(
        (number(&forced[0], "total_impulse_ns") - number(&info[0], "total_impulse_ns")).abs()
            < 1e-12
    );
}

#[test]
fn curve_edits_fly_as_the_curves_they_describe_written_by_hand() {
    let sandbox = Sandbox::new();
    sandbox.write(
        "late.eng",
        "T10 18 70 P 0.0108 0.0231 Test\n0.1 12\n0.5 6\n1.6 4.5\n1.7 0\n",
    );
    // clip_time_s = 1.0: 6 + (4.5 - 6)·0.5/1.1 = 5.318181… N at 1.0 s, then nothing.
    let at_clip = 6.0 + (4.5 - 6.0) * 0.5 / 1.1;
    sandbox.write(
        "clipped.eng",
        &format!("T10 18 70 P 0.0108 0.0231 Test\n0.1 12\n0.5 6\n1.0 {at_clip}\n1.0 0\n"),
    );
    // hold_until_first_point: no thrust until 0.1 s, then a step.
    sandbox.write(
        "held.eng",
        "T10 18 70 P 0.0108 0.0231 Test\n0 0\n0.1 0\n0.1 12\n0.5 6\n1.6 4.5\n1.7 0\n",
    );
    for (edit, by_hand) in [
        ("clip_time_s = 1.0\n", "clipped.eng"),
        ("hold_until_first_point = true\n", "held.eng"),
    ] {
        let edited = fly_on(
            &sandbox,
            "edited.toml",
            &format!("file = \"late.eng\"\n{edit}"),
        );
        let reference = fly_on(&sandbox, "hand.toml", &format!("file = \"{by_hand}\"\n"));
        for field in ["apogee_m", "max_speed_mps", "apogee_time_s"] {
            let (ours, theirs) = (number(&edited, field), number(&reference, field));
            assert!(
                (ours - theirs).abs() <= 1e-9 * theirs,
                "{edit}{field}: {ours} vs {theirs}"
            );
        }
        let notes: Vec<&Value> = edited["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|w| w["code"] == "curve_modified")
            .collect();
        assert_eq!(notes.len(), 1, "{edit}: {:?}", edited["warnings"]);
        assert!(notes[0]["message"].as_str().unwrap().contains("impulse"));
    }
}

#[test]
fn a_drag_table_by_air_brake_deployment_flies_the_level_chosen_and_is_refused_without_one() {
    let sandbox = Sandbox::new();
    let constant = l850_without_wind();
    // Closed brakes 0.45, open 0.9, at two Mach numbers.
    sandbox.write(
        "brakes.csv",
        "Mach,Deployment_Level,CD\n0.1,0,0.45\n0.1,1,0.9\n1.5,0,0.45\n1.5,1,0.9\n",
    );
    let table = sandbox.write(
        "brakes.toml",
        &constant.replace("cd = 0.45", "cd_mach_file = \"brakes.csv\""),
    );
    let run = sandbox.run(&["sim", table.to_str().unwrap()]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr.contains("deployment_level") && run.stderr.contains("[0.0, 1.0]"),
        "{}",
        run.stderr
    );
    for (level, cd) in [(0.0, "0.45"), (1.0, "0.9")] {
        let chosen = sandbox.write(
            "chosen.toml",
            &constant.replace(
                "cd = 0.45",
                &format!("cd_mach_file = \"brakes.csv\"\ndeployment_level = {level}"),
            ),
        );
        let reference = sandbox.write(
            "reference.toml",
            &constant.replace("cd = 0.45", &format!("cd = {cd}")),
        );
        let (a, b) = (
            sandbox.json(&["sim", chosen.to_str().unwrap(), "--format", "json"]),
            sandbox.json(&["sim", reference.to_str().unwrap(), "--format", "json"]),
        );
        let (x, y) = (number(&a, "apogee_m"), number(&b, "apogee_m"));
        assert!((x - y).abs() <= 1e-9 * y, "level {level}: {x} vs {y}");
    }
}

/// An altimeter log as Altus Metrum writes one: altitude above sea level, a speed column that
/// is mostly empty, and a one-sample glitch.
#[test]
fn a_log_above_sea_level_with_an_empty_speed_and_a_glitch_is_read_as_the_flight_was() {
    let sandbox = Sandbox::new();
    let site = 1400.0;
    let rocket = sandbox.write(
        "high.toml",
        &std::fs::read_to_string(repo("examples/alpha_c6.toml"))
            .unwrap()
            .replace(
                "[launch]\n",
                &format!("[launch]\nsite_altitude_m = {site}\n"),
            ),
    );
    let rocket = rocket.to_str().unwrap();
    let run = sandbox.run(&["sim", rocket, "--csv", "flight.csv"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let text = std::fs::read_to_string(sandbox.path("flight.csv")).unwrap();
    let mut reader = csv::Reader::from_reader(text.as_bytes());
    let (mut clean, mut altus) = (
        String::from("time,altitude\n"),
        String::from("time,altitude,speed\n"),
    );
    for (i, row) in reader.records().enumerate() {
        let row = row.unwrap();
        let (t, h): (f64, f64) = (row[0].parse().unwrap(), row[1].parse().unwrap());
        clean.push_str(&format!("{t},{h}\n"));
        // One sample in the climb reads 10,700 m; the speed column holds a number on every
        // tenth row only.
        let logged = if i == 40 { 10_700.0 } else { h + site };
        let speed = if i % 10 == 0 {
            row[2].to_string()
        } else {
            "NaN".into()
        };
        altus.push_str(&format!("{t},{logged},{speed}\n"));
    }
    sandbox.write("clean.csv", &clean);
    sandbox.write("altus.csv", &altus);
    let compare = |log: &str| sandbox.json(&["sim", rocket, "--format", "json", "--compare", log]);
    let (reference, read) = (compare("clean.csv"), compare("altus.csv"));
    let (a, b) = (&read["comparison"], &reference["comparison"]);
    for field in ["measured_apogee_m", "measured_apogee_time_s"] {
        assert!(
            (number(a, field) - number(b, field)).abs() < 1e-6,
            "{field}: {a} vs {b}"
        );
    }
    // The glitch's sample now holds its neighbours' median, a few centimetres off the climb.
    assert!(
        (number(a, "ascent_rms_m") - number(b, "ascent_rms_m")).abs() < 0.05,
        "{a}"
    );
    assert!(a["measured_max_speed_mps"].is_null(), "{a}");
    let codes: Vec<&str> = read["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|w| w["code"].as_str())
        .filter(|c| c.starts_with("log_"))
        .collect();
    assert_eq!(
        codes,
        [
            "log_column_skipped",
            "log_altitude_asl",
            "log_glitches_removed"
        ],
        "{}",
        read["warnings"]
    );
}

#[test]
fn a_static_fire_curves_negative_tail_is_clamped_when_asked_and_refused_otherwise() {
    let sandbox = Sandbox::new();
    sandbox.write(
        "drift.csv",
        "time,thrust\n0.1,20\n1.0,20\n1.1,-0.5\n1.2,-0.3\n",
    );
    sandbox.write(
        "zeros.eng",
        "T20 18 70 P 0.0108 0.0231 Test\n0.1 20\n1.0 20\n1.1 0\n1.2 0\n",
    );
    let masses = "propellant_mass_kg = 0.0108\ntotal_mass_kg = 0.0231\n";
    let rocket = sandbox.write(
        "refused.toml",
        &format!("[rocket]\ndry_mass_kg = 0.05\ndiameter_m = 0.025\ncd = 0.6\n[motor]\nfile = \"drift.csv\"\n{masses}"),
    );
    let run = sandbox.run(&["sim", rocket.to_str().unwrap()]);
    assert_eq!(run.code, Some(1));
    assert!(run.stderr.contains("negative"), "{}", run.stderr);
    let clamped = fly_on(
        &sandbox,
        "clamped.toml",
        &format!("file = \"drift.csv\"\n{masses}clamp_negative = true\n"),
    );
    let by_hand = fly_on(&sandbox, "zeros.toml", "file = \"zeros.eng\"\n");
    let (a, b) = (number(&clamped, "apogee_m"), number(&by_hand, "apogee_m"));
    assert!((a - b).abs() <= 1e-9 * b, "{a} vs {b}");
    // ½·0.1·(20 − 0.5) → ½·0.1·20 and ½·0.1·(−0.8) → 0: +0.065 N·s.
    let note = clamped["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|w| w["code"] == "curve_modified")
        .map(|w| w["message"].as_str().unwrap().to_string())
        .unwrap();
    assert!(
        note.contains("2 negative thrusts") && note.contains("+0.065 N·s"),
        "{note}"
    );
    // The same static fire as .eng and .rse files: refused with a pointer to the option,
    // clamped when asked, and then the flight of the zeros by hand.
    sandbox.write(
        "drift.eng",
        "T20 18 70 P 0.0108 0.0231 Test\n0.1 20\n1.0 20\n1.1 -0.5\n1.2 -0.3\n",
    );
    sandbox.write(
        "drift.rse",
        "<engine-database><engine-list>\n<engine code=\"T20\" mfg=\"Test\" dia=\"18\" len=\"70\" delays=\"P\" propWt=\"10.8\" initWt=\"23.1\">\n<data>\n<eng-data t=\"0.1\" f=\"20\"/>\n<eng-data t=\"1.0\" f=\"20\"/>\n<eng-data t=\"1.1\" f=\"-0.5\"/>\n<eng-data t=\"1.2\" f=\"-0.3\"/>\n</data></engine>\n</engine-list></engine-database>\n",
    );
    for file in ["drift.eng", "drift.rse"] {
        let refused = sandbox.run(&["info", &sandbox.path(file).display().to_string()]);
        assert_eq!(refused.code, Some(1), "{file}");
        assert!(
            refused.stderr.contains("--clamp-negative"),
            "{}",
            refused.stderr
        );
        let path = sandbox.path(file).display().to_string();
        let info = &sandbox.json(&["info", &path, "--clamp-negative", "--format", "json"])[0];
        // The clamped trapezoids: ½·0.1·20 + 0.9·20 + ½·0.1·20 = 20 N·s.
        assert!(
            (number(info, "total_impulse_ns") - 20.0).abs() < 1e-9,
            "{info}"
        );
        let flown = fly_on(
            &sandbox,
            &format!("{file}.toml"),
            &format!("file = \"{file}\"\nclamp_negative = true\n"),
        );
        let apogee = number(&flown, "apogee_m");
        assert!((apogee - b).abs() <= 1e-9 * b, "{file}: {apogee} vs {b}");
    }
    // Imported with the option, the library keeps the curve as read, which reads plainly.
    let library = sandbox.library();
    let eng = sandbox.path("drift.eng").display().to_string();
    let import = sandbox.run(&[
        "import",
        &eng,
        "--clamp-negative",
        "--library",
        library.to_str().unwrap(),
    ]);
    assert_eq!(import.code, Some(0), "{}", import.stderr);
    let kept = library.join("Test_T20.eng");
    let motor = &sandbox.json(&["info", kept.to_str().unwrap(), "--format", "json"])[0];
    assert!(
        (number(motor, "total_impulse_ns") - 20.0).abs() < 1e-9,
        "{motor}"
    );
}

#[test]
fn an_implausible_log_is_warned_about() {
    // The Alpha's own flight as its altimeter would log it, in feet, and in feet under a
    // header that says nothing of the unit (so read as metres); a speed column in the
    // wrong unit.
    let sandbox = Sandbox::new();
    let rocket = repo("examples/alpha_c6.toml");
    let (mut feet, mut bare, mut fast) = (
        String::from("time_s,altitude_ft\n"),
        String::from("time_s,altitude\n"),
        String::from("time_s,altitude_m,speed_mps\n"),
    );
    for (t, h, v) in flown_rows(&sandbox, &rocket) {
        feet.push_str(&format!("{t},{}\n", h / 0.3048));
        bare.push_str(&format!("{t},{}\n", h / 0.3048));
        // A speed in knots·10 under a m/s header: far above what the altitude climbs.
        fast.push_str(&format!("{t},{h},{}\n", v * 19.4));
    }
    let implausible = |log: &str, body: &str| -> Vec<String> {
        sandbox.write(log, body);
        let flight = sandbox.json(&["sim", &rocket, "--format", "json", "--compare", log]);
        flight["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|w| w["code"] == "implausible_input")
            .map(|w| w["message"].as_str().unwrap().to_string())
            .collect()
    };
    assert!(
        implausible("feet.csv", &feet).is_empty(),
        "a log in feet that says so"
    );
    let found = implausible("bare.csv", &bare);
    assert_eq!(found.len(), 1, "{found:?}");
    assert!(
        found[0].contains("looks like feet read as metres"),
        "{found:?}"
    );
    let found = implausible("fast.csv", &fast);
    assert!(
        found.iter().any(|m| m.contains("speed peaks at")),
        "{found:?}"
    );
}
