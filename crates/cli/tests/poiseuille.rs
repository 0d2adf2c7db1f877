//! Validation 2 of the mDBC issue: transient Poiseuille flow between no-slip plates, periodic in
//! x, driven by a body force (Morris, Fox and Zhu 1997: gap 1 mm, nu = 1e-6 m2/s, F = 1e-4 m/s2,
//! 40 particles across the gap), at full resolution (a few seconds).
//!
//! Reference: the analytic series solution. Tolerance (the issue's): RMS error over all particles
//! under 2% of the peak speed at t = 0.0225, 0.045, 0.1125 s and at steady state (t = 1 s, where
//! the slowest transient mode has decayed to 5e-5). The error is measured against the peak at
//! that time, the stricter reading. A wall placed half a spacing off (plain DBC) gives 8%.

mod common;

#[test]
fn poiseuille_profiles_match_the_series_solution() {
    let c = common::builtin("poiseuille", &[]);
    let dir = common::run_dir("poiseuille");
    let checks = boomsph::validate::poiseuille(&c, &[0.0225, 0.045, 0.1125, 1.0], &dir).unwrap();
    for k in &checks {
        assert!(
            k.l2 < 0.02 * k.peak,
            "t = {}: L2 error {:.3e} m/s, peak {:.3e} m/s",
            k.time,
            k.l2,
            k.peak
        );
    }
    assert!(checks[3].time >= 1.0);
    assert!((checks[3].peak - checks[3].steady_peak).abs() < 1e-3 * checks[3].steady_peak);
    assert!(dir.join("poiseuille.png").exists());
}

/// Free-slip plates exert no shear: the whole layer accelerates as a plug, u = F t.
#[test]
fn free_slip_plates_let_the_layer_slide() {
    let c = common::builtin(
        "poiseuille",
        &["physics.wall_slip=free-slip", "time.end=0.1"],
    );
    let dir = common::run_dir("poiseuille_free_slip");
    let checks = boomsph::validate::poiseuille(&c, &[0.1], &dir).unwrap();
    // The "exact" profile is the no-slip one; recover the mean speed from the L2 instead: check
    // directly against the plug.
    let tab = std::fs::read_to_string(dir.join("poiseuille.csv")).unwrap();
    let t = checks[0].time;
    for line in tab.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let plug = 1e-4 * t;
        assert!(
            (v[2] - plug).abs() < 0.01 * plug,
            "z = {}: u = {:.4e}, plug {:.4e}",
            v[1],
            v[2],
            plug
        );
    }
}

/// The Poiseuille case scaled up a hundredfold (gap 0.1 m, nu = 0.01 m2/s, F = 0.1 m/s2, so the
/// same times and a steady peak of 0.0125 m/s; 20 particles across, c0 = 20 m/s), with `gravity_z`
/// across the gap and the kernel at `coefh`; returns the mean x velocity of each of the 20 rows
/// at t = 1 s and the steady peak F L^2 / (8 nu) (m/s).
fn scaled_channel_rows(name: &str, gravity_z: f64, coefh: f64) -> (Vec<f64>, f64) {
    let sets = [
        "dp=0.005".to_string(),
        "domain.min=[0.0, -0.03]".into(),
        "domain.max=[0.08, 0.13]".into(),
        "geometry.fluid.0.max=[0.08, 0.1]".into(),
        "geometry.wall.0.points=[[0.0, 0.0], [0.08, 0.0]]".into(),
        "geometry.wall.1.points=[[0.0, 0.1], [0.08, 0.1]]".into(),
        "geometry.wall.0.layers=5".into(),
        "geometry.wall.1.layers=5".into(),
        "fluids.water.nu=0.01".into(),
        "gauges.0.at=[0.04, 0.05]".into(),
        "physics.c0=20.0".into(),
        format!("physics.gravity=[0.1, {gravity_z}]"),
        format!("physics.coefh={coefh}"),
    ];
    let sets: Vec<&str> = sets.iter().map(|s| s.as_str()).collect();
    let c = common::builtin("poiseuille", &sets);
    let dir = common::run_dir(name);
    let checks = boomsph::validate::poiseuille(&c, &[1.0], &dir).unwrap();
    let tab = std::fs::read_to_string(dir.join("poiseuille.csv")).unwrap();
    let (mut sum, mut count) = (vec![0.0; 20], vec![0usize; 20]);
    for line in tab.lines().skip(1) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let row = ((v[1] / 0.005).floor() as usize).min(19);
        sum[row] += v[2];
        count[row] += 1;
    }
    let rows = sum.iter().zip(&count).map(|(s, &n)| s / n as f64).collect();
    (rows, checks[0].steady_peak)
}

/// Gravity across a closed, full channel only adds a hydrostatic pressure: the incompressible
/// flow cannot depend on it. With the kernel at which the square lattice is stable under
/// pressure (coefh 1.75, docs/validation.md section 10) the rows' mean speeds with g = 9.81 m/s2
/// across the gap (hydrostatic pressure up to 981 Pa, 800 times the wall shear stress) and
/// without it agree within 1% of the steady peak. The continuum's answer is no difference at
/// all; measured: 0.55% at 20 and at 40 particles across (the size of the 0.25% hydrostatic
/// compression), so the bound leaves a factor two for the residual and is eighteen times under
/// what the default coefh 1.2 gives, where the flow comes out up to 18% faster (validation
/// section 6; the same pair at 1.2 fails the bound, checked).
#[test]
fn gravity_across_a_closed_channel_leaves_its_flow_alone_at_coefh_1_75() {
    let (with, peak) = scaled_channel_rows("poiseuille_gravity", -9.81, 1.75);
    let (without, _) = scaled_channel_rows("poiseuille_no_gravity", 0.0, 1.75);
    assert!((peak - 0.0125).abs() < 1e-12, "steady peak {peak}");
    for (k, (a, b)) in with.iter().zip(&without).enumerate() {
        assert!(
            (a - b).abs() < 0.01 * peak,
            "row {k}: {a:.4e} m/s with gravity, {b:.4e} without (peak {peak:.4e})"
        );
    }
}
