//! The folded frame and posts: where the stiffening panels land, the
//! mechanics figures a user sees in the report, and the seeded faults.

use cutfold::{build, input as template};
use glam::DVec3;

fn reference() -> build::Built {
    let d = template::load(&template::Source::reference(), &[]).unwrap();
    build::build(&d).unwrap()
}

fn with(sets: &[&str]) -> build::Built {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let d = template::load(&template::Source::reference(), &sets).unwrap();
    build::build(&d).unwrap()
}

/// Folded corners of a face.
fn corners(b: &build::Built, part: &str, face: &str) -> Vec<DVec3> {
    let i = b
        .sheet
        .face_index(part, face)
        .unwrap_or_else(|| panic!("{part}.{face}"));
    b.sheet.faces[i]
        .outline
        .vertices
        .iter()
        .map(|v| b.folded.point(i, v.p))
        .collect()
}

fn span(c: &[DVec3], f: impl Fn(&DVec3) -> f64) -> (f64, f64) {
    let v: Vec<f64> = c.iter().map(f).collect();
    (
        v.iter().cloned().fold(f64::INFINITY, f64::min),
        v.iter().cloned().fold(f64::NEG_INFINITY, f64::max),
    )
}

fn near(a: (f64, f64), b: (f64, f64)) -> bool {
    (a.0 - b.0).abs() < 1e-6 && (a.1 - b.1).abs() < 1e-6
}

#[test]
fn wall_boxes_tie_and_clamps_land_where_the_mechanics_assumes() {
    let b = reference();
    // Wall 1's beam-plane side: the plane x = 0, outside the span.
    let c = corners(&b, "frame", "wall_1_side_b");
    assert!(near(span(&c, |p| p.x), (0.0, 0.0)), "{c:?}");
    assert!(near(span(&c, |p| p.y), (20.0, 26.0)), "{c:?}");
    // Wall 2's beam-plane side likewise, beyond wall 2.
    let c = corners(&b, "frame", "wall_2_side_a");
    assert!(near(span(&c, |p| p.x), (0.0, 0.0)), "{c:?}");
    assert!(near(span(&c, |p| p.y), (-26.0, -20.0)), "{c:?}");
    // Backs 6 mm out, across the wall width.
    let c = corners(&b, "frame", "wall_1_back");
    assert!(near(span(&c, |p| p.y), (26.0, 26.0)), "{c:?}");
    assert!(near(span(&c, |p| p.x), (-16.0, 0.0)), "{c:?}");
    // Root tab on wall 1's box side; the beam in the plane x = 0 from its
    // lap through the span onto wall 2's box side.
    let c = corners(&b, "frame", "root_tab");
    assert!(near(span(&c, |p| p.x), (0.0, 0.0)));
    assert!(near(span(&c, |p| p.y), (20.0, 26.0)), "{c:?}");
    let c = corners(&b, "frame", "beam");
    assert!(near(span(&c, |p| p.x), (0.0, 0.0)));
    let (lo, hi) = span(&c, |p| p.y);
    assert!((hi - 26.0).abs() < 1e-6 && (lo - (20.0 - 40.28 - 6.0)).abs() < 1e-6);
    // The tie lies over the wall tops, from wall 1 to wall 2's box back,
    // and its tab hangs down that back's outer face.
    let c = corners(&b, "frame", "tie");
    assert!(near(span(&c, |p| p.z), (14.0, 14.0)), "{c:?}");
    assert!(near(span(&c, |p| p.y), (-26.0, 20.0)), "{c:?}");
    let c = corners(&b, "frame", "tie_tab");
    assert!(near(span(&c, |p| p.y), (-26.0, -26.0)), "{c:?}");
    assert!(near(span(&c, |p| p.z), (10.0, 14.0)), "{c:?}");
    assert!((b.folded_report.clamp_span_mm - 40.0).abs() < 1e-9);
}

#[test]
fn post_boxes_stand_on_their_tongues_toward_the_beam() {
    let b = reference();
    let right = 69.0 - 2.12;
    let c = corners(&b, "contact_right", "back");
    assert!(near(span(&c, |p| p.x), (right - 6.0, right - 6.0)), "{c:?}");
    assert!(near(span(&c, |p| p.z), (0.0, 14.0)), "{c:?}");
    let c = corners(&b, "contact_right", "front_1");
    assert!(near(span(&c, |p| p.x), (right, right)), "{c:?}");
    let c = corners(&b, "contact_left", "back");
    assert!(
        near(span(&c, |p| p.x), (-right + 6.0, -right + 6.0)),
        "{c:?}"
    );
}

#[test]
fn reference_report_meets_the_stiffness_and_preload_figures() {
    let b = reference();
    let r = cutfold::export::json::report(&b);
    let m = &r["mechanics"];
    let f = m["frame_deflection_mm"].as_f64().unwrap();
    let fa = m["frame_deflection_allowed_mm"].as_f64().unwrap();
    let pre = r["folded"]["precompression_mm"].as_f64().unwrap();
    assert!(f <= fa && fa <= 0.1 * pre + 1e-12, "{f} {fa} {pre}");
    assert!(m["post_deflection_mm"].as_f64().unwrap() <= 0.3);
    assert_eq!(m["post_deflection_allowed_mm"].as_f64(), Some(0.3));
    for a in r["folded"]["actuators"].as_array().unwrap() {
        assert!(a["preload_n"].as_f64().unwrap().abs() <= 0.01, "{a}");
        assert!((a["length_mm"].as_f64().unwrap() - 69.0).abs() < 1e-9);
    }
    assert!(
        b.mechanics.findings.is_empty(),
        "{:?}",
        b.mechanics.findings
    );
    // Zero preload keeps the paper's numbers: Eq. 2's 4.255 s.
    let eq2 = template_with("oscillator", &["model.heat=eq2"]);
    assert!((eq2.prediction.t_osc_s.unwrap() - 4.255).abs() < 1e-3);
}

#[test]
fn turning_the_stiffening_off_fails_with_the_part_and_figures() {
    let b = with(&["parts.frame.wall_box_depth_mm=0"]);
    let f = b
        .mechanics
        .findings
        .iter()
        .find(|f| f.rule == "frame-stiffness")
        .expect("frame finding");
    assert_eq!(f.part, "frame");
    assert!(
        f.message.starts_with("frame too compliant: "),
        "{}",
        f.message
    );
    assert!(
        f.message.contains("under 0.17 N, allowed 0.028 mm"),
        "{}",
        f.message
    );
    assert!(b.mechanics.findings.iter().any(|f| f.rule == "clamp"));
    let b = with(&["parts.frame.top_tie=false"]);
    assert!(b.mechanics.frame_deflection_mm > 0.028);
    let b = with(&["parts.contact_right.box_depth_mm=0"]);
    let f = b
        .mechanics
        .findings
        .iter()
        .find(|f| f.rule == "post-stiffness")
        .expect("post finding");
    assert_eq!(f.part, "contact_right");
    assert!(b.mechanics.post_deflection_mm > 1.0);
}

#[test]
fn a_short_tie_preloads_the_actuator_and_lowers_the_threshold() {
    // Tied 2.12 mm short of the anchors: the accident.
    let b = with(&["actuator.tie_length_mm=66.88"]);
    let a = &b.folded_report.actuators[0];
    assert!((a.stretch_mm - 2.12).abs() < 1e-9);
    let k = 0.28 * 69.0 / 66.88;
    assert!((a.preload_n - k * 2.12).abs() < 1e-9);
    let n = b.inputs.halves[0].n_n;
    // N = F_snap − k (w_snap − w_rise) − preload, k at the tied length.
    assert!((n - (0.42 + k * 1.23 - k * 2.12)).abs() < 1e-9, "{n}");
    assert!(b.prediction.i_min_a.unwrap() < 0.3);
}

fn tpl(name: &str) -> String {
    format!("{}/templates/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

fn template_with(name: &str, sets: &[&str]) -> build::Built {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let src = template::Source::from_file(&tpl(name)).unwrap();
    build::build(&template::load(&src, &sets).unwrap()).unwrap()
}

#[test]
fn a_blade_wider_than_its_slot_is_named_with_its_figures() {
    // The swimmer as it was: a 12 mm blade and a 9 mm guide slot.
    let b = template_with("swimmer", &["parts.osc.frame.slot_length_mm=9"]);
    let f = b
        .assembly
        .iter()
        .find(|f| f.rule == "slot-fit")
        .expect("slot finding");
    assert_eq!(f.part, "paddle");
    assert!(
        f.message.contains(
            "widest section (12.00 mm, face blade) does not pass osc.frame's 9.00 mm guide_slot"
        ),
        "{}",
        f.message
    );
    // The template's slot is sized from the blade.
    assert!(template_with("swimmer", &[]).assembly.is_empty());
    let b = template_with("stirrer", &["parts.agitator.blade_width_mm=20"]);
    assert!(b
        .assembly
        .iter()
        .any(|f| f.rule == "slot-fit" && f.part == "agitator"));
}

#[test]
fn stabilizers_placed_off_centre_are_named() {
    let src = template::Source::from_file(&tpl("swimmer")).unwrap();
    let mut d = template::load(&src, &[]).unwrap();
    let j = d
        .joins
        .iter_mut()
        .find(|j| j.child.starts_with("stab_bottom_right"))
        .unwrap();
    j.offset_mm = 40.0;
    let b = build::build(&d).unwrap();
    let f = b
        .assembly
        .iter()
        .find(|f| f.rule == "symmetry")
        .expect("symmetry finding");
    assert_eq!(f.part, "stab_bottom_right");
    assert!(f.message.contains("differ by 5.00 mm"), "{}", f.message);
}

#[test]
fn every_template_passes_the_mechanics_and_assembly_checks() {
    for name in [
        "oscillator",
        "switch",
        "asymmetric-oscillator",
        "swimmer",
        "led-flasher",
        "stirrer",
    ] {
        let b = template_with(name, &[]);
        assert!(
            b.mechanics.findings.is_empty(),
            "{name}: {:?}",
            b.mechanics.findings
        );
        assert!(b.assembly.is_empty(), "{name}: {:?}", b.assembly);
        assert!(b.mechanics.frame_deflection_mm <= b.mechanics.frame_deflection_allowed_mm);
        assert!(b.mechanics.post_deflection_mm <= 0.3);
        for a in &b.folded_report.actuators {
            assert!(a.preload_n.abs() <= 0.01, "{name}: {a:?}");
        }
    }
}

#[test]
fn check_fails_seeded_faults_with_exit_1_naming_the_part() {
    for (name, set, want) in [
        (
            "swimmer",
            "parts.osc.frame.slot_length_mm=9",
            "[slot-fit] paddle",
        ),
        (
            "oscillator",
            "parts.frame.wall_box_depth_mm=0",
            "[frame-stiffness] frame",
        ),
        (
            "oscillator",
            "parts.contact_left.box_depth_mm=0",
            "[post-stiffness] contact_left",
        ),
    ] {
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_cutfold"))
            .args(["check", &tpl(name), "--set", set])
            .output()
            .unwrap();
        let text =
            String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{name} {set}: {text}");
        assert!(text.contains(want), "{name} {set}: {text}");
    }
    // Every template in the repository passes as it stands.
    for entry in std::fs::read_dir(format!("{}/templates", env!("CARGO_MANIFEST_DIR"))).unwrap() {
        let path = entry.unwrap().path();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_cutfold"))
            .arg("check")
            .arg(&path)
            .output()
            .unwrap();
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}: {}",
            path.display(),
            String::from_utf8_lossy(&o.stdout)
        );
    }
}

#[test]
fn a_contact_folded_onto_the_base_collides_with_it_in_both_states() {
    let mut d = template::Design::reference();
    let j = d
        .joins
        .iter_mut()
        .find(|j| j.child.starts_with("contact_right"))
        .unwrap();
    j.fold_deg = 150.0;
    let b = build::build(&d).unwrap();
    let hits: Vec<_> = b
        .assembly
        .iter()
        .filter(|f| f.rule == "collision")
        .collect();
    assert!(
        hits.iter()
            .any(|f| f.part.starts_with("contact_right") || f.message.contains("contact_right")),
        "{hits:?}"
    );
    assert!(
        hits.iter().any(|f| f.message.contains("frame.base")),
        "{hits:?}"
    );
    for s in ["state_1", "state_2"] {
        assert!(hits.iter().any(|f| f.message.contains(s)), "{s}: {hits:?}");
    }
    // The reference has none.
    assert!(reference().assembly.is_empty());
}

#[test]
fn the_beam_midpoint_sits_at_the_rise_either_side_of_the_span_line() {
    for name in ["oscillator", "switch", "swimmer"] {
        let b = template_with(name, &[]);
        let h = b.folded_report.rise_mm;
        assert_eq!(b.states.len(), 2);
        let mut offs = Vec::new();
        for st in &b.states {
            let beam = st.faces.iter().find(|f| f.face == "beam").unwrap();
            // The vertex nearest the span's midpoint, on the strip's edge.
            let mid = b.beam.root + b.beam.dir * (b.beam.span_mm / 2.0);
            let v = beam
                .vertices
                .iter()
                .min_by(|p, q| {
                    let d = |x: &DVec3| (*x - mid).dot(b.beam.dir).abs();
                    d(p).total_cmp(&d(q))
                })
                .unwrap();
            let off = (*v - mid).dot(b.beam.normal);
            assert!(
                (off.abs() - h).abs() < 0.05,
                "{name} {}: {off} vs {h}",
                st.name
            );
            offs.push(off);
        }
        assert!(
            offs[0] * offs[1] < 0.0,
            "{name}: both states on one side {offs:?}"
        );
    }
}

#[test]
fn the_build_sheet_ties_what_the_geometry_needs() {
    let md = cutfold::export::buildsheet::to_string(&reference());
    assert!(
        md.contains("tie 69.00 mm between the knots; the anchors are then 69.00 mm apart, so it is taut with no preload"),
        "{md}"
    );
    let md = cutfold::export::buildsheet::to_string(&with(&["actuator.tie_length_mm=66.88"]));
    assert!(md.contains("66.88 mm between knots"), "{md}");
    assert!(
        md.contains("a 2.12 mm stretch that preloads it by 0.612 N"),
        "{md}"
    );
}
