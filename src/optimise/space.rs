//! Design variables, their bounds and scaling, and linear inequalities.

/// One design variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    pub name: String,
    pub lo: f64,
    pub hi: f64,
    /// Search log10(x) rather than x (needs `0 < lo`).
    pub log: bool,
}

/// `Σ coeffs[i] · x[i] <= bound` in physical values.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearConstraint {
    pub coeffs: Vec<f64>,
    pub bound: f64,
}

impl LinearConstraint {
    /// The scaled residual `(a·x − b) / scale`, positive when violated.
    pub fn residual(&self, x: &[f64]) -> f64 {
        let ax: f64 = self.coeffs.iter().zip(x).map(|(a, x)| a * x).sum();
        let scale = self
            .coeffs
            .iter()
            .zip(x)
            .map(|(a, x)| (a * x).abs())
            .fold(self.bound.abs(), f64::max)
            .max(f64::MIN_POSITIVE);
        (ax - self.bound) / scale
    }
}

/// Relative slack within which a linear constraint counts as satisfied.
pub const LINEAR_TOL: f64 = 1e-12;

/// The search space: variables plus linear inequalities.
#[derive(Debug, Clone, PartialEq)]
pub struct Space {
    pub vars: Vec<Variable>,
    pub linear: Vec<LinearConstraint>,
}

impl Space {
    pub fn new(vars: Vec<Variable>) -> Self {
        Space {
            vars,
            linear: Vec::new(),
        }
    }

    pub fn dim(&self) -> usize {
        self.vars.len()
    }

    /// Physical value of normalised coordinate `u` (0 → lo, 1 → hi).
    pub fn to_physical(&self, u: &[f64]) -> Vec<f64> {
        self.vars
            .iter()
            .zip(u)
            .map(|(v, &u)| {
                if v.log {
                    10f64.powf(v.lo.log10() + u * (v.hi.log10() - v.lo.log10()))
                } else {
                    v.lo + u * (v.hi - v.lo)
                }
            })
            .collect()
    }

    /// Normalised coordinates of physical values.
    pub fn to_unit(&self, x: &[f64]) -> Vec<f64> {
        self.vars
            .iter()
            .zip(x)
            .map(|(v, &x)| {
                if v.log {
                    (x.log10() - v.lo.log10()) / (v.hi.log10() - v.lo.log10())
                } else {
                    (x - v.lo) / (v.hi - v.lo)
                }
            })
            .collect()
    }

    /// Whether a normalised point lies within the bounds and satisfies the
    /// linear inequalities; otherwise the reason.
    pub fn admits(&self, u: &[f64]) -> Result<(), String> {
        for (v, &ui) in self.vars.iter().zip(u) {
            if !(0.0..=1.0).contains(&ui) {
                return Err(format!("`{}` outside its bounds", v.name));
            }
        }
        let x = self.to_physical(u);
        for (i, c) in self.linear.iter().enumerate() {
            if c.residual(&x) > LINEAR_TOL {
                return Err(format!("linear constraint {} violated", i + 1));
            }
        }
        Ok(())
    }

    /// Outward normals (in normalised coordinates) of the linear constraints
    /// active within `eps` at `u`, each of unit length.
    pub fn active_normals(&self, u: &[f64], eps: f64) -> Vec<Vec<f64>> {
        let x = self.to_physical(u);
        let mut normals = Vec::new();
        for c in &self.linear {
            // Gradient of a·x(u) with respect to u, then a step of eps along
            // it decides activity.
            let grad: Vec<f64> = self
                .vars
                .iter()
                .zip(&c.coeffs)
                .zip(&x)
                .map(|((v, a), x)| {
                    let dxdu = if v.log {
                        x * std::f64::consts::LN_10 * (v.hi.log10() - v.lo.log10())
                    } else {
                        v.hi - v.lo
                    };
                    a * dxdu
                })
                .collect();
            let norm = grad.iter().map(|g| g * g).sum::<f64>().sqrt();
            if norm == 0.0 {
                continue;
            }
            let probe: Vec<f64> = u
                .iter()
                .zip(&grad)
                .map(|(u, g)| u + eps * g / norm)
                .collect();
            if c.residual(&self.to_physical(&probe)) > LINEAR_TOL {
                normals.push(grad.iter().map(|g| g / norm).collect());
            }
        }
        normals
    }
}
