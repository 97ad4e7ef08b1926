//! Thrust models against hand-computed curves, properties over random curves, and every
//! motor of the corpus.

use proptest::prelude::*;
use thrust_interp::{
    AnyThrust, FitReport, LinearThrust, MassModel, MassSource, ModelKind, MotorStatistics,
    SplineThrust, ThrustModel, propellant_mass_kg,
};
use thrust_parser::{CurvePoint, Delays, Motor, MotorType, SourceFormat};

const KINDS: [ModelKind; 3] = [
    ModelKind::Linear,
    ModelKind::Spline,
    ModelKind::Polynomial { degree: 4 },
];

fn motor_from(points: &[(f64, f64)], propellant_kg: f64, total_kg: f64) -> Motor {
    Motor {
        designation: "T1".into(),
        common_name: "T1".into(),
        manufacturer: "Test".into(),
        diameter_m: 0.018,
        length_m: 0.07,
        delays: Delays::default(),
        propellant_mass_kg: propellant_kg,
        total_mass_kg: total_kg,
        points: points.iter().map(|&(t, f)| CurvePoint::new(t, f)).collect(),
        comments: String::new(),
        motor_type: MotorType::Unknown,
        source_format: SourceFormat::Eng,
    }
}

#[test]
fn rectangle_by_hand() {
    // 10 N from 0 to 2 s, a step down to 0 at 2 s: 20 N·s, burn time 2 s, average 10 N.
    let motor = motor_from(&[(0.0, 10.0), (2.0, 10.0), (2.0, 0.0)], 0.02, 0.05);
    let stats = MotorStatistics::of(&motor);
    assert_eq!(stats.total_impulse_ns, 20.0);
    assert_eq!(stats.burn_time_s, 2.0);
    assert_eq!(stats.average_thrust_n, 10.0);
    for kind in [ModelKind::Linear, ModelKind::Spline] {
        let model = AnyThrust::new(&motor, kind).unwrap();
        assert!((model.total_impulse_ns() - 20.0).abs() < 1e-9, "{kind:?}");
        let mass = MassModel::new(&motor, &model, MassSource::Impulse).unwrap();
        // Half the impulse at mid-burn: half the propellant, 0.04 kg motor.
        assert!(
            (mass.propellant_mass_kg(1.0) - 0.01).abs() < 1e-12,
            "{kind:?}"
        );
        assert!((mass.motor_mass_kg(1.0) - 0.04).abs() < 1e-12, "{kind:?}");
        assert!(
            (mass.motor_mass_kg(2.0) - 0.03).abs() < 1e-15,
            "{kind:?}: burnout mass"
        );
    }
    // Two distinct times: the "quartic" is the least-squares line through (0, 10), (2, 10),
    // (2, 0): 10 − 2.5 t, 15 N·s, 8.75 N·s by mid-burn.
    let line = AnyThrust::new(&motor, ModelKind::Polynomial { degree: 4 }).unwrap();
    assert!((line.total_impulse_ns() - 15.0).abs() < 1e-9);
    let mass = MassModel::new(&motor, &line, MassSource::Impulse).unwrap();
    assert!((mass.propellant_mass_kg(1.0) - 0.02 * (1.0 - 8.75 / 15.0)).abs() < 1e-12);
    assert!((mass.motor_mass_kg(2.0) - 0.03).abs() < 1e-15);
}

#[test]
fn triangle_by_hand() {
    // 0 → 10 N at 1 s → 0 at 2 s: 10 N·s. Crossings of 0.5 N at 0.05 s and 1.95 s; the
    // window holds 10 − 2·(½·0.05·0.5) = 9.975 N·s over 1.9 s.
    let motor = motor_from(&[(0.0, 0.0), (1.0, 10.0), (2.0, 0.0)], 0.01, 0.03);
    let stats = MotorStatistics::of(&motor);
    assert_eq!(stats.total_impulse_ns, 10.0);
    assert!((stats.burn_time_s - 1.9).abs() < 1e-12);
    assert!((stats.average_thrust_n - 9.975 / 1.9).abs() < 1e-12);
    let linear = LinearThrust::new(&motor);
    // Mid-burn: 5 N·s delivered, half the propellant.
    assert_eq!(linear.impulse_ns(1.0), 5.0);
    assert!((propellant_mass_kg(&linear, 0.01, 1.0) - 0.005).abs() < 1e-15);
    // Through three points the quartic is the same two lines? No: a polynomial fit of a
    // triangle is smooth; its impulse error is what the report says.
    let quartic = AnyThrust::new(&motor, ModelKind::Polynomial { degree: 2 }).unwrap();
    let report = FitReport::new(&motor, &quartic);
    assert_eq!(report.degree, Some(2));
    // Three points, degree 2: the parabola through them exactly, 40/3 N·s.
    assert!(
        (report.total_impulse_ns - 40.0 / 3.0).abs() < 1e-9,
        "{report:?}"
    );
    assert!(report.rms_error_n < 1e-9);
}

/// The motors of the full corpus when it is there, else of the committed sample.
fn corpus_motors() -> Vec<(String, Motor)> {
    let root = thrust_testdata::full_corpus("models").unwrap_or_else(thrust_testdata::sample_dir);
    thrust_testdata::motors_in(&root)
}

#[test]
fn estes_a8_and_c6_under_every_model() {
    let root = thrust_testdata::sample_dir();
    for (file, trapezoid) in [("eng/Estes_A8.eng", 2.3202), ("eng/Estes_C6_1.eng", 8.8172)] {
        let bytes = std::fs::read(root.join(file)).unwrap();
        let motor = thrust_parser::read_motors(&bytes, SourceFormat::Eng)
            .unwrap()
            .remove(0)
            .value;
        for kind in KINDS {
            let model = AnyThrust::new(&motor, kind).unwrap();
            let report = FitReport::new(&motor, &model);
            assert!((report.trapezoid_impulse_ns - trapezoid).abs() < 1e-4);
            // Exact for linear; the spline within its 1 % per segment; the quartic, a sharp
            // A8 peak it cannot follow, within 10 %.
            let limit = match kind {
                ModelKind::Linear => 1e-12,
                ModelKind::Spline => 0.01,
                _ => 0.10,
            };
            assert!(
                report.impulse_error_percent.abs() / 100.0 <= limit,
                "{file} {kind:?}: {report:?}"
            );
            if kind != ModelKind::Linear {
                assert!(
                    report.impulse_error_ns != 0.0,
                    "a smooth model is not the trapezoid sum"
                );
            }
            let mass = MassModel::new(&motor, &model, MassSource::Impulse).unwrap();
            assert_eq!(
                mass.motor_mass_kg(motor.burn_end_s()),
                motor.burnout_mass_kg()
            );
        }
    }
}

#[test]
fn every_corpus_motor_spline_within_two_percent_and_quartic_reported() {
    let motors = corpus_motors();
    // The full corpus holds 5,047 motors; the sample 300 files, two of them 889-motor files.
    assert!(motors.len() > 1500, "{} motors", motors.len());
    let mut spline_within = 0;
    let mut quartic_errors: Vec<f64> = Vec::new();
    for (name, motor) in &motors {
        let trapezoid = LinearThrust::new(motor).total_impulse_ns();
        let spline = SplineThrust::new(motor).total_impulse_ns();
        if (spline - trapezoid).abs() <= 0.02 * trapezoid {
            spline_within += 1;
        }
        let quartic = AnyThrust::new(motor, ModelKind::Polynomial { degree: 4 })
            .unwrap_or_else(|e| panic!("{name} {}: {e}", motor.designation));
        let report = FitReport::new(motor, &quartic);
        assert!(report.impulse_error_percent.is_finite(), "{name}");
        quartic_errors.push(report.impulse_error_percent.abs());
    }
    let share = f64::from(spline_within) / motors.len() as f64;
    assert!(share >= 0.99, "spline within 2 %: {share}");
    quartic_errors.sort_by(f64::total_cmp);
    let at = |q: f64| quartic_errors[((quartic_errors.len() - 1) as f64 * q) as usize];
    println!(
        "{} motors; spline within 2 %: {:.2} %; quartic |impulse error| %: median {:.3}, p90 {:.3}, p99 {:.3}, max {:.3}",
        motors.len(),
        100.0 * share,
        at(0.5),
        at(0.9),
        at(0.99),
        at(1.0)
    );
}

/// Random valid curves: 2–40 points, increasing times (some equal: steps), thrusts ≥ 0.
fn curves() -> impl Strategy<Value = Vec<(f64, f64)>> {
    prop::collection::vec(
        (0.0f64..0.5, 0.0f64..2000.0, prop::bool::weighted(0.1)),
        1..40,
    )
    .prop_map(|raw| {
        let mut t = 0.0;
        let mut points = vec![(0.0, 0.0)];
        for (dt, f, step) in raw {
            if !step {
                t += dt + 1e-3;
            }
            points.push((t, f));
        }
        // Runs of equal times keep first and last, as the parser does.
        let mut kept: Vec<(f64, f64)> = Vec::new();
        for p in points {
            let n = kept.len();
            if n >= 2 && kept[n - 1].0 == p.0 && kept[n - 2].0 == p.0 {
                kept[n - 1] = p;
            } else if n >= 1 && kept[n - 1] == p {
            } else {
                kept.push(p);
            }
        }
        kept
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn every_model_obeys_the_invariants(points in curves()) {
        let impulse: f64 = points.windows(2).map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0)).sum();
        prop_assume!(points.len() >= 2 && impulse > 0.0); // what the parser accepts
        let motor = motor_from(&points, 0.05, 0.1);
        let end = motor.burn_end_s();
        let trapezoid: f64 = points.windows(2).map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0)).sum();
        for kind in KINDS {
            let model = AnyThrust::new(&motor, kind).unwrap();
            prop_assert_eq!(model.thrust_n(-1e-9), 0.0);
            prop_assert_eq!(model.thrust_n(end * (1.0 + 1e-9) + 1e-12), 0.0);
            let mass = MassModel::new(&motor, &model, MassSource::Impulse).unwrap();
            let mut previous = f64::INFINITY;
            for k in 0..=500 {
                let t = end * f64::from(k) / 500.0;
                prop_assert!(model.thrust_n(t) >= 0.0, "{kind:?} at {t}");
                let m = mass.propellant_mass_kg(t);
                prop_assert!(m <= previous + 1e-15, "{kind:?}: mass rises at {t}");
                previous = m;
            }
            prop_assert_eq!(mass.propellant_mass_kg(end), 0.0);
            if kind != (ModelKind::Polynomial { degree: 4 }) {
                for (i, &(t, f)) in points.iter().enumerate() {
                    // At a step the first value is the left limit; the later one holds.
                    let step_start = points.get(i + 1).is_some_and(|n| n.0 == t);
                    if !step_start {
                        prop_assert!((model.thrust_n(t) - f).abs() <= 1e-9 * f.max(1.0), "{kind:?} misses ({t}, {f})");
                    }
                }
            }
        }
        let linear = LinearThrust::new(&motor).total_impulse_ns();
        prop_assert!((linear - trapezoid).abs() <= 1e-12 * trapezoid);
    }
}
