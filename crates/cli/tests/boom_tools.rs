//! `render`, `report` and `sweep` on short boom runs: the files a user gets, with the colours,
//! rows and values they should hold, and a sweep that resumes instead of running again.

mod common;

use std::path::Path;

fn boomsph(args: &[&str], dir: &Path) -> String {
    let (code, text) = common::boomsph_in(args, dir);
    assert_eq!(code, 0, "boomsph {args:?} failed:\n{text}");
    text
}

/// `check --picture` draws a case as it is set up, without running it: a custom skirt in the
/// boom's window, the float and skirt in the boom's colour on the water.
#[test]
fn check_draws_the_set_up() {
    let dir = common::run_dir("boom_tools_picture");
    std::fs::create_dir_all(&dir).unwrap();
    let out = boomsph(
        &[
            "check",
            "boom-short",
            "--set",
            "boom.type=custom",
            "--set",
            "boom.skirt=[{ kind = \"line\", length = 0.4, angle = 0 }, { kind = \"arc\", radius = 0.3, angle = 30 }]",
            "--picture",
            "p.png",
        ],
        &dir,
    );
    assert!(out.contains("picture of the set-up in p.png"), "{out}");
    let img = image::open(dir.join("p.png")).unwrap().to_rgb8();
    assert_eq!(img.width(), 1200);
    let count = |c: [u8; 3]| img.pixels().filter(|p| p.0 == c).count();
    assert!(count([220, 40, 40]) > 1000, "boom");
    assert!(count([120, 170, 230]) > 10000, "water");
    assert!(count([90, 50, 10]) > 100, "oil");
}

#[test]
fn render_and_report_a_boom_run() {
    let dir = common::run_dir("boom_tools");
    std::fs::create_dir_all(&dir).unwrap();
    boomsph(
        &[
            "run",
            "boom-short",
            "--quiet",
            "--out",
            "run",
            "--set",
            "time.end=0.3",
            // A short tow ramp, so that the report's water ahead over the tow has a row.
            "--set",
            "boom.ramp=0.1",
            // Two gauges for the report: an elevation gauge whose name holds a dot, and a point
            // in the air above the water, which records nothing.
            "--set",
            "gauges.0={ kind = \"elevation\", name = \"eta_1.5m\", x = 1.5 }",
            "--set",
            "gauges.1={ kind = \"point\", name = \"air\", at = [1.5, 2.45] }",
            "--threads",
            "2",
        ],
        &dir,
    );
    let run = dir.join("run");
    boomsph(
        &["render", "run", "--window", "boom", "--width", "400"],
        &dir,
    );
    let frames = run.join("render-boom");
    let pngs = std::fs::read_dir(&frames)
        .unwrap()
        .filter(|e| {
            e.as_ref()
                .unwrap()
                .path()
                .extension()
                .is_some_and(|x| x == "png")
        })
        .count();
    assert_eq!(pngs, 4, "one PNG per output (t = 0, 0.1, 0.2, 0.3 s)");
    let gif = std::fs::read(frames.join("animation.gif")).unwrap();
    assert!(gif.starts_with(b"GIF89a") && gif.len() > 1000);
    // The first frame shows water, oil and the boom in their colours.
    let img = image::open(frames.join("frame_0000.png"))
        .unwrap()
        .to_rgb8();
    let has = |c: [u8; 3]| img.pixels().any(|p| p.0 == c);
    assert!(has([120, 170, 230]), "water");
    assert!(has([90, 50, 10]), "oil");
    assert!(has([220, 40, 40]), "boom");
    let md = boomsph(&["report", "run"], &dir);
    assert!(
        md.contains("retention length at the end")
            && md.contains("- heave over the same window: ")
            && md.contains(" m peak to peak"),
        "{md}"
    );
    // The water ahead of the boom, a share of the tow speed in each window and band, "-" where
    // no water lies (the short tank ends within 4 m of the float).
    let ahead = md
        .lines()
        .find(|l| l.starts_with("| 0-0.1 m |"))
        .unwrap_or_else(|| panic!("{md}"));
    assert!(md.contains("## Water ahead of the boom"), "{md}");
    assert_eq!(ahead.matches('%').count(), 2, "{ahead}");
    assert!(ahead.ends_with(" - |"), "{ahead}");
    // Over the tow: one row, the files after the 0.1 s ramp (written a hair after 0.1, 0.2 and
    // 0.3 s) all in the first 2 s.
    assert!(md.contains("Over the tow, after its ramp"), "{md}");
    let row = md
        .lines()
        .find(|l| l.starts_with("| 0.1-2.0 s |"))
        .unwrap_or_else(|| panic!("{md}"));
    assert_eq!(row.matches('%').count(), 2, "{row}");
    for f in [
        "retention_length.png",
        "gap.png",
        "escaped.png",
        "heave.png",
        "tow_force.png",
        "gauges_elevation.png",
    ] {
        assert!(run.join("report").join(f).exists(), "{f}");
    }
    // The point in the air has no pressure or velocity to plot.
    assert!(
        !md.contains("gauges_pressure") && !md.contains("gauges_velocity"),
        "{md}"
    );
    // A run still going has no summary.json yet: it is reported to its last output, with the
    // same retention length as the finished run's (both from oil.csv's last row).
    let finished = md
        .lines()
        .find(|l| l.starts_with("- retention length at the end"))
        .unwrap()
        .to_string();
    std::fs::remove_file(run.join("summary.json")).unwrap();
    let md = boomsph(&["report", "run"], &dir);
    assert!(md.contains("Status: not finished"), "{md}");
    assert!(md.contains(&finished), "{md}");
    // And a sweep folder whose runs have none is reported run by run.
    std::fs::create_dir_all(dir.join("sweep")).unwrap();
    let _ = std::fs::remove_dir_all(dir.join("sweep").join("run"));
    std::fs::rename(&run, dir.join("sweep").join("run")).unwrap();
    let md = boomsph(&["report", "sweep"], &dir);
    assert!(md.contains("not finished"), "{md}");
}

#[test]
fn sweep_runs_the_matrix_once_and_tabulates_it() {
    let dir = common::run_dir("boom_sweep");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("s.toml"),
        "name = \"t\"\ncase = \"boom-short\"\nbooms = [\"A\", \"C\"]\nwaves = [false]\nset = [\"time.end=0.2\", \"boom.ramp=0.1\", \"slick.thickness=0.02\"]\n\
         reference = [{ boom = \"C\", oil = \"heavy-oil\", speed = 0.3, waves = false, retention_length = 0.5 }]\n",
    )
    .unwrap();
    let out = boomsph(
        &[
            "sweep",
            "s.toml",
            "--out",
            "sw",
            "--jobs",
            "2",
            "--threads",
            "2",
        ],
        &dir,
    );
    assert!(out.contains("| heavy-oil |"), "{out}");
    let csv = std::fs::read_to_string(dir.join("sw/results.csv")).unwrap();
    let rows: Vec<&str> = csv.lines().skip(1).collect();
    assert_eq!(rows.len(), 2, "{csv}");
    // C's row carries the reference and the relative difference.
    let c = rows
        .iter()
        .find(|r| r.starts_with("C-heavy-oil-0.30-calm"))
        .unwrap();
    let cols: Vec<&str> = c.split(',').collect();
    let ours: f64 = cols[8].parse().unwrap();
    let diff: f64 = cols[15].parse().unwrap();
    assert!(
        cols[6] == "finished" && (diff - (ours / 0.5 - 1.0)).abs() < 1e-3,
        "{c}"
    );
    // The boom's heave and tow force after the ramp (0.1-0.2 s): the boom is pulled forward
    // through the water, so the tow line pulls toward the front; the lowest heave is at most
    // the mean; C's bent skirt gives a load-model heave, A's vertical one none.
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let num = |r: &str, name: &str| -> f64 {
        let k = header.iter().position(|h| *h == name).expect(name);
        r.split(',').nth(k).unwrap().parse().unwrap()
    };
    let a = rows
        .iter()
        .find(|r| r.starts_with("A-heavy-oil-0.30-calm"))
        .unwrap();
    for r in [a, c] {
        assert!(
            num(r, "heave_lowest_m") <= num(r, "heave_mean_m")
                && num(r, "tow_force_mean_N_per_m") > 0.0
                && num(r, "heave_range_m") >= 0.0
                && num(r, "freeboard_lowest_m") > 0.0,
            "{r}"
        );
    }
    assert!(
        num(c, "skirt_load_heave_m") < 0.0 && num(a, "skirt_load_heave_m") == 0.0,
        "{c}\n{a}"
    );
    // A 0.02 m slick set at dp = 0.05 m is one row of particles: the run holds more oil than
    // set, and the reference is carried to that volume as (V / V_set)^(2/3).
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.join("sw/C-heavy-oil-0.30-calm/summary.json")).unwrap(),
    )
    .unwrap();
    let v = summary["phases"]["heavy-oil"]["initial_volume_m2"]
        .as_f64()
        .unwrap();
    let scaled = 0.5 * (v / 0.02_f64).powf(2.0 / 3.0);
    assert!(
        v > 0.02
            && (num(c, "oil_volume_m2_per_m") - v).abs() < 1e-4
            && (num(c, "reference_volume_scaled_m") - scaled).abs() < 2e-3,
        "{c}"
    );
    assert!(
        (num(c, "retention_difference_volume_scaled_rel")
            - (ours / num(c, "reference_volume_scaled_m") - 1.0))
            .abs()
            < 2e-3,
        "{c}"
    );
    // Pitch is locked by default: mean and largest pitch 0, and no pitch table in table.md.
    assert!(
        csv.lines()
            .next()
            .unwrap()
            .ends_with(",pitch_mean_deg,pitch_largest_deg,build"),
        "{csv}"
    );
    for r in [a, c] {
        assert!(
            num(r, "pitch_mean_deg") == 0.0 && num(r, "pitch_largest_deg") == 0.0,
            "{r}"
        );
        // The build that made the run, last.
        assert!(r.ends_with(&format!(",{}", boomsph::BUILD)), "{r}");
    }
    let md = std::fs::read_to_string(dir.join("sw/table.md")).unwrap();
    assert!(
        md.contains("Tow force from the end of the tow ramp")
            && md.contains("carried to the oil our particles hold")
            && !md.contains("Boom pitch")
            // The lowest freeboard, A's and C's as results.csv has them.
            && md.contains(&format!(
                "Lowest freeboard at the float's front face over the run (m; negative: the water or oil against the float stood over its top; empty for runs made before oil.csv had it: docs/boom.md, Metrics):\n\n| oil | A | C |\n| --- | --- | --- |\n| heavy-oil | {:.3} | {:.3} |",
                num(a, "freeboard_lowest_m"),
                num(c, "freeboard_lowest_m")
            ))
            // A and C's 0.2 s runs differ by far less than dp: the claim is left open.
            && md.contains("every improved skirt > A (heavy-oil, 0.30 m/s): at the end A 0.954 m vs C 0.954: not resolved")
            // and judged again by the late means, on the same line.
            && md.contains("not resolved (within dp = 0.05 m); late means "),
        "{md}"
    );
    // The booms compared in figures, one pair per oil, linked from table.md.
    for f in [
        "retention-heavy-oil-0.30-calm.png",
        "escaped-heavy-oil-0.30-calm.png",
    ] {
        assert!(dir.join("sw/figures").join(f).exists(), "{f}");
        assert!(md.contains(&format!("(figures/{f})")), "{md}");
    }
    // `report` on the sweep's folder reports each run.
    let rep = boomsph(&["report", "sw"], &dir);
    assert!(rep.contains("2 runs reported"), "{rep}");
    assert!(dir.join("sw/A-heavy-oil-0.30-calm/report.md").exists());
    // Again: nothing is run a second time.
    let again = boomsph(&["sweep", "s.toml", "--out", "sw"], &dir);
    assert_eq!(again.matches("finished before, kept").count(), 2, "{again}");
    // A run made by another build is kept, and both the log and table.md say so.
    let sj = dir.join("sw/C-heavy-oil-0.30-calm/summary.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sj).unwrap()).unwrap();
    v["builds"] = serde_json::json!(["0123456789ab"]);
    std::fs::write(&sj, v.to_string()).unwrap();
    let again = boomsph(&["sweep", "s.toml", "--out", "sw"], &dir);
    assert!(
        again.contains("C-heavy-oil-0.30-calm: finished before by build 0123456789ab")
            && again.matches("finished before, kept").count() == 1,
        "{again}"
    );
    let md = std::fs::read_to_string(dir.join("sw/table.md")).unwrap();
    assert!(md.contains("C-heavy-oil-0.30-calm (0123456789ab)"), "{md}");
    // A run that did not finish shows how far it got in table.md, not its metrics.
    let sj = dir.join("sw/A-heavy-oil-0.30-calm/summary.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sj).unwrap()).unwrap();
    v["status"] = "interrupted".into();
    std::fs::write(&sj, v.to_string()).unwrap();
    boomsph(&["sweep", "s.toml", "--out", "sw", "--existing"], &dir);
    let md = std::fs::read_to_string(dir.join("sw/table.md")).unwrap();
    assert!(md.contains("| heavy-oil | interrupted at 0.2 s |"), "{md}");
    // One still going (no summary.json yet) is "unfinished", to the time of its last oil row.
    let kept = std::fs::read_to_string(&sj).unwrap();
    std::fs::remove_file(&sj).unwrap();
    boomsph(&["sweep", "s.toml", "--out", "sw", "--existing"], &dir);
    let md = std::fs::read_to_string(dir.join("sw/table.md")).unwrap();
    assert!(md.contains("| heavy-oil | unfinished at 0.2 s |"), "{md}");
    std::fs::write(&sj, kept).unwrap();
    boomsph(&["sweep", "s.toml", "--out", "sw", "--existing"], &dir);
    // `compare`: the same sweep as if at a coarser dp, side by side with verdicts.
    let coarse = dir.join("sw-coarse");
    std::fs::create_dir_all(&coarse).unwrap();
    let csv = std::fs::read_to_string(dir.join("sw/results.csv")).unwrap();
    std::fs::write(coarse.join("results.csv"), csv.replace(",0.05,", ",0.1,")).unwrap();
    let cmp = boomsph(
        &[
            "compare",
            "sw",
            "sw-coarse",
            "--out",
            "cmp.md",
            "--figure",
            "conv.png",
        ],
        &dir,
    );
    assert!(dir.join("conv-heavy-oil-0.30-calm.png").exists(), "{cmp}");
    let c_line = cmp
        .lines()
        .find(|l| l.starts_with("| C-heavy-oil-0.30-calm |"))
        .unwrap_or_else(|| panic!("{cmp}"));
    assert!(
        cmp.contains("| run | reference | dp = 0.1 m | dp = 0.05 m |")
            && c_line.contains("converged (+0.000 m < dp = 0.1 m) | converged (both hold) |")
            && cmp.contains("| A-heavy-oil-0.30-calm |")
            && cmp.contains("- (finished at 0 resolutions; 0.1 m interrupted, 0.05 m interrupted)")
            && std::fs::read_to_string(dir.join("cmp.md")).unwrap()
                == cmp.split("written to").next().unwrap(),
        "{cmp}"
    );
    // A folder that is not a sweep's, and a single folder, are refused.
    let (code, bad) = common::boomsph_in(&["compare", "sw", "sw/figures"], &dir);
    assert!(
        code == 1 && bad.contains("sw/figures/results.csv") && bad.contains("--existing"),
        "{bad}"
    );
    let (code, one) = common::boomsph_in(&["compare", "sw"], &dir);
    assert!(code == 2, "{one}");
}

/// A boom run stopped and resumed writes the same oil.csv and slick.csv as one run straight
/// through (the rows after the checkpoint are dropped and written again).
#[test]
fn resumed_boom_run_writes_the_same_oil_rows() {
    let dir = common::run_dir("boom_resume");
    std::fs::create_dir_all(&dir).unwrap();
    let run = |out: &str, end: &str, resume: bool| {
        let mut a = vec![
            "run",
            "boom-short",
            "--quiet",
            "--out",
            out,
            "--threads",
            "2",
        ];
        a.extend(["--set", end]);
        if resume {
            a.push("--resume");
        }
        boomsph(&a, &dir);
    };
    run("straight", "time.end=0.4", false);
    run("parts", "time.end=0.2", false);
    // A row written after the checkpoint by a crashed run is dropped on resume.
    let oil = dir.join("parts/oil.csv");
    let mut text = std::fs::read_to_string(&oil).unwrap();
    text.push_str("9.9,99,0,0,0,0,0,0,0,0,0,0,0,0,0,0\n");
    std::fs::write(&oil, text).unwrap();
    run("parts", "time.end=0.4", true);
    for f in ["oil.csv", "slick.csv"] {
        let a = std::fs::read_to_string(dir.join("straight").join(f)).unwrap();
        let b = std::fs::read_to_string(dir.join("parts").join(f)).unwrap();
        assert_eq!(a, b, "{f}");
    }
}

/// Ctrl-C while a run settles (before its first output) stops it there, with a message that
/// says nothing can be resumed, instead of running the settling to its end first (1 s of
/// physics: minutes at the paper's resolution).
#[test]
fn an_interrupt_stops_the_settling() {
    use std::sync::atomic::AtomicBool;
    use std::sync::Arc;
    let c = common::builtin("boom-short", &["time.settle=0.5", "time.end=0.2"]);
    let dir = common::run_dir("boom_settle_interrupt");
    let mut opts = boomsph::run::RunOptions::new(dir.clone(), true, false);
    opts.interrupt = Some(Arc::new(AtomicBool::new(true)));
    // The flag is set before the first step: the settling returns at once, and only it
    // gives this message.
    let e = boomsph::run::run(&c, &opts).unwrap_err().to_string();
    assert!(e.contains("interrupted while settling"), "{e}");
    assert!(!dir.join("checkpoint/state.bin").exists());
}
