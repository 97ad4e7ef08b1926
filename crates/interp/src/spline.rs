//! A smooth thrust curve: monotone cubic Hermite (PCHIP) pieces, held as cubic Bézier
//! segments of the `splines` crate.
//!
//! Why PCHIP and not Catmull-Rom: Catmull-Rom needs a phantom key beyond each end (the
//! `splines` crate returns nothing on the first and last segment without them) and it
//! overshoots at sharp changes, so the tail-off of a real motor would dip below zero thrust.
//! PCHIP (Fritsch–Carlson slopes, the end rule of Moler's `pchip`) never overshoots: on each
//! segment the curve stays between its two data values, so it passes through every point and
//! is never negative without any clamping, and its integral has a closed form.
//!
//! One addition: a cubic segment's impulse differs from its trapezoid by h²(m₀ − m₁)/12, which
//! on sparse files (a straight 6.5 s tail-off given by two points) would make the spline
//! a third lighter than the data's own straight lines. Slopes are therefore scaled toward zero
//! (which keeps the curve monotone and never negative) until every segment's impulse is
//! within [`SEGMENT_IMPULSE_TOLERANCE`] of its trapezoid: the curve is smooth where the data
//! say how, and never claims impulse the data cannot support.

use crate::ThrustModel;
use splines::{Interpolate, Interpolation, Key, Spline};
use thrust_parser::Motor;

/// One run of strictly increasing times, smooth inside.
#[derive(Debug, Clone)]
struct Piece {
    spline: Spline<f64, f64>,
    /// The keys' times, contiguous for a fast search.
    times_s: Vec<f64>,
    /// Impulse from ignition to each key of this piece, N·s.
    cumulative_ns: Vec<f64>,
}

/// The spline thrust model. A step (two thrusts at one time) splits the curve into pieces
/// that are smooth on their own; at the step the later piece holds.
#[derive(Debug, Clone)]
pub struct SplineThrust {
    pieces: Vec<Piece>,
    burn_end_s: f64,
    /// The last point's thrust, which holds at the burn end itself (even after a step there).
    final_thrust_n: f64,
}

/// Largest relative difference between a segment's impulse and its trapezoid (1 %).
pub const SEGMENT_IMPULSE_TOLERANCE: f64 = 0.01;

/// Scales slopes toward zero until each segment's impulse lies within the tolerance of its
/// trapezoid; a knot scaled many times ends at zero slope, which always satisfies it.
fn limit_area_error(h: &[f64], y: &[f64], slopes: &mut [f64]) {
    for pass in 0..=3 * slopes.len() {
        let mut changed = false;
        for k in 0..h.len() {
            let allowed = SEGMENT_IMPULSE_TOLERANCE * 0.5 * (y[k] + y[k + 1]) * 12.0 / h[k];
            let difference = (slopes[k] - slopes[k + 1]).abs();
            if difference > allowed * (1.0 + 1e-12) {
                let factor = if pass == 3 * slopes.len() {
                    0.0
                } else {
                    allowed / difference
                };
                slopes[k] *= factor;
                slopes[k + 1] *= factor;
                changed = true;
            }
        }
        if !changed {
            return;
        }
    }
}

/// PCHIP slopes for strictly increasing `t` (at least two points), area-limited.
fn pchip_slopes(t: &[f64], y: &[f64]) -> Vec<f64> {
    let mut slopes = shape_preserving_slopes(t, y);
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    limit_area_error(&h, y, &mut slopes);
    slopes
}

/// The Fritsch–Carlson / Butland slopes of PCHIP, with the three-point end rule.
fn shape_preserving_slopes(t: &[f64], y: &[f64]) -> Vec<f64> {
    let n = t.len();
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let delta: Vec<f64> = (0..n - 1).map(|k| (y[k + 1] - y[k]) / h[k]).collect();
    if n == 2 {
        return vec![delta[0], delta[0]];
    }
    let mut slopes = vec![0.0; n];
    for k in 1..n - 1 {
        let (d0, d1) = (delta[k - 1], delta[k]);
        if d0 * d1 > 0.0 {
            let w1 = 2.0 * h[k] + h[k - 1];
            let w2 = h[k] + 2.0 * h[k - 1];
            slopes[k] = (w1 + w2) / (w1 / d0 + w2 / d1);
        }
    }
    let end = |h0: f64, h1: f64, d0: f64, d1: f64| {
        let slope = ((2.0 * h0 + h1) * d0 - h0 * d1) / (h0 + h1);
        if slope * d0 <= 0.0 {
            0.0
        } else if d0 * d1 <= 0.0 && slope.abs() > 3.0 * d0.abs() {
            3.0 * d0
        } else {
            slope
        }
    };
    slopes[0] = end(h[0], h[1], delta[0], delta[1]);
    slopes[n - 1] = end(h[n - 2], h[n - 3], delta[n - 2], delta[n - 3]);
    slopes
}

/// Integral over the first fraction `s` of a segment of length `h` of the cubic Bézier with
/// control values `b`: the Bernstein antiderivative, exact.
fn bezier_integral(b: [f64; 4], h: f64, s: f64) -> f64 {
    let c1 = b[0] / 4.0;
    let c2 = (b[0] + b[1]) / 4.0;
    let c3 = (b[0] + b[1] + b[2]) / 4.0;
    let c4 = (b[0] + b[1] + b[2] + b[3]) / 4.0;
    let r = 1.0 - s;
    h * (4.0 * c1 * s * r * r * r
        + 6.0 * c2 * s * s * r * r
        + 4.0 * c3 * s * s * s * r
        + c4 * s * s * s * s)
}

impl Piece {
    fn new(t: &[f64], y: &[f64], impulse_before_ns: f64) -> Piece {
        let slopes = pchip_slopes(t, y);
        let n = t.len();
        let keys = (0..n)
            .map(|k| {
                let into = if k > 0 {
                    y[k] - slopes[k] * (t[k] - t[k - 1]) / 3.0
                } else {
                    y[k]
                };
                let out = if k + 1 < n {
                    y[k] + slopes[k] * (t[k + 1] - t[k]) / 3.0
                } else {
                    y[k]
                };
                Key::new(t[k], y[k], Interpolation::StrokeBezier(into, out))
            })
            .collect();
        let mut piece = Piece {
            spline: Spline::from_vec(keys),
            times_s: t.to_vec(),
            cumulative_ns: Vec::with_capacity(n),
        };
        let mut total = impulse_before_ns;
        piece.cumulative_ns.push(total);
        for k in 0..n - 1 {
            total += piece.segment_integral(k, 1.0);
            piece.cumulative_ns.push(total);
        }
        piece
    }

    fn start_s(&self) -> f64 {
        self.spline.keys().first().map_or(0.0, |k| k.t)
    }

    fn end_s(&self) -> f64 {
        self.spline.keys().last().map_or(0.0, |k| k.t)
    }

    /// The Bézier control values of segment `k` (from key `k` to `k + 1`).
    fn controls(&self, k: usize) -> ([f64; 4], f64) {
        let keys = self.spline.keys();
        let (a, b) = (&keys[k], &keys[k + 1]);
        let out = match a.interpolation {
            Interpolation::StrokeBezier(_, out) => out,
            _ => a.value,
        };
        let into = match b.interpolation {
            Interpolation::StrokeBezier(into, _) => into,
            _ => b.value,
        };
        ([a.value, out, into, b.value], b.t - a.t)
    }

    fn segment_integral(&self, k: usize, fraction: f64) -> f64 {
        let (controls, h) = self.controls(k);
        bezier_integral(controls, h, fraction)
    }

    /// Index of the segment holding `time_s` (within the piece).
    fn segment(&self, time_s: f64) -> usize {
        let last_segment = self.times_s.len().saturating_sub(2);
        self.times_s
            .partition_point(|&t| t <= time_s)
            .saturating_sub(1)
            .min(last_segment)
    }

    /// The segment's Bézier evaluated by the `splines` crate's own cubic interpolation (the
    /// same arithmetic as `Spline::sample`, without its search over 40-byte keys).
    fn thrust_n(&self, time_s: f64) -> f64 {
        let k = self.segment(time_s);
        let (controls, h) = self.controls(k);
        let fraction = (time_s - self.times_s[k]) / h;
        let value = <f64 as Interpolate<f64>>::cubic_bezier(
            fraction,
            controls[0],
            controls[1],
            controls[2],
            controls[3],
        );
        value.max(0.0)
    }

    fn impulse_ns(&self, time_s: f64) -> f64 {
        let k = self.segment(time_s);
        let keys = self.spline.keys();
        let (t0, t1) = (keys[k].t, keys[k + 1].t);
        let fraction = ((time_s - t0) / (t1 - t0)).clamp(0.0, 1.0);
        self.cumulative_ns[k] + self.segment_integral(k, fraction)
    }
}

impl SplineThrust {
    /// The spline through `motor`'s points.
    ///
    /// ```
    /// use thrust_interp::{SplineThrust, ThrustModel};
    /// let text = "T1 18 70 3 0.01 0.02 Test\n0.1 8\n0.3 10\n0.6 2\n0.8 0\n";
    /// let motor = &thrust_parser::read_eng(text)?[0].value;
    /// let spline = SplineThrust::new(motor);
    /// assert_eq!(spline.thrust_n(0.3), 10.0); // through every point
    /// assert!(spline.thrust_n(0.2) > 8.0 && spline.thrust_n(0.2) < 10.0); // no overshoot
    /// assert_eq!(spline.thrust_n(0.9), 0.0);
    /// # Ok::<(), thrust_parser::Error>(())
    /// ```
    pub fn new(motor: &Motor) -> SplineThrust {
        SplineThrust::from_points(motor.points.iter().map(|p| (p.time_s, p.thrust_n)))
    }

    /// The spline through `(time_s, thrust_n)` points with non-decreasing times.
    ///
    /// ```
    /// use thrust_interp::{SplineThrust, ThrustModel};
    /// // A step at 1 s: two pieces, each smooth; the later value holds at the step.
    /// let spline = SplineThrust::from_points([(0.0, 0.0), (1.0, 10.0), (1.0, 20.0), (2.0, 0.0)]);
    /// assert_eq!(spline.thrust_n(1.0), 20.0);
    /// assert!((spline.total_impulse_ns() - 15.0).abs() < 1e-12); // two straight pieces
    /// ```
    pub fn from_points(points: impl IntoIterator<Item = (f64, f64)>) -> SplineThrust {
        let (times, thrusts): (Vec<f64>, Vec<f64>) = points.into_iter().unzip();
        let mut pieces = Vec::new();
        let mut start = 0;
        let mut impulse = 0.0;
        for end in 1..=times.len() {
            let piece_ends = end == times.len() || times[end] <= times[end - 1];
            if piece_ends {
                if end - start >= 2 {
                    let piece = Piece::new(&times[start..end], &thrusts[start..end], impulse);
                    impulse = piece.cumulative_ns.last().copied().unwrap_or(impulse);
                    pieces.push(piece);
                }
                start = end;
            }
        }
        SplineThrust {
            pieces,
            burn_end_s: times.last().copied().unwrap_or(0.0),
            final_thrust_n: thrusts.last().copied().unwrap_or(0.0),
        }
    }

    /// The piece holding `time_s`: the last one starting at or before it.
    fn piece(&self, time_s: f64) -> Option<&Piece> {
        if !(0.0..=self.burn_end_s).contains(&time_s) {
            return None;
        }
        if let [only] = self.pieces.as_slice() {
            return Some(only);
        }
        let index = self.pieces.partition_point(|p| p.start_s() <= time_s);
        self.pieces.get(index.checked_sub(1)?)
    }
}

impl ThrustModel for SplineThrust {
    fn thrust_n(&self, time_s: f64) -> f64 {
        if time_s == self.burn_end_s {
            return self.final_thrust_n;
        }
        self.piece(time_s)
            .map_or(0.0, |piece| piece.thrust_n(time_s))
    }

    fn impulse_ns(&self, time_s: f64) -> f64 {
        if time_s >= self.burn_end_s {
            return self
                .pieces
                .last()
                .and_then(|p| p.cumulative_ns.last().copied())
                .unwrap_or(0.0);
        }
        match self.piece(time_s) {
            Some(piece) if time_s <= piece.end_s() => piece.impulse_ns(time_s),
            Some(piece) => piece.cumulative_ns.last().copied().unwrap_or(0.0),
            None => 0.0,
        }
    }

    fn burn_end_s(&self) -> f64 {
        self.burn_end_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn numeric_integral(model: &impl ThrustModel, a: f64, b: f64) -> f64 {
        let n = 20_000;
        let h = (b - a) / f64::from(n);
        (0..n)
            .map(|i| model.thrust_n(a + (f64::from(i) + 0.5) * h) * h)
            .sum()
    }

    #[test]
    fn closed_form_impulse_matches_the_sampled_curve() {
        let spline = SplineThrust::from_points([
            (0.0, 0.0),
            (0.1, 8.0),
            (0.3, 10.0),
            (0.6, 2.0),
            (0.8, 0.0),
        ]);
        for t in [0.05, 0.2, 0.45, 0.8] {
            let numeric = numeric_integral(&spline, 0.0, t);
            assert!((spline.impulse_ns(t) - numeric).abs() < 1e-6, "{t}");
        }
    }

    #[test]
    fn a_sparse_tail_off_keeps_its_impulse() {
        // The M745 file's last two points: 1334 N at 0.75 s, 0 at 7.25 s.
        let points = [
            (0.0, 0.0),
            (0.1, 1112.06),
            (0.15, 1245.5),
            (0.3, 1445.67),
            (0.6, 1547.98),
            (0.7, 1556.88),
            (0.75, 1334.47),
            (7.25, 0.0),
        ];
        let spline = SplineThrust::from_points(points);
        let trapezoid = crate::LinearThrust::from_points(points).total_impulse_ns();
        assert!((spline.total_impulse_ns() / trapezoid - 1.0).abs() <= SEGMENT_IMPULSE_TOLERANCE);
        for (t, f) in points {
            assert!((spline.thrust_n(t) - f).abs() < 1e-9);
        }
    }

    #[test]
    fn evaluation_equals_the_crates_own_sampling() {
        let spline = SplineThrust::from_points([
            (0.0, 0.0),
            (0.1, 8.0),
            (0.3, 10.0),
            (0.6, 2.0),
            (0.8, 0.0),
        ]);
        let piece = &spline.pieces[0];
        for i in 0..800 {
            let t = f64::from(i) * 0.001;
            let sampled = piece.spline.sample(t).unwrap();
            assert!((spline.thrust_n(t) - sampled.max(0.0)).abs() < 1e-12, "{t}");
        }
    }

    #[test]
    fn a_straight_line_stays_straight() {
        let spline = SplineThrust::from_points([(0.0, 0.0), (1.0, 1.0), (2.0, 2.0), (3.0, 3.0)]);
        assert!((spline.thrust_n(1.5) - 1.5).abs() < 1e-12);
        assert!((spline.total_impulse_ns() - 4.5).abs() < 1e-12);
    }

    #[test]
    fn never_negative_at_a_sharp_tail_off() {
        let spline = SplineThrust::from_points([
            (0.0, 0.0),
            (0.1, 50.0),
            (1.0, 48.0),
            (1.02, 0.0),
            (1.5, 0.0),
        ]);
        for i in 0..=1500 {
            assert!(spline.thrust_n(f64::from(i) * 0.001) >= 0.0);
        }
    }
}
