//! What to fly: a rocket file (TOML) read, every key and value checked with its position,
//! into a [`RocketSpec`] — the stages, launch, environment and settings a flight needs but
//! the motors themselves — and the Monte Carlo spreads of its `[dispersion]` table.
#![deny(missing_docs)]
#![deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

mod airframe;
mod checks;
mod data_files;
mod dispersion;
mod guide;
mod keys;
mod landing;
mod monte_carlo;
pub mod ork;
mod rocket;
mod scenario;

pub use airframe::{
    AERO_TABLE_MAX_MACH, AeroFigures, DEFAULT_AERO_MACH, MAX_STABILITY_CAL, MIN_STABILITY_CAL,
    MachFigures, MotorBody, PartFigures, RocketBody, STABILITY_MIN_SPEED_MPS, Stability,
    StateFigures, aero_figures, aero_report, rigid_rocket, rocket_body, stability,
    stability_series, stability_warnings, thrusting_area_m2,
};
pub use checks::{
    DANGER_RAIL_EXIT_SPEED_MPS, DANGER_THRUST_TO_WEIGHT, EJECTION_DANGER_S, EJECTION_WARNING_S,
    LintFinding, MAX_DEPLOY_SPEED_MPS, MAX_LANDING_SPEED_MPS, MAX_STREAMER_LANDING_SPEED_MPS,
    MIN_RAIL_EXIT_SPEED_MPS, MIN_THRUST_TO_WEIGHT, flight_warnings, input_checks, lint_rocket,
    stack_thrust_to_weight, stage_thrust_to_weight, thrust_to_weight,
};
pub use data_files::{DataFiles, Folder, InMemory, MAX_DATA_FILE_BYTES};
pub use dispersion::{Dispersion, Perturbation, SampleRng, Spread, Statistics};
pub use guide::{
    Candidates, Guide, GuideEntry, GuideRequest, Judged, MAX_DELAY_ERROR_S, Verdict, assess,
    fits_mount, guide, guide_candidates, guide_rocket, guide_stage, judge,
};
pub use keys::{FORM_KEYS, KeySetting, KeyValue, form_fields, set_keys};
pub use landing::{
    LANDING_PROBABILITIES, LandingEllipse, LandingZone, chi_square_2_quantile, east_north_m,
    fraction_beyond, landing_ellipses, latitude_longitude_deg,
};
pub use monte_carlo::{
    BATCH, MAX_SAMPLES, MONTE_CARLO_BURN_RTOL, MONTE_CARLO_FIRST_STEP_S, MONTE_CARLO_RTOL,
    McRequest, MonteCarlo, Outcome, Run, SHARD_FORMAT, Shard, ShardError, ShardRun, ShardSample,
    StageLanding, check_radius, check_request, check_sample_count, fnv1a64_hex,
    full_integration_settings, monte_carlo_settings, offset_drag, perturbed_vehicle, require_pad,
    shard_range, worker_pool,
};
pub use rocket::{
    BUILD_UP_MAX_MACH, MotorPlacement, MotorSource, MotorSpec, PropulsionSpec, RocketFileError,
    RocketSpec, StageParts, StageSpec, explain_toml_error, load_rocket_file, read_rocket_file,
    read_rocket_file_in, read_rocket_file_with,
};
pub use scenario::{
    OpenRocketRun, Overrides, RocketSource, Scenario, ScenarioError, StageMotor, fly_single,
    fly_single_owned, prepare, prepare_from,
};
