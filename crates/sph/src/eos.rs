//! Equation of state: Tait (Batchelor 1967; Monaghan 1994), one per fluid phase.
//!
//! P = B [(rho/rho0)^gamma - 1], B = c0^2 rho0 / gamma.

use crate::math::Real;
use crate::rheology::Rheology;

/// A fluid phase: its name, equation of state and rheology.
#[derive(Clone, Debug, PartialEq)]
pub struct Phase {
    /// Name, e.g. "water".
    pub name: String,
    /// Equation of state.
    pub eos: Tait,
    /// Viscosity law of the laminar viscous term.
    pub rheology: Rheology,
}

impl Phase {
    /// Kinematic viscosity (m^2/s) at rest (zero shear), the value particles start with.
    pub fn nu_at_rest(&self) -> Real {
        self.rheology.nu(0.0, self.eos.rho0)
    }
}

/// Tait equation of state of one phase.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tait {
    /// Reference density rho0 (kg/m^3).
    pub rho0: Real,
    /// Polytropic index gamma (-), 7 for water.
    pub gamma: Real,
    /// Stiffness B = c0^2 rho0 / gamma (Pa).
    pub b: Real,
    /// Reference speed of sound c0 (m/s).
    pub c0: Real,
}

impl Tait {
    /// The equation of state for reference density `rho0` (kg/m^3), sound speed `c0` (m/s) and
    /// index `gamma`.
    pub fn new(rho0: Real, c0: Real, gamma: Real) -> Self {
        Tait {
            rho0,
            gamma,
            b: c0 * c0 * rho0 / gamma,
            c0,
        }
    }

    /// Pressure (Pa) at density `rho` (kg/m^3).
    #[inline(always)]
    pub fn pressure(&self, rho: Real) -> Real {
        let x = rho / self.rho0;
        let p = if self.gamma == 7.0 {
            let x2 = x * x;
            x2 * x2 * x2 * x
        } else {
            x.powf(self.gamma)
        };
        self.b * (p - 1.0)
    }

    /// Density (kg/m^3) that gives pressure `p` (Pa): the inverse of [`Tait::pressure`].
    pub fn density(&self, p: Real) -> Real {
        self.rho0 * (1.0 + p / self.b).max(0.0).powf(1.0 / self.gamma)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// numerics.md: depth 1.996 m, coefsound 20 gives c0 = 88.50 m/s and B = 1.1189e6 Pa.
    #[test]
    fn stiffness_matches_reference() {
        let c0 = 20.0 * (9.81f64 * 1.996).sqrt();
        let e = Tait::new(1000.0, c0, 7.0);
        assert!((c0 - 88.50).abs() < 0.01);
        assert!((e.b - 1.1189e6).abs() / 1.1189e6 < 1e-4);
    }

    #[test]
    fn pressure_and_density_are_inverse() {
        let e = Tait::new(1000.0, 50.0, 7.0);
        assert_eq!(e.pressure(1000.0), 0.0);
        for p in [-1e4, 0.0, 1e3, 1e5] {
            let rho = e.density(p);
            assert!((e.pressure(rho) - p).abs() < 1e-6 * e.b);
        }
        let rho = e.density(1000.0 * 9.81 * 1.0);
        assert!((e.pressure(rho) - 9810.0).abs() < 1e-6);
    }
}
