//! Landing zones of a Monte Carlo run: points east and north of the pad, the confidence
//! ellipses of their scatter, the chance of landing beyond a radius, and the pad's offsets
//! as latitude and longitude for maps.

/// WGS 84 semi-major axis, m.
const WGS84_A_M: f64 = 6_378_137.0;
/// WGS 84 first eccentricity squared.
const WGS84_E2: f64 = 6.694_379_990_14e-3;

/// The (east, north) offsets of a point `downrange_m` along a launch heading of
/// `heading_deg` (clockwise from north) and `crossrange_m` to its right, m.
///
/// ```
/// // Launched toward the east (heading 90°): downrange is east, right of it is south.
/// let (east, north) = thrust_design::east_north_m(10.0, 2.0, 90.0);
/// assert!((east - 10.0).abs() < 1e-12 && (north + 2.0).abs() < 1e-12);
/// ```
pub fn east_north_m(downrange_m: f64, crossrange_m: f64, heading_deg: f64) -> (f64, f64) {
    let (sin, cos) = heading_deg.to_radians().sin_cos();
    (
        downrange_m * sin + crossrange_m * cos,
        downrange_m * cos - crossrange_m * sin,
    )
}

/// The quantile of the χ² distribution with two degrees of freedom: −2 ln(1 − p).
///
/// ```
/// // 95 %: 5.991 (every χ² table).
/// assert!((thrust_design::chi_square_2_quantile(0.95) - 5.991_464_547).abs() < 1e-8);
/// ```
pub fn chi_square_2_quantile(probability: f64) -> f64 {
    -2.0 * (1.0 - probability).ln()
}

/// A confidence ellipse of landing points.
#[derive(Debug, Clone, PartialEq)]
pub struct LandingEllipse {
    /// The probability it is drawn for (0.5, 0.95, 0.99).
    pub probability: f64,
    /// Its centre (the mean landing point), east of the pad, m.
    pub center_east_m: f64,
    /// Its centre, north of the pad, m.
    pub center_north_m: f64,
    /// Semi-axis along the major axis: √(λ₁·χ²₂(p)), m.
    pub semi_major_m: f64,
    /// Semi-axis along the minor axis: √(λ₂·χ²₂(p)), m.
    pub semi_minor_m: f64,
    /// The major axis's azimuth, degrees clockwise from north in [0, 180).
    pub major_axis_azimuth_deg: f64,
    /// The share of the landing points inside it.
    pub fraction_inside: f64,
}

impl LandingEllipse {
    /// True when (east, north) lies inside or on it.
    ///
    /// ```
    /// let e = thrust_design::LandingEllipse { probability: 0.5, center_east_m: 0.0,
    ///     center_north_m: 0.0, semi_major_m: 2.0, semi_minor_m: 1.0,
    ///     major_axis_azimuth_deg: 0.0, fraction_inside: 0.0 };
    /// assert!(e.contains(0.0, 1.9) && !e.contains(1.1, 0.0));
    /// ```
    pub fn contains(&self, east_m: f64, north_m: f64) -> bool {
        let (along, across) = self.axes_of(east_m, north_m);
        (along / self.semi_major_m).powi(2) + (across / self.semi_minor_m).powi(2) <= 1.0
    }

    /// Offsets from the centre along the major and minor axes.
    fn axes_of(&self, east_m: f64, north_m: f64) -> (f64, f64) {
        let (sin, cos) = self.major_axis_azimuth_deg.to_radians().sin_cos();
        let (de, dn) = (east_m - self.center_east_m, north_m - self.center_north_m);
        (de * sin + dn * cos, de * cos - dn * sin)
    }

    /// `vertices` points (east, north) around it counter-clockwise (seen from above, north
    /// up), the first repeated at the end: a closed ring as GeoJSON wants it.
    ///
    /// ```
    /// let e = thrust_design::LandingEllipse { probability: 0.5, center_east_m: 1.0,
    ///     center_north_m: 0.0, semi_major_m: 2.0, semi_minor_m: 1.0,
    ///     major_axis_azimuth_deg: 90.0, fraction_inside: 0.0 };
    /// let ring = e.outline(8);
    /// assert_eq!(ring.len(), 9);
    /// assert_eq!(ring[0], ring[8]);
    /// assert!((ring[0].0 - 3.0).abs() < 1e-12 && ring[0].1.abs() < 1e-12);
    /// ```
    pub fn outline(&self, vertices: usize) -> Vec<(f64, f64)> {
        let vertices = vertices.max(3);
        let (sin, cos) = self.major_axis_azimuth_deg.to_radians().sin_cos();
        let mut ring: Vec<(f64, f64)> = (0..vertices)
            .map(|k| {
                let angle = std::f64::consts::TAU * k as f64 / vertices as f64;
                // Negative across (to the left of the major axis) first: counter-clockwise.
                let (along, across) = (
                    self.semi_major_m * angle.cos(),
                    -self.semi_minor_m * angle.sin(),
                );
                (
                    self.center_east_m + along * sin + across * cos,
                    self.center_north_m + along * cos - across * sin,
                )
            })
            .collect();
        if let Some(&first) = ring.first() {
            ring.push(first);
        }
        ring
    }
}

/// The ellipses holding `probabilities` of a normal scatter with the covariance of
/// `points` (east, north), each with the share of the points it holds; `None` with fewer
/// than three points or a degenerate scatter (all on one line).
///
/// ```
/// // Points on a cross: variance 2 east-west, 0.5 north-south.
/// let points = [(2.0, 0.0), (-2.0, 0.0), (0.0, 1.0), (0.0, -1.0)];
/// let ellipses = thrust_design::landing_ellipses(&points, &[0.5]).unwrap();
/// let e = &ellipses[0];
/// let k = thrust_design::chi_square_2_quantile(0.5);
/// // Sample covariance (n − 1): 8/3 east, 2/3 north.
/// assert!((e.semi_major_m - (8.0 / 3.0 * k).sqrt()).abs() < 1e-12);
/// assert!((e.semi_minor_m - (2.0 / 3.0 * k).sqrt()).abs() < 1e-12);
/// assert!((e.major_axis_azimuth_deg - 90.0).abs() < 1e-9);
/// ```
pub fn landing_ellipses(
    points: &[(f64, f64)],
    probabilities: &[f64],
) -> Option<Vec<LandingEllipse>> {
    let n = points.len();
    if n < 3 {
        return None;
    }
    let count = n as f64;
    let mean_e = points.iter().map(|p| p.0).sum::<f64>() / count;
    let mean_n = points.iter().map(|p| p.1).sum::<f64>() / count;
    let (mut see, mut snn, mut sen) = (0.0, 0.0, 0.0);
    for &(e, north) in points {
        let (de, dn) = (e - mean_e, north - mean_n);
        see += de * de;
        snn += dn * dn;
        sen += de * dn;
    }
    let (see, snn, sen) = (
        see / (count - 1.0),
        snn / (count - 1.0),
        sen / (count - 1.0),
    );
    // Eigenvalues of [[see, sen], [sen, snn]] in closed form.
    let half_trace = 0.5 * (see + snn);
    let spread = (0.25 * (see - snn).powi(2) + sen * sen).sqrt();
    let (major, minor) = (half_trace + spread, half_trace - spread);
    if !(minor > 0.0 && major.is_finite()) {
        return None;
    }
    // The major axis's direction (east, north) = (sen, major − see), or east when aligned.
    let (axis_e, axis_n) = if sen.abs() > 1e-300 {
        (sen, major - see)
    } else if see >= snn {
        (1.0, 0.0)
    } else {
        (0.0, 1.0)
    };
    let azimuth = axis_e.atan2(axis_n).to_degrees().rem_euclid(180.0);
    Some(
        probabilities
            .iter()
            .map(|&probability| {
                let k = chi_square_2_quantile(probability);
                let mut ellipse = LandingEllipse {
                    probability,
                    center_east_m: mean_e,
                    center_north_m: mean_n,
                    semi_major_m: (major * k).sqrt(),
                    semi_minor_m: (minor * k).sqrt(),
                    major_axis_azimuth_deg: azimuth,
                    fraction_inside: 0.0,
                };
                let inside = points.iter().filter(|p| ellipse.contains(p.0, p.1)).count();
                ellipse.fraction_inside = inside as f64 / count;
                ellipse
            })
            .collect(),
    )
}

/// The share of `points` (east, north) farther than `radius_m` from the pad.
///
/// ```
/// let points = [(3.0, 4.0), (1.0, 0.0), (0.0, -6.0), (0.5, 0.5)];
/// assert_eq!(thrust_design::fraction_beyond(&points, 5.0), 0.25);
/// ```
pub fn fraction_beyond(points: &[(f64, f64)], radius_m: f64) -> f64 {
    if points.is_empty() {
        return 0.0;
    }
    let beyond = points.iter().filter(|p| p.0.hypot(p.1) > radius_m).count();
    beyond as f64 / points.len() as f64
}

/// The latitude and longitude (degrees) of a point `east_m` and `north_m` from a pad at
/// `latitude_deg`, `longitude_deg`: the WGS 84 ellipsoid's radii of curvature at the pad
/// (good to centimetres over the kilometres a rocket drifts).
///
/// ```
/// // 1° of latitude at 45° N is 111,132 m (the WGS 84 meridian arc).
/// let (lat, lon) = thrust_design::latitude_longitude_deg(45.0, 10.0, 0.0, 111_132.0);
/// assert!((lat - 46.0).abs() < 2e-3 && lon == 10.0);
/// ```
pub fn latitude_longitude_deg(
    latitude_deg: f64,
    longitude_deg: f64,
    east_m: f64,
    north_m: f64,
) -> (f64, f64) {
    let (sin, cos) = latitude_deg.to_radians().sin_cos();
    let w = (1.0 - WGS84_E2 * sin * sin).sqrt();
    let meridian_m = WGS84_A_M * (1.0 - WGS84_E2) / (w * w * w);
    let prime_vertical_m = WGS84_A_M / w;
    (
        latitude_deg + (north_m / meridian_m).to_degrees(),
        longitude_deg + (east_m / (prime_vertical_m * cos.max(1e-12))).to_degrees(),
    )
}

/// The probabilities of the landing ellipses a run reports.
pub const LANDING_PROBABILITIES: [f64; 3] = [0.5, 0.95, 0.99];

/// Where a Monte Carlo run's rocket comes down, as a range safety officer reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct LandingZone {
    /// Each landed sample's point (east, north of the pad), m, in sample order.
    pub points_m: Vec<(f64, f64)>,
    /// Their mean, m; `None` without landings.
    pub mean_m: Option<(f64, f64)>,
    /// Where the nominal rocket lands, m.
    pub nominal_m: (f64, f64),
    /// The 50, 95 and 99 % ellipses (none with fewer than three points).
    pub ellipses: Vec<LandingEllipse>,
    /// The radius asked about, m, and the share of landings beyond it.
    pub beyond_radius: Option<(f64, f64)>,
    /// The nominal surface wind, toward (east, north), m/s.
    pub wind_mps: (f64, f64),
    /// The pad (latitude, longitude), degrees, when the rocket file gives it.
    pub pad_deg: Option<(f64, f64)>,
}

impl LandingZone {
    /// The landing zone of `run`, with `nominal` the nominal flight's outcome and
    /// `radius_m` a keep-out radius to judge.
    pub fn of(
        mc: &crate::MonteCarlo<'_>,
        run: &crate::Run,
        nominal: &crate::Outcome,
        radius_m: Option<f64>,
    ) -> LandingZone {
        let points_m: Vec<(f64, f64)> = run
            .outcomes
            .iter()
            .filter_map(|o| o.as_ref().ok())
            .filter(|o| o.landing_distance_m.is_some())
            .map(|o| (o.landing_east_m, o.landing_north_m))
            .collect();
        let count = points_m.len() as f64;
        let mean_m = (!points_m.is_empty()).then(|| {
            (
                points_m.iter().map(|p| p.0).sum::<f64>() / count,
                points_m.iter().map(|p| p.1).sum::<f64>() / count,
            )
        });
        let environment = &mc.scenario.environment;
        let spec = &mc.scenario.spec;
        LandingZone {
            ellipses: landing_ellipses(&points_m, &LANDING_PROBABILITIES).unwrap_or_default(),
            beyond_radius: radius_m.map(|r| (r, fraction_beyond(&points_m, r))),
            mean_m,
            nominal_m: (nominal.landing_east_m, nominal.landing_north_m),
            wind_mps: environment.wind_east_north_mps(environment.site_altitude_m),
            pad_deg: spec.latitude_deg.zip(spec.longitude_deg),
            points_m,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::SampleRng;

    #[test]
    fn a_tilted_normal_scatter_gives_its_axes_and_probabilities() {
        // σ = 30 m along an axis 30° east of north, 10 m across it, centred 100 m east.
        let (sin, cos) = 30f64.to_radians().sin_cos();
        let mut rng = SampleRng::new(5, 0);
        let points: Vec<(f64, f64)> = (0..20_000)
            .map(|_| {
                let (along, across) = (30.0 * rng.normal(), 10.0 * rng.normal());
                (
                    100.0 + along * sin + across * cos,
                    along * cos - across * sin,
                )
            })
            .collect();
        let ellipses = landing_ellipses(&points, &LANDING_PROBABILITIES).unwrap();
        for e in &ellipses {
            let k = chi_square_2_quantile(e.probability).sqrt();
            assert!((e.semi_major_m / k - 30.0).abs() < 0.6, "{e:?}");
            assert!((e.semi_minor_m / k - 10.0).abs() < 0.2, "{e:?}");
            assert!((e.major_axis_azimuth_deg - 30.0).abs() < 1.0, "{e:?}");
            assert!((e.center_east_m - 100.0).abs() < 0.5 && e.center_north_m.abs() < 0.5);
            // Binomial σ at 20,000 points is at most 0.35 %.
            assert!((e.fraction_inside - e.probability).abs() < 0.012, "{e:?}");
            // Its outline's points lie on it.
            for (east, north) in e.outline(16) {
                let (a, b) = e.axes_of(east, north);
                let r = (a / e.semi_major_m).powi(2) + (b / e.semi_minor_m).powi(2);
                assert!((r - 1.0).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn too_few_or_collinear_points_give_no_ellipse() {
        assert!(landing_ellipses(&[(0.0, 0.0), (1.0, 1.0)], &[0.5]).is_none());
        assert!(landing_ellipses(&[(0.0, 0.0), (1.0, 1.0), (2.0, 2.0)], &[0.5]).is_none());
    }
}
