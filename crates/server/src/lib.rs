//! `thrust serve`: the libraries over HTTP (axum on tokio) and the page that flies a rocket in
//! the browser. Every answer is what the command line prints for the same input (the JSON of
//! `thrust sim`, `thrust aero`, `thrust info`); the page's script only draws.
//!
//! A posted rocket reads nothing from the disk: its motors come from the library (bundled
//! and the user's folder) or from the embedded examples, its data files from the embedded
//! examples only. Bodies over 1 MiB are refused (413), each request has a time limit (503)
//! and at most `max_concurrent` flights run at once.

#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use axum::Router;
use axum::body::Bytes;
use axum::extract::{DefaultBodyLimit, Multipart, Path as UrlPath, Query, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{Html, IntoResponse, Response};
use axum::routing::{get, post};
use include_dir::{Dir, include_dir};
use serde::Deserialize;
use serde_json::{Value, json};
use std::net::{IpAddr, SocketAddr};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::Duration;
use thrust_design::{
    DataFiles, KeySetting, KeyValue, Overrides, RocketSource, Scenario, ScenarioError, prepare_from,
};
use thrust_library::{FileMotors, LibraryError, LoadedMotor, MotorResolver};
use thrust_report::{FlightReport, Summary};
use tokio::sync::Semaphore;

/// The examples, with their data files, as the page and posted rockets see them.
static EXAMPLES: Dir<'static> = include_dir!("$CARGO_MANIFEST_DIR/../../examples");

/// The page: its markup, script and styles in one file, embedded.
const PAGE: &str = include_str!("page.html");

/// The largest request body read, bytes (1 MiB).
pub const MAX_BODY_BYTES: usize = 1 << 20;

/// The most motors `GET /api/motors` lists for one query.
pub const MAX_LISTED_MOTORS: usize = 1000;

/// The example the page flies first.
pub const DEFAULT_EXAMPLE: &str = "alpha_c6";

/// How the server runs.
#[derive(Debug, Clone)]
pub struct Config {
    /// The address to listen on (127.0.0.1 unless told otherwise).
    pub bind: IpAddr,
    /// The port (0: any free one).
    pub port: u16,
    /// The user library's folder.
    pub library: Option<PathBuf>,
    /// The longest a request may take, s.
    pub request_timeout_s: f64,
    /// The most flights computed at once (`None`: the core count).
    pub max_concurrent: Option<usize>,
}

/// Why the server cannot run.
#[derive(Debug, thiserror::Error)]
pub enum ServerError {
    /// The address cannot be listened on, or the runtime cannot start.
    #[error("cannot serve: {0}")]
    Io(#[from] std::io::Error),
    /// A setting out of range.
    #[error("{0}")]
    Config(String),
}

/// Serves `config` until the process ends; `ready` is told the address once it listens.
pub fn run(config: Config, ready: impl FnOnce(SocketAddr)) -> Result<(), ServerError> {
    if !(config.request_timeout_s.is_finite() && config.request_timeout_s > 0.0) {
        return Err(ServerError::Config(
            "--request-timeout-s must be above 0 s".into(),
        ));
    }
    let state = Arc::new(AppState::new(&config));
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    runtime.block_on(async move {
        let listener = tokio::net::TcpListener::bind((config.bind, config.port)).await?;
        ready(listener.local_addr()?);
        axum::serve(listener, router(state)).await?;
        Ok(())
    })
}

/// What every request shares.
pub struct AppState {
    library_dir: Option<PathBuf>,
    motors: Vec<LoadedMotor>,
    running: Arc<Semaphore>,
    timeout: Duration,
}

impl AppState {
    /// The library read once, the limits of `config`.
    pub fn new(config: &Config) -> AppState {
        let library_dir = thrust_library::user_library_dir(config.library.as_deref()).ok();
        AppState {
            motors: thrust_library::library_motors(library_dir.as_deref()),
            library_dir,
            running: Arc::new(Semaphore::new(
                (config.max_concurrent)
                    .unwrap_or_else(|| std::thread::available_parallelism().map_or(2, usize::from))
                    .max(1),
            )),
            timeout: Duration::from_secs_f64(config.request_timeout_s),
        }
    }
}

/// The routes of DESIGN §11.
pub fn router(state: Arc<AppState>) -> Router {
    Router::new()
        .route("/", get(|| async { Html(PAGE) }))
        .route("/api/sim", post(sim))
        .route("/api/aero", post(aero))
        .route("/api/compare", post(compare))
        .route("/api/motors", get(motors))
        .route("/api/motors/{id}", get(motor))
        .route("/api/examples", get(examples))
        .route("/api/examples/{*name}", get(example))
        .route("/api/rocket/fields", post(rocket_fields))
        .route("/api/rocket/text", post(rocket_text))
        .layer(DefaultBodyLimit::max(MAX_BODY_BYTES))
        .with_state(state)
}

/// An answer other than success: its status and `{error, line, column}`.
#[derive(Debug)]
pub struct ApiError {
    status: StatusCode,
    message: String,
    line: Option<u32>,
    column: Option<u32>,
}

impl ApiError {
    fn bad(message: impl Into<String>) -> ApiError {
        ApiError {
            status: StatusCode::BAD_REQUEST,
            message: message.into(),
            line: None,
            column: None,
        }
    }

    fn not_found(message: impl Into<String>) -> ApiError {
        ApiError {
            status: StatusCode::NOT_FOUND,
            ..ApiError::bad(message)
        }
    }
}

impl From<ScenarioError> for ApiError {
    fn from(error: ScenarioError) -> ApiError {
        match error {
            ScenarioError::RocketFile { error, .. } => ApiError {
                status: StatusCode::BAD_REQUEST,
                message: error.message,
                line: Some(error.span.line),
                column: Some(error.span.column),
            },
            ScenarioError::Invalid(message) if message.contains("longer than its time limit") => {
                ApiError {
                    status: StatusCode::SERVICE_UNAVAILABLE,
                    ..ApiError::bad(message)
                }
            }
            ScenarioError::Invalid(message) => ApiError::bad(message),
        }
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        let body = json!({"error": self.message, "line": self.line, "column": self.column});
        (self.status, axum::Json(body)).into_response()
    }
}

/// Runs `work` on a blocking thread once one of the flight slots is free, within the time
/// limit (503 past it; the flight itself stops at its deadline, `Settings::deadline`).
async fn compute<T: Send + 'static>(
    state: &AppState,
    work: impl FnOnce() -> Result<T, ApiError> + Send + 'static,
) -> Result<T, ApiError> {
    let limit = state.timeout;
    let running = Arc::clone(&state.running);
    let attempt = async move {
        let permit = running
            .acquire_owned()
            .await
            .map_err(|_| ApiError::bad("the server is stopping"))?;
        let task = tokio::task::spawn_blocking(move || {
            let result = work();
            drop(permit);
            result
        });
        task.await.map_err(|e| ApiError {
            status: StatusCode::INTERNAL_SERVER_ERROR,
            ..ApiError::bad(format!("the computation failed: {e}"))
        })?
    };
    match tokio::time::timeout(limit, attempt).await {
        Ok(result) => result,
        Err(_) => Err(ApiError {
            status: StatusCode::SERVICE_UNAVAILABLE,
            ..ApiError::bad(format!(
                "the request took longer than its limit of {} s",
                limit.as_secs_f64()
            ))
        }),
    }
}

/// A posted rocket: its text, another motor, and the example it came from (whose folder
/// its files are named from).
#[derive(Debug, Clone, Deserialize)]
struct RocketRequest {
    rocket: String,
    #[serde(default)]
    motor: Option<String>,
    #[serde(default)]
    example: Option<String>,
}

/// The rocket of a request body: JSON `{rocket, motor, example}`, or the rocket file's
/// text itself (`text/plain`, `application/toml`).
fn rocket_request(headers: &HeaderMap, body: &Bytes) -> Result<RocketRequest, ApiError> {
    let json = headers
        .get(header::CONTENT_TYPE)
        .and_then(|v| v.to_str().ok())
        .is_some_and(|v| v.starts_with("application/json"));
    if json {
        return serde_json::from_slice(body)
            .map_err(|e| ApiError::bad(format!("the body is no {{rocket, motor}} JSON: {e}")));
    }
    let rocket = std::str::from_utf8(body)
        .map_err(|_| ApiError::bad("the rocket file is not UTF-8 text"))?
        .to_string();
    Ok(RocketRequest {
        rocket,
        motor: None,
        example: None,
    })
}

/// The folder (inside the embedded examples) a request's rocket names its files from.
fn example_folder(example: Option<&str>) -> Result<String, ApiError> {
    let Some(name) = example else {
        return Ok(String::new());
    };
    let file = format!("{name}.toml");
    if EXAMPLES.get_file(&file).is_none() {
        return Err(ApiError::bad(format!("no example named {name:?}")));
    }
    Ok(Path::new(&file)
        .parent()
        .map(|p| p.to_string_lossy().into_owned())
        .unwrap_or_default())
}

/// Data files from the embedded examples only.
struct EmbeddedFiles {
    folder: String,
}

impl DataFiles for EmbeddedFiles {
    fn read(&self, name: &str) -> Result<String, String> {
        let path = join(&self.folder, name);
        EXAMPLES
            .get_file(&path)
            .and_then(|file| file.contents_utf8())
            .map(str::to_string)
            .ok_or_else(|| {
                format!(
                    "{name}: a posted rocket may read only the embedded example files (and library motors)"
                )
            })
    }
}

fn join(folder: &str, name: &str) -> String {
    let name = name.trim_start_matches("./");
    if folder.is_empty() {
        name.to_string()
    } else {
        format!("{folder}/{name}")
    }
}

/// Motors from the library (scanned once, at start) and the embedded examples; never a
/// path on the disk.
struct ServerMotors<'a> {
    user_dir: Option<&'a Path>,
    library: &'a [LoadedMotor],
}

/// The embedded example file `argument` names (`examples/...`), or a refusal saying what a
/// posted rocket `may` do instead.
fn embedded(
    argument: &str,
    may: &str,
) -> Result<&'static include_dir::File<'static>, LibraryError> {
    argument
        .strip_prefix("examples/")
        .and_then(|inside| EXAMPLES.get_file(inside))
        .ok_or_else(|| {
            LibraryError::Lookup(format!(
                "{}: a posted rocket {may}",
                argument.trim_start_matches("examples/")
            ))
        })
}

impl MotorResolver for ServerMotors<'_> {
    fn resolve(&self, argument: &str) -> Result<FileMotors, LibraryError> {
        if let Some(inside) = argument.strip_prefix("examples/")
            && let Some(file) = EXAMPLES.get_file(inside)
        {
            return Ok(thrust_library::read_file_bytes(argument, file.contents())?);
        }
        // A library file as `thrust motors` names it (the user's stays inside its folder).
        if argument.starts_with("bundled:") || argument.starts_with("user:") {
            return thrust_library::resolve(argument, self.user_dir);
        }
        let file_like = argument.contains(['/', '\\'])
            || [".eng", ".rse", ".csv", ".xml"]
                .iter()
                .any(|ext| argument.to_ascii_lowercase().ends_with(ext));
        if file_like {
            return Err(LibraryError::Lookup(format!(
                "{}: a posted rocket may name only library motors and embedded example files",
                argument.trim_start_matches("examples/")
            )));
        }
        // A name, looked up in the library read at start: no file is read for it.
        thrust_library::resolve_name(argument, self.library)
    }

    fn resolve_file_with(
        &self,
        argument: &str,
        format: Option<thrust_parser::SourceFormat>,
        options: thrust_parser::ReadOptions,
    ) -> Result<FileMotors, LibraryError> {
        let file = embedded(
            argument,
            "may name only library motors and embedded example files",
        )?;
        Ok(thrust_library::read_file_bytes_with(
            argument,
            file.contents(),
            format,
            options,
        )?)
    }

    fn resolve_csv(
        &self,
        argument: &str,
        metadata: &thrust_parser::CurveMetadata,
    ) -> Result<FileMotors, LibraryError> {
        let file = embedded(
            argument,
            "may read a CSV curve only from the embedded examples; import it into the library",
        )?;
        Ok(thrust_library::read_csv_bytes(
            argument,
            file.contents(),
            metadata,
        ))
    }
}

/// The rocket of `request` made ready to fly, `record` set for the samples.
fn prepared(
    state: &AppState,
    request: &RocketRequest,
    keys: &[KeySetting],
    record: bool,
) -> Result<Scenario, ApiError> {
    let folder = example_folder(request.example.as_deref())?;
    let files = EmbeddedFiles {
        folder: folder.clone(),
    };
    let base_dir = PathBuf::from(join("examples", &folder));
    let resolver = ServerMotors {
        user_dir: state.library_dir.as_deref(),
        library: &state.motors,
    };
    let options = Overrides {
        motor: request.motor.as_deref(),
        ..Overrides::new(&resolver)
    };
    let source = RocketSource::Text {
        text: &request.rocket,
        origin: "<text>",
        base_dir: &base_dir,
        files: Some(&files),
    };
    let mut scenario = prepare_from(source, keys, &options)?;
    scenario.settings.record |= record;
    // A flight past the request's time limit stops itself rather than run on unseen.
    scenario.settings.deadline = Some(std::time::Instant::now() + state.timeout);
    Ok(scenario)
}

fn report_json(report: &FlightReport) -> Result<Value, ApiError> {
    let text = report.json().map_err(|e| ApiError::bad(e.to_string()))?;
    serde_json::from_str(&text).map_err(|e| ApiError::bad(e.to_string()))
}

/// The samples of a flight as columns for the page's plots and animation: every 10 ms
/// (as the CSV), coarser for a long flight (about 5,000 rows at most).
fn samples_json(report: &FlightReport) -> Value {
    let duration_s = report.flight.samples.last().map_or(0.0, |s| s.t_s);
    let columns = report.sample_columns((duration_s / 5000.0).max(0.01));
    let map: serde_json::Map<String, Value> = columns
        .names
        .iter()
        .zip(&columns.values)
        .map(|(name, values)| (name.to_string(), json!(values)))
        .collect();
    Value::Object(map)
}

#[derive(Debug, Deserialize)]
struct SimQuery {
    #[serde(default)]
    samples: bool,
    /// With the samples, the flight's panels as `thrust sim --plot` draws them (SVG).
    #[serde(default)]
    plot: bool,
}

async fn sim(
    State(state): State<Arc<AppState>>,
    Query(query): Query<SimQuery>,
    headers: HeaderMap,
    body: Bytes,
) -> Result<axum::Json<Value>, ApiError> {
    let request = rocket_request(&headers, &body)?;
    let shared = Arc::clone(&state);
    let answer = compute(&state, move || {
        let scenario = prepared(&shared, &request, &[], query.samples)?;
        let report = FlightReport::fly(&scenario, "<text>")?;
        let json = report_json(&report)?;
        Ok(match (query.samples, query.plot) {
            (false, _) => json,
            (true, false) => json!({"report": json, "samples": samples_json(&report)}),
            (true, true) => json!({
                "report": json,
                "samples": samples_json(&report),
                "plot": report.plot().map_err(|e| ApiError::bad(e.to_string()))?,
            }),
        })
    })
    .await?;
    Ok(axum::Json(answer))
}

async fn aero(
    State(state): State<Arc<AppState>>,
    headers: HeaderMap,
    body: Bytes,
) -> Result<axum::Json<Value>, ApiError> {
    let request = rocket_request(&headers, &body)?;
    let shared = Arc::clone(&state);
    let answer = compute(&state, move || {
        let scenario = prepared(&shared, &request, &[], false)?;
        let figures =
            thrust_design::aero_report(&scenario, thrust_design::DEFAULT_AERO_MACH, "<text>")?;
        serde_json::to_value(&figures).map_err(|e| ApiError::bad(e.to_string()))
    })
    .await?;
    Ok(axum::Json(answer))
}

/// `POST /api/compare` (multipart: `rocket`, `log`, optionally `motor` and `example`): the
/// flight held against the log, as `thrust sim --compare LOG --format json`; with
/// `?samples=true` `{report, samples, log, plot}` (the log aligned, the overlay's SVG).
async fn compare(
    State(state): State<Arc<AppState>>,
    Query(query): Query<SimQuery>,
    mut form: Multipart,
) -> Result<axum::Json<Value>, ApiError> {
    let (mut rocket, mut log, mut motor, mut example) = (None, None, None, None);
    while let Some(field) = form
        .next_field()
        .await
        .map_err(|e| ApiError::bad(format!("a bad multipart body: {e}")))?
    {
        let name = field.name().unwrap_or_default().to_string();
        let text = field
            .text()
            .await
            .map_err(|e| ApiError::bad(format!("{name}: {e}")))?;
        match name.as_str() {
            "rocket" => rocket = Some(text),
            "log" => log = Some(text),
            "motor" if !text.is_empty() => motor = Some(text),
            "example" if !text.is_empty() => example = Some(text),
            _ => {}
        }
    }
    let (Some(rocket), Some(log)) = (rocket, log) else {
        return Err(ApiError::bad(
            "post the rocket file as the field `rocket` and the flight log as `log`",
        ));
    };
    let request = RocketRequest {
        rocket,
        motor,
        example,
    };
    let shared = Arc::clone(&state);
    let answer = compute(&state, move || {
        let scenario = prepared(&shared, &request, &[], true)?;
        let mut report = FlightReport::fly(&scenario, "<text>")?;
        let options = thrust_sim::LogOptions {
            site_altitude_m: Some(scenario.spec.site_altitude_m),
            ..Default::default()
        };
        let read = thrust_sim::read_flight_log(&log, &options)
            .map_err(|e| ApiError::bad(format!("the log: {e}")))?;
        report
            .compare_with(&read, "log", None)
            .map_err(|e| ApiError::bad(format!("the log: {e}")))?;
        let logged: Vec<[f64; 2]> = report
            .comparison
            .as_ref()
            .map(|c| c.logged.iter().map(|&(t, h)| [t, h]).collect())
            .unwrap_or_default();
        if !query.samples {
            return report_json(&report);
        }
        let plot = match report.comparison_plot() {
            Some(svg) => Some(svg.map_err(|e| ApiError::bad(e.to_string()))?),
            None => None,
        };
        Ok(json!({
            "report": report_json(&report)?,
            "samples": samples_json(&report),
            "log": logged,
            "plot": plot,
        }))
    })
    .await?;
    Ok(axum::Json(answer))
}

#[derive(Debug, Deserialize)]
struct MotorQuery {
    #[serde(default)]
    q: String,
    /// An impulse class or range (`C`, `C..G`).
    #[serde(default)]
    class: Option<String>,
    /// A diameter, mm (within 0.5 mm).
    #[serde(default)]
    diameter_mm: Option<f64>,
}

/// A motor's `thrust info` object with its `id` (its place in the library).
fn motor_object(id: usize, summary: &Summary<'_>, with_points: bool) -> Value {
    let mut object = summary.to_json();
    if let Value::Object(map) = &mut object {
        if !with_points {
            map.remove("points");
        }
        map.insert("id".into(), json!(id));
    }
    object
}

/// `GET /api/motors?q=TEXT&class=C..G&diameter_mm=18`: the library motors the name lookup
/// finds for TEXT, or whose designation, common name or manufacturer holds it (any case; all
/// with no text), in the class range and of the diameter given (as `thrust motors`).
async fn motors(
    State(state): State<Arc<AppState>>,
    Query(query): Query<MotorQuery>,
) -> Result<axum::Json<Value>, ApiError> {
    let classes = (query.class.as_deref().filter(|c| !c.trim().is_empty()))
        .map(thrust_interp::ImpulseClass::range)
        .transpose()
        .map_err(ApiError::bad)?;
    let filter = thrust_report::MotorFilter {
        classes,
        diameter_mm: query.diameter_mm,
        manufacturer: None,
    };
    let shared = Arc::clone(&state);
    let answer = compute(&state, move || {
        let q = query.q.trim();
        let wanted = q.to_lowercase();
        let resolver = ServerMotors {
            user_dir: shared.library_dir.as_deref(),
            library: &shared.motors,
        };
        let named: Vec<(String, String)> = match q.is_empty() {
            true => Vec::new(),
            false => resolver.resolve(q).map_or_else(
                |_| Vec::new(),
                |file| {
                    file.motors
                        .iter()
                        .map(|m| (m.origin.clone(), m.parsed.value.designation.clone()))
                        .collect()
                },
            ),
        };
        let listed: Vec<Value> = shared
            .motors
            .iter()
            .enumerate()
            .filter(|(_, m)| {
                let motor = &m.parsed.value;
                wanted.is_empty()
                    || named
                        .iter()
                        .any(|(o, d)| *o == m.origin && *d == motor.designation)
                    || [&motor.designation, &motor.common_name, &motor.manufacturer]
                        .iter()
                        .any(|field| field.to_lowercase().contains(&wanted))
            })
            .filter(|(_, m)| filter.fits(&m.parsed.value))
            .map(|(id, m)| (id, Summary::new(m)))
            .filter(|(_, summary)| filter.keeps(summary))
            .take(MAX_LISTED_MOTORS)
            .map(|(id, summary)| motor_object(id, &summary, false))
            .collect();
        Ok(Value::Array(listed))
    })
    .await?;
    Ok(axum::Json(answer))
}

async fn motor(
    State(state): State<Arc<AppState>>,
    UrlPath(id): UrlPath<String>,
) -> Result<axum::Json<Value>, ApiError> {
    let index: usize = id
        .parse()
        .map_err(|_| ApiError::not_found(format!("no motor {id:?}: ids are numbers")))?;
    let motor = state
        .motors
        .get(index)
        .ok_or_else(|| ApiError::not_found(format!("no motor {index}")))?;
    Ok(axum::Json(motor_object(index, &Summary::new(motor), true)))
}

/// Every embedded rocket file, by its name (its path in `examples/` without `.toml`).
fn example_names() -> Vec<String> {
    fn walk(dir: &Dir<'_>, names: &mut Vec<String>) {
        for file in dir.files() {
            let path = file.path().to_string_lossy();
            if let Some(name) = path.strip_suffix(".toml") {
                names.push(name.to_string());
            }
        }
        for inner in dir.dirs() {
            walk(inner, names);
        }
    }
    let mut names = Vec::new();
    walk(&EXAMPLES, &mut names);
    names.sort();
    names
}

async fn examples() -> axum::Json<Value> {
    let listed: Vec<Value> = example_names()
        .into_iter()
        .map(|name| {
            let title = EXAMPLES
                .get_file(format!("{name}.toml"))
                .and_then(|f| f.contents_utf8())
                .and_then(|text| thrust_design::form_fields(text).ok())
                .and_then(|fields| {
                    fields.into_iter().find_map(|(key, value)| match value {
                        KeyValue::Text(title) if key == "name" => Some(title),
                        _ => None,
                    })
                });
            json!({"name": name, "title": title, "default": name == DEFAULT_EXAMPLE})
        })
        .collect();
    axum::Json(Value::Array(listed))
}

async fn example(UrlPath(name): UrlPath<String>) -> Result<axum::Json<Value>, ApiError> {
    let text = EXAMPLES
        .get_file(format!("{name}.toml"))
        .and_then(|f| f.contents_utf8())
        .ok_or_else(|| ApiError::not_found(format!("no example named {name:?}")))?;
    Ok(axum::Json(json!({"name": name, "rocket": text})))
}

fn key_value_json(value: &KeyValue) -> Value {
    match value {
        KeyValue::Bool(b) => json!(b),
        KeyValue::Integer(i) => json!(i),
        KeyValue::Float(x) => json!(x),
        KeyValue::Text(text) => json!(text),
        KeyValue::List(items) => Value::Array(items.iter().map(key_value_json).collect()),
    }
}

fn json_key_value(value: &Value) -> Result<KeyValue, String> {
    Ok(match value {
        Value::Bool(b) => KeyValue::Bool(*b),
        Value::Number(n) => match n.as_i64() {
            Some(i) => KeyValue::Integer(i),
            None => KeyValue::Float(n.as_f64().ok_or("a number out of range")?),
        },
        Value::String(text) => KeyValue::Text(text.clone()),
        Value::Array(items) => {
            KeyValue::List(items.iter().map(json_key_value).collect::<Result<_, _>>()?)
        }
        _ => return Err("a field holds a boolean, a number, text or a list".into()),
    })
}

/// `POST /api/rocket/fields`: the form's fields of a rocket file (its text as the body).
async fn rocket_fields(body: Bytes) -> Result<axum::Json<Value>, ApiError> {
    let text = std::str::from_utf8(&body).map_err(|_| ApiError::bad("not UTF-8 text"))?;
    let fields = thrust_design::form_fields(text)?;
    let map: serde_json::Map<String, Value> = fields
        .iter()
        .map(|(key, value)| (key.clone(), key_value_json(value)))
        .collect();
    Ok(axum::Json(
        json!({"fields": map, "keys": thrust_design::FORM_KEYS}),
    ))
}

#[derive(Debug, Deserialize)]
struct TextRequest {
    rocket: String,
    fields: serde_json::Map<String, Value>,
}

/// `POST /api/rocket/text` (`{rocket, fields}`): the rocket file with the fields set, every
/// other line as it was.
async fn rocket_text(axum::Json(request): axum::Json<TextRequest>) -> Result<String, ApiError> {
    let mut keys = Vec::with_capacity(request.fields.len());
    for (key, value) in &request.fields {
        let value = json_key_value(value).map_err(|e| ApiError::bad(format!("{key}: {e}")))?;
        keys.push((key.clone(), value));
    }
    Ok(thrust_design::set_keys(&request.rocket, &keys)?)
}
