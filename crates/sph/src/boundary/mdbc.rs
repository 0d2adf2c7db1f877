//! Modified dynamic boundary condition (mDBC; English, Dominguez, Vacondio, Crespo, Stansby,
//! Lind, Chiapponi and Gomez-Gesteira 2021, Comp. Part. Mech. 9:1-15).
//!
//! Each boundary particle b has a ghost node g = r_b + ghost_b, its mirror image across the wall
//! face into the fluid. At g the fluid's density deviation f = rho - rho0 and its gradient come
//! from the first-order corrected (Taylor) interpolation over fluid neighbours f:
//!
//! ```text
//! [ S V W          S V (x_f - x_g) W          S V (z_f - z_g) W        ] [ f_g       ]   [ S V f W    ]
//! [ S V dW/dx      S V (x_f - x_g) dW/dx      S V (z_f - z_g) dW/dx    ] [ df/dx (g) ] = [ S V f dW/dx ]
//! [ S V dW/dz      S V (x_f - x_g) dW/dz      S V (z_f - z_g) dW/dz    ] [ df/dz (g) ]   [ S V f dW/dz ]
//! ```
//!
//! (S = sum over f, V = m_f/rho_f, W = W(r_g - r_f), gradients with respect to r_g), exact for a
//! linear field. The value is extrapolated back: f_b = f_g + (r_b - r_g) . grad f_g, and
//! rho_b = rho0_wall + f_b. Interpolating the deviation rather than the density keeps the wall
//! pressure right next to a lighter or heavier liquid (the Tait pressure is c0^2 (rho - rho0) to
//! first order, whatever rho0). Where the matrix is nearly singular (|det| < [`MIN_DET`]: a ghost
//! node near a free surface or in a thin film) the Shepard value S V f W / S V W is used with no
//! gradient; where the ghost node sees less than [`MIN_SHEPARD`] of a kernel's worth of fluid
//! (it lies outside the fluid, as for particles buried deep in a wall), the particle takes rho0,
//! as English et al. do. As under DBC the density never falls below rho0: a wall does not pull
//! on the fluid.
//!
//! The velocities that the fluid sees at b are built from the Shepard-interpolated ghost
//! velocity: in the viscous terms per [`super::Slip`], in the continuity equation the ghost's
//! normal velocity mirrored (no penetration, see [`BoundaryState`]); the particle's own velocity
//! stays the wall's. (Mirroring the tangential velocity in the continuity equation too, as a
//! full ghost would, lowers the density of fluid sliding along a wall and draws it into the wall:
//! a dam break then leaks through its left wall within 0.15 s.)
//!
//! Dry walls: a boundary particle whose ghost node sees little fluid for the room the walls
//! leave it ([`wetness`] under 1, the wall above a free surface) has the ambient pressure as far
//! as it is dry, and takes part in a fluid neighbour's P_a pressure term only as far as the pair
//! moves relative to each other ([`DRY_REACH_SPEED`]) or comes within [`DRY_REACH`] (the
//! neighbour loop applies the share to both sides of the pair). Otherwise the dry particles
//! above the water line push the top-row fluid particle away from the wall through P_a, and the
//! contact line never comes to rest (docs/physics.md, mDBC, "Dry walls and the free-surface
//! contact line"). A fluid particle compressed past [`DRY_COMPRESSION`] feels dry walls in full.

use super::Slip;
use crate::math::{Real, Vector};

/// Below this determinant the corrected interpolation falls back to Shepard's (-).
pub const MIN_DET: Real = 1e-3;

/// Below this Shepard sum S V W the ghost node counts as outside the fluid (-).
pub const MIN_SHEPARD: Real = 0.3;

/// The kernel sums at one ghost node (see the module documentation).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct GhostSums {
    /// The 3x3 matrix, row by row.
    pub m: [[Real; 3]; 3],
    /// Right-hand side for the density deviation (kg/m^3 times the matrix row's units).
    pub rhs: [Real; 3],
    /// S V v W (m/s).
    pub vel: Vector,
}

impl GhostSums {
    /// Adds one fluid neighbour: volume `vol` (m^2), kernel value `w` (1/m^2), kernel gradient
    /// `gw` with respect to the node (1/m^3), its position minus the node's `d` (m), density
    /// deviation `f` (kg/m^3) and velocity `v` (m/s). (The neighbour loop sums in f32 lanes; this
    /// is the scalar form the probes and tests use.)
    pub fn add(&mut self, vol: Real, w: Real, gw: Vector, d: Vector, f: Real, v: Vector) {
        let rows = [vol * w, vol * gw.x, vol * gw.y];
        for (k, r) in rows.iter().enumerate() {
            self.m[k][0] += r;
            self.m[k][1] += r * d.x;
            self.m[k][2] += r * d.y;
            self.rhs[k] += r * f;
        }
        self.vel += v * (vol * w);
    }

    /// Shepard sum S V W (-).
    pub fn shepard(&self) -> Real {
        self.m[0][0]
    }

    /// The interpolated value and gradient at the node: the corrected solution, the Shepard value
    /// with zero gradient where the matrix is nearly singular, or None where the Shepard sum is
    /// under `min_shepard` (mDBC uses [`MIN_SHEPARD`]).
    pub fn value_and_gradient(&self, min_shepard: Real) -> Option<(Real, Vector)> {
        let s = self.shepard();
        if s.is_nan() || s < min_shepard {
            return None;
        }
        let m = &self.m;
        let det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
        if det.abs() >= MIN_DET {
            // Cramer's rule.
            let b = &self.rhs;
            let col = |k: usize| {
                let mut a = *m;
                for (r, row) in a.iter_mut().enumerate() {
                    row[k] = b[r];
                }
                a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
                    - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
                    + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
            };
            Some((col(0) / det, Vector::new(col(1) / det, col(2) / det)))
        } else {
            Some((self.rhs[0] / s, Vector::ZERO))
        }
    }

    /// The value extrapolated from the node to a point `to_point` away from it (m).
    pub fn extrapolate(&self, to_point: Vector) -> Option<Real> {
        self.value_and_gradient(MIN_SHEPARD)
            .map(|(f, g)| f + g.dot(to_point))
    }
}

/// What the fluid sees at one boundary particle under mDBC.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryState {
    /// Density (kg/m^3), from which the wall phase's equation of state gives the pressure.
    pub rho: Real,
    /// Velocity in the continuity equation (m/s): the wall's, plus, where the fluid at the ghost
    /// node closes on the wall faster than the dead band, the excess normal velocity mirrored (no
    /// penetration: a particle closing on the wall is compressed faster, so its pressure pushes
    /// it back).
    pub v_continuity: Vector,
    /// Velocity in the viscous terms (m/s), per [`Slip`].
    pub v_viscous: Vector,
    /// How wet the ghost node is (0 to 1): [`wetness`] of its Shepard sums. A dry wall particle
    /// (0) takes part in a fluid neighbour's P_a pressure term only within [`DRY_REACH`] or in
    /// proportion to the pair's relative speed ([`DRY_REACH_SPEED`]; module documentation).
    pub wet: Real,
}

/// Ghost nodes whose fluid fraction (see [`wetness`]) runs from `WET_FRACTION.0` to
/// `WET_FRACTION.1` ramp from dry to wet (-). A node on a flat free surface has 0.5 in the
/// continuum; beside a wall on a square lattice the node level with the top fluid row has 0.77
/// to 0.63 (coefh 1.0 to 2.0) and the one dp above it, the first row of wall above the water,
/// 0.24 to 0.37, whatever the wall layer; a node in a wet corner has 1.0
/// (`scripts/wet_fraction.py`).
pub const WET_FRACTION: (Real, Real) = (0.4, 0.6);

/// Below this share of the ghost node's support left free of boundary particles (1 - solid
/// fraction) the node counts as inside the walls and dry (-).
pub const MIN_OPEN: Real = 0.1;

/// The distances (in dp) over which a dry wall particle's share in a fluid neighbour's P_a
/// pressure term ramps from full (closer than `DRY_REACH.0`) to none (beyond `DRY_REACH.1`).
/// A fluid particle at rest beside a wall sits dp from the first wall row, and 1.41 dp from the
/// nearest dry particle above the water line; one at rest coming closer to a dry wall is pushed
/// back from 1.25 dp in.
pub const DRY_REACH: (Real, Real) = (1.0, 1.25);

/// The relative speed, as a fraction of c0, at which a dry wall particle takes its full share in
/// a fluid neighbour's P_a term at any distance (the share rises linearly from 0 at rest): the
/// no-penetration dead band, [`APPROACH_DEADBAND`].
pub const DRY_REACH_SPEED: Real = APPROACH_DEADBAND;

/// The relative compressions (rho - rho0)/rho of a fluid particle over which a dry wall
/// particle's share in its P_a term rises from none to full, whatever the distance and speed: a
/// particle squeezed between dry walls (behind a piston paddle, in a seam) is pushed out as
/// without the rule. At rest a fluid particle is compressed by its depth over coefsound^2 times
/// the still-water depth (at most 1%, at the floor, for coefsound 10 and above), and by less
/// than 0.1% at a free-surface contact line.
pub const DRY_COMPRESSION: (Real, Real) = (0.01, 0.02);

/// The wet fraction (0 to 1) of a ghost node with fluid Shepard sum `s` and solid fraction
/// `solid` (the same sum over the boundary particles): a smooth step over [`WET_FRACTION`] of
/// the fluid fraction s / (1 - solid), the share of the node's support not taken by walls
/// that fluid fills. Dividing by the open share makes the test the same beside a wall, in a
/// corner and in open fluid (the fluid sum alone is 0.42 in a wet floor corner at coefh 1.75,
/// as low as above a free surface). 0 for NaN (a node outside the grid) and where less than
/// [`MIN_OPEN`] of the support is open.
pub fn wetness(s: Real, solid: Real) -> Real {
    let open = 1.0 - solid;
    if s.is_nan() || solid.is_nan() || open < MIN_OPEN {
        return 0.0;
    }
    smooth_step(s / open, WET_FRACTION)
}

/// The dry-wall share's compression term (0 to 1) of a fluid particle with density `rho` and
/// reference density `rho0` (kg/m^3): a smooth step of (rho - rho0)/rho over [`DRY_COMPRESSION`].
pub fn compression_share(rho: Real, rho0: Real) -> Real {
    smooth_step((rho - rho0) / rho, DRY_COMPRESSION)
}

/// 0 below `lo`, 1 above `hi`, 3t^2 - 2t^3 between (t = (x - lo)/(hi - lo)).
fn smooth_step(x: Real, (lo, hi): (Real, Real)) -> Real {
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Below this Shepard sum the ghost node's velocity is not used at all (-).
pub const MIN_SHEPARD_VELOCITY: Real = 1e-3;

/// The no-penetration dead band as a fraction of c0: slower approaches are not mirrored.
pub const APPROACH_DEADBAND: Real = 0.01;

/// A boundary particle's state from its ghost node's sums: `ghost` is the offset from the
/// particle to the node (m), `solid` the node's solid fraction under the dry-wall rule (None:
/// the rule is off and the particle counts as wet), `rho0` the wall's reference density
/// (kg/m^3), `v_wall` the wall's own velocity at the particle (m/s), `deadband` the approach
/// speed below which the normal velocity is not mirrored (m/s; [`APPROACH_DEADBAND`] c0).
/// Under the rule a dry particle is in air: its density falls from the extrapolated one to
/// rho0 with its [`wetness`], rho0 + wet (rho - rho0).
pub fn boundary_state(
    sums: &GhostSums,
    ghost: Vector,
    solid: Option<Real>,
    rho0: Real,
    v_wall: Vector,
    slip: Slip,
    deadband: Real,
) -> BoundaryState {
    let s = sums.shepard();
    let wet = solid.map_or(1.0, |solid| wetness(s, solid));
    let rho = sums
        .extrapolate(-ghost)
        .map(|f| rho0 + f.max(0.0) * wet)
        .unwrap_or(rho0);
    if s.is_nan() || s < MIN_SHEPARD_VELOCITY {
        return BoundaryState {
            rho,
            v_continuity: v_wall,
            v_viscous: v_wall,
            wet,
        };
    }
    let vg = sums.vel / s;
    let n = ghost.normalize_or_zero();
    let mirrored_normal = vg - n * (2.0 * (vg - v_wall).dot(n));
    let v_viscous = match slip {
        Slip::NoSlip => v_wall * 2.0 - vg,
        Slip::FreeSlip => mirrored_normal,
    };
    // Only an approaching flow is mirrored: mirroring a flow that leaves the wall would read as
    // a fast expansion and draw the fluid into the wall. Approaches slower than the dead band
    // (the fluid's acoustic jitter) are left alone, or the one-sided rule would rectify them
    // into a standing overpressure at the wall.
    let approach = ((vg - v_wall).dot(n) + deadband).min(0.0);
    BoundaryState {
        rho,
        v_continuity: v_wall - n * approach,
        v_viscous,
        wet,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::Wendland;

    /// The compression term: 0 up to 1% compression (and for an expanded particle), 1 from 2%,
    /// half at 1.5%, relative to each phase's own rho0.
    #[test]
    fn compression_share_ramps_over_one_to_two_percent() {
        assert_eq!(compression_share(1000.0, 1000.0), 0.0);
        assert_eq!(compression_share(1005.0, 1000.0), 0.0);
        assert_eq!(compression_share(990.0, 1000.0), 0.0);
        assert_eq!(compression_share(1030.0, 1000.0), 1.0);
        // (rho - rho0)/rho = 1.5% halfway.
        let mid = 1000.0 / (1.0 - 0.015);
        assert!((compression_share(mid, 1000.0) - 0.5).abs() < 1e-9);
        // Relative to the phase's own rho0: oil at 850 compressed by 1.5%.
        assert!((compression_share(850.0 / 0.985, 850.0) - 0.5).abs() < 1e-9);
    }

    /// Wetness: 0 for a node outside the grid or inside the walls, 1 from the upper end of the
    /// ramp in fluid fraction, smooth and rising in between; the same fluid sum is wetter where
    /// walls take more of the support.
    #[test]
    fn wetness_ramps_from_dry_to_wet() {
        assert_eq!(wetness(Real::NAN, 0.0), 0.0);
        assert_eq!(wetness(0.5, Real::NAN), 0.0);
        assert_eq!(wetness(0.0, 0.0), 0.0);
        assert_eq!(wetness(WET_FRACTION.0, 0.0), 0.0);
        assert_eq!(wetness(WET_FRACTION.1, 0.0), 1.0);
        assert_eq!(wetness(1.0, 0.0), 1.0);
        assert_eq!(wetness(0.05, 1.0 - 0.5 * MIN_OPEN), 0.0);
        let mid = 0.5 * (WET_FRACTION.0 + WET_FRACTION.1);
        assert!((wetness(mid, 0.0) - 0.5).abs() < 1e-12);
        // A wet corner: the fluid fills the 42% of the support that the walls leave.
        assert_eq!(wetness(0.42, 0.58), 1.0);
        assert!(wetness(0.42, 0.0) < 0.05);
        let mut last = 0.0;
        for k in 0..=100 {
            let f = WET_FRACTION.0 + (WET_FRACTION.1 - WET_FRACTION.0) * k as Real / 100.0;
            let w = wetness(0.5 * f, 0.5);
            assert!(w >= last);
            last = w;
        }
    }

    /// The dry/wet test at a wall beside a free surface and in a wet corner, for every kernel
    /// size the cases use: a tank's left wall (`layers` columns at x < 0, continuing below the
    /// floor) and floor, water filling x > 0 up to z = 20 dp on a square lattice. Every wall
    /// particle level with the top water row is wet, every one a row above it dry, whatever
    /// its layer, and the floor corner's particles wet (the fluid's Shepard sum alone is 0.40 to
    /// 0.59 there, 0.18 to 0.35 a row above the water: no threshold on it can do both).
    #[test]
    fn the_wall_above_the_water_is_dry_and_a_wet_corner_wet_at_every_kernel() {
        let dp = 1.0;
        for (coefh, layers) in [(1.0, 3), (1.2, 3), (1.5, 4), (1.75, 5), (2.0, 6)] {
            let k = Wendland::new(coefh * 2f64.sqrt() * dp);
            let lattice =
                |i: i32, j: i32| Vector::new((i as Real + 0.5) * dp, (j as Real + 0.5) * dp);
            let sums = |g: Vector| {
                let (mut fluid, mut solid) = (0.0, 0.0);
                for i in -layers..40 {
                    for j in -layers..30 {
                        let w = k.w((g - lattice(i, j)).length()) * dp * dp;
                        if i < 0 || j < 0 {
                            solid += w;
                        } else if j < 20 {
                            fluid += w;
                        }
                    }
                }
                (fluid, solid)
            };
            // A wall particle's ghost node is its mirror across the wall's face.
            let wet_at = |b: Vector, ghost: Vector| {
                let (f, s) = sums(b + ghost);
                wetness(f, s)
            };
            for l in 0..layers {
                let x = -(l as Real + 0.5) * dp;
                let ghost = Vector::new(-2.0 * x, 0.0);
                let top = wet_at(Vector::new(x, 19.5 * dp), ghost);
                let above = wet_at(Vector::new(x, 20.5 * dp), ghost);
                assert_eq!(top, 1.0, "coefh {coefh} layer {l}: top row {top}");
                assert_eq!(above, 0.0, "coefh {coefh} layer {l}: row above {above}");
            }
            for (i, j) in [(-1, -1), (-1, 0), (0, -1), (-2, -2), (-1, 1)] {
                let b = lattice(i, j);
                let ghost = Vector::new(
                    if i < 0 { -2.0 * b.x } else { 0.0 },
                    if j < 0 { -2.0 * b.y } else { 0.0 },
                );
                let w = wet_at(b, ghost);
                assert_eq!(w, 1.0, "coefh {coefh} corner particle ({i}, {j}): {w}");
            }
        }
    }

    /// Sums at `g` over a half-plane lattice z > 0 (a wall face at z = 0) of a field f.
    fn half_plane(
        g: Vector,
        f: impl Fn(Vector) -> Real,
        v: impl Fn(Vector) -> Vector,
    ) -> GhostSums {
        let dp = 0.01;
        let k = Wendland::new(1.2 * 2f64.sqrt() * dp);
        let mut s = GhostSums::default();
        for i in -20..20 {
            for j in 0..20 {
                let x = Vector::new((i as Real + 0.5) * dp, (j as Real + 0.5) * dp);
                let r = g - x;
                let w = k.w(r.length());
                if w == 0.0 {
                    continue;
                }
                s.add(dp * dp, w, r * k.f(r.length()), x - g, f(x), v(x));
            }
        }
        s
    }

    /// The corrected interpolation is exact for a linear field even where the kernel is cut by
    /// the wall, so the extrapolated wall value is exact too (hydrostatic pressure is linear).
    #[test]
    fn linear_field_is_extrapolated_exactly() {
        let dp = 0.01;
        let f = |x: Vector| 3.0 - 40.0 * x.y + 7.0 * x.x;
        for depth in [0.5, 1.5, 2.5] {
            let b = Vector::new(0.003, -depth * dp);
            let ghost = Vector::new(0.0, 2.0 * depth * dp);
            let s = half_plane(b + ghost, f, |_| Vector::ZERO);
            let fb = s.extrapolate(-ghost).unwrap();
            assert!((fb - f(b)).abs() < 1e-9, "depth {depth}: {fb} vs {}", f(b));
        }
    }

    /// No-slip mirrors the ghost velocity through the wall's; free-slip keeps the tangential part.
    #[test]
    fn slip_modes() {
        let dp = 0.01;
        let ghost = Vector::new(0.0, dp);
        let s = half_plane(
            Vector::new(0.0, 0.5 * dp),
            |_| 0.0,
            |_| Vector::new(0.2, -0.1),
        );
        let vw = Vector::new(0.05, 0.0);
        let b = boundary_state(&s, ghost, None, 1000.0, vw, Slip::NoSlip, 0.0);
        assert_eq!(b.rho, 1000.0);
        assert!(
            (b.v_viscous - Vector::new(-0.1, 0.1)).length() < 1e-12,
            "{b:?}"
        );
        // Continuity: the wall's tangential velocity, the normal one mirrored.
        assert!(
            (b.v_continuity - Vector::new(0.05, 0.1)).length() < 1e-12,
            "{b:?}"
        );
        let b = boundary_state(&s, ghost, None, 1000.0, vw, Slip::FreeSlip, 0.0);
        assert!(
            (b.v_viscous - Vector::new(0.2, 0.1)).length() < 1e-12,
            "{b:?}"
        );
    }

    /// Under the dry-wall rule a wall particle whose ghost node lies above the free surface
    /// takes rho0 (the air's pressure), however much the extrapolation from the water below
    /// gives (until 2026-12-16 it kept that pressure: ~125 Pa in the oil layer at coefh 1.75);
    /// one whose node is inside the water keeps the extrapolated density; without the rule the
    /// first does too. (Fluid in 0 < z < 0.2 m with a uniform deviation of 5 kg/m^3.)
    #[test]
    fn a_dry_wall_has_the_ambient_density() {
        let dp = 0.01;
        let ghost = Vector::new(2.0 * dp, 0.0);
        let sums = |z: Real| half_plane(Vector::new(0.0, z), |_| 5.0, |_| Vector::ZERO);
        // 0.35 dp above the top of the water the node's Shepard sum is 0.34 (coefh 1.2): enough
        // for the extrapolation (over MIN_SHEPARD), a fluid fraction under WET_FRACTION.0.
        let above = sums(20.35 * dp);
        assert!((MIN_SHEPARD..WET_FRACTION.0).contains(&above.shepard()));
        let state = |s: &GhostSums, solid| {
            boundary_state(s, ghost, solid, 1000.0, Vector::ZERO, Slip::NoSlip, 0.0)
        };
        let dry = state(&above, Some(0.0));
        assert_eq!(dry.wet, 0.0, "{dry:?}");
        assert_eq!(dry.rho, 1000.0);
        let off = state(&above, None);
        assert_eq!(off.wet, 1.0);
        assert!((off.rho - 1005.0).abs() < 1e-9, "{off:?}");
        let inside = state(&sums(10.0 * dp), Some(0.0));
        assert_eq!(inside.wet, 1.0);
        assert!((inside.rho - 1005.0).abs() < 1e-9, "{inside:?}");
    }

    /// A node outside the fluid gives rho0 and the wall velocity; suction is clipped to rho0.
    #[test]
    fn outside_the_fluid_and_suction() {
        let s = GhostSums::default();
        let vw = Vector::new(0.3, 0.0);
        assert_eq!(
            boundary_state(&s, Vector::Y, Some(0.0), 1000.0, vw, Slip::NoSlip, 0.0),
            BoundaryState {
                rho: 1000.0,
                v_continuity: vw,
                v_viscous: vw,
                wet: 0.0,
            }
        );
        let s = half_plane(Vector::new(0.0, 0.005), |_| -2.0, |_| Vector::ZERO);
        let b = boundary_state(
            &s,
            Vector::new(0.0, 0.01),
            None,
            1000.0,
            vw,
            Slip::NoSlip,
            0.0,
        );
        assert_eq!(b.rho, 1000.0);
    }
}
