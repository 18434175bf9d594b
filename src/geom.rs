//! Planar geometry of the sheet: closed contours made of straight segments
//! and circular arcs, in millimetres, y-up.
//!
//! Arcs are stored as *bulges* (the DXF convention: `tan(sweep / 4)` of the
//! segment that starts at a vertex), so they reach every exporter as true arcs
//! and are never flattened except for boolean tests. Points, vectors and rigid
//! transforms are kurbo's.

use kurbo::{Affine, BezPath, Point, Shape, Vec2};

/// Tolerance for "same point" and "on the segment" tests, mm.
pub const EPS_MM: f64 = 1e-6;

/// One vertex of a [`Contour`], with the bulge of the segment that starts here.
///
/// `bulge = tan(sweep / 4)`; 0 is a straight segment, positive bulges turn
/// counter-clockwise (y-up), 1 is a half circle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vertex {
    /// Position, mm.
    pub p: Point,
    /// Bulge of the segment from this vertex to the next (dimensionless).
    pub bulge: f64,
}

/// A closed contour: the last vertex connects back to the first.
///
/// ```
/// use cutfold::geom::Contour;
/// let sq = Contour::rect(0.0, 0.0, 100.0, 100.0);
/// assert!((sq.area_mm2() - 10_000.0).abs() < 1e-9);
/// let c = Contour::circle(kurbo::Point::new(0.0, 0.0), 1.0);
/// assert!((c.area_mm2() - std::f64::consts::PI).abs() < 1e-12);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Contour {
    /// Vertices in order; at least two (a circle is two half-circle arcs).
    pub vertices: Vec<Vertex>,
}

/// One segment of a contour, from `a` to `b`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    /// Start point, mm.
    pub a: Point,
    /// End point, mm.
    pub b: Point,
    /// Bulge, see [`Vertex::bulge`].
    pub bulge: f64,
}

impl Segment {
    /// Whether the segment is a straight line.
    #[must_use]
    pub fn is_line(&self) -> bool {
        self.bulge.abs() < 1e-12
    }

    /// Length along the segment, mm.
    #[must_use]
    pub fn length_mm(&self) -> f64 {
        let chord = self.a.distance(self.b);
        if self.is_line() {
            return chord;
        }
        let sweep = 4.0 * self.bulge.atan();
        let r = arc_radius(chord, self.bulge);
        r * sweep.abs()
    }

    /// Arc centre and radius (mm); `None` for a straight segment.
    #[must_use]
    pub fn arc_center_radius(&self) -> Option<(Point, f64)> {
        if self.is_line() {
            return None;
        }
        let chord = self.b - self.a;
        let c = chord.hypot();
        let r = arc_radius(c, self.bulge);
        let mid = self.a.midpoint(self.b);
        // Signed distance from the chord midpoint to the centre, on the left
        // normal for positive (counter-clockwise) bulges.
        let d = (c / 2.0) * (1.0 - self.bulge * self.bulge) / (2.0 * self.bulge);
        let n = Vec2::new(-chord.y, chord.x) / c;
        Some((mid + n * d, r))
    }

    /// The segment as kurbo path elements appended to `path` (which already
    /// stands at `a`).
    fn append_to(&self, path: &mut BezPath) {
        match self.arc_center_radius() {
            None => path.line_to(self.b),
            Some((c, r)) => {
                let start = (self.a - c).atan2();
                let sweep = 4.0 * self.bulge.atan();
                let arc = kurbo::Arc::new(c, Vec2::new(r, r), start, sweep, 0.0);
                // `Arc::append_iter` does not emit the start point, which is
                // what we want: the path already stands there.
                for el in arc.append_iter(1e-4) {
                    path.push(el);
                }
            }
        }
    }

    /// Area between the arc and its chord, signed like the contour's shoelace
    /// term (positive for counter-clockwise bulges), mm².
    fn arc_segment_area(&self) -> f64 {
        if self.is_line() {
            return 0.0;
        }
        let chord = self.a.distance(self.b);
        let sweep = 4.0 * self.bulge.atan();
        let r = arc_radius(chord, self.bulge);
        0.5 * r * r * (sweep - sweep.sin())
    }
}

/// Radius of an arc of chord `chord_mm` and bulge `bulge`, mm.
#[must_use]
pub fn arc_radius(chord_mm: f64, bulge: f64) -> f64 {
    chord_mm * (1.0 + bulge * bulge) / (4.0 * bulge.abs())
}

impl Contour {
    /// A contour through straight segments.
    #[must_use]
    pub fn polygon(points: &[Point]) -> Contour {
        Contour {
            vertices: points.iter().map(|&p| Vertex { p, bulge: 0.0 }).collect(),
        }
    }

    /// An axis-aligned rectangle, counter-clockwise, from its lower-left
    /// corner and size, mm.
    #[must_use]
    pub fn rect(x0: f64, y0: f64, w: f64, h: f64) -> Contour {
        Contour::polygon(&[
            Point::new(x0, y0),
            Point::new(x0 + w, y0),
            Point::new(x0 + w, y0 + h),
            Point::new(x0, y0 + h),
        ])
    }

    /// A circle (two half-circle arcs), counter-clockwise, mm.
    #[must_use]
    pub fn circle(center: Point, radius_mm: f64) -> Contour {
        Contour {
            vertices: vec![
                Vertex {
                    p: center + Vec2::new(radius_mm, 0.0),
                    bulge: 1.0,
                },
                Vertex {
                    p: center - Vec2::new(radius_mm, 0.0),
                    bulge: 1.0,
                },
            ],
        }
    }

    /// A slot (stadium) between two centre points, of full width `width_mm`,
    /// counter-clockwise.
    #[must_use]
    pub fn slot(a: Point, b: Point, width_mm: f64) -> Contour {
        let d = (b - a).normalize();
        let n = Vec2::new(-d.y, d.x) * (width_mm / 2.0);
        Contour {
            vertices: vec![
                Vertex {
                    p: a - n,
                    bulge: 0.0,
                },
                Vertex {
                    p: b - n,
                    bulge: 1.0,
                },
                Vertex {
                    p: b + n,
                    bulge: 0.0,
                },
                Vertex {
                    p: a + n,
                    bulge: 1.0,
                },
            ],
        }
    }

    /// Segments in order, the last one closing the contour.
    pub fn segments(&self) -> impl Iterator<Item = Segment> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| {
            let v = self.vertices[i];
            let w = self.vertices[(i + 1) % n];
            Segment {
                a: v.p,
                b: w.p,
                bulge: v.bulge,
            }
        })
    }

    /// Signed area (positive = counter-clockwise), exact for arcs, mm².
    #[must_use]
    pub fn signed_area_mm2(&self) -> f64 {
        self.segments()
            .map(|s| 0.5 * (s.a.x * s.b.y - s.b.x * s.a.y) + s.arc_segment_area())
            .sum()
    }

    /// Unsigned area, mm².
    #[must_use]
    pub fn area_mm2(&self) -> f64 {
        self.signed_area_mm2().abs()
    }

    /// Perimeter, exact for arcs, mm.
    #[must_use]
    pub fn perimeter_mm(&self) -> f64 {
        self.segments().map(|s| s.length_mm()).sum()
    }

    /// Whether the vertices run counter-clockwise.
    #[must_use]
    pub fn is_ccw(&self) -> bool {
        self.signed_area_mm2() > 0.0
    }

    /// The same contour run the other way round.
    #[must_use]
    pub fn reversed(&self) -> Contour {
        let n = self.vertices.len();
        let mut out = Vec::with_capacity(n);
        for i in (0..n).rev() {
            // The segment ending at vertex i starts at i-1; reversed it starts
            // at i with the opposite bulge.
            let prev = self.vertices[(i + n - 1) % n];
            out.push(Vertex {
                p: self.vertices[i].p,
                bulge: -prev.bulge,
            });
        }
        Contour { vertices: out }
    }

    /// The contour moved by a rigid (orientation-preserving) transform.
    /// Bulges are unchanged by rotations and translations.
    #[must_use]
    pub fn transformed(&self, t: Affine) -> Contour {
        Contour {
            vertices: self
                .vertices
                .iter()
                .map(|v| Vertex {
                    p: t * v.p,
                    bulge: v.bulge,
                })
                .collect(),
        }
    }

    /// The contour as a closed kurbo path (arcs as cubic approximations).
    #[must_use]
    pub fn to_bez_path(&self) -> BezPath {
        let mut path = BezPath::new();
        if let Some(first) = self.vertices.first() {
            path.move_to(first.p);
        }
        for s in self.segments() {
            s.append_to(&mut path);
        }
        path.close_path();
        path
    }

    /// Points along the contour, arcs flattened to `tolerance_mm`; for
    /// boolean tests only, never for output.
    #[must_use]
    pub fn flatten(&self, tolerance_mm: f64) -> Vec<Point> {
        let mut pts = Vec::new();
        kurbo::flatten(self.to_bez_path(), tolerance_mm, |el| match el {
            kurbo::PathEl::MoveTo(p) | kurbo::PathEl::LineTo(p) => pts.push(p),
            _ => {}
        });
        if pts.len() > 1 && pts[0].distance(pts[pts.len() - 1]) < EPS_MM {
            pts.pop();
        }
        pts
    }

    /// Bounding box, mm (arcs included exactly through kurbo).
    #[must_use]
    pub fn bounding_box(&self) -> kurbo::Rect {
        self.to_bez_path().bounding_box()
    }

    /// Whether `p` lies strictly inside (non-zero winding).
    #[must_use]
    pub fn contains(&self, p: Point) -> bool {
        self.to_bez_path().contains(p)
    }

    /// Inserts `p` as a vertex where it lies in the interior of a straight
    /// segment; returns whether it did. Used to split an edge where another
    /// face's fold ends on it (a T-junction), so shared edges match exactly.
    pub fn insert_on_edge(&mut self, p: Point) -> bool {
        let n = self.vertices.len();
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            if a.bulge != 0.0 || a.p.distance(p) < EPS_MM || b.p.distance(p) < EPS_MM {
                continue;
            }
            if point_segment_distance(p, a.p, b.p) < EPS_MM {
                self.vertices.insert(i + 1, Vertex { p, bulge: 0.0 });
                return true;
            }
        }
        false
    }
}

/// Distance from `p` to the segment `a`–`b`, mm.
#[must_use]
pub fn point_segment_distance(p: Point, a: Point, b: Point) -> f64 {
    let ab = b - a;
    let len2 = ab.hypot2();
    if len2 == 0.0 {
        return p.distance(a);
    }
    let t = ((p - a).dot(ab) / len2).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

/// Rounds a coordinate for keys and output so that float noise below a
/// nanometre never changes a file, mm.
#[must_use]
pub fn snap(v: f64) -> f64 {
    let r = (v * 1e6).round() / 1e6;
    if r == 0.0 {
        0.0
    } else {
        r
    }
}

/// A point's quantised key (nanometre grid) for matching shared vertices.
#[must_use]
pub fn point_key(p: Point) -> (i64, i64) {
    ((p.x * 1e6).round() as i64, (p.y * 1e6).round() as i64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rect_area_and_orientation() {
        let r = Contour::rect(1.0, 2.0, 3.0, 4.0);
        assert!((r.signed_area_mm2() - 12.0).abs() < 1e-12);
        assert!(r.is_ccw());
        assert!(!r.reversed().is_ccw());
        assert!((r.reversed().signed_area_mm2() + 12.0).abs() < 1e-12);
    }

    #[test]
    fn circle_area_perimeter_exact() {
        let c = Contour::circle(Point::new(3.0, -1.0), 2.0);
        assert!((c.area_mm2() - std::f64::consts::PI * 4.0).abs() < 1e-12);
        assert!((c.perimeter_mm() - std::f64::consts::PI * 4.0).abs() < 1e-12);
        let flat = Contour::polygon(&c.flatten(1e-4));
        assert!((flat.area_mm2() - c.area_mm2()).abs() < 1e-2);
        // Reversing keeps the arcs on the same side.
        assert!((c.reversed().area_mm2() - c.area_mm2()).abs() < 1e-12);
    }

    #[test]
    fn slot_area() {
        let s = Contour::slot(Point::new(0.0, 0.0), Point::new(10.0, 0.0), 2.0);
        let expect = 10.0 * 2.0 + std::f64::consts::PI;
        assert!((s.area_mm2() - expect).abs() < 1e-12);
    }

    #[test]
    fn arc_center_is_equidistant() {
        let s = Segment {
            a: Point::new(0.0, 0.0),
            b: Point::new(4.0, 0.0),
            bulge: 0.3,
        };
        let (c, r) = s.arc_center_radius().unwrap();
        assert!((c.distance(s.a) - r).abs() < 1e-12);
        assert!((c.distance(s.b) - r).abs() < 1e-12);
        // Positive bulge turns left: the arc bulges to the right of a->b,
        // so the centre is on the left (y > 0) for a small bulge.
        assert!(c.y > 0.0);
    }

    #[test]
    fn insert_on_edge_splits_only_interior_points() {
        let mut r = Contour::rect(0.0, 0.0, 10.0, 5.0);
        assert!(r.insert_on_edge(Point::new(4.0, 0.0)));
        assert!(!r.insert_on_edge(Point::new(4.0, 0.0)));
        assert!(!r.insert_on_edge(Point::new(4.0, 1.0)));
        assert_eq!(r.vertices.len(), 5);
        assert!((r.area_mm2() - 50.0).abs() < 1e-12);
    }
}
