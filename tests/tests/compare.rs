//! `thrust compare` and `thrust motors`: every format, values equal to `info`'s.

use crate::util::Sandbox;

const MOTORS: [&str; 3] = ["A8-3", "B6-4", "C6-5"];

fn args<'a>(extra: &[&'a str]) -> Vec<&'a str> {
    let mut all = vec!["compare"];
    all.extend(MOTORS);
    all.extend(extra);
    all
}

#[test]
fn json_equals_info_plus_relative() {
    let sandbox = Sandbox::new();
    let compare = sandbox.json(&args(&["--format", "json"]));
    let mut info_args = vec!["info"];
    info_args.extend(MOTORS);
    info_args.extend(["--format", "json"]);
    let info = sandbox.json(&info_args);
    let (compare, info) = (compare.as_array().unwrap(), info.as_array().unwrap());
    assert_eq!(compare.len(), 3);
    let first_impulse = info[0]["total_impulse_ns"].as_f64().unwrap();
    for (c, i) in compare.iter().zip(info) {
        let mut without = c.clone();
        let relative = without.as_object_mut().unwrap().remove("relative").unwrap();
        assert_eq!(&without, i);
        let ratio = i["total_impulse_ns"].as_f64().unwrap() / first_impulse;
        assert!((relative["total_impulse_ratio"].as_f64().unwrap() - ratio).abs() < 1e-12);
    }
}

#[test]
fn csv_text_markdown_one_row_per_motor() {
    let sandbox = Sandbox::new();
    let run = sandbox.run(&args(&["--format", "csv"]));
    let mut reader = csv::Reader::from_reader(run.stdout.as_bytes());
    let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
    assert_eq!(rows.len(), 3);
    assert_eq!(&rows[2][0], "C6");
    assert!(
        (rows[0][4].parse::<f64>().unwrap() - 2.3202).abs() < 1e-4,
        "A8 total impulse"
    );
    for format in ["text", "markdown"] {
        let run = sandbox.run(&args(&["--format", format]));
        assert_eq!(run.code, Some(0));
        // Text comes in blocks of columns (100 wide at most), one row per motor in each.
        let blocks = run.stdout.split("\n\n").count();
        assert_eq!(blocks > 1, format == "text", "{format}: {blocks} blocks");
        assert!(
            run.stdout
                .lines()
                .all(|l| l.chars().count() <= 100 || format == "markdown")
        );
        for designation in ["A8", "B6", "C6"] {
            assert_eq!(
                run.stdout
                    .lines()
                    .filter(|l| l.contains(&format!("{designation} ")))
                    .count(),
                blocks,
                "{format} {designation}"
            );
        }
    }
}

fn xml_counts(text: &str, element: &[u8]) -> usize {
    let mut reader = quick_xml::Reader::from_str(text);
    let mut count = 0;
    loop {
        match reader.read_event().expect("well-formed XML") {
            quick_xml::events::Event::Eof => return count,
            quick_xml::events::Event::Start(e) | quick_xml::events::Event::Empty(e)
                if e.name().as_ref() == element =>
            {
                count += 1
            }
            _ => {}
        }
    }
}

#[test]
fn svg_and_html_hold_one_curve_and_one_row_per_motor() {
    let sandbox = Sandbox::new();
    let svg_path = sandbox.path("compare.svg");
    let run = sandbox.run(&args(&["--plot", svg_path.to_str().unwrap()]));
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let svg = std::fs::read_to_string(&svg_path).unwrap();
    // Each curve is a polyline of 1001 points; the mesh and legend lines are short.
    let long_polylines = svg
        .split("<polyline")
        .skip(1)
        .filter(|p| {
            p.split("points=\"")
                .nth(1)
                .is_some_and(|pts| pts.split(' ').count() > 500)
        })
        .count();
    assert_eq!(long_polylines, 3);
    assert!(xml_counts(&svg, b"text") > 10);
    let html = sandbox.run(&args(&["--format", "html"])).stdout;
    assert!(html.starts_with("<!DOCTYPE html>"));
    // After the doctype the page is well-formed XML (XHTML-style void elements).
    let body = html.split_once('\n').unwrap().1;
    assert_eq!(
        xml_counts(body, b"tr"),
        4,
        "a header row and one row per motor"
    );
    assert_eq!(xml_counts(body, b"svg"), 1);
    assert!(
        !html.contains("<script") && !html.contains("src=") && !html.contains("href="),
        "no external assets or scripts"
    );
}

#[test]
fn motors_filters_by_computed_class_and_diameter() {
    let sandbox = Sandbox::new();
    let list = sandbox.json(&[
        "motors",
        "--class",
        "C",
        "--diameter",
        "18",
        "--format",
        "json",
    ]);
    let names: Vec<&str> = list
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["designation"].as_str().unwrap())
        .collect();
    // The bundled 18 mm motors whose impulse lies in 5-10 N·s, sorted by impulse.
    assert_eq!(names, ["C6", "C5", "C10"]);
    for motor in list.as_array().unwrap() {
        assert_eq!(motor["impulse_class"], "C");
        assert!((motor["diameter_mm"].as_f64().unwrap() - 18.0).abs() <= 0.5);
    }
    let range = sandbox.json(&[
        "motors",
        "--class",
        "C..E",
        "--manufacturer",
        "Estes",
        "--format",
        "json",
    ]);
    assert!(
        range
            .as_array()
            .unwrap()
            .iter()
            .all(|m| m["manufacturer"].as_str().unwrap().starts_with('E'))
    );
    let classes: Vec<&str> = range
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["impulse_class"].as_str().unwrap())
        .collect();
    assert!(
        classes.contains(&"C") && classes.contains(&"E") && !classes.contains(&"B"),
        "{classes:?}"
    );
    assert_eq!(sandbox.run(&["motors", "--class", "Z9"]).code, Some(1));
}
