//! Complex nodal analysis of a two-terminal network at one frequency: node
//! admittances, levers and the terminals → the driving-point admittance
//! Q = F/V. Shared by the flattened graph ([`super::graph::Graph`], a check
//! of the rational admittance and the SPICE scale) and by synthesis's
//! verification and polish (`synth`'s bridge sections). Invariant: the
//! caller has tied every node to the reference (a node no element reaches
//! makes the equations singular); `None` for singular equations or a
//! result that is not finite.

use crate::algebra::C64;

/// A network's node equations at one complex frequency.
#[derive(Debug, Clone, Default)]
pub struct Nodal<'a> {
    /// Number of nodes, the reference included.
    pub nodes: usize,
    /// The reference node (the second terminal).
    pub reference: usize,
    /// The node the unit force enters (the first terminal).
    pub input: usize,
    /// Branches: (node, node, admittance at the frequency).
    pub branches: Vec<(usize, usize, C64)>,
    /// Ideal levers of ratio r: (r, [primary +, primary −, secondary +,
    /// secondary −]); the lever's force f goes through the primary pair and
    /// −r f through the secondary, and its velocities obey v_p = r v_s.
    pub levers: &'a [(f64, [usize; 4])],
}

impl Nodal<'_> {
    /// The admittance seen at the terminals: a unit force in, 1 / velocity.
    pub fn admittance(&self) -> Option<C64> {
        let index =
            |i: usize| (i != self.reference).then_some(if i < self.reference { i } else { i - 1 });
        let n = self.nodes.checked_sub(1)?;
        let size = n + self.levers.len();
        let zero = C64::new(0.0, 0.0);
        // The augmented matrix [A | b].
        let mut a = vec![vec![zero; size + 1]; size];
        for &(i, j, y) in &self.branches {
            let (i, j) = (index(i), index(j));
            if let Some(i) = i {
                a[i][i] += y;
            }
            if let Some(j) = j {
                a[j][j] += y;
            }
            if let (Some(i), Some(j)) = (i, j) {
                a[i][j] -= y;
                a[j][i] -= y;
            }
        }
        for (k, &(r, [p0, p1, s0, s1])) in self.levers.iter().enumerate() {
            let row = n + k;
            for (node, c) in [(p0, 1.0), (p1, -1.0), (s0, -r), (s1, r)] {
                if let Some(i) = index(node) {
                    a[i][row] += C64::new(c, 0.0);
                    a[row][i] += C64::new(c, 0.0);
                }
            }
        }
        let input = index(self.input)?;
        a[input][size] = C64::new(1.0, 0.0);
        let x = solve(a)?;
        let q = C64::new(1.0, 0.0) / x[input];
        q.is_finite().then_some(q)
    }
}

/// Gaussian elimination with partial pivoting on an augmented matrix.
fn solve(mut a: Vec<Vec<C64>>) -> Option<Vec<C64>> {
    let n = a.len();
    for c in 0..n {
        let p = (c..n).max_by(|&i, &j| a[i][c].norm().total_cmp(&a[j][c].norm()))?;
        a.swap(c, p);
        let d = a[c][c];
        if d.norm() == 0.0 || !d.is_finite() {
            return None;
        }
        let (top, rest) = a.split_at_mut(c + 1);
        let pivot = &top[c];
        for row in rest {
            let f = row[c] / d;
            if f.norm() == 0.0 {
                continue;
            }
            for (x, p) in row[c..].iter_mut().zip(&pivot[c..]) {
                *x -= f * p;
            }
        }
    }
    let mut x = vec![C64::new(0.0, 0.0); n];
    for i in (0..n).rev() {
        let mut s = a[i][n];
        for k in i + 1..n {
            s -= a[i][k] * x[k];
        }
        x[i] = s / a[i][i];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}
