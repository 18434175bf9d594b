//! True-shape placement on an occupancy raster.
//!
//! Why not jagua-rs: its current release needs Rust 1.90 (cutfold
//! promises 1.88) and works on its own problem instances; and exact
//! polygon tests (i_overlay) per candidate position are too slow for a
//! bottom-left search over every position. Instead each part's film
//! (faces less holes and openings, so other parts can sit in its
//! cut-outs) is rasterised conservatively at [`CELL_MM`]: a cell is taken
//! when its centre lies within half the clearance plus half a cell
//! diagonal of the film. Two parts whose taken cells are disjoint are
//! therefore at least the clearance apart, and a border of half the
//! clearance is taken on the stock, so parts keep the whole clearance
//! from its edge. Placement is bottom-left fill: largest parts first,
//! each at the lowest, then leftmost, free position over the rotations
//! 0°, 90°, 180° and 270°, on the first stock sheet where it fits.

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
    /// Rows that hold cells, fullest first.
    rows: Vec<usize>,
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
        // winding number is positive inside the film.
        for y in 0..h {
            let yc = (y as f64 + 0.5) * CELL_MM;
            let mut xs: Vec<(f64, i32)> = edges
                .iter()
                .filter_map(|&(a, b, sign)| {
                    let up = a.y <= yc && b.y > yc;
                    let down = b.y <= yc && a.y > yc;
                    (up || down).then(|| {
                        let x = a.x + (yc - a.y) * (b.x - a.x) / (b.y - a.y);
                        (x, if up { sign } else { -sign })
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
        // Rows with most cells first: a collision shows at once.
        let mut rows: Vec<usize> = (0..h).collect();
        let count = |y: usize| -> u32 {
            bits[y * words..(y + 1) * words]
                .iter()
                .map(|v| v.count_ones())
                .sum()
        };
        rows.sort_by_key(|&y| (std::cmp::Reverse(count(y)), y));
        rows.retain(|&y| count(y) > 0);
        Mask {
            sheet,
            w,
            h,
            words,
            bits,
            rows,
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

    fn hits(&self, m: &Mask, i: usize, j: usize) -> bool {
        let (q0, off) = (i / 64, i % 64);
        for &r in &m.rows {
            let srow = &self.bits[(j + r) * self.words..(j + r + 1) * self.words];
            for k in 0..m.words {
                let v = m.bits[r * m.words + k];
                if v == 0 {
                    continue;
                }
                let q = q0 + k;
                if srow[q] & (v << off) != 0 {
                    return true;
                }
                if off > 0 && srow[q + 1] & (v >> (64 - off)) != 0 {
                    return true;
                }
            }
        }
        false
    }

    /// The lowest, then leftmost, free position (cells) for `m`.
    pub fn bottom_left(&self, m: &Mask) -> Option<(usize, usize)> {
        if m.w > self.w || m.h > self.h {
            return None;
        }
        for j in 0..=self.h - m.h {
            for i in 0..=self.w - m.w {
                if !self.hits(m, i, j) {
                    return Some((i, j));
                }
            }
        }
        None
    }

    /// Takes the cells of `m` at (i, j).
    pub fn take(&mut self, m: &Mask, i: usize, j: usize) {
        let (q0, off) = (i / 64, i % 64);
        for r in 0..m.h {
            for k in 0..m.words {
                let v = m.bits[r * m.words + k];
                let at = (j + r) * self.words + q0 + k;
                self.bits[at] |= v << off;
                if off > 0 {
                    self.bits[at + 1] |= v >> (64 - off);
                }
            }
        }
    }
}
