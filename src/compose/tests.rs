//! Unit tests.
use super::*;
use crate::sheet::{EdgeKind, FaceRole};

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
    assert_eq!((s.holes[0].part.as_str(), s.holes[0].face), ("b", 1));
    let c = s.holes[0].contour.bounding_box().center();
    assert!(
        (c.x - 10.0).abs() < 1e-9 && (c.y - 13.0).abs() < 1e-9,
        "{c:?}"
    );
}

/// A 20 × 10 two-face flap: `base` (y 0..5) and `lid` (y 5..10) with a
/// 30° fold between them (along the lid's edge), hinged along the base's bottom edge, with a
/// 10 mm `tip` port in the middle of the lid's top edge, a `knob` site and
/// an `UP` label on the lid, and the lid marked as the beam.
fn flap() -> Part {
    let mut p = Part::default();
    let base = p.face("base", Contour::rect(0.0, 0.0, 20.0, 5.0));
    let lid = p.face("lid", Contour::rect(0.0, 5.0, 20.0, 5.0));
    p.fold(
        [lid, base],
        Point::new(0.0, 5.0),
        Point::new(20.0, 5.0),
        30.0,
    );
    p.port("hinge", base, Point::new(0.0, 0.0), Point::new(20.0, 0.0));
    p.port("tip", lid, Point::new(15.0, 10.0), Point::new(5.0, 10.0));
    p.sites.push(("knob".into(), lid, Point::new(10.0, 7.5)));
    p.labels.push(("UP".into(), Point::new(10.0, 7.5), 3.0));
    p.role(lid, FaceRole::Beam);
    p
}

#[test]
fn a_chain_of_parts_numbers_faces_folds_sites_and_labels_in_sheet_order() {
    // a (face 0), b on a's top (faces 1, 2), c turned round onto b's tip by
    // its own tip (faces 3, 4: its lid against b's lid).
    let mut asm = Assembly::new("a", plate(20.0, 10.0));
    asm.attach("a", "top", "b", flap(), "hinge", 90.0, 0.0)
        .unwrap();
    asm.attach("b", "tip", "c", flap(), "tip", -60.0, 0.0)
        .unwrap();
    assert_eq!(asm.part_names(), ["a", "b", "c"]);
    // c's hinge, turned half round, runs right to left along y = 30.
    let h = asm.port("c", "hinge").unwrap();
    assert_eq!((h.a, h.b), (Point::new(20.0, 30.0), Point::new(0.0, 30.0)));
    assert_eq!(h.length_mm(), 20.0);
    let sites: Vec<(String, usize, Point)> = asm
        .sites()
        .into_iter()
        .map(|s| (s.name, s.face, s.at))
        .collect();
    assert_eq!(
        sites,
        [
            ("a.mid".to_string(), 0, Point::new(10.0, 5.0)),
            ("b.knob".to_string(), 2, Point::new(10.0, 17.5)),
            ("c.knob".to_string(), 4, Point::new(10.0, 22.5)),
        ]
    );
    asm.add_hole_at_site("tie", "c.knob", |p| Contour::circle(p, 1.0))
        .unwrap();
    let s = asm.build("chain").unwrap();
    assert_eq!(s.design, "chain");
    let faces: Vec<(String, String, Option<FaceRole>)> = s
        .faces
        .iter()
        .map(|f| (f.part.clone(), f.name.clone(), f.role))
        .collect();
    let f = |p: &str, n: &str, r| (p.to_string(), n.to_string(), r);
    assert_eq!(
        faces,
        [
            f("a", "plate", None),
            f("b", "base", None),
            f("b", "lid", Some(FaceRole::Beam)),
            f("c", "base", None),
            f("c", "lid", Some(FaceRole::Beam)),
        ]
    );
    let bb = |i: usize| {
        let b = s.faces[i].outline.bounding_box();
        (b.x0, b.y0, b.x1, b.y1)
    };
    assert_eq!(bb(3), (0.0, 25.0, 20.0, 30.0));
    assert_eq!(bb(4), (0.0, 20.0, 20.0, 25.0));
    // The parts' own folds first, then the joins, each with its faces,
    // its line in sheet coordinates and its angle.
    let folds: Vec<([usize; 2], Point, Point, f64, &str)> = s
        .folds
        .iter()
        .map(|f| (f.faces, f.a, f.b, f.angle_deg, f.part.as_str()))
        .collect();
    let p = Point::new;
    assert_eq!(
        folds,
        [
            ([2, 1], p(0.0, 15.0), p(20.0, 15.0), 30.0, "b"),
            ([4, 3], p(20.0, 25.0), p(0.0, 25.0), 30.0, "c"),
            ([0, 1], p(20.0, 10.0), p(0.0, 10.0), 90.0, "b"),
            ([2, 4], p(15.0, 20.0), p(5.0, 20.0), -60.0, "c"),
        ]
    );
    assert_eq!(s.holes.len(), 1);
    assert_eq!((s.holes[0].part.as_str(), s.holes[0].face), ("c", 4));
    let c = s.holes[0].contour.bounding_box().center();
    assert!(c.distance(p(10.0, 22.5)) < 1e-9, "{c:?}");
    // "UP" at 3 mm: a box 2 × 0.6 × 3 = 3.6 mm wide centred on the knob.
    let at: Vec<Point> = s.labels.iter().map(|l| l.at).collect();
    assert_eq!(at, [p(8.2, 16.0), p(8.2, 21.0)]);
}

#[test]
fn a_child_turns_to_meet_its_parents_port() {
    // The child's port is its left edge, running down: a quarter turn
    // anticlockwise lays it along the parent's top edge, the child above.
    let mut child = Part::default();
    let f = child.face("wing", Contour::rect(0.0, 0.0, 5.0, 8.0));
    child.port("root", f, Point::new(0.0, 8.0), Point::new(0.0, 0.0));
    let mut asm = Assembly::new("a", plate(20.0, 10.0));
    asm.attach("a", "top", "w", child, "root", 90.0, 0.0)
        .unwrap();
    let s = asm.build("t").unwrap();
    let b = s.faces[1].outline.bounding_box();
    assert_eq!((b.x0, b.y0, b.x1, b.y1), (6.0, 10.0, 14.0, 15.0));
}

#[test]
fn a_fold_across_a_face_is_refused() {
    // Both ends on the face's corners, but the line runs through it.
    let mut p = Part::default();
    let a = p.face("left", Contour::rect(0.0, 0.0, 10.0, 10.0));
    let b = p.face("right", Contour::rect(10.0, 0.0, 10.0, 10.0));
    p.fold([a, b], Point::new(0.0, 0.0), Point::new(10.0, 10.0), 90.0);
    let e = Assembly::new("x", p).build("t").unwrap_err();
    assert_eq!(
        e.to_string(),
        "fold 0 of part `x` is not an edge of face x.left"
    );
}

#[test]
fn a_face_turned_inside_out_is_named() {
    let mut p = plate(20.0, 10.0);
    assert_eq!(p.inside_out_face(), None);
    p.face("flipped", Contour::rect(0.0, 20.0, 5.0, 5.0).reversed());
    p.face("flat", Contour::rect(0.0, 30.0, 5.0, 0.0));
    assert_eq!(p.inside_out_face(), Some("flipped"));
}

#[test]
fn an_overlap_below_a_hundredth_of_a_square_millimetre_is_noise() {
    let face = |name: &str, x: f64| Face {
        part: "p".into(),
        name: name.into(),
        outline: Contour::rect(x, 0.0, 10.0, 5.0),
        role: None,
    };
    // 1 µm × 5 mm = 0.005 mm²: flattening noise, not an overlap.
    assert!(first_overlap(&[face("x", 0.0), face("y", 9.999)]).is_none());
    // 10 µm × 5 mm = 0.05 mm²: reported with its area.
    let o = first_overlap(&[face("x", 0.0), face("y", 9.99)]).unwrap();
    assert!((o.area_mm2 - 0.05).abs() < 1e-6, "{}", o.area_mm2);
}
