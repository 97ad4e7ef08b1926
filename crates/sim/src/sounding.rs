//! Weather soundings: pressure, temperature and wind by height above sea level (a
//! radiosonde ascent, a reanalysis profile such as ERA5 pressure levels).

use crate::environment::{Air, Atmosphere};
use crate::table::{DataError, Table};

/// Specific gas constant of dry air, R*/M (US 1976 constants), J/(kg·K).
const AIR_GAS_CONSTANT: f64 = 8.31432 / 0.0289644;
const GAMMA_AIR: f64 = 1.4;
const US1976: Atmosphere = Atmosphere::Us1976 {
    temperature_offset_k: 0.0,
};

/// One level of a sounding.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Level {
    /// Height above sea level, m.
    pub height_asl_m: f64,
    /// Pressure, Pa.
    pub pressure_pa: f64,
    /// Temperature, K.
    pub temperature_k: f64,
    /// Wind towards the east, m/s.
    pub wind_east_mps: f64,
    /// Wind towards the north, m/s.
    pub wind_north_mps: f64,
}

/// A sounding: levels sorted by height. Between levels temperature and wind are linear and
/// pressure log-linear; below the lowest and above the highest level temperature and
/// pressure follow the US 1976 shape from the end level (its temperature change and
/// pressure ratio), the wind is held.
#[derive(Debug, Clone, PartialEq)]
pub struct Sounding {
    levels: Vec<Level>,
}

/// The unit a column's name gives, as a factor to SI (and an offset for °C).
fn unit_of(name: &str, choices: &[(&[&str], f64, f64)]) -> Option<(f64, f64)> {
    choices.iter().find_map(|(tokens, factor, offset)| {
        tokens
            .iter()
            .any(|t| name.contains(t))
            .then_some((*factor, *offset))
    })
}

impl Sounding {
    /// Builds a sounding from levels (at least one, heights distinct; a single level is an
    /// observation at one height, the US 1976 shape above and below it).
    ///
    /// ```
    /// use thrust_sim::{Level, Sounding};
    /// let level = |h: f64, p: f64, t: f64| Level { height_asl_m: h, pressure_pa: p, temperature_k: t, wind_east_mps: 0.0, wind_north_mps: 5.0 };
    /// let sounding = Sounding::new(vec![level(0.0, 100_000.0, 288.0), level(1000.0, 90_000.0, 282.0)])?;
    /// let air = sounding.air(500.0);
    /// assert!((air.temperature_k - 285.0).abs() < 1e-12);
    /// assert!((air.pressure_pa - (100_000.0f64 * 90_000.0).sqrt()).abs() < 1e-6);
    /// assert_eq!(sounding.wind_east_north_mps(500.0), (0.0, 5.0));
    /// # Ok::<(), thrust_sim::DataError>(())
    /// ```
    pub fn new(mut levels: Vec<Level>) -> Result<Sounding, DataError> {
        levels
            .retain(|l| l.height_asl_m.is_finite() && l.pressure_pa > 0.0 && l.temperature_k > 0.0);
        levels.sort_by(|a, b| a.height_asl_m.total_cmp(&b.height_asl_m));
        levels.dedup_by(|a, b| a.height_asl_m == b.height_asl_m);
        if levels.is_empty() {
            return Err("a sounding needs a level with height, pressure and temperature".into());
        }
        Ok(Sounding { levels })
    }

    /// The levels, lowest first.
    pub fn levels(&self) -> &[Level] {
        &self.levels
    }

    /// Where the level list brackets `height`: (index of the lower level, fraction).
    fn bracket(&self, height: f64) -> (usize, f64) {
        let n = self.levels.len();
        let above = self
            .levels
            .partition_point(|l| l.height_asl_m <= height)
            .clamp(1, n - 1);
        let (a, b) = (&self.levels[above - 1], &self.levels[above]);
        (
            above - 1,
            (height - a.height_asl_m) / (b.height_asl_m - a.height_asl_m),
        )
    }

    /// The air at `altitude_asl_m`.
    pub fn air(&self, altitude_asl_m: f64) -> Air {
        let (first, last) = (self.levels[0], self.levels[self.levels.len() - 1]);
        let (temperature, pressure) = if altitude_asl_m < first.height_asl_m
            || altitude_asl_m > last.height_asl_m
            || self.levels.len() == 1
        {
            let end = if altitude_asl_m < first.height_asl_m {
                first
            } else {
                last
            };
            let (here, there) = (US1976.air(altitude_asl_m), US1976.air(end.height_asl_m));
            (
                end.temperature_k + here.temperature_k - there.temperature_k,
                end.pressure_pa * here.pressure_pa / there.pressure_pa,
            )
        } else {
            let (i, s) = self.bracket(altitude_asl_m);
            let (a, b) = (&self.levels[i], &self.levels[i + 1]);
            (
                a.temperature_k + (b.temperature_k - a.temperature_k) * s,
                a.pressure_pa * (b.pressure_pa / a.pressure_pa).powf(s),
            )
        };
        let t = temperature.max(1.0);
        Air {
            temperature_k: temperature,
            pressure_pa: pressure,
            density_kgpm3: pressure / (AIR_GAS_CONSTANT * t),
            speed_of_sound_mps: Some((GAMMA_AIR * AIR_GAS_CONSTANT * t).sqrt()),
        }
    }

    /// The wind (towards east, towards north) at `altitude_asl_m`, m/s; held beyond the
    /// ends.
    pub fn wind_east_north_mps(&self, altitude_asl_m: f64) -> (f64, f64) {
        let (first, last) = (self.levels[0], self.levels[self.levels.len() - 1]);
        if altitude_asl_m <= first.height_asl_m {
            return (first.wind_east_mps, first.wind_north_mps);
        }
        if altitude_asl_m >= last.height_asl_m {
            return (last.wind_east_mps, last.wind_north_mps);
        }
        let (i, s) = self.bracket(altitude_asl_m);
        let (a, b) = (&self.levels[i], &self.levels[i + 1]);
        (
            a.wind_east_mps + (b.wind_east_mps - a.wind_east_mps) * s,
            a.wind_north_mps + (b.wind_north_mps - a.wind_north_mps) * s,
        )
    }

    /// Reads a sounding: columns by name — height (`height`, `altitude`; m above sea level),
    /// `pressure` (hPa, mbar, kPa or Pa by the name's unit, else hPa below 2,000), `temp`
    /// (K, or °C by the name's unit or values below 150), and the wind as east/north
    /// components (`u`/`east`, `v`/`north`) or speed and direction (`speed`; `from`,
    /// `direction`: where it blows from, degrees), m/s (`kt`, `knot` in knots).
    ///
    /// ```
    /// let text = "pressure_hPa,height_m_ASL,temperature_K,wind_speed_m_s,wind_from_deg\n\
    ///             1000,100,288,5,270\n900,1000,282,10,270\n";
    /// let sounding = thrust_sim::read_sounding(text)?;
    /// let (east, north) = sounding.wind_east_north_mps(550.0);
    /// assert!((east - 7.5).abs() < 1e-9 && north.abs() < 1e-9);
    /// # Ok::<(), thrust_sim::DataError>(())
    /// ```
    pub fn parse(text: &str) -> Result<Sounding, DataError> {
        read_sounding(text)
    }
}

/// Reads a sounding file (see [`Sounding::parse`]).
pub fn read_sounding(text: &str) -> Result<Sounding, DataError> {
    let table = Table::parse(text)?;
    if table.header.is_empty() {
        return Err(
            "a sounding needs a header naming its columns (height, pressure, temperature, wind)"
                .into(),
        );
    }
    let need = |names: &[&str], what: &str| {
        table
            .column(names)
            .ok_or_else(|| format!("no {what} column (one named {})", names.join(" or ")))
    };
    let height = need(&["height", "altitude", "alt", "geopot"], "height")?;
    let pressure = need(&["pressure", "pres"], "pressure")?;
    let temperature = need(&["temperature", "temp"], "temperature")?;
    let east = table.column(&["u_east", "wind_u", "east", "u_"]);
    let north = table.column(&["v_north", "wind_v", "north", "v_"]);
    let speed = table.column(&["wind_speed", "speed", "wspd"]);
    let from = table.column(&["wind_from", "from", "direction", "wdir", "dir"]);
    let name = |i: usize| table.header[i].as_str();
    let pressure_unit = unit_of(
        name(pressure),
        &[
            (&["hpa", "mbar", "mb"], 100.0, 0.0),
            (&["kpa"], 1000.0, 0.0),
            (&["pa"], 1.0, 0.0),
        ],
    );
    let temperature_unit = unit_of(
        name(temperature),
        &[
            (&["_k", "(k)", " k", "kelvin"], 1.0, 0.0),
            (&["_c", "(c)", "degc", "°c", "celsius"], 1.0, 273.15),
        ],
    );
    let wind_unit =
        |i: usize| unit_of(name(i), &[(&["kt", "knot"], 0.514_444, 0.0)]).map_or(1.0, |u| u.0);
    let at = |row: &[f64], i: usize| row.get(i).copied().unwrap_or(f64::NAN);
    let max_pressure = table
        .rows
        .iter()
        .map(|(_, r)| at(r, pressure))
        .fold(0.0, f64::max);
    let min_temperature = table
        .rows
        .iter()
        .map(|(_, r)| at(r, temperature))
        .fold(f64::INFINITY, f64::min);
    let (p_factor, _) = pressure_unit.unwrap_or(if max_pressure < 2000.0 {
        (100.0, 0.0)
    } else {
        (1.0, 0.0)
    });
    let (_, t_offset) = temperature_unit.unwrap_or(if min_temperature < 150.0 {
        (1.0, 273.15)
    } else {
        (1.0, 0.0)
    });
    let mut levels = Vec::with_capacity(table.rows.len());
    for (line, row) in &table.rows {
        let (h, p, t) = (at(row, height), at(row, pressure), at(row, temperature));
        if h.is_nan() || p.is_nan() || t.is_nan() {
            return Err(DataError::at(
                *line,
                "height, pressure and temperature must be numbers",
            ));
        }
        let (wind_east_mps, wind_north_mps) = match (east, north, speed, from) {
            (Some(e), Some(n), _, _) => (at(row, e) * wind_unit(e), at(row, n) * wind_unit(n)),
            (_, _, Some(s), Some(d)) => {
                crate::flight::wind_components_mps(at(row, s) * wind_unit(s), at(row, d))
            }
            _ => (0.0, 0.0),
        };
        if !wind_east_mps.is_finite() || !wind_north_mps.is_finite() {
            return Err(DataError::at(*line, "the wind must be numbers"));
        }
        levels.push(Level {
            height_asl_m: h,
            pressure_pa: p * p_factor,
            temperature_k: t + t_offset,
            wind_east_mps,
            wind_north_mps,
        });
    }
    Sounding::new(levels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_from_the_names_and_wind_as_components_or_speed() {
        let kelvin = "height_m_ASL,pressure_hPa,temperature_K,wind_u_east_m_s,wind_v_north_m_s\n\
                      0,1000,288,3,-4\n1000,900,282,6,-8\n";
        let celsius = "altitude (m),pressure (Pa),temp (C),wind speed (kt),wind from (deg)\n\
                       0,100000,14.85,10,90\n1000,90000,8.85,10,90\n";
        let a = read_sounding(kelvin).unwrap();
        let b = read_sounding(celsius).unwrap();
        assert_eq!(a.levels()[1].pressure_pa, 90_000.0);
        assert!((b.levels()[0].temperature_k - 288.0).abs() < 1e-9);
        assert_eq!(a.wind_east_north_mps(500.0), (4.5, -6.0));
        // 10 knots from the east blow west.
        let (east, north) = b.wind_east_north_mps(0.0);
        assert!((east + 5.14444).abs() < 1e-9 && north.abs() < 1e-9);
        assert_eq!(a.air(0.0).pressure_pa, b.air(0.0).pressure_pa);
    }

    #[test]
    fn beyond_the_ends_the_us1976_shape_carries_on() {
        let us = Atmosphere::Us1976 {
            temperature_offset_k: 0.0,
        };
        let level = |h: f64| {
            let air = us.air(h);
            Level {
                height_asl_m: h,
                pressure_pa: air.pressure_pa,
                temperature_k: air.temperature_k + 5.0,
                wind_east_mps: 1.0,
                wind_north_mps: 0.0,
            }
        };
        let sounding = Sounding::new(vec![level(500.0), level(1500.0)]).unwrap();
        for h in [0.0, 3000.0] {
            let (ours, standard) = (sounding.air(h), us.air(h));
            assert!((ours.temperature_k - standard.temperature_k - 5.0).abs() < 1e-9);
            assert!((ours.pressure_pa / standard.pressure_pa - 1.0).abs() < 1e-12);
        }
        assert_eq!(sounding.wind_east_north_mps(-100.0), (1.0, 0.0));
        assert!(
            read_sounding("1,2,3\n4,5,6\n")
                .unwrap_err()
                .to_string()
                .contains("header")
        );
        assert!(
            read_sounding("height,pressure\n0,1000\n")
                .unwrap_err()
                .to_string()
                .contains("no temperature column")
        );
    }
}
