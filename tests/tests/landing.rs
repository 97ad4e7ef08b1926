//! `thrust mc`'s landing zone end to end: the map's orientation, the ellipses, the radius,
//! GeoJSON and KML parsed back.

use crate::util::{Sandbox, number, repo};
use serde_json::Value;

/// The dispersion example with its wind from `from_deg`.
fn with_wind_from(sandbox: &Sandbox, from_deg: f64) -> String {
    let text = std::fs::read_to_string(repo("examples/alpha_a8_dispersion.toml")).unwrap();
    let text = text.replace(
        "wind_from_deg = 270.0",
        &format!("wind_from_deg = {from_deg}"),
    );
    let path = sandbox.write(&format!("wind_{from_deg}.toml"), &text);
    path.to_str().unwrap().to_string()
}

#[test]
fn the_wind_carries_the_landings_downwind_east_and_north_as_a_map_reads() {
    let sandbox = Sandbox::new();
    // From the west (270°) the rocket drifts east; from the north (0°), south.
    for (from, east_sign, north_sign) in [(270.0, 1.0, 0.0), (0.0, 0.0, -1.0)] {
        let file = with_wind_from(&sandbox, from);
        let mc = sandbox.json(&["mc", &file, "--samples", "400", "--format", "json"]);
        let zone = &mc["landing_zone"];
        let (east, north) = (number(zone, "mean_east_m"), number(zone, "mean_north_m"));
        let (wind_east, wind_north) = (
            number(zone, "wind_east_mps"),
            number(zone, "wind_north_mps"),
        );
        // 3 m/s for about 20 s under the canopy: some 60 m downwind.
        for (value, sign, wind) in [
            (east, east_sign, wind_east),
            (north, north_sign, wind_north),
        ] {
            if sign == 0.0 {
                assert!(value.abs() < 5.0, "from {from}: {value}");
                assert!(wind.abs() < 1e-12);
            } else {
                assert!(value * sign > 40.0, "from {from}: {value}");
                assert!((wind - 3.0 * sign).abs() < 1e-12);
            }
        }
        let nominal = &mc["nominal"];
        assert_eq!(
            number(zone, "nominal_east_m"),
            number(nominal, "landing_east_m")
        );
    }
}

#[test]
fn each_ellipse_holds_about_its_probability_of_the_landings() {
    let sandbox = Sandbox::new();
    let file = repo("examples/alpha_a8_dispersion.toml");
    let mc = sandbox.json(&[
        "mc",
        &file,
        "--samples",
        "4000",
        "--format",
        "json",
        "--radius-m",
        "100",
    ]);
    let zone = &mc["landing_zone"];
    let ellipses = zone["ellipses"].as_array().unwrap();
    assert_eq!(ellipses.len(), 3);
    let mut last_major = 0.0;
    for e in ellipses {
        let p = number(e, "probability");
        // A near-normal scatter: within 2 % (binomial σ at 4,000 samples is under 0.8 %).
        assert!((number(e, "fraction_inside") - p).abs() < 0.02, "{e}");
        // Semi-axes scale as √χ²₂(p): the 95 % one is √(5.991/1.386) = 2.079 times the 50 %.
        assert!(number(e, "semi_major_m") > last_major);
        assert!(number(e, "semi_minor_m") <= number(e, "semi_major_m"));
        last_major = number(e, "semi_major_m");
    }
    let ratio = number(&ellipses[1], "semi_major_m") / number(&ellipses[0], "semi_major_m");
    assert!((ratio - (5.991_464_547 / 1.386_294_361f64).sqrt()).abs() < 1e-9);
    assert_eq!(number(zone, "radius_m"), 100.0);
    let beyond = number(zone, "probability_beyond_radius");
    assert!(beyond > 0.0 && beyond < 0.1, "{beyond}");
    // Everything lands beyond 1 mm, nothing beyond 10 km.
    for (radius, expected) in [("0.001", 1.0), ("10000", 0.0)] {
        let mc = sandbox.json(&[
            "mc",
            &file,
            "--samples",
            "200",
            "--format",
            "json",
            "--radius-m",
            radius,
        ]);
        assert_eq!(
            number(&mc["landing_zone"], "probability_beyond_radius"),
            expected
        );
    }
}

fn ring_area(ring: &[Value]) -> f64 {
    // Shoelace over (longitude, latitude): positive when counter-clockwise.
    ring.windows(2)
        .map(|w| {
            let (a, b) = (w[0].as_array().unwrap(), w[1].as_array().unwrap());
            a[0].as_f64().unwrap() * b[1].as_f64().unwrap()
                - b[0].as_f64().unwrap() * a[1].as_f64().unwrap()
        })
        .sum::<f64>()
        / 2.0
}

#[test]
fn geojson_and_kml_parse_back_with_the_pad_the_points_and_closed_ellipses() {
    let sandbox = Sandbox::new();
    let file = repo("examples/alpha_a8_dispersion.toml");
    let (geojson, kml) = (sandbox.path("zone.geojson"), sandbox.path("zone.kml"));
    let run = sandbox.run(&[
        "mc",
        &file,
        "--samples",
        "300",
        "--format",
        "json",
        "--geojson",
        geojson.to_str().unwrap(),
        "--kml",
        kml.to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    let mc: Value = serde_json::from_str(&run.stdout).unwrap();
    let landings = number(&mc["landing_zone"], "landings") as usize;
    let collection: Value =
        serde_json::from_str(&std::fs::read_to_string(&geojson).unwrap()).unwrap();
    assert_eq!(collection["type"], "FeatureCollection");
    let features = collection["features"].as_array().unwrap();
    let kind = |f: &Value| f["properties"]["kind"].as_str().unwrap().to_string();
    let pad = features.iter().find(|f| kind(f) == "pad").unwrap();
    // GeoJSON is [longitude, latitude]: the example's pad at 52° N, 5° E.
    assert_eq!(
        pad["geometry"]["coordinates"],
        serde_json::json!([5.0, 52.0])
    );
    let points = features.iter().filter(|f| kind(f) == "landing").count();
    assert_eq!(points, landings);
    let mut polygons = 0;
    for feature in features {
        let geometry = &feature["geometry"];
        match geometry["type"].as_str().unwrap() {
            "Point" => {
                let c = geometry["coordinates"].as_array().unwrap();
                // Within a few hundred metres of the pad: 0.01° is over 600 m here.
                assert!((c[0].as_f64().unwrap() - 5.0).abs() < 0.01);
                assert!((c[1].as_f64().unwrap() - 52.0).abs() < 0.01);
            }
            "Polygon" => {
                polygons += 1;
                let ring = geometry["coordinates"][0].as_array().unwrap();
                assert!(ring.len() >= 4);
                assert_eq!(ring.first(), ring.last(), "a closed ring");
                assert!(ring_area(ring) > 0.0, "counter-clockwise (RFC 7946)");
            }
            other => panic!("unexpected geometry {other}"),
        }
    }
    assert_eq!(polygons, 3);
    // The KML is well-formed XML with a placemark for the pad, the nominal and mean
    // landings, each ellipse and each landing.
    let text = std::fs::read_to_string(&kml).unwrap();
    let mut reader = quick_xml::Reader::from_str(&text);
    let mut placemarks = 0;
    loop {
        match reader.read_event() {
            Ok(quick_xml::events::Event::Start(e)) if e.name().as_ref() == b"Placemark" => {
                placemarks += 1
            }
            Ok(quick_xml::events::Event::Eof) => break,
            Ok(_) => {}
            Err(e) => panic!("the KML does not parse: {e}"),
        }
    }
    assert_eq!(placemarks, 3 + 3 + landings);
}

#[test]
fn a_map_without_the_pads_position_is_refused_before_flying() {
    let sandbox = Sandbox::new();
    let run = sandbox.run(&[
        "mc",
        &repo("examples/two_stage_c6.toml"),
        "--samples",
        "100000",
        "--geojson",
        sandbox.path("zone.geojson").to_str().unwrap(),
    ]);
    assert_eq!(run.code, Some(1));
    assert!(
        run.stderr.contains(
            "--geojson needs the pad's position: add latitude_deg and longitude_deg to [launch]"
        ),
        "{}",
        run.stderr
    );
    assert!(!sandbox.path("zone.geojson").exists());
}
