//! The component tree of a design mapped onto a rocket file: external parts stacked from the
//! tip, attached and internal parts placed from OpenRocket's relative positions (top, middle,
//! bottom, after, absolute), internal parts (tubes, rings, bulkheads, couplers, shock cords,
//! mass components, packed devices, fin tabs) weighed from their geometry and materials,
//! overrides honoured, one motor configuration and one simulation's launch conditions.

use super::xml::Element;
use super::{OrkConfiguration, OrkDesign, OrkError, OrkSimulation, StoredResults};
use std::f64::consts::PI;
use std::fmt::Write as _;
use thrust_parser::{Diagnostic, Severity};

/// A design turned into a rocket file.
#[derive(Debug, Clone, PartialEq)]
pub struct OrkConversion {
    /// The rocket file's text.
    pub toml: String,
    /// What could not be carried over (a component not flown, with its XML line).
    pub warnings: Vec<Diagnostic>,
    /// The simulation whose conditions and configuration it takes (1-based), if any.
    pub simulation: Option<usize>,
    /// That simulation's stored results.
    pub stored: Option<StoredResults>,
}

fn number(text: &str) -> Option<f64> {
    // OpenRocket writes "auto 0.0125" for a radius it computed; the figure is what it used.
    let figure = text.trim().strip_prefix("auto").unwrap_or(text).trim();
    figure.parse::<f64>().ok().filter(|v| v.is_finite())
}

fn value(element: &Element, name: &str) -> Option<f64> {
    element.text_of(name).and_then(number)
}

fn density(element: &Element, name: &str) -> f64 {
    element
        .child(name)
        .and_then(|m| m.attribute("density"))
        .and_then(number)
        .unwrap_or(0.0)
}

fn quoted(text: &str) -> String {
    let clean: String = text.chars().filter(|c| !c.is_control()).take(200).collect();
    format!("\"{}\"", clean.replace('\\', "\\\\").replace('"', "\\\""))
}

fn note(found: &mut Vec<Diagnostic>, element: &Element, message: String) {
    found.push(Diagnostic::new(
        "unsupported_component",
        Severity::Warning,
        format!("line {}: {message}", element.line),
    ));
}

/// Where a component is placed relative to its parent: OpenRocket's method and offset.
fn placement(element: &Element) -> (String, f64) {
    if let Some(offset) = element.child("axialoffset") {
        return (
            offset.attribute("method").unwrap_or("after").to_string(),
            number(&offset.text).unwrap_or(0.0),
        );
    }
    if let Some(position) = element.child("position") {
        return (
            position.attribute("type").unwrap_or("after").to_string(),
            number(&position.text).unwrap_or(0.0),
        );
    }
    ("after".into(), 0.0)
}

/// The absolute fore end of a component of length `length` in a parent at `parent_fore` of
/// `parent_length`; `cursor` is where an "after" component starts.
fn fore_of(
    element: &Element,
    parent_fore: f64,
    parent_length: f64,
    length: f64,
    cursor: f64,
) -> f64 {
    let (method, offset) = placement(element);
    match method.as_str() {
        "top" => parent_fore + offset,
        "middle" => parent_fore + (parent_length - length) / 2.0 + offset,
        "bottom" => parent_fore + parent_length - length + offset,
        "absolute" => offset,
        _ => cursor + offset,
    }
}

/// An external part of the body, its radii resolved.
#[derive(Debug, Clone)]
struct Segment<'a> {
    element: &'a Element,
    stage: usize,
    fore_m: f64,
    length_m: f64,
    fore_radius_m: Option<f64>,
    aft_radius_m: Option<f64>,
}

/// A motor mount with its motors by configuration.
#[derive(Debug, Clone)]
struct Mount {
    aft_m: f64,
    overhang_m: f64,
    count: u32,
    /// (configuration id, manufacturer, designation, delay).
    motors: Vec<(String, String, String, Option<f64>)>,
    ignition_delay_s: f64,
}

/// What one stage becomes.
#[derive(Debug, Clone, Default)]
struct StageOut {
    name: String,
    parts: Vec<String>,
    recovery: Vec<String>,
    mounts: Vec<Mount>,
    dry_mass_override_kg: Option<f64>,
    cd_override: Option<f64>,
    separation_delay_s: f64,
}

fn cluster_count(name: &str) -> u32 {
    match name {
        "single" => 1,
        "double" => 2,
        "3-row" | "triangle" | "3-ring" => 3,
        "square" | "4-row" | "4-ring" => 4,
        "5-ring" => 5,
        "6-ring" | "3x2" => 6,
        "7-ring" => 7,
        "8-ring" => 8,
        "9-square" => 9,
        _ => 1,
    }
}

/// The mass of a tube (or a ring, a disc) of outer and inner radius, kg.
fn tube_kg(density: f64, outer: f64, inner: f64, length: f64) -> f64 {
    density * PI * (outer * outer - inner.clamp(0.0, outer).powi(2)) * length.max(0.0)
}

/// A part's `mass_kg` line: 0 inside a subtree whose mass an ancestor's override holds,
/// else the part's own override shared among its `instances`, else none (computed).
fn push_mass_line(part: &mut String, massless: bool, override_kg: Option<f64>, instances: usize) {
    if massless {
        part.push_str("mass_kg = 0.0\n");
    } else if let Some(kg) = override_kg {
        let _ = writeln!(part, "mass_kg = {:?}", kg / instances as f64);
    }
}

fn mass_part(table: &str, name: &str, mass_kg: f64, position_m: f64) -> Option<String> {
    (mass_kg > 0.0 && mass_kg.is_finite() && position_m.is_finite()).then(|| {
        format!(
            "[[{table}]]\nkind = \"mass\"\nname = {}\nmass_kg = {mass_kg:?}\nposition_m = {position_m:?}\n",
            quoted(name)
        )
    })
}

struct Walker<'a> {
    warnings: Vec<Diagnostic>,
    table: &'a str,
    /// The motor configuration flown: per-configuration deployment, ignition and separation
    /// settings override the component's own.
    config: Option<String>,
}

/// `element`'s per-configuration settings (`deploymentconfiguration` and the like) for
/// `config`, else the element itself.
fn configured<'e>(element: &'e Element, kind: &'e str, config: Option<&str>) -> &'e Element {
    config
        .and_then(|id| {
            element
                .children_named(kind)
                .find(|c| c.attribute("configid") == Some(id))
        })
        .unwrap_or(element)
}

impl Walker<'_> {
    fn overrides(&self, element: &Element) -> (Option<f64>, bool, Option<f64>) {
        let mass = value(element, "overridemass");
        let subtree = element.text_of("overridesubcomponentsmass") == Some("true");
        let cg = value(element, "overridecg");
        (mass, subtree, cg)
    }

    /// The internal and attached components inside a parent at `fore` of `length` and inner
    /// radius `inner`, on a body of outer radius `body_radius`.
    #[allow(clippy::too_many_arguments)]
    fn children(
        &mut self,
        parent: &Element,
        fore: f64,
        length: f64,
        inner: f64,
        body_radius: f64,
        massless: bool,
        out: &mut StageOut,
    ) {
        let Some(list) = parent.child("subcomponents") else {
            return;
        };
        let table = self.table.to_string();
        let siblings: Vec<&Element> = list.children.iter().collect();
        for child in &siblings {
            let (override_kg, subtree, override_cg) = self.overrides(child);
            let name = child.text_of("name").unwrap_or(&child.name).to_string();
            let own_length = match child.name.as_str() {
                "parachute" | "streamer" | "masscomponent" | "shockcord" => {
                    value(child, "packedlength").unwrap_or(0.0)
                }
                "trapezoidfinset" | "ellipticalfinset" => value(child, "rootchord").unwrap_or(0.0),
                "freeformfinset" => child
                    .child("finpoints")
                    .map(|p| {
                        p.children
                            .iter()
                            .filter_map(|q| q.attribute("x").and_then(number))
                            .fold(0.0, f64::max)
                    })
                    .unwrap_or(0.0),
                "railbutton" => value(child, "outerdiameter").unwrap_or(0.01),
                _ => value(child, "length").unwrap_or(0.0),
            };
            let at = fore_of(child, fore, length, own_length, fore);
            let d = density(child, "material");
            let weigh = |computed: f64| -> f64 {
                if massless {
                    0.0
                } else {
                    override_kg.unwrap_or(computed)
                }
            };
            let cg = |geometric: f64| override_cg.map_or(geometric, |c| at + c);
            let push_mass = |out: &mut StageOut, kg: f64, x: f64| {
                if let Some(part) = mass_part(&table, &name, kg, x) {
                    out.parts.push(part);
                }
            };
            match child.name.as_str() {
                "innertube" | "tubecoupler" | "centeringring" | "bulkhead" | "engineblock" => {
                    let outer = match value(child, "outerradius") {
                        Some(r)
                            if child
                                .text_of("outerradius")
                                .is_some_and(|t| !t.trim().eq("auto")) =>
                        {
                            r
                        }
                        _ => inner,
                    };
                    let thickness = value(child, "thickness");
                    let inner_of = match child.name.as_str() {
                        "bulkhead" => 0.0,
                        "centeringring" => match value(child, "innerradius") {
                            Some(r)
                                if child
                                    .text_of("innerradius")
                                    .is_some_and(|t| t.trim() != "auto") =>
                            {
                                r
                            }
                            _ => siblings
                                .iter()
                                .filter(|s| s.name == "innertube")
                                .find_map(|s| value(s, "outerradius"))
                                .unwrap_or(0.0),
                        },
                        _ => thickness.map_or(0.0, |t| outer - t),
                    };
                    // A clustered inner tube is that many tubes.
                    let cluster = child
                        .text_of("clusterconfiguration")
                        .map_or(1, cluster_count);
                    let count =
                        value(child, "instancecount").unwrap_or(1.0).max(1.0) * f64::from(cluster);
                    let kg = tube_kg(d, outer, inner_of, own_length) * count;
                    push_mass(out, weigh(kg), cg(at + own_length / 2.0));
                    if let Some(mount) = child.child("motormount") {
                        let mut motors = Vec::new();
                        for motor in mount.children_named("motor") {
                            let config = motor.attribute("configid").unwrap_or("").to_string();
                            let maker = motor.text_of("manufacturer").unwrap_or("").to_string();
                            let designation =
                                motor.text_of("designation").unwrap_or("").to_string();
                            let delay = motor.text_of("delay").and_then(number);
                            motors.push((config, maker, designation, delay));
                        }
                        let cluster = child
                            .text_of("clusterconfiguration")
                            .map_or(1, cluster_count);
                        let ignition =
                            configured(mount, "ignitionconfiguration", self.config.as_deref());
                        out.mounts.push(Mount {
                            aft_m: at + own_length,
                            overhang_m: value(mount, "overhang").unwrap_or(0.0),
                            count: cluster,
                            motors,
                            ignition_delay_s: value(ignition, "ignitiondelay").unwrap_or(0.0),
                        });
                    }
                    self.children(
                        child,
                        at,
                        own_length,
                        inner_of,
                        body_radius,
                        massless || subtree,
                        out,
                    );
                }
                "masscomponent" => {
                    let kg = value(child, "mass").unwrap_or(0.0);
                    push_mass(out, weigh(kg), cg(at + own_length / 2.0));
                }
                "shockcord" => {
                    let kg = value(child, "cordlength").unwrap_or(0.0) * d;
                    push_mass(out, weigh(kg), cg(at + own_length / 2.0));
                }
                "parachute" | "streamer" => {
                    let line = density(child, "linematerial");
                    let (drag, area_kg) = if child.name == "parachute" {
                        let diameter = value(child, "diameter").unwrap_or(0.0);
                        let cd = value(child, "cd").unwrap_or(0.8);
                        let canopy = PI * diameter * diameter / 4.0;
                        let lines = value(child, "linecount").unwrap_or(0.0)
                            * value(child, "linelength").unwrap_or(0.0)
                            * line;
                        (
                            format!("cd = {cd:?}\ndiameter_m = {diameter:?}\n"),
                            canopy * d + lines,
                        )
                    } else {
                        let (length, width) = (
                            value(child, "striplength").unwrap_or(0.0),
                            value(child, "stripwidth").unwrap_or(0.0),
                        );
                        let cd = value(child, "cd").unwrap_or(0.6);
                        (
                            format!("drag_area_m2 = {:?}\n", cd * length * width),
                            length * width * d,
                        )
                    };
                    let settings =
                        configured(child, "deploymentconfiguration", self.config.as_deref());
                    let event = settings.text_of("deployevent").unwrap_or("ejection");
                    let deploy = match event {
                        "apogee" => "deploy = \"apogee\"\n".to_string(),
                        "altitude" => format!(
                            "deploy = \"altitude\"\ndeploy_altitude_m = {:?}\n",
                            value(settings, "deployaltitude").unwrap_or(200.0).max(1.0)
                        ),
                        "ejection" => "deploy = \"ejection\"\n".to_string(),
                        other => {
                            note(
                                &mut self.warnings,
                                child,
                                format!(
                                    "{name}: deploy event \"{other}\" is not flown (ejection, apogee and altitude are)"
                                ),
                            );
                            continue;
                        }
                    };
                    // OpenRocket's delay after the event: the device's lag.
                    let deploy = match value(settings, "deploydelay").filter(|d| *d > 0.0) {
                        Some(delay) => format!("{deploy}lag_s = {:?}\n", delay.min(60.0)),
                        None => deploy,
                    };
                    let kg = weigh(area_kg);
                    let packed = if kg > 0.0 {
                        format!(
                            "mass_kg = {kg:?}\nposition_m = {:?}\n",
                            cg(at + own_length / 2.0)
                        )
                    } else {
                        String::new()
                    };
                    let recovery_table = table.replace("part", "recovery");
                    out.recovery.push(format!(
                        "[[{recovery_table}]]\nname = {}\n{drag}{deploy}{packed}",
                        quoted(&name)
                    ));
                }
                "launchlug" => {
                    let radius = value(child, "radius").unwrap_or(0.0);
                    let count = value(child, "instancecount")
                        .unwrap_or(1.0)
                        .clamp(1.0, 100.0) as usize;
                    let separation = value(child, "instanceseparation").unwrap_or(0.0);
                    for i in 0..count {
                        let mut part = format!(
                            "[[{table}]]\nkind = \"lug\"\nname = {}\nlength_m = {own_length:?}\ndiameter_m = {:?}\nposition_m = {:?}\ndensity_kgpm3 = {d:?}\n",
                            quoted(&name),
                            2.0 * radius,
                            at + i as f64 * separation
                        );
                        if let Some(t) =
                            value(child, "thickness").filter(|t| *t > 0.0 && *t < radius)
                        {
                            let _ = writeln!(part, "wall_m = {t:?}");
                        }
                        push_mass_line(&mut part, massless, override_kg, count);
                        out.parts.push(part);
                    }
                }
                "railbutton" => {
                    let count = value(child, "instancecount")
                        .unwrap_or(1.0)
                        .clamp(1.0, 100.0) as usize;
                    let separation = value(child, "instanceseparation").unwrap_or(0.0);
                    let diameter = own_length;
                    let positions: Vec<String> = (0..count)
                        .map(|i| format!("{:?}", at + diameter / 2.0 + i as f64 * separation))
                        .collect();
                    let mut part = format!(
                        "[[{table}]]\nkind = \"rail_button\"\nname = {}\npositions_m = [{}]\ndiameter_m = {diameter:?}\nheight_m = {:?}\ndensity_kgpm3 = {d:?}\n",
                        quoted(&name),
                        positions.join(", "),
                        value(child, "height").unwrap_or(0.008)
                    );
                    push_mass_line(&mut part, massless, override_kg, 1);
                    out.parts.push(part);
                }
                "trapezoidfinset" | "ellipticalfinset" | "freeformfinset" => {
                    let count = value(child, "fincount").unwrap_or(3.0).clamp(1.0, 16.0);
                    let thickness = value(child, "thickness").unwrap_or(0.003);
                    let profile = match child.text_of("crosssection") {
                        Some("rounded") => "rounded",
                        Some("airfoil") => "airfoil",
                        _ => "square",
                    };
                    let mut part = format!(
                        "[[{table}]]\nkind = \"fins\"\nname = {}\ncount = {:?}\nthickness_m = {thickness:?}\nprofile = \"{profile}\"\ncant_deg = {:?}\nposition_m = {at:?}\ndensity_kgpm3 = {d:?}\nbody_diameter_m = {:?}\n",
                        quoted(&name),
                        count as u32,
                        value(child, "cant").unwrap_or(0.0).clamp(-15.0, 15.0),
                        2.0 * body_radius
                    );
                    match child.name.as_str() {
                        "trapezoidfinset" => {
                            let _ = write!(
                                part,
                                "root_chord_m = {:?}\ntip_chord_m = {:?}\nspan_m = {:?}\nsweep_m = {:?}\n",
                                value(child, "rootchord").unwrap_or(0.0),
                                value(child, "tipchord").unwrap_or(0.0),
                                value(child, "height").unwrap_or(0.0),
                                value(child, "sweeplength").unwrap_or(0.0)
                            );
                        }
                        "ellipticalfinset" => {
                            let _ = write!(
                                part,
                                "fin_shape = \"elliptical\"\nroot_chord_m = {:?}\nspan_m = {:?}\n",
                                value(child, "rootchord").unwrap_or(0.0),
                                value(child, "height").unwrap_or(0.0)
                            );
                        }
                        _ => {
                            let points: Vec<String> = child
                                .child("finpoints")
                                .map(|p| {
                                    p.children
                                        .iter()
                                        .filter_map(|q| {
                                            Some(format!(
                                                "[{:?}, {:?}]",
                                                q.attribute("x").and_then(number)?,
                                                q.attribute("y").and_then(number)?.max(0.0)
                                            ))
                                        })
                                        .collect()
                                })
                                .unwrap_or_default();
                            let _ = write!(
                                part,
                                "fin_shape = \"freeform\"\npoints_m = [{}]\n",
                                points.join(", ")
                            );
                        }
                    }
                    push_mass_line(&mut part, massless, override_kg, 1);
                    if let Some(c) = override_cg {
                        let _ = writeln!(part, "cg_m = {:?}", at + c);
                    }
                    out.parts.push(part);
                    // Fin tabs, inside the body: their mass at the root's middle (and offset).
                    let (tab_height, tab_length) = (
                        value(child, "tabheight").unwrap_or(0.0),
                        value(child, "tablength").unwrap_or(0.0),
                    );
                    if tab_height > 0.0 && tab_length > 0.0 && override_kg.is_none() && !massless {
                        let shift = value(child, "tabposition").unwrap_or(0.0);
                        let kg = tab_height * tab_length * thickness * d * count;
                        push_mass(out, kg, at + own_length / 2.0 + shift);
                    }
                }
                other => {
                    note(
                        &mut self.warnings,
                        child,
                        format!("{name} ({other}) is not flown"),
                    );
                }
            }
        }
    }
}

fn finish_name(finish: &str) -> &'static str {
    match finish {
        "polished" => "polished",
        "smooth" => "smooth",
        "unfinished" => "unfinished",
        "rough" => "rough",
        _ => "regular_paint",
    }
}

/// The configurations and simulations of a design.
pub(crate) fn describe(root: Element) -> Result<OrkDesign, OrkError> {
    let rocket = root
        .child("rocket")
        .ok_or_else(|| OrkError::new(Some(root.line), "the design has no <rocket>".to_string()))?;
    let mut mounts: Vec<(String, String, String, Option<f64>)> = Vec::new();
    collect_motors(rocket, &mut mounts);
    let configurations = rocket
        .children_named("motorconfiguration")
        .map(|c| {
            let id = c.attribute("configid").unwrap_or("").to_string();
            OrkConfiguration {
                name: c.text_of("name").map(str::to_string),
                default: c.attribute("default") == Some("true"),
                motors: mounts
                    .iter()
                    .filter(|m| m.0 == id)
                    .map(|m| match m.3 {
                        Some(d) => format!("{} {}-{d}", m.1, m.2),
                        None => format!("{} {}", m.1, m.2),
                    })
                    .collect(),
                id,
            }
        })
        .collect();
    let simulations = root
        .child("simulations")
        .map(|s| {
            s.children_named("simulation")
                .enumerate()
                .map(|(i, sim)| OrkSimulation {
                    index: i + 1,
                    name: sim.text_of("name").unwrap_or("").to_string(),
                    configuration: sim
                        .child("conditions")
                        .and_then(|c| c.text_of("configid"))
                        .map(str::to_string),
                    results: sim.child("flightdata").map(|f| {
                        let a = |k: &str| f.attribute(k).and_then(number);
                        StoredResults {
                            apogee_m: a("maxaltitude"),
                            max_speed_mps: a("maxvelocity"),
                            apogee_time_s: a("timetoapogee"),
                            optimal_delay_s: a("optimumdelay"),
                            landing_speed_mps: a("groundhitvelocity"),
                            max_mach: a("maxmach"),
                            rail_exit_speed_mps: a("launchrodvelocity"),
                        }
                    }),
                })
                .collect()
        })
        .unwrap_or_default();
    Ok(OrkDesign {
        name: rocket.text_of("name").map(str::to_string),
        format_version: root.attribute("version").map(str::to_string),
        creator: root.attribute("creator").map(str::to_string),
        configurations,
        simulations,
        root,
    })
}

fn collect_motors(element: &Element, out: &mut Vec<(String, String, String, Option<f64>)>) {
    for child in &element.children {
        if child.name == "motormount" {
            for motor in child.children_named("motor") {
                out.push((
                    motor.attribute("configid").unwrap_or("").to_string(),
                    motor.text_of("manufacturer").unwrap_or("").to_string(),
                    motor.text_of("designation").unwrap_or("").to_string(),
                    motor.text_of("delay").and_then(number),
                ));
            }
        }
        collect_motors(child, out);
    }
}

impl OrkDesign {
    /// The simulation `which` names: its 1-based index or its name.
    pub fn simulation(&self, which: &str) -> Result<&OrkSimulation, OrkError> {
        let by_index = which
            .parse::<usize>()
            .ok()
            .and_then(|i| self.simulations.iter().find(|s| s.index == i));
        by_index
            .or_else(|| self.simulations.iter().find(|s| s.name == which))
            .ok_or_else(|| {
                let names: Vec<String> = self
                    .simulations
                    .iter()
                    .map(|s| format!("{} \"{}\"", s.index, s.name))
                    .collect();
                OrkError::new(
                    None,
                    format!(
                        "no simulation \"{which}\"; the design has {}",
                        if names.is_empty() {
                            "none".into()
                        } else {
                            names.join(", ")
                        }
                    ),
                )
            })
    }

    /// The equivalent rocket file: with `simulation`, that stored simulation's configuration
    /// and launch conditions; without, the default configuration (else the first) and
    /// OpenRocket's default launch (a 1 m rod, no wind).
    pub fn to_toml(&self, simulation: Option<&str>) -> Result<OrkConversion, OrkError> {
        let simulation = simulation.map(|s| self.simulation(s)).transpose()?;
        let rocket = self
            .root
            .child("rocket")
            .ok_or_else(|| OrkError::new(None, "the design has no <rocket>".to_string()))?;
        let config = simulation
            .and_then(|s| s.configuration.clone())
            .or_else(|| {
                self.configurations
                    .iter()
                    .find(|c| c.default)
                    .map(|c| c.id.clone())
            })
            .or_else(|| self.configurations.first().map(|c| c.id.clone()));
        let stage_elements: Vec<&Element> = rocket
            .child("subcomponents")
            .map(|s| s.children_named("stage").collect())
            .unwrap_or_default();
        if stage_elements.is_empty() {
            return Err(OrkError::new(
                Some(rocket.line),
                "the design has no stage".to_string(),
            ));
        }
        let staged = stage_elements.len() > 1;
        let table = if staged { "stage.part" } else { "part" };
        let mut walker = Walker {
            warnings: Vec::new(),
            table,
            config: config.clone(),
        };
        // The body: every stage's external parts in order from the tip.
        let mut segments: Vec<Segment<'_>> = Vec::new();
        let mut cursor = 0.0;
        for (k, stage) in stage_elements.iter().enumerate() {
            let Some(list) = stage.child("subcomponents") else {
                continue;
            };
            for component in &list.children {
                let (fore, aft) = match component.name.as_str() {
                    "nosecone" => (Some(0.0), value(component, "aftradius")),
                    "bodytube" => (value(component, "radius"), value(component, "radius")),
                    "transition" => (
                        value(component, "foreradius"),
                        value(component, "aftradius"),
                    ),
                    "stage" => continue,
                    other => {
                        let name = component.text_of("name").unwrap_or(other);
                        note(
                            &mut walker.warnings,
                            component,
                            format!("{name} ({other}) at the top of a stage is not flown"),
                        );
                        continue;
                    }
                };
                let length = value(component, "length").unwrap_or(0.0).max(0.0);
                let at = fore_of(component, cursor, 0.0, length, cursor);
                segments.push(Segment {
                    element: component,
                    stage: k,
                    fore_m: at,
                    length_m: length,
                    fore_radius_m: fore,
                    aft_radius_m: aft,
                });
                cursor = at + length;
            }
        }
        // "auto" radii: from the neighbours, as OpenRocket takes them (the figure written
        // after "auto" may be stale; it is used only when no neighbour settles it).
        let is_auto =
            |e: &Element, key: &str| e.text_of(key).is_some_and(|t| t.trim().starts_with("auto"));
        let mut settled: Vec<(bool, bool)> = segments
            .iter()
            .map(|s| {
                let e = s.element;
                match e.name.as_str() {
                    "nosecone" => (true, !is_auto(e, "aftradius")),
                    "bodytube" => {
                        let fixed = !is_auto(e, "radius");
                        (fixed, fixed)
                    }
                    _ => (!is_auto(e, "foreradius"), !is_auto(e, "aftradius")),
                }
            })
            .collect();
        for _ in 0..segments.len() + 1 {
            for i in 0..segments.len() {
                let previous = i
                    .checked_sub(1)
                    .filter(|&j| settled[j].1)
                    .and_then(|j| segments[j].aft_radius_m);
                let next = segments
                    .get(i + 1)
                    .filter(|_| settled.get(i + 1).is_some_and(|s| s.0))
                    .and_then(|s| s.fore_radius_m);
                if segments[i].element.name == "bodytube" {
                    if !settled[i].0
                        && let Some(r) = previous.or(next)
                    {
                        segments[i].fore_radius_m = Some(r);
                        segments[i].aft_radius_m = Some(r);
                        settled[i] = (true, true);
                    }
                    continue;
                }
                if !settled[i].0
                    && let Some(r) = previous
                {
                    segments[i].fore_radius_m = Some(r);
                    settled[i].0 = true;
                }
                if !settled[i].1
                    && let Some(r) = next
                {
                    segments[i].aft_radius_m = Some(r);
                    settled[i].1 = true;
                }
            }
        }
        for i in 0..segments.len() {
            if segments[i].aft_radius_m.is_none() {
                let next = segments
                    .get(i + 1)
                    .and_then(|s| s.fore_radius_m.or(s.aft_radius_m));
                let previous = i.checked_sub(1).and_then(|j| segments[j].aft_radius_m);
                segments[i].aft_radius_m = next.or(previous);
            }
            if segments[i].fore_radius_m.is_none() {
                let previous = i.checked_sub(1).and_then(|j| segments[j].aft_radius_m);
                segments[i].fore_radius_m = previous.or(segments[i].aft_radius_m);
            }
            if segments[i].element.name == "bodytube" {
                let r = segments[i].fore_radius_m.or(segments[i].aft_radius_m);
                segments[i].fore_radius_m = r;
                segments[i].aft_radius_m = r;
            }
        }
        let mut stages: Vec<StageOut> = stage_elements
            .iter()
            .map(|s| {
                let (mass, subtree, _) = walker.overrides(s);
                StageOut {
                    name: s.text_of("name").unwrap_or("stage").to_string(),
                    dry_mass_override_kg: mass.filter(|_| subtree),
                    cd_override: value(s, "overridecd")
                        .filter(|_| s.text_of("overridesubcomponentscd") == Some("true")),
                    separation_delay_s: value(
                        configured(s, "separationconfiguration", config.as_deref()),
                        "separationdelay",
                    )
                    .unwrap_or(0.0),
                    ..StageOut::default()
                }
            })
            .collect();
        let mut finishes: Vec<&str> = Vec::new();
        for segment in &segments {
            let e = segment.element;
            let out = &mut stages[segment.stage];
            let name = e.text_of("name").unwrap_or(&e.name).to_string();
            let (override_kg, subtree, override_cg) = walker.overrides(e);
            let d = density(e, "material");
            let (fore_r, aft_r) = (
                segment.fore_radius_m.unwrap_or(0.0),
                segment.aft_radius_m.unwrap_or(0.0),
            );
            if let Some(f) = e.text_of("finish") {
                finishes.push(finish_name(f));
            }
            let shape = e.text_of("shape").unwrap_or("conical");
            let parameter = value(e, "shapeparameter");
            let wall = value(e, "thickness").filter(|t| *t > 0.0 && *t < fore_r.max(aft_r));
            let mut part = match e.name.as_str() {
                "nosecone" => format!(
                    "[[{table}]]\nkind = \"nose\"\nname = {}\nshape = \"{shape}\"\nlength_m = {:?}\ndiameter_m = {:?}\n",
                    quoted(&name),
                    segment.length_m,
                    2.0 * aft_r
                ),
                "bodytube" => format!(
                    "[[{table}]]\nkind = \"body\"\nname = {}\nlength_m = {:?}\ndiameter_m = {:?}\n",
                    quoted(&name),
                    segment.length_m,
                    2.0 * aft_r
                ),
                _ => format!(
                    "[[{table}]]\nkind = \"transition\"\nname = {}\nshape = \"{shape}\"\nlength_m = {:?}\nfore_diameter_m = {:?}\naft_diameter_m = {:?}\n",
                    quoted(&name),
                    segment.length_m,
                    2.0 * fore_r,
                    2.0 * aft_r
                ),
            };
            if e.name != "bodytube"
                && let Some(p) = parameter
                && shape != "conical"
                && shape != "ellipsoid"
            {
                let _ = writeln!(part, "shape_parameter = {p:?}");
            }
            if let Some(t) = wall {
                let _ = writeln!(part, "wall_m = {t:?}");
            }
            let _ = writeln!(part, "density_kgpm3 = {d:?}");
            if let Some(kg) = override_kg {
                let _ = writeln!(part, "mass_kg = {kg:?}");
            }
            if let Some(c) = override_cg {
                let _ = writeln!(part, "cg_m = {:?}", segment.fore_m + c);
            }
            out.parts.push(part);
            // Shoulders: tubes inside the neighbours, capped or not.
            let massless = subtree && override_kg.is_some();
            for (side, radius_key, length_key, thickness_key, capped_key) in [
                (
                    "aft",
                    "aftshoulderradius",
                    "aftshoulderlength",
                    "aftshoulderthickness",
                    "aftshouldercapped",
                ),
                (
                    "fore",
                    "foreshoulderradius",
                    "foreshoulderlength",
                    "foreshoulderthickness",
                    "foreshouldercapped",
                ),
            ] {
                let (Some(radius), Some(length)) = (value(e, radius_key), value(e, length_key))
                else {
                    continue;
                };
                if radius <= 0.0 || length <= 0.0 || massless {
                    continue;
                }
                let thickness = value(e, thickness_key).unwrap_or(radius).min(radius);
                let ring = tube_kg(d, radius, radius - thickness, length);
                let cap = if e.text_of(capped_key) == Some("true") {
                    tube_kg(d, radius - thickness, 0.0, thickness)
                } else {
                    0.0
                };
                let (start, end) = if side == "aft" {
                    let base = segment.fore_m + segment.length_m;
                    (base, base + length)
                } else {
                    (segment.fore_m - length, segment.fore_m)
                };
                let cap_x = if side == "aft" {
                    end - thickness / 2.0
                } else {
                    start + thickness / 2.0
                };
                let total = ring + cap;
                if total > 0.0 {
                    let x = (ring * (start + end) / 2.0 + cap * cap_x) / total;
                    if let Some(p) = mass_part(table, &format!("{name} shoulder"), total, x) {
                        out.parts.push(p);
                    }
                }
            }
            let inner = wall.map_or(aft_r, |t| aft_r - t);
            walker.children(
                e,
                segment.fore_m,
                segment.length_m,
                inner,
                aft_r,
                massless,
                out,
            );
        }
        // The motors of the configuration, by stage.
        let mut motor_tables = Vec::new();
        for (k, out) in stages.iter().enumerate() {
            let mut flown = out.mounts.iter().filter_map(|mount| {
                let motor = mount
                    .motors
                    .iter()
                    .find(|m| Some(&m.0) == config.as_ref())?;
                Some((mount, motor))
            });
            let first = flown.next();
            if flown.next().is_some() {
                walker.warnings.push(Diagnostic::new(
                    "unsupported_component",
                    Severity::Warning,
                    format!(
                        "stage {}: several motor mounts fire; only the first is flown",
                        out.name
                    ),
                ));
            }
            let table = if staged { "[stage.motor]" } else { "[motor]" };
            motor_tables.push(first.map(|(mount, (_, maker, designation, delay))| {
                let mut text = format!(
                    "{table}\nname = {}\nposition_m = {:?}\n",
                    quoted(&format!("{maker} {designation}")),
                    mount.aft_m + mount.overhang_m
                );
                if let Some(d) = delay {
                    let _ = writeln!(text, "delay_s = {d:?}");
                }
                if mount.count > 1 {
                    let _ = writeln!(text, "count = {:?}", mount.count);
                }
                (text, mount.ignition_delay_s, k)
            }));
        }
        if motor_tables.iter().all(Option::is_none) {
            return Err(OrkError::new(
                None,
                format!(
                    "the {} has no motor (configure one in OpenRocket, or choose a simulation that has one: --simulation N)",
                    config
                        .as_ref()
                        .map_or("design".into(), |c| format!("configuration {c}"))
                ),
            ));
        }
        let finish = finishes
            .iter()
            .max_by_key(|f| finishes.iter().filter(|g| g == f).count())
            .copied()
            .unwrap_or("regular_paint");
        // The text, top stage last (the rocket file lists the booster first).
        let mut toml = String::new();
        let _ = writeln!(
            toml,
            "# Converted from an OpenRocket design ({}, format {}){}.",
            self.creator.as_deref().unwrap_or("OpenRocket"),
            self.format_version.as_deref().unwrap_or("?"),
            simulation.map_or(String::new(), |s| format!(
                ", simulation {} \"{}\"",
                s.index, s.name
            ))
        );
        if let Some(name) = &self.name {
            let _ = writeln!(toml, "name = {}", quoted(name));
        }
        let order: Vec<usize> = (0..stages.len()).rev().collect();
        for &k in &order {
            let out = &stages[k];
            toml.push('\n');
            if staged {
                let _ = writeln!(
                    toml,
                    "[[stage]]\nname = {}\nfinish = \"{finish}\"",
                    quoted(&out.name)
                );
                if k + 1 < stages.len() {
                    // A stage below another: its separation.
                    if out.separation_delay_s > 0.0 {
                        let _ = writeln!(toml, "separation_delay_s = {:?}", out.separation_delay_s);
                    }
                } else if out.separation_delay_s > 0.0 {
                    let _ = writeln!(toml, "separation_delay_s = {:?}", out.separation_delay_s);
                }
                if k < stages.len() - 1 {
                    // not the booster: its motor lights after the stage below separates
                }
                if k != stages.len() - 1
                    && let Some(Some((_, ignition, _))) = motor_tables.get(k)
                    && *ignition > 0.0
                {
                    let _ = writeln!(toml, "ignition_delay_s = {ignition:?}");
                }
            } else {
                let _ = writeln!(toml, "[rocket]\nfinish = \"{finish}\"");
            }
            if let Some(mass) = out.dry_mass_override_kg {
                let _ = writeln!(toml, "dry_mass_kg = {mass:?}");
            }
            if let Some(cd) = out.cd_override {
                let _ = writeln!(toml, "cd = {cd:?}");
            }
            for part in &out.parts {
                toml.push('\n');
                toml.push_str(part);
            }
            if let Some(Some((motor, _, _))) = motor_tables.get(k) {
                toml.push('\n');
                toml.push_str(motor);
            }
            for device in &out.recovery {
                toml.push('\n');
                toml.push_str(device);
            }
        }
        // The launch as the simulation has it.
        let conditions = simulation.and_then(|s| {
            self.root
                .child("simulations")?
                .children_named("simulation")
                .nth(s.index - 1)?
                .child("conditions")
        });
        let c = |k: &str| conditions.and_then(|c| value(c, k));
        let rod_angle = c("launchrodangle").unwrap_or(0.0).clamp(0.0, 89.0);
        let length = c("launchrodlength").unwrap_or(1.0).clamp(0.0, 1e4);
        let _ = write!(
            toml,
            "\n[launch]\nrail_length_m = {length:?}\nrail_effective_length_m = {length:?}  # OpenRocket: the whole rod length is guided\nelevation_deg = {:?}\nheading_deg = {:?}\nsite_altitude_m = {:?}\n",
            90.0 - rod_angle,
            c("launchroddirection").unwrap_or(0.0).rem_euclid(360.0),
            c("launchaltitude").unwrap_or(0.0).clamp(-1000.0, 1e5)
        );
        let wind = c("windaverage").unwrap_or(0.0).clamp(0.0, 100.0);
        if wind > 0.0 {
            let _ = write!(
                toml,
                "\n[environment]\nwind_mps = {wind:?}\nwind_from_deg = {:?}\n",
                c("winddirection")
                    .unwrap_or(0.0)
                    .to_degrees()
                    .rem_euclid(360.0)
            );
        }
        if rod_angle > 0.0 || staged {
            toml.push_str("\n[simulation]\nmodel = \"3dof\"\n");
        }
        Ok(OrkConversion {
            toml,
            warnings: walker.warnings,
            simulation: simulation.map(|s| s.index),
            stored: simulation.and_then(|s| s.results),
        })
    }
}
