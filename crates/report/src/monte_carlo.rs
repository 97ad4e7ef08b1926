//! A Monte Carlo run as a report: the JSON of `thrust mc`, its text table and the plot of
//! its histograms and landing points.

use crate::{Histogram, LandingMap, ReportError, plot_dispersion};
use serde_json::{Value, json};
use thrust_design::{
    LandingZone, MonteCarlo, Outcome, Perturbation, Run, Spread, Statistics, latitude_longitude_deg,
};
use thrust_sim::Drag;

fn statistics_json(values: &[f64]) -> Value {
    if values.is_empty() {
        return Value::Null;
    }
    let s = Statistics::of(values);
    json!({"mean": s.mean, "std": s.std, "min": s.min, "p05": s.p05, "p50": s.p50, "p95": s.p95, "max": s.max})
}

fn spread_json(spread: &Spread) -> Value {
    match *spread {
        Spread::Normal { sd } => json!({"distribution": "normal", "sd": sd}),
        Spread::Uniform { half_width } => {
            json!({"distribution": "uniform", "half_width": half_width, "sd": spread.sd()})
        }
    }
}

/// An input's name, spread, nominal value and offset in a draw.
type InputEntry = (&'static str, Option<Spread>, f64, fn(&Perturbation) -> f64);

/// Each input stage `j` draws: its nominal value, its spread, and the mean and standard
/// deviation of the values drawn (the launch and the wind with the first stage only).
fn inputs_json(mc: &MonteCarlo<'_>, draws: &[Vec<Perturbation>], j: usize) -> Value {
    let prepared = mc.scenario;
    let dispersion = mc.stage_dispersion(j);
    let Some(stage) = prepared.stages.get(j) else {
        return Value::Null;
    };
    let cd = match &stage.airframe.drag {
        Drag::Constant(cd) => *cd,
        Drag::MachTable(table) => table.first().map_or(0.0, |p| p.1),
    };
    let delay_s = if prepared.stages.len() > 1 {
        prepared
            .motors
            .get(j)
            .and_then(|m| m.as_ref())
            .and_then(|m| m.delay_s)
    } else {
        mc.delay_s()
    };
    let first = j == 0;
    let entries: [(InputEntry, bool); 11] = [
        (
            (
                "dry_mass_kg",
                dispersion.dry_mass_kg,
                stage.airframe.dry_mass_kg,
                |p| p.dry_mass_kg,
            ),
            true,
        ),
        (("cd", dispersion.cd, cd, |p| p.cd), true),
        (
            (
                "total_impulse_percent",
                dispersion.total_impulse_percent,
                0.0,
                |p| p.total_impulse_percent,
            ),
            true,
        ),
        (
            ("delay_s", dispersion.delay_s, delay_s.unwrap_or(0.0), |p| {
                p.delay_s
            }),
            true,
        ),
        (
            (
                "ignition_delay_s",
                dispersion.ignition_delay_s,
                stage.ignition_delay_s,
                |p| p.ignition_delay_s,
            ),
            !first,
        ),
        (
            (
                "separation_delay_s",
                dispersion.separation_delay_s,
                stage.separation_delay_s,
                |p| p.separation_delay_s,
            ),
            true,
        ),
        (
            ("rail_angle_deg", dispersion.rail_angle_deg, 0.0, |p| {
                p.rail_angle_deg
            }),
            first,
        ),
        (
            (
                "wind_mps",
                dispersion.wind_mps,
                prepared.environment.wind_mps,
                |p| p.wind_mps,
            ),
            first,
        ),
        (
            (
                "wind_from_deg",
                dispersion.wind_from_deg,
                prepared.environment.wind_from_deg,
                |p| p.wind_from_deg,
            ),
            first,
        ),
        (
            (
                "thrust_misalignment_deg",
                dispersion.thrust_misalignment_deg,
                0.0,
                |p| p.thrust_misalignment_deg,
            ),
            first,
        ),
        (
            ("cg_offset_m", dispersion.cg_offset_m, 0.0, |p| {
                p.cg_offset_m
            }),
            first,
        ),
    ];
    let mut object = serde_json::Map::new();
    for ((name, spread, base, offset), applies) in entries {
        let Some(spread) = spread.filter(|_| applies) else {
            continue;
        };
        let values: Vec<f64> = draws
            .iter()
            .filter_map(|sample| sample.get(j))
            .map(|p| base + offset(p))
            .collect();
        let s = Statistics::of(&values);
        let mut entry = spread_json(&spread);
        if let Some(map) = entry.as_object_mut() {
            map.insert("nominal".into(), json!(base));
            map.insert("sampled_mean".into(), json!(s.mean));
            map.insert("sampled_std".into(), json!(s.std));
        }
        object.insert(name.into(), entry);
    }
    Value::Object(object)
}

/// The landing zone as JSON: mean and nominal landings, the ellipses, the share beyond a
/// radius, the wind and the pad.
fn landing_zone_json(zone: &LandingZone) -> Value {
    let ellipses: Vec<Value> = zone
        .ellipses
        .iter()
        .map(|e| {
            json!({
                "probability": e.probability,
                "center_east_m": e.center_east_m,
                "center_north_m": e.center_north_m,
                "semi_major_m": e.semi_major_m,
                "semi_minor_m": e.semi_minor_m,
                "major_axis_azimuth_deg": e.major_axis_azimuth_deg,
                "fraction_inside": e.fraction_inside,
            })
        })
        .collect();
    json!({
        "landings": zone.points_m.len(),
        "mean_east_m": zone.mean_m.map(|m| m.0),
        "mean_north_m": zone.mean_m.map(|m| m.1),
        "nominal_east_m": zone.nominal_m.0,
        "nominal_north_m": zone.nominal_m.1,
        "ellipses": ellipses,
        "radius_m": zone.beyond_radius.map(|b| b.0),
        "probability_beyond_radius": zone.beyond_radius.map(|b| b.1),
        "wind_east_mps": zone.wind_mps.0,
        "wind_north_mps": zone.wind_mps.1,
        "pad_latitude_deg": zone.pad_deg.map(|p| p.0),
        "pad_longitude_deg": zone.pad_deg.map(|p| p.1),
    })
}

/// A Monte Carlo run reported: the JSON of `thrust mc` and the landing zone it gave.
pub struct MonteCarloReport {
    /// The JSON of `thrust mc --format json`.
    pub json: Value,
    /// The landing points' zone (for the plot and the maps).
    pub zone: LandingZone,
}

/// The report of `run`, flown by `mc` from `seed`, with the nominal flight flown for it and
/// the probability of landing beyond `radius_m` when one is given.
pub fn monte_carlo_report(
    mc: &MonteCarlo<'_>,
    run: &Run,
    seed: u64,
    radius_m: Option<f64>,
) -> Result<MonteCarloReport, thrust_sim::SimError> {
    let nominal = mc.fly(&Perturbation::default())?;
    let zone = LandingZone::of(mc, run, &nominal, radius_m);
    let json = monte_carlo_json(mc, run, &nominal, seed, &zone);
    Ok(MonteCarloReport { json, zone })
}

/// The JSON of `thrust mc`: counts, the statistics of each result, the nominal flight, the
/// landing zone and each declared input's spread with the values drawn.
pub fn monte_carlo_json(
    mc: &MonteCarlo<'_>,
    run: &Run,
    nominal: &Outcome,
    seed: u64,
    zone: &LandingZone,
) -> Value {
    let flown = run.flown();
    let failed = run.outcomes.len() - flown.len();
    let column =
        |f: fn(&Outcome) -> Option<f64>| -> Vec<f64> { flown.iter().filter_map(f).collect() };
    let apogees = column(|o| Some(o.apogee_m));
    let apogee_stats = Statistics::of(&apogees);
    let mut report = json!({
        "name": mc.scenario.spec.name,
        "samples": run.outcomes.len(),
        "seed": seed,
        "failed": failed,
        "stopped_by": if run.stopped_by_ci { "until_ci" } else { "samples" },
        "apogee_ci95_half_width_m": if apogee_stats.count > 1 { json!(apogee_stats.mean_half_width_95()) } else { Value::Null },
        "apogee_m": statistics_json(&apogees),
        "max_speed_mps": statistics_json(&column(|o| Some(o.max_speed_mps))),
        "landing_distance_m": statistics_json(&column(|o| o.landing_distance_m)),
        "landing_speed_mps": statistics_json(&column(|o| o.landing_speed_mps)),
        "downrange_m": statistics_json(&column(|o| o.landing_distance_m.map(|_| o.downrange_m))),
        "crossrange_m": statistics_json(&column(|o| o.landing_distance_m.map(|_| o.crossrange_m))),
        "landing_east_m": statistics_json(&column(|o| o.landing_distance_m.map(|_| o.landing_east_m))),
        "landing_north_m": statistics_json(&column(|o| o.landing_distance_m.map(|_| o.landing_north_m))),
        "landing_zone": landing_zone_json(zone),
        "nominal": {
            "apogee_m": nominal.apogee_m,
            "max_speed_mps": nominal.max_speed_mps,
            "landing_distance_m": nominal.downrange_m.hypot(nominal.crossrange_m),
            "landing_speed_mps": nominal.landing_speed_mps,
            "landing_east_m": nominal.landing_east_m,
            "landing_north_m": nominal.landing_north_m,
        },
        "inputs": inputs_json(mc, &run.draws, 0),
    });
    // A staged rocket: what each upper stage drew (its own spreads over the file's).
    if mc.scenario.stages.len() > 1
        && let Some(map) = report.as_object_mut()
    {
        let upper: Vec<Value> = (1..mc.scenario.stages.len())
            .map(|j| {
                json!({
                    "name": mc.scenario.stages[j].name,
                    "inputs": inputs_json(mc, &run.draws, j),
                })
            })
            .collect();
        map.insert("upper_stage_inputs".into(), Value::Array(upper));
    }
    // A staged rocket: where each dropped stage came down, beside the top stage's figures.
    let dropped = flown.first().map_or(0, |o| o.stage_landings.len());
    if dropped > 0
        && let Some(map) = report.as_object_mut()
    {
        let stages: Vec<Value> = (0..dropped)
            .map(|j| {
                let of = |f: fn(&thrust_design::StageLanding) -> Option<f64>| -> Vec<f64> {
                    flown
                        .iter()
                        .filter_map(|o| o.stage_landings.get(j).and_then(f))
                        .collect()
                };
                json!({
                    "name": flown
                        .first()
                        .and_then(|o| o.stage_landings.get(j))
                        .map(|s| s.name.clone()),
                    "landing_distance_m": statistics_json(&of(|s| s.landing_distance_m)),
                    "landing_speed_mps": statistics_json(&of(|s| s.landing_speed_mps)),
                })
            })
            .collect();
        map.insert("stages".into(), Value::Array(stages));
    }
    report
}

/// The four histograms (apogee, max speed, landing distance and speed) and the landing
/// map: east to the right, north up, metres from the pad, with the wind, the nominal and
/// mean landings and the ellipses.
pub fn monte_carlo_plot(title: &str, run: &Run, zone: &LandingZone) -> Result<String, ReportError> {
    let flown = run.flown();
    let column =
        |f: fn(&Outcome) -> Option<f64>| -> Vec<f64> { flown.iter().filter_map(f).collect() };
    let histograms = [
        ("apogee (m)", column(|o| Some(o.apogee_m))),
        ("max speed (m/s)", column(|o| Some(o.max_speed_mps))),
        ("landing distance (m)", column(|o| o.landing_distance_m)),
        ("landing speed (m/s)", column(|o| o.landing_speed_mps)),
    ]
    .map(|(label, values)| Histogram {
        label: label.into(),
        values,
    });
    let map = LandingMap {
        points_m: zone.points_m.clone(),
        ellipses: zone
            .ellipses
            .iter()
            .map(|e| {
                (
                    format!(
                        "{:.0} % ellipse ({:.1} % of landings inside)",
                        100.0 * e.probability,
                        100.0 * e.fraction_inside
                    ),
                    e.outline(120),
                )
            })
            .collect(),
        nominal_m: Some(zone.nominal_m),
        mean_m: zone.mean_m,
        wind_mps: zone.wind_mps,
        radius_m: zone.beyond_radius.map(|b| b.0),
    };
    plot_dispersion(title, &histograms, &map)
}

/// The landing zone as GeoJSON (RFC 7946): the pad, each landing as a Point, the nominal and
/// mean landings, each ellipse as a Polygon (a closed ring, counter-clockwise); `None` when
/// the rocket file gives no pad position.
pub fn landing_geojson(zone: &LandingZone) -> Option<Value> {
    let (latitude, longitude) = zone.pad_deg?;
    let at = |(east, north): (f64, f64)| {
        let (lat, lon) = latitude_longitude_deg(latitude, longitude, east, north);
        json!([lon, lat])
    };
    let point = |position: (f64, f64), properties: Value| json!({"type": "Feature", "geometry": {"type": "Point", "coordinates": at(position)}, "properties": properties});
    let mut features = vec![point((0.0, 0.0), json!({"kind": "pad"}))];
    features.push(point(zone.nominal_m, json!({"kind": "nominal_landing"})));
    if let Some(mean) = zone.mean_m {
        features.push(point(mean, json!({"kind": "mean_landing"})));
    }
    for e in &zone.ellipses {
        let ring: Vec<Value> = e.outline(72).into_iter().map(at).collect();
        features.push(json!({
            "type": "Feature",
            "geometry": {"type": "Polygon", "coordinates": [ring]},
            "properties": {
                "kind": "ellipse",
                "probability": e.probability,
                "fraction_inside": e.fraction_inside,
                "semi_major_m": e.semi_major_m,
                "semi_minor_m": e.semi_minor_m,
                "major_axis_azimuth_deg": e.major_axis_azimuth_deg,
            },
        }));
    }
    for (index, &landing) in zone.points_m.iter().enumerate() {
        features.push(point(landing, json!({"kind": "landing", "sample": index})));
    }
    Some(json!({"type": "FeatureCollection", "features": features}))
}

/// The landing zone as KML for Google Earth: the pad, the nominal and mean landings, the
/// ellipses as outlined polygons, the landings in a folder; `None` without a pad position.
pub fn landing_kml(name: &str, zone: &LandingZone) -> Option<String> {
    let (latitude, longitude) = zone.pad_deg?;
    let at = |(east, north): (f64, f64)| {
        let (lat, lon) = latitude_longitude_deg(latitude, longitude, east, north);
        format!("{lon:.8},{lat:.8},0")
    };
    let placemark = |label: &str, style: &str, position: (f64, f64)| {
        format!(
            "<Placemark><name>{}</name><styleUrl>#{style}</styleUrl><Point><coordinates>{}</coordinates></Point></Placemark>\n",
            crate::html_escape(label),
            at(position)
        )
    };
    let mut kml = String::from(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n",
    );
    kml.push_str(&format!("<name>{}</name>\n", crate::html_escape(name)));
    for (id, colour) in [
        ("e50", "ff00c000"),
        ("e95", "ff00a5ff"),
        ("e99", "ff0000ff"),
    ] {
        kml.push_str(&format!(
            "<Style id=\"{id}\"><LineStyle><color>{colour}</color><width>2</width></LineStyle><PolyStyle><color>33{}</color></PolyStyle></Style>\n",
            &colour[2..]
        ));
    }
    kml.push_str("<Style id=\"pad\"><IconStyle><color>ff000000</color></IconStyle></Style>\n");
    kml.push_str("<Style id=\"landing\"><IconStyle><scale>0.4</scale></IconStyle></Style>\n");
    kml.push_str(&placemark("pad", "pad", (0.0, 0.0)));
    kml.push_str(&placemark("nominal landing", "pad", zone.nominal_m));
    if let Some(mean) = zone.mean_m {
        kml.push_str(&placemark("mean landing", "pad", mean));
    }
    for (e, style) in zone.ellipses.iter().zip(["e50", "e95", "e99"]) {
        let ring: Vec<String> = e.outline(72).into_iter().map(at).collect();
        kml.push_str(&format!(
            "<Placemark><name>{:.0} % ellipse ({:.1} % of landings inside)</name><styleUrl>#{style}</styleUrl><Polygon><outerBoundaryIs><LinearRing><coordinates>{}</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>\n",
            100.0 * e.probability,
            100.0 * e.fraction_inside,
            ring.join(" ")
        ));
    }
    kml.push_str("<Folder><name>landings</name>\n");
    for (index, &landing) in zone.points_m.iter().enumerate() {
        kml.push_str(&placemark(&format!("sample {index}"), "landing", landing));
    }
    kml.push_str("</Folder>\n</Document>\n</kml>\n");
    Some(kml)
}

/// The run as a table of statistics for a terminal.
pub fn monte_carlo_text(report: &Value) -> String {
    let mut text = format!(
        "{}: {} samples (seed {}, {} failed, stopped by {})\n",
        report["name"].as_str().unwrap_or("rocket"),
        report["samples"],
        report["seed"],
        report["failed"],
        report["stopped_by"].as_str().unwrap_or("")
    );
    text.push_str(&format!(
        "  {:<22} {:>10} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10}\n",
        "", "mean", "std", "min", "p05", "p50", "p95", "max"
    ));
    for (key, label) in [
        ("apogee_m", "apogee (m)"),
        ("max_speed_mps", "max speed (m/s)"),
        ("landing_distance_m", "landing distance (m)"),
        ("landing_speed_mps", "landing speed (m/s)"),
    ] {
        let s = &report[key];
        if s.is_null() {
            text.push_str(&format!("  {label:<22} (none)\n"));
            continue;
        }
        let v = |field: &str| s[field].as_f64().unwrap_or(f64::NAN);
        text.push_str(&format!(
            "  {label:<22} {:>10.2} {:>9.2} {:>10.2} {:>10.2} {:>10.2} {:>10.2} {:>10.2}\n",
            v("mean"),
            v("std"),
            v("min"),
            v("p05"),
            v("p50"),
            v("p95"),
            v("max")
        ));
    }
    for stage in report["stages"].as_array().into_iter().flatten() {
        let distance = &stage["landing_distance_m"];
        let v = |field: &str| distance[field].as_f64().unwrap_or(f64::NAN);
        text.push_str(&format!(
            "  {} (dropped) lands {:.1} m from the pad on average (p95 {:.1} m)\n",
            stage["name"].as_str().unwrap_or("stage"),
            v("mean"),
            v("p95")
        ));
    }
    let zone = &report["landing_zone"];
    if let (Some(east), Some(north)) = (zone["mean_east_m"].as_f64(), zone["mean_north_m"].as_f64())
    {
        text.push_str(&format!(
            "  mean landing {east:.1} m east, {north:.1} m north of the pad (nominal {:.1} m east, {:.1} m north)\n",
            zone["nominal_east_m"].as_f64().unwrap_or(f64::NAN),
            zone["nominal_north_m"].as_f64().unwrap_or(f64::NAN),
        ));
    }
    for e in zone["ellipses"].as_array().into_iter().flatten() {
        let v = |field: &str| e[field].as_f64().unwrap_or(f64::NAN);
        text.push_str(&format!(
            "  {:>2.0} % ellipse: {:.1} × {:.1} m (semi-axes), major axis {:.0}° from north, {:.1} % of landings inside\n",
            100.0 * v("probability"),
            v("semi_major_m"),
            v("semi_minor_m"),
            v("major_axis_azimuth_deg"),
            100.0 * v("fraction_inside"),
        ));
    }
    if let (Some(radius), Some(p)) = (
        zone["radius_m"].as_f64(),
        zone["probability_beyond_radius"].as_f64(),
    ) {
        text.push_str(&format!(
            "  lands beyond {radius:.0} m of the pad: {:.2} % of samples\n",
            100.0 * p
        ));
    }
    if let Some(half) = report["apogee_ci95_half_width_m"].as_f64() {
        text.push_str(&format!("  mean apogee ± {half:.2} m (95 % confidence)\n"));
    }
    text
}
