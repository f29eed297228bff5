//! An adaptive, L-stable Rosenbrock–Wolfbrandt W-method of order 2 with an
//! embedded order-3 error estimate (Shampine & Reichelt 1997, "The MATLAB
//! ODE Suite", the ode23s pair), with a finite-difference Jacobian that is
//! reused across steps, dense output, and events located on the dense
//! output so that no step straddles a kink (tyre touchdown, strut stop).
//!
//! Because the order-2 solution is a W-method, any matrix in place of the
//! Jacobian keeps the order; a stale Jacobian only costs accuracy of the
//! error estimate, so it is refreshed after a rejection, after an event and
//! every [`IntegratorParams::jacobian_age`] accepted steps (default 50: on
//! the A220 stick model it halves the f evaluations of 20, and 8 costs
//! twice as many again; docs/simulator.md).

use super::iteration::IterationMatrix;

/// Why the right-hand side cannot be evaluated at a state.
#[derive(Debug, Clone, PartialEq)]
pub struct RhsError(pub String);

/// An ODE y' = f(y) (autonomous) with event functions.
pub trait OdeSystem {
    /// Number of states.
    fn dim(&self) -> usize;
    /// States whose value influences f; the rest are quadratures (not perturbed
    /// for the Jacobian).
    fn coupled(&self) -> usize {
        self.dim()
    }
    /// f(y); an error rejects the step (e.g. a strut beyond its stroke).
    fn rhs(&mut self, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError>;
    /// f(y) as the Jacobian's difference columns see it: a system may
    /// return a cheaper approximation (e.g. a frozen mass matrix), since a
    /// W-method keeps its order with any Jacobian. f itself by default.
    fn rhs_for_jacobian(&mut self, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        self.rhs(y, dy)
    }
    /// f(y) at the start and at each candidate end of a step, where a system
    /// may also record its output quantities (the last call before an
    /// observed step is at that step's end). The same f as [`OdeSystem::rhs`].
    fn rhs_at_end(&mut self, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        self.rhs(y, dy)
    }
    /// Event functions; a sign change of any is located and stepped onto.
    fn events(&self, _y: &[f64], _g: &mut Vec<f64>) {}
    /// A Jacobian cheaper than finite differences of every column, if the
    /// system has one: fills `jac` (row-major n × n, zeroed) at `y`, where
    /// `f0 = f(y)`, and returns the f evaluations it took. Any matrix keeps
    /// the method's order (a W-method); a poor one costs steps.
    fn jacobian(
        &mut self,
        _y: &[f64],
        _f0: &[f64],
        _jac: &mut [f64],
    ) -> Option<Result<usize, RhsError>> {
        None
    }
    /// Pure-integrator rows: each (i, j) declares f_i(y) = y_j exactly
    /// (e.g. q̇ = u), which lets the iteration matrix eliminate state i.
    fn integrators(&self) -> Vec<(usize, usize)> {
        Vec::new()
    }
    /// Weight of each state in the absolute tolerance (1 by default).
    fn scale(&self, _i: usize) -> f64 {
        1.0
    }
    /// An iteration matrix of the system's own, exploiting its structure
    /// (e.g. a modal airframe's diagonal plus interface coupling), if it
    /// has one for its current Jacobian; the dense `IterationMatrix`
    /// otherwise. Asked again at every use, after [`OdeSystem::jacobian`].
    fn iteration(&mut self) -> Option<&mut dyn Iteration> {
        None
    }
}

/// W = I − hγJ for a Jacobian J, ready to solve W x = b.
pub trait Iteration {
    /// Takes a new row-major n × n Jacobian; the next factor uses it.
    fn set_jacobian(&mut self, jac: &[f64]);
    /// Factors W for hγ; `false` when it is singular.
    fn factor(&mut self, hg: f64) -> bool;
    /// Overwrites `x` with W⁻¹ x, after a successful factor.
    fn solve(&mut self, x: &mut [f64]);
}

/// The system's own iteration matrix if it has one, else `dense`.
fn iteration<'a, S: OdeSystem>(
    sys: &'a mut S,
    dense: &'a mut IterationMatrix,
) -> &'a mut dyn Iteration {
    match sys.iteration() {
        Some(own) => own,
        None => dense,
    }
}

/// Integrator settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntegratorParams {
    pub rtol: f64,
    pub atol: f64,
    /// First step (s); `None` picks one from the tolerance.
    pub h0: Option<f64>,
    pub h_max: f64,
    pub max_steps: usize,
    /// Accepted steps after which the Jacobian is recomputed.
    pub jacobian_age: usize,
}

impl Default for IntegratorParams {
    fn default() -> Self {
        IntegratorParams {
            rtol: 1e-3,
            atol: 1e-3,
            h0: None,
            h_max: f64::INFINITY,
            max_steps: 200_000,
            jacobian_age: 50,
        }
    }
}

/// Counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct IntegratorInfo {
    pub steps: usize,
    pub rejected: usize,
    pub rhs_evals: usize,
    pub jacobians: usize,
    /// LU factorisations of the iteration matrix.
    pub factorisations: usize,
    pub events: usize,
}

/// Why an integration stopped early.
#[derive(Debug, Clone, PartialEq)]
pub struct IntegratorError {
    /// Time of the last accepted state (s).
    pub t: f64,
    pub cause: String,
}

impl std::fmt::Display for IntegratorError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "integration failed at t = {:.6} s: {}",
            self.t, self.cause
        )
    }
}

const D: f64 = 0.292_893_218_813_452_5; // 1/(2 + √2)

/// Step-size factors proposed after an accepted step within which the step
/// is kept as it is, so that the iteration matrix's factorisation is reused.
const HOLD: std::ops::RangeInclusive<f64> = 0.95..=1.15;
const E32: f64 = 7.414_213_562_373_095; // 6 + √2

/// One accepted step with its continuous extensions.
pub struct Dense<'a> {
    pub t0: f64,
    pub h: f64,
    pub y0: &'a [f64],
    /// The state at the step's end, t0 + h.
    pub y1: &'a [f64],
    k1: &'a [f64],
    k2: &'a [f64],
}

impl Dense<'_> {
    /// The state at t in [t0, t0 + h] (order-2 continuous extension).
    pub fn at(&self, t: f64, out: &mut [f64]) {
        let th = ((t - self.t0) / self.h).clamp(0.0, 1.0);
        let a = th * (1.0 - th) / (1.0 - 2.0 * D);
        let b = th * (th - 2.0 * D) / (1.0 - 2.0 * D);
        for (i, o) in out.iter_mut().enumerate() {
            *o = self.y0[i] + self.h * (a * self.k1[i] + b * self.k2[i]);
        }
    }
}

/// Integrates from `t0` to `t1`, calling `observe` after every accepted step.
pub fn integrate<S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t1: f64,
    p: &IntegratorParams,
    mut observe: impl FnMut(&Dense<'_>),
) -> Result<(Vec<f64>, IntegratorInfo), IntegratorError> {
    integrate_while(sys, t0, y0, t1, p, |d, _| {
        observe(d);
        true
    })
}

/// As [`integrate`], but stops after the first accepted step for which
/// `observe` returns false (the state returned is the one at its end).
/// `observe` also gets the system, as the step left it: its last
/// evaluation was f at the step's end.
pub fn integrate_while<S: OdeSystem>(
    sys: &mut S,
    t0: f64,
    y0: &[f64],
    t1: f64,
    p: &IntegratorParams,
    mut observe: impl FnMut(&Dense<'_>, &mut S) -> bool,
) -> Result<(Vec<f64>, IntegratorInfo), IntegratorError> {
    let n = sys.dim();
    let nc = sys.coupled().min(n);
    let mut info = IntegratorInfo::default();
    let mut t = t0;
    let mut y = y0.to_vec();
    let fail = |t: f64, cause: String| IntegratorError { t, cause };
    let mut f0 = vec![0.0; n];
    sys.rhs_at_end(&y, &mut f0)
        .map_err(|e| fail(t, format!("initial state: {}", e.0)))?;
    info.rhs_evals += 1;
    let scale: Vec<f64> = (0..n).map(|i| sys.scale(i)).collect();
    let mut jac = vec![0.0; n * n];
    let mut jac_age = usize::MAX;
    // The iteration matrix, and the h it was factored for (`None`: stale).
    let mut lu = IterationMatrix::new(n, nc, &sys.integrators());
    let mut lu_h: Option<f64> = None;
    let (mut k1, mut k2, mut k3) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (mut f1, mut f2) = (vec![0.0; n], vec![0.0; n]);
    let (mut ytmp, mut ynew) = (vec![0.0; n], vec![0.0; n]);
    let mut g_old = Vec::new();
    let mut g_new = Vec::new();
    sys.events(&y, &mut g_old);
    let span = t1 - t0;
    let mut h =
        p.h0.unwrap_or(span.abs() * p.rtol.cbrt() * 0.01)
            .min(p.h_max);
    let h_min = 1e-14 * span.abs().max(1.0);
    let mut last_reject_cause = String::new();
    let mut fresh_jac_rejected = 0usize;
    let mut onto_event = false;
    let trace = std::env::var_os("LGNC_TRACE").is_some();
    while t < t1 {
        if info.steps + info.rejected >= p.max_steps {
            return Err(fail(t, format!("more than {} steps", p.max_steps)));
        }
        if h < h_min {
            let cause = if last_reject_cause.is_empty() {
                "the step size fell below the smallest allowed".to_string()
            } else {
                format!("step size underflow: {last_reject_cause}")
            };
            return Err(fail(t, cause));
        }
        let mut final_step = false;
        if t + h >= t1 {
            h = t1 - t;
            final_step = true;
        }
        if jac_age >= p.jacobian_age {
            jac.iter_mut().for_each(|v| *v = 0.0);
            let evals = match sys.jacobian(&y, &f0, &mut jac) {
                Some(own) => own,
                None => fd_columns(sys, &y, &f0, 0..nc, &mut jac),
            }
            .map_err(|e| fail(t, format!("Jacobian: {}", e.0)))?;
            info.rhs_evals += evals;
            info.jacobians += 1;
            jac_age = 0;
            iteration(sys, &mut lu).set_jacobian(&jac);
            lu_h = None;
        }
        // W = I − h d J, refactored only when h or J changed.
        if lu_h != Some(h) {
            lu_h = iteration(sys, &mut lu).factor(h * D).then_some(h);
            info.factorisations += 1;
        }
        if lu_h.is_none() {
            h *= 0.25;
            last_reject_cause = "singular iteration matrix".into();
            info.rejected += 1;
            continue;
        }
        // Stages.
        k1.copy_from_slice(&f0);
        iteration(sys, &mut lu).solve(&mut k1);
        for i in 0..n {
            ytmp[i] = y[i] + 0.5 * h * k1[i];
        }
        let stage = sys.rhs(&ytmp, &mut f1).and_then(|_| {
            for i in 0..n {
                k2[i] = f1[i] - k1[i];
            }
            iteration(sys, &mut lu).solve(&mut k2);
            for i in 0..n {
                k2[i] += k1[i];
                ynew[i] = y[i] + h * k2[i];
            }
            sys.rhs_at_end(&ynew, &mut f2)
        });
        info.rhs_evals += 2;
        if let Err(e) = stage {
            last_reject_cause = e.0;
            info.rejected += 1;
            h *= 0.25;
            continue;
        }
        for i in 0..n {
            k3[i] = f2[i] - E32 * (k2[i] - f1[i]) - 2.0 * (k1[i] - f0[i]);
        }
        iteration(sys, &mut lu).solve(&mut k3);
        let mut err = 0.0;
        for i in 0..n {
            let e = h / 6.0 * (k1[i] - 2.0 * k2[i] + k3[i]);
            let sc = p.atol * scale[i] + p.rtol * y[i].abs().max(ynew[i].abs());
            err += (e / sc).powi(2);
        }
        let err = (err / n as f64).sqrt();
        if trace {
            let mut worst = (0, 0.0);
            for i in 0..n {
                let e = h / 6.0 * (k1[i] - 2.0 * k2[i] + k3[i]);
                let sc = p.atol * scale[i] + p.rtol * y[i].abs().max(ynew[i].abs());
                if (e / sc).abs() > worst.1 {
                    worst = (i, (e / sc).abs());
                }
            }
            eprintln!("t={t:.9} h={h:.3e} err={err:.3e} worst={worst:?} jac_age={jac_age}");
        }
        if !err.is_finite() || err > 1.0 {
            info.rejected += 1;
            onto_event = false;
            last_reject_cause = if err.is_finite() {
                format!("error estimate {err:.3e} above tolerance")
            } else {
                "non-finite state".into()
            };
            if jac_age > 0 {
                jac_age = usize::MAX;
                fresh_jac_rejected = 0;
            } else {
                fresh_jac_rejected += 1;
            }
            let fac = if err.is_finite() {
                (0.8 * err.powf(-1.0 / 3.0)).clamp(0.1, 0.8)
            } else {
                0.25
            };
            h *= fac;
            continue;
        }
        // Events: step onto the first sign change.
        sys.events(&ynew, &mut g_new);
        let dense = Dense {
            t0: t,
            h,
            y0: &y,
            y1: &ynew,
            k1: &k1,
            k2: &k2,
        };
        // A step already shortened onto an event is accepted even if the
        // recomputed crossing falls a little inside it.
        if !onto_event {
            if let Some(te) = first_event(sys, &dense, &g_old, &g_new, &mut ytmp) {
                if te - t > 1e-3 * h && te < t + h * (1.0 - 1e-6) {
                    h = te - t;
                    onto_event = true;
                    continue;
                }
            }
        }
        onto_event = false;
        let crossed = g_old
            .iter()
            .zip(&g_new)
            .any(|(a, b)| (*a < 0.0) != (*b < 0.0));
        let go_on = observe(&dense, sys);
        info.steps += 1;
        t = if final_step { t1 } else { t + h };
        y.copy_from_slice(&ynew);
        f0.copy_from_slice(&f2);
        std::mem::swap(&mut g_old, &mut g_new);
        jac_age = jac_age.saturating_add(1);
        if crossed {
            info.events += 1;
            jac_age = usize::MAX;
        }
        let _ = fresh_jac_rejected;
        let fac = if err > 0.0 {
            (0.8 * err.powf(-1.0 / 3.0)).clamp(0.2, 5.0)
        } else {
            5.0
        };
        // A small change is not worth a new factorisation.
        if !HOLD.contains(&fac) {
            h = (h * fac).min(p.h_max);
        }
        last_reject_cause.clear();
        if !go_on {
            break;
        }
    }
    Ok((y, info))
}

/// The earliest root of an event function that changes sign over the step,
/// on the dense output: the first time past it within 1e-12 of the step.
/// Regula falsi with the Illinois modification (the end that stays put has
/// its value halved), which takes ~10 event evaluations per root where
/// bisection took ~40; a bracket that does not halve falls back to
/// bisection, so it never takes longer than bisection's 50 rounds.
fn first_event<S: OdeSystem>(
    sys: &S,
    d: &Dense<'_>,
    g0: &[f64],
    g1: &[f64],
    buf: &mut [f64],
) -> Option<f64> {
    let mut best: Option<f64> = None;
    let mut g = Vec::new();
    for (i, (a, b)) in g0.iter().zip(g1).enumerate() {
        if (*a < 0.0) == (*b < 0.0) {
            continue;
        }
        // The bracket, each end with the event's value there.
        let (mut lo, mut hi) = ((d.t0, *a), (d.t0 + d.h, *b));
        let neg_lo = *a < 0.0;
        // The event at t, and whether t is on the low end's side.
        let mut at = |t: f64| {
            d.at(t, buf);
            sys.events(buf, &mut g);
            ((g[i] < 0.0) == neg_lo, (t, g[i]))
        };
        // Which end moved last: −1 low, +1 high, 0 none yet.
        let mut last = 0i8;
        for _ in 0..50 {
            let width = hi.0 - lo.0;
            if width <= 1e-12 * d.h {
                break;
            }
            let secant = (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1);
            let t = if secant.is_finite() && secant > lo.0 && secant < hi.0 {
                secant
            } else {
                0.5 * (lo.0 + hi.0)
            };
            match at(t) {
                (true, p) => {
                    lo = p;
                    if last == -1 {
                        hi.1 *= 0.5;
                    }
                    last = -1;
                }
                (false, p) => {
                    hi = p;
                    if last == 1 {
                        lo.1 *= 0.5;
                    }
                    last = 1;
                }
            }
            // A bracket that did not halve gets a bisection step as well.
            if hi.0 - lo.0 > 0.5 * width && hi.0 - lo.0 > 1e-12 * d.h {
                match at(0.5 * (lo.0 + hi.0)) {
                    (true, p) => lo = p,
                    (false, p) => hi = p,
                }
                last = 0;
            }
        }
        let hi = hi.0;
        best = Some(best.map_or(hi, |b: f64| b.min(hi)));
    }
    best
}

/// Forward-difference columns `cols` of the Jacobian (the others are left
/// as they are); returns the f evaluations taken.
pub(crate) fn fd_columns<S: OdeSystem>(
    sys: &mut S,
    y: &[f64],
    f0: &[f64],
    cols: impl Iterator<Item = usize>,
    jac: &mut [f64],
) -> Result<usize, RhsError> {
    let n = y.len();
    let mut yp = y.to_vec();
    let mut fp = vec![0.0; n];
    let mut evals = 0;
    for j in cols {
        let dj = 1.5e-8 * y[j].abs().max(sys.scale(j)).max(1e-6);
        yp[j] = y[j] + dj;
        sys.rhs_for_jacobian(&yp, &mut fp)?;
        yp[j] = y[j];
        evals += 1;
        for i in 0..n {
            jac[i * n + j] = (fp[i] - f0[i]) / dj;
        }
    }
    Ok(evals)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x'' = −ω² x − 2ζω x', an underdamped oscillator.
    struct Osc {
        w: f64,
        z: f64,
    }
    impl OdeSystem for Osc {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&mut self, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
            dy[0] = y[1];
            dy[1] = -self.w * self.w * y[0] - 2.0 * self.z * self.w * y[1];
            Ok(())
        }
        fn events(&self, y: &[f64], g: &mut Vec<f64>) {
            g.clear();
            g.push(y[0] - 0.05);
        }
    }

    fn exact(w: f64, z: f64, v0: f64, t: f64) -> f64 {
        let wd = w * (1.0 - z * z).sqrt();
        v0 / wd * (-z * w * t).exp() * (wd * t).sin()
    }

    #[test]
    fn oscillator_known_answer_and_order() {
        let (w, z) = (10.0, 0.1);
        let mut errs = Vec::new();
        for tol in [1e-4, 1e-6, 1e-8] {
            let mut sys = Osc { w, z };
            let p = IntegratorParams {
                rtol: tol,
                atol: tol,
                ..Default::default()
            };
            let (y, info) = integrate(&mut sys, 0.0, &[0.0, 1.0], 2.0, &p, |_| {}).expect("ok");
            let e = (y[0] - exact(w, z, 1.0, 2.0)).abs();
            assert!(info.events >= 1, "x = 0.05 is crossed");
            errs.push(e);
        }
        // Tolerance 1e-8: global error below 1e-5 of the amplitude (0.1).
        assert!(errs[2] < 1e-6, "{errs:?}");
        assert!(errs[0] > errs[1] && errs[1] > errs[2], "{errs:?}");
    }

    #[test]
    fn events_are_located_to_the_bracket_tolerance() {
        // With k1 = k2 = 1 the dense output is y = t − t0 exactly, so each
        // event's root is known: g₀ = eᵗ − 1.5 (ln 1.5), g₁ = 0.9 − t³
        // (0.9^⅓), and g₂ = t − 0.999 999 near the step's end. The root
        // finder must return a time just past the earliest root, by at most
        // 1e-12 of the step.
        struct Curves(usize);
        impl OdeSystem for Curves {
            fn dim(&self) -> usize {
                1
            }
            fn rhs(&mut self, _y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
                dy[0] = 1.0;
                Ok(())
            }
            fn events(&self, y: &[f64], g: &mut Vec<f64>) {
                g.clear();
                let t = y[0];
                for (i, v) in [t.exp() - 1.5, 0.9 - t.powi(3), t - 0.999_999]
                    .into_iter()
                    .enumerate()
                {
                    // Only the chosen event changes sign over the step.
                    g.push(if i == self.0 { v } else { 1.0 });
                }
            }
        }
        let one = [1.0];
        let d = Dense {
            t0: 0.0,
            h: 1.0,
            y0: &[0.0],
            y1: &one,
            k1: &one,
            k2: &one,
        };
        for (k, root) in [(0, 1.5f64.ln()), (1, 0.9f64.cbrt()), (2, 0.999_999)] {
            let sys = Curves(k);
            let (mut g0, mut g1) = (Vec::new(), Vec::new());
            sys.events(&[0.0], &mut g0);
            sys.events(&[1.0], &mut g1);
            let mut buf = [0.0];
            let te = first_event(&sys, &d, &g0, &g1, &mut buf).expect("a crossing");
            assert!(
                te >= root && te - root <= 1e-12,
                "event {k}: {te} against {root}"
            );
        }
    }

    #[test]
    fn stiff_decay_takes_large_steps() {
        struct Stiff;
        impl OdeSystem for Stiff {
            fn dim(&self) -> usize {
                2
            }
            fn rhs(&mut self, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
                dy[0] = -1e6 * (y[0] - y[1].cos());
                dy[1] = 1.0;
                Ok(())
            }
        }
        let p = IntegratorParams::default();
        let (y, info) = integrate(&mut Stiff, 0.0, &[0.0, 0.0], 10.0, &p, |_| {}).expect("ok");
        assert!((y[0] - 10f64.cos()).abs() < 1e-3);
        assert!(info.steps < 2000, "{info:?}");
    }

    #[test]
    fn rhs_failure_is_reported_with_time() {
        struct Blow;
        impl OdeSystem for Blow {
            fn dim(&self) -> usize {
                1
            }
            fn rhs(&mut self, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
                if y[0] >= 1.0 {
                    return Err(RhsError("beyond the stroke".into()));
                }
                dy[0] = 1.0;
                Ok(())
            }
        }
        let e = integrate(
            &mut Blow,
            0.0,
            &[0.0],
            5.0,
            &IntegratorParams::default(),
            |_| {},
        )
        .expect_err("fails");
        assert!((e.t - 1.0).abs() < 1e-6, "{e}");
        assert!(e.cause.contains("beyond the stroke"), "{e}");
    }
}
