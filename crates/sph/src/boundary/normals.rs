//! Ghost nodes from the geometry: the mirror image of every boundary particle across the nearest
//! wall face, computed from the shapes the case describes, with nothing for the user to supply.
//!
//! A wall face is a chain of straight segments and circular arcs (a [`Surface`]). A boundary
//! particle's ghost node is g = 2 q - r_b, with q the nearest point on a face: on a flat wall
//! q is the foot of the perpendicular; in a corner of the fluid (a tank's corner, where the wall
//! wraps round the fluid) q is the corner point itself, so the corner block's particles mirror
//! through the corner into the fluid; at a corner of the wall (a step's edge) q lies on one of
//! the two faces and the mirror lands in the fluid beside it. Where several walls meet (a slope
//! laid on a tank floor), the nearest face can be buried inside another wall; a ghost node that
//! lands among boundary particles (closer than 0.75 dp to one) or outside the box that holds all
//! the particles (more than dp/2 beyond it: below a floor) is then rejected in favour of the
//! next-nearest face (any segment or arc of any wall or body), if that lies within 1.5 dp of the
//! nearest. A particle with no such face
//! keeps the nearest one; mDBC gives it rho0 if its ghost sees no fluid.
//!
//! A wall or body thinner than twice the kernel's reach and wet on one side only (a piston
//! paddle with dry space behind it) would split: the particles nearer its dry face mirror into
//! the dry side, see no fluid and hold rho0, and the fluid on the wet side, whose kernel reaches
//! them, is pushed from the wall by only part of the thickness it needs (the `waves` case at
//! dp = 0.025 m, a 4-particle paddle at a reach of 4.95 dp, leaked water through the paddle from
//! 0.15 s). So a particle whose ghost lands where no fluid starts mirrors instead across a face
//! on its other side (facing the other way) whose ghost does land in fluid, if the first fluid
//! row beyond that face, half a spacing out, lies within the kernel's reach of it.
//!
//! For moving walls and bodies the offsets are computed once, in the initial position, and turn
//! with the body.

use crate::math::{Real, Vector};
use std::collections::HashMap;

/// One piece of a wall face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Primitive {
    /// A straight segment between two points (m).
    Segment(Vector, Vector),
    /// A circular arc: centre (m), radius (m), start angle and signed sweep (rad, counter-
    /// clockwise positive, angles from the +x axis).
    Arc {
        /// Centre (m).
        center: Vector,
        /// Radius (m).
        radius: Real,
        /// Start angle (rad).
        start: Real,
        /// Signed sweep (rad).
        sweep: Real,
    },
}

impl Primitive {
    /// The point of the primitive nearest to `p` (m).
    pub fn nearest(&self, p: Vector) -> Vector {
        match *self {
            Primitive::Segment(a, b) => {
                let ab = b - a;
                let l2 = ab.length_squared();
                if l2 == 0.0 {
                    return a;
                }
                a + ab * ((p - a).dot(ab) / l2).clamp(0.0, 1.0)
            }
            Primitive::Arc {
                center,
                radius,
                start,
                sweep,
            } => {
                let at = |ang: Real| center + Vector::new(ang.cos(), ang.sin()) * radius;
                let d = p - center;
                let (e0, e1) = (at(start), at(start + sweep));
                if d.length_squared() == 0.0 {
                    return e0;
                }
                // Angle of p measured from the start, in the sweep's direction.
                let ang = d.y.atan2(d.x);
                let tau = std::f64::consts::TAU;
                let rel = ((ang - start) * sweep.signum()).rem_euclid(tau);
                if rel <= sweep.abs() {
                    center + d.normalize() * radius
                } else if (p - e0).length_squared() < (p - e1).length_squared() {
                    e0
                } else {
                    e1
                }
            }
        }
    }
}

/// The faces of one wall or body: the lines the fluid must not cross.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Surface {
    /// The pieces, in any order.
    pub parts: Vec<Primitive>,
}

impl Surface {
    /// A chain of segments through `points` (m), closed back to the first point if `closed`.
    pub fn polyline(points: &[Vector], closed: bool) -> Self {
        let mut parts: Vec<Primitive> = points
            .windows(2)
            .map(|w| Primitive::Segment(w[0], w[1]))
            .collect();
        if closed && points.len() > 2 {
            parts.push(Primitive::Segment(points[points.len() - 1], points[0]));
        }
        Surface { parts }
    }

    /// The nearest point of the surface to `p` and its distance (m); None for an empty surface.
    pub fn nearest(&self, p: Vector) -> Option<(Vector, Real)> {
        self.parts
            .iter()
            .map(|q| {
                let n = q.nearest(p);
                (n, (p - n).length())
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// A hash grid of points for "is there a point within r of this one" queries while particles
/// and ghost nodes are built (not for the run: the cell list does that).
pub struct PointHash {
    cell: Real,
    map: HashMap<(i64, i64), Vec<usize>>,
    pts: Vec<Vector>,
}

impl PointHash {
    /// An empty grid with cells of side `cell` (m).
    pub fn new(cell: Real) -> Self {
        PointHash {
            cell,
            map: HashMap::new(),
            pts: Vec::new(),
        }
    }
    fn key(&self, p: Vector) -> (i64, i64) {
        (
            (p.x / self.cell).floor() as i64,
            (p.y / self.cell).floor() as i64,
        )
    }
    /// Adds a point (m).
    pub fn insert(&mut self, p: Vector) {
        let k = self.key(p);
        self.map.entry(k).or_default().push(self.pts.len());
        self.pts.push(p);
    }
    /// The first stored point within `r` (r <= cell) of `p`.
    pub fn near(&self, p: Vector, r: Real) -> Option<Vector> {
        let (kx, kz) = self.key(p);
        for dx in -1..=1 {
            for dz in -1..=1 {
                if let Some(v) = self.map.get(&(kx + dx, kz + dz)) {
                    for &i in v {
                        if (self.pts[i] - p).length() < r {
                            return Some(self.pts[i]);
                        }
                    }
                }
            }
        }
        None
    }
}

/// Where the fluid starts, for choosing between the two faces of a thin wall (module
/// documentation): the initial fluid particles and the kernel's reach 2h (m).
pub struct FluidStart<'a> {
    /// The initial fluid particles, hashed by position.
    pub fluid: &'a PointHash,
    /// The kernel's support radius 2h (m).
    pub reach: Real,
}

/// Offsets from every boundary particle at `pos` to its ghost node (m), for walls with faces
/// `surfaces` and particle spacing `dp` (m); `region` (lower-left and upper-right corners, m) is
/// the box that holds all the case's particles, outside which a mirror does not count as clear;
/// `start`, where given, lets a particle of a thin wall wet on one side mirror into the wet side.
/// See the module documentation for the rules.
pub fn ghost_offsets(
    pos: &[Vector],
    surfaces: &[Surface],
    dp: Real,
    region: (Vector, Vector),
    start: Option<&FluidStart>,
) -> Vec<Vector> {
    let mut grid = PointHash::new(dp);
    for p in pos {
        grid.insert(*p);
    }
    let (lo, hi) = (region.0 - 0.5 * dp, region.1 + 0.5 * dp);
    let clear =
        |g: Vector| g.cmpge(lo).all() && g.cmple(hi).all() && grid.near(g, 0.75 * dp).is_none();
    pos.iter()
        .map(|&p| {
            // Every piece of every face is a candidate: the next-nearest face may be another
            // side of the same outline (a paddle's front face for a floor particle under it).
            let mut cands: Vec<(Vector, Real)> = surfaces
                .iter()
                .flat_map(|s| s.parts.iter())
                .map(|q| {
                    let n = q.nearest(p);
                    (n, (p - n).length())
                })
                .collect();
            cands.sort_by(|a, b| a.1.total_cmp(&b.1));
            let Some(&(q0, d0)) = cands.first() else {
                return Vector::ZERO;
            };
            let chosen = cands
                .iter()
                .take_while(|c| c.1 <= d0 + 1.5 * dp)
                .find(|c| clear(c.0 * 2.0 - p))
                .map(|c| c.0)
                .unwrap_or(q0);
            // A thin wall wet on its other side: mirror into the fluid across that face.
            let wet = |g: Vector, s: &FluidStart| s.fluid.near(g, dp).is_some();
            let chosen = match start {
                Some(s) if !wet(chosen * 2.0 - p, s) => cands
                    .iter()
                    .take_while(|c| c.1 + 0.5 * dp < s.reach)
                    .find(|c| {
                        let g = c.0 * 2.0 - p;
                        (c.0 - p).dot(chosen - p) < 0.0 && clear(g) && wet(g, s)
                    })
                    .map_or(chosen, |c| c.0),
                _ => chosen,
            };
            (chosen - p) * 2.0
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_points_on_segments_and_arcs() {
        let s = Primitive::Segment(Vector::ZERO, Vector::new(1.0, 0.0));
        assert_eq!(s.nearest(Vector::new(0.3, -0.2)), Vector::new(0.3, 0.0));
        assert_eq!(s.nearest(Vector::new(-0.5, 0.5)), Vector::ZERO);
        // Quarter circle of radius 1 from angle 0 to pi/2.
        let a = Primitive::Arc {
            center: Vector::ZERO,
            radius: 1.0,
            start: 0.0,
            sweep: std::f64::consts::FRAC_PI_2,
        };
        let q = a.nearest(Vector::new(2.0, 2.0));
        assert!((q - Vector::splat(0.5f64.sqrt())).length() < 1e-12);
        // Outside the sweep: the nearer end.
        assert!((a.nearest(Vector::new(1.0, -0.5)) - Vector::new(1.0, 0.0)).length() < 1e-12);
        // Clockwise sweep, same arc traversed the other way.
        let b = Primitive::Arc {
            center: Vector::ZERO,
            radius: 1.0,
            start: std::f64::consts::FRAC_PI_2,
            sweep: -std::f64::consts::FRAC_PI_2,
        };
        assert!((b.nearest(Vector::new(2.0, 2.0)) - q).length() < 1e-12);
    }

    /// A paddle reaching through a floor (particles overlapping the floor's): no ghost node is
    /// put below the floor through the paddle's bottom corner (outside the particles' box), and
    /// the paddle's wetted front column mirrors across its front face into the water.
    #[test]
    fn no_ghost_below_the_floor_beside_a_sunk_paddle() {
        let dp = 0.1;
        let mut pos = vec![];
        // Floor: 4 rows under z = 0, from x = -1 to 1.
        for i in -10..10 {
            for j in -4..0 {
                pos.push(Vector::new((i as Real + 0.5) * dp, (j as Real + 0.5) * dp));
            }
        }
        let n_floor = pos.len();
        // Paddle: x in [-0.5, 0], z in [-0.4, 1.0], on the same lattice.
        for i in -5..0 {
            for j in -4..10 {
                pos.push(Vector::new((i as Real + 0.5) * dp, (j as Real + 0.5) * dp));
            }
        }
        let floor = Surface::polyline(&[Vector::new(-1.0, 0.0), Vector::new(1.0, 0.0)], false);
        let paddle = Surface::polyline(
            &[
                Vector::new(-0.5, -0.4),
                Vector::new(0.0, -0.4),
                Vector::new(0.0, 1.0),
                Vector::new(-0.5, 1.0),
            ],
            true,
        );
        let region = (Vector::new(-0.95, -0.35), Vector::new(0.95, 1.0));
        let g = ghost_offsets(&pos, &[floor, paddle.clone()], dp, region, None);
        // The floor's bottom-row particle beside the paddle's bottom corner: its mirror through
        // the corner, (-0.05, -0.45), lies below the particles' box.
        let i = pos[..n_floor]
            .iter()
            .position(|p| (p.x - 0.05).abs() < 1e-9 && (p.y + 0.35).abs() < 1e-9)
            .unwrap();
        let gh = pos[i] + g[i];
        assert!(gh.y > -0.4 + 1e-9, "ghost {gh} below the floor");
        let gp = ghost_offsets(&pos, &[paddle], dp, region, None);
        for (p, o) in pos.iter().zip(&gp).skip(n_floor) {
            if (p.x + 0.05).abs() < 1e-9 && p.y > 0.0 && p.y < 0.9 {
                let gh = *p + *o;
                assert!(
                    (gh.x - 0.05).abs() < 1e-12 && (gh.y - p.y).abs() < 1e-12,
                    "{p} -> {gh}"
                );
            }
        }
    }

    /// A paddle four particles thick with water in front and dry space behind: with the fluid's
    /// start given, the columns nearer its back face mirror across the front face into the water
    /// as far as the kernel reaches them (2h = 3.2 dp here: the first three columns), the fourth
    /// keeps its back-face mirror; with water on both sides every column mirrors to its own side.
    /// (The top and bottom rows mirror across the top and bottom faces, as any corner does.)
    #[test]
    fn a_thin_paddle_wet_on_one_side_mirrors_into_the_water() {
        let dp = 0.1;
        let paddle = Surface::polyline(
            &[
                Vector::new(-0.4, 0.0),
                Vector::new(0.0, 0.0),
                Vector::new(0.0, 1.0),
                Vector::new(-0.4, 1.0),
            ],
            true,
        );
        let pos: Vec<Vector> = (0..4)
            .flat_map(|i| {
                (1..9).map(move |j| Vector::new(-(i as Real + 0.5) * dp, (j as Real + 0.5) * dp))
            })
            .collect();
        let water = |xs: std::ops::Range<i32>| {
            let mut hash = PointHash::new(dp);
            for i in xs {
                for j in 0..10 {
                    hash.insert(Vector::new((i as Real + 0.5) * dp, (j as Real + 0.5) * dp));
                }
            }
            hash
        };
        let region = (Vector::new(-1.0, 0.0), Vector::new(1.0, 1.0));
        let front = water(0..10);
        let start = FluidStart {
            fluid: &front,
            reach: 3.2 * dp,
        };
        let g = ghost_offsets(
            &pos,
            std::slice::from_ref(&paddle),
            dp,
            region,
            Some(&start),
        );
        for (p, o) in pos.iter().zip(&g) {
            let gh = *p + *o;
            let column = (-p.x / dp).floor() as i32;
            let expect = if column < 3 { -p.x } else { -0.8 - p.x };
            assert!(
                (gh.x - expect).abs() < 1e-12 && (gh.y - p.y).abs() < 1e-12,
                "{p} -> {gh}"
            );
        }
        // Without the start, or with water behind too, the back two columns mirror backward.
        let both = water(-10..10);
        let wet_both = FluidStart {
            fluid: &both,
            reach: 3.2 * dp,
        };
        for s in [None, Some(&wet_both)] {
            let g = ghost_offsets(&pos, std::slice::from_ref(&paddle), dp, region, s);
            for (p, o) in pos.iter().zip(&g) {
                let gh = *p + *o;
                let expect = if p.x > -0.2 { -p.x } else { -0.8 - p.x };
                assert!((gh.x - expect).abs() < 1e-12, "{p} -> {gh}");
            }
        }
    }

    /// A tank's corner block: floor and side particles mirror across their faces, the corner
    /// particles through the corner point; every ghost node lands in the fluid (x > 0, z > 0).
    #[test]
    fn tank_corner_ghosts_land_in_the_fluid() {
        let dp = 0.1;
        let surf = Surface::polyline(
            &[Vector::new(0.0, 1.0), Vector::ZERO, Vector::new(1.0, 0.0)],
            false,
        );
        let mut pos = vec![];
        for i in -3..10 {
            for j in -3..10 {
                if i < 0 || j < 0 {
                    pos.push(Vector::new((i as Real + 0.5) * dp, (j as Real + 0.5) * dp));
                }
            }
        }
        let g = ghost_offsets(
            &pos,
            &[surf],
            dp,
            (Vector::splat(-0.3), Vector::splat(1.0)),
            None,
        );
        for (p, o) in pos.iter().zip(&g) {
            let gh = *p + *o;
            assert!(gh.x > 0.0 && gh.y > 0.0, "{p} -> {gh}");
            if p.x < 0.0 && p.y < 0.0 {
                assert!((gh + *p).length() < 1e-12, "corner particle {p} -> {gh}");
            } else if p.x < 0.0 {
                assert!((gh.y - p.y).abs() < 1e-12 && (gh.x + p.x).abs() < 1e-12);
            }
        }
    }
}
