//! The `cutfold serve` page in a real browser: Debian's headless Chromium
//! driven by Playwright (tests/browser/serve_page.py). Without Chromium or
//! Playwright the test says so in one line and passes, unless
//! CUTFOLD_REQUIRE_BROWSER=1 (set by .ci/run, which installs both).
//!
//! With CUTFOLD_SCREENSHOT=PATH it also saves a screenshot of the page with
//! the reference design (docs/img/serve.png is made this way).

mod common;

use cutfold::serve::{self, Options};
use std::net::{Ipv4Addr, SocketAddr};
use std::path::Path;
use std::process::Command;

#[test]
fn the_page_in_headless_chromium() {
    let require = std::env::var("CUTFOLD_REQUIRE_BROWSER").is_ok_and(|v| v == "1");
    let missing = if !Path::new("/usr/bin/chromium").exists() {
        Some("chromium")
    } else if !common::python_has("playwright") {
        Some("playwright (python)")
    } else {
        None
    };
    if let Some(what) = missing {
        assert!(
            !require,
            "CUTFOLD_REQUIRE_BROWSER=1 but {what} is not installed"
        );
        println!("skipped: {what} not installed");
        return;
    }
    let url = serve::bind(Options {
        addr: SocketAddr::from((Ipv4Addr::LOCALHOST, 0)),
        ..Default::default()
    })
    .expect("binds an ephemeral port")
    .spawn();
    let work = tempfile::tempdir().unwrap();
    let mut cmd = Command::new("python3");
    cmd.arg("tests/browser/serve_page.py")
        .arg(&url)
        .arg(env!("CARGO_BIN_EXE_cutfold"))
        .arg(work.path());
    if let Ok(shot) = std::env::var("CUTFOLD_SCREENSHOT") {
        cmd.arg(shot);
    }
    let out = cmd.output().expect("python3 runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    println!("{stdout}");
    assert!(
        out.status.success(),
        "browser test failed:\n{stdout}\n{stderr}"
    );
    assert!(stdout.contains("all checks passed"), "{stdout}");
}
