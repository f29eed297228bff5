//! Network admittances against the reference formulas of
//! `tests/reference/admittances.toml` (Eq. 5.3a–h, 5.32, with the
//! thesis's typos corrected there): for every layout of `std::layouts`, at 20
//! random parameter sets, Q(jω) from the network's topology equals the
//! formula at 50 frequencies to 1e-10 relative.

mod common;
use common::Rng;
use std::path::Path;

use lgnc::algebra::C64;
use lgnc::model::{ItemDef, NetworkDef};

fn reference() -> Option<toml::Table> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/admittances.toml");
    let text = std::fs::read_to_string(p).ok()?;
    text.parse().ok()
}

/// Evaluates a sympy-syntax formula (`+ - * / **`, parentheses, names) at complex s.
fn eval_formula(f: &str, vars: &dyn Fn(&str) -> C64) -> C64 {
    struct P<'a> {
        t: &'a [u8],
        i: usize,
        vars: &'a dyn Fn(&str) -> C64,
    }
    impl P<'_> {
        fn ws(&mut self) {
            while self.i < self.t.len() && self.t[self.i] == b' ' {
                self.i += 1;
            }
        }
        fn expr(&mut self) -> C64 {
            let mut v = self.term();
            loop {
                self.ws();
                match self.t.get(self.i) {
                    Some(b'+') => {
                        self.i += 1;
                        v += self.term();
                    }
                    Some(b'-') => {
                        self.i += 1;
                        v -= self.term();
                    }
                    _ => return v,
                }
            }
        }
        fn term(&mut self) -> C64 {
            let mut v = self.power();
            loop {
                self.ws();
                if self.t.get(self.i) == Some(&b'*') && self.t.get(self.i + 1) != Some(&b'*') {
                    self.i += 1;
                    v *= self.power();
                } else if self.t.get(self.i) == Some(&b'/') {
                    self.i += 1;
                    v /= self.power();
                } else {
                    return v;
                }
            }
        }
        fn power(&mut self) -> C64 {
            let b = self.atom();
            self.ws();
            if self.t.get(self.i) == Some(&b'*') && self.t.get(self.i + 1) == Some(&b'*') {
                self.i += 2;
                let e = self.atom();
                return b.powi(e.re as i32);
            }
            b
        }
        fn atom(&mut self) -> C64 {
            self.ws();
            let c = self.t[self.i];
            if c == b'(' {
                self.i += 1;
                let v = self.expr();
                self.ws();
                self.i += 1; // ')'
                return v;
            }
            if c == b'-' {
                self.i += 1;
                return -self.atom();
            }
            let start = self.i;
            while self.i < self.t.len()
                && (self.t[self.i].is_ascii_alphanumeric()
                    || self.t[self.i] == b'_'
                    || self.t[self.i] == b'.')
            {
                self.i += 1;
            }
            let word = std::str::from_utf8(&self.t[start..self.i]).expect("ascii");
            match word.parse::<f64>() {
                Ok(v) => C64::new(v, 0.0),
                Err(_) => (self.vars)(word),
            }
        }
    }
    let mut p = P {
        t: f.as_bytes(),
        i: 0,
        vars,
    };
    p.expr()
}

#[test]
fn layouts_match_the_reference_formulas() {
    let Some(reference) = reference() else {
        panic!("the reference data in tests/reference/ is part of the repository")
    };
    let layouts = reference["layouts"].as_table().expect("layouts table");
    let c =
        lgnc::compile_paths(&[Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/layouts.lgn")]);
    assert!(c.diagnostics.is_empty());
    let mut rng = Rng(20201);
    let mut checked = 0;
    for (key, entry) in layouts {
        let name = key.replace('-', "_");
        let id = c
            .model
            .find(&name)
            .unwrap_or_else(|| panic!("std::layouts has no {name}"));
        let ItemDef::Network(net) = &c.model.item(id).def else {
            panic!("{name} is a network")
        };
        let formula = entry["formula"].as_str().expect("formula");
        for _ in 0..20 {
            let values: Vec<f64> = net
                .params
                .iter()
                .map(|p| match &p.name[..1] {
                    "k" => rng.log_uniform(1e4, 1e9),
                    "c" => rng.log_uniform(1e1, 1e7),
                    _ => rng.log_uniform(1e0, 1e4),
                })
                .collect();
            let q = lgnc::network::network_admittance(
                &c.model,
                c.model.id(id).expect("a network"),
                &values.iter().map(|v| Some(*v)).collect::<Vec<_>>(),
            )
            .expect("linear network");
            for k in 0..50 {
                let omega = 10f64.powf(-2.0 + 6.0 * k as f64 / 49.0);
                let s = C64::new(0.0, omega);
                let vars = |v: &str| -> C64 {
                    if v == "s" {
                        return s;
                    }
                    let i = net
                        .params
                        .iter()
                        .position(|p| p.name == v)
                        .unwrap_or_else(|| panic!("{name}: unknown symbol {v}"));
                    C64::new(values[i], 0.0)
                };
                let want = eval_formula(formula, &vars);
                let got = q.eval_c(s);
                let err = (got - want).norm() / want.norm();
                assert!(
                    err < 1e-10,
                    "{name} at ω = {omega}: {got} vs {want} (rel. error {err:e})"
                );
            }
        }
        checked += 1;
    }
    assert_eq!(checked, 9, "every layout (L1–L7, L6-2, Syn1) was checked");
}

#[test]
fn every_layout_is_positive_real_for_positive_parameters() {
    let c =
        lgnc::compile_paths(&[Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/layouts.lgn")]);
    let mut rng = Rng(7);
    for (id, item, net) in c.model.root_defs::<NetworkDef>() {
        for _ in 0..20 {
            let values: Vec<Option<f64>> = net
                .params
                .iter()
                .map(|_| Some(rng.log_uniform(1e1, 1e7)))
                .collect();
            let q = lgnc::network::network_admittance(&c.model, id, &values).expect("linear");
            let r = lgnc::pr::certify(&q);
            assert!(r.is_ok(), "{} with {values:?} is not PR: {r:?}", item.name);
        }
    }
}

#[test]
fn l6_2_at_table_6_2_has_a_zero_pair_near_2_hz() {
    let c =
        lgnc::compile_paths(&[Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/layouts.lgn")]);
    let id = c.model.find_def("L6_2").expect("L6_2");
    let q = lgnc::network::network_admittance(
        &c.model,
        id,
        &[Some(411.0), Some(7.631e4), Some(4963.0)],
    )
    .expect("linear");
    let pair = q
        .zeros()
        .into_iter()
        .find(|z| z.im > 0.0)
        .expect("a complex zero pair");
    let hz = pair.norm() / (2.0 * std::f64::consts::PI);
    // Section 5.2.3: the L6-2 optimum places a lightly damped zero pair near 2 Hz.
    assert!((1.5..2.5).contains(&hz), "zero pair at {hz} Hz");
}

#[test]
fn symbolic_forms_equal_the_reference_formulas() {
    let Some(reference) = reference() else {
        panic!("the reference data in tests/reference/ is part of the repository")
    };
    let layouts = reference["layouts"].as_table().expect("layouts table");
    let c =
        lgnc::compile_paths(&[Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/layouts.lgn")]);
    let mut rng = Rng(5150);
    for (key, entry) in layouts {
        let name = key.replace('-', "_");
        let id = c.model.find_def(&name).expect("layout");
        let sym = lgnc::network::symbolic_admittance(&c.model, id)
            .unwrap_or_else(|| panic!("{name} has a symbolic form"));
        let formula = entry["formula"].as_str().expect("formula");
        // Identity by evaluation at random points (Schwartz–Zippel): 50 points
        // in the parameters and s, each to 1e-12.
        for _ in 0..50 {
            let x: Vec<f64> = sym
                .names
                .iter()
                .map(|_| rng.log_uniform(0.1, 10.0))
                .collect();
            let s = C64::new(rng.next() - 0.5, 3.0 * rng.next());
            let vars = |v: &str| -> C64 {
                if v == "s" {
                    return s;
                }
                C64::new(
                    x[sym.names.iter().position(|n| n == v).expect("known symbol")],
                    0.0,
                )
            };
            let want = eval_formula(formula, &vars);
            let got = sym.eval(&x, s);
            assert!(
                (got - want).norm() <= 1e-12 * want.norm(),
                "{name}: {} vs {formula}",
                sym.text()
            );
        }
    }
    // The printed form of Eq. 5.3g (L6-2), expanded.
    let id = c.model.find_def("L6_2").expect("L6_2");
    let text = lgnc::network::symbolic_admittance(&c.model, id)
        .expect("symbolic")
        .text();
    assert_eq!(
        text,
        "(c2*b1*s^2 + (c1*c2 + b1*ka)*s + c1*ka + c2*ka) / (s*(b1*s + c1 + c2))"
    );
}

#[test]
fn the_printed_typos_of_the_thesis_are_detected() {
    // admittances.toml keeps the printed (typo) forms of Eq. 5.3e, 5.3h and 5.32;
    // the symbolic forms lgnc derives differ from them.
    let Some(reference) = reference() else {
        panic!("the reference data in tests/reference/ is part of the repository")
    };
    let layouts = reference["layouts"].as_table().expect("layouts table");
    let c =
        lgnc::compile_paths(&[Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib/layouts.lgn")]);
    for key in ["L5", "L7"] {
        let entry = &layouts[key];
        assert_eq!(entry["printed_matches"].as_bool(), Some(false));
        let printed = entry["printed"]
            .as_str()
            .expect("printed")
            .replace("b*(", "b1*(");
        let id = c.model.find_def(key).expect("layout");
        let sym = lgnc::network::symbolic_admittance(&c.model, id).expect("symbolic");
        let x: Vec<f64> = sym
            .names
            .iter()
            .enumerate()
            .map(|(i, _)| 1.3 + i as f64)
            .collect();
        let s = C64::new(0.2, 1.7);
        let vars = |v: &str| -> C64 {
            if v == "s" {
                return s;
            }
            match sym.names.iter().position(|n| n == v) {
                Some(i) => C64::new(x[i], 0.0),
                None => C64::new(2.5, 0.0), // the printed k2 of Eq. 5.3e, absent from L5
            }
        };
        let printed_value = eval_formula(&printed, &vars);
        assert!(
            (sym.eval(&x, s) - printed_value).norm() > 1e-6 * printed_value.norm(),
            "{key}: the printed formula should differ"
        );
    }
}
