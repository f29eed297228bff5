//! Full-factorial grids (design of experiments).

use super::Space;

/// `points` normalised coordinates evenly spread over [0, 1] (log-even for
/// `log` variables, since normalisation is logarithmic for them).
pub fn grid_axis(points: usize) -> Vec<f64> {
    match points {
        0 => Vec::new(),
        1 => vec![0.5],
        n => (0..n).map(|i| i as f64 / (n - 1) as f64).collect(),
    }
}

/// Every combination of the axes, the last variable varying fastest.
pub fn full_factorial(space: &Space, points: &[usize]) -> Vec<Vec<f64>> {
    let axes: Vec<Vec<f64>> = points.iter().map(|&p| grid_axis(p)).collect();
    let mut out = vec![Vec::with_capacity(space.dim())];
    for axis in &axes {
        out = out
            .into_iter()
            .flat_map(|prefix| {
                axis.iter().map(move |&v| {
                    let mut p = prefix.clone();
                    p.push(v);
                    p
                })
            })
            .collect();
    }
    out
}
