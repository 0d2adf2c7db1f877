//! Case files: the TOML format of docs/case-format.md, its defaults, `--set` overrides and
//! validation with errors that name the file, the key, the value and what is allowed.

use anyhow::{anyhow, bail, Context, Result};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::Path;

/// The built-in cases: (name, TOML text); each one's description is its TOML's `description`
/// ([`builtin_description`]).
pub const BUILTIN: &[(&str, &str)] = &[
    ("boom", include_str!("../../../cases/boom.toml")),
    ("boom-short", include_str!("../../../cases/boom-short.toml")),
    (
        "still-water",
        include_str!("../../../cases/still-water.toml"),
    ),
    ("dam-break", include_str!("../../../cases/dam-break.toml")),
    ("corner", include_str!("../../../cases/corner.toml")),
    ("poiseuille", include_str!("../../../cases/poiseuille.toml")),
    ("oil-layer", include_str!("../../../cases/oil-layer.toml")),
    (
        "lock-exchange",
        include_str!("../../../cases/lock-exchange.toml"),
    ),
    ("channel", include_str!("../../../cases/channel.toml")),
    ("waves", include_str!("../../../cases/waves.toml")),
    (
        "floating-box",
        include_str!("../../../cases/floating-box.toml"),
    ),
    ("towed-box", include_str!("../../../cases/towed-box.toml")),
    ("bench", include_str!("../../../cases/bench.toml")),
];

/// A whole case, every setting with its default.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Case {
    /// Case name, used for the default run folder.
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Initial particle spacing (m).
    pub dp: f64,
    /// Time settings.
    pub time: Time,
    /// Physics and numerics.
    #[serde(default)]
    pub physics: Physics,
    /// Named fluids, referenced by fluid shapes. The library fluids ([`FLUID_LIBRARY`]) need not
    /// be defined; keys given for them override the library's values.
    #[serde(default)]
    pub fluids: BTreeMap<String, Fluid>,
    /// Simulation domain; fluid leaving it stops the run.
    #[serde(default)]
    pub domain: Domain,
    /// Fluid and wall shapes.
    #[serde(default)]
    pub geometry: Geometry,
    /// Rigid bodies: floating, towed, or driven (a piston wave maker).
    #[serde(default)]
    pub bodies: Vec<Body>,
    /// Damping zones that absorb waves.
    #[serde(default)]
    pub damping: Vec<Damping>,
    /// An oil boom (a rigid body made from the float and skirt settings), see docs/boom.md.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boom: Option<crate::boom::Boom>,
    /// The oil slick in front of the boom.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub slick: Option<crate::boom::Slick>,
    /// The oil of the slick: a fluid under `[fluids]` or a library fluid (light-oil, heavy-oil).
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub oil: String,
    /// Probes written to gauges.csv.
    #[serde(default)]
    pub gauges: Vec<Gauge>,
    /// Safety limits.
    #[serde(default)]
    pub limits: Limits,
}

impl Case {
    /// The smoothing length h = coefh sqrt(2) dp (m); the kernel reaches 2h.
    pub fn smoothing_length(&self) -> f64 {
        self.physics.coefh * 2f64.sqrt() * self.dp
    }

    /// The phase index particles of fluid `name` carry: its position among the case's fluids
    /// (in `fluids` order), which is also the order of the solver's phase table.
    pub fn phase_index(&self, name: &str) -> Option<u8> {
        self.fluids.keys().position(|k| k == name).map(|k| k as u8)
    }

    /// The first body whose x makes waves (a piston wave maker) and its linear waves, under
    /// the case's gravity; None without one.
    pub fn wave_maker(&self) -> Option<(&Body, sph::waves::PistonWaves)> {
        self.bodies.iter().find_map(|b| match b.x {
            DofSpec::Waves {
                height,
                period,
                depth,
                ..
            } => Some((
                b,
                sph::waves::PistonWaves::new(height, period, depth, -self.physics.gravity[1]),
            )),
            _ => None,
        })
    }

    /// Every rigid body: the case's `bodies`, then the boom (named "boom") if there is one.
    pub fn all_bodies(&self) -> Result<Vec<Body>> {
        let mut v = self.bodies.clone();
        if let Some((b, _)) = crate::boom::boom_body(self)? {
            v.push(b);
        }
        Ok(v)
    }

    /// Names of every rigid body, in bodies.csv order.
    pub fn body_names(&self) -> Vec<String> {
        let mut v: Vec<String> = self.bodies.iter().map(|b| b.name.clone()).collect();
        if self.boom.is_some() {
            v.push(crate::boom::BOOM_BODY.into());
        }
        v
    }
}

/// Time settings.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Time {
    /// End of the run (s).
    pub end: f64,
    /// Interval between outputs (s).
    pub output: f64,
    /// Courant number.
    #[serde(default = "d_cfl")]
    pub cfl: f64,
    /// dt floor as a fraction of h/c0.
    #[serde(default = "d_dt_min")]
    pub dt_min_factor: f64,
    /// First dt as a fraction of h/c0.
    #[serde(default = "d_one")]
    pub dt_initial_factor: f64,
    /// Interval between rows of gauges.csv and forces.csv (s); 0 = at every output.
    #[serde(default)]
    pub gauges: f64,
    /// Settling time before the clock starts (s; 0 = none): the fluid runs this long with its
    /// velocities damped (time constant a tenth of it), then starts at rest from where it
    /// settled, at t = 0. For cases without bodies.
    #[serde(default)]
    pub settle: f64,
}

/// Physics and numerics.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Physics {
    /// Gravity (m/s^2), [x, z].
    #[serde(default = "d_gravity")]
    pub gravity: [f64; 2],
    /// h = coefh sqrt(2) dp.
    #[serde(default = "d_coefh")]
    pub coefh: f64,
    /// c0 = coefsound sqrt(g depth), unless `c0` is set.
    #[serde(default = "d_coefsound")]
    pub coefsound: f64,
    /// Speed of sound (m/s); 0 = from coefsound.
    #[serde(default)]
    pub c0: f64,
    /// Still-water depth for c0 (m); 0 = the height of the fluid.
    #[serde(default)]
    pub depth: f64,
    /// Polytropic index of the Tait equation.
    #[serde(default = "d_gamma")]
    pub gamma: f64,
    /// "laminar-sps", "laminar" or "artificial".
    #[serde(default = "d_visc")]
    pub viscosity: String,
    /// Artificial viscosity coefficient.
    #[serde(default = "d_alpha")]
    pub alpha: f64,
    /// Smagorinsky constant.
    #[serde(default = "d_cs")]
    pub sps_cs: f64,
    /// Blin constant.
    #[serde(default = "d_ci")]
    pub sps_ci: f64,
    /// "fourtakas", "molteni" or "none".
    #[serde(default = "d_diff")]
    pub density_diffusion: String,
    /// delta-SPH coefficient.
    #[serde(default = "d_delta")]
    pub delta: f64,
    /// Particle shifting: "none" or "fickian".
    #[serde(default = "d_shifting")]
    pub shifting: String,
    /// Shifting coefficient A of dr = -A h |v| dt grad C.
    #[serde(default = "d_shift_coef")]
    pub shift_coef: f64,
    /// Free-surface threshold on the position divergence: particles under it are not shifted.
    #[serde(default = "d_shift_surface")]
    pub shift_surface: f64,
    /// XSPH coefficient epsilon: fluid particles also move toward their neighbours' mean
    /// velocity by epsilon of the difference; 0 is off.
    #[serde(default)]
    pub xsph: f64,
    /// Wall model: "mdbc" or "dbc".
    #[serde(default = "d_walls")]
    pub walls: String,
    /// mDBC's velocity condition for the viscous terms: "no-slip" or "free-slip".
    #[serde(default = "d_slip")]
    pub wall_slip: String,
    /// mDBC's dry wall particles (above a free surface) in a fluid neighbour's P_a pressure
    /// term: "full" (as wet ones, the default) or "near" (only within a spacing, in proportion to
    /// the pair's relative speed, or in full once the fluid particle is compressed past 1-2%: the
    /// contact-line rule of docs/physics.md).
    #[serde(default = "d_dry_walls")]
    pub dry_walls: String,
    /// The fluid whose rho0 and particle mass the walls take.
    #[serde(default = "d_water")]
    pub wall_fluid: String,
}

/// A named fluid: Newtonian, or Herschel-Bulkley-Papanastasiou (HBP) when `tau_y > 0` or
/// `n != 1`, with consistency mu = rho0 nu.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Fluid {
    /// Reference density (kg/m^3).
    pub rho0: f64,
    /// Kinematic viscosity (m^2/s); for HBP the consistency over rho0 (m^2 s^(n-2)).
    pub nu: f64,
    /// HBP yield stress tau_y (Pa); 0 = none.
    #[serde(default)]
    pub tau_y: f64,
    /// HBP power-law index n (-); 1 = Newtonian or Bingham.
    #[serde(default = "d_one")]
    pub n: f64,
    /// HBP (Papanastasiou) regularisation parameter m (s).
    #[serde(default = "d_hbp_m")]
    pub m: f64,
    /// Cap on the apparent kinematic viscosity (m^2/s); 0 = none. Needed for n < 1.
    #[serde(default)]
    pub nu_max: f64,
}

impl Fluid {
    /// Whether the fluid is non-Newtonian.
    pub fn is_hbp(&self) -> bool {
        self.tau_y > 0.0 || self.n != 1.0
    }
}

/// Fluids every case may use without defining them (paper.md): (name, rho0 kg/m3, nu m2/s).
pub const FLUID_LIBRARY: &[(&str, f64, f64)] = &[
    ("water", 1000.0, 1.0e-6),
    ("light-oil", 850.0, 3.32e-6),
    ("heavy-oil", 950.0, 3.00e-2),
];

/// The domain box; unset corners are found from the geometry.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Domain {
    /// Lower-left corner (m); empty = automatic.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<[f64; 2]>,
    /// Upper-right corner (m); empty = automatic.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<[f64; 2]>,
    /// Periodic in x between `domain.min[0]` and `domain.max[0]` (both must be set).
    #[serde(default)]
    pub periodic_x: bool,
}

/// Fluid and wall shapes.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq, Default)]
#[serde(deny_unknown_fields)]
pub struct Geometry {
    /// Regions filled with fluid particles.
    #[serde(default)]
    pub fluid: Vec<FluidShape>,
    /// Walls made of boundary particles.
    #[serde(default)]
    pub wall: Vec<WallShape>,
    /// Iterations of initial particle relaxation (0 = none).
    #[serde(default)]
    pub relax: u32,
}

/// A region filled with fluid particles on a lattice of spacing dp.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "shape", rename_all = "kebab-case", deny_unknown_fields)]
pub enum FluidShape {
    /// Axis-aligned box from `min` to `max` (m); particles at min + (i + 1/2) dp.
    Box {
        /// Lower-left corner (m).
        min: [f64; 2],
        /// Upper-right corner (m).
        max: [f64; 2],
        /// Fluid name.
        #[serde(default = "d_water")]
        fluid: String,
        /// Free-surface level for the initial hydrostatic density (m); default: the box top.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        surface: Option<f64>,
    },
    /// Polygon (m); lattice points (i + 1/2) dp inside it.
    Polygon {
        /// Vertices, in order.
        points: Vec<[f64; 2]>,
        /// Fluid name.
        #[serde(default = "d_water")]
        fluid: String,
        /// Free-surface level (m); default: the highest vertex.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        surface: Option<f64>,
    },
}

/// A wall of boundary particles.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "shape", rename_all = "kebab-case", deny_unknown_fields)]
pub enum WallShape {
    /// An open-topped tank whose inside is `min`..`max` (m): floor and two side walls,
    /// `layers` particles thick, corners filled; the wall faces are the box's edges.
    Tank {
        /// Inner lower-left corner (m).
        min: [f64; 2],
        /// Inner upper-right corner (m).
        max: [f64; 2],
        /// Particle layers.
        #[serde(default = "d_layers")]
        layers: u32,
        /// Also close the top.
        #[serde(default)]
        closed: bool,
    },
    /// A box filled with boundary particles at min + (i + 1/2) dp.
    Box {
        /// Lower-left corner (m).
        min: [f64; 2],
        /// Upper-right corner (m).
        max: [f64; 2],
    },
    /// A polyline wall face; `layers` rows of particles on the `side` of the line (seen walking
    /// from the first point to the last), the first row dp/2 from the line.
    Polyline {
        /// Vertices (m).
        points: Vec<[f64; 2]>,
        /// Particle layers.
        #[serde(default = "d_layers")]
        layers: u32,
        /// "left" or "right": where the wall's material is.
        #[serde(default = "d_right")]
        side: String,
    },
    /// A circular-arc wall face; `layers` rows of particles on the `side` of the circle, the first
    /// row dp/2 from it.
    Arc {
        /// Centre (m).
        center: [f64; 2],
        /// Radius of the wall face (m).
        radius: f64,
        /// Start angle (degrees, counter-clockwise from +x).
        start: f64,
        /// End angle (degrees); the arc runs counter-clockwise from start to end if end > start,
        /// clockwise otherwise.
        end: f64,
        /// Particle layers.
        #[serde(default = "d_layers")]
        layers: u32,
        /// "outside" or "inside": where the wall's material is.
        #[serde(default = "d_outside")]
        side: String,
    },
}

impl WallShape {
    /// The wall's particle layers, None for a filled box.
    pub fn layers(&self) -> Option<u32> {
        match self {
            WallShape::Tank { layers, .. }
            | WallShape::Polyline { layers, .. }
            | WallShape::Arc { layers, .. } => Some(*layers),
            WallShape::Box { .. } => None,
        }
    }
}

/// A rigid body made of boundary particles: a `box` (`min`, `max`) or a `polygon` (`points`),
/// filled with particles on the dp lattice, or only `layers` rows deep; or a `polyline`
/// (`points` along its centre line) of `thickness`, a thin plate or skirt, with rows of particles
/// parallel to the centre line.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// Name, for bodies.csv.
    pub name: String,
    /// "box", "polygon" or "polyline".
    pub shape: String,
    /// Box: lower-left corner (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min: Option<[f64; 2]>,
    /// Box: upper-right corner (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max: Option<[f64; 2]>,
    /// Polygon: vertices in order; polyline: points along the centre line (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub points: Option<Vec<[f64; 2]>>,
    /// Polyline: thickness (m), at least 2 dp.
    #[serde(default)]
    pub thickness: f64,
    /// Rows of particles inside the face; 0 = the whole shape filled.
    #[serde(default)]
    pub layers: u32,
    /// Density of the body's material (kg/m3): mass = density x area, unless `mass` is set.
    #[serde(default)]
    pub density: f64,
    /// Mass per metre of depth (kg/m); 0 = density x area.
    #[serde(default)]
    pub mass: f64,
    /// Moment of inertia about the centre of mass per metre (kg m2/m); 0 = that of the shape
    /// with its mass spread uniformly.
    #[serde(default)]
    pub inertia: f64,
    /// Centre of mass (m); default: the shape's centroid.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub center: Option<[f64; 2]>,
    /// Horizontal motion of the centre of mass.
    #[serde(default = "d_free")]
    pub x: DofSpec,
    /// Vertical motion of the centre of mass.
    #[serde(default = "d_free")]
    pub z: DofSpec,
    /// Rotation about the centre of mass.
    #[serde(default = "d_free")]
    pub rotation: DofSpec,
    /// Where the tow line (the constraints of a locked or prescribed x or z) acts, at the start
    /// (m); default: the centre of mass. Off it, a body free to rotate is turned by the line.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tow_point: Option<[f64; 2]>,
    /// Take the mass from settling (needs `time.settle` and a free z): after the settling, in
    /// which the body is held where it starts, its mass becomes the vertical fluid load it felt
    /// divided by g (the mass that the discrete fluid floats there), its inertia scaled alike.
    #[serde(default)]
    pub settled_mass: bool,
    /// Particle positions made by a generator (the boom), used instead of filling the shape.
    #[serde(skip)]
    pub particles: Option<Vec<sph::math::Vector>>,
}

/// How one degree of freedom of a body moves. In a case file: `"free"`, `"locked"`, or a table
/// naming a motion (displacement from the start, m or rad):
/// `{ tow = SPEED, ramp = S }`, `{ sine = AMPLITUDE, period = S, phase = DEG, ramp = S }`,
/// `{ waves = HEIGHT, period = S, depth = M, ramp_periods = N }` (a piston wave maker: the
/// stroke from Biesel's transfer function), `{ table = [[t, value], ...] }`.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(try_from = "toml::Value", into = "toml::Value")]
pub enum DofSpec {
    /// Moved by the fluid and gravity.
    Free,
    /// Held at its initial value.
    Locked,
    /// Constant speed (m/s or rad/s) after a smooth ramp of `ramp` seconds.
    Tow {
        /// Speed (m/s, rad/s for the rotation).
        speed: f64,
        /// Ramp (s).
        ramp: f64,
    },
    /// Ramped sine: amplitude sin(2 pi t / period + phase) R(t).
    Sine {
        /// Amplitude (m or rad).
        amplitude: f64,
        /// Period (s).
        period: f64,
        /// Phase (degrees).
        phase: f64,
        /// Ramp (s).
        ramp: f64,
    },
    /// First-order regular waves from a piston: height (m), period (s), still-water depth (m),
    /// ramp over this many periods.
    Waves {
        /// Wave height H (m).
        height: f64,
        /// Period T (s).
        period: f64,
        /// Still-water depth d at the paddle (m).
        depth: f64,
        /// Ramp length in periods.
        ramp_periods: f64,
    },
    /// Displacement (m or rad) interpolated linearly between (time s, value) points.
    Table {
        /// (time, value) points with increasing times.
        points: Vec<[f64; 2]>,
    },
}

fn d_free() -> DofSpec {
    DofSpec::Free
}

impl TryFrom<toml::Value> for DofSpec {
    type Error = String;
    fn try_from(v: toml::Value) -> std::result::Result<Self, String> {
        const FORMS: &str = "\"free\", \"locked\", or a motion: { tow = SPEED, ramp = S }, { sine = AMPLITUDE, period = S, phase = DEG, ramp = S }, { waves = HEIGHT, period = S, depth = M, ramp_periods = N }, { table = [[t, value], ...] }";
        match v {
            toml::Value::String(s) => match s.as_str() {
                "free" => Ok(DofSpec::Free),
                "locked" => Ok(DofSpec::Locked),
                _ => Err(format!(
                    "\"{s}\" is not a degree-of-freedom setting; expected {FORMS}"
                )),
            },
            toml::Value::Table(t) => {
                let kinds: Vec<&str> = ["tow", "sine", "waves", "table"]
                    .into_iter()
                    .filter(|k| t.contains_key(*k))
                    .collect();
                if kinds.len() != 1 {
                    return Err(format!("a motion table names exactly one of tow, sine, waves, table (got {kinds:?}); expected {FORMS}"));
                }
                let kind = kinds[0];
                let allowed: &[&str] = match kind {
                    "tow" => &["tow", "ramp"],
                    "sine" => &["sine", "period", "phase", "ramp"],
                    "waves" => &["waves", "period", "depth", "ramp_periods"],
                    _ => &["table"],
                };
                if let Some(k) = t.keys().find(|k| !allowed.contains(&k.as_str())) {
                    return Err(format!(
                        "unknown key `{k}` in a {kind} motion; allowed: {allowed:?}"
                    ));
                }
                let num = |k: &str, default: Option<f64>| -> std::result::Result<f64, String> {
                    match t.get(k) {
                        Some(toml::Value::Float(x)) => Ok(*x),
                        Some(toml::Value::Integer(x)) => Ok(*x as f64),
                        Some(o) => Err(format!(
                            "`{k}` of a {kind} motion must be a number, got {o}"
                        )),
                        None => default.ok_or_else(|| format!("a {kind} motion needs `{k}`")),
                    }
                };
                Ok(match kind {
                    "tow" => DofSpec::Tow {
                        speed: num("tow", None)?,
                        ramp: num("ramp", Some(0.0))?,
                    },
                    "sine" => DofSpec::Sine {
                        amplitude: num("sine", None)?,
                        period: num("period", None)?,
                        phase: num("phase", Some(0.0))?,
                        ramp: num("ramp", Some(0.0))?,
                    },
                    "waves" => DofSpec::Waves {
                        height: num("waves", None)?,
                        period: num("period", None)?,
                        depth: num("depth", None)?,
                        ramp_periods: num("ramp_periods", Some(3.0))?,
                    },
                    _ => {
                        let arr = t["table"]
                            .as_array()
                            .ok_or("`table` must be a list of [t, value] pairs")?;
                        let mut points = Vec::new();
                        for (i, e) in arr.iter().enumerate() {
                            let pair = e
                                .as_array()
                                .filter(|a| a.len() == 2)
                                .ok_or_else(|| format!("table[{i}] must be a [t, value] pair"))?;
                            let f = |x: &toml::Value| {
                                x.as_float().or_else(|| x.as_integer().map(|i| i as f64))
                            };
                            match (f(&pair[0]), f(&pair[1])) {
                                (Some(a), Some(b)) => points.push([a, b]),
                                _ => return Err(format!("table[{i}] must hold two numbers")),
                            }
                        }
                        DofSpec::Table { points }
                    }
                })
            }
            o => Err(format!("got {o}; expected {FORMS}")),
        }
    }
}

impl From<DofSpec> for toml::Value {
    fn from(d: DofSpec) -> toml::Value {
        let mut t = toml::Table::new();
        let mut put = |k: &str, v: f64| {
            t.insert(k.into(), toml::Value::Float(v));
        };
        match d {
            DofSpec::Free => return toml::Value::String("free".into()),
            DofSpec::Locked => return toml::Value::String("locked".into()),
            DofSpec::Tow { speed, ramp } => {
                put("tow", speed);
                put("ramp", ramp);
            }
            DofSpec::Sine {
                amplitude,
                period,
                phase,
                ramp,
            } => {
                put("sine", amplitude);
                put("period", period);
                put("phase", phase);
                put("ramp", ramp);
            }
            DofSpec::Waves {
                height,
                period,
                depth,
                ramp_periods,
            } => {
                put("waves", height);
                put("period", period);
                put("depth", depth);
                put("ramp_periods", ramp_periods);
            }
            DofSpec::Table { points } => {
                let a = points
                    .iter()
                    .map(|p| toml::Value::Array(vec![p[0].into(), p[1].into()]))
                    .collect();
                t.insert("table".into(), toml::Value::Array(a));
            }
        }
        toml::Value::Table(t)
    }
}

/// A damping zone: fluid velocities are reduced after each step by the factor
/// max(0, 1 - dt strength s^2), s = (x - x0)/(x1 - x0) clipped to 0..1 (x1 < x0 for a zone at the
/// left end).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Damping {
    /// Where the damping starts (m).
    pub x0: f64,
    /// Where it reaches full strength (m).
    pub x1: f64,
    /// Strength (1/s).
    #[serde(default = "d_damping")]
    pub strength: f64,
}

fn d_damping() -> f64 {
    10.0
}

/// A probe written to gauges.csv every output time.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Gauge {
    /// Pressure and velocity at a point (Shepard-normalised kernel interpolation).
    Point {
        /// Column prefix.
        name: String,
        /// Position (m).
        at: [f64; 2],
    },
    /// Pressure on a wall face at a point, interpolated from the fluid side (first-order
    /// corrected, exact for a hydrostatic field).
    WallPressure {
        /// Column prefix.
        name: String,
        /// A point on the wall face (m).
        at: [f64; 2],
    },
    /// Free-surface elevation on the vertical line at x.
    Elevation {
        /// Column prefix.
        name: String,
        /// x (m).
        x: f64,
    },
    /// Surge-front position: the largest x (or with `direction = "left"` the smallest) reached by
    /// fluid between z_min and z_max, of one fluid when `fluid` is set.
    Front {
        /// Column prefix.
        name: String,
        /// Only fluid at or below this z counts (m).
        #[serde(default = "d_inf")]
        z_max: f64,
        /// Only fluid at or above this z counts (m).
        #[serde(default = "d_neg_inf")]
        z_min: f64,
        /// Only this fluid counts; empty = every fluid.
        #[serde(default, skip_serializing_if = "String::is_empty")]
        fluid: String,
        /// "right" (the front moves toward +x, default) or "left".
        #[serde(default = "d_right")]
        direction: String,
    },
}

/// Safety limits.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Limits {
    /// Largest number of particles a case may create.
    #[serde(default = "d_max_particles")]
    pub max_particles: u64,
    /// Allowed density range as ratios of rho0.
    #[serde(default = "d_rho_limits")]
    pub density_ratio: [f64; 2],
}

fn d_cfl() -> f64 {
    0.2
}
fn d_dt_min() -> f64 {
    0.05
}
fn d_one() -> f64 {
    1.0
}
fn d_gravity() -> [f64; 2] {
    [0.0, -9.81]
}
fn d_coefh() -> f64 {
    1.2
}
fn d_coefsound() -> f64 {
    20.0
}
fn d_gamma() -> f64 {
    7.0
}
fn d_visc() -> String {
    "laminar-sps".into()
}
fn d_alpha() -> f64 {
    0.01
}
fn d_cs() -> f64 {
    0.12
}
fn d_ci() -> f64 {
    0.0066
}
fn d_diff() -> String {
    "fourtakas".into()
}
fn d_delta() -> f64 {
    0.1
}
fn d_shifting() -> String {
    "none".into()
}
fn d_shift_coef() -> f64 {
    2.0
}
fn d_shift_surface() -> f64 {
    1.5
}
fn d_walls() -> String {
    "mdbc".into()
}
fn d_slip() -> String {
    "no-slip".into()
}
fn d_dry_walls() -> String {
    "full".into()
}
fn d_water() -> String {
    "water".into()
}
fn d_right() -> String {
    "right".into()
}
fn d_outside() -> String {
    "outside".into()
}
fn d_layers() -> u32 {
    3
}
fn d_inf() -> f64 {
    1e9
}
fn d_max_particles() -> u64 {
    20_000_000
}
fn d_rho_limits() -> [f64; 2] {
    [0.7, 1.3]
}
fn d_neg_inf() -> f64 {
    -1e9
}
fn d_hbp_m() -> f64 {
    100.0
}

/// Fills `[fluids]` with the library fluids the case refers to (shapes' `fluid`, which defaults
/// to water, and `physics.wall_fluid`) or lists, keeping every key the case sets itself.
fn merge_fluid_library(table: &mut toml::Table) {
    let mut names: Vec<String> = Vec::new();
    let name_of =
        |v: Option<&toml::Value>| v.and_then(|x| x.as_str()).unwrap_or("water").to_string();
    if let Some(shapes) = table
        .get("geometry")
        .and_then(|g| g.get("fluid"))
        .and_then(|f| f.as_array())
    {
        for sh in shapes {
            names.push(name_of(sh.get("fluid")));
        }
    }
    names.push(name_of(
        table.get("physics").and_then(|p| p.get("wall_fluid")),
    ));
    if let Some(oil) = table.get("oil").and_then(|x| x.as_str()) {
        names.push(oil.to_string());
    }
    let fluids = table
        .entry("fluids")
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let Some(fluids) = fluids.as_table_mut() else {
        return;
    };
    names.extend(fluids.keys().cloned());
    for (lib, rho0, nu) in FLUID_LIBRARY {
        if !names.iter().any(|n| n == lib) {
            continue;
        }
        let e = fluids
            .entry(lib.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        if let Some(t) = e.as_table_mut() {
            t.entry("rho0").or_insert(toml::Value::Float(*rho0));
            t.entry("nu").or_insert(toml::Value::Float(*nu));
        }
    }
}

impl Default for Physics {
    fn default() -> Self {
        toml::from_str("").expect("defaults")
    }
}
impl Default for Limits {
    fn default() -> Self {
        toml::from_str("").expect("defaults")
    }
}

/// Where a case came from, for error messages.
#[derive(Clone, Debug)]
pub struct Source {
    /// File path or `built-in case NAME`.
    pub label: String,
    /// The TOML text.
    pub text: String,
}

/// Finds a case by built-in name or file path.
pub fn source(spec: &str) -> Result<Source> {
    if let Some((name, text)) = BUILTIN.iter().find(|(n, _)| *n == spec) {
        return Ok(Source {
            label: format!("built-in case `{name}`"),
            text: text.to_string(),
        });
    }
    let path = Path::new(spec);
    if !path.exists() {
        let names: Vec<&str> = BUILTIN.iter().map(|(n, _)| *n).collect();
        bail!(
            "`{spec}` is neither a built-in case ({}) nor an existing file",
            names.join(", ")
        );
    }
    let text = std::fs::read_to_string(path).with_context(|| format!("cannot read {spec}"))?;
    Ok(Source {
        label: spec.to_string(),
        text,
    })
}

/// The `description` of a built-in case's TOML text (what `boomsph cases` lists).
pub fn builtin_description(text: &str) -> String {
    text.parse::<toml::Table>()
        .ok()
        .and_then(|t| {
            t.get("description")
                .and_then(|d| d.as_str())
                .map(str::to_string)
        })
        .unwrap_or_default()
}

/// Reads the `case.toml` of a run folder (every default filled in, as the run wrote it).
pub fn load_run_case(run: &Path) -> Result<Case> {
    let path = run.join("case.toml");
    let text = std::fs::read_to_string(&path).with_context(|| {
        format!(
            "cannot read {} (is {} a run folder?)",
            path.display(),
            run.display()
        )
    })?;
    load(
        &Source {
            label: path.display().to_string(),
            text,
        },
        &[],
    )
}

/// Parses a case, applies `--set KEY=VALUE` overrides, fills defaults and validates.
pub fn load(src: &Source, sets: &[String]) -> Result<Case> {
    let mut table: toml::Table = src
        .text
        .parse()
        .map_err(|e: toml::de::Error| anyhow!("{}: {}", src.label, e))?;
    for s in sets {
        apply_set(&mut table, s).map_err(|e| anyhow!("--set {s}: {e}"))?;
    }
    note_sets_in_description(&mut table, sets);
    merge_fluid_library(&mut table);
    let case: Case = serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(|e| {
        // The inner message alone: its Display repeats the key ("in `dp`") on lines of its own.
        anyhow!(
            "{}: {}",
            src.label,
            key_error(&e.path().to_string(), e.inner().message().trim())
        )
    })?;
    validate(&case).map_err(|e| anyhow!("{}: {e}", src.label))?;
    Ok(case)
}

/// Appends the `--set` overrides to the case's description, so that the `case.toml` of a run
/// (and `show`, `report`) say what was changed from the case file: "...; run with dp=0.04,
/// boom.type=B". Left alone when no override was given or one sets `description` itself.
fn note_sets_in_description(table: &mut toml::Table, sets: &[String]) {
    let keys: Vec<&str> = sets
        .iter()
        .map(|s| s.split_once('=').map_or(s.as_str(), |(k, _)| k).trim())
        .collect();
    if sets.is_empty() || keys.contains(&"description") {
        return;
    }
    let written = table
        .get("description")
        .and_then(toml::Value::as_str)
        .unwrap_or("")
        .trim_end()
        .to_string();
    let list = sets
        .iter()
        .map(|s| {
            let (k, v) = s.split_once('=').unwrap_or((s.as_str(), ""));
            format!("{}={}", k.trim(), v.trim())
        })
        .collect::<Vec<_>>()
        .join(", ");
    let text = if written.is_empty() {
        format!("run with {list}")
    } else {
        format!("{written}; run with {list}")
    };
    table.insert("description".into(), toml::Value::String(text));
}

/// Whether two cases describe the same run: equal in everything but the free-text
/// description (which carries the `--set` overrides, `note_sets_in_description`) and, with
/// `ignore_end`, `time.end` (the one setting a resumed run may change).
pub fn same_run(a: &Case, b: &Case, ignore_end: bool) -> bool {
    let (mut a, mut b) = (a.clone(), b.clone());
    a.description.clear();
    b.description.clear();
    if ignore_end {
        a.time.end = 0.0;
        b.time.end = 0.0;
    }
    a == b
}

/// A deserialisation error as the user reads it: the key's path in the case (`path`, "." for
/// the top level, as serde_path_to_error writes it) and the message. A missing key is named in
/// full ("key `time.end` is missing"), not as its table plus serde's "missing field".
fn key_error(path: &str, message: &str) -> String {
    let missing = message
        .strip_prefix("missing field `")
        .and_then(|m| m.strip_suffix('`'));
    // serde names a tagged enum by its Rust type; the user writes a table with its tag key
    // (`shape = ...` for fluid shapes and walls, `kind = ...` for skirt segments and gauges).
    let tagged = message.find(", expected internally tagged enum ");
    let message = match tagged {
        Some(i) => {
            let ty = &message[i + ", expected internally tagged enum ".len()..];
            let tag = if ty.contains("Shape") {
                "shape"
            } else {
                "kind"
            };
            format!("{}, expected a table with a `{tag}` key", &message[..i])
        }
        None => message.to_string(),
    };
    let message = message.as_str();
    match (path, missing) {
        (".", Some(f)) => format!("key `{f}` is missing (it has no default)"),
        (p, Some(f)) => format!("key `{p}.{f}` is missing (it has no default)"),
        (".", None) => message.to_string(),
        (p, None) => format!("key `{p}`: {message}"),
    }
}

/// Applies one `KEY=VALUE` to a TOML table. KEY is a dotted path; a number selects an array
/// element (`gauges.0.x`), and the number one past the last appends a whole element
/// (`gauges.8={ ... }` on a list of eight; `gauges.0={ ... }` starts a list the case does not
/// have). VALUE is read as TOML (`0.02`, `true`, `[1, 2]`,
/// `"text"`), and taken as a plain string when it is not valid TOML
/// (`--set physics.viscosity=artificial`).
pub fn apply_set(table: &mut toml::Table, kv: &str) -> Result<()> {
    let (key, value) = kv
        .split_once('=')
        .ok_or_else(|| anyhow!("expected KEY=VALUE"))?;
    let key = key.trim();
    if key.is_empty() {
        bail!("empty key");
    }
    let value = parse_value(value.trim());
    let parts: Vec<&str> = key.split('.').collect();
    let mut root = toml::Value::Table(std::mem::take(table));
    let r = set_path(&mut root, &parts, 0, value);
    if let toml::Value::Table(t) = root {
        *table = t;
    }
    r
}

fn set_path(cur: &mut toml::Value, parts: &[&str], i: usize, value: toml::Value) -> Result<()> {
    let part = parts[i];
    let last = i + 1 == parts.len();
    let here = parts[..i].join(".");
    match cur {
        toml::Value::Table(t) => {
            if last {
                t.insert(part.to_string(), value);
                return Ok(());
            }
            // A missing key becomes a table, or a list when the next part is an index
            // (`--set gauges.0={...}` in a case without gauges starts the list).
            let next_is_index = parts[i + 1].bytes().all(|b| b.is_ascii_digit());
            let next = t.entry(part.to_string()).or_insert_with(|| {
                if next_is_index {
                    toml::Value::Array(Vec::new())
                } else {
                    toml::Value::Table(toml::Table::new())
                }
            });
            set_path(next, parts, i + 1, value)
        }
        toml::Value::Array(a) => {
            let idx: usize = part
                .parse()
                .map_err(|_| anyhow!("`{here}` is a list: use a number to pick an element"))?;
            let len = a.len();
            if idx == len && last {
                // One past the end appends: `--set gauges.8={...}` adds a ninth gauge.
                a.push(value);
                return Ok(());
            }
            let el = a.get_mut(idx).ok_or_else(|| {
                anyhow!(
                    "`{here}` has {len} elements; index {idx} is out of range (index {len} appends one)"
                )
            })?;
            if last {
                *el = value;
                return Ok(());
            }
            set_path(el, parts, i + 1, value)
        }
        _ => bail!("`{here}` is a value, not a table"),
    }
}

fn parse_value(s: &str) -> toml::Value {
    let doc = format!("v = {s}");
    match doc.parse::<toml::Table>() {
        Ok(mut t) => t.remove("v").unwrap_or(toml::Value::String(s.into())),
        Err(_) => toml::Value::String(s.into()),
    }
}

fn range_err(key: &str, v: impl std::fmt::Display, allowed: &str) -> anyhow::Error {
    anyhow!("key `{key}`: value {v} is not allowed; {allowed}")
}

/// A number as an error or warning shows it: plainly where that is short (0.3, 20, 1e4 as
/// 10000), in exponent form for the very large and very small (1e300, not its 301 digits;
/// 1e-9, not 0.000000001).
pub fn num(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && a.is_finite() && !(1e-4..1e7).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

fn positive(key: &str, v: f64, unit: &str) -> Result<()> {
    if !(v.is_finite() && v > 0.0) {
        return Err(range_err(
            key,
            num(v),
            &format!("must be a positive number ({unit})"),
        ));
    }
    Ok(())
}

fn within(key: &str, v: f64, lo: f64, hi: f64, unit: &str) -> Result<()> {
    if !(v.is_finite() && v >= lo && v <= hi) {
        return Err(range_err(
            key,
            num(v),
            &format!("allowed range {} to {} ({unit})", num(lo), num(hi)),
        ));
    }
    Ok(())
}

/// Checks every value against its allowed range.
pub fn validate(c: &Case) -> Result<()> {
    positive("dp", c.dp, "m")?;
    positive("time.end", c.time.end, "s")?;
    // A bound that no run reaches (11.6 days of physical time, 10^10 steps and more), so that
    // counts of steps and outputs stay within range.
    within("time.end", c.time.end, 0.0, 1e6, "s")?;
    positive("time.output", c.time.output, "s")?;
    within("time.cfl", c.time.cfl, 1e-3, 1.0, "-")?;
    within(
        "time.dt_min_factor",
        c.time.dt_min_factor,
        0.0,
        1.0,
        "fraction of h/c0",
    )?;
    within(
        "time.dt_initial_factor",
        c.time.dt_initial_factor,
        1e-3,
        1.0,
        "fraction of h/c0",
    )?;
    let p = &c.physics;
    for (i, g) in p.gravity.iter().enumerate() {
        within(&format!("physics.gravity[{i}]"), *g, -1e3, 1e3, "m/s2")?;
    }
    within("physics.coefh", p.coefh, 0.5, 4.0, "-")?;
    within("physics.coefsound", p.coefsound, 1.0, 1000.0, "-")?;
    within("physics.c0", p.c0, 0.0, 1e5, "m/s; 0 = from coefsound")?;
    within(
        "physics.depth",
        p.depth,
        0.0,
        1e5,
        "m; 0 = the fluid's height",
    )?;
    within("physics.gamma", p.gamma, 1.0, 10.0, "-")?;
    within("physics.alpha", p.alpha, 0.0, 10.0, "-")?;
    within("physics.sps_cs", p.sps_cs, 0.0, 1.0, "-")?;
    within("physics.sps_ci", p.sps_ci, 0.0, 1.0, "-")?;
    within("physics.delta", p.delta, 0.0, 1.0, "-")?;
    within("physics.shift_coef", p.shift_coef, 0.0, 10.0, "-")?;
    within("physics.shift_surface", p.shift_surface, 0.0, 2.0, "-")?;
    within("physics.xsph", p.xsph, 0.0, 1.0, "-")?;
    let one_of = |key: &str, v: &str, allowed: &[&str]| -> Result<()> {
        if !allowed.contains(&v) {
            return Err(range_err(
                key,
                format!("\"{v}\""),
                &format!("one of {allowed:?}"),
            ));
        }
        Ok(())
    };
    one_of(
        "physics.viscosity",
        &p.viscosity,
        &["laminar-sps", "laminar", "artificial"],
    )?;
    one_of(
        "physics.density_diffusion",
        &p.density_diffusion,
        &["fourtakas", "molteni", "none"],
    )?;
    one_of("physics.shifting", &p.shifting, &["none", "fickian"])?;
    one_of("physics.walls", &p.walls, &["mdbc", "dbc"])?;
    one_of("physics.wall_slip", &p.wall_slip, &["no-slip", "free-slip"])?;
    one_of("physics.dry_walls", &p.dry_walls, &["full", "near"])?;
    within(
        "time.gauges",
        c.time.gauges,
        0.0,
        1e6,
        "s; 0 = at every output",
    )?;
    within(
        "time.settle",
        c.time.settle,
        0.0,
        100.0,
        "s; 0 = no settling",
    )?;
    if c.fluids.is_empty() {
        bail!("key `fluids`: at least one fluid is needed");
    }
    if c.fluids.len() > 200 {
        bail!("key `fluids`: at most 200 fluids");
    }
    for (name, f) in &c.fluids {
        let k = |key: &str| format!("fluids.{name}.{key}");
        within(&k("rho0"), f.rho0, 1.0, 1e5, "kg/m3")?;
        within(&k("nu"), f.nu, 0.0, 1e3, "m2/s")?;
        within(&k("tau_y"), f.tau_y, 0.0, 1e6, "Pa")?;
        within(&k("n"), f.n, 0.1, 3.0, "-")?;
        within(&k("m"), f.m, 0.0, 1e8, "s")?;
        within(&k("nu_max"), f.nu_max, 0.0, 1e6, "m2/s; 0 = no cap")?;
        if f.tau_y > 0.0 && f.m <= 0.0 {
            return Err(range_err(
                &k("m"),
                f.m,
                "must be positive when tau_y > 0 (the Papanastasiou regularisation; the viscosity at rest is nu + m tau_y/rho0)",
            ));
        }
        if f.n < 1.0 && f.nu_max <= 0.0 {
            return Err(range_err(
                &k("nu_max"),
                f.nu_max,
                "a shear-thinning fluid (n < 1) has infinite viscosity at rest: give a cap nu_max > 0 (m2/s)",
            ));
        }
        if f.is_hbp() && p.viscosity == "artificial" {
            bail!(
                "key `fluids.{name}`: a non-Newtonian fluid (tau_y > 0 or n != 1) needs physics.viscosity = \"laminar\" or \"laminar-sps\", not \"artificial\""
            );
        }
    }
    let fluid_known = |key: &str, name: &str| -> Result<()> {
        if !c.fluids.contains_key(name) {
            let names: Vec<&String> = c.fluids.keys().collect();
            return Err(range_err(
                key,
                format!("\"{name}\""),
                &format!(
                    "a fluid defined under [fluids] ({names:?}) or a library fluid ({})",
                    FLUID_LIBRARY
                        .iter()
                        .map(|f| f.0)
                        .collect::<Vec<_>>()
                        .join(", ")
                ),
            ));
        }
        Ok(())
    };
    fluid_known("physics.wall_fluid", &p.wall_fluid)?;
    let finite2 = |key: &str, v: [f64; 2]| -> Result<()> {
        if !(v[0].is_finite() && v[1].is_finite() && v[0].abs() < 1e6 && v[1].abs() < 1e6) {
            return Err(range_err(
                key,
                format!("{v:?}"),
                "finite coordinates under 1e6 m",
            ));
        }
        Ok(())
    };
    let boxed = |key: &str, min: [f64; 2], max: [f64; 2]| -> Result<()> {
        finite2(&format!("{key}.min"), min)?;
        finite2(&format!("{key}.max"), max)?;
        if !(max[0] > min[0] && max[1] > min[1]) {
            return Err(range_err(
                &format!("{key}.max"),
                format!("{max:?}"),
                &format!("must be above and right of min {min:?}"),
            ));
        }
        Ok(())
    };
    if c.geometry.fluid.is_empty() {
        bail!("key `geometry.fluid`: the case has no fluid (add a [[geometry.fluid]] shape)");
    }
    for (i, f) in c.geometry.fluid.iter().enumerate() {
        let key = format!("geometry.fluid[{i}]");
        match f {
            FluidShape::Box {
                min,
                max,
                fluid,
                surface,
            } => {
                boxed(&key, *min, *max)?;
                fluid_known(&format!("{key}.fluid"), fluid)?;
                if let Some(s) = surface {
                    within(&format!("{key}.surface"), *s, -1e6, 1e6, "m")?;
                }
            }
            FluidShape::Polygon {
                points,
                fluid,
                surface,
            } => {
                if points.len() < 3 {
                    bail!(
                        "key `{key}.points`: a polygon needs at least 3 points, got {}",
                        points.len()
                    );
                }
                for (j, q) in points.iter().enumerate() {
                    finite2(&format!("{key}.points[{j}]"), *q)?;
                }
                fluid_known(&format!("{key}.fluid"), fluid)?;
                if let Some(s) = surface {
                    within(&format!("{key}.surface"), *s, -1e6, 1e6, "m")?;
                }
            }
        }
    }
    for (i, w) in c.geometry.wall.iter().enumerate() {
        let key = format!("geometry.wall[{i}]");
        match w {
            WallShape::Tank {
                min, max, layers, ..
            } => {
                boxed(&key, *min, *max)?;
                within(&format!("{key}.layers"), *layers as f64, 1.0, 20.0, "-")?;
            }
            WallShape::Box { min, max } => boxed(&key, *min, *max)?,
            WallShape::Polyline {
                points,
                layers,
                side,
            } => {
                if points.len() < 2 {
                    bail!(
                        "key `{key}.points`: a polyline needs at least 2 points, got {}",
                        points.len()
                    );
                }
                for (j, q) in points.iter().enumerate() {
                    finite2(&format!("{key}.points[{j}]"), *q)?;
                }
                let length: f64 = points
                    .windows(2)
                    .map(|w| (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]))
                    .sum();
                if length < 0.5 * c.dp {
                    bail!(
                        "key `{key}.points`: the polyline is {} m long, less than dp/2 = {} m: it would have no particles (give points that are apart)",
                        num(length),
                        num(0.5 * c.dp)
                    );
                }
                within(&format!("{key}.layers"), *layers as f64, 1.0, 20.0, "-")?;
                one_of(&format!("{key}.side"), side, &["left", "right"])?;
            }
            WallShape::Arc {
                center,
                radius,
                start,
                end,
                layers,
                side,
            } => {
                finite2(&format!("{key}.center"), *center)?;
                within(&format!("{key}.radius"), *radius, 1e-9, 1e6, "m")?;
                within(&format!("{key}.start"), *start, -720.0, 720.0, "degrees")?;
                within(&format!("{key}.end"), *end, -720.0, 720.0, "degrees")?;
                let sweep = (end - start).abs();
                if !(sweep > 0.0 && sweep <= 360.0) {
                    return Err(range_err(
                        &format!("{key}.end"),
                        end,
                        &format!("must differ from start ({start}) by more than 0 and at most 360 degrees"),
                    ));
                }
                within(&format!("{key}.layers"), *layers as f64, 1.0, 20.0, "-")?;
                one_of(&format!("{key}.side"), side, &["outside", "inside"])?;
                if side == "inside" && (*layers as f64) * c.dp >= *radius {
                    return Err(range_err(
                        &format!("{key}.layers"),
                        layers,
                        &format!(
                            "with side = \"inside\" the layers ({layers} x dp = {} m) must fit within the radius {radius} m",
                            *layers as f64 * c.dp
                        ),
                    ));
                }
            }
        }
    }
    let mut body_names = std::collections::HashSet::new();
    for (i, b) in c.bodies.iter().enumerate() {
        let key = format!("bodies[{i}]");
        if c.boom.is_some() && b.name == crate::boom::BOOM_BODY {
            return Err(range_err(
                &format!("{key}.name"),
                "\"boom\"",
                "another name: \"boom\" is the [boom] section's body",
            ));
        }
        if b.name.is_empty() || b.name.contains([',', '"', '\n', '.']) {
            return Err(range_err(
                &format!("{key}.name"),
                format!("\"{}\"", b.name),
                "a non-empty name without commas, dots or quotes",
            ));
        }
        if !body_names.insert(b.name.clone()) {
            return Err(range_err(
                &format!("{key}.name"),
                format!("\"{}\"", b.name),
                "body names must be unique",
            ));
        }
        one_of(
            &format!("{key}.shape"),
            &b.shape,
            &["box", "polygon", "polyline"],
        )?;
        if b.shape == "box" {
            match (b.min, b.max) {
                (Some(a), Some(z)) => boxed(&key, a, z)?,
                _ => bail!("key `{key}`: a box body needs `min` and `max` (m)"),
            }
            if b.points.is_some() {
                bail!("key `{key}.points`: a box body takes `min` and `max`, not `points`");
            }
        } else {
            let Some(pts) = &b.points else {
                bail!("key `{key}`: a {} body needs `points` (m)", b.shape);
            };
            let need = if b.shape == "polygon" { 3 } else { 2 };
            if pts.len() < need {
                bail!(
                    "key `{key}.points`: a {} needs at least {need} points, got {}",
                    b.shape,
                    pts.len()
                );
            }
            if b.shape == "polyline" {
                if !(b.thickness >= 2.0 * c.dp * (1.0 - 1e-9) && b.thickness < 1e3) {
                    return Err(range_err(
                        &format!("{key}.thickness"),
                        b.thickness,
                        &format!(
                            "a polyline body needs a thickness of at least 2 dp = {} m (two rows of particles) (m)",
                            2.0 * c.dp
                        ),
                    ));
                }
                if pts.windows(2).any(|w| w[0] == w[1]) {
                    bail!("key `{key}.points`: two consecutive points are the same");
                }
            }
            for (j, q) in pts.iter().enumerate() {
                finite2(&format!("{key}.points[{j}]"), *q)?;
            }
            if b.min.is_some() || b.max.is_some() {
                bail!("key `{key}`: a polygon body takes `points`, not `min`/`max`");
            }
        }
        within(
            &format!("{key}.layers"),
            b.layers as f64,
            0.0,
            100.0,
            "rows; 0 = filled",
        )?;
        if b.settled_mass {
            settled_mass_allowed(c, &format!("{key}.settled_mass"), &b.z)?;
        }
        within(&format!("{key}.density"), b.density, 0.0, 1e5, "kg/m3")?;
        within(
            &format!("{key}.mass"),
            b.mass,
            0.0,
            1e9,
            "kg/m; 0 = density x area",
        )?;
        within(
            &format!("{key}.inertia"),
            b.inertia,
            0.0,
            1e12,
            "kg m2/m; 0 = from the shape",
        )?;
        if let Some(cm) = b.center {
            finite2(&format!("{key}.center"), cm)?;
        }
        let dofs = [("x", &b.x), ("z", &b.z), ("rotation", &b.rotation)];
        if dofs.iter().any(|(_, d)| **d == DofSpec::Free) && b.mass <= 0.0 && b.density <= 0.0 {
            bail!(
                "key `{key}.density`: a body with a free degree of freedom needs a mass: set density (kg/m3) or mass (kg/m)"
            );
        }
        for (n, d) in dofs {
            let k = format!("{key}.{n}");
            match d {
                DofSpec::Free | DofSpec::Locked => {}
                DofSpec::Tow { speed, ramp } => {
                    within(&format!("{k}.tow"), *speed, -100.0, 100.0, "m/s or rad/s")?;
                    within(&format!("{k}.ramp"), *ramp, 0.0, 1e5, "s")?;
                }
                DofSpec::Sine {
                    amplitude,
                    period,
                    phase,
                    ramp,
                } => {
                    within(&format!("{k}.sine"), *amplitude, -1e3, 1e3, "m or rad")?;
                    within(&format!("{k}.period"), *period, 1e-6, 1e6, "s")?;
                    within(&format!("{k}.phase"), *phase, -360.0, 360.0, "degrees")?;
                    within(&format!("{k}.ramp"), *ramp, 0.0, 1e5, "s")?;
                }
                DofSpec::Waves {
                    height,
                    period,
                    depth,
                    ramp_periods,
                } => {
                    if n != "x" {
                        bail!("key `{k}`: a piston wave maker moves in x only (set `x = {{ waves = ... }}`)");
                    }
                    within(
                        &format!("{k}.waves"),
                        *height,
                        1e-6,
                        100.0,
                        "m, the wave height",
                    )?;
                    within(&format!("{k}.period"), *period, 1e-3, 1e4, "s")?;
                    within(&format!("{k}.depth"), *depth, 1e-3, 1e4, "m")?;
                    within(
                        &format!("{k}.ramp_periods"),
                        *ramp_periods,
                        0.0,
                        1e3,
                        "periods",
                    )?;
                }
                DofSpec::Table { points } => {
                    if points.is_empty() {
                        bail!("key `{k}.table`: give at least one [t, value] point");
                    }
                    for (j, q) in points.iter().enumerate() {
                        finite2(&format!("{k}.table[{j}]"), *q)?;
                    }
                    if points.windows(2).any(|w| w[1][0] <= w[0][0]) {
                        bail!("key `{k}.table`: the times must increase strictly");
                    }
                }
            }
        }
    }
    if let Some(b) = &c.boom {
        validate_boom(c, b, &one_of)?;
    }
    if let Some(sl) = &c.slick {
        if c.boom.is_none() {
            bail!("key `slick`: a slick lies in front of a boom: add a [boom] section");
        }
        if c.oil.is_empty() {
            bail!("key `oil`: the slick needs an oil: set oil = \"heavy-oil\" or \"light-oil\" (or a fluid under [fluids])");
        }
        within("slick.thickness", sl.thickness, 1e-6, 100.0, "m")?;
        within("slick.length", sl.length, 1e-6, 1e4, "m")?;
        within("slick.gap", sl.gap, 0.0, 1e4, "m")?;
        within("slick.cluster_radius", sl.cluster_radius, 1.0, 10.0, "dp")?;
        within(
            "slick.failure_threshold",
            sl.failure_threshold,
            0.0,
            1.0,
            "fraction of the oil's mass",
        )?;
    }
    if !c.oil.is_empty() {
        fluid_known("oil", &c.oil)?;
        if c.oil == "water" {
            return Err(range_err("oil", "\"water\"", "an oil, not water"));
        }
    }
    for (i, d) in c.damping.iter().enumerate() {
        let key = format!("damping[{i}]");
        within(&format!("{key}.x0"), d.x0, -1e6, 1e6, "m")?;
        within(&format!("{key}.x1"), d.x1, -1e6, 1e6, "m")?;
        if d.x1 == d.x0 {
            return Err(range_err(
                &format!("{key}.x1"),
                d.x1,
                "must differ from x0 (x1 > x0 damps toward +x, x1 < x0 toward -x)",
            ));
        }
        within(&format!("{key}.strength"), d.strength, 0.0, 1e4, "1/s")?;
    }
    within(
        "geometry.relax",
        c.geometry.relax as f64,
        0.0,
        10000.0,
        "iterations",
    )?;
    if let Some(m) = c.domain.min {
        finite2("domain.min", m)?;
    }
    if let Some(m) = c.domain.max {
        finite2("domain.max", m)?;
    }
    if let (Some(a), Some(b)) = (c.domain.min, c.domain.max) {
        boxed("domain", a, b)?;
    }
    if c.domain.periodic_x && (c.domain.min.is_none() || c.domain.max.is_none()) {
        return Err(range_err(
            "domain.periodic_x",
            true,
            "a periodic domain needs domain.min and domain.max set: its width is the period",
        ));
    }
    let mut names = std::collections::HashSet::new();
    for (i, g) in c.gauges.iter().enumerate() {
        let key = format!("gauges[{i}]");
        let name = match g {
            Gauge::Point { name, at } | Gauge::WallPressure { name, at } => {
                finite2(&format!("{key}.at"), *at)?;
                name
            }
            Gauge::Elevation { name, x } => {
                within(&format!("{key}.x"), *x, -1e6, 1e6, "m")?;
                name
            }
            Gauge::Front {
                name,
                z_max,
                z_min,
                fluid,
                direction,
            } => {
                if z_max.is_nan() {
                    return Err(range_err(&format!("{key}.z_max"), z_max, "a number (m)"));
                }
                if z_min.is_nan() || *z_min > *z_max {
                    return Err(range_err(
                        &format!("{key}.z_min"),
                        z_min,
                        &format!("a number (m) not above z_max = {z_max}"),
                    ));
                }
                if !fluid.is_empty() {
                    fluid_known(&format!("{key}.fluid"), fluid)?;
                }
                one_of(&format!("{key}.direction"), direction, &["right", "left"])?;
                name
            }
        };
        if name.is_empty() || name.contains([',', '"', '\n']) {
            return Err(range_err(
                &format!("{key}.name"),
                format!("\"{name}\""),
                "a non-empty name without commas or quotes",
            ));
        }
        if !names.insert(name.clone()) {
            return Err(range_err(
                &format!("{key}.name"),
                format!("\"{name}\""),
                "gauge names must be unique",
            ));
        }
    }
    within(
        "limits.max_particles",
        c.limits.max_particles as f64,
        1.0,
        1e9,
        "particles",
    )?;
    let [lo, hi] = c.limits.density_ratio;
    if !(lo > 0.0 && lo < 1.0 && hi > 1.0 && hi < 10.0) {
        return Err(range_err(
            "limits.density_ratio",
            format!("{:?}", c.limits.density_ratio),
            "[min, max] with 0 < min < 1 < max < 10",
        ));
    }
    Ok(())
}

/// A check that a string setting is one of the allowed values.
type OneOf = dyn Fn(&str, &str, &[&str]) -> Result<()>;

/// `settled_mass` at `key` needs settling to take the mass from and a heave the mass acts on.
fn settled_mass_allowed(c: &Case, key: &str, z: &DofSpec) -> Result<()> {
    if c.time.settle <= 0.0 {
        bail!(
            "key `{key}`: the mass is taken from settling, and `time.settle` is 0: set it (s; 1 to 2 s settles a tank a few metres long) or set `{key}` to false"
        );
    }
    if *z != DofSpec::Free {
        bail!(
            "key `{key}`: the mass from settling floats the body where it starts, which only matters when its z is free (here it is not); set `{key}` to false"
        );
    }
    Ok(())
}

/// Checks a `[boom]` section.
fn validate_boom(c: &Case, b: &crate::boom::Boom, one_of: &OneOf) -> Result<()> {
    one_of("boom.type", &b.kind, crate::boom::SKIRT_TYPES)?;
    within("boom.x", b.x, -1e6, 1e6, "m")?;
    if let Some(z) = b.waterline {
        within("boom.waterline", z, -1e6, 1e6, "m")?;
    }
    within(
        "boom.float_width",
        b.float_width,
        2.0 * c.dp,
        100.0,
        "m, at least 2 dp",
    )?;
    within(
        "boom.float_height",
        b.float_height,
        2.0 * c.dp,
        100.0,
        "m, at least 2 dp",
    )?;
    if let Some(d) = b.draft {
        within(
            "boom.draft",
            d,
            0.0,
            b.float_height,
            "m, between 0 and the float height",
        )?;
    }
    within("boom.skirt_height", b.skirt_height, 0.0, 100.0, "m")?;
    if let Some(h1) = b.h1 {
        within(
            "boom.h1",
            h1,
            0.0,
            b.skirt_height,
            "m, between 0 and skirt_height",
        )?;
    }
    within(
        "boom.angle",
        b.angle,
        1.0,
        89.0,
        "degrees from the vertical",
    )?;
    within("boom.skirt_thickness", b.skirt_thickness, 0.0, 10.0, "m")?;
    within(
        "boom.speed",
        b.speed,
        -20.0,
        20.0,
        "m/s toward the front (-x)",
    )?;
    within("boom.ramp", b.ramp, 0.0, 1e4, "s")?;
    within(
        "boom.ballast",
        b.ballast,
        0.0,
        1e9,
        "kg/m, at most the boom's mass",
    )?;
    one_of("boom.pitch", &b.pitch, &["locked", "free"])?;
    one_of("boom.tow_point", &b.tow_point, &["mass", "float", "foot"])?;
    one_of("boom.heave", &b.heave, &["free", "locked"])?;
    if b.settled_mass {
        let z = if b.heave == "free" {
            DofSpec::Free
        } else {
            DofSpec::Locked
        };
        settled_mass_allowed(c, "boom.settled_mass", &z)?;
    }
    if b.kind == "custom" {
        if b.skirt.is_empty() {
            bail!("key `boom.skirt`: a custom boom needs skirt segments, e.g. [{{ kind = \"line\", length = 0.5, angle = 0 }}, {{ kind = \"arc\", radius = 0.3, angle = 45 }}]");
        }
        for (i, s) in b.skirt.iter().enumerate() {
            let key = format!("boom.skirt[{i}]");
            let (name, size, angle) = match s {
                crate::boom::Segment::Line { length, angle } => ("length", length, angle),
                crate::boom::Segment::Arc { radius, angle } => ("radius", radius, angle),
            };
            within(&format!("{key}.{name}"), *size, 1e-6, 100.0, "m")?;
            within(
                &format!("{key}.angle"),
                *angle,
                -90.0,
                90.0,
                "degrees from the vertical, + toward the front",
            )?;
        }
    } else if !b.skirt.is_empty() {
        bail!(
            "key `boom.skirt`: skirt segments are for type = \"custom\"; type {} has its own",
            b.kind
        );
    }
    crate::boom::waterline(c, b)?;
    Ok(())
}

/// The case as TOML, every default filled in.
pub fn to_toml(c: &Case) -> String {
    toml::to_string(c).expect("a validated case always serialises")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A missing key is named with its full path, a top-level one too (not as "key `.`").
    #[test]
    fn missing_keys_are_named_in_full() {
        let err = |text: &str| {
            let src = Source {
                label: "my.toml".into(),
                text: text.into(),
            };
            load(&src, &[]).unwrap_err().to_string()
        };
        let e = err("dp = 0.01\n[time]\nend = 1.0\noutput = 0.1\n");
        assert_eq!(e, "my.toml: key `name` is missing (it has no default)");
        let e = err("name = \"x\"\ndp = 0.01\n[time]\noutput = 0.1\n");
        assert_eq!(e, "my.toml: key `time.end` is missing (it has no default)");
        assert_eq!(key_error("dp", "invalid type"), "key `dp`: invalid type");
        assert_eq!(key_error(".", "something else"), "something else");
        assert_eq!(
            key_error(
                "geometry.wall[0]",
                "invalid type: integer `3`, expected internally tagged enum WallShape"
            ),
            "key `geometry.wall[0]`: invalid type: integer `3`, expected a table with a `shape` key"
        );
    }

    /// `boomsph cases` lists each built-in case's own description (one source, so the list
    /// cannot drift from the files, as it had for five of them), and every one has one.
    #[test]
    fn every_builtin_case_describes_itself() {
        for (name, text) in BUILTIN {
            let d = builtin_description(text);
            assert!(!d.is_empty(), "{name}");
            assert_eq!(load(&source(name).unwrap(), &[]).unwrap().description, d);
        }
    }

    /// `--set` overrides are appended to the description, survive the run folder's
    /// `case.toml` unchanged, and do not make two cases of one run differ.
    #[test]
    fn sets_are_noted_in_the_description() {
        let src = source("still-water").unwrap();
        let plain = load(&src, &[]).unwrap();
        let sets = ["dp=0.04".to_string(), "time.end = 2".to_string()];
        let c = load(&src, &sets).unwrap();
        assert_eq!(
            c.description,
            format!(
                "{}; run with dp=0.04, time.end=2",
                plain.description.trim_end()
            )
        );
        let again = load(
            &Source {
                label: "case.toml".into(),
                text: to_toml(&c),
            },
            &[],
        )
        .unwrap();
        assert_eq!(again.description, c.description);
        assert!(same_run(&again, &c, false));
        let longer = load(&src, &["dp=0.04".to_string(), "time.end=3".to_string()]).unwrap();
        assert!(same_run(&longer, &c, true) && !same_run(&longer, &c, false));
        assert!(!same_run(&plain, &c, true), "dp differs");
        let own = load(&src, &["description=\"mine\"".to_string()]).unwrap();
        assert_eq!(own.description, "mine");
    }

    /// `--set` replaces a list element, appends one at index len, and names the list's length
    /// for anything further out (or a key below an element that does not exist yet).
    #[test]
    fn set_replaces_and_appends_list_elements() {
        let mut t: toml::Table = "[[g]]\nx = 1.0\n".parse().unwrap();
        apply_set(&mut t, "g.0.x=2.0").unwrap();
        apply_set(&mut t, "g.1={ x = 3.0 }").unwrap();
        let g = t["g"].as_array().unwrap();
        assert_eq!(g.len(), 2);
        assert_eq!(g[0]["x"].as_float(), Some(2.0));
        assert_eq!(g[1]["x"].as_float(), Some(3.0));
        let e = apply_set(&mut t, "g.3={ x = 4.0 }")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("has 2 elements") && e.contains("index 2 appends"),
            "{e}"
        );
        let e = apply_set(&mut t, "g.2.x=4.0").unwrap_err().to_string();
        assert!(e.contains("index 2 is out of range"), "{e}");
        assert_eq!(t["g"].as_array().unwrap().len(), 2);
        // A list the table does not have yet starts at index 0 (a case without gauges).
        apply_set(&mut t, "h.0={ x = 5.0 }").unwrap();
        assert_eq!(t["h"].as_array().unwrap()[0]["x"].as_float(), Some(5.0));
        let e = apply_set(&mut t, "k.1={ x = 5.0 }")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("has 0 elements") && e.contains("index 0 appends"),
            "{e}"
        );
    }
}
