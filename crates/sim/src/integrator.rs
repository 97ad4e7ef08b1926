//! Explicit Runge–Kutta integrators as Butcher tableaux run by one routine: Euler and RK4 with
//! a fixed step, Dormand–Prince 5(4) with error control. No allocation: stages live in a
//! fixed array.

use std::fmt;
use std::str::FromStr;

/// A Butcher tableau with at most 7 stages; `error` holds b − b̂ for embedded pairs.
struct Tableau {
    c: &'static [f64],
    a: &'static [&'static [f64]],
    b: &'static [f64],
    error: Option<&'static [f64]>,
    /// The last stage is f(t + h, y_new): the next step's first.
    fsal: bool,
}

const EULER: Tableau = Tableau {
    c: &[0.0],
    a: &[&[]],
    b: &[1.0],
    error: None,
    fsal: false,
};

const RK4: Tableau = Tableau {
    c: &[0.0, 0.5, 0.5, 1.0],
    a: &[&[], &[0.5], &[0.0, 0.5], &[0.0, 0.0, 1.0]],
    b: &[1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    error: None,
    fsal: false,
};

/// Dormand & Prince (1980), the 5th-order solution propagated.
const DP45: Tableau = Tableau {
    c: &[0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
    a: &[
        &[],
        &[1.0 / 5.0],
        &[3.0 / 40.0, 9.0 / 40.0],
        &[44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0],
        &[
            19372.0 / 6561.0,
            -25360.0 / 2187.0,
            64448.0 / 6561.0,
            -212.0 / 729.0,
        ],
        &[
            9017.0 / 3168.0,
            -355.0 / 33.0,
            46732.0 / 5247.0,
            49.0 / 176.0,
            -5103.0 / 18656.0,
        ],
        &[
            35.0 / 384.0,
            0.0,
            500.0 / 1113.0,
            125.0 / 192.0,
            -2187.0 / 6784.0,
            11.0 / 84.0,
        ],
    ],
    b: &[
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
        0.0,
    ],
    error: Some(&[
        71.0 / 57600.0,
        0.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ]),
    fsal: true,
};

/// Bogacki & Shampine (1989), the 3rd-order solution propagated: three evaluations a step,
/// for loose tolerances and steps cut short by a thrust curve's points.
const BS23: Tableau = Tableau {
    c: &[0.0, 0.5, 0.75, 1.0],
    a: &[
        &[],
        &[0.5],
        &[0.0, 0.75],
        &[2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0],
    ],
    b: &[2.0 / 9.0, 1.0 / 3.0, 4.0 / 9.0, 0.0],
    error: Some(&[-5.0 / 72.0, 1.0 / 12.0, 1.0 / 9.0, -1.0 / 8.0]),
    fsal: true,
};

/// Which integrator.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Forward Euler, fixed step (order 1).
    Euler,
    /// Classical Runge–Kutta, fixed step (order 4).
    Rk4,
    /// Dormand–Prince 5(4), adaptive step.
    Dp45,
    /// Bogacki–Shampine 3(2), adaptive step.
    Bs23,
}

impl Method {
    /// Every method's name, as [`FromStr`] takes it.
    pub const NAMES: [&'static str; 4] = ["euler", "rk4", "dp45", "bs23"];

    /// True for the adaptive methods.
    pub fn is_adaptive(self) -> bool {
        matches!(self, Method::Dp45 | Method::Bs23)
    }

    /// The order of the error estimate's lower solution plus one: the exponent's
    /// denominator in the step-size controller.
    fn controller_order(self) -> f64 {
        match self {
            Method::Bs23 => 3.0,
            _ => 5.0,
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Method::Euler => "euler",
            Method::Rk4 => "rk4",
            Method::Dp45 => "dp45",
            Method::Bs23 => "bs23",
        })
    }
}

impl FromStr for Method {
    type Err = String;

    /// ```
    /// use thrust_sim::Method;
    /// assert_eq!("RK4".parse::<Method>(), Ok(Method::Rk4));
    /// assert!("leapfrog".parse::<Method>().unwrap_err().contains("euler, rk4, dp45"));
    /// ```
    fn from_str(text: &str) -> Result<Method, String> {
        match text.to_ascii_lowercase().as_str() {
            "euler" => Ok(Method::Euler),
            "rk4" => Ok(Method::Rk4),
            "dp45" | "dopri5" | "rk45" => Ok(Method::Dp45),
            "bs23" | "ode23" => Ok(Method::Bs23),
            _ => Err(format!(
                "unknown integrator \"{text}\"; use one of {}",
                Method::NAMES.join(", ")
            )),
        }
    }
}

/// Step counts of a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepStats {
    /// Steps kept.
    pub accepted: u64,
    /// Steps refused by error control.
    pub rejected: u64,
    /// Evaluations of the derivative.
    pub evaluations: u64,
}

/// The integrator and its (rtol, atol).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Control {
    pub method: Method,
    pub tolerances: (f64, f64),
    /// An event's state taken from the step's cubic Hermite interpolant instead of the step
    /// integrated again to its instant.
    pub interpolated_events: bool,
}

/// A step's outcome: the new state, the scaled error norm (adaptive method; ≤ 1 is
/// acceptable), and the derivative at both ends (for dense output and the next step).
pub(crate) struct Step<const N: usize> {
    pub y: [f64; N],
    pub error: f64,
    pub f_start: [f64; N],
    pub f_end: [f64; N],
}

/// One step of `method` from (t, y) with step h. `f_start`, when known (the previous step's
/// end in a smooth stretch, or a rejected attempt from the same point), saves the first
/// evaluation; the end derivative is the last stage for Dormand–Prince (first same as last),
/// one more evaluation otherwise.
pub(crate) fn step<const N: usize>(
    control: Control,
    derivative: &impl Fn(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    h: f64,
    stats: &mut StepStats,
    f_start: Option<&[f64; N]>,
) -> Step<N> {
    // One copy of the routine per method: with its tableau a constant, the stage loops
    // unroll and the zero coefficients drop out.
    let tolerances = control.tolerances;
    match control.method {
        Method::Euler => step_with(&EULER, tolerances, derivative, (t, y, h), stats, f_start),
        Method::Rk4 => step_with(&RK4, tolerances, derivative, (t, y, h), stats, f_start),
        Method::Dp45 => step_with(&DP45, tolerances, derivative, (t, y, h), stats, f_start),
        Method::Bs23 => step_with(&BS23, tolerances, derivative, (t, y, h), stats, f_start),
    }
}

/// [`step`] with the tableau `tableau` at (rtol, atol) `tolerances`.
#[inline(always)]
fn step_with<const N: usize>(
    tableau: &'static Tableau,
    tolerances: (f64, f64),
    derivative: &impl Fn(f64, &[f64; N]) -> [f64; N],
    (t, y, h): (f64, &[f64; N], f64),
    stats: &mut StepStats,
    f_start: Option<&[f64; N]>,
) -> Step<N> {
    let mut stages = [[0.0; N]; 7];
    for (i, &c) in tableau.c.iter().enumerate() {
        if i == 0
            && let Some(known) = f_start
        {
            stages[0] = *known;
            continue;
        }
        let mut input = *y;
        for (j, &a) in tableau.a[i].iter().enumerate() {
            if a != 0.0 {
                for (value, stage) in input.iter_mut().zip(&stages[j]) {
                    *value += h * a * stage;
                }
            }
        }
        stages[i] = derivative(t + c * h, &input);
        stats.evaluations += 1;
    }
    let mut next = *y;
    for (i, &b) in tableau.b.iter().enumerate() {
        for (value, stage) in next.iter_mut().zip(&stages[i]) {
            *value += h * b * stage;
        }
    }
    let error = match tableau.error {
        None => 0.0,
        Some(weights) => {
            let (rtol, atol) = tolerances;
            let mut sum = 0.0;
            for k in 0..N {
                let estimate: f64 = weights.iter().zip(&stages).map(|(w, s)| h * w * s[k]).sum();
                let scale = atol + rtol * y[k].abs().max(next[k].abs());
                sum += (estimate / scale).powi(2);
            }
            (sum / N as f64).sqrt()
        }
    };
    let f_end = if tableau.fsal {
        stages[tableau.c.len() - 1]
    } else {
        stats.evaluations += 1;
        derivative(t + h, &next)
    };
    Step {
        y: next,
        error,
        f_start: stages[0],
        f_end,
    }
}

/// The time derivative of [`dense`] at `tau`.
pub(crate) fn dense_rate<const N: usize>(
    y0: &[f64; N],
    f0: &[f64; N],
    y1: &[f64; N],
    f1: &[f64; N],
    h: f64,
    tau: f64,
) -> [f64; N] {
    if h <= 0.0 {
        return *f1;
    }
    let s = tau / h;
    let s2 = s * s;
    let (d00, d10, d01, d11) = (
        (6.0 * s2 - 6.0 * s) / h,
        3.0 * s2 - 4.0 * s + 1.0,
        (-6.0 * s2 + 6.0 * s) / h,
        3.0 * s2 - 2.0 * s,
    );
    let mut out = [0.0; N];
    for k in 0..N {
        out[k] = d00 * y0[k] + d10 * f0[k] + d01 * y1[k] + d11 * f1[k];
    }
    out
}

/// The cubic Hermite state at `tau` into a step of length `h` from (y0, f0) to (y1, f1): the
/// dense output used to locate events inside a step without integrating again.
pub(crate) fn dense<const N: usize>(
    y0: &[f64; N],
    f0: &[f64; N],
    y1: &[f64; N],
    f1: &[f64; N],
    h: f64,
    tau: f64,
) -> [f64; N] {
    if h <= 0.0 {
        return *y1;
    }
    let s = tau / h;
    let (s2, s3) = (s * s, s * s * s);
    let (h00, h10, h01, h11) = (
        2.0 * s3 - 3.0 * s2 + 1.0,
        s3 - 2.0 * s2 + s,
        -2.0 * s3 + 3.0 * s2,
        s3 - s2,
    );
    let mut out = [0.0; N];
    for k in 0..N {
        out[k] = h00 * y0[k] + h10 * h * f0[k] + h01 * y1[k] + h11 * h * f1[k];
    }
    out
}

/// One value by cubic Hermite between (t0, y0, slope m0) and (t1, y1, slope m1) at `t`: the
/// same basis as [`dense`], for recorded samples.
pub(crate) fn hermite(t0: f64, t1: f64, y0: f64, y1: f64, m0: f64, m1: f64, t: f64) -> f64 {
    let h = t1 - t0;
    if h <= 0.0 {
        return y1;
    }
    dense(&[y0], &[m0], &[y1], &[m1], h, t - t0)[0]
}

/// The instants a step must end at (curve points, burnout, ejection...), sorted, and the
/// next one ahead.
pub(crate) struct Breakpoints {
    times: Vec<f64>,
    next: usize,
}

impl Breakpoints {
    /// From `times` after `t0`, with `guard_s` (the time guard) last.
    pub fn new(times: impl Iterator<Item = f64>, t0: f64, guard_s: f64) -> Breakpoints {
        let mut times: Vec<f64> = times.filter(|&t| t > t0 && t < guard_s).collect();
        times.push(guard_s);
        // Mostly in order already (a curve's points): sorted only when not.
        if !times.is_sorted_by(|a, b| a <= b) {
            times.sort_by(f64::total_cmp);
        }
        times.dedup();
        Breakpoints { times, next: 0 }
    }

    /// Every breakpoint, the guard last.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// Drops the breakpoints `drop` picks (never the guard), asked of each in order.
    pub fn remove(&mut self, mut drop: impl FnMut(f64) -> bool) {
        let guard = self.times.pop();
        self.times.retain(|&t| !drop(t));
        self.times.extend(guard);
    }

    /// The first breakpoint after `t` (the guard once they are all behind).
    pub fn after(&mut self, t: f64) -> f64 {
        while self.next < self.times.len() && self.times[self.next] <= t {
            self.next += 1;
        }
        match (self.times.get(self.next), self.times.last()) {
            (Some(&next), _) => next,
            (None, Some(&last)) => last,
            (None, None) => t,
        }
    }
}

/// What the [`Stepper`] steps: a derivative over a step's bounds and the event functions
/// watched inside it.
pub(crate) trait Stepped<const N: usize> {
    /// Names the events.
    type Event: Copy + PartialEq;

    /// d(y)/dt at (t, y) for a step over `bounds`.
    fn derivative(&self, t: f64, y: &[f64; N], bounds: (f64, f64)) -> [f64; N];

    /// The function whose zero is `event`, with the derivative there when known.
    fn event_value(
        &self,
        event: Self::Event,
        t: f64,
        y: &[f64; N],
        f: Option<&[f64; N]>,
        bounds: (f64, f64),
    ) -> f64;

    /// True when `event` is crossed upwards, false when downwards.
    fn rising(&self, event: Self::Event) -> bool;

    /// False for an event that changes nothing where it happens (a peak): with interpolated
    /// events, a step passes it and reports its state ([`Advanced::passed`]) instead of ending
    /// there.
    fn ends_step(&self, _event: Self::Event) -> bool {
        true
    }

    /// False when a step that passed `event` must end there after all, seeing its end
    /// state `y` at `t` (what follows the event is not watched before it).
    fn may_pass(&self, _event: Self::Event, _t: f64, _y: &[f64; N], _bounds: (f64, f64)) -> bool {
        true
    }
}

/// Where one accepted step ended: at `target`, at the earliest state event, or after a
/// full step.
pub(crate) struct Advanced<const N: usize, C> {
    pub t: f64,
    pub y: [f64; N],
    /// The derivative at the end (for the next step, when the forces do not change there).
    pub f_end: [f64; N],
    /// The event the step was cut at.
    pub event: Option<C>,
    /// The events the step passed without ending there, before its end: each with its
    /// instant and the interpolant's state there.
    pub passed: Vec<(C, f64, [f64; N])>,
}

/// Steps a state through time for a flight model: step-size control, rejected steps,
/// first-same-as-last reuse, and state events located on the dense output of each accepted
/// step, then integrated exactly to.
pub(crate) struct Stepper<const N: usize, C> {
    control: Control,
    dt_s: f64,
    h: f64,
    f_here: Option<[f64; N]>,
    /// The event the last step was cut at, and when: at that instant the event function is
    /// zero to the root-finder's tolerance, possibly still on the near side, and the same
    /// crossing must not be found again.
    last_event: Option<(C, f64)>,
    pub stats: StepStats,
}

impl<const N: usize, C: Copy + PartialEq> Stepper<N, C> {
    pub fn new(control: Control, dt_s: f64) -> Stepper<N, C> {
        Stepper {
            control,
            dt_s,
            h: dt_s,
            f_here: None,
            last_event: None,
            stats: StepStats::default(),
        }
    }

    /// Steps on with `method` from now (its step size carried over).
    pub fn switch_to(&mut self, method: Method) {
        self.control.method = method;
    }

    /// Steps on at (rtol, atol) `tolerances` from now.
    pub fn set_tolerances(&mut self, tolerances: (f64, f64)) {
        self.control.tolerances = tolerances;
    }

    /// Rewrites the derivative the next step would start from, if one is kept (the state
    /// changing frame: see [`crate::impulse_frame`]).
    pub fn map_kept(&mut self, rewrite: impl FnOnce(&[f64; N]) -> [f64; N]) {
        if let Some(f) = &mut self.f_here {
            *f = rewrite(f);
        }
    }

    /// The next adaptive step tries `h_s` (the forces changed their time scale: a canopy
    /// opened).
    pub fn try_step(&mut self, h_s: f64) {
        if h_s > 0.0 && h_s.is_finite() {
            self.h = h_s;
        }
    }

    /// The state was moved outside the stepper: the next step evaluates afresh.
    pub fn forget(&mut self) {
        self.f_here = None;
        self.last_event = None;
    }

    /// The derivative at (t, y) the next step starts from: the one kept, else `model`'s over
    /// `bounds`, evaluated now and kept.
    pub fn derivative_here(
        &mut self,
        t: f64,
        y: &[f64; N],
        model: &impl Stepped<N>,
        bounds: (f64, f64),
    ) -> [f64; N] {
        if let Some(f) = self.f_here {
            return f;
        }
        let f = model.derivative(t, y, bounds);
        self.stats.evaluations += 1;
        self.f_here = Some(f);
        f
    }

    /// The next step may start from `f`, the derivative at the current state (an event
    /// that changed nothing in the forces).
    pub fn keep(&mut self, f: [f64; N]) {
        self.f_here = Some(f);
    }

    /// One accepted step from (t, y), not past `target`, of `model`, watching the events
    /// `watched`: the earliest one crossed inside the step ends it there.
    pub fn advance(
        &mut self,
        t: f64,
        y: &[f64; N],
        target: f64,
        model: &impl Stepped<N, Event = C>,
        watched: impl Iterator<Item = C>,
    ) -> Advanced<N, C> {
        let adaptive = self.control.method.is_adaptive();
        let mut refused = false;
        let (h_try, h_step, bounds, result) = loop {
            let h_try = if adaptive { self.h } else { self.dt_s };
            let h_step = h_try.min(target - t);
            let bounds = (t, t + h_step);
            let f = |time: f64, state: &[f64; N]| model.derivative(time, state, bounds);
            let result = step(
                self.control,
                &f,
                t,
                y,
                h_step,
                &mut self.stats,
                self.f_here.as_ref(),
            );
            if adaptive && result.error > 1.0 {
                self.stats.rejected += 1;
                refused = true;
                self.h = next_step_size(self.control.method, h_step, result.error).max(1e-12);
                self.f_here = Some(result.f_start);
                continue;
            }
            break (h_try, h_step, bounds, result);
        };
        self.stats.accepted += 1;
        let mut earliest: Option<(C, f64)> = None;
        let mut passed: Vec<(C, f64, [f64; N])> = Vec::new();
        let just_found = self.last_event.filter(|&(_, at)| at == t).map(|(c, _)| c);
        for crossing in watched.filter(|&c| Some(c) != just_found) {
            let before = model.event_value(crossing, t, y, Some(&result.f_start), bounds);
            let after =
                model.event_value(crossing, bounds.1, &result.y, Some(&result.f_end), bounds);
            let crossed = if model.rising(crossing) {
                before < 0.0 && after >= 0.0
            } else {
                before > 0.0 && after <= 0.0
            };
            if !crossed {
                continue;
            }
            // The interpolant's own slope stands for the derivative there: a peak's instant
            // then costs no evaluation of the model.
            let at = |tau: f64| {
                let state = dense(y, &result.f_start, &result.y, &result.f_end, h_step, tau);
                let rate = dense_rate(y, &result.f_start, &result.y, &result.f_end, h_step, tau);
                model.event_value(crossing, t + tau, &state, Some(&rate), bounds)
            };
            let tau = find_root(at, h_step, before, after);
            if self.control.interpolated_events
                && !model.ends_step(crossing)
                && model.may_pass(crossing, bounds.1, &result.y, bounds)
            {
                let state = dense(y, &result.f_start, &result.y, &result.f_end, h_step, tau);
                passed.push((crossing, t + tau, state));
                continue;
            }
            if earliest.is_none_or(|(_, best)| tau < best) {
                earliest = Some((crossing, tau));
            }
        }
        let f = |time: f64, state: &[f64; N]| model.derivative(time, state, bounds);
        let (t_next, y_next, f_end) = match earliest {
            Some((_, tau)) if self.control.interpolated_events => {
                let state = dense(y, &result.f_start, &result.y, &result.f_end, h_step, tau);
                let rate = dense_rate(y, &result.f_start, &result.y, &result.f_end, h_step, tau);
                (t + tau, state, rate)
            }
            Some((_, tau)) => {
                let cut = step(
                    self.control,
                    &f,
                    t,
                    y,
                    tau,
                    &mut self.stats,
                    Some(&result.f_start),
                );
                (t + tau, cut.y, cut.f_end)
            }
            None => (t + h_step, result.y, result.f_end),
        };
        if adaptive && earliest.is_none() {
            self.h = if h_step < h_try {
                h_try
            } else if refused {
                // Just cut back: no growth straight away (Hairer, Nørsett & Wanner, II.4).
                next_step_size(self.control.method, h_step, result.error).min(h_step)
            } else {
                next_step_size(self.control.method, h_step, result.error)
            };
        }
        // What the step passed after the event it ends at, the next step finds again.
        passed.retain(|&(_, at, _)| at < t_next);
        let at_target =
            earliest.is_none() && (target - t_next).abs() <= 1e-12 * target.abs().max(1.0);
        // A breakpoint or an event starts the next step afresh, unless `keep` says otherwise.
        self.f_here = (earliest.is_none() && !at_target).then_some(f_end);
        self.last_event = earliest.map(|(c, _)| (c, t_next));
        Advanced {
            t: if at_target { target } else { t_next },
            y: y_next,
            f_end,
            event: earliest.map(|(c, _)| c),
            passed,
        }
    }
}

/// The step fraction τ in (0, h] where `value` crosses zero, by the Illinois method, to
/// 1e-10 s.
pub(crate) fn find_root(value: impl Fn(f64) -> f64, h: f64, at_zero: f64, at_h: f64) -> f64 {
    find_root_to(value, h, at_zero, at_h, 1e-10)
}

/// [`find_root`] to `tolerance`, s.
pub(crate) fn find_root_to(
    value: impl Fn(f64) -> f64,
    h: f64,
    at_zero: f64,
    at_h: f64,
    tolerance: f64,
) -> f64 {
    let (mut a, mut fa, mut b, mut fb) = (0.0, at_zero, h, at_h);
    let mut side = 0;
    for _ in 0..200 {
        if (b - a).abs() < tolerance {
            break;
        }
        let c = if fb != fa {
            b - fb * (b - a) / (fb - fa)
        } else {
            0.5 * (a + b)
        };
        let c = if c <= a.min(b) || c >= a.max(b) {
            0.5 * (a + b)
        } else {
            c
        };
        let fc = value(c);
        if fc == 0.0 {
            return c;
        }
        if (fc > 0.0) == (fb > 0.0) {
            b = c;
            fb = fc;
            if side == -1 {
                fa *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            fa = fc;
            if side == 1 {
                fb *= 0.5;
            }
            side = 1;
        }
    }
    // The end where the crossing has happened.
    if (fb <= 0.0) == (at_h <= 0.0) { b } else { a }
}

/// The next step size after an error norm of `error` (Hairer's controller, of the method's
/// order).
pub(crate) fn next_step_size(method: Method, h: f64, error: f64) -> f64 {
    let factor = if error == 0.0 {
        5.0
    } else {
        (0.9 * error.powf(-1.0 / method.controller_order())).clamp(0.2, 5.0)
    };
    h * factor
}

#[cfg(test)]
mod tests {
    use super::*;

    /// y' = y from 0 to 1: e, with each method's order of accuracy.
    fn exponential(method: Method, steps: u32) -> f64 {
        let f = |_t: f64, y: &[f64; 1]| [y[0]];
        let mut y = [1.0];
        let h = 1.0 / f64::from(steps);
        let mut stats = StepStats::default();
        for i in 0..steps {
            let control = Control {
                method,
                tolerances: (1e-9, 1e-9),
                interpolated_events: false,
            };
            y = step(control, &f, f64::from(i) * h, &y, h, &mut stats, None).y;
        }
        y[0]
    }

    /// x'' = −x from (x, v) = (0, 1): x = sin t. Watched: the peak of x (v falls through
    /// zero at π/2), which changes nothing, and x falling through −1/2 (at 7π/6), which ends
    /// a step.
    struct Oscillator;

    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Watch {
        Peak,
        Cut,
    }

    impl Stepped<2> for Oscillator {
        type Event = Watch;

        fn derivative(&self, _t: f64, y: &[f64; 2], _bounds: (f64, f64)) -> [f64; 2] {
            [y[1], -y[0]]
        }

        fn event_value(
            &self,
            event: Watch,
            _t: f64,
            y: &[f64; 2],
            _f: Option<&[f64; 2]>,
            _bounds: (f64, f64),
        ) -> f64 {
            match event {
                Watch::Peak => y[1],
                Watch::Cut => y[0] + 0.5,
            }
        }

        fn rising(&self, _event: Watch) -> bool {
            false
        }

        fn ends_step(&self, event: Watch) -> bool {
            event == Watch::Cut
        }
    }

    #[test]
    fn an_interpolated_peak_is_passed_and_a_cut_ends_the_step() {
        use std::f64::consts::PI;
        let control = Control {
            method: Method::Dp45,
            tolerances: (1e-8, 1e-8),
            interpolated_events: true,
        };
        let mut stepper = Stepper::<2, Watch>::new(control, 0.1);
        let (mut t, mut y) = (0.0, [0.0, 1.0]);
        let mut peaks = Vec::new();
        let cut = loop {
            let advanced = stepper.advance(
                t,
                &y,
                10.0,
                &Oscillator,
                [Watch::Peak, Watch::Cut].into_iter(),
            );
            peaks.extend(advanced.passed.iter().map(|&(_, at, state)| (at, state)));
            (t, y) = (advanced.t, advanced.y);
            if advanced.event.is_some() {
                assert_eq!(advanced.event, Some(Watch::Cut));
                break t;
            }
        };
        // One peak, at π/2 with x = 1 (the interpolant's accuracy), inside a step: no step
        // ended there.
        assert_eq!(peaks.len(), 1, "{peaks:?}");
        let (at, state) = peaks[0];
        assert!((at - PI / 2.0).abs() < 1e-6, "{at}");
        assert!(
            (state[0] - 1.0).abs() < 1e-6 && state[1].abs() < 1e-6,
            "{state:?}"
        );
        assert!((cut - 7.0 * PI / 6.0).abs() < 1e-6, "{cut}");
        assert!((y[0] + 0.5).abs() < 1e-6);
    }

    #[test]
    fn orders_of_accuracy() {
        let e = std::f64::consts::E;
        let ratio = |m: Method| (exponential(m, 50) - e).abs() / (exponential(m, 100) - e).abs();
        assert!((ratio(Method::Euler) - 2.0).abs() < 0.05);
        assert!((ratio(Method::Rk4) - 16.0).abs() < 0.5);
        assert!((ratio(Method::Dp45) - 32.0).abs() < 3.0);
    }
}
