//! Records which source the program is built from, so that every run folder can say so
//! (`summary.json`'s `build`, `boomsph --version`): the git commit, with `+modified` when the
//! tracked files differ from it, or `unknown` outside a git checkout or without git.

use std::path::Path;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    // Run again when the commit, the index or any source, case or manifest changes.
    if let Some(dir) = git(&["rev-parse", "--absolute-git-dir"]) {
        for f in ["HEAD", "index", "refs", "packed-refs"] {
            let p = Path::new(&dir).join(f);
            if p.exists() {
                println!("cargo:rerun-if-changed={}", p.display());
            }
        }
    }
    for d in ["crates", "cases", "Cargo.toml", "Cargo.lock"] {
        let p = root.join(d);
        if p.exists() {
            println!("cargo:rerun-if-changed={}", p.display());
        }
    }
    let build = match git(&["rev-parse", "--short=12", "HEAD"]) {
        Some(commit) if !commit.is_empty() => {
            let modified = git(&[
                "--no-optional-locks",
                "status",
                "--porcelain",
                "--untracked-files=no",
            ])
            .is_some_and(|s| !s.is_empty());
            if modified {
                format!("{commit}+modified")
            } else {
                commit
            }
        }
        _ => "unknown".to_string(),
    };
    println!("cargo:rustc-env=BOOMSPH_BUILD={build}");
}
