//! Tool paths: vertices with bulges (true arcs), open or closed.

use crate::geom::{Contour, Vertex};
use kurbo::Point;

/// A tool path: vertices with bulges (arcs), closed or open. For an open
/// path the last vertex's bulge is unused.
#[derive(Clone, Debug, PartialEq)]
pub struct FabPath {
    /// Vertices, mm.
    pub vertices: Vec<Vertex>,
    /// Whether the last vertex joins the first.
    pub closed: bool,
}

impl FabPath {
    /// A closed path from a contour.
    #[must_use]
    pub fn closed(c: Contour) -> FabPath {
        FabPath {
            vertices: c.vertices,
            closed: true,
        }
    }

    /// An open straight path.
    #[must_use]
    pub fn line(a: Point, b: Point) -> FabPath {
        FabPath {
            vertices: vec![Vertex { p: a, bulge: 0.0 }, Vertex { p: b, bulge: 0.0 }],
            closed: false,
        }
    }

    /// Whether it is one open straight segment (a LINE in DXF).
    #[must_use]
    pub fn is_straight_line(&self) -> bool {
        !self.closed && self.vertices.len() == 2 && self.vertices[0].bulge == 0.0
    }

    /// Where the tool enters.
    #[must_use]
    pub fn start(&self) -> Point {
        self.vertices[0].p
    }

    /// Where the tool leaves.
    #[must_use]
    pub fn end(&self) -> Point {
        if self.closed {
            self.vertices[0].p
        } else {
            self.vertices[self.vertices.len() - 1].p
        }
    }

    /// Length, mm (exact for arcs).
    #[must_use]
    pub fn length_mm(&self) -> f64 {
        let n = self.vertices.len();
        let segs = if self.closed { n } else { n.saturating_sub(1) };
        (0..segs)
            .map(|i| {
                crate::geom::Segment {
                    a: self.vertices[i].p,
                    b: self.vertices[(i + 1) % n].p,
                    bulge: self.vertices[i].bulge,
                }
                .length_mm()
            })
            .sum()
    }

    /// The same path run the other way.
    #[must_use]
    pub fn reversed(&self) -> FabPath {
        if self.closed {
            return FabPath::closed(
                Contour {
                    vertices: self.vertices.clone(),
                }
                .reversed(),
            );
        }
        let n = self.vertices.len();
        let mut v: Vec<Vertex> = Vec::with_capacity(n);
        for i in (0..n).rev() {
            let bulge = if i > 0 {
                -self.vertices[i - 1].bulge
            } else {
                0.0
            };
            v.push(Vertex {
                p: self.vertices[i].p,
                bulge,
            });
        }
        FabPath {
            vertices: v,
            closed: false,
        }
    }

    /// A closed path started at vertex `k`.
    #[must_use]
    pub fn rotated(&self, k: usize) -> FabPath {
        let mut v = self.vertices.clone();
        v.rotate_left(k);
        FabPath {
            vertices: v,
            closed: self.closed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_an_open_straight_segment_is_written_as_a_line() {
        // The DXF writer emits a LINE for these and a polyline for the rest,
        // so an arc or a square written as a LINE would lose its shape.
        let (a, b) = (Point::new(0.0, 0.0), Point::new(10.0, 0.0));
        assert!(FabPath::line(a, b).is_straight_line());
        let mut arc = FabPath::line(a, b);
        arc.vertices[0].bulge = 0.5;
        assert!(!arc.is_straight_line());
        let mut bent = FabPath::line(a, b);
        bent.vertices.push(Vertex {
            p: Point::new(10.0, 5.0),
            bulge: 0.0,
        });
        assert!(!bent.is_straight_line());
        let mut shut = FabPath::line(a, b);
        shut.closed = true;
        assert!(!shut.is_straight_line());
        assert!(!FabPath::closed(Contour::rect(0.0, 0.0, 1.0, 1.0)).is_straight_line());
    }

    /// An open path through (x, y) points, each with the bulge of the
    /// segment it starts.
    fn open(v: &[(f64, f64, f64)]) -> FabPath {
        FabPath {
            vertices: v
                .iter()
                .map(|&(x, y, bulge)| Vertex {
                    p: Point::new(x, y),
                    bulge,
                })
                .collect(),
            closed: false,
        }
    }

    #[test]
    fn lengths_count_arcs_exactly_and_the_closing_edge_once() {
        let square = FabPath::closed(Contour::rect(0.0, 0.0, 10.0, 5.0));
        assert!((square.length_mm() - 30.0).abs() < 1e-12);
        // A half circle over a 10 mm chord (bulge 1), then 5 mm straight.
        let hook = open(&[(0.0, 0.0, 1.0), (10.0, 0.0, 0.0), (10.0, 5.0, 0.0)]);
        let want = 5.0 * std::f64::consts::PI + 5.0;
        assert!(
            (hook.length_mm() - want).abs() < 1e-12,
            "{}",
            hook.length_mm()
        );
    }

    #[test]
    fn a_reversed_open_path_runs_the_same_arcs_the_other_way() {
        // Each segment's bulge moves to its other end and changes sign (an
        // arc run backwards turns the other way); the last bulge is 0.
        let p = open(&[(0.0, 0.0, 1.0), (10.0, 0.0, 0.5), (10.0, 5.0, 0.3)]);
        let r = p.reversed();
        let got: Vec<(Point, f64)> = r.vertices.iter().map(|v| (v.p, v.bulge)).collect();
        assert_eq!(
            got,
            vec![
                (Point::new(10.0, 5.0), -0.5),
                (Point::new(10.0, 0.0), -1.0),
                (Point::new(0.0, 0.0), 0.0),
            ]
        );
        assert!((r.length_mm() - p.length_mm()).abs() < 1e-12);
        assert_eq!((r.start(), r.end()), (p.end(), p.start()));
    }
}
