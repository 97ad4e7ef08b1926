use thrust_design::*;
fn main() {
    let library = thrust_library::Library { user_dir: None };
    let options = Overrides::new(&library);
    let path = std::env::args().nth(1).unwrap();
    let scenario = prepare(std::path::Path::new(&path), &options).unwrap();
    let settings = monte_carlo_settings(&scenario.settings);
    let vehicle = scenario.spec.vehicle();
    let propulsion = scenario.single_propulsion().unwrap();
    if std::env::var_os("MICRO").is_some() {
        micro(&scenario);
    }
    let mut launch = scenario.launch;
    launch.elevation_deg = 88.0;
    for (label, stop) in [
        ("to apogee", thrust_sim::Stop::Apogee),
        ("to landing", thrust_sim::Stop::Landing),
    ] {
        let s = thrust_sim::Settings { stop, ..settings };
        let n: u32 = std::env::var("N")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(20000);
        let start = std::time::Instant::now();
        let mut f = None;
        for _ in 0..n {
            f = Some(
                fly_single(
                    &vehicle,
                    propulsion,
                    &scenario.environment,
                    &launch,
                    &s,
                    true,
                    scenario.spec.guidance,
                )
                .unwrap(),
            );
        }
        let f = f.unwrap();
        println!(
            "{label}: {:.2} us/flight, {:?}",
            start.elapsed().as_secs_f64() / n as f64 * 1e6,
            f.stats
        );
        for e in &f.events {
            println!("   {:?} {:.3} {:.1}", e.kind, e.time_s, e.altitude_m);
        }
    }
}
#[allow(dead_code)]
pub fn micro(scenario: &Scenario) {
    let env = &scenario.environment;
    let p = scenario.single_propulsion().unwrap();
    let n = 10_000_000;
    let t0 = std::time::Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        acc += env
            .atmosphere
            .air(10.0 + (i % 1000) as f64 * 0.07)
            .density_kgpm3;
    }
    println!(
        "air {:.1} ns ({acc})",
        t0.elapsed().as_secs_f64() / n as f64 * 1e9
    );
    let t0 = std::time::Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        acc += p.thrust_n((i % 1000) as f64 * 0.0007);
    }
    println!(
        "thrust {:.1} ns ({acc})",
        t0.elapsed().as_secs_f64() / n as f64 * 1e9
    );
    let t0 = std::time::Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        acc += p.mass_kg((i % 1000) as f64 * 0.0007);
    }
    println!(
        "mass {:.1} ns ({acc})",
        t0.elapsed().as_secs_f64() / n as f64 * 1e9
    );
    let t0 = std::time::Instant::now();
    let mut acc = 0.0;
    for i in 0..n {
        acc += thrust_sim::gravity_mps2(env.body, env.gravity, (i % 1000) as f64 * 0.07);
    }
    println!(
        "gravity {:.1} ns ({acc})",
        t0.elapsed().as_secs_f64() / n as f64 * 1e9
    );
}
