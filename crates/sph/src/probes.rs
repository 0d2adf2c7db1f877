//! Probes: quantities measured from the particles at a point or along a line, for gauges.
//!
//! Point values use the Shepard-normalised kernel interpolation over fluid particles,
//! f(x) = sum_b V_b f_b W(x - x_b) / sum_b V_b W(x - x_b).

use crate::boundary::mdbc::GhostSums;
use crate::math::{Real, Vector};
use crate::solver::Solver;

/// Kernel-interpolated fluid state at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointSample {
    /// Pressure (Pa).
    pub pressure: Real,
    /// Velocity (m/s).
    pub velocity: Vector,
    /// Shepard sum sum_b V_b W (-): about 1 inside the fluid, about 0.5 at a free surface.
    pub shepard: Real,
}

/// Interpolates pressure and velocity at `x` from the fluid particles; None where the Shepard
/// sum is under `min_shepard` (the point is outside the fluid). Needs a current cell list
/// ([`Solver::prepare_output`]).
pub fn sample(s: &Solver, x: Vector, min_shepard: Real) -> Option<PointSample> {
    let (sum_w, sum_p, sum_v) = kernel_sums(s, x, true);
    if sum_w < min_shepard || sum_w <= 0.0 {
        return None;
    }
    Some(PointSample {
        pressure: sum_p / sum_w,
        velocity: sum_v / sum_w,
        shepard: sum_w,
    })
}

/// Shepard sum sum_b V_b W(x - x_b) over fluid particles at `x` (-).
pub fn shepard_sum(s: &Solver, x: Vector) -> Real {
    kernel_sums(s, x, false).0
}

fn kernel_sums(s: &Solver, x: Vector, values: bool) -> (Real, Real, Vector) {
    let cells = s.cells();
    let k = s.kernel();
    let p = s.particles();
    let x = Vector::new(cells.wrap_x(x.x), x.y);
    let Some((ix, iz)) = cells.cell_coords(x) else {
        return (0.0, 0.0, Vector::ZERO);
    };
    let (mut sw, mut sp, mut sv) = (0.0, 0.0, Vector::ZERO);
    for span in cells.spans(ix, iz, true).as_slice() {
        for b in span.start..span.end {
            let r = cells.min_image(x - p.pos[b]).length();
            let w = k.w(r);
            if w == 0.0 {
                continue;
            }
            let vw = p.mass[b] / p.rho[b] * w;
            sw += vw;
            if values {
                sp += vw * s.pressure(b);
                sv += p.vel[b] * vw;
            }
        }
    }
    (sw, sp, sv)
}

/// Pressure (Pa) at a point `x` on a wall face, from the fluid side: the first-order corrected
/// interpolation of the fluid particles' pressures (as mDBC uses at its ghost nodes,
/// [`crate::boundary::mdbc`]), exact for a linear (hydrostatic) field although the wall cuts the
/// kernel in half, with the Shepard value where the correction is ill-conditioned. None where
/// less than a tenth of a kernel's worth of fluid is near (S V W < 0.1).
pub fn wall_pressure(s: &Solver, x: Vector) -> Option<Real> {
    let cells = s.cells();
    let k = s.kernel();
    let p = s.particles();
    let x = Vector::new(cells.wrap_x(x.x), x.y);
    let (ix, iz) = cells.cell_coords(x)?;
    let mut sums = GhostSums::default();
    for span in cells.spans(ix, iz, true).as_slice() {
        for b in span.start..span.end {
            let d = cells.min_image(p.pos[b] - x);
            let r = d.length();
            let w = k.w(r);
            if w == 0.0 {
                continue;
            }
            let vol = p.mass[b] / p.rho[b];
            sums.add(vol, w, -d * k.f(r), d, s.pressure(b), p.vel[b]);
        }
    }
    sums.value_and_gradient(0.1).map(|(v, _)| v)
}

/// Free-surface elevation (m) on the vertical line at `x`: the highest z in `[z_min, z_max]`
/// where the Shepard sum reaches 0.5, searched downwards in steps of dp/4 and refined by
/// bisection. None where there is no fluid on the line.
pub fn surface_elevation(s: &Solver, x: Real, z_min: Real, z_max: Real) -> Option<Real> {
    let dz = 0.25 * s.config().dp;
    let f = |z: Real| shepard_sum(s, Vector::new(x, z)) - 0.5;
    let mut z = z_max;
    let mut above = f(z);
    while z > z_min {
        let zl = (z - dz).max(z_min);
        let fl = f(zl);
        if above < 0.0 && fl >= 0.0 {
            let (mut lo, mut hi) = (zl, z);
            for _ in 0..30 {
                let mid = 0.5 * (lo + hi);
                if f(mid) >= 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(0.5 * (lo + hi));
        }
        if fl >= 0.0 && zl == z_min {
            return Some(z_max.min(z));
        }
        z = zl;
        above = fl;
    }
    None
}

/// Surge-front position (m): the largest x + dp/2 over fluid particles with
/// `z_min <= z <= z_max` (the edge of the particle's own volume, not its centre), only those of
/// phase `phase` when given; with `leftward` the smallest x - dp/2 instead (a front moving
/// toward -x). None if no fluid particle qualifies.
pub fn surge_front(
    s: &Solver,
    z_min: Real,
    z_max: Real,
    phase: Option<u8>,
    leftward: bool,
) -> Option<Real> {
    let p = s.particles();
    let half = 0.5 * s.config().dp;
    let sel = p.fluid_range().filter(|&i| {
        let z = p.pos[i].y;
        z >= z_min && z <= z_max && phase.is_none_or(|k| p.phase[i] == k)
    });
    if leftward {
        sel.map(|i| p.pos[i].x - half).reduce(Real::min)
    } else {
        sel.map(|i| p.pos[i].x + half).reduce(Real::max)
    }
}
