//! The plain-data motor model shared by every reader and writer.

/// Where a motor was read from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SourceFormat {
    /// RASP `.eng` text.
    Eng,
    /// RockSim `.rse` XML.
    Rse,
    /// A `time,thrust` CSV curve with metadata given separately.
    Csv,
}

impl SourceFormat {
    /// The usual file extension, without the dot.
    ///
    /// ```
    /// assert_eq!(thrust_parser::SourceFormat::Rse.extension(), "rse");
    /// ```
    pub fn extension(self) -> &'static str {
        match self {
            SourceFormat::Eng => "eng",
            SourceFormat::Rse => "rse",
            SourceFormat::Csv => "csv",
        }
    }

    /// The format a file name's extension stands for (case-insensitive), if any.
    ///
    /// ```
    /// use thrust_parser::SourceFormat;
    /// assert_eq!(SourceFormat::from_path("motors/Estes_A8.ENG"), Some(SourceFormat::Eng));
    /// assert_eq!(SourceFormat::from_path("notes.pdf"), None);
    /// ```
    pub fn from_path(path: &str) -> Option<SourceFormat> {
        let extension = path.rsplit_once('.')?.1.to_ascii_lowercase();
        match extension.as_str() {
            "eng" | "rasp" => Some(SourceFormat::Eng),
            "rse" => Some(SourceFormat::Rse),
            "csv" | "txt" => Some(SourceFormat::Csv),
            _ => None,
        }
    }
}

/// How a motor is built, as far as the file says.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum MotorType {
    /// Not stated (every `.eng` file).
    #[default]
    Unknown,
    /// A single-use (disposable) motor.
    SingleUse,
    /// A reloadable casing with a reload.
    Reloadable,
    /// A hybrid motor.
    Hybrid,
}

impl MotorType {
    /// The RockSim spelling (`single-use`, `reloadable`, `hybrid`, `unspecified`).
    ///
    /// ```
    /// assert_eq!(thrust_parser::MotorType::SingleUse.as_str(), "single-use");
    /// ```
    pub fn as_str(self) -> &'static str {
        match self {
            MotorType::Unknown => "unspecified",
            MotorType::SingleUse => "single-use",
            MotorType::Reloadable => "reloadable",
            MotorType::Hybrid => "hybrid",
        }
    }
}

/// The ejection delays a motor is sold with.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Delays {
    /// Delays in seconds after burnout, ascending, without repeats. `0` fires at burnout.
    pub seconds: Vec<f64>,
    /// True when a plugged version (no ejection charge) exists.
    pub plugged: bool,
}

impl Delays {
    /// True when neither a delay nor a plugged version is listed.
    ///
    /// ```
    /// assert!(thrust_parser::Delays::default().is_empty());
    /// ```
    pub fn is_empty(&self) -> bool {
        self.seconds.is_empty() && !self.plugged
    }

    /// The delays as text, `plugged` standing for the plugged version (empty when none).
    ///
    /// ```
    /// let delays = thrust_parser::Delays { seconds: vec![3.0, 5.0], plugged: true };
    /// assert_eq!(delays.listed("P"), "3, 5, P");
    /// ```
    pub fn listed(&self, plugged: &str) -> String {
        let mut list: Vec<String> = self.seconds.iter().map(|d| format!("{d}")).collect();
        if self.plugged {
            list.push(plugged.to_string());
        }
        list.join(", ")
    }
}

/// One sample of a thrust curve, after normalisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// Time since ignition, s.
    pub time_s: f64,
    /// Thrust, N.
    pub thrust_n: f64,
    /// Propellant left at this instant, kg (only from `.rse` files that carry it).
    pub propellant_mass_kg: Option<f64>,
    /// Centre of gravity from the motor's forward end, m (only from `.rse`).
    pub cg_m: Option<f64>,
}

impl CurvePoint {
    /// A point with time and thrust only.
    ///
    /// ```
    /// let p = thrust_parser::CurvePoint::new(0.5, 12.0);
    /// assert_eq!((p.time_s, p.thrust_n), (0.5, 12.0));
    /// ```
    pub fn new(time_s: f64, thrust_n: f64) -> CurvePoint {
        CurvePoint {
            time_s,
            thrust_n,
            propellant_mass_kg: None,
            cg_m: None,
        }
    }
}

/// A rocket motor: metadata in SI units and a normalised thrust curve.
///
/// Produced by [`crate::read_eng`], [`crate::read_rse`] and [`crate::read_csv_curve`]; the
/// curve starts at `t = 0`, its times never decrease (equal times form a step where the later
/// value holds) and it ends at the last point, after which thrust is zero.
#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    /// Designation as the file gives it, less a trailing delay (`C6`, `L850W`, `M1670-BS`).
    pub designation: String,
    /// Common name: class letter and average thrust (`C6`, `L850`, `K360`).
    pub common_name: String,
    /// Manufacturer as written in the file (`Estes`, `AT`, `CTI`).
    pub manufacturer: String,
    /// Casing diameter, m.
    pub diameter_m: f64,
    /// Casing length, m.
    pub length_m: f64,
    /// Available ejection delays.
    pub delays: Delays,
    /// Propellant (all consumables) mass, kg.
    pub propellant_mass_kg: f64,
    /// Loaded motor mass, kg.
    pub total_mass_kg: f64,
    /// Normalised thrust curve.
    pub points: Vec<CurvePoint>,
    /// Comment text of the entry (lines joined with `\n`).
    pub comments: String,
    /// Single-use, reloadable, hybrid or unknown.
    pub motor_type: MotorType,
    /// The format the motor was read from.
    pub source_format: SourceFormat,
}

impl Motor {
    /// Mass of the empty motor after burnout, kg.
    ///
    /// ```
    /// # let text = "A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n";
    /// let motor = &thrust_parser::read_eng(text)?[0].value;
    /// assert!((motor.burnout_mass_kg() - 0.01305).abs() < 1e-12);
    /// # Ok::<(), thrust_parser::Error>(())
    /// ```
    pub fn burnout_mass_kg(&self) -> f64 {
        self.total_mass_kg - self.propellant_mass_kg
    }

    /// Time of the last curve point (burn end), s.
    ///
    /// ```
    /// # let text = "A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n";
    /// let motor = &thrust_parser::read_eng(text)?[0].value;
    /// assert_eq!(motor.burn_end_s(), 0.5);
    /// # Ok::<(), thrust_parser::Error>(())
    /// ```
    pub fn burn_end_s(&self) -> f64 {
        self.points.last().map_or(0.0, |p| p.time_s)
    }

    /// True when every point carries a per-point propellant mass.
    ///
    /// ```
    /// # let text = "A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n";
    /// let motor = &thrust_parser::read_eng(text)?[0].value;
    /// assert!(!motor.has_point_masses());
    /// # Ok::<(), thrust_parser::Error>(())
    /// ```
    pub fn has_point_masses(&self) -> bool {
        !self.points.is_empty() && self.points.iter().all(|p| p.propellant_mass_kg.is_some())
    }

    /// True when every point carries a per-point centre of gravity.
    ///
    /// ```
    /// # let text = "A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n";
    /// let motor = &thrust_parser::read_eng(text)?[0].value;
    /// assert!(!motor.has_point_cgs());
    /// # Ok::<(), thrust_parser::Error>(())
    /// ```
    pub fn has_point_cgs(&self) -> bool {
        !self.points.is_empty() && self.points.iter().all(|p| p.cg_m.is_some())
    }
}

fn close(a: f64, b: f64, relative: f64) -> bool {
    a == b || (a - b).abs() <= relative * a.abs().max(b.abs())
}

/// The first difference between two motors in what the writers must keep: designation,
/// manufacturer, delays, masses, dimensions and curve points (numbers to `relative`
/// tolerance); `None` when they agree. Comments, motor type and per-point mass and CG are
/// not compared.
///
/// ```
/// let text = "A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n";
/// let a = thrust_parser::read_eng(text)?.remove(0).value;
/// let mut b = a.clone();
/// assert_eq!(thrust_parser::motor_difference(&a, &b, 1e-6), None);
/// b.total_mass_kg *= 1.001;
/// assert!(thrust_parser::motor_difference(&a, &b, 1e-6).unwrap().starts_with("total mass"));
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn motor_difference(a: &Motor, b: &Motor, relative: f64) -> Option<String> {
    if a.designation != b.designation || a.manufacturer != b.manufacturer {
        return Some(format!(
            "names: {} {} vs {} {}",
            a.manufacturer, a.designation, b.manufacturer, b.designation
        ));
    }
    for (name, x, y) in [
        ("diameter", a.diameter_m, b.diameter_m),
        ("length", a.length_m, b.length_m),
        (
            "propellant mass",
            a.propellant_mass_kg,
            b.propellant_mass_kg,
        ),
        ("total mass", a.total_mass_kg, b.total_mass_kg),
    ] {
        if !close(x, y, relative) {
            return Some(format!("{name}: {x} vs {y}"));
        }
    }
    let (da, db) = (&a.delays, &b.delays);
    if da.plugged != db.plugged
        || da.seconds.len() != db.seconds.len()
        || da
            .seconds
            .iter()
            .zip(&db.seconds)
            .any(|(x, y)| !close(*x, *y, relative))
    {
        return Some(format!("delays: {da:?} vs {db:?}"));
    }
    if a.points.len() != b.points.len() {
        return Some(format!(
            "point count: {} vs {}",
            a.points.len(),
            b.points.len()
        ));
    }
    a.points.iter().zip(&b.points).find_map(|(p, q)| {
        (!close(p.time_s, q.time_s, relative) || !close(p.thrust_n, q.thrust_n, relative)).then(
            || {
                format!(
                    "point ({}, {}) vs ({}, {})",
                    p.time_s, p.thrust_n, q.time_s, q.thrust_n
                )
            },
        )
    })
}
