//! The corpus motors whose spline or quartic model is furthest from the trapezoid sum, as a
//! table (the full corpus when it is there, else the committed sample).
//! Run: `cargo run --release -p thrust-interp --example worst_cases`.

use thrust_interp::{AnyThrust, FitReport, LinearThrust, ModelKind, SplineThrust, ThrustModel};
use thrust_parser::Motor;

fn corpus_motors() -> Vec<(String, Motor)> {
    let root =
        thrust_testdata::full_corpus("worst_cases").unwrap_or_else(thrust_testdata::sample_dir);
    thrust_testdata::motors_in(&root)
}

fn main() {
    spline_worst_cases();
    quartic_worst_cases();
}

fn spline_worst_cases() {
    let mut rows: Vec<(f64, String)> = corpus_motors()
        .iter()
        .map(|(name, motor)| {
            let trapezoid = LinearThrust::new(motor).total_impulse_ns();
            let spline = SplineThrust::new(motor).total_impulse_ns();
            (
                100.0 * (spline - trapezoid) / trapezoid,
                format!("{name} {} n={}", motor.designation, motor.points.len()),
            )
        })
        .collect();
    rows.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
    for row in rows.iter().take(25) {
        println!("{:8.3} % {}", row.0, row.1);
    }
    let over = rows.iter().filter(|r| r.0.abs() > 2.0).count();
    let by_file: std::collections::BTreeMap<String, usize> = rows
        .iter()
        .filter(|r| r.0.abs() > 2.0)
        .fold(Default::default(), |mut m, r| {
            *m.entry(r.1.split(' ').next().unwrap_or_default().to_string())
                .or_default() += 1;
            m
        });
    println!(
        "{over} over 2 %; by file: {:?}",
        by_file.iter().filter(|e| *e.1 > 3).collect::<Vec<_>>()
    );
}

fn quartic_worst_cases() {
    let mut rows: Vec<(f64, String)> = corpus_motors()
        .iter()
        .map(|(name, motor)| {
            let Ok(model) = AnyThrust::new(motor, ModelKind::Polynomial { degree: 4 }) else {
                return (0.0, format!("{name}: no quartic"));
            };
            let r = FitReport::new(motor, &model);
            (
                r.impulse_error_percent,
                format!(
                    "{name} {} n={} spans={:?}",
                    motor.designation,
                    motor.points.len(),
                    r.linear_spans_s
                ),
            )
        })
        .collect();
    rows.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()));
    for row in rows.iter().take(12) {
        println!("{:10.3} % {}", row.0, row.1);
    }
}
