//! Results are bitwise identical for 1 and 2 threads, and a stopped run resumed with --resume ends
//! in exactly the state of an uninterrupted run.

mod common;

fn coarse_dam_break(end: f64, walls: &str) -> boomsph::case::Case {
    common::builtin(
        "dam-break",
        &[
            "dp=0.0125",
            &format!("time.end={end}"),
            "time.output=0.01",
            &format!("physics.walls={walls}"),
        ],
    )
}

#[test]
fn one_and_two_threads_agree_bit_for_bit() {
    for walls in ["dbc", "mdbc"] {
        threads_agree(&coarse_dam_break(0.05, walls), walls);
    }
}

/// With particle shifting (physics.shifting = "fickian") too; and the shift acts: after 0.05 s of
/// the dam break the particles end elsewhere than without it (0.20 dp at most when this was
/// written, the shift and the different paths it leads to), within a spacing.
#[test]
fn shifting_runs_agree_bit_for_bit_and_shift_a_little() {
    moved_a_little("physics.shifting=fickian", "shifting");
}

/// With XSPH (physics.xsph = 0.5) too; and it acts, within a spacing, as the shift does.
#[test]
fn xsph_runs_agree_bit_for_bit_and_move_a_little() {
    moved_a_little("physics.xsph=0.5", "xsph");
}

/// The dam break with `setting` runs the same on one and two threads, and after 0.05 s its
/// fluid particles lie elsewhere than without it, by more than 1e-6 dp and less than dp.
fn moved_a_little(setting: &str, label: &str) {
    let mut sets = vec![
        "dp=0.0125",
        "time.end=0.05",
        "time.output=0.01",
        "physics.walls=mdbc",
    ];
    let plain = common::builtin("dam-break", &sets);
    sets.push(setting);
    let c = common::builtin("dam-break", &sets);
    threads_agree(&c, label);
    let d = common::run_dir(&format!("{label}_plain"));
    common::run_case(&plain, &d, 2, false);
    let a = boomsph::output::read_vtp(&d.join("parts/part_0005.vtp")).unwrap();
    let moved =
        std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("threads_1_{label}"));
    let b = boomsph::output::read_vtp(&moved.join("parts/part_0005.vtp")).unwrap();
    let pos = |f: &boomsph::output::Frame| {
        let mut v: Vec<(u32, [f32; 2])> =
            f.id.iter()
                .zip(&f.pos)
                .zip(&f.kind)
                .filter(|(_, k)| **k == 0)
                .map(|((i, p), _)| (*i, *p))
                .collect();
        v.sort_by_key(|(i, _)| *i);
        v
    };
    let (pa, pb) = (pos(&a), pos(&b));
    assert_eq!(pa.len(), pb.len());
    let largest = pa
        .iter()
        .zip(&pb)
        .map(|((i, p), (j, q))| {
            assert_eq!(i, j);
            ((p[0] - q[0]).hypot(p[1] - q[1])) as f64
        })
        .fold(0.0, f64::max);
    assert!(
        largest > 1e-6 * plain.dp,
        "{setting} did nothing: {largest} m"
    );
    assert!(largest < plain.dp, "{setting} moved a particle {largest} m");
}

/// The periodic grid (Poiseuille, mDBC no-slip) too.
#[test]
fn periodic_runs_agree_bit_for_bit() {
    let c = common::builtin("poiseuille", &["time.end=0.02", "time.output=0.005"]);
    threads_agree(&c, "periodic");
}

/// Two liquids, one of them HBP (shear-thickening with a yield stress: a pair viscosity and a
/// yield stress that follow the shear, both carried between steps).
fn coarse_two_phase(end: f64) -> boomsph::case::Case {
    common::builtin(
        "lock-exchange",
        &[
            "dp=0.02",
            &format!("time.end={end}"),
            "time.output=0.01",
            "fluids.lighter.tau_y=0.05",
            "fluids.lighter.m=20",
            "fluids.lighter.n=1.2",
        ],
    )
}

#[test]
fn two_phase_hbp_runs_agree_bit_for_bit() {
    threads_agree(&coarse_two_phase(0.12), "two_phase");
}

#[test]
fn two_phase_hbp_resume_continues_bit_for_bit() {
    let d_full = common::run_dir("resume_full_two_phase");
    common::run_case(&coarse_two_phase(0.06), &d_full, 2, false);
    let d = common::run_dir("resume_split_two_phase");
    common::run_case(&coarse_two_phase(0.03), &d, 2, false);
    let resumed = common::run_case(&coarse_two_phase(0.06), &d, 2, true);
    assert_eq!(resumed["status"], "finished");
    let (a, _) = boomsph::checkpoint::load(&d_full.join("checkpoint")).unwrap();
    let (b, _) = boomsph::checkpoint::load(&d.join("checkpoint")).unwrap();
    // The viscosities really vary (the HBP phase is sheared), and they are restored exactly.
    let p = &a.particles;
    let (lo, hi) = p
        .fluid_range()
        .map(|i| p.nu[i])
        .fold((f64::INFINITY, 0.0f64), |(l, h), v| (l.min(v), h.max(v)));
    assert!(hi > 2.0 * lo, "viscosities {lo:.3e}..{hi:.3e}");
    assert_eq!(
        a, b,
        "resumed two-phase state differs from the uninterrupted run"
    );
}

/// A floating body (free in x, z and rotation) and a driven paddle: the body's state is summed
/// from its particles in cell order, so it too is independent of the thread count, and it is
/// saved in the checkpoint.
fn coarse_bodies(end: f64) -> boomsph::case::Case {
    common::builtin(
        "floating-box",
        &[
            "dp=0.025",
            &format!("time.end={end}"),
            "time.output=0.03",
            "time.gauges=0.01",
        ],
    )
}

#[test]
fn floating_body_runs_agree_bit_for_bit() {
    threads_agree(&coarse_bodies(0.15), "bodies");
}

#[test]
fn floating_body_resume_continues_bit_for_bit() {
    let d_full = common::run_dir("resume_full_bodies");
    common::run_case(&coarse_bodies(0.2), &d_full, 2, false);
    let d = common::run_dir("resume_split_bodies");
    common::run_case(&coarse_bodies(0.1), &d, 2, false);
    let resumed = common::run_case(&coarse_bodies(0.2), &d, 2, true);
    assert_eq!(resumed["status"], "finished");
    let (a, _) = boomsph::checkpoint::load(&d_full.join("checkpoint")).unwrap();
    let (b, _) = boomsph::checkpoint::load(&d.join("checkpoint")).unwrap();
    assert!(a.bodies[0].vel.y.abs() > 1e-3, "the box is moving");
    assert_eq!(
        a, b,
        "resumed state with a body differs from the uninterrupted run"
    );
    // bodies.csv holds one row per gauge time, none lost or doubled by the resume.
    let full = std::fs::read_to_string(d_full.join("bodies.csv")).unwrap();
    let split = std::fs::read_to_string(d.join("bodies.csv")).unwrap();
    assert_eq!(full, split);
}

fn threads_agree(c: &boomsph::case::Case, label: &str) {
    let d1 = common::run_dir(&format!("threads_1_{label}"));
    let d2 = common::run_dir(&format!("threads_2_{label}"));
    common::run_case(c, &d1, 1, false);
    common::run_case(c, &d2, 2, false);
    let a = std::fs::read(d1.join("checkpoint/state.bin")).unwrap();
    let b = std::fs::read(d2.join("checkpoint/state.bin")).unwrap();
    // The checkpoint also stores wall time; compare the solver state after the metadata.
    let (sa, _) = boomsph::checkpoint::from_bytes(&a).unwrap();
    let (sb, _) = boomsph::checkpoint::from_bytes(&b).unwrap();
    assert!(sa.step > 100, "{label}");
    assert_eq!(sa, sb, "{label}");
    assert_eq!(
        std::fs::read(d1.join("parts/part_0004.vtp")).unwrap(),
        std::fs::read(d2.join("parts/part_0004.vtp")).unwrap(),
        "{label}"
    );
    assert_eq!(
        std::fs::read(d1.join("forces.csv")).unwrap(),
        std::fs::read(d2.join("forces.csv")).unwrap(),
        "{label}"
    );
    assert_eq!(
        std::fs::read(d1.join("bodies.csv")).ok(),
        std::fs::read(d2.join("bodies.csv")).ok(),
        "{label}"
    );
}

#[test]
fn resume_continues_bit_for_bit() {
    let full = coarse_dam_break(0.06, "mdbc");
    let d_full = common::run_dir("resume_full");
    common::run_case(&full, &d_full, 2, false);

    // Stop at 0.03 s (as after a crash or Ctrl-C at an output time), then resume to 0.06 s.
    let d = common::run_dir("resume_split");
    let first = common::run_case(&coarse_dam_break(0.03, "mdbc"), &d, 2, false);
    assert_eq!(first["build"], boomsph::BUILD);
    assert_eq!(first["builds"], serde_json::json!([boomsph::BUILD]));
    // As if another build had written the checkpoint: the resumed run says it mixes the two.
    let (state, mut meta) = boomsph::checkpoint::load(&d.join("checkpoint")).unwrap();
    assert_eq!(meta.builds, [boomsph::BUILD]);
    meta.builds = vec!["0123456789ab".into()];
    std::fs::write(
        d.join("checkpoint/state.bin"),
        boomsph::checkpoint::to_bytes(&state, &meta),
    )
    .unwrap();
    let resumed = common::run_case(&full, &d, 2, true);
    assert_eq!(resumed["status"], "finished");
    assert_eq!(
        resumed["builds"],
        serde_json::json!(["0123456789ab", boomsph::BUILD])
    );

    let (a, ma) = boomsph::checkpoint::load(&d_full.join("checkpoint")).unwrap();
    let (b, mb) = boomsph::checkpoint::load(&d.join("checkpoint")).unwrap();
    assert_eq!(a, b, "resumed state differs from the uninterrupted run");
    assert_eq!(ma.frames, mb.frames);
    for f in ["gauges.csv", "forces.csv"] {
        assert_eq!(
            std::fs::read_to_string(d_full.join(f)).unwrap(),
            std::fs::read_to_string(d.join(f)).unwrap(),
            "{f}"
        );
    }
    let last = ma.frames.last().unwrap().1.clone();
    assert_eq!(
        std::fs::read(d_full.join(&last)).unwrap(),
        std::fs::read(d.join(&last)).unwrap()
    );
}

/// A body that takes its mass from settling (`settled_mass`; the box held 0.05 m above its
/// draft for 0.1 s, so that its settled mass is about half its own) keeps that mass in the
/// checkpoint: the resumed run does not settle again, and with the case's mass it would fall
/// and end elsewhere.
#[test]
fn settled_mass_survives_a_resume() {
    let settled = |end: f64| {
        let mut c = coarse_bodies(end);
        c.time.settle = 0.1;
        c.bodies[0].settled_mass = true;
        c
    };
    let d_full = common::run_dir("resume_full_settled");
    common::run_case(&settled(0.2), &d_full, 2, false);
    let d = common::run_dir("resume_split_settled");
    common::run_case(&settled(0.1), &d, 2, false);
    let resumed = common::run_case(&settled(0.2), &d, 2, true);
    assert_eq!(resumed["status"], "finished");
    let box_ = &resumed["bodies"]["box"];
    assert_eq!(box_["mass_from"], "settling", "{box_}");
    let m = box_["mass_kg_per_m"].as_f64().unwrap();
    assert!(m > 5.0 && m < 25.0, "settled mass {m} kg/m (the case's 30)");
    let (a, _) = boomsph::checkpoint::load(&d_full.join("checkpoint")).unwrap();
    let (b, _) = boomsph::checkpoint::load(&d.join("checkpoint")).unwrap();
    assert_eq!(a, b, "resumed state differs from the uninterrupted run");
}
