//! The motor library: where motors come from — a file path, or a name in the bundled files
//! (embedded in the crate from the workspace's `motors/`) and the user library folders.
//!
//! ```
//! let c6 = thrust_library::resolve("Estes C6-5", None)?;
//! assert_eq!(c6.motors[0].parsed.value.designation, "C6");
//! assert_eq!(c6.motors[0].delay, Some(thrust_parser::SelectedDelay::Seconds(5.0)));
//! assert!(thrust_library::resolve("Z9000", None).is_err());
//! # Ok::<(), thrust_library::LibraryError>(())
//! ```
#![deny(missing_docs)]
#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use std::path::{Path, PathBuf};
use thrust_parser::{
    Error, Motor, Parsed, ReadOptions, SelectedDelay, SourceFormat, find_motor,
    read_motor_entries_with,
};

mod import;
mod store;

pub use import::{
    CurveInfo, Imported, Importer, is_csv, read_csv_bytes, read_csv_file, safe_file_name,
    same_motor,
};
pub use store::{Outcome, StoreError, write_atomically};

mod bundled {
    include!(concat!(env!("OUT_DIR"), "/bundled.rs"));
}

/// Why a motor argument or a library could not be read.
#[derive(Debug, thiserror::Error)]
pub enum LibraryError {
    /// A file that cannot be read.
    #[error("{path}: cannot read: {source}")]
    Read {
        /// The file.
        path: String,
        /// The reason.
        source: std::io::Error,
    },
    /// A path that does not exist.
    #[error("{0}: no such file")]
    NoSuchFile(String),
    /// A file whose contents do not read as motors.
    #[error(transparent)]
    Parse(#[from] PositionedError),
    /// A name the library does not know, or knows several motors by.
    #[error("{0}")]
    Lookup(String),
    /// A file refused by the import (a bad entry, no motor).
    #[error("{0}")]
    NotImported(String),
    /// A file that could not be written.
    #[error(transparent)]
    Store(#[from] StoreError),
    /// No user library folder could be found.
    #[error("no data directory on this platform; give --library DIR or set THRUST_LIBRARY")]
    NoDataDirectory,
    /// A file whose content is a CSV curve (time, thrust), which needs its metadata.
    #[error(
        "{path}: a CSV curve (time, thrust), whatever its name says; it carries no masses: give \
         them ([motor] propellant_mass_kg and total_mass_kg in a rocket file, \
         --propellant-mass-kg and --total-mass-kg on the command line)"
    )]
    CsvCurve {
        /// The file.
        path: String,
    },
}

/// A motor with where it came from.
#[derive(Debug, Clone)]
pub struct LoadedMotor {
    /// The file path, or `bundled:NAME` for a bundled file.
    pub origin: String,
    /// The motor and its warnings.
    pub parsed: Parsed<Motor>,
    /// The delay a name selected (`C6-5`).
    pub delay: Option<SelectedDelay>,
}

/// A file's motors, and the entries that failed (with the error's position).
pub struct FileMotors {
    /// The motors that read.
    pub motors: Vec<LoadedMotor>,
    /// The entries that did not.
    pub errors: Vec<PositionedError>,
}

/// A parser error with the file it came from; displays as `file:line:col: message (hint)`.
#[derive(Debug, Clone)]
pub struct PositionedError {
    /// The file (or `bundled:NAME`).
    pub origin: String,
    /// The parser's error, with its position.
    pub error: Error,
}

impl std::fmt::Display for PositionedError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}:{}", self.origin, self.error)
    }
}

impl std::error::Error for PositionedError {}

/// The user library folder: `--library`, else `$THRUST_LIBRARY`, else the platform data
/// directory (`~/.local/share/thrust/motors` on Linux).
pub fn user_library_dir(flag: Option<&Path>) -> Result<PathBuf, LibraryError> {
    if let Some(dir) = flag {
        return Ok(dir.to_path_buf());
    }
    if let Some(dir) = std::env::var_os("THRUST_LIBRARY").filter(|d| !d.is_empty()) {
        return Ok(PathBuf::from(dir));
    }
    dirs::data_dir()
        .map(|d| d.join("thrust").join("motors"))
        .ok_or(LibraryError::NoDataDirectory)
}

fn format_of(path: &str) -> Option<SourceFormat> {
    SourceFormat::from_path(path).filter(|f| *f != SourceFormat::Csv)
}

/// The format a motor file's content has, whatever its name: XML with an `<engine` is
/// `.rse`; a first line of content (after `;` comments and blank lines) with a comma, or a
/// `time … thrust` header, is a CSV curve unless an `.eng` header (seven fields) follows;
/// anything else is `.eng` (a bare curve of whitespace-separated numbers too: the `.eng`
/// reader's error says how to read it as CSV).
///
/// ```
/// use thrust_parser::SourceFormat;
/// assert_eq!(thrust_library::content_format(b"; test\nA8 18 70 3 0.0033 0.01635 Estes\n0.1 5\n"), SourceFormat::Eng);
/// assert_eq!(thrust_library::content_format(b"0,1.82787768\n0.1,40\n"), SourceFormat::Csv);
/// assert_eq!(thrust_library::content_format(b"time (s);thrust (N)\n0 0\n"), SourceFormat::Csv);
/// assert_eq!(thrust_library::content_format(b"0.0 3.8\n0.022 4.24\n"), SourceFormat::Eng);
/// ```
pub fn content_format(bytes: &[u8]) -> SourceFormat {
    let head = String::from_utf8_lossy(&bytes[..bytes.len().min(4096)]);
    if head.contains("<engine") {
        return SourceFormat::Rse;
    }
    let first = head
        .lines()
        .map(|l| l.trim_start_matches('\u{feff}').trim())
        .find(|l| !l.is_empty() && !l.starts_with(';') && !l.starts_with('#'));
    let Some(first) = first else {
        return SourceFormat::Eng;
    };
    let lower = first.to_ascii_lowercase();
    let header = lower.starts_with("time") && lower.contains("thrust");
    // An .eng header further down (data typed before it) keeps the file an .eng.
    let eng_header = head.lines().any(|l| {
        let l = l.trim();
        !l.starts_with(';') && l.split_whitespace().count() >= 7
    });
    if (first.contains(',') || header) && !eng_header {
        SourceFormat::Csv
    } else {
        SourceFormat::Eng
    }
}

/// Reads every motor of a `.eng`/`.rse` file's bytes.
pub fn read_file_bytes(origin: &str, bytes: &[u8]) -> Result<FileMotors, PositionedError> {
    read_file_bytes_with(origin, bytes, None, ReadOptions::default())
}

/// [`read_file_bytes`] as `format` when given (else by content and name), with `options`.
pub fn read_file_bytes_with(
    origin: &str,
    bytes: &[u8],
    format: Option<SourceFormat>,
    options: ReadOptions,
) -> Result<FileMotors, PositionedError> {
    let format = format.unwrap_or_else(|| match content_format(bytes) {
        SourceFormat::Rse => SourceFormat::Rse,
        _ => format_of(origin).unwrap_or(SourceFormat::Eng),
    });
    let entries =
        read_motor_entries_with(bytes, format, options).map_err(|error| PositionedError {
            origin: origin.into(),
            error,
        })?;
    let mut result = FileMotors {
        motors: Vec::new(),
        errors: Vec::new(),
    };
    for entry in entries {
        match entry {
            Ok(parsed) => result.motors.push(LoadedMotor {
                origin: origin.into(),
                parsed,
                delay: None,
            }),
            Err(error) => result.errors.push(PositionedError {
                origin: origin.into(),
                error,
            }),
        }
    }
    Ok(result)
}

/// Reads a `.eng` or `.rse` file from disk as that format, whatever its name and content say
/// (`--input-format`, `[motor] format`).
pub fn read_file_as(path: &Path, format: SourceFormat) -> Result<FileMotors, LibraryError> {
    read_file_with(path, Some(format), ReadOptions::default())
}

/// Reads a motor file from disk; a CSV curve (by its content) is [`LibraryError::CsvCurve`]:
/// [`read_csv_file`] reads it with its metadata.
pub fn read_file(path: &Path) -> Result<FileMotors, LibraryError> {
    read_file_with(path, None, ReadOptions::default())
}

/// Reads a `.eng`/`.rse` file from disk as `format` (else by its content and name, a CSV
/// curve by content being [`LibraryError::CsvCurve`]) with `options`: a static fire's
/// negative tail clamped (`--clamp-negative`, `[motor] clamp_negative`).
pub fn read_file_with(
    path: &Path,
    format: Option<SourceFormat>,
    options: ReadOptions,
) -> Result<FileMotors, LibraryError> {
    let origin = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| LibraryError::Read {
        path: origin.clone(),
        source,
    })?;
    if format.is_none() && content_format(&bytes) == SourceFormat::Csv {
        return Err(LibraryError::CsvCurve { path: origin });
    }
    Ok(read_file_bytes_with(&origin, &bytes, format, options)?)
}

/// The motors of a library, and the files that did not read.
pub struct LibraryScan {
    /// Every motor that read.
    pub motors: Vec<LoadedMotor>,
    /// Files skipped because they do not parse (with the first error).
    pub skipped: Vec<String>,
}

/// Motor files under `dir`, sorted, through sub-folders (8 levels at most).
fn motor_files(dir: &Path, depth: u32, found: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for path in entries.filter_map(Result::ok).map(|e| e.path()) {
        if path.is_dir() {
            if depth < 8 {
                motor_files(&path, depth + 1, found);
            }
        } else if format_of(&path.to_string_lossy()).is_some() {
            found.push(path);
        }
    }
}

/// Every motor of the bundled files and the user library (read in parallel; files that
/// fail are skipped and listed).
pub fn scan_library(user_dir: Option<&Path>) -> LibraryScan {
    use rayon::prelude::*;
    let mut paths = Vec::new();
    if let Some(dir) = user_dir {
        motor_files(dir, 0, &mut paths);
    }
    paths.sort();
    let bundled = bundled::BUNDLED.par_iter().map(|(name, bytes)| {
        read_file_bytes(&format!("bundled:{name}"), bytes).map_err(|e| e.to_string())
    });
    let user = paths.par_iter().map(|path| {
        let mut file = read_file(path).map_err(|e| e.to_string())?;
        if let Some(dir) = user_dir {
            let origin = user_origin(dir, path);
            for motor in &mut file.motors {
                motor.origin.clone_from(&origin);
            }
        }
        Ok(file)
    });
    let files: Vec<Result<FileMotors, String>> = bundled.chain(user).collect();
    let mut scan = LibraryScan {
        motors: Vec::new(),
        skipped: Vec::new(),
    };
    for file in files {
        match file {
            Ok(file) if file.motors.is_empty() => scan.skipped.push(
                file.errors
                    .first()
                    .map_or_else(|| "no motors".to_string(), |e| e.to_string()),
            ),
            Ok(file) => scan.motors.extend(file.motors),
            Err(error) => scan.skipped.push(error),
        }
    }
    scan
}

/// How a user library file is named in lists and in `[motor] source`: `user:` and its path
/// inside the library, with `/` between folders.
pub(crate) fn user_origin(dir: &Path, path: &Path) -> String {
    let inside = path.strip_prefix(dir).unwrap_or(path);
    let parts: Vec<String> = inside
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    format!("user:{}", parts.join("/"))
}

/// The file a `user:PATH` argument names inside the user library: a relative path that stays
/// inside it.
fn user_file(inside: &str, user_dir: Option<&Path>) -> Result<std::path::PathBuf, LibraryError> {
    let Some(dir) = user_dir else {
        return Err(LibraryError::Lookup(format!(
            "\"user:{inside}\" names a user library file, but there is no user library (--library DIR or THRUST_LIBRARY)"
        )));
    };
    let relative = Path::new(inside);
    let stays_inside = relative
        .components()
        .all(|c| matches!(c, std::path::Component::Normal(_)));
    if inside.is_empty() || !stays_inside {
        return Err(LibraryError::Lookup(format!(
            "\"user:{inside}\": a user library file is named by its path inside the library, as thrust motors lists it (user:Estes_C6.eng)"
        )));
    }
    let path = dir.join(relative);
    if !path.is_file() {
        return Err(LibraryError::Lookup(format!(
            "no file \"{inside}\" in the user library {}",
            dir.display()
        )));
    }
    Ok(path)
}

/// Every motor of the bundled files and the user library (files that fail are skipped).
pub fn library_motors(user_dir: Option<&Path>) -> Vec<LoadedMotor> {
    scan_library(user_dir).motors
}

/// True when the argument names a file rather than a library motor.
fn looks_like_path(argument: &str) -> bool {
    // "1/2A6-2" is a name: fractional classes are not folders.
    let without_fractions =
        ["1/2", "1/4", "1/8"]
            .iter()
            .fold(argument.to_string(), |text, fraction| {
                text.replace(&format!("{fraction}A"), "")
                    .replace(&format!("{fraction}a"), "")
            });
    Path::new(argument).exists()
        || without_fractions.contains('/')
        || argument.contains('\\')
        || SourceFormat::from_path(argument).is_some()
}

/// Resolves a motor argument: a path gives every motor of that file; a name gives the one
/// library motor it means (ambiguous names are an error listing the candidates).
pub fn resolve(argument: &str, user_dir: Option<&Path>) -> Result<FileMotors, LibraryError> {
    // A bundled file as `thrust info` names it: all its motors.
    if let Some(name) = argument.strip_prefix("bundled:") {
        let Some((_, bytes)) = bundled::BUNDLED.iter().find(|(file, _)| *file == name) else {
            let names: Vec<&str> = bundled::BUNDLED.iter().map(|(file, _)| *file).collect();
            return Err(LibraryError::Lookup(format!(
                "no bundled file \"{name}\"; the bundled files are {}",
                names.join(", ")
            )));
        };
        return Ok(read_file_bytes(argument, bytes)?);
    }
    // A user library file as `thrust motors` names it: all its motors.
    if let Some(inside) = argument.strip_prefix("user:") {
        let mut file = read_file(&user_file(inside, user_dir)?)?;
        for motor in &mut file.motors {
            motor.origin = argument.to_string();
        }
        return Ok(file);
    }
    let path = Path::new(argument);
    if path.is_file() {
        return read_file(path);
    }
    if looks_like_path(argument) {
        return Err(LibraryError::NoSuchFile(argument.to_string()));
    }
    resolve_name(argument, &library_motors(user_dir))
}

/// The one motor the library name `argument` (`C6-5`, `Estes C6`) names among `library`
/// (the bundled motors and a user folder's, as [`library_motors`] scans them): by the rules
/// of [`resolve`], without reading any file (a server looks names up in the library it
/// scanned once).
///
/// ```
/// let library = thrust_library::library_motors(None);
/// let found = thrust_library::resolve_name("C6-5", &library)?;
/// assert_eq!(found.motors[0].parsed.value.designation, "C6");
/// // A file beside the caller is no library name: it is not read.
/// assert!(thrust_library::resolve_name("Cargo.toml", &library).is_err());
/// # Ok::<(), thrust_library::LibraryError>(())
/// ```
pub fn resolve_name(argument: &str, library: &[LoadedMotor]) -> Result<FileMotors, LibraryError> {
    // A name the user library holds resolves to it over the bundled files.
    let (user, bundled): (Vec<&LoadedMotor>, Vec<&LoadedMotor>) = library
        .iter()
        .partition(|m| !m.origin.starts_with("bundled:"));
    let plain = |motors: &[&LoadedMotor]| -> Vec<Motor> {
        motors.iter().map(|m| m.parsed.value.clone()).collect()
    };
    let user_plain = plain(&user);
    let bundled_plain = plain(&bundled);
    let lookup = |name: &str| -> Result<LoadedMotor, (bool, LibraryError)> {
        let (found, pool) = match find_motor(&user_plain, name) {
            Ok(found) => (found, &user),
            Err(thrust_parser::LookupError::Ambiguous { .. }) => {
                let candidates: Vec<String> = user
                    .iter()
                    .filter(|m| find_motor(std::slice::from_ref(&m.parsed.value), name).is_ok())
                    .map(|m| {
                        format!(
                            "{} {} ({})",
                            m.parsed.value.manufacturer, m.parsed.value.designation, m.origin
                        )
                    })
                    .collect();
                return Err((
                    false,
                    LibraryError::Lookup(format!(
                        "\"{name}\" matches {} motors of the user library: {}; pick one by its file (--motor FILE, [motor] file = \"FILE\", or [motor] source = \"user:FILE\" as listed)",
                        candidates.len(),
                        candidates.join(", ")
                    )),
                ));
            }
            Err(_) => {
                let found = find_motor(&bundled_plain, name).map_err(|e| {
                    let missing = matches!(e, thrust_parser::LookupError::NotFound { .. });
                    (missing, LibraryError::Lookup(e.to_string()))
                })?;
                (found, &bundled)
            }
        };
        let mut motor = pool[found.index].clone();
        motor.delay = found.delay;
        Ok(motor)
    };
    let motor = match lookup(argument) {
        Ok(motor) => motor,
        // OpenRocket's names carry propellant suffixes the files may not ("G64W" for a file's
        // "G64"): the name without them, when nothing has it whole.
        Err((true, error)) => match designation_core(argument) {
            Some(core) => lookup(&core).map_err(|_| error)?,
            None => return Err(error),
        },
        Err((false, error)) => return Err(error),
    };
    Ok(FileMotors {
        motors: vec![motor],
        errors: Vec::new(),
    })
}

/// A motor name with the designation's trailing propellant letters and a "-Classic" dropped
/// (`AeroTech G64W-7` → `AeroTech G64-7`); `None` when there is nothing to drop.
///
/// ```
/// assert_eq!(thrust_library::designation_core("AeroTech G64W-7").as_deref(), Some("AeroTech G64-7"));
/// assert_eq!(thrust_library::designation_core("AeroTech I59WN").as_deref(), Some("AeroTech I59"));
/// assert_eq!(thrust_library::designation_core("C6-5"), None);
/// ```
pub fn designation_core(name: &str) -> Option<String> {
    let name = name.trim();
    let (maker, designation) = match name.rsplit_once(' ') {
        Some((maker, designation)) => (Some(maker), designation),
        None => (None, name),
    };
    let designation = designation.replace("-Classic", "").replace("-classic", "");
    let (body, delay) = match designation.split_once('-') {
        Some((body, delay)) => (body.to_string(), Some(delay.to_string())),
        None => (designation.clone(), None),
    };
    let digits_end = body
        .char_indices()
        .filter(|(_, c)| c.is_ascii_digit())
        .map(|(i, _)| i + 1)
        .next_back()?;
    let core = &body[..digits_end];
    let core = match delay {
        Some(delay) => format!("{core}-{delay}"),
        None => core.to_string(),
    };
    let shorter = match maker {
        Some(maker) => format!("{maker} {core}"),
        None => core,
    };
    (shorter != name).then_some(shorter)
}

/// Turns a motor argument (a path or a library name) into motors. The CLI resolves
/// through [`Library`]; a caller that must not read arbitrary paths (a server) supplies its
/// own.
pub trait MotorResolver: Sync {
    /// The motors `argument` names: every motor of a file, or the one library motor of a name.
    fn resolve(&self, argument: &str) -> Result<FileMotors, LibraryError>;

    /// The `.eng`/`.rse` file at the path `argument`, read as `format` (else by its content)
    /// with `options`.
    fn resolve_file_with(
        &self,
        argument: &str,
        format: Option<SourceFormat>,
        options: ReadOptions,
    ) -> Result<FileMotors, LibraryError>;

    /// The CSV curve at the path `argument`, read with its `metadata`.
    fn resolve_csv(
        &self,
        argument: &str,
        metadata: &thrust_parser::CurveMetadata,
    ) -> Result<FileMotors, LibraryError>;
}

/// The bundled motors and a user library folder.
#[derive(Debug, Clone, Copy, Default)]
pub struct Library<'a> {
    /// The user library folder, if any.
    pub user_dir: Option<&'a Path>,
}

impl MotorResolver for Library<'_> {
    fn resolve(&self, argument: &str) -> Result<FileMotors, LibraryError> {
        resolve(argument, self.user_dir)
    }

    fn resolve_file_with(
        &self,
        argument: &str,
        format: Option<SourceFormat>,
        options: ReadOptions,
    ) -> Result<FileMotors, LibraryError> {
        let path = Path::new(argument);
        if !path.is_file() {
            return Err(LibraryError::NoSuchFile(argument.to_string()));
        }
        read_file_with(path, format, options)
    }

    fn resolve_csv(
        &self,
        argument: &str,
        metadata: &thrust_parser::CurveMetadata,
    ) -> Result<FileMotors, LibraryError> {
        let path = Path::new(argument);
        if !path.is_file() {
            return Err(LibraryError::NoSuchFile(argument.to_string()));
        }
        read_csv_file(path, metadata)
    }
}
