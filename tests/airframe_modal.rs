//! Modal-form airframes (modes brought from another FE model) through the
//! same `modal_basis` as the stick model: inline modes, a JSON file, cut-off
//! and rigid flexibility.

use lgnc::airframe;
use lgnc::model::Flexibility;

fn source(file: Option<&str>) -> String {
    let file = file
        .map(|f| format!("        file = \"{f}\";\n"))
        .unwrap_or_default();
    format!(
        "airframe brought {{
    modal {{
        mass = 58740 kg;
        cg = (17.81 m, 0 m, 1.5 m);
        inertia = (1e6 kg*m^2, 2.903e6 kg*m^2, 3.5e6 kg*m^2);
{file}        point cockpit {{
            at = (2 m, 0 m, 1.85 m);
        }}
        point aft {{
            at = (27 m, 0 m, 1.85 m);
        }}
        mode {{
            frequency = 1.99 Hz;
            shape {{
                cockpit = (0, 0, 0.002);
                aft = (0, 0, -0.001);
            }}
        }}
        mode {{
            frequency = 40 Hz;
            damping = 0.02;
            shape {{
                cockpit = (0, 0.001, 0);
            }}
        }}
    }}
}}
"
    )
}

fn basis(
    text: String,
    cutoff: f64,
    flex: Flexibility,
) -> Result<airframe::ModalBasis, airframe::AirframeError> {
    basis_in(None, text, cutoff, flex)
}

/// As [`basis`], for a model saved at `path` (its directory is then the
/// project root, which the modal file must lie under).
fn basis_in(
    path: Option<std::path::PathBuf>,
    text: String,
    cutoff: f64,
    flex: Flexibility,
) -> Result<airframe::ModalBasis, airframe::AirframeError> {
    let c = lgnc::compile_text("brought.lgn", text, path);
    assert!(!c.has_errors(), "{:?}", c.diagnostics);
    let id = c.model.find_def("brought").expect("airframe");
    airframe::modal_basis(&c.model, id, None, cutoff, flex)
}

#[test]
fn inline_modes_pass_through() {
    let b = basis(source(None), 100.0, Flexibility::Full).expect("basis");
    assert_eq!(b.mass_kg, 58740.0);
    assert_eq!(b.inertia[1][1], 2.903e6);
    assert_eq!(b.point("aft"), Some(1));
    assert_eq!(b.modes.len(), 2);
    assert_eq!(b.modes[0].shape[1], [0.0, 0.0, -0.001, 0.0, 0.0, 0.0]);
    assert_eq!(b.modes[1].damping, 0.02);
    assert_eq!(
        basis(source(None), 10.0, Flexibility::Full)
            .expect("basis")
            .modes
            .len(),
        1
    );
    assert!(basis(source(None), 100.0, Flexibility::Rigid)
        .expect("basis")
        .modes
        .is_empty());
}

#[test]
fn modes_from_a_json_file() {
    let dir = std::env::temp_dir().join(format!("lgnc-modal-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("modes.json");
    std::fs::write(
        &path,
        r#"{ "modes": [
            { "frequency_hz": 4.38, "description": "Symmetric fuselage 1st bending", "symmetric": true,
              "shape": [[0, 0, 0.003, 0, 0.0001, 0], [0, 0, 0.004]] },
            { "frequency_hz": 1.99, "shape": [[0, 0, 0.002], [0, 0, -0.001]] } ] }"#,
    )
    .expect("write");
    let p = path.to_str().expect("path").replace('\\', "/");
    let model = Some(dir.join("brought.lgn"));
    let b = basis_in(model.clone(), source(Some(&p)), 100.0, Flexibility::Full).expect("basis");
    assert_eq!(b.modes.len(), 2);
    assert_eq!(b.modes[0].frequency_hz, 1.99, "sorted by frequency");
    assert_eq!(b.modes[0].damping, 0.05);
    assert_eq!(b.modes[1].description, "Symmetric fuselage 1st bending");
    assert_eq!(b.modes[1].shape[0][4], 0.0001);
    // A shape that does not match the points is an error, not a panic.
    std::fs::write(
        &path,
        r#"{ "modes": [ { "frequency_hz": 2, "shape": [[0, 0, 1]] } ] }"#,
    )
    .expect("write");
    let e =
        basis_in(model.clone(), source(Some(&p)), 100.0, Flexibility::Full).expect_err("bad shape");
    assert!(
        e.to_string().contains("1 shape entries for 2 points"),
        "{e}"
    );
    // The file lies outside the project root (E0104), or is missing (E0500):
    // both refused by `check`, at the string.
    let missing = dir.join("none.json");
    for (file, code) in [
        ("/nonexistent/modes.json", "E0104"),
        (missing.to_str().expect("path"), "E0500"),
    ] {
        let c = lgnc::compile_text("brought.lgn", source(Some(file)), model.clone());
        let d = c
            .diagnostics
            .iter()
            .find(|d| d.is_error())
            .expect("an error");
        assert_eq!(d.code, code, "{file}: {:?}", c.diagnostics);
        assert!(!d.primary.span.is_detached(), "located");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
