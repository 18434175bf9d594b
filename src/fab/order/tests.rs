//! Unit tests of the planner.

use super::*;
use crate::fab::Item;
use crate::sheet::Layer;

/// Numbers in [0, 1) from a fixed seed (xorshift64): the same scattered
/// layouts on every run and machine.
fn xorshift(mut seed: u64) -> impl FnMut() -> f64 {
    move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn item(path: FabPath, layer: Layer) -> Item {
    Item {
        layer,
        op: Op::Cut,
        path,
        part: "p".into(),
        what: crate::fab::What::Outline,
        fold_deg: None,
    }
}

#[test]
fn holes_come_before_the_outline_around_them_and_the_bound_holds() {
    // Two squares side by side, each with two holes.
    let mut items = Vec::new();
    for k in 0..2 {
        let x = 30.0 * k as f64;
        items.push(item(
            FabPath::closed(Contour::rect(x, 0.0, 20.0, 20.0)),
            Layer::CutOuter,
        ));
        for h in [4.0, 12.0] {
            items.push(item(
                FabPath::closed(Contour::rect(x + h, 8.0, 3.0, 3.0)),
                Layer::CutInner,
            ));
        }
    }
    let o = order(items, &[], Point::ZERO, false);
    assert_eq!(o.precedence_violations, 0);
    let outline_at: Vec<usize> = (0..o.items.len())
        .filter(|&i| o.items[i].layer == Layer::CutOuter)
        .collect();
    // One square's holes, its outline, the other's holes, its outline.
    assert_eq!(outline_at, vec![2, 5]);
    assert!(o.lower_bound_mm > 0.0 && o.lower_bound_mm <= o.travel_mm + 1e-9);
    assert!(o.travel_mm <= o.greedy_mm + 1e-9);
}

#[test]
fn the_bound_is_the_spanning_tree_of_points_in_a_row() {
    // Five short lines along x, 10 mm apart end to start: the bound is
    // the four 8 mm gaps plus the 1 mm from the start point.
    let items: Vec<Item> = (0..5)
        .map(|k| {
            let x = 1.0 + 10.0 * k as f64;
            item(
                FabPath::line(Point::new(x, 0.0), Point::new(x + 2.0, 0.0)),
                Layer::FoldValley,
            )
        })
        .collect();
    let o = order(items, &[], Point::ZERO, false);
    assert!(
        (o.lower_bound_mm - 33.0).abs() < 1e-9,
        "{}",
        o.lower_bound_mm
    );
    assert!((o.travel_mm - 33.0).abs() < 1e-9, "{}", o.travel_mm);
}

#[test]
fn a_dash_across_a_notch_of_its_outline_still_runs_before_it() {
    // A square with a slot from the top edge down to y = 4; a dash across
    // the slot has its midpoint in the slot (outside the film) and both
    // ends on the film. One probe point would leave the dash outside the
    // outline and free to run after it; its ends put it under the outline,
    // whichever vertex the contour starts at.
    let corners = [
        Point::new(0.0, 0.0),
        Point::new(10.0, 0.0),
        Point::new(10.0, 10.0),
        Point::new(5.5, 10.0),
        Point::new(5.5, 4.0),
        Point::new(4.5, 4.0),
        Point::new(4.5, 10.0),
        Point::new(0.0, 10.0),
    ];
    for r in 0..corners.len() {
        let mut pts = corners.to_vec();
        pts.rotate_left(r);
        let mut dash = item(
            FabPath::line(Point::new(3.0, 5.0), Point::new(7.0, 5.0)),
            Layer::FoldValley,
        );
        dash.what = crate::fab::What::Perforation;
        let items = vec![
            item(FabPath::closed(Contour::polygon(&pts)), Layer::CutOuter),
            dash,
        ];
        // The start is an outline vertex: a tour that took the dash for
        // a free path would cut the outline first.
        let o = order(items, &[], Point::new(0.0, 0.0), false);
        assert_eq!(o.precedence_violations, 0);
        assert_eq!(o.items[0].what, crate::fab::What::Perforation, "start {r}");
    }
}

/// Tool-up travel of open lines run in this order, each from its first
/// point to its second, from `start`, mm.
fn travel_of(lines: &[(Point, Point)], start: Point) -> f64 {
    let mut at = start;
    let mut t = 0.0;
    for &(a, b) in lines {
        t += at.distance(a);
        at = b;
    }
    t
}

/// Whether reversing a run of `lines` (each line in it turned round) or
/// moving one line elsewhere, either way round, shortens the travel.
fn improvable(lines: &[(Point, Point)], start: Point) -> Option<Vec<(Point, Point)>> {
    let t = travel_of(lines, start);
    let n = lines.len();
    let better = |v: &Vec<(Point, Point)>| travel_of(v, start) < t - 1e-9;
    for i in 0..n {
        for j in i..n {
            let mut v = lines.to_vec();
            v[i..=j].reverse();
            for l in &mut v[i..=j] {
                *l = (l.1, l.0);
            }
            if better(&v) {
                return Some(v);
            }
        }
        for q in 0..n {
            for turn in [false, true] {
                let mut v = lines.to_vec();
                let mut l = v.remove(i);
                if turn {
                    l = (l.1, l.0);
                }
                v.insert(q, l);
                if better(&v) {
                    return Some(v);
                }
            }
        }
    }
    None
}

#[test]
fn groups_of_two_and_three_paths_cannot_be_shortened_by_one_move() {
    // Scattered short lines on a 100 mm square from a fixed seed: no
    // reversal of a run and no move of one line shortens the planned
    // travel, which is often shorter than the nearest-neighbour tour.
    let mut unit = xorshift(0x2545_f491_4f6c_dd1d);
    let mut next = || unit() * 100.0;
    let mut improved = [0; 4];
    for n in [2, 3] {
        for _ in 0..300 {
            let lines: Vec<(Point, Point)> = (0..n)
                .map(|_| (Point::new(next(), next()), Point::new(next(), next())))
                .collect();
            let items = lines
                .iter()
                .map(|&(a, b)| item(FabPath::line(a, b), Layer::FoldValley))
                .collect();
            let o = order(items, &[], Point::ZERO, false);
            let run: Vec<(Point, Point)> = o
                .items
                .iter()
                .map(|i| (i.path.start(), i.path.end()))
                .collect();
            assert!((travel_of(&run, Point::ZERO) - o.travel_mm).abs() < 1e-9);
            assert!(
                improvable(&run, Point::ZERO).is_none(),
                "{n} paths run as {run:?} ({} mm): {:?} is shorter",
                o.travel_mm,
                improvable(&run, Point::ZERO)
            );
            if o.travel_mm < o.greedy_mm - 1e-6 {
                improved[n] += 1;
            }
        }
    }
    assert!(improved[2] > 10 && improved[3] > 10, "{improved:?}");
}

#[test]
fn scattered_parts_keep_their_holes_first_and_never_lose_to_the_greedy_tour() {
    // Parts (a square with two holes) at random places: whichever way
    // round the tour runs each part, every hole is cut before the outline
    // around it and the travel is no longer than the nearest-neighbour
    // tour's, nor shorter than the spanning-tree bound.
    let mut next = xorshift(0x9e37_79b9_7f4a_7c15);
    for parts in [3, 4, 6] {
        for _ in 0..40 {
            let mut items = Vec::new();
            for _ in 0..parts {
                let (x, y) = (300.0 * next(), 300.0 * next());
                items.push(item(
                    FabPath::closed(Contour::rect(x, y, 20.0, 20.0)),
                    Layer::CutOuter,
                ));
                for h in [3.0, 14.0] {
                    let hy = y + 2.0 + 15.0 * next();
                    items.push(item(
                        FabPath::closed(Contour::rect(x + h, hy, 3.0, 2.0)),
                        Layer::CutInner,
                    ));
                }
            }
            let o = order(items, &[], Point::new(150.0, 150.0), false);
            assert_eq!(o.precedence_violations, 0);
            assert!(o.travel_mm <= o.greedy_mm + 1e-9);
            assert!(o.lower_bound_mm <= o.travel_mm + 1e-9);
        }
    }
}

/// A node at `p` with its containers: a test stand-in for what `order`
/// derives from the geometry.
fn node_at(p: Point, parent: Option<usize>, member_of: Option<usize>, holders: Vec<usize>) -> Node {
    Node {
        pts: vec![p],
        closed: false,
        phase: 1,
        parent,
        member_of,
        holders,
    }
}

fn container(members: Vec<usize>, parent: Option<usize>) -> Container {
    let path = Contour::rect(0.0, 0.0, 1.0, 1.0).to_bez_path();
    Container {
        members,
        area: 1.0,
        bbox: path.bounding_box(),
        path,
        parent,
        leaves: Vec::new(),
        inner: Vec::new(),
    }
}

#[test]
fn the_precedence_check_counts_each_item_cut_after_an_outline_around_it() {
    // An outer outline (node 0, container 0), an inner outline (node 1,
    // container 1, inside container 0) and a hole inside the inner one
    // (node 2; it lists only the inner outline, the outer is found by
    // walking up).
    let p = Point::ZERO;
    let nodes = vec![
        node_at(p, None, Some(0), Vec::new()),
        node_at(p, Some(0), Some(1), vec![0]),
        node_at(p, Some(1), None, vec![1]),
    ];
    let conts = vec![container(vec![0], None), container(vec![1], Some(0))];
    let count = |order: [usize; 3]| {
        let seq: Vec<(usize, usize)> = order.iter().map(|&n| (n, 0)).collect();
        precedence::violations(&nodes, &conts, &seq)
    };
    assert_eq!(count([2, 1, 0]), 0);
    // The hole after the inner outline.
    assert_eq!(count([1, 2, 0]), 1);
    // The inner outline after the outer, and the hole after the outer
    // (found through the inner outline's parent).
    assert_eq!(count([0, 2, 1]), 2);
    assert_eq!(count([0, 1, 2]), 2);
    // An item that straddles the inner outline (it lies in the outer one
    // and is held by both) counts when cut after the inner outline alone.
    let mut nodes = nodes;
    nodes.push(node_at(p, Some(0), None, vec![0, 1]));
    let seq: Vec<(usize, usize)> = [1, 3, 2, 0].iter().map(|&n| (n, 0)).collect();
    assert_eq!(precedence::violations(&nodes, &conts, &seq), 2);
}

#[test]
fn the_lower_bound_is_the_spanning_tree_of_the_entry_points() {
    // Nine single-point items on a 10 mm grid and the start 5 mm left of
    // one corner: the tree is eight 10 mm edges and the 5 mm to the start.
    // An item with two points (a closed path) joins them at no cost, and
    // two items meeting at one point are joined there.
    let mut nodes: Vec<Node> = (0..9)
        .map(|k| {
            let p = Point::new(10.0 * (k % 3) as f64, 10.0 * (k / 3) as f64);
            node_at(p, None, None, Vec::new())
        })
        .collect();
    let start = Point::new(-5.0, 0.0);
    assert!((bound::lower_bound(&nodes, start) - 85.0).abs() < 1e-9);
    // One item with points at the grid's two far corners: those two are
    // joined free, so the tree loses one 10 mm edge.
    nodes[0].pts.push(Point::new(20.0, 20.0));
    assert!((bound::lower_bound(&nodes, start) - 75.0).abs() < 1e-9);
    // A tenth item from that corner to 30 mm right of it: it shares the
    // corner point, so it joins there at no cost (not by its far end).
    let mut far = node_at(Point::new(20.0, 20.0), None, None, Vec::new());
    far.pts.push(Point::new(50.0, 20.0));
    nodes.push(far);
    assert!(
        (bound::lower_bound(&nodes, start) - 75.0).abs() < 1e-9,
        "{}",
        bound::lower_bound(&nodes, start)
    );
}

/// The reference oscillator's plans as the report gives them: tool-up
/// travel, the nearest-neighbour tour across parts before the moves, and
/// the lower bound, mm; on one sheet and on six copies side by side (the
/// tour part by part wins on both under the laser profile, then shortened
/// by the moves across parts; the tour across parts wins with holding
/// tabs; see the nested panel below for more of the tour across parts).
/// A job's travel, nearest-neighbour travel and lower bound are `want` to
/// 0.001 mm, and no item is cut after an outline around it.
fn assert_travel(s: &crate::fab::JobStats, want: [f64; 3], what: &str) {
    let got = [
        s.travel_length_mm,
        s.travel_greedy_mm,
        s.travel_lower_bound_mm,
    ];
    for (g, w) in got.iter().zip(want) {
        assert!((g - w).abs() < 1e-3, "{what}: {got:?}");
    }
    assert_eq!(s.precedence_violations, 0, "{what}");
}

#[test]
fn the_reference_plans_travel_what_the_report_says() {
    use crate::build::build;
    use crate::fab::{plan_many, Profile};
    use crate::input::Design;
    use crate::sheet::Sheet;
    use kurbo::{Affine, Vec2};
    let sheet = build(&Design::reference()).unwrap().sheet;
    let bb = sheet.bounding_box();
    let copies: Vec<Sheet> = (0..6)
        .map(|k| {
            let (c, r) = ((k % 3) as f64, (k / 3) as f64);
            sheet.transformed(Affine::translate(Vec2::new(
                c * (bb.width() + 5.0) - bb.x0,
                r * (bb.height() + 5.0) - bb.y0,
            )))
        })
        .collect();
    // Outlines cut as open pieces between holding tabs.
    let tabbed = Profile {
        tabs: 2,
        ..Profile::built_in("laser").unwrap()
    };
    for (profile, n, want) in [
        ("plain", 1, [364.335, 437.930, 114.150]),
        ("laser", 1, [546.899, 669.998, 255.526]),
        ("laser", 6, [3584.789, 4585.943, 1509.905]),
        // Scores and marks before any cut.
        ("blade", 1, [829.730, 1040.401, 294.295]),
        ("tabbed", 1, [589.601, 733.148, 408.751]),
    ] {
        let refs: Vec<&Sheet> = copies.iter().take(n).collect();
        let prof = if profile == "tabbed" {
            tabbed.clone()
        } else {
            Profile::built_in(profile).unwrap()
        };
        let s = plan_many(&refs, &prof).unwrap().stats;
        assert_travel(&s, want, &format!("{profile}, {n} copies"));
    }
}

/// The point that places an item under an outline is the midpoint of its
/// first segment along the segment: the chord's for a line, the arc's for
/// an arc (bulge × half the chord off the chord, to the right of a
/// counter-clockwise arc's way), whatever the sweep; a lone point is itself.
#[test]
fn an_item_is_placed_by_the_midpoint_of_its_first_segment() {
    use crate::geom::Vertex;
    // From (-5, 5) up to (-5, 15): chord 10 mm, midpoint (-5, 10).
    let arc = |bulge: f64| FabPath {
        vertices: vec![
            Vertex {
                p: Point::new(-5.0, 5.0),
                bulge,
            },
            Vertex {
                p: Point::new(-5.0, 15.0),
                bulge: 0.0,
            },
        ],
        closed: false,
    };
    for (bulge, x) in [
        (0.0, -5.0),
        (0.5, -2.5),
        (-0.5, -7.5),
        (1.0, 0.0),
        (-1.0, -10.0),
        (1.6, 3.0),
        (-1.6, -13.0),
    ] {
        let p = probe(&arc(bulge));
        assert!(
            (p - Point::new(x, 10.0)).hypot() < 1e-9,
            "bulge {bulge}: {p:?}"
        );
    }
    // Half circles on a slanted chord, from (0, 0) to (6, 8): radius 5
    // about (3, 4), the middle a quarter turn from the start.
    for (bulge, want) in [(1.0, Point::new(7.0, 1.0)), (-1.0, Point::new(-1.0, 7.0))] {
        let mut half = arc(bulge);
        half.vertices[0].p = Point::ZERO;
        half.vertices[1].p = Point::new(6.0, 8.0);
        let p = probe(&half);
        assert!((p - want).hypot() < 1e-9, "bulge {bulge}: {p:?}");
    }
    let dot = FabPath {
        vertices: vec![Vertex {
            p: Point::new(2.0, 3.0),
            bulge: 0.0,
        }],
        closed: false,
    };
    assert_eq!(probe(&dot), Point::new(2.0, 3.0));
    // An arc from outside a 20 mm square whose middle alone is inside it
    // is cut before the square, though the head, starting by the square's
    // far corner, meets the square first; bulging the other way (all
    // outside) it is cut after.
    for (bulge, arc_first) in [(1.6, true), (-1.6, false)] {
        let items = vec![
            item(
                FabPath::closed(Contour::rect(0.0, 0.0, 20.0, 20.0)),
                Layer::CutOuter,
            ),
            item(arc(bulge), Layer::CutInner),
        ];
        let o = order(items, &[], Point::new(30.0, 30.0), false);
        let first = o.items[0].layer;
        assert_eq!(first == Layer::CutInner, arc_first, "bulge {bulge}");
        assert_eq!(o.precedence_violations, 0);
    }
}

/// The travel the report gives is the travel of the order the files hold:
/// from the start to each path's first vertex, and on from its last (a
/// closed path's first again), so every closed path starts where the tour
/// enters it and every open one runs the way the tour runs it.
#[test]
fn the_reported_travel_is_the_travel_of_the_paths_as_ordered() {
    let mut next = xorshift(0x0123_4567_89ab_cdef);
    let mut items = Vec::new();
    for _ in 0..5 {
        let (x, y) = (200.0 * next(), 200.0 * next());
        items.push(item(
            FabPath::closed(Contour::rect(x, y, 20.0, 20.0)),
            Layer::CutOuter,
        ));
        items.push(item(
            FabPath::closed(Contour::rect(x + 3.0 + 10.0 * next(), y + 4.0, 3.0, 2.0)),
            Layer::CutInner,
        ));
        let a = Point::new(x + 2.0, y + 10.0 + 5.0 * next());
        let b = Point::new(x + 18.0, y + 12.0);
        items.push(item(FabPath::line(a, b), Layer::CutInner));
    }
    let start = Point::new(210.0, 5.0);
    let o = order(items, &[], start, false);
    let mut at = start;
    let mut travel = 0.0;
    for it in &o.items {
        travel += at.distance(it.path.start());
        at = if it.path.closed {
            it.path.start()
        } else {
            it.path.end()
        };
    }
    assert!(
        (travel - o.travel_mm).abs() < 1e-9,
        "{travel} against {}",
        o.travel_mm
    );
    assert_eq!(o.precedence_violations, 0);
}

/// Copies nested on one sheet as `cutfold panel` places them (turned and
/// interlocked): the tour across parts is the shorter there (1,788.92 mm
/// against 1,943.74 mm per part for three), and its figures are pinned.
#[test]
fn a_nested_panel_takes_the_tour_across_parts() {
    use crate::build::build;
    use crate::fab::{plan_many, Profile};
    use crate::input::Design;
    let sheet = build(&Design::reference()).unwrap().sheet;
    // Three copies on 300 × 300 mm, and eight on 600 × 400 mm: 1,184
    // paths, so the joined tour's moves reach past its 500th path (the
    // reversal cap limits a reversal's length, not where it starts).
    // Twenty-four (3,552 paths) take the search into rounds where only
    // the paths by a changed leg are looked at.
    for (n, stock, want) in [
        (3, (300.0, 300.0), [1613.780, 2084.122, 748.973]),
        (8, (600.0, 400.0), [4872.910, 5902.752, 1984.111]),
        (24, (1000.0, 600.0), [14043.430, 16458.872, 5941.414]),
    ] {
        let panel =
            crate::panel::place_shapes(std::slice::from_ref(&sheet), n, stock, 3.0).unwrap();
        assert_eq!(panel.stocks.len(), 1);
        let refs: Vec<&crate::sheet::Sheet> = panel.stocks[0].sheets.iter().collect();
        let s = plan_many(&refs, &Profile::built_in("laser").unwrap())
            .unwrap()
            .stats;
        assert_travel(&s, want, &format!("{n} nested copies"));
    }
}

#[test]
fn a_hole_by_the_corner_the_outline_starts_at_is_still_cut_first() {
    // A 100 × 4 mm strip with a 2 mm hole near its left end, a free line
    // below the strip's middle, the head left of the strip. Cutting the
    // strip first (from the corner by the head), then the hole, then the
    // line is 6 mm shorter than the best order that keeps the hole first:
    // a reversal of the first two, the hole moved past the strip, or the
    // strip moved before the hole would each gain. The plan takes none.
    let strip = item(
        FabPath::closed(Contour::rect(0.0, 0.0, 100.0, 4.0)),
        Layer::CutOuter,
    );
    let hole = item(
        FabPath::closed(Contour::rect(3.0, 1.0, 2.0, 2.0)),
        Layer::CutInner,
    );
    let line = item(
        FabPath::line(Point::new(50.0, -3.0), Point::new(52.0, -3.0)),
        Layer::FoldValley,
    );
    let start = Point::new(-10.0, 0.0);
    let o = order(vec![strip, hole, line], &[], start, false);
    assert_eq!(o.precedence_violations, 0);
    let layers: Vec<Layer> = o.items.iter().map(|i| i.layer).collect();
    assert_eq!(
        layers,
        vec![Layer::CutInner, Layer::CutOuter, Layer::FoldValley]
    );
    // Head to the hole's corner (3, 1), on to the strip's corner (0, 0),
    // round the strip and on to the line.
    let starts: Vec<Point> = o.items.iter().map(|i| i.path.start()).collect();
    assert_eq!(
        starts,
        vec![Point::new(3.0, 1.0), Point::ZERO, Point::new(50.0, -3.0)]
    );
    let want = start.distance(Point::new(3.0, 1.0))
        + Point::new(3.0, 1.0).distance(Point::ZERO)
        + Point::ZERO.distance(Point::new(50.0, -3.0));
    assert!(
        (o.travel_mm - want).abs() < 1e-9,
        "{} vs {want}",
        o.travel_mm
    );
}

#[test]
fn a_sheet_with_nothing_to_mark_plans_the_same_with_marks_first() {
    // The blade profile runs marks before cuts; a sheet of cuts only has an
    // empty marking phase, and its plan is the plan without that phase.
    let items = || {
        vec![
            item(
                FabPath::closed(Contour::rect(0.0, 0.0, 20.0, 20.0)),
                Layer::CutOuter,
            ),
            item(
                FabPath::closed(Contour::rect(5.0, 5.0, 3.0, 3.0)),
                Layer::CutInner,
            ),
            item(
                FabPath::line(Point::new(30.0, 0.0), Point::new(30.0, 10.0)),
                Layer::FoldValley,
            ),
        ]
    };
    let plain = order(items(), &[], Point::ZERO, false);
    let marks = order(items(), &[], Point::ZERO, true);
    assert_eq!(marks.precedence_violations, 0);
    assert_eq!(marks.items.len(), 3);
    assert_eq!(marks.travel_mm.to_bits(), plain.travel_mm.to_bits());
    let starts = |o: &Ordered| -> Vec<Point> { o.items.iter().map(|i| i.path.start()).collect() };
    assert_eq!(starts(&marks), starts(&plain));
}

#[test]
fn of_two_equally_near_corners_the_first_is_entered() {
    // The head straight below the middle of a square's bottom edge: its
    // first two corners are equally near, and the plan enters at the
    // first (ties keep the lower vertex, so the file does not depend on
    // rounding).
    let sq = item(
        FabPath::closed(Contour::rect(0.0, 0.0, 10.0, 10.0)),
        Layer::CutOuter,
    );
    let o = order(vec![sq], &[], Point::new(5.0, -10.0), false);
    assert_eq!(o.items[0].path.start(), Point::ZERO);
    let want = Point::new(5.0, -10.0).distance(Point::ZERO);
    assert!((o.travel_mm - want).abs() < 1e-9, "{}", o.travel_mm);
}

/// The node of a tour unit (the joined tour holds paths only).
fn node_of(u: &Unit) -> usize {
    match *u {
        Unit::Node { node, .. } => node,
        Unit::Block { .. } => unreachable!("the joined tour holds paths only"),
    }
}

/// A tour unit as (node, entry).
fn key_of(u: &Unit) -> (usize, usize) {
    match *u {
        Unit::Node { node, e } => (node, e),
        Unit::Block { .. } => unreachable!("the joined tour holds paths only"),
    }
}

/// Every node of `nodes` in turn, each entered at its first point.
fn in_turn(nodes: &[Node]) -> Vec<Unit> {
    (0..nodes.len())
        .map(|node| Unit::Node { node, e: 0 })
        .collect()
}

/// The joined search's don't-look bits: a leg wakes the two paths it
/// joins, for the rest of the round and the next; a new round looks only
/// at what the round before woke.
#[test]
fn a_changed_leg_wakes_its_two_paths_for_the_next_round() {
    use super::global::Awake;
    let seq: Vec<Unit> = (0..4).map(|node| Unit::Node { node, e: 0 }).collect();
    let mut a = Awake::all(4);
    assert_eq!(a.now, [true; 4]);
    // Nothing woke in the first round: the next has nothing to look at.
    assert!(!a.turn());
    assert_eq!(a.now, [false; 4]);
    // The leg from the head into position 0, the one into 2, and the
    // free end after the last path.
    a.wake(&seq, 0, &node_of);
    assert_eq!(a.now, [true, false, false, false]);
    a.wake(&seq, 2, &node_of);
    a.wake(&seq, 4, &node_of);
    assert_eq!(a.now, [true, true, true, true]);
    assert_eq!(a.next, [true, true, true, true]);
    assert!(a.turn());
    assert_eq!(a.next, [false; 4]);
    let mut b = Awake::all(4);
    b.turn();
    b.wake(&seq, 3, &node_of);
    assert!(b.turn());
    assert_eq!(b.now, [false, false, true, true]);
}

/// A run moved along the joined tour lands where asked and wakes the
/// paths of the three legs that changed: into and out of its new place,
/// and the one that closes the gap it left; no other path.
#[test]
fn a_moved_run_wakes_the_paths_of_the_legs_it_changed() {
    use super::global::Awake;
    // (run, before position, order after, woken)
    for (run, q, order, woken) in [
        // Forward: 1, 2 go before 8.
        (
            (1, 2),
            8,
            [0, 3, 4, 5, 6, 7, 1, 2, 8, 9],
            vec![0, 1, 2, 3, 7, 8],
        ),
        // Backward: 6, 7 go before 2.
        (
            (6, 7),
            2,
            [0, 1, 6, 7, 2, 3, 4, 5, 8, 9],
            vec![1, 2, 5, 6, 7, 8],
        ),
    ] {
        let mut seq: Vec<Unit> = (0..10).map(|node| Unit::Node { node, e: 0 }).collect();
        let mut pos: Vec<usize> = (0..10).collect();
        let mut a = Awake::all(10);
        a.turn();
        Planner::place_run(&mut seq, &mut pos, &mut a, run, q, &node_of, |_| {});
        let got: Vec<usize> = seq.iter().map(node_of).collect();
        assert_eq!(got, order, "{run:?} to {q}");
        for (p, &k) in got.iter().enumerate() {
            assert_eq!(pos[k], p, "{run:?} to {q}: position of {k}");
        }
        let awake: Vec<usize> = (0..10).filter(|&k| a.now[k]).collect();
        assert_eq!(awake, woken, "{run:?} to {q}");
        assert_eq!(a.next, a.now);
    }
}

/// A run carried along the joined tour keeps the precedence: a path may
/// not pass what it must precede (or follow); a run holding a part's
/// contents and its outline may go anywhere as it runs, never reversed.
#[test]
fn a_run_holding_a_pair_moves_whole_only_the_way_it_runs() {
    use super::global::Prec;
    let seq: Vec<Unit> = (0..6).map(|node| Unit::Node { node, e: 0 }).collect();
    let pos: Vec<usize> = (0..6).collect();
    // Path 1 (a hole) must run before path 2 (its outline).
    let mut later = vec![Vec::new(); 6];
    let mut earlier = vec![Vec::new(); 6];
    later[1].push(2);
    earlier[2].push(1);
    let prec = Prec { later, earlier };
    let may = |run: (usize, usize), q: usize, rev: bool| {
        Planner::may_move(&seq, &pos, run, q, rev, &prec, &node_of)
    };
    // The pair whole, forward and back.
    assert!(may((1, 2), 5, false));
    assert!(may((1, 2), 0, false));
    assert!(may((1, 2), 6, false));
    assert!(!may((1, 2), 5, true));
    assert!(!may((1, 2), 0, true));
    // One of the pair past the other.
    assert!(!may((1, 1), 5, false));
    assert!(!may((0, 1), 4, false));
    assert!(!may((2, 2), 0, false));
    assert!(!may((2, 3), 1, false));
    // Past it but not over it: the hole back, the outline on.
    assert!(may((1, 1), 0, false));
    assert!(may((2, 2), 5, true));
    // Paths outside the pair go anywhere, either way.
    assert!(may((4, 5), 0, true));
    assert!(may((3, 3), 0, false));
}

/// Scattered parts for the joined search: each an open dash (a score)
/// and a closed square around it that must run after it (the pair as
/// `Prec` gives it), in nearest-neighbour-free order: part `k`'s two
/// paths are nodes `2k` and `2k + 1`.
fn scattered_pairs(parts: usize, seed: u64) -> (Vec<Node>, global::Prec) {
    let mut next = xorshift(seed);
    let mut nodes = Vec::new();
    let mut later = vec![Vec::new(); 2 * parts];
    let mut earlier = vec![Vec::new(); 2 * parts];
    for k in 0..parts {
        let (x, y) = (400.0 * next(), 400.0 * next());
        nodes.push(Node {
            pts: vec![Point::new(x + 2.0, y + 5.0), Point::new(x + 8.0, y + 5.0)],
            closed: false,
            phase: 1,
            parent: None,
            member_of: None,
            holders: Vec::new(),
        });
        nodes.push(Node {
            pts: Contour::rect(x, y, 10.0, 10.0)
                .vertices
                .iter()
                .map(|v| v.p)
                .collect(),
            closed: true,
            phase: 1,
            parent: None,
            member_of: None,
            holders: Vec::new(),
        });
        later[2 * k].push(2 * k + 1);
        earlier[2 * k + 1].push(2 * k);
    }
    (nodes, global::Prec { later, earlier })
}

/// Whether every path runs once and each dash before its square.
fn keeps_pairs(seq: &[Unit], prec: &global::Prec) -> bool {
    let mut pos = vec![usize::MAX; prec.later.len()];
    for (p, u) in seq.iter().enumerate() {
        pos[node_of(u)] = p;
    }
    !pos.contains(&usize::MAX)
        && seq.len() == pos.len()
        && (0..pos.len()).all(|k| prec.later[k].iter().all(|&m| pos[k] < pos[m]))
}

/// The kicks after the rounds: the tour never gets longer, every pair
/// holds, the same tour and seed give the same result, and on scattered
/// parts they find what the rounds did not.
#[test]
fn kicks_never_lengthen_the_tour_and_keep_every_pair() {
    use super::global::Search;
    let head = Point::ZERO;
    let mut shorter = 0;
    for seed in 1..=12u64 {
        let (nodes, prec) = scattered_pairs(40, seed * 0x9e37_79b9);
        let pl = Planner {
            nodes: &nodes,
            conts: &[],
        };
        // Each part's dash, then its square: a valid tour to start from.
        let mut seq = in_turn(&nodes);
        let mut s = Search::new(&pl, &prec, head, None, &mut seq);
        s.rounds();
        drop(s);
        let after_rounds = pl.travel(&seq, head);
        let mut again = seq.clone();
        let mut s = Search::new(&pl, &prec, head, None, &mut seq);
        s.kicks(400);
        drop(s);
        let after_kicks = pl.travel(&seq, head);
        assert!(
            after_kicks <= after_rounds + 1e-9,
            "{seed}: {after_kicks} > {after_rounds}"
        );
        assert!(keeps_pairs(&seq, &prec), "seed {seed}");
        let mut s = Search::new(&pl, &prec, head, None, &mut again);
        s.kicks(400);
        drop(s);
        let same = seq.iter().zip(&again).all(|(a, b)| key_of(a) == key_of(b));
        assert!(same, "seed {seed}: kicks drawn differently");
        if after_kicks < after_rounds - 1.0 {
            shorter += 1;
        }
    }
    assert!(
        shorter >= 10,
        "{shorter} of 12 tours shortened by more than 1 mm"
    );
}

/// A kick that does not pay is taken back exactly: the kick, and every
/// move the search made after it, undone last first, leave the tour and
/// the positions as they were.
#[test]
fn a_kick_taken_back_leaves_the_tour_as_it_was() {
    use super::global::Search;
    let head = Point::ZERO;
    let (nodes, prec) = scattered_pairs(30, 7);
    let pl = Planner {
        nodes: &nodes,
        conts: &[],
    };
    let mut seq = in_turn(&nodes);
    let mut s = Search::new(&pl, &prec, head, None, &mut seq);
    s.rounds();
    let was: Vec<(usize, usize)> = s.seq.iter().map(key_of).collect();
    let travel = pl.travel(s.seq, head);
    let mut moved = 0;
    for a in (0..40).step_by(3) {
        s.undo.on = true;
        s.undo.saved.clear();
        let Some(added) = s.kick(a, 4, 5) else {
            continue;
        };
        let gain = s.descend();
        // The kick and the search after it changed the tour.
        assert!(s.undo.saved.len() >= 2 || added.abs() < 1e-9);
        let changed = pl.travel(s.seq, head);
        assert!((changed - (travel + added - gain)).abs() < 1e-6, "{a}");
        moved += s.undo.saved.len();
        s.take_back();
        let now: Vec<(usize, usize)> = s.seq.iter().map(key_of).collect();
        assert_eq!(now, was, "kick at {a}");
        for (p, u) in s.seq.iter().enumerate() {
            assert_eq!(s.pos[node_of(u)], p, "kick at {a}");
        }
    }
    assert!(moved > 10, "{moved}");
}

/// Five kicks a path on a small sheet, up to 1,000; one for every two
/// paths on a large one, at most 4,000.
#[test]
fn the_kicks_grow_with_the_tour_up_to_a_cap() {
    use super::global::kicks_for;
    for (n, want) in [
        (0, 0),
        (1, 5),
        (148, 740),
        (199, 995),
        (200, 1_000),
        (2_000, 1_000),
        (2_004, 1_002),
        (7_400, 3_700),
        (8_001, 4_000),
        (74_000, 4_000),
    ] {
        assert_eq!(kicks_for(n), want, "{n}");
    }
}

/// The kicks on pieces of a long tour: the paths pinned between the
/// pieces stay where they were, no path leaves its piece, the tour gets
/// no longer and every pair holds.
#[test]
fn kicks_on_pieces_keep_the_pinned_paths_and_every_pair() {
    const PIECES_MM: f64 = 2_500.970_735_822;
    use super::global::Search;
    let head = Point::ZERO;
    let (nodes, prec) = scattered_pairs(60, 11);
    let pl = Planner {
        nodes: &nodes,
        conts: &[],
    };
    let mut seq = in_turn(&nodes);
    Search::new(&pl, &prec, head, None, &mut seq).rounds();
    let before = seq.clone();
    let was = pl.travel(&seq, head);
    // 120 paths in pieces of at most 30: 4 pieces of 29 paths, pinned at
    // 29, 59 and 89.
    pl.kick_pieces(&mut seq, head, &prec, 30);
    let now = pl.travel(&seq, head);
    assert!(now < was - 1.0, "{now} against {was}");
    // Pinned: the pieces, their kicks (kicks_for(120) = 600, 150 each)
    // and their seeds give this tour and no other.
    assert!((now - PIECES_MM).abs() < 1e-6, "{now}");
    assert!(keeps_pairs(&seq, &prec));
    for pin in [29, 59, 89] {
        assert_eq!(node_of(&seq[pin]), node_of(&before[pin]), "pin {pin}");
    }
    for (lo, hi) in [(0, 29), (30, 59), (60, 89), (90, 120)] {
        let mut a: Vec<usize> = seq[lo..hi].iter().map(node_of).collect();
        let mut b: Vec<usize> = before[lo..hi].iter().map(node_of).collect();
        a.sort_unstable();
        b.sort_unstable();
        assert_eq!(a, b, "piece {lo}..{hi}");
    }
    // Kicks were kept in more than one piece.
    let changed = [(0, 29), (30, 59), (60, 89), (90, 120)]
        .iter()
        .filter(|&&(lo, hi)| (lo..hi).any(|p| key_of(&seq[p]) != key_of(&before[p])))
        .count();
    assert!(changed >= 2, "{changed} pieces changed");
}

/// After a kick only the woken paths are looked at, so a run that ends at
/// the woken path must be tried too, even when it starts at the tour's
/// first path: here two far paths run first, and the one move that pays
/// from the second of them is carrying both to the end.
#[test]
fn a_woken_path_carries_the_run_that_ends_at_it_from_the_tour_start() {
    use super::global::{Prec, Search};
    // A dash of no length: entering it at either end is the same.
    let dash = |x: f64, y: f64| Node {
        pts: vec![Point::new(x, y), Point::new(x, y)],
        closed: false,
        phase: 1,
        parent: None,
        member_of: None,
        holders: Vec::new(),
    };
    // Two far dashes, then four near the head in a column: every near
    // dash is about as far from the far ones, so no reversal pays.
    let nodes = vec![
        dash(100.0, 0.0),
        dash(101.0, 0.0),
        dash(1.0, -1.5),
        dash(1.0, -0.5),
        dash(1.0, 0.5),
        dash(1.0, 1.5),
    ];
    // The first far dash runs before the second (as a hole before its
    // outline), so no move may carry the second alone or turn the two
    // round: only the run of both can go.
    let mut prec = Prec {
        later: vec![Vec::new(); nodes.len()],
        earlier: vec![Vec::new(); nodes.len()],
    };
    prec.later[0].push(1);
    prec.earlier[1].push(0);
    let pl = Planner {
        nodes: &nodes,
        conts: &[],
    };
    let head = Point::ZERO;
    let mut seq = in_turn(&nodes);
    let before = pl.travel(&seq, head);
    let mut s = Search::new(&pl, &prec, head, None, &mut seq);
    // Only the second far dash awake, as a kick leaves it.
    s.awake.now.fill(false);
    s.awake.queue.clear();
    s.awake.next[1] = true;
    s.awake.queue.push(1);
    let gain = s.descend();
    let order: Vec<usize> = s.seq.iter().map(node_of).collect();
    let after = pl.travel(&seq, head);
    assert!(
        (before - after - gain).abs() < 1e-9,
        "{before} {after} {gain}"
    );
    assert!(gain > 90.0, "{gain}: {order:?}");
    assert_eq!(&order[..4], &[2, 3, 4, 5], "{order:?}");
}
