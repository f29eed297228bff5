//! Axis ticks in engineering units: a physical quantity and the range of its
//! SI values → the display unit (SI prefix chosen from the range: kN, mm, g,
//! …), the factor from SI to that unit, and tick positions with labels.
//!
//! Invariant: a tick label has at most [`MAX_SIG_DIGITS`] significant digits
//! when the range spans more than a thousandth of its magnitude, since ticks
//! are multiples of a 1–2–5 step chosen for 3 to 9 ticks.

/// Standard gravity, m/s² (the sim text reports accelerations in g).
pub const G0: f64 = 9.80665;

/// The most significant digits a tick label carries.
pub const MAX_SIG_DIGITS: usize = 4;

/// What an axis measures, in SI units in the data.
#[derive(Debug, Clone, PartialEq)]
pub enum Quantity {
    /// Seconds.
    Time,
    /// Newtons, shown in N, kN or MN.
    Force,
    /// Metres, shown in mm below 1 m, else m.
    Length,
    /// m/s², shown in g.
    Acceleration,
    /// Hertz.
    Frequency,
    /// Decibels of an admittance, re 1 N·s/m.
    AdmittanceDb,
    /// Degrees.
    PhaseDeg,
    /// A ratio shown in per cent (a stroke efficiency of 0.8 → 80 %).
    Percent,
    /// A dimensionless number.
    Dimensionless,
    /// Anything else: the SI unit as lgnc spells it (`N*s^2/m^2`), prefixed
    /// with k or M by magnitude when it starts with N.
    Si(String),
}

/// The unit an axis shows and the factor from SI values to it.
#[derive(Debug, Clone, PartialEq)]
pub struct Display {
    pub unit: String,
    pub factor: f64,
}

/// The display unit of `q` for SI values of magnitude up to `max_abs`.
pub fn display(q: &Quantity, max_abs: f64) -> Display {
    let d = |unit: &str, factor: f64| Display {
        unit: unit.to_string(),
        factor,
    };
    match q {
        Quantity::Time => d("s", 1.0),
        Quantity::Force => newtons("N", max_abs),
        Quantity::Length if max_abs < 1.0 => d("mm", 1e3),
        Quantity::Length => d("m", 1.0),
        Quantity::Acceleration => d("g", 1.0 / G0),
        Quantity::Frequency => d("Hz", 1.0),
        Quantity::AdmittanceDb => d("dB re 1 N·s/m", 1.0),
        Quantity::PhaseDeg => d("deg", 1.0),
        Quantity::Percent => d("%", 100.0),
        Quantity::Dimensionless => d("dimensionless", 1.0),
        Quantity::Si(u) if u.starts_with('N') => newtons(&pretty_unit(u), max_abs),
        Quantity::Si(u) => d(&pretty_unit(u), 1.0),
    }
}

/// `unit` (starting with N) prefixed with k from 1000 and M from 10⁷, so that
/// values keep at most four digits before the point.
fn newtons(unit: &str, max_abs: f64) -> Display {
    let (prefix, factor) = if max_abs >= 1e7 {
        ("M", 1e-6)
    } else if max_abs >= 1e3 {
        ("k", 1e-3)
    } else {
        ("", 1.0)
    };
    Display {
        unit: format!("{prefix}{unit}"),
        factor,
    }
}

/// `N*s^2/m^2` → `N·s²/m²`.
pub fn pretty_unit(u: &str) -> String {
    u.replace('*', "·")
        .replace("^2", "²")
        .replace("^3", "³")
        .replace("^-1", "⁻¹")
}

/// The quantity of a channel or series named like `mlg.strut_force_n`.
pub fn quantity_of_channel(name: &str) -> Quantity {
    if name.ends_with("_m_s2") {
        Quantity::Acceleration
    } else if name.ends_with("_n") {
        Quantity::Force
    } else if name.ends_with("_m") {
        Quantity::Length
    } else if name.ends_with("_s") {
        Quantity::Time
    } else {
        Quantity::Dimensionless
    }
}

/// The smallest 1–2–5 step of at least an eighth of `span`: 3 to 9 ticks.
pub fn nice_step(span: f64) -> f64 {
    let span = if span > 0.0 && span.is_finite() {
        span
    } else {
        1.0
    };
    let raw = span / 8.0;
    let p = 10f64.powf(raw.log10().floor());
    [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * p)
        .find(|s| *s >= raw * 0.999)
        .unwrap_or(10.0 * p)
}

/// Multiples of `step` inside `[lo, hi]`.
pub fn multiples(lo: f64, hi: f64, step: f64) -> Vec<f64> {
    let a = (lo / step - 1e-9).ceil() as i64;
    let b = (hi / step + 1e-9).floor() as i64;
    (a..=b).map(|k| k as f64 * step).collect()
}

/// A tick value as text with the decimals its `step` needs, `−0` as `0`.
pub fn label(v: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        return format!("{:.decimals$}", 0.0);
    }
    s
}

/// Ticks over the display range `[lo, hi]`: (position, label).
pub fn ticks(lo: f64, hi: f64) -> Vec<(f64, String)> {
    let step = nice_step(hi - lo);
    multiples(lo, hi, step)
        .into_iter()
        .map(|v| (v, label(v, step)))
        .collect()
}

/// Significant digits of a number written in decimal (`0.0250` → 3, `1200` → 2).
pub fn significant_digits(s: &str) -> Option<usize> {
    let t = s.trim().trim_start_matches(['-', '−', '+']);
    if t.contains(['e', 'E']) {
        return None;
    }
    t.parse::<f64>().ok()?;
    let digits: String = t.chars().filter(|c| c.is_ascii_digit()).collect();
    let trimmed = digits.trim_start_matches('0');
    if trimmed.is_empty() {
        return Some(1);
    }
    let n = if t.contains('.') {
        trimmed.len()
    } else {
        trimmed.trim_end_matches('0').len()
    };
    Some(n.max(1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forces_take_kilonewtons_and_strokes_millimetres() {
        assert_eq!(display(&Quantity::Force, 5.0e5).unit, "kN");
        assert_eq!(display(&Quantity::Force, 2.0e6).unit, "kN");
        assert_eq!(display(&Quantity::Force, 2.0e7).unit, "MN");
        assert_eq!(display(&Quantity::Length, 0.4).unit, "mm");
        assert_eq!(display(&Quantity::Length, 30.0).unit, "m");
        let g = display(&Quantity::Acceleration, 20.0);
        assert!((g.factor * G0 - 1.0).abs() < 1e-15);
        assert_eq!(
            display(&Quantity::Si("N*s^2/m^2".into()), 3e4).unit,
            "kN·s²/m²"
        );
    }

    #[test]
    fn ticks_have_at_most_four_significant_digits() {
        for (lo, hi) in [
            (0.0, 500.0),
            (-3.2, 7.9),
            (0.0, 0.0371),
            (12.0, 48.5),
            (-1.0e-3, 0.0),
            (3.1, 4.4),
        ] {
            let t = ticks(lo, hi);
            assert!((3..=9).contains(&t.len()), "{lo}..{hi}: {t:?}");
            for (v, s) in &t {
                assert!(*v >= lo - 1e-12 && *v <= hi + 1e-12);
                let n = significant_digits(s).expect("a number");
                assert!(n <= MAX_SIG_DIGITS, "{s}");
                let parsed: f64 = s.parse().expect("parses");
                assert!((parsed - v).abs() <= 1e-9 * (1.0 + v.abs()), "{s} ≠ {v}");
            }
        }
    }

    #[test]
    fn significant_digits_count_as_written() {
        assert_eq!(significant_digits("500000.0"), Some(7));
        assert_eq!(significant_digits("0.025"), Some(2));
        assert_eq!(significant_digits("1200"), Some(2));
        assert_eq!(significant_digits("-0"), Some(1));
        assert_eq!(significant_digits("1.250e3"), None);
    }
}
