//! Viscous terms: Monaghan's artificial viscosity and the laminar term of Lo and Shao (2002),
//! the latter with a pair viscosity for particles of different viscosity (two phases, HBP).

use crate::math::{Lane, Real};

/// Which viscous model the momentum equation uses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Viscosity {
    /// Artificial viscosity (Monaghan 1992) with coefficient alpha (-).
    Artificial {
        /// alpha, typically 0.01 to 0.02.
        alpha: Real,
    },
    /// Laminar viscosity (Lo and Shao 2002) with each phase's nu.
    Laminar,
    /// Laminar viscosity plus sub-particle-scale turbulence (Dalrymple and Rogers 2006).
    LaminarSps {
        /// Smagorinsky constant Cs (-), 0.12.
        cs: Real,
        /// Blin constant CI (-), 0.0066.
        ci: Real,
    },
}

/// Artificial viscosity (Monaghan 1992): the factor s of one pair such that its acceleration is
/// `-s grad_a W_ab`, s = m_b Pi_ab, Pi_ab = -alpha c0 mu_ab / rho_bar_ab for v_ab . r_ab < 0 (else 0),
/// mu_ab = h v_ab . r_ab / (r_ab^2 + eta^2), rho_bar = (rho_a + rho_b)/2.
/// `alpha_c0_h2` = 2 alpha c0 h (m^2/s), `vr` = v_ab . r_ab (m^2/s).
#[inline(always)]
pub fn artificial_factor<T: Lane>(
    m_b: T,
    alpha_c0_h2: T,
    vr: T,
    inv_r2_eta2: T,
    rho_a: T,
    rho_b: T,
) -> T {
    let pi = -alpha_c0_h2 * vr * inv_r2_eta2 / (rho_a + rho_b);
    T::where_negative(vr, m_b * pi)
}

/// Laminar viscosity (Lo and Shao 2002), for particles of kinematic viscosities nu_a, nu_b
/// (m^2/s): the factor s of one pair such that its acceleration is `s v_ab`,
/// s = 4 m_b nu_a nu_b (r_ab . grad_a W_ab) / ((rho_a nu_a + rho_b nu_b)(r_ab^2 + eta^2)).
/// This is the Morris et al. (1997) form sum_b m_b (2 mu_ab)/(rho_a rho_b) (r . gw)/(r^2 + eta^2) v_ab
/// with the harmonic mean mu_ab = 2 mu_a mu_b/(mu_a + mu_b) of the dynamic viscosities
/// mu = rho nu (Hu and Adams 2006), which keeps the shear stress continuous across an interface
/// between fluids of very different viscosity; for nu_a = nu_b = nu it is exactly Lo and Shao's
/// 4 m_b nu (r_ab . grad_a W_ab) / ((rho_a + rho_b)(r_ab^2 + eta^2)).
/// A pair with nu_a = nu_b = 0 gives 0.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn pair_laminar_factor<T: Lane>(
    m_b: T,
    nu_a: T,
    nu_b: T,
    r_dot_gw: T,
    inv_r2_eta2: T,
    rho_a: T,
    rho_b: T,
    tiny: T,
) -> T {
    T::splat(4.0) * m_b * nu_a * nu_b * r_dot_gw * inv_r2_eta2
        / (rho_a * nu_a + rho_b * nu_b + tiny)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::Wendland;
    use crate::math::Vector;

    /// Viscosity only removes relative kinetic energy: the pair's force opposes v_ab.
    #[test]
    fn viscous_terms_oppose_relative_motion() {
        let h = 0.02;
        let k = Wendland::new(h);
        let r_ab = Vector::new(0.01, 0.005);
        let gw = r_ab * k.f(r_ab.length());
        let v_ab = Vector::new(-0.2, 0.05);
        let inv = 1.0 / (r_ab.length_squared() + 0.01 * h * h);
        let lam =
            v_ab * pair_laminar_factor(0.4, 1e-6, 1e-6, r_ab.dot(gw), inv, 1000.0, 1000.0, 0.0);
        assert!(lam.dot(v_ab) < 0.0);
        let a2 = 2.0 * 0.01 * 30.0 * h;
        let art = -gw * artificial_factor(0.4, a2, v_ab.dot(r_ab), inv, 1000.0, 1000.0);
        assert!(art.dot(v_ab) < 0.0);
        // Separating particles feel no artificial viscosity.
        assert_eq!(artificial_factor(0.4, a2, 1e-3, inv, 1000.0, 1000.0), 0.0);
    }

    /// Equal viscosities give the Lo-Shao factor; the pair forces m_a s_ab and m_b s_ba cancel;
    /// a very viscous neighbour does not make the pair viscosity exceed twice the smaller one.
    #[test]
    fn pair_viscosity() {
        let (mb, ma, rdg, inv, ra, rb) = (0.4, 0.34, -2.0e3, 1e4, 1001.0, 999.0);
        let same = pair_laminar_factor(mb, 1e-6, 1e-6, rdg, inv, ra, rb, 0.0);
        let lo_shao = mb * 4e-6 * rdg * inv / (ra + rb);
        assert!((same - lo_shao).abs() < 1e-12 * lo_shao.abs());
        let ab = ma * pair_laminar_factor(mb, 1e-6, 3e-2, rdg, inv, ra, rb, 0.0);
        let ba = mb * pair_laminar_factor(ma, 3e-2, 1e-6, rdg, inv, rb, ra, 0.0);
        assert!((ab - ba).abs() < 1e-12 * ab.abs());
        let water = mb * 4e-6 * rdg * inv / 2000.0;
        let mixed = pair_laminar_factor(mb, 1e-6, 3e-2, rdg, inv, 1000.0, 1000.0, 0.0);
        assert!(mixed.abs() < 2.0 * water.abs() && mixed.abs() > water.abs());
        assert_eq!(
            pair_laminar_factor(mb, 0.0, 0.0, rdg, inv, ra, rb, 1e-30),
            0.0
        );
    }

    /// Laminar term against the continuum: for a shear flow v_x = G z on a lattice the SPH
    /// viscous acceleration vanishes (linear field), and for v_x = z^2 it is nu d2v/dz2 = 2 nu.
    #[test]
    fn laminar_term_gives_the_laplacian() {
        let dp = 0.001;
        let h = 2.5 * dp;
        let k = Wendland::new(h);
        let (nu, rho, m) = (1e-3, 1000.0, 1000.0 * dp * dp);
        type Profile = fn(f64) -> f64;
        let fs: [(Profile, f64); 2] = [(|z| 0.7 * z, 0.0), (|z| z * z, 2.0 * 1e-3)];
        for (f, expect) in fs {
            let za: f64 = 0.0;
            let mut acc = 0.0;
            for i in -8..=8 {
                for j in -8..=8 {
                    let rb = Vector::new(i as f64 * dp, j as f64 * dp);
                    let rab = -rb;
                    let r = rab.length();
                    if r == 0.0 {
                        continue;
                    }
                    let gw = rab * k.f(r);
                    let vab = f(za) - f(rb.y);
                    acc += vab
                        * pair_laminar_factor(
                            m,
                            nu,
                            nu,
                            rab.dot(gw),
                            1.0 / (r * r + 0.01 * h * h),
                            rho,
                            rho,
                            0.0,
                        );
                }
            }
            assert!((acc - expect).abs() < 0.02 * 2e-3, "{acc} vs {expect}");
        }
    }
}
