//! Symplectic Position Verlet time integration and variable time-step control.
//!
//! Predictor (rates at n): rho^(n+1/2) = rho^n + dt/2 D^n, v^(n+1/2) = v^n + dt/2 (a^n + g),
//! r^(n+1/2) = r^n + dt/2 v^n. Corrector (rates at n+1/2): v^(n+1) = v^n + dt (a^(n+1/2) + g),
//! r^(n+1) = r^n + dt/2 (v^n + v^(n+1)), rho^(n+1) = rho^n (2 - eps)/(2 + eps) with
//! eps = -(D^(n+1/2) / rho^(n+1/2)) dt (Monaghan 2005; Parshikov 2000 for the density form).
//!
//! Time step (Monaghan and Kos 1999, as in DualSPHysics): dt = CFL min(dt_f, dt_cv),
//! dt_f = sqrt(h / max|a|) (a without gravity), dt_cv = h / (max(c0, 10 max|v|) + h max_ab(v_ab.r_ab/(r^2+eta^2))),
//! and never above the viscous limit of Morris, Fox and Zhu (1997), dt_nu = 0.125 h^2 / max nu,
//! over the particles' current (apparent) kinematic viscosities.

use crate::math::Real;

/// Settings of the time-step control.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeStepControl {
    /// Courant number CFL (-), 0.2 by default.
    pub cfl: Real,
    /// The run stops when the force and acoustic time step ([`TimeStepControl::dt_flow`]) falls
    /// under this (s); 0.05 h/c0 by default.
    pub dt_min: Real,
    /// Largest allowed dt (s); infinity by default.
    pub dt_max: Real,
}

/// The largest values that limit the time step, from one force evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepLimits {
    /// Largest |a| over fluid particles, without gravity (m/s^2).
    pub acc_max: Real,
    /// Largest |v| over fluid particles (m/s).
    pub vel_max: Real,
    /// Largest v_ab . r_ab / (r_ab^2 + eta^2) over fluid pairs (1/s).
    pub visc_max: Real,
    /// Largest kinematic viscosity of a fluid particle (m^2/s).
    pub nu_max: Real,
}

/// Coefficient C of the viscous time-step limit dt <= C h^2 / nu_max (Morris et al. 1997).
pub const VISCOUS_DT_COEF: Real = 0.125;

impl StepLimits {
    /// Element-wise maximum of two sets of limits.
    pub fn max(self, o: StepLimits) -> StepLimits {
        StepLimits {
            acc_max: self.acc_max.max(o.acc_max),
            vel_max: self.vel_max.max(o.vel_max),
            visc_max: self.visc_max.max(o.visc_max),
            nu_max: self.nu_max.max(o.nu_max),
        }
    }
}

impl TimeStepControl {
    /// dt (s) from the limits of one evaluation, for smoothing length `h` and sound speed `c0`.
    pub fn dt(&self, lim: StepLimits, h: Real, c0: Real) -> Real {
        self.dt_flow(lim, h, c0)
            .min(viscous_dt(h, lim.nu_max))
            .min(self.dt_max)
    }

    /// The force and acoustic part CFL min(dt_f, dt_cv) (s) alone: what the floor `dt_min` is
    /// checked against, since a run that goes unstable shows there, while a small viscous limit
    /// (a very viscous fluid) is no instability.
    pub fn dt_flow(&self, lim: StepLimits, h: Real, c0: Real) -> Real {
        let dt_f = if lim.acc_max > 0.0 {
            (h / lim.acc_max).sqrt()
        } else {
            Real::INFINITY
        };
        let dt_cv = h / (c0.max(10.0 * lim.vel_max) + h * lim.visc_max);
        self.cfl * dt_f.min(dt_cv)
    }
}

/// The viscous limit C h^2 / nu_max (s), infinite for nu_max = 0.
pub fn viscous_dt(h: Real, nu_max: Real) -> Real {
    if nu_max > 0.0 {
        VISCOUS_DT_COEF * h * h / nu_max
    } else {
        Real::INFINITY
    }
}

/// Symplectic corrector density update: rho^n (2 - eps)/(2 + eps), eps = -(D/rho_half) dt.
#[inline(always)]
pub fn corrector_density(rho_n: Real, rho_half: Real, drho_half: Real, dt: Real) -> Real {
    let eps = -(drho_half / rho_half) * dt;
    rho_n * (2.0 - eps) / (2.0 + eps)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dt_takes_the_smaller_criterion() {
        let c = TimeStepControl {
            cfl: 0.2,
            dt_min: 0.0,
            dt_max: Real::INFINITY,
        };
        let (h, c0) = (0.01, 50.0);
        let still = StepLimits::default();
        assert!((c.dt(still, h, c0) - 0.2 * h / c0).abs() < 1e-15);
        let fast = StepLimits {
            acc_max: 1e6,
            ..still
        };
        assert!((c.dt(fast, h, c0) - 0.2 * (h / 1e6f64).sqrt()).abs() < 1e-15);
        let viscous = StepLimits {
            nu_max: 1.0,
            ..still
        };
        assert!((c.dt(viscous, h, c0) - 0.125 * h * h).abs() < 1e-18);
    }

    /// The exponential-form density update agrees with rho (1 + D/rho dt) to second order.
    #[test]
    fn corrector_density_is_second_order() {
        let (rho, d, dt) = (1000.0, 50.0, 1e-4);
        let r = corrector_density(rho, rho, d, dt);
        let exact = rho * (d / rho * dt).exp();
        assert!((r - exact).abs() < 1e-9);
    }
}
