//! Flat shapes of conductors for boolean tests (i_overlay): a pad is its
//! outline less its cutouts, a route the union of one stadium per segment.

use crate::geom::Contour;
use crate::sheet::conductor::{Pad, Route};
use i_overlay::core::fill_rule::FillRule;
use i_overlay::core::overlay_rule::OverlayRule;
use i_overlay::float::relate::FloatPredicateOverlay;
use i_overlay::float::single::SingleFloatOverlay;
use kurbo::{Point, Rect};

/// Flattening tolerance of arcs in the tests, mm.
pub const TOL_MM: f64 = 0.02;

/// A shape: contours, outer ones counter-clockwise and holes clockwise
/// (non-zero fill).
pub type Shape = Vec<Vec<[f64; 2]>>;

fn ring(c: &Contour) -> Vec<[f64; 2]> {
    c.flatten(TOL_MM).iter().map(|p| [p.x, p.y]).collect()
}

/// A pad's copper.
#[must_use]
pub fn pad(p: &Pad) -> Shape {
    let mut s = vec![ring(&p.outline)];
    s.extend(p.cutouts.iter().map(|c| ring(&c.reversed())));
    s
}

/// A route's copper.
#[must_use]
pub fn route(r: &Route) -> Shape {
    r.points
        .windows(2)
        .filter(|w| w[0].distance(w[1]) > 1e-9)
        .map(|w| ring(&Contour::slot(w[0], w[1], r.width_mm)))
        .collect()
}

/// A disc.
#[must_use]
pub fn disc(c: Point, r_mm: f64) -> Shape {
    vec![ring(&Contour::circle(c, r_mm))]
}

/// Bounding box of a shape.
#[must_use]
pub fn bbox(s: &Shape) -> Rect {
    let mut r = Rect::new(
        f64::INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NEG_INFINITY,
    );
    for p in s.iter().flatten() {
        r = Rect::new(
            r.x0.min(p[0]),
            r.y0.min(p[1]),
            r.x1.max(p[0]),
            r.y1.max(p[1]),
        );
    }
    r
}

/// Whether two shapes' interiors share area.
#[must_use]
pub fn touch(a: &Shape, b: &Shape) -> bool {
    if a.is_empty() || b.is_empty() || bbox(a).intersect(bbox(b)).area() <= 0.0 {
        return false;
    }
    FloatPredicateOverlay::with_subj_and_clip(a, b).interiors_intersect()
}

/// Area both shapes cover, mm².
#[must_use]
pub fn overlap_mm2(a: &Shape, b: &Shape) -> f64 {
    if a.is_empty() || b.is_empty() || bbox(a).intersect(bbox(b)).area() <= 0.0 {
        return 0.0;
    }
    a.overlay(b, OverlayRule::Intersect, FillRule::NonZero)
        .iter()
        .flatten()
        .map(|c| {
            let pts: Vec<Point> = c.iter().map(|p| Point::new(p[0], p[1])).collect();
            Contour::polygon(&pts).signed_area_mm2()
        })
        .sum::<f64>()
        .abs()
}

/// Centre of the boxes' common part: where two shapes meet.
#[must_use]
pub fn meeting_point(a: &Shape, b: &Shape) -> Point {
    let r = bbox(a).intersect(bbox(b));
    if r.area() > 0.0 || (r.width() >= 0.0 && r.height() >= 0.0) {
        r.center()
    } else {
        bbox(a).center()
    }
}
