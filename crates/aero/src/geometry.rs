//! The airframe's geometry resolved from its parts: where each part sits, its mass, CG and
//! inertia, and the fin sets' planform integrals (mean aerodynamic chord and the rest).

use crate::{AeroError, AirframeSpec, FinOutline, FinProfile, FinSet, PartKind, Profile, Shape};
use std::f64::consts::PI;

/// Slices along a body part, and strips across a fin, for the numerical integrals.
const SLICES: usize = 200;
/// A nose longer than this many diameters is refused (a unit slip, not a rocket).
pub const MAX_NOSE_FINENESS: f64 = 40.0;
/// Ends that must meet (a transition and its neighbour) may differ by this much, m.
const MEET_TOLERANCE_M: f64 = 5e-4;

/// Mass, CG and the two moments of inertia (about the CG).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct MassProperties {
    /// Mass, kg.
    pub mass_kg: f64,
    /// CG from the nose tip, m.
    pub cg_m: f64,
    /// About a transverse axis through the CG (pitch and yaw), kg·m².
    pub inertia_longitudinal_kgm2: f64,
    /// About the rocket's axis, kg·m².
    pub inertia_roll_kgm2: f64,
}

impl MassProperties {
    /// Several bodies as one (parallel-axis theorem).
    ///
    /// ```
    /// use thrust_aero::MassProperties;
    /// let point = |m, x| MassProperties { mass_kg: m, cg_m: x, ..MassProperties::default() };
    /// let both = MassProperties::combine(&[point(1.0, 0.0), point(1.0, 2.0)]);
    /// assert_eq!((both.mass_kg, both.cg_m, both.inertia_longitudinal_kgm2), (2.0, 1.0, 2.0));
    /// ```
    pub fn combine(items: &[MassProperties]) -> MassProperties {
        let mass_kg: f64 = items.iter().map(|p| p.mass_kg).sum();
        if mass_kg <= 0.0 {
            return MassProperties::default();
        }
        let cg_m = items.iter().map(|p| p.mass_kg * p.cg_m).sum::<f64>() / mass_kg;
        MassProperties {
            mass_kg,
            cg_m,
            inertia_longitudinal_kgm2: items
                .iter()
                .map(|p| p.inertia_longitudinal_kgm2 + p.mass_kg * (p.cg_m - cg_m).powi(2))
                .sum(),
            inertia_roll_kgm2: items.iter().map(|p| p.inertia_roll_kgm2).sum(),
        }
    }

    /// The same body `k` times as heavy (its CG kept): a density applied, a cluster counted,
    /// an override's mass.
    ///
    /// ```
    /// use thrust_aero::MassProperties;
    /// let rod = MassProperties::cylinder(2.0, 0.0, 1.0, 0.1, 0.0).scaled(0.5);
    /// assert_eq!((rod.mass_kg, rod.cg_m), (1.0, 0.5));
    /// ```
    pub fn scaled(self, k: f64) -> MassProperties {
        MassProperties {
            mass_kg: self.mass_kg * k,
            cg_m: self.cg_m,
            inertia_longitudinal_kgm2: self.inertia_longitudinal_kgm2 * k,
            inertia_roll_kgm2: self.inertia_roll_kgm2 * k,
        }
    }

    /// The same body weighing `mass_kg` instead (a mass override): the CG kept, the inertias
    /// in proportion (none for a body that weighed nothing).
    ///
    /// ```
    /// use thrust_aero::MassProperties;
    /// let rod = MassProperties::cylinder(2.0, 0.0, 1.0, 0.1, 0.0).with_mass(3.0);
    /// assert_eq!((rod.mass_kg, rod.cg_m), (3.0, 0.5));
    /// assert_eq!(MassProperties::default().with_mass(1.0).inertia_roll_kgm2, 0.0);
    /// ```
    pub fn with_mass(self, mass_kg: f64) -> MassProperties {
        let ratio = if self.mass_kg > 0.0 {
            mass_kg / self.mass_kg
        } else {
            0.0
        };
        MassProperties {
            mass_kg,
            ..self.scaled(ratio)
        }
    }

    /// A solid (or, with `inner_radius_m`, hollow) cylinder along the axis from `fore_m`
    /// over `length_m`.
    ///
    /// ```
    /// use thrust_aero::MassProperties;
    /// let rod = MassProperties::cylinder(2.0, 0.0, 1.0, 0.1, 0.0);
    /// assert!((rod.inertia_longitudinal_kgm2 - 2.0 * (0.01 / 4.0 + 1.0 / 12.0)).abs() < 1e-15);
    /// assert!((rod.inertia_roll_kgm2 - 0.01).abs() < 1e-15);
    /// ```
    pub fn cylinder(
        mass_kg: f64,
        fore_m: f64,
        length_m: f64,
        outer_radius_m: f64,
        inner_radius_m: f64,
    ) -> MassProperties {
        let radii = outer_radius_m.powi(2) + inner_radius_m.powi(2);
        MassProperties {
            mass_kg,
            cg_m: fore_m + length_m / 2.0,
            inertia_longitudinal_kgm2: mass_kg * (radii / 4.0 + length_m.powi(2) / 12.0),
            inertia_roll_kgm2: mass_kg * radii / 2.0,
        }
    }
}

/// One part's mass properties, by its index in the spec.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartMass {
    /// The part's index in the spec.
    pub part: usize,
    /// Its mass, CG and inertias.
    pub mass: MassProperties,
}

/// An external part's place in the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Segment {
    pub(crate) part: usize,
    pub(crate) fore_m: f64,
    pub(crate) profile: Profile,
    pub(crate) volume_m3: f64,
    pub(crate) wet_area_m2: f64,
    /// Angle of the surface to the axis at the aft end, rad (the joint angle of a nose).
    pub(crate) aft_slope_rad: f64,
}

impl Segment {
    pub(crate) fn aft_m(&self) -> f64 {
        self.fore_m + self.profile.length_m
    }
}

/// A fin set's planform integrals (one fin) and placement.
#[derive(Debug, Clone, PartialEq)]
pub struct FinGeometry {
    /// The part's index in the spec.
    pub part: usize,
    /// Number of fins.
    pub count: u32,
    /// One fin's area (one side), m².
    pub area_m2: f64,
    /// Span, m.
    pub span_m: f64,
    /// Mean aerodynamic chord, m.
    pub mac_m: f64,
    /// The MAC's leading edge, from the nose tip, m.
    pub mac_leading_edge_m: f64,
    /// The MAC's spanwise position from the root, m.
    pub mac_span_position_m: f64,
    /// Cosine of the mid-chord sweep angle.
    pub cos_midchord_sweep: f64,
    /// Cosine of the leading-edge sweep angle.
    pub cos_leading_edge_sweep: f64,
    /// Thickness, m.
    pub thickness_m: f64,
    /// Cross-section.
    pub profile: FinProfile,
    /// Body radius at the root, m.
    pub body_radius_m: f64,
    /// Root chord's leading edge, from the nose tip, m.
    pub root_leading_edge_m: f64,
    /// The outline, from the nose tip and the body surface, m.
    pub outline_m: Vec<(f64, f64)>,
    /// Cant angle, rad.
    pub cant_rad: f64,
    /// ∫ c(ξ) ξ² dξ over one fin, ξ the distance from the rocket's axis (the roll damping's
    /// integral), m⁴.
    pub roll_damping_integral_m4: f64,
}

/// A launch guide's drag geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Guide {
    /// Where the guide stops holding the rocket on the rail, from the nose tip: a lug's aft
    /// end, a button's centre, m.
    pub(crate) release_m: f64,
    pub(crate) length_m: f64,
    pub(crate) outer_radius_m: f64,
    pub(crate) inner_radius_m: f64,
    /// Frontal area for buttons (diameter × height); `None` for a lug.
    pub(crate) frontal_area_m2: Option<f64>,
}

/// A rocket's airframe, resolved: geometry, mass and the integrals the aerodynamics use.
#[derive(Debug, Clone, PartialEq)]
pub struct Airframe {
    pub(crate) segments: Vec<Segment>,
    pub(crate) fins: Vec<FinGeometry>,
    pub(crate) guides: Vec<Guide>,
    pub(crate) masses: Vec<PartMass>,
    pub(crate) names: Vec<String>,
    pub(crate) kinds: Vec<&'static str>,
    pub(crate) length_m: f64,
    pub(crate) reference_diameter_m: f64,
    pub(crate) roughness_m: f64,
    pub(crate) body_wet_area_m2: f64,
    pub(crate) max_diameter_m: f64,
}

fn positive(part: usize, key: &'static str, value: f64, what: &str) -> Result<f64, AeroError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(AeroError::at(
            part,
            key,
            format!("{key} must be above 0 m ({what}); it is {value}"),
        ))
    }
}

fn non_negative(part: usize, key: &'static str, value: f64) -> Result<f64, AeroError> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(AeroError::at(
            part,
            key,
            format!("{key} must be 0 or more; it is {value}"),
        ))
    }
}

/// A shell of revolution (solid without a wall): mass properties per unit density, by slices.
fn shell(profile: &Profile, fore_m: f64, wall_m: Option<f64>) -> MassProperties {
    let dx = profile.length_m / SLICES as f64;
    let mut items = Vec::with_capacity(SLICES);
    for i in 0..SLICES {
        let x = (i as f64 + 0.5) * dx;
        let outer = profile.radius(x);
        let slope = (profile.radius((x + dx / 2.0).min(profile.length_m))
            - profile.radius((x - dx / 2.0).max(0.0)))
            / dx;
        let inner = wall_m.map_or(0.0, |t| (outer - t * (1.0 + slope * slope).sqrt()).max(0.0));
        let mass = PI * (outer * outer - inner * inner) * dx;
        items.push(MassProperties::cylinder(
            mass,
            fore_m + x - dx / 2.0,
            dx,
            outer,
            inner,
        ));
    }
    MassProperties::combine(&items)
}

/// Volume, wetted area and aft joint angle of a profile.
fn profile_integrals(profile: &Profile) -> (f64, f64, f64) {
    let dx = profile.length_m / SLICES as f64;
    let (mut volume, mut wet) = (0.0, 0.0);
    for i in 0..SLICES {
        let (x0, x1) = (i as f64 * dx, (i + 1) as f64 * dx);
        let (r0, r1) = (profile.radius(x0), profile.radius(x1));
        volume += PI * dx * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0;
        wet += PI * (r0 + r1) * dx.hypot(r1 - r0);
    }
    let h = profile.length_m * 1e-4;
    let slope = (profile.radius(profile.length_m) - profile.radius(profile.length_m - h)) / h;
    (volume, wet, slope.atan())
}

/// A fin's chord at height `y`: leading edge and the chord from it to the trailing edge (the
/// jagged-edge rule), and the length actually inside the fin.
fn chord_at(outline: &FinOutline, y: f64) -> (f64, f64, f64) {
    match outline {
        FinOutline::Trapezoidal {
            root_chord_m,
            tip_chord_m,
            span_m,
            sweep_m,
        } => {
            let u = y / span_m;
            let chord = root_chord_m + (tip_chord_m - root_chord_m) * u;
            (sweep_m * u, chord, chord)
        }
        FinOutline::Elliptical {
            root_chord_m,
            span_m,
        } => {
            let half = (1.0 - (y / span_m).powi(2)).max(0.0).sqrt();
            (
                root_chord_m / 2.0 * (1.0 - half),
                root_chord_m * half,
                root_chord_m * half,
            )
        }
        FinOutline::FreeForm { points_m } => {
            let mut crossings = Vec::new();
            let closed = points_m.iter().zip(points_m.iter().cycle().skip(1));
            for (&(x0, y0), &(x1, y1)) in closed.take(points_m.len()) {
                if (y0 <= y && y < y1) || (y1 <= y && y < y0) {
                    crossings.push(x0 + (y - y0) / (y1 - y0) * (x1 - x0));
                }
            }
            crossings.sort_by(f64::total_cmp);
            let (Some(&first), Some(&last)) = (crossings.first(), crossings.last()) else {
                return (0.0, 0.0, 0.0);
            };
            let inside: f64 = crossings
                .chunks(2)
                .map(|c| c.get(1).map_or(0.0, |b| b - c[0]))
                .sum();
            (first, last - first, inside)
        }
    }
}

fn fin_span(outline: &FinOutline) -> f64 {
    match outline {
        FinOutline::Trapezoidal { span_m, .. } | FinOutline::Elliptical { span_m, .. } => *span_m,
        FinOutline::FreeForm { points_m } => points_m.iter().map(|p| p.1).fold(0.0, f64::max),
    }
}

fn fin_outline_points(outline: &FinOutline) -> Vec<(f64, f64)> {
    match outline {
        FinOutline::Trapezoidal {
            root_chord_m,
            tip_chord_m,
            span_m,
            sweep_m,
        } => vec![
            (0.0, 0.0),
            (*sweep_m, *span_m),
            (sweep_m + tip_chord_m, *span_m),
            (*root_chord_m, 0.0),
        ],
        FinOutline::Elliptical {
            root_chord_m,
            span_m,
        } => (0..=48)
            .map(|i| {
                let a = PI * f64::from(i) / 48.0;
                (root_chord_m / 2.0 * (1.0 - a.cos()), span_m * a.sin())
            })
            .collect(),
        FinOutline::FreeForm { points_m } => points_m.clone(),
    }
}

fn check_fins(part: usize, fins: &FinSet) -> Result<(), AeroError> {
    match &fins.outline {
        FinOutline::Trapezoidal {
            root_chord_m,
            tip_chord_m,
            span_m,
            sweep_m,
        } => {
            positive(part, "root_chord_m", *root_chord_m, "a fin's root chord")?;
            non_negative(part, "tip_chord_m", *tip_chord_m)?;
            positive(part, "span_m", *span_m, "a fin with no span has no area")?;
            if !sweep_m.is_finite() {
                return Err(AeroError::at(part, "sweep_m", "sweep_m must be a number"));
            }
        }
        FinOutline::Elliptical {
            root_chord_m,
            span_m,
        } => {
            positive(part, "root_chord_m", *root_chord_m, "a fin's root chord")?;
            positive(part, "span_m", *span_m, "a fin with no span has no area")?;
        }
        FinOutline::FreeForm { points_m } => {
            if points_m.len() < 3 || points_m.len() > crate::MAX_FIN_POINTS {
                return Err(AeroError::at(
                    part,
                    "points_m",
                    format!(
                        "a free-form fin needs 3 to {} points; it has {}",
                        crate::MAX_FIN_POINTS,
                        points_m.len()
                    ),
                ));
            }
            if points_m
                .iter()
                .any(|p| !p.0.is_finite() || !p.1.is_finite() || p.1 < 0.0)
            {
                return Err(AeroError::at(
                    part,
                    "points_m",
                    "free-form points are numbers with y ≥ 0 (outward from the body)",
                ));
            }
            let (first, last) = (points_m[0], points_m[points_m.len() - 1]);
            if first != (0.0, 0.0) || last.1 != 0.0 || last.0 <= 0.0 {
                return Err(AeroError::at(
                    part,
                    "points_m",
                    "a free-form outline runs from the root's leading edge [0, 0] out and back to its trailing edge [root chord, 0]",
                ));
            }
            if fin_span(&fins.outline) <= 0.0 {
                return Err(AeroError::at(part, "points_m", "the outline has no span"));
            }
        }
    }
    if !(1..=16).contains(&fins.count) {
        return Err(AeroError::at(
            part,
            "count",
            format!("a fin set has 1 to 16 fins; it has {}", fins.count),
        ));
    }
    non_negative(part, "thickness_m", fins.thickness_m)?;
    if !fins.position_m.is_finite() {
        return Err(AeroError::at(
            part,
            "position_m",
            "position_m must be a number",
        ));
    }
    if !fins.cant_deg.is_finite() || fins.cant_deg.abs() > 15.0 {
        return Err(AeroError::at(
            part,
            "cant_deg",
            "cant_deg lies between -15 and 15 degrees",
        ));
    }
    if let Some(d) = fins.body_diameter_m {
        positive(part, "body_diameter_m", d, "the body under the fins")?;
    }
    Ok(())
}

impl Airframe {
    /// Resolves `spec`: each external part stacked from the tip, every part's mass and the
    /// integrals of the aerodynamics. Every part is checked; a bad value is an error naming
    /// the part and key.
    pub fn new(spec: &AirframeSpec) -> Result<Airframe, AeroError> {
        if spec.parts.len() > crate::MAX_PARTS {
            return Err(AeroError {
                part: None,
                key: None,
                message: format!("at most {} parts", crate::MAX_PARTS),
            });
        }
        let mut segments: Vec<Segment> = Vec::new();
        let mut fore_m = 0.0;
        for (index, part) in spec.parts.iter().enumerate() {
            let profile = match &part.kind {
                PartKind::Nose {
                    shape,
                    parameter,
                    length_m,
                    diameter_m,
                } => {
                    if !segments.is_empty() {
                        return Err(AeroError::at(
                            index,
                            "kind",
                            "a nose cone comes first among the external parts (nose, body, transition)",
                        ));
                    }
                    let length = positive(index, "length_m", *length_m, "a nose's length")?;
                    let diameter = positive(index, "diameter_m", *diameter_m, "a nose's base")?;
                    if length > MAX_NOSE_FINENESS * diameter {
                        return Err(AeroError::at(
                            index,
                            "length_m",
                            format!(
                                "a nose {length} m long on a {diameter} m base is over {MAX_NOSE_FINENESS} diameters: a unit slip?"
                            ),
                        ));
                    }
                    check_parameter(index, *shape, *parameter)?;
                    Profile {
                        shape: *shape,
                        parameter: *parameter,
                        length_m: length,
                        fore_radius_m: 0.0,
                        aft_radius_m: diameter / 2.0,
                    }
                }
                PartKind::Body {
                    length_m,
                    diameter_m,
                } => {
                    let length = positive(index, "length_m", *length_m, "a body tube's length")?;
                    let radius = positive(index, "diameter_m", *diameter_m, "a body tube")? / 2.0;
                    Profile {
                        shape: Shape::Conical,
                        parameter: 0.0,
                        length_m: length,
                        fore_radius_m: radius,
                        aft_radius_m: radius,
                    }
                }
                PartKind::Transition {
                    shape,
                    parameter,
                    length_m,
                    fore_diameter_m,
                    aft_diameter_m,
                } => {
                    let length = positive(index, "length_m", *length_m, "a transition's length")?;
                    let fore = non_negative(index, "fore_diameter_m", *fore_diameter_m)? / 2.0;
                    let aft = non_negative(index, "aft_diameter_m", *aft_diameter_m)? / 2.0;
                    check_parameter(index, *shape, *parameter)?;
                    if let Some(previous) = segments.last()
                        && (previous.profile.aft_radius_m - fore).abs() * 2.0 > MEET_TOLERANCE_M
                    {
                        return Err(AeroError::at(
                            index,
                            "fore_diameter_m",
                            format!(
                                "the transition starts at {} m across but the part before it ends at {} m",
                                fore * 2.0,
                                previous.profile.aft_radius_m * 2.0
                            ),
                        ));
                    }
                    Profile {
                        shape: *shape,
                        parameter: *parameter,
                        length_m: length,
                        fore_radius_m: fore,
                        aft_radius_m: aft,
                    }
                }
                _ => continue,
            };
            if let Some(previous) = segments.last()
                && matches!(spec.parts[previous.part].kind, PartKind::Transition { .. })
                && (previous.profile.aft_radius_m - profile.fore_radius_m).abs() * 2.0
                    > MEET_TOLERANCE_M
            {
                return Err(AeroError::at(
                    previous.part,
                    "aft_diameter_m",
                    format!(
                        "the transition ends at {} m across but the part after it starts at {} m",
                        previous.profile.aft_radius_m * 2.0,
                        profile.fore_radius_m * 2.0
                    ),
                ));
            }
            let (volume_m3, wet_area_m2, aft_slope_rad) = profile_integrals(&profile);
            segments.push(Segment {
                part: index,
                fore_m,
                profile,
                volume_m3,
                wet_area_m2,
                aft_slope_rad,
            });
            fore_m += profile.length_m;
        }
        let Some(last) = segments.last() else {
            return Err(AeroError {
                part: None,
                key: None,
                message: "an airframe needs at least one nose, body or transition".into(),
            });
        };
        let length_m = last.aft_m();
        let max_diameter_m = segments
            .iter()
            .map(|s| s.profile.fore_radius_m.max(s.profile.aft_radius_m) * 2.0)
            .fold(0.0, f64::max);
        let reference_diameter_m = match spec.reference_diameter_m {
            Some(d) if d.is_finite() && d > 0.0 => d,
            Some(d) => {
                return Err(AeroError {
                    part: None,
                    key: Some("diameter_m"),
                    message: format!("the reference diameter must be above 0 m; it is {d}"),
                });
            }
            None => max_diameter_m,
        };
        let radius_at = |x: f64| -> f64 {
            segments
                .iter()
                .find(|s| x >= s.fore_m && x <= s.aft_m())
                .map_or(last.profile.aft_radius_m, |s| {
                    s.profile.radius(x - s.fore_m)
                })
        };
        let mut fins = Vec::new();
        let mut guides = Vec::new();
        let mut masses = Vec::new();
        for (index, part) in spec.parts.iter().enumerate() {
            if !(part.density_kgpm3.is_finite() && part.density_kgpm3 >= 0.0) {
                return Err(AeroError::at(
                    index,
                    "density_kgpm3",
                    "a density is 0 kg/m³ or more",
                ));
            }
            if let Some(wall) = part.wall_m {
                positive(index, "wall_m", wall, "a shell's wall")?;
            }
            let density = part.density_kgpm3;
            let geometric = match &part.kind {
                PartKind::Nose { .. } | PartKind::Body { .. } | PartKind::Transition { .. } => {
                    let Some(segment) = segments.iter().find(|s| s.part == index) else {
                        continue;
                    };
                    if let Some(wall) = part.wall_m
                        && wall
                            > segment
                                .profile
                                .fore_radius_m
                                .max(segment.profile.aft_radius_m)
                    {
                        return Err(AeroError::at(
                            index,
                            "wall_m",
                            format!("a wall of {wall} m is thicker than the part's radius"),
                        ));
                    }
                    let unit = shell(&segment.profile, segment.fore_m, part.wall_m);
                    unit.scaled(density)
                }
                PartKind::Fins(set) => {
                    check_fins(index, set)?;
                    let body_radius_m = set
                        .body_diameter_m
                        .map_or_else(|| radius_at(set.position_m), |d| d / 2.0);
                    let geometry = fin_geometry(index, set, body_radius_m);
                    let mass = fin_mass(&geometry, set, density);
                    fins.push(geometry);
                    mass
                }
                PartKind::Lug {
                    length_m,
                    diameter_m,
                    position_m,
                } => {
                    let length = positive(index, "length_m", *length_m, "a lug's length")?;
                    let outer = positive(index, "diameter_m", *diameter_m, "a lug")? / 2.0;
                    let inner = part.wall_m.map_or(0.0, |t| (outer - t).max(0.0));
                    if !position_m.is_finite() {
                        return Err(AeroError::at(
                            index,
                            "position_m",
                            "position_m must be a number",
                        ));
                    }
                    guides.push(Guide {
                        release_m: *position_m + length,
                        length_m: length,
                        outer_radius_m: outer,
                        inner_radius_m: inner,
                        frontal_area_m2: None,
                    });
                    let mass = density * PI * (outer * outer - inner * inner) * length;
                    let offset = radius_at(*position_m) + outer;
                    let own = MassProperties::cylinder(mass, *position_m, length, outer, inner);
                    MassProperties {
                        inertia_longitudinal_kgm2: own.inertia_longitudinal_kgm2
                            + mass * offset * offset / 2.0,
                        inertia_roll_kgm2: own.inertia_roll_kgm2 + mass * offset * offset,
                        ..own
                    }
                }
                PartKind::RailButtons {
                    positions_m,
                    diameter_m,
                    height_m,
                } => {
                    if positions_m.is_empty() || positions_m.len() > 100 {
                        return Err(AeroError::at(
                            index,
                            "positions_m",
                            "give 1 to 100 button positions",
                        ));
                    }
                    let radius = positive(index, "diameter_m", *diameter_m, "a rail button")? / 2.0;
                    let height = positive(index, "height_m", *height_m, "a rail button's height")?;
                    let mut items = Vec::new();
                    for &x in positions_m {
                        if !x.is_finite() {
                            return Err(AeroError::at(
                                index,
                                "positions_m",
                                "positions are numbers",
                            ));
                        }
                        guides.push(Guide {
                            release_m: x,
                            length_m: 2.0 * radius,
                            outer_radius_m: radius,
                            inner_radius_m: 0.0,
                            frontal_area_m2: Some(2.0 * radius * height),
                        });
                        let mass = density * PI * radius * radius * height;
                        let offset = radius_at(x) + height / 2.0;
                        items.push(MassProperties {
                            mass_kg: mass,
                            cg_m: x,
                            inertia_longitudinal_kgm2: mass * offset * offset / 2.0,
                            inertia_roll_kgm2: mass * offset * offset,
                        });
                    }
                    MassProperties::combine(&items)
                }
                PartKind::Mass { position_m } => {
                    if !position_m.is_finite() {
                        return Err(AeroError::at(
                            index,
                            "position_m",
                            "position_m must be a number",
                        ));
                    }
                    let Some(mass) = part.mass_kg else {
                        return Err(AeroError::at(index, "mass_kg", "a mass part needs mass_kg"));
                    };
                    MassProperties {
                        mass_kg: mass,
                        cg_m: *position_m,
                        ..MassProperties::default()
                    }
                }
            };
            let mut mass = geometric;
            if let Some(override_kg) = part.mass_kg {
                mass = geometric.with_mass(non_negative(index, "mass_kg", override_kg)?);
            }
            if let Some(cg) = part.cg_m {
                if !cg.is_finite() {
                    return Err(AeroError::at(index, "cg_m", "cg_m must be a number"));
                }
                mass.cg_m = cg;
            }
            masses.push(PartMass { part: index, mass });
        }
        let airframe = Airframe {
            body_wet_area_m2: segments.iter().map(|s| s.wet_area_m2).sum(),
            segments,
            fins,
            guides,
            masses,
            names: spec.parts.iter().map(|p| p.name.clone()).collect(),
            kinds: spec.parts.iter().map(|p| p.kind.name()).collect(),
            length_m,
            reference_diameter_m,
            roughness_m: spec.finish.roughness_m(),
            max_diameter_m,
        };
        airframe.check_normal_force()?;
        Ok(airframe)
    }

    /// The parts' mass properties together (the airframe without a motor).
    pub fn mass(&self) -> MassProperties {
        let items: Vec<MassProperties> = self.masses.iter().map(|m| m.mass).collect();
        MassProperties::combine(&items)
    }

    /// Each part's mass properties.
    pub fn part_masses(&self) -> &[PartMass] {
        &self.masses
    }

    /// The foremost point where a launch guide (lug or rail button) holds the rocket, from
    /// the nose tip, m; `None` without guides. The rocket is guided until it passes the rail's
    /// end.
    pub fn forward_guide_m(&self) -> Option<f64> {
        self.guides.iter().map(|g| g.release_m).reduce(f64::min)
    }

    /// Nose tip to the aft end of the last external part, m.
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    /// The reference diameter (the largest body diameter unless given), m.
    pub fn reference_diameter_m(&self) -> f64 {
        self.reference_diameter_m
    }

    /// The reference area π d²/4, m².
    pub fn reference_area_m2(&self) -> f64 {
        PI * self.reference_diameter_m.powi(2) / 4.0
    }

    /// Radius of the body at the aft end, m.
    pub fn aft_radius_m(&self) -> f64 {
        self.segments.last().map_or(0.0, |s| s.profile.aft_radius_m)
    }

    /// A part's name and kind, by index.
    pub fn part_label(&self, part: usize) -> (&str, &'static str) {
        (
            self.names.get(part).map_or("", String::as_str),
            self.kinds.get(part).copied().unwrap_or(""),
        )
    }

    /// The fin sets' geometry.
    pub fn fin_sets(&self) -> &[FinGeometry] {
        &self.fins
    }

    /// The body's outline for drawing: for each external part its index and the points (x,
    /// r) along its upper edge, m.
    pub fn body_outline(&self) -> Vec<(usize, Vec<(f64, f64)>)> {
        self.segments
            .iter()
            .map(|s| {
                let points = (0..=40)
                    .map(|i| {
                        let x = s.profile.length_m * f64::from(i) / 40.0;
                        (s.fore_m + x, s.profile.radius(x))
                    })
                    .collect();
                (s.part, points)
            })
            .collect()
    }
}

fn check_parameter(part: usize, shape: Shape, parameter: f64) -> Result<(), AeroError> {
    let (low, high) = shape.parameter_range();
    if parameter.is_finite() && parameter >= low - 1e-12 && parameter <= high + 1e-12 {
        Ok(())
    } else {
        Err(AeroError::at(
            part,
            "shape_parameter",
            format!(
                "a {} shape's parameter lies between {low} and {high:.4}; it is {parameter}",
                shape.name()
            ),
        ))
    }
}

/// The MAC and its place (OpenRocket's equations for an arbitrary planform: the chord-squared
/// and chord-weighted integrals over the span), the sweep angles, and the outline.
fn fin_geometry(part: usize, set: &FinSet, body_radius_m: f64) -> FinGeometry {
    let span = fin_span(&set.outline);
    let dy = span / SLICES as f64;
    let (mut area, mut jagged_area, mut c2, mut yc, mut xc) = (0.0, 0.0, 0.0, 0.0, 0.0);
    let mut damping = 0.0;
    let mut midpoints = Vec::with_capacity(SLICES);
    let mut leading = Vec::with_capacity(SLICES);
    for i in 0..SLICES {
        let y = (i as f64 + 0.5) * dy;
        let (le, chord, inside) = chord_at(&set.outline, y);
        area += inside * dy;
        damping += inside * (body_radius_m + y).powi(2) * dy;
        jagged_area += chord * dy;
        c2 += chord * chord * dy;
        yc += y * chord * dy;
        xc += le * chord * dy;
        midpoints.push((le + chord / 2.0, y));
        leading.push((le, y));
    }
    let mean_angle = |points: &[(f64, f64)]| -> f64 {
        let angles: Vec<f64> = points
            .windows(2)
            .map(|w| (w[1].0 - w[0].0).atan2(w[1].1 - w[0].1))
            .collect();
        if angles.is_empty() {
            0.0
        } else {
            angles.iter().sum::<f64>() / angles.len() as f64
        }
    };
    let jagged = jagged_area.max(f64::MIN_POSITIVE);
    FinGeometry {
        part,
        count: set.count,
        area_m2: area,
        span_m: span,
        mac_m: c2 / jagged,
        mac_leading_edge_m: set.position_m + xc / jagged,
        mac_span_position_m: yc / jagged,
        cos_midchord_sweep: mean_angle(&midpoints).cos(),
        cos_leading_edge_sweep: mean_angle(&leading).cos(),
        thickness_m: set.thickness_m,
        profile: set.profile,
        body_radius_m,
        root_leading_edge_m: set.position_m,
        outline_m: fin_outline_points(&set.outline)
            .into_iter()
            .map(|(x, y)| (set.position_m + x, body_radius_m + y))
            .collect(),
        cant_rad: set.cant_deg.to_radians(),
        roll_damping_integral_m4: damping,
    }
}

/// Flat plates of the fin's planform and thickness, spaced evenly around the body.
fn fin_mass(geometry: &FinGeometry, set: &FinSet, density: f64) -> MassProperties {
    let dy = geometry.span_m / SLICES as f64;
    let count = f64::from(set.count);
    let mut items = Vec::with_capacity(SLICES);
    for i in 0..SLICES {
        let y = (i as f64 + 0.5) * dy;
        let (le, _, inside) = chord_at(&set.outline, y);
        let mass = count * density * set.thickness_m * inside * dy;
        let radial = geometry.body_radius_m + y;
        items.push(MassProperties {
            mass_kg: mass,
            cg_m: set.position_m + le + inside / 2.0,
            inertia_longitudinal_kgm2: mass * (inside * inside / 12.0 + radial * radial / 2.0),
            inertia_roll_kgm2: mass * radial * radial,
        });
    }
    let total = MassProperties::combine(&items);
    if total.mass_kg > 0.0 {
        total
    } else {
        // A weightless set still has a place (for overrides).
        MassProperties {
            cg_m: geometry.mac_leading_edge_m + geometry.mac_m / 2.0,
            ..MassProperties::default()
        }
    }
}
