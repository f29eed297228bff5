//! The 12-DOF beam element, assembly and eigen-solution against closed-form
//! results: cantilever and free-free uniform beams (bending in both planes,
//! torsion, axial) and a concentrated mass on a rigid offset.

use std::f64::consts::PI;

use lgnc::airframe::beam::{Part, Section, PARTS};
use lgnc::airframe::build::frame;
use lgnc::airframe::eigen;
use lgnc::airframe::geom::{self, V3};
use lgnc::airframe::structure::{Component, Element, NodeMass, Structure};

const L: f64 = 10.0;
const E: f64 = 70e9;
const G: f64 = 27e9;
const AREA: f64 = 0.01;
const IY: f64 = 2e-5;
const IZ: f64 = 8e-6;
const J: f64 = 1e-5;
/// Mass per length (kg/m) and torsional mass moment per length (kg·m).
const MU: f64 = 27.0;
const IT: f64 = 2700.0 * (IY + IZ);
/// Elements per beam: the first three modes of every kind converge to 0.5 %.
const N: usize = 60;

/// A uniform beam of length L along `dir`, lumped masses (translation and
/// torsional inertia about the axis; no rotary inertia, as Euler–Bernoulli).
fn beam(dir: V3, clamp: bool, with_mass: bool) -> Structure {
    let d = geom::unit(dir);
    let mut s = Structure::default();
    s.components.push(Component {
        name: "beam".into(),
        side: 1,
    });
    let nodes: Vec<usize> = (0..=N)
        .map(|i| s.add_node(geom::scale(d, L * i as f64 / N as f64), 0))
        .collect();
    s.clamped[nodes[0]] = clamp;
    let section = Section {
        ea: E * AREA,
        gj: G * J,
        ei_y: E * IY,
        ei_z: E * IZ,
    };
    for w in nodes.windows(2) {
        s.elements.push(Element {
            nodes: [w[0], w[1]],
            frame: frame(d),
            section,
            component: 0,
        });
    }
    if with_mass {
        let h = L / N as f64;
        for (i, &n) in nodes.iter().enumerate() {
            let trib = if i == 0 || i == N { h / 2.0 } else { h };
            let mut inertia = [[0.0; 3]; 3];
            for a in 0..3 {
                for b in 0..3 {
                    inertia[a][b] = IT * trib * d[a] * d[b];
                }
            }
            s.masses.push(NodeMass {
                node: n,
                mass: MU * trib,
                at: s.nodes[n],
                inertia,
                group: "beam".into(),
            });
        }
    }
    s
}

/// Flexible frequencies (Hz) whose strain energy is mostly of one part.
fn modes_by_part(s: &Structure) -> Vec<(Part, f64)> {
    let d = s.dofs();
    let (k, m) = s.assemble(&d);
    let e = eigen::solve(&k, &m, d.count, 1.0).expect("solves");
    let mut out = Vec::new();
    for (w2, q) in e.omega2.iter().zip(&e.shapes) {
        let f = w2.max(0.0).sqrt() / (2.0 * PI);
        if f < 1e-3 {
            continue;
        }
        let u = s.expand(&d, q);
        let mut tot = [0.0; 4];
        for p in s.energy_parts(&u) {
            for i in 0..4 {
                tot[i] += p[i];
            }
        }
        let i = (0..4)
            .max_by(|&a, &b| tot[a].total_cmp(&tot[b]))
            .unwrap_or(0);
        out.push((PARTS[i], f));
    }
    out
}

fn check(name: &str, got: &[(Part, f64)], part: Part, expect_rad_s: &[f64]) {
    let f: Vec<f64> = got.iter().filter(|m| m.0 == part).map(|m| m.1).collect();
    assert!(f.len() >= 3, "{name}: only {} {part:?} modes", f.len());
    for (i, w) in expect_rad_s.iter().enumerate() {
        let exact = w / (2.0 * PI);
        let err = (f[i] - exact) / exact;
        println!(
            "{name} {part:?} mode {}: {:.5} Hz, exact {:.5} Hz, {:+.3} %",
            i + 1,
            f[i],
            exact,
            100.0 * err
        );
        assert!(
            err.abs() < 0.005,
            "{name} {part:?} mode {}: {} Hz vs {exact} Hz",
            i + 1,
            f[i]
        );
    }
}

fn bending(beta_l: &[f64], ei: f64) -> Vec<f64> {
    beta_l
        .iter()
        .map(|b| b * b * (ei / (MU * L.powi(4))).sqrt())
        .collect()
}

fn wave(orders: &[f64], stiff: f64, inertia: f64) -> Vec<f64> {
    orders
        .iter()
        .map(|n| n * PI / L * (stiff / inertia).sqrt())
        .collect()
}

/// Directions: along x (fuselage frame) and a swept, dihedralled wing axis.
const DIRS: [V3; 2] = [[1.0, 0.0, 0.0], [0.45, 0.88, 0.15]];

#[test]
fn cantilever_against_closed_form() {
    let cant = [1.875_104_07, 4.694_091_13, 7.854_757_44];
    let quarter = [0.5, 1.5, 2.5];
    for dir in DIRS {
        let got = modes_by_part(&beam(dir, true, true));
        check("cantilever", &got, Part::BendZ, &bending(&cant, E * IZ));
        check("cantilever", &got, Part::BendY, &bending(&cant, E * IY));
        check(
            "cantilever",
            &got,
            Part::Torsion,
            &wave(&quarter, G * J, IT),
        );
        check(
            "cantilever",
            &got,
            Part::Axial,
            &wave(&quarter, E * AREA, MU),
        );
    }
}

#[test]
fn free_free_against_closed_form() {
    let free = [4.730_040_74, 7.853_204_62, 10.995_607_84];
    let half = [1.0, 2.0, 3.0];
    for dir in DIRS {
        let s = beam(dir, false, true);
        // Six rigid-body modes first.
        let d = s.dofs();
        let (k, m) = s.assemble(&d);
        let e = eigen::solve(&k, &m, d.count, 1.0).expect("solves");
        let rigid = e.omega2.iter().filter(|w| w.abs() < 1e-6).count();
        assert_eq!(rigid, 6, "{:?}", &e.omega2[..8]);
        let got = modes_by_part(&s);
        check("free-free", &got, Part::BendZ, &bending(&free, E * IZ));
        check("free-free", &got, Part::BendY, &bending(&free, E * IY));
        check("free-free", &got, Part::Torsion, &wave(&half, G * J, IT));
        check("free-free", &got, Part::Axial, &wave(&half, E * AREA, MU));
    }
}

/// A massless cantilever carrying a point mass on a rigid arm `d` beyond its
/// tip: the tip flexibility under a force at the mass is
/// `(L³/3 + L² d + L d²)/EI` (force and moment `P d` at the tip), so
/// `ω² = EI / (m (L³/3 + L² d + L d²))` in each bending plane, and
/// `ω² = EA / (m L)` axially.
#[test]
fn offset_mass_against_hand_computation() {
    let (m, arm) = (500.0, 1.5);
    for dir in DIRS {
        let mut s = beam(dir, true, false);
        let tip = s.nodes.len() - 1;
        let d = geom::unit(dir);
        s.masses.push(NodeMass {
            node: tip,
            mass: m,
            at: geom::add(s.nodes[tip], geom::scale(d, arm)),
            inertia: [[0.0; 3]; 3],
            group: "tip".into(),
        });
        let dofs = s.dofs();
        let (k, mm) = s.assemble(&dofs);
        let e = eigen::solve(&k, &mm, dofs.count, 1.0).expect("solves");
        assert_eq!(e.omega2.len(), 3, "a point mass has three DOFs");
        let flex = L.powi(3) / 3.0 + L * L * arm + L * arm * arm;
        let mut expect = vec![E * IZ / (m * flex), E * IY / (m * flex), E * AREA / (m * L)];
        expect.sort_by(f64::total_cmp);
        for (got, want) in e.omega2.iter().zip(&expect) {
            let err = (got - want) / want;
            println!(
                "offset mass: ω² = {got:.6e}, hand {want:.6e} ({:+.2e})",
                err
            );
            assert!(err.abs() < 1e-7, "{got} vs {want}");
        }
    }
}

/// The free-free uniform beam's first bending mode, mass-normalised, at a
/// point 0.3 L from one end (where a gear would attach to a wing): its
/// translation and rotation against the closed form (issue 22). With
/// βL = 4.730, σ = (cosh βL − cos βL)/(sinh βL − sin βL) and
/// W(x) = cosh βx + cos βx − σ(sinh βx + sin βx), ∫₀ᴸ W² dx = L, so
/// φ = W/√(μL) and its slope φ' = β W'(βx)/√(μL).
#[test]
fn free_free_mode_shape_at_a_point_against_closed_form() {
    let s = beam([1.0, 0.0, 0.0], false, true);
    let d = s.dofs();
    let (k, m) = s.assemble(&d);
    let e = eigen::solve(&k, &m, d.count, 1.0).expect("solves");
    let first = e
        .omega2
        .iter()
        .position(|w| w.abs() >= 1e-6)
        .expect("a flexible mode");
    let u = s.expand(&d, &e.shapes[first]);
    let beta = 4.730_040_74 / L;
    let sigma = ((beta * L).cosh() - (beta * L).cos()) / ((beta * L).sinh() - (beta * L).sin());
    let w = |x: f64| {
        (beta * x).cosh() + (beta * x).cos() - sigma * ((beta * x).sinh() + (beta * x).sin())
    };
    let slope = |x: f64| {
        beta * ((beta * x).sinh()
            - (beta * x).sin()
            - sigma * ((beta * x).cosh() + (beta * x).cos()))
    };
    let norm = (MU * L).sqrt();
    let node = (0.3 * N as f64).round() as usize;
    let x = L * node as f64 / N as f64;
    // The weakest plane bends first (EI_z < EI_y): deflection v along y,
    // rotation θ_z = dv/dx. The sign of a mode is arbitrary: fix it at the end.
    let sign = u[0][1].signum() * w(0.0).signum();
    let (v, theta) = (sign * u[node][1], sign * u[node][5]);
    let (v_exact, theta_exact) = (w(x) / norm, slope(x) / norm);
    println!(
        "x = {x} m: v {v:.6e} (exact {v_exact:.6e}), θ_z {theta:.6e} (exact {theta_exact:.6e})"
    );
    assert!(
        (v - v_exact).abs() < 5e-3 * v_exact.abs(),
        "{v} against {v_exact}"
    );
    assert!(
        (theta - theta_exact).abs() < 5e-3 * theta_exact.abs(),
        "{theta} against {theta_exact}"
    );
    // Nothing out of the plane.
    assert!(u[node][2].abs() < 1e-9 * v.abs() && u[node][4].abs() < 1e-9 * theta.abs());
}
