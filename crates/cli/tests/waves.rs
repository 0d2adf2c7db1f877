//! The numerical wave tank at CI resolution (issue 5, validation 3 reduced): T = 1.0 s waves of
//! H = 0.04 m in 0.5 m of water at dp = 1/30 m (15 rows in the depth, H = 1.2 dp, L = 45 dp; the
//! 0.1 m paddle is 3 dp thick), gauges from 1 to 5/3 wavelengths from the paddle, so that the
//! run is 14 s.
//! `boomsph validate waves` runs the set-up; docs/validation.md, section 15, reports it.
//!
//! Reference: linear theory (the dispersion relation; Biesel's transfer function for the stroke).
//! Tolerances (the issue's): wavelength within 3% of the dispersion relation, reflection
//! coefficient under 10% with the damping zone; the paddle's motion is the Biesel stroke to
//! rounding. NOT checked here: the incident height within 5%. At this resolution (and
//! the core's coefh 1.2, set here; a larger kernel did not help at dp = 1/30) the height between
//! 1 and 5/3 L is 6.0% low (0.0376 m with the paddle reaching through the floor, 0.0378 m
//! standing on it; 6.5% at dp = 0.025; the waves lose height as they travel, 2.5% per wavelength
//! at dp = 0.02 and coefh 1.2, a few tenths of a per cent at the case's coefh 1.75:
//! docs/validation.md section 15), so the height criterion is left to the ignored
//! full-resolution test below (dp = 0.02, the case's coefh 1.75: T = 1.0 s 2.3% low). The run
//! prints the height for the record.

mod common;

fn flume(period: f64, from: f64, to: f64, extra: &[&str]) -> boomsph::case::Case {
    let sets = boomsph::validate_bodies::flume_sets(0.04, period, from, to);
    let mut all: Vec<&str> = sets.iter().map(|s| s.as_str()).collect();
    all.push("time.output=0.5");
    all.extend_from_slice(extra);
    common::builtin("waves", &all)
}

#[test]
fn piston_waves_have_the_dispersion_wavelength_and_little_reflection() {
    let (from, to) = (1.0, 5.0 / 3.0);
    // The core's kernel, coefh 1.2, and the 3 layers it needs: a larger kernel did not help at
    // dp = 1/30 (docs/validation.md, section 15).
    let c = flume(
        1.0,
        from,
        to,
        &[
            "dp=0.03333333333333333",
            "physics.coefh=1.2",
            "geometry.wall.0.layers=3",
            "bodies.0.layers=3",
        ],
    );
    let dir = common::run_dir("waves_T1");
    let s = common::run_case(&c, &dir, 2, false);
    assert_eq!(s["status"], "finished");
    let w = boomsph::validate_bodies::waves_between(&dir, from, to).unwrap();
    let l_err = (w.wavelength / w.target.wavelength() - 1.0).abs();
    assert!(
        l_err <= 0.03,
        "wavelength {:.3} m, theory {:.3} m",
        w.wavelength,
        w.target.wavelength()
    );
    assert!(w.reflection < 0.10, "reflection {}", w.reflection);
    // The paddle follows (S/2) sin(omega t) exactly after its ramp: to the ten digits bodies.csv
    // keeps of t and x (a omega 5e-9 s + 5e-12 m, under 1e-9 m).
    let b = boomsph::validate::Table::read(&dir.join("bodies.csv")).unwrap();
    let t = b.column("time_s").unwrap();
    let x = b.column("paddle.x_m").unwrap();
    let (a, om) = (0.5 * w.target.stroke, w.target.omega());
    let x0 = x[0];
    let mut checked = 0;
    for (t, x) in t.iter().zip(&x) {
        if *t > 3.0 {
            let expect = x0 + a * (om * t).sin();
            assert!(
                (x - expect).abs() < 1e-9,
                "paddle at {x} m, expected {expect} m at t = {t}"
            );
            checked += 1;
        }
    }
    assert!(checked > 100);
    // The height is printed for the record (see the module documentation).
    println!(
        "incident height {:.4} m (target {} m), wavelength {:.3} m (theory {:.3} m), reflection {:.3}",
        w.incident_height,
        w.target.height,
        w.wavelength,
        w.target.wavelength(),
        w.reflection
    );
}

/// The validation 3 for T = 1.0 s, the shortest and most damped of its waves, at
/// dp = 0.02 with the case's coefh 1.75 and 5 layers (about 12 minutes on one core):
/// `cargo test --release --test waves -- --ignored`. 2.3% low (by `validate waves`, T = 1.5 s
/// 2.0% and T = 2.0 s 1.5%, rerun 2026-12-24 with the thin-paddle ghosts: docs/validation.md,
/// section 15; at coefh 1.5 T = 1.0 s was 5.4% low).
#[test]
#[ignore]
fn piston_wave_height_full_resolution() {
    let c = flume(1.0, 2.0, 4.0, &["dp=0.02"]);
    let dir = common::run_dir("waves_T1.0_full");
    common::run_case(&c, &dir, rayon::current_num_threads(), false);
    let w = boomsph::validate_bodies::waves(&dir).unwrap();
    let h_err = (w.incident_height / w.target.height - 1.0).abs();
    assert!(
        h_err <= 0.05,
        "incident height {:.4} m, target {} m ({:.1}%)",
        w.incident_height,
        w.target.height,
        100.0 * h_err
    );
}

/// The case's own 0.1 m paddle at dp = 0.025 m is four particles thick, under twice the reach of
/// the case's kernel (2h = 4.95 dp at coefh 1.75). Its two back columns used to mirror into the
/// dry space behind it, hold rho0 and leave the water in front pushed back by half the paddle it
/// needs: water went through the paddle from 0.15 s and the run stopped at 1.37 s with a
/// particle in the tank's back wall (docs/validation.md, section 15). With the ghost nodes of a
/// thin wall wet on one side put into the wet side (sph::boundary::normals) no fluid particle
/// gets behind the paddle's front column in any output and the run goes on.
#[test]
fn a_four_particle_paddle_keeps_the_water_in_front() {
    let c = flume(
        1.0,
        1.0,
        5.0 / 3.0,
        &["dp=0.025", "time.end=1.6", "time.output=0.1"],
    );
    let dir = common::run_dir("waves_thin_paddle");
    let s = common::run_case(&c, &dir, 2, false);
    assert_eq!(s["status"], "finished", "{s}");
    let mut frames = 0;
    for e in std::fs::read_dir(dir.join("parts")).unwrap() {
        let path = e.unwrap().path();
        if path.extension().is_some_and(|x| x == "vtp") {
            let f = boomsph::output::read_vtp(&path).unwrap();
            // The paddle's front column, dp/2 inside its face, wherever the stroke has put it.
            let front = (0..f.pos.len())
                .filter(|&i| f.kind[i] == 2)
                .map(|i| f.pos[i][0])
                .fold(f32::NEG_INFINITY, f32::max);
            let behind = (0..f.pos.len())
                .filter(|&i| f.kind[i] == 0 && f.pos[i][0] < front)
                .count();
            assert_eq!(
                behind,
                0,
                "{}: {behind} fluid particles behind the paddle's front column",
                path.display()
            );
            frames += 1;
        }
    }
    assert_eq!(frames, 17);
}
