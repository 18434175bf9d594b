//! Designs made of designs: templates as parts, exposed ports, parameter
//! expressions.

mod common;
use std::path::Path;
use std::process::{Command, Output};

fn tpl(name: &str) -> String {
    format!("{}/templates/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn table(name: &str) -> toml::Table {
    toml::from_str(&std::fs::read_to_string(tpl(name)).unwrap()).unwrap()
}

fn cutfold(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_cutfold"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("runs")
}

#[test]
fn applications_declare_only_what_is_their_own() {
    let osc = table("oscillator");
    let osc_parts = osc["parts"].as_table().unwrap();
    let osc_joins = osc["joins"].as_array().unwrap();
    for app in ["swimmer", "stirrer", "led-flasher", "asymmetric-oscillator"] {
        let t = table(app);
        let parts = t["parts"].as_table().unwrap();
        assert_eq!(
            parts["osc"]["template"].as_str(),
            Some("oscillator"),
            "{app}"
        );
        for name in parts.keys() {
            assert!(!osc_parts.contains_key(name), "{app} repeats part {name}");
        }
        for j in t
            .get("joins")
            .and_then(|j| j.as_array())
            .into_iter()
            .flatten()
        {
            assert!(!osc_joins.contains(j), "{app} repeats join {j}");
        }
    }
}

#[test]
fn the_swimmer_is_the_oscillator_plus_its_own_parts() {
    let osc = common::template(&tpl("oscillator"), &[]);
    let sw = common::template(&tpl("swimmer"), &[]);
    assert_eq!(sw.prediction.t_osc_s, osc.prediction.t_osc_s);
    assert!(sw.sheet.faces.iter().any(|f| f.part == "osc.frame"));
    assert!(sw.sheet.faces.iter().any(|f| f.part == "paddle"));
    // Every face of the oscillator is in the swimmer, under `osc.`.
    for f in &osc.sheet.faces {
        let name = format!("osc.{}", f.part);
        assert!(
            sw.sheet
                .faces
                .iter()
                .any(|g| g.part == name && g.name == f.name),
            "{name}.{}",
            f.name
        );
    }
}

#[test]
fn a_change_to_the_oscillator_reaches_the_swimmer() {
    // Through --set on the swimmer's `osc.` prefix ...
    let osc = common::template(&tpl("oscillator"), &["parts.frame.flat_length_mm=40.35"]);
    let sw = common::template(&tpl("swimmer"), &["parts.osc.frame.flat_length_mm=40.35"]);
    let base = common::template(&tpl("swimmer"), &[]);
    let t = sw.prediction.t_osc_s.unwrap();
    assert_eq!(Some(t), osc.prediction.t_osc_s);
    assert!((t - base.prediction.t_osc_s.unwrap()).abs() > 0.1, "{t}");
    // ... and through one line in an oscillator.toml beside the swimmer.
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(tpl("oscillator"))
        .unwrap()
        .replace("beam_width_mm = 10.0", "beam_width_mm = 11.0");
    std::fs::write(dir.path().join("oscillator.toml"), text).unwrap();
    std::fs::copy(tpl("swimmer"), dir.path().join("swimmer.toml")).unwrap();
    let wide = common::template(dir.path().join("swimmer.toml").to_str().unwrap(), &[]);
    let beam = |b: &cutfold::Built| {
        let i = b
            .sheet
            .face_with_role("osc.frame", cutfold::sheet::FaceRole::Beam)
            .unwrap();
        b.sheet.faces[i].outline.bounding_box().height()
    };
    assert!((beam(&wide) - 11.0).abs() < 1e-9, "{}", beam(&wide));
    assert!((beam(&base) - 10.0).abs() < 1e-9);
    assert_ne!(wide.prediction.t_osc_s, base.prediction.t_osc_s);
}

#[test]
fn two_oscillators_each_report_their_period() {
    let b = common::template(&tpl("twin-oscillator"), &[]);
    assert_eq!(b.oscillators.len(), 2);
    let at = |i: &str| {
        common::reference(&[&format!("supply.current_a={i}")])
            .prediction
            .t_osc_s
            .unwrap()
    };
    let t = |k: usize| b.oscillators[k].prediction.t_osc_s.unwrap();
    assert_eq!(b.oscillators[0].part, "osc1.frame");
    assert!((t(0) - at("0.60")).abs() < 1e-9, "{}", t(0));
    assert_eq!(b.oscillators[1].part, "osc2.frame");
    assert!((t(1) - at("0.58")).abs() < 1e-9, "{}", t(1));
    assert!(t(1) > t(0) + 0.5, "{} {}", t(0), t(1));
    for o in &b.oscillators {
        for a in &o.folded_report.actuators {
            assert!(
                (a.length_mm - 69.0).abs() < 0.01,
                "{}: {}",
                o.part,
                a.length_mm
            );
        }
    }
    let json = cutfold::export::json::report(&b);
    assert_eq!(json["oscillators"].as_array().unwrap().len(), 2);
    let dir = tempfile::tempdir().unwrap();
    let o = cutfold(&["check", &tpl("twin-oscillator")], dir.path());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
}

#[test]
fn nesting_goes_deeper_and_cycles_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(
        dir.path().join("pod.toml"),
        "[design]\nname = \"pod\"\n[parts.sw]\ntemplate = \"swimmer\"\n[parts.sw.set]\n\"supply.current_a\" = 0.62\n",
    )
    .unwrap();
    let b = common::template(dir.path().join("pod.toml").to_str().unwrap(), &[]);
    assert!(b.sheet.faces.iter().any(|f| f.part == "sw.osc.frame"));
    assert!((b.prediction.current_a - 0.62).abs() < 1e-12);
    std::fs::write(
        dir.path().join("a.toml"),
        "[design]\nname = \"a\"\n[parts.x]\ntemplate = \"b\"\n",
    )
    .unwrap();
    std::fs::write(
        dir.path().join("b.toml"),
        "[design]\nname = \"b\"\n[parts.y]\ntemplate = \"a.toml\"\n",
    )
    .unwrap();
    let o = cutfold(&["period", "a.toml"], dir.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("a.toml -> ") && err.contains("b.toml -> ") && err.contains("include itself"),
        "{err}"
    );
}

fn refused(text: &str, expect: &[&str]) {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("t.toml"), text).unwrap();
    let o = cutfold(&["build", "t.toml", "-o", "out"], dir.path());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    for e in expect {
        assert!(err.contains(e), "{err:?} lacks {e:?}");
    }
    assert!(!dir.path().join("out").exists());
}

#[test]
fn expression_errors_give_the_place_and_the_chain() {
    let base = std::fs::read_to_string(tpl("twin-oscillator")).unwrap();
    let line = |text: &str, key: &str| text.lines().position(|l| l.starts_with(key)).unwrap() + 1;
    // A cycle.
    let t = base.replace(
        "gap_mm = 20.0",
        "gap_mm = \"= bridge_mm - 1\"\nbridge_mm = \"= gap_mm * 2\"",
    );
    refused(
        &t,
        &[
            &format!("t.toml:{}:1", line(&t, "bridge_mm")),
            "params.bridge_mm -> params.gap_mm -> params.bridge_mm",
        ],
    );
    // An unknown name.
    let t = base.replace("gap_mm = 20.0", "gap_mm = \"= clearence_mm * 2\"");
    refused(
        &t,
        &[
            &format!("t.toml:{}:1", line(&t, "gap_mm")),
            "key `params.gap_mm`",
            "`clearence_mm` in `clearence_mm * 2` names no value",
        ],
    );
    // A division by zero.
    let t = base.replace("gap_mm = 20.0", "gap_mm = \"= 12 / (wall_height_mm - 14)\"");
    refused(
        &t,
        &[
            &format!("t.toml:{}:1", line(&t, "gap_mm")),
            "`12 / (wall_height_mm - 14)` gives inf",
            "division by zero",
        ],
    );
    // Reached through another expression, the chain is named.
    let t = base
        .replace("gap_mm = 20.0", "gap_mm = \"= late * 2\"\nzz = 0.0")
        .replace("[params]", "[params]\nlate = \"= nowhere + 1\"");
    refused(&t, &["`nowhere`", "via params.gap_mm -> params.late"]);
}

#[test]
fn exposed_ports_and_overrides_name_what_exists() {
    let base = std::fs::read_to_string(tpl("stirrer")).unwrap();
    refused(
        &base.replace("osc.beam_bottom", "osc.beam_top"),
        &[
            "joins[0].parent",
            "exposes no port `beam_top`",
            "beam_bottom, bottom, left_upper, right_upper, top",
        ],
    );
    refused(
        &base.replace("[parts.osc.frame]", "[parts.osc.fram]"),
        &["parts.osc.fram", "has no part `fram`"],
    );
    refused(
        &base.replace("template = \"oscillator\"", "template = \"oscilator\""),
        &["parts.osc.template", "no template \"oscilator\""],
    );
}

#[test]
fn a_design_script_composes_the_same_sheet_as_the_template() {
    use cutfold::input::{load, Source};
    let src = Source::built_in("oscillator").unwrap();
    let osc = load(&src, &[]).unwrap();
    let slower = load(&src, &["supply.current_a=0.58".into()]).unwrap();
    let mut d = osc.clone();
    d.parts.clear();
    d.joins.clear();
    d.ports.clear();
    d.design.name = "twin-oscillator".into();
    d.include("osc1", &osc);
    d.include("osc2", &slower);
    d.set_part(
        "bridge",
        &cutfold::components::bridge::Bridge {
            length_mm: 48.0,
            ..Default::default()
        },
    );
    d.join("osc1.bottom", "bridge.hinge", 0.0, -30.0);
    d.join("bridge.end", "osc2.frame.bottom", 0.0, -30.0);
    let script = cutfold::build(&d).unwrap();
    let file = common::template(&tpl("twin-oscillator"), &[]);
    assert_eq!(script.sheet.faces.len(), file.sheet.faces.len());
    for (a, b) in script.sheet.faces.iter().zip(&file.sheet.faces) {
        assert_eq!((&a.part, &a.name), (&b.part, &b.name));
        assert_eq!(a.outline.vertices, b.outline.vertices);
    }
    let t = |b: &cutfold::Built| -> Vec<Option<f64>> {
        b.oscillators.iter().map(|o| o.prediction.t_osc_s).collect()
    };
    assert_eq!(t(&script), t(&file));
}

#[test]
fn period_reports_each_oscillator_of_a_design_of_several() {
    let dir = tempfile::tempdir().unwrap();
    let o = cutfold(&["period", &tpl("twin-oscillator")], dir.path());
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(o.status.success(), "{text}");
    assert!(
        text.contains("twin-oscillator osc1: predicted period 4.240 s at 0.600 A"),
        "{text}"
    );
    assert!(
        text.contains("twin-oscillator osc2: predicted period 5.146 s at 0.580 A"),
        "{text}"
    );
    let o = cutfold(&["period", &tpl("twin-oscillator"), "--json"], dir.path());
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(v["oscillators"].as_array().map(Vec::len), Some(2));
}
