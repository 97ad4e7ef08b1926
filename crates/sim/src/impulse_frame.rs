//! The burn stepped in the frame of its thrust's known impulse.
//!
//! A piecewise-linear thrust curve bends at every point, and a step that crosses a bend
//! loses an order of accuracy there: stepped in the rocket's own state, a burn must end a
//! step at each of the curve's points. But the thrust's acceleration a(t) = T(t)/m(t) is a
//! function of time alone, known before the flight. Over a step from t₀ the state is written
//! y = z + Γ(t), where Γ moves the velocity by V(t) = ∫a from t₀ and the position by its
//! integral P(t), both along the thrust's direction at t₀ turning at its rate there (the
//! path's turn, from the derivative at t₀); the integrator steps
//! z' = f(t, z + Γ) − Γ'(t) instead. The equations are unchanged — the frame is an exact
//! change of variables — but what is left on the right-hand side is drag, gravity and the
//! direction's departure from its linear turn: smooth through the curve's points, so a step
//! may cross many of them.
//!
//! a(t) is tabulated at the curve's points (and at every instant where the forces jump) and
//! taken linear between them, so its integrals are closed-form polynomials (the turn needs
//! the third: ∫ a(s)(s − t₀) ds = (t − t₀)V − P, and its integral (t − t₀)P − 2Q). Where the
//! real acceleration differs from the table (the mass falls a little within a segment), the
//! difference stays on the right-hand side, which is integrated as before: the table decides
//! how long the steps may be, never what the answer is.

use crate::integrator::{Breakpoints, Stepped};

/// a(t) tabulated, with its first and second integrals at each node.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PushTable {
    /// The nodes, increasing; the last one's `start_mps2` and `slope_mps3` unused.
    nodes: Vec<Node>,
    /// The segment the last look-up fell in: steps move forward, so the next look-up
    /// starts there.
    hint: std::cell::Cell<usize>,
}

/// A node of the table and the segment that follows it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Node {
    time_s: f64,
    /// a at the start of the segment (its right-hand limit), m/s².
    start_mps2: f64,
    /// a's slope across the segment (to its left-hand limit at the next node), m/s³.
    slope_mps3: f64,
    /// ∫a from the first node, m/s.
    velocity_mps: f64,
    /// ∫∫a from the first node, m.
    position_m: f64,
    /// ∫∫∫a from the first node, m·s.
    third_m_s: f64,
}

impl PushTable {
    /// The table over `nodes` (increasing; instants where a only bends are in `kinks`,
    /// sorted), with `acceleration(t)` the thrust's acceleration. At a kink a is continuous
    /// and read once; at any other node both one-sided limits are read just inside the
    /// segments.
    pub fn new(nodes: &[f64], kinks: &[f64], acceleration: impl Fn(f64) -> f64) -> PushTable {
        let mut table = Vec::with_capacity(nodes.len());
        let is_kink = |t: f64| kinks.binary_search_by(|k| k.total_cmp(&t)).is_ok();
        let (mut velocity, mut position, mut third) = (0.0, 0.0, 0.0);
        let mut carried: Option<f64> = None;
        for (i, &t0) in nodes.iter().enumerate() {
            let Some(&t1) = nodes.get(i + 1) else {
                table.push(Node {
                    time_s: t0,
                    start_mps2: 0.0,
                    slope_mps3: 0.0,
                    velocity_mps: velocity,
                    position_m: position,
                    third_m_s: third,
                });
                break;
            };
            let width = t1 - t0;
            let inset = 1e-9 * width;
            let start = carried.unwrap_or_else(|| acceleration(t0 + inset));
            let (end, next) = if is_kink(t1) {
                let at = acceleration(t1);
                (at, Some(at))
            } else {
                (acceleration(t1 - inset), None)
            };
            carried = next;
            table.push(Node {
                time_s: t0,
                start_mps2: start,
                // A segment of no width is never looked up.
                slope_mps3: if width > 0.0 {
                    (end - start) / width
                } else {
                    0.0
                },
                velocity_mps: velocity,
                position_m: position,
                third_m_s: third,
            });
            third +=
                width * (position + width * (0.5 * velocity + width * (start / 8.0 + end / 24.0)));
            position += width * (velocity + width * (start / 3.0 + end / 6.0));
            velocity += 0.5 * width * (start + end);
        }
        PushTable {
            nodes: table,
            hint: std::cell::Cell::new(0),
        }
    }

    /// (a, ∫a, ∫∫a, ∫∫∫a) at `t` from the first node, on the side of `t` that lies inside
    /// `bounds` (a step's): a is zero before the first node and after the last, and at a
    /// node a step ending there sees the segment before it, one starting there the one
    /// after, as the model's thrust does.
    pub fn at(&self, t: f64, bounds: (f64, f64)) -> [f64; 4] {
        let nodes = &self.nodes;
        let (Some(first), Some(last)) = (nodes.first(), nodes.last()) else {
            return [0.0; 4];
        };
        let inset = 1e-9 * (bounds.1 - bounds.0);
        let inside = t.clamp(bounds.0 + inset, (bounds.1 - inset).max(bounds.0 + inset));
        if inside < first.time_s {
            return [0.0; 4];
        }
        if inside >= last.time_s {
            let d = t - last.time_s;
            return [
                0.0,
                last.velocity_mps,
                last.position_m + last.velocity_mps * d,
                last.third_m_s + d * (last.position_m + 0.5 * last.velocity_mps * d),
            ];
        }
        // The segment i with nodes[i] ≤ inside < nodes[i + 1], walked to from the last one.
        let mut i = self.hint.get().min(nodes.len() - 2);
        while i > 0 && nodes[i].time_s > inside {
            i -= 1;
        }
        while nodes[i + 1].time_s <= inside {
            i += 1;
        }
        self.hint.set(i);
        let node = &nodes[i];
        let (start, slope) = (node.start_mps2, node.slope_mps3);
        let s = t - node.time_s;
        let (v0, p0) = (node.velocity_mps, node.position_m);
        // Multiplications where the divisions by constants were: a few cycles each instead
        // of a division's latency (the last bit may differ).
        const SIXTH: f64 = 1.0 / 6.0;
        const TWENTY_FOURTH: f64 = 1.0 / 24.0;
        [
            start + slope * s,
            v0 + s * (start + 0.5 * slope * s),
            p0 + s * (v0 + s * (0.5 * start + slope * s * SIXTH)),
            node.third_m_s
                + s * (p0 + s * (0.5 * v0 + s * (start * SIXTH + slope * s * TWENTY_FOURTH))),
        ]
    }
}

/// One step's frame: the table anchored at the step's start, with the thrust's direction
/// there and its rate, each as state-space vectors (see [`Push`]).
pub(crate) struct Frame<'a, const N: usize> {
    table: &'a PushTable,
    t0: f64,
    /// (∫a, ∫∫a, ∫∫∫a) at t₀.
    at_start: [f64; 3],
    push: Push<N>,
    /// Γ'(t₀), a step from t₀ seeing the thrust after it.
    rate_at_start: [f64; N],
    /// The last shift worked out, at (t, the step's end): the stepper asks for each event at
    /// a step's end in turn.
    last_at: std::cell::Cell<(f64, f64)>,
    last: std::cell::Cell<([f64; N], [f64; N])>,
}

/// The thrust's unit direction in the position components and in the velocity components
/// of a state, and the rates at which both turn, 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Push<const N: usize> {
    /// The direction in the position components.
    pub position: [f64; N],
    /// The direction in the velocity components.
    pub velocity: [f64; N],
    /// d/dt of `position`.
    pub position_rate: [f64; N],
    /// d/dt of `velocity`.
    pub velocity_rate: [f64; N],
}

impl<'a, const N: usize> Frame<'a, N> {
    /// The frame of a step from `t0` pushing along `push`.
    pub fn new(table: &'a PushTable, t0: f64, push: Push<N>) -> Frame<'a, N> {
        // The right-hand side of t₀ (any step from it has some width).
        let [a0, v0, p0, q0] = table.at(t0, (t0, t0 + 1.0));
        Frame {
            table,
            t0,
            at_start: [v0, p0, q0],
            rate_at_start: push.velocity.map(|v| v * a0),
            push,
            last_at: std::cell::Cell::new((f64::NAN, f64::NAN)),
            last: std::cell::Cell::new(([0.0; N], [0.0; N])),
        }
    }

    /// Γ(t) and Γ'(t) inside a step over `bounds` (see [`PushTable::at`]): y = z + Γ.
    pub fn shift(&self, t: f64, bounds: (f64, f64)) -> ([f64; N], [f64; N]) {
        if t == self.t0 {
            return ([0.0; N], self.rate_at_start);
        }
        if self.last_at.get() == (t, bounds.1) {
            return self.last.get();
        }
        let [a, v, p, q] = self.table.at(t, bounds);
        let [v0, p0, q0] = self.at_start;
        let tau = t - self.t0;
        // From t₀: ∫a, ∫∫a, ∫∫∫a, and the turn's moments ∫a(s − t₀) and its integral.
        let dv = v - v0;
        let dp = p - p0 - v0 * tau;
        let dq = q - q0 - p0 * tau - 0.5 * v0 * tau * tau;
        let (turn_v, turn_p) = (tau * dv - dp, tau * dp - 2.0 * dq);
        let Push {
            position,
            velocity,
            position_rate,
            velocity_rate,
        } = self.push;
        let mut gamma = [0.0; N];
        let mut rate = [0.0; N];
        for k in 0..N {
            gamma[k] = position[k] * dp
                + velocity[k] * dv
                + position_rate[k] * turn_p
                + velocity_rate[k] * turn_v;
            rate[k] = position[k] * dv
                + velocity[k] * a
                + position_rate[k] * turn_v
                + velocity_rate[k] * tau * a;
        }
        self.last_at.set((t, bounds.1));
        self.last.set((gamma, rate));
        (gamma, rate)
    }

    /// Γ'(t₀): a derivative of the state at the step's start, less this, is the frame's.
    pub fn rate_at_start(&self) -> [f64; N] {
        self.rate_at_start
    }
}

/// The most curve points a step in the impulse frame crosses. The frame leaves a bend's
/// effect on the drag to the integrator, whose error estimate sees it only in part; a
/// curve's points are dense where its thrust bends hard, so counting them keeps the steps
/// short there and long through a smooth burn.
const MAX_KINKS_PER_STEP: usize = 4;

/// A run's impulse frame: the curve points its steps may cross, every breakpoint (the
/// table's nodes), and the table once built for what flies now.
pub(crate) struct Burn {
    /// Sorted.
    kinks: Vec<f64>,
    nodes: Vec<f64>,
    table: Option<PushTable>,
}

impl Burn {
    /// The frame over `kinks`, taken out of `breakpoints` (they end no step now). No kinks:
    /// no frame, and `breakpoints` as they were.
    pub fn new(mut kinks: Vec<f64>, breakpoints: &mut Breakpoints) -> Burn {
        if !kinks.is_sorted_by(|a, b| a <= b) {
            kinks.sort_by(f64::total_cmp);
        }
        let nodes = if kinks.is_empty() {
            Vec::new()
        } else {
            let every = breakpoints.times().to_vec();
            // Both sorted: one walk along the kinks as the breakpoints go by.
            let mut next = 0;
            breakpoints.remove(|t| {
                while kinks.get(next).is_some_and(|&k| k < t) {
                    next += 1;
                }
                kinks.get(next) == Some(&t)
            });
            every
        };
        Burn {
            kinks,
            nodes,
            table: None,
        }
    }

    /// True when steps fly in the frame.
    pub fn is_on(&self) -> bool {
        !self.kinks.is_empty()
    }

    /// `target` for a step from `t`, brought in to cross at most [`MAX_KINKS_PER_STEP`]
    /// curve points.
    pub fn limit(&self, t: f64, target: f64) -> f64 {
        let next = self.kinks.partition_point(|&k| k <= t);
        self.kinks
            .get(next + MAX_KINKS_PER_STEP)
            .map_or(target, |&kink| target.min(kink))
    }

    /// The frame of a step from `t` pushing along `push` (the thrust's direction in the
    /// position and velocity components, and their rates), the table built from
    /// `acceleration` over the nodes from `t` to `burnout` when there is none yet.
    pub fn frame<const N: usize>(
        &mut self,
        t: f64,
        burnout: f64,
        [position, velocity, position_rate, velocity_rate]: [[f64; N]; 4],
        acceleration: impl Fn(f64) -> f64,
    ) -> Frame<'_, N> {
        let (nodes, kinks) = (&self.nodes, &self.kinks);
        let table = self.table.get_or_insert_with(|| {
            let mut from_t = Vec::with_capacity(nodes.len() + 1);
            from_t.push(t);
            from_t.extend((nodes.iter().copied()).filter(|&node| node > t && node <= burnout));
            PushTable::new(&from_t, kinks, acceleration)
        });
        let push = Push {
            position,
            velocity,
            position_rate,
            velocity_rate,
        };
        Frame::new(table, t, push)
    }

    /// What flies changed (a stage dropped): the table is built again for the next step.
    pub fn restack(&mut self) {
        self.table = None;
    }
}

/// A model's step seen in a step's impulse frame (none: the model itself).
pub(crate) struct Framed<'a, S, const N: usize> {
    pub inner: &'a S,
    pub frame: Option<&'a Frame<'a, N>>,
}

impl<const N: usize, S: Stepped<N>> Stepped<N> for Framed<'_, S, N> {
    type Event = S::Event;

    fn derivative(&self, t: f64, z: &[f64; N], bounds: (f64, f64)) -> [f64; N] {
        match self.frame {
            None => self.inner.derivative(t, z, bounds),
            Some(frame) => {
                let (gamma, rate) = frame.shift(t, bounds);
                minus(&self.inner.derivative(t, &plus(z, &gamma), bounds), &rate)
            }
        }
    }

    fn event_value(
        &self,
        event: S::Event,
        t: f64,
        z: &[f64; N],
        f: Option<&[f64; N]>,
        bounds: (f64, f64),
    ) -> f64 {
        match self.frame {
            None => self.inner.event_value(event, t, z, f, bounds),
            Some(frame) => {
                let (gamma, rate) = frame.shift(t, bounds);
                let f = f.map(|f| plus(f, &rate));
                self.inner
                    .event_value(event, t, &plus(z, &gamma), f.as_ref(), bounds)
            }
        }
    }

    fn rising(&self, event: S::Event) -> bool {
        self.inner.rising(event)
    }

    fn ends_step(&self, event: S::Event) -> bool {
        self.inner.ends_step(event)
    }

    fn may_pass(&self, event: S::Event, t: f64, z: &[f64; N], bounds: (f64, f64)) -> bool {
        match self.frame {
            None => self.inner.may_pass(event, t, z, bounds),
            Some(frame) => {
                let (gamma, _) = frame.shift(t, bounds);
                self.inner.may_pass(event, t, &plus(z, &gamma), bounds)
            }
        }
    }
}

/// `a + b`, element by element.
pub(crate) fn plus<const N: usize>(a: &[f64; N], b: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|k| a[k] + b[k])
}

/// `a - b`, element by element.
pub(crate) fn minus<const N: usize>(a: &[f64; N], b: &[f64; N]) -> [f64; N] {
    std::array::from_fn(|k| a[k] - b[k])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-7
    }

    #[test]
    fn the_table_integrates_a_piecewise_linear_acceleration_exactly() {
        // a rises 0 → 10 over 1 s, then falls 3 m/s² a second to 4 at 3 s. By hand, with s
        // the time past 1 s: ∫a = 5t² to 1 s, then 5 + 10s − 1.5s² (19 at 3 s); ∫∫a = 5t³/3
        // to 1 s, then 10/6 + 5s + 5s² − 0.5s³ (10/6 + 26 at 3 s); ∫∫∫a = 5t⁴/12 to 1 s,
        // then 5/12 + (10/6)s + 2.5s² + (5/3)s³ − s⁴/8. (The ends are no kinks, so a is
        // read 1e-9 of a segment inside them: agreement to 1e-7.)
        let a = |t: f64| {
            if t <= 1.0 {
                10.0 * t
            } else {
                10.0 - 3.0 * (t - 1.0)
            }
        };
        let table = PushTable::new(&[0.0, 1.0, 3.0], &[1.0], a);
        let [a1, v1, p1, q1] = table.at(1.0, (0.0, 2.0));
        assert!(close(a1, 10.0) && close(v1, 5.0) && close(p1, 10.0 / 6.0));
        assert!(close(q1, 5.0 / 12.0));
        let [a2, v2, p2, q2] = table.at(2.0, (0.0, 3.0));
        assert!(close(a2, 7.0) && close(v2, 5.0 + 8.5));
        assert!(close(p2, 10.0 / 6.0 + 9.5));
        assert!(close(
            q2,
            5.0 / 12.0 + 10.0 / 6.0 + 2.5 + 5.0 / 3.0 - 1.0 / 8.0
        ));
        // A step ending at the last node sees the segment before it.
        let [a3, v3, p3, q3] = table.at(3.0, (0.0, 3.0));
        assert!(close(a3, 4.0) && close(v3, 19.0) && close(p3, 10.0 / 6.0 + 26.0));
        assert!(close(q3, 5.0 / 12.0 + 20.0 / 6.0 + 10.0 + 40.0 / 3.0 - 2.0));
        // Past the table: coasting at the impulse's velocity.
        let [a4, v4, p4, q4] = table.at(4.0, (3.0, 5.0));
        assert_eq!((a4, v4), (0.0, v3));
        assert!(close(p4 - p3, v3) && close(q4 - q3, p3 + 0.5 * v3));
        assert_eq!(table.at(-1.0, (-2.0, 0.0)), [0.0; 4]);
        // At the first node, its segment's start (a step from there sees that).
        let shifted = PushTable::new(&[1.0, 2.0], &[], |_| 3.0);
        assert_eq!(shifted.at(1.0, (1.0, 2.0)), [3.0, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn a_jump_is_read_on_each_side() {
        // 2 m/s² to 1 s, then 6: both limits at the node that is no kink.
        let a = |t: f64| if t < 1.0 { 2.0 } else { 6.0 };
        let table = PushTable::new(&[0.0, 1.0, 2.0], &[], a);
        assert_eq!(table.at(0.5, (0.0, 2.0))[0], 2.0);
        assert_eq!(table.at(1.0, (0.0, 1.0))[0], 2.0);
        assert_eq!(table.at(1.0, (1.0, 2.0))[0], 6.0);
        assert!((table.at(2.0, (1.0, 2.0))[1] - 8.0).abs() < 1e-12);
    }

    #[test]
    fn the_frame_starts_at_zero_and_moves_along_its_turning_direction() {
        // 3 m/s² from t₀ = 1 s along (0.6, 0.8), turning at (−0.8, 0.6) rad/s. Half a second
        // on: ∫a = 1.5 m/s, ∫∫a = 0.375 m, ∫a(s − t₀) = 3·0.5²/2 = 0.375 m/s and its
        // integral 3·0.5³/6 = 0.0625 m.
        let table = PushTable::new(&[0.0, 2.0], &[], |_| 3.0);
        let push = Push {
            position: [0.6, 0.8, 0.0, 0.0],
            velocity: [0.0, 0.0, 0.6, 0.8],
            position_rate: [-0.8, 0.6, 0.0, 0.0],
            velocity_rate: [0.0, 0.0, -0.8, 0.6],
        };
        let frame = Frame::new(&table, 1.0, push);
        let (gamma, rate) = frame.shift(1.0, (1.0, 2.0));
        assert_eq!(gamma, [0.0; 4]);
        assert_eq!(frame.rate_at_start(), rate);
        let (gamma, rate) = frame.shift(1.5, (1.0, 2.0));
        let expected_gamma = [
            0.6 * 0.375 - 0.8 * 0.0625,
            0.8 * 0.375 + 0.6 * 0.0625,
            0.6 * 1.5 - 0.8 * 0.375,
            0.8 * 1.5 + 0.6 * 0.375,
        ];
        // Γ' = (direction at t)·(a, ∫a): the direction at 1.5 s is (0.6 − 0.4, 0.8 + 0.3).
        let expected_rate = [
            0.6 * 1.5 - 0.8 * 0.375,
            0.8 * 1.5 + 0.6 * 0.375,
            0.2 * 3.0,
            1.1 * 3.0,
        ];
        for k in 0..4 {
            assert!((gamma[k] - expected_gamma[k]).abs() < 1e-12, "{gamma:?}");
            assert!((rate[k] - expected_rate[k]).abs() < 1e-12, "{rate:?}");
        }
    }
}
