//! True-shape placement: bottom-left fill on occupancy rasters (see
//! [`super::raster`]), with a search over the parts' rotations.

use super::raster::{Grid, Mask, CELL_MM};
use super::{Panel, Placement, Stock};
use crate::sheet::{Layer, Sheet};
use kurbo::{Affine, Vec2};

/// Most work one stock sheet's placement search does, in positions
/// tested by the bottom-left scans (a count, not a time, so the panel is
/// the same on every machine). A 300 × 300 mm sheet of reference
/// oscillators, every sequence of quarter turns tried, takes 28,000
/// (10 ms); the budget stops the search on large sheets after about
/// 0.3 s.
pub const SEARCH_BUDGET: u64 = 1_000_000;

/// Places `copies` of each design by their outlines: each part's film
/// (less its holes and openings, so other parts can sit in its cut-outs)
/// rasterised conservatively at 0.5 mm. Parts go largest first, each at
/// the lowest, then leftmost, free position for its rotation (0°, 90°,
/// 180° or 270°), sheet by sheet. On each sheet a depth-first search over
/// the rotations (the lowest position first, so its first answer is plain
/// bottom-left fill) keeps the sequence that puts the most film on the
/// sheet, within [`SEARCH_BUDGET`]. A part that fits no more goes on the
/// next sheet. Parts keep `clearance_mm` from each other and from the
/// stock edge.
pub fn place_shapes(
    designs: &[Sheet],
    copies: usize,
    stock_mm: (f64, f64),
    clearance_mm: f64,
) -> Result<Panel, String> {
    place_within(designs, copies, stock_mm, clearance_mm, SEARCH_BUDGET)
}

/// [`place_shapes`] with the search's budget (positions tested per sheet);
/// 0 gives plain bottom-left fill.
pub(super) fn place_within(
    designs: &[Sheet],
    copies: usize,
    stock_mm: (f64, f64),
    clearance_mm: f64,
    budget: u64,
) -> Result<Panel, String> {
    let r = clearance_mm / 2.0;
    let masks: Vec<Vec<Mask>> = designs
        .iter()
        .map(|d| (0..4u8).map(|q| Mask::new(d, q, r)).collect())
        .collect();
    let areas: Vec<f64> = designs.iter().map(Sheet::area_mm2).collect();
    let mut left: Vec<(usize, usize)> = Vec::new();
    for d in 0..designs.len() {
        for c in 0..copies {
            left.push((d, c));
        }
    }
    left.sort_by(|a, b| areas[b.0].total_cmp(&areas[a.0]).then(a.cmp(b)));
    // A sheet of one design alone is the same search every time: its
    // pattern is found once and its first parts reused.
    let mut pattern: Vec<Option<Vec<Spot>>> = vec![None; designs.len()];
    let mut stocks: Vec<Stock> = Vec::new();
    let mut placements = Vec::new();
    while !left.is_empty() {
        let d0 = left[0].0;
        let single = left.iter().all(|p| p.0 == d0);
        // Once the queue holds one design it stays so: a pattern found
        // for it is reused.
        let spots: Vec<Spot> = match &pattern[d0] {
            Some(p) => p.iter().copied().filter(|s| s.k < left.len()).collect(),
            None => {
                let s = search((stock_mm.0, stock_mm.1, r), &left, &masks, &areas, budget);
                if single {
                    pattern[d0] = Some(s.clone());
                }
                s
            }
        };
        // The queue's first part is tried first on the empty sheet: if
        // the search did not place it, it fits no sheet.
        if spots.first().is_none_or(|s| s.k != 0) {
            let bb = designs[d0].bounding_box();
            return Err(format!(
                "{} is {:.1} × {:.1} mm with {clearance_mm} mm clearance; it does not fit the {} × {} mm stock in any rotation",
                designs[d0].design,
                bb.width(),
                bb.height(),
                stock_mm.0,
                stock_mm.1
            ));
        }
        let k = stocks.len();
        let mut sheets = Vec::new();
        for s in &spots {
            let (d, c) = left[s.k];
            let m = &masks[d][s.q];
            let t = Vec2::new(s.i as f64 * CELL_MM, s.j as f64 * CELL_MM);
            let mut copy = m.sheet.transformed(Affine::translate(t));
            copy.labels.retain(|l| l.layer != Layer::Annotate);
            let bb = copy.bounding_box();
            sheets.push(copy);
            placements.push(Placement {
                design: designs[d].design.clone(),
                copy: c + 1,
                stock: k + 1,
                at_mm: (bb.x0, bb.y0),
                rotation_deg: 90 * s.q as u32,
            });
        }
        stocks.push(Stock { sheets });
        let mut taken = vec![false; left.len()];
        for s in &spots {
            taken[s.k] = true;
        }
        let mut n = 0;
        left.retain(|_| {
            n += 1;
            !taken[n - 1]
        });
    }
    Ok(Panel::new(stock_mm, stocks, placements))
}

/// One part on a sheet: its index in the queue, quarter turns and
/// raster position (cells).
#[derive(Clone, Copy, Debug)]
struct Spot {
    k: usize,
    q: usize,
    i: usize,
    j: usize,
}

/// The parts of `queue` (design, copy) for one empty sheet (`stock`:
/// width and height, mm, and the border taken at its edge, mm): the
/// sequence of rotations, each part at its bottom-left position, that puts
/// the most film on it (empty if no part fits).
fn search(
    stock: (f64, f64, f64),
    queue: &[(usize, usize)],
    masks: &[Vec<Mask>],
    areas: &[f64],
    budget: u64,
) -> Vec<Spot> {
    let mut s = Search {
        budget,
        queue,
        masks,
        areas,
        work: 0,
        all_mm2: queue.iter().map(|p| areas[p.0]).sum(),
        cur: Vec::new(),
        best: (0.0, Vec::new()),
    };
    let mut g = Grid::new(stock.0, stock.1, stock.2);
    s.go(&mut g, 0, 0.0, &vec![[Some((0, 0)); 4]; masks.len()]);
    s.best.1
}

struct Search<'a> {
    /// Positions the search may test before it keeps its best.
    budget: u64,
    queue: &'a [(usize, usize)],
    masks: &'a [Vec<Mask>],
    areas: &'a [f64],
    /// Positions tested so far.
    work: u64,
    /// Film of the whole queue, mm²: a sheet that holds it all ends the
    /// search.
    all_mm2: f64,
    cur: Vec<Spot>,
    /// Film placed (mm²) and the spots of the best sequence yet.
    best: (f64, Vec<Spot>),
}

impl Search<'_> {
    /// Places the first part from `start` on that fits `g` in each of its
    /// rotations in turn, lowest position first, and goes on; a part that
    /// fits in no rotation is left for a later sheet. `from[d][q]` is
    /// where design `d`'s bottom-left scan in rotation `q` starts on `g`
    /// (`None`: it fits nowhere on `g`).
    fn go(
        &mut self,
        g: &mut Grid,
        start: usize,
        film_mm2: f64,
        from: &[[Option<(usize, usize)>; 4]],
    ) {
        let mut from = from.to_vec();
        for k in start..self.queue.len() {
            let d = self.queue[k].0;
            let mut spots: Vec<(usize, usize, usize)> = Vec::new();
            for (q, m) in self.masks[d].iter().enumerate() {
                let found =
                    from[d][q].and_then(|(j, i)| g.bottom_left_from(m, (j, i), &mut self.work));
                from[d][q] = found.map(|(i, j)| (j, i));
                if let Some((i, j)) = found {
                    spots.push((j, i, q));
                }
            }
            if spots.is_empty() {
                // Later copies of this design are skipped at once.
                continue;
            }
            spots.sort_unstable();
            for (n, &(j, i, q)) in spots.iter().enumerate() {
                // The first branch always runs to its end: it is plain
                // bottom-left fill, the least the search gives.
                if n > 0 && (self.work > self.budget || self.best.0 >= self.all_mm2) {
                    break;
                }
                // One grid for the whole search: take, go on, free again.
                g.take(&self.masks[d][q], i, j);
                self.cur.push(Spot { k, q, i, j });
                self.go(g, k + 1, film_mm2 + self.areas[d], &from);
                self.cur.pop();
                g.free(&self.masks[d][q], i, j);
            }
            return;
        }
        // Nothing more fits this sheet.
        if film_mm2 > self.best.0 + 1e-6 {
            self.best = (film_mm2, self.cur.clone());
        }
    }
}
