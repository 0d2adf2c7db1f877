//! Helpers shared by the integration tests.
#![allow(dead_code)]

use boomsph::case::{self, Case};
use boomsph::run::{run, RunOptions};
use std::path::{Path, PathBuf};

/// A built-in case with overrides.
pub fn builtin(name: &str, sets: &[&str]) -> Case {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    case::load(&case::source(name).unwrap(), &sets).unwrap()
}

/// A fresh folder under the target directory for one test's run.
pub fn run_dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs a case quietly into `dir` with `threads` worker threads.
pub fn run_case(c: &Case, dir: &Path, threads: usize, resume: bool) -> serde_json::Value {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    let opts = RunOptions::new(dir.to_path_buf(), true, resume);
    pool.install(|| run(c, &opts)).unwrap().summary
}

/// The shared reference data folder beside the repository.
pub fn data_dir() -> PathBuf {
    boomsph::validate::data_dir(None).expect("shared/data beside the repository")
}

/// Runs the `boomsph` program in `dir`: (exit code, stdout and stderr together).
pub fn boomsph_in(args: &[&str], dir: &Path) -> (i32, String) {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_boomsph"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.code().unwrap_or(-1), text)
}
