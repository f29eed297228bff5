//! Bode diagrams of admittances Q(s) in kg/s (N·s/m): a logarithmic
//! frequency grid in Hz, magnitude `20 log10 |Q(j 2π f)|` in dB of kg/s,
//! unwrapped phase in degrees, the natural frequencies of poles and zeros
//! (`|p|/2π`, one per conjugate pair; pole–zero pairs within
//! [`DISPLAY_CANCEL_TOL`] cancelled, see [`shown`]), and CSV and JSON
//! writers. The SVG rendering is in `render::bode` (the output layer).
//! Stachiw (2020) shows such plots for the converged networks of Table 6.2
//! in Figures 5.5 and 6.1.

use std::f64::consts::PI;

use serde::Serialize;

use crate::algebra::{cancel_near_pairs, roots_bounded, Rational, Shown, C64, DISPLAY_CANCEL_TOL};
use crate::network::graph::Graph;

/// The default frequency range in Hz, as in Figures 5.5 and 6.1.
pub const DEFAULT_RANGE_HZ: (f64, f64) = (0.1, 100.0);

/// Default grid density: points per decade.
pub const DEFAULT_POINTS_PER_DECADE: usize = 200;

/// A pole or zero and where it acts: one entry per real root or conjugate pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Root {
    /// The root in the upper half plane (or on the real axis), rad/s.
    pub s: [f64; 2],
    /// Natural frequency `|s|/2π` in Hz (0 for a root at the origin).
    pub frequency_hz: f64,
    /// Damping ratio `−Re s/|s|` (1 for a real negative root; NaN at the origin).
    pub damping: f64,
}

impl Root {
    fn of(z: C64) -> Root {
        let wn = z.norm();
        Root {
            s: [z.re, z.im],
            frequency_hz: wn / (2.0 * PI),
            damping: if wn > 0.0 { -z.re / wn } else { f64::NAN },
        }
    }
}

/// One curve: a network or target evaluated on the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: String,
    /// `20 log10 |Q|`, Q in kg/s; `-inf` where Q(jω) = 0 exactly.
    pub magnitude_db: Vec<f64>,
    /// Unwrapped phase of Q(jω) in degrees.
    pub phase_deg: Vec<f64>,
    /// Poles, ascending natural frequency.
    pub poles: Vec<Root>,
    /// Zeros, ascending natural frequency.
    pub zeros: Vec<Root>,
}

/// Several curves on one frequency grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Bode {
    /// Ascending frequencies in Hz.
    pub frequency_hz: Vec<f64>,
    pub series: Vec<Series>,
}

/// A logarithmically spaced grid from `from` to `to` Hz (both included),
/// `per_decade` points per decade (at least two points in all).
pub fn log_grid(from: f64, to: f64, per_decade: usize) -> Vec<f64> {
    let (a, b) = (from.log10(), to.log10());
    let n = (((b - a) * per_decade.max(1) as f64).ceil() as usize).max(1);
    (0..=n)
        .map(|i| {
            if i == n {
                to
            } else {
                10f64.powf(a + (b - a) * i as f64 / n as f64)
            }
        })
        .collect()
}

/// `20 log10 |Q(j 2π f)|` in dB of kg/s.
pub fn magnitude_db(q: &Rational, f_hz: f64) -> f64 {
    20.0 * q.eval_jw(2.0 * PI * f_hz).norm().log10()
}

/// The phase of `Q(j 2π f)` in degrees, unwrapped along `freqs`.
///
/// Each value is `arg Q(jω)` (from [`Rational::eval_jw`]) plus a multiple of
/// 360°. The multiple is taken from the factored form
/// `arg k + Σ arg(jω − z) − Σ arg(jω − p)`, which is continuous in ω except
/// at roots on the imaginary axis. There a zero is taken as the limit of a
/// lightly damped one, so it adds +180°, and a pole adds −180°. A grid-only
/// unwrap cannot tell +180° from −180° at such a jump. Finally the curve is
/// shifted by a multiple of 360° so that its first value lies in (−180°, 180°].
pub fn phase_unwrapped(q: &Rational, freqs: &[f64]) -> Vec<f64> {
    let zeros = q.zeros();
    let poles = q.poles();
    let lead = q.num.leading() / q.den.leading();
    let gain_arg = if lead < 0.0 { PI } else { 0.0 };
    let mut out: Vec<f64> = freqs
        .iter()
        .map(|&f| {
            let w = 2.0 * PI * f;
            let exact = q.eval_jw(w).arg();
            let guide = gain_arg + zeros.iter().map(|z| factor_arg(*z, w)).sum::<f64>()
                - poles.iter().map(|p| factor_arg(*p, w)).sum::<f64>();
            let k = ((guide - exact) / (2.0 * PI)).round();
            (exact + 2.0 * PI * k).to_degrees()
        })
        .collect();
    if let Some(&first) = out.first() {
        // Moves `first` into (−180°, 180°].
        let mut shift = 360.0 * (first / 360.0).round();
        if first - shift <= -180.0 {
            shift -= 360.0;
        }
        for v in &mut out {
            *v -= shift;
        }
    }
    out
}

/// A continuous branch of `arg(jω − z)` in radians: in [−π/2, π/2] for a root
/// in the closed left half plane (rising by π as ω passes Im z), and in
/// (π/2, 3π/2) for a right-half-plane root (falling by π).
fn factor_arg(z: C64, w: f64) -> f64 {
    let scale = z.norm().max(w.abs()).max(f64::MIN_POSITIVE);
    let re = if z.re.abs() <= 1e-9 * scale {
        0.0
    } else {
        z.re
    };
    let dy = w - z.im;
    if re <= 0.0 {
        // jω − z = (−re) + j dy with −re ≥ 0.
        if re == 0.0 {
            match dy.partial_cmp(&0.0) {
                Some(std::cmp::Ordering::Greater) => PI / 2.0,
                Some(std::cmp::Ordering::Less) => -PI / 2.0,
                _ => 0.0,
            }
        } else {
            dy.atan2(-re)
        }
    } else {
        PI - (dy / re).atan()
    }
}

/// One entry per real root or conjugate pair (the member with Im ≥ 0),
/// ascending natural frequency.
pub fn natural_frequencies(roots: &[C64]) -> Vec<Root> {
    let mut out: Vec<Root> = roots
        .iter()
        .filter(|z| z.im >= 0.0)
        .map(|z| Root::of(*z))
        .collect();
    out.sort_by(|a, b| a.frequency_hz.total_cmp(&b.frequency_hz));
    out
}

/// `q` as shown: its poles and zeros with the pole–zero pairs within
/// [`DISPLAY_CANCEL_TOL`] cancelled ([`cancel_near_pairs`]), which a
/// network's admittance formed from its element values carries as near
/// pairs split by rounding.
pub fn shown(q: &Rational) -> Shown {
    let q = q.clone().reduce_s().monic();
    let (poles, zeros) = (roots_bounded(&q.den), roots_bounded(&q.num));
    cancel_near_pairs(&q, &poles, &zeros, DISPLAY_CANCEL_TOL)
}

/// The natural frequencies of the roots of `shown`.
fn markers(shown: &[crate::algebra::Root]) -> Vec<Root> {
    natural_frequencies(&shown.iter().map(|r| r.z).collect::<Vec<C64>>())
}

/// The curve of `q` (cancelled and made monic first) on `freqs`; its
/// markers from [`shown`].
pub fn series(name: &str, q: &Rational, freqs: &[f64]) -> Series {
    let marked = shown(q);
    let q = q.cancel().monic();
    Series {
        name: name.to_string(),
        magnitude_db: freqs.iter().map(|&f| magnitude_db(&q, f)).collect(),
        phase_deg: phase_unwrapped(&q, freqs),
        poles: markers(&marked.poles),
        zeros: markers(&marked.zeros),
    }
}

/// The curve of a network on `freqs`, its values from the network's own
/// nodal analysis at each ω ([`Graph::admittance_jw`]) where that is
/// regular, its poles and zeros those of its rational `q` as [`shown`].
/// Forming `q`'s coefficients from element values loses digits — for the
/// 23 elements of a Bott–Duffin realisation, enough to put the curve 49 dB
/// off its target — while the nodal analysis keeps them. The phase needs no
/// unwrapping: a network of springs, dampers, inerters and levers with
/// non-negative values is passive, so Re Y(jω) ≥ 0 and arg Y(jω) lies in
/// [−90°, 90°].
pub fn network_series(name: &str, q: &Rational, graph: &Graph, freqs: &[f64]) -> Series {
    let marked = shown(q);
    let q = &marked.q;
    let values: Vec<C64> = freqs
        .iter()
        .map(|&f| {
            let w = 2.0 * PI * f;
            graph
                .admittance_jw(w)
                .filter(|y| y.re.is_finite() && y.im.is_finite())
                .unwrap_or_else(|| q.eval_jw(w))
        })
        .collect();
    Series {
        name: name.to_string(),
        magnitude_db: values.iter().map(|y| 20.0 * y.norm().log10()).collect(),
        phase_deg: values.iter().map(|y| y.arg().to_degrees()).collect(),
        poles: markers(&marked.poles),
        zeros: markers(&marked.zeros),
    }
}

/// The `--auto` range: whole decades reaching at least one decade below the
/// lowest and one above the highest non-zero natural frequency of any pole
/// or zero ([`shown`]); the default range when there is none.
pub fn auto_range<'a>(rationals: impl IntoIterator<Item = &'a Rational>) -> (f64, f64) {
    let mut lo = f64::INFINITY;
    let mut hi = 0.0f64;
    for q in rationals {
        let q = shown(q);
        for z in q.poles.iter().chain(&q.zeros).map(|r| r.z) {
            let f = z.norm() / (2.0 * PI);
            if f > 0.0 && f.is_finite() {
                lo = lo.min(f);
                hi = hi.max(f);
            }
        }
    }
    if !lo.is_finite() || hi <= 0.0 {
        return DEFAULT_RANGE_HZ;
    }
    // The slack keeps a root at exactly 10ⁿ Hz from widening the range.
    (
        10f64.powf(((lo / 10.0).log10() + 1e-9).floor()),
        10f64.powf(((hi * 10.0).log10() - 1e-9).ceil()),
    )
}

impl Bode {
    /// The curves of named functions on a grid: each a rational, with the
    /// network graph it is the admittance of, when it is one.
    pub fn with_graphs(freqs: Vec<f64>, items: &[(String, Rational, Option<Graph>)]) -> Bode {
        let series = items
            .iter()
            .map(|(name, q, g)| match g {
                Some(g) => network_series(name, q, g, &freqs),
                None => series(name, q, &freqs),
            })
            .collect();
        Bode {
            frequency_hz: freqs,
            series,
        }
    }

    /// The curves of named rational functions on a grid.
    pub fn new(freqs: Vec<f64>, items: &[(String, Rational)]) -> Bode {
        let series = items
            .iter()
            .map(|(name, q)| series(name, q, &freqs))
            .collect();
        Bode {
            frequency_hz: freqs,
            series,
        }
    }
}

/// Indices of strict local minima of `v` (interior points only).
pub fn local_minima(v: &[f64]) -> Vec<usize> {
    (1..v.len().saturating_sub(1))
        .filter(|&i| v[i] < v[i - 1] && v[i] <= v[i + 1])
        .collect()
}

/// The value of `v` (sampled at `freqs`) at `f`, linear in log f; clamped
/// to the ends.
pub fn interpolate(freqs: &[f64], v: &[f64], f: f64) -> Option<f64> {
    let (first, last) = (*freqs.first()?, *freqs.last()?);
    if f <= first {
        return v.first().copied();
    }
    if f >= last {
        return v.last().copied();
    }
    let i = freqs.partition_point(|&x| x <= f).max(1);
    let (f0, f1) = (freqs[i - 1], freqs[i]);
    let t = (f / f0).ln() / (f1 / f0).ln();
    Some(v[i - 1] + t * (v[i] - v[i - 1]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::algebra::Poly;

    #[test]
    fn grid_ends_and_density() {
        let g = log_grid(0.1, 100.0, 10);
        assert_eq!(g.len(), 31);
        assert!((g[0] - 0.1).abs() < 1e-15);
        assert_eq!(g[30], 100.0);
        assert!(g.windows(2).all(|w| w[0] < w[1]));
    }

    #[test]
    fn axis_zero_pair_adds_half_a_turn() {
        // (s² + 1)/s: −90° below 1 rad/s, +90° above.
        let q = Rational::new(Poly::new(vec![1.0, 0.0, 1.0]), Poly::s());
        let f = log_grid(0.01, 10.0, 50);
        let p = phase_unwrapped(&q, &f);
        assert!((p[0] + 90.0).abs() < 1e-9);
        assert!((p[p.len() - 1] - 90.0).abs() < 1e-9);
    }

    #[test]
    fn interpolation_is_linear_in_log_f() {
        let f = [1.0, 100.0];
        let v = [0.0, 2.0];
        assert_eq!(interpolate(&f, &v, 10.0), Some(1.0));
        assert_eq!(interpolate(&f, &v, 0.1), Some(0.0));
    }
}
