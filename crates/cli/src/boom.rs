//! The case's boom and slick as a rigid body and a fluid shape: where the boom sits on the
//! water's lattice, its still-water level, the body the solver moves and the slick's box. The
//! shapes themselves (skirts A-E and custom, the outline, particles and mass) and the
//! containment metrics are the `boom` crate's ([`skirt`], [`slick`], [`metrics`]), re-exported
//! here.

use crate::case::{Body, Case, DofSpec, FluidShape};
use anyhow::{bail, Result};
pub use boom::metrics;
pub use boom::skirt;
pub use boom::skirt::*;
pub use boom::slick::{self, volume_scaled_length, Slick};
use sph::bodies::polygon_properties;
use sph::math::Real;
use sph::waves::PistonWaves;

/// The still-water level under the boom: the top row of the water lattice (dp/2 above the
/// highest particle centre) of the fluid box that spans `x` (m).
pub fn lattice_water_level(c: &Case, x: Real) -> Option<Real> {
    lattice_water_column(c, x).map(|(_, level)| level)
}

/// The column of still water at `x` (m): (the lowest bottom, the highest lattice top) of the
/// fluid boxes that span `x`, both in m; the top as in [`lattice_water_level`].
pub fn lattice_water_column(c: &Case, x: Real) -> Option<(Real, Real)> {
    boxes_spanning(c, x)
        .map(|(min, max)| {
            let n = crate::setup::lattice_cells(max[1] - min[1], c.dp) as Real;
            (min[1], min[1] + n * c.dp)
        })
        .reduce(|a, b| (a.0.min(b.0), a.1.max(b.1)))
}

/// The x (m) of the left end of the water lattice under `x` (m): the min x of the first fluid
/// box that spans it (its particles sit at that x plus odd multiples of dp/2); None without one.
pub fn lattice_origin_x(c: &Case, x: Real) -> Option<Real> {
    boxes_spanning(c, x).next().map(|(min, _)| min[0])
}

/// The x range (m) of the first fluid box that spans `x` (m): where the water under the boom
/// begins and ends; None without one.
pub fn water_span_x(c: &Case, x: Real) -> Option<(Real, Real)> {
    boxes_spanning(c, x)
        .next()
        .map(|(min, max)| (min[0], max[0]))
}

/// The case's fluid boxes whose x range holds `x` (m), as (min, max) corners, in case order.
fn boxes_spanning(c: &Case, x: Real) -> impl Iterator<Item = ([Real; 2], [Real; 2])> + '_ {
    c.geometry.fluid.iter().filter_map(move |f| match f {
        FluidShape::Box { min, max, .. } if min[0] <= x && x <= max[0] => Some((*min, *max)),
        _ => None,
    })
}

/// The x (m) of the float's centre as built: `boom.x` moved by at most dp/2 so that the float's
/// particles lie on the water's lattice (their columns dp/2 either side of its lines,
/// [`lattice_origin_x`] plus whole numbers of dp). The water's and the slick's last columns then
/// sit one spacing from the float's first, as in one lattice, whatever `boom.x` is; where the
/// float is a whole number of dp wide its front face is a lattice line, dp/2 from both. Without
/// it they started 0.5 to 1.5 dp from the face, by how it fell on the lattice (docs/boom.md,
/// "The slick"). `boom.x` as set where no fluid box spans it.
pub fn placed_x(c: &Case, b: &Boom) -> Real {
    let Some(x0) = lattice_origin_x(c, b.x) else {
        return b.x;
    };
    // The float is round(width / dp) columns centred on x, its faces dp/2 outside its first
    // and last (skirt::geometry).
    let edge = b.x - 0.5 * b.float_cells(c.dp).0 as Real * c.dp;
    let k = ((edge - x0) / c.dp).round();
    b.x + (x0 + k * c.dp - edge)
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

/// The boom's heave period estimate (s): 2 pi sqrt(2 m / (rho g W)), its mass `mass` (kg/m)
/// doubled by the water moving with it (boom-short: 2 s measured, 1.8 s by this) over the
/// heave stiffness rho g W of a float `width` (m) wide in water of density `rho` (kg/m3) under
/// gravity `g` (m/s^2).
pub fn heave_period_estimate(mass: Real, rho: Real, g: Real, width: Real) -> Real {
    std::f64::consts::TAU * (2.0 * mass / (rho * g * width)).sqrt()
}

/// The waves the boom meets: the first body whose x makes waves (its name and
/// [`PistonWaves`]) and the encounter period (s) of the boom towed toward -x at `boom.speed`
/// through them, the waves running from the paddle toward the boom; None for a case without
/// a boom or without a wave maker.
pub fn wave_encounter(c: &Case) -> Option<(String, PistonWaves, Real)> {
    let b = c.boom.as_ref()?;
    let (body, w) = c.wave_maker()?;
    let paddle_x = match (&body.min, &body.max, &body.points) {
        (Some(lo), Some(hi), _) => 0.5 * (lo[0] + hi[0]),
        (_, _, Some(p)) if !p.is_empty() => p.iter().map(|q| q[0]).sum::<Real>() / p.len() as Real,
        _ => return None,
    };
    let encounter = w.encounter_period(b.x - paddle_x, -b.speed);
    Some((body.name.clone(), w, encounter))
}

/// How near the tow brings the boom to the wave maker: the name of the first body whose x makes
/// waves, the smallest distance (m) from that body's face toward the boom (its largest x at
/// rest) to the float's front face over the run (0 to `time.end`, along the (1 - cos) tow ramp),
/// and the waves' length (m); None for a case without a boom, a wave maker, or a boom that is
/// towed away from it.
pub fn wave_maker_approach(c: &Case) -> Result<Option<(String, Real, Real)>> {
    let (Some(b), Some((body, w))) = (c.boom.as_ref(), c.wave_maker()) else {
        return Ok(None);
    };
    let outline = crate::setup::body_outline(body);
    if outline.is_empty() {
        return Ok(None);
    }
    let face = outline.iter().map(|q| q.x).fold(Real::MIN, Real::max);
    let Some((_, g)) = boom_body(c)? else {
        return Ok(None);
    };
    if g.front_x < face || b.speed <= 0.0 {
        return Ok(None);
    }
    let tow = sph::bodies::Motion::Tow {
        speed: -b.speed,
        ramp: b.ramp,
    };
    let (moved, _, _) = tow.at(c.time.end);
    Ok(Some((
        body.name.clone(),
        g.front_x + moved - face,
        w.wavelength(),
    )))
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
    let n = set.particle_count(c.dp);
    if n > c.limits.max_particles as Real {
        bail!(
            "the boom alone would have about {:.3e} particles at dp = {} m, more than limits.max_particles = {} (raise dp or the limit)",
            n,
            c.dp,
            c.limits.max_particles
        );
    }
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
                g.float_bottom + 0.5 * g.float_height,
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

#[cfg(test)]
mod tests {
    use super::*;

    fn boom(kind: &str) -> Boom {
        toml::from_str(&format!("type = \"{kind}\"\nx = 5.0\n")).unwrap()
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

    /// The paper's tank: at 0.50 m/s for 30 s the float's front face (16.85 m at dp = 0.02)
    /// ends 0.5 (30 - 1.5) = 14.25 m further on, 2.60 m from the paddle's face at x = 0 (0.43 of
    /// the 6.12 m waves), and `check` warns; at 0.30 m/s (8.55 m on, 8.31 m off) it does not; in
    /// calm water (no wave maker) there is nothing to measure.
    #[test]
    fn how_near_the_tow_brings_the_boom_to_the_wave_maker() -> Result<()> {
        let at = |sets: &[&str]| -> Result<Option<(String, Real, Real)>> {
            let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
            wave_maker_approach(&crate::case::load(&crate::case::source("boom")?, &sets)?)
        };
        let (name, gap, length) = at(&["boom.speed=0.5"])?.unwrap();
        assert_eq!(name, "paddle");
        assert!(
            (gap - 2.60).abs() < 0.011 && (length - 6.121).abs() < 1e-3,
            "{gap} {length}"
        );
        let (_, gap, _) = at(&[])?.unwrap();
        assert!((gap - 8.31).abs() < 0.011, "{gap}");
        let calm = crate::case::load(&crate::case::source("boom-short")?, &[])?;
        assert!(calm.wave_maker().is_none() && wave_maker_approach(&calm)?.is_none());
        let warned = |sets: &[&str]| -> Result<bool> {
            let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
            let mut sets = sets;
            sets.extend([
                "dp=0.08".to_string(),
                "time.settle=0".into(),
                "boom.settled_mass=false".into(),
            ]);
            let c = crate::case::load(&crate::case::source("boom")?, &sets)?;
            let s = crate::setup::build(&c)?;
            Ok(s.warnings.iter().any(|w| w.contains("of the wave maker")))
        };
        assert!(warned(&["boom.speed=0.5"])? && !warned(&[])?);
        Ok(())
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

    /// The boom is put on the water's lattice, moved by at most dp/2: the float's particle
    /// columns on the lattice's centres, its face (whole numbers of dp: 8 columns, 0.32 m, at
    /// dp = 0.04) dp/2 before the first, and the last columns of water and of the slick dp/2
    /// before the face, wherever `boom.x` is.
    #[test]
    fn the_boom_is_on_the_water_lattice() -> Result<()> {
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
                let first = g
                    .particles
                    .iter()
                    .filter(|q| q.y > g.float_bottom)
                    .map(|q| q.x)
                    .fold(Real::INFINITY, Real::min);
                let k = first / dp - 0.5;
                assert!(
                    (k - k.round()).abs() < 1e-9,
                    "dp {dp}, x {x}: the float's first column at {first}"
                );
                // The float is whole numbers of dp (0.32 m at dp = 0.04), its face dp/2 out.
                let cols = (0.30 / dp).round();
                assert!((g.float_width - cols * dp).abs() < 1e-12, "dp {dp}");
                assert!(
                    (first - g.front_x - 0.5 * dp).abs() < 1e-9,
                    "dp {dp}, x {x}: face {}, first column {first}",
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
                        (first - x_last - dp).abs() < 1e-9,
                        "dp {dp}, x {x}: the last {what} column at {x_last}, the float's first at {first}"
                    );
                }
            }
        }
        Ok(())
    }
}
