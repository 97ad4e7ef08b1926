//! Adding motor files to the user library: each file checked first (a file with a bad entry
//! is refused whole), a CSV curve stored as `.eng` with its metadata, nothing overwritten.

use crate::{FileMotors, LibraryError, LoadedMotor, Outcome, PositionedError, read_file};
use std::path::{Path, PathBuf};
use thrust_parser::{CurveMetadata, SourceFormat, read_csv_curve, write_eng};

/// True for a `.csv` path.
pub fn is_csv(path: &str) -> bool {
    SourceFormat::from_path(path) == Some(SourceFormat::Csv)
}

/// What a CSV curve does not carry, as a rocket file or the command line gives it.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct CurveInfo {
    /// Designation; default: the file's name.
    pub designation: Option<String>,
    /// Maker; default `unknown`.
    pub manufacturer: Option<String>,
    /// Casing diameter, mm; default 0 (unknown: it enters no flight, only the guide's fit).
    pub diameter_mm: Option<f64>,
    /// Casing length, mm; default 0 (unknown).
    pub length_mm: Option<f64>,
    /// Propellant mass, kg.
    pub propellant_mass_kg: Option<f64>,
    /// Loaded mass, kg.
    pub total_mass_kg: Option<f64>,
    /// Delays as in `.eng`; default none.
    pub delays: Option<String>,
    /// Negative thrusts read as zero (with a note) instead of refused.
    pub clamp_negative: bool,
}

impl CurveInfo {
    /// The metadata of the CSV curve at `path`: the masses are required when `flown` (a
    /// flight, a converted or imported file), 0 otherwise (`info`, `compare`).
    ///
    /// ```
    /// let info = thrust_library::CurveInfo { propellant_mass_kg: Some(0.01), total_mass_kg: Some(0.02), ..Default::default() };
    /// let metadata = info.metadata("tests/static_fire.csv", true)?;
    /// assert_eq!((metadata.designation.as_str(), metadata.manufacturer.as_str()), ("static_fire", "unknown"));
    /// assert!(thrust_library::CurveInfo::default().metadata("a.csv", true).is_err());
    /// # Ok::<(), thrust_library::LibraryError>(())
    /// ```
    ///
    /// # Errors
    /// [`LibraryError::CsvCurve`] when `flown` and a mass is missing.
    pub fn metadata(&self, path: &str, flown: bool) -> Result<CurveMetadata, LibraryError> {
        let masses = match (self.propellant_mass_kg, self.total_mass_kg) {
            (Some(propellant), Some(total)) => (propellant, total),
            _ if flown => {
                return Err(LibraryError::CsvCurve {
                    path: path.to_string(),
                });
            }
            (propellant, total) => (propellant.unwrap_or(0.0), total.unwrap_or(0.0)),
        };
        let stem = Path::new(path)
            .file_stem()
            .map_or_else(|| "curve".to_string(), |s| s.to_string_lossy().into_owned());
        Ok(CurveMetadata {
            designation: self.designation.clone().unwrap_or(stem),
            manufacturer: self
                .manufacturer
                .clone()
                .unwrap_or_else(|| "unknown".to_string()),
            diameter_mm: self.diameter_mm.unwrap_or(0.0),
            length_mm: self.length_mm.unwrap_or(0.0),
            propellant_mass_kg: masses.0,
            total_mass_kg: masses.1,
            delays: self.delays.clone().unwrap_or_default(),
            clamp_negative: self.clamp_negative,
        })
    }
}

/// Reads a CSV curve file into a motor, its metadata given.
pub fn read_csv_file(path: &Path, metadata: &CurveMetadata) -> Result<FileMotors, LibraryError> {
    let origin = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| LibraryError::Read {
        path: origin.clone(),
        source,
    })?;
    Ok(read_csv_bytes(&origin, &bytes, metadata))
}

/// [`read_csv_file`] on a file's bytes, `origin` naming it.
pub fn read_csv_bytes(origin: &str, bytes: &[u8], metadata: &CurveMetadata) -> FileMotors {
    let origin = origin.to_string();
    let (text, decode_warnings) = thrust_parser::decode_text(bytes);
    match read_csv_curve(&text, metadata) {
        Ok(mut parsed) => {
            parsed.warnings.splice(0..0, decode_warnings);
            FileMotors {
                motors: vec![LoadedMotor {
                    origin,
                    parsed,
                    delay: None,
                }],
                errors: Vec::new(),
            }
        }
        Err(error) => FileMotors {
            motors: Vec::new(),
            errors: vec![PositionedError { origin, error }],
        },
    }
}

/// A file name safe on every platform: letters, digits, `_`, `-`, `.`.
///
/// ```
/// assert_eq!(thrust_library::safe_file_name("Club G85/Blue"), "Club_G85_Blue");
/// ```
pub fn safe_file_name(stem: &str) -> String {
    stem.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '.' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// What importing one file did.
#[derive(Debug)]
pub struct Imported {
    /// Its motors, with their warnings.
    pub motors: Vec<LoadedMotor>,
    /// Where it went (or would go) in the library.
    pub target: PathBuf,
    /// What happened there; `None` for a dry run.
    pub outcome: Option<Outcome>,
}

/// Imports files into one user library folder, knowing what the library holds: it is read
/// once, and each file written is added to what it knows.
pub struct Importer {
    folder: PathBuf,
    /// The bundled motors and the folder's, as they stand.
    known: Vec<LoadedMotor>,
}

impl Importer {
    /// An importer into `folder` (read once, with the bundled files).
    pub fn new(folder: &Path) -> Importer {
        Importer {
            folder: folder.to_path_buf(),
            known: crate::library_motors(Some(folder)),
        }
    }

    /// Checks `path` and writes it into the library (a CSV curve, by its name or its content,
    /// with `metadata`, or a curve whose negative thrusts `options` clamped, as
    /// `MANUFACTURER_DESIGNATION.eng`; any other file as it is). A different file of the same
    /// name is replaced only with `force`; `dry_run` writes nothing.
    pub fn import(
        &mut self,
        path: &Path,
        force: bool,
        dry_run: bool,
        metadata: Option<&CurveMetadata>,
        (forced, options): (
            Option<thrust_parser::SourceFormat>,
            thrust_parser::ReadOptions,
        ),
    ) -> Result<Imported, LibraryError> {
        let origin = path.display().to_string();
        // A CSV curve by its name or, whatever its name, by its content.
        let as_csv = || match metadata {
            Some(metadata) => read_csv_file(path, metadata),
            None => Err(LibraryError::NotImported(format!(
                "{origin}: a CSV curve needs its metadata"
            ))),
        };
        let (file, csv) = if let Some(format) = forced {
            // A reader forced (`--input-format`): whatever the name or the content says.
            match format {
                thrust_parser::SourceFormat::Csv => (as_csv()?, true),
                other => (crate::read_file_with(path, Some(other), options)?, false),
            }
        } else if is_csv(&origin) {
            (as_csv()?, true)
        } else {
            match crate::read_file_with(path, None, options) {
                Err(LibraryError::CsvCurve { .. }) => (as_csv()?, true),
                other => (other?, false),
            }
        };
        // A clamped curve is not the file's: the library keeps what was read.
        let clamped = file.motors.iter().any(|m| {
            m.parsed
                .warnings
                .iter()
                .any(|w| w.kind == thrust_parser::WarningKind::CurveModified)
        });
        // Written out as read (a CSV curve, a clamped one) rather than copied as it is.
        let rewritten = csv || clamped;
        if let Some(first) = file.errors.first() {
            let more = file.errors.len() - 1;
            let others = if more > 0 {
                format!(" (and {more} more bad entries)")
            } else {
                String::new()
            };
            return Err(LibraryError::NotImported(format!(
                "{first}{others}; not imported"
            )));
        }
        let (name, bytes) = if rewritten {
            let motors: Vec<_> = file.motors.iter().map(|m| m.parsed.value.clone()).collect();
            let Some(motor) = motors.first() else {
                return Err(LibraryError::NotImported(format!("{origin}: no motor")));
            };
            let stem = safe_file_name(&format!("{}_{}", motor.manufacturer, motor.designation));
            (format!("{stem}.eng"), write_eng(&motors).text.into_bytes())
        } else {
            let Some(name) = path.file_name() else {
                return Err(LibraryError::NotImported(format!(
                    "{origin}: not a file name"
                )));
            };
            let bytes = std::fs::read(path).map_err(|source| LibraryError::Read {
                path: origin.clone(),
                source,
            })?;
            (name.to_string_lossy().into_owned(), bytes)
        };
        let target = self.folder.join(&name);
        // The same motors already in the library, under another name or bundled: refused, with
        // where they are (the same file again is no duplicate: it is left unchanged).
        let target_name = crate::user_origin(&self.folder, &target);
        let elsewhere = |motor: &thrust_parser::Motor| {
            self.known
                .iter()
                .find(|known| known.origin != target_name && same_motor(&known.parsed.value, motor))
                .map(|known| known.origin.clone())
        };
        let copies: Vec<String> = file
            .motors
            .iter()
            .filter_map(|m| elsewhere(&m.parsed.value))
            .collect();
        if !file.motors.is_empty() && copies.len() == file.motors.len() {
            return Err(LibraryError::NotImported(format!(
                "{origin}: already in the library as {}; not imported",
                copies.join(", ")
            )));
        }
        let outcome = if dry_run {
            None
        } else {
            let outcome = crate::write_atomically(&target, &bytes, force)?;
            // What the library now holds at the target, as a scan would read it.
            self.known.retain(|known| known.origin != target_name);
            if let Ok(written) = read_file(&target) {
                self.known
                    .extend(written.motors.into_iter().map(|motor| LoadedMotor {
                        origin: target_name.clone(),
                        ..motor
                    }));
            }
            Some(outcome)
        };
        Ok(Imported {
            motors: file.motors,
            target,
            outcome,
        })
    }
}

/// The same motor for a flight: name, maker, masses and every curve point's time and thrust
/// (a `.rse` file's per-point masses and CGs, which no flight uses, are left out, so the
/// `.eng` and `.rse` copies of one curve are one motor).
///
/// ```
/// let a8 = &thrust_parser::read_eng("A8 18 70 3-5 0.0033 0.01635 Estes\n0.1 5\n0.5 0\n")?[0].value;
/// let mut heavier = a8.clone();
/// heavier.total_mass_kg += 0.001;
/// let mut with_cg = a8.clone();
/// with_cg.points[0].cg_m = Some(0.035);
/// assert!(thrust_library::same_motor(a8, &a8.clone()) && !thrust_library::same_motor(a8, &heavier));
/// assert!(thrust_library::same_motor(a8, &with_cg));
/// # Ok::<(), thrust_parser::Error>(())
/// ```
pub fn same_motor(a: &thrust_parser::Motor, b: &thrust_parser::Motor) -> bool {
    a.designation.eq_ignore_ascii_case(&b.designation)
        && a.manufacturer.eq_ignore_ascii_case(&b.manufacturer)
        && a.propellant_mass_kg == b.propellant_mass_kg
        && a.total_mass_kg == b.total_mass_kg
        && a.points.len() == b.points.len()
        && a.points
            .iter()
            .zip(&b.points)
            .all(|(p, q)| p.time_s == q.time_s && p.thrust_n == q.thrust_n)
}
