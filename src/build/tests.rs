//! Unit tests of the build.
use super::*;
use crate::input::{load, Source};

fn design(sets: &[&str]) -> Design {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    load(&Source::reference(), &sets).unwrap()
}

fn key_of(e: BuildError) -> (String, String) {
    match e {
        BuildError::Parameter { key, message } => (key, message),
        other => panic!("expected a parameter error, got {other}"),
    }
}

#[test]
fn the_reference_folds_to_its_clamp_span_and_actuator_lengths() {
    let b = build(&design(&[])).unwrap();
    assert!((b.folded_report.clamp_span_mm - 40.0).abs() < 1e-9);
    assert_eq!(b.folded_report.actuators.len(), 2);
    for a in &b.folded_report.actuators {
        assert!((a.length_mm - 69.0).abs() < 0.01, "{}", a.length_mm);
    }
    assert!((b.folded_report.precompression_mm - 0.28).abs() < 1e-9);
    assert_eq!(b.inputs.switches, 2);
    assert!((b.prediction.t_osc_s.unwrap() - 4.240).abs() < 0.001);
    assert!((b.prediction.t_osc_eq2_s.unwrap() - 4.255).abs() < 0.001);
    // Two tie holes per actuator end site, shared at the beam centre.
    let ties = b.sheet.holes.iter().filter(|h| h.name == "tie").count();
    assert_eq!(ties, 3);
    // The annotation carries the verdict.
    assert!(b
        .sheet
        .labels
        .iter()
        .any(|l| l.text.starts_with("predicted period 4.240 s")));
}

#[test]
fn a_design_needs_exactly_one_part_that_holds_the_beam() {
    let mut d = design(&[]);
    d.parts.remove("frame");
    let (key, message) = key_of(build(&d).unwrap_err());
    assert_eq!(key, "parts");
    assert!(message.contains("found 0"), "{message}");
    let mut d = design(&[]);
    let frame = d.parts["frame"].clone();
    d.parts.insert("frame2".into(), frame);
    let (_, message) = key_of(build(&d).unwrap_err());
    assert!(message.contains("found 2"), "{message}");
}

#[test]
fn an_unknown_kind_lists_the_registry() {
    let d = design(&["parts.frame.kind=\"trestle\""]);
    let (key, message) = key_of(build(&d).unwrap_err());
    assert_eq!(key, "parts.frame.kind");
    for k in crate::components::kinds() {
        assert!(message.contains(k), "{message} lacks {k}");
    }
}

#[test]
fn composition_errors_name_the_join_or_part() {
    let mut d = design(&[]);
    d.joins[0].parent = "frame.nowhere".into();
    let (key, message) = key_of(build(&d).unwrap_err());
    assert_eq!(key, "joins[0]");
    assert!(message.contains("no port `nowhere`"), "{message}");
    let mut d = design(&[]);
    d.joins[0].offset_mm = 500.0;
    let (key, message) = key_of(build(&d).unwrap_err());
    assert_eq!(key, "joins[0]");
    assert!(message.contains("do not meet"), "{message}");
}

#[test]
fn an_actuator_too_short_to_tie_is_refused() {
    let d = design(&["parts.anchors.spans=[[\"frame.centre\", \"frame.centre\"]]"]);
    let (key, message) = key_of(build(&d).unwrap_err());
    assert_eq!(key, "parts.anchors.spans");
    assert!(
        message.contains("mm long once folded") && message.contains("at least 10 mm"),
        "{message}"
    );
}

#[test]
fn the_annotation_wraps_and_never_widens_the_sheet() {
    let switch = crate::input::Source::built_in("switch").unwrap();
    for (src, sets) in [
        (switch, vec![]),
        (
            Source::reference(),
            vec!["supply.current_a=0.3".to_string()],
        ),
        (
            Source::reference(),
            vec!["supply.current_a=0.75".to_string()],
        ),
    ] {
        let b = build(&load(&src, &sets).unwrap()).unwrap();
        let cut = b.sheet.bounding_box();
        let page = b.sheet.page();
        let margin = crate::sheet::PAGE_MARGIN_MM;
        assert!(
            (page.width() - (cut.width() + 2.0 * margin)).abs() < 0.02,
            "{}: page {} mm wide for {} mm of cut",
            src.name,
            page.width(),
            cut.width()
        );
        for l in &b.sheet.labels {
            assert!(crate::sheet::label_box(l).x1 <= cut.x1 + 1e-9, "{}", l.text);
        }
    }
    let b = build(&load(&crate::input::Source::built_in("switch").unwrap(), &[]).unwrap()).unwrap();
    assert!(!b.prediction.oscillates);
    assert!(b.prediction.delay_s.is_some());
}
