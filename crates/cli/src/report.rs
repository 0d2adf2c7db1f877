//! `boomsph report`: plots of a run's records over time and a short Markdown summary, from its
//! summary.json and CSV files: for a boom run the retention length, escaped oil, heave and tow
//! force (oil.csv, bodies.csv); for any run its gauges (gauges.csv), and for a run without a
//! boom its bodies' motion and loads (bodies.csv) and the walls' loads (forces.csv).

use crate::plot::{line_plot, Series};
use anyhow::{bail, Context, Result};
use serde_json::Value;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// A CSV file as named columns of numbers.
pub(crate) struct Table {
    head: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    /// Reads a CSV file with a header line.
    pub(crate) fn read(path: &Path) -> Result<Table> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        let head = text
            .lines()
            .next()
            .unwrap_or_default()
            .split(',')
            .map(str::to_string)
            .collect();
        let rows = crate::oil::csv_rows(&text);
        Ok(Table { head, rows })
    }
    fn col(&self, name: &str) -> Option<Vec<f64>> {
        let k = self.head.iter().position(|h| h == name)?;
        Some(self.rows.iter().map(|r| r[k]).collect())
    }
    /// Column `y` against column `x` as a plot series, (y - offset) scale; None when either
    /// column is missing.
    pub(crate) fn series(
        &self,
        x: &str,
        y: &str,
        label: &str,
        colour: usize,
        scale: f64,
        offset: f64,
    ) -> Option<Series> {
        let (xs, ys) = (self.col(x)?, self.col(y)?);
        Some(Series {
            label: label.into(),
            points: xs
                .into_iter()
                .zip(ys)
                .filter(|(a, b)| a.is_finite() && b.is_finite())
                .map(|(a, b)| (a, (b - offset) * scale))
                .collect(),
            line: true,
            colour,
        })
    }
}

/// The run folders of a sweep's folder (its subfolders holding a case.toml: finished runs and
/// runs still going, in name order); empty for a run folder (one with its own case.toml or
/// summary.json) or anything else.
pub fn runs_in_sweep(dir: &Path) -> Vec<PathBuf> {
    if dir.join("summary.json").exists() || dir.join("case.toml").exists() {
        return Vec::new();
    }
    let mut runs: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.join("case.toml").exists())
                .collect()
        })
        .unwrap_or_default();
    runs.sort();
    runs
}

/// The boom's motion and tow load over a time window, from a run's bodies.csv.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoomMotion {
    /// Mean of z - z0 over the window (m; z0 the boom's start, negative: sunk).
    pub heave_mean: f64,
    /// Lowest z - z0 in the window (m).
    pub heave_lowest: f64,
    /// Highest minus lowest z in the window (m): the heave's peak-to-peak range.
    pub heave_range: f64,
    /// The heave's mean period in the window (s; [`upcrossing_period`]); None when it crosses
    /// its mean fewer than three times.
    pub heave_period: Option<f64>,
    /// Mean tow-line force toward the front over the window (N per metre of boom): what the
    /// prescribed tow supplies beyond the fluid's pull.
    pub tow_force_mean: f64,
    /// The skirt's forward reach (m; docs/boom.md).
    pub forward_reach: f64,
    /// The heave the tow's load on the skirt explains for `tow_force_mean` (m;
    /// `BoomGeometry::skirt_load_heave`); None for a case without a boom, and for a boom free
    /// to pitch (the model takes the boom level).
    pub skirt_load_heave: Option<f64>,
    /// Mean pitch angle over the window (degrees; positive: the skirt's foot swung back, toward
    /// the rear of the boom, the heel a drag on the skirt gives; 0 for a boom with pitch locked).
    pub pitch_mean_deg: f64,
    /// The pitch angle of largest magnitude in the window, with its sign (degrees).
    pub pitch_largest_deg: f64,
}

/// The boom's mean and lowest heave and its mean tow force over the rows of RUN/bodies.csv at
/// or after `from_s` (s). Ok(None) when the run has no boom, no bodies.csv or no rows in the
/// window.
pub fn boom_motion(run: &Path, from_s: f64) -> Result<Option<BoomMotion>> {
    let path = run.join("bodies.csv");
    if !path.exists() {
        return Ok(None);
    }
    let case = crate::case::load_run_case(run)?;
    if case.boom.is_none() {
        return Ok(None);
    }
    let t = Table::read(&path)?;
    let (Some(ts), Some(z), Some(fx), Some(angle)) = (
        t.col("time_s"),
        t.col("boom.z_m"),
        t.col("boom.constraint_fx_N_per_m"),
        t.col("boom.angle_rad"),
    ) else {
        return Ok(None);
    };
    let Some(&z0) = z.first() else {
        return Ok(None);
    };
    let rows: Vec<usize> = (0..ts.len())
        .filter(|&k| ts[k] >= from_s - 1e-9 && z[k].is_finite() && fx[k].is_finite())
        .collect();
    if rows.is_empty() {
        return Ok(None);
    }
    let n = rows.len() as f64;
    let heave_mean = rows.iter().map(|&k| z[k] - z0).sum::<f64>() / n;
    let heave_lowest = rows
        .iter()
        .map(|&k| z[k] - z0)
        .fold(f64::INFINITY, f64::min);
    let heave_range = rows
        .iter()
        .map(|&k| z[k] - z0)
        .fold(f64::NEG_INFINITY, f64::max)
        - heave_lowest;
    let heave_period = upcrossing_period(
        &rows.iter().map(|&k| ts[k]).collect::<Vec<_>>(),
        &rows.iter().map(|&k| z[k]).collect::<Vec<_>>(),
    );
    // The tow line pulls toward -x: the constraint force's x component, sign turned.
    let tow_force_mean = -rows.iter().map(|&k| fx[k]).sum::<f64>() / n;
    // The angle is counter-clockwise with x toward the rear and z up, so a positive angle
    // swings the skirt's foot (below the centre of mass) toward +x: back (the boom case tows
    // toward -x, its front).
    let pitch: Vec<f64> = rows.iter().map(|&k| angle[k].to_degrees()).collect();
    let pitch_mean_deg = pitch.iter().sum::<f64>() / n;
    let pitch_largest_deg =
        pitch
            .iter()
            .copied()
            .fold(0.0f64, |m, a| if a.abs() > m.abs() { a } else { m });
    let geometry = crate::boom::boom_body(&case)?.map(|(_, g)| g);
    let pitch_free = case.boom.as_ref().is_some_and(|b| b.pitch_free());
    Ok(Some(BoomMotion {
        heave_mean,
        heave_lowest,
        heave_range,
        heave_period,
        tow_force_mean,
        forward_reach: geometry.as_ref().map_or(0.0, |g| g.forward_reach()),
        skirt_load_heave: geometry.filter(|_| !pitch_free).map(|g| {
            g.skirt_load_heave(
                tow_force_mean,
                crate::boom::water_density(&case),
                -case.physics.gravity[1],
            )
        }),
        pitch_mean_deg,
        pitch_largest_deg,
    }))
}

/// The mean period (s) of a signal `y` sampled at times `t` (s): the time between its first
/// and last up-crossings of its mean over the number of cycles between them, a crossing counted
/// (at the time found by linear interpolation) only once the signal has been below the mean by
/// a tenth of its half range since the last, so that noise about the mean does not count; None
/// with fewer than three crossings (two cycles) or a constant signal.
pub fn upcrossing_period(t: &[f64], y: &[f64]) -> Option<f64> {
    let n = t.len().min(y.len());
    if n < 2 {
        return None;
    }
    let mean = y[..n].iter().sum::<f64>() / n as f64;
    let (lo, hi) = y[..n]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if hi.partial_cmp(&lo) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let band = 0.1 * 0.5 * (hi - lo);
    let mut armed = false;
    let mut crossings = Vec::new();
    for k in 0..n {
        if y[k] < mean - band {
            armed = true;
        } else if armed && y[k] >= mean && k > 0 {
            let (y0, y1) = (y[k - 1], y[k]);
            let f = if y1 > y0 {
                (mean - y0) / (y1 - y0)
            } else {
                1.0
            };
            crossings.push(t[k - 1] + f.clamp(0.0, 1.0) * (t[k] - t[k - 1]));
            armed = false;
        }
    }
    (crossings.len() >= 3)
        .then(|| (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64)
}

/// The summary of a run that has not written its summary.json (still running, or stopped by
/// a kill): its status, the physical time of its last output and the oil metrics from oil.csv
/// as a finished run's summary has them; the fields it cannot know are left out.
fn summary_so_far(run: &Path, case: &crate::case::Case) -> Value {
    let last_time = ["oil.csv", "bodies.csv", "gauges.csv"]
        .iter()
        .find_map(|f| crate::output::last_row_time(&run.join(f)))
        .unwrap_or(0.0);
    let oil = match (&case.slick, std::fs::read_to_string(run.join("oil.csv"))) {
        (Some(sl), Ok(text)) => {
            let rho_o = case.fluids.get(&case.oil).map_or(1000.0, |f| f.rho0);
            crate::oil::summarize(&text, sl.failure_threshold, rho_o * case.dp * case.dp)
        }
        _ => Value::Null,
    };
    serde_json::json!({
        "status": "not finished (no summary.json yet: running, or stopped without one); figures to its last output",
        "time_physical_s": last_time,
        "metrics": { "oil": oil },
    })
}

/// Writes RUN/report/*.png and RUN/report.md; returns the Markdown. A run without its
/// summary.json yet (still running) is reported to its last output.
pub fn report(run: &Path) -> Result<String> {
    let case = crate::case::load_run_case(run).with_context(|| {
        format!(
            "{} is not a run folder (no readable case.toml)",
            run.display()
        )
    })?;
    let summary: Value = match std::fs::read_to_string(run.join("summary.json")) {
        Ok(text) => serde_json::from_str(&text)
            .with_context(|| format!("{}/summary.json is not valid JSON", run.display()))?,
        Err(_) => summary_so_far(run, &case),
    };
    let dir: PathBuf = run.join("report");
    std::fs::create_dir_all(&dir)?;
    // The case's description is the case file's text followed by the run's `--set` overrides
    // ("; run with boom.type=B, ..."; runs made before 2026-12-22 lack that tail).
    let folder = run.file_name().map_or_else(
        || run.display().to_string(),
        |f| f.to_string_lossy().into_owned(),
    );
    let mut md = format!(
        "# Run `{folder}`\n\nCase `{}`: {}\n\n",
        case.name, case.description
    );
    if summary["particles"].is_null() {
        let _ = writeln!(
            md,
            "Status: {}; physical time {:.2} s; dp = {} m.\n",
            summary["status"].as_str().unwrap_or("?"),
            summary["time_physical_s"].as_f64().unwrap_or(0.0),
            case.dp
        );
    } else {
        let _ = writeln!(
            md,
            "Status: {}; physical time {:.2} s; dp = {} m; {} fluid particles; wall time {:.0} s on {} thread{}.\n",
            summary["status"].as_str().unwrap_or("?"),
            summary["time_physical_s"].as_f64().unwrap_or(0.0),
            case.dp,
            summary["particles"]["fluid"],
            summary["wall_time_s"].as_f64().unwrap_or(0.0),
            summary["threads"],
            crate::output::plural(summary["threads"].as_u64().unwrap_or(0))
        );
    }
    if let Some(b) = &case.boom {
        let g = crate::boom::boom_body(&case)?.map(|(_, g)| g);
        let _ = writeln!(
            md,
            "Boom type {}, towed at {} m/s, {}; oil `{}`; float {} x {} m at draft {} m; skirt {} m (H1 = {:.3} m).\n",
            b.kind,
            crate::output::g4(b.speed),
            if case
                .bodies
                .iter()
                .any(|d| matches!(d.x, crate::case::DofSpec::Waves { .. }))
            {
                "waves"
            } else {
                "calm water"
            },
            case.oil,
            crate::output::g4(g.as_ref().map_or(b.float_width, |g| g.float_width)),
            crate::output::g4(g.as_ref().map_or(b.float_height, |g| g.float_height)),
            crate::output::g4(b.draft()),
            crate::output::g4(b.skirt_height),
            b.upper_height()
        );
    }
    let oil_csv = run.join("oil.csv");
    let mut figures = Vec::new();
    if oil_csv.exists() {
        let t = Table::read(&oil_csv)?;
        let mut plot = |file: &str, title: &str, ylabel: &str, s: Vec<Series>| -> Result<()> {
            plot_over_time(&dir, file, title, ylabel, s, &mut figures)
        };
        if let Some(s) = t.series(
            "time_s",
            "retention_length_m",
            "retention length",
            0,
            1.0,
            0.0,
        ) {
            plot(
                "retention_length.png",
                "Retention length",
                "length (m)",
                vec![s],
            )?;
        }
        // The open water between the float and the oil: past about the contact radius less dp
        // (the kernel's reach 2h, or the cluster radius if larger) the slick is not counted as
        // held and the retention length reads 0 (docs/boom.md).
        if let Some(g) = t
            .series("time_s", "gap_m", "open water", 0, 1.0, 0.0)
            // (No oil ahead of the float at any output: no figure, not a line at the limit.)
            .filter(|g| !g.points.is_empty())
        {
            let r = case
                .slick
                .as_ref()
                .map_or(0.0, |s| crate::oil::contact_radius(&case, s) - case.dp);
            let limit = Series {
                label: format!(
                    "about where it stops counting as held (the contact radius less dp): {r:.3} m"
                ),
                points: g.points.iter().map(|p| (p.0, r)).collect(),
                line: true,
                colour: 1,
            };
            plot(
                "gap.png",
                "Open water between the float and the slick",
                "gap (m)",
                vec![g, limit],
            )?;
        }
        if let Some(s) = t.series(
            "time_s",
            "max_thickness_m",
            "largest thickness",
            3,
            1.0,
            0.0,
        ) {
            plot(
                "thickness.png",
                "Largest slick thickness (headwave)",
                "thickness (m)",
                vec![s],
            )?;
        }
        let mut esc = Vec::new();
        for (k, (c, l)) in [
            (
                "escaped_fraction",
                "escaped behind the boom (under or over)",
            ),
            ("on_skirt_fraction", "below the float, on the skirt"),
            ("shed_fraction", "below the float, shed"),
        ]
        .iter()
        .enumerate()
        {
            if let Some(s) = t.series("time_s", c, l, k, 100.0, 0.0) {
                esc.push(s);
            }
        }
        plot(
            "escaped.png",
            "Oil escaped and drawn down",
            "% of the oil's mass",
            esc,
        )?;
        // (oil.csv from before 2026-12-24 has no freeboard column.)
        if let Some(s) = t
            .series("time_s", "freeboard_m", "freeboard", 0, 1.0, 0.0)
            .filter(|s| !s.points.is_empty())
        {
            let zero = Series {
                label: "the float's top: below it the surface stands over the float".into(),
                points: s.points.iter().map(|p| (p.0, 0.0)).collect(),
                line: true,
                colour: 1,
            };
            plot(
                "freeboard.png",
                "Freeboard at the float's front face",
                "float top less the surface ahead of it (m)",
                vec![s, zero],
            )?;
        }
        let o = &summary["metrics"]["oil"];
        let _ = writeln!(md, "## Containment\n");
        let _ =
            writeln!(
            md,
            "- retention length at the end: {:.3} m (mean over the last 10% of the run: {:.3} m)",
            o["retention_length_m"].as_f64().unwrap_or(f64::NAN),
            o["retention_length_late_mean_m"].as_f64().unwrap_or(f64::NAN)
        );
        if let Some(gap) = t
            .col("gap_m")
            .and_then(|g| g.last().copied())
            .filter(|g| *g > 0.0)
        {
            let held = o["retention_length_m"].as_f64().unwrap_or(0.0) > 0.0;
            let _ = writeln!(
                md,
                "- open water between the float's face and the nearest oil at the end: {gap:.3} m ({:.1} dp{})",
                gap / case.dp,
                if held {
                    ""
                } else {
                    "; further off than the cluster radius, so not counted as retained"
                }
            );
        }
        let _ = writeln!(
            md,
            "- largest slick thickness: {:.3} m",
            o["max_thickness_m"].as_f64().unwrap_or(f64::NAN)
        );
        let _ = writeln!(
            md,
            "- oil escaped at the end: {:.2}% of its mass",
            100.0 * o["escaped_fraction"].as_f64().unwrap_or(f64::NAN)
        );
        if let (Some(f), Some(t)) = (
            o["freeboard_lowest_m"].as_f64(),
            o["freeboard_lowest_time_s"].as_f64(),
        ) {
            let _ = writeln!(
                md,
                "- freeboard at the float's front face (its top less the top of the highest water or oil within 2 dp ahead of it): lowest {f:.3} m, at t = {t:.1} s{}",
                if f < 0.0 {
                    " (negative: the surface stood above the float)"
                } else {
                    ""
                }
            );
        }
        match o["failure"].as_object() {
            Some(f) => {
                let before = f
                    .get("freeboard_lowest_before_m")
                    .and_then(|v| v.as_f64())
                    .map_or(String::new(), |b| {
                        format!("; the lowest freeboard over the ten steps before it {b:.3} m")
                    });
                let _ = writeln!(
                    md,
                    "- failure (escaped oil over {}% and at least one particle) at output step {} (t = {:.1} s), the oil going {}{before}",
                    100.0 * o["failure_threshold"].as_f64().unwrap_or(0.0),
                    f["step"],
                    f["time_s"].as_f64().unwrap_or(f64::NAN),
                    f["mode"].as_str().unwrap_or("?")
                );
            }
            None => {
                let _ = writeln!(md, "- no failure during the run");
            }
        }
        md.push('\n');
    }
    let bodies_csv = run.join("bodies.csv");
    if bodies_csv.exists() && case.boom.is_some() {
        let t = Table::read(&bodies_csv)?;
        let z0 = t
            .col("boom.z_m")
            .and_then(|z| z.first().copied())
            .unwrap_or(0.0);
        if let Some(s) = t.series("time_s", "boom.z_m", "heave", 0, 1.0, z0) {
            line_plot(
                &dir.join("heave.png"),
                "Boom heave (from its start)",
                "time (s)",
                "heave (m)",
                &[s],
                true,
            )?;
            figures.push(("Heave".into(), "heave.png".into()));
        }
        // The tow-line force: what the tow supplies beyond the fluid's pull, along x.
        if let Some(s) = t.series(
            "time_s",
            "boom.constraint_fx_N_per_m",
            "tow force",
            1,
            -1.0,
            0.0,
        ) {
            line_plot(
                &dir.join("tow_force.png"),
                "Tow force (toward the front)",
                "time (s)",
                "force (N/m)",
                &[s],
                true,
            )?;
            figures.push(("Tow force".into(), "tow_force.png".into()));
        }
        // A boom free to pitch: its angle, positive with the skirt's foot swung back.
        let pitch_free = case.boom.as_ref().is_some_and(|b| b.pitch_free());
        if pitch_free {
            if let Some(s) = t.series(
                "time_s",
                "boom.angle_rad",
                "pitch",
                2,
                180.0 / std::f64::consts::PI,
                0.0,
            ) {
                line_plot(
                    &dir.join("pitch.png"),
                    "Boom pitch (positive: the skirt's foot swung back)",
                    "time (s)",
                    "pitch (degrees)",
                    &[s],
                    true,
                )?;
                figures.push(("Pitch".into(), "pitch.png".into()));
            }
        }
        if let Some(m) = boom_motion(
            run,
            0.5 * summary["time_physical_s"].as_f64().unwrap_or(0.0),
        )? {
            let _ = writeln!(
                md,
                "## Boom\n\n- mean heave over the second half of the run: {:.4} m from the start ({:.1}% of the draft); lowest {:.4} m\n- mean tow force over the second half: {:.1} N per metre of boom",
                m.heave_mean,
                100.0 * m.heave_mean / case.boom.as_ref().map_or(1.0, |b| b.draft()),
                m.heave_lowest,
                m.tow_force_mean
            );
            if let Some(l) = mass_line(&summary["bodies"]["boom"]) {
                let _ = writeln!(md, "{l}");
            }
            let _ = writeln!(md, "{}", heave_line(&case, &summary["bodies"]["boom"], &m)?);
            if pitch_free {
                let _ = writeln!(
                    md,
                    "- pitch over the second half: mean {:.1} degrees, largest {:.1} (positive: the skirt's foot swung back)",
                    m.pitch_mean_deg, m.pitch_largest_deg
                );
            }
            if let Some(h) = m.skirt_load_heave {
                let _ = writeln!(
                    md,
                    "- the tow's load on the skirt (its forward reach {:.3} m; docs/boom.md, \"Heave of a towed boom\") explains a heave of {:.4} m",
                    m.forward_reach,
                    if h == 0.0 { 0.0 } else { h }
                );
            }
            md.push('\n');
        }
    }
    if let Some(section) = water_ahead_section(run, &case)? {
        md.push_str(&section);
    }
    if let Some(section) = held_water_section(run, &case)? {
        md.push_str(&section);
    }
    if let Some(section) = gauge_wave_heights(run, &case)? {
        md.push_str(&section);
    }
    gauge_figures(run, &dir, &mut figures)?;
    if case.boom.is_none() {
        body_and_wall_figures(run, &dir, &mut figures)?;
    }
    if figures.is_empty() {
        bail!(
            "{}: nothing to plot (no oil.csv, and no gauges, bodies or walls in its CSV files)",
            run.display()
        );
    }
    md.push_str("## Figures\n\n");
    for (title, file) in &figures {
        let _ = writeln!(md, "![{title}](report/{file})\n");
    }
    crate::output::write_atomic(&run.join("report.md"), md.as_bytes())?;
    Ok(md)
}

/// Plots the series that have points (a gauge in air records nothing) against time into
/// `dir/file` and lists the figure; nothing when none has.
fn plot_over_time(
    dir: &Path,
    file: &str,
    title: &str,
    axis: &str,
    series: Vec<Series>,
    figures: &mut Vec<(String, String)>,
) -> Result<()> {
    let series: Vec<Series> = series
        .into_iter()
        .filter(|s| !s.points.is_empty())
        .collect();
    if !series.is_empty() {
        line_plot(&dir.join(file), title, "time (s)", axis, &series, true)?;
        figures.push((title.to_string(), file.to_string()));
    }
    Ok(())
}

/// What gauges.csv columns hold, by their name's ending: (ending, figure file, title, axis).
const GAUGE_QUANTITIES: &[(&str, &str, &str, &str)] = &[
    (
        ".elevation_m",
        "gauges_elevation.png",
        "Free-surface elevation at the gauges",
        "elevation (m)",
    ),
    (
        ".pressure_Pa",
        "gauges_pressure.png",
        "Pressure at the probes",
        "pressure (Pa)",
    ),
    (".front_m", "gauges_front.png", "Front positions", "x (m)"),
    (
        "_m_s",
        "gauges_velocity.png",
        "Velocity at the point gauges",
        "velocity (m/s)",
    ),
];

/// One figure per kind of gauge in the run's gauges.csv (elevations, pressures, fronts,
/// velocities), each gauge a line; none when the case has no gauges.
fn gauge_figures(run: &Path, dir: &Path, figures: &mut Vec<(String, String)>) -> Result<()> {
    let path = run.join("gauges.csv");
    if !path.exists() {
        return Ok(());
    }
    let t = Table::read(&path)?;
    for (ending, file, title, axis) in GAUGE_QUANTITIES {
        let series: Vec<Series> = (t.head.iter().skip(1))
            .filter(|h| h.ends_with(ending))
            .enumerate()
            .filter_map(|(k, h)| {
                // (A gauge's name may hold a dot: eta_2.33L.)
                let label = h.strip_suffix(ending).unwrap_or(h);
                t.series("time_s", h, label, k, 1.0, 0.0)
            })
            .collect();
        plot_over_time(dir, file, title, axis, series, figures)?;
    }
    Ok(())
}

/// For a run without a boom: each body's displacement from its start and the fluid's force on
/// it (bodies.csv), and the fluid's force on the walls (forces.csv).
fn body_and_wall_figures(
    run: &Path,
    dir: &Path,
    figures: &mut Vec<(String, String)>,
) -> Result<()> {
    let bodies = run.join("bodies.csv");
    if bodies.exists() {
        let t = Table::read(&bodies)?;
        let names: Vec<String> = (t.head.iter())
            .filter_map(|h| h.strip_suffix(".x_m").map(str::to_string))
            .collect();
        for name in names {
            let start = |q: &str| {
                t.col(&format!("{name}.{q}"))
                    .and_then(|c| c.first().copied())
                    .unwrap_or(0.0)
            };
            let (x0, z0) = (start("x_m"), start("z_m"));
            let moved: Vec<Series> = [("x_m", "x", 0, x0), ("z_m", "z", 1, z0)]
                .iter()
                .filter_map(|(q, l, c, o)| {
                    t.series("time_s", &format!("{name}.{q}"), l, *c, 1.0, *o)
                })
                .collect();
            plot_over_time(
                dir,
                &format!("body_{name}_motion.png"),
                &format!("Body `{name}`: displacement from its start"),
                "displacement (m)",
                moved,
                figures,
            )?;
            let force: Vec<Series> = [("fx_N_per_m", "fx", 0), ("fz_N_per_m", "fz", 1)]
                .iter()
                .filter_map(|(q, l, c)| t.series("time_s", &format!("{name}.{q}"), l, *c, 1.0, 0.0))
                .collect();
            plot_over_time(
                dir,
                &format!("body_{name}_force.png"),
                &format!("Body `{name}`: the fluid's force on it"),
                "force (N/m)",
                force,
                figures,
            )?;
        }
    }
    let walls = run.join("forces.csv");
    if walls.exists() {
        let t = Table::read(&walls)?;
        let mut k = 0;
        let mut series = Vec::new();
        for h in t.head.iter().skip(1) {
            if let Some(w) = h
                .strip_suffix(".fx_N_per_m")
                .map(|w| (w, "fx"))
                .or_else(|| h.strip_suffix(".fz_N_per_m").map(|w| (w, "fz")))
            {
                if let Some(s) = t.series("time_s", h, &format!("{} {}", w.0, w.1), k, 1.0, 0.0) {
                    series.push(s);
                    k += 1;
                }
            }
        }
        plot_over_time(
            dir,
            "walls_force.png",
            "The fluid's force on the walls",
            "force (N/m)",
            series,
            figures,
        )?;
    }
    Ok(())
}

/// How far ahead of (toward -x, where a towed boom's slick lies) and behind the boom's centre
/// (m) an elevation gauge reads the boom's own disturbance rather than the waves: the slick (2 m
/// in the paper's tank) and its headwave ahead, the float and its wake behind.
const BOOM_NEAR_AHEAD_M: f64 = 3.0;
const BOOM_NEAR_BEHIND_M: f64 = 1.0;

/// A boom run's float front face over time, from oil.csv (`time_s`, `front_x_m`), and its
/// particle files (time s, path).
struct FloatFronts {
    times: Vec<f64>,
    fronts: Vec<f64>,
    frames: Vec<(f64, std::path::PathBuf)>,
}

impl FloatFronts {
    /// None for a run without oil.csv, those columns or parts.pvd.
    fn read(run: &Path) -> Result<Option<FloatFronts>> {
        let oil_csv = run.join("oil.csv");
        if !oil_csv.exists() || !run.join("parts.pvd").exists() {
            return Ok(None);
        }
        let t = Table::read(&oil_csv)?;
        let (Some(times), Some(fronts)) = (t.col("time_s"), t.col("front_x_m")) else {
            return Ok(None);
        };
        Ok(Some(FloatFronts {
            times,
            fronts,
            frames: crate::output::run_frames(run)?,
        }))
    }

    /// The front face's x (m) at a particle file's time `tf` (s); None where oil.csv has no row
    /// at that time.
    fn at(&self, tf: f64) -> Option<f64> {
        self.times
            .iter()
            .position(|&to| (to - tf).abs() < 1e-6 * tf.abs().max(1.0))
            .map(|k| self.fronts[k])
    }
}

/// Distance windows ahead of the float's front face (m) and depth bands below the local top of
/// the water (m) that [`water_ahead_section`] reports.
const AHEAD_WINDOWS: [(f64, f64); 3] = [(0.5, 1.5), (2.0, 3.0), (4.0, 6.0)];
const AHEAD_BANDS: [(f64, f64); 4] = [(0.0, 0.1), (0.1, 0.2), (0.2, 0.4), (0.4, 0.6)];

/// A boom run's "Water ahead of the boom" section: the water's mean x velocity, as a share of
/// the tow speed (positive: moving with the boom), in [`AHEAD_WINDOWS`] x [`AHEAD_BANDS`], over
/// the particle files of the run's last encounter period with the waves (2 s in calm water),
/// each read against the float's front face at its time in oil.csv, beside the decay of
/// irrotational flow ahead of a body, exp(-pi x / d) in water of depth d; and the top band's
/// share in each window over the whole tow after its ramp, in intervals of that period (how the
/// held layer grows). None for a run without a boom, oil.csv or particle files.
fn water_ahead_section(run: &Path, case: &crate::case::Case) -> Result<Option<String>> {
    let Some(b) = &case.boom else {
        return Ok(None);
    };
    let Some(ff) = FloatFronts::read(run)? else {
        return Ok(None);
    };
    let Some(&(t_end, _)) = ff.frames.last() else {
        return Ok(None);
    };
    let span = crate::boom::wave_encounter(case).map_or(2.0, |(_, _, e)| e);
    let oil = case.phase_index(&case.oil);
    let mut acc = boom::metrics::WaterAhead::new(&AHEAD_WINDOWS, &AHEAD_BANDS);
    let mut used = 0usize;
    let mut from = t_end;
    // The same over the whole tow, in intervals of `span` from t = 0, with every particle
    // file after the tow's ramp (before it the boom hardly moves the water).
    let ramp = b.ramp;
    let mut over_time: Vec<boom::metrics::WaterAhead> = Vec::new();
    for (tf, path) in &ff.frames {
        let last_period = *tf > t_end - span + 1e-9;
        // (k span, (k + 1) span]: a file written a hair after an interval's end is its last.
        let interval = ((*tf / span - 1e-3).ceil() - 1.0).max(0.0) as usize;
        let in_tow = *tf > ramp + 1e-9 && b.speed > 0.0;
        if !last_period && !in_tow {
            continue;
        }
        let Some(front) = ff.at(*tf) else {
            continue;
        };
        let f = crate::output::read_vtp(path)?;
        let water: Vec<_> = (0..f.pos.len())
            .filter(|&i| f.kind[i] == 0 && Some(f.phase[i]) != oil)
            .map(|i| {
                let v = |a: [f32; 2]| sph::math::Vector::new(a[0] as f64, a[1] as f64);
                (v(f.pos[i]), v(f.vel[i]))
            })
            .collect();
        if in_tow {
            if over_time.len() <= interval {
                over_time.resize(
                    interval + 1,
                    boom::metrics::WaterAhead::new(&AHEAD_WINDOWS, &AHEAD_BANDS),
                );
            }
            boom::metrics::water_ahead(&mut over_time[interval], water.iter().copied(), front, 0.1);
        }
        if last_period {
            boom::metrics::water_ahead(&mut acc, water, front, 0.1);
            used += 1;
            from = from.min(*tf);
        }
    }
    if used == 0 {
        return Ok(None);
    }
    let depth = crate::boom::lattice_water_column(case, b.x).map(|(lo, hi)| hi - lo);
    let mut md = format!(
        "## Water ahead of the boom\n\nThe water's mean x velocity as a share of the tow speed ({} m/s; positive: moving with the boom), over the {used} particle files from t = {from:.2} to {t_end:.2} s, by distance ahead of the float's front face and depth below the local top of the water (0.1 m columns; oil left out):\n\n| depth |",
        b.speed
    );
    for (a, c) in AHEAD_WINDOWS {
        let _ = write!(md, " {a}-{c} m ahead |");
    }
    md.push_str("\n| --- |");
    md.push_str(&" --- |".repeat(AHEAD_WINDOWS.len()));
    md.push('\n');
    // A mean x velocity as the share of the tow speed moving with the boom (the boom is
    // towed toward -x), "-" where no water fell in the cell.
    let share = |m: Option<f64>| match m {
        Some(m) if b.speed > 0.0 => {
            let s = (-100.0 * m / b.speed).round();
            if s == 0.0 {
                "0%".to_string()
            } else {
                format!("{s:+.0}%")
            }
        }
        _ => "-".to_string(),
    };
    for (j, (u, l)) in AHEAD_BANDS.iter().enumerate() {
        let _ = write!(md, "| {u}-{l} m |");
        for w in 0..AHEAD_WINDOWS.len() {
            let _ = write!(md, " {} |", share(acc.mean(w, j)));
        }
        md.push('\n');
    }
    let rows: Vec<(usize, &boom::metrics::WaterAhead)> = over_time
        .iter()
        .enumerate()
        .filter(|(_, a)| (0..AHEAD_WINDOWS.len()).any(|w| a.mean(w, 0).is_some()))
        .collect();
    if !rows.is_empty() {
        let _ = write!(
            md,
            "\nOver the tow, after its ramp: the top {} m's share in each window, over the particle files of each {span:.2} s:\n\n| time |",
            AHEAD_BANDS[0].1
        );
        for (a, c) in AHEAD_WINDOWS {
            let _ = write!(md, " {a}-{c} m ahead |");
        }
        md.push_str("\n| --- |");
        md.push_str(&" --- |".repeat(AHEAD_WINDOWS.len()));
        md.push('\n');
        for (k, a) in rows {
            let _ = write!(
                md,
                "| {:.1}-{:.1} s |",
                (k as f64 * span).max(ramp),
                (k + 1) as f64 * span
            );
            for w in 0..AHEAD_WINDOWS.len() {
                let _ = write!(md, " {} |", share(a.mean(w, 0)));
            }
            md.push('\n');
        }
    }
    if let Some(d) = depth.filter(|d| *d > 0.0) {
        let decay = |x: f64| 100.0 * (-std::f64::consts::PI * x / d).exp();
        let _ = writeln!(
            md,
            "\nIn clean water the flow ahead of a towed body is irrotational, and in water {d:.2} m deep its disturbance dies off upstream as exp(-pi x / d) times its size at the face (of the order of the tow speed): that factor is {:.0}% at 2 m and {:.1}% at 4 m ahead. A layer moving with the boom that far ahead is the model's, not the water's (docs/results.md, \"The water ahead of the boom\"). Nearer the face the flow itself slows the top of the water: a mesh-based solver (OpenFOAM's laminar volume of fluid, boom C at 0.30 m/s without oil, 30 s) has an eddy within 1.5 m of the float that moves the top 0.1 m with the boom at 40-86%, and 15% or less from 2 m on, so the first window does not tell the model's held layer from the flow's eddy.",
            decay(2.0),
            decay(4.0)
        );
    }
    md.push('\n');
    Ok(Some(md))
}

/// A boom run's "Water held ahead of the float" section: of the water in each of the top rows of
/// the first particle file (down to 0.5 m) whose place the float's front face (oil.csv's
/// `front_x_m`) passed by the last file, the share that lies behind that face then, under the
/// float and skirt or astern ([`crate::validate_bodies::rows_past_a_face`], oil left out), and
/// the water held ahead per metre of tow (m). In clean water all of it passes under the boom;
/// docs/validation.md, section 14, found the top rows held at the surface ahead of a towed body.
/// None for a run without a boom, oil.csv, particle files with identifiers, or a face that has
/// swept no site of the top row.
fn held_water_section(run: &Path, case: &crate::case::Case) -> Result<Option<String>> {
    if case.boom.is_none() {
        return Ok(None);
    }
    let Some(ff) = FloatFronts::read(run)? else {
        return Ok(None);
    };
    let (Some((t0, p0)), Some((t1, p1))) = (ff.frames.first(), ff.frames.last()) else {
        return Ok(None);
    };
    let (Some(x0), Some(x1)) = (ff.at(*t0), ff.at(*t1)) else {
        return Ok(None);
    };
    let dp = case.dp;
    let n_rows = ((0.5 / dp).ceil() as usize).clamp(1, 200);
    let (first, last) = (crate::output::read_vtp(p0)?, crate::output::read_vtp(p1)?);
    let oil = case.phase_index(&case.oil);
    // Towed toward -x: along the tow, the face's position is -x.
    let Some(rows) =
        crate::validate_bodies::rows_past_a_face(&first, &last, -1.0, (-x0, -x1), dp, n_rows, oil)
    else {
        return Ok(None);
    };
    let held = crate::validate_bodies::held_per_metre(&rows, dp);
    let mut md = format!(
        "## Water held ahead of the float\n\nOf the water in each top row of the first particle file (t = {t0:.2} s) whose place the float's front face passed by t = {t1:.2} s ({:.2} m of tow), the share that lies behind that face at {t1:.2} s, under the float and skirt or astern (oil left out; in clean water, all of it):\n\n| row | depth of its centre | swept | passed |\n| --- | --- | --- | --- |\n",
        x0 - x1
    );
    let last_short = rows
        .iter()
        .rposition(|r| r.swept > 0 && r.passed < r.swept)
        .unwrap_or(0);
    for r in rows.iter().take(last_short + 2).filter(|r| r.swept > 0) {
        let _ = writeln!(
            md,
            "| {} | {:.3} m | {} | {} ({:.0}%) |",
            r.row + 1,
            (r.row as f64 + 0.5) * dp,
            r.swept,
            r.passed,
            100.0 * r.passed as f64 / r.swept as f64
        );
    }
    let _ = writeln!(
        md,
        "\nWater held ahead per metre of tow, over the top {n_rows} rows: {held:.3} m ({:.1} rows of particles). A towed body in this model keeps the top rows of the water it meets at the surface ahead of it, a numerical error that falls slowly with dp (docs/validation.md, section 14, \"How the held water scales\"; docs/results.md, \"The water ahead of the boom\").\n",
        held / dp
    );
    Ok(Some(md))
}

/// The "Waves at the gauges" section of a report for a run with a wave maker and elevation
/// gauges: the first-harmonic wave height 2 |Z| at the set period
/// ([`crate::validate_bodies::first_harmonic`]) at each gauge over consecutive windows of three
/// periods, the incident and any reflected waves together, beside the height set at the paddle;
/// a window in which the boom's centre came within [`BOOM_NEAR_AHEAD_M`] behind the gauge or
/// [`BOOM_NEAR_BEHIND_M`] ahead of it reads "boom". None without waves or gauges.
fn gauge_wave_heights(run: &Path, case: &crate::case::Case) -> Result<Option<String>> {
    let Some((paddle, w)) = case.wave_maker().map(|(b, w)| (b.name.clone(), w)) else {
        return Ok(None);
    };
    let gauges: Vec<(&str, f64)> = case
        .gauges
        .iter()
        .filter_map(|g| match g {
            crate::case::Gauge::Elevation { name, x } => Some((name.as_str(), *x)),
            _ => None,
        })
        .collect();
    let path = run.join("gauges.csv");
    if gauges.is_empty() || !path.exists() {
        return Ok(None);
    }
    let tab = Table::read(&path)?;
    let Some(t) = tab.col("time_s") else {
        return Ok(None);
    };
    let t_end = t.iter().copied().fold(0.0, f64::max);
    let span = 3.0 * w.period;
    let n = (t_end / span + 1e-9).floor() as usize;
    if n == 0 {
        return Ok(None);
    }
    // The boom's centre over time, where it has one.
    let boom: Option<(Vec<f64>, Vec<f64>)> = if case.boom.is_some() {
        Table::read(&run.join("bodies.csv"))
            .ok()
            .and_then(|b| Some((b.col("time_s")?, b.col("boom.x_m")?)))
    } else {
        None
    };
    let mut md = format!(
        "## Waves at the gauges\n\nWave height (m) at each elevation gauge: the first harmonic at the period of the waves `{paddle}` makes (T = {} s), over windows of three periods: the incident waves and any reflected from the boom, the paddle or the far end together, against H = {} m set at the paddle. \"boom\" where the boom's centre came within {BOOM_NEAR_AHEAD_M} m behind or {BOOM_NEAR_BEHIND_M} m ahead of the gauge in the window (its slick and its own waves then set the surface there).\n\n| gauge | x (m) |",
        w.period, w.height
    );
    for k in 0..n {
        let _ = write!(
            md,
            " {:.1}-{:.1} s |",
            k as f64 * span,
            (k + 1) as f64 * span
        );
    }
    let _ = write!(md, "\n| --- | --- |{}\n", " --- |".repeat(n));
    for (name, x) in gauges {
        let Some(eta) = tab.col(&format!("{name}.elevation_m")) else {
            continue;
        };
        let _ = write!(md, "| {name} | {x} |");
        for k in 0..n {
            let (a, b) = (k as f64 * span, (k + 1) as f64 * span);
            let near = boom.as_ref().is_some_and(|(bt, bx)| {
                bt.iter().zip(bx).any(|(tt, xb)| {
                    *tt >= a - 1e-9
                        && *tt < b - 1e-9
                        && x > xb - BOOM_NEAR_AHEAD_M
                        && x < xb + BOOM_NEAR_BEHIND_M
                })
            });
            let samples = t
                .iter()
                .zip(&eta)
                .filter(|(tt, e)| **tt >= a - 1e-9 && **tt <= b + 1e-9 && e.is_finite())
                .count();
            if near {
                md.push_str(" boom |");
            } else if samples < 3 {
                // The gauge found no surface (it stands in air or in a body).
                md.push_str(" - |");
            } else {
                let z = crate::validate_bodies::first_harmonic(&t, &eta, w.omega(), a, b);
                let _ = write!(md, " {:.3} |", 2.0 * z.0.hypot(z.1));
            }
        }
        md.push('\n');
    }
    md.push('\n');
    Ok(Some(md))
}

/// The report's line on the boom's heave range and period over the window of `m`, set beside
/// the waves' height and how often they meet the boom and the boom's estimated heave period
/// (from its mass in the run's summary `b`, else its outline's), with a note when the two
/// periods are within 25% of each other (docs/boom.md, "In waves: resonance").
fn heave_line(case: &crate::case::Case, b: &serde_json::Value, m: &BoomMotion) -> Result<String> {
    let mut l = format!(
        "- heave over the same window: {:.4} m peak to peak",
        m.heave_range
    );
    let waves = crate::boom::wave_encounter(case);
    if let Some((_, w, _)) = &waves {
        let _ = write!(
            l,
            " ({:.2} times the wave height H = {} m set at the paddle)",
            m.heave_range / w.height,
            w.height
        );
    }
    match m.heave_period {
        Some(p) => {
            let _ = write!(l, ", mean period {p:.2} s (up-crossings of its mean)");
        }
        None => l.push_str(", too few swings about its mean for a period"),
    }
    let geometry = crate::boom::boom_body(case)?.map(|(_, g)| g);
    if let (Some((_, w, encounter)), Some(g)) = (&waves, geometry) {
        let mass = b["mass_kg_per_m"].as_f64().unwrap_or(g.mass);
        let heave = crate::boom::heave_period_estimate(
            mass,
            crate::boom::water_density(case),
            -case.physics.gravity[1],
            g.rear_x - g.front_x,
        );
        let _ = write!(
            l,
            "; the waves (T = {} s) meet the boom every {encounter:.2} s, its own heave period is about {heave:.2} s (its mass {mass:.1} kg/m, doubled, over rho g W){}",
            w.period,
            if (encounter / heave - 1.0).abs() < 0.25 {
                ": within 25%, near resonance (docs/boom.md, \"In waves: resonance\")"
            } else {
                ""
            }
        );
    }
    Ok(l)
}

/// The report's line on the boom's mass (kg per metre of boom) and where it came from, from
/// the run's summary.json entry for the body; None where the summary does not give the mass
/// (a run folder older than these fields).
fn mass_line(b: &serde_json::Value) -> Option<String> {
    let mass = b["mass_kg_per_m"].as_f64()?;
    if b["mass_from"].as_str() == Some(crate::run::MASS_FROM_SETTLING) {
        let outline = b["case_mass_kg_per_m"].as_f64()?;
        Some(format!(
            "- mass {mass:.2} kg/m, taken from settling (the fluid's load on the boom held at its draft; {:+.1}% over the outline's {outline:.2} kg/m, docs/boom.md)",
            100.0 * (mass / outline - 1.0)
        ))
    } else {
        Some(format!("- mass {mass:.2} kg/m: the water its outline displaces at the draft (`boom.settled_mass = false`)"))
    }
}

#[cfg(test)]
mod tests {
    use super::{gauge_wave_heights, heave_line, mass_line, upcrossing_period, BoomMotion};
    use std::f64::consts::TAU;
    use std::fmt::Write as _;

    #[test]
    fn wave_heights_at_the_gauges_leave_out_the_boom() -> anyhow::Result<()> {
        // The boom case (waves T = 2 s, H = 0.1 m; gauges at 3, 8 and 13 m) with made-up
        // records: at 3 m a 0.10 m wave, at 8 m a 0.04 m one with a ripple at another
        // frequency; the boom's centre at 9 m to t = 6 s, then at 5 m.
        let c = crate::case::load(&crate::case::source("boom")?, &["dp=0.08".to_string()])?;
        let dir = std::env::temp_dir().join(format!("boomsph-wave-heights-{}", std::process::id()));
        std::fs::create_dir_all(&dir)?;
        let w = TAU / 2.0;
        let (mut gauges, mut bodies) = (
            String::from("time_s,eta_3m.elevation_m,eta_8m.elevation_m,eta_13m.elevation_m\n"),
            String::from("time_s,boom.x_m\n"),
        );
        for k in 0..=120 {
            let t = 0.1 * k as f64;
            let _ = writeln!(
                gauges,
                "{t},{},{},",
                2.24 + 0.05 * (w * t).cos(),
                2.24 + 0.02 * (w * t + 1.0).sin() + 0.005 * (7.3 * t).sin()
            );
            let _ = writeln!(bodies, "{t},{}", if t < 6.0 { 9.0 } else { 5.0 });
        }
        std::fs::write(dir.join("gauges.csv"), gauges)?;
        std::fs::write(dir.join("bodies.csv"), bodies)?;
        let md = gauge_wave_heights(&dir, &c)?.unwrap();
        std::fs::remove_dir_all(&dir)?;
        // Windows of three periods, 0-6 and 6-12 s. The boom is towed toward -x, its slick
        // ahead of it: the gauge at 3 m is 2 m ahead of the boom's centre once it is at 5 m
        // (within 3 m: "boom"), the one at 8 m 1 m ahead of it while it is at 9 m, and 3 m
        // behind it later (more than 1 m: measured); the 13 m gauge recorded nothing.
        assert!(md.contains("| 0.0-6.0 s | 6.0-12.0 s |"), "{md}");
        assert!(md.contains("| eta_3m | 3 | 0.100 | boom |"), "{md}");
        assert!(md.contains("| eta_8m | 8 | boom | 0.040 |"), "{md}");
        assert!(md.contains("| eta_13m | 13 | - | - |"), "{md}");
        Ok(())
    }

    #[test]
    fn heave_line_sets_the_swing_beside_the_waves() -> anyhow::Result<()> {
        let sets: Vec<String> = ["dp=0.04", "boom.speed=0.5", "boom.type=A"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        let mut c = crate::case::load(&crate::case::source("boom")?, &sets)?;
        let m = BoomMotion {
            heave_mean: 0.0,
            heave_lowest: -0.16,
            heave_range: 0.265,
            heave_period: Some(1.72),
            tow_force_mean: 500.0,
            forward_reach: 0.0,
            skirt_load_heave: Some(0.0),
            pitch_mean_deg: 0.0,
            pitch_largest_deg: 0.0,
        };
        // Boom A at dp = 0.04 m: the float 0.32 m wide, 109.51 kg/m from settling, so
        // 2 pi sqrt(2 x 109.51 / (1000 x 9.81 x 0.32)) = 1.66 s; the default waves (T = 2 s,
        // L = 6.12 m, c = 3.06 m/s) meet it at 0.50 m/s every 6.12 / 3.56 = 1.72 s.
        let l = heave_line(&c, &serde_json::json!({ "mass_kg_per_m": 109.51 }), &m)?;
        for part in [
            "0.2650 m peak to peak (2.65 times the wave height H = 0.1 m",
            "mean period 1.72 s",
            "meet the boom every 1.72 s",
            "about 1.66 s",
            "near resonance",
        ] {
            assert!(l.contains(part), "{part}: {l}");
        }
        // Waves of 1.4 s meet it every 1.14 s: no resonance note.
        if let crate::case::DofSpec::Waves { period, .. } = &mut c.bodies[0].x {
            *period = 1.4;
        }
        let l = heave_line(&c, &serde_json::json!({ "mass_kg_per_m": 109.51 }), &m)?;
        assert!(
            l.contains("every 1.14 s") && !l.contains("resonance"),
            "{l}"
        );
        // Calm water (the paddle held), no period: the range alone.
        c.bodies[0].x = crate::case::DofSpec::Locked;
        let calm = BoomMotion {
            heave_period: None,
            ..m
        };
        let l = heave_line(&c, &serde_json::json!({}), &calm)?;
        assert!(
            l.contains("0.2650 m peak to peak, too few swings") && !l.contains("wave"),
            "{l}"
        );
        Ok(())
    }

    #[test]
    fn upcrossing_period_of_a_sine_with_noise_and_drift() {
        // 1.7 s sine of 0.1 m, sampled every 0.1 s for 20 s, with a 2 mm high-frequency
        // ripple that crosses the mean many times near each zero.
        let t: Vec<f64> = (0..=200).map(|k| 0.1 * k as f64).collect();
        let y: Vec<f64> = t
            .iter()
            .map(|&t| 0.1 * (TAU * t / 1.7).sin() + 0.002 * (TAU * t / 0.2 + 0.3).sin())
            .collect();
        let p = upcrossing_period(&t, &y).unwrap();
        assert!((p - 1.7).abs() < 0.01, "{p}");
        // Constant, too short, or a single cycle: no period.
        assert!(upcrossing_period(&t, &vec![0.5; t.len()]).is_none());
        assert!(upcrossing_period(&t[..10], &y[..10]).is_none());
        let one: Vec<f64> = t.iter().map(|&t| (TAU * t / 15.0).sin()).collect();
        assert!(upcrossing_period(&t, &one).is_none());
    }

    #[test]
    fn mass_line_says_where_the_mass_came_from() {
        let settled = serde_json::json!({
            "mass_kg_per_m": 115.17, "case_mass_kg_per_m": 108.32, "mass_from": "settling"
        });
        let l = mass_line(&settled).unwrap();
        assert!(
            l.contains("115.17 kg/m, taken from settling")
                && l.contains("+6.3% over the outline's 108.32"),
            "{l}"
        );
        let case = serde_json::json!({
            "mass_kg_per_m": 108.32, "case_mass_kg_per_m": 108.32, "mass_from": "case"
        });
        assert!(mass_line(&case)
            .unwrap()
            .contains("108.32 kg/m: the water its outline displaces"));
        assert!(mass_line(&serde_json::json!({})).is_none());
    }
}
