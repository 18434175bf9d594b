//! Unit tests.
use super::*;
use crate::sheet::EdgeKind;

/// A w × h plate with ports `top` and `bottom` along its edges.
fn plate(w: f64, h: f64) -> Part {
    let mut p = Part::default();
    let f = p.face("plate", Contour::rect(0.0, 0.0, w, h));
    p.port("top", f, Point::new(w, h), Point::new(0.0, h));
    p.port("bottom", f, Point::new(0.0, 0.0), Point::new(w, 0.0));
    p.sites
        .push(("mid".into(), f, Point::new(w / 2.0, h / 2.0)));
    p
}

#[test]
fn a_child_lands_on_its_parents_port_with_the_fold_between() {
    let mut asm = Assembly::new("a", plate(20.0, 10.0));
    asm.attach("a", "top", "b", plate(20.0, 5.0), "bottom", 90.0, 0.0)
        .unwrap();
    let s = asm.build("t").unwrap();
    assert_eq!(s.faces.len(), 2);
    let bb = s.faces[1].outline.bounding_box();
    assert_eq!((bb.x0, bb.y0, bb.x1, bb.y1), (0.0, 10.0, 20.0, 15.0));
    assert_eq!(s.folds.len(), 1);
    let f = &s.folds[0];
    assert_eq!(f.faces, [0, 1]);
    assert_eq!(f.angle_deg, 90.0);
    assert!((f.a.distance(f.b) - 20.0).abs() < 1e-9);
    // The shared edge is the fold, nothing else is.
    let folds = s
        .classify_edges()
        .iter()
        .filter(|e| matches!(e.2, EdgeKind::Fold(_)))
        .count();
    assert_eq!(folds, 2, "the fold is an edge of both faces");
    assert_eq!(s.boundary_loops().len(), 1);
    assert!((s.area_mm2() - 300.0).abs() < 1e-6);
}

#[test]
fn a_narrower_child_splits_the_parents_edge_at_the_fold_ends() {
    let mut asm = Assembly::new("a", plate(20.0, 10.0));
    asm.attach("a", "top", "b", plate(8.0, 5.0), "bottom", -45.0, 3.0)
        .unwrap();
    let s = asm.build("t").unwrap();
    // Centred at x = 10, moved 3 mm along the parent's port (which runs
    // right to left): the child spans x = 3..11.
    let bb = s.faces[1].outline.bounding_box();
    assert_eq!((bb.x0, bb.x1), (3.0, 11.0));
    let xs: Vec<f64> = s.faces[0]
        .outline
        .vertices
        .iter()
        .filter(|v| v.p.y == 10.0)
        .map(|v| v.p.x)
        .collect();
    assert!(xs.contains(&3.0) && xs.contains(&11.0), "{xs:?}");
    assert_eq!(s.faces[0].outline.vertices.len(), 6);
}

#[test]
fn ports_that_miss_each_other_are_refused() {
    let mut asm = Assembly::new("a", plate(20.0, 10.0));
    let e = asm
        .attach("a", "top", "b", plate(8.0, 5.0), "bottom", 90.0, 30.0)
        .unwrap_err();
    assert!(matches!(e, BuildError::PortsDoNotMeet { .. }), "{e}");
    let e = asm
        .attach("a", "side", "b", plate(8.0, 5.0), "bottom", 90.0, 0.0)
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "part `a` has no port `side` (it has: top, bottom)"
    );
    let e = asm
        .attach("a", "top", "a", plate(8.0, 5.0), "bottom", 90.0, 0.0)
        .unwrap_err();
    assert!(matches!(e, BuildError::DuplicatePart(_)), "{e}");
}

#[test]
fn two_parts_on_one_port_overlap_and_the_build_says_where() {
    let mut asm = Assembly::new("a", plate(20.0, 10.0));
    asm.attach("a", "top", "b", plate(20.0, 5.0), "bottom", 90.0, 0.0)
        .unwrap();
    asm.attach("a", "top", "c", plate(10.0, 4.0), "bottom", 90.0, 0.0)
        .unwrap();
    match asm.build("t") {
        Err(BuildError::Overlap(o)) => {
            assert_eq!((o.a.as_str(), o.b.as_str()), ("b.plate", "c.plate"));
            assert!((o.area_mm2 - 40.0).abs() < 0.1, "{}", o.area_mm2);
        }
        other => panic!("expected an overlap, got {other:?}"),
    }
}

#[test]
fn the_overlap_names_both_faces_and_its_area() {
    let faces = vec![
        Face {
            part: "a".into(),
            name: "x".into(),
            outline: Contour::rect(0.0, 0.0, 10.0, 10.0),
            role: None,
        },
        Face {
            part: "b".into(),
            name: "y".into(),
            outline: Contour::rect(5.0, 5.0, 10.0, 10.0),
            role: None,
        },
        Face {
            part: "c".into(),
            name: "z".into(),
            outline: Contour::rect(10.0, 0.0, 5.0, 5.0),
            role: None,
        },
    ];
    let o = first_overlap(&faces).unwrap();
    assert_eq!((o.a.as_str(), o.b.as_str()), ("a.x", "b.y"));
    assert!((o.area_mm2 - 25.0).abs() < 1e-6, "{}", o.area_mm2);
    assert_eq!(o.at_mm, (7.5, 7.5));
    // Edge contact only: no overlap.
    assert!(first_overlap(&[faces[0].clone(), faces[2].clone()]).is_none());
}

#[test]
fn holes_go_on_the_face_that_holds_the_site() {
    let mut asm = Assembly::new("a", plate(20.0, 10.0));
    asm.attach("a", "top", "b", plate(20.0, 6.0), "bottom", 90.0, 0.0)
        .unwrap();
    asm.add_hole_at_site("tie", "b.mid", |p| Contour::circle(p, 1.0))
        .unwrap();
    let e = asm
        .add_hole_at_site("tie", "b.nowhere", |p| Contour::circle(p, 1.0))
        .unwrap_err();
    assert!(matches!(e, BuildError::UnknownSite(_)), "{e}");
    let s = asm.build("t").unwrap();
    assert_eq!(s.holes.len(), 1);
    assert_eq!(s.holes[0].face, 1);
    let c = s.holes[0].contour.bounding_box().center();
    assert!(
        (c.x - 10.0).abs() < 1e-9 && (c.y - 13.0).abs() < 1e-9,
        "{c:?}"
    );
}
