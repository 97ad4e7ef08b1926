//! `thrust mc`: Monte Carlo dispersion of a one-motor rocket over the spreads of its
//! `[dispersion]` table.

use crate::output::progress;
use crate::{TextOrJson, emit};
use anyhow::{Context, Result, anyhow, bail};
use std::path::Path;
use thrust_design::{LandingZone, MonteCarlo, Overrides, Perturbation, prepare};
use thrust_library::write_atomically;
use thrust_report::{
    landing_geojson, landing_kml, monte_carlo_json, monte_carlo_plot, monte_carlo_text,
};

/// What `thrust mc` was asked.
pub struct McOptions<'a> {
    pub samples: usize,
    pub seed: u64,
    pub until_ci_m: Option<f64>,
    pub threads: Option<usize>,
    pub format: TextOrJson,
    pub plot: Option<&'a Path>,
    pub force: bool,
    pub library: Option<&'a Path>,
    pub simulation: Option<&'a str>,
    /// Fly each sample as `thrust sim` would instead of at Monte Carlo's settings.
    pub full_integration: bool,
    pub geojson: Option<&'a Path>,
    pub kml: Option<&'a Path>,
    pub radius_m: Option<f64>,
}

pub fn mc(rocket_file: &Path, options: &McOptions<'_>) -> Result<bool> {
    if options.samples == 0 || options.samples > 10_000_000 {
        bail!("--samples must lie between 1 and 10,000,000");
    }
    if let Some(m) = options.until_ci_m
        && (m.is_nan() || m <= 0.0)
    {
        bail!("--until-ci must be above 0 m");
    }
    if let Some(r) = options.radius_m
        && !(r.is_finite() && r > 0.0)
    {
        bail!("--radius-m must be above 0 m");
    }
    let library = thrust_library::Library {
        user_dir: options.library,
    };
    let sim_options = Overrides {
        simulation: options.simulation,
        motor: None,
        integrator: None,
        dt_s: None,
        rtol: None,
        resolver: &library,
    };
    let prepared = prepare(rocket_file, &sim_options)?;
    let pad_known = prepared.spec.latitude_deg.is_some() && prepared.spec.longitude_deg.is_some();
    for (asked, flag) in [(options.geojson, "--geojson"), (options.kml, "--kml")] {
        if asked.is_some() && !pad_known {
            return Err(no_pad(rocket_file, flag));
        }
    }
    let mut nominal =
        MonteCarlo::new(&prepared).map_err(|e| anyhow!("{}: {e}", rocket_file.display()))?;
    if options.full_integration {
        nominal.settings = thrust_sim::Settings {
            record: false,
            maxima: false,
            ..prepared.settings
        };
    }
    if nominal.is_nominal() {
        eprintln!(
            "{}: no [dispersion] table: every sample is the nominal flight",
            rocket_file.display()
        );
    }
    let nominal_flight = nominal
        .fly(&Perturbation::default())
        .map_err(|e| anyhow!("{}: {e}", rocket_file.display()))?;
    let pool = {
        let mut builder = rayon::ThreadPoolBuilder::new();
        if let Some(threads) = options.threads {
            builder = builder.num_threads(threads.max(1));
        }
        builder.build().context("cannot start the worker threads")?
    };
    let started = std::time::Instant::now();
    let bar = progress(options.samples, 10_000, "flying");
    let flown = |index: usize| {
        if let Some(bar) = &bar
            && index.is_multiple_of(256)
        {
            bar.set_position(index as u64);
        }
    };
    let run =
        pool.install(|| nominal.run(options.samples, options.seed, options.until_ci_m, &flown));
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let elapsed = started.elapsed().as_secs_f64();
    let flown = run.flown();
    let evaluations = flown.iter().map(|o| o.evaluations).sum::<u64>() as f64;
    eprintln!(
        "{} flights in {elapsed:.3} s ({:.0} flights/s, {} threads; {:.0} evaluations a flight)",
        run.outcomes.len(),
        run.outcomes.len() as f64 / elapsed.max(1e-9),
        pool.current_num_threads(),
        evaluations / flown.len().max(1) as f64
    );
    let zone = LandingZone::of(&nominal, &run, &nominal_flight, options.radius_m);
    let report = monte_carlo_json(&nominal, &run, &nominal_flight, options.seed, &zone);
    match options.format {
        TextOrJson::Json => emit(&format!("{}\n", serde_json::to_string_pretty(&report)?)),
        TextOrJson::Text => emit(&monte_carlo_text(&report)),
    }
    if let Some(path) = options.plot {
        let title = format!(
            "{}: {} samples, seed {}",
            prepared.spec.name.as_deref().unwrap_or("rocket"),
            run.outcomes.len(),
            options.seed
        );
        let svg = monte_carlo_plot(&title, &run, &zone)?;
        write_atomically(path, svg.as_bytes(), options.force)?;
        eprintln!("{}: plot written", path.display());
    }
    let name = prepared.spec.name.as_deref().unwrap_or("rocket");
    if let Some(path) = options.geojson {
        let geojson = landing_geojson(&zone).ok_or_else(|| no_pad(rocket_file, "--geojson"))?;
        let text = format!("{}\n", serde_json::to_string_pretty(&geojson)?);
        write_atomically(path, text.as_bytes(), options.force)?;
        eprintln!("{}: landing zone written (GeoJSON)", path.display());
    }
    if let Some(path) = options.kml {
        let kml = landing_kml(name, &zone).ok_or_else(|| no_pad(rocket_file, "--kml"))?;
        write_atomically(path, kml.as_bytes(), options.force)?;
        eprintln!("{}: landing zone written (KML)", path.display());
    }
    Ok(true)
}

/// The error of a map asked of a rocket file without the pad's position.
fn no_pad(rocket_file: &Path, flag: &str) -> anyhow::Error {
    anyhow!(
        "{}: {flag} needs the pad's position: add latitude_deg and longitude_deg to [launch]",
        rocket_file.display()
    )
}
