//! The command line: exit codes, messages with locations, no output on
//! errors.

use std::path::Path;
use std::process::{Command, Output};

fn cutfold(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cutfold"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("runs")
}

fn template() -> String {
    concat!(env!("CARGO_MANIFEST_DIR"), "/templates/oscillator.toml").to_string()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// Runs a failing build and checks exit 2, the message parts, and that no
/// file was written.
fn fails_with(args: &[&str], file: Option<&str>, expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    if let Some(text) = file {
        std::fs::write(dir.path().join("t.toml"), text).unwrap();
    }
    let mut full = vec!["build"];
    full.extend_from_slice(args);
    full.extend_from_slice(&["-o", "out"]);
    let o = cutfold(&full, dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for e in expect {
        assert!(err.contains(e), "{args:?}: {err:?} lacks {e:?}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(!dir.path().join("out").exists(), "{args:?} wrote output");
}

#[test]
fn builds_the_reference_into_out() {
    let dir = tempfile::tempdir().unwrap();
    let o = cutfold(&[], dir.path());
    assert!(o.status.success(), "{}", stderr(&o));
    for ext in ["svg", "dxf", "json", "png"] {
        let p = dir.path().join("out").join(format!("oscillator.{ext}"));
        assert!(p.metadata().unwrap().len() > 100, "{}", p.display());
    }
    let json: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("out/oscillator.json")).unwrap())
            .unwrap();
    assert_eq!(json["design"], "oscillator");
    assert!(json["sheet"]["width_mm"].as_f64().unwrap() > 100.0);
    // The default (leftover-heat) model; Eq. 2 gives 4.255 s.
    assert!((json["period"]["t_osc_s"].as_f64().unwrap() - 4.240).abs() < 0.001);
    assert!((json["period"]["t_osc_eq2_s"].as_f64().unwrap() - 4.255).abs() < 0.001);
    assert!((json["period"]["i_min_a"].as_f64().unwrap() - 0.5389).abs() < 0.001);
    assert_eq!(json["period"]["oscillates"], true);
    assert!((json["period"]["current_a"].as_f64().unwrap() - 0.6).abs() < 1e-12);
    assert!(json["parameters"]["parts"]["frame"]["span_mm"].is_number());
    // No temporary files left behind.
    for e in std::fs::read_dir(dir.path().join("out")).unwrap() {
        let n = e.unwrap().file_name().to_string_lossy().to_string();
        assert!(!n.starts_with('.'), "{n}");
    }
}

#[test]
fn build_with_set_and_period_json() {
    let dir = tempfile::tempdir().unwrap();
    let t = template();
    let o = cutfold(
        &["build", &t, "-o", "o", "--set", "supply.current_a=0.58"],
        dir.path(),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let o = cutfold(
        &[
            "period",
            &t,
            "--set",
            "actuator.length_mm=100",
            "--set",
            "model.heat=eq2",
            "--json",
        ],
        dir.path(),
    );
    // A 100 mm actuator lowers N: 0.60 A is past its stall current.
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["period"]["limit"], "stall");
    assert!((v["period"]["t_osc_eq2_s"].as_f64().unwrap() - 3.066).abs() < 0.005);
    let o = cutfold(&["period", &t], dir.path());
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("predicted period 4.240 s"), "{text}");
    assert!(
        text.contains("Eq. 2 (pulls from ambient): 4.255 s"),
        "{text}"
    );
    assert!(text.contains("constants used"), "{text}");
    assert!(
        text.contains(
            "F_snap 0.046 N (inextensible) to 0.168 N (mode 2 held) vs calibrated 0.420 N"
        ),
        "{text}"
    );
    assert!(text.contains("C_th = 0.02990"), "{text}");
}

#[test]
fn under_threshold_period_exits_one_and_says_why() {
    let dir = tempfile::tempdir().unwrap();
    let o = cutfold(&["period", "--set", "supply.current_a=0.5"], dir.path());
    assert_eq!(o.status.code(), Some(1));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("WILL NOT OSCILLATE"), "{text}");
    assert!(text.contains("0.5389"), "{text}");
    // build still writes the sheet.
    let o = cutfold(
        &["build", "--set", "supply.current_a=0.5", "-o", "o"],
        dir.path(),
    );
    assert!(o.status.success());
    let svg = std::fs::read_to_string(dir.path().join("o/oscillator.svg")).unwrap();
    assert!(svg.contains("WILL NOT OSCILLATE"));
}

#[test]
fn toml_syntax_error_has_line_and_column() {
    let text = "[design]\nname = \"x\"\n[supply]\ncurrent_a = = 3\n";
    fails_with(&["t.toml"], Some(text), &["t.toml:4:", "TOML syntax error"]);
}

#[test]
fn unknown_key_names_file_line_and_key() {
    let text = std::fs::read_to_string(template())
        .unwrap()
        .replace("span_mm = 40.0", "spam_mm = 40.0");
    let line = text.lines().position(|l| l.starts_with("spam_mm")).unwrap() + 1;
    fails_with(
        &["t.toml"],
        Some(&text),
        &[
            &format!("t.toml:{line}:1"),
            "parts.frame.spam_mm",
            "unknown field",
        ],
    );
}

#[test]
fn negative_length_names_the_key_and_range() {
    let text = std::fs::read_to_string(template())
        .unwrap()
        .replace("length_mm = 69.0 ", "length_mm = -5.0 ");
    fails_with(
        &["t.toml"],
        Some(&text),
        &["t.toml:", "actuator.length_mm", "from 10 to 500 mm", "-5"],
    );
    fails_with(
        &["--set", "parts.frame.beam_width_mm=-1"],
        None,
        &["--set", "parts.frame.beam_width_mm", "from 2 to 50 mm"],
    );
}

#[test]
fn non_number_in_set() {
    fails_with(
        &["--set", "supply.current_a=abc"],
        None,
        &["--set", "supply.current_a", "expected f64"],
    );
    fails_with(&["--set", "nonsense"], None, &["expected KEY=VALUE"]);
}

#[test]
fn a_join_is_set_by_its_index() {
    // Moving one contact 3 mm along its edge breaks the mirror symmetry the
    // two switches need: the check says so with the number.
    let dir = tempfile::tempdir().unwrap();
    let o = cutfold(&["check", "--set", "joins[0].offset_mm=3"], dir.path());
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    assert_eq!(o.status.code(), Some(1), "{out}{}", stderr(&o));
    assert!(
        out.contains("[symmetry] contact_right") && out.contains("differ by 3.00 mm"),
        "{out}"
    );
    fails_with(
        &["--set", "joins[9].offset_mm=3"],
        None,
        &["`joins` has 2 entries (counted from 0)"],
    );
    fails_with(
        &["--set", "joins[0].offset=3"],
        None,
        &["key `joins[0].offset`", "unknown field `offset`"],
    );
}

#[test]
fn missing_template_file() {
    fails_with(&["nothere.toml"], None, &["nothere.toml", "cannot read"]);
}

#[test]
fn overlapping_parts_name_both() {
    // Both contacts on the same base edge.
    let text = std::fs::read_to_string(template())
        .unwrap()
        .replace("parent = \"frame.left\"", "parent = \"frame.right\"");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("t.toml"), text).unwrap();
    let o = cutfold(&["build", "t.toml", "-o", "out"], dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("overlap"), "{err}");
    assert!(
        err.contains("contact_left.post") && err.contains("contact_right.post"),
        "{err}"
    );
    assert!(err.contains("mm²"), "{err}");
    assert!(!dir.path().join("out").exists());
}

#[test]
fn help_is_there_for_every_command() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        vec!["--help"],
        vec!["build", "--help"],
        vec!["period", "--help"],
    ] {
        let o = cutfold(&args, dir.path());
        assert!(o.status.success());
        assert!(String::from_utf8_lossy(&o.stdout).contains("Usage"));
    }
}

#[test]
fn output_does_not_depend_on_the_time_zone() {
    let golden = concat!(env!("CARGO_MANIFEST_DIR"), "/patterns/oscillator.dxf");
    for tz in ["UTC", "Asia/Kolkata", "America/New_York"] {
        let dir = tempfile::tempdir().unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_cutfold"))
            .args(["build", &template(), "-o", "o"])
            .env("TZ", tz)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(o.status.success());
        let a = std::fs::read(dir.path().join("o/oscillator.dxf")).unwrap();
        assert!(
            a == std::fs::read(golden).unwrap(),
            "DXF differs under TZ={tz}"
        );
    }
}

/// Runs any command that must refuse its input: exit 2, every part of the
/// message, no panic, nothing written.
fn refuses(args: &[&str], expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    let o = cutfold(args, dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    for e in expect {
        assert!(err.contains(e), "{args:?}: {err:?} lacks {e:?}");
    }
    assert!(!err.contains("panicked"), "{err}");
    let left = std::fs::read_dir(dir.path()).unwrap().count();
    assert_eq!(left, 0, "{args:?} wrote output");
}

#[test]
fn non_finite_numbers_are_refused_where_they_were_given() {
    refuses(
        &[
            "period",
            "--set",
            r#"joins=[{parent="frame.right",child="contact_right.hinge",fold_deg=90,offset_mm=nan},{parent="frame.left",child="contact_left.hinge",fold_deg=90}]"#,
        ],
        &[
            "--set joins=",
            "joins[0].offset_mm",
            "expected a finite number, found NaN",
        ],
    );
    // The value's own key, at its --set, not a neighbour whose range it feeds.
    refuses(
        &["build", "--set", "parts.frame.wall_width_mm=nan"],
        &["--set parts.frame.wall_width_mm=nan: key `parts.frame.wall_width_mm`"],
    );
    refuses(
        &["check", "--set", "supply.current_a=inf"],
        &["supply.current_a", "finite"],
    );
}

#[test]
fn sweeps_are_bounded_before_any_work() {
    refuses(
        &[
            "sweep",
            "--vary",
            "supply.current_a=0:20:1e-6",
            "--vary",
            "actuator.length_mm=10:500:1e-5",
        ],
        &["--vary supply.current_a=0:20:1e-6", "more than the 5000000"],
    );
    refuses(
        &["sweep", "--vary", "supply.current_a=0:1:1e-300"],
        &["1.000e300 points"],
    );
    refuses(
        &[
            "sweep",
            "--vary",
            "supply.current_a=0.5:0.7:0.0001",
            "--vary",
            "parts.frame.span_mm=39:41:0.01",
        ],
        &["points, more than the 20000 a sweep that rebuilds the sheet may have"],
    );
    refuses(
        &["sweep", "--vary", "=0.5:0.6:0.1"],
        &["--vary =0.5:0.6:0.1", "no valid KEY"],
    );
}

#[test]
fn runaway_runs_and_degenerate_parts_are_refused() {
    refuses(
        &["simulate", "--duration", "36000", "--sample", "0.0001"],
        &["360000000 trace rows, more than the 2000000"],
    );
    refuses(
        &[
            "period",
            "--set",
            r#"parts.anchors.spans=[["frame.centre","frame.centre"]]"#,
        ],
        &[
            "parts.anchors.spans",
            "2.125 mm long once folded",
            "at least 10 mm",
        ],
    );
    refuses(
        &[
            "build",
            "--set",
            "parts.contact_right.corner_radius_mm=1e-12",
        ],
        &["corner_radius_mm", "at least 0.05 mm"],
    );
    let long = format!("design.name={}", "n".repeat(100_000));
    refuses(
        &["build", "--set", &long],
        &["design.name", "at most 240 characters"],
    );
    refuses(
        &["build", "--set", "material.film=\"a\u{1}b\""],
        &["material.film", "control character"],
    );
    refuses(&["panel", "--copies", "-1"], &["'--copies <COPIES>'", "-1"]);
    refuses(&["build", "--stock", "-1x300"], &["--stock -1x300", "WxH"]);
}

#[test]
fn invalid_utf8_is_located() {
    let dir = tempfile::tempdir().unwrap();
    let mut bytes = std::fs::read(template()).unwrap();
    let at = bytes.iter().position(|&b| b == b'\n').unwrap() + 3;
    bytes[at] = 0xFF;
    std::fs::write(dir.path().join("t.toml"), &bytes).unwrap();
    let o = cutfold(&["period", "t.toml"], dir.path());
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("t.toml:2:3") && err.contains("byte 0xFF"),
        "{err}"
    );
}

#[test]
fn json_results_go_to_stdout_and_wrote_lines_to_stderr() {
    let dir = tempfile::tempdir().unwrap();
    for args in [
        vec!["build", "--json", "-o", "o"],
        vec![
            "sweep",
            "--vary",
            "supply.current_a=0.5:0.7:0.05",
            "--json",
            "-o",
            "o",
        ],
        vec![
            "panel",
            &template(),
            "--copies",
            "2",
            "--set",
            "supply.current_a=0.58",
            "--json",
            "-o",
            "o",
        ],
    ] {
        let o = cutfold(&args, dir.path());
        assert!(o.status.success(), "{args:?}: {}", stderr(&o));
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON on stdout");
        assert!(v.is_object(), "{args:?}");
        assert!(stderr(&o).contains("wrote "), "{args:?}");
        assert!(!String::from_utf8_lossy(&o.stdout).contains("wrote "));
    }
}

#[test]
fn tolerance_json_is_deterministic() {
    let dir = tempfile::tempdir().unwrap();
    let a = cutfold(&["tolerance", "--json"], dir.path());
    assert!(a.status.success(), "{}", stderr(&a));
    let b = cutfold(&["tolerance", "--json"], dir.path());
    assert_eq!(a.stdout, b.stdout);
    let v: serde_json::Value = serde_json::from_slice(&a.stdout).unwrap();
    assert!(v["t_osc_band_s"][0].as_f64().unwrap() < 4.24);
    assert!(v["sensitivities"].as_array().unwrap().len() >= 8);
    let t = cutfold(&["tolerance"], dir.path());
    assert!(String::from_utf8_lossy(&t.stdout).contains("90 % band"));
}
