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
        ("laser", [1244.475, 0.0, 356.103, 70.636], [128, 10]),
        ("blade", [1165.655, 126.0, 333.518, 205.938], [118, 10]),
        ("print", [1284.655, 0.0, 104.0, 74.437], [109, 10]),
        ("origami-sim", [1057.655, 0.0, 104.0, 57.088], [10, 10]),
    ] {
        let s = reference_plan(name).stats;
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
    }
    assert_eq!(crate::fab::profile::BUILT_IN.len(), 5);
}
