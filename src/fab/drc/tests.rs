//! Unit tests.
use super::*;
use crate::sheet::{Face, Fold, Hole};

use crate::sheet::test_util::face;

fn sheet(faces: Vec<Face>) -> Sheet {
    crate::sheet::test_util::sheet_of("t", faces)
}

/// A 20 × 20 mm face with one hole `h`.
fn square_with_hole(contour: Contour) -> Sheet {
    let mut s = sheet(vec![face("a", Contour::rect(0.0, 0.0, 20.0, 20.0))]);
    s.holes.push(Hole {
        part: "p".into(),
        name: "h".into(),
        face: 0,
        contour,
    });
    s
}

fn rules(s: &Sheet, profile: &Profile) -> Vec<(Rule, String)> {
    check(s, profile, None)
        .into_iter()
        .map(|f| (f.rule, f.message))
        .collect()
}

#[test]
fn a_plain_rectangle_passes() {
    let s = sheet(vec![face("a", Contour::rect(0.0, 0.0, 20.0, 10.0))]);
    assert!(rules(&s, &Profile::default()).is_empty());
}

#[test]
fn a_strip_narrower_than_the_minimum_is_measured() {
    // 0.5 mm wide: passes plain (0.3 mm), fails blade (0.8 mm).
    let s = sheet(vec![face("a", Contour::rect(0.0, 0.0, 20.0, 0.5))]);
    assert!(rules(&s, &Profile::default()).is_empty());
    let r = rules(&s, &Profile::built_in("blade").unwrap());
    assert_eq!(r.len(), 1, "{r:?}");
    assert_eq!(r[0].0, Rule::NarrowFeature);
    assert!(r[0].1.contains("0.500 mm across"), "{}", r[0].1);
}

#[test]
fn a_notch_leaves_its_neck_width() {
    // A 10 × 10 square with a slit from the top leaving a 0.2 mm neck:
    // the narrowest width is the slit's 0.2 mm, not the square's 10.
    let pts = [
        (0.0, 0.0),
        (10.0, 0.0),
        (10.0, 10.0),
        (5.1, 10.0),
        (5.1, 2.0),
        (4.9, 2.0),
        (4.9, 10.0),
        (0.0, 10.0),
    ]
    .map(|(x, y)| Point::new(x, y));
    let (w, at) = narrowest(&Contour::polygon(&pts)).unwrap();
    assert!((w - 0.2).abs() < 1e-9, "{w}");
    assert!((at.x - 5.0).abs() <= 0.11 && at.y >= 2.0, "{at:?}");
}

#[test]
fn a_contour_crossing_itself_through_its_closing_segment_is_found() {
    // A square with a tail: the closing segment, from (0, 10) back to the
    // start at (5, −5), crosses the bottom edge at (10/3, 0). With points
    // along the tail, the bottom edge is the sixth segment of nine.
    let tail = [(5.0, -5.0), (0.0, 0.0)];
    let long_tail = [
        (5.0, -5.0),
        (4.0, -4.0),
        (3.0, -3.0),
        (2.0, -2.0),
        (1.0, -1.0),
        (0.0, 0.0),
    ];
    for t in [&tail[..], &long_tail[..]] {
        let pts: Vec<Point> = t
            .iter()
            .chain(&[(10.0, 0.0), (10.0, 10.0), (0.0, 10.0)])
            .map(|&(x, y)| Point::new(x, y))
            .collect();
        let p = self_intersection(&Contour::polygon(&pts)).expect("crossing");
        assert!(
            (p.x - 10.0 / 3.0).abs() < 1e-9 && p.y.abs() < 1e-9,
            "{} points: {p:?}",
            pts.len()
        );
    }
}

#[test]
fn a_contour_crossing_itself_is_found_and_a_square_is_not() {
    // The third segment crosses the first.
    let pts = [(0.0, 0.0), (10.0, 10.0), (10.0, 0.0), (0.0, 10.0)].map(|(x, y)| Point::new(x, y));
    let p = self_intersection(&Contour::polygon(&pts)).expect("crossing");
    assert!(
        (p.x - 5.0).abs() < 1e-9 && (p.y - 5.0).abs() < 1e-9,
        "{p:?}"
    );
    let square =
        [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)].map(|(x, y)| Point::new(x, y));
    assert!(self_intersection(&Contour::polygon(&square)).is_none());
}

#[test]
fn overlapping_faces_are_named_with_their_area() {
    let s = sheet(vec![
        face("a", Contour::rect(0.0, 0.0, 10.0, 10.0)),
        face("b", Contour::rect(8.0, 0.0, 10.0, 10.0)),
    ]);
    let f = check(&s, &Profile::default(), None);
    let o = f.iter().find(|f| f.rule == Rule::Overlap).expect("overlap");
    assert!(
        o.message.contains("p.a and p.b share 20.00 mm²"),
        "{}",
        o.message
    );
    assert_eq!(o.at_mm, (9.0, 5.0));
}

#[test]
fn holes_too_small_outside_or_near_the_edge() {
    let mut s = sheet(vec![face("a", Contour::rect(0.0, 0.0, 20.0, 20.0))]);
    let hole = |name: &str, c: Point, r: f64| Hole {
        part: "p".into(),
        name: name.into(),
        face: 0,
        contour: Contour::circle(c, r),
    };
    s.holes.push(hole("tiny", Point::new(10.0, 10.0), 0.1));
    s.holes.push(hole("away", Point::new(40.0, 10.0), 1.0));
    s.holes.push(hole("edge", Point::new(1.1, 10.0), 1.0));
    let r = rules(&s, &Profile::default());
    assert!(
        r.iter()
            .any(|(k, m)| *k == Rule::NarrowFeature && m.contains("`tiny` is 0.200 mm")),
        "{r:?}"
    );
    assert!(
        r.iter()
            .any(|(k, m)| *k == Rule::HoleOutsideFace && m.contains("`away`")),
        "{r:?}"
    );
    assert!(
        r.iter()
            .any(|(k, m)| *k == Rule::ThinBridge && m.contains("only 0.100 mm")),
        "{r:?}"
    );
    // Under a kerf wider than the hole, a hole that passes the minimum
    // width is still too small to cut.
    let wide_kerf = Profile {
        kerf_mm: 1.0,
        ..Profile::default()
    };
    s.holes.clear();
    s.holes.push(hole("small", Point::new(10.0, 10.0), 0.4));
    let r = rules(&s, &wide_kerf);
    assert!(
        r.iter()
            .any(|(k, m)| *k == Rule::Kerf && m.contains("0.800 mm across")),
        "{r:?}"
    );
}

#[test]
fn folds_must_run_edge_to_edge_and_miss_holes() {
    let mut s = sheet(vec![
        face("a", Contour::rect(0.0, 0.0, 10.0, 10.0)),
        face("b", Contour::rect(10.0, 0.0, 10.0, 10.0)),
    ]);
    for f in &mut s.faces {
        f.outline = Contour::rect(f.outline.bounding_box().x0, 0.0, 10.0, 10.0);
    }
    s.folds.push(Fold {
        a: Point::new(10.0, 0.0),
        b: Point::new(10.0, 10.0),
        angle_deg: 90.0,
        faces: [0, 1],
        part: "p".into(),
    });
    assert!(
        rules(&s, &Profile::default()).is_empty(),
        "{:?}",
        rules(&s, &Profile::default())
    );
    // A fold that stops short of the edge.
    s.folds[0].b = Point::new(10.0, 8.0);
    let r = rules(&s, &Profile::default());
    assert!(r.iter().any(|(k, _)| *k == Rule::FoldEnd), "{r:?}");
    s.folds[0].b = Point::new(10.0, 10.0);
    // A hole on the fold line.
    s.holes.push(Hole {
        part: "p".into(),
        name: "on".into(),
        face: 0,
        contour: Contour::circle(Point::new(10.0, 5.0), 1.0),
    });
    let r = rules(&s, &Profile::default());
    assert!(
        r.iter()
            .any(|(k, m)| *k == Rule::FoldCrossesHole && m.contains("`on`")),
        "{r:?}"
    );
}

#[test]
fn the_sheet_must_fit_the_stock_either_way_round() {
    let s = sheet(vec![face("a", Contour::rect(0.0, 0.0, 200.0, 100.0))]);
    // The sheet's size is its cut extent plus the 5 mm margin.
    let f = |w, h| check(&s, &Profile::default(), Some((w, h)));
    assert!(f(210.0, 110.0).is_empty());
    assert!(f(110.0, 210.0).is_empty());
    let r = f(209.9, 209.9);
    assert_eq!(r.len(), 1);
    assert_eq!(r[0].rule, Rule::Stock);
    assert!(
        r[0].message.contains("210.0 × 110.0 mm"),
        "{}",
        r[0].message
    );
}

#[test]
fn the_gate_passes_warnings_and_stops_errors() {
    let b = crate::build::build(&crate::input::Design::reference()).unwrap();
    let (plan, findings) = gate(&b, &Profile::default(), None).unwrap();
    assert!(findings.iter().all(|f| f.severity != Severity::Error));
    assert!(!plan.items.is_empty());
    let e = gate(&b, &Profile::default(), Some((5.0, 5.0))).unwrap_err();
    assert_eq!(e.errors.len(), 1);
    assert!(
        e.to_string().starts_with(
            "oscillator: the design-rule check found 1 error(s) for the plain profile"
        ),
        "{e}"
    );
}

/// The all-pairs width scan the R-tree search replaced, kept as the
/// reference it must agree with.
fn narrowest_all_pairs(c: &Contour) -> Option<(f64, Point)> {
    let flat = c.flatten(0.01);
    let mut pts = Vec::new();
    for (k, &a) in flat.iter().enumerate() {
        let b = flat[(k + 1) % flat.len()];
        let steps = (a.distance(b) / SAMPLE_MM).ceil().max(1.0) as usize;
        pts.extend((0..steps).map(|i| a.lerp(b, i as f64 / steps as f64)));
    }
    let n = pts.len();
    let mut s = vec![0.0; n + 1];
    for i in 0..n {
        s[i + 1] = s[i] + pts[i].distance(pts[(i + 1) % n]);
    }
    let total = s[n];
    let mut best: Option<(f64, Point)> = None;
    for (i, &p) in pts.iter().enumerate() {
        for j in 0..n {
            let (a, b) = (pts[j], pts[(j + 1) % n]);
            let ab = b - a;
            let len2 = ab.hypot2();
            if len2 == 0.0 {
                continue;
            }
            let t = ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
            let d = p.distance(a + ab * t);
            let along = (s[j] + t * len2.sqrt() - s[i]).abs();
            if along.min(total - along) > 3.0 * d + 1.0 && best.is_none_or(|bst| d < bst.0) {
                best = Some((d, p));
            }
        }
    }
    best
}

#[test]
fn the_width_search_agrees_with_the_all_pairs_scan_on_every_template_outline() {
    let mut n = 0;
    for (name, _) in crate::input::include::BUILT_IN {
        let src = crate::input::Source::built_in(name).unwrap();
        let b = crate::build::build(&crate::input::load(&src, &[]).unwrap()).unwrap();
        let contours = b
            .sheet
            .boundary_loops()
            .into_iter()
            .chain(b.sheet.holes.iter().map(|h| h.contour.clone()));
        for c in contours {
            let (fast, slow) = (narrowest(&c), narrowest_all_pairs(&c));
            assert_eq!(fast, slow, "{name}: {c:?}");
            for limit in BOUNDS_MM {
                let under = slow.filter(|w| w.0 < limit);
                assert_eq!(
                    narrowest_below(&c, limit),
                    under,
                    "{name} under {limit}: {c:?}"
                );
            }
            n += 1;
        }
    }
    assert!(n > 50, "{n} contours");
}

#[test]
fn the_width_search_agrees_with_the_all_pairs_scan_on_stars() {
    // Stars with spikes of varied depth: narrow necks in many directions.
    for k in 3..12 {
        let pts: Vec<Point> = (0..2 * k)
            .map(|i| {
                let a = std::f64::consts::PI * i as f64 / k as f64;
                let r = if i % 2 == 0 {
                    20.0
                } else {
                    2.0 + k as f64 * 0.7
                };
                Point::new(r * a.cos(), r * a.sin())
            })
            .collect();
        let c = Contour::polygon(&pts);
        let slow = narrowest_all_pairs(&c);
        assert_eq!(narrowest(&c), slow, "{k} spikes");
        for limit in BOUNDS_MM {
            let under = slow.filter(|w| w.0 < limit);
            assert_eq!(
                narrowest_below(&c, limit),
                under,
                "{k} spikes under {limit}"
            );
        }
    }
}

/// Limits the bounded width search is checked at: profile minimums, the
/// sample spacing, and wider than it (a grid cell of the limit's size).
const BOUNDS_MM: [f64; 6] = [0.2, 0.3, 0.5, 1.0, 2.5, 7.0];

#[test]
fn a_strip_exactly_the_minimum_wide_passes_and_a_hair_narrower_fails() {
    let profile = Profile {
        min_feature_mm: 0.5,
        ..Profile::default()
    };
    let on = sheet(vec![face("a", Contour::rect(0.0, 0.0, 20.0, 0.5))]);
    assert!(
        rules(&on, &profile).is_empty(),
        "{:?}",
        rules(&on, &profile)
    );
    let past = sheet(vec![face("a", Contour::rect(0.0, 0.0, 20.0, 0.499))]);
    let r = rules(&past, &profile);
    assert_eq!(r.len(), 1, "{r:?}");
    assert_eq!(r[0].0, Rule::NarrowFeature);
    assert!(r[0].1.contains("is 0.499 mm across"), "{}", r[0].1);
}

#[test]
fn a_hole_as_wide_as_the_kerf_cannot_be_cut_and_one_a_hair_wider_can() {
    // A 1.0 mm hole: the beam would burn the whole of it.
    let s = square_with_hole(Contour::circle(Point::new(10.0, 10.0), 0.5));
    let kerf = |k: f64| {
        rules(
            &s,
            &Profile {
                kerf_mm: k,
                ..Profile::default()
            },
        )
    };
    let r = kerf(1.0);
    assert_eq!(r.len(), 1, "{r:?}");
    assert_eq!(r[0].0, Rule::Kerf);
    assert!(r[0].1.contains("is 1.000 mm across"), "{}", r[0].1);
    assert!(kerf(0.999).is_empty(), "{:?}", kerf(0.999));
}

#[test]
fn a_bridge_exactly_the_minimum_wide_is_no_warning() {
    // A 2 mm hole 0.5 mm from the face's left edge.
    let s = square_with_hole(Contour::circle(Point::new(1.5, 10.0), 1.0));
    let min = |m: f64| {
        rules(
            &s,
            &Profile {
                min_feature_mm: m,
                ..Profile::default()
            },
        )
    };
    assert!(min(0.5).is_empty(), "{:?}", min(0.5));
    let r = min(0.501);
    assert_eq!(r.len(), 1, "{r:?}");
    assert_eq!(r[0].0, Rule::ThinBridge);
    assert!(r[0].1.contains("only 0.500 mm of film"), "{}", r[0].1);
}

#[test]
fn a_fold_end_within_a_micrometre_of_the_edge_is_on_it() {
    let mut s = sheet(vec![
        face("a", Contour::rect(0.0, 0.0, 10.0, 10.0)),
        face("b", Contour::rect(10.0, 0.0, 10.0, 10.0)),
    ]);
    s.folds.push(Fold {
        a: Point::new(10.0, 0.0),
        b: Point::new(10.0, 10.0 - 0.5e-6),
        angle_deg: 90.0,
        faces: [0, 1],
        part: "p".into(),
    });
    assert!(rules(&s, &Profile::default()).is_empty());
    s.folds[0].b = Point::new(10.0, 10.0 - 2e-6);
    let r = rules(&s, &Profile::default());
    assert_eq!(r.len(), 1, "{r:?}");
    assert_eq!(r[0].0, Rule::FoldEnd);
    // The fold's other end sits on another fold: no finding there either.
    s.folds[0].b = Point::new(10.0, 10.0);
    s.folds[0].a = Point::new(10.0, 5.0);
    s.folds.push(Fold {
        a: Point::new(0.0, 5.0),
        b: Point::new(20.0, 5.0),
        angle_deg: 90.0,
        faces: [0, 1],
        part: "p".into(),
    });
    assert!(rules(&s, &Profile::default()).is_empty());
}

#[test]
fn a_slit_is_measured_at_its_width_wherever_the_contour_starts() {
    // A 30 × 10 strip with a 0.35 mm slit cut 8 mm in from the bottom:
    // the width is the slit's, at the slit, from any starting vertex.
    let corners = [
        (0.0, 0.0),
        (14.825, 0.0),
        (14.825, 8.0),
        (15.175, 8.0),
        (15.175, 0.0),
        (30.0, 0.0),
        (30.0, 10.0),
        (0.0, 10.0),
    ]
    .map(|(x, y)| Point::new(x, y));
    for r in 0..corners.len() {
        let mut pts = corners.to_vec();
        pts.rotate_left(r);
        let (w, at) = narrowest(&Contour::polygon(&pts)).unwrap();
        assert!((w - 0.35).abs() < 1e-9, "start {r}: {w}");
        assert!(
            (at.x - 15.0).abs() <= 0.18 && at.y <= 8.0,
            "start {r}: {at:?}"
        );
    }
    // And the check names it under the blade profile's 0.8 mm minimum.
    let s = sheet(vec![face("a", Contour::polygon(&corners))]);
    let r = rules(&s, &Profile::built_in("blade").unwrap());
    assert_eq!(r.len(), 1, "{r:?}");
    assert!(r[0].1.contains("is 0.350 mm across"), "{}", r[0].1);
}

#[test]
fn a_contour_of_undefined_or_too_few_points_has_no_width() {
    let p = |x, y| Point::new(x, y);
    let undefined = [p(0.0, 0.0), p(20.0, 0.0), p(f64::NAN, 5.0), p(0.0, 10.0)];
    assert_eq!(narrowest(&Contour::polygon(&undefined)), None);
    for few in [&[p(1.0, 1.0)][..], &[p(0.0, 0.0), p(0.5, 0.0)][..]] {
        assert_eq!(narrowest(&Contour::polygon(few)), None, "{few:?}");
    }
    // Three points 1 mm apart or less: no side is across from a corner.
    let sliver = [p(0.0, 0.0), p(1.0, 0.0), p(0.5, 0.001)];
    assert_eq!(narrowest(&Contour::polygon(&sliver)), None);
}

#[test]
fn a_point_above_the_first_edge_is_measured_against_it() {
    // A V notch from the top of a 20 mm square whose tip stops 0.3 mm
    // above the bottom edge, right over the contour's first segment: the
    // narrowest width is that 0.3 mm, at the tip.
    let pts = [
        (10.0, 0.0),
        (11.0, 0.0),
        (20.0, 0.0),
        (20.0, 20.0),
        (15.0, 20.0),
        (10.5, 0.3),
        (6.0, 20.0),
        (0.0, 20.0),
        (0.0, 0.0),
    ]
    .map(|(x, y)| Point::new(x, y));
    let c = Contour::polygon(&pts);
    let (w, at) = narrowest(&c).unwrap();
    assert!((w - 0.3).abs() < 1e-9, "{w}");
    assert!(at.distance(Point::new(10.5, 0.3)) < 1e-9, "{at:?}");
    assert_eq!(narrowest(&c), narrowest_all_pairs(&c));
}

#[test]
fn the_width_search_agrees_with_the_all_pairs_scan_from_every_start() {
    // A strip with two notches, 5 mm then 4 mm of film left: the second,
    // narrower neck must still be found once the first is the best so
    // far. Each rotation of the vertex list starts the search at another
    // corner, the notch floors among them (where the first sample is the
    // narrowest spot).
    let strip = [
        (0.0, 0.0),
        (100.0, 0.0),
        (100.0, 20.0),
        (72.0, 20.0),
        (72.0, 4.0),
        (68.0, 4.0),
        (68.0, 20.0),
        (32.0, 20.0),
        (32.0, 5.0),
        (28.0, 5.0),
        (28.0, 20.0),
        (0.0, 20.0),
    ];
    let pts: Vec<Point> = strip.iter().map(|&(x, y)| Point::new(x, y)).collect();
    for k in 0..pts.len() {
        let mut turned = pts.clone();
        turned.rotate_left(k);
        let c = Contour::polygon(&turned);
        let (fast, slow) = (narrowest(&c), narrowest_all_pairs(&c));
        assert_eq!(fast, slow, "start at {:?}", turned[0]);
        assert!((fast.unwrap().0 - 4.0).abs() < 1e-9, "{fast:?}");
    }
}

#[test]
fn a_short_slot_is_as_wide_as_its_ends_and_a_speck_of_a_hole_is_too_narrow() {
    // A slot 0.4 mm wide and 0.5 mm long is too short for a width across
    // its sides (each side is near the other along the contour): its
    // width is its ends' diameter. A 0.2 mm triangle has no width to
    // measure at all, and is refused.
    let hole = |contour: Contour| {
        rules(
            &square_with_hole(contour),
            &Profile {
                min_feature_mm: 0.5,
                kerf_mm: 0.1,
                ..Profile::default()
            },
        )
    };
    let slot = Contour::slot(Point::new(10.0, 10.0), Point::new(10.5, 10.0), 0.4);
    let r = hole(slot);
    assert_eq!(r.len(), 1, "{r:?}");
    assert_eq!(r[0].0, Rule::NarrowFeature);
    assert!(r[0].1.contains("hole `h` is 0.400 mm across"), "{}", r[0].1);
    let speck = Contour::polygon(&[
        Point::new(10.0, 10.0),
        Point::new(10.2, 10.0),
        Point::new(10.1, 10.17),
    ]);
    let r = hole(speck);
    assert_eq!(r.len(), 1, "{r:?}");
    assert_eq!(r[0].0, Rule::NarrowFeature, "{r:?}");
}

#[test]
fn a_hole_exactly_the_minimum_feature_across_passes_and_one_under_it_does_not() {
    // The laser's minimum feature is 0.3 mm: a 0.3 mm hole is on the
    // limit and passes; 0.299 mm is under it.
    let laser = Profile::built_in("laser").unwrap();
    assert_eq!(laser.min_feature_mm, 0.3);
    let narrow = |d: f64| {
        rules(
            &square_with_hole(Contour::circle(Point::new(10.0, 10.0), d / 2.0)),
            &laser,
        )
        .into_iter()
        .filter(|(r, _)| *r == Rule::NarrowFeature)
        .count()
    };
    assert_eq!(narrow(0.3), 0);
    assert_eq!(narrow(0.299), 1);
}

#[test]
fn a_contour_that_touches_itself_at_a_vertex_does_not_cross() {
    // A square whose bottom edge is notched up to touch the top edge at one
    // point: the notch's apex lies on the top edge (a pinch, which the
    // width rule measures), not across it.
    let pts = [
        (0.0, 0.0),
        (4.0, 0.0),
        (5.0, 10.0),
        (6.0, 0.0),
        (10.0, 0.0),
        (10.0, 10.0),
        (0.0, 10.0),
    ]
    .map(|(x, y)| Point::new(x, y));
    assert!(self_intersection(&Contour::polygon(&pts)).is_none());
    // Pushed 0.1 mm further it crosses.
    let mut over = pts;
    over[2] = Point::new(5.0, 10.1);
    assert!(self_intersection(&Contour::polygon(&over)).is_some());
    // The same from the top down: the apex now ends the later segment and
    // touches the earlier bottom edge.
    let down = [
        (0.0, 0.0),
        (10.0, 0.0),
        (10.0, 10.0),
        (6.0, 10.0),
        (5.0, 0.0),
        (4.0, 10.0),
        (0.0, 10.0),
    ]
    .map(|(x, y)| Point::new(x, y));
    assert!(self_intersection(&Contour::polygon(&down)).is_none());
}

#[test]
fn a_fold_end_exactly_a_micrometre_off_the_edge_or_a_fold_is_off_it() {
    // The tolerance is under 1 µm: an end exactly 1 µm away is loose.
    let fold = |a: Point, b: Point| Fold {
        a,
        b,
        angle_deg: 90.0,
        faces: [0, 1],
        part: "p".into(),
    };
    let loose = |s: &Sheet| {
        rules(s, &Profile::default())
            .iter()
            .filter(|(k, _)| *k == Rule::FoldEnd)
            .count()
    };
    // Below the bottom edge by exactly 1 µm (the fold runs on down from
    // the top edge).
    let mut s = sheet(vec![
        face("a", Contour::rect(-10.0, 0.0, 10.0, 10.0)),
        face("b", Contour::rect(0.0, 0.0, 10.0, 10.0)),
    ]);
    s.folds
        .push(fold(Point::new(0.0, -1e-6), Point::new(0.0, 10.0)));
    assert_eq!(loose(&s), 1);
    s.folds[0].a = Point::new(0.0, 0.0);
    assert_eq!(loose(&s), 0);
    // Short of another fold (at x = 1 µm) by exactly 1 µm.
    let mut s = sheet(vec![face("a", Contour::rect(-10.0, 0.0, 20.0, 10.0))]);
    s.folds
        .push(fold(Point::new(1e-6, 0.0), Point::new(1e-6, 10.0)));
    s.folds
        .push(fold(Point::new(-10.0, 5.0), Point::new(0.0, 5.0)));
    assert_eq!(loose(&s), 1);
    s.folds[1].b = Point::new(1e-6, 5.0);
    assert_eq!(loose(&s), 0);
}

#[test]
fn a_fold_crossing_a_hole_off_its_middle_is_found() {
    // The hole sits near one end of the fold, so the fold's midpoint is
    // outside it: the crossing itself must be found.
    let mut s = square_with_hole(Contour::circle(Point::new(10.0, 3.0), 1.0));
    s.folds.push(Fold {
        a: Point::new(10.0, 0.0),
        b: Point::new(10.0, 20.0),
        angle_deg: 90.0,
        faces: [0, 0],
        part: "p".into(),
    });
    let r = rules(&s, &Profile::default());
    assert!(
        r.iter()
            .any(|(k, m)| *k == Rule::FoldCrossesHole && m.contains("`h`")),
        "{r:?}"
    );
    let crosses = |a: (f64, f64), b: (f64, f64)| {
        let mut t = s.clone();
        t.folds[0].a = Point::new(a.0, a.1);
        t.folds[0].b = Point::new(b.0, b.1);
        rules(&t, &Profile::default())
            .iter()
            .any(|(k, _)| *k == Rule::FoldCrossesHole)
    };
    // A fold that ends inside the hole runs into it.
    assert!(crosses((10.0, 0.0), (10.0, 3.0)));
    // One that passes beside it, or stops short of it on a line that would
    // reach it, does not (their boxes overlap the hole's).
    assert!(!crosses((11.0, 0.0), (17.0, 6.0)));
    assert!(!crosses((7.0, 0.0), (9.2, 2.2)));
    // A square hole near one end of a fold, its sides crossed at their
    // middles (no vertex on the fold): found. A fold that only touches
    // the square's corner stays outside it.
    let mut s = square_with_hole(Contour::rect(2.0, 2.0, 2.0, 2.0));
    s.folds.push(Fold {
        a: Point::new(0.0, 3.0),
        b: Point::new(20.0, 3.0),
        angle_deg: 90.0,
        faces: [0, 0],
        part: "p".into(),
    });
    let found = |s: &crate::sheet::Sheet| {
        rules(s, &Profile::default())
            .iter()
            .any(|(k, _)| *k == Rule::FoldCrossesHole)
    };
    assert!(found(&s));
    s.folds[0].a = Point::new(0.0, 8.0);
    s.folds[0].b = Point::new(8.0, 0.0);
    assert!(!found(&s));
}

#[test]
fn a_narrow_feature_is_laid_to_the_part_it_is_on() {
    // A 20 × 10 mm frame with a 0.5 mm strip of a flap joined to its right
    // edge: under the blade's 0.8 mm minimum the strip is too narrow, and
    // the finding names the flap, not the frame.
    let mut frame = face("a", Contour::rect(0.0, 0.0, 20.0, 10.0));
    frame.part = "frame".into();
    let mut flap = face("b", Contour::rect(20.0, 4.75, 30.0, 0.5));
    flap.part = "flap".into();
    let mut s = sheet(vec![frame, flap]);
    s.folds.push(Fold {
        a: Point::new(20.0, 4.75),
        b: Point::new(20.0, 5.25),
        angle_deg: 0.0,
        faces: [0, 1],
        part: "frame".into(),
    });
    let found: Vec<Finding> = check(&s, &Profile::built_in("blade").unwrap(), None)
        .into_iter()
        .filter(|f| f.rule == Rule::NarrowFeature)
        .collect();
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].part, "flap");
    // The narrow point is at (22, 4.75), 2 mm along the strip's edge
    // from its corner. A square of the frame's, 0.75 mm above the strip,
    // has a corner 1.6 mm from the point: the point is on the strip's
    // edge, so the finding is still the flap's.
    let mut tab = face("c", Contour::rect(21.0, 6.0, 10.0, 10.0));
    tab.part = "frame".into();
    s.faces.push(tab);
    let found: Vec<Finding> = check(&s, &Profile::built_in("blade").unwrap(), None)
        .into_iter()
        .filter(|f| f.rule == Rule::NarrowFeature)
        .collect();
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!(found[0].at_mm, (22.0, 4.75));
    assert_eq!(found[0].part, "flap", "{found:?}");
}

#[test]
fn pads_that_meet_over_too_little_copper_for_the_profile_are_reported() {
    // The reference's contacts meet over more copper than any built-in
    // profile asks; a profile asking for 1000 mm² finds each short.
    let b = crate::build::build(&crate::input::Design::reference()).unwrap();
    let pads = |min: f64| {
        let p = Profile {
            pad_overlap_min_mm2: min,
            ..Profile::default()
        };
        check_design(&b, &p, None)
            .into_iter()
            .filter(|f| f.rule == Rule::PadOverlap)
            .map(|f| f.message)
            .collect::<Vec<String>>()
    };
    assert!(pads(10.0).is_empty());
    let short = pads(1000.0);
    let meeting = b
        .circuit
        .contacts
        .iter()
        .filter(|c| c.meets_in.is_some())
        .count();
    assert!(meeting >= 2);
    assert_eq!(short.len(), meeting, "{short:?}");
    assert!(
        short[0].contains("less than the plain profile's 1000.0 mm²"),
        "{}",
        short[0]
    );
}

#[test]
fn a_round_hole_with_a_repeated_point_measures_its_diameter() {
    // A 3 mm circle whose first point is given twice (a zero-length line
    // between them) is still a 3 mm hole, and a 0.3 × 5 mm slot 0.3 mm.
    let mut c = Contour::circle(Point::new(10.0, 10.0), 1.5);
    let first = c.vertices[0].p;
    c.vertices.insert(
        0,
        crate::geom::Vertex {
            p: first,
            bulge: 0.0,
        },
    );
    let w = super::width::hole_width(&c);
    assert!((w - 3.0).abs() < 1e-9, "{w}");
    let slot = Contour::slot(Point::new(0.0, 0.0), Point::new(4.7, 0.0), 0.3);
    let w = super::width::hole_width(&slot);
    assert!((w - 0.3).abs() < 1e-9, "{w}");
}
