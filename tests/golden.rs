//! Golden files: the generated sheet of every template must equal the
//! file in patterns/ byte for byte.
//!
//! To regenerate them on purpose (after a deliberate change):
//!
//!     CUTFOLD_BLESS=1 cargo test --test golden
//!
//! then review `git diff patterns/` before committing.

mod common;
use cutfold::export::{self, Options};
use std::path::Path;

fn patterns() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/patterns"))
}

#[test]
fn every_template_matches_its_golden_files() {
    let bless = std::env::var_os("CUTFOLD_BLESS").is_some();
    let mut failures = Vec::new();
    for t in common::templates() {
        let built = common::template(&t, &[]);
        for (name, bytes) in export::render_all(&built, &Options::default()).unwrap() {
            let path = patterns().join(&name);
            if name.ends_with(".png") {
                // Raster previews are pictures for people, not checked byte
                // for byte (anti-aliasing may differ across CPUs).
                if bless {
                    std::fs::write(&path, &bytes).unwrap();
                }
                continue;
            }
            if bless {
                std::fs::write(&path, &bytes).unwrap();
                continue;
            }
            match std::fs::read(&path) {
                Ok(golden) if golden == bytes => {}
                Ok(golden) => failures.push(format!(
                    "{} differs from the generated sheet of {t} ({} vs {} bytes); regenerate with CUTFOLD_BLESS=1 cargo test --test golden if the change is intended",
                    path.display(),
                    golden.len(),
                    bytes.len()
                )),
                Err(e) => failures.push(format!("{}: {e}", path.display())),
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn output_is_identical_run_after_run() {
    let a = export::render_all(&common::reference(&[]), &Options::default()).unwrap();
    let b = export::render_all(&common::reference(&[]), &Options::default()).unwrap();
    assert_eq!(a, b);
}

#[test]
fn a_changed_parameter_changes_the_sheet() {
    // The golden check can fail: a different design gives different bytes.
    let a = export::render_all(&common::reference(&[]), &Options::default()).unwrap();
    let b = export::render_all(
        &common::reference(&["parts.frame.beam_width_mm=11"]),
        &Options::default(),
    )
    .unwrap();
    assert_ne!(a[0].1, b[0].1);
    assert_ne!(a[1].1, b[1].1);
}
