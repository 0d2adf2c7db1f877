//! Validation against references no one here wrote: the dam-break surge front against
//! Martin & Moyce (1952) and Koshizuka & Oka (1996), and still water against hydrostatics.
//! Each check reads a finished run folder, writes a CSV and a PNG figure into it, and returns the
//! measured errors; the tests and `boomsph validate` decide pass or fail.

use crate::case::{Case, FluidShape, Gauge};
use crate::plot::{line_plot, Series};
use anyhow::{anyhow, bail, Context, Result};
use sph::math::Vector;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A CSV time series: header names and rows.
pub struct Table {
    /// Column names.
    pub header: Vec<String>,
    /// Rows of numbers (NaN where empty or "nan").
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Reads a CSV file; lines starting with `#` are comments.
    pub fn read(path: &Path) -> Result<Table> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let mut lines = text
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
        let header: Vec<String> = lines
            .next()
            .ok_or_else(|| anyhow!("{} is empty", path.display()))?
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let rows = lines
            .map(|l| {
                l.split(',')
                    .map(|x| x.trim().parse::<f64>().unwrap_or(f64::NAN))
                    .collect()
            })
            .collect();
        Ok(Table { header, rows })
    }
    /// The column called `name`.
    pub fn column(&self, name: &str) -> Result<Vec<f64>> {
        let i = self
            .header
            .iter()
            .position(|h| h == name)
            .ok_or_else(|| anyhow!("no column `{name}` (have {:?})", self.header))?;
        Ok(self
            .rows
            .iter()
            .map(|r| r.get(i).copied().unwrap_or(f64::NAN))
            .collect())
    }
}

/// Linear interpolation of (x, y) samples (x increasing) at `x`; None outside.
pub fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> Option<f64> {
    for i in 1..xs.len() {
        if xs[i - 1] <= x && x <= xs[i] {
            let t = if xs[i] > xs[i - 1] {
                (x - xs[i - 1]) / (xs[i] - xs[i - 1])
            } else {
                0.0
            };
            return Some(ys[i - 1] + t * (ys[i] - ys[i - 1]));
        }
    }
    None
}

/// Finds the shared reference data folder (`shared/data` beside the repository or above the
/// current directory), unless given.
pub fn data_dir(given: Option<&Path>) -> Result<PathBuf> {
    if let Some(d) = given {
        return Ok(d.to_path_buf());
    }
    let mut tries = vec![PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../../shared/data")];
    if let Ok(cwd) = std::env::current_dir() {
        for a in cwd.ancestors() {
            tries.push(a.join("shared/data"));
            tries.push(a.join("../shared/data"));
        }
    }
    for t in &tries {
        if t.join("dam_break_martin_moyce_1952.csv").exists() {
            return Ok(t.clone());
        }
    }
    bail!("cannot find the reference data folder shared/data; pass --data DIR")
}

/// One reference point compared with the simulation.
#[derive(Clone, Debug)]
pub struct FrontPoint {
    /// Reference name.
    pub source: &'static str,
    /// Dimensionless time T = t sqrt(2 g / a).
    pub t: f64,
    /// Reference front z/a.
    pub reference: f64,
    /// Simulated front z/a at the same T.
    pub simulated: f64,
}

impl FrontPoint {
    /// Relative error (sim - ref)/ref.
    pub fn rel_error(&self) -> f64 {
        (self.simulated - self.reference) / self.reference
    }
}

/// The column width a (m) and the left wall x of a dam-break case: its first fluid box.
pub fn dam_break_column(case: &Case) -> Result<(f64, f64)> {
    match case.geometry.fluid.first() {
        Some(FluidShape::Box { min, max, .. }) => Ok((max[0] - min[0], min[0])),
        _ => bail!("the dam-break comparison needs the column as the first [[geometry.fluid]] box"),
    }
}

/// A dam-break case's column width a (m), left wall x (m) and the time scale sqrt(2 g / a)
/// (1/s) that makes T.
fn dam_break_scales(case: &Case) -> Result<(f64, f64, f64)> {
    let (a, x_wall) = dam_break_column(case)?;
    let g = (case.physics.gravity[0].powi(2) + case.physics.gravity[1].powi(2)).sqrt();
    Ok((a, x_wall, (2.0 * g / a).sqrt()))
}

/// A dam-break run's surge front in the references' units: the column width a (m), T = t
/// sqrt(2 g / a) at each gauge output and the front's distance from the left wall over a.
fn front_series(run: &Path) -> Result<(Case, f64, Vec<f64>, Vec<f64>)> {
    let case = crate::case::load_run_case(run)?;
    let (a, x_wall, scale) = dam_break_scales(&case)?;
    let front_name = case
        .gauges
        .iter()
        .find_map(|g| match g {
            Gauge::Front { name, .. } => Some(name.clone()),
            _ => None,
        })
        .ok_or_else(|| anyhow!("the case has no front gauge"))?;
    let tab = Table::read(&run.join("gauges.csv"))?;
    let t = tab.column("time_s")?;
    let z = tab.column(&format!("{front_name}.front_m"))?;
    let tt: Vec<f64> = t.iter().map(|t| t * scale).collect();
    let zz: Vec<f64> = z.iter().map(|z| (z - x_wall) / a).collect();
    Ok((case, a, tt, zz))
}

/// A reference file's (T, z/a) rows.
fn reference_rows(path: &Path) -> Result<Vec<(f64, f64)>> {
    Ok(Table::read(path)?
        .rows
        .iter()
        .map(|r| (r[0], r[1]))
        .collect())
}

/// Compares a dam-break run's surge front with both experiments for T in [t_lo, t_hi]; writes
/// `dam_break_front.csv` and `dam_break_front.png` into the run folder.
pub fn dam_break(run: &Path, data: &Path, t_lo: f64, t_hi: f64) -> Result<Vec<FrontPoint>> {
    let (case, a, tt, zz) = front_series(run)?;
    let mut pts = Vec::new();
    let mut series = vec![Series {
        label: format!("boomsph, dp = a/{:.0}", a / case.dp),
        points: tt.iter().copied().zip(zz.iter().copied()).collect(),
        line: true,
        colour: 0,
    }];
    for (file, source, colour) in [
        ("dam_break_martin_moyce_1952.csv", "Martin & Moyce 1952", 1),
        (
            "dam_break_koshizuka_oka_1996.csv",
            "Koshizuka & Oka 1996",
            2,
        ),
    ] {
        let r = reference_rows(&data.join(file))?;
        let (rt, rz): (Vec<f64>, Vec<f64>) = r.into_iter().unzip();
        // Plot the experiments over the simulated span only (the tank ends at z/a = 4).
        let t_end = tt.last().copied().unwrap_or(0.0) + 0.5;
        series.push(Series {
            label: source.to_string(),
            points: rt
                .iter()
                .copied()
                .zip(rz.iter().copied())
                .filter(|p| p.0 <= t_end)
                .collect(),
            line: false,
            colour,
        });
        for (&t, &zr) in rt.iter().zip(rz.iter()) {
            if t < t_lo || t > t_hi {
                continue;
            }
            if let Some(s) = interpolate(&tt, &zz, t) {
                pts.push(FrontPoint {
                    source,
                    t,
                    reference: zr,
                    simulated: s,
                });
            }
        }
    }
    let mut csv = String::from("source,T,reference_z_over_a,simulated_z_over_a,relative_error\n");
    for p in &pts {
        let _ = writeln!(
            csv,
            "{},{:.4},{:.4},{:.4},{:.4}",
            p.source,
            p.t,
            p.reference,
            p.simulated,
            p.rel_error()
        );
    }
    std::fs::write(run.join("dam_break_front.csv"), csv)?;
    line_plot(
        &run.join("dam_break_front.png"),
        "Dam break: surge front",
        "T = t sqrt(2g/a)",
        "z/a",
        &series,
        false,
    )?;
    Ok(pts)
}

/// The front of the water body, frame by frame: (T = t sqrt(2 g / a), z/a) from the run's
/// particle files, z the largest x + dp/2 over the largest connected group of fluid particles
/// (particles closer than 2 dp joined, as the oil's bodies are), less the left wall's x. Unlike
/// the front gauge (every fluid particle counts) it leaves out single particles and drops thrown
/// or skidding ahead of the tip, which a free-slip floor lets run on.
pub fn dam_break_body_front(run: &Path) -> Result<(Vec<f64>, Vec<f64>)> {
    let case = crate::case::load_run_case(run)?;
    let (a, x_wall, scale) = dam_break_scales(&case)?;
    let mut out = Vec::new();
    for (t, path) in crate::output::run_frames(run)? {
        let f = crate::output::read_vtp(&path)?;
        let pos: Vec<Vector> = f
            .pos
            .iter()
            .zip(&f.kind)
            .filter(|(_, &k)| k == 0)
            .map(|(p, _)| Vector::new(p[0] as f64, p[1] as f64))
            .collect();
        if pos.is_empty() {
            continue;
        }
        let labels = crate::boom::metrics::clusters(&pos, 2.0 * case.dp);
        let groups = labels.iter().map(|&l| l as usize + 1).max().unwrap_or(0);
        let mut count = vec![0usize; groups];
        for &l in &labels {
            count[l as usize] += 1;
        }
        let main = (0..groups).max_by_key(|&k| count[k]).unwrap_or(0) as u32;
        let x = pos
            .iter()
            .zip(&labels)
            .filter(|(_, &l)| l == main)
            .map(|(p, _)| p.x)
            .fold(f64::NEG_INFINITY, f64::max);
        out.push((t * scale, (x + 0.5 * case.dp - x_wall) / a));
    }
    Ok(out.into_iter().unzip())
}

/// The front gauge of a dam-break run as (T = t sqrt(2 g / a), z/a): the largest x + dp/2 of
/// any fluid particle, less the left wall's x, over a.
pub fn dam_break_gauge_front(run: &Path) -> Result<(Vec<f64>, Vec<f64>)> {
    let (_, _, tt, zz) = front_series(run)?;
    Ok((tt, zz))
}

/// The `--set` overrides of `validate dam-break --long-tank`: the `dam-break` case's tank made 16a
/// (4 m) long, run for 1.1 s (T = 9.7, past Martin & Moyce's last point at 9.2), gauges every
/// 5 ms (the wall-pressure probe on the 4a tank's far wall then stands in open water, and its
/// impact check is left out).
pub const DAM_BREAK_LONG_TANK: &[&str] = &[
    "geometry.wall.0.max=[4.0, 0.75]",
    "time.end=1.1",
    "time.gauges=0.005",
];

/// Ritter's (1892) frictionless shallow-water front speed 2 sqrt(g h0) for a column h0 = 2a
/// high, in the references' units (z/a per unit T = t sqrt(2 g / a)): exactly 2.
pub const RITTER_FRONT_SPEED: f64 = 2.0;

/// The T from which the late front speed is fitted: past the 4a tank of the issue's comparison,
/// whose far wall the front reaches near T = 3.
pub const LATE_FRONT_FROM: f64 = 4.0;

/// The surge front's speed late in a long tank, against Martin & Moyce's, in z/a per unit T.
#[derive(Clone, Debug)]
pub struct FrontSpeed {
    /// First T of the Martin & Moyce points fitted.
    pub t_from: f64,
    /// Last T of the points fitted.
    pub t_to: f64,
    /// How many points.
    pub points: usize,
    /// Least-squares slope of Martin & Moyce's z/a against T over those points.
    pub reference: f64,
    /// The same fit of the run's front at the same T.
    pub simulated: f64,
}

/// Least-squares slope of y against x (at least two distinct x).
pub fn least_squares_slope(x: &[f64], y: &[f64]) -> f64 {
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx) * (a - mx)).sum();
    sxy / sxx
}

/// The late front speed of a dam-break front (T, z/a) in a tank longer than 4a: ours and
/// Martin & Moyce's, fitted over their points from T = `LATE_FRONT_FROM` to the end of the run.
/// A time shift of either record (a release that is not instantaneous) leaves these slopes as
/// they are. None when the run reaches fewer than five such points (T = 6.3; the issue's 4a tank
/// reaches none): fewer give a slope that one point's scatter moves by 10%.
pub fn late_front_speed(tt: &[f64], zz: &[f64], data: &Path) -> Result<Option<FrontSpeed>> {
    let pts: Vec<(f64, f64, f64)> = reference_rows(&data.join("dam_break_martin_moyce_1952.csv"))?
        .into_iter()
        .filter(|p| p.0 >= LATE_FRONT_FROM)
        .filter_map(|(t, z)| interpolate(tt, zz, t).map(|s| (t, z, s)))
        .collect();
    if pts.len() < 5 {
        return Ok(None);
    }
    let t: Vec<f64> = pts.iter().map(|p| p.0).collect();
    let r: Vec<f64> = pts.iter().map(|p| p.1).collect();
    let m: Vec<f64> = pts.iter().map(|p| p.2).collect();
    Ok(Some(FrontSpeed {
        t_from: t[0],
        t_to: t[t.len() - 1],
        points: t.len(),
        reference: least_squares_slope(&t, &r),
        simulated: least_squares_slope(&t, &m),
    }))
}

/// The release delay that fits Martin & Moyce best, as a diagnosis: the Delta T (0 to 1, in
/// steps of 0.005) by which delaying a front's (T, z/a) clock, z(T - Delta T) against their z(T), gives
/// the smallest largest relative difference over their points from T = 0.8 within the run's span;
/// returns (Delta T, that difference). A fitted number, not a measured one: the experiments do
/// not record their release. None when fewer than three points are in the span.
pub fn best_release_shift(tt: &[f64], zz: &[f64], data: &Path) -> Result<Option<(f64, f64)>> {
    let refs: Vec<(f64, f64)> = reference_rows(&data.join("dam_break_martin_moyce_1952.csv"))?
        .into_iter()
        .filter(|p| p.0 >= 0.8 && interpolate(tt, zz, p.0).is_some())
        .collect();
    if refs.len() < 3 {
        return Ok(None);
    }
    let worst = |dt: f64| {
        refs.iter()
            .map(|&(t, z)| {
                interpolate(tt, zz, t - dt).map_or(f64::INFINITY, |s| (s / z - 1.0).abs())
            })
            .fold(0.0, f64::max)
    };
    Ok((0..=200)
        .map(|k| 0.005 * k as f64)
        .map(|dt| (dt, worst(dt)))
        .min_by(|a, b| a.1.total_cmp(&b.1)))
}

/// The eigenvalues lambda_n = (2n + 1) pi / (2 H) (1/m) of the released column's series, with
/// the weight 2 / (H lambda_n^2) of each, for as many terms as matter at a distance d =
/// `dist_from_face` (m) from the face, where a term has fallen by exp(-lambda_n d): while that
/// factor is above 1e-16, and at most 20,000 terms (on the face itself the terms fall only as
/// 1/n^2).
fn release_terms(height: f64, dist_from_face: f64) -> impl Iterator<Item = (f64, f64)> {
    (0..20_000usize)
        .map(move |n| (2 * n + 1) as f64 * std::f64::consts::PI / (2.0 * height))
        .take_while(move |lam| lam * dist_from_face < 37.0)
        .map(move |lam| (lam, 2.0 / (height * lam * lam)))
}

/// cosh(l x) / cosh(l a) and sinh(l x) / cosh(l a) for 0 <= x <= a, without overflow.
fn cosh_sinh_ratio(l: f64, x: f64, a: f64) -> (f64, f64) {
    let (e, d) = ((l * (x - a)).exp(), (1.0 + (-2.0 * l * a).exp()));
    let f = (-2.0 * l * x).exp();
    (e * (1.0 + f) / d, e * (1.0 - f) / d)
}

/// The pressure (Pa) at (x, z) in a rectangular column of liquid (density `rho` kg/m3, width a =
/// `width` m, height H = `height` m, gravity `g` m/s2) the instant after its face x = a is
/// released from rest: incompressible, inviscid flow; a rigid wall at x = 0 and floor at z = 0;
/// zero pressure on the released face and the top z = H. At that instant the velocity is still
/// zero, so p is harmonic with dp/dx = 0 on the wall and dp/dz = -rho g on the floor; writing
/// p = rho g (H - z) + q gives, by separation of variables,
/// q = -rho g sum_n (2 / (H lambda_n^2)) cos(lambda_n z) cosh(lambda_n x) / cosh(lambda_n a),
/// lambda_n = (2n + 1) pi / (2 H) (the Fourier series of -rho g (H - z) on the face). The classical
/// first instant of a dam break (the initial-value problem of potential flow); derived in
/// docs/validation.md, and checked against its equations by finite differences in the tests.
/// Zero outside the column.
pub fn dam_break_release_pressure(
    x: f64,
    z: f64,
    width: f64,
    height: f64,
    rho: f64,
    g: f64,
) -> f64 {
    if !(0.0..=width).contains(&x) || !(0.0..=height).contains(&z) {
        return 0.0;
    }
    let q: f64 = release_terms(height, width - x)
        .map(|(lam, w)| w * (lam * z).cos() * cosh_sinh_ratio(lam, x, width).0)
        .sum();
    rho * g * (height - z - q)
}

/// The acceleration (m/s2, [x, z]) of the liquid at (x, z) in the released column of
/// `dam_break_release_pressure`, the same instant: -grad p / rho + g, from the same series
/// differentiated term by term. On the face x = a, z -> 0 the horizontal part grows as
/// (2 g / pi) ln cot(pi z / (4 H)): the toe's acceleration has no bound.
pub fn dam_break_release_acceleration(x: f64, z: f64, width: f64, height: f64, g: f64) -> [f64; 2] {
    let (mut ax, mut az) = (0.0, 0.0);
    for (lam, w) in release_terms(height, width - x) {
        let (ch, sh) = cosh_sinh_ratio(lam, x, width);
        ax += g * w * lam * (lam * z).cos() * sh;
        az -= g * w * lam * (lam * z).sin() * ch;
    }
    [ax, az]
}

/// `validate dam-break --release`'s settings: mDBC walls; c0 raised to 60 sqrt(g H), near the
/// incompressible limit the analytic solution assumes, with the column's acoustic period 4 H / c0
/// (15 ms) short enough that two of them pass before the column has moved by more than a few
/// spacings; 40 ms run; gauges every 0.5 ms at a grid of 25 points in the built-in case's column
/// (x = 0.0125 to 0.2 m, z = 0.025 to 0.4 m: a/20 to 4a/5, H/20 to 4H/5), which replace its
/// gauges (with the front kept).
pub fn dam_break_release_sets() -> Vec<String> {
    let mut gauges = vec![r#"{ kind = "front", name = "front" }"#.to_string()];
    for (i, x) in [0.0125, 0.05, 0.1, 0.15, 0.2].iter().enumerate() {
        for (j, z) in [0.025, 0.1, 0.2, 0.3, 0.4].iter().enumerate() {
            gauges.push(format!(
                r#"{{ kind = "point", name = "release_{i}{j}", at = [{x}, {z}] }}"#
            ));
        }
    }
    vec![
        "physics.walls=mdbc".to_string(),
        "physics.coefsound=60".to_string(),
        "time.end=0.04".to_string(),
        "time.output=0.005".to_string(),
        "time.gauges=0.0005".to_string(),
        format!("gauges=[{}]", gauges.join(", ")),
    ]
}

/// One point of the released column: the run's pressure, averaged over the window, against the
/// analytic first instant.
#[derive(Clone, Debug)]
pub struct ReleasePoint {
    /// Gauge name.
    pub name: String,
    /// Position from the column's foot at the wall (m).
    pub at: [f64; 2],
    /// rho g (H - z) (Pa): the pressure before the release.
    pub hydrostatic: f64,
    /// `dam_break_release_pressure` (Pa).
    pub exact: f64,
    /// The run's mean over the window (Pa).
    pub mean: f64,
    /// Its means over the window's first and second halves (Pa): how much the field moves.
    pub halves: [f64; 2],
    /// (mean - exact) / (rho g H): the difference the check judges.
    pub error: f64,
}

/// A released-column run's geometry and scales: its case, the column's foot (x0, z0 m), width a
/// and height H (m), the column liquid's rho0 (kg/m3), g (m/s2) and the run's c0 (m/s, from
/// summary.json).
struct ReleaseRun {
    case: Case,
    foot: [f64; 2],
    width: f64,
    height: f64,
    rho: f64,
    g: f64,
    c0: f64,
}

impl ReleaseRun {
    fn read(run: &Path) -> Result<ReleaseRun> {
        let case = crate::case::load_run_case(run)?;
        let (foot, width, height, fluid) = match case.geometry.fluid.first() {
            Some(FluidShape::Box {
                min, max, fluid, ..
            }) => (*min, max[0] - min[0], max[1] - min[1], fluid.clone()),
            _ => {
                bail!("the release comparison needs the column as the first [[geometry.fluid]] box")
            }
        };
        let g = case.physics.gravity[0].hypot(case.physics.gravity[1]);
        let rho = case.fluids[&fluid].rho0;
        let summary: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(run.join("summary.json")).context("summary.json")?,
        )?;
        let c0 = summary["c0_m_s"]
            .as_f64()
            .ok_or_else(|| anyhow!("{}: no c0_m_s in summary.json", run.display()))?;
        Ok(ReleaseRun {
            case,
            foot,
            width,
            height,
            rho,
            g,
            c0,
        })
    }
    /// The comparison window (s): from H / c0 to 9 H / c0.
    fn window(&self) -> [f64; 2] {
        [self.height / self.c0, 9.0 * self.height / self.c0]
    }
}

/// The released column's pressure field, from a run made with `dam_break_release_sets`: at each
/// point gauge inside the column, the mean over the window from H / c0 (the release has crossed
/// the column once) to 9 H / c0 (two acoustic periods 4 H / c0 later, so that the acoustic
/// ringing of weak compressibility averages out), against `dam_break_release_pressure`; returns
/// the points, rho g H (Pa) and the window (s). Writes `dam_break_release.csv` and
/// `dam_break_release.png` (p / rho g H against z / H at each x, the run's means as markers, the
/// analytic field as lines) into the run folder.
pub fn dam_break_release(run: &Path) -> Result<(Vec<ReleasePoint>, f64, [f64; 2])> {
    let r = ReleaseRun::read(run)?;
    let (case, [x0, z0], a, h, rho, g) = (&r.case, r.foot, r.width, r.height, r.rho, r.g);
    let window = r.window();
    let tab = Table::read(&run.join("gauges.csv"))?;
    let t = tab.column("time_s")?;
    let t_end = t.iter().copied().fold(0.0, f64::max);
    if t_end < window[1] - 1e-9 {
        bail!(
            "{}: the run ends at t = {t_end:.4} s, before the window's end 9 H / c0 = {:.4} s: run it longer (--set time.end=...)",
            run.display(),
            window[1]
        );
    }
    let rows: Vec<usize> = (0..t.len())
        .filter(|&i| t[i] >= window[0] && t[i] <= window[1])
        .collect();
    let mean =
        |ys: &[f64], idx: &[usize]| idx.iter().map(|&i| ys[i]).sum::<f64>() / idx.len() as f64;
    let (first, second) = rows.split_at(rows.len() / 2);
    let mut out = Vec::new();
    for gauge in &case.gauges {
        let Gauge::Point { name, at } = gauge else {
            continue;
        };
        let (x, z) = (at[0] - x0, at[1] - z0);
        if !(x > 0.0 && x < a && z > 0.0 && z < h) {
            continue;
        }
        let p = tab.column(&format!("{name}.pressure_Pa"))?;
        let (exact, measured) = (
            dam_break_release_pressure(x, z, a, h, rho, g),
            mean(&p, &rows),
        );
        out.push(ReleasePoint {
            name: name.clone(),
            at: [x, z],
            hydrostatic: rho * g * (h - z),
            exact,
            mean: measured,
            halves: [mean(&p, first), mean(&p, second)],
            error: (measured - exact) / (rho * g * h),
        });
    }
    if out.is_empty() || rows.len() < 4 {
        bail!(
            "{}: no point gauges inside the column, or fewer than 4 gauge rows in the window (run with `validate dam-break --release`)",
            run.display()
        );
    }
    let rgh = rho * g * h;
    let mut csv = String::from(
        "name,x_m,z_m,hydrostatic_Pa,exact_Pa,mean_Pa,first_half_Pa,second_half_Pa,error_over_rho_g_H\n",
    );
    for p in &out {
        writeln!(
            csv,
            "{},{},{},{:.3},{:.3},{:.3},{:.3},{:.3},{:.5}",
            p.name,
            p.at[0],
            p.at[1],
            p.hydrostatic,
            p.exact,
            p.mean,
            p.halves[0],
            p.halves[1],
            p.error
        )?;
    }
    std::fs::write(run.join("dam_break_release.csv"), csv)?;
    let mut xs: Vec<f64> = out.iter().map(|p| p.at[0]).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    let mut series = Vec::new();
    for (k, &x) in xs.iter().enumerate() {
        series.push(Series {
            label: format!("x = {:.2} a", x / a),
            points: (0..=100)
                .map(|i| {
                    let z = h * i as f64 / 100.0;
                    (z / h, dam_break_release_pressure(x, z, a, h, rho, g) / rgh)
                })
                .collect(),
            line: true,
            colour: k % 6,
        });
        series.push(Series {
            label: String::new(),
            points: out
                .iter()
                .filter(|p| p.at[0] == x)
                .map(|p| (p.at[1] / h, p.mean / rgh))
                .collect(),
            line: false,
            colour: k % 6,
        });
    }
    series.push(Series {
        label: "before the release".into(),
        points: vec![(0.0, 1.0), (1.0, 0.0)],
        line: true,
        colour: 5,
    });
    line_plot(
        &run.join("dam_break_release.png"),
        &format!(
            "Released column: analytic (lines), boomsph (dots, t = {:.1}-{:.1} ms, dp = a/{:.0})",
            1e3 * window[0],
            1e3 * window[1],
            a / case.dp
        ),
        "z / H",
        "p / (rho g H)",
        &series,
        true,
    )?;
    Ok((out, rgh, window))
}

/// The released column's front from the run's `front` gauge at the end of the release window
/// (`dam_break_release`'s 9 H / c0): (t s, the mean acceleration 2 (x_f - x_face) / t^2 m/s2 of
/// the front since the release, the analytic face acceleration `dam_break_release_acceleration`
/// at z = dp / 2 and at z = dp m/s2). None without a `front` gauge.
pub fn dam_break_release_front(run: &Path) -> Result<Option<(f64, f64, f64, f64)>> {
    let r = ReleaseRun::read(run)?;
    let (x0, a, h, g) = (r.foot[0], r.width, r.height, r.g);
    let tab = Table::read(&run.join("gauges.csv"))?;
    let Ok(front) = tab.column("front.front_m") else {
        return Ok(None);
    };
    let t = tab.column("time_s")?;
    let t_end = r.window()[1];
    let Some(i) =
        (0..t.len()).min_by(|&i, &j| (t[i] - t_end).abs().total_cmp(&(t[j] - t_end).abs()))
    else {
        return Ok(None);
    };
    if t[i] <= 0.0 {
        return Ok(None);
    }
    let accel = 2.0 * (front[i] - (x0 + a)) / (t[i] * t[i]);
    let face = |z: f64| dam_break_release_acceleration(a, z, a, h, g)[0];
    Ok(Some((t[i], accel, face(0.5 * r.case.dp), face(r.case.dp))))
}

/// One still-water pressure probe against hydrostatics.
#[derive(Clone, Debug)]
pub struct PressurePoint {
    /// Probe height (m).
    pub z: f64,
    /// Measured pressure at the last output (Pa).
    pub measured: f64,
    /// Mean of the measured pressure over the outputs of the last 0.5 s (Pa).
    pub mean: f64,
    /// The hydrostatic pressure of the fluid layers above z (Pa): rho0 g (H - z) for one fluid.
    pub hydrostatic: f64,
}

/// The case's fluid boxes as (rho0 kg/m3, bottom m, top m), the top being the box's `surface`
/// when it is set.
fn fluid_boxes(case: &Case) -> Result<Vec<(f64, f64, f64)>> {
    let mut out = Vec::new();
    for f in &case.geometry.fluid {
        match f {
            FluidShape::Box {
                min,
                max,
                fluid,
                surface,
            } => out.push((case.fluids[fluid].rho0, min[1], surface.unwrap_or(max[1]))),
            _ => bail!("the hydrostatic comparison needs fluid boxes only"),
        }
    }
    if out.is_empty() {
        bail!("the hydrostatic comparison needs a [[geometry.fluid]] box");
    }
    Ok(out)
}

/// Hydrostatic pressure (Pa) at height `z` under horizontal layers `(rho0, bottom, top)`:
/// g times the integral of the density from z up, g sum rho0 (top - max(z, bottom))+.
fn layered_hydrostatic(layers: &[(f64, f64, f64)], z: f64, g: f64) -> f64 {
    layers
        .iter()
        .map(|(rho, lo, hi)| rho * g * (hi - z.max(*lo)).max(0.0))
        .sum()
}

/// Index of gauge `name`'s pressure column in gauges.csv.
fn pressure_column(tab: &Table, name: &str) -> Result<usize> {
    let col = format!("{name}.pressure_Pa");
    tab.header
        .iter()
        .position(|h| *h == col)
        .ok_or_else(|| anyhow!("gauges.csv has no column {col}"))
}

/// Mean of column `i` over `rows` (nan for no rows).
fn column_mean(rows: &[&Vec<f64>], i: usize) -> f64 {
    rows.iter().map(|r| r[i]).sum::<f64>() / rows.len() as f64
}

/// A still-water run (one fluid, or horizontal layers of several: oil over water) compared with
/// hydrostatics at its last output.
#[derive(Clone, Debug)]
pub struct StillWater {
    /// Point probes in the fluid, sorted by height.
    pub points: Vec<PressurePoint>,
    /// Wall-pressure probes, sorted by height (bottom probes first).
    pub wall_points: Vec<PressurePoint>,
    /// The hydrostatic pressure at the bottom, rho0 g H for one fluid (Pa).
    pub rho_g_h: f64,
    /// Still-water level H (m), the top of the highest fluid box.
    pub h_top: f64,
    /// Mean distance from the tank's wall faces to the nearest fluid particle, measured along
    /// the face normal, in units of dp: over face points at the initial lattice's columns (rows)
    /// along the floor and both side walls, at least 3 dp from a corner and below H - 3 dp. The
    /// initial lattice gives 0.5.
    pub gap_dp: f64,
}

/// Compares the point and wall-pressure gauges of a still-water run at its last output with
/// rho0 g (H - z), H the top of the first fluid box, and measures the wall gap in the final
/// checkpoint; writes `still_water_pressure.csv` and `.png`.
pub fn still_water(run: &Path) -> Result<StillWater> {
    let case = crate::case::load_run_case(run)?;
    let boxes = fluid_boxes(&case)?;
    let h_top = boxes.iter().map(|b| b.2).fold(f64::NEG_INFINITY, f64::max);
    let z_bottom = boxes.iter().map(|b| b.1).fold(f64::INFINITY, f64::min);
    let g = (case.physics.gravity[0].powi(2) + case.physics.gravity[1].powi(2)).sqrt();
    let hydrostatic = |z: f64| layered_hydrostatic(&boxes, z, g);
    let tab = Table::read(&run.join("gauges.csv"))?;
    let last = tab
        .rows
        .last()
        .ok_or_else(|| anyhow!("gauges.csv has no rows"))?;
    let t_last = last[0];
    let recent: Vec<&Vec<f64>> = tab
        .rows
        .iter()
        .filter(|r| r[0] >= t_last - 0.5 - 1e-9)
        .collect();
    let (mut pts, mut wall_pts) = (Vec::new(), Vec::new());
    for gauge in &case.gauges {
        let (name, at, list) = match gauge {
            Gauge::Point { name, at } => (name, at, &mut pts),
            Gauge::WallPressure { name, at } => (name, at, &mut wall_pts),
            _ => continue,
        };
        let i = pressure_column(&tab, name)?;
        list.push(PressurePoint {
            z: at[1],
            measured: last[i],
            mean: column_mean(&recent, i),
            hydrostatic: hydrostatic(at[1]),
        });
    }
    pts.sort_by(|a, b| a.z.total_cmp(&b.z));
    wall_pts.sort_by(|a, b| a.z.total_cmp(&b.z));
    let mut csv = String::from("kind,z_m,measured_Pa,mean_last_0.5s_Pa,hydrostatic_Pa\n");
    for (kind, list) in [("point", &pts), ("wall", &wall_pts)] {
        for p in list {
            let _ = writeln!(
                csv,
                "{kind},{:.5},{:.3},{:.3},{:.3}",
                p.z, p.measured, p.mean, p.hydrostatic
            );
        }
    }
    std::fs::write(run.join("still_water_pressure.csv"), csv)?;
    let mut series = vec![
        Series {
            label: "hydrostatic".into(),
            points: pts
                .iter()
                .chain(wall_pts.iter())
                .map(|p| (p.z, p.hydrostatic))
                .collect(),
            line: true,
            colour: 5,
        },
        Series {
            label: "probes in the fluid".into(),
            points: pts.iter().map(|p| (p.z, p.measured)).collect(),
            line: false,
            colour: 0,
        },
    ];
    series[0].points.sort_by(|a, b| a.0.total_cmp(&b.0));
    if !wall_pts.is_empty() {
        series.push(Series {
            label: "wall-pressure probes (mean of the last 0.5 s)".into(),
            points: wall_pts.iter().map(|p| (p.z, p.mean)).collect(),
            line: false,
            colour: 1,
        });
    }
    line_plot(
        &run.join("still_water_pressure.png"),
        &format!(
            "Still water ({}): pressure at the last output",
            case.physics.walls
        ),
        "z (m)",
        "p (Pa)",
        &series,
        true,
    )?;
    let gap_dp = tank_gap(run, &case, h_top)? / case.dp;
    Ok(StillWater {
        points: pts,
        wall_points: wall_pts,
        rho_g_h: hydrostatic(z_bottom),
        h_top,
        gap_dp,
    })
}

/// Mean distance (m) from the faces of the case's first tank to the nearest fluid particle in
/// the run's checkpoint (see [`StillWater::gap_dp`]).
fn tank_gap(run: &Path, case: &Case, h_top: f64) -> Result<f64> {
    let Some((min, max)) = case.geometry.wall.iter().find_map(|w| match w {
        crate::case::WallShape::Tank { min, max, .. } => Some((*min, *max)),
        _ => None,
    }) else {
        bail!("the wall-gap measure needs a tank wall");
    };
    let (state, _) = crate::checkpoint::load(&run.join("checkpoint"))?;
    let p = &state.particles;
    let fluid: Vec<Vector> = p.fluid_range().map(|i| p.pos[i]).collect();
    let dp = case.dp;
    // Face points at the initial lattice's columns and rows, with the face's unit normal.
    let mut face = Vec::new();
    let nx = ((max[0] - min[0] - 6.0 * dp) / dp).floor() as usize;
    for i in 0..nx {
        face.push((
            Vector::new(min[0] + (3.5 + i as f64) * dp, min[1]),
            Vector::Y,
        ));
    }
    let nz = ((h_top - min[1] - 6.0 * dp) / dp).floor() as usize;
    for j in 0..nz {
        let z = min[1] + (3.5 + j as f64) * dp;
        face.push((Vector::new(min[0], z), Vector::X));
        face.push((Vector::new(max[0], z), -Vector::X));
    }
    // The nearest fluid particle to each face point, and its distance along the face normal.
    let total: f64 = face
        .iter()
        .map(|(q, n)| {
            let f = fluid
                .iter()
                .min_by(|a, b| (**a - *q).length().total_cmp(&(**b - *q).length()))
                .expect("fluid particles");
            (*f - *q).dot(*n)
        })
        .sum();
    Ok(total / face.len() as f64)
}

/// A solver at t = 0 for `case`, without a run folder (for the comparisons that sample the
/// state at set times).
fn in_memory_solver(case: &Case) -> Result<sph::solver::Solver> {
    let setup = crate::setup::build(case)?;
    sph::solver::Solver::new(setup.config, setup.particles).map_err(|e| anyhow!("{e}"))
}

/// Steps `solver` until its time reaches `t` (s), the first step at or after it.
fn advance(solver: &mut sph::solver::Solver, t: f64) -> Result<()> {
    while solver.time() < t - 1e-12 {
        solver.step().map_err(|e| anyhow!("{e}"))?;
    }
    Ok(())
}

/// The analytic transient Poiseuille profile (m/s) between plates at z = 0 and z = `gap` (m),
/// started from rest by a body force `force` (m/s^2) in a fluid of kinematic viscosity `nu`
/// (m^2/s) (Morris, Fox and Zhu 1997, eq. 21): the steady parabola F z (L - z) / (2 nu) minus the
/// decaying odd sine modes, summed until they are under 1e-14 of the peak.
pub fn poiseuille_exact(z: f64, t: f64, gap: f64, force: f64, nu: f64) -> f64 {
    use std::f64::consts::PI;
    let l = gap;
    let mut u = force / (2.0 * nu) * z * (l - z);
    for n in 0..10_000 {
        let k = (2 * n + 1) as f64;
        let term = 4.0 * force * l * l / (nu * PI.powi(3) * k.powi(3))
            * (PI * z * k / l).sin()
            * (-k * k * PI * PI * nu * t / (l * l)).exp();
        u -= term;
        if term.abs() < 1e-14 * force * l * l / nu && n > 10 {
            break;
        }
    }
    u
}

/// One profile of the Poiseuille validation.
#[derive(Clone, Debug)]
pub struct ProfileCheck {
    /// The solver's time at the comparison (s), the first step at or after the target.
    pub time: f64,
    /// RMS over fluid particles of u_sph - u_exact (m/s).
    pub l2: f64,
    /// The analytic peak speed at that time (m/s).
    pub peak: f64,
    /// The steady peak F L^2 / (8 nu) (m/s).
    pub steady_peak: f64,
}

/// Runs the Poiseuille case in memory and compares the particles' x velocities with the analytic
/// series at each of `times` (s), writing `poiseuille.csv` and `poiseuille.png` into `out`. The
/// gap is the first fluid box's height, the force gravity's x component, nu the fluid's.
pub fn poiseuille(case: &Case, times: &[f64], out: &Path) -> Result<Vec<ProfileCheck>> {
    let (z0, gap, nu) = match case.geometry.fluid.first() {
        Some(FluidShape::Box {
            min, max, fluid, ..
        }) => (min[1], max[1] - min[1], case.fluids[fluid].nu),
        _ => bail!("the Poiseuille comparison needs a [[geometry.fluid]] box"),
    };
    let force = case.physics.gravity[0];
    let mut solver = in_memory_solver(case)?;
    std::fs::create_dir_all(out)?;
    let steady_peak = force * gap * gap / (8.0 * nu);
    let mut checks = Vec::new();
    let mut series = Vec::new();
    let mut csv = String::from("time_s,z_m,u_sph_m_s,u_exact_m_s\n");
    for (k, &t) in times.iter().enumerate() {
        advance(&mut solver, t)?;
        let time = solver.time();
        let p = solver.particles();
        let mut sum2 = 0.0;
        let mut pts = Vec::new();
        for i in p.fluid_range() {
            let z = p.pos[i].y - z0;
            let ue = poiseuille_exact(z, time, gap, force, nu);
            sum2 += (p.vel[i].x - ue).powi(2);
            pts.push((z, p.vel[i].x));
            let _ = writeln!(csv, "{time:.6},{z:.6e},{:.6e},{ue:.6e}", p.vel[i].x);
        }
        let n = p.n_fluid() as f64;
        let peak = poiseuille_exact(0.5 * gap, time, gap, force, nu);
        checks.push(ProfileCheck {
            time,
            l2: (sum2 / n).sqrt(),
            peak,
            steady_peak,
        });
        series.push(Series {
            label: format!("exact, t = {time:.4} s"),
            points: (0..=100)
                .map(|j| {
                    let z = gap * j as f64 / 100.0;
                    (z, poiseuille_exact(z, time, gap, force, nu))
                })
                .collect(),
            line: true,
            colour: k % 6,
        });
        series.push(Series {
            label: format!("boomsph, t = {time:.4} s"),
            points: pts,
            line: false,
            colour: k % 6,
        });
    }
    std::fs::write(out.join("poiseuille.csv"), csv)?;
    line_plot(
        &out.join("poiseuille.png"),
        "Transient Poiseuille flow (Morris et al. 1997)",
        "z (m)",
        "u (m/s)",
        &series,
        true,
    )?;
    Ok(checks)
}

/// The steady Herschel-Bulkley channel profile u(z) (m/s) between no-slip plates at z = 0 and
/// z = `gap` (m), driven by a body force `force` (m/s^2), for a fluid of density `rho` (kg/m^3),
/// consistency `k` (Pa s^n), index `n` and yield stress `tau_y` (Pa): with y = |z - gap/2| and
/// a = gap/2, the shear stress is rho F y, so the fluid is a rigid plug for y < y0 = tau_y/(rho F)
/// and, outside it, u = n/(n+1) (rho F)^-1 k^(-1/n) [(rho F a - tau_y)^(1+1/n) - (rho F y - tau_y)^(1+1/n)]
/// (Bird, Stewart and Lightfoot 2002, problem 8B; Newtonian for n = 1, tau_y = 0). Zero beyond
/// the plates.
pub fn hb_channel_exact(z: f64, gap: f64, force: f64, rho: f64, k: f64, n: f64, tau_y: f64) -> f64 {
    let a = 0.5 * gap;
    let y = (z - a).abs();
    if y >= a {
        return 0.0;
    }
    let s = rho * force;
    let e = 1.0 + 1.0 / n;
    let stress_excess = |y: f64| (s * y - tau_y).max(0.0);
    n / (n + 1.0) / (s * k.powf(1.0 / n)) * (stress_excess(a).powf(e) - stress_excess(y).powf(e))
}

/// The three non-Newtonian channel flows of `boomsph validate channel`: (name, `--set` overrides
/// of the built-in `channel` case). Each has a wall viscosity of about 1e-6 m2/s and a peak
/// speed near 1e-5 m/s; the power-law parameters follow from those (docs/validation.md).
pub const CHANNEL_VARIANTS: &[(&str, &[&str])] = &[
    ("bingham", &[]),
    (
        "shear-thinning",
        &[
            "fluids.sample.tau_y=0",
            "fluids.sample.n=0.5",
            "fluids.sample.nu=2.449e-7",
            "fluids.sample.nu_max=1.0e-5",
            "physics.gravity=[1.2e-4, 0.0]",
            "time.end=1.0",
        ],
    ),
    (
        "shear-thickening",
        &[
            "fluids.sample.tau_y=0",
            "fluids.sample.n=1.5",
            "fluids.sample.nu=5.477e-6",
            "fluids.sample.nu_max=0",
            "physics.gravity=[6.667e-5, 0.0]",
            "time.end=1.0",
        ],
    ),
];

/// The outcome of one channel flow.
#[derive(Clone, Debug)]
pub struct ChannelCheck {
    /// The solver's time at the end (s).
    pub time: f64,
    /// RMS over fluid particles of u_sph - u_exact (m/s).
    pub l2: f64,
    /// The analytic peak (plug or centre-line) speed (m/s).
    pub peak: f64,
    /// Largest change of a particle-row mean speed over the last fifth of the run, as a fraction
    /// of the peak: how steady the end state is.
    pub drift: f64,
    /// Particle spacing (m).
    pub dp: f64,
    /// The plug's edges (z, m) where the rows' stress eta_app(gamma_dot) gamma_dot crosses tau_y,
    /// and the analytic edges; `None` without a yield stress.
    pub plug: Option<((f64, f64), (f64, f64))>,
}

/// Mean z and u of each particle row (rows of spacing dp from `z0`), bottom to top.
fn row_profile(p: &sph::particles::Particles, z0: f64, dp: f64) -> Vec<(f64, f64)> {
    let mut rows: std::collections::BTreeMap<i64, (f64, f64, f64)> = Default::default();
    for i in p.fluid_range() {
        let k = ((p.pos[i].y - z0) / dp).floor() as i64;
        let e = rows.entry(k).or_default();
        e.0 += p.pos[i].y - z0;
        e.1 += p.vel[i].x;
        e.2 += 1.0;
    }
    rows.values().map(|(z, u, n)| (z / n, u / n)).collect()
}

/// Runs a channel-flow case (a fluid box between two plates, periodic in x, body force along x)
/// to its `time.end` in memory and compares the particles' x velocities with
/// [`hb_channel_exact`]; writes `channel.csv` (particle z, u, exact) and `channel.png` into `out`.
pub fn channel(case: &Case, out: &Path, label: &str) -> Result<ChannelCheck> {
    let (z0, gap, fluid) = match case.geometry.fluid.first() {
        Some(FluidShape::Box {
            min, max, fluid, ..
        }) => (min[1], max[1] - min[1], case.fluids[fluid].clone()),
        _ => bail!("the channel comparison needs a [[geometry.fluid]] box"),
    };
    let force = case.physics.gravity[0];
    let (rho, k, n, tau_y) = (fluid.rho0, fluid.rho0 * fluid.nu, fluid.n, fluid.tau_y);
    let rheology = crate::setup::rheology_of(&fluid);
    let exact = |z: f64| hb_channel_exact(z, gap, force, rho, k, n, tau_y);
    let dp = case.dp;
    let mut solver = in_memory_solver(case)?;
    std::fs::create_dir_all(out)?;
    let t_end = case.time.end;
    advance(&mut solver, 0.8 * t_end)?;
    let before = row_profile(solver.particles(), z0, dp);
    advance(&mut solver, t_end)?;
    let p = solver.particles();
    let rows = row_profile(p, z0, dp);
    let peak = exact(0.5 * gap);
    let drift = rows
        .iter()
        .zip(&before)
        .map(|(a, b)| (a.1 - b.1).abs())
        .fold(0.0, f64::max)
        / peak;
    let mut sum2 = 0.0;
    let mut pts = Vec::new();
    let mut csv = String::from("z_m,u_sph_m_s,u_exact_m_s\n");
    for i in p.fluid_range() {
        let z = p.pos[i].y - z0;
        let ue = exact(z);
        sum2 += (p.vel[i].x - ue).powi(2);
        pts.push((z, p.vel[i].x));
        let _ = writeln!(csv, "{z:.6e},{:.6e},{ue:.6e}", p.vel[i].x);
    }
    let l2 = (sum2 / p.n_fluid() as f64).sqrt();
    // The plug: rows whose shear stress from the profile, eta_app(du/dz) du/dz, is under tau_y;
    // each edge interpolated where the stress crosses tau_y.
    let plug = (tau_y > 0.0 && rows.len() > 4).then(|| {
        let stress: Vec<f64> = (0..rows.len())
            .map(|j| {
                let (a, b) = (j.saturating_sub(1), (j + 1).min(rows.len() - 1));
                let gd = (rows[b].1 - rows[a].1) / (rows[b].0 - rows[a].0);
                rheology.nu(gd, rho) * rho * gd.abs()
            })
            .collect();
        let mid = rows
            .iter()
            .enumerate()
            .min_by(|a, b| {
                (a.1 .0 - 0.5 * gap)
                    .abs()
                    .total_cmp(&(b.1 .0 - 0.5 * gap).abs())
            })
            .map(|x| x.0)
            .unwrap_or(0);
        let cross = |from: usize, step: isize| -> f64 {
            let mut j = from as isize;
            loop {
                let next = j + step;
                if next < 0 || next as usize >= rows.len() {
                    return rows[j as usize].0;
                }
                let (sj, sn) = (stress[j as usize], stress[next as usize]);
                if sn >= tau_y {
                    let f = ((tau_y - sj) / (sn - sj)).clamp(0.0, 1.0);
                    return rows[j as usize].0 + f * (rows[next as usize].0 - rows[j as usize].0);
                }
                j = next;
            }
        };
        let y0 = tau_y / (rho * force);
        (
            (cross(mid, -1), cross(mid, 1)),
            (0.5 * gap - y0, 0.5 * gap + y0),
        )
    });
    std::fs::write(out.join("channel.csv"), csv)?;
    let series = vec![
        Series {
            label: "analytic".into(),
            points: (0..=200)
                .map(|j| {
                    let z = gap * j as f64 / 200.0;
                    (z, exact(z))
                })
                .collect(),
            line: true,
            colour: 0,
        },
        Series {
            label: "boomsph".into(),
            points: pts,
            line: false,
            colour: 1,
        },
    ];
    line_plot(
        &out.join("channel.png"),
        &format!("Channel flow, {label}, t = {:.3} s", solver.time()),
        "z (m)",
        "u (m/s)",
        &series,
        true,
    )?;
    Ok(ChannelCheck {
        time: solver.time(),
        l2,
        peak,
        drift,
        dp,
        plug,
    })
}

/// Flatness of the interface between two stacked fluid boxes, from a run's final checkpoint.
#[derive(Clone, Debug)]
pub struct Interface {
    /// The interface's initial height, the lower box's top (m).
    pub z0: f64,
    /// Per column of width 2 dp: (x of the column centre, highest particle of the lower fluid,
    /// lowest particle of the upper fluid) (m).
    pub columns: Vec<(f64, f64, f64)>,
    /// Largest distance of a column's highest lower-fluid particle from its initial row
    /// z0 - dp/2, or of its lowest upper-fluid particle from z0 + dp/2, in dp.
    pub worst_dp: f64,
}

/// Measures the interface of a run whose first two fluid boxes are stacked (the second on the
/// first, different fluids), in the final checkpoint.
pub fn interface(run: &Path) -> Result<Interface> {
    let case = crate::case::load_run_case(run)?;
    let (lower, upper, z0, x0, x1) = match (case.geometry.fluid.first(), case.geometry.fluid.get(1))
    {
        (
            Some(FluidShape::Box {
                min, max, fluid, ..
            }),
            Some(FluidShape::Box { fluid: f2, .. }),
        ) if fluid != f2 => (fluid.clone(), f2.clone(), max[1], min[0], max[0]),
        _ => bail!("the interface measure needs two fluid boxes of different fluids"),
    };
    let idx = |n: &String| case.phase_index(n).expect("validated");
    let (il, iu) = (idx(&lower), idx(&upper));
    let (state, _) = crate::checkpoint::load(&run.join("checkpoint"))?;
    let p = &state.particles;
    let dp = case.dp;
    let w = 2.0 * dp;
    let n = ((x1 - x0) / w).floor().max(1.0) as usize;
    let mut cols = vec![(f64::NEG_INFINITY, f64::INFINITY); n];
    for i in p.fluid_range() {
        let k = (((p.pos[i].x - x0) / w).floor().max(0.0) as usize).min(n - 1);
        let z = p.pos[i].y;
        if p.phase[i] == il {
            cols[k].0 = cols[k].0.max(z);
        } else if p.phase[i] == iu {
            cols[k].1 = cols[k].1.min(z);
        }
    }
    let columns: Vec<(f64, f64, f64)> = cols
        .iter()
        .enumerate()
        .map(|(k, c)| (x0 + (k as f64 + 0.5) * w, c.0, c.1))
        .collect();
    let worst_dp = columns
        .iter()
        .map(|c| ((c.1 - (z0 - 0.5 * dp)).abs()).max((c.2 - (z0 + 0.5 * dp)).abs()) / dp)
        .fold(0.0, f64::max);
    Ok(Interface {
        z0,
        columns,
        worst_dp,
    })
}

/// One gravity-current front of the lock exchange.
#[derive(Clone, Debug)]
pub struct Front {
    /// Gauge name.
    pub name: String,
    /// Front speed (m/s): least-squares slope of |x - x_gate| against t over the rows where the
    /// front has travelled between 1 and 3 lock depths.
    pub speed: f64,
    /// Densimetric Froude number U / sqrt(g' H).
    pub froude: f64,
    /// Rows used.
    pub samples: usize,
    /// (t, travel) of every row (s, m).
    pub travel: Vec<(f64, f64)>,
}

/// The lock exchange read back from its run folder: the gate at the first fluid box's right
/// side, H its height, the densities of the two boxes; each `front` gauge's travel from the
/// gate, its steady speed and Froude number. Writes `lock_exchange.csv` and `.png`.
pub fn lock_exchange(run: &Path) -> Result<Vec<Front>> {
    let case = crate::case::load_run_case(run)?;
    let (gate, depth, rho1, rho2) = match (case.geometry.fluid.first(), case.geometry.fluid.get(1))
    {
        (
            Some(FluidShape::Box {
                min, max, fluid, ..
            }),
            Some(FluidShape::Box { fluid: f2, .. }),
        ) => (
            max[0],
            max[1] - min[1],
            case.fluids[fluid].rho0,
            case.fluids[f2].rho0,
        ),
        _ => bail!("the lock exchange needs two fluid boxes side by side"),
    };
    let g = case.physics.gravity[1].abs();
    let g_red = g * (rho1 - rho2).abs() / rho1.max(rho2);
    let scale = (g_red * depth).sqrt();
    let tab = Table::read(&run.join("gauges.csv"))?;
    let t = tab.column("time_s")?;
    let mut out = Vec::new();
    let mut series = Vec::new();
    let mut csv = String::from("gauge,time_s,travel_m\n");
    for (k, gauge) in case.gauges.iter().enumerate() {
        let Gauge::Front { name, .. } = gauge else {
            continue;
        };
        let x = tab.column(&format!("{name}.front_m"))?;
        let travel: Vec<(f64, f64)> = t
            .iter()
            .zip(&x)
            .filter(|(_, x)| x.is_finite())
            .map(|(t, x)| (*t, (x - gate).abs()))
            .collect();
        for (ti, d) in &travel {
            let _ = writeln!(csv, "{name},{ti:.4},{d:.5}");
        }
        let fit: Vec<&(f64, f64)> = travel
            .iter()
            .filter(|(_, d)| *d >= depth && *d <= 3.0 * depth)
            .collect();
        let n = fit.len() as f64;
        let (mt, md) = (
            fit.iter().map(|p| p.0).sum::<f64>() / n,
            fit.iter().map(|p| p.1).sum::<f64>() / n,
        );
        let sxx: f64 = fit.iter().map(|p| (p.0 - mt).powi(2)).sum();
        let sxy: f64 = fit.iter().map(|p| (p.0 - mt) * (p.1 - md)).sum();
        let speed = if fit.len() >= 3 { sxy / sxx } else { f64::NAN };
        series.push(Series {
            label: format!("{name} front"),
            points: travel.clone(),
            line: true,
            colour: k % 6,
        });
        out.push(Front {
            name: name.clone(),
            speed,
            froude: speed / scale,
            samples: fit.len(),
            travel,
        });
    }
    if out.is_empty() {
        bail!("the lock exchange needs `front` gauges");
    }
    let t_end = t.last().copied().unwrap_or(1.0);
    series.push(Series {
        label: "Benjamin: Fr = 0.5".into(),
        points: vec![(0.0, 0.0), (t_end, 0.5 * scale * t_end)],
        line: true,
        colour: 5,
    });
    std::fs::write(run.join("lock_exchange.csv"), csv)?;
    line_plot(
        &run.join("lock_exchange.png"),
        &format!(
            "Lock exchange, dp = {} m: front travel from the gate",
            case.dp
        ),
        "t (s)",
        "travel (m)",
        &series,
        false,
    )?;
    Ok(out)
}

/// A wall-pressure probe of the corner test.
#[derive(Clone, Debug)]
pub struct CornerProbe {
    /// Gauge name.
    pub name: String,
    /// Position (m).
    pub at: [f64; 2],
    /// Mean over the outputs of the last 0.5 s (Pa).
    pub mean: f64,
    /// rho0 g (surface - z) (Pa).
    pub hydrostatic: f64,
}

/// The corner test read back from its run folder: the wall-pressure probes against hydrostatics
/// (surface from the first fluid shape's `surface`), and the number of fluid particles in the
/// final checkpoint outside the region the first wall polyline encloses (closed along its ends).
pub fn corner(run: &Path) -> Result<(Vec<CornerProbe>, usize)> {
    let case = crate::case::load_run_case(run)?;
    let (surface, rho0) = match case.geometry.fluid.first() {
        Some(FluidShape::Polygon {
            surface: Some(s),
            fluid,
            ..
        }) => (*s, case.fluids[fluid].rho0),
        _ => bail!("the corner test needs a polygon of fluid with `surface` set"),
    };
    let Some(line) = case.geometry.wall.iter().find_map(|w| match w {
        crate::case::WallShape::Polyline { points, .. } => Some(points.clone()),
        _ => None,
    }) else {
        bail!("the corner test needs a polyline wall");
    };
    let g = case.physics.gravity[1].abs();
    let tab = Table::read(&run.join("gauges.csv"))?;
    let t_last = tab.rows.last().map(|r| r[0]).unwrap_or(0.0);
    let recent: Vec<&Vec<f64>> = tab
        .rows
        .iter()
        .filter(|r| r[0] >= t_last - 0.5 - 1e-9)
        .collect();
    let mut probes = Vec::new();
    for gauge in &case.gauges {
        if let Gauge::WallPressure { name, at } = gauge {
            let i = pressure_column(&tab, name)?;
            probes.push(CornerProbe {
                name: name.clone(),
                at: *at,
                mean: column_mean(&recent, i),
                hydrostatic: rho0 * g * (surface - at[1]),
            });
        }
    }
    let (state, _) = crate::checkpoint::load(&run.join("checkpoint"))?;
    let p = &state.particles;
    let inside = |q: Vector| crate::setup::inside_polygon(q, &line);
    let outside = p.fluid_range().filter(|&i| !inside(p.pos[i])).count();
    Ok((probes, outside))
}

/// A wall-pressure record through an impact.
#[derive(Clone, Debug)]
pub struct ImpactRecord {
    /// Gauge name.
    pub name: String,
    /// First time the probe saw fluid (s).
    pub t_first: f64,
    /// Time of the largest pressure (s).
    pub t_peak: f64,
    /// The largest pressure (Pa).
    pub peak: f64,
    /// After t_peak + 10 ms, the largest departure of the record from its centred 20 ms moving
    /// mean (Pa): the oscillation on top of the impact's slower rise and fall.
    pub max_oscillation: f64,
}

/// Reads the first wall-pressure gauge of a run from gauges.csv, finds its peak and measures the
/// oscillation after it (see [`ImpactRecord`]); plots the record to `impact_pressure.png`.
/// None if the case has no wall-pressure gauge.
pub fn impact(run: &Path) -> Result<Option<ImpactRecord>> {
    let case = crate::case::load_run_case(run)?;
    let Some(name) = case.gauges.iter().find_map(|g| match g {
        Gauge::WallPressure { name, .. } => Some(name.clone()),
        _ => None,
    }) else {
        return Ok(None);
    };
    let tab = Table::read(&run.join("gauges.csv"))?;
    let t = tab.column("time_s")?;
    let p = tab.column(&format!("{name}.pressure_Pa"))?;
    let rec: Vec<(f64, f64)> = t
        .iter()
        .zip(&p)
        .filter(|(_, v)| v.is_finite())
        .map(|(a, b)| (*a, *b))
        .collect();
    let Some(&(t_first, _)) = rec.first() else {
        bail!("gauge {name} never saw fluid");
    };
    let (t_peak, peak) =
        rec.iter().copied().fold(
            (0.0, f64::NEG_INFINITY),
            |a, b| if b.1 > a.1 { b } else { a },
        );
    let mut max_osc: f64 = 0.0;
    for &(ti, pi) in rec.iter().filter(|r| r.0 > t_peak + 0.01) {
        let win: Vec<f64> = rec
            .iter()
            .filter(|r| (r.0 - ti).abs() <= 0.01)
            .map(|r| r.1)
            .collect();
        if rec.last().map(|r| r.0 - ti).unwrap_or(0.0) < 0.01 {
            break;
        }
        let mean = win.iter().sum::<f64>() / win.len() as f64;
        max_osc = max_osc.max((pi - mean).abs());
    }
    line_plot(
        &run.join("impact_pressure.png"),
        &format!("Wall pressure at {name} ({})", case.physics.walls),
        "t (s)",
        "p (Pa)",
        &[Series {
            label: format!("{name}, every {} s", case.time.gauges),
            points: rec,
            line: true,
            colour: 0,
        }],
        true,
    )?;
    Ok(Some(ImpactRecord {
        name,
        t_first,
        t_peak,
        peak,
        max_oscillation: max_osc,
    }))
}
