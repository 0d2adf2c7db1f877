//! Particle shifting: after each step, fluid particles are moved a little down the gradient of
//! the particle concentration, so that they stay evenly spread where the flow would otherwise
//! pack them into lines or open voids between them (Lind, Xu, Stansby and Rogers 2012; the form
//! with the particle's speed of Skillen, Lind, Stansby and Rogers 2013, as DualSPHysics uses it).
//!
//! dr_a = -A h |v_a| dt grad C_a, grad C_a = sum_b V_b grad_a W_ab over fluid and boundary
//! neighbours. Near a free surface the concentration falls because the kernel is cut off, not
//! because particles are sparse, and the shift would carry particles out of the fluid; so a
//! particle whose position divergence div r_a = -sum_b V_b r_ab . grad_a W_ab (2 inside a 2D
//! fluid, about 1 at a flat free surface) is under the surface threshold T is not shifted, and
//! above it the shift is scaled by (div r_a - T)/(2 - T), full inside the fluid. No shift is
//! longer than [`MAX_SHIFT_DP`] dp. The shift moves the particle only: its velocity and density
//! are kept.

use crate::math::{Real, Vector};

/// The longest shift in one step, in particle spacings (the bound DualSPHysics recommends).
pub const MAX_SHIFT_DP: Real = 0.1;

/// Whether and how fluid particles are shifted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Shifting {
    /// No shifting.
    None,
    /// Fickian shifting dr = -coef h |v| dt grad C, none where div r < surface and tapered
    /// from there to div r = 2.
    Fickian {
        /// A (-), 2 by default.
        coef: Real,
        /// The free-surface threshold on div r (-), 1.5 by default in 2D.
        surface: Real,
    },
}

/// The shift (m) of one fluid particle with concentration gradient `grad_c` (1/m), position
/// divergence `div_r` (-), speed `speed` (m/s), smoothing length `h` (m), spacing `dp` (m) and
/// step `dt` (s).
#[inline]
pub fn shift(
    s: Shifting,
    grad_c: Vector,
    div_r: Real,
    speed: Real,
    h: Real,
    dp: Real,
    dt: Real,
) -> Vector {
    match s {
        Shifting::None => Vector::ZERO,
        Shifting::Fickian { coef, surface } => {
            if div_r < surface || surface >= 2.0 {
                return Vector::ZERO;
            }
            let taper = (div_r - surface) / (2.0 - surface);
            let d = grad_c * (-coef * h * speed * dt * taper);
            let (l, cap) = (d.length(), MAX_SHIFT_DP * dp);
            if l > cap {
                d * (cap / l)
            } else {
                d
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::Wendland;

    /// grad C and div r summed over a square lattice: inside, grad C vanishes and div r is 2
    /// (to the lattice's quadrature error); at a flat free surface div r is about 1 and grad C
    /// points into the fluid; next to a void (one site empty) grad C points away from it, so the
    /// shift moves the particle into the void, by A h |v| dt |grad C| times the taper; the
    /// taper halves the shift half-way from the threshold to div r = 2, and the cap holds.
    #[test]
    fn lattice_sums_and_the_shift_direction() {
        let dp = 0.01;
        let k = Wendland::new(1.75 * 2f64.sqrt() * dp);
        let v = dp * dp;
        let sums = |a: Vector, sites: &dyn Fn(i32, i32) -> bool| {
            let (mut g, mut d) = (Vector::ZERO, 0.0);
            for i in -8..=8 {
                for j in -8..=8 {
                    if !sites(i, j) {
                        continue;
                    }
                    let b = Vector::new(i as Real * dp, j as Real * dp);
                    let r = a - b;
                    let gw = r * k.f(r.length());
                    g += gw * v;
                    d -= v * r.dot(gw);
                }
            }
            (g, d)
        };
        let o = Vector::ZERO;
        let (g, d) = sums(o, &|_, _| true);
        assert!(g.length() < 1e-9 / dp, "{g:?}");
        assert!((d - 2.0).abs() < 0.01, "div r inside {d}");
        // Free surface just above the particle: rows j <= 0 only.
        let (g, d) = sums(o, &|_, j| j <= 0);
        assert!((d - 1.0).abs() < 0.15, "div r at the surface {d}");
        assert!(g.y < 0.0 && g.x.abs() < 1e-9 / dp, "{g:?}");
        // The particle at (0, 0) with its right-hand neighbour missing.
        let (g, d) = sums(o, &|i, j| !(i == 1 && j == 0));
        let s = Shifting::Fickian {
            coef: 2.0,
            surface: 1.5,
        };
        let dr = shift(s, g, d, 0.3, k.h, dp, 1e-4);
        assert!(dr.x > 0.0 && dr.y.abs() < 1e-15, "{dr:?}");
        // Its length: A h |v| dt |grad C| times the taper (div r - 1.5)/0.5, here near 1.
        let full = 2.0 * k.h * 0.3 * 1e-4 * g.length();
        let taper = (d - 1.5) / 0.5;
        assert!(taper > 0.8 && taper <= 1.0, "taper {taper}");
        assert!((dr.length() - full * taper).abs() < 1e-12 * full, "{dr:?}");
        // Half-way between the threshold and the inside, half the shift; and never over 0.1 dp.
        let half = shift(s, g, 1.75, 0.3, k.h, dp, 1e-4);
        assert!((half.length() - 0.5 * full).abs() < 1e-12 * full);
        let fast = shift(s, g, 2.0, 1e4, k.h, dp, 1e-2);
        assert!(
            (fast.length() - MAX_SHIFT_DP * dp).abs() < 1e-15,
            "{fast:?}"
        );
        // Surface particles and Shifting::None do not move.
        let (g, d) = sums(o, &|_, j| j <= 0);
        assert_eq!(shift(s, g, d, 0.3, k.h, dp, 1e-4), Vector::ZERO);
        assert_eq!(
            shift(Shifting::None, g, 2.0, 0.3, k.h, dp, 1e-4),
            Vector::ZERO
        );
    }
}
