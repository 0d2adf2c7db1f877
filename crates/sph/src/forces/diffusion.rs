//! Density diffusion (delta-SPH) in the continuity equation.
//!
//! Molteni and Colagrossi (2009): D_a += 2 delta h c0 sum_b V_b (rho_a - rho_b) (r_ab . grad_a W_ab)/(r_ab^2 + eta^2).
//! Fourtakas et al. (2019) remove the hydrostatic part: (rho_b - rho_a) is replaced by
//! (rho_b - rho_a) - rho_H_ab, rho_H_ab = rho0 [(1 + rho0 g z_ab / B)^(1/gamma) - 1], z_ab = z_a - z_b,
//! so that a fluid at hydrostatic rest is not diffused. Applied between fluid particles of one phase.

use crate::math::{Lane, Real};

/// Which density-diffusion term the continuity equation uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DensityDiffusion {
    /// No diffusion.
    None,
    /// Molteni and Colagrossi (2009) with coefficient delta (-).
    Molteni {
        /// delta, 0.1 by default.
        delta: Real,
    },
    /// Fourtakas et al. (2019), hydrostatic part removed, with coefficient delta (-).
    Fourtakas {
        /// delta, 0.1 by default.
        delta: Real,
    },
}

impl DensityDiffusion {
    /// The coefficient delta, or 0 for none.
    pub fn delta(self) -> Real {
        match self {
            DensityDiffusion::None => 0.0,
            DensityDiffusion::Molteni { delta } | DensityDiffusion::Fourtakas { delta } => delta,
        }
    }
}

/// Hydrostatic density difference rho_H_ab (kg/m^3) between b and a for z_ab = z_a - z_b (m):
/// rho0 [(1 + x)^(1/gamma) - 1], x = rho0 g z_ab / B, by its third-order series in x. Within the
/// kernel support |x| <= 2 h gamma g / c0^2, about 1e-3 at the usual c0; there the truncation is
/// under 1e-13 rho0, and under 3e-10 rho0 up to |x| = 1e-2 (the set-up warns beyond).
#[inline(always)]
pub fn hydrostatic_difference<T: Lane>(rho0: T, rho0_g_over_b: T, inv_gamma: Real, z_ab: T) -> T {
    let x = rho0_g_over_b * z_ab;
    let c2 = 0.5 * (inv_gamma - 1.0);
    let c3 = c2 * (inv_gamma - 2.0) / 3.0;
    rho0 * x * T::splat(inv_gamma) * (T::splat(1.0) + x * (T::splat(c2) + x * T::splat(c3)))
}

/// One pair's contribution to `sum_b V_b [(rho_b - rho_a) - rho_H] (r_ab . grad_a W_ab)/(r^2 + eta^2)`;
/// the density rate is then `-2 delta h c0` times the sum.
#[inline(always)]
pub fn diffusion_term<T: Lane>(vol_b: T, drho_ba: T, rho_h: T, r_dot_gw: T, inv_r2_eta2: T) -> T {
    vol_b * (drho_ba - rho_h) * r_dot_gw * inv_r2_eta2
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::Tait;

    /// The series matches the exact formula, and is exactly the hydrostatic density difference.
    #[test]
    fn hydrostatic_difference_is_exact() {
        let e = Tait::new(1000.0, 60.0, 7.0);
        let k = e.rho0 * 9.81 / e.b;
        for z in [-0.1, -0.01, 0.0, 0.003, 0.05, 0.2] {
            let exact = e.rho0 * ((1.0 + k * z).powf(1.0 / 7.0) - 1.0);
            let s = hydrostatic_difference(e.rho0, k, 1.0 / 7.0, z);
            assert!(
                (s - exact).abs() <= 1e-7 * exact.abs() + 1e-12,
                "{z}: {s} vs {exact}"
            );
        }
        // rho_H_ab equals rho_b - rho_a of the hydrostatic profile measured from a's level.
        let (za, zb) = (0.8, 0.77);
        let rho_a = e.rho0; // a at the free surface
        let rho_b = e.density(e.rho0 * 9.81 * (za - zb));
        let s = hydrostatic_difference(e.rho0, k, 1.0 / 7.0, za - zb);
        assert!((s - (rho_b - rho_a)).abs() < 1e-9);
    }
}
