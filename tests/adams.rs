//! Integration tests of the MSC Adams property-file reader (`lgnc::adams`):
//! the thesis reference files, the proper Adams forms of the same files, unit
//! conversion, one test per diagnostic, and mutated files that must never panic.

use std::f64::consts::PI;
use std::path::PathBuf;

use lgnc::adams::{parse, read_road, read_tyre, si_factor, Road, Tyre, UnitKind};
use lgnc::diag::{render_human, Diagnostic, RenderStyle, Sink};
use lgnc::source::{FileId, SourceMap};

const LBF: f64 = 4.4482216152605;
const INCH: f64 = 0.0254;
const DEG: f64 = PI / 180.0;

/// The reference directories: the tests' copy, and the stdlib copy if present.
fn reference_dirs() -> Vec<PathBuf> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let mut dirs = vec![root.join("tests/reference/tyres")];
    let stdlib = root.join("stdlib/tyres");
    if stdlib.join("mlg.tir").exists() {
        dirs.push(stdlib);
    }
    dirs
}

fn reference(name: &str) -> Vec<String> {
    reference_dirs()
        .into_iter()
        .map(|d| {
            std::fs::read_to_string(d.join(name))
                .unwrap_or_else(|e| panic!("{}: {e}", d.join(name).display()))
        })
        .collect()
}

fn tyre(text: &str) -> (Option<Tyre>, Sink) {
    let mut sink = Sink::new();
    (read_tyre(FileId(0), text, &mut sink), sink)
}

fn road(text: &str) -> (Option<Road>, Sink) {
    let mut sink = Sink::new();
    (read_road(FileId(0), text, &mut sink), sink)
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(f64::MIN_POSITIVE)
}

#[track_caller]
fn assert_close(a: f64, b: f64) {
    assert!(close(a, b, 1e-9), "{a} != {b}");
}

/// Renders the diagnostics, for assertion messages.
fn show(text: &str, sink: &Sink) -> String {
    let mut map = SourceMap::new();
    map.add("test.tir", None, text.to_string());
    render_human(sink.diagnostics(), &map, RenderStyle::Plain)
}

/// The only diagnostic, which must have this code.
#[track_caller]
fn only<'s>(text: &str, sink: &'s Sink, code: &str) -> &'s Diagnostic {
    let diags = sink.diagnostics();
    assert!(
        diags.len() == 1 && diags[0].code == code,
        "expected one {code}, got:\n{}",
        show(text, sink)
    );
    &diags[0]
}

fn span_text<'t>(text: &'t str, d: &Diagnostic) -> &'t str {
    &text[d.primary.span.range()]
}

/// 1-based line of the diagnostic's primary span.
fn line_of(text: &str, d: &Diagnostic) -> usize {
    let mut map = SourceMap::new();
    let id = map.add("t", None, text.to_string());
    map.file(id).line_col(d.primary.span.start as usize).0
}

/// Replaces exactly one occurrence.
#[track_caller]
fn edit(text: &str, from: &str, to: &str) -> String {
    assert_eq!(text.matches(from).count(), 1, "{from:?} must occur once");
    text.replacen(from, to, 1)
}

#[test]
fn mlg_reference_file() {
    for text in reference("mlg.tir") {
        let (t, sink) = tyre(&text);
        assert!(sink.diagnostics().is_empty(), "{}", show(&text, &sink));
        let t = t.expect("mlg.tir reads");
        assert_eq!(t.name, "Tire - H42x15.0R21 and H42x16.0-19");
        assert_eq!(t.property_file_format, "AIR_BASIC");
        assert_eq!(t.function_name, "TYR1500");
        assert_eq!(t.air_curve.len(), 20);
        assert_eq!(t.air_curve[0], (0.0, 0.0));
        let (pen, fz) = *t.air_curve.last().expect("points");
        assert_close(pen, 0.2667);
        assert_close(fz, 102_100.0 * LBF);
        assert_close(fz, 454_163.426_918_097);
        assert_close(t.unloaded_radius_m, 0.5334);
        assert_close(t.width_m, 15.0 * INCH);
        assert_close(t.aspect_ratio, 0.7);
        assert_close(t.bottoming_radius_m.expect("bottoming radius"), 10.5 * INCH);
        assert_close(t.vertical_damping_n_s_per_m, 8.891 * LBF / INCH);
        assert!((t.vertical_damping_n_s_per_m - 1557.0).abs() < 0.1);
        assert_close(t.relaxation_length_m, 0.254);
        assert_close(t.rolling_resistance, 0.015);
        assert_close(t.cslip_n, 17_480.0 * LBF);
        // CALPHA is force per angle: lbf/deg in this file, N/rad in the Tyre.
        assert_close(t.calpha_n_per_rad, 17_480.0 * LBF / DEG);
        assert_close(t.umax, 0.8);
        assert_close(t.umin, 0.2);
        assert_close(t.rr_defl_factor, 0.333);
    }
}

#[test]
fn nlg_reference_file() {
    for text in reference("nlg.tir") {
        let (t, sink) = tyre(&text);
        assert!(sink.diagnostics().is_empty(), "{}", show(&text, &sink));
        let t = t.expect("nlg.tir reads");
        assert_eq!(t.name, "Tire - 27x8.5R12 and 27x7.75R15");
        assert_eq!(t.air_curve.len(), 21);
        let (pen, fz) = *t.air_curve.last().expect("points");
        assert_close(pen, 7.5 * INCH);
        assert_close(fz, 28_950.0 * LBF);
        assert_close(t.unloaded_radius_m, 13.5 * INCH);
        assert_close(t.width_m, 8.5 * INCH);
        assert_close(t.aspect_ratio, 0.8824);
        assert_close(t.bottoming_radius_m.expect("bottoming radius"), 6.0 * INCH);
        assert_close(t.vertical_damping_n_s_per_m, 4.688 * LBF / INCH);
        assert_close(t.cslip_n, 3885.0 * LBF);
        assert_close(t.calpha_n_per_rad, 3885.0 * LBF / DEG);
        assert_close(t.umax, 0.8);
    }
}

#[test]
fn flat_road_reference_file() {
    for text in reference("flat.rdf") {
        let (r, sink) = road(&text);
        assert!(sink.diagnostics().is_empty(), "{}", show(&text, &sink));
        let r = r.expect("flat.rdf reads");
        assert_eq!(r.method, "3D");
        assert_eq!(r.nodes.len(), 4);
        assert_eq!(r.nodes[0], [0.0, 10.0, 0.0]);
        assert_eq!(r.nodes[2], [-100.0, -10.0, 0.0]);
        assert_eq!(r.elements, vec![([0, 1, 2], 1.0), ([0, 2, 3], 1.0)]);
        assert_eq!(r.offset_m, [0.0; 3]);
    }
}

#[test]
fn proper_adams_forms_read_the_same() {
    let text = &reference("mlg.tir")[0];
    let fixed = edit(text, "\ncomment_string\n", "\n{comment_string}\n");
    let fixed = edit(&fixed, "\npen fz\n", "\n{pen fz}\n");
    let (a, b) = (tyre(text), tyre(&fixed));
    assert!(b.1.diagnostics().is_empty(), "{}", show(&fixed, &b.1));
    assert_eq!(a.0, b.0);

    let mut sink = Sink::new();
    let pf = parse(FileId(0), &fixed, &mut sink).expect("parses");
    let header = pf
        .section("air_curve")
        .and_then(|s| s.table.as_ref())
        .and_then(|t| t.header.as_ref())
        .expect("header");
    assert!(header.braced);
    assert_eq!(header.columns, ["pen", "fz"]);
    let pf = parse(FileId(0), text, &mut sink).expect("parses");
    let header = pf
        .section("AIR_CURVE")
        .and_then(|s| s.table.as_ref())
        .and_then(|t| t.header.as_ref())
        .expect("header");
    assert!(!header.braced);
    assert!(sink.diagnostics().is_empty());

    let text = &reference("flat.rdf")[0];
    let fixed = edit(text, "comment_string)", "{comment_string}");
    let fixed = edit(
        &fixed,
        "node x_value y_value z_value",
        "{ node x_value y_value z_value }",
    );
    let fixed = edit(
        &fixed,
        "node_1 node_2 node_3 mu",
        "{ node_1 node_2 node_3 mu }",
    );
    let (a, b) = (road(text), road(&fixed));
    assert!(b.1.diagnostics().is_empty(), "{}", show(&fixed, &b.1));
    assert_eq!(a.0, b.0);
}

#[test]
fn layout_variants_read_the_same() {
    let text = &reference("mlg.tir")[0];
    let expected = tyre(text).0.expect("reads");
    let variants = [
        text.replace('\n', "\r\n"),
        text.replace(" = ", "\t=\t"),
        format!("\u{feff}{text}"),
        edit(text, "UMAX = 0.8", "umax = 0.8   $ friction at zero slip"),
        edit(text, "LENGTH = 'inch'", "LENGTH = \"INCH\""),
        edit(text, "[AIR_CURVE]", "[air_curve]"),
    ];
    for v in variants {
        let (t, sink) = tyre(&v);
        assert!(sink.diagnostics().is_empty(), "{}", show(&v, &sink));
        assert_eq!(t.as_ref(), Some(&expected));
    }
}

#[test]
fn vertical_force_interpolates_and_extrapolates() {
    let t = tyre(&reference("mlg.tir")[0]).0.expect("reads");
    assert_eq!(t.vertical_force_n(0.0), 0.0);
    assert_eq!(t.vertical_force_n(-0.01), 0.0);
    assert_eq!(t.vertical_force_n(f64::NAN), 0.0);
    assert_close(t.vertical_force_n(0.60 * INCH), 3978.947368 * LBF);
    let mid = t.vertical_force_n(0.30 * INCH);
    assert_close(mid, 0.5 * 3978.947368 * LBF);
    let (p1, f1) = (6.50 * INCH, 71_621.052_63 * LBF);
    let (p2, f2) = (10.50 * INCH, 102_100.0 * LBF);
    assert_close(t.vertical_force_n(p2), f2);
    let slope = (f2 - f1) / (p2 - p1);
    assert_close(t.vertical_force_n(p2 + 0.01), f2 + slope * 0.01);
    assert!(t.vertical_force_n(f64::INFINITY).is_finite());
    let mut samples = (0..400).map(|i| t.vertical_force_n(f64::from(i) * 1e-3));
    let mut last = 0.0;
    assert!(samples.all(|f| {
        let ok = f >= last;
        last = f;
        ok
    }));
}

#[test]
fn unit_factors() {
    assert_eq!(
        si_factor(UnitKind::Force, "pound_force"),
        Some(4.4482216152605)
    );
    assert_eq!(si_factor(UnitKind::Force, "lbf"), Some(4.4482216152605));
    assert_eq!(si_factor(UnitKind::Length, "inch"), Some(0.0254));
    assert_eq!(si_factor(UnitKind::Length, "INCH"), Some(0.0254));
    assert_eq!(si_factor(UnitKind::Length, "foot"), Some(0.3048));
    assert_eq!(si_factor(UnitKind::Angle, "degree"), Some(PI / 180.0));
    assert_eq!(si_factor(UnitKind::Mass, "pound_mass"), Some(0.45359237));
    assert_eq!(si_factor(UnitKind::Time, "millisecond"), Some(1e-3));
    assert_eq!(si_factor(UnitKind::Length, "furlong"), None);
    assert_eq!(si_factor(UnitKind::Force, "inch"), None);
}

/// A small valid tyre in SI units, edited by the error tests.
const TYRE: &str = "\
[MDI_HEADER]
FILE_TYPE = 'tir'
[UNITS]
LENGTH = 'meter'
FORCE = 'newton'
ANGLE = 'radian'
MASS = 'kg'
TIME = 'second'
[MODEL]
PROPERTY_FILE_FORMAT = 'AIR_BASIC'
FUNCTION_NAME = 'TYR1500'
[DIMENSION]
UNLOADED_RADIUS = 0.5
WIDTH = 0.3
ASPECT_RATIO = 0.7
[PARAMETER]
VERTICAL_DAMPING = 1500
RELAXATION_LENGTH = 0.25
ROLLING_RESISTANCE = 0.015
CSLIP = 70000
CALPHA = 70000
UMAX = 0.8
UMIN = 0.2
RR_DEFL_FACTOR = 0.333
[AIR_CURVE]
{pen fz}
0 0
0.1 100000
0.2 250000
";

#[test]
fn small_si_tyre_reads() {
    let (t, sink) = tyre(TYRE);
    assert!(sink.diagnostics().is_empty(), "{}", show(TYRE, &sink));
    let t = t.expect("reads");
    assert_eq!(t.name, "");
    assert_eq!(t.bottoming_radius_m, None);
    assert_eq!(t.calpha_n_per_rad, 70_000.0);
    assert_eq!(
        t.air_curve,
        vec![(0.0, 0.0), (0.1, 100_000.0), (0.2, 250_000.0)]
    );
}

#[test]
fn other_units_convert() {
    let text = edit(TYRE, "'meter'", "'mm'");
    let text = edit(&text, "'newton'", "'kilonewton'");
    let text = edit(&text, "UNLOADED_RADIUS = 0.5", "UNLOADED_RADIUS = 500");
    let text = edit(&text, "WIDTH = 0.3", "WIDTH = 300");
    let text = edit(&text, "RELAXATION_LENGTH = 0.25", "RELAXATION_LENGTH = 250");
    let text = edit(&text, "0.1 100000\n0.2 250000", "100 100\n200 250");
    let t = tyre(&text).0.expect("reads");
    assert_close(t.unloaded_radius_m, 0.5);
    assert_close(t.vertical_damping_n_s_per_m, 1500.0 * 1e3 / 1e-3);
    assert_close(t.cslip_n, 7e7);
    assert_eq!(t.air_curve.len(), 3);
    assert_close(t.air_curve[2].0, 0.2);
    assert_close(t.air_curve[2].1, 250_000.0);
    let units = "[UNITS]\nLENGTH = 'meter'\nFORCE = 'newton'\nANGLE = 'radian'\nMASS = 'kg'\n";
    let no_units = edit(TYRE, &format!("{units}TIME = 'second'\n"), "");
    assert_eq!(tyre(&no_units).0, tyre(TYRE).0);
}

#[test]
fn missing_equals_is_a_syntax_error_on_its_line() {
    let text = edit(TYRE, "WIDTH = 0.3", "WIDTH 0.3");
    let (t, sink) = tyre(&text);
    assert!(t.is_none());
    let d = only(&text, &sink, "E0400");
    assert_eq!(span_text(&text, d), "WIDTH 0.3");
    assert_eq!(line_of(&text, d), 14);
    assert!(d.hint.as_deref().is_some_and(|h| h.contains("WIDTH = 0.3")));

    let text = edit(TYRE, "WIDTH = 0.3", "WIDTH");
    let (_, sink) = tyre(&text);
    let d = only(&text, &sink, "E0400");
    assert_eq!(span_text(&text, d), "WIDTH");
}

#[test]
fn unknown_unit_points_at_the_value() {
    let text = edit(&reference("mlg.tir")[0], "'inch'", "'furlong'");
    let (t, sink) = tyre(&text);
    assert!(t.is_none());
    let d = only(&text, &sink, "E0402");
    assert_eq!(span_text(&text, d), "'furlong'");
    assert!(d.hint.as_deref().is_some_and(|h| h.contains("inch")));

    let text = edit(TYRE, "'newton'", "'newtn'");
    let (_, sink) = tyre(&text);
    let d = only(&text, &sink, "E0402");
    assert_eq!(d.hint.as_deref(), Some("did you mean 'newton'?"));
}

#[test]
fn air_curve_must_increase() {
    let text = edit(TYRE, "0.2 250000", "0.05 250000");
    let (t, sink) = tyre(&text);
    assert!(t.is_none());
    let d = only(&text, &sink, "E0403");
    assert_eq!(span_text(&text, d), "0.05");
    assert_eq!(&text[d.secondary[0].span.range()], "0.1");

    let text = edit(TYRE, "0.2 250000", "0.1 250000");
    let d = only(&text, &tyre(&text).1, "E0403").clone();
    assert_eq!(line_of(&text, &d), 29);
}

#[test]
fn air_curve_cells_must_be_numbers() {
    let text = edit(TYRE, "0.1 100000", "0.1 1OOOOO");
    let (t, sink) = tyre(&text);
    assert!(t.is_none());
    let d = only(&text, &sink, "E0403");
    assert_eq!(span_text(&text, d), "1OOOOO");

    let text = edit(TYRE, "0.1 100000", "0.1 1e999");
    let d = only(&text, &tyre(&text).1, "E0403").clone();
    assert_eq!(span_text(&text, &d), "1e999");

    let text = edit(TYRE, "0.1 100000", "0.1 100000 7");
    let d = only(&text, &tyre(&text).1, "E0403").clone();
    assert_eq!(span_text(&text, &d), "0.1 100000 7");

    let text = edit(TYRE, "0.1 100000\n0.2 250000\n", "");
    let d = only(&text, &tyre(&text).1, "E0403").clone();
    assert_eq!(span_text(&text, &d), "[AIR_CURVE]");

    let text = edit(TYRE, "0.2 250000", "0.2 -250000");
    let d = only(&text, &tyre(&text).1, "E0403").clone();
    assert_eq!(span_text(&text, &d), "-250000");
}

#[test]
fn missing_sections_and_keys() {
    let text = &reference("mlg.tir")[0];
    let cut = &text[..text
        .find("$---------------------------------------------------------------AIR_CURVE")
        .expect("marker")];
    let (t, sink) = tyre(cut);
    assert!(t.is_none());
    let d = only(cut, &sink, "E0401");
    assert_eq!(d.primary.span.range(), 0..0);
    assert!(d.primary.message.contains("[AIR_CURVE]"));

    let text = edit(TYRE, "UNLOADED_RADIUS = 0.5", "UNLOADED_RADUIS = 0.5");
    let (_, sink) = tyre(&text);
    let d = only(&text, &sink, "E0401");
    assert_eq!(span_text(&text, d), "[DIMENSION]");
    assert_eq!(
        d.hint.as_deref(),
        Some("rename `UNLOADED_RADUIS` to `UNLOADED_RADIUS`")
    );
    assert_eq!(&text[d.secondary[0].span.range()], "UNLOADED_RADUIS");

    let text = edit(TYRE, "MASS = 'kg'\n", "");
    let d = only(&text, &tyre(&text).1, "E0401").clone();
    assert_eq!(span_text(&text, &d), "[UNITS]");
}

#[test]
fn unsupported_tyre_format() {
    let text = edit(&reference("mlg.tir")[0], "'AIR_BASIC'", "'PAC2002'");
    let (t, sink) = tyre(&text);
    assert!(t.is_none());
    let d = only(&text, &sink, "E0404");
    assert_eq!(span_text(&text, d), "'PAC2002'");
    assert!(d.hint.as_deref().is_some_and(|h| h.contains("AIR_BASIC")));

    let text = edit(TYRE, "'TYR1500'", "'TYR1200'");
    let d = only(&text, &tyre(&text).1, "E0404").clone();
    assert_eq!(span_text(&text, &d), "'TYR1200'");

    let rdf = &reference("flat.rdf")[0];
    let (t, sink) = tyre(rdf);
    assert!(t.is_none());
    assert_eq!(span_text(rdf, only(rdf, &sink, "E0404")), "'rdf'");
}

#[test]
fn invalid_values() {
    let cases = [
        ("UNLOADED_RADIUS = 0.5", "UNLOADED_RADIUS = -0.5", "-0.5"),
        ("WIDTH = 0.3", "WIDTH = 'wide'", "'wide'"),
        ("WIDTH = 0.3", "WIDTH = 0.3 0.4", "0.3 0.4"),
        ("WIDTH = 0.3", "WIDTH = 1e999", "1e999"),
        ("UMIN = 0.2", "UMIN = 0.9", "0.9"),
        (
            "ASPECT_RATIO = 0.7",
            "ASPECT_RATIO = 0.7\nBOTTOMING_RADIUS = 0.6",
            "0.6",
        ),
        ("CSLIP = 70000", "CSLIP = -1", "-1"),
    ];
    for (from, to, at) in cases {
        let text = edit(TYRE, from, to);
        let (t, sink) = tyre(&text);
        assert!(t.is_none(), "{to}");
        assert_eq!(span_text(&text, only(&text, &sink, "E0404")), at, "{to}");
    }
    let text = edit(TYRE, "UMIN = 0.2", "UMIN = 0.9");
    let sink = tyre(&text).1;
    let d = only(&text, &sink, "E0404");
    assert_eq!(&text[d.secondary[0].span.range()], "0.8");
}

#[test]
fn syntax_errors() {
    let cases = [
        ("[MODEL]", "[MODEL", "[MODEL"),
        ("[MODEL]", "[MODEL] x", "x"),
        ("LENGTH = 'meter'", "LENGTH = 'meter", "'meter"),
        ("LENGTH = 'meter'", "LENGTH = 'meter' m", "m"),
        ("LENGTH = 'meter'", "LENGTH =", "="),
        ("WIDTH = 0.3", "WIDTH = 0.3\nWIDTH = 0.4", "WIDTH"),
        ("{pen fz}", "{pen fz", "{pen fz"),
        (
            "[MDI_HEADER]\n",
            "[MDI_HEADER]\n'loose text'\n",
            "'loose text'",
        ),
    ];
    for (from, to, at) in cases {
        let text = edit(TYRE, from, to);
        let (t, sink) = tyre(&text);
        assert!(t.is_none(), "{to}");
        assert!(
            sink.diagnostics().iter().all(|d| d.code == "E0400"),
            "{to}: {}",
            show(&text, &sink)
        );
        let d = &sink.diagnostics()[0];
        assert_eq!(span_text(&text, d), at, "{to}");
    }
}

#[test]
fn road_counts_and_indices() {
    let text = &reference("flat.rdf")[0];
    let bad = edit(text, "NUMBER_OF_NODES = 4", "NUMBER_OF_NODES = 5");
    let (r, sink) = road(&bad);
    assert!(r.is_none());
    let d = only(&bad, &sink, "E0403");
    assert_eq!(span_text(&bad, d), "5");
    assert_eq!(&bad[d.secondary[0].span.range()], "4 -100.0 10.0 0.0");

    let bad = edit(&bad, "1 3 4 1.0", "1 3 9 1.0");
    let (r, sink) = road(&bad);
    assert!(r.is_none());
    let spans: Vec<&str> = sink
        .diagnostics()
        .iter()
        .map(|d| span_text(&bad, d))
        .collect();
    assert_eq!(spans, ["5", "9"], "{}", show(&bad, &sink));

    let bad = edit(text, "NUMBER_OF_ELEMENTS = 2", "NUMBER_OF_ELEMENTS = 1");
    assert_eq!(span_text(&bad, only(&bad, &road(&bad).1, "E0403")), "1");

    let bad = edit(text, "1 3 4 1.0", "1 3 7 1.0");
    assert_eq!(span_text(&bad, only(&bad, &road(&bad).1, "E0403")), "7");

    let bad = edit(text, "1 3 4 1.0", "1 3 3 1.0");
    assert_eq!(
        span_text(&bad, only(&bad, &road(&bad).1, "E0403")),
        "1 3 3 1.0"
    );

    let bad = edit(text, "3 -100.0 -10.0 0.0", "5 -100.0 -10.0 0.0");
    assert_eq!(span_text(&bad, only(&bad, &road(&bad).1, "E0403")), "5");

    let bad = edit(text, "NUMBER_OF_NODES = 4", "NUMBER_OF_NODES = 4.5");
    assert_eq!(span_text(&bad, only(&bad, &road(&bad).1, "E0404")), "4.5");

    let bad = edit(text, "METHOD = '3D'", "METHOD = '2D'");
    assert_eq!(span_text(&bad, only(&bad, &road(&bad).1, "E0404")), "'2D'");

    let moved = edit(text, "OFFSET = 0.0 0.0 0.0", "OFFSET = 1.0 2.0 3.0");
    assert_eq!(road(&moved).0.expect("reads").offset_m, [1.0, 2.0, 3.0]);
    let bad = edit(text, "OFFSET = 0.0 0.0 0.0", "OFFSET = 1.0 2.0");
    assert_eq!(
        span_text(&bad, only(&bad, &road(&bad).1, "E0404")),
        "1.0 2.0"
    );
}

#[test]
fn empty_and_garbage_files() {
    for text in ["", "   \n\n", "$ only a comment\n"] {
        let (t, sink) = tyre(text);
        assert!(t.is_none());
        assert_eq!(only(text, &sink, "E0401").primary.span.range(), 0..0);
        let (r, sink) = road(text);
        assert!(r.is_none());
        assert!(sink.has_errors());
        assert!(parse(FileId(0), text, &mut Sink::new()).is_none());
    }
    let text = "garbage here\n[UNITS]\nLENGTH = 'inch'\n";
    let (t, sink) = tyre(text);
    assert!(t.is_none());
    assert_eq!(sink.diagnostics()[0].code, "E0400");
    assert_eq!(span_text(text, &sink.diagnostics()[0]), "garbage here");
    assert!(show(text, &sink).contains("error[E0400]"));
}

/// A fixed-seed linear congruential generator (Knuth's MMIX constants).
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        self.0 >> 33
    }

    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

/// Reads `text` every way there is and checks the invariants: no panic,
/// either a result or an error, spans inside the text on character
/// boundaries, and only finite numbers.
fn check_never_panics(text: &str) {
    let mut sink = Sink::new();
    let pf = parse(FileId(7), text, &mut sink);
    assert!(pf.is_some() || sink.has_errors());
    let (t, tsink) = tyre(text);
    assert!(t.is_some() || tsink.has_errors(), "{text}");
    let (r, rsink) = road(text);
    assert!(r.is_some() || rsink.has_errors(), "{text}");
    for d in sink
        .diagnostics()
        .iter()
        .chain(tsink.diagnostics())
        .chain(rsink.diagnostics())
    {
        for span in std::iter::once(d.primary.span).chain(d.secondary.iter().map(|l| l.span)) {
            assert!(
                text.get(span.range()).is_some(),
                "bad span {span:?} in {text:?}"
            );
        }
        assert!(d.title.chars().next().is_some_and(|c| !c.is_uppercase()));
    }
    if let Some(t) = t {
        let scalars = [
            t.unloaded_radius_m,
            t.width_m,
            t.vertical_damping_n_s_per_m,
            t.cslip_n,
            t.calpha_n_per_rad,
            t.umax,
            t.umin,
        ];
        assert!(scalars.iter().all(|x| x.is_finite()));
        assert!(t
            .air_curve
            .iter()
            .all(|(p, f)| p.is_finite() && f.is_finite()));
        for pen in [0.0, 0.01, 0.1, 1.0, 1e300, f64::INFINITY] {
            assert!(t.vertical_force_n(pen).is_finite());
        }
    }
    if let Some(r) = r {
        assert!(r.nodes.iter().flatten().all(|x| x.is_finite()));
        assert!(r
            .elements
            .iter()
            .all(|(ids, mu)| mu.is_finite() && ids.iter().all(|i| *i < r.nodes.len())));
    }
}

#[test]
fn mutated_files_never_panic() {
    const PALETTE: &[&str] = &[
        "=", "[", "]", "(", ")", "{", "}", "'", "\"", "$", "!", "-", "e", "9", ".", " ", "\n",
        "\r", "\t", "é", "€", "\u{feff}", "🛬", "1e999",
    ];
    let mut rng = Lcg(0x1234_5678);
    let mut originals = reference("mlg.tir");
    originals.extend(reference("flat.rdf"));
    originals.push(TYRE.to_string());
    for round in 0..600 {
        let original = &originals[round % originals.len()];
        let mut lines: Vec<String> = original.lines().map(str::to_string).collect();
        for _ in 0..=rng.below(4) {
            let i = rng.below(lines.len());
            match rng.below(5) {
                0 if !lines.is_empty() => {
                    lines.remove(i);
                }
                1 if !lines.is_empty() => {
                    let l = lines[i].clone();
                    lines.insert(i, l);
                }
                2 if !lines.is_empty() => {
                    let chars: Vec<char> = lines[i].chars().collect();
                    if !chars.is_empty() {
                        let k = rng.below(chars.len());
                        lines[i] = chars
                            .iter()
                            .enumerate()
                            .filter(|(j, _)| *j != k)
                            .map(|(_, c)| c)
                            .collect();
                    }
                }
                3 if !lines.is_empty() => {
                    let chars: Vec<char> = lines[i].chars().collect();
                    let k = rng.below(chars.len() + 1);
                    let ins = PALETTE[rng.below(PALETTE.len())];
                    let (a, b) = chars.split_at(k);
                    lines[i] = a.iter().collect::<String>() + ins + &b.iter().collect::<String>();
                }
                _ if !lines.is_empty() => {
                    let j = rng.below(lines.len());
                    lines.swap(i, j);
                }
                _ => {}
            }
        }
        check_never_panics(&lines.join("\n"));
    }
}

#[test]
fn random_bytes_never_panic() {
    let mut rng = Lcg(42);
    for len in 0..300 {
        let bytes: Vec<u8> = (0..len).map(|_| rng.next() as u8).collect();
        check_never_panics(&String::from_utf8_lossy(&bytes));
        let chars: String = (0..len)
            .filter_map(|_| char::from_u32((rng.next() % 0x11_0000) as u32))
            .collect();
        check_never_panics(&chars);
        let structured: String = (0..len)
            .map(|_| {
                [
                    "[A]", "(B)", "K = ", "'", "1 2\n", "{x y}\n", "\n", "$", "é",
                ][rng.below(9)]
            })
            .collect();
        check_never_panics(&structured);
    }
}
