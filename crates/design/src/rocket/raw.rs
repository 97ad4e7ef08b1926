//! The rocket file as TOML gives it: every table and key, with its position (`Spanned`),
//! unknown keys refused by serde.

use serde::Deserialize;
use toml::Spanned;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFile {
    pub(crate) name: Option<String>,
    pub(crate) rocket: Option<Spanned<RawStage>>,
    pub(crate) motor: Option<Spanned<RawMotor>>,
    pub(crate) engine: Option<Spanned<RawEngine>>,
    #[serde(default)]
    pub(crate) stage: Vec<Spanned<RawStage>>,
    pub(crate) guidance: Option<Spanned<RawGuidance>>,
    #[serde(default)]
    pub(crate) launch: RawLaunch,
    #[serde(default)]
    pub(crate) environment: RawEnvironment,
    #[serde(default)]
    pub(crate) recovery: Vec<Spanned<RawRecovery>>,
    #[serde(default)]
    pub(crate) simulation: RawSimulation,
    pub(crate) dispersion: Option<RawDispersion>,
    #[serde(default)]
    pub(crate) part: Vec<Spanned<RawPart>>,
}

/// `[[part]]` (a one-stage rocket's) and `[[stage.part]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPart {
    pub(crate) kind: Spanned<String>,
    pub(crate) name: Option<String>,
    pub(crate) length_m: Option<Spanned<f64>>,
    pub(crate) diameter_m: Option<Spanned<f64>>,
    pub(crate) fore_diameter_m: Option<Spanned<f64>>,
    pub(crate) aft_diameter_m: Option<Spanned<f64>>,
    pub(crate) shape: Option<Spanned<String>>,
    pub(crate) shape_parameter: Option<Spanned<f64>>,
    pub(crate) wall_m: Option<Spanned<f64>>,
    pub(crate) material: Option<Spanned<String>>,
    pub(crate) density_kgpm3: Option<Spanned<f64>>,
    pub(crate) mass_kg: Option<Spanned<f64>>,
    pub(crate) cg_m: Option<Spanned<f64>>,
    pub(crate) count: Option<Spanned<i64>>,
    pub(crate) root_chord_m: Option<Spanned<f64>>,
    pub(crate) tip_chord_m: Option<Spanned<f64>>,
    pub(crate) span_m: Option<Spanned<f64>>,
    pub(crate) sweep_m: Option<Spanned<f64>>,
    pub(crate) fin_shape: Option<Spanned<String>>,
    pub(crate) points_m: Option<Spanned<Vec<[f64; 2]>>>,
    pub(crate) thickness_m: Option<Spanned<f64>>,
    pub(crate) profile: Option<Spanned<String>>,
    pub(crate) cant_deg: Option<Spanned<f64>>,
    pub(crate) position_m: Option<Spanned<f64>>,
    pub(crate) positions_m: Option<Spanned<Vec<f64>>>,
    pub(crate) body_diameter_m: Option<Spanned<f64>>,
    pub(crate) height_m: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSpread {
    pub(crate) normal: Option<Spanned<f64>>,
    pub(crate) uniform: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDispersion {
    pub(crate) dry_mass_kg: Option<Spanned<RawSpread>>,
    pub(crate) cd: Option<Spanned<RawSpread>>,
    pub(crate) total_impulse_percent: Option<Spanned<RawSpread>>,
    pub(crate) delay_s: Option<Spanned<RawSpread>>,
    pub(crate) rail_angle_deg: Option<Spanned<RawSpread>>,
    pub(crate) wind_mps: Option<Spanned<RawSpread>>,
    pub(crate) wind_from_deg: Option<Spanned<RawSpread>>,
    pub(crate) ignition_delay_s: Option<Spanned<RawSpread>>,
    pub(crate) separation_delay_s: Option<Spanned<RawSpread>>,
    pub(crate) thrust_misalignment_deg: Option<Spanned<RawSpread>>,
    pub(crate) cg_offset_m: Option<Spanned<RawSpread>>,
}

/// `[rocket]` (a one-stage vehicle) and each `[[stage]]`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawStage {
    pub(crate) name: Option<String>,
    pub(crate) dry_mass_kg: Option<Spanned<f64>>,
    pub(crate) cg_m: Option<Spanned<f64>>,
    pub(crate) inertia_kgm2: Option<Spanned<[f64; 2]>>,
    pub(crate) finish: Option<Spanned<String>>,
    #[serde(default)]
    pub(crate) part: Vec<Spanned<RawPart>>,
    pub(crate) diameter_m: Option<Spanned<f64>>,
    pub(crate) reference_area_m2: Option<Spanned<f64>>,
    pub(crate) cd: Option<Spanned<f64>>,
    pub(crate) cd_mach: Option<Spanned<Vec<[f64; 2]>>>,
    pub(crate) cd_mach_file: Option<Spanned<String>>,
    pub(crate) cd_mach_power_on_file: Option<Spanned<String>>,
    pub(crate) cd_column: Option<String>,
    pub(crate) alpha_deg: Option<Spanned<f64>>,
    pub(crate) deployment_level: Option<Spanned<f64>>,
    pub(crate) motor: Option<Spanned<RawMotor>>,
    pub(crate) engine: Option<Spanned<RawEngine>>,
    #[serde(default)]
    pub(crate) recovery: Vec<Spanned<RawRecovery>>,
    pub(crate) ignition_delay_s: Option<Spanned<f64>>,
    pub(crate) separation_delay_s: Option<Spanned<f64>>,
    pub(crate) separation: Option<Spanned<String>>,
    pub(crate) dispersion: Option<Spanned<RawDispersion>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawEngine {
    pub(crate) mass_flow_kgps: Option<Spanned<f64>>,
    pub(crate) thrust_n: Option<Spanned<f64>>,
    pub(crate) isp_s: Option<Spanned<f64>>,
    pub(crate) isp_sea_level_s: Option<Spanned<f64>>,
    pub(crate) isp_vacuum_s: Option<Spanned<f64>>,
    pub(crate) throttle: Option<Spanned<Vec<[f64; 2]>>>,
    pub(crate) propellant_kg: Spanned<f64>,
    pub(crate) landing_reserve_kg: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGuidance {
    pub(crate) mode: Option<Spanned<String>>,
    pub(crate) initial_pitch_deg: Option<Spanned<f64>>,
    pub(crate) start_s: Option<Spanned<f64>>,
    pub(crate) final_pitch_deg: Option<Spanned<f64>>,
    pub(crate) end_s: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMotor {
    pub(crate) file: Option<Spanned<String>>,
    pub(crate) name: Option<Spanned<String>>,
    pub(crate) source: Option<Spanned<String>>,
    pub(crate) designation: Option<String>,
    pub(crate) manufacturer: Option<String>,
    pub(crate) delay_s: Option<Spanned<f64>>,
    pub(crate) mount_diameter_mm: Option<Spanned<f64>>,
    pub(crate) mount_length_mm: Option<Spanned<f64>>,
    pub(crate) thrust_model: Option<Spanned<String>>,
    pub(crate) degree: Option<Spanned<i64>>,
    pub(crate) count: Option<Spanned<i64>>,
    pub(crate) propellant_mass_kg: Option<Spanned<f64>>,
    pub(crate) total_mass_kg: Option<Spanned<f64>>,
    pub(crate) position_m: Option<Spanned<f64>>,
    pub(crate) length_m: Option<Spanned<f64>>,
    pub(crate) dry_cg_m: Option<Spanned<f64>>,
    pub(crate) propellant_cg_m: Option<Spanned<f64>>,
    pub(crate) oxidizer_cg_m: Option<Spanned<f64>>,
    pub(crate) grain_cg_m: Option<Spanned<f64>>,
    pub(crate) dry_inertia_kgm2: Option<Spanned<[f64; 2]>>,
    pub(crate) format: Option<Spanned<String>>,
    pub(crate) diameter_mm: Option<Spanned<f64>>,
    pub(crate) clip_time_s: Option<Spanned<f64>>,
    pub(crate) thrust_start_s: Option<Spanned<f64>>,
    pub(crate) hold_until_first_point: Option<bool>,
    pub(crate) clamp_negative: Option<bool>,
    pub(crate) impulse_factor: Option<Spanned<f64>>,
    pub(crate) burn_time_factor: Option<Spanned<f64>>,
    pub(crate) mass_flow: Option<Spanned<String>>,
    pub(crate) oxidizer_kg: Option<Spanned<f64>>,
    pub(crate) tank_time_s: Option<Spanned<f64>>,
    pub(crate) grain_kg: Option<Spanned<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawLaunch {
    pub(crate) rail_length_m: Option<Spanned<f64>>,
    pub(crate) rail_effective_length_m: Option<Spanned<f64>>,
    pub(crate) elevation_deg: Option<Spanned<f64>>,
    pub(crate) heading_deg: Option<Spanned<f64>>,
    pub(crate) site_altitude_m: Option<Spanned<f64>>,
    pub(crate) latitude_deg: Option<Spanned<f64>>,
    pub(crate) longitude_deg: Option<Spanned<f64>>,
    pub(crate) hold_down_s: Option<Spanned<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawEnvironment {
    pub(crate) body: Option<Spanned<String>>,
    pub(crate) atmosphere: Option<Spanned<String>>,
    pub(crate) gravity: Option<Spanned<String>>,
    pub(crate) wind_mps: Option<Spanned<f64>>,
    pub(crate) wind_from_deg: Option<Spanned<f64>>,
    pub(crate) temperature_offset_k: Option<Spanned<f64>>,
    pub(crate) scale_height_m: Option<Spanned<f64>>,
    pub(crate) sounding: Option<Spanned<String>>,
    pub(crate) gravity_mps2: Option<Spanned<f64>>,
    pub(crate) surface_pressure_pa: Option<Spanned<f64>>,
    pub(crate) surface_temperature_k: Option<Spanned<f64>>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawRecovery {
    pub(crate) name: Option<String>,
    pub(crate) cd: Option<Spanned<f64>>,
    pub(crate) diameter_m: Option<Spanned<f64>>,
    pub(crate) drag_area_m2: Option<Spanned<f64>>,
    pub(crate) deploy: Option<Spanned<String>>,
    pub(crate) deploy_altitude_m: Option<Spanned<f64>>,
    pub(crate) lag_s: Option<Spanned<f64>>,
    pub(crate) below_altitude_m: Option<Spanned<f64>>,
    pub(crate) below_descent_speed_mps: Option<Spanned<f64>>,
    pub(crate) mass_kg: Option<Spanned<f64>>,
    pub(crate) position_m: Option<Spanned<f64>>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSimulation {
    pub(crate) model: Option<Spanned<String>>,
    pub(crate) integrator: Option<Spanned<String>>,
    pub(crate) dt_s: Option<Spanned<f64>>,
    pub(crate) rtol: Option<Spanned<f64>>,
    pub(crate) atol: Option<Spanned<f64>>,
    pub(crate) stop: Option<Spanned<String>>,
    pub(crate) max_time_s: Option<Spanned<f64>>,
}
