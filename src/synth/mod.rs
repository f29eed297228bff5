//! [`PositiveReal`] admittance → [`Realisation`]: a network of springs,
//! dampers and inerters (and levers, when allowed) whose admittance equals
//! the target, checked by [`verify`] through the existing network algebra.
//!
//! Methods (docs/synthesis.md has worked examples):
//! - Foster I/II ([`foster`]): partial fractions of Q or 1/Q, for lossless
//!   functions and the spring–damper and inerter–damper analogues of RL/RC.
//! - Cauer I/II ([`cauer`]): continued fractions at ∞ or at 0.
//! - The Brune preamble ([`preamble`]): removal of poles at 0, ∞ and ±jω from
//!   Q or 1/Q, and of the minimum real part (a damper), until Q is a minimum
//!   function (Brune 1931; Eq. 5.17–5.30 of the thesis).
//! - The Brune cycle ([`brune`]): one section with a lever (ideal transformer).
//! - Bott–Duffin ([`bott_duffin`]): transformerless, via Richards' theorem
//!   (Bott & Duffin 1949).
//! - `auto`: a bounded search over the choices of the preamble (which side a
//!   pole or constant is removed from, Foster leaves, which cycle) for the
//!   fewest parts.
//!
//! All numerics run on Q(ρ ŝ)/μ, normalised so that frequencies and values
//! are near 1, which gives the tolerances in [`Tolerances`] an absolute
//! meaning.

pub mod bott_duffin;
pub mod brune;
pub mod cauer;
mod error;
pub mod foster;
pub mod func;
pub mod polish;
pub mod preamble;
pub mod tree;
mod verify;

use std::cell::{Cell, RefCell};

pub use error::SynthError;
pub use tree::{Counts, Edge, ElementValue, Graph, Section, Tree};
pub use verify::{
    eval_ratio, grid, max_relative_error, resonance_points, rounding_floor, verify, Verification,
    PIECE,
};

use verify::max_relative_error_tree;

use crate::algebra::{roots, Rational, C64};
use crate::pr::PositiveReal;

/// Synthesis methods.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Method {
    Auto,
    Foster,
    Cauer,
    Brune,
    BottDuffin,
}

impl Method {
    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Method::Auto => "auto",
            Method::Foster => "foster",
            Method::Cauer => "cauer",
            Method::Brune => "brune",
            Method::BottDuffin => "bott-duffin",
        }
    }
}

/// The decision tolerances, in the normalised variable (|Q̂| and the
/// frequencies of interest near 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// A root r with |Re r| ≤ axis·|r| is on the jω axis; |r| ≤ axis is at 0.
    pub axis: f64,
    /// A minimum of Re Q̂(jω), or a reactance, at most `zero` times the function's
    /// magnitude is zero.
    pub zero: f64,
    /// Largest relative mismatch of the re-derived admittance on the jω axis.
    pub verify: f64,
    /// The same at the target's pole and zero frequencies, where a lightly
    /// damped resonance amplifies the rounding of the element values by
    /// about 1/ζ (measured 5.4e-8 for a Brune network at ζ ≈ 1e-5): looser,
    /// yet it catches a network that misses the resonance (an O(1) error).
    pub resonance: f64,
}

impl Default for Tolerances {
    fn default() -> Tolerances {
        Tolerances {
            axis: 1e-8,
            zero: 1e-9,
            verify: 1e-8,
            resonance: 1e-6,
        }
    }
}

/// What to synthesise with.
#[derive(Debug, Clone, Copy)]
pub struct SynthParams {
    pub method: Method,
    pub allow_levers: bool,
    pub tol: Tolerances,
}

impl Default for SynthParams {
    fn default() -> SynthParams {
        SynthParams {
            method: Method::Auto,
            allow_levers: false,
            tol: Tolerances::default(),
        }
    }
}

/// A synthesised network before verification.
#[derive(Debug, Clone)]
pub struct Realisation {
    pub tree: Tree,
    /// The method that produced it (for `auto`, the one chosen).
    pub method: &'static str,
    /// The removal decisions, in order, for `--verbose`.
    pub steps: Vec<String>,
}

/// Which side of the function the role-impedance F stands for: the
/// admittance Q (sums of F are parallel connections) or the impedance 1/Q
/// (sums are series connections).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Side {
    Admittance,
    Impedance,
}

impl Side {
    pub fn flip(self) -> Side {
        match self {
            Side::Admittance => Side::Impedance,
            Side::Impedance => Side::Admittance,
        }
    }

    pub fn letter(self) -> &'static str {
        match self {
            Side::Admittance => "Q",
            Side::Impedance => "1/Q",
        }
    }

    /// The network whose F is the sum of the parts' F.
    pub fn sum(self, parts: Vec<Tree>) -> Tree {
        match self {
            Side::Admittance => Tree::parallel(parts),
            Side::Impedance => Tree::series(parts),
        }
    }

    /// The network whose 1/F is the sum of the parts' 1/F.
    pub fn par(self, parts: Vec<Tree>) -> Tree {
        self.flip().sum(parts)
    }

    /// F = L s.
    pub fn l(self, l: f64) -> Tree {
        match self {
            Side::Admittance => Tree::Inerter(l),
            Side::Impedance => Tree::Spring(1.0 / l),
        }
    }

    /// F = 1/(C s).
    pub fn c(self, c: f64) -> Tree {
        match self {
            Side::Admittance => Tree::Spring(1.0 / c),
            Side::Impedance => Tree::Inerter(c),
        }
    }

    /// F = R.
    pub fn r(self, r: f64) -> Tree {
        match self {
            Side::Admittance => Tree::Damper(r),
            Side::Impedance => Tree::Damper(1.0 / r),
        }
    }
}

/// Which cycle a minimum function gets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Cycle {
    BottDuffin,
    Brune,
    /// Either (search), Brune only with levers allowed.
    Any,
}

/// State shared by one synthesis run.
pub struct Ctx {
    pub tol: Tolerances,
    pub allow_levers: bool,
    pub cycle: Cycle,
    /// Whether to explore alternatives (auto) or take the first (greedy).
    pub search: bool,
    /// Remaining search expansions; greedy once spent.
    pub budget: Cell<usize>,
    /// Set when a minimum function needed a lever that was not allowed.
    pub needed_lever: RefCell<bool>,
}

impl Ctx {
    fn new(params: &SynthParams, cycle: Cycle, search: bool) -> Ctx {
        Ctx {
            tol: params.tol,
            allow_levers: params.allow_levers,
            cycle,
            search,
            budget: Cell::new(150),
            needed_lever: RefCell::new(false),
        }
    }

    /// Whether alternatives are still explored.
    pub fn exploring(&self) -> bool {
        self.search && self.budget.get() > 0
    }
}

/// A partial result: a network and the decisions that built it.
#[derive(Debug, Clone)]
pub struct Built {
    pub tree: Tree,
    pub steps: Vec<String>,
    pub bott_duffin: usize,
    pub brune: usize,
}

impl Built {
    pub fn leaf(tree: Tree, step: String) -> Built {
        Built {
            tree,
            steps: vec![step],
            bott_duffin: 0,
            brune: 0,
        }
    }

    pub fn cost(&self) -> usize {
        self.tree.counts().total()
    }
}

/// Frequency and magnitude scales of `q`: ρ from the roots, μ = |Q(jρ)|.
fn scales(q: &Rational) -> (f64, f64) {
    let mut logs = Vec::new();
    for z in roots(&q.num).into_iter().chain(roots(&q.den)) {
        if z.norm() > 0.0 {
            logs.push(z.norm().ln());
        }
    }
    let rho = if logs.is_empty() {
        1.0
    } else {
        (logs.iter().sum::<f64>() / logs.len() as f64).exp()
    };
    let mu = q.eval_c(C64::new(0.0, rho)).norm();
    let mu = if mu.is_finite() && mu > 0.0 { mu } else { 1.0 };
    (rho, mu)
}

/// Synthesises a positive-real admittance.
pub fn synthesise(pr: &PositiveReal, params: &SynthParams) -> Result<Realisation, SynthError> {
    let q = pr.q.clone();
    if q.num.is_zero() {
        return Err(SynthError::Zero);
    }
    let (rho, mu) = scales(&q);
    let qn = func::tidy(Rational::new(
        q.num.scale_s(rho).scale(1.0 / mu),
        q.den.scale_s(rho),
    ));
    let mut r = match params.method {
        Method::Foster => foster::foster(&qn, &params.tol)?,
        Method::Cauer => cauer::cauer(&qn, &params.tol)?,
        Method::Brune => greedy(&qn, params, Cycle::Brune, Side::Impedance, "brune")?,
        Method::BottDuffin => greedy(
            &qn,
            params,
            Cycle::BottDuffin,
            Side::Admittance,
            "bott-duffin",
        )?,
        Method::Auto => auto(&qn, params)?,
    };
    r.steps.insert(
        0,
        format!(
            "normalised: s = {rho:e} ŝ, Q = {mu:e} Q̂; tolerances: axis root |Re r| ≤ {:e}·|r| (|r| ≤ that: at 0), zero minimum or reactance ≤ {:e}·|Q̂|, verification ≤ {:e} relative",
            params.tol.axis, params.tol.zero, params.tol.verify
        ),
    );
    let omegas = grid(&qn, 200);
    let before = max_relative_error_tree(&r.tree, &qn, &omegas);
    if let (Some(e0), Some(e1)) = (before, polish::polish(&mut r.tree, &qn, &omegas)) {
        r.steps.push(format!(
            "polish (least squares on element values): max relative error {e0:.3e} → {e1:.3e}"
        ));
    }
    r.tree.map_values(&|kind, v| match kind {
        "spring" => v * rho * mu,
        "inerter" => v * mu / rho,
        _ => v * mu,
    });
    if !r.tree.all_positive() {
        return Err(SynthError::NonPositive { method: r.method });
    }
    Ok(r)
}

fn greedy(
    qn: &Rational,
    params: &SynthParams,
    cycle: Cycle,
    side: Side,
    name: &'static str,
) -> Result<Realisation, SynthError> {
    // The preamble from `side` first; if rounding in a removal decision
    // (a flat minimum of Re, a root near the axis) spoiled that result, from
    // the other side.
    let omegas = grid(qn, 200);
    let mut fallback = None;
    for start in [side, side.flip()] {
        let ctx = Ctx::new(params, cycle, false);
        let f = match start {
            Side::Admittance => qn.clone(),
            Side::Impedance => func::inv(qn),
        };
        let built = preamble::realise(&f, start, &ctx);
        if *ctx.needed_lever.borrow() && built.is_err() {
            return Err(SynthError::NeedsLever);
        }
        let r = built
            .and_then(|b| b.ok_or(SynthError::Zero))
            .map(|b| Realisation {
                tree: b.tree,
                method: name,
                steps: b.steps,
            });
        match r {
            Ok(r) => {
                let e = max_relative_error_tree(&r.tree, qn, &omegas).unwrap_or(f64::INFINITY);
                if e < 1e-10 {
                    return Ok(r);
                }
                match &fallback {
                    Some((fe, Ok(_))) if *fe <= e => {}
                    _ => fallback = Some((e, Ok(r))),
                }
            }
            Err(e) => {
                if fallback.is_none() {
                    fallback = Some((f64::INFINITY, Err(e)));
                }
            }
        }
    }
    fallback.map(|f| f.1).unwrap_or(Err(SynthError::Zero))
}

fn auto(qn: &Rational, params: &SynthParams) -> Result<Realisation, SynthError> {
    let mut candidates: Vec<Realisation> = Vec::new();
    let mut first_err = None;
    let ctx = Ctx::new(params, Cycle::Any, true);
    match preamble::realise(qn, Side::Admittance, &ctx) {
        Ok(Some(b)) => {
            let method = if b.brune > 0 {
                "brune"
            } else if b.bott_duffin > 0 {
                "bott-duffin"
            } else {
                "brune-preamble"
            };
            candidates.push(Realisation {
                tree: b.tree,
                method,
                steps: b.steps,
            });
        }
        Ok(None) => {}
        Err(e) => first_err = Some(e),
    }
    let mut others = vec![
        foster::foster(qn, &params.tol),
        cauer::cauer(qn, &params.tol),
        greedy(
            qn,
            params,
            Cycle::BottDuffin,
            Side::Admittance,
            "bott-duffin",
        ),
    ];
    if params.allow_levers {
        others.push(greedy(qn, params, Cycle::Brune, Side::Impedance, "brune"));
    }
    for r in others {
        match r {
            Ok(r) => candidates.push(r),
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
    }
    // A candidate whose own evaluation misses the target by more than
    // rounding is dropped here (the verification would refuse it).
    let omegas = grid(qn, 200);
    candidates.retain(|c| max_relative_error_tree(&c.tree, qn, &omegas).is_some_and(|e| e < 1e-6));
    candidates
        .into_iter()
        .filter(|c| c.tree.all_positive())
        .min_by_key(|c| c.tree.counts().total())
        .map(|mut c| {
            c.steps.insert(0, format!("auto: chose {}", c.method));
            c
        })
        .ok_or(first_err.unwrap_or(SynthError::Zero))
}
