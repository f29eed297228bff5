//! Checked expressions: SI numbers, references resolved to parameters,
//! design variables, context variables and metrics, each with a dimension.

use crate::source::Span;
use crate::units::Dim;

/// A checked expression. `dim` is `None` for expressions made only of
/// unit-less numbers, which take the dimension their context asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    pub kind: ExprKind,
    pub dim: Option<Dim>,
    pub span: Span,
}

/// Arithmetic operators.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ArithOp {
    Add,
    Sub,
    Mul,
    Div,
}

impl ArithOp {
    /// `a op b` in `f64`.
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            ArithOp::Add => a + b,
            ArithOp::Sub => a - b,
            ArithOp::Mul => a * b,
            ArithOp::Div => a / b,
        }
    }
}

/// Built-in functions of one or two arguments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Func {
    Exp,
    Ln,
    Log10,
    Sqrt,
    Sin,
    Cos,
    Tan,
    Abs,
    Min,
    Max,
}

impl Func {
    /// Finds a function by name.
    pub fn by_name(name: &str) -> Option<Func> {
        Some(match name {
            "exp" => Func::Exp,
            "ln" | "log" => Func::Ln,
            "log10" => Func::Log10,
            "sqrt" => Func::Sqrt,
            "sin" => Func::Sin,
            "cos" => Func::Cos,
            "tan" => Func::Tan,
            "abs" => Func::Abs,
            "min" => Func::Min,
            "max" => Func::Max,
            _ => return None,
        })
    }

    /// Number of arguments.
    pub fn arity(self) -> usize {
        match self {
            Func::Min | Func::Max => 2,
            _ => 1,
        }
    }

    /// Applies the function.
    pub fn apply(self, a: f64, b: f64) -> f64 {
        match self {
            Func::Exp => a.exp(),
            Func::Ln => a.ln(),
            Func::Log10 => a.log10(),
            Func::Sqrt => a.sqrt(),
            Func::Sin => a.sin(),
            Func::Cos => a.cos(),
            Func::Tan => a.tan(),
            Func::Abs => a.abs(),
            Func::Min => a.min(b),
            Func::Max => a.max(b),
        }
    }
}

/// Variables bound by the context an expression appears in.
#[derive(Debug, Clone, PartialEq)]
pub enum Var {
    /// The Laplace variable `s` (targets).
    S,
    /// A section-property coordinate of a beam: `eta`, `x`, `y`, `z`, `c`, `R`.
    Section(SectionVar),
    /// A metric of a simulation result (study objectives and constraints).
    Metric(Metric),
    /// The i-th design variable of the enclosing study.
    Design(usize),
}

/// Coordinates available in beam section-property expressions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SectionVar {
    /// Normalised position along the beam, 0 at the root, 1 at the tip.
    Eta,
    X,
    Y,
    Z,
    /// Local chord (lifting surfaces).
    Chord,
    /// Local radius (fuselage).
    Radius,
}

impl SectionVar {
    /// The variable's name in source.
    pub fn name(self) -> &'static str {
        match self {
            SectionVar::Eta => "eta",
            SectionVar::X => "x",
            SectionVar::Y => "y",
            SectionVar::Z => "z",
            SectionVar::Chord => "c",
            SectionVar::Radius => "R",
        }
    }

    /// All section variables.
    pub const ALL: [SectionVar; 6] = [
        SectionVar::Eta,
        SectionVar::X,
        SectionVar::Y,
        SectionVar::Z,
        SectionVar::Chord,
        SectionVar::Radius,
    ];

    /// The dimension of the variable.
    pub fn dim(self) -> Dim {
        match self {
            SectionVar::Eta => Dim::ONE,
            _ => Dim::LENGTH,
        }
    }
}

/// Simulation metrics usable in study objectives and constraints; names and
/// units match the JSON of `lgnc sim`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Metric {
    PeakForce,
    MaxStroke,
    StrokeEfficiency,
    PeakStrainEnergy,
    Dri,
    PeakSeatAccelG,
    PeakLumbarAccelG,
    BlPsd,
    AvgJerk,
    Cost,
}

impl Metric {
    /// Every metric with its name and dimension.
    pub const ALL: [(Metric, &'static str, Dim); 10] = [
        (Metric::PeakForce, "peak_force", Dim::FORCE),
        (Metric::MaxStroke, "max_stroke", Dim::LENGTH),
        (Metric::StrokeEfficiency, "stroke_efficiency", Dim::ONE),
        (Metric::PeakStrainEnergy, "peak_strain_energy", Dim::ENERGY),
        (Metric::Dri, "dri", Dim::ONE),
        (Metric::PeakSeatAccelG, "peak_seat_accel_g", Dim::ONE),
        (Metric::PeakLumbarAccelG, "peak_lumbar_accel_g", Dim::ONE),
        (Metric::BlPsd, "bl_psd_g2_per_hz", Dim::ONE),
        (Metric::AvgJerk, "avg_jerk_g_per_s", Dim::ONE),
        (Metric::Cost, "cost", Dim::ONE),
    ];

    /// Finds a metric by name.
    pub fn by_name(name: &str) -> Option<(Metric, Dim)> {
        Metric::ALL
            .iter()
            .find(|(_, n, _)| *n == name)
            .map(|(m, _, d)| (*m, *d))
    }

    /// The metric's name.
    pub fn name(self) -> &'static str {
        Metric::ALL
            .iter()
            .find(|(m, _, _)| *m == self)
            .map(|(_, n, _)| *n)
            .unwrap_or("?")
    }
}

/// The kinds of checked expression.
#[derive(Debug, Clone, PartialEq)]
pub enum ExprKind {
    /// A number in SI units.
    Number(f64),
    /// The i-th parameter of the enclosing network or target.
    Param(usize),
    Var(Var),
    Neg(Box<Expr>),
    /// `first op₁ x₁ op₂ x₂ …`, grouped from the left: `((first op₁ x₁) op₂ x₂)`.
    /// One node for a whole chain, so that no pass recurses once per operand.
    Chain(Box<Expr>, Vec<(ArithOp, Expr)>),
    /// `base ^ exponent`; the exponent is dimensionless (an integer constant
    /// when the base has a dimension).
    Pow(Box<Expr>, Box<Expr>),
    Call(Func, Vec<Expr>),
}

/// Values for the variables an expression may use when evaluated.
pub trait Env {
    /// The value of the i-th parameter.
    fn param(&self, _index: usize) -> Option<f64> {
        None
    }
    /// The value of a context variable.
    fn var(&self, _var: &Var) -> Option<f64> {
        None
    }
}

/// The empty environment: only constants evaluate.
pub struct NoEnv;
impl Env for NoEnv {}

impl Expr {
    /// A number with a dimension.
    pub fn number(value: f64, dim: Option<Dim>, span: Span) -> Expr {
        Expr {
            kind: ExprKind::Number(value),
            dim,
            span,
        }
    }

    /// `lhs op rhs` with dimension `dim` at `span`, continuing `lhs` when it
    /// is a chain already (a chain groups from the left, so this is exact).
    pub fn arith(lhs: Expr, op: ArithOp, rhs: Expr, dim: Option<Dim>, span: Span) -> Expr {
        let kind = match lhs.kind {
            ExprKind::Chain(first, mut rest) => {
                rest.push((op, rhs));
                ExprKind::Chain(first, rest)
            }
            kind => ExprKind::Chain(
                Box::new(Expr {
                    kind,
                    dim: lhs.dim,
                    span: lhs.span,
                }),
                vec![(op, rhs)],
            ),
        };
        Expr { kind, dim, span }
    }

    /// Evaluates with the given environment; `None` when a variable is unbound.
    pub fn eval(&self, env: &dyn Env) -> Option<f64> {
        Some(match &self.kind {
            ExprKind::Number(v) => *v,
            ExprKind::Param(i) => env.param(*i)?,
            ExprKind::Var(v) => env.var(v)?,
            ExprKind::Neg(e) => -e.eval(env)?,
            ExprKind::Chain(first, rest) => {
                let mut acc = first.eval(env)?;
                for (op, x) in rest {
                    acc = op.apply(acc, x.eval(env)?);
                }
                acc
            }
            ExprKind::Pow(a, b) => a.eval(env)?.powf(b.eval(env)?),
            ExprKind::Call(f, args) => {
                let a = args.first()?.eval(env)?;
                let b = match args.get(1) {
                    Some(e) => e.eval(env)?,
                    None => 0.0,
                };
                f.apply(a, b)
            }
        })
    }

    /// The value when the expression is a constant.
    pub fn constant(&self) -> Option<f64> {
        self.eval(&NoEnv)
    }

    /// Whether the expression mentions the variable.
    pub fn uses(&self, pred: &dyn Fn(&ExprKind) -> bool) -> bool {
        if pred(&self.kind) {
            return true;
        }
        match &self.kind {
            ExprKind::Neg(e) => e.uses(pred),
            ExprKind::Chain(first, rest) => {
                first.uses(pred) || rest.iter().any(|(_, x)| x.uses(pred))
            }
            ExprKind::Pow(a, b) => a.uses(pred) || b.uses(pred),
            ExprKind::Call(_, args) => args.iter().any(|a| a.uses(pred)),
            _ => false,
        }
    }
}
