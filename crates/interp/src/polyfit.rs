//! A least-squares polynomial fitted to the curve (degree 4 by default), as a rocketeer would
//! fit one by hand, with the published fix for its worst flaw: between two consecutive local
//! maxima of the data, where the polynomial dips below the data's minimum on that span, that
//! span uses the linear model instead. Thrust is never negative and is zero outside the burn.

use crate::ThrustModel;
use crate::linear::LinearThrust;
use nalgebra::{DMatrix, DVector};
use thrust_parser::Motor;

/// Degrees accepted by [`PolynomialFit`].
pub const DEGREES: std::ops::RangeInclusive<usize> = 1..=8;

#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    Polynomial,
    Zero,
    Linear,
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Segment {
    start_s: f64,
    kind: Kind,
}

/// Why a fit could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FitError {
    /// The degree is outside 1–8.
    #[error("degree {0} is outside 1-8")]
    Degree(usize),
    /// The least-squares solve failed (a degenerate curve).
    #[error("the least-squares fit failed: {0}")]
    Solve(String),
}

/// The fitted polynomial model.
#[derive(Debug, Clone)]
pub struct PolynomialFit {
    /// Coefficients of p(x) = Σ c_k x^k with x = t / `scale_s`.
    coefficients: Vec<f64>,
    scale_s: f64,
    segments: Vec<Segment>,
    /// Impulse from 0 to each segment's start, N·s.
    cumulative_ns: Vec<f64>,
    linear: LinearThrust,
    linear_spans_s: Vec<(f64, f64)>,
}

fn horner(coefficients: &[f64], x: f64) -> f64 {
    coefficients.iter().rev().fold(0.0, |acc, c| acc * x + c)
}

fn antiderivative(coefficients: &[f64], x: f64) -> f64 {
    coefficients
        .iter()
        .enumerate()
        .rev()
        .fold(0.0, |acc, (k, c)| acc * x + c / (k as f64 + 1.0))
        * x
}

impl PolynomialFit {
    /// Fits a polynomial of `degree` (1–8; lowered to the number of distinct times − 1 when
    /// the curve has fewer points) to `motor`'s points, solved by SVD.
    ///
    /// ```
    /// use thrust_interp::{PolynomialFit, ThrustModel};
    /// // A parabola sampled exactly is fitted exactly.
    /// let points: Vec<(f64, f64)> = (0..=10).map(|i| { let t = f64::from(i) / 10.0; (t, 40.0 * t * (1.0 - t)) }).collect();
    /// let fit = PolynomialFit::from_points(&points, 4)?;
    /// assert!((fit.thrust_n(0.25) - 7.5).abs() < 1e-9);
    /// assert!((fit.total_impulse_ns() - 40.0 / 6.0).abs() < 1e-9);
    /// # Ok::<(), thrust_interp::FitError>(())
    /// ```
    pub fn from_points(points: &[(f64, f64)], degree: usize) -> Result<PolynomialFit, FitError> {
        if !DEGREES.contains(&degree) {
            return Err(FitError::Degree(degree));
        }
        let linear = LinearThrust::from_points(points.iter().copied());
        let scale_s = points.last().map_or(0.0, |p| p.0);
        let mut distinct = points.iter().map(|p| p.0).collect::<Vec<_>>();
        distinct.dedup();
        let degree = degree.min(distinct.len().saturating_sub(1)).max(1);
        if scale_s.is_nan() || scale_s <= 0.0 || points.len() < 2 {
            return Err(FitError::Solve("the curve has no duration".into()));
        }
        let design = DMatrix::from_fn(points.len(), degree + 1, |row, column| {
            (points[row].0 / scale_s).powi(column as i32)
        });
        let thrusts = DVector::from_iterator(points.len(), points.iter().map(|p| p.1));
        let coefficients = design
            .svd(true, true)
            .solve(&thrusts, 1e-12)
            .map_err(|e| FitError::Solve(e.to_string()))?;
        let coefficients: Vec<f64> = coefficients.iter().copied().collect();
        if coefficients.iter().any(|c| !c.is_finite()) {
            return Err(FitError::Solve("non-finite coefficients".into()));
        }
        let mut fit = PolynomialFit {
            coefficients,
            scale_s,
            segments: Vec::new(),
            cumulative_ns: Vec::new(),
            linear,
            linear_spans_s: Vec::new(),
        };
        fit.linear_spans_s = fit.dipping_spans(points);
        fit.build_segments();
        if fit.total_impulse_ns().is_nan() || fit.total_impulse_ns() <= 0.0 {
            // A fit that is negative (so zero) everywhere carries no impulse: use the data.
            fit.linear_spans_s = vec![(0.0, scale_s)];
            fit.build_segments();
        }
        Ok(fit)
    }

    /// Fits `motor`'s curve; see [`PolynomialFit::from_points`].
    ///
    /// ```
    /// let text = "T1 18 70 3 0.01 0.02 Test\n0.1 8\n0.3 10\n0.6 2\n0.8 0\n";
    /// let motor = &thrust_parser::read_eng(text)?[0].value;
    /// let fit = thrust_interp::PolynomialFit::new(motor, 4)?;
    /// assert_eq!(fit.degree(), 4);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(motor: &Motor, degree: usize) -> Result<PolynomialFit, FitError> {
        let points: Vec<(f64, f64)> = motor
            .points
            .iter()
            .map(|p| (p.time_s, p.thrust_n))
            .collect();
        PolynomialFit::from_points(&points, degree)
    }

    /// The degree actually fitted.
    pub fn degree(&self) -> usize {
        self.coefficients.len() - 1
    }

    /// Coefficients of the polynomial in x = t / burn end, lowest power first.
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// The spans `(start_s, end_s)` that use the linear model.
    pub fn linear_spans_s(&self) -> &[(f64, f64)] {
        &self.linear_spans_s
    }

    fn polynomial(&self, time_s: f64) -> f64 {
        horner(&self.coefficients, time_s / self.scale_s)
    }

    /// Spans between consecutive local maxima of the data where the polynomial falls below
    /// the data's minimum on that span.
    fn dipping_spans(&self, points: &[(f64, f64)]) -> Vec<(f64, f64)> {
        let maxima: Vec<usize> = (1..points.len().saturating_sub(1))
            .filter(|&i| points[i].1 >= points[i - 1].1 && points[i].1 > points[i + 1].1)
            .collect();
        let mut spans: Vec<(f64, f64)> = Vec::new();
        for pair in maxima.windows(2) {
            let (i, j) = (pair[0], pair[1]);
            let (start, end) = (points[i].0, points[j].0);
            let data_min = points[i..=j]
                .iter()
                .map(|p| p.1)
                .fold(f64::INFINITY, f64::min);
            let samples = 64;
            let poly_min = (0..=samples)
                .map(|k| self.polynomial(start + (end - start) * f64::from(k) / f64::from(samples)))
                .fold(f64::INFINITY, f64::min);
            if poly_min < data_min {
                match spans.last_mut() {
                    Some(last) if last.1 == start => last.1 = end,
                    _ => spans.push((start, end)),
                }
            }
        }
        spans
    }

    /// Splits [0, burn end] into linear spans and polynomial stretches, the latter cut at the
    /// polynomial's roots so that each is wholly ≥ 0 (kept) or < 0 (zero thrust).
    fn build_segments(&mut self) {
        let end = self.scale_s;
        let mut cuts = vec![0.0];
        for &(a, b) in &self.linear_spans_s {
            cuts.push(a);
            cuts.push(b);
        }
        cuts.push(end);
        let mut segments = Vec::new();
        for (index, window) in cuts.windows(2).enumerate() {
            let (a, b) = (window[0], window[1]);
            if b <= a {
                continue;
            }
            if index % 2 == 1 {
                segments.push(Segment {
                    start_s: a,
                    kind: Kind::Linear,
                });
                continue;
            }
            let mut starts = vec![a];
            starts.extend(self.roots(a, b));
            for (k, &start) in starts.iter().enumerate() {
                let stop = starts.get(k + 1).copied().unwrap_or(b);
                let kind = if self.polynomial(0.5 * (start + stop)) >= 0.0 {
                    Kind::Polynomial
                } else {
                    Kind::Zero
                };
                segments.push(Segment {
                    start_s: start,
                    kind,
                });
            }
        }
        let mut cumulative = Vec::with_capacity(segments.len());
        let mut total = 0.0;
        for (k, segment) in segments.iter().enumerate() {
            cumulative.push(total);
            let stop = segments.get(k + 1).map_or(end, |s| s.start_s);
            total += self.segment_impulse(segment, segment.start_s, stop);
        }
        self.segments = segments;
        self.cumulative_ns = cumulative;
    }

    /// Sign changes of the polynomial inside (a, b), found on a fine grid and bisected.
    fn roots(&self, a: f64, b: f64) -> Vec<f64> {
        let steps = 512;
        let mut roots = Vec::new();
        let mut previous = (a, self.polynomial(a));
        for k in 1..=steps {
            let t = a + (b - a) * f64::from(k) / f64::from(steps);
            let value = self.polynomial(t);
            if previous.1 != 0.0 && value != 0.0 && (previous.1 < 0.0) != (value < 0.0) {
                let (mut low, mut high) = (previous.0, t);
                for _ in 0..100 {
                    let middle = 0.5 * (low + high);
                    if (self.polynomial(middle) < 0.0) == (previous.1 < 0.0) {
                        low = middle
                    } else {
                        high = middle
                    }
                }
                roots.push(0.5 * (low + high));
            }
            previous = (t, value);
        }
        roots
    }

    fn segment_impulse(&self, segment: &Segment, from_s: f64, to_s: f64) -> f64 {
        match segment.kind {
            Kind::Zero => 0.0,
            Kind::Linear => self.linear.impulse_ns(to_s) - self.linear.impulse_ns(from_s),
            Kind::Polynomial => {
                let x = |t: f64| t / self.scale_s;
                self.scale_s
                    * (antiderivative(&self.coefficients, x(to_s))
                        - antiderivative(&self.coefficients, x(from_s)))
            }
        }
    }

    fn segment_index(&self, time_s: f64) -> usize {
        self.segments
            .partition_point(|s| s.start_s <= time_s)
            .saturating_sub(1)
    }
}

impl ThrustModel for PolynomialFit {
    fn thrust_n(&self, time_s: f64) -> f64 {
        if !(0.0..=self.scale_s).contains(&time_s) {
            return 0.0;
        }
        match self
            .segments
            .get(self.segment_index(time_s))
            .map(|s| s.kind)
        {
            Some(Kind::Polynomial) => self.polynomial(time_s).max(0.0),
            Some(Kind::Linear) => self.linear.thrust_n(time_s),
            _ => 0.0,
        }
    }

    fn impulse_ns(&self, time_s: f64) -> f64 {
        let time_s = time_s.clamp(0.0, self.scale_s);
        if time_s.is_nan() {
            return 0.0;
        }
        let index = self.segment_index(time_s);
        match self.segments.get(index) {
            Some(segment) => {
                self.cumulative_ns[index] + self.segment_impulse(segment, segment.start_s, time_s)
            }
            None => 0.0,
        }
    }

    fn burn_end_s(&self) -> f64 {
        self.scale_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_dip_between_two_peaks_falls_back_to_linear() {
        // Two sharp peaks with a plateau between: a quartic cannot follow, it dips.
        let points = [
            (0.0, 0.0),
            (0.05, 100.0),
            (0.1, 40.0),
            (0.5, 40.0),
            (0.9, 40.0),
            (0.95, 100.0),
            (1.0, 0.0),
        ];
        let fit = PolynomialFit::from_points(&points, 4).unwrap();
        assert_eq!(fit.linear_spans_s(), [(0.05, 0.95)]);
        assert_eq!(fit.thrust_n(0.5), 40.0);
        for i in 0..=1000 {
            assert!(fit.thrust_n(f64::from(i) / 1000.0) >= 0.0);
        }
    }

    #[test]
    fn impulse_is_the_integral_of_the_clamped_curve() {
        let points = [
            (0.0, 0.0),
            (0.02, 30.0),
            (0.3, 25.0),
            (1.0, 20.0),
            (1.05, 0.0),
        ];
        let fit = PolynomialFit::from_points(&points, 4).unwrap();
        let n = 100_000;
        let h = 1.05 / f64::from(n);
        let numeric: f64 = (0..n)
            .map(|i| fit.thrust_n((f64::from(i) + 0.5) * h) * h)
            .sum();
        assert!(
            (fit.total_impulse_ns() - numeric).abs() < 1e-6 * numeric,
            "{} vs {numeric}",
            fit.total_impulse_ns()
        );
    }

    #[test]
    fn degree_outside_range_is_refused() {
        assert_eq!(
            PolynomialFit::from_points(&[(0.0, 0.0), (1.0, 1.0)], 9).unwrap_err(),
            FitError::Degree(9)
        );
        assert_eq!(
            PolynomialFit::from_points(&[(0.0, 0.0), (1.0, 1.0)], 4)
                .unwrap()
                .degree(),
            1
        );
    }
}
