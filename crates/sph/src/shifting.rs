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

/// Surface sinking (`physics.surface_sinking`): no particle whose position divergence is at or
/// over this is moved (the second row of a flat free surface, 1.5 at coefh 1.75).
pub const SINK_SURFACE: Real = 1.5;
/// Surface sinking in full at and under this position divergence (the top row of a flat free
/// surface: 1.15 at coefh 1.75, 1.21 at 1.2, from the lattice sums).
pub const SINK_FULL: Real = 1.15;

/// The velocity gradient A (1/s, row-major: `A[k][l]` = d v_k / d x_l) that makes the sums
/// G = sum_b V_b (v_b - v_a) (x) grad_a W_ab and L = sum_b V_b (r_b - r_a) (x) grad_a W_ab
/// consistent, A = G L^-1: exact for a linear velocity field whatever the support's
/// truncation (at a free surface the plain sum G is about half the gradient). None where L
/// is singular (no neighbours to speak of).
pub fn velocity_gradient(g: [[Real; 2]; 2], l: [[Real; 2]; 2]) -> Option<[[Real; 2]; 2]> {
    let det = l[0][0] * l[1][1] - l[0][1] * l[1][0];
    if det.abs() < 1e-6 {
        return None;
    }
    let inv = [
        [l[1][1] / det, -l[0][1] / det],
        [-l[1][0] / det, l[0][0] / det],
    ];
    let mut a = [[0.0; 2]; 2];
    for k in 0..2 {
        for m in 0..2 {
            a[k][m] = g[k][0] * inv[0][m] + g[k][1] * inv[1][m];
        }
    }
    Some(a)
}

/// Surface sinking's move (m) of one fluid particle in a step of `dt` (s), with coefficient
/// `coef` (-), spacing `dp` (m), concentration gradient `grad_c` (1/m), position divergence
/// `div_r` (-) and velocity gradient `grad_v` (1/s, from [`velocity_gradient`]). Where the
/// free surface converges, at the rate k = -t . grad v . t along its tangent t (1/s), the
/// continuum's surface loses its material length into the water under it; a row of particles
/// one spacing thick has to lose particles at that rate. So a particle at the surface moves
/// into the water, along -n (n = -grad C / |grad C|, the outward normal), by coef k dp dt,
/// scaled from full at div r = [`SINK_FULL`] to none at [`SINK_SURFACE`], at most
/// [`MAX_SHIFT_DP`] dp. Nothing where the surface stretches (k <= 0) or inside the water.
pub fn surface_sink(
    coef: Real,
    grad_c: Vector,
    div_r: Real,
    grad_v: [[Real; 2]; 2],
    dp: Real,
    dt: Real,
) -> Vector {
    let share = ((SINK_SURFACE - div_r) / (SINK_SURFACE - SINK_FULL)).clamp(0.0, 1.0);
    let len = grad_c.length();
    if coef == 0.0 || share == 0.0 || len == 0.0 {
        return Vector::ZERO;
    }
    let n = -grad_c / len;
    let t = Vector::new(-n.y, n.x);
    let at = Vector::new(
        grad_v[0][0] * t.x + grad_v[0][1] * t.y,
        grad_v[1][0] * t.x + grad_v[1][1] * t.y,
    );
    let k = -t.dot(at);
    if k <= 0.0 {
        return Vector::ZERO;
    }
    -n * (coef * k * dp * dt * share).min(MAX_SHIFT_DP * dp)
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

    /// At a flat free surface (lattice rows j <= 0) the sums G and L give the gradient of a
    /// linear velocity field exactly, where G alone is cut by the missing half of the support;
    /// the surface particle sinks (moves down) where the surface converges along x, by coef k dp
    /// dt, does not move where it stretches, and a particle inside the water never moves.
    #[test]
    fn surface_sinking_where_the_surface_converges() {
        let dp = 0.01;
        let k = Wendland::new(1.75 * 2f64.sqrt() * dp);
        let v = dp * dp;
        // v(x) = A x with A = [[-3, 0.5], [0.2, 3]] (1/s): the surface converging at 3/s.
        let a = [[-3.0, 0.5], [0.2, 3.0]];
        let vel =
            |r: Vector| Vector::new(a[0][0] * r.x + a[0][1] * r.y, a[1][0] * r.x + a[1][1] * r.y);
        let sums = |ra: Vector, top: i32| {
            let (mut gc, mut div) = (Vector::ZERO, 0.0);
            let (mut g, mut l) = ([[0.0; 2]; 2], [[0.0; 2]; 2]);
            for i in -8..=8 {
                for j in -8..=top {
                    let rb = Vector::new(i as Real * dp, j as Real * dp);
                    let r = ra - rb;
                    if r.length() == 0.0 {
                        continue;
                    }
                    let gw = r * k.f(r.length());
                    gc += gw * v;
                    div -= v * r.dot(gw);
                    let (dv, dr) = (vel(rb) - vel(ra), rb - ra);
                    for m in 0..2 {
                        g[0][m] += v * dv.x * gw[m];
                        g[1][m] += v * dv.y * gw[m];
                        l[0][m] += v * dr.x * gw[m];
                        l[1][m] += v * dr.y * gw[m];
                    }
                }
            }
            (gc, div, g, l)
        };
        let (gc, div, g, l) = sums(Vector::ZERO, 0);
        assert!((div - SINK_FULL).abs() < 0.01, "div r of the top row {div}");
        let grad = velocity_gradient(g, l).unwrap();
        for m in 0..2 {
            for n in 0..2 {
                assert!((grad[m][n] - a[m][n]).abs() < 1e-9, "{grad:?}");
            }
        }
        // The plain sum is far from it at the surface.
        assert!((g[0][0] - a[0][0]).abs() > 0.2, "{g:?}");
        let dt = 1e-4;
        let d = surface_sink(1.0, gc, div, grad, dp, dt);
        assert!(d.x.abs() < 1e-15 && d.y < 0.0, "{d:?}");
        let share = (SINK_SURFACE - div) / (SINK_SURFACE - SINK_FULL);
        let want = 3.0 * dp * dt * share.min(1.0);
        assert!(
            (d.length() - want).abs() < 1e-9 * want,
            "{d:?} against {want}"
        );
        // A stretching surface, and a particle three rows down, stay put; so does coef 0.
        let stretch = [[3.0, 0.0], [0.0, -3.0]];
        assert_eq!(surface_sink(1.0, gc, div, stretch, dp, dt), Vector::ZERO);
        assert_eq!(surface_sink(0.0, gc, div, grad, dp, dt), Vector::ZERO);
        let (gc3, div3, g3, l3) = sums(Vector::ZERO, 3);
        assert!(div3 >= SINK_SURFACE, "{div3}");
        let grad3 = velocity_gradient(g3, l3).unwrap();
        assert_eq!(surface_sink(1.0, gc3, div3, grad3, dp, dt), Vector::ZERO);
        // Never more than 0.1 dp in a step.
        let big = surface_sink(1.0, gc, div, grad, dp, 10.0);
        assert!((big.length() - MAX_SHIFT_DP * dp).abs() < 1e-15, "{big:?}");
    }
}
