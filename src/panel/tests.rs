use super::place_shapes;
use super::raster::{Mask, CELL_MM};
use crate::geom::Contour;
use crate::sheet::test_util::{face_through as face, sheet_of};
use crate::sheet::{Hole, Sheet};
use kurbo::Point;

fn square(design: &str, side_mm: f64) -> Sheet {
    sheet_of(
        design,
        vec![face(
            "s",
            &[(0., 0.), (side_mm, 0.), (side_mm, side_mm), (0., side_mm)],
        )],
    )
}

/// A `side_mm` square frame of four faces around a square opening
/// `bar_mm` in from each edge.
fn frame(side_mm: f64, bar_mm: f64) -> Sheet {
    let (s, b) = (side_mm, bar_mm);
    sheet_of(
        "frame",
        vec![
            face(
                "bottom",
                &[(0., 0.), (s, 0.), (s, b), (s - b, b), (b, b), (0., b)],
            ),
            face("right", &[(s - b, b), (s, b), (s, s - b), (s - b, s - b)]),
            face(
                "top",
                &[
                    (0., s - b),
                    (b, s - b),
                    (s - b, s - b),
                    (s, s - b),
                    (s, s),
                    (0., s),
                ],
            ),
            face("left", &[(0., b), (b, b), (b, s - b), (0., s - b)]),
        ],
    )
}

fn cell_of(m: &Mask, x_mm: f64, y_mm: f64) -> bool {
    m.get((x_mm / CELL_MM) as usize, (y_mm / CELL_MM) as usize)
}

#[test]
fn a_mask_takes_the_film_and_leaves_holes_and_openings_free() {
    // A 40 mm square with a 10 mm round hole at (10, 10); a 60 mm frame
    // with 15 mm bars. The mask's origin is the bounding box's corner
    // less a pad, so the film's (x, y) is at (x + pad, y + pad).
    let mut s = square("holed", 40.0);
    s.holes.push(Hole {
        part: "p".into(),
        name: "h".into(),
        face: 0,
        contour: Contour::circle(Point::new(10.0, 10.0), 5.0),
    });
    let m = Mask::new(&s, 0, 1.5);
    let pad = m.sheet.bounding_box().x0;
    assert!(pad > 0.0);
    for (x, y, taken) in [
        (30.0, 30.0, true), // the film's middle
        (20.0, 20.0, true),
        (10.0, 10.0, false), // the hole's centre
        (-1.8, -1.8, false), // off the corner, beyond the clearance
        (-1.0, 20.0, true),  // within half the clearance of the edge
    ] {
        assert_eq!(cell_of(&m, x + pad, y + pad), taken, "({x}, {y})");
    }
    let f = Mask::new(&frame(60.0, 15.0), 0, 1.5);
    for (x, y, taken) in [(7.0, 30.0, true), (30.0, 7.0, true), (30.0, 30.0, false)] {
        assert_eq!(cell_of(&f, x + pad, y + pad), taken, "frame ({x}, {y})");
    }
    // Turned a quarter: the hole at (10, 10) is now at (30, 10) of the
    // turned square's box.
    let q = Mask::new(&s, 1, 1.5);
    assert!(!cell_of(&q, 30.0 + pad, 10.0 + pad));
    assert!(cell_of(&q, 10.0 + pad, 10.0 + pad));
}

/// Film of every copy on a stock, as polygons in stock coordinates.
fn films(p: &super::Panel, k: usize) -> Vec<Vec<Vec<[f64; 2]>>> {
    p.stocks[k]
        .sheets
        .iter()
        .map(|s| {
            s.faces
                .iter()
                .map(|f| f.outline.flatten(0.05).iter().map(|p| [p.x, p.y]).collect())
                .collect()
        })
        .collect()
}

fn overlap_mm2(a: &[Vec<[f64; 2]>], b: &[Vec<[f64; 2]>]) -> f64 {
    crate::circuit::shape::overlap_mm2(&a.to_vec(), &b.to_vec())
}

#[test]
fn a_small_part_is_not_placed_on_a_big_one() {
    // Largest first: the 100 mm square takes the corner; the 10 mm square
    // must go beside it, not onto its film.
    let p = place_shapes(
        &[square("big", 100.0), square("small", 10.0)],
        1,
        (300.0, 300.0),
        3.0,
    )
    .unwrap();
    assert_eq!(p.stocks.len(), 1);
    let f = films(&p, 0);
    assert_eq!(overlap_mm2(&f[0], &f[1]), 0.0);
    let (big, small) = (&p.placements[0], &p.placements[1]);
    assert_eq!(
        (big.design.as_str(), small.design.as_str()),
        ("big", "small")
    );
    // Beside it: the clearance apart, and at most four cells more (the
    // raster's margin on both parts); the big one in the corner, the
    // clearance from both edges and at most two cells more.
    let gap = small.at_mm.0 - (big.at_mm.0 + 100.0);
    assert!((3.0..=3.0 + 4.0 * CELL_MM).contains(&gap), "{small:?}");
    for v in [big.at_mm.0, big.at_mm.1, small.at_mm.1] {
        assert!(
            (3.0..=3.0 + 2.0 * CELL_MM).contains(&v),
            "{big:?} {small:?}"
        );
    }
}

#[test]
fn a_small_part_goes_into_a_big_one_s_opening() {
    // A 100 mm frame fills a 108 mm stock; the 10 mm square fits only in
    // its 70 mm opening, so both are on one sheet, 3 mm clear of the bars.
    let p = place_shapes(
        &[frame(100.0, 15.0), square("small", 10.0)],
        1,
        (108.0, 108.0),
        3.0,
    )
    .unwrap();
    assert_eq!(p.stocks.len(), 1, "{:?}", p.placements);
    let f = films(&p, 0);
    assert_eq!(overlap_mm2(&f[0], &f[1]), 0.0);
    let s = &p.placements[1];
    assert!(
        s.at_mm.0 >= 3.0 + 15.0 + 3.0 - 1e-9 && s.at_mm.1 >= 21.0 - 1e-9,
        "{s:?}"
    );
}

#[test]
fn the_search_fits_four_oscillators_where_bottom_left_fill_fits_three() {
    // Plain bottom-left fill (budget 0) puts three reference oscillators
    // on a 300 × 300 mm sheet; trying the sequences of quarter turns finds
    // four, and every later sheet reuses that pattern.
    let sheet = crate::build::build(&crate::input::Design::reference())
        .unwrap()
        .sheet;
    let one = std::slice::from_ref(&sheet);
    let plain = super::shape::place_within(one, 4, (300.0, 300.0), 3.0, 0).unwrap();
    let per = |p: &super::Panel| p.stocks.iter().map(|s| s.sheets.len()).collect::<Vec<_>>();
    assert_eq!(per(&plain), [3, 1]);
    let p = place_shapes(one, 10, (300.0, 300.0), 3.0).unwrap();
    assert_eq!(per(&p), [4, 4, 2]);
    let rotations: Vec<u32> = p.placements.iter().map(|p| p.rotation_deg).collect();
    // The first sequence of four the search meets (a later one of equal
    // film does not replace it).
    assert_eq!(&rotations[..4], [0, 180, 270, 180]);
    assert_eq!(&rotations[..4], &rotations[4..8], "the pattern is reused");
    assert_eq!(&rotations[..2], &rotations[8..]);
    let copies: Vec<(usize, usize)> = p.placements.iter().map(|p| (p.stock, p.copy)).collect();
    assert_eq!(copies[..5], [(1, 1), (1, 2), (1, 3), (1, 4), (2, 5)]);
    assert_eq!(copies[9], (3, 10));
    let bb = sheet.bounding_box();
    for (x, pl) in p
        .stocks
        .iter()
        .flat_map(|s| s.sheets.iter())
        .zip(&p.placements)
    {
        // The copy is turned as reported, within the stock less the
        // clearance, its title text left off.
        let b = x.bounding_box();
        let (w, h) = if pl.rotation_deg % 180 == 0 {
            (bb.width(), bb.height())
        } else {
            (bb.height(), bb.width())
        };
        assert!(
            (b.width() - w).abs() < 1e-6 && (b.height() - h).abs() < 1e-6,
            "{pl:?}"
        );
        assert_eq!((b.x0, b.y0), pl.at_mm);
        assert!(
            b.x0 >= 3.0 && b.y0 >= 3.0 && b.x1 <= 297.0 && b.y1 <= 297.0,
            "{pl:?}"
        );
        assert!(x
            .labels
            .iter()
            .all(|l| l.layer != crate::sheet::Layer::Annotate));
    }
    assert!(sheet
        .labels
        .iter()
        .any(|l| l.layer == crate::sheet::Layer::Annotate));
    for k in 0..3 {
        let f = films(&p, k);
        for a in 0..f.len() {
            for b in a + 1..f.len() {
                assert_eq!(overlap_mm2(&f[a], &f[b]), 0.0, "sheet {k}: {a} and {b}");
            }
        }
    }
    // Utilisation: ten copies' film over three sheets.
    let want = 10.0 * sheet.area_mm2() / (3.0 * 90_000.0);
    assert!((p.utilisation - want).abs() < 1e-12, "{}", p.utilisation);
}

#[test]
fn small_parts_fill_the_sheet_the_big_ones_leave() {
    // Five 140 mm squares: four fill the first sheet (3 + 140 + 3 + 140 +
    // 3 = 289 mm), the fifth opens a second. Five 20 mm squares do not
    // fit the 11 mm left on the first, so they go beside the fifth.
    let p = place_shapes(
        &[square("big", 140.0), square("small", 20.0)],
        5,
        (300.0, 300.0),
        3.0,
    )
    .unwrap();
    let on = |k: usize, d: &str| {
        p.placements
            .iter()
            .filter(|x| x.stock == k && x.design == d)
            .count()
    };
    assert_eq!(p.stocks.len(), 2);
    assert_eq!(
        (on(1, "big"), on(1, "small"), on(2, "big"), on(2, "small")),
        (4, 0, 1, 5)
    );
}

/// Taken cells of `m` at (i, j) meet taken cells of `g`, cell by cell.
fn naive_hits(g: &super::raster::Grid, m: &Mask, i: usize, j: usize) -> bool {
    (0..m.h).any(|y| (0..m.w).any(|x| m.get(x, y) && g.get(i + x, j + y)))
}

#[test]
fn the_skipping_scan_finds_what_a_cell_by_cell_scan_finds() {
    use super::raster::Grid;
    // Random grids, with and without a taken border: squares, frames and
    // an L taken at pseudo-random spots, then every mask's bottom-left
    // position from several starting points against the naive row-major
    // scan. The L's long run starts far from column 0, so a wrong skip
    // shows.
    let l = sheet_of(
        "l",
        vec![face(
            "l",
            &[(0., 0.), (9., 0.), (9., 9.), (7., 9.), (7., 2.), (0., 2.)],
        )],
    );
    let masks: Vec<Mask> = [square("a", 7.0), frame(12.0, 3.0), square("b", 2.0), l]
        .iter()
        .flat_map(|s| (0..4u8).map(move |q| Mask::new(s, q, 0.5)))
        .collect();
    let mut seed = 12345u64;
    let mut rnd = |n: usize| {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 33) as usize % n
    };
    let (mut found, mut none) = (0, 0);
    for round in 0..40 {
        let edge_mm = if round % 2 == 0 { 0.0 } else { 0.5 };
        let mut g = Grid::new(40.0, 25.0, edge_mm);
        for _ in 0..rnd(9) {
            let m = &masks[rnd(masks.len())];
            let (i, j) = (rnd(g.w - m.w + 1), rnd(g.h - m.h + 1));
            g.take(m, i, j);
        }
        for m in &masks {
            for from in [(0, 0), (rnd(g.h - m.h + 1), rnd(g.w - m.w + 1))] {
                let naive = (from.0..=g.h - m.h)
                    .flat_map(|j| (0..=g.w - m.w).map(move |i| (i, j)))
                    .filter(|&(i, j)| j > from.0 || i >= from.1)
                    .find(|&(i, j)| !naive_hits(&g, m, i, j));
                let mut work = 0;
                assert_eq!(
                    g.bottom_left_from(m, from, &mut work),
                    naive,
                    "round {round}, from {from:?}"
                );
                assert!(work > 0);
                if naive.is_some() {
                    found += 1;
                } else {
                    none += 1;
                }
            }
        }
    }
    assert!(found > 100 && none > 20, "{found} found, {none} not");
}

#[test]
fn a_mask_wider_or_taller_than_the_grid_fits_nowhere() {
    use super::raster::Grid;
    let wide = Mask::new(&square("w", 30.0), 0, 0.5);
    for (w_mm, h_mm) in [(20.0, 100.0), (100.0, 20.0), (20.0, 20.0)] {
        let g = Grid::new(w_mm, h_mm, 0.0);
        assert_eq!(
            g.bottom_left_from(&wide, (0, 0), &mut 0),
            None,
            "{w_mm} × {h_mm}"
        );
    }
    // It does fit a grid its own size, at the one position there is.
    let g = Grid::new(wide.w as f64 * CELL_MM, wide.h as f64 * CELL_MM, 0.0);
    assert_eq!(g.bottom_left_from(&wide, (0, 0), &mut 0), Some((0, 0)));
}

#[test]
fn taking_a_mask_sets_exactly_its_cells_at_any_column() {
    use super::raster::Grid;
    // Columns on, just before and just past a 64-cell word boundary.
    let m = Mask::new(&frame(40.0, 6.0), 0, 0.5);
    assert!(m.w > 64, "the mask spans two words");
    for i in [0, 1, 5, 63, 64, 65, 127, 128, 130] {
        let mut g = Grid::new(200.0, 60.0, 0.0);
        g.take(&m, i, 3);
        for y in 0..g.h {
            for x in 0..g.w {
                let want = x >= i && y >= 3 && x - i < m.w && y - 3 < m.h && m.get(x - i, y - 3);
                assert_eq!(g.get(x, y), want, "taken at {i}: cell ({x}, {y})");
            }
        }
        // Freed again, the grid is as it was: here, all free.
        g.free(&m, i, 3);
        assert!(
            (0..g.h).all(|y| (0..g.w).all(|x| !g.get(x, y))),
            "freed at {i}"
        );
    }
    // On a grid with a border and another part, freeing a part taken at a
    // free position leaves both.
    let small = Mask::new(&square("s", 5.0), 0, 0.5);
    let mut g = Grid::new(200.0, 60.0, 1.0);
    g.take(&small, 70, 10);
    let before: Vec<bool> = (0..g.h)
        .flat_map(|y| (0..g.w).map(move |x| (x, y)))
        .map(|(x, y)| g.get(x, y))
        .collect();
    let at = g.bottom_left_from(&m, (0, 0), &mut 0).expect("fits");
    g.take(&m, at.0, at.1);
    g.free(&m, at.0, at.1);
    let after: Vec<bool> = (0..g.h)
        .flat_map(|y| (0..g.w).map(move |x| (x, y)))
        .map(|(x, y)| g.get(x, y))
        .collect();
    assert_eq!(before, after);
    assert!(before.iter().filter(|&&c| c).count() > 2 * 400);
}

#[test]
fn a_part_that_fits_no_sheet_is_named() {
    // The 400 × 5 mm strip is placed after the larger square: the first
    // sheet takes the square, then the strip fits nowhere, in any turn.
    let strip = sheet_of(
        "strip",
        vec![face("s", &[(0., 0.), (400., 0.), (400., 5.), (0., 5.)])],
    );
    let e = place_shapes(&[square("sq", 100.0), strip], 1, (300.0, 300.0), 3.0).unwrap_err();
    assert_eq!(
        e,
        "strip is 400.0 × 5.0 mm with 3 mm clearance; it does not fit the 300 × 300 mm stock in any rotation"
    );
    let e = place_shapes(&[square("sq", 296.0)], 2, (300.0, 300.0), 3.0).unwrap_err();
    assert!(e.starts_with("sq is 296.0 × 296.0 mm"), "{e}");
}
