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

    /// The same question over every displacement wave (docs/validation.md sections 5 and 10;
    /// `scripts/lattice_stability.py` prints the table): a lattice under uniform pressure is stable
    /// where the dynamical matrix D(k) = sum_b (1 - cos k.r_b) Hess W(r_b) is positive for every
    /// wave vector k. Compression (displacement along k) is held by the equation of state, left out
    /// here by a large stiffness along k, so this is the shear branch. The smallest eigenvalue over
    /// a 40 x 40 grid of the Brillouin zone, relative to sum |W''|: the square lattice is stable at
    /// coefh 1.75 and not at 1.0 (weakly, -9e-4), 1.2 (-1e-2) or 1.5 (-5e-3); the hexagonal one (the
    /// same area per particle) is stable at 1.0 and 1.2. Still water shows the same: the bulk
    /// rearranges at 1.2 and 1.5 within two seconds and stays put at 1.75.
    #[test]
    fn lattice_stability_under_pressure_by_coefh() {
        let smallest = |hexagonal: bool, coefh: Real| {
            let k = Wendland::new(coefh * 2f64.sqrt());
            let (a1, a2) = if hexagonal {
                let s = (2.0 / 3f64.sqrt()).sqrt();
                (
                    Vector::new(s, 0.0),
                    Vector::new(0.5 * s, 0.5 * 3f64.sqrt() * s),
                )
            } else {
                (Vector::new(1.0, 0.0), Vector::new(0.0, 1.0))
            };
            // Hessians of W at the neighbours (finite differences of W on the unit lattice).
            let e = 1e-4;
            let w = |x: Real, z: Real| k.w((x * x + z * z).sqrt());
            let mut nb = Vec::new();
            let mut scale = 0.0;
            for i in -8i32..=8 {
                for j in -8i32..=8 {
                    let r = a1 * i as Real + a2 * j as Real;
                    if (i, j) == (0, 0) || r.length() >= k.support() {
                        continue;
                    }
                    let (x, z) = (r.x, r.y);
                    let hxx = (w(x + e, z) - 2.0 * w(x, z) + w(x - e, z)) / (e * e);
                    let hzz = (w(x, z + e) - 2.0 * w(x, z) + w(x, z - e)) / (e * e);
                    let hxz = (w(x + e, z + e) - w(x + e, z - e) - w(x - e, z + e)
                        + w(x - e, z - e))
                        / (4.0 * e * e);
                    let u = r / r.length();
                    scale += (u.x * u.x * hxx + 2.0 * u.x * u.y * hxz + u.y * u.y * hzz).abs();
                    nb.push((r, hxx, hxz, hzz));
                }
            }
            // Reciprocal vectors b_i . a_j = 2 pi delta_ij.
            let det = a1.x * a2.y - a1.y * a2.x;
            let tau = std::f64::consts::TAU;
            let b1 = Vector::new(a2.y, -a2.x) * (tau / det);
            let b2 = Vector::new(-a1.y, a1.x) * (tau / det);
            let n = 40;
            let mut least = Real::INFINITY;
            for f1 in 0..n {
                for f2 in 0..n {
                    let q = b1 * (f1 as Real / n as Real) + b2 * (f2 as Real / n as Real);
                    let (mut dxx, mut dxz, mut dzz) = (0.0, 0.0, 0.0);
                    for (r, hxx, hxz, hzz) in &nb {
                        let c = 1.0 - q.dot(*r).cos();
                        dxx += c * hxx;
                        dxz += c * hxz;
                        dzz += c * hzz;
                    }
                    let ql = q.length();
                    if ql > 0.0 {
                        let big = 1e3 * scale / (ql * ql);
                        dxx += big * q.x * q.x;
                        dxz += big * q.x * q.y;
                        dzz += big * q.y * q.y;
                    }
                    let mean = 0.5 * (dxx + dzz);
                    let lam = mean - (0.25 * (dxx - dzz).powi(2) + dxz * dxz).sqrt();
                    least = least.min(lam / scale);
                }
            }
            least
        };
        let stable = -1e-6;
        assert!(smallest(false, 1.75) > stable, "square, 1.75");
        let sq10 = smallest(false, 1.0);
        assert!(sq10 < stable && sq10 > -2e-3, "square, 1.0: {sq10}");
        let sq12 = smallest(false, 1.2);
        assert!(sq12 < -5e-3, "square, 1.2: {sq12}");
        assert!(smallest(false, 1.5) < -2e-3, "square, 1.5");
        assert!(smallest(true, 1.0) > stable, "hexagonal, 1.0");
        assert!(smallest(true, 1.2) > stable, "hexagonal, 1.2");
    }
}
