//! Kerf compensation: the tool path moves away from the material by half
//! the kerf, so outlines grow and holes shrink.
//!
//! Contours made of straight segments and arcs that meet either tangentially
//! or at line-line corners are offset exactly: lines shift along their
//! normal, arcs keep their centre and change radius (so arcs stay arcs), and
//! line-line corners are mitred (square corners stay square). Anything else
//! goes through i_overlay's polygon offset (flattened).

use crate::geom::{Contour, Segment, Vertex};
use i_overlay::mesh::float::outline::offset::OutlineOffset;
use i_overlay::mesh::float::style::{LineJoin, OutlineStyle};
use kurbo::{Point, Vec2};

/// Why a contour cannot be offset.
#[derive(Clone, Debug, PartialEq)]
pub enum OffsetError {
    /// An arc's radius would become zero or negative (a hole smaller than
    /// the kerf).
    Collapses {
        /// Radius of the arc, mm.
        radius_mm: f64,
    },
    /// The offset produced nothing (the contour vanished).
    Vanished,
}

/// Unit tangent of a segment at its end point `at` (the start or the end),
/// in the direction of travel.
fn tangent_at(s: &Segment, at: Point) -> Vec2 {
    match s.arc_center_radius() {
        None => (s.b - s.a).normalize(),
        Some((c, _)) => {
            let r = at - c;
            let t = Vec2::new(-r.y, r.x).normalize();
            if s.bulge > 0.0 {
                t
            } else {
                -t
            }
        }
    }
}

fn tangent_start(s: &Segment) -> Vec2 {
    tangent_at(s, s.a)
}

fn tangent_end(s: &Segment) -> Vec2 {
    tangent_at(s, s.b)
}

/// Right-hand normal of a direction.
fn right(t: Vec2) -> Vec2 {
    Vec2::new(t.y, -t.x)
}

/// Offsets `c` by `d` to the right of its direction of travel (so for a
/// contour with the material on its left, `d > 0` moves the path off the
/// material). Exact when possible; `None` when the contour needs the
/// polygon fallback.
fn exact(c: &Contour, d: f64) -> Option<Result<Contour, OffsetError>> {
    let segs: Vec<Segment> = c.segments().collect();
    let n = segs.len();
    // Offset each segment: (start, end) points.
    let mut moved: Vec<(Point, Point)> = Vec::with_capacity(n);
    for s in &segs {
        match s.arc_center_radius() {
            None => {
                let nrm = right((s.b - s.a).normalize()) * d;
                moved.push((s.a + nrm, s.b + nrm));
            }
            Some((ctr, r)) => {
                // Right of a counter-clockwise arc is away from its centre.
                let r2 = if s.bulge > 0.0 { r + d } else { r - d };
                if r2 <= 1e-9 {
                    return Some(Err(OffsetError::Collapses { radius_mm: r }));
                }
                let k = r2 / r;
                moved.push((ctr + (s.a - ctr) * k, ctr + (s.b - ctr) * k));
            }
        }
    }
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let prev = &segs[(i + n - 1) % n];
        let cur = &segs[i];
        let (t0, t1) = (tangent_end(prev), tangent_start(cur));
        let tangent = t0.cross(t1).abs() < 1e-9 && t0.dot(t1) > 0.0;
        let p = if tangent {
            moved[i].0
        } else if prev.is_line() && cur.is_line() {
            // Mitre: intersect the two shifted lines.
            let (a0, a1) = moved[(i + n - 1) % n];
            let (b0, b1) = moved[i];
            let (u, v) = (a1 - a0, b1 - b0);
            let den = u.cross(v);
            if den.abs() < 1e-12 {
                return None;
            }
            let t = (b0 - a0).cross(v) / den;
            a0 + u * t
        } else {
            return None;
        };
        out.push(Vertex {
            p,
            bulge: cur.bulge,
        });
    }
    Some(Ok(Contour { vertices: out }))
}

/// Offsets with i_overlay (polygon, mitred joins).
fn polygon(c: &Contour, d: f64) -> Result<Contour, OffsetError> {
    // i_overlay grows counter-clockwise outlines for positive offsets.
    let ccw = c.is_ccw();
    let pts: Vec<[f64; 2]> = c.flatten(0.01).iter().map(|p| [p.x, p.y]).collect();
    // Right of a counter-clockwise contour is outward (grow by d); right of
    // a clockwise one is inward (its counter-clockwise twin shrinks by d).
    let (path, off): (Vec<[f64; 2]>, f64) = if ccw {
        (pts, d)
    } else {
        (pts.into_iter().rev().collect(), -d)
    };
    let style = OutlineStyle::new(off).line_join(LineJoin::Miter(0.1));
    let shapes = path.outline(&style);
    let best = shapes
        .iter()
        .flat_map(|s| s.first())
        .max_by(|a, b| {
            let area = |c: &Vec<[f64; 2]>| {
                Contour::polygon(&c.iter().map(|p| Point::new(p[0], p[1])).collect::<Vec<_>>())
                    .area_mm2()
            };
            area(a).total_cmp(&area(b))
        })
        .ok_or(OffsetError::Vanished)?;
    let mut out = Contour::polygon(
        &best
            .iter()
            .map(|p| Point::new(p[0], p[1]))
            .collect::<Vec<_>>(),
    );
    if out.is_ccw() != ccw {
        out = out.reversed();
    }
    Ok(out)
}

/// Offsets `c` by `d` mm to the right of its direction of travel.
pub fn offset_right(c: &Contour, d: f64) -> Result<Contour, OffsetError> {
    if d == 0.0 {
        return Ok(c.clone());
    }
    match exact(c, d) {
        Some(r) => r,
        None => polygon(c, d),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn polygon_fallback_agrees_with_the_exact_offset() {
        let r = Contour::rect(0.0, 0.0, 20.0, 10.0);
        let a = polygon(&r, 0.1).unwrap();
        let b = exact(&r, 0.1).unwrap().unwrap();
        assert!(
            (a.area_mm2() - b.area_mm2()).abs() < 0.01,
            "{} {}",
            a.area_mm2(),
            b.area_mm2()
        );
        let a = polygon(&r.reversed(), 0.1).unwrap();
        assert!((a.area_mm2() - 19.8 * 9.8).abs() < 0.01, "{}", a.area_mm2());
    }

    #[test]
    fn rectangle_grows_by_perimeter_times_half_kerf() {
        let r = Contour::rect(0.0, 0.0, 20.0, 10.0);
        // Counter-clockwise with material inside: the outline runs with the
        // material on its left, so "right" is outward.
        let k = 0.2;
        let o = offset_right(&r, k / 2.0).unwrap();
        let grow = o.area_mm2() - r.area_mm2();
        assert!(
            (grow - (r.perimeter_mm() * k / 2.0 + k * k)).abs() < 1e-9,
            "{grow}"
        );
        assert_eq!(o.vertices.len(), 4);
    }

    #[test]
    fn circle_hole_shrinks_and_stays_an_arc() {
        // A hole: material outside, so run it clockwise (material on the
        // left) and move right, toward its centre.
        let c = Contour::circle(Point::new(0.0, 0.0), 1.0).reversed();
        let o = offset_right(&c, 0.05).unwrap();
        assert!(o.vertices.iter().all(|v| v.bulge.abs() > 0.9));
        assert!((o.area_mm2() - std::f64::consts::PI * 0.95 * 0.95).abs() < 1e-9);
    }

    #[test]
    fn shallow_corners_are_mitred_not_taken_for_tangents() {
        // A regular hexagon of side 10 mm turns 60° at each corner: grown
        // by d, each corner moves out along its bisector to d / cos 30°
        // beyond the old one, and the area grows by P·d + 6 d² tan 30°.
        let r_mm = 10.0;
        let pts: Vec<Point> = (0..6)
            .map(|k| {
                let a = std::f64::consts::PI / 3.0 * k as f64;
                Point::new(r_mm * a.cos(), r_mm * a.sin())
            })
            .collect();
        let c = Contour::polygon(&pts);
        let d = 0.5;
        let o = offset_right(&c, d).unwrap();
        assert_eq!(o.vertices.len(), 6);
        let tan30 = (std::f64::consts::PI / 6.0).tan();
        let want = c.area_mm2() + c.perimeter_mm() * d + 6.0 * d * d * tan30;
        assert!(
            (o.area_mm2() - want).abs() < 1e-9,
            "{} vs {want}",
            o.area_mm2()
        );
        let out = r_mm + d / (std::f64::consts::PI / 6.0).cos();
        for v in &o.vertices {
            assert!((v.p.to_vec2().hypot() - out).abs() < 1e-9, "{:?}", v.p);
        }
    }

    #[test]
    fn a_hole_exactly_the_kerf_wide_collapses() {
        // Radius 0.05 mm under a 0.1 mm kerf: nothing is left to cut.
        let c = Contour::circle(Point::new(0.0, 0.0), 0.05).reversed();
        assert_eq!(
            offset_right(&c, 0.05),
            Err(OffsetError::Collapses { radius_mm: 0.05 })
        );
        let just = Contour::circle(Point::new(0.0, 0.0), 0.0501).reversed();
        let o = offset_right(&just, 0.05).unwrap();
        let r = (o.area_mm2() / std::f64::consts::PI).sqrt();
        assert!((r - 0.0001).abs() < 1e-9, "{r}");
    }

    /// A 10 × 10 mm square, counter-clockwise, whose top bulges up in a
    /// shallow arc (bulge 0.3) that meets the sides at corners.
    fn bulging_square() -> Contour {
        let v = |x, y, b| Vertex {
            p: Point::new(x, y),
            bulge: b,
        };
        Contour {
            vertices: vec![
                v(0.0, 0.0, 0.0),
                v(10.0, 0.0, 0.0),
                v(10.0, 10.0, 0.3),
                v(0.0, 10.0, 0.0),
            ],
        }
    }

    #[test]
    fn an_arc_meeting_a_line_at_a_corner_goes_through_the_polygon_offset() {
        // A 10 × 10 square whose top bulges up in a shallow arc: the arc
        // meets the sides at a corner, which has no exact offset, so the
        // whole outline is offset as a polygon (no arcs left).
        let c = bulging_square();
        let o = offset_right(&c, 0.1).unwrap();
        assert_eq!(o, polygon(&c, 0.1).unwrap());
        assert!(o.vertices.iter().all(|v| v.bulge == 0.0));
        let grow = o.area_mm2() - c.area_mm2();
        assert!((grow - c.perimeter_mm() * 0.1).abs() < 0.05, "{grow}");
    }

    #[test]
    fn tiny_hole_collapses() {
        let c = Contour::circle(Point::new(0.0, 0.0), 0.04).reversed();
        assert!(matches!(
            offset_right(&c, 0.05),
            Err(OffsetError::Collapses { .. })
        ));
    }

    #[test]
    fn rounded_flap_keeps_its_arcs() {
        let q = (std::f64::consts::PI / 8.0).tan();
        let v = |x, y, b| Vertex {
            p: Point::new(x, y),
            bulge: b,
        };
        let c = Contour {
            vertices: vec![
                v(0.0, 0.0, 0.0),
                v(10.0, 0.0, 0.0),
                v(10.0, 8.0, q),
                v(8.0, 10.0, 0.0),
                v(2.0, 10.0, q),
                v(0.0, 8.0, 0.0),
            ],
        };
        let o = offset_right(&c, 0.1).unwrap();
        assert_eq!(o.vertices.iter().filter(|v| v.bulge != 0.0).count(), 2);
        let grow = o.area_mm2() - c.area_mm2();
        assert!((grow - c.perimeter_mm() * 0.1).abs() < 0.05, "{grow}");
    }

    #[test]
    fn a_rounded_slot_cut_as_a_hole_keeps_its_arcs() {
        // A hole runs clockwise (material on its left is outside it), so
        // its end arcs turn clockwise; each meets a straight side smoothly,
        // and the exact offset keeps both half circles, shrinking the slot
        // by the kerf all round.
        let c = Contour::slot(Point::new(0.0, 0.0), Point::new(10.0, 0.0), 4.0).reversed();
        assert!(!c.is_ccw());
        let o = offset_right(&c, 0.1).unwrap();
        assert_eq!(o.vertices.len(), c.vertices.len());
        assert_eq!(o.vertices.iter().filter(|v| v.bulge < 0.0).count(), 2);
        // 10 × 3.8 mm between the arcs and a 1.9 mm radius at each end.
        let want = 10.0 * 3.8 + std::f64::consts::PI * 1.9 * 1.9;
        assert!((o.area_mm2().abs() - want).abs() < 1e-9, "{}", o.area_mm2());
    }

    #[test]
    fn a_hole_offset_as_a_polygon_stays_a_hole() {
        // The bulging square of the test above run clockwise, as a hole:
        // it shrinks by the kerf all round and still runs clockwise, so
        // the cut keeps its material on the same side.
        let c = bulging_square().reversed();
        assert!(!c.is_ccw());
        let o = offset_right(&c, 0.1).unwrap();
        assert!(!o.is_ccw());
        assert!(o.vertices.iter().all(|v| v.bulge == 0.0));
        let shrink = c.area_mm2().abs() - o.area_mm2().abs();
        assert!((shrink - c.perimeter_mm() * 0.1).abs() < 0.05, "{shrink}");
    }

    #[test]
    fn a_spike_that_turns_back_is_offset_without_a_lost_vertex() {
        // A square with a zero-width spike up from its top edge: the spike's
        // two sides are parallel, so no mitre meets them; the polygon
        // offset takes the whole outline and every vertex is a number.
        let c = Contour::polygon(&[
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(10.0, 10.0),
            Point::new(5.0, 10.0),
            Point::new(5.0, 14.0),
            Point::new(5.0, 10.0),
            Point::new(0.0, 10.0),
        ]);
        let o = offset_right(&c, 0.1).unwrap();
        assert!(
            o.vertices
                .iter()
                .all(|v| v.p.x.is_finite() && v.p.y.is_finite()),
            "{o:?}"
        );
        assert!(o.area_mm2() > c.area_mm2());
    }
}
