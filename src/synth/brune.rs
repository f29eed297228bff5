//! Minimum impedance Z with Z(jω0) = jX → one Brune section (Brune 1931):
//! L1 = X/ω0; 1/(Z − L1 s) has poles at ±jω0, removed as a shunt L2 in
//! series with C2; the rest has a pole at ∞, L3 s; Z3 of degree n − 2
//! remains. L1 L2 + L2 L3 + L3 L1 = 0, so one of L1, L3 is negative and the
//! tee is a perfectly coupled pair Lp = L1 + L2, Ls = L2 + L3, M = L2: a
//! magnetising spring 1/Lp across the primary of a lever of ratio Lp/M.
//!
//! Mechanically (impedance role: inductor ↔ spring 1/L, capacitor ↔
//! inerter C), between terminals a and g with nodes p and o:
//! spring(1/Lp) a–p; lever(Lp/M) from (a, p) to (o, p); inerter(C2) p–g;
//! Z3 o–g.

use crate::algebra::{Poly, Rational, C64};

use super::func::{self, deg, div_pair};
use super::{preamble, Built, Ctx, Section, Side, SynthError, Tree};

/// One Brune section for the minimum impedance `z` with Re z(jω0) = 0.
pub fn cycle(z: &Rational, w0: f64, ctx: &Ctx) -> Result<Built, SynthError> {
    let fail = |s: &str| SynthError::Numerical {
        step: format!("Brune cycle: {s}"),
    };
    let jw = C64::new(0.0, w0);
    let x = z.eval_c(jw).im;
    let l1 = x / w0;
    let n1 = func::csub(&z.num, &(&Poly::s() * &z.den).scale(l1));
    let m = div_pair(&n1, w0);
    let two_k = (z.den.eval_c(jw) / (jw * m.eval_c(jw))).re;
    if !func::positive(two_k) {
        return Err(fail("the shunt residue is not positive"));
    }
    let l2 = 1.0 / two_k;
    let c2 = two_k / (w0 * w0);
    let p = div_pair(&func::csub(&z.den, &(&Poly::s() * &m).scale(two_k)), w0);
    let mut pc = p.coeffs().to_vec();
    pc.truncate(deg(&m));
    let p = Poly::new(pc);
    if p.is_zero() {
        return Err(fail("the series remainder vanished"));
    }
    let l3 = m.leading() / p.leading();
    let mut z3c = func::csub(&m, &(&Poly::s() * &p).scale(l3))
        .coeffs()
        .to_vec();
    z3c.truncate(deg(&p) + 1);
    let z3 = func::tidy(Rational::new(Poly::new(z3c), p));
    let (lp, ls, mu) = (l1 + l2, l2 + l3, l2);
    if !(func::positive(lp) && func::positive(ls)) {
        return Err(fail("the coupled inductances are not positive"));
    }
    let rest = preamble::realise(&z3, Side::Impedance, ctx)?;
    let mut edges = vec![(Tree::Spring(1.0 / lp), 0, 2), (Tree::Inerter(c2), 2, 1)];
    let mut steps = vec![format!(
        "1/Q: Brune section L1 = {l1:e}, L2 = {l2:e}, C2 = {c2:e}, L3 = {l3:e}; lever ratio {:e}",
        lp / mu
    )];
    let (mut bd, mut br) = (0, 1);
    let o = match rest {
        Some(r) => {
            edges.push((r.tree, 3, 1));
            steps.extend(r.steps);
            bd += r.bott_duffin;
            br += r.brune;
            3
        }
        None => 1,
    };
    let section = Section {
        nodes: if o == 3 { 4 } else { 3 },
        edges,
        levers: vec![(lp / mu, [0, 2, o, 2])],
    };
    Ok(Built {
        tree: Tree::Section(Box::new(section)),
        steps,
        bott_duffin: bd,
        brune: br,
    })
}
