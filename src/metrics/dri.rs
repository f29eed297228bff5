//! Seat acceleration (m/s², upward positive) → Dynamic Response Index.
//!
//! The spine is the SDOF of thesis Eq. 2.9–2.23 (MIL-DTL-9479E lineage):
//! δ̈ + 2ζω_n δ̇ + ω_n² δ = a(t), δ(0) = δ̇(0) = 0, with δ the spinal
//! compression (positive in compression, i.e. δ = −δ_thesis) and
//! DRI = ω_n² · max δ / g. The input is taken as piecewise linear between
//! samples and each step is integrated exactly (free response plus the
//! particular solution of a ramp), so the only error is the sampling of a(t);
//! the maximum is located inside the step where δ̇ changes sign.

use super::G_M_S2;

/// Natural frequency of the spine model, rad/s (thesis §2.2.2).
pub const OMEGA_N_RAD_S: f64 = 52.9;
/// Damping ratio of the spine model (thesis §2.2.2).
pub const ZETA: f64 = 0.224;

/// The two extremes of the spinal response.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dri {
    /// ω_n² · max δ / g: the DRI (compression), ≥ 0.
    pub compression: f64,
    /// ω_n² · max(−δ) / g: the rebound (tension) value, ≥ 0.
    pub tension: f64,
}

/// Exact one-step propagator of the SDOF for a ramp input.
struct Sdof {
    sigma: f64,
    omega_d: f64,
    w2: f64,
}

impl Sdof {
    fn new() -> Self {
        let w = OMEGA_N_RAD_S;
        Sdof {
            sigma: ZETA * w,
            omega_d: w * (1.0 - ZETA * ZETA).sqrt(),
            w2: w * w,
        }
    }

    /// The free-response transition matrix Φ(τ) = e^{Aτ}.
    fn transition(&self, tau: f64) -> [[f64; 2]; 2] {
        let (s, c) = (self.omega_d * tau).sin_cos();
        let decay = (-self.sigma * tau).exp();
        let r = self.sigma / self.omega_d;
        [
            [decay * (c + r * s), decay * s / self.omega_d],
            [-decay * self.w2 / self.omega_d * s, decay * (c - r * s)],
        ]
    }

    /// State (δ, δ̇) after time `tau` from `x0` under a(t) = a0 + slope·t, with `phi` = Φ(tau).
    fn advance_with(
        &self,
        phi: &[[f64; 2]; 2],
        x0: [f64; 2],
        a0: f64,
        slope: f64,
        tau: f64,
    ) -> [f64; 2] {
        // Particular solution δ_p = p0 + p1 t of δ̈ + 2σδ̇ + ω²δ = a0 + slope·t.
        let p1 = slope / self.w2;
        let p0 = (a0 - 2.0 * self.sigma * p1) / self.w2;
        let e0 = [x0[0] - p0, x0[1] - p1];
        [
            phi[0][0] * e0[0] + phi[0][1] * e0[1] + p0 + p1 * tau,
            phi[1][0] * e0[0] + phi[1][1] * e0[1] + p1,
        ]
    }

    /// State (δ, δ̇) after time `tau` from `x0` under a(t) = a0 + slope·t.
    fn advance(&self, x0: [f64; 2], a0: f64, slope: f64, tau: f64) -> [f64; 2] {
        self.advance_with(&self.transition(tau), x0, a0, slope, tau)
    }

    /// δ at the zero of δ̇ inside a step from `x0` to `x1` whose velocities have opposite signs.
    ///
    /// Newton on δ̇(τ) = 0 from the linear guess; δ at an extreme is quadratic
    /// in the error of τ, so a few iterations reach rounding.
    fn extreme_in_step(&self, x0: [f64; 2], x1: [f64; 2], a0: f64, slope: f64, h: f64) -> f64 {
        let mut tau = h * x0[1] / (x0[1] - x1[1]);
        for _ in 0..4 {
            let x = self.advance(x0, a0, slope, tau);
            let acc = a0 + slope * tau - 2.0 * self.sigma * x[1] - self.w2 * x[0];
            if acc == 0.0 {
                break;
            }
            tau = (tau - x[1] / acc).clamp(0.0, h);
        }
        self.advance(x0, a0, slope, tau)[0]
    }
}

/// Spinal compression δ (m) at each sample of `a_m_s2` sampled at `fs_hz`.
pub fn spinal_compression_m(a_m_s2: &[f64], fs_hz: f64) -> Vec<f64> {
    let sdof = Sdof::new();
    let h = 1.0 / fs_hz;
    let mut x = [0.0, 0.0];
    let phi = sdof.transition(h);
    let mut out = Vec::with_capacity(a_m_s2.len());
    if let Some(&a0) = a_m_s2.first() {
        out.push(0.0);
        let mut prev = a0;
        for &a in &a_m_s2[1..] {
            x = sdof.advance_with(&phi, x, prev, (a - prev) * fs_hz, h);
            out.push(x[0]);
            prev = a;
        }
    }
    out
}

/// The DRI of a seat acceleration record (m/s², upward positive, finite samples).
pub fn dri(a_m_s2: &[f64], fs_hz: f64) -> Dri {
    let sdof = Sdof::new();
    let h = 1.0 / fs_hz;
    // δ(0) = 0 belongs to the trajectory, so both extremes start there.
    let (mut max_d, mut min_d) = (0.0_f64, 0.0_f64);
    let phi = sdof.transition(h);
    let mut x = [0.0, 0.0];
    for pair in a_m_s2.windows(2) {
        let (a0, slope) = (pair[0], (pair[1] - pair[0]) * fs_hz);
        let next = sdof.advance_with(&phi, x, a0, slope, h);
        if x[1] > 0.0 && next[1] <= 0.0 {
            max_d = max_d.max(sdof.extreme_in_step(x, next, a0, slope, h));
        } else if x[1] < 0.0 && next[1] >= 0.0 {
            min_d = min_d.min(sdof.extreme_in_step(x, next, a0, slope, h));
        }
        max_d = max_d.max(next[0]);
        min_d = min_d.min(next[0]);
        x = next;
    }
    let scale = sdof.w2 / G_M_S2;
    Dri {
        compression: scale * max_d,
        tension: -scale * min_d,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sustained_acceleration_gives_static_compression() {
        // A long constant a settles at δ = a/ω², so the sampled δ ends there.
        let a = vec![3.0; 20_000];
        let d = spinal_compression_m(&a, 1000.0);
        let last = *d.last().expect("non-empty");
        assert!((last - 3.0 / (OMEGA_N_RAD_S * OMEGA_N_RAD_S)).abs() < 1e-12);
    }

    #[test]
    fn ramp_step_matches_the_particular_solution() {
        // Under a(t) = t the state after one long step equals the same time in many steps.
        let sdof = Sdof::new();
        let one = sdof.advance([0.0, 0.0], 0.0, 1.0, 0.2);
        let mut x = [0.0, 0.0];
        for i in 0..200 {
            x = sdof.advance(x, i as f64 * 1e-3, 1.0, 1e-3);
        }
        assert!((one[0] - x[0]).abs() < 1e-15 && (one[1] - x[1]).abs() < 1e-13);
    }

    #[test]
    fn empty_and_single_sample_records_have_zero_dri() {
        assert_eq!(dri(&[], 1000.0).compression, 0.0);
        assert_eq!(dri(&[5.0], 1000.0).compression, 0.0);
        assert_eq!(spinal_compression_m(&[5.0], 1000.0), vec![0.0]);
    }
}
