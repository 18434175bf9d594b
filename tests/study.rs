//! fit, sweep, solve and simulate: library and command line.

use cutfold::input::Source;
use cutfold::study::{Study, Vary};
use std::process::{Command, Output};

fn cutfold(args: &[&str], dir: &std::path::Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cutfold"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn json(o: &Output) -> serde_json::Value {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}", String::from_utf8_lossy(&o.stdout)))
}

fn study() -> Study {
    Study::new(Source::reference(), Vec::new(), Vec::new()).unwrap()
}

#[test]
fn six_seconds_solves_to_the_paper_current() {
    let s = study();
    let sol = s.solve("supply.current_a", 6.0, 0.539, 0.69, 200).unwrap();
    assert_eq!(sol.values.len(), 1, "{sol:?}");
    assert!((sol.values[0] - 0.5676).abs() < 0.001, "{:?}", sol.values);
    let dir = tempfile::tempdir().unwrap();
    let o = cutfold(
        &[
            "solve",
            "--period",
            "6",
            "--for",
            "supply.current_a",
            "--json",
        ],
        dir.path(),
    );
    assert!(o.status.success());
    let v = json(&o);
    assert!((v["values"][0].as_f64().unwrap() - 0.5676).abs() < 0.001);
}

#[test]
fn solve_for_length_and_beam_dimension() {
    let s = study();
    let sol = s
        .solve("actuator.length_mm", 5.0, 20.0, 200.0, 100)
        .unwrap();
    let l = sol.values[0];
    let t = s
        .evaluate(&[("actuator.length_mm".into(), l)], true)
        .unwrap()
        .t_osc_s
        .unwrap();
    assert!((t - 5.0).abs() < 1e-6, "{l} -> {t}");
    let sol = s
        .solve("parts.frame.flat_length_mm", 5.0, 40.1, 40.5, 40)
        .unwrap();
    let v = sol.values[0];
    let t = s
        .evaluate(&[("parts.frame.flat_length_mm".into(), v)], true)
        .unwrap()
        .t_osc_s
        .unwrap();
    assert!((t - 5.0).abs() < 1e-6, "{v} -> {t}");
}

#[test]
fn unreachable_target_is_explained_with_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let o = cutfold(
        &["solve", "--period", "1.0", "--for", "supply.current_a"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("no value of supply.current_a") && text.contains("periods there run from"),
        "{text}"
    );
}

#[test]
fn fit_from_the_command_line() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("m.csv"),
        "current_a,period_s\n0.60,3.93\n0.63,3.15\n",
    )
    .unwrap();
    let o = cutfold(&["fit", "--data", "m.csv", "--json", "-o", "o"], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v = json(&o);
    // The default leftover-heat model (r = 3); Eq. 2 gives 2.77e-2, 2.30e-2.
    assert_eq!(v["model"], "leftover");
    assert!((v["c_th"].as_f64().unwrap() - 2.877e-2).abs() < 5e-5);
    assert!((v["lambda"].as_f64().unwrap() - 2.254e-2).abs() < 5e-5);
    assert!(v["r2"].as_f64().is_some());
    // The fragment goes back in and reproduces the measurements.
    let o = cutfold(
        &["period", "--constants", "o/m.constants.toml", "--json"],
        dir.path(),
    );
    let t = json(&o)["period"]["t_osc_s"].as_f64().unwrap();
    assert!((t - 3.93).abs() < 1e-3, "{t}");
    let o = cutfold(
        &[
            "period",
            "--constants",
            "o/m.constants.toml",
            "--set",
            "supply.current_a=0.63",
            "--json",
        ],
        dir.path(),
    );
    let t = json(&o)["period"]["t_osc_s"].as_f64().unwrap();
    assert!((t - 3.15).abs() < 0.01 * 3.15, "{t}");
    assert!(dir.path().join("o/m.fit.svg").exists());
}

#[test]
fn fit_rejects_bad_data_with_the_row() {
    let dir = tempfile::tempdir().unwrap();
    for (text, expect) in [
        ("current_a,period_s\n0.6,3.9\n", "at least two rows"),
        ("current_a,period_s\n0.6,3.9\n0.63,x\n", "m.csv:3"),
        ("current_a,period_s\n0.6,-1\n0.63,3\n", "positive"),
        ("current_a,period_s\n0,3\n0.63,3\n", "positive"),
    ] {
        std::fs::write(dir.path().join("m.csv"), text).unwrap();
        let o = cutfold(&["fit", "--data", "m.csv", "-o", "o"], dir.path());
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{text}: {err}");
        assert!(err.contains(expect), "{text}: {err}");
        assert!(!dir.path().join("o").exists());
    }
}

#[test]
fn sweep_writes_tables_and_a_plot() {
    let dir = tempfile::tempdir().unwrap();
    let o = cutfold(
        &[
            "sweep",
            "--vary",
            "supply.current_a=0.53:0.66:0.005",
            "-o",
            "o",
        ],
        dir.path(),
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(dir.path().join("o/oscillator.sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 27);
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
    assert!(csv.contains("below-threshold"));
    let j: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("o/oscillator.sweep.json")).unwrap())
            .unwrap();
    assert_eq!(j["points"], 27);
    let svg = std::fs::read_to_string(dir.path().join("o/oscillator.sweep.svg")).unwrap();
    resvg::usvg::Tree::from_str(&svg, &cutfold::export::png::usvg_options()).expect("plot parses");
}

#[test]
fn two_dimensional_sweep() {
    let s = study();
    let vary = [
        Vary::parse("supply.current_a=0.58:0.66:0.04").unwrap(),
        Vary::parse("actuator.length_mm=60:80:10").unwrap(),
    ];
    let rows = cutfold::study::sweep(&s, &vary, &|_| {}).unwrap();
    assert_eq!(rows.len(), 9);
    assert_eq!(rows[1].values[..], [0.58, 70.0]);
    // Longer actuator, shorter period (k falls with length).
    assert!(rows[2].t_osc_s.unwrap() < rows[0].t_osc_s.unwrap());
}

#[test]
fn bad_vary_is_rejected() {
    for bad in [
        "supply.current_a",
        "supply.current_a=1:0:0.1",
        "supply.current_a=0:1:0",
        "supply.current_a=a:b:c",
    ] {
        assert!(Vary::parse(bad).is_err(), "{bad}");
    }
    let dir = tempfile::tempdir().unwrap();
    let o = cutfold(
        &["sweep", "--vary", "supply.current_a=-1:1:0.5", "-o", "o"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(!dir.path().join("o").exists());
}

#[test]
fn simulate_agrees_with_the_closed_form() {
    let dir = tempfile::tempdir().unwrap();
    let o = cutfold(
        &["simulate", "--duration", "60", "-o", "o", "--json"],
        dir.path(),
    );
    assert!(o.status.success());
    let v = json(&o);
    let s = v["steady_period_s"].as_f64().unwrap();
    let c = v["closed_form_period_s"].as_f64().unwrap();
    assert!((s - c).abs() < 0.01 * c, "{s} vs {c}");
    assert!(dir.path().join("o/oscillator.sim.csv").exists());
    assert!(dir.path().join("o/oscillator.sim.svg").exists());
}

#[test]
fn zero_current_is_an_error_not_a_nan() {
    let dir = tempfile::tempdir().unwrap();
    let o = cutfold(
        &["period", "--set", "supply.current_a=0", "--json"],
        dir.path(),
    );
    assert_eq!(o.status.code(), Some(1));
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(!text.contains("NaN") && !text.contains("inf"));
    let v = json(&o);
    assert_eq!(v["period"]["oscillates"], false);
}
