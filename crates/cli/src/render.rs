//! `boomsph render`: PNG frames and an animated GIF of a run, water, oil, the boom and the walls
//! in distinct colours, the time on each frame; the whole tank or a window that follows the boom.

use crate::output::{read_vtp, run_frames, Frame};
use anyhow::{bail, Context, Result};
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// What to draw.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// "tank" (everything) or "boom" (a window following the boom).
    pub window: String,
    /// Image width (pixels).
    pub width: u32,
    /// Draw every n-th frame.
    pub every: usize,
    /// Output folder (default `RUN/render-WINDOW`).
    pub out: Option<PathBuf>,
    /// Also write the animated GIF.
    pub gif: bool,
}

/// Colours: background, water, oil (one per oil phase, cycled), boom, other bodies, walls, text.
const BACKGROUND: [u8; 3] = [255, 255, 255];
const WATER: [u8; 3] = [120, 170, 230];
const OILS: [[u8; 3]; 3] = [[90, 50, 10], [200, 120, 20], [150, 30, 120]];
const BOOM: [u8; 3] = [220, 40, 40];
const BODY: [u8; 3] = [90, 90, 90];
const WALL: [u8; 3] = [160, 160, 160];
const TEXT: [u8; 3] = [0, 0, 0];

/// The run's settings that colour and frame the picture.
struct Scene {
    water: Option<u8>,
    boom_object: Option<i32>,
    dp: f64,
    title: String,
    /// Window around the boom: from `behind` m in front of its float to `ahead` behind it, and
    /// `below` m under the water line to `above` over it.
    window: Option<(f64, f64, f64, f64, f64)>,
}

fn scene(run: &Path, window: &str) -> Result<Scene> {
    scene_of(&crate::case::load_run_case(run)?, window)
}

fn scene_of(c: &crate::case::Case, window: &str) -> Result<Scene> {
    let water = c.phase_index("water");
    let boom_object = c
        .boom
        .as_ref()
        .map(|_| (c.geometry.wall.len() + c.bodies.len()) as i32);
    let mut title = c.name.clone();
    let mut win = None;
    if let Some(b) = &c.boom {
        title = format!("{} - boom {}, {}, {} m/s", c.name, b.kind, c.oil, b.speed);
        if window == "boom" {
            let level = crate::boom::waterline(c, b)?;
            let length = c.slick.as_ref().map_or(2.0, |s| s.length);
            win = Some((
                level,
                length.min(3.0) + 0.5,
                0.8,
                b.draft() + b.skirt_height + 0.3,
                // The float as its particles represent it (a whole number of dp).
                b.float_cells(c.dp).1 as f64 * c.dp + 0.3,
            ));
        }
    } else if window == "boom" {
        bail!("--window boom: the run's case has no boom (use --window tank)");
    }
    Ok(Scene {
        water,
        boom_object,
        dp: c.dp,
        title,
        window: win,
    })
}

/// Draws one frame into an RGB buffer of `w` x `h` pixels showing x0..x1, z0..z1 (m).
fn draw(
    f: &Frame,
    sc: &Scene,
    (x0, x1, _, z1): (f64, f64, f64, f64),
    (w, h): (u32, u32),
    label: &str,
) -> Vec<u8> {
    let mut buf = vec![0u8; (w * h * 3) as usize];
    for px in buf.chunks_exact_mut(3) {
        px.copy_from_slice(&BACKGROUND);
    }
    let scale = w as f64 / (x1 - x0);
    // A little over dp, so that the jittered lattice shows no gaps.
    let side = (1.15 * sc.dp * scale).ceil().max(1.0) as i64;
    let mut oil_phases: Vec<u8> = Vec::new();
    // Walls first, then water, then oil and bodies on top.
    let mut order: Vec<usize> = (0..f.pos.len()).collect();
    let rank = |i: usize| match f.kind[i] {
        1 => 0,
        0 if Some(f.phase[i]) == sc.water => 1,
        0 => 2,
        _ => 3,
    };
    order.sort_by_key(|&i| rank(i));
    for i in order {
        let colour = match f.kind[i] {
            0 if Some(f.phase[i]) == sc.water => WATER,
            0 => {
                let k = match oil_phases.iter().position(|p| *p == f.phase[i]) {
                    Some(k) => k,
                    None => {
                        oil_phases.push(f.phase[i]);
                        oil_phases.len() - 1
                    }
                };
                OILS[k % OILS.len()]
            }
            1 => WALL,
            _ if Some(f.body[i]) == sc.boom_object => BOOM,
            _ => BODY,
        };
        let [x, z] = f.pos[i];
        let cx = ((x as f64 - x0) * scale) as i64 - side / 2;
        let cz = ((z1 - z as f64) * scale) as i64 - side / 2;
        for py in cz.max(0)..(cz + side).min(h as i64) {
            for pxx in cx.max(0)..(cx + side).min(w as i64) {
                let k = ((py as u32 * w + pxx as u32) * 3) as usize;
                buf[k..k + 3].copy_from_slice(&colour);
            }
        }
    }
    if crate::plot::font_available() {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        let style = ("sans-serif", (h as f64 * 0.05).clamp(12.0, 24.0) as u32)
            .into_font()
            .color(&RGBColor(TEXT[0], TEXT[1], TEXT[2]));
        let _ = root.draw(&Text::new(label.to_string(), (8, 6), style));
        let _ = root.present();
    }
    buf
}

/// The tank window: every particle of a frame, with a margin of 2 dp and room above (m).
fn tank_bounds(f: &Frame, dp: f64) -> (f64, f64, f64, f64) {
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for p in &f.pos {
        for k in 0..2 {
            lo[k] = lo[k].min(p[k] as f64);
            hi[k] = hi[k].max(p[k] as f64);
        }
    }
    let m = 2.0 * dp;
    (
        lo[0] - m,
        hi[0] + m,
        lo[1] - m,
        hi[1] + m + 0.15 * (hi[1] - lo[1]),
    )
}

/// One frame drawn `width` pixels wide in the scene's window (the boom's, following it, or
/// `tank`): the RGB buffer and its size.
fn picture_of(
    f: &Frame,
    sc: &Scene,
    tank: (f64, f64, f64, f64),
    width: u32,
    label: &str,
) -> (Vec<u8>, u32, u32) {
    let bounds = match sc.window {
        Some((level, ahead, behind, below, above)) => {
            // Follow the boom: its particles' leftmost and rightmost x at the water line.
            let xs: Vec<f64> = (0..f.pos.len())
                .filter(|&i| Some(f.body[i]) == sc.boom_object)
                .map(|i| f.pos[i][0] as f64)
                .collect();
            let xc = xs.iter().sum::<f64>() / xs.len().max(1) as f64;
            (xc - ahead, xc + behind, level - below, level + above)
        }
        None => tank,
    };
    let h = ((width as f64 * (bounds.3 - bounds.2) / (bounds.1 - bounds.0)).round() as u32).max(50);
    (draw(f, sc, bounds, (width, h), label), width, h)
}

/// Draws a case as it is set up, before any step or settling, into the PNG file `path` (`width`
/// pixels wide) from its set-up particles: the window around the boom for a boom case, the
/// whole tank otherwise. For seeing a geometry (a custom skirt, a body's place) without running
/// it: `check --picture`.
pub fn picture(
    case: &crate::case::Case,
    particles: &sph::particles::Particles,
    width: u32,
    path: &Path,
) -> Result<()> {
    if !(100..=8000).contains(&width) {
        bail!("picture width {width}: allowed 100 to 8000 pixels");
    }
    let window = if case.boom.is_some() { "boom" } else { "tank" };
    let sc = scene_of(case, window)?;
    let f = Frame::from_particles(particles);
    let label = format!("{}   as set up", sc.title);
    let (buf, w, h) = picture_of(&f, &sc, tank_bounds(&f, sc.dp), width, &label);
    image::save_buffer(path, &buf, w, h, image::ColorType::Rgb8)
        .with_context(|| format!("cannot write {}", path.display()))
}

/// Renders the frames of run folder `run`; returns the output folder.
pub fn render(run: &Path, opts: &RenderOptions) -> Result<PathBuf> {
    if opts.window != "tank" && opts.window != "boom" {
        bail!("--window {}: allowed `tank` or `boom`", opts.window);
    }
    if !(100..=8000).contains(&opts.width) {
        bail!("--width {}: allowed 100 to 8000 pixels", opts.width);
    }
    if opts.every == 0 {
        bail!("--every 0: allowed 1 or more");
    }
    let sc = scene(run, &opts.window)?;
    let frames = run_frames(run)?;
    if frames.is_empty() {
        bail!("{}: the run has no particle files yet", run.display());
    }
    let out = opts
        .out
        .clone()
        .unwrap_or_else(|| run.join(format!("render-{}", opts.window)));
    std::fs::create_dir_all(&out).with_context(|| format!("cannot create {}", out.display()))?;
    let tank = tank_bounds(&read_vtp(&frames[0].1)?, sc.dp);
    let picked: Vec<&(f64, PathBuf)> = frames.iter().step_by(opts.every).collect();
    let mut gif_frames: Vec<Vec<u8>> = Vec::new();
    let mut size = (0u32, 0u32);
    let tty = std::io::IsTerminal::is_terminal(&std::io::stderr());
    for (k, (t, path)) in picked.iter().enumerate() {
        let f = read_vtp(path)?;
        let label = format!("{}   t = {t:.1} s", sc.title);
        let (buf, w, h) = picture_of(&f, &sc, tank, opts.width, &label);
        size = (w, h);
        let png = out.join(format!("frame_{k:04}.png"));
        image::save_buffer(&png, &buf, w, h, image::ColorType::Rgb8)
            .with_context(|| format!("cannot write {}", png.display()))?;
        if opts.gif {
            gif_frames.push(buf);
        }
        if tty {
            eprint!("\rrendered {}/{}", k + 1, picked.len());
        }
    }
    if tty {
        eprintln!();
    } else {
        eprintln!("rendered {} frames", picked.len());
    }
    if opts.gif {
        let delay = if picked.len() > 1 {
            ((picked[1].0 - picked[0].0) * 100.0)
                .round()
                .clamp(2.0, 100.0) as u16
        } else {
            10
        };
        write_gif(&out.join("animation.gif"), size, &gif_frames, delay)?;
    }
    Ok(out)
}

/// An animated GIF with a fixed palette (the picture's few colours and greys for the text);
/// `delay` in hundredths of a second.
fn write_gif(path: &Path, (w, h): (u32, u32), frames: &[Vec<u8>], delay: u16) -> Result<()> {
    let mut palette: Vec<[u8; 3]> = vec![BACKGROUND, WATER, BOOM, BODY, WALL, TEXT];
    palette.extend_from_slice(&OILS);
    for g in 1..8u8 {
        palette.push([g * 32, g * 32, g * 32]);
    }
    let flat: Vec<u8> = palette.iter().flatten().copied().collect();
    let file =
        std::fs::File::create(path).with_context(|| format!("cannot write {}", path.display()))?;
    let mut enc = gif::Encoder::new(file, w as u16, h as u16, &flat)?;
    enc.set_repeat(gif::Repeat::Infinite)?;
    let mut cache = std::collections::HashMap::<[u8; 3], u8>::new();
    for buf in frames {
        let idx: Vec<u8> = buf
            .chunks_exact(3)
            .map(|c| {
                let c = [c[0], c[1], c[2]];
                *cache.entry(c).or_insert_with(|| {
                    let d = |p: &[u8; 3]| {
                        (0..3)
                            .map(|k| (p[k] as i32 - c[k] as i32).pow(2))
                            .sum::<i32>()
                    };
                    (0..palette.len())
                        .min_by_key(|&k| d(&palette[k]))
                        .unwrap_or(0) as u8
                })
            })
            .collect();
        let mut fr = gif::Frame::from_indexed_pixels(w as u16, h as u16, idx, None);
        fr.delay = delay;
        enc.write_frame(&fr)?;
    }
    Ok(())
}
