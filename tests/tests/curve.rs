//! `thrust curve`: columns, time range, mass at both ends, JSON shape, the plot.

use crate::util::Sandbox;

fn rows(csv_text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut reader = csv::Reader::from_reader(csv_text.as_bytes());
    let header = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_string)
        .collect();
    let rows = reader
        .records()
        .map(|r| {
            r.unwrap()
                .iter()
                .map(|v| v.parse::<f64>().unwrap())
                .collect()
        })
        .collect();
    (header, rows)
}

#[test]
fn csv_samples_run_from_zero_to_burn_end_with_the_mass_falling_to_burnout() {
    let sandbox = Sandbox::new();
    for model in ["linear", "spline", "quartic"] {
        let run = sandbox.run(&["curve", "A8", "--model", model]);
        assert_eq!(run.code, Some(0), "{}", run.stderr);
        let (header, rows) = rows(&run.stdout);
        assert_eq!(
            header,
            ["t_s", "thrust_n", "propellant_mass_kg", "motor_mass_kg"]
        );
        // The A8 curve ends at 0.73 s: 731 samples at 1 ms.
        assert_eq!(rows.len(), 731, "{model}");
        assert_eq!(rows[0], [0.0, 0.0, 0.0033, 0.01635], "{model}");
        let last = rows.last().unwrap();
        assert!((last[0] - 0.73).abs() < 1e-12);
        assert_eq!(last[2], 0.0, "{model}: no propellant left");
        assert!(
            (last[3] - (0.01635 - 0.0033)).abs() < 1e-15,
            "{model}: burnout mass"
        );
        assert!(
            rows.windows(2).all(|w| w[1][2] <= w[0][2]),
            "{model}: mass never rises"
        );
        assert!(
            run.stderr.contains(&format!("model {model}")),
            "{}",
            run.stderr
        );
    }
    // A step that does not divide the burn still ends at the burn end.
    let (_, rows) = rows(&sandbox.run(&["curve", "A8", "--step", "0.3"]).stdout);
    let times: Vec<f64> = rows.iter().map(|r| r[0]).collect();
    assert_eq!(times, [0.0, 0.3, 0.6, 0.73]);
    assert_eq!(sandbox.run(&["curve", "A8", "--step", "0"]).code, Some(1));
    assert_eq!(
        sandbox.run(&["curve", "A8", "--model", "cubic"]).code,
        Some(2)
    );
}

#[test]
fn json_has_samples_and_report_and_the_quartic_warns() {
    let sandbox = Sandbox::new();
    let run = sandbox.run(&["curve", "A8", "--model", "quartic", "--format", "json"]);
    assert_eq!(run.code, Some(0));
    let json: serde_json::Value = serde_json::from_str(&run.stdout).unwrap();
    assert_eq!(json["samples"].as_array().unwrap().len(), 731);
    let report = &json["report"];
    assert_eq!(report["model"], "quartic");
    assert_eq!(report["degree"], 4);
    assert!((report["trapezoid_impulse_ns"].as_f64().unwrap() - 2.3202).abs() < 1e-4);
    let error = report["impulse_error_ns"].as_f64().unwrap();
    let total = report["total_impulse_ns"].as_f64().unwrap();
    assert!((total - 2.320194 - error).abs() < 1e-9);
    assert!(run.stderr.contains("misrepresents"), "{}", run.stderr);
}

#[test]
fn file_masses_and_the_plot() {
    let sandbox = Sandbox::new();
    let run = sandbox.run(&["curve", "C6", "--mass", "file"]);
    assert_eq!(run.code, Some(1));
    assert!(run.stderr.contains("no per-point masses"), "{}", run.stderr);
    let plot = sandbox.path("b6.svg");
    let run = sandbox.run(&[
        "curve",
        "B6",
        "--mass",
        "file",
        "--model",
        "spline",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(
        run.stderr.contains("per-point masses differ"),
        "{}",
        run.stderr
    );
    let svg = std::fs::read_to_string(&plot).unwrap();
    let mut reader = quick_xml::Reader::from_str(&svg);
    let (mut circles, mut texts) = (0, Vec::new());
    loop {
        match reader.read_event().unwrap() {
            quick_xml::events::Event::Eof => break,
            quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e)
                if e.name().as_ref() == b"circle" =>
            {
                circles += 1;
            }
            quick_xml::events::Event::Text(t) => {
                texts.push(String::from_utf8_lossy(&t).into_owned())
            }
            _ => {}
        }
    }
    let b6 = sandbox.json(&["info", "B6", "--format", "json"]);
    // One marker per data point, and the legend's.
    assert_eq!(
        circles,
        b6[0]["points"].as_array().unwrap().len() + 1,
        "one marker per data point"
    );
    assert!(
        texts.iter().any(|t| t.contains("thrust (N)"))
            && texts.iter().any(|t| t.contains("time (s)"))
    );
}
