//! Still water, 1 m deep, 2 s, at dp = 0.025 m (40 rows; the case and `validate still-water` run
//! 0.02 m, docs/validation.md sections 2 and 5): validation 2 of the core issue (DBC walls) and
//! validation 1 of the mDBC issue (the default walls).
//!
//! Reference: hydrostatics, p = rho0 g (H - z), and the weight of the water carried by the tank.
//! Tolerances (the issues'): every probe in the fluid below the top three particle rows within
//! 0.03 rho0 g H, and the largest fluid speed seen at any output under 0.02 sqrt(g H). With mDBC
//! also every wall-pressure probe deeper than 3 dp within 2% of rho0 g h (the mean over the last
//! 0.5 s, ten outputs: a single instant carries the +-0.3% rho0 g H acoustic noise of weak
//! compressibility, which is not the wall's error), and the fluid no further than 0.75 dp from the
//! wall faces on average (the initial lattice has 0.5 dp). The vertical force the fluid exerts on
//! the tank must equal its weight within 1%: momentum conservation makes this exact for a fluid at
//! rest, so 1% bounds the residual motion. A missing term, a wrong EOS constant or a wall that
//! lets the fluid sag would miss each by far.

mod common;

fn check(walls: &str) {
    let c = common::builtin(
        "still-water",
        &[&format!("physics.walls={walls}"), "dp=0.025"],
    );
    let dir = common::run_dir(&format!("still_water_{walls}"));
    // One worker thread: the two tests of this file run side by side on CI's two cores.
    let summary = common::run_case(&c, &dir, 1, false);
    assert_eq!(summary["status"], "finished");
    let sw = boomsph::validate::still_water(&dir).unwrap();
    let mut checked = 0;
    for p in &sw.points {
        if p.z < sw.h_top - 3.0 * c.dp {
            let err = (p.measured - p.hydrostatic).abs();
            assert!(
                err < 0.03 * sw.rho_g_h,
                "{walls}: probe at z = {}: p = {:.1} Pa, hydrostatic {:.1} Pa, error {:.2}% of rho0 g H",
                p.z,
                p.measured,
                p.hydrostatic,
                100.0 * err / sw.rho_g_h
            );
            checked += 1;
        }
    }
    assert!(checked >= 10, "only {checked} probes below the top rows");
    let vmax = summary["metrics"]["max_fluid_speed_over_outputs_m_s"]
        .as_f64()
        .unwrap();
    let limit = 0.02 * (9.81f64 * sw.h_top).sqrt();
    assert!(
        vmax < limit,
        "{walls}: largest speed {vmax:.4} m/s, limit {limit:.4} m/s"
    );
    // The free surface stays at 1 m within a particle spacing.
    let tab = boomsph::validate::Table::read(&dir.join("gauges.csv")).unwrap();
    let eta = tab.column("eta_mid.elevation_m").unwrap();
    let last = *eta.last().unwrap();
    assert!((last - 1.0).abs() < c.dp, "surface at {last} m");
    // The tank carries the water's weight (forces.csv, mean of the last 0.5 s).
    let f = boomsph::validate::Table::read(&dir.join("forces.csv")).unwrap();
    let fz = f.column("wall0.fz_N_per_m").unwrap();
    let t = f.column("time_s").unwrap();
    let recent: Vec<f64> = fz
        .iter()
        .zip(&t)
        .filter(|(_, t)| **t >= 1.5)
        .map(|(f, _)| *f)
        .collect();
    let mean = recent.iter().sum::<f64>() / recent.len() as f64;
    let weight = summary["phases"]["water"]["mass_kg_per_m"]
        .as_f64()
        .unwrap()
        * 9.81;
    assert!(
        (mean + weight).abs() < 0.01 * weight,
        "{walls}: vertical force on the tank {mean:.1} N/m, weight {weight:.1} N/m"
    );
    if walls == "mdbc" {
        let deep: Vec<_> = sw
            .wall_points
            .iter()
            .filter(|p| p.z < sw.h_top - 3.0 * c.dp)
            .collect();
        assert!(deep.len() >= 12, "{} wall probes", deep.len());
        for p in deep {
            let rel = (p.mean - p.hydrostatic).abs() / p.hydrostatic;
            assert!(
                rel < 0.02,
                "wall probe at z = {}: mean {:.1} Pa, hydrostatic {:.1} Pa ({:.2}%)",
                p.z,
                p.mean,
                p.hydrostatic,
                100.0 * rel
            );
        }
        assert!(sw.gap_dp < 0.75, "wall gap {:.3} dp", sw.gap_dp);
    }
    assert!(dir.join("still_water_pressure.png").exists());
}

#[test]
fn still_water_stays_hydrostatic_with_mdbc() {
    check("mdbc");
}

#[test]
fn still_water_stays_hydrostatic_with_dbc() {
    check("dbc");
}
