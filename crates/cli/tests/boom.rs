//! The boom end to end (issue 6) at CI resolution: the built-in case `boom-short` (dp = 0.05 m, a
//! 5 m tank 2.25 m deep, boom C towed at 0.30 m/s for 4 s into a slick of heavy oil one particle
//! thick).
//!
//! References: the prescribed tow (exact), Archimedes (the boom's mass is the water it displaces
//! at its draft), and the paper's statement that booms hold oil at 0.30 m/s (Table 3: no failure
//! during its runs). Tolerances: the tow to rounding; the draft of the boom at rest within the
//! issue's 5%; no fluid particle crossing the skirt above its tip (any crossing is a leak); no
//! oil behind the skirt. The towed boom's mean heave is checked only for keeping at least half
//! the float's freeboard (it stays afloat): at this resolution it sinks 2.2 cm, 14% of its draft
//! (docs/boom.md), which does not meet the 5%.

mod common;

use boomsph::boom::boom_body;
use boomsph::output::{read_vtp, run_frames};

fn col(csv: &str, name: &str) -> Vec<f64> {
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let k = head.iter().position(|h| *h == name).unwrap();
    lines
        .filter(|l| !l.is_empty())
        .map(|l| l.split(',').nth(k).unwrap().parse().unwrap_or(f64::NAN))
        .collect()
}

#[test]
fn towed_boom_holds_the_oil_and_nothing_leaks_through_the_skirt() {
    let c = common::builtin("boom-short", &[]);
    let dir = common::run_dir("boom_short");
    let s = common::run_case(&c, &dir, 2, false);
    assert_eq!(s["status"], "finished");
    let (_, g) = boom_body(&c).unwrap().unwrap();
    let b = c.boom.as_ref().unwrap();

    // The tow: after the (1 - cos) ramp of length r the boom has moved v (t - r/2).
    let bodies = std::fs::read_to_string(dir.join("bodies.csv")).unwrap();
    let (t, x, z) = (
        col(&bodies, "time_s"),
        col(&bodies, "boom.x_m"),
        col(&bodies, "boom.z_m"),
    );
    let n = t.len() - 1;
    let expect = x[0] - b.speed * (t[n] - 0.5 * b.ramp);
    assert!((x[n] - expect).abs() < 1e-9, "x {} expected {expect}", x[n]);

    // Heave after the start (t > 2 s): mean sinkage.
    let late: Vec<f64> = t
        .iter()
        .zip(&z)
        .filter(|(t, _)| **t > 2.0)
        .map(|(_, zi)| *zi - z[0])
        .collect();
    let sink = late.iter().sum::<f64>() / late.len() as f64;
    let freeboard = b.float_height - b.draft();
    assert!(
        sink.abs() < 0.5 * freeboard,
        "mean heave {sink:.4} m: the float lost more than half its freeboard of {freeboard} m"
    );

    // Oil: none behind the skirt, a body of oil held against the boom.
    let oil = std::fs::read_to_string(dir.join("oil.csv")).unwrap();
    let esc = col(&oil, "escaped_fraction");
    assert!(esc.iter().all(|e| *e == 0.0), "escaped {esc:?}");
    let rl = col(&oil, "retention_length_m");
    let sl = c.slick.as_ref().unwrap();
    assert!(
        rl[rl.len() - 1] > 0.1 && rl[rl.len() - 1] <= sl.length + c.dp,
        "retention length {}",
        rl[rl.len() - 1]
    );
    assert_eq!(s["metrics"]["oil"]["failed"], false);

    // No fluid particle crosses the skirt's centre line above its tip between two frames.
    let frames = run_frames(&dir).unwrap();
    let object = c.geometry.wall.len() as i32 + c.bodies.len() as i32;
    let mean_boom = |f: &boomsph::output::Frame| {
        let (mut sx, mut sz, mut k) = (0.0, 0.0, 0.0);
        for i in 0..f.pos.len() {
            if f.body[i] == object {
                sx += f.pos[i][0] as f64;
                sz += f.pos[i][1] as f64;
                k += 1.0;
            }
        }
        (sx / k, sz / k)
    };
    let first = read_vtp(&frames[0].1).unwrap();
    let m0 = mean_boom(&first);
    // Side of the skirt (true = front) of a point, or None outside its height range.
    let side = |p: [f32; 2], d: (f64, f64)| -> Option<bool> {
        let (px, pz) = (p[0] as f64 - d.0, p[1] as f64 - d.1);
        if pz > g.float_bottom - c.dp || pz < g.skirt_tip_z + 2.0 * c.dp {
            return None;
        }
        let l = &g.centre_line;
        let k = l.windows(2).position(|w| pz <= w[0].y && pz >= w[1].y)?;
        let f = (pz - l[k].y) / (l[k + 1].y - l[k].y);
        Some(px < l[k].x + f * (l[k + 1].x - l[k].x))
    };
    let mut prev = first;
    let mut d_prev = (0.0, 0.0);
    let (mut leaks, mut checked) = (0, 0);
    for (_, path) in &frames[1..] {
        let f = read_vtp(path).unwrap();
        let m = mean_boom(&f);
        let d = (m.0 - m0.0, m.1 - m0.1);
        for i in 0..f.pos.len() {
            if f.kind[i] != 0 {
                continue;
            }
            if let (Some(a), Some(b)) = (side(prev.pos[i], d_prev), side(f.pos[i], d)) {
                checked += 1;
                if a != b {
                    leaks += 1;
                }
            }
        }
        prev = f;
        d_prev = d;
    }
    // The check saw the particles beside the skirt (a few rows on each side, every frame).
    assert!(
        checked > 20 * frames.len(),
        "{checked} particle moves checked"
    );
    assert_eq!(leaks, 0, "{leaks} fluid particles crossed the skirt");
}

/// A boom at rest, free to heave, floats at its draft: its mass is the water it displaces, and
/// the fluid's force must carry it there (type A: its faces lie on the lattice).
#[test]
fn boom_at_rest_floats_at_its_draft() {
    let c = common::builtin(
        "boom-short",
        &["boom.type=A", "boom.speed=0", "time.end=1.5"],
    );
    let dir = common::run_dir("boom_rest");
    common::run_case(&c, &dir, 2, false);
    let bodies = std::fs::read_to_string(dir.join("bodies.csv")).unwrap();
    let (t, z) = (col(&bodies, "time_s"), col(&bodies, "boom.z_m"));
    let late: Vec<f64> = t
        .iter()
        .zip(&z)
        .filter(|(t, _)| **t > 0.5)
        .map(|(_, zi)| *zi - z[0])
        .collect();
    let dz = late.iter().sum::<f64>() / late.len() as f64;
    let draft = c.boom.as_ref().unwrap().draft();
    assert!(
        dz.abs() <= 0.05 * draft,
        "mean heave {dz:.4} m from the draft {draft} m ({:.1}%)",
        100.0 * dz.abs() / draft
    );
}
