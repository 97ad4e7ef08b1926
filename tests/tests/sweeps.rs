//! `thrust guide` and `thrust mc` end to end: the guide against single `thrust sim` runs,
//! Monte Carlo reproducibility, zero spreads, and the sampled inputs' distributions.

use crate::util::{Sandbox, number, repo};
use serde_json::Value;

#[test]
fn the_guide_equals_single_sim_runs_motor_by_motor() {
    let sandbox = Sandbox::new();
    let rows = sandbox.json(&["guide", &repo("examples/alpha_a8.toml"), "--format", "json"]);
    let rows = rows.as_array().unwrap();
    // Every bundled 18 mm motor, ranked by apogee.
    assert!(rows.len() >= 6, "{}", rows.len());
    let apogees: Vec<f64> = rows.iter().map(|r| number(r, "apogee_m")).collect();
    assert!(apogees.windows(2).all(|w| w[0] >= w[1]));
    for row in rows {
        for field in [
            "motor",
            "apogee_m",
            "max_speed_mps",
            "max_acceleration_mps2",
            "rail_exit_speed_mps",
            "thrust_to_weight",
            "optimal_delay_s",
            "best_delay_s",
            "delay_error_s",
            "verdict",
            "reasons",
        ] {
            assert!(row.get(field).is_some(), "{field} missing in {row}");
        }
        let motor = row["motor"].as_str().unwrap();
        let best = number(row, "best_delay_s");
        let flight = sandbox.json(&[
            "sim",
            &repo("examples/alpha_a8.toml"),
            "--motor",
            &format!("{motor}-{best}"),
            "--format",
            "json",
        ]);
        for field in [
            "apogee_m",
            "max_speed_mps",
            "max_acceleration_mps2",
            "rail_exit_speed_mps",
        ] {
            let (guide, sim) = (number(row, field), number(&flight, field));
            assert!(
                (guide - sim).abs() <= 1e-12 * sim.abs(),
                "{motor} {field}: guide {guide} vs sim {sim}"
            );
        }
        // T/W by hand: average thrust over lift-off weight.
        let info = sandbox.json(&["info", motor, "--format", "json"]);
        let average = number(&info[0], "average_thrust_n");
        let mass = 0.034 + number(&info[0], "total_mass_kg");
        let tw = average / (mass * 9.80665);
        assert!((number(row, "thrust_to_weight") - tw).abs() < 1e-9 * tw);
        // The delay error is the best delay less the optimum; a late delay leaves the
        // optimum exactly as the single run finds it.
        let optimal = number(row, "optimal_delay_s");
        assert!((number(row, "delay_error_s") - (best - optimal)).abs() < 1e-12);
        if best >= optimal {
            assert!((number(&flight, "optimal_delay_s") - optimal).abs() < 1e-12);
        }
        let verdict = row["verdict"].as_str().unwrap();
        let reasons = row["reasons"].as_array().unwrap();
        assert_eq!(verdict == "good", reasons.is_empty(), "{row}");
    }
}

#[test]
fn the_guide_replaces_a_staged_rockets_booster_or_sustainer_as_sim_flies_it() {
    let sandbox = Sandbox::new();
    let example = std::fs::read_to_string(repo("examples/two_stage_c6.toml")).unwrap();
    // The stack's masses (examples/two_stage_c6.toml): booster 25 g, sustainer 40 g, and the
    // sustainer's C6 loaded (23.1 g).
    let (booster_kg, sustainer_kg, c6_kg) = (0.025, 0.04, 0.0231);
    for (stage, file_motor) in [("booster", "C6-0"), ("sustainer", "C6-7")] {
        let rows = sandbox.json(&[
            "guide",
            &repo("examples/two_stage_c6.toml"),
            "--stage",
            stage,
            "--format",
            "json",
        ]);
        let rows = rows.as_array().unwrap();
        assert!(rows.len() >= 6, "{stage}: {}", rows.len());
        for row in rows {
            assert_eq!(row["stage"], stage, "{row}");
            let motor = row["motor"].as_str().unwrap();
            // The same rocket file with this motor in the stage, flown by thrust sim: the
            // sustainer with the guide's best delay, the booster with no delay at all (the
            // sustainer keeps its C6-7).
            let name = match (stage, row["best_delay_s"].as_f64()) {
                ("sustainer", Some(best)) => format!("{motor}-{best}"),
                _ => motor.to_string(),
            };
            let mut edited = example.replacen(
                &format!("name = \"{file_motor}\""),
                &format!("name = \"{name}\""),
                1,
            );
            if stage == "sustainer" && row["best_delay_s"].is_null() {
                edited = edited.replacen("deploy = \"ejection\"", "deploy = \"apogee\"", 1);
            }
            let rocket = sandbox.write("edited.toml", &edited);
            let flight = sandbox.json(&["sim", rocket.to_str().unwrap(), "--format", "json"]);
            for field in ["apogee_m", "max_speed_mps", "rail_exit_speed_mps"] {
                let (guide, sim) = (number(row, field), number(&flight, field));
                assert!(
                    (guide - sim).abs() <= 1e-9 * sim.abs(),
                    "{stage} {motor} {field}: guide {guide} vs sim {sim}"
                );
            }
            // T/W by hand: the booster lifts the whole stack, the sustainer itself.
            let info = sandbox.json(&["info", motor, "--format", "json"]);
            let motor_kg = number(&info[0], "total_mass_kg");
            let lifted_kg = match stage {
                "booster" => booster_kg + motor_kg + sustainer_kg + c6_kg,
                _ => sustainer_kg + motor_kg,
            };
            let tw = number(&info[0], "average_thrust_n") / (lifted_kg * 9.80665);
            assert!(
                (number(row, "thrust_to_weight") - tw).abs() < 1e-9 * tw,
                "{stage} {motor}: T/W {} vs {tw}",
                row["thrust_to_weight"]
            );
            if stage == "booster" {
                // The delay judged is the sustainer's own 7 s against this flight's optimum.
                assert_eq!(row["best_delay_s"].as_f64(), Some(7.0), "{row}");
            }
        }
    }
    let run = sandbox.run(&[
        "guide",
        &repo("examples/two_stage_c6.toml"),
        "--stage",
        "upper",
    ]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr.contains("no such stage") && run.stderr.contains("booster, sustainer"),
        "{}",
        run.stderr
    );
}

#[test]
fn the_guide_filters_by_class_and_counts_bad_files() {
    let sandbox = Sandbox::new();
    let library = sandbox.path("motors");
    std::fs::create_dir_all(library.join("sub")).unwrap();
    std::fs::copy(
        repo("motors/Estes_C6_1.eng"),
        library.join("sub/copy_of_c6.eng"),
    )
    .unwrap();
    std::fs::write(library.join("broken.eng"), "this is not a motor file\n").unwrap();
    let run = sandbox.run(&[
        "guide",
        &repo("examples/alpha_a8.toml"),
        "--library",
        library.to_str().unwrap(),
        "--class",
        "C..D",
        "--format",
        "json",
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(run.stderr.contains("1 files skipped"), "{}", run.stderr);
    let rows: Value = serde_json::from_str(&run.stdout).unwrap();
    let rows = rows.as_array().unwrap();
    assert!(rows.iter().all(|r| {
        let class = r["impulse_class"].as_str().unwrap();
        class == "C" || class == "D"
    }));
    // The bundled C6 and its copy in a sub-folder of the library: one row, both sources.
    let c6: Vec<&Value> = rows
        .iter()
        .filter(|r| r["motor"].as_str().unwrap().ends_with("C6"))
        .collect();
    assert_eq!(c6.len(), 1);
    let sources = c6[0]["source"].as_str().unwrap();
    assert!(
        sources.starts_with("bundled:Estes_C6_1.eng, ") && sources.ends_with("copy_of_c6.eng"),
        "{sources}"
    );
    for format in ["text", "csv", "html"] {
        let run = sandbox.run(&["guide", &repo("examples/alpha_a8.toml"), "--format", format]);
        assert_eq!(run.code, Some(0));
        assert!(run.stdout.contains("Estes A8"), "{format}");
    }
}

fn mc_json(sandbox: &Sandbox, file: &str, extra: &[&str]) -> (String, Value) {
    let mut args = vec!["mc", file, "--format", "json"];
    args.extend_from_slice(extra);
    let run = sandbox.run(&args);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let value = serde_json::from_str(&run.stdout).unwrap();
    (run.stdout, value)
}

#[test]
fn monte_carlo_is_the_same_on_one_thread_and_two() {
    let sandbox = Sandbox::new();
    let file = repo("examples/alpha_a8_dispersion.toml");
    let (one, value) = mc_json(
        &sandbox,
        &file,
        &["--samples", "3000", "--seed", "42", "--threads", "1"],
    );
    let (two, _) = mc_json(
        &sandbox,
        &file,
        &["--samples", "3000", "--seed", "42", "--threads", "2"],
    );
    assert_eq!(one, two);
    let (other, _) = mc_json(&sandbox, &file, &["--samples", "3000", "--seed", "43"]);
    assert_ne!(one, other);
    assert_eq!(value["samples"], 3000);
    assert_eq!(value["seed"], 42);
    for key in [
        "apogee_m",
        "max_speed_mps",
        "landing_distance_m",
        "landing_speed_mps",
    ] {
        let s = &value[key];
        for field in ["mean", "std", "min", "p05", "p50", "p95", "max"] {
            assert!(s[field].as_f64().is_some(), "{key}.{field}");
        }
        assert!(number(s, "min") <= number(s, "p05"));
        assert!(number(s, "p05") <= number(s, "p50"));
        assert!(number(s, "p50") <= number(s, "p95"));
        assert!(number(s, "p95") <= number(s, "max"));
    }
}

#[test]
fn with_every_spread_zero_every_sample_is_the_nominal_flight() {
    let sandbox = Sandbox::new();
    // A rocket with a C_D, and one described by its parts (flown recorded by sim for its
    // margins, unrecorded by mc: the same flight).
    for base in [
        "examples/alpha_a8_dispersion.toml",
        "examples/alpha_parts_c6.toml",
    ] {
        let text = std::fs::read_to_string(repo(base)).unwrap();
        let start = text.find("[dispersion]").unwrap_or(text.len());
        let mut zero = text[..start].to_string();
        zero.push_str("\n[dispersion]\n");
        for key in [
            "dry_mass_kg",
            "cd",
            "total_impulse_percent",
            "rail_angle_deg",
            "wind_mps",
            "wind_from_deg",
        ] {
            zero.push_str(&format!("{key} = {{ normal = 0.0 }}\n"));
        }
        zero.push_str("delay_s = { uniform = 0.0 }\n");
        sandbox.write("zero.toml", &zero);
        let (_, mc) = mc_json(&sandbox, "zero.toml", &["--samples", "200"]);
        let flight = sandbox.json(&["sim", "zero.toml", "--format", "json"]);
        for key in [
            "apogee_m",
            "max_speed_mps",
            "landing_distance_m",
            "landing_speed_mps",
        ] {
            // Bit for bit the run's own nominal flight (Monte Carlo's integration settings)...
            let nominal = number(&mc["nominal"], key);
            assert_eq!(number(&mc[key], "min"), nominal, "{base} {key}");
            assert_eq!(number(&mc[key], "max"), nominal, "{base} {key}");
            assert_eq!(number(&mc[key], "std"), 0.0, "{base} {key}");
            // ...and `sim`'s flight (rtol 1e-8, the descent stepped) to the 0.1 % Monte Carlo
            // promises.
            let simulated = number(&flight, key);
            assert!(
                (nominal - simulated).abs() < 1e-3 * simulated.abs().max(1.0),
                "{base} {key}: mc nominal {nominal}, sim {simulated}"
            );
        }
    }
}

#[test]
fn sampled_inputs_follow_their_declared_distributions() {
    let sandbox = Sandbox::new();
    let n = 4000.0f64;
    let (_, mc) = mc_json(
        &sandbox,
        &repo("examples/alpha_a8_dispersion.toml"),
        &["--samples", "4000", "--seed", "7"],
    );
    let inputs = mc["inputs"].as_object().unwrap();
    assert_eq!(inputs.len(), 7);
    for (name, input) in inputs {
        let sd = number(input, "sd");
        let (mean, std) = (number(input, "sampled_mean"), number(input, "sampled_std"));
        let nominal = number(input, "nominal");
        // Standard errors: of the mean σ/√n; of the standard deviation σ·√((κ − 1)/(4n)),
        // kurtosis κ = 3 (normal) or 1.8 (uniform).
        let kurtosis = if input["distribution"] == "uniform" {
            1.8
        } else {
            3.0
        };
        let mean_error = sd / n.sqrt();
        let std_error = sd * ((kurtosis - 1.0) / (4.0 * n)).sqrt();
        assert!(
            (mean - nominal).abs() < 4.0 * mean_error,
            "{name}: mean {mean} vs {nominal}"
        );
        assert!(
            (std - sd).abs() < 4.0 * std_error,
            "{name}: sd {std} vs {sd}"
        );
    }
    let uniform = &inputs["delay_s"];
    assert_eq!(uniform["distribution"], "uniform");
    assert!((number(uniform, "sd") - 0.5 / 3.0f64.sqrt()).abs() < 1e-15);
}

#[test]
fn until_ci_stops_when_the_mean_apogee_is_known_well_enough() {
    let sandbox = Sandbox::new();
    let (_, mc) = mc_json(
        &sandbox,
        &repo("examples/alpha_a8_dispersion.toml"),
        &[
            "--samples",
            "1000000",
            "--until-ci",
            "0.4",
            "--plot",
            "mc.svg",
        ],
    );
    let samples = mc["samples"].as_u64().unwrap();
    assert!(samples < 1_000_000 && samples % 1000 == 0, "{samples}");
    assert_eq!(mc["stopped_by"], "until_ci");
    let half = number(&mc, "apogee_ci95_half_width_m");
    assert!(half < 0.4);
    // 1.96 s/√n from the reported standard deviation.
    let expected = 1.96 * number(&mc["apogee_m"], "std") / (samples as f64).sqrt();
    assert!((half - expected).abs() < 1e-9 * expected);
    let svg = std::fs::read_to_string(sandbox.path("mc.svg")).unwrap();
    assert!(svg.contains("apogee (m)") && svg.contains("east of the pad (m)"));
    // A dot for each landing, and one in the legend.
    assert_eq!(svg.matches("<circle").count() as u64, samples + 1);
}

#[test]
fn monte_carlo_flies_a_staged_rocket_the_same_on_any_thread_count() {
    let sandbox = Sandbox::new();
    let file = repo("examples/two_stage_c6.toml");
    let (one, value) = mc_json(&sandbox, &file, &["--samples", "300", "--threads", "1"]);
    let (two, _) = mc_json(&sandbox, &file, &["--samples", "300", "--threads", "2"]);
    assert_eq!(one, two);
    assert_eq!(value["failed"], 0);
    // Each stage draws its own spreads: the apogee varies, about the nominal flight.
    let apogee = &value["apogee_m"];
    let nominal = value["nominal"]["apogee_m"].as_f64().unwrap();
    let (mean, std) = (
        apogee["mean"].as_f64().unwrap(),
        apogee["std"].as_f64().unwrap(),
    );
    assert!(std > 5.0 && (mean - nominal).abs() < 3.0 * std, "{apogee}");
    // The booster's landings are reported beside the sustainer's.
    assert_eq!(value["stages"][0]["name"], "booster");
    assert!(
        value["stages"][0]["landing_speed_mps"]["mean"]
            .as_f64()
            .unwrap()
            > 0.0
    );
}

/// examples/two_stage_c6.toml with no `[dispersion]` and a sustainer lit 1 s after
/// separation, for the spreads of one stage.
fn two_stage_with(sustainer_spreads: &str) -> String {
    let example = std::fs::read_to_string(repo("examples/two_stage_c6.toml")).unwrap();
    let without = example.split("# For thrust mc").next().unwrap().to_string();
    without.replacen(
        "name = \"sustainer\"\n",
        "name = \"sustainer\"\nignition_delay_s = 1.0\n",
        1,
    ) + sustainer_spreads
}

#[test]
fn a_stage_draws_its_own_spreads_from_its_dispersion_table() {
    let sandbox = Sandbox::new();
    // The table goes after the sustainer's last sub-table: TOML puts it in the last [[stage]].
    let rocket = sandbox.write(
        "staged.toml",
        &two_stage_with(
            "\n[stage.dispersion]\nignition_delay_s = { normal = 0.2 }\nseparation_delay_s = { uniform = 0.3 }\n",
        ),
    );
    let n = 2000.0f64;
    let (_, mc) = mc_json(
        &sandbox,
        rocket.to_str().unwrap(),
        &["--samples", "2000", "--seed", "5"],
    );
    // The booster draws nothing; the sustainer its two delays about the file's values.
    assert_eq!(mc["inputs"], serde_json::json!({}));
    let upper = &mc["upper_stage_inputs"][0];
    assert_eq!(upper["name"], "sustainer");
    let inputs = upper["inputs"].as_object().unwrap();
    assert_eq!(
        inputs.keys().collect::<Vec<_>>(),
        ["ignition_delay_s", "separation_delay_s"]
    );
    for (name, nominal, kurtosis) in [
        ("ignition_delay_s", 1.0, 3.0),
        ("separation_delay_s", 0.0, 1.8),
    ] {
        let input = &inputs[name];
        let sd = number(input, "sd");
        assert_eq!(number(input, "nominal"), nominal, "{name}");
        let (mean, std) = (number(input, "sampled_mean"), number(input, "sampled_std"));
        assert!(
            (mean - nominal).abs() < 4.0 * sd / n.sqrt(),
            "{name}: mean {mean}"
        );
        let std_error = sd * ((kurtosis - 1.0) / (4.0 * n)).sqrt();
        assert!(
            (std - sd).abs() < 4.0 * std_error,
            "{name}: sd {std} vs {sd}"
        );
    }
    // A sustainer lit later coasts longer first: the apogee spreads, and the nominal one
    // (ignition at 1 s, the file's value) lies inside the sampled range.
    let flight = sandbox.json(&["sim", rocket.to_str().unwrap(), "--format", "json"]);
    let nominal = number(&flight, "apogee_m");
    assert!(number(&mc["apogee_m"], "std") > 1.0, "{}", mc["apogee_m"]);
    assert!(number(&mc["apogee_m"], "min") < nominal && nominal < number(&mc["apogee_m"], "max"));
    // The launch's spreads belong to [dispersion]; the first stage has no ignition delay.
    for (spreads, says) in [
        (
            "\n[stage.dispersion]\nwind_mps = { normal = 1 }\n",
            "wind_mps is the launch's",
        ),
        ("\n[dispersion]\ncd = { normal = 0.01 }\n", ""),
    ] {
        let file = sandbox.write("bad.toml", &two_stage_with(spreads));
        let run = sandbox.run(&["mc", file.to_str().unwrap(), "--samples", "10"]);
        if says.is_empty() {
            assert_eq!(run.code, Some(0), "{}", run.stderr);
        } else {
            assert_eq!(run.code, Some(1));
            assert!(
                run.stderr.contains("bad.toml:") && run.stderr.contains(says),
                "{}",
                run.stderr
            );
        }
    }
    let booster_delay = two_stage_with("").replacen(
        "[stage.motor]\nname = \"C6-0\"\n",
        "[stage.motor]\nname = \"C6-0\"\n\n[stage.dispersion]\nignition_delay_s = { normal = 0.1 }\n",
        1,
    );
    let file = sandbox.write("bad.toml", &booster_delay);
    let run = sandbox.run(&["mc", file.to_str().unwrap(), "--samples", "10"]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr.contains("belongs to upper stages"),
        "{}",
        run.stderr
    );
}

/// Every motor of `dirs` (recursively) whose diameter is `mount_mm` (within 0.5 mm), as the
/// parser reads them: each distinct curve (name, maker, masses, points) with how many files
/// hold it.
fn distinct_curves_of(dirs: &[std::path::PathBuf], mount_mm: f64) -> (usize, usize) {
    fn walk(dir: &std::path::Path, found: &mut Vec<std::path::PathBuf>) {
        for entry in std::fs::read_dir(dir).unwrap().filter_map(Result::ok) {
            let path = entry.path();
            if path.is_dir() {
                walk(&path, found);
            } else if thrust_parser::SourceFormat::from_path(&path.to_string_lossy())
                .is_some_and(|f| f != thrust_parser::SourceFormat::Csv)
            {
                found.push(path);
            }
        }
    }
    let mut files = Vec::new();
    for dir in dirs {
        walk(dir, &mut files);
    }
    let mut keys = std::collections::BTreeSet::new();
    let mut fitting = 0;
    for path in files {
        let format = thrust_parser::SourceFormat::from_path(&path.to_string_lossy()).unwrap();
        let Ok(entries) = thrust_parser::read_motor_entries(&std::fs::read(&path).unwrap(), format)
        else {
            continue;
        };
        for motor in entries.into_iter().flatten().map(|p| p.value) {
            if (motor.diameter_m * 1000.0 - mount_mm).abs() > 0.5 {
                continue;
            }
            fitting += 1;
            let points: Vec<(u64, u64)> = motor
                .points
                .iter()
                .map(|p| (p.time_s.to_bits(), p.thrust_n.to_bits()))
                .collect();
            keys.insert((
                motor.designation.to_ascii_lowercase(),
                motor.manufacturer.to_ascii_lowercase(),
                motor.propellant_mass_kg.to_bits(),
                motor.total_mass_kg.to_bits(),
                points,
            ));
        }
    }
    (keys.len(), fitting)
}

#[test]
fn the_guide_calls_motors_unsuitable_for_a_heavy_rocket_and_lists_each_curve_once() {
    let sandbox = Sandbox::new();
    // A 54 mm rocket of 4 kg dry with a parachute at ejection: the small 54 mm motors cannot
    // lift it five times over, some not even three.
    let rocket = sandbox.write(
        "heavy54.toml",
        "name = \"Heavy 54\"\n[rocket]\ndry_mass_kg = 4.0\ndiameter_m = 0.1\ncd = 0.6\n\n\
         [motor]\nname = \"K550\"\nmount_diameter_mm = 54\ndelay_s = 10\n\n\
         [launch]\nrail_length_m = 2.4\n\n[[recovery]]\nname = \"main\"\ncd = 0.8\ndiameter_m = 1.5\n",
    );
    let sample = std::path::PathBuf::from(repo("tests/corpus-sample"));
    let corpus = thrust_testdata::full_corpus("guide_unsuitable").unwrap_or(sample);
    let rows = sandbox.json(&[
        "guide",
        rocket.to_str().unwrap(),
        "--library",
        corpus.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let rows = rows.as_array().unwrap();
    let unsuitable: Vec<&Value> = rows
        .iter()
        .filter(|r| r["verdict"] == "unsuitable")
        .collect();
    assert!(
        !unsuitable.is_empty(),
        "{} rows, none unsuitable",
        rows.len()
    );
    for row in &unsuitable {
        assert!(!row["reasons"].as_array().unwrap().is_empty(), "{row}");
    }
    assert!(
        unsuitable
            .iter()
            .any(|r| r["reasons"].to_string().contains("thrust-to-weight")),
        "no motor judged on its thrust-to-weight"
    );
    // Each distinct curve once, with every file that holds it among its sources.
    let (distinct, fitting) = distinct_curves_of(&[corpus, repo("motors").into()], 54.0);
    assert_eq!(rows.len(), distinct);
    let sources: usize = rows
        .iter()
        .map(|r| r["source"].as_str().unwrap().split(", ").count())
        .sum();
    assert_eq!(sources, fitting);
}

#[test]
fn the_guide_moves_the_cg_with_each_motor_of_a_rocket_by_parts() {
    let sandbox = Sandbox::new();
    let rocket = repo("examples/alpha_parts_c6.toml");
    let rows = sandbox.json(&["guide", &rocket, "--format", "json"]);
    let rows = rows.as_array().unwrap();
    assert!(rows.len() >= 6);
    let mut margins = Vec::new();
    for row in rows {
        let motor = row["motor"].as_str().unwrap();
        let margin = number(row, "rail_exit_stability_cal");
        // The same margin as thrust sim gives with that motor and delay.
        let name = match row["best_delay_s"].as_f64() {
            Some(best) => format!("{motor}-{best}"),
            None => motor.to_string(),
        };
        let flight = sandbox.json(&["sim", &rocket, "--motor", &name, "--format", "json"]);
        let sim = number(&flight["stability"], "rail_exit_cal");
        assert!(
            (margin - sim).abs() < 1e-9,
            "{motor}: guide {margin} vs sim {sim}"
        );
        let info = sandbox.json(&["info", motor, "--format", "json"]);
        margins.push((number(&info[0], "total_mass_kg"), margin));
    }
    // A heavier motor in the tail moves the CG aft: less margin (all 18 mm motors sit alike).
    margins.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (lightest, heaviest) = (margins[0], margins[margins.len() - 1]);
    assert!(heaviest.1 < lightest.1 - 0.2, "{margins:?}");
}

#[test]
fn a_misaligned_thrust_tilts_a_six_dof_flight_off_the_vertical() {
    let sandbox = Sandbox::new();
    // No wind: only the thrust's lean (1° typical, any direction) and the CG's play move it.
    let text = std::fs::read_to_string(repo("examples/alpha_parts_c6.toml")).unwrap();
    let file = sandbox.write(
        "lean.toml",
        &format!("{text}\n[dispersion]\nthrust_misalignment_deg = {{ normal = 1.0 }}\ncg_offset_m = {{ normal = 0.005 }}\n"),
    );
    let (_, mc) = mc_json(&sandbox, file.to_str().unwrap(), &["--samples", "200"]);
    let flight = sandbox.json(&["sim", file.to_str().unwrap(), "--format", "json"]);
    assert!(number(&flight, "landing_distance_m") < 1e-6);
    assert!(
        number(&mc["landing_distance_m"], "mean") > 5.0,
        "{}",
        mc["landing_distance_m"]
    );
    // Only lower than the nominal, to Monte Carlo's accuracy (0.1 %).
    let apogee = number(&flight, "apogee_m");
    assert!(number(&mc["apogee_m"], "max") <= apogee * (1.0 + 1e-3));
    let inputs = mc["inputs"].as_object().unwrap();
    assert!(inputs.contains_key("thrust_misalignment_deg") && inputs.contains_key("cg_offset_m"));
}
