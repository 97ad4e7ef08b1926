//! Finding motors by name: `C6-5`, `C6`, `Estes C6-5`, case-insensitive.

use crate::build::split_designation_delay;
use crate::motor::Motor;

/// The delay a name asked for (`C6-5` → 5 s, `K1000T-P` → plugged).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SelectedDelay {
    /// A delay in seconds.
    Seconds(f64),
    /// The plugged version.
    Plugged,
}

/// The motor a name resolved to.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Found {
    /// Index into the slice that was searched.
    pub index: usize,
    /// The delay named, if any (checked against the motor's delays).
    pub delay: Option<SelectedDelay>,
}

/// Why a name did not resolve to exactly one motor.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LookupError {
    /// No motor has that name.
    #[error("no motor named \"{query}\"{}", suggestion_text(.suggestions))]
    NotFound {
        /// The name asked for.
        query: String,
        /// Names that come close.
        suggestions: Vec<String>,
    },
    /// Several different motors have that name.
    #[error("\"{query}\" matches {} motors: {}; add the manufacturer or use a file path", .candidates.len(), .candidates.join(", "))]
    Ambiguous {
        /// The name asked for.
        query: String,
        /// `Manufacturer Designation` of each.
        candidates: Vec<String>,
    },
    /// The motor exists but not with that delay.
    #[error("{motor} has no delay \"{delay}\"; it comes with: {available}")]
    NoSuchDelay {
        /// The motor found.
        motor: String,
        /// The delay asked for.
        delay: String,
        /// Its delays, as text.
        available: String,
    },
}

fn suggestion_text(suggestions: &[String]) -> String {
    if suggestions.is_empty() {
        String::new()
    } else {
        format!("; did you mean {}?", suggestions.join(", "))
    }
}

fn squash(text: &str) -> String {
    text.chars()
        .filter(char::is_ascii_alphanumeric)
        .map(|c| c.to_ascii_lowercase())
        .collect()
}

/// Spellings seen in real files for the same maker (`AT`, `Aerotech`, `RCS/Aerotech`, ...).
const ALIASES: &[(&str, &[&str])] = &[
    (
        "aerotech",
        &[
            "a",
            "at",
            "aero",
            "aerotech",
            "atrcs",
            "rcsaerotech",
            "atrms",
            "rcs",
            "aerotechrcs",
        ],
    ),
    (
        "cesaroni",
        &[
            "cti",
            "cesaroni",
            "cesaronitechnology",
            "cesaronitechnologyinc",
        ],
    ),
    ("estes", &["e", "es", "estes", "estesindustries"]),
    ("quest", &["q", "qu", "quest", "questaerospace"]),
    ("apogee", &["ap", "apogee", "apogeecomponents"]),
    ("animalmotorworks", &["amw", "animal", "animalmotorworks"]),
    ("loki", &["loki", "lr", "lokiresearch"]),
    ("contrail", &["contrail", "contrailrockets", "cr"]),
    ("kosdon", &["kosdon", "kosdonbyaerotech", "ktr"]),
    ("hypertek", &["hypertek", "ht", "hyp"]),
];

/// The manufacturer's canonical squashed name, through the alias table.
fn canonical_manufacturer(name: &str) -> String {
    let squashed = squash(name);
    ALIASES
        .iter()
        .find(|(_, spellings)| spellings.contains(&squashed.as_str()))
        .map_or(squashed, |(canonical, _)| (*canonical).to_string())
}

/// True when a manufacturer name written by a user means the one in a file: same maker by
/// the alias table, or one spelling starts the other (`Cesaroni` and `Cesaroni_Technology`).
///
/// ```
/// use thrust_parser::manufacturer_matches;
/// assert!(manufacturer_matches("aerotech", "AT"));
/// assert!(manufacturer_matches("Estes", "Estes "));
/// assert!(!manufacturer_matches("Estes", "CTI"));
/// ```
pub fn manufacturer_matches(asked: &str, in_file: &str) -> bool {
    let (asked, in_file) = (
        canonical_manufacturer(asked),
        canonical_manufacturer(in_file),
    );
    if asked.is_empty() || in_file.is_empty() {
        return false;
    }
    asked == in_file
        || (asked.len() >= 3 && in_file.starts_with(&asked))
        || (in_file.len() >= 3 && asked.starts_with(&in_file))
}

fn same_motor(a: &Motor, b: &Motor) -> bool {
    canonical_manufacturer(&a.manufacturer) == canonical_manufacturer(&b.manufacturer)
        && a.designation.eq_ignore_ascii_case(&b.designation)
        && a.points.len() == b.points.len()
        && a.points.iter().zip(&b.points).all(|(p, q)| {
            (p.time_s - q.time_s).abs() <= 1e-9
                && (p.thrust_n - q.thrust_n).abs() <= 1e-9 * p.thrust_n.abs().max(1.0)
        })
}

fn label(motor: &Motor) -> String {
    format!("{} {}", motor.manufacturer.trim(), motor.designation)
}

/// Finds the one motor a name means: an optional manufacturer in front (`Estes C6-5`), then
/// a designation or common name (`C6`, `L850W`, `L850`), with or without a delay (`-5`,
/// `-P`), which must be one the motor has. Case does not matter. Exact copies of one motor
/// (the same curve in two files) count once; the first is returned.
///
/// ```
/// use thrust_parser::{find_motor, read_eng, SelectedDelay};
/// let text = "C6 18 70 0-3-5-7 0.0108 0.0231 Estes\n0.1 14\n1.8 0\n;\n\
///             C6 18 70 3 0.0108 0.0231 Quest\n0.2 12\n1.7 0\n";
/// let motors: Vec<_> = read_eng(text)?.into_iter().map(|p| p.value).collect();
/// let found = find_motor(&motors, "estes c6-5")?;
/// assert_eq!((found.index, found.delay), (0, Some(SelectedDelay::Seconds(5.0))));
/// assert!(find_motor(&motors, "C6").is_err()); // two makers
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn find_motor(motors: &[Motor], query: &str) -> Result<Found, LookupError> {
    let trimmed = query.trim();
    let (manufacturer, name) = match trimmed.rsplit_once(char::is_whitespace) {
        Some((maker, name)) => (Some(maker.trim()), name),
        None => (None, trimmed),
    };
    let by_maker: Vec<usize> = (0..motors.len())
        .filter(|&i| manufacturer.is_none_or(|m| manufacturer_matches(m, &motors[i].manufacturer)))
        .collect();
    let matching = |name: &str, field: fn(&Motor) -> &str| -> Vec<usize> {
        by_maker
            .iter()
            .copied()
            .filter(|&i| field(&motors[i]).eq_ignore_ascii_case(name))
            .collect()
    };
    fn designation(motor: &Motor) -> &str {
        &motor.designation
    }
    fn common(motor: &Motor) -> &str {
        &motor.common_name
    }
    let mut delay_token = None;
    let mut hits = matching(name, designation);
    if hits.is_empty() {
        hits = matching(name, common);
    }
    if hits.is_empty()
        && let (base, Some(token)) = split_designation_delay(name)
    {
        delay_token = Some(token);
        hits = matching(base, designation);
        if hits.is_empty() {
            hits = matching(base, common);
        }
    }
    let mut distinct: Vec<usize> = Vec::new();
    for index in hits {
        if !distinct
            .iter()
            .any(|&d| same_motor(&motors[d], &motors[index]))
        {
            distinct.push(index);
        }
    }
    let index = match distinct.as_slice() {
        [] => {
            let prefix = squash(name).chars().take(2).collect::<String>();
            let mut suggestions: Vec<String> = by_maker
                .iter()
                .map(|&i| label(&motors[i]))
                .filter(|l| squash(l.rsplit(' ').next().unwrap_or("")).starts_with(&prefix))
                .collect();
            suggestions.sort();
            suggestions.dedup();
            suggestions.truncate(6);
            return Err(LookupError::NotFound {
                query: trimmed.into(),
                suggestions,
            });
        }
        [one] => *one,
        many => {
            let mut candidates: Vec<String> = many.iter().map(|&i| label(&motors[i])).collect();
            candidates.sort();
            return Err(LookupError::Ambiguous {
                query: trimmed.into(),
                candidates,
            });
        }
    };
    let delay = match delay_token {
        None => None,
        Some(token) => Some(check_delay(&motors[index], token)?),
    };
    Ok(Found { index, delay })
}

fn check_delay(motor: &Motor, token: &str) -> Result<SelectedDelay, LookupError> {
    let delays = &motor.delays;
    let selected = if token.eq_ignore_ascii_case("p") {
        delays.plugged.then_some(SelectedDelay::Plugged)
    } else {
        token
            .parse::<f64>()
            .ok()
            .filter(|s| delays.seconds.iter().any(|d| (d - s).abs() < 1e-9))
            .map(SelectedDelay::Seconds)
    };
    selected.ok_or_else(|| {
        let available = delays.listed("P");
        LookupError::NoSuchDelay {
            motor: label(motor),
            delay: token.into(),
            available: if available.is_empty() {
                "no delays".into()
            } else {
                available
            },
        }
    })
}
