//! Ground statics: the weight and CG of a rigid aircraft resting level on
//! its gears → each gear's vertical ground reaction, with the reactions
//! summing to the weight and no moment about the CG.
//!
//! Three gears not in one line (nose and two mains) make the problem
//! statically determinate: force balance and the pitch and roll moment
//! balances about the CG fix the three reactions. With more gears, or gears
//! in one line (where an equation drops out), lgnc takes the minimum-norm
//! solution R_i = λ0 + λ1 (x_i − x_cg) + λ2 (y_i − y_cg): the reactions
//! of equally stiff gears under a rigid airframe, which shares a symmetric
//! pair equally.

/// Why the aircraft cannot rest on its gears.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum StaticsError {
    #[error("the aircraft has no gear to rest on")]
    NoGears,
    /// No set of vertical reactions balances the weight about the CG (the
    /// gears stand in one line that misses the CG).
    #[error("no vertical gear reactions balance the weight about the CG: the gears stand in one line that misses it")]
    Unbalanced,
}

/// The vertical reactions (N, upwards) at the ground contacts `contacts_m`
/// ((x, y) in aircraft axes, one per gear) of an aircraft of weight
/// `weight_n` with its CG at `cg_m` ((x, y)).
pub fn ground_reactions(
    weight_n: f64,
    cg_m: [f64; 2],
    contacts_m: &[[f64; 2]],
) -> Result<Vec<f64>, StaticsError> {
    let n = contacts_m.len();
    if n == 0 {
        return Err(StaticsError::NoGears);
    }
    // The rows of the balance A R = b: ΣR = W, ΣR dx = 0, ΣR dy = 0, the
    // lever arms scaled by the gears' extent so that the rows compare.
    let scale = contacts_m
        .iter()
        .flat_map(|c| [(c[0] - cg_m[0]).abs(), (c[1] - cg_m[1]).abs()])
        .fold(0.0f64, f64::max)
        .max(1e-12);
    let rows: [Vec<f64>; 3] = [
        vec![1.0; n],
        contacts_m
            .iter()
            .map(|c| (c[0] - cg_m[0]) / scale)
            .collect(),
        contacts_m
            .iter()
            .map(|c| (c[1] - cg_m[1]) / scale)
            .collect(),
    ];
    let b = [weight_n, 0.0, 0.0];
    let dot = |a: &[f64], c: &[f64]| a.iter().zip(c).map(|(x, y)| x * y).sum::<f64>();
    // Modified Gram–Schmidt on the rows: R = Σ c_j q_j lies in their span
    // (the minimum-norm solution), and row j reads b_j = Σ_m t_jm c_m.
    let mut q: Vec<Vec<f64>> = Vec::new();
    let mut c: Vec<f64> = Vec::new();
    for (row, bj) in rows.iter().zip(b) {
        let mut r = row.clone();
        let mut known = 0.0;
        for (qm, cm) in q.iter().zip(&c) {
            let t = dot(&r, qm);
            known += t * cm;
            for (ri, qi) in r.iter_mut().zip(qm) {
                *ri -= t * qi;
            }
        }
        let norm = dot(&r, &r).sqrt();
        let size = dot(row, row).sqrt();
        if norm <= 1e-9 * size.max(1.0) {
            // A dependent row: the others must already satisfy it.
            if (bj - known).abs() > 1e-9 * weight_n.abs().max(1.0) {
                return Err(StaticsError::Unbalanced);
            }
            continue;
        }
        for ri in r.iter_mut() {
            *ri /= norm;
        }
        c.push((bj - known) / norm);
        q.push(r);
    }
    let mut out = vec![0.0; n];
    for (qm, cm) in q.iter().zip(&c) {
        for (o, qi) in out.iter_mut().zip(qm) {
            *o += cm * qi;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ΣR − W and the pitch and roll moments about the CG.
    fn balance(w: f64, cg: [f64; 2], at: &[[f64; 2]], r: &[f64]) -> [f64; 3] {
        let mut out = [-w, 0.0, 0.0];
        for (p, ri) in at.iter().zip(r) {
            out[0] += ri;
            out[1] += ri * (p[0] - cg[0]);
            out[2] += ri * (p[1] - cg[1]);
        }
        out
    }

    #[test]
    fn three_point_reactions_balance_and_match_the_lever_rule() {
        // The A220's nose gear and main pair (Table 3.2), CG at x = 17.81 m.
        let w = 58_740.0 * 9.81;
        let cg = [17.81, 0.0];
        let at = [[3.5, 0.0], [18.74, 3.365], [18.74, -3.365]];
        let r = ground_reactions(w, cg, &at).expect("determinate");
        let [f, mx, my] = balance(w, cg, &at, &r);
        assert!(f.abs() < 1e-9 * w, "{f}");
        assert!(mx.abs() < 1e-9 * w * 15.0 && my.abs() < 1e-9 * w * 3.4);
        // Lever rule: the nose carries W (x_main − x_cg)/(x_main − x_nose).
        let nose = w * (18.74 - 17.81) / (18.74 - 3.5);
        assert!((r[0] - nose).abs() < 1e-9 * w, "{} vs {nose}", r[0]);
        assert!((r[1] - r[2]).abs() < 1e-9 * w, "the mains share equally");
    }

    #[test]
    fn asymmetric_cg_loads_the_nearer_main_more() {
        let (w, cg) = (1.0e5, [10.0, 0.4]);
        let at = [[2.0, 0.0], [12.0, 3.0], [12.0, -3.0]];
        let r = ground_reactions(w, cg, &at).expect("determinate");
        let [f, mx, my] = balance(w, cg, &at, &r);
        assert!(f.abs() < 1e-9 * w && mx.abs() < 1e-8 * w && my.abs() < 1e-8 * w);
        assert!(r[1] > r[2] && r[2] > 0.0, "{r:?}");
    }

    #[test]
    fn indeterminate_layouts_take_the_minimum_norm_reactions() {
        // Four gears at the corners of a rectangle centred on the CG: equal shares.
        let w = 4.0e4;
        let at = [[-1.0, -2.0], [-1.0, 2.0], [1.0, -2.0], [1.0, 2.0]];
        let r = ground_reactions(w, [0.0, 0.0], &at).expect("balanced");
        assert!(r.iter().all(|ri| (ri - w / 4.0).abs() < 1e-9 * w), "{r:?}");
        // A bicycle on the centre line: the roll equation drops out.
        let at = [[0.0, 0.0], [10.0, 0.0]];
        let r = ground_reactions(w, [8.0, 0.0], &at).expect("balanced");
        assert!((r[0] - 0.2 * w).abs() < 1e-9 * w && (r[1] - 0.8 * w).abs() < 1e-9 * w);
    }

    #[test]
    fn gears_in_a_line_off_the_cg_cannot_balance() {
        let at = [[0.0, 0.0], [10.0, 0.0]];
        assert_eq!(
            ground_reactions(1e4, [5.0, 1.0], &at),
            Err(StaticsError::Unbalanced)
        );
        assert_eq!(
            ground_reactions(1e4, [5.0, 0.0], &[]),
            Err(StaticsError::NoGears)
        );
    }
}
