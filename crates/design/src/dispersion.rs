//! Monte Carlo dispersion: declared spreads, reproducible draws per sample, and summary
//! statistics.
//!
//! Every sample draws from its own generator seeded by (seed, sample index), so a run gives
//! the same numbers whatever the number of threads or the order samples are flown in.

/// How one input varies about its nominal value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spread {
    /// Normal with this standard deviation.
    Normal {
        /// σ, in the unit of the input.
        sd: f64,
    },
    /// Uniform on nominal ± this half-width.
    Uniform {
        /// Half-width, in the unit of the input.
        half_width: f64,
    },
}

impl Spread {
    /// The distribution's standard deviation (a uniform's is half-width/√3).
    ///
    /// ```
    /// use thrust_design::Spread;
    /// assert_eq!(Spread::Normal { sd: 2.0 }.sd(), 2.0);
    /// assert!((Spread::Uniform { half_width: 3.0f64.sqrt() }.sd() - 1.0).abs() < 1e-15);
    /// ```
    pub fn sd(&self) -> f64 {
        match *self {
            Spread::Normal { sd } => sd,
            Spread::Uniform { half_width } => half_width / 3.0f64.sqrt(),
        }
    }

    fn draw(&self, rng: &mut SampleRng) -> f64 {
        match *self {
            Spread::Normal { sd } => sd * rng.normal(),
            Spread::Uniform { half_width } => {
                let u = rng.uniform();
                // Two words per draw, as a normal draw takes.
                rng.next_u64();
                half_width * (2.0 * u - 1.0)
            }
        }
    }
}

/// The `[dispersion]` table: which inputs vary, and how. Each offset is added to the
/// nominal value (the impulse as a percentage of it).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dispersion {
    /// Dry mass, kg.
    pub dry_mass_kg: Option<Spread>,
    /// Drag coefficient (added to the constant or to every point of a Mach table).
    pub cd: Option<Spread>,
    /// Motor total impulse, % (the thrust curve scaled; propellant mass kept).
    pub total_impulse_percent: Option<Spread>,
    /// Ejection delay, s.
    pub delay_s: Option<Spread>,
    /// Rail tilt away from its nominal angle, degrees (in the launch plane; a tilted rail is
    /// flown by the 3-DOF model).
    pub rail_angle_deg: Option<Spread>,
    /// Wind speed, m/s (negative draws clamp at 0).
    pub wind_mps: Option<Spread>,
    /// Wind direction, degrees.
    pub wind_from_deg: Option<Spread>,
    /// An upper stage's ignition delay, s (negative totals clamp at 0).
    pub ignition_delay_s: Option<Spread>,
    /// A stage's separation delay, s (negative totals clamp at 0).
    pub separation_delay_s: Option<Spread>,
    /// The thrust's angle off the axis, degrees, toward a direction drawn uniformly around it
    /// (6-DOF; its size is the draw's magnitude).
    pub thrust_misalignment_deg: Option<Spread>,
    /// The dry CG moved along the axis, m (6-DOF).
    pub cg_offset_m: Option<Spread>,
}

/// One sample's offsets from the nominal inputs.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Perturbation {
    /// Added to the dry mass, kg.
    pub dry_mass_kg: f64,
    /// Added to C_D.
    pub cd: f64,
    /// Added to the total impulse, %.
    pub total_impulse_percent: f64,
    /// Added to the ejection delay, s.
    pub delay_s: f64,
    /// Rail tilt from nominal, degrees.
    pub rail_angle_deg: f64,
    /// Added to the wind speed, m/s.
    pub wind_mps: f64,
    /// Added to the wind direction, degrees.
    pub wind_from_deg: f64,
    /// Added to the stage's ignition delay, s.
    pub ignition_delay_s: f64,
    /// Added to the stage's separation delay, s.
    pub separation_delay_s: f64,
    /// The thrust's angle off the axis, degrees.
    pub thrust_misalignment_deg: f64,
    /// The direction it leans to, around the axis, rad.
    pub thrust_misalignment_azimuth_rad: f64,
    /// Added to the dry CG's distance from the tip, m.
    pub cg_offset_m: f64,
}

impl Dispersion {
    /// True when no input varies.
    pub fn is_empty(&self) -> bool {
        *self == Dispersion::default()
    }

    /// The offsets of sample `index` of a run seeded with `seed`: the same for the same
    /// pair, whichever thread draws it.
    ///
    /// ```
    /// use thrust_design::{Dispersion, Spread};
    /// let d = Dispersion { dry_mass_kg: Some(Spread::Normal { sd: 0.002 }), ..Dispersion::default() };
    /// assert_eq!(d.draw(7, 41), d.draw(7, 41));
    /// assert_ne!(d.draw(7, 41), d.draw(7, 42));
    /// assert_eq!(d.draw(7, 41).cd, 0.0);
    /// ```
    pub fn draw(&self, seed: u64, index: u64) -> Perturbation {
        let mut rng = SampleRng::new(seed, index);
        // Always the same number of draws per input, so adding a spread to one input does
        // not change the others' samples.
        let mut next = |spread: Option<Spread>| {
            let value = spread.map_or(0.0, |s| s.draw(&mut rng));
            if spread.is_none() {
                rng.skip();
            }
            value
        };
        Perturbation {
            dry_mass_kg: next(self.dry_mass_kg),
            cd: next(self.cd),
            total_impulse_percent: next(self.total_impulse_percent),
            delay_s: next(self.delay_s),
            rail_angle_deg: next(self.rail_angle_deg),
            wind_mps: next(self.wind_mps),
            wind_from_deg: next(self.wind_from_deg),
            ignition_delay_s: next(self.ignition_delay_s),
            separation_delay_s: next(self.separation_delay_s),
            thrust_misalignment_deg: next(self.thrust_misalignment_deg).abs(),
            thrust_misalignment_azimuth_rad: next(Some(Spread::Uniform {
                half_width: std::f64::consts::PI,
            })) + std::f64::consts::PI,
            cg_offset_m: next(self.cg_offset_m),
        }
    }

    /// These spreads with `own`'s wherever `own` sets one (a stage's `[stage.dispersion]`
    /// over the file's `[dispersion]`).
    ///
    /// ```
    /// use thrust_design::{Dispersion, Spread};
    /// let all = Dispersion { cd: Some(Spread::Normal { sd: 0.05 }), delay_s: Some(Spread::Normal { sd: 0.5 }), ..Dispersion::default() };
    /// let own = Dispersion { delay_s: Some(Spread::Uniform { half_width: 1.0 }), ..Dispersion::default() };
    /// let merged = all.overridden_by(&own);
    /// assert_eq!((merged.cd, merged.delay_s), (all.cd, own.delay_s));
    /// ```
    pub fn overridden_by(&self, own: &Dispersion) -> Dispersion {
        Dispersion {
            dry_mass_kg: own.dry_mass_kg.or(self.dry_mass_kg),
            cd: own.cd.or(self.cd),
            total_impulse_percent: own.total_impulse_percent.or(self.total_impulse_percent),
            delay_s: own.delay_s.or(self.delay_s),
            rail_angle_deg: own.rail_angle_deg.or(self.rail_angle_deg),
            wind_mps: own.wind_mps.or(self.wind_mps),
            wind_from_deg: own.wind_from_deg.or(self.wind_from_deg),
            ignition_delay_s: own.ignition_delay_s.or(self.ignition_delay_s),
            separation_delay_s: own.separation_delay_s.or(self.separation_delay_s),
            thrust_misalignment_deg: own.thrust_misalignment_deg.or(self.thrust_misalignment_deg),
            cg_offset_m: own.cg_offset_m.or(self.cg_offset_m),
        }
    }
}

/// A small, fast generator (SplitMix64) for one sample's draws.
#[derive(Debug, Clone)]
pub struct SampleRng {
    state: u64,
}

impl SampleRng {
    /// The generator of sample `index` of a run seeded with `seed`.
    pub fn new(seed: u64, index: u64) -> SampleRng {
        let mut rng = SampleRng {
            state: seed ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03),
        };
        rng.next_u64();
        rng
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform on [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal (Box–Muller, two uniforms per draw).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }

    /// Consumes what one draw consumes.
    fn skip(&mut self) {
        self.next_u64();
        self.next_u64();
    }
}

/// Mean, standard deviation, extremes and percentiles of a sample.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Statistics {
    /// Values counted.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1).
    pub std: f64,
    /// Smallest.
    pub min: f64,
    /// 5th percentile.
    pub p05: f64,
    /// Median.
    pub p50: f64,
    /// 95th percentile.
    pub p95: f64,
    /// Largest.
    pub max: f64,
}

impl Statistics {
    /// The statistics of `values` (NaNs left out); percentiles by linear interpolation
    /// between order statistics.
    ///
    /// ```
    /// let s = thrust_design::Statistics::of(&[1.0, 2.0, 3.0, 4.0, 5.0]);
    /// assert_eq!((s.mean, s.p50, s.min, s.max), (3.0, 3.0, 1.0, 5.0));
    /// assert!((s.std - 2.5f64.sqrt()).abs() < 1e-15);
    /// assert!((s.p05 - 1.2).abs() < 1e-12);
    /// ```
    pub fn of(values: &[f64]) -> Statistics {
        let mut sorted: Vec<f64> = values.iter().copied().filter(|v| !v.is_nan()).collect();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        if n == 0 {
            return Statistics::default();
        }
        let (first, last) = (sorted[0], sorted[n - 1]);
        // All equal: exactly that value (a sum of n copies divided by n may miss it by an ulp).
        let mean = if first == last {
            first
        } else {
            sorted.iter().sum::<f64>() / n as f64
        };
        let variance = if n > 1 && first != last {
            sorted.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64
        } else {
            0.0
        };
        let percentile = |p: f64| {
            let position = p * (n - 1) as f64;
            let low = position.floor() as usize;
            let high = (low + 1).min(n - 1);
            sorted[low] + (sorted[high] - sorted[low]) * (position - low as f64)
        };
        Statistics {
            count: n,
            mean,
            std: variance.sqrt(),
            min: sorted[0],
            p05: percentile(0.05),
            p50: percentile(0.5),
            p95: percentile(0.95),
            max: sorted[n - 1],
        }
    }

    /// Half-width of the 95 % confidence interval of the mean, 1.96·s/√n.
    pub fn mean_half_width_95(&self) -> f64 {
        if self.count < 2 {
            f64::INFINITY
        } else {
            1.96 * self.std / (self.count as f64).sqrt()
        }
    }
}
