//! The application templates: swimmer, LED display, stirrer, single switch,
//! asymmetric oscillator.

mod common;
use cutfold::export::{self, dxf::Version, Options};
use proptest::prelude::*;

fn tpl(name: &str) -> String {
    format!("{}/templates/{name}.toml", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn every_template_builds_clean_and_reads_back() {
    let names: Vec<String> = common::templates();
    assert!(names.len() >= 6, "{names:?}");
    for t in names {
        let b = common::template(&t, &[]);
        assert!(
            b.prediction.warnings.is_empty(),
            "{t}: {:?}",
            b.prediction.warnings
        );
        assert!(b.prediction.works(), "{t}: {:?}", b.prediction.reasons);
        assert!(
            b.folded.unreached.is_empty(),
            "{t}: faces not reached by folds"
        );
        let outlines = b
            .sheet
            .boundary_loops()
            .iter()
            .filter(|c| c.is_ccw())
            .count();
        assert_eq!(outlines, 1, "{t}: one connected sheet");
        // Designed lengths recovered from the folded state.
        assert!((b.folded_report.clamp_span_mm - 40.0).abs() < 0.01, "{t}");
        let want = [
            b.design.actuator.length_mm,
            b.design
                .actuator
                .second_length_mm
                .unwrap_or(b.design.actuator.length_mm),
        ];
        for (k, a) in b.folded_report.actuators.iter().enumerate() {
            assert!((a.length_mm - want[k]).abs() < 0.01, "{t}: {a:?}");
        }
        let bytes = export::dxf::to_bytes(&b, Version::R2000).unwrap();
        dxf::Drawing::load(&mut bytes.as_slice()).unwrap_or_else(|e| panic!("{t}: {e}"));
        let svg = export::svg::to_string(&b, &Options::default());
        resvg::usvg::Tree::from_str(&svg, &export::png::usvg_options())
            .unwrap_or_else(|e| panic!("{t}: {e}"));
    }
}

#[test]
fn led_panel_has_49_sites_split_as_the_poses_say() {
    let b = common::template(&tpl("led-flasher"), &[]);
    assert_eq!(b.folded_report.led_sites, 49);
    let pattern = cutfold::components::led_panel::LedPanel::default();
    assert_eq!(b.folded_report.led_arrays, pattern.counts());
    let sites = b
        .sheet
        .sites
        .iter()
        .filter(|s| s.name.starts_with("panel.led"))
        .count();
    assert_eq!(sites, 49);
    let legs = b.sheet.holes.iter().filter(|h| h.part == "panel").count();
    assert_eq!(legs, 98);
    let json = export::json::report(&b);
    assert_eq!(json["folded"]["led_sites"], 49);
    // Another figure is data.
    let b = common::template(
        &tpl("led-flasher"),
        &[
            "parts.panel.pose_1=[\"o.\", \".o\"]",
            "parts.panel.pose_2=[\"oo\"]",
        ],
    );
    assert_eq!(b.folded_report.led_arrays, [2, 2]);
}

#[test]
fn bad_led_pattern_names_the_row() {
    let src = cutfold::input::Source::from_file(&tpl("led-flasher")).unwrap();
    let d = cutfold::input::load(&src, &["parts.panel.pose_2=[\"oxo\"]".into()]).unwrap();
    let e = cutfold::build::build(&d).unwrap_err().to_string();
    assert!(
        e.contains("parts.panel.pose_2[0]") && e.contains("'x'"),
        "{e}"
    );
}

#[test]
fn single_switch_reports_its_delay() {
    let b = common::template(&tpl("switch"), &[]);
    assert!(!b.prediction.oscillates && b.prediction.t_osc_s.is_none());
    let t = b.prediction.delay_s.unwrap();
    let half = b.inputs.actuators[0]
        .pull_from_ambient_s(b.inputs.halves[0].n_n, 0.6)
        .unwrap();
    assert!((t - half).abs() < 1e-9);
    assert_eq!(b.folded_report.actuators.len(), 1);
}

#[test]
fn asymmetric_oscillator_has_unequal_halves() {
    let b = common::template(&tpl("asymmetric-oscillator"), &[]);
    let [h1, h2] = b.prediction.half_periods_s.unwrap();
    assert!(h2 > h1 * 1.1, "{h1} {h2}");
    let duty = b.prediction.duty_cycle.unwrap();
    assert!((duty - h1 / (h1 + h2)).abs() < 1e-12 && duty < 0.5);
    assert_eq!(b.inputs.sources["w_snap_back"], "measured");
}

#[test]
fn swimmer_paddle_hangs_through_the_slot() {
    let b = common::template(&tpl("swimmer"), &[]);
    let i = b.sheet.face_index("paddle", "blade").unwrap();
    let slot = b
        .sheet
        .holes
        .iter()
        .find(|h| h.name == "guide_slot")
        .unwrap();
    let c = slot.contour.bounding_box().center();
    // The blade ends up below the base (z < 0), under the slot.
    let pts: Vec<_> = b.sheet.faces[i]
        .outline
        .vertices
        .iter()
        .map(|v| b.folded.point(i, v.p))
        .collect();
    assert!(pts.iter().all(|p| p.z < 0.0), "{pts:?}");
    assert!(
        pts.iter().all(|p| (p.x - c.x).abs() < 1e-6),
        "blade in the slot's plane"
    );
}

#[test]
fn build_writes_the_folded_shape_and_a_build_sheet() {
    let b = common::template(&tpl("swimmer"), &[]);
    let obj = export::obj::to_string(&b);
    let v = obj.lines().filter(|l| l.starts_with("v ")).count();
    let f = obj.lines().filter(|l| l.starts_with("f ")).count();
    // Every face as triangles (holes respected).
    let tris: usize = b.states[0].faces.iter().map(|f| f.triangles.len()).sum();
    assert_eq!(f, tris);
    assert!(f >= b.sheet.faces.len());
    for l in obj.lines().filter(|l| l.starts_with("f ")) {
        for idx in l.split_whitespace().skip(1) {
            let k: usize = idx.parse().unwrap();
            assert!(k >= 1 && k <= v);
        }
    }
    let md = export::buildsheet::to_string(&b);
    for s in [
        "Bill of materials",
        "Fold order",
        "Wiring",
        "CSCP actuator",
        "4.240 s",
    ] {
        assert!(md.contains(s), "build sheet lacks {s}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, .. ProptestConfig::default() })]

    #[test]
    fn swimmer_parameters_in_range_give_clean_sheets(
        blade in 6.0f64..16.0,
        blade_len in 6.0f64..14.0,
        // No fence, or one of at least 0.5 mm (a sliver cannot be cut).
        fence in prop_oneof![Just(0.0f64), 0.5f64..4.0],
        fin in 4.0f64..14.0,
        bumper in 0.0f64..8.0,
        // The top stabilizers sit on the 14 mm end edges beside the tongues.
        stab_w in 8.0f64..14.0,
    ) {
        let sets = [
            format!("parts.paddle.blade_width_mm={blade}"),
            format!("parts.paddle.blade_length_mm={blade_len}"),
            format!("parts.paddle.fence_mm={fence}"),
            format!("parts.stab_bottom_left.fin_mm={fin}"),
            format!("parts.stab_bottom_left.bumper_mm={bumper}"),
            format!("parts.stab_top_left.width_mm={stab_w}"),
        ];
        let refs: Vec<&str> = sets.iter().map(|s| s.as_str()).collect();
        let src = cutfold::input::Source::from_file(&tpl("swimmer")).unwrap();
        let d = cutfold::input::load(&src, &sets).unwrap();
        match cutfold::build::build(&d) {
            Ok(b) => {
                let outlines = b.sheet.boundary_loops().iter().filter(|c| c.is_ccw()).count();
                prop_assert_eq!(outlines, 1);
                prop_assert!(b.prediction.oscillates);
            }
            // A paddle too big for its notch must say so, naming parts.
            Err(e) => {
                let m = e.to_string();
                prop_assert!(m.contains("overlap") && m.contains("paddle."), "{} {:?}", m, refs);
            }
        }
    }
}
