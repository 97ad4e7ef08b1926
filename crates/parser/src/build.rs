//! From fields as read (file units, positions) to a validated, normalised [`Motor`].
//!
//! Both readers end here, so `.eng` and `.rse` follow one set of rules.

use crate::error::{Error, ErrorKind, Result, Span, Warning, WarningKind};
use crate::limits::{
    MAX_DIMENSION_MM, MAX_MOTOR_MASS_KG, MAX_NAME_CHARS, MAX_POINTS_PER_MOTOR, MAX_THRUST_N,
    MAX_TIME_S,
};
use crate::motor::{CurvePoint, Delays, Motor, MotorType, SourceFormat};

/// How a reader treats what the rules would otherwise refuse; the default is the rules.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ReadOptions {
    /// Negative thrusts (a static fire's load-cell drift) read as zero, with a
    /// `curve_modified` note giving the impulse change, instead of an error.
    pub clamp_negative: bool,
}

/// A number read from a file with its position.
#[derive(Debug, Clone, Copy)]
pub(crate) struct At<T> {
    pub value: T,
    /// `None` for values that came from somewhere other than the file (command-line flags).
    pub span: Option<Span>,
}

/// A curve point as read, in SI units, with its position.
#[derive(Debug, Clone, Copy)]
pub(crate) struct RawPoint {
    pub point: CurvePoint,
    /// Where the point (its time) is.
    pub span: Span,
    /// Where its thrust is.
    pub thrust_span: Span,
}

/// Everything a reader found for one motor, before validation.
pub(crate) struct RawMotor {
    pub designation: At<String>,
    pub manufacturer: String,
    pub diameter_mm: At<f64>,
    pub length_mm: At<f64>,
    pub delays: Delays,
    pub propellant_kg: At<f64>,
    pub total_kg: At<f64>,
    pub points: Vec<RawPoint>,
    pub comments: String,
    pub motor_type: MotorType,
    pub source_format: SourceFormat,
    /// Negative thrusts read as zero (with a note) instead of refused.
    pub clamp_negative: bool,
}

/// Densest plausible loaded motor, kg/m³ (lead is 11,340; real motors are 1,000–2,500).
const MAX_DENSITY_KG_M3: f64 = 20_000.0;

impl RawMotor {
    /// Validates and normalises; fix-ups are appended to `warnings`.
    pub fn build(self, warnings: &mut Vec<Warning>) -> Result<Motor> {
        // A name longer than this is no name, and would not fit a `.eng` header line.
        for (what, text) in [
            (
                "characters in the designation",
                self.designation.value.as_str(),
            ),
            ("characters in the manufacturer", self.manufacturer.as_str()),
        ] {
            if text.chars().count() > MAX_NAME_CHARS {
                return Err(Error::new(
                    ErrorKind::TooLarge {
                        what,
                        limit: MAX_NAME_CHARS,
                    },
                    self.designation.span,
                ));
            }
        }
        check_range(
            "diameter",
            self.diameter_mm,
            MAX_DIMENSION_MM,
            "millimetres",
            warnings,
        )?;
        check_range(
            "length",
            self.length_mm,
            MAX_DIMENSION_MM,
            "millimetres",
            warnings,
        )?;
        check_range(
            "propellant mass",
            self.propellant_kg,
            MAX_MOTOR_MASS_KG,
            "kilograms",
            warnings,
        )?;
        check_range(
            "total mass",
            self.total_kg,
            MAX_MOTOR_MASS_KG,
            "kilograms",
            warnings,
        )?;
        if self.propellant_kg.value > self.total_kg.value {
            return Err(Error::new(
                ErrorKind::PropellantAboveTotal {
                    propellant_kg: self.propellant_kg.value,
                    total_kg: self.total_kg.value,
                },
                self.propellant_kg.span,
            ));
        }
        let volume_m3 = std::f64::consts::FRAC_PI_4
            * (self.diameter_mm.value / 1000.0).powi(2)
            * (self.length_mm.value / 1000.0);
        // Below 1 kg a dense motor is a placeholder casing (`Dart 1 1 ...`), not grams typed in.
        if volume_m3 > 0.0
            && self.total_kg.value > 1.0
            && self.total_kg.value / volume_m3 > MAX_DENSITY_KG_M3
        {
            return Err(Error::new(
                ErrorKind::OutOfRange {
                    field: "total mass",
                    value: self.total_kg.value,
                    reason: format!(
                        "{} kg in a {} x {} mm casing is denser than lead; masses are in \
                         kilograms (grams typed in?)",
                        self.total_kg.value, self.diameter_mm.value, self.length_mm.value
                    ),
                },
                self.total_kg.span,
            ));
        }
        let (designation, delay_in_name) = split_designation_delay(&self.designation.value);
        let mut delays = self.delays;
        if delays.is_empty()
            && let Some(token) = delay_in_name
        {
            let (from_name, _) = crate::delays::parse_delays(token, None);
            if !from_name.is_empty() {
                warnings.push(Warning::new(
                    WarningKind::DelayFromDesignation,
                    self.designation.span,
                    format!(
                        "no delays listed; the delay \"{token}\" of designation \"{}\" was used",
                        self.designation.value
                    ),
                ));
                delays = from_name;
            }
        }
        let mut points = self.points;
        if self.clamp_negative {
            clamp_negative_thrusts(&mut points, warnings);
        }
        let points = normalise_curve(points, designation, self.designation.span, warnings)?;
        warnings.sort_by_key(|w| w.span.map_or((u32::MAX, 0), |s| (s.line, s.column)));
        Ok(Motor {
            designation: designation.to_string(),
            common_name: common_name(designation),
            manufacturer: self.manufacturer,
            diameter_m: self.diameter_mm.value / 1000.0,
            length_m: self.length_mm.value / 1000.0,
            delays,
            propellant_mass_kg: self.propellant_kg.value,
            total_mass_kg: self.total_kg.value,
            points,
            comments: tidy_comments(&self.comments),
            motor_type: self.motor_type,
            source_format: self.source_format,
        })
    }
}

/// Refuses a value outside 0..=`max` (in `unit`) and warns about a zero.
fn check_range(
    field: &'static str,
    value: At<f64>,
    max: f64,
    unit: &str,
    warnings: &mut Vec<Warning>,
) -> Result<()> {
    if value.value < 0.0 || value.value > max {
        return Err(Error::new(
            ErrorKind::OutOfRange {
                field,
                value: value.value,
                reason: format!("a {field} in {unit} lies between 0 and {max}"),
            },
            value.span,
        ));
    }
    if value.value == 0.0 {
        warnings.push(Warning::new(
            WarningKind::ZeroValue,
            value.span,
            format!("{field} is 0"),
        ));
    }
    Ok(())
}

/// Comment text with `\n` line ends, no trailing spaces and no blank lines at either end.
fn tidy_comments(text: &str) -> String {
    let lines: Vec<&str> = text.lines().map(str::trim_end).collect();
    lines.join("\n").trim_matches('\n').to_string()
}

/// Splits a trailing delay (`-4`, `-P`) off a designation: `B4-4` → (`B4`, `4`).
///
/// ```
/// use thrust_parser::split_designation_delay;
/// assert_eq!(split_designation_delay("K1000T-P"), ("K1000T", Some("P")));
/// assert_eq!(split_designation_delay("M1670-BS"), ("M1670-BS", None));
/// assert_eq!(split_designation_delay("H120-14A"), ("H120-14A", None));
/// assert_eq!(split_designation_delay("A-1-2"), ("A", Some("2")));
/// ```
pub fn split_designation_delay(designation: &str) -> (&str, Option<&str>) {
    // Repeated, so that reading a written designation never strips again (`A-1-2` → `A`).
    let mut base = designation;
    let mut delay = None;
    while let Some((head, tail)) = base.rsplit_once('-') {
        let is_delay = tail.eq_ignore_ascii_case("p")
            || (!tail.is_empty() && tail.bytes().all(|b| b.is_ascii_digit()));
        if !is_delay || head.is_empty() {
            break;
        }
        delay = delay.or(Some(tail));
        base = head;
    }
    (base, delay)
}

/// The common name of a designation: class letter and average thrust, after an optional
/// leading total impulse (`1281-K360-WH-13A` → `K360`, `L850W` → `L850`, `C3.4` → `C3.4`);
/// a designation without that shape is returned without whitespace (`1/2A3T`).
///
/// ```
/// use thrust_parser::common_name;
/// assert_eq!(common_name("1281-K360-WH-13A"), "K360");
/// assert_eq!(common_name("A10T"), "A10");
/// assert_eq!(common_name("1/2A3T"), "1/2A3T");
/// ```
pub fn common_name(designation: &str) -> String {
    let mut rest = designation;
    if let Some((lead, tail)) = rest.split_once('-')
        && !lead.is_empty()
        && lead.bytes().all(|b| b.is_ascii_digit())
    {
        rest = tail;
    }
    let bytes = rest.as_bytes();
    if bytes.first().is_some_and(u8::is_ascii_uppercase) {
        let digits = bytes[1..].iter().take_while(|b| b.is_ascii_digit()).count();
        if digits > 0 {
            let mut end = 1 + digits;
            if bytes.get(end) == Some(&b'.') {
                let decimals = bytes[end + 1..]
                    .iter()
                    .take_while(|b| b.is_ascii_digit())
                    .count();
                if decimals > 0 {
                    end += 1 + decimals;
                }
            }
            return rest[..end].to_string();
        }
    }
    designation.split_whitespace().collect()
}

fn point_span(points: &[RawPoint], index: usize, fallback: Option<Span>) -> Option<Span> {
    points.get(index).map(|p| p.span).or(fallback)
}

/// Negative thrusts (a load cell's drift) read as zero, with one `curve_modified` note at the
/// first giving how many, the lowest and the impulse they took off (by the trapezoids they
/// bound).
fn clamp_negative_thrusts(points: &mut [RawPoint], warnings: &mut Vec<Warning>) {
    let as_read: Vec<f64> = points.iter().map(|p| p.point.thrust_n).collect();
    let negative: Vec<usize> = (0..points.len()).filter(|&i| as_read[i] < 0.0).collect();
    let (Some(&first), Some(lowest)) = (
        negative.first(),
        negative.iter().map(|&i| as_read[i]).reduce(f64::min),
    ) else {
        return;
    };
    for &i in &negative {
        points[i].point.thrust_n = 0.0;
    }
    let lost: f64 = (1..points.len())
        .map(|i| {
            let dt = points[i].point.time_s - points[i - 1].point.time_s;
            0.5 * dt
                * ((points[i - 1].point.thrust_n + points[i].point.thrust_n)
                    - (as_read[i - 1] + as_read[i]))
        })
        .sum();
    warnings.push(Warning::new(
        WarningKind::CurveModified,
        Some(points[first].thrust_span),
        format!(
            "{} negative thrusts (down to {lowest} N) read as 0: impulse {lost:+.3} N·s",
            negative.len()
        ),
    ));
}

/// Applies the curve conventions: reject negatives, sort (stable), drop exact duplicates,
/// keep equal times as a step (first and last of a run), put (0, 0) first when the curve
/// starts later, warn about a missing final zero and zero thrust inside the burn.
fn normalise_curve(
    mut points: Vec<RawPoint>,
    designation: &str,
    header: Option<Span>,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<CurvePoint>> {
    if points.len() > MAX_POINTS_PER_MOTOR {
        return Err(Error::new(
            ErrorKind::TooLarge {
                what: "points in one motor",
                limit: MAX_POINTS_PER_MOTOR,
            },
            header,
        ));
    }
    for raw in &points {
        let CurvePoint {
            time_s, thrust_n, ..
        } = raw.point;
        if time_s < 0.0 {
            return Err(Error::new(
                ErrorKind::Negative {
                    field: "time",
                    value: time_s,
                },
                Some(raw.span),
            ));
        }
        if thrust_n < 0.0 {
            return Err(Error::new(
                ErrorKind::Negative {
                    field: "thrust",
                    value: thrust_n,
                },
                Some(raw.thrust_span),
            ));
        }
        if time_s > MAX_TIME_S || thrust_n > MAX_THRUST_N {
            let (field, value, limit, span) = if time_s > MAX_TIME_S {
                ("time", time_s, MAX_TIME_S, raw.span)
            } else {
                ("thrust", thrust_n, MAX_THRUST_N, raw.thrust_span)
            };
            return Err(Error::new(
                ErrorKind::OutOfRange {
                    field,
                    value,
                    reason: format!("{field} above {limit} is not a motor's"),
                },
                Some(span),
            ));
        }
    }
    if let Some(index) = points
        .windows(2)
        .position(|w| w[1].point.time_s < w[0].point.time_s)
    {
        warnings.push(Warning::new(
            WarningKind::Sorted,
            point_span(&points, index + 1, header),
            format!(
                "time {} comes after {}; the points were sorted by time",
                points[index + 1].point.time_s,
                points[index].point.time_s
            ),
        ));
        points.sort_by(|a, b| a.point.time_s.total_cmp(&b.point.time_s));
    }
    // Most curves have strictly increasing times: nothing to drop or keep as a step.
    let strictly_increasing = points
        .windows(2)
        .all(|w| w[1].point.time_s > w[0].point.time_s);
    let kept: Vec<RawPoint> = if strictly_increasing {
        points
    } else {
        collapse_equal_times(points, warnings)
    };
    finish_curve(kept, designation, header, warnings)
}

/// Drops exact duplicates and keeps the first and last thrust of each run of equal times.
fn collapse_equal_times(points: Vec<RawPoint>, warnings: &mut Vec<Warning>) -> Vec<RawPoint> {
    let mut kept: Vec<RawPoint> = Vec::with_capacity(points.len() + 1);
    // Index in `kept` where the current run of equal times starts.
    let mut run_start = 0;
    for raw in points {
        let Some(last) = kept.last().copied() else {
            kept.push(raw);
            continue;
        };
        if raw.point.time_s != last.point.time_s {
            run_start = kept.len();
            kept.push(raw);
            continue;
        }
        if raw.point.thrust_n == last.point.thrust_n {
            warnings.push(Warning::new(
                WarningKind::DuplicatePoint,
                Some(raw.span),
                format!(
                    "duplicate point ({}, {}) was dropped",
                    raw.point.time_s, raw.point.thrust_n
                ),
            ));
            continue;
        }
        if kept.len() - run_start >= 2 {
            warnings.push(Warning::new(
                WarningKind::StepPointsDropped,
                Some(last.span),
                format!(
                    "a third thrust at time {}: only the first and last of the run are kept",
                    raw.point.time_s
                ),
            ));
            kept.pop();
            // Back to the run's first value: no step at all, one point.
            if kept[run_start].point.thrust_n == raw.point.thrust_n {
                continue;
            }
        } else {
            warnings.push(Warning::new(
                WarningKind::StepInCurve,
                Some(raw.span),
                format!(
                    "two thrusts at time {} ({} and {}): kept as a step, the later one holds",
                    raw.point.time_s, last.point.thrust_n, raw.point.thrust_n
                ),
            ));
        }
        kept.push(raw);
    }
    kept
}

/// Puts (0, 0) first when needed, checks the point count and impulse, warns about the end.
fn finish_curve(
    mut kept: Vec<RawPoint>,
    designation: &str,
    header: Option<Span>,
    warnings: &mut Vec<Warning>,
) -> Result<Vec<CurvePoint>> {
    if let Some(first) = kept.first().copied()
        && first.point.time_s > 0.0
    {
        warnings.push(Warning::new(
            WarningKind::InsertedZeroPoint,
            Some(first.span),
            format!(
                "the curve starts at {} s; a (0, 0) point was put first",
                first.point.time_s
            ),
        ));
        let zero = CurvePoint {
            time_s: 0.0,
            thrust_n: 0.0,
            propellant_mass_kg: first.point.propellant_mass_kg,
            cg_m: first.point.cg_m,
        };
        kept.insert(
            0,
            RawPoint {
                point: zero,
                ..first
            },
        );
    }
    if kept.len() < 2 {
        return Err(Error::new(
            ErrorKind::TooFewPoints {
                designation: designation.into(),
                found: kept.len(),
            },
            header,
        ));
    }
    let impulse_ns: f64 = kept
        .windows(2)
        .map(|w| {
            0.5 * (w[0].point.thrust_n + w[1].point.thrust_n)
                * (w[1].point.time_s - w[0].point.time_s)
        })
        .sum();
    // Zero thrust everywhere, or all of it at one instant (a curve of no duration).
    if impulse_ns.is_nan() || impulse_ns <= 0.0 {
        return Err(Error::new(
            ErrorKind::ZeroImpulse {
                designation: designation.into(),
            },
            header,
        ));
    }
    if let Some(last) = kept.last()
        && last.point.thrust_n != 0.0
    {
        warnings.push(Warning::new(
            WarningKind::NoFinalZero,
            Some(last.span),
            format!(
                "the curve ends at {} N, not 0; thrust is taken as zero after {} s",
                last.point.thrust_n, last.point.time_s
            ),
        ));
    }
    let first_thrust = kept
        .iter()
        .position(|p| p.point.thrust_n > 0.0)
        .unwrap_or(0);
    let last_thrust = kept
        .iter()
        .rposition(|p| p.point.thrust_n > 0.0)
        .unwrap_or(0);
    if let Some(inner_zero) = kept[first_thrust..last_thrust]
        .iter()
        .find(|p| p.point.thrust_n == 0.0)
    {
        warnings.push(Warning::new(
            WarningKind::ZeroThrustInside,
            Some(inner_zero.span),
            format!(
                "thrust is zero at {} s, before the end of the burn",
                inner_zero.point.time_s
            ),
        ));
    }
    Ok(kept.into_iter().map(|raw| raw.point).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn raw(points: &[(f64, f64)]) -> Vec<RawPoint> {
        points
            .iter()
            .enumerate()
            .map(|(i, &(t, f))| RawPoint {
                point: CurvePoint::new(t, f),
                span: Span::new(u32::try_from(i).unwrap() + 2, 1),
                thrust_span: Span::new(u32::try_from(i).unwrap() + 2, 5),
            })
            .collect()
    }

    fn times_thrusts(points: &[CurvePoint]) -> Vec<(f64, f64)> {
        points.iter().map(|p| (p.time_s, p.thrust_n)).collect()
    }

    #[test]
    fn conventions_table() {
        let mut warnings = Vec::new();
        let curve = raw(&[
            (0.2, 5.0),
            (0.1, 4.0),
            (0.1, 4.0),
            (0.3, 2.0),
            (0.3, 6.0),
            (0.4, 0.0),
        ]);
        let points = normalise_curve(curve, "X1", Some(Span::new(1, 1)), &mut warnings).unwrap();
        assert_eq!(
            times_thrusts(&points),
            [
                (0.0, 0.0),
                (0.1, 4.0),
                (0.2, 5.0),
                (0.3, 2.0),
                (0.3, 6.0),
                (0.4, 0.0)
            ]
        );
        let kinds: Vec<_> = warnings.iter().map(|w| w.kind).collect();
        assert_eq!(
            kinds,
            [
                WarningKind::Sorted,
                WarningKind::DuplicatePoint,
                WarningKind::StepInCurve,
                WarningKind::InsertedZeroPoint
            ]
        );
    }

    #[test]
    fn nonzero_start_is_kept_and_missing_zero_not_appended() {
        let mut warnings = Vec::new();
        let points = normalise_curve(
            raw(&[(0.0, 3.0), (1.0, 2.0)]),
            "X1",
            Some(Span::new(1, 1)),
            &mut warnings,
        )
        .unwrap();
        assert_eq!(times_thrusts(&points), [(0.0, 3.0), (1.0, 2.0)]);
        assert_eq!(warnings[0].kind, WarningKind::NoFinalZero);
    }

    #[test]
    fn third_value_of_a_step_keeps_first_and_last() {
        let mut warnings = Vec::new();
        let curve = raw(&[(0.0, 0.0), (0.0, 1.0), (0.0, 2.0), (1.0, 0.0)]);
        let points = normalise_curve(curve, "X1", Some(Span::new(1, 1)), &mut warnings).unwrap();
        assert_eq!(times_thrusts(&points), [(0.0, 0.0), (0.0, 2.0), (1.0, 0.0)]);
    }

    #[test]
    fn a_run_that_returns_to_its_first_value_is_one_point() {
        let mut warnings = Vec::new();
        let curve = raw(&[
            (0.0, 0.0),
            (0.8, 648.0),
            (0.8, 610.0),
            (0.8, 648.0),
            (1.0, 0.0),
        ]);
        let points = normalise_curve(curve, "X1", Some(Span::new(1, 1)), &mut warnings).unwrap();
        assert_eq!(
            times_thrusts(&points),
            [(0.0, 0.0), (0.8, 648.0), (1.0, 0.0)]
        );
    }

    #[test]
    fn negatives_and_empty_curves_fail() {
        let mut w = Vec::new();
        let span = Some(Span::new(1, 1));
        assert!(normalise_curve(raw(&[(0.1, -1.0)]), "X", span, &mut w).is_err());
        assert!(normalise_curve(raw(&[(-0.1, 1.0)]), "X", span, &mut w).is_err());
        assert!(normalise_curve(raw(&[]), "X", span, &mut w).is_err());
        assert!(normalise_curve(raw(&[(0.5, 0.0)]), "X", span, &mut w).is_err());
    }
}
