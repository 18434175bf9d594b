//! True-shape placement on an occupancy raster.
//!
//! Why not jagua-rs: its items are simple polygons without holes (2.0:
//! `SPolygon`, and its importer refuses an item with holes), so no part
//! could sit in another part's cut-out; its release also needs Rust 1.90
//! (cutfold promises 1.88). Exact polygon tests (i_overlay) per
//! candidate position are too slow for a bottom-left search over every
//! position. Instead each part's film
//! (faces less holes and openings, so other parts can sit in its
//! cut-outs) is rasterised conservatively at [`CELL_MM`]: a cell is taken
//! when its centre lies within half the clearance plus half a cell
//! diagonal of the film. Two parts whose taken cells are disjoint are
//! therefore at least the clearance apart, and a border of half the
//! clearance is taken on the stock, so parts keep the whole clearance
//! from its edge. Each part's position is the lowest, then leftmost,
//! free one ([`Grid::bottom_left_from`]); [`super::shape`] searches the
//! rotations.
//!
//! The scan skips: a run of the part's cells that meets a taken cell
//! meets it for every position up to the one that clears it, so the scan
//! jumps there. With the scan resumed where the last one for the same
//! mask stopped, bottom-left fill of 50 oscillators on a 1000 × 1000 mm
//! sheet tests 73,000 positions instead of 11 million.

use crate::sheet::Sheet;
use kurbo::{Affine, Point, Vec2};

/// Raster cell, mm.
pub const CELL_MM: f64 = 0.5;

/// A part rasterised in one rotation.
pub struct Mask {
    /// The sheet rotated, with its raster origin at (0, 0).
    pub sheet: Sheet,
    /// Width and height, cells.
    pub w: usize,
    pub h: usize,
    /// Rows of bits, `words` u64 per row.
    words: usize,
    bits: Vec<u64>,
    /// Runs of taken cells (row, first column, end column), longest
    /// first: a collision shows at once, and a long run skips far.
    runs: Vec<(usize, usize, usize)>,
}

impl Mask {
    /// Rasterises `sheet` turned by `quarter` quarter turns, taking
    /// cells within `r` mm of its film.
    pub fn new(sheet: &Sheet, quarter: u8, r: f64) -> Mask {
        let turned =
            sheet.transformed(Affine::rotate(quarter as f64 * std::f64::consts::FRAC_PI_2));
        let bb = turned.bounding_box();
        let pad = ((r + CELL_MM) / CELL_MM).ceil() * CELL_MM;
        // Move so that the raster origin is at (0, 0).
        let sheet = turned.transformed(Affine::translate(Vec2::new(pad - bb.x0, pad - bb.y0)));
        let w = ((bb.width() + 2.0 * pad) / CELL_MM).ceil() as usize;
        let h = ((bb.height() + 2.0 * pad) / CELL_MM).ceil() as usize;
        let words = w.div_ceil(64);
        let mut bits = vec![0u64; words * h];
        // Film boundary edges (outline loops, openings and holes).
        let loops = sheet.boundary_loops();
        let mut edges: Vec<(Point, Point, i32)> = Vec::new();
        for (c, sign) in loops
            .iter()
            .map(|c| (c, 1))
            .chain(sheet.holes.iter().map(|h| (&h.contour, -1)))
        {
            // Boundary loops run with the film on their left (outlines
            // counter-clockwise, openings clockwise); holes are stored
            // counter-clockwise, so they count against the film.
            let pts = c.flatten(0.05);
            for k in 0..pts.len() {
                edges.push((pts[k], pts[(k + 1) % pts.len()], sign));
            }
        }
        let mut set = |x: usize, y: usize| bits[y * words + x / 64] |= 1 << (x % 64);
        // Inside: a scanline through each row's cell centres; the
        // winding number is positive inside the film. Crossing a
        // counter-clockwise outline from the left means meeting its
        // downward edge, so a downward crossing counts +1.
        for y in 0..h {
            let yc = (y as f64 + 0.5) * CELL_MM;
            let mut xs: Vec<(f64, i32)> = edges
                .iter()
                .filter_map(|&(a, b, sign)| {
                    let up = a.y <= yc && b.y > yc;
                    let down = b.y <= yc && a.y > yc;
                    (up || down).then(|| {
                        let x = a.x + (yc - a.y) * (b.x - a.x) / (b.y - a.y);
                        (x, if up { -sign } else { sign })
                    })
                })
                .collect();
            xs.sort_by(|p, q| p.0.total_cmp(&q.0));
            let mut wind = 0;
            for k in 0..xs.len() {
                wind += xs[k].1;
                if wind > 0 && k + 1 < xs.len() {
                    let from = ((xs[k].0 / CELL_MM) - 0.5).ceil().max(0.0) as usize;
                    let to = ((xs[k + 1].0 / CELL_MM) - 0.5).floor().min(w as f64 - 1.0);
                    if to >= 0.0 {
                        for x in from..=to as usize {
                            set(x, y);
                        }
                    }
                }
            }
        }
        // Near: every cell whose centre is within reach of an edge.
        let reach = r + CELL_MM * std::f64::consts::FRAC_1_SQRT_2;
        for &(a, b, _) in &edges {
            let cell = |v: f64| (v / CELL_MM - 0.5).max(0.0);
            let (x0, x1) = (
                cell(a.x.min(b.x) - reach).floor(),
                cell(a.x.max(b.x) + reach).ceil(),
            );
            let (y0, y1) = (
                cell(a.y.min(b.y) - reach).floor(),
                cell(a.y.max(b.y) + reach).ceil(),
            );
            for y in y0 as usize..=(y1 as usize).min(h - 1) {
                for x in x0 as usize..=(x1 as usize).min(w - 1) {
                    let p = Point::new((x as f64 + 0.5) * CELL_MM, (y as f64 + 0.5) * CELL_MM);
                    if crate::geom::point_segment_distance(p, a, b) <= reach {
                        set(x, y);
                    }
                }
            }
        }
        let mut runs = Vec::new();
        for y in 0..h {
            let mut x = 0;
            while x < w {
                let on = |x: usize| bits[y * words + x / 64] >> (x % 64) & 1 == 1;
                if on(x) {
                    let x0 = x;
                    while x < w && on(x) {
                        x += 1;
                    }
                    runs.push((y, x0, x));
                } else {
                    x += 1;
                }
            }
        }
        runs.sort_by_key(|&(y, a, b)| (std::cmp::Reverse(b - a), y, a));
        Mask {
            sheet,
            w,
            h,
            words,
            bits,
            runs,
        }
    }
}

/// A stock sheet's occupancy.
pub struct Grid {
    pub w: usize,
    pub h: usize,
    words: usize,
    bits: Vec<u64>,
}

impl Grid {
    /// A free stock of `w` × `h` mm with a taken border `edge_mm` wide.
    pub fn new(w_mm: f64, h_mm: f64, edge_mm: f64) -> Grid {
        let w = (w_mm / CELL_MM).floor() as usize;
        let h = (h_mm / CELL_MM).floor() as usize;
        // One spare word per row for shifted tests.
        let words = w.div_ceil(64) + 1;
        let mut g = Grid {
            w,
            h,
            words,
            bits: vec![0; words * h],
        };
        let e = (edge_mm / CELL_MM).ceil() as usize;
        for y in 0..h {
            for x in 0..w {
                if x < e || y < e || x + e >= w || y + e >= h {
                    g.bits[y * words + x / 64] |= 1 << (x % 64);
                }
            }
        }
        g
    }

    /// Whether `m` at (i, j) meets a taken cell: `None` if not, else the
    /// next column worth testing in this row. A run of the mask from
    /// column c0 to c1 that covers a taken cell x covers it for every
    /// position up to x - c0, so the scan skips to x - c0 + 1 (for the
    /// rightmost such x).
    fn blocked(&self, m: &Mask, i: usize, j: usize) -> Option<usize> {
        for &(r, c0, c1) in &m.runs {
            if let Some(x) = self.last_taken(j + r, i + c0, i + c1) {
                return Some(x - c0 + 1);
            }
        }
        None
    }

    /// The last taken cell of row `y` in columns `a..b`.
    fn last_taken(&self, y: usize, a: usize, b: usize) -> Option<usize> {
        let row = &self.bits[y * self.words..(y + 1) * self.words];
        let (lo, hi) = (a / 64, (b - 1) / 64);
        for k in (lo..=hi).rev() {
            let mut v = row[k];
            if k == hi && (b - 1) % 64 < 63 {
                v &= (1u64 << ((b - 1) % 64 + 1)) - 1;
            }
            if k == lo {
                v &= !0u64 << (a % 64);
            }
            if v != 0 {
                return Some(k * 64 + 63 - v.leading_zeros() as usize);
            }
        }
        None
    }

    /// The lowest, then leftmost, free position (column, row in cells)
    /// for `m`, scanning from row `from.0`, column `from.1` on; adds the
    /// positions it tested to `work` (the placement search's budget counts
    /// them, so it ends at the same point on every machine). Taking cells
    /// never frees a position, so a position found (or passed) on this
    /// grid before more parts were taken is where the scan can start
    /// again: that keeps bottom-left fill from rescanning the filled part
    /// of the sheet for every part.
    pub fn bottom_left_from(
        &self,
        m: &Mask,
        from: (usize, usize),
        work: &mut u64,
    ) -> Option<(usize, usize)> {
        if m.w > self.w || m.h > self.h {
            return None;
        }
        let n = self.w - m.w + 1;
        let mut i0 = from.1.min(n);
        for j in from.0..=self.h - m.h {
            let mut i = i0;
            while i < n {
                *work += 1;
                match self.blocked(m, i, j) {
                    None => return Some((i, j)),
                    Some(next) => i = next,
                }
            }
            i0 = 0;
        }
        None
    }

    /// Takes the cells of `m` at (i, j).
    pub fn take(&mut self, m: &Mask, i: usize, j: usize) {
        self.apply(m, i, j, |cell, v| *cell |= v);
    }

    /// Frees the cells of `m` at (i, j): undoes [`Grid::take`] at a
    /// position that was free (none of those cells was taken before), so
    /// the search can back out of a placement without a copy of the grid.
    pub fn free(&mut self, m: &Mask, i: usize, j: usize) {
        self.apply(m, i, j, |cell, v| *cell &= !v);
    }

    /// Applies `op` to each grid word the mask's rows at (i, j) fall on,
    /// with the mask's bits shifted into place.
    fn apply(&mut self, m: &Mask, i: usize, j: usize, op: impl Fn(&mut u64, u64)) {
        let (q0, off) = (i / 64, i % 64);
        for r in 0..m.h {
            for k in 0..m.words {
                let v = m.bits[r * m.words + k];
                let at = (j + r) * self.words + q0 + k;
                op(&mut self.bits[at], v << off);
                if off > 0 {
                    op(&mut self.bits[at + 1], v >> (64 - off));
                }
            }
        }
    }
}

#[cfg(test)]
impl Mask {
    /// Whether cell (x, y) is taken.
    pub fn get(&self, x: usize, y: usize) -> bool {
        self.bits[y * self.words + x / 64] >> (x % 64) & 1 == 1
    }
}

#[cfg(test)]
impl Grid {
    /// Whether cell (x, y) is taken.
    pub fn get(&self, x: usize, y: usize) -> bool {
        self.bits[y * self.words + x / 64] >> (x % 64) & 1 == 1
    }
}
