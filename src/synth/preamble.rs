//! The Brune preamble as a removal engine: a role function F (Q or 1/Q, see
//! [`Side`]) → network. Each step removes, from F or from 1/F, every pole on
//! the jω axis (0 and ∞ included: inerters, springs and spring–inerter
//! pairs), or else the minimum of Re F(jω) (a damper), until F is a minimum
//! function, which goes to a Brune or Bott–Duffin cycle. Every removal
//! leaves a positive-real remainder of lower degree or with a new axis pole,
//! so the recursion ends (Guillemin, *Synthesis of Passive Networks*, ch. 9).
//!
//! In search mode (`auto`) every choice is tried and the network with the
//! fewest parts kept, until the expansion budget is spent.

use crate::algebra::{Poly, Rational, C64};

use super::func::{self, AxisPoles, Extremum};
use super::{bott_duffin, brune, foster, Built, Ctx, Cycle, Side, SynthError};

/// A magnitude scale of F for the zero decisions: the largest |F| at a few points.
pub fn magnitude(f: &Rational) -> f64 {
    [0.0, 0.1, 1.0, 10.0]
        .iter()
        .map(|w| f.eval_c(C64::new(0.0, *w)).norm())
        .filter(|m| m.is_finite())
        .fold(0.0, f64::max)
        .max(1e-300)
}

/// Realises F on `side`; `None` when F ≡ 0 (nothing to add to the role sum).
pub fn realise(f: &Rational, side: Side, ctx: &Ctx) -> Result<Option<Built>, SynthError> {
    realise_at(f, side, ctx, None)
}

/// [`realise`], where `minimum` is the ω at which a just-removed minimum of
/// Re F(jω) was taken: Re F(jω) = 0 there to rounding, and re-locating it
/// from the remainder would cost digits (a flat minimum is ill-conditioned).
fn realise_at(
    f: &Rational,
    side: Side,
    ctx: &Ctx,
    minimum: Option<f64>,
) -> Result<Option<Built>, SynthError> {
    ctx.budget.set(ctx.budget.get().saturating_sub(1));
    if f.num.is_zero() {
        return Ok(None);
    }
    if let Some(c) = func::constant_value(f) {
        if !(c > 0.0 && c.is_finite()) {
            return Err(SynthError::Numerical {
                step: format!("a constant remainder {c:e} is not positive"),
            });
        }
        return Ok(Some(Built::leaf(
            side.r(c),
            format!("{} = {c:e}: a damper", side.letter()),
        )));
    }
    let own = func::axis_poles(f, &ctx.tol);
    let g = func::inv(f);
    let other = func::axis_poles(&g, &ctx.tol);
    let mut options: Vec<Choice<'_>> = Vec::new();
    if !own.is_empty() {
        let own = own.clone();
        options.push(Box::new(move || remove_axis(f, side, &own, ctx)));
    }
    if !other.is_empty() {
        let g = g.clone();
        let other = other.clone();
        options.push(Box::new(move || remove_axis(&g, side.flip(), &other, ctx)));
    }
    if options.is_empty() {
        if let Some(w0) = minimum {
            return cycle(f, side, w0, ctx);
        }
        if ctx.exploring() {
            options.push(Box::new(move || Ok(foster::real_poles(f, side, &ctx.tol))));
            let g = g.clone();
            options.push(Box::new(move || {
                Ok(foster::real_poles(&g, side.flip(), &ctx.tol))
            }));
        }
        let (r, at) = func::min_real_part(f);
        let m = magnitude(f);
        if r > ctx.tol.zero * m {
            options.push(Box::new(move || remove_min(f, side, r, at, ctx)));
            let g = g.clone();
            options.push(Box::new(move || {
                let (r, at) = func::min_real_part(&g);
                if r > ctx.tol.zero * magnitude(&g) {
                    remove_min(&g, side.flip(), r, at, ctx)
                } else {
                    Ok(None)
                }
            }));
        } else {
            if r < -1e-6 * m {
                return Err(SynthError::Numerical {
                    step: format!(
                        "Re {}(jω) reaches {r:e} (normalised) after the removals",
                        side.letter()
                    ),
                });
            }
            let Extremum::Interior(w0) = at else {
                // F(0) or F(∞) is zero within tolerance: a zero the degree
                // count missed (a rounded-off coefficient). Make it exact
                // and remove the pole of 1/F there.
                let mut c = f.num.coeffs().to_vec();
                if at == Extremum::Zero {
                    c[0] = 0.0;
                } else {
                    c.truncate(func::deg(&f.den));
                }
                let g = func::inv(&Rational::new(Poly::new(c), f.den.clone()));
                let poles = func::axis_poles(&g, &ctx.tol);
                if poles.is_empty() {
                    return Err(SynthError::Numerical {
                        step: format!("Re {}(jω) vanishes at an end of the axis", side.letter()),
                    });
                }
                let mut b = remove_axis(&g, side.flip(), &poles, ctx)?;
                if let Some(b) = b.as_mut() {
                    b.steps.insert(
                        0,
                        format!(
                            "{}: |F| ≤ {:e}·|F| at ω = {}: taken as a zero there",
                            side.letter(),
                            ctx.tol.zero,
                            if at == Extremum::Zero { "0" } else { "∞" }
                        ),
                    );
                }
                return Ok(b);
            };
            return cycle(f, side, w0, ctx);
        }
    }
    choose(options, ctx)
}

/// One way to continue: a deferred removal.
type Choice<'a> = Box<dyn Fn() -> Result<Option<Built>, SynthError> + 'a>;

/// Runs the first option (greedy) or all of them (search), keeping the
/// cheapest success; options that return `None` do not apply.
fn choose(options: Vec<Choice<'_>>, ctx: &Ctx) -> Result<Option<Built>, SynthError> {
    let mut best: Option<Built> = None;
    let mut first_err = None;
    for opt in &options {
        match opt() {
            Ok(Some(b)) => {
                if best.as_ref().is_none_or(|x| b.cost() < x.cost()) {
                    best = Some(b);
                }
            }
            Ok(None) => {}
            Err(e) => {
                first_err.get_or_insert(e);
            }
        }
        if best.is_some() && !ctx.exploring() {
            break;
        }
    }
    match (best, first_err) {
        (Some(b), _) => Ok(Some(b)),
        (None, Some(e)) => Err(e),
        (None, None) => Err(SynthError::Numerical {
            step: "no removal applies".to_string(),
        }),
    }
}

/// Removes every axis pole of F (on `side`) and realises the remainder.
pub fn remove_axis(
    f: &Rational,
    side: Side,
    poles: &AxisPoles,
    ctx: &Ctx,
) -> Result<Option<Built>, SynthError> {
    let (parts, steps, rest) = axis_terms(f, side, poles)?;
    let mut built = Built {
        tree: side.sum(parts.clone()),
        steps,
        bott_duffin: 0,
        brune: 0,
    };
    if let Some(r) = realise(&rest, side, ctx)? {
        built.tree = side.sum(parts.into_iter().chain([r.tree]).collect());
        built.steps.extend(r.steps);
        built.bott_duffin += r.bott_duffin;
        built.brune += r.brune;
    }
    Ok(Some(built))
}

/// The element terms of F's axis poles and the remainder.
pub fn axis_terms(
    f: &Rational,
    side: Side,
    poles: &AxisPoles,
) -> Result<(Vec<Tree_>, Vec<String>, Rational), SynthError> {
    let bad = |what: String| SynthError::Numerical {
        step: format!("the residue of {} at {what} is not positive", side.letter()),
    };
    let mut f = f.clone();
    let mut parts = Vec::new();
    let mut steps = Vec::new();
    let l = side.letter();
    if let Some(b) = poles.infinity {
        if !func::positive(b) {
            return Err(bad("∞".into()));
        }
        parts.push(side.l(b));
        steps.push(format!("{l}: pole at ∞, residue {b:e}"));
        f = func::remove_infinity(&f, b);
    }
    if poles.zero.is_some() {
        let k = f.num.eval(0.0) / {
            let mut c = f.den.coeffs().to_vec();
            c[0] = 0.0;
            Poly::new(c).shift_down(1).eval(0.0)
        };
        if !func::positive(k) {
            return Err(bad("0".into()));
        }
        parts.push(side.c(1.0 / k));
        steps.push(format!("{l}: pole at 0, residue {k:e}"));
        f = func::remove_zero(&f);
    }
    for (w, k2) in &poles.pairs {
        if !func::positive(*k2) {
            return Err(bad(format!("±j{w:e}")));
        }
        parts.push(side.par(vec![side.l(k2 / (w * w)), side.c(1.0 / k2)]));
        steps.push(format!("{l}: poles at ±j{w:e}, 2K = {k2:e}"));
        f = func::remove_pair(&f, *w, *k2);
    }
    Ok((parts, steps, f))
}

type Tree_ = super::Tree;

/// Removes the constant r = min Re F(jω) and realises the remainder.
fn remove_min(
    f: &Rational,
    side: Side,
    r: f64,
    at: Extremum,
    ctx: &Ctx,
) -> Result<Option<Built>, SynthError> {
    let rest = func::remove_constant(f, r, at);
    let wh = match at {
        Extremum::Zero => "ω = 0".to_string(),
        Extremum::Infinity => "ω = ∞".to_string(),
        Extremum::Interior(w) => format!("ω = {w:e}"),
    };
    let mut built = Built::leaf(
        side.r(r),
        format!(
            "{}: min Re = {r:e} at {wh} (above {:e}·|F|): a damper",
            side.letter(),
            ctx.tol.zero
        ),
    );
    let hint = match at {
        Extremum::Interior(w) => Some(w),
        _ => None,
    };
    if let Some(rb) = realise_at(&rest, side, ctx, hint)? {
        built.tree = side.sum(vec![built.tree, rb.tree]);
        built.steps.extend(rb.steps);
        built.bott_duffin += rb.bott_duffin;
        built.brune += rb.brune;
    }
    Ok(Some(built))
}

/// F is a minimum function: Re F(jω0) = 0.
fn cycle(f: &Rational, side: Side, w0: f64, ctx: &Ctx) -> Result<Option<Built>, SynthError> {
    let fw = f.eval_c(C64::new(0.0, w0));
    let m = magnitude(f);
    let note = format!(
        "{}: minimum function, Re = 0 at ω0 = {w0:e}, X = {:e}",
        side.letter(),
        fw.im
    );
    if fw.im.abs() <= ctx.tol.zero * m {
        // F(jω0) = 0: a zero pair the root finder left off the axis.
        let n1 = func::div_pair(&f.num, w0);
        let g = func::tidy(Rational::new(
            f.den.clone(),
            &n1 * &Poly::new(vec![w0 * w0, 0.0, 1.0]),
        ));
        let poles = func::axis_poles(&g, &ctx.tol);
        let mut b = remove_axis(&g, side.flip(), &poles, ctx)?;
        if let Some(b) = b.as_mut() {
            b.steps.insert(
                0,
                format!("{note}: |X| ≤ {:e}·|F|, a zero pair", ctx.tol.zero),
            );
        }
        return Ok(b);
    }
    let mut options: Vec<Choice<'_>> = Vec::new();
    if ctx.cycle != Cycle::Brune {
        options.push(Box::new(move || {
            let r = if fw.im > 0.0 {
                bott_duffin::cycle(f, side, w0, ctx)
            } else {
                bott_duffin::cycle(&func::inv(f), side.flip(), w0, ctx)
            };
            r.map(|mut b| {
                b.steps.insert(0, note.clone());
                Some(b)
            })
        }));
    }
    if ctx.cycle != Cycle::BottDuffin {
        if ctx.allow_levers {
            let note = format!("{}: minimum function, Re = 0 at ω0 = {w0:e}", side.letter());
            options.push(Box::new(move || {
                let r = match side {
                    Side::Impedance => brune::cycle(f, w0, ctx),
                    Side::Admittance => brune::cycle(&func::inv(f), w0, ctx),
                };
                r.map(|mut b| {
                    b.steps.insert(0, note.clone());
                    Some(b)
                })
            }));
        } else if ctx.cycle == Cycle::Brune {
            *ctx.needed_lever.borrow_mut() = true;
            return Err(SynthError::NeedsLever);
        }
    }
    choose(options, ctx)
}
