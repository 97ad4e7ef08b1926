//! `thrust mc`: Monte Carlo dispersion of a rocket over the spreads of its `[dispersion]`
//! table, whole or as one shard of a run; `thrust mc-merge`: the shards' run as one.

use crate::output::{progress, write_file};
use crate::{TextOrJson, emit};
use anyhow::{Context, Result, anyhow};
use std::path::{Path, PathBuf};
use thrust_design::{
    McRequest, MonteCarlo, Overrides, Run, Scenario, Shard, ShardRun, check_radius, check_request,
    prepare, require_pad, shard_range, worker_pool,
};
use thrust_report::{
    MonteCarloReport, landing_geojson, landing_kml, monte_carlo_plot, monte_carlo_report,
    monte_carlo_text,
};

/// Where a run's results go.
pub struct McOutputs<'a> {
    pub format: TextOrJson,
    pub plot: Option<&'a Path>,
    pub geojson: Option<&'a Path>,
    pub kml: Option<&'a Path>,
    pub radius_m: Option<f64>,
    pub force: bool,
}

/// What `thrust mc` was asked.
pub struct McOptions<'a> {
    pub samples: usize,
    pub seed: u64,
    pub until_ci_m: Option<f64>,
    pub threads: Option<usize>,
    pub library: Option<&'a Path>,
    pub simulation: Option<&'a str>,
    /// Fly each sample as `thrust sim` would instead of at Monte Carlo's settings.
    pub full_integration: bool,
    /// Fly only this (1-based) shard of this many, and write its samples' values.
    pub shard: Option<(usize, usize)>,
    pub outputs: McOutputs<'a>,
}

/// Parses `I/N` (1 ≤ I ≤ N).
pub fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let parsed = text
        .split_once('/')
        .and_then(|(i, n)| Some((i.trim().parse().ok()?, n.trim().parse().ok()?)));
    match parsed {
        Some((i, n)) if i >= 1 && i <= n => Ok((i, n)),
        _ => Err(format!(
            "\"{text}\": give the shard as I/N with 1 ≤ I ≤ N, as 2/8"
        )),
    }
}

/// The rocket prepared, and its Monte Carlo at the settings asked.
fn monte_carlo<'a>(
    rocket_file: &Path,
    prepared: &'a Scenario,
    full_integration: bool,
) -> Result<MonteCarlo<'a>> {
    MonteCarlo::flown(prepared, full_integration)
        .map_err(|e| anyhow!("{}: {e}", rocket_file.display()))
}

fn prepared(
    rocket_file: &Path,
    library: Option<&Path>,
    simulation: Option<&str>,
    outputs: &McOutputs<'_>,
) -> Result<Scenario> {
    let library = thrust_library::Library { user_dir: library };
    let sim_options = Overrides::new(&library).simulation(simulation);
    let prepared = prepare(rocket_file, &sim_options)?;
    for (asked, flag) in [(outputs.geojson, "--geojson"), (outputs.kml, "--kml")] {
        if asked.is_some() {
            require_pad(&prepared, &rocket_file.display().to_string(), flag)?;
        }
    }
    Ok(prepared)
}

pub fn mc(rocket_file: &Path, options: &McOptions<'_>) -> Result<bool> {
    let outputs = &options.outputs;
    check_request(&McRequest {
        samples: options.samples,
        until_ci_m: options.until_ci_m,
        radius_m: outputs.radius_m,
        shard: options.shard.is_some(),
        pictures: outputs.plot.is_some() || outputs.geojson.is_some() || outputs.kml.is_some(),
    })?;
    let prepared = prepared(
        rocket_file,
        options.library,
        options.simulation,
        &options.outputs,
    )?;
    let mc = monte_carlo(rocket_file, &prepared, options.full_integration)?;
    if mc.is_nominal() {
        eprintln!(
            "{}: no [dispersion] table: every sample is the nominal flight",
            rocket_file.display()
        );
    }
    let pool = worker_pool(options.threads)?;
    let range = match options.shard {
        Some((i, n)) => shard_range(options.samples, i, n)
            .ok_or_else(|| anyhow!("shard {i}/{n} does not exist"))?,
        None => 0..options.samples,
    };
    let started = std::time::Instant::now();
    let bar = progress(range.len(), 10_000, "flying");
    let first = range.start;
    let flown = |index: usize| {
        if let Some(bar) = &bar
            && index.is_multiple_of(256)
        {
            bar.set_position((index - first) as u64);
        }
    };
    let run = pool.install(|| match options.shard {
        Some(_) => mc.run_range(range.clone(), options.seed, &flown),
        None => mc.run(options.samples, options.seed, options.until_ci_m, &flown),
    });
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    let elapsed = started.elapsed().as_secs_f64();
    let landed = run.flown();
    let evaluations = landed.iter().map(|o| o.evaluations).sum::<u64>() as f64;
    eprintln!(
        "{} flights in {elapsed:.3} s ({:.0} flights/s, {} threads; {:.0} evaluations a flight)",
        run.outcomes.len(),
        run.outcomes.len() as f64 / elapsed.max(1e-9),
        pool.current_num_threads(),
        evaluations / landed.len().max(1) as f64
    );
    if let Some((shard, shards)) = options.shard {
        let header = ShardRun::of_file(
            rocket_file,
            options.seed,
            options.samples,
            shards,
            options.full_integration,
            options.simulation,
        )?;
        let shard = Shard::new(header, shard, range, run);
        emit(&format!("{}\n", serde_json::to_string(&shard)?));
        return Ok(true);
    }
    publish(
        rocket_file,
        &prepared,
        &mc,
        &run,
        options.seed,
        &options.outputs,
    )?;
    Ok(true)
}

/// `thrust mc-merge`: the shards' samples in sample order, reported as the whole run.
pub fn mc_merge(
    files: &[PathBuf],
    library: Option<&Path>,
    outputs: &McOutputs<'_>,
) -> Result<bool> {
    check_radius(outputs.radius_m)?;
    let mut shards = Vec::with_capacity(files.len());
    for file in files {
        let text = std::fs::read_to_string(file)
            .with_context(|| format!("cannot read {}", file.display()))?;
        let shard: Shard = serde_json::from_str(&text)
            .map_err(|e| anyhow!("{}: not a thrust mc shard: {e}", file.display()))?;
        shards.push(shard);
    }
    let (header, run) = Shard::merge(shards)?;
    header.check_rocket_unchanged()?;
    let rocket_file = PathBuf::from(&header.rocket);
    let prepared = prepared(&rocket_file, library, header.simulation.as_deref(), outputs)?;
    let mc = monte_carlo(&rocket_file, &prepared, header.full_integration)?;
    publish(&rocket_file, &prepared, &mc, &run, header.seed, outputs)?;
    Ok(true)
}

/// The report of a run: its statistics (text or JSON), and the plot and maps asked for.
fn publish(
    rocket_file: &Path,
    prepared: &Scenario,
    mc: &MonteCarlo<'_>,
    run: &Run,
    seed: u64,
    outputs: &McOutputs<'_>,
) -> Result<()> {
    let MonteCarloReport { json: report, zone } =
        monte_carlo_report(mc, run, seed, outputs.radius_m)
            .map_err(|e| anyhow!("{}: {e}", rocket_file.display()))?;
    match outputs.format {
        TextOrJson::Json => emit(&format!("{}\n", serde_json::to_string_pretty(&report)?)),
        TextOrJson::Text => emit(&monte_carlo_text(&report)),
    }
    let name = prepared.spec.name.as_deref().unwrap_or("rocket");
    if let Some(path) = outputs.plot {
        let title = format!("{name}: {} samples, seed {seed}", run.outcomes.len());
        let svg = monte_carlo_plot(&title, run, &zone)?;
        write_file(path, &svg, outputs.force, "plot")?;
    }
    if let Some(path) = outputs.geojson {
        require_pad(prepared, &rocket_file.display().to_string(), "--geojson")?;
        let geojson = landing_geojson(&zone).ok_or_else(|| anyhow!("no landing zone to map"))?;
        let text = format!("{}\n", serde_json::to_string_pretty(&geojson)?);
        write_file(path, &text, outputs.force, "landing zone (GeoJSON)")?;
    }
    if let Some(path) = outputs.kml {
        require_pad(prepared, &rocket_file.display().to_string(), "--kml")?;
        let kml = landing_kml(name, &zone).ok_or_else(|| anyhow!("no landing zone to map"))?;
        write_file(path, &kml, outputs.force, "landing zone (KML)")?;
    }
    Ok(())
}
