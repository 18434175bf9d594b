//! Helpers shared by the integration tests.
#![allow(dead_code)]

use cutfold::build::{build, Built};
use cutfold::input::{load, Source};

/// Builds the reference oscillator with overrides.
pub fn reference(sets: &[&str]) -> Built {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let design = load(&Source::reference(), &sets).expect("reference loads");
    build(&design).expect("reference builds")
}

/// Builds a template file with overrides.
pub fn template(path: &str, sets: &[&str]) -> Built {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let src = Source::from_file(path).expect("template readable");
    let design = load(&src, &sets).unwrap_or_else(|e| panic!("{path}: {e}"));
    build(&design).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Every template in templates/, sorted.
pub fn templates() -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/templates"))
        .expect("templates folder")
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .map(|p| p.display().to_string())
        .collect();
    v.sort();
    v
}

/// Whether an optional third-party reader is installed. When the CI
/// variable `require_env` is set it must be (the test fails otherwise);
/// without it a missing reader skips the check with one line on the
/// terminal, `skipped: ... not installed`, printed past the test harness's
/// output capture so that it shows in a passing run (once per reader and
/// test binary).
pub fn optional_reader(have: bool, require_env: &str, what: &str) -> bool {
    use std::io::Write as _;
    static SAID: std::sync::Mutex<Vec<String>> = std::sync::Mutex::new(Vec::new());
    if !have {
        assert!(
            std::env::var_os(require_env).is_none(),
            "{require_env} is set but {what} is not installed"
        );
        let mut said = SAID.lock().unwrap_or_else(|e| e.into_inner());
        if !said.iter().any(|s| s == what) {
            said.push(what.to_string());
            // Not eprintln!: the harness captures that.
            let _ = writeln!(
                std::io::stderr(),
                "skipped: {what} not installed (its checks do not run; .ci/run installs it and sets {require_env})"
            );
        }
    }
    have
}

/// Whether python3 can import `module` (quietly: no traceback when it
/// cannot).
pub fn python_has(module: &str) -> bool {
    std::process::Command::new("python3")
        .args(["-c", &format!("import {module}")])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}
