//! Output folders under kill -9 and concurrent runs (a bounded version of
//! scripts/stress-writes.py, which runs 50 of each).

use cutfold::export::write::{is_temporary, verify_set};
use std::path::Path;
use std::process::{Child, Command, Stdio};

fn build(dir: &Path, current_a: &str) -> Child {
    Command::new(env!("CARGO_BIN_EXE_cutfold"))
        .args(["build", "-o"])
        .arg(dir)
        .args(["--set", &format!("supply.current_a={current_a}")])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

fn temporaries(dir: &Path) -> Vec<String> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| is_temporary(n))
        .collect()
}

#[test]
fn killed_runs_leave_no_temporaries_after_the_next_run_and_no_mixed_set() {
    let t = tempfile::tempdir().unwrap();
    let dir = t.path().join("out");
    assert!(build(&dir, "0.58").wait().unwrap().success());
    let mut rng = fastrand::Rng::with_seed(12);
    for k in 0..8 {
        let mut p = build(&dir, if k % 2 == 0 { "0.6" } else { "0.62" });
        std::thread::sleep(std::time::Duration::from_millis(rng.u64(0..350)));
        let _ = p.kill();
        let _ = p.wait();
        // Killed: either announced incomplete (no manifest) or complete.
        if let Err(e) = verify_set(&dir, "oscillator") {
            assert!(e.contains("manifest.json"), "kill {k}: {e}");
        }
        assert!(build(&dir, "0.6").wait().unwrap().success());
        assert_eq!(temporaries(&dir), Vec::<String>::new(), "after kill {k}");
        verify_set(&dir, "oscillator").unwrap_or_else(|e| panic!("after kill {k}: {e}"));
    }
}

#[test]
fn a_run_killed_in_the_middle_of_its_set_is_announced_incomplete_or_complete() {
    use std::io::BufRead;
    let t = tempfile::tempdir().unwrap();
    let dir = t.path().join("out");
    assert!(build(&dir, "0.58").wait().unwrap().success());
    for k in 0..4 {
        let mut p = Command::new(env!("CARGO_BIN_EXE_cutfold"))
            .args(["build", "-o"])
            .arg(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        // Killed right after its first file is in place ("wrote" lines go
        // to stderr).
        let mut first = String::new();
        std::io::BufReader::new(p.stderr.take().unwrap())
            .read_line(&mut first)
            .unwrap();
        assert!(first.starts_with("wrote "), "{first}");
        p.kill().unwrap();
        let _ = p.wait();
        // Mostly incomplete and announced so (no manifest); the rest of the
        // set takes milliseconds, so the run may also have finished.
        if let Err(e) = verify_set(&dir, "oscillator") {
            assert!(e.contains("manifest.json"), "kill {k}: {e}");
        }
        assert!(build(&dir, "0.6").wait().unwrap().success());
        assert!(temporaries(&dir).is_empty());
        verify_set(&dir, "oscillator").unwrap();
    }
}

#[test]
fn concurrent_builds_into_one_folder_never_mix_their_files() {
    let t = tempfile::tempdir().unwrap();
    let dir = t.path().join("out");
    for k in 0..8 {
        let (mut a, mut b) = (build(&dir, "0.58"), build(&dir, "0.62"));
        assert!(a.wait().unwrap().success() && b.wait().unwrap().success());
        let names = verify_set(&dir, "oscillator").unwrap_or_else(|e| panic!("pair {k}: {e}"));
        assert_eq!(names.len(), 10, "{names:?}");
        // The SVG's metadata is from the run that wrote the JSON.
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(dir.join("oscillator.json")).unwrap()).unwrap();
        let current = json["period"]["current_a"].as_f64().unwrap();
        let svg = std::fs::read_to_string(dir.join("oscillator.svg")).unwrap();
        assert!(
            svg.contains(&format!("\"current_a\":{current}")),
            "pair {k}: the SVG is not from the {current} A run"
        );
        assert!(temporaries(&dir).is_empty());
    }
}

#[test]
fn output_naming_a_file_is_an_input_error_and_writes_nothing() {
    let t = tempfile::tempdir().unwrap();
    let f = t.path().join("afile");
    std::fs::write(&f, b"keep").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_cutfold"))
        .args(["build", "-o"])
        .arg(&f)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("is a file, not a folder"), "{err}");
    assert_eq!(std::fs::read(&f).unwrap(), b"keep");
    assert_eq!(std::fs::read_dir(t.path()).unwrap().count(), 1);
}

#[test]
fn the_longest_names_are_written() {
    let t = tempfile::tempdir().unwrap();
    // The longest design name (240 characters): with `.sweep.json` the
    // longest output name is 251 of the 255 characters Linux allows, and
    // the temporary name is shorter than any of them.
    let stem = "n".repeat(240);
    let o = Command::new(env!("CARGO_BIN_EXE_cutfold"))
        .args(["build", "--format", "svg", "-o"])
        .arg(t.path())
        .args(["--set", &format!("design.name=\"{stem}\"")])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(t.path().join(format!("{stem}.svg")).exists());
}
