//! The two-liquid issue: oil over water at rest (validation 1), the lock exchange (validation 2),
//! the non-Newtonian channel flows (validation 3), the fluid library and per-phase bookkeeping.
//! CI resolutions here; docs/validation.md has the full-resolution figures and the commands.

mod common;

/// Validation 1 at CI resolution (dp = 1/30 m: 3 rows of oil, 27 of water; the docs run 0.02 m).
/// Reference: piecewise hydrostatics, p = rho_oil g (1 - z) in the oil and rho_oil g 0.1 +
/// rho_w g (0.9 - z) below, and rest. Tolerances (the issue's): every probe (in the fluid and on
/// the walls; mean of the last 0.5 s, as for the still-water wall probes, because one instant
/// carries the acoustic noise of weak compressibility) within 2% of rho g H, H the total depth;
/// largest speed at any output under 0.005 sqrt(g H); the interface flat within 1 dp (in every
/// column of 2 dp the highest water and lowest oil particles stay within 1 dp of their initial
/// rows, which also rules out mixing). Mass is conserved exactly (particles keep their mass) and
/// volume within 0.1% (it changes only by compression, 1e-3 at most here).
#[test]
fn oil_over_water_stays_at_rest() {
    let c = common::builtin("oil-layer", &["dp=0.03333333333333333"]);
    let dir = common::run_dir("oil_layer");
    let summary = common::run_case(&c, &dir, 2, false);
    assert_eq!(summary["status"], "finished");
    let sw = boomsph::validate::still_water(&dir).unwrap();
    // rho g H over both layers: 850 g 0.1 + 1000 g 0.9.
    assert!((sw.rho_g_h - 9.81 * (85.0 + 900.0)).abs() < 1e-6);
    let mut n = 0;
    for p in sw.points.iter().chain(&sw.wall_points) {
        let err = (p.mean - p.hydrostatic).abs();
        assert!(
            err < 0.02 * sw.rho_g_h,
            "probe at z = {}: mean p = {:.1} Pa, hydrostatic {:.1} Pa ({:.2}% of rho g H)",
            p.z,
            p.mean,
            p.hydrostatic,
            100.0 * err / sw.rho_g_h
        );
        n += 1;
    }
    assert!(n >= 20);
    // The speed bound, 0.005 sqrt(g H) = 0.0157 m/s (0.0101 m/s measured at this dp with
    // the case's coefh 1.75 and settling, at the interface beside the side walls; 0.0038 m/s at
    // dp = 0.02. Without mDBC's dry-wall rule, physics.dry_walls = "near", the free-surface
    // corners reach 0.05 m/s: docs/physics.md). The fluid probe 0.6 dp above the floor reads
    // 1.92% low here (Shepard interpolation cut by the floor, a bias that grows with h; 0.54% at
    // dp = 0.02): docs/validation.md, section 10.
    let vmax = summary["metrics"]["max_fluid_speed_over_outputs_m_s"]
        .as_f64()
        .unwrap();
    let limit = 0.005 * (9.81f64 * 1.0).sqrt();
    assert!(vmax < limit, "largest speed {vmax} m/s, limit {limit}");
    let itf = boomsph::validate::interface(&dir).unwrap();
    assert!(
        itf.worst_dp <= 1.0,
        "interface moved {:.2} dp: {:?}",
        itf.worst_dp,
        itf.columns
    );
    for name in ["water", "light-oil"] {
        let ph = &summary["phases"][name];
        assert!(ph["fluid_particles"].as_u64().unwrap() > 0, "{name}");
        assert!(
            ph["mass_change_rel"].as_f64().unwrap().abs() < 1e-12,
            "{name}"
        );
        assert!(
            ph["volume_change_rel"].as_f64().unwrap().abs() < 1e-3,
            "{name}"
        );
    }
}

/// The "usable up to a density ratio of 3": the oil layer with the oil made 333.3 kg/m3
/// (water three times as dense), at CI resolution, 3 s. It must run to the end, keep the
/// interface within 1 dp (no mixing), conserve each phase's mass exactly and keep the wall
/// probes (corrected interpolation) within 2% of rho g H of the layered hydrostatics. The
/// speeds are not bounded here: the 3-row light layer sloshes at its corners at up to 0.10 m/s
/// at this dp (0.024 m/s = 0.78% of sqrt(g H) at dp = 0.02, whose probes are within 0.64%;
/// docs/validation.md, section 10).
#[test]
fn density_ratio_three_stays_layered() {
    let c = common::builtin(
        "oil-layer",
        &["dp=0.03333333333333333", "fluids.light-oil.rho0=333.3"],
    );
    let dir = common::run_dir("oil_layer_ratio3");
    let summary = common::run_case(&c, &dir, 2, false);
    assert_eq!(summary["status"], "finished");
    let sw = boomsph::validate::still_water(&dir).unwrap();
    assert!(
        (sw.rho_g_h - 9.81 * (33.33 + 900.0)).abs() < 1e-6,
        "{}",
        sw.rho_g_h
    );
    for p in &sw.wall_points {
        let err = (p.mean - p.hydrostatic).abs();
        assert!(
            err < 0.02 * sw.rho_g_h,
            "wall probe at z = {}: {:.2}% of rho g H",
            p.z,
            100.0 * err / sw.rho_g_h
        );
    }
    let itf = boomsph::validate::interface(&dir).unwrap();
    assert!(
        itf.worst_dp <= 1.0,
        "interface moved {:.2} dp",
        itf.worst_dp
    );
    for name in ["water", "light-oil"] {
        let ph = &summary["phases"][name];
        assert!(
            ph["mass_change_rel"].as_f64().unwrap().abs() < 1e-12,
            "{name}"
        );
    }
}

/// Validation 3, power-law fluids at full resolution (40 particles across the gap), against the
/// analytic steady profiles (validate::hb_channel_exact). Tolerance (the issue's): RMS error
/// under 3% of the peak speed. The shear-thinning fluid's cap nu_max = 10 times its wall viscosity
/// changes the analytic profile by 0.05% of the peak (docs/validation.md).
#[test]
fn power_law_channel_flows_match_the_analytic_profiles() {
    for (name, sets) in &boomsph::validate::CHANNEL_VARIANTS[1..] {
        let c = common::builtin("channel", sets);
        let dir = common::run_dir(&format!("channel_{name}"));
        let k = boomsph::validate::channel(&c, &dir, name).unwrap();
        assert!(
            k.l2 < 0.03 * k.peak,
            "{name}: L2 {:.3e} m/s, peak {:.3e} m/s",
            k.l2,
            k.peak
        );
        assert!(k.drift < 0.01, "{name}: not steady, drift {}", k.drift);
        assert!(dir.join("channel.png").exists());
    }
}

/// Validation 3, the Bingham channel (HBP, n = 1, m = 1e4 s, plug of half the gap) at CI
/// resolution, 20 particles across, against the analytic steady profile. Tolerances (the
/// issue's): RMS error under 3% of the plug speed, both plug edges within 1 dp of the analytic
/// ones. Before the yield part of the stress entered as a stress tensor (it was in the pair
/// viscosity) this gave 5.9% and 2.5 dp (docs/validation.md section 12); full resolution runs
/// in `boomsph validate channel`.
#[test]
fn bingham_channel_holds_its_plug() {
    let c = common::builtin("channel", &["dp=5e-5"]);
    let dir = common::run_dir("channel_bingham_20");
    let k = boomsph::validate::channel(&c, &dir, "bingham").unwrap();
    assert!(
        k.l2 < 0.03 * k.peak,
        "L2 {:.3e} m/s, peak {:.3e} m/s",
        k.l2,
        k.peak
    );
    let ((lo, hi), (elo, ehi)) = k.plug.expect("a plug");
    let off = (lo - elo).abs().max((hi - ehi).abs()) / k.dp;
    assert!(
        off <= 1.0,
        "plug {lo:.4e}..{hi:.4e} m, analytic {elo:.4e}..{ehi:.4e} m: {off:.2} dp"
    );
    assert!(k.drift < 0.01, "not steady, drift {}", k.drift);
}

/// The analytic Herschel-Bulkley channel profile: Newtonian parabola, the power-law peak, and a
/// Bingham plug of the right width.
#[test]
fn channel_profile_limits() {
    use boomsph::validate::hb_channel_exact as u;
    let (l, f, rho) = (1e-3, 1e-4, 1000.0);
    // Newtonian: F z (L - z) / (2 nu).
    let nu = 1e-6;
    let z = 0.3e-3;
    assert!((u(z, l, f, rho, rho * nu, 1.0, 0.0) - f * z * (l - z) / (2.0 * nu)).abs() < 1e-15);
    // Power law: peak n/(n+1) (rho F / K)^(1/n) a^(1+1/n).
    let (k, n) = (2e-4, 0.5);
    let peak = n / (n + 1.0) * (rho * f / k).powf(1.0 / n) * (0.5 * l).powf(1.0 + 1.0 / n);
    assert!((u(0.5 * l, l, f, rho, k, n, 0.0) - peak).abs() < 1e-12 * peak);
    // Bingham: flat for |z - L/2| < tau_y/(rho F).
    let tau_y = rho * f * 0.25 * l;
    let plug = u(0.5 * l, l, f, rho, 1e-3, 1.0, tau_y);
    assert!((u(0.3 * l, l, f, rho, 1e-3, 1.0, tau_y) - plug).abs() < 1e-15);
    assert!(u(0.2 * l, l, f, rho, 1e-3, 1.0, tau_y) < plug);
    assert_eq!(u(0.0, l, f, rho, 1e-3, 1.0, tau_y), 0.0);
}

/// The paper's fluids need no definition; keys given for one override only themselves.
#[test]
fn library_fluids_and_overrides() {
    let c = common::builtin(
        "still-water",
        &[
            "geometry.fluid.0.fluid=heavy-oil",
            "fluids.heavy-oil.tau_y=2.0",
        ],
    );
    let h = &c.fluids["heavy-oil"];
    assert_eq!((h.rho0, h.nu, h.tau_y, h.n), (950.0, 3.0e-2, 2.0, 1.0));
    assert!(h.is_hbp());
    assert!(c.fluids.contains_key("water"), "the walls' fluid");
    assert!(
        !c.fluids.contains_key("light-oil"),
        "unused library fluids stay out"
    );
    let l = &common::builtin("oil-layer", &[]).fluids["light-oil"];
    assert_eq!((l.rho0, l.nu), (850.0, 3.32e-6));
    assert!(!l.is_hbp());
    // The written case reads back identically.
    let text = boomsph::case::to_toml(&c);
    let back = boomsph::case::load(
        &boomsph::case::Source {
            label: "t".into(),
            text,
        },
        &[],
    )
    .unwrap();
    assert_eq!(back, c);
}

/// Validation 2 at CI resolution (dp = 0.02 m, 10 particles over the depth; the docs also run
/// H/15 and H/20). Reference: Benjamin (1968), Fr = U / sqrt(g' H) = 0.5 for each front of a
/// full-depth lock exchange in the inviscid limit; accepted 0.42 to 0.55 (the range). U is fitted between 1 and 3 lock
/// depths of travel. With coefh 1.0 or 1.2 the floor current runs at Fr 0.22 and 0.33 at
/// dp = H/15 (docs/validation.md section 11), so the check does discriminate.
#[test]
fn lock_exchange_fronts_run_at_benjamins_speed() {
    let c = common::builtin("lock-exchange", &["dp=0.02"]);
    let dir = common::run_dir("lock_exchange");
    let summary = common::run_case(&c, &dir, 2, false);
    assert_eq!(summary["status"], "finished");
    let fronts = boomsph::validate::lock_exchange(&dir).unwrap();
    assert_eq!(fronts.len(), 2);
    for f in &fronts {
        assert!(f.samples >= 20, "{}: {} rows", f.name, f.samples);
        assert!(
            (0.42..=0.55).contains(&f.froude),
            "{} front: U = {:.4} m/s, Fr = {:.3}",
            f.name,
            f.speed,
            f.froude
        );
    }
    // Mass exactly; volume (sum m/rho) within the weak compressibility c0 = 10 sqrt(g H)
    // allows, g H / c0^2 = 1% (0.25% and 0.5% are seen).
    for name in ["water", "lighter"] {
        let ph = &summary["phases"][name];
        assert!(
            ph["mass_change_rel"].as_f64().unwrap().abs() < 1e-12,
            "{name}"
        );
        assert!(
            ph["volume_change_rel"].as_f64().unwrap().abs() < 1e-2,
            "{name}"
        );
    }
    assert!(dir.join("lock_exchange.png").exists());
}
