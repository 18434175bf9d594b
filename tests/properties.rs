//! Property tests over the documented parameter ranges.

use cutfold::build::build;
use cutfold::input::{load, Source};
use proptest::prelude::*;

fn sets(v: &[(&str, f64)]) -> Vec<String> {
    v.iter().map(|(k, x)| format!("{k}={x}")).collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, .. ProptestConfig::default() })]

    #[test]
    fn any_documented_design_builds_one_clean_sheet(
        span in 20.0f64..80.0,
        excess in 0.05f64..1.5,
        width in 4.0f64..14.0,
        wall_extra in 1.0f64..8.0,
        // Switch 1's contact clears wall 2's box (32 mm) plus the rise.
        l1 in 42.0f64..150.0,
        l2 in 34.0f64..150.0,
        bias in 5.0f64..90.0,
        current in 0.05f64..3.0,
        fold in prop_oneof![Just(90.0f64), 85.0f64..95.0],
    ) {
        let s = sets(&[
            ("parts.frame.span_mm", span),
            ("parts.frame.flat_length_mm", span + excess),
            ("parts.frame.beam_width_mm", width),
            ("parts.frame.wall_height_mm", 2.0 + width + wall_extra),
            ("parts.frame.wall_fold_deg", fold),
            ("actuator.length_mm", l1),
            ("actuator.second_length_mm", l2),
            ("parts.contact_right.bias_deg", bias),
            ("supply.current_a", current),
        ]);
        // Contacts must clear the taller beam: scale them with it.
        let z = 2.0 + width / 2.0;
        let mut s = s;
        for c in ["contact_left", "contact_right"] {
            s.push(format!("parts.{c}.post_height_mm={}", z + 7.0));
            s.push(format!("parts.{c}.flap_length_mm={}", 10.5));
        }
        let d = load(&Source::reference(), &s).expect("in-range values load");
        let b = build(&d).expect("in-range values build");
        // One connected sheet, designed lengths recovered from the fold.
        let outlines = b.sheet.boundary_loops().iter().filter(|c| c.is_ccw()).count();
        prop_assert_eq!(outlines, 1);
        // Upright walls keep the actuators level: the folded anchor
        // distance is the designed length. Tilted walls move the beam.
        if fold == 90.0 {
            let a = &b.folded_report.actuators;
            prop_assert!((a[0].length_mm - l1).abs() < 0.01);
            prop_assert!((a[1].length_mm - l2).abs() < 0.01);
            prop_assert!((b.folded_report.clamp_span_mm - span).abs() < 0.01);
        }
        let p = &b.prediction;
        if let Some(i) = p.i_min_a {
            prop_assert!(i.is_finite() && i > 0.0);
        } else {
            prop_assert!(!p.oscillates);
        }
        if let Some(t) = p.t_osc_s {
            prop_assert!(t.is_finite() && t > 0.0);
            prop_assert!(p.oscillates);
        } else {
            prop_assert!(!p.reasons.is_empty());
        }
        let json = cutfold::export::json::to_string(&b);
        prop_assert!(!json.contains("NaN") && !json.contains("inf"));
    }

    #[test]
    fn out_of_range_values_name_their_key(v in prop_oneof![-1e6f64..9.99, 500.01f64..1e6]) {
        let s = vec![format!("actuator.length_mm={v}")];
        let e = load(&Source::reference(), &s).unwrap_err().to_string();
        prop_assert!(e.contains("actuator.length_mm") && e.contains("from 10 to 500"), "{}", e);
    }

    #[test]
    fn period_falls_as_current_rises(i in 0.545f64..0.629) {
        // Inside the window [0.5389, 0.635] A of the default model.
        let t = |i: f64| {
            let d = load(&Source::reference(), &[format!("supply.current_a={i}")]).unwrap();
            build(&d).unwrap().prediction.t_osc_s.unwrap()
        };
        prop_assert!(t(i) > t(i + 0.005));
    }
}
