//! The period model against the paper's numbers (BRIEF.md §2).

mod common;
use common::reference;

/// Eq. 2's period (the paper's model; reported whatever the verdict).
fn t(sets: &[&str]) -> f64 {
    reference(sets).prediction.t_osc_eq2_s.expect("pulls")
}

#[test]
fn reference_period_and_threshold() {
    let b = reference(&["model.heat=eq2"]);
    let p = &b.prediction;
    assert!(
        (p.t_osc_s.unwrap() - 4.255).abs() < 0.001,
        "{:?}",
        p.t_osc_s
    );
    assert!(
        (p.i_min_a.unwrap() - 0.5389).abs() < 0.001,
        "{:?}",
        p.i_min_a
    );
    assert!(p.oscillates);
    assert!(p.reasons.is_empty());
    let n = b.inputs.halves[0].n_n;
    assert!((n - 0.7644).abs() < 1e-9, "N = {n}");
}

#[test]
fn the_default_model_is_close_to_eq2_and_nearer_the_measurements() {
    // Leftover heat with cooling three times faster than heating.
    let p = reference(&[]).prediction;
    assert_eq!(p.model, cutfold::input::HeatModel::Leftover);
    assert!(
        (p.t_osc_s.unwrap() - 4.240).abs() < 0.001,
        "{:?}",
        p.t_osc_s
    );
    assert!((p.t_osc_eq2_s.unwrap() - 4.255).abs() < 0.001);
    let t63 = reference(&["supply.current_a=0.63"])
        .prediction
        .t_osc_s
        .unwrap();
    assert!((t63 - 3.368).abs() < 0.001, "{t63}");
}

#[test]
fn periods_across_the_current_window() {
    assert!((t(&["supply.current_a=0.54"]) - 14.27).abs() < 0.02);
    assert!((t(&["supply.current_a=0.63"]) - 3.406).abs() < 0.005);
}

#[test]
fn longer_actuator_acts_only_through_k() {
    assert!((t(&["actuator.length_mm=100"]) - 3.066).abs() < 0.005);
}

#[test]
fn water_preset_reproduces_the_underwater_point() {
    let p = t(&["environment.preset=water", "supply.current_a=1.58"]);
    assert!((p - 1.21).abs() < 1.21 * 0.02, "{p}");
    let lambda = cutfold::model::water_lambda_w_per_c();
    assert!((lambda - 0.195).abs() < 0.001, "{lambda}");
}

#[test]
fn under_threshold_builds_but_says_why_not() {
    let b = reference(&["supply.current_a=0.50"]);
    let p = &b.prediction;
    assert!(!p.oscillates);
    assert!(p.t_osc_s.is_none());
    assert!(p
        .reasons
        .iter()
        .any(|r| r.contains("below the threshold") && r.contains("0.5389")));
    assert!(b
        .sheet
        .labels
        .iter()
        .any(|l| l.text.contains("WILL NOT OSCILLATE")));
}

#[test]
fn folded_state_gives_the_designed_lengths() {
    let b = reference(&[]);
    let f = &b.folded_report;
    assert!((f.clamp_span_mm - 40.0).abs() < 0.01, "{}", f.clamp_span_mm);
    for a in &f.actuators {
        assert!((a.length_mm - 69.0).abs() < 0.01, "{a:?}");
    }
    let b = reference(&["actuator.length_mm=80"]);
    for a in &b.folded_report.actuators {
        assert!((a.length_mm - 80.0).abs() < 0.01, "{a:?}");
    }
}

#[test]
fn tilted_walls_shorten_the_span_and_change_the_period() {
    let straight = reference(&["supply.current_a=0.65"]);
    let tilted = reference(&["supply.current_a=0.65", "parts.frame.wall_fold_deg=90.2"]);
    assert!(tilted.folded_report.clamp_span_mm < straight.folded_report.clamp_span_mm - 0.02);
    // More precompression: a higher arch, a larger snap force: a slower pull.
    let eq2 = |b: &cutfold::build::Built| b.prediction.t_osc_eq2_s.unwrap();
    assert!(eq2(&tilted) > eq2(&straight));
}

#[test]
fn beam_not_precompressed_is_not_bistable() {
    let b = reference(&["parts.frame.flat_length_mm=40.0"]);
    assert!(!b.prediction.oscillates);
    assert!(b
        .prediction
        .reasons
        .iter()
        .any(|r| r.contains("not bistable")));
    // No current can make it work: no threshold, no window, even with
    // measured snap values that would need a positive force.
    for sets in [
        &["parts.frame.flat_length_mm=40.0"][..],
        &[
            "parts.frame.flat_length_mm=40.0",
            "beam.w_rise_mm=-2.12",
            "beam.w_snap_mm=-0.89",
            "beam.f_snap_n=0.42",
        ][..],
    ] {
        let p = reference(sets).prediction;
        assert_eq!(
            p.limit,
            Some(cutfold::model::Reason::NotBistable),
            "{sets:?}"
        );
        assert_eq!((p.i_min_a, p.window_a), (None, None), "{sets:?}");
    }
}

#[test]
fn measured_values_override_geometry() {
    let b = reference(&["beam.w_snap_mm=-1.0", "beam.f_snap_n=0.5"]);
    assert_eq!(b.inputs.sources["w_snap"], "measured");
    assert_eq!(b.inputs.sources["w_rise"], "geometry");
    let h = b.inputs.halves[0];
    assert!((h.n_n - (0.5 + 0.28 * (-1.0 + 2.12))).abs() < 1e-9);
}
