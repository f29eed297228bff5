//! `lgnc export --to spice|json`: the exported text, and ngspice as an oracle.
//!
//! For every layout of `std::layouts` at its Table 6.2 optimum
//! (`examples/layouts.lgn`), the netlists of `examples/bridge.lgn`, and some
//! networks written here (extreme values, levers in netlists and expressions,
//! instances inside netlists, open elements, a floating lever side), the
//! exported netlist is run with `ngspice -b` and its AC admittance
//! −I(V1)/V(in) is compared with `lgnc::network::network_admittance` at every
//! frequency of the sweep: relative error below 1e-6.
//!
//! Without ngspice on PATH the oracle tests print `SKIPPED` and pass, unless
//! `LGNC_REQUIRE_ORACLES` is set (CI), when they fail.

mod common;
use common::lgnc;

use std::path::{Path, PathBuf};
use std::process::Command;

use lgnc::algebra::C64;
use lgnc::export::{self, spice, Edge};
use lgnc::model::Model;

const TOLERANCE: f64 = 1e-6;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// A fresh directory for one call: tests run in parallel threads of one
/// process, and two of them export the same network (`Ladder` in both
/// `netlist_admittances_match_ngspice` and the extreme-values test), so the
/// process id and the tag alone collided and one removed the other's files.
fn temp_dir(tag: &str) -> PathBuf {
    use std::sync::atomic::{AtomicUsize, Ordering};
    static NEXT: AtomicUsize = AtomicUsize::new(0);
    let k = NEXT.fetch_add(1, Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("lgnc-spice-{}-{k}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// Whether ngspice can run; otherwise says so loudly (and fails when oracles are required).
fn ngspice_available() -> bool {
    let ok = Command::new("ngspice")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    if !ok {
        eprintln!("SKIPPED: ngspice not installed (apt-get install ngspice)");
        assert!(
            std::env::var_os("LGNC_REQUIRE_ORACLES").is_none(),
            "ngspice is required when LGNC_REQUIRE_ORACLES is set"
        );
    }
    ok
}

fn compile(path: &Path) -> Model {
    let c = lgnc::compile_paths(&[path.to_path_buf()]);
    assert!(!c.has_errors(), "{}: {:?}", path.display(), c.diagnostics);
    c.model
}

/// Parameter values by name (SI) in the network's parameter order.
fn values(model: &Model, name: &str, sets: &[(&str, f64)]) -> Vec<Option<f64>> {
    let def: &lgnc::model::NetworkDef = model.get(model.find_def(name).expect("network exists"));
    def.params
        .iter()
        .map(|p| sets.iter().find(|(n, _)| *n == p.name).map(|(_, v)| *v))
        .collect()
}

/// Parses ngspice `wrdata` output: rows of numbers (a header line is skipped).
fn parse_rows(text: &str) -> Vec<Vec<f64>> {
    text.lines()
        .filter_map(|l| {
            let row: Option<Vec<f64>> = l.split_whitespace().map(|t| t.parse().ok()).collect();
            row.filter(|r| !r.is_empty())
        })
        .collect()
}

/// The admittance scale α of an exported netlist (1 when unscaled).
fn alpha_of(netlist: &str) -> f64 {
    netlist
        .lines()
        .find_map(|l| l.strip_prefix("* admittance scale: alpha = "))
        .and_then(|rest| rest.split_whitespace().next())
        .map(|v| v.parse().expect("alpha is a number"))
        .unwrap_or(1.0)
}

/// Exports `name` with the CLI, runs ngspice, and returns the largest
/// relative error of its admittance against lgnc's at the sweep frequencies
/// (checking on the way that ngspice agrees with a direct nodal solve of the
/// exported graph).
fn oracle(file: &Path, name: &str, sets: &[(&str, f64)]) -> f64 {
    oracle_with(file, name, sets, &[], true)
}

/// The sweep `.ac dec N START STOP` of a netlist.
fn sweep_of(netlist: &str) -> (f64, f64, f64) {
    let l = netlist
        .lines()
        .find(|l| l.starts_with(".ac dec "))
        .expect("an .ac card");
    let v: Vec<f64> = l[8..]
        .split_whitespace()
        .map(|t| t.parse().expect("number"))
        .collect();
    (v[0], v[1], v[2])
}

/// [`oracle`] with extra CLI arguments; with `check_lgnc` false, the error
/// against lgnc's admittance is measured and printed but not asserted (the
/// direct solve of the exported graph is always asserted).
fn oracle_with(
    file: &Path,
    network: &str,
    sets: &[(&str, f64)],
    extra: &[&str],
    check_lgnc: bool,
) -> f64 {
    // Runs of the same network differ in their temp dirs and messages.
    let label = [network]
        .into_iter()
        .chain(extra.iter().copied())
        .collect::<Vec<_>>()
        .join(" ");
    let name = network;
    let dir = temp_dir(&label.replace(' ', "_"));
    let cir = dir.join(format!("{name}.cir"));
    let set_args: Vec<String> = sets.iter().map(|(n, v)| format!("{n}={v:e}")).collect();
    let mut args = vec![
        "export".to_string(),
        file.display().to_string(),
        name.to_string(),
        "--to".to_string(),
        "spice".to_string(),
        "-o".to_string(),
        cir.display().to_string(),
    ];
    for s in &set_args {
        args.push("--set".to_string());
        args.push(s.clone());
    }
    args.extend(extra.iter().map(|s| s.to_string()));
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (code, _, err) = lgnc(&args);
    assert_eq!(code, 0, "export {name}: {err}");
    let netlist = std::fs::read_to_string(&cir).expect("netlist written");
    let out = Command::new("ngspice")
        .arg("-b")
        .arg(&cir)
        .current_dir(&dir)
        .output()
        .expect("ngspice runs");
    let data_path = dir.join(format!("{name}_ac.data"));
    let name = label.as_str();
    let data = std::fs::read_to_string(&data_path).unwrap_or_else(|e| {
        panic!(
            "{name}: no ngspice result ({e}); exit {:?}\nstdout:\n{}\nstderr:\n{}\nnetlist:\n{netlist}",
            out.status.code(),
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    });
    assert!(out.status.success(), "{name}: ngspice failed");
    let rows = parse_rows(&data);

    let alpha = alpha_of(&netlist);
    let model = compile(file);
    let id = model.find_def(network).expect("network exists");
    let vals = values(&model, network, sets);
    let graph = export::flatten(&model, id, &vals).expect("flattens");
    let q = lgnc::network::network_admittance(&model, id, &vals);
    let (per_decade, start, stop) = sweep_of(&netlist);
    assert!(
        rows.len() as f64 >= per_decade * (stop / start).log10().round(),
        "{name}: {} rows",
        rows.len()
    );
    let mut worst: f64 = 0.0;
    let mut worst_direct: f64 = 0.0;
    for r in &rows {
        assert_eq!(r.len(), 7, "{name}: frequency and three complex columns");
        let f = r[0];
        let v = C64::new(r[1], r[2]);
        let i = C64::new(r[3], r[4]);
        let q_adm = C64::new(r[5], r[6]);
        let q_spice = -i / v / alpha;
        assert!(
            (q_spice - q_adm).norm() <= 1e-12 * q_adm.norm(),
            "{name}: q_adm column"
        );
        let omega = 2.0 * std::f64::consts::PI * f;
        let q_direct = graph.admittance_jw(omega).expect("direct solve");
        worst_direct = worst_direct.max((q_spice - q_direct).norm() / q_direct.norm());
        let rel = match &q {
            Ok(q) => {
                let q_ref = q.eval_jw(omega);
                (q_spice - q_ref).norm() / q_ref.norm()
            }
            Err(_) => f64::NAN,
        };
        assert!(
            rel.is_finite() || !check_lgnc,
            "{name} at {f} Hz: ngspice {q_spice}, lgnc {:?}",
            q.as_ref().map(|q| q.eval_jw(omega))
        );
        // NaN sticks, so that a broken reference shows as NaN.
        worst = if rel.is_nan() || worst.is_nan() {
            f64::NAN
        } else {
            worst.max(rel)
        };
    }
    eprintln!(
        "{name}: {} points, {start:e}..{stop:e} Hz, alpha {alpha:e}, max relative error {worst:.3e} \
         (against a direct nodal solve of the exported graph: {worst_direct:.3e})",
        rows.len()
    );
    assert!(
        worst_direct < TOLERANCE,
        "{name}: ngspice differs from a direct solve of the exported graph by {worst_direct:e}\n{netlist}"
    );
    assert!(
        worst < TOLERANCE || !check_lgnc,
        "{name}: max relative error {worst:e} against lgnc's admittance, although ngspice \
         agrees with a direct solve of the exported graph to {worst_direct:e}: \
         network_admittance is wrong here\n{netlist}"
    );
    let _ = std::fs::remove_dir_all(&dir);
    worst
}

/// The text of a network exported with the library, from an expression.
fn exported_expr(expr: &str) -> String {
    let c = lgnc::compile_expr(expr, None, lgnc::ExprMode::Network, &[]);
    assert!(!c.has_errors(), "{expr}: {:?}", c.diagnostics);
    let id = c
        .model
        .find_def(lgnc::EXPR_ITEM)
        .expect("the expression item");
    spice::export(&c.model, id, &[]).expect("exports")
}

#[test]
fn spring_parallel_damper_elements() {
    let text = exported_expr("spring(2 N/m) || damper(3 N*s/m)");
    assert!(text.starts_with("* lgnc: electrical analogue of network `expr`"));
    assert!(text.contains("\nV1 in 0 AC 1\n"), "{text}");
    assert!(text.contains("\nL1 in 0 0.5\n"), "{text}");
    assert!(text.contains("\nR1 in 0 0.333333"), "{text}");
    assert!(text.contains("* spring k = 2 N/m from a to b"), "{text}");
    assert!(text.contains("force <-> current, velocity <-> voltage"));
    assert!(text.contains("-I(V1)/V(in)"));
    // The zero at k/c = 2/3 rad/s (0.106 Hz): two decades beyond the
    // enclosing decade (0.01..1 Hz) on each side.
    assert!(text.contains("\n.ac dec 50 0.001 100\n"), "{text}");
    // |Q| stays below 1e4 over the sweep: the plain analogue, no scale.
    assert!(!text.contains("alpha"), "{text}");
    assert!(text.contains("\nlet q_adm = -i(v1)/v(in)\n"), "{text}");
    assert!(text.contains("\n.control\n"));
    assert!(text.contains("\nrun\n"));
    assert!(text.contains("\nwrdata expr_ac.data v(in) i(v1) q_adm\n"));
    assert!(text.contains("\n.endc\n.end\n"));
    assert!(text.is_ascii());
}

#[test]
fn inerter_is_a_two_terminal_capacitor_and_series_gets_internal_nodes() {
    let text = exported_expr("inerter(100 kg) -- spring(1e9 N/m) -- damper(4 N*s/m)");
    assert!(text.contains("\nC1 in x1 100\n"), "{text}");
    assert!(text.contains("\nL1 x1 x2 1e-9\n"), "{text}");
    assert!(text.contains("\nR1 x2 0 0.25\n"), "{text}");
}

#[test]
fn lever_is_an_ideal_transformer() {
    let text = exported_expr("lever(2, damper(3 N*s/m))");
    // Primary (x1, 0) moves twice as fast as the terminals (in, 0).
    assert!(text.contains("\nE1 x1 lever1_sense in 0 2\n"), "{text}");
    assert!(text.contains("\nVE1 lever1_sense 0 0\n"), "{text}");
    assert!(text.contains("\nF1 0 in VE1 2\n"), "{text}");
    assert!(text.contains("\nR1 x1 0 0.333333"), "{text}");
}

#[test]
fn zero_elements_are_open_circuits() {
    let text = exported_expr("spring(5 N/m) || (damper(0 N*s/m) -- inerter(2 kg))");
    assert!(text.contains("damper c = 0 N*s/m from a to x1: open circuit, left out"));
    assert!(!text.contains("\nR1 "), "{text}");
    assert!(text.contains("\nC1 x1 0 2\n"), "{text}");
}

#[test]
fn parameters_and_source_in_the_header() {
    let file = root().join("examples/bridge.lgn");
    let (code, out, err) = lgnc(&[
        "export",
        "examples/bridge.lgn",
        "Bridge",
        "--to",
        "spice",
        "--set",
        "k1=1e5,k2=3e5 N/m,b1=200kg,c1=2e3,c3=5e3",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("* from examples/bridge.lgn"), "{out}");
    assert!(out.contains("*   k1 = 100000 N/m"), "{out}");
    assert!(out.contains("*   b1 = 200 kg"), "{out}");
    assert!(out.contains("*   c3 = 5000 N*s/m"), "{out}");
    assert!(file.is_file());
}

#[test]
fn json_graph_of_a_netlist_and_a_lever() {
    let (code, out, err) = lgnc(&[
        "export",
        "examples/bridge.lgn",
        "Bridge",
        "--to",
        "json",
        "--set",
        "k1=1e5,k2=3e5,b1=200,c1=2e3,c3=5e3",
    ]);
    assert_eq!(code, 0, "{err}");
    let g: export::Graph = serde_json::from_str(&out).expect("graph JSON");
    assert_eq!(g.terminals, ["a".to_string(), "b".to_string()]);
    assert_eq!(g.edges.len(), 5);
    assert_eq!(
        g.edges[4],
        Edge::Damper {
            value: 5e3,
            from: "n1".into(),
            to: "n2".into()
        }
    );
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(
        v["edges"][0],
        serde_json::json!({"kind": "spring", "value": 1e5, "from": "a", "to": "n1"})
    );

    let (code, out, _) = lgnc(&[
        "export",
        "examples/bridge.lgn",
        "Geared",
        "--to",
        "json",
        "--set",
        "c=3",
    ]);
    assert_eq!(code, 0);
    let v: serde_json::Value = serde_json::from_str(&out).expect("JSON");
    assert_eq!(
        v["edges"][0],
        serde_json::json!({"kind": "lever", "ratio": 2.0, "primary": ["m", "b"], "secondary": ["a", "b"]})
    );
}

#[test]
fn instances_are_flattened_with_prefixed_nodes() {
    let model = compile(&root().join("examples/layouts.lgn"));
    let id = model.find_def("L5_opt").expect("L5_opt");
    let g = export::flatten(&model, id, &[]).expect("flattens");
    let values: Vec<(String, f64)> = g
        .edges
        .iter()
        .map(|e| match e {
            Edge::Spring { value, .. } => ("k".to_string(), *value),
            Edge::Damper { value, .. } => ("c".to_string(), *value),
            Edge::Inerter { value, .. } => ("b".to_string(), *value),
            Edge::Lever { ratio, .. } => ("r".to_string(), *ratio),
        })
        .collect();
    let want = [
        ("k", 633610.0),
        ("k", 8.946e5),
        ("c", 219.0),
        ("c", 3.593e5),
        ("b", 102.5),
    ];
    assert_eq!(values.len(), want.len());
    for ((k, v), (wk, wv)) in values.iter().zip(want) {
        assert_eq!((k.as_str(), *v), (wk, wv));
    }
    assert!(g.nodes().iter().any(|n| n.starts_with("L5_x")));
}

#[test]
fn nonlinear_elements_are_refused() {
    let dir = temp_dir("nonlinear");
    let p = dir.join("strut.lgn");
    std::fs::write(
        &p,
        "use std::struts::oleo;\n\
         network Oleo = oleo(F0 = 10805 N, C0 = 25294 N*s^2/m^2);\n\
         network Mixed = spring(1e5 N/m) || orifice(100 N*s^2/m^2);\n",
    )
    .expect("writable");
    let ps = p.display().to_string();
    for name in ["Oleo", "Mixed"] {
        for to in ["spice", "json"] {
            let out = dir.join("out.cir");
            let (code, stdout, err) = lgnc(&[
                "export",
                &ps,
                name,
                "--to",
                to,
                "-o",
                &out.display().to_string(),
            ]);
            assert_eq!(code, 1, "{name}: {err}");
            assert!(err.contains("nonlinear element"), "{err}");
            assert!(stdout.is_empty());
            assert!(!out.exists(), "nothing written");
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn usage_errors() {
    let (code, _, err) = lgnc(&["export", "examples/bridge.lgn", "Nope", "--to", "spice"]);
    assert_eq!(code, 1);
    assert!(err.contains("no network named `Nope`"), "{err}");
    let (code, _, err) = lgnc(&["export", "examples/bridge.lgn", "Bridge", "--to", "spice"]);
    assert_eq!(code, 1);
    assert!(err.contains("has no value"), "{err}");
    let (code, _, _) = lgnc(&["export", "no/such.lgn", "X", "--to", "spice"]);
    assert_eq!(code, 2);
    let (code, _, _) = lgnc(&["export", "examples/bridge.lgn", "Geared", "--to", "verilog"]);
    assert_eq!(code, 2);
}

#[test]
fn table_6_2_layouts_match_ngspice() {
    if !ngspice_available() {
        return;
    }
    let file = root().join("examples/layouts.lgn");
    for name in [
        "L1_opt", "L2_opt", "L3_opt", "L4_opt", "L5_opt", "L6_opt", "L6_2_opt", "L7_opt",
        "Syn1_opt",
    ] {
        oracle(&file, name, &[]);
    }
    // The plain analogue (no admittance scale) is accurate for these values too.
    for name in ["L1_opt", "Syn1_opt"] {
        oracle_with(&file, name, &[], &["--no-scale"], true);
    }
    // The layouts themselves, with --set.
    oracle(
        &file,
        "L6_2",
        &[("c1", 411.0), ("c2", 7.631e4), ("b1", 4.963e3)],
    );
    oracle(
        &file,
        "L5",
        &[
            ("k1", 2e6),
            ("c1", 1e3),
            ("c2", 5e4),
            ("b1", 300.0),
            ("ka", 7e5),
        ],
    );
}

const BRIDGE_SETS: [[(&str, f64); 5]; 2] = [
    [
        ("k1", 1e5),
        ("k2", 3e5),
        ("b1", 200.0),
        ("c1", 2e3),
        ("c3", 5e3),
    ],
    [
        ("k1", 7.753e7),
        ("k2", 633610.0),
        ("b1", 4963.0),
        ("c1", 411.0),
        ("c3", 7.631e4),
    ],
];

#[test]
fn bridge_and_lever_netlists_match_ngspice() {
    if !ngspice_available() {
        return;
    }
    let file = root().join("examples/bridge.lgn");
    oracle(&file, "Geared", &[("c", 3e3)]);
    oracle(&file, "GearedExpr", &[("c", 7.5e4)]);
    // The export against a direct solve; lgnc's rational admittance of the
    // bridge is wrong (see `netlist_admittances_match_ngspice`).
    for sets in &BRIDGE_SETS {
        oracle_with(&file, "Bridge", sets, &[], false);
    }
}

const EXTRA: &str = r#"
use std::layouts::{Syn1, L4};

/// Syn1 at the corners of its design space: L ~ 1e-9 H, C ~ 1e4 F.
network Stiff = Syn1(k1 = 1e9 N/m, k2 = 1e9 N/m, k3 = 598410 N/m, c1 = 1e7 N*s/m, b1 = 1e4 kg, b2 = 1e4 kg);
network Soft = Syn1(k1 = 6e5 N/m, k2 = 1e9 N/m, k3 = 2e6 N/m, c1 = 1e3 N*s/m, b1 = 10 kg, b2 = 1e4 kg);

/// The Brune-cycle shape of docs/language.md, with a lever in a netlist.
network Cycle(k1, k2: stiffness, b1: inertance, c1: damping, r: ratio = 2) between a, b {
    spring(k1) from a to n;
    inerter(b1) from n to b;
    lever(r) from (n, b) to (m, b);
    spring(k2) from m to p;
    damper(c1) from p to b;
}

/// Instances and series/parallel expressions inside a netlist.
network Ladder(k: stiffness, c: damping, b: inertance) between a, b {
    Cell(k, b) from a to n;
    (spring(k) || damper(c)) -- inerter(b) from n to b;
    damper(c) from a to b;
    L4(k1 = 2 * k, c1 = c, b1 = b) from n to b;
}

network Cell(k: stiffness, b: inertance) = spring(k) || inerter(b);

/// Nested levers in expressions, and a netlist instance behind a lever.
network Nested = lever(0.5, spring(2e5 N/m) -- lever(3, damper(1e3 N*s/m) || inerter(50 kg)))
    || lever(1.5, Cycle(k1 = 1e5 N/m, k2 = 4e5 N/m, b1 = 30 kg, c1 = 2e3 N*s/m, r = 0.7));

/// A lever whose secondary pair does not touch the terminals' nodes.
network Floating between a, b {
    spring(3e5 N/m) from a to b;
    lever(2) from (a, b) to (x, y);
    damper(4e3 N*s/m) from x to y;
    inerter(20 kg) from x to y;
}

/// Open elements: a zero damper opens its branch.
network Open = spring(1e5 N/m) || (damper(0 N*s/m) -- inerter(10 kg)) || (inerter(0 kg) -- spring(1 N/m))
    || damper(300 N*s/m);
"#;

fn extra_file(tag: &str) -> (PathBuf, PathBuf) {
    let dir = temp_dir(tag);
    let file = dir.join("extra.lgn");
    std::fs::write(&file, EXTRA).expect("writable");
    (dir, file)
}

/// The netlists of [`EXTRA`] with their `--set` values.
const EXTRA_NETLISTS: [(&str, &[(&str, f64)]); 4] = [
    (
        "Cycle",
        &[
            ("k1", 1e5),
            ("k2", 4e5),
            ("b1", 30.0),
            ("c1", 2e3),
            ("r", 3.0),
        ],
    ),
    ("Ladder", &[("k", 5e5), ("c", 2e4), ("b", 100.0)]),
    ("Nested", &[]),
    ("Floating", &[]),
];

#[test]
fn extreme_values_levers_and_nested_netlists_match_ngspice() {
    if !ngspice_available() {
        return;
    }
    let (dir, file) = extra_file("extra");
    for name in ["Stiff", "Soft", "Open"] {
        oracle(&file, name, &[]);
    }
    // The export against a direct solve (see `netlist_admittances_match_ngspice`).
    for (name, sets) in EXTRA_NETLISTS {
        oracle_with(&file, name, sets, &[], false);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// lgnc's rational admittance of netlists (exact nodal analysis) against
/// ngspice: bridges, a Brune-cycle shape with a lever, instances inside a
/// netlist, and a lever whose secondary side floats.
#[test]
fn netlist_admittances_match_ngspice() {
    if !ngspice_available() {
        return;
    }
    let bridge = root().join("examples/bridge.lgn");
    for sets in &BRIDGE_SETS {
        oracle(&bridge, "Bridge", sets);
    }
    let (dir, file) = extra_file("netlists");
    for (name, sets) in EXTRA_NETLISTS {
        oracle(&file, name, sets);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn large_admittances_are_scaled_and_the_plain_analogue_is_available() {
    let dir = temp_dir("scale");
    let file = dir.join("extra.lgn");
    std::fs::write(&file, EXTRA).expect("writable");
    let f = file.display().to_string();
    let (code, out, err) = lgnc(&["export", &f, "Stiff", "--to", "spice"]);
    assert_eq!(code, 0, "{err}");
    // |Q| reaches ~1e10 N*s/m at the bottom of the sweep: alpha = 1e-10.
    assert!(out.contains("* admittance scale: alpha = 1e-10 "), "{out}");
    assert!(
        out.contains("\nlet q_adm = -i(v1)/v(in)*10000000000\n"),
        "{out}"
    );
    // L = 1/(alpha k) = 1/(1e-10 * 1e9) = 10 H; C = alpha b = 1e-6 F.
    assert!(out.contains("\nL1 in Syn1_x1 10\n"), "{out}");
    assert!(out.contains("\nC1 in Syn1_x1 1e-6\n"), "{out}");
    let (code, out, err) = lgnc(&["export", &f, "Stiff", "--to", "spice", "--no-scale"]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("alpha"), "{out}");
    assert!(out.contains("\nL1 in Syn1_x1 1e-9\n"), "{out}");
    assert!(out.contains("\nC1 in Syn1_x1 10000\n"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}
