//! Every shipped `.lgn` file (stdlib and examples) checks without any
//! diagnostic and is already in `lgnc fmt` form; the stdlib's items that
//! users and tests rely on exist with the expected kinds.

use std::path::{Path, PathBuf};

use lgnc::model::{ItemDef, ItemKindName};

fn lgn_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("directory exists")
        .flatten()
        .map(|e| e.path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            lgn_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "lgn") {
            out.push(p);
        }
    }
}

fn shipped() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    lgn_files(&root.join("stdlib"), &mut files);
    lgn_files(&root.join("examples"), &mut files);
    assert!(
        files.len() >= 10,
        "found only {} shipped files",
        files.len()
    );
    files
}

#[test]
fn shipped_files_check_clean() {
    for f in shipped() {
        let c = lgnc::compile_paths(std::slice::from_ref(&f));
        let text =
            lgnc::diag::render_human(&c.diagnostics, &c.sources, lgnc::diag::RenderStyle::Plain);
        assert!(
            c.diagnostics.is_empty(),
            "{} has diagnostics:\n{text}",
            f.display()
        );
    }
}

#[test]
fn shipped_files_are_formatted() {
    for f in shipped() {
        let text = std::fs::read_to_string(&f).expect("readable");
        let formatted = lgnc::fmt::format_source(&f.display().to_string(), &text).expect("parses");
        assert_eq!(formatted, text, "{} is not in `lgnc fmt` form", f.display());
    }
}

fn root_item(file: &str, name: &str) -> (lgnc::Compilation, lgnc::model::ItemId) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let c = lgnc::compile_paths(&[path]);
    assert!(c.diagnostics.is_empty());
    let id = c
        .model
        .find(name)
        .unwrap_or_else(|| panic!("{file} has no item {name}"));
    (c, id)
}

#[test]
fn layouts_have_the_thesis_names_and_parameters() {
    let expect: &[(&str, &[&str])] = &[
        ("L1", &["k1", "c1", "b1", "ka"]),
        ("L2", &["c1", "b1", "ka"]),
        ("L3", &["c1", "b1", "ka"]),
        ("L4", &["k1", "c1", "b1", "ka"]),
        ("L5", &["k1", "c1", "c2", "b1", "ka"]),
        ("L6", &["k1", "c1", "c2", "b1", "ka"]),
        ("L6_2", &["c1", "c2", "b1", "ka"]),
        ("L7", &["k1", "c1", "b1", "ka"]),
        ("Syn1", &["k1", "k2", "k3", "c1", "b1", "b2"]),
    ];
    for (name, params) in expect {
        let (c, id) = root_item("stdlib/layouts.lgn", name);
        let net = c.model.network(id).expect("a network");
        let names: Vec<&str> = net.params.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(&names, params, "{name}");
        if let Some(ka) = net.params.iter().find(|p| p.name == "ka") {
            // Eq. 5.5: ka = 0.9 m0 g / (2 · 0.85 · st), from the reference data.
            assert_eq!(ka.default, Some(633610.0), "{name}.ka");
            assert_eq!(ka.dim, lgnc::units::Dim::STIFFNESS);
        }
    }
}

#[test]
fn cases_match_table_3_18() {
    let tables = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/reference/thesis-tables.toml"),
    );
    let Ok(tables) = tables else {
        panic!("the reference data in tests/reference/ is part of the repository")
    };
    for case in 1..=6 {
        let (c, id) = root_item("stdlib/cases.lgn", &format!("case{case}"));
        let ItemDef::Landing(l) = &c.model.item(id).def else {
            panic!("case{case} is not a landing case")
        };
        let row = reference_row(&tables, case);
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b.abs().max(1.0);
        assert!(close(l.mass_kg, row[0]), "case{case} mass");
        assert!(close(l.forward_m_s, row[1]), "case{case} forward");
        assert!(close(l.sink_m_s, row[2]), "case{case} sink");
        assert!(close(l.pitch_rad, row[3].to_radians()), "case{case} pitch");
    }
    let (c, id) = root_item("stdlib/cases.lgn", "case4");
    assert_eq!(c.model.item(id).def.kind(), ItemKindName::Landing);
}

/// (mass, forward, vertical, theta_deg) of Table 3.18's row, read from the TOML text.
fn reference_row(text: &str, case: usize) -> [f64; 4] {
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with(&format!("{{ case = {case},")))
        .expect("row present");
    let field = |key: &str| -> f64 {
        let start = line.find(&format!("{key} = ")).expect("key present") + key.len() + 3;
        let rest = &line[start..];
        let end = rest.find([',', ' ', '}']).unwrap_or(rest.len());
        rest[..end].parse().expect("number")
    };
    [
        field("mass"),
        field("forward_velocity"),
        field("vertical_velocity"),
        field("theta_deg"),
    ]
}

#[test]
fn a220_gears_follow_tables_3_2_and_3_7() {
    let (c, id) = root_item("stdlib/a220_300.lgn", "mlg");
    let ItemDef::Gear(g) = &c.model.item(id).def else {
        panic!("mlg is a gear")
    };
    assert_eq!(g.attach_m[0], 18.74);
    assert_eq!(g.attach_m[1], 3.36);
    assert!(g.mirror);
    assert_eq!(g.masses.body_kg, 570.6);
    assert_eq!(g.masses.piston_kg, 285.3);
    assert_eq!(g.stroke_m, 0.5);
    // 1e5 N·m/deg in SI.
    assert!((g.attachment_stiffness - 1e5 * 180.0 / std::f64::consts::PI).abs() < 1e-6);
    let ys: Vec<f64> = g.tyres.iter().map(|t| t.y_m).collect();
    assert_eq!(ys, [3.81, 2.92]);
    assert!((g.wheel_inertia_kg_m2 - (12.81 + 1.908)).abs() < 1e-12);
}

/// The binary carries its stdlib: copied into an empty directory, run from
/// there with a fresh cache and `LGNC_STDLIB` unset, it checks a shipped
/// example clean and names stdlib files `std/…`; no path of the build tree
/// appears in what it prints.
#[test]
fn a_copied_binary_needs_no_source_tree() {
    let dir = std::env::temp_dir().join(format!("lgnc-copied-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("cache")).expect("dir");
    let exe = dir.join("lgnc");
    std::fs::copy(env!("CARGO_BIN_EXE_lgnc"), &exe).expect("copy the binary");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::copy(root.join("examples/tail_down_op.lgn"), dir.join("op.lgn")).expect("copy");
    std::fs::write(
        dir.join("bad.lgn"),
        "use std::layouts::L2;\nnetwork X = L2(c1 = 1e5 N*s/m);\n",
    )
    .expect("write");
    let run = |file: &str| {
        let out = std::process::Command::new(&exe)
            .args(["check", file])
            .current_dir(&dir)
            .env_remove("LGNC_STDLIB")
            .env("XDG_CACHE_HOME", dir.join("cache"))
            .env("NO_COLOR", "1")
            .output()
            .expect("the copied binary runs");
        let text = String::from_utf8_lossy(&out.stdout).into_owned()
            + &String::from_utf8_lossy(&out.stderr);
        (out.status.code(), text)
    };
    let (code, text) = run("op.lgn");
    assert_eq!(code, Some(0), "{text}");
    let (code, text) = run("bad.lgn");
    assert_eq!(code, Some(1), "{text}");
    assert!(text.contains("std/layouts.lgn:"), "{text}");
    assert!(
        !text.contains(&root.display().to_string()),
        "the build tree shows: {text}"
    );
    let cached: Vec<_> = std::fs::read_dir(dir.join("cache/lgnc"))
        .expect("the stdlib was written into the cache")
        .flatten()
        .collect();
    assert_eq!(cached.len(), 1, "one stdlib directory");
    // Clean up the read-only files.
    let _ = std::process::Command::new("chmod")
        .args(["-R", "u+w"])
        .arg(&dir)
        .status();
    let _ = std::fs::remove_dir_all(&dir);
}
