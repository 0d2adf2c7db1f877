//! Builds particles and the solver configuration from a validated case.

use crate::boom::offset_line;
use crate::case::{Body, Case, DofSpec, FluidShape, WallShape};
use anyhow::{bail, Result};
use sph::bodies::{polygon_properties, BodyDef, DampingZone, Dof, Motion};
use sph::boundary::normals::{ghost_offsets, FluidStart, PointHash, Primitive, Surface};
use sph::boundary::Slip;
use sph::boundary::WallModel;
use sph::eos::{Phase, Tait};
use sph::forces::{DensityDiffusion, Viscosity};
use sph::integrate::TimeStepControl;
use sph::math::{Aabb, Real, Vector};
use sph::particles::{Kind, ParticleInit, Particles, NO_OBJECT};
use sph::rheology::{Hbp, Rheology};
use sph::shifting::Shifting;
use sph::solver::SolverConfig;
use sph::waves::PistonWaves;

/// A case turned into particles and solver settings.
pub struct Setup {
    /// Solver settings.
    pub config: SolverConfig,
    /// Initial particles.
    pub particles: Particles,
    /// Names of the phases, in phase-index order.
    pub phase_names: Vec<String>,
    /// Still-water depth used for c0 (m).
    pub depth: Real,
    /// Things a user should know (shown by `check` and at the start of `run`).
    pub warnings: Vec<String>,
    /// The waves each wave-making body makes: (body name, waves).
    pub waves: Vec<(String, PistonWaves)>,
}

/// The outline of a body (m), counter-clockwise for a box.
pub fn body_outline(b: &Body) -> Vec<Vector> {
    match b.shape.as_str() {
        "box" => {
            let (lo, hi) = (v(b.min.unwrap_or_default()), v(b.max.unwrap_or_default()));
            vec![lo, Vector::new(hi.x, lo.y), hi, Vector::new(lo.x, hi.y)]
        }
        "polyline" => {
            let c: Vec<Vector> = b.points.iter().flatten().map(|p| v(*p)).collect();
            let mut out = offset_line(&c, 0.5 * b.thickness);
            out.extend(offset_line(&c, -0.5 * b.thickness).into_iter().rev());
            out
        }
        _ => b.points.iter().flatten().map(|p| v(*p)).collect(),
    }
}

fn outline_arr(pts: &[Vector]) -> Vec<[f64; 2]> {
    pts.iter().map(|p| [p.x, p.y]).collect()
}

/// The particles of a body. A box: the points lo + (i + 1/2) dp of a lattice aligned with its
/// lower-left corner lo (so that its rows lie dp/2 inside its faces), all of them or those within
/// `layers` dp of the face. A polygon: rows parallel to its faces (`polygon_rows`), `layers` of
/// them, or when it is filled (`layers = 0`) `face_rows` of them and the lattice inside those. A
/// polyline: rows parallel to its centre line across its thickness.
fn body_points(b: &Body, dp: Real, face_rows: u32) -> Vec<Vector> {
    if let Some(p) = &b.particles {
        return p.clone();
    }
    if b.shape == "polyline" {
        // Rows parallel to the centre line, dp apart across the thickness, each spaced about dp
        // along its (mitred) offset line.
        let c: Vec<Vector> = b.points.iter().flatten().map(|p| v(*p)).collect();
        let rows = ((b.thickness / dp).round() as i64).max(2);
        let mut out = Vec::new();
        for k in 0..rows {
            let o = -0.5 * b.thickness + (k as Real + 0.5) * b.thickness / rows as Real;
            let line = offset_line(&c, o);
            for w in line.windows(2) {
                let len = (w[1] - w[0]).length();
                let m = ((len / dp).round() as i64).max(1);
                for j in 0..m {
                    out.push(w[0] + (w[1] - w[0]) * ((j as Real + 0.5) / m as Real));
                }
            }
        }
        return out;
    }
    let region = BodyRegion::new(&body_outline(b));
    let (lo, hi) = bounds(&region.poly);
    let mut out = Vec::new();
    // A polygon's faces need not lie along the lattice: its rows follow the faces, so that every
    // face has particles dp/2, 3 dp/2, ... inside it as a box's have (on a lattice a slanted face
    // is a staircase; docs/validation.md, section 13, compares the two on a heeled box).
    let lattice_from = if b.shape == "polygon" {
        let rows = if b.layers > 0 { b.layers } else { face_rows };
        out = polygon_rows(&region, dp, rows);
        if b.layers > 0 {
            return out;
        }
        rows as Real * dp
    } else {
        -1.0
    };
    let n = ((hi - lo) / dp - Vector::splat(1e-6)).ceil();
    for i in 0..n.x as i64 {
        for j in 0..n.y as i64 {
            let p = lo + Vector::new((i as Real + 0.5) * dp, (j as Real + 0.5) * dp);
            if !region.contains(p) {
                continue;
            }
            if b.layers > 0 && region.depth(p) > b.layers as Real * dp {
                continue;
            }
            if region.depth(p) <= lattice_from {
                continue;
            }
            out.push(p);
        }
    }
    out
}

/// `rows` rows of particles parallel to the faces of a polygon, the k-th at depth (k + 1/2) dp:
/// each face's line moved inward by that depth, cut where it meets its neighbours' (a mitred
/// inward offset), with particles from one corner to the next about dp apart, the corner
/// included. A face that the offset consumes (short faces at depth) is skipped, and a point that
/// lies nearer another face than its row's depth is dropped. Either orientation.
fn polygon_rows(region: &BodyRegion, dp: Real, rows: u32) -> Vec<Vector> {
    let poly: Vec<Vector> = region.poly.iter().map(|p| v(*p)).collect();
    let n = poly.len();
    let area2: Real = (0..n).map(|i| poly[i].perp_dot(poly[(i + 1) % n])).sum();
    let turn = area2.signum();
    let dirs: Vec<Vector> = (0..n)
        .map(|i| (poly[(i + 1) % n] - poly[i]).normalize_or_zero())
        .collect();
    // Inward normals: to the left of the direction of travel for a counter-clockwise outline.
    let inward: Vec<Vector> = dirs.iter().map(|t| t.perp() * turn).collect();
    let mut out = Vec::new();
    for k in 0..rows {
        let d = (k as Real + 0.5) * dp;
        // Corner i of the offset outline: where offset faces i - 1 and i meet.
        let corners: Vec<Vector> = (0..n)
            .map(|i| {
                let j = (i + n - 1) % n;
                let (a, ta) = (poly[j] + inward[j] * d, dirs[j]);
                let (b, tb) = (poly[i] + inward[i] * d, dirs[i]);
                let den = ta.perp_dot(tb);
                if den.abs() < 1e-12 {
                    b
                } else {
                    a + ta * ((b - a).perp_dot(tb) / den)
                }
            })
            .collect();
        for i in 0..n {
            let (a, b) = (corners[i], corners[(i + 1) % n]);
            let len = (b - a).dot(dirs[i]);
            if dirs[i] == Vector::ZERO || len <= 1e-9 * dp {
                continue;
            }
            let m = ((len / dp).round() as i64).max(1);
            for j in 0..m {
                let p = a + (b - a) * (j as Real / m as Real);
                if region.depth(p) >= d - 0.25 * dp {
                    out.push(p);
                }
            }
        }
    }
    out
}

/// Warnings for bodies whose prescribed motion would carry them into a wall or another body
/// during the run (0 to `end` s): a towed boom that reaches the wave maker, a paddle driven
/// into the tank's end. Each moving body's particles are followed along its prescribed x and z
/// motions (free and locked degrees of freedom taken as still, a prescribed rotation ignored),
/// in steps of at most dp/4 of relative travel (at most 200,000 steps), against every other solid's particles (a
/// driven body's along its own motion); the first time two particles come closer than 0.75
/// dp (each sits dp/2 inside its solid's face: the faces overlap by dp/4) is reported. A pair
/// already that close at t = 0 is not judged; a body resting on a wall, faces touching, has its
/// particles dp from the wall's and is judged.
pub fn prescribed_contacts(c: &Case, bodies: &[BodyDef], p: &Particles, end: Real) -> Vec<String> {
    let dp = c.dp;
    let n_walls = c.geometry.wall.len();
    // A body's prescribed (displacement, velocity) in x and z at t; a wall's are zero.
    let motion = |k: Option<usize>, t: Real| -> (Vector, Vector) {
        let Some(b) = k.map(|k| &bodies[k]) else {
            return (Vector::ZERO, Vector::ZERO);
        };
        let at = |d: &Dof| match d {
            Dof::Prescribed(m) => {
                let (x, v, _) = m.at(t);
                (x, v)
            }
            _ => (0.0, 0.0),
        };
        let (x, z) = (at(&b.dofs[0]), at(&b.dofs[1]));
        (Vector::new(x.0, z.0), Vector::new(x.1, z.1))
    };
    let shift = |k: Option<usize>, t: Real| motion(k, t).0;
    let speed = |k: Option<usize>, t: Real| motion(k, t).1.length();
    let moves = |b: &BodyDef| {
        b.dofs[..2].iter().any(|d| match d {
            Dof::Prescribed(m) => (0..=64).any(|i| m.at(end * i as Real / 64.0).0 != 0.0),
            _ => false,
        })
    };
    // Solids by object index: walls first, then bodies (as setup numbers them).
    let n_obj = n_walls + bodies.len();
    let body_of = |o: usize| (o >= n_walls).then(|| o - n_walls);
    let name = |o: usize| match body_of(o) {
        None => format!("geometry.wall[{o}]"),
        Some(k) if c.boom.is_some() && bodies[k].name == crate::boom::BOOM_BODY => {
            "the boom".to_string()
        }
        Some(k) => format!("bodies.{}", bodies[k].name),
    };
    let mut pts: Vec<Vec<Vector>> = vec![Vec::new(); n_obj];
    for i in 0..p.n_bound {
        let o = p.object[i] as usize;
        if o < n_obj {
            pts[o].push(p.pos[i]);
        }
    }
    let hashes: Vec<PointHash> = pts
        .iter()
        .map(|v| {
            let mut h = PointHash::new(dp);
            for q in v {
                h.insert(*q);
            }
            h
        })
        .collect();
    // Each solid's bounding box (m): a displaced pair whose boxes are more than dp apart
    // cannot touch, and its particles are not searched.
    let boxes: Vec<(Vector, Vector)> = pts
        .iter()
        .map(|v| {
            v.iter().fold(
                (
                    Vector::splat(Real::INFINITY),
                    Vector::splat(Real::NEG_INFINITY),
                ),
                |(lo, hi), q| (lo.min(*q), hi.max(*q)),
            )
        })
        .collect();
    // Every contact: (time, moving body's object, other object, where).
    let mut hits: Vec<(Real, usize, usize, Vector)> = Vec::new();
    for (k, b) in bodies.iter().enumerate() {
        if !moves(b) {
            continue;
        }
        let ob = b.object as usize;
        for oj in (0..n_obj).filter(|&o| o != ob && !pts[o].is_empty()) {
            let kj = body_of(oj);
            let touch = |t: Real| {
                let d = shift(Some(k), t) - shift(kj, t);
                let ((alo, ahi), (blo, bhi)) = (boxes[ob], boxes[oj]);
                let apart = (alo + d - bhi).max(blo - (ahi + d));
                if apart.x > dp || apart.y > dp {
                    return None;
                }
                pts[ob].iter().find_map(|q| {
                    hashes[oj]
                        .near(*q + d, 0.75 * dp)
                        .map(|_| *q + shift(Some(k), t))
                })
            };
            if touch(0.0).is_some() {
                continue;
            }
            let mut t = 0.0;
            while t < end {
                let v = speed(Some(k), t) + speed(kj, t);
                // At most dp/4 of relative travel per step (the speed is smooth or piecewise
                // constant), no fewer than 2000 steps over the run, and no more than 200,000
                // (a run of days at speed would be checked more coarsely).
                let dt = (0.25 * dp / v.max(1e-12))
                    .min(end / 2000.0)
                    .max(end / 200_000.0);
                t = (t + dt).min(end);
                if let Some(q) = touch(t) {
                    hits.push((t, ob, oj, q));
                    break;
                }
            }
        }
    }
    // The first contact of each moving body, and a pair of moving bodies once.
    // At one time, the body that has travelled further first (the boom that reaches a
    // paddle, not the paddle).
    let travel = |o: usize, t: Real| shift(body_of(o), t).length();
    hits.sort_by(|a, b| {
        a.0.total_cmp(&b.0)
            .then(travel(b.1, b.0).total_cmp(&travel(a.1, a.0)))
    });
    let mut seen = Vec::new();
    let mut out = Vec::new();
    for (t, ob, oj, q) in hits {
        if seen.contains(&ob) {
            continue;
        }
        seen.push(ob);
        let other_moves = body_of(oj).is_some_and(|j| moves(&bodies[j]));
        if other_moves {
            if seen.contains(&oj) {
                continue;
            }
            seen.push(oj);
        }
        let (a, b) = (name(ob), name(oj));
        out.push(if other_moves {
            format!(
                "{a} meets {b} at t = {t:.2} s near ({}, {}) m: their prescribed motions bring them into each other (by dp/4) before time.end = {end} s; start them further apart, or end the run sooner",
                len(q.x),
                len(q.y)
            )
        } else {
            format!(
                "{a} meets {b} at t = {t:.2} s near ({}, {}) m: its prescribed motion brings it into {b} (by dp/4) before time.end = {end} s; start it further away, or end the run sooner",
                len(q.x),
                len(q.y)
            )
        });
    }
    out
}

/// The solver's motion for one degree of freedom; a wave maker's waves are pushed to `waves`.
fn dof_of(spec: &DofSpec, g: Real, name: &str, waves: &mut Vec<(String, PistonWaves)>) -> Dof {
    match spec {
        DofSpec::Free => Dof::Free,
        DofSpec::Locked => Dof::Locked,
        DofSpec::Tow { speed, ramp } => Dof::Prescribed(Motion::Tow {
            speed: *speed,
            ramp: *ramp,
        }),
        DofSpec::Sine {
            amplitude,
            period,
            phase,
            ramp,
        } => Dof::Prescribed(Motion::Sine {
            amplitude: *amplitude,
            omega: std::f64::consts::TAU / period,
            phase: phase.to_radians(),
            ramp: *ramp,
        }),
        DofSpec::Waves {
            height,
            period,
            depth,
            ramp_periods,
        } => {
            let w = PistonWaves::new(*height, *period, *depth, g);
            waves.push((name.to_string(), w));
            Dof::Prescribed(Motion::Sine {
                amplitude: w.paddle_amplitude(),
                omega: w.omega(),
                phase: 0.0,
                ramp: ramp_periods * period,
            })
        }
        DofSpec::Table { points } => {
            Dof::Prescribed(Motion::Table(points.iter().map(|p| (p[0], p[1])).collect()))
        }
    }
}

/// A length (m) for messages: four decimals, or scientific notation below 0.01 m.
fn len(x: f64) -> String {
    if x == 0.0 || x.abs() >= 0.01 {
        format!("{x:.4}")
    } else {
        format!("{x:.3e}")
    }
}

/// The number of whole lattice cells of side `dp` (m) in a length `len` (m): a length within
/// 1e-6 cells of a whole number counts as that number, so a spacing typed to a dozen digits
/// (dp = 0.0166666666667 for 1/60) still fills a 12 m tank to its wall (720 columns, not 719
/// and a gap of one spacing), and any other length is rounded down.
pub fn lattice_cells(len: Real, dp: Real) -> i64 {
    let n = len / dp;
    if (n - n.round()).abs() <= 1e-6 {
        n.round() as i64
    } else {
        n.floor() as i64
    }
}

fn v(a: [f64; 2]) -> Vector {
    Vector::new(a[0], a[1])
}

/// Rough particle count of the case, computed before any particle is made.
pub fn estimate_particles(c: &Case) -> f64 {
    let dp = c.dp;
    let mut n = 0.0;
    for f in &c.geometry.fluid {
        n += match f {
            FluidShape::Box { min, max, .. } => {
                ((max[0] - min[0]) / dp + 1.0) * ((max[1] - min[1]) / dp + 1.0)
            }
            FluidShape::Polygon { points, .. } => {
                let (lo, hi) = bounds(points);
                ((hi.x - lo.x) / dp + 1.0) * ((hi.y - lo.y) / dp + 1.0)
            }
        };
    }
    for w in &c.geometry.wall {
        n += match w {
            WallShape::Tank {
                min, max, layers, ..
            } => {
                2.0 * ((max[0] - min[0]) + (max[1] - min[1])) / dp * (*layers as f64 + 1.0)
                    + 4.0 * (*layers as f64).powi(2)
            }
            WallShape::Box { min, max } => {
                ((max[0] - min[0]) / dp + 1.0) * ((max[1] - min[1]) / dp + 1.0)
            }
            WallShape::Polyline { points, layers, .. } => {
                let len: f64 = points
                    .windows(2)
                    .map(|w| (v(w[1]) - v(w[0])).length())
                    .sum();
                (len / dp + 2.0) * (*layers as f64 + 1.0)
            }
            WallShape::Arc {
                radius,
                start,
                end,
                layers,
                ..
            } => {
                let r = radius + *layers as f64 * dp;
                ((end - start).abs().to_radians() * r / dp + 2.0) * (*layers as f64 + 1.0)
            }
        };
    }
    // The boom counted from its settings, not built: at a dp far too small the building
    // alone would take all the memory there is.
    if let Some(b) = &c.boom {
        n += b.particle_count(dp);
    }
    for b in &c.bodies {
        if let Some(p) = &b.particles {
            n += p.len() as f64;
            continue;
        }
        let pts = body_outline(b);
        let (area, _, _) = polygon_properties(&pts);
        n += if b.layers > 0 {
            let perim: f64 = (0..pts.len())
                .map(|i| (pts[(i + 1) % pts.len()] - pts[i]).length())
                .sum();
            (perim / dp * b.layers as f64).min(area / (dp * dp))
        } else {
            area / (dp * dp)
        };
    }
    n
}

fn bounds(points: &[[f64; 2]]) -> (Vector, Vector) {
    let mut lo = Vector::splat(f64::INFINITY);
    let mut hi = Vector::splat(f64::NEG_INFINITY);
    for p in points {
        lo = lo.min(v(*p));
        hi = hi.max(v(*p));
    }
    (lo, hi)
}

/// A body's outline as a region of the plane, for "is this point in the body" at set-up.
struct BodyRegion {
    /// The outline's vertices as arrays, for [`inside_polygon`].
    poly: Vec<[f64; 2]>,
    /// The outline as a closed surface, for distances to it.
    face: Surface,
}

impl BodyRegion {
    fn new(outline: &[Vector]) -> Self {
        BodyRegion {
            poly: outline_arr(outline),
            face: Surface::polyline(outline, true),
        }
    }

    /// Whether `p` lies inside the outline (even-odd rule; a point on it may fall either way).
    fn contains(&self, p: Vector) -> bool {
        inside_polygon(p, &self.poly)
    }

    /// How deep `p` lies in the body (m): the distance to its outline, positive inside (even-odd
    /// rule), negative outside, 0 on the outline.
    fn depth(&self, p: Vector) -> Real {
        let d = self.face.nearest(p).map_or(Real::INFINITY, |(_, d)| d);
        if self.contains(p) {
            d
        } else {
            -d
        }
    }
}

/// Whether `p` lies inside the polygon `poly` (even-odd rule).
pub(crate) fn inside_polygon(p: Vector, poly: &[[f64; 2]]) -> bool {
    let mut inside = false;
    let n = poly.len();
    let mut j = n - 1;
    for i in 0..n {
        let (a, b) = (v(poly[i]), v(poly[j]));
        if (a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// Wall particle positions of one wall shape.
fn wall_points(w: &WallShape, dp: Real) -> Vec<Vector> {
    let mut out = Vec::new();
    match w {
        WallShape::Tank {
            min,
            max,
            layers,
            closed,
        } => {
            let (lo, hi) = (v(*min), v(*max));
            let l = *layers as i64;
            let nx = ((hi.x - lo.x) / dp).round().max(1.0) as i64;
            let nz = ((hi.y - lo.y) / dp).round().max(1.0) as i64;
            let dxs = (hi.x - lo.x) / nx as Real;
            let dzs = (hi.y - lo.y) / nz as Real;
            for k in 0..l {
                let off = (k as Real + 0.5) * dp;
                // Floor (and ceiling) over the full width including the corner blocks.
                for i in -l..nx + l {
                    let x = if i < 0 {
                        lo.x + (i as Real + 0.5) * dp
                    } else if i >= nx {
                        hi.x + ((i - nx) as Real + 0.5) * dp
                    } else {
                        lo.x + (i as Real + 0.5) * dxs
                    };
                    out.push(Vector::new(x, lo.y - off));
                    if *closed {
                        out.push(Vector::new(x, hi.y + off));
                    }
                }
                for j in 0..nz {
                    let z = lo.y + (j as Real + 0.5) * dzs;
                    out.push(Vector::new(lo.x - off, z));
                    out.push(Vector::new(hi.x + off, z));
                }
            }
        }
        WallShape::Box { min, max } => {
            let (lo, hi) = (v(*min), v(*max));
            let nx = ((hi.x - lo.x) / dp).round().max(1.0) as i64;
            let nz = ((hi.y - lo.y) / dp).round().max(1.0) as i64;
            for i in 0..nx {
                for j in 0..nz {
                    out.push(lo + Vector::new((i as Real + 0.5) * dp, (j as Real + 0.5) * dp));
                }
            }
        }
        WallShape::Polyline {
            points,
            layers,
            side,
        } => {
            let sign = if side == "right" { 1.0 } else { -1.0 };
            let pts: Vec<Vector> = points.iter().map(|p| v(*p)).collect();
            let normal = |a: Vector, b: Vector| {
                let t = (b - a).normalize_or_zero();
                Vector::new(t.y, -t.x) * sign
            };
            for s in pts.windows(2) {
                let (a, b) = (s[0], s[1]);
                let len = (b - a).length();
                if len == 0.0 {
                    continue;
                }
                let n = ((len / dp).round() as i64).max(1);
                let t = (b - a) / len;
                let nrm = normal(a, b);
                for j in 0..n {
                    let along = (j as Real + 0.5) * len / n as Real;
                    for k in 0..*layers {
                        out.push(a + t * along + nrm * ((k as Real + 0.5) * dp));
                    }
                }
            }
            // Fill the wedge at each vertex where the wall side opens (a convex corner of the wall).
            for i in 1..pts.len().saturating_sub(1) {
                let n0 = normal(pts[i - 1], pts[i]);
                let n1 = normal(pts[i], pts[i + 1]);
                let turn = n0.perp_dot(n1);
                let ang = n0.dot(n1).clamp(-1.0, 1.0).acos();
                let t0 = (pts[i] - pts[i - 1]).normalize_or_zero();
                // Opens on the wall side when the next normal turns toward the travel direction.
                if ang < 1e-6 || n1.dot(t0) <= 0.0 {
                    continue;
                }
                for k in 0..*layers {
                    let rad = (k as Real + 0.5) * dp;
                    let m = ((ang * rad / dp).round() as i64).max(1);
                    for j in 1..m {
                        let a = ang * j as Real / m as Real * turn.signum();
                        let (sa, ca) = a.sin_cos();
                        let d = Vector::new(n0.x * ca - n0.y * sa, n0.x * sa + n0.y * ca);
                        out.push(pts[i] + d * rad);
                    }
                }
                // The vertex itself, inside the wall, at the corner of the first row.
                out.push(pts[i] + (n0 + n1).normalize_or_zero() * 0.5 * dp);
            }
        }
        WallShape::Arc {
            center,
            radius,
            start,
            end,
            layers,
            side,
        } => {
            let c = v(*center);
            let sign = if side == "inside" { -1.0 } else { 1.0 };
            let (a0, sweep) = (start.to_radians(), (end - start).to_radians());
            for k in 0..*layers {
                let r = radius + sign * (k as Real + 0.5) * dp;
                let n = ((sweep.abs() * r / dp).round() as i64).max(1);
                for j in 0..n {
                    let a = a0 + sweep * (j as Real + 0.5) / n as Real;
                    out.push(c + Vector::new(a.cos(), a.sin()) * r);
                }
            }
        }
    }
    out
}

/// The wall face of one wall shape: the line between its particles and the fluid.
fn wall_surface(w: &WallShape) -> Surface {
    match w {
        WallShape::Tank {
            min, max, closed, ..
        } => {
            let (lo, hi) = (v(*min), v(*max));
            if *closed {
                Surface::polyline(
                    &[lo, Vector::new(hi.x, lo.y), hi, Vector::new(lo.x, hi.y)],
                    true,
                )
            } else {
                Surface::polyline(
                    &[Vector::new(lo.x, hi.y), lo, Vector::new(hi.x, lo.y), hi],
                    false,
                )
            }
        }
        WallShape::Box { min, max } => {
            let (lo, hi) = (v(*min), v(*max));
            Surface::polyline(
                &[lo, Vector::new(hi.x, lo.y), hi, Vector::new(lo.x, hi.y)],
                true,
            )
        }
        WallShape::Polyline { points, .. } => {
            let pts: Vec<Vector> = points.iter().map(|p| v(*p)).collect();
            Surface::polyline(&pts, false)
        }
        WallShape::Arc {
            center,
            radius,
            start,
            end,
            ..
        } => Surface {
            parts: vec![Primitive::Arc {
                center: v(*center),
                radius: *radius,
                start: start.to_radians(),
                sweep: (end - start).to_radians(),
            }],
        },
    }
}

/// The rheology of a case fluid: Newtonian unless it has a yield stress or n != 1; HBP with
/// consistency mu = rho0 nu and the cap eta_max = rho0 nu_max.
pub fn rheology_of(f: &crate::case::Fluid) -> Rheology {
    if f.is_hbp() {
        Rheology::Hbp(Hbp {
            mu: f.rho0 * f.nu,
            n: f.n,
            tau_y: f.tau_y,
            m: f.m,
            eta_max: if f.nu_max > 0.0 {
                f.rho0 * f.nu_max
            } else {
                f64::INFINITY
            },
        })
    } else {
        Rheology::Newtonian { nu: f.nu }
    }
}

/// Builds the particles and the solver configuration.
pub fn build(c: &Case) -> Result<Setup> {
    let dp = c.dp;
    let est = estimate_particles(c);
    if est > c.limits.max_particles as f64 {
        let about = if est.is_finite() {
            format!("about {est:.3e}")
        } else {
            "more than 1e308".into()
        };
        bail!(
            "the case would create {about} particles, more than limits.max_particles = {} (raise dp or the limit)",
            c.limits.max_particles
        );
    }
    let mut warnings = Vec::new();
    let phase_names: Vec<String> = c.fluids.keys().cloned().collect();
    let phase_of = |name: &str| c.phase_index(name).expect("validated");
    let g = Vector::new(c.physics.gravity[0], c.physics.gravity[1]);
    let gmag = g.length();
    // The initial hydrostatic densities use gravity's downward component only.
    let g_down = (-g.y).max(0.0);
    let h = c.smoothing_length();
    // A fluid particle dp/2 from a wall face reaches 2h - dp/2 into the wall, where the layers'
    // centres lie at dp/2, 3 dp/2, ...: it needs every layer whose centre is within that reach,
    // ceil(2h/dp - 1) of them; fewer cut its kernel (a larger coefh needs thicker walls).
    let need = ((2.0 * h / dp - 1.0) - 1e-9).ceil().max(1.0) as u32;
    let thin = |label: String, layers: u32, warnings: &mut Vec<String>| {
        if layers > 0 && layers < need {
            warnings.push(format!(
                "{label}: {layers} layer(s) of particles, but the kernel (2h = {:.2} dp at coefh = {}) reaches {need} layers into a wall from fluid at its face: use layers = {need} or more, or fluid next to it sees a cut kernel and may leak through",
                2.0 * h / dp,
                c.physics.coefh
            ));
        }
    };
    for (i, w) in c.geometry.wall.iter().enumerate() {
        if let Some(layers) = w.layers() {
            thin(format!("geometry.wall[{i}]"), layers, &mut warnings)
        }
    }
    for (i, b) in c.bodies.iter().enumerate() {
        thin(format!("bodies[{i}] ({})", b.name), b.layers, &mut warnings);
        // A box body thinner than 2h - dp: fluid dp/2 from one face sees fluid dp/2 from the
        // other through it.
        if let ("box", Some(lo), Some(hi)) = (b.shape.as_str(), b.min, b.max) {
            let t = (hi[0] - lo[0]).min(hi[1] - lo[1]) / dp;
            if t + 1e-9 < 2.0 * h / dp - 1.0 {
                warnings.push(format!(
                    "bodies[{i}] ({}): {t:.2} dp thick, less than 2h - dp = {:.2} dp at coefh = {}: fluid at one face sees through it to fluid at the other (a thin skirt is meant to be; a paddle or a box should be thicker)",
                    b.name,
                    2.0 * h / dp - 1.0,
                    c.physics.coefh
                ));
            }
        }
    }

    // Fluid shapes: lattice points and their free-surface levels.
    struct Shape {
        phase: u8,
        surface: Real,
        xmin: Real,
        xmax: Real,
        zmin: Real,
    }
    let all_bodies = c.all_bodies()?;
    // The slick (if any) comes first, so that its rows replace the water's under it.
    let mut fluid_shapes: Vec<(String, FluidShape)> = Vec::new();
    let mut slick_box: Option<(Vector, Vector)> = None;
    // The boom's estimated heave period (s), mass (kg/m) and heave stiffness rho g W (N/m2).
    let mut boom_heave: Option<(Real, Real, Real)> = None;
    if let Some((_, g)) = crate::boom::boom_body(c)? {
        let b = c.boom.as_ref().expect("boom");
        // The skirt must hang in the water: a tip in the floor would be towed through it.
        if let Some((bottom, _)) = crate::boom::lattice_water_column(c, b.x) {
            if g.skirt_tip_z < bottom + dp {
                let key = if b.kind == "custom" {
                    "boom.skirt"
                } else {
                    "boom.skirt_height"
                };
                bail!(
                    "key `{key}`: the skirt's tip at z = {} m is less than dp = {} m above the water's bottom at z = {} m under the boom (the boom reaches {} m below the still-water level, the water is {} m deep there): it would be towed through the floor; allowed: a skirt reaching at most {} m below the float's bottom",
                    len(g.skirt_tip_z),
                    len(dp),
                    len(bottom),
                    len(g.waterline - g.skirt_tip_z),
                    len(g.waterline - bottom),
                    len((g.float_bottom - bottom - dp).max(0.0))
                );
            }
        }
        if let Some((shape, rows, eff)) = crate::boom::slick_shape(c, &g) {
            if let FluidShape::Box { min, max, .. } = &shape {
                slick_box = Some((v(*min), v(*max)));
                let sl = c.slick.as_ref().expect("slick");
                if let Some((x_start, _)) = crate::boom::water_span_x(c, g.front_x) {
                    if min[0] < x_start - 1e-9 || max[0] > g.front_x + 1e-9 {
                        bail!(
                            "key `slick`: slick.gap = {} m and slick.length = {} m put the slick from x = {} to {} m, off the water in front of the boom, which runs from x = {} m to the float's face at {} m: allowed gap + length up to {} m",
                            len(sl.gap),
                            len(sl.length),
                            len(min[0]),
                            len(max[0]),
                            len(x_start),
                            len(g.front_x),
                            len(g.front_x - x_start)
                        );
                    }
                }
            }
            let sl = c.slick.as_ref().expect("slick");
            if sl.thickness < 2.0 * dp {
                warnings.push(format!(
                    "slick.thickness = {} m is thinner than 2 dp = {} m: it is {rows} row(s) of particles, an effective thickness of {} m and a volume of {:.4e} m2 per metre ({:.2} times the set {:.4e} m2)",
                    sl.thickness,
                    2.0 * dp,
                    len(eff),
                    eff * sl.length,
                    eff / sl.thickness,
                    sl.thickness * sl.length
                ));
            }
            fluid_shapes.push(("slick".into(), shape));
        }
        // The float is a whole number of dp each way (boom::skirt::geometry).
        if (g.float_width - b.float_width).abs() > 1e-9
            || (g.float_height - b.float_height).abs() > 1e-9
        {
            warnings.push(format!(
                "boom: the float ({} x {} m) is {:.3} x {:.3} dp, not a whole number: it is represented as {} x {} m ({} x {} particles), its bottom at the draft ({} m), and its outline, mass and loads are that float's; a dp that divides the float's size keeps it as set",
                len(b.float_width),
                len(b.float_height),
                b.float_width / dp,
                b.float_height / dp,
                len(g.float_width),
                len(g.float_height),
                (g.float_width / dp).round(),
                (g.float_height / dp).round(),
                len(b.draft())
            ));
        }
        if b.pitch_free() {
            let gm = g.pitch_metacentric_height(b.ballast);
            if gm <= 0.0 {
                warnings.push(format!(
                    "boom.pitch = \"free\" but the boom is unstable in pitch: its metacentric height is {gm:.3} m (centre of mass above the metacentre), so it will capsize; {}",
                    g.ballast_for_pitch_stability().map_or_else(
                        || "no ballast up to its whole mass makes it stable".to_string(),
                        |m| format!("boom.ballast above {m:.1} kg/m (of its {:.1} kg/m) at the skirt's tip makes it stable", g.mass)
                    )
                ));
            }
        }
        // A tow ramp shorter than the heave period kicks the boom's heave at the start. Period
        // estimate: the mass, doubled by the water moving with it (boom-short: 2 s measured,
        // 1.8 s by this), over the stiffness rho g W; the waves' encounter is judged by it too.
        let (rho, gravity) = (crate::boom::water_density(c), -c.physics.gravity[1]);
        let stiffness = rho * gravity * (g.rear_x - g.front_x);
        let period = crate::boom::heave_period_estimate(g.mass, rho, gravity, g.rear_x - g.front_x);
        boom_heave = Some((period, g.mass, stiffness));
        if b.heave == "free" && b.speed != 0.0 && b.ramp < period {
            warnings.push(format!(
                "boom.ramp = {} s is shorter than the boom's heave period (about {:.1} s: its mass {:.0} kg/m, doubled by the water moving with it, over rho g W = {:.0} N/m2): the start will kick its heave (docs/boom.md, \"Heave of a towed boom\"); a longer ramp (the default is 3 s) avoids it",
                b.ramp,
                period,
                g.mass,
                stiffness
            ));
        }
    }
    for (si, f) in c.geometry.fluid.iter().enumerate() {
        fluid_shapes.push((format!("geometry.fluid[{si}]"), f.clone()));
    }
    let mut shapes = Vec::new();
    let mut fluid_pts: Vec<(Vector, usize)> = Vec::new();
    for (si, (label, f)) in fluid_shapes.iter().enumerate() {
        match f {
            FluidShape::Box {
                min,
                max,
                fluid,
                surface,
            } => {
                let (lo, hi) = (v(*min), v(*max));
                let nx = lattice_cells(hi.x - lo.x, dp);
                let nz = lattice_cells(hi.y - lo.y, dp);
                let fx = (hi.x - lo.x) / dp;
                let fz = (hi.y - lo.y) / dp;
                if (fx - fx.round()).abs() > 1e-6 || (fz - fz.round()).abs() > 1e-6 {
                    warnings.push(format!(
                        "{label}: the box is {fx:.3} x {fz:.3} dp, not a whole number: the lattice leaves a gap at its top or right"
                    ));
                }
                for i in 0..nx {
                    for j in 0..nz {
                        fluid_pts.push((
                            lo + Vector::new((i as Real + 0.5) * dp, (j as Real + 0.5) * dp),
                            si,
                        ));
                    }
                }
                shapes.push(Shape {
                    phase: phase_of(fluid),
                    surface: surface.unwrap_or(lo.y + nz as Real * dp),
                    xmin: lo.x,
                    xmax: hi.x,
                    zmin: lo.y,
                });
            }
            FluidShape::Polygon {
                points,
                fluid,
                surface,
            } => {
                let (lo, hi) = bounds(points);
                let i0 = (lo.x / dp).floor() as i64;
                let i1 = (hi.x / dp).ceil() as i64;
                let j0 = (lo.y / dp).floor() as i64;
                let j1 = (hi.y / dp).ceil() as i64;
                for i in i0..i1 {
                    for j in j0..j1 {
                        let p = Vector::new((i as Real + 0.5) * dp, (j as Real + 0.5) * dp);
                        if inside_polygon(p, points) {
                            fluid_pts.push((p, si));
                        }
                    }
                }
                shapes.push(Shape {
                    phase: phase_of(fluid),
                    surface: surface.unwrap_or(hi.y),
                    xmin: lo.x,
                    xmax: hi.x,
                    zmin: lo.y,
                });
            }
        }
    }
    // Drop fluid points that duplicate an earlier shape's.
    let mut fh = PointHash::new(dp);
    let mut fluid_unique = Vec::with_capacity(fluid_pts.len());
    let mut dups = 0usize;
    for (p, si) in fluid_pts {
        if fh.near(p, 0.5 * dp).is_some() {
            // The water rows the slick replaces are expected.
            let under_slick = slick_box
                .is_some_and(|(lo, hi)| p.x > lo.x && p.x < hi.x && p.y > lo.y && p.y < hi.y);
            dups += usize::from(!under_slick);
            continue;
        }
        fh.insert(p);
        fluid_unique.push((p, si));
    }
    if dups > 0 {
        warnings.push(format!(
            "{dups} fluid particles where fluid shapes overlap were made only once"
        ));
    }
    if fluid_unique.is_empty() {
        bail!("key `geometry.fluid`: the fluid shapes contain no lattice point at dp = {dp} m (shapes smaller than dp?)");
    }

    // Walls.
    let mut wh = PointHash::new(dp);
    let mut wall_pts = Vec::new();
    for (wi, w) in c.geometry.wall.iter().enumerate() {
        for p in wall_points(w, dp) {
            if wh.near(p, 0.5 * dp).is_some() {
                continue;
            }
            wh.insert(p);
            wall_pts.push((p, wi));
        }
    }
    // Bodies: their particles, and the fluid they displace (inside the outline or closer than
    // dp/2 to it) left out.
    let outlines: Vec<Vec<Vector>> = all_bodies.iter().map(body_outline).collect();
    let regions: Vec<BodyRegion> = outlines.iter().map(|o| BodyRegion::new(o)).collect();
    let before = fluid_unique.len();
    let fluid_margin = 0.5 * dp * (1.0 - 1e-6);
    fluid_unique.retain(|(p, _)| regions.iter().all(|r| r.depth(*p) <= -fluid_margin));
    let displaced = before - fluid_unique.len();
    if displaced > 0 {
        warnings.push(format!(
            "{displaced} fluid lattice points inside bodies (or closer than dp/2 to their faces) were left out"
        ));
    }
    // A filled polygon body's face-parallel rows: every row the kernel reaches from fluid at
    // its face, and one more.
    let body_pts: Vec<Vec<Vector>> = all_bodies
        .iter()
        .map(|b| body_points(b, dp, need + 1))
        .collect();
    for b in &all_bodies {
        if let (Some(lo), Some(hi)) = (b.min, b.max) {
            let n = [(hi[0] - lo[0]) / dp, (hi[1] - lo[1]) / dp];
            if n.iter().any(|k| (k - k.round()).abs() > 1e-6) {
                warnings.push(format!(
                    "bodies.{}: the box is {:.3} x {:.3} dp, not a whole number: its particles do not sit dp/2 inside all its faces, which leaves a gap at one face (and mDBC ghosts that reach far)",
                    b.name, n[0], n[1]
                ));
            }
        }
    }
    for (b, pts) in all_bodies.iter().zip(&body_pts) {
        if pts.is_empty() {
            bail!(
                "key `bodies.{}`: the body holds no lattice point at dp = {dp} m (smaller than dp?)",
                b.name
            );
        }
    }

    // Lattice points closer than dp/2 to a wall face (a sloping or curved wall crosses the
    // lattice) would sit on the wall's particles: they are left out.
    let surfaces: Vec<Surface> = c.geometry.wall.iter().map(wall_surface).collect();
    // A moving body with a face lying on a wall's face (a paddle standing on the floor) leaves a
    // seam between its particles and the wall's; at coefh 1.5 the fluid at a paddle's foot was
    // drawn into it on a backstroke (docs/validation.md, section 15).
    for (b, o) in all_bodies.iter().zip(&outlines) {
        if [&b.x, &b.z, &b.rotation]
            .iter()
            .all(|d| matches!(d, DofSpec::Locked))
        {
            continue;
        }
        for k in 0..o.len() {
            let (p, q) = (o[k], o[(k + 1) % o.len()]);
            if (q - p).length() < 2.0 * dp {
                continue;
            }
            let on_wall = surfaces.iter().position(|s| {
                (0..=8).all(|m| {
                    let x = p + (q - p) * (m as f64 / 8.0);
                    s.nearest(x).is_some_and(|(_, d)| d < 1e-6 * dp)
                })
            });
            if let Some(wi) = on_wall {
                let thick = c.geometry.wall[wi].layers().map_or_else(
                    || "the wall's thickness".to_string(),
                    |l| format!("{} m", len(l as f64 * dp)),
                );
                warnings.push(format!(
                    "bodies.{}: its face from ({}, {}) to ({}, {}) m lies on geometry.wall[{wi}]'s face; as the body moves, fluid can be drawn into the seam between them (it was in the waves case at coefh 1.5: docs/validation.md, section 15): let the body reach through the wall instead, by {thick} or more (a paddle on the floor: its min z that far below the floor's face)",
                    b.name,
                    len(p.x),
                    len(p.y),
                    len(q.x),
                    len(q.y)
                ));
                break;
            }
        }
    }
    let before = fluid_unique.len();
    fluid_unique.retain(|(p, _)| {
        surfaces
            .iter()
            .filter_map(|s| s.nearest(*p))
            .all(|(_, d)| d >= 0.5 * dp * (1.0 - 1e-6))
    });
    if fluid_unique.len() < before {
        warnings.push(format!(
            "{} fluid lattice points closer than dp/2 to a wall face were left out",
            before - fluid_unique.len()
        ));
    }
    for (p, si) in &fluid_unique {
        if let Some(q) = wh.near(*p, 0.5 * dp) {
            let wi = wall_pts
                .iter()
                .find(|(w, _)| *w == q)
                .map(|x| x.1)
                .unwrap_or(0);
            bail!(
                "key `{}`: fluid overlaps geometry.wall[{wi}] near ({}, {}) m; fluid must stay at least dp/2 from wall particles (a tank's inside is its min..max box)",
                fluid_shapes[*si].0,
                len(p.x),
                len(p.y)
            );
        }
    }
    if wall_pts.is_empty() {
        warnings.push("the case has no walls: the fluid will fall freely".into());
    }
    if c.physics.xsph > 0.0 {
        warnings.push(format!(
            "physics.xsph = {}: XSPH moves particles without changing their densities, so the water loses volume where the smoothed flow converges (a towed box sank 86 mm at 1.0); it takes no surface water under a towed body once that loss is taken out (docs/physics.md, \"XSPH\")",
            c.physics.xsph
        ));
    }
    // Fluid near a sloping or curved face (of a wall or a body) is off the walls' lattice: its
    // distance to the face is not an odd multiple of dp/2.
    let h_est = c.smoothing_length();
    let misfit = fluid_unique
        .iter()
        .filter(|(p, _)| {
            // A body's convex corner is nearest to the fluid diagonally off it, at a distance
            // that is no multiple of dp/2 on any lattice: only its faces count.
            let body_faces = regions.iter().filter_map(|r| {
                r.face
                    .nearest(*p)
                    .filter(|(q, _)| r.poly.iter().all(|c| (v(*c) - *q).length() > 1e-9 * dp))
            });
            let d = surfaces
                .iter()
                .filter_map(|s| s.nearest(*p))
                .chain(body_faces)
                .map(|(_, d)| d)
                .fold(f64::INFINITY, f64::min);
            let k = d / dp - 0.5;
            d < 2.0 * h_est && (k - k.round()).abs() > 0.05
        })
        .count();
    if c.geometry.relax > 0 {
        let mut pos: Vec<Vector> = fluid_unique.iter().map(|x| x.0).collect();
        // Particles within 2h of their shape's free surface stay put.
        let frozen: Vec<bool> = fluid_unique
            .iter()
            .map(|(p, si)| p.y > shapes[*si].surface - 2.0 * h_est)
            .collect();
        // Bodies' particles hold the fluid off their faces as walls do (a skirt's sloping part).
        let mut walls: Vec<Vector> = wall_pts.iter().map(|x| x.0).collect();
        body_pts.iter().for_each(|b| walls.extend_from_slice(b));
        let mut lo = Vector::splat(f64::INFINITY);
        let mut hi = Vector::splat(f64::NEG_INFINITY);
        for p in pos.iter().chain(walls.iter()) {
            lo = lo.min(*p);
            hi = hi.max(*p);
        }
        let m = Vector::splat(4.0 * h_est);
        let mut dom = Aabb::new(lo - m, hi + m);
        // In a periodic domain the relaxation is periodic over the run's period, so that the
        // fluid at the periodic sides does not drift out of them.
        let periodic = match (c.domain.periodic_x, c.domain.min, c.domain.max) {
            (true, Some(a), Some(b)) => {
                dom.min.x = a[0];
                dom.max.x = b[0];
                true
            }
            _ => false,
        };
        sph::relax::relax(
            &mut pos,
            &frozen,
            &walls,
            dom,
            h_est,
            dp,
            c.geometry.relax as usize,
            periodic,
        );
        for (f, p) in fluid_unique.iter_mut().zip(pos) {
            f.0 = p;
        }
    } else if misfit > 0 {
        warnings.push(format!(
            "{misfit} fluid particles near sloping or curved wall or body faces are off the walls' lattice; the run will start with a jolt there: set geometry.relax = 200 to relax them first"
        ));
    }

    // Speed of sound and equations of state.
    let depth = if c.physics.depth > 0.0 {
        c.physics.depth
    } else {
        shapes
            .iter()
            .map(|s| s.surface)
            .fold(f64::NEG_INFINITY, f64::max)
            - shapes.iter().map(|s| s.zmin).fold(f64::INFINITY, f64::min)
    };
    let c0 = if c.physics.c0 > 0.0 {
        c.physics.c0
    } else {
        if gmag == 0.0 {
            bail!("key `physics.c0`: with zero gravity, c0 cannot come from coefsound sqrt(g H): set physics.c0");
        }
        c.physics.coefsound * (gmag * depth.max(dp)).sqrt()
    };
    let phases: Vec<Phase> = phase_names
        .iter()
        .map(|n| {
            let f = &c.fluids[n];
            Phase {
                name: n.clone(),
                eos: Tait::new(f.rho0, c0, c.physics.gamma),
                rheology: rheology_of(f),
            }
        })
        .collect();
    // Walls take the wall fluid's properties; it becomes phase index `wall_phase`.
    let wall_phase = phase_of(&c.physics.wall_fluid);

    // The weight (Pa) of the fluid shapes stacked on shape `si` at x: those whose bottom lies on
    // its free surface (within dp/2) and that span x, each with what is stacked on it in turn
    // (oil over water).
    fn stacked(
        shapes: &[Shape],
        rho0: &[Real],
        g: Real,
        dp: Real,
        si: usize,
        x: Real,
        depth: usize,
    ) -> Real {
        if depth > shapes.len() {
            return 0.0;
        }
        let top = shapes[si].surface;
        shapes
            .iter()
            .enumerate()
            .filter(|(t, s)| {
                *t != si && (s.zmin - top).abs() < 0.5 * dp && x >= s.xmin && x <= s.xmax
            })
            .map(|(t, s)| {
                rho0[s.phase as usize] * g * (s.surface - s.zmin)
                    + stacked(shapes, rho0, g, dp, t, x, depth + 1)
            })
            .fold(0.0, f64::max)
    }
    let rho0s: Vec<Real> = phases.iter().map(|p| p.eos.rho0).collect();
    let overburden = |si: usize, x: Real| stacked(&shapes, &rho0s, g_down, dp, si, x, 0);
    let fluid: Vec<ParticleInit> = fluid_unique
        .iter()
        .map(|(p, si)| {
            let s = &shapes[*si];
            let eos = phases[s.phase as usize].eos;
            let load = eos.rho0 * g_down * (s.surface - p.y).max(0.0) + overburden(*si, p.x);
            let rho = eos.density(load);
            ParticleInit {
                pos: *p,
                vel: Vector::ZERO,
                rho,
                mass: eos.rho0 * dp * dp,
                phase: s.phase,
                kind: Kind::Fluid,
                ghost: Vector::ZERO,
                object: NO_OBJECT,
            }
        })
        .collect();
    let weos = phases[wall_phase as usize].eos;
    // Hydrostatic density of a boundary particle at p under the fluid shapes above it, else rho0.
    let boundary_rho = |p: Vector| {
        let load = shapes
            .iter()
            .enumerate()
            .filter(|(_, s)| p.x >= s.xmin - 2.0 * h && p.x <= s.xmax + 2.0 * h && s.surface > p.y)
            .map(|(si, s)| {
                let x = p.x.clamp(s.xmin, s.xmax);
                phases[s.phase as usize].eos.rho0 * g_down * (s.surface - p.y) + overburden(si, x)
            })
            .fold(0.0, f64::max);
        weos.density(load)
    };
    let boundary = |p: Vector, ghost: Vector, kind: Kind, object: usize| ParticleInit {
        pos: p,
        vel: Vector::ZERO,
        rho: boundary_rho(p),
        mass: weos.rho0 * dp * dp,
        phase: wall_phase,
        kind,
        ghost,
        object: object as u16,
    };
    let wall_pos: Vec<Vector> = wall_pts.iter().map(|x| x.0).collect();
    // The box that holds every particle: a ghost node outside it (below a floor, past a paddle
    // sunk into the floor) would see no fluid.
    let region = wall_pos
        .iter()
        .chain(body_pts.iter().flatten())
        .chain(fluid.iter().map(|f| &f.pos))
        .fold(
            (
                Vector::splat(f64::INFINITY),
                Vector::splat(f64::NEG_INFINITY),
            ),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
    // Wall ghosts: each wall particle mirrors across the walls' own faces, as if there were no
    // bodies, unless that mirror lands in a body: then they see the bodies' particles and faces
    // too (a floor particle under a paddle standing on the floor mirrors into the paddle, so it
    // takes the paddle's face instead and its ghost lands in the fluid beside it, as a tank's
    // corner particle's does). A wall particle inside a body (the floor under a paddle that
    // reaches through it) keeps its own mirror: the body uncovers it when it moves away, and
    // while covered its ghost lies in the body and sees little fluid.
    // Where the fluid starts: a thin wall or body wet on one side mirrors into that side.
    let mut fluid_hash = PointHash::new(dp);
    fluid.iter().for_each(|f| fluid_hash.insert(f.pos));
    let start = FluidStart {
        fluid: &fluid_hash,
        reach: 2.0 * h,
    };
    let ghosts = {
        let own = ghost_offsets(&wall_pos, &surfaces, dp, region, Some(&start));
        // Inside a body's outline, not on it: a floor particle a fraction of dp in front of a
        // paddle (the tank's lattice need not line up with the paddle's face) mirrors up into
        // the fluid beside the paddle and keeps that mirror; taking the paddle's face instead
        // put its ghost in the paddle, dry, a hole in the floor's pressure that the corner's
        // fluid particle sank through (the boom case at dp = 0.06 m, every run at t = 4 s).
        let lands_in_body = |q: Vector| regions.iter().any(|r| r.depth(q) > 1e-6 * dp);
        let mut all = wall_pos.clone();
        body_pts.iter().for_each(|b| all.extend_from_slice(b));
        let mut faces = surfaces.clone();
        faces.extend(regions.iter().map(|r| r.face.clone()));
        let seen = ghost_offsets(&all, &faces, dp, region, Some(&start));
        wall_pos
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let inside = regions.iter().any(|r| r.contains(*p));
                if inside || !lands_in_body(*p + own[i]) {
                    own[i]
                } else {
                    seen[i]
                }
            })
            .collect::<Vec<_>>()
    };
    let mut bound: Vec<ParticleInit> = wall_pts
        .iter()
        .zip(&ghosts)
        .map(|((p, wi), ghost)| boundary(*p, *ghost, Kind::Wall, *wi))
        .collect();
    // Bodies after the walls, each with consecutive particle ids. Ghosts mirror across the
    // body's own face; one that would land among the walls' particles or the body's (a
    // paddle's bottom row, mirrored across its bottom face into the floor) takes the next
    // nearest face, as for walls.
    let mut bodies = Vec::new();
    let mut waves = Vec::new();
    for (bi, b) in all_bodies.iter().enumerate() {
        let pts = &body_pts[bi];
        let mut all = wall_pos.clone();
        all.extend_from_slice(pts);
        let ghosts = ghost_offsets(
            &all,
            std::slice::from_ref(&regions[bi].face),
            dp,
            region,
            Some(&start),
        )[wall_pos.len()..]
            .to_vec();
        let (area, centroid, j) = polygon_properties(&outlines[bi]);
        let mass = if b.mass > 0.0 {
            b.mass
        } else {
            b.density * area
        };
        let inertia = if b.inertia > 0.0 {
            b.inertia
        } else {
            mass * j / area
        };
        let center = b.center.map(v).unwrap_or(centroid);
        let object = c.geometry.wall.len() + bi;
        let dofs = [&b.x, &b.z, &b.rotation].map(|d| dof_of(d, gmag, &b.name, &mut waves));
        bodies.push(BodyDef {
            name: b.name.clone(),
            object: object as u16,
            mass,
            inertia,
            center0: center,
            dofs,
            first_id: bound.len() as u32,
            local: pts.iter().map(|p| *p - center).collect(),
            ghost_local: ghosts.clone(),
            tow_point: b.tow_point.map_or(Vector::ZERO, |p| v(p) - center),
        });
        for (p, gh) in pts.iter().zip(&ghosts) {
            bound.push(boundary(*p, *gh, Kind::Body, object));
        }
    }
    for (name, w) in &waves {
        if w.height > w.miche_limit() {
            warnings.push(format!(
                "bodies.{name}: waves of height {} m break at period {} s in depth {} m (Miche's limit 0.142 L tanh(kd) = {:.4} m)",
                w.height, w.period, w.depth, w.miche_limit()
            ));
        }
    }
    // A towed body keeps the top rows of the water it meets at the surface ahead of it, a
    // numerical error that refining shrinks only slowly (docs/validation.md, section 14).
    let level = fluid
        .iter()
        .map(|f| f.pos.y)
        .fold(f64::NEG_INFINITY, f64::max)
        + 0.5 * dp;
    for (bi, b) in all_bodies.iter().enumerate() {
        let DofSpec::Tow { speed, ramp } = b.x else {
            continue;
        };
        let keel = body_pts[bi]
            .iter()
            .map(|p| p.y)
            .fold(f64::INFINITY, f64::min)
            - 0.5 * dp;
        let towed = sph::bodies::Motion::Tow { speed, ramp }
            .at(c.time.end)
            .0
            .abs();
        let Some(held) =
            crate::validate_bodies::held_water_estimate(dp, level - keel, speed.abs(), gmag)
        else {
            continue;
        };
        warnings.push(format!(
            "bodies.{}: towed at {} m/s with its keel {:.3} m under the water at dp = {dp} m, it will keep ahead of it about {held:.3} m of water per metre of tow ({:.2} m2 per metre over the run's {towed:.2} m), the top rows of the water it meets held at the surface instead of passing under it: a numerical error, so the water ahead moves with the body and a slick on it is hardly compressed (the fit of docs/validation.md, section 14, \"How the held water scales\", to towed boxes of 0.1-0.2 m draft; the paper's booms at dp = 0.03 m hold 0.13-0.14 m per metre where it gives 0.22 m; `report` counts it on a boom run)",
            b.name,
            speed.abs(),
            level - keel,
            held * towed
        ));
    }
    // A boom free to heave that meets the waves near its own heave period resonates: in the
    // paper's tank at 0.50 m/s it heaves by 1.5-2.8 wave heights (docs/results.md).
    if let (Some(b), Some((heave, mass, stiffness)), Some((_, w, encounter))) =
        (c.boom.as_ref(), boom_heave, crate::boom::wave_encounter(c))
    {
        if b.heave == "free" && (encounter / heave - 1.0).abs() < 0.25 {
            warnings.push(format!(
                "boom: towed at {} m/s through waves of period {} s (L = {:.3} m, c = {:.3} m/s) it meets a crest every {:.2} s, within 25% of its heave period (about {:.2} s: its mass {:.0} kg/m, doubled by the water moving with it, over rho g W = {:.0} N/m2): its heave may resonate and grow to several wave heights and take its freeboard (in the paper's tank at 0.50 m/s booms A, D and E heave by 1.5 to 2.8 of the 0.10 m waves with T = 2 s, by 0.6 to 1.1 with T = 1.4 s: docs/results.md, \"What sets the late failures\" and \"Off the resonance, and in calm water\"); another wave period or speed moves the two apart",
                b.speed,
                w.period,
                w.wavelength(),
                w.celerity(),
                encounter,
                heave,
                mass,
                stiffness
            ));
        }
    }
    // A boom towed to within a wavelength of the wave maker: the waves it reflects stand
    // between it and the paddle, which does not absorb them, and its motion grows (in the
    // paper's tank at 0.50 m/s, from 0.65 wavelengths: docs/results.md).
    if let Some((paddle, gap, length)) = crate::boom::wave_maker_approach(c)? {
        // (One that reaches the paddle is warned of by the contact check.)
        if gap > 0.0 && gap < length {
            warnings.push(format!(
                "boom: towed at {} m/s to t = {} s, its front face comes within {gap:.2} m of the wave maker `{paddle}`'s face, {:.2} of the waves' length ({length:.3} m): there the waves the boom reflects stand between it and the paddle, which does not absorb them, and its heave grows (in the paper's tank at 0.50 m/s booms A, D and E failed at steps 295, 281 and 295, 0.46 to 0.58 wavelengths from the paddle, and held to 30 s with the paddle 6 m further back: docs/results.md, \"The late failures are the tank's end\"); start the boom further from the paddle, end the run sooner or lengthen the tank (docs/sweeps/pf-far-paddle-dp0.04.toml shows how: four settings move the paddle 6 m back)",
                c.boom.as_ref().map_or(0.0, |b| b.speed),
                c.time.end,
                gap / length
            ));
        }
    }
    for b in &all_bodies {
        if let DofSpec::Waves { ramp_periods, .. } = b.x {
            if ramp_periods < 2.0 {
                warnings.push(format!(
                    "bodies.{}.x: a ramp of {ramp_periods} periods is short: the paddle's start makes transients and a second harmonic (use 2 or more)",
                    b.name
                ));
            }
        }
    }
    let particles = Particles::new(&bound, &fluid);

    // Domain: as set, or the particles' bounding box with margins (extra room above for splashes).
    let mut lo = Vector::splat(f64::INFINITY);
    let mut hi = Vector::splat(f64::NEG_INFINITY);
    for p in &particles.pos {
        lo = lo.min(*p);
        hi = hi.max(*p);
    }
    let ext = hi - lo;
    let margin = (4.0 * h).max(0.05 * ext.max_element());
    let auto = Aabb::new(
        lo - Vector::splat(margin),
        hi + Vector::new(margin, margin + ext.y),
    );
    let domain = Aabb::new(
        c.domain.min.map(v).unwrap_or(auto.min),
        c.domain.max.map(v).unwrap_or(auto.max),
    );
    if !(domain.max.x > domain.min.x && domain.max.y > domain.min.y) {
        bail!(
            "key `domain`: the domain is empty ({:?} to {:?})",
            domain.min,
            domain.max
        );
    }
    if let Some(p) = particles.pos.iter().find(|p| !domain.contains(**p)) {
        bail!(
            "key `domain`: particle at ({}, {}) m is outside the domain ({}, {})..({}, {}) m",
            len(p.x),
            len(p.y),
            len(domain.min.x),
            len(domain.min.y),
            len(domain.max.x),
            len(domain.max.y)
        );
    }
    if c.domain.periodic_x {
        let w = domain.size().x;
        let min_w =
            sph::neighbors::CellList::min_periodic_width(2.0 * h * (1.0 + sph::solver::CELL_SKIN));
        if w < min_w {
            bail!(
                "key `domain.periodic_x`: a periodic domain must be at least three kernel supports 2h (+ skin) wide, {min_w:.4e} m here; domain.max[0] - domain.min[0] = {w:.4e} m"
            );
        }
        let nd = w / dp;
        if (nd - nd.round()).abs() > 1e-6 {
            warnings.push(format!(
                "domain.periodic_x: the period {w} m is {nd:.3} dp, not a whole number: the lattice does not join up across the periodic sides"
            ));
        }
    }
    // The neighbour search's cells (sph::neighbors), 12 bytes each.
    let cell = 2.0 * h * (1.0 + sph::solver::CELL_SKIN) / sph::solver::CELL_REACH as Real;
    let cells = (domain.size().x / cell).ceil() * (domain.size().y / cell).ceil();
    if cells > 2e8 {
        bail!(
            "key `domain`: {cells:.3e} neighbour-search cells of {cell:.4} m: the domain is far too large for dp (at most 2e8)"
        );
    }

    let viscosity = match c.physics.viscosity.as_str() {
        "artificial" => Viscosity::Artificial {
            alpha: c.physics.alpha,
        },
        "laminar" => Viscosity::Laminar,
        _ => Viscosity::LaminarSps {
            cs: c.physics.sps_cs,
            ci: c.physics.sps_ci,
        },
    };
    let diffusion = match c.physics.density_diffusion.as_str() {
        "none" => DensityDiffusion::None,
        "molteni" => DensityDiffusion::Molteni {
            delta: c.physics.delta,
        },
        _ => DensityDiffusion::Fourtakas {
            delta: c.physics.delta,
        },
    };
    let config = SolverConfig {
        dp,
        h,
        c0,
        gravity: g,
        time_step: TimeStepControl {
            cfl: c.time.cfl,
            dt_min: c.time.dt_min_factor * h / c0,
            // The solver applies the viscous limit 0.125 h^2 / nu_max itself, from the
            // particles' current viscosities.
            dt_max: f64::INFINITY,
        },
        dt_initial: c.time.dt_initial_factor * h / c0,
        viscosity,
        diffusion,
        shifting: match c.physics.shifting.as_str() {
            "fickian" => Shifting::Fickian {
                coef: c.physics.shift_coef,
                surface: c.physics.shift_surface,
            },
            _ => Shifting::None,
        },
        xsph: c.physics.xsph,
        walls: match (c.physics.walls.as_str(), c.physics.wall_slip.as_str()) {
            ("dbc", _) => WallModel::Dbc,
            (_, "free-slip") => WallModel::Mdbc(Slip::FreeSlip),
            _ => WallModel::Mdbc(Slip::NoSlip),
        },
        dry_wall_rule: c.physics.dry_walls == "near",
        phases,
        domain,
        periodic_x: c.domain.periodic_x,
        density_ratio_limits: (c.limits.density_ratio[0], c.limits.density_ratio[1]),
        bodies,
        contact_faces: surfaces.clone(),
        damping: c
            .damping
            .iter()
            .map(|d| DampingZone {
                x0: d.x0,
                x1: d.x1,
                strength: d.strength,
            })
            .collect(),
    };
    if !c.domain.periodic_x {
        warnings.extend(prescribed_contacts(
            c,
            &config.bodies,
            &particles,
            c.time.end,
        ));
    }
    if c.time.output < 0.2 * h / c0 {
        warnings.push(format!(
            "time.output = {} s is shorter than one time step (about {:.2e} s): every step will be written",
            crate::case::num(c.time.output),
            0.2 * h / c0
        ));
    }
    Ok(Setup {
        config,
        particles,
        phase_names,
        depth,
        warnings,
        waves,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{load, Source};

    fn case(text: &str) -> Case {
        load(
            &Source {
                label: "test".into(),
                text: text.into(),
            },
            &[],
        )
        .unwrap()
    }

    const HEAD: &str = "name = \"t\"\ndp = 0.01\n[time]\nend = 0.1\noutput = 0.1\n";

    /// `check` warns whenever XSPH is on, and not when it is off.
    #[test]
    fn xsph_is_warned_of() {
        let text = |x: f64| {
            format!(
                "{HEAD}[physics]\nxsph = {x}\n[[geometry.fluid]]\nshape = \"box\"\nmin = [0.0, 0.0]\nmax = [0.2, 0.1]\n\
                 [[geometry.wall]]\nshape = \"tank\"\nmin = [0.0, 0.0]\nmax = [0.2, 0.2]\nlayers = 2\n"
            )
        };
        let count = |x: f64| {
            build(&case(&text(x)))
                .unwrap()
                .warnings
                .iter()
                .filter(|w| w.starts_with("physics.xsph = "))
                .count()
        };
        assert_eq!(count(0.5), 1);
        assert_eq!(count(0.0), 0);
    }

    /// A box towed at 0.5 m/s from 0.6 m in front of a tank's end wall meets it after about
    /// 1.2 s: `check` says so when the
    /// run is longer, names the wall and the time, and says nothing for a shorter run or for a
    /// box towed away from it.
    #[test]
    fn a_towed_body_that_reaches_a_wall_is_reported() {
        let text = |end: f64, speed: f64| {
            format!(
                "name = \"t\"\ndp = 0.05\n[time]\nend = {end}\noutput = 0.1\n\
                 [[geometry.fluid]]\nshape = \"box\"\nmin = [0.0, 0.0]\nmax = [3.0, 0.5]\n\
                 [[geometry.wall]]\nshape = \"tank\"\nmin = [0.0, 0.0]\nmax = [3.0, 1.0]\nlayers = 2\n\
                 [[bodies]]\nname = \"b\"\nshape = \"box\"\nmin = [0.6, 0.4]\nmax = [0.9, 0.6]\n\
                 density = 500.0\nx = {{ tow = {speed} }}\nz = \"locked\"\nrotation = \"locked\"\n"
            )
        };
        let warn = |end: f64, speed: f64| {
            let c = case(&text(end, speed));
            let s = build(&c).unwrap();
            s.warnings
                .into_iter()
                .filter(|w| w.starts_with("bodies.b meets"))
                .collect::<Vec<_>>()
        };
        let w = warn(3.0, -0.5);
        assert_eq!(w.len(), 1, "{w:?}");
        assert!(
            w[0].starts_with("bodies.b meets geometry.wall[0] at t = 1."),
            "{}",
            w[0]
        );
        let t: f64 = w[0]["bodies.b meets geometry.wall[0] at t = ".len()..]
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        // The box's outer particles sit dp/2 inside its face, the wall's dp/2 outside the tank:
        // they come within 0.75 dp once the box's face is dp/4 into the wall's, after
        // (0.6 + 0.0125) / 0.5 = 1.225 s (steps of end/2000 = 1.5 ms here; the message
        // rounds to 10 ms).
        assert!((t - 1.225).abs() <= 0.006, "{t}");
        assert!(warn(1.0, -0.5).is_empty());
        assert!(warn(3.0, 0.2).is_empty());
    }

    /// A fluid box fills its length to the wall when the spacing is typed to a dozen digits: a
    /// 12 m box at dp = 0.0166666666667 (1/60 rounded) is 720 columns, not 719 with a gap of one
    /// spacing at the right wall (which, in the 12 m tank, sent a 5 mm wave along it).
    #[test]
    fn fluid_box_reaches_the_wall_at_a_rounded_spacing() {
        assert_eq!(lattice_cells(12.0, 0.0166666666667), 720);
        assert_eq!(lattice_cells(0.5, 0.0166666666667), 30);
        assert_eq!(lattice_cells(16.04, 1.0 / 60.0), 962);
        assert_eq!(lattice_cells(0.3, 0.1), 3);
        let c = case(
            "name = \"t\"\ndp = 0.0166666666667\n[time]\nend = 0.1\noutput = 0.1\n\
             [[geometry.fluid]]\nshape = \"box\"\nmin = [0.0, 0.0]\nmax = [12.0, 0.1]\n",
        );
        let s = build(&c).unwrap();
        let xmax = s.particles.pos.iter().map(|p| p.x).fold(0.0, Real::max);
        assert!(
            (xmax - (12.0 - 0.5 * c.dp)).abs() < 1e-9,
            "last column at {xmax}"
        );
        assert_eq!(s.particles.n_fluid(), 720 * 6);
    }

    /// A polygon fills exactly the lattice points inside it: a right triangle with legs of 20 dp
    /// holds 20 * 21 / 2 = 210 points (the diagonal's points lie on the edge and are excluded).
    #[test]
    fn polygon_fluid_fills_the_lattice_inside() {
        let c = case(&format!(
            "{HEAD}[[geometry.fluid]]\nshape = \"polygon\"\npoints = [[0.0, 0.0], [0.2, 0.0], [0.0, 0.2]]\n"
        ));
        let s = build(&c).unwrap();
        let n = s.particles.n_fluid();
        assert!((190..=210).contains(&n), "{n} particles");
        for p in &s.particles.pos {
            assert!(p.x > 0.0 && p.y > 0.0 && p.x + p.y < 0.2 + 1e-12);
        }
    }

    /// A polyline wall: particles on the chosen side, `layers` rows dp apart, the first row dp/2
    /// from the line, no two particles closer than dp/2, and the convex corner filled.
    #[test]
    fn polyline_wall_layers_lie_on_the_chosen_side() {
        // An L: along x, then up; the wall's material is on the right when walking the line,
        // i.e. below the floor and right of the riser.
        let c = case(&format!(
            "{HEAD}[[geometry.fluid]]\nshape = \"box\"\nmin = [0.0, 0.0]\nmax = [0.1, 0.1]\n\
             [[geometry.wall]]\nshape = \"polyline\"\npoints = [[-0.2, 0.0], [0.2, 0.0], [0.2, 0.3]]\nlayers = 3\nside = \"right\"\n"
        ));
        let s = build(&c).unwrap();
        let p = &s.particles;
        let walls: Vec<Vector> = p.pos[..p.n_bound].to_vec();
        assert!(walls.len() > 3 * (40 + 30));
        for (i, a) in walls.iter().enumerate() {
            // Inside the wall: below the floor line or right of the riser, within 3 dp of it.
            let d_floor = if a.x <= 0.2 { -a.y } else { f64::INFINITY };
            let d_riser = if a.y >= 0.0 { a.x - 0.2 } else { f64::INFINITY };
            let d_corner = (*a - Vector::new(0.2, 0.0)).length();
            let d = if a.x > 0.2 && a.y < 0.0 {
                d_corner
            } else {
                d_floor.min(d_riser)
            };
            assert!(
                d > 0.0 && d < 3.0 * c.dp + 1e-9,
                "particle at {a} is {d} from the wall face"
            );
            for b in &walls[i + 1..] {
                assert!(
                    (*a - *b).length() > 0.5 * c.dp - 1e-12,
                    "particles {a} and {b} overlap"
                );
            }
        }
        // The corner wedge (x > 0.2, z < 0) is filled.
        assert!(walls.iter().filter(|a| a.x > 0.2 && a.y < 0.0).count() >= 3);
    }

    /// An arc wall (a bowl, material outside the circle): its particles lie on circles dp/2,
    /// 3dp/2, ... beyond the face, and every ghost node is their mirror across the face, on the
    /// same ray from the centre, inside the circle.
    #[test]
    fn arc_wall_particles_and_ghosts() {
        let mut pts = String::new();
        for k in 0..=12 {
            let a = std::f64::consts::PI * (1.0 + k as f64 / 12.0);
            pts.push_str(&format!("[{}, {}],", 0.3 * a.cos(), 0.3 * a.sin()));
        }
        let c = case(&format!(
            "{HEAD}[[geometry.fluid]]\nshape = \"polygon\"\npoints = [{pts}]\n\
             [[geometry.wall]]\nshape = \"arc\"\ncenter = [0.0, 0.0]\nradius = 0.3\nstart = 180.0\nend = 360.0\nlayers = 3\n"
        ));
        let s = build(&c).unwrap();
        let p = &s.particles;
        assert!(p.n_bound > 3 * 90);
        for i in 0..p.n_bound {
            let r = p.pos[i].length();
            let k = (r - 0.3) / c.dp - 0.5;
            assert!(
                (k - k.round()).abs() < 1e-9 && (0.0..3.0).contains(&k.round()),
                "particle at radius {r}"
            );
            let g = p.pos[i] + p.ghost[i];
            assert!(
                (g.length() - (0.6 - r)).abs() < 1e-9,
                "ghost at {}",
                g.length()
            );
            assert!(g.perp_dot(p.pos[i]).abs() < 1e-9, "ghost off the ray");
        }
        // Fluid stays dp/2 clear of the face.
        for i in p.fluid_range() {
            assert!(p.pos[i].length() <= 0.3 - 0.5 * c.dp + 1e-9);
        }
    }

    /// The `waves` case's paddle reaches through the floor: the floor particles under it and in
    /// front of it mirror straight up across the floor's face (the backstroke uncovers those
    /// under it), and the paddle's wetted front column mirrors across its front face.
    #[test]
    fn floor_under_and_beside_the_sunk_paddle_mirrors_up() {
        let c = crate::case::load(&crate::case::source("waves").unwrap(), &[]).unwrap();
        let s = build(&c).unwrap();
        let p = &s.particles;
        let dp = c.dp;
        let mut under = 0;
        for i in 0..p.n_bound {
            let (x, z) = (p.pos[i].x, p.pos[i].y);
            if p.kind[i] == Kind::Wall && z < 0.0 && x > -0.1 && x < 0.1 {
                let g = p.pos[i] + p.ghost[i];
                assert!(
                    (g.x - x).abs() < 1e-9 && (g.y + z).abs() < 1e-9,
                    "floor particle ({x}, {z}): ghost {g}"
                );
                under += usize::from(x < 0.0);
            }
            if p.kind[i] == Kind::Body && (x + 0.5 * dp).abs() < 1e-9 && z > 0.0 && z < 0.5 {
                let g = p.pos[i] + p.ghost[i];
                assert!(
                    (g.x - 0.5 * dp).abs() < 1e-9 && (g.y - z).abs() < 1e-9,
                    "paddle particle ({x}, {z}): ghost {g}"
                );
            }
        }
        // Five columns under the 0.1 m paddle, every layer of the floor (the paddle reaches
        // through all of them).
        let layers = c.geometry.wall[0].layers().unwrap() as usize;
        assert_eq!(under, 5 * layers, "floor particles under the paddle");
    }

    /// The boom case's tank starts 0.44 m behind the paddle's face: a whole number of spacings
    /// at dp = 0.02 and 0.04 m, not at 0.06 (its floor columns stand 0.01 m in front of the
    /// face) or 0.08 m (one on the face). Every floor particle in front of the paddle or on its
    /// face mirrors straight up into the fluid, never into the paddle (at dp = 0.06 m the column
    /// 0.01 m in front took the paddle's face, its ghost went dry and the corner's fluid
    /// particle sank through the floor: every run stopped at t = 4 s).
    #[test]
    fn floor_in_front_of_the_paddle_mirrors_up_at_any_lattice_offset() {
        let src = crate::case::source("boom").unwrap();
        for dp in [0.02, 0.04, 0.06, 0.08] {
            let sets = [format!("dp={dp}"), "geometry.relax=0".to_string()];
            let c = crate::case::load(&src, &sets).unwrap();
            let s = build(&c).unwrap();
            let p = &s.particles;
            let mut seen = 0;
            for i in 0..p.n_bound {
                let (x, z) = (p.pos[i].x, p.pos[i].y);
                // From the paddle's face on (at dp = 0.08 m a column stands on it; its ghost had
                // been the particle itself).
                if p.kind[i] == Kind::Wall && z < 0.0 && x > -1e-6 * dp && x < 0.3 {
                    let g = p.pos[i] + p.ghost[i];
                    assert!(
                        (g.x - x).abs() < 1e-9 && (g.y + z).abs() < 1e-9,
                        "dp {dp}: floor particle ({x}, {z}): ghost {g}"
                    );
                    seen += 1;
                }
            }
            assert!(
                seen >= 3 * (0.3 / dp) as usize - 3,
                "dp {dp}: {seen} floor particles"
            );
        }
    }

    /// `show` prints a case that reads back to the same case.
    #[test]
    fn shown_case_reads_back_identically() {
        for (name, _) in crate::case::BUILTIN {
            let c = crate::case::load(&crate::case::source(name).unwrap(), &[]).unwrap();
            let text = crate::case::to_toml(&c);
            assert_eq!(case(&text), c, "{name}");
        }
    }
    /// A polygon body's particles lie in rows parallel to its faces: for a box turned by 15
    /// degrees, every particle of the first `rows` rows sits (k + 1/2) dp inside its nearest face
    /// and no two come closer than 0.7 dp; the same outline turned back to the axes gives exactly
    /// a box body's lattice.
    #[test]
    fn polygon_body_rows_follow_its_faces() {
        let dp = 0.025;
        let turned = |deg: f64| -> Vec<[f64; 2]> {
            let (s, c) = deg.to_radians().sin_cos();
            [(-0.15, -0.1), (0.15, -0.1), (0.15, 0.1), (-0.15, 0.1)]
                .iter()
                .map(|(x, z)| [2.0 + x * c - z * s, 0.5 + x * s + z * c])
                .collect()
        };
        let body = |shape: &str, points: Option<Vec<[f64; 2]>>, layers: u32| {
            let mut c = case(&format!(
                "{HEAD}[[geometry.fluid]]\nshape = \"box\"\nmin = [0.0, 0.0]\nmax = [4.0, 0.5]\n[[bodies]]\nname = \"b\"\nshape = \"box\"\nmin = [1.85, 0.4]\nmax = [2.15, 0.6]\ndensity = 500.0\nlayers = {layers}\n"
            ));
            let mut b = c.bodies.remove(0);
            if let Some(p) = points {
                b.shape = shape.into();
                b.points = Some(p);
                b.min = None;
                b.max = None;
            }
            b
        };
        let b = body("polygon", Some(turned(15.0)), 3);
        let region = BodyRegion::new(&body_outline(&b));
        let pts = body_points(&b, dp, 4);
        assert!(!pts.is_empty());
        for p in &pts {
            let k = region.depth(*p) / dp - 0.5;
            assert!(
                (k - k.round()).abs() < 1e-9 && (0..3).contains(&(k.round() as i64)),
                "{p:?} at depth {k} + 1/2 dp"
            );
        }
        for (i, p) in pts.iter().enumerate() {
            for q in &pts[i + 1..] {
                assert!((*p - *q).length() > 0.7 * dp, "{p:?} and {q:?}");
            }
        }
        // Filled: the face rows, then the lattice deeper in; nothing outside.
        let filled = body("polygon", Some(turned(15.0)), 0);
        let all = body_points(&filled, dp, 2);
        assert!(all.len() > pts.len() / 2 && all.iter().all(|p| region.contains(*p)));
        // Back on the axes the rows are the box's lattice.
        for layers in [0, 2] {
            let a = body_points(&body("polygon", Some(turned(0.0)), layers), dp, 2);
            let b = body_points(&body("box", None, layers), dp, 2);
            assert_eq!(a.len(), b.len(), "layers {layers}");
            for p in &a {
                assert!(
                    b.iter().any(|q| (*p - *q).length() < 1e-9),
                    "{p:?} is not a box lattice point (layers {layers})"
                );
            }
        }
    }
}
