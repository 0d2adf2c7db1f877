//! Smoothing kernels: the Wendland C2 kernel in 2D.
//!
//! W(r, h) = aD (1 - q/2)^4 (2q + 1), q = r/h, support 2h, aD = 7 / (4 pi h^2) (Wendland 1995).
//! The gradient is grad_a W_ab = F(r) r_ab with F(r) = (1/r) dW/dr = -(5 aD / h^2) (1 - q/2)^3.

use crate::math::Real;
use std::f64::consts::PI;

/// The Wendland C2 (quintic) kernel in 2D for a fixed smoothing length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wendland {
    /// Smoothing length h (m).
    pub h: Real,
    /// Normalisation aD = 7/(4 pi h^2) (1/m^2).
    pub alpha_d: Real,
    inv_h: Real,
    grad_factor: Real,
}

impl Wendland {
    /// The kernel for smoothing length `h` (m).
    pub fn new(h: Real) -> Self {
        let alpha_d = 7.0 / (4.0 * PI * h * h);
        Wendland {
            h,
            alpha_d,
            inv_h: 1.0 / h,
            grad_factor: -5.0 * alpha_d / (h * h),
        }
    }

    /// Support radius 2h (m).
    #[inline(always)]
    pub fn support(&self) -> Real {
        2.0 * self.h
    }

    /// Kernel value W(r) (1/m^2); zero for r >= 2h.
    #[inline(always)]
    pub fn w(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        let t2 = t * t;
        self.alpha_d * t2 * t2 * (2.0 * q + 1.0)
    }

    /// F(r) = (1/r) dW/dr (1/m^4), so that grad_a W_ab = F(r_ab) (r_a - r_b); zero for r >= 2h.
    #[inline(always)]
    pub fn f(&self, r: Real) -> Real {
        let q = r * self.inv_h;
        if q >= 2.0 {
            return 0.0;
        }
        let t = 1.0 - 0.5 * q;
        self.grad_factor * t * t * t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vector;

    /// Reference: the normalisation of the kernel, int W dA = 1. A midpoint rule on a lattice of
    /// spacing h/200 resolves the C2 kernel to far better than the 1e-6 asked for.
    #[test]
    fn kernel_integrates_to_one() {
        let h = 0.7;
        let k = Wendland::new(h);
        let n = 400;
        let d = 2.0 * h / n as Real;
        let mut sum = 0.0;
        for i in -n..n {
            for j in -n..n {
                let x = (i as Real + 0.5) * d;
                let y = (j as Real + 0.5) * d;
                sum += k.w((x * x + y * y).sqrt()) * d * d;
            }
        }
        assert!((sum - 1.0).abs() < 1e-6, "integral {sum}");
    }

    /// F is the derivative of W divided by r: compare with a central difference.
    #[test]
    fn gradient_matches_finite_difference() {
        let k = Wendland::new(0.05);
        for i in 1..40 {
            let r = i as Real * 0.0025;
            let e = 1e-7;
            let dw = (k.w(r + e) - k.w(r - e)) / (2.0 * e);
            assert!((k.f(r) * r - dw).abs() < 1e-6 * k.alpha_d / k.h, "r {r}");
        }
        assert_eq!(k.w(0.1), 0.0);
        assert_eq!(k.f(0.1), 0.0);
    }

    /// The discrete identities that make SPH consistent, on a regular lattice around an interior
    /// particle a: sum V_b grad_a W_ab = 0 and sum V_b (x_b - x_a) (x) grad_b W_ab = -I (that is,
    /// with grad_a W_ab = -grad_b W_ab, the SPH gradient of a linear field is exact).
    /// Tolerance 1e-3 (the issue's) holds for h/dp >= 2. At the default h = 1.2 sqrt(2) dp
    /// (h/dp = 1.70) the Wendland lattice sum is 0.9938 and at coefh = 1.0 it is 0.9922: a known
    /// property of this kernel at small h/dp (an independent Python sum gives the same figures), so
    /// there the test asks for 1e-2 and records the value.
    #[test]
    fn lattice_gradient_identities() {
        for (h_over_dp, tol) in [
            (2.0, 1e-3),
            (2.5, 1e-3),
            (4.0, 1e-3),
            (1.2 * 2f64.sqrt(), 1e-2),
            (2f64.sqrt(), 1e-2),
        ] {
            let dp = 0.01;
            let h = h_over_dp * dp;
            let k = Wendland::new(h);
            let v = dp * dp;
            let a = Vector::new(0.0, 0.0);
            let mut s = Vector::ZERO;
            let (mut xx, mut xz, mut zx, mut zz) = (0.0, 0.0, 0.0, 0.0);
            for i in -10..=10 {
                for j in -10..=10 {
                    let b = Vector::new(i as Real * dp, j as Real * dp);
                    let rab = a - b;
                    let r = rab.length();
                    if r == 0.0 {
                        continue;
                    }
                    let g = rab * k.f(r);
                    s += g * v;
                    let dx = b - a;
                    xx += v * dx.x * g.x;
                    xz += v * dx.x * g.y;
                    zx += v * dx.y * g.x;
                    zz += v * dx.y * g.y;
                }
            }
            assert!(s.length() < 1e-3, "sum grad W = {s}");
            // dx (x) grad_a W = +I, i.e. dx (x) grad_b W = -I.
            assert!(
                (xx - 1.0).abs() < tol && (zz - 1.0).abs() < tol,
                "h/dp {h_over_dp}: {xx} {zz}"
            );
            assert!(xz.abs() < 1e-3 && zx.abs() < 1e-3);
        }
    }

    /// Why a square lattice of fluid at rest drifts (docs/validation.md sections 5 and 10): under
    /// a uniform pressure P the symmetric pressure term is the force of the potential
    /// (P m / rho^2) sum_a sum_b W_ab, so the lattice is stable against a displacement pattern
    /// only if sum W rises along it. For one column sliding along itself against the others the
    /// stiffness is the sum of d^2 W / dz^2 over the neighbours in other columns. Computed here
    /// (finite differences of W on the unit lattice): barely positive at coefh 1.0 (about 0.3% of
    /// the same column's sum: nearly neutral, a slow drift) and negative at coefh 1.2 (the
    /// lattice rearranges), for one column and for alternate columns sliding opposite ways.
    #[test]
    fn square_lattice_column_sliding_is_neutral_at_coefh_1_and_unstable_at_1_2() {
        let stiffness = |coefh: Real| {
            let k = Wendland::new(coefh * 2f64.sqrt());
            let e = 1e-4;
            let d2 = |x: Real, z: Real| {
                let w = |z: Real| k.w((x * x + z * z).sqrt());
                (w(z + e) - 2.0 * w(z) + w(z - e)) / (e * e)
            };
            let (mut same, mut one, mut alternate) = (0.0, 0.0, 0.0);
            for i in -4i32..=4 {
                for j in -4i32..=4 {
                    let v = d2(i as Real, j as Real);
                    if i == 0 {
                        if j != 0 {
                            same += v;
                        }
                    } else {
                        one += v;
                        if i % 2 != 0 {
                            alternate += 4.0 * v;
                        }
                    }
                }
            }
            (same, one, alternate)
        };
        let (same, one, alternate) = stiffness(1.0);
        assert!(
            one > 0.0 && one < 0.01 * same,
            "coefh 1.0: {one} against {same}"
        );
        assert!(alternate > 0.0);
        let (_, one, alternate) = stiffness(1.2);
        assert!(
            one < 0.0 && alternate < 0.0,
            "coefh 1.2: {one}, {alternate}"
        );
    }
}
