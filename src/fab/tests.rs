//! Unit tests of the cut plan.
use super::*;
use crate::build::build;
use crate::input::Design;

fn reference_plan(profile: &str) -> Plan {
    let b = build(&Design::reference()).unwrap();
    plan(&b.sheet, &Profile::built_in(profile).unwrap()).unwrap()
}

#[test]
fn everything_inside_an_outline_is_cut_before_it() {
    for profile in ["plain", "laser", "blade"] {
        let p = reference_plan(profile);
        let outlines: Vec<(usize, Contour)> = p
            .items
            .iter()
            .enumerate()
            .filter(|(_, it)| it.what == What::Outline && it.path.closed)
            .map(|(k, it)| {
                (
                    k,
                    Contour {
                        vertices: it.path.vertices.clone(),
                    },
                )
            })
            .collect();
        assert!(!outlines.is_empty());
        for (k, it) in p.items.iter().enumerate() {
            // Lines the tool does not make (a plain profile's folds) are
            // drawn, not cut: no order applies to them.
            if it.what == What::Outline || it.op == Op::Info {
                continue;
            }
            let mid = it.path.start();
            for (o, c) in &outlines {
                // Strictly inside: a dash that ends on the outline (a fold
                // meeting the sheet's edge) is not held by it.
                let on_edge = c
                    .segments()
                    .any(|s| crate::geom::point_segment_distance(mid, s.a, s.b) < 1e-3);
                if c.contains(mid) && !on_edge {
                    assert!(
                        k < *o,
                        "{profile}: {} at {k} after its outline at {o}",
                        it.what
                    );
                }
            }
        }
    }
}

#[test]
fn the_job_counts_what_the_plan_holds() {
    let p = reference_plan("laser");
    let closed_cuts = p
        .items
        .iter()
        .filter(|i| i.op == Op::Cut && i.path.closed)
        .count();
    assert_eq!(p.stats.closed_contours, closed_cuts);
    let pierces = p.items.iter().filter(|i| i.op == Op::Cut).count();
    assert_eq!(p.stats.pierces, pierces);
    let cut: f64 = p
        .items
        .iter()
        .filter(|i| i.op == Op::Cut)
        .map(|i| i.path.length_mm())
        .sum();
    assert!((p.stats.cut_length_mm - cut).abs() < 1e-6);
    assert!(p.stats.travel_length_mm <= p.stats.travel_greedy_mm + 1e-9);
    assert!(p.stats.job_time_s > 0.0);
}

#[test]
fn perforations_are_whole_dashes_centred_inside_the_margins() {
    let prof = Profile::built_in("laser").unwrap();
    let (c, g, m) = (
        prof.perforation_cut_mm,
        prof.perforation_gap_mm,
        prof.perforation_margin_mm,
    );
    let dashes = perforation(Point::new(0.0, 0.0), Point::new(20.0, 0.0), &prof, false);
    // 18 mm between the margins hold 6 dashes of 2 mm with 1 mm gaps
    // (17 mm), centred: 0.5 mm extra at each end.
    assert_eq!(dashes.len(), 6);
    assert!((dashes[0].0.x - (m + 0.5)).abs() < 1e-9, "{:?}", dashes[0]);
    assert!(
        (dashes[5].1.x - (20.0 - m - 0.5)).abs() < 1e-9,
        "{:?}",
        dashes[5]
    );
    for w in dashes.windows(2) {
        assert!((w[0].1.x - w[0].0.x - c).abs() < 1e-9);
        assert!((w[1].0.x - w[0].1.x - g).abs() < 1e-9);
    }
    // A fold shorter than both margins gets no dash at all.
    assert!(perforation(Point::new(0.0, 0.0), Point::new(1.5, 0.0), &prof, false).is_empty());
}

/// Lines the tool does not make (the plain profile's folds, drawn) come
/// after everything it makes, grouped in the layer order the files use.
#[test]
fn drawn_lines_follow_the_cuts_in_layer_order() {
    let p = reference_plan("plain");
    let first_info = p
        .items
        .iter()
        .position(|it| it.op == Op::Info)
        .expect("the plain profile draws its folds");
    assert!(p.items[first_info..].iter().all(|it| it.op == Op::Info));
    let rank = |l: Layer| LAYER_ORDER.iter().position(|&m| m == l).unwrap();
    let ranks: Vec<usize> = p.items[first_info..]
        .iter()
        .map(|it| rank(it.layer))
        .collect();
    assert!(ranks.windows(2).all(|w| w[0] <= w[1]), "{ranks:?}");
    // More than one layer, so the grouping is seen.
    assert!(ranks.first() < ranks.last(), "{ranks:?}");
}

#[test]
fn each_built_in_profile_plans_the_reference_job_it_describes() {
    // Cut, score and engrave lengths (mm), the job time (s), pierces and
    // closed contours of the reference under each built-in profile: the
    // kerf, the fold styles and perforation dashes, the speeds and the
    // pierce time of each show in these numbers.
    for (name, mm_s, counts) in [
        ("plain", [1057.655, 0.0, 104.0, 57.088], [10, 10]),
        ("laser", [1244.475, 0.0, 356.103, 70.568], [128, 10]),
        ("blade", [1165.655, 126.0, 333.518, 205.815], [118, 10]),
        ("print", [1284.655, 0.0, 104.0, 74.395], [109, 10]),
        ("origami-sim", [1057.655, 0.0, 104.0, 57.088], [10, 10]),
    ] {
        let plan = reference_plan(name);
        let s = &plan.stats;
        assert_eq!(s.profile, name);
        let got = [
            s.cut_length_mm,
            s.score_length_mm,
            s.engrave_length_mm,
            s.job_time_s,
        ];
        for (g, w) in got.iter().zip(mm_s) {
            assert!((g - w).abs() < 1e-3, "{name}: {got:?}");
        }
        assert_eq!([s.pierces, s.closed_contours], counts, "{name}");
        // Copper pads and routes: engraved by the laser, drawn for the
        // others, left out for Origami Simulator.
        let ops: Vec<Op> = plan
            .items
            .iter()
            .filter(|i| i.layer == crate::sheet::Layer::Conductor)
            .map(|i| i.op)
            .collect();
        match name {
            "origami-sim" => assert!(ops.is_empty()),
            "laser" => assert!(!ops.is_empty() && ops.iter().all(|&o| o == Op::Engrave)),
            _ => assert!(
                !ops.is_empty() && ops.iter().all(|&o| o == Op::Info),
                "{name}"
            ),
        }
    }
    assert_eq!(crate::fab::profile::BUILT_IN.len(), 5);
}

#[test]
fn valley_dashes_are_even_and_centred_between_the_margins() {
    // 20 mm fold, 1 mm uncut at each end: six 2 mm dashes with 1 mm gaps
    // take 17 of the 18 mm, centred.
    let p = Profile::default();
    let d = perforation(Point::ZERO, Point::new(20.0, 0.0), &p, false);
    let want: Vec<(Point, Point)> = (0..6)
        .map(|k| {
            let s = 1.5 + 3.0 * k as f64;
            (Point::new(s, 0.0), Point::new(s + 2.0, 0.0))
        })
        .collect();
    assert_eq!(d, want);
}

#[test]
fn mountain_dashes_alternate_long_and_short() {
    // Long 2 mm and short 2/3 mm dashes, 1 mm apart, on a vertical 12 mm
    // fold: 2 + 1.67 + 3 + 1.67 = 8.33 mm of the 10 fit, centred.
    let p = Profile::default();
    let d = perforation(Point::ZERO, Point::new(0.0, 12.0), &p, true);
    let lens: Vec<f64> = d.iter().map(|(a, b)| a.distance(*b)).collect();
    let want = [2.0, 2.0 / 3.0, 2.0, 2.0 / 3.0];
    assert_eq!(lens.len(), 4, "{d:?}");
    for (l, w) in lens.iter().zip(want) {
        assert!((l - w).abs() < 2e-6, "{lens:?}");
    }
    let first = (10.0 - (2.0 * 2.0 + 2.0 * 2.0 / 3.0 + 3.0)) / 2.0 + 1.0;
    assert!((d[0].0.y - first).abs() < 2e-6 && d[0].0.x == 0.0, "{d:?}");
    assert!((d[1].0.y - d[0].1.y - 1.0).abs() < 2e-6);
}

#[test]
fn a_fold_shorter_than_a_dash_is_one_cut_and_one_inside_its_margins_none() {
    let p = Profile::default();
    // 3 mm: 1 mm available, shorter than a 2 mm dash.
    let d = perforation(Point::ZERO, Point::new(3.0, 0.0), &p, false);
    assert_eq!(d, vec![(Point::new(1.0, 0.0), Point::new(2.0, 0.0))]);
    // 2 mm: nothing left between the margins.
    assert!(perforation(Point::ZERO, Point::new(2.0, 0.0), &p, false).is_empty());
    // Exactly one dash fits 4 mm.
    let d = perforation(Point::ZERO, Point::new(4.0, 0.0), &p, false);
    assert_eq!(d, vec![(Point::new(1.0, 0.0), Point::new(3.0, 0.0))]);
}

#[test]
fn holding_tabs_leave_gaps_in_the_middle_of_the_longest_sides() {
    // A 20 × 10 mm rectangle with two 0.5 mm tabs: the gaps sit at the
    // middles of the two 20 mm sides, and the two pieces between them
    // keep the rest of the outline.
    let c = Contour::rect(0.0, 0.0, 20.0, 10.0);
    let pieces = with_tabs(&c, 2, 0.5);
    assert_eq!(pieces.len(), 2);
    assert!(pieces.iter().all(|p| !p.closed));
    let total: f64 = pieces.iter().map(FabPath::length_mm).sum();
    assert!((total - 59.0).abs() < 1e-9, "{total}");
    let ends: Vec<(Point, Point)> = pieces.iter().map(|p| (p.start(), p.end())).collect();
    assert_eq!(
        ends,
        vec![
            (Point::new(10.25, 0.0), Point::new(10.25, 10.0)),
            (Point::new(9.75, 10.0), Point::new(9.75, 0.0)),
        ]
    );
    // One tab: the first of the two longest sides; none: the outline whole.
    let one = with_tabs(&c, 1, 0.5);
    assert_eq!(one.len(), 1);
    assert_eq!(
        (one[0].start(), one[0].end()),
        (Point::new(10.25, 0.0), Point::new(9.75, 0.0))
    );
    assert_eq!(with_tabs(&c, 0, 0.5), vec![FabPath::closed(c.clone())]);
    // Sides no longer than three tab widths get none; 2 mm sides take
    // 0.5 mm tabs.
    let small = Contour::rect(0.0, 0.0, 1.5, 1.5);
    assert_eq!(
        with_tabs(&small, 2, 0.5),
        vec![FabPath::closed(small.clone())]
    );
    assert_eq!(
        with_tabs(&Contour::rect(0.0, 0.0, 2.0, 2.0), 2, 0.5).len(),
        2
    );
}

#[test]
fn hatching_fills_a_zone_at_45_degrees() {
    // A 10 × 10 mm square hatched 1 mm apart: lines at 45° whose lengths
    // add up to the area over the spacing.
    let lines = hatch(&Contour::rect(0.0, 0.0, 10.0, 10.0), 1.0);
    let total: f64 = lines.iter().map(|(a, b)| a.distance(*b)).sum();
    assert!((total - 100.0).abs() < 2.0, "{total}");
    assert!(lines.len() >= 13 && lines.len() <= 15, "{}", lines.len());
    for (a, b) in &lines {
        let d = *b - *a;
        assert!((d.x.abs() - d.y.abs()).abs() < 2e-3, "{a:?} {b:?}");
    }
    // A triangle (the fewest corners a zone has) is hatched too: about its
    // area over the spacing, 50 mm (its corners make it 56).
    let tri = Contour::polygon(&[Point::ZERO, Point::new(10.0, 0.0), Point::new(0.0, 10.0)]);
    let total: f64 = hatch(&tri, 1.0).iter().map(|(a, b)| a.distance(*b)).sum();
    assert!((total - 56.0).abs() < 1.0, "{total}");
}

#[test]
fn job_figures_add_up_over_a_panel() {
    let mut a = reference_plan("blade").stats;
    // Not a plan's (always 0): to see the count add.
    a.precedence_violations = 3;
    let mut sum = JobStats::default();
    sum.add(&a);
    sum.add(&a);
    assert_eq!(sum.profile, "blade");
    let two = |x: f64| 2.0 * x;
    assert_eq!(
        [
            sum.cut_length_mm,
            sum.score_length_mm,
            sum.engrave_length_mm,
            sum.travel_length_mm
        ],
        [
            two(a.cut_length_mm),
            two(a.score_length_mm),
            two(a.engrave_length_mm),
            two(a.travel_length_mm)
        ]
    );
    assert_eq!(
        [
            sum.travel_greedy_mm,
            sum.travel_lower_bound_mm,
            sum.job_time_s
        ],
        [
            two(a.travel_greedy_mm),
            two(a.travel_lower_bound_mm),
            two(a.job_time_s)
        ]
    );
    assert_eq!(
        [sum.pierces, sum.closed_contours, sum.precedence_violations],
        [2 * a.pierces, 2 * a.closed_contours, 6]
    );
    // A named total keeps its name.
    let mut named = JobStats {
        profile: "laser".into(),
        ..JobStats::default()
    };
    named.add(&a);
    assert_eq!(named.profile, "laser");
}

#[test]
fn named_features_carry_their_names_into_the_svg() {
    // Holes, engrave marks, pads and routes (by net: `V+` becomes `V_`)
    // are named in the design; the SVG gives each path its name as a class
    // (outlines and folds none).
    let b = build(&Design::reference()).unwrap();
    let svg = crate::export::svg::to_string(&b, &crate::export::Options::default());
    for (class, n) in [
        ("glue", 3),
        ("tie", 3),
        ("pass", 6),
        ("post_pad", 4),
        ("flap_pad", 2),
        ("supply", 1),
        ("switch_1_out", 2),
        ("switch_2_out", 2),
        ("GND", 4),
        ("V_", 2),
    ] {
        assert_eq!(
            svg.matches(&format!("class=\"{class}\"")).count(),
            n,
            "{class}"
        );
    }
    assert_eq!(svg.matches("class=").count(), 29);
}

#[test]
fn a_cut_that_frees_material_must_close_unless_it_is_tabbed() {
    // Open outlines, openings and holes would leave the part hanging; an
    // outline cut between holding tabs and a perforation dash are open on
    // purpose.
    let open = FabPath::line(Point::ZERO, Point::new(10.0, 0.0));
    let it = |what: What| Item {
        layer: crate::sheet::Layer::CutOuter,
        op: Op::Cut,
        path: open.clone(),
        part: "frame".into(),
        what,
        fold_deg: None,
    };
    let plan = |items: Vec<Item>| Plan {
        items,
        labels: Vec::new(),
        stats: JobStats::default(),
    };
    let p = plan(vec![
        it(What::Outline),
        it(What::Opening),
        it(What::Hole("tie".into())),
        it(What::Perforation),
        it(What::Fold),
    ]);
    let found = drc::check_plan(&p, &Profile::default());
    let msgs: Vec<&str> = found.iter().map(|f| f.message.as_str()).collect();
    assert_eq!(
        msgs,
        vec![
            "the outline does not close: its ends are 10.000 mm apart",
            "the opening does not close: its ends are 10.000 mm apart",
            "the hole tie does not close: its ends are 10.000 mm apart",
        ]
    );
    let tabbed = Profile {
        tabs: 2,
        ..Profile::default()
    };
    let found = drc::check_plan(&p, &tabbed);
    assert_eq!(found.len(), 2, "{found:?}");
}

#[test]
fn holding_tabs_on_a_panel_group_each_outline_of_each_copy() {
    // Two copies side by side with tabbed outlines: each outline's pieces
    // stand for one contour of their own copy, so each copy's holes are
    // cut before the pieces of its outline.
    use kurbo::{Affine, Vec2};
    let b = build(&Design::reference()).unwrap();
    let w = b.sheet.bounding_box().width() + 5.0;
    let two = [
        b.sheet.clone(),
        b.sheet.transformed(Affine::translate(Vec2::new(w, 0.0))),
    ];
    let tabbed = Profile {
        tabs: 2,
        ..Profile::built_in("laser").unwrap()
    };
    let refs: Vec<&crate::sheet::Sheet> = two.iter().collect();
    let p = plan_many(&refs, &tabbed).unwrap();
    assert_eq!(p.stats.precedence_violations, 0);
    let x_mid = two[1].bounding_box().x0 - 2.5;
    for right in [false, true] {
        let mine = |it: &&Item| (it.path.start().x > x_mid) == right;
        let first_piece = p
            .items
            .iter()
            .position(|it| mine(&it) && it.what == What::Outline)
            .unwrap();
        let last_hole = p
            .items
            .iter()
            .rposition(|it| mine(&it) && matches!(it.what, What::Hole(_)))
            .unwrap();
        assert!(
            last_hole < first_piece,
            "copy {right}: {last_hole} vs {first_piece}"
        );
    }
}

#[test]
fn a_laser_set_to_score_its_valleys_times_them_at_its_scoring_speed() {
    // A design script may keep the laser's speeds and score the valleys:
    // the job time is travel at 300 mm/s, cuts at 20, scores at 60,
    // engraving at 100, and 0.02 s a pierce (each score and engraving
    // pierces too).
    let b = build(&Design::reference()).unwrap();
    let p = Profile {
        valley: crate::fab::profile::FoldStyle::Score,
        ..Profile::built_in("laser").unwrap()
    };
    let job = plan(&b.sheet, &p).unwrap();
    let s = &job.stats;
    assert!(s.score_length_mm > 100.0, "{}", s.score_length_mm);
    let marks = job
        .items
        .iter()
        .filter(|i| matches!(i.op, Op::Score | Op::Engrave))
        .count();
    let want = s.travel_length_mm / 300.0
        + s.cut_length_mm / 20.0
        + s.score_length_mm / 60.0
        + s.engrave_length_mm / 100.0
        + (s.pierces + marks) as f64 * 0.02;
    assert!(
        (s.job_time_s - want).abs() < 1e-9,
        "{} vs {want}",
        s.job_time_s
    );
}

/// A face of part `p` with a straight-edged outline through `pts`.
use crate::sheet::test_util::face_through;

fn sheet_of(faces: Vec<crate::sheet::Face>) -> Sheet {
    crate::sheet::test_util::sheet_of("t", faces)
}

#[test]
fn an_opening_is_cut_whole_while_the_outline_around_it_is_tabbed() {
    // Four 10 mm wide faces joined flat around a 10 × 10 mm opening: a
    // 30 × 30 mm outline and the opening. Tabs hold the outline to the
    // stock; the opening's square falls out, so it is cut whole.
    let s = sheet_of(vec![
        face_through(
            "bottom",
            &[
                (0., 0.),
                (30., 0.),
                (30., 10.),
                (20., 10.),
                (10., 10.),
                (0., 10.),
            ],
        ),
        face_through("left", &[(0., 10.), (10., 10.), (10., 20.), (0., 20.)]),
        face_through("right", &[(20., 10.), (30., 10.), (30., 20.), (20., 20.)]),
        face_through(
            "top",
            &[
                (0., 20.),
                (10., 20.),
                (20., 20.),
                (30., 20.),
                (30., 30.),
                (0., 30.),
            ],
        ),
    ]);
    let tabbed = Profile {
        tabs: 2,
        tab_mm: 0.5,
        ..Profile::default()
    };
    let p = plan(&s, &tabbed).unwrap();
    let lengths = |what: What| -> Vec<(bool, f64)> {
        p.items
            .iter()
            .filter(|it| it.what == what)
            .map(|it| (it.path.closed, (it.path.length_mm() * 1e6).round() / 1e6))
            .collect()
    };
    assert_eq!(lengths(What::Opening), vec![(true, 40.0)]);
    // The outline: 120 mm less two 0.5 mm tabs, in two open pieces.
    let outline = lengths(What::Outline);
    assert_eq!(outline.len(), 2);
    assert!(outline.iter().all(|&(closed, _)| !closed));
    assert!((outline.iter().map(|o| o.1).sum::<f64>() - 119.0).abs() < 1e-6);
    assert_eq!(p.stats.precedence_violations, 0);
}

#[test]
fn folds_are_made_only_where_two_faces_meet_and_a_flat_crease_is_a_valley() {
    // Two 10 × 10 mm faces side by side, a 0° crease on the edge they
    // share, and a fold declared on the left face's outer edge, where no
    // face meets it: that one is a cut edge, never scored or perforated.
    let mut s = sheet_of(vec![
        face_through("a", &[(0., 0.), (10., 0.), (10., 10.), (0., 10.)]),
        face_through("b", &[(10., 0.), (20., 0.), (20., 10.), (10., 10.)]),
    ]);
    for (x, faces) in [(10.0, [0, 1]), (0.0, [0, 0])] {
        s.folds.push(crate::sheet::Fold {
            a: Point::new(x, 0.0),
            b: Point::new(x, 10.0),
            angle_deg: 0.0,
            faces,
            part: "p".into(),
        });
    }
    let folds = |profile: &str| -> Vec<(Layer, Op, f64)> {
        plan(&s, &Profile::built_in(profile).unwrap())
            .unwrap()
            .items
            .iter()
            .filter(|it| it.fold_deg.is_some())
            .map(|it| (it.layer, it.op, (it.path.length_mm() * 1e6).round() / 1e6))
            .collect()
    };
    // Drawn whole on a plain sheet; the blade scores valleys; the laser
    // perforates a valley with even dashes (a mountain alternates long and
    // short).
    assert_eq!(folds("plain"), vec![(Layer::FoldValley, Op::Info, 10.0)]);
    assert_eq!(folds("blade"), vec![(Layer::FoldValley, Op::Score, 10.0)]);
    let laser = folds("laser");
    let prof = Profile::built_in("laser").unwrap();
    assert!(!laser.is_empty());
    assert!(
        laser.iter().all(|&(l, op, len)| l == Layer::FoldValley
            && op == Op::Cut
            && (len - prof.perforation_cut_mm).abs() < 1e-6),
        "{laser:?}"
    );
}

#[test]
fn a_profile_takes_hatching_from_0_05_mm_and_up_to_16_tabs() {
    let check = |hatch_mm: f64, tabs: u32| {
        Profile {
            hatch_mm,
            tabs,
            ..Profile::default()
        }
        .check()
        .err()
        .map(|e| format!("{}: {}", e.key, e.message))
    };
    assert_eq!(check(0.0, 0), None);
    assert_eq!(check(0.05, 16), None);
    assert_eq!(
        check(0.049, 0).as_deref(),
        Some("hatch_mm: expected 0 (off) or at least 0.05 mm")
    );
    assert_eq!(
        check(0.0, 17).as_deref(),
        Some("tabs: expected 0 to 16, found 17")
    );
}

#[test]
fn a_profile_colour_is_a_layer_name_and_a_hex_triplet() {
    let check = |layer: &str, colour: &str| {
        Profile {
            colors: [(layer.to_string(), colour.to_string())].into(),
            ..Profile::default()
        }
        .check()
        .err()
        .map(|e| format!("{}: {}", e.key, e.message))
    };
    assert_eq!(check("CUT_OUTER", "#00ff00"), None);
    assert_eq!(
        check("CUTS", "#000000").as_deref(),
        Some("colors.CUTS: not a layer name")
    );
    for bad in ["#00ff0", "00ff000", "#00fg00", "#00ff000"] {
        assert_eq!(
            check("CUT_OUTER", bad),
            Some(format!("colors.CUT_OUTER: expected #RRGGBB, found {bad:?}"))
        );
    }
}
