//! Rheology of a fluid phase: Newtonian, or Herschel-Bulkley-Papanastasiou (HBP; the paper's
//! oil model; Papanastasiou 1987).
//!
//! HBP apparent dynamic viscosity (Pa s) at shear rate gamma_dot (1/s):
//! eta_app = mu |gamma_dot|^(n-1) + (tau_y / |gamma_dot|) (1 - exp(-m |gamma_dot|)),
//! mu the consistency (Pa s^n), n the power-law index, tau_y the yield stress (Pa), m the
//! regularisation parameter (s). The shear rate is |gamma_dot| = sqrt(2 D':D'), D' the deviatoric
//! part of the strain rate D = (grad v + grad v^T)/2, so that in simple shear du/dz = G it is G and
//! the shear stress eta_app G tends to tau_y + mu G^n (Herschel-Bulkley) as m grows.
//! At zero shear the yield term tends to m tau_y; the power-law term of a shear-thinning fluid
//! (n < 1) diverges there, so every rheology carries a cap `eta_max` on eta_app.

use crate::math::{Real, SymTensor, Tensor};

/// Herschel-Bulkley-Papanastasiou parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hbp {
    /// Consistency mu (Pa s^n); the dynamic viscosity when n = 1.
    pub mu: Real,
    /// Power-law index n (-): 1 Bingham/Newtonian, < 1 shear-thinning, > 1 shear-thickening.
    pub n: Real,
    /// Yield stress tau_y (Pa).
    pub tau_y: Real,
    /// Papanastasiou regularisation parameter m (s).
    pub m: Real,
    /// Cap on the apparent viscosity (Pa s); infinity for none.
    pub eta_max: Real,
}

impl Hbp {
    /// Apparent dynamic viscosity eta_app (Pa s) at shear rate `gd` (1/s, its magnitude is used),
    /// capped at `eta_max`; finite at zero shear for n >= 1, and for n < 1 when capped.
    pub fn eta(&self, gd: Real) -> Real {
        let g = gd.abs();
        // (1 - exp(-m g)) / g, by its series where m g is small (its limit m at g = 0).
        let x = self.m * g;
        let yield_factor = if x < 1e-8 {
            self.m * (1.0 - 0.5 * x)
        } else {
            -(-x).exp_m1() / g
        };
        let power = if self.n == 1.0 {
            self.mu
        } else if g == 0.0 {
            if self.n < 1.0 {
                Real::INFINITY
            } else {
                0.0
            }
        } else {
            self.mu * g.powf(self.n - 1.0)
        };
        (power + self.tau_y * yield_factor).min(self.eta_max)
    }

    /// eta_app split into (power-law part, yield part) (Pa s), both at shear rate `gd` (1/s):
    /// the first is mu |gamma_dot|^(n-1) capped at `eta_max`, the second the rest of the capped
    /// eta_app, so that the two add up to [`Hbp::eta`]. The momentum equation takes the first
    /// through the pair viscosity and the second through the stress tensor (docs/physics.md).
    pub fn split(&self, gd: Real) -> (Real, Real) {
        let total = self.eta(gd);
        let power = Hbp {
            tau_y: 0.0,
            ..*self
        }
        .eta(gd);
        (power, (total - power).max(0.0))
    }
}

/// How a phase's viscous stress depends on its strain rate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Rheology {
    /// Constant kinematic viscosity nu (m^2/s).
    Newtonian {
        /// nu (m^2/s).
        nu: Real,
    },
    /// Herschel-Bulkley-Papanastasiou.
    Hbp(Hbp),
}

impl Rheology {
    /// True for a constant viscosity.
    pub fn is_newtonian(&self) -> bool {
        matches!(self, Rheology::Newtonian { .. })
    }

    /// Apparent kinematic viscosity (m^2/s) at shear rate `gd` (1/s) for reference density
    /// `rho0` (kg/m^3): eta_app / rho0.
    pub fn nu(&self, gd: Real, rho0: Real) -> Real {
        match self {
            Rheology::Newtonian { nu } => *nu,
            Rheology::Hbp(h) => h.eta(gd) / rho0,
        }
    }

    /// The apparent kinematic viscosity at shear rate `gd` (1/s) for reference density `rho0`
    /// (kg/m^3) split as [`Hbp::split`]: (pair part, yield part) (m^2/s); Newtonian: (nu, 0).
    pub fn nu_split(&self, gd: Real, rho0: Real) -> (Real, Real) {
        match self {
            Rheology::Newtonian { nu } => (*nu, 0.0),
            Rheology::Hbp(h) => {
                let (p, y) = h.split(gd);
                (p / rho0, y / rho0)
            }
        }
    }

    /// True for a yield stress above zero.
    pub fn has_yield_stress(&self) -> bool {
        matches!(self, Rheology::Hbp(h) if h.tau_y > 0.0)
    }
}

/// The viscous stress 2 eta D' (Pa) of a 2D velocity gradient `g` (1/s) at dynamic viscosity
/// `eta` (Pa s), D' = D - tr(D)/2 I the deviatoric strain rate; in simple shear du/dz = G its
/// xz component is eta G.
pub fn deviatoric_stress(g: Tensor, eta: Real) -> SymTensor {
    let d = g.sym();
    let half_tr = 0.5 * (d.xx + d.zz);
    SymTensor {
        xx: 2.0 * eta * (d.xx - half_tr),
        xz: 2.0 * eta * d.xz,
        zz: 2.0 * eta * (d.zz - half_tr),
    }
}

/// Shear-rate magnitude |gamma_dot| = sqrt(2 D':D') (1/s) of a 2D velocity gradient `g` (1/s),
/// D' = D - tr(D)/2 I the deviatoric strain rate.
pub fn shear_rate(g: Tensor) -> Real {
    // D' itself: the stress 2 eta D' at eta = 1/2 (exactly D', 2 x 0.5 = 1).
    let d = deviatoric_stress(g, 0.5);
    (2.0 * (d.xx * d.xx + 2.0 * d.xz * d.xz + d.zz * d.zz)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn hbp(mu: Real, n: Real, tau_y: Real, m: Real) -> Hbp {
        Hbp {
            mu,
            n,
            tau_y,
            m,
            eta_max: Real::INFINITY,
        }
    }

    /// n = 1, tau_y = 0: eta = mu at every shear rate, zero included.
    #[test]
    fn newtonian_limit() {
        let f = hbp(2.5e-3, 1.0, 0.0, 100.0);
        for g in [0.0, 1e-9, 1e-3, 1.0, 1e4] {
            assert_eq!(f.eta(g), 2.5e-3);
        }
        let r = Rheology::Hbp(f);
        assert!((r.nu(3.0, 1000.0) - 2.5e-6).abs() < 1e-18);
        assert_eq!(Rheology::Newtonian { nu: 1e-6 }.nu(5.0, 1000.0), 1e-6);
    }

    /// tau_y = 0: eta = mu g^(n-1), so the stress eta g = mu g^n, for shear-thinning and
    /// shear-thickening indices.
    #[test]
    fn power_law_limit() {
        for n in [0.5, 1.5] {
            let f = hbp(0.3, n, 0.0, 50.0);
            for g in [1e-3f64, 0.1, 2.0, 300.0] {
                let expect = 0.3 * g.powf(n);
                assert!(((f.eta(g) * g) - expect).abs() < 1e-12 * expect, "{n} {g}");
            }
        }
    }

    /// As m grows, the stress eta g tends to the Bingham stress tau_y + mu g at every g > 0,
    /// with the error tau_y exp(-m g).
    #[test]
    fn bingham_limit_as_m_grows() {
        let (mu, tau_y) = (0.05, 2.0);
        for g in [0.01, 0.1, 1.0] {
            let bingham = tau_y + mu * g;
            let mut last = Real::INFINITY;
            for m in [10.0, 100.0, 1e3, 1e4] {
                let err = (hbp(mu, 1.0, tau_y, m).eta(g) * g - bingham).abs();
                assert!(
                    (err - tau_y * (-m * g).exp()).abs() < 1e-12,
                    "{g} {m}: {err}"
                );
                assert!(err <= last);
                last = err;
            }
            assert!(last < 1e-3 * bingham);
        }
    }

    /// At zero shear the yield term gives mu + m tau_y (n = 1) and stays continuous; a
    /// shear-thinning power law is held at its cap; a shear-thickening one falls to m tau_y.
    #[test]
    fn finite_at_zero_shear() {
        let f = hbp(0.05, 1.0, 2.0, 300.0);
        assert_eq!(f.eta(0.0), 0.05 + 300.0 * 2.0);
        assert!((f.eta(1e-12) - f.eta(0.0)).abs() < 1e-6);
        assert!((f.eta(1e-6) - f.eta(0.0)).abs() / f.eta(0.0) < 1e-3);
        let thin = Hbp {
            eta_max: 7.0,
            ..hbp(0.3, 0.5, 0.0, 1.0)
        };
        assert_eq!(thin.eta(0.0), 7.0);
        assert_eq!(thin.eta(1e-9), 7.0);
        assert!(thin.eta(1.0) < 7.0);
        assert_eq!(hbp(0.3, 1.5, 1.0, 10.0).eta(0.0), 10.0);
        assert_eq!(hbp(0.3, 1.5, 0.0, 10.0).eta(0.0), 0.0);
    }

    /// The split adds up to eta_app; its yield part vanishes without a yield stress and is
    /// tau_y (1 - exp(-m g)) / g below the cap; the cap is taken from the yield part.
    #[test]
    fn split_adds_up() {
        let f = hbp(0.05, 0.7, 2.0, 300.0);
        for g in [1e-6, 1e-3, 0.1, 1.0, 50.0] {
            let (p, y) = f.split(g);
            assert!((p + y - f.eta(g)).abs() <= 1e-12 * f.eta(g), "{g}");
        }
        let (p, y) = f.split(0.1);
        assert!((p - 0.05 * 0.1f64.powf(-0.3)).abs() < 1e-12);
        assert!((y - 2.0 * (1.0 - (-30.0f64).exp()) / 0.1).abs() < 1e-9);
        assert_eq!(hbp(0.05, 0.7, 0.0, 300.0).split(0.1).1, 0.0);
        let capped = Hbp {
            eta_max: 1.0,
            ..hbp(1e-3, 1.0, 2.0, 300.0)
        };
        assert_eq!(capped.split(0.0), (1e-3, 1.0 - 1e-3));
        let r = Rheology::Hbp(f);
        let (np, ny) = r.nu_split(0.1, 1000.0);
        assert!((np + ny - r.nu(0.1, 1000.0)).abs() < 1e-15);
        assert!(r.has_yield_stress());
        assert_eq!(
            Rheology::Newtonian { nu: 1e-6 }.nu_split(3.0, 1000.0),
            (1e-6, 0.0)
        );
    }

    /// 2 eta D': in simple shear du/dz = G the xz stress is eta G and the normal stresses vanish;
    /// an expansion gives none.
    #[test]
    fn deviatoric_stress_of_simple_shear() {
        let g = Tensor {
            xz: 3.0,
            ..Tensor::ZERO
        };
        let t = deviatoric_stress(g, 0.5);
        assert_eq!((t.xx, t.xz, t.zz), (0.0, 1.5, 0.0));
        let e = Tensor {
            xx: 2.0,
            zz: 2.0,
            ..Tensor::ZERO
        };
        assert_eq!(deviatoric_stress(e, 0.5), SymTensor::ZERO);
    }

    /// Simple shear gives G; a pure expansion (trace only) gives no shear; pure strain
    /// du/dx = -dw/dz = e gives 2e.
    #[test]
    fn shear_rate_invariant() {
        let g = Tensor {
            xz: 3.0,
            ..Tensor::ZERO
        };
        assert!((shear_rate(g) - 3.0).abs() < 1e-15);
        let e = Tensor {
            xx: 0.2,
            zz: 0.2,
            ..Tensor::ZERO
        };
        assert_eq!(shear_rate(e), 0.0);
        let s = Tensor {
            xx: 0.5,
            zz: -0.5,
            ..Tensor::ZERO
        };
        assert!((shear_rate(s) - 1.0).abs() < 1e-15);
        // A rotation has no strain rate.
        let w = Tensor {
            xz: 1.0,
            zx: -1.0,
            ..Tensor::ZERO
        };
        assert_eq!(shear_rate(w), 0.0);
    }
}
