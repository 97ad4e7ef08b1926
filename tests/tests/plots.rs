//! What a person sees: the flight plots parsed back as SVG — tick labels that differ along
//! each axis, event labels inside the canvas and clear of each other, and the layout chosen
//! by what the flight is.

use crate::util::{Sandbox, number, repo};

/// One `<text>` element of an SVG: where it is anchored, its font size and its text.
#[derive(Debug)]
pub struct SvgText {
    pub x: f64,
    pub y: f64,
    pub anchor: String,
    pub font_size: f64,
    pub rotated: bool,
    pub text: String,
}

impl SvgText {
    /// Its box, taken as 0.6 × the font size a character wide and 1.2 × it high, from the
    /// top of the line (plotters writes `dy="0.76em"`: y is the top).
    pub fn bounds(&self) -> (f64, f64, f64, f64) {
        let width = 0.6 * self.font_size * self.text.chars().count() as f64;
        let left = match self.anchor.as_str() {
            "middle" => self.x - width / 2.0,
            "end" => self.x - width,
            _ => self.x,
        };
        (left, self.y, left + width, self.y + 1.2 * self.font_size)
    }
}

fn attribute(tag: &str, name: &str) -> Option<String> {
    let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    let end = tag[start..].find('"')? + start;
    Some(tag[start..end].to_string())
}

/// The canvas size and every text element of `svg`.
pub fn svg_texts(svg: &str) -> ((f64, f64), Vec<SvgText>) {
    let head = &svg[..svg.find('>').unwrap()];
    let size = (
        attribute(head, "width").unwrap().parse().unwrap(),
        attribute(head, "height").unwrap().parse().unwrap(),
    );
    let mut texts = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find("<text") {
        let tag_end = rest[start..].find('>').unwrap() + start;
        let tag = &rest[start..tag_end];
        let close = rest[tag_end..].find("</text>").unwrap() + tag_end;
        let number = |name: &str| {
            attribute(tag, name)
                .unwrap_or_default()
                .parse()
                .unwrap_or(0.0)
        };
        texts.push(SvgText {
            x: number("x"),
            y: number("y"),
            anchor: attribute(tag, "text-anchor").unwrap_or_else(|| "start".into()),
            font_size: number("font-size"),
            rotated: tag.contains("transform="),
            text: rest[tag_end + 1..close]
                .trim()
                .replace("&amp;", "&")
                .replace("&lt;", "<")
                .replace("&gt;", ">"),
        });
        rest = &rest[close..];
    }
    (size, texts)
}

/// The tick labels of each axis (y: right-aligned at one x; x: centred at one y; a panel's
/// axes told from the next one's by the rotated axis title between them) repeat no value.
pub fn assert_distinct_ticks(texts: &[SvgText], what: &str) {
    let mut axes: std::collections::BTreeMap<(String, i64, usize), Vec<&str>> = Default::default();
    let mut panel = 0;
    for t in texts {
        if t.rotated {
            panel += 1;
            continue;
        }
        let key = match t.anchor.as_str() {
            "end" => ("y".to_string(), t.x.round() as i64, panel),
            "middle" => ("x".to_string(), t.y.round() as i64, panel),
            _ => continue,
        };
        axes.entry(key).or_default().push(&t.text);
    }
    assert!(axes.len() >= 2, "{what}: no axes found");
    for (axis, labels) in axes {
        let mut seen = std::collections::BTreeSet::new();
        for label in &labels {
            assert!(
                seen.insert(*label),
                "{what}: axis {axis:?} repeats {label:?}: {labels:?}"
            );
        }
    }
}

fn overlap(a: (f64, f64, f64, f64), b: (f64, f64, f64, f64)) -> bool {
    a.0 < b.2 && b.0 < a.2 && a.1 < b.3 && b.1 < a.3
}

/// Flies `example` with `--plot` and checks its SVG; returns the axis labels (rotated texts).
fn check_flight_plot(example: &str) -> Vec<String> {
    let sandbox = Sandbox::new();
    let plot = sandbox.path("flight.svg");
    let rocket = repo(example);
    let run = sandbox.run(&["sim", &rocket, "--plot", &plot.display().to_string()]);
    assert_eq!(run.code, Some(0), "{example}: {}", run.stderr);
    let svg = std::fs::read_to_string(&plot).unwrap();
    let ((width, height), texts) = svg_texts(&svg);
    assert_distinct_ticks(&texts, example);
    // Every event the JSON lists (but ignition and max q, which are not marked) is labelled
    // once, inside the canvas, clear of every other label.
    let json = sandbox.json(&["sim", &rocket, "--format", "json"]);
    let labels: Vec<&SvgText> = json["events"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|e| !matches!(e["name"].as_str(), Some("ignition" | "max_q")))
        .map(|e| {
            let kind = e["name"].as_str().unwrap().replace('_', " ");
            let label = match e["device"].as_str() {
                Some(device) => format!("{kind} {device}"),
                None => kind,
            };
            let found: Vec<&SvgText> = texts.iter().filter(|t| t.text == label).collect();
            assert!(!found.is_empty(), "{example}: no label {label:?}");
            found[0]
        })
        .collect();
    assert!(
        labels.len() >= 5,
        "{example}: {} event labels",
        labels.len()
    );
    for (i, label) in labels.iter().enumerate() {
        let b = label.bounds();
        assert!(
            b.0 >= 0.0 && b.1 >= 0.0 && b.2 <= width && b.3 <= height,
            "{example}: {:?} leaves the canvas: {b:?}",
            label.text
        );
        for other in &labels[i + 1..] {
            assert!(
                !overlap(b, other.bounds()),
                "{example}: {:?} overlaps {:?}",
                label.text,
                other.text
            );
        }
    }
    texts
        .into_iter()
        .filter(|t| t.rotated)
        .map(|t| t.text)
        .collect()
}

#[test]
fn a_model_rocket_gets_the_hobby_panels() {
    let axes = check_flight_plot("examples/alpha_c6.toml");
    assert_eq!(
        axes,
        [
            "altitude (m)",
            "speed (m/s)",
            "acceleration (m/s²)",
            "Mach",
            "mass (g)"
        ]
    );
}

#[test]
fn a_rocket_in_wind_shows_its_ground_track() {
    let axes = check_flight_plot("examples/alpha_a8_dispersion.toml");
    assert!(axes.iter().any(|a| a == "ground track (m)"), "{axes:?}");
    // Its A8 never passes Mach 0.3: no Mach panel.
    assert!(!axes.iter().any(|a| a == "Mach"), "{axes:?}");
}

#[test]
fn a_two_stage_model_rocket_keeps_the_hobby_layout_and_readable_labels() {
    let axes = check_flight_plot("examples/two_stage_c6.toml");
    assert!(
        axes.iter()
            .all(|a| !a.contains("specific energy") && !a.contains("(t)"))
    );
    assert!(axes.iter().any(|a| a == "mass (g)"), "{axes:?}");
}

#[test]
fn a_rocket_described_by_parts_shows_its_stability_margin() {
    let axes = check_flight_plot("examples/alpha_parts_c6.toml");
    assert!(
        axes.iter().any(|a| a == "stability margin (cal)"),
        "{axes:?}"
    );
    // Straight up in still air it neither pitches nor meets the air at an angle.
    assert!(
        !axes.iter().any(|a| a.starts_with("angle of attack")),
        "{axes:?}"
    );
}

#[test]
fn a_six_dof_flight_in_wind_shows_its_attitude() {
    let axes = check_flight_plot("examples/calisto/calisto.toml");
    for panel in [
        "angle of attack (deg)",
        "pitch (deg)",
        "mass (kg)",
        "stability margin (cal)",
    ] {
        assert!(axes.iter().any(|a| a == panel), "{panel}: {axes:?}");
    }
}

#[test]
fn a_launch_vehicle_keeps_its_panels() {
    let axes = check_flight_plot("examples/launcher-3dof.toml");
    for panel in [
        "altitude (km)",
        "downrange (km)",
        "specific energy (MJ/kg)",
        "mass (t)",
    ] {
        assert!(axes.iter().any(|a| a == panel), "{panel}: {axes:?}");
    }
}

/// Every `http` in `html` is an XML namespace name (which nothing fetches), never a link,
/// a source or a style's URL.
fn assert_self_contained(html: &str, what: &str) {
    let mut rest = html;
    while let Some(at) = rest.find("http") {
        let before = &rest[..at];
        assert!(
            before.ends_with("xmlns=\"") || before.ends_with("xmlns:xlink=\""),
            "{what}: an external URL: {}",
            &rest[at.saturating_sub(40)..(at + 60).min(rest.len())]
        );
        rest = &rest[at + 4..];
    }
    for fetching in ["<script src", "<link", "<img src=\"http", "url(", "@import"] {
        assert!(!html.contains(fetching), "{what}: {fetching}");
    }
}

#[test]
fn the_html_report_stands_alone_and_holds_the_flight() {
    let sandbox = Sandbox::new();
    let rocket = repo("examples/alpha_parts_c6.toml");
    let page = sandbox.path("alpha.html");
    let run = sandbox.run(&["sim", &rocket, "--html", &page.display().to_string()]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let html = std::fs::read_to_string(&page).unwrap();
    assert_self_contained(&html, "sim --html");
    let json = sandbox.json(&["sim", &rocket, "--format", "json"]);
    let apogee = number(&json, "apogee_m");
    assert!(
        html.contains(&format!("{apogee:.1} m (")),
        "no apogee {apogee:.1}"
    );
    for section in [
        "<h2>Summary</h2>",
        "<h2>Warnings</h2>",
        "<h2>Events</h2>",
        "<h2>Flight</h2>",
        "<h2>The rocket, with its CG and CP</h2>",
        "<h2>Stability margins</h2>",
        "<h2>Inputs as resolved</h2>",
    ] {
        assert!(html.contains(section), "no {section}");
    }
    // The flight plot and the profile, inline.
    assert!(html.matches("<svg").count() >= 2);
    let margin = number(&json["stability"], "rail_exit_cal");
    assert!(html.contains(&format!("{margin:.2} cal")));
    // Each warning with its severity.
    for warning in json["warnings"].as_array().unwrap() {
        let severity = warning["severity"].as_str().unwrap();
        assert!(
            html.contains(&format!("<tr class=\"{severity}\">")),
            "{warning}"
        );
    }
}

#[test]
fn the_html_report_holds_the_log_comparison() {
    let sandbox = Sandbox::new();
    let rocket = repo("examples/flights/bella-lui-2020/bella-lui.toml");
    let log = repo("examples/flights/bella-lui-2020/bella_lui_flight_data_filtered.csv");
    let page = sandbox.path("bella.html");
    let args = [
        "sim",
        &rocket,
        "--compare",
        &log,
        "--html",
        &page.display().to_string(),
    ];
    let run = sandbox.run(&args);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let html = std::fs::read_to_string(&page).unwrap();
    assert_self_contained(&html, "sim --compare --html");
    let json = sandbox.json(&["sim", &rocket, "--compare", &log, "--format", "json"]);
    let measured = number(&json["comparison"], "measured_apogee_m");
    assert!(html.contains("<h2>Against the flight log</h2>"));
    assert!(
        html.contains(&format!("<td class=\"n\">{measured:.1}</td>")),
        "{measured}"
    );
    // The flight, the overlay with the log.
    assert!(html.matches("<svg").count() >= 2);
}

/// Headless Chromium from Debian's package (scripts/test-deps.sh installs it), or `None`
/// with a message; with THRUST_REQUIRE_BROWSER=1 a missing browser fails the test.
pub fn chromium() -> Option<std::path::PathBuf> {
    let found = ["chromium", "chromium-browser"].iter().find_map(|name| {
        std::env::var_os("PATH").and_then(|paths| {
            std::env::split_paths(&paths)
                .map(|dir| dir.join(name))
                .find(|path| path.is_file())
        })
    });
    if found.is_none() {
        assert!(
            std::env::var("THRUST_REQUIRE_BROWSER").as_deref() != Ok("1"),
            "THRUST_REQUIRE_BROWSER=1 but no chromium: run scripts/test-deps.sh"
        );
        eprintln!("browser test skipped: no chromium (scripts/test-deps.sh installs it)");
    }
    found
}

/// The DOM Chromium builds from the page at `url` after running it.
pub fn rendered_dom(browser: &std::path::Path, url: &str, profile: &std::path::Path) -> String {
    let output = std::process::Command::new(browser)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--virtual-time-budget=5000",
            &format!("--user-data-dir={}", profile.display()),
            "--dump-dom",
            url,
        ])
        .output()
        .unwrap();
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    String::from_utf8_lossy(&output.stdout).into_owned()
}

#[test]
fn the_html_report_renders_in_a_browser() {
    let Some(browser) = chromium() else {
        return;
    };
    let sandbox = Sandbox::new();
    let rocket = repo("examples/two_stage_c6.toml");
    let page = sandbox.path("two-stage.html");
    let run = sandbox.run(&["sim", &rocket, "--html", &page.display().to_string()]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let dom = rendered_dom(
        &browser,
        &format!("file://{}", page.display()),
        &sandbox.path("chromium-profile"),
    );
    let json = sandbox.json(&["sim", &rocket, "--format", "json"]);
    let apogee = number(&json, "apogee_m");
    assert!(
        dom.contains(&format!("{apogee:.1} m (")),
        "no apogee in the DOM"
    );
    assert!(dom.contains("<svg") && dom.contains("Events"));
}

#[test]
fn compare_plots_keep_every_curve_and_legend_entry_on_the_canvas() {
    let sandbox = Sandbox::new();
    let motors: Vec<String> = std::fs::read_dir(repo("motors"))
        .unwrap()
        .map(|e| e.unwrap().path().display().to_string())
        .filter(|p| p.ends_with(".eng"))
        .take(14)
        .collect();
    assert_eq!(motors.len(), 14);
    let plot = sandbox.path("many.svg");
    let mut args = vec!["compare", "--plot", plot.to_str().unwrap()];
    args.extend(motors.iter().map(String::as_str));
    let run = sandbox.run(&args);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let svg = std::fs::read_to_string(&plot).unwrap();
    let ((width, height), texts) = svg_texts(&svg);
    assert_distinct_ticks(&texts, "compare");
    let json = sandbox.json(
        &[
            &["compare", "--format", "json"],
            &motors.iter().map(String::as_str).collect::<Vec<_>>()[..],
        ]
        .concat(),
    );
    for motor in json.as_array().unwrap() {
        let label = format!(
            "{} {}",
            motor["manufacturer"].as_str().unwrap(),
            motor["designation"].as_str().unwrap()
        );
        let entry = texts
            .iter()
            .find(|t| t.text == label)
            .unwrap_or_else(|| panic!("{label}"));
        let b = entry.bounds();
        assert!(
            b.0 >= 0.0 && b.2 <= width && b.3 <= height,
            "{label} off the canvas: {b:?}"
        );
    }
    // Past a dozen motors the windows are left out, and the plot says so.
    assert!(
        texts
            .iter()
            .any(|t| t.text == "burn windows not drawn for 14 motors (at most 12)")
    );
    // The thirteenth curve takes the first one's blue, dashed (drawn as many short
    // segments): far more blue lines than the solid curve and its legend swatch.
    let blue = svg
        .lines()
        .filter(|l| l.starts_with("<polyline") && l.contains("stroke=\"#1F77B4\""))
        .count();
    assert!(blue > 10, "{blue} blue lines");
}

#[test]
fn the_monte_carlo_plot_has_readable_axes() {
    let sandbox = Sandbox::new();
    let plot = sandbox.path("mc.svg");
    let rocket = repo("examples/alpha_a8_dispersion.toml");
    let run = sandbox.run(&[
        "mc",
        &rocket,
        "--samples",
        "500",
        "--plot",
        plot.to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let svg = std::fs::read_to_string(&plot).unwrap();
    let ((width, height), texts) = svg_texts(&svg);
    assert_distinct_ticks(&texts, "mc --plot");
    // Every text starts on the canvas.
    for t in &texts {
        assert!(
            (0.0..=width).contains(&t.x) && (0.0..=height).contains(&t.y),
            "mc --plot: {:?} at ({}, {}) off the canvas",
            t.text,
            t.x,
            t.y
        );
    }
}
