//! The piecewise-linear thrust model.

use crate::ThrustModel;
use std::sync::atomic::{AtomicUsize, Ordering};
use thrust_parser::Motor;

/// Straight lines between a motor's normalised points; a step (two points at one time)
/// switches to the later value at that instant. Impulse is the exact integral (trapezoids).
#[derive(Debug)]
pub struct LinearThrust {
    times_s: Vec<f64>,
    thrusts_n: Vec<f64>,
    /// Impulse from 0 to each point, N·s.
    cumulative_ns: Vec<f64>,
    /// The segment the last look-up fell in, where the next one starts: a flight's look-ups
    /// move forward a little at a time. Any value is a valid start, so threads sharing a
    /// model need no ordering between them (relaxed).
    hint: AtomicUsize,
}

impl Clone for LinearThrust {
    fn clone(&self) -> LinearThrust {
        LinearThrust {
            times_s: self.times_s.clone(),
            thrusts_n: self.thrusts_n.clone(),
            cumulative_ns: self.cumulative_ns.clone(),
            hint: AtomicUsize::new(self.hint.load(Ordering::Relaxed)),
        }
    }
}

impl PartialEq for LinearThrust {
    /// The same curve (where a look-up last fell does not count).
    fn eq(&self, other: &LinearThrust) -> bool {
        (&self.times_s, &self.thrusts_n, &self.cumulative_ns)
            == (&other.times_s, &other.thrusts_n, &other.cumulative_ns)
    }
}

/// How far [`LinearThrust`]'s look-up walks from its last segment before it searches.
const HINT_WALK: usize = 4;

impl LinearThrust {
    /// The model through `motor`'s points.
    ///
    /// ```
    /// let text = "T1 18 70 3 0.01 0.02 Test\n0.5 10\n1 0\n";
    /// let motor = &thrust_parser::read_eng(text)?[0].value;
    /// let model = thrust_interp::LinearThrust::new(motor);
    /// assert_eq!(model.times_s(), [0.0, 0.5, 1.0]);
    /// # Ok::<(), thrust_parser::Error>(())
    /// ```
    pub fn new(motor: &Motor) -> LinearThrust {
        LinearThrust::from_points(motor.points.iter().map(|p| (p.time_s, p.thrust_n)))
    }

    /// The model through `(time_s, thrust_n)` points with non-decreasing times.
    ///
    /// ```
    /// use thrust_interp::{LinearThrust, ThrustModel};
    /// let model = LinearThrust::from_points([(0.0, 0.0), (1.0, 4.0), (2.0, 0.0)]);
    /// assert_eq!(model.total_impulse_ns(), 4.0);
    /// assert_eq!(model.impulse_ns(0.5), 0.5);
    /// ```
    pub fn from_points(points: impl IntoIterator<Item = (f64, f64)>) -> LinearThrust {
        let (times_s, thrusts_n): (Vec<f64>, Vec<f64>) = points.into_iter().unzip();
        let mut cumulative_ns = Vec::with_capacity(times_s.len());
        let mut total = 0.0;
        for i in 0..times_s.len() {
            if i > 0 {
                total += 0.5 * (thrusts_n[i - 1] + thrusts_n[i]) * (times_s[i] - times_s[i - 1]);
            }
            cumulative_ns.push(total);
        }
        LinearThrust {
            times_s,
            thrusts_n,
            cumulative_ns,
            hint: AtomicUsize::new(0),
        }
    }

    /// The same curve with every thrust times `factor` (its impulses too).
    ///
    /// ```
    /// use thrust_interp::{LinearThrust, ThrustModel};
    /// let model = LinearThrust::from_points([(0.0, 0.0), (1.0, 4.0), (2.0, 0.0)]).scaled(1.5);
    /// assert_eq!((model.thrust_n(1.0), model.total_impulse_ns()), (6.0, 6.0));
    /// ```
    pub fn scaled(&self, factor: f64) -> LinearThrust {
        LinearThrust {
            times_s: self.times_s.clone(),
            thrusts_n: self.thrusts_n.iter().map(|f| f * factor).collect(),
            cumulative_ns: self.cumulative_ns.iter().map(|i| i * factor).collect(),
            hint: AtomicUsize::new(0),
        }
    }

    /// The points' times, s.
    pub fn times_s(&self) -> &[f64] {
        &self.times_s
    }

    /// The points' thrusts, N.
    pub fn thrusts_n(&self) -> &[f64] {
        &self.thrusts_n
    }

    /// Index of the last point at or before `time_s`, if the time is inside the curve.
    fn segment(&self, time_s: f64) -> Option<usize> {
        let first = *self.times_s.first()?;
        let last = *self.times_s.last()?;
        if !(first..=last).contains(&time_s) {
            return None;
        }
        let times = &self.times_s;
        let mut i = self.hint.load(Ordering::Relaxed).min(times.len() - 1);
        for _ in 0..HINT_WALK {
            if times[i] > time_s {
                i -= 1;
            } else if times.get(i + 1).is_some_and(|&next| next <= time_s) {
                i += 1;
            } else {
                self.hint.store(i, Ordering::Relaxed);
                return Some(i);
            }
        }
        let i = times.partition_point(|&t| t <= time_s).saturating_sub(1);
        self.hint.store(i, Ordering::Relaxed);
        Some(i)
    }

    fn thrust_in(&self, i: usize, time_s: f64) -> f64 {
        match (self.times_s.get(i + 1), self.thrusts_n.get(i + 1)) {
            (Some(&t1), Some(&f1)) => {
                let (t0, f0) = (self.times_s[i], self.thrusts_n[i]);
                f0 + (f1 - f0) * (time_s - t0) / (t1 - t0)
            }
            _ => self.thrusts_n[i],
        }
    }
}

impl ThrustModel for LinearThrust {
    fn thrust_n(&self, time_s: f64) -> f64 {
        match self.segment(time_s) {
            Some(i) => self.thrust_in(i, time_s),
            None => 0.0,
        }
    }

    fn impulse_ns(&self, time_s: f64) -> f64 {
        if time_s >= self.burn_end_s() {
            return self.cumulative_ns.last().copied().unwrap_or(0.0);
        }
        match self.segment(time_s) {
            Some(i) => {
                let (t0, f0) = (self.times_s[i], self.thrusts_n[i]);
                self.cumulative_ns[i] + 0.5 * (f0 + self.thrust_in(i, time_s)) * (time_s - t0)
            }
            None => 0.0,
        }
    }

    fn thrust_and_impulse(&self, time_s: f64) -> (f64, f64) {
        let Some(i) = self.segment(time_s) else {
            let delivered = if time_s >= self.burn_end_s() {
                self.total_impulse_ns()
            } else {
                0.0
            };
            return (0.0, delivered);
        };
        let thrust = self.thrust_in(i, time_s);
        if time_s >= self.burn_end_s() {
            return (thrust, self.total_impulse_ns());
        }
        let (t0, f0) = (self.times_s[i], self.thrusts_n[i]);
        (
            thrust,
            self.cumulative_ns[i] + 0.5 * (f0 + thrust) * (time_s - t0),
        )
    }

    fn burn_end_s(&self) -> f64 {
        self.times_s.last().copied().unwrap_or(0.0)
    }

    fn total_impulse_ns(&self) -> f64 {
        self.cumulative_ns.last().copied().unwrap_or(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_switch_to_the_later_value() {
        let model = LinearThrust::from_points([(0.0, 0.0), (1.0, 10.0), (1.0, 20.0), (2.0, 0.0)]);
        assert_eq!(model.thrust_n(1.0), 20.0);
        assert_eq!(model.thrust_n(0.5), 5.0);
        assert_eq!(model.thrust_n(1.5), 10.0);
        // 5 N·s up to the step, then a triangle of 10 N·s.
        assert_eq!(model.total_impulse_ns(), 15.0);
        assert_eq!(model.impulse_ns(1.0), 5.0);
    }

    #[test]
    fn zero_outside_the_burn() {
        let model = LinearThrust::from_points([(0.0, 3.0), (1.0, 2.0)]);
        assert_eq!(model.thrust_n(-0.1), 0.0);
        assert_eq!(model.thrust_n(1.0), 2.0);
        assert_eq!(model.thrust_n(1.0 + 1e-12), 0.0);
        assert_eq!(model.impulse_ns(5.0), 2.5);
        assert_eq!(model.impulse_ns(-1.0), 0.0);
    }

    proptest::proptest! {
        #[test]
        fn the_walk_from_the_last_segment_finds_what_a_search_finds(
            gaps in proptest::collection::vec(0u8..4, 1..40),
            queries in proptest::collection::vec(0.0f64..1.0, 1..60),
        ) {
            // Times with repeats (steps), looked up in any order, some outside the curve:
            // the segment is always the last point at or before the time, as a binary
            // search over the points says.
            let mut t = 0.0;
            let model = LinearThrust::from_points(gaps.iter().map(|&gap| {
                t += f64::from(gap) * 0.25;
                (t, 1.0)
            }));
            let (start, end) = (model.times_s[0], model.burn_end_s());
            for q in queries {
                let time = q * (end + 0.5) - 0.25;
                let expected = (start..=end)
                    .contains(&time)
                    .then(|| model.times_s.partition_point(|&p| p <= time).saturating_sub(1));
                proptest::prop_assert_eq!(model.segment(time), expected);
            }
        }
    }
}
