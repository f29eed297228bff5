//! `lgnc synth`: the reference networks of synthesis-notes.md §8, Section
//! 5.3's Syn1 from Table 6.2, the candidate layouts synthesised back, and
//! the diagnostics for non-PR and degenerate targets.

mod common;

use std::path::PathBuf;

use lgnc::algebra::{Poly, Rational};
use lgnc::synth::{self, Method, SynthParams, Tree};

fn shared(path: &str) -> Option<String> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reference")
        .join(path);
    match std::fs::read_to_string(&p) {
        Ok(s) => Some(s),
        Err(_) => {
            panic!(
                "reference data {} is missing (tests/reference/ is part of the repository)",
                p.display()
            )
        }
    }
}

fn run(q: &Rational, method: Method, allow_levers: bool) -> (Tree, f64) {
    let pr = lgnc::pr::certify(q).expect("positive-real");
    let params = SynthParams {
        method,
        allow_levers,
        ..SynthParams::default()
    };
    let r = synth::synthesise(&pr, &params).expect("synthesised");
    let v = synth::verify(&r.tree, &pr.q).expect("verified");
    (r.tree, v.max_relative_error)
}

/// A canonical text of a tree: children sorted, values to 9 digits.
fn canon(t: &Tree) -> String {
    match t {
        Tree::Spring(v) => format!("k{v:.9e}"),
        Tree::Damper(v) => format!("c{v:.9e}"),
        Tree::Inerter(v) => format!("b{v:.9e}"),
        Tree::Series(p) | Tree::Parallel(p) => {
            let mut parts: Vec<String> = p.iter().map(canon).collect();
            parts.sort();
            let op = if matches!(t, Tree::Series(_)) {
                "S"
            } else {
                "P"
            };
            format!("{op}({})", parts.join(","))
        }
        Tree::Section(_) => "section".to_string(),
    }
}

/// Parses lcapy one-port text (`+` series, `|` parallel, R/L/C with
/// fractions) into the mechanical network with the same admittance, via the
/// force–current analogy: L → spring 1/L, C → inerter C, R → damper 1/R.
fn lcapy(text: &str) -> Tree {
    fn expr(s: &[u8], i: &mut usize) -> Tree {
        let mut parts = vec![term(s, i)];
        let mut op = None;
        loop {
            skip(s, i);
            match s.get(*i) {
                Some(b'+') | Some(b'|') => {
                    op = Some(s[*i]);
                    *i += 1;
                    parts.push(term(s, i));
                }
                _ => break,
            }
        }
        match op {
            Some(b'+') => Tree::series(parts),
            Some(_) => Tree::parallel(parts),
            None => parts.remove(0),
        }
    }
    fn skip(s: &[u8], i: &mut usize) {
        while s.get(*i) == Some(&b' ') {
            *i += 1;
        }
    }
    fn term(s: &[u8], i: &mut usize) -> Tree {
        skip(s, i);
        if s[*i] == b'(' {
            *i += 1;
            let t = expr(s, i);
            skip(s, i);
            assert_eq!(s[*i], b')');
            *i += 1;
            return t;
        }
        let kind = s[*i];
        *i += 2;
        let start = *i;
        while s[*i] != b')' {
            *i += 1;
        }
        let v: Vec<f64> = std::str::from_utf8(&s[start..*i])
            .expect("utf8")
            .split('/')
            .map(|x| x.trim().parse().expect("number"))
            .collect();
        *i += 1;
        let v = if v.len() == 2 { v[0] / v[1] } else { v[0] };
        match kind {
            b'L' => Tree::Spring(1.0 / v),
            b'C' => Tree::Inerter(v),
            _ => Tree::Damper(1.0 / v),
        }
    }
    expr(text.as_bytes(), &mut 0)
}

/// The backticked network after `label` in §8 of synthesis-notes.md.
fn section8_network(notes: &str, label: &str) -> String {
    let s8 = &notes[notes.find("## 8.").expect("§8")..];
    let at = s8.find(label).expect("label");
    let rest = &s8[at..];
    let a = rest.find('`').expect("open") + 1;
    let b = a + rest[a..].find('`').expect("close");
    rest[a..b].to_string()
}

fn biquad_z() -> Rational {
    Rational::new(
        Poly::new(vec![1.0, 1.0, 1.0]),
        Poly::new(vec![4.0, 1.0, 1.0]),
    )
}

#[test]
fn bott_duffin_reproduces_the_reference_network_of_section_8() {
    let Some(notes) = shared("synthesis-notes.md") else {
        return;
    };
    let text = section8_network(&notes, "* network:");
    let expected = lcapy(&text);
    // The electrical impedance Z is the mechanical admittance of the
    // analogue network's dual; the analogue itself has Q = 1/Z.
    let q = biquad_z().inv().expect("nonzero");
    let (tree, err) = run(&q, Method::BottDuffin, false);
    assert!(err < 1e-12, "error {err:e}");
    assert_eq!(canon(&tree), canon(&expected), "from `{text}`");
    assert_eq!(tree.counts().elements(), 8);
    assert_eq!(tree.counts().levers, 0);
    // And Q = Z itself: transformerless, eight elements (the dual network).
    let (dual, err) = run(&biquad_z(), Method::Auto, false);
    assert!(err < 1e-12, "error {err:e}");
    assert_eq!(dual.counts().total(), 8);
}

#[test]
fn brune_reproduces_the_coupled_form_of_section_8() {
    let Some(notes) = shared("synthesis-notes.md") else {
        return;
    };
    // "coupled form: Lp = 1, Ls = 1/4, M = 1/2, k = 1".
    let line = notes
        .lines()
        .find(|l| l.contains("coupled form:"))
        .expect("coupled form line");
    let value = |name: &str| -> f64 {
        let at = line.find(&format!("{name} = ")).expect("value") + name.len() + 3;
        let v: String = line[at..]
            .chars()
            .take_while(|c| c.is_ascii_digit() || *c == '/' || *c == '.')
            .collect();
        let parts: Vec<f64> = v.split('/').map(|x| x.parse().expect("n")).collect();
        if parts.len() == 2 {
            parts[0] / parts[1]
        } else {
            parts[0]
        }
    };
    let (lp, m) = (value("Lp"), value("M"));
    let q = biquad_z().inv().expect("nonzero");
    let (tree, err) = run(&q, Method::Brune, true);
    assert!(err < 1e-12, "error {err:e}");
    let Tree::Section(s) = &tree else {
        panic!("a Brune section: {tree:?}")
    };
    assert_eq!(s.levers.len(), 1);
    assert!(
        (s.levers[0].0 - lp / m).abs() < 1e-12,
        "ratio {}",
        s.levers[0].0
    );
    let els = tree.elements();
    let find = |k: &str| els.iter().find(|e| e.kind == k).expect("element").value;
    assert!((find("spring") - 1.0 / lp).abs() < 1e-12);
    // Shunt C2 = 1 and the final R = 1/4 of the T form.
    assert!((find("inerter") - 1.0).abs() < 1e-12);
    assert!((find("damper") - 4.0).abs() < 1e-12);
    // Without levers the cycle is refused.
    let pr = lgnc::pr::certify(&q).expect("pr");
    let params = SynthParams {
        method: Method::Brune,
        ..SynthParams::default()
    };
    assert!(matches!(
        synth::synthesise(&pr, &params),
        Err(synth::SynthError::NeedsLever)
    ));
}

#[test]
fn foster_reproduces_the_example_of_section_8() {
    let Some(notes) = shared("synthesis-notes.md") else {
        return;
    };
    let text = section8_network(&notes, "Foster I is");
    let expected = lcapy(&text);
    // Z = s/(s² + 1) + 1/(s + 2) = (2s² + 2s + 1)/(s³ + 2s² + s + 2).
    let z = Rational::new(
        Poly::new(vec![1.0, 2.0, 2.0]),
        Poly::new(vec![2.0, 1.0, 2.0, 1.0]),
    );
    let (tree, err) = run(&z.inv().expect("nonzero"), Method::Foster, false);
    assert!(err < 1e-12, "error {err:e}");
    assert_eq!(canon(&tree), canon(&expected), "from `{text}`");
}

/// Table 6.2's Syn1 row.
fn syn1_params() -> Option<[f64; 6]> {
    let text = shared("thesis-tables.toml")?;
    let t: toml::Value = text.parse().expect("toml");
    let rows = t["table_6_2"]["rows"].as_array().expect("rows");
    let row = rows
        .iter()
        .find(|r| r["layout"].as_str() == Some("Syn1"))
        .expect("Syn1 row");
    let p = &row["params"];
    let g = |k: &str| number(&p[k]);
    Some([g("k1"), g("k2"), g("k3"), g("c1"), g("b1"), g("b2")])
}

fn number(v: &toml::Value) -> f64 {
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .expect("a number")
}

/// Eq. 5.15 with the [target_form.syn1_mapping] of admittances.toml.
fn eq_5_15([k1, k2, k3, c1, b1, b2]: [f64; 6]) -> Rational {
    let a = k3 / c1;
    let (w1s, w2s) = (k1 / b1, k2 / b2);
    let d5 = 1.0 / c1;
    let d4 = (b1 + b2) / (b1 * b2);
    let d3 = (b1 * k3 + b1 * k2 + b2 * k1 + b2 * k3) / (b1 * b2 * c1);
    let d2 = (k1 + k2) / (b1 * b2);
    let d1 = (k1 * k2 + k1 * k3 + k2 * k3) / (b1 * b2 * c1);
    let num = &(&Poly::new(vec![a, 1.0]) * &Poly::new(vec![w1s, 0.0, 1.0]))
        * &Poly::new(vec![w2s, 0.0, 1.0]);
    let den = &Poly::s() * &Poly::new(vec![d1, d2, d3, d4, d5]);
    Rational::new(num, den)
}

#[test]
fn section_5_3_target_gives_syn1_of_figure_5_6() {
    let Some(p) = syn1_params() else { return };
    let [k1, k2, k3, c1, b1, b2] = p;
    let q = eq_5_15(p);
    let (tree, err) = run(&q, Method::Auto, false);
    assert!(err < 1e-9, "error {err:e}");
    // Exactly three parallel pairs in series: (k1 ∥ b1), (k2 ∥ b2), (k3 ∥ c1).
    let Tree::Series(pairs) = &tree else {
        panic!("a series chain: {tree:?}")
    };
    assert_eq!(pairs.len(), 3);
    assert_eq!(tree.counts().elements(), 6);
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-6 * b.abs();
    let pair = |t: &Tree| -> (char, f64, f64) {
        let Tree::Parallel(v) = t else {
            panic!("a pair: {t:?}")
        };
        assert_eq!(v.len(), 2);
        let k = v
            .iter()
            .find_map(|e| match e {
                Tree::Spring(k) => Some(*k),
                _ => None,
            })
            .expect("spring");
        match v.iter().find(|e| !matches!(e, Tree::Spring(_))) {
            Some(Tree::Inerter(b)) => ('b', k, *b),
            Some(Tree::Damper(c)) => ('c', k, *c),
            other => panic!("{other:?}"),
        }
    };
    let got: Vec<_> = pairs.iter().map(pair).collect();
    let expect = [('b', k1, b1), ('b', k2, b2), ('c', k3, c1)];
    for (kind, k, x) in expect {
        assert!(
            got.iter()
                .any(|(gk, gkv, gx)| *gk == kind && close(*gkv, k) && close(*gx, x)),
            "{kind}: k = {k}, {x} not among {got:?}"
        );
    }
    // Eq. 5.27 and 5.29 from the impedance's partial fractions:
    // k_i = ω_i²/(2K_i), b_i = 1/(2K_i); k3 = a/K3, c1 = 1/K3.
    let z = q.inv().expect("nonzero");
    let pf = z.partial_fractions();
    for (k, b) in [(k1, b1), (k2, b2)] {
        let w = (k / b).sqrt();
        let (_, r) = pf
            .terms
            .iter()
            .find(|(pole, _)| (pole.im - w).abs() < 1e-6 * w && pole.re.abs() < 1e-6 * w)
            .expect("pole at jω_i");
        let two_k = 2.0 * r[0].re;
        assert!(close(w * w / two_k, k) && close(1.0 / two_k, b));
    }
    let a = k3 / c1;
    let (_, r) = pf
        .terms
        .iter()
        .find(|(pole, _)| (pole.re + a).abs() < 1e-6 * a && pole.im.abs() < 1e-9)
        .expect("pole at −a");
    // K3 s/(s + a) has residue −a K3 at −a.
    let k3_res = -r[0].re / a;
    assert!(close(a / k3_res, k3) && close(1.0 / k3_res, c1));
}

#[test]
fn cli_synthesises_the_syn1_example() {
    let (code, out, err) = common::lgnc(&["synth", "examples/syn1_target.lgn", "--format", "json"]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert!(v["max_relative_error"].as_f64().expect("error") < 1e-9);
    assert_eq!(v["elements"].as_array().expect("elements").len(), 6);
    assert_eq!(v["graph"]["terminals"][0], "a");
    for e in v["graph"]["edges"].as_array().expect("edges") {
        assert!(e["value"].as_f64().expect("value") > 0.0);
        assert!(e["from"].is_string() && e["to"].is_string());
    }
    let name = v["name"].as_str().expect("name");
    assert!(v["network"].as_str().expect("text").contains(name));
}

#[test]
fn written_networks_check_and_analyse() {
    let dir = std::env::temp_dir().join(format!("lgnc-synth-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    for (expr, levers) in [
        ("(s^2 + s + 1)/(s^2 + s + 4)", false),
        ("(s^2 + s + 4)/(s^2 + s + 1)", true),
    ] {
        let out = dir.join(if levers { "brune.lgn" } else { "bd.lgn" });
        let out_s = out.to_str().expect("utf8 path");
        let mut args = vec!["synth", "--expr", expr, "-o", out_s];
        if levers {
            args.extend(["--method", "brune", "--allow-levers"]);
        }
        let (code, stdout, err) = common::lgnc(&args);
        assert_eq!(code, 0, "{err}");
        assert!(stdout.contains("verification: max relative error"));
        let (code, _, err) = common::lgnc(&["check", out_s]);
        assert_eq!(code, 0, "{err}");
        let (code, stdout, err) = common::lgnc(&["admittance", out_s, "Synth"]);
        assert_eq!(code, 0, "{err}");
        assert!(stdout.contains("positive-real: yes"));
        // Read back, the network's common factors cancel to the degree-2
        // target (the monic denominator and its numerator) to rounding.
        let (code, stdout, err) = common::lgnc(&["admittance", out_s, "Synth", "--format", "json"]);
        assert_eq!(code, 0, "{err}");
        let v: serde_json::Value = serde_json::from_str(&stdout).expect("json");
        let coeffs = |k: &str| -> Vec<f64> {
            v[k].as_array()
                .expect(k)
                .iter()
                .map(|x| x.as_f64().expect("number"))
                .collect()
        };
        let (want_n, want_d) = if levers {
            ([4.0, 1.0, 1.0], [1.0, 1.0, 1.0])
        } else {
            ([1.0, 1.0, 1.0], [4.0, 1.0, 1.0])
        };
        for (got, want) in [
            (coeffs("numerator"), want_n),
            (coeffs("denominator"), want_d),
        ] {
            assert_eq!(got.len(), 3, "{expr}: {got:?}");
            for (g, w) in got.iter().zip(want) {
                assert!((g - w).abs() <= 1e-12 * w, "{expr}: {got:?}");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_minimum_function_gets_a_transformerless_network() {
    let (code, out, err) = common::lgnc(&[
        "synth",
        "--expr",
        "(s^2 + s + 1)/(s^2 + s + 4)",
        "--format",
        "json",
    ]);
    assert_eq!(code, 0, "{err}");
    let v: serde_json::Value = serde_json::from_str(&out).expect("json");
    assert!(v["max_relative_error"].as_f64().expect("e") < 1e-9);
    assert!(v["graph"]["edges"]
        .as_array()
        .expect("edges")
        .iter()
        .all(|e| e["kind"] != "lever"));
}

#[test]
fn non_pr_and_degenerate_targets_get_their_diagnostics() {
    for (expr, code_expected, exit) in [
        ("(s^2+1)*(s+2)/((s^2+2)*(s+1))", "E0300", 1),
        ("1/(s^2 + s + 1)", "E0300", 1),
        ("(s + 1)/(s - 1)", "E0300", 1),
        ("0 * s", "E0600", 1),
    ] {
        let (code, _, err) = common::lgnc(&["synth", "--expr", expr]);
        assert_eq!(code, exit, "{expr}: {err}");
        assert!(err.contains(code_expected), "{expr}: {err}");
    }
    // A minimum function is not a Foster or Cauer form.
    let (code, _, err) = common::lgnc(&[
        "synth",
        "--expr",
        "(s^2 + s + 1)/(s^2 + s + 4)",
        "--method",
        "foster",
    ]);
    assert_eq!(code, 1);
    assert!(err.contains("E0601"), "{err}");
    // A constant is one damper; a lossless function has no damper.
    let (tree, _) = run(&Rational::constant(3.0), Method::Auto, false);
    assert_eq!(tree, Tree::Damper(3.0));
    // (s⁴ + 4s² + 3)/(s³ + 2s) = s + 3/(2s) + (s/2)/(s² + 2).
    let lossless = Rational::new(
        Poly::new(vec![3.0, 0.0, 4.0, 0.0, 1.0]),
        Poly::new(vec![0.0, 2.0, 0.0, 1.0]),
    );
    let (tree, err) = run(&lossless, Method::Auto, false);
    assert!(err < 1e-12);
    assert_eq!(tree.counts().dampers, 0);
    assert_eq!(tree.counts().elements(), 4);
}

/// The elements of a stdlib layout (springs, dampers, inerters).
fn layout_elements(model: &lgnc::model::Model, net: &lgnc::model::Net) -> usize {
    use lgnc::model::NetKind;
    match &net.kind {
        NetKind::Spring(_) | NetKind::Damper(_) | NetKind::Inerter(_) => 1,
        NetKind::Series(v) | NetKind::Parallel(v) => {
            v.iter().map(|n| layout_elements(model, n)).sum()
        }
        NetKind::Instance { network, .. } => {
            layout_elements(model, &model.network(*network).expect("network").body)
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn candidate_layouts_are_synthesised_back_with_no_more_elements() {
    let Some(text) = shared("thesis-tables.toml") else {
        return;
    };
    let t: toml::Value = text.parse().expect("toml");
    let unit = |k: &str| match k.chars().next() {
        Some('k') => "N/m",
        Some('c') => "N*s/m",
        _ => "kg",
    };
    let mut done = 0;
    for row in t["table_6_2"]["rows"].as_array().expect("rows") {
        let layout = row["layout"].as_str().expect("layout").replace('-', "_");
        if layout == "OP" {
            continue; // the orifice and gas spring are nonlinear
        }
        let params = row["params"].as_table().expect("params");
        let args: Vec<String> = params
            .iter()
            .map(|(k, v)| format!("{k} = {:e} {}", number(v), unit(k)))
            .collect();
        let src = format!(
            "use std::layouts::*;\nnetwork T = {layout}({});\n",
            args.join(", ")
        );
        let comp = lgnc::compile_text("layout.lgn", src.clone(), None);
        assert!(!comp.has_errors(), "{src}: {:?}", comp.diagnostics);
        let id = comp.model.find_def("T").expect("T");
        let q = lgnc::network::network_admittance(&comp.model, id, &[]).expect("linear");
        let n = layout_elements(&comp.model, &comp.model.network(id).expect("net").body);
        let (tree, err) = run(&q, Method::Auto, false);
        assert!(err < 1e-8, "{layout}: error {err:e}");
        assert!(
            tree.counts().total() <= n,
            "{layout}: {} parts for a {n}-element layout: {tree:?}",
            tree.counts().total()
        );
        done += 1;
    }
    assert!(done >= 8, "layouts synthesised: {done}");
}

/// The degree-10 minimum function of benches/synth.rs.
fn minimum_degree_ten() -> Rational {
    let mut den = Poly::constant(1.0);
    let mut num = Poly::constant(1.0);
    for k in 1..=5 {
        let w = k as f64 * 3.0;
        den = &den * &Poly::new(vec![w * w, 0.2 * w, 1.0]);
        num = &num * &Poly::new(vec![1.2 * w * w, 0.5 * w, 1.0]);
    }
    let q = Rational::new(num, den);
    let (r, _) = synth::func::min_real_part(&q);
    Rational::new(synth::func::csub(&q.num, &q.den.scale(r)), q.den)
}

#[test]
fn degree_ten_minimum_function_by_brune_and_auto() {
    let q = minimum_degree_ten();
    let (tree, err) = run(&q, Method::Brune, true);
    assert!(err < 1e-8, "Brune error {err:e}");
    assert!(tree.counts().levers >= 1);
    let (tree, err) = run(&q, Method::Auto, false);
    assert!(err < 1e-8, "auto error {err:e}");
    assert_eq!(tree.counts().levers, 0);
    eprintln!("auto: {:?}", tree.counts());
}

#[test]
fn degree_ten_minimum_function_by_bott_duffin() {
    let q = minimum_degree_ten();
    let (tree, err) = run(&q, Method::BottDuffin, false);
    eprintln!("{:?} error {err:e}", tree.counts());
    assert!(err < 1e-8, "error {err:e}");
}

#[test]
fn verification_sees_a_sharp_resonance_between_grid_points() {
    // Q = (s² + 2s + 1)/(s² + 1e-12 s + 1) = 1 + (2 − 1e-12) s/(s² + 1e-12 s + 1):
    // a damper in parallel with spring–damper–inerter in series, whose
    // resonance at ω = 1 is 1e-12 wide and lies between the log-spaced points.
    let q = Rational::new(
        Poly::new(vec![1.0, 2.0, 1.0]),
        Poly::new(vec![1.0, 1e-12, 1.0]),
    );
    let peaks = synth::resonance_points(&q);
    assert!(peaks.iter().any(|w| (w - 1.0).abs() < 1e-9), "{peaks:?}");
    assert!(synth::grid(&q, 200).iter().all(|w| (w - 1.0).abs() > 1e-3));
    let b = 2.0 - 1e-12;
    let exact = Tree::Parallel(vec![
        Tree::Damper(1.0),
        Tree::Series(vec![
            Tree::Spring(b),
            Tree::Damper(b / 1e-12),
            Tree::Inerter(b),
        ]),
    ]);
    let v = synth::verify(&exact, &q).expect("verified");
    assert!(v.max_resonance_error < 1e-6, "{}", v.max_resonance_error);
    assert!(v.passes(&synth::Tolerances::default()));
    // The lossless tank agrees with the target to 1e-10 on the log grid, but
    // not at the resonance.
    let lossless = Tree::Parallel(vec![
        Tree::Damper(1.0),
        Tree::Series(vec![Tree::Spring(2.0), Tree::Inerter(2.0)]),
    ]);
    let v = synth::verify(&lossless, &q).expect("verified");
    assert!(v.max_relative_error < 1e-8, "{}", v.max_relative_error);
    assert!(v.max_resonance_error > 0.5, "{}", v.max_resonance_error);
    assert!(!v.passes(&synth::Tolerances::default()));
    // Poles and zeros on the axis (Q = ∞ or 0 there) add no point.
    let lossless_q = Rational::new(
        Poly::new(vec![3.0, 0.0, 4.0, 0.0, 1.0]),
        Poly::new(vec![0.0, 2.0, 0.0, 1.0]),
    );
    assert!(synth::resonance_points(&lossless_q).is_empty());
    // `lgnc synth` of that target refuses (E0604, exit 3) rather than write
    // the lossless tank, which its 1e-8 axis tolerance would build.
    let (code, _, err) = common::lgnc(&["synth", "--expr", "(s^2+2*s+1)/(s^2+1e-12*s+1)"]);
    assert_eq!(code, 3, "{err}");
    assert!(
        err.contains("E0604") && err.contains("pole and zero frequencies"),
        "{err}"
    );
}
