//! FOLD export (JSON crease pattern for Origami Simulator and Rabbit Ear).
//!
//! FOLD faces have no holes, so a face with holes is split into strips by
//! vertical lines through each hole's centre; the cut lines become flat (F)
//! edges, the hole boundaries boundary (B) edges. Arcs are flattened to
//! 0.05 mm. Every vertex that lies on another face's edge is inserted into
//! it, so no two edges overlap.

use crate::build::Built;
use crate::error::Error;
use crate::geom::{point_key, point_segment_distance, snap};
use kurbo::Point;
use serde_json::json;
use std::collections::BTreeMap;

/// Flattening tolerance for arcs, mm.
pub const TOLERANCE_MM: f64 = 0.05;

fn fail(built: &Built, m: String) -> Error {
    Error::Write {
        path: format!("{}.fold", built.design.design.name),
        source: std::io::Error::other(m),
    }
}

fn snapped(p: Point) -> Point {
    Point::new(snap(p.x), snap(p.y))
}

/// Clips a polygon to `x >= x0` (keep_right) or `x <= x0`
/// (Sutherland-Hodgman against one vertical line).
fn clip(poly: &[Point], x0: f64, keep_right: bool) -> Vec<Point> {
    let inside = |p: Point| {
        if keep_right {
            p.x >= x0 - 1e-12
        } else {
            p.x <= x0 + 1e-12
        }
    };
    let mut out = Vec::new();
    let n = poly.len();
    for i in 0..n {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let (ia, ib) = (inside(a), inside(b));
        if ia {
            out.push(a);
        }
        if ia != ib {
            let t = (x0 - a.x) / (b.x - a.x);
            out.push(snapped(Point::new(x0, a.y + (b.y - a.y) * t)));
        }
    }
    out.dedup_by(|a, b| a.distance(*b) < 1e-9);
    if out.len() > 1 && out[0].distance(out[out.len() - 1]) < 1e-9 {
        out.pop();
    }
    out
}

/// The part of a convex hole polygon on one side of x = x0, as a chain from
/// the crossing nearer `from_top` downward or upward, plus its crossing
/// points (top, bottom).
fn hole_side(hole: &[Point], x0: f64, right: bool) -> Option<(f64, f64, Vec<Point>)> {
    let side = clip(hole, x0, right);
    if side.len() < 3 {
        return None;
    }
    let on_line: Vec<&Point> = side.iter().filter(|p| (p.x - x0).abs() < 1e-9).collect();
    if on_line.len() < 2 {
        return None;
    }
    let top = on_line
        .iter()
        .map(|p| p.y)
        .fold(f64::NEG_INFINITY, f64::max);
    let bot = on_line.iter().map(|p| p.y).fold(f64::INFINITY, f64::min);
    // Points strictly off the line, ordered by angle around the hole centre.
    let c = Point::new(
        hole.iter().map(|p| p.x).sum::<f64>() / hole.len() as f64,
        hole.iter().map(|p| p.y).sum::<f64>() / hole.len() as f64,
    );
    let mut pts: Vec<Point> = side
        .into_iter()
        .filter(|p| (p.x - x0).abs() >= 1e-9)
        .collect();
    // Angles measured so that the chain runs from the top crossing to the
    // bottom one around the chosen side.
    let ang = |p: &Point| {
        let a = (p.y - c.y).atan2(p.x - c.x);
        if right {
            // From +90° down through 0° to -90°: decreasing angle.
            -a
        } else {
            // From +90° through 180° to 270°.
            if a < -std::f64::consts::FRAC_PI_2 + 1e-12 {
                a + 2.0 * std::f64::consts::PI
            } else {
                a
            }
        }
    };
    pts.sort_by(|a, b| ang(a).total_cmp(&ang(b)));
    Some((top, bot, pts))
}

/// Splits a face (outline, holes) into hole-free polygons.
fn split_face(outline: &[Point], holes: &[Vec<Point>]) -> Result<Vec<Vec<Point>>, String> {
    if holes.is_empty() {
        return Ok(vec![outline.to_vec()]);
    }
    let mut xs: Vec<f64> = holes
        .iter()
        .map(|h| snap(h.iter().map(|p| p.x).sum::<f64>() / h.len() as f64))
        .collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let mut pieces = Vec::new();
    for k in 0..=xs.len() {
        let mut strip = outline.to_vec();
        if k > 0 {
            strip = clip(&strip, xs[k - 1], true);
        }
        if k < xs.len() {
            strip = clip(&strip, xs[k], false);
        }
        if strip.len() < 3 {
            continue;
        }
        // Detour around the holes each bounding line crosses.
        for (line, right_side) in [
            (k.checked_sub(1).map(|i| xs[i]), true),
            (xs.get(k).copied(), false),
        ] {
            let Some(x0) = line else { continue };
            let mut crossings: Vec<(f64, f64, Vec<Point>)> = holes
                .iter()
                .filter_map(|h| hole_side(h, x0, right_side))
                .collect();
            if crossings.is_empty() {
                continue;
            }
            // The strip's edge on this line: on its left line it runs down
            // (x = x0, keep right), on its right line up.
            let on: Vec<usize> = (0..strip.len())
                .filter(|&i| (strip[i].x - x0).abs() < 1e-9)
                .collect();
            if on.len() != 2 {
                return Err(format!(
                    "the line x = {x0:.3} crosses the face outline {} times",
                    on.len()
                ));
            }
            let n = strip.len();
            let (i0, i1) = if (on[0] + 1) % n == on[1] {
                (on[0], on[1])
            } else {
                (on[1], on[0])
            };
            if (i0 + 1) % n != i1 {
                return Err(format!("the face outline is not convex across x = {x0:.3}"));
            }
            let going_down = strip[i1].y < strip[i0].y;
            crossings.sort_by(|a, b| {
                if going_down {
                    b.0.total_cmp(&a.0)
                } else {
                    a.0.total_cmp(&b.0)
                }
            });
            let mut detour = Vec::new();
            for (top, bot, chain) in crossings {
                if going_down {
                    // Strip to the right of the line: the hole's right half,
                    // top to bottom, passes through the strip.
                    detour.push(snapped(Point::new(x0, top)));
                    detour.extend(chain.iter().copied());
                    detour.push(snapped(Point::new(x0, bot)));
                } else {
                    detour.push(snapped(Point::new(x0, bot)));
                    detour.extend(chain.iter().rev().copied());
                    detour.push(snapped(Point::new(x0, top)));
                }
            }
            let mut next = Vec::with_capacity(n + detour.len());
            for (i, p) in strip.iter().enumerate() {
                next.push(*p);
                if i == i0 {
                    next.extend(detour.iter().copied());
                }
            }
            strip = next;
        }
        pieces.push(strip);
    }
    Ok(pieces)
}

/// The FOLD document.
pub fn to_string(built: &Built) -> Result<String, Error> {
    let s = &built.sheet;
    let edges_by_kind = s.classify_edges();
    let mut polys: Vec<Vec<Point>> = Vec::new();
    for (fi, f) in s.faces.iter().enumerate() {
        let outline: Vec<Point> = f
            .outline
            .flatten(TOLERANCE_MM)
            .into_iter()
            .map(snapped)
            .collect();
        let holes: Vec<Vec<Point>> = s
            .holes
            .iter()
            .filter(|h| h.face == fi)
            .map(|h| {
                let mut c = h.contour.clone();
                if !c.is_ccw() {
                    c = c.reversed();
                }
                c.flatten(TOLERANCE_MM).into_iter().map(snapped).collect()
            })
            .collect();
        let pieces = split_face(&outline, &holes)
            .map_err(|m| fail(built, format!("face {}.{}: {m}", f.part, f.name)))?;
        polys.extend(pieces);
    }
    // Vertex table.
    let mut index: BTreeMap<(i64, i64), usize> = BTreeMap::new();
    let mut coords: Vec<Point> = Vec::new();
    for poly in &polys {
        for p in poly {
            index.entry(point_key(*p)).or_insert_with(|| {
                coords.push(*p);
                coords.len() - 1
            });
        }
    }
    // T-junctions: a vertex on another polygon's edge joins that edge.
    let mut faces: Vec<Vec<usize>> = Vec::new();
    for poly in &polys {
        let ids: Vec<usize> = poly.iter().map(|p| index[&point_key(*p)]).collect();
        let mut out = Vec::new();
        let n = ids.len();
        for k in 0..n {
            let (a, b) = (ids[k], ids[(k + 1) % n]);
            out.push(a);
            let (pa, pb) = (coords[a], coords[b]);
            let mut on: Vec<(f64, usize)> = coords
                .iter()
                .enumerate()
                .filter(|(i, p)| *i != a && *i != b && point_segment_distance(**p, pa, pb) < 1e-7)
                .map(|(i, p)| (p.distance(pa), i))
                .collect();
            on.sort_by(|x, y| x.0.total_cmp(&y.0));
            out.extend(on.into_iter().map(|(_, i)| i));
        }
        faces.push(out);
    }
    // Edges with assignments.
    let mut edge_faces: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    for f in &faces {
        for k in 0..f.len() {
            let (a, b) = (f[k], f[(k + 1) % f.len()]);
            *edge_faces.entry((a.min(b), a.max(b))).or_default() += 1;
        }
    }
    let fold_of = |a: Point, b: Point| -> Option<&crate::sheet::Fold> {
        let m = a.midpoint(b);
        edges_by_kind.iter().find_map(|(_, seg, kind)| match kind {
            crate::sheet::EdgeKind::Fold(i) if point_segment_distance(m, seg.a, seg.b) < 1e-7 => {
                Some(&s.folds[*i])
            }
            _ => None,
        })
    };
    let mut ev = Vec::new();
    let mut ea = Vec::new();
    let mut eang = Vec::new();
    for (&(a, b), &count) in &edge_faces {
        if count > 2 {
            return Err(fail(
                built,
                format!("edge between vertices {a} and {b} is shared by {count} faces"),
            ));
        }
        let (assign, angle) = if count == 1 {
            ("B", 0.0)
        } else {
            // The assignment is the crease's layer, as SVG and DXF draw it,
            // except that a crease the folded state leaves flat (a 0°
            // connector) is F: the FOLD spec gives a valley a positive angle.
            match fold_of(coords[a], coords[b]) {
                Some(f) if f.angle_deg == 0.0 => ("F", 0.0),
                Some(f) if f.layer() == crate::sheet::Layer::FoldMountain => ("M", f.angle_deg),
                Some(f) => ("V", f.angle_deg),
                None => ("F", 0.0),
            }
        };
        ev.push(json!([a, b]));
        ea.push(assign);
        eang.push(angle);
    }
    let p = &built.prediction;
    let doc = json!({
        "file_spec": 1.1,
        "file_creator": format!("cutfold {}", env!("CARGO_PKG_VERSION")),
        "file_author": "cutfold",
        "file_title": built.design.design.name,
        "file_classes": ["singleModel"],
        "frame_classes": ["creasePattern"],
        "frame_attributes": ["2D"],
        "frame_unit": "mm",
        "vertices_coords": coords.iter().map(|c| json!([snap(c.x), snap(c.y)])).collect::<Vec<_>>(),
        "edges_vertices": ev,
        "edges_assignment": ea,
        "edges_foldAngle": eang,
        "faces_vertices": faces,
        "cutfold:design": built.design.design.name,
        "cutfold:period_s": p.t_osc_s,
        "cutfold:delay_s": p.delay_s,
        "cutfold:current_a": p.current_a,
        "cutfold:oscillates": p.oscillates,
    });
    let mut out = serde_json::to_string_pretty(&super::json::round(doc)).unwrap_or_default();
    out.push('\n');
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_square_with_a_hole_splits_into_two_simple_pieces() {
        let sq = vec![
            Point::new(0.0, 0.0),
            Point::new(10.0, 0.0),
            Point::new(10.0, 10.0),
            Point::new(0.0, 10.0),
        ];
        let hole = vec![
            Point::new(4.0, 4.0),
            Point::new(6.0, 4.0),
            Point::new(6.0, 6.0),
            Point::new(4.0, 6.0),
        ];
        let pieces = split_face(&sq, &[hole]).unwrap();
        assert_eq!(pieces.len(), 2);
        let area: f64 = pieces
            .iter()
            .map(|p| crate::geom::Contour::polygon(p).signed_area_mm2())
            .sum();
        assert!((area - 96.0).abs() < 1e-9, "{area}");
        for p in &pieces {
            assert!(crate::geom::Contour::polygon(p).is_ccw());
        }
    }
}
