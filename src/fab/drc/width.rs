//! Widths of contours: the narrowest feature of an outline (a slit, a
//! neck, a thin slot) and the width of a hole.

use crate::geom::Contour;
use kurbo::Point;
use rstar::primitives::{GeomWithData, Line};
use rstar::RTree;

/// Spacing of the points a contour's width is measured at, mm.
pub(super) const SAMPLE_MM: f64 = 1.0;

/// The narrowest feature of a contour (a slit, a neck, a thin slot) and
/// where: the smallest distance between a vertex and a segment whose path
/// along the contour is much longer than that distance (three times, plus
/// a millimetre), so neighbouring points of a flattened arc do not count.
pub(super) fn narrowest(c: &Contour) -> Option<(f64, Point)> {
    narrowest_below(c, f64::INFINITY)
}

/// [`narrowest`] when it is narrower than `limit_mm`, else `None`: the
/// check only needs the features under the profile's minimum. The same
/// answer as [`narrowest`] whenever that is under the limit.
pub(super) fn narrowest_below(c: &Contour, limit_mm: f64) -> Option<(f64, Point)> {
    let m = Samples::of(c)?;
    if limit_mm == f64::INFINITY {
        m.narrowest()
    } else {
        m.narrowest_within(limit_mm)
    }
}

/// Minimum width of a hole (diameter of a circle, width of a slot), mm.
pub(super) fn hole_width(c: &Contour) -> f64 {
    let segs: Vec<_> = c.segments().collect();
    // Circles and slots: twice the smallest arc radius (the sampled search
    // counts a point across only past 3 widths + 1 mm along the contour,
    // so it finds nothing across a circle, whatever points it repeats).
    let arc_min = segs
        .iter()
        .filter_map(|s| s.arc_center_radius().map(|(_, r)| 2.0 * r))
        .fold(f64::INFINITY, f64::min);
    if arc_min.is_finite() {
        return arc_min.min(narrowest(c).map_or(f64::INFINITY, |n| n.0));
    }
    narrowest(c).map_or(0.0, |n| n.0)
}

/// A contour sampled at most [`SAMPLE_MM`] apart, with the distance along
/// it to each sample.
struct Samples {
    pts: Vec<Point>,
    /// `along_mm[i]`: the path length from sample 0 to sample i; the last
    /// entry is the whole length.
    along_mm: Vec<f64>,
}

impl Samples {
    /// `None` for a contour whose points a degenerate arc left undefined:
    /// it has no width to measure.
    fn of(c: &Contour) -> Option<Samples> {
        // Points at most 1 mm apart: a long strip whose only vertices are
        // its corners is measured along its length, not just at its ends.
        let flat = c.flatten(0.01);
        let mut pts = Vec::with_capacity(flat.len());
        for (k, &a) in flat.iter().enumerate() {
            let b = flat[(k + 1) % flat.len()];
            let steps = (a.distance(b) / SAMPLE_MM).ceil().max(1.0) as usize;
            pts.extend((0..steps).map(|i| a.lerp(b, i as f64 / steps as f64)));
        }
        if pts.iter().any(|p| !p.is_finite()) {
            return None;
        }
        let n = pts.len();
        let mut along_mm = vec![0.0; n + 1];
        for i in 0..n {
            along_mm[i + 1] = along_mm[i] + pts[i].distance(pts[(i + 1) % n]);
        }
        Some(Samples { pts, along_mm })
    }

    /// Segment j: from sample j to the next (the last closes the contour).
    fn seg(&self, j: usize) -> (Point, Point) {
        (self.pts[j], self.pts[(j + 1) % self.pts.len()])
    }

    /// The segments of non-zero length.
    fn segments(&self) -> impl Iterator<Item = usize> + '_ {
        (0..self.pts.len()).filter(|&j| {
            let (a, b) = self.seg(j);
            a != b
        })
    }

    /// Width at sample i across segment j, if j is across the contour
    /// from it (not a neighbour along it): the distance, or None.
    fn across(&self, i: usize, j: usize) -> Option<f64> {
        let p = self.pts[i];
        let (a, b) = self.seg(j);
        let ab = b - a;
        let len2 = ab.hypot2();
        let t = ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
        let d = p.distance(a + ab * t);
        let total = self.along_mm[self.pts.len()];
        let along = (self.along_mm[j] + t * len2.sqrt() - self.along_mm[i]).abs();
        (along.min(total - along) > 3.0 * d + 1.0).then_some(d)
    }

    /// The unbounded search: segments in an R-tree, and each sample looks
    /// only at those nearer than the narrowest width found so far (the
    /// boxed frame's outline has some 1,500 samples; the all-pairs scan
    /// was most of the design-rule check's time).
    fn narrowest(&self) -> Option<(f64, Point)> {
        type Seg = GeomWithData<Line<[f64; 2]>, usize>;
        let segs: Vec<Seg> = self
            .segments()
            .map(|j| {
                let (a, b) = self.seg(j);
                GeomWithData::new(Line::new([a.x, a.y], [b.x, b.y]), j)
            })
            .collect();
        let tree = RTree::bulk_load(segs);
        let mut best: Option<(f64, Point)> = None;
        for (i, &p) in self.pts.iter().enumerate() {
            let q = [p.x, p.y];
            let d = match best {
                // Only segments that could beat the best so far (a hair of
                // slack: the tree's distance is computed another way).
                Some((b, _)) => tree
                    .locate_within_distance(q, (b + 1e-9) * (b + 1e-9))
                    .filter_map(|g| self.across(i, g.data))
                    .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.min(d)))),
                // The first sample: nearest first, until past the first
                // width.
                None => {
                    let mut m: Option<f64> = None;
                    for (g, d2) in tree.nearest_neighbor_iter_with_distance_2(q) {
                        if m.is_some_and(|m| d2.sqrt() > m + 1e-9) {
                            break;
                        }
                        if let Some(d) = self.across(i, g.data) {
                            m = Some(m.map_or(d, |m| m.min(d)));
                        }
                    }
                    m
                }
            };
            if let Some(d) = d {
                if best.is_none_or(|bst| d < bst.0) {
                    best = Some((d, p));
                }
            }
        }
        best
    }

    /// The narrowest width under `limit_mm`, by a grid of square cells no
    /// smaller than the limit: every segment within the limit of a sample
    /// lies in the 3 × 3 cells around the sample's. The cells are one
    /// sorted list, so a lookup is three binary searches; an R-tree answers
    /// a radius it does not know in advance, and building and walking it
    /// cost half the design-rule check here.
    fn narrowest_within(&self, limit_mm: f64) -> Option<(f64, Point)> {
        let cell_mm = limit_mm.max(SAMPLE_MM);
        let cell = |v: f64| (v / cell_mm).floor() as i64;
        // (row, column, segment) for every cell a segment's box overlaps.
        let mut cells: Vec<(i64, i64, usize)> = Vec::with_capacity(2 * self.pts.len());
        for j in self.segments() {
            let (a, b) = self.seg(j);
            for row in cell(a.y.min(b.y))..=cell(a.y.max(b.y)) {
                for col in cell(a.x.min(b.x))..=cell(a.x.max(b.x)) {
                    cells.push((row, col, j));
                }
            }
        }
        cells.sort_unstable();
        let mut best: Option<(f64, Point)> = None;
        for (i, &p) in self.pts.iter().enumerate() {
            let (row, col) = (cell(p.y), cell(p.x));
            let mut m: Option<f64> = None;
            for r in row - 1..=row + 1 {
                let from = cells.partition_point(|&(cr, cc, _)| (cr, cc) < (r, col - 1));
                for &(_, _, j) in cells[from..]
                    .iter()
                    .take_while(|&&(cr, cc, _)| (cr, cc) <= (r, col + 1))
                {
                    if let Some(d) = self.across(i, j) {
                        m = Some(m.map_or(d, |m| m.min(d)));
                    }
                }
            }
            if let Some(d) = m.filter(|&d| d < limit_mm) {
                if best.is_none_or(|bst| d < bst.0) {
                    best = Some((d, p));
                }
            }
        }
        best
    }
}
