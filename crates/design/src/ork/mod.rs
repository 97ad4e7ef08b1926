//! OpenRocket designs (`.ork`, DESIGN §9): the container and XML read with limits, the
//! component tree mapped onto the airframe's parts (positions made absolute, overrides
//! honoured), the motor configurations, and the stored simulations with OpenRocket's results.
//! A design becomes the text of the equivalent rocket file, which is what flies: `thrust
//! convert design.ork --to toml` writes exactly that text.

mod container;
mod convert;
mod xml;

pub use container::{MAX_COMPRESSION_RATIO, MAX_XML_BYTES, MAX_ZIP_ENTRIES};
pub use convert::OrkConversion;
pub use xml::{Element, MAX_DEPTH, MAX_ELEMENTS};

use serde::Serialize;

/// What is wrong with a design, at its XML line where known.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}{message}", line.map_or(String::new(), |l| format!("line {l}: ")))]
pub struct OrkError {
    /// The XML line.
    pub line: Option<u32>,
    /// What is wrong.
    pub message: String,
}

impl OrkError {
    pub(crate) fn new(line: Option<u32>, message: impl Into<String>) -> OrkError {
        OrkError {
            line,
            message: message.into(),
        }
    }
}

/// A motor configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrkConfiguration {
    /// Its id.
    pub id: String,
    /// Its name, if the file gives one.
    pub name: Option<String>,
    /// The file's default configuration.
    pub default: bool,
    /// `Manufacturer Designation-Delay` of each motor, by stage.
    pub motors: Vec<String>,
}

/// What OpenRocket stored of a simulation's flight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
pub struct StoredResults {
    /// Apogee, m.
    pub apogee_m: Option<f64>,
    /// Highest speed, m/s.
    pub max_speed_mps: Option<f64>,
    /// Time to apogee, s.
    pub apogee_time_s: Option<f64>,
    /// Optimum delay, s.
    pub optimal_delay_s: Option<f64>,
    /// Ground-hit speed, m/s.
    pub landing_speed_mps: Option<f64>,
    /// Highest Mach.
    pub max_mach: Option<f64>,
    /// Speed leaving the rod, m/s.
    pub rail_exit_speed_mps: Option<f64>,
}

/// A stored simulation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrkSimulation {
    /// 1-based, in file order.
    pub index: usize,
    /// Its name.
    pub name: String,
    /// The motor configuration it flies.
    pub configuration: Option<String>,
    /// OpenRocket's results, when stored.
    pub results: Option<StoredResults>,
}

/// A design read: its name, configurations and simulations, and its tree.
#[derive(Debug, Clone, PartialEq)]
pub struct OrkDesign {
    /// The rocket's name.
    pub name: Option<String>,
    /// The file format version.
    pub format_version: Option<String>,
    /// The program that wrote it.
    pub creator: Option<String>,
    /// Its motor configurations.
    pub configurations: Vec<OrkConfiguration>,
    /// Its stored simulations.
    pub simulations: Vec<OrkSimulation>,
    pub(crate) root: Element,
}

/// True for a path that names an OpenRocket design (`.ork`).
pub fn is_ork_path(path: &std::path::Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("ork"))
}

/// Reads the design in the file at `path` (errors name it).
pub fn read_ork_file(path: &std::path::Path) -> Result<OrkDesign, crate::ScenarioError> {
    let origin = path.display();
    let bytes = std::fs::read(path)
        .map_err(|e| crate::ScenarioError::Invalid(format!("{origin}: cannot read: {e}")))?;
    read_ork(&bytes).map_err(|e| crate::ScenarioError::Invalid(format!("{origin}: {e}")))
}

/// Reads a design from its bytes (zip, gzip or bare XML).
pub fn read_ork(bytes: &[u8]) -> Result<OrkDesign, OrkError> {
    let text = container::xml_text(bytes)?;
    let root = xml::parse(&text)?;
    if root.name != "openrocket" {
        return Err(OrkError::new(
            Some(root.line),
            format!(
                "the root element is <{}>, not <openrocket>: not an OpenRocket design",
                root.name
            ),
        ));
    }
    convert::describe(root)
}
