//! Oil booms and the oil slick in front of them: the `[boom]` and `[slick]` sections of a case,
//! the skirt shapes A-E of the founding paper's Table 1 (and custom skirts of line and arc
//! segments), and how they become a rigid body and a fluid shape. docs/boom.md explains the
//! readings of the paper behind the shapes.
//!
//! Coordinates: x to the right, z up (m). The boom is towed to the left (-x), toward the oil;
//! its "front" is the -x side. Skirt angles are measured from the vertical, positive toward
//! the front.

use crate::case::{Body, Case, DofSpec, FluidShape};
use anyhow::{bail, Result};
use serde::{Deserialize, Serialize};
use sph::bodies::polygon_properties;
use sph::math::{Real, Vector};

/// A boom: a rectangular float at the water line with a skirt hanging from the middle of its
/// bottom, one rigid body, towed toward the front at `speed` with its heave free.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Boom {
    /// Skirt type: "A" (straight), "B", "C" (fold), "D", "E" (turn), or "custom" (`skirt`).
    #[serde(rename = "type", default = "d_type")]
    pub kind: String,
    /// Initial x of the float's centre (m), as set; the boom is built at most dp/2 from it, on
    /// the water's lattice ([`placed_x`]).
    pub x: f64,
    /// Still-water level the float sits in (m); default: the top of the water lattice.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub waterline: Option<f64>,
    /// Float width (m).
    #[serde(default = "d_float")]
    pub float_width: f64,
    /// Float height (m).
    #[serde(default = "d_float")]
    pub float_height: f64,
    /// Draft of the float: depth of its bottom below the still-water level (m); the boom's mass
    /// is what floats it there. Default: half the float height.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub draft: Option<f64>,
    /// Skirt height, the vertical distance from the float's bottom to the skirt's tip (m).
    #[serde(default = "d_skirt_height")]
    pub skirt_height: f64,
    /// Upper (vertical) skirt height H1 (m); default by type: A 1, B and D 1/2, C and E 2/3 of
    /// `skirt_height`. The lower skirt has the vertical height H2 = skirt_height - H1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub h1: Option<f64>,
    /// Angle of the lower skirt's end from the vertical, toward the front (degrees), B-E.
    #[serde(default = "d_angle")]
    pub angle: f64,
    /// Skirt thickness (m); represented by max(2, round(t / dp)) rows of particles dp apart.
    #[serde(default = "d_thickness")]
    pub skirt_thickness: f64,
    /// Custom skirt (`type = "custom"`): segments from the float's bottom downward.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub skirt: Vec<Segment>,
    /// Tow speed toward the front (m/s).
    #[serde(default = "d_speed")]
    pub speed: f64,
    /// Length of the smooth (1 - cos) start of the tow (s); the default 3 s is longer than the
    /// boom's heave period (about 2 s), so that the start excites little heave.
    #[serde(default = "d_ramp")]
    pub ramp: f64,
    /// Pitch: "locked" or "free".
    #[serde(default = "d_locked")]
    pub pitch: String,
    /// Heave: "free" or "locked".
    #[serde(default = "d_free")]
    pub heave: String,
    /// Ballast (kg per metre of boom) at the skirt's tip, a chain's weight: part of the mass
    /// that floats the boom at its draft (the rest is spread evenly over the outline), so it
    /// lowers the centre of mass without changing the draft. It matters when the pitch is free:
    /// without it the booms A-E are unstable in pitch (`check` says so).
    #[serde(default)]
    pub ballast: f64,
    /// Where the tow line pulls: "mass" (the centre of mass, the default), "float" (the float's
    /// centre) or "foot" (the skirt's tip, a bottom tension chain). It matters only when the
    /// pitch is free: the line's moment about the centre of mass turns the boom.
    #[serde(default = "d_tow_point")]
    pub tow_point: String,
    /// Take the boom's mass from settling (needs `time.settle`, heave free): the vertical
    /// fluid load on the boom held at its draft, over g, instead of rho_w times the area under
    /// the water line, so that the discrete fluid floats it at its draft.
    #[serde(default)]
    pub settled_mass: bool,
}

fn d_tow_point() -> String {
    "mass".into()
}

/// One piece of a custom skirt, traced downward from the float's bottom.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Segment {
    /// A straight piece of `length` (m) at `angle` from the vertical (degrees, + toward front).
    Line {
        /// Length (m).
        length: f64,
        /// Angle from the vertical (degrees).
        angle: f64,
    },
    /// A circular arc of `radius` (m), tangent to the piece before it, turning until its
    /// direction is `angle` from the vertical (degrees, + toward front).
    Arc {
        /// Radius (m).
        radius: f64,
        /// Direction at the arc's end (degrees from the vertical).
        angle: f64,
    },
}

/// The oil slick: a layer of `thickness` and `length` lying on the water in front of the boom,
/// its rear edge `gap` in front of the float's front face. The oil is the case's `oil` fluid.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Slick {
    /// Layer thickness (m); represented by max(1, round(thickness / dp)) rows of particles.
    #[serde(default = "d_slick_thickness")]
    pub thickness: f64,
    /// Length along the tank (m).
    #[serde(default = "d_slick_length")]
    pub length: f64,
    /// Distance from the float's front face to the slick's rear edge (m).
    #[serde(default)]
    pub gap: f64,
    /// Oil particles closer than this many dp belong to one body of oil (retention length).
    #[serde(default = "d_cluster")]
    pub cluster_radius: f64,
    /// Escaped oil fraction (of the oil's mass) that counts as failure.
    #[serde(default = "d_threshold")]
    pub failure_threshold: f64,
}

fn d_type() -> String {
    "C".into()
}
fn d_float() -> f64 {
    0.30
}
fn d_skirt_height() -> f64 {
    0.75
}
fn d_angle() -> f64 {
    45.0
}
fn d_thickness() -> f64 {
    0.04
}
fn d_speed() -> f64 {
    0.30
}
fn d_ramp() -> f64 {
    3.0
}
fn d_locked() -> String {
    "locked".into()
}
fn d_free() -> String {
    "free".into()
}
fn d_slick_thickness() -> f64 {
    0.01
}
fn d_slick_length() -> f64 {
    2.0
}
fn d_cluster() -> f64 {
    2.0
}
fn d_threshold() -> f64 {
    0.01
}

/// The skirt types of Table 1.
pub const SKIRT_TYPES: &[&str] = &["A", "B", "C", "D", "E", "custom"];

impl Boom {
    /// Upper skirt height H1 (m).
    pub fn upper_height(&self) -> f64 {
        self.h1.unwrap_or(match self.kind.as_str() {
            "B" | "D" => 0.5 * self.skirt_height,
            "C" | "E" => 2.0 / 3.0 * self.skirt_height,
            _ => self.skirt_height,
        })
    }

    /// The skirt as segments from the float's bottom downward.
    pub fn segments(&self) -> Vec<Segment> {
        let h1 = self.upper_height();
        let h2 = self.skirt_height - h1;
        let a = self.angle.to_radians();
        let mut s = vec![Segment::Line {
            length: h1,
            angle: 0.0,
        }];
        match self.kind.as_str() {
            "B" | "C" if h2 > 0.0 => s.push(Segment::Line {
                length: h2 / a.cos(),
                angle: self.angle,
            }),
            "D" | "E" if h2 > 0.0 => s.push(Segment::Arc {
                radius: h2 / a.sin(),
                angle: self.angle,
            }),
            "custom" => return self.skirt.clone(),
            _ => {}
        }
        s.retain(|g| !matches!(g, Segment::Line { length, .. } if *length <= 0.0));
        s
    }

    /// Whether the boom is free to pitch (`pitch = "free"`; locked otherwise).
    pub fn pitch_free(&self) -> bool {
        self.pitch == "free"
    }

    /// Effective draft (m).
    pub fn draft(&self) -> f64 {
        self.draft.unwrap_or(0.5 * self.float_height)
    }
}

/// Direction of a skirt piece at `angle` (radians from the vertical, + toward the front = -x).
fn direction(angle: Real) -> Vector {
    Vector::new(-angle.sin(), -angle.cos())
}

/// The skirt's centre line from `top` downward: straight pieces as their end points, arcs as
/// chords of at most 3 degrees (m).
pub fn centre_line(segments: &[Segment], top: Vector) -> Vec<Vector> {
    let mut pts = vec![top];
    let mut p = top;
    let mut dir_angle: Real = 0.0;
    for s in segments {
        match *s {
            Segment::Line { length, angle } => {
                dir_angle = angle.to_radians();
                p += direction(dir_angle) * length;
                pts.push(p);
            }
            Segment::Arc { radius, angle } => {
                let end = angle.to_radians();
                let turn = end - dir_angle;
                let n = ((turn.abs() / 3f64.to_radians()).ceil() as usize).max(1);
                let step = turn / n as Real;
                for k in 0..n {
                    // A chord of a circle: length 2 R sin(step / 2), at the middle direction.
                    let mid = dir_angle + (k as Real + 0.5) * step;
                    p += direction(mid) * (2.0 * radius * (0.5 * step).abs().sin());
                    pts.push(p);
                }
                dir_angle = end;
            }
        }
    }
    pts
}

/// The polyline `c` offset by `d` (m) to its left (seen walking from the first point to the
/// last), with mitred joins.
pub fn offset_line(c: &[Vector], d: Real) -> Vec<Vector> {
    if c.len() < 2 {
        // A single point (a skirt of no length) has no direction to offset along.
        return c.to_vec();
    }
    let normal = |a: Vector, b: Vector| (b - a).normalize_or_zero().perp();
    (0..c.len())
        .map(|i| {
            let n = if i == 0 {
                normal(c[0], c[1])
            } else if i + 1 == c.len() {
                normal(c[i - 1], c[i])
            } else {
                let (n0, n1) = (normal(c[i - 1], c[i]), normal(c[i], c[i + 1]));
                let m = (n0 + n1).normalize_or_zero();
                // The mitre: length 1 / cos(half the turn) along the bisector.
                m / m.dot(n0).max(0.2)
            };
            c[i] + n * d
        })
        .collect()
}

/// `n` points spaced evenly by arc length along the polyline `c`, at (j + 1/2) L / n.
pub fn points_along(c: &[Vector], n: usize) -> Vec<Vector> {
    let lens: Vec<Real> = c.windows(2).map(|w| (w[1] - w[0]).length()).collect();
    let total: Real = lens.iter().sum();
    let mut out = Vec::with_capacity(n);
    let (mut seg, mut start) = (0usize, 0.0);
    for j in 0..n {
        let s = (j as Real + 0.5) * total / n as Real;
        while seg + 1 < lens.len() && s > start + lens[seg] {
            start += lens[seg];
            seg += 1;
        }
        let f = ((s - start) / lens[seg].max(1e-300)).clamp(0.0, 1.0);
        out.push(c[seg] + (c[seg + 1] - c[seg]) * f);
    }
    out
}

/// Length of a polyline (m).
pub fn polyline_length(c: &[Vector]) -> Real {
    c.windows(2).map(|w| (w[1] - w[0]).length()).sum()
}

/// A boom turned into geometry at spacing dp.
#[derive(Clone, Debug)]
pub struct BoomGeometry {
    /// Closed outline, counter-clockwise: the float and the skirt as one polygon (m).
    pub outline: Vec<Vector>,
    /// Boundary particle positions (m): the float's lattice, then the skirt's rows.
    pub particles: Vec<Vector>,
    /// The skirt's centre line (m).
    pub centre_line: Vec<Vector>,
    /// Skirt thickness as represented: rows x dp (m).
    pub thickness: Real,
    /// Rows of particles across the skirt.
    pub rows: usize,
    /// Still-water level (m).
    pub waterline: Real,
    /// Float's front face x and rear face x (m).
    pub front_x: Real,
    /// Float's rear face x (m).
    pub rear_x: Real,
    /// Float's bottom z (m).
    pub float_bottom: Real,
    /// Largest x of the skirt's outline: oil beyond it has passed the skirt (m).
    pub skirt_rear_x: Real,
    /// Lowest z of the skirt (m).
    pub skirt_tip_z: Real,
    /// Mass per metre that floats the boom at its draft (kg/m): rho_w times the outline's area
    /// below the water line (Archimedes).
    pub mass: Real,
}

impl BoomGeometry {
    /// The skirt's horizontal reach toward the front (-x), from its top to its tip (m): 0 for a
    /// vertical skirt, negative for one bent toward the rear.
    pub fn forward_reach(&self) -> Real {
        match (self.centre_line.first(), self.centre_line.last()) {
            (Some(top), Some(tip)) => top.x - tip.x,
            _ => 0.0,
        }
    }

    /// The heave (m, negative: down) by which the tow's load on the skirt sinks the boom, for a
    /// tow force `tow` (N/m, the force pulling the boom toward the front, positive) in water of
    /// density `rho_water` (kg/m3) under gravity `g` (m/s2): the tow force over the wetted depth D
    /// (water line to the tip of the skirt's centre line) is the mean pressure
    /// difference across the boom; on the skirt's forward reach l_h it pushes down tow l_h / D,
    /// which the float carries by sinking that over rho g W (docs/boom.md, "Heave of a towed
    /// boom"). A model that takes the pressure difference as uniform over the depth.
    pub fn skirt_load_heave(&self, tow: Real, rho_water: Real, g: Real) -> Real {
        let tip = self.centre_line.last().map_or(self.skirt_tip_z, |p| p.y);
        let depth = self.waterline - tip;
        let width = self.rear_x - self.front_x;
        -tow * self.forward_reach() / depth / (rho_water * g * width)
    }
}

impl BoomGeometry {
    /// Centre of mass (m) and moment of inertia about it (kg m^2 per metre) of the boom with
    /// `ballast` kg/m at the skirt's tip (the end of its centre line) and the rest of its mass
    /// spread evenly over the outline.
    pub fn mass_distribution(&self, ballast: Real) -> (Vector, Real) {
        let (area, centroid, polar) = polygon_properties(&self.outline);
        let tip = self.centre_line.last().copied().unwrap_or(centroid);
        let spread = self.mass - ballast;
        let center = (centroid * spread + tip * ballast) / self.mass;
        let inertia = spread * polar / area
            + spread * (centroid - center).length_squared()
            + ballast * (tip - center).length_squared();
        (center, inertia)
    }

    /// The boom's metacentric height in pitch (m; negative: it capsizes when free to pitch):
    /// GM = z_B + BM - z_G, with B the centroid of the outline under the water line, BM the
    /// water plane's second moment W^3 / 12 over the area under water, G the centre of mass for
    /// `ballast` kg/m at the skirt's tip.
    pub fn pitch_metacentric_height(&self, ballast: Real) -> Real {
        let below = clip_below(&self.outline, self.waterline);
        let (area, b, _) = polygon_properties(&below);
        let w = self.rear_x - self.front_x;
        let bm = w.powi(3) / 12.0 / area;
        b.y + bm - self.mass_distribution(ballast).0.y
    }

    /// The least ballast (kg/m at the skirt's tip) that makes the pitch metacentric height
    /// positive; None when no ballast up to the whole mass does.
    pub fn ballast_for_pitch_stability(&self) -> Option<Real> {
        // GM falls linearly with the centre of mass, which moves linearly with the ballast.
        let (g0, g1) = (
            self.pitch_metacentric_height(0.0),
            self.pitch_metacentric_height(self.mass),
        );
        if g0 > 0.0 {
            Some(0.0)
        } else if g1 > 0.0 {
            Some(self.mass * (-g0) / (g1 - g0))
        } else {
            None
        }
    }
}

/// Clips a polygon (m) to the half plane z <= `level` (m) (Sutherland-Hodgman): the part of an
/// outline under a water level.
pub fn clip_below(poly: &[Vector], level: Real) -> Vec<Vector> {
    let mut out = Vec::new();
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        let (ina, inb) = (a.y <= level, b.y <= level);
        if ina {
            out.push(a);
        }
        if ina != inb {
            let t = (level - a.y) / (b.y - a.y);
            out.push(a + (b - a) * t);
        }
    }
    out
}

/// The still-water level under the boom: the top row of the water lattice (dp/2 above the
/// highest particle centre) of the fluid box that spans `x` (m).
pub fn lattice_water_level(c: &Case, x: Real) -> Option<Real> {
    lattice_water_column(c, x).map(|(_, level)| level)
}

/// The column of still water at `x` (m): (the lowest bottom, the highest lattice top) of the
/// fluid boxes that span `x`, both in m; the top as in [`lattice_water_level`].
pub fn lattice_water_column(c: &Case, x: Real) -> Option<(Real, Real)> {
    c.geometry
        .fluid
        .iter()
        .filter_map(|f| match f {
            FluidShape::Box { min, max, .. } if min[0] <= x && x <= max[0] => {
                let n = crate::setup::lattice_cells(max[1] - min[1], c.dp) as Real;
                Some((min[1], min[1] + n * c.dp))
            }
            _ => None,
        })
        .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
}

/// The x (m) of the left end of the water lattice under `x` (m): the min x of the first fluid
/// box that spans it (its particles sit at that x plus odd multiples of dp/2); None without one.
pub fn lattice_origin_x(c: &Case, x: Real) -> Option<Real> {
    c.geometry.fluid.iter().find_map(|f| match f {
        FluidShape::Box { min, max, .. } if min[0] <= x && x <= max[0] => Some(min[0]),
        _ => None,
    })
}

/// The x (m) of the float's centre as built: `boom.x` moved by at most dp/2 so that the float's
/// front face lies on a line of the water's lattice ([`lattice_origin_x`] plus a whole number of
/// dp). The water's and the slick's last columns then sit dp/2 from the face, as fluid does at a
/// wall, whatever `boom.x` is; without it they started 0.5 to 1.5 dp off, by how the face fell
/// on the lattice (docs/boom.md, "The slick"). `boom.x` as set where no fluid box spans it.
pub fn placed_x(c: &Case, b: &Boom) -> Real {
    let Some(x0) = lattice_origin_x(c, b.x) else {
        return b.x;
    };
    let face = b.x - 0.5 * b.float_width;
    let k = ((face - x0) / c.dp).round();
    b.x + (x0 + k * c.dp - face)
}

/// Builds the boom's outline, particles and mass at spacing `dp`, floating at `waterline` in
/// water of density `rho_water` (kg/m3), its float centred on `b.x` (the case's boom goes
/// through [`boom_body`], which first puts it on the water's lattice).
pub fn geometry(b: &Boom, dp: Real, waterline: Real, rho_water: Real) -> BoomGeometry {
    let draft = b.draft();
    let (w, hf) = (b.float_width, b.float_height);
    let zb = waterline - draft;
    let (xl, xr) = (b.x - 0.5 * w, b.x + 0.5 * w);
    let rows = ((b.skirt_thickness / dp).round() as usize).max(2);
    let t = rows as Real * dp;
    let line = centre_line(&b.segments(), Vector::new(b.x, zb));
    // Walking down the skirt, its left is the rear (+x): offset -t/2 is the front face.
    let front = offset_line(&line, -0.5 * t);
    let rear = offset_line(&line, 0.5 * t);
    let mut outline = vec![Vector::new(xl, zb)];
    outline.extend(front.iter().copied());
    outline.extend(rear.iter().rev().copied());
    outline.extend([
        Vector::new(xr, zb),
        Vector::new(xr, zb + hf),
        Vector::new(xl, zb + hf),
    ]);
    // The float: a lattice centred in the rectangle.
    let mut particles = Vec::new();
    let (nx, nz) = (
        ((w / dp).round() as usize).max(1),
        ((hf / dp).round() as usize).max(1),
    );
    let x0 = b.x - 0.5 * nx as Real * dp;
    let z0 = zb + 0.5 * (hf - nz as Real * dp);
    for i in 0..nx {
        for j in 0..nz {
            particles.push(Vector::new(
                x0 + (i as Real + 0.5) * dp,
                z0 + (j as Real + 0.5) * dp,
            ));
        }
    }
    // The skirt: rows dp apart across the thickness, each spaced about dp along its length
    // (none for a skirt of no height: the line is its top point alone).
    for k in (0..rows).filter(|_| line.len() >= 2) {
        let row = offset_line(&line, -0.5 * t + (k as Real + 0.5) * dp);
        let n = ((polyline_length(&row) / dp).round() as usize).max(1);
        particles.extend(points_along(&row, n));
    }
    let below = clip_below(&outline, waterline);
    let (area, _, _) = polygon_properties(&below);
    let skirt_rear_x = front
        .iter()
        .chain(&rear)
        .map(|p| p.x)
        .fold(Real::NEG_INFINITY, Real::max);
    let skirt_tip_z = front
        .iter()
        .chain(&rear)
        .map(|p| p.y)
        .fold(Real::INFINITY, Real::min);
    BoomGeometry {
        outline,
        particles,
        centre_line: line,
        thickness: t,
        rows,
        waterline,
        front_x: xl,
        rear_x: xr,
        float_bottom: zb,
        skirt_rear_x,
        skirt_tip_z,
        mass: rho_water * area.abs(),
    }
}

/// Name of the boom's body in bodies.csv.
pub const BOOM_BODY: &str = "boom";

/// Density (kg/m3) of the water the boom floats in: the fluid "water" if the case has it, else
/// the wall fluid.
pub fn water_density(c: &Case) -> Real {
    c.fluids
        .get("water")
        .or_else(|| c.fluids.get(&c.physics.wall_fluid))
        .map_or(1000.0, |f| f.rho0)
}

/// The boom's still-water level (m): as set, or the top of the water lattice at the float.
pub fn waterline(c: &Case, b: &Boom) -> Result<Real> {
    match b.waterline.or_else(|| lattice_water_level(c, b.x)) {
        Some(z) => Ok(z),
        None => bail!(
            "key `boom.waterline`: no fluid box spans the float at x = {} m; set boom.waterline (m)",
            b.x
        ),
    }
}

/// The case's boom as a rigid body (mass from the draft, towed, heave free) with its particles,
/// and its geometry, built at [`placed_x`]; None for a case without a boom.
pub fn boom_body(c: &Case) -> Result<Option<(Body, BoomGeometry)>> {
    let Some(set) = &c.boom else {
        return Ok(None);
    };
    let b = &Boom {
        x: placed_x(c, set),
        ..set.clone()
    };
    let g = geometry(b, c.dp, waterline(c, b)?, water_density(c));
    if b.ballast > g.mass {
        bail!(
            "key `boom.ballast`: {} kg/m is more than the boom's whole mass {:.3} kg/m (the mass that floats it at its draft): allowed 0 to {:.3}",
            b.ballast,
            g.mass,
            g.mass
        );
    }
    // Without ballast: the centroid, and the inertia left to the body set-up (the shape's with
    // the mass spread evenly, the same value).
    let (center, inertia) = if b.ballast > 0.0 {
        g.mass_distribution(b.ballast)
    } else {
        (polygon_properties(&g.outline).1, 0.0)
    };
    let body = Body {
        name: BOOM_BODY.into(),
        shape: "polygon".into(),
        min: None,
        max: None,
        points: Some(g.outline.iter().map(|p| [p.x, p.y]).collect()),
        thickness: 0.0,
        layers: 0,
        density: 0.0,
        mass: g.mass,
        inertia,
        center: Some([center.x, center.y]),
        x: DofSpec::Tow {
            speed: -b.speed,
            ramp: b.ramp,
        },
        z: if b.heave == "locked" {
            DofSpec::Locked
        } else {
            DofSpec::Free
        },
        rotation: if b.pitch_free() {
            DofSpec::Free
        } else {
            DofSpec::Locked
        },
        tow_point: match b.tow_point.as_str() {
            "float" => Some([
                0.5 * (g.front_x + g.rear_x),
                g.float_bottom + 0.5 * b.float_height,
            ]),
            "foot" => g.centre_line.last().map(|p| [p.x, p.y]),
            _ => None,
        },
        settled_mass: b.settled_mass,
        particles: Some(g.particles.clone()),
    };
    Ok(Some((body, g)))
}

/// The slick as a fluid box, and what represents it: (shape, rows, effective thickness m).
/// Its rows replace the top rows of water under it (round(rows rho_oil / rho_water) of them),
/// so that the oil floats near its hydrostatic level.
pub fn slick_shape(c: &Case, g: &BoomGeometry) -> Option<(FluidShape, usize, Real)> {
    let s = c.slick.as_ref()?;
    let dp = c.dp;
    let rho_o = c.fluids.get(&c.oil).map_or(900.0, |f| f.rho0);
    let rows = ((s.thickness / dp).round() as usize).max(1);
    let sunk = ((rows as Real * rho_o / water_density(c)).round() as usize).max(1);
    let top = g.waterline - sunk as Real * dp + rows as Real * dp;
    // The rear edge on the water lattice: at the float's face (boom::placed_x) less the gap,
    // rounded down to a lattice line.
    let x00 = lattice_origin_x(c, g.front_x).unwrap_or(0.0);
    let x1 = x00 + crate::setup::lattice_cells(g.front_x - s.gap - x00, dp) as Real * dp;
    let n = ((s.length / dp).round()).max(1.0);
    let x0 = x1 - n * dp;
    Some((
        FluidShape::Box {
            min: [x0, g.waterline - sunk as Real * dp],
            max: [x1, top],
            fluid: c.oil.clone(),
            surface: Some(top),
        },
        rows,
        rows as Real * dp,
    ))
}

/// A retention length `length` (m), measured or published for a slick of `volume_set` (m2 per
/// metre of boom), carried to a slick of `volume` of the same oil in the same current:
/// `length (volume / volume_set)^(2/3)` (m). The viscous-zone balance of a contained slick under a
/// uniform interfacial stress tau (Wilkinson 1973, J. Hydraulics Div. 99(5)),
/// d/dx(rho_o g Delta h^2 / 2) = tau with Delta = 1 - rho_o / rho_w, gives h^2 = 2 tau x /
/// (rho_o g Delta) from the slick's upstream edge, so V = (2/3) h(L) L and
/// L = (3 V / 2)^(2/3) (rho_o g Delta / (2 tau))^(1/3): at one stress the length goes as V^(2/3),
/// whatever the stress. Used to compare a run whose slick carries more oil than the reference's
/// (a layer thinner than dp is one row of particles) with that reference (docs/results.md).
pub fn volume_scaled_length(length: Real, volume: Real, volume_set: Real) -> Real {
    length * (volume / volume_set).powf(2.0 / 3.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn boom(kind: &str) -> Boom {
        toml::from_str(&format!("type = \"{kind}\"\nx = 5.0\n")).unwrap()
    }

    /// Every type's skirt has the same vertical height, 0.75 m; B-E end at 45 degrees, reaching
    /// forward by H2 tan(45) (fold) or R (1 - cos 45) with R = H2 / sin 45 (turn).
    #[test]
    fn skirts_have_the_same_height_and_the_stated_reach() {
        for (k, h2, reach) in [
            ("A", 0.0, 0.0),
            ("B", 0.375, 0.375),
            ("C", 0.25, 0.25),
            (
                "D",
                0.375,
                0.375 / 45f64.to_radians().sin() * (1.0 - 45f64.to_radians().cos()),
            ),
            (
                "E",
                0.25,
                0.25 / 45f64.to_radians().sin() * (1.0 - 45f64.to_radians().cos()),
            ),
        ] {
            let b = boom(k);
            assert!(
                (b.skirt_height - b.upper_height() - h2).abs() < 1e-12,
                "{k}"
            );
            let line = centre_line(&b.segments(), Vector::new(5.0, 2.0));
            let tip = *line.last().unwrap();
            assert!(
                (tip.y - (2.0 - 0.75)).abs() < 1e-12,
                "{k}: tip at {}",
                tip.y
            );
            assert!(
                (5.0 - tip.x - reach).abs() < 1e-12,
                "{k}: reach {}",
                5.0 - tip.x
            );
            if k != "A" {
                // The last piece points 45 degrees forward (an arc's last chord half a chord's
                // turn, 1.5 degrees, short of it).
                let n = line.len();
                let d = (line[n - 1] - line[n - 2]).normalize();
                let a = (-d.x).atan2(-d.y).to_degrees();
                let tol = if k == "B" || k == "C" {
                    1e-9
                } else {
                    1.5 + 1e-9
                };
                assert!((a - 45.0).abs() <= tol, "{k}: end direction {a} degrees");
            }
        }
    }

    /// The skirt-load heave: C reaches 0.25 m forward over a wetted depth of 0.9 m, so 100 N/m
    /// of tow sinks its 0.3 m float by 100 x 0.25 / 0.9 / (1000 x 9.81 x 0.3); A is not loaded
    /// and a skirt bent toward the rear lifts.
    #[test]
    fn skirt_load_heave_follows_the_forward_reach() {
        let g = |b: &Boom| geometry(b, 0.02, 2.0, 1000.0);
        let c = g(&boom("C"));
        assert!((c.forward_reach() - 0.25).abs() < 1e-12);
        let expect = -100.0 * 0.25 / 0.9 / (1000.0 * 9.81 * 0.3);
        assert!((c.skirt_load_heave(100.0, 1000.0, 9.81) - expect).abs() < 1e-12);
        assert_eq!(g(&boom("A")).skirt_load_heave(100.0, 1000.0, 9.81), 0.0);
        let back: Boom = toml::from_str(
            "type = \"custom\"\nx = 5.0\nskirt = [{ kind = \"line\", length = 0.5, angle = 0 }, { kind = \"line\", length = 0.2, angle = -30 }]\n",
        )
        .unwrap();
        let b = g(&back);
        assert!((b.forward_reach() + 0.1).abs() < 1e-12);
        assert!(b.skirt_load_heave(100.0, 1000.0, 9.81) > 0.0);
    }

    /// The arc is tangent to the vertical at its top: its first chord is 1.5 degrees off.
    #[test]
    fn turn_is_tangent_to_the_vertical() {
        let line = centre_line(&boom("D").segments(), Vector::ZERO);
        let i = line.iter().position(|p| p.y < -0.375 - 1e-9).unwrap();
        let d = (line[i] - line[i - 1]).normalize();
        assert!((d.x.atan2(-d.y).abs() - 1.5f64.to_radians()).abs() < 1e-9);
    }

    /// The boom's mass floats it at its draft: rho_w times the area under the water line, here
    /// the float's 0.3 x 0.15 plus the skirt's thickness times its length, 0.75 (A).
    #[test]
    fn mass_is_the_displaced_water() {
        let g = geometry(&boom("A"), 0.02, 2.24, 1000.0);
        assert_eq!(g.rows, 2);
        let expect = 1000.0 * (0.3 * 0.15 + 0.04 * 0.75);
        assert!((g.mass - expect).abs() < 1e-9 * expect, "{}", g.mass);
        // Fold: the lower skirt is 0.375 / cos 45 long; the mitre keeps the area t x length.
        let g = geometry(&boom("B"), 0.02, 2.24, 1000.0);
        let expect = 1000.0 * (0.3 * 0.15 + 0.04 * (0.375 + 0.375 * 2f64.sqrt()));
        assert!((g.mass - expect).abs() < 1e-9 * expect, "{}", g.mass);
    }

    /// The water column under a point: from the lowest box's bottom to the highest box's
    /// lattice top; oil-layer is water 0-0.9 m under oil 0.9-1.0 m, at dp = 1/30 the oil's
    /// 0.1 m is three rows exactly, at dp = 0.03 it is 0.09 m (three rows, 0.1 / 0.03 = 3.33).
    #[test]
    fn the_water_column_spans_every_box_at_x() {
        let src = crate::case::source("oil-layer").unwrap();
        for (dp, top) in [(1.0 / 30.0, 1.0), (0.03, 0.99)] {
            let c = crate::case::load(&src, &[format!("dp={dp}")]).unwrap();
            let (floor, level) = lattice_water_column(&c, 0.5).unwrap();
            assert_eq!(floor, 0.0);
            assert!((level - top).abs() < 1e-9, "dp {dp}: {level}");
            assert_eq!(lattice_water_level(&c, 0.5), Some(level));
        }
        let c = crate::case::load(&src, &[]).unwrap();
        assert_eq!(lattice_water_column(&c, 1.5), None);
    }

    /// Particles: none closer than 0.7 dp to another, the skirt's rows dp/2 inside its faces,
    /// and every particle inside the outline.
    #[test]
    fn particles_are_spaced_and_inside() {
        for k in ["A", "B", "C", "D", "E"] {
            let dp = 0.02;
            let g = geometry(&boom(k), dp, 2.24, 1000.0);
            let poly: Vec<[f64; 2]> = g.outline.iter().map(|p| [p.x, p.y]).collect();
            for (i, a) in g.particles.iter().enumerate() {
                assert!(crate::setup::inside_polygon(*a, &poly), "{k}: {a} outside");
                for b in &g.particles[i + 1..] {
                    assert!((*a - *b).length() > 0.7 * dp, "{k}: {a} and {b} overlap");
                }
            }
            let face = sph::boundary::normals::Surface::polyline(&g.outline, true);
            for a in &g.particles {
                if a.y < g.float_bottom - dp {
                    let d = face.nearest(*a).unwrap().1;
                    assert!(
                        (d - 0.5 * dp).abs() < 0.05 * dp,
                        "{k}: skirt particle {d} from face"
                    );
                }
            }
        }
    }

    /// Boom A at dp = 0.02 m (skirt 0.04 m thick): by hand, the water under its line is the float's
    /// 0.3 x 0.15 m and the skirt's 0.04 x 0.75 m, 0.075 m^2, centroid B 0.255 m down; BM =
    /// 0.3^3 / 12 / 0.075 = 0.03 m; with the mass spread evenly over the 0.12 m^2 outline G is
    /// 0.13125 m down, so GM = -0.255 + 0.03 + 0.13125 = -0.09375 m: unstable. Ballast at the tip
    /// (0.9 m down) moves G by (0.9 - 0.13125) m_b / M; the least that makes GM positive follows.
    #[test]
    fn pitch_stability_by_hand_and_the_ballast_that_gives_it() {
        let b = boom("A");
        let g = geometry(&b, 0.02, 1.0, 1000.0);
        assert!((g.mass - 75.0).abs() < 1e-9, "mass {}", g.mass);
        let gm = g.pitch_metacentric_height(0.0);
        assert!((gm + 0.09375).abs() < 1e-9, "GM {gm}");
        let need = 75.0 * 0.09375 / (0.9 - 0.13125);
        let m = g.ballast_for_pitch_stability().unwrap();
        assert!((m - need).abs() < 1e-9, "ballast {m} against {need}");
        assert!(g.pitch_metacentric_height(1.01 * m) > 0.0);
        assert!(g.pitch_metacentric_height(0.99 * m) < 0.0);
        // The centre of mass moves toward the tip; the inertia about it is the parallel-axis sum.
        let (c0, i0) = g.mass_distribution(0.0);
        let (c1, i1) = g.mass_distribution(m);
        assert!((c0.y - (1.0 - 0.13125)).abs() < 1e-9 && c1.y < c0.y && i1 > i0);
    }

    /// `boom.tow_point` puts the line at the float's centre or the skirt's tip, or leaves it at
    /// the centre of mass; a value outside the three names the key and the choices.
    #[test]
    fn tow_point_is_where_the_case_says() {
        let at = |v: &str| -> Result<(Option<[f64; 2]>, BoomGeometry)> {
            let sets = vec![format!("boom.tow_point={v}"), "boom.pitch=free".to_string()];
            let c = crate::case::load(&crate::case::source("boom-short")?, &sets)?;
            let (body, g) = boom_body(&c)?.unwrap();
            Ok((body.tow_point, g))
        };
        assert_eq!(at("mass").unwrap().0, None);
        let (p, g) = at("float").unwrap();
        let p = p.unwrap();
        assert!((p[0] - 0.5 * (g.front_x + g.rear_x)).abs() < 1e-12);
        assert!((p[1] - (g.float_bottom + 0.15)).abs() < 1e-12, "{p:?}");
        let (p, g) = at("foot").unwrap();
        let tip = *g.centre_line.last().unwrap();
        assert_eq!(p.unwrap(), [tip.x, tip.y]);
        assert!((tip.y - g.skirt_tip_z).abs() < 0.1);
        let e = format!("{:#}", at("bow").unwrap_err());
        assert!(e.contains("boom.tow_point") && e.contains("float"), "{e}");
    }

    /// The boom is put on the water's lattice, moved by at most dp/2, so that the last columns
    /// of water and of the slick sit dp/2 from the float's front face wherever `boom.x` is.
    #[test]
    fn the_float_face_is_on_the_water_lattice() -> Result<()> {
        for dp in [0.04, 0.05, 0.06] {
            for x in [3.8, 3.77, 3.813, 3.8251] {
                let sets = vec![
                    format!("dp={dp}"),
                    format!("boom.x={x}"),
                    "geometry.relax=0".to_string(),
                ];
                let c = crate::case::load(&crate::case::source("boom-short")?, &sets)?;
                let (_, g) = boom_body(&c)?.unwrap();
                let placed = 0.5 * (g.front_x + g.rear_x);
                assert!(
                    (placed - x).abs() <= 0.5 * dp + 1e-12,
                    "dp {dp}, x {x}: {placed}"
                );
                let k = g.front_x / dp;
                assert!(
                    (k - k.round()).abs() < 1e-9,
                    "dp {dp}, x {x}: face {}",
                    g.front_x
                );
                let s = crate::setup::build(&c)?;
                let p = &s.particles;
                let (oil, water) = (
                    c.phase_index(&c.oil).unwrap(),
                    c.phase_index("water").unwrap(),
                );
                let last = |phase: u8| {
                    (0..p.pos.len())
                        .filter(|&i| {
                            p.kind[i] == sph::particles::Kind::Fluid && p.phase[i] == phase
                        })
                        .filter(|&i| p.pos[i].x < g.front_x && p.pos[i].y > g.float_bottom)
                        .map(|i| p.pos[i].x)
                        .fold(Real::NEG_INFINITY, Real::max)
                };
                for (what, x_last) in [("oil", last(oil)), ("water", last(water))] {
                    assert!(
                        (g.front_x - x_last - 0.5 * dp).abs() < 1e-9,
                        "dp {dp}, x {x}: the last {what} column at {x_last}, the face at {}",
                        g.front_x
                    );
                }
            }
        }
        Ok(())
    }

    /// The V^(2/3) law from the balance itself: for heavy oil (950 against 1000) under
    /// tau = 0.5 Pa, integrate h(x) = sqrt(2 tau x / (rho_o g Delta)) from the upstream edge and
    /// find by bisection the length that holds a volume; four times the oil (one row at
    /// dp = 0.04 m against the paper's 0.01 m layer) lengthens the slick by 4^(2/3) = 2.52.
    #[test]
    fn viscous_zone_length_goes_as_the_two_thirds_power_of_the_volume() {
        let k = 950.0 * 9.81 * (1.0 - 950.0 / 1000.0);
        let tau = 0.5;
        let held = |l: Real| -> Real {
            let n = 20_000;
            // Midpoint sum of h over [0, l]; h is sqrt(x)-singular at 0, so the error is O(n^-1.5).
            (0..n)
                .map(|i| (2.0 * tau * (i as Real + 0.5) * l / n as Real / k).sqrt())
                .sum::<Real>()
                * l
                / n as Real
        };
        let length_for = |v: Real| -> Real {
            let (mut lo, mut hi) = (0.0, 100.0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if held(mid) < v {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        };
        let (l1, l4) = (length_for(0.02), length_for(0.08));
        let closed = (1.5 * 0.02 as Real).powf(2.0 / 3.0) * (k / (2.0 * tau)).powf(1.0 / 3.0);
        assert!((l1 / closed - 1.0).abs() < 1e-4, "{l1} against {closed}");
        let scaled = volume_scaled_length(l1, 0.08, 0.02);
        assert!((scaled / l4 - 1.0).abs() < 1e-4, "{scaled} against {l4}");
        assert!((scaled / l1 - 4.0f64.powf(2.0 / 3.0)).abs() < 1e-3);
    }
}
