//! The MSC Adams aircraft basic tyre (AIR_BASIC / TYR1500) on a flat road:
//! contact state → vertical and longitudinal force and wheel torque.
//!
//! MSC's own equations are not public; this follows the thesis (Section
//! 3.8.2, Eq. 3.27, 3.28, 3.33, 3.34) and the public Adams-Fiala
//! re-implementation in Project Chrono, as collected in
//! `tests/reference/metrics-tyre-oleo.md` §5. lgnc's choices where the
//! documentation is silent are in [`TyreOptions`] and `docs/simulator.md`.

use crate::adams::Tyre;

/// Settings where the Adams documentation is not public (lgnc's choices).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TyreOptions {
    /// Spin rate (rad/s) that smooths the sign of ω in the rolling-resistance
    /// moment: M = C_rr Fz R_e tanh(ω/ω_ε).
    pub rr_smoothing_rad_s: f64,
    /// Road friction coefficient, multiplying UMAX and UMIN.
    pub road_mu: f64,
    /// Penetration (m) over which the vertical damping ramps in linearly,
    /// so that the force does not jump by c·ż at touchdown.
    pub damping_ramp_m: f64,
}

impl Default for TyreOptions {
    fn default() -> Self {
        TyreOptions {
            rr_smoothing_rad_s: 1.0,
            road_mu: 1.0,
            damping_ramp_m: 1e-3,
        }
    }
}

/// What the tyre sees at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Height of the wheel centre above the road (m).
    pub height_m: f64,
    /// Rate of that height (m/s).
    pub height_rate_m_s: f64,
    /// Forward speed of the wheel centre along the road (m/s).
    pub forward_m_s: f64,
    /// Wheel spin (rad/s), positive when rolling forward.
    pub spin_rad_s: f64,
    /// Lagged longitudinal slip κ (SAE: (ωR_e − V)/|V|, −1 for a locked wheel).
    pub slip: f64,
}

/// Forces of the tyre on the wheel.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TyreForces {
    /// Penetration δ (m, ≥ 0 in contact).
    pub penetration_m: f64,
    /// Vertical force (N, up, ≥ 0).
    pub fz_n: f64,
    /// Longitudinal force along the forward direction (N; negative is drag).
    pub fx_n: f64,
    /// Effective rolling radius R_e = R0 − RR_DEFL_FACTOR δ (m).
    pub rolling_radius_m: f64,
    /// Rolling-resistance moment opposing spin (N·m).
    pub rr_moment_n_m: f64,
    /// dκ/dt of the first-order slip lag.
    pub slip_rate: f64,
    /// Friction coefficient in use.
    pub mu: f64,
}

/// Evaluates the tyre.
pub fn forces(t: &Tyre, o: &TyreOptions, c: &Contact) -> TyreForces {
    let pen = t.unloaded_radius_m - c.height_m;
    let re = t.unloaded_radius_m - t.rr_defl_factor * pen.max(0.0);
    // First-order lag on slip (relaxation length L): L κ̇ + |V| κ = ωR_e − V.
    let v = c.forward_m_s;
    let slip_rate = if t.relaxation_length_m > 0.0 {
        (c.spin_rad_s * re - v - v.abs() * c.slip) / t.relaxation_length_m
    } else {
        0.0
    };
    let mu = o.road_mu * (t.umax - (t.umax - t.umin) * c.slip.abs().min(1.0));
    if pen <= 0.0 {
        return TyreForces {
            penetration_m: pen,
            rolling_radius_m: re,
            slip_rate,
            mu,
            ..Default::default()
        };
    }
    let ramp = if o.damping_ramp_m > 0.0 {
        (pen / o.damping_ramp_m).min(1.0)
    } else {
        1.0
    };
    let fz = (t.vertical_force_n(pen) - ramp * t.vertical_damping_n_s_per_m * c.height_rate_m_s)
        .max(0.0);
    let fx = longitudinal(fz, mu, t.cslip_n, c.slip);
    let rr = t.rolling_resistance * fz * re * (c.spin_rad_s / o.rr_smoothing_rad_s).tanh();
    TyreForces {
        penetration_m: pen,
        fz_n: fz,
        fx_n: fx,
        rolling_radius_m: re,
        rr_moment_n_m: rr,
        slip_rate,
        mu,
    }
}

/// Eq. 3.33–3.34 (Fiala): linear in κ up to S_crit = μFz/(2C), then
/// saturating towards μFz; C¹ at S_crit.
pub fn longitudinal(fz: f64, mu: f64, cslip: f64, kappa: f64) -> f64 {
    if fz <= 0.0 || cslip <= 0.0 {
        return 0.0;
    }
    let mfz = mu * fz;
    let crit = mfz / (2.0 * cslip);
    if kappa.abs() < crit {
        cslip * kappa
    } else {
        kappa.signum() * (mfz - mfz * mfz / (4.0 * kappa.abs() * cslip))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fiala_curve_oracle() {
        // metrics-tyre-oleo.md §5.2: with C = 0.6 Fz and μ = 0.8 − 0.6 S, the
        // linear branch ends at S = 0.4444 (Fx/Fz = 0.2667), the peak is
        // 0.3056 at S ≈ 0.596 and a locked wheel gives 0.1833.
        let fz = 1e5;
        let ratio = |s: f64| {
            let mu = 0.8 - 0.6 * s;
            -longitudinal(fz, mu, 0.6 * fz, -s) / fz
        };
        assert!((ratio(1.0) - 0.1833).abs() < 1e-4);
        assert!((ratio(4.0 / 9.0) - 0.2667).abs() < 1e-4);
        let peak = (1..1000)
            .map(|i| ratio(i as f64 / 1000.0))
            .fold(0.0, f64::max);
        assert!((peak - 0.3056).abs() < 1e-4, "{peak}");
    }
}
