//! Opt-in edits of a thrust curve as teams and peers make them (RocketPy's `burn_time` clip,
//! a curve that should start at a given time, scaled impulse or burn time), each stating what
//! it changed. The reading rules of the parser stay the default: nothing here happens unless
//! asked.

use thrust_parser::{CurvePoint, Motor};

/// What to do to a curve, in this order: shift or hold, scale, clip.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CurveEdit {
    /// Shift the curve so that its first point is at this time, s (zero thrust before).
    pub thrust_start_s: Option<f64>,
    /// Zero thrust until the first point (a step there) instead of a ramp from (0, 0).
    pub hold_until_first_point: bool,
    /// Multiply every thrust by this.
    pub impulse_factor: Option<f64>,
    /// Multiply every time by this.
    pub burn_time_factor: Option<f64>,
    /// Cut the curve at this time, s: thrust ends there, as RocketPy's `burn_time` does.
    pub clip_time_s: Option<f64>,
}

/// The trapezoid impulse of a curve, N·s.
fn impulse_ns(points: &[CurvePoint]) -> f64 {
    points
        .windows(2)
        .map(|w| 0.5 * (w[0].thrust_n + w[1].thrust_n) * (w[1].time_s - w[0].time_s))
        .sum()
}

impl CurveEdit {
    /// True when nothing is asked.
    pub fn is_empty(&self) -> bool {
        *self == CurveEdit::default()
    }

    /// The motor with its curve edited, and one sentence per edit saying what it changed
    /// (impulse and last time before and after).
    ///
    /// ```
    /// use thrust_interp::CurveEdit;
    /// let c6 = &thrust_parser::read_eng("C6 18 70 5 0.0108 0.0231 Estes\n0 0\n0.5 10\n1.5 10\n2 0\n")?[0].value;
    /// let edit = CurveEdit { clip_time_s: Some(1.0), ..Default::default() };
    /// let (clipped, notes) = edit.apply(c6).unwrap();
    /// // ½·0.5·10 + 0.5·10 = 7.5 N·s of the 15.
    /// let last = clipped.points.last().unwrap();
    /// assert_eq!((last.time_s, last.thrust_n), (1.0, 0.0));
    /// assert!(notes[0].contains("15.00 N·s to 7.50 N·s"), "{}", notes[0]);
    /// # Ok::<(), thrust_parser::Error>(())
    /// ```
    ///
    /// # Errors
    /// A factor or time that is not a positive number, or a clip before thrust starts.
    pub fn apply(&self, motor: &Motor) -> Result<(Motor, Vec<String>), String> {
        let mut motor = motor.clone();
        let mut notes = Vec::new();
        let mut note = |what: String, before: &[CurvePoint], after: &[CurvePoint]| {
            let (from, to) = (impulse_ns(before), impulse_ns(after));
            let end = |p: &[CurvePoint]| p.last().map_or(0.0, |p| p.time_s);
            notes.push(format!(
                "{what}: impulse {from:.2} N·s to {to:.2} N·s ({:+.1} %), curve end {:.3} s to {:.3} s",
                if from > 0.0 { 100.0 * (to - from) / from } else { 0.0 },
                end(before),
                end(after)
            ));
        };
        let positive = |value: f64, key: &str| {
            if value.is_finite() && value > 0.0 {
                Ok(value)
            } else {
                Err(format!("{key} = {value}: give a number above 0"))
            }
        };
        // The file's own first point, before the reader's (0, 0).
        let first_real = |points: &[CurvePoint]| {
            points
                .iter()
                .position(|p| p.thrust_n > 0.0 || p.time_s > 0.0)
                .unwrap_or(0)
        };
        if let Some(start) = self.thrust_start_s {
            if !start.is_finite() || start < 0.0 {
                return Err(format!(
                    "thrust_start_s = {start}: give a time of 0 s or more"
                ));
            }
            let before = motor.points.clone();
            let from = first_real(&before);
            let offset = start - before.get(from).map_or(0.0, |p| p.time_s);
            let mut points = vec![CurvePoint::new(0.0, 0.0)];
            if start > 0.0 {
                points.push(CurvePoint::new(start, 0.0));
            }
            points.extend(before[from..].iter().map(|p| CurvePoint {
                time_s: p.time_s + offset,
                ..*p
            }));
            points.dedup_by(|b, a| a.time_s == b.time_s && a.thrust_n == b.thrust_n);
            motor.points = points;
            note(
                format!("curve shifted to start at {start} s"),
                &before,
                &motor.points,
            );
        } else if self.hold_until_first_point {
            let before = motor.points.clone();
            let from = first_real(&before);
            if let Some(first) = before
                .get(from)
                .filter(|p| p.time_s > 0.0 && p.thrust_n > 0.0)
            {
                let mut points = vec![
                    CurvePoint::new(0.0, 0.0),
                    CurvePoint::new(first.time_s, 0.0),
                ];
                points.extend(before[from..].iter().copied());
                motor.points = points;
                note(
                    format!("no thrust until the first point at {} s", first.time_s),
                    &before,
                    &motor.points,
                );
            }
        }
        if let Some(factor) = self.impulse_factor {
            let factor = positive(factor, "impulse_factor")?;
            let before = motor.points.clone();
            for p in &mut motor.points {
                p.thrust_n *= factor;
            }
            note(format!("thrust times {factor}"), &before, &motor.points);
        }
        if let Some(factor) = self.burn_time_factor {
            let factor = positive(factor, "burn_time_factor")?;
            let before = motor.points.clone();
            for p in &mut motor.points {
                p.time_s *= factor;
            }
            note(format!("times times {factor}"), &before, &motor.points);
        }
        if let Some(clip) = self.clip_time_s {
            let clip = positive(clip, "clip_time_s")?;
            let before = motor.points.clone();
            if before.last().is_some_and(|p| p.time_s > clip) {
                let mut points: Vec<CurvePoint> =
                    before.iter().copied().filter(|p| p.time_s < clip).collect();
                let Some(last) = points.last().copied() else {
                    return Err(format!(
                        "clip_time_s = {clip}: before the curve's first point"
                    ));
                };
                let next = before
                    .iter()
                    .find(|p| p.time_s >= clip)
                    .copied()
                    .unwrap_or(last);
                let share = if next.time_s > last.time_s {
                    (clip - last.time_s) / (next.time_s - last.time_s)
                } else {
                    0.0
                };
                let at_clip = last.thrust_n + share * (next.thrust_n - last.thrust_n);
                if at_clip > 0.0 {
                    points.push(CurvePoint::new(clip, at_clip));
                }
                points.push(CurvePoint::new(clip, 0.0));
                if points.iter().all(|p| p.thrust_n == 0.0) {
                    return Err(format!("clip_time_s = {clip}: before any thrust"));
                }
                motor.points = points;
                note(format!("curve cut at {clip} s"), &before, &motor.points);
            }
        }
        Ok((motor, notes))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    fn motor(points: &[(f64, f64)]) -> Motor {
        let mut text = String::from("T1 18 70 P 0.01 0.02 Test\n");
        for (t, f) in points {
            text.push_str(&format!("{t} {f}\n"));
        }
        thrust_parser::read_eng(&text).unwrap().remove(0).value
    }

    fn pairs(m: &Motor) -> Vec<(f64, f64)> {
        m.points.iter().map(|p| (p.time_s, p.thrust_n)).collect()
    }

    #[test]
    fn a_late_curve_can_hold_at_zero_or_start_where_told() {
        // The reader ramps from (0, 0) to the first point at 0.1 s.
        let late = motor(&[(0.1, 10.0), (1.0, 10.0), (1.1, 0.0)]);
        assert_eq!(pairs(&late)[0], (0.0, 0.0));
        let hold = CurveEdit {
            hold_until_first_point: true,
            ..Default::default()
        };
        let (held, notes) = hold.apply(&late).unwrap();
        assert_eq!(&pairs(&held)[..3], &[(0.0, 0.0), (0.1, 0.0), (0.1, 10.0)]);
        // The ramp's ½·0.1·10 = 0.5 N·s is gone: 10.0 → 9.5.
        assert!(notes[0].contains("10.00 N·s to 9.50 N·s"), "{}", notes[0]);
        let shift = CurveEdit {
            thrust_start_s: Some(0.5),
            ..Default::default()
        };
        let (shifted, _) = shift.apply(&late).unwrap();
        assert_eq!(
            pairs(&shifted),
            [(0.0, 0.0), (0.5, 0.0), (0.5, 10.0), (1.4, 10.0), (1.5, 0.0)]
        );
    }

    #[test]
    fn factors_scale_impulse_and_time_and_the_clip_cuts_between_points() {
        let m = motor(&[(0.0, 0.0), (1.0, 10.0), (2.0, 0.0)]);
        let scaled = CurveEdit {
            impulse_factor: Some(1.5),
            burn_time_factor: Some(2.0),
            ..Default::default()
        };
        let (s, notes) = scaled.apply(&m).unwrap();
        assert_eq!(pairs(&s), [(0.0, 0.0), (2.0, 15.0), (4.0, 0.0)]);
        assert_eq!(notes.len(), 2);
        assert!(notes[1].contains("15.00 N·s to 30.00 N·s"), "{}", notes[1]);
        let cut = CurveEdit {
            clip_time_s: Some(1.5),
            ..Default::default()
        };
        let (c, _) = cut.apply(&m).unwrap();
        assert_eq!(pairs(&c), [(0.0, 0.0), (1.0, 10.0), (1.5, 5.0), (1.5, 0.0)]);
        // A clip past the end changes nothing; bad values are refused.
        let past = CurveEdit {
            clip_time_s: Some(9.0),
            ..Default::default()
        };
        assert_eq!(pairs(&past.apply(&m).unwrap().0), pairs(&m));
        let zero = CurveEdit {
            impulse_factor: Some(0.0),
            ..Default::default()
        };
        assert!(zero.apply(&m).unwrap_err().contains("impulse_factor"));
    }
}
