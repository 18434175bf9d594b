use super::*;
use crate::sheet::conductor::{pad, route, Side};

fn reference() -> crate::build::Built {
    let d = crate::input::load(&crate::input::Source::reference(), &[]).unwrap();
    crate::build::build(&d).unwrap()
}

#[test]
fn each_state_closes_one_switch_and_powers_its_actuator() {
    let b = reference();
    let c = &b.circuit;
    assert_eq!(c.states.len(), 2);
    for (k, s) in c.states.iter().enumerate() {
        assert_eq!(s.closed, vec![k as u32 + 1], "{}", s.name);
        assert_eq!(s.powered, vec![format!("anchors.actuator_{}", k + 1)]);
    }
    assert!(c.shorts.is_empty(), "{:?}", c.shorts);
    assert!(b.circuit_findings.is_empty(), "{:?}", b.circuit_findings);
}

#[test]
fn the_pads_meet_on_the_sides_the_fold_brings_together() {
    let b = reference();
    for c in &b.circuit.contacts {
        // The flap folds back (mountain) onto the post: backs meet.
        assert_eq!(c.facing, [Some(Side::Back), Some(Side::Back)]);
        assert_eq!(c.sides, [Side::Back, Side::Back]);
        // 6 mm pads less the bare ring round the 2 mm pass hole.
        let ring = std::f64::consts::PI * (1.0f64 + 0.7).powi(2);
        assert!(
            (c.overlap_mm2 - (36.0 - ring)).abs() < 0.3,
            "{}",
            c.overlap_mm2
        );
    }
}

#[test]
fn copper_across_another_net_is_a_short_and_lone_copper_floats() {
    let b = reference();
    let mut sheet = b.sheet.clone();
    let gnd = sheet.conductors.pad("contact_right", "post_pad").unwrap();
    let g = sheet.conductors.pads[gnd].clone();
    let c = g.outline.bounding_box();
    sheet.conductors.routes.push(route(
        "V+",
        &[
            kurbo::Point::new(c.x0 - 1.0, c.y0 + 0.5),
            kurbo::Point::new(c.x1 + 1.0, c.y0 + 0.5),
        ],
        g.side,
        0.8,
    ));
    let mut lone = pad(
        "lone",
        "GND",
        g.face,
        crate::geom::Contour::rect(c.x0, c.y0 - 30.0, 1.0, 1.0),
        Side::Top,
    );
    lone.part = "contact_right".into();
    sheet.conductors.pads.push(lone);
    let (circuit, findings) = analyse(&sheet, &b.states);
    assert!(circuit
        .shorts
        .iter()
        .any(|s| s.nets.contains(&"GND".to_string()) && s.nets.contains(&"V+".to_string())));
    assert!(findings
        .iter()
        .any(|f| f.rule == Rule::Floating && f.message.contains("contact_right.lone")));
}
