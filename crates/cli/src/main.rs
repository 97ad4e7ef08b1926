//! `thrust`: motor files, thrust curves and flight prediction from the shell.
//!
//! Exit codes: 0 success, 1 bad input (a file that does not read, a name that does not
//! resolve, a refused overwrite), 2 usage errors (from clap).
#![recursion_limit = "256"]

mod commands;
mod compare;
mod curve;
mod guide;
mod mc;
mod output;
mod sim;

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use thrust_report::Units;

#[derive(Parser)]
#[command(
    name = "thrust",
    version,
    about = "Rocket-motor thrust curves and flight: read, check, convert and compare motors; fly rockets, rank motors, scatter landings"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Summary of each motor (every motor of a multi-motor file).
    Info(InfoArgs),
    /// Every problem of motor and rocket files, with its position; exit 1 if any error.
    Lint(LintArgs),
    /// Convert a motor file to another format.
    Convert(ConvertArgs),
    /// Check motor files and add them to the user library.
    Import(ImportArgs),
    /// Sample a thrust model (linear, spline, quartic) with its mass; report the fit.
    Curve(CurveArgs),
    /// Compare motors: a table (text, Markdown, CSV, JSON, HTML) and overlaid curves.
    Compare(CompareArgs),
    /// List and search the motor library (bundled and user).
    Motors(MotorsArgs),
    /// Fly a rocket file: apogee, speeds, events, delays, drift, and what is unsafe.
    Sim(SimArgs),
    /// Parachute diameter for a descent speed (or the speed under a diameter).
    Chute(ChuteArgs),
    /// A rocket described by parts: mass, CG, CP, stability margin and drag against Mach.
    Aero(AeroArgs),
    /// An OpenRocket design: its configurations and stored simulations with their results.
    Ork(OrkArgs),
    /// Fly a rocket on every library motor that fits its mount; rank by apogee.
    Guide(GuideArgs),
    /// Monte Carlo dispersion over the spreads of the rocket file's dispersion table.
    Mc(McArgs),
    /// The shards of a Monte Carlo run (mc --shard I/N) merged into the whole run's report.
    McMerge(McMergeArgs),
    /// Serve the HTTP API and the page that flies a rocket in the browser.
    Serve(ServeArgs),
}

#[derive(Args)]
struct ServeArgs {
    /// The port (0: any free one; the URL is printed).
    #[arg(long, default_value_t = 8080)]
    port: u16,
    /// The address to listen on.
    #[arg(long, default_value = "127.0.0.1")]
    bind: std::net::IpAddr,
    /// User library folder, besides the bundled motors.
    #[arg(long)]
    library: Option<PathBuf>,
    /// The longest a request may take, s (503 beyond).
    #[arg(long, default_value_t = 10.0)]
    request_timeout_s: f64,
    /// The most flights computed at once (default: the core count).
    #[arg(long)]
    max_concurrent: Option<usize>,
}

#[derive(Args)]
struct GuideArgs {
    /// The rocket file (TOML); its motor table gives the mount (mount_diameter_mm, else the
    /// motor's diameter; mount_length_mm if given).
    rocket: PathBuf,
    /// User library folder (read with its sub-folders), besides the bundled motors.
    #[arg(long)]
    library: Option<PathBuf>,
    /// Impulse class (computed): a letter (C) or a range (C..G).
    #[arg(long)]
    class: Option<String>,
    /// Only the motors with this verdict (good, marginal, unsuitable); repeat for several.
    #[arg(long, value_parser = ["good", "marginal", "unsuitable"])]
    verdict: Vec<String>,
    /// In a staged rocket, the stage whose motor is replaced: booster (the first motor stage),
    /// sustainer (the last) or a stage's name.
    #[arg(long, default_value = "booster")]
    stage: String,
    #[arg(long, value_enum, default_value = "text")]
    format: guide::GuideFormat,
    /// Write the ranking to this file instead of standard output.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Replace an existing different output file.
    #[arg(long)]
    force: bool,
    /// An OpenRocket design's stored simulation to fly (its 1-based index or name; see thrust ork).
    #[arg(long)]
    simulation: Option<String>,
}

#[derive(Args)]
struct McArgs {
    /// The rocket file (TOML) with a dispersion table.
    rocket: PathBuf,
    /// Number of samples (the most, with --until-ci).
    #[arg(long, default_value_t = 1000)]
    samples: usize,
    /// Seed: the same seed gives the same samples, whatever the thread count.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Stop once the 95 % confidence half-width of the mean apogee is below this, m.
    #[arg(long = "until-ci")]
    until_ci: Option<f64>,
    /// Worker threads (default: one per core).
    #[arg(long)]
    threads: Option<usize>,
    /// User library folder for motor names.
    #[arg(long)]
    library: Option<PathBuf>,
    /// An OpenRocket design's stored simulation to fly (its 1-based index or name; see thrust ork).
    #[arg(long)]
    simulation: Option<String>,
    /// Fly every sample as `thrust sim` does (the file's integrator and tolerances, the
    /// descent stepped to the ground) instead of at Monte Carlo's settings: a reference run.
    #[arg(long)]
    full_integration: bool,
    /// Fly only slice I of N of the run (1-based, as 2/8) and write every sample's values as
    /// JSON to standard output, for thrust mc-merge.
    #[arg(long, value_parser = mc::parse_shard)]
    shard: Option<(usize, usize)>,
    #[command(flatten)]
    output: McOutputArgs,
}

#[derive(Args)]
struct McMergeArgs {
    /// The shard files (JSON from mc --shard), in any order.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// User library folder for motor names.
    #[arg(long)]
    library: Option<PathBuf>,
    #[command(flatten)]
    output: McOutputArgs,
}

/// Where a Monte Carlo run's report goes (mc and mc-merge).
#[derive(Args)]
struct McOutputArgs {
    #[arg(long, value_enum, default_value = "text")]
    format: TextOrJson,
    /// Histograms and the landing map to this SVG file.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// The landing zone as GeoJSON to this file (needs the pad's latitude_deg and longitude_deg under launch).
    #[arg(long)]
    geojson: Option<PathBuf>,
    /// The landing zone as KML for Google Earth to this file (needs the pad's position).
    #[arg(long)]
    kml: Option<PathBuf>,
    /// Report the probability of landing farther than this from the pad, m.
    #[arg(long = "radius-m")]
    radius_m: Option<f64>,
    /// Replace existing different output files.
    #[arg(long)]
    force: bool,
}

impl McOutputArgs {
    fn outputs(&self) -> mc::McOutputs<'_> {
        mc::McOutputs {
            format: self.format,
            plot: self.plot.as_deref(),
            geojson: self.geojson.as_deref(),
            kml: self.kml.as_deref(),
            radius_m: self.radius_m,
            force: self.force,
        }
    }
}

#[derive(Args)]
struct CompareArgs {
    /// Motor files or library names, mixed; a multi-motor file gives all its motors.
    #[arg(required = true)]
    motors: Vec<String>,
    #[arg(long, value_enum, default_value = "text")]
    format: compare::ReportFormat,
    /// Draw the thrust curves overlaid to this SVG file.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Thrust model for the curves.
    #[arg(long, default_value = "linear", value_parser = ["linear", "spline", "quartic"])]
    model: String,
    /// Write the report to this file instead of standard output.
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Replace existing different output files.
    #[arg(long)]
    force: bool,
    /// User library folder for names.
    #[arg(long)]
    library: Option<PathBuf>,
    #[command(flatten)]
    curve: CurveFlags,
}

#[derive(Args)]
struct MotorsArgs {
    /// Impulse class (computed): a letter (C) or a range (C..G).
    #[arg(long)]
    class: Option<String>,
    /// Casing diameter, mm (within 0.5 mm).
    #[arg(long)]
    diameter: Option<f64>,
    /// Manufacturer (aliases such as AT, CTI work).
    #[arg(long)]
    manufacturer: Option<String>,
    #[arg(long, value_enum, default_value = "text")]
    format: compare::ReportFormat,
    /// User library folder.
    #[arg(long)]
    library: Option<PathBuf>,
}

#[derive(Args)]
struct SimArgs {
    /// The rocket file (TOML).
    rocket: PathBuf,
    /// Exit 1 when the flight gives a warning or a danger (notes never fail).
    #[arg(long)]
    deny_warnings: bool,
    /// Fly this motor instead of the file's (a path or library name).
    #[arg(long)]
    motor: Option<String>,
    #[arg(long, value_enum, default_value = "text")]
    format: TextOrJson,
    /// Units of the text output (JSON and CSV are always SI).
    #[arg(long, value_enum, default_value = "si")]
    units: Units,
    /// Write the time series to this CSV file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Interval of the CSV rows, s (every event gets a row too).
    #[arg(long, default_value_t = 0.01)]
    csv_step: f64,
    /// Draw the flight's panels (altitude, speed, acceleration...) to this SVG file.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Write one self-contained HTML report of the flight to this file.
    #[arg(long)]
    html: Option<PathBuf>,
    /// Replace existing different output files.
    #[arg(long)]
    force: bool,
    /// Integrator: euler, rk4, dp45 or bs23.
    #[arg(long)]
    integrator: Option<String>,
    /// Step (euler, rk4) or first step (dp45), s.
    #[arg(long)]
    dt: Option<f64>,
    /// Relative tolerance of dp45.
    #[arg(long)]
    rtol: Option<f64>,
    /// User library folder for names.
    #[arg(long)]
    library: Option<PathBuf>,
    /// Hold the flight against this altimeter or GPS log (CSV).
    #[arg(long)]
    compare: Option<PathBuf>,
    /// The log's time column (else found by name).
    #[arg(long, requires = "compare")]
    log_time: Option<String>,
    /// The log's altitude column (else found by name).
    #[arg(long, requires = "compare")]
    log_altitude: Option<String>,
    /// The log's altitude unit (else by the column's name).
    #[arg(long, requires = "compare", value_parser = ["m", "ft"])]
    log_units: Option<String>,
    /// The log's altitudes are above sea level, with the site at this height, m.
    #[arg(long, requires = "compare")]
    log_asl: Option<f64>,
    /// Add this to the log's times instead of aligning at lift-off, s.
    #[arg(long, requires = "compare", allow_hyphen_values = true)]
    log_offset: Option<f64>,
    /// Draw the simulated and logged altitude to this SVG file.
    #[arg(long, requires = "compare")]
    compare_plot: Option<PathBuf>,
    /// An OpenRocket design's stored simulation to fly (its 1-based index or name; see thrust ork).
    #[arg(long)]
    simulation: Option<String>,
}

#[derive(Args)]
struct OrkArgs {
    /// The OpenRocket design (.ork).
    design: PathBuf,
    #[arg(long, value_enum, default_value = "text")]
    format: TextOrJson,
}

#[derive(Args)]
struct AeroArgs {
    /// The rocket file (TOML) with `[[part]]` tables.
    rocket: PathBuf,
    /// The Mach number of the summary (the table runs from 0.05 to 2.0).
    #[arg(long, default_value_t = thrust_design::DEFAULT_AERO_MACH)]
    mach: f64,
    #[arg(long, value_enum, default_value = "text")]
    format: TextOrJson,
    /// Write mach,cd_power_off,cd_power_on to this CSV file.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// Draw the side profile with the CG and CP to this SVG file.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Overwrite existing output files.
    #[arg(long)]
    force: bool,
    /// User library folder (default: $THRUST_LIBRARY, else the platform data directory).
    #[arg(long)]
    library: Option<PathBuf>,
    /// An OpenRocket design's stored simulation to fly (its 1-based index or name; see thrust ork).
    #[arg(long)]
    simulation: Option<String>,
}

#[derive(Args)]
struct ChuteArgs {
    /// Mass under the canopy, kg.
    #[arg(long)]
    mass: f64,
    /// Wanted descent speed, m/s.
    #[arg(long)]
    speed: Option<f64>,
    /// Canopy diameter, m (gives the descent speed instead).
    #[arg(long)]
    diameter: Option<f64>,
    /// Canopy drag coefficient.
    #[arg(long, default_value_t = 0.8)]
    cd: f64,
    /// Height above sea level where the speed counts, m (US 1976 density).
    #[arg(long, default_value_t = 0.0)]
    altitude: f64,
    #[arg(long, value_enum, default_value = "text")]
    format: TextOrJson,
}

/// Output format of `curve`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum CsvOrJson {
    /// `t_s,thrust_n,propellant_mass_kg,motor_mass_kg`; the fit report on stderr.
    Csv,
    /// `{"samples": [...], "report": {...}}`.
    Json,
}

/// Where propellant mass comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MassChoice {
    /// Falls with the impulse the model has delivered.
    Impulse,
    /// The per-point masses of a `.rse` file.
    File,
}

#[derive(Args)]
pub struct CurveArgs {
    /// A motor file or library name.
    pub motor: String,
    /// Thrust model: linear, spline or quartic.
    #[arg(long, default_value = "linear", value_parser = ["linear", "spline", "quartic"])]
    pub model: String,
    /// Degree of the polynomial fit (1-8).
    #[arg(long, default_value_t = 4)]
    pub degree: usize,
    /// Time between samples, s.
    #[arg(long, default_value_t = 0.001)]
    pub step: f64,
    #[arg(long, value_enum, default_value = "csv")]
    pub format: CsvOrJson,
    /// Mass source.
    #[arg(long, value_enum, default_value = "impulse")]
    pub mass: MassChoice,
    /// Draw the data points and the model to this SVG file.
    #[arg(long)]
    pub plot: Option<PathBuf>,
    /// Replace an existing different plot file.
    #[arg(long)]
    pub force: bool,
    /// User library folder for names.
    #[arg(long)]
    pub library: Option<PathBuf>,
    #[command(flatten)]
    pub curve: CurveFlags,
}

/// Text for a person or JSON for a program.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum TextOrJson {
    /// Aligned text for a terminal.
    Text,
    /// JSON in SI units: `info` and `lint` an array (one object per motor or file); `sim`,
    /// `mc` and `chute` one object.
    Json,
}

/// Target format of `convert`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Target {
    /// RASP `.eng`.
    Eng,
    /// RockSim `.rse`.
    Rse,
    /// `time_s,thrust_n` CSV (the curve only).
    Csv,
    /// The JSON of `thrust info`.
    Json,
    /// A rocket file (from an OpenRocket design).
    Toml,
}

#[derive(Args)]
struct InfoArgs {
    /// Motor files or library names (`C6-5`, `Estes C6`).
    #[arg(required = true)]
    motors: Vec<String>,
    #[arg(long, value_enum, default_value = "text")]
    format: TextOrJson,
    /// Units of the text output (JSON is always SI).
    #[arg(long, value_enum, default_value = "si")]
    units: Units,
    /// User library folder (default: $THRUST_LIBRARY, else the platform data directory).
    #[arg(long)]
    library: Option<PathBuf>,
    #[command(flatten)]
    curve: CurveFlags,
}

#[derive(Args)]
struct LintArgs {
    /// Motor files and rocket files (.toml) to check.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    #[arg(long, value_enum, default_value = "text")]
    format: TextOrJson,
    /// Exit 1 on a warning or a danger too (notes never fail).
    #[arg(long)]
    deny_warnings: bool,
    /// User library folder for the motors rocket files name.
    #[arg(long)]
    library: Option<PathBuf>,
    #[command(flatten)]
    curve: CurveFlags,
}

#[derive(Args)]
struct ConvertArgs {
    /// A motor file or library name, or an OpenRocket design (.ork) with --to toml.
    input: String,
    /// Target format.
    #[arg(long, value_enum)]
    to: Target,
    /// Output file (default: standard output).
    #[arg(short, long)]
    output: Option<PathBuf>,
    /// Replace an existing different output file.
    #[arg(long)]
    force: bool,
    /// User library folder for names.
    #[arg(long)]
    library: Option<PathBuf>,
    /// An OpenRocket design's stored simulation whose configuration and launch to write.
    #[arg(long)]
    simulation: Option<String>,
    #[command(flatten)]
    curve: CurveFlags,
}

#[derive(Args)]
struct ImportArgs {
    /// Motor files (`.eng`, `.rse`, or a `.csv` curve with the metadata flags).
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// User library folder (default: $THRUST_LIBRARY, else the platform data directory).
    #[arg(long)]
    library: Option<PathBuf>,
    /// Replace an existing different file of the same name.
    #[arg(long)]
    force: bool,
    /// Check and report, write nothing.
    #[arg(long)]
    dry_run: bool,
    #[command(flatten)]
    curve: CurveFlags,
}

/// Metadata for a CSV curve, which carries only time and thrust. For `.eng`/`.rse` input,
/// `--designation` picks one motor of the file instead.
#[derive(Args, Clone, Default)]
pub struct CurveFlags {
    /// Read the motor files as this format, whatever their names and content say (default:
    /// by content: XML is .rse, a first line with a comma or of two numbers is a CSV curve).
    #[arg(long, value_enum)]
    input_format: Option<InputFormat>,
    /// Designation (`G80`); for .eng/.rse input, picks the motor of that designation.
    #[arg(long)]
    designation: Option<String>,
    /// Manufacturer (CSV input).
    #[arg(long)]
    manufacturer: Option<String>,
    /// Casing diameter, mm (CSV input).
    #[arg(long)]
    diameter_mm: Option<f64>,
    /// Casing length, mm (CSV input).
    #[arg(long)]
    length_mm: Option<f64>,
    /// Propellant mass, kg (CSV input).
    #[arg(long)]
    propellant_mass_kg: Option<f64>,
    /// Loaded motor mass, kg (CSV input).
    #[arg(long)]
    total_mass_kg: Option<f64>,
    /// Delays as in .eng (`3-5-7`, `P`; CSV input).
    #[arg(long)]
    delays: Option<String>,
    /// Read a motor file's negative thrusts (a static fire's load-cell drift) as zero, with a
    /// note giving the impulse change (CSV, .eng and .rse).
    #[arg(long)]
    clamp_negative: bool,
}

/// A motor file format to force.
#[derive(Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum InputFormat {
    /// RASP `.eng`.
    Eng,
    /// RockSim `.rse`.
    Rse,
    /// A CSV curve (time, thrust) with the metadata flags.
    Csv,
}

/// Prints to standard output; a closed pipe (`thrust info ... | head`) ends quietly.
pub fn emit(text: &str) {
    let mut stdout = std::io::stdout().lock();
    if let Err(error) = stdout
        .write_all(text.as_bytes())
        .and_then(|()| stdout.flush())
    {
        if error.kind() == std::io::ErrorKind::BrokenPipe {
            std::process::exit(0);
        }
        eprintln!("error: cannot write to standard output: {error}");
        std::process::exit(1);
    }
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Info(args) => commands::info(
            &args.motors,
            args.format,
            args.units,
            args.library.as_deref(),
            &args.curve,
        ),
        Command::Lint(args) => commands::lint(
            &args.files,
            args.format,
            args.deny_warnings,
            &args.curve,
            thrust_library::user_library_dir(args.library.as_deref())
                .ok()
                .as_deref(),
        ),
        Command::Convert(args) if args.to == Target::Toml => sim::ork_to_toml(
            Path::new(&args.input),
            args.simulation.as_deref(),
            args.output.as_deref(),
            args.force,
        ),
        Command::Convert(args) => commands::convert(
            &args.input,
            args.to,
            args.output.as_deref(),
            args.force,
            args.library.as_deref(),
            &args.curve,
        ),
        Command::Curve(args) => commands::curve(&args),
        Command::Sim(args) => {
            let library = thrust_library::user_library_dir(args.library.as_deref()).ok();
            let resolver = thrust_library::Library {
                user_dir: library.as_deref(),
            };
            let options = thrust_design::Overrides {
                simulation: args.simulation.as_deref(),
                motor: args.motor.as_deref(),
                integrator: args.integrator.as_deref(),
                dt_s: args.dt,
                rtol: args.rtol,
                resolver: &resolver,
            };
            let outputs = sim::SimOutputs {
                format: args.format,
                units: args.units,
                csv: args.csv.as_deref(),
                csv_step_s: args.csv_step,
                plot: args.plot.as_deref(),
                html: args.html.as_deref(),
                force: args.force,
                deny_warnings: args.deny_warnings,
                compare: args.compare.as_deref().map(|log| sim::CompareOptions {
                    log,
                    log_options: thrust_sim::LogOptions {
                        time_column: args.log_time.clone(),
                        altitude_column: args.log_altitude.clone(),
                        feet: args.log_units.as_deref().map(|u| u == "ft"),
                        site_asl_m: args.log_asl,
                        site_altitude_m: None,
                    },
                    offset_s: args.log_offset,
                    plot: args.compare_plot.as_deref(),
                }),
            };
            sim::sim(&args.rocket, &options, &outputs)
        }
        Command::Compare(args) => commands::compare(
            &args.motors,
            args.library.as_deref(),
            &args.curve,
            &args.model,
            &compare::CompareOutput {
                format: args.format,
                kind: thrust_interp::ModelKind::from_name(&args.model, 4)
                    .unwrap_or(thrust_interp::ModelKind::Linear),
                plot: args.plot.as_deref(),
                output: args.output.as_deref(),
                force: args.force,
            },
        ),
        Command::Motors(args) => {
            let library = thrust_library::user_library_dir(args.library.as_deref()).ok();
            compare::motors(
                args.class.as_deref(),
                args.diameter,
                args.manufacturer.as_deref(),
                args.format,
                library.as_deref(),
            )
        }
        Command::Guide(args) => {
            let library = thrust_library::user_library_dir(args.library.as_deref()).ok();
            let options = guide::GuideOptions {
                library: library.as_deref(),
                class: args.class.as_deref(),
                verdicts: &args.verdict,
                stage: Some(args.stage.as_str()),
                simulation: args.simulation.as_deref(),
                format: args.format,
                output: args.output.as_deref(),
                force: args.force,
            };
            guide::guide(&args.rocket, &options)
        }
        Command::Mc(args) => {
            let library = thrust_library::user_library_dir(args.library.as_deref()).ok();
            let options = mc::McOptions {
                samples: args.samples,
                seed: args.seed,
                until_ci_m: args.until_ci,
                threads: args.threads,
                library: library.as_deref(),
                simulation: args.simulation.as_deref(),
                full_integration: args.full_integration,
                shard: args.shard,
                outputs: args.output.outputs(),
            };
            mc::mc(&args.rocket, &options)
        }
        Command::McMerge(args) => {
            let library = thrust_library::user_library_dir(args.library.as_deref()).ok();
            mc::mc_merge(&args.shards, library.as_deref(), &args.output.outputs())
        }
        Command::Serve(args) => {
            let config = thrust_server::Config {
                bind: args.bind,
                port: args.port,
                library: args.library,
                request_timeout_s: args.request_timeout_s,
                max_concurrent: args.max_concurrent,
            };
            let ready = |address| emit(&format!("thrust serve: http://{address}/\n"));
            (thrust_server::run(config, ready).map(|()| true)).map_err(anyhow::Error::from)
        }
        Command::Ork(args) => sim::ork(&args.design, args.format),
        Command::Aero(args) => sim::aero(
            &args.rocket,
            args.simulation.as_deref(),
            args.mach,
            args.format,
            args.csv.as_deref(),
            args.plot.as_deref(),
            args.force,
            thrust_library::user_library_dir(args.library.as_deref())
                .ok()
                .as_deref(),
        ),
        Command::Chute(args) => sim::chute(
            args.mass,
            args.speed,
            args.diameter,
            args.cd,
            args.altitude,
            args.format,
        ),
        Command::Import(args) => commands::import(
            &args.files,
            args.library.as_deref(),
            args.force,
            args.dry_run,
            &args.curve,
        ),
    };
    match result {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(error) => {
            match error.downcast_ref::<thrust_design::ScenarioError>() {
                // A rocket file's error with its line and a caret under the column.
                Some(thrust_design::ScenarioError::RocketFile { origin, error }) => {
                    eprintln!("{}", thrust_report::rocket_file_error_text(origin, error));
                }
                _ => eprintln!("{error:#}"),
            }
            ExitCode::from(1)
        }
    }
}
