//! The native half of the Python package `thrust` (`thrust._thrust`): each function is one
//! call of the libraries the `thrust` binary calls, its result handed over as the binary's
//! JSON text (the package's Python half parses it into dicts) and NumPy arrays. Arguments
//! are turned into Rust values first; the work runs with the GIL released.

use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::path::{Path, PathBuf};
use thrust_design::{
    GuideRequest, KeySetting, KeyValue, MonteCarlo, Overrides, RocketSource, Scenario,
    ScenarioError, prepare_from,
};
use thrust_library::{Library, LoadedMotor};
use thrust_parser::Span;
use thrust_report::{FlightReport, Summary};

pyo3::create_exception!(
    thrust,
    ThrustError,
    PyValueError,
    "What thrust refuses, with the command line's message; `line` and `column` (from 1) give \
     the position in the input where there is one, else None."
);

/// A message and, where the input has one, its position.
struct Refusal {
    message: String,
    span: Option<Span>,
}

impl Refusal {
    fn into_py(self, py: Python<'_>) -> PyErr {
        let error = ThrustError::new_err(self.message);
        let value = error.value(py);
        let (line, column) = match self.span {
            Some(span) => (Some(span.line), Some(span.column)),
            None => (None, None),
        };
        // Setting an attribute of a fresh exception object cannot fail in practice; if it
        // did, the error raised would still be the ThrustError.
        let _ = value.setattr("line", line);
        let _ = value.setattr("column", column);
        error
    }
}

impl From<ScenarioError> for Refusal {
    fn from(error: ScenarioError) -> Refusal {
        let span = match &error {
            ScenarioError::RocketFile { error, .. } => Some(error.span),
            ScenarioError::Invalid(_) => None,
        };
        Refusal {
            message: error.to_string(),
            span,
        }
    }
}

impl From<String> for Refusal {
    fn from(message: String) -> Refusal {
        Refusal {
            message,
            span: None,
        }
    }
}

/// A rocket as a caller gives it: a file, or a rocket file's text.
enum Rocket {
    File(PathBuf),
    Text(String),
}

impl Rocket {
    /// A `str` with a newline is a rocket file's text, any other `str` or a path-like object
    /// a path.
    fn of(object: &Bound<'_, PyAny>) -> PyResult<Rocket> {
        if let Ok(text) = object.extract::<String>() {
            return Ok(if text.contains('\n') {
                Rocket::Text(text)
            } else {
                Rocket::File(PathBuf::from(text))
            });
        }
        object.extract::<PathBuf>().map(Rocket::File).map_err(|_| {
            PyTypeError::new_err("rocket is a path (str or pathlib.Path) or a rocket file's text")
        })
    }

    fn source<'a>(&'a self, base_dir: &'a Path) -> RocketSource<'a> {
        match self {
            Rocket::File(path) => RocketSource::File(path),
            Rocket::Text(text) => RocketSource::Text {
                text,
                origin: "<text>",
                base_dir,
                files: None,
            },
        }
    }

    fn origin(&self) -> String {
        match self {
            Rocket::File(path) => path.display().to_string(),
            Rocket::Text(_) => "<text>".into(),
        }
    }
}

/// The user library's folder as the command line finds it (`library`, else
/// `$THRUST_LIBRARY`, else the platform's data folder).
fn library_dir(library: Option<PathBuf>) -> Option<PathBuf> {
    thrust_library::user_library_dir(library.as_deref()).ok()
}

fn base_dir_or_current(base_dir: Option<PathBuf>) -> PathBuf {
    base_dir.unwrap_or_else(|| PathBuf::from("."))
}

/// `{"rocket.cd": 0.5}` as key settings.
fn key_settings(overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Vec<KeySetting>> {
    let Some(overrides) = overrides else {
        return Ok(Vec::new());
    };
    let mut settings = Vec::with_capacity(overrides.len());
    for (key, value) in overrides.iter() {
        let path: String = key
            .extract()
            .map_err(|_| PyTypeError::new_err("overrides map TOML paths (str) to values"))?;
        let value = key_value(&value)
            .map_err(|e| PyTypeError::new_err(format!("overrides[{path:?}]: {e}")))?;
        settings.push((path, value));
    }
    Ok(settings)
}

fn key_value(value: &Bound<'_, PyAny>) -> Result<KeyValue, String> {
    // bool before int: Python's True is an int too.
    if let Ok(b) = value.cast::<pyo3::types::PyBool>() {
        return Ok(KeyValue::Bool(b.is_true()));
    }
    if let Ok(i) = value.extract::<i64>() {
        return Ok(KeyValue::Integer(i));
    }
    if let Ok(x) = value.extract::<f64>() {
        return Ok(KeyValue::Float(x));
    }
    if let Ok(text) = value.extract::<String>() {
        return Ok(KeyValue::Text(text));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        return value
            .try_iter()
            .map_err(|e| e.to_string())?
            .map(|item| item.map_err(|e| e.to_string()).and_then(|i| key_value(&i)))
            .collect::<Result<_, _>>()
            .map(KeyValue::List);
    }
    Err(format!(
        "a rocket file holds booleans, numbers, text and lists, not {}",
        value
            .get_type()
            .name()
            .map_or_else(|_| "this".to_string(), |n| n.to_string())
    ))
}

/// The rocket of `source` made ready to fly, motors from `library`.
fn prepared(
    source: RocketSource<'_>,
    keys: &[KeySetting],
    motor: Option<&str>,
    library: Option<&Path>,
) -> Result<Scenario, ScenarioError> {
    let resolver = Library { user_dir: library };
    let options = Overrides {
        motor,
        ..Overrides::new(&resolver)
    };
    prepare_from(source, keys, &options)
}

fn column_arrays<'py>(
    py: Python<'py>,
    names: &[&str],
    values: Vec<Vec<f64>>,
) -> PyResult<Bound<'py, PyDict>> {
    let columns = PyDict::new(py);
    for (name, column) in names.iter().zip(values) {
        columns.set_item(name, PyArray1::from_vec(py, column))?;
    }
    Ok(columns)
}

/// Flies a rocket: `(report_json, samples)` with `samples` the CSV's columns as arrays.
#[pyfunction]
#[pyo3(signature = (rocket, motor=None, overrides=None, base_dir=None, library=None, samples_step_s=0.01))]
fn simulate<'py>(
    py: Python<'py>,
    rocket: &Bound<'py, PyAny>,
    motor: Option<String>,
    overrides: Option<&Bound<'py, PyDict>>,
    base_dir: Option<PathBuf>,
    library: Option<PathBuf>,
    samples_step_s: f64,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let rocket = Rocket::of(rocket)?;
    let keys = key_settings(overrides)?;
    let (base_dir, library) = (base_dir_or_current(base_dir), library_dir(library));
    if !(samples_step_s.is_finite() && samples_step_s > 0.0) {
        return Err(Refusal::from("samples_step_s must be above 0 s".to_string()).into_py(py));
    }
    let flown = py.detach(|| -> Result<_, Refusal> {
        let scenario = {
            let mut scenario = prepared(
                rocket.source(&base_dir),
                &keys,
                motor.as_deref(),
                library.as_deref(),
            )?;
            scenario.settings.record = true;
            scenario
        };
        let report = FlightReport::fly(&scenario, &rocket.origin())?;
        let json = report.json().map_err(|e| e.to_string())?;
        Ok((json, report.sample_columns(samples_step_s)))
    });
    let (json, columns) = flown.map_err(|e| e.into_py(py))?;
    Ok((json, column_arrays(py, &columns.names, columns.values)?))
}

/// A Monte Carlo run: `(report_json, per_sample)` with `per_sample` each sample's results.
#[pyfunction]
#[pyo3(signature = (rocket, samples, seed=1, base_dir=None, library=None, threads=None, full_integration=false))]
#[allow(clippy::too_many_arguments)]
fn monte_carlo<'py>(
    py: Python<'py>,
    rocket: &Bound<'py, PyAny>,
    samples: usize,
    seed: u64,
    base_dir: Option<PathBuf>,
    library: Option<PathBuf>,
    threads: Option<usize>,
    full_integration: bool,
) -> PyResult<(String, Bound<'py, PyDict>)> {
    let rocket = Rocket::of(rocket)?;
    let (base_dir, library) = (base_dir_or_current(base_dir), library_dir(library));
    let run = py.detach(|| -> Result<_, Refusal> {
        thrust_design::check_sample_count(samples)?;
        let scenario = prepared(rocket.source(&base_dir), &[], None, library.as_deref())?;
        let in_file = |e: ScenarioError| Refusal::from(format!("{}: {e}", rocket.origin()));
        let mc = MonteCarlo::flown(&scenario, full_integration).map_err(in_file)?;
        let pool = thrust_design::worker_pool(threads)?;
        let run = pool.install(|| mc.run(samples, seed, None, &|_| {}));
        let report = thrust_report::monte_carlo_report(&mc, &run, seed, None)
            .map_err(|e| format!("{}: {e}", rocket.origin()))?;
        let json = serde_json::to_string(&report.json).map_err(|e| e.to_string())?;
        let column = |f: fn(&thrust_design::Outcome) -> f64| -> Vec<f64> {
            run.outcomes
                .iter()
                .map(|o| o.as_ref().map_or(f64::NAN, f))
                .collect()
        };
        let per_sample = vec![
            column(|o| o.apogee_m),
            column(|o| o.max_speed_mps),
            column(|o| o.landing_east_m),
            column(|o| o.landing_north_m),
            column(|o| o.landing_speed_mps.unwrap_or(f64::NAN)),
        ];
        Ok((json, per_sample))
    });
    let (json, per_sample) = run.map_err(|e| e.into_py(py))?;
    let names = [
        "apogee_m",
        "max_speed_mps",
        "landing_east_m",
        "landing_north_m",
        "landing_speed_mps",
    ];
    Ok((json, column_arrays(py, &names, per_sample)?))
}

/// The motor guide: the JSON of `thrust guide --format json`.
#[pyfunction]
#[pyo3(signature = (rocket, library=None, stage=None, base_dir=None))]
fn guide(
    py: Python<'_>,
    rocket: &Bound<'_, PyAny>,
    library: Option<PathBuf>,
    stage: Option<String>,
    base_dir: Option<PathBuf>,
) -> PyResult<String> {
    let rocket = Rocket::of(rocket)?;
    let (base_dir, library) = (base_dir_or_current(base_dir), library_dir(library));
    py.detach(|| -> Result<_, Refusal> {
        let request = GuideRequest {
            library: library.as_deref(),
            classes: None,
            stage: stage.as_deref(),
            simulation: None,
        };
        let (guide, _skipped) =
            thrust_design::guide_rocket(rocket.source(&base_dir), &request, &|_| {})?;
        Ok(serde_json::to_string(&guide.entries).map_err(|e| e.to_string())?)
    })
    .map_err(|e| e.into_py(py))
}

/// The airframe's figures: the JSON of `thrust aero --format json`.
#[pyfunction]
#[pyo3(signature = (rocket, mach=thrust_design::DEFAULT_AERO_MACH, library=None, base_dir=None))]
fn aero(
    py: Python<'_>,
    rocket: &Bound<'_, PyAny>,
    mach: f64,
    library: Option<PathBuf>,
    base_dir: Option<PathBuf>,
) -> PyResult<String> {
    let rocket = Rocket::of(rocket)?;
    let (base_dir, library) = (base_dir_or_current(base_dir), library_dir(library));
    py.detach(|| -> Result<_, Refusal> {
        let scenario = prepared(rocket.source(&base_dir), &[], None, library.as_deref())?;
        let figures = thrust_design::aero_report(&scenario, mach, &rocket.origin())?;
        Ok(serde_json::to_string(&figures).map_err(|e| e.to_string())?)
    })
    .map_err(|e| e.into_py(py))
}

/// One motor as read, with where it came from.
#[pyclass(name = "NativeMotor", module = "thrust._thrust", frozen)]
struct NativeMotor {
    loaded: LoadedMotor,
}

#[pymethods]
impl NativeMotor {
    /// The JSON object of `thrust info --format json` for this motor.
    fn info_json(&self) -> PyResult<String> {
        serde_json::to_string(&Summary::new(&self.loaded).to_json())
            .map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The file's points as an (n, 2) array of time (s) and thrust (N).
    fn points<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let points = &self.loaded.parsed.value.points;
        let flat: Vec<f64> = points.iter().flat_map(|p| [p.time_s, p.thrust_n]).collect();
        PyArray1::from_vec(py, flat).reshape([points.len(), 2])
    }

    /// The model sampled every `step_s` (and at the burn end): the columns of `thrust curve`.
    #[pyo3(signature = (model="linear", step_s=0.001, degree=4, mass="impulse"))]
    fn curve<'py>(
        &self,
        py: Python<'py>,
        model: &str,
        step_s: f64,
        degree: usize,
        mass: &str,
    ) -> PyResult<Bound<'py, PyDict>> {
        let refuse = |message: String| Refusal::from(message).into_py(py);
        if !thrust_interp::DEGREES.contains(&degree) {
            return Err(refuse(format!("degree must be 1 to 8, not {degree}")));
        }
        let kind = thrust_interp::ModelKind::from_name(model, degree).map_err(refuse)?;
        let source = match mass {
            "impulse" => thrust_interp::MassSource::Impulse,
            "file" => thrust_interp::MassSource::FilePoints,
            other => {
                return Err(refuse(format!(
                    "mass is \"impulse\" or \"file\", not \"{other}\""
                )));
            }
        };
        let report = py
            .detach(|| thrust_report::CurveReport::new(&self.loaded, kind, source, step_s))
            .map_err(|e| refuse(e.to_string()))?;
        let samples = &report.samples;
        let column = |f: fn(&thrust_report::CurveSample) -> f64| samples.iter().map(f).collect();
        column_arrays(
            py,
            &["t_s", "thrust_n", "propellant_mass_kg", "motor_mass_kg"],
            vec![
                column(|s| s.t_s),
                column(|s| s.thrust_n),
                column(|s| s.propellant_mass_kg),
                column(|s| s.motor_mass_kg),
            ],
        )
    }
}

/// Every motor of the file at `path` (or of a library name): `(motors, problems)`, the
/// problems being the entries that did not read; an error when none read.
#[pyfunction]
#[pyo3(signature = (path, library=None))]
fn read_motors(
    py: Python<'_>,
    path: PathBuf,
    library: Option<PathBuf>,
) -> PyResult<(Vec<NativeMotor>, Vec<String>)> {
    let library = library_dir(library);
    let argument = path.to_string_lossy().into_owned();
    let file = py
        .detach(|| thrust_library::resolve(&argument, library.as_deref()))
        .map_err(|e| {
            let span = match &e {
                thrust_library::LibraryError::Parse(positioned) => positioned.error.span(),
                _ => None,
            };
            Refusal {
                message: e.to_string(),
                span,
            }
            .into_py(py)
        })?;
    if file.motors.is_empty()
        && let Some(first) = file.errors.first()
    {
        return Err(Refusal {
            message: first.to_string(),
            span: first.error.span(),
        }
        .into_py(py));
    }
    let problems = file.errors.iter().map(ToString::to_string).collect();
    let motors = file
        .motors
        .into_iter()
        .map(|loaded| NativeMotor { loaded })
        .collect();
    Ok((motors, problems))
}

/// The JSON of `thrust compare --format json` for `motors`.
#[pyfunction]
fn compare(motors: Vec<PyRef<'_, NativeMotor>>) -> PyResult<String> {
    if motors.is_empty() {
        return Err(ThrustError::new_err("no motor to compare"));
    }
    let summaries: Vec<Summary<'_>> = motors.iter().map(|m| Summary::new(&m.loaded)).collect();
    serde_json::to_string(&thrust_report::comparison_json(&summaries))
        .map_err(|e| PyValueError::new_err(e.to_string()))
}

#[pymodule]
fn _thrust(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add("ThrustError", module.py().get_type::<ThrustError>())?;
    module.add_class::<NativeMotor>()?;
    module.add_function(wrap_pyfunction!(read_motors, module)?)?;
    module.add_function(wrap_pyfunction!(compare, module)?)?;
    module.add_function(wrap_pyfunction!(simulate, module)?)?;
    module.add_function(wrap_pyfunction!(monte_carlo, module)?)?;
    module.add_function(wrap_pyfunction!(guide, module)?)?;
    module.add_function(wrap_pyfunction!(aero, module)?)?;
    Ok(())
}
