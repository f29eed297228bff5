//! Property tests of the formatter on generated *valid* programs.
//!
//! The generators below build `.lgn` text from a small program model —
//! constants, networks (parameters of kind stiffness, damping and inertance,
//! defaults with units, bodies of `spring`/`damper`/`inerter`, calls to earlier
//! networks, `||` and `--`), targets (positive-real rational expressions in
//! `s`, `rate` parameters) and landing cases — with random comments, doc
//! comments, blank lines and spacing. Every generated program must check
//! without diagnostics.
//!
//! Properties, for each generated program `x` (256 cases each; set
//! `PROPTEST_CASES` for more):
//! 1. `parse(format(x))` is `parse(x)` up to spans (number texts and doc lines
//!    included);
//! 2. `format(format(x)) == format(x)`;
//! 3. `x` and `format(x)` both check without diagnostics to the same model;
//! 4. every comment of `x` appears in `format(x)`, a `//` comment still at the
//!    end of its line.
//!
//! Fixed regression tests follow: the stdlib is already formatted. Known bugs
//! have an ignored property sub-case and an ignored fixed test each
//! (`cargo test --test roundtrip -- --ignored` shows them failing).

use std::path::{Path, PathBuf};

use lgnc::diag::{render_human, RenderStyle, Sink};
use lgnc::source::SourceMap;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

// ------------------------------------------------------------------ helpers

/// Replaces every `Span { .. }` of a `Debug` rendering by `Span`.
fn strip_spans(debug: &str) -> String {
    const OPEN: &str = "Span {";
    let mut out = String::with_capacity(debug.len());
    let mut rest = debug;
    while let Some(i) = rest.find(OPEN) {
        out.push_str(&rest[..i]);
        out.push_str("Span");
        let after = &rest[i + OPEN.len()..];
        // A span's fields hold no braces, so the next `}` closes it.
        match after.find('}') {
            Some(j) => rest = &after[j + 1..],
            None => {
                rest = after;
                break;
            }
        }
    }
    out.push_str(rest);
    out
}

/// Parses `text`; on syntax errors returns the rendered diagnostics.
fn parse(text: &str) -> Result<lgnc::ast::File, String> {
    let mut map = SourceMap::new();
    let file = map.add("<test>", None, text.to_string());
    let mut sink = Sink::new();
    let ast = lgnc::syntax::parse(file, text, &mut sink);
    if sink.has_errors() {
        return Err(render_human(&sink.into_sorted(), &map, RenderStyle::Plain));
    }
    Ok(ast)
}

/// A span-free rendering of a parsed file.
fn ast_text(file: &lgnc::ast::File) -> String {
    strip_spans(&format!("{file:#?}"))
}

/// Checks `text`; returns a span-free rendering of its items, or the diagnostics.
fn model_text(text: &str) -> Result<String, String> {
    let c = lgnc::compile_text("<test>", text.to_string(), None);
    if !c.diagnostics.is_empty() {
        return Err(render_human(&c.diagnostics, &c.sources, RenderStyle::Plain));
    }
    let items: Vec<_> = c
        .model
        .items
        .iter()
        .map(|i| (&i.name, &i.doc, &i.def))
        .collect();
    Ok(strip_spans(&format!("{items:#?}")))
}

fn format(text: &str) -> Result<String, String> {
    lgnc::fmt::format_source("<test>", text)
}

// ------------------------------------------------------------ program model

/// Which constructs the generator may use. The default set is the one the
/// formatter is expected to handle; the others reproduce known bugs.
#[derive(Debug, Clone, Copy)]
struct Features {
    /// `/* */` and `//` comments between the tokens of an item.
    comments_in_items: bool,
    /// `//` comments between the tokens of an item (else they become `/* */`).
    line_comments_in_items: bool,
    /// A `//` comment between an item's doc comments and its keyword.
    comment_after_doc: bool,
    /// `2 m ^ 2` (a power of a quantity written with a unit, without parentheses).
    power_of_quantity: bool,
    /// Type expressions written with spaces (`N / m`).
    /// Several fields of a block on one line (`a = 1 kg; b = 2 m/s;`).
    fields_on_one_line: bool,
    /// Unit types of parameters written with spaces (`N / m`) or followed by a comment.
    loose_unit_types: bool,
}

const SAFE: Features = Features {
    comments_in_items: true,
    line_comments_in_items: false,
    fields_on_one_line: false,
    comment_after_doc: true,
    power_of_quantity: false,
    loose_unit_types: false,
};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Stiffness,
    Damping,
    Inertance,
    Mass,
    Rate,
    Velocity,
    Angle,
    Length,
    Area,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::Stiffness => "stiffness",
            Kind::Damping => "damping",
            Kind::Inertance => "inertance",
            Kind::Mass => "mass",
            Kind::Rate => "rate",
            Kind::Velocity => "velocity",
            Kind::Angle => "angle",
            Kind::Length => "length",
            Kind::Area => "area",
        }
    }

    /// Units of this kind, compact (as the formatter writes them).
    fn units(self) -> &'static [&'static str] {
        match self {
            Kind::Stiffness => &["N/m", "kN/m", "MN/m", "N*m^-1", "kg/s^2", "lbf/in"],
            Kind::Damping => &["N*s/m", "kN*s/m", "kg/s", "N*s*m^-1", "lbf*s/in"],
            Kind::Inertance => &["kg", "t", "g", "lbm"],
            Kind::Mass => &["kg", "t", "lbm"],
            Kind::Rate => &["Hz", "rad/s", "kHz", "rpm"],
            Kind::Velocity => &["m/s", "kt", "ft/s", "km/h"],
            Kind::Angle => &["deg", "rad"],
            Kind::Length => &["m", "mm", "in", "ft"],
            Kind::Area => &["m^2", "mm^2", "in^2"],
        }
    }

    /// Unit-expression types of this kind, as (compact, spaced) texts.
    fn unit_types(self) -> &'static [(&'static str, &'static str)] {
        match self {
            Kind::Stiffness => &[("N/m", "N / m"), ("kg/s^2", "kg / s^2")],
            Kind::Damping => &[("N*s/m", "N * s / m"), ("kg/s", "kg /s")],
            Kind::Inertance | Kind::Mass => &[("kg", "kg")],
            Kind::Rate => &[("Hz", "Hz")],
            Kind::Velocity => &[("m/s", "m / s")],
            Kind::Angle => &[("rad", "rad")],
            Kind::Length => &[("m", "m")],
            Kind::Area => &[("m^2", "m^2"), ("m*m", "m * m")],
        }
    }
}

/// A positive number with an optional unit of the kind it is used as.
#[derive(Debug, Clone)]
struct Qty {
    num: String,
    /// Index into the kind's units; `None` for a bare number (SI).
    unit: Option<usize>,
    /// Spaces between the number and the unit.
    spaces: usize,
}

/// A value of some kind, resolved against what is in scope when rendered.
#[derive(Debug, Clone)]
enum Val {
    /// The n-th parameter of the kind (a literal when there is none).
    Param(usize),
    /// The n-th earlier constant of the kind (a literal when there is none).
    Const(usize),
    Lit(Qty),
    /// `2 * v`
    Scaled(String, Box<Val>),
    /// `v / 2`
    Halved(Box<Val>, String),
    /// `a + b`
    Sum(Box<Val>, Box<Val>),
    Paren(Box<Val>),
    /// `(q)^2` of a length, for areas (another value for other kinds).
    Square(Qty),
}

#[derive(Debug, Clone, Copy)]
enum Elem {
    Spring,
    Damper,
    Inerter,
}

impl Elem {
    fn parts(self) -> (&'static str, &'static str, Kind) {
        match self {
            Elem::Spring => ("spring", "k", Kind::Stiffness),
            Elem::Damper => ("damper", "c", Kind::Damping),
            Elem::Inerter => ("inerter", "b", Kind::Inertance),
        }
    }
}

#[derive(Debug, Clone)]
enum Net {
    /// An element; `true` writes its argument by name (`spring(k = ...)`).
    Elem(Elem, Val, bool),
    /// A call of the n-th earlier network: argument values, argument style, and
    /// which parameters with defaults are given.
    Call(usize, Vec<Val>, u8, u8),
    Par(Vec<Net>),
    Ser(Vec<Net>),
    Paren(Box<Net>),
}

#[derive(Debug, Clone)]
struct ParamGroup {
    docs: Vec<String>,
    count: usize,
    kind: Kind,
    /// 0: the kind's name; 1: a unit, compact; 2: a unit, spaced.
    type_style: u8,
    default: Option<Qty>,
}

/// A root `-r` of a target's numerator or denominator: `s` for r = 0,
/// otherwise `(s + r)` with r written as a number, a quantity or a parameter.
#[derive(Debug, Clone)]
struct Root {
    /// r in 1/s (0 for `s`).
    value: u32,
    /// How the number is written (`12`, `12.`, `12.0`, `12e0`, `1.2E+1`, `120e-1`).
    style: u8,
    /// Written as a `rate` parameter (targets with units only).
    as_param: bool,
    /// The parameter has its value as default (otherwise the target is not
    /// evaluated, so not checked for positive-realness).
    with_default: bool,
}

/// A positive-real rational function of `s`, by construction.
#[derive(Debug, Clone)]
enum Shape {
    /// `k * ∏(s + z) / ∏(s + p)` with real roots that interlace (as in RC and
    /// RL driving-point functions); `zero_first` when the smallest root is a zero.
    Interlaced { roots: Vec<Root>, zero_first: bool },
    /// `k * (s^2 + a*s + b) / (s^2 + c*s + b)`: positive-real for a, c > 0.
    Biquad { a: u32, b: u32, c: u32 },
}

#[derive(Debug, Clone)]
struct Target {
    impedance: bool,
    gain: String,
    /// A `damping` parameter as the gain (with units, admittance only);
    /// `Some(true)` gives it a default.
    damping_gain: Option<bool>,
    /// Coefficients without units (`(s + 3)`); else rates (`(s + 3 Hz)`, `(s + a1)`).
    pure: bool,
    shape: Shape,
    param_docs: Vec<String>,
}

#[derive(Debug, Clone)]
struct FieldG {
    key: &'static str,
    value: FieldVal,
    docs: Vec<String>,
    before: Vec<CommentG>,
    trailing: Option<CommentG>,
    blank: bool,
    /// Written on the line of the field before it.
    same_line: bool,
}

#[derive(Debug, Clone)]
enum FieldVal {
    Q(Kind, Val),
    Str(String),
}

#[derive(Debug, Clone)]
enum ItemG {
    Const {
        kind: Kind,
        ty: Option<u8>,
        value: Val,
    },
    Network {
        params: Vec<ParamGroup>,
        body: Net,
    },
    Target(Target),
    Landing {
        fields: Vec<FieldG>,
        close_comment: Option<CommentG>,
    },
}

#[derive(Debug, Clone)]
enum CommentG {
    Line(String),
    Block(String),
    /// A block comment over several lines.
    Multi(Vec<String>),
}

#[derive(Debug, Clone)]
struct Decorated {
    blank_lines: usize,
    before: Vec<CommentG>,
    docs: Vec<String>,
    after_doc: Option<String>,
    item: ItemG,
    trailing: Option<CommentG>,
}

/// What goes between two tokens.
#[derive(Debug, Clone)]
enum Gap {
    Space,
    None,
    Spaces,
    Tab,
    Newline,
    Block(String),
    Line(String),
}

#[derive(Debug, Clone)]
struct Program {
    header: Vec<CommentG>,
    uses: u8,
    items: Vec<Decorated>,
    gaps: Vec<Gap>,
    end_comment: Option<CommentG>,
}

// --------------------------------------------------------------- strategies

fn digits(lo: u32, hi: u32) -> impl Strategy<Value = String> {
    (lo..hi).prop_map(|n| n.to_string())
}

/// A positive number as written: integer, decimal, `.5`, `5.`, e-notation.
fn num_text() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => digits(1, 100_000),
        2 => (1u32..1000, 0u32..1000).prop_map(|(a, b)| format!("{a}.{b}")),
        1 => (1u32..10_000).prop_map(|b| format!(".{b}")),
        1 => (1u32..1000).prop_map(|a| format!("{a}.")),
        3 => (
            1u32..100,
            prop::option::of(0u32..100),
            prop_oneof![Just("e"), Just("E")],
            prop_oneof![Just(""), Just("+"), Just("-")],
            0u32..10
        )
            .prop_map(|(m, f, e, sign, x)| match f {
                Some(f) => format!("{m}.{f}{e}{sign}{x}"),
                None => format!("{m}{e}{sign}{x}"),
            }),
    ]
}

fn qty() -> impl Strategy<Value = Qty> {
    (
        num_text(),
        prop::option::weighted(0.85, 0usize..8),
        prop_oneof![3 => Just(1usize), 1 => Just(0), 1 => Just(2)],
    )
        .prop_map(|(num, unit, spaces)| Qty { num, unit, spaces })
}

/// Comment text: printable, a few non-ASCII characters, no `*/` or `/*`.
fn comment_text() -> impl Strategy<Value = String> {
    let chars = prop_oneof![
        10 => prop::char::range('a', 'z'),
        2 => Just(' '),
        1 => prop::char::range('0', '9'),
        1 => prop::sample::select(vec!['"', '\'', '!', '(', ')', '{', '}', ';', '=', '|', '-', '^', 'µ', 'é', '∥', '·', '—', '\t']),
    ];
    prop::collection::vec(chars, 0..24).prop_map(|v| {
        let s: String = v.into_iter().collect();
        s.trim_end().to_string()
    })
}

fn comment() -> impl Strategy<Value = CommentG> {
    prop_oneof![
        4 => comment_text().prop_map(CommentG::Line),
        2 => comment_text().prop_map(CommentG::Block),
        1 => prop::collection::vec(comment_text(), 2..4).prop_map(CommentG::Multi),
    ]
}

/// Doc text: never starting with `/` (that would make `////`, a plain comment).
fn doc_text() -> impl Strategy<Value = String> {
    (prop_oneof![Just(""), Just(" "), Just("  ")], comment_text())
        .prop_map(|(lead, t)| format!("{lead}{}", t.trim_start_matches('/')))
}

fn docs(max: usize) -> impl Strategy<Value = Vec<String>> {
    prop::collection::vec(doc_text(), 0..=max)
}

fn gap() -> impl Strategy<Value = Gap> {
    prop_oneof![
        12 => Just(Gap::Space),
        5 => Just(Gap::None),
        1 => Just(Gap::Spaces),
        1 => Just(Gap::Tab),
        2 => Just(Gap::Newline),
        1 => comment_text().prop_map(Gap::Block),
        1 => comment_text().prop_map(Gap::Line),
    ]
}

fn val() -> impl Strategy<Value = Val> {
    let leaf = prop_oneof![
        3 => (0usize..4).prop_map(Val::Param),
        1 => (0usize..4).prop_map(Val::Const),
        3 => qty().prop_map(Val::Lit),
        1 => qty().prop_map(Val::Square),
    ];
    leaf.prop_recursive(2, 6, 2, |inner| {
        prop_oneof![
            (digits(1, 10), inner.clone()).prop_map(|(n, v)| Val::Scaled(n, Box::new(v))),
            (inner.clone(), digits(1, 10)).prop_map(|(v, n)| Val::Halved(Box::new(v), n)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| Val::Sum(Box::new(a), Box::new(b))),
            inner.prop_map(|v| Val::Paren(Box::new(v))),
        ]
    })
}

fn net() -> impl Strategy<Value = Net> {
    let elem = prop_oneof![Just(Elem::Spring), Just(Elem::Damper), Just(Elem::Inerter)];
    let leaf = prop_oneof![
        4 => (elem, val(), prop::bool::weighted(0.2)).prop_map(|(e, v, named)| Net::Elem(e, v, named)),
        1 => (0usize..8, prop::collection::vec(val(), 1..4), 0u8..4, any::<u8>()).prop_map(|(i, v, s, m)| Net::Call(i, v, s, m)),
    ];
    leaf.prop_recursive(3, 16, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 2..4).prop_map(Net::Par),
            prop::collection::vec(inner.clone(), 2..4).prop_map(Net::Ser),
            inner.prop_map(|n| Net::Paren(Box::new(n))),
        ]
    })
}

fn param_group(kinds: &'static [Kind]) -> impl Strategy<Value = ParamGroup> {
    (
        prop::bool::weighted(0.2).prop_flat_map(|d| {
            if d {
                docs(2).boxed()
            } else {
                Just(Vec::new()).boxed()
            }
        }),
        prop_oneof![4 => Just(1usize), 1 => Just(2)],
        prop::sample::select(kinds),
        prop_oneof![6 => Just(0u8), 1 => Just(1), 1 => Just(2)],
        prop::option::weighted(0.4, qty()),
    )
        .prop_map(|(docs, count, kind, type_style, default)| ParamGroup {
            docs,
            count,
            kind,
            type_style,
            default,
        })
}

const NET_KINDS: &[Kind] = &[Kind::Stiffness, Kind::Damping, Kind::Inertance];
const CONST_KINDS: &[Kind] = &[
    Kind::Stiffness,
    Kind::Damping,
    Kind::Inertance,
    Kind::Mass,
    Kind::Rate,
    Kind::Velocity,
    Kind::Angle,
    Kind::Length,
    Kind::Area,
];

fn root() -> impl Strategy<Value = Root> {
    (
        1u32..60,
        0u8..6,
        prop::bool::weighted(0.4),
        prop::bool::weighted(0.6),
    )
        .prop_map(|(value, style, as_param, with_default)| Root {
            value,
            style,
            as_param,
            with_default,
        })
}

fn shape() -> impl Strategy<Value = Shape> {
    prop_oneof![
        4 => (prop::collection::vec(root(), 1..5), any::<bool>(), prop::bool::weighted(0.3)).prop_map(
            |(mut roots, zero_first, origin)| {
                // Distinct values, increasing; the smallest may be the origin.
                roots.sort_by_key(|r| r.value);
                roots.dedup_by_key(|r| r.value);
                if origin {
                    roots[0].value = 0;
                }
                Shape::Interlaced { roots, zero_first }
            }
        ),
        1 => (1u32..30, 1u32..30, 1u32..30).prop_map(|(a, b, c)| Shape::Biquad { a, b, c }),
    ]
}

fn target() -> impl Strategy<Value = Target> {
    (
        any::<bool>(),
        num_text(),
        prop::option::weighted(0.3, any::<bool>()),
        any::<bool>(),
        shape(),
        docs(2),
    )
        .prop_map(
            |(impedance, gain, damping_gain, pure, shape, param_docs)| Target {
                impedance,
                gain,
                damping_gain,
                pure,
                shape,
                param_docs,
            },
        )
}

fn field(key: &'static str, kind: Kind) -> impl Strategy<Value = FieldG> {
    (
        val(),
        prop::bool::weighted(0.15).prop_flat_map(|d| {
            if d {
                docs(2).boxed()
            } else {
                Just(Vec::new()).boxed()
            }
        }),
        prop::collection::vec(comment(), 0..2).prop_map(|mut v| {
            v.truncate(if v.len() > 1 { 1 } else { v.len() });
            v
        }),
        prop::option::weighted(0.2, comment()),
        prop::bool::weighted(0.2),
        prop::bool::weighted(0.2),
    )
        .prop_map(
            move |(v, docs, before, trailing, blank, same_line)| FieldG {
                key,
                value: FieldVal::Q(kind, v),
                docs,
                before,
                trailing,
                blank,
                same_line,
            },
        )
}

fn landing() -> impl Strategy<Value = ItemG> {
    let required = (
        field("mass", Kind::Mass),
        field("forward", Kind::Velocity),
        field("sink", Kind::Velocity),
        field("pitch", Kind::Angle),
    );
    let optional = (
        prop::option::weighted(0.3, field("lateral", Kind::Velocity)),
        prop::option::weighted(0.3, field("roll", Kind::Angle)),
        prop::option::weighted(0.3, field("yaw", Kind::Angle)),
        prop::option::weighted(0.3, prop::sample::select(vec!["OEM", "MLM", "MTOM"])),
    );
    (required, optional, prop::option::weighted(0.2, comment()))
        .prop_flat_map(|((a, b, c, d), (e, f, g, h), close_comment)| {
            let mut fields = vec![a, b, c, d];
            fields.extend([e, f, g].into_iter().flatten());
            if let Some(cfg) = h {
                fields.push(FieldG {
                    key: "config",
                    value: FieldVal::Str(cfg.to_string()),
                    docs: Vec::new(),
                    before: Vec::new(),
                    trailing: None,
                    blank: false,
                    same_line: false,
                });
            }
            (Just(fields).prop_shuffle(), Just(close_comment))
        })
        .prop_map(|(fields, close_comment)| ItemG::Landing {
            fields,
            close_comment,
        })
}

fn item() -> impl Strategy<Value = ItemG> {
    prop_oneof![
        2 => (prop::sample::select(CONST_KINDS), prop::option::weighted(0.5, 0u8..3), val())
            .prop_map(|(kind, ty, value)| ItemG::Const { kind, ty, value }),
        4 => (prop::collection::vec(param_group(NET_KINDS), 0..4), net())
            .prop_map(|(params, body)| ItemG::Network { params, body }),
        2 => target().prop_map(ItemG::Target),
        1 => landing(),
    ]
}

fn decorated(f: Features) -> impl Strategy<Value = Decorated> {
    (
        prop_oneof![2 => Just(0usize), 2 => Just(1), 1 => Just(2)],
        prop::collection::vec(comment(), 0..2),
        prop::bool::weighted(0.4).prop_flat_map(|d| {
            if d {
                docs(3).boxed()
            } else {
                Just(Vec::new()).boxed()
            }
        }),
        prop::option::weighted(0.5, comment_text()),
        item(),
        prop::option::weighted(0.25, comment()),
    )
        .prop_map(
            move |(blank_lines, before, docs, after_doc, item, trailing)| Decorated {
                blank_lines,
                before,
                after_doc: if docs.is_empty() || !f.comment_after_doc {
                    None
                } else {
                    after_doc
                },
                docs,
                item,
                trailing,
            },
        )
}

fn program(f: Features) -> impl Strategy<Value = Program> {
    (
        prop::collection::vec(comment(), 0..2),
        0u8..5,
        prop::collection::vec(decorated(f), 1..7),
        prop::collection::vec(gap(), 0..48),
        prop::option::weighted(0.2, comment()),
    )
        .prop_map(move |(header, uses, items, gaps, end_comment)| {
            let gaps = gaps
                .into_iter()
                .map(|g| match g {
                    Gap::Block(_) | Gap::Line(_) if !f.comments_in_items => Gap::Space,
                    Gap::Line(c) if !f.line_comments_in_items => Gap::Block(c),
                    g => g,
                })
                .collect();
            Program {
                header,
                uses,
                items,
                gaps,
                end_comment,
            }
        })
}

// ---------------------------------------------------------------- rendering

/// A network's signature: parameter names, kinds, whether each has a default.
struct Sig {
    name: String,
    params: Vec<(String, Kind, bool)>,
}

/// The generated text, with the comments written into it.
struct Rendered {
    text: String,
    comments: Vec<String>,
}

/// Shows the program as text, so that a shrunk failure reads as a file.
impl std::fmt::Debug for Rendered {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(f, "\n----- program -----")?;
        f.write_str(&self.text)?;
        writeln!(f, "----- comments: {:?}", self.comments)
    }
}

struct Writer<'p> {
    out: String,
    comments: Vec<String>,
    gaps: &'p [Gap],
    next_gap: usize,
    features: Features,
    /// The last token written was a quantity with a unit.
    after_unit: bool,
    /// The next gap gets no comment.
    plain_next: bool,
    nets: Vec<Sig>,
    consts: Vec<(String, Kind)>,
    /// Parameters in scope: name and kind.
    params: Vec<(String, Kind)>,
}

impl Writer<'_> {
    fn tok(&mut self, t: &str) {
        self.out.push_str(t);
        self.after_unit = false;
    }

    /// Whitespace or a comment between tokens; `required` when the tokens
    /// would otherwise run together.
    fn gap(&mut self, required: bool) {
        let g = if self.gaps.is_empty() {
            Gap::Space
        } else {
            let g = self.gaps[self.next_gap % self.gaps.len()].clone();
            self.next_gap += 1;
            g
        };
        let g = match g {
            Gap::Block(_) | Gap::Line(_) if self.plain_next => Gap::Space,
            g => g,
        };
        self.plain_next = false;
        match g {
            Gap::Space => self.out.push(' '),
            Gap::None => {
                if required {
                    self.out.push(' ');
                }
            }
            Gap::Spaces => self.out.push_str("   "),
            Gap::Tab => self.out.push('\t'),
            Gap::Newline => self.out.push_str("\n        "),
            Gap::Block(c) => {
                let c = format!("/*{c}*/");
                self.out.push(' ');
                self.out.push_str(&c);
                self.out.push(' ');
                self.comments.push(c);
            }
            Gap::Line(c) => {
                let c = format!(
                    "//{}",
                    if c.starts_with('/') {
                        format!(" {c}")
                    } else {
                        c
                    }
                );
                self.out.push(' ');
                self.out.push_str(&c);
                self.out.push_str("\n    ");
                self.comments.push(c.trim_end().to_string());
            }
        }
        self.after_unit = false;
    }

    fn opt(&mut self) {
        self.gap(false);
    }

    fn req(&mut self) {
        self.gap(true);
    }

    /// The gap before `*` or `/`: after a unit, a space keeps the operator
    /// out of the unit (`2 N/m *k`, not `2 N/m*k`).
    fn gap_before_mul(&mut self) {
        let after_unit = self.after_unit;
        self.gap(after_unit);
    }

    /// A comment on its own line(s), followed by a newline.
    fn comment_line(&mut self, c: &CommentG, indent: &str) {
        self.out.push_str(indent);
        self.comment_inline(c);
        self.out.push('\n');
    }

    fn comment_inline(&mut self, c: &CommentG) {
        let text = match c {
            CommentG::Line(t) => format!(
                "//{}",
                if t.starts_with('/') {
                    format!(" {t}")
                } else {
                    t.clone()
                }
            ),
            CommentG::Block(t) => format!("/*{t}*/"),
            CommentG::Multi(lines) => format!("/*{}*/", lines.join("\n")),
        };
        self.out.push_str(&text);
        self.comments.push(text.trim_end().to_string());
        self.after_unit = false;
    }

    fn docs(&mut self, docs: &[String], indent: &str) {
        for d in docs {
            self.out.push_str(indent);
            self.out.push_str("///");
            self.out.push_str(d);
            self.out.push('\n');
        }
    }

    fn qty(&mut self, q: &Qty, kind: Kind) {
        self.out.push_str(&q.num);
        // A landing angle without a unit draws warning W0002.
        let unit = if kind == Kind::Angle {
            Some(q.unit.unwrap_or(0))
        } else {
            q.unit
        };
        match unit {
            Some(u) => {
                let units = kind.units();
                for _ in 0..q.spaces {
                    self.out.push(' ');
                }
                self.out.push_str(units[u % units.len()]);
                self.after_unit = true;
            }
            None => self.after_unit = false,
        }
    }

    fn val(&mut self, v: &Val, kind: Kind) {
        match v {
            Val::Param(i) => {
                let of_kind: Vec<String> = self
                    .params
                    .iter()
                    .filter(|p| p.1 == kind)
                    .map(|p| p.0.clone())
                    .collect();
                match of_kind.get(i % of_kind.len().max(1)) {
                    Some(name) => self.tok(name),
                    None => self.qty(&fallback(*i), kind),
                }
            }
            Val::Const(i) => {
                let of_kind: Vec<String> = self
                    .consts
                    .iter()
                    .filter(|c| c.1 == kind)
                    .map(|c| c.0.clone())
                    .collect();
                match of_kind.get(i % of_kind.len().max(1)) {
                    Some(name) => self.tok(name),
                    None => self.qty(&fallback(*i), kind),
                }
            }
            Val::Lit(q) => self.qty(q, kind),
            Val::Scaled(n, v) => {
                self.tok(n);
                self.opt();
                self.tok("*");
                self.opt();
                self.val(v, kind);
            }
            Val::Halved(v, n) => {
                self.val(v, kind);
                self.gap_before_mul();
                self.tok("/");
                self.opt();
                self.tok(n);
            }
            Val::Sum(a, b) => {
                self.val(a, kind);
                self.opt();
                self.tok("+");
                self.opt();
                self.val(b, kind);
            }
            Val::Paren(v) => {
                self.tok("(");
                self.opt();
                self.val(v, kind);
                self.opt();
                self.tok(")");
            }
            Val::Square(q) if kind == Kind::Area => {
                let q = Qty {
                    unit: Some(q.unit.unwrap_or(0)),
                    ..q.clone()
                };
                if self.features.power_of_quantity {
                    self.qty(&q, Kind::Length);
                    self.req();
                    self.tok("^");
                    self.opt();
                    self.tok("2");
                } else {
                    self.tok("(");
                    self.opt();
                    self.qty(&q, Kind::Length);
                    self.opt();
                    self.tok(")");
                    self.opt();
                    self.tok("^");
                    self.opt();
                    self.tok("2");
                }
            }
            Val::Square(q) => self.qty(q, kind),
        }
    }

    fn type_expr(&mut self, kind: Kind, style: u8) {
        let types = kind.unit_types();
        let (compact, spaced) = types[usize::from(style) % types.len()];
        match style {
            0 => self.tok(kind.name()),
            1 => self.tok(compact),
            _ if self.features.loose_unit_types => self.tok(spaced),
            _ => self.tok(compact),
        }
    }

    /// A parameter list; returns the parameters (name, kind, has default).
    fn params(
        &mut self,
        groups: &[ParamGroup],
        counters: &mut [usize; 4],
    ) -> Vec<(String, Kind, bool)> {
        let mut out = Vec::new();
        self.tok("(");
        self.opt();
        for (gi, g) in groups.iter().enumerate() {
            if gi > 0 {
                self.opt();
                self.tok(",");
                self.opt();
            }
            if !g.docs.is_empty() {
                self.out.push('\n');
                self.docs(&g.docs, "    ");
                self.out.push_str("    ");
            }
            let prefix = match g.kind {
                Kind::Stiffness => 0,
                Kind::Damping => 1,
                Kind::Inertance => 2,
                _ => 3,
            };
            for n in 0..g.count {
                if n > 0 {
                    self.opt();
                    self.tok(",");
                    self.opt();
                }
                counters[prefix] += 1;
                let name = format!("{}{}", ["k", "c", "b", "a"][prefix], counters[prefix]);
                self.tok(&name);
                out.push((name, g.kind, g.default.is_some()));
            }
            self.opt();
            self.tok(":");
            self.opt();
            self.type_expr(g.kind, g.type_style);
            if g.type_style != 0 && !self.features.loose_unit_types {
                // A comment after a unit type would end up in the model.
                self.plain_next = true;
            }
            if let Some(d) = &g.default {
                self.opt();
                self.tok("=");
                self.opt();
                self.qty(d, g.kind);
            }
        }
        if !groups.is_empty() && self.next_gap.is_multiple_of(3) {
            self.opt();
            self.tok(",");
        }
        self.opt();
        self.tok(")");
        out
    }

    fn net(&mut self, n: &Net) {
        match n {
            Net::Elem(e, v, named) => {
                let (name, arg, kind) = e.parts();
                self.tok(name);
                self.opt();
                self.tok("(");
                self.opt();
                if *named {
                    self.tok(arg);
                    self.opt();
                    self.tok("=");
                    self.opt();
                }
                self.val(v, kind);
                self.opt();
                self.tok(")");
            }
            Net::Call(i, vals, style, mask) => {
                if self.nets.is_empty() {
                    self.net(&Net::Elem(Elem::Spring, vals[0].clone(), false));
                    return;
                }
                let sig = &self.nets[i % self.nets.len()];
                let name = sig.name.clone();
                let params = sig.params.clone();
                // Which parameters get an argument.
                let given: Vec<bool> = params
                    .iter()
                    .enumerate()
                    .map(|(j, p)| !p.2 || mask & (1 << (j % 8)) != 0)
                    .collect();
                let count = given.iter().filter(|g| **g).count();
                self.tok(&name);
                if count == 0 && style % 2 == 0 {
                    return;
                }
                self.opt();
                self.tok("(");
                self.opt();
                let last = given.iter().rposition(|g| *g);
                let positional_upto = match style {
                    // All positional: a prefix up to the last given parameter.
                    0 => last.map_or(0, |l| l + 1),
                    // All named.
                    1 => 0,
                    // Some positional, then named.
                    _ => given
                        .iter()
                        .position(|g| !*g)
                        .unwrap_or(params.len())
                        .min(1 + usize::from(*style)),
                };
                let mut first = true;
                let mut order: Vec<usize> = (0..params.len())
                    .filter(|j| *j < positional_upto || given[*j])
                    .collect();
                // Named arguments may come in any order.
                let rot = usize::from(*mask) % order.len().max(1);
                if positional_upto == 0 {
                    order.rotate_left(rot);
                }
                for j in order {
                    if !first {
                        self.opt();
                        self.tok(",");
                        self.opt();
                    }
                    first = false;
                    let (pname, kind, _) = &params[j];
                    if j >= positional_upto {
                        self.tok(pname);
                        self.opt();
                        self.tok("=");
                        self.opt();
                    }
                    let v = vals[j % vals.len()].clone();
                    self.val(&v, *kind);
                }
                self.opt();
                self.tok(")");
            }
            Net::Par(parts) | Net::Ser(parts) => {
                let (op, other) = if matches!(n, Net::Par(_)) {
                    ("||", true)
                } else {
                    ("--", false)
                };
                for (i, p) in parts.iter().enumerate() {
                    if i > 0 {
                        self.opt();
                        self.tok(op);
                        self.opt();
                    }
                    // The other operator always gets parentheses.
                    let mixed = matches!((p, other), (Net::Ser(_), true) | (Net::Par(_), false));
                    if mixed {
                        self.tok("(");
                        self.opt();
                        self.net(p);
                        self.opt();
                        self.tok(")");
                    } else {
                        self.net(p);
                    }
                }
            }
            Net::Paren(inner) => {
                self.tok("(");
                self.opt();
                self.net(inner);
                self.opt();
                self.tok(")");
            }
        }
    }

    /// A target: `impedance|admittance gain * N(s) / D(s)`.
    ///
    /// A *pure* target has only numbers without units besides `s`, like
    /// `(s + 1) * (s^2 + 2*s + 5) / (s * (s + 3))`; otherwise every coefficient
    /// is a rate (`(s + a1) / (s + 3 Hz)`) and the degrees are equal, so that
    /// the ratio is dimensionless. The two are not mixed: `s + 3` takes the
    /// dimension of `3` (none), so `(s + a1) / (s + 3)` is a rate, an error.
    fn target(&mut self, t: &Target) {
        // The parameters: one `rate` per root written as a parameter, and the gain.
        let mut groups = Vec::new();
        let mut root_names: Vec<Option<String>> = Vec::new();
        let mut roots = match &t.shape {
            Shape::Interlaced { roots, .. } => roots.clone(),
            Shape::Biquad { .. } => Vec::new(),
        };
        if !t.pure && roots.len() % 2 == 1 {
            roots.pop();
        }
        if !t.pure && roots.is_empty() && matches!(t.shape, Shape::Interlaced { .. }) {
            roots = [2, 7]
                .iter()
                .map(|&value| Root {
                    value,
                    style: 0,
                    as_param: false,
                    with_default: false,
                })
                .collect();
        }
        for r in &roots {
            if !t.pure && r.as_param && r.value > 0 {
                groups.push(ParamGroup {
                    docs: if groups.is_empty() {
                        t.param_docs.clone()
                    } else {
                        Vec::new()
                    },
                    count: 1,
                    kind: Kind::Rate,
                    type_style: u8::from(r.style % 3 == 0),
                    default: r.with_default.then(|| Qty {
                        num: number(r.value, r.style),
                        unit: Some(usize::from(r.style % 2)),
                        spaces: 1,
                    }),
                });
                root_names.push(Some(format!("a{}", groups.len())));
            } else {
                root_names.push(None);
            }
        }
        let damping = t.damping_gain.filter(|_| !t.pure && !t.impedance);
        if let Some(with_default) = damping {
            groups.push(ParamGroup {
                docs: Vec::new(),
                count: 1,
                kind: Kind::Damping,
                type_style: 0,
                default: with_default.then(|| Qty {
                    num: t.gain.clone(),
                    unit: Some(0),
                    spaces: 1,
                }),
            });
        }
        if !groups.is_empty() {
            self.opt();
            let mut counters = [0; 4];
            let sig = self.params(&groups, &mut counters);
            self.params = sig.iter().map(|(n, k, _)| (n.clone(), *k)).collect();
        }
        self.opt();
        self.tok("=");
        self.opt();
        self.tok(if t.impedance {
            "impedance"
        } else {
            "admittance"
        });
        self.req();
        match damping {
            Some(_) => self.tok("c1"),
            None => self.tok(&t.gain),
        }
        match &t.shape {
            Shape::Interlaced { zero_first, .. } => {
                let (mut num, mut den) = (Vec::new(), Vec::new());
                for (i, (r, name)) in roots.iter().zip(&root_names).enumerate() {
                    if (i % 2 == 0) == *zero_first {
                        num.push((r, name));
                    } else {
                        den.push((r, name));
                    }
                }
                if !num.is_empty() {
                    self.gap_before_mul();
                    self.tok("*");
                    self.opt();
                    self.roots(&num, t.pure);
                }
                if !den.is_empty() {
                    self.gap_before_mul();
                    self.tok("/");
                    self.opt();
                    if den.len() > 1 {
                        self.tok("(");
                        self.opt();
                        self.roots(&den, t.pure);
                        self.opt();
                        self.tok(")");
                    } else {
                        self.roots(&den, t.pure);
                    }
                }
            }
            Shape::Biquad { a, b, c } => {
                self.gap_before_mul();
                self.tok("*");
                self.opt();
                self.quadratic(*a, *b, t.pure);
                self.gap_before_mul();
                self.tok("/");
                self.opt();
                self.quadratic(*c, *b, t.pure);
            }
        }
    }

    /// `(s + r1) * s * ...`
    fn roots(&mut self, roots: &[(&Root, &Option<String>)], pure: bool) {
        for (i, (r, name)) in roots.iter().enumerate() {
            if i > 0 {
                self.gap_before_mul();
                self.tok("*");
                self.opt();
            }
            if r.value == 0 {
                self.tok("s");
                continue;
            }
            self.tok("(");
            self.opt();
            self.tok("s");
            self.opt();
            self.tok("+");
            self.opt();
            match (name, pure) {
                (Some(n), _) => self.tok(n),
                (None, true) => self.tok(&number(r.value, r.style)),
                (None, false) => self.qty(
                    &Qty {
                        num: number(r.value, r.style),
                        unit: Some(usize::from(r.style % 2)),
                        spaces: 1,
                    },
                    Kind::Rate,
                ),
            }
            self.opt();
            self.tok(")");
        }
    }

    /// `(s^2 + a*s + b)`, or with units `(s^2 + a Hz * s + b Hz^2)`.
    fn quadratic(&mut self, a: u32, b: u32, pure: bool) {
        self.tok("(");
        self.opt();
        self.tok("s");
        self.opt();
        self.tok("^");
        self.opt();
        self.tok("2");
        self.opt();
        self.tok("+");
        self.opt();
        if pure {
            self.tok(&a.to_string());
        } else {
            self.tok(&format!("{a} Hz"));
            self.after_unit = true;
        }
        self.gap_before_mul();
        self.tok("*");
        self.opt();
        self.tok("s");
        self.opt();
        self.tok("+");
        self.opt();
        if pure {
            self.tok(&b.to_string());
        } else {
            self.tok(&format!("{b} Hz^2"));
            self.after_unit = true;
        }
        self.opt();
        self.tok(")");
    }

    fn item(&mut self, index: usize, item: &ItemG) {
        match item {
            ItemG::Const { kind, ty, value } => {
                let name = format!("K{index}");
                self.tok("const");
                self.req();
                self.tok(&name);
                if let Some(style) = ty {
                    self.opt();
                    self.tok(":");
                    self.opt();
                    self.type_expr(*kind, *style);
                }
                self.opt();
                self.tok("=");
                self.opt();
                self.params.clear();
                self.val(value, *kind);
                self.opt();
                self.tok(";");
                self.consts.push((name, *kind));
            }
            ItemG::Network { params, body } => {
                let name = format!("Net{index}");
                self.tok("network");
                self.req();
                self.tok(&name);
                let mut counters = [0; 4];
                let sig = if params.is_empty() && index.is_multiple_of(2) {
                    Vec::new()
                } else {
                    self.opt();
                    self.params(params, &mut counters)
                };
                self.params = sig.iter().map(|(n, k, _)| (n.clone(), *k)).collect();
                self.opt();
                self.tok("=");
                self.opt();
                self.net(body);
                self.opt();
                self.tok(";");
                self.params.clear();
                self.nets.push(Sig { name, params: sig });
            }
            ItemG::Target(t) => {
                self.tok("target");
                self.req();
                self.tok(&format!("Tgt{index}"));
                self.target(t);
                self.opt();
                self.tok(";");
                self.params.clear();
            }
            ItemG::Landing {
                fields,
                close_comment,
            } => {
                self.tok("landing");
                self.req();
                self.tok(&format!("case{index}"));
                self.opt();
                self.tok("{");
                for (i, f) in fields.iter().enumerate() {
                    let same_line = i > 0
                        && f.same_line
                        && self.features.fields_on_one_line
                        && !f.blank
                        && f.before.is_empty()
                        && f.docs.is_empty();
                    if same_line {
                        self.out.push(' ');
                    } else {
                        self.out.push('\n');
                        if f.blank {
                            self.out.push('\n');
                        }
                        for c in &f.before {
                            self.comment_line(c, "    ");
                        }
                        self.docs(&f.docs, "    ");
                        self.out.push_str("    ");
                    }
                    self.tok(f.key);
                    self.opt();
                    self.tok("=");
                    self.opt();
                    match &f.value {
                        FieldVal::Q(kind, v) => self.val(v, *kind),
                        FieldVal::Str(s) => self.tok(&format!("\"{s}\"")),
                    }
                    self.opt();
                    self.tok(";");
                    if let Some(c) = &f.trailing {
                        self.out.push(' ');
                        self.comment_inline(c);
                        if matches!(c, CommentG::Line(_)) {
                            self.out.push('\n');
                            self.out.push_str("    ");
                        }
                    }
                }
                self.out.push('\n');
                if let Some(c) = close_comment {
                    self.comment_line(c, "    ");
                }
                self.tok("}");
            }
        }
    }
}

/// An integer written in one of several ways, all with the same value.
fn number(v: u32, style: u8) -> String {
    match style % 6 {
        0 => v.to_string(),
        1 => format!("{v}."),
        2 => format!("{v}.0"),
        3 => format!("{v}e0"),
        4 => format!("{}.{}E+1", v / 10, v % 10),
        _ => format!("{}e-1", v * 10),
    }
}

/// A literal used where a reference has nothing to refer to.
fn fallback(i: usize) -> Qty {
    Qty {
        num: format!("{}e3", 1 + i % 7),
        unit: Some(i),
        spaces: 1,
    }
}

fn render(p: &Program, features: Features) -> Rendered {
    let mut w = Writer {
        out: String::new(),
        comments: Vec::new(),
        gaps: &p.gaps,
        next_gap: 0,
        features,
        after_unit: false,
        plain_next: false,
        nets: Vec::new(),
        consts: Vec::new(),
        params: Vec::new(),
    };
    for c in &p.header {
        w.comment_line(c, "");
    }
    if p.uses > 0 {
        w.out.push_str(match p.uses {
            1 => "use std::layouts::L2;\n",
            2 => "use std::layouts::{L2, L6_2 as Six};\n",
            3 => "use std::layouts::*;\n",
            _ => "use  std :: layouts :: { L2 , } ;\n",
        });
        let l2 = vec![
            ("c1".to_string(), Kind::Damping, false),
            ("b1".to_string(), Kind::Inertance, false),
            ("ka".to_string(), Kind::Stiffness, true),
        ];
        w.nets.push(Sig {
            name: "L2".to_string(),
            params: l2,
        });
        if p.uses == 2 {
            let six = vec![
                ("c1".to_string(), Kind::Damping, false),
                ("c2".to_string(), Kind::Damping, false),
                ("b1".to_string(), Kind::Inertance, false),
                ("ka".to_string(), Kind::Stiffness, true),
            ];
            w.nets.push(Sig {
                name: "Six".to_string(),
                params: six,
            });
        }
    }
    for (i, d) in p.items.iter().enumerate() {
        for _ in 0..d.blank_lines {
            w.out.push('\n');
        }
        for c in &d.before {
            w.comment_line(c, "");
        }
        w.docs(&d.docs, "");
        if let Some(c) = &d.after_doc {
            w.comment_line(&CommentG::Line(c.clone()), "");
        }
        w.item(i, &d.item);
        if let Some(c) = &d.trailing {
            w.out
                .push_str(if i.is_multiple_of(2) { " " } else { "   " });
            w.comment_inline(c);
        }
        w.out.push('\n');
    }
    if let Some(c) = &p.end_comment {
        w.out.push('\n');
        w.comment_line(c, "");
    }
    Rendered {
        text: w.out,
        comments: w.comments,
    }
}

fn programs(f: Features) -> impl Strategy<Value = Rendered> {
    program(f).prop_map(move |p| render(&p, f))
}

// --------------------------------------------------------------- properties

fn fail(what: &str, input: &str, detail: &str) -> TestCaseError {
    TestCaseError::fail(format!(
        "{what}\n--- input ---\n{input}\n--- detail ---\n{detail}"
    ))
}

/// 1. parse → format → parse gives the same tree up to spans.
fn same_ast(r: &Rendered) -> Result<(), TestCaseError> {
    let before = parse(&r.text).map_err(|e| fail("generated input does not parse", &r.text, &e))?;
    let formatted = format(&r.text).map_err(|e| fail("format failed", &r.text, &e))?;
    let after = parse(&formatted).map_err(|e| {
        fail(
            "formatted text does not parse",
            &r.text,
            &format!("{formatted}\n{e}"),
        )
    })?;
    let (a, b) = (ast_text(&before), ast_text(&after));
    if a != b {
        return Err(fail(
            "the tree changed",
            &r.text,
            &format!("formatted:\n{formatted}\n{}", first_difference(&a, &b)),
        ));
    }
    Ok(())
}

/// 2. format is idempotent.
fn idempotent(r: &Rendered) -> Result<(), TestCaseError> {
    let once = format(&r.text).map_err(|e| fail("format failed", &r.text, &e))?;
    let twice = format(&once).map_err(|e| {
        fail(
            "format of formatted text failed",
            &r.text,
            &format!("{once}\n{e}"),
        )
    })?;
    if once != twice {
        return Err(fail(
            "format is not idempotent",
            &r.text,
            &format!("once:\n{once}\ntwice:\n{twice}"),
        ));
    }
    Ok(())
}

/// 3. the checked model is the same, without diagnostics.
fn same_model(r: &Rendered) -> Result<(), TestCaseError> {
    let before =
        model_text(&r.text).map_err(|e| fail("generated input has diagnostics", &r.text, &e))?;
    let formatted = format(&r.text).map_err(|e| fail("format failed", &r.text, &e))?;
    let after = model_text(&formatted).map_err(|e| {
        fail(
            "formatted text has diagnostics",
            &r.text,
            &format!("{formatted}\n{e}"),
        )
    })?;
    if before != after {
        return Err(fail(
            "the model changed",
            &r.text,
            &format!(
                "formatted:\n{formatted}\n{}",
                first_difference(&before, &after)
            ),
        ));
    }
    Ok(())
}

/// 4. every comment survives.
fn comments_kept(r: &Rendered) -> Result<(), TestCaseError> {
    let formatted = format(&r.text).map_err(|e| fail("format failed", &r.text, &e))?;
    for c in &r.comments {
        // A `//` comment must still end its line: another comment appended
        // to it would become part of it.
        let kept = if c.starts_with("//") {
            formatted.contains(&format!("{c}\n"))
        } else {
            formatted.contains(c.as_str())
        };
        if !kept {
            return Err(fail(
                "a comment was lost or merged into another",
                &r.text,
                &format!("comment: {c:?}\nformatted:\n{formatted}"),
            ));
        }
    }
    Ok(())
}

/// The first differing line of two renderings, with some context.
fn first_difference(a: &str, b: &str) -> String {
    let (la, lb): (Vec<&str>, Vec<&str>) = (a.lines().collect(), b.lines().collect());
    let i = la
        .iter()
        .zip(&lb)
        .position(|(x, y)| x != y)
        .unwrap_or(la.len().min(lb.len()));
    let lo = i.saturating_sub(6);
    format!(
        "before (line {i}):\n{}\nafter:\n{}",
        la[lo..(i + 3).min(la.len())].join("\n"),
        lb[lo..(i + 3).min(lb.len())].join("\n")
    )
}

fn config() -> ProptestConfig {
    ProptestConfig {
        // 256 cases keep the file well under a minute; PROPTEST_CASES asks for more.
        cases: std::env::var("PROPTEST_CASES")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(256),
        max_shrink_iters: 4096,
        // Failures are reported, not saved next to the test.
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn format_preserves_ast(r in programs(SAFE)) {
        same_ast(&r)?;
    }

    #[test]
    fn format_is_idempotent(r in programs(SAFE)) {
        idempotent(&r)?;
    }

    #[test]
    fn format_preserves_model(r in programs(SAFE)) {
        same_model(&r)?;
    }

    #[test]
    fn format_keeps_comments(r in programs(SAFE)) {
        comments_kept(&r)?;
    }
}

/// The known-bug sub-cases search longer: they are not run by default.
fn bug_config() -> ProptestConfig {
    ProptestConfig {
        cases: 2048,
        ..config()
    }
}

proptest! {
    #![proptest_config(bug_config())]

    // The sub-cases below add one construct each that the formatter gets
    // wrong today; they are ignored so that CI stays green. Run them with
    // `cargo test --test roundtrip -- --ignored`.

    /// Regression (fixed): a `//` comment inside an item is appended to the item's last line,
    /// and every later comment of the item is appended after it, so it becomes
    /// part of the `//` comment: `spring(1 N/m) // a` + `|| spring(2 N/m); // b`
    /// formats as `...; // a // b` (one comment). See `bug_line_comment_swallows_next_comment`.
    #[test]
    fn with_line_comments_in_items(r in programs(Features { line_comments_in_items: true, ..SAFE })) {
        comments_kept(&r)?;
    }

    /// Regression (fixed): fields on one line with a multi-line `/* */` comment between them
    /// format in two steps: the first pass moves the comment to its own line,
    /// the second adds a blank line before it. See `bug_blank_line_before_comment_in_block`.
    #[test]
    fn with_fields_on_one_line(r in programs(Features { fields_on_one_line: true, ..SAFE })) {
        idempotent(&r)?;
    }

    /// Regression (fixed): `2 m ^ 2` (the power of a quantity with a unit) formats as
    /// `2 m^2`, a quantity in m², so the value changes from 4 m² to 2 m².
    /// See `bug_power_of_quantity_with_unit`.
    /// Fixed: the formatter writes `(2 m)^2`; the tree gains a parenthesis
    /// (so `same_ast` does not apply) but the model and idempotence hold.
    #[test]
    fn with_power_of_quantity(r in programs(Features { power_of_quantity: true, ..SAFE })) {
        idempotent(&r)?;
        same_model(&r)?;
    }

    /// Regression (fixed): the checker keeps a unit type's source text (spaces and a comment
    /// after it included) as `ParamDef::kind`, which the formatter normalises:
    /// `k: N / m` has kind "N / m" but formats as `k: N/m`, kind "N/m".
    /// See `bug_unit_type_text_in_model`.
    #[test]
    fn with_loose_unit_types(r in programs(Features { loose_unit_types: true, ..SAFE })) {
        same_model(&r)?;
    }
}

// ------------------------------------------------------- fixed regressions

fn stdlib_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.flatten().map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            stdlib_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "lgn") {
            out.push(p);
        }
    }
}

fn stdlib() -> Vec<(PathBuf, String)> {
    let mut files = Vec::new();
    stdlib_files(
        &Path::new(env!("CARGO_MANIFEST_DIR")).join("stdlib"),
        &mut files,
    );
    assert!(!files.is_empty(), "no stdlib files found");
    files
        .into_iter()
        .map(|p| {
            let text =
                std::fs::read_to_string(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
            (p, text)
        })
        .collect()
}

#[test]
fn stdlib_is_formatted() {
    for (path, text) in stdlib() {
        let formatted = format(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            formatted == text,
            "{} is not formatted:\n{}",
            path.display(),
            first_difference(&text, &formatted)
        );
    }
}

#[test]
fn stdlib_properties_hold() {
    for (path, text) in stdlib() {
        let r = Rendered {
            comments: Vec::new(),
            text,
        };
        let check = |res: Result<(), TestCaseError>| {
            if let Err(e) = res {
                panic!("{}: {e}", path.display());
            }
        };
        check(same_ast(&r));
        check(idempotent(&r));
    }
}

#[test]
fn strip_spans_replaces_every_span() {
    let s = "Ident { name: \"a\", span: Span { file: FileId(0), start: 1, end: 2 } }, Glob(Span { file: FileId(3), start: 4, end: 5 })";
    assert_eq!(
        strip_spans(s),
        "Ident { name: \"a\", span: Span }, Glob(Span)"
    );
}

#[test]
fn generated_example_is_valid() {
    // A hand-written program in the generator's style: it checks cleanly.
    let text = "\
// header
/// Doc.
const K0: stiffness = 1.5e6 N/m; // trailing

/* block */
network Net1(k1: stiffness = 1e6 N/m, c1: damping = 4.5e3 N*s/m, b1: inertance = 200 kg) =
    spring(k1) || (damper(c1) -- inerter(b1));
network Net2(k1, k2: stiffness) = Net1(k1 = k1) -- spring(k2);
network Net3 = (Net1() || spring(K0)) -- Net2(1e5 N/m, 2E+5 kN/m);
target Tgt4(a1: rate = 2 Hz) = admittance 3 * (s + a1) * (s + 8 Hz) / (s * (s + 3 Hz));
target Tgt5 = impedance (s + 1) * (s^2 + 2*s + 5) / (s * (s + 3));
landing case6 {
    mass = 58740 kg;
    forward = 70 m/s;
    sink = 3.05 m/s;
    pitch = 11.3 deg;
}
";
    let r = Rendered {
        comments: vec![
            "// header".into(),
            "// trailing".into(),
            "/* block */".into(),
        ],
        text: text.to_string(),
    };
    for res in [
        same_ast(&r),
        idempotent(&r),
        same_model(&r),
        comments_kept(&r),
    ] {
        if let Err(e) = res {
            panic!("{e}");
        }
    }
}

/// `const X = A op s1 s2 ... B;` with the signs separated by spaces.
fn signed_text(a: u32, op: &str, signs: &[bool], b: u32) -> String {
    let signs: Vec<&str> = signs.iter().map(|n| if *n { "-" } else { "+" }).collect();
    format!("const X = {a} {op} {} {b};\n", signs.join(" "))
}

/// Formatting nested unary signs keeps the tree and the value, and never
/// writes `--` (the series operator) inside the arithmetic.
fn signs_round_trip(text: &str) -> Result<(), TestCaseError> {
    let formatted = format(text).map_err(|e| fail("format", text, &e))?;
    prop_assert!(
        !formatted.contains("--"),
        "`--` in {formatted:?} (from {text:?})"
    );
    let before = parse(text).map_err(|e| fail("parse", text, &e))?;
    let after = parse(&formatted).map_err(|e| fail("re-parse", &formatted, &e))?;
    prop_assert_eq!(ast_text(&before), ast_text(&after));
    let m0 = model_text(text).map_err(|e| fail("check", text, &e))?;
    let m1 = model_text(&formatted).map_err(|e| fail("check formatted", &formatted, &e))?;
    prop_assert_eq!(m0, m1);
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn format_keeps_nested_unary_signs(
        a in 0u32..100,
        op in prop::sample::select(vec!["-", "+", "*", "/"]),
        signs in prop::collection::vec(any::<bool>(), 1..7),
        b in 1u32..100,
    ) {
        signs_round_trip(&signed_text(a, op, &signs, b))?;
    }
}

#[test]
fn format_never_writes_series_in_arithmetic() {
    // Regression: `2 - - - 3` was formatted `2 - --3`.
    let text = "const X = 2 - - - 3;\n";
    assert_eq!(format(text).as_deref(), Ok("const X = 2 - - -3;\n"));
    for t in [
        text,
        "const X = 2^- - -3;\n",
        "const X = -(-(-3)) - -+-3;\n",
    ] {
        if let Err(e) = signs_round_trip(t) {
            panic!("{e}");
        }
    }
}

// ------------------------------------------- known bugs, one test each
//
// Each reproduces a bug found by the properties above, by hand-minimised
// input. They are ignored so that CI stays green; remove the `#[ignore]`
// when the bug is fixed.

/// Checks `text` and returns the span-free model, panicking on diagnostics.
fn model_of(text: &str) -> String {
    model_text(text).unwrap_or_else(|e| panic!("{text}\n{e}"))
}

#[test]
fn bug_power_of_quantity_with_unit() {
    // `2 m ^ 2` is (2 m)^2 = 4 m^2: the quantity `2 m`, then `^ 2`. The
    // formatter prints binary `^` without spaces, so the exponent joins the
    // unit: `2 m^2` is the quantity 2 m^2. Printing the base in parentheses
    // when it is a quantity with a unit (`(2 m)^2`) would keep the meaning.
    let text = "const A = 2 m ^ 2;\n";
    let formatted = format(text).expect("formats");
    assert_eq!(
        model_of(&formatted),
        model_of(text),
        "formatted:\n{formatted}"
    );
}

#[test]
fn bug_unit_type_text_in_model() {
    // `Checker::type_dim` takes the kind text from `sources.snippet(ty.span)`,
    // so `N / m` gives kind "N / m" while the formatted `N/m` gives "N/m".
    // The span of a type expression also takes in a block comment after it:
    // `k: N/m /* c */)` gives kind "N/m /* c */".
    for text in [
        "network N(k: N / m) = spring(k);\n",
        "network N(k: N/m /* c */) = spring(k);\n",
    ] {
        let formatted = format(text).expect("formats");
        assert_eq!(
            model_of(&formatted),
            model_of(text),
            "formatted:\n{formatted}"
        );
    }
}

#[test]
fn bug_line_comment_swallows_next_comment() {
    // Comments inside an item go to the end of its last line; after a `//`
    // comment, the next comment is appended to the same line and becomes
    // part of it: the output has one comment `// a // b` where the input had
    // two, and formatting again cannot separate them.
    let text = "network N = spring(1 N/m) // a\n    || spring(2 N/m); // b\n";
    let formatted = format(text).expect("formats");
    assert!(
        formatted.contains("// a\n") && formatted.contains("// b\n"),
        "formatted:\n{formatted}"
    );
}

#[test]
fn bug_comment_after_doc_moves_below_item() {
    // The item's span starts at its doc comments, so `comments_before(item)`
    // does not see a comment between the docs and the keyword; it is printed
    // before the *next* item instead, where it seems to describe that one.
    let text = "/// Doc of A.\n// about A\nconst A = 1 m;\n\nconst B = 2 m;\n";
    let formatted = format(text).expect("formats");
    let comment = formatted.find("// about A").expect("comment kept");
    let a = formatted.find("const A").expect("A kept");
    assert!(comment < a, "formatted:\n{formatted}");
}

#[test]
fn bug_nested_parentheses() {
    // `primary` tries `tuple` before `paren`; both start with `(` and parse
    // the whole inner expression, so each level doubles the work. The
    // nesting limit is 64, but at 19 levels the pest call limit (50M) is
    // reached after about 1.5 s and a valid program gets a bogus E0001.
    // Found by the `check` fuzz target (fuzz/regressions/check-nested-parens-19.lgn).
    let depth = 19;
    let text = format!(
        "network N = {}spring(1 N/m){};\n",
        "(".repeat(depth),
        ")".repeat(depth)
    );
    parse(&text).unwrap_or_else(|e| panic!("{text}\n{e}"));
}

#[test]
fn bug_blank_line_before_comment_in_block() {
    // `Printer::blank_between` counts the indentation before the next entry
    // as a blank line whenever a comment line lies between two entries, so a
    // blank line is added before the comment (in blocks and netlists, not at
    // the top level, which has no indentation).
    let text =
        "landing c {\n    mass = 1 kg;\n    // c\n    forward = 1 m/s;\n    sink = 1 m/s;\n}\n";
    assert_eq!(format(text).expect("formats"), text);
    // The same miscount makes formatting take two steps when a multi-line
    // comment sits between two fields on one line.
    let text = "landing c {\n    mass = 1 kg; /* a\n b */ forward = 1 m/s;\n    sink = 1 m/s;\n}\n";
    let once = format(text).expect("formats");
    assert_eq!(format(&once).expect("formats"), once);
}

#[test]
fn bug_unterminated_block_comment() {
    // `syntax::skip_trivia` runs an unterminated `/*` to the end of the file
    // without a diagnostic (so everything after it silently disappears), and
    // `format_source` goes on to format. `fmt::comments::scan` then ends the
    // comment one byte early: `/* abc` formats as `/* ab`, and when the last
    // character is not ASCII (`/* é`) the slice panics. Found by the `check`
    // fuzz target (fuzz/regressions/check-crash-unterminated-block-comment-tmin.lgn).
    for (text, comment) in [
        ("const a = 1 m;\n/* abc", "/* abc"),
        ("const a = 1 m;\n/* é", "/* é"),
    ] {
        match std::panic::catch_unwind(|| format(text)) {
            Err(_) => panic!("format panics on {text:?}"),
            // A syntax error is a fine answer...
            Ok(Err(_)) => {}
            // ...and so is keeping the whole comment.
            Ok(Ok(out)) => assert!(out.contains(comment), "{text:?} formats as {out:?}"),
        }
    }
}

// ------------------------------------- check accepts ⇒ admittance and lower run

/// Rewrites the `k`-th number literal of `text` (counting from `seed`) into a
/// value that may leave the passive, finite range: negated, zero, NaN, an
/// overflow, or a huge factor. The result may not check; that is the point.
fn hostile(text: &str, seed: u64, count: usize) -> String {
    let bytes = text.as_bytes();
    let mut starts = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let prev_word = i > 0
            && (bytes[i - 1].is_ascii_alphanumeric()
                || bytes[i - 1] == b'_'
                || bytes[i - 1] == b'^'
                || bytes[i - 1] == b'.');
        if bytes[i].is_ascii_digit() && !prev_word {
            let mut j = i;
            while j < bytes.len()
                && (bytes[j].is_ascii_alphanumeric() || bytes[j] == b'.' || bytes[j] == b'_')
            {
                j += 1;
            }
            starts.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    if starts.is_empty() {
        return text.to_string();
    }
    let mut chosen: Vec<(usize, usize, u64)> = (0..count as u64)
        .map(|n| {
            let r = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(n.wrapping_mul(1442695040888963407));
            let (a, b) = starts[(r >> 16) as usize % starts.len()];
            (a, b, r >> 40)
        })
        .collect();
    chosen.sort();
    chosen.dedup_by_key(|c| c.0);
    let mut out = String::new();
    let mut at = 0;
    for (a, b, r) in chosen {
        let n = &text[a..b];
        out.push_str(&text[at..a]);
        out.push_str(&match r % 6 {
            0 => format!("(-{n})"),
            1 => format!("(0 * {n})"),
            2 => format!("(sqrt(-1) * {n})"),
            3 => format!("(1e300 * 1e300 * {n})"),
            4 => format!("(1e250 * {n})"),
            _ => format!("({n} - 2 * {n})"),
        });
        at = b;
    }
    out.push_str(&text[at..]);
    out
}

/// Every network and target of a file that checks clean is passive (no
/// element value negative or non-finite), has a finite admittance and a
/// simulation form (the work of `lgnc admittance` and
/// `lgnc lower`).
fn accepted_files_run(text: &str) -> Result<(), TestCaseError> {
    let start = std::time::Instant::now();
    let c = lgnc::compile_text("<hostile>", text.to_string(), None);
    if c.has_errors() {
        return Ok(());
    }
    for (id, item) in c.model.root_items() {
        let q = match &item.def {
            lgnc::model::ItemDef::Network(n) if n.params.iter().all(|p| p.default.is_some()) => {
                let values: Vec<f64> = n.params.iter().filter_map(|p| p.default).collect();
                if let Some(a) = lgnc::network::active_element(&c.model, &n.body, &values) {
                    return Err(fail(
                        "check accepted an active element",
                        text,
                        &format!("{}: {a}", item.name),
                    ));
                }
                if n.body.is_nonlinear(&c.model) {
                    continue;
                }
                lgnc::network::network_admittance(&c.model, c.model.id(id).expect("a network"), &[])
            }
            lgnc::model::ItemDef::Target(t) if t.params.iter().all(|p| p.default.is_some()) => {
                lgnc::network::target_rational(t, &[])
            }
            _ => continue,
        };
        let q = q.map_err(|e| {
            fail(
                "check accepted, admittance refused",
                text,
                &format!("{}: {e:?}", item.name),
            )
        })?;
        if !(q.num.is_finite() && q.den.is_finite()) {
            return Err(fail(
                "check accepted, admittance not finite",
                text,
                &item.name,
            ));
        }
        if matches!(item.def, lgnc::model::ItemDef::Network(_)) {
            lgnc::lower::state_space(&q.cancel()).map_err(|e| {
                fail(
                    "check accepted, lower refused",
                    text,
                    &format!("{}: {e:?}", item.name),
                )
            })?;
        }
    }
    if start.elapsed() > std::time::Duration::from_secs(5) {
        return Err(fail("check, admittance and lower took over 5 s", text, ""));
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn check_accepts_then_admittance_and_lower_run(
        r in programs(SAFE),
        seed in any::<u64>(),
        count in 1usize..4,
    ) {
        accepted_files_run(&hostile(&r.text, seed, count))?;
    }
}

#[test]
fn hostile_values_are_refused_at_check() {
    // Each of these once passed `check` and failed later, or gave `inf`.
    for text in [
        "network D(c: damping) = damper(c);\nnetwork E = D(-3 N*s/m);\n",
        "network F(c: damping = -3 N*s/m) = damper(c);\n",
        "network G = inerter(sqrt(-2) * 1 kg);\n",
        "network H = lever(1e200, damper(1e200 N*s/m));\n",
        "target T = admittance 1 / (s - s);\n",
    ] {
        let c = lgnc::compile_text("<t>", text.to_string(), None);
        assert!(c.has_errors(), "accepted: {text}");
        assert!(
            c.diagnostics.iter().all(|d| !d.primary.span.is_detached()),
            "{text}"
        );
    }
}
