//! The electrical analogue of a network as a SPICE netlist, by the mobility
//! analogy: force ↔ current, velocity ↔ voltage, so that the mechanical
//! admittance Q = F/V is the electrical admittance I/V.
//!
//! | mechanical | electrical |
//! | --- | --- |
//! | spring k (N/m) | inductor L = 1/k (H) |
//! | damper c (N·s/m) | resistor R = 1/c (Ω) |
//! | inerter b (kg) | capacitor C = b (F), two-terminal |
//! | lever r | ideal transformer: V_primary = r V_secondary, power balanced |
//!
//! A lever is an E element (voltage-controlled voltage source) on the primary
//! side in series with a 0 V sense source, and an F element
//! (current-controlled current source) on the secondary side that carries r
//! times the sensed current, so that V_p I_p + V_s I_s = 0.
//!
//! The port is driven by `V1 in 0 AC 1` (1 V ↔ 1 m/s); the admittance is
//! Q(jω) = −I(V1)/V(in), since SPICE counts a source's current from its +
//! node through the source to its − node.
//!
//! Admittances of 1e5–1e10 N·s/m (landing-gear springs at low frequency)
//! make branch currents dwarf node voltages, and ngspice's matrix loses up to
//! 1e-6 of relative accuracy (measured: Syn1 with k = 1e9 N/m, b = 1e4 kg at
//! 10 µHz). [`options`] then scales every admittance by a power of ten
//! α ≤ 1 (L = 1/(α k), R = 1/(α c), C = α b; levers are unchanged), which
//! changes no ratio, and the `.control` block divides by α again: the vector
//! `q_adm` is Q in N·s/m either way. Elements of value zero are open
//! circuits and left out; a part of the circuit that reaches the rest only
//! through levers (a floating transformer side) is tied to ground by a 1 Ω
//! resistor, which carries no current but makes the node voltages unique.

use std::collections::{HashMap, HashSet};

use super::{flatten, Edge, Graph};
use crate::algebra::Rational;
use crate::model::{Model, NetworkId};
use crate::network::{self, NetError};

/// What the netlist says besides the circuit.
#[derive(Debug, Clone)]
pub struct SpiceOptions {
    /// The network's name.
    pub name: String,
    /// Where the network comes from (a file name), for the header.
    pub source: Option<String>,
    /// Parameter values for the header: name, SI value, SI unit.
    pub parameters: Vec<(String, f64, String)>,
    /// The `.ac` sweep in Hz.
    pub start_hz: f64,
    pub stop_hz: f64,
    /// Points per decade of the sweep.
    pub points_per_decade: u32,
    /// The admittance scale α = 10^−n as n: every element admittance is
    /// multiplied by α (0: the plain analogue).
    pub scale_exponent: i32,
    /// How the sweep was chosen, for the header.
    pub sweep_note: Option<String>,
    /// The file the `.control` block writes the AC result to (relative to
    /// the directory ngspice runs in).
    pub data_file: String,
}

impl SpiceOptions {
    /// Defaults for a network named `name`: a sweep from 10 mHz to 1 kHz,
    /// 50 points per decade, results in `NAME_ac.data`.
    pub fn new(name: &str) -> SpiceOptions {
        SpiceOptions {
            name: name.to_string(),
            source: None,
            parameters: Vec::new(),
            start_hz: 1e-2,
            stop_hz: 1e3,
            points_per_decade: 50,
            scale_exponent: 0,
            sweep_note: None,
            data_file: format!("{name}_ac.data"),
        }
    }
}

/// The sweep (Hz) that covers the poles and zeros of `q` with two decades
/// to spare on each side, on decade boundaries; `None` when `q` has no
/// finite nonzero pole or zero.
pub fn frequency_range(q: &Rational) -> Option<(f64, f64)> {
    let mags: Vec<f64> = q
        .poles()
        .iter()
        .chain(q.zeros().iter())
        .map(|z| z.norm())
        .collect();
    range_around(&mags)
}

/// The sweep (Hz) two decades beyond the decades holding the angular
/// frequencies `omegas` (rad/s); `None` when none is finite and positive.
pub fn range_around(omegas: &[f64]) -> Option<(f64, f64)> {
    let tau = 2.0 * std::f64::consts::PI;
    let hz = omegas
        .iter()
        .map(|w| w / tau)
        .filter(|m| m.is_finite() && *m > 0.0);
    let lo = hz.clone().fold(f64::INFINITY, f64::min);
    let hi = hz.fold(0.0, f64::max);
    if !lo.is_finite() || hi <= 0.0 {
        return None;
    }
    let start = 10f64.powf(lo.log10().floor() - 2.0);
    let stop = 10f64.powf(hi.log10().ceil() + 2.0);
    Some((start, stop))
}

/// The frequencies (Hz) of a `.ac dec` sweep.
pub fn sweep_points(start_hz: f64, stop_hz: f64, per_decade: u32) -> Vec<f64> {
    let per = f64::from(per_decade.max(1));
    let decades = (stop_hz / start_hz).log10().max(0.0);
    let n = ((decades * per).round() as usize).min(1_000_000);
    (0..=n)
        .map(|i| start_hz * 10f64.powf(i as f64 / per))
        .collect()
}

/// Largest |Q| (N·s/m) up to which the netlist is not scaled.
pub const UNSCALED_MAX: f64 = 1e4;

/// The admittance-scale exponent n (α = 10^−n) that brings `max_abs_q`, the
/// largest |Q| over the sweep, to at most 1 when it exceeds
/// [`UNSCALED_MAX`]; else 0.
pub fn scale_exponent(max_abs_q: f64) -> i32 {
    if !max_abs_q.is_finite() || max_abs_q <= UNSCALED_MAX {
        0
    } else {
        (max_abs_q.log10().ceil() as i32).clamp(0, 300)
    }
}

/// 10^k, correctly rounded.
fn pow10(k: i32) -> f64 {
    format!("1e{k}").parse().unwrap_or(1.0)
}

/// Whether a rational admittance is fit to choose the sweep from: finite
/// coefficients, no pole or zero in the right half-plane, and equal to the
/// graph's direct admittance (to 1e-6) near its corner frequencies.
fn trustworthy(q: &Rational, graph: &Graph, corners: &[f64]) -> bool {
    let finite = |c: &[f64]| c.iter().all(|x| x.is_finite());
    if !finite(q.num.coeffs()) || !finite(q.den.coeffs()) {
        return false;
    }
    let lhp = |z: &crate::algebra::C64| z.re <= 1e-6 * z.norm();
    if !q.poles().iter().all(lhp) || !q.zeros().iter().all(lhp) {
        return false;
    }
    // Off the corners themselves, where Q may have a zero on the jω axis.
    let step = (corners.len() / 16).max(1);
    corners
        .iter()
        .step_by(step)
        .map(|w| w * 1.37)
        .chain(std::iter::once(1.0))
        .all(|w| match graph.admittance_jw(w) {
            Some(d) => (q.eval_jw(w) - d).norm() <= 1e-6 * d.norm(),
            None => true,
        })
}

/// Exports a network item at `values` (SI, parameter order; missing values
/// take the defaults) with the options of [`options`].
pub fn export(model: &Model, id: NetworkId, values: &[Option<f64>]) -> Result<String, NetError> {
    let graph = flatten(model, id, values)?;
    Ok(render(&graph, &options(model, id, values)?))
}

/// The default options for a network item at `values`: its name, its
/// parameter values, the sweep, and the admittance scale of
/// [`scale_exponent`] from the graph's direct admittance over the sweep.
///
/// The sweep lies two decades beyond the poles and zeros of the rational
/// admittance when that is trustworthy (see `trustworthy`), else beyond the
/// element corner frequencies ([`Graph::corner_frequencies`]), else from
/// 10 mHz to 1 kHz; the netlist header says which.
pub fn options(
    model: &Model,
    id: NetworkId,
    values: &[Option<f64>],
) -> Result<SpiceOptions, NetError> {
    let item = model.item(id);
    let def = model.get(id);
    let graph = flatten(model, id, values)?;
    let mut opts = SpiceOptions::new(&item.name);
    let bound = network::bind(&def.params, values)?;
    opts.parameters = def
        .params
        .iter()
        .zip(bound)
        .map(|(p, v)| (p.name.clone(), v, crate::units::si_unit(p.dim)))
        .collect();
    let corners = graph.corner_frequencies();
    let rational = network::network_admittance(model, id, values)
        .ok()
        .map(|q| q.cancel())
        .filter(|q| trustworthy(q, &graph, &corners));
    let (range, note) = match rational.as_ref().and_then(frequency_range) {
        Some(r) => (Some(r), "two decades beyond the poles and zeros"),
        None => match range_around(&corners) {
            Some(r) => (
                Some(r),
                "two decades beyond the element corner frequencies k/c, c/b, sqrt(k/b)",
            ),
            None => (None, "default range (no poles or zeros to cover)"),
        },
    };
    if let Some((a, b)) = range {
        opts.start_hz = a;
        opts.stop_hz = b;
    }
    opts.sweep_note = Some(note.to_string());
    let max = sweep_points(opts.start_hz, opts.stop_hz, opts.points_per_decade)
        .iter()
        .filter_map(|f| graph.admittance_jw(2.0 * std::f64::consts::PI * f))
        .map(|q| q.norm())
        .fold(0.0, f64::max);
    opts.scale_exponent = scale_exponent(max);
    Ok(opts)
}

/// A number as SPICE reads it: plain decimals in a readable range, else an
/// exponent; always the shortest text that reads back as the same f64.
/// (No letters, so no SPICE scale suffix can be misread.)
pub fn number(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".to_string()
    } else if (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Node names of the netlist: the terminals become `in` and `0`, and no
/// other node may be read as ground or clash with the result vector.
struct Names {
    map: HashMap<String, String>,
    used: HashSet<String>,
}

impl Names {
    fn new(graph: &Graph) -> Names {
        let mut n = Names {
            map: HashMap::new(),
            used: ["in", "0", "gnd", "q_adm"]
                .iter()
                .map(|s| s.to_string())
                .collect(),
        };
        n.map.insert(graph.terminals[0].clone(), "in".to_string());
        n.map.insert(graph.terminals[1].clone(), "0".to_string());
        for node in graph.nodes() {
            if !n.map.contains_key(&node) {
                let spice = n.fresh(&node);
                n.map.insert(node, spice);
            }
        }
        n
    }

    fn fresh(&mut self, want: &str) -> String {
        let mut name = want.to_string();
        let mut k = 2;
        while !self.used.insert(name.to_ascii_lowercase()) {
            name = format!("{want}_{k}");
            k += 1;
        }
        name
    }

    fn get(&self, node: &str) -> &str {
        self.map.get(node).map(String::as_str).unwrap_or("0")
    }
}

/// Union–find over node names, for floating parts.
#[derive(Default)]
struct Components {
    parent: HashMap<String, String>,
    order: Vec<String>,
}

impl Components {
    fn find(&mut self, n: &str) -> String {
        if !self.parent.contains_key(n) {
            self.parent.insert(n.to_string(), n.to_string());
            self.order.push(n.to_string());
        }
        let mut r = n.to_string();
        while let Some(p) = self.parent.get(&r).filter(|p| **p != r) {
            r = p.clone();
        }
        r
    }

    fn join(&mut self, a: &str, b: &str) {
        let (ra, rb) = (self.find(a), self.find(b));
        if ra != rb {
            // Ground stays a root, so that "is this part grounded" is one lookup.
            if ra == "0" {
                self.parent.insert(rb, ra);
            } else {
                self.parent.insert(ra, rb);
            }
        }
    }
}

/// The netlist of a flattened network.
pub fn render(graph: &Graph, opts: &SpiceOptions) -> String {
    let names = Names::new(graph);
    let mut out = String::new();
    let mut line = |s: &str| {
        out.push_str(s);
        out.push('\n');
    };
    line(&format!(
        "* lgnc: electrical analogue of network `{}`",
        ascii(&opts.name)
    ));
    if let Some(src) = &opts.source {
        line(&format!("* from {}", ascii(src)));
    }
    if opts.parameters.is_empty() {
        line("* parameters: none");
    } else {
        line("* parameters (SI):");
        for (n, v, unit) in &opts.parameters {
            let unit = ascii(&unit.replace('·', "*"));
            line(format!("*   {n} = {} {unit}", number(*v)).trim_end());
        }
    }
    for l in [
        "* mobility analogy: force <-> current, velocity <-> voltage, Q = F/V <-> I/V",
        "*   spring k [N/m]   -> inductor  L = 1/k [H]",
        "*   damper c [N*s/m] -> resistor  R = 1/c [ohm]",
        "*   inerter b [kg]   -> capacitor C = b [F]",
        "*   lever r          -> ideal transformer (E + F with a 0 V sense source):",
        "*                       V_primary = r V_secondary, I_secondary = -r I_primary",
    ] {
        line(l);
    }
    line(&format!(
        "* port: terminal `{}` = node in, terminal `{}` = node 0; 1 V <-> 1 m/s",
        ascii(&graph.terminals[0]),
        ascii(&graph.terminals[1])
    ));
    let n = opts.scale_exponent;
    let alpha = pow10(-n);
    // 1/alpha = 10^n exactly: one rounding per element value.
    let inv_alpha = pow10(n);
    if n == 0 {
        line("* admittance: Q(jw) = -I(V1)/V(in) [S <-> N*s/m] (vector q_adm)");
    } else {
        line(&format!(
            "* admittance scale: alpha = {} (every element admittance times alpha, for a well-scaled matrix):",
            number(alpha)
        ));
        line("*   L = 1/(alpha k), R = 1/(alpha c), C = alpha b, levers unchanged;");
        line("*   Q(jw) = -I(V1)/(alpha V(in)) [N*s/m] (vector q_adm)");
    }
    line("");
    line("V1 in 0 AC 1");
    let mut comps = Components::default();
    comps.join("in", "0");
    let (mut nl, mut nr, mut nc, mut ne) = (0, 0, 0, 0);
    let mut extra_names = Names {
        map: HashMap::new(),
        used: names.used.clone(),
    };
    for e in &graph.edges {
        match e {
            Edge::Spring { value, from, to }
            | Edge::Damper { value, from, to }
            | Edge::Inerter { value, from, to } => {
                let (kind, unit, letter, x) = match e {
                    Edge::Spring { .. } => ("spring k", "N/m", 'L', inv_alpha / value),
                    Edge::Damper { .. } => ("damper c", "N*s/m", 'R', inv_alpha / value),
                    _ => ("inerter b", "kg", 'C', value / inv_alpha),
                };
                let (a, b) = (names.get(from), names.get(to));
                let open = *value == 0.0 || x == 0.0 || !x.is_finite();
                line(&format!(
                    "* {kind} = {} {unit} from {} to {}{}",
                    number(*value),
                    ascii(from),
                    ascii(to),
                    if open { ": open circuit, left out" } else { "" }
                ));
                if open {
                    continue;
                }
                let counter = match letter {
                    'L' => &mut nl,
                    'R' => &mut nr,
                    _ => &mut nc,
                };
                *counter += 1;
                line(&format!("{letter}{counter} {a} {b} {}", number(x)));
                comps.join(a, b);
            }
            Edge::Lever {
                ratio,
                primary,
                secondary,
            } => {
                ne += 1;
                let (p0, p1) = (names.get(&primary[0]), names.get(&primary[1]));
                let (s0, s1) = (names.get(&secondary[0]), names.get(&secondary[1]));
                let sense = extra_names.fresh(&format!("lever{ne}_sense"));
                let r = number(*ratio);
                line(&format!(
                    "* lever r = {r}: primary ({}, {}) moves r times as fast as secondary ({}, {})",
                    ascii(&primary[0]),
                    ascii(&primary[1]),
                    ascii(&secondary[0]),
                    ascii(&secondary[1])
                ));
                line(&format!("E{ne} {p0} {sense} {s0} {s1} {r}"));
                line(&format!("VE{ne} {sense} {p1} 0"));
                line(&format!("F{ne} {s1} {s0} VE{ne} {r}"));
                comps.join(p0, &sense);
                comps.join(&sense, p1);
                comps.join(s0, s1);
            }
        }
    }
    // Parts that reach ground only through levers: tie one node of each.
    let mut ties = 0;
    let order = comps.order.clone();
    let mut tied = HashSet::new();
    for n in order {
        let root = comps.find(&n);
        if root != "0" && tied.insert(root) {
            ties += 1;
            if ties == 1 {
                line("* floating parts (coupled only through levers) tied to ground; no current flows in a tie");
            }
            line(&format!("RTIE{ties} {n} 0 1"));
        }
    }
    line("");
    line("* linear circuit: no operating point is needed before the AC analysis");
    line(".options noopac");
    if let Some(note) = &opts.sweep_note {
        line(&format!("* sweep: {}", ascii(note)));
    }
    line(&format!(
        ".ac dec {} {} {}",
        opts.points_per_decade,
        number(opts.start_hz),
        number(opts.stop_hz)
    ));
    line("");
    line(".control");
    line("set wr_singlescale");
    line("set wr_vecnames");
    line("option numdgt=15");
    line("run");
    if n == 0 {
        line("let q_adm = -i(v1)/v(in)");
    } else {
        line(&format!("let q_adm = -i(v1)/v(in)*{}", number(pow10(n))));
    }
    line(&format!(
        "wrdata {} v(in) i(v1) q_adm",
        ascii(&opts.data_file)
    ));
    line(&format!(
        "echo \"lgnc: frequency (Hz), then real and imaginary parts of v(in), i(v1), q_adm written to {}\"",
        ascii(&opts.data_file)
    ));
    line("quit");
    line(".endc");
    line(".end");
    out
}

/// Text for a netlist line: ASCII only, no line breaks.
fn ascii(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii() && !c.is_ascii_control() {
                c
            } else {
                '_'
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back() {
        for v in [
            0.5,
            1.0 / 3.0,
            1e-9,
            1.578e-6,
            633610.0,
            1e20,
            7.5e-12,
            150.5,
        ] {
            let s = number(v);
            assert_eq!(s.parse::<f64>().ok(), Some(v), "{s}");
            assert!(!s.contains(|c: char| c.is_ascii_alphabetic() && c != 'e'));
        }
        assert_eq!(number(0.5), "0.5");
        assert_eq!(number(1e-9), "1e-9");
    }

    #[test]
    fn floating_secondary_is_tied() {
        let g = Graph {
            terminals: ["a".into(), "b".into()],
            edges: vec![
                Edge::Lever {
                    ratio: 2.0,
                    primary: ["a".into(), "b".into()],
                    secondary: ["x".into(), "y".into()],
                },
                Edge::Damper {
                    value: 3.0,
                    from: "x".into(),
                    to: "y".into(),
                },
            ],
        };
        let text = render(&g, &SpiceOptions::new("t"));
        assert!(text.contains("RTIE1 x 0 1"), "{text}");
        assert!(text.contains("E1 in lever1_sense x y 2"), "{text}");
        assert!(text.contains("VE1 lever1_sense 0 0"), "{text}");
        assert!(text.contains("F1 y x VE1 2"), "{text}");
    }
}
