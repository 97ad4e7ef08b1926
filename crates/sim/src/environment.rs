//! Atmospheres and gravity (`../DESIGN` §4 constants).

/// Standard gravity g0, m/s² (thrust-parser's `STANDARD_GRAVITY_MPS2`).
pub const G0_MPS2: f64 = thrust_parser::STANDARD_GRAVITY_MPS2;

/// A body the rocket flies from: radius and surface gravity (μ = g_s·R²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Body {
    /// Mean radius, m.
    pub radius_m: f64,
    /// Surface gravity, m/s².
    pub surface_gravity_mps2: f64,
}

impl Body {
    /// `earth`, `moon` or `mars` for the three named bodies, else `custom`.
    ///
    /// ```
    /// assert_eq!(thrust_sim::Body::MOON.name(), "moon");
    /// ```
    pub fn name(&self) -> &'static str {
        [
            (Body::EARTH, "earth"),
            (Body::MOON, "moon"),
            (Body::MARS, "mars"),
        ]
        .iter()
        .find(|(body, _)| body == self)
        .map_or("custom", |(_, name)| name)
    }

    /// Earth: R 6,371,000 m, g_s = g0.
    pub const EARTH: Body = Body {
        radius_m: 6_371_000.0,
        surface_gravity_mps2: G0_MPS2,
    };
    /// The Moon: R 1,737,400 m, g_s 1.62 m/s².
    pub const MOON: Body = Body {
        radius_m: 1_737_400.0,
        surface_gravity_mps2: 1.62,
    };
    /// Mars: R 3,389,500 m, g_s 3.71 m/s².
    pub const MARS: Body = Body {
        radius_m: 3_389_500.0,
        surface_gravity_mps2: 3.71,
    };
}

/// How gravity varies with height.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GravityModel {
    /// g_s everywhere.
    Constant,
    /// g_s·(R/(R+h))².
    InverseSquare,
    /// g_s − 3.086e-6 s⁻²·h: the free-air gradient above the site's normal gravity at sea
    /// level (g_s from [`normal_gravity_mps2`]).
    FreeAir,
}

/// The free-air gradient of gravity, s⁻² (0.3086 mGal per metre).
pub const FREE_AIR_GRADIENT_PER_S2: f64 = 3.086e-6;

/// Normal gravity on the WGS 84 ellipsoid at geodetic latitude `latitude_deg` (Somigliana's
/// formula), m/s²: 9.7803 at the equator, 9.8322 at the poles.
///
/// ```
/// let g = thrust_sim::normal_gravity_mps2(32.99);
/// // Spaceport America, 1,400 m up with the free-air correction: 9.7913 m/s².
/// assert!((g - thrust_sim::FREE_AIR_GRADIENT_PER_S2 * 1400.0 - 9.7913).abs() < 1e-4);
/// assert!((thrust_sim::normal_gravity_mps2(0.0) - 9.7803253359).abs() < 1e-10);
/// ```
pub fn normal_gravity_mps2(latitude_deg: f64) -> f64 {
    let (equator, k, e2) = (9.780_325_335_9, 0.001_931_852_652_41, 0.006_694_379_990_13);
    let s2 = latitude_deg.to_radians().sin().powi(2);
    equator * (1.0 + k * s2) / (1.0 - e2 * s2).sqrt()
}

/// Gravity at `altitude_asl_m` above the body's surface, m/s².
///
/// ```
/// use thrust_sim::{Body, GravityModel, gravity_mps2};
/// assert_eq!(gravity_mps2(Body::EARTH, GravityModel::Constant, 1e5), 9.80665);
/// let g = gravity_mps2(Body::EARTH, GravityModel::InverseSquare, 6_371_000.0);
/// assert!((g - 9.80665 / 4.0).abs() < 1e-12);
/// ```
pub fn gravity_mps2(body: Body, model: GravityModel, altitude_asl_m: f64) -> f64 {
    match model {
        GravityModel::Constant => body.surface_gravity_mps2,
        GravityModel::InverseSquare => {
            let ratio = body.radius_m / (body.radius_m + altitude_asl_m);
            body.surface_gravity_mps2 * ratio * ratio
        }
        GravityModel::FreeAir => {
            body.surface_gravity_mps2 - FREE_AIR_GRADIENT_PER_S2 * altitude_asl_m
        }
    }
}

/// The air at one height.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Air {
    /// Temperature, K.
    pub temperature_k: f64,
    /// Pressure, Pa.
    pub pressure_pa: f64,
    /// Density, kg/m³.
    pub density_kgpm3: f64,
    /// Speed of sound, m/s; `None` in vacuum.
    pub speed_of_sound_mps: Option<f64>,
}

/// An atmosphere model.
#[derive(Debug, Clone, PartialEq)]
pub enum Atmosphere {
    /// US Standard Atmosphere 1976 to 84.852 km geopotential, isothermal above; the
    /// temperature shifted by `temperature_offset_k` (pressure kept, density from p/(R·T)).
    Us1976 {
        /// Added to the standard temperature, K.
        temperature_offset_k: f64,
    },
    /// T = 288.15 K, p and ρ falling as exp(−h/H).
    Isothermal {
        /// Scale height H, m.
        scale_height_m: f64,
    },
    /// 1.225 kg/m³ and 288.15 K at every height.
    Constant,
    /// The NASA Glenn Research Center Mars model (temperature, pressure, density).
    Mars,
    /// No air.
    Vacuum,
    /// A weather sounding (with its wind).
    Sounding(std::sync::Arc<crate::sounding::Sounding>),
}

impl Atmosphere {
    /// The name a rocket file gives it: `us1976`, `isothermal`, `constant`, `mars`,
    /// `vacuum` or `sounding`.
    pub fn name(&self) -> &'static str {
        match self {
            Atmosphere::Us1976 { .. } => "us1976",
            Atmosphere::Isothermal { .. } => "isothermal",
            Atmosphere::Constant => "constant",
            Atmosphere::Mars => "mars",
            Atmosphere::Vacuum => "vacuum",
            Atmosphere::Sounding(_) => "sounding",
        }
    }
}

/// R*, J/(mol·K) (US 1976).
const GAS_CONSTANT: f64 = 8.31432;
/// M0, kg/mol (US 1976).
const MOLAR_MASS: f64 = 0.0289644;
/// r0 for geopotential height, m (US 1976).
const EARTH_RADIUS_GEOPOTENTIAL_M: f64 = 6_356_766.0;
const GAMMA_AIR: f64 = 1.4;
/// Layer bases (geopotential m) and lapse rates (K/m) of US 1976 up to 84.852 km.
const LAYERS: [(f64, f64); 7] = [
    (0.0, -0.0065),
    (11_000.0, 0.0),
    (20_000.0, 0.001),
    (32_000.0, 0.0028),
    (47_000.0, 0.0),
    (51_000.0, -0.0028),
    (71_000.0, -0.002),
];
const TOP_GEOPOTENTIAL_M: f64 = 84_852.0;

/// Base temperature and pressure of each layer, and of the isothermal extension on top.
fn layer_bases() -> &'static [(f64, f64); 8] {
    static BASES: std::sync::OnceLock<[(f64, f64); 8]> = std::sync::OnceLock::new();
    BASES.get_or_init(|| {
        let mut bases = [(288.15, 101_325.0); 8];
        for i in 0..7 {
            let (base, lapse) = LAYERS[i];
            let top = if i + 1 < 7 {
                LAYERS[i + 1].0
            } else {
                TOP_GEOPOTENTIAL_M
            };
            bases[i + 1] = layer_state(bases[i], lapse, top - base);
        }
        bases
    })
}

/// US 1976 temperature and pressure at geopotential height `h` (m), from the layer formulas.
fn us1976_exact(h: f64) -> (f64, f64) {
    let bases = layer_bases();
    if h >= TOP_GEOPOTENTIAL_M {
        return layer_state(bases[7], 0.0, h - TOP_GEOPOTENTIAL_M);
    }
    let layer = LAYERS.iter().rposition(|&(base, _)| h >= base).unwrap_or(0);
    layer_state(bases[layer], LAYERS[layer].1, h - LAYERS[layer].0)
}

/// Grid of the pressure table, geopotential m: layer bases fall on grid points, so the
/// temperature is exactly linear between them.
const TABLE_STEP_M: f64 = 10.0;
const TABLE_FLOOR_M: f64 = -2000.0;

/// One grid point of the table: temperature, pressure, and the hydrostatic pressure slope
/// over one grid step, dp/ds = −p·g0·M/(R·T)·step.
#[derive(Debug, Clone, Copy)]
struct GridPoint {
    temperature_k: f64,
    pressure_pa: f64,
    slope_pa: f64,
}

/// Every grid point from the floor to the top of the layers.
fn pressure_table() -> &'static [GridPoint] {
    static TABLE: std::sync::OnceLock<Vec<GridPoint>> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| {
        // The last point at or below the top (84,852 m is not on the grid; above it, formulas).
        let count = ((TOP_GEOPOTENTIAL_M - TABLE_FLOOR_M) / TABLE_STEP_M).floor() as usize + 1;
        let k = G0_MPS2 * MOLAR_MASS / GAS_CONSTANT * TABLE_STEP_M;
        (0..count)
            .map(|i| {
                let (t, p) = us1976_exact(TABLE_FLOOR_M + i as f64 * TABLE_STEP_M);
                GridPoint {
                    temperature_k: t,
                    pressure_pa: p,
                    slope_pa: -p * k / t,
                }
            })
            .collect()
    })
}

/// The grid points around geopotential height `h` and the fraction between them; `None`
/// outside the table.
fn grid_cell(h: f64) -> Option<(GridPoint, GridPoint, f64)> {
    let table = pressure_table();
    let position = (h - TABLE_FLOOR_M) * (1.0 / TABLE_STEP_M);
    // A cast truncates, which is the floor for the non-negative positions kept here (and
    // avoids a libm call per evaluation).
    if !(position >= 0.0 && position < (table.len() - 1) as f64) {
        return None;
    }
    let i = position as usize;
    Some((*table.get(i)?, *table.get(i + 1)?, position - i as f64))
}

/// US 1976 by table: temperature linear, pressure by cubic Hermite with the hydrostatic
/// slope at both grid points (relative error below 1e-11, checked in the tests), which saves
/// the `powf` of every evaluation. Outside the table, the formulas.
fn us1976_tabulated(h: f64) -> (f64, f64) {
    let Some((a, b, s)) = grid_cell(h) else {
        return us1976_exact(h);
    };
    let (s2, s3) = (s * s, s * s * s);
    let pressure = (2.0 * s3 - 3.0 * s2 + 1.0) * a.pressure_pa
        + (s3 - 2.0 * s2 + s) * a.slope_pa
        + (-2.0 * s3 + 3.0 * s2) * b.pressure_pa
        + (s3 - s2) * b.slope_pa;
    (
        a.temperature_k + (b.temperature_k - a.temperature_k) * s,
        pressure,
    )
}

/// T, p and their slopes dT/dH, dp/dH (per geopotential metre) from the table.
fn us1976_tabulated_with_slopes(h: f64) -> (f64, f64, f64, f64) {
    let Some((a, b, s)) = grid_cell(h) else {
        let (t, p) = us1976_exact(h);
        let (t_up, p_up) = us1976_exact(h + 0.5);
        let (t_down, p_down) = us1976_exact(h - 0.5);
        return (t, p, t_up - t_down, p_up - p_down);
    };
    let (t, p) = us1976_tabulated(h);
    let s2 = s * s;
    let pressure_slope = ((6.0 * s2 - 6.0 * s) * a.pressure_pa
        + (3.0 * s2 - 4.0 * s + 1.0) * a.slope_pa
        + (-6.0 * s2 + 6.0 * s) * b.pressure_pa
        + (3.0 * s2 - 2.0 * s) * b.slope_pa)
        / TABLE_STEP_M;
    (
        t,
        p,
        (b.temperature_k - a.temperature_k) / TABLE_STEP_M,
        pressure_slope,
    )
}

/// Temperature and pressure `rise_m` above a layer base.
fn layer_state((temperature, pressure): (f64, f64), lapse: f64, rise_m: f64) -> (f64, f64) {
    let exponent = G0_MPS2 * MOLAR_MASS / GAS_CONSTANT;
    if lapse == 0.0 {
        (
            temperature,
            pressure * (-exponent * rise_m / temperature).exp(),
        )
    } else {
        let t = temperature + lapse * rise_m;
        (t, pressure * (temperature / t).powf(exponent / lapse))
    }
}

impl Atmosphere {
    /// The air at `altitude_asl_m` (geometric, above sea level).
    ///
    /// ```
    /// use thrust_sim::Atmosphere;
    /// let air = Atmosphere::Us1976 { temperature_offset_k: 0.0 }.air(11_000.0);
    /// assert!((air.temperature_k - 216.774).abs() < 5e-4);
    /// assert!((air.pressure_pa - 22_699.9).abs() < 0.5);
    /// assert!(Atmosphere::Vacuum.air(0.0).speed_of_sound_mps.is_none());
    /// ```
    // Always inlined (the other atmospheres behind a call): where a flight model reads only
    // the density, the speed of sound's square root is left unworked.
    #[inline(always)]
    pub fn air(&self, altitude_asl_m: f64) -> Air {
        match *self {
            Atmosphere::Us1976 {
                temperature_offset_k,
            } => {
                let h = EARTH_RADIUS_GEOPOTENTIAL_M * altitude_asl_m
                    / (EARTH_RADIUS_GEOPOTENTIAL_M + altitude_asl_m);
                let (temperature, pressure) = us1976_tabulated(h);
                gas(temperature + temperature_offset_k, pressure)
            }
            _ => self.other_air(altitude_asl_m),
        }
    }

    /// [`Atmosphere::air`] of every atmosphere but US 1976.
    #[inline(never)]
    fn other_air(&self, altitude_asl_m: f64) -> Air {
        match *self {
            Atmosphere::Us1976 { .. } => self.air(altitude_asl_m),
            Atmosphere::Isothermal { scale_height_m } => {
                let factor = (-altitude_asl_m / scale_height_m).exp();
                Air {
                    density_kgpm3: 1.225 * factor,
                    ..gas(288.15, 101_325.0 * factor)
                }
            }
            Atmosphere::Constant => Air {
                density_kgpm3: 1.225,
                ..gas(288.15, 101_325.0)
            },
            Atmosphere::Mars => {
                // NASA Glenn: T in °C, p in kPa, ρ = p / (0.1921 (T + 273.1)).
                let h = altitude_asl_m;
                let celsius = if h > 7000.0 {
                    -23.4 - 0.00222 * h
                } else {
                    -31.0 - 0.000998 * h
                };
                let pressure_kpa = 0.699 * (-0.00009 * h).exp();
                let temperature_k = celsius + 273.1;
                Air {
                    temperature_k,
                    pressure_pa: pressure_kpa * 1000.0,
                    density_kgpm3: pressure_kpa / (0.1921 * temperature_k),
                    // CO2: γ ≈ 1.29, R = 191.8 J/(kg·K).
                    speed_of_sound_mps: Some((1.29 * 191.8 * temperature_k.max(1.0)).sqrt()),
                }
            }
            Atmosphere::Vacuum => Air {
                temperature_k: 0.0,
                pressure_pa: 0.0,
                density_kgpm3: 0.0,
                speed_of_sound_mps: None,
            },
            Atmosphere::Sounding(ref sounding) => sounding.air(altitude_asl_m),
        }
    }

    /// Density and its rate of change with height at `altitude_asl_m`: (kg/m³, kg/m⁴). One
    /// table lookup for US 1976 (ρ' = ρ·(p'/p − T'/T)); a central difference otherwise.
    ///
    /// ```
    /// use thrust_sim::Atmosphere;
    /// let us = Atmosphere::Us1976 { temperature_offset_k: 0.0 };
    /// let (rho, slope) = us.density_and_slope(5_000.0);
    /// let difference = us.air(5_000.5).density_kgpm3 - us.air(4_999.5).density_kgpm3;
    /// assert_eq!(rho, us.air(5_000.0).density_kgpm3);
    /// assert!((slope - difference).abs() < 1e-9);
    /// ```
    pub fn density_and_slope(&self, altitude_asl_m: f64) -> (f64, f64) {
        match self {
            &Atmosphere::Us1976 {
                temperature_offset_k,
            } => {
                let r0 = EARTH_RADIUS_GEOPOTENTIAL_M;
                let h = r0 * altitude_asl_m / (r0 + altitude_asl_m);
                let (t, p, t_slope, p_slope) = us1976_tabulated_with_slopes(h);
                let temperature = (t + temperature_offset_k).max(1.0);
                let density = gas(t + temperature_offset_k, p).density_kgpm3;
                let geopotential_per_metre = (r0 / (r0 + altitude_asl_m)).powi(2);
                let slope = if p > 0.0 {
                    density * (p_slope / p - t_slope / temperature) * geopotential_per_metre
                } else {
                    0.0
                };
                (density, slope)
            }
            _ => (
                self.air(altitude_asl_m).density_kgpm3,
                self.air(altitude_asl_m + 0.5).density_kgpm3
                    - self.air(altitude_asl_m - 0.5).density_kgpm3,
            ),
        }
    }

    /// Sea-level pressure of this atmosphere, Pa (for Isp(h) of liquid engines).
    pub fn sea_level_pressure_pa(&self) -> f64 {
        self.air(0.0).pressure_pa
    }
}

#[inline(always)]
fn gas(temperature_k: f64, pressure_pa: f64) -> Air {
    let temperature = temperature_k.max(1.0);
    Air {
        temperature_k,
        pressure_pa,
        density_kgpm3: pressure_pa * MOLAR_MASS / (GAS_CONSTANT * temperature),
        speed_of_sound_mps: Some((GAMMA_AIR * GAS_CONSTANT * temperature / MOLAR_MASS).sqrt()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// US 1976 check values (geometric heights), from the standard's tables.
    #[test]
    fn us1976_check_values() {
        let us = Atmosphere::Us1976 {
            temperature_offset_k: 0.0,
        };
        for (h, t, p, rho) in [
            (0.0, 288.15, 101_325.0, 1.225),
            (11_000.0, 216.774, 22_699.9, 0.364801),
            (20_000.0, 216.650, 5_529.3, 0.0889099),
            (32_000.0, 228.490, 889.06, 0.0135552),
        ] {
            let air = us.air(h);
            assert!(
                (air.temperature_k - t).abs() < 1e-3,
                "{h}: T {}",
                air.temperature_k
            );
            assert!(
                (air.pressure_pa / p - 1.0).abs() < 2e-5,
                "{h}: p {}",
                air.pressure_pa
            );
            assert!(
                (air.density_kgpm3 / rho - 1.0).abs() < 2e-5,
                "{h}: rho {}",
                air.density_kgpm3
            );
        }
        assert!((us.air(0.0).speed_of_sound_mps.unwrap() - 340.294).abs() < 1e-3);
    }

    #[test]
    fn the_table_matches_the_formulas() {
        let mut worst: f64 = 0.0;
        for i in 0..=200_000 {
            let h = -1500.0 + f64::from(i) * 0.4321;
            let (t, p) = us1976_tabulated(h);
            let (te, pe) = us1976_exact(h);
            assert!((t - te).abs() < 1e-9, "{h}");
            worst = worst.max((p / pe - 1.0).abs());
        }
        for h in [30_000.0, 50_123.4, 84_000.0, 84_851.9, 90_000.0] {
            let (_, p) = us1976_tabulated(h);
            worst = worst.max((p / us1976_exact(h).1 - 1.0).abs());
        }
        assert!(worst < 1e-10, "worst relative pressure error {worst}");
    }

    #[test]
    fn isothermal_falls_by_e_per_scale_height() {
        let air = Atmosphere::Isothermal {
            scale_height_m: 8500.0,
        }
        .air(8500.0);
        assert!((air.density_kgpm3 - 1.225 / std::f64::consts::E).abs() < 1e-12);
    }

    #[test]
    fn mars_at_the_datum() {
        let air = Atmosphere::Mars.air(0.0);
        assert!((air.pressure_pa - 699.0).abs() < 1e-9);
        assert!((air.density_kgpm3 - 0.699 / (0.1921 * 242.1)).abs() < 1e-12);
    }
}
