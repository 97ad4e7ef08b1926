//! Statistics of real motors against values computed here independently: a trapezoid sum
//! over the numbers as they stand in the file, with its own minimal reading of the lines.

use thrust_interp::{MotorStatistics, designation_warning};
use thrust_parser::{Motor, SourceFormat, read_motors};

fn corpus_file(name: &str) -> Vec<u8> {
    thrust_testdata::sample_file(name)
}

fn motor(name: &str) -> Motor {
    let format = SourceFormat::from_path(name).unwrap();
    read_motors(&corpus_file(name), format)
        .unwrap()
        .remove(0)
        .value
}

/// Time/thrust pairs of a single-motor `.eng` file: every line of exactly two numbers.
fn eng_pairs(name: &str) -> Vec<(f64, f64)> {
    String::from_utf8_lossy(&corpus_file(name))
        .lines()
        .filter_map(|line| {
            let fields: Vec<f64> = line
                .split_whitespace()
                .map(|f| f.parse::<f64>())
                .collect::<Result<_, _>>()
                .ok()?;
            (fields.len() == 2).then(|| (fields[0], fields[1]))
        })
        .collect()
}

/// Time/thrust pairs of a `.rse` file: the t="..." and f="..." of each eng-data tag.
fn rse_pairs(name: &str) -> Vec<(f64, f64)> {
    let text = String::from_utf8_lossy(&corpus_file(name)).into_owned();
    let value = |tag: &str, key: &str| -> f64 {
        let start = tag.find(&format!(" {key}=\"")).unwrap() + key.len() + 3;
        let end = start + tag[start..].find('"').unwrap();
        tag[start..end].parse().unwrap()
    };
    text.split("<eng-data")
        .skip(1)
        .map(|tag| (value(tag, "t"), value(tag, "f")))
        .collect()
}

/// Trapezoids in file order, from an implicit (0, 0) when the file starts later.
fn trapezoid(mut pairs: Vec<(f64, f64)>) -> f64 {
    if pairs[0].0 > 0.0 {
        pairs.insert(0, (0.0, 0.0));
    }
    pairs
        .windows(2)
        .map(|w| 0.5 * (w[0].1 + w[1].1) * (w[1].0 - w[0].0))
        .sum()
}

#[test]
fn total_impulse_and_class_of_reference_motors() {
    // (file, impulse to 4 decimals as stated for these curves, class)
    for (file, impulse_ns, class) in [
        ("eng/Estes_A8.eng", 2.3202, "A"),
        ("eng/Estes_C6_1.eng", 8.8172, "C"),
        ("eng/AeroTech_L850.eng", 3694.98, "L"),
        ("eng/Cesaroni_M1670.eng", 6026.35, "M"),
    ] {
        let stats = MotorStatistics::of(&motor(file));
        let hand = trapezoid(eng_pairs(file));
        assert!(
            (stats.total_impulse_ns - hand).abs() < 1e-9 * hand,
            "{file}: {stats:?} vs {hand}"
        );
        assert!(
            (stats.total_impulse_ns - impulse_ns).abs() < 5e-5 * impulse_ns,
            "{file}: {stats:?}"
        );
        assert_eq!(stats.impulse_class.to_string(), class, "{file}");
    }
}

#[test]
fn a8_burn_time_and_average_by_the_five_percent_rule() {
    let a8 = motor("eng/Estes_A8.eng");
    let stats = MotorStatistics::of(&a8);
    assert!((stats.burn_time_s - 0.663).abs() < 5e-4, "{stats:?}");
    let file_peak = eng_pairs("eng/Estes_A8.eng")
        .iter()
        .map(|p| p.1)
        .fold(0.0, f64::max);
    assert_eq!(stats.peak_thrust_n, file_peak);
    let window = stats.burn_stop_s - stats.burn_start_s;
    // Outside the window thrust stays under 5 % of peak, which bounds the impulse left out.
    let outside_ns = stats.total_impulse_ns - stats.average_thrust_n * window;
    let outside_limit = 0.05 * file_peak * (a8.burn_end_s() - window);
    assert!(
        outside_ns > 0.0 && outside_ns < outside_limit,
        "{outside_ns} vs {outside_limit}"
    );
    // Isp = I / (m_p g0) with m_p = 0.0033 kg.
    assert!((stats.isp_s.unwrap() - stats.total_impulse_ns / (0.0033 * 9.80665)).abs() < 1e-12);
}

#[test]
fn equal_time_steps_keep_their_impulse() {
    let g101 = MotorStatistics::of(&motor("eng/AeroTech_G101.eng"));
    let hand = trapezoid(eng_pairs("eng/AeroTech_G101.eng"));
    assert!(
        (g101.total_impulse_ns - hand).abs() < 1e-9 * hand,
        "{g101:?} vs {hand}"
    );
    let k1200 = MotorStatistics::of(&motor("rse/Cesaroni_K1200.rse"));
    let hand = trapezoid(rse_pairs("rse/Cesaroni_K1200.rse"));
    assert!(
        (k1200.total_impulse_ns - hand).abs() < 1e-9 * hand,
        "{k1200:?} vs {hand}"
    );
    assert_eq!(k1200.impulse_class.to_string(), "K");
}

#[test]
fn designation_check_warns_only_far_outside_the_letter() {
    // The Estes C6-0: 10.02 N·s is a D by a hair, inside 5 % of C's upper bound.
    let c6_0 = motor("eng/Estes_C6.eng");
    let stats = MotorStatistics::of(&c6_0);
    assert_eq!(stats.impulse_class.to_string(), "D");
    assert!((stats.total_impulse_ns - 10.02).abs() < 0.01, "{stats:?}");
    assert_eq!(designation_warning(&c6_0, &stats), None);
    // The same curve relabelled G (80–160 N·s) is far outside.
    let mut relabelled = c6_0.clone();
    relabelled.designation = "G6".into();
    let warning = designation_warning(&relabelled, &stats).unwrap();
    assert!(warning.message.contains("class G"), "{}", warning.message);
    // 300 N·s called G: an H by the numbers, 87.5 % above G's upper bound.
    let mut big = c6_0;
    big.designation = "G300".into();
    for point in &mut big.points {
        point.thrust_n *= 300.0 / stats.total_impulse_ns;
    }
    let stats = MotorStatistics::of(&big);
    assert_eq!(stats.impulse_class.to_string(), "H");
    assert!(designation_warning(&big, &stats).is_some());
}
