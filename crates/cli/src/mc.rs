//! `thrust mc`: Monte Carlo dispersion of a one-motor rocket over the spreads of its
//! `[dispersion]` table.

use crate::output::progress;
use crate::{TextOrJson, emit};
use anyhow::{Context, Result, anyhow, bail};
use std::path::Path;
use thrust_design::{MonteCarlo, Overrides, Perturbation, prepare};
use thrust_library::write_atomically;
use thrust_report::{monte_carlo_json, monte_carlo_plot, monte_carlo_text};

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
    let report = monte_carlo_json(&nominal, &run, &nominal_flight, options.seed);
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
        let svg = monte_carlo_plot(&title, &run)?;
        write_atomically(path, svg.as_bytes(), options.force)?;
        eprintln!("{}: plot written", path.display());
    }
    Ok(true)
}
